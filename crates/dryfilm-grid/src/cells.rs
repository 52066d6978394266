//! Cell list (linked by counting sort) and its [`NeighbourQuery`] view.

use dryfilm_core::{Domain, Error, NeighbourQuery, Particles, Result, Vec3};

/// Relative amount by which cells are made wider than requested, so that
/// a separation equal to the requested cell size never straddles two cells
/// through rounding.
const CELL_INFLATE: f64 = 1e-9;
/// Relative margin on search reaches (cells to look at).
const REACH_MARGIN: f64 = 1e-10;
/// Relative amount by which the ring width is smaller than the cell width.
const RING_SHRINK: f64 = 1e-9;

/// One axis of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Axis {
    /// Number of cells (≥ 1).
    pub(crate) n: usize,
    /// Cell width \[m\].
    pub(crate) w: f64,
    /// Lower edge of cell 0 \[m\] (0 for periodic axes).
    origin: f64,
    /// Period \[m\] when the axis is periodic (coordinates are wrapped first).
    period: Option<f64>,
    /// Whether cell indices wrap around (periodic axis, or a hashed open z axis).
    pub(crate) cyclic: bool,
}

impl Axis {
    /// A periodic axis of length `l` with cells at least `cs` wide, at most `cap` cells.
    fn periodic(l: f64, cs: f64, cap: usize) -> Self {
        Self::periodic_n(l, cells_for(l, cs).min(cap.max(1)))
    }

    /// A periodic axis of length `l` with `n >= 1` cells.
    fn periodic_n(l: f64, n: usize) -> Self {
        Self { n, w: l / n as f64, origin: 0.0, period: Some(l), cyclic: true }
    }

    /// Cell index of coordinate `x`.
    #[inline]
    pub(crate) fn cell(&self, x: f64) -> usize {
        let u = match self.period {
            Some(l) => wrap1(x, l),
            None => x - self.origin,
        };
        let t = (u / self.w).floor();
        // NaN and negative values land in cell 0 (positions are checked finite at build).
        let t = if t > 0.0 { t } else { 0.0 };
        if self.cyclic && self.period.is_none() {
            // hashed open axis: layer index modulo n (`as` saturates for huge t)
            ((t as u64) % self.n as u64) as usize
        } else {
            (t as usize).min(self.n - 1)
        }
    }

    /// Number of cells to look at on each side for a search radius `r` \[m\].
    #[inline]
    pub(crate) fn reach(&self, r: f64) -> usize {
        let k = (r / self.w * (1.0 + REACH_MARGIN)).ceil();
        if k >= 1.0 {
            if k < self.n as f64 {
                k as usize
            } else {
                self.n
            }
        } else {
            1
        }
    }

    /// Smallest and largest representative offset: on a cyclic axis every cell is
    /// `c + o (mod n)` for exactly one `o` in `lo..=hi`.
    #[inline]
    pub(crate) fn rep_range(&self) -> (isize, isize) {
        if self.cyclic {
            (-(((self.n - 1) / 2) as isize), (self.n / 2) as isize)
        } else {
            (isize::MIN / 2, isize::MAX / 2)
        }
    }

    /// The distinct cells `c + o` for `|o| <= k`, as up to two half-open index ranges.
    #[inline]
    pub(crate) fn span(&self, c: usize, k: usize) -> [(usize, usize); 2] {
        if !self.cyclic {
            return [(c.saturating_sub(k), (c + k + 1).min(self.n)), (0, 0)];
        }
        let (rlo, rhi) = self.rep_range();
        let k = k.min(self.n) as isize;
        let lo = (-k).max(rlo);
        let hi = k.min(rhi);
        let len = (hi - lo + 1) as usize;
        let start = (c as isize + lo).rem_euclid(self.n as isize) as usize;
        if start + len <= self.n {
            [(start, start + len), (0, 0)]
        } else {
            [(start, self.n), (0, start + len - self.n)]
        }
    }

