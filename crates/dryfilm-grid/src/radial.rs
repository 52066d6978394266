//! The fast path for radial laws: a structure-of-arrays half neighbour list
//! and a branch-free, four-lane kernel.
//!
//! # List
//!
//! Rows in storage order: row i holds the partners j > i (storage indices)
//! whose centre lies within r_i + r_j + max(cutoff, 0) + skin (minimum
//! image), ascending, padded with i itself to a multiple of four slots (a
//! padded lane is masked and adds exactly zero). Each pair is listed once.
//! In a film (z open) the padding partner is a ghost entry far above the
//! film, beyond every cutoff, so padded lanes need no mask.
//!
//! # Kernel
//!
//! For each row, four slots at a time: positions and radii are gathered
//! from a packed `[x, y, z, r]` array (one 256-bit load per partner and a
//! 4 × 4 transpose), the minimum image is taken branch-free
//! (`d − L·round(d/L)`), then gap = |d| − r_i − r_j, the law's signed
//! magnitude F ([`RadialForce::force_lanes`]) and q = F/|d|. Sphere i gets
//! −q d (summed in four lanes, added as ((l0 + l1) + (l2 + l3))), partner j
//! gets +q d at once.
//!
//! # Determinism
//!
//! Each sphere's radial force is its row sum, then the terms from the rows
//! of smaller index in **descending** row order — exactly a serial pass over
//! the rows in descending order that scatters each partner's term at once.
//! Rows are cut into contiguous chunks (by slot count) that run in
//! parallel; a chunk scatters directly onto its own spheres and buffers the
//! terms for spheres of later chunks, which a second pass appends, latest
//! source chunk first. That is the same sequence of additions for any
//! chunking, so the result is bit-identical for any thread count, and the
//! lanes are independent of the backend (AVX2 or portable: [`crate::simd`]),
//! so it is bit-identical on every CPU too. The total is then added to the
//! caller's force array. It does depend on the list (a row's lanes hold
//! different partners after a rebuild at another time), so restarts rebuild
//! the list where the uninterrupted run does (the engine invalidates it at
//! checkpoints).
//!
//! Units: SI (m, N).

use crate::cells::CellGrid;
use crate::minimg::MinImage;
use crate::simd::{dispatch, Backend, LanesOp};
use dryfilm_core::lanes::{Lanes, LANES, ROUNDING_MAGIC};
use dryfilm_core::{Domain, Error, Particles, RadialForce, RadialLanes, Result, Tag, Vec3};
use rayon::prelude::*;

/// Spheres per chunk of the parallel rebuild (fixed, so the split is reproducible).
const BUILD_CHUNK: usize = 512;
/// Fewest slots a task of the parallel kernel handles (≈ 4 ns each).
const MIN_SLOTS_PER_TASK: usize = 2048;
/// Height of the ghost partner that pads the rows in a film (z open): so far
/// above everything that every law is beyond its cutoff there (zero force).
const GHOST_Z: f64 = 1e100;

/// State of the last build.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Built {
    cutoff: f64,
    n: usize,
    domain: Domain,
}

/// The radial laws' neighbour list and kernel (see the [module docs](self)).
#[derive(Debug, Clone)]
pub struct RadialList {
    skin: f64,
    built: Option<Built>,
    invalid: bool,
    ref_pos: Vec<Vec3>,
    /// `row_start[i]..row_start[i + 1]`: the slots of row i (multiple of 4 long).
    row_start: Vec<u32>,
    /// Partner of each slot (i itself for a padding slot).
    js: Vec<u32>,
    /// The radial force of each sphere, accumulated before it is added out,
    /// as padded records `[x, y, z, 0]` \[N\] (one vector add per partner in
    /// the kernel's scatter).
    acc: Vec<[f64; 4]>,
    /// Per chunk: terms for spheres of later chunks, bucketed by target chunk.
    cross: Vec<Vec<Vec<(u32, Vec3)>>>,
    /// Number of accumulated forces [`add_to`](Self::add_to) will add (0: none).
    pending: usize,
    /// Packed positions and radii `[x, y, z, r]` \[m\].
    xyzr: Vec<[f64; 4]>,
    /// Tags when the caller passes none.
    default_tags: Vec<Tag>,
    pairs: usize,
    rebuilds: u64,
    grid: CellGrid,
    backend: Backend,
}

