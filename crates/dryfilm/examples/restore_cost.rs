//! What a checkpoint → restore costs at a grid point of `dryfilm run`
//! (crates/dryfilm-cli/src/run.rs), measured on a scene file:
//!
//! `cargo run --release -p dryfilm --example restore_cost -- SCENE.toml [GRID_POINTS] [GRID]`
//!
//! Builds the scene, runs to the first grid point (GRID steps, default
//! 1000), then at each of GRID_POINTS (default 5) grid points times:
//! `Simulation::checkpoint`, `scenes::restore` of it (and the part of that
//! which builds the scene), the first step of the restored simulation and
//! a typical step of the uninterrupted one (the median of ten steps after
//! the first), whose difference is what the restore adds to the next step
//! (a fresh β search when the checkpoint drops the lateral force's
//! visibility list), and whether each searched afresh in that first step.
//! Then the uninterrupted run goes on to the next grid point. One thread;
//! wall times in µs (medians over the points).
//! For instruction counts run it under `valgrind --tool=callgrind
//! --toggle-collect=...`, or compare `perf stat -e instructions` of runs
//! with different GRID_POINTS.
//!
//! A late-phase scene: `python3 scripts/frame_to_scene.py RUN_DIR 1.0 OUT.toml`
//! (the frame at h/d = 1 of a `dryfilm run paper-monolayer` trajectory).
use dryfilm::io::SceneFile;
use dryfilm::scenes;
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> dryfilm::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: restore_cost SCENE.toml [GRID_POINTS] [GRID]");
        std::process::exit(2);
    };
    let points: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5);
    let grid: u64 = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let mut scene = SceneFile::load(path)?;
    scene.run.threads = 1;
    let mut sim = scenes::build(&scene)?;
    sim.run_steps(grid)?;
    let (mut t_ck, mut t_re, mut t_first, mut t_step) = (vec![], vec![], vec![], vec![]);
    let (mut fresh_restored, mut fresh_uninterrupted) = (0, 0);
    let rebuilt = |s: &scenes::FilmSim| s.laws().many.as_ref().is_some_and(|l| l.stats().rebuilt);
    let mut t_build = vec![];
    for _ in 0..points {
        let t = Instant::now();
        #[allow(unused_mut)] // `checkpoint` took `&mut self` before the lossless restore
        let mut c = sim.checkpoint();
        t_ck.push(t.elapsed().as_secs_f64() * 1e6);
        let t = Instant::now();
        let mut r = scenes::restore(&scene, &c)?;
        t_re.push(t.elapsed().as_secs_f64() * 1e6);
        // the part of the restore that builds the scene (and evaluates its forces at t = 0)
        let t = Instant::now();
        drop(scenes::build_with(&scene, c.particles.clone())?);
        t_build.push(t.elapsed().as_secs_f64() * 1e6);
        drop(c);
        let t = Instant::now();
        r.step()?;
        t_first.push(t.elapsed().as_secs_f64() * 1e6);
        fresh_restored += usize::from(rebuilt(&r));
        drop(r);
        // the uninterrupted run's next step (before the lossless restore,
        // taking the checkpoint dropped its list too, so it also searches
        // afresh here), then the median of its ten steps after that
        sim.step()?;
        fresh_uninterrupted += usize::from(rebuilt(&sim));
        let mut ten = vec![];
        for _ in 0..10 {
            let t = Instant::now();
            sim.step()?;
            ten.push(t.elapsed().as_secs_f64() * 1e6);
        }
        t_step.push(median(&mut ten));
        sim.run_steps(grid - 11)?;
    }
    let (ck, re, first, step) = (median(&mut t_ck), median(&mut t_re), median(&mut t_first), median(&mut t_step));
    let build = median(&mut t_build);
    println!(
        "{} spheres, h/d {:.3} at the end, {points} grid points every {grid} steps (medians, µs, 1 thread):",
        sim.particles().len(),
        sim.h_over_d()
    );
    println!(
        "  checkpoint {ck:.0}  restore {re:.0} (of which building the scene {build:.0})  first step after the \
         restore {first:.0}  a step of the uninterrupted run {step:.0}"
    );
    println!(
        "  per grid point: {:.0} µs = checkpoint + restore + (first step − step), {:.1} % of the segment",
        ck + re + (first - step),
        100.0 * (ck + re + (first - step)) / (grid as f64 * step)
    );
    println!(
        "  fresh β searches in the first step: restored {fresh_restored}/{points}, uninterrupted (after the \
         checkpoint) {fresh_uninterrupted}/{points}"
    );
    Ok(())
}
