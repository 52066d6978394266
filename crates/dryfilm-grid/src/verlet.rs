//! Verlet neighbour list with skin, per-pair history keyed by stable ids, and
//! the fused, deterministic pair-force loop.

use crate::cells::CellGrid;
use crate::minimg::MinImage;
use crate::slots::{SlotStore, SlotsMut, SLOT_BLOCK};
use dryfilm_core::{
    pair_key, Body, Domain, Error, History, PairForce, PairGeom, PairOut, ParticleId, Particles, Result, Tag, Vec3,
};
use rayon::prelude::*;
use std::mem::size_of;

/// Smallest number of particles a rayon task handles (gather, rebuild).
const MIN_PARTICLES_PER_TASK: usize = 1024;
/// Fewest listed pairs a task of the parallel pair loop handles. Since the
/// central laws (double layer, van der Waals) have a list of their own
/// ([`RadialList`](crate::RadialList)), this list holds only the pairs in
/// contact range, a few per sphere, and a pair costs 5–150 ns (a cheap
/// reject to a Hertz–Mindlin contact with MDR springs and a bridge), so a
/// task is ≥ 3 µs of work, above rayon's per-task overhead (~1 µs). At the
/// paper's 841 spheres the split is then about four chunks per thread (the
/// former floor of 4096 pairs, sized for a list that carried the double
/// layer, left one chunk of 820 spheres and a second of 21: the pair loop ran
/// on one thread).
const MIN_PAIRS_PER_TASK: usize = 512;
/// Below this many buffered cross-chunk terms the second pass runs serially.
const MIN_CROSS_PARALLEL: usize = 32_768;
/// Particles per chunk of the parallel rebuild (fixed: the result does not
/// depend on it, but keeping it fixed keeps the work split reproducible).
const BUILD_CHUNK: usize = 512;

/// Statistics of one [`PairList::accumulate`] call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairStats {
    /// Largest overlap ratio over the evaluated pairs: overlap / min(r_i, r_j)
    /// = −gap / min(r_i, r_j) \[-\] (0 when no evaluated pair overlaps).
    pub max_overlap_ratio: f64,
    /// Storage indices (i, j) of that pair (`None` when no evaluated pair
    /// overlaps); ties go to the pair listed first.
    pub worst_pair: Option<(usize, usize)>,
    /// Number of evaluated pairs with gap < 0.
    pub contacts: usize,
}

/// Running statistics; merging is associative and commutative (ties broken
/// by the smaller pair index), so any rayon split gives the same result.
#[derive(Debug, Clone, Copy, Default)]
struct StatAcc {
    max: f64,
    worst: Option<usize>,
    contacts: usize,
}

impl StatAcc {
    #[inline(always)]
    fn add(&mut self, k: usize, gap: f64, ri: f64, rj: f64) {
        if gap < 0.0 {
            self.contacts += 1;
            let rmin = ri.min(rj);
            // divide only when the pair may beat the current maximum (the
            // margin covers the rounding of the product; the test is exact below)
            if -gap >= self.max * rmin * (1.0 - 1e-12) {
                let ratio = -gap / rmin;
                // ties go to the smaller pair index whatever the visiting order
                if ratio > self.max || (ratio == self.max && ratio > 0.0 && self.worst.is_some_and(|w| k < w)) {
                    self.max = ratio;
                    self.worst = Some(k);
                }
            }
        }
    }
    fn merge(a: Self, b: Self) -> Self {
        let pick_b = match (a.worst, b.worst) {
            (_, None) => false,
            (None, Some(_)) => true,
            (Some(ka), Some(kb)) => b.max > a.max || (b.max == a.max && kb < ka),
        };
        let (max, worst) = if pick_b { (b.max, b.worst) } else { (a.max, a.worst) };
        Self { max, worst, contacts: a.contacts + b.contacts }
    }
}

/// State of the last successful build.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Built {
    /// Cutoff the list was built for (bitwise compared) \[m\].
    cutoff: f64,
    /// Particle count.
    n: usize,
    /// The box.
    domain: Domain,
}

