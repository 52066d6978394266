//! `dryfilm check`: everything that can be known about a scene without
//! running it — every error and warning of the scene file, of the placed
//! particles and of the time-step advisor, and estimates of memory, run
//! time and output size. `dryfilm run` does the same check first.

use crate::rundir::{Plan, RunDir};
use dryfilm::core::PairForce;
use dryfilm::integrate::advisor::{advise_dyn, DtPolicy, TimeStepReport};
use dryfilm::io::scene::{Diagnostics, Issue};
use dryfilm::io::{xyz::format_frame, CheckpointFile, SceneFile, XyzOptions};
use dryfilm::scenes::{self, FilmCheckpoint, FilmPair, FilmSim};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Memory a run needs per sphere \[bytes\]: the largest measured peak RSS
/// per sphere, rounded up: `dryfilm run` on the paper bilayer in boxes of
/// 1.35 to 5.4 µm (1683 to 26 928 spheres) took 0.9–1.6 kB per sphere above
/// a 12 MB base, and the late monolayer film of the scaling harness 1 724 B
/// at 10⁵ spheres and 1 682 B at 10⁶ (docs/performance.md, "Scaling from
/// 841 to 10⁶ spheres").
pub const BYTES_PER_SPHERE: f64 = 1750.0;
/// The process's memory besides the spheres \[bytes\].
pub const BASE_BYTES: f64 = 16.0 * 1048576.0;
/// Size of a snapshot picture \[bytes\] (PNG of a 480-pixel-wide panel; typical).
pub const PICTURE_BYTES: f64 = 150e3;
/// Longest placement `check` does itself \[s\] (estimated by
/// [`placement_seconds`]); a longer one is left to `run`.
pub const MAX_CHECK_PLACEMENT_S: f64 = 10.0;

/// Wall time of one hard-sphere Monte Carlo move of the placement \[s\]
/// among `n` spheres: `(n, seconds)` measured with `cargo run --release -p
/// dryfilm --example placement -- WIDTH_UM 500` (the paper monolayer's
/// recipe, 500 sweeps; 2-vCPU AMD EPYC; docs/performance.md, "The
/// placement"). A move costs more in a larger film, whose cells no longer
/// fit in the cache.
const MOVE_SECONDS: [(f64, f64); 4] = [(841.0, 0.27e-6), (9978.0, 0.36e-6), (99_716.0, 1.70e-6), (997_779.0, 2.58e-6)];

/// Estimated wall time \[s\] of a placement of `n` spheres with `moves`
/// Monte Carlo moves: `moves` times the measured cost of one move at `n`
/// (interpolated in log n between the measured sizes, held beyond them).
#[must_use]
pub fn placement_seconds(n: usize, moves: f64) -> f64 {
    let x = (n.max(1) as f64).ln();
    let per_move = match MOVE_SECONDS.iter().position(|&(m, _)| x <= m.ln()) {
        Some(0) => MOVE_SECONDS[0].1,
        Some(k) => {
            let ((n0, t0), (n1, t1)) = (MOVE_SECONDS[k - 1], MOVE_SECONDS[k]);
            t0 + (t1 - t0) * (x - n0.ln()) / (n1.ln() - n0.ln())
        }
        None => MOVE_SECONDS[MOVE_SECONDS.len() - 1].1,
    };
    moves * per_move
}
/// Wall time spent measuring steps for the run-time estimate \[s\] (at most).
pub const PROBE_SECONDS: f64 = 0.3;

/// How [`check`] works.
#[derive(Debug, Clone, Default)]
pub struct CheckOptions {
    /// Time a few steps for the run-time estimate (else estimate from a
    /// typical rate).
    pub probe: bool,
    /// The output folder, to report what `run` would do with it.
    pub dir: Option<PathBuf>,
}

/// Estimates for a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimates {
    /// Spheres.
    pub spheres: usize,
    /// Steps to the end (an upper bound when the run stops at an h/d).
    pub steps: Option<f64>,
    /// Wall time per step \[s\], measured on the initial state (`None`: not measured).
    pub seconds_per_step: Option<f64>,
    /// Estimated wall time of the run \[s\].
    pub run_time_s: Option<f64>,
    /// Peak memory \[bytes\].
    pub memory_bytes: f64,
    /// `trajectory.xyz` and `trajectory.gsd` \[bytes\].
    pub trajectory_bytes: f64,
    /// `timeseries.csv` \[bytes\].
    pub timeseries_bytes: f64,
    /// `checkpoint.bin` \[bytes\] (measured on the initial state).
    pub checkpoint_bytes: f64,
    /// `plots/` \[bytes\].
    pub pictures_bytes: f64,
}

