//! Effect of the visibility-list reuse on the aggregation kinetics: the
//! scene of `reuse_error` (356 spheres, 1.35 µm box, h = 0.625 d,
//! overdamped Brownian dynamics, dt = 0.01 ns) driven by the law with
//! rebuild threshold δ_β/r, for each seed of the Brownian noise (same
//! initial layer). Prints the mean number of neighbours closer than
//! 2.05 r per sphere every `every` steps, the time spent in the lateral
//! force, and, when δ_β = 0 is among the thresholds, a summary of the
//! differences to it paired by seed (mean ± standard error).
//!
//! ```text
//! cargo run --release -p dryfilm-capillary --example reuse_kinetics -- <δ_β/r,…> <steps> <every> <seed>...
//! ```
//!
//! e.g. `-- 0,0.01,0.02,0.03,0.05,0.1,0.2 20000 5000 1 2 3 4 5 6 7 8`
//! (δ_β = 0 costs ~2 min per seed).

use dryfilm_capillary::LateralCapillary;
use dryfilm_core::{Environment, Force, InterfaceState, SystemView, Vec3};
use std::time::Instant;

#[path = "../benches/support/cell_list.rs"]
mod cell_list;
#[path = "support/overdamped.rs"]
mod overdamped;
use cell_list::{random_monolayer, CellList};
use overdamped::{advance, contacts, total_force, Rng, DT, R};

struct Run {
    delta: f64,
    seed: u64,
    contacts: Vec<f64>,
    cost: f64,
}

fn run(delta: f64, seed: u64, steps: usize, every: usize) -> Run {
    let (mut p, d) = random_monolayer(356, 1.35e-6, R, 1);
    let n = p.len();
    let mut law = LateralCapillary::paper().with_rebuild_threshold(delta).unwrap();
    let (mut f, mut t) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
    let mut work = Vec::new();
    let mut rng = Rng(seed);
    let mut spent = 0.0;
    let mut out = Vec::new();
    for s in 0..=steps {
        if s % every == 0 {
            out.push(contacts(&p, &d, 1.025));
        }
        if s == steps {
            break;
        }
        let env = Environment { time: s as f64 * DT, interface: InterfaceState { height: 1.25 * R, velocity: 0.0 } };
        let sys = SystemView { particles: &p, domain: &d, env: &env };
        let list = CellList::new(&p, &d, 2.0 * R);
        let q = list.query(&p, &d);
        f.iter_mut().for_each(|x| *x = Vec3::ZERO);
        let t0 = Instant::now();
        law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
        spent += t0.elapsed().as_secs_f64();
        total_force(&q, &f, &mut work);
        advance(&mut p, &d, &work, &mut rng);
    }
    let cost = spent / (steps * n) as f64 * 1e6;
    let c: Vec<String> = out.iter().map(|c| format!("{c:.3}")).collect();
    println!(
        "δ_β = {delta} r, seed {seed}: contacts/sphere {}; rebuilds {}, lateral {cost:.3} µs/sphere/step",
        c.join(" "),
        law.rebuilds()
    );
    Run { delta, seed, contacts: out, cost }
}

fn mean_se(x: &[f64]) -> (f64, f64) {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (x.len() as f64 - 1.0).max(1.0);
    (m, (v / x.len() as f64).sqrt())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let deltas: Vec<f64> =
        args.first().map_or("0.02", |s| s.as_str()).split(',').map(|s| s.parse().expect("δ_β/r")).collect();
    let steps: usize = args.get(1).map_or(20_000, |s| s.parse().expect("steps"));
    let every: usize = args.get(2).map_or(5_000, |s| s.parse().expect("every"));
    let seeds: Vec<u64> =
        if args.len() > 3 { args[3..].iter().map(|s| s.parse().expect("seed")).collect() } else { vec![1] };
    let mut runs = Vec::new();
    for &delta in &deltas {
        for &seed in &seeds {
            runs.push(run(delta, seed, steps, every));
        }
    }
    if !deltas.contains(&0.0) {
        return;
    }
    let reference = |seed: u64| runs.iter().find(|r| r.delta == 0.0 && r.seed == seed).unwrap();
    println!();
    println!("| δ_β | contacts/sphere at the end | paired difference at the end | paired difference, mean over the samples | lateral [µs/sphere/step] |");
    println!("|---|---|---|---|---|");
    for &delta in &deltas {
        let mine: Vec<&Run> = runs.iter().filter(|r| r.delta == delta).collect();
        let last: Vec<f64> = mine.iter().map(|r| *r.contacts.last().unwrap()).collect();
        let diff: Vec<f64> =
            mine.iter().map(|r| r.contacts.last().unwrap() - reference(r.seed).contacts.last().unwrap()).collect();
        let diff_t: Vec<f64> = mine
            .iter()
            .map(|r| {
                let e = &reference(r.seed).contacts;
                r.contacts.iter().zip(e).skip(1).map(|(a, b)| a - b).sum::<f64>() / (e.len() - 1).max(1) as f64
            })
            .collect();
        let cost = mine.iter().map(|r| r.cost).fold(f64::INFINITY, f64::min);
        let ((m, _), (dm, ds), (tm, ts)) = (mean_se(&last), mean_se(&diff), mean_se(&diff_t));
        println!("| {delta} r | {m:.3} | {dm:+.4} ± {ds:.4} | {tm:+.4} ± {ts:.4} | {cost:.3} |");
    }
}
