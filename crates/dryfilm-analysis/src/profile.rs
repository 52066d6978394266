//! Coverage and the vertical number-density profile.

use dryfilm_core::error::check_positive;
use dryfilm_core::{Domain, Error, Result, Vec3};

/// Area of the hexagonal Voronoi cell of a sphere of unit radius in a
/// close-packed monolayer: 2√3 \[-\] (times r² gives m²).
pub const HEX_CELL_AREA_PER_R2: f64 = 2.0 * 1.732_050_807_568_877_2;

/// Coverage ratio C = Σ_i 2√3 r_i² / A \[-\] (the paper's N·2√3 r²/(Lx Ly) for
/// equal spheres): 1 for one close-packed monolayer. `radii` \[m\], `area` \[m²\].
pub fn coverage<I: IntoIterator<Item = f64>>(radii: I, area: f64) -> Result<f64> {
    check_positive("coverage area [m^2]", area)?;
    let mut s = 0.0;
    for r in radii {
        check_positive("radius [m]", r)?;
        s += HEX_CELL_AREA_PER_R2 * r * r;
    }
    Ok(s / area)
}

/// Number density of sphere centres versus height.
#[derive(Debug, Clone, PartialEq)]
pub struct DensityProfile {
    /// Bin centres z \[m\].
    pub z: Vec<f64>,
    /// Number density n_k / (A · dz) \[m⁻³\].
    pub density: Vec<f64>,
    /// Centres per bin n_k \[-\].
    pub counts: Vec<usize>,
    /// Bin width dz \[m\].
    pub bin_width: f64,
    /// Centres outside `[0, z_max)` (below the substrate or above `z_max`) \[-\].
    pub outside: usize,
}

/// Number-density profile ρ(z) of sphere centres \[m⁻³\] in bins of width
/// `bin_width` \[m\] from z = 0 to `z_max` \[m\]: `ceil(z_max / bin_width)` bins,
/// the last one possibly narrower (each is normalised by its own width).
pub fn density_profile(positions: &[Vec3], domain: &Domain, bin_width: f64, z_max: f64) -> Result<DensityProfile> {
    check_positive("density profile bin_width [m]", bin_width)?;
    check_positive("density profile z_max [m]", z_max)?;
    let nb = (z_max / bin_width).ceil();
    if nb > 1e7 {
        return Err(Error::invalid("density profile bin_width [m]", bin_width, ">= z_max / 1e7 (at most 1e7 bins)"));
    }
    let mut nb = (nb as usize).max(1);
    while nb > 1 && (nb - 1) as f64 * bin_width >= z_max {
        nb -= 1;
    }
    let mut counts = vec![0usize; nb];
    let mut outside = 0;
    for p in positions {
        if !p.z.is_finite() {
            return Err(Error::invalid("position z [m]", p.z, "finite"));
        }
        if p.z >= 0.0 && p.z < z_max {
            let k = ((p.z / bin_width) as usize).min(nb - 1);
            counts[k] += 1;
        } else {
            outside += 1;
        }
    }
    let area = domain.area();
    let mut z = Vec::with_capacity(nb);
    let mut density = Vec::with_capacity(nb);
    for (k, &c) in counts.iter().enumerate() {
        let lo = k as f64 * bin_width;
        let hi = ((k + 1) as f64 * bin_width).min(z_max);
        z.push(0.5 * (lo + hi));
        density.push(c as f64 / (area * (hi - lo)));
    }
    Ok(DensityProfile { z, density, counts, bin_width, outside })
}
