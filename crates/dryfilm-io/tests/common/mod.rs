//! Shared helpers for the dryfilm-io tests.
#![allow(dead_code)]

use dryfilm_core::{Domain, Material, Particles, Vec3};
use std::path::PathBuf;

/// A fresh, empty temporary folder for one test (emptied again by the next run of that test).
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join("dryfilm-io-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Deterministic pseudo-random numbers in [0, 1) (SplitMix64).
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` spheres of radius 25 nm at random in a 1.35 µm film box, with
/// velocities, spins and two species; storage order permuted so ids are not 0..n.
pub fn random_film(n: usize, seed: u64) -> (Particles, Domain) {
    let l = 1350e-9;
    let r = 25e-9;
    let domain = Domain::film(l, l).unwrap();
    let mut rng = Rng(seed);
    let mut p = Particles::new();
    for k in 0..n {
        let pos = Vec3::new(l * rng.next(), l * rng.next(), r + 100e-9 * rng.next());
        p.push_sphere(pos, r * (0.9 + 0.2 * rng.next()), &Material::silica(), (k % 2) as u16).unwrap();
    }
    for i in 0..n {
        p.vel_mut()[i] = Vec3::new(rng.next() - 0.5, rng.next() - 0.5, 1e-3 * (rng.next() - 0.5));
        p.omega_mut()[i] = Vec3::new(1e6 * (rng.next() - 0.5), 0.0, -3e5 * rng.next());
    }
    let mut order: Vec<usize> = (0..n).rev().collect();
    if n > 2 {
        order.swap(0, n / 2);
    }
    p.permute(&order).unwrap();
    (p, domain)
}

/// A triangular monolayer of touching spheres (radius `r`) on the substrate,
/// commensurate with its box.
pub fn triangular_monolayer(nx: usize, ny: usize, r: f64) -> (Particles, Domain) {
    let a = 2.0 * r;
    let (lx, ly) = (nx as f64 * a, ny as f64 * a * 0.75f64.sqrt());
    let domain = Domain::film(lx, ly).unwrap();
    let mut p = Particles::new();
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + 0.5 * (j % 2) as f64) * a;
            let y = j as f64 * a * 0.75f64.sqrt();
            p.push_sphere(Vec3::new(x, y, r), r, &Material::silica(), 0).unwrap();
        }
    }
    (p, domain)
}
