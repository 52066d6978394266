//! Studies: many runs of one scene, the runner shared by `dryfilm sweep`
//! and `dryfilm precision` (docs/studies.md).
//!
//! A study is the Cartesian product of `--vary KEY=v1,v2,…` settings
//! (any scene key, as `--set` takes it) × seeds (`run.seed`, and with
//! [`StudySpec::seed_placement`] the placement's `particles.random.seed`
//! too), with `--set` overrides applied to every run; `dryfilm precision`
//! adds one reference setting ([`StudySpec::reference`]). Its folder:
//!
//! | path | what |
//! |---|---|
//! | `study.toml` | the study as given ([`StudySpec`]): the same command finds it and continues the study |
//! | `base.toml` | the scene after `--set`, before the varied keys and the seeds |
//! | `runs/<setting>/seed-<k>/` | one run folder each ([`crate::rundir`]: `scene.toml`, `summary.json`, `checkpoint.bin`, the journal…) |
//! | `slurm/` | the job-array script and its logs (`--slurm`, [`slurm`]) |
//! | `sweep.csv` or `runs.csv` + `precision.csv`, `plots/` | what [`crate::sweep`] or [`crate::precision`] computes from the finished runs |
//!
//! Every run goes through [`run_one`], locally ([`run_local`], `--jobs J`
//! at once) or as a Slurm array task (`dryfilm study-task DIR K`): a
//! finished run is skipped, an interrupted one resumes from its
//! checkpoint ([`RunDir::plan`], the same logic as `dryfilm run`), a
//! failed one is not run again unless asked (`--retry-failed`). A lock
//! file in each run folder keeps two processes from running it at once.

pub mod collect;
pub mod command;
pub mod plots;
pub mod slurm;
pub mod stats;

use crate::run::{self as runner, ProgressMode};
use crate::rundir::{self, Plan, RunDir, RunState, Status};
use crate::{apply_sets_unchecked, resolve_scene, signals, CliError, CliResult};
use dryfilm::io::SceneFile;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The study as given on the command line.
pub const STUDY_FILE: &str = "study.toml";
/// The scene after `--set`, before the varied keys and the seeds.
pub const BASE_FILE: &str = "base.toml";
/// The folder of the run folders.
pub const RUNS_DIR: &str = "runs";
/// In a run folder: why the run could not start or stopped (a refused
/// scene, an error before the first summary), for [`collect`].
pub const ERROR_FILE: &str = "study-error.txt";
/// In a run folder: held (flock) by the process running it.
pub const LOCK_FILE: &str = ".study-lock";
/// The study format version this crate writes.
pub const STUDY_FORMAT_VERSION: u32 = 1;
/// Most runs in one study.
pub const MAX_RUNS: usize = 100_000;
/// Most seeds.
pub const MAX_SEEDS: u64 = 10_000;

/// What is computed from the finished runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StudyKind {
    /// `dryfilm sweep`: metrics against parameters ([`crate::sweep`]).
    Sweep,
    /// `dryfilm precision`: errors against a reference and cost ([`crate::precision`]).
    Precision,
}

impl StudyKind {
    /// The command's name.
    #[must_use]
    pub fn as_str(self) -> &'static str {
        match self {
            StudyKind::Sweep => "sweep",
            StudyKind::Precision => "precision",
        }
    }
}

/// One varied key and its values (as written after `--vary KEY=`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// The key as `--set` takes it (`integrator.dt`, `box.size`, `particles.coverage`).
    pub key: String,
    /// Its values, each as `--set` takes it (`0.01`, `5ps`, `baoab`).
    pub values: Vec<String>,
}

