//! Lateral capillary immersion force with visibility screening (the paper's
//! Eq. 6 and Fig. 3) as a many-body [`Force`], and its unscreened two-body
//! form as a [`PairForce`].
//!
//! # Law
//!
//! Between two protruding spheres i and j, in the x–y plane, along the
//! horizontal minimum-image separation d = (x_j − x_i)_xy, L = |d|:
//!
//! `F_i = 2πγ Q_i Q_j β_ij g(L̂)/L̂ · d`,  `L̂ = max(L, r_i + r_j)`,
//!
//! with `g(L) = 1/L` ([`LateralLaw::InverseDistance`], the paper) or
//! `g(L) = q K₁(qL)` ([`LateralLaw::BesselK1`]). Attractive (towards j) for
//! Q_i Q_j > 0, repulsive for Q_i Q_j < 0; magnitude 2πγ Q_i Q_j β g(L) for
//! L ≥ r_i + r_j.
//!
//! **Regularisation below contact**: for L < r_i + r_j the magnitude falls
//! linearly, `2πγ Q_i Q_j β g(r_i + r_j) · L/(r_i + r_j)` (a harmonic core):
//! continuous at contact, bounded by its contact value, zero with a
//! well-defined (zero) vector at L = 0, so overlapping or vertically stacked
//! spheres get no singular force.
//!
//! # Visible ratio β (Fig. 3)
//!
//! Seen from i's centre, in horizontal projection, sphere j covers the
//! bearing interval `φ_j ± asin(min(r_j/L, 1))` (2 asin(r_j/L) wide; half a
//! circle when i's centre lies under j's disc). β_ij is the fraction of that
//! interval not covered by the intervals of protruding spheres **strictly
//! nearer** to i (by horizontal centre distance). Spheres whose distances
//! agree to a relative 1e-10 form one shell and do not hide each other
//! (each is tested against the strictly nearer ones only), so the result
//! does not depend on storage order. Angles below 1e-12 rad are rounding:
//! gaps between covered intervals narrower than that count as closed
//! (touching spheres of a perfect lattice close the horizon exactly), a
//! sphere with less than that visible is hidden (β = 0), and one with less
//! than that covered is fully visible (β = 1).
//!
//! Search: rings outward from i over a cell list of the protruding spheres
//! alone (cells about one protruding sphere wide, at least the engine
//! query's ring width: submerged spheres and empty space cost nothing);
//! after ring k every sphere nearer than k·w (w the ring width) is known,
//! so candidates are processed in order of distance up to there, and the
//! search stops as soon as the covered set is the whole circle, or at the
//! maximum radius (default and upper limit: half the shorter box side).
//! Cost per protruding sphere O(k log k) for the k candidates seen before
//! the horizon closes, independent of N in a film whose horizons close;
//! where they do not (few protruding spheres), every protruding sphere
//! within the maximum radius is seen, O(N_p) each: set
//! [`LateralCapillary::with_max_radius`] to bound it. The engine's
//! [`NeighbourQuery`] only supplies the minimum ring width; the
//! separations are `Domain::min_image(x_j − x_i)`, as its query reports them.
//!
//! **Screening** ([`Screening`]): the default is symmetric,
//! β̄_ij = (β_ij + β_ji)/2 applied to both spheres (Newton's third law,
//! momentum conserved); [`Screening::OneSided`] is the paper's literal
//! form, F_i with β_ij and F_j with β_ji.
//!
//! Spheres that do not protrude take no part: they neither feel, exert nor
//! hide anything.
//!
//! # Visibility-list reuse
//!
//! The search is by far the dominant cost (in a sparse layer ~100
//! candidates per sphere, ~16 µs per sphere per evaluation), and β changes
//! little while the spheres move little. So, like a Verlet list, a fresh
//! search records the screened pairs (i, j, β̄_ij or β_ij/β_ji), and later
//! evaluations reuse them with the **current** charges and separations
//! (forces stay continuous in the positions; only β is frozen), until a
//! protruding sphere has moved horizontally by more than δ_β (× the
//! smallest protruding radius; measured choice
//! [`RECOMMENDED_REBUILD_THRESHOLD`]), the protrusion set or the particles
//! change, or an optional age cap is reached
//! ([`LateralCapillary::with_rebuild_threshold`],
//! [`LateralCapillary::with_max_list_age`]). δ_β = 0, the **default**,
//! searches at every evaluation and keeps no list. The list is part of a
//! checkpoint ([`Force::save_state`] / [`Force::load_state`]), so with
//! reuse on a restored run takes the same decisions as the uninterrupted
//! one, bit for bit. An evaluation that searches
//! returns bitwise the forces of δ_β = 0; a reused one equals
//! 2πγ Q_i Q_j β g(L̂)/L̂ · d summed over the cached pairs
//! ([`LateralCapillary::screened_pairs`]) to rounding, and conserves
//! momentum in symmetric mode. Reuse is an approximation of the
//! screening, not of the pair law: measured force errors and the effect on
//! aggregation kinetics are tabulated in the crate's documentation
//! (docs/physics.md, "Visibility-list reuse").

mod reuse;
mod rings;

use crate::bessel::k0_k1;
use crate::geometry::{nan_height, protrudes, CapillaryParams};
use dryfilm_core::error::check_positive;
use dryfilm_core::{Error, Force, ForceState, NeighbourQuery, PairForce, PairGeom, PairOut, Result, SystemView, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Relative tolerance under which two horizontal distances count as equal \[-\].
pub const DISTANCE_TIE_TOLERANCE: f64 = 1e-10;
/// Gaps between covered bearing intervals narrower than this are closed \[rad\].
pub const ANGLE_TOLERANCE: f64 = 1e-12;
/// Recommended visibility-list rebuild threshold δ_β / r \[-\], for
/// [`LateralCapillary::with_rebuild_threshold`]: the β list is searched
/// afresh once a protruding sphere has moved horizontally by more than this
/// fraction of the smallest protruding radius since the last search.
/// Measured in a sparse Brownian monolayer: ~70× cheaper than searching
/// every step, no detectable effect on the aggregation rate (0.05 r:
/// +2.6 % contacts; 0.1 r: +12 %). Not the default (0: no reuse), which
/// keeps restarts bit-identical.
pub const RECOMMENDED_REBUILD_THRESHOLD: f64 = 0.02;

/// Distance dependence of the lateral force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LateralLaw {
    /// g(L) = 1/L: the paper's Eq. 6a, the r ≪ L ≪ 1/q limit. Default.
    #[default]
    InverseDistance,
    /// g(L) = q K₁(qL) (Kralchevsky–Nagayama), for large L or thick films.
    BesselK1 {
        /// Inverse capillary length q \[1/m\], > 0.
        q: f64,
    },
}

