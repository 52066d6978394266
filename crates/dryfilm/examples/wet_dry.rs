//! How often the spheres of a drying scene change between wet and dry.
//!
//! Runs a scene file (as `dryfilm config … > scene.toml` writes it) to its
//! end, once per re-wetting depth given, and prints per depth: the total
//! number of wet/dry changes, how many spheres ever changed, the largest
//! count of one sphere, the median kinetic temperature over the late phase
//! (h/d ≤ 1) and the number of steps sampled hotter than 1000 K there
//! (one sample every 100 steps), the final layer counts, and how many of
//! the lateral capillary force's evaluations searched afresh.
//!
//! Run: `cargo run --release -p dryfilm --example wet_dry -- scene.toml 0 0.5 1 2`
//! (the depths in nm; docs/physics.md, "Dry spheres", has the figures).
//! With `DRYFILM_DT_WARN=1` a time step beyond the advisor's stability
//! threshold runs with a warning instead of being refused (to measure what
//! the advisor refuses).
use dryfilm::analysis::{assign_layers, LayerOptions};
use dryfilm::integrate::advisor::DtPolicy;
use dryfilm::io::scene::SceneFile;
use dryfilm::prelude::*;
use dryfilm::units::BOLTZMANN;
use std::collections::HashMap;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((path, depths)) = args.split_first() else {
        eprintln!("usage: wet_dry SCENE.toml DEPTH_NM [DEPTH_NM …]");
        std::process::exit(2);
    };
    let file = SceneFile::load(path)?;
    println!("depth_nm changes spheres_changed max_per_sphere median_T_late_K samples_over_1000K layer1 layer2 layer3+ suspended lateral_searches");
    for d in depths {
        let depth: f64 = d.parse().map_err(|_| Error::invalid("depth [nm]", f64::NAN, "a number"))?;
        let mut scene = FilmScene::from_file(&file)?.rewet_depth(nm(depth)).threads(1);
        if std::env::var_os("DRYFILM_DT_WARN").is_some() {
            scene = scene.check_dt(dryfilm::scenes::advisor_input(&file)?, DtPolicy::Warn);
        }
        let mut sim = scene.build()?;
        let end = file.end_time().unwrap_or(f64::INFINITY);
        let stop = file.run.stop_at_h_over_d;
        let mut per: HashMap<u32, usize> = HashMap::new();
        let mut was: HashMap<u32, bool> =
            sim.particles().ids().iter().zip(sim.tags()).map(|(&i, t)| (i, t.is_dry())).collect();
        let (mut changes, mut temps, mut hot) = (0usize, Vec::new(), 0usize);
        while sim.time() < end * (1.0 - 1e-12) && stop.is_none_or(|x| sim.h_over_d() > x) {
            sim.step()?;
            changes += sim.stats().wet_dry_changes;
            if sim.stats().wet_dry_changes > 0 {
                for (i, t) in sim.particles().ids().iter().zip(sim.tags()) {
                    let w = was.entry(*i).or_insert(false);
                    if *w != t.is_dry() {
                        *per.entry(*i).or_insert(0) += 1;
                        *w = t.is_dry();
                    }
                }
            }
            if sim.step_count() % 100 == 0 && sim.h_over_d() <= 1.0 {
                let p = sim.particles();
                let t = 2.0 * p.kinetic_energy_translational() / (3.0 * p.len() as f64 * BOLTZMANN);
                hot += usize::from(t > 1000.0);
                temps.push(t);
            }
        }
        temps.sort_by(f64::total_cmp);
        let median = temps.get(temps.len() / 2).copied().unwrap_or(f64::NAN);
        let p = sim.particles();
        let l = assign_layers(p.pos(), p.radius(), &file.domain()?, &LayerOptions::default())?;
        let count = |k: usize| l.layers.get(k).map_or(0, |x| x.len());
        let upper: usize = l.layers.iter().skip(2).map(Vec::len).sum();
        let searches = sim.laws().many.as_ref().map_or(0, |lat| lat.rebuilds());
        println!(
            "{depth} {changes} {} {} {median:.0} {hot} {} {} {upper} {} {searches}",
            per.len(),
            per.values().max().copied().unwrap_or(0),
            count(0),
            count(1),
            l.suspended.len()
        );
    }
    Ok(())
}
