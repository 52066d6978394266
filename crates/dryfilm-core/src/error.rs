//! The error type shared by every dryfilm crate.

use thiserror::Error;

/// Result alias with [`enum@Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in dryfilm, as typed values.
///
/// Library code never panics on user input: invalid parameters are reported
/// with the parameter's name, the offending value and the valid range.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its valid range.
    #[error("invalid parameter `{name}` = {value}: must be {range}")]
    InvalidParameter {
        /// Parameter name (with units where it helps, e.g. `radius [m]`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range in words, e.g. `> 0 and finite`.
        range: &'static str,
    },
    /// Two inputs are inconsistent with each other.
    #[error("inconsistent input: {0}")]
    Inconsistent(String),
    /// The initial placement cannot be achieved.
    #[error("cannot place {requested} spheres: {reason}")]
    Packing {
        /// Number of spheres requested.
        requested: usize,
        /// Why it is impossible (with the achievable maximum where known).
        reason: String,
    },
    /// The simulation went unstable and was stopped cleanly.
    #[error(
        "unstable at step {step} (t = {time:e} s): particle id {particle}: {quantity} = {value:e}; \
         try dt <= {suggested_dt:e} s"
    )]
    Unstable {
        /// Step index at which the instability was detected.
        step: u64,
        /// Simulated time \[s\].
        time: f64,
        /// Stable id of the offending particle.
        particle: u32,
        /// What went wrong (`position`, `velocity`, `overlap/radius`, `z below substrate`…).
        quantity: &'static str,
        /// The offending value (SI, or dimensionless for ratios).
        value: f64,
        /// A time step that the advisor suggests \[s\].
        suggested_dt: f64,
    },
    /// The chosen time step violates the integrator's or the contact's limit.
    #[error("time step {dt:e} s exceeds the limit {limit:e} s ({reason})")]
    TimeStep {
        /// The time step \[s\].
        dt: f64,
        /// The limit \[s\].
        limit: f64,
        /// Which limit.
        reason: String,
    },
    /// An I/O error (message only, so the error stays `Clone`).
    #[error("i/o error on {path}: {message}")]
    Io {
        /// The file concerned.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

impl Error {
    /// Builds [`Error::InvalidParameter`].
    pub fn invalid(name: &'static str, value: f64, range: &'static str) -> Self {
        Error::InvalidParameter { name, value, range }
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn check_positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, "> 0 and finite"))
    }
}

/// Checks that `value` is finite and non-negative.
pub fn check_non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, ">= 0 and finite"))
    }
}

/// Checks that `lo <= value <= hi` (and finite); `range` describes it in words.
pub fn check_range(name: &'static str, value: f64, lo: f64, hi: f64, range: &'static str) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::invalid(name, value, range))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn messages_name_parameter_value_and_range() {
        let e = check_positive("radius [m]", -1.0).unwrap_err();
        let s = e.to_string();
        assert!(s.contains("radius [m]") && s.contains("-1") && s.contains("> 0"), "{s}");
        assert!(check_positive("x", f64::NAN).is_err());
        assert!(check_non_negative("x", 0.0).is_ok());
        assert!(check_range("e", 1.5, 0.0, 1.0, "in [0, 1]").is_err());
    }
}
