//! Visibility-list reuse: δ_β = 0 and fresh searches are bitwise the
//! pre-reuse code; reused evaluations equal an independent recomputation
//! from the cached β; momentum; forced rebuilds (protrusion set, storage
//! order, age cap, non-finite positions); thresholds; determinism.

mod common;

use common::*;
use dryfilm_capillary::{LateralCapillary, LateralLaw, Screening, RECOMMENDED_REBUILD_THRESHOLD};
use dryfilm_core::{BruteForceQuery, Domain, Force, Particles, SystemView, Vec3};

/// FNV-1a over the bits of the force components.
fn fnv(f: &[Vec3]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for v in f {
        for x in [v.x, v.y, v.z] {
            for b in x.to_bits().to_le_bytes() {
                h ^= b as u64;
                h = h.wrapping_mul(0x100_0000_01b3);
            }
        }
    }
    h
}

/// One evaluation of `law` as it stands (the list is kept), ring width 2r.
fn eval(law: &mut LateralCapillary, p: &Particles, d: &Domain, h: f64) -> Vec<Vec3> {
    let e = env(h);
    let sys = SystemView { particles: p, domain: d, env: &e };
    let q = BruteForceQuery { particles: p, domain: d, ring_width: 2.0 * R };
    let (mut f, mut t) = (vec![Vec3::ZERO; p.len()], vec![Vec3::ZERO; p.len()]);
    law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
    assert!(t.iter().all(|t| *t == Vec3::ZERO));
    f
}

fn exact() -> LateralCapillary {
    LateralCapillary::paper().with_rebuild_threshold(0.0).unwrap()
}

/// The paper's law with the recommended visibility-list reuse.
fn reusing() -> LateralCapillary {
    LateralCapillary::paper().with_rebuild_threshold(RECOMMENDED_REBUILD_THRESHOLD).unwrap()
}

/// Moves every sphere horizontally by up to `amp` [m] in x and y (wrapped).
fn jiggle(p: &mut Particles, d: &Domain, amp: f64, rng: &mut Rng) {
    for x in p.pos_mut() {
        *x = d.wrap(*x + Vec3::new(amp * (2.0 * rng.next() - 1.0), amp * (2.0 * rng.next() - 1.0), 0.0));
    }
}

/// The force recomputed from the law's cached pairs, the current charges
/// and minimum-image separations: F_i += 2πγQ_iQ_jβ_i g(L̂)/L̂ d, F_j −= …β_j.
fn from_cached_pairs(law: &LateralCapillary, p: &Particles, d: &Domain, h: f64) -> Vec<Vec3> {
    let prm = *law.params();
    let (pos, rad) = (p.pos(), p.radius());
    let mut f = vec![Vec3::ZERO; p.len()];
    for s in law.screened_pairs() {
        let (i, j) = (s.i, s.j);
        let dd = d.min_image(pos[j] - pos[i]).truncate().extend(0.0);
        let l = dd.length();
        let qi = prm.charge(h, pos[i].z, rad[i]);
        let qj = prm.charge(h, pos[j].z, rad[j]);
        // pair_force: magnitude 2πγQ_iQ_j g(L̂) L/L̂, along d/L
        let m = law.pair_force(qi, qj, l, rad[i], rad[j]);
        let unit = if l > 0.0 { dd / l } else { Vec3::ZERO };
        f[i] += s.beta_i * m * unit;
        f[j] -= s.beta_j * m * unit;
    }
    f
}

fn sum_abs(f: &[Vec3]) -> f64 {
    f.iter().map(|v| v.length()).sum()
}

