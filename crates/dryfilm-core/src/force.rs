//! Force traits and their zero-cost composition.
//!
//! Four capabilities, each a small trait:
//!
//! * [`PairForce`]: sphere–sphere laws evaluated on neighbour pairs (contact,
//!   DLVO…). Per-pair state (`History`, e.g. the tangential spring) is kept by
//!   the engine, keyed by the two particle ids.
//! * [`WallForce`]: sphere–substrate laws (plane z = 0), per-particle history.
//! * [`BodyForce`]: one-body laws that see the interface and time (vertical
//!   capillary force, gravity…).
//! * [`Force`]: general many-body laws (lateral capillary force with
//!   visibility screening) that see all particles through a
//!   [`NeighbourQuery`].
//!
//! Composition: `()` is the zero force, `Option<F>` is a runtime switch and a
//! tuple `(A, B, …)` of up to 8 laws is a law whose history is the tuple of the
//! histories, whose cutoff is the largest cutoff and whose output is the sum.
//! The engine's pair loop over a tuple is one fused loop with static dispatch.
//!
//! Sign conventions: `n` is the unit vector from i to j; [`PairOut::force`] is
//! the force on i (j receives its negative); energies are potential energies
//! with F_i = −∂U/∂x_i.

use crate::checkpoint::ForceState;
use crate::domain::Domain;
use crate::error::Result;
use crate::interface::InterfaceState;
use crate::particles::{ParticleId, Particles};
use crate::Vec3;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::fmt::Debug;
use std::ops::{Add, AddAssign};

/// Kinematics and size of one sphere as a force law sees it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Body {
    /// Radius \[m\].
    pub radius: f64,
    /// Mass \[kg\].
    pub mass: f64,
    /// Velocity \[m/s\].
    pub vel: Vec3,
    /// Angular velocity \[rad/s\].
    pub omega: Vec3,
    /// Species (material index).
    pub species: u16,
    /// Out of the liquid: the sphere's bottom has reached the gas–liquid
    /// interface, z − r ≥ h, the bottom taken at the substrate for a sphere
    /// pressed into it: max(z − r, 0) ≥ h, so every sphere is dry at h = 0;
    /// a dry sphere is wet again once its bottom is a re-wetting depth
    /// (1 nm by default) below the interface (set by the engine every step,
    /// `dryfilm::sim::next_dry`; `false`, wet, without an interface). Laws
    /// that do not model the dry state ignore it.
    pub dry: bool,
}

/// Geometry and kinematics of a sphere pair (i, j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairGeom {
    /// Separation x_j − x_i under the minimum-image convention \[m\].
    pub d: Vec3,
    /// Centre distance |d| \[m\].
    pub dist: f64,
    /// Unit vector from i to j (`+z` when the centres coincide) \[-\].
    pub n: Vec3,
    /// Surface gap H = dist − r_i − r_j \[m\]; negative means overlap.
    pub gap: f64,
    /// Sphere i.
    pub i: Body,
    /// Sphere j.
    pub j: Body,
}

impl PairGeom {
    /// Builds the geometry from the separation `d = x_j − x_i` \[m\] (already
    /// minimum-imaged) and the two bodies.
    #[inline]
    #[must_use]
    pub fn new(d: Vec3, i: Body, j: Body) -> Self {
        let dist = d.length();
        let n = if dist > 0.0 { d / dist } else { Vec3::Z };
        Self { d, dist, n, gap: dist - i.radius - j.radius, i, j }
    }
    /// The same pair seen from j (i and j exchanged).
    #[must_use]
    pub fn swapped(&self) -> Self {
        Self { d: -self.d, dist: self.dist, n: -self.n, gap: self.gap, i: self.j, j: self.i }
    }
    /// Effective radius R* = r_i r_j / (r_i + r_j) \[m\].
    #[inline]
    #[must_use]
    pub fn effective_radius(&self) -> f64 {
        self.i.radius * self.j.radius / (self.i.radius + self.j.radius)
    }
    /// Effective mass m* = m_i m_j / (m_i + m_j) \[kg\].
    #[inline]
    #[must_use]
    pub fn effective_mass(&self) -> f64 {
        self.i.mass * self.j.mass / (self.i.mass + self.j.mass)
    }
}

