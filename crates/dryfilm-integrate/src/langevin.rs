//! Drag and noise settings (the thermostat) shared by all schemes.

use dryfilm_core::error::check_positive;
use dryfilm_core::{Air, Result, Solvent};

/// Stokes drag and Brownian noise settings shared by all schemes.
///
/// * translational drag −ξv with ξ = 6πμr when `drag`;
/// * Brownian force with ⟨R_a R_b⟩ = 2ξk_BT δ_ab δ(t−t') when `brownian`
///   (fluctuation–dissipation: noise requires drag, see [`Langevin::validate`]);
/// * with `rotational`, the rotational drag −ζω, ζ = 8πμr³ (when `drag`) and
///   the matching rotational noise (when `brownian`). Off in the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Langevin {
    /// The liquid: viscosity μ \[Pa s\] and temperature T \[K\].
    pub solvent: Solvent,
    /// Brownian noise on.
    pub brownian: bool,
    /// Translational Stokes drag on.
    pub drag: bool,
    /// Rotational drag 8πμr³ and rotational noise on (off in the paper).
    pub rotational: bool,
    /// The medium of dry spheres (out of the liquid, max(z − r, 0) ≥ h): with
    /// `Some(air)` a dry sphere feels air drag with the Cunningham slip
    /// correction ([`Air::stokes_drag`], [`Air::rotational_drag`]) and the
    /// matching noise (fluctuation–dissipation at the solvent's temperature);
    /// with `None` (the paper: no dry state) it keeps the liquid's friction.
    pub dry_medium: Option<Air>,
}

impl Langevin {
    /// Drag and Brownian noise on, rotational drag/noise off, in `solvent`.
    #[must_use]
    pub const fn new(solvent: Solvent) -> Self {
        Self { solvent, brownian: true, drag: true, rotational: false, dry_medium: None }
    }

    /// The paper's thermostat: water at 20 °C (μ = 1.0e-3 Pa s, T = 293.15 K),
    /// translational drag and noise, no rotational drag.
    #[must_use]
    pub const fn paper() -> Self {
        Self::new(Solvent::water_20c())
    }

    /// The recommended thermostat: as [`Langevin::paper`] plus rotational
    /// drag and noise (ω then thermalises at kT/I instead of being kicked
    /// without dissipation by contact torques).
    #[must_use]
    pub const fn recommended() -> Self {
        Self { rotational: true, ..Self::paper() }
    }

    /// No drag and no noise: plain Newtonian dynamics.
    #[must_use]
    pub const fn none() -> Self {
        Self { solvent: Solvent::water_20c(), brownian: false, drag: false, rotational: false, dry_medium: None }
    }

    /// The same settings with `air` as the medium of dry spheres ([`Self::dry_medium`]).
    #[must_use]
    pub const fn with_dry_medium(self, air: Air) -> Self {
        Self { dry_medium: Some(air), ..self }
    }

    /// The same settings with the noise switched off (deterministic damped dynamics).
    #[must_use]
    pub const fn without_noise(self) -> Self {
        Self { brownian: false, ..self }
    }

    /// Checks the settings: the solvent's viscosity \[Pa s\] and temperature \[K\]
    /// must be > 0 and finite when drag or noise is on, and noise requires
    /// drag (without drag the fluctuation–dissipation balance is broken and
    /// the noise amplitude √(2ξkT) would be zero anyway).
    pub fn validate(&self) -> Result<()> {
        if self.drag || self.brownian {
            check_positive("solvent viscosity [Pa s]", self.solvent.viscosity)?;
            check_positive("solvent temperature [K]", self.solvent.temperature)?;
        }
        if let Some(air) = &self.dry_medium {
            check_positive("air viscosity [Pa s]", air.viscosity)?;
            check_positive("air mean free path [m]", air.mean_free_path)?;
            check_positive("air temperature [K]", air.temperature)?;
        }
        if self.brownian && !self.drag {
            return Err(dryfilm_core::Error::Conflict {
                field: "Langevin::brownian",
                other: "Langevin::drag",
                reason: "Brownian noise requires drag (fluctuation-dissipation); set drag = true or brownian = false",
            });
        }
        Ok(())
    }

    /// Translational drag coefficient in use for a sphere of radius `r` \[m\]:
    /// 6πμr when `drag`, else 0 \[kg/s\].
    #[inline]
    #[must_use]
    pub fn xi(&self, r: f64) -> f64 {
        if self.drag {
            self.solvent.stokes_drag(r)
        } else {
            0.0
        }
    }