impl LateralLaw {
    /// The kernel g(L) \[1/m\] at horizontal distance `l` \[m\]; the force
    /// magnitude is 2πγ Q_i Q_j β g(L). No regularisation (g(0) = ∞).
    #[inline]
    #[must_use]
    pub fn kernel(&self, l: f64) -> f64 {
        match *self {
            LateralLaw::InverseDistance => 1.0 / l,
            LateralLaw::BesselK1 { q } => q * k0_k1(q * l).1,
        }
    }

    /// Dimensionless potential Φ(L) with U = 2πγ Q_i Q_j Φ (β = 1) and the
    /// regularised force, zero at contact `lc = r_i + r_j` \[m\]: ln(L/lc)
    /// (inverse distance) or K₀(q lc) − K₀(qL) (Bessel) for L ≥ lc, and
    /// g(lc)(L² − lc²)/(2 lc) below. `l` \[m\].
    #[must_use]
    pub fn potential(&self, l: f64, lc: f64) -> f64 {
        if l < lc {
            return self.kernel(lc) * (l * l - lc * lc) / (2.0 * lc);
        }
        match *self {
            LateralLaw::InverseDistance => (l / lc).ln(),
            LateralLaw::BesselK1 { q } => k0_k1(q * lc).0 - k0_k1(q * l).0,
        }
    }

    fn validate(self) -> Result<Self> {
        if let LateralLaw::BesselK1 { q } = self {
            check_positive("inverse capillary length q [1/m]", q)?;
        }
        Ok(self)
    }
}

/// How the visible ratio enters the two spheres' forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Screening {
    /// β̄_ij = (β_ij + β_ji)/2 on both spheres: Newton's third law holds
    /// pair by pair, total momentum is conserved. Default.
    #[default]
    Symmetric,
    /// The paper's one-sided form: sphere i feels β_ij, j feels β_ji.
    OneSided,
}

/// Counters of the last evaluation.
///
/// The search counters (`visible_pairs`, `candidates`, `rings`,
/// `closed_horizons`) describe the fresh search that built the visibility
/// list in use: on an evaluation that reuses the list they are those of
/// the last search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct LateralStats {
    /// Protruding spheres.
    pub protruding: usize,
    /// Directed pairs (i sees j) with β_ij > 0.
    pub visible_pairs: usize,
    /// Candidates whose visibility was computed (summed over i).
    pub candidates: usize,
    /// Rings scanned (summed over i).
    pub rings: usize,
    /// Spheres whose horizon closed before the maximum radius.
    pub closed_horizons: usize,
    /// The evaluation searched afresh (always, with δ_β = 0); false when it
    /// reused the visibility list, or when fewer than two spheres protrude.
    pub rebuilt: bool,
    /// Evaluations served by the current visibility list, this one and the
    /// building one included (0 without a list: δ_β = 0, or fewer than two
    /// protruding spheres).
    pub list_age: u64,
    /// Pairs (i, j), i ≠ j, in the visibility list (0 without a list).
    pub screened_pairs: usize,
}

/// A sphere visible from another, as reported by [`LateralCapillary::visible_from`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Visible {
    /// Storage index of the visible sphere j.
    pub index: usize,
    /// One-sided visible ratio β_ij as seen from i \[-\], in (0, 1].
    pub beta: f64,
    /// Horizontal distance L_ij \[m\].
    pub distance: f64,
    /// Minimum-image separation x_j − x_i \[m\] (as the query reported it).
    pub separation: Vec3,
}

/// A pair of the cached visibility list, as reported by
/// [`LateralCapillary::screened_pairs`]: the force on `i` is
/// `2πγ Q_i Q_j beta_i g(L̂)/L̂ · d` and on `j` is
/// `−2πγ Q_i Q_j beta_j g(L̂)/L̂ · d`, with d the current horizontal
/// separation x_j − x_i (the minimum image of the last search, followed
/// continuously).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenedPair {
    /// Storage index of sphere i.
    pub i: usize,
    /// Storage index of sphere j.
    pub j: usize,
    /// Ratio applied to i's force \[-\]: (β_ij + β_ji)/2 (symmetric
    /// screening) or β_ij (one-sided), in \[0, 1\].
    pub beta_i: f64,
    /// Ratio applied to j's force \[-\]: (β_ij + β_ji)/2 or β_ji, in \[0, 1\].
    pub beta_j: f64,
    /// Horizontal separation x_j − x_i at the last search \[m\] (z = 0).
    pub separation: Vec3,
}

#[derive(Debug, Clone, Copy)]
struct Cand {
    j: usize,
    id: u32,
    l: f64,
    dx: f64,
    dy: f64,
    phi: f64,
    half: f64,
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    charge: Vec<f64>,
    protr: Vec<bool>,
    pool: Vec<Cand>,
    arcs: Vec<(f64, f64)>,
    /// Storage indices of the protruding spheres, ascending.
    active: Vec<u32>,
    /// One per block of [`SEARCH_BLOCK`] protruding spheres.
    blocks: Vec<Block>,
    /// The protruding spheres binned for the ring search.
    grid: rings::RingGrid,
}

