//! # dryfilm-core
//!
//! Core types shared by every dryfilm crate: SI unit helpers and constants
//! ([`units`]), particles as a structure of arrays with stable ids
//! ([`Particles`]), materials and solvent ([`Material`], [`Solvent`]), the
//! periodic domain with its substrate ([`Domain`]), the gas–liquid interface
//! ([`InterfaceLaw`]), the error type ([`Error`]), the state of a run as
//! plain data ([`Checkpoint`]; its file format is dryfilm-io's), the force
//! traits with their composition ([`force`]), the radial (central,
//! history-free) laws of the vectorised fast path ([`radial`]) and its
//! four-lane SIMD vocabulary ([`lanes`]) with its run-time AVX2 dispatch
//! ([`simd`]), and force laws derived from a
//! potential ([`potential`]: write U(gap), get F = −dU/dH by automatic
//! differentiation).
//!
//! With the `testkit` feature, `testkit` offers one `LawSpec` of
//! conformance checks for force-law authors, and proptest strategies.
//!
//! Units: SI throughout (m, s, kg, N, J, V, K), `f64` everywhere.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod checkpoint;
pub mod domain;
pub mod error;
pub mod force;
pub mod interface;
pub mod lanes;
pub mod material;
pub mod particles;
pub mod potential;
pub mod radial;
pub mod simd;
#[cfg(feature = "testkit")]
pub mod testkit;
pub mod units;

/// Three-vector of `f64` (glam's `DVec3`): positions \[m\], velocities \[m/s\], forces \[N\]…
pub type Vec3 = glam::DVec3;

pub use checkpoint::{BorrowedCheckpoint, Checkpoint, CheckpointRef, ForceState, InterfaceRecord, SeqOf, StatePart};
pub use domain::Domain;
pub use error::{Error, Result};
pub use force::{
    pair_key, Body, BodyForce, BodyOut, BruteForceQuery, Environment, Force, History, NeighbourQuery, PairForce,
    PairGeom, PairOut, Stiffness, SystemView, WallForce, WallGeom,
};
pub use interface::{ConstantEvaporation, InterfaceLaw, InterfaceState, NoInterface, TabulatedInterface};
pub use lanes::{Lanes, Scalar4};
pub use material::{Air, Material, Solvent, DEFAULT_REWET_DEPTH, DRY_VDW_CUTOFF, SILICA_AIR_SILICA_HAMAKER};
pub use particles::{KinematicsMut, ParticleId, Particles};
pub use radial::{Central, RadialForce, RadialLanes, RadialPair, Tag};
