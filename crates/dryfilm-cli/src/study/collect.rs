//! Reading a study's run folders: each run's state and, for the finished
//! ones, the final per-layer metrics, the cost and the layer-1 IOF(h/d)
//! curve. `dryfilm sweep --collect` and `dryfilm precision --collect`
//! start here, and so does the end of a local study.

use super::{recorded_failure, Study};
use crate::run::RunSummaryJson;
use crate::rundir::{self, RunDir, RunState, Status};
use crate::{CliError, CliResult};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A run's state as the collection sees it.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStatus {
    /// Finished: its metrics are in the tables.
    Finished,
    /// Failed (refused scene, unstable, I/O…): the message.
    Failed(String),
    /// Started and checkpointed, not finished (running, interrupted, preempted): the checkpoint's step.
    Unfinished(u64),
    /// Prepared (its `scene.toml`) but never reached a checkpoint, or no folder at all.
    Missing,
}

impl RunStatus {
    /// The word in the tables.
    #[must_use]
    pub fn as_str(&self) -> &'static str {
        match self {
            RunStatus::Finished => "finished",
            RunStatus::Failed(_) => "failed",
            RunStatus::Unfinished(_) => "unfinished",
            RunStatus::Missing => "missing",
        }
    }
}

/// A final scalar of a run that the study tables and pictures show.
#[derive(Clone, Copy)]
pub struct Observable {
    /// Its column name in `precision.csv` (snake case).
    pub key: &'static str,
    /// Its panel title in the sweep's pictures.
    pub title: &'static str,
    /// What it is, for axis labels, with its unit where it has one.
    pub quantity: &'static str,
    /// Whether a precision study reports its error (false: it follows from another one).
    pub in_precision: bool,
    /// Its value of a run.
    pub value: fn(&Metrics) -> f64,
}

/// The final scalars of a run, in table order: one list for `dryfilm
/// sweep` (every entry) and `dryfilm precision` (those `in_precision`).
pub const OBSERVABLES: [Observable; 9] = [
    Observable {
        key: "fraction_on_substrate",
        title: "On the substrate",
        quantity: "fraction on the substrate [-]",
        in_precision: true,
        value: |m| m.fraction_on_substrate,
    },
    Observable {
        key: "fraction_above_layer1",
        title: "Above layer 1",
        quantity: "fraction above layer 1 [-]",
        in_precision: false,
        value: |m| m.fraction_above_layer1(),
    },
    Observable {
        key: "count_layer1",
        title: "Layer 1 count",
        quantity: "spheres in layer 1 [-]",
        in_precision: true,
        value: |m| m.layer(1).map_or(0.0, |l| l.count as f64),
    },
    Observable {
        key: "count_layer2",
        title: "Layer 2 count",
        quantity: "spheres in layer 2 [-]",
        in_precision: true,
        value: |m| m.layer(2).map_or(0.0, |l| l.count as f64),
    },
    Observable {
        key: "iof_layer1",
        title: "Layer 1 IOF",
        quantity: "IOF of layer 1 [-]",
        in_precision: true,
        value: |m| m.layer(1).map_or(f64::NAN, |l| l.iof),
    },
    Observable {
        key: "iof_layer2",
        title: "Layer 2 IOF",
        quantity: "IOF of layer 2 [-]",
        in_precision: true,
        value: |m| m.layer(2).map_or(f64::NAN, |l| l.iof),
    },
    Observable {
        key: "psi6_mean_layer1",
        title: "Layer 1 hexatic order",
        quantity: "⟨|ψ₆|⟩ of layer 1 [-]",
        in_precision: true,
        value: |m| m.layer(1).map_or(f64::NAN, |l| l.psi6_mean),
    },
    Observable {
        key: "psi6_mean_layer2",
        title: "Layer 2 hexatic order",
        quantity: "⟨|ψ₆|⟩ of layer 2 [-]",
        in_precision: true,
        value: |m| m.layer(2).map_or(f64::NAN, |l| l.psi6_mean),
    },
    Observable {
        key: "h_rise_layer1",
        title: "Deposition rise",
        quantity: "h/d where layer-1 IOF reaches half its final value [-]",
        in_precision: true,
        value: |m| m.h_rise,
    },
];