impl Estimates {
    /// Everything written \[bytes\].
    #[must_use]
    pub fn output_bytes(&self) -> f64 {
        self.trajectory_bytes + self.timeseries_bytes + self.checkpoint_bytes + self.pictures_bytes
    }
}

/// What [`check`] found.
pub struct CheckReport {
    /// The resolved scene.
    pub scene: SceneFile,
    /// Every error and warning.
    pub diagnostics: Diagnostics,
    /// The time-step advisor's report, as text.
    pub advisor: Option<String>,
    /// Estimates (when the scene builds).
    pub estimates: Option<Estimates>,
    /// What `dryfilm run` would do with the output folder.
    pub folder: Option<String>,
    /// The built simulation at step 0 (when the scene builds and no step was probed).
    pub sim: Option<FilmSim>,
}

fn lib_issue(field: &str, e: &dryfilm::Error) -> Issue {
    Issue::error(field, crate::message(e))
}

/// Typical particle-steps per second on one core (docs/performance.md:
/// 1.4e6 for the paper monolayer with lateral reuse) for the estimate
/// without a probe.
const TYPICAL_RATE: f64 = 1.4e6;

/// The advisor report `r` on the step `dt` \[s\] of the scene key `key`
/// (its value `key.1` in the key's unit): the warnings after the first
/// `skip`, prefixed by `prefix`, and a refusal as an error of that key.
fn push_dt_check(d: &mut Diagnostics, r: &TimeStepReport, dt: f64, key: (&str, f64), prefix: &str, skip: usize) {
    let (field, value) = key;
    match r.check(dt, DtPolicy::Error) {
        Ok(w) => {
            for m in w.into_iter().skip(skip) {
                d.push(Issue::warning(field, format!("{prefix}{m}")));
            }
        }
        Err(e) => d.push(Issue::error(field, format!("invalid parameter `{field}` = {value}: {e}"))),
    }
}

