//! The engine: a [`Simulation`] steps a scene's state with its force set and
//! integrator (the scene is built by [`Scene`]).
//!
//! # One step
//!
//! 1. **Sphere pass** (one parallel region): for each sphere, the
//!    integrator's phase 1 with the forces of the current state, the wrap
//!    into the box, the sphere's new wet/dry [`Tag`] ([`next_dry`]) and,
//!    when it changed, its integrator coefficients (friction of the new
//!    medium), its displacement since the last neighbour-list build, the
//!    wall and body laws (which start the new force), and the instability
//!    scan.
//! 2. Every [`SORT_EVERY_STEPS`] steps the storage is sorted by cell.
//! 3. Both neighbour lists (contact pairs with history, radial pairs) are
//!    rebuilt together when a sphere moved more than skin/2.
//! 4. The pair loop (laws with history), the radial fast path, then the
//!    many-body laws add their forces.
//! 5. The integrator's phase 2 (BAOAB's last half kick; skipped by the
//!    schemes that have none), the stability check, the observers.
//!
//! Each sphere's force is the sum, in this order, of its wall and body
//! terms, its pair terms, its radial terms and its many-body terms, each
//! group in an order that does not depend on the thread count: results are
//! bit-identical for any number of threads, on every CPU.

pub use crate::builder::Scene;
use crate::laws::ForceSet;
use crate::observe::{Frame, Observer};
use dryfilm_core::checkpoint::{Checkpoint, CheckpointRef, InterfaceRecord, SeqOf};
use dryfilm_core::{
    Body, BodyForce, BodyOut, BruteForceQuery, Domain, Environment, Error, Force, History, InterfaceLaw,
    InterfaceState, PairForce, Particles, RadialForce, Result, SystemView, Tag, Vec3, WallForce, WallGeom,
};
use dryfilm_grid::{spatial_order, CellGrid, PairList, RadialList, SlotStore, SlotsMut, SortedHistories, SLOT_BLOCK};
use dryfilm_integrate::{SphereIntegrator, SphereStep};
#[cfg(feature = "io")]
use dryfilm_io::CheckpointRefFile;
use std::sync::Arc;

/// Storage is sorted by cell every this many steps (and at the start).
pub const SORT_EVERY_STEPS: u64 = 1000;
/// Spheres per task of the parallel sphere pass.
const SPHERES_PER_TASK: usize = 256;

/// Default re-wetting depth of [`next_dry`] \[m\] (defined in
/// `dryfilm-core`, shared with the scene files' default).
pub use dryfilm_core::DEFAULT_REWET_DEPTH;

/// The wet/dry state of a sphere whose bottom z − r \[m\] is at that height
/// above the substrate, under a film of thickness `h` \[m\], for a sphere
/// that was wet: dry when the bottom is at or above the interface
/// ([`next_dry`] with `was_dry = false`). Over a substrate the bottom is
/// taken at the substrate when the sphere is pressed into it (z − r < 0, a
/// Hertz overlap): the liquid ends at the substrate, so at h = 0 (the film
/// gone) every sphere is dry.
#[inline(always)]
#[must_use]
pub fn is_dry(bottom: f64, h: f64, substrate: bool) -> bool {
    next_dry(false, bottom, h, substrate, 0.0)
}

/// The wet/dry state of a sphere at this step from its state at the last
/// one (`was_dry`), its bottom z − r \[m\] and the film thickness `h` \[m\]:
///
/// * a wet sphere becomes dry when its bottom is at or above the interface
///   (emergence: the film has receded below it);
/// * a dry sphere becomes wet again only when its bottom is more than
///   `rewet_depth` \[m\] below the interface (it has fallen back into the
///   liquid).
///
/// Over a substrate the bottom is taken at the substrate when the sphere is
/// pressed into it ([`is_dry`]). The band of width `rewet_depth` is a
/// hysteresis: without it (`rewet_depth` = 0) a sphere whose bottom
/// fluctuates about the interface by thermal motion or contact vibration
/// flips state at every crossing, hundreds of times per sphere, and each
/// flip switches its capillary bridges (≈ 5.7 nN), its van der Waals
/// constant and its drag on and off: the film heats (docs/physics.md, "Dry
/// spheres"). The state a sphere reaches is idempotent: applying the rule
/// twice at the same position gives the same state.
#[inline(always)]
#[must_use]
pub fn next_dry(was_dry: bool, bottom: f64, h: f64, substrate: bool, rewet_depth: f64) -> bool {
    let b = if substrate { bottom.max(0.0) } else { bottom };
    if was_dry {
        b >= h - rewet_depth
    } else {
        b >= h
    }
}

/// Key of the spheres' wet/dry states in [`Checkpoint::extra`]: one byte per
/// sphere in storage order, 1 dry, 0 wet (the state carries the hysteresis
/// of [`next_dry`], so positions alone do not restore it).
pub const CHECKPOINT_DRY_KEY: &str = "dry_state";

/// History type of a force set's pair laws.
pub type PairHistory<F> = <<F as ForceSet>::Pair as PairForce>::History;
/// History type of a force set's wall laws.
pub type WallHistory<F> = <<F as ForceSet>::Wall as WallForce>::History;
/// The pair histories of [`Simulation::checkpoint_ref`]: `(pair key, history)` in key order.
pub type PairSeq<'a, F> = SeqOf<SortedHistories<'a, PairHistory<F>>>;
/// The wall histories of [`Simulation::checkpoint_ref`], one per sphere in storage order.
pub type WallSeq<'a, F> = SeqOf<WallIter<'a, WallHistory<F>>>;

/// The wall histories of a [`Simulation`], read from its store (see [`WallSeq`]).
#[derive(Debug, Clone)]
pub struct WallIter<'a, W: History> {
    store: &'a SlotStore<W>,
    range: std::ops::Range<usize>,
}

impl<W: History> Iterator for WallIter<'_, W> {
    type Item = W;
    fn next(&mut self) -> Option<W> {
        let k = self.range.next()?;
        Some(self.store.get(k, k))
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        self.range.size_hint()
    }
}

