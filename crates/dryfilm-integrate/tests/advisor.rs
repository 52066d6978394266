//! The time-step advisor on the paper's defaults: numbers recomputed here
//! from the closed forms, the rule, the scheme limits and the policies.

use dryfilm_core::Error;
use dryfilm_integrate::advisor::{advise, advise_dyn, advise_scheme, AdvisorInput, ContactLoad, DtPolicy};
use dryfilm_integrate::{AnyIntegrator, Baoab, Integrator, Langevin, Scheme};
use std::f64::consts::PI;

const PAPER_DT: f64 = 1e-11; // 0.01 ns

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

#[test]
fn paper_defaults_match_the_closed_forms() {
    let input = AdvisorInput::paper();
    let l = Langevin::paper();
    let rep = advise_scheme(&input, Scheme::ExplicitEuler, l).unwrap();
    // independent computation
    let (r, rho, e, nu) = (25e-9, 2200.0, 73e9, 0.17);
    let m = rho * 4.0 / 3.0 * PI * r * r * r;
    let xi = 6.0 * PI * 1e-3 * r;
    let e_star = e / (2.0 * (1.0 - nu * nu));
    let g = e / (2.0 * (1.0 + nu));
    let g_star = g / (2.0 * (2.0 - nu));
    let f_ref = 2.0 * PI * 72.75e-3 * r;
    let v = 1.0;
    let t_r = PI * r * (rho / g).sqrt() / (0.1631 * nu + 0.8766);
    assert!(rel(rep.mass, m) < 1e-14);
    assert!(rel(rep.momentum_relaxation_time, m / xi) < 1e-14);
    assert!(rel(rep.rayleigh_time, t_r) < 1e-14);
    let beta = -(0.5f64.ln()) / (0.5f64.ln().powi(2) + PI * PI).sqrt();
    for (c, rs, ms) in [(&rep.pair, r / 2.0, m / 2.0), (rep.wall.as_ref().unwrap(), r, m)] {
        let tc = 2.868 * (ms * ms / (rs * e_star * e_star * v)).powf(0.2);
        let delta = (3.0 * f_ref / (4.0 * e_star * rs.sqrt())).powf(2.0 / 3.0);
        let kn = 2.0 * e_star * (rs * delta).sqrt();
        let kt = 8.0 * g_star * (rs * delta).sqrt();
        let eta = 2.0 * (5.0f64 / 6.0).sqrt() * beta * (kn * ms).sqrt();
        assert!(rel(c.contact_time, tc) < 1e-13);
        assert!(rel(c.overlap, delta) < 1e-13);
        // the Hertz force at that overlap is the reference force
        assert!(rel(4.0 / 3.0 * e_star * rs.sqrt() * delta.powf(1.5), f_ref) < 1e-12);
        assert!(rel(c.normal_stiffness, kn) < 1e-13);
        assert!(rel(c.normal_omega, (kn / ms).sqrt()) < 1e-13);
        assert!(rel(c.tangential_omega, (kt / (2.0 / 7.0 * ms)).sqrt()) < 1e-13);
        assert!(rel(c.normal_damping, eta) < 1e-13);
        // explicit Euler on the (underdamped) contact: dt < γ/ω² with the
        // relative coordinate's γ = (ξ + c)/m, ω² = k/m, k = k_n m/m*, c = η m/m*
        let (k_eff, c_eff) = (kn * m / ms, eta * m / ms);
        let (gamma, w2) = ((xi + c_eff) / m, k_eff / m);
        assert!(gamma * gamma < 4.0 * w2, "underdamped");
        let lim = c.stability_limit.unwrap();
        assert!(rel(lim, gamma / w2) < 1e-9, "explicit Euler contact limit {lim} vs {}", gamma / w2);
    }
    assert!(rel(rep.free_particle_limit.unwrap(), 2.0 * m / xi) < 1e-14);
}

