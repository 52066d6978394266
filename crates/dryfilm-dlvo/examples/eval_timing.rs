//! Rough cost of one evaluation of each DLVO law [ns per call].
//!
//! `cargo run -p dryfilm-dlvo --release --example eval_timing`
//!
//! Evaluates each law on 4096 pre-built geometries (50 nm spheres, gaps
//! spread over −1…80 nm so that some lie beyond the cutoff, random
//! directions) and reports the best of several passes. Not a substitute for
//! the criterion benches of the fused engine loop (benches/ in the root).

use dryfilm_core::{Body, PairForce, PairGeom, Vec3, WallForce, WallGeom};
use dryfilm_dlvo::*;
use std::hint::black_box;
use std::time::Instant;

fn lcg(state: &mut u64) -> f64 {
    *state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

fn time_pair<P: PairForce<History = H>, H: Default>(name: &str, law: &P, geoms: &[PairGeom]) {
    let passes = 200;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        let mut acc = Vec3::ZERO;
        for _ in 0..passes {
            for g in geoms {
                acc += law.eval(black_box(g), &mut H::default(), 0.0).force;
            }
        }
        black_box(acc);
        best = best.min(t.elapsed().as_secs_f64() / (passes * geoms.len()) as f64);
    }
    println!("{name:<40} {:>7.2} ns/call", best * 1e9);
}

fn time_wall<W: WallForce<History = H>, H: Default>(name: &str, law: &W, geoms: &[WallGeom]) {
    let passes = 200;
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        let mut acc = Vec3::ZERO;
        for _ in 0..passes {
            for g in geoms {
                acc += law.eval(black_box(g), &mut H::default(), 0.0).force;
            }
        }
        black_box(acc);
        best = best.min(t.elapsed().as_secs_f64() / (passes * geoms.len()) as f64);
    }
    println!("{name:<40} {:>7.2} ns/call", best * 1e9);
}

fn main() {
    let r = 25e-9;
    let b = Body { radius: r, mass: 2200.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r, ..Body::default() };
    let mut s = 0x1234_5678u64;
    let mut pairs = Vec::new();
    let mut walls = Vec::new();
    for _ in 0..4096 {
        let gap = -1e-9 + 81e-9 * lcg(&mut s);
        let n = Vec3::new(lcg(&mut s) - 0.5, lcg(&mut s) - 0.5, lcg(&mut s) - 0.5).normalize_or(Vec3::X);
        pairs.push(PairGeom::new(n * (2.0 * r + gap), b, b));
        walls.push(WallGeom::new(Vec3::new(lcg(&mut s), lcg(&mut s), 1e-6 * (r + gap)), b));
    }
    // only the geometries within the double layer's cutoff (what a Verlet list would hand the law)
    let inside: Vec<PairGeom> = pairs.iter().copied().filter(|g| g.gap <= DoubleLayer::paper().cutoff()).collect();
    println!("{} pair geometries, {} within the double-layer cutoff", pairs.len(), inside.len());
    time_pair("DoubleLayer (paper)", &DoubleLayer::paper(), &inside);
    time_pair("VanDerWaals small gap", &VanDerWaals::paper(), &inside);
    time_pair("VanDerWaals Hamaker", &VanDerWaals::paper().with_form(VdwForm::Hamaker), &inside);
    time_pair("Dlvo = (DoubleLayer, VanDerWaals)", &paper_pair(), &inside);
    time_pair("Dlvo, mixed gaps incl. beyond cutoff", &paper_pair(), &pairs);
    let walls: Vec<WallGeom> =
        walls.iter().map(|w| WallGeom::new(Vec3::new(w.pos.x, w.pos.y, w.pos.z * 1e6), w.body)).collect();
    time_wall("DoubleLayerWall (paper)", &DoubleLayerWall::paper(), &walls);
    time_wall("VanDerWaalsWall small gap", &VanDerWaalsWall::paper(), &walls);
    time_wall("DlvoWall", &paper_wall(), &walls);
}
