//! Random, non-overlapping initial placement of spheres inside the film.
//!
//! Random sequential addition jams near φ ≈ 0.38 in the paper's slab, short
//! of the φ = 0.40 the bilayer scene needs. We therefore start from the
//! densest of a few periodic lattices that fit the slab, fill a random subset
//! of its sites (seeded), and randomise with hard-sphere Monte Carlo sweeps
//! (single-sphere trial moves, rejected on overlap or on leaving the slab).
//! The result is reproducible from the seed. A request that the lattices
//! cannot hold is an [`Error::Packing`] (with the largest count they hold).

use dryfilm_core::error::{check_non_negative, check_positive};
use dryfilm_core::{Domain, Error, Material, Particles, Result, Vec3};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::collections::HashMap;

/// Recipe for a random packing of spheres in the slab `r ≤ z ≤ h0 − r`.
///
/// Lengths in metres. Radii may differ per sphere (polydisperse); the
/// lattice spacing uses the largest radius.
#[derive(Debug, Clone, PartialEq)]
pub struct FilmPacking {
    /// Radii of the spheres to place \[m\] (one entry per sphere).
    pub radii: Vec<f64>,
    /// Film thickness h0 \[m\]: centres lie in `[r, h0 − r]`.
    pub thickness: f64,
    /// Smallest allowed surface gap between spheres and to the slab faces \[m\].
    pub clearance: f64,
    /// Hard-sphere Monte Carlo sweeps (trial moves per sphere).
    pub sweeps: usize,
    /// Seed of the placement's random stream.
    pub seed: u64,
}

impl FilmPacking {
    /// `n` equal spheres of radius `radius` \[m\] in a film of thickness `thickness` \[m\];
    /// defaults: no clearance, 500 sweeps, seed 0.
    #[must_use]
    pub fn monodisperse(n: usize, radius: f64, thickness: f64) -> Self {
        Self { radii: vec![radius; n], thickness, clearance: 0.0, sweeps: 500, seed: 0 }
    }
    /// Sets the seed.
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets the number of Monte Carlo sweeps.
    #[must_use]
    pub fn sweeps(mut self, sweeps: usize) -> Self {
        self.sweeps = sweeps;
        self
    }
    /// Sets the clearance \[m\].
    #[must_use]
    pub fn clearance(mut self, clearance: f64) -> Self {
        self.clearance = clearance;
        self
    }

    /// Volume fraction N·V_sphere / (Lx Ly h0) of this request in `domain` \[-\].
    #[must_use]
    pub fn volume_fraction(&self, domain: &Domain) -> f64 {
        self.radii.iter().map(|&r| dryfilm_core::units::sphere_volume(r)).sum::<f64>()
            / (domain.area() * self.thickness)
    }

    /// Centres of the placed spheres \[m\], in the order of `radii`.
    pub fn positions(&self, domain: &Domain) -> Result<Vec<Vec3>> {
        self.positions_with_progress(domain, |_, _| {})
    }

