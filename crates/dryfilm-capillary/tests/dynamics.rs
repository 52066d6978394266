//! Dynamic validation with a tiny overdamped integrator of our own
//! (ξ dx/dt = F, explicit Euler): capture by the vertical force, the lag
//! behind a falling interface, and the approach of two pinned spheres.

mod common;

use common::*;
use dryfilm_capillary::{CapillaryParams, LateralCapillary, VerticalCapillary};
use dryfilm_core::{
    Body, BodyForce, BruteForceQuery, ConstantEvaporation, Domain, Environment, Force, InterfaceLaw, Solvent,
    SystemView, Vec3,
};
use std::f64::consts::PI;

fn xi() -> f64 {
    Solvent::water_20c().stokes_drag(R)
}

/// Integrates ξ dz/dt = F_z(z, h(t)) from z0 for `t_end`; returns z(t_end) and the last environment.
fn settle(f: &VerticalCapillary, law: &impl InterfaceLaw, z0: f64, dt: f64, t_end: f64) -> (f64, Environment) {
    let b = Body { radius: R, mass: 1e-18, ..Default::default() };
    let mut z = z0;
    let steps = (t_end / dt).round() as usize;
    for n in 0..steps {
        let t = n as f64 * dt;
        let e = Environment { time: t, interface: law.state(t) };
        z += dt / xi() * f.eval(Vec3::new(0.0, 0.0, z), &b, &e).force.z;
    }
    let t = steps as f64 * dt;
    (z, Environment { time: t, interface: law.state(t) })
}

fn closures() -> [(CapillaryParams, &'static str); 2] {
    [(CapillaryParams::paper(), "flat film"), (CapillaryParams::paper().with_k0_gravity().unwrap(), "K0")]
}

#[test]
fn free_sphere_is_captured_at_h_minus_r_cos_theta() {
    let h = 100e-9;
    let rest = ConstantEvaporation::new(h, 0.0).unwrap();
    for (prm, name) in closures() {
        let f = VerticalCapillary::new(prm);
        let tau = xi() / prm.capture_stiffness(R);
        let zc = prm.capture_height(h, R);
        assert!((zc - (h - R * (PI / 3.0).cos())).abs() < 1e-22);
        for z0 in [h - 0.95 * R, h - 0.3 * R, h + 0.5 * R, h + 0.9 * R] {
            let (z, _) = settle(&f, &rest, z0, tau / 100.0, 60.0 * tau);
            eprintln!("{name}: from (z0 − zc)/r = {:+.2}: |z − zc|/r = {:.2e}", (z0 - zc) / R, (z - zc).abs() / R);
            assert!((z - zc).abs() < 1e-3 * R, "{name}, z0 = {z0}: z = {z}, zc = {zc}");
        }
    }
}

#[test]
fn captured_sphere_follows_a_falling_interface_with_the_predicted_lag() {
    let h0 = 150e-9;
    for (prm, name) in closures() {
        let f = VerticalCapillary::new(prm);
        let k = prm.capture_stiffness(R);
        let tau = xi() / k;
        for v in [10e-3, 0.1, 1.0] {
            let law = ConstantEvaporation::new(h0, v).unwrap();
            let lag = xi() * v / k;
            if lag > 0.1 * R {
                continue; // outside the linear regime
            }
            let z0 = prm.capture_height(h0, R);
            let (z, e) = settle(&f, &law, z0, tau / 200.0, 40.0 * tau);
            assert!(e.interface.height > R, "still a film");
            let got = z - prm.capture_height(e.interface.height, R);
            let rel = got / lag - 1.0;
            eprintln!("{name}: v = {v} m/s: lag {got:.4e} m vs ξv/k = {lag:.4e} m ({:+.3} %)", 100.0 * rel);
            assert!(rel.abs() < 0.05, "{name}, v = {v}: lag {got:e} vs {lag:e}");
        }
    }
}

#[test]
fn sphere_on_the_substrate_is_pressed_down() {
    let f = VerticalCapillary::paper();
    let b = Body { radius: R, mass: 1e-18, ..Default::default() };
    for k in 1..30 {
        let h = 1.5 * R * k as f64 / 30.0; // thinner than r (1 + cos θ)
        let fz = f.eval(Vec3::new(0.0, 0.0, R), &b, &env(h)).force.z;
        assert!(fz < 0.0, "h/r = {}", h / R);
    }
}

#[test]
fn two_pinned_spheres_attract_and_meet_on_time() {
    let d = Domain::film(1.35e-6, 1.35e-6).unwrap();
    let h = R; // Q = r/2 for θ = 60°
    let qc = 0.5 * R;
    let (l0, lc) = (8.0 * R, 2.0 * R);
    let mut p = spheres(&[Vec3::new(0.4e-6, 0.6e-6, R), Vec3::new(0.4e-6 + l0, 0.6e-6, R)], R);
    let mut law = LateralCapillary::paper();
    let e = env(h);
    let mut f = vec![Vec3::ZERO; 2];
    let mut t = vec![Vec3::ZERO; 2];
    // closed form before integration
    {
        let sys = SystemView { particles: &p, domain: &d, env: &e };
        let q = BruteForceQuery { particles: &p, domain: &d, ring_width: 2.0 * R };
        law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
        let want = 2.0 * PI * GAMMA * qc * qc / l0;
        let rel = (f[0].x / want - 1.0).abs();
        eprintln!("pinned pair: F(L0) relative error {rel:e}");
        assert!(rel < 1e-12 && f[1].x == -f[0].x && f[0].y == 0.0);
    }
    // ξ dL/dt = −2 · 2πγQ²/L  →  t = ξ (L0² − Lc²) / (8πγQ²)
    let t_pred = xi() * (l0 * l0 - lc * lc) / (8.0 * PI * GAMMA * qc * qc);
    let dt = t_pred / 20_000.0;
    let mut time = 0.0;
    let mut l_prev = l0;
    let t_meet = loop {
        f.iter_mut().for_each(|x| *x = Vec3::ZERO);
        {
            let sys = SystemView { particles: &p, domain: &d, env: &e };
            let q = BruteForceQuery { particles: &p, domain: &d, ring_width: 2.0 * R };
            law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
        }
        for (x, fi) in p.pos_mut().iter_mut().zip(&f) {
            *x += dt / xi() * *fi;
            x.z = R; // pinned on the substrate
        }
        time += dt;
        let l = (p.pos()[1] - p.pos()[0]).length();
        if l <= lc {
            break time - dt * (lc - l) / (l_prev - l);
        }
        l_prev = l;
        assert!(time < 2.0 * t_pred, "no contact");
    };
    let rel = t_meet / t_pred - 1.0;
    eprintln!("pinned pair: approach time {t_meet:.5e} s vs {t_pred:.5e} s ({:+.4} %)", 100.0 * rel);
    assert!(rel.abs() < 0.02);
}
