//! Shared helpers for the integration tests.
#![allow(dead_code)]

use dryfilm_capillary::{LateralCapillary, Visible};
use dryfilm_core::{
    BruteForceQuery, Domain, Environment, Force, InterfaceState, Material, NeighbourQuery, Particles, SystemView, Vec3,
};

/// Sphere radius of the paper (d = 50 nm) [m].
pub const R: f64 = 25e-9;
/// Surface tension default [N/m].
pub const GAMMA: f64 = 72.75e-3;

pub fn env(h: f64) -> Environment {
    Environment { time: 0.0, interface: InterfaceState { height: h, velocity: 0.0 } }
}

/// Spheres of radius `r` at the given positions.
pub fn spheres(pos: &[Vec3], r: f64) -> Particles {
    let mut p = Particles::new();
    for &x in pos {
        p.push_sphere(x, r, &Material::silica(), 0).unwrap();
    }
    p
}

/// Lateral forces with a given query, from a fresh visibility search (the
/// visibility list of an earlier call is dropped first, so that tests of
/// the search are not served by it).
pub fn forces_with<Q: NeighbourQuery>(
    law: &mut LateralCapillary,
    p: &Particles,
    d: &Domain,
    h: f64,
    q: &Q,
) -> Vec<Vec3> {
    let e = env(h);
    let sys = SystemView { particles: p, domain: d, env: &e };
    let mut f = vec![Vec3::ZERO; p.len()];
    let mut t = vec![Vec3::ZERO; p.len()];
    law.invalidate();
    law.accumulate(&sys, q, &mut f, &mut t).unwrap();
    assert!(law.stats().rebuilt || law.stats().protruding < 2);
    assert!(t.iter().all(|t| *t == Vec3::ZERO));
    f
}

/// Lateral forces with a brute-force query of ring width `w`.
pub fn forces(law: &mut LateralCapillary, p: &Particles, d: &Domain, h: f64, w: f64) -> Vec<Vec3> {
    let q = BruteForceQuery { particles: p, domain: d, ring_width: w };
    forces_with(law, p, d, h, &q)
}

/// Visible spheres from `i` with a brute-force query of ring width `w`.
pub fn visible(law: &mut LateralCapillary, p: &Particles, d: &Domain, h: f64, w: f64, i: usize) -> Vec<Visible> {
    let e = env(h);
    let sys = SystemView { particles: p, domain: d, env: &e };
    let q = BruteForceQuery { particles: p, domain: d, ring_width: w };
    let mut out = Vec::new();
    law.visible_from(&sys, &q, i, &mut out).unwrap();
    out
}

/// A perfect hexagonal monolayer of touching spheres (spacing 2r) on the
/// substrate, `nx` × `ny` (ny even) in a commensurate periodic box.
pub fn hex_monolayer(nx: usize, ny: usize, r: f64) -> (Particles, Domain) {
    let a = 2.0 * r;
    let row = 0.5 * 3f64.sqrt() * a;
    let mut pos = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (j % 2) as f64) * a;
            pos.push(Vec3::new(x, j as f64 * row, r));
        }
    }
    (spheres(&pos, r), Domain::film(nx as f64 * a, ny as f64 * row).unwrap())
}

/// Deterministic pseudo-random numbers in [0, 1) (SplitMix64).
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` spheres of radius `r` at random, non-overlapping horizontal
/// positions in an `l` × `l` box, heights around `h` so that about
/// `frac_protruding` of them protrude.
pub fn random_layer(n: usize, l: f64, r: f64, h: f64, frac_protruding: f64, seed: u64) -> (Particles, Domain) {
    let d = Domain::film(l, l).unwrap();
    let mut rng = Rng(seed);
    let mut pos: Vec<Vec3> = Vec::new();
    let mut tries = 0;
    while pos.len() < n && tries < 100_000 {
        tries += 1;
        let x = Vec3::new(rng.next() * l, rng.next() * l, 0.0);
        if pos.iter().all(|p| d.min_image(*p - x).truncate().length() >= 2.0 * r) {
            let z =
                if rng.next() < frac_protruding { h - r + 2.0 * r * (0.05 + 0.9 * rng.next()) } else { h - 1.5 * r };
            pos.push(Vec3::new(x.x, x.y, z));
        }
    }
    assert_eq!(pos.len(), n, "could not place {n} spheres");
    (spheres(&pos, r), d)
}

/// Largest |F| of a set [N].
pub fn max_norm(f: &[Vec3]) -> f64 {
    f.iter().map(|v| v.length()).fold(0.0, f64::max)
}
