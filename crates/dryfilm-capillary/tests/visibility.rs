//! Visible ratio β (Fig. 3): hiding, analytic overlaps, hexagonal shells,
//! invariance under periodic images, storage order and ring width;
//! momentum conservation and pairwise Newton 3.

mod common;

use common::*;
use dryfilm_capillary::{LateralCapillary, LateralLaw, Screening};
use dryfilm_core::{Domain, Vec3};
use std::f64::consts::PI;

fn beta_of(v: &[dryfilm_capillary::Visible], j: usize) -> f64 {
    v.iter().find(|v| v.index == j).map_or(0.0, |v| v.beta)
}

/// i at the centre of a 2 µm box; spheres at (distance, bearing) from i, all on the substrate under h = r.
fn scene(others: &[(f64, f64)]) -> (dryfilm_core::Particles, Domain) {
    let c = Vec3::new(1e-6, 1e-6, R);
    let mut pos = vec![c];
    for &(l, b) in others {
        pos.push(c + Vec3::new(l * b.cos(), l * b.sin(), 0.0));
    }
    (spheres(&pos, R), Domain::film(2e-6, 2e-6).unwrap())
}

#[test]
fn sphere_behind_a_nearer_one_is_hidden() {
    for bearing in [0.0, 0.7, PI, -PI + 1e-3, 2.5] {
        let (p, d) = scene(&[(3.0 * R, bearing), (6.0 * R, bearing)]);
        let v = visible(&mut LateralCapillary::paper(), &p, &d, R, 2.0 * R, 0);
        assert_eq!(v.len(), 1, "bearing {bearing}: {v:?}");
        assert_eq!(v[0].index, 1);
        assert_eq!(v[0].beta, 1.0);
        assert_eq!(beta_of(&v, 2), 0.0);
    }
}

#[test]
fn half_offset_gives_the_analytic_overlap() {
    let (l1, l2) = (3.0 * R, 6.0 * R);
    let a1 = (R / l1).asin();
    let a2 = (R / l2).asin();
    // j's centre on the edge of m's interval: half hidden; a quarter further: a quarter hidden.
    // Each case also rotated so that the intervals straddle the ±π seam.
    let mut worst = 0.0f64;
    for rot in [0.0, 0.3, PI - a1, PI - 0.5 * a1, -PI + 0.2 * a1, PI] {
        for (offset, want) in [(a1, 0.5), (-a1, 0.5), (a1 + 0.5 * a2, 0.75), (a1 - 0.5 * a2, 0.25)] {
            let (p, d) = scene(&[(l1, rot), (l2, rot + offset)]);
            let v = visible(&mut LateralCapillary::paper(), &p, &d, R, 2.0 * R, 0);
            let b = beta_of(&v, 2);
            worst = worst.max((b - want).abs());
            assert!((b - want).abs() < 1e-12, "rotation {rot}, offset {offset}: β = {b}, want {want}");
            assert_eq!(beta_of(&v, 1), 1.0);
        }
    }
    eprintln!("half-offset: worst |β − analytic| = {worst:e}");
}

#[test]
fn equal_distance_spheres_do_not_hide_each_other() {
    // two spheres at the same distance whose intervals overlap (they overlap physically):
    // both fully visible, by the equal-distance rule
    let l = 4.0 * R;
    let (p, d) = scene(&[(l, 0.0), (l, 0.5 * (R / l).asin())]);
    let v = visible(&mut LateralCapillary::paper(), &p, &d, R, 2.0 * R, 0);
    assert_eq!((beta_of(&v, 1), beta_of(&v, 2)), (1.0, 1.0));
}

