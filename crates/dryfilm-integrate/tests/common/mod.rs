//! Helpers shared by the validation tests.
#![allow(dead_code)]

use dryfilm_core::{Material, Particles, Solvent, Vec3};
use dryfilm_integrate::{Integrator, StepContext};

/// Radius of the paper's spheres [m].
pub const R: f64 = 25e-9;

/// Mass of a silica sphere of radius R [kg].
pub fn mass() -> f64 {
    Material::silica().sphere_mass(R)
}

/// Stokes drag of a sphere of radius R in water at 20 °C [kg/s].
pub fn xi() -> f64 {
    Solvent::water_20c().stokes_drag(R)
}

/// Momentum relaxation time τ = m/ξ [s] (≈ 0.306 ns).
pub fn tau() -> f64 {
    mass() / xi()
}

/// k_B T of water at 20 °C [J].
pub fn kt() -> f64 {
    Solvent::water_20c().kt()
}

/// `n` free silica spheres of radius R at rest, at the origin (they do not interact).
pub fn free_spheres(n: usize) -> Particles {
    let mut p = Particles::with_capacity(n);
    for _ in 0..n {
        p.push_sphere(Vec3::ZERO, R, &Material::silica(), 0).unwrap();
    }
    p
}

/// One full step (advance, forces from `force_fn`, finish). `force` and
/// `torque` hold the forces at the current state on entry and at the new
/// state on exit.
pub fn step<I: Integrator + ?Sized, F: FnMut(&Particles, &mut [Vec3], &mut [Vec3])>(
    integ: &mut I,
    p: &mut Particles,
    force: &mut [Vec3],
    torque: &mut [Vec3],
    ctx: &StepContext,
    mut force_fn: F,
) {
    integ.advance(p.kinematics_mut(), force, torque, ctx);
    force_fn(p, force, torque);
    integ.finish(p.kinematics_mut(), force, torque, ctx);
}

/// Mean and standard error of the mean of i.i.d. samples.
pub fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}
