//! Property tests of `GridQuery` (the `NeighbourQuery` the grid implements)
//! against brute-force minimum-image enumeration.

mod common;

use common::*;
use dryfilm_core::{BruteForceQuery, NeighbourQuery, Vec3};
use dryfilm_grid::{spatial_order, CellGrid};
use proptest::prelude::*;

#[derive(Debug, Clone)]
struct Scene {
    seed: u64,
    n: usize,
    film: bool,
    l: [f64; 3],
    /// Cell size relative to the shortest period: from many cells down to
    /// one or two across.
    cell_rel: f64,
    zspan: f64,
    outlier: bool,
}

fn scene() -> impl Strategy<Value = Scene> {
    (
        any::<u64>(),
        0usize..120,
        any::<bool>(),
        [5.0f64..40.0, 5.0f64..40.0, 5.0f64..40.0],
        prop_oneof![0.02f64..0.34, 0.34f64..0.5, 0.5f64..1.5],
        0.1f64..60.0,
        prop::bool::weighted(0.2),
    )
        .prop_map(|(seed, n, film, l, cell_rel, zspan, outlier)| Scene {
            seed,
            n,
            film,
            l,
            cell_rel,
            zspan,
            outlier,
        })
}

impl Scene {
    fn build(&self) -> (Config, f64) {
        let c = config(self.seed, self.n, self.l, self.film, 0.5, 1.5, self.zspan, self.outlier);
        let lmin = self.l[0].min(self.l[1]).min(if self.film { f64::INFINITY } else { self.l[2] });
        (c, self.cell_rel * lmin)
    }
}

