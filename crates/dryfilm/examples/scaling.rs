//! Scaling harness of the full engine (issue 14): cost per particle-step,
//! peak memory per sphere and the 2-thread speed-up of the paper's physics
//! (`paper-monolayer`'s forces, explicit Euler at 0.01 ns) from the paper's
//! box to 10⁶ spheres. A harness, not a test: it prints figures, it asserts
//! nothing but the bit-identity of 1 and 2 threads.
//!
//! ```sh
//! cargo run --release -p dryfilm --example scaling -- early 1.35 --steps 20000
//! cargo run --release -p dryfilm --example scaling -- late 46.5 --steps 40 --warmup 20
//! ```
//!
//! Arguments: `early | late`, the box width \[µm\], then
//! `--steps K` (timed steps per simulation, default 1000), `--warmup W`
//! (steps of the first simulation before anything is timed, default 100),
//! `--chunks C` (the 1- and 2-thread runs alternate in C chunks so that both
//! see the same load, default 10), `--threads T` (the second thread count,
//! default 2), `--max-radius-nm R` (the lateral capillary search radius,
//! default 675 nm: the paper's box implies it, half of 1.35 µm),
//! `--no-fresh` (skip the timing of a forced fresh visibility search).
//!
//! * **early**: the scene as it starts. `paper-monolayer` with a box of the
//!   given width, `particles.coverage = 1.0` (the count follows the box:
//!   841 spheres at 1.35 µm), the preset's random placement in the 150 nm
//!   film (h/d = 3, everything submerged, a dense DLVO list).
//! * **late**: a protruding monolayer. A hexagonal layer of touching spheres
//!   (spacing d (1 − 2·10⁻⁴), i.e. 0.01 nm overlaps: contacts from step 0)
//!   on the substrate (z = r − 0.01 nm), 10 % of its sites left empty at
//!   random (seed 1), under an interface at h = 0.6 d falling at the
//!   paper's 10 mm/s, every force of the preset on: contacts, DLVO, the
//!   vertical and the lateral capillary force with its visibility list.
//!   The box is the nearest one (≈ the given width) that the lattice tiles
//!   periodically.
//!
//! What it does: builds the simulation with 1 thread (timing the
//! placement and the build, which includes the first lists and the first
//! visibility search), runs the warm-up, then K steps alone (the memory
//! pass: peak RSS, `VmHWM` of /proc/self/status, reset after the placement
//! through /proc/self/clear_refs, so it is the simulation's own peak; the
//! process's peak including the placement is printed too), times a fresh
//! visibility search forced by dropping the lateral force's list (the
//! extra time of that step over the next, median of 3), then writes a
//! checkpoint as `dryfilm run` does, with the simulation alive (the peak
//! with it; to the temporary folder, removed after). `--save-start FILE`
//! keeps that checkpoint in FILE; `--start FILE` starts
//! from such a file instead of placing the spheres again (the 10⁶-sphere
//! placement takes ≈ 22 min); the peak is then reset after the
//! build, so it leaves out the build's transients. Then it takes a
//! checkpoint, drops that simulation and rebuilds two from the checkpoint
//! (`Simulation::restore`, as `dryfilm resume` does), one with 1 thread and
//! one with T, runs both K steps in alternating chunks, prints their ns per
//! particle-step and the ratio, and compares digests of their positions and
//! velocities (bit-identical, or it exits with an error).
use dryfilm::io::scene::{ConstantRate, ExplicitSphere, SceneFile};
use dryfilm::prelude::*;
use dryfilm::scenes::{self, FilmCheckpoint, FilmSim};
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::time::Instant;

enum Start {
    Placed(Particles),
    Saved(Box<FilmCheckpoint>),
}

#[derive(Clone, Copy, PartialEq)]
enum Phase {
    Early,
    Late,
}

struct Args {
    phase: Phase,
    box_um: f64,
    steps: u64,
    warmup: u64,
    chunks: u64,
    threads: usize,
    max_radius_nm: f64,
    sweeps: Option<usize>,
    save_start: Option<String>,
    start: Option<String>,
    no_fresh: bool,
}

