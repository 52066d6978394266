//! Time-step advisor: the time scales of a scene, the scheme's limits, a
//! recommended dt and a policy check of a given dt.
//!
//! For spheres of one size and material (optionally on a substrate of
//! another material) the advisor reports, for the sphere–sphere contact
//! (R* = r/2, m* = m/2) and the sphere–substrate contact (R* = r, m* = m):
//!
//! * the Hertz contact time at a reference impact speed v,
//!   t_c = 2.868 (m*²/(R* E*² v))^{1/5};
//! * the overlap of the stiffest state: the larger of the overlap at a
//!   reference load (δ given, or from a force F by Hertz:
//!   δ = (3F/(4E*√R*))^{2/3}) and the peak overlap of an elastic impact at
//!   v, δ_max = (15 m* v²/(16 E* √R*))^{2/5}, capped at
//!   [`MAX_OVERLAP_RATIO`] of the radius (with a note);
//! * there the normal stiffness k_n = 2E*√(R*δ), the normal frequency
//!   ω_n = √(k_n/m*) and the tangential one ω_t = √(k_t/m_t) with
//!   k_t = 8G*√(R*δ) and m_t = (2/7) m* (translation and rolling of solid
//!   spheres, I = 2/5 m r²), and 2/ω for the stiffest of them;
//! * the Voigt damping η_n = 2√(5/6) β √(k_n m*) with the damping ratio
//!   that gives the requested restitution for the clamped (no-attraction)
//!   contact of dryfilm-contact, β = `damping_ratio_clamped(e)`;
//!
//! for each force law that reports its stiffness
//! ([`dryfilm_core::Stiffness`], set through [`AdvisorInput::with_laws`])
//! the same oscillator with the law's stiffness and damping; and for the
//! spheres
//!
//! * the Rayleigh time T_R = π r √(ρ/G)/(0.1631ν + 0.8766);
//! * the momentum relaxation time τ = m/ξ, ξ = 6πμr;
//! * the scheme's free-particle limit ([`Integrator::stability_limit`]);
//! * for the Euler schemes with noise, the dt at which their kinetic
//!   temperature (kT/m)/(1 − ξdt/2m) reaches [`HEATING_RATIO`] times the
//!   bath's: dt = 2(1 − 1/1.5) m/ξ = (2/3) m/ξ;
//! * the scheme's linear-stability limit on each contact (and each
//!   reporting law) **in a chain of contacts**: the oscillator of stiffness
//!   χ k and damping χ c with the network factor χ = [`NETWORK_FACTOR`]
//!   ([`AdvisorInput::network_factor`]), with the integrator's drag,
//!   measured on the scheme's own code ([`crate::stability`]). The highest
//!   mode of a chain of equal contacts has ω² = 4k/m, twice that of an
//!   isolated pair's relative coordinate (2k/m): spheres held by loaded
//!   contacts on two sides are stiffer than one contact. Measured on whole
//!   runs (docs/accuracy.md): the isolated-contact limit lies above the
//!   largest stable dt of jammed and compressed packings (by up to 23 %);
//!   the chain limit lies below every measured limit.
//!
//! With [`AdvisorInput::air`] set (dry spheres: the engine gives a sphere
//! out of the liquid the air's slip-corrected drag, ξ_air ≈ 1.65e-12 kg/s
//! for r = 25 nm, 285× less than in water), the contact limits and the
//! free-particle limit are also computed with the air's drag, and the
//! smaller of wet and dry is used. The report always shows the dry values
//! (with [`dryfilm_core::Air::at_20c`] when `air` is `None`).
//!
//! ## Rule
//!
//! ```text
//! dt_rec = min( t_c/20, 0.2 T_R, 0.2 · 2/ω_max, 0.5 · each stability limit )
//! ```
//!
//! The first three are accuracy criteria ("soft": resolve a collision with
//! ≥ 20 steps, the DEM Rayleigh criterion, ≥ 10π steps per contact
//! oscillation); the others are stability limits ("hard": beyond them the
//! scheme diverges or chatters at the reference load). [`TimeStepReport::check`]
//! with [`DtPolicy::Error`] fails on a hard limit only and warns on soft
//! ones; [`DtPolicy::Warn`] warns on both; [`DtPolicy::Ignore`] says nothing.

use crate::stability::{oscillator_stability_limit, Oscillator};
use crate::{AnyIntegrator, Integrator, Langevin, Scheme};
use dryfilm_contact::formulas::DAMPING_PREFACTOR;
use dryfilm_contact::{damping_ratio_clamped, hertz_peak_overlap};
use dryfilm_core::error::{check_non_negative, check_positive, check_range};
use dryfilm_core::{
    Air, Body, Error, Material, PairForce, Particles, RadialForce, Result, Solvent, Stiffness, Vec3, WallForce,
};
use std::fmt;

