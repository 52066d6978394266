//! Per-pair history: created on first touch, kept over rebuilds and storage
//! reordering, reset beyond the cutoff, dropped when the pair leaves the
//! list, keyed symmetrically by stable ids, restorable from a checkpoint.

mod common;

use common::*;
use dryfilm_core::{pair_key, Domain, Material, PairForce, PairGeom, PairOut, Particles, Vec3};
use dryfilm_grid::PairList;
use std::collections::HashMap;

fn two_spheres(gap: f64) -> (Particles, Domain) {
    let mut p = Particles::new();
    let m = Material::silica();
    // ids 0 and 1, stored as [1, 0] after the permute below
    p.push_sphere(Vec3::new(0.2e-6, 0.5e-6, 30e-9), 25e-9, &m, 0).unwrap();
    p.push_sphere(Vec3::new(0.2e-6 + 50e-9 + gap, 0.5e-6, 30e-9), 25e-9, &m, 1).unwrap();
    p.permute(&[1, 0]).unwrap();
    (p, Domain::film(1e-6, 1e-6).unwrap())
}

fn step<P: PairForce>(list: &mut PairList<P::History>, law: &P, p: &Particles, d: &Domain) -> dryfilm_grid::PairStats {
    list.update(p, d, law.cutoff()).unwrap();
    let (mut f, mut t) = (vec![Vec3::ZERO; p.len()], vec![Vec3::ZERO; p.len()]);
    list.accumulate(law, p, d, 1e-9, &mut f, &mut t, false).unwrap()
}

#[test]
fn created_on_first_touch_kept_over_rebuilds_reset_and_dropped() {
    let law = CountSpring { k: 1.0, cutoff: 2e-9 };
    let (mut p, d) = two_spheres(3e-9); // gap 3 nm > cutoff 2 nm, but listed (skin 5 nm)
    let mut list = PairList::<u32>::new(5e-9).unwrap();
    step(&mut list, &law, &p, &d);
    assert_eq!(list.num_pairs(), 1);
    assert_eq!(list.history(0, 1), Some(&0), "listed but untouched: default");
    assert_eq!(list.stored_histories(), 0, "a listed pair out of range stores no history");
    // approach to gap 1 nm (< cutoff): first touch creates it
    let i1 = p.index_of(1).unwrap();
    p.pos_mut()[i1].x -= 2e-9;
    step(&mut list, &law, &p, &d);
    assert_eq!(list.history(0, 1), Some(&1));
    assert_eq!(list.stored_histories(), 1);
    assert_eq!(list.history(1, 0), Some(&1), "key is symmetric");
    step(&mut list, &law, &p, &d);
    assert_eq!(list.history(0, 1), Some(&2));
    // forced rebuilds keep it
    let r = list.rebuilds();
    list.invalidate();
    step(&mut list, &law, &p, &d);
    assert_eq!(list.rebuilds(), r + 1);
    assert_eq!(list.history(0, 1), Some(&3));
    // reordering storage (with or without invalidate) keeps it
    p.permute(&[1, 0]).unwrap();
    step(&mut list, &law, &p, &d);
    assert_eq!(list.rebuilds(), r + 2, "changed storage order must rebuild");
    assert_eq!(list.history(0, 1), Some(&4));
    assert_eq!(list.histories(), vec![(pair_key(0, 1), 4)]);
    // separate beyond the cutoff but within the list: reset to default
    let i1 = p.index_of(1).unwrap();
    p.pos_mut()[i1].x += 2e-9; // gap 3 nm
    step(&mut list, &law, &p, &d);
    assert_eq!(list.history(0, 1), Some(&0));
    assert_eq!(list.stored_histories(), 0, "reset beyond the cutoff frees the slot");
    assert!(list.histories().is_empty());
    // back in range: starts afresh
    p.pos_mut()[i1].x -= 2e-9;
    step(&mut list, &law, &p, &d);
    assert_eq!(list.history(0, 1), Some(&1));
    // leave the list entirely: dropped
    p.pos_mut()[i1].x += 100e-9;
    step(&mut list, &law, &p, &d);
    assert_eq!(list.num_pairs(), 0);
    assert_eq!(list.history(0, 1), None);
    p.pos_mut()[i1].x -= 100e-9;
    step(&mut list, &law, &p, &d);
    assert_eq!(list.history(0, 1), Some(&1), "re-created, not resurrected");
}

