//! Pendular capillary bridges against closed forms written here: the
//! force in Rabinovich et al.'s own variables (Langmuir 21, 10992 (2005):
//! sphere–sphere F = 2πRγ cos θ/(1 + S/(2d)), d = (S/2)(−1 + √(1 + 2V/(πRS²)));
//! sphere–plate F = 4πRγ cos θ/(1 + S/d), d = S(−1 + √(1 + V/(πRS²)))), the
//! rupture distance (1 + θ/2)V^{1/3} (Lian, Thornton & Adams 1993), the
//! Kelvin radius from its definition, the potential by finite differences,
//! the hysteresis (forms on contact or on emergence within S_c, breaks at
//! S_c) and the energy lost per
//! cycle, and the dryfilm-core test kit.

use dryfilm_capillary::{kelvin_radius, Bridge, BridgeVolume, CapillaryBridge, CapillaryBridgeWall};
use dryfilm_core::testkit::{Bound, Check, EnergyMode, LawSpec, Reference, SampleSpec};
use dryfilm_core::{Body, PairForce, PairGeom, PairOut, Vec3, WallForce, WallGeom};
use std::f64::consts::PI;

const R: f64 = 25e-9;
const GAMMA: f64 = 72.75e-3;
const THETA: f64 = PI / 3.0;

fn body(r: f64, dry: bool) -> Body {
    Body { radius: r, mass: 2200.0 * 4.0 / 3.0 * PI * r * r * r, dry, ..Body::default() }
}

fn pair(gap: f64, ri: f64, rj: f64, dry_i: bool, dry_j: bool) -> PairGeom {
    PairGeom::new(Vec3::new(0.3, -0.4, 0.866_025_4).normalize() * (ri + rj + gap), body(ri, dry_i), body(rj, dry_j))
}

fn wall(gap: f64, r: f64, dry: bool) -> WallGeom {
    WallGeom::new(Vec3::new(1e-7, 2e-7, r + gap), body(r, dry))
}

/// Rabinovich's sphere–sphere force for equal spheres of radius `r`.
fn rabinovich_sphere_sphere(s: f64, r: f64, v: f64) -> f64 {
    if s <= 0.0 {
        return 2.0 * PI * r * GAMMA * THETA.cos();
    }
    let d = 0.5 * s * (-1.0 + (1.0 + 2.0 * v / (PI * r * s * s)).sqrt());
    2.0 * PI * r * GAMMA * THETA.cos() / (1.0 + s / (2.0 * d))
}

/// Rabinovich's sphere–plate force.
fn rabinovich_sphere_plate(s: f64, r: f64, v: f64) -> f64 {
    if s <= 0.0 {
        return 4.0 * PI * r * GAMMA * THETA.cos();
    }
    let d = s * (-1.0 + (1.0 + v / (PI * r * s * s)).sqrt());
    4.0 * PI * r * GAMMA * THETA.cos() / (1.0 + s / d)
}

/// Kelvin radius of water at 20 °C, RH = 50 %, from its definition with
/// R_g = 8.314 462 618 J/(mol K), V_m = 18.015e-3/998.2 m³/mol.
fn kelvin_water_half() -> f64 {
    GAMMA * (18.015e-3 / 998.2) / (8.314_462_618 * 293.15 * 2f64.ln())
}

/// Forms a bridge (touching, dry) and returns its state.
fn formed_pair(law: &CapillaryBridge, ri: f64, rj: f64) -> Bridge {
    let mut h = Bridge::default();
    law.eval(&pair(-0.1e-9, ri, rj, true, false), &mut h, 1e-12);
    assert!(h.exists());
    h
}