#[test]
fn second_shell_of_a_hexagonal_monolayer_is_hidden() {
    let (p, d) = hex_monolayer(12, 12, R);
    let n = p.len();
    let mut law = LateralCapillary::paper();
    for i in 0..n {
        let v = visible(&mut law, &p, &d, R, 2.0 * R, i);
        assert_eq!(v.len(), 6, "sphere {i}: {v:?}");
        for s in &v {
            assert_eq!(s.beta, 1.0);
            assert!((s.distance / (2.0 * R) - 1.0).abs() < 1e-12);
        }
    }
    // each first-shell sphere subtends exactly 60°
    assert!((2.0 * (R / (2.0 * R)).asin() - PI / 3.0).abs() < 1e-15);
    let f = forces(&mut law, &p, &d, R, 2.0 * R);
    let st = law.stats();
    assert_eq!((st.protruding, st.visible_pairs, st.closed_horizons), (n, 6 * n, n));
    // by symmetry no net force; compare with one pair's force
    let pair = law.pair_force(0.5 * R, 0.5 * R, 2.0 * R, R, R);
    eprintln!("hex monolayer: max |F| / pair force = {:e}", max_norm(&f) / pair);
    assert!(max_norm(&f) < 1e-12 * pair, "max |F| = {:e} vs pair {pair:e}", max_norm(&f));
}

#[test]
fn non_protruding_spheres_take_no_part() {
    // a submerged sphere between i and j does not hide j, and feels nothing
    let h = 3.0 * R;
    let c = Vec3::new(1e-6, 1e-6, h - 0.5 * R);
    let pos = [c, c + Vec3::new(6.0 * R, 0.0, 0.0), Vec3::new(c.x + 3.0 * R, c.y, h - 1.2 * R)];
    let p = spheres(&pos, R);
    let d = Domain::film(2e-6, 2e-6).unwrap();
    let mut law = LateralCapillary::paper();
    let v = visible(&mut law, &p, &d, h, 2.0 * R, 0);
    assert_eq!(v.len(), 1);
    assert_eq!((v[0].index, v[0].beta), (1, 1.0));
    let f = forces(&mut law, &p, &d, h, 2.0 * R);
    assert_eq!(f[2], Vec3::ZERO);
    assert!(visible(&mut law, &p, &d, h, 2.0 * R, 2).is_empty());
    // Q = 0 at the capture height (h − r cos θ): no force (to rounding), but it still protrudes and hides
    assert!(f[0].length() < 1e-12 * law.pair_force(0.5 * R, 0.5 * R, 6.0 * R, R, R));
    let pos = [
        c - Vec3::new(0.0, 0.0, 0.3 * R),
        c + Vec3::new(6.0 * R, 0.0, -0.3 * R),
        pos[1] - Vec3::new(3.0 * R, 0.0, 0.0),
    ];
    let p = spheres(&pos, R);
    let v = visible(&mut law, &p, &d, h, 2.0 * R, 0);
    assert_eq!(beta_of(&v, 1), 0.0);
}

#[test]
fn max_radius_limits_the_search() {
    let (p, d) = scene(&[(12.0 * R, 0.0)]);
    let mut law = LateralCapillary::paper().with_max_radius(10.0 * R).unwrap();
    assert_eq!(forces(&mut law, &p, &d, R, 2.0 * R), vec![Vec3::ZERO; 2]);
    let mut law = LateralCapillary::paper().with_max_radius(13.0 * R).unwrap();
    assert!(forces(&mut law, &p, &d, R, 2.0 * R)[0].x > 0.0);
    // the default is half the shorter box side, and a user value is capped there
    assert_eq!(law.effective_max_radius(2e-6, 1e-6), 13.0 * R);
    assert_eq!(LateralCapillary::paper().effective_max_radius(2e-6, 1e-6), 0.5e-6);
    assert_eq!(LateralCapillary::paper().with_max_radius(1.0).unwrap().effective_max_radius(2e-6, 1e-6), 0.5e-6);
}

fn bits(v: &[dryfilm_capillary::Visible], ids: &[u32]) -> Vec<(u32, u64)> {
    let mut out: Vec<(u32, u64)> = v.iter().map(|s| (ids[s.index], s.beta.to_bits())).collect();
    out.sort();
    out
}