impl RadialList {
    /// An empty list with Verlet skin `skin` \[m\] (> 0 and finite).
    pub fn new(skin: f64) -> Result<Self> {
        dryfilm_core::error::check_positive("Verlet skin [m]", skin)?;
        Ok(Self {
            skin,
            built: None,
            invalid: true,
            ref_pos: Vec::new(),
            row_start: Vec::new(),
            js: Vec::new(),
            acc: Vec::new(),
            cross: Vec::new(),
            pending: 0,
            xyzr: Vec::new(),
            default_tags: Vec::new(),
            pairs: 0,
            rebuilds: 0,
            grid: CellGrid::default(),
            backend: Backend::Auto,
        })
    }

    /// The Verlet skin \[m\].
    #[must_use]
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Chooses the SIMD backend of the kernel (default [`Backend::Auto`];
    /// every backend gives the same bits).
    pub fn set_backend(&mut self, backend: Backend) {
        self.backend = backend;
    }

    /// Number of listed pairs (each once).
    #[must_use]
    pub fn num_pairs(&self) -> usize {
        self.pairs
    }

    /// Number of slots, padding included (a multiple of 4 per row).
    #[must_use]
    pub fn num_slots(&self) -> usize {
        self.js.len()
    }

    /// The list itself: `(row_start, partners)`: the slots of row i are
    /// `partners[row_start[i]..row_start[i + 1]]` (storage indices, padded to
    /// a multiple of 4 with n, the ghost, in a film, or with i itself when z
    /// is periodic). For tests and benchmarks.
    #[must_use]
    pub fn rows(&self) -> (&[u32], &[u32]) {
        (&self.row_start, &self.js)
    }

    /// Number of builds so far.
    #[must_use]
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Forces a rebuild at the next [`update`](Self::update).
    pub fn invalidate(&mut self) {
        self.invalid = true;
    }

    /// Whether the list must be rebuilt for these particles and `cutoff` \[m\]:
    /// after [`invalidate`](Self::invalidate), when the cutoff (bitwise), the
    /// particle count or the domain changed, or when a particle moved more
    /// than skin/2 since the last build (minimum image; NaN counts as far).
    #[must_use]
    pub fn needs_rebuild(&self, particles: &Particles, domain: &Domain, cutoff: f64) -> bool {
        if self.needs_rebuild_besides_motion(particles, domain, cutoff) {
            return true;
        }
        let mi = MinImage::new(domain);
        let lim2 = 0.25 * self.skin * self.skin;
        let mut far = false;
        for (p, r) in particles.pos().iter().zip(&self.ref_pos) {
            let d2 = mi.apply(*p - *r).length_squared();
            far |= d2 > lim2 || d2.is_nan();
        }
        far
    }

    /// [`needs_rebuild`](Self::needs_rebuild) without the displacement check
    /// (for an engine that checks displacements itself against the positions
    /// of the last build).
    #[must_use]
    pub fn needs_rebuild_besides_motion(&self, particles: &Particles, domain: &Domain, cutoff: f64) -> bool {
        match self.built {
            None => true,
            Some(b) => {
                self.invalid || b.cutoff.to_bits() != cutoff.to_bits() || b.n != particles.len() || b.domain != *domain
            }
        }
    }

    /// Rebuilds when [`needs_rebuild`](Self::needs_rebuild) says so; returns
    /// whether it did. Errors as [`rebuild`](Self::rebuild).
    pub fn update(&mut self, particles: &Particles, domain: &Domain, cutoff: f64, parallel: bool) -> Result<bool> {
        if !self.needs_rebuild(particles, domain, cutoff) {
            return Ok(false);
        }
        self.rebuild(particles, domain, cutoff, parallel)?;
        Ok(true)
    }

    /// Builds the list for laws of surface-gap cutoff `cutoff` \[m\] (−∞:
    /// empty list). Errors: cutoff NaN or +∞; the list radius 2 r_max +
    /// max(cutoff, 0) + skin above half the shortest period; non-finite
    /// positions; more than 2³¹ slots. After an error the list is invalid.
    pub fn rebuild(&mut self, particles: &Particles, domain: &Domain, cutoff: f64, parallel: bool) -> Result<()> {
        self.invalid = true;
        if cutoff.is_nan() || cutoff == f64::INFINITY {
            return Err(Error::invalid("radial cutoff [m]", cutoff, "finite, or -inf for no radial forces"));
        }
        let n = particles.len();
        self.row_start.clear();
        self.js.clear();
        self.pairs = 0;
        if cutoff == f64::NEG_INFINITY || n < 2 {
            self.row_start.resize(n + 1, 0);
            self.finish_build(particles, domain, cutoff);
            return Ok(());
        }
        let lcut = cutoff.max(0.0);
        let rmax = particles.max_radius();
        let rc = 2.0 * rmax + lcut + self.skin;
        let half = 0.5 * domain.lx().min(domain.ly()).min(domain.lz().unwrap_or(f64::INFINITY));
        if rc > half || rc.is_nan() {
            return Err(Error::invalid(
                "radial list radius 2 r_max + max(cutoff, 0) + skin [m]",
                rc,
                "<= half the shortest box period (enlarge the box, or reduce the skin or the cutoff)",
            ));
        }
        self.grid.rebuild(particles, domain, rc)?;
        let grid = &self.grid;
        let mi = MinImage::new(domain);
        let pos = particles.pos();
        let rad = particles.radius();
        let extra = lcut + self.skin;
        let max_candidates = 27 * grid.max_occupancy();
        // rows are padded with the ghost (index n) in a film, with i itself
        // (masked in the kernel) when z is periodic
        let ghost = domain.lz().is_none();
        // one chunk of rows: (row lengths, slots)
        let chunk = |c: usize| -> (Vec<u32>, Vec<u32>) {
            let lo = c * BUILD_CHUNK;
            let hi = (lo + BUILD_CHUNK).min(n);
            let mut lens = Vec::with_capacity(hi - lo);
            let mut slots = Vec::with_capacity((hi - lo) * 16);
            let mut partners = vec![0u32; max_candidates.max(1)];
            for i in lo..hi {
                let xi = pos[i];
                let ri = rad[i] + extra;
                let cell = grid.coords(grid.cell_of[i] as usize);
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
                let padded = m.div_ceil(LANES) * LANES;
                slots.extend_from_slice(found);
                let pad = if ghost { n as u32 } else { i as u32 };
                slots.resize(slots.len() + (padded - m), pad);
                lens.push(padded as u32);
            }
            (lens, slots)
        };
        let nchunks = n.div_ceil(BUILD_CHUNK);
        let parts: Vec<(Vec<u32>, Vec<u32>)> = if parallel && n >= 2 * BUILD_CHUNK {
            (0..nchunks).into_par_iter().map(chunk).collect()
        } else {
            (0..nchunks).map(chunk).collect()
        };
        let total: usize = parts.iter().map(|p| p.1.len()).sum();
        if total > (u32::MAX / 2) as usize {
            return Err(Error::invalid("radial list slots", total as f64, "< 2^31 (fewer neighbours per sphere)"));
        }
        self.row_start.reserve(n + 1);
        self.row_start.push(0);
        self.js.reserve(total);
        for (lens, slots) in &parts {
            for &l in lens {
                let last = *self.row_start.last().unwrap_or(&0);
                self.row_start.push(last + l);
            }
            self.js.extend_from_slice(slots);
        }
        self.finish_build(particles, domain, cutoff);
        Ok(())
    }

    /// Bookkeeping of a successful build.
    fn finish_build(&mut self, particles: &Particles, domain: &Domain, cutoff: f64) {
        let n = particles.len();
        let mut pairs = 0;
        for i in 0..n {
            for k in self.row_start[i] as usize..self.row_start[i + 1] as usize {
                let j = self.js[k] as usize;
                pairs += usize::from(j != i && j < n);
            }
        }
        self.pairs = pairs;
        self.ref_pos.clear();
        self.ref_pos.extend_from_slice(particles.pos());
        self.built = Some(Built { cutoff, n, domain: *domain });
        self.invalid = false;
        self.rebuilds += 1;
    }

    /// Adds the radial forces of `law` \[N\] into `force` (storage order):
    /// [`compute`](Self::compute) then [`add_to`](Self::add_to).
    ///
    /// `tags`: one [`Tag`] per particle, or `None` for each particle's species,
    /// wet. Call [`update`](Self::update) first in every step (it checks the
    /// displacements; this only rebuilds a list that was never built, was
    /// invalidated, or was built for another cutoff, count or domain). Positions should lie
    /// in the primary box in the periodic directions (any image works, the
    /// minimum image is exact for any separation). With `parallel`, the rows
    /// run on the ambient rayon pool; the result is bit-identical to the serial
    /// one (see the [module docs](self)). An inactive law adds nothing.
    ///
    /// Errors: those of [`rebuild`](Self::rebuild); `force` or `tags` shorter
    /// than the particle count.
    pub fn accumulate<R: RadialForce>(
        &mut self,
        law: &R,
        particles: &Particles,
        tags: Option<&[Tag]>,
        domain: &Domain,
        force: &mut [Vec3],
        parallel: bool,
    ) -> Result<()> {
        if force.len() < particles.len() {
            return Err(Error::invalid("force buffer length", force.len() as f64, ">= the particle count"));
        }
        self.compute(law, particles, tags, domain, parallel)?;
        self.add_to(force);
        Ok(())
    }

    /// The radial forces of `law` for these particles, kept inside the list
    /// until [`add_to`](Self::add_to) adds them out (so that the work can run
    /// beside other force loops that write the force array). See
    /// [`accumulate`](Self::accumulate) for the arguments and errors.
    pub fn compute<R: RadialForce>(
        &mut self,
        law: &R,
        particles: &Particles,
        tags: Option<&[Tag]>,
        domain: &Domain,
        parallel: bool,
    ) -> Result<()> {
        let n = particles.len();
        self.pending = 0;
        if tags.is_some_and(|t| t.len() < n) {
            return Err(Error::invalid("tags length", tags.map_or(0, <[Tag]>::len) as f64, ">= the particle count"));
        }
        let cutoff = law.cutoff();
        if !law.active() || cutoff == f64::NEG_INFINITY || n < 2 {
            return Ok(());
        }
        if self.needs_rebuild_besides_motion(particles, domain, cutoff) {
            self.rebuild(particles, domain, cutoff, parallel)?;
        }
        if self.pairs == 0 {
            return Ok(());
        }
        // n + 1 reserved up front: extending to n and then pushing the ghost
        // would double the capacity (32 B per sphere unused)
        self.xyzr.clear();
        self.xyzr.reserve(n + 1);
        self.xyzr.extend(particles.pos().iter().zip(particles.radius()).map(|(p, &r)| [p.x, p.y, p.z, r]));
        self.xyzr.push([0.0, 0.0, GHOST_Z, 0.0]);
        // the tags with one (default) entry for the ghost
        self.default_tags.clear();
        self.default_tags.reserve(n + 1);
        match tags {
            Some(t) => self.default_tags.extend_from_slice(&t[..n]),
            None => self.default_tags.extend(particles.species().iter().map(|&s| Tag::new(s, false))),
        }
        self.default_tags.push(Tag::default());
        let tags: &[Tag] = &self.default_tags;
        let radius = particles.radius();
        let r0 = radius[0];
        let mono = radius.iter().all(|&r| r.to_bits() == r0.to_bits()).then_some(r0 * r0 / (r0 + r0));
        let reach = 2.0 * particles.max_radius() + cutoff.max(0.0) + 2.0 * self.skin;
        let geo = Geometry::new(domain, mono, reach);
        self.acc.clear();
        self.acc.resize(n, [0.0; 4]);
        let chunks = self.chunk_bounds(parallel);
        let nchunks = chunks.len() - 1;
        if self.cross.len() < nchunks {
            self.cross.resize_with(nchunks, Vec::new);
        }
        for c in &mut self.cross[..nchunks] {
            c.resize_with(nchunks, Vec::new);
            for b in c.iter_mut() {
                b.clear();
            }
        }
        let view = View { xyzr: &self.xyzr, tags, row_start: &self.row_start, js: &self.js, n, chunks: &chunks };
        run_rows(self.backend, law, &view, &geo, &mut self.acc, &mut self.cross[..nchunks]);
        // terms for spheres of later chunks, latest source chunk first
        let cross = &self.cross[..nchunks];
        for d in 1..nchunks {
            for src in cross[..d].iter().rev() {
                for &(q, f) in &src[d] {
                    let a = &mut self.acc[q as usize];
                    a[0] += f.x;
                    a[1] += f.y;
                    a[2] += f.z;
                }
            }
        }
        self.pending = n;
        Ok(())
    }

    /// Adds the forces of the last [`compute`](Self::compute) \[N\] into `force`
    /// (once: a second call adds nothing). `force` must hold at least as many
    /// entries as there were particles (extra ones are left alone).
    pub fn add_to(&mut self, force: &mut [Vec3]) {
        let n = self.pending.min(force.len());
        for (f, a) in force[..n].iter_mut().zip(&self.acc[..n]) {
            *f += Vec3::new(a[0], a[1], a[2]);
        }
        self.pending = 0;
    }

    /// Row boundaries of the kernel's chunks (first row of each chunk, then n).
    fn chunk_bounds(&self, parallel: bool) -> Vec<usize> {
        let n = self.row_start.len() - 1;
        let slots = self.js.len();
        let threads = if parallel { rayon::current_num_threads().clamp(1, 64) } else { 1 };
        let want = if threads == 1 { 1 } else { (slots / MIN_SLOTS_PER_TASK).clamp(1, 2 * threads) };
        let mut b = Vec::with_capacity(want + 1);
        b.push(0);
        for c in 1..want {
            let target = (slots * c / want) as u32;
            let row = self.row_start.partition_point(|&s| s < target).min(n);
            if row > *b.last().unwrap_or(&0) {
                b.push(row);
            }
        }
        b.push(n);
        b
    }
}

/// Periods and the monodisperse shortcut of one kernel call.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    /// (period, 1/period) of x, y and (when periodic) z.
    px: (f64, f64),
    py: (f64, f64),
    pz: Option<(f64, f64)>,
    /// R* when every sphere has the same radius (the same bits as r r/(r + r)).
    mono_reff: Option<f64>,
    /// A row whose sphere lies at least this far from the x and y faces
    /// needs no minimum image (no partner can be across a face) \[m\].
    reach: f64,
}