/// A study: what `dryfilm sweep` / `dryfilm precision` was given. Stored as
/// `study.toml`; the same command with the same study folder continues it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    /// [`STUDY_FORMAT_VERSION`].
    pub format_version: u32,
    /// Sweep or precision.
    pub kind: StudyKind,
    /// The preset name or scene file, as given.
    pub scene: String,
    /// `--set` overrides applied to every run, in order.
    #[serde(default)]
    pub sets: Vec<String>,
    /// The seeds: each setting runs once per seed with `run.seed` = the seed.
    pub seeds: Vec<u64>,
    /// Each seed also sets the placement's `particles.random.seed` (default
    /// false: every run starts from the same placement, the seeds vary the
    /// Brownian noise only).
    #[serde(default)]
    pub seed_placement: bool,
    /// The reference setting of a precision study (`KEY=value` each, applied
    /// after `--set`; keys not named keep the base scene's values).
    #[serde(default)]
    pub reference: Vec<String>,
    /// The varied keys; the settings are their Cartesian product (the last
    /// key varies fastest).
    #[serde(default)]
    pub vary: Vec<Vary>,
}

/// Parses `--vary KEY=v1,v2,…` (values cannot contain commas).
pub fn parse_vary(arg: &str) -> CliResult<Vary> {
    let bad = |why: &str| {
        CliError::Invalid(vec![format!("--vary `{arg}`: {why} (e.g. --vary integrator.dt=0.005ns,0.01ns)")])
    };
    let (key, values) = arg.split_once('=').ok_or_else(|| bad("expected KEY=v1,v2,…"))?;
    let key = key.trim();
    if key.is_empty() {
        return Err(bad("empty key"));
    }
    let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
    if values.iter().any(String::is_empty) {
        return Err(bad("an empty value"));
    }
    for (k, v) in values.iter().enumerate() {
        if values[..k].contains(v) {
            return Err(bad(&format!("the value `{v}` twice")));
        }
    }
    Ok(Vary { key: key.to_string(), values })
}

/// Parses `--seeds`: a count K (seeds 1, 2, …, K) or a list `3,7,11`.
pub fn parse_seeds(arg: &str) -> CliResult<Vec<u64>> {
    let bad = |why: String| CliError::Invalid(vec![format!("--seeds `{arg}`: {why}")]);
    let arg = arg.trim();
    if !arg.contains(',') {
        let k: u64 = arg.parse().map_err(|_| bad("expected a count (e.g. 3) or a list (e.g. 1,5,9)".into()))?;
        if k == 0 || k > MAX_SEEDS {
            return Err(bad(format!("must be in 1..={MAX_SEEDS}")));
        }
        return Ok((1..=k).collect());
    }
    let mut seeds = Vec::new();
    for s in arg.split(',') {
        let k: u64 = s.trim().parse().map_err(|_| bad(format!("`{}` is not a seed (an integer >= 0)", s.trim())))?;
        if seeds.contains(&k) {
            return Err(bad(format!("seed {k} twice")));
        }
        seeds.push(k);
    }
    if seeds.len() as u64 > MAX_SEEDS {
        return Err(bad(format!("at most {MAX_SEEDS} seeds")));
    }
    Ok(seeds)
}

/// Splits `--reference` arguments into `KEY=value` assignments: each
/// argument may hold several, separated by commas (`integrator.dt=2.5ps,
/// forces.dlvo.tolerance=1e-4`).
pub fn parse_reference(args: &[String]) -> CliResult<Vec<String>> {
    let mut out: Vec<String> = Vec::new();
    for a in args {
        for part in a.split(',') {
            let part = part.trim();
            if part.is_empty() {
                continue;
            }
            if part.contains('=') {
                out.push(part.to_string());
            } else {
                return Err(CliError::Invalid(vec![format!(
                    "--reference `{a}`: `{part}` is not KEY=value (e.g. --reference integrator.dt=2.5ps,integrator.scheme=baoab)"
                )]));
            }
        }
    }
    Ok(out)
}

/// One setting: the assignments of a point of the product (or the reference).
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// Index (0-based; the reference comes last).
    pub index: usize,
    /// `KEY=value` assignments applied after `--set`.
    pub assignments: Vec<String>,
    /// The value of each varied key as given (empty for the reference).
    pub given: Vec<String>,
    /// True for the reference setting of a precision study.
    pub reference: bool,
    /// The folder name under `runs/`.
    pub dir: String,
}

