//! Cost of the lateral capillary evaluation vs the number of protruding
//! spheres: a jittered hexagonal monolayer on the substrate under h = r
//! (every sphere protrudes, Q = r/2), with a simple cell list (linear) and
//! with the brute-force query (quadratic) for comparison; and the same
//! lattice with half of the sites empty (the horizon closes later).
//!
//! `cargo bench -p dryfilm-capillary -- --quick`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dryfilm_capillary::{LateralCapillary, VerticalCapillary};
use dryfilm_core::{
    Body, BodyForce, BruteForceQuery, Environment, Force, InterfaceState, NeighbourQuery, Particles, SystemView, Vec3,
};
use std::hint::black_box;
use std::time::Duration;

#[path = "support/cell_list.rs"]
mod cell_list;
use cell_list::{jittered_hex, thinned, CellList};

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
            let mut law = LateralCapillary::paper();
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

criterion_group!(benches, lateral, vertical);
criterion_main!(benches);