/// Number of protruding spheres one task of the fresh search handles. One
/// search costs 1–20 µs (dense to sparse layer), so a block is 16–320 µs of
/// work: far above rayon's per-task overhead, while the paper's 841–1683
/// spheres still give dozens of blocks to balance.
const SEARCH_BLOCK: usize = 16;

/// Output of one block of the fresh search. The candidate pool and the
/// covered arcs are scratch of the task that searches the block, not of
/// the block: they hold one sphere's search at a time, and a film of 10⁶
/// spheres has 6·10⁴ blocks (per-block pools cost ≈ 200 B per sphere).
#[derive(Debug, Clone, Default)]
struct Block {
    /// The visibilities found, in (i, distance, id) order. The visibility
    /// list is built from these directly ([`reuse::VisCache::build`]), with
    /// no second copy.
    found: Vec<reuse::Directed>,
    stats: LateralStats,
}

/// Lateral capillary immersion force between protruding spheres, screened
/// by the visible ratio β (see the [module docs](self)).
///
/// Holds reusable scratch (per-sphere charges, candidate pool, covered
/// arcs) and the visibility list: after the first evaluation of a system,
/// evaluations do not allocate unless the system or the list grows (a
/// fresh search inside a rayon pool gives each of its tasks a candidate
/// pool of its own: a few small allocations per fresh search).
///
/// **Visibility-list reuse** (off by default; recommended δ_β =
/// [`RECOMMENDED_REBUILD_THRESHOLD`] r): β is frozen between fresh
/// searches, like a Verlet list; see
/// [`with_rebuild_threshold`](Self::with_rebuild_threshold).
///
/// Determinism: β_ij is a function of the minimum-image separations alone,
/// bitwise independent of storage order and of the ring width. Forces are
/// the same for any storage order up to floating-point summation order; in
/// [`Screening::OneSided`] mode, with a query that reports
/// `d = min_image(x_j − x_i)` bitwise as [`dryfilm_core::BruteForceQuery`]
/// does, the forces of a fresh search are bitwise independent of it (each
/// sphere sums its pairs in (distance, id) order). With reuse, the result
/// is a bitwise function of the sequence of evaluated states (the rebuild
/// decisions depend on it alone, not on threads or timing).
#[derive(Clone)]
pub struct LateralCapillary {
    params: CapillaryParams,
    law: LateralLaw,
    screening: Screening,
    max_radius: Option<f64>,
    rebuild_threshold: f64,
    max_list_age: u64,
    scratch: Scratch,
    cache: reuse::VisCache,
    stats: LateralStats,
    evaluations: u64,
    rebuilds: u64,
    /// The answer of the last [`Force::needs_query`], for the evaluation
    /// that follows it on the same state (saves repeating its work).
    announced: Option<Announced>,
}

/// What [`Force::needs_query`] found, and for which state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Announced {
    state: StateKey,
    protruding: usize,
    reuse: bool,
}

/// Identifies the state of one evaluation: time and interface height (bits),
/// particle count and the address of the positions. Between the engine's
/// `needs_query` and `accumulate` of one step none of them changes.
type StateKey = (u64, u64, usize, usize);

fn state_key(sys: &SystemView<'_>) -> StateKey {
    (
        sys.env.time.to_bits(),
        sys.env.interface.height.to_bits(),
        sys.particles.len(),
        sys.particles.pos().as_ptr() as usize,
    )
}

impl std::fmt::Debug for LateralCapillary {
    /// The parameters and the last statistics (not the scratch buffers).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LateralCapillary")
            .field("params", &self.params)
            .field("law", &self.law)
            .field("screening", &self.screening)
            .field("max_radius", &self.max_radius)
            .field("rebuild_threshold", &self.rebuild_threshold)
            .field("max_list_age", &self.max_list_age)
            .field("stats", &self.stats)
            .field("evaluations", &self.evaluations)
            .field("rebuilds", &self.rebuilds)
            .finish_non_exhaustive()
    }
}

impl Default for LateralCapillary {
    /// [`LateralCapillary::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

impl LateralCapillary {
    /// The force with the given parameters, 1/L law, symmetric screening,
    /// maximum radius half the shorter box side, no visibility-list reuse
    /// (δ_β = 0: a fresh search at every evaluation).
    #[must_use]
    pub fn new(params: CapillaryParams) -> Self {
        Self {
            params,
            law: LateralLaw::InverseDistance,
            screening: Screening::Symmetric,
            max_radius: None,
            rebuild_threshold: 0.0,
            max_list_age: u64::MAX,
            scratch: Scratch::default(),
            cache: reuse::VisCache::default(),
            stats: LateralStats::default(),
            evaluations: 0,
            rebuilds: 0,
            announced: None,
        }
    }

    /// The paper's law (γ = 72.75 mN/m assumed, θ = 60°, flat film, 1/L),
    /// with the crate's default symmetric screening; add
    /// `.with_screening(Screening::OneSided)` for the paper's literal form.
    #[must_use]
    pub fn paper() -> Self {
        Self::new(CapillaryParams::paper())
    }

    /// Sets the distance law; errors if the Bessel law's q is not positive
    /// and finite.
    pub fn with_law(mut self, law: LateralLaw) -> Result<Self> {
        self.law = law.validate()?;
        self.cache.clear();
        Ok(self)
    }

    /// Sets the screening mode.
    #[must_use]
    pub fn with_screening(mut self, screening: Screening) -> Self {
        self.screening = screening;
        self.cache.clear();
        self
    }

    /// Sets the largest horizontal search radius \[m\] (> 0, finite); at
    /// evaluation it is capped at half the shorter box side.
    pub fn with_max_radius(mut self, radius: f64) -> Result<Self> {
        self.max_radius = Some(check_positive("maximum search radius [m]", radius)?);
        self.cache.clear();
        Ok(self)
    }