impl Geometry {
    fn new(d: &Domain, mono_reff: Option<f64>, reach: f64) -> Self {
        Self {
            px: (d.lx(), 1.0 / d.lx()),
            py: (d.ly(), 1.0 / d.ly()),
            pz: d.lz().map(|l| (l, 1.0 / l)),
            mono_reff,
            reach,
        }
    }
    /// True when sphere `p` is far enough from the x and y faces for its row
    /// to skip the minimum image (bitwise the same result: the image
    /// correction is exactly zero there).
    #[inline(always)]
    fn interior(&self, p: &[f64; 4]) -> bool {
        p[0] >= self.reach && p[0] <= self.px.0 - self.reach && p[1] >= self.reach && p[1] <= self.py.0 - self.reach
    }
}

/// What the kernel reads.
struct View<'a> {
    /// Packed positions and radii, with the ghost at index n.
    xyzr: &'a [[f64; 4]],
    /// Tags, with the ghost's at index n.
    tags: &'a [Tag],
    row_start: &'a [u32],
    js: &'a [u32],
    n: usize,
    /// First row of each chunk, then n.
    chunks: &'a [usize],
}

/// `d − L·round(d/L)` lane by lane (round half to even, branch-free).
#[inline(always)]
fn min_image<S: Lanes>(s: S, d: S::F, (l, inv): (f64, f64)) -> S::F {
    let m = s.splat(ROUNDING_MAGIC);
    let k = s.sub(s.add(s.mul(d, s.splat(inv)), m), m);
    s.sub(d, s.mul(k, s.splat(l)))
}

