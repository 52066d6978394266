//! Closed forms of Hertz–Mindlin contact mechanics (free functions, for the
//! time-step advisor and for tests).
//!
//! All inputs are SI: effective mass m* \[kg\], effective radius R* \[m\],
//! effective Young's modulus E* \[Pa\], effective shear modulus G* \[Pa\],
//! overlap δ \[m\], impact speed v \[m/s\]. The functions never panic: a
//! non-positive overlap gives zero force, energy and stiffness; an impact
//! speed of 0 gives an infinite contact time and zero peak overlap; other
//! out-of-domain inputs (negative moduli, NaN) propagate as NaN.

use std::f64::consts::PI;

/// Dimensionless constant of the elastic Hertz contact time,
/// t_c = C (m*² / (R* E*² v))^{1/5}, C = 2 (15/16)^{2/5} · (2/5) B(2/5, 1/2)
/// = 2.868 265 699 195 33… (the "2.868" of the literature).
pub const HERTZ_CONTACT_TIME_FACTOR: f64 = 2.868_265_699_195_331_5;

/// Hertz normal elastic force (4/3) E* √R* δ^{3/2} \[N\] (0 for δ ≤ 0).
#[inline]
pub fn hertz_force(e_eff: f64, r_eff: f64, overlap: f64) -> f64 {
    if overlap > 0.0 {
        4.0 / 3.0 * e_eff * (r_eff * overlap).sqrt() * overlap
    } else {
        0.0
    }
}

/// Hertz elastic energy (8/15) E* √R* δ^{5/2} \[J\] (0 for δ ≤ 0); its
/// derivative with respect to δ is [`hertz_force`].
#[inline]
pub fn hertz_energy(e_eff: f64, r_eff: f64, overlap: f64) -> f64 {
    if overlap > 0.0 {
        8.0 / 15.0 * e_eff * (r_eff * overlap).sqrt() * overlap * overlap
    } else {
        0.0
    }
}

/// Normal contact stiffness S_n = dF/dδ = 2 E* √(R* δ) \[N/m\] (0 for δ ≤ 0).
#[inline]
pub fn hertz_normal_stiffness(e_eff: f64, r_eff: f64, overlap: f64) -> f64 {
    if overlap > 0.0 {
        2.0 * e_eff * (r_eff * overlap).sqrt()
    } else {
        0.0
    }
}

/// Mindlin no-slip tangential stiffness k_t = 8 G* √(R* δ) \[N/m\] (0 for δ ≤ 0).
#[inline]
pub fn mindlin_tangential_stiffness(g_eff: f64, r_eff: f64, overlap: f64) -> f64 {
    if overlap > 0.0 {
        8.0 * g_eff * (r_eff * overlap).sqrt()
    } else {
        0.0
    }
}

/// Elastic Hertz contact time \[s\] of a normal impact at relative speed
/// `v_impact` \[m/s\]: t_c = 2.868 (m*² / (R* E*² v))^{1/5}
/// ([`HERTZ_CONTACT_TIME_FACTOR`]). The sign of `v_impact` is ignored;
/// v = 0 gives +∞. With Voigt damping ([`damping_ratio`] β > 0) the contact
/// is somewhat longer (see docs/physics.md).
#[inline]
pub fn hertz_contact_time(m_eff: f64, r_eff: f64, e_eff: f64, v_impact: f64) -> f64 {
    let v = v_impact.abs();
    HERTZ_CONTACT_TIME_FACTOR * (m_eff * m_eff / (r_eff * e_eff * e_eff * v)).powf(0.2)
}

/// Peak overlap \[m\] of an elastic Hertz impact at relative speed `v_impact`
/// \[m/s\]: δ_max = (15 m* v² / (16 E* √R*))^{2/5} (sign of v ignored).
#[inline]
pub fn hertz_peak_overlap(m_eff: f64, r_eff: f64, e_eff: f64, v_impact: f64) -> f64 {
    (15.0 * m_eff * v_impact * v_impact / (16.0 * e_eff * r_eff.sqrt())).powf(0.4)
}