/// The final metrics of a finished run.
#[derive(Debug, Clone, PartialEq)]
pub struct Metrics {
    /// Spheres.
    pub n_total: usize,
    /// Steps taken (= force evaluations: one per step for every integrator).
    pub steps: u64,
    /// Stepping wall time of the whole run (all invocations) \[s\].
    pub wall_time_s: f64,
    /// Radial pair evaluations of the whole run.
    pub pair_evaluations: u64,
    /// Threads of its last invocation.
    pub threads: usize,
    /// Fraction of spheres in layer 1 \[-\].
    pub fraction_on_substrate: f64,
    /// Spheres in no layer.
    pub suspended: usize,
    /// Per layer (layer 1 first): count, IOF, ⟨|ψ6|⟩, |⟨ψ6⟩| (NaN where undefined).
    pub layers: Vec<LayerMetrics>,
    /// h/d of the deposition rise: where the smoothed layer-1 IOF first reaches half its final value (NaN: none).
    pub h_rise: f64,
    /// The smoothed layer-1 IOF against h/d (drying order: h/d falling), where defined.
    pub iof_curve: Vec<(f64, f64)>,
}

/// One layer's final metrics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LayerMetrics {
    /// Spheres.
    pub count: usize,
    /// IOF \[-\].
    pub iof: f64,
    /// ⟨|ψ6|⟩ \[-\].
    pub psi6_mean: f64,
    /// |⟨ψ6⟩| \[-\].
    pub psi6: f64,
}

impl Metrics {
    /// Particle-steps per second of stepping wall time over the whole run \[1/s\].
    #[must_use]
    pub fn particle_steps_per_s(&self) -> f64 {
        if self.wall_time_s > 0.0 {
            self.n_total as f64 * self.steps as f64 / self.wall_time_s
        } else {
            f64::NAN
        }
    }
    /// Fraction of spheres above layer 1 (upper layers and suspended) \[-\].
    #[must_use]
    pub fn fraction_above_layer1(&self) -> f64 {
        1.0 - self.fraction_on_substrate
    }
    /// Layer `k` (1-based), when it exists.
    #[must_use]
    pub fn layer(&self, k: usize) -> Option<&LayerMetrics> {
        self.layers.get(k.wrapping_sub(1))
    }
}

/// One run of the study, as found.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// Run index.
    pub run: usize,
    /// Setting index.
    pub setting: usize,
    /// Seed.
    pub seed: u64,
    /// The varied keys' values (scene units).
    pub values: Vec<String>,
    /// Its folder.
    pub dir: PathBuf,
    /// State.
    pub status: RunStatus,
    /// Metrics, when finished.
    pub metrics: Option<Metrics>,
}

/// The half-width of the running median of the IOF curve (21 samples, as
/// `scripts/reproduce.py`).
pub const MEDIAN_HALF: usize = 10;

/// Running median of `xs` over windows of `2 half + 1` samples (shorter at the ends).
#[must_use]
pub fn median_smooth(xs: &[f64], half: usize) -> Vec<f64> {
    (0..xs.len())
        .map(|k| {
            let mut w: Vec<f64> = xs[k.saturating_sub(half)..(k + half + 1).min(xs.len())].to_vec();
            w.sort_by(f64::total_cmp);
            w[w.len() / 2]
        })
        .collect()
}

/// The layer-1 IOF curve of a time series as `scripts/reproduce.py` reads it:
/// rows (in drying order) where layer 1 holds at least half of its final
/// count `final_count` and the IOF is defined, smoothed by a running median
/// of 21 samples. Returns (h/d, smoothed IOF) pairs.
#[must_use]
pub fn layer1_curve(ts: &dryfilm::io::TimeSeries, final_count: usize) -> Vec<(f64, f64)> {
    let (Some(h), Some(n), Some(iof)) = (ts.index("h_over_d"), ts.index("n_layer1"), ts.index("iof_layer1")) else {
        return Vec::new();
    };
    let (mut hd, mut v) = (Vec::new(), Vec::new());
    for r in &ts.rows {
        if r[n] >= 0.5 * final_count as f64 && r[iof].is_finite() && r[h].is_finite() {
            hd.push(r[h]);
            v.push(r[iof]);
        }
    }
    hd.into_iter().zip(median_smooth(&v, MEDIAN_HALF)).collect()
}

/// The deposition rise of a smoothed curve ([`layer1_curve`]): the largest
/// h/d (the earliest time) at which it reaches half of its final value
/// (`h50` of `scripts/reproduce.py`); NaN for an empty curve or a final
/// value ≤ 0.
#[must_use]
pub fn rise(curve: &[(f64, f64)], fraction: f64) -> f64 {
    let Some(&(_, last)) = curve.last() else { return f64::NAN };
    if last <= 0.0 {
        return f64::NAN;
    }
    curve.iter().find(|p| p.1 >= fraction * last).map_or(f64::NAN, |p| p.0)
}

