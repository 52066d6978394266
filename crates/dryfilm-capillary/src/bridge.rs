//! Pendular capillary bridges between spheres out of the liquid:
//! [`CapillaryBridge`] (sphere–sphere, a [`PairForce`]) and
//! [`CapillaryBridgeWall`] (sphere–substrate, a [`WallForce`]).
//!
//! # Force (Rabinovich et al., Langmuir 21, 10992 (2005))
//!
//! A liquid bridge of fixed volume V between two spheres (effective radius
//! R* = r_i r_j/(r_i + r_j)) at surface gap S pulls them together with
//!
//! ```text
//! F = 4πγR* cos θ / (1 + S/(2d)),    2d = √(S² + V/(πR*)) − S
//! ```
//!
//! 2d is the axial length of liquid beyond the gap (the two immersion depths
//! d_sp-sp of Rabinovich's Eq. 7 with R → 2R*), so that, with b² = V/(πR*),
//! F = 4πγR* cos θ (1 − S/√(S² + b²)). Against the substrate (R* = r)
//! Rabinovich's sphere–plate form F = 4πγr cos θ/(1 + S/d_sp-pl),
//! d_sp-pl = √(S² + V/(πr)) − S, is the same expression. At contact
//! F = 4πγR* cos θ: 2πγr cos θ = 5.71 nN between two of the paper's spheres
//! (γ = 72.75 mN/m, θ = 60°, r = 25 nm) and 11.43 nN against the substrate.
//! The second, "filling angle" term of Rabinovich's Eq. (2πγ r sin α
//! sin(θ + α)) is O(α²) and omitted, as in their simplified form.
//!
//! The force is central, on the line of centres (normal of the substrate),
//! and frozen at its contact value for S < 0 (overlap, where the contact law
//! acts). Its potential at fixed V is
//! U(S) = −4πγR* cos θ [√(S² + b²) − S] + U₀, with U₀ such that U(S_c) = 0
//! ([`CapillaryBridge::energy_at`]; linear for S < 0).
//!
//! # Rupture (Lian, Thornton & Adams, J. Colloid Interface Sci. 161, 138 (1993))
//!
//! The bridge breaks at the gap S_c = (1 + θ/2) V^{1/3} (θ in rad), for the
//! pair and, as commonly assumed, for the substrate.
//!
//! # Formation and state (the history)
//!
//! A pair is dry when at least one of its spheres is
//! ([`Body::dry`](dryfilm_core::Body::dry): its bottom at or above the
//! interface; every point of a dry sphere's surface, so the contact point,
//! is then above the liquid), a sphere–substrate pair when the sphere is. A
//! bridge forms
//!
//! * **on emergence**: the pair was wet at its last evaluation within the
//!   law's cutoff (the largest S_c) and is dry now, at a gap within the
//!   rupture distance S_c of the bridge it would form (the receding film
//!   leaves its liquid in the narrow gap), or
//! * **on contact**: a dry pair touches (gap ≤ 0).
//!
//! It keeps the volume it formed with ([`Bridge`], the law's `History`) and
//! breaks beyond S_c, or when the pair is wet again (the liquid then
//! belongs to the film). A dry pair that approaches without touching forms
//! no bridge: the law is hysteretic (forms on contact, breaks at S_c > 0).
//!
//! # Volume
//!
//! [`BridgeVolume::Kelvin`] (default): the bridge forms in equilibrium with
//! the vapour at relative humidity RH, its meridional meniscus radius the
//! Kelvin radius r_K = γV_m/(R_g T ln(1/RH)) (the azimuthal curvature of the
//! neck, ≈ 1/√(2R*d), is neglected against 1/r_K). At contact the meniscus
//! spans 2d (pair) or d (substrate) along the axis with the contact angle θ
//! at both ends, so d = r_K cos θ (pair), d = 2 r_K cos θ (substrate), and in
//! both cases V = 4πR* r_K² cos²θ, b = 2 r_K cos θ. Water at 20 °C and the
//! default RH = 50 %: r_K = 0.777 nm; for two paper spheres V = 2.37e-26 m³
//! (V^{1/3} = 2.87 nm), S_c = 4.38 nm; sphere–substrate V = 4.74e-26 m³,
//! S_c = 5.52 nm. [`BridgeVolume::Fixed`] gives every bridge the same V.
//!
//! Units: SI (m, m³, N, J, rad).

