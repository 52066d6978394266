//! Free Brownian spheres (no systematic forces): equipartition and
//! diffusion for every scheme at dt = τ/30 and τ/3, τ = m/ξ ≈ 0.306 ns
//! (silica, r = 25 nm, water at 20 °C), against the exact stationary
//! statistics of each discrete scheme.
//!
//! Expected values (derived in docs/physics.md (integrators), a = ξdt/m):
//!
//! | scheme | ⟨v_x²⟩ m/kT | D ξ/kT |
//! |---|---|---|
//! | explicit / semi-implicit Euler | 1/(1 − a/2) | 1 |
//! | BAOAB | 1 | x coth x, x = a/2 |
//! | GJF (2GJ velocity) | 1 | 1 |
//! | overdamped | — (v is the step's mean velocity) | 1 |
//!
//! Estimators. Particles are independent, so each particle gives one
//! independent estimate of each quantity and the standard error (SE) is the
//! sample standard deviation over particles / √N. Per particle:
//! * ⟨v²⟩: time average over all measurement steps and the 3 components
//!   (after a burn-in of 10τ, which relaxes ⟨v²⟩ to e⁻²⁰);
//! * D: windows of W = 10τ; with Δ_k the displacement over window k,
//!   D̂ = (⟨Δ_k²⟩ + 2⟨Δ_k Δ_{k+1}⟩)/(2W) per component (the discrete
//!   Green–Kubo sum; correlations with windows further apart are
//!   ~e^{−W/τ}τ/(2W) ≈ 2·10⁻⁶ relative, negligible). The neighbour term
//!   removes the ballistic offset of the MSD that a plain ⟨Δ²⟩/(2W) would
//!   carry (≈ τ/W = 10 %).
//!
//! These tests are ignored in debug builds (minutes there); run them with
//! `cargo test -p dryfilm-integrate --release` (~45 s on 2 cores).
//!
//! Assertions: |estimate − expected| < 4 SE, and the SE itself below an
//! a-priori bound (so a noisy estimate cannot pass by accident). A-priori
//! relative SE of D̂: √(6/(3 N K)) for N particles and K windows (Δ ≈
//! independent Gaussians: Var(Δ²) = 2s⁴, Var(2ΔΔ') = 4s⁴); of ⟨v²⟩:
//! √(2(1+ρ²)/(1−ρ²)/(3 N S)) for an AR(1) velocity with per-step
//! correlation ρ over S steps. Bounds are 1.5× these.

mod common;
use common::*;
use dryfilm_core::Vec3;
use dryfilm_integrate::{AnyIntegrator, Langevin, Scheme, StepContext};

struct Stats {
    v2: (f64, f64),
    d: (f64, f64),
    /// ⟨ω_x²⟩ I/kT per particle (only with rotational)
    w2: (f64, f64),
    n: usize,
    k: usize,
    s: usize,
}