/// Fraction of the Hertz contact time in the rule (20 steps per collision) \[-\].
pub const CONTACT_TIME_FRACTION: f64 = 1.0 / 20.0;
/// Fraction of the Rayleigh time in the rule \[-\].
pub const RAYLEIGH_FRACTION: f64 = 0.2;
/// Fraction of 2/ω of the stiffest contact mode in the rule \[-\].
pub const OMEGA_FRACTION: f64 = 0.2;
/// Safety fraction of the scheme's stability limits in the rule \[-\].
pub const STABILITY_FRACTION: f64 = 0.5;
/// Default network factor χ \[-\]: the stiffness and damping of a contact
/// in the stability probes are χ times those of one contact (a chain of
/// contacts: highest mode ω² = 4k/m against 2k/m for an isolated pair).
pub const NETWORK_FACTOR: f64 = 2.0;
/// Kinetic temperature of an Euler scheme, relative to the bath, at which
/// the advisor puts its heating limit \[-\] (their stationary ⟨v²⟩ is
/// (kT/m)/(1 − ξdt/2m), divergent at the free-particle limit 2m/ξ).
pub const HEATING_RATIO: f64 = 1.5;
/// Largest overlap / radius the advisor evaluates a contact at \[-\] (the
/// engine's default instability threshold, `Scene::max_overlap_ratio`).
pub const MAX_OVERLAP_RATIO: f64 = 0.25;

/// Reference load of the stiffest contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLoad {
    /// A given overlap δ \[m\] (the same for sphere–sphere and sphere–substrate).
    Overlap(f64),
    /// A given normal force F \[N\]; δ follows from Hertz for each contact type.
    Force(f64),
}

/// What to do when a dt exceeds a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DtPolicy {
    /// Report nothing.
    Ignore,
    /// Return a warning for every limit exceeded.
    #[default]
    Warn,
    /// Fail with [`Error::TimeStep`] when a stability ("hard") limit is
    /// exceeded; warn for accuracy ("soft") limits.
    Error,
}

/// The stiffnesses the scene's force laws report (see
/// [`AdvisorInput::with_laws`]); `None` where a law reports none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LawStiffness {
    /// The pair laws (the scene's `pair` slot) for two of the scene's spheres.
    pub pair: Option<Stiffness>,
    /// The radial laws (the `radial` slot) for two of the scene's spheres.
    pub radial: Option<Stiffness>,
    /// The wall laws (the `wall` slot) for one sphere.
    pub wall: Option<Stiffness>,
}

/// The scene as the advisor sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdvisorInput {
    /// Sphere material (density \[kg/m³\], E \[Pa\], ν \[-\]).
    pub material: Material,
    /// Substrate material; `None`: no sphere–substrate contact.
    pub substrate: Option<Material>,
    /// Sphere radius r \[m\] (for a polydisperse scene: the smallest).
    pub radius: f64,
    /// Sphere mass \[kg\]; `None`: ρ·4/3 π r³.
    pub mass: Option<f64>,
    /// Reference impact speed for the Hertz contact time and the impact
    /// overlap \[m/s\].
    pub reference_speed: f64,
    /// Reference load for the contact stiffness.
    pub load: ContactLoad,
    /// Coefficient of restitution of the contact damping in the stability
    /// estimate, in (0, 1]; `None`: elastic contact (no Voigt damping).
    pub restitution: Option<f64>,
    /// Network factor χ ≥ 1 of the stability probes \[-\] (default
    /// [`NETWORK_FACTOR`]; 1: an isolated contact).
    pub network_factor: f64,
    /// The medium of dry spheres (out of the liquid); `None`: the scene has
    /// no dry spheres (or the engine gives them the liquid's drag).
    pub air: Option<Air>,
    /// Stiffnesses reported by the scene's laws.
    pub laws: LawStiffness,
}

impl AdvisorInput {
    /// Spheres of `material` and radius `radius` \[m\] on a substrate of the
    /// same material, mass from the density, elastic contacts, with the
    /// reference speed 1 m/s and reference force 10 nN (set them to suit the
    /// scene), network factor [`NETWORK_FACTOR`], no dry spheres, no law
    /// stiffnesses.
    #[must_use]
    pub fn new(material: Material, radius: f64) -> Self {
        Self {
            material,
            substrate: Some(material),
            radius,
            mass: None,
            reference_speed: 1.0,
            load: ContactLoad::Force(1e-8),
            restitution: None,
            network_factor: NETWORK_FACTOR,
            air: None,
            laws: LawStiffness::default(),
        }
    }

    /// The paper's defaults: silica spheres r = 25 nm on a silica (glass)
    /// substrate, restitution 0.5, reference speed 1 m/s (≈ 6× the rms
    /// thermal speed √(kT/m) = 0.17 m/s per component, the order of the
    /// approach speeds 2πγQ²/(Lξ) driven by the lateral capillary force) and
    /// reference force 2πγr = 11.4 nN with γ = 72.75 mN/m (the largest
    /// vertical capillary force, Q ≤ r; DLVO forces are ≤ 0.1 nN).
    #[must_use]
    pub fn paper() -> Self {
        let r = 25e-9;
        Self {
            restitution: Some(0.5),
            load: ContactLoad::Force(2.0 * std::f64::consts::PI * 72.75e-3 * r),
            ..Self::new(Material::silica(), r)
        }
    }