fn parse() -> std::result::Result<Args, String> {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: scaling early|late BOX_UM [--steps K] [--warmup W] [--chunks C] [--threads T] \
                 [--max-radius-nm R] [--sweeps S] [--save-start FILE | --start FILE] [--no-fresh]";
    let phase = match a.first().map(String::as_str) {
        Some("early") => Phase::Early,
        Some("late") => Phase::Late,
        _ => return Err(usage.into()),
    };
    let box_um: f64 = a.get(1).and_then(|s| s.parse().ok()).ok_or(usage)?;
    let mut args = Args {
        phase,
        box_um,
        steps: 1000,
        warmup: 100,
        chunks: 10,
        threads: 2,
        max_radius_nm: 675.0,
        sweeps: None,
        save_start: None,
        start: None,
        no_fresh: false,
    };
    let mut k = 2;
    while k < a.len() {
        if a[k] == "--no-fresh" {
            args.no_fresh = true;
            k += 1;
            continue;
        }
        let v = a.get(k + 1).ok_or(usage)?;
        let bad = |_| format!("bad value `{v}` for {}", a[k]);
        match a[k].as_str() {
            "--steps" => args.steps = v.parse().map_err(bad)?,
            "--warmup" => args.warmup = v.parse().map_err(bad)?,
            "--chunks" => args.chunks = v.parse().map_err(bad)?,
            "--threads" => args.threads = v.parse().map_err(bad)?,
            "--max-radius-nm" => args.max_radius_nm = v.parse().map_err(|_| format!("bad value `{v}`"))?,
            "--sweeps" => args.sweeps = Some(v.parse().map_err(bad)?),
            "--save-start" => args.save_start = Some(v.clone()),
            "--start" => args.start = Some(v.clone()),
            _ => return Err(usage.into()),
        }
        k += 2;
    }
    args.chunks = args.chunks.clamp(1, args.steps.max(1));
    Ok(args)
}

/// A field of /proc/self/status in kB (`VmHWM`, `VmRSS`).
fn status_kb(field: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(field))
                .and_then(|l| l.split_whitespace().nth(1).and_then(|v| v.parse().ok()))
        })
        .unwrap_or(0)
}

/// Resets VmHWM to the current RSS (Linux: `5` into /proc/self/clear_refs).
fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// CPU time of the whole process so far \[s\]: the sum over its threads of
/// the time on a CPU (/proc/self/task/*/schedstat, ns), which excludes the
/// time a thread waited for a core that other programs held.
fn cpu_s() -> f64 {
    let Ok(dir) = std::fs::read_dir("/proc/self/task") else { return f64::NAN };
    dir.filter_map(|e| e.ok())
        .filter_map(|e| std::fs::read_to_string(e.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next().and_then(|v| v.parse::<u64>().ok()))
        .sum::<u64>() as f64
        * 1e-9
}

/// Wall and CPU time of `f` \[s\].
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c, t) = (cpu_s(), Instant::now());
    let out = f();
    (out, t.elapsed().as_secs_f64(), cpu_s() - c)
}

fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

/// The state digest of every position and velocity (`Particles::state_digest`).
fn digest(sim: &FilmSim) -> u64 {
    sim.particles().state_digest()
}

/// The preset with the box and the coverage 1.0 (and the placement's
/// sweeps, when given).
fn early_scene(box_um: f64, sweeps: Option<usize>) -> SceneFile {
    let mut s = SceneFile::paper_monolayer();
    s.domain.lx_nm = box_um * 1e3;
    s.domain.ly_nm = box_um * 1e3;
    s.particles.coverage = Some(1.0);
    s.apply_coverage();
    if let (Some(k), Some(r)) = (sweeps, s.particles.random.as_mut()) {
        r.sweeps = k;
    }
    s
}