/// Output of a pair law.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairOut {
    /// Force on i \[N\]; j receives `-force`.
    pub force: Vec3,
    /// Torque on i about its centre \[N m\].
    pub torque_i: Vec3,
    /// Torque on j about its centre \[N m\].
    pub torque_j: Vec3,
}

impl PairOut {
    /// The zero output.
    pub const ZERO: Self = Self { force: Vec3::ZERO, torque_i: Vec3::ZERO, torque_j: Vec3::ZERO };
    /// A central force on i (no torques) \[N\].
    #[inline]
    #[must_use]
    pub fn central(force: Vec3) -> Self {
        Self { force, ..Self::ZERO }
    }
    /// The force on i \[N\] and the torques on i and j \[N m\].
    #[inline]
    #[must_use]
    pub fn new(force: Vec3, torque_i: Vec3, torque_j: Vec3) -> Self {
        Self { force, torque_i, torque_j }
    }
}

impl Add for PairOut {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self { force: self.force + o.force, torque_i: self.torque_i + o.torque_i, torque_j: self.torque_j + o.torque_j }
    }
}
impl AddAssign for PairOut {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

/// Geometry and kinematics of a sphere above the substrate plane z = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallGeom {
    /// Centre position \[m\] (x, y wrapped; z is the height above the substrate).
    pub pos: Vec3,
    /// Surface gap to the substrate H = z − r \[m\]; negative means overlap.
    pub gap: f64,
    /// The sphere.
    pub body: Body,
}

impl WallGeom {
    /// Builds the geometry of a sphere at `pos` \[m\].
    #[inline]
    #[must_use]
    pub fn new(pos: Vec3, body: Body) -> Self {
        Self { pos, gap: pos.z - body.radius, body }
    }
}

/// Force and torque on one sphere.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BodyOut {
    /// Force \[N\].
    pub force: Vec3,
    /// Torque about the sphere's centre \[N m\].
    pub torque: Vec3,
}

impl BodyOut {
    /// The zero output.
    pub const ZERO: Self = Self { force: Vec3::ZERO, torque: Vec3::ZERO };
    /// A force \[N\] without torque.
    #[inline]
    #[must_use]
    pub fn force(force: Vec3) -> Self {
        Self { force, torque: Vec3::ZERO }
    }
    /// A force \[N\] and a torque \[N m\].
    #[inline]
    #[must_use]
    pub fn new(force: Vec3, torque: Vec3) -> Self {
        Self { force, torque }
    }
}
impl Add for BodyOut {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Self { force: self.force + o.force, torque: self.torque + o.torque }
    }
}
impl AddAssign for BodyOut {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        *self = *self + o;
    }
}

/// Time and interface, as body and many-body forces see them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Environment {
    /// Simulated time \[s\].
    pub time: f64,
    /// The gas–liquid interface.
    pub interface: InterfaceState,
}

/// The effective stiffness a force law reports to the time-step advisor
/// (`dryfilm_integrate::advisor`): the steepest restoring
/// response the law produces in the states a run visits, and the damping
/// that acts with it. The advisor probes its schemes on an oscillator of
/// this stiffness and damping (besides the Hertz contact it derives from
/// the materials) and uses the stiffest. A law that cannot say returns
/// `None` (the default of the trait methods): the advisor then knows
/// nothing of it.
///
/// For a pair law, the stiffness acts on the pair's relative coordinate
/// (effective mass m* = m_i m_j/(m_i + m_j)); for a wall law, on the sphere.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stiffness {
    /// Normal stiffness k = |dF/dH| \[N/m\], finite and > 0.
    pub normal: f64,
    /// Normal damping coefficient c \[kg/s\] of the force −c u_n that
    /// acts with it (0 for a conservative law), finite and ≥ 0.
    pub damping: f64,
}

impl Stiffness {
    /// A spring of stiffness `k` \[N/m\] without damping.
    #[must_use]
    pub const fn spring(k: f64) -> Self {
        Self { normal: k, damping: 0.0 }
    }
    /// A spring of stiffness `k` \[N/m\] with a dashpot `c` \[kg/s\].
    #[must_use]
    pub const fn new(k: f64, c: f64) -> Self {
        Self { normal: k, damping: c }
    }
    /// Two laws acting on the same pair at once (springs and dashpots in
    /// parallel add).
    #[must_use]
    pub fn parallel(self, other: Self) -> Self {
        Self { normal: self.normal + other.normal, damping: self.damping + other.damping }
    }
}