/// Checks `scene`: its fields ([`SceneFile::check`]); when they are valid,
/// the placement, the placed particles ([`dryfilm::validate::check_particles`]),
/// the time-step advisor (a dt beyond a stability limit is an error) and
/// the build; then estimates. Never runs the scene (with `probe`, times at
/// most a few steps of a copy).
#[must_use]
pub fn check(scene: &SceneFile, opts: &CheckOptions) -> CheckReport {
    let mut d = scene.check();
    let mut report = CheckReport {
        scene: scene.clone(),
        diagnostics: Diagnostics::default(),
        advisor: None,
        estimates: None,
        folder: None,
        sim: None,
    };
    if let Some(dir) = &opts.dir {
        let (text, refused) = folder_state(dir, scene);
        if refused {
            d.push(Issue::warning("output.directory", format!("`run` would refuse the output folder: {text}")));
        }
        report.folder = Some(text);
    }
    if !d.is_ok() {
        report.diagnostics = d;
        return report;
    }
    // The advisor (independent of the placement).
    match (scenes::advisor_input(scene), scenes::integrator(scene)) {
        (Ok(input), Ok(integ)) => match advise_dyn(&input, &integ) {
            Ok(r) => {
                report.advisor = Some(r.to_string());
                push_dt_check(&mut d, &r, scene.dt(), ("integrator.dt_ns", scene.integrator.dt_ns), "", 0);
            }
            Err(e) => d.push(lib_issue("integrator", &e)),
        },
        (Err(e), _) | (_, Err(e)) => d.push(lib_issue("integrator", &e)),
    }
    // The early step of a phase schedule, against the early phase's limits.
    if let (Some((dt, _)), Ok(input), Ok(integ)) =
        (scene.early_dt(), scenes::early_advisor_input(scene), scenes::integrator(scene))
    {
        match advise_dyn(&input, &integ) {
            Ok(r) => {
                if let Some(text) = &mut report.advisor {
                    let what = if !scenes::early_phase_reaches_deposit(scene) {
                        "isolated contacts, network factor 1".to_string()
                    } else {
                        format!(
                            "the switch lies below {} x the deposit's height ({:.2} d): checked as the late step, \
                             network factor {}",
                            scenes::EARLY_DEPOSIT_MARGIN,
                            scenes::deposit_height_over_d(scene),
                            input.network_factor
                        )
                    };
                    text.push_str(&format!(
                        "\nearly step, while h/d > {} ({what}):\n{r}",
                        scene.integrator.early_above_h_over_d.unwrap_or(f64::NAN)
                    ));
                }
                // the report's notes were given with the scene's step above
                let value = scene.integrator.early_dt_ns.unwrap_or(f64::NAN);
                push_dt_check(&mut d, &r, dt, ("integrator.early_dt_ns", value), "early step: ", r.notes.len());
            }
            Err(e) => d.push(lib_issue("integrator", &e)),
        }
    }
    // The particles (unless the placement alone would take long: then `run` does it).
    if let Some(r) = &scene.particles.random {
        let moves = r.count as f64 * (r.sweeps as f64 + 1.0);
        let seconds = placement_seconds(r.count, moves);
        if seconds > MAX_CHECK_PLACEMENT_S {
            d.push(Issue::warning(
                "particles.random",
                format!(
                    "the placement was not tried: {moves:.1e} Monte Carlo moves take about {} (`run` does them)",
                    duration(seconds)
                ),
            ));
            report.diagnostics = d;
            return report;
        }
    }
    let particles = match scenes::particles(scene) {
        Ok(p) => p,
        Err(e) => {
            let field = if scene.particles.random.is_some() { "particles.random" } else { "particles.sphere" };
            d.push(lib_issue(field, &e));
            report.diagnostics = d;
            return report;
        }
    };
    let pd = dryfilm::validate::check_scene_particles(scene, &particles);
    // The scene file already named explicit spheres' problems by entry; keep the particle-level ones new.
    let have: Vec<String> = d.warnings.iter().map(|i| i.field.clone()).collect();
    for w in pd.warnings {
        if !(w.field == "particles.z" && have.iter().any(|f| f == "particles.sphere")) {
            d.push(w);
        }
    }
    let particle_errors = !pd.errors.is_empty();
    d.errors.extend(pd.errors);
    if particle_errors || !d.is_ok() {
        report.diagnostics = d;
        return report;
    }
    let mut sim = match scenes::build_with(scene, particles) {
        Ok(s) => s,
        Err(e) => {
            d.push(lib_issue("scene", &e));
            report.diagnostics = d;
            return report;
        }
    };
    let est = estimates(scene, &mut sim, opts.probe, &mut d);
    machine_limits(scene, &est, &mut d, opts.dir.as_deref());
    report.estimates = Some(est);
    if !opts.probe {
        report.sim = Some(sim);
    }
    report.diagnostics = d;
    report
}

/// What `run` would do with `dir`, and whether it would refuse.
fn folder_state(dir: &Path, scene: &SceneFile) -> (String, bool) {
    let rd = RunDir::new(dir);
    match rd.plan(scene, false) {
        Ok(Plan::Start) => (format!("{}: no run of this scene yet: `run` starts one", dir.display()), false),
        Ok(Plan::Resume { from }) => {
            (format!("{}: holds this scene's run, checkpoint at step {from}: `run` resumes it", dir.display()), false)
        }
        Ok(Plan::Finished { step }) => (
            format!("{}: holds this scene's run, finished at step {step}: `run` has nothing to do", dir.display()),
            false,
        ),
        Err(e) => (e.to_string(), true),
    }
}