    /// Cell `c + o` (o a representative offset on a cyclic axis), or `None` when
    /// it falls outside a non-cyclic axis.
    #[inline]
    fn offset(&self, c: usize, o: isize) -> Option<usize> {
        let t = c as isize + o;
        if self.cyclic {
            Some(t.rem_euclid(self.n as isize) as usize)
        } else if t >= 0 && (t as usize) < self.n {
            Some(t as usize)
        } else {
            None
        }
    }
}

/// Number of cells at least `cs` wide that fit in `l` (≥ 1).
/// Most cells a grid of `n` particles may have.
fn cell_cap(n: usize) -> usize {
    8 * n + 1024
}

/// The x and y axes of a grid with cells at least `cs` \[m\] wide and at
/// most `cap` cells: x and y are coarsened together when the box would need
/// more (larger cells are always valid).
fn xy_axes(domain: &Domain, cs: f64, cap: usize) -> [Axis; 2] {
    let mut ax = Axis::periodic(domain.lx(), cs, cap);
    let mut ay = Axis::periodic(domain.ly(), cs, cap);
    if ax.n as f64 * ay.n as f64 > cap as f64 {
        let s = (cap as f64 / (ax.n as f64 * ay.n as f64)).sqrt();
        ax = Axis::periodic_n(domain.lx(), ((ax.n as f64 * s).floor() as usize).max(1));
        ay = Axis::periodic_n(domain.ly(), ((ay.n as f64 * s).floor() as usize).max(1));
    }
    [ax, ay]
}

/// Ring width of x–y axes: slightly less than the narrower cell width \[m\].
fn ring_width_of(ax: &[Axis]) -> f64 {
    ax[0].w.min(ax[1].w) * (1.0 - RING_SHRINK)
}

fn cells_for(l: f64, cs: f64) -> usize {
    let q = (l / cs).floor();
    if q >= 1.0 {
        if q < 1e12 {
            q as usize
        } else {
            1_000_000_000_000
        }
    } else {
        1
    }
}

#[inline]
fn wrap1(x: f64, l: f64) -> f64 {
    let w = x - l * (x / l).floor();
    if w >= l || w < 0.0 {
        0.0
    } else {
        w
    }
}

/// A cell list over the particles: x and y periodic (cells of at least the
/// requested size tile each period), z periodic when [`Domain::lz`] is `Some`,
/// else open.
///
/// On an open z axis the layers start at the lowest particle; when the
/// particles' z-extent would need more layers than memory allows (about
/// 8 N + 1024 cells in all), layer indices are hashed modulo the number of
/// layers, so one particle far above the film costs nothing. Cells are at
/// least `cell_size` in every direction (x and y are also coarsened when the
/// box would need more cells than that bound).
///
/// Storage: particles are counting-sorted by cell (linear index
/// `((cy · nx) + cx) · nz + cz`, so the cells of one x–y column are
/// contiguous); within a cell they keep storage order. The grid reflects the
/// positions it was built from: rebuild it after particles move.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellGrid {
    pub(crate) ax: [Axis; 3],
    /// `cell_start[c]..cell_start[c + 1]` indexes `items` for cell `c`.
    pub(crate) cell_start: Vec<u32>,
    /// Particle storage indices sorted by cell.
    pub(crate) items: Vec<u32>,
    /// Positions in `items` order \[m\].
    pub(crate) sorted_pos: Vec<Vec3>,
    /// Radii in `items` order \[m\].
    pub(crate) sorted_rad: Vec<f64>,
    /// Largest number of particles in one cell.
    pub(crate) max_occ: usize,
    /// Linear cell index of each particle (storage order).
    pub(crate) cell_of: Vec<u32>,
}

impl Default for Axis {
    fn default() -> Self {
        Self { n: 1, w: 1.0, origin: 0.0, period: None, cyclic: false }
    }
}

impl CellGrid {
    /// Builds the cell list with cells at least `cell_size` \[m\] wide.
    ///
    /// Errors if `cell_size` is not positive and finite, if a position is not
    /// finite, or if there are 2^31 particles or more.
    pub fn build(particles: &Particles, domain: &Domain, cell_size: f64) -> Result<Self> {
        let mut g = Self::default();
        g.rebuild(particles, domain, cell_size)?;
        Ok(g)
    }