use dryfilm_core::error::{check_positive, check_range};
use dryfilm_core::units::{AVOGADRO, BOLTZMANN};
use dryfilm_core::{BodyOut, PairForce, PairGeom, PairOut, Result, Vec3, WallForce, WallGeom};
use std::f64::consts::PI;

use crate::geometry::{PAPER_CONTACT_ANGLE, WATER_SURFACE_TENSION};

/// Molar volume of liquid water at 20 °C, M/ρ = 18.015 g/mol / 998.2 kg/m³
/// \[m³/mol\].
pub const WATER_MOLAR_VOLUME: f64 = 18.015e-3 / 998.2;
/// Default relative humidity of the air for the Kelvin bridge volume, 50 %
/// \[-\] (an assumption: the paper is silent; a laboratory value).
pub const DEFAULT_RELATIVE_HUMIDITY: f64 = 0.5;
/// Temperature of the paper, 20 °C \[K\].
const PAPER_TEMPERATURE: f64 = 293.15;

/// Kelvin radius r_K = γ V_m / (R_g T ln(1/RH)) \[m\] of a meniscus in
/// equilibrium with vapour at relative humidity `relative_humidity` ∈ (0, 1)
/// (surface tension `surface_tension` \[N/m\], molar volume `molar_volume`
/// \[m³/mol\], temperature `temperature` \[K\]); R_g = N_A k_B. The radius is
/// that of the (concave) meridional curvature; +∞ at RH = 1.
#[must_use]
pub fn kelvin_radius(surface_tension: f64, molar_volume: f64, temperature: f64, relative_humidity: f64) -> f64 {
    surface_tension * molar_volume / (AVOGADRO * BOLTZMANN * temperature * (1.0 / relative_humidity).ln())
}

/// How the volume of a new bridge is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BridgeVolume {
    /// Every bridge holds this volume \[m³\].
    Fixed(f64),
    /// Capillary condensation at contact: V = 4πR* r_K² cos²θ with the
    /// Kelvin radius of water (molar volume [`WATER_MOLAR_VOLUME`]) at
    /// `relative_humidity` ∈ (0, 1) and `temperature` \[K\].
    Kelvin {
        /// Relative humidity of the air \[-\].
        relative_humidity: f64,
        /// Temperature \[K\].
        temperature: f64,
    },
}

impl Default for BridgeVolume {
    /// Kelvin at RH = 50 %, 20 °C.
    fn default() -> Self {
        Self::Kelvin { relative_humidity: DEFAULT_RELATIVE_HUMIDITY, temperature: PAPER_TEMPERATURE }
    }
}

/// State of one bridge (the laws' `History`): its volume \[m³\], 0 when
/// there is none, and whether the pair was wet at its last evaluation (for
/// the formation on emergence).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Bridge {
    /// Liquid volume of the bridge \[m³\] (0: no bridge).
    pub volume: f64,
    /// The pair (both spheres; the sphere for the substrate) was wet at the
    /// last evaluation with dt > 0, at a gap within the law's cutoff (false
    /// beyond it, so that the state of a wet sphere far from the substrate
    /// is `Default` and costs no storage).
    #[serde(default)]
    pub wet: bool,
}

impl Bridge {
    /// No bridge, not seen wet.
    pub const NONE: Self = Self { volume: 0.0, wet: false };
    /// A bridge of volume `volume` \[m³\].
    #[must_use]
    pub const fn of_volume(volume: f64) -> Self {
        Self { volume, wet: false }
    }
    /// Whether a bridge exists.
    #[must_use]
    pub fn exists(&self) -> bool {
        self.volume > 0.0
    }
}

/// The parameters both bridge laws share.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Params {
    /// γ \[N/m\].
    gamma: f64,
    /// θ \[rad\].
    theta: f64,
    /// cos θ.
    cos_theta: f64,
    /// Volume rule.
    volume: BridgeVolume,
    /// V/R* \[m²\] of the Kelvin rule (0 for a fixed volume).
    volume_per_radius: f64,
    /// Cutoff: S_c of the largest bridge the law forms \[m\].
    cutoff: f64,
}

