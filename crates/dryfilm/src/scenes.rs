//! Simulations from scene files, and the named presets.
//!
//! Every scene file builds the same concrete simulation type, [`FilmSim`]:
//! each force is an `Option` switched by the file's `[forces]` section, and
//! the integrator is chosen at run time ([`AnyIntegrator`]), so a program
//! (the `dryfilm` command line) handles any scene with one type.
//!
//! ```
//! use dryfilm::scenes;
//! let mut scene = scenes::preset("paper-monolayer")?;
//! // A reduced version: 30 spheres in a 0.3 µm box, 20 steps.
//! scene.domain.lx_nm = 300.0;
//! scene.domain.ly_nm = 300.0;
//! scene.particles.random.as_mut().unwrap().count = 30;
//! let mut sim = scenes::build(&scene)?;
//! sim.run_steps(20)?;
//! assert_eq!(sim.step_count(), 20);
//! # Ok::<(), dryfilm::Error>(())
//! ```
//!
//! Presets ([`PRESETS`]):
//!
//! | name | what |
//! |---|---|
//! | `paper-monolayer` | the paper's coverage 1.0 (841 spheres), explicit Euler, dt = 0.01 ns, 15 µs |
//! | `paper-bilayer` | the paper's coverage 2.0 (1683 spheres), as above |
//! | `recommended-monolayer` | the same physics plus rotational drag, BAOAB at dt = [`RECOMMENDED_DT_NS`] |
//! | `recommended-bilayer` | likewise for coverage 2.0, at dt = [`RECOMMENDED_BILAYER_DT_NS`] |
//!
//! The paper's explicit Euler at dt = 0.01 ns is stable with the default
//! material (silica, e = 0.5): its contact stability limit is 0.0128 ns
//! (docs/validation.md (integrators)), so the paper presets keep the paper's
//! choice; the time-step advisor's accuracy warnings land in
//! [`Simulation::warnings`].

use crate::laws::Forces;
use crate::placement::FilmPacking;
use crate::sim::Simulation;
use dryfilm_capillary::{
    BridgeVolume, CapillaryBridge, CapillaryBridgeWall, CapillaryParams, Closure, LateralCapillary, LateralLaw,
    Screening, VerticalCapillary,
};
use dryfilm_contact::{HertzMindlin, HertzMindlinWall, TangentialModel};
use dryfilm_core::units::nm;
use dryfilm_core::{Error, PairForce, Particles, Result, WallForce};
use dryfilm_dlvo::{Dlvo, DlvoParams, DlvoWall, Electrolyte, VdwForm};
use dryfilm_integrate::advisor::{AdvisorInput, ContactLoad};
use dryfilm_integrate::{AnyIntegrator, Langevin, Scheme};
use dryfilm_io::checkpoint::Checkpoint;
use dryfilm_io::scene::{self as sf, SceneFile};

/// Sphere–sphere laws with history of a [`FilmSim`]: the contact and the
/// capillary bridges of dry pairs, each switchable.
pub type FilmPair = (Option<HertzMindlin>, Option<CapillaryBridge>);
/// Radial (central) sphere–sphere laws of a [`FilmSim`]: DLVO, switchable
/// (on the vectorised fast path), with its dry switches (no double layer for
/// a pair with a dry member, the dry Hamaker constant for it).
pub type FilmRadial = Option<Dlvo>;
/// Sphere–substrate laws of a [`FilmSim`]: contact, capillary bridge of a
/// dry sphere and DLVO (with its dry switches), each switchable.
pub type FilmWall = (Option<HertzMindlinWall>, Option<CapillaryBridgeWall>, Option<DlvoWall>);
/// Every law of a [`FilmSim`].
pub type FilmForces = Forces<FilmPair, FilmRadial, FilmWall, Option<VerticalCapillary>, Option<LateralCapillary>>;
/// The one simulation type every scene file builds.
pub type FilmSim = Simulation<FilmForces, AnyIntegrator>;
/// A checkpoint of a [`FilmSim`].
pub type FilmCheckpoint = Checkpoint<<FilmPair as PairForce>::History, <FilmWall as WallForce>::History>;

/// Time step of `recommended-monolayer` \[ns\]: BAOAB at 0.02 ns, the
/// largest step measured that is stable and leaves the result unchanged
/// within statistics (the bilayer's: [`RECOMMENDED_BILAYER_DT_NS`]).
///
/// Measured on whole drying runs of a reduced monolayer (0.4 µm box, 74
/// spheres, the paper's areal density; docs/cli.md): at 0.03 ns BAOAB
/// is unstable when the interface presses the spheres onto the substrate
/// (h/d ≈ 1, 3 of 3 seeds). 0.02 ns (3 seeds), 0.01 ns (3 seeds) and
/// 0.005 ns (2 seeds) give final fractions on the substrate of 92–97 % and
/// layer-1 IOFs of 0.35–0.78 with no trend in dt: the seed-to-seed spread
/// (the final state depends chaotically on the trajectory) is larger than
/// any dt effect. A finer verdict needs more seeds and the full box.
///
/// The advisor's threshold for it is 0.0205 ns (a pressed monolayer,
/// network factor [`MONOLAYER_NETWORK_FACTOR`]); on whole runs 0.0225 ns
/// failed in 1 of 16 (docs/accuracy.md, "Whole-run limits of the late
/// step").
///
/// A phase schedule (`integrator.early_dt_ns` = 0.04 above
/// `integrator.early_above_h_over_d` = 1.2, then this step) with the single
/// tangential spring costs 2.72× less than the paper's setting on the
/// reduced monolayer with every observable inside the noise (16 seeds),
/// but on the paper's box (3 seeds) it gives a measurably more ordered
/// monolayer (layer-1 IOF +0.17, docs/studies.md), so the presets keep
/// the fixed step and the MDR law.
///
/// On the paper's box this step itself moves the film (seeds 1 and 2: 16
/// and 23 more spheres in layer 1 than a converged BAOAB 0.005 ns run,
/// IOF +0.05 and +0.10; BAOAB 0.01 ns with rotational drag, seed 1: +8,
/// +0.017, like the paper's setting). Whether the preset should take
/// 0.01 ns, at no saving over the paper's setting, awaits three seeds of
/// each (docs/studies.md, "Full-box confirmation").
pub const RECOMMENDED_DT_NS: f64 = 0.02;