/// A law with a range beyond contact (like van der Waals around a contact
/// spring) that counts only the evaluations in contact (gap < 0).
struct TouchCount;
impl PairForce for TouchCount {
    type History = u32;
    fn cutoff(&self) -> f64 {
        2e-9
    }
    fn eval(&self, g: &PairGeom, h: &mut u32, _dt: f64) -> PairOut {
        if g.gap < 0.0 {
            *h += 1;
        }
        PairOut::central(-1e-12 * g.n)
    }
}

#[test]
fn a_pair_in_range_but_not_in_contact_stores_no_history() {
    let law = TouchCount;
    let (mut p, d) = two_spheres(1e-9); // within the 2 nm cutoff, not touching
    let mut list = PairList::<u32>::new(5e-9).unwrap();
    for _ in 0..3 {
        step(&mut list, &law, &p, &d);
    }
    assert_eq!(list.history(0, 1), Some(&0));
    assert_eq!(list.stored_histories(), 0, "the law left the history Default: nothing stored");
    // into contact: the law sets it, and it is stored and kept
    let i1 = p.index_of(1).unwrap();
    p.pos_mut()[i1].x -= 1.5e-9; // gap -0.5 nm
    step(&mut list, &law, &p, &d);
    step(&mut list, &law, &p, &d);
    assert_eq!((list.history(0, 1), list.stored_histories()), (Some(&2), 1));
    // out of contact but in range: the law leaves it as it is, kept
    p.pos_mut()[i1].x += 1.5e-9;
    step(&mut list, &law, &p, &d);
    assert_eq!((list.history(0, 1), list.stored_histories()), (Some(&2), 1));
    // beyond the cutoff: reset and freed
    p.pos_mut()[i1].x += 2e-9;
    step(&mut list, &law, &p, &d);
    assert_eq!((list.history(0, 1), list.stored_histories()), (Some(&0), 0));
}

/// Records which particle the law saw as `i` (species = id) and counts
/// evaluations where that changed: laws must always see a pair from the
/// side of the smaller id.
struct Orientation;
impl PairForce for Orientation {
    type History = [u32; 3]; // [count, species of i + 1, mismatches]
    fn cutoff(&self) -> f64 {
        0.0
    }
    fn eval(&self, g: &PairGeom, h: &mut [u32; 3], _: f64) -> PairOut {
        if h[0] == 0 {
            h[1] = g.i.species as u32 + 1;
        } else if h[1] != g.i.species as u32 + 1 {
            h[2] += 1;
        }
        h[0] += 1;
        PairOut::ZERO
    }
}

#[test]
fn histories_survive_random_permutations_with_orientation() {
    let c = config(11, 400, [16.0, 16.0, 16.0], false, 1.0, 1.5, 0.0, false);
    let mut p = c.particles.clone();
    let d = c.domain;
    let mut list = PairList::<[u32; 3]>::new(0.4).unwrap();
    for _ in 0..3 {
        step(&mut list, &Orientation, &p, &d);
    }
    let before = list.histories();
    assert!(before.len() > 100, "too few contacts: {}", before.len());
    for (key, h) in &before {
        assert_eq!(h[0], 3);
        assert_eq!(h[1], (key >> 32) as u32 + 1, "i must be the smaller id");
        assert_eq!(h[2], 0);
    }
    let mut rng = SeedRng::new(5);
    for round in 0..3 {
        p.permute(&rng.permutation(p.len())).unwrap();
        if round % 2 == 0 {
            list.invalidate();
        }
        let r = list.rebuilds();
        list.update(&p, &d, 0.0).unwrap();
        assert_eq!(list.rebuilds(), r + 1);
        assert_eq!(list.histories(), before.iter().map(|&(k, h)| (k, [h[0] + round, h[1], 0])).collect::<Vec<_>>());
        step(&mut list, &Orientation, &p, &d);
    }
    // still oriented by id after all reorderings
    assert!(list.histories().iter().all(|(k, h)| h[1] == (k >> 32) as u32 + 1 && h[2] == 0 && h[0] == 6));
    // each listed pair's stored history is found by its ids in either order
    let ids = p.ids();
    let pairs: Vec<(usize, usize)> = list.pairs().collect();
    for (i, j) in pairs {
        assert_eq!(list.history(ids[i], ids[j]), list.history(ids[j], ids[i]));
        assert!(list.history(ids[i], ids[j]).is_some());
    }
}