    /// Rebuilds in place, reusing the buffers (see [`CellGrid::build`]).
    pub fn rebuild(&mut self, particles: &Particles, domain: &Domain, cell_size: f64) -> Result<()> {
        dryfilm_core::error::check_positive("cell size [m]", cell_size)?;
        let n = particles.len();
        if n > u32::MAX as usize / 2 {
            return Err(Error::count("particles in the cell grid", n, "<= 2^31 - 1"));
        }
        let pos = particles.pos();
        let mut zmin = f64::INFINITY;
        let mut zmax = f64::NEG_INFINITY;
        for p in pos {
            if !p.is_finite() {
                let bad = [p.x, p.y, p.z].into_iter().find(|v| !v.is_finite()).unwrap_or(f64::NAN);
                return Err(Error::invalid("particle position [m]", bad, "finite"));
            }
            zmin = zmin.min(p.z);
            zmax = zmax.max(p.z);
        }
        let (cs, cap) = (cell_size * (1.0 + CELL_INFLATE), cell_cap(n));
        let [ax, ay] = xy_axes(domain, cs, cap);
        let zcap = (cap / (ax.n * ay.n)).max(1);
        let az = match domain.lz() {
            Some(lz) => Axis::periodic(lz, cs, zcap),
            None => {
                let (lo, extent) = if n == 0 { (0.0, 0.0) } else { (zmin, zmax - zmin) };
                let need = (extent / cs).floor() + 1.0;
                if need <= zcap as f64 {
                    Axis { n: need as usize, w: cs, origin: lo, period: None, cyclic: false }
                } else {
                    Axis { n: zcap, w: cs, origin: lo, period: None, cyclic: true }
                }
            }
        };
        self.ax = [ax, ay, az];
        let ncell = ax.n * ay.n * az.n;

        // counting sort by cell, stable in storage order
        self.cell_of.clear();
        let (nx, nz) = (ax.n, az.n);
        self.cell_of.extend(pos.iter().map(|p| ((ay.cell(p.y) * nx + ax.cell(p.x)) * nz + az.cell(p.z)) as u32));
        self.cell_start.clear();
        self.cell_start.resize(ncell + 1, 0);
        for &c in &self.cell_of {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.items.clear();
        self.items.resize(n, 0);
        self.sorted_pos.clear();
        self.sorted_pos.resize(n, Vec3::ZERO);
        self.sorted_rad.clear();
        self.sorted_rad.resize(n, 0.0);
        let rad = particles.radius();
        // next free slot of each cell
        let mut cursor: Vec<u32> = self.cell_start[..ncell].to_vec();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut cursor[c as usize];
            self.items[*slot as usize] = i as u32;
            self.sorted_pos[*slot as usize] = pos[i];
            self.sorted_rad[*slot as usize] = rad[i];
            *slot += 1;
        }
        self.max_occ = self.cell_start.windows(2).map(|w| (w[1] - w[0]) as usize).max().unwrap_or(0);
        Ok(())
    }

    #[inline]
    pub(crate) fn linear(&self, cx: usize, cy: usize, cz: usize) -> usize {
        (cy * self.ax[0].n + cx) * self.ax[2].n + cz
    }

    /// Cell coordinates (cx, cy, cz) of linear cell `c`.
    #[inline]
    pub(crate) fn coords(&self, c: usize) -> (usize, usize, usize) {
        let nz = self.ax[2].n;
        let col = c / nz;
        (col % self.ax[0].n, col / self.ax[0].n, c % nz)
    }