/// Time step of `recommended-bilayer` \[ns\]: BAOAB at 0.015 ns.
///
/// Two layers stiffen the late phase (network factor
/// [`MULTILAYER_NETWORK_FACTOR`]: the advisor's threshold is 0.0168 ns).
/// Measured on the reduced bilayer (0.3 µm box, coverage 2: 83 spheres,
/// 8 seeds; docs/accuracy.md): at the monolayer's 0.02 ns the late phase
/// (h/d 0.05–0.5) runs at a median kinetic temperature of 240–540 K per
/// run and one film of eight lifts off the substrate at the end; at
/// 0.015 ns at 22–31 K (the paper's explicit Euler at 0.01 ns: 73–128 K).
pub const RECOMMENDED_BILAYER_DT_NS: f64 = 0.015;

/// A named scene.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Name on the command line (`paper-monolayer`…).
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    make: fn() -> SceneFile,
}

impl Preset {
    /// The preset's full scene.
    #[must_use]
    pub fn scene(&self) -> SceneFile {
        (self.make)()
    }
}

/// Every preset, in the order `dryfilm presets` lists them.
pub const PRESETS: [Preset; 4] = [
    Preset {
        name: "paper-monolayer",
        description:
            "the paper's coverage 1.0: 841 spheres (d = 50 nm), 1.35 um box, explicit Euler, dt = 0.01 ns, 15 us",
        make: SceneFile::paper_monolayer,
    },
    Preset {
        name: "paper-bilayer",
        description:
            "the paper's coverage 2.0: 1683 spheres (d = 50 nm), 1.35 um box, explicit Euler, dt = 0.01 ns, 15 us",
        make: SceneFile::paper_bilayer,
    },
    Preset {
        name: "recommended-monolayer",
        description: "paper-monolayer physics + rotational drag, BAOAB at dt = 0.02 ns",
        make: recommended_monolayer,
    },
    Preset {
        name: "recommended-bilayer",
        description: "paper-bilayer physics + rotational drag, BAOAB at dt = 0.015 ns",
        make: recommended_bilayer,
    },
];

/// The preset called `name`; the error lists the known names.
pub fn preset(name: &str) -> Result<SceneFile> {
    PRESETS.iter().find(|p| p.name == name).map(Preset::scene).ok_or_else(|| {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        Error::invalid_value("preset", format!("`{name}`"), format!("one of {}", names.join(", ")))
    })
}

fn recommended(mut s: SceneFile, name: &str, what: &str, dt_ns: f64) -> SceneFile {
    s.name = name.into();
    s.description = format!("{what} with rotational drag, BAOAB at dt = {dt_ns} ns");
    s.forces.drag.rotational = true;
    s.integrator = sf::IntegratorSection { scheme: sf::SchemeName::Baoab, dt_ns, ..sf::IntegratorSection::default() };
    s.output.directory = format!("output/{name}");
    s
}

/// `recommended-monolayer`: [`SceneFile::paper_monolayer`] with rotational
/// drag, BAOAB at dt = [`RECOMMENDED_DT_NS`].
#[must_use]
pub fn recommended_monolayer() -> SceneFile {
    recommended(
        SceneFile::paper_monolayer(),
        "recommended-monolayer",
        "paper monolayer (coverage 1.0)",
        RECOMMENDED_DT_NS,
    )
}

/// `recommended-bilayer`: [`SceneFile::paper_bilayer`] with rotational drag,
/// BAOAB at dt = [`RECOMMENDED_BILAYER_DT_NS`].
#[must_use]
pub fn recommended_bilayer() -> SceneFile {
    recommended(
        SceneFile::paper_bilayer(),
        "recommended-bilayer",
        "paper bilayer (coverage 2.0)",
        RECOMMENDED_BILAYER_DT_NS,
    )
}

/// The force laws of a scene file, each `None` when switched off.
#[derive(Debug, Clone)]
pub struct FilmLaws {
    /// Sphere–sphere: Hertz–Mindlin contact, capillary bridges.
    pub pair: FilmPair,
    /// Sphere–sphere DLVO (the radial fast path).
    pub radial: FilmRadial,
    /// Sphere–substrate: Hertz–Mindlin contact, capillary bridge, DLVO.
    pub wall: FilmWall,
    /// Vertical capillary force.
    pub vertical: Option<VerticalCapillary>,
    /// Lateral immersion force.
    pub lateral: Option<LateralCapillary>,
}

