//! Deterministic checks (noise off): order of accuracy on a damped harmonic
//! oscillator against its closed form, drift under a constant force,
//! free-particle stability limits (exact statements) and contact stability
//! limits, and dt = 0.

mod common;
use common::*;
use dryfilm_core::{Particles, Vec3};
use dryfilm_integrate::stability::{is_stable, oscillator_stability_limit, Oscillator};
use dryfilm_integrate::{AnyIntegrator, Gjf, Integrator, Langevin, Scheme, StepContext};

fn ctx(dt: f64, step: u64) -> StepContext {
    StepContext::new(dt, step, 1, false).unwrap()
}

/// One sphere on a spring k to the origin (1-D along x), noise off, drag on:
/// ẍ = −ω0² x − γ ẋ with γ = 1/τ, ω0 = 3/τ. Returns x at the sample times
/// `t_j = j·sample` (j = 1..=n_samples), sample a multiple of dt.
fn oscillator_run(scheme: Scheme, k: f64, dt: f64, sample: f64, n_samples: usize, x0: f64) -> Vec<f64> {
    let l = Langevin::paper().without_noise();
    let mut integ = AnyIntegrator::try_new(scheme, l).unwrap();
    let mut p = free_spheres(1);
    p.pos_mut()[0] = Vec3::new(x0, 0.0, 0.0);
    let m = p.mass()[0];
    let mut f = vec![Vec3::new(-k * x0, 0.0, 0.0)];
    let mut t = vec![Vec3::ZERO];
    if scheme == Scheme::Gjf {
        // start GJF from the on-site state (x0, v0 = 0)
        let u = Gjf::new(l).half_step_from_on_site(Vec3::ZERO, f[0], m, R, dt).unwrap();
        p.vel_mut()[0] = u;
    }
    let per = (sample / dt).round() as usize;
    assert!((per as f64 * dt - sample).abs() < 1e-9 * sample);
    let mut out = Vec::new();
    let mut n = 0u64;
    for _ in 0..n_samples {
        for _ in 0..per {
            step(&mut integ, &mut p, &mut f, &mut t, &ctx(dt, n), |p, f, _| {
                f[0] = Vec3::new(-k * p.pos()[0].x, 0.0, 0.0);
            });
            n += 1;
        }
        out.push(p.pos()[0].x);
    }
    out
}

/// Closed form of ẍ = −ω0² x − γẋ, x(0) = x0, ẋ(0) = 0 (underdamped).
fn damped_exact(t: f64, x0: f64, w0: f64, gamma: f64) -> f64 {
    let wd = (w0 * w0 - 0.25 * gamma * gamma).sqrt();
    (-0.5 * gamma * t).exp() * x0 * ((wd * t).cos() + gamma / (2.0 * wd) * (wd * t).sin())
}

type Exact = Box<dyn Fn(f64) -> f64>;

/// Order of accuracy: the largest error of x over 40 sample times in
/// [0, 4τ] for dt = τ/50, τ/100, τ/200 (overdamped: ẋ = −(k/ξ)x over
/// [0, τ/2] with dt = τ/200, τ/400, τ/800). Error ratios on halving dt
/// must be 2 ± 10 % (first order) or 4 ± 10 % (second order).
#[test]
fn order_of_accuracy_on_damped_oscillator() {
    let tau = tau();
    let m = mass();
    let (w0, gamma) = (3.0 / tau, 1.0 / tau);
    let k = m * w0 * w0;
    let x0 = 1e-9;
    for scheme in Scheme::ALL {
        let (dts, sample, n_samples, exact): (Vec<f64>, f64, usize, Exact) = if scheme.is_inertial() {
            (
                vec![tau / 50.0, tau / 100.0, tau / 200.0],
                tau / 10.0,
                40,
                Box::new(move |t| damped_exact(t, x0, w0, gamma)),
            )
        } else {
            let rate = k / xi();
            (vec![tau / 200.0, tau / 400.0, tau / 800.0], tau / 40.0, 20, Box::new(move |t| x0 * (-rate * t).exp()))
        };
        let errs: Vec<f64> = dts
            .iter()
            .map(|&dt| {
                let xs = oscillator_run(scheme, k, dt, sample, n_samples, x0);
                xs.iter().enumerate().map(|(j, x)| (x - exact((j + 1) as f64 * sample)).abs() / x0).fold(0.0, f64::max)
            })
            .collect();
        let ratios = [errs[0] / errs[1], errs[1] / errs[2]];
        let want = 2f64.powi(scheme.order() as i32);
        println!(
            "{scheme}: max |x error|/x0 = {:.3e} {:.3e} {:.3e}, ratios {ratios:.3?} (expected {want})",
            errs[0], errs[1], errs[2]
        );
        for r in ratios {
            assert!((r / want - 1.0).abs() < 0.1, "{scheme}: error ratio {r} not ≈ {want}");
        }
    }
}

