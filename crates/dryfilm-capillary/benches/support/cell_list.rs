//! A minimal horizontal cell list implementing [`NeighbourQuery`], for the
//! benchmark (the grid crate's `GridQuery` replaces it in simulations).
//!
//! Cells tile the periodic x–y base; ring k is the set of cells at
//! Chebyshev cell distance k from the sphere's cell, each periodic cell
//! taken once (under its offset of smallest magnitude).
#![allow(dead_code)]

use dryfilm_core::{Domain, NeighbourQuery, Particles, Vec3};

/// Cells in CSR form.
#[derive(Debug, Clone)]
pub struct CellList {
    nx: usize,
    ny: usize,
    width: f64,
    start: Vec<usize>,
    items: Vec<usize>,
    cell_of: Vec<(usize, usize)>,
}

impl CellList {
    /// Cells at least `min_cell` [m] wide (at least one per axis).
    pub fn new(p: &Particles, d: &Domain, min_cell: f64) -> Self {
        let nx = ((d.lx() / min_cell).floor() as usize).max(1);
        let ny = ((d.ly() / min_cell).floor() as usize).max(1);
        let (wx, wy) = (d.lx() / nx as f64, d.ly() / ny as f64);
        let cell_of: Vec<(usize, usize)> = p
            .pos()
            .iter()
            .map(|x| {
                let w = d.wrap(*x);
                (((w.x / wx) as usize).min(nx - 1), ((w.y / wy) as usize).min(ny - 1))
            })
            .collect();
        let mut count = vec![0usize; nx * ny + 1];
        for &(cx, cy) in &cell_of {
            count[cy * nx + cx + 1] += 1;
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0usize; p.len()];
        for (i, &(cx, cy)) in cell_of.iter().enumerate() {
            let c = cy * nx + cx;
            items[fill[c]] = i;
            fill[c] += 1;
        }
        Self { nx, ny, width: wx.min(wy), start, items, cell_of }
    }

    /// The query over `p` (the particles the list was built from).
    pub fn query<'a>(&'a self, p: &'a Particles, d: &'a Domain) -> CellQuery<'a> {
        CellQuery { list: self, pos: p.pos(), domain: d }
    }
}

/// [`NeighbourQuery`] over a [`CellList`].
#[derive(Debug, Clone, Copy)]
pub struct CellQuery<'a> {
    list: &'a CellList,
    pos: &'a [Vec3],
    domain: &'a Domain,
}

/// Offsets o of an axis with n cells: each periodic cell once, o in [−⌊(n−1)/2⌋, ⌊n/2⌋].
fn offset_range(n: usize) -> (isize, isize) {
    (-(((n - 1) / 2) as isize), (n / 2) as isize)
}

impl CellQuery<'_> {
    /// Minimum image for wrapped positions (|d| < L per axis): bitwise the
    /// same as `Domain::min_image` away from exact half-box ties.
    #[inline]
    fn min_image(&self, mut d: Vec3) -> Vec3 {
        let (lx, ly) = (self.domain.lx(), self.domain.ly());
        if d.x >= 0.5 * lx {
            d.x -= lx;
        } else if d.x <= -0.5 * lx {
            d.x += lx;
        }
        if d.y >= 0.5 * ly {
            d.y -= ly;
        } else if d.y <= -0.5 * ly {
            d.y += ly;
        }
        d
    }

    fn visit_cell<F: FnMut(usize, Vec3)>(&self, i: usize, cx: isize, cy: isize, f: &mut F) {
        let l = self.list;
        let x = cx.rem_euclid(l.nx as isize) as usize;
        let y = cy.rem_euclid(l.ny as isize) as usize;
        let c = y * l.nx + x;
        for &j in &l.items[l.start[c]..l.start[c + 1]] {
            if j != i {
                f(j, self.min_image(self.pos[j] - self.pos[i]));
            }
        }
    }
}