#[test]
fn recommendation_follows_the_rule_and_policies_behave() {
    let input = AdvisorInput::paper();
    for scheme in Scheme::ALL {
        let rep = advise_scheme(&input, scheme, Langevin::paper()).unwrap();
        println!("{rep}\n");
        let mut want = f64::INFINITY;
        for lim in rep.limits() {
            want = want.min(if lim.hard { 0.5 * lim.value } else { lim.value });
        }
        assert_eq!(rep.recommended_dt, want);
        assert!(rep.recommended_dt > 0.0 && rep.recommended_dt.is_finite());
        // the recommendation itself passes every policy (with only the
        // dt-independent notes as warnings)
        for pol in [DtPolicy::Ignore, DtPolicy::Warn, DtPolicy::Error] {
            let w = rep.check(rep.recommended_dt, pol).unwrap();
            let want = if pol == DtPolicy::Ignore { 0 } else { rep.notes.len() };
            assert_eq!(w.len(), want, "{scheme} {pol:?}: {w:?}");
        }
        // Brownian dynamics cannot take the Voigt dashpot (η_n > ξ here)
        assert_eq!(!rep.notes.is_empty(), scheme == Scheme::Overdamped, "{scheme}: {:?}", rep.notes);
        // the paper's dt
        let w = rep.check(PAPER_DT, DtPolicy::Warn).unwrap();
        println!("{scheme} at dt = 0.01 ns, policy Warn:");
        for s in &w {
            println!("  {s}");
        }
        match rep.check(PAPER_DT, DtPolicy::Error) {
            Ok(w) => println!("  policy Error: ok with {} warning(s)", w.len()),
            Err(e) => println!("  policy Error: {e}"),
        }
        assert!(rep.check(PAPER_DT, DtPolicy::Ignore).unwrap().is_empty());
        // beyond a hard limit: Error fails with TimeStep, Warn warns
        let hard = rep.limits().into_iter().filter(|l| l.hard).map(|l| l.value).fold(f64::INFINITY, f64::min);
        if hard.is_finite() {
            let dt = 1.5 * hard;
            match rep.check(dt, DtPolicy::Error) {
                Err(Error::TimeStep { dt: d, limit, .. }) => {
                    assert_eq!(d, dt);
                    assert_eq!(limit, hard);
                }
                other => panic!("{scheme}: expected a TimeStep error, got {other:?}"),
            }
            assert!(rep.check(dt, DtPolicy::Warn).unwrap().len() > rep.notes.len());
        }
        // soft limits only warn, even under Error
        let soft = rep.limits().into_iter().filter(|l| !l.hard).map(|l| l.value).fold(f64::INFINITY, f64::min);
        let dt = 1.001 * soft;
        if dt < hard {
            let w = rep.check(dt, DtPolicy::Error).unwrap();
            assert!(w.len() > rep.notes.len(), "{scheme}: soft limit not reported");
        }
    }
}

#[test]
fn thermal_reference_speed_and_overlap_load() {
    // t_c scales as v^(-1/5); an overlap load gives the same k_n for pair and wall R* ratio √2
    let mut input = AdvisorInput::paper();
    let a = advise_scheme(&input, Scheme::Baoab, Langevin::paper()).unwrap();
    input.reference_speed = a.thermal_speed;
    let b = advise_scheme(&input, Scheme::Baoab, Langevin::paper()).unwrap();
    assert!(rel(b.pair.contact_time / a.pair.contact_time, a.thermal_speed.powf(-0.2)) < 1e-12);
    println!("thermal speed {:.4} m/s: t_c(pair) = {:.4} ns", a.thermal_speed, b.pair.contact_time * 1e9);
    input.load = ContactLoad::Overlap(1e-10);
    let c = advise_scheme(&input, Scheme::Baoab, Langevin::paper()).unwrap();
    assert!(rel(c.wall.unwrap().normal_stiffness / c.pair.normal_stiffness, 2f64.sqrt()) < 1e-12);
    // no substrate
    input.substrate = None;
    assert!(advise_scheme(&input, Scheme::Baoab, Langevin::paper()).unwrap().wall.is_none());
}