#[test]
fn zero_threshold_and_fresh_searches_are_bitwise_the_pre_reuse_code() {
    // hashes of the forces computed by the code before visibility-list reuse existed
    let want = [0xd5e1_030e_c4d3_7cf1u64, 0xf0e4_d189_00f0_ad90, 0xb6bb_7648_5896_710f];
    let (p, d) = random_layer(150, 1.0e-6, R, R, 0.8, 7);
    let (p2, d2) = random_layer(120, 0.9e-6, R, 2.0 * R, 0.7, 3);
    let bessel = LateralLaw::BesselK1 { q: 1e7 };
    for delta in [0.0, RECOMMENDED_REBUILD_THRESHOLD, 0.3] {
        let mk = || LateralCapillary::paper().with_rebuild_threshold(delta).unwrap();
        // a fresh law: its first evaluation is a fresh search
        let a = forces(&mut mk(), &p, &d, R, 2.0 * R);
        let b = forces(&mut mk().with_screening(Screening::OneSided), &p, &d, R, 2.0 * R);
        let c = forces(&mut mk().with_law(bessel).unwrap(), &p2, &d2, 2.0 * R, 3.0 * R);
        assert_eq!([fnv(&a), fnv(&b), fnv(&c)], want, "δ_β = {delta} r");
    }
    // δ_β = 0 keeps no state: every evaluation of a moving system is the fresh one
    let mut law = exact();
    let mut q = p.clone();
    let mut rng = Rng(1);
    for _ in 0..5 {
        jiggle(&mut q, &d, 1e-4 * R, &mut rng);
        let f = eval(&mut law, &q, &d, R);
        assert!(law.stats().rebuilt && law.stats().list_age == 0 && law.screened_pairs().len() == 0);
        assert_eq!(fnv(&f), fnv(&eval(&mut exact(), &q, &d, R)));
    }
    assert_eq!((law.evaluations(), law.rebuilds()), (5, 5));
}

#[test]
fn reused_forces_equal_the_recomputation_from_the_cached_beta() {
    for (screening, law_kind) in [
        (Screening::Symmetric, LateralLaw::InverseDistance),
        (Screening::OneSided, LateralLaw::InverseDistance),
        (Screening::Symmetric, LateralLaw::BesselK1 { q: 1.0 / (20.0 * R) }),
    ] {
        let (mut p, d) = random_layer(150, 1.0e-6, R, R, 0.8, 7);
        let mut law = LateralCapillary::paper()
            .with_screening(screening)
            .with_law(law_kind)
            .unwrap()
            .with_rebuild_threshold(0.05)
            .unwrap();
        let mut h = R;
        let f0 = eval(&mut law, &p, &d, h);
        let scale = sum_abs(&f0);
        assert!(law.stats().rebuilt && law.screened_pairs().len() > 0);
        let mut rng = Rng(5);
        let mut reused = 0;
        for step in 0..20 {
            // small moves (1e-3 r per step: 20 steps stay below δ_β = 0.05 r) and a sinking interface
            jiggle(&mut p, &d, 1e-3 * R, &mut rng);
            h -= 0.002 * R;
            let f = eval(&mut law, &p, &d, h);
            let st = law.stats();
            assert!(!st.rebuilt, "{screening:?} step {step}: rebuilt");
            reused += 1;
            assert_eq!(st.list_age, step as u64 + 2);
            let g = from_cached_pairs(&law, &p, &d, h);
            for i in 0..p.len() {
                assert!(
                    (f[i] - g[i]).length() <= 1e-12 * scale,
                    "{screening:?} step {step}, sphere {i}: {} vs {}",
                    f[i],
                    g[i]
                );
            }
            // and it differs from the fresh search (β is frozen), but not by much
            let e = eval(&mut exact(), &p, &d, h);
            assert!(f.iter().zip(&e).any(|(a, b)| a != b));
        }
        assert_eq!(reused, 20);
        assert_eq!((law.evaluations(), law.rebuilds()), (21, 1));
    }
}

#[test]
fn a_rebuild_gives_the_fresh_forces_exactly() {
    let (mut p, d) = random_layer(150, 1.0e-6, R, R, 0.8, 7);
    let mut law = LateralCapillary::paper().with_rebuild_threshold(0.05).unwrap();
    eval(&mut law, &p, &d, R);
    let mut rng = Rng(9);
    let mut rebuilds = 0;
    for _ in 0..40 {
        jiggle(&mut p, &d, 0.01 * R, &mut rng);
        let f = eval(&mut law, &p, &d, R);
        if law.stats().rebuilt {
            rebuilds += 1;
            assert_eq!(law.stats().list_age, 1);
            assert_eq!(fnv(&f), fnv(&eval(&mut exact(), &p, &d, R)));
        }
    }
    assert!(rebuilds >= 3, "{rebuilds} rebuilds");
    assert_eq!(law.rebuilds(), rebuilds + 1);
    // age cap: a fresh search every third evaluation, even at rest
    let mut law = reusing().with_max_list_age(3).unwrap();
    let rebuilt: Vec<bool> = (0..7).map(|_| (eval(&mut law, &p, &d, R), law.stats().rebuilt).1).collect();
    assert_eq!(rebuilt, [true, false, false, true, false, false, true]);
}

