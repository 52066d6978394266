//! Real interruptions of the `dryfilm` binary: SIGKILL, SIGTERM and a full
//! disk mid-run, then `resume`. The independent expectation is the same
//! scene run without interruption: the final checkpoint, the trajectory and
//! the time series must be byte-identical to it (with the presets'
//! lateral-capillary list reuse on), every CSV step must appear exactly
//! once and in order, every XYZ and GSD frame must parse.

use dryfilm::io::{read_csv, read_xyz, CheckpointFile};
use dryfilm::scenes::FilmCheckpoint;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_dryfilm");

/// 74 spheres in a 0.4 µm box (the paper's areal density), 20 000 steps
/// (0.2 µs), a checkpoint every 1000 steps, dense outputs.
const SCENE: [&str; 16] = [
    "--set",
    "box.size=0.4um",
    "--set",
    "particles.count=74",
    "--set",
    "run.t_end=0.2us",
    "--set",
    "output.xyz_every=500",
    "--set",
    "output.gsd_every=500",
    "--set",
    "output.csv_every=100",
    "--set",
    "output.checkpoint_every=1000",
    "--set",
    "output.snapshot_h_over_d=[2.99]",
];
const END_STEP: u64 = 20_000;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dryfilm-journal-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run_args(dir: &Path) -> Vec<String> {
    let mut a: Vec<String> = ["run", "paper-monolayer", "-q", "--out"].iter().map(|s| s.to_string()).collect();
    a.push(dir.display().to_string());
    a.extend(SCENE.iter().map(|s| s.to_string()));
    a
}

fn output(args: &[String]) -> Output {
    Command::new(BIN).args(args).output().expect("the dryfilm binary runs")
}

fn spawn(args: &[String]) -> Child {
    Command::new(BIN).args(args).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().expect("dryfilm starts")
}

/// The uninterrupted run, shared by the tests.
fn reference() -> &'static Path {
    static REF: OnceLock<PathBuf> = OnceLock::new();
    REF.get_or_init(|| {
        let d = tmp("reference");
        let o = output(&run_args(&d));
        assert!(o.status.success(), "reference run failed: {}", String::from_utf8_lossy(&o.stderr));
        d
    })
}

/// Waits until the run in `dir` has a checkpoint at step ≥ `step`; false on timeout or when `child` ended.
fn wait_for_checkpoint(child: &mut Child, dir: &Path, step: u64) -> bool {
    let t = Instant::now();
    while t.elapsed() < Duration::from_secs(120) {
        if let Ok(c) = FilmCheckpoint::read(dir.join("checkpoint.bin")) {
            if c.step >= step {
                return true;
            }
        }
        if let Ok(Some(_)) = child.try_wait() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    false
}

fn resume(dir: &Path) {
    let o = output(&["resume".into(), dir.display().to_string(), "-q".into()]);
    assert!(o.status.success(), "resume failed: {}", String::from_utf8_lossy(&o.stderr));
}

/// The resumed run equals the uninterrupted one and its journal is clean.
fn assert_same_as_reference(dir: &Path) {
    let r = reference();
    let ca = FilmCheckpoint::read(r.join("checkpoint.bin")).unwrap();
    let cb = FilmCheckpoint::read(dir.join("checkpoint.bin")).unwrap();
    assert_eq!((ca.step, cb.step), (END_STEP, END_STEP));
    let bits = |c: &FilmCheckpoint| -> Vec<u64> {
        c.particles.pos().iter().chain(c.particles.vel()).flat_map(|v| [v.x, v.y, v.z]).map(f64::to_bits).collect()
    };
    assert_eq!(bits(&ca), bits(&cb), "positions and velocities differ from the uninterrupted run");
    assert_eq!(ca, cb, "the final checkpoints differ");
    for f in ["checkpoint.bin", "trajectory.xyz", "trajectory.gsd", "timeseries.csv"] {
        assert!(std::fs::read(r.join(f)).unwrap() == std::fs::read(dir.join(f)).unwrap(), "{f} differs");
    }
    // Every CSV step exactly once, in order: 0, 100, …, 20000.
    let ts = read_csv(dir.join("timeseries.csv")).unwrap();
    let steps: Vec<u64> = ts.column("step").unwrap().iter().map(|&s| s as u64).collect();
    let want: Vec<u64> = (0..=END_STEP / 100).map(|k| 100 * k).collect();
    assert_eq!(steps, want, "time-series steps");
    // Every XYZ frame parses, steps 0, 500, …, 20000 once each.
    let frames = read_xyz(dir.join("trajectory.xyz")).unwrap();
    let steps: Vec<u64> = frames.iter().map(|f| f.step.unwrap()).collect();
    let want: Vec<u64> = (0..=END_STEP / 500).map(|k| 500 * k).collect();
    assert_eq!(steps, want, "trajectory steps");
    assert!(frames.iter().all(|f| f.len() == 74));
    // Every GSD frame reads back, steps 0, 500, …, 20000 once each.
    let gsd = dryfilm::io::gsd::read_gsd(dir.join("trajectory.gsd")).unwrap();
    let steps: Vec<u64> = gsd.iter().map(|f| f.step).collect();
    assert_eq!(steps, want, "GSD trajectory steps");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "finished");
    assert_eq!(s["steps"], END_STEP);
}

