//! Criterion benches of the analysis: 1e5 random points (layers + periodic
//! Voronoi + every metric, g(r) included) and a paper-sized layer (841 points
//! in 1.35 µm × 1.35 µm).
//!
//! Run: `cargo bench -p dryfilm-analysis --bench analysis -- --quick`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use dryfilm_analysis::{analyze, AnalysisOptions, RdfOptions, Tessellation, Vec2};
use dryfilm_core::{Domain, Vec3};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

const R: f64 = 25e-9;

fn film(n: usize, l: f64, seed: u64) -> (Vec<Vec3>, Vec<f64>, Domain) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let pos = (0..n).map(|_| Vec3::new(rng.gen::<f64>() * l, rng.gen::<f64>() * l, R)).collect();
    (pos, vec![R; n], Domain::film(l, l).unwrap())
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("analysis");
    g.sample_size(10);
    let opts = AnalysisOptions { rdf: Some(RdfOptions { r_max: 10.0 * R, bins: 100 }), ..AnalysisOptions::default() };
    // 1e5 points at the paper's areal density (841 per 1.35 µm square)
    let n = 100_000;
    let l = 1.35e-6 * (n as f64 / 841.0).sqrt();
    let (pos, radii, d) = film(n, l, 1);
    g.bench_function("analyze_1e5_random", |b| b.iter(|| analyze(black_box(&pos), &radii, &d, &opts).unwrap()));
    let pts: Vec<Vec2> = pos.iter().map(|p| p.truncate()).collect();
    g.bench_function("tessellate_1e5_random", |b| b.iter(|| Tessellation::new(black_box(&pts), l, l).unwrap()));
    // paper-sized layer
    let (pos, radii, d) = film(841, 1.35e-6, 2);
    g.bench_function("analyze_841_paper_layer", |b| b.iter(|| analyze(black_box(&pos), &radii, &d, &opts).unwrap()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
