//! `dryfilm run` and `dryfilm resume`: a scene to completion with every
//! output, written as a journal that survives kills.
//!
//! Files written into the output folder ([`crate::rundir`]):
//!
//! | file | what |
//! |---|---|
//! | `scene.toml` | the full resolved scene (every key, overrides applied) |
//! | `summary.json` | `status` (`running`, `interrupted`, `failed`, `finished`), per-layer metrics, counts, timing, warnings ([`RunSummaryJson`]) |
//! | `timeseries.csv` | the drying time series (`output.csv_every`) |
//! | `trajectory.xyz` | extended-XYZ frames (`output.xyz_every`, first and last always) |
//! | `trajectory.gsd` | GSD frames (`output.gsd_every`, when > 0; first and last always) |
//! | `checkpoint.bin` | the last checkpoint: every `output.checkpoint_every` steps or `output.checkpoint_interval_s` seconds, on SIGINT/SIGTERM, at the end |
//! | `plots/` | `snapshots.png` (Fig. 5-style grid), `order_vs_h_over_d.png` (Fig. 6-style), `layer_counts.png`, snapshot pictures |
//!
//! # The journal
//!
//! The run advances in segments of [`restart_grid`] steps (1000 for the
//! paper's scenes). At the end of each segment, when a checkpoint is due
//! (by step count, by wall time, or because SIGINT/SIGTERM arrived), it
//! first fsyncs the time series and the trajectory, then writes the
//! checkpoint atomically, and continues with the same simulation. So every
//! checkpoint on disk lies on the grid and the outputs hold every record up
//! to it. Checkpoints are lossless (`Simulation::restore`: the neighbour
//! lists and the lateral force's visibility list travel with them), so the
//! run is the library's uninterrupted run of the scene (`scenes::build`
//! stepped with `Simulation::run_*`), and a run killed at any moment and
//! resumed takes the same path, bit for bit: `resume` cuts the outputs back
//! to the checkpoint's step ([`RunDir::rollback`]), restores the checkpoint
//! (`scenes::restore`) and appends.

use crate::analyze::LayerJson;
use crate::check::{check, CheckOptions};
use crate::rundir::{self, Plan, RunDir, RunState, Status};
use crate::{signals, CliError, CliResult};
use dryfilm::analysis::{analyze, AnalysisOptions};
use dryfilm::io::gsd::{GsdOptions, GsdWriter};
use dryfilm::io::CheckpointRefFile;
use dryfilm::io::{read_csv, write_json, DryingCsv, SceneFile, Snapshot, XyzOptions, XyzWriter};
use dryfilm::plot::{self as render, SnapshotRecorder, SnapshotStyle};
use dryfilm::scenes::{self, FilmSim, StopRule};
use dryfilm::{Frame, Observer};
use indicatif::{ProgressBar, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How progress is shown on stderr.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgressMode {
    /// A bar when stderr is a terminal, plain periodic lines otherwise.
    #[default]
    Auto,
    /// Plain periodic lines.
    Plain,
    /// Nothing.
    Quiet,
}

/// `summary.json`: the state of a run and its cost.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RunSummaryJson {
    /// `running` (at a periodic checkpoint), `interrupted`, `failed` or `finished`.
    pub status: Status,
    /// Scene name.
    pub scene: String,
    /// Steps taken in total (including runs before a resume).
    pub steps: u64,
    /// Steps taken by this invocation.
    pub steps_this_run: u64,
    /// Step of the checkpoint on disk (`checkpoint.bin`).
    pub checkpoint_step: Option<u64>,
    /// Simulated time \[s\].
    pub time_s: f64,
    /// Film thickness over sphere diameter \[-\].
    pub h_over_d: f64,
    /// Number of spheres.
    pub n_total: usize,
    /// Fraction of spheres in layer 1 (on the substrate) \[-\].
    pub fraction_on_substrate: Option<f64>,
    /// Per-layer metrics, layer 1 (on the substrate) first.
    pub layers: Vec<LayerJson>,
    /// Spheres in no layer.
    pub suspended: usize,
    /// Wall-clock time of this invocation's stepping \[s\].
    pub wall_time_s: f64,
    /// Particle-steps per wall second of this invocation \[1/s\].
    pub particle_steps_per_s: f64,
    /// Wall-clock time of the stepping of every invocation of this run
    /// since step 0 \[s\] (the time of work lost to a kill after the last
    /// checkpoint not counted).
    #[serde(default)]
    pub wall_time_total_s: f64,
    /// Pair evaluations of the radial laws' fast path since step 0 \[-\]:
    /// the pairs on its list at the end of each restart-grid segment times
    /// the segment's steps (an estimate of the work that does not depend on
    /// the machine). Every integrator evaluates the forces once per step, so
    /// the force evaluations are `steps`.
    #[serde(default)]
    pub pair_evaluations: u64,
    /// Worker threads used.
    pub threads: usize,
    /// Lateral capillary visibility-list rebuild threshold δ_β / r \[-\] (0: exact search every step).
    pub lateral_rebuild_threshold: f64,
    /// Largest overlap / radius \[-\].
    pub max_overlap_ratio: Option<f64>,
    /// Scene, placement and time-step warnings and anything else worth a look.
    pub warnings: Vec<String>,
    /// Why the run stopped, for `failed` (and `interrupted`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Outputs that could not be written (pictures): the run's data is complete without them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub output_errors: Vec<String>,
}

