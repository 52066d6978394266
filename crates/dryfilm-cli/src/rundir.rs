//! Run folders: what is in one, whether its run is finished, whether its
//! scene matches another, and how to resume it.
//!
//! A run folder holds the files of one run ([`RunDir`] names them):
//! `scene.toml` (the resolved scene), `checkpoint.bin` (the last
//! checkpoint, stamped with the scene it belongs to), `summary.json` (with
//! `status`: `running`, `interrupted`, `failed` or `finished`), the journal
//! (`timeseries.csv`, `trajectory.xyz`, `trajectory.gsd`: step-ordered, cut back to the
//! checkpoint's step before a resumed run appends) and `plots/`.
//!
//! `dryfilm run`, `dryfilm resume` and anything that drives many runs
//! (sweeps, precision studies) decide with [`RunDir::plan`] what to do with
//! a folder:
//!
//! ```no_run
//! use dryfilm_cli::rundir::{Plan, RunDir};
//! # fn f(scene: &dryfilm::io::SceneFile) -> dryfilm_cli::CliResult<()> {
//! let dir = RunDir::new("runs/seed-3");
//! match dir.plan(scene, false)? {
//!     Plan::Finished { step } => println!("done at step {step}: skipped"),
//!     plan => {
//!         dryfilm_cli::run::execute(scene, &dir, plan, dryfilm_cli::run::ProgressMode::Quiet)?;
//!     }
//! }
//! # Ok(()) }
//! ```
//!
//! Two scenes "match" when they differ at most in the keys that may change
//! during a run ([`MUTABLE_KEYS`]: end time and h/d stop, threads, output
//! cadences and folder); a folder holding a run of another scene is refused
//! unless `force` (which removes that run's files, and only those).

use crate::{CliError, CliResult};
use dryfilm::io::gsd::{self, file::GsdFile};
use dryfilm::io::journal::Truncation;
use dryfilm::io::DryingCsv;
use dryfilm::io::{CheckpointFile, SceneFile, StepJournal, XyzWriter};
use dryfilm::scenes::{FilmCheckpoint, StopRule};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The resolved scene.
pub const SCENE: &str = "scene.toml";
/// The last checkpoint.
pub const CHECKPOINT: &str = "checkpoint.bin";
/// The summary with the run's status.
pub const SUMMARY: &str = "summary.json";
/// The drying time series (journal).
pub const TIMESERIES: &str = "timeseries.csv";
/// The trajectory (journal).
pub const TRAJECTORY: &str = "trajectory.xyz";
/// The GSD trajectory (journal; written when `output.gsd_every` > 0).
pub const TRAJECTORY_GSD: &str = "trajectory.gsd";
/// The pictures.
pub const PLOTS: &str = "plots";

/// Scene keys that may change between a run and its continuation: when to
/// stop, threads (results do not depend on them), what to write how often
/// and where. Every other key defines the run.
pub const MUTABLE_KEYS: [&str; 11] = [
    "run.end_time_us",
    "run.stop_at_h_over_d",
    "run.threads",
    "output.directory",
    "output.xyz_every",
    "output.gsd_every",
    "output.csv_every",
    "output.snapshot_every",
    "output.snapshot_h_over_d",
    "output.checkpoint_every",
    "output.checkpoint_interval_s",
];

/// The key under which a checkpoint records its scene ([`fingerprint`]).
pub const CHECKPOINT_SCENE_KEY: &str = "scene";

/// A run's status in `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Running (written at each periodic checkpoint).
    Running,
    /// Stopped by SIGINT/SIGTERM after a final checkpoint.
    Interrupted,
    /// Stopped by an error (unstable, disk full…); the last checkpoint is intact.
    Failed,
    /// Reached its stop rule; every output written.
    Finished,
}

impl Status {
    /// The name in `summary.json`.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Running => "running",
            Status::Interrupted => "interrupted",
            Status::Failed => "failed",
            Status::Finished => "finished",
        }
    }
}

/// What a folder holds.
#[derive(Debug, Clone)]
pub enum RunState {
    /// No run: the folder is missing or holds none of a run's files.
    Empty,
    /// A scene but no checkpoint: a run that was stopped before its first checkpoint.
    Started {
        /// Its scene.
        scene: Box<SceneFile>,
    },
    /// A checkpoint of a run that has not finished (running when killed,
    /// interrupted, failed).
    Unfinished {
        /// Its scene.
        scene: Box<SceneFile>,
        /// The checkpoint's step.
        step: u64,
        /// The status in `summary.json`, when there is one.
        status: Option<Status>,
    },
    /// A finished run.
    Finished {
        /// Its scene.
        scene: Box<SceneFile>,
        /// The final step.
        step: u64,
    },
}

