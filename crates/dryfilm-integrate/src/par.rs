//! The per-particle loop, serial or on the ambient rayon pool.

use dryfilm_core::{KinematicsMut, ParticleId, Vec3};
use rayon::prelude::*;

/// Smallest number of particles a rayon task handles (and the size below
/// which the loop stays serial). One particle update costs ~50–100 ns
/// (mostly the noise), so a task of 256 particles (~15–25 µs) keeps the
/// scheduling overhead (~1 µs per task) at a few per cent while the paper's
/// 841–1683 spheres still split over several threads.
pub const PAR_MIN_LEN: usize = 256;

/// Read-only data of one particle handed to a scheme's update.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body {
    pub radius: f64,
    pub mass: f64,
    pub inertia: f64,
    pub id: ParticleId,
    pub force: Vec3,
    pub torque: Vec3,
}

/// Calls `f(body, pos, vel, omega)` for every particle. The update of one
/// particle only depends on its own data, so the result is the same for any
/// thread count. Slices of different lengths: only the common prefix is
/// visited.
#[inline]
pub(crate) fn for_each_particle<F>(k: KinematicsMut<'_>, force: &[Vec3], torque: &[Vec3], parallel: bool, f: F)
where
    F: Fn(&Body, &mut Vec3, &mut Vec3, &mut Vec3) + Sync + Send,
{
    let n = [
        k.pos.len(),
        k.vel.len(),
        k.omega.len(),
        k.radius.len(),
        k.mass.len(),
        k.inertia.len(),
        k.id.len(),
        force.len(),
        torque.len(),
    ]
    .into_iter()
    .min()
    .unwrap_or(0);
    let (radius, mass, inertia, id) = (&k.radius[..n], &k.mass[..n], &k.inertia[..n], &k.id[..n]);
    let body = |i: usize| Body {
        radius: radius[i],
        mass: mass[i],
        inertia: inertia[i],
        id: id[i],
        force: force[i],
        torque: torque[i],
    };
    let (pos, vel, omega) = (&mut k.pos[..n], &mut k.vel[..n], &mut k.omega[..n]);
    if parallel && n > PAR_MIN_LEN {
        pos.par_iter_mut()
            .zip(vel.par_iter_mut())
            .zip(omega.par_iter_mut())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, ((x, v), w))| f(&body(i), x, v, w));
    } else {
        for (i, ((x, v), w)) in pos.iter_mut().zip(vel.iter_mut()).zip(omega.iter_mut()).enumerate() {
            f(&body(i), x, v, w);
        }
    }
}
