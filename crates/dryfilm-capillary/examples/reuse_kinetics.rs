//! Effect of the visibility-list reuse on the aggregation kinetics: the
//! scene of `reuse_error` (356 spheres, 1.35 µm box, h = 0.625 d,
//! overdamped Brownian dynamics, dt = 0.01 ns) driven by the law with
//! rebuild threshold δ_β/r, for several seeds; prints the mean number of
//! neighbours closer than 2.05 r per sphere every `every` steps, and the
//! time spent in the lateral force.
//!
//! ```text
//! cargo run --release -p dryfilm-capillary --example reuse_kinetics -- <δ_β/r> <steps> <every> <seed>...
//! ```

use dryfilm_capillary::LateralCapillary;
use dryfilm_core::{Environment, Force, InterfaceState, SystemView, Vec3};
use std::time::Instant;

#[path = "../benches/support/cell_list.rs"]
mod cell_list;
#[path = "support/overdamped.rs"]
mod overdamped;
use cell_list::{random_monolayer, CellList};
use overdamped::{advance, contacts, total_force, Rng, DT, R};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let delta: f64 = args.first().map_or(0.05, |s| s.parse().expect("δ_β/r"));
    let steps: usize = args.get(1).map_or(20_000, |s| s.parse().expect("steps"));
    let every: usize = args.get(2).map_or(5_000, |s| s.parse().expect("every"));
    let seeds: Vec<u64> = if args.len() > 3 { args[3..].iter().map(|s| s.parse().expect("seed")).collect() } else { vec![1] };
    for seed in seeds {
        let (mut p, d) = random_monolayer(356, 1.35e-6, R, 1);
        let n = p.len();
        let mut law = LateralCapillary::paper().with_rebuild_threshold(delta).unwrap();
        let (mut f, mut t) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
        let mut work = Vec::new();
        let mut rng = Rng(seed);
        let mut spent = 0.0;
        let mut line = format!("δ_β = {delta} r, seed {seed}: contacts/sphere");
        for s in 0..=steps {
            if s % every == 0 {
                line += &format!(" {:.3}", contacts(&p, &d, 1.025));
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
        println!("{line}; rebuilds {}, lateral {:.3} µs/sphere/step", law.rebuilds(), spent / (steps * n) as f64 * 1e6);
    }
}