/// The stiffness of laws acting together (a tuple): the parallel sum of the
/// members that report one, `None` when none does.
pub(crate) fn sum_stiffness(parts: &[Option<Stiffness>]) -> Option<Stiffness> {
    parts.iter().flatten().copied().reduce(Stiffness::parallel)
}

/// State a law keeps per pair or per sphere (`()` when stateless: no storage).
///
/// Serializable so that checkpoints can store it (tuples of histories are).
pub trait History: Copy + Default + PartialEq + Debug + Send + Sync + Serialize + DeserializeOwned + 'static {}
impl<T: Copy + Default + PartialEq + Debug + Send + Sync + Serialize + DeserializeOwned + 'static> History for T {}

/// A sphere–sphere force law.
pub trait PairForce: Send + Sync {
    /// Per-pair state, created (as `Default`) on first touch and dropped when
    /// the pair separates beyond [`cutoff`](Self::cutoff).
    type History: History;
    /// Largest surface gap \[m\] with a non-zero force; the law must return
    /// zero beyond it. `f64::NEG_INFINITY` means the law never acts.
    fn cutoff(&self) -> f64;
    /// Force and torques for the pair. `dt` \[s\] is the step the history
    /// advances by (0 leaves it unchanged).
    fn eval(&self, g: &PairGeom, h: &mut Self::History, dt: f64) -> PairOut;
    /// Potential energy \[J\] when the law is conservative, else `None`.
    fn energy(&self, _g: &PairGeom) -> Option<f64> {
        None
    }
    /// False when the law is switched off (lets the engine skip work).
    fn active(&self) -> bool {
        true
    }
    /// The law's effective stiffness for spheres `i`, `j` (radius \[m\] and
    /// mass \[kg\] are what counts) under a compressive reference load
    /// `load` \[N\] (a nonlinear law reports its tangent stiffness there; a
    /// linear one ignores it), for the time-step advisor. Default `None`:
    /// unknown. See [`Stiffness`].
    fn stiffness(&self, _i: &Body, _j: &Body, _load: f64) -> Option<Stiffness> {
        None
    }
}

/// A sphere–substrate force law (substrate plane z = 0, normal +z, at rest).
pub trait WallForce: Send + Sync {
    /// Per-sphere state (e.g. tangential spring against the substrate).
    type History: History;
    /// Largest surface gap to the substrate \[m\] with a non-zero force.
    fn cutoff(&self) -> f64;
    /// Force and torque on the sphere.
    fn eval(&self, g: &WallGeom, h: &mut Self::History, dt: f64) -> BodyOut;
    /// Potential energy \[J\] when conservative.
    fn energy(&self, _g: &WallGeom) -> Option<f64> {
        None
    }
    /// False when the law is switched off.
    fn active(&self) -> bool {
        true
    }
    /// The law's effective stiffness for sphere `b` against the substrate
    /// under a compressive reference load `load` \[N\], for the time-step
    /// advisor (as [`PairForce::stiffness`]). Default `None`: unknown.
    fn stiffness(&self, _b: &Body, _load: f64) -> Option<Stiffness> {
        None
    }
}

/// A one-body force that sees time and the interface.
pub trait BodyForce: Send + Sync {
    /// Force and torque on a sphere at `pos` \[m\].
    fn eval(&self, pos: Vec3, b: &Body, env: &Environment) -> BodyOut;
    /// Potential energy \[J\] when conservative.
    fn energy(&self, _pos: Vec3, _b: &Body, _env: &Environment) -> Option<f64> {
        None
    }
    /// False when the law is switched off.
    fn active(&self) -> bool {
        true
    }
}

