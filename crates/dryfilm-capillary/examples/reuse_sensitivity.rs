//! Static sensitivity of the lateral force to frozen β: the sparse
//! monolayer of `reuse_error` (356 spheres, 1.35 µm box, h = 0.625 d);
//! every sphere is displaced by ε in a random horizontal direction, and the
//! force with the β of the undisplaced layer (a reused visibility list) is
//! compared with the fresh force, and both with the undisplaced force
//! (RMS over spheres, relative to the RMS force).
//!
//! ```text
//! cargo run --release -p dryfilm-capillary --example reuse_sensitivity
//! ```

use dryfilm_capillary::LateralCapillary;
use dryfilm_core::{Domain, Environment, Force, InterfaceState, Particles, SystemView, Vec3};

#[path = "../benches/support/cell_list.rs"]
mod cell_list;
#[path = "support/overdamped.rs"]
mod overdamped;
use cell_list::{random_monolayer, CellList};
use overdamped::{Rng, R};

fn forces(law: &mut LateralCapillary, p: &Particles, d: &Domain) -> Vec<Vec3> {
    let env = Environment { time: 0.0, interface: InterfaceState { height: 1.25 * R, velocity: 0.0 } };
    let sys = SystemView { particles: p, domain: d, env: &env };
    let list = CellList::new(p, d, 2.0 * R);
    let q = list.query(p, d);
    let (mut f, mut t) = (vec![Vec3::ZERO; p.len()], vec![Vec3::ZERO; p.len()]);
    law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
    f
}

/// RMS |a − b| / RMS |b|.
fn rel(a: &[Vec3], b: &[Vec3]) -> f64 {
    let e: f64 = a.iter().zip(b).map(|(x, y)| (*x - *y).length_squared()).sum();
    let r: f64 = b.iter().map(|y| y.length_squared()).sum();
    (e / r).sqrt()
}

fn main() {
    let (p, d) = random_monolayer(356, 1.35e-6, R, 1);
    let mut exact = LateralCapillary::paper().with_rebuild_threshold(0.0).unwrap();
    let f0 = forces(&mut exact, &p, &d);
    let f_rms = (f0.iter().map(|f| f.length_squared()).sum::<f64>() / p.len() as f64).sqrt();
    let prm = *exact.params();
    let qc = prm.charge(1.25 * R, R, R);
    println!(
        "RMS net force {f_rms:.3e} N = {:.3} × the pair force at L = 4r ({:.3e} N)",
        f_rms / exact.pair_force(qc, qc, 4.0 * R, R, R),
        exact.pair_force(qc, qc, 4.0 * R, R, R)
    );
    println!("| ε/r | frozen β vs fresh | fresh: change | frozen β: change |");
    println!("|---|---|---|---|");
    let mut rng = Rng(7);
    for eps in [1e-4, 1e-3, 0.01, 0.05] {
        let mut frozen = LateralCapillary::paper().with_rebuild_threshold(1.0).unwrap();
        forces(&mut frozen, &p, &d);
        let mut q = p.clone();
        for x in q.pos_mut() {
            let a = rng.uniform() * std::f64::consts::TAU;
            *x = d.wrap(*x + eps * R * Vec3::new(a.cos(), a.sin(), 0.0));
        }
        let fe = forces(&mut exact, &q, &d);
        let fc = forces(&mut frozen, &q, &d);
        assert!(!frozen.stats().rebuilt);
        println!("| {eps} | {:.2e} | {:.2e} | {:.2e} |", rel(&fc, &fe), rel(&fe, &f0), rel(&fc, &f0));
    }
}
