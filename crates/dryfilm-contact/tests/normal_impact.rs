//! Head-on Hertz collisions of two equal silica spheres (E = 73 GPa,
//! ν = 0.17, ρ = 2200 kg/m³, r = 25 nm) against the closed forms: contact
//! time, peak overlap (elastic) and coefficient of restitution (damped).
//! dt = t_c / 4000 from the closed-form contact time.

mod common;

use common::{Pair, Sphere};
use dryfilm_contact::{hertz_contact_time, hertz_peak_overlap, HertzMindlin};
use dryfilm_core::{Material, Vec3};

const R: f64 = 25e-9;
const SPEEDS: [f64; 3] = [0.01, 1.0, 10.0];
const STEPS_PER_CONTACT: f64 = 4000.0;

/// Result of one head-on impact.
#[derive(Debug)]
struct Impact {
    contact_time: f64,
    peak_overlap: f64,
    restitution: f64,
}

fn e_eff() -> f64 {
    let m = Material::silica();
    Material::effective_modulus(&m, &m)
}

fn m_eff() -> f64 {
    0.5 * Material::silica().sphere_mass(R)
}

/// Impact at relative speed `v`, starting just out of contact; crossing
/// times of δ = 0 interpolated linearly between steps.
fn impact(law: &HertzMindlin, v: f64) -> Impact {
    let tc = hertz_contact_time(m_eff(), 0.5 * R, e_eff(), v);
    let dt = tc / STEPS_PER_CONTACT;
    let gap0 = 0.5 * v * dt; // reach contact within the first steps
    let mut a = Sphere::silica(Vec3::ZERO, R);
    let mut b = Sphere::silica(Vec3::new(2.0 * R + gap0, 0.0, 0.0), R);
    a.v = Vec3::new(0.5 * v, 0.0, 0.0);
    b.v = Vec3::new(-0.5 * v, 0.0, 0.0);
    let mut p = Pair::new(law, a, b, dt);
    let (mut t, mut t_in, mut t_out) = (0.0, f64::NAN, f64::NAN);
    let mut peak: f64 = 0.0;
    let mut prev = p.overlap();
    for _ in 0..(20.0 * STEPS_PER_CONTACT) as usize {
        p.step(dt);
        t += dt;
        let d = p.overlap();
        peak = peak.max(d);
        if prev <= 0.0 && d > 0.0 && t_in.is_nan() {
            t_in = t - dt * d / (d - prev);
        }
        if prev > 0.0 && d <= 0.0 && !t_in.is_nan() {
            t_out = t - dt * d / (d - prev);
            break;
        }
        prev = d;
    }
    // free flight once out of contact: the relative speed is final
    let v_rel = (p.b.v - p.a.v).x;
    assert!(p.force() == Vec3::ZERO && v_rel > 0.0, "spheres did not separate");
    Impact { contact_time: t_out - t_in, peak_overlap: peak, restitution: v_rel / v }
}

fn elastic() -> HertzMindlin {
    let m = Material::silica();
    HertzMindlin::from_materials(&m, &m, 1.0, 0.2).unwrap()
}

#[test]
fn elastic_contact_time_matches_2_868_formula() {
    let mut worst: f64 = 0.0;
    for v in SPEEDS {
        let r = impact(&elastic(), v);
        // the literature's constant, not ours
        let tc = 2.868 * (m_eff() * m_eff() / (0.5 * R * e_eff() * e_eff() * v)).powf(0.2);
        let err = (r.contact_time / tc - 1.0).abs();
        println!("v = {v:>5} m/s: t_c = {:.6e} s, closed form {tc:.6e} s, rel. error {err:.2e}", r.contact_time);
        assert!(err < 5e-3, "contact time {} vs {tc}", r.contact_time);
        // and our exact constant, much closer
        let exact = hertz_contact_time(m_eff(), 0.5 * R, e_eff(), v);
        worst = worst.max((r.contact_time / exact - 1.0).abs());
    }
    println!("worst relative error vs exact-constant t_c: {worst:.2e}");
    assert!(worst < 1e-5);
}

#[test]
fn elastic_peak_overlap_matches_closed_form() {
    let mut worst: f64 = 0.0;
    for v in SPEEDS {
        let r = impact(&elastic(), v);
        let d = hertz_peak_overlap(m_eff(), 0.5 * R, e_eff(), v);
        let err = (r.peak_overlap / d - 1.0).abs();
        println!(
            "v = {v:>5} m/s: peak overlap {:.6e} m (δ/R = {:.2e}), closed form {d:.6e} m, rel. error {err:.2e}",
            r.peak_overlap,
            r.peak_overlap / R
        );
        worst = worst.max(err);
        assert!(err < 5e-3);
        // elastic: the rebound speed equals the impact speed
        assert!((r.restitution - 1.0).abs() < 1e-6, "elastic restitution {}", r.restitution);
    }
    println!("worst relative error in peak overlap: {worst:.2e}");
}

#[test]
fn restitution_equals_requested_without_clamp() {
    let m = Material::silica();
    let mut worst: f64 = 0.0;
    for e in [0.5, 0.8, 0.9] {
        let law = HertzMindlin::from_materials(&m, &m, e, 0.2).unwrap().with_no_attraction(false);
        for v in SPEEDS {
            let r = impact(&law, v);
            let err = (r.restitution / e - 1.0).abs();
            println!(
                "e = {e}, v = {v:>5} m/s: measured e = {:.6}, rel. error {err:.2e}, contact time {:.4e} s",
                r.restitution, r.contact_time
            );
            worst = worst.max(err);
            assert!(err < 1e-2, "restitution {} vs {e}", r.restitution);
        }
    }
    println!("worst relative restitution error (clamp off): {worst:.2e}");
}

#[test]
fn restitution_with_no_attraction_clamp_is_measured() {
    // The clamp removes the attractive end of the damped force, so the
    // rebound is faster than requested; the ratio is speed independent.
    let m = Material::silica();
    for e in [0.5, 0.8, 0.9] {
        let law = HertzMindlin::from_materials(&m, &m, e, 0.2).unwrap();
        assert!(law.no_attraction());
        let rs: Vec<f64> = SPEEDS.iter().map(|&v| impact(&law, v).restitution).collect();
        println!("e = {e}, clamp on: measured e = {:?}", rs);
        for &r in &rs {
            assert!(r > e && r < 1.0);
            assert!((r / rs[0] - 1.0).abs() < 1e-3, "clamped restitution depends on speed: {rs:?}");
        }
    }
}