/// Per-step diagnostics.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StepStats {
    /// Largest overlap / smaller radius over sphere pairs and the substrate \[-\].
    pub max_overlap_ratio: f64,
    /// Stable id of a sphere in the most overlapping contact.
    pub worst_particle: Option<u32>,
    /// Number of sphere–sphere contacts.
    pub contacts: usize,
    /// Number of spheres touching the substrate.
    pub wall_contacts: usize,
    /// Number of dry spheres (out of the liquid: [`next_dry`]).
    pub dry: usize,
    /// Number of spheres that changed between wet and dry at this step
    /// (either way; a sphere leaving the film once counts once).
    pub wet_dry_changes: usize,
    /// First sphere (by storage order) whose state is not finite or lies below the substrate.
    pub bad: Option<(u32, BadState)>,
}

/// What the instability scan found wrong with a sphere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BadState {
    /// Position not finite.
    Position,
    /// Velocity not finite.
    Velocity,
    /// Angular velocity not finite.
    AngularVelocity,
    /// Centre below the substrate plane z = 0.
    BelowSubstrate,
}

struct ObserverSlot {
    every: u64,
    observer: Box<dyn Observer>,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    /// Steps taken in this run.
    pub steps: u64,
    /// Simulated time at the end \[s\].
    pub time: f64,
}

/// Settings the builder hands to the engine.
pub(crate) struct Settings {
    pub(crate) dt: f64,
    /// The early step and the h/d above which it is used, `(dt [s], h/d [-])`.
    pub(crate) early: Option<(f64, f64)>,
    pub(crate) seed: u64,
    pub(crate) pool: Option<Arc<rayon::ThreadPool>>,
    pub(crate) max_overlap_ratio: f64,
    pub(crate) diameter: f64,
    pub(crate) skin: f64,
    /// Re-wetting depth of [`next_dry`] \[m\].
    pub(crate) rewet_depth: f64,
    pub(crate) warnings: Vec<String>,
    pub(crate) recommended_dt: Option<f64>,
}

/// A running simulation: the state, the force laws and the integrator.
pub struct Simulation<F: ForceSet, I: SphereIntegrator> {
    particles: Particles,
    domain: Domain,
    interface: Box<dyn InterfaceLaw>,
    laws: F,
    integrator: I,
    dt: f64,
    /// The phase schedule `(h/d [-], late dt [s])`: once a step ends at
    /// h/d ≤ the first, the step is the second ([`Scene::early_dt`]).
    dt_switch: Option<(f64, f64)>,
    /// `(step, time [s])` at which the current dt took over: the time after
    /// step n is `time + (n − step)·dt` (`(0, 0)`: n·dt, bit for bit).
    dt_epoch: (u64, f64),
    seed: u64,
    pool: Option<Arc<rayon::ThreadPool>>,
    max_overlap_ratio: f64,
    diameter: f64,
    skin: f64,
    /// Re-wetting depth of [`next_dry`] \[m\].
    rewet_depth: f64,
    step: u64,
    time: f64,
    force: Vec<Vec3>,
    torque: Vec<Vec3>,
    pair_list: PairList<PairHistory<F>>,
    radial_list: RadialList,
    /// Per sphere, its substrate contact's history: stored only for the
    /// spheres within the wall law's cutoff whose history the law has set
    /// (a contact history can be hundreds of bytes; a slot is 4).
    wall_history: SlotStore<WallHistory<F>>,
    /// Each sphere's species and wet/dry state at the current step.
    tags: Vec<Tag>,
    /// Integrator coefficients per sphere, for its state in `tags`.
    coeff: Vec<I::Coeff>,
    /// Positions at the last neighbour-list build \[m\].
    ref_pos: Vec<Vec3>,
    /// Rebuild both neighbour lists at the next force evaluation.
    lists_stale: bool,
    stats: StepStats,
    observers: Vec<ObserverSlot>,
    warnings: Vec<String>,
    recommended_dt: Option<f64>,
    many_grid: Option<CellGrid>,
    /// The many-body laws' forces \[N\] of the current evaluation, added to
    /// `force` after the pair and radial sums (sized only once a many-body
    /// law is active, and read only while one is).
    many_force: Vec<Vec3>,
    /// The many-body laws' torques \[N m\], as `many_force`.
    many_torque: Vec<Vec3>,
}

/// What the sphere pass reduces over the spheres (order-preserving merge).
#[derive(Debug, Clone, Copy)]
struct PassStats {
    max_ov: f64,
    worst: usize,
    wall_contacts: usize,
    dry: usize,
    changes: usize,
    bad: Option<(usize, BadState)>,
    /// Some sphere moved more than skin/2 since the last list build (or its
    /// displacement is NaN).
    moved: bool,
}

impl PassStats {
    const EMPTY: Self =
        Self { max_ov: 0.0, worst: usize::MAX, wall_contacts: 0, dry: 0, changes: 0, bad: None, moved: false };
    /// `a` holds the spheres before `b`'s; ties keep `a`'s sphere.
    fn merge(a: Self, b: Self) -> Self {
        let (max_ov, worst) = if b.max_ov > a.max_ov { (b.max_ov, b.worst) } else { (a.max_ov, a.worst) };
        Self {
            max_ov,
            worst,
            wall_contacts: a.wall_contacts + b.wall_contacts,
            dry: a.dry + b.dry,
            changes: a.changes + b.changes,
            bad: a.bad.or(b.bad),
            moved: a.moved | b.moved,
        }
    }
}

/// The mutable per-sphere arrays of one chunk of the sphere pass.
struct Chunk<'a, WH, C> {
    offset: usize,
    pos: &'a mut [Vec3],
    vel: &'a mut [Vec3],
    omega: &'a mut [Vec3],
    force: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    /// The wall histories of the chunk's spheres (the chunk starts at a
    /// multiple of [`SLOT_BLOCK`]).
    wall_history: SlotsMut<'a, WH>,
    tags: &'a mut [Tag],
    coeff: &'a mut [C],
}