/// The scalar form of [`min_image`] (the same bits).
#[inline(always)]
pub(crate) fn min_image_scalar(d: f64, (l, inv): (f64, f64)) -> f64 {
    let k = (d * inv + ROUNDING_MAGIC) - ROUNDING_MAGIC;
    d - k * l
}

/// Runs the rows of every chunk (in parallel when there are several):
/// `acc` is every sphere's accumulator, `cross[c]` chunk c's buckets.
fn run_rows<R: RadialForce>(
    backend: Backend,
    law: &R,
    view: &View<'_>,
    geo: &Geometry,
    acc: &mut [[f64; 4]],
    cross: &mut [Vec<Vec<(u32, Vec3)>>],
) {
    // chunks c0..c1 with their accumulators (rows chunks[c0]..chunks[c1])
    fn split<R: RadialForce>(
        backend: Backend,
        law: &R,
        view: &View<'_>,
        geo: &Geometry,
        c0: usize,
        acc: &mut [[f64; 4]],
        cross: &mut [Vec<Vec<(u32, Vec3)>>],
    ) {
        let nc = cross.len();
        if nc == 1 {
            let rows = (view.chunks[c0], view.chunks[c0 + 1]);
            dispatch(backend, RowsOp { law, view, geo, rows, acc, cross: &mut cross[0] });
            return;
        }
        let mid = nc / 2;
        let split_row = view.chunks[c0 + mid] - view.chunks[c0];
        let (a0, a1) = acc.split_at_mut(split_row);
        let (x0, x1) = cross.split_at_mut(mid);
        rayon::join(|| split(backend, law, view, geo, c0, a0, x0), || split(backend, law, view, geo, c0 + mid, a1, x1));
    }
    split(backend, law, view, geo, 0, acc, cross);
}

