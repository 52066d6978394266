//! Cost of the lateral capillary evaluation vs the number of protruding
//! spheres: a jittered hexagonal monolayer on the substrate under h = r
//! (every sphere protrudes, Q = r/2), with a simple cell list (linear) and
//! with the brute-force query (quadratic) for comparison; and the same
//! lattice with half of the sites empty (the horizon closes later).
//! Visibility-list reuse is off there (δ_β = 0: every evaluation searches).
//!
//! `sparse_monolayer`: the root bench's sparse case, a random monolayer of
//! 356 spheres on the substrate in the paper's 1.35 µm box under
//! h = 0.625 d, with a fresh search every evaluation (`exact`), with the
//! recommended reuse (δ_β = 0.02 r) at rest (`reuse_static`: only the
//! cached evaluation), and with it while every sphere takes a Brownian-sized random
//! step per evaluation (`reuse_brownian`, dt = 0.01 ns; includes moving the
//! spheres and rebuilding the cell list, which `brownian_overhead` times
//! alone).
//!
//! `cargo bench -p dryfilm-capillary -- --quick`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dryfilm_capillary::{LateralCapillary, VerticalCapillary, RECOMMENDED_REBUILD_THRESHOLD};
use dryfilm_core::{
    Body, BodyForce, BruteForceQuery, Environment, Force, InterfaceState, NeighbourQuery, Particles, SystemView, Vec3,
};
use std::hint::black_box;
use std::time::Duration;

#[path = "support/cell_list.rs"]
mod cell_list;
use cell_list::{jittered_hex, random_monolayer, thinned, CellList};

const R: f64 = 25e-9;

fn env() -> Environment {
    Environment { time: 0.0, interface: InterfaceState { height: R, velocity: 0.0 } }
}

fn eval<Q: NeighbourQuery>(law: &mut LateralCapillary, sys: &SystemView<'_>, q: &Q, f: &mut [Vec3], t: &mut [Vec3]) {
    f.iter_mut().for_each(|x| *x = Vec3::ZERO);
    law.accumulate(sys, q, f, t).unwrap();
}

fn scene(side: usize) -> (Particles, dryfilm_core::Domain) {
    // spacing 2.04 r, jitter ±0.015 r: no overlaps, gaps of ~1.3° between first-shell spheres
    jittered_hex(side, side, R, 2.04 * R, 0.015 * R, 42)
}

fn lateral(c: &mut Criterion) {
    let e = env();
    let mut g = c.benchmark_group("lateral_capillary");
    g.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3)).sample_size(20);
    for side in [10usize, 32, 100, 316] {
        for (name, keep) in [("hex", 1.0), ("hex_half_coverage", 0.5)] {
            let (p, d) = scene(side);
            let p = if keep < 1.0 { thinned(&p, keep, 9) } else { p };
            let n = p.len();
            let sys = SystemView { particles: &p, domain: &d, env: &e };
            let list = CellList::new(&p, &d, 2.04 * R);
            let q = list.query(&p, &d);
            let mut law = LateralCapillary::paper().with_rebuild_threshold(0.0).unwrap();
            let (mut f, mut t) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
            eval(&mut law, &sys, &q, &mut f, &mut t);
            let s = law.stats();
            eprintln!(
                "{name} N = {n}: protruding {}, visible pairs/sphere {:.2}, candidates/sphere {:.2}, \
                 rings/sphere {:.2}, closed horizons {}",
                s.protruding,
                s.visible_pairs as f64 / n as f64,
                s.candidates as f64 / n as f64,
                s.rings as f64 / n as f64,
                s.closed_horizons
            );
            g.throughput(Throughput::Elements(n as u64));
            g.bench_with_input(BenchmarkId::new(format!("{name}/cell_list"), n), &n, |b, _| {
                b.iter(|| eval(&mut law, &sys, &q, black_box(&mut f), &mut t))
            });
            if n <= 1100 && keep == 1.0 {
                let bq = BruteForceQuery { particles: &p, domain: &d, ring_width: 2.04 * R };
                g.bench_with_input(BenchmarkId::new(format!("{name}/brute_force"), n), &n, |b, _| {
                    b.iter(|| eval(&mut law, &sys, &bq, black_box(&mut f), &mut t))
                });
            }
        }
    }
    g.finish();
}