/// Neighbour queries a many-body [`Force`] may make; implemented by the grid
/// (and by [`BruteForceQuery`] for tests), so force crates never depend on it.
pub trait NeighbourQuery: Sync {
    /// Calls `f(j, d)` once for every particle `j != i` whose centre lies within
    /// `radius` \[m\] of particle `i` (storage index), with `d = x_j − x_i`
    /// (minimum image). `radius` must not exceed half the shortest period.
    fn for_each_within<F: FnMut(usize, Vec3)>(&self, i: usize, radius: f64, f: F);
    /// Horizontal ring search around particle `i`: calls `f(j, d)` for the
    /// particles of ring `ring` (ring 0 holds i's own neighbourhood). Every
    /// particle appears in exactly one ring (each under its minimum image),
    /// every particle within horizontal distance `ring · ring_width()` lies in
    /// rings `0..=ring`, and a particle in ring k is at least
    /// `(k − 1) · ring_width()` away horizontally. Returns `false` once `ring`
    /// lies wholly beyond half the box (nothing more to find).
    fn for_each_in_ring<F: FnMut(usize, Vec3)>(&self, i: usize, ring: usize, f: F) -> bool;
    /// Width of one ring \[m\].
    fn ring_width(&self) -> f64;
}

/// What a many-body force sees.
#[derive(Debug, Clone, Copy)]
pub struct SystemView<'a> {
    /// All particles (storage order).
    pub particles: &'a Particles,
    /// The box.
    pub domain: &'a Domain,
    /// Time and interface.
    pub env: &'a Environment,
}

/// A general many-body force law.
pub trait Force: Send + Sync {
    /// Largest centre distance \[m\] the law queries through
    /// [`NeighbourQuery::for_each_within`] (0 when it only uses rings).
    fn query_radius(&self, _particles: &Particles) -> f64 {
        0.0
    }
    /// Adds this law's forces and torques \[N, N m\] (indexed by storage).
    ///
    /// The engine runs the many-body laws beside the pair and radial laws
    /// and passes them buffers of their own, zero at the start of each
    /// evaluation, which it adds to the totals afterwards: `force` and
    /// `torque` hold only the many-body laws' contributions, never the
    /// other laws' forces.
    fn accumulate<Q: NeighbourQuery>(
        &mut self,
        sys: &SystemView<'_>,
        q: &Q,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Result<()>;
    /// False when the law is switched off.
    fn active(&self) -> bool {
        true
    }
    /// Drops cached state (e.g. neighbour or visibility lists) so that the
    /// next evaluation starts afresh. The engine calls it when the laws are
    /// changed through `Simulation::laws_mut`. Default: nothing cached.
    fn invalidate(&mut self) {}
    /// The state the law's future forces depend on beyond its parameters
    /// and the particles (a cached list, its reference positions, its age),
    /// for a checkpoint: [`load_state`](Self::load_state) of the same law
    /// must bring a copy built from the same parameters to exactly this
    /// state, so that a restored run takes the same decisions as the
    /// uninterrupted one. Default: no state (empty), at no cost.
    fn save_state(&self) -> ForceState {
        ForceState::empty()
    }
    /// Takes over a state written by [`save_state`](Self::save_state).
    /// An empty state (a law that kept none, or a checkpoint written before
    /// states were saved) drops the cached state ([`invalidate`](Self::invalidate)):
    /// the next evaluation starts afresh. Errors ([`crate::Error::Mismatch`],
    /// [`crate::Error::Malformed`]) when the state is another law's or
    /// inconsistent; the law is unchanged then. Default (a law without
    /// state): ignores `state` and invalidates.
    fn load_state(&mut self, state: &ForceState) -> Result<()> {
        let _ = state;
        self.invalidate();
        Ok(())
    }
    /// Whether the next [`accumulate`](Self::accumulate) at state `sys`
    /// will query neighbours (default: true). A law that sometimes needs no
    /// query (e.g. one serving the step from a cached list, or one that
    /// searches a structure of its own and reads only
    /// [`NeighbourQuery::ring_width`]) returns false then, and the engine
    /// may skip building its neighbour grid for the step and pass a
    /// [`BruteForceQuery`] with the grid's ring width instead — still correct, only
    /// slower (O(N) per query), so a wrong `false` costs time, never
    /// results. Called right before `accumulate` on the same state.
    fn needs_query(&mut self, _sys: &SystemView<'_>) -> bool {
        true
    }
}

/// Minimum-image brute-force [`NeighbourQuery`] (O(N) per query): the
/// reference the grid is tested against, and good enough for small tests.
#[derive(Debug, Clone, Copy)]
pub struct BruteForceQuery<'a> {
    /// Particles (storage order).
    pub particles: &'a Particles,
    /// The box.
    pub domain: &'a Domain,
    /// Ring width for the annular ring search \[m\].
    pub ring_width: f64,
}