/// One run: a setting and a seed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Index (the Slurm array index): seed-major, so that the first runs
    /// cover every setting once.
    pub index: usize,
    /// Its setting.
    pub setting: usize,
    /// Its seed.
    pub seed: u64,
    /// Its folder relative to the study folder.
    pub rel: PathBuf,
}

/// A study folder with its settings and runs.
#[derive(Debug, Clone)]
pub struct Study {
    /// The folder.
    pub dir: PathBuf,
    /// What was given.
    pub spec: StudySpec,
    /// The scene after `--set`.
    pub base: SceneFile,
    /// The settings (product order, then the reference).
    pub settings: Vec<Setting>,
    /// The runs.
    pub runs: Vec<RunSpec>,
    /// For each varied key, the scene keys it sets (`box.size` → `box.lx_nm`, `box.ly_nm`).
    pub schema_keys: Vec<Vec<String>>,
}

fn sanitize(s: &str) -> String {
    s.chars().map(|c| if c.is_ascii_alphanumeric() || "._=+-".contains(c) { c } else { '_' }).collect()
}

fn setting_dir(index: usize, vary: &[Vary], given: &[String]) -> String {
    let mut s = format!("{index:03}");
    for (v, value) in vary.iter().zip(given) {
        let leaf = v.key.rsplit('.').next().unwrap_or(&v.key);
        s.push_str(&format!("-{leaf}={value}"));
    }
    let mut s = sanitize(&s);
    if s.len() > 96 {
        s.truncate(96);
    }
    s
}

fn io_failed(what: &str, path: &Path, e: impl std::fmt::Display) -> CliError {
    CliError::Failed(format!("{what} {}: {e}", path.display()))
}

fn read_toml<T: for<'de> Deserialize<'de>>(path: &Path) -> CliResult<T> {
    let text = std::fs::read_to_string(path).map_err(|e| io_failed("cannot read", path, e))?;
    toml::from_str(&text).map_err(|e| {
        CliError::Refused(format!("{}: not a study file this dryfilm reads: {}", path.display(), e.message().trim()))
    })
}

fn write_file_atomic(path: &Path, text: &str) -> CliResult<()> {
    dryfilm::io::write_atomic(path, text.as_bytes()).map_err(|e| CliError::Failed(crate::message(&e)))
}

impl StudySpec {
    /// The differences to `other`, one phrase each (empty when equal).
    fn differences(&self, other: &StudySpec) -> Vec<String> {
        let mut d = Vec::new();
        let mut cmp = |name: &str, a: String, b: String| {
            if a != b {
                d.push(format!("{name}: {a} -> {b}"));
            }
        };
        cmp("command", self.kind.as_str().into(), other.kind.as_str().into());
        cmp("scene", self.scene.clone(), other.scene.clone());
        cmp("--set", format!("{:?}", self.sets), format!("{:?}", other.sets));
        cmp("--vary", vary_text(&self.vary), vary_text(&other.vary));
        cmp("--seeds", format!("{:?}", self.seeds), format!("{:?}", other.seeds));
        cmp("--seed-placement", self.seed_placement.to_string(), other.seed_placement.to_string());
        cmp("--reference", format!("{:?}", self.reference), format!("{:?}", other.reference));
        d
    }

    /// The checks that need no scene: kind-specific options, duplicate keys,
    /// keys the seeds own, the number of runs.
    fn check_shape(&self) -> CliResult<()> {
        let mut e = Vec::new();
        match self.kind {
            StudyKind::Precision if self.reference.is_empty() => e.push(
                "precision: --reference KEY=value,… is required (the setting the others are compared with)".into(),
            ),
            StudyKind::Sweep if !self.reference.is_empty() => {
                e.push("sweep: --reference is for `dryfilm precision`".into())
            }
            _ => {}
        }
        if self.seeds.is_empty() {
            e.push("--seeds: at least one seed".into());
        }
        for (k, v) in self.vary.iter().enumerate() {
            if self.vary[..k].iter().any(|w| w.key == v.key) {
                e.push(format!("--vary `{}` given twice", v.key));
            }
            if matches!(v.key.as_str(), "run.seed" | "output.directory") {
                e.push(format!(
                    "--vary `{}`: the study sets it for each run (seeds: --seeds; the placement seed: --seed-placement)",
                    v.key
                ));
            }
            if self.seed_placement && v.key == "particles.random.seed" {
                e.push("--vary particles.random.seed with --seed-placement: the seeds set it".into());
            }
        }
        let settings: usize = self.vary.iter().map(|v| v.values.len()).product::<usize>()
            + usize::from(self.kind == StudyKind::Precision);
        let runs = settings.saturating_mul(self.seeds.len());
        if runs > MAX_RUNS {
            e.push(format!("{runs} runs ({settings} settings x {} seeds): at most {MAX_RUNS}", self.seeds.len()));
        }
        if e.is_empty() {
            Ok(())
        } else {
            Err(CliError::Invalid(e))
        }
    }
}

