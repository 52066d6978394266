//! Overdamped Brownian dynamics (Ermak–McCammon without hydrodynamic interactions).

use crate::noise::{gaussian3, STREAM_ROTATION, STREAM_TRANSLATION};
use crate::par::for_each_particle;
use crate::{inconsistent, Integrator, Langevin, Scheme, StepContext};
use dryfilm_core::{KinematicsMut, Particles, Result, Solvent, Vec3};

/// Brownian dynamics, the inertia-free limit m/ξ → 0 of the Langevin equation:
///
/// ```text
/// Δx = dt F/ξ + √(2kT dt/ξ) N,   x' = x + Δx,   v' = Δx/dt
/// ```
///
/// The stored velocity is the step's mean velocity Δx/dt (drift plus a noise
/// part of per-component variance 2kT/(ξ dt), which is ≫ kT/m when
/// dt ≪ m/ξ: it is not a thermal velocity, and velocity-dependent forces
/// such as contact damping see it). dt = 0 leaves x and v unchanged.
///
/// Rotation: with [`Langevin::rotational`], ω' = T/ζ + √(2kT/(ζ dt)) N_ω
/// (the mean angular velocity of the step, ζ = 8πμr³); without it there is
/// no rotational friction to make rotation overdamped and ω ← ω + dt T/I as
/// in the inertial schemes.
///
/// Drag is intrinsic to Brownian dynamics: [`Overdamped::new`] stores the
/// thermostat with `drag = true` whatever was passed (so
/// [`Integrator::langevin`] reports what is used), and
/// [`Overdamped::try_new`] rejects `drag = false`.
///
/// Validity: valid on time scales ≫ τ = m/ξ (0.31 ns for the paper's
/// spheres); inertia, ballistic motion and contact elasticity within τ are
/// lost. Diffusion D = kT/ξ and drift F/ξ are exact for a free particle for
/// every dt and the scheme is unconditionally stable for it; on a contact of
/// stiffness k between two equal spheres it needs dt < ξ/k (2ξ/k on the
/// substrate). First order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overdamped {
    langevin: Langevin,
}

impl Overdamped {
    /// The scheme with thermostat `l`, drag forced on (not validated
    /// otherwise; see [`Overdamped::try_new`]).
    pub fn new(l: Langevin) -> Self {
        Self { langevin: Langevin { drag: true, ..l } }
    }
    /// The scheme with a validated thermostat; errors when `l.drag` is false
    /// or [`Langevin::validate`] fails.
    pub fn try_new(l: Langevin) -> Result<Self> {
        if !l.drag {
            return Err(inconsistent("overdamped Brownian dynamics requires drag (mobility 1/xi); set drag = true"));
        }
        l.validate()?;
        Ok(Self::new(l))
    }
}

impl Default for Overdamped {
    /// Drag and noise in water at 20 °C.
    fn default() -> Self {
        Self::new(Langevin::new(Solvent::water_20c()))
    }
}

impl Integrator for Overdamped {
    fn name(&self) -> &'static str {
        Scheme::Overdamped.name()
    }
    fn advance(&mut self, k: KinematicsMut<'_>, force: &[Vec3], torque: &[Vec3], ctx: &StepContext) {
        if !ctx.dt_is_valid() || ctx.dt == 0.0 {
            return;
        }
        let l = self.langevin;
        let (h, kt, seed, step) = (ctx.dt, l.noise_kt(), ctx.seed, ctx.step);
        let rot_noise = l.rotational_noise();
        for_each_particle(k, force, torque, ctx.parallel, |b, x, v, w| {
            let xi = l.xi(b.radius);
            if xi > 0.0 {
                // mean velocity of the step; Δx = h·vbar
                let mut vbar = b.force / xi;
                if kt > 0.0 {
                    vbar += (2.0 * kt / (xi * h)).sqrt() * gaussian3(seed, b.id, step, STREAM_TRANSLATION);
                }
                *x += h * vbar;
                *v = vbar;
            }
            let zeta = l.zeta(b.radius);
            if zeta > 0.0 {
                let mut wbar = b.torque / zeta;
                if rot_noise && kt > 0.0 {
                    wbar += (2.0 * kt / (zeta * h)).sqrt() * gaussian3(seed, b.id, step, STREAM_ROTATION);
                }
                *w = wbar;
            } else {
                *w += h * b.torque / b.inertia;
            }
        });
    }
    fn finish(&mut self, _k: KinematicsMut<'_>, _force: &[Vec3], _torque: &[Vec3], _ctx: &StepContext) {}
    fn stability_limit(&self, _particles: &Particles) -> Option<f64> {
        None
    }
    fn langevin(&self) -> &Langevin {
        &self.langevin
    }
    fn scheme(&self) -> Option<Scheme> {
        Some(Scheme::Overdamped)
    }
}