/// Runs `n` free spheres with `scheme` at dt = τ/`steps_per_tau` for
/// `windows` windows of 10τ after a 10τ burn-in.
fn run(scheme: Scheme, steps_per_tau: usize, n: usize, windows: usize, rotational: bool, seed: u64) -> Stats {
    let tau = tau();
    let dt = tau / steps_per_tau as f64;
    let l = Langevin { rotational, ..Langevin::paper() };
    let mut integ = AnyIntegrator::try_new(scheme, l).unwrap();
    let mut p = free_spheres(n);
    let mut f = vec![Vec3::ZERO; n];
    let mut t = vec![Vec3::ZERO; n];
    let w_steps = 10 * steps_per_tau;
    let burn = 10 * steps_per_tau;
    let mut stepno = 0u64;
    let mut go = |p: &mut dryfilm_core::Particles, f: &mut [Vec3], t: &mut [Vec3]| {
        let ctx = StepContext::new(dt, stepno, seed, true).unwrap();
        step(&mut integ, p, f, t, &ctx, |_, _, _| {});
        stepno += 1;
    };
    for _ in 0..burn {
        go(&mut p, &mut f, &mut t);
    }
    let (m, inertia) = (p.mass()[0], p.inertia()[0]);
    let kt = kt();
    let mut sum_v2 = vec![0.0; n];
    let mut sum_w2 = vec![0.0; n];
    let mut sum_d2 = vec![0.0; n];
    let mut sum_dd = vec![0.0; n];
    let mut prev_d = vec![Vec3::ZERO; n];
    let mut start = p.pos().to_vec();
    for k in 0..windows {
        for _ in 0..w_steps {
            go(&mut p, &mut f, &mut t);
            for i in 0..n {
                sum_v2[i] += p.vel()[i].length_squared();
                sum_w2[i] += p.omega()[i].length_squared();
            }
        }
        for i in 0..n {
            let d = p.pos()[i] - start[i];
            sum_d2[i] += d.length_squared();
            if k > 0 {
                sum_dd[i] += d.dot(prev_d[i]);
            }
            prev_d[i] = d;
            start[i] = p.pos()[i];
        }
    }
    let s = windows * w_steps;
    let w_time = w_steps as f64 * dt;
    let d_unit = kt / xi();
    let v2: Vec<f64> = sum_v2.iter().map(|x| x / (3.0 * s as f64) * m / kt).collect();
    let w2: Vec<f64> = sum_w2.iter().map(|x| x / (3.0 * s as f64) * inertia / kt).collect();
    let d: Vec<f64> = (0..n)
        .map(|i| {
            let msd = sum_d2[i] / (3.0 * windows as f64);
            let cross = sum_dd[i] / (3.0 * (windows - 1) as f64);
            (msd + 2.0 * cross) / (2.0 * w_time) / d_unit
        })
        .collect();
    Stats { v2: mean_se(&v2), d: mean_se(&d), w2: mean_se(&w2), n, k: windows, s }
}

fn assert_close(what: &str, (est, se): (f64, f64), expected: f64, se_bound: f64) {
    println!(
        "{what}: measured {est:.5} ± {se:.5} (SE), expected {expected:.5}, deviation {:.2} SE",
        (est - expected) / se
    );
    assert!(se < se_bound, "{what}: SE {se:.3e} above the a-priori bound {se_bound:.3e}");
    assert!((est - expected).abs() < 4.0 * se, "{what}: {est} vs expected {expected}: {:.1} SE", (est - expected) / se);
}

/// a-priori relative SE of D̂
fn d_se_bound(st: &Stats) -> f64 {
    1.5 * (6.0 / (3.0 * st.n as f64 * st.k as f64)).sqrt()
}
/// a-priori relative SE of ⟨v²⟩ for AR(1) correlation ρ per step
fn v2_se_bound(st: &Stats, rho: f64) -> f64 {
    1.5 * (2.0 * (1.0 + rho * rho) / (1.0 - rho * rho) / (3.0 * st.n as f64 * st.s as f64)).sqrt()
}

fn check(scheme: Scheme, steps_per_tau: usize, n: usize, windows: usize) {
    // a seed per scheme and dt, so the checks are statistically independent
    let seed = 20_240_601 + 1000 * scheme as u64 + steps_per_tau as u64;
    let st = run(scheme, steps_per_tau, n, windows, false, seed);
    let a = 1.0 / steps_per_tau as f64; // ξ dt / m
    let x = a / 2.0;
    let (v2_expected, d_expected, rho) = match scheme {
        Scheme::ExplicitEuler | Scheme::SemiImplicitEuler => (1.0 / (1.0 - a / 2.0), 1.0, 1.0 - a),
        Scheme::Baoab => (1.0, x / x.tanh(), (-a).exp()),
        // the 2GJ velocity is ARMA(1,1) with AR coefficient (1-x)/(1+x); its
        // lag-1 correlation is smaller than that, so this bound is conservative
        Scheme::Gjf => (1.0, 1.0, (1.0 - x) / (1.0 + x)),
        Scheme::Overdamped => (f64::NAN, 1.0, 0.0),
    };
    let tag = format!("{scheme} dt = tau/{steps_per_tau}");
    if scheme.is_inertial() {
        assert_close(&format!("{tag}: <v_x^2> m/kT"), st.v2, v2_expected, v2_se_bound(&st, rho) * v2_expected);
    }
    assert_close(&format!("{tag}: D xi/kT"), st.d, d_expected, d_se_bound(&st) * d_expected);
}