fn vary_text(v: &[Vary]) -> String {
    v.iter().map(|v| format!("{}={}", v.key, v.values.join(","))).collect::<Vec<_>>().join(" ")
}

impl Study {
    /// The study `spec` in folder `dir`: made there (the folder, `study.toml`,
    /// `base.toml`, every run folder with its resolved `scene.toml`) or, when
    /// the folder holds this study already, opened to continue it. Every
    /// run's scene is checked first ([`SceneFile::check`]; every error at
    /// once, exit 2). A folder holding another study is refused, naming what
    /// differs; so is a base scene that changed since (an edited scene file,
    /// another dryfilm's preset).
    pub fn create_or_open(dir: &Path, spec: StudySpec) -> CliResult<Study> {
        spec.check_shape()?;
        let base = resolve_scene(&spec.scene, &spec.sets)?;
        let study_file = dir.join(STUDY_FILE);
        let base = if study_file.exists() {
            let old: StudySpec = read_toml(&study_file)?;
            let diff = old.differences(&spec);
            if !diff.is_empty() {
                return Err(CliError::Refused(format!(
                    "{} holds another study ({}); use another --out, or the same arguments to continue it",
                    dir.display(),
                    diff.join("; ")
                )));
            }
            let stored = SceneFile::load_unchecked(dir.join(BASE_FILE)).map_err(CliError::invalid)?;
            let changes = rundir::fixed_changes(&stored, &base);
            if !changes.is_empty() {
                let list: Vec<String> = changes.iter().take(8).map(|c| c.to_string()).collect();
                return Err(CliError::Refused(format!(
                    "{}: the scene `{}` differs from the one the study was made with ({}): its runs would mix two \
                     scenes; restore it or start a new study with another --out",
                    dir.display(),
                    spec.scene,
                    list.join(", ")
                )));
            }
            stored
        } else {
            base
        };
        let study = Study::assemble(dir, spec, base)?;
        study.check_scenes()?;
        std::fs::create_dir_all(dir.join(RUNS_DIR)).map_err(|e| io_failed("cannot create", dir, e))?;
        if !study_file.exists() {
            write_file_atomic(&dir.join(BASE_FILE), &study.base.to_toml_string().map_err(CliError::invalid)?)?;
            let text =
                toml::to_string(&study.spec).map_err(|e| CliError::Other(format!("cannot write the study: {e}")))?;
            write_file_atomic(
                &study_file,
                &format!(
                    "# dryfilm {} study (docs/studies.md); continue it with the same command\n{text}",
                    study.spec.kind.as_str()
                ),
            )?;
        }
        study.prepare_folders()?;
        Ok(study)
    }

    /// Opens the study in `dir` (for `--collect` and the array tasks).
    pub fn open(dir: &Path) -> CliResult<Study> {
        let study_file = dir.join(STUDY_FILE);
        if !study_file.exists() {
            return Err(CliError::Invalid(vec![format!(
                "{}: not a study folder (no {STUDY_FILE}); make one with `dryfilm sweep` or `dryfilm precision`",
                dir.display()
            )]));
        }
        let spec: StudySpec = read_toml(&study_file)?;
        if spec.format_version != STUDY_FORMAT_VERSION {
            return Err(CliError::Refused(format!(
                "{}: study format_version {} (this dryfilm reads {STUDY_FORMAT_VERSION})",
                study_file.display(),
                spec.format_version
            )));
        }
        let base = SceneFile::load_unchecked(dir.join(BASE_FILE)).map_err(CliError::invalid)?;
        Study::assemble(dir, spec, base)
    }

