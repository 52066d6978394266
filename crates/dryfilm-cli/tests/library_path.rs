//! `dryfilm run` follows the library's path: the binary advances in
//! segments of the restart grid (1000 steps here) and passes through a
//! checkpoint at each grid point; its final state must be, bit for bit,
//! that of the same scene built with `dryfilm::scenes::build` and stepped
//! directly with `Simulation::run_to_time` (the independent expectation: a
//! library user's uninterrupted run, which never takes a checkpoint).
//!
//! The scene has every force of the paper's physics on, with the lateral
//! capillary force active (h/d = 0.8: every sphere protrudes) and its
//! visibility-list reuse on (the preset's δ_β = 0.02 r), and contacts.

use dryfilm::io::{CheckpointFile, SceneFile};
use dryfilm::scenes::{self, FilmCheckpoint};
use std::path::PathBuf;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_dryfilm");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dryfilm-library-path-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 40 spheres (d = 50 nm) in a 0.4 µm box, placed in a 55 nm film that
/// drains to 40 nm (h/d = 0.8) within 500 steps and stays there; 4500
/// steps (four grid points), few outputs.
fn scene() -> SceneFile {
    let mut s = scenes::preset("paper-monolayer").unwrap();
    s.domain.lx_nm = 400.0;
    s.domain.ly_nm = 400.0;
    let r = s.particles.random.as_mut().unwrap();
    r.count = 40;
    r.film_thickness_nm = 55.0;
    s.interface = dryfilm::io::scene::InterfaceSection {
        constant_rate: None,
        tabulated: Some(dryfilm::io::scene::Tabulated { points_us_nm: vec![[0.0, 55.0], [0.005, 40.0]] }),
    };
    s.run.end_time_us = Some(0.045);
    s.output.xyz_every = 0;
    s.output.csv_every = 500;
    s.output.snapshot_h_over_d = Vec::new();
    s
}

fn bits(p: &dryfilm::Particles) -> Vec<u64> {
    p.pos().iter().chain(p.vel()).chain(p.omega()).flat_map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]).collect()
}

#[test]
fn dryfilm_run_ends_where_the_library_run_ends() {
    let dir = tmp("run");
    let s = scene();
    let path = dir.join("scene.toml");
    s.save(&path).unwrap();
    let out = dir.join("out");
    let o =
        Command::new(BIN).args(["run", "-q", "--out"]).arg(&out).arg(&path).output().expect("the dryfilm binary runs");
    assert!(o.status.success(), "dryfilm run failed: {}", String::from_utf8_lossy(&o.stderr));
    let c = FilmCheckpoint::read(out.join("checkpoint.bin")).unwrap();
    assert_eq!(c.step, 4500);

    let mut sim = scenes::build(&s).unwrap();
    sim.run_to_time(s.end_time().unwrap()).unwrap();
    assert_eq!(sim.step_count(), 4500);
    let lat = sim.laws().many.as_ref().unwrap();
    assert!(lat.stats().protruding >= 2 && lat.rebuilds() < lat.evaluations() / 2, "{:?}", lat.stats());
    assert!(sim.stats().contacts > 0, "{:?}", sim.stats());
    assert!(
        bits(&c.particles) == bits(sim.particles()),
        "dryfilm run's final state differs from the library's run of the same scene"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