#[test]
fn threshold_is_a_horizontal_displacement_of_delta_times_the_smallest_radius() {
    let (p0, d) = random_layer(60, 0.8e-6, R, R, 1.0, 2);
    for delta in [0.01, 0.05, 0.2] {
        let thr = delta * R;
        for (k, dist, z, rebuild) in [
            (3, 0.999 * thr, None, false),
            (3, 1.001 * thr, None, true),
            // vertical moves do not change β (projection), as long as the sphere protrudes
            (4, 0.0, Some(R), false),
        ] {
            let mut law = LateralCapillary::paper().with_rebuild_threshold(delta).unwrap();
            eval(&mut law, &p0, &d, R);
            let mut p = p0.clone();
            let x = &mut p.pos_mut()[k];
            *x = d.wrap(*x + Vec3::new(0.6 * dist, -0.8 * dist, 0.0));
            x.z = z.unwrap_or(x.z);
            eval(&mut law, &p, &d, R);
            assert_eq!(law.stats().rebuilt, rebuild, "δ = {delta}, move {dist:e}, z {z:?}");
        }
    }
    // crossing the periodic boundary is a small move, not a jump by a period
    let (mut p, d) =
        (spheres(&[Vec3::new(1e-12, 0.5e-6, R), Vec3::new(0.3e-6, 0.5e-6, R)], R), Domain::film(1e-6, 1e-6).unwrap());
    let mut law = reusing();
    let f0 = eval(&mut law, &p, &d, R);
    p.pos_mut()[0] = d.wrap(p.pos()[0] - Vec3::new(2e-12, 0.0, 0.0));
    let f = eval(&mut law, &p, &d, R);
    assert!(!law.stats().rebuilt);
    assert!((f[0] - f0[0]).length() < 1e-4 * f0[0].length());
    // and so is an unwrapped shift by whole periods
    p.pos_mut()[1] += Vec3::new(3.0e-6, -1.0e-6, 0.0);
    eval(&mut law, &p, &d, R);
    assert!(!law.stats().rebuilt);
}

#[test]
fn a_sphere_leaving_or_reaching_the_interface_forces_a_rebuild() {
    let h = 2.0 * R;
    let (p0, d) = random_layer(100, 0.9e-6, R, h, 1.0, 4);
    let mut law = reusing();
    let f0 = eval(&mut law, &p0, &d, h);
    let k = (0..p0.len()).max_by(|&a, &b| f0[a].length().total_cmp(&f0[b].length())).unwrap();
    assert!(law.screened_pairs().any(|s| s.i == k || s.j == k));
    // sink sphere k below the interface: no horizontal move
    let mut p = p0.clone();
    p.pos_mut()[k].z = h - 1.2 * R;
    let f = eval(&mut law, &p, &d, h);
    assert!(law.stats().rebuilt);
    assert_eq!(f[k], Vec3::ZERO);
    assert!(law.screened_pairs().all(|s| s.i != k && s.j != k));
    assert_eq!(fnv(&f), fnv(&eval(&mut exact(), &p, &d, h)));
    // it stays out while reused
    let f = eval(&mut law, &p, &d, h);
    assert!(!law.stats().rebuilt);
    assert_eq!(f[k], Vec3::ZERO);
    // back at the interface: takes part at once
    let f = eval(&mut law, &p0, &d, h);
    assert!(law.stats().rebuilt);
    assert_eq!(fnv(&f), fnv(&f0));
    // the interface sinks below everyone: no force, no list; then back
    let f = eval(&mut law, &p0, &d, -3.0 * R);
    assert_eq!(f, vec![Vec3::ZERO; p0.len()]);
    assert_eq!(law.screened_pairs().len(), 0);
    eval(&mut law, &p0, &d, h);
    assert!(law.stats().rebuilt);
}