/// Verlet neighbour list with a skin, per-pair histories and the fused pair loop.
///
/// # Pairs and orientation
///
/// A pair is listed once, as storage indices `(i, j)` where `i` is the
/// particle with the **smaller stable id**: laws always see a pair from the
/// same side, so an orientation-dependent history (a tangential spring)
/// keeps its meaning when storage is reordered. Pairs are sorted by
/// `(min(i, j), max(i, j))`.
///
/// # Rebuild rule
///
/// [`update`](Self::update) rebuilds when a particle moved more than
/// `skin / 2` (minimum image) since the last build, when the cutoff, the
/// particle count, the domain or the storage order (ids) changed, or after
/// [`invalidate`](Self::invalidate). The list radius of a pair is
/// `r_i + r_j + max(cutoff, 0) + skin`, so every pair whose gap can reach
/// `cutoff` before the next rebuild is listed.
///
/// # Determinism
///
/// [`accumulate`](Self::accumulate) adds each particle's pair terms one by
/// one onto its force and torque in **decreasing** order of the pair's
/// `(min(i, j), max(i, j))` key, i.e. exactly what a sequential scatter over
/// the sorted pairs in reverse does. The parallel path reproduces that
/// sequence: particles are cut into contiguous chunks; a task evaluates the
/// pairs whose smaller index lies in its chunk (in reverse order), adds terms
/// for its own particles directly and buffers terms for later chunks; a
/// second parallel pass adds the buffered terms chunk by chunk, latest
/// source chunk first. Pairs beyond the cutoff add nothing, so the result
/// depends only on the pairs within the cutoff — not on the thread count,
/// not on serial vs parallel, not on how long ago the list was built: it is
/// bit-identical for any rayon pool and after a checkpoint restart that
/// restores storage order and histories. (Storage order matters: sort with
/// [`spatial_order`](crate::spatial_order) at deterministic times.)
///
/// # Histories
///
/// One `H` per listed pair, `Default` on first touch, reset to `Default`
/// whenever the pair's gap exceeds the law's cutoff, carried across rebuilds
/// and storage reordering by the pair's stable-id key
/// ([`dryfilm_core::pair_key`]); histories of pairs that leave the list are
/// dropped. Only the pairs within the cutoff whose law has set their
/// history hold a stored one (a [`SlotStore`]: 4 bytes per listed pair, the
/// history only for those), so a large history costs memory per contact,
/// not per listed pair. A zero-sized `H` (stateless laws) stores and copies
/// nothing.
#[derive(Debug, Clone)]
pub struct PairList<H: History> {
    skin: f64,
    built: Option<Built>,
    invalid: bool,
    /// Listed pairs (i, j) as storage indices, i = smaller stable id.
    pairs: Vec<[u32; 2]>,
    /// History per listed pair (items: pairs; owners: the pair's smaller
    /// storage index). Only the pairs evaluated since their last reset hold
    /// a slot, so a large history (the MDR springs: 200 bytes) costs memory
    /// per pair in range, not per listed pair.
    hist: SlotStore<H>,
    /// `Default`, for [`history`](PairList::history) of a pair without a slot.
    zero: H,
    /// Histories set by `set_histories` whose pairs are not (yet) listed, sorted by key.
    pending: Vec<(u64, H)>,
    /// Positions at the last build \[m\].
    ref_pos: Vec<Vec3>,
    /// Storage-order ids at the last build.
    ref_ids: Vec<ParticleId>,
    /// `row_start[p]` = number of pairs whose smaller storage index is below `p` (n + 1 entries).
    row_start: Vec<u32>,
    /// Per-chunk buffers of terms for particles of later chunks (parallel path).
    scratch: Vec<ChunkScratch>,
    rebuilds: u64,
    parallel_build: bool,
    grid: CellGrid,
}

/// Read-only particle arrays used by the pair kernel.
struct View<'a> {
    pos: &'a [Vec3],
    vel: &'a [Vec3],
    omega: &'a [Vec3],
    radius: &'a [f64],
    mass: &'a [f64],
    species: &'a [u16],
    tags: Option<&'a [Tag]>,
}

impl<'a> View<'a> {
    fn new(p: &'a Particles, tags: Option<&'a [Tag]>) -> Self {
        Self {
            pos: p.pos(),
            vel: p.vel(),
            omega: p.omega(),
            radius: p.radius(),
            mass: p.mass(),
            species: p.species(),
            tags,
        }
    }
    #[inline(always)]
    fn body(&self, i: usize) -> Body {
        Body {
            radius: self.radius[i],
            mass: self.mass[i],
            vel: self.vel[i],
            omega: self.omega[i],
            species: self.species[i],
            dry: self.tags.is_some_and(|t| t[i].is_dry()),
        }
    }
}

/// Cheap reject without a square root: false only when the pair's gap
/// certainly exceeds `cutoff` (the margin is far above rounding; the exact
/// test on the geometry's gap follows in [`eval_pair`]). Branch-free.
#[inline(always)]
fn may_interact(cutoff: f64, mi: &MinImage, v: &View<'_>, pair: [u32; 2]) -> bool {
    let (a, b) = (pair[0] as usize, pair[1] as usize);
    let d = mi.apply(v.pos[b] - v.pos[a]);
    let (ra, rb) = (v.radius[a], v.radius[b]);
    let s = ra + rb + cutoff + 1e-9 * (ra + rb + cutoff.abs());
    (s >= 0.0) & (d.length_squared() <= s * s)
}

/// Evaluates one pair: `Some((out, gap))` when its gap is within the cutoff,
/// else resets the history and returns `None`.
#[inline(always)]
fn eval_pair<P: PairForce>(
    law: &P,
    cutoff: f64,
    mi: &MinImage,
    v: &View<'_>,
    pair: [u32; 2],
    h: &mut P::History,
    dt: f64,
) -> Option<(PairOut, f64)> {
    let (a, b) = (pair[0] as usize, pair[1] as usize);
    let d = mi.apply(v.pos[b] - v.pos[a]);
    let g = PairGeom::new(d, v.body(a), v.body(b));
    if g.gap <= cutoff {
        return Some((law.eval(&g, h, dt), g.gap));
    }
    *h = P::History::default();
    None
}

/// A pair term for a particle outside the chunk that evaluated the pair.
#[derive(Debug, Clone, Copy)]
struct CrossTerm {
    q: u32,
    force: Vec3,
    torque: Vec3,
}

/// Cross terms produced by one chunk, bucketed by target chunk (in
/// generation order, i.e. decreasing pair index).
#[derive(Debug, Clone, Default)]
struct ChunkScratch {
    buckets: Vec<Vec<CrossTerm>>,
    /// Indices (within the chunk) of the pairs that passed the cheap test.
    candidates: Vec<u32>,
}

/// Everything the pair kernel reads.
struct Ctx<'a, P: PairForce> {
    law: &'a P,
    cutoff: f64,
    mi: MinImage,
    v: View<'a>,
    dt: f64,
    pairs: &'a [[u32; 2]],
    row_start: &'a [u32],
    /// Particles per chunk.
    chunk: usize,
    n: usize,
}