    /// Mass used \[kg\].
    #[must_use]
    pub fn sphere_mass(&self) -> f64 {
        self.mass.unwrap_or_else(|| self.material.sphere_mass(self.radius))
    }

    /// The reference load as a force \[N\]: the given force, or the Hertz
    /// force of the sphere–sphere contact at the given overlap.
    #[must_use]
    pub fn reference_force(&self) -> f64 {
        match self.load {
            ContactLoad::Force(f) => f,
            ContactLoad::Overlap(d) => {
                let e = Material::effective_modulus(&self.material, &self.material);
                4.0 / 3.0 * e * (0.5 * self.radius).sqrt() * d.max(0.0).powf(1.5)
            }
        }
    }

    /// The same input with the stiffnesses the laws report
    /// ([`PairForce::stiffness`], [`RadialForce::stiffness`],
    /// [`WallForce::stiffness`]) for two of its spheres (radius
    /// [`radius`](Self::radius), mass [`sphere_mass`](Self::sphere_mass))
    /// under its [`reference_force`](Self::reference_force). The engine's
    /// builder passes its force slots here.
    #[must_use]
    pub fn with_laws(mut self, pair: &impl PairForce, radial: &impl RadialForce, wall: &impl WallForce) -> Self {
        let b = Body { radius: self.radius, mass: self.sphere_mass(), ..Body::default() };
        let f = self.reference_force();
        self.laws = LawStiffness {
            pair: pair.stiffness(&b, &b, f),
            radial: radial.stiffness(self.radius, self.radius, f),
            wall: self.substrate.and_then(|_| wall.stiffness(&b, f)),
        };
        self
    }

    /// Checks every parameter (names, values and ranges in the error).
    pub fn validate(&self) -> Result<()> {
        Material::new(self.material.density, self.material.youngs_modulus, self.material.poisson_ratio)?;
        if let Some(s) = self.substrate {
            Material::new(s.density, s.youngs_modulus, s.poisson_ratio)?;
        }
        check_positive("radius [m]", self.radius)?;
        if let Some(m) = self.mass {
            check_positive("mass [kg]", m)?;
        }
        check_positive("reference_speed [m/s]", self.reference_speed)?;
        match self.load {
            ContactLoad::Overlap(d) => check_positive("reference overlap [m]", d)?,
            ContactLoad::Force(f) => check_positive("reference force [N]", f)?,
        };
        if let Some(e) = self.restitution {
            check_range("restitution [-]", e, f64::MIN_POSITIVE, 1.0, "in (0, 1]")?;
        }
        check_range("network_factor [-]", self.network_factor, 1.0, f64::MAX, ">= 1 and finite")?;
        if let Some(a) = self.air {
            Air::new(a.viscosity, a.mean_free_path, a.temperature)?;
        }
        for (k, c, s) in [
            ("pair law stiffness [N/m]", "pair law damping [kg/s]", self.laws.pair),
            ("radial law stiffness [N/m]", "radial law damping [kg/s]", self.laws.radial),
            ("wall law stiffness [N/m]", "wall law damping [kg/s]", self.laws.wall),
        ] {
            if let Some(s) = s {
                check_positive(k, s.normal)?;
                check_non_negative(c, s.damping)?;
            }
        }
        Ok(())
    }
}

impl Default for AdvisorInput {
    /// [`AdvisorInput::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

/// Time scales of one contact type.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactScales {
    /// Effective radius R* \[m\].
    pub effective_radius: f64,
    /// Effective mass m* \[kg\].
    pub effective_mass: f64,
    /// Effective Young's modulus E* \[Pa\].
    pub effective_modulus: f64,
    /// Effective shear modulus G* \[Pa\].
    pub effective_shear_modulus: f64,
    /// Hertz contact time at the reference speed \[s\].
    pub contact_time: f64,
    /// Overlap at the reference load \[m\].
    pub load_overlap: f64,
    /// Peak overlap of an elastic impact at the reference speed \[m\].
    pub impact_overlap: f64,
    /// Overlap the stiffness is evaluated at \[m\]: the larger of the two,
    /// capped at [`MAX_OVERLAP_RATIO`] of the smaller radius.
    pub overlap: f64,
    /// True when the cap applied (the load would overlap the spheres by
    /// more than [`MAX_OVERLAP_RATIO`] of a radius: Hertz is invalid there).
    pub overlap_capped: bool,
    /// Normal stiffness k_n = 2E*√(R*δ) \[N/m\].
    pub normal_stiffness: f64,
    /// Tangential stiffness k_t = 8G*√(R*δ) \[N/m\].
    pub tangential_stiffness: f64,
    /// Normal frequency √(k_n/m*) \[rad/s\].
    pub normal_omega: f64,
    /// Tangential frequency √(k_t/((2/7) m*)) \[rad/s\].
    pub tangential_omega: f64,
    /// Damping ratio β of the clamped contact with the requested
    /// restitution (0 for elastic contacts) \[-\].
    pub damping_ratio: f64,
    /// Normal Voigt damping coefficient η_n \[kg/s\] (0 for elastic contacts).
    pub normal_damping: f64,
    /// The scheme's linear-stability limit on this normal contact in a chain
    /// (network factor applied), with the liquid's drag \[s\] (`None`: stable
    /// for every dt probed). When the contact damping makes the scheme
    /// unstable at every dt (Brownian dynamics with η > ξ: the dashpot acts
    /// on the step's mean velocity), the limit without the dashpot is given
    /// and `damping_unstable` is set.
    pub stability_limit: Option<f64>,
    /// The same with the air's drag (dry spheres) \[s\] (`None`: stable for
    /// every dt probed or not computed: a scheme that is not built in).
    pub dry_stability_limit: Option<f64>,
    /// True when the scheme is unstable at every dt with the contact damping
    /// evaluated on its velocities (see `stability_limit`).
    pub damping_unstable: bool,
}