/// Damping ratio β = −ln e / √(ln²e + π²) \[-\] of a coefficient of
/// restitution e ∈ (0, 1] (β = 0 for e = 1; NaN outside the domain).
#[inline]
pub fn damping_ratio(restitution: f64) -> f64 {
    if !(restitution > 0.0 && restitution <= 1.0) {
        return f64::NAN;
    }
    let l = restitution.ln();
    -l / (l * l + PI * PI).sqrt()
}

/// 2√(5/6): prefactor of the Voigt damping coefficients \[-\].
pub const DAMPING_PREFACTOR: f64 = 1.825_741_858_350_553_8;

/// Normal damping coefficient η_n = 2√(5/6) β √(S_n m*) \[kg/s\], S_n the
/// normal stiffness at overlap δ (0 for δ ≤ 0).
#[inline]
pub fn normal_damping(beta: f64, e_eff: f64, r_eff: f64, m_eff: f64, overlap: f64) -> f64 {
    DAMPING_PREFACTOR * beta * (hertz_normal_stiffness(e_eff, r_eff, overlap) * m_eff).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Γ by the Lanczos approximation (g = 7, n = 9), accurate to ~1e-15.
    fn gamma(x: f64) -> f64 {
        const G: [f64; 9] = [
            0.999_999_999_999_809_9,
            676.520_368_121_885_1,
            -1_259.139_216_722_402_8,
            771.323_428_777_653_1,
            -176.615_029_162_140_6,
            12.507_343_278_686_905,
            -0.138_571_095_265_720_12,
            9.984_369_578_019_572e-6,
            1.505_632_735_149_311_6e-7,
        ];
        let x = x - 1.0;
        let mut a = G[0];
        let t = x + 7.5;
        for (k, g) in G.iter().enumerate().skip(1) {
            a += g / (x + k as f64);
        }
        (2.0 * PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
    }

    #[test]
    fn contact_time_constant_is_the_exact_hertz_value() {
        let beta = gamma(0.4) * gamma(0.5) / gamma(0.9);
        let c = 2.0 * (15.0f64 / 16.0).powf(0.4) * 0.4 * beta;
        assert!((c - HERTZ_CONTACT_TIME_FACTOR).abs() < 1e-13, "{c}");
    }

    #[test]
    fn energy_force_stiffness_are_derivatives() {
        let (e, r) = (3.7e10, 1.25e-8);
        let d = 1e-10;
        let h = 1e-15;
        let f_fd = (hertz_energy(e, r, d + h) - hertz_energy(e, r, d - h)) / (2.0 * h);
        assert!((f_fd / hertz_force(e, r, d) - 1.0).abs() < 1e-8);
        let s_fd = (hertz_force(e, r, d + h) - hertz_force(e, r, d - h)) / (2.0 * h);
        assert!((s_fd / hertz_normal_stiffness(e, r, d) - 1.0).abs() < 1e-8);
        assert_eq!(hertz_force(e, r, 0.0), 0.0);
        assert_eq!(hertz_energy(e, r, -1.0), 0.0);
        assert_eq!(mindlin_tangential_stiffness(1.0, r, -1.0), 0.0);
    }

    #[test]
    fn edge_values() {
        assert_eq!(damping_ratio(1.0), 0.0);
        assert!(damping_ratio(0.0).is_nan() && damping_ratio(1.5).is_nan());
        assert!((damping_ratio(0.5) - 0.215_453_761_966_246_8).abs() < 1e-15);
        assert_eq!(hertz_contact_time(1.0, 1.0, 1.0, 0.0), f64::INFINITY);
        assert_eq!(hertz_peak_overlap(1.0, 1.0, 1.0, 0.0), 0.0);
        assert_eq!(hertz_contact_time(1.0, 1.0, 1.0, -2.0), hertz_contact_time(1.0, 1.0, 1.0, 2.0));
        assert!((DAMPING_PREFACTOR - 2.0 * (5.0f64 / 6.0).sqrt()).abs() < 1e-15);
    }
}