/// The force laws of `scene` (validated), in SI.
pub fn laws(scene: &SceneFile) -> Result<FilmLaws> {
    let f = &scene.forces;
    let sphere = scene.materials.sphere.to_material()?;
    let substrate = scene.materials.substrate.to_material()?;
    let c = &f.contact;
    let tangential = match c.tangential {
        sf::TangentialModel::Mdr => TangentialModel::Mdr,
        sf::TangentialModel::EnergyConserving => TangentialModel::EnergyConserving,
        sf::TangentialModel::Displacement => TangentialModel::Displacement,
    };
    // the friction of contacts with a dry member, where `[forces.dry]` sets it apart
    let dry = &f.dry;
    let dry_mu = |set: Option<f64>, wet: f64| if dry.enabled { set.unwrap_or(wet) } else { wet };
    let (contact, contact_wall) = if c.enabled {
        (
            Some(
                HertzMindlin::from_materials(&sphere, &sphere, c.restitution, c.friction_sphere)?
                    .with_tangential_model(tangential)
                    .with_dry_friction(dry_mu(dry.friction_sphere, c.friction_sphere))?,
            ),
            Some(
                HertzMindlinWall::from_materials(&sphere, &substrate, c.restitution_substrate, c.friction_substrate)?
                    .with_tangential_model(tangential)
                    .with_dry_friction(dry_mu(dry.friction_substrate, c.friction_substrate))?,
            ),
        )
    } else {
        (None, None)
    };
    let d = &f.dlvo;
    let (dlvo, dlvo_wall) = if d.enabled {
        let solvent = scene.solvent()?;
        let params = DlvoParams {
            electrolyte: Electrolyte::in_solvent(
                d.electrolyte_mol_per_l,
                d.valency,
                d.relative_permittivity,
                &solvent,
            )?,
            particle_zeta: vec![d.zeta()],
            substrate_zeta: d.substrate_zeta(),
            hamaker: d.hamaker_j,
            hamaker_substrate: d.hamaker_substrate_j,
            h_min: d.h_min(),
            form: match d.vdw_form {
                sf::VdwForm::SmallGap => VdwForm::SmallGap,
                sf::VdwForm::Hamaker => VdwForm::Hamaker,
            },
            tolerance: d.tolerance,
        };
        let (mut pair, mut wall) = (params.pair()?, params.wall()?);
        let y = &f.dry;
        if y.no_double_layer_on() {
            pair.0 = pair.0.wet_only(true);
            wall.0 = wall.0.wet_only(true);
        }
        if y.van_der_waals_on() {
            pair.1 = pair.1.with_dry(y.hamaker_j, y.h_min())?;
            wall.1 = wall.1.with_dry(y.hamaker_substrate_j, y.h_min())?;
        }
        (Some(pair), Some(wall))
    } else {
        (None, None)
    };
    let k = &f.capillary;
    let (bridge, bridge_wall) = if f.dry.bridges_on() && k.enabled {
        let volume = match f.dry.bridge_volume() {
            Some(v) => BridgeVolume::Fixed(v),
            None => BridgeVolume::Kelvin {
                relative_humidity: f.dry.relative_humidity,
                temperature: scene.solvent()?.temperature,
            },
        };
        let r_max = scene.max_radius();
        (
            Some(CapillaryBridge::new(k.surface_tension(), k.contact_angle(), volume, r_max)?),
            Some(CapillaryBridgeWall::new(k.surface_tension(), k.contact_angle(), volume, r_max)?),
        )
    } else {
        (None, None)
    };
    let q = k.inverse_capillary_length();
    let params = CapillaryParams::new(k.surface_tension(), k.contact_angle())?.with_closure(match k.closure {
        sf::Closure::Flat => Closure::FlatFilm,
        sf::Closure::K0 => Closure::K0 { q },
    })?;
    let vertical = (k.enabled && k.vertical).then(|| VerticalCapillary::new(params));
    let lateral = if k.enabled && k.lateral {
        let law = match k.lateral_law {
            sf::LateralLaw::InverseDistance => LateralLaw::InverseDistance,
            sf::LateralLaw::BesselK1 => LateralLaw::BesselK1 { q },
        };
        let screening = match k.screening {
            sf::Screening::Symmetric => Screening::Symmetric,
            sf::Screening::OneSided => Screening::OneSided,
        };
        Some(
            LateralCapillary::new(params)
                .with_law(law)?
                .with_screening(screening)
                .with_rebuild_threshold(k.lateral_rebuild_threshold)?,
        )
    } else {
        None
    };
    Ok(FilmLaws {
        pair: (contact, bridge),
        radial: dlvo,
        wall: (contact_wall, bridge_wall, dlvo_wall),
        vertical,
        lateral,
    })
}

/// The thermostat of `scene`: drag, rotational drag, noise and solvent, and
/// the air of dry spheres (`[forces.dry]`, at the solvent's temperature).
pub fn langevin(scene: &SceneFile) -> Result<Langevin> {
    let solvent = scene.solvent()?;
    let dry = &scene.forces.dry;
    let l = Langevin {
        solvent,
        brownian: scene.forces.brownian.enabled,
        drag: scene.forces.drag.enabled,
        rotational: scene.forces.drag.rotational,
        dry_medium: if dry.air_drag_on() { Some(dry.air(solvent.temperature)?) } else { None },
    };
    l.validate()?;
    Ok(l)
}

/// The integrator of `scene` (scheme and [`langevin`]).
pub fn integrator(scene: &SceneFile) -> Result<AnyIntegrator> {
    let langevin = langevin(scene)?;
    let scheme: Scheme = scene.integrator.scheme.as_str().parse()?;
    AnyIntegrator::try_new(scheme, langevin)
}

/// The initial spheres of `scene`: the random film packing of
/// `[particles.random]` or the explicit `[[particles.sphere]]` list, at rest.
pub fn particles(scene: &SceneFile) -> Result<Particles> {
    particles_with_progress(scene, |_, _| {})
}

/// As [`particles`] (the same spheres), calling `progress(done, sweeps)`
/// after each Monte Carlo sweep of a random placement
/// ([`FilmPacking::place_with_progress`]); never called for an explicit list.
pub fn particles_with_progress(scene: &SceneFile, progress: impl FnMut(usize, usize)) -> Result<Particles> {
    let domain = scene.domain()?;
    let material = scene.materials.sphere.to_material()?;
    if let Some(r) = &scene.particles.random {
        let placed = FilmPacking::monodisperse(r.count, nm(r.radius_nm), nm(r.film_thickness_nm))
            .seed(r.seed)
            .sweeps(r.sweeps)
            .clearance(nm(r.clearance_nm))
            .place_with_progress(&domain, &material, progress)?;
        if r.species == 0 {
            return Ok(placed);
        }
        let mut p = Particles::with_capacity(placed.len());
        for (x, rad) in placed.pos().iter().zip(placed.radius()) {
            p.push_sphere(*x, *rad, &material, r.species)?;
        }
        return Ok(p);
    }
    let mut p = Particles::with_capacity(scene.particles.sphere.len());
    for s in &scene.particles.sphere {
        p.push_sphere(s.position(), s.radius(), &material, s.species)?;
    }
    Ok(p)
}

/// Network factor χ of a monolayer film's time-step check \[-\]: the
/// contact stiffness and damping of the advisor's stability probe are χ
/// times one contact's ([`AdvisorInput::network_factor`]).
///
/// The late phase of a drying monolayer is a layer pressed together by the
/// capillary forces: a triangular layer of loaded contacts. The highest
/// in-plane mode of a triangular lattice of equal central springs k has
/// ω² = 6k/m (at the zone-boundary M point: two of the three bond
/// directions stretched in antiphase), 3× the isolated pair's relative
/// coordinate (2k/m); a chain has 4k/m (χ = 2, the advisor's generic
/// [`dryfilm_integrate::advisor::NETWORK_FACTOR`]).
///
/// Measured on whole drying runs (docs/accuracy.md, "Whole-run limits of
/// the late step"; reduced monolayer, 41 spheres, 16 seeds each, BAOAB
/// after a 0.04 ns early step): 0.02 ns finished in every run, 0.0225 ns
/// failed in 1 of 16, 0.025 ns in 4 of 16, all in the late phase (h/d
/// 0.08–0.67). With χ = 2 the advisor's threshold was 0.0270 ns, above
/// those failures; with χ = 3 it is 0.0205 ns.
pub const MONOLAYER_NETWORK_FACTOR: f64 = 3.0;