#[test]
fn checkpoint_round_trip_is_bit_identical() {
    let law = CountSpring { k: 2.0, cutoff: 0.1 };
    let c = config(21, 300, [14.0, 14.0, 14.0], false, 1.0, 1.3, 0.0, false);
    let d = c.domain;
    let mut p = c.particles.clone();
    let mut rng = SeedRng::new(8);
    let mut a = PairList::<u32>::new(0.3).unwrap();
    for _ in 0..4 {
        step(&mut a, &law, &p, &d);
        jiggle(&mut p, &d, &mut rng, 0.05);
    }
    // "restart": a fresh list gets the saved histories before its first build
    let saved = a.histories();
    assert!(!saved.is_empty());
    let mut b = PairList::<u32>::new(0.3).unwrap();
    b.set_histories(&saved);
    assert_eq!(b.histories(), saved, "pending histories are reported");
    for _ in 0..4 {
        let run = |l: &mut PairList<u32>| {
            l.update(&p, &d, law.cutoff()).unwrap();
            let (mut f, mut t) = (vec![Vec3::ZERO; p.len()], vec![Vec3::ZERO; p.len()]);
            let st = l.accumulate(&law, &p, &d, 1e-3, &mut f, &mut t, false).unwrap();
            (bits(&f), bits(&t), st)
        };
        assert_eq!(run(&mut a), run(&mut b));
        assert_eq!(a.histories(), b.histories());
        jiggle(&mut p, &d, &mut rng, 0.05);
    }
    // set_histories on a built list replaces everything; later entries win
    let first = a.histories()[0];
    b.set_histories(&[(first.0, 77), (first.0, 78)]);
    assert_eq!(b.histories(), vec![(first.0, 78)]);
    let (x, y) = ((first.0 >> 32) as u32, first.0 as u32);
    assert_eq!(b.history(y, x), Some(&78));
    // pending entries for unlisted pairs are dropped at the next rebuild
    let far = pair_key(0, 1_000_000);
    b.set_histories(&[(far, 5)]);
    assert_eq!(b.histories(), vec![(far, 5)]);
    b.invalidate();
    b.update(&p, &d, law.cutoff()).unwrap();
    assert!(b.histories().is_empty());
}

#[test]
fn zero_sized_history_stores_nothing() {
    let law = PlainSpring { k: 1.0, cutoff: 0.0 };
    let c = config(4, 200, [12.0, 12.0, 12.0], false, 1.0, 1.2, 0.0, false);
    let mut list = PairList::<()>::new(0.3).unwrap();
    let st = step(&mut list, &law, &c.particles, &c.domain);
    assert!(st.contacts > 0);
    assert!(list.histories().is_empty());
    list.set_histories(&[(1, ())]);
    assert!(list.histories().is_empty());
}

#[test]
fn histories_match_a_brute_force_map_under_motion() {
    // long run with rebuilds and reorderings against an id-keyed map
    let law = CountSpring { k: 1.0, cutoff: 0.05 };
    let c = config(33, 250, [13.0, 13.0, 13.0], false, 1.0, 1.4, 0.0, false);
    let d = c.domain;
    let mut p = c.particles.clone();
    let mut list = PairList::<u32>::new(0.25).unwrap();
    let mut reference = Reference::<u32>::new();
    let mut rng = SeedRng::new(3);
    let mut counts: HashMap<u64, u32> = HashMap::new();
    for s in 0..40 {
        step(&mut list, &law, &p, &d);
        reference.step(&law, &p, &d, 1e-9);
        assert_eq!(list.histories(), reference.sorted(), "step {s}");
        for (k, h) in list.histories() {
            counts.insert(k, h);
        }
        jiggle(&mut p, &d, &mut rng, 0.04);
        if s % 7 == 3 {
            p.permute(&rng.permutation(p.len())).unwrap();
        }
    }
    assert!(list.rebuilds() > 5, "rebuilds {}", list.rebuilds());
    assert!(counts.values().any(|&c| c > 10), "some contacts should persist");
}
