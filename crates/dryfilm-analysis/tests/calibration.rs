//! The default IOF tolerances meet their specification (random < 0.05,
//! triangular lattice with 3 % Gaussian noise per coordinate > 0.9) and IOF
//! falls monotonically with noise. Fixed seeds; N = 10⁴ per case, so the
//! binomial standard error of an IOF is ≤ 0.005 — the margins below are many σ.

mod common;
use common::*;
use dryfilm_analysis::*;

#[test]
fn default_eps_separates_random_from_noisy_lattice() {
    for seed in [11, 12] {
        let l = 100.0;
        let t = Tessellation::new(&uniform(10_000, l, l, seed), l, l).unwrap();
        let (v, d) = (iof(&t, DEFAULT_IOF_EPS).unwrap(), delaunay_iof(&t, DEFAULT_DELAUNAY_IOF_EPS).unwrap());
        // measured 0.009 and 0.032 (4-seed means)
        assert!(v < 0.05 && d < 0.05, "random: IOF {v}, Delaunay IOF {d}");
        assert!(v > 0.0, "random points still make the odd regular cell: {v}");

        let (p, lx, ly) = noisy_triangular(100, 100, 1.0, 0.03, seed);
        let t = Tessellation::new(&p, lx, ly).unwrap();
        let (v, d) = (iof(&t, DEFAULT_IOF_EPS).unwrap(), delaunay_iof(&t, DEFAULT_DELAUNAY_IOF_EPS).unwrap());
        // measured 0.989 and 0.980
        assert!(v > 0.9 && d > 0.9, "3 % noise: IOF {v}, Delaunay IOF {d}");
    }
}

#[test]
fn iof_decreases_with_noise() {
    let mut last = (1.0f64, 1.0f64);
    for noise in [0.0, 0.02, 0.04, 0.06, 0.1, 0.2] {
        let (p, lx, ly) = noisy_triangular(100, 100, 1.0, noise, 5);
        let t = Tessellation::new(&p, lx, ly).unwrap();
        let v = iof(&t, DEFAULT_IOF_EPS).unwrap();
        let d = delaunay_iof(&t, DEFAULT_DELAUNAY_IOF_EPS).unwrap();
        assert!(v <= last.0 && d <= last.1, "noise {noise}: {v} {d} after {last:?}");
        last = (v, d);
    }
    assert!(last.0 < 0.05, "20 % noise is nearly random for the Voronoi IOF: {}", last.0);
}

#[test]
fn iof_is_monotone_in_eps() {
    let (p, lx, ly) = noisy_triangular(40, 40, 1.0, 0.05, 9);
    let t = Tessellation::new(&p, lx, ly).unwrap();
    let mut prev = 0.0;
    for k in 0..=20 {
        let v = iof(&t, 0.05 * k as f64).unwrap();
        assert!(v >= prev);
        prev = v;
    }
    assert_eq!(prev, 1.0);
    assert_eq!(iof(&t, 0.0).unwrap(), 0.0);
}