/// Network factor χ of a film that deposits two or more layers \[-\]
/// ([`MONOLAYER_NETWORK_FACTOR`] for one): a sphere of the lower layer is
/// held by its six neighbours in the layer and three in the layer above
/// (close packing). The highest mode of a face-centred cubic lattice of
/// equal central springs has ω² = 8k/m (at the X point), 4× the isolated
/// pair's 2k/m.
///
/// Measured (docs/accuracy.md): the reduced bilayer (83 spheres, 8 seeds)
/// under BAOAB at 0.02 ns runs its late phase (h/d 0.05–0.5) at a median
/// kinetic temperature of 244–542 K per run (73–128 K under the paper's
/// explicit Euler at 0.01 ns, 22–31 K under BAOAB at 0.015 ns); with the
/// single tangential spring 11 of 32 such films end with < 10 % of their
/// spheres on the substrate (the whole film lifts off at h/d ≈ 0.03).
pub const MULTILAYER_NETWORK_FACTOR: f64 = 4.0;

/// The network factor of `scene`'s time-step check \[-\]:
/// [`MONOLAYER_NETWORK_FACTOR`] when its spheres fill one layer
/// ([`deposit_layers`]), else (two or more, or undefined)
/// [`MULTILAYER_NETWORK_FACTOR`].
#[must_use]
pub fn film_network_factor(scene: &SceneFile) -> f64 {
    if deposit_layers(scene) == Some(1) {
        MONOLAYER_NETWORK_FACTOR
    } else {
        MULTILAYER_NETWORK_FACTOR
    }
}

/// Margin on the deposit's height above which the early step of a phase
/// schedule is checked as isolated contacts \[-\]: `integrator.early_above_h_over_d`
/// ≥ this × [`deposit_height_over_d`]. Below it the falling interface
/// reaches the deposit while the early step is still in use and presses
/// its contacts like the late phase's, so the early step is checked
/// against the late step's limits ([`early_advisor_input`]).
///
/// Measured (docs/accuracy.md, BAOAB 0.04 ns early, 16 seeds): the
/// reduced monolayer (deposit height 1 d) fails in 16 of 16 runs with the
/// switch at h/d 1.0 (at h/d 1.04–1.08) and finishes in 16 of 16 at 1.1
/// and 1.2; the reduced bilayer (1.82 d) fails in 4 of the first 4 runs
/// with the switch at 1.2 (at h/d 1.9–2.0).
pub const EARLY_DEPOSIT_MARGIN: f64 = 1.2;

/// Number of close-packed layers `scene`'s spheres fill: ⌈coverage⌉ ≥ 1,
/// with the coverage of [`dryfilm_analysis::coverage`] (Σ 2√3 rᵢ² over
/// the box's area: 0.9991 for the paper's monolayer, 841 spheres in
/// 1.35 µm, so one layer; 1.9993 for its bilayer, two). A coverage that is
/// whole up to rounding (1e-9) fills that many layers. `None` without
/// spheres, with a non-positive radius or box.
#[must_use]
pub fn deposit_layers(scene: &SceneFile) -> Option<u32> {
    let area = nm(scene.domain.lx_nm) * nm(scene.domain.ly_nm);
    let c = match &scene.particles.random {
        Some(r) => dryfilm_analysis::coverage(std::iter::repeat_n(nm(r.radius_nm), r.count), area),
        None => dryfilm_analysis::coverage(scene.particles.sphere.iter().map(|s| s.radius()), area),
    }
    .ok()?;
    (c > 0.0 && c.is_finite()).then(|| (c * (1.0 - 1e-9)).ceil().clamp(1.0, u32::MAX as f64) as u32)
}

/// Height of the final deposit of `scene`'s spheres over the reference
/// diameter d \[-\]: [`deposit_layers`] n close-packed layers stacked as
/// in hcp, 1 + (n − 1)·√(2/3) (1 for the paper's monolayer, 1.82 for its
/// bilayer). NaN when the layer count is undefined.
#[must_use]
pub fn deposit_height_over_d(scene: &SceneFile) -> f64 {
    deposit_layers(scene).map_or(f64::NAN, |n| 1.0 + f64::from(n - 1) * (2.0f64 / 3.0).sqrt())
}

/// True when `scene`'s phase schedule keeps its early step until the
/// falling interface reaches the deposit: `integrator.early_above_h_over_d`
/// below [`EARLY_DEPOSIT_MARGIN`] × [`deposit_height_over_d`] (or that
/// height undefined). False without a schedule.
#[must_use]
pub fn early_phase_reaches_deposit(scene: &SceneFile) -> bool {
    let Some(x) = scene.integrator.early_above_h_over_d else {
        return false;
    };
    let above = EARLY_DEPOSIT_MARGIN * deposit_height_over_d(scene);
    above.is_nan() || x < above
}

/// The time-step advisor's view of `scene` (mean radius, its materials and
/// restitution, reference load 2πγr, the network factor of its deposit,
/// [`film_network_factor`]).
pub fn advisor_input(scene: &SceneFile) -> Result<AdvisorInput> {
    let r = 0.5 * scene.diameter();
    let sphere = scene.materials.sphere.to_material()?;
    let substrate = scene.materials.substrate.to_material()?;
    let gamma = scene.forces.capillary.surface_tension();
    Ok(AdvisorInput {
        substrate: Some(substrate),
        restitution: Some(scene.forces.contact.restitution),
        load: ContactLoad::Force(2.0 * std::f64::consts::PI * gamma * r),
        network_factor: film_network_factor(scene),
        ..AdvisorInput::new(sphere, r)
    })
}