    /// Sets the visibility-list rebuild threshold `delta` = δ_β / r \[-\]
    /// (≥ 0, finite; default 0 = no reuse; recommended
    /// [`RECOMMENDED_REBUILD_THRESHOLD`]).
    ///
    /// A fresh search records the screened pairs (i, j, β); later
    /// evaluations reuse them with the **current** charges Q_i, Q_j and
    /// separations (the force stays continuous in the positions, only β
    /// is frozen) until one of:
    ///
    /// * a protruding sphere has moved horizontally (minimum image) by more
    ///   than δ_β = `delta` × the smallest protruding radius since the
    ///   search (a non-finite position counts as moved);
    /// * the set of protruding spheres changes (a sphere that leaves the
    ///   interface stops feeling and exerting force at once; one that
    ///   reaches it takes part at once);
    /// * the particles change (count, ids or storage order, radii) or the
    ///   box does;
    /// * the list has served [`with_max_list_age`](Self::with_max_list_age)
    ///   evaluations.
    ///
    /// `delta = 0` searches afresh at every evaluation (no list; the
    /// forces are then bitwise those without reuse). The evaluation that
    /// searches afresh returns bitwise the forces of `delta = 0`.
    pub fn with_rebuild_threshold(mut self, delta: f64) -> Result<Self> {
        self.rebuild_threshold =
            dryfilm_core::error::check_non_negative("visibility rebuild threshold δ_β/r [-]", delta)?;
        self.cache.clear();
        Ok(self)
    }

    /// Caps the age of the visibility list: a fresh search at least every
    /// `evaluations` evaluations (≥ 1; 1 = every evaluation; default no
    /// cap). Errors on 0.
    pub fn with_max_list_age(mut self, evaluations: u64) -> Result<Self> {
        if evaluations == 0 {
            return Err(Error::invalid("maximum visibility-list age [evaluations]", 0.0, "≥ 1"));
        }
        self.max_list_age = evaluations;
        self.cache.clear();
        Ok(self)
    }

    /// The rebuild threshold δ_β / r \[-\] (0: no reuse).
    #[must_use]
    pub fn rebuild_threshold(&self) -> f64 {
        self.rebuild_threshold
    }
    /// The largest number of evaluations one visibility list serves
    /// (`u64::MAX`: no cap).
    #[must_use]
    pub fn max_list_age(&self) -> u64 {
        self.max_list_age
    }
    /// Evaluations ([`Force::accumulate`] calls that got past the input
    /// checks) since construction.
    #[must_use]
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }
    /// Evaluations that searched afresh since construction.
    #[must_use]
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Drops the visibility list: the next evaluation searches afresh
    /// (e.g. after a restart, to make a continued run take the same
    /// decisions as a restarted one).
    pub fn invalidate(&mut self) {
        self.cache.clear();
    }

    /// The pairs of the visibility list in use, with the ratios applied to
    /// each side (empty without a list: δ_β = 0, fewer than two protruding
    /// spheres, or before the first evaluation). Diagnostic.
    #[must_use]
    pub fn screened_pairs(&self) -> impl ExactSizeIterator<Item = ScreenedPair> + '_ {
        let links = if self.cache.valid { &self.cache.links[..] } else { &[] };
        links.iter().map(|l| ScreenedPair {
            i: l.a as usize,
            j: l.b as usize,
            beta_i: l.beta_a,
            beta_j: l.beta_b,
            separation: Vec3::new(l.dx, l.dy, 0.0),
        })
    }

    /// The capillary parameters.
    #[must_use]
    pub fn params(&self) -> &CapillaryParams {
        &self.params
    }
    /// The distance law.
    #[must_use]
    pub fn law(&self) -> LateralLaw {
        self.law
    }
    /// The screening mode.
    #[must_use]
    pub fn screening(&self) -> Screening {
        self.screening
    }
    /// Counters of the last evaluation.
    #[must_use]
    pub fn stats(&self) -> LateralStats {
        self.stats
    }

    /// The search radius used in a box of sides `lx`, `ly` \[m\]: the user's
    /// value capped at min(lx, ly)/2, or min(lx, ly)/2 \[m\].
    #[must_use]
    pub fn effective_max_radius(&self, lx: f64, ly: f64) -> f64 {
        let half = 0.5 * lx.min(ly);
        self.max_radius.map_or(half, |r| r.min(half))
    }

    /// Unscreened (β = 1) force magnitude \[N\] between charges `qi`, `qj`
    /// \[m\] of spheres of radii `ri`, `rj` \[m\] at horizontal distance `l` \[m\],
    /// regularised below contact; positive = attractive.
    #[must_use]
    pub fn pair_force(&self, qi: f64, qj: f64, l: f64, ri: f64, rj: f64) -> f64 {
        let lc = ri + rj;
        let lh = l.max(lc);
        2.0 * PI * self.params.surface_tension() * qi * qj * self.law.kernel(lh) * l.min(lh) / lh
    }

    /// Unscreened (β = 1) pair potential \[J\], zero at contact (see
    /// [`LateralLaw::potential`]); `qi`, `qj`, `l`, `ri`, `rj` as in
    /// [`pair_force`](Self::pair_force).
    #[must_use]
    pub fn pair_energy(&self, qi: f64, qj: f64, l: f64, ri: f64, rj: f64) -> f64 {
        2.0 * PI * self.params.surface_tension() * qi * qj * self.law.potential(l, ri + rj)
    }

    /// Charges and protrusion flags into scratch; returns the number of
    /// protruding spheres.
    fn prepare(&mut self, sys: &SystemView<'_>) -> Result<usize> {
        let h = sys.env.interface.height;
        if h.is_nan() {
            return Err(nan_height(h));
        }
        let p = sys.particles;
        let n = p.len();
        let Scratch { charge, protr, .. } = &mut self.scratch;
        charge.clear();
        protr.clear();
        let mut count = 0;
        for (x, &r) in p.pos().iter().zip(p.radius()) {
            let on = protrudes(h, x.z, r);
            protr.push(on);
            charge.push(if on { self.params.charge(h, x.z, r) } else { 0.0 });
            count += on as usize;
        }
        debug_assert_eq!(charge.len(), n);
        Ok(count)
    }

    /// The spheres visible from sphere `i` (storage index) with their
    /// one-sided β_ij, in order of distance, into `out` (cleared first).
    /// Empty when i does not protrude. Errors on a NaN interface height, an
    /// index out of range or a bad ring width. Recomputes every sphere's
    /// charge, so a call costs O(N) plus the search (a diagnostic, not for
    /// hot loops).
    pub fn visible_from<Q: NeighbourQuery>(
        &mut self,
        sys: &SystemView<'_>,
        q: &Q,
        i: usize,
        out: &mut Vec<Visible>,
    ) -> Result<()> {
        out.clear();
        let n = sys.particles.len();
        if i >= n {
            return Err(Error::Index { field: "sphere index", index: i, len: n });
        }
        self.announced = None; // the scratch is overwritten below
        self.prepare(sys)?;
        if !self.scratch.protr[i] {
            return Ok(());
        }
        let w = ring_width(q)?;
        let max_r = self.effective_max_radius(sys.domain.lx(), sys.domain.ly());
        let Scratch { protr, pool, arcs, active, grid, .. } = &mut self.scratch;
        active.clear();
        active.extend((0..n as u32).filter(|&k| protr[k as usize]));
        grid.rebuild(sys.particles.pos(), active, sys.domain, w);
        let gq = grid.query(sys.particles.pos(), sys.domain);
        let mut stats = LateralStats::default();
        let ctx = Ctx { protr, radius: sys.particles.radius(), ids: sys.particles.ids(), max_r, w: gq.ring_width() };
        search(&ctx, &gq, i, pool, arcs, &mut stats, |c, beta| {
            out.push(Visible { index: c.j, beta, distance: c.l, separation: Vec3::new(c.dx, c.dy, 0.0) })
        });
        // the z component of the separation is not kept by the search: fill it in
        let pos = sys.particles.pos();
        for v in out.iter_mut() {
            v.separation.z = pos[v.index].z - pos[i].z;
        }
        Ok(())
    }
}

