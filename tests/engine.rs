//! Cross-crate behaviour of the simulation engine: determinism across thread
//! counts, dt = 0, jammed starts, instability reports, observers.

use dryfilm::prelude::*;
use std::sync::{Arc, Mutex};

fn settling_scene(
    n: usize,
    threads: usize,
    seed: u64,
) -> Simulation<Forces<HertzMindlin, (), HertzMindlinWall, UniformForce>, Baoab> {
    let domain = Domain::film(um(0.8), um(0.8)).unwrap();
    let particles = FilmPacking::monodisperse(n, nm(25.0), nm(150.0))
        .seed(11)
        .sweeps(50)
        .place(&domain, &Material::silica())
        .unwrap();
    Scene::new(particles, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .body(UniformForce::Force(Vec3::new(0.0, 0.0, -0.5e-9)))
        .integrator(Baoab::new(Langevin::paper()))
        .dt(ns(0.01))
        .seed(seed)
        .threads(threads)
        .build()
        .unwrap()
}

/// Same scene and seed give bit-identical trajectories for 1 and 2 threads,
/// through contacts, wall contacts, noise and Verlet rebuilds.
#[test]
fn bit_identical_for_one_and_two_threads() {
    let mut a = settling_scene(200, 1, 5);
    let mut b = settling_scene(200, 2, 5);
    a.run_steps(6000).unwrap();
    b.run_steps(6000).unwrap();
    assert!(a.stats().contacts + a.stats().wall_contacts > 50, "scene must exercise contacts: {:?}", a.stats());
    assert!(a.neighbour_rebuilds() > 1);
    assert_eq!(a.particles().pos(), b.particles().pos());
    assert_eq!(a.particles().vel(), b.particles().vel());
    assert_eq!(a.particles().omega(), b.particles().omega());
    // A different noise seed gives a different trajectory (the test can fail).
    let mut c = settling_scene(200, 1, 6);
    c.run_steps(100).unwrap();
    let mut a2 = settling_scene(200, 1, 5);
    a2.run_steps(100).unwrap();
    assert_ne!(a2.particles().pos(), c.particles().pos());
}

/// dt = 0 leaves the state exactly unchanged and finite.
#[test]
fn zero_dt_leaves_state_unchanged() {
    let domain = Domain::film(um(0.5), um(0.5)).unwrap();
    let particles =
        FilmPacking::monodisperse(40, nm(25.0), nm(100.0)).seed(2).place(&domain, &Material::silica()).unwrap();
    let before = particles.clone();
    let mut sim = Scene::new(particles, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .integrator(Baoab::new(Langevin::paper()))
        .dt(0.0)
        .build()
        .unwrap();
    sim.run_steps(10).unwrap();
    // Storage may have been sorted by cell: compare sphere by sphere through the ids.
    let after = sim.particles();
    for (k, &id) in after.ids().iter().enumerate() {
        let j = before.index_of(id).unwrap();
        assert_eq!(after.pos()[k], before.pos()[j]);
        assert_eq!(after.vel()[k], before.vel()[j]);
        assert_eq!(after.omega()[k], before.omega()[j]);
    }
    assert_eq!(sim.time(), 0.0);
}

/// A jammed start (every neighbour overlapping by 5 % of a radius) relaxes
/// without producing NaN, and the overlap falls.
#[test]
fn jammed_start_stays_finite() {
    let r = nm(25.0);
    let s = 1.9 * r; // centre spacing: overlap 0.1 r per neighbour pair
    let domain = Domain::film(6.0 * s, 6.0 * s).unwrap();
    let mut p = Particles::new();
    for ix in 0..6 {
        for iy in 0..6 {
            for iz in 0..2 {
                p.push_sphere(
                    Vec3::new(ix as f64 * s, iy as f64 * s, 0.95 * r + iz as f64 * s),
                    r,
                    &Material::silica(),
                    0,
                )
                .unwrap();
            }
        }
    }
    let mut sim = Scene::new(p, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .integrator(Baoab::new(Langevin::paper()))
        .dt(ns(0.001))
        .max_overlap_ratio(0.5)
        // jammed on purpose: the initial-state checks would refuse the overlaps
        .start_checks(false)
        .build()
        .unwrap();
    let start = sim.stats().max_overlap_ratio;
    assert!((start - 0.1).abs() < 1e-9, "initial overlap ratio {start}");
    sim.run_steps(2000).unwrap();
    for (x, v) in sim.particles().pos().iter().zip(sim.particles().vel()) {
        assert!(x.is_finite() && v.is_finite());
    }
    assert!(sim.stats().max_overlap_ratio < start);
}

/// A far too large time step is caught: the run stops with an
/// `Error::Unstable` naming step, particle and quantity, and observers that
/// wrote frames keep them (they are finished on the error path).
#[test]
fn instability_is_reported_and_observers_are_finished() {
    let r = nm(25.0);
    let domain = Domain::film(nm(400.0), nm(400.0)).unwrap();
    let mut p = Particles::new();
    p.push_sphere(Vec3::new(nm(100.0), nm(100.0), r), r, &Material::silica(), 0).unwrap();
    p.push_sphere(Vec3::new(nm(100.0) + 2.0 * r, nm(100.0), r), r, &Material::silica(), 0).unwrap();
    let mut sim = Scene::new(p, domain)
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .body(UniformForce::Force(Vec3::new(0.0, 0.0, -1e-8)))
        .integrator(ExplicitEuler::new(Langevin::paper()))
        .dt(ns(1.0))
        .build()
        .unwrap();
    let log = Arc::new(Mutex::new((0usize, false)));
    struct Log(Arc<Mutex<(usize, bool)>>);
    impl Observer for Log {
        fn observe(&mut self, _f: &Frame<'_>) -> Result<()> {
            self.0.lock().unwrap().0 += 1;
            Ok(())
        }
        fn finish(&mut self, _f: &Frame<'_>) -> Result<()> {
            self.0.lock().unwrap().1 = true;
            Ok(())
        }
    }
    sim.observe_every(1, Log(log.clone()));
    let err = sim.run_steps(10_000).unwrap_err();
    match err {
        Error::Unstable { step, particle, quantity, suggested_dt, .. } => {
            assert!(step > 0 && step < 10_000);
            assert!(particle < 2);
            assert!(!quantity.is_empty());
            assert!(suggested_dt < ns(1.0));
        }
        e => panic!("expected Unstable, got {e}"),
    }
    let (frames, finished) = *log.lock().unwrap();
    assert!(frames >= 1 && finished);
}

/// Observers run at the start, every N steps and at the end; run_to_time
/// stops on the requested time.
#[test]
fn observers_and_stop_conditions() {
    let mut sim = settling_scene(20, 1, 1);
    let seen = Arc::new(Mutex::new(Vec::new()));
    let s2 = seen.clone();
    sim.observe_every(10, move |f: &Frame<'_>| {
        s2.lock().unwrap().push(f.step);
        Ok(())
    });
    let run = sim.run_to_time(ns(0.253)).unwrap();
    assert_eq!(run.steps, 25, "0.253 ns at 0.01 ns: the nearest step is the 25th");
    assert_eq!(*seen.lock().unwrap(), vec![0, 10, 20, 25]);
}

/// The time-step advisor guards the scene: a dt far beyond the stability
/// limit of a damped contact is refused under `DtPolicy::Error`, and the
/// paper's dt = 0.01 ns passes with a warning because it exceeds 0.2 T_R
/// (Rayleigh time T_R = π r √(ρ/G) / (0.1631 ν + 0.8766), computed here).
#[test]
fn advisor_checks_dt_at_build() {
    use dryfilm::integrate::advisor::{AdvisorInput, DtPolicy};
    let make = |dt: f64| {
        let domain = Domain::film(um(0.4), um(0.4)).unwrap();
        let p = FilmPacking::monodisperse(10, nm(25.0), nm(100.0)).place(&domain, &Material::silica()).unwrap();
        Scene::new(p, domain)
            .pair(HertzMindlin::paper())
            .integrator(ExplicitEuler::new(Langevin::paper()))
            .dt(dt)
            .check_dt(AdvisorInput::paper(), DtPolicy::Error)
            .build()
    };
    assert!(matches!(make(ns(1.0)), Err(Error::TimeStep { .. })));
    let sim = make(ns(0.01)).unwrap();
    let m = Material::silica();
    let t_r =
        std::f64::consts::PI * nm(25.0) * (m.density / m.shear_modulus()).sqrt() / (0.1631 * m.poisson_ratio + 0.8766);
    assert!(ns(0.01) > 0.2 * t_r);
    assert!(sim.warnings().iter().any(|w| w.contains("Rayleigh")), "{:?}", sim.warnings());
}

/// A run restarted from a checkpoint (written to disk and read back)
/// continues bit-identically: contact histories, wall histories, noise
/// counter, storage order and forces all survive.
#[test]
fn checkpoint_restart_continues_bit_identically() {
    let dir = std::env::temp_dir().join(format!("dryfilm-ckpt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("state.ckpt");
    let mut a = settling_scene(150, 1, 9);
    a.run_steps(2500).unwrap();
    a.write_checkpoint(&path).unwrap();
    assert!(a.stats().contacts > 0, "the checkpoint must carry contact histories");
    a.run_steps(2500).unwrap();

    let mut b = settling_scene(150, 2, 9);
    let c = dryfilm::io::checkpoint::Checkpoint::read(&path).unwrap();
    assert!(!c.pair_histories.is_empty());
    b.restore(&c).unwrap();
    assert_eq!(b.step_count(), 2500);
    b.run_steps(2500).unwrap();
    assert_eq!(a.particles(), b.particles());
    assert_eq!(a.time(), b.time());
    // A checkpoint of another force set cannot be read as this one's, and a
    // scene with another box refuses it.
    assert!(dryfilm::io::checkpoint::Checkpoint::<(), ()>::read(&path).is_err());
    let mut other = Scene::new(Particles::new(), Domain::film(um(1.0), um(1.0)).unwrap())
        .pair(HertzMindlin::paper())
        .wall(HertzMindlinWall::paper())
        .body(UniformForce::Force(Vec3::ZERO))
        .integrator(Baoab::new(Langevin::paper()))
        .build()
        .unwrap();
    assert!(matches!(other.restore(&c), Err(Error::Mismatch { what: "checkpoint domain", .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The same with the lateral capillary force reusing its visibility list
/// between fresh searches: the list travels in the checkpoint, so the
/// restored run takes the same decisions as the one that took it
/// (crates/dryfilm/tests/restart_lossless.rs also compares with a run that
/// never took a checkpoint).
#[test]
fn checkpoint_restart_with_cached_visibility_lists() {
    let make = || {
        let r = nm(25.0);
        let domain = Domain::film(um(0.6), um(0.6)).unwrap();
        let mut p = Particles::new();
        for k in 0..60 {
            let (x, y) = ((k % 8) as f64 * 2.9 * r + 0.3 * r * (k / 8) as f64, (k / 8) as f64 * 2.9 * r);
            p.push_sphere(Vec3::new(x, y, r), r, &Material::silica(), 0).unwrap();
        }
        Scene::new(p, domain)
            .pair(HertzMindlin::paper())
            .wall(HertzMindlinWall::paper())
            .body(VerticalCapillary::paper())
            .force(LateralCapillary::paper().with_rebuild_threshold(0.02).unwrap())
            .interface(|_t: f64| 0.625 * nm(50.0))
            .integrator(Baoab::new(Langevin::paper()))
            .dt(ns(0.01))
            .seed(3)
            .build()
            .unwrap()
    };
    let mut a = make();
    a.run_steps(700).unwrap();
    let c = a.checkpoint();
    a.run_steps(700).unwrap();
    let mut b = make();
    b.restore(&c).unwrap();
    b.run_steps(700).unwrap();
    assert_eq!(a.particles(), b.particles());
    // The lateral force acted (the spheres moved towards each other).
    let moved = a.particles().pos().iter().zip(c.particles.pos()).map(|(x, y)| (*x - *y).length()).fold(0.0, f64::max);
    assert!(moved > 0.0);
}
