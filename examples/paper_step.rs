//! Step-cost harness on a preset as shipped (default `paper-monolayer`):
//! builds it with `scenes::build`, optionally runs it to a later h/d first,
//! then times `steps` steps of `Simulation::run_steps` (no observers).
//! For `perf record` and `valgrind --tool=callgrind --toggle-collect='*step_inner*'`.
//!
//! `cargo run --release --example paper_step -- [preset | scene.toml] [steps] [threads] [start_h_over_d | checkpoint.bin]`
//! (a checkpoint must be of the same scene, e.g. a `dryfilm run` folder's `checkpoint.bin`).
use dryfilm::scenes;
use std::time::Instant;

fn main() -> dryfilm::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let preset = args.first().map_or("paper-monolayer", String::as_str);
    let steps: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(5_000);
    let threads: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(1);
    let start: Option<f64> = args.get(3).and_then(|a| a.parse().ok());
    let from_checkpoint = args.get(3).filter(|a| a.ends_with(".bin")).cloned();
    let mut scene =
        if preset.ends_with(".toml") { dryfilm::io::SceneFile::load(preset)? } else { scenes::preset(preset)? };
    scene.run.threads = threads;
    let mut sim = match &from_checkpoint {
        Some(path) => {
            use dryfilm::io::CheckpointFile;
            let c = scenes::FilmCheckpoint::read(path)?;
            scenes::restore(&scene, &c)?
        }
        None => scenes::build(&scene)?,
    };
    if let Some(h) = start {
        let t = Instant::now();
        sim.run_until(|f| f.interface.height / f.diameter <= h)?;
        eprintln!(
            "ran to h/d = {:.3} in {:.1} s ({} steps)",
            sim.h_over_d(),
            t.elapsed().as_secs_f64(),
            sim.step_count()
        );
    }
    sim.run_steps(100)?;
    let t = Instant::now();
    sim.run_steps(steps)?;
    let s = t.elapsed().as_secs_f64();
    let n = sim.particles().len();
    // equal digests: bit-identical states (to compare builds or thread counts)
    let digest = sim.particles().state_digest();
    println!(
        "{preset}: {n} spheres, {steps} steps from step {} (h/d {:.3}), {threads} thread(s): {:.1} us per step, {:.1} ns per particle-step; {} radial pairs, {} contacts; state digest {digest:016x}",
        sim.step_count() - steps,
        sim.h_over_d(),
        s * 1e6 / steps as f64,
        s * 1e9 / (n as f64 * steps as f64),
        sim.radial_pairs(),
        sim.stats().contacts
    );
    Ok(())
}
