//! Results do not depend on where the periodic box starts or on how points are labelled.

use dryfilm_analysis::*;
use dryfilm_core::{Domain, Vec3};
use proptest::prelude::*;

const LX: f64 = 3.0;
const LY: f64 = 2.2;

fn metrics(t: &Tessellation) -> (f64, f64, f64, f64, f64, f64, f64) {
    let p = psi6(t, Psi6Weighting::Uniform);
    let q = psi6(t, Psi6Weighting::EdgeLength);
    (
        iof(t, 0.3).unwrap(),
        delaunay_iof(t, 0.2).unwrap(),
        p.global,
        p.mean_abs,
        q.mean_abs,
        voronoi_entropy(t),
        mean_coordination(t),
    )
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Distinct points, at least 1e-4 apart (exact duplicates are an error by design).
fn points() -> impl Strategy<Value = Vec<Vec2>> {
    prop::collection::vec((0.0..LX, 0.0..LY), 1..60)
        .prop_map(|v| v.into_iter().map(|(x, y)| Vec2::new(x, y)).collect())
        .prop_filter("distinct points", |p: &Vec<Vec2>| {
            (0..p.len()).all(|i| {
                (0..i).all(|j| {
                    let mut d = p[i] - p[j];
                    d.x -= LX * (d.x / LX).round();
                    d.y -= LY * (d.y / LY).round();
                    d.length() > 1e-4
                })
            })
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn translation_through_the_boundary(pts in points(), sx in -7.0..7.0f64, sy in -7.0..7.0f64) {
        let t0 = Tessellation::new(&pts, LX, LY).unwrap();
        let moved: Vec<Vec2> = pts.iter().map(|p| *p + Vec2::new(sx, sy)).collect();
        let t1 = Tessellation::new(&moved, LX, LY).unwrap();
        for i in 0..pts.len() {
            let (a, b) = (t0.cell(i), t1.cell(i));
            prop_assert!(close(a.area, b.area), "area {} vs {}", a.area, b.area);
            prop_assert_eq!(a.n_edges(), b.n_edges());
            let mut la: Vec<f64> = a.edges.iter().map(|e| e.length).collect();
            let mut lb: Vec<f64> = b.edges.iter().map(|e| e.length).collect();
            la.sort_by(f64::total_cmp);
            lb.sort_by(f64::total_cmp);
            for (x, y) in la.iter().zip(&lb) {
                prop_assert!(close(*x, *y));
            }
        }
        let (m0, m1) = (metrics(&t0), metrics(&t1));
        prop_assert!(close(m0.0, m1.0) && close(m0.1, m1.1) && close(m0.2, m1.2) && close(m0.3, m1.3));
        prop_assert!(close(m0.4, m1.4) && close(m0.5, m1.5) && close(m0.6, m1.6));
        let s: f64 = t0.areas().iter().sum();
        prop_assert!((s / (LX * LY) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn relabelling(pts in points(), seed in any::<u64>()) {
        // a permutation from the seed (Fisher–Yates with a small LCG)
        let n = pts.len();
        let mut perm: Vec<usize> = (0..n).collect();
        let mut s = seed | 1;
        for i in (1..n).rev() {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            perm.swap(i, (s >> 33) as usize % (i + 1));
        }
        let shuffled: Vec<Vec2> = perm.iter().map(|&k| pts[k]).collect();
        let t0 = Tessellation::new(&pts, LX, LY).unwrap();
        let t1 = Tessellation::new(&shuffled, LX, LY).unwrap();
        for (new, &old) in perm.iter().enumerate() {
            let (a, b) = (t0.cell(old), t1.cell(new));
            prop_assert!(close(a.area, b.area));
            prop_assert_eq!(a.n_edges(), b.n_edges());
            // neighbours map through the permutation
            let mut na: Vec<usize> = a.edges.iter().map(|e| e.neighbour).collect();
            let mut nb: Vec<usize> = b.edges.iter().map(|e| perm[e.neighbour]).collect();
            na.sort_unstable();
            nb.sort_unstable();
            prop_assert_eq!(na, nb);
        }
        let (m0, m1) = (metrics(&t0), metrics(&t1));
        prop_assert!(close(m0.0, m1.0) && close(m0.1, m1.1) && close(m0.2, m1.2) && close(m0.3, m1.3));
        prop_assert!(close(m0.4, m1.4) && close(m0.5, m1.5) && close(m0.6, m1.6));
        prop_assert_eq!(t0.triangles().len(), t1.triangles().len());
    }

    #[test]
    fn analyze_is_invariant_for_films(pts in points(), sx in -5.0..5.0f64, seed in any::<u64>()) {
        // spheres of radius 0.01 on the substrate plus a few suspended ones
        let r = 0.01;
        let pos: Vec<Vec3> = pts.iter().enumerate()
            .map(|(k, p)| Vec3::new(p.x, p.y, if k % 5 == 4 { 0.5 } else { r })).collect();
        let radii = vec![r; pos.len()];
        let d = Domain::film(LX, LY).unwrap();
        let o = AnalysisOptions::default();
        let a = analyze(&pos, &radii, &d, &o).unwrap();
        let moved: Vec<Vec3> = pos.iter().map(|p| *p + Vec3::new(sx, -sx, 0.0)).collect();
        let b = analyze(&moved, &radii, &d, &o).unwrap();
        let n = pos.len();
        let k = (seed as usize) % n;
        let mut rot: Vec<Vec3> = pos.clone();
        rot.rotate_left(k);
        let c = analyze(&rot, &radii, &d, &o).unwrap();
        for x in [&b, &c] {
            prop_assert_eq!(a.layers.len(), x.layers.len());
            prop_assert_eq!(a.suspended, x.suspended);
            for (la, lb) in a.layers.iter().zip(&x.layers) {
                prop_assert_eq!(la.count, lb.count);
                prop_assert_eq!(&la.coordination, &lb.coordination);
                prop_assert!(close(la.iof, lb.iof) && close(la.psi6_mean, lb.psi6_mean) && close(la.coverage, lb.coverage));
            }
        }
    }
}
