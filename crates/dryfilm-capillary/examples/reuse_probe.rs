//! temporary probe
use dryfilm_capillary::LateralCapillary;
use dryfilm_core::{Environment, Force, InterfaceState, SystemView, Vec3};
#[path = "../benches/support/cell_list.rs"]
mod cell_list;
use cell_list::{random_monolayer, CellList};
const R: f64 = 25e-9;
fn f_of(law: &mut LateralCapillary, p: &dryfilm_core::Particles, d: &dryfilm_core::Domain) -> Vec<Vec3> {
    let env = Environment { time: 0.0, interface: InterfaceState { height: 1.25 * R, velocity: 0.0 } };
    let sys = SystemView { particles: p, domain: d, env: &env };
    let list = CellList::new(p, d, 2.0 * R);
    let q = list.query(p, d);
    let mut f = vec![Vec3::ZERO; p.len()];
    let mut t = f.clone();
    law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
    f
}
fn rel(a: &[Vec3], b: &[Vec3]) -> f64 {
    let e: f64 = a.iter().zip(b).map(|(x, y)| (*x - *y).length_squared()).sum();
    let r: f64 = b.iter().map(|y| y.length_squared()).sum();
    (e / r).sqrt()
}
fn main() {
    let (p, d) = random_monolayer(356, 1.35e-6, R, 1);
    let mut s = 7u64;
    let mut next = move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut exact = LateralCapillary::paper().with_rebuild_threshold(0.0).unwrap();
    let f0 = f_of(&mut exact, &p, &d);
    let frms = (f0.iter().map(|f| f.length_squared()).sum::<f64>() / p.len() as f64).sqrt();
    println!("F_rms = {frms:e} N; pair force at 4r: {:e}", exact.pair_force(0.259*R, 0.259*R, 4.0*R, R, R));
    {
        let mut cached = LateralCapillary::paper().with_rebuild_threshold(1.0).unwrap();
        f_of(&mut cached, &p, &d);
        let st = cached.stats();
        println!("stats {st:?}");
        let env = Environment { time: 0.0, interface: InterfaceState { height: 1.25 * R, velocity: 0.0 } };
        let sys = SystemView { particles: &p, domain: &d, env: &env };
        let list = CellList::new(&p, &d, 2.0 * R);
        let q = list.query(&p, &d);
        let mut f = vec![Vec3::ZERO; p.len()];
        let mut t = f.clone();
        let t0 = std::time::Instant::now();
        for _ in 0..100000 { cached.accumulate(&sys, &q, &mut f, &mut t).unwrap(); }
        println!("cached eval: {:.2} us", t0.elapsed().as_secs_f64() * 10.0);
    }
    for eps in [1e-4, 1e-3, 0.01, 0.05] {
        let mut cached = LateralCapillary::paper().with_rebuild_threshold(1.0).unwrap();
        f_of(&mut cached, &p, &d);
        let mut q = p.clone();
        for x in q.pos_mut() {
            let a = next() * std::f64::consts::TAU;
            *x = d.wrap(*x + eps * R * Vec3::new(a.cos(), a.sin(), 0.0));
        }
        let fe = f_of(&mut exact, &q, &d);
        let fc = f_of(&mut cached, &q, &d);
        assert!(!cached.stats().rebuilt);
        println!("eps {eps}: cached vs exact {:.2e}; exact change {:.2e}; cached change {:.2e}", rel(&fc, &fe), rel(&fe, &f0), rel(&fc, &f0));
    }
}
#[allow(dead_code)]
fn unused() {}