/// Steps between the points where a run may be checkpointed (and where it
/// looks at the signals and the checkpoint clock): 1000 for up to 20 000
/// spheres, 100 up to 200 000, else 10 (so that SIGTERM is answered within
/// seconds), and a divisor of `checkpoint_every`. A function of the scene
/// only, so that a run's path does not depend on when it was interrupted.
#[must_use]
pub fn restart_grid(spheres: usize, checkpoint_every: u64) -> u64 {
    let base = match spheres {
        0..=20_000 => 1000,
        20_001..=200_000 => 100,
        _ => 10,
    };
    if checkpoint_every > 0 {
        gcd(base, checkpoint_every)
    } else {
        base
    }
}

/// An observer shared between successive simulations of one run (the run
/// rebuilds its simulation at each grid point) that writes only on its
/// cadence (or when forced) and never the same step twice.
struct Shared<O> {
    inner: Arc<Mutex<Slot<O>>>,
}

struct Slot<O> {
    o: O,
    last: Option<u64>,
    every: u64,
}

impl<O> Clone for Shared<O> {
    fn clone(&self) -> Self {
        Self { inner: Arc::clone(&self.inner) }
    }
}

fn poisoned() -> dryfilm::Error {
    dryfilm::Error::failed("locking the observer", "the lock is poisoned (a thread panicked while holding it)")
}

impl<O: Observer> Shared<O> {
    /// `every` = 0: every frame it is given.
    fn new(o: O, last: Option<u64>, every: u64) -> Self {
        Self { inner: Arc::new(Mutex::new(Slot { o, last, every })) }
    }
    fn with<T>(&self, f: impl FnOnce(&mut O) -> T) -> dryfilm::Result<T> {
        let mut g = self.inner.lock().map_err(|_| poisoned())?;
        Ok(f(&mut g.o))
    }
    fn write(&self, frame: &Frame<'_>, force: bool) -> dryfilm::Result<()> {
        let mut g = self.inner.lock().map_err(|_| poisoned())?;
        if (!force && g.every > 0 && !frame.step.is_multiple_of(g.every)) || g.last == Some(frame.step) {
            return Ok(());
        }
        g.last = Some(frame.step);
        g.o.observe(frame)
    }
}

impl<O: Observer> Observer for Shared<O> {
    fn observe(&mut self, frame: &Frame<'_>) -> dryfilm::Result<()> {
        self.write(frame, false)
    }
    fn finish(&mut self, frame: &Frame<'_>) -> dryfilm::Result<()> {
        let mut g = self.inner.lock().map_err(|_| poisoned())?;
        g.o.finish(frame)
    }
}

/// Snapshot pictures during the run: a failure (an unwritable `plots/`) is
/// recorded and ends the pictures, not the run.
struct Pictures {
    rec: SnapshotRecorder,
    error: Option<String>,
}

impl Observer for Pictures {
    fn observe(&mut self, f: &Frame<'_>) -> dryfilm::Result<()> {
        if self.error.is_none() {
            if let Err(e) = self.rec.observe(&dryfilm::outputs::snapshot(f)) {
                self.error = Some(format!("snapshot pictures stopped at step {}: {e}", f.step));
            }
        }
        Ok(())
    }
}

/// Progress on stderr: an indicatif bar or plain lines every few seconds.
struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    start: Instant,
    start_step: u64,
    end_step: Option<u64>,
    last_print: Option<Instant>,
    n: usize,
}

