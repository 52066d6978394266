//! BAOAB (Leimkuhler & Matthews 2013) with the exact Ornstein–Uhlenbeck step.

use crate::noise::{gaussian3, STREAM_ROTATION, STREAM_TRANSLATION};
use crate::par::for_each_particle;
use crate::{validate_langevin, Integrator, Langevin, Scheme, StepContext};
use dryfilm_core::{KinematicsMut, Particles, Result, Solvent, Vec3};

/// BAOAB splitting of the Langevin equation (the default scheme):
///
/// ```text
/// advance:  B  v ← v + (dt/2) F(x_n)/m
///           A  x ← x + (dt/2) v
///           O  v ← c v + √((1 − c²) kT/m) N,     c = exp(−ξ dt/m)
///           A  x ← x + (dt/2) v
/// [engine recomputes F at x_{n+1}]
/// finish:   B  v ← v + (dt/2) F(x_{n+1})/m
/// ```
///
/// Rotation (no orientation is stored): `advance` applies ω ← ω + (dt/2)T/I
/// and, with [`Langevin::rotational`], the exact OU step on ω with
/// c_r = exp(−ζ dt/I), ζ = 8πμr³; `finish` applies ω ← ω + (dt/2)T/I.
///
/// Validity: second order (deterministic part); the O step is exact, so a
/// free particle has ⟨v_x²⟩ = kT/m exactly for every dt and the scheme is
/// unconditionally stable for it. The long-time diffusion coefficient and
/// the drift under a constant force are both scaled by x coth x with
/// x = ξdt/(2m) (1 + x²/3 + …: 1 + 9·10⁻⁵ at the paper's dt = 0.01 ns).
/// On a contact of frequency ω it is stable for ω dt < 2.
/// Velocity-dependent forces (contact damping) are evaluated with the
/// post-O velocity (the velocity between `advance` and `finish`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Baoab {
    langevin: Langevin,
}

langevin_scheme!(Baoab);

/// Coefficients of the exact OU step over `h` for friction `xi` \[kg/s\] on
/// inertia `m` \[kg\] at noise temperature `kt` \[J\]: (c, σ) with c = exp(−ξh/m)
/// and σ = √((1 − c²) kT/m), computed with expm1 for accuracy at small ξh/m.
#[inline(always)]
pub(crate) fn ou_coefficients(xi: f64, m: f64, h: f64, kt: f64) -> (f64, f64) {
    if xi <= 0.0 {
        return (1.0, 0.0);
    }
    let g = xi * h / m;
    let c = (-g).exp();
    let one_minus_c2 = -(-2.0 * g).exp_m1();
    (c, (one_minus_c2 * kt / m).sqrt())
}

impl Integrator for Baoab {
    fn name(&self) -> &'static str {
        Scheme::Baoab.name()
    }
    fn advance(&mut self, k: KinematicsMut<'_>, force: &[Vec3], torque: &[Vec3], ctx: &StepContext) {
        if !ctx.dt_is_valid() {
            return;
        }
        let l = self.langevin;
        let (h, kt, seed, step) = (ctx.dt, l.noise_kt(), ctx.seed, ctx.step);
        let half = 0.5 * h;
        // The OU coefficients depend only on (r, m): computed once for the
        // first sphere and reused for every sphere equal to it (all of them
        // in a monodisperse scene) — bit for bit the same numbers.
        let first = k.radius.first().copied().zip(k.mass.first().copied());
        let cached = first.map(|(r, m)| (r, m, ou_coefficients(l.xi(r), m, h, kt)));
        for_each_particle(k, force, torque, ctx.parallel, |b, x, v, w| {
            // B
            *v += half * b.force / b.mass;
            // A
            *x += half * *v;
            // O
            let (c, s) = match cached {
                Some((r, m, cs)) if r == b.radius && m == b.mass => cs,
                _ => ou_coefficients(l.xi(b.radius), b.mass, h, kt),
            };
            *v *= c;
            if s > 0.0 {
                *v += s * gaussian3(seed, b.id, step, STREAM_TRANSLATION);
            }
            // A
            *x += half * *v;
            // rotation: B then O
            *w += half * b.torque / b.inertia;
            let zeta = l.zeta(b.radius);
            if zeta > 0.0 {
                let (cr, sr) = ou_coefficients(zeta, b.inertia, h, if l.rotational_noise() { kt } else { 0.0 });
                *w *= cr;
                if sr > 0.0 {
                    *w += sr * gaussian3(seed, b.id, step, STREAM_ROTATION);
                }
            }
        });
    }
    fn finish(&mut self, k: KinematicsMut<'_>, force: &[Vec3], torque: &[Vec3], ctx: &StepContext) {
        if !ctx.dt_is_valid() {
            return;
        }
        let half = 0.5 * ctx.dt;
        for_each_particle(k, force, torque, ctx.parallel, |b, _x, v, w| {
            *v += half * b.force / b.mass;
            *w += half * b.torque / b.inertia;
        });
    }
    fn stability_limit(&self, _particles: &Particles) -> Option<f64> {
        None
    }
    fn langevin(&self) -> &Langevin {
        &self.langevin
    }
    fn scheme(&self) -> Option<Scheme> {
        Some(Scheme::Baoab)
    }
}
