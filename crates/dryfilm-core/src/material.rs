//! Materials (bulk properties of spheres and substrate) and the solvent.

use crate::error::{check_positive, check_range, Result};
use crate::units::{celsius, BOLTZMANN};

/// Bulk elastic and inertial properties of a solid.
///
/// The defaults ([`Material::silica`]) are an assumption: the paper does not
/// state the particle material (see docs/physics.md).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Material {
    /// Mass density ρ \[kg/m³\].
    pub density: f64,
    /// Young's modulus E \[Pa\].
    pub youngs_modulus: f64,
    /// Poisson's ratio ν \[-\], in (−1, 0.5).
    pub poisson_ratio: f64,
}

impl Material {
    /// Builds a validated material: ρ > 0, E > 0, −1 < ν < 0.5.
    pub fn new(density: f64, youngs_modulus: f64, poisson_ratio: f64) -> Result<Self> {
        check_positive("density [kg/m^3]", density)?;
        check_positive("youngs_modulus [Pa]", youngs_modulus)?;
        check_range("poisson_ratio [-]", poisson_ratio, -0.999_999, 0.499_999, "in (-1, 0.5)")?;
        Ok(Self { density, youngs_modulus, poisson_ratio })
    }

    /// Amorphous silica: ρ = 2200 kg/m³, E = 73 GPa, ν = 0.17 (assumed default
    /// for both the spheres and the glass substrate).
    pub const fn silica() -> Self {
        Self { density: 2200.0, youngs_modulus: 73.0e9, poisson_ratio: 0.17 }
    }

    /// Shear modulus G = E / (2(1 + ν)) \[Pa\].
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Mass of a sphere of radius `r` \[kg\].
    pub fn sphere_mass(&self, r: f64) -> f64 {
        self.density * crate::units::sphere_volume(r)
    }

    /// Effective Young's modulus of a contact, 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ \[Pa\].
    pub fn effective_modulus(a: &Material, b: &Material) -> f64 {
        1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus
            + (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus)
    }

    /// Effective shear modulus of a contact, 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂ \[Pa\].
    pub fn effective_shear_modulus(a: &Material, b: &Material) -> f64 {
        1.0 / ((2.0 - a.poisson_ratio) / a.shear_modulus() + (2.0 - b.poisson_ratio) / b.shear_modulus())
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::silica()
    }
}

/// The liquid the spheres are suspended in.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Solvent {
    /// Dynamic viscosity μ \[Pa s\].
    pub viscosity: f64,
    /// Absolute temperature T \[K\].
    pub temperature: f64,
}

impl Solvent {
    /// Builds a validated solvent (μ > 0, T > 0).
    pub fn new(viscosity: f64, temperature: f64) -> Result<Self> {
        check_positive("viscosity [Pa s]", viscosity)?;
        check_positive("temperature [K]", temperature)?;
        Ok(Self { viscosity, temperature })
    }

    /// Water at 20 °C as in the paper: μ = 1.0e-3 Pa s, T = 293.15 K.
    pub const fn water_20c() -> Self {
        Self { viscosity: 1.0e-3, temperature: celsius(20.0) }
    }

    /// Thermal energy k_B T \[J\].
    pub fn kt(&self) -> f64 {
        BOLTZMANN * self.temperature
    }

    /// Translational Stokes drag coefficient ξ = 6πμr of a sphere of radius `r` \[kg/s\].
    pub fn stokes_drag(&self, r: f64) -> f64 {
        6.0 * std::f64::consts::PI * self.viscosity * r
    }

    /// Rotational Stokes drag coefficient 8πμr³ of a sphere \[N m s\].
    pub fn rotational_drag(&self, r: f64) -> f64 {
        8.0 * std::f64::consts::PI * self.viscosity * r * r * r
    }

    /// Stokes–Einstein diffusion coefficient D = k_B T / (6πμr) \[m²/s\].
    pub fn diffusion_coefficient(&self, r: f64) -> f64 {
        self.kt() / self.stokes_drag(r)
    }
}

impl Default for Solvent {
    fn default() -> Self {
        Self::water_20c()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn effective_moduli_of_identical_materials() {
        let m = Material::silica();
        let e = Material::effective_modulus(&m, &m);
        assert!((e - 73e9 / (2.0 * (1.0 - 0.17 * 0.17))).abs() < 1e-3);
        let g = Material::effective_shear_modulus(&m, &m);
        assert!((g - m.shear_modulus() / (2.0 * (2.0 - 0.17))).abs() < 1e-3);
        assert!(Material::new(1.0, 1.0, 0.5).is_err());
    }
}
