//! Every law against its closed form, the paper's numbers, the Derjaguin
//! prefactor, the Hamaker limits, cutoffs and the tabulation function.

mod common;

use common::*;
use dryfilm_core::units::{celsius, mV, nm};
use dryfilm_core::{PairForce, Vec3, WallForce};
use dryfilm_dlvo::*;
use proptest::prelude::*;
use std::f64::consts::PI;

const R: f64 = 25e-9;
const T20: f64 = 293.15;

fn grid() -> Vec<f64> {
    log_grid(nm(0.1), nm(100.0), 61)
}

// ---------------------------------------------------------------------------
// Paper parameters

#[test]
fn paper_debye_length_and_theta() {
    let e = Electrolyte::paper();
    let lambda = e.debye_length();
    println!("Debye length (1 mM 1:1, 20 C, eps_r 80.2) = {:.4} nm", lambda * 1e9);
    assert!((lambda / nm(9.6) - 1.0).abs() < 5e-3, "Debye length {lambda:e} m not within 0.5 % of 9.6 nm");
    let th = e.theta(mV(-50.0));
    println!("Theta(-50 mV) = {th:.5}");
    assert!((th + 0.458).abs() < 5e-4, "Theta = {th}");
    // independent recomputation
    let (n, kappa, kt) = electrolyte(1e-3, 1.0, 80.2, celsius(20.0));
    assert!(rel(e.number_density(), n) < 1e-14 && rel(e.kappa(), kappa) < 1e-14 && rel(e.kt(), kt) < 1e-15);
    assert!(rel(th, theta(1.0, -0.05, kt)) < 1e-14);
    // Debye length scales as 1/(Z sqrt(c))
    let e2 = Electrolyte::new(0.1, 2, 80.2, T20).unwrap();
    assert!(rel(e2.debye_length(), lambda / (2.0 * 10.0)) < 1e-12);
}

// ---------------------------------------------------------------------------
// Closed forms on the 0.1–100 nm grid

#[test]
fn double_layer_pair_equals_closed_form_on_grid() {
    let zetas = [mV(-50.0), mV(-20.0), mV(35.0)];
    let e = Electrolyte::paper();
    let law = DoubleLayer::with_species_zeta(e, &zetas).unwrap().with_tolerance(1e-12).unwrap();
    assert!(law.cutoff() > nm(100.0));
    let (n, kappa, kt) = electrolyte(1e-3, 1.0, 80.2, T20);
    let mut worst = 0.0f64;
    for &(ri, rj) in &[(R, R), (R, 3.0 * R), (nm(10.0), nm(200.0))] {
        for si in 0..3u16 {
            for sj in 0..3u16 {
                let (ti, tj) = (theta(1.0, zetas[si as usize], kt), theta(1.0, zetas[sj as usize], kt));
                let r_eff = ri * rj / (ri + rj);
                for &h in &grid() {
                    let g = pair(ri, rj, si, sj, h, Vec3::new(0.3, -0.4, 0.5));
                    let h = g.gap; // the gap the law sees (rounded from the positions)
                    let f = -law.eval(&g, &mut (), 0.0).force.dot(g.n);
                    let want = dl_force(r_eff, n, kt, kappa, ti, tj, h);
                    worst = worst.max(rel(f, want));
                    assert!(rel(f, want) < 1e-12, "F({h:e}) = {f:e}, closed form {want:e}");
                    // energy of the truncated force: U(H) − U(H_c)
                    let u = law.energy(&g).unwrap();
                    let hc = law.cutoff();
                    let want_u = dl_energy(r_eff, n, kt, kappa, ti, tj, h) - dl_energy(r_eff, n, kt, kappa, ti, tj, hc);
                    assert!(rel(u, want_u) < 1e-12, "U({h:e}) = {u:e}, closed form {want_u:e}");
                }
            }
        }
    }
    // equal spheres: the paper's Eq. 9a, 64 π r n kT Θ² e^{−κH}/κ
    let th = theta(1.0, -0.05, kt);
    for &h in &grid() {
        let f = law.force_at_gap(R, R, 0, 0, h);
        let eq9 = 64.0 * PI * R * n * kt * th * th * (-kappa * h).exp() / kappa;
        assert!(rel(f, eq9) < 1e-12);
    }
    println!("double layer pair: worst relative deviation from closed form {worst:e}");
}

