//! # dryfilm-contact
//!
//! Hertz–Mindlin contact with Voigt (viscoelastic) damping and Coulomb
//! friction, after the DEM model of the paper (Fujita & Yamaguchi, Eqs. 3–4
//! and their Ref. 12), with the Mindlin–Deresiewicz partial-slip tangential
//! law (method of dimensionality reduction) and a damping calibrated so
//! that the measured restitution is the requested one:
//!
//! * [`HertzMindlin`]: sphere–sphere ([`dryfilm_core::PairForce`]);
//! * [`HertzMindlinWall`]: sphere–substrate ([`dryfilm_core::WallForce`]);
//! * [`formulas`]: closed forms (force, energy, stiffnesses, contact time,
//!   peak overlap, damping ratio) for the time-step advisor and for tests.
//!
//! Units: SI (m, s, kg, N, Pa). Both laws have cutoff 0 (they act only on
//! overlap), keep the tangential springs ([`TangentialHistory`]) as history,
//! never allocate and use no dynamic dispatch in `eval`.
//!
//! ```
//! use dryfilm_contact::{HertzMindlin, HertzMindlinWall};
//! use dryfilm_core::Material;
//!
//! let silica = Material::silica();
//! let pair = HertzMindlin::from_materials(&silica, &silica, 0.5, 0.2)?;
//! let wall = HertzMindlinWall::from_materials(&silica, &silica, 0.5, 0.02)?;
//! assert_eq!(pair, HertzMindlin::paper());
//! assert_eq!(wall, HertzMindlinWall::paper());
//! assert!(HertzMindlin::from_materials(&silica, &silica, 0.0, 0.2).is_err());
//! # Ok::<(), dryfilm_contact::ContactError>(())
//! ```
//!
//! Physics, validity range, edge behaviour, comparison with LAMMPS and the
//! validation figures: `docs/physics.md` and `docs/validation.md`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod error;
pub mod formulas;
mod law;
mod springs;

pub use error::ContactError;
pub use formulas::{
    clamped_restitution, damping_ratio, damping_ratio_clamped, hertz_contact_time, hertz_energy, hertz_force,
    hertz_normal_stiffness, hertz_peak_overlap, mindlin_tangential_stiffness, HERTZ_CONTACT_TIME_FACTOR,
};
pub use law::{HertzMindlin, HertzMindlinWall, TangentialHistory, TangentialModel, MDR_SPRINGS};