    /// Number of particles the grid was built from.
    #[must_use]
    pub fn len(&self) -> usize {
        self.items.len()
    }
    /// True when built from no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
    /// Number of cells along x, y and z.
    #[must_use]
    pub fn dims(&self) -> [usize; 3] {
        [self.ax[0].n, self.ax[1].n, self.ax[2].n]
    }
    /// Cell widths along x, y and z \[m\] (each at least the requested cell size).
    #[must_use]
    pub fn cell_lengths(&self) -> [f64; 3] {
        [self.ax[0].w, self.ax[1].w, self.ax[2].w]
    }
    /// Whether the open z axis hashes its layers (the particles' z-extent
    /// needs more layers than the memory bound allows).
    #[must_use]
    pub fn z_hashed(&self) -> bool {
        self.ax[2].cyclic && self.ax[2].period.is_none()
    }
    /// Linear index of the cell holding particle `i` (storage index), if any.
    #[must_use]
    pub fn cell_of(&self, i: usize) -> Option<usize> {
        self.cell_of.get(i).map(|&c| c as usize)
    }
    /// Largest number of particles in one cell.
    #[must_use]
    pub fn max_occupancy(&self) -> usize {
        self.max_occ
    }
    /// Particle storage indices, sorted by cell (storage order within a cell).
    #[must_use]
    pub fn sorted_indices(&self) -> &[u32] {
        &self.items
    }

    /// Width of one ring of the horizontal ring search \[m\]: slightly less
    /// than the narrower of the x and y cell widths.
    #[must_use]
    pub fn ring_width(&self) -> f64 {
        ring_width_of(&self.ax)
    }

    /// The [`ring_width`](Self::ring_width) \[m\] a grid of `n` particles
    /// in `domain` built with `cell_size` \[m\] would have, without building
    /// it (the x–y cells depend only on these three). For a law that reads
    /// only the ring width of the engine's query (the lateral capillary
    /// force searches a grid of its own), so the engine can skip the build
    /// and pass the same width. `None` when `cell_size` is not positive and
    /// finite (where [`rebuild`](Self::rebuild) errs).
    #[must_use]
    pub fn ring_width_for(domain: &Domain, n: usize, cell_size: f64) -> Option<f64> {
        if !(cell_size.is_finite() && cell_size > 0.0) {
            return None;
        }
        let [ax, ay] = xy_axes(domain, cell_size * (1.0 + CELL_INFLATE), cell_cap(n));
        Some(ring_width_of(&[ax, ay]))
    }