/// Time scales of a force law that reports its stiffness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawScales {
    /// Which slot: `"pair law"`, `"radial law"` or `"wall law"`.
    pub name: &'static str,
    /// The reported stiffness and damping.
    pub stiffness: Stiffness,
    /// Effective mass it acts on \[kg\] (m/2 for pair and radial laws, m for wall laws).
    pub effective_mass: f64,
    /// √(k/m*) \[rad/s\].
    pub omega: f64,
    /// The scheme's stability limit on it in a chain, with the liquid's drag \[s\].
    pub stability_limit: Option<f64>,
    /// The same with the air's drag \[s\].
    pub dry_stability_limit: Option<f64>,
}

/// One limit on dt.
#[derive(Debug, Clone, PartialEq)]
pub struct DtLimit {
    /// What the limit is, in words.
    pub name: String,
    /// The limit \[s\].
    pub value: f64,
    /// Stability (true) or accuracy (false) limit.
    pub hard: bool,
}

/// Everything the advisor computed.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeStepReport {
    /// Name of the scheme.
    pub scheme: &'static str,
    /// Sphere radius \[m\].
    pub radius: f64,
    /// Sphere mass \[kg\].
    pub mass: f64,
    /// Stokes drag ξ = 6πμr in use \[kg/s\] (0 without drag).
    pub drag: f64,
    /// Momentum relaxation time τ = m/ξ \[s\] (∞ without drag).
    pub momentum_relaxation_time: f64,
    /// Rms thermal speed per component √(kT/m) \[m/s\].
    pub thermal_speed: f64,
    /// Rayleigh time T_R \[s\].
    pub rayleigh_time: f64,
    /// Network factor χ of the stability probes \[-\].
    pub network_factor: f64,
    /// Sphere–sphere contact.
    pub pair: ContactScales,
    /// Sphere–substrate contact, if there is a substrate.
    pub wall: Option<ContactScales>,
    /// The laws that report their stiffness.
    pub laws: Vec<LawScales>,
    /// Shortest Hertz contact time of the two contact types \[s\].
    pub hertz_contact_time: f64,
    /// Largest contact frequency (normal or tangential, pair or wall, or a
    /// law's) \[rad/s\].
    pub omega_max: f64,
    /// 2/ω_max \[s\].
    pub two_over_omega: f64,
    /// The scheme's free-particle limit ([`Integrator::stability_limit`]) \[s\].
    pub free_particle_limit: Option<f64>,
    /// Euler schemes with noise: dt at which the kinetic temperature is
    /// [`HEATING_RATIO`] times the bath's, (2/3) m/ξ \[s\].
    pub heating_limit: Option<f64>,
    /// The scheme's stability limit on the stiffest contact or law (liquid drag) \[s\].
    pub contact_limit: Option<f64>,
    /// Drag of a dry sphere ξ_air \[kg/s\] ([`AdvisorInput::air`], or air at 20 °C).
    pub dry_drag: f64,
    /// True when the dry limits below enter the rule ([`AdvisorInput::air`] set).
    pub dry_applies: bool,
    /// Free-particle limit of a dry sphere \[s\] (2m/ξ_air for the Euler schemes).
    pub dry_free_particle_limit: Option<f64>,
    /// Heating limit of a dry sphere, (2/3) m/ξ_air \[s\] (Euler schemes with noise).
    pub dry_heating_limit: Option<f64>,
    /// Stability limit on the stiffest contact or law with the air's drag \[s\].
    pub dry_contact_limit: Option<f64>,
    /// Recommended dt \[s\] (see the module rule).
    pub recommended_dt: f64,
    /// The criterion that set `recommended_dt`.
    pub limiting: String,
    /// Remarks independent of dt (e.g. a scheme that is unstable with the
    /// contact damping at any dt); [`TimeStepReport::check`] repeats them as
    /// warnings under [`DtPolicy::Warn`] and [`DtPolicy::Error`].
    pub notes: Vec<String>,
}

