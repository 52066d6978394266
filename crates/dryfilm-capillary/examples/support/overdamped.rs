//! Overdamped Brownian dynamics in x–y for the reuse examples: a random
//! monolayer on the substrate under the lateral capillary force plus a
//! soft harmonic contact repulsion.
#![allow(dead_code)]

use dryfilm_core::{Domain, NeighbourQuery, Particles, Vec3};

/// Sphere radius (d = 50 nm) [m].
pub const R: f64 = 25e-9;
/// Time step [s] (0.01 ns, the paper's).
pub const DT: f64 = 1e-11;
/// Thermal energy at 293.15 K [J].
pub const KT: f64 = 1.380_649e-23 * 293.15;
/// Viscosity [Pa s].
pub const MU: f64 = 1e-3;
/// Stiffness of the soft contact repulsion [N/m] (overlaps ~1e-3 r here).
pub const K_REP: f64 = 10.0;

/// SplitMix64 with Box–Muller normals.
pub struct Rng(pub u64);
impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Two independent standard normals.
    pub fn normal2(&mut self) -> (f64, f64) {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        let m = (-2.0 * u.ln()).sqrt();
        let a = 2.0 * std::f64::consts::PI * v;
        (m * a.cos(), m * a.sin())
    }
}

/// Total horizontal force into `work`: `lateral` [N] plus the contact
/// repulsion found through `q`.
pub fn total_force<Q: NeighbourQuery>(q: &Q, lateral: &[Vec3], work: &mut Vec<Vec3>) {
    work.clear();
    work.extend_from_slice(lateral);
    for (i, fi) in work.iter_mut().enumerate() {
        q.for_each_within(i, 2.0 * R, |_, dd| {
            let l = dd.truncate().length();
            if l > 0.0 && l < 2.0 * R {
                *fi -= K_REP * (2.0 * R - l) / l * dd.truncate().extend(0.0);
            }
        });
    }
}

/// One Euler–Maruyama step in x–y under `force` [N]: Stokes drag 6πμr,
/// thermal noise.
pub fn advance(p: &mut Particles, d: &Domain, force: &[Vec3], rng: &mut Rng) {
    let xi = 6.0 * std::f64::consts::PI * MU * R;
    let noise = (2.0 * KT * DT / xi).sqrt();
    for (x, f) in p.pos_mut().iter_mut().zip(force) {
        let (gx, gy) = rng.normal2();
        *x = d.wrap(*x + Vec3::new(f.x / xi * DT + noise * gx, f.y / xi * DT + noise * gy, 0.0));
    }
}

/// Mean number of neighbours per sphere with centre distance below
/// `factor` · 2r.
pub fn contacts(p: &Particles, d: &Domain, factor: f64) -> f64 {
    let pos = p.pos();
    let mut c = 0usize;
    for i in 0..pos.len() {
        for j in i + 1..pos.len() {
            if d.min_image(pos[j] - pos[i]).truncate().length() < factor * 2.0 * R {
                c += 2;
            }
        }
    }
    c as f64 / pos.len() as f64
}