/// The time-step advisor's view of the early phase of `scene`'s step
/// schedule (`integrator.early_dt_ns`, used while h/d is above
/// `integrator.early_above_h_over_d`).
///
/// When the switch lies at least [`EARLY_DEPOSIT_MARGIN`] × the deposit's
/// height ([`deposit_height_over_d`]) above the substrate (not
/// [`early_phase_reaches_deposit`]):
/// [`advisor_input`] (the capillary load 2πγr, carried by the spheres the
/// falling interface sweeps down) with isolated contacts, network factor
/// χ = 1: the spheres are suspended (volume fraction ≈ 0.2 in the paper's
/// film) and no layer of loaded contacts has formed on the substrate yet.
/// Below it, [`advisor_input`] itself (χ = [`film_network_factor`]): the
/// interface reaches the deposit during the early phase. The jammed
/// packing of docs/accuracy.md, whose measured limit lies below the χ = 1
/// threshold, is a late state.
pub fn early_advisor_input(scene: &SceneFile) -> Result<AdvisorInput> {
    let late = advisor_input(scene)?;
    Ok(if early_phase_reaches_deposit(scene) { late } else { AdvisorInput { network_factor: 1.0, ..late } })
}

/// Builds the simulation of `scene` (validated first): particles, box,
/// interface, every switched-on force, integrator, dt, noise seed
/// (`run.seed`) and threads (`run.threads`). The time-step advisor checks
/// dt: a dt beyond a stability limit is an [`Error::TimeStep`], accuracy
/// warnings land in [`Simulation::warnings`].
pub fn build(scene: &SceneFile) -> Result<FilmSim> {
    build_with_progress(scene, |_, _| {})
}

/// As [`build`] (the same simulation), reporting the placement's progress
/// as [`particles_with_progress`] does.
pub fn build_with_progress(scene: &SceneFile, progress: impl FnMut(usize, usize)) -> Result<FilmSim> {
    scene.validate()?;
    let p = particles_with_progress(scene, progress)?;
    crate::validate::check_scene_particles(scene, &p).into_result()?;
    build_with(scene, p)
}

/// As [`build`] with the given `particles` instead of the scene's (the scene
/// is validated, the particles are not: they may be a running state, e.g.
/// a checkpoint's; check an initial state with
/// [`crate::validate::check_scene_particles`]).
pub fn build_with(scene: &SceneFile, particles: Particles) -> Result<FilmSim> {
    crate::scene_file::FilmScene::from_file_with(scene, particles)?.build()
}

/// Rebuilds the simulation of `scene` around the state of checkpoint `c`
/// (written by a run of the same scene): the scene is built with the
/// checkpoint's particles in place of its placement, then
/// [`Simulation::restore`] takes over the state. A run that continues from
/// a checkpoint this way is bit-identical to any other continuation through
/// this function from the same checkpoint (the `dryfilm` command line
/// reloads its own periodic checkpoints this way, so `dryfilm resume`
/// reproduces the original run exactly).
///
/// The checkpoint is lossless ([`Simulation::restore`]): the continuation
/// is also bit-identical to the run that wrote the checkpoint, had it not
/// stopped there. The lateral force's visibility list (with
/// `forces.capillary.lateral_rebuild_threshold` > 0) travels in the
/// checkpoint's many-body state; a checkpoint of file format 1, which has
/// none, restores with a fresh visibility search.
pub fn restore(scene: &SceneFile, c: &FilmCheckpoint) -> Result<FilmSim> {
    let mut sim = build_with(scene, c.particles.clone())?;
    sim.restore(c)?;
    Ok(sim)
}

/// When a run of a scene stops: at `run.end_time_us` and/or when h/d falls
/// to `run.stop_at_h_over_d`, whichever comes first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRule {
    /// End time \[s\].
    pub end_time: Option<f64>,
    /// h/d to stop at \[-\].
    pub h_over_d: Option<f64>,
}

impl StopRule {
    /// The stop rule of `scene`.
    #[must_use]
    pub fn of(scene: &SceneFile) -> Self {
        Self { end_time: scene.end_time(), h_over_d: scene.run.stop_at_h_over_d }
    }

    /// True when a run at `time` \[s\] with step `dt` \[s\] and film thickness
    /// ratio `h_over_d` \[-\] is done (the step closest to the end time from
    /// below or on it ends the run, as in [`Simulation::run_to_time`]).
    #[must_use]
    pub fn reached(&self, time: f64, dt: f64, h_over_d: f64) -> bool {
        self.end_time.is_some_and(|t| time + 0.5 * dt >= t || dt == 0.0) || self.h_over_d.is_some_and(|x| h_over_d <= x)
    }

    /// The step count at which the end time is reached with step `dt` \[s\]
    /// (`None` without an end time); for progress estimates.
    #[must_use]
    pub fn end_step(&self, dt: f64) -> Option<u64> {
        self.end_time.map(|t| if dt > 0.0 { (t / dt - 0.5).ceil().max(0.0) as u64 } else { 0 })
    }