impl<WH: History, C> Chunk<'_, WH, C> {
    fn len(&self) -> usize {
        self.pos.len()
    }
    /// Splits before the chunk's sphere `mid` (`offset + mid` a multiple of [`SLOT_BLOCK`]).
    fn split(self, mid: usize) -> (Self, Self) {
        let (p0, p1) = self.pos.split_at_mut(mid);
        let (v0, v1) = self.vel.split_at_mut(mid);
        let (w0, w1) = self.omega.split_at_mut(mid);
        let (f0, f1) = self.force.split_at_mut(mid);
        let (t0, t1) = self.torque.split_at_mut(mid);
        let (h0, h1) = self.wall_history.split(self.offset + mid, self.offset + mid);
        let (g0, g1) = self.tags.split_at_mut(mid);
        let (c0, c1) = self.coeff.split_at_mut(mid);
        (
            Chunk {
                offset: self.offset,
                pos: p0,
                vel: v0,
                omega: w0,
                force: f0,
                torque: t0,
                wall_history: h0,
                tags: g0,
                coeff: c0,
            },
            Chunk {
                offset: self.offset + mid,
                pos: p1,
                vel: v1,
                omega: w1,
                force: f1,
                torque: t1,
                wall_history: h1,
                tags: g1,
                coeff: c1,
            },
        )
    }
}

/// What every sphere of the pass reads.
struct PassInput<'a, F: ForceSet, I: SphereIntegrator> {
    laws: &'a F,
    integrator: &'a I,
    domain: &'a Domain,
    env: Environment,
    radius: &'a [f64],
    mass: &'a [f64],
    inertia: &'a [f64],
    species: &'a [u16],
    ids: &'a [u32],
    ref_pos: &'a [Vec3],
    /// Phase 1 of the step, `(noise seed key, step index)` (`None`: evaluate the current state only).
    advance: Option<(u64, u64)>,
    /// Recompute every sphere's coefficients (new dt), not just those whose state changed.
    all_coeff: bool,
    dt: f64,
    dt_hist: f64,
    /// Re-wetting depth of [`next_dry`] \[m\].
    rewet_depth: f64,
    /// (skin/2)² \[m²\]: a larger displacement since the last build rebuilds the lists.
    max_disp2: f64,
}

impl<F: ForceSet, I: SphereIntegrator> PassInput<'_, F, I> {
    fn run(&self, c: Chunk<'_, WallHistory<F>, I::Coeff>, parallel: bool) -> PassStats {
        if parallel && c.len() > 2 * SPHERES_PER_TASK {
            // whole blocks of the wall histories' slot store per task
            let mid = (c.offset + c.len() / 2).next_multiple_of(SLOT_BLOCK) - c.offset;
            let (a, b) = c.split(mid);
            let (x, y) = rayon::join(|| self.run(a, true), || self.run(b, true));
            return PassStats::merge(x, y);
        }
        self.kernel(c)
    }

    fn kernel(&self, mut c: Chunk<'_, WallHistory<F>, I::Coeff>) -> PassStats {
        let wall = self.laws.wall_laws();
        let body = self.laws.body_laws();
        let has_substrate = self.domain.has_substrate();
        let use_wall = wall.active() && has_substrate;
        let use_body = body.active();
        let wall_cut = wall.cutoff();
        let h = self.env.interface.height;
        let mut st = PassStats::EMPTY;
        for k in 0..c.len() {
            let g = c.offset + k;
            let (radius, mass, inertia) = (self.radius[g], self.mass[g], self.inertia[g]);
            if let Some((seed_key, step)) = self.advance {
                let s = SphereStep { id: self.ids[g], force: c.force[k], torque: c.torque[k], seed_key, step };
                self.integrator.advance_sphere(&c.coeff[k], &s, &mut c.pos[k], &mut c.vel[k], &mut c.omega[k]);
                c.pos[k] = self.domain.wrap(c.pos[k]);
            }
            let pos = c.pos[k];
            let dry = next_dry(c.tags[k].is_dry(), pos.z - radius, h, has_substrate, self.rewet_depth);
            let tag = Tag::new(self.species[g], dry);
            st.changes += usize::from(dry != c.tags[k].is_dry());
            if tag != c.tags[k] || self.all_coeff {
                let f = self.integrator.langevin().friction(radius, dry);
                c.coeff[k] = self.integrator.coefficients(mass, inertia, f, self.dt);
                c.tags[k] = tag;
            }
            st.dry += usize::from(dry);
            let d2 = self.domain.min_image(pos - self.ref_pos[g]).length_squared();
            // NaN (a non-finite position) counts as moved: the lists rebuild
            // and the scan reports it
            st.moved |= d2.is_nan() || d2 > self.max_disp2;
            let b = Body { radius, mass, vel: c.vel[k], omega: c.omega[k], species: self.species[g], dry };
            // instability scan of the advanced state (one sum first: it is
            // finite exactly when every component is, short of overflow)
            let sum = pos.x + pos.y + pos.z + b.vel.x + b.vel.y + b.vel.z + b.omega.x + b.omega.y + b.omega.z;
            if st.bad.is_none() && (!sum.is_finite() || (has_substrate && pos.z < 0.0)) {
                st.bad = if !pos.is_finite() {
                    Some((g, BadState::Position))
                } else if !b.vel.is_finite() {
                    Some((g, BadState::Velocity))
                } else if !b.omega.is_finite() {
                    Some((g, BadState::AngularVelocity))
                } else if has_substrate && pos.z < 0.0 {
                    Some((g, BadState::BelowSubstrate))
                } else {
                    None
                };
            }
            let mut out = BodyOut::ZERO;
            if use_wall {
                let wg = WallGeom::new(pos, b);
                if wg.gap <= wall_cut {
                    out += c.wall_history.with(g, g, |hist| (true, wall.eval(&wg, hist, self.dt_hist)));
                } else {
                    c.wall_history.release(g, g);
                }
                if wg.gap < 0.0 {
                    let ov = -wg.gap / radius;
                    if ov > st.max_ov {
                        st.max_ov = ov;
                        st.worst = g;
                    }
                    st.wall_contacts += 1;
                }
            }
            if use_body {
                out += body.eval(pos, &b, &self.env);
            }
            c.force[k] = out.force;
            c.torque[k] = out.torque;
        }
        st
    }
}