#[test]
fn identical_for_storage_orders_ring_widths_and_periodic_images() {
    let (p, d) = random_layer(150, 1.0e-6, R, R, 0.8, 7);
    let n = p.len();
    let mut law = LateralCapillary::paper();
    let f0 = forces(&mut law, &p, &d, R, 2.0 * R);
    let scale = max_norm(&f0);
    assert!(scale > 0.0);
    // β bitwise equal for other ring widths and storage orders
    let reference: Vec<_> = (0..n).map(|i| bits(&visible(&mut law, &p, &d, R, 2.0 * R, i), p.ids())).collect();
    for w in [0.3 * R, 5.0 * R, 40.0 * R] {
        for i in (0..n).step_by(7) {
            assert_eq!(bits(&visible(&mut law, &p, &d, R, w, i), p.ids()), reference[i], "ring width {w}");
        }
        let f = forces(&mut law, &p, &d, R, w);
        for i in 0..n {
            assert!((f[i] - f0[i]).length() <= 1e-12 * scale);
        }
    }
    let mut perm: Vec<usize> = (0..n).collect();
    let mut rng = Rng(3);
    for k in (1..n).rev() {
        perm.swap(k, (rng.next() * (k + 1) as f64) as usize);
    }
    let mut q = p.clone();
    q.permute(&perm).unwrap();
    let fq = forces(&mut law, &q, &d, R, 2.0 * R);
    for (k, &old) in perm.iter().enumerate() {
        assert_eq!(bits(&visible(&mut law, &q, &d, R, 2.0 * R, k), q.ids()), reference[old]);
        assert!((fq[k] - f0[old]).length() <= 1e-12 * scale, "storage order: {} vs {}", fq[k], f0[old]);
    }
    // one-sided mode: bitwise identical forces for any storage order
    let mut one = LateralCapillary::paper().with_screening(Screening::OneSided);
    let g0 = forces(&mut one, &p, &d, R, 2.0 * R);
    let gq = forces(&mut one, &q, &d, R, 2.0 * R);
    for (k, &old) in perm.iter().enumerate() {
        assert_eq!(gq[k], g0[old]);
    }
    // periodic images: shift by box vectors (unwrapped) and by an arbitrary vector (wrapped)
    for (shift, wrap) in [(Vec3::new(d.lx(), -2.0 * d.ly(), 0.0), false), (Vec3::new(0.37e-6, 0.81e-6, 0.0), true)] {
        let mut s = p.clone();
        for x in s.pos_mut() {
            *x = if wrap { d.wrap(*x + shift) } else { *x + shift };
        }
        let fs = forces(&mut law, &s, &d, R, 2.0 * R);
        for i in 0..n {
            assert!((fs[i] - f0[i]).length() <= 1e-9 * scale, "shift {shift}: {} vs {}", fs[i], f0[i]);
        }
    }
    // rotation by 90° about z (the box is square): rotated forces
    let mut s = p.clone();
    for x in s.pos_mut() {
        *x = d.wrap(Vec3::new(-x.y, x.x, x.z));
    }
    let fs = forces(&mut law, &s, &d, R, 2.0 * R);
    for i in 0..n {
        assert!((fs[i] - Vec3::new(-f0[i].y, f0[i].x, 0.0)).length() <= 1e-9 * scale);
    }
}

#[test]
fn momentum_is_conserved_and_pairs_obey_newton3() {
    for seed in 0..6u64 {
        let (p, d) = random_layer(120, 0.9e-6, R, 2.0 * R, 0.7, seed);
        let h = 2.0 * R;
        let n = p.len();
        let mut law = LateralCapillary::paper();
        let f = forces(&mut law, &p, &d, h, 2.0 * R);
        let sum: Vec3 = f.iter().copied().sum();
        let abs: f64 = f.iter().map(|v| v.length()).sum();
        assert!(abs > 0.0);
        assert!(sum.length() <= 1e-12 * abs, "seed {seed}: |ΣF| / Σ|F| = {:e}", sum.length() / abs);
        eprintln!("momentum, seed {seed}: |ΣF| / Σ|F| = {:e}", sum.length() / abs);
        // reconstruct from the one-sided β: F_i = Σ_j (β_ij + β_ji)/2 f_ij n_ij
        let beta: Vec<Vec<_>> = (0..n).map(|i| visible(&mut law, &p, &d, h, 2.0 * R, i)).collect();
        let prm = *law.params();
        let charge: Vec<f64> = p.pos().iter().map(|x| prm.charge(h, x.z, R)).collect();
        let mut rec = vec![Vec3::ZERO; n];
        for i in 0..n {
            for s in &beta[i] {
                let j = s.index;
                let bji = beta_of(&beta[j], i);
                let mag = law.pair_force(charge[i], charge[j], s.distance, R, R);
                let fij = 0.5 * (s.beta + bji) * mag * s.separation.truncate().extend(0.0) / s.distance;
                if bji == 0.0 {
                    // pair seen only from i: add j's side too
                    rec[j] -= fij;
                }
                rec[i] += fij;
            }
        }
        for i in 0..n {
            assert!((rec[i] - f[i]).length() <= 1e-12 * abs, "seed {seed} sphere {i}: {} vs {}", rec[i], f[i]);
        }
        // the one-sided form does not conserve momentum in general
        let g = forces(&mut law.clone().with_screening(Screening::OneSided), &p, &d, h, 2.0 * R);
        let gs: Vec3 = g.iter().copied().sum();
        assert!(gs.length() > 1e-6 * abs, "seed {seed}");
    }
}

