//! Reference point patterns for tests and calibration: perfect lattices
//! commensurate with a periodic box.

use dryfilm_core::error::check_positive;
use dryfilm_core::{Error, Result};
use glam::DVec2;

/// A point pattern in a periodic box.
#[derive(Debug, Clone, PartialEq)]
pub struct Pattern {
    /// Points in `[0, lx) × [0, ly)` \[m\].
    pub points: Vec<DVec2>,
    /// Box length in x \[m\].
    pub lx: f64,
    /// Box length in y \[m\].
    pub ly: f64,
}

/// A triangular (hexagonal close-packed 2-D) lattice of spacing `a` \[m\] with
/// `nx` points per row and `ny` rows (`ny` even, so the box
/// `nx·a × ny·a·√3/2` is commensurate). Row j is shifted by a/2 when j is odd.
pub fn triangular_lattice(nx: usize, ny: usize, a: f64) -> Result<Pattern> {
    check_positive("lattice spacing a [m]", a)?;
    if nx == 0 {
        return Err(Error::invalid("lattice nx", 0.0, ">= 1"));
    }
    if ny == 0 || ny % 2 == 1 {
        return Err(Error::invalid("lattice ny", ny as f64, "even and >= 2"));
    }
    let h = a * 3f64.sqrt() / 2.0;
    let mut points = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            let x = (i as f64 + if j % 2 == 1 { 0.5 } else { 0.0 }) * a;
            points.push(DVec2::new(x, j as f64 * h));
        }
    }
    Ok(Pattern { points, lx: nx as f64 * a, ly: ny as f64 * h })
}

/// A square lattice of spacing `a` \[m\], `nx × ny` points in the box `nx·a × ny·a`.
pub fn square_lattice(nx: usize, ny: usize, a: f64) -> Result<Pattern> {
    check_positive("lattice spacing a [m]", a)?;
    if nx == 0 || ny == 0 {
        return Err(Error::invalid("lattice nx·ny", (nx * ny) as f64, ">= 1"));
    }
    let points = (0..ny).flat_map(|j| (0..nx).map(move |i| DVec2::new(i as f64 * a, j as f64 * a))).collect();
    Ok(Pattern { points, lx: nx as f64 * a, ly: ny as f64 * a })
}