/// Particles per chunk of the parallel pair loop over `n` particles with
/// `pairs` listed pairs on `threads` threads: about four tasks per thread,
/// each with at least [`MIN_PAIRS_PER_TASK`] listed pairs (the result does
/// not depend on the split, only the speed does).
fn pair_chunk(n: usize, pairs: usize, threads: usize) -> usize {
    let pairs_per_particle = pairs.div_ceil(n).max(1);
    n.div_ceil(4 * threads).max(MIN_PAIRS_PER_TASK.div_ceil(pairs_per_particle))
}

/// Evaluates the pairs of chunks `c0..c1` (pairs whose smaller storage index
/// lies in those chunks), splitting the range in two with `rayon::join`.
/// `hist`, `force`, `torque` and `scratch` are the slices of those chunks.
fn run_chunks<P: PairForce>(
    ctx: &Ctx<'_, P>,
    c0: usize,
    c1: usize,
    hist: SlotsMut<'_, P::History>,
    force: &mut [Vec3],
    torque: &mut [Vec3],
    scratch: &mut [ChunkScratch],
) -> StatAcc {
    if c1 - c0 <= 1 {
        return chunk_kernel(ctx, c0, hist, force, torque, &mut scratch[0]);
    }
    let cm = (c0 + c1) / 2;
    // chunks are whole blocks of the slot store (`chunk` is a multiple of SLOT_BLOCK)
    let (h0, h1) = hist.split(ctx.row_start[cm * ctx.chunk] as usize, cm * ctx.chunk);
    let (f0, f1) = force.split_at_mut((cm - c0) * ctx.chunk);
    let (t0, t1) = torque.split_at_mut((cm - c0) * ctx.chunk);
    let (s0, s1) = scratch.split_at_mut(cm - c0);
    let (a, b) = rayon::join(|| run_chunks(ctx, c0, cm, h0, f0, t0, s0), || run_chunks(ctx, cm, c1, h1, f1, t1, s1));
    StatAcc::merge(a, b)
}

/// Resets the histories of the chunk's pairs `range` (chunk-local indices;
/// the chunk's first pair is pair `k0`) to `Default`.
#[inline]
fn reset_range<H: History>(hist: &mut SlotsMut<'_, H>, pairs: &[[u32; 2]], k0: usize, range: std::ops::Range<usize>) {
    for li in range {
        hist.release(k0 + li, pairs[li][0].min(pairs[li][1]) as usize);
    }
}

/// The pair loop of one chunk, in decreasing pair order: terms for the
/// chunk's own particles are added directly, terms for later chunks are
/// buffered in `scratch`.
#[inline]
fn chunk_kernel<P: PairForce>(
    ctx: &Ctx<'_, P>,
    c: usize,
    mut hist: SlotsMut<'_, P::History>,
    force: &mut [Vec3],
    torque: &mut [Vec3],
    scratch: &mut ChunkScratch,
) -> StatAcc {
    let s = c * ctx.chunk;
    let e = (s + ctx.chunk).min(ctx.n);
    let k0 = ctx.row_start[s] as usize;
    let pairs = &ctx.pairs[k0..ctx.row_start[e] as usize];
    for b in &mut scratch.buckets {
        b.clear();
    }
    // pass 1: indices of the pairs that may be within the cutoff, compacted
    // without data-dependent branches (a mispredicted branch per pair costs
    // more than the whole test)
    let cand = &mut scratch.candidates;
    if cand.len() < pairs.len() {
        cand.resize(pairs.len(), 0);
    }
    let mut m = 0;
    for (li, pair) in pairs.iter().enumerate() {
        cand[m] = li as u32;
        m += may_interact(ctx.cutoff, &ctx.mi, &ctx.v, *pair) as usize;
    }
    // pass 2, in decreasing pair order: evaluate, reset the skipped histories
    let keep_hist = size_of::<P::History>() != 0;
    let mut st = StatAcc::default();
    let mut next = pairs.len();
    for &li in cand[..m].iter().rev() {
        let li = li as usize;
        if keep_hist {
            reset_range(&mut hist, pairs, k0, li + 1..next);
        }
        next = li;
        let pair = pairs[li];
        let evaluated = if keep_hist {
            hist.with(k0 + li, pair[0].min(pair[1]) as usize, |h| {
                let e = eval_pair(ctx.law, ctx.cutoff, &ctx.mi, &ctx.v, pair, h, ctx.dt);
                (e.is_some(), e)
            })
        } else {
            eval_pair(ctx.law, ctx.cutoff, &ctx.mi, &ctx.v, pair, &mut P::History::default(), ctx.dt)
        };
        if let Some((o, gap)) = evaluated {
            let (a, b) = (pair[0] as usize, pair[1] as usize);
            st.add(k0 + li, gap, ctx.v.radius[a], ctx.v.radius[b]);
            for (q, f, t) in [(a, o.force, o.torque_i), (b, -o.force, o.torque_j)] {
                if q >= s && q < e {
                    force[q - s] += f;
                    torque[q - s] += t;
                } else {
                    scratch.buckets[q / ctx.chunk].push(CrossTerm { q: q as u32, force: f, torque: t });
                }
            }
        }
    }
    if keep_hist {
        reset_range(&mut hist, pairs, k0, 0..next);
    }
    st
}

