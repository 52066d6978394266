//! Materials (bulk properties of spheres and substrate), the solvent, the
//! air above the film (for spheres out of the liquid) and the dry van der
//! Waals constants.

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
    #[must_use]
    pub const fn silica() -> Self {
        Self { density: 2200.0, youngs_modulus: 73.0e9, poisson_ratio: 0.17 }
    }

    /// Shear modulus G = E / (2(1 + ν)) \[Pa\].
    #[must_use]
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Mass of a sphere of radius `r` \[kg\].
    #[must_use]
    pub fn sphere_mass(&self, r: f64) -> f64 {
        self.density * crate::units::sphere_volume(r)
    }

    /// Effective Young's modulus of a contact, 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ \[Pa\].
    #[must_use]
    pub fn effective_modulus(a: &Material, b: &Material) -> f64 {
        1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus
            + (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus)
    }

    /// Effective shear modulus of a contact, 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂ \[Pa\].
    #[must_use]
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
    #[must_use]
    pub const fn water_20c() -> Self {
        Self { viscosity: 1.0e-3, temperature: celsius(20.0) }
    }

    /// Thermal energy k_B T \[J\].
    #[must_use]
    pub fn kt(&self) -> f64 {
        BOLTZMANN * self.temperature
    }

    /// Translational Stokes drag coefficient ξ = 6πμr of a sphere of radius `r` \[kg/s\].
    #[must_use]
    pub fn stokes_drag(&self, r: f64) -> f64 {
        6.0 * std::f64::consts::PI * self.viscosity * r
    }

    /// Rotational Stokes drag coefficient 8πμr³ of a sphere \[N m s\].
    #[must_use]
    pub fn rotational_drag(&self, r: f64) -> f64 {
        8.0 * std::f64::consts::PI * self.viscosity * r * r * r
    }

    /// Stokes–Einstein diffusion coefficient D = k_B T / (6πμr) \[m²/s\].
    #[must_use]
    pub fn diffusion_coefficient(&self, r: f64) -> f64 {
        self.kt() / self.stokes_drag(r)
    }
}

impl Default for Solvent {
    fn default() -> Self {
        Self::water_20c()
    }
}

/// Hamaker constant of amorphous silica across air, A_131 ≈ 6.5e-20 J
/// (Bergström, Adv. Colloid Interface Sci. 70, 125 (1997), silica in
/// vacuum/air) \[J\]: the van der Waals attraction of a dry sphere pair
/// (about 8× the silica–water–silica 0.8e-20 J of the wet default).
pub const SILICA_AIR_SILICA_HAMAKER: f64 = 6.5e-20;

/// Default re-wetting depth of a dry sphere, 1 nm \[m\]: a sphere that has
/// left the liquid is wet again only once its bottom is this far below the
/// interface (`dryfilm::sim::next_dry`; docs/physics.md, "Dry spheres":
/// the smallest of 0.5, 1 and 2 nm at which every sphere leaving the
/// paper's films changes state once, measured).
pub const DEFAULT_REWET_DEPTH: f64 = 1e-9;

/// Cut-off (contact) distance of the dry van der Waals force, D₀ = 0.165 nm
/// (Israelachvili, *Intermolecular and Surface Forces*, 3rd ed., §13.6: the
/// "universal" D₀ for which A/(24πD₀²) gives measured surface energies) \[m\]:
/// the gap clamp H_min for dry spheres. With it the Derjaguin small-gap
/// force at contact, A R*/(6D₀²), equals the DMT pull-off 4πR*γ_s with
/// γ_s = A/(24πD₀²) = 31.7 mJ/m² for [`SILICA_AIR_SILICA_HAMAKER`]: 4.97 nN
/// for two 25 nm spheres (well depth A R*/(6D₀) = 8.2e-19 J ≈ 203 kT at
/// 20 °C), 9.95 nN for a sphere on the substrate.
pub const DRY_VDW_CUTOFF: f64 = 0.165e-9;

/// Cunningham slip-correction coefficients (α, β, γ) of
/// C_c = 1 + Kn [α + β exp(−γ/Kn)], Kn = λ/r: Allen & Raabe, Aerosol Sci.
/// Technol. 4, 269 (1985) (solid spheres, fitted with λ = 67.3 nm at
/// 23 °C, 1 atm) \[-\].
pub const CUNNINGHAM_ALLEN_RAABE: (f64, f64, f64) = (1.142, 0.558, 0.999);

