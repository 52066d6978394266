//! Uniform random points: statistical expectations with tolerances from the sample size.

mod common;
use common::*;
use dryfilm_analysis::*;

const N: usize = 10_000;

#[test]
fn poisson_voronoi_statistics() {
    let l = 1.35e-6 * (N as f64 / 841.0).sqrt(); // the paper's areal density, SI units
    let pts = uniform(N, l, l, 20_240_501);
    let t = Tessellation::new(&pts, l, l).unwrap();
    // Euler on the torus: 3N Delaunay edges, 2N triangles, mean coordination exactly 6
    let edges: usize = t.cells().map(|c| c.n_edges()).sum();
    assert_eq!(edges, 6 * N);
    assert_eq!(mean_coordination(&t), 6.0);
    assert_eq!(t.triangles().len(), 2 * N);
    assert!((0..N).all(|i| t.delaunay_degree(i) == t.cell(i).n_edges()));
    // cells and triangles tile the box
    let area: f64 = t.areas().iter().sum();
    assert!((area / (l * l) - 1.0).abs() < 1e-12, "cell areas sum {area:e} vs box {:e}", l * l);
    let tri: f64 = t.triangles().iter().map(|x| x.area).sum();
    assert!((tri / (l * l) - 1.0).abs() < 1e-12);
    assert!(t.areas().iter().all(|&a| a > 0.0));
    // P_n against the Poisson–Voronoi values, 4 binomial sigmas
    let h = coordination_histogram(&t);
    for &(n, p) in &POISSON_VORONOI_PN {
        let got = h.get(n).copied().unwrap_or(0) as f64 / N as f64;
        let sigma = (p * (1.0 - p) / N as f64).sqrt();
        assert!((got - p).abs() < 4.0 * sigma + 1e-4, "P_{n} = {got} vs {p} ± {sigma}");
    }
    // Voronoi entropy: literature 1.690 (computed from P_n); plug-in estimator sd ≈
    // sqrt((Σp ln²p − S²)/N) ≈ 0.007 at N = 1e4, so ±0.02 is ~3σ
    let s_lit = poisson_voronoi_entropy();
    assert!((s_lit - 1.690).abs() < 0.002, "literature entropy {s_lit}");
    let s = voronoi_entropy(&t);
    println!("N = {N}: S = {s:.4} (literature {s_lit:.4}), P6 = {:.4}", h[6] as f64 / N as f64);
    assert!((s - s_lit).abs() < 0.02, "S = {s} vs {s_lit}");
    assert!((s - 1.69).abs() < 0.02);
    // random points are not ordered
    assert!(iof(&t, DEFAULT_IOF_EPS).unwrap() < 0.05);
    assert!(delaunay_iof(&t, DEFAULT_DELAUNAY_IOF_EPS).unwrap() < 0.05);
    let p = psi6(&t, Psi6Weighting::Uniform);
    println!(
        "IOF {:.4}, Delaunay IOF {:.4}, |<psi6>| {:.4}, <|psi6|> {:.4}",
        iof(&t, DEFAULT_IOF_EPS).unwrap(),
        delaunay_iof(&t, DEFAULT_DELAUNAY_IOF_EPS).unwrap(),
        p.global,
        p.mean_abs
    );
    // global order of N independent-ish unit-bounded phasors ~ 1/sqrt(N)
    assert!(p.global < 5.0 / (N as f64).sqrt(), "global psi6 {}", p.global);
    assert!(p.mean_abs > 0.2 && p.mean_abs < 0.5);
}

#[test]
fn rdf_of_uniform_points_is_one() {
    let (lx, ly) = (100.0, 80.0);
    let pts = uniform(N, lx, ly, 7);
    let rdf = radial_distribution(&pts, lx, ly, 40.0, 40).unwrap();
    assert_eq!(rdf.g.len(), 40);
    // ordered-pair counts are twice a nearly-binomial count: var = 2·ideal
    let (mut c, mut e) = (0.0, 0.0);
    for k in 0..rdf.g.len() {
        let sigma = (2.0 / rdf.ideal[k]).sqrt();
        assert!((rdf.g[k] - 1.0).abs() < 5.0 * sigma, "g({}) = {} ± {}", rdf.r[k], rdf.g[k], sigma);
        if rdf.r[k] > 10.0 {
            c += rdf.counts[k] as f64;
            e += rdf.ideal[k];
        }
    }
    let g_far = c / e;
    assert!((g_far - 1.0).abs() < 4.0 * (2.0 / e).sqrt(), "g(r > 10) = {g_far}");
    // brute-force cross-check of the cell-list counts on a subset
    let sub = &pts[..2000];
    let mut brute = vec![0u64; 40];
    for i in 0..sub.len() {
        for j in 0..sub.len() {
            if i != j {
                let mut d = sub[j] - sub[i];
                d.x -= lx * (d.x / lx).round();
                d.y -= ly * (d.y / ly).round();
                let r = d.length();
                if r < 40.0 {
                    brute[((r / 1.0) as usize).min(39)] += 1;
                }
            }
        }
    }
    // r_max = 40 leaves 2 cells per side (all-pairs path)
    assert_eq!(radial_distribution(sub, lx, ly, 40.0, 40).unwrap().counts, brute);
    // r_max = 5 gives 20 × 16 cells (half-stencil path with periodic shifts)
    let coarse: Vec<u64> = brute[..5].to_vec();
    let fine = radial_distribution(sub, lx, ly, 5.0, 5).unwrap();
    assert_eq!(fine.counts, coarse);
}

#[test]
fn rdf_of_a_lattice_peaks_at_the_spacing() {
    let lat = dryfilm_analysis::patterns::triangular_lattice(30, 34, 1.0).unwrap();
    let rdf = radial_distribution(&lat.points, lat.lx, lat.ly, 2.5, 250).unwrap();
    // nothing below the spacing; 6 neighbours at r = 1, 6 at √3, 6 at 2
    let n = lat.points.len() as f64;
    let count_near = |r0: f64| -> u64 {
        rdf.r.iter().zip(&rdf.counts).filter(|(r, _)| (**r - r0).abs() < 0.02).map(|(_, c)| *c).sum()
    };
    assert_eq!(rdf.counts.iter().zip(&rdf.r).filter(|(_, r)| **r < 0.99).map(|(c, _)| *c).sum::<u64>(), 0);
    assert_eq!(count_near(1.0) as f64, 6.0 * n);
    assert_eq!(count_near(3f64.sqrt()) as f64, 6.0 * n);
    assert_eq!(count_near(2.0) as f64, 6.0 * n);
}