/// The stored histories of a [`PairList`] as `(pair_key, H)` in key
/// order, read from the list as they are iterated
/// ([`PairList::sorted_histories`]).
#[derive(Debug, Clone)]
pub struct SortedHistories<'a, H: History> {
    list: &'a PairList<H>,
    /// Keys and places: `k < pairs.len()` is listed pair k, otherwise
    /// pending entry `k − pairs.len()`.
    order: std::sync::Arc<Vec<(u64, usize)>>,
    pos: usize,
}

impl<H: History> Iterator for SortedHistories<'_, H> {
    type Item = (u64, H);
    fn next(&mut self) -> Option<(u64, H)> {
        let &(key, k) = self.order.get(self.pos)?;
        self.pos += 1;
        let l = self.list;
        let h = match k.checked_sub(l.pairs.len()) {
            Some(j) => l.pending[j].1,
            None => l.listed_history(k),
        };
        Some((key, h))
    }
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = self.order.len() - self.pos;
        (n, Some(n))
    }
}

impl<H: History> ExactSizeIterator for SortedHistories<'_, H> {}

impl<H: History> PairList<H> {
    /// An empty list with Verlet skin `skin` \[m\] (> 0 and finite, else
    /// [`Error::InvalidParameter`]).
    pub fn new(skin: f64) -> Result<Self> {
        dryfilm_core::error::check_positive("Verlet skin [m]", skin)?;
        Ok(Self {
            skin,
            built: None,
            invalid: true,
            pairs: Vec::new(),
            hist: SlotStore::default(),
            zero: H::default(),
            pending: Vec::new(),
            ref_pos: Vec::new(),
            ref_ids: Vec::new(),
            row_start: Vec::new(),
            scratch: Vec::new(),
            rebuilds: 0,
            parallel_build: true,
            grid: CellGrid::default(),
        })
    }

    /// The Verlet skin \[m\].
    #[must_use]
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Cutoff \[m\] the list was last built for (`None` before the first build).
    #[must_use]
    pub fn built_cutoff(&self) -> Option<f64> {
        self.built.map(|b| b.cutoff)
    }

    /// Whether rebuilds search for pairs in parallel on the ambient rayon pool
    /// (default `true`; the list is the same either way).
    pub fn set_parallel_build(&mut self, parallel: bool) {
        self.parallel_build = parallel;
    }

    /// Makes the list valid for pair laws of surface-gap cutoff `cutoff` \[m\]
    /// (`f64::NEG_INFINITY` = no pair forces: empty list, no work).
    ///
    /// Rebuilds when any particle moved more than `skin / 2` since the last
    /// build (minimum-image displacement), when the cutoff (bitwise), particle
    /// count, domain or storage order (ids) changed, or after
    /// [`invalidate`](Self::invalidate). Returns `Ok(true)` when it rebuilt.
    ///
    /// Errors: `cutoff` NaN or +∞ ([`Error::InvalidParameter`] named `pair cutoff [m]`);
    /// the largest list radius `2 r_max + max(cutoff, 0) + skin` above half the
    /// shortest period ([`Error::InvalidParameter`] naming the list radius);
    /// non-finite positions. After an error the list stays invalid (the next
    /// call retries).
    pub fn update(&mut self, particles: &Particles, domain: &Domain, cutoff: f64) -> Result<bool> {
        if cutoff.is_nan() || cutoff == f64::INFINITY {
            return Err(Error::invalid("pair cutoff [m]", cutoff, "finite, or -inf for no pair forces"));
        }
        if cutoff == f64::NEG_INFINITY {
            if !self.invalid && self.built.is_some_and(|b| b.cutoff == f64::NEG_INFINITY) {
                return Ok(false);
            }
            self.pairs.clear();
            self.hist = SlotStore::default();
            self.pending.clear();
            self.row_start.clear();
            self.ref_pos.clear();
            self.ref_ids.clear();
            self.built = Some(Built { cutoff, n: particles.len(), domain: *domain });
            self.invalid = false;
            self.rebuilds += 1;
            return Ok(true);
        }
        if !self.needs_rebuild(particles, domain, cutoff) {
            return Ok(false);
        }
        self.invalid = true;
        self.rebuild(particles, domain, cutoff)?;
        Ok(true)
    }

    /// [`update`](Self::update) for a caller that tracks displacements itself
    /// (the engine checks them in its per-sphere pass against the positions of
    /// the last build): `moved` says whether some particle moved more than
    /// skin/2 since then; the other rebuild conditions (cutoff, count, domain,
    /// storage order, [`invalidate`](Self::invalidate)) are checked here.
    pub fn update_with_motion(
        &mut self,
        particles: &Particles,
        domain: &Domain,
        cutoff: f64,
        moved: bool,
    ) -> Result<bool> {
        if cutoff == f64::NEG_INFINITY || cutoff.is_nan() || cutoff == f64::INFINITY {
            return self.update(particles, domain, cutoff);
        }
        if !moved && !self.needs_rebuild_besides_motion(particles, domain, cutoff) {
            return Ok(false);
        }
        self.invalid = true;
        self.rebuild(particles, domain, cutoff)?;
        Ok(true)
    }

    fn needs_rebuild_besides_motion(&self, particles: &Particles, domain: &Domain, cutoff: f64) -> bool {
        let Some(b) = self.built else { return true };
        self.invalid
            || b.cutoff.to_bits() != cutoff.to_bits()
            || b.n != particles.len()
            || b.domain != *domain
            || self.ref_ids.as_slice() != particles.ids()
    }