/// Terminal drift under a constant force F (noise off, dt = τ/3, 300 steps:
/// transients decay below 10⁻¹⁵). Position drift Δx/dt: F/ξ exactly for
/// Euler, GJF and overdamped; (F/ξ)·x coth x, x = ξdt/2m, for BAOAB.
/// Stored velocity: the same, except GJF's 2GJ u = (F/ξ)/√b, b = 1/(1+x).
#[test]
fn drift_under_constant_force() {
    let tau = tau();
    let dt = tau / 3.0;
    let fz = 1e-12; // N
    let vd = fz / xi();
    let x: f64 = 1.0 / 6.0;
    for scheme in Scheme::ALL {
        let mut integ = AnyIntegrator::try_new(scheme, Langevin::paper().without_noise()).unwrap();
        let mut p = free_spheres(1);
        let mut f = vec![Vec3::new(0.0, 0.0, fz)];
        let mut t = vec![Vec3::ZERO];
        let mut last = 0.0;
        for n in 0..300 {
            last = p.pos()[0].z;
            step(&mut integ, &mut p, &mut f, &mut t, &ctx(dt, n), |_, _, _| {});
        }
        let drift = (p.pos()[0].z - last) / dt;
        let (want_drift, want_v) = match scheme {
            Scheme::Baoab => (vd * x / x.tanh(), vd * x / x.tanh()),
            Scheme::Gjf => (vd, vd * (1.0 + x).sqrt()),
            _ => (vd, vd),
        };
        println!("{scheme}: drift {:.8} F/xi, stored v {:.8} F/xi", drift / vd, p.vel()[0].z / vd);
        // positions ~ 1e-10 m, increments ~ 1e-13 m: rounding of x_{n+1} - x_n ≈ 1e-13 relative
        assert!((drift / want_drift - 1.0).abs() < 1e-9, "{scheme}: drift {drift} vs {want_drift}");
        assert!((p.vel()[0].z / want_v - 1.0).abs() < 1e-12, "{scheme}: v {} vs {want_v}", p.vel()[0].z);
    }
}