    /// A [`NeighbourQuery`] over these cells; `particles` and `domain` must be
    /// the ones the grid was built from (same positions).
    #[must_use]
    pub fn query<'a>(&'a self, particles: &'a Particles, domain: &'a Domain) -> GridQuery<'a> {
        GridQuery { grid: self, particles, domain }
    }

    /// Index range into `items` of cells `z0..z1` of column (cx, cy).
    #[inline]
    pub(crate) fn range(&self, cx: usize, cy: usize, z: (usize, usize)) -> (usize, usize) {
        let base = self.linear(cx, cy, 0);
        (self.cell_start[base + z.0] as usize, self.cell_start[base + z.1] as usize)
    }

    /// Calls `f(t)` for every index `t` into `items` whose particle lies in a
    /// cell within `k = (kx, ky, kz)` cells of cell `(cx, cy, cz)`, each cell once.
    #[inline]
    pub(crate) fn for_each_candidate<F: FnMut(usize)>(
        &self,
        c: (usize, usize, usize),
        k: (usize, usize, usize),
        mut f: F,
    ) {
        self.for_each_range(c, k, |s, e| {
            for t in s..e {
                f(t);
            }
        });
    }

    /// Like [`for_each_candidate`](Self::for_each_candidate), but calls
    /// `f(s, e)` with each non-empty contiguous range `s..e` of `items`
    /// (consecutive cells of a column).
    #[inline]
    pub(crate) fn for_each_range<F: FnMut(usize, usize)>(
        &self,
        (cx, cy, cz): (usize, usize, usize),
        (kx, ky, kz): (usize, usize, usize),
        mut f: F,
    ) {
        let xs = self.ax[0].span(cx, kx);
        let ys = self.ax[1].span(cy, ky);
        let zs = self.ax[2].span(cz, kz);
        for &(y0, y1) in &ys {
            for y in y0..y1 {
                for &(x0, x1) in &xs {
                    for x in x0..x1 {
                        for &z in &zs {
                            if z.0 < z.1 {
                                let (s, e) = self.range(x, y, z);
                                if s < e {
                                    f(s, e);
                                }
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The cell grid seen as a [`NeighbourQuery`] (see [`CellGrid::query`]).
///
/// * `for_each_within(i, r, f)`: exactly the particles `j != i` with
///   `|min_image(x_j − x_i)| <= r`, each once, `d` from [`Domain::min_image`]
///   — the same set as [`dryfilm_core::BruteForceQuery`], for any `r`.
/// * Rings are square annuli of cell columns (all heights): ring `k` holds
///   the columns whose least x–y cell offset from i's column has Chebyshev
///   norm `k`, the offsets taken modulo the periods so every column, hence
///   every particle, is in exactly one ring. With `w =` [`CellGrid::ring_width`]
///   a particle in ring `k` is at least `(k − 1) w` away horizontally and every
///   particle within horizontal distance `k w` is in rings `0..=k`; it is
///   also at most `(k + 1) √2` cell widths away. Returns `false` (calling
///   nothing) once ring `k` has no columns (k beyond half the cells across in
///   both x and y), so `while q.for_each_in_ring(i, k, f) { k += 1 }` visits
///   every other particle exactly once. Build the grid with `cell_size` equal
///   to the ring width wanted (for the lateral capillary force, about one
///   diameter).
///
/// When `particles` does not have as many particles as the grid was built
/// from, or `i` is out of range, queries find nothing (and rings return `false`).
#[derive(Debug, Clone, Copy)]
pub struct GridQuery<'a> {
    grid: &'a CellGrid,
    particles: &'a Particles,
    domain: &'a Domain,
}

impl GridQuery<'_> {
    #[inline]
    fn ok(&self, i: usize) -> bool {
        i < self.grid.items.len() && self.particles.len() == self.grid.items.len()
    }

    #[inline]
    fn visit_column<F: FnMut(usize, Vec3)>(&self, i: usize, cx: usize, cy: usize, f: &mut F) {
        let g = self.grid;
        let (s, e) = g.range(cx, cy, (0, g.ax[2].n));
        let pos = self.particles.pos();
        let xi = pos[i];
        for &j in &g.items[s..e] {
            let j = j as usize;
            if j != i {
                f(j, self.domain.min_image(pos[j] - xi));
            }
        }
    }
}

impl NeighbourQuery for GridQuery<'_> {
    fn for_each_within<F: FnMut(usize, Vec3)>(&self, i: usize, radius: f64, mut f: F) {
        if !self.ok(i) || radius.is_nan() || radius < 0.0 {
            return;
        }
        let g = self.grid;
        let c = g.coords(g.cell_of[i] as usize);
        let k = (g.ax[0].reach(radius), g.ax[1].reach(radius), g.ax[2].reach(radius));
        let pos = self.particles.pos();
        let xi = pos[i];
        g.for_each_candidate(c, k, |t| {
            let j = g.items[t] as usize;
            if j != i {
                let d = self.domain.min_image(pos[j] - xi);
                if d.length() <= radius {
                    f(j, d);
                }
            }
        });
    }

    fn for_each_in_ring<F: FnMut(usize, Vec3)>(&self, i: usize, ring: usize, mut f: F) -> bool {
        if !self.ok(i) {
            return false;
        }
        let g = self.grid;
        let (ax, ay) = (g.ax[0], g.ax[1]);
        let (xlo, xhi) = ax.rep_range();
        let (ylo, yhi) = ay.rep_range();
        if ring as isize > xhi.max(yhi) {
            return false;
        }
        let (cx, cy, _) = g.coords(g.cell_of[i] as usize);
        let k = ring as isize;
        let in_x = |o: isize| o >= xlo && o <= xhi;
        let in_y = |o: isize| o >= ylo && o <= yhi;
        if k == 0 {
            self.visit_column(i, cx, cy, &mut f);
            return true;
        }
        let ox_lo = (-k).max(xlo);
        let ox_hi = k.min(xhi);
        // rows oy = -k and oy = +k, full x extent
        for oy in [-k, k] {
            if in_y(oy) {
                for ox in ox_lo..=ox_hi {
                    if let (Some(x), Some(y)) = (ax.offset(cx, ox), ay.offset(cy, oy)) {
                        self.visit_column(i, x, y, &mut f);
                    }
                }
            }
        }
        // columns ox = -k and ox = +k, |oy| < k
        let oy_lo = (-k + 1).max(ylo);
        let oy_hi = (k - 1).min(yhi);
        for ox in [-k, k] {
            if in_x(ox) {
                for oy in oy_lo..=oy_hi {
                    if let (Some(x), Some(y)) = (ax.offset(cx, ox), ay.offset(cy, oy)) {
                        self.visit_column(i, x, y, &mut f);
                    }
                }
            }
        }
        true
    }

    fn ring_width(&self) -> f64 {
        self.grid.ring_width()
    }
}

/// Permutation that sorts particles by cell (cells at least `cell_size` \[m\]
/// wide, ordered as in [`CellGrid`]; storage order within a cell) for cache
/// locality. New index `k` holds the particle at `order[k]`: apply it with
/// [`Particles::permute`], then call [`crate::PairList::invalidate`].
/// Deterministic. Returns the identity when the grid cannot be built
/// (non-positive `cell_size`, non-finite positions).
#[must_use]
pub fn spatial_order(particles: &Particles, domain: &Domain, cell_size: f64) -> Vec<usize> {
    match CellGrid::build(particles, domain, cell_size) {
        Ok(g) => g.items.iter().map(|&i| i as usize).collect(),
        Err(_) => (0..particles.len()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(n: usize, cyclic: bool) -> Axis {
        Axis { n, w: 1.0, origin: 0.0, period: if cyclic { Some(n as f64) } else { None }, cyclic }
    }

    fn cells(a: &Axis, c: usize, k: usize) -> Vec<usize> {
        let mut v: Vec<usize> = a.span(c, k).iter().flat_map(|&(s, e)| s..e).collect();
        v.sort_unstable();
        v
    }

    #[test]
    fn spans_are_distinct_and_complete() {
        // 1 and 2 cells: the stencil must not visit a cell twice
        assert_eq!(cells(&axis(1, true), 0, 1), vec![0]);
        assert_eq!(cells(&axis(2, true), 0, 1), vec![0, 1]);
        assert_eq!(cells(&axis(2, true), 1, 1), vec![0, 1]);
        assert_eq!(cells(&axis(3, true), 0, 1), vec![0, 1, 2]);
        assert_eq!(cells(&axis(5, true), 0, 1), vec![0, 1, 4]);
        assert_eq!(cells(&axis(5, true), 4, 1), vec![0, 3, 4]);
        assert_eq!(cells(&axis(5, true), 2, 7), vec![0, 1, 2, 3, 4]);
        assert_eq!(cells(&axis(5, false), 0, 1), vec![0, 1]);
        assert_eq!(cells(&axis(5, false), 4, 2), vec![2, 3, 4]);
        // representative offsets cover every residue once
        for n in 1..9 {
            let (lo, hi) = axis(n, true).rep_range();
            assert_eq!((hi - lo + 1) as usize, n);
        }
    }

    #[test]
    fn hashed_axis_maps_far_layers_modulo() {
        let a = Axis { n: 4, w: 1.0, origin: -0.5, period: None, cyclic: true };
        assert_eq!(a.cell(0.0), 0);
        assert_eq!(a.cell(4.0), 0); // layer 4 → 0
        assert_eq!(a.cell(5.6), 2); // layer 6 → 2
        assert_eq!(a.cell(1e300), a.cell(1e300)); // no panic, deterministic
    }

    #[test]
    fn reach_is_one_for_radius_up_to_cell() {
        let a = Axis { n: 10, w: 1.0 + 1e-9, origin: 0.0, period: Some(10.0), cyclic: true };
        assert_eq!(a.reach(1.0), 1);
        assert_eq!(a.reach(0.0), 1);
        assert_eq!(a.reach(1.5), 2);
        assert_eq!(a.reach(1e300), 10);
    }
}