/// The rows `rows.0..rows.1` (one chunk): `acc` is that chunk's slice of
/// accumulators, `cross` its buckets (by target chunk).
struct RowsOp<'a, 'b, R> {
    law: &'a R,
    view: &'a View<'b>,
    geo: &'a Geometry,
    rows: (usize, usize),
    acc: &'a mut [[f64; 4]],
    cross: &'a mut Vec<Vec<(u32, Vec3)>>,
}

impl<R: RadialForce> LanesOp for RowsOp<'_, '_, R> {
    type Output = ();
    #[inline(always)]
    fn run<S: Lanes>(self, s: S) {
        match (self.geo.pz.is_some(), self.geo.mono_reff.is_some()) {
            (false, true) => rows::<S, R, false, true>(s, self),
            (false, false) => rows::<S, R, false, false>(s, self),
            (true, true) => rows::<S, R, true, true>(s, self),
            (true, false) => rows::<S, R, true, false>(s, self),
        }
    }
}

/// The rows of one chunk in descending order; `PZ`: z periodic (rows padded
/// with i, masked), else a film (rows padded with the ghost, no mask);
/// `MONO`: one radius.
#[inline(always)]
fn rows<S: Lanes, R: RadialForce, const PZ: bool, const MONO: bool>(s: S, op: RowsOp<'_, '_, R>) {
    let RowsOp { law, view, geo, rows: (r0, r1), acc, cross } = op;
    for i in (r0..r1).rev() {
        let out = if !PZ && geo.interior(&view.xyzr[i]) {
            row::<S, R, PZ, MONO, false>(s, law, view, geo, i, (r0, r1), acc, cross)
        } else {
            row::<S, R, PZ, MONO, true>(s, law, view, geo, i, (r0, r1), acc, cross)
        };
        acc[i - r0] = [out.x, out.y, out.z, 0.0];
    }
}