/// Stability probe: the scheme's limit on an oscillator, if known.
type Probe<'a> = &'a dyn Fn(&Oscillator) -> Option<f64>;

/// The wet and (optional) dry probes of a scheme.
struct Probes<'a> {
    wet: Probe<'a>,
    dry: Option<Probe<'a>>,
}

impl Probes<'_> {
    /// Limits (wet, dry) on a spring `k` \[N/m\] with dashpot `c` \[kg/s\] acting on
    /// a sphere of mass `mass` \[kg\], radius `r` \[m\]; the flag is set when the
    /// dashpot is unstable at every dt (then the limits are without it).
    fn limits(&self, mass: f64, r: f64, k: f64, c: f64) -> Result<(Option<f64>, Option<f64>, bool)> {
        let osc = Oscillator::new(mass, r, 0.4 * mass * r * r, k, c)?;
        let undamped = Oscillator { damping: 0.0, ..osc };
        let one = |p: Probe<'_>| {
            let lim = p(&osc);
            if c > 0.0 && lim == Some(0.0) {
                (p(&undamped), true)
            } else {
                (lim, false)
            }
        };
        let (wet, unstable) = one(self.wet);
        let dry = self.dry.map(|p| one(p).0);
        Ok((wet, dry.flatten(), unstable))
    }
}

fn contact_scales(
    probes: &Probes<'_>,
    input: &AdvisorInput,
    mass: f64,
    effective_radius: f64,
    effective_mass: f64,
    a: &Material,
    b: &Material,
) -> Result<ContactScales> {
    let e_star = Material::effective_modulus(a, b);
    let g_star = Material::effective_shear_modulus(a, b);
    let v = input.reference_speed;
    let contact_time = 2.868 * (effective_mass * effective_mass / (effective_radius * e_star * e_star * v)).powf(0.2);
    let load_overlap = match input.load {
        ContactLoad::Overlap(d) => d,
        ContactLoad::Force(f) => (3.0 * f / (4.0 * e_star * effective_radius.sqrt())).powf(2.0 / 3.0),
    };
    let impact_overlap = hertz_peak_overlap(effective_mass, effective_radius, e_star, v);
    let cap = MAX_OVERLAP_RATIO * input.radius;
    let wanted = load_overlap.max(impact_overlap);
    let overlap_capped = wanted > cap;
    let overlap = wanted.min(cap);
    let root = (effective_radius * overlap).sqrt();
    let kn = 2.0 * e_star * root;
    let kt = 8.0 * g_star * root;
    let beta = match input.restitution {
        Some(e) if e < 1.0 => damping_ratio_clamped(e),
        _ => 0.0,
    };
    let eta = DAMPING_PREFACTOR * beta * (kn * effective_mass).sqrt();
    let chi = input.network_factor * mass / effective_mass;
    let (stability_limit, dry_stability_limit, damping_unstable) =
        probes.limits(mass, input.radius, chi * kn, chi * eta)?;
    Ok(ContactScales {
        effective_radius,
        effective_mass,
        effective_modulus: e_star,
        effective_shear_modulus: g_star,
        contact_time,
        load_overlap,
        impact_overlap,
        overlap,
        overlap_capped,
        normal_stiffness: kn,
        tangential_stiffness: kt,
        normal_omega: (kn / effective_mass).sqrt(),
        tangential_omega: (kt / (2.0 / 7.0 * effective_mass)).sqrt(),
        damping_ratio: beta,
        normal_damping: eta,
        stability_limit,
        dry_stability_limit,
        damping_unstable,
    })
}

/// Computes the report for `input` and the integrator `integ` (its
/// thermostat supplies the solvent and the drag/noise switches; it is
/// cloned for the stability probes, never stepped). The dry limits need a
/// built-in scheme ([`Integrator::scheme`]); for others they are `None`.
pub fn advise<I: Integrator + Clone>(input: &AdvisorInput, integ: &I) -> Result<TimeStepReport> {
    let wet = |o: &Oscillator| oscillator_stability_limit(integ, o);
    let dry_integ = dry_integrator(input, integ)?;
    let dry_probe = dry_integ.as_ref().map(|d| move |o: &Oscillator| oscillator_stability_limit(d, o));
    let dry: Option<Probe<'_>> = dry_probe.as_ref().map(|p| p as Probe<'_>);
    advise_with_probes(input, integ, &Probes { wet: &wet, dry })
}

/// [`advise`] for an integrator behind a reference without `Clone` (e.g. a
/// generic or boxed integrator in the engine). Built-in schemes
/// ([`Integrator::scheme`] is `Some`) are probed through an
/// [`AnyIntegrator`] with the same thermostat; for other integrators the
/// contact stability limits are unknown (`None`) and only the free-particle
/// limit and the accuracy criteria are used.
pub fn advise_dyn(input: &AdvisorInput, integ: &dyn Integrator) -> Result<TimeStepReport> {
    match integ.scheme() {
        Some(s) => {
            let any = AnyIntegrator::new(s, *integ.langevin());
            let wet = |o: &Oscillator| oscillator_stability_limit(&any, o);
            let dry_integ = dry_integrator(input, integ)?;
            let dry_probe = dry_integ.as_ref().map(|d| move |o: &Oscillator| oscillator_stability_limit(d, o));
            let dry: Option<Probe<'_>> = dry_probe.as_ref().map(|p| p as Probe<'_>);
            advise_with_probes(input, integ, &Probes { wet: &wet, dry })
        }
        None => advise_with_probes(input, integ, &Probes { wet: &|_: &Oscillator| None, dry: None }),
    }
}

