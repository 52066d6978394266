//! Profiling harness: runs the dense benchmark scene (N = 10⁴, contact +
//! BAOAB) for a fixed number of steps; use with `perf record`.
//! `cargo run --release -p dryfilm --example profile_step -- [N] [steps] [threads]`
use dryfilm::prelude::*;
use std::time::Instant;

fn main() -> Result<()> {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let n = *args.first().unwrap_or(&10_000);
    let steps = *args.get(1).unwrap_or(&2_000) as u64;
    let threads = *args.get(2).unwrap_or(&1);
    let r = nm(25.0);
    let h = 6.0 * r;
    let side = (n as f64 * dryfilm::units::sphere_volume(r) / (0.40 * h)).sqrt();
    let domain = Domain::film(side, side)?;
    let pos = FilmPacking::monodisperse(n, r, h).seed(1).sweeps(20).positions(&domain)?;
    let mut p = Particles::with_capacity(n);
    for x in pos {
        p.push_sphere(x, r * 1.01, &Material::silica(), 0)?;
    }
    let mut sim = Scene::new(p, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .integrator(Baoab::new(Langevin::paper()))
        .dt(ns(0.01))
        .threads(threads)
        .max_overlap_ratio(0.5)
        .build()?;
    sim.run_steps(50)?;
    let t = Instant::now();
    sim.run_steps(steps)?;
    let s = t.elapsed().as_secs_f64();
    println!(
        "N = {n}, {steps} steps, {threads} threads: {:.1} ns per particle-step, {} rebuilds, {} contacts",
        s * 1e9 / (n as f64 * steps as f64),
        sim.neighbour_rebuilds(),
        sim.stats().contacts
    );
    Ok(())
}