    /// As [`positions`](Self::positions) (the same centres), calling
    /// `progress(done, sweeps)` after each Monte Carlo sweep: a placement
    /// of 10⁵–10⁶ spheres takes minutes (docs/performance.md, "The
    /// placement").
    pub fn positions_with_progress(
        &self,
        domain: &Domain,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Vec<Vec3>> {
        check_positive("film thickness [m]", self.thickness)?;
        check_non_negative("clearance [m]", self.clearance)?;
        for &r in &self.radii {
            check_positive("radius [m]", r)?;
        }
        let n = self.radii.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let r_max = self.radii.iter().copied().fold(0.0, f64::max);
        // Spacing leaves a relative margin so that round-off never creates an overlap.
        let s = (2.0 * r_max + self.clearance) * (1.0 + 1e-9);
        let z_lo = r_max + self.clearance;
        let z_hi = self.thickness - r_max - self.clearance;
        if z_hi < z_lo {
            return Err(Error::Packing {
                requested: n,
                reason: format!(
                    "film thickness {:e} m is below one sphere diameter plus clearance ({:e} m)",
                    self.thickness,
                    2.0 * (r_max + self.clearance)
                ),
            });
        }
        if s > 0.5 * domain.lx().min(domain.ly()) {
            return Err(Error::Packing {
                requested: n,
                reason: "the box is narrower than two sphere diameters".into(),
            });
        }
        let per_row = (domain.lx() / s).max(domain.ly() / s).max((z_hi - z_lo) / s);
        if per_row > 1e8 {
            return Err(Error::Packing {
                requested: n,
                reason: format!(
                    "the box ({:e} x {:e} m) or the film ({:e} m) spans more than 1e8 sphere diameters",
                    domain.lx(),
                    domain.ly(),
                    self.thickness
                ),
            });
        }
        let phi = self.volume_fraction(domain);
        let lattice = densest_lattice(domain, s, z_lo, z_hi);
        let m = lattice.len();
        if m < n as u128 {
            return Err(Error::Packing {
                requested: n,
                reason: format!(
                    "volume fraction {phi:.4} is beyond what the placement lattices hold ({m} spheres, φ ≈ {:.4})",
                    phi * m as f64 / n as f64
                ),
            });
        }
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
        // Partial Fisher–Yates over the lattice's site indices: a uniformly
        // random subset of n sites. The sites are never all listed (a large
        // box holds far more than are filled); a map keeps the swapped
        // entries, so the subset is the one the listed array would give.
        let m = usize::try_from(m).unwrap_or(usize::MAX); // ≥ n; at most 1e24 sites (per_row ≤ 1e8)
        let mut swapped: HashMap<usize, usize> = HashMap::with_capacity(2 * n);
        let at = |map: &HashMap<usize, usize>, k: usize| map.get(&k).copied().unwrap_or(k);
        for k in 0..n {
            let j = rng.gen_range(k..m);
            let (vk, vj) = (at(&swapped, k), at(&swapped, j));
            swapped.insert(k, vj);
            swapped.insert(j, vk);
        }
        let sites: Vec<Vec3> = (0..n).map(|k| lattice.site(at(&swapped, k))).collect();
        let mut mc = HardSphereMc::new(domain, &self.radii, sites, self.clearance, self.thickness, s);
        mc.run(&mut rng, self.sweeps, &mut progress);
        Ok(mc.pos)
    }

    /// Places the spheres as solid spheres of `material`, species 0, at rest.
    pub fn place(&self, domain: &Domain, material: &Material) -> Result<Particles> {
        self.place_with_progress(domain, material, |_, _| {})
    }

    /// As [`place`](Self::place), calling `progress(done, sweeps)` after
    /// each Monte Carlo sweep ([`positions_with_progress`](Self::positions_with_progress)).
    pub fn place_with_progress(
        &self,
        domain: &Domain,
        material: &Material,
        progress: impl FnMut(usize, usize),
    ) -> Result<Particles> {
        let pos = self.positions_with_progress(domain, progress)?;
        let mut p = Particles::with_capacity(pos.len());
        for (x, &r) in pos.iter().zip(&self.radii) {
            p.push_sphere(*x, r, material, 0)?;
        }
        Ok(p)
    }
}

/// A stack of periodic layers of sites, listed layer by layer (z), row by
/// row (y), site by site (x); sites are computed from their index, so a
/// lattice of 10¹² sites costs nothing until one is asked for.
#[derive(Debug, Clone, Copy)]
struct Lattice {
    lx: f64,
    ly: f64,
    nx: usize,
    ny: usize,
    ax: f64,
    ay: f64,
    hex: bool,
    nz: usize,
    z_lo: f64,
    dz: f64,
    staggered: bool,
}

impl Lattice {
    /// Number of sites (u128: a huge box times a tall film may exceed usize).
    fn len(&self) -> u128 {
        self.nz as u128 * self.nx as u128 * self.ny as u128
    }

    /// Site `k` of layer `iz` with in-layer shift, as `layer()` used to list them.
    fn layer_site(&self, shift: (f64, f64), z: f64, iy: usize, ix: usize) -> Vec3 {
        let off = if self.hex && iy % 2 == 1 { 0.5 * self.ax } else { 0.0 };
        let x = (ix as f64 * self.ax + off + shift.0).rem_euclid(self.lx);
        let y = (iy as f64 * self.ay + shift.1).rem_euclid(self.ly);
        Vec3::new(x, y, z)
    }

    fn shift(&self, iz: usize) -> (f64, f64) {
        if self.staggered && iz % 2 == 1 {
            (0.5 * self.ax, self.ay / 3.0)
        } else {
            (0.0, 0.0)
        }
    }