/// The built-in scheme of `integ` with the air's drag for a sphere of the
/// input's radius (a solvent of viscosity ξ_air/(6πr)), when it has drag.
fn dry_integrator<I: Integrator + ?Sized>(input: &AdvisorInput, integ: &I) -> Result<Option<AnyIntegrator>> {
    let l = integ.langevin();
    let (Some(scheme), true) = (integ.scheme(), l.drag) else {
        return Ok(None);
    };
    let air = input.air.unwrap_or_default();
    let xi = air.stokes_drag(input.radius);
    let solvent = Solvent { viscosity: xi / (6.0 * std::f64::consts::PI * input.radius), temperature: air.temperature };
    let dry = Langevin { solvent, ..*l };
    dry.validate()?;
    Ok(Some(AnyIntegrator::new(scheme, dry)))
}

fn advise_with_probes<I: Integrator + ?Sized>(
    input: &AdvisorInput,
    integ: &I,
    probes: &Probes<'_>,
) -> Result<TimeStepReport> {
    input.validate()?;
    let l: &Langevin = integ.langevin();
    let (r, mass) = (input.radius, input.sphere_mass());
    check_positive("mass [kg]", mass)?;
    let mat = input.material;
    let pair = contact_scales(probes, input, mass, 0.5 * r, 0.5 * mass, &mat, &mat)?;
    let wall = match input.substrate {
        Some(s) => Some(contact_scales(probes, input, mass, r, mass, &mat, &s)?),
        None => None,
    };
    let mut laws = Vec::new();
    for (name, s, m_eff) in [
        ("pair law", input.laws.pair, 0.5 * mass),
        ("radial law", input.laws.radial, 0.5 * mass),
        ("wall law", if input.substrate.is_some() { input.laws.wall } else { None }, mass),
    ] {
        if let Some(s) = s {
            let chi = input.network_factor * mass / m_eff;
            let (wet, dry, _) = probes.limits(mass, r, chi * s.normal, chi * s.damping)?;
            laws.push(LawScales {
                name,
                stiffness: s,
                effective_mass: m_eff,
                omega: (s.normal / m_eff).sqrt(),
                stability_limit: wet,
                dry_stability_limit: dry,
            });
        }
    }
    let g = mat.shear_modulus();
    let rayleigh_time = std::f64::consts::PI * r * (mat.density / g).sqrt() / (0.1631 * mat.poisson_ratio + 0.8766);
    let mut particles = Particles::new();
    particles.push(Vec3::ZERO, Vec3::ZERO, r, mass, 0.4 * mass * r * r, 0)?;
    let free_particle_limit = integ.stability_limit(&particles);
    let scales: Vec<&ContactScales> = std::iter::once(&pair).chain(wall.iter()).collect();
    let hertz_contact_time = scales.iter().map(|c| c.contact_time).fold(f64::INFINITY, f64::min);
    let omega_max = scales
        .iter()
        .map(|c| c.normal_omega.max(c.tangential_omega))
        .chain(laws.iter().map(|w| w.omega))
        .fold(0.0, f64::max);
    let min_opt = |it: &mut dyn Iterator<Item = Option<f64>>| it.flatten().reduce(f64::min);
    let contact_limit =
        min_opt(&mut scales.iter().map(|c| c.stability_limit).chain(laws.iter().map(|w| w.stability_limit)));
    let dry_contact_limit =
        min_opt(&mut scales.iter().map(|c| c.dry_stability_limit).chain(laws.iter().map(|w| w.dry_stability_limit)));
    let drag = l.xi(r);
    let kt = l.solvent.kt();
    let euler = matches!(integ.scheme(), Some(Scheme::ExplicitEuler | Scheme::SemiImplicitEuler));
    // (kT/m)/(1 − ξdt/2m) = HEATING_RATIO ⇔ dt = 2(1 − 1/HEATING_RATIO) m/ξ
    let heating = |xi: f64| (euler && l.brownian && xi > 0.0).then(|| 2.0 * (1.0 - 1.0 / HEATING_RATIO) * mass / xi);
    let air = input.air.unwrap_or_default();
    let dry_drag = if l.drag { air.stokes_drag(r) } else { 0.0 };
    let dry_free = (euler && dry_drag > 0.0).then(|| 2.0 * mass / dry_drag);
    let mut notes = Vec::new();
    for (name, c) in std::iter::once(("sphere-sphere", &pair)).chain(wall.iter().map(|w| ("sphere-substrate", w))) {
        if c.damping_unstable {
            notes.push(format!(
                "{}: the {name} contact damping (eta_n = {:.3e} kg/s, restitution {:?}) acting on this scheme's \
                 velocities is unstable at every dt; use an undamped contact law with it (limits shown without damping)",
                integ.name(),
                c.normal_damping,
                input.restitution
            ));
        }
        if c.overlap_capped {
            notes.push(format!(
                "the {name} contact at the reference load and speed would overlap by {:.3e} m, more than {} of the \
                 radius (Hertz does not hold there and the engine stops such a run); limits evaluated at {:.3e} m",
                c.load_overlap.max(c.impact_overlap),
                MAX_OVERLAP_RATIO,
                c.overlap
            ));
        }
    }
    let mut report = TimeStepReport {
        scheme: integ.name(),
        radius: r,
        mass,
        drag,
        momentum_relaxation_time: l.momentum_relaxation_time(mass, r),
        thermal_speed: if kt > 0.0 { (kt / mass).sqrt() } else { 0.0 },
        rayleigh_time,
        network_factor: input.network_factor,
        pair,
        wall,
        laws,
        hertz_contact_time,
        omega_max,
        two_over_omega: 2.0 / omega_max,
        free_particle_limit,
        heating_limit: heating(drag),
        contact_limit,
        dry_drag,
        dry_applies: input.air.is_some(),
        dry_free_particle_limit: dry_free,
        dry_heating_limit: heating(dry_drag),
        dry_contact_limit,
        recommended_dt: f64::INFINITY,
        limiting: String::new(),
        notes,
    };
    let best = report
        .limits()
        .into_iter()
        .map(|lim| (lim.value * if lim.hard { STABILITY_FRACTION } else { 1.0 }, lim.name))
        .fold((f64::INFINITY, String::new()), |acc, x| if x.0 < acc.0 { x } else { acc });
    report.recommended_dt = best.0;
    report.limiting = best.1;
    Ok(report)
}