#[test]
fn double_layer_wall_equals_closed_form_on_grid() {
    let e = Electrolyte::new(3e-3, 1, 78.5, 298.15).unwrap();
    let law = DoubleLayerWall::with_species_zeta(e, &[mV(-50.0), mV(-10.0)], mV(-70.0))
        .unwrap()
        .with_tolerance(1e-12)
        .unwrap();
    let (n, kappa, kt) = electrolyte(3e-3, 1.0, 78.5, 298.15);
    let ts = theta(1.0, -0.07, kt);
    for (s, zeta) in [(0u16, -0.05), (1, -0.01), (7, -0.01)] {
        let tp = theta(1.0, zeta, kt);
        for &r in &[R, nm(100.0)] {
            for &h in &grid() {
                let g = wall(r, s, h);
                let h = g.gap; // the gap the law sees (rounded from the positions)
                let o = law.eval(&g, &mut (), 0.0);
                assert_eq!((o.force.x, o.force.y), (0.0, 0.0));
                let want = dl_force(r, n, kt, kappa, tp, ts, h);
                assert!(rel(o.force.z, want) < 1e-12, "F({h:e}) = {:e}, closed form {want:e}", o.force.z);
                let want_u = dl_energy(r, n, kt, kappa, tp, ts, h) - dl_energy(r, n, kt, kappa, tp, ts, law.cutoff());
                assert!(rel(law.energy(&g).unwrap(), want_u) < 1e-12);
            }
        }
    }
}

/// Small-gap vdW (clamped at H_min) and full Hamaker vs their closed forms.
#[test]
fn van_der_waals_pair_equals_closed_form_on_grid() {
    let a = 0.8e-20;
    for &h_min in &[nm(0.4), nm(0.01)] {
        let small = VanDerWaals::new(a, h_min, VdwForm::SmallGap).unwrap().with_tolerance(1e-10).unwrap();
        let full = small.with_form(VdwForm::Hamaker);
        assert!(small.cutoff() > nm(100.0));
        for &(ri, rj) in &[(R, R), (R, 3.0 * R), (nm(10.0), nm(200.0))] {
            let r_eff = ri * rj / (ri + rj);
            for &h in &grid() {
                let g = pair(ri, rj, 0, 0, h, Vec3::new(-0.2, 0.9, 0.1));
                let h = g.gap; // the gap the law sees (rounded from the positions)
                let hc = h.max(h_min);
                let f_small = -small.eval(&g, &mut (), 0.0).force.dot(g.n);
                let want = -a * r_eff / (6.0 * hc * hc);
                assert!(rel(f_small, want) < 1e-12, "small gap F({h:e}) = {f_small:e} vs {want:e}");
                let f_full = -full.eval(&g, &mut (), 0.0).force.dot(g.n);
                let want = hamaker_ss_force(a, ri, rj, hc);
                assert!(rel(f_full, want) < 1e-12, "Hamaker F({h:e}) = {f_full:e} vs {want:e}");
                // energies (above the clamp: closed form minus the cutoff shift)
                if h >= h_min {
                    let cut = small.cutoff();
                    let u = small.energy(&g).unwrap();
                    let want_u = -a * r_eff / (6.0 * h) + a * r_eff / (6.0 * cut);
                    assert!(rel(u, want_u) < 1e-12);
                    let u = full.energy(&g).unwrap();
                    let want_u = hamaker_ss_energy(a, ri, rj, h) - hamaker_ss_energy(a, ri, rj, cut);
                    assert!(rel(u, want_u) < 1e-11, "Hamaker U({h:e}) = {u:e} vs {want_u:e}");
                }
            }
        }
        // equal spheres: the paper's Eq. 10, A r/(12 H²)
        for &h in &grid() {
            let hc = h.max(h_min);
            assert!(rel(small.force_at_gap(R, R, h), -a * R / (12.0 * hc * hc)) < 1e-12);
        }
    }
}

