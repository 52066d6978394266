//! Validation of scene files: every field against its valid range, and the
//! fields against each other.
//!
//! [`SceneFile::check`] returns a [`Diagnostics`]: every error (a value
//! outside its valid range, or fields that contradict each other) and every
//! warning (a valid but unusual value), each an [`Issue`] naming the field,
//! the value and the range. Valid ranges come from physics (a Poisson ratio
//! in (−1, 0.5), spheres above the substrate and below the film top, a
//! sphere narrower than the box…) and from what memory and run time allow
//! (at most [`limits::MAX_PARTICLES`] spheres, an end time reachable in at
//! most [`limits::MAX_STEPS`] steps, …): no allocation is sized from an
//! unchecked value. The usual ranges (warnings) are where the model has
//! been used and measured; outside them a run is allowed but reported.
//!
//! Checks that need the placed particles or the force laws (initial
//! overlaps, the pair range against the box) live in `dryfilm::validate`.

use super::schema::*;
use super::SceneFile;
use crate::fsutil::fmt_f64;
use dryfilm_core::{Error, Result};
use std::fmt;

/// Hard limits of scene values (errors beyond them), with the reason for each.
pub mod limits {
    /// Most spheres in a scene (ids are 32-bit; at ~1 µs per particle-step a
    /// larger scene is beyond what one machine runs).
    pub const MAX_PARTICLES: usize = 10_000_000;
    /// Box side range \[nm\]: 1 nm to 1 mm (positions keep sub-picometre
    /// resolution; a 1 mm box already holds 10⁸ sphere areas of 50 nm).
    pub const BOX_NM: (f64, f64) = (1.0, 1e6);
    /// Sphere radius range \[nm\]: from atomic size (the continuum contact and
    /// Stokes drag laws need more than an atom) to 100 µm (beyond, the
    /// Brownian thin-film model is not the physics any more).
    pub const RADIUS_NM: (f64, f64) = (0.5, 1e5);
    /// Largest initial film thickness \[nm\] (1 mm: a thin film, well under
    /// water's capillary length of 2.7 mm).
    pub const MAX_FILM_NM: f64 = 1e6;
    /// Most time steps a run may need to reach its end (1e11 steps are
    /// decades of wall time for the paper's scenes).
    pub const MAX_STEPS: f64 = 1e11;
    /// Time-step range \[ns\].
    pub const DT_NS: (f64, f64) = (1e-9, 1e3);
    /// Largest distance the interface may move in one step, as a fraction
    /// of the smallest radius (beyond it the capillary forces switch on
    /// within one step and the capture is not resolved).
    pub const INTERFACE_STEP_FRACTION: f64 = 0.1;
    /// Most layers with CSV columns (6 columns each).
    pub const MAX_CSV_LAYERS: usize = 1000;
    /// Largest `particles.coverage` (a thousand close-packed layers' worth
    /// of spheres; the count it gives is bounded by [`MAX_PARTICLES`] too).
    pub const MAX_COVERAGE: f64 = 1000.0;
    /// Most hard-sphere Monte Carlo sweeps of the placement.
    pub const MAX_SWEEPS: usize = 100_000;
    /// Most worker threads.
    pub const MAX_THREADS: usize = 1024;
    /// Most rows of `interface.tabulated.points_us_nm`.
    pub const MAX_TABLE_POINTS: usize = 100_000;
    /// Most `output.snapshot_h_over_d` targets (the Fig. 5 grid keeps a copy
    /// of the particles for each).
    pub const MAX_SNAPSHOT_TARGETS: usize = 64;
    /// Largest species index (the XYZ writer names species 0..=104 by element).
    pub const MAX_SPECIES: u16 = 104;
    /// Longest `name` \[characters\].
    pub const MAX_NAME_CHARS: usize = 200;
    /// Longest `description` \[characters\].
    pub const MAX_DESCRIPTION_CHARS: usize = 10_000;
    /// Longest `output.directory` \[bytes\].
    pub const MAX_PATH_BYTES: usize = 4096;
    /// Most bytes the time series may keep in memory for the plots
    /// (`DryingCsv` keeps every row): 4 GiB.
    pub const MAX_SERIES_BYTES: f64 = 4.0 * (1u64 << 30) as f64;
}

use limits::*;

mod particles;
mod physics;
mod run;

/// How serious an [`Issue`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Severity {
    /// The scene cannot run.
    Error,
    /// The scene runs, but a value is unusual.
    Warning,
}