impl NeighbourQuery for CellQuery<'_> {
    fn for_each_within<F: FnMut(usize, Vec3)>(&self, i: usize, radius: f64, mut f: F) {
        let reach = (radius / self.list.width).ceil() as usize;
        for ring in 0..=reach {
            if !self.for_each_in_ring(i, ring, |j, d| {
                if d.length() <= radius {
                    f(j, d)
                }
            }) {
                break;
            }
        }
    }

    fn for_each_in_ring<F: FnMut(usize, Vec3)>(&self, i: usize, ring: usize, mut f: F) -> bool {
        let l = self.list;
        let (xlo, xhi) = offset_range(l.nx);
        let (ylo, yhi) = offset_range(l.ny);
        let k = ring as isize;
        if k > xhi.max(yhi) {
            return false;
        }
        let (cx, cy) = (l.cell_of[i].0 as isize, l.cell_of[i].1 as isize);
        if k == 0 {
            self.visit_cell(i, cx, cy, &mut f);
            return true;
        }
        // rows oy = ±k (full width), then columns ox = ±k (|oy| < k)
        for oy in [-k, k] {
            if oy >= ylo && oy <= yhi {
                for ox in xlo.max(-k)..=xhi.min(k) {
                    self.visit_cell(i, cx + ox, cy + oy, &mut f);
                }
            }
        }
        for ox in [-k, k] {
            if ox >= xlo && ox <= xhi {
                for oy in ylo.max(-k + 1)..=yhi.min(k - 1) {
                    self.visit_cell(i, cx + ox, cy + oy, &mut f);
                }
            }
        }
        true
    }

    fn ring_width(&self) -> f64 {
        self.list.width
    }
}

/// A jittered hexagonal monolayer on the substrate: `nx` × `ny` (ny even)
/// spheres of radius `r` at spacing `spacing`, each displaced by up to
/// ±`jitter` in x and y (deterministic). Returns particles and the box.
pub fn jittered_hex(nx: usize, ny: usize, r: f64, spacing: f64, jitter: f64, seed: u64) -> (Particles, Domain) {
    let mut s = seed;
    let mut next = move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let row = 0.5 * 3f64.sqrt() * spacing;
    let d = Domain::film(nx as f64 * spacing, ny as f64 * row).unwrap();
    let mut p = Particles::with_capacity(nx * ny);
    let m = dryfilm_core::Material::silica();
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (j % 2) as f64) * spacing + jitter * (2.0 * next() - 1.0);
            let y = j as f64 * row + jitter * (2.0 * next() - 1.0);
            p.push_sphere(d.wrap(Vec3::new(x, y, r)), r, &m, 0).unwrap();
        }
    }
    (p, d)
}

/// Keeps each sphere of `p` with probability `keep` (deterministic).
pub fn thinned(p: &Particles, keep: f64, seed: u64) -> Particles {
    let mut s = seed;
    let mut out = Particles::with_capacity(p.len());
    let m = dryfilm_core::Material::silica();
    for (x, &r) in p.pos().iter().zip(p.radius()) {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        if (((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64) < keep {
            out.push_sphere(*x, r, &m, 0).unwrap();
        }
    }
    out
}

/// `n` non-overlapping spheres of radius `r` resting on the substrate
/// (z = r) at random horizontal positions in an `l` × `l` periodic box
/// (random sequential addition, deterministic; centre distances ≥ 2r).
/// Panics if they cannot be placed in 10⁶ tries (benchmark input only).
pub fn random_monolayer(n: usize, l: f64, r: f64, seed: u64) -> (Particles, Domain) {
    let mut s = seed;
    let mut next = move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let d = Domain::film(l, l).unwrap();
    let mut pos: Vec<Vec3> = Vec::with_capacity(n);
    let mut tries = 0;
    while pos.len() < n {
        tries += 1;
        assert!(tries < 1_000_000, "could not place {n} spheres");
        let x = Vec3::new(next() * l, next() * l, r);
        if pos.iter().all(|q| d.min_image(*q - x).truncate().length() >= 2.0 * r) {
            pos.push(x);
        }
    }
    let mut p = Particles::with_capacity(n);
    let m = dryfilm_core::Material::silica();
    for x in pos {
        p.push_sphere(x, r, &m, 0).unwrap();
    }
    (p, d)
}