    /// Site number `k` (< `len()`).
    fn site(&self, k: usize) -> Vec3 {
        let per_layer = self.nx * self.ny;
        let (iz, rest) = (k / per_layer, k % per_layer);
        let (iy, ix) = (rest / self.nx, rest % self.nx);
        self.layer_site(self.shift(iz), self.z_lo + iz as f64 * self.dz, iy, ix)
    }
}

/// The densest of the candidate lattices with nearest-neighbour distance
/// ≥ `s` that fit `z ∈ [z_lo, z_hi]`, periodic in x and y.
fn densest_lattice(domain: &Domain, s: f64, z_lo: f64, z_hi: f64) -> Lattice {
    let (lx, ly) = (domain.lx(), domain.ly());
    let nx = (lx / s).floor().max(1.0) as usize;
    let ax = lx / nx as f64;
    // Rows offset by ax/2: row spacing must keep the diagonal neighbour at ≥ s.
    let ay_min = (s * s - 0.25 * ax * ax).max(0.0).sqrt();
    let mut ny = (ly / ay_min).floor() as usize;
    if ny % 2 == 1 {
        ny -= 1; // periodic offset rows need an even count
    }
    let hex = ny >= 2;
    let (ny, ay) =
        if hex { (ny, ly / ny as f64) } else { (((ly / s).floor() as usize).max(1), ly / ((ly / s).floor().max(1.0))) };
    let stack = |dz: f64, staggered: bool| -> Lattice {
        let nz = if dz > 0.0 { ((z_hi - z_lo) / dz).floor() as usize + 1 } else { 1 };
        Lattice { lx, ly, nx, ny, ax, ay, hex, nz, z_lo, dz, staggered }
    };
    // Candidate 1: layers stacked directly above each other, dz = s.
    let mut best = stack(s, false);
    // Candidate 2: alternate layers shifted towards the hollow sites, dz as small as allowed.
    if hex {
        // The smallest in-plane distance between a site of layer A (first
        // four rows) and one of the shifted layer B. The nearest B sites of
        // an A site lie within two rows and columns of it, so only those are
        // measured: the minimum is the same as over every pair of sites.
        let flat = stack(0.0, false);
        let mut dmin2 = f64::INFINITY;
        let rows_a = ny.min(4);
        for iy in 0..rows_a {
            for ix in 0..nx {
                let p = flat.layer_site((0.0, 0.0), 0.0, iy, ix);
                for dy in -2i64..=2 {
                    let qy = (iy as i64 + dy).rem_euclid(ny as i64) as usize;
                    for dx in -2i64..=2 {
                        let qx = (ix as i64 + dx).rem_euclid(nx as i64) as usize;
                        let q = flat.layer_site((0.5 * ax, ay / 3.0), 0.0, qy, qx);
                        let d = domain.min_image(q - p);
                        dmin2 = dmin2.min(d.x * d.x + d.y * d.y);
                    }
                }
            }
        }
        let dz = (s * s - dmin2).max(0.0).sqrt() * (1.0 + 1e-9);
        if dz < s {
            let c = stack(dz, true);
            if c.len() > best.len() {
                best = c;
            }
        }
    }
    best
}

/// The distinct periodic neighbours c − 1, c, c + 1 of cell `c` of `n`
/// (fewer than three when `n` < 3): the first `len` entries, on the stack.
#[inline]
fn span(c: usize, n: usize) -> ([usize; 3], usize) {
    match n {
        1 => ([0; 3], 1),
        2 => ([0, 1, 0], 2),
        _ => ([if c == 0 { n - 1 } else { c - 1 }, c, if c + 1 == n { 0 } else { c + 1 }], 3),
    }
}

/// Hard-sphere Monte Carlo in the periodic slab with a cell list.
struct HardSphereMc<'a> {
    domain: &'a Domain,
    radii: &'a [f64],
    pos: Vec<Vec3>,
    clearance: f64,
    thickness: f64,
    cell: f64,
    ncx: usize,
    ncy: usize,
    ncz: usize,
    /// The spheres of each cell, with copies of their centres and radii, so
    /// that an overlap test reads the cells' memory only: at 10⁵–10⁶
    /// spheres a test otherwise misses the cache on every neighbour's
    /// position.
    cells: Vec<Vec<Member>>,
}

/// A sphere in a cell of [`HardSphereMc`]: index, centre \[m\] and radius \[m\].
#[derive(Debug, Clone, Copy)]
struct Member {
    p: Vec3,
    r: f64,
    j: usize,
}

