//! The scene builder: particles, box, interface, force laws, integrator,
//! time step, seed and threads, validated into a [`Simulation`].

use crate::laws::{ForceSet, Forces};
use crate::sim::Simulation;
use dryfilm_core::error::{check_non_negative, check_positive};
use dryfilm_core::{
    BodyForce, Domain, Error, Force, InterfaceLaw, NoInterface, PairForce, Particles, RadialForce, Result, WallForce,
};
use dryfilm_integrate::advisor::{advise_dyn, AdvisorInput, DtPolicy};
use dryfilm_integrate::{Baoab, SphereIntegrator};
use std::sync::Arc;

/// Everything that defines a run: particles, box, interface, forces,
/// integrator, time step, seed and threads.
///
/// Built with chained calls; each force slot changes the scene's type so the
/// force loops are statically dispatched (see [`Forces`]): `pair`
/// (sphere–sphere laws with history, e.g. contact; a tuple fuses them into
/// one loop), `radial` (central, history-free sphere–sphere laws such as
/// DLVO: the vectorised fast path), `wall` (sphere–substrate), `body`
/// (one-body laws that see the interface) and `force` (many-body laws such
/// as the screened lateral capillary force).
///
/// ```
/// use dryfilm::prelude::*;
/// let domain = Domain::film(nm(500.0), nm(500.0))?;
/// let particles = FilmPacking::monodisperse(20, nm(25.0), nm(150.0)).seed(1).place(&domain, &Material::silica())?;
/// let mut sim = Scene::new(particles, domain)
///     .pair(HertzMindlin::paper())
///     .radial(dryfilm::dlvo::paper_pair())
///     .wall(HertzMindlinWall::paper())
///     .integrator(Baoab::new(Langevin::paper()))
///     .dt(ns(0.01))
///     .build()?;
/// sim.run_steps(100)?;
/// assert_eq!(sim.step_count(), 100);
/// # Ok::<(), dryfilm::Error>(())
/// ```
pub struct Scene<F = Forces, I = Baoab> {
    pub(crate) common: Common,
    pub(crate) laws: F,
    pub(crate) integrator: I,
}

/// The parts of a scene that do not change its type.
pub(crate) struct Common {
    pub(crate) particles: Particles,
    pub(crate) domain: Domain,
    pub(crate) interface: Box<dyn InterfaceLaw>,
    pub(crate) dt: f64,
    /// The early step `(dt [s], h/d [-])` of [`Scene::early_dt`].
    pub(crate) early: Option<(f64, f64)>,
    pub(crate) seed: u64,
    pub(crate) threads: usize,
    pub(crate) skin: Option<f64>,
    pub(crate) max_overlap_ratio: f64,
    pub(crate) diameter: Option<f64>,
    pub(crate) advisor: Option<(AdvisorInput, DtPolicy)>,
    /// The advisor's view of the early phase ([`Scene::check_early_dt`]).
    pub(crate) early_advisor: Option<AdvisorInput>,
    pub(crate) start_checks: bool,
    /// Re-wetting depth of [`crate::sim::next_dry`] \[m\].
    pub(crate) rewet_depth: f64,
}

impl Scene {
    /// A scene with no forces, no interface, the default BAOAB integrator
    /// (water at 20 °C), dt = 0.01 ns, seed 0 and one thread.
    #[must_use]
    pub fn new(particles: Particles, domain: Domain) -> Self {
        Scene {
            common: Common {
                particles,
                domain,
                interface: Box::new(NoInterface),
                dt: 1e-11,
                early: None,
                seed: 0,
                threads: 1,
                skin: None,
                max_overlap_ratio: 0.25,
                diameter: None,
                advisor: None,
                early_advisor: None,
                start_checks: true,
                rewet_depth: crate::sim::DEFAULT_REWET_DEPTH,
            },
            laws: Forces::new(),
            integrator: Baoab::default(),
        }
    }
}

impl<P, R, W, B, M, I> Scene<Forces<P, R, W, B, M>, I> {
    /// Sphere–sphere laws with per-pair history (a tuple of laws is
    /// evaluated in one fused loop). Central, history-free laws belong in
    /// [`radial`](Self::radial), which is several times faster.
    #[must_use]
    pub fn pair<P2: PairForce>(self, pair: P2) -> Scene<Forces<P2, R, W, B, M>, I> {
        Scene { common: self.common, laws: self.laws.pair(pair), integrator: self.integrator }
    }
    /// Central, history-free sphere–sphere laws ([`RadialForce`]: double
    /// layer, van der Waals, a user's Yukawa…) on the vectorised fast path.
    #[must_use]
    pub fn radial<R2: RadialForce>(self, radial: R2) -> Scene<Forces<P, R2, W, B, M>, I> {
        Scene { common: self.common, laws: self.laws.radial(radial), integrator: self.integrator }
    }
    /// Sphere–substrate laws (ignored in a domain without substrate).
    #[must_use]
    pub fn wall<W2: WallForce>(self, wall: W2) -> Scene<Forces<P, R, W2, B, M>, I> {
        Scene { common: self.common, laws: self.laws.wall(wall), integrator: self.integrator }
    }
    /// One-body laws (they see the interface and time).
    #[must_use]
    pub fn body<B2: BodyForce>(self, body: B2) -> Scene<Forces<P, R, W, B2, M>, I> {
        Scene { common: self.common, laws: self.laws.body(body), integrator: self.integrator }
    }
    /// Many-body laws.
    #[must_use]
    pub fn force<M2: Force>(self, many: M2) -> Scene<Forces<P, R, W, B, M2>, I> {
        Scene { common: self.common, laws: self.laws.many(many), integrator: self.integrator }
    }
}