#[test]
fn contact_force_and_kelvin_volume_are_the_stated_numbers() {
    let law = CapillaryBridge::paper();
    let rk = kelvin_water_half();
    assert!((kelvin_radius(GAMMA, 18.015e-3 / 998.2, 293.15, 0.5) / rk - 1.0).abs() < 1e-9);
    assert!((rk / 0.7771e-9 - 1.0).abs() < 1e-3, "r_K = {rk}");
    // at contact: 2πγr cos θ = 5.71 nN between two paper spheres
    let h = formed_pair(&law, R, R);
    let f = law.eval(&pair(0.0, R, R, true, true), &mut h.clone(), 1e-12).force;
    let f0 = 2.0 * PI * GAMMA * R * 0.5;
    println!("contact force {:.4e} N (2πγr cos θ = {f0:.4e} N)", f.length());
    assert!((f.length() / f0 - 1.0).abs() < 1e-12 && (f0 / 5.712e-9 - 1.0).abs() < 1e-3);
    // V = 4πR* r_K² cos²θ; the meniscus at contact has meridional radius r_K:
    // axial span 2d = b = √(V/(πR*)) = 2 r_K cos θ
    let v = 4.0 * PI * (0.5 * R) * rk * rk * 0.25;
    assert!((h.volume / v - 1.0).abs() < 1e-9, "{} vs {v}", h.volume);
    let b = (h.volume / (PI * 0.5 * R)).sqrt();
    assert!((b / (2.0 * THETA.cos()) / rk - 1.0).abs() < 1e-9);
    let sc = (1.0 + THETA / 2.0) * v.cbrt();
    println!("pair: V = {v:.4e} m^3 (V^1/3 = {:.4} nm), S_c = {:.4} nm", v.cbrt() * 1e9, sc * 1e9);
    assert!((law.rupture_distance(h.volume) / sc - 1.0).abs() < 1e-9 && (sc / 4.377e-9 - 1.0).abs() < 2e-3);
    assert!((PairForce::cutoff(&law) / sc - 1.0).abs() < 1e-9);
    // the substrate: R* = r, V doubles, 4πγ r cos θ = 11.43 nN
    let w = CapillaryBridgeWall::paper();
    let mut hw = Bridge::default();
    let fw = w.eval(&wall(-0.05e-9, R, true), &mut hw, 1e-12).force;
    assert!((hw.volume / (2.0 * v) - 1.0).abs() < 1e-9);
    assert!((fw.z / -(4.0 * PI * GAMMA * R * 0.5) - 1.0).abs() < 1e-12 && fw.x == 0.0 && fw.y == 0.0);
    let scw = (1.0 + THETA / 2.0) * (2.0 * v).cbrt();
    println!("wall: V = {:.4e} m^3, S_c = {:.4} nm, contact force {:.4e} N", hw.volume, scw * 1e9, -fw.z);
    assert!((WallForce::cutoff(&w) / scw - 1.0).abs() < 1e-9);
}

#[test]
fn force_follows_rabinovich_at_every_gap() {
    let law = CapillaryBridge::paper();
    let mut worst: f64 = 0.0;
    for r in [10e-9, 25e-9, 60e-9] {
        for v in [1e-27, 2.4e-26, 1e-24] {
            let fixed = CapillaryBridge::new(GAMMA, THETA, BridgeVolume::Fixed(v), r).unwrap();
            let fixed_w = CapillaryBridgeWall::new(GAMMA, THETA, BridgeVolume::Fixed(v), r).unwrap();
            let sc = (1.0 + THETA / 2.0) * v.cbrt();
            for k in 0..=100 {
                let s = sc * (k as f64 / 100.0) * 0.999;
                // the law's output on an existing bridge of volume v
                let mut h = Bridge::of_volume(v);
                let o = fixed.eval(&pair(s, r, r, true, true), &mut h, 1e-12);
                let want = rabinovich_sphere_sphere(s, r, v);
                let g = pair(s, r, r, true, true);
                assert!((o.force - want * g.n).length() <= 1e-12 * want, "pair r {r} V {v} S {s}: {o:?} vs {want}");
                assert_eq!((o.torque_i, o.torque_j), (Vec3::ZERO, Vec3::ZERO));
                assert!(h.exists(), "broke before S_c");
                let mut hw = Bridge::of_volume(v);
                let fw = -fixed_w.eval(&wall(s, r, true), &mut hw, 1e-12).force.z;
                let want_w = rabinovich_sphere_plate(s, r, v);
                worst = worst.max((fw / want_w - 1.0).abs()).max((o.force.length() / want - 1.0).abs());
                assert!((fw / want_w - 1.0).abs() < 1e-12, "wall r {r} V {v} S {s}: {fw} vs {want_w}");
                // the closed-form getters agree
                assert!((fixed.force_at(s, 0.5 * r, v) / o.force.length() - 1.0).abs() < 1e-12);
            }
        }
    }
    println!("largest relative deviation from Rabinovich's forms: {worst:.2e}");
    // unequal spheres use R* = r_i r_j/(r_i + r_j) in place of r/2
    let (ri, rj) = (15e-9, 40e-9);
    let h = formed_pair(&law, ri, rj);
    let re = ri * rj / (ri + rj);
    let s = 1e-9;
    let f = law.eval(&pair(s, ri, rj, false, true), &mut h.clone(), 0.0).force.length();
    assert!((f / rabinovich_sphere_sphere(s, 2.0 * re, h.volume) - 1.0).abs() < 1e-12);
    assert!((h.volume / (4.0 * PI * re * kelvin_water_half().powi(2) * 0.25) - 1.0).abs() < 1e-9);
}