/// One finding of a check: the field (TOML path, e.g.
/// `forces.contact.restitution` or `particles.sphere[3].z_nm`) and a
/// one-line message naming the field, the value and the range.
#[derive(Debug, Clone, PartialEq)]
pub struct Issue {
    /// Error or warning.
    pub severity: Severity,
    /// TOML path of the field (for a combination: the field to change).
    pub field: String,
    /// The message, e.g. ``invalid parameter `box.lx_nm` = -3: must be in [1, 1e6] nm``.
    pub message: String,
    /// The typed form of a plain range error (for [`Error::InvalidParameter`]).
    param: Option<(&'static str, f64, &'static str)>,
}

impl Issue {
    /// An error on `field` with the whole `message`.
    pub fn error(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { severity: Severity::Error, field: field.into(), message: message.into(), param: None }
    }
    /// A warning on `field` with the whole `message`.
    pub fn warning(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self { severity: Severity::Warning, field: field.into(), message: message.into(), param: None }
    }
    /// The range error ``invalid parameter `field` = value: must be range``.
    pub fn out_of_range(field: impl Into<String>, value: f64, range: &str) -> Self {
        let field = field.into();
        let message = format!("invalid parameter `{field}` = {}: must be {range}", fmt_f64(value));
        Self::error(field, message)
    }
    /// The warning ``unusual value `field` = value: usual range; why``.
    pub fn unusual(field: impl Into<String>, value: f64, usual: &str, why: &str) -> Self {
        let field = field.into();
        let message = format!("unusual value `{field}` = {} (usual: {usual}): {why}", fmt_f64(value));
        Self::warning(field, message)
    }
    /// As a library error: [`Error::InvalidParameter`] for a plain range
    /// error of a fixed field whose value prints short (that error prints
    /// every digit: 1e300 as 301 of them), [`Error::Scene`] with the field
    /// and the message otherwise.
    #[must_use]
    pub fn to_error(&self) -> Error {
        match self.param {
            Some((name, value, range)) if format!("{value}").len() <= 24 => Error::invalid(name, value, range),
            _ => Error::Scene { field: self.field.clone(), message: self.message.clone() },
        }
    }
}

impl fmt::Display for Issue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Every error and warning of a check.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diagnostics {
    /// Errors: the scene cannot run.
    pub errors: Vec<Issue>,
    /// Warnings: valid but unusual values.
    pub warnings: Vec<Issue>,
}

impl Diagnostics {
    /// True without errors.
    #[must_use]
    pub fn is_ok(&self) -> bool {
        self.errors.is_empty()
    }
    /// Adds an issue (to `errors` or `warnings` by its severity).
    pub fn push(&mut self, issue: Issue) {
        match issue.severity {
            Severity::Error => self.errors.push(issue),
            Severity::Warning => self.warnings.push(issue),
        }
    }
    /// Adds every issue of `other`.
    pub fn extend(&mut self, other: Diagnostics) {
        self.errors.extend(other.errors);
        self.warnings.extend(other.warnings);
    }
    /// The errors as one library error (`None` without errors): the typed
    /// error of a single one, else an [`Error::Several`] listing all.
    pub fn to_error(&self) -> Option<Error> {
        match self.errors.as_slice() {
            [] => None,
            [one] => Some(one.to_error()),
            many => Some(Error::Several { errors: many.iter().map(Issue::to_error).collect() }),
        }
    }
    /// `Ok(warnings)` without errors, else the errors as one library error.
    pub fn into_result(self) -> Result<Vec<Issue>> {
        match self.to_error() {
            Some(e) => Err(e),
            None => Ok(self.warnings),
        }
    }
}

/// A check in progress.
#[derive(Default)]
pub(crate) struct Ck {
    pub(crate) d: Diagnostics,
}

impl Ck {
    pub(crate) fn push(&mut self, i: Issue) {
        self.d.push(i);
    }
    pub(crate) fn err(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.push(Issue::error(field, message));
    }
    /// A range error on a fixed field when `ok` is false; returns `ok`.
    pub(crate) fn range(&mut self, name: &'static str, v: f64, ok: bool, range: &'static str) -> bool {
        if !ok {
            let mut i = Issue::out_of_range(name, v, range);
            i.param = Some((name, v, range));
            self.push(i);
        }
        ok
    }
    /// `lo ≤ v ≤ hi` and finite.
    pub(crate) fn closed(&mut self, name: &'static str, v: f64, lo: f64, hi: f64, range: &'static str) -> bool {
        self.range(name, v, v.is_finite() && v >= lo && v <= hi, range)
    }
    /// `lo < v ≤ hi` and finite.
    pub(crate) fn open_closed(&mut self, name: &'static str, v: f64, lo: f64, hi: f64, range: &'static str) -> bool {
        self.range(name, v, v.is_finite() && v > lo && v <= hi, range)
    }
    /// A warning when `v` lies outside `[lo, hi]`.
    pub(crate) fn usual(&mut self, name: &str, v: f64, lo: f64, hi: f64, usual: &str, why: &str) {
        if v.is_finite() && !(lo..=hi).contains(&v) {
            self.push(Issue::unusual(name, v, usual, why));
        }
    }
    pub(crate) fn warn(&mut self, field: impl Into<String>, message: impl Into<String>) {
        self.push(Issue::warning(field, message));
    }
}