/// With elastic contacts (no Voigt damping) explicit Euler's only damping on
/// a contact is the Stokes drag: its limit on the sphere–sphere contact is
/// γ/ω² = ξ/(2k_n) (relative coordinate: γ = ξ/m, ω² = 2k_n/m), about
/// 0.0022 ns at the paper's reference load, so the paper's dt = 0.01 ns is
/// rejected under `DtPolicy::Error`, while BAOAB (2/ω-type limit) accepts it.
#[test]
fn explicit_euler_needs_contact_damping_at_the_paper_dt() {
    let input = AdvisorInput { restitution: None, ..AdvisorInput::paper() };
    let rep = advise_scheme(&input, Scheme::ExplicitEuler, Langevin::paper()).unwrap();
    let xi = 6.0 * PI * 1e-3 * 25e-9;
    let want = xi / (2.0 * rep.pair.normal_stiffness);
    assert!(rel(rep.pair.stability_limit.unwrap(), want) < 1e-9);
    println!(
        "explicit Euler, elastic contacts: pair limit {:.4} ns, wall limit {:.4} ns",
        want * 1e9,
        rep.wall.as_ref().unwrap().stability_limit.unwrap() * 1e9
    );
    assert!(matches!(rep.check(PAPER_DT, DtPolicy::Error), Err(Error::TimeStep { .. })));
    let b = advise_scheme(&input, Scheme::Baoab, Langevin::paper()).unwrap();
    assert!(b.check(PAPER_DT, DtPolicy::Error).is_ok());
    println!("BAOAB, elastic contacts: pair limit {:.4} ns", b.pair.stability_limit.unwrap() * 1e9);
}

/// `advise`, `advise_dyn` and `advise_scheme` agree for built-in schemes; a
/// non-built-in integrator gets no contact limits but the rest of the report.
#[test]
fn advise_entry_points_agree() {
    let input = AdvisorInput::paper();
    for scheme in Scheme::ALL {
        let any = AnyIntegrator::new(scheme, Langevin::paper());
        let a = advise(&input, &any).unwrap();
        let boxed: Box<dyn Integrator> = Box::new(any);
        let b = advise_dyn(&input, boxed.as_ref()).unwrap();
        let c = advise_scheme(&input, scheme, Langevin::paper()).unwrap();
        assert_eq!(a, b);
        assert_eq!(a, c);
    }
    /// A user integrator wrapping BAOAB but not declaring a scheme.
    struct Custom(Baoab);
    impl Integrator for Custom {
        fn name(&self) -> &'static str {
            "custom"
        }
        fn advance(
            &mut self,
            k: dryfilm_core::KinematicsMut<'_>,
            f: &[dryfilm_core::Vec3],
            t: &[dryfilm_core::Vec3],
            c: &dryfilm_integrate::StepContext,
        ) {
            self.0.advance(k, f, t, c)
        }
        fn finish(
            &mut self,
            k: dryfilm_core::KinematicsMut<'_>,
            f: &[dryfilm_core::Vec3],
            t: &[dryfilm_core::Vec3],
            c: &dryfilm_integrate::StepContext,
        ) {
            self.0.finish(k, f, t, c)
        }
        fn stability_limit(&self, p: &dryfilm_core::Particles) -> Option<f64> {
            self.0.stability_limit(p)
        }
        fn langevin(&self) -> &Langevin {
            self.0.langevin()
        }
    }
    let r = advise_dyn(&input, &Custom(Baoab::new(Langevin::paper()))).unwrap();
    assert_eq!(r.scheme, "custom");
    assert_eq!(r.contact_limit, None);
    assert!(r.recommended_dt > 0.0);
}