#[test]
fn hysteresis_forms_on_contact_and_breaks_at_the_rupture_distance() {
    let law = CapillaryBridge::paper();
    let dt = 1e-12;
    let mut h = Bridge::default();
    let v = law.volume_for(0.5 * R);
    let sc = law.rupture_distance(v);
    // approach from beyond S_c to just above contact: no bridge, no force
    for k in (1..=50).rev() {
        let s = sc * 1.2 * k as f64 / 50.0;
        assert_eq!(law.eval(&pair(s, R, R, true, true), &mut h, dt), PairOut::ZERO, "force before contact at {s}");
    }
    assert!(!h.exists());
    // touching but both wet: still none (the liquid belongs to the film)
    assert_eq!(law.eval(&pair(-0.1e-9, R, R, false, false), &mut h, dt), PairOut::ZERO);
    assert!(!h.exists());
    // touching with a dry member: formed, attractive (i pulled towards j)
    let g = pair(-0.1e-9, R, R, false, true);
    let o = law.eval(&g, &mut h, dt);
    assert!(h.exists() && o.force.dot(g.n) > 0.0);
    // dt = 0 never writes the state
    let mut h0 = Bridge::default();
    let o0 = law.eval(&g, &mut h0, 0.0);
    assert_eq!((o0, h0), (o, Bridge::default()));
    // separate: the force follows the bridge to S_c, then vanishes for good
    let mut prev = f64::INFINITY;
    for k in 0..=100 {
        let s = sc * k as f64 / 100.0 * (1.0 - 1e-9);
        let f = law.eval(&pair(s, R, R, true, false), &mut h, dt).force.length();
        assert!(f > 0.0 && f <= prev, "bridge force must fall monotonically: {f} at {s}");
        prev = f;
    }
    assert!(h.exists());
    assert_eq!(law.eval(&pair(sc * (1.0 + 1e-9), R, R, true, false), &mut h, dt), PairOut::ZERO);
    assert!(!h.exists(), "broken beyond S_c");
    // back inside S_c without touching: nothing
    assert_eq!(law.eval(&pair(0.5 * sc, R, R, true, false), &mut h, dt), PairOut::ZERO);
    // re-immersion of both members dissolves a bridge
    let mut h = formed_pair(&law, R, R);
    assert_eq!(law.eval(&pair(1e-9, R, R, false, false), &mut h, dt), PairOut::ZERO);
    assert!(!h.exists());
    // the substrate: a wet sphere touching forms nothing, a dry one does
    let w = CapillaryBridgeWall::paper();
    let mut hw = Bridge::default();
    assert_eq!(w.eval(&wall(-0.1e-9, R, false), &mut hw, dt), dryfilm_core::BodyOut::ZERO);
    assert!(w.eval(&wall(-0.1e-9, R, true), &mut hw, dt).force.z < 0.0 && hw.exists());
    let scw = w.rupture_distance(hw.volume);
    assert!(w.eval(&wall(0.99 * scw, R, true), &mut hw, dt).force.z < 0.0);
    assert_eq!(w.eval(&wall(1.01 * scw, R, true), &mut hw, dt), dryfilm_core::BodyOut::ZERO);
    assert!(!hw.exists());
}