    fn assemble(dir: &Path, spec: StudySpec, base: SceneFile) -> CliResult<Study> {
        let text = base.to_toml_string().map_err(CliError::invalid)?;
        let table: toml::Table =
            toml::from_str(&text).map_err(|e| CliError::Other(format!("cannot re-read the scene: {e}")))?;
        let mut errors = Vec::new();
        let mut schema_keys = Vec::new();
        for v in &spec.vary {
            match crate::set::schema_paths(&table, &v.key) {
                Ok(p) => schema_keys.push(p),
                Err(e) => {
                    errors.push(format!("--vary {}", e.to_string().trim_start_matches("--set ")));
                    schema_keys.push(Vec::new());
                }
            }
        }
        if !errors.is_empty() {
            return Err(CliError::Invalid(errors));
        }
        let mut settings = Vec::new();
        let total: usize = spec.vary.iter().map(|v| v.values.len()).product();
        for index in 0..total {
            // odometer: the last key varies fastest
            let mut rest = index;
            let mut given = vec![String::new(); spec.vary.len()];
            for (k, v) in spec.vary.iter().enumerate().rev() {
                given[k] = v.values[rest % v.values.len()].clone();
                rest /= v.values.len();
            }
            let assignments = spec.vary.iter().zip(&given).map(|(v, g)| format!("{}={g}", v.key)).collect();
            let dir = setting_dir(index, &spec.vary, &given);
            settings.push(Setting { index, assignments, given, reference: false, dir });
        }
        if spec.kind == StudyKind::Precision {
            settings.push(Setting {
                index: settings.len(),
                assignments: spec.reference.clone(),
                given: vec![String::new(); spec.vary.len()],
                reference: true,
                dir: "reference".into(),
            });
        }
        let mut runs = Vec::new();
        for &seed in &spec.seeds {
            for s in &settings {
                let rel = Path::new(RUNS_DIR).join(&s.dir).join(format!("seed-{seed}"));
                runs.push(RunSpec { index: runs.len(), setting: s.index, seed, rel });
            }
        }
        Ok(Study { dir: dir.to_path_buf(), spec, base, settings, runs, schema_keys })
    }

    /// The folder of run `k`.
    #[must_use]
    pub fn run_dir(&self, k: usize) -> PathBuf {
        self.dir.join(&self.runs[k].rel)
    }

    /// The resolved scene of run `k` (not checked) with `threads` worker threads.
    pub fn scene_of(&self, k: usize, threads: usize) -> CliResult<SceneFile> {
        let run = &self.runs[k];
        let setting = &self.settings[run.setting];
        let mut s = apply_sets_unchecked(self.base.clone(), &setting.assignments)?;
        s.run.seed = run.seed;
        if self.spec.seed_placement {
            if let Some(r) = s.particles.random.as_mut() {
                r.seed = run.seed;
            }
        }
        s.run.threads = threads;
        s.output.directory = self.run_dir(k).display().to_string();
        Ok(s)
    }

    /// The value each varied key has in run `k`'s scene (the scene key's
    /// value in its unit, e.g. `0.005` for `integrator.dt=5ps`; strings
    /// without quotes).
    #[must_use]
    pub fn varied_values(&self, k: usize) -> Vec<String> {
        let Ok(scene) = self.scene_of(k, 1) else {
            return vec![String::new(); self.spec.vary.len()];
        };
        let keys = rundir::scene_keys(&scene);
        self.schema_keys
            .iter()
            .map(|paths| {
                paths.first().and_then(|p| keys.get(p)).map_or_else(String::new, |v| v.trim_matches('"').to_string())
            })
            .collect()
    }

    /// The column name of each varied key: its (first) scene key.
    #[must_use]
    pub fn varied_columns(&self) -> Vec<String> {
        self.schema_keys.iter().zip(&self.spec.vary).map(|(p, v)| p.first().cloned().unwrap_or(v.key.clone())).collect()
    }