impl NeighbourQuery for BruteForceQuery<'_> {
    fn for_each_within<F: FnMut(usize, Vec3)>(&self, i: usize, radius: f64, mut f: F) {
        let p = self.particles.pos();
        for j in 0..p.len() {
            if j != i {
                let d = self.domain.min_image(p[j] - p[i]);
                if d.length() <= radius {
                    f(j, d);
                }
            }
        }
    }
    fn for_each_in_ring<F: FnMut(usize, Vec3)>(&self, i: usize, ring: usize, mut f: F) -> bool {
        // The farthest minimum image lies at half the box diagonal.
        let reach = 0.5 * self.domain.lx().hypot(self.domain.ly());
        let lo = ring as f64 * self.ring_width;
        if ring > 0 && lo > reach {
            return false;
        }
        let hi = lo + self.ring_width;
        let p = self.particles.pos();
        for j in 0..p.len() {
            if j != i {
                let d = self.domain.min_image(p[j] - p[i]);
                let rho = d.truncate().length();
                if rho >= lo && rho < hi {
                    f(j, d);
                }
            }
        }
        true
    }
    fn ring_width(&self) -> f64 {
        self.ring_width
    }
}

// ---------------------------------------------------------------------------
// Zero force and runtime switch.

impl PairForce for () {
    type History = ();
    fn cutoff(&self) -> f64 {
        f64::NEG_INFINITY
    }
    #[inline]
    fn eval(&self, _: &PairGeom, _: &mut (), _: f64) -> PairOut {
        PairOut::ZERO
    }
    fn energy(&self, _: &PairGeom) -> Option<f64> {
        Some(0.0)
    }
    fn active(&self) -> bool {
        false
    }
}
impl WallForce for () {
    type History = ();
    fn cutoff(&self) -> f64 {
        f64::NEG_INFINITY
    }
    #[inline]
    fn eval(&self, _: &WallGeom, _: &mut (), _: f64) -> BodyOut {
        BodyOut::ZERO
    }
    fn energy(&self, _: &WallGeom) -> Option<f64> {
        Some(0.0)
    }
    fn active(&self) -> bool {
        false
    }
}
impl BodyForce for () {
    #[inline]
    fn eval(&self, _: Vec3, _: &Body, _: &Environment) -> BodyOut {
        BodyOut::ZERO
    }
    fn energy(&self, _: Vec3, _: &Body, _: &Environment) -> Option<f64> {
        Some(0.0)
    }
    fn active(&self) -> bool {
        false
    }
}
impl Force for () {
    fn needs_query(&mut self, _: &SystemView<'_>) -> bool {
        false
    }
    fn accumulate<Q: NeighbourQuery>(
        &mut self,
        _: &SystemView<'_>,
        _: &Q,
        _: &mut [Vec3],
        _: &mut [Vec3],
    ) -> Result<()> {
        Ok(())
    }
    fn active(&self) -> bool {
        false
    }
}