impl Params {
    /// Validates; `max_r_eff` \[m\] bounds R* for the cutoff of the Kelvin rule.
    fn new(surface_tension: f64, contact_angle: f64, volume: BridgeVolume, max_r_eff: f64) -> Result<Self> {
        check_positive("bridge surface tension [N/m]", surface_tension)?;
        check_range("bridge contact angle [rad]", contact_angle, 0.0, 0.5 * PI - 1e-9, "in [0, pi/2) rad")?;
        let cos_theta = contact_angle.cos();
        let volume_per_radius = match volume {
            BridgeVolume::Fixed(v) => {
                check_positive("bridge volume [m^3]", v)?;
                0.0
            }
            BridgeVolume::Kelvin { relative_humidity, temperature } => {
                check_range("relative humidity [-]", relative_humidity, 1e-12, 1.0 - 1e-12, "in (0, 1)")?;
                check_positive("temperature [K]", temperature)?;
                let rk = kelvin_radius(surface_tension, WATER_MOLAR_VOLUME, temperature, relative_humidity);
                4.0 * PI * rk * rk * cos_theta * cos_theta
            }
        };
        let mut p =
            Self { gamma: surface_tension, theta: contact_angle, cos_theta, volume, volume_per_radius, cutoff: 0.0 };
        let v_max = match volume {
            BridgeVolume::Fixed(v) => v,
            BridgeVolume::Kelvin { .. } => {
                check_positive("largest radius [m]", max_r_eff)?;
                volume_per_radius * max_r_eff
            }
        };
        p.cutoff = p.rupture_distance(v_max);
        Ok(p)
    }

    fn volume_for(&self, r_eff: f64) -> f64 {
        match self.volume {
            BridgeVolume::Fixed(v) => v,
            BridgeVolume::Kelvin { .. } => self.volume_per_radius * r_eff,
        }
    }

    fn rupture_distance(&self, volume: f64) -> f64 {
        (1.0 + 0.5 * self.theta) * volume.cbrt()
    }

    /// Attraction \[N\] (> 0) at gap `gap` for R* and V.
    #[inline]
    fn force(&self, gap: f64, r_eff: f64, volume: f64) -> f64 {
        let s = gap.max(0.0);
        let b2 = volume / (PI * r_eff);
        4.0 * PI * self.gamma * r_eff * self.cos_theta * (1.0 - s / (s * s + b2).sqrt())
    }

    /// U(S) \[J\], zero at rupture, linear below contact.
    fn energy(&self, gap: f64, r_eff: f64, volume: f64) -> f64 {
        let b2 = volume / (PI * r_eff);
        let k = 4.0 * PI * self.gamma * r_eff * self.cos_theta;
        let sc = self.rupture_distance(volume);
        let w = |s: f64| -k * ((s * s + b2).sqrt() - s);
        if gap > sc {
            0.0
        } else if gap >= 0.0 {
            w(gap) - w(sc)
        } else {
            w(0.0) - w(sc) + k * gap
        }
    }

    /// Advances the bridge state and returns the attraction \[N\].
    #[inline]
    fn step(&self, gap: f64, r_eff: f64, any_dry: bool, h: &mut Bridge, dt: f64) -> f64 {
        let mut b = *h;
        if !(gap.is_finite() && r_eff > 0.0) {
            b = Bridge::NONE;
        } else if b.exists() {
            if gap > self.rupture_distance(b.volume) || !any_dry {
                b.volume = 0.0;
            }
        } else if any_dry {
            // on contact, or on emergence within the rupture distance
            let v = self.volume_for(r_eff);
            if gap <= 0.0 || (b.wet && gap <= self.rupture_distance(v)) {
                b.volume = v;
            }
        }
        // the wet flag only matters within S_c (formation on emergence), so
        // beyond the cutoff (the largest S_c) the state stays `Default`: an
        // engine stores no history for a sphere that is only inside the
        // range of another substrate law (the double layer's ≈ 66 nm)
        b.wet = !any_dry && gap.is_finite() && gap <= self.cutoff;
        if dt > 0.0 {
            *h = b;
        }
        if b.exists() {
            self.force(gap, r_eff, b.volume)
        } else {
            0.0
        }
    }
}