impl<'a> HardSphereMc<'a> {
    fn new(domain: &'a Domain, radii: &'a [f64], pos: Vec<Vec3>, clearance: f64, thickness: f64, s: f64) -> Self {
        let mut ncx = ((domain.lx() / s).floor() as usize).max(1);
        let mut ncy = ((domain.ly() / s).floor() as usize).max(1);
        let mut ncz = ((thickness / s).floor() as usize).max(1);
        // At most 8 cells per sphere (+1024): a large, dilute box gets wider
        // cells. Cells at least `s` wide find every overlap, so the moves
        // accepted (and the packing) are the same with any cell count.
        let cap = 8 * pos.len() + 1024;
        while (ncx as u128) * (ncy as u128) * (ncz as u128) > cap as u128 {
            let widest = if ncx >= ncy && ncx >= ncz {
                &mut ncx
            } else if ncy >= ncz {
                &mut ncy
            } else {
                &mut ncz
            };
            *widest = (*widest / 2).max(1);
        }
        let cell = s;
        let mut mc = Self {
            domain,
            radii,
            pos,
            clearance,
            thickness,
            cell,
            ncx,
            ncy,
            ncz,
            cells: vec![Vec::new(); ncx * ncy * ncz],
        };
        for (j, (&p, &r)) in mc.pos.iter().zip(mc.radii).enumerate() {
            let c = mc.cell_of(p);
            mc.cells[c].push(Member { p, r, j });
        }
        mc
    }

    fn coords(&self, p: Vec3) -> (usize, usize, usize) {
        let cx = ((p.x / self.domain.lx() * self.ncx as f64) as usize).min(self.ncx - 1);
        let cy = ((p.y / self.domain.ly() * self.ncy as f64) as usize).min(self.ncy - 1);
        let cz = ((p.z / self.thickness * self.ncz as f64).max(0.0) as usize).min(self.ncz - 1);
        (cx, cy, cz)
    }

    fn cell_of(&self, p: Vec3) -> usize {
        let (cx, cy, cz) = self.coords(p);
        (cz * self.ncy + cy) * self.ncx + cx
    }

    /// True when sphere `i` at `p` overlaps no other sphere and stays in the slab.
    fn fits(&self, i: usize, p: Vec3) -> bool {
        let r = self.radii[i];
        if p.z < r + self.clearance || p.z > self.thickness - r - self.clearance {
            return false;
        }
        let (cx, cy, cz) = self.coords(p);
        let (xs, nx) = span(cx, self.ncx);
        let (ys, ny) = span(cy, self.ncy);
        for z in cz.saturating_sub(1)..=(cz + 1).min(self.ncz - 1) {
            for &y in &ys[..ny] {
                let row = (z * self.ncy + y) * self.ncx;
                for &x in &xs[..nx] {
                    for m in &self.cells[row + x] {
                        if m.j != i {
                            let d = self.domain.min_image(m.p - p);
                            let lim = r + m.r + self.clearance;
                            if d.length_squared() < lim * lim {
                                return false;
                            }
                        }
                    }
                }
            }
        }
        true
    }

