//! Spheres settling onto the substrate and colliding there under Brownian motion.
//!
//! 100 silica spheres (d = 50 nm) start at random in a 150 nm water film over a
//! 0.6 µm × 0.6 µm periodic patch of glass substrate. A uniform downward push of
//! 0.2 nN (the order of the vertical capillary force 2πγQ that a falling
//! interface exerts; the capillary laws themselves live in another crate) drives
//! them onto the substrate, where Hertz–Mindlin contacts with friction stop them
//! while Stokes drag and Brownian noise (BAOAB) keep them at 20 °C.
//!
//! Run: `cargo run --release -p dryfilm --example settle`
use dryfilm::prelude::*;
use std::time::Instant;

fn main() -> Result<()> {
    let radius = nm(25.0);
    let domain = Domain::film(um(0.6), um(0.6))?;
    let particles = FilmPacking::monodisperse(100, radius, nm(150.0)).seed(1).place(&domain, &Material::silica())?;
    let solvent = Solvent::water_20c();
    let mut sim = Scene::new(particles, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .body(UniformForce::Force(Vec3::new(0.0, 0.0, -0.2e-9)))
        .integrator(Baoab::new(Langevin::new(solvent)))
        .dt(ns(0.01))
        .seed(7)
        .build()?;

    println!(
        "{:>8} {:>10} {:>12} {:>10} {:>10} {:>12}",
        "step", "t [ns]", "on substrate", "contacts", "T_kin [K]", "max δ/r"
    );
    sim.observe_every(5_000, move |f: &Frame<'_>| {
        let p = f.particles;
        let on = p.pos().iter().zip(p.radius()).filter(|(x, r)| x.z < 1.05 * **r).count();
        let t_kin = 2.0 * p.kinetic_energy_translational() / (3.0 * p.len() as f64 * dryfilm::units::BOLTZMANN);
        println!(
            "{:>8} {:>10.1} {:>12} {:>10} {:>10.1} {:>12.2e}",
            f.step,
            f.time * 1e9,
            on,
            f.contacts,
            t_kin,
            f.max_overlap_ratio
        );
        Ok(())
    });
    let wall = Instant::now();
    let run = sim.run_to_time(ns(300.0))?;
    let secs = wall.elapsed().as_secs_f64();

    let p = sim.particles();
    let on = p.pos().iter().zip(p.radius()).filter(|(x, r)| x.z < 1.05 * **r).count();
    let second = p.pos().iter().zip(p.radius()).filter(|(x, r)| x.z >= 1.05 * **r && x.z < 3.0 * **r).count();
    println!();
    println!(
        "after {:.0} ns ({} steps, {:.2} s wall, {:.0} ns/particle-step):",
        run.time * 1e9,
        run.steps,
        secs,
        secs * 1e9 / (run.steps as f64 * p.len() as f64)
    );
    println!("  {on} of {} spheres rest on the substrate, {second} sit on top of others", p.len());
    println!(
        "  {} sphere–sphere contacts, {} sphere–substrate contacts",
        sim.stats().contacts,
        sim.stats().wall_contacts
    );
    let t_kin = 2.0 * p.kinetic_energy_translational() / (3.0 * p.len() as f64 * dryfilm::units::BOLTZMANN);
    println!("  largest overlap {:.2e} of a radius", sim.stats().max_overlap_ratio);
    println!(
        "  kinetic temperature {t_kin:.0} K vs solvent {:.2} K: resting spheres run cooler because the contacts'",
        solvent.temperature
    );
    println!("  Voigt damping dissipates without a matching noise (as in the paper's model)");
    Ok(())
}