impl<F: ForceSet, I: SphereIntegrator> Simulation<F, I> {
    /// Puts a built scene together and evaluates the forces of its initial state.
    pub(crate) fn assemble(
        particles: Particles,
        domain: Domain,
        interface: Box<dyn InterfaceLaw>,
        laws: F,
        integrator: I,
        s: Settings,
    ) -> Result<Self> {
        let n = particles.len();
        let mut sim = Simulation {
            ref_pos: particles.pos().to_vec(),
            particles,
            domain,
            interface,
            laws,
            integrator,
            dt: s.dt,
            dt_switch: s.early.map(|(_, x)| (x, s.dt)),
            dt_epoch: (0, 0.0),
            seed: s.seed,
            pool: s.pool,
            max_overlap_ratio: s.max_overlap_ratio,
            diameter: s.diameter,
            skin: s.skin,
            rewet_depth: s.rewet_depth,
            step: 0,
            time: 0.0,
            force: vec![Vec3::ZERO; n],
            torque: vec![Vec3::ZERO; n],
            pair_list: PairList::new(s.skin)?,
            radial_list: RadialList::new(s.skin)?,
            wall_history: SlotStore::new(n, n),
            tags: vec![Tag::default(); n],
            coeff: vec![Default::default(); n],
            lists_stale: true,
            stats: StepStats::default(),
            observers: Vec::new(),
            warnings: s.warnings,
            recommended_dt: s.recommended_dt,
            many_grid: None,
            many_force: Vec::new(),
            many_torque: Vec::new(),
        };
        // The early step while the film starts thicker than its threshold.
        if let Some((dt, x)) = s.early {
            if sim.h_over_d() > x {
                sim.dt = dt;
            }
        }
        // Forces of the initial state; histories do not advance (dt = 0).
        sim.with_pool(|s| s.evaluate(None, true, 0.0))?;
        Ok(sim)
    }

    /// The particles (storage order).
    pub fn particles(&self) -> &Particles {
        &self.particles
    }
    /// The box.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }
    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// Simulated time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Time step \[s\] of the next step (with [`Scene::early_dt`]: the
    /// early step until the switch, the scene's dt after).
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Changes the time step to `dt` \[s\] (≥ 0, finite) from the next step
    /// on: the integrator's dt-dependent coefficients of every sphere are
    /// recomputed and the simulated time runs on from now (it is not
    /// recomputed as step·dt). The time-step advisor does not check it. It
    /// replaces a phase schedule ([`Scene::early_dt`]) of this simulation;
    /// a simulation built again from its scene and restored has the
    /// scene's schedule again, and keeps the checkpoint's dt.
    pub fn set_dt(&mut self, dt: f64) -> Result<()> {
        dryfilm_core::error::check_non_negative("dt [s]", dt)?;
        self.dt_switch = None;
        self.change_dt(dt);
        Ok(())
    }
    /// The step count and time \[s\] at which the current dt took over
    /// (`(0, 0.0)` when it has been the step since the start).
    pub fn dt_epoch(&self) -> (u64, f64) {
        self.dt_epoch
    }
    /// The noise seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Interface state now.
    pub fn interface_state(&self) -> InterfaceState {
        self.interface.state(self.time)
    }
    /// Film thickness over reference diameter, h/d \[-\].
    pub fn h_over_d(&self) -> f64 {
        self.interface.height(self.time) / self.diameter
    }
    /// Systematic forces on each sphere at the current state \[N\] (drag and noise excluded).
    pub fn forces(&self) -> &[Vec3] {
        &self.force
    }
    /// Systematic torques on each sphere at the current state \[N m\].
    pub fn torques(&self) -> &[Vec3] {
        &self.torque
    }
    /// Each sphere's species and wet/dry state at the current step (storage order).
    pub fn tags(&self) -> &[Tag] {
        &self.tags
    }
    /// Diagnostics of the last force evaluation.
    pub fn stats(&self) -> StepStats {
        self.stats
    }
    /// The force laws.
    pub fn laws(&self) -> &F {
        &self.laws
    }
    /// The force laws, to change a parameter mid-run. The neighbour lists and
    /// the many-body laws' caches are rebuilt at the next step (a changed
    /// cutoff takes effect there).
    pub fn laws_mut(&mut self) -> &mut F {
        self.lists_stale = true;
        self.laws.many_laws_mut().invalidate();
        &mut self.laws
    }
    /// The integrator.
    pub fn integrator(&self) -> &I {
        &self.integrator
    }
    /// Warnings of the time-step advisor (empty without [`Scene::check_dt`]).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// Number of rebuilds of the contact (pair-law) neighbour list so far.
    pub fn neighbour_rebuilds(&self) -> u64 {
        self.pair_list.rebuilds()
    }
    /// Number of builds of the radial laws' neighbour list so far.
    pub fn radial_rebuilds(&self) -> u64 {
        self.radial_list.rebuilds()
    }
    /// Pairs on the radial fast path's list (each once).
    pub fn radial_pairs(&self) -> usize {
        self.radial_list.num_pairs()
    }
    /// Per-pair history of the spheres with ids `a` and `b`, if the pair is stored.
    pub fn pair_history(&self, a: u32, b: u32) -> Option<&PairHistory<F>> {
        self.pair_list.history(a, b)
    }

    /// The whole dynamic state: particles (storage order), pair and wall
    /// histories, step, time, dt, seed, the interface state, the integrator
    /// name, the current forces, the positions at the last neighbour-list
    /// build and the many-body laws' state ([`Force::save_state`]: the
    /// lateral capillary force's visibility list). The laws, the interface
    /// law and the integrator are code: a restart builds the same scene and
    /// calls [`restore`](Self::restore).
    ///
    /// Taking a checkpoint changes nothing: this run continues as if none
    /// had been taken, and a run restored from the checkpoint follows the
    /// same path, bit for bit.
    pub fn checkpoint(&self) -> Checkpoint<PairHistory<F>, WallHistory<F>> {
        self.checkpoint_ref().to_checkpoint()
    }

