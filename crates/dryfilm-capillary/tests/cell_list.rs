//! The benchmark's cell list keeps the `NeighbourQuery` contract and gives
//! the same lateral forces as the brute-force query.

mod common;

#[path = "../benches/support/cell_list.rs"]
mod cell_list;

use cell_list::{jittered_hex, CellList};
use common::*;
use dryfilm_capillary::LateralCapillary;
use dryfilm_core::NeighbourQuery;

#[test]
fn cell_list_matches_brute_force() {
    for (side, cell) in [(12usize, 2.04 * R), (9, 2.5 * R), (16, 7.0 * R), (5, 1.0 * R)] {
        let (p, d) = jittered_hex(side, side, R, 2.04 * R, 0.015 * R, 5);
        let list = CellList::new(&p, &d, cell);
        let q = list.query(&p, &d);
        let n = p.len();
        // contract: every particle once; ring k within [(k−1) w, ...); all within k w in rings ≤ k
        let w = q.ring_width();
        for i in (0..n).step_by(5) {
            let mut seen = vec![usize::MAX; n];
            let mut ring = 0;
            while q.for_each_in_ring(i, ring, |j, dd| {
                assert_eq!(seen[j], usize::MAX, "particle {j} twice");
                seen[j] = ring;
                let rho = dd.truncate().length();
                assert!(ring == 0 || rho >= (ring as f64 - 1.0) * w * (1.0 - 1e-12));
            }) {
                ring += 1;
            }
            for (j, &k) in seen.iter().enumerate() {
                if j != i {
                    assert_ne!(k, usize::MAX, "particle {j} never seen");
                    let rho = d.min_image(p.pos()[j] - p.pos()[i]).truncate().length();
                    assert!(rho > (k as f64 - 1.0) * w * (1.0 - 1e-12));
                    assert!(k as f64 <= (rho / w * (1.0 + 1e-12)).ceil(), "within k w but in a later ring");
                }
            }
        }
        let mut law = LateralCapillary::paper();
        let fc = forces_with(&mut law, &p, &d, R, &q);
        let fb = forces(&mut law, &p, &d, R, 2.0 * R);
        let scale = max_norm(&fb);
        assert!(scale > 0.0);
        for i in 0..n {
            assert!((fc[i] - fb[i]).length() <= 1e-12 * scale, "{side}/{cell}: {} vs {}", fc[i], fb[i]);
        }
    }
}

/// The fresh search runs in blocks of spheres, in parallel inside a rayon
/// pool: the forces must be bitwise those of the serial search (same pair
/// order), for any pool size, with and without missing sites.
#[test]
fn parallel_search_is_bitwise_the_serial_search() {
    use dryfilm_core::{Force, SystemView, Vec3};
    let (full, d) = jittered_hex(24, 24, R, 2.04 * R, 0.015 * R, 11);
    // a sparse layer too (every third site empty): long searches, unequal blocks
    let mut sparse = dryfilm_core::Particles::with_capacity(full.len());
    for (k, x) in full.pos().iter().enumerate() {
        if k % 3 != 1 {
            sparse.push_sphere(*x, R, &dryfilm_core::Material::silica(), 0).unwrap();
        }
    }
    for p in [&full, &sparse] {
        let list = CellList::new(p, &d, 2.04 * R);
        let q = list.query(p, &d);
        let env = env(R);
        let sys = SystemView { particles: p, domain: &d, env: &env };
        let run = |threads: Option<usize>| -> (Vec<u64>, dryfilm_capillary::LateralStats) {
            let mut law = LateralCapillary::paper();
            let mut f = vec![Vec3::ZERO; p.len()];
            let mut t = vec![Vec3::ZERO; p.len()];
            match threads {
                None => law.accumulate(&sys, &q, &mut f, &mut t).unwrap(),
                Some(k) => rayon::ThreadPoolBuilder::new()
                    .num_threads(k)
                    .build()
                    .unwrap()
                    .install(|| law.accumulate(&sys, &q, &mut f, &mut t))
                    .unwrap(),
            }
            (f.iter().flat_map(|v| [v.x, v.y, v.z]).map(f64::to_bits).collect(), law.stats())
        };
        let (serial, s0) = run(None);
        assert!(s0.protruding > 64, "needs several blocks: {}", s0.protruding);
        assert!(serial.iter().any(|&b| b != 0));
        for k in [1, 2, 3, 8] {
            let (par, s) = run(Some(k));
            assert_eq!(par, serial, "{k} threads");
            assert_eq!(s, s0, "{k} threads: statistics");
        }
    }
}