    /// Checks every run's scene (all errors at once, each prefixed with its setting).
    fn check_scenes(&self) -> CliResult<()> {
        let mut errors: Vec<String> = Vec::new();
        // The seeds change nothing the checks look at: check one run per setting.
        for s in &self.settings {
            let Some(k) = self.runs.iter().position(|r| r.setting == s.index) else { continue };
            let what = if s.reference { "reference".to_string() } else { s.assignments.join(" ") };
            match self.scene_of(k, 1) {
                Err(e) => errors.extend(e.lines().into_iter().map(|l| format!("{what}: {l}"))),
                Ok(scene) => {
                    for i in scene.check().errors {
                        let line = format!("{what}: {}", i.message);
                        if !errors.contains(&line) {
                            errors.push(line);
                        }
                    }
                }
            }
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(CliError::Invalid(errors))
        }
    }

    /// Creates each run folder with its resolved `scene.toml` (a folder that
    /// holds a run already is left as it is, after checking that its run is
    /// of this scene).
    fn prepare_folders(&self) -> CliResult<()> {
        for k in 0..self.runs.len() {
            let scene = self.scene_of(k, 1)?;
            let rd = RunDir::new(self.run_dir(k));
            match rd.state()? {
                RunState::Empty => {
                    std::fs::create_dir_all(rd.path()).map_err(|e| io_failed("cannot create", rd.path(), e))?;
                    scene.save(rd.file(rundir::SCENE)).map_err(|e| CliError::Failed(crate::message(&e)))?;
                }
                _ => {
                    rd.plan(&scene, false)?;
                }
            }
        }
        Ok(())
    }
}

/// How [`run_one`] and [`run_local`] run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExecOptions {
    /// Runs at once ([`run_local`]).
    pub jobs: usize,
    /// Worker threads of each run (`run.threads`; 0 = all cores).
    pub threads: usize,
    /// Run again the runs that failed before (else they are skipped and reported).
    pub retry_failed: bool,
    /// No progress lines.
    pub quiet: bool,
}

impl Default for ExecOptions {
    fn default() -> Self {
        Self { jobs: 1, threads: 1, retry_failed: false, quiet: false }
    }
}

/// What [`run_one`] did.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// Ran to its end now; `from` is the step it started at (0 or a checkpoint's).
    Ran {
        /// The step it started from.
        from: u64,
        /// Its final summary.
        summary: Box<runner::RunSummaryJson>,
    },
    /// Finished before: nothing run.
    AlreadyFinished,
    /// Failed before (and not retried): nothing run.
    FailedBefore(String),
    /// Another process holds the run's lock: nothing run.
    Locked,
    /// Failed now (refused scene, unstable, I/O…), with the message.
    Failed(String),
    /// Stopped by SIGINT/SIGTERM after a checkpoint.
    Interrupted,
}

/// The failure recorded in `rd` by an earlier attempt: `summary.json` with
/// status `failed`, or [`ERROR_FILE`].
#[must_use]
pub fn recorded_failure(rd: &RunDir) -> Option<String> {
    if let Ok(text) = std::fs::read_to_string(rd.file(ERROR_FILE)) {
        return Some(text.trim().to_string());
    }
    let text = std::fs::read_to_string(rd.file(rundir::SUMMARY)).ok()?;
    let s: runner::RunSummaryJson = serde_json::from_str(&text).ok()?;
    (s.status == Status::Failed).then(|| s.error.unwrap_or_else(|| "failed".into()))
}

/// An exclusive lock on a run folder (released when dropped or when the process ends).
struct FolderLock {
    _file: std::fs::File,
}

fn lock(rd: &RunDir) -> std::io::Result<Option<FolderLock>> {
    let file = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(rd.file(LOCK_FILE))?;
    match rustix::fs::flock(&file, rustix::fs::FlockOperation::NonBlockingLockExclusive) {
        Ok(()) => Ok(Some(FolderLock { _file: file })),
        Err(rustix::io::Errno::WOULDBLOCK) => Ok(None),
        Err(e) => Err(e.into()),
    }
}

