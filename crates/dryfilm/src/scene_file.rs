//! A scene file or preset as a [`Scene`] not yet built: start from it, add,
//! replace or remove laws in Rust (see [`crate::compose`]), then build.
//!
//! [`FilmScene::from_file`] is the scene [`scenes::build`](crate::scenes::build)
//! builds, stopped before [`Scene::build`]: the same validation, particles,
//! laws, integrator, interface, dt, seeds, threads and time-step check. Built
//! unchanged it is the same simulation, bit for bit (tested below).
//!
//! ```
//! use dryfilm::prelude::*;
//!
//! /// Hydration repulsion U = 2π R* P0 λ² e^{−H/λ} (P0 = 1 MPa, λ = 1 nm), linear in
//! /// overlap, cut at 1e-3 of its contact value: a potential, so `FromPotential`
//! /// makes it a radial law (the vectorised fast path).
//! struct Hydration;
//! impl PairPotential for Hydration {
//!     fn cutoff(&self) -> f64 { nm(1.0) * 1e3f64.ln() }
//!     fn energy<T: Real>(&self, gap: T, i: &Body, j: &Body) -> T {
//!         let a = 2.0 * std::f64::consts::PI * (i.radius * j.radius / (i.radius + j.radius)) * 1e6 * nm(1.0) * nm(1.0);
//!         if gap < 0.0 { (-(gap / nm(1.0)) + 1.0) * a } else { (-(gap / nm(1.0))).exp() * a }
//!     }
//! }
//!
//! let mut file = dryfilm::scenes::preset("paper-monolayer")?;
//! // reduced: 30 spheres in a 0.3 µm box
//! file.domain.lx_nm = 300.0;
//! file.domain.ly_nm = 300.0;
//! file.particles.random.as_mut().unwrap().count = 30;
//! let mut sim = FilmScene::from_file(&file)?
//!     .add_radial(FromPotential(Hydration)) // DLVO + hydration on the fast path
//!     .build()?;
//! sim.run_steps(20)?;
//! assert_eq!(sim.step_count(), 20);
//! # Ok::<(), dryfilm::Error>(())
//! ```

use crate::builder::Scene;
use crate::scenes::{self, FilmForces};
use dryfilm_core::{Particles, Result};
use dryfilm_integrate::advisor::DtPolicy;
use dryfilm_integrate::AnyIntegrator;
use dryfilm_io::scene::SceneFile;

/// The scene of a scene file, validated and not yet built (the force set
/// and integrator of [`scenes::FilmSim`]).
pub type FilmScene = Scene<FilmForces, AnyIntegrator>;

impl Scene<FilmForces, AnyIntegrator> {
    /// The scene of `file` (validated first) with its own initial spheres
    /// (the random packing or the explicit list): what
    /// [`scenes::build`] builds, before [`Scene::build`]. The build checks
    /// the spheres as an initial state ([`Scene::start_checks`]) with the
    /// cutoffs of the laws it then has, laws added here included.
    pub fn from_file(file: &SceneFile) -> Result<Self> {
        file.validate()?;
        let particles = scenes::particles(file)?;
        Ok(Self::from_file_with(file, particles)?.start_checks(true))
    }

    /// The scene of the preset `name` ([`scenes::PRESETS`]; the error lists the names).
    pub fn from_preset(name: &str) -> Result<Self> {
        Self::from_file(&scenes::preset(name)?)
    }