/// What to do with a folder for a given scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Plan {
    /// Start at step 0 (the folder holds no run, or one of the same scene
    /// that never reached a checkpoint).
    Start,
    /// Continue the run of the same scene from its checkpoint at step `from`.
    Resume {
        /// The checkpoint's step.
        from: u64,
    },
    /// The run of the same scene is finished and its stop rule reached: nothing to do.
    Finished {
        /// The final step.
        step: u64,
    },
}

/// A key whose value differs between two scenes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyChange {
    /// TOML path (`forces.contact.friction_sphere`, `particles.sphere[2].x_nm`).
    pub key: String,
    /// The value in the first scene (`-` when absent).
    pub old: String,
    /// The value in the second scene (`-` when absent).
    pub new: String,
}

impl std::fmt::Display for KeyChange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {} -> {}", self.key, self.old, self.new)
    }
}

fn flatten(prefix: &str, v: &toml::Value, out: &mut BTreeMap<String, String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                flatten(&p, v, out);
            }
        }
        toml::Value::Array(a) if a.iter().all(|x| x.is_table()) && !a.is_empty() => {
            for (k, v) in a.iter().enumerate() {
                flatten(&format!("{prefix}[{k}]"), v, out);
            }
        }
        other => {
            out.insert(prefix.to_string(), other.to_string());
        }
    }
}

/// Every key of `scene` with its value as TOML text (array-of-table
/// entries as `section[k].key`).
#[must_use]
pub fn scene_keys(scene: &SceneFile) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    if let Ok(v) = toml::Value::try_from(scene) {
        flatten("", &v, &mut out);
    }
    out
}

fn is_mutable(key: &str) -> bool {
    MUTABLE_KEYS.contains(&key)
}

fn diff(a: &BTreeMap<String, String>, b: &BTreeMap<String, String>, keep: impl Fn(&str) -> bool) -> Vec<KeyChange> {
    let mut keys: Vec<&String> = a.keys().chain(b.keys()).filter(|k| keep(k)).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| a.get(*k) != b.get(*k))
        .map(|k| KeyChange {
            key: k.clone(),
            old: a.get(k).cloned().unwrap_or_else(|| "-".into()),
            new: b.get(k).cloned().unwrap_or_else(|| "-".into()),
        })
        .collect()
}

/// Every key whose value differs between `old` and `new`.
#[must_use]
pub fn changed_keys(old: &SceneFile, new: &SceneFile) -> Vec<KeyChange> {
    diff(&scene_keys(old), &scene_keys(new), |_| true)
}

/// The keys outside [`MUTABLE_KEYS`] whose value differs: empty when `new`
/// may continue the run of `old`.
#[must_use]
pub fn fixed_changes(old: &SceneFile, new: &SceneFile) -> Vec<KeyChange> {
    diff(&scene_keys(old), &scene_keys(new), |k| !is_mutable(k))
}

/// The scene's identity: its keys outside [`MUTABLE_KEYS`], one
/// `key = value` line each, sorted. Two scenes may share a run when their
/// fingerprints are equal.
#[must_use]
pub fn fingerprint(scene: &SceneFile) -> String {
    scene_keys(scene).into_iter().filter(|(k, _)| !is_mutable(k)).map(|(k, v)| format!("{k} = {v}\n")).collect()
}

fn parse_fingerprint(text: &str) -> BTreeMap<String, String> {
    text.lines().filter_map(|l| l.split_once(" = ")).map(|(k, v)| (k.to_string(), v.to_string())).collect()
}

/// Records `scene`'s [`fingerprint`] in a checkpoint's `extra` map.
pub fn stamp(extra: &mut BTreeMap<String, Vec<u8>>, scene: &SceneFile) {
    extra.insert(CHECKPOINT_SCENE_KEY.into(), fingerprint(scene).into_bytes());
}

fn list(changes: &[KeyChange]) -> String {
    const SHOWN: usize = 8;
    let mut s: Vec<String> = changes.iter().take(SHOWN).map(|c| c.to_string()).collect();
    if changes.len() > SHOWN {
        s.push(format!("and {} more", changes.len() - SHOWN));
    }
    s.join(", ")
}

/// `summary.json` as far as the folder logic needs it.
#[derive(Debug, Deserialize)]
struct SummaryHead {
    #[serde(default)]
    status: Option<Status>,
    #[serde(default)]
    steps: Option<u64>,
}

/// A run folder.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunDir {
    path: PathBuf,
}

