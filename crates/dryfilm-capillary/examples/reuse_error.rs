//! Error vs cost of the visibility-list reuse of `LateralCapillary`.
//!
//! A random monolayer of 356 spheres (d = 50 nm) resting on the substrate
//! in a 1.35 µm periodic box (coverage 0.42, the paper's box; the sparse
//! case of the root bench `paper_monolayer_h0.625d`), every sphere
//! protruding. Overdamped Brownian dynamics in x–y (Euler–Maruyama,
//! dt = 0.01 ns, Stokes drag 6πμr, μ = 1 mPa s, T = 293.15 K) under the
//! lateral capillary force plus a soft harmonic contact repulsion
//! (k = 10 N/m). The trajectory is driven by the law with the smallest
//! non-zero threshold (or the exact law with `--exact-driver`); along it,
//! every law with δ_β/r ∈ {0.01, 0.05, 0.1, 0.2} is evaluated at every
//! step (each keeps its own rebuild schedule), and the exact law
//! (δ_β = 0) every `sample` steps, which gives the force errors.
//!
//! Interface: `fixed` h = 0.625 d (the bench), or `falling` from
//! h = 0.95 d to 0.15 d over the run (the charges change every step; the
//! protrusion set does not).
//!
//! ```text
//! cargo run --release -p dryfilm-capillary --example reuse_error -- [steps] [sample] [fixed|falling] [--exact-driver]
//! ```

use dryfilm_capillary::LateralCapillary;
use dryfilm_core::{Environment, Force, InterfaceState, SystemView, Vec3};
use std::time::Instant;

#[path = "../benches/support/cell_list.rs"]
mod cell_list;
#[path = "support/overdamped.rs"]
mod overdamped;
use cell_list::{random_monolayer, CellList};
use overdamped::{advance, total_force, Rng, DT, R};

#[derive(Default)]
struct Tally {
    seconds: f64,
    calls: u64,
    /// Σ |ΔF|², Σ |F|² over samples and spheres [N²].
    err2: f64,
    ref2: f64,
    /// max over samples and spheres of |ΔF_i| / F_rms(sample).
    max_norm: f64,
    /// per-sphere |ΔF_i|/|F_i| of all samples.
    rel: Vec<f64>,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let exact_driver = args.iter().any(|a| a == "--exact-driver");
    let pos_args: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let steps: usize = pos_args.first().map_or(20_000, |s| s.parse().expect("steps"));
    let sample: usize = pos_args.get(1).map_or(20, |s| s.parse().expect("sample"));
    let falling = pos_args.get(2).is_some_and(|s| s.as_str() == "falling");
    let height = |step: usize| {
        if falling {
            let f = step as f64 / steps as f64;
            (0.95 - 0.8 * f) * 2.0 * R
        } else {
            0.625 * 2.0 * R
        }
    };

    let (mut p, d) = random_monolayer(356, 1.35e-6, R, 1);
    let n = p.len();
    let deltas = [0.01, 0.02, 0.05, 0.1, 0.2];
    let mut laws: Vec<LateralCapillary> =
        deltas.iter().map(|&dl| LateralCapillary::paper().with_rebuild_threshold(dl).unwrap()).collect();
    let mut exact = LateralCapillary::paper().with_rebuild_threshold(0.0).unwrap();
    let mut tallies: Vec<Tally> = (0..=deltas.len()).map(|_| Tally::default()).collect();
    let mut forces = vec![vec![Vec3::ZERO; n]; deltas.len()];
    let mut f_exact = vec![Vec3::ZERO; n];
    let mut torque = vec![Vec3::ZERO; n];
    let mut work = Vec::new();
    let mut rng = Rng(12345);
    let mut moved_total = 0.0f64;
    let start = p.pos().to_vec();

    for step in 0..steps {
        let env =
            Environment { time: step as f64 * DT, interface: InterfaceState { height: height(step), velocity: 0.0 } };
        let sys = SystemView { particles: &p, domain: &d, env: &env };
        let list = CellList::new(&p, &d, 2.0 * R);
        let q = list.query(&p, &d);
        for (k, law) in laws.iter_mut().enumerate() {
            forces[k].iter_mut().for_each(|f| *f = Vec3::ZERO);
            let t0 = Instant::now();
            law.accumulate(&sys, &q, &mut forces[k], &mut torque).unwrap();
            tallies[k + 1].seconds += t0.elapsed().as_secs_f64();
            tallies[k + 1].calls += 1;
        }
        let sampled = step % sample == 0;
        if sampled || exact_driver {
            f_exact.iter_mut().for_each(|f| *f = Vec3::ZERO);
            let t0 = Instant::now();
            exact.accumulate(&sys, &q, &mut f_exact, &mut torque).unwrap();
            tallies[0].seconds += t0.elapsed().as_secs_f64();
            tallies[0].calls += 1;
        }
        if sampled {
            let ref2: f64 = f_exact.iter().map(|f| f.length_squared()).sum();
            let f_rms = (ref2 / n as f64).sqrt();
            for (k, f) in forces.iter().enumerate() {
                let t = &mut tallies[k + 1];
                t.ref2 += ref2;
                for (a, b) in f.iter().zip(&f_exact) {
                    let e = (*a - *b).length();
                    t.err2 += e * e;
                    t.max_norm = t.max_norm.max(e / f_rms);
                    t.rel.push(if b.length() > 0.0 { e / b.length() } else { 0.0 });
                }
            }
        }
        let driver = if exact_driver { &f_exact } else { &forces[0] };
        total_force(&q, driver, &mut work);
        advance(&mut p, &d, &work, &mut rng);
    }
    for (x, x0) in p.pos().iter().zip(&start) {
        moved_total = moved_total.max(d.min_image(*x - *x0).truncate().length());
    }

    println!(
        "N = {n}, {steps} steps of {} ns ({} interface), errors sampled every {sample} steps, driver: {}",
        DT * 1e9,
        if falling { "falling" } else { "fixed" },
        if exact_driver { "exact" } else { "δ_β = 0.01 r" }
    );
    println!("largest horizontal displacement over the run: {:.2} r", moved_total / R);
    println!(
        "| δ_β | rebuilds | steps / rebuild | time / evaluation | per sphere | speed-up | RMS rel. error | p99 per-sphere rel. error | max \\|ΔF_i\\|/F_rms |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    let exact_t = tallies[0].seconds / tallies[0].calls as f64;
    let (rebuilds0, calls0) = (exact.rebuilds(), exact.evaluations());
    for (k, t) in tallies.iter_mut().enumerate() {
        let per = t.seconds / t.calls as f64;
        let (label, rebuilds, evals) = if k == 0 {
            ("0".to_string(), rebuilds0, calls0)
        } else {
            (format!("{} r", deltas[k - 1]), laws[k - 1].rebuilds(), laws[k - 1].evaluations())
        };
        t.rel.sort_by(f64::total_cmp);
        let p99 = if t.rel.is_empty() { 0.0 } else { t.rel[(0.99 * (t.rel.len() - 1) as f64) as usize] };
        let rms = if t.ref2 > 0.0 { (t.err2 / t.ref2).sqrt() } else { 0.0 };
        println!(
            "| {label} | {rebuilds} | {:.0} | {:.1} µs | {:.3} µs | {:.0}× | {:.1e} | {:.1e} | {:.1e} |",
            evals as f64 / rebuilds as f64,
            per * 1e6,
            per * 1e6 / n as f64,
            exact_t / per,
            rms,
            p99,
            t.max_norm
        );
    }
}