fn ring_width<Q: NeighbourQuery>(q: &Q) -> Result<f64> {
    let w = q.ring_width();
    check_positive("ring width of the neighbour query [m]", w)
}

struct Ctx<'a> {
    protr: &'a [bool],
    radius: &'a [f64],
    ids: &'a [u32],
    max_r: f64,
    w: f64,
}

#[inline]
fn tie(a: f64, b: f64) -> bool {
    b - a <= DISTANCE_TIE_TOLERANCE * b
}

/// The up to two pieces of `[phi − half, phi + half]` inside \[−π, π\].
#[inline]
fn pieces(phi: f64, half: f64) -> ([(f64, f64); 2], usize) {
    let (a, b) = (phi - half, phi + half);
    if a < -PI {
        ([(-PI, b), (a + 2.0 * PI, PI)], 2)
    } else if b > PI {
        ([(-PI, b - 2.0 * PI), (a, PI)], 2)
    } else {
        ([(a, b), (0.0, 0.0)], 1)
    }
}

/// Length of `[a, b]` covered by the sorted disjoint `arcs`.
#[inline]
fn covered(arcs: &[(f64, f64)], a: f64, b: f64) -> f64 {
    let mut k = arcs.partition_point(|x| x.1 <= a);
    let mut sum = 0.0;
    while k < arcs.len() && arcs[k].0 < b {
        sum += arcs[k].1.min(b) - arcs[k].0.max(a);
        k += 1;
    }
    sum
}

/// Inserts `[a, b]` into the sorted disjoint `arcs`, merging arcs closer
/// than [`ANGLE_TOLERANCE`].
#[inline]
fn insert(arcs: &mut Vec<(f64, f64)>, mut a: f64, mut b: f64) {
    let lo = arcs.partition_point(|x| x.1 < a - ANGLE_TOLERANCE);
    let hi = arcs.partition_point(|x| x.0 <= b + ANGLE_TOLERANCE);
    if lo < hi {
        a = a.min(arcs[lo].0);
        b = b.max(arcs[hi - 1].1);
        arcs[lo] = (a, b);
        arcs.drain(lo + 1..hi);
    } else {
        arcs.insert(lo, (a, b));
    }
}

#[inline]
fn horizon_closed(arcs: &[(f64, f64)]) -> bool {
    arcs.len() == 1 && arcs[0].0 <= -PI + ANGLE_TOLERANCE && arcs[0].1 >= PI - ANGLE_TOLERANCE
}