/// Explicit and semi-implicit Euler, free particle with drag, no noise:
/// v_n = (1 − ξdt/m)ⁿ v_0 exactly, so the scheme is stable iff
/// dt ≤ 2m/ξ. The reported limit is exactly 2m/ξ (2I/ζ with rotational
/// drag, which is then the smaller one: 2I/ζ = 0.3·2m/ξ for solid spheres).
/// Just below the limit |v| decays, just above it grows, at the limit it is
/// conserved, each matching |1 − a|ⁿ to 10⁻⁹.
#[test]
fn euler_free_particle_stability_limit_is_exact() {
    for scheme in [Scheme::ExplicitEuler, Scheme::SemiImplicitEuler] {
        for rotational in [false, true] {
            let l = Langevin { rotational, ..Langevin::paper().without_noise() };
            let integ0 = AnyIntegrator::try_new(scheme, l).unwrap();
            let p0 = free_spheres(1);
            let (m, inertia) = (p0.mass()[0], p0.inertia()[0]);
            let xi = xi();
            let zeta = l.solvent.rotational_drag(R);
            let lim_t = 2.0 * m / xi;
            let lim_r = 2.0 * inertia / zeta;
            let want = if rotational { lim_t.min(lim_r) } else { lim_t };
            let lim = integ0.stability_limit(&p0).unwrap();
            assert!((lim / want - 1.0).abs() < 1e-15, "{scheme}: limit {lim} vs {want}");
            if rotational {
                assert!((lim_r / lim_t - 0.3).abs() < 1e-12);
            }
            for factor in [0.6, 0.999, 1.0, 1.001, 1.4] {
                let dt = factor * want;
                let mut integ = integ0;
                let mut p = free_spheres(1);
                p.vel_mut()[0] = Vec3::new(1.0, -0.5, 0.25);
                p.omega_mut()[0] = Vec3::new(1e6, 2e6, -3e6);
                // component ratios: |v|² of ~1e-160 would underflow into subnormals
                let (v0, w0) = (p.vel()[0].x, p.omega()[0].x);
                let zero = vec![Vec3::ZERO];
                let nsteps = 200;
                for n in 0..nsteps {
                    let c = ctx(dt, n);
                    integ.advance(p.kinematics_mut(), &zero, &zero, &c);
                    integ.finish(p.kinematics_mut(), &zero, &zero, &c);
                }
                let (g_v, g_w) = ((p.vel()[0].x / v0).abs(), (p.omega()[0].x / w0).abs());
                let a_t = xi * dt / m;
                let want_v = (1.0 - a_t).abs().powi(nsteps as i32);
                assert!((g_v / want_v - 1.0).abs() < 1e-9, "{scheme} x{factor}: |v| growth {g_v} vs {want_v}");
                let growth = if rotational {
                    let want_w = (1.0 - zeta * dt / inertia).abs().powi(nsteps as i32);
                    assert!((g_w / want_w - 1.0).abs() < 1e-9, "{scheme} x{factor}: |w| growth {g_w} vs {want_w}");
                    if lim_r < lim_t {
                        g_w
                    } else {
                        g_v
                    }
                } else {
                    g_v
                };
                if factor < 1.0 {
                    assert!(growth < 1.0, "{scheme}: unstable below the limit (x{factor})");
                } else if factor > 1.0 {
                    assert!(growth > 1.0, "{scheme}: stable above the limit (x{factor})");
                } else {
                    assert!((growth - 1.0).abs() < 1e-9, "{scheme}: not marginal at the limit: {growth}");
                }
            }
        }
    }
}

/// BAOAB, GJF and overdamped are unconditionally stable for a free particle:
/// no limit reported, and at dt = 100τ (noise on, 200 steps) the state stays
/// finite and |v| bounded by the thermal scale (noise off: |v| does not grow;
/// GJF's velocity factor a = (1 − x)/(1 + x) → −1 at large dt, so its |v|
/// decays only slowly there).
#[test]
fn unconditionally_stable_schemes() {
    for scheme in [Scheme::Baoab, Scheme::Gjf, Scheme::Overdamped] {
        for noise in [true, false] {
            let l = if noise { Langevin::recommended() } else { Langevin::recommended().without_noise() };
            let mut integ = AnyIntegrator::try_new(scheme, l).unwrap();
            let mut p = free_spheres(10);
            assert_eq!(integ.stability_limit(&p), None);
            for v in p.vel_mut() {
                *v = Vec3::new(1.0, 2.0, 3.0);
            }
            let zero = vec![Vec3::ZERO; 10];
            for n in 0..200 {
                let c = ctx(100.0 * tau(), n);
                integ.advance(p.kinematics_mut(), &zero, &zero, &c);
                integ.finish(p.kinematics_mut(), &zero, &zero, &c);
            }
            assert!(p.pos().iter().chain(p.vel()).chain(p.omega()).all(|v| v.is_finite()), "{scheme}");
            let vmax = p.vel().iter().map(|v| v.length()).fold(0.0, f64::max);
            if noise {
                // overdamped: v is the mean velocity, noise √(2kT/(ξ dt)) per component
                let scale = if scheme == Scheme::Overdamped {
                    (2.0 * kt() / (xi() * 100.0 * tau())).sqrt()
                } else {
                    (kt() / mass()).sqrt()
                };
                assert!(vmax < 10.0 * scale, "{scheme}: |v| = {vmax}");
            } else {
                assert!(vmax <= Vec3::new(1.0, 2.0, 3.0).length(), "{scheme}: |v| = {vmax} grew");
            }
        }
    }
}