    fn run(&mut self, rng: &mut Xoshiro256PlusPlus, sweeps: usize, progress: &mut impl FnMut(usize, usize)) {
        let n = self.pos.len();
        let mut step = 0.1 * self.cell;
        for sweep in 0..sweeps {
            let mut accepted = 0usize;
            for _ in 0..n {
                let i = rng.gen_range(0..n);
                let delta =
                    Vec3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * step;
                let trial = self.domain.wrap(self.pos[i] + delta);
                if self.fits(i, trial) {
                    let (old, new) = (self.cell_of(self.pos[i]), self.cell_of(trial));
                    if old == new {
                        if let Some(m) = self.cells[old].iter_mut().find(|m| m.j == i) {
                            m.p = trial;
                        }
                    } else {
                        self.cells[old].retain(|m| m.j != i);
                        self.cells[new].push(Member { p: trial, r: self.radii[i], j: i });
                    }
                    self.pos[i] = trial;
                    accepted += 1;
                }
            }
            // Keep the acceptance ratio near one half (step bounded by the cell size).
            let ratio = accepted as f64 / n as f64;
            step = (step * if ratio > 0.5 { 1.1 } else { 0.9 }).clamp(1e-6 * self.cell, 0.5 * self.cell);
            progress(sweep + 1, sweeps);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dryfilm_core::units::{nm, um};

    fn min_gap(pos: &[Vec3], radii: &[f64], d: &Domain) -> f64 {
        let mut g = f64::INFINITY;
        for i in 0..pos.len() {
            for j in i + 1..pos.len() {
                g = g.min(d.min_image(pos[j] - pos[i]).length() - radii[i] - radii[j]);
            }
        }
        g
    }

    #[test]
    fn reaches_paper_bilayer_density_without_overlap() {
        let d = Domain::film(um(1.35), um(1.35)).unwrap();
        let pack = FilmPacking::monodisperse(1683, nm(25.0), nm(150.0)).seed(3).sweeps(100);
        assert!((pack.volume_fraction(&d) - 0.40).abs() < 0.01);
        let pos = pack.positions(&d).unwrap();
        assert_eq!(pos.len(), 1683);
        assert!(min_gap(&pos, &pack.radii, &d) >= 0.0);
        for p in &pos {
            assert!(p.z >= nm(25.0) && p.z <= nm(125.0));
            assert!(p.x >= 0.0 && p.x < d.lx() && p.y >= 0.0 && p.y < d.ly());
        }
        // Same seed, same packing; another seed, another one.
        assert_eq!(pos, pack.positions(&d).unwrap());
        assert_ne!(pos, pack.clone().seed(4).positions(&d).unwrap());
    }

    #[test]
    fn progress_is_reported_after_every_sweep() {
        let d = Domain::film(um(0.5), um(0.5)).unwrap();
        let pack = FilmPacking::monodisperse(60, nm(25.0), nm(150.0)).seed(5).sweeps(7);
        let mut calls = Vec::new();
        let pos = pack.positions_with_progress(&d, |done, of| calls.push((done, of))).unwrap();
        assert_eq!(calls, (1..=7).map(|k| (k, 7)).collect::<Vec<_>>());
        assert_eq!(pos.len(), 60);
    }

    #[test]
    fn span_lists_each_periodic_neighbour_cell_once() {
        // against the set {c − 1, c, c + 1} mod n, sorted and deduplicated
        for n in 1..7usize {
            for c in 0..n {
                let mut want: Vec<usize> = [n + c - 1, c, c + 1].iter().map(|k| k % n).collect();
                want.sort_unstable();
                want.dedup();
                let (cells, len) = span(c, n);
                let mut got = cells[..len].to_vec();
                got.sort_unstable();
                assert_eq!(got, want, "n = {n}, c = {c}");
            }
        }
    }

    #[test]
    fn impossible_requests_are_errors() {
        let d = Domain::film(um(1.35), um(1.35)).unwrap();
        let too_many = FilmPacking::monodisperse(4000, nm(25.0), nm(150.0));
        assert!(matches!(too_many.positions(&d), Err(Error::Packing { requested: 4000, .. })));
        let too_thin = FilmPacking::monodisperse(10, nm(25.0), nm(40.0));
        assert!(matches!(too_thin.positions(&d), Err(Error::Packing { .. })));
        let bad = FilmPacking::monodisperse(10, -1.0, nm(150.0));
        assert!(matches!(bad.positions(&d), Err(Error::InvalidParameter { .. })));
    }

    #[test]
    fn a_huge_dilute_box_is_placed_without_listing_its_lattice() {
        // A 1 mm box holds ~4e8 lattice sites per layer: the sites are never
        // listed and the Monte Carlo cells are capped, so this is quick and small.
        let d = Domain::film(um(1000.0), um(1000.0)).unwrap();
        let pack = FilmPacking::monodisperse(74, nm(25.0), nm(150.0)).seed(1).sweeps(20);
        let pos = pack.positions(&d).unwrap();
        assert_eq!(pos.len(), 74);
        assert!(min_gap(&pos, &pack.radii, &d) >= 0.0);
        // Absurd sizes are a packing error, not an endless loop or an abort.
        let absurd = Domain::film(1e3, 1e3).unwrap();
        assert!(matches!(pack.positions(&absurd), Err(Error::Packing { .. })));
    }

    #[test]
    fn polydisperse_with_clearance() {
        let d = Domain::film(um(0.5), um(0.5)).unwrap();
        let radii: Vec<f64> = (0..60).map(|k| nm(15.0 + (k % 4) as f64 * 5.0)).collect();
        let pack = FilmPacking { radii: radii.clone(), thickness: nm(120.0), clearance: nm(1.0), sweeps: 200, seed: 9 };
        let pos = pack.positions(&d).unwrap();
        assert!(min_gap(&pos, &radii, &d) >= nm(1.0) * (1.0 - 1e-9));
        for (p, r) in pos.iter().zip(&radii) {
            assert!(p.z >= r + nm(1.0) - 1e-18 && p.z <= nm(120.0) - r - nm(1.0) + 1e-18);
        }
    }
}