/// What the particle section gives the other checks (only when it is valid).
#[derive(Clone, Copy)]
pub(crate) struct Spheres {
    pub(crate) r_min: f64,
    pub(crate) diameter: f64,
}

impl SceneFile {
    /// Checks every value and every combination; returns all errors and
    /// warnings (see the [module docs](self)). Never panics, whatever the
    /// values.
    #[must_use]
    pub fn check(&self) -> Diagnostics {
        let mut c = Ck::default();
        self.check_top(&mut c);
        let box_ok = self.check_box(&mut c);
        let spheres = self.check_particles(&mut c, box_ok);
        self.check_materials(&mut c);
        self.check_solvent(&mut c);
        self.check_forces(&mut c);
        let dt_ok = self.check_integrator(&mut c);
        let h0 = self.check_interface(&mut c, spheres, dt_ok);
        self.check_run(&mut c, spheres, dt_ok, h0);
        self.check_output(&mut c, spheres, dt_ok);
        c.d
    }

    /// Checks the scene ([`SceneFile::check`]); the errors as one library
    /// error (the first problem alone keeps its typed form,
    /// `InvalidParameter` for a value out of range).
    pub fn validate(&self) -> Result<()> {
        self.check().into_result().map(|_| ())
    }

    /// `integrator.dt_ns` and the optional early step; true when every step is valid.
    fn check_integrator(&self, c: &mut Ck) -> bool {
        let i = &self.integrator;
        let range = "in [1e-9, 1000] ns";
        let mut ok = c.closed("integrator.dt_ns", i.dt_ns, DT_NS.0, DT_NS.1, range);
        if let Some(e) = i.early_dt_ns {
            ok &= c.closed("integrator.early_dt_ns", e, DT_NS.0, DT_NS.1, range);
        }
        if let Some(x) = i.early_above_h_over_d {
            // h/d of an initial film is at most MAX_FILM_NM / (2 RADIUS_NM.0) = 1e6
            c.open_closed("integrator.early_above_h_over_d", x, 0.0, 1e6, "in (0, 1e6] (a film thickness ratio h/d)");
        }
        match (i.early_dt_ns, i.early_above_h_over_d) {
            (Some(_), None) => c.err(
                "integrator.early_above_h_over_d",
                "invalid `integrator.early_dt_ns` without `integrator.early_above_h_over_d`: the early step needs \
                 the h/d above which it is used (give both keys, or neither)",
            ),
            (None, Some(_)) => c.err(
                "integrator.early_dt_ns",
                "invalid `integrator.early_above_h_over_d` without `integrator.early_dt_ns`: give the early step \
                 [ns] too (both keys, or neither)",
            ),
            _ => {}
        }
        ok
    }

    fn check_top(&self, c: &mut Ck) {
        if self.format_version != SCENE_FORMAT_VERSION {
            c.range("format_version", self.format_version as f64, false, "1");
        }
        let n = self.name.chars().count();
        if n > MAX_NAME_CHARS {
            c.err("name", format!("invalid parameter `name`: {n} characters, at most {MAX_NAME_CHARS}"));
        }
        let n = self.description.chars().count();
        if n > MAX_DESCRIPTION_CHARS {
            c.err(
                "description",
                format!("invalid parameter `description`: {n} characters, at most {MAX_DESCRIPTION_CHARS}"),
            );
        }
    }

    fn check_box(&self, c: &mut Ck) -> bool {
        let b = &self.domain;
        let range = "in [1, 1e6] nm (1 nm to 1 mm) and finite";
        let ok = c.closed("box.lx_nm", b.lx_nm, BOX_NM.0, BOX_NM.1, range)
            & c.closed("box.ly_nm", b.ly_nm, BOX_NM.0, BOX_NM.1, range);
        if ok {
            let aspect = b.ly_nm / b.lx_nm;
            if !(0.1..=10.0).contains(&aspect) {
                c.warn(
                    "box.ly_nm",
                    format!(
                        "unusual box: ly_nm / lx_nm = {} (usual: 0.1 to 10): the periodic images lie much closer \
                         in one direction than in the other, and the pictures are very narrow",
                        fmt_f64(aspect)
                    ),
                );
            }
        }
        ok
    }
}