/// The contact stability limits measured by `stability::oscillator_stability_limit`
/// on the schemes' own code agree with the closed forms for a spring k and
/// drag γ = ξ/m (no dashpot), ω = √(k/m): explicit Euler γ/ω² (underdamped),
/// semi-implicit Euler 4/(γ + √(γ² + 4ω²)), BAOAB and GJF 2/ω, overdamped
/// 2ξ/k. Then a noise-free run of 20000 steps at 0.95× and 1.05× the
/// measured limit (with and without a dashpot c = 0.5 m ω0 for the inertial
/// schemes) decays and grows respectively (amplitude over the last 2000
/// steps vs the first 2000). (A dashpot on the overdamped scheme's mean
/// velocity is unstable for c > ξ at any dt: Brownian dynamics has no
/// velocity to damp.)
#[test]
fn contact_stability_limits() {
    let (m, xi) = (mass(), xi());
    let tau = tau();
    let gamma = xi / m;
    for w0 in [3.0 / tau, 30.0 / tau] {
        let k = m * w0 * w0;
        for scheme in Scheme::ALL {
            let integ = AnyIntegrator::try_new(scheme, Langevin::paper().without_noise()).unwrap();
            let osc = Oscillator::new(m, R, 0.4 * m * R * R, k, 0.0).unwrap();
            let lim = oscillator_stability_limit(&integ, &osc).unwrap();
            let want = match scheme {
                Scheme::ExplicitEuler => gamma / (w0 * w0),
                Scheme::SemiImplicitEuler => 4.0 / (gamma + (gamma * gamma + 4.0 * w0 * w0).sqrt()),
                Scheme::Baoab | Scheme::Gjf => 2.0 / w0,
                Scheme::Overdamped => 2.0 * xi / k,
            };
            println!("{scheme} w0 tau = {:.0}: measured limit {:.6e} s, closed form {want:.6e} s", w0 * tau, lim);
            assert!((lim / want - 1.0).abs() < 1e-6, "{scheme}: {lim} vs {want}");
            // the same with noise on: the limit is a property of the linear part
            let noisy = AnyIntegrator::try_new(scheme, Langevin::paper()).unwrap();
            let lim_noisy = oscillator_stability_limit(&noisy, &osc).unwrap();
            assert!((lim_noisy / lim - 1.0).abs() < 1e-6, "{scheme}: noisy {lim_noisy} vs {lim}");
            // runs below/above, with and without a dashpot (c = 0.5 m ω0)
            let dashpots: &[f64] = if scheme.is_inertial() { &[0.0, 0.5 * m * w0] } else { &[0.0] };
            for &c in dashpots {
                let osc = Oscillator::new(m, R, 0.4 * m * R * R, k, c).unwrap();
                let lim = oscillator_stability_limit(&integ, &osc).unwrap();
                assert!(is_stable(&integ, &osc, 0.98 * lim) && !is_stable(&integ, &osc, 1.02 * lim));
                for (factor, grows) in [(0.95, false), (1.05, true)] {
                    let g = run_oscillator_growth(scheme, k, c, factor * lim, 20000);
                    assert!(
                        if grows { g > 1.0 } else { g < 1.0 },
                        "{scheme} c = {c:e}: amplitude ratio {g} at {factor} x limit"
                    );
                }
            }
        }
    }
}