    fn needs_rebuild(&self, particles: &Particles, domain: &Domain, cutoff: f64) -> bool {
        let Some(b) = self.built else { return true };
        if self.invalid
            || b.cutoff.to_bits() != cutoff.to_bits()
            || b.n != particles.len()
            || b.domain != *domain
            || self.ref_ids.as_slice() != particles.ids()
        {
            return true;
        }
        let mi = MinImage::new(domain);
        let lim2 = 0.25 * self.skin * self.skin;
        let mut far = false;
        for (p, r) in particles.pos().iter().zip(&self.ref_pos) {
            // NaN counts as far
            let d2 = mi.apply(*p - *r).length_squared();
            far |= d2 > lim2 || d2.is_nan();
        }
        far
    }

    /// Forces a rebuild at the next [`update`](Self::update) (call after
    /// storage reordering; `update` also notices changed ids by itself).
    pub fn invalidate(&mut self) {
        self.invalid = true;
    }

    fn rebuild(&mut self, particles: &Particles, domain: &Domain, cutoff: f64) -> Result<()> {
        let n = particles.len();
        let lcut = cutoff.max(0.0);
        let rmax = particles.max_radius();
        let rc = 2.0 * rmax + lcut + self.skin;
        let half = 0.5 * domain.lx().min(domain.ly()).min(domain.lz().unwrap_or(f64::INFINITY));
        if rc > half || rc.is_nan() {
            return Err(Error::invalid(
                "Verlet list radius 2 r_max + max(cutoff, 0) + skin [m]",
                rc,
                "<= half the shortest box period (enlarge the box, or reduce the skin or the cutoff)",
            ));
        }
        if n > u32::MAX as usize / 2 {
            return Err(Error::count("particles in the pair list", n, "<= 2^31 - 1"));
        }
        self.grid.rebuild(particles, domain, rc)?;

        // candidate search: particle chunks in storage order, concatenated in order
        let new_pairs = {
            let grid = &self.grid;
            let mi = MinImage::new(domain);
            let pos = particles.pos();
            let rad = particles.radius();
            let ids = particles.ids();
            let extra = lcut + self.skin;
            // a 3 × 3 × 3 stencil holds at most 27 fullest cells
            let max_candidates = 27 * grid.max_occupancy();
            let chunk = |c: usize| -> Vec<[u32; 2]> {
                let lo = c * BUILD_CHUNK;
                let hi = (lo + BUILD_CHUNK).min(n);
                let mut v = Vec::with_capacity((hi - lo) * 8);
                let mut partners = vec![0u32; max_candidates.max(1)];
                for i in lo..hi {
                    let xi = pos[i];
                    let ri = rad[i] + extra;
                    let cell = grid.coords(grid.cell_of[i] as usize);
                    // branch-free compaction (about half the candidates are
                    // j < i and most of the rest are out of range)
                    let mut m = 0;
                    grid.for_each_range(cell, (1, 1, 1), |s, e| {
                        for t in s..e {
                            let j = grid.items[t];
                            let rl = ri + grid.sorted_rad[t];
                            let d2 = mi.apply(grid.sorted_pos[t] - xi).length_squared();
                            partners[m] = j;
                            m += ((j as usize > i) & (d2 <= rl * rl)) as usize;
                        }
                    });
                    let found = &mut partners[..m];
                    found.sort_unstable();
                    for &j in found.iter() {
                        let (a, b) = if ids[i] < ids[j as usize] { (i as u32, j) } else { (j, i as u32) };
                        v.push([a, b]);
                    }
                }
                v
            };
            let nchunks = n.div_ceil(BUILD_CHUNK);
            let parts: Vec<Vec<[u32; 2]>> = if self.parallel_build && n >= 2 * MIN_PARTICLES_PER_TASK {
                (0..nchunks).into_par_iter().map(chunk).collect()
            } else {
                (0..nchunks).map(chunk).collect()
            };
            let total = parts.iter().map(Vec::len).sum();
            let mut all = Vec::with_capacity(total);
            for p in parts {
                all.extend_from_slice(&p);
            }
            all
        };

        if new_pairs.len() > u32::MAX as usize {
            return Err(Error::count("pairs in the pair list", new_pairs.len(), "<= 2^32 - 1"));
        }
        let new_hist = self.transfer_histories(&new_pairs, particles.ids());
        self.pairs = new_pairs;
        self.hist = new_hist;
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(particles.pos());
        self.ref_ids.clear();
        self.ref_ids.extend_from_slice(particles.ids());
        self.built = Some(Built { cutoff, n, domain: *domain });
        self.row_start.clear();
        self.row_start.resize(n + 1, 0);
        for p in &self.pairs {
            self.row_start[p[0].min(p[1]) as usize + 1] += 1;
        }
        for i in 0..n {
            self.row_start[i + 1] += self.row_start[i];
        }
        self.invalid = false;
        self.rebuilds += 1;
        Ok(())
    }