#[test]
fn van_der_waals_wall_equals_closed_form_on_grid() {
    let a = 1.3e-20;
    for &h_min in &[nm(0.4), nm(0.01)] {
        let small = VanDerWaalsWall::new(a, h_min, VdwForm::SmallGap).unwrap().with_tolerance(1e-10).unwrap();
        let full = small.with_form(VdwForm::Hamaker);
        for &r in &[R, nm(10.0), nm(200.0)] {
            for &h in &grid() {
                let g = wall(r, 0, h);
                let h = g.gap; // the gap the law sees (rounded from the positions)
                let hc = h.max(h_min);
                let f = small.eval(&g, &mut (), 0.0).force;
                assert_eq!((f.x, f.y), (0.0, 0.0));
                assert!(rel(f.z, -a * r / (6.0 * hc * hc)) < 1e-12);
                let f = full.eval(&g, &mut (), 0.0).force.z;
                assert!(rel(f, hamaker_sp_force(a, r, hc)) < 1e-12, "F({h:e}) = {f:e}");
                if h >= h_min {
                    let cut = full.cutoff();
                    let want_u = hamaker_sp_energy(a, r, h) - hamaker_sp_energy(a, r, cut);
                    assert!(rel(full.energy(&g).unwrap(), want_u) < 1e-11);
                    let want_u = -a * r / (6.0 * h) + a * r / (6.0 * cut);
                    assert!(rel(small.energy(&g).unwrap(), want_u) < 1e-12);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random radii, gaps, zetas, salt, temperature and Hamaker constants.
    #[test]
    fn pair_laws_match_closed_forms(
        ri in 5e-9..500e-9f64, rj in 5e-9..500e-9f64, t in 0.0..1.0f64,
        zi in -0.15..0.15f64, zj in -0.15..0.15f64, c in 1e-4..0.1f64, z in 1u32..=3,
        temp in 273.0..360.0f64, eps in 20.0..90.0f64, a in -5e-20..2e-19f64,
    ) {
        let h = nm(0.1) * (nm(100.0) / nm(0.1)).powf(t);
        let e = Electrolyte::new(c, z, eps, temp).unwrap();
        let (n, kappa, kt) = electrolyte(c, f64::from(z), eps, temp);
        let dl = DoubleLayer::with_species_zeta(e, &[zi, zj]).unwrap().with_tolerance(1e-300).unwrap();
        let g = pair(ri, rj, 0, 1, h, Vec3::new(0.1, 0.2, -0.7));
        let h = g.gap; // the gap the law sees (rounded from the centre distance)
        let want = dl_force(ri * rj / (ri + rj), n, kt, kappa, theta(f64::from(z), zi, kt), theta(f64::from(z), zj, kt), h);
        let got = -dl.eval(&g, &mut (), 0.0).force.dot(g.n);
        prop_assert!(rel(got, want) < 1e-12 || (got - want).abs() < 1e-300, "DL {got:e} vs {want:e}");

        let h_min = nm(0.05);
        let vdw = VanDerWaals::new(a, h_min, VdwForm::SmallGap).unwrap().with_tolerance(1e-12).unwrap();
        let hc = h.max(h_min);
        let got = -vdw.eval(&g, &mut (), 0.0).force.dot(g.n);
        prop_assert!(rel(got, -a * (ri * rj / (ri + rj)) / (6.0 * hc * hc)) < 1e-12);
        // the term-by-term Hamaker derivative cancels to O(y³) at large gaps
        // (y = 4 r_i r_j/((H+2r_i)(H+2r_j))); compare where it keeps 1e-13
        if h <= 2.0 * ri.min(rj) {
            let full = vdw.with_form(VdwForm::Hamaker);
            let got = -full.eval(&g, &mut (), 0.0).force.dot(g.n);
            let want = hamaker_ss_force(a, ri, rj, hc);
            prop_assert!(rel(got, want) < 1e-12, "Hamaker {got:e} vs {want:e}");
        }
    }

    #[test]
    fn wall_laws_match_closed_forms(
        r in 5e-9..500e-9f64, t in 0.0..1.0f64, zp in -0.15..0.15f64, zs in -0.15..0.15f64,
        c in 1e-4..0.1f64, a in 1e-21..2e-19f64,
    ) {
        let h = nm(0.1) * (nm(100.0) / nm(0.1)).powf(t);
        let e = Electrolyte::new(c, 1, 80.2, T20).unwrap();
        let (n, kappa, kt) = electrolyte(c, 1.0, 80.2, T20);
        let dl = DoubleLayerWall::new(e, zp, zs).unwrap().with_tolerance(1e-300).unwrap();
        let g = wall(r, 0, h);
        let h = g.gap;
        let want = dl_force(r, n, kt, kappa, theta(1.0, zp, kt), theta(1.0, zs, kt), h);
        let got = dl.eval(&g, &mut (), 0.0).force.z;
        prop_assert!(rel(got, want) < 1e-12 || (got - want).abs() < 1e-300);
        let vdw = VanDerWaalsWall::new(a, nm(0.05), VdwForm::Hamaker).unwrap().with_tolerance(1e-12).unwrap();
        if h <= 2.0 * r {
            prop_assert!(rel(vdw.eval(&g, &mut (), 0.0).force.z, hamaker_sp_force(a, r, h.max(nm(0.05)))) < 1e-12);
        }
    }
}

// ---------------------------------------------------------------------------
// Derjaguin: the force from the flat-plate energy per area

/// Simpson's rule on [0, b] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, b: f64, n: usize) -> f64 {
    let h = b / n as f64;
    let mut s = f(0.0) + f(b);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// The sphere–sphere double-layer force is the area integral of the plate
/// pressure Π(h) = −dW/dh = 64 n kT Θ_iΘ_j e^{−κh} over the parabolic gap
/// profile h(ρ) = H + ρ²/(2R*), which equals 2π R* W(H) with the plate
/// energy W(H) = (64 n kT Θ_iΘ_j/κ) e^{−κH}; the sphere energy is the area
/// integral of W. Checks the 128 π prefactor (and R* = r_i r_j/(r_i+r_j),
/// R* = r for the plate) independently of the algebra.
#[test]
fn derjaguin_from_flat_plate_energy() {
    let e = Electrolyte::paper();
    let (n, kappa, kt) = electrolyte(1e-3, 1.0, 80.2, T20);
    let (zi, zj) = (mV(-50.0), mV(-30.0));
    let (ti, tj) = (theta(1.0, zi, kt), theta(1.0, zj, kt));
    let plate_w = |h: f64| 64.0 * n * kt * ti * tj / kappa * (-kappa * h).exp();
    let plate_p = |h: f64| 64.0 * n * kt * ti * tj * (-kappa * h).exp();
    let dl = DoubleLayer::with_species_zeta(e, &[zi, zj]).unwrap().with_tolerance(1e-15).unwrap();
    let dlw = DoubleLayerWall::new(e, zi, zj).unwrap().with_tolerance(1e-15).unwrap();
    for &(ri, rj) in &[(R, R), (R, 4.0 * R)] {
        let r_eff = ri * rj / (ri + rj);
        let rho_max = (2.0 * r_eff * 60.0 / kappa).sqrt();
        for &h in &[nm(0.0), nm(1.0), nm(5.0), nm(20.0)] {
            let f_area = simpson(|rho| 2.0 * PI * rho * plate_p(h + rho * rho / (2.0 * r_eff)), rho_max, 4000);
            let u_area = simpson(|rho| 2.0 * PI * rho * plate_w(h + rho * rho / (2.0 * r_eff)), rho_max, 4000);
            let f = dl.force_at_gap(ri, rj, 0, 1, h);
            assert!(rel(f_area, 2.0 * PI * r_eff * plate_w(h)) < 1e-9);
            assert!(rel(f, f_area) < 1e-9, "law {f:e} vs Derjaguin integral {f_area:e}");
            let u = dl.energy_at_gap(ri, rj, 0, 1, h);
            assert!(rel(u, u_area) < 1e-9, "law U {u:e} vs area integral {u_area:e}");
        }
    }
    // sphere–plate: R* = r
    let rho_max = (2.0 * R * 60.0 / kappa).sqrt();
    let f_area = simpson(|rho| 2.0 * PI * rho * plate_p(nm(2.0) + rho * rho / (2.0 * R)), rho_max, 4000);
    assert!(rel(dlw.force_at_gap(R, 0, nm(2.0)), f_area) < 1e-9);
    // van der Waals: plate energy W = −A/(12πH²) gives the small-gap form −A R*/(6H²)
    let a = 0.8e-20;
    let vdw = VanDerWaals::new(a, nm(0.01), VdwForm::SmallGap).unwrap().with_tolerance(1e-12).unwrap();
    let h = nm(2.0);
    let plate_p_vdw = |x: f64| -a / (6.0 * PI * x * x * x);
    // F = ∫ 2πρ Π(h(ρ)) dρ = 2πR* ∫_H^∞ Π(x) dx; integrate in s = ln(x/H) up to x = 1e6 H, plus the tail
    let r_eff = R / 2.0;
    let s_max = 1e6f64.ln();
    let f_area = simpson(|s| 2.0 * PI * r_eff * plate_p_vdw(h * s.exp()) * h * s.exp(), s_max, 20_000);
    let tail = 2.0 * PI * r_eff * (-a / (12.0 * PI)) / (1e6 * h).powi(2); // ∫ beyond 1e6 H
    assert!(
        rel(vdw.force_at_gap(R, R, h), f_area + tail) < 1e-10,
        "{:e} vs {:e}",
        vdw.force_at_gap(R, R, h),
        f_area + tail
    );
}

// ---------------------------------------------------------------------------
// Signs

#[test]
fn sign_conventions() {
    let (dl, vdw) = paper_pair();
    let g = pair(R, R, 0, 0, nm(3.0), Vec3::X);
    // like charges repel: i pushed along −n
    assert!(dl.eval(&g, &mut (), 0.0).force.x < 0.0);
    // van der Waals attracts: i pulled along +n
    assert!(vdw.eval(&g, &mut (), 0.0).force.x > 0.0);
    // opposite charges attract
    let opp = DoubleLayer::with_species_zeta(Electrolyte::paper(), &[mV(-50.0), mV(50.0)]).unwrap();
    assert!(opp.eval(&pair(R, R, 0, 1, nm(3.0), Vec3::X), &mut (), 0.0).force.x > 0.0);
    let (dlw, vdww) = paper_wall();
    let g = wall(R, 0, nm(3.0));
    assert!(dlw.eval(&g, &mut (), 0.0).force.z > 0.0);
    assert!(vdww.eval(&g, &mut (), 0.0).force.z < 0.0);
    // zero torques
    let o = paper_pair().eval(&pair(R, 2.0 * R, 0, 0, nm(1.0), Vec3::new(1.0, 2.0, 3.0)), &mut ((), ()), 1e-12);
    assert_eq!((o.torque_i, o.torque_j), (Vec3::ZERO, Vec3::ZERO));
}

// ---------------------------------------------------------------------------
// Full Hamaker → small gap

fn hamaker_ratio_pair(r: f64, h: f64) -> f64 {
    let small = VanDerWaals::new(1e-20, h * 1e-3, VdwForm::SmallGap).unwrap().with_tolerance(1e-12).unwrap();
    let full = small.with_form(VdwForm::Hamaker);
    full.force_at_gap(r, r, h) / small.force_at_gap(r, r, h)
}
fn hamaker_ratio_wall(r: f64, h: f64) -> f64 {
    let small = VanDerWaalsWall::new(1e-20, h * 1e-3, VdwForm::SmallGap).unwrap().with_tolerance(1e-12).unwrap();
    let full = small.with_form(VdwForm::Hamaker);
    full.force_at_gap(r, h) / small.force_at_gap(r, h)
}

#[test]
fn hamaker_reduces_to_small_gap() {
    // The quoted ratios are sphere–sphere: F_Hamaker / (A R*/(6H²)) for two
    // r = 25 nm spheres = 128 r⁵/((2r+H)³(4r+H)²).
    for (h, quoted) in [(1.0, 0.924), (5.0, 0.682), (10.0, 0.478)] {
        let ratio = hamaker_ratio_pair(R, nm(h));
        let exact = 128.0 * R.powi(5) / ((2.0 * R + nm(h)).powi(3) * (4.0 * R + nm(h)).powi(2));
        println!(
            "sphere-sphere r = 25 nm, H = {h} nm: F_Hamaker/F_small = {ratio:.5} (quoted {quoted}); sphere-plate {:.5}",
            hamaker_ratio_wall(R, nm(h))
        );
        assert!(rel(ratio, exact) < 1e-12);
        assert!((ratio - quoted).abs() < 1e-3, "H = {h} nm: ratio {ratio}, quoted {quoted}");
    }
    // limit H/r → 0: 1 − ratio ≈ 2H/r (sphere–sphere), ≈ H/r (sphere–plate)
    let at = |x: f64| (hamaker_ratio_pair(R, x * R), hamaker_ratio_wall(R, x * R));
    let (pp, pw) = at(0.01);
    println!("H = 0.01 r: sphere-sphere ratio {pp:.5}, sphere-plate ratio {pw:.5}");
    assert!((1.0 - pw).abs() < 0.01, "sphere–plate within 1 % at H = 0.01 r: {pw}");
    let (pp_reff, _) = at(0.005); // H = 0.01 R* for equal spheres
    assert!((1.0 - pp_reff).abs() < 0.01, "sphere–sphere within 1 % at H = 0.01 R*: {pp_reff}");
    assert!((1.0 - pp - 0.0198).abs() < 2e-4, "sphere–sphere at H = 0.01 r: {pp} (expected 1 − 0.0198)");
    for x in [1e-3, 1e-4, 1e-5, 1e-6] {
        let (pp, pw) = at(x);
        assert!(
            ((1.0 - pp) / x - 2.0).abs() < 5.0 * x.max(1e-5),
            "sphere–sphere slope at H/r = {x}: {}",
            (1.0 - pp) / x
        );
        assert!(
            ((1.0 - pw) / x - 1.0).abs() < 5.0 * x.max(1e-5),
            "sphere–plate slope at H/r = {x}: {}",
            (1.0 - pw) / x
        );
    }
    // unequal spheres tend to A R*/(6H²) as well
    let small = VanDerWaals::new(1e-20, 1e-15, VdwForm::SmallGap).unwrap().with_tolerance(1e-12).unwrap();
    let full = small.with_form(VdwForm::Hamaker);
    let h = 1e-4 * R;
    assert!((full.force_at_gap(R, 5.0 * R, h) / small.force_at_gap(R, 5.0 * R, h) - 1.0).abs() < 1e-3);
}

/// The Hamaker forces are −dU/dH of the issue's energy expressions, by
/// finite differences of those expressions (not of the library's energies).
#[test]
fn hamaker_force_is_derivative_of_issue_energy() {
    let a = 1e-20;
    let vdw = VanDerWaals::new(a, nm(0.01), VdwForm::Hamaker).unwrap().with_tolerance(1e-12).unwrap();
    let vdww = VanDerWaalsWall::new(a, nm(0.01), VdwForm::Hamaker).unwrap().with_tolerance(1e-12).unwrap();
    for &(r1, r2) in &[(R, R), (R, 2.0 * R), (nm(8.0), nm(80.0))] {
        for &h in &log_grid(nm(0.1), nm(30.0), 25) {
            let d = 1e-5 * h;
            let fd = -(hamaker_ss_energy(a, r1, r2, h + d) - hamaker_ss_energy(a, r1, r2, h - d)) / (2.0 * d);
            let f = vdw.force_at_gap(r1, r2, h);
            assert!(rel(f, fd) < 1e-6, "r = ({r1:e}, {r2:e}), H = {h:e}: {f:e} vs FD {fd:e}");
            let fd = -(hamaker_sp_energy(a, r1, h + d) - hamaker_sp_energy(a, r1, h - d)) / (2.0 * d);
            assert!(rel(vdww.force_at_gap(r1, h), fd) < 1e-6);
        }
    }
}

// ---------------------------------------------------------------------------
// Cutoffs

#[test]
fn cutoffs_follow_the_tolerance() {
    let dl = DoubleLayer::paper();
    let lambda = dl.debye_length();
    assert!(rel(dl.cutoff(), 1000f64.ln() * lambda) < 1e-14);
    println!(
        "cutoffs (tol 1e-3): double layer {:.3} nm, van der Waals {:.3} nm",
        dl.cutoff() * 1e9,
        VanDerWaals::paper().cutoff() * 1e9
    );
    assert!(rel(VanDerWaals::paper().cutoff(), nm(0.4) / 1e-3f64.sqrt()) < 1e-14);
    assert_eq!(paper_pair().cutoff(), dl.cutoff(), "the tuple's cutoff is the largest");
    assert_eq!(paper_wall().cutoff(), DoubleLayerWall::paper().cutoff());

    for &tol in &[1e-2, 1e-3, 1e-6] {
        let dl = DoubleLayer::with_species_zeta(Electrolyte::paper(), &[mV(-50.0), mV(-10.0)])
            .unwrap()
            .with_tolerance(tol)
            .unwrap();
        let dlw = DoubleLayerWall::paper().with_tolerance(tol).unwrap();
        let (n, kappa, kt) = electrolyte(1e-3, 1.0, 80.2, T20);
        for form in [VdwForm::SmallGap, VdwForm::Hamaker] {
            let vdw = VanDerWaals::new(0.8e-20, nm(0.4), form).unwrap().with_tolerance(tol).unwrap();
            let vdww = VanDerWaalsWall::new(0.8e-20, nm(0.4), form).unwrap().with_tolerance(tol).unwrap();
            let untrunc = vdw.with_tolerance(1e-14).unwrap();
            let untrunc_w = vdww.with_tolerance(1e-14).unwrap();
            for &(ri, rj) in &[(R, R), (nm(5.0), nm(500.0)), (nm(500.0), nm(500.0))] {
                let c_vdw = untrunc.force_at_gap(ri, rj, 0.0).abs();
                let c_vdw_w = untrunc_w.force_at_gap(ri, 0.0).abs();
                for k in 0..200 {
                    let h = vdw.cutoff() * (0.5 + 0.02 * k as f64);
                    let err = (vdw.force_at_gap(ri, rj, h) - untrunc.force_at_gap(ri, rj, h)).abs();
                    assert!(err <= tol * c_vdw * (1.0 + 1e-12), "{form:?} pair tol {tol}: error {err:e} at {h:e}");
                    let err = (vdww.force_at_gap(ri, h) - untrunc_w.force_at_gap(ri, h)).abs();
                    assert!(err <= tol * c_vdw_w * (1.0 + 1e-12), "{form:?} wall tol {tol}: error {err:e} at {h:e}");
                }
            }
            // the small-gap cutoff is tight: just inside it the force is tol × contact
            if form == VdwForm::SmallGap {
                let f = vdw.force_at_gap(R, R, vdw.cutoff() * (1.0 - 1e-12)) / vdw.force_at_gap(R, R, 0.0);
                assert!(rel(f, tol) < 1e-9);
            }
        }
        for &(ri, rj) in &[(R, R), (nm(5.0), nm(500.0))] {
            for (si, sj) in [(0u16, 0u16), (0, 1), (1, 1)] {
                let (ti, tj) =
                    (theta(1.0, [-0.05, -0.01][si as usize], kt), theta(1.0, [-0.05, -0.01][sj as usize], kt));
                let c = dl_force(ri * rj / (ri + rj), n, kt, kappa, ti, tj, 0.0);
                for k in 0..200 {
                    let h = dl.cutoff() * (0.5 + 0.02 * k as f64);
                    let exact = dl_force(ri * rj / (ri + rj), n, kt, kappa, ti, tj, h);
                    let err = (dl.force_at_gap(ri, rj, si, sj, h) - exact).abs();
                    assert!(err <= tol * c * (1.0 + 1e-12), "DL tol {tol}: error {err:e} at {h:e}");
                }
                // tight: just inside the cutoff the force is tol × contact
                let f = dl.force_at_gap(ri, rj, si, sj, dl.cutoff() * (1.0 - 1e-12)) / c;
                assert!(rel(f, tol) < 1e-9);
            }
        }
        let c = dlw.force_at_gap(R, 0, 0.0);
        assert!(rel(dlw.force_at_gap(R, 0, dlw.cutoff() * (1.0 - 1e-12)), tol * c) < 1e-9);
        assert_eq!(dlw.force_at_gap(R, 0, dlw.cutoff() * (1.0 + 1e-12)), 0.0);
    }
}

#[test]
fn edges_are_finite_and_documented() {
    let (dl, vdw) = paper_pair();
    // H ≤ 0: the double layer is frozen at its contact value, vdW at H_min
    for &h in &[0.0, -1e-300, nm(-1.0), nm(-30.0), -2.0 * R] {
        assert_eq!(dl.force_at_gap(R, R, 0, 0, h), dl.force_at_gap(R, R, 0, 0, 0.0));
        assert_eq!(vdw.force_at_gap(R, R, h), vdw.force_at_gap(R, R, nm(0.4)));
    }
    // coincident centres
    let g = dryfilm_core::PairGeom::new(Vec3::ZERO, silica_body(R, 0), silica_body(R, 0));
    let o = paper_pair().eval(&g, &mut ((), ()), 0.0);
    assert!(o.force.is_finite() && paper_pair().energy(&g).unwrap().is_finite());
    // energies continue linearly (F = −dU/dH across the clamp)
    let u0 = dl.energy_at_gap(R, R, 0, 0, 0.0);
    let f0 = dl.force_at_gap(R, R, 0, 0, 0.0);
    assert!(rel(dl.energy_at_gap(R, R, 0, 0, nm(-2.0)), u0 + f0 * nm(2.0)) < 1e-12);
    let (um, fm) = (vdw.energy_at_gap(R, R, nm(0.4)), vdw.force_at_gap(R, R, nm(0.4)));
    assert!(rel(vdw.energy_at_gap(R, R, nm(-1.0)), um - fm * nm(-1.4)) < 1e-12);
    // beyond the cutoff everything is zero
    assert_eq!(dl.energy_at_gap(R, R, 0, 0, dl.cutoff() * 1.0001), 0.0);
    assert_eq!(vdw.energy_at_gap(R, R, vdw.cutoff() * 1.0001), 0.0);
    assert_eq!(dl.eval(&pair(R, R, 0, 0, 1.0, Vec3::X), &mut (), 0.0), dryfilm_core::PairOut::ZERO);
}

#[test]
fn switched_off_laws_cost_nothing() {
    let dl = DoubleLayer::new(Electrolyte::paper(), 0.0).unwrap();
    assert!(!dl.active() && dl.cutoff() == f64::NEG_INFINITY);
    let dlw = DoubleLayerWall::new(Electrolyte::paper(), mV(-50.0), 0.0).unwrap();
    assert!(!WallForce::active(&dlw) && WallForce::cutoff(&dlw) == f64::NEG_INFINITY);
    let v = VanDerWaalsWall::new(0.0, nm(0.4), VdwForm::Hamaker).unwrap();
    assert!(!v.active() && WallForce::cutoff(&v) == f64::NEG_INFINITY);
    assert_eq!(std::mem::size_of::<<Dlvo as PairForce>::History>(), 0);
    assert_eq!(std::mem::size_of::<<DlvoWall as WallForce>::History>(), 0);
}

#[test]
fn constructors_validate() {
    let e = Electrolyte::paper();
    let s = DoubleLayer::new(e, -50.0).unwrap_err().to_string();
    assert!(s.contains("zeta") && s.contains("-50"), "{s}");
    assert!(DoubleLayer::with_species_zeta(e, &[]).is_err());
    assert!(DoubleLayer::paper().with_tolerance(0.0).is_err());
    assert!(DoubleLayer::paper().with_tolerance(f64::NAN).is_err());
    let s = DoubleLayerWall::new(e, -0.05, f64::INFINITY).unwrap_err().to_string();
    assert!(s.contains("substrate_zeta"), "{s}");
    let bad = Electrolyte { concentration_mol_per_l: -1.0, ..e };
    assert!(DoubleLayer::new(bad, -0.05).is_err());
    let p = DlvoParams { h_min: -1.0, ..DlvoParams::paper() };
    assert!(p.pair().unwrap_err().to_string().contains("h_min"));
    let p = DlvoParams { particle_zeta: vec![-0.05, 2.0], ..DlvoParams::paper() };
    assert!(p.wall().is_err());
    // paper() constructors equal the validated path
    let p = DlvoParams::paper();
    assert_eq!(p.pair().unwrap(), paper_pair());
    assert_eq!(p.wall().unwrap(), paper_wall());
    assert_eq!(DoubleLayer::new(e, -0.05).unwrap(), DoubleLayer::paper());
}

#[test]
fn species_table_lookup() {
    let dl = DoubleLayer::with_species_zeta(Electrolyte::paper(), &[mV(-50.0), mV(-20.0)]).unwrap();
    assert_eq!(dl.species_count(), 2);
    assert_eq!(dl.zeta(1), mV(-20.0));
    assert_eq!(dl.zeta(9), mV(-20.0), "species beyond the table use the last entry");
    let one = DoubleLayer::paper();
    assert_eq!(one.theta(0), one.theta(u16::MAX));
}

// ---------------------------------------------------------------------------
// Tabulation

#[test]
fn tabulation_signs_and_values() {
    let gaps = log_spaced(nm(0.1), nm(100.0), 40).unwrap();
    assert_eq!(gaps.len(), 40);
    assert!(rel(gaps[0], nm(0.1)) == 0.0 && gaps[39] == nm(100.0));
    let (dl, vdw) = paper_pair();
    let tdl = tabulate_pair(&dl, R, R, &gaps).unwrap();
    let tvdw = tabulate_pair(&vdw, R, R, &gaps).unwrap();
    let tsum = tabulate_pair(&paper_pair(), R, R, &gaps).unwrap();
    for k in 0..gaps.len() {
        let h = gaps[k];
        assert_eq!(tdl[k].0, h);
        assert!(rel(tdl[k].1, dl.force_at_gap(R, R, 0, 0, h)) < 1e-14);
        assert!(tdl[k].1 >= 0.0, "double layer is repulsive: positive");
        assert!(tvdw[k].1 <= 0.0, "van der Waals is attractive: negative");
        assert!((tsum[k].1 - tdl[k].1 - tvdw[k].1).abs() <= 1e-14 * tdl[k].1.abs().max(tvdw[k].1.abs()));
    }
    let (dlw, vdww) = paper_wall();
    let tw = tabulate_wall(&(dlw.clone(), vdww), R, &gaps).unwrap();
    for (k, &(h, f)) in tw.iter().enumerate() {
        let (a, b) = (dlw.force_at_gap(R, 0, h), vdww.force_at_gap(R, h));
        assert!((f - a - b).abs() <= 1e-14 * a.abs().max(b.abs()), "{k}");
    }
    assert!(tabulate_pair(&dl, -1.0, R, &gaps).is_err());
    assert!(tabulate_pair(&dl, R, R, &[f64::NAN]).is_err());
    assert!(tabulate_wall(&dlw, R, &[-2.0 * R]).is_err());
    assert!(log_spaced(1.0, 0.5, 10).is_err() && log_spaced(1.0, 2.0, 1).is_err());
    // a Fig. 4-style table of the paper's DLVO curves (printed with --nocapture)
    println!(
        "{:>10} {:>14} {:>14} {:>14} {:>14}",
        "H [nm]", "F_e pair [N]", "F_w pair [N]", "F_e wall [N]", "F_w wall [N]"
    );
    for &h in &log_spaced(nm(0.1), nm(100.0), 13).unwrap() {
        println!(
            "{:>10.3} {:>14.4e} {:>14.4e} {:>14.4e} {:>14.4e}",
            h * 1e9,
            dl.force_at_gap(R, R, 0, 0, h),
            vdw.force_at_gap(R, R, h),
            dlw.force_at_gap(R, 0, h),
            vdww.force_at_gap(R, h)
        );
    }
}