/// Ring search around `i`: calls `emit(candidate, β_ij)` for every sphere
/// with β_ij > 0, in order of (distance, id).
fn search<Q: NeighbourQuery, F: FnMut(&Cand, f64)>(
    ctx: &Ctx<'_>,
    q: &Q,
    i: usize,
    pool: &mut Vec<Cand>,
    arcs: &mut Vec<(f64, f64)>,
    stats: &mut LateralStats,
    mut emit: F,
) {
    pool.clear();
    arcs.clear();
    let max_r = ctx.max_r;
    let mut ring = 0usize;
    loop {
        stats.rings += 1;
        let more = q.for_each_in_ring(i, ring, |j, d| {
            if j != i && ctx.protr.get(j) == Some(&true) {
                let l = (d.x * d.x + d.y * d.y).sqrt();
                if l <= max_r {
                    pool.push(Cand { j, id: ctx.ids[j], l, dx: d.x, dy: d.y, phi: 0.0, half: 0.0 });
                }
            }
        });
        let reached = ring as f64 * ctx.w;
        let all_seen = !more || reached >= max_r;
        let by_distance = |a: &Cand, b: &Cand| a.l.total_cmp(&b.l).then(a.id.cmp(&b.id));
        let limit = if all_seen {
            pool.sort_unstable_by(by_distance);
            pool.len()
        } else {
            // everything nearer than `reached` is known: move those to the
            // front (keeping a margin so that no shell of equal distances is
            // split across rings) and sort only them
            let thr = reached * (1.0 - 2.0 * DISTANCE_TIE_TOLERANCE);
            let mut s = 0;
            let mut tail_min = f64::INFINITY;
            for k in 0..pool.len() {
                if pool[k].l < thr {
                    pool.swap(s, k);
                    s += 1;
                } else {
                    tail_min = tail_min.min(pool[k].l);
                }
            }
            pool[..s].sort_unstable_by(by_distance);
            while s > 0 && tie(pool[s - 1].l, tail_min) {
                tail_min = pool[s - 1].l;
                s -= 1;
            }
            s
        };
        let mut closed = false;
        let mut a = 0;
        while a < limit {
            let mut b = a + 1;
            while b < limit && tie(pool[b - 1].l, pool[b].l) {
                b += 1;
            }
            for c in &mut pool[a..b] {
                stats.candidates += 1;
                c.half = (ctx.radius[c.j] / c.l).min(1.0).asin();
                c.phi = c.dy.atan2(c.dx);
                let (ps, np) = pieces(c.phi, c.half);
                let hidden: f64 = ps[..np].iter().map(|&(x, y)| covered(arcs, x, y)).sum();
                // angles below ANGLE_TOLERANCE are rounding: snap to fully visible / hidden
                let open = 2.0 * c.half - hidden;
                let beta = if open <= ANGLE_TOLERANCE {
                    0.0
                } else if hidden <= ANGLE_TOLERANCE {
                    1.0
                } else {
                    (open / (2.0 * c.half)).clamp(0.0, 1.0)
                };
                if beta > 0.0 {
                    stats.visible_pairs += 1;
                    emit(c, beta);
                } else {
                    c.half = 0.0; // fully hidden: its interval adds nothing
                }
            }
            for c in &pool[a..b] {
                if c.half > 0.0 {
                    let (ps, np) = pieces(c.phi, c.half);
                    for &(x, y) in &ps[..np] {
                        insert(arcs, x, y);
                    }
                }
            }
            if horizon_closed(arcs) {
                closed = true;
                break;
            }
            a = b;
        }
        if closed {
            stats.closed_horizons += 1;
            break;
        }
        if all_seen {
            break;
        }
        pool.drain(..limit);
        ring += 1;
    }
}

/// Name of [`LateralCapillary`]'s saved state ([`Force::save_state`]).
const STATE_LAW: &str = "dryfilm-capillary::LateralCapillary";
/// Layout version of that state.
const STATE_VERSION: u32 = 1;

/// What [`LateralCapillary`] saves ([`Force::save_state`]), borrowed.
#[derive(Serialize)]
struct SavedRef<'a> {
    settings: String,
    cache: &'a reuse::VisCache,
    stats: LateralStats,
    evaluations: u64,
    rebuilds: u64,
}

/// The same, read back.
#[derive(Deserialize)]
struct Saved {
    /// The settings that built the list ([`LateralCapillary::settings_key`]).
    settings: String,
    cache: reuse::VisCache,
    stats: LateralStats,
    evaluations: u64,
    rebuilds: u64,
}

impl LateralCapillary {
    /// Whether the next evaluation at state `sys` will search afresh
    /// (false: fewer than two spheres protrude, or the visibility list will
    /// be reused), by the checks of [`accumulate`](Force::accumulate); an
    /// `accumulate` that follows on the same state (same time, interface
    /// height and particle storage) takes this answer instead of repeating
    /// them. True when the state is invalid (the evaluation reports it).
    pub fn will_search(&mut self, sys: &SystemView<'_>) -> bool {
        self.announced = None;
        let Ok(protruding) = self.prepare(sys) else {
            return true; // accumulate reports the error
        };
        let reuse = protruding >= 2
            && self.rebuild_threshold > 0.0
            && self.cache.would_reuse(sys, &self.scratch.protr, self.max_list_age);
        self.announced = Some(Announced { state: state_key(sys), protruding, reuse });
        protruding >= 2 && !reuse
    }

    /// Every setting the visibility list depends on, as text (f64 in Rust's
    /// shortest round-trip form): a saved list is taken over only by a law
    /// with the same settings.
    fn settings_key(&self) -> String {
        format!(
            "{:?}",
            (self.params, self.law, self.screening, self.max_radius, self.rebuild_threshold, self.max_list_age)
        )
    }
}

