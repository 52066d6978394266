//! Typed errors of the contact laws' constructors.

use thiserror::Error;

/// An invalid contact parameter: which one, the value given and the valid range.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum ContactError {
    /// The coefficient of restitution e \[-\] must lie in (0, 1].
    #[error("coefficient of restitution e = {value} must be in (0, 1]")]
    Restitution {
        /// The value given \[-\].
        value: f64,
    },
    /// The friction coefficient μ \[-\] must be finite and ≥ 0.
    #[error("friction coefficient mu = {value} must be >= 0 and finite")]
    Friction {
        /// The value given \[-\].
        value: f64,
    },
    /// The effective Young's modulus E* \[Pa\] must be finite and > 0.
    #[error("effective Young's modulus E* = {value} Pa must be > 0 and finite")]
    EffectiveModulus {
        /// The value given \[Pa\].
        value: f64,
    },
    /// The effective shear modulus G* \[Pa\] must be finite and > 0.
    #[error("effective shear modulus G* = {value} Pa must be > 0 and finite")]
    EffectiveShearModulus {
        /// The value given \[Pa\].
        value: f64,
    },
}

impl From<ContactError> for dryfilm_core::Error {
    fn from(e: ContactError) -> Self {
        match e {
            ContactError::Restitution { value } => {
                dryfilm_core::Error::invalid("coefficient of restitution [-]", value, "in (0, 1]")
            }
            ContactError::Friction { value } => {
                dryfilm_core::Error::invalid("friction coefficient [-]", value, ">= 0 and finite")
            }
            ContactError::EffectiveModulus { value } => {
                dryfilm_core::Error::invalid("effective Young's modulus E* [Pa]", value, "> 0 and finite")
            }
            ContactError::EffectiveShearModulus { value } => {
                dryfilm_core::Error::invalid("effective shear modulus G* [Pa]", value, "> 0 and finite")
            }
        }
    }
}