/// [`advise`] for a built-in scheme with thermostat `l`.
pub fn advise_scheme(input: &AdvisorInput, scheme: Scheme, l: Langevin) -> Result<TimeStepReport> {
    l.validate()?;
    advise(input, &AnyIntegrator::new(scheme, l))
}

impl TimeStepReport {
    /// The limits the rule uses: for soft limits `value` is already the
    /// fraction used (t_c/20, 0.2 T_R, 0.2·2/ω), for hard limits it is the
    /// stability limit itself (the rule applies [`STABILITY_FRACTION`]).
    #[must_use]
    pub fn limits(&self) -> Vec<DtLimit> {
        let mut v = vec![
            DtLimit {
                name: "t_c/20 (Hertz contact time at the reference speed)".into(),
                value: CONTACT_TIME_FRACTION * self.hertz_contact_time,
                hard: false,
            },
            DtLimit {
                name: "0.2 T_R (Rayleigh time)".into(),
                value: RAYLEIGH_FRACTION * self.rayleigh_time,
                hard: false,
            },
            DtLimit {
                name: "0.2 * 2/omega (stiffest contact mode at the reference load)".into(),
                value: OMEGA_FRACTION * self.two_over_omega,
                hard: false,
            },
        ];
        let mut hard = |name: String, value: Option<f64>| {
            if let Some(value) = value {
                v.push(DtLimit { name, value, hard: true });
            }
        };
        let s = self.scheme;
        hard(
            format!("{s} stability limit on the stiffest contact (network of contacts, chi = {})", self.network_factor),
            self.contact_limit,
        );
        hard(format!("{s} free-particle stability limit"), self.free_particle_limit);
        hard(
            format!("{s} kinetic temperature {HEATING_RATIO} x the bath's, (2/3) m/xi (it diverges at 2m/xi)"),
            self.heating_limit,
        );
        if self.dry_applies {
            hard(
                format!("{s} stability limit on the stiffest contact of a dry sphere (air drag)"),
                self.dry_contact_limit,
            );
            hard(format!("{s} free-particle stability limit of a dry sphere, 2m/xi_air"), self.dry_free_particle_limit);
            hard(format!("{s} kinetic temperature {HEATING_RATIO} x the bath's, dry sphere"), self.dry_heating_limit);
        }
        v
    }

    /// The smallest hard limit \[s\]: the dt above which
    /// [`check`](Self::check) with [`DtPolicy::Error`] fails (`None`: no
    /// stability limit known).
    pub fn stability_threshold(&self) -> Option<f64> {
        self.limits().into_iter().filter(|l| l.hard).map(|l| l.value).reduce(f64::min)
    }

