//! Shared helpers of the integration tests.
#![allow(dead_code)]

use dryfilm_analysis::patterns::triangular_lattice;
use dryfilm_analysis::Vec2;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;

/// `n` uniform points in `[0, lx) × [0, ly)`.
pub fn uniform(n: usize, lx: f64, ly: f64, seed: u64) -> Vec<Vec2> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n).map(|_| Vec2::new(rng.gen::<f64>() * lx, rng.gen::<f64>() * ly)).collect()
}

/// Triangular lattice `nx × ny` of spacing `a` with Gaussian noise σ = `noise·a` per coordinate.
pub fn noisy_triangular(nx: usize, ny: usize, a: f64, noise: f64, seed: u64) -> (Vec<Vec2>, f64, f64) {
    let lat = triangular_lattice(nx, ny, a).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let g = Normal::new(0.0, noise * a).unwrap();
    let pts = lat.points.iter().map(|p| *p + Vec2::new(g.sample(&mut rng), g.sample(&mut rng))).collect();
    (pts, lat.lx, lat.ly)
}

/// Poisson–Voronoi cell-side probabilities P_3 … P_13, 4 significant digits
/// (Hinde & Miles 1980, Brakke 1986/2005, Calka 2003 — all agree at this precision).
pub const POISSON_VORONOI_PN: [(usize, f64); 11] = [
    (3, 0.0113),
    (4, 0.1068),
    (5, 0.2591),
    (6, 0.2947),
    (7, 0.1988),
    (8, 0.0902),
    (9, 0.0296),
    (10, 0.0074),
    (11, 0.0015),
    (12, 0.000_24),
    (13, 0.000_03),
];

/// −Σ P_n ln P_n of [`POISSON_VORONOI_PN`] (≈ 1.690).
pub fn poisson_voronoi_entropy() -> f64 {
    POISSON_VORONOI_PN.iter().map(|&(_, p)| -p * f64::ln(p)).sum()
}
