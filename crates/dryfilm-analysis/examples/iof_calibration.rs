//! Calibration of the IOF tolerance ε: IOF (Voronoi and Delaunay readings) of
//! uniformly random points and of triangular lattices with Gaussian positional
//! noise (σ = noise × spacing, per coordinate), for several ε. Each entry is
//! the mean over 4 seeds of N = 10⁴ points.
//!
//! Run: `cargo run -p dryfilm-analysis --release --example iof_calibration`

use dryfilm_analysis::patterns::triangular_lattice;
use dryfilm_analysis::{
    coordination_histogram, delaunay_iof, iof, psi6, voronoi_entropy, Psi6Weighting, Tessellation, Vec2,
};
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;

const EPS_V: [f64; 5] = [0.1, 0.15, 0.2, 0.25, 0.3];
const EPS_D: [f64; 6] = [0.05, 0.07, 0.08, 0.09, 0.1, 0.15];
const SEEDS: [u64; 4] = [1, 2, 3, 4];

/// Mean metrics over the seeds.
struct Row {
    name: String,
    iof: Vec<f64>,
    diof: Vec<f64>,
    psi6_mean: f64,
    entropy: f64,
}

fn measure(name: String, make: impl Fn(u64) -> (Vec<Vec2>, f64, f64)) -> Row {
    let k = SEEDS.len() as f64;
    let mut row = Row { name, iof: vec![0.0; EPS_V.len()], diof: vec![0.0; EPS_D.len()], psi6_mean: 0.0, entropy: 0.0 };
    for &s in &SEEDS {
        let (pts, lx, ly) = make(s);
        let t = Tessellation::new(&pts, lx, ly).unwrap();
        for (x, &e) in row.iof.iter_mut().zip(&EPS_V) {
            *x += iof(&t, e).unwrap() / k;
        }
        for (x, &e) in row.diof.iter_mut().zip(&EPS_D) {
            *x += delaunay_iof(&t, e).unwrap() / k;
        }
        row.psi6_mean += psi6(&t, Psi6Weighting::Uniform).mean_abs / k;
        row.entropy += voronoi_entropy(&t) / k;
    }
    row
}

fn uniform(n: usize, seed: u64) -> (Vec<Vec2>, f64, f64) {
    let l = (n as f64).sqrt();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    ((0..n).map(|_| Vec2::new(rng.gen::<f64>() * l, rng.gen::<f64>() * l)).collect(), l, l)
}

fn noisy_lattice(noise: f64, seed: u64) -> (Vec<Vec2>, f64, f64) {
    let lat = triangular_lattice(100, 100, 1.0).unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(100 + seed);
    let pts = if noise > 0.0 {
        let g = Normal::new(0.0, noise).unwrap();
        lat.points.iter().map(|p| *p + Vec2::new(g.sample(&mut rng), g.sample(&mut rng))).collect()
    } else {
        lat.points
    };
    (pts, lat.lx, lat.ly)
}

fn main() {
    let mut rows = vec![measure("random".into(), |s| uniform(10_000, s))];
    for noise in [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.07, 0.10, 0.15] {
        rows.push(measure(format!("triangular + {:.0} %", noise * 100.0), move |s| noisy_lattice(noise, s)));
    }
    print!("| pattern |");
    for e in EPS_V {
        print!(" IOF ε={e} |");
    }
    for e in EPS_D {
        print!(" Delaunay ε={e} |");
    }
    println!(" ⟨|ψ6|⟩ | S |");
    for r in rows {
        print!("| {} |", r.name);
        for x in r.iof.iter().chain(&r.diof) {
            print!(" {x:.4} |");
        }
        println!(" {:.3} | {:.3} |", r.psi6_mean, r.entropy);
    }
    // Poisson–Voronoi side distribution from 10 × 10⁵ uniform points
    let mut h = [0usize; 20];
    let mut total = 0;
    for s in 0..10 {
        let (pts, l, _) = uniform(100_000, 1000 + s);
        let t = Tessellation::new(&pts, l, l).unwrap();
        for (n, c) in coordination_histogram(&t).into_iter().enumerate() {
            h[n] += c;
            total += c;
        }
    }
    let s: f64 = h.iter().filter(|&&c| c > 0).map(|&c| c as f64 / total as f64).map(|p| -p * p.ln()).sum();
    print!("P_n (10^6 cells):");
    for (n, &c) in h.iter().enumerate().filter(|(_, &c)| c > 0) {
        print!(" P{n}={:.4}", c as f64 / total as f64);
    }
    println!("\nentropy {s:.4}");
}