/// The late state: (scene, spheres; no spheres unless `spheres`). The
/// scene keeps one explicit sphere for its validation only (the spheres are
/// passed to the build).
fn late_state(box_um: f64, spheres: bool) -> Result<(SceneFile, Particles)> {
    let mut s = SceneFile::paper_monolayer();
    let r = 25.0; // nm, the preset's
    let d = 2.0 * r;
    let a = d * (1.0 - 2e-4);
    let nx = ((box_um * 1e3 / a).round() as usize).max(2);
    let mut ny = ((box_um * 1e3 / (a * 0.75f64.sqrt())).round() as usize).max(2);
    ny += ny % 2; // periodic offset rows need an even count
    let (lx, ly) = (nx as f64 * a, ny as f64 * a * 0.75f64.sqrt());
    s.domain.lx_nm = lx;
    s.domain.ly_nm = ly;
    let h0 = 0.6 * d;
    s.particles.coverage = None;
    s.particles.random = None;
    s.particles.sphere = vec![ExplicitSphere { x_nm: 0.5 * lx, y_nm: 0.5 * ly, z_nm: r, radius_nm: r, species: 0 }];
    s.interface.constant_rate = Some(ConstantRate { h0_nm: h0, rate_mm_per_s: 10.0 });
    s.interface.tabulated = None;
    let material = s.materials.sphere.to_material()?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let mut p = Particles::with_capacity(if spheres { nx * ny } else { 0 });
    for iy in (0..ny).take_while(|_| spheres) {
        for ix in 0..nx {
            if rng.gen::<f64>() < 0.1 {
                continue;
            }
            let off = if iy % 2 == 1 { 0.5 * a } else { 0.0 };
            let x = ix as f64 * a + off;
            let y = iy as f64 * a * 0.75f64.sqrt();
            p.push_sphere(Vec3::new(nm(x), nm(y), nm(r - 0.01)), nm(r), &material, 0)?;
        }
    }
    Ok((s, p))
}

fn build(scene: &SceneFile, p: Particles, threads: usize, max_radius: f64) -> Result<FilmSim> {
    let mut s = FilmScene::from_file_with(scene, p)?.threads(threads);
    let lateral = &mut s.laws_mut().many;
    if let Some(l) = lateral.take() {
        *lateral = Some(l.with_max_radius(max_radius)?);
    }
    s.build()
}

fn restore(scene: &SceneFile, c: &FilmCheckpoint, threads: usize, max_radius: f64) -> Result<FilmSim> {
    let mut sim = build(scene, c.particles.clone(), threads, max_radius)?;
    sim.restore(c)?;
    Ok(sim)
}

struct Counters {
    neighbour: u64,
    radial: u64,
    lateral_evals: u64,
    lateral_fresh: u64,
}

fn counters(sim: &FilmSim) -> Counters {
    let l = sim.laws().many.as_ref();
    Counters {
        neighbour: sim.neighbour_rebuilds(),
        radial: sim.radial_rebuilds(),
        lateral_evals: l.map_or(0, |l| l.evaluations()),
        lateral_fresh: l.map_or(0, |l| l.rebuilds()),
    }
}

fn ns_pp(s: f64, n: usize, steps: u64) -> f64 {
    s * 1e9 / (n as f64 * steps as f64)
}