/// Amplitude growth max|x| over the last 2000 steps / max|x| over the first
/// 2000; ∞ as soon as |x| exceeds 10⁶ times its initial value.
fn run_oscillator_growth(scheme: Scheme, k: f64, c: f64, dt: f64, nsteps: u64) -> f64 {
    let mut integ = AnyIntegrator::try_new(scheme, Langevin::paper().without_noise()).unwrap();
    let mut p = free_spheres(1);
    p.pos_mut()[0].x = 1e-9;
    let mut f = vec![Vec3::new(-k * 1e-9, 0.0, 0.0)];
    let mut t = vec![Vec3::ZERO];
    let (mut first, mut last) = (0.0f64, 0.0f64);
    for n in 0..nsteps {
        step(&mut integ, &mut p, &mut f, &mut t, &ctx(dt, n), |p, f, _| {
            f[0] = Vec3::new(-k * p.pos()[0].x - c * p.vel()[0].x, 0.0, 0.0);
        });
        let a = p.pos()[0].x.abs();
        if a.is_nan() || a >= 1e6 * 1e-9 {
            return f64::INFINITY; // blew up
        }
        if n < 2000 {
            first = first.max(a);
        }
        if n >= nsteps - 2000 {
            last = last.max(a);
        }
    }
    last / first
}

/// dt = 0 leaves every scheme's state bit-identical (and finite), with and
/// without noise and rotation, for arbitrary forces; so do negative and
/// non-finite dt (which `StepContext::new` rejects).
#[test]
fn zero_dt_leaves_state_unchanged() {
    let n = 50;
    let make = || {
        let mut p = free_spheres(n);
        for i in 0..n {
            let s = i as f64;
            p.pos_mut()[i] = Vec3::new(1e-7 * s, -2e-8 * s, 3e-8);
            p.vel_mut()[i] = Vec3::new(0.1 * s, -0.2, 0.3);
            p.omega_mut()[i] = Vec3::new(1e6, -2e6 * s, 3e5);
        }
        p
    };
    let f: Vec<Vec3> = (0..n).map(|i| Vec3::new(1e-9, -2e-9 * i as f64, 5e-10)).collect();
    let t: Vec<Vec3> = (0..n).map(|i| Vec3::new(1e-17 * i as f64, 0.0, -1e-17)).collect();
    assert!(StepContext::new(-1.0, 0, 0, false).is_err());
    assert!(StepContext::new(f64::NAN, 0, 0, false).is_err());
    assert!(StepContext::new(f64::INFINITY, 0, 0, false).is_err());
    for scheme in Scheme::ALL {
        for l in [Langevin::paper(), Langevin::recommended(), Langevin::none()] {
            let mut integ = AnyIntegrator::new(scheme, l);
            for dt in [0.0, -1e-12, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut p = make();
                let before = p.clone();
                for step_no in [0, 1, u64::MAX] {
                    for parallel in [false, true] {
                        let c = StepContext { dt, step: step_no, seed: 7, parallel };
                        integ.advance(p.kinematics_mut(), &f, &t, &c);
                        integ.finish(p.kinematics_mut(), &f, &t, &c);
                    }
                }
                assert_eq!(p, before, "{scheme} {l:?} dt = {dt}");
                assert!(p.pos().iter().chain(p.vel()).chain(p.omega()).all(|v| v.is_finite()));
            }
        }
    }
}

/// Mismatched slice lengths never panic: only the common prefix is updated.
#[test]
fn short_force_slices_do_not_panic() {
    for scheme in Scheme::ALL {
        let mut integ = AnyIntegrator::new(scheme, Langevin::recommended());
        let mut p: Particles = free_spheres(5);
        let before = p.clone();
        let f = vec![Vec3::X * 1e-9; 3];
        let t = vec![Vec3::ZERO; 5];
        let c = ctx(1e-11, 0);
        integ.advance(p.kinematics_mut(), &f, &t, &c);
        integ.finish(p.kinematics_mut(), &f, &t, &c);
        assert_eq!(&p.pos()[3..], &before.pos()[3..], "{scheme}");
        assert_eq!(&p.vel()[3..], &before.vel()[3..], "{scheme}");
        assert_ne!(&p.vel()[..3], &before.vel()[..3], "{scheme}");
    }
}
