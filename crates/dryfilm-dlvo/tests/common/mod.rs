//! Independent closed forms and geometry helpers shared by the tests.
//!
//! The closed forms here are written from the formulas as stated in the
//! paper / issue (not from the library's code paths): κ from the constants,
//! the Hamaker force as the term-by-term derivative of the Hamaker energy.
#![allow(dead_code)]

use dryfilm_core::units::{AVOGADRO, BOLTZMANN, ELEMENTARY_CHARGE, VACUUM_PERMITTIVITY};
use dryfilm_core::{Body, PairGeom, Vec3, WallGeom};
use std::f64::consts::PI;

/// Electrolyte numbers computed independently: (n [1/m³], κ [1/m], kT [J]).
pub fn electrolyte(c_mol_per_l: f64, z: f64, eps_r: f64, t: f64) -> (f64, f64, f64) {
    let n = c_mol_per_l * 1.0e3 * AVOGADRO;
    let kt = BOLTZMANN * t;
    let kappa = (2.0 * n * z * z * ELEMENTARY_CHARGE * ELEMENTARY_CHARGE / (VACUUM_PERMITTIVITY * eps_r * kt)).sqrt();
    (n, kappa, kt)
}

pub fn theta(z: f64, zeta: f64, kt: f64) -> f64 {
    (z * ELEMENTARY_CHARGE * zeta / (4.0 * kt)).tanh()
}

/// Double-layer force magnitude (positive = repulsive), R* given.
pub fn dl_force(r_eff: f64, n: f64, kt: f64, kappa: f64, ti: f64, tj: f64, h: f64) -> f64 {
    128.0 * PI * r_eff * n * kt * ti * tj * (-kappa * h).exp() / kappa
}
pub fn dl_energy(r_eff: f64, n: f64, kt: f64, kappa: f64, ti: f64, tj: f64, h: f64) -> f64 {
    dl_force(r_eff, n, kt, kappa, ti, tj, h) / kappa
}

/// L² − (r1+r2)² and L² − (r1−r2)² at centre distance L = r1 + r2 + h,
/// factorised as (L − s)(L + s) so that small gaps keep their digits.
fn hamaker_uv(r1: f64, r2: f64, h: f64) -> (f64, f64) {
    let l = r1 + r2 + h;
    (h * (l + r1 + r2), (l - (r1 - r2)) * (l + (r1 - r2)))
}
/// Hamaker sphere–sphere energy as given in the issue (unequal radii), at gap `h`.
pub fn hamaker_ss_energy(a: f64, r1: f64, r2: f64, h: f64) -> f64 {
    let (u, v) = hamaker_uv(r1, r2, h);
    let p = 2.0 * r1 * r2;
    -a / 6.0 * (p / u + p / v + (u / v).ln())
}
/// −dU/dL of [`hamaker_ss_energy`], differentiated term by term (positive = repulsive), at gap `h`.
pub fn hamaker_ss_force(a: f64, r1: f64, r2: f64, h: f64) -> f64 {
    let l = r1 + r2 + h;
    let (u, v) = hamaker_uv(r1, r2, h);
    let p = 2.0 * r1 * r2;
    a / 6.0 * (-2.0 * p * l / (u * u) - 2.0 * p * l / (v * v) + 2.0 * l / u - 2.0 * l / v)
}
/// Hamaker sphere–plate energy.
pub fn hamaker_sp_energy(a: f64, r: f64, h: f64) -> f64 {
    -a / 6.0 * (r / h + r / (h + 2.0 * r) + (h / (h + 2.0 * r)).ln())
}
/// −dU/dH of [`hamaker_sp_energy`], term by term.
pub fn hamaker_sp_force(a: f64, r: f64, h: f64) -> f64 {
    a / 6.0 * (-r / (h * h) - r / (h + 2.0 * r).powi(2) + 1.0 / h - 1.0 / (h + 2.0 * r))
}

pub fn silica_body(r: f64, species: u16) -> Body {
    Body { radius: r, mass: 2200.0 * 4.0 / 3.0 * PI * r * r * r, species, ..Body::default() }
}

/// A pair at gap `h` along the unit direction `n`.
pub fn pair(ri: f64, rj: f64, si: u16, sj: u16, h: f64, n: Vec3) -> PairGeom {
    PairGeom::new(n.normalize() * (ri + rj + h), silica_body(ri, si), silica_body(rj, sj))
}

pub fn wall(r: f64, s: u16, h: f64) -> WallGeom {
    WallGeom::new(Vec3::new(1e-7, -2e-7, r + h), silica_body(r, s))
}

/// Relative difference (exact zeros compare equal).
pub fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        ((a - b) / b).abs()
    }
}

/// `n` log-spaced gaps from `lo` to `hi` [m].
pub fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| lo * (hi / lo).powf(k as f64 / (n - 1) as f64)).collect()
}