impl<F, I> Scene<F, I> {
    /// All the laws at once (replacing every slot).
    #[must_use]
    pub fn laws<F2: ForceSet>(self, laws: F2) -> Scene<F2, I> {
        Scene { common: self.common, laws, integrator: self.integrator }
    }
    /// The laws set so far.
    pub fn laws_ref(&self) -> &F {
        &self.laws
    }
    /// The integrator (it owns Stokes drag and Brownian noise).
    #[must_use]
    pub fn integrator<I2: SphereIntegrator>(self, integrator: I2) -> Scene<F, I2> {
        Scene { common: self.common, laws: self.laws, integrator }
    }
    /// The interface law h(t) (default: none, h = ∞).
    #[must_use]
    pub fn interface(mut self, law: impl InterfaceLaw + 'static) -> Self {
        self.common.interface = Box::new(law);
        self
    }
    /// Time step \[s\] (≥ 0; 0 leaves the state unchanged).
    #[must_use]
    pub fn dt(mut self, dt: f64) -> Self {
        self.common.dt = dt;
        self
    }
    /// A phase time-step schedule: the step `dt` \[s\] (> 0) while the
    /// film is thicker than `above_h_over_d` \[-\] (> 0) diameters, then
    /// the scene's [`dt`](Self::dt) from the first step that ends at
    /// h/d ≤ `above_h_over_d` on (for a film whose early phase, spheres
    /// submerged and few contacts loaded, tolerates a larger step than the
    /// late one). The switch is a function of the simulated time alone (the
    /// interface law), so it is deterministic and a restored checkpoint
    /// switches where the uninterrupted run does; the time runs on from the
    /// switch ([`Simulation::time`](crate::Simulation::time)). With
    /// [`check_dt`](Self::check_dt) the advisor checks this step too, under
    /// the same policy: against the input of
    /// [`check_early_dt`](Self::check_early_dt) when given, else against
    /// the same limits as `dt`. Without an interface (h = ∞) the early
    /// step is used throughout. Default: none (the scene's dt throughout).
    #[must_use]
    pub fn early_dt(mut self, dt: f64, above_h_over_d: f64) -> Self {
        self.common.early = Some((dt, above_h_over_d));
        self
    }
    /// Seed of the Brownian noise (the placement has its own seed).
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.common.seed = seed;
        self
    }
    /// Worker threads (1 = serial; 0 = all cores). Results are bit-identical for any count.
    #[must_use]
    pub fn threads(mut self, threads: usize) -> Self {
        self.common.threads = threads;
        self
    }
    /// Verlet skin \[m\] (default: 10 % of the mean diameter).
    #[must_use]
    pub fn skin(mut self, skin: f64) -> Self {
        self.common.skin = Some(skin);
        self
    }
    /// Overlap / radius beyond which the run is declared unstable (default 0.25).
    #[must_use]
    pub fn max_overlap_ratio(mut self, ratio: f64) -> Self {
        self.common.max_overlap_ratio = ratio;
        self
    }
    /// Re-wetting depth \[m\] of the spheres' wet/dry state
    /// ([`next_dry`](crate::sim::next_dry)): a dry sphere is wet again only
    /// once its bottom is this far below the interface (default
    /// [`DEFAULT_REWET_DEPTH`](crate::sim::DEFAULT_REWET_DEPTH), 1 nm; 0
    /// makes the state a function of the position alone, which flips at
    /// every fluctuation across the interface).
    #[must_use]
    pub fn rewet_depth(mut self, depth: f64) -> Self {
        self.common.rewet_depth = depth;
        self
    }
    /// Reference diameter d \[m\] for h/d (default: mean diameter).
    #[must_use]
    pub fn diameter(mut self, d: f64) -> Self {
        self.common.diameter = Some(d);
        self
    }
    /// Whether [`build`](Self::build) checks the particles as an initial
    /// state (default `true`, with the `io` feature): overlaps at the start
    /// (which ids, how deep), spheres in the substrate or above the film,
    /// spheres wider than the box ([`crate::validate`]). Switch it off for a
    /// state that continues a run (a restored state has real contact
    /// overlaps).
    #[must_use]
    pub fn start_checks(mut self, on: bool) -> Self {
        self.common.start_checks = on;
        self
    }
    /// Checks dt with the time-step advisor when the scene is built (with
    /// the stiffness each force law reports, [`PairForce::stiffness`],
    /// [`RadialForce::stiffness`], [`WallForce::stiffness`], besides the
    /// Hertz contacts of `input`'s materials): under [`DtPolicy::Error`] a dt beyond a stability limit is an
    /// [`Error::TimeStep`]; warnings land in [`Simulation::warnings`].
    #[must_use]
    pub fn check_dt(mut self, input: AdvisorInput, policy: DtPolicy) -> Self {
        self.common.advisor = Some((input, policy));
        self
    }
    /// The time-step advisor's view of the early phase of
    /// [`early_dt`](Self::early_dt) (e.g. isolated contacts, network factor
    /// 1, while the spheres are suspended): the early step is checked
    /// against it, with [`check_dt`](Self::check_dt)'s policy and the laws'
    /// stiffnesses. Without it the early step is checked against
    /// `check_dt`'s input. No effect without `check_dt` and `early_dt`.
    #[must_use]
    pub fn check_early_dt(mut self, input: AdvisorInput) -> Self {
        self.common.early_advisor = Some(input);
        self
    }
}