impl RunDir {
    /// The folder `path` (it need not exist).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        Self { path: path.into() }
    }
    /// The folder.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// The path of the run's file `name` ([`SCENE`], [`CHECKPOINT`]…).
    #[must_use]
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    fn refused(&self, what: String) -> CliError {
        CliError::Refused(format!("{}: {what}", self.path.display()))
    }

    /// Reads the folder's scene (values not checked).
    pub fn scene(&self) -> CliResult<SceneFile> {
        SceneFile::load_unchecked(self.file(SCENE))
            .map_err(|e| self.refused(format!("cannot read {SCENE}: {}", crate::message(&e))))
    }

    /// Reads the checkpoint and checks that it belongs to `scene`: its
    /// recorded fingerprint must equal the scene's (else the differing keys
    /// are named). A checkpoint without a fingerprint (written before
    /// dryfilm recorded it) is accepted.
    pub fn read_checkpoint(&self, scene: &SceneFile) -> CliResult<FilmCheckpoint> {
        let path = self.file(CHECKPOINT);
        let c = FilmCheckpoint::read(&path)
            .map_err(|e| self.refused(format!("{CHECKPOINT} cannot be used: {}", crate::message(&e))))?;
        if let Some(bytes) = c.extra.get(CHECKPOINT_SCENE_KEY) {
            let recorded = parse_fingerprint(&String::from_utf8_lossy(bytes));
            let now = parse_fingerprint(&fingerprint(scene));
            let changes = diff(&recorded, &now, |_| true);
            if !changes.is_empty() {
                return Err(self.refused(format!(
                    "{CHECKPOINT} was written by a run of another scene than {SCENE} ({}): it cannot be continued \
                     under this scene; restore the scene it was written with, or start again with --force",
                    list(&changes)
                )));
            }
        }
        Ok(c)
    }

    fn status(&self) -> Option<SummaryHead> {
        let text = std::fs::read_to_string(self.file(SUMMARY)).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// What the folder holds. Errors (refusals, exit 2) when it holds a
    /// checkpoint without a scene, or files that cannot be read.
    pub fn state(&self) -> CliResult<RunState> {
        let has = |name: &str| self.file(name).exists();
        if self.path.exists() && !self.path.is_dir() {
            return Err(self.refused("is not a folder".into()));
        }
        if !has(SCENE) {
            if has(CHECKPOINT) {
                return Err(self.refused(format!(
                    "holds {CHECKPOINT} but no {SCENE}: not a run folder this dryfilm can continue (use --force to \
                     start a new run here)"
                )));
            }
            return Ok(RunState::Empty);
        }
        let scene = Box::new(self.scene()?);
        if !has(CHECKPOINT) {
            return Ok(RunState::Started { scene });
        }
        let c = self.read_checkpoint(&scene)?;
        let head = self.status();
        let status = head.as_ref().and_then(|h| h.status);
        // Summaries written before `status` existed were written at the end of a run only.
        let finished = match (status, head.as_ref().and_then(|h| h.steps)) {
            (Some(Status::Finished), Some(s)) | (None, Some(s)) => s == c.step,
            _ => false,
        };
        Ok(if finished {
            RunState::Finished { scene, step: c.step }
        } else {
            RunState::Unfinished { scene, step: c.step, status }
        })
    }

    /// What `dryfilm run` does with this folder for `scene`: start, resume
    /// the same scene's run, or nothing (finished). A folder holding a run
    /// of another scene is refused naming the differing keys, unless
    /// `force`: then the plan is [`Plan::Start`], which removes the run's
    /// files ([`RunDir::clear`]) once the new scene has passed its checks.
    pub fn plan(&self, scene: &SceneFile, force: bool) -> CliResult<Plan> {
        if force {
            return Ok(Plan::Start);
        }
        let (old, step, finished) = match self.state()? {
            RunState::Empty => return Ok(Plan::Start),
            RunState::Started { scene: old } => (old, None, false),
            RunState::Unfinished { scene: old, step, .. } => (old, Some(step), false),
            RunState::Finished { scene: old, step } => (old, Some(step), true),
        };
        let changes = fixed_changes(&old, scene);
        if !changes.is_empty() {
            return Err(self.refused(format!(
                "holds another run (its {SCENE} differs in {}); use --force to replace it, or another --out",
                list(&changes)
            )));
        }
        let Some(step) = step else {
            return Ok(Plan::Start);
        };
        if finished {
            let c = self.read_checkpoint(&old)?;
            let h_over_d = c.interface.height / c.diameter;
            if StopRule::of(scene).reached(c.time, c.dt, h_over_d) {
                return Ok(Plan::Finished { step });
            }
        }
        Ok(Plan::Resume { from: step })
    }

    /// Removes the run's files (scene, checkpoint and its temporary files,
    /// summary, journal, the `plots/` folder), and nothing else.
    pub fn clear(&self) -> CliResult<()> {
        if !self.path.exists() {
            return Ok(());
        }
        let rm = |p: PathBuf| -> CliResult<()> {
            let r = if p.is_dir() { std::fs::remove_dir_all(&p) } else { std::fs::remove_file(&p) };
            match r {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    Err(CliError::Failed(format!("cannot remove {}: {e}", p.display())))
                }
                _ => Ok(()),
            }
        };
        for name in [SUMMARY, CHECKPOINT, TIMESERIES, TRAJECTORY, TRAJECTORY_GSD, SCENE] {
            rm(self.file(name))?;
        }
        if self.file(PLOTS).is_dir() {
            rm(self.file(PLOTS))?; // a file of that name is not ours
        }
        if let Ok(entries) = std::fs::read_dir(&self.path) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                let ours = [CHECKPOINT, SUMMARY, SCENE].iter().any(|f| name.starts_with(&format!(".{f}.tmp-")));
                if ours {
                    rm(e.path())?;
                }
            }
        }
        Ok(())
    }

    /// Cuts the journal back to step `step` (the checkpoint's) before a
    /// resumed run appends: every record after it, and a torn record at the
    /// end, go. `written` is the scene the files were written with: a
    /// record at `step` itself that is off its output's cadence (the final
    /// record of a finished run) goes too, so that a continued run has the
    /// records an uninterrupted one would have. Returns one [`Truncation`]
    /// per [`JOURNAL`] entry, in its order.
    pub fn rollback(&self, written: &SceneFile, step: u64) -> CliResult<Vec<Truncation>> {
        JOURNAL
            .iter()
            .map(|j| {
                let every = (j.every)(written);
                let keep = if every > 0 && !step.is_multiple_of(every) { step.saturating_sub(1) } else { step };
                (j.truncate)(&self.file(j.file), keep).map_err(CliError::Lib)
            })
            .collect()
    }
}