/// One row: scatters the partners' terms and returns sphere i's row sum
/// (four lanes, then ((l0 + l1) + (l2 + l3))). `WRAP`: take the minimum
/// image in x and y.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn row<S: Lanes, R: RadialForce, const PZ: bool, const MONO: bool, const WRAP: bool>(
    s: S,
    law: &R,
    view: &View<'_>,
    geo: &Geometry,
    i: usize,
    (r0, r1): (usize, usize),
    acc: &mut [[f64; 4]],
    cross: &mut [Vec<(u32, Vec3)>],
) -> Vec3 {
    let zero = s.splat(0.0);
    let (k0, k1) = (view.row_start[i] as usize, view.row_start[i + 1] as usize);
    let [xi, yi, zi, ri] = view.xyzr[i];
    let (xv, yv, zv, rv) = (s.splat(xi), s.splat(yi), s.splat(zi), s.splat(ri));
    let reff_mono = s.splat(geo.mono_reff.unwrap_or(0.0));
    let (mut ax, mut ay, mut az) = (zero, zero, zero);
    for jb in view.js[k0..k1].chunks_exact(LANES) {
        let j = [jb[0], jb[1], jb[2], jb[3]];
        let x = view.xyzr;
        let [xj, yj, zj, rj] =
            s.transpose4([&x[j[0] as usize], &x[j[1] as usize], &x[j[2] as usize], &x[j[3] as usize]]);
        let (mut dx, mut dy, mut dz) = (s.sub(xj, xv), s.sub(yj, yv), s.sub(zj, zv));
        if WRAP {
            dx = min_image(s, dx, geo.px);
            dy = min_image(s, dy, geo.py);
        }
        if PZ {
            if let Some(p) = geo.pz {
                dz = min_image(s, dz, p);
            }
        }
        let d2 = s.add(s.add(s.mul(dx, dx), s.mul(dy, dy)), s.mul(dz, dz));
        let d = s.sqrt(d2);
        let gap = s.sub(s.sub(d, rv), rj);
        let reff = if MONO { reff_mono } else { s.div(s.mul(rv, rj), s.add(rv, rj)) };
        let lanes = RadialLanes { gap, ri: rv, rj, reff, tags: view.tags, i: [i as u32; LANES], j };
        let f = law.force_lanes(s, &lanes);
        let q = if PZ {
            let valid = s.mask([j[0] as usize != i, j[1] as usize != i, j[2] as usize != i, j[3] as usize != i]);
            s.select(valid, s.div(f, d), zero)
        } else {
            s.div(f, d)
        };
        let (fx, fy, fz) = (s.mul(q, dx), s.mul(q, dy), s.mul(q, dz));
        ax = s.sub(ax, fx);
        ay = s.sub(ay, fy);
        az = s.sub(az, fz);
        // the lanes as records [fx, fy, fz, 0]: one vector add per partner
        // (the same IEEE adds, component by component, as three scalar ones)
        let t = s.transpose4v([fx, fy, fz, zero]);
        for l in 0..LANES {
            let jl = j[l] as usize;
            if jl < r1 {
                // this chunk's sphere (or i itself, a masked zero overwritten below)
                let a = &mut acc[jl - r0];
                *a = s.to_array(s.add(s.from_array(*a), t[l]));
            } else if jl < view.n {
                let c = view.chunks.partition_point(|&b| b <= jl) - 1;
                let t = s.to_array(t[l]);
                cross[c].push((jl as u32, Vec3::new(t[0], t[1], t[2])));
            }
        }
    }
    let h = |v: [f64; LANES]| (v[0] + v[1]) + (v[2] + v[3]);
    Vec3::new(h(s.to_array(ax)), h(s.to_array(ay)), h(s.to_array(az)))
}

