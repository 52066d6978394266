//! Property tests: β ∈ [0, 1], finite forces, momentum conservation, for
//! arbitrary (also overlapping, polydisperse, stacked) configurations.

mod common;

use common::*;
use dryfilm_capillary::{CapillaryParams, Closure, LateralCapillary, LateralLaw, Screening, VerticalCapillary};
use dryfilm_core::{Body, BodyForce, Domain, Material, Particles, Vec3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config() -> Config {
    Config { cases: 96, failure_persistence: None, rng_seed: RngSeed::Fixed(0xcafe_f11e), ..Config::default() }
}

/// Spheres: (x, y, z offset from h in units of r, radius factor).
fn layer() -> impl Strategy<Value = (Vec<(f64, f64, f64, f64)>, f64)> {
    (prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, -1.3..1.3f64, 0.4..1.6f64), 2..60), 0.2e-6..1.5e-6f64)
}

fn build(s: &[(f64, f64, f64, f64)], l: f64, h: f64) -> (Particles, Domain) {
    let mut p = Particles::new();
    for &(x, y, dz, rf) in s {
        let r = R * rf;
        p.push_sphere(Vec3::new(x * l, y * l, h + dz * r), r, &Material::silica(), 0).unwrap();
    }
    (p, Domain::film(l, l).unwrap())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn beta_in_unit_interval_and_forces_finite((s, l) in layer(), w in 0.5..6.0f64, k0 in any::<bool>()) {
        let h = 2.0 * R;
        let (p, d) = build(&s, l, h);
        let mut prm = CapillaryParams::paper();
        if k0 {
            prm = prm.with_k0_gravity().unwrap();
        }
        let mut law = LateralCapillary::new(prm);
        for i in 0..p.len() {
            for v in visible(&mut law, &p, &d, h, w * R, i) {
                prop_assert!(v.beta > 0.0 && v.beta <= 1.0, "β = {}", v.beta);
                prop_assert!(v.distance <= 0.5 * l);
            }
        }
        let f = forces(&mut law, &p, &d, h, w * R);
        prop_assert!(f.iter().all(|v| v.is_finite() && v.z == 0.0));
        let sum: Vec3 = f.iter().copied().sum();
        let abs: f64 = f.iter().map(|v| v.length()).sum();
        prop_assert!(sum.length() <= 1e-12 * abs.max(f64::MIN_POSITIVE), "|ΣF| = {:e}, Σ|F| = {abs:e}", sum.length());
        let mut one = LateralCapillary::new(prm).with_screening(Screening::OneSided)
            .with_law(LateralLaw::BesselK1 { q: 1e7 }).unwrap();
        prop_assert!(forces(&mut one, &p, &d, h, w * R).iter().all(|v| v.is_finite()));
    }

    #[test]
    fn vertical_force_finite_and_signed(dz in -1.2..1.2f64, theta in 0.0..std::f64::consts::PI, k0 in any::<bool>()) {
        let mut prm = CapillaryParams::new(GAMMA, theta).unwrap();
        if k0 {
            prm = prm.with_closure(Closure::K0 { q: 366.0 }).unwrap();
        }
        let f = VerticalCapillary::new(prm);
        let h = 100e-9;
        let b = Body { radius: R, mass: 1e-18, ..Default::default() };
        let out = f.eval(Vec3::new(0.0, 0.0, h - dz * R), &b, &env(h));
        prop_assert!(out.force.is_finite() && out.force.x == 0.0 && out.force.y == 0.0);
        // sign: up below the capture point, down above it
        let zc = prm.capture_height(h, R);
        let z = h - dz * R;
        if dz.abs() < 1.0 && (z - zc).abs() > 1e-6 * R {
            prop_assert!(out.force.z * (z - zc) <= 0.0, "z − zc = {:e}: F = {:e}", z - zc, out.force.z);
        }
        // |F| ≤ 2πγ r (|Q| ≤ r)
        prop_assert!(out.force.z.abs() <= 2.0 * std::f64::consts::PI * GAMMA * R * (1.0 + 1e-12));
    }
}
