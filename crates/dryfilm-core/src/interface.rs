//! The gas–liquid interface of the drying film: a horizontal plane at
//! height h(t) above the substrate.

use crate::error::{check_non_negative, check_positive, Result};

/// State of the interface at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InterfaceState {
    /// Film thickness h [m] (height of the gas–liquid plane above z = 0).
    pub height: f64,
    /// Rate of change dh/dt [m/s] (negative while drying).
    pub velocity: f64,
}

/// Film thickness as a function of time.
pub trait InterfaceLaw: Send + Sync {
    /// Film thickness h(t) [m] at time `t` [s]; never negative.
    fn height(&self, t: f64) -> f64;
    /// dh/dt [m/s] at time `t` [s]. Default: central difference with a 1 ps step.
    fn velocity(&self, t: f64) -> f64 {
        let dt = 1e-12;
        (self.height(t + dt) - self.height((t - dt).max(0.0))) / (t + dt - (t - dt).max(0.0))
    }
    /// Both at once.
    fn state(&self, t: f64) -> InterfaceState {
        InterfaceState { height: self.height(t), velocity: self.velocity(t) }
    }
}

/// Constant evaporation rate: h(t) = max(h0 − v_e t, 0).
///
/// The paper's scene: h0 = 150 nm, v_e = 10 mm/s, dry at 15 µs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantEvaporation {
    h0: f64,
    rate: f64,
}

impl ConstantEvaporation {
    /// Initial thickness `h0` [m] (> 0) falling at `rate` [m/s] (≥ 0).
    pub fn new(h0: f64, rate: f64) -> Result<Self> {
        check_positive("initial film thickness h0 [m]", h0)?;
        check_non_negative("evaporation rate [m/s]", rate)?;
        Ok(Self { h0, rate })
    }
    /// The paper's law: 150 nm at 10 mm/s.
    pub fn paper() -> Self {
        Self { h0: 150e-9, rate: 10e-3 }
    }
    /// Initial thickness h0 [m].
    pub fn h0(&self) -> f64 {
        self.h0
    }
    /// Evaporation rate v_e [m/s].
    pub fn rate(&self) -> f64 {
        self.rate
    }
    /// Time at which the film is dry, h0 / v_e [s] (infinite when v_e = 0).
    pub fn dry_time(&self) -> f64 {
        if self.rate > 0.0 {
            self.h0 / self.rate
        } else {
            f64::INFINITY
        }
    }
}

impl InterfaceLaw for ConstantEvaporation {
    fn height(&self, t: f64) -> f64 {
        (self.h0 - self.rate * t).max(0.0)
    }
    fn velocity(&self, t: f64) -> f64 {
        if self.height(t) > 0.0 {
            -self.rate
        } else {
            0.0
        }
    }
}

/// No interface: the film never dries (h = +∞). For bulk or settling scenes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoInterface;

impl InterfaceLaw for NoInterface {
    fn height(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
    fn velocity(&self, _t: f64) -> f64 {
        0.0
    }
}

impl<F: Fn(f64) -> f64 + Send + Sync> InterfaceLaw for F {
    fn height(&self, t: f64) -> f64 {
        self(t).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn constant_rate() {
        let l = ConstantEvaporation::paper();
        assert!((l.dry_time() - 15e-6).abs() < 1e-18);
        assert!((l.height(7.5e-6) - 75e-9).abs() < 1e-20);
        assert_eq!(l.height(20e-6), 0.0);
        assert_eq!(l.velocity(1e-6), -10e-3);
        let c = |t: f64| 1e-7 - 2e-3 * t;
        assert!((c.velocity(1e-6) + 2e-3).abs() < 1e-9);
        assert!(ConstantEvaporation::new(-1.0, 0.0).is_err());
    }
}
