//! A silica sphere (r = 25 nm) launched sliding on the substrate, pressed
//! down by a constant body force, with the paper's sphere–substrate law
//! (μ = 0.02, e = 0.5): friction decelerates it and spins it up until it
//! rolls without slipping at 5/7 of its initial speed (solid sphere).

mod common;

use common::{OnWall, Sphere};
use dryfilm_contact::{hertz_force, HertzMindlinWall};
use dryfilm_core::Vec3;

const R: f64 = 25e-9;

/// Equilibrium overlap under `load` [N] by bisection of the Hertz force.
fn overlap_under(law: &HertzMindlinWall, load: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, R);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if hertz_force(law.effective_modulus(), R, mid) < load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn slide(law: &HertzMindlinWall, v0: f64, load_overlap: f64) -> (f64, f64, f64) {
    let load = hertz_force(law.effective_modulus(), R, load_overlap * R);
    let delta = overlap_under(law, load);
    let mut s = Sphere::silica(Vec3::new(0.0, 0.0, R - delta), R);
    s.v = Vec3::new(v0, 0.0, 0.0);
    // time step from the stiffer of the normal and tangential oscillations
    let k = law.normal_stiffness(R, delta).max(law.tangential_stiffness(R, delta) * 3.5);
    let period = 2.0 * std::f64::consts::PI * (s.m / k).sqrt();
    let dt = period / 400.0;
    // slip ends after (2/7) v0 / (μ g), g = load / m
    let t_slip = 2.0 / 7.0 * v0 / (law.friction() * load / s.m);
    let steps = (3.0 * t_slip / dt) as usize + 20_000;
    let mut w = OnWall::new(law, s, Vec3::new(0.0, 0.0, -load), dt);
    let mut slip_steps = 0usize;
    for _ in 0..steps {
        w.step(dt);
        let arm = R - 0.5 * (R - w.s.x.z);
        // slip velocity of the contact point
        let u = w.s.v.x - arm * w.s.w.y;
        if u.abs() > 1e-3 * v0 {
            slip_steps += 1;
        }
    }
    let arm = R - 0.5 * (R - w.s.x.z);
    assert!(w.s.x.z < R, "the sphere left the substrate");
    println!(
        "v0 = {v0} m/s, δ/r = {:.1e}: dt = {dt:.3e} s, {steps} steps, slipping during {:.3e} s (predicted {t_slip:.3e} s)",
        delta / R,
        slip_steps as f64 * dt
    );
    (w.s.v.x / v0, w.s.w.y * arm / v0, arm)
}

#[test]
fn sliding_sphere_ends_rolling_at_five_sevenths() {
    let law = HertzMindlinWall::paper();
    for (v0, load_overlap) in [(1.0, 1e-3), (0.1, 1e-3), (1.0, 1e-4)] {
        let (v, rim, arm) = slide(&law, v0, load_overlap);
        let five_sevenths = 5.0 / 7.0;
        // exact for our lever arm a = r − δ/2: v/v0 = a² / (0.4 r² + a²)
        let with_arm = arm * arm / (0.4 * R * R + arm * arm);
        let err = (v / five_sevenths - 1.0).abs();
        println!(
            "  final v/v0 = {v:.6}, a·ω/v0 = {rim:.6}: rel. error vs 5/7 = {err:.2e}, vs a²/(0.4r² + a²) = {:.2e}",
            (v / with_arm - 1.0).abs()
        );
        assert!(err < 1e-2, "final speed ratio {v}");
        assert!((rim / v - 1.0).abs() < 1e-3, "not rolling: v = {v}, a ω = {rim}");
    }
}
