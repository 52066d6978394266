//! The capillary laws inside the full engine: the interface height and h/d
//! reach observers and the stop condition, and a sphere captured by the
//! vertical capillary force follows a falling interface with the lag that
//! drag and the linearised capillary spring predict (a second method next to
//! the capillary crate's own overdamped loop).

use dryfilm::capillary::CapillaryParams;
use dryfilm::prelude::*;
use std::sync::{Arc, Mutex};

#[test]
fn captured_sphere_follows_the_falling_interface_with_the_predicted_lag() {
    let r = nm(25.0);
    let v = 1.0; // interface speed [m/s]
    let law = ConstantEvaporation::new(nm(150.0), v).unwrap();
    let params = CapillaryParams::paper();
    let z0 = params.capture_height(nm(150.0), r);
    let domain = Domain::film(um(0.5), um(0.5)).unwrap();
    let mut p = Particles::new();
    p.push_sphere(Vec3::new(nm(100.0), nm(100.0), z0), r, &Material::silica(), 0).unwrap();
    let mut sim = Scene::new(p, domain)
        .body(VerticalCapillary::new(params))
        .interface(law)
        .integrator(Baoab::new(Langevin::paper().without_noise()))
        .dt(ns(0.01))
        .build()
        .unwrap();

    // Stop condition on h/d, seen by observers too: h/d = 2 at t = 50 ns (step 5000).
    let seen = Arc::new(Mutex::new(Vec::new()));
    let s2 = seen.clone();
    sim.observe_every(1000, move |f: &Frame<'_>| {
        s2.lock().unwrap().push((f.time, f.h_over_d()));
        Ok(())
    });
    let run = sim.run_until(|f| f.h_over_d() <= 2.0 + 1e-9).unwrap();
    assert_eq!(run.steps, 5000);
    for &(t, hd) in seen.lock().unwrap().iter() {
        assert!((hd - (nm(150.0) - v * t) / nm(50.0)).abs() < 1e-9, "observer h/d {hd} at t = {t}");
    }

    // Linearised spring k = −dF_z/dz at the capture point, by central differences of F_z = −2πγQ.
    let h = nm(100.0);
    let zc = params.capture_height(h, r);
    let force = |z: f64| -2.0 * std::f64::consts::PI * params.surface_tension() * params.charge(h, z, r);
    let dz = 1e-3 * r;
    let k = -(force(zc + dz) - force(zc - dz)) / (2.0 * dz);
    let xi = Solvent::water_20c().stokes_drag(r);
    let lag_expected = xi * v / k;
    let z = sim.particles().pos()[0].z;
    // The sphere trails above the capture point: the net capillary force −k(z − z_c) must pull it
    // down against the drag ξv.
    let lag = z - zc;
    assert!(lag_expected > 0.02 * r, "lag must be resolvable: {lag_expected:e}");
    assert!((lag / lag_expected - 1.0).abs() < 0.05, "lag {lag:e} m vs predicted {lag_expected:e} m");
}