/// The kinetic-theory factor of the mean free path, μ = 0.499 ρ c̄ λ (the
/// definition of λ used with the Cunningham correction) \[-\].
pub const MEAN_FREE_PATH_FACTOR: f64 = 0.499;

/// The gas above the film (air), seen by spheres out of the liquid: drag
/// in the slip regime and its thermal noise (fluctuation–dissipation with
/// [`Air::kt`]).
///
/// Translational drag (Stokes with the Cunningham slip correction):
/// ξ = 6πμr / C_c, C_c = 1 + Kn [1.142 + 0.558 exp(−0.999/Kn)], Kn = λ/r
/// ([`CUNNINGHAM_ALLEN_RAABE`]). For the paper's spheres (r = 25 nm) in air
/// at 20 °C (μ = 1.81e-5 Pa s, λ = 68 nm): Kn = 2.72, C_c = 5.158,
/// ξ = 1.654e-12 kg/s (285× less than in water), momentum relaxation time
/// m/ξ = 87 ns, D = kT/ξ = 2.45e-9 m²/s.
///
/// Rotational drag (our choice; no measured slip correction for rotation is
/// at hand): ζ = 8πμr³ / C_r with C_r = 1 + 12·0.499 Kn = 1 + 5.988 Kn, the
/// sum of the two resistances of the continuum (8πμr³) and the
/// free-molecular limit with diffuse re-emission, ζ_fm = (2π/3) ρ c̄ r⁴
/// (shear stress ρ c̄ u_s/4 over the sphere; ρ c̄ = μ/(0.499 λ)). Exact in
/// both limits, the rotational analogue of Cunningham's first-order form
/// 1 + A Kn. At r = 25 nm: C_r = 17.29, ζ = 4.11e-28 N m s, spin relaxation
/// I/ζ = 88 ns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Air {
    /// Dynamic viscosity μ \[Pa s\].
    pub viscosity: f64,
    /// Mean free path λ \[m\].
    pub mean_free_path: f64,
    /// Absolute temperature T \[K\].
    pub temperature: f64,
}

impl Air {
    /// Builds validated air (μ, λ, T > 0 and finite).
    pub fn new(viscosity: f64, mean_free_path: f64, temperature: f64) -> Result<Self> {
        check_positive("air viscosity [Pa s]", viscosity)?;
        check_positive("air mean free path [m]", mean_free_path)?;
        check_positive("air temperature [K]", temperature)?;
        Ok(Self { viscosity, mean_free_path, temperature })
    }

    /// Air at 20 °C and 1 atm: μ = 1.81e-5 Pa s, λ = 68 nm, T = 293.15 K.
    #[must_use]
    pub const fn at_20c() -> Self {
        Self { viscosity: 1.81e-5, mean_free_path: 68e-9, temperature: celsius(20.0) }
    }

    /// Thermal energy k_B T \[J\].
    #[must_use]
    pub fn kt(&self) -> f64 {
        BOLTZMANN * self.temperature
    }

    /// Knudsen number Kn = λ/r of a sphere of radius `r` \[m\] \[-\].
    #[must_use]
    pub fn knudsen(&self, r: f64) -> f64 {
        self.mean_free_path / r
    }

    /// Cunningham slip correction C_c = 1 + Kn [1.142 + 0.558 e^{−0.999/Kn}] \[-\].
    #[must_use]
    pub fn cunningham(&self, r: f64) -> f64 {
        let (a, b, c) = CUNNINGHAM_ALLEN_RAABE;
        let kn = self.knudsen(r);
        1.0 + kn * (a + b * (-c / kn).exp())
    }

    /// Slip correction of the rotational drag, C_r = 1 + 12·0.499·Kn \[-\].
    #[must_use]
    pub fn rotational_slip_correction(&self, r: f64) -> f64 {
        1.0 + 12.0 * MEAN_FREE_PATH_FACTOR * self.knudsen(r)
    }

    /// Translational drag coefficient ξ = 6πμr/C_c of a sphere of radius `r`
    /// \[kg/s\] (slip-corrected Stokes drag; same name as
    /// [`Solvent::stokes_drag`] so that the two media are used alike).
    #[must_use]
    pub fn stokes_drag(&self, r: f64) -> f64 {
        6.0 * std::f64::consts::PI * self.viscosity * r / self.cunningham(r)
    }