impl<P: PairForce> PairForce for Option<P> {
    type History = P::History;
    fn cutoff(&self) -> f64 {
        self.as_ref().map_or(f64::NEG_INFINITY, P::cutoff)
    }
    #[inline]
    fn eval(&self, g: &PairGeom, h: &mut P::History, dt: f64) -> PairOut {
        self.as_ref().map_or(PairOut::ZERO, |p| p.eval(g, h, dt))
    }
    fn energy(&self, g: &PairGeom) -> Option<f64> {
        self.as_ref().map_or(Some(0.0), |p| p.energy(g))
    }
    fn active(&self) -> bool {
        self.as_ref().is_some_and(P::active)
    }
    fn stiffness(&self, i: &Body, j: &Body, load: f64) -> Option<Stiffness> {
        self.as_ref().and_then(|p| p.stiffness(i, j, load))
    }
}
impl<W: WallForce> WallForce for Option<W> {
    type History = W::History;
    fn cutoff(&self) -> f64 {
        self.as_ref().map_or(f64::NEG_INFINITY, W::cutoff)
    }
    #[inline]
    fn eval(&self, g: &WallGeom, h: &mut W::History, dt: f64) -> BodyOut {
        self.as_ref().map_or(BodyOut::ZERO, |w| w.eval(g, h, dt))
    }
    fn energy(&self, g: &WallGeom) -> Option<f64> {
        self.as_ref().map_or(Some(0.0), |w| w.energy(g))
    }
    fn active(&self) -> bool {
        self.as_ref().is_some_and(W::active)
    }
    fn stiffness(&self, b: &Body, load: f64) -> Option<Stiffness> {
        self.as_ref().and_then(|w| w.stiffness(b, load))
    }
}
impl<B: BodyForce> BodyForce for Option<B> {
    #[inline]
    fn eval(&self, pos: Vec3, b: &Body, env: &Environment) -> BodyOut {
        self.as_ref().map_or(BodyOut::ZERO, |f| f.eval(pos, b, env))
    }
    fn energy(&self, pos: Vec3, b: &Body, env: &Environment) -> Option<f64> {
        self.as_ref().map_or(Some(0.0), |f| f.energy(pos, b, env))
    }
    fn active(&self) -> bool {
        self.as_ref().is_some_and(B::active)
    }
}
impl<M: Force> Force for Option<M> {
    fn query_radius(&self, p: &Particles) -> f64 {
        self.as_ref().map_or(0.0, |m| m.query_radius(p))
    }
    fn accumulate<Q: NeighbourQuery>(
        &mut self,
        sys: &SystemView<'_>,
        q: &Q,
        f: &mut [Vec3],
        t: &mut [Vec3],
    ) -> Result<()> {
        match self {
            Some(m) => m.accumulate(sys, q, f, t),
            None => Ok(()),
        }
    }
    fn active(&self) -> bool {
        self.as_ref().is_some_and(M::active)
    }
    fn needs_query(&mut self, sys: &SystemView<'_>) -> bool {
        self.as_mut().is_some_and(|m| m.needs_query(sys))
    }
    fn invalidate(&mut self) {
        if let Some(m) = self {
            m.invalidate();
        }
    }
    fn save_state(&self) -> ForceState {
        self.as_ref().map_or_else(ForceState::empty, M::save_state)
    }
    /// Switched off (`None`): a state is dropped (no law to take it).
    fn load_state(&mut self, state: &ForceState) -> Result<()> {
        match self {
            Some(m) => m.load_state(state),
            None => Ok(()),
        }
    }
}

fn sum_energies(parts: &[Option<f64>]) -> Option<f64> {
    parts.iter().try_fold(0.0, |acc, e| e.map(|e| acc + e))
}