/// Runs run `k` of `study` in its folder: skipped when finished (or failed
/// before, unless `opts.retry_failed`, or locked by another process), else
/// started or resumed from its checkpoint ([`RunDir::plan`],
/// [`runner::execute`]). A failure is recorded in the folder
/// (`summary.json`, or [`ERROR_FILE`] when it came before the run wrote
/// one). Errors only when the folder cannot be used at all.
pub fn run_one(study: &Study, k: usize, opts: &ExecOptions) -> CliResult<Outcome> {
    let scene = study.scene_of(k, opts.threads)?;
    let rd = RunDir::new(study.run_dir(k));
    std::fs::create_dir_all(rd.path()).map_err(|e| io_failed("cannot create", rd.path(), e))?;
    let Some(_lock) = lock(&rd).map_err(|e| io_failed("cannot lock", &rd.file(LOCK_FILE), e))? else {
        return Ok(Outcome::Locked);
    };
    let plan = rd.plan(&scene, false)?;
    if let Plan::Finished { .. } = plan {
        return Ok(Outcome::AlreadyFinished);
    }
    if let Some(msg) = recorded_failure(&rd) {
        if !opts.retry_failed {
            return Ok(Outcome::FailedBefore(msg));
        }
    }
    let _ = std::fs::remove_file(rd.file(ERROR_FILE));
    let from = match plan {
        Plan::Resume { from } => from,
        _ => 0,
    };
    match runner::execute(&scene, &rd, plan, ProgressMode::Quiet) {
        Ok(summary) => Ok(Outcome::Ran { from, summary: Box::new(summary) }),
        Err(CliError::Interrupted { .. }) => Ok(Outcome::Interrupted),
        Err(e) => {
            let msg = e.lines().join("; ");
            if recorded_failure(&rd).is_none() {
                // Failed before the run wrote a summary (a refused scene, an unwritable folder).
                let _ = write_file_atomic(&rd.file(ERROR_FILE), &format!("{msg}\n"));
            }
            Ok(Outcome::Failed(msg))
        }
    }
}

/// What [`run_local`] did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Tally {
    /// Runs that ran to their end now.
    pub ran: usize,
    /// Of those, the ones resumed from a checkpoint.
    pub resumed: usize,
    /// Runs skipped as finished before.
    pub skipped: usize,
    /// Runs that failed (now or before), with their folder and message.
    pub failed: Vec<(PathBuf, String)>,
    /// Runs held by another process.
    pub locked: usize,
    /// Runs interrupted by a signal.
    pub interrupted: usize,
    /// Runs not started (after a signal).
    pub not_started: usize,
}