/// Getters and closed forms both laws share.
macro_rules! bridge_api {
    ($law:ident) => {
        impl $law {
            /// Surface tension γ \[N/m\].
            pub fn surface_tension(&self) -> f64 {
                self.p.gamma
            }
            /// Contact angle θ \[rad\].
            pub fn contact_angle(&self) -> f64 {
                self.p.theta
            }
            /// The volume rule.
            pub fn volume_rule(&self) -> BridgeVolume {
                self.p.volume
            }
            /// Volume \[m³\] of a bridge formed at effective radius `r_eff` \[m\].
            pub fn volume_for(&self, r_eff: f64) -> f64 {
                self.p.volume_for(r_eff)
            }
            /// Rupture distance S_c = (1 + θ/2) V^{1/3} \[m\] of a bridge of volume `volume` \[m³\].
            pub fn rupture_distance(&self, volume: f64) -> f64 {
                self.p.rupture_distance(volume)
            }
            /// Attraction \[N\] (positive) of a bridge of volume `volume` \[m³\] at
            /// surface gap `gap` \[m\] and effective radius `r_eff` \[m\], whether
            /// or not it would have ruptured there.
            pub fn force_at(&self, gap: f64, r_eff: f64, volume: f64) -> f64 {
                self.p.force(gap, r_eff, volume)
            }
            /// Potential energy \[J\] of a bridge of volume `volume` at gap
            /// `gap` (zero at and beyond rupture; F = −dU/dS below it).
            pub fn energy_at(&self, gap: f64, r_eff: f64, volume: f64) -> f64 {
                self.p.energy(gap, r_eff, volume)
            }
        }
    };
}

/// Sphere–sphere pendular bridge (a [`PairForce`] with a [`Bridge`] per
/// pair); see the [module documentation](self).
///
/// `energy()` is `None`: the force depends on the history (a bridge forms
/// only on contact); [`energy_at`](Self::energy_at) gives the potential of
/// an existing bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapillaryBridge {
    p: Params,
}

impl CapillaryBridge {
    /// A law with surface tension `surface_tension` \[N/m\], contact angle
    /// `contact_angle` \[rad\] in \[0, π/2), the volume rule `volume`, and
    /// the largest sphere radius `max_radius` \[m\] of the scene (the cutoff,
    /// S_c of the largest Kelvin bridge, is that of two such spheres;
    /// ignored for a fixed volume).
    pub fn new(surface_tension: f64, contact_angle: f64, volume: BridgeVolume, max_radius: f64) -> Result<Self> {
        Ok(Self { p: Params::new(surface_tension, contact_angle, volume, 0.5 * max_radius)? })
    }
    /// Water at 20 °C (γ = 72.75 mN/m), θ = 60°, Kelvin volume at RH = 50 %,
    /// spheres up to 25 nm.
    #[must_use]
    pub fn paper() -> Self {
        Self::new(WATER_SURFACE_TENSION, PAPER_CONTACT_ANGLE, BridgeVolume::default(), 25e-9)
            .expect("paper values are valid")
    }
}

bridge_api!(CapillaryBridge);

impl PairForce for CapillaryBridge {
    type History = Bridge;

    fn cutoff(&self) -> f64 {
        self.p.cutoff
    }

    #[inline]
    fn eval(&self, g: &PairGeom, h: &mut Bridge, dt: f64) -> PairOut {
        let f = self.p.step(g.gap, g.effective_radius(), g.i.dry || g.j.dry, h, dt);
        if f == 0.0 {
            return PairOut::ZERO;
        }
        // attraction: i is pulled towards j
        PairOut::central(f * g.n)
    }
}

/// Sphere–substrate pendular bridge (a [`WallForce`] with a [`Bridge`] per
/// sphere), R* = r; see the [module documentation](self).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapillaryBridgeWall {
    p: Params,
}

impl CapillaryBridgeWall {
    /// As [`CapillaryBridge::new`], for the substrate (the cutoff is S_c of
    /// the largest Kelvin bridge, R* = `max_radius`).
    pub fn new(surface_tension: f64, contact_angle: f64, volume: BridgeVolume, max_radius: f64) -> Result<Self> {
        Ok(Self { p: Params::new(surface_tension, contact_angle, volume, max_radius)? })
    }
    /// As [`CapillaryBridge::paper`], against the substrate.
    #[must_use]
    pub fn paper() -> Self {
        Self::new(WATER_SURFACE_TENSION, PAPER_CONTACT_ANGLE, BridgeVolume::default(), 25e-9)
            .expect("paper values are valid")
    }
}

bridge_api!(CapillaryBridgeWall);

impl WallForce for CapillaryBridgeWall {
    type History = Bridge;

    fn cutoff(&self) -> f64 {
        self.p.cutoff
    }

    #[inline]
    fn eval(&self, g: &WallGeom, h: &mut Bridge, dt: f64) -> BodyOut {
        let f = self.p.step(g.gap, g.body.radius, g.body.dry, h, dt);
        if f == 0.0 {
            return BodyOut::ZERO;
        }
        BodyOut { force: Vec3::new(0.0, 0.0, -f), torque: Vec3::ZERO }
    }
}