// Sample sizes: τ/30: N = 2000, K = 100 windows (a-priori SE(D) = 0.32 %,
// SE(⟨v²⟩) ≈ 0.1 %); τ/3: N = 4000, K = 200 (SE(D) = 0.16 %, enough to
// resolve BAOAB's +0.92 % diffusion bias at 5.8 SE).

#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn explicit_euler_tau_over_30() {
    check(Scheme::ExplicitEuler, 30, 2000, 100);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn explicit_euler_tau_over_3() {
    check(Scheme::ExplicitEuler, 3, 4000, 200);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn semi_implicit_euler_tau_over_30() {
    check(Scheme::SemiImplicitEuler, 30, 2000, 100);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn semi_implicit_euler_tau_over_3() {
    check(Scheme::SemiImplicitEuler, 3, 4000, 200);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn baoab_tau_over_30() {
    check(Scheme::Baoab, 30, 2000, 100);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn baoab_tau_over_3() {
    check(Scheme::Baoab, 3, 4000, 200);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn gjf_tau_over_30() {
    check(Scheme::Gjf, 30, 2000, 100);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn gjf_tau_over_3() {
    check(Scheme::Gjf, 3, 4000, 200);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn overdamped_tau_over_30() {
    check(Scheme::Overdamped, 30, 2000, 100);
}
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn overdamped_tau_over_3() {
    check(Scheme::Overdamped, 3, 4000, 200);
}

/// The BAOAB diffusion bias at τ/3 is resolved: the measurement excludes
/// the unbiased value kT/ξ (by > 3 SE) and agrees with x coth x.
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn baoab_diffusion_bias_is_resolved_at_tau_over_3() {
    let st = run(Scheme::Baoab, 3, 4000, 200, false, 77);
    let x: f64 = 1.0 / 6.0;
    let expected = x / x.tanh();
    assert_close("baoab tau/3 (second seed): D xi/kT", st.d, expected, d_se_bound(&st));
    assert!((st.d.0 - 1.0) / st.d.1 > 3.0, "bias {:.5} not resolved (SE {:.5})", st.d.0 - 1.0, st.d.1);
}

/// Rotational drag and noise (`Langevin::rotational`): ⟨ω_x²⟩ I/kT for the
/// inertial schemes at dt = τ/30; ζ dt/I = (10/3)·dt/τ = 1/9. Expected:
/// Euler forms 1/(1 − ζdt/2I), BAOAB (exact OU) and GJF 1; overdamped:
/// ω is the step's mean angular velocity with ⟨ω_x²⟩ = 2kT/(ζ dt) exactly,
/// i.e. ⟨ω_x²⟩ I/kT = 2 I/(ζ dt) = 18.
/// N = 1000, 10 windows of 10τ: S = 3000 steps.
#[test]
#[cfg_attr(debug_assertions, ignore = "slow statistical test: run with --release")]
fn rotational_equipartition() {
    for scheme in Scheme::ALL {
        let st = run(scheme, 30, 1000, 10, true, 4242 + scheme as u64);
        let ar: f64 = 10.0 / 3.0 / 30.0;
        let (expected, rho) = match scheme {
            Scheme::ExplicitEuler | Scheme::SemiImplicitEuler => (1.0 / (1.0 - ar / 2.0), 1.0 - ar),
            Scheme::Baoab => (1.0, (-ar).exp()),
            Scheme::Gjf => (1.0, (1.0 - ar / 2.0) / (1.0 + ar / 2.0)),
            Scheme::Overdamped => (2.0 / ar, 0.0),
        };
        let bound = v2_se_bound(&st, rho) * expected;
        assert_close(&format!("{scheme} rotational <w_x^2> I/kT"), st.w2, expected, bound);
    }
}