    /// Histories for `new_pairs` (storage indices in the current order, whose
    /// ids are `ids`), taken from the current list and the pending set by key.
    fn transfer_histories(&mut self, new_pairs: &[[u32; 2]], ids: &[ParticleId]) -> SlotStore<H> {
        let mut out = SlotStore::new(new_pairs.len(), ids.len());
        if size_of::<H>() == 0 {
            self.pending.clear();
            return out;
        }
        let sort_key = |p: &[u32; 2]| (p[0].min(p[1]), p[0].max(p[1]));
        if self.pending.is_empty() && self.ref_ids.as_slice() == ids {
            // same storage order: both lists are sorted by (min, max) index → merge
            let mut k_old = 0;
            for (k, p) in new_pairs.iter().enumerate() {
                let key = sort_key(p);
                while k_old < self.pairs.len() && sort_key(&self.pairs[k_old]) < key {
                    k_old += 1;
                }
                if k_old < self.pairs.len() && sort_key(&self.pairs[k_old]) == key {
                    if let Some(h) = self.hist.stored_ref(k_old, key.0 as usize) {
                        out.set(k, key.0 as usize, *h);
                    }
                }
            }
        } else {
            // by stable-id key
            let mut old = self.keyed_histories();
            // taken, not appended: `append` would leave the pending set's
            // capacity (after a restore, every saved history) allocated
            old.extend(std::mem::take(&mut self.pending));
            old.sort_unstable_by_key(|e| e.0);
            if !old.is_empty() {
                for (k, p) in new_pairs.iter().enumerate() {
                    let key = pair_key(ids[p[0] as usize], ids[p[1] as usize]);
                    if let Ok(ix) = old.binary_search_by_key(&key, |e| e.0) {
                        out.set(k, p[0].min(p[1]) as usize, old[ix].1);
                    }
                }
            }
        }
        out
    }

    /// The listed pairs' stored non-default histories as `(pair_key, H)`, in list order.
    fn keyed_histories(&self) -> Vec<(u64, H)> {
        self.keyed_places().map(|(key, k)| (key, self.listed_history(k))).collect()
    }