/// Runs every run of `study` on this machine, `opts.jobs` at once (each
/// with `opts.threads` threads), with a progress line per run on stderr
/// (unless `opts.quiet`). SIGINT/SIGTERM: the running runs write a
/// checkpoint and stop, no new one starts, and the result says so
/// ([`CliError::Interrupted`]); the same command continues.
pub fn run_local(study: &Study, opts: &ExecOptions) -> CliResult<Tally> {
    if let Err(e) = signals::install() {
        eprintln!(
            "warning: cannot catch SIGINT/SIGTERM ({e}): an interruption keeps only the last periodic checkpoints"
        );
    }
    let n = study.runs.len();
    let jobs = opts.jobs.clamp(1, n.max(1));
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let running = AtomicUsize::new(0);
    let tally = Mutex::new(Tally::default());
    let first_error: Mutex<Option<CliError>> = Mutex::new(None);
    let start = Instant::now();
    let ran_wall = Mutex::new(Vec::<f64>::new());
    let say = |line: String| {
        if !opts.quiet {
            eprintln!("{line}");
        }
    };
    if !opts.quiet {
        eprintln!(
            "{} study in {}: {} runs ({} settings x {} seeds), {jobs} at once, {} thread(s) each",
            study.spec.kind.as_str(),
            study.dir.display(),
            n,
            study.settings.len(),
            study.spec.seeds.len(),
            opts.threads
        );
    }
    let work = || loop {
        if signals::received().is_some() || first_error.lock().map_or(true, |e| e.is_some()) {
            break;
        }
        let k = next.fetch_add(1, Ordering::SeqCst);
        if k >= n {
            break;
        }
        running.fetch_add(1, Ordering::SeqCst);
        let t0 = Instant::now();
        let rel = study.runs[k].rel.display().to_string();
        let outcome = run_one(study, k, opts);
        running.fetch_sub(1, Ordering::SeqCst);
        let d = done.fetch_add(1, Ordering::SeqCst) + 1;
        let secs = t0.elapsed().as_secs_f64();
        let Ok(mut t) = tally.lock() else { break };
        let line = match outcome {
            Ok(Outcome::Ran { from, summary }) => {
                t.ran += 1;
                if from > 0 {
                    t.resumed += 1;
                }
                if let Ok(mut w) = ran_wall.lock() {
                    w.push(secs);
                }
                let resumed = if from > 0 { format!(" (resumed from step {from})") } else { String::new() };
                format!("finished {rel}{resumed}: {} steps in {secs:.1} s", summary.steps)
            }
            Ok(Outcome::AlreadyFinished) => {
                t.skipped += 1;
                format!("skipped {rel}: finished before")
            }
            Ok(Outcome::FailedBefore(m)) => {
                t.failed.push((study.run_dir(k), m.clone()));
                format!("skipped {rel}: failed before ({m}); --retry-failed runs it again")
            }
            Ok(Outcome::Locked) => {
                t.locked += 1;
                format!("skipped {rel}: another process is running it")
            }
            Ok(Outcome::Failed(m)) => {
                t.failed.push((study.run_dir(k), m.clone()));
                format!("FAILED {rel}: {m}")
            }
            Ok(Outcome::Interrupted) => {
                t.interrupted += 1;
                format!("interrupted {rel} (checkpoint written)")
            }
            Err(e) => {
                let line = format!("error {rel}: {}", e.lines().join("; "));
                if let Ok(mut f) = first_error.lock() {
                    f.get_or_insert(e);
                }
                line
            }
        };
        drop(t);
        let left = n - d;
        let eta = ran_wall
            .lock()
            .ok()
            .filter(|w| !w.is_empty() && left > 0)
            .map(|w| {
                let mean = w.iter().sum::<f64>() / w.len() as f64;
                format!(", ETA {:.0} s", mean * left as f64 / jobs as f64)
            })
            .unwrap_or_default();
        say(format!(
            "[{d}/{n}] {line} ({} running, {left} left, {:.0} s elapsed{eta})",
            running.load(Ordering::SeqCst),
            start.elapsed().as_secs_f64()
        ));
    };
    let alive = AtomicUsize::new(jobs);
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                work();
                alive.fetch_sub(1, Ordering::SeqCst);
            });
        }
        // A heartbeat while long runs go on.
        scope.spawn(|| {
            let mut last = Instant::now();
            while alive.load(Ordering::SeqCst) > 0 {
                std::thread::sleep(Duration::from_millis(100));
                if last.elapsed() >= Duration::from_secs(30) {
                    last = Instant::now();
                    say(format!(
                        "... {} of {n} runs done, {} running, {:.0} s elapsed",
                        done.load(Ordering::SeqCst),
                        running.load(Ordering::SeqCst),
                        start.elapsed().as_secs_f64()
                    ));
                }
            }
        });
    });
    if let Some(e) = first_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let mut t = tally.into_inner().map_err(|_| CliError::Other("study tally lock poisoned".into()))?;
    t.not_started = n.saturating_sub(done.load(Ordering::SeqCst));
    if let Some(sig) = signals::received() {
        return Err(CliError::Interrupted {
            signal: sig,
            message: format!(
                "{} study interrupted by {}: {} runs finished now, {} interrupted with a checkpoint, {} not started; \
                 the same command continues it",
                study.spec.kind.as_str(),
                signals::name(sig),
                t.ran,
                t.interrupted,
                t.not_started
            ),
        });
    }
    Ok(t)
}