/// Brownian-sized step of every sphere: uniform in ±√3 σ per axis,
/// σ = √(2 kT dt / 6πμr) at dt = 0.01 ns, 293.15 K, 1 mPa s.
fn brownian(p: &mut Particles, d: &dryfilm_core::Domain, s: &mut u64) {
    let sigma = (2.0 * 1.380_649e-23 * 293.15 * 1e-11 / (6.0 * std::f64::consts::PI * 1e-3 * R)).sqrt();
    let a = 3f64.sqrt() * sigma;
    let mut next = || {
        *s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    for x in p.pos_mut() {
        *x = d.wrap(*x + Vec3::new(a * (2.0 * next() - 1.0), a * (2.0 * next() - 1.0), 0.0));
    }
}

fn sparse(c: &mut Criterion) {
    let e = Environment { time: 0.0, interface: InterfaceState { height: 1.25 * R, velocity: 0.0 } };
    let (p0, d) = random_monolayer(356, 1.35e-6, R, 1);
    let n = p0.len();
    let mut g = c.benchmark_group("sparse_monolayer");
    g.warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3)).sample_size(20);
    g.throughput(Throughput::Elements(n as u64));
    let (mut f, mut t) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
    {
        let sys = SystemView { particles: &p0, domain: &d, env: &e };
        let list = CellList::new(&p0, &d, 2.0 * R);
        let q = list.query(&p0, &d);
        let mut exact = LateralCapillary::paper().with_rebuild_threshold(0.0).unwrap();
        eval(&mut exact, &sys, &q, &mut f, &mut t);
        let s = exact.stats();
        eprintln!(
            "sparse N = {n}: candidates/sphere {:.1}, visible pairs/sphere {:.1}, closed horizons {}",
            s.candidates as f64 / n as f64,
            s.visible_pairs as f64 / n as f64,
            s.closed_horizons
        );
        g.bench_function(BenchmarkId::new("exact", n), |b| {
            b.iter(|| eval(&mut exact, &sys, &q, black_box(&mut f), &mut t))
        });
        let mut reuse = LateralCapillary::paper().with_rebuild_threshold(RECOMMENDED_REBUILD_THRESHOLD).unwrap();
        g.bench_function(BenchmarkId::new("reuse_static", n), |b| {
            b.iter(|| eval(&mut reuse, &sys, &q, black_box(&mut f), &mut t))
        });
        eprintln!("sparse N = {n}: {} pairs in the visibility list", reuse.stats().screened_pairs);
    }
    let mut p = p0.clone();
    let mut seed = 5u64;
    let mut reuse = LateralCapillary::paper().with_rebuild_threshold(RECOMMENDED_REBUILD_THRESHOLD).unwrap();
    g.bench_function(BenchmarkId::new("reuse_brownian", n), |b| {
        b.iter(|| {
            brownian(&mut p, &d, &mut seed);
            let list = CellList::new(&p, &d, 2.0 * R);
            let q = list.query(&p, &d);
            let sys = SystemView { particles: &p, domain: &d, env: &e };
            eval(&mut reuse, &sys, &q, black_box(&mut f), &mut t)
        })
    });
    eprintln!(
        "sparse reuse_brownian: {} evaluations, {} rebuilds ({:.0} evaluations per rebuild)",
        reuse.evaluations(),
        reuse.rebuilds(),
        reuse.evaluations() as f64 / reuse.rebuilds() as f64
    );
    let mut p = p0.clone();
    g.bench_function(BenchmarkId::new("brownian_overhead", n), |b| {
        b.iter(|| {
            brownian(&mut p, &d, &mut seed);
            black_box(CellList::new(&p, &d, 2.0 * R));
        })
    });
    g.finish();
}

fn vertical(c: &mut Criterion) {
    let e = env();
    let (p, _) = scene(100);
    let mut g = c.benchmark_group("vertical_capillary");
    g.warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(2));
    g.throughput(Throughput::Elements(p.len() as u64));
    for (name, law) in [
        ("flat_film", VerticalCapillary::paper()),
        ("k0", VerticalCapillary::new(dryfilm_capillary::CapillaryParams::paper().with_k0_gravity().unwrap())),
    ] {
        g.bench_function(BenchmarkId::new(name, p.len()), |b| {
            b.iter(|| {
                let mut s = 0.0;
                for (x, &r) in p.pos().iter().zip(p.radius()) {
                    let body = Body { radius: r, mass: 1.0, ..Default::default() };
                    s += law.eval(*x, &body, &e).force.z;
                }
                black_box(s)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, lateral, sparse, vertical);
criterion_main!(benches);