macro_rules! impl_tuples {
    ($($name:ident $idx:tt),+) => {
        impl<$($name: PairForce),+> PairForce for ($($name,)+) {
            type History = ($($name::History,)+);
            fn cutoff(&self) -> f64 {
                f64::NEG_INFINITY $(.max(self.$idx.cutoff()))+
            }
            #[inline]
            fn eval(&self, g: &PairGeom, h: &mut Self::History, dt: f64) -> PairOut {
                PairOut::ZERO $(+ self.$idx.eval(g, &mut h.$idx, dt))+
            }
            fn energy(&self, g: &PairGeom) -> Option<f64> {
                sum_energies(&[$(self.$idx.energy(g)),+])
            }
            fn active(&self) -> bool {
                false $(|| self.$idx.active())+
            }
            fn stiffness(&self, i: &Body, j: &Body, load: f64) -> Option<Stiffness> {
                sum_stiffness(&[$(self.$idx.stiffness(i, j, load)),+])
            }
        }
        impl<$($name: WallForce),+> WallForce for ($($name,)+) {
            type History = ($($name::History,)+);
            fn cutoff(&self) -> f64 {
                f64::NEG_INFINITY $(.max(self.$idx.cutoff()))+
            }
            #[inline]
            fn eval(&self, g: &WallGeom, h: &mut Self::History, dt: f64) -> BodyOut {
                BodyOut::ZERO $(+ self.$idx.eval(g, &mut h.$idx, dt))+
            }
            fn energy(&self, g: &WallGeom) -> Option<f64> {
                sum_energies(&[$(self.$idx.energy(g)),+])
            }
            fn active(&self) -> bool {
                false $(|| self.$idx.active())+
            }
            fn stiffness(&self, b: &Body, load: f64) -> Option<Stiffness> {
                sum_stiffness(&[$(self.$idx.stiffness(b, load)),+])
            }
        }
        impl<$($name: BodyForce),+> BodyForce for ($($name,)+) {
            #[inline]
            fn eval(&self, pos: Vec3, b: &Body, env: &Environment) -> BodyOut {
                BodyOut::ZERO $(+ self.$idx.eval(pos, b, env))+
            }
            fn energy(&self, pos: Vec3, b: &Body, env: &Environment) -> Option<f64> {
                sum_energies(&[$(self.$idx.energy(pos, b, env)),+])
            }
            fn active(&self) -> bool {
                false $(|| self.$idx.active())+
            }
        }
        impl<$($name: Force),+> Force for ($($name,)+) {
            fn query_radius(&self, p: &Particles) -> f64 {
                0.0f64 $(.max(self.$idx.query_radius(p)))+
            }
            fn accumulate<Q: NeighbourQuery>(&mut self, sys: &SystemView<'_>, q: &Q, f: &mut [Vec3], t: &mut [Vec3]) -> Result<()> {
                $( if self.$idx.active() { self.$idx.accumulate(sys, q, f, t)?; } )+
                Ok(())
            }
            fn invalidate(&mut self) {
                $( self.$idx.invalidate(); )+
            }
            fn save_state(&self) -> ForceState {
                let mut s = ForceState::empty();
                $( s.push_member($idx, self.$idx.save_state()); )+
                s
            }
            /// Each member takes its parts, in order; on an error the members
            /// before it have taken theirs (the engine then drops them all).
            fn load_state(&mut self, state: &ForceState) -> Result<()> {
                $( self.$idx.load_state(&state.member($idx))?; )+
                Ok(())
            }
            fn active(&self) -> bool {
                false $(|| self.$idx.active())+
            }
            fn needs_query(&mut self, sys: &SystemView<'_>) -> bool {
                // every active member is asked (no short circuit): each sees the state
                let mut any = false;
                $( if self.$idx.active() { any |= self.$idx.needs_query(sys); } )+
                any
            }
        }
    };
}

impl_tuples!(A 0);
impl_tuples!(A 0, B 1);
impl_tuples!(A 0, B 1, C 2);
impl_tuples!(A 0, B 1, C 2, D 3);
impl_tuples!(A 0, B 1, C 2, D 3, E 4);
impl_tuples!(A 0, B 1, C 2, D 3, E 4, F 5);
impl_tuples!(A 0, B 1, C 2, D 3, E 4, F 5, G 6);
impl_tuples!(A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7);

