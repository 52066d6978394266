//! # dryfilm-io
//!
//! File formats of dryfilm simulations:
//!
//! * [`xyz`]: extended-XYZ trajectories (OVITO / ASE readable) — [`XyzWriter`]
//!   appends one frame per call and flushes it; [`read_xyz`] reads them back.
//! * [`csv`]: CSV time series — a generic [`CsvWriter`] (named columns, rows
//!   of `f64`) and [`DryingCsv`], which computes the standard drying columns
//!   (h/d, per-layer counts, IOF, ψ6, kinetic temperature…) with
//!   `dryfilm-analysis`; [`read_csv`] gives a [`TimeSeries`] back.
//! * [`journal`]: outputs as a journal — [`StepJournal`] makes a writer's
//!   records durable (fsync) and cuts its file back to a step on resume, so
//!   a killed and resumed run has every record exactly once.
//! * [`json`]: JSON files for a run's final numbers ([`FilmSummary`]).
//! * [`checkpoint`]: the whole state ([`Checkpoint`], plain data from
//!   dryfilm-core) in a versioned, checksummed binary file written
//!   atomically ([`CheckpointFile`]).
//! * [`scene`]: scene files in TOML with units in the key names
//!   ([`SceneFile`], with the paper's presets).
//!
//! Pictures of these data (snapshots, Fig. 5/6-style plots) are the crate
//! `dryfilm-plot`'s.
//!
//! Writers are plain structs that take a [`Snapshot`] (a read-only view of
//! one instant of a run); the simulation facade adapts its observer frames to
//! it. Every writer flushes what it wrote before returning, so a run that
//! stops (or crashes) keeps every observation made so far.
//!
//! Units: the library works in SI (metres, seconds); each file format
//! documents the unit it writes (XYZ: Å by default, recorded in the header;
//! CSV: SI with the unit in each column name; scene files: the unit in each
//! key name, e.g. `radius_nm`).
//!
//! Errors are [`dryfilm_core::Error`]: `Io` (naming the file) for operating
//! system errors, `Malformed` for malformed files (naming the file, frame
//! and line), `InvalidParameter`, `InvalidValue`, `Count` and `Index` for
//! out-of-range values (naming the field, the value and the valid range).
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod checkpoint;
pub mod csv;
mod fsutil;
pub mod gsd;
pub mod journal;
pub mod json;
pub mod scene;
mod snapshot;
pub mod xyz;

pub use checkpoint::{
    Checkpoint, CheckpointFile, CheckpointRef, CheckpointRefFile, ForceState, InterfaceRecord, SeqOf, CHECKPOINT_MAGIC,
    CHECKPOINT_OLDEST_VERSION, CHECKPOINT_VERSION,
};
pub use csv::{drying_columns, kinetic_temperature, read_csv, CsvWriter, DryingCsv, TimeSeries};
pub use fsutil::write_atomic;
pub use journal::{StepJournal, Truncation};
pub use json::{read_json, write_json, FilmSummary, LayerSummary};
pub use scene::SceneFile;
pub use snapshot::Snapshot;
pub use xyz::{read_xyz, LengthUnit, XyzFrame, XyzOptions, XyzWriter};