    /// `(pair_key, k)` of each listed pair k with a stored non-default history, in list order.
    fn keyed_places(&self) -> impl Iterator<Item = (u64, usize)> + '_ {
        self.pairs.iter().enumerate().filter_map(|(k, p)| {
            let h = self.hist.stored_ref(k, p[0].min(p[1]) as usize)?;
            (*h != H::default()).then(|| (pair_key(self.ref_ids[p[0] as usize], self.ref_ids[p[1] as usize]), k))
        })
    }

    /// The history of listed pair k (`Default` without a stored one).
    fn listed_history(&self, k: usize) -> H {
        let p = self.pairs[k];
        self.hist.stored_ref(k, p[0].min(p[1]) as usize).copied().unwrap_or_default()
    }

    fn valid_for(&self, n: usize, domain: &Domain, cutoff: f64) -> bool {
        match self.built {
            Some(b) => !self.invalid && b.n == n && b.domain == *domain && b.cutoff.is_finite() && b.cutoff >= cutoff,
            None => false,
        }
    }

    /// The fused pair loop: evaluates `law` once per listed pair whose current
    /// gap is `<= law.cutoff()` (geometry `PairGeom::new(min_image(x_j − x_i),
    /// body_i, body_j)`, `i` the smaller stable id) with the pair's history and
    /// step `dt` \[s\]; resets the history of every listed pair beyond the cutoff;
    /// **adds** forces \[N\] and torques \[N m\] into `force` / `torque` (storage
    /// indexed): i gets `out.force` and `out.torque_i`, j gets `−out.force` and
    /// `out.torque_j`.
    ///
    /// With `parallel`, the work runs on the ambient rayon pool in chunks of
    /// consecutive particles holding at least 512 listed pairs (about four
    /// chunks per thread); the result is
    /// bit-identical to the serial path and independent of the thread count
    /// (see the type's docs). The parallel path scales best when storage is
    /// spatially sorted ([`spatial_order`](crate::spatial_order)): only pairs
    /// that straddle chunks are buffered.
    ///
    /// Call [`update`](Self::update) first in every step. If the list was not
    /// built for these particles (count), this domain, or a cutoff at least
    /// `law.cutoff()`, it rebuilds first; if that fails, nothing is added and
    /// the error is returned. An inactive law (or cutoff −∞) adds nothing and
    /// resets all histories.
    ///
    /// Errors: those of [`update`](Self::update); `force` or `torque` shorter
    /// than the number of particles ([`Error::InvalidParameter`]).
    ///
    /// The bodies the law sees are wet ([`Body::dry`] false); see
    /// [`accumulate_tagged`](Self::accumulate_tagged) for the wet/dry state.
    #[allow(clippy::too_many_arguments)]
    pub fn accumulate<P: PairForce<History = H>>(
        &mut self,
        law: &P,
        particles: &Particles,
        domain: &Domain,
        dt: f64,
        force: &mut [Vec3],
        torque: &mut [Vec3],
        parallel: bool,
    ) -> Result<PairStats> {
        self.accumulate_tagged(law, particles, None, domain, dt, force, torque, parallel)
    }

    /// As [`accumulate`](Self::accumulate), with each sphere's [`Tag`]
    /// (storage order): the law sees [`Body::dry`] = `tags[i].is_dry()`
    /// (capillary bridges form only with a dry member).
    ///
    /// Errors: as [`accumulate`](Self::accumulate); `tags` shorter than the
    /// number of particles ([`Error::InvalidParameter`]).
    #[allow(clippy::too_many_arguments)]
    pub fn accumulate_tagged<P: PairForce<History = H>>(
        &mut self,
        law: &P,
        particles: &Particles,
        tags: Option<&[Tag]>,
        domain: &Domain,
        dt: f64,
        force: &mut [Vec3],
        torque: &mut [Vec3],
        parallel: bool,
    ) -> Result<PairStats> {
        let n = particles.len();
        if force.len() < n || torque.len() < n {
            return Err(Error::invalid(
                "force/torque buffer length",
                force.len().min(torque.len()) as f64,
                ">= the particle count",
            ));
        }
        if tags.is_some_and(|t| t.len() < n) {
            return Err(Error::invalid("tags length", tags.map_or(0, <[Tag]>::len) as f64, ">= the particle count"));
        }
        let cutoff = law.cutoff();
        if !law.active() || cutoff.is_nan() || cutoff == f64::NEG_INFINITY {
            if size_of::<H>() != 0 {
                self.hist.clear();
            }
            return Ok(PairStats::default());
        }
        if !self.valid_for(n, domain, cutoff) {
            self.update(particles, domain, cutoff)?;
        }
        if self.pairs.is_empty() {
            return Ok(PairStats::default());
        }
        // whole blocks of the slot store per chunk
        let chunk = if parallel {
            pair_chunk(n, self.pairs.len(), rayon::current_num_threads().clamp(1, 64)).next_multiple_of(SLOT_BLOCK)
        } else {
            n
        };
        let nchunks = n.div_ceil(chunk);
        if self.scratch.len() < nchunks {
            self.scratch.resize_with(nchunks, ChunkScratch::default);
        }
        for sc in &mut self.scratch[..nchunks] {
            if sc.buckets.len() < nchunks {
                sc.buckets.resize_with(nchunks, Vec::new);
            }
        }
        let ctx = Ctx {
            law,
            cutoff,
            mi: MinImage::new(domain),
            v: View::new(particles, tags),
            dt,
            pairs: &self.pairs,
            row_start: &self.row_start,
            chunk,
            n,
        };
        let (force, torque) = (&mut force[..n], &mut torque[..n]);
        let st = run_chunks(&ctx, 0, nchunks, self.hist.view(), force, torque, &mut self.scratch[..nchunks]);
        if nchunks > 1 {
            // terms for particles of later chunks, in decreasing pair order:
            // for each target chunk, the latest source chunk first
            let scratch = &self.scratch[..nchunks];
            let apply = |d: usize, f: &mut [Vec3], t: &mut [Vec3]| {
                let s = d * chunk;
                for sc in scratch[..d].iter().rev() {
                    for term in &sc.buckets[d] {
                        let q = term.q as usize - s;
                        f[q] += term.force;
                        t[q] += term.torque;
                    }
                }
            };
            let cross: usize = scratch.iter().map(|sc| sc.buckets.iter().map(Vec::len).sum::<usize>()).sum();
            if cross >= MIN_CROSS_PARALLEL {
                force.par_chunks_mut(chunk).zip(torque.par_chunks_mut(chunk)).enumerate().for_each(|(d, (f, t))| {
                    apply(d, f, t);
                });
            } else {
                // few terms (spatially sorted storage): cheaper than waking the pool again
                for (d, (f, t)) in force.chunks_mut(chunk).zip(torque.chunks_mut(chunk)).enumerate() {
                    apply(d, f, t);
                }
            }
        }
        Ok(PairStats {
            max_overlap_ratio: st.max,
            worst_pair: st.worst.map(|k| (self.pairs[k][0] as usize, self.pairs[k][1] as usize)),
            contacts: st.contacts,
        })
    }

    /// Number of listed pairs.
    #[must_use]
    pub fn num_pairs(&self) -> usize {
        self.pairs.len()
    }

    /// Number of listed pairs that hold a stored history: those within the
    /// law's cutoff whose history the law has set since their last reset.
    /// Memory for histories is this many `H` (plus 4 bytes per listed pair),
    /// not one per listed pair.
    #[must_use]
    pub fn stored_histories(&self) -> usize {
        self.hist.stored()
    }

    /// Number of rebuilds so far (including the first build).
    #[must_use]
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// History of the pair with stable ids `a` and `b` (either order): the
    /// stored value for a listed pair (`Default` when untouched or reset),
    /// or a pending value from [`set_histories`](Self::set_histories) not yet
    /// attached; `None` otherwise. O(number of pairs).
    #[must_use]
    pub fn history(&self, a: ParticleId, b: ParticleId) -> Option<&H> {
        let key = pair_key(a, b);
        if let Some(k) =
            self.pairs.iter().position(|p| pair_key(self.ref_ids[p[0] as usize], self.ref_ids[p[1] as usize]) == key)
        {
            let p = self.pairs[k];
            return Some(self.hist.stored_ref(k, p[0].min(p[1]) as usize).unwrap_or(&self.zero));
        }
        self.pending.binary_search_by_key(&key, |e| e.0).ok().map(|ix| &self.pending[ix].1)
    }

    /// All stored non-default histories as `(pair_key, H)`, sorted by key (for
    /// checkpoints). Empty for zero-sized histories.
    #[must_use]
    pub fn histories(&self) -> Vec<(u64, H)> {
        self.sorted_histories().collect()
    }

    /// What [`histories`](Self::histories) collects, read from the list as
    /// it is iterated: only the keys and places are held (16 B per history
    /// instead of 8 + `size_of::<H>()`), so a checkpoint can be written
    /// without a copy of the histories. Clones share that order.
    #[must_use]
    pub fn sorted_histories(&self) -> SortedHistories<'_, H> {
        let mut order: Vec<(u64, usize)> = self.keyed_places().collect();
        let listed = self.pairs.len();
        order.extend(self.pending.iter().enumerate().map(|(j, e)| (e.0, listed + j)));
        order.sort_unstable_by_key(|e| e.0);
        SortedHistories { list: self, order: std::sync::Arc::new(order), pos: 0 }
    }

    /// Replaces all histories by `h` (`(pair_key, H)`, any order; for a repeated
    /// key the last entry wins; `Default` entries are ignored). Entries for
    /// listed pairs are attached now, the others at the next rebuild (and
    /// dropped then if their pair is still not listed).
    pub fn set_histories(&mut self, h: &[(u64, H)]) {
        if size_of::<H>() == 0 {
            return;
        }
        let mut v: Vec<(u64, H)> = h.iter().copied().filter(|e| e.1 != H::default()).collect();
        v.sort_by_key(|e| e.0); // stable: equal keys keep input order
        let mut dedup: Vec<(u64, H)> = Vec::with_capacity(v.len());
        for e in v {
            match dedup.last_mut() {
                Some(last) if last.0 == e.0 => *last = e,
                _ => dedup.push(e),
            }
        }
        let mut used = vec![false; dedup.len()];
        self.hist.clear();
        for (k, p) in self.pairs.iter().enumerate() {
            let key = pair_key(self.ref_ids[p[0] as usize], self.ref_ids[p[1] as usize]);
            if let Ok(ix) = dedup.binary_search_by_key(&key, |e| e.0) {
                self.hist.set(k, p[0].min(p[1]) as usize, dedup[ix].1);
                used[ix] = true;
            }
        }
        self.pending = dedup.into_iter().zip(used).filter(|(_, u)| !u).map(|(e, _)| e).collect();
    }

    /// Listed pairs as storage indices `(i, j)`, `i != j`, each unordered pair
    /// once (`i` the smaller stable id), sorted by `(min(i, j), max(i, j))`.
    pub fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.pairs.iter().map(|p| (p[0] as usize, p[1] as usize))
    }

    /// The cell grid of the last build (cells at least the largest list radius).
    #[must_use]
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's scenes split the contact pair loop evenly: with the few
    /// listed pairs per sphere of a contact-range list (4–8), 841 spheres
    /// (monolayer) and 1683 (bilayer) on two threads give at least two
    /// chunks per thread and no chunk above a quarter of the spheres (the
    /// floor of 4096 pairs gave 820 + 21 spheres: one thread did the loop).
    /// A large film keeps four chunks per thread; a tiny one stays whole.
    #[test]
    fn pair_loop_splits_the_paper_scenes_across_threads() {
        for n in [841usize, 1683] {
            for pp in [4usize, 5, 8] {
                let c = pair_chunk(n, pp * n, 2);
                let chunks = n.div_ceil(c);
                assert!(chunks >= 4 && c <= n.div_ceil(4), "n {n}, {pp} pairs/sphere: chunk {c}, {chunks} chunks");
            }
        }
        assert_eq!(pair_chunk(1_000_000, 5_000_000, 2), 125_000, "10⁶ spheres: four chunks per thread");
        assert!(pair_chunk(50, 200, 2) >= 50, "50 spheres, 200 pairs: below the floor, one task");
        assert!(pair_chunk(10, 0, 2) >= 10, "no pairs: one task, no division by zero");
    }

    /// Histories restored for pairs not yet listed wait for the next
    /// rebuild; that rebuild takes them and frees their storage (a
    /// restored film of 10⁵ spheres kept 94 B per sphere of it before).
    #[test]
    fn the_pending_histories_are_freed_once_transferred() {
        use dryfilm_core::{Domain, Material, Particles, Vec3};
        let m = Material::silica();
        let mut p = Particles::new();
        p.push_sphere(Vec3::new(0.2e-6, 0.5e-6, 30e-9), 25e-9, &m, 0).unwrap();
        p.push_sphere(Vec3::new(0.2e-6 + 51e-9, 0.5e-6, 30e-9), 25e-9, &m, 1).unwrap();
        let d = Domain::film(1e-6, 1e-6).unwrap();
        let mut list = PairList::<u32>::new(5e-9).unwrap();
        list.update(&p, &d, 2e-9).unwrap();
        // the listed pair's history, and 1000 of spheres not in this film
        let mut saved: Vec<(u64, u32)> = (2..1002).map(|k| (pair_key(k, k + 1), 7)).collect();
        saved.push((pair_key(0, 1), 3));
        list.set_histories(&saved);
        assert_eq!((list.history(0, 1), list.pending.len()), (Some(&3), 1000));
        list.invalidate();
        list.update(&p, &d, 2e-9).unwrap();
        assert_eq!(list.history(0, 1), Some(&3), "the listed pair's history carried over");
        assert_eq!(list.pending.capacity(), 0, "the transferred pending set still holds its storage");
    }

    #[test]
    fn stats_ties_go_to_the_smaller_pair_index_in_any_order() {
        // pairs 3 and 7 tie at overlap ratio 0.1, pair 5 is smaller
        let items = [(3usize, -0.1), (5, -0.05), (7, -0.1), (9, 0.2)];
        let mut fwd = StatAcc::default();
        for &(k, gap) in &items {
            fwd.add(k, gap, 1.0, 2.0);
        }
        let mut rev = StatAcc::default();
        for &(k, gap) in items.iter().rev() {
            rev.add(k, gap, 1.0, 2.0);
        }
        for st in [fwd, rev] {
            assert_eq!((st.max, st.worst, st.contacts), (0.1, Some(3), 3));
        }
        // merging halves in either order gives the same
        let (mut a, mut b) = (StatAcc::default(), StatAcc::default());
        a.add(7, -0.1, 1.0, 1.0);
        b.add(3, -0.1, 1.0, 1.0);
        b.add(5, -0.05, 1.0, 1.0);
        for m in [StatAcc::merge(a, b), StatAcc::merge(b, a)] {
            assert_eq!((m.max, m.worst, m.contacts), (0.1, Some(3), 3));
        }
        let none = StatAcc::merge(StatAcc::default(), StatAcc::default());
        assert_eq!((none.max, none.worst, none.contacts), (0.0, None, 0));
    }
}