    /// As [`from_file`](Self::from_file) with `particles` in place of the
    /// file's spheres, not checked as an initial state (they may be a
    /// running state, e.g. a checkpoint's, restored after the build with
    /// [`Simulation::restore`](crate::Simulation::restore)).
    pub fn from_file_with(file: &SceneFile, particles: Particles) -> Result<Self> {
        file.validate()?;
        let laws = scenes::laws(file)?;
        let s = Scene::new(particles, file.domain()?)
            .pair(laws.pair)
            .radial(laws.radial)
            .wall(laws.wall)
            .body(laws.vertical)
            .force(laws.lateral)
            .integrator(scenes::integrator(file)?)
            .dt(file.dt())
            .seed(file.run.seed)
            .threads(file.run.threads)
            .diameter(file.diameter())
            .rewet_depth(file.forces.dry.rewet_depth())
            .start_checks(false)
            .check_dt(scenes::advisor_input(file)?, DtPolicy::Error)
            .interface(file.interface_law()?);
        Ok(match file.early_dt() {
            Some((dt, above)) => s.early_dt(dt, above).check_early_dt(scenes::early_advisor_input(file)?),
            None => s,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prelude::*;

    fn reduced(name: &str) -> SceneFile {
        let mut s = scenes::preset(name).unwrap();
        s.domain.lx_nm = 300.0;
        s.domain.ly_nm = 300.0;
        s.particles.random.as_mut().unwrap().count = 30;
        s
    }

    #[test]
    fn unchanged_it_is_the_simulation_scenes_build_builds() {
        for p in scenes::PRESETS {
            let file = reduced(p.name);
            let mut a = scenes::build(&file).unwrap();
            let mut b = FilmScene::from_file(&file).unwrap().build().unwrap();
            a.run_steps(30).unwrap();
            b.run_steps(30).unwrap();
            assert_eq!(a.particles().pos(), b.particles().pos(), "{}", p.name);
            assert_eq!(a.particles().vel(), b.particles().vel(), "{}", p.name);
            assert_eq!(a.warnings(), b.warnings(), "{}", p.name);
        }
        assert!(FilmScene::from_preset("paper-monolayer").is_ok());
        assert!(FilmScene::from_preset("nope").err().unwrap().to_string().contains("paper-monolayer"));
    }

    #[test]
    fn a_scene_file_error_is_an_error_of_from_file() {
        let mut file = reduced("paper-monolayer");
        file.integrator.dt_ns = -1.0;
        assert!(FilmScene::from_file(&file).is_err());
        // the time-step advisor still refuses an unstable dt at the build
        let mut file = reduced("paper-monolayer");
        file.integrator.dt_ns = 1.0;
        assert!(matches!(FilmScene::from_file(&file).unwrap().build(), Err(Error::TimeStep { .. })));
    }

    /// The hydration force of examples/downstream (P0 = 1 MPa, λ = 1 nm) as
    /// a radial law written directly: F = 2π R* P0 λ e^{−H/λ}.
    struct Hydration;
    impl RadialForce for Hydration {
        fn cutoff(&self) -> f64 {
            nm(1.0) * 1e3f64.ln()
        }
        fn force(&self, p: &RadialPair) -> f64 {
            let decay = if p.gap > self.cutoff() { 0.0 } else { (-p.gap.max(0.0) / nm(1.0)).exp() };
            2.0 * std::f64::consts::PI * p.reff * 1e6 * nm(1.0) * decay
        }
    }

    #[test]
    fn an_added_radial_law_acts_and_a_removed_law_does_not() {
        // two spheres 0.8 nm apart in the liquid: DLVO alone pulls them
        // together (van der Waals 26 pN beats the double layer's 14 pN),
        // hydration (35 pN) pushes them apart
        let mut file = reduced("paper-monolayer");
        file.particles.random = None;
        file.particles.sphere = vec![
            dryfilm_io::scene::ExplicitSphere { x_nm: 100.0, y_nm: 150.0, z_nm: 60.0, radius_nm: 25.0, species: 0 },
            dryfilm_io::scene::ExplicitSphere { x_nm: 150.8, y_nm: 150.0, z_nm: 60.0, radius_nm: 25.0, species: 0 },
        ];
        let (r, gap) = (nm(25.0), nm(0.8));
        let (dl, vdw) = (DoubleLayer::paper(), VanDerWaals::paper());
        let dlvo = dl.force_at_gap(r, r, 0, 0, gap) + vdw.force_at_gap(r, r, gap);
        // Derjaguin: 2π R* P0 λ e^{-H/λ}, R* = r/2
        let hydration = 2.0 * std::f64::consts::PI * 0.5 * r * 1e6 * nm(1.0) * (-0.8f64).exp();
        let scene = || FilmScene::from_file(&file).unwrap();
        let plain = scene().build().unwrap().forces()[0].x;
        let added = scene().add_radial(Hydration).build().unwrap().forces()[0].x;
        let mut without = scene();
        without.laws_mut().radial = None;
        let removed = without.build().unwrap().forces()[0].x;
        // sphere 0 is at the left: a repulsion pushes it towards −x
        // (to rounding: the engine's radial kernel against the closed forms)
        let tol = 1e-12 * (dlvo.abs() + hydration);
        assert!((plain + dlvo).abs() <= tol, "{plain:e} vs {dlvo:e}");
        assert!((added + dlvo + hydration).abs() <= tol, "{added:e} vs {:e}", -(dlvo + hydration));
        assert!(dlvo < 0.0 && dlvo + hydration > 0.0, "hydration turns the net force repulsive");
        // the remaining forces (vertical capillary: none without an interface
        // crossing, substrate out of reach) have no x component
        assert_eq!(removed, 0.0);
    }
}