fn estimates(scene: &SceneFile, sim: &mut FilmSim, probe: bool, d: &mut Diagnostics) -> Estimates {
    let n = sim.particles().len();
    let o = &scene.output;
    let steps = scene.step_bound();
    let mut seconds_per_step = None;
    if probe {
        // Time steps of the initial state (this sim is not the one that runs); the first
        // steps (neighbour lists, caches) are not counted.
        let mut start = Instant::now();
        let mut k = 0u64;
        while k < 210 && start.elapsed() < Duration::from_secs_f64(PROBE_SECONDS) {
            if k == 10 {
                start = Instant::now();
            }
            if let Err(e) = sim.step() {
                d.push(Issue::error(
                    "scene",
                    format!("the scene fails within its first {} steps: {}", k + 1, e.to_string().replace('\n', " ")),
                ));
                break;
            }
            k += 1;
        }
        if k > 10 {
            seconds_per_step = Some(start.elapsed().as_secs_f64() / (k - 10) as f64);
        }
    }
    let threads = match scene.run.threads {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        t => t,
    } as f64;
    let per_step = seconds_per_step.unwrap_or(n as f64 / TYPICAL_RATE / threads.sqrt());
    let frame = {
        let f = sim.frame();
        let s = dryfilm::outputs::snapshot(&f);
        format_frame(&s, &XyzOptions { unit: o.xyz_length_unit, ..XyzOptions::default() }).map_or(0, |t| t.len())
    };
    // The initial state's checkpoint (built aside: `Simulation::checkpoint` would drop the lateral
    // force's lists and change the run) plus ~3 contact histories per sphere by the end.
    let checkpoint = {
        let mut c = FilmCheckpoint::new(sim.particles().clone(), *sim.domain(), 0, 0.0, sim.dt(), sim.seed());
        c.forces = sim.forces().to_vec();
        c.torques = sim.torques().to_vec();
        let history = std::mem::size_of::<<FilmPair as PairForce>::History>() + 8;
        c.to_bytes().map_or(0, |b| b.len()) as f64 + 3.0 * n as f64 * history as f64
    };
    let count = |every: u64| steps.map_or(0.0, |s| if every > 0 { (s / every as f64).floor() + 2.0 } else { 0.0 });
    let columns = (10 + 6 * o.csv_layers) as f64;
    let pictures = (o.snapshot_h_over_d.len() as f64 + 4.0 + count(o.snapshot_every)) * PICTURE_BYTES;
    let series_memory = count(o.csv_every) * columns * 8.0;
    let snapshot_memory = o.snapshot_h_over_d.len() as f64 * n as f64 * 110.0;
    // The Fig. 5 grid at the end: about 480 x 720 px of RGBA per panel, twice (raster and PNG encoder).
    let picture_memory = (o.snapshot_h_over_d.len() as f64 + 1.0) * 480.0 * 720.0 * 4.0 * 2.0;
    Estimates {
        spheres: n,
        steps,
        seconds_per_step,
        run_time_s: steps.map(|s| s * per_step),
        memory_bytes: BASE_BYTES
            + BYTES_PER_SPHERE * n as f64
            + series_memory
            + snapshot_memory
            + picture_memory
            + 2.0 * checkpoint,
        // GSD: 36 bytes per sphere (float32 position, velocity, diameter; uint32 type and id) plus the chunks' index.
        trajectory_bytes: count(o.xyz_every) * frame as f64 + count(o.gsd_every) * (36.0 * n as f64 + 1024.0),
        timeseries_bytes: count(o.csv_every) * columns * 14.0,
        checkpoint_bytes: checkpoint,
        pictures_bytes: pictures,
    }
}

/// Total memory of this machine \[bytes\] (Linux: `/proc/meminfo`).
#[must_use]
pub fn machine_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Free space for an unprivileged user on the file system holding `path`
/// (or its nearest existing ancestor) \[bytes\].
#[must_use]
pub fn free_space(path: &Path) -> Option<f64> {
    let existing = path.ancestors().find(|p| !p.as_os_str().is_empty() && p.exists()).unwrap_or(Path::new("."));
    let s = rustix::fs::statvfs(existing).ok()?;
    Some(s.f_bavail as f64 * s.f_frsize as f64)
}

