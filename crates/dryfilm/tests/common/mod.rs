//! The small late-phase scene that the engine's integration tests share:
//! the paper's physics ([`scenes::build`] of the `paper-monolayer` preset,
//! every force on: contact with MDR springs, DLVO on the radial fast path,
//! vertical and lateral capillary forces with the preset's visibility-list
//! reuse δ_β = 0.02 r, wall laws, Brownian noise) in a small box at
//! h/d = 0.8, where every sphere protrudes, the lateral force serves most
//! steps from its cached visibility list, and spheres are in contact.
#![allow(dead_code)]

use dryfilm::io::SceneFile;
use dryfilm::scenes::{self, FilmSim};

/// 40 spheres (d = 50 nm) in a 0.4 µm box, placed in a 55 nm film that
/// drains to 40 nm (h/d = 0.8) within the first 500 steps and stays there.
pub fn scene(threads: usize) -> SceneFile {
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
    s.run.threads = threads;
    s
}

/// Every f64 of the state as bits (positions, velocities, angular velocities, forces).
pub fn bits(sim: &FilmSim) -> Vec<u64> {
    let p = sim.particles();
    p.pos()
        .iter()
        .chain(p.vel())
        .chain(p.omega())
        .chain(sim.forces())
        .chain(sim.torques())
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
        .collect()
}

/// The preset's lateral capillary force.
pub fn lateral(sim: &FilmSim) -> &dryfilm::capillary::LateralCapillary {
    sim.laws().many.as_ref().expect("the preset has the lateral force")
}