/// Beyond the law's cutoff (the largest S_c) a wet sphere's state stays
/// `Default`, so an engine that evaluates the substrate laws up to the
/// double layer's range (≈ 66 nm) stores nothing for it; within the cutoff
/// the wet flag is kept, and emergence there forms the bridge.
#[test]
fn a_wet_sphere_beyond_the_bridge_range_leaves_the_state_default() {
    let dt = 1e-12;
    let w = CapillaryBridgeWall::paper();
    let vw = 4.0 * PI * R * kelvin_water_half().powi(2) * 0.25;
    let scw = (1.0 + THETA / 2.0) * vw.cbrt(); // 5.52 nm (module docs)
    assert!((w.cutoff() / scw - 1.0).abs() < 1e-9, "cutoff {} against S_c {scw}", w.cutoff());
    for gap in [1.001 * scw, 10e-9, 66e-9] {
        let mut h = Bridge::default();
        w.eval(&wall(gap, R, false), &mut h, dt);
        assert_eq!(h, Bridge::default(), "wet at gap {gap}");
    }
    let mut h = Bridge::default();
    w.eval(&wall(0.999 * scw, R, false), &mut h, dt);
    assert!(h.wet && !h.exists());
    let p = CapillaryBridge::paper();
    let mut h = Bridge::default();
    p.eval(&pair(2.0 * p.cutoff(), R, R, false, false), &mut h, dt);
    assert_eq!(h, Bridge::default());
}

/// Formation on emergence: a pair that was wet at its last evaluation and
/// is dry now keeps a bridge at any gap up to the rupture distance S_c of
/// the bridge it forms (the receding film leaves its liquid in the narrow
/// gap), not beyond; a pair that was already dry needs contact. The same
/// for a sphere over the substrate.
#[test]
fn bridges_form_on_emergence_within_the_rupture_distance() {
    let dt = 1e-12;
    let law = CapillaryBridge::paper();
    let re = 0.5 * R;
    let v = 4.0 * PI * re * kelvin_water_half().powi(2) * 0.25; // V = 4πR* r_K² cos²θ
    let sc = (1.0 + THETA / 2.0) * v.cbrt();
    for (gap, forms) in [(0.0, true), (0.5 * sc, true), (0.999 * sc, true), (1.001 * sc, false), (2.0 * sc, false)] {
        // wet, then one member out of the liquid at the same gap
        let mut h = Bridge::default();
        assert_eq!(law.eval(&pair(gap, R, R, false, false), &mut h, dt), PairOut::ZERO);
        let f = law.eval(&pair(gap, R, R, false, true), &mut h, dt).force.length();
        assert_eq!(h.exists(), forms, "emergence at gap {gap}");
        if forms {
            assert!((h.volume / v - 1.0).abs() < 1e-9);
            assert!((f / rabinovich_sphere_sphere(gap, R, v) - 1.0).abs() < 1e-9, "{f}");
        } else {
            assert_eq!(f, 0.0);
        }
        // already dry at that gap: nothing until contact
        let mut h = Bridge::default();
        law.eval(&pair(gap, R, R, true, true), &mut h, dt);
        law.eval(&pair(gap, R, R, true, false), &mut h, dt);
        assert_eq!(h.exists(), gap <= 0.0, "dry approach at gap {gap}");
    }
    // dt = 0 writes neither the volume nor the wet flag
    let mut h = Bridge::default();
    law.eval(&pair(0.5 * sc, R, R, false, false), &mut h, 0.0);
    assert_eq!(h, Bridge::default());
    // the substrate: V = 4πr r_K² cos²θ for R* = r
    let w = CapillaryBridgeWall::paper();
    let vw = 4.0 * PI * R * kelvin_water_half().powi(2) * 0.25;
    let scw = (1.0 + THETA / 2.0) * vw.cbrt();
    for (gap, forms) in [(0.9 * scw, true), (1.1 * scw, false)] {
        let mut h = Bridge::default();
        assert_eq!(w.eval(&wall(gap, R, false), &mut h, dt), dryfilm_core::BodyOut::ZERO);
        let f = -w.eval(&wall(gap, R, true), &mut h, dt).force.z;
        assert_eq!(h.exists(), forms, "substrate emergence at gap {gap}");
        if forms {
            assert!((f / rabinovich_sphere_plate(gap, R, vw) - 1.0).abs() < 1e-9, "{f}");
        }
    }
}

