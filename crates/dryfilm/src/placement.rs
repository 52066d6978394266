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
    pub fn monodisperse(n: usize, radius: f64, thickness: f64) -> Self {
        Self { radii: vec![radius; n], thickness, clearance: 0.0, sweeps: 500, seed: 0 }
    }
    /// Sets the seed.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// Sets the number of Monte Carlo sweeps.
    pub fn sweeps(mut self, sweeps: usize) -> Self {
        self.sweeps = sweeps;
        self
    }
    /// Sets the clearance \[m\].
    pub fn clearance(mut self, clearance: f64) -> Self {
        self.clearance = clearance;
        self
    }

    /// Volume fraction N·V_sphere / (Lx Ly h0) of this request in `domain` \[-\].
    pub fn volume_fraction(&self, domain: &Domain) -> f64 {
        self.radii.iter().map(|&r| dryfilm_core::units::sphere_volume(r)).sum::<f64>()
            / (domain.area() * self.thickness)
    }

    /// Centres of the placed spheres \[m\], in the order of `radii`.
    pub fn positions(&self, domain: &Domain) -> Result<Vec<Vec3>> {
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
        let phi = self.volume_fraction(domain);
        let sites = densest_lattice(domain, s, z_lo, z_hi);
        if sites.len() < n {
            return Err(Error::Packing {
                requested: n,
                reason: format!(
                    "volume fraction {phi:.4} is beyond what the placement lattices hold ({} spheres, φ ≈ {:.4})",
                    sites.len(),
                    phi * sites.len() as f64 / n as f64
                ),
            });
        }
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.seed);
        // Partial Fisher–Yates: a uniformly random subset of n sites.
        let mut sites = sites;
        for k in 0..n {
            let j = rng.gen_range(k..sites.len());
            sites.swap(k, j);
        }
        sites.truncate(n);
        let mut mc = HardSphereMc::new(domain, &self.radii, sites, self.clearance, self.thickness, s);
        mc.run(&mut rng, self.sweeps);
        Ok(mc.pos)
    }

    /// Places the spheres as solid spheres of `material`, species 0, at rest.
    pub fn place(&self, domain: &Domain, material: &Material) -> Result<Particles> {
        let pos = self.positions(domain)?;
        let mut p = Particles::with_capacity(pos.len());
        for (x, &r) in pos.iter().zip(&self.radii) {
            p.push_sphere(*x, r, material, 0)?;
        }
        Ok(p)
    }
}

/// Sites of the densest of the candidate lattices with nearest-neighbour
/// distance ≥ `s` that fit `z ∈ [z_lo, z_hi]`, periodic in x and y.
fn densest_lattice(domain: &Domain, s: f64, z_lo: f64, z_hi: f64) -> Vec<Vec3> {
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
    let layer = |shift: (f64, f64), z: f64| -> Vec<Vec3> {
        let mut v = Vec::with_capacity(nx * ny);
        for iy in 0..ny {
            let off = if hex && iy % 2 == 1 { 0.5 * ax } else { 0.0 };
            for ix in 0..nx {
                let x = (ix as f64 * ax + off + shift.0).rem_euclid(lx);
                let y = (iy as f64 * ay + shift.1).rem_euclid(ly);
                v.push(Vec3::new(x, y, z));
            }
        }
        v
    };
    let build = |dz: f64, staggered: bool| -> Vec<Vec3> {
        let nz = if dz > 0.0 { ((z_hi - z_lo) / dz).floor() as usize + 1 } else { 1 };
        let mut v = Vec::new();
        for iz in 0..nz {
            let shift = if staggered && iz % 2 == 1 { (0.5 * ax, ay / 3.0) } else { (0.0, 0.0) };
            v.extend(layer(shift, z_lo + iz as f64 * dz));
        }
        v
    };
    // Candidate 1: layers stacked directly above each other, dz = s.
    let mut best = build(s, false);
    // Candidate 2: alternate layers shifted towards the hollow sites, dz as small as allowed.
    if hex {
        let a = layer((0.0, 0.0), 0.0);
        let b = layer((0.5 * ax, ay / 3.0), 0.0);
        let mut dmin2 = f64::INFINITY;
        for p in &a[..a.len().min(4 * nx)] {
            for q in &b {
                let d = domain.min_image(*q - *p);
                dmin2 = dmin2.min(d.x * d.x + d.y * d.y);
            }
        }
        let dz = (s * s - dmin2).max(0.0).sqrt() * (1.0 + 1e-9);
        if dz < s {
            let c = build(dz, true);
            if c.len() > best.len() {
                best = c;
            }
        }
    }
    best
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
    cells: Vec<Vec<usize>>,
}

impl<'a> HardSphereMc<'a> {
    fn new(domain: &'a Domain, radii: &'a [f64], pos: Vec<Vec3>, clearance: f64, thickness: f64, s: f64) -> Self {
        let ncx = ((domain.lx() / s).floor() as usize).max(1);
        let ncy = ((domain.ly() / s).floor() as usize).max(1);
        let ncz = ((thickness / s).floor() as usize).max(1);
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
        for i in 0..mc.pos.len() {
            let c = mc.cell_of(mc.pos[i]);
            mc.cells[c].push(i);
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
        let span = |c: usize, n: usize| -> Vec<usize> {
            let mut v: Vec<usize> = (-1i64..=1).map(|o| (c as i64 + o).rem_euclid(n as i64) as usize).collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let zs: Vec<usize> = (cz.saturating_sub(1)..=(cz + 1).min(self.ncz - 1)).collect();
        for &z in &zs {
            for &y in &span(cy, self.ncy) {
                for &x in &span(cx, self.ncx) {
                    for &j in &self.cells[(z * self.ncy + y) * self.ncx + x] {
                        if j != i {
                            let d = self.domain.min_image(self.pos[j] - p);
                            let lim = r + self.radii[j] + self.clearance;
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

    fn run(&mut self, rng: &mut Xoshiro256PlusPlus, sweeps: usize) {
        let n = self.pos.len();
        let mut step = 0.1 * self.cell;
        for _ in 0..sweeps {
            let mut accepted = 0usize;
            for _ in 0..n {
                let i = rng.gen_range(0..n);
                let delta =
                    Vec3::new(rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0), rng.gen_range(-1.0..1.0)) * step;
                let trial = self.domain.wrap(self.pos[i] + delta);
                if self.fits(i, trial) {
                    let (old, new) = (self.cell_of(self.pos[i]), self.cell_of(trial));
                    if old != new {
                        self.cells[old].retain(|&k| k != i);
                        self.cells[new].push(i);
                    }
                    self.pos[i] = trial;
                    accepted += 1;
                }
            }
            // Keep the acceptance ratio near one half (step bounded by the cell size).
            let ratio = accepted as f64 / n as f64;
            step = (step * if ratio > 0.5 { 1.1 } else { 0.9 }).clamp(1e-6 * self.cell, 0.5 * self.cell);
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
