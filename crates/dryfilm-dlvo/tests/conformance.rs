//! The core test kit on every law (Newton 3, angular momentum, rotation,
//! translation, periodic images, F = −∇U by finite differences, finiteness
//! from deep overlap through contact to beyond the cutoff, exact zero
//! beyond the cutoff, dt = 0). Gaps are sampled from −30 nm (overlap) to
//! beyond each law's cutoff; radii 10–100 nm; three species.

use dryfilm_core::testkit::{assert_pair_law, assert_wall_law, LawSpec, SampleSpec};
use dryfilm_core::units::{mV, nm};
use dryfilm_dlvo::*;

/// Spec with gaps from −30 nm to `gap_max` [m] and three species.
fn spec(gap_max: f64) -> LawSpec {
    LawSpec {
        sample: SampleSpec { gap: (nm(-30.0), gap_max), species: 3, ..SampleSpec::default() },
        ..LawSpec::default()
    }
}

fn species_dl() -> DoubleLayer {
    DoubleLayer::with_species_zeta(Electrolyte::paper(), &[mV(-50.0), mV(-20.0), mV(40.0)]).unwrap()
}
fn species_dl_wall() -> DoubleLayerWall {
    DoubleLayerWall::with_species_zeta(Electrolyte::paper(), &[mV(-50.0), mV(-20.0), mV(40.0)], mV(-60.0)).unwrap()
}
fn salty() -> Electrolyte {
    Electrolyte::paper().with_concentration(0.1).unwrap()
}

#[test]
fn double_layer_pair() {
    println!("{}", assert_pair_law(&DoubleLayer::paper(), &spec(nm(90.0))));
}
#[test]
fn double_layer_pair_species() {
    assert_pair_law(&species_dl(), &spec(nm(90.0)));
}
#[test]
fn double_layer_pair_high_salt() {
    assert_pair_law(&DoubleLayer::new(salty(), mV(-50.0)).unwrap(), &spec(nm(12.0)));
}
#[test]
fn van_der_waals_small_gap_pair() {
    println!("{}", assert_pair_law(&VanDerWaals::paper(), &spec(nm(20.0))));
}
#[test]
fn van_der_waals_hamaker_pair() {
    assert_pair_law(&VanDerWaals::paper().with_form(VdwForm::Hamaker), &spec(nm(20.0)));
}
#[test]
fn dlvo_pair_tuple() {
    assert_pair_law(&(species_dl(), VanDerWaals::new(1e-19, nm(0.4), VdwForm::Hamaker).unwrap()), &spec(nm(90.0)));
}
#[test]
fn double_layer_wall() {
    println!("{}", assert_wall_law(&DoubleLayerWall::paper(), &spec(nm(90.0))));
}
#[test]
fn double_layer_wall_species() {
    assert_wall_law(&species_dl_wall(), &spec(nm(90.0)));
}
#[test]
fn van_der_waals_small_gap_wall() {
    assert_wall_law(&VanDerWaalsWall::paper(), &spec(nm(20.0)));
}
#[test]
fn van_der_waals_hamaker_wall() {
    assert_wall_law(&VanDerWaalsWall::paper().with_form(VdwForm::Hamaker), &spec(nm(20.0)));
}
#[test]
fn dlvo_wall_tuple() {
    assert_wall_law(&paper_wall(), &spec(nm(90.0)));
}