    /// Rotational drag coefficient in use for a sphere of radius `r` \[m\]:
    /// 8πμr³ when `drag` and `rotational`, else 0 \[N m s\].
    #[inline]
    #[must_use]
    pub fn zeta(&self, r: f64) -> f64 {
        if self.drag && self.rotational {
            self.solvent.rotational_drag(r)
        } else {
            0.0
        }
    }

    /// Thermal energy used by the noise, k_B T when `brownian`, else 0 \[J\].
    #[inline]
    #[must_use]
    pub fn noise_kt(&self) -> f64 {
        if self.brownian {
            self.solvent.kt()
        } else {
            0.0
        }
    }

    /// Friction of a sphere of radius `r` \[m\], in the liquid (`dry` false)
    /// or out of it (`dry` true): in the liquid ξ = [`Self::xi`], ζ =
    /// [`Self::zeta`]; out of it the [`Self::dry_medium`]'s drag (the same
    /// switches `drag` and `rotational` apply). Without a dry medium (the
    /// paper: none is modelled) a dry sphere keeps the liquid's friction.
    #[inline]
    #[must_use]
    pub fn friction(&self, r: f64, dry: bool) -> crate::Friction {
        match (&self.dry_medium, dry) {
            (Some(air), true) => crate::Friction {
                xi: if self.drag { air.stokes_drag(r) } else { 0.0 },
                zeta: if self.drag && self.rotational { air.rotational_drag(r) } else { 0.0 },
            },
            _ => crate::Friction { xi: self.xi(r), zeta: self.zeta(r) },
        }
    }

    /// True when rotational noise is applied.
    #[inline]
    #[must_use]
    pub fn rotational_noise(&self) -> bool {
        self.brownian && self.rotational
    }

    /// Momentum relaxation time τ = m/ξ \[s\] of a sphere of mass `m` \[kg\] and
    /// radius `r` \[m\] (infinite without drag).
    #[must_use]
    pub fn momentum_relaxation_time(&self, m: f64, r: f64) -> f64 {
        let xi = self.xi(r);
        if xi > 0.0 {
            m / xi
        } else {
            f64::INFINITY
        }
    }
}

impl Default for Langevin {
    /// [`Langevin::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn validation() {
        assert!(Langevin::paper().validate().is_ok());
        assert!(Langevin::none().validate().is_ok());
        assert!(Langevin::recommended().validate().is_ok());
        let bad = Langevin { drag: false, ..Langevin::paper() };
        assert!(bad.validate().is_err());
        let bad = Langevin::new(Solvent { viscosity: -1.0, temperature: 300.0 });
        assert!(bad.validate().is_err());
        let bad = Langevin::new(Solvent { viscosity: 1e-3, temperature: f64::NAN });
        assert!(bad.validate().is_err());
        // a dry medium switches a dry sphere to air drag, and only a dry one
        let air = dryfilm_core::Air::at_20c();
        let l = Langevin::paper().with_dry_medium(air);
        let r = 25e-9;
        assert_eq!(l.friction(r, true).xi, air.stokes_drag(r));
        assert_eq!(l.friction(r, false).xi, Langevin::paper().xi(r));
        assert_eq!(Langevin::paper().friction(r, true).xi, Langevin::paper().xi(r));
        // ≈ 1.65e-12 kg/s at r = 25 nm (Cunningham C_c ≈ 5.2), against 4.71e-10 in water
        assert!((l.friction(r, true).xi / 1.654e-12 - 1.0).abs() < 2e-3, "{}", l.friction(r, true).xi);
        assert_eq!(l.friction(r, true).zeta, 0.0, "no rotational drag unless rotational is on");
        let lr = Langevin { rotational: true, ..l };
        assert_eq!(lr.friction(r, true).zeta, air.rotational_drag(r));
        let bad = Langevin { dry_medium: Some(dryfilm_core::Air { viscosity: -1.0, ..air }), ..l };
        assert!(bad.validate().is_err());
        // without drag or noise the solvent is irrelevant
        let ok = Langevin { solvent: Solvent { viscosity: -1.0, temperature: 0.0 }, ..Langevin::none() };
        assert!(ok.validate().is_ok());
    }
}