impl<F: ForceSet, I: SphereIntegrator> Scene<F, I> {
    /// Validates the scene and computes the forces of the initial state.
    ///
    /// Errors: dt negative or not finite; max_overlap_ratio, diameter or skin
    /// not positive; a sphere below the substrate; with
    /// [`start_checks`](Self::start_checks), an impossible initial state
    /// (overlaps, spheres wider than the box…); a dt the advisor refuses
    /// under [`DtPolicy::Error`]; a neighbour-list radius larger than half the
    /// box; a thread pool that cannot start.
    pub fn build(self) -> Result<Simulation<F, I>> {
        let c = self.common;
        check_non_negative("dt [s]", c.dt)?;
        if let Some((dt, x)) = c.early {
            check_positive("early dt [s]", dt)?;
            check_positive("early dt above h/d [-]", x)?;
        }
        check_positive("max_overlap_ratio [-]", c.max_overlap_ratio)?;
        check_non_negative("rewet_depth [m]", c.rewet_depth)?;
        let n = c.particles.len();
        let mean_d = if n > 0 { 2.0 * c.particles.radius().iter().sum::<f64>() / n as f64 } else { 1.0 };
        let diameter = check_positive("diameter [m]", c.diameter.unwrap_or(mean_d))?;
        let skin = check_positive("skin [m]", c.skin.unwrap_or(0.1 * mean_d))?;
        let mut warnings = Vec::new();
        let mut recommended_dt = None;
        if let Some((input, policy)) = &c.advisor {
            // the laws' own stiffnesses (PairForce::stiffness, …) join the
            // advisor's Hertz contacts
            let input = input.with_laws(self.laws.pair_laws(), self.laws.radial_laws(), self.laws.wall_laws());
            let report = advise_dyn(&input, &self.integrator)?;
            warnings = report.check(c.dt, *policy)?;
            // the early step against the early phase's limits (or the same ones)
            if let Some((dt, _)) = c.early {
                let early = match &c.early_advisor {
                    Some(e) => advise_dyn(
                        &e.with_laws(self.laws.pair_laws(), self.laws.radial_laws(), self.laws.wall_laws()),
                        &self.integrator,
                    )?,
                    None => report.clone(),
                };
                let w = early.check(dt, *policy).map_err(|e| match e {
                    Error::TimeStep { dt, limit, reason } => {
                        Error::TimeStep { dt, limit, reason: format!("early step: {reason}") }
                    }
                    e => e,
                })?;
                // (the notes are dt-independent: once is enough)
                warnings.extend(w.into_iter().skip(early.notes.len()).map(|w| format!("early step: {w}")));
            }
            recommended_dt = Some(report.recommended_dt);
        }
        let mut particles = c.particles;
        for k in 0..n {
            let p = particles.pos()[k];
            if c.domain.has_substrate() && p.z < 0.0 {
                return Err(Error::invalid("particle z [m]", p.z, ">= 0 (above the substrate)"));
            }
        }
        for k in 0..n {
            let w = c.domain.wrap(particles.pos()[k]);
            particles.pos_mut()[k] = w;
        }
        #[cfg(feature = "io")]
        if c.start_checks {
            let cutoff = self.laws.pair_laws().cutoff().max(self.laws.radial_laws().cutoff());
            warnings.extend(crate::validate::validate_particles(
                &particles,
                &c.domain,
                c.interface.height(0.0),
                cutoff,
            )?);
        }
        let pool = match c.threads {
            1 => None,
            t => Some(Arc::new(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .map_err(|e| Error::failed(format!("starting {t} threads"), e))?,
            )),
        };
        Simulation::assemble(
            particles,
            c.domain,
            c.interface,
            self.laws,
            self.integrator,
            crate::sim::Settings {
                dt: c.dt,
                early: c.early,
                seed: c.seed,
                pool,
                max_overlap_ratio: c.max_overlap_ratio,
                diameter,
                skin,
                rewet_depth: c.rewet_depth,
                warnings,
                recommended_dt,
            },
        )
    }
}