#[test]
fn force_is_minus_the_gradient_of_the_bridge_energy_and_a_cycle_dissipates_it() {
    let law = CapillaryBridge::paper();
    let re = 0.5 * R;
    let v = law.volume_for(re);
    let sc = law.rupture_distance(v);
    for k in 1..200 {
        let s = sc * k as f64 / 200.0;
        let ds = 1e-6 * sc;
        let fd = -(law.energy_at(s + ds, re, v) - law.energy_at(s - ds, re, v)) / (2.0 * ds);
        // F = −dU/dS with U rising towards S_c: −dU/dS is the (negative) attraction
        assert!((fd + law.force_at(s, re, v)).abs() < 1e-7 * law.force_at(0.0, re, v), "S = {s}");
    }
    assert_eq!(law.energy_at(sc, re, v), 0.0);
    assert_eq!(law.energy_at(2.0 * sc, re, v), 0.0);
    // below contact the energy continues linearly with the frozen force
    let f0 = law.force_at(0.0, re, v);
    assert!((law.energy_at(-1e-10, re, v) - (law.energy_at(0.0, re, v) - f0 * 1e-10)).abs() < 1e-9 * f0 * 1e-10);
    // work done by the bridge from contact to rupture, by quadrature of the
    // force, equals the well depth −U(0) (what a contact–rupture cycle loses)
    let n = 20000;
    let work: f64 = (0..n)
        .map(|k| {
            let (a, b) = (sc * k as f64 / n as f64, sc * (k + 1) as f64 / n as f64);
            (law.force_at(a, re, v) + 4.0 * law.force_at(0.5 * (a + b), re, v) + law.force_at(b, re, v)) * (b - a) / 6.0
        })
        .sum();
    let u0 = law.energy_at(0.0, re, v);
    println!(
        "well depth -U(0) = {:.4e} J = {:.0} kT; quadrature of F over [0, S_c] {work:.4e} J",
        -u0,
        -u0 / 4.047e-21
    );
    assert!((work / -u0 - 1.0).abs() < 1e-9);
}

#[test]
fn parameters_are_validated() {
    for bad in [0.0, -1.0, f64::NAN] {
        assert!(CapillaryBridge::new(bad, THETA, BridgeVolume::default(), R).is_err());
        assert!(CapillaryBridge::new(GAMMA, THETA, BridgeVolume::Fixed(bad), R).is_err());
        assert!(CapillaryBridgeWall::new(GAMMA, THETA, BridgeVolume::default(), bad).is_err());
    }
    for bad in [-0.1, PI / 2.0, 2.0, f64::NAN] {
        let e = CapillaryBridge::new(GAMMA, bad, BridgeVolume::default(), R).unwrap_err().to_string();
        assert!(e.contains("contact angle"), "{e}");
    }
    for rh in [0.0, 1.0, 1.5] {
        let v = BridgeVolume::Kelvin { relative_humidity: rh, temperature: 293.15 };
        assert!(CapillaryBridge::new(GAMMA, THETA, v, R).unwrap_err().to_string().contains("humidity"));
    }
    // a fixed volume needs no radius bound
    assert!(CapillaryBridge::new(GAMMA, THETA, BridgeVolume::Fixed(1e-26), f64::NAN).is_ok());
}

/// Presents both bodies as dry (the kit samples wet bodies), so that
/// bridges form in the kit's sequences.
struct AlwaysDry<L>(L);

impl<L: PairForce> PairForce for AlwaysDry<L> {
    type History = L::History;
    fn cutoff(&self) -> f64 {
        self.0.cutoff()
    }
    fn eval(&self, g: &PairGeom, h: &mut L::History, dt: f64) -> PairOut {
        let mut g = *g;
        (g.i.dry, g.j.dry) = (true, true);
        self.0.eval(&g, h, dt)
    }
}

impl<W: WallForce> WallForce for AlwaysDry<W> {
    type History = W::History;
    fn cutoff(&self) -> f64 {
        self.0.cutoff()
    }
    fn eval(&self, g: &WallGeom, h: &mut W::History, dt: f64) -> dryfilm_core::BodyOut {
        let mut g = *g;
        g.body.dry = true;
        self.0.eval(&g, h, dt)
    }
}