/// Id pair key (smaller id first) used to store per-pair histories.
#[inline]
#[must_use]
pub fn pair_key(a: ParticleId, b: ParticleId) -> u64 {
    let (lo, hi) = if a < b { (a, b) } else { (b, a) };
    ((lo as u64) << 32) | hi as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear spring F = k·(−gap) for gap < 0 with a step counter as history.
    struct Spring(f64);
    impl PairForce for Spring {
        type History = u32;
        fn cutoff(&self) -> f64 {
            0.0
        }
        fn eval(&self, g: &PairGeom, h: &mut u32, _dt: f64) -> PairOut {
            *h += 1;
            if g.gap < 0.0 {
                PairOut::central(self.0 * g.gap * g.n)
            } else {
                PairOut::ZERO
            }
        }
        fn energy(&self, g: &PairGeom) -> Option<f64> {
            Some(0.5 * self.0 * g.gap.min(0.0).powi(2))
        }
    }
    /// Constant attraction of range 1, no energy.
    struct Pull;
    impl PairForce for Pull {
        type History = ();
        fn cutoff(&self) -> f64 {
            1.0
        }
        fn eval(&self, g: &PairGeom, _: &mut (), _: f64) -> PairOut {
            PairOut::central(if g.gap <= 1.0 { g.n } else { Vec3::ZERO })
        }
    }

    fn geom(gap: f64) -> PairGeom {
        let b = Body { radius: 1.0, mass: 1.0, ..Default::default() };
        PairGeom::new(Vec3::new(2.0 + gap, 0.0, 0.0), b, b)
    }

    #[test]
    fn tuple_sums_outputs_and_keeps_histories_apart() {
        let law = (Spring(2.0), Pull, Spring(3.0));
        let mut h = <(Spring, Pull, Spring) as PairForce>::History::default();
        let out = law.eval(&geom(-0.5), &mut h, 0.1);
        assert_eq!(h, (1, (), 1));
        // 2·(−0.5) + 1 + 3·(−0.5) = −1.5 along +x
        assert!((out.force.x + 1.5).abs() < 1e-15);
        assert_eq!(law.cutoff(), 1.0);
        assert_eq!(law.energy(&geom(-0.5)), None, "Pull has no energy");
        let e = (Spring(2.0), Spring(3.0)).energy(&geom(-0.5)).unwrap();
        assert!((e - 0.5 * 5.0 * 0.25).abs() < 1e-15);
    }

    #[test]
    fn option_and_unit_are_switches() {
        let off: Option<Spring> = None;
        assert!(!off.active() && off.cutoff() == f64::NEG_INFINITY);
        assert_eq!(off.eval(&geom(-0.5), &mut 0, 0.1), PairOut::ZERO);
        let on = Some(Spring(1.0));
        assert!(on.active());
        assert!(!PairForce::active(&()) && !PairForce::active(&((), None::<Pull>)));
        assert_eq!(std::mem::size_of::<<((), Pull) as PairForce>::History>(), 0);
    }

    /// A spring that reports its stiffness.
    struct Stiff(f64);
    impl PairForce for Stiff {
        type History = ();
        fn cutoff(&self) -> f64 {
            0.0
        }
        fn eval(&self, g: &PairGeom, _: &mut (), _dt: f64) -> PairOut {
            PairOut::central(self.0 * g.gap.min(0.0) * g.n)
        }
        fn stiffness(&self, _i: &Body, _j: &Body, _load: f64) -> Option<Stiffness> {
            Some(Stiffness::new(self.0, 0.5))
        }
    }

    #[test]
    fn stiffness_reports_compose() {
        let b = Body { radius: 1.0, mass: 1.0, ..Default::default() };
        // unknown by default, forwarded by Option, summed (in parallel) by tuples
        assert_eq!(Spring(2.0).stiffness(&b, &b, 1.0), None);
        assert_eq!(PairForce::stiffness(&(), &b, &b, 1.0), None);
        assert_eq!(None::<Stiff>.stiffness(&b, &b, 1.0), None);
        assert_eq!(Some(Stiff(3.0)).stiffness(&b, &b, 1.0), Some(Stiffness::new(3.0, 0.5)));
        assert_eq!((Spring(2.0), Stiff(3.0), Stiff(4.0)).stiffness(&b, &b, 1.0), Some(Stiffness::new(7.0, 1.0)));
        assert_eq!((Spring(2.0), ()).stiffness(&b, &b, 1.0), None);
        assert_eq!(WallForce::stiffness(&(), &b, 1.0), None);
    }

    #[test]
    fn pair_key_is_symmetric() {
        assert_eq!(pair_key(3, 9), pair_key(9, 3));
        assert_ne!(pair_key(3, 9), pair_key(3, 10));
    }

    #[test]
    fn brute_force_rings_partition_particles() {
        let d = Domain::film(10.0, 10.0).unwrap();
        let mut p = Particles::new();
        let m = crate::Material::silica();
        for k in 0..50 {
            let x = (k as f64 * 3.7) % 10.0;
            let y = (k as f64 * 1.3) % 10.0;
            p.push_sphere(Vec3::new(x, y, 1.0), 0.1, &m, 0).unwrap();
        }
        let q = BruteForceQuery { particles: &p, domain: &d, ring_width: 1.0 };
        let mut count = 0;
        let mut ring = 0;
        while q.for_each_in_ring(0, ring, |_, _| count += 1) {
            ring += 1;
        }
        assert_eq!(count, 49);
        // A long thin box: the far corners are reached too.
        let d2 = Domain::film(1.0, 20.0).unwrap();
        let q2 = BruteForceQuery { particles: &p, domain: &d2, ring_width: 0.5 };
        let (mut count2, mut ring2) = (0, 0);
        while q2.for_each_in_ring(0, ring2, |_, _| count2 += 1) {
            ring2 += 1;
        }
        assert_eq!(count2, 49);
        let mut within = 0;
        q.for_each_within(0, 3.0, |_, dd| {
            assert!(dd.length() <= 3.0);
            within += 1;
        });
        assert!(within > 0);
    }
}
