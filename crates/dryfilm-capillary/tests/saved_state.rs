//! The lateral force's saved state (`Force::save_state` / `load_state`,
//! what a checkpoint carries): a copy of the law loaded with the state
//! takes the same reuse decisions and gives bitwise the same forces as the
//! law that saved it (the independent expectation: the uninterrupted law);
//! an empty state or one saved under other settings starts with a fresh
//! search; a state of another law, version or a damaged one is a typed
//! error and leaves the law unchanged.

mod common;

use common::*;
use dryfilm_capillary::{LateralCapillary, RECOMMENDED_REBUILD_THRESHOLD};
use dryfilm_core::{BruteForceQuery, Domain, Error, Force, ForceState, Particles, SystemView, Vec3};

fn eval(law: &mut LateralCapillary, p: &Particles, d: &Domain, h: f64) -> Vec<Vec3> {
    let e = env(h);
    let sys = SystemView { particles: p, domain: d, env: &e };
    let q = BruteForceQuery { particles: p, domain: d, ring_width: 2.0 * R };
    let (mut f, mut t) = (vec![Vec3::ZERO; p.len()], vec![Vec3::ZERO; p.len()]);
    let _ = law.needs_query(&sys);
    law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
    f
}

fn bits(f: &[Vec3]) -> Vec<u64> {
    f.iter().flat_map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]).collect()
}

/// Moves every sphere horizontally by up to `amp` [m] (wrapped).
fn jiggle(p: &mut Particles, d: &Domain, amp: f64, rng: &mut Rng) {
    for x in p.pos_mut() {
        *x = d.wrap(*x + Vec3::new(amp * (2.0 * rng.next() - 1.0), amp * (2.0 * rng.next() - 1.0), 0.0));
    }
}

fn reusing() -> LateralCapillary {
    LateralCapillary::paper().with_rebuild_threshold(RECOMMENDED_REBUILD_THRESHOLD).unwrap()
}

/// A law that has served a few evaluations of a jiggling layer, with its system.
fn warmed_up() -> (LateralCapillary, Particles, Domain, Rng) {
    let (mut p, d) = random_layer(120, 0.9e-6, R, R, 0.8, 5);
    let mut law = reusing();
    let mut rng = Rng(9);
    for _ in 0..7 {
        jiggle(&mut p, &d, 2e-3 * R, &mut rng);
        eval(&mut law, &p, &d, R);
    }
    assert!(!law.stats().rebuilt && law.stats().list_age > 1, "the list is being reused: {:?}", law.stats());
    (law, p, d, rng)
}

#[test]
fn a_loaded_copy_takes_the_same_decisions_bit_for_bit() {
    let (mut a, mut p, d, mut rng) = warmed_up();
    let state = a.save_state();
    assert_eq!(state.parts.len(), 1);
    let mut b = reusing();
    // the copy has evaluated another system before (as a rebuilt simulation does at t = 0)
    let (q, dq) = random_layer(30, 0.5e-6, R, R, 1.0, 2);
    eval(&mut b, &q, &dq, R);
    b.load_state(&state).unwrap();
    assert_eq!((b.evaluations(), b.rebuilds(), b.stats()), (a.evaluations(), a.rebuilds(), a.stats()));
    let mut rebuilt = 0;
    for k in 0..40 {
        jiggle(&mut p, &d, 2e-3 * R, &mut rng);
        let (fa, fb) = (eval(&mut a, &p, &d, R), eval(&mut b, &p, &d, R));
        assert!(bits(&fa) == bits(&fb), "evaluation {k}: the forces differ");
        assert_eq!(a.stats(), b.stats(), "evaluation {k}");
        rebuilt += usize::from(a.stats().rebuilt);
    }
    assert!(rebuilt > 0 && rebuilt < 40, "both reuse and fresh searches were exercised: {rebuilt}");
    assert_eq!((a.evaluations(), a.rebuilds()), (b.evaluations(), b.rebuilds()));
    // the state itself round-trips: saved again, it is the same
    assert_eq!(a.save_state(), b.save_state());
}

#[test]
fn an_empty_state_or_other_settings_start_afresh() {
    let (mut a, mut p, d, mut rng) = warmed_up();
    let state = a.save_state();
    jiggle(&mut p, &d, 1e-4 * R, &mut rng);
    let fa = eval(&mut a, &p, &d, R);
    assert!(!a.stats().rebuilt);
    // an empty state (a checkpoint of file format 1): a fresh search, which
    // gives the forces of an exact law (δ_β = 0) on this state
    let mut b = reusing();
    eval(&mut b, &p, &d, R);
    b.load_state(&ForceState::empty()).unwrap();
    let fb = eval(&mut b, &p, &d, R);
    assert!(b.stats().rebuilt);
    let exact = eval(&mut LateralCapillary::paper(), &p, &d, R);
    assert!(bits(&fb) == bits(&exact));
    assert!(bits(&fa) != bits(&fb), "the reused β differs from a fresh search");
    // a state saved under another δ_β: the list is dropped, the counters kept
    let mut c = LateralCapillary::paper().with_rebuild_threshold(0.05).unwrap();
    c.load_state(&state).unwrap();
    assert_eq!(c.evaluations(), 7);
    eval(&mut c, &p, &d, R);
    assert!(c.stats().rebuilt);
}

#[test]
fn foreign_or_damaged_states_are_typed_errors_and_change_nothing() {
    let (a, p, d, _) = warmed_up();
    let state = a.save_state();
    let mut law = reusing();
    let before = law.save_state();
    let mut other = state.clone();
    other.parts[0].law = "my-crate::MyForce".into();
    let e = law.load_state(&other).unwrap_err();
    assert!(matches!(&e, Error::Mismatch { .. }) && e.to_string().contains("my-crate::MyForce"), "{e}");
    let mut newer = state.clone();
    newer.parts[0].version = 99;
    let e = law.load_state(&newer).unwrap_err().to_string();
    assert!(e.contains("version 99"), "{e}");
    let mut cut = state.clone();
    let len = cut.parts[0].data.len();
    cut.parts[0].data.truncate(len / 2);
    assert!(matches!(law.load_state(&cut), Err(Error::Malformed { .. })));
    let mut longer = state.clone();
    longer.parts[0].data.push(0);
    assert!(matches!(law.load_state(&longer), Err(Error::Malformed { .. })));
    let mut two = state.clone();
    two.parts.push(two.parts[0].clone());
    assert!(matches!(law.load_state(&two), Err(Error::Malformed { .. })));
    assert_eq!(law.save_state(), before, "unchanged by the refused states");
    // a damaged but decodable state (a link to a sphere beyond the list): every
    // single-byte change of the data either decodes to a consistent state, or is
    // refused; none makes an evaluation panic
    for k in (0..len).step_by(7) {
        let mut s = state.clone();
        s.parts[0].data[k] ^= 0x5a;
        let mut l = reusing();
        if l.load_state(&s).is_ok() {
            let _ = eval(&mut l, &p, &d, R);
        }
    }
}