fn sorted(mut v: Vec<(usize, [u64; 3])>) -> Vec<(usize, [u64; 3])> {
    v.sort_unstable();
    v
}
fn key(j: usize, d: Vec3) -> (usize, [u64; 3]) {
    (j, [d.x.to_bits(), d.y.to_bits(), d.z.to_bits()])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 160, ..ProptestConfig::default() })]

    /// for_each_within gives exactly the brute-force set (same j, same d bits), each once.
    #[test]
    fn within_matches_brute_force(s in scene(), radius_rel in prop_oneof![0.0f64..0.5, 0.5f64..1.2]) {
        let (c, cs) = s.build();
        let grid = CellGrid::build(&c.particles, &c.domain, cs).unwrap();
        let q = grid.query(&c.particles, &c.domain);
        let bf = BruteForceQuery { particles: &c.particles, domain: &c.domain, ring_width: 1.0 };
        let lmin = s.l[0].min(s.l[1]).min(if s.film { f64::INFINITY } else { s.l[2] });
        let radius = radius_rel * 0.5 * lmin;
        for i in 0..s.n {
            let mut a = Vec::new();
            q.for_each_within(i, radius, |j, d| a.push(key(j, d)));
            let mut b = Vec::new();
            bf.for_each_within(i, radius, |j, d| b.push(key(j, d)));
            prop_assert_eq!(a.len(), b.len());
            prop_assert_eq!(sorted(a), sorted(b));
        }
    }

    /// The ring width predicted without a build is the built grid's, bit
    /// for bit (cells from many across down to one, coarsened grids
    /// included), and no wider than its narrower x–y cell.
    #[test]
    fn ring_width_without_a_build_is_the_built_grids(s in scene()) {
        let (c, cs) = s.build();
        let grid = CellGrid::build(&c.particles, &c.domain, cs).unwrap();
        let predicted = CellGrid::ring_width_for(&c.domain, s.n, cs);
        prop_assert_eq!(predicted.map(f64::to_bits), Some(grid.ring_width().to_bits()));
        let [wx, wy, _] = grid.cell_lengths();
        prop_assert!(grid.ring_width() < wx.min(wy));
        if cs <= s.l[0].min(s.l[1]) {
            // a box that holds one cell of cs holds rings at least cs wide
            prop_assert!(grid.ring_width() >= cs * (1.0 - 1e-6));
        }
        for bad in [0.0, -cs, f64::NAN, f64::INFINITY] {
            prop_assert_eq!(CellGrid::ring_width_for(&c.domain, s.n, bad), None);
        }
    }

    /// Rings partition the other particles (each once, under its minimum
    /// image) and honour the documented distance bounds.
    #[test]
    fn rings_partition_and_bounds(s in scene()) {
        let (c, cs) = s.build();
        let grid = CellGrid::build(&c.particles, &c.domain, cs).unwrap();
        let q = grid.query(&c.particles, &c.domain);
        let w = q.ring_width();
        let [wx, wy, _] = grid.cell_lengths();
        prop_assert!(w > 0.0 && w <= wx.min(wy));
        for i in 0..s.n {
            let mut ring_of = vec![usize::MAX; s.n];
            let mut ring = 0;
            let mut seen = 0;
            while q.for_each_in_ring(i, ring, |j, d| {
                assert_eq!(ring_of[j], usize::MAX, "particle {j} in two rings");
                ring_of[j] = ring;
                assert_eq!(key(j, d), key(j, c.domain.min_image(c.particles.pos()[j] - c.particles.pos()[i])));
                seen += 1;
            }) {
                ring += 1;
                prop_assert!(ring <= grid.dims()[0] + grid.dims()[1] + 2, "ring search does not terminate");
            }
            prop_assert_eq!(seen, s.n - 1);
            // after `false` every later ring is empty and false too
            prop_assert!(!q.for_each_in_ring(i, ring + 3, |_, _| panic!("call past the end")));
            for (j, &k) in ring_of.iter().enumerate() {
                if j == i {
                    prop_assert_eq!(k, usize::MAX);
                    continue;
                }
                let d = c.domain.min_image(c.particles.pos()[j] - c.particles.pos()[i]);
                let rho = d.truncate().length();
                // within k' w => ring <= k' (for k' = k - 1): so rho > (k - 1) w
                prop_assert!(k == 0 || rho > (k - 1) as f64 * w, "ring {k} but rho {rho} <= (k-1) w = {}", (k - 1) as f64 * w);
                // square rings: at most (k + 1) cells away in x and y
                prop_assert!(rho <= (k + 1) as f64 * wx.max(wy) * std::f64::consts::SQRT_2 * (1.0 + 1e-9));
            }
        }
    }

    /// spatial_order is a permutation that sorts particles by cell.
    #[test]
    fn spatial_order_sorts_by_cell(s in scene()) {
        let (c, cs) = s.build();
        let order = spatial_order(&c.particles, &c.domain, cs);
        let mut seen = order.clone();
        seen.sort_unstable();
        prop_assert_eq!(seen, (0..s.n).collect::<Vec<_>>());
        let grid = CellGrid::build(&c.particles, &c.domain, cs).unwrap();
        for w in order.windows(2) {
            let (a, b) = (grid.cell_of(w[0]).unwrap(), grid.cell_of(w[1]).unwrap());
            prop_assert!(a < b || (a == b && w[0] < w[1]));
        }
        let mut p = c.particles.clone();
        p.permute(&order).unwrap();
        let grid2 = CellGrid::build(&p, &c.domain, cs).unwrap();
        prop_assert!((1..s.n).all(|k| grid2.cell_of(k - 1) <= grid2.cell_of(k)));
    }
}

#[test]
fn cells_are_at_least_the_requested_size_and_memory_is_bounded() {
    // 2 particles in a huge box with tiny cells: cell count stays O(N)
    let c = config(1, 2, [1.0, 1.0, 1.0], true, 1e-6, 1.0, 1.0, false);
    let g = CellGrid::build(&c.particles, &c.domain, 1e-5).unwrap();
    let [nx, ny, nz] = g.dims();
    assert!(nx * ny * nz <= 8 * 2 + 1024, "{nx} {ny} {nz}");
    assert!(g.cell_lengths().iter().all(|&w| w >= 1e-5));
    // a far outlier above a film hashes z instead of allocating layers
    let c = config(2, 50, [10.0, 10.0, 10.0], true, 0.5, 1.0, 5.0, true);
    let g = CellGrid::build(&c.particles, &c.domain, 1.0).unwrap();
    assert!(g.z_hashed());
    assert!(g.dims().iter().product::<usize>() <= 8 * 50 + 1024);
    // a plain film does not hash
    let c = config(2, 50, [10.0, 10.0, 10.0], true, 0.5, 1.0, 5.0, false);
    let g = CellGrid::build(&c.particles, &c.domain, 1.0).unwrap();
    assert!(!g.z_hashed());
    assert_eq!(g.dims()[0], 9); // 10 / (1 + 1e-9) → 9 cells of ≥ 1
}
