//! The unscreened two-body law through the core test kit (Newton 3,
//! invariance, periodic images, F = −∇U, cutoff, finiteness).
//!
//! The kit's angular-momentum check does not apply: the lateral force is
//! horizontal (along d_xy) and applied at the centres, as in the paper, so
//! for spheres at different heights it is not central in 3-D. Only the z
//! component of the angular momentum is conserved; that is checked here.

use dryfilm_capillary::{CapillaryParams, LateralLaw, LateralPair};
use dryfilm_core::testkit::{self, LawSpec, SampleSpec};
use dryfilm_core::{PairForce, PairGeom};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};

fn spec() -> LawSpec {
    LawSpec {
        sample: SampleSpec { radius: (10e-9, 40e-9), gap: (-5e-9, 250e-9), ..SampleSpec::default() },
        ..LawSpec::default()
    }
}

fn laws() -> Vec<LateralPair> {
    let prm = CapillaryParams::paper();
    [LateralLaw::InverseDistance, LateralLaw::BesselK1 { q: 366.0 }, LateralLaw::BesselK1 { q: 2e7 }]
        .into_iter()
        .map(|law| LateralPair::new(&prm, 12.5e-9, law, 300e-9).unwrap())
        .collect()
}

#[test]
fn lateral_pair_passes_the_applicable_kit_checks() {
    let spec = spec();
    for pair in laws() {
        let checks = [
            testkit::check_pair_finite(&pair, &spec),
            testkit::check_pair_cutoff(&pair, &spec),
            testkit::check_pair_newton(&pair, &spec),
            testkit::check_pair_invariance(&pair, &spec),
            testkit::check_pair_translation(&pair, &spec),
            testkit::check_pair_periodic(&pair, &spec),
            testkit::check_pair_energy(&pair, &spec),
            testkit::check_pair_zero_dt(&pair, &spec),
        ];
        for c in checks {
            match c {
                Ok(o) => {
                    eprintln!("{pair:?}: {} cases {} worst {:e} tol {:e}", o.check, o.cases, o.worst, o.tolerance);
                    assert!(o.cases > 0, "{} ran no cases", o.check);
                }
                Err(e) => panic!("{pair:?}: {e}"),
            }
        }
    }
    let prm = CapillaryParams::paper();
    assert!(LateralPair::new(&prm, f64::NAN, LateralLaw::InverseDistance, 1e-7).is_err());
    assert!(LateralPair::new(&prm, 1e-8, LateralLaw::InverseDistance, -1.0).is_err());
}

#[test]
fn lateral_pair_conserves_z_angular_momentum() {
    let spec = spec();
    let mut runner = TestRunner::new(Config { cases: 256, rng_seed: RngSeed::Fixed(17), ..Config::default() });
    for pair in laws() {
        runner
            .run(&testkit::pair_geom(&spec.sample), |g: PairGeom| {
                let f = pair.eval(&g, &mut (), 0.0).force;
                // (x_i − x_j) × F_i, z component; force horizontal
                let lz = (-g.d).cross(f).z;
                prop_assert!(f.z == 0.0);
                prop_assert!(lz.abs() <= 1e-12 * g.dist * f.length() + f64::MIN_POSITIVE, "L_z = {lz:e}");
                Ok(())
            })
            .unwrap();
    }
}
