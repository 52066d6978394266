//! Two-dimensional radial distribution function g(r) in a periodic rectangle.

use crate::cells::CellList2;
use crate::voronoi::wrap1;
use dryfilm_core::error::check_positive;
use dryfilm_core::{Error, Result};
use glam::DVec2;

/// Largest number of g(r) bins accepted \[-\].
pub const MAX_BINS: usize = 10_000_000;

/// A 2-D radial distribution function.
///
/// `g[k] = counts[k] / ideal[k]` where `counts[k]` is the number of ordered
/// pairs (i ≠ j, minimum image) with separation in `[k·dr, (k+1)·dr)` and
/// `ideal[k] = N (N − 1) · π((k+1)² − k²) dr² / A` is its expectation for N
/// independent uniform points in the box of area A. With this normalisation
/// ⟨g⟩ = 1 exactly for uniform points (no 1/N bias), so g → 1 at large r.
#[derive(Debug, Clone, PartialEq)]
pub struct Rdf {
    /// Bin centres \[m\].
    pub r: Vec<f64>,
    /// g(r) per bin \[-\] (0 where `ideal` is 0, i.e. fewer than two points).
    pub g: Vec<f64>,
    /// Ordered-pair counts per bin \[-\].
    pub counts: Vec<u64>,
    /// Expected ordered-pair counts per bin for uniform points \[-\]
    /// (`sqrt(ideal)` is the Poisson scale of the counts' noise).
    pub ideal: Vec<f64>,
    /// Bin width dr \[m\].
    pub bin_width: f64,
    /// Number of points N \[-\].
    pub n: usize,
}

/// Radial distribution g(r) of 2-D `points` \[m\] in the periodic box `lx × ly`
/// \[m\], for `r < r_max` \[m\] in `bins` equal bins. `r_max` must not exceed
/// half the shorter box side (minimum image). O(N · ρ r_max²) with a cell list.
pub fn radial_distribution(points: &[DVec2], lx: f64, ly: f64, r_max: f64, bins: usize) -> Result<Rdf> {
    check_positive("box length lx [m]", lx)?;
    check_positive("box length ly [m]", ly)?;
    check_positive("g(r) r_max [m]", r_max)?;
    if r_max > 0.5 * lx.min(ly) {
        return Err(Error::invalid("g(r) r_max [m]", r_max, "<= half the shorter box side"));
    }
    if bins == 0 || bins > MAX_BINS {
        return Err(Error::invalid("g(r) bins", bins as f64, "in 1..=10^7"));
    }
    for p in points {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(Error::invalid("point coordinate [m]", if p.x.is_finite() { p.y } else { p.x }, "finite"));
        }
    }
    let p: Vec<DVec2> = points.iter().map(|q| DVec2::new(wrap1(q.x, lx), wrap1(q.y, ly))).collect();
    let n = p.len();
    let dr = r_max / bins as f64;
    let mut counts = vec![0u64; bins];
    let cl = CellList2::new(&p, lx, ly, r_max);
    cl.for_each_pair_within(&p, r_max, |d| {
        let k = ((d.length() / dr) as usize).min(bins - 1);
        counts[k] += 2;
    });
    let area = lx * ly;
    let pairs = n as f64 * (n as f64 - 1.0).max(0.0);
    let mut r = Vec::with_capacity(bins);
    let mut g = Vec::with_capacity(bins);
    let mut ideal = Vec::with_capacity(bins);
    for (k, &c) in counts.iter().enumerate() {
        let (a, b) = (k as f64 * dr, (k + 1) as f64 * dr);
        let e = pairs * std::f64::consts::PI * (b * b - a * a) / area;
        r.push(0.5 * (a + b));
        ideal.push(e);
        g.push(if e > 0.0 { c as f64 / e } else { 0.0 });
    }
    Ok(Rdf { r, g, counts, ideal, bin_width: dr, n })
}
