//! Timing harness of the initial placement ([`FilmPacking`]): the paper
//! monolayer's recipe (50 nm spheres in a 150 nm film at coverage ratio 1,
//! 841 spheres per 1.35 µm square) in a square box of the given width,
//! with the given number of hard-sphere Monte Carlo sweeps.
//!
//! ```sh
//! cargo run --release -p dryfilm --example placement -- 14.7 20
//! ```
//!
//! Prints the wall time, the Monte Carlo moves per second and a digest of
//! the positions' bits, so that two builds can be compared side by side and
//! checked for the same packing.

use dryfilm::core::units::{nm, um};
use dryfilm::core::Domain;
use dryfilm::FilmPacking;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let width_um: f64 = args.first().map_or(Ok(1.35), |s| s.parse())?;
    let sweeps: usize = args.get(1).map_or(Ok(500), |s| s.parse())?;
    // coverage ratio 1: 841 spheres per (1.35 µm)², as the paper's box
    let n = (841.0 * (width_um / 1.35).powi(2)).round() as usize;
    let domain = Domain::film(um(width_um), um(width_um))?;
    let pack = FilmPacking::monodisperse(n, nm(25.0), nm(150.0)).seed(1).sweeps(sweeps);
    let t0 = Instant::now();
    let pos = pack.positions(&domain)?;
    let wall = t0.elapsed().as_secs_f64();
    let mut h = DefaultHasher::new();
    for p in &pos {
        (p.x.to_bits(), p.y.to_bits(), p.z.to_bits()).hash(&mut h);
    }
    let moves = (n * sweeps) as f64;
    println!(
        "box {width_um} um, N = {n}, {sweeps} sweeps: {wall:.3} s, {:.3} us per move ({:.3e} moves/s), digest {:016x}",
        wall / moves * 1e6,
        moves / wall,
        h.finish()
    );
    Ok(())
}