/// The radial force of one pair computed the way the kernel does, lane by
/// lane (for tests): `(force on i, force on j)` \[N\] for partners `i`, `j`.
pub fn radial_pair_force<R: RadialForce>(
    law: &R,
    particles: &Particles,
    tags: &[Tag],
    domain: &Domain,
    i: usize,
    j: usize,
) -> (Vec3, Vec3) {
    let geo = Geometry::new(domain, None, f64::INFINITY);
    let (pi, pj) = (particles.pos()[i], particles.pos()[j]);
    let dx = min_image_scalar(pj.x - pi.x, geo.px);
    let dy = min_image_scalar(pj.y - pi.y, geo.py);
    let dz = match geo.pz {
        Some(p) => min_image_scalar(pj.z - pi.z, p),
        None => pj.z - pi.z,
    };
    let d = (dx * dx + dy * dy + dz * dz).sqrt();
    let (ri, rj) = (particles.radius()[i], particles.radius()[j]);
    let p =
        dryfilm_core::RadialPair { gap: (d - ri) - rj, ri, rj, reff: ri * rj / (ri + rj), ti: tags[i], tj: tags[j] };
    let q = law.force(&p) / d;
    let fj = Vec3::new(q * dx, q * dy, q * dz);
    (-fj, fj)
}
