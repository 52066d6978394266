//! Prints the time-step advisor's report for the paper's defaults and the
//! cost of one integrator step per particle for every scheme.
//!
//! `cargo run -p dryfilm-integrate --release --example integrators`

use dryfilm_core::{Material, Particles, Vec3};
use dryfilm_integrate::advisor::{advise_scheme, AdvisorInput, DtPolicy};
use dryfilm_integrate::noise::gaussian3;
use dryfilm_integrate::{AnyIntegrator, Integrator, Langevin, Scheme, StepContext};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let input = AdvisorInput::paper();
    for scheme in Scheme::ALL {
        let rep = advise_scheme(&input, scheme, Langevin::paper())?;
        println!("{rep}");
        for w in rep.check(1e-11, DtPolicy::Warn)? {
            println!("  [dt = 0.01 ns] {w}");
        }
        println!();
    }
    // cost of the noise generator
    let calls = 10_000_000u64;
    let start = Instant::now();
    let mut acc = 0.0;
    for i in 0..calls {
        let g = gaussian3(1, (i % 4096) as u32, i / 4096, 0);
        acc += g.x + g.y + g.z;
    }
    println!(
        "noise::gaussian3: {:.1} ns per call (checksum {acc:.3})",
        start.elapsed().as_secs_f64() * 1e9 / calls as f64
    );
    // cost per particle-step: the paper's 1683 spheres, noise and rotation on
    let n = 1683;
    let steps = 2000;
    println!("cost of advance + finish per particle-step (N = {n}, {steps} steps, rotational on):");
    for scheme in Scheme::ALL {
        for parallel in [false, true] {
            let mut p = Particles::with_capacity(n);
            for _ in 0..n {
                p.push_sphere(Vec3::ZERO, 25e-9, &Material::silica(), 0)?;
            }
            let f = vec![Vec3::new(1e-12, 0.0, 0.0); n];
            let t = vec![Vec3::ZERO; n];
            let mut integ = AnyIntegrator::try_new(scheme, Langevin::recommended())?;
            let start = Instant::now();
            for s in 0..steps {
                let ctx = StepContext::new(1e-11, s, 1, parallel)?;
                integ.advance(p.kinematics_mut(), &f, &t, &ctx);
                integ.finish(p.kinematics_mut(), &f, &t, &ctx);
            }
            let ns = start.elapsed().as_secs_f64() * 1e9 / (n as f64 * steps as f64);
            println!(
                "  {:20} {:8}: {ns:6.1} ns (threads: {})",
                scheme.name(),
                if parallel { "parallel" } else { "serial" },
                if parallel { rayon::current_num_threads() } else { 1 }
            );
        }
    }
    Ok(())
}