    /// As [`end_step`](Self::end_step) with `scene`'s step schedule: its
    /// early step (`integrator.early_dt_ns`) up to the switch, found from
    /// the interface law (a film thinning monotonically), then its dt; for
    /// progress estimates. `None` without an end time.
    #[must_use]
    pub fn end_step_of(&self, scene: &SceneFile) -> Option<u64> {
        let (t_end, dt) = (self.end_time?, scene.dt());
        let (Some((dte, x)), Ok(law)) = (scene.early_dt(), scene.interface_law()) else {
            return self.end_step(dt);
        };
        let d = scene.diameter();
        // after step k the time is k·dte while the early step lasts
        let above = |k: u64| law.height(k as f64 * dte) / d > x;
        let all_early = self.end_step(dte)?;
        if !above(0) {
            return self.end_step(dt);
        }
        if above(all_early) {
            return Some(all_early);
        }
        // the first step after which h/d ≤ x: above(lo), !above(hi)
        let (mut lo, mut hi) = (0, all_early);
        while hi - lo > 1 {
            let m = lo + (hi - lo) / 2;
            if above(m) {
                lo = m;
            } else {
                hi = m;
            }
        }
        let t_switch = hi as f64 * dte;
        Some(hi + ((t_end - t_switch) / dt - 0.5).ceil().max(0.0) as u64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small(mut s: SceneFile) -> SceneFile {
        s.domain.lx_nm = 300.0;
        s.domain.ly_nm = 300.0;
        s.particles.random.as_mut().unwrap().count = 30;
        s
    }

    #[test]
    fn every_preset_parses_back_and_builds_reduced() {
        for p in PRESETS {
            let s = p.scene();
            assert_eq!(s.name, p.name);
            let back = SceneFile::from_toml_str(&s.to_toml_string().unwrap()).unwrap();
            assert_eq!(back, s);
            let mut sim = build(&small(s)).unwrap();
            sim.run_steps(5).unwrap();
        }
        assert!(preset("nope").unwrap_err().to_string().contains("paper-monolayer"));
    }

    #[test]
    fn switches_remove_laws() {
        let mut s = SceneFile::paper_monolayer();
        s.forces.dlvo.enabled = false;
        s.forces.capillary.lateral = false;
        let l = laws(&s).unwrap();
        assert!(l.pair.0.is_some() && l.radial.is_none() && l.wall.2.is_none());
        assert!(l.vertical.is_some() && l.lateral.is_none());
    }

    #[test]
    fn dry_keys_reach_the_laws() {
        let mut s = SceneFile::paper_bilayer();
        let l = laws(&s).unwrap();
        let (dl, vdw) = l.radial.as_ref().unwrap();
        let (dlw, vdww) = l.wall.2.as_ref().unwrap();
        assert!(dl.is_wet_only() && dlw.is_wet_only());
        assert_eq!(vdw.dry(), Some((6.5e-20, nm(0.165))));
        assert_eq!(vdww.dry(), Some((6.5e-20, nm(0.165))));
        let kelvin = BridgeVolume::Kelvin { relative_humidity: 0.5, temperature: 293.15 };
        let (b, bw) = (l.pair.1.unwrap(), l.wall.1.unwrap());
        assert!((b.volume_rule(), bw.volume_rule()) == (kelvin, kelvin));
        assert!(
            (b.surface_tension() - 72.75e-3).abs() < 1e-15 && (b.contact_angle() - 60f64.to_radians()).abs() < 1e-15
        );
        assert_eq!(l.pair.0.unwrap().tangential_model(), TangentialModel::Mdr);
        assert_eq!(l.wall.0.unwrap().tangential_model(), TangentialModel::Mdr);
        let air = langevin(&s).unwrap().dry_medium.unwrap();
        assert_eq!((air.viscosity, air.temperature), (1.81e-5, 293.15));
        assert!((air.mean_free_path / 68e-9 - 1.0).abs() < 1e-15);
        // each switch alone
        s.forces.dry.bridge_volume_nm3 = Some(40.0);
        s.forces.dry.air_mean_free_path_nm = 100.0;
        let l = laws(&s).unwrap();
        assert!(l.pair.1.unwrap().volume_rule() == BridgeVolume::Fixed(40e-27));
        assert!((langevin(&s).unwrap().dry_medium.unwrap().mean_free_path / 100e-9 - 1.0).abs() < 1e-15);
        s.forces.dry.bridges = false;
        s.forces.dry.air_drag = false;
        let l = laws(&s).unwrap();
        assert!(l.pair.1.is_none() && l.wall.1.is_none() && langevin(&s).unwrap().dry_medium.is_none());
        assert!(l.radial.as_ref().unwrap().0.is_wet_only());
        s.forces.dry.no_double_layer = false;
        s.forces.dry.van_der_waals = false;
        let l = laws(&s).unwrap();
        assert!(!l.radial.as_ref().unwrap().0.is_wet_only() && l.radial.as_ref().unwrap().1.dry().is_none());
        // the master switch: the laws before the dry state existed
        let mut s = SceneFile::paper_bilayer();
        s.forces.dry.enabled = false;
        let l = laws(&s).unwrap();
        let (dl, vdw) = l.radial.as_ref().unwrap();
        assert!(l.pair.1.is_none() && l.wall.1.is_none() && !dl.is_wet_only() && vdw.dry().is_none());
        assert!(!l.wall.2.as_ref().unwrap().0.is_wet_only() && l.wall.2.as_ref().unwrap().1.dry().is_none());
        assert!(langevin(&s).unwrap().dry_medium.is_none());
        // bridges need the capillary section's liquid
        let mut s = SceneFile::paper_bilayer();
        s.forces.capillary.enabled = false;
        assert!(laws(&s).unwrap().pair.1.is_none());
        for (name, model) in
            [("energy-conserving", TangentialModel::EnergyConserving), ("displacement", TangentialModel::Displacement)]
        {
            let mut s = SceneFile::paper_bilayer();
            s.forces.contact.tangential = match name {
                "energy-conserving" => sf::TangentialModel::EnergyConserving,
                _ => sf::TangentialModel::Displacement,
            };
            assert_eq!(laws(&s).unwrap().pair.0.unwrap().tangential_model(), model);
        }
    }

    #[test]
    fn dry_friction_keys_reach_the_contact_laws() {
        // not set: one friction for wet and dry contacts (the paper's)
        let s = SceneFile::paper_bilayer();
        let l = laws(&s).unwrap();
        let (p, w) = (l.pair.0.unwrap(), l.wall.0.unwrap());
        assert_eq!((p.friction(), p.dry_friction(), w.friction(), w.dry_friction()), (0.2, 0.2, 0.02, 0.02));
        // set apart
        let mut s = SceneFile::paper_bilayer();
        s.forces.contact.friction_sphere = 0.0;
        s.forces.dry.friction_sphere = Some(0.2);
        s.forces.dry.friction_substrate = Some(0.5);
        let l = laws(&s).unwrap();
        let (p, w) = (l.pair.0.unwrap(), l.wall.0.unwrap());
        assert_eq!((p.friction(), p.dry_friction(), w.friction(), w.dry_friction()), (0.0, 0.2, 0.02, 0.5));
        // without the dry laws there is no dry contact: the keys do nothing
        s.forces.dry.enabled = false;
        let p = laws(&s).unwrap().pair.0.unwrap();
        assert_eq!((p.friction(), p.dry_friction()), (0.0, 0.0));
    }

    #[test]
    fn scene_key_reaches_the_lateral_force() {
        let mut s = SceneFile::paper_monolayer();
        assert_eq!(
            laws(&s).unwrap().lateral.unwrap().rebuild_threshold(),
            dryfilm_capillary::RECOMMENDED_REBUILD_THRESHOLD
        );
        s.forces.capillary.lateral_rebuild_threshold = 0.0;
        assert_eq!(laws(&s).unwrap().lateral.unwrap().rebuild_threshold(), 0.0);
        s.forces.capillary.lateral_rebuild_threshold = -1.0;
        assert!(laws(&s).is_err());
    }

    /// The reduced monolayer with BAOAB at 0.01 ns.
    fn baoab(mut s: SceneFile) -> SceneFile {
        s.integrator.scheme = sf::SchemeName::Baoab;
        s.integrator.dt_ns = 0.01;
        s
    }

    fn state_bits(sim: &FilmSim) -> Vec<u64> {
        let p = sim.particles();
        let v = p.pos().iter().chain(p.vel()).chain(p.omega()).flat_map(|v| [v.x, v.y, v.z]);
        v.chain([sim.time(), sim.dt()]).map(f64::to_bits).collect()
    }

    #[test]
    fn early_step_switches_at_its_h_over_d_and_resumes_bit_identically() {
        // h(t) = h0 − v t (150 nm, 10 mm/s); the threshold sits half a step
        // between two early steps, so rounding cannot move the switch
        let (h0, v, x) = (150e-9, 0.01, 2.989998);
        let (dte, dt, t_end) = (2e-11, 1e-11, 1e-7);
        let mut s = baoab(small(SceneFile::paper_monolayer()));
        s.integrator.early_dt_ns = Some(0.02);
        s.integrator.early_above_h_over_d = Some(x);
        s.run.end_time_us = Some(0.1);
        let d = s.diameter();
        assert!((d / 50e-9 - 1.0).abs() < 1e-15);
        // the closed form: after early step k the time is k·dte, so the
        // switch follows step k_s = ⌈(h0 − x d)/(v dte)⌉; then j steps of dt
        // to the step closest to t_end
        let k_s = ((h0 - x * d) / (v * dte)).ceil() as u64;
        let j = ((t_end - k_s as f64 * dte) / dt - 0.5).ceil() as u64;
        assert_eq!((k_s, j), (2501, 4998));
        let stop = StopRule::of(&s);
        assert_eq!(stop.end_step_of(&s), Some(k_s + j));
        let mut sim = build(&s).unwrap();
        assert!((sim.dt() / dte - 1.0).abs() < 1e-15);
        let mut switched_at = None;
        let mut checkpoints = Vec::new();
        while !stop.reached(sim.time(), sim.dt(), sim.h_over_d()) {
            let before = sim.h_over_d();
            sim.step().unwrap();
            let n = sim.step_count();
            if switched_at.is_none() && (sim.dt() / dt - 1.0).abs() < 1e-15 {
                switched_at = Some(n);
                assert!(before > x && sim.h_over_d() <= x, "h/d {before} -> {} at step {n}", sim.h_over_d());
                assert_eq!(sim.dt_epoch(), (n, sim.time()));
            }
            if n + 10 == k_s || n == k_s + 10 {
                checkpoints.push(sim.checkpoint());
            }
        }
        assert_eq!(switched_at, Some(k_s));
        assert_eq!(sim.step_count(), k_s + j);
        let t_closed = k_s as f64 * dte + j as f64 * dt;
        assert!((sim.time() - t_closed).abs() < 1e-12 * t_closed, "{} vs {t_closed}", sim.time());
        // the checkpoint after the switch carries its epoch
        assert_eq!(checkpoints[0].dt_epoch, (0, 0.0));
        assert_eq!(checkpoints[1].dt_epoch.0, k_s);
        // a restart from before and from after the switch ends bit-identically
        for c in &checkpoints {
            let mut r = restore(&s, c).unwrap();
            while !stop.reached(r.time(), r.dt(), r.h_over_d()) {
                r.step().unwrap();
            }
            assert_eq!(r.step_count(), sim.step_count());
            assert_eq!(state_bits(&r), state_bits(&sim), "restart from step {}", c.step);
        }
    }

    #[test]
    fn without_a_schedule_time_is_step_times_dt_and_an_inactive_one_changes_nothing() {
        let s = baoab(small(SceneFile::paper_monolayer()));
        let mut a = build(&s).unwrap();
        a.run_steps(300).unwrap();
        // the time of a run without dt change, bit for bit the n·dt of before
        assert_eq!(a.time().to_bits(), (300.0 * s.dt()).to_bits());
        assert_eq!(a.dt_epoch(), (0, 0.0));
        // a threshold above the starting h/d = 3: the early step never runs
        let mut s2 = s.clone();
        s2.integrator.early_dt_ns = Some(0.02);
        s2.integrator.early_above_h_over_d = Some(4.0);
        let mut b = build(&s2).unwrap();
        b.run_steps(300).unwrap();
        assert_eq!(state_bits(&a), state_bits(&b));
        assert_eq!(b.checkpoint().dt_epoch, (0, 0.0));
    }

    #[test]
    fn set_dt_recomputes_the_integrator_coefficients() {
        // BAOAB caches exp(−γ dt) per sphere: a run switched to 0.02 ns at
        // step 0 must be the run built at 0.02 ns, bit for bit
        let s = baoab(small(SceneFile::paper_monolayer()));
        let mut s2 = s.clone();
        s2.integrator.dt_ns = 0.02;
        let mut a = build(&s).unwrap();
        a.set_dt(s2.dt()).unwrap();
        let mut b = build(&s2).unwrap();
        a.run_steps(200).unwrap();
        b.run_steps(200).unwrap();
        assert_eq!(state_bits(&a), state_bits(&b));
        assert!(a.set_dt(-1.0).is_err() && a.set_dt(f64::NAN).is_err());
    }

    #[test]
    fn the_advisor_checks_the_early_step() {
        let mut s = baoab(small(SceneFile::paper_monolayer()));
        // one Hertz contact under 2πγr: 2/ω_n = 0.052 ns undamped; BAOAB
        // with the e = 0.5 dashpot is stable below 0.0419 ns for an
        // isolated contact (χ = 1, the early phase), 0.0270 ns for a
        // chain (χ = 2: twice the stiffness and damping), 0.0205 ns for
        // the triangular layer of the late step (χ = 3)
        s.integrator.early_dt_ns = Some(0.045);
        s.integrator.early_above_h_over_d = Some(1.2);
        match build(&s) {
            Err(Error::TimeStep { dt, limit, reason }) => {
                assert!((dt / 4.5e-11 - 1.0).abs() < 1e-12, "{dt}");
                assert!(reason.starts_with("early step"), "{reason}");
                // the isolated contact's limit, not the chain's
                assert!(limit > 0.027e-9 * 2f64.sqrt() * 0.99 && limit < 4.5e-11, "{limit}");
            }
            Err(e) => panic!("expected a TimeStep error, got {e}"),
            Ok(_) => panic!("expected a TimeStep error, the build passed"),
        }
        // 0.04 ns passes the early check, and as the late step it would not
        s.integrator.early_dt_ns = Some(0.04);
        let sim = build(&s).unwrap();
        assert!(sim.warnings().iter().any(|w| w.starts_with("early step: ")));
        s.integrator.early_dt_ns = None;
        s.integrator.early_above_h_over_d = None;
        s.integrator.dt_ns = 0.04;
        assert!(matches!(build(&s), Err(Error::TimeStep { .. })));
    }

    #[test]
    fn deposit_height_counts_close_packed_layers() {
        let sqrt23 = (2.0f64 / 3.0).sqrt();
        // the paper's boxes: 841 spheres fill one close-packed layer (coverage 0.9991), 1683 two (1.9993)
        assert_eq!(deposit_height_over_d(&SceneFile::paper_monolayer()), 1.0);
        let two = deposit_height_over_d(&SceneFile::paper_bilayer());
        assert!((two - (1.0 + sqrt23)).abs() < 1e-15, "{two}");
        // a third of a layer still sits on the substrate; 2.5 layers stack three high
        let mut s = SceneFile::paper_monolayer();
        s.particles.random.as_mut().unwrap().count = 280;
        assert_eq!(deposit_height_over_d(&s), 1.0);
        s.particles.random.as_mut().unwrap().count = 2103;
        assert!((deposit_height_over_d(&s) - (1.0 + 2.0 * sqrt23)).abs() < 1e-15);
        assert_eq!(deposit_layers(&s), Some(3));
        s.particles.random.as_mut().unwrap().count = 0;
        assert!(deposit_height_over_d(&s).is_nan());
        assert_eq!(deposit_layers(&s), None);
    }

    #[test]
    fn an_early_phase_that_reaches_the_deposit_is_checked_as_the_late_step() {
        let mut s = baoab(small(SceneFile::paper_monolayer()));
        s.integrator.early_dt_ns = Some(0.04);
        // the switch at 1.2 d above a one-layer deposit: isolated contacts (χ = 1)
        s.integrator.early_above_h_over_d = Some(1.2);
        assert!(!early_phase_reaches_deposit(&s));
        assert_eq!(early_advisor_input(&s).unwrap().network_factor, 1.0);
        assert!(build(&s).is_ok());
        // at 1.0 d the interface presses the layer while the early step lasts
        // (measured: 16 of 16 runs of the reduced monolayer failed at h/d 1.04–1.08)
        s.integrator.early_above_h_over_d = Some(1.0);
        assert_eq!(early_advisor_input(&s).unwrap().network_factor, MONOLAYER_NETWORK_FACTOR);
        match build(&s) {
            Err(Error::TimeStep { limit, reason, .. }) => {
                assert!(reason.starts_with("early step"), "{reason}");
                // the late step's limit (χ = 3), below the 0.0225 ns that failed on whole runs
                assert!(limit < 0.0225e-9 && limit > 0.02e-9, "{limit}");
            }
            Err(e) => panic!("expected a TimeStep error, got {e}"),
            Ok(_) => panic!("expected a TimeStep error, the build passed"),
        }
        // the bilayer's deposit is 1.82 d high: the monolayer's switch at 1.2 reaches it
        let mut b = baoab(SceneFile::paper_bilayer());
        b.integrator.early_dt_ns = Some(0.04);
        b.integrator.early_above_h_over_d = Some(1.2);
        assert_eq!(early_advisor_input(&b).unwrap().network_factor, MULTILAYER_NETWORK_FACTOR);
        b.integrator.early_above_h_over_d = Some(2.4);
        assert_eq!(early_advisor_input(&b).unwrap().network_factor, 1.0);
    }

    #[test]
    fn the_late_step_limit_lies_between_the_measured_stable_and_failing_steps() {
        // whole drying runs of the reduced monolayer (docs/accuracy.md): BAOAB's
        // late step 0.02 ns finished in every run, 0.0225 ns failed in 1 of 16
        let mut s = baoab(small(SceneFile::paper_monolayer()));
        s.integrator.dt_ns = 0.02;
        assert!(build(&s).is_ok());
        s.integrator.dt_ns = 0.0225;
        assert!(matches!(build(&s), Err(Error::TimeStep { .. })));
        // the reduced bilayer (83 spheres, two layers): 0.02 ns heated its late
        // phase to 240–540 K, 0.015 ns (the preset) did not
        let mut b = preset("recommended-bilayer").unwrap();
        (b.domain.lx_nm, b.domain.ly_nm) = (300.0, 300.0);
        b.particles.random.as_mut().unwrap().count = 83;
        assert_eq!(b.integrator.dt_ns, RECOMMENDED_BILAYER_DT_NS);
        assert!(build(&b).is_ok());
        b.integrator.dt_ns = 0.02;
        assert!(matches!(build(&b), Err(Error::TimeStep { .. })));
    }

    #[test]
    fn stop_rule_end_step() {
        let r = StopRule { end_time: Some(1e-9), h_over_d: None };
        assert_eq!(r.end_step(1e-11), Some(100));
        assert!(r.reached(100.0 * 1e-11, 1e-11, 1.0));
        assert!(!r.reached(98.0 * 1e-11, 1e-11, 1.0));
    }
}