impl Force for LateralCapillary {
    fn invalidate(&mut self) {
        self.cache.clear();
    }
    /// The visibility list with everything its reuse decision reads (the
    /// reference positions, ids, radii and protrusion set of the search
    /// that built it, its age, the links in order), the settings that
    /// built it, and the counters ([`stats`](LateralCapillary::stats),
    /// [`evaluations`](LateralCapillary::evaluations),
    /// [`rebuilds`](LateralCapillary::rebuilds)).
    fn save_state(&self) -> ForceState {
        let saved = SavedRef {
            settings: self.settings_key(),
            cache: &self.cache,
            stats: self.stats,
            evaluations: self.evaluations,
            rebuilds: self.rebuilds,
        };
        ForceState::encode(STATE_LAW, STATE_VERSION, &saved)
    }
    /// Takes over a saved visibility list and the counters. An empty state
    /// drops the list (a fresh search at the next evaluation), and so does
    /// a list saved by a law with other settings (parameters, law,
    /// screening, search radius, δ_β, maximum age): it would not be the one
    /// this law builds. Errors on another law's state, another layout
    /// version, or an inconsistent list ([`Error::Malformed`]); the law is
    /// unchanged then.
    fn load_state(&mut self, state: &ForceState) -> Result<()> {
        let Some(saved) = state.decode::<Saved>(STATE_LAW, STATE_VERSION)? else {
            self.cache.clear();
            self.announced = None;
            return Ok(());
        };
        saved.cache.check_consistent().map_err(|e| {
            Error::malformed("checkpoint", format!("the visibility list of the lateral capillary force: {e}"))
        })?;
        self.cache = saved.cache;
        if saved.settings != self.settings_key() {
            self.cache.clear();
        }
        self.stats = saved.stats;
        self.evaluations = saved.evaluations;
        self.rebuilds = saved.rebuilds;
        self.announced = None;
        Ok(())
    }
    /// Always false: a fresh search runs on a grid of the protruding
    /// spheres that the law builds itself, and of the engine's query it
    /// reads only [`ring_width`](NeighbourQuery::ring_width), so the engine
    /// need not build its grid of all spheres for this law. The call still
    /// takes the next evaluation's decisions ([`will_search`](Self::will_search)),
    /// which the `accumulate` that follows on the same state takes over.
    fn needs_query(&mut self, sys: &SystemView<'_>) -> bool {
        let _ = self.will_search(sys);
        false
    }
    fn accumulate<Q: NeighbourQuery>(
        &mut self,
        sys: &SystemView<'_>,
        q: &Q,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Result<()> {
        let n = sys.particles.len();
        if force.len() != n || torque.len() != n {
            let (field, count) =
                if force.len() != n { ("force buffer", force.len()) } else { ("torque buffer", torque.len()) };
            return Err(Error::count(field, count, format!("= {n} (one per particle)")));
        }
        // the answer of a needs_query on this state, unless the list it
        // relied on has been dropped since
        let announced = self.announced.take().filter(|a| a.state == state_key(sys) && (!a.reuse || self.cache.valid));
        let protruding = match announced {
            Some(a) => a.protruding,
            None => self.prepare(sys)?,
        };
        if protruding < 2 {
            self.evaluations += 1;
            self.cache.clear();
            self.stats = LateralStats { protruding, ..LateralStats::default() };
            return Ok(());
        }
        let w = ring_width(q)?;
        self.evaluations += 1;
        let two_pi_gamma = 2.0 * PI * self.params.surface_tension();
        let law = self.law;
        let reuse = self.rebuild_threshold > 0.0;
        let reused = match announced {
            Some(a) => {
                self.cache.settle(a.reuse);
                a.reuse
            }
            None => reuse && self.cache.reusable(sys, &self.scratch.protr, self.max_list_age),
        };
        if reused {
            self.cache.evaluate(&self.scratch.charge, law, two_pi_gamma, force);
            self.stats.protruding = protruding;
            self.stats.rebuilt = false;
            self.stats.list_age = self.cache.age;
            self.stats.screened_pairs = self.cache.links.len();
            return Ok(());
        }
        // fresh search: the spheres' searches are independent, so they run in
        // blocks (in parallel inside a rayon pool); the forces are then added
        // in storage order of i and (distance, id) order of j, as a serial
        // search would, so the result does not depend on the thread count
        self.rebuilds += 1;
        let max_r = self.effective_max_radius(sys.domain.lx(), sys.domain.ly());
        let symmetric = self.screening == Screening::Symmetric;
        let radius = sys.particles.radius();
        let Scratch { charge, protr, pool, arcs, active, blocks, grid } = &mut self.scratch;
        active.clear();
        active.extend((0..n as u32).filter(|&i| protr[i as usize]));
        let nblocks = active.len().div_ceil(SEARCH_BLOCK);
        if blocks.len() < nblocks {
            blocks.resize_with(nblocks, Block::default);
        }
        // rings over the protruding spheres only (see `rings`); the query's
        // ring width is the smallest cell width
        grid.rebuild(sys.particles.pos(), active, sys.domain, w);
        let q = &grid.query(sys.particles.pos(), sys.domain);
        let ctx = Ctx { protr, radius, ids: sys.particles.ids(), max_r, w: q.ring_width() };
        type TaskScratch = (Vec<Cand>, Vec<(f64, f64)>);
        let run_block = |(pool, arcs): &mut TaskScratch, (b, idx): (&mut Block, &[u32])| {
            let Block { found, stats } = b;
            found.clear();
            *stats = LateralStats::default();
            for &i in idx {
                let i = i as usize;
                search(&ctx, q, i, pool, arcs, stats, |c, beta| {
                    found.push(reuse::Directed { i: i as u32, j: c.j as u32, beta, dx: c.dx, dy: c.dy });
                });
            }
        };
        let blocks = &mut blocks[..nblocks];
        if rayon::current_thread_index().is_some() && nblocks > 1 {
            blocks.par_iter_mut().zip(active.par_chunks(SEARCH_BLOCK)).for_each_init(TaskScratch::default, run_block);
        } else {
            let mut task = (std::mem::take(pool), std::mem::take(arcs));
            blocks.iter_mut().zip(active.chunks(SEARCH_BLOCK)).for_each(|x| run_block(&mut task, x));
            (*pool, *arcs) = task;
        }
        let record = reuse && n <= u32::MAX as usize;
        let mut stats = LateralStats { protruding, rebuilt: true, ..LateralStats::default() };
        for b in blocks.iter() {
            stats.visible_pairs += b.stats.visible_pairs;
            stats.candidates += b.stats.candidates;
            stats.rings += b.stats.rings;
            stats.closed_horizons += b.stats.closed_horizons;
            for e in &b.found {
                let (i, j) = (e.i as usize, e.j as usize);
                let qq = charge[i] * charge[j];
                if qq != 0.0 {
                    let l = (e.dx * e.dx + e.dy * e.dy).sqrt();
                    let lh = l.max(radius[i] + radius[j]);
                    let fac = two_pi_gamma * qq * e.beta * law.kernel(lh) / lh;
                    let v = Vec3::new(fac * e.dx, fac * e.dy, 0.0);
                    if symmetric {
                        let half = 0.5 * v;
                        force[i] += half;
                        force[j] -= half;
                    } else {
                        force[i] += v;
                    }
                }
            }
        }
        if record {
            let Scratch { protr, active, blocks, .. } = &self.scratch;
            let found = reuse::Found { active, block: SEARCH_BLOCK, blocks: &blocks[..nblocks] };
            self.cache.build(sys, protr, &found, symmetric, self.rebuild_threshold);
            stats.list_age = self.cache.age;
            stats.screened_pairs = self.cache.links.len();
        } else {
            self.cache.clear();
        }
        // the records are not needed until the next fresh search: freed, so
        // that they do not stay beside the list (32 B per directed pair;
        // allocating them again costs little beside a search)
        for b in &mut self.scratch.blocks {
            b.found = Vec::new();
        }
        self.stats = stats;
        Ok(())
    }
}

/// The unscreened lateral law between spheres of one fixed capillary
/// charge Q, as a [`PairForce`]: `F_i = 2πγQ² g(L̂)/L̂ · d_xy` (always
/// attractive, horizontal, regularised below contact like
/// [`LateralCapillary`]), zero beyond the surface gap `range`.
///
/// For scenes and tests with spheres pinned at known heights (e.g. two
/// spheres on the substrate under a film of known thickness), and for the
/// conformance test kit. No screening, no interface: Q is a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralPair {
    two_pi_gamma_qq: f64,
    law: LateralLaw,
    range: f64,
}

