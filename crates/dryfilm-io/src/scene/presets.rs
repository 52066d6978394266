//! The paper's scenes as [`SceneFile`]s.

use super::schema::*;
use super::SceneFile;

impl SceneFile {
    /// The paper's monolayer scene (coverage 1.0): 841 spheres of 50 nm in
    /// a 1.35 µm × 1.35 µm box under a 150 nm film drying at 10 mm/s for
    /// 15 µs, dt = 0.01 ns, explicit Euler, ζ = −50 mV, 20 °C, μ = 1e-3 Pa s,
    /// θ = 60°, friction 0.2 / 0.02; assumed: silica, e = 0.5, γ = 72.75 mN/m,
    /// ε_r = 80.2, 1 mM, A = 0.8e-20 J, H_min = 0.4 nm.
    #[must_use]
    pub fn paper_monolayer() -> Self {
        Self::paper(841, "paper-monolayer", "Fujita & Yamaguchi, coverage ratio 1.0 (841 spheres, phi = 0.2)")
    }

    /// The paper's bilayer scene (coverage 2.0): as
    /// [`SceneFile::paper_monolayer`] with 1683 spheres.
    #[must_use]
    pub fn paper_bilayer() -> Self {
        Self::paper(1683, "paper-bilayer", "Fujita & Yamaguchi, coverage ratio 2.0 (1683 spheres, phi = 0.4)")
    }

    fn paper(count: usize, name: &str, description: &str) -> Self {
        SceneFile {
            format_version: SCENE_FORMAT_VERSION,
            name: name.into(),
            description: description.into(),
            domain: BoxSection { lx_nm: 1350.0, ly_nm: 1350.0 },
            particles: ParticlesSection {
                coverage: None,
                random: Some(RandomParticles {
                    count,
                    radius_nm: 25.0,
                    film_thickness_nm: 150.0,
                    seed: 1,
                    sweeps: 500,
                    clearance_nm: 0.0,
                    species: 0,
                }),
                sphere: Vec::new(),
            },
            materials: MaterialsSection::default(),
            solvent: SolventSection::default(),
            forces: ForcesSection::default(),
            integrator: IntegratorSection {
                scheme: SchemeName::ExplicitEuler,
                dt_ns: 0.01,
                ..IntegratorSection::default()
            },
            interface: InterfaceSection {
                constant_rate: Some(ConstantRate { h0_nm: 150.0, rate_mm_per_s: 10.0 }),
                tabulated: None,
            },
            run: RunSection { end_time_us: Some(15.0), stop_at_h_over_d: None, threads: 1, seed: 1 },
            output: OutputSection {
                directory: format!("output/{name}"),
                snapshot_h_over_d: vec![3.0, 2.0, 1.6, 1.2, 0.8, 0.5, 0.3, 0.0],
                ..OutputSection::default()
            },
        }
    }
}