fn machine_limits(scene: &SceneFile, e: &Estimates, d: &mut Diagnostics, dir: Option<&Path>) {
    if let Some(total) = machine_memory() {
        if e.memory_bytes > 0.9 * total {
            d.push(Issue::error(
                "particles",
                format!(
                    "the run needs about {} of memory, this machine has {}: use fewer spheres or snapshot targets",
                    bytes(e.memory_bytes),
                    bytes(total)
                ),
            ));
        } else if e.memory_bytes > 0.5 * total {
            d.push(Issue::warning(
                "particles",
                format!(
                    "the run needs about {} of memory, more than half of this machine's {}",
                    bytes(e.memory_bytes),
                    bytes(total)
                ),
            ));
        }
    }
    let threads = scene.run.threads;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if threads > cores {
        d.push(Issue::warning(
            "run.threads",
            format!(
                "`run.threads` = {threads} but this machine has {cores} cores: the extra threads only slow the run"
            ),
        ));
    }
    if let Some(t) = e.run_time_s {
        if t > 7.0 * 86400.0 {
            d.push(Issue::warning(
                "run.end_time_us",
                format!("the run takes about {} (estimated): is the end time right?", duration(t)),
            ));
        }
    }
    let out = e.output_bytes();
    if let Some(free) = dir.and_then(free_space) {
        if out > free {
            d.push(Issue::warning(
                "output",
                format!(
                    "the outputs need about {}, the disk has {} free: the run will stop when the disk is full \
                     (checkpoint intact, resumable); write frames less often (output.xyz_every)",
                    bytes(out),
                    bytes(free)
                ),
            ));
        }
    }
    if out > 100.0 * (1u64 << 30) as f64 {
        d.push(Issue::warning("output.xyz_every", format!("the outputs take about {}", bytes(out))));
    }
}

/// `1.5 GiB`-style size.
#[must_use]
pub fn bytes(b: f64) -> String {
    const UNITS: [&str; 6] = ["B", "kiB", "MiB", "GiB", "TiB", "PiB"];
    let mut v = b;
    let mut k = 0;
    while v >= 1024.0 && k + 1 < UNITS.len() {
        v /= 1024.0;
        k += 1;
    }
    if k == 0 {
        format!("{v:.0} B")
    } else {
        format!("{v:.1} {}", UNITS[k])
    }
}

/// `2 h 13 min`-style duration.
#[must_use]
pub fn duration(s: f64) -> String {
    if !s.is_finite() {
        return "forever".into();
    }
    if s < 60.0 {
        format!("{s:.1} s")
    } else if s < 3600.0 {
        format!("{:.0} min {:.0} s", (s / 60.0).floor(), s % 60.0)
    } else if s < 86400.0 * 3.0 {
        format!("{:.0} h {:.0} min", (s / 3600.0).floor(), (s % 3600.0) / 60.0)
    } else {
        format!("{:.1} days", s / 86400.0)
    }
}

impl CheckReport {
    /// The text `dryfilm check` prints on stdout: the scene, the advisor's
    /// report, the estimates, the folder and the warnings (the errors go to
    /// stderr, one `error:` line each).
    #[must_use]
    pub fn text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# resolved scene\n");
        s.push_str(&self.scene.to_toml_string().unwrap_or_else(|e| format!("(cannot print the scene: {e})\n")));
        if let Some(a) = &self.advisor {
            let _ = writeln!(s, "\n# time step\n\n{a}");
            let _ = writeln!(s, "  this scene's dt                    {} ns", self.scene.integrator.dt_ns);
        }
        if let Some(e) = &self.estimates {
            let _ = writeln!(s, "\n# estimates\n");
            let _ = writeln!(s, "  spheres        {}", e.spheres);
            match e.steps {
                Some(n) => {
                    let _ = writeln!(s, "  steps          {n:.0}");
                }
                None => {
                    let _ = writeln!(s, "  steps          unknown (the run stops at an h/d)");
                }
            }
            if let Some(t) = e.run_time_s {
                let how = match e.seconds_per_step {
                    Some(p) => format!("{:.3} ms per step measured on the initial state; later steps may cost more once spheres protrude", p * 1e3),
                    None => format!("at a typical {TYPICAL_RATE:.1e} particle-steps/s"),
                };
                let _ = writeln!(s, "  run time       {} ({how})", duration(t));
            }
            let _ = writeln!(s, "  memory         {}", bytes(e.memory_bytes));
            let _ = writeln!(
                s,
                "  outputs        {} (trajectory {}, time series {}, checkpoint {}, pictures {})",
                bytes(e.output_bytes()),
                bytes(e.trajectory_bytes),
                bytes(e.timeseries_bytes),
                bytes(e.checkpoint_bytes),
                bytes(e.pictures_bytes)
            );
        }
        if let Some(f) = &self.folder {
            let _ = writeln!(s, "\n# output folder\n\n  {f}");
        }
        let d = &self.diagnostics;
        let _ = writeln!(s, "\n# {} warnings, {} errors (the errors on stderr)\n", d.warnings.len(), d.errors.len());
        for w in &d.warnings {
            let _ = writeln!(s, "warning: {w}");
        }
        s
    }
}