impl LateralPair {
    /// Surface tension from `params`, capillary charge `charge` \[m\]
    /// (finite), distance law `law`, and the largest surface gap `range`
    /// \[m\] (≥ 0, finite) at which the pair still interacts.
    pub fn new(params: &CapillaryParams, charge: f64, law: LateralLaw, range: f64) -> Result<Self> {
        if !charge.is_finite() {
            return Err(Error::invalid("capillary charge Q [m]", charge, "finite"));
        }
        dryfilm_core::error::check_non_negative("lateral pair range [m]", range)?;
        let law = law.validate()?;
        Ok(Self { two_pi_gamma_qq: 2.0 * PI * params.surface_tension() * charge * charge, law, range })
    }
}

impl PairForce for LateralPair {
    type History = ();
    fn cutoff(&self) -> f64 {
        self.range
    }
    #[inline]
    fn eval(&self, g: &PairGeom, _: &mut (), _: f64) -> PairOut {
        if g.gap > self.range || g.gap.is_nan() {
            return PairOut::ZERO;
        }
        let (dx, dy) = (g.d.x, g.d.y);
        let l = (dx * dx + dy * dy).sqrt();
        let lh = l.max(g.i.radius + g.j.radius);
        let fac = self.two_pi_gamma_qq * self.law.kernel(lh) / lh;
        PairOut::central(Vec3::new(fac * dx, fac * dy, 0.0))
    }
    fn energy(&self, g: &PairGeom) -> Option<f64> {
        if g.gap > self.range || g.gap.is_nan() {
            return Some(0.0);
        }
        let l = (g.d.x * g.d.x + g.d.y * g.d.y).sqrt();
        Some(self.two_pi_gamma_qq * self.law.potential(l, g.i.radius + g.j.radius))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arcs_merge_and_wrap() {
        let mut arcs = Vec::new();
        insert(&mut arcs, 0.0, 1.0);
        insert(&mut arcs, 2.0, 3.0);
        assert_eq!(arcs.len(), 2);
        assert!((covered(&arcs, 0.5, 2.5) - 1.0).abs() < 1e-15);
        insert(&mut arcs, 1.0 + 0.5 * ANGLE_TOLERANCE, 2.0);
        assert_eq!(arcs, vec![(0.0, 3.0)]);
        let (p, n) = pieces(PI - 0.1, 0.3);
        assert_eq!(n, 2);
        assert!((p[0].1 - (-PI + 0.2)).abs() < 1e-15 && (p[1].0 - (PI - 0.4)).abs() < 1e-15);
        let (p, n) = pieces(-PI + 0.1, 0.3);
        assert_eq!(n, 2);
        assert!((p[0].1 - (-PI + 0.4)).abs() < 1e-15 && (p[1].0 - (PI - 0.2)).abs() < 1e-15);
        insert(&mut arcs, -PI, -1.0);
        insert(&mut arcs, 3.0, PI);
        assert!(!horizon_closed(&arcs));
        insert(&mut arcs, -1.0, 0.0);
        assert!(horizon_closed(&arcs), "{arcs:?}");
    }

    #[test]
    fn law_kernels_and_potentials() {
        let l = LateralLaw::InverseDistance;
        assert_eq!(l.kernel(2.0), 0.5);
        let b = LateralLaw::BesselK1 { q: 366.0 };
        // q K1(qL) → 1/L for qL ≪ 1
        let x = 100e-9;
        assert!((b.kernel(x) * x - 1.0).abs() < 1e-8);
        // Φ' = g above contact, Φ' = g(lc) L/lc below; Φ(lc) = 0
        for law in [l, b, LateralLaw::BesselK1 { q: 1e7 }] {
            let lc = 50e-9;
            assert_eq!(law.potential(lc, lc), 0.0);
            for &x in &[10e-9, 30e-9, 80e-9, 300e-9] {
                let hstep = 1e-5 * x;
                let d = (law.potential(x + hstep, lc) - law.potential(x - hstep, lc)) / (2.0 * hstep);
                let want = if x < lc { law.kernel(lc) * x / lc } else { law.kernel(x) };
                assert!((d / want - 1.0).abs() < 1e-7, "{law:?} at {x}: {d} vs {want}");
            }
        }
        assert!(LateralCapillary::paper().with_law(LateralLaw::BesselK1 { q: -1.0 }).is_err());
        assert!(LateralCapillary::paper().with_max_radius(0.0).is_err());
    }

    #[test]
    fn pair_force_regularisation() {
        let f = LateralCapillary::paper();
        let (r, qc) = (25e-9, 12.5e-9);
        let g = 2.0 * PI * 0.07275 * qc * qc;
        assert!((f.pair_force(qc, qc, 100e-9, r, r) / (g / 100e-9) - 1.0).abs() < 1e-14);
        // contact value, linear below, zero at zero
        assert!((f.pair_force(qc, qc, 50e-9, r, r) / (g / 50e-9) - 1.0).abs() < 1e-14);
        assert!((f.pair_force(qc, qc, 25e-9, r, r) / (0.5 * g / 50e-9) - 1.0).abs() < 1e-14);
        assert_eq!(f.pair_force(qc, qc, 0.0, r, r), 0.0);
        // opposite charges repel
        assert!(f.pair_force(qc, -qc, 100e-9, r, r) < 0.0);
    }
}