    /// Checks `dt` \[s\] against the limits under `policy`. Returns the
    /// warnings (empty when none applies); errors with
    /// [`Error::TimeStep`] when `policy` is [`DtPolicy::Error`] and a hard
    /// limit is exceeded, and with [`Error::InvalidParameter`] when dt is
    /// negative or not finite (whatever the policy).
    pub fn check(&self, dt: f64, policy: DtPolicy) -> Result<Vec<String>> {
        check_non_negative("dt [s]", dt)?;
        if policy == DtPolicy::Ignore {
            return Ok(Vec::new());
        }
        let mut limits = self.limits();
        limits.sort_by(|a, b| a.value.total_cmp(&b.value));
        let mut warnings = self.notes.clone();
        for lim in limits.iter().filter(|lim| dt > lim.value) {
            if lim.hard && policy == DtPolicy::Error {
                return Err(Error::TimeStep { dt, limit: lim.value, reason: lim.name.clone() });
            }
            warnings.push(format!(
                "dt = {dt:.4e} s exceeds {} = {:.4e} s ({}); recommended dt = {:.4e} s",
                if lim.hard { "the stability limit" } else { "the accuracy limit" },
                lim.value,
                lim.name,
                self.recommended_dt
            ));
        }
        Ok(warnings)
    }
}

fn ns(x: f64) -> String {
    format!("{:.4} ns", x * 1e9)
}
fn opt_ns(x: Option<f64>) -> String {
    x.map(ns).unwrap_or_else(|| "none (unconditionally stable)".into())
}

impl fmt::Display for TimeStepReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "time-step advisor ({}), r = {:.2} nm, m = {:.4e} kg", self.scheme, self.radius * 1e9, self.mass)?;
        writeln!(f, "  momentum relaxation time m/xi      {}", ns(self.momentum_relaxation_time))?;
        writeln!(f, "  Rayleigh time T_R                  {}", ns(self.rayleigh_time))?;
        writeln!(f, "  network factor chi (probe stiffness / one contact's) {}", self.network_factor)?;
        for (name, c) in
            std::iter::once(("sphere-sphere", &self.pair)).chain(self.wall.iter().map(|w| ("sphere-wall", w)))
        {
            writeln!(
                f,
                "  {name:13}: t_c = {}, delta = {:.4} nm, k_n = {:.4e} N/m, 2/omega_n = {}, 2/omega_t = {}, eta_n = {:.3e} kg/s, scheme limit {} (dry {})",
                ns(c.contact_time),
                c.overlap * 1e9,
                c.normal_stiffness,
                ns(2.0 / c.normal_omega),
                ns(2.0 / c.tangential_omega),
                c.normal_damping,
                opt_ns(c.stability_limit),
                opt_ns(c.dry_stability_limit)
            )?;
        }
        for w in &self.laws {
            writeln!(
                f,
                "  {:13}: k = {:.4e} N/m, c = {:.3e} kg/s, 2/omega = {}, scheme limit {} (dry {})",
                w.name,
                w.stiffness.normal,
                w.stiffness.damping,
                ns(2.0 / w.omega),
                opt_ns(w.stability_limit),
                opt_ns(w.dry_stability_limit)
            )?;
        }
        writeln!(f, "  free-particle scheme limit         {}", opt_ns(self.free_particle_limit))?;
        if let Some(h) = self.heating_limit {
            writeln!(f, "  kinetic temperature x{HEATING_RATIO} at       {}", ns(h))?;
        }
        writeln!(
            f,
            "  dry sphere (air drag {:.3e} kg/s{}): free-particle limit {}, contact limit {}",
            self.dry_drag,
            if self.dry_applies { "" } else { ", not in the rule" },
            opt_ns(self.dry_free_particle_limit),
            opt_ns(self.dry_contact_limit)
        )?;
        for n in &self.notes {
            writeln!(f, "  note: {n}")?;
        }
        write!(f, "  recommended dt                     {} (set by {})", ns(self.recommended_dt), self.limiting)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn invalid_inputs_are_errors() {
        let l = Langevin::paper();
        let mut i = AdvisorInput::paper();
        i.radius = -1.0;
        assert!(advise_scheme(&i, Scheme::Baoab, l).is_err());
        let mut i = AdvisorInput::paper();
        i.restitution = Some(1.5);
        assert!(advise_scheme(&i, Scheme::Baoab, l).is_err());
        let mut i = AdvisorInput::paper();
        i.load = ContactLoad::Force(0.0);
        assert!(advise_scheme(&i, Scheme::Baoab, l).is_err());
        let mut i = AdvisorInput::paper();
        i.network_factor = 0.5;
        assert!(advise_scheme(&i, Scheme::Baoab, l).is_err());
        let mut i = AdvisorInput::paper();
        i.laws.pair = Some(Stiffness::spring(f64::NAN));
        assert!(advise_scheme(&i, Scheme::Baoab, l).is_err());
        let mut i = AdvisorInput::paper();
        i.laws.wall = Some(Stiffness::new(1.0, -1.0));
        assert!(advise_scheme(&i, Scheme::Baoab, l).is_err());
        let r = advise_scheme(&AdvisorInput::paper(), Scheme::Baoab, l).unwrap();
        assert!(r.check(-1.0, DtPolicy::Ignore).is_err());
        assert!(r.check(f64::NAN, DtPolicy::Warn).is_err());
        assert!(r.check(0.0, DtPolicy::Error).unwrap().is_empty());
    }
}