#[test]
fn sigkill_then_resume_equals_the_uninterrupted_run() {
    reference();
    let dir = tmp("kill");
    let mut child = spawn(&run_args(&dir));
    assert!(wait_for_checkpoint(&mut child, &dir, 3000), "no checkpoint appeared before the run ended");
    std::thread::sleep(Duration::from_millis(20)); // somewhere between two checkpoints
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success(), "the run ended before the kill; the test needs a longer run");
    let c = FilmCheckpoint::read(dir.join("checkpoint.bin")).unwrap();
    assert!(c.step < END_STEP && c.step.is_multiple_of(1000), "checkpoint at step {}", c.step);
    resume(&dir);
    assert_same_as_reference(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sigterm_writes_a_final_checkpoint_and_resume_equals_the_uninterrupted_run() {
    reference();
    let dir = tmp("term");
    let mut child = spawn(&run_args(&dir));
    assert!(wait_for_checkpoint(&mut child, &dir, 2000), "no checkpoint appeared before the run ended");
    let pid = rustix::process::Pid::from_raw(child.id() as i32).unwrap();
    rustix::process::kill_process(pid, rustix::process::Signal::TERM).unwrap();
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(143), "exit 128 + SIGTERM expected: {err}");
    assert!(err.contains("interrupted by SIGTERM") && err.contains("dryfilm resume"), "{err}");
    // A valid summary with status "interrupted", at the checkpoint's step.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted");
    let c = FilmCheckpoint::read(dir.join("checkpoint.bin")).unwrap();
    assert_eq!(s["steps"], c.step);
    assert_eq!(s["checkpoint_step"], c.step);
    assert!(c.step < END_STEP && c.step.is_multiple_of(1000));
    // The journal ends at the checkpoint: nothing to cut back.
    let ts = read_csv(dir.join("timeseries.csv")).unwrap();
    assert_eq!(ts.column("step").unwrap().last().copied(), Some(c.step as f64));
    resume(&dir);
    assert_same_as_reference(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A full disk: the run goes in a 256 kiB tmpfs (mounted in a user and
/// mount namespace, so no privileges are needed where the kernel allows
/// unprivileged namespaces), fills it and stops; the folder is copied out
/// and resumed on the real disk. Skipped with a message where `unshare` or
/// the mount is not available.
#[test]
fn a_full_disk_stops_the_run_with_its_checkpoint_intact_and_resume_completes_it() {
    reference();
    let base = tmp("full");
    let mnt = base.join("mnt");
    let copy = base.join("copy");
    std::fs::create_dir_all(&mnt).unwrap();
    let args: Vec<String> = run_args(&mnt.join("run"));
    let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
    let script = format!(
        "mount -t tmpfs -o size=256k tmpfs '{m}' || exit 200; '{BIN}' {a} 2>'{m}/../stderr'; rc=$?; cp -a '{m}/run' '{c}'; exit $rc",
        m = mnt.display(),
        a = quoted.join(" "),
        c = copy.display()
    );
    let o = Command::new("unshare").args(["--user", "--map-root-user", "--mount", "sh", "-c", &script]).output();
    let code = match o {
        Ok(o) => o.status.code(),
        Err(e) => {
            eprintln!("SKIPPED a_full_disk…: cannot run `unshare` ({e}); needs util-linux and user namespaces");
            return;
        }
    };
    if code == Some(200) || !copy.exists() {
        eprintln!("SKIPPED a_full_disk…: cannot mount a tmpfs in a user namespace here (exit {code:?})");
        return;
    }
    let err = std::fs::read_to_string(base.join("stderr")).unwrap_or_default();
    assert_eq!(code, Some(1), "the run must stop with exit 1 on a full disk: {err}");
    assert!(err.contains("No space left on device") && err.contains("dryfilm resume"), "{err}");
    let c = FilmCheckpoint::read(copy.join("checkpoint.bin")).expect("the last checkpoint is intact");
    assert!(c.step < END_STEP && c.step.is_multiple_of(1000));
    assert!(err.contains(&format!("(step {})", c.step)), "the message names the intact checkpoint: {err}");
    resume(&copy);
    assert_same_as_reference(&copy);
    std::fs::remove_dir_all(&base).unwrap();
}

/// The scene above with BAOAB and a phase step schedule: 0.02 ns while
/// h/d > 2.979998, then 0.01 ns. The film h = 150 nm − 10 mm/s · t
/// crosses the threshold at t_s = (150 − 2.979998 · 50) nm / 10 mm/s =
/// 100.004 ns, half-way between the early steps 5000 and 5001; so
/// (closed form) the switch follows step k_s = ⌈t_s / 0.02 ns⌉ = 5001 and
/// the end at 0.2 µs is k_s + ⌈(0.2 µs − k_s · 0.02 ns) / 0.01 ns − ½⌉ =
/// 5001 + 9998 steps.
const SCHEDULE: [&str; 6] = [
    "--set",
    "integrator.scheme=baoab",
    "--set",
    "integrator.early_dt=0.02ns",
    "--set",
    "integrator.early_above_h_over_d=2.979998",
];
const SCHEDULE_SWITCH: u64 = 5001;
const SCHEDULE_END: u64 = 5001 + 9998;

fn schedule_args(dir: &Path) -> Vec<String> {
    let mut a = run_args(dir);
    a.extend(SCHEDULE.iter().map(|s| s.to_string()));
    a
}

#[test]
fn a_step_schedule_survives_two_kills_either_side_of_its_switch() {
    let r = tmp("schedule-reference");
    let o = output(&schedule_args(&r));
    assert!(o.status.success(), "reference run failed: {}", String::from_utf8_lossy(&o.stderr));
    let ca = FilmCheckpoint::read(r.join("checkpoint.bin")).unwrap();
    assert_eq!(ca.step, SCHEDULE_END);
    assert!((ca.dt / 1e-11 - 1.0).abs() < 1e-12, "the step after the switch: {}", ca.dt);
    assert!((ca.time / 2e-7 - 1.0).abs() < 1e-12, "t = {}", ca.time);
    assert_eq!(ca.dt_epoch.0, SCHEDULE_SWITCH, "the checkpoint keeps the switch");
    // killed before the switch …
    let dir = tmp("schedule-kill");
    let mut child = spawn(&schedule_args(&dir));
    assert!(wait_for_checkpoint(&mut child, &dir, 2000), "no checkpoint appeared before the run ended");
    child.kill().unwrap();
    assert!(!child.wait().unwrap().success(), "the run ended before the kill; the test needs a longer run");
    let c = FilmCheckpoint::read(dir.join("checkpoint.bin")).unwrap();
    assert!(c.step < SCHEDULE_SWITCH && (c.dt / 2e-11 - 1.0).abs() < 1e-12, "step {} dt {}", c.step, c.dt);
    // … and its resume killed after it
    let mut child = spawn(&["resume".into(), dir.display().to_string(), "-q".into()]);
    assert!(wait_for_checkpoint(&mut child, &dir, SCHEDULE_SWITCH + 1000), "no checkpoint after the switch");
    child.kill().unwrap();
    let _ = child.wait();
    let c = FilmCheckpoint::read(dir.join("checkpoint.bin")).unwrap();
    if c.step < SCHEDULE_END {
        assert!(c.step > SCHEDULE_SWITCH && (c.dt / 1e-11 - 1.0).abs() < 1e-12, "step {} dt {}", c.step, c.dt);
        resume(&dir);
    }
    let cb = FilmCheckpoint::read(dir.join("checkpoint.bin")).unwrap();
    assert_eq!(ca, cb, "the final checkpoints differ");
    for f in ["checkpoint.bin", "trajectory.xyz", "trajectory.gsd", "timeseries.csv"] {
        assert!(std::fs::read(r.join(f)).unwrap() == std::fs::read(dir.join(f)).unwrap(), "{f} differs");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    std::fs::remove_dir_all(&r).unwrap();
}
