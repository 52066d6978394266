//! The paper's explicit Euler scheme and the semi-implicit (symplectic) Euler scheme.

use crate::noise::{gaussian3, STREAM_ROTATION, STREAM_TRANSLATION};
use crate::par::{for_each_particle, Body};
use crate::{euler_free_limit, validate_langevin, Integrator, Langevin, Scheme, StepContext};
use dryfilm_core::{KinematicsMut, Particles, Result, Solvent, Vec3};

/// Per-step constants of the Euler forms.
#[derive(Clone, Copy)]
struct EulerStep {
    l: Langevin,
    kt: f64,
    h: f64,
    seed: u64,
    step: u64,
}

impl EulerStep {
    fn new(l: &Langevin, ctx: &StepContext) -> Self {
        Self { l: *l, kt: l.noise_kt(), h: ctx.dt, seed: ctx.seed, step: ctx.step }
    }

    /// Velocity increment h·(F − ξv + R)/m, with the Brownian impulse
    /// h·R = √(2ξkT h)·N (per-component variance of R: 2ξkT/h) \[m/s\].
    #[inline(always)]
    fn dv(&self, b: &Body, v: Vec3) -> Vec3 {
        let xi = self.l.xi(b.radius);
        let mut imp = self.h * (b.force - xi * v);
        if self.kt > 0.0 && xi > 0.0 {
            imp += (2.0 * xi * self.kt * self.h).sqrt() * gaussian3(self.seed, b.id, self.step, STREAM_TRANSLATION);
        }
        imp / b.mass
    }

    /// Angular velocity increment h·(T − ζω + R_ω)/I \[rad/s\].
    #[inline(always)]
    fn dw(&self, b: &Body, w: Vec3) -> Vec3 {
        let zeta = self.l.zeta(b.radius);
        let mut imp = self.h * (b.torque - zeta * w);
        if self.kt > 0.0 && zeta > 0.0 && self.l.rotational_noise() {
            imp += (2.0 * zeta * self.kt * self.h).sqrt() * gaussian3(self.seed, b.id, self.step, STREAM_ROTATION);
        }
        imp / b.inertia
    }
}

/// The paper's explicit Euler scheme, exactly Eqs. 12–13:
///
/// ```text
/// v' = v + dt (F − ξ v + R)/m,   x' = x + dt v        (old v)
/// ω' = ω + dt (T [− ζ ω + R_ω])/I
/// ```
///
/// with R Gaussian of per-component variance 2ξkT/dt (the paper's
/// σ = √(6ξkT/dt) is the norm of the 3-vector), ζ = 8πμr³ and R_ω of
/// variance 2ζkT/dt only with [`Langevin::rotational`]. Everything happens
/// in `advance`; `finish` does nothing.
///
/// Validity: first order; stable for a free particle only when
/// dt < 2m/ξ (and dt < 2I/ζ with rotational drag); for an undamped
/// oscillator of frequency ω it is unconditionally unstable and with
/// damping rate γ it needs dt < γ/ω² (see [`crate::advisor`]). The
/// stationary kinetic temperature is too high: ⟨v_x²⟩ = (kT/m)/(1 − ξdt/2m)
/// exactly for a free particle, while the long-time diffusion coefficient is
/// exactly kT/ξ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExplicitEuler {
    langevin: Langevin,
}

langevin_scheme!(ExplicitEuler);

impl Integrator for ExplicitEuler {
    fn name(&self) -> &'static str {
        Scheme::ExplicitEuler.name()
    }
    fn advance(&mut self, k: KinematicsMut<'_>, force: &[Vec3], torque: &[Vec3], ctx: &StepContext) {
        if !ctx.dt_is_valid() {
            return;
        }
        let s = EulerStep::new(&self.langevin, ctx);
        for_each_particle(k, force, torque, ctx.parallel, |b, x, v, w| {
            let dv = s.dv(b, *v);
            *x += s.h * *v;
            *v += dv;
            *w += s.dw(b, *w);
        });
    }
    fn finish(&mut self, _k: KinematicsMut<'_>, _force: &[Vec3], _torque: &[Vec3], _ctx: &StepContext) {}
    fn stability_limit(&self, particles: &Particles) -> Option<f64> {
        euler_free_limit(&self.langevin, particles)
    }
    fn langevin(&self) -> &Langevin {
        &self.langevin
    }
    fn scheme(&self) -> Option<Scheme> {
        Some(Scheme::ExplicitEuler)
    }
}

/// Semi-implicit (symplectic) Euler:
///
/// ```text
/// v' = v + dt (F − ξ v + R)/m,   x' = x + dt v'       (new v)
/// ω' = ω + dt (T [− ζ ω + R_ω])/I
/// ```
///
/// with the same noise as [`ExplicitEuler`]. All in `advance`.
///
/// Validity: first order; the velocity recursion is the explicit Euler one,
/// so for a free particle it is stable for dt < 2m/ξ with
/// ⟨v_x²⟩ = (kT/m)/(1 − ξdt/2m) and D = kT/ξ exactly. Unlike explicit Euler
/// it is stable on an undamped oscillator for ω dt < 2 (with damping γ:
/// dt < 4/(γ + √(γ² + 4ω²))).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SemiImplicitEuler {
    langevin: Langevin,
}

langevin_scheme!(SemiImplicitEuler);

impl Integrator for SemiImplicitEuler {
    fn name(&self) -> &'static str {
        Scheme::SemiImplicitEuler.name()
    }
    fn advance(&mut self, k: KinematicsMut<'_>, force: &[Vec3], torque: &[Vec3], ctx: &StepContext) {
        if !ctx.dt_is_valid() {
            return;
        }
        let s = EulerStep::new(&self.langevin, ctx);
        for_each_particle(k, force, torque, ctx.parallel, |b, x, v, w| {
            *v += s.dv(b, *v);
            *x += s.h * *v;
            *w += s.dw(b, *w);
        });
    }
    fn finish(&mut self, _k: KinematicsMut<'_>, _force: &[Vec3], _torque: &[Vec3], _ctx: &StepContext) {}
    fn stability_limit(&self, particles: &Particles) -> Option<f64> {
        euler_free_limit(&self.langevin, particles)
    }
    fn langevin(&self) -> &Langevin {
        &self.langevin
    }
    fn scheme(&self) -> Option<Scheme> {
        Some(Scheme::SemiImplicitEuler)
    }
}