fn main() -> Result<()> {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let max_radius = nm(args.max_radius_nm);
    println!(
        "history sizes: sphere pair {} B, sphere-substrate {} B (stored for the pairs and spheres in range; a 4-byte slot per listed pair and per sphere)",
        std::mem::size_of::<<scenes::FilmPair as PairForce>::History>(),
        std::mem::size_of::<<scenes::FilmWall as WallForce>::History>()
    );
    let phase = if args.phase == Phase::Early { "early" } else { "late" };
    let rss0 = status_kb("VmRSS");

    // the spheres: placed, or a start saved by an earlier run
    let t = Instant::now();
    let scene = match args.phase {
        Phase::Early => early_scene(args.box_um, args.sweeps),
        Phase::Late => late_state(args.box_um, false)?.0,
    };
    let start = match &args.start {
        Some(path) => Start::Saved(Box::new(FilmCheckpoint::read(path)?)),
        None => Start::Placed(match args.phase {
            Phase::Early => {
                let p = scenes::particles(&scene)?;
                dryfilm::validate::check_scene_particles(&scene, &p).into_result()?;
                p
            }
            Phase::Late => late_state(args.box_um, true)?.1,
        }),
    };
    let t_place = t.elapsed().as_secs_f64();
    let n = match &start {
        Start::Placed(p) => p.len(),
        Start::Saved(c) => c.particles.len(),
    };
    let hwm_place = status_kb("VmHWM");
    let reset = reset_peak();
    let rss_placed = status_kb("VmRSS");
    println!(
        "{phase}: box {:.3} x {:.3} um, N = {n}; spheres {} in {t_place:.2} s (process peak so far {:.0} B/sphere)",
        scene.domain.lx_nm * 1e-3,
        scene.domain.ly_nm * 1e-3,
        if args.start.is_some() { "read (the peak below is reset after the build)" } else { "placed" },
        hwm_place as f64 * 1024.0 / n as f64
    );

    // the memory pass: one simulation, 1 thread
    let t = Instant::now();
    let mut sim = match start {
        Start::Placed(p) => build(&scene, p, 1, max_radius)?,
        Start::Saved(c) => restore(&scene, &c, 1, max_radius)?,
    };
    if args.start.is_some() {
        // the checkpoint read is gone: from here on the peak is the simulation's
        reset_peak();
    }
    let t_build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    sim.run_steps(args.warmup)?;
    let t_warm = t.elapsed().as_secs_f64();
    let c0 = counters(&sim);
    let load0 = loadavg();
    let (r, t_alone, cpu_alone) = timed(|| sim.run_steps(args.steps));
    r?;
    let c1 = counters(&sim);
    let hwm = status_kb("VmHWM");
    let rss = status_kb("VmRSS");
    let st = sim.stats();
    let lat = sim.laws().many.as_ref().map(|l| l.stats());
    println!(
        "build {t_build:.2} s (lists, first forces, first visibility search); warm-up {} steps {:.1} ns/particle-step",
        args.warmup,
        ns_pp(t_warm, n, args.warmup)
    );
    println!(
        "alone, 1 thread: {} steps, {:.1} ns/particle-step wall, {:.1} CPU (load {load0} -> {}); h/d {:.3}; {} radial pairs ({:.2}/sphere), {} contacts ({:.2}/sphere), {} wall contacts, {} dry",
        args.steps,
        ns_pp(t_alone, n, args.steps),
        ns_pp(cpu_alone, n, args.steps),
        loadavg(),
        sim.h_over_d(),
        sim.radial_pairs(),
        sim.radial_pairs() as f64 / n as f64,
        st.contacts,
        st.contacts as f64 / n as f64,
        st.wall_contacts,
        st.dry
    );
    println!(
        "  over the timed steps: {} neighbour-list rebuilds, {} radial-list rebuilds, {} fresh visibility searches in {} lateral evaluations",
        c1.neighbour - c0.neighbour,
        c1.radial - c0.radial,
        c1.lateral_fresh - c0.lateral_fresh,
        c1.lateral_evals - c0.lateral_evals
    );
    if let Some(l) = lat {
        println!(
            "  lateral (last evaluation): {} protruding, {} visible directed pairs, {} candidates, {} closed horizons",
            l.protruding, l.visible_pairs, l.candidates, l.closed_horizons
        );
    }
    println!(
        "peak RSS (VmHWM{}): {:.0} B/sphere ({:.1} MiB; {:.0} B/sphere above the RSS before the placement); now {:.0} B/sphere; before the placement {:.1} MiB, after it {:.1} MiB",
        match (reset, args.start.is_some()) {
            (false, _) => ", NOT reset: includes the placement",
            (true, false) => ", reset after the placement",
            (true, true) => ", reset after the build from the saved start",
        },
        hwm as f64 * 1024.0 / n as f64,
        hwm as f64 / 1024.0,
        hwm.saturating_sub(rss0) as f64 * 1024.0 / n as f64,
        rss as f64 * 1024.0 / n as f64,
        rss0 as f64 / 1024.0,
        rss_placed as f64 / 1024.0
    );

    // the cost of a fresh visibility search in the engine: a step after the
    // list was dropped, against the step after it (which reuses the new list
    // unless the scene triggers a search anyway), three times
    let protruding = lat.map_or(0, |l| l.protruding);
    if protruding >= 2 && !args.no_fresh {
        let mut extra = Vec::new();
        for _ in 0..3 {
            if let Some(l) = sim.laws_mut().many.as_mut() {
                l.invalidate();
            }
            let (r, fresh, _) = timed(|| sim.run_steps(1));
            r?;
            let searched = sim.laws().many.as_ref().is_some_and(|l| l.stats().rebuilt);
            let (r, plain, _) = timed(|| sim.run_steps(1));
            r?;
            let again = sim.laws().many.as_ref().is_some_and(|l| l.stats().rebuilt);
            if searched && !again {
                extra.push(fresh - plain);
            }
        }
        extra.sort_by(f64::total_cmp);
        match extra.get(extra.len() / 2) {
            Some(x) => println!(
                "forced fresh visibility search (median of {}): {:.1} ms per search, {:.2} us per protruding sphere ({protruding})",
                extra.len(),
                x * 1e3,
                x * 1e6 / protruding as f64
            ),
            None => println!("forced fresh visibility search: not measurable (the next steps searched too)"),
        }
    }

    // a checkpoint as `dryfilm run` writes one, with the simulation alive
    // (streamed from the state: the peak with it)
    let path = match &args.save_start {
        Some(p) => std::path::PathBuf::from(p),
        None => std::env::temp_dir().join(format!("dryfilm-scaling-{}.ckpt", std::process::id())),
    };
    let t = Instant::now();
    sim.write_checkpoint(&path)?;
    let t_ckpt = t.elapsed().as_secs_f64();
    let hwm_ckpt = status_kb("VmHWM");
    let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    if args.save_start.is_none() {
        let _ = std::fs::remove_file(&path);
    }
    println!(
        "checkpoint written ({:.0} B/sphere, {t_ckpt:.2} s): peak RSS with it {:.0} B/sphere",
        size as f64 / n as f64,
        hwm_ckpt as f64 * 1024.0 / n as f64
    );
    let c = sim.checkpoint();
    drop(sim);

    // side by side: 1 thread and T threads from that checkpoint
    let mut a = restore(&scene, &c, 1, max_radius)?;
    let mut b = restore(&scene, &c, args.threads, max_radius)?;
    drop(c);
    a.run_steps(5)?;
    b.run_steps(5)?;
    let (mut ta, mut tb, mut ca, mut cb) = (0.0, 0.0, 0.0, 0.0);
    let chunk = args.steps / args.chunks;
    let load1 = loadavg();
    for _ in 0..args.chunks {
        let (r, w, c) = timed(|| a.run_steps(chunk));
        r?;
        (ta, ca) = (ta + w, ca + c);
        let (r, w, c) = timed(|| b.run_steps(chunk));
        r?;
        (tb, cb) = (tb + w, cb + c);
    }
    let k = chunk * args.chunks;
    let (da, db) = (digest(&a), digest(&b));
    println!(
        "side by side ({} chunks of {chunk} steps, load {load1} -> {}): 1 thread {:.1} ns/particle-step wall ({:.1} CPU), {} threads {:.1} wall ({:.1} CPU summed over threads): speed-up {:.2}x",
        args.chunks,
        loadavg(),
        ns_pp(ta, n, k),
        ns_pp(ca, n, k),
        args.threads,
        ns_pp(tb, n, k),
        ns_pp(cb, n, k),
        ta / tb
    );
    println!(
        "digest after {} steps: 1 thread {da:016x}, {} threads {db:016x}: {}",
        a.step_count(),
        args.threads,
        if da == db { "bit-identical" } else { "DIFFERENT" }
    );
    println!(
        "ROW {phase} box_um={:.3} N={n} alone1={:.1} alone1_cpu={:.1} t1={:.1} t{}={:.1} speedup={:.2} cpu1={:.1} cpu2={:.1} peak_B_per_sphere={:.0} ckpt_peak_B_per_sphere={:.0} contacts_per_sphere={:.2} radial_per_sphere={:.2} fresh_vis_per_step={:.4} identical={}",
        scene.domain.lx_nm * 1e-3,
        ns_pp(t_alone, n, args.steps),
        ns_pp(cpu_alone, n, args.steps),
        ns_pp(ta, n, k),
        args.threads,
        ns_pp(tb, n, k),
        ta / tb,
        ns_pp(ca, n, k),
        ns_pp(cb, n, k),
        hwm as f64 * 1024.0 / n as f64,
        hwm_ckpt as f64 * 1024.0 / n as f64,
        st.contacts as f64 / n as f64,
        a.radial_pairs() as f64 / n as f64,
        (c1.lateral_fresh - c0.lateral_fresh) as f64 / args.steps.max(1) as f64,
        da == db
    );
    if da != db {
        return Err(Error::failed("1 and 2 threads", "the positions or velocities differ"));
    }
    Ok(())
}