    /// Rotational drag coefficient ζ = 8πμr³/C_r \[N m s\].
    #[must_use]
    pub fn rotational_drag(&self, r: f64) -> f64 {
        8.0 * std::f64::consts::PI * self.viscosity * r * r * r / self.rotational_slip_correction(r)
    }

    /// Diffusion coefficient D = k_B T/ξ \[m²/s\] (Stokes–Einstein–Cunningham).
    #[must_use]
    pub fn diffusion_coefficient(&self, r: f64) -> f64 {
        self.kt() / self.stokes_drag(r)
    }
}

impl Default for Air {
    fn default() -> Self {
        Self::at_20c()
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

    #[test]
    fn air_drag_has_the_stated_values_and_limits() {
        use std::f64::consts::PI;
        let air = Air::at_20c();
        let r = 25e-9;
        // C_c from the formula written out, and the issue's ≈ 5.2, ξ ≈ 1.65e-12
        let kn: f64 = 68.0 / 25.0;
        let cc = 1.0 + kn * (1.142 + 0.558 * (-0.999 / kn).exp());
        assert!((air.cunningham(r) / cc - 1.0).abs() < 1e-15 && (cc - 5.1575).abs() < 1e-4);
        let xi = air.stokes_drag(r);
        assert!((xi / (6.0 * PI * 1.81e-5 * r / cc) - 1.0).abs() < 1e-15 && (xi / 1.654e-12 - 1.0).abs() < 1e-3);
        // fluctuation–dissipation partner
        assert!((air.diffusion_coefficient(r) * xi / air.kt() - 1.0).abs() < 1e-15);
        // continuum limit (Kn → 0): Stokes 6πμr and 8πμr³
        let big: f64 = 1e-2;
        assert!((air.stokes_drag(big) / (6.0 * PI * 1.81e-5 * big) - 1.0).abs() < 1e-5);
        assert!((air.rotational_drag(big) / (8.0 * PI * 1.81e-5 * big.powi(3)) - 1.0).abs() < 5e-5);
        // free-molecular limit (Kn → ∞), with ρ c̄ = μ/(0.499 λ):
        // rotation → (2π/3) ρ c̄ r⁴ exactly (diffuse re-emission);
        // translation → 6πμr/(1.7 Kn), within 6 % of Epstein's diffuse
        // (4π/3)(1 + π/8) ρ c̄ r² (Allen & Raabe's fit sits below full accommodation)
        let tiny: f64 = 1e-11;
        let rho_c = 1.81e-5 / (0.499 * 68e-9);
        let zeta_fm = 2.0 * PI / 3.0 * rho_c * tiny.powi(4);
        assert!((air.rotational_drag(tiny) / zeta_fm - 1.0).abs() < 2e-4);
        let epstein = 4.0 * PI / 3.0 * (1.0 + PI / 8.0) * rho_c * tiny * tiny;
        let ratio = air.stokes_drag(tiny) / epstein;
        assert!(ratio > 0.94 && ratio < 1.0, "{ratio}");
        // the paper sphere's numbers in the docs
        let cr = air.rotational_slip_correction(r);
        assert!((cr - 17.287).abs() < 1e-3 && (air.rotational_drag(r) / 4.11e-28 - 1.0).abs() < 2e-3);
        assert!(Air::new(0.0, 68e-9, 293.0).is_err() && Air::new(1.8e-5, f64::NAN, 293.0).is_err());
        assert!(Air::new(1.8e-5, 68e-9, -1.0).is_err());
    }

    #[test]
    fn dry_van_der_waals_numbers() {
        use std::f64::consts::PI;
        let (a, d0, re) = (SILICA_AIR_SILICA_HAMAKER, DRY_VDW_CUTOFF, 12.5e-9);
        let gamma_s = a / (24.0 * PI * d0 * d0);
        assert!((gamma_s / 31.7e-3 - 1.0).abs() < 2e-3, "{gamma_s}");
        // Derjaguin contact force = DMT pull-off 4πR*γ_s (identity) = 4.97 nN
        let f = a * re / (6.0 * d0 * d0);
        assert!((f / (4.0 * PI * re * gamma_s) - 1.0).abs() < 1e-12 && (f / 4.974e-9 - 1.0).abs() < 1e-3);
        let depth_kt = a * re / (6.0 * d0) / (BOLTZMANN * 293.15);
        assert!((depth_kt - 203.0).abs() < 1.0, "{depth_kt}");
    }
}