/// The placement's progress report for `mode`: a bar on a terminal
/// (`Auto`), a line at each tenth of the sweeps otherwise, nothing when
/// `Quiet`.
fn placement_progress(mode: ProgressMode) -> impl FnMut(usize, usize) {
    let start = Instant::now();
    let bar = (mode == ProgressMode::Auto && std::io::stderr().is_terminal()).then(|| {
        let b = ProgressBar::no_length();
        b.set_style(
            ProgressStyle::with_template("placement {bar:20} {pos}/{len} sweeps ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    });
    let mut tenths = 0;
    move |done, sweeps| {
        if let Some(b) = &bar {
            b.set_length(sweeps as u64);
            b.set_position(done as u64);
            if done == sweeps {
                b.finish_and_clear();
            }
        } else if mode != ProgressMode::Quiet && 10 * done >= (tenths + 1) * sweeps {
            tenths = 10 * done / sweeps;
            let secs = start.elapsed().as_secs_f64();
            if done == sweeps {
                eprintln!("placement: {sweeps} sweeps in {}", crate::check::duration(secs));
            } else {
                eprintln!(
                    "placement: sweep {done}/{sweeps}, {} so far, about {} to go",
                    crate::check::duration(secs),
                    crate::check::duration(secs * (sweeps - done) as f64 / done as f64)
                );
            }
        }
    }
}

impl Progress {
    fn new(mode: ProgressMode, start_step: u64, end_step: Option<u64>, n: usize) -> Self {
        let tty = std::io::stderr().is_terminal();
        let bar = (mode == ProgressMode::Auto && tty).then(|| {
            let b = match end_step {
                Some(e) => ProgressBar::new(e),
                None => ProgressBar::no_length(),
            };
            b.set_style(
                ProgressStyle::with_template("{bar:20} {pos}/{len} {msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b.set_position(start_step);
            b
        });
        let plain = bar.is_none() && mode != ProgressMode::Quiet;
        Self { bar, plain, start: Instant::now(), start_step, end_step, last_print: None, n }
    }

    fn line(&self, f: &Frame<'_>) -> String {
        let secs = self.start.elapsed().as_secs_f64();
        let done = f.step.saturating_sub(self.start_step);
        let rate = if secs > 0.0 { done as f64 / secs } else { 0.0 };
        let eta = match self.end_step {
            Some(e) if rate > 0.0 => format!("{:.0} s", e.saturating_sub(f.step) as f64 / rate),
            _ => "?".into(),
        };
        format!(
            "step {} h/d {:.3} t {:.4} us  {:.0} steps/s ({:.2e} particle-steps/s)  ETA {eta}",
            f.step,
            f.h_over_d(),
            f.time * 1e6,
            rate,
            rate * self.n as f64
        )
    }

    fn clear(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

impl Observer for Progress {
    fn observe(&mut self, f: &Frame<'_>) -> dryfilm::Result<()> {
        if let Some(b) = &self.bar {
            b.set_position(f.step);
            let secs = self.start.elapsed().as_secs_f64();
            let rate = if secs > 0.0 { f.step.saturating_sub(self.start_step) as f64 / secs } else { 0.0 };
            b.set_message(format!("h/d {:.3} t {:.3}us {:.0} steps/s", f.h_over_d(), f.time * 1e6, rate));
        } else if self.plain && self.last_print.is_none_or(|t| t.elapsed() >= Duration::from_secs(5)) {
            eprintln!("{}", self.line(f));
            self.last_print = Some(Instant::now());
        }
        Ok(())
    }
    fn finish(&mut self, f: &Frame<'_>) -> dryfilm::Result<()> {
        if let Some(b) = &self.bar {
            b.set_position(f.step);
        }
        Ok(())
    }
}

struct Outputs {
    xyz: Option<Shared<XyzWriter>>,
    gsd: Option<Shared<GsdWriter>>,
    csv: Option<Shared<DryingCsv>>,
    pictures: Option<Shared<Pictures>>,
    progress: Shared<Progress>,
    xyz_every: u64,
    gsd_every: u64,
    csv_every: u64,
    snap_every: u64,
}

impl Outputs {
    fn attach(&self, sim: &mut FilmSim) {
        if let Some(x) = &self.xyz {
            sim.observe_every(self.xyz_every, x.clone());
        }
        if let Some(g) = &self.gsd {
            sim.observe_every(self.gsd_every, g.clone());
        }
        if let Some(c) = &self.csv {
            sim.observe_every(self.csv_every, c.clone());
        }
        if let Some(p) = &self.pictures {
            sim.observe_every(self.snap_every, p.clone());
        }
        sim.observe_every(100, self.progress.clone());
    }

    /// Makes the journal durable (before a checkpoint is written).
    fn sync(&self) -> dryfilm::Result<()> {
        if let Some(x) = &self.xyz {
            x.with(|w| w.sync())??;
        }
        if let Some(g) = &self.gsd {
            // Each GSD frame is handed to the operating system when written; fsync makes it durable.
            let path = g.with(|w| w.path().to_path_buf())?;
            let io =
                |e: std::io::Error| dryfilm::Error::Io { path: path.display().to_string(), message: e.to_string() };
            std::fs::File::open(&path).and_then(|f| f.sync_all()).map_err(io)?;
        }
        if let Some(c) = &self.csv {
            c.with(|w| w.sync())??;
        }
        Ok(())
    }

    /// The run's last frame, written whatever the cadence.
    fn final_frame(&self, f: &Frame<'_>) -> dryfilm::Result<()> {
        if let Some(x) = &self.xyz {
            x.write(f, true)?;
        }
        if let Some(g) = &self.gsd {
            g.write(f, true)?;
        }
        if let Some(c) = &self.csv {
            c.write(f, true)?;
        }
        Ok(())
    }
}

/// The picture style for `scene`, or `None` with a warning when the box
/// cannot be drawn at a sane size (the pictures' size follows the box's
/// aspect ratio and the film height; a guard here, before any picture is
/// allocated).
fn picture_style(scene: &SceneFile, sim: &FilmSim, warnings: &mut Vec<String>) -> Option<SnapshotStyle> {
    const MAX_ASPECT: f64 = 8.0;
    let d = sim.domain();
    let (lx, ly) = (d.lx(), d.ly());
    if ly / lx > MAX_ASPECT {
        warnings.push(format!(
            "no pictures: the box is {:.1} times deeper than wide (ly/lx), its top view would be too tall to draw",
            ly / lx
        ));
        return None;
    }
    let p = sim.particles();
    let top = p.pos().iter().zip(p.radius()).map(|(x, r)| x.z + r).fold(0.0, f64::max);
    let h0 = scene.initial_height();
    let z = 1.05 * top.max(if h0.is_finite() { h0 } else { 0.0 });
    let mut style = SnapshotStyle::default();
    if z > MAX_ASPECT * lx {
        style.z_max = Some(MAX_ASPECT * lx);
        warnings.push(format!(
            "the side views show heights up to {:.4e} m ({MAX_ASPECT} box widths) of the {:.4e} m film",
            MAX_ASPECT * lx,
            z
        ));
    }
    Some(style)
}

fn threads_of(scene: &SceneFile) -> usize {
    match scene.run.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    }
}

/// What `drive` needs to know about where it starts.
struct Start {
    step: u64,
    /// Last step in the trajectories and the time series (after the rollback).
    xyz_last: Option<u64>,
    gsd_last: Option<u64>,
    csv_last: Option<u64>,
    /// Stepping wall time and pair evaluations before this invocation (from the checkpoint).
    cost_before: Cost,
    resumed: bool,
    checkpoint_step: Option<u64>,
    warnings: Vec<String>,
}

/// Creates the folder and `plots/` and checks that both can be written,
/// before any step is taken.
fn preflight(rd: &RunDir) -> CliResult<()> {
    let probe = |dir: &Path| -> std::io::Result<()> {
        std::fs::create_dir_all(dir)?;
        let p = dir.join(format!(".dryfilm-probe-{}", std::process::id()));
        std::fs::write(&p, b"probe")?;
        std::fs::remove_file(&p)
    };
    for dir in [rd.path().to_path_buf(), rd.file(rundir::PLOTS)] {
        probe(&dir)
            .map_err(|e| CliError::Failed(format!("cannot write into {}: {e}; nothing was run", dir.display())))?;
    }
    Ok(())
}

/// Runs `scene` in the folder `rd` as `plan` says ([`RunDir::plan`]):
/// from step 0 (the scene is checked first: every error, exit 2; then the
/// run the folder holds, if any, is removed), from the
/// folder's checkpoint (the journal is cut back to it first), or not at
/// all (a finished run: its summary is returned). This is what `dryfilm
/// run` and `dryfilm resume` do after deciding the plan; programs that
/// drive many runs (sweeps) call it the same way.
pub fn execute(scene: &SceneFile, rd: &RunDir, plan: Plan, mode: ProgressMode) -> CliResult<RunSummaryJson> {
    match plan {
        Plan::Finished { .. } => {
            let text = std::fs::read_to_string(rd.file(rundir::SUMMARY))
                .map_err(|e| CliError::Failed(format!("{}: {e}", rd.file(rundir::SUMMARY).display())))?;
            let mut s: RunSummaryJson = serde_json::from_str(&text)
                .map_err(|e| CliError::Failed(format!("{}: {e}", rd.file(rundir::SUMMARY).display())))?;
            s.steps_this_run = 0;
            s.wall_time_s = 0.0;
            s.particle_steps_per_s = 0.0;
            Ok(s)
        }
        Plan::Start => {
            let report = check(scene, &CheckOptions { probe: false, dir: None });
            let d = &report.diagnostics;
            if !d.is_ok() {
                return Err(CliError::Invalid(d.errors.iter().map(|i| i.message.clone()).collect()));
            }
            let warnings: Vec<String> = d.warnings.iter().map(|i| i.message.clone()).collect();
            if mode != ProgressMode::Quiet {
                for w in &warnings {
                    eprintln!("warning: {w}");
                }
            }
            let sim = match report.sim {
                Some(s) => s,
                // `check` left the placement to us: it takes a while, so say how far it is
                None => scenes::build_with_progress(scene, placement_progress(mode)).map_err(CliError::invalid)?,
            };
            // Whatever run the folder holds goes (a run of this scene that never reached a
            // checkpoint, or another one replaced with --force): the plan says so.
            rd.clear()?;
            preflight(rd)?;
            scene.save(rd.file(rundir::SCENE)).map_err(|e| CliError::Failed(e.to_string()))?;
            let start = Start {
                step: 0,
                xyz_last: None,
                gsd_last: None,
                csv_last: None,
                cost_before: Cost::default(),
                resumed: false,
                checkpoint_step: None,
                warnings,
            };
            drive(scene, rd, sim, mode, start)
        }
        Plan::Resume { .. } => {
            let written = rd.scene()?;
            let c = rd.read_checkpoint(&written)?;
            crate::scene_errors(scene)?;
            let mut warnings: Vec<String> = scene.check().warnings.into_iter().map(|i| i.message).collect();
            preflight(rd)?;
            let cuts = rd.rollback(&written, c.step)?;
            let sim = scenes::restore(scene, &c).map_err(CliError::invalid)?;
            scene.save(rd.file(rundir::SCENE)).map_err(|e| CliError::Failed(e.to_string()))?;
            for t in &cuts {
                if t.changed() && mode != ProgressMode::Quiet {
                    eprintln!(
                        "note: {}: cut back to step {} ({} records after the checkpoint{} removed)",
                        t.path.display(),
                        t.last_step.map_or("-".to_string(), |s| s.to_string()),
                        t.removed,
                        if t.torn { ", one of them torn," } else { "" }
                    );
                }
            }
            for w in sim.warnings() {
                if !warnings.contains(w) {
                    warnings.push(w.clone());
                }
            }
            let last = |file: &str| {
                rundir::JOURNAL.iter().position(|j| j.file == file).and_then(|k| cuts.get(k)).and_then(|t| t.last_step)
            };
            let start = Start {
                step: c.step,
                csv_last: last(rundir::TIMESERIES),
                xyz_last: last(rundir::TRAJECTORY),
                gsd_last: last(rundir::TRAJECTORY_GSD),
                cost_before: Cost::of_summary(rd, c.step),
                resumed: true,
                checkpoint_step: Some(c.step),
                warnings,
            };
            drive(scene, rd, sim, mode, start)
        }
    }
}

/// Runs `scene` from its initial state in `dir` (refusing a folder that
/// holds another run; resuming one of the same scene; nothing for a
/// finished one). See [`execute`].
pub fn run(scene: &SceneFile, dir: &Path, mode: ProgressMode) -> CliResult<RunSummaryJson> {
    let rd = RunDir::new(dir);
    let plan = rd.plan(scene, false)?;
    execute(scene, &rd, plan, mode)
}

/// Continues the run in `dir` from its checkpoint with the scene of
/// `dir/scene.toml` after the `--set` overrides `sets` and `threads`, which
/// may only change [`rundir::MUTABLE_KEYS`] (end time, cadences, threads):
/// any other key is refused, naming it (exit 2). A folder whose run never
/// reached a checkpoint starts again from step 0; a finished run whose
/// stop rule is still reached is left as it is.
pub fn resume(dir: &Path, sets: &[String], threads: Option<usize>, mode: ProgressMode) -> CliResult<RunSummaryJson> {
    let rd = RunDir::new(dir);
    let old = match rd.state()? {
        RunState::Empty => {
            return Err(CliError::Refused(format!(
                "{}: no run to resume (no {}); start one with `dryfilm run`",
                dir.display(),
                rundir::SCENE
            )))
        }
        RunState::Started { scene } | RunState::Unfinished { scene, .. } | RunState::Finished { scene, .. } => *scene,
    };
    let mut scene = crate::apply_sets_unchecked(old.clone(), sets)?;
    if let Some(t) = threads {
        scene.run.threads = t;
    }
    let fixed = rundir::fixed_changes(&old, &scene);
    if !fixed.is_empty() {
        let keys: Vec<String> = fixed.iter().map(|c| format!("`{}` ({} -> {})", c.key, c.old, c.new)).collect();
        return Err(CliError::Refused(format!(
            "resume --set: {} cannot change in a continued run (only {} may); start a new run with `dryfilm run` and \
             another --out instead",
            keys.join(", "),
            rundir::MUTABLE_KEYS.join(", ")
        )));
    }
    crate::scene_errors(&scene)?;
    let plan = rd.plan(&scene, false)?;
    if plan == Plan::Start && mode != ProgressMode::Quiet {
        eprintln!("note: {}: the run never reached a checkpoint; starting again from step 0", dir.display());
    }
    execute(&scene, &rd, plan, mode)
}

/// The cost of a run since step 0, carried from one invocation to the next
/// in `summary.json` (written after each checkpoint; the checkpoint itself
/// stays free of wall times, so that an interrupted and resumed run's
/// checkpoint is byte-identical to an uninterrupted one's).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Cost {
    /// Stepping wall time \[s\].
    wall_s: f64,
    /// Radial pair evaluations.
    pairs: u64,
}

impl Cost {
    /// The cost recorded in the folder's `summary.json` when it was written
    /// at (or after, for a failed run) the checkpoint at `step`; zero
    /// otherwise (a summary of an older run, none at all).
    fn of_summary(rd: &RunDir, step: u64) -> Self {
        let text = std::fs::read_to_string(rd.file(rundir::SUMMARY)).unwrap_or_default();
        match serde_json::from_str::<RunSummaryJson>(&text) {
            Ok(s) if s.checkpoint_step == Some(step) && s.wall_time_total_s.is_finite() => {
                Self { wall_s: s.wall_time_total_s.max(0.0), pairs: s.pair_evaluations }
            }
            _ => Self::default(),
        }
    }
}

struct Summarizer<'a> {
    scene: &'a SceneFile,
    start_step: u64,
    wall: Instant,
    warnings: Vec<String>,
    before: Cost,
    /// Pair evaluations of this invocation.
    pairs: std::cell::Cell<u64>,
}

impl Summarizer<'_> {
    fn make(
        &self,
        sim: &FilmSim,
        status: Status,
        checkpoint_step: Option<u64>,
        error: Option<String>,
    ) -> RunSummaryJson {
        let f = sim.frame();
        let n = f.particles.len();
        let report = analyze(f.particles.pos(), f.particles.radius(), f.domain, &AnalysisOptions::default()).ok();
        let steps_this_run = sim.step_count().saturating_sub(self.start_step);
        let wall_s = self.wall.elapsed().as_secs_f64();
        let finite = |x: f64| x.is_finite().then_some(x);
        RunSummaryJson {
            status,
            scene: self.scene.name.clone(),
            steps: sim.step_count(),
            steps_this_run,
            checkpoint_step,
            time_s: sim.time(),
            h_over_d: sim.h_over_d(),
            n_total: n,
            fraction_on_substrate: report.as_ref().and_then(|r| finite(r.fraction_on_substrate())),
            layers: report.as_ref().map_or_else(Vec::new, |r| r.layers.iter().map(LayerJson::from).collect()),
            suspended: report.as_ref().map_or(n, |r| r.suspended),
            wall_time_s: wall_s,
            particle_steps_per_s: if wall_s > 0.0 { (n as u64 * steps_this_run) as f64 / wall_s } else { 0.0 },
            wall_time_total_s: self.before.wall_s + wall_s,
            pair_evaluations: self.before.pairs + self.pairs.get(),
            threads: threads_of(self.scene),
            lateral_rebuild_threshold: self.scene.forces.capillary.lateral_rebuild_threshold,
            max_overlap_ratio: finite(sim.stats().max_overlap_ratio),
            warnings: self.warnings.clone(),
            error,
            output_errors: Vec::new(),
        }
    }
}

/// Writes `sim`'s checkpoint, streamed from its state (no copy of it).
fn write_checkpoint(rd: &RunDir, scene: &SceneFile, outputs: &Outputs, sim: &FilmSim) -> dryfilm::Result<()> {
    let mut c = sim.checkpoint_ref();
    rundir::stamp(c.extra.to_mut(), scene);
    // The journal first: the outputs must hold every record up to the checkpoint's step.
    outputs.sync()?;
    c.write_atomic(rd.file(rundir::CHECKPOINT))
}

fn drive(
    scene: &SceneFile,
    rd: &RunDir,
    mut sim: FilmSim,
    mode: ProgressMode,
    start: Start,
) -> CliResult<RunSummaryJson> {
    if let Err(e) = signals::install() {
        eprintln!(
            "warning: cannot catch SIGINT/SIGTERM ({e}): an interruption keeps only the last periodic checkpoint"
        );
    }
    let o = &scene.output;
    let stop = StopRule::of(scene);
    let n = sim.particles().len();
    let grid = restart_grid(n, o.checkpoint_every);
    let xyz_opts = XyzOptions { unit: o.xyz_length_unit, ..XyzOptions::default() };
    let (xyz_path, csv_path) = (rd.file(rundir::TRAJECTORY), rd.file(rundir::TIMESERIES));
    let io = |e: dryfilm::Error| CliError::Failed(e.to_string());
    let xyz = match (o.xyz_every, start.resumed) {
        (0, _) => None,
        (_, false) => Some(XyzWriter::create(&xyz_path, xyz_opts).map_err(io)?),
        (_, true) => Some(XyzWriter::append(&xyz_path, xyz_opts).map_err(io)?),
    };
    let gsd_path = rd.file(rundir::TRAJECTORY_GSD);
    let gsd = match (o.gsd_every, start.resumed) {
        (0, _) => None,
        (_, false) => Some(GsdWriter::create(&gsd_path, GsdOptions::default()).map_err(io)?),
        (_, true) => Some(GsdWriter::append(&gsd_path, GsdOptions::default()).map_err(io)?),
    };
    let csv = match (o.csv_every, start.resumed) {
        (0, _) => None,
        (_, false) => Some(DryingCsv::create(&csv_path, o.csv_layers).map_err(io)?),
        (_, true) => Some(DryingCsv::append(&csv_path, o.csv_layers, AnalysisOptions::default()).map_err(io)?),
    };
    let mut warnings = start.warnings;
    let style = picture_style(scene, &sim, &mut warnings);
    // Targets already passed (a resumed run) are not taken again.
    let h_over_d_now = sim.h_over_d();
    let targets: Vec<f64> =
        o.snapshot_h_over_d.iter().copied().filter(|&t| !start.resumed || t < h_over_d_now).collect();
    let pictures = match &style {
        Some(st) => Some(Pictures {
            rec: SnapshotRecorder::new(rd.file(rundir::PLOTS), &targets, st.clone())
                .map_err(io)?
                .every(o.snapshot_every),
            error: None,
        }),
        None => None,
    };
    let outputs = Outputs {
        xyz: xyz.map(|x| Shared::new(x, start.xyz_last, o.xyz_every)),
        gsd: gsd.map(|g| Shared::new(g, start.gsd_last, o.gsd_every)),
        csv: csv.map(|c| Shared::new(c, start.csv_last, o.csv_every)),
        pictures: pictures.map(|p| Shared::new(p, None, 0)),
        progress: Shared::new(Progress::new(mode, start.step, stop.end_step_of(scene), n), None, 0),
        xyz_every: o.xyz_every.max(1),
        gsd_every: o.gsd_every.max(1),
        csv_every: o.csv_every.max(1),
        snap_every: if o.snapshot_every > 0 { gcd(100, o.snapshot_every) } else { 100 },
    };
    outputs.attach(&mut sim);
    let summarizer = Summarizer {
        scene,
        start_step: start.step,
        wall: Instant::now(),
        warnings,
        before: start.cost_before,
        pairs: std::cell::Cell::new(0),
    };
    let mut counted_to = start.step;
    let mut checkpoint_step = start.checkpoint_step;
    let mut last_checkpoint = Instant::now();
    let interval = o.checkpoint_interval_s;
    let fail = |sim: &FilmSim, outputs: &Outputs, checkpoint_step: Option<u64>, e: dryfilm::Error| -> CliError {
        let _ = outputs.progress.with(|p| p.clear());
        let _ = outputs.sync();
        let step = sim.step_count();
        let msg = crate::message(&e);
        let s = summarizer.make(sim, Status::Failed, checkpoint_step, Some(msg.clone()));
        let summary_written = write_json(rd.file(rundir::SUMMARY), &s).is_ok();
        let safe = match checkpoint_step {
            Some(c) => {
                format!("{} (step {c}) and the outputs up to it are intact", rd.file(rundir::CHECKPOINT).display())
            }
            None => "no checkpoint was written yet (`dryfilm resume` starts again from step 0)".into(),
        };
        let advice = match e {
            dryfilm::Error::Io { .. } => format!(
                "free disk space or fix the permissions, then continue with `dryfilm resume {}`",
                rd.path().display()
            ),
            dryfilm::Error::Unstable { .. } => {
                "the scene is unstable here: change it (e.g. a smaller integrator.dt_ns) and start again with --force"
                    .into()
            }
            _ => format!("then continue with `dryfilm resume {}`", rd.path().display()),
        };
        CliError::Failed(format!(
            "{msg}; the run stopped at step {step}; {safe}{}; {advice}",
            if summary_written { ", summary.json says status \"failed\"" } else { "" }
        ))
    };
    loop {
        if stop.reached(sim.time(), sim.dt(), sim.h_over_d()) {
            break;
        }
        let next = (sim.step_count() / grid + 1) * grid;
        let ran = sim.run_until(|f| stop.reached(f.time, f.dt, f.h_over_d()) || f.step >= next);
        let now = sim.step_count();
        summarizer.pairs.set(summarizer.pairs.get() + sim.radial_pairs() as u64 * (now - counted_to));
        counted_to = now;
        if let Err(e) = ran {
            return Err(fail(&sim, &outputs, checkpoint_step, e));
        }
        if sim.step_count() != next || stop.reached(sim.time(), sim.dt(), sim.h_over_d()) {
            continue;
        }
        // A grid point: a checkpoint on disk when due; the run goes on with
        // the same simulation (the checkpoint is lossless: restoring it in
        // memory, as dryfilm did before file format 2, would change nothing
        // but cost a scene build, ≈ 3 % of a 1000-step segment of the paper's
        // monolayer: crates/dryfilm/examples/restore_cost.rs)
        let signal = signals::received();
        let due = signal.is_some()
            || (o.checkpoint_every > 0 && next.is_multiple_of(o.checkpoint_every))
            || (interval > 0.0 && last_checkpoint.elapsed().as_secs_f64() >= interval);
        if due {
            if let Err(e) = write_checkpoint(rd, scene, &outputs, &sim) {
                return Err(fail(&sim, &outputs, checkpoint_step, e));
            }
            checkpoint_step = Some(next);
            last_checkpoint = Instant::now();
            let status = if signal.is_some() { Status::Interrupted } else { Status::Running };
            let s = summarizer.make(
                &sim,
                status,
                checkpoint_step,
                signal.map(|s| format!("interrupted by {}", signals::name(s))),
            );
            if let Err(e) = write_json(rd.file(rundir::SUMMARY), &s) {
                return Err(fail(&sim, &outputs, checkpoint_step, e));
            }
        }
        if let Some(sig) = signal {
            let _ = outputs.progress.with(|p| p.clear());
            return Err(CliError::Interrupted {
                signal: sig,
                message: format!(
                    "interrupted by {} at step {next}: {} and summary.json (status \"interrupted\") written; continue \
                     with `dryfilm resume {}`",
                    signals::name(sig),
                    rd.file(rundir::CHECKPOINT).display(),
                    rd.path().display()
                ),
            });
        }
    }
    let _ = outputs.progress.with(|p| p.clear());
    // The end: last records, the final checkpoint, the summary, then the pictures.
    let end = (|| -> dryfilm::Result<()> {
        outputs.final_frame(&sim.frame())?;
        write_checkpoint(rd, scene, &outputs, &sim)
    })();
    if let Err(e) = end {
        return Err(fail(&sim, &outputs, checkpoint_step, e));
    }
    checkpoint_step = Some(sim.step_count());
    let mut summary = summarizer.make(&sim, Status::Finished, checkpoint_step, None);
    if let Err(e) = write_json(rd.file(rundir::SUMMARY), &summary) {
        return Err(fail(&sim, &outputs, checkpoint_step, e));
    }
    let mut output_errors = Vec::new();
    if let Some(p) = &outputs.pictures {
        if let Ok(Some(e)) = p.with(|p| p.error.clone()) {
            output_errors.push(e);
        }
    }
    if let Some(style) = &style {
        let f = sim.frame();
        let snap = dryfilm::outputs::snapshot(&f);
        let grid_png = rd.file(rundir::PLOTS).join("snapshots.png");
        let drawn = match &outputs.pictures {
            Some(p) => p.with(|p| -> dryfilm::Result<()> {
                let mut panels: Vec<Snapshot<'_>> = p.rec.captured().iter().map(|c| c.as_snapshot()).collect();
                if panels.last().is_none_or(|q| q.step != snap.step) {
                    panels.push(snap);
                }
                std::fs::create_dir_all(rd.file(rundir::PLOTS)).map_err(|e| dryfilm::Error::Io {
                    path: rd.file(rundir::PLOTS).display().to_string(),
                    message: e.to_string(),
                })?;
                render::render_snapshot_grid(&panels, 4, style)?.save_png(&grid_png)
            }),
            None => Ok(Ok(())),
        };
        if let Ok(Err(e)) | Err(e) = drawn {
            output_errors.push(format!("plots/snapshots.png not written: {e}"));
        }
    }
    if o.csv_every > 0 {
        match draw_series_plots(rd.path()) {
            Ok(w) => output_errors.extend(w),
            Err(e) => output_errors.push(format!("time-series plots not drawn: {e}")),
        }
    }
    if !output_errors.is_empty() {
        summary.output_errors = output_errors;
        let _ = write_json(rd.file(rundir::SUMMARY), &summary);
    }
    Ok(summary)
}

/// Draws `plots/order_vs_h_over_d.png` (Fig. 6-style) and
/// `plots/layer_counts.png` from `dir/timeseries.csv`; returns a message
/// for each picture that could not be drawn (e.g. no `h_over_d` column, an
/// unwritable `plots/`). Errors when the time series cannot be read.
pub fn draw_series_plots(dir: &Path) -> CliResult<Vec<String>> {
    let ts = read_csv(dir.join(rundir::TIMESERIES)).map_err(CliError::invalid)?;
    let plots = dir.join(rundir::PLOTS);
    let mut warnings = Vec::new();
    if let Err(e) = std::fs::create_dir_all(&plots) {
        warnings.push(format!("{} cannot be created: {e}", plots.display()));
        return Ok(warnings);
    }
    for (name, fig) in
        [("order_vs_h_over_d.png", render::order_vs_thickness(&ts)), ("layer_counts.png", render::layer_counts(&ts))]
    {
        if let Err(e) = fig.and_then(|fig| fig.save_png(plots.join(name))) {
            warnings.push(format!("plots/{name} not written: {e}"));
        }
    }
    Ok(warnings)
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}