fn metrics(rd: &RunDir, s: &RunSummaryJson) -> Metrics {
    let nan = |x: Option<f64>| x.unwrap_or(f64::NAN);
    let layers: Vec<LayerMetrics> = s
        .layers
        .iter()
        .map(|l| LayerMetrics { count: l.count, iof: nan(l.iof), psi6_mean: nan(l.psi6_mean), psi6: nan(l.psi6) })
        .collect();
    let final1 = layers.first().map_or(0, |l| l.count);
    let curve =
        dryfilm::io::read_csv(rd.file(rundir::TIMESERIES)).map(|ts| layer1_curve(&ts, final1)).unwrap_or_default();
    // A summary written before the totals existed (or of one invocation only): its own wall time.
    let wall = if s.wall_time_total_s > 0.0 { s.wall_time_total_s } else { s.wall_time_s };
    Metrics {
        n_total: s.n_total,
        steps: s.steps,
        wall_time_s: wall,
        pair_evaluations: s.pair_evaluations,
        threads: s.threads,
        fraction_on_substrate: nan(s.fraction_on_substrate),
        suspended: s.suspended,
        h_rise: rise(&curve, 0.5),
        iof_curve: curve,
        layers,
    }
}

fn read_summary(rd: &RunDir) -> Option<RunSummaryJson> {
    let text = std::fs::read_to_string(rd.file(rundir::SUMMARY)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Reads every run folder of `study`.
#[must_use]
pub fn collect(study: &Study) -> Vec<RunRecord> {
    (0..study.runs.len())
        .map(|k| {
            let run = &study.runs[k];
            let rd = RunDir::new(study.run_dir(k));
            let (status, metrics) = match rd.state() {
                Err(e) => (RunStatus::Failed(e.lines().join("; ")), None),
                Ok(RunState::Empty) => (RunStatus::Missing, None),
                Ok(RunState::Finished { .. }) => match read_summary(&rd) {
                    Some(s) if s.status == Status::Finished => {
                        let m = metrics(&rd, &s);
                        (RunStatus::Finished, Some(m))
                    }
                    _ => (RunStatus::Failed(format!("{}: unreadable", rd.file(rundir::SUMMARY).display())), None),
                },
                Ok(RunState::Unfinished { step, .. }) => match recorded_failure(&rd) {
                    Some(m) => (RunStatus::Failed(m), None),
                    None => (RunStatus::Unfinished(step), None),
                },
                Ok(RunState::Started { .. }) => match recorded_failure(&rd) {
                    Some(m) => (RunStatus::Failed(m), None),
                    None => (RunStatus::Missing, None),
                },
            };
            RunRecord {
                run: k,
                setting: run.setting,
                seed: run.seed,
                values: study.varied_values(k),
                dir: rd.path().to_path_buf(),
                status,
                metrics,
            }
        })
        .collect()
}

/// How many runs are in each state, and the lines that report the others.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Completeness {
    /// Finished runs.
    pub finished: usize,
    /// Failed runs: folder and message.
    pub failed: Vec<(PathBuf, String)>,
    /// Runs never run (or not reached a checkpoint).
    pub missing: Vec<PathBuf>,
    /// Checkpointed, not finished: folder and step.
    pub unfinished: Vec<(PathBuf, u64)>,
}

impl Completeness {
    /// Of `records`.
    #[must_use]
    pub fn of(records: &[RunRecord]) -> Self {
        let mut c = Self::default();
        for r in records {
            match &r.status {
                RunStatus::Finished => c.finished += 1,
                RunStatus::Failed(m) => c.failed.push((r.dir.clone(), m.clone())),
                RunStatus::Missing => c.missing.push(r.dir.clone()),
                RunStatus::Unfinished(s) => c.unfinished.push((r.dir.clone(), *s)),
            }
        }
        c
    }
    /// True when every run finished.
    #[must_use]
    pub fn complete(&self) -> bool {
        self.failed.is_empty() && self.missing.is_empty() && self.unfinished.is_empty()
    }
    /// A report: one line of counts, then one line per run that is not finished.
    #[must_use]
    pub fn report(&self, study_dir: &Path) -> String {
        let rel = |p: &Path| p.strip_prefix(study_dir).unwrap_or(p).display().to_string();
        let total = self.finished + self.failed.len() + self.missing.len() + self.unfinished.len();
        let mut s = format!(
            "{} of {total} runs finished, {} failed, {} missing, {} unfinished\n",
            self.finished,
            self.failed.len(),
            self.missing.len(),
            self.unfinished.len()
        );
        for (d, m) in &self.failed {
            let _ = writeln!(s, "  failed   {}: {m}", rel(d));
        }
        for d in &self.missing {
            let _ = writeln!(s, "  missing  {} (not run yet, or stopped before its first checkpoint)", rel(d));
        }
        for (d, step) in &self.unfinished {
            let _ = writeln!(
                s,
                "  unfinished {} (checkpoint at step {step}; running, or interrupted: run the study again)",
                rel(d)
            );
        }
        s
    }
}

/// A CSV cell: the text, quoted when it holds a comma, a quote or a line break.
#[must_use]
pub fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number for a CSV cell (shortest round-trip form; empty for NaN).
#[must_use]
pub fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

/// Writes `text` to `path` atomically.
pub fn write_table(path: &Path, text: &str) -> CliResult<()> {
    dryfilm::io::write_atomic(path, text.as_bytes()).map_err(|e| CliError::Failed(crate::message(&e)))
}

/// The per-run table (`sweep.csv`; `runs.csv` of a precision study): one
/// row per run with the varied keys (scene units), the seed, the status,
/// the cost and the final per-layer metrics of `layers` layers.
#[must_use]
pub fn runs_table(study: &Study, records: &[RunRecord], layers: usize) -> String {
    let mut header: Vec<String> = vec!["run".into(), "setting".into()];
    header.extend(study.varied_columns());
    if study.spec.kind == super::StudyKind::Precision {
        header.push("reference".into());
    }
    for h in [
        "seed",
        "status",
        "steps",
        "n_total",
        "wall_time_s",
        "particle_steps_per_s",
        "force_evaluations",
        "pair_evaluations",
        "threads",
        "fraction_on_substrate",
        "fraction_above_layer1",
        "suspended",
        "n_layers",
    ] {
        header.push(h.into());
    }
    for k in 1..=layers {
        for h in ["count", "iof", "psi6_mean", "psi6"] {
            header.push(format!("{h}_layer{k}"));
        }
    }
    header.extend(["h_rise_layer1".into(), "dir".into(), "error".into()]);
    let mut out = header.iter().map(|h| cell(h)).collect::<Vec<_>>().join(",");
    out.push('\n');
    for r in records {
        let mut row: Vec<String> = vec![r.run.to_string(), r.setting.to_string()];
        row.extend(r.values.iter().map(|v| cell(v)));
        if study.spec.kind == super::StudyKind::Precision {
            row.push(study.settings[r.setting].reference.to_string());
        }
        row.push(r.seed.to_string());
        row.push(r.status.as_str().into());
        match &r.metrics {
            Some(m) => {
                row.extend([
                    m.steps.to_string(),
                    m.n_total.to_string(),
                    num(m.wall_time_s),
                    num(m.particle_steps_per_s()),
                    m.steps.to_string(),
                    m.pair_evaluations.to_string(),
                    m.threads.to_string(),
                    num(m.fraction_on_substrate),
                    num(m.fraction_above_layer1()),
                    m.suspended.to_string(),
                    m.layers.len().to_string(),
                ]);
                for k in 1..=layers {
                    match m.layer(k) {
                        Some(l) => row.extend([l.count.to_string(), num(l.iof), num(l.psi6_mean), num(l.psi6)]),
                        None => row.extend(["0".into(), String::new(), String::new(), String::new()]),
                    }
                }
                row.push(num(m.h_rise));
            }
            None => row.extend(std::iter::repeat_n(String::new(), 11 + 4 * layers + 1)),
        }
        let rel = r.dir.strip_prefix(&study.dir).unwrap_or(&r.dir).display().to_string();
        row.push(cell(&rel));
        row.push(match &r.status {
            RunStatus::Failed(m) => cell(m),
            _ => String::new(),
        });
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// The number of layers with columns: the most any finished run has, at
/// least 2, at most 5.
#[must_use]
pub fn table_layers(records: &[RunRecord]) -> usize {
    records.iter().filter_map(|r| r.metrics.as_ref()).map(|m| m.layers.len()).max().unwrap_or(0).clamp(2, 5)
}