#[test]
fn bessel_law_reduces_to_inverse_distance() {
    let (p, d) = random_layer(80, 0.8e-6, R, R, 1.0, 11);
    let f1 = forces(&mut LateralCapillary::paper(), &p, &d, R, 2.0 * R);
    let mut k = LateralCapillary::paper().with_law(LateralLaw::BesselK1 { q: 366.0 }).unwrap();
    let f2 = forces(&mut k, &p, &d, R, 2.0 * R);
    let scale = max_norm(&f1);
    for i in 0..p.len() {
        // q K1(qL) L − 1 ≈ (qL)²/2 · ln(qL) ~ 1e-7 at qL ~ 1e-4
        assert!((f1[i] - f2[i]).length() <= 1e-6 * scale);
    }
    // a short capillary length screens the force: q L = 10 at L = 10/q
    let q = 1.0 / (5.0 * R);
    let mut k = LateralCapillary::paper().with_law(LateralLaw::BesselK1 { q }).unwrap();
    let want = 2.0 * PI * GAMMA * (0.5 * R) * (0.5 * R) * q * dryfilm_capillary::bessel::k1(q * 8.0 * R);
    let (p, d) = scene(&[(8.0 * R, 0.4)]);
    let f = forces(&mut k, &p, &d, R, 2.0 * R);
    assert!((f[0].length() / want - 1.0).abs() < 1e-12);
}

#[test]
fn errors_are_typed() {
    let (p, d) = scene(&[(4.0 * R, 0.0)]);
    let e = env(f64::NAN);
    let sys = dryfilm_core::SystemView { particles: &p, domain: &d, env: &e };
    let q = dryfilm_core::BruteForceQuery { particles: &p, domain: &d, ring_width: 2.0 * R };
    let mut law = LateralCapillary::paper();
    let (mut f, mut t) = (vec![Vec3::ZERO; 2], vec![Vec3::ZERO; 2]);
    use dryfilm_core::Force;
    let err = law.accumulate(&sys, &q, &mut f, &mut t).unwrap_err().to_string();
    assert!(err.contains("interface height"), "{err}");
    let e = env(R);
    let sys = dryfilm_core::SystemView { particles: &p, domain: &d, env: &e };
    let bad = dryfilm_core::BruteForceQuery { particles: &p, domain: &d, ring_width: 0.0 };
    let err = law.accumulate(&sys, &bad, &mut f, &mut t).unwrap_err().to_string();
    assert!(err.contains("ring width"), "{err}");
    let mut short = vec![Vec3::ZERO; 1];
    assert!(law.accumulate(&sys, &q, &mut short, &mut t).is_err());
    let mut out = Vec::new();
    assert!(law.visible_from(&sys, &q, 5, &mut out).is_err());
    // no interface: nothing protrudes, nothing happens
    let e = env(f64::INFINITY);
    let sys = dryfilm_core::SystemView { particles: &p, domain: &d, env: &e };
    law.accumulate(&sys, &q, &mut f, &mut t).unwrap();
    assert_eq!(f, vec![Vec3::ZERO; 2]);
}