#[test]
fn bridge_laws_conform_to_the_test_kit() {
    // gaps from overlap (bridges form) to beyond S_c (they break). A bridge's
    // force depends on its history (formed or not), so it has no potential:
    // force-only, with the contact value 4πγR* cos θ as the reference (R* =
    // r r/(r + r) for two spheres, R* = r against the substrate). The force
    // jumps to zero where a bridge ruptures (at the cutoff for the largest
    // bridge): that discontinuity is the physics, so the cutoff-jump check is off.
    let r = 25e-9;
    let contact = |r_eff: f64| -4.0 * PI * GAMMA * r_eff * THETA.cos();
    let base = LawSpec {
        sample: SampleSpec { radius: (10e-9, 40e-9), gap: (-1e-9, 8e-9), ..SampleSpec::default() },
        dt: 1e-11,
        cases: 128,
        energy: EnergyMode::ForceOnly,
        ..LawSpec::default()
    }
    .without(&[Check::CutoffJump]);
    let pair_spec =
        base.clone().reference(Reference::at(-0.1e-9, (r, r)).normal_force(Bound::approx(contact(0.5 * r), 1e-9)));
    let wall_spec =
        base.clone().reference(Reference::at(-0.1e-9, (r, r)).normal_force(Bound::approx(contact(r), 1e-9)));
    let max_r = 40e-9;
    let v = BridgeVolume::default();
    let pair_law = AlwaysDry(CapillaryBridge::new(GAMMA, THETA, v, max_r).unwrap());
    let rep = pair_spec.assert_pair(&pair_law);
    println!("CapillaryBridge (dry):\n{rep}");
    let wall_law = AlwaysDry(CapillaryBridgeWall::new(GAMMA, THETA, v, max_r).unwrap());
    let rep = wall_spec.assert_wall(&wall_law);
    println!("CapillaryBridgeWall (dry):\n{rep}");
    // and as the kit samples them (wet): never a force
    let wet = CapillaryBridge::new(GAMMA, THETA, v, max_r).unwrap();
    base.reference(Reference::at(-0.1e-9, (r, r)).normal_force(Bound::approx(0.0, 0.0))).assert_pair(&wet);
}

/// Two touching spheres, one dry, pulled apart by a constant force F_ext
/// (overdamped motion of the gap, dS/dt = (2/ξ)(F_ext − F_bridge + F_c), a
/// soft contact repulsion F_c = k·max(−S, 0) standing in for the contact
/// law). The bridge force falls with S, so the pull-off force is its
/// contact value F(0) = 4πγR* cos θ: a pull below it leaves the pair in
/// contact, one above it separates the pair, which breaks the bridge at
/// S_c and leaves.
#[test]
fn pull_off_force_is_the_contact_force() {
    let law = CapillaryBridge::paper();
    let re = 0.5 * R;
    let v = law.volume_for(re);
    let sc = law.rupture_distance(v);
    let f0 = 4.0 * PI * GAMMA * re * THETA.cos();
    let (xi, k, dt) = (1.65e-12, 1.0, 1e-13); // air drag of a 25 nm sphere, 1 N/m, (2k/ξ) dt = 0.12
    let run = |f_ext: f64| -> (f64, bool) {
        let mut h = Bridge::default();
        let mut s = 0.0;
        for _ in 0..200_000 {
            let g = pair(s, R, R, true, false);
            let attraction = law.eval(&g, &mut h, dt).force.dot(g.n);
            s += 2.0 / xi * (f_ext - attraction + k * (-s).max(0.0)) * dt;
        }
        (s, h.exists())
    };
    for x in [0.5, 0.99] {
        let (s, bound) = run(x * f0);
        let want = -(1.0 - x) * f0 / k;
        println!("pull {x} F(0): gap {:.4} nm (contact equilibrium {:.4} nm), bridge {bound}", s * 1e9, want * 1e9);
        assert!(bound && (s / want - 1.0).abs() < 1e-6, "held in contact: {s} vs {want}");
    }
    let (s, bound) = run(1.01 * f0);
    println!("pull 1.01 F(0): gap {:.1} nm, bridge {bound} (S_c = {:.3} nm)", s * 1e9, sc * 1e9);
    assert!(!bound && s > 10.0 * sc, "above the pull-off force the pair separates and the bridge breaks");
}