    /// [`checkpoint`](Self::checkpoint) without the copy: a
    /// [`CheckpointRef`] that borrows the particle arrays, forces and list
    /// reference and reads the pair and wall histories from the engine's
    /// stores while it is written (it holds 16 B per stored pair history
    /// for their key order, and the many-body laws' saved state). Written
    /// with dryfilm-io's `CheckpointRefFile`, it gives the same file as the
    /// `Checkpoint`.
    pub fn checkpoint_ref(&self) -> CheckpointRef<'_, PairSeq<'_, F>, WallSeq<'_, F>> {
        let pairs = self.pair_list.sorted_histories();
        let n = self.particles.len();
        let walls = SeqOf::new(n, WallIter { store: &self.wall_history, range: 0..n });
        let mut c = CheckpointRef::new(
            &self.particles,
            SeqOf::new(pairs.len(), pairs),
            walls,
            (self.domain, self.step, self.time, self.dt, self.seed),
        );
        c.interface = InterfaceRecord::from_law(self.interface.as_ref(), self.time, "");
        c.integrator = self.integrator.name();
        c.diameter = self.diameter;
        c.forces = &self.force;
        c.torques = &self.torque;
        if !self.lists_stale {
            c.list_reference = &self.ref_pos;
        }
        c.many_state = std::borrow::Cow::Owned(self.laws.many_laws().save_state());
        c.dt_epoch = self.dt_epoch;
        c.extra.to_mut().insert(CHECKPOINT_DRY_KEY.into(), self.tags.iter().map(|t| u8::from(t.is_dry())).collect());
        c
    }

    /// Writes [`checkpoint_ref`](Self::checkpoint_ref) atomically (temp
    /// file + rename, streamed: no copy of the state) to `path`.
    #[cfg(feature = "io")]
    pub fn write_checkpoint(&self, path: impl AsRef<std::path::Path>) -> Result<()> {
        self.checkpoint_ref().write_atomic(path)
    }

    /// Continues from a checkpoint: replaces the state by the checkpoint's
    /// and keeps this simulation's laws, interface law, integrator and
    /// observers. The run then continues bit-identically to the one that
    /// wrote the checkpoint, and to that run had it not taken one: the
    /// neighbour lists are rebuilt from the positions of their last build
    /// ([`Checkpoint::list_reference`]) and the many-body laws take over
    /// their state ([`Force::load_state`]). A checkpoint without them
    /// (file format 1) restores with lists rebuilt at the next step and
    /// the many-body laws starting afresh (the lateral force with a fresh
    /// visibility search): a valid continuation, not the same path.
    ///
    /// Errors when the checkpoint does not fit this scene (integrator,
    /// domain, interface law, array lengths, a many-body state of another
    /// law or an inconsistent one). These checks come first: on such an
    /// error the simulation is unchanged, but for the many-body laws'
    /// caches, which are dropped.
    pub fn restore(&mut self, c: &Checkpoint<PairHistory<F>, WallHistory<F>>) -> Result<()> {
        c.validate()?;
        let n = c.particles.len();
        if c.integrator != self.integrator.name() {
            return Err(Error::Mismatch {
                what: "checkpoint integrator",
                expected: format!("`{}` (this scene's)", self.integrator.name()),
                found: format!("`{}`", c.integrator),
            });
        }
        if c.domain != self.domain {
            return Err(Error::Mismatch {
                what: "checkpoint domain",
                expected: format!("{:?} (this scene's)", self.domain),
                found: format!("{:?}", c.domain),
            });
        }
        c.check_interface(self.interface.as_ref())?;
        if c.wall_histories.len() != n || (!c.forces.is_empty() && (c.forces.len() != n || c.torques.len() != n)) {
            return Err(Error::malformed(
                "checkpoint",
                format!(
                    "{} wall histories, {} forces and {} torques for {n} particles: need one wall history per \
                     particle, and no forces and torques or one of each per particle",
                    c.wall_histories.len(),
                    c.forces.len(),
                    c.torques.len()
                ),
            ));
        }
        if let Some(d) = c.extra.get(CHECKPOINT_DRY_KEY) {
            if d.len() != n || d.iter().any(|&b| b > 1) {
                return Err(Error::malformed(
                    "checkpoint",
                    format!(
                        "`{CHECKPOINT_DRY_KEY}` holds {} bytes for {n} particles: need one per particle, each 0 (wet) or 1 (dry)",
                        d.len()
                    ),
                ));
            }
        }
        if let Err(e) = self.laws.many_laws_mut().load_state(&c.many_state) {
            self.laws.many_laws_mut().invalidate();
            return Err(e);
        }
        self.particles = c.particles.clone();
        self.step = c.step;
        self.time = c.time;
        self.dt = c.dt;
        self.dt_epoch = c.dt_epoch;
        self.seed = c.seed;
        self.diameter = c.diameter;
        self.wall_history = SlotStore::new(n, n);
        for (k, h) in c.wall_histories.iter().enumerate() {
            self.wall_history.set(k, k, *h);
        }
        self.pair_list = PairList::new(self.skin)?;
        self.pair_list.set_histories(&c.pair_histories);
        self.radial_list = RadialList::new(self.skin)?;
        self.ref_pos = self.particles.pos().to_vec();
        self.lists_stale = true;
        // the wet/dry states as saved (hysteresis: positions alone do not
        // give them); a checkpoint without them starts from wet spheres, so
        // that the rule's first application is the stateless one
        self.tags = match c.extra.get(CHECKPOINT_DRY_KEY) {
            Some(d) => (0..n).map(|k| Tag::new(self.particles.species()[k], d[k] != 0)).collect(),
            None => vec![Tag::default(); n],
        };
        self.coeff = vec![Default::default(); n];
        self.stats = StepStats::default();
        if !c.list_reference.is_empty() {
            // the lists as the running simulation had them: built from the
            // positions of their last build (the radial kernel's lanes, and
            // so its sums, depend on the list, not only on the pairs within
            // the cutoff), with the same reference for the displacement check
            self.with_pool(|s| s.rebuild_lists_at(&c.list_reference))?;
        }
        if c.forces.is_empty() {
            self.force = vec![Vec3::ZERO; n];
            self.torque = vec![Vec3::ZERO; n];
            self.with_pool(|s| s.evaluate(None, true, 0.0))?;
            // the evaluation has served a step from the many-body laws' state: take it over as saved
            self.laws.many_laws_mut().load_state(&c.many_state)?;
        } else {
            // the stored forces; the tags and coefficients of the restored state
            self.force = c.forces.clone();
            self.torque = c.torques.clone();
            self.refresh_tags();
        }
        Ok(())
    }

    /// Builds both neighbour lists for particle positions `at` (the current
    /// particles otherwise) and takes `at` as their reference positions.
    fn rebuild_lists_at(&mut self, at: &[Vec3]) -> Result<()> {
        let n = self.particles.len();
        let use_pairs = self.laws.pair_laws().active() && n > 1;
        let use_radial = self.laws.radial_laws().active() && n > 1;
        if !(use_pairs || use_radial) {
            return Ok(());
        }
        let mut then = self.particles.clone();
        then.pos_mut().copy_from_slice(at);
        if use_pairs {
            self.pair_list.update_with_motion(&then, &self.domain, self.laws.pair_laws().cutoff(), true)?;
        }
        if use_radial {
            let parallel = self.parallel();
            self.radial_list.rebuild(&then, &self.domain, self.laws.radial_laws().cutoff(), parallel)?;
        }
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(at);
        self.lists_stale = false;
        Ok(())
    }

    /// Recomputes every sphere's tag and integrator coefficients from the
    /// current positions and the restored wet/dry states (after a restore).
    fn refresh_tags(&mut self) {
        let h = self.interface.height(self.time);
        let p = &self.particles;
        let l = *self.integrator.langevin();
        for k in 0..p.len() {
            let bottom = p.pos()[k].z - p.radius()[k];
            let dry = next_dry(self.tags[k].is_dry(), bottom, h, self.domain.has_substrate(), self.rewet_depth);
            self.tags[k] = Tag::new(p.species()[k], dry);
            let f = l.friction(p.radius()[k], dry);
            self.coeff[k] = self.integrator.coefficients(p.mass()[k], p.inertia()[k], f, self.dt);
        }
    }

    /// The current state as observers see it.
    pub fn frame(&self) -> Frame<'_> {
        Frame {
            step: self.step,
            time: self.time,
            dt: self.dt,
            interface: self.interface_state(),
            diameter: self.diameter,
            particles: &self.particles,
            domain: &self.domain,
            max_overlap_ratio: self.stats.max_overlap_ratio,
            contacts: self.stats.contacts,
        }
    }

    /// Calls `observer` every `every` steps (and at the start and end of each run).
    pub fn observe_every(&mut self, every: u64, observer: impl Observer + 'static) {
        self.observers.push(ObserverSlot { every: every.max(1), observer: Box::new(observer) });
    }

    /// Advances one time step. On instability the step's state is kept and
    /// [`Error::Unstable`] says where.
    pub fn step(&mut self) -> Result<()> {
        self.with_pool(|s| s.step_inner())
    }

    /// Runs `n` steps (observers called as scheduled).
    pub fn run_steps(&mut self, n: u64) -> Result<RunSummary> {
        let end = self.step + n;
        self.run_until(|f| f.step >= end)
    }

    /// Runs until the simulated time reaches `t` \[s\].
    pub fn run_to_time(&mut self, t: f64) -> Result<RunSummary> {
        // Stop at the step whose time is closest to t from below or on it
        // (with the dt of the next step: a schedule may change it).
        self.run_until(move |f| f.time + 0.5 * f.dt >= t || f.dt == 0.0)
    }

    /// Runs until `stop(frame)` is true (checked before every step). Observers
    /// see the first and last frame and every N-th step; they are finished
    /// (flushed) even when the run stops with an error.
    pub fn run_until(&mut self, mut stop: impl FnMut(&Frame<'_>) -> bool + Send) -> Result<RunSummary> {
        let start = self.step;
        let mut result = self.notify(true);
        if result.is_ok() {
            result = self.with_pool(|s| {
                while !stop(&s.frame()) {
                    s.step_inner()?;
                    s.notify(false)?;
                }
                Ok(())
            });
        }
        let frame_obs = self.finish_observers();
        result?;
        frame_obs?;
        Ok(RunSummary { steps: self.step - start, time: self.time })
    }

    fn notify(&mut self, force_all: bool) -> Result<()> {
        if self.observers.is_empty() {
            return Ok(());
        }
        let mut obs = std::mem::take(&mut self.observers);
        let frame = self.frame();
        let mut r = Ok(());
        for o in obs.iter_mut() {
            if force_all || self.step.is_multiple_of(o.every) {
                r = o.observer.observe(&frame);
                if r.is_err() {
                    break;
                }
            }
        }
        self.observers = obs;
        r
    }

    fn finish_observers(&mut self) -> Result<()> {
        let mut obs = std::mem::take(&mut self.observers);
        let frame = self.frame();
        let mut r = Ok(());
        for o in obs.iter_mut() {
            if !self.step.is_multiple_of(o.every) {
                let _ = o.observer.observe(&frame);
            }
            let e = o.observer.finish(&frame);
            if r.is_ok() {
                r = e;
            }
        }
        self.observers = obs;
        r
    }

    fn with_pool<T>(&mut self, f: impl FnOnce(&mut Self) -> T + Send) -> T
    where
        T: Send,
        Self: Send,
    {
        match self.pool.clone() {
            Some(pool) => pool.install(|| f(self)),
            None => f(self),
        }
    }

    fn parallel(&self) -> bool {
        self.pool.is_some()
    }

    fn step_inner(&mut self) -> Result<()> {
        let n_step = self.step;
        self.step += 1;
        // n·dt exactly while dt_epoch is (0, 0) (no dt change yet)
        self.time = self.dt_epoch.1 + (self.step - self.dt_epoch.0) as f64 * self.dt;
        self.evaluate(Some((dryfilm_integrate::noise::seed_key(self.seed), n_step)), false, self.dt)?;
        if self.integrator.has_finish() {
            self.finish_pass();
        }
        self.check_stability()?;
        if let Some((x, late)) = self.dt_switch {
            if self.dt.to_bits() != late.to_bits() && self.h_over_d() <= x {
                self.change_dt(late);
            }
        }
        Ok(())
    }

    /// The step becomes `dt` \[s\] from now: a new dt epoch, every sphere's
    /// integrator coefficients for its current tag.
    fn change_dt(&mut self, dt: f64) {
        self.dt_epoch = (self.step, self.time);
        self.dt = dt;
        let p = &self.particles;
        let l = *self.integrator.langevin();
        for k in 0..p.len() {
            let f = l.friction(p.radius()[k], self.tags[k].is_dry());
            self.coeff[k] = self.integrator.coefficients(p.mass()[k], p.inertia()[k], f, dt);
        }
    }

    /// The integrator's phase 2 for every sphere.
    fn finish_pass(&mut self) {
        let integ = &self.integrator;
        // the ids from the same split borrow: no copy of them per step
        let k = self.particles.kinematics_mut();
        let (ids, vel, omega) = (k.id, k.vel, k.omega);
        let (force, torque, coeff) = (&self.force, &self.torque, &self.coeff);
        let work = |off: usize, v: &mut [Vec3], w: &mut [Vec3]| {
            for j in 0..v.len() {
                let g = off + j;
                let s = SphereStep { id: ids[g], force: force[g], torque: torque[g], seed_key: 0, step: 0 };
                integ.finish_sphere(&coeff[g], &s, &mut v[j], &mut w[j]);
            }
        };
        if self.pool.is_some() && vel.len() > 2 * SPHERES_PER_TASK {
            use rayon::prelude::*;
            vel.par_chunks_mut(SPHERES_PER_TASK)
                .zip(omega.par_chunks_mut(SPHERES_PER_TASK))
                .enumerate()
                .for_each(|(c, (v, w))| work(c * SPHERES_PER_TASK, v, w));
        } else {
            work(0, vel, omega);
        }
    }

    /// One force evaluation: the sphere pass (with the integrator's phase 1
    /// when `advance` is `Some((seed, step))`), the neighbour lists, the pair,
    /// radial and many-body laws. `all_coeff`: recompute every sphere's
    /// integrator coefficients. `dt_hist` \[s\]: the step the histories advance by.
    fn evaluate(&mut self, advance: Option<(u64, u64)>, all_coeff: bool, dt_hist: f64) -> Result<()> {
        let n = self.particles.len();
        let parallel = self.parallel();
        let env = Environment { time: self.time, interface: self.interface.state(self.time) };
        // 1. the sphere pass
        let pass = {
            let dt = self.dt;
            let k = self.particles.kinematics_mut();
            let input = PassInput {
                laws: &self.laws,
                integrator: &self.integrator,
                domain: &self.domain,
                env,
                radius: k.radius,
                mass: k.mass,
                inertia: k.inertia,
                species: k.species,
                ids: k.id,
                ref_pos: &self.ref_pos,
                advance,
                all_coeff,
                dt,
                dt_hist,
                rewet_depth: self.rewet_depth,
                max_disp2: 0.25 * self.skin * self.skin,
            };
            let chunk = Chunk {
                offset: 0,
                pos: k.pos,
                vel: k.vel,
                omega: k.omega,
                force: &mut self.force,
                torque: &mut self.torque,
                wall_history: self.wall_history.view(),
                tags: &mut self.tags,
                coeff: &mut self.coeff,
            };
            input.run(chunk, parallel)
        };
        let mut stats = StepStats {
            wall_contacts: pass.wall_contacts,
            dry: pass.dry,
            wet_dry_changes: pass.changes,
            bad: pass.bad.map(|(k, what)| (self.particles.ids()[k], what)),
            ..StepStats::default()
        };
        if pass.max_ov > 0.0 {
            stats.max_overlap_ratio = pass.max_ov;
            stats.worst_particle = Some(self.particles.ids()[pass.worst]);
        }
        // 2.–3. storage order and the neighbour lists
        let use_pairs = self.laws.pair_laws().active() && n > 1;
        let use_radial = self.laws.radial_laws().active() && n > 1;
        if (use_pairs || use_radial) && self.step.is_multiple_of(SORT_EVERY_STEPS) {
            self.sort_storage()?;
        }
        let (pair_law, radial_law, many) = self.laws.split_mut();
        if use_pairs || use_radial {
            let rebuild = pass.moved || self.lists_stale;
            // the two lists are independent: with a pool, rebuilt side by side
            let (pair_list, radial_list) = (&mut self.pair_list, &mut self.radial_list);
            let (particles, domain) = (&self.particles, &self.domain);
            let mut pair_update = || -> Result<()> {
                if use_pairs {
                    pair_list.update_with_motion(particles, domain, pair_law.cutoff(), rebuild)?;
                }
                Ok(())
            };
            let mut radial_update = || -> Result<()> {
                let cut = radial_law.cutoff();
                if use_radial && (rebuild || radial_list.needs_rebuild_besides_motion(particles, domain, cut)) {
                    radial_list.rebuild(particles, domain, cut, parallel)?;
                }
                Ok(())
            };
            let (a, b) = if parallel && rebuild && use_pairs && use_radial {
                rayon::join(pair_update, radial_update)
            } else {
                (pair_update(), radial_update())
            };
            a?;
            b?;
            if rebuild {
                self.ref_pos.clear();
                self.ref_pos.extend_from_slice(self.particles.pos());
                self.lists_stale = false;
            }
        }
        // 4. pair laws (with history), radial laws and many-body laws, side
        // by side: the pair loop writes the force arrays, the radial laws
        // keep their sums until `add_to`, the many-body laws add theirs to
        // buffers of their own; the sums are then added in that order, so
        // the result does not depend on the thread count
        let use_many = many.active() && n > 0;
        let (pair_list, radial_list) = (&mut self.pair_list, &mut self.radial_list);
        let (particles, domain, tags) = (&self.particles, &self.domain, &self.tags);
        let (force, torque) = (&mut self.force, &mut self.torque);
        let mut pair_job = move || -> Result<Option<dryfilm_grid::PairStats>> {
            if !use_pairs {
                return Ok(None);
            }
            pair_list
                .accumulate_tagged(pair_law, particles, Some(tags), domain, dt_hist, force, torque, parallel)
                .map(Some)
        };
        let mut radial_job = move || -> Result<()> {
            if use_radial {
                radial_list.compute(radial_law, particles, Some(tags), domain, parallel)?;
            }
            Ok(())
        };
        let pair_and_radial = move || {
            if parallel && use_pairs && use_radial {
                rayon::join(pair_job, radial_job)
            } else {
                (pair_job(), radial_job())
            }
        };
        // Many-body laws see the neighbours through a cell grid, built only
        // when a law will query it this step (the lateral capillary force
        // never does: it searches a grid of its own and reads only the ring
        // width, which is the one the grid would have).
        let (many_grid, many_force, many_torque) = (&mut self.many_grid, &mut self.many_force, &mut self.many_torque);
        let env = &env;
        let mut many_job = move || -> Result<()> {
            if !use_many {
                return Ok(());
            }
            many_force.clear();
            many_force.resize(n, Vec3::ZERO);
            many_torque.clear();
            many_torque.resize(n, Vec3::ZERO);
            let ring = (2.0 * particles.max_radius()).max(many.query_radius(particles));
            let sys = SystemView { particles, domain, env };
            if many.needs_query(&sys) {
                let grid = many_grid.get_or_insert_with(CellGrid::default);
                grid.rebuild(particles, domain, ring)?;
                let q = grid.query(particles, domain);
                many.accumulate(&sys, &q, many_force, many_torque)
            } else {
                let ring_width = CellGrid::ring_width_for(domain, n, ring).unwrap_or(ring);
                let q = BruteForceQuery { particles, domain, ring_width };
                many.accumulate(&sys, &q, many_force, many_torque)
            }
        };
        let ((ps, rr), mr) = if parallel && use_many && (use_pairs || use_radial) {
            rayon::join(pair_and_radial, many_job)
        } else {
            (pair_and_radial(), many_job())
        };
        if let Some(ps) = ps? {
            stats.contacts = ps.contacts;
            if ps.max_overlap_ratio > stats.max_overlap_ratio {
                stats.max_overlap_ratio = ps.max_overlap_ratio;
                stats.worst_particle = ps.worst_pair.map(|(i, _)| self.particles.ids()[i]);
            }
        }
        rr?;
        self.radial_list.add_to(&mut self.force);
        mr?;
        if use_many {
            for (f, m) in self.force.iter_mut().zip(&self.many_force) {
                *f += *m;
            }
            for (t, m) in self.torque.iter_mut().zip(&self.many_torque) {
                *t += *m;
            }
        }
        self.stats = stats;
        Ok(())
    }

    /// Reorders storage by cell (ids, histories and per-sphere state travel along).
    fn sort_storage(&mut self) -> Result<()> {
        let cell = 2.0 * self.particles.max_radius();
        let order = spatial_order(&self.particles, &self.domain, cell);
        if order.iter().enumerate().all(|(k, &o)| k == o) {
            return Ok(());
        }
        self.particles.permute(&order)?;
        fn gather<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let w: Vec<T> = order.iter().map(|&k| v[k]).collect();
            *v = w;
        }
        let mut wall = SlotStore::new(order.len(), order.len());
        for (k, &o) in order.iter().enumerate() {
            if let Some(h) = self.wall_history.stored_ref(o, o) {
                wall.set(k, k, *h);
            }
        }
        self.wall_history = wall;
        gather(&mut self.force, &order);
        gather(&mut self.torque, &order);
        gather(&mut self.tags, &order);
        gather(&mut self.coeff, &order);
        gather(&mut self.ref_pos, &order);
        self.pair_list.invalidate();
        self.lists_stale = true;
        Ok(())
    }

    /// Stops the run on a bad state found by the scan of the last force
    /// evaluation (non-finite state, sphere below the substrate) or on an
    /// overlap beyond the limit. A velocity that `finish` made non-finite is
    /// caught by the next step's scan (its positions become non-finite).
    fn check_stability(&self) -> Result<()> {
        let p = &self.particles;
        let unstable = |id: u32, quantity: &'static str, value: f64| Error::Unstable {
            step: self.step,
            time: self.time,
            particle: id,
            quantity,
            value,
            suggested_dt: self.recommended_dt.map_or(0.5 * self.dt, |r| r.min(0.5 * self.dt)),
        };
        if let Some((id, what)) = self.stats.bad {
            let value = |f: fn(&Particles, usize) -> f64| p.index_of(id).map_or(f64::NAN, |k| f(p, k));
            return Err(match what {
                BadState::Position => unstable(id, "position [m]", value(|p, k| p.pos()[k].length())),
                BadState::Velocity => unstable(id, "velocity [m/s]", value(|p, k| p.vel()[k].length())),
                BadState::AngularVelocity => {
                    unstable(id, "angular velocity [rad/s]", value(|p, k| p.omega()[k].length()))
                }
                BadState::BelowSubstrate => unstable(id, "z below the substrate [m]", value(|p, k| p.pos()[k].z)),
            });
        }
        if self.stats.max_overlap_ratio > self.max_overlap_ratio {
            if let Some(id) = self.stats.worst_particle {
                return Err(unstable(id, "overlap / radius", self.stats.max_overlap_ratio));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{is_dry, next_dry};

    /// The rule of [`next_dry`] at the edges of its band, written out: h = 10
    /// nm, band 1 nm.
    #[test]
    fn wet_dry_rule_has_a_band_of_the_rewet_depth() {
        let (h, d) = (10e-9, 1e-9);
        // a wet sphere dries when its bottom reaches the interface, not before
        assert!(!next_dry(false, h - 1e-12, h, false, d));
        assert!(next_dry(false, h, h, false, d));
        // a dry one stays dry down to h − d and is wet below
        assert!(next_dry(true, h - 0.999e-9, h, false, d));
        assert!(next_dry(true, h - d, h, false, d));
        assert!(!next_dry(true, h - 1.001e-9, h, false, d));
        // no band: the position alone
        for b in [h - 1e-12, h, h + 1e-12] {
            assert_eq!(next_dry(true, b, h, false, 0.0), b >= h);
            assert_eq!(next_dry(false, b, h, false, 0.0), is_dry(b, h, false));
        }
        // over a substrate a sphere pressed into it counts with its bottom at 0:
        // wet under any film, dry once the film is gone
        assert!(!next_dry(false, -0.05e-9, 1e-12, true, d));
        assert!(next_dry(false, -0.05e-9, 0.0, true, d));
        assert!(next_dry(false, -0.05e-9, 0.0, false, d) == (-0.05e-9 >= 0.0));
        // NaN (an unstable state) is wet
        assert!(!next_dry(false, f64::NAN, h, true, d) && !next_dry(true, f64::NAN, h, true, d));
    }

    /// Applying the rule twice at one position gives the state of once: an
    /// evaluation without a step (a new dt, a restore) changes nothing.
    #[test]
    fn wet_dry_rule_is_idempotent() {
        let h = 10e-9;
        for k in -40..=40 {
            let b = h + f64::from(k) * 0.05e-9;
            for d in [0.0, 0.5e-9, 1e-9, 3e-9] {
                for was in [false, true] {
                    let once = next_dry(was, b, h, true, d);
                    assert_eq!(next_dry(once, b, h, true, d), once, "bottom {b:e}, band {d:e}, was {was}");
                }
            }
        }
    }
}