#[test]
fn momentum_is_conserved_while_reusing() {
    for seed in 0..4u64 {
        let (mut p, d) = random_layer(120, 0.9e-6, R, 2.0 * R, 0.7, seed);
        // keep the protrusion set: move horizontally only
        let mut law = LateralCapillary::paper().with_rebuild_threshold(0.2).unwrap();
        let mut rng = Rng(seed + 100);
        for _ in 0..10 {
            let f = eval(&mut law, &p, &d, 2.0 * R);
            let sum: Vec3 = f.iter().copied().sum();
            let abs = sum_abs(&f);
            assert!(abs > 0.0);
            assert!(sum.length() <= 1e-12 * abs, "seed {seed}: |ΣF|/Σ|F| = {:e}", sum.length() / abs);
            jiggle(&mut p, &d, 0.005 * R, &mut rng);
        }
        assert!(law.rebuilds() < law.evaluations());
        for s in law.screened_pairs() {
            assert_eq!(s.beta_i, s.beta_j);
            assert!(s.beta_i > 0.0 && s.beta_i <= 1.0);
        }
    }
}

#[test]
fn storage_order_box_radius_and_parameters_invalidate_the_list() {
    let (p, d) = random_layer(80, 0.8e-6, R, R, 1.0, 6);
    let mut law = reusing();
    eval(&mut law, &p, &d, R);
    eval(&mut law, &p, &d, R);
    assert!(!law.stats().rebuilt);
    // a permutation of storage
    let mut q = p.clone();
    let perm: Vec<usize> = (0..p.len()).rev().collect();
    q.permute(&perm).unwrap();
    eval(&mut law, &q, &d, R);
    assert!(law.stats().rebuilt);
    // another box
    eval(&mut law, &q, &Domain::film(0.81e-6, 0.8e-6).unwrap(), R);
    assert!(law.stats().rebuilt);
    // another radius
    let mut pos = p.pos().to_vec();
    pos.truncate(40);
    let small = spheres(&pos, R);
    eval(&mut law, &small, &d, R);
    let big = spheres(&pos, 1.01 * R);
    eval(&mut law, &big, &d, R);
    assert!(law.stats().rebuilt);
    // explicit invalidation
    law.invalidate();
    eval(&mut law, &big, &d, R);
    assert!(law.stats().rebuilt);
    // a non-finite position rebuilds (and is not hidden by the list)
    let mut bad = big.clone();
    bad.pos_mut()[0].x = f64::NAN;
    eval(&mut law, &bad, &d, R);
    assert!(law.stats().rebuilt);
}

#[test]
fn reuse_is_deterministic() {
    let run = |law: &mut LateralCapillary| {
        let (mut p, d) = random_layer(120, 0.9e-6, R, R, 1.0, 8);
        let mut rng = Rng(77);
        let mut hashes = Vec::new();
        for _ in 0..30 {
            hashes.push(fnv(&eval(law, &p, &d, R)));
            jiggle(&mut p, &d, 0.01 * R, &mut rng);
        }
        hashes
    };
    let mk = || LateralCapillary::paper().with_rebuild_threshold(0.05).unwrap();
    let mut a = mk();
    let first = run(&mut a);
    assert!(a.rebuilds() > 1 && a.rebuilds() < 30);
    assert_eq!(run(&mut mk()), first);
}

#[test]
fn builder_errors_are_typed() {
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let e = LateralCapillary::paper().with_rebuild_threshold(bad).unwrap_err().to_string();
        assert!(e.contains("rebuild threshold"), "{e}");
    }
    let e = LateralCapillary::paper().with_max_list_age(0).unwrap_err().to_string();
    assert!(e.contains("list age"), "{e}");
    // reuse is off by default
    let law = LateralCapillary::paper();
    assert_eq!((law.rebuild_threshold(), law.max_list_age()), (0.0, u64::MAX));
    assert_eq!(reusing().rebuild_threshold(), RECOMMENDED_REBUILD_THRESHOLD);
}

