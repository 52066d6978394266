//! The io writers as observers of a running simulation.

use dryfilm::io::{read_csv, read_xyz, DryingCsv, XyzOptions, XyzWriter};
use dryfilm::prelude::*;

#[test]
fn xyz_and_csv_observers_record_the_run() {
    let dir = std::env::temp_dir().join(format!("dryfilm-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let domain = Domain::film(um(0.5), um(0.5)).unwrap();
    let p = FilmPacking::monodisperse(30, nm(25.0), nm(150.0)).seed(4).place(&domain, &Material::silica()).unwrap();
    let mut sim = Scene::new(p, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .body(VerticalCapillary::paper())
        .interface(ConstantEvaporation::new(nm(150.0), 1.0).unwrap())
        .integrator(Baoab::new(Langevin::paper()))
        .dt(ns(0.01))
        .build()
        .unwrap();
    sim.observe_every(100, XyzWriter::create(dir.join("traj.xyz"), XyzOptions::default()).unwrap());
    sim.observe_every(100, DryingCsv::create(dir.join("series.csv"), 2).unwrap());
    sim.run_steps(1000).unwrap();

    // Frames at steps 0, 100, …, 1000: 11 of them, the last equal to the final state.
    let frames = read_xyz(dir.join("traj.xyz")).unwrap();
    assert_eq!(frames.len(), 11);
    let last = frames.last().unwrap();
    let p = sim.particles();
    assert_eq!(last.len(), p.len());
    assert_eq!(last.step, Some(1000));
    let ids = last.id.as_ref().expect("ids are written");
    for k in 0..p.len() {
        let j = ids.iter().position(|&i| i == p.ids()[k]).unwrap();
        let (a, b) = (p.pos()[k], last.pos[j]);
        assert!((a - b).length() <= 1e-12 * a.length(), "{a} vs {b}");
    }
    // The CSV has one row per observation and h follows the interface law.
    let series = read_csv(dir.join("series.csv")).unwrap();
    assert_eq!(series.rows.len(), 11);
    let (ti, hi) = (series.column("t_s").unwrap(), series.column("h_m").unwrap());
    for (t, h) in ti.iter().zip(hi) {
        assert!((h - (nm(150.0) - t)).abs() < 1e-15, "h({t}) = {h}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