/// One output of the journal: its file in the run folder, its cadence in
/// the scene, and how to cut it back to a step ([`StepJournal::truncate_to_step`]
/// of its writer).
pub struct JournalFile {
    /// File name in the run folder.
    pub file: &'static str,
    /// Steps between its records in `scene` (0: not written).
    pub every: fn(&SceneFile) -> u64,
    /// Cuts a file of this format back to its records at steps ≤ the step.
    pub truncate: fn(&Path, u64) -> dryfilm::Result<Truncation>,
}

/// Every output that joins the journal. A new step-ordered writer (another
/// trajectory format) joins by implementing [`StepJournal`] and adding a
/// line here; `run` then syncs it before each checkpoint and `resume` cuts
/// it back.
pub const JOURNAL: [JournalFile; 3] = [
    JournalFile {
        file: TIMESERIES,
        every: |s| s.output.csv_every,
        truncate: <DryingCsv as StepJournal>::truncate_to_step,
    },
    JournalFile {
        file: TRAJECTORY,
        every: |s| s.output.xyz_every,
        truncate: <XyzWriter as StepJournal>::truncate_to_step,
    },
    JournalFile { file: TRAJECTORY_GSD, every: |s| s.output.gsd_every, truncate: truncate_gsd },
];

/// Cuts the GSD trajectory `path` back to its frames of steps ≤ `step`
/// (`dryfilm::io::gsd::truncate_to_step`, which also drops the bytes of a
/// frame whose index was never written: a torn record) and fsyncs it.
pub fn truncate_gsd(path: &Path, step: u64) -> dryfilm::Result<Truncation> {
    let len = |p: &Path| std::fs::metadata(p).map_or(0, |m| m.len());
    let frames = |p: &Path| GsdFile::open(p).map(|g| g.n_frames());
    if !path.exists() {
        return Ok(Truncation {
            path: path.to_path_buf(),
            kept: 0,
            removed: 0,
            last_step: None,
            torn: false,
            old_len: 0,
            new_len: 0,
        });
    }
    let old_len = len(path);
    let before = frames(path)?;
    let kept = gsd::truncate_to_step(path, step)?;
    let new_len = len(path);
    let last_step = match kept {
        0 => None,
        k => {
            let mut g = GsdFile::open(path)?;
            // HOOMD: a frame without configuration/step is at step 0.
            Some(
                g.read_chunk(k - 1, "configuration/step")?
                    .and_then(|c| c.as_u64())
                    .and_then(|v| v.first().copied())
                    .unwrap_or(0),
            )
        }
    };
    let removed = before.saturating_sub(kept);
    Ok(Truncation {
        path: path.to_path_buf(),
        kept,
        removed,
        last_step,
        torn: removed == 0 && new_len < old_len,
        old_len,
        new_len,
    })
}