/// `will_search` announces exactly the evaluations that search: its answer
/// before each evaluation equals the `rebuilt` flag of that evaluation.
/// `needs_query` takes the same decisions and asks the engine for no grid
/// (the law searches its own).
#[test]
fn will_search_announces_the_searches() {
    let (mut p, d) = random_layer(120, 30.0 * R, R, R, 0.8, 7);
    let mut rng = Rng(3);
    let ask = |law: &mut LateralCapillary, p: &Particles| {
        let e = env(R);
        let sys = SystemView { particles: p, domain: &d, env: &e };
        let search = law.will_search(&sys);
        assert!(!law.needs_query(&sys), "no engine grid");
        assert_eq!(law.will_search(&sys), search, "needs_query took the same decision");
        search
    };
    let mut law = reusing();
    let (mut searches, mut reuses) = (0, 0);
    for step in 0..60 {
        // small moves (most steps reuse), a large one now and then
        let amp = if step % 20 == 19 { 0.1 * R } else { 0.002 * R };
        jiggle(&mut p, &d, amp, &mut rng);
        let announced = ask(&mut law, &p);
        assert_eq!(ask(&mut law, &p), announced, "asking twice changes nothing");
        eval(&mut law, &p, &d, R);
        assert_eq!(announced, law.stats().rebuilt, "step {step}");
        if announced {
            searches += 1;
        } else {
            reuses += 1;
        }
    }
    assert!(searches >= 3 && reuses >= 30, "both kinds occur: {searches} searches, {reuses} reuses");
    // exact screening searches every time; fewer than two protruding spheres never
    let mut ex = exact();
    assert!(ask(&mut ex, &p));
    let (low, _) = random_layer(20, 30.0 * R, R, R, 0.0, 9);
    assert!(!ask(&mut reusing(), &low) && !ask(&mut exact(), &low));
}

/// The list a fresh search leaves holds every visible pair once, i < j,
/// with the one-sided β of both sides as the single-sphere search
/// (`visible_from`, its own path) finds them: β_ij and β_ji, 0 for a side
/// that does not see the other (one-sided screening), and their mean for
/// both sides (symmetric screening); the separation is x_j − x_i.
#[test]
fn the_list_holds_both_one_sided_ratios_of_every_visible_pair() {
    // layers of one and of several search blocks (16 protruding spheres per
    // block), 80 % protruding: pairs seen from both sides and from one only
    let mut one_sided_total = 0;
    for (n, side, seed) in [(12, 0.5e-6, 4), (150, 1.0e-6, 7), (300, 1.2e-6, 11)] {
        let (p, d) = random_layer(n, side, R, R, 0.8, seed);
        let e = env(R);
        let sys = SystemView { particles: &p, domain: &d, env: &e };
        let q = BruteForceQuery { particles: &p, domain: &d, ring_width: 2.0 * R };
        let mut single = exact();
        let mut seen = std::collections::HashMap::new();
        let mut out = Vec::new();
        for i in 0..p.len() {
            single.visible_from(&sys, &q, i, &mut out).unwrap();
            for v in &out {
                seen.insert((i, v.index), (v.beta, v.separation));
            }
        }
        let one_sided = seen.keys().filter(|(i, j)| !seen.contains_key(&(*j, *i))).count();
        assert!(!seen.is_empty());
        for screening in [Screening::OneSided, Screening::Symmetric] {
            let mut law = reusing().with_screening(screening);
            eval(&mut law, &p, &d, R);
            let pairs: Vec<_> = law.screened_pairs().collect();
            let mut listed = std::collections::HashSet::new();
            for s in &pairs {
                assert!(s.i < s.j && listed.insert((s.i, s.j)), "{n}: pair ({}, {}) twice or unordered", s.i, s.j);
                let b_ij = seen.get(&(s.i, s.j)).map_or(0.0, |x| x.0);
                let b_ji = seen.get(&(s.j, s.i)).map_or(0.0, |x| x.0);
                let want = match screening {
                    Screening::OneSided => (b_ij, b_ji),
                    Screening::Symmetric => (0.5 * (b_ij + b_ji), 0.5 * (b_ij + b_ji)),
                };
                assert_eq!((s.beta_i, s.beta_j), want, "{n} {screening:?}: pair ({}, {})", s.i, s.j);
                let sep = seen.get(&(s.i, s.j)).map_or_else(|| -seen[&(s.j, s.i)].1, |x| x.1);
                assert_eq!((s.separation.x, s.separation.y), (sep.x, sep.y), "{n}: separation ({}, {})", s.i, s.j);
            }
            // every visible pair is listed
            for (i, j) in seen.keys() {
                assert!(listed.contains(&((*i).min(*j), (*i).max(*j))), "{n}: ({i}, {j}) not listed");
            }
            assert_eq!(pairs.len(), (seen.len() + one_sided) / 2, "{n}: each unordered pair once");
        }
        one_sided_total += one_sided;
    }
    assert!(one_sided_total > 0, "some pairs are seen from one side only");
}
