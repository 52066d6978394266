//! The radial fast path against a measured kernel limit.
//!
//! Scene: 841 spheres of r = 25 nm placed at random (no overlap) in a
//! 1.35 µm × 1.35 µm film 150 nm thick — the paper's monolayer density — and
//! the paper's double layer (κ⁻¹ = 9.64 nm, cutoff 66.6 nm, i.e. ≈ 8.8 listed
//! pairs per sphere).
//!
//! * `production/double-layer`: `RadialList::accumulate` with a double
//!   layer written as a `RadialForce` (deterministic order, tags, minimum
//!   image, the library's exp).
//! * `limit/double-layer`: the least a kernel must do for the same pairs —
//!   the same list, the periodic shifts stored per slot at build time (no
//!   minimum image), no tags, no determinism bookkeeping, partner forces
//!   scattered straight into the force array — with the same `exp`,
//!   transpose and backend. It is the yardstick of issue 10 (a kernel
//!   "like the throwaway one": SoA, inlined polynomial exp, shifts per pair).
//!   `limit-padded`, `limit-two` and `limit-padded-two` are the same kernel
//!   with padded force records (one vector add per partner), with two slot
//!   vectors of a row computed before either is scattered (two chains in
//!   flight), and with both.
//!
//! * `peak/*`: this machine's arithmetic limit, through the same backend:
//!   independent chains of vector adds and multiplies (`peak/add-mul`, the
//!   throughput is flops), of divisions and of square roots (`peak/div`,
//!   `peak/sqrt`, the throughput is lane operations). Before the benchmarks
//!   it prints the limit kernel's operations per listed pair, counted by a
//!   counting backend on the same list, and the arithmetic bound that
//!   follows: flops per pair over the peak (docs/performance.md, "Against
//!   the kernel limit").
//!
//! `cargo bench -p dryfilm-grid --bench radial_limit`; the throughput is
//! listed pairs, so ns per pair = 1e9 / (elements/s).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dryfilm_core::lanes::{exp, exp_scalar, Lanes, Scalar4, LANES};
use dryfilm_core::{Domain, Material, Particles, RadialForce, RadialLanes, RadialPair, Vec3};
use dryfilm_grid::simd::{dispatch, Backend, LanesOp};
use dryfilm_grid::RadialList;
use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
use std::time::Duration;

const KAPPA: f64 = 1.0 / 9.64e-9;
const CUT: f64 = 66.6e-9;
const PREF: f64 = 1.2e-2;

/// The paper's double layer in the form the library writes it.
struct Dl;
impl RadialForce for Dl {
    fn cutoff(&self) -> f64 {
        CUT
    }
    fn force(&self, p: &RadialPair) -> f64 {
        if p.gap > CUT {
            return 0.0;
        }
        let h = if p.gap > 0.0 { p.gap } else { 0.0 };
        PREF * p.reff * exp_scalar(-KAPPA * h)
    }
    #[inline(always)]
    fn force_lanes<S: Lanes>(&self, s: S, p: &RadialLanes<'_, S>) -> S::F {
        let h = s.max(p.gap, s.splat(0.0));
        let f = s.mul(s.mul(s.splat(PREF), p.reff), exp(s, s.mul(s.splat(-KAPPA), h)));
        s.select(s.le(p.gap, s.splat(CUT)), f, s.splat(0.0))
    }
}

fn film() -> (Particles, Domain) {
    let (l, h, r, n) = (1.35e-6, 150e-9, 25e-9, 841);
    let d = Domain::film(l, l).unwrap();
    let mut p = Particles::with_capacity(n);
    let mut s = 0x9E37_79B9_7F4A_7C15_u64;
    let mut u = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut placed: Vec<Vec3> = Vec::new();
    while placed.len() < n {
        let x = Vec3::new(u() * l, u() * l, r + u() * (h - 2.0 * r));
        if placed.iter().all(|q| d.min_image(*q - x).length() >= 2.0 * r) {
            placed.push(x);
        }
    }
    for x in placed {
        p.push_sphere(x, r, &Material::silica(), 0).unwrap();
    }
    (p, d)
}

/// The limit kernel's input: the list with a periodic shift per slot.
struct Limit<'a> {
    xyzr: &'a [[f64; 4]],
    row_start: &'a [u32],
    js: &'a [u32],
    sx: &'a [f64],
    sy: &'a [f64],
    reff: f64,
    force: Force<'a>,
    /// Two slot vectors per step of the loop where a row has them.
    two_at_once: bool,
}

/// Where the limit kernel adds its forces: `Vec3`s (three scalar adds per
/// partner, as the production kernel did until 25 Dec 2026), or padded
/// records `[x, y, z, 0]` (the lanes transposed back, one vector add per
/// partner, as the production kernel does now).
enum Force<'a> {
    Vec3(&'a mut [Vec3]),
    Padded(&'a mut [[f64; 4]]),
}

/// The per-row constants of the limit kernel.
struct RowCtx<'a, S: Lanes> {
    xyzr: &'a [[f64; 4]],
    js: &'a [u32],
    sx: &'a [f64],
    sy: &'a [f64],
    /// Sphere i's x, y, z and r in every lane.
    i: [S::F; 4],
    /// −κ, the cutoff, the prefactor times R*, zero.
    c: [S::F; 4],
}

/// The lanes' forces on the partners of slots `k..k + 4` (a plain function,
/// not a closure: it must inherit the caller's target features).
#[inline(always)]
fn terms<S: Lanes>(s: S, r: &RowCtx<'_, S>, k: usize) -> [S::F; 3] {
    let (x, j) = (r.xyzr, &r.js[k..k + 4]);
    let [xj, yj, zj, rj] = s.transpose4([&x[j[0] as usize], &x[j[1] as usize], &x[j[2] as usize], &x[j[3] as usize]]);
    let [xv, yv, zv, rv] = r.i;
    let [kap, cut, pref, zero] = r.c;
    let sx = s.from_array([r.sx[k], r.sx[k + 1], r.sx[k + 2], r.sx[k + 3]]);
    let sy = s.from_array([r.sy[k], r.sy[k + 1], r.sy[k + 2], r.sy[k + 3]]);
    let dx = s.add(s.sub(xj, xv), sx);
    let dy = s.add(s.sub(yj, yv), sy);
    let dz = s.sub(zj, zv);
    let d = s.sqrt(s.add(s.add(s.mul(dx, dx), s.mul(dy, dy)), s.mul(dz, dz)));
    let gap = s.sub(s.sub(d, rv), rj);
    let f = s.mul(pref, exp(s, s.mul(kap, s.max(gap, zero))));
    let q = s.div(s.select(s.le(gap, cut), f, zero), d);
    [s.mul(q, dx), s.mul(q, dy), s.mul(q, dz)]
}

/// Adds the terms of slots `k..k + 4` to their partners and subtracts them
/// from sphere i's lane sums `acc`.
#[inline(always)]
fn scatter<S: Lanes>(s: S, js: &[u32], k: usize, t: [S::F; 3], acc: &mut [S::F; 3], force: &mut Force<'_>) {
    let [fx, fy, fz] = t;
    acc[0] = s.sub(acc[0], fx);
    acc[1] = s.sub(acc[1], fy);
    acc[2] = s.sub(acc[2], fz);
    let j = &js[k..k + 4];
    match force {
        Force::Vec3(force) => {
            let (tx, ty, tz) = (s.to_array(fx), s.to_array(fy), s.to_array(fz));
            for l in 0..4 {
                force[j[l] as usize] += Vec3::new(tx[l], ty[l], tz[l]);
            }
        }
        Force::Padded(force) => {
            let rows = s.transpose4v([fx, fy, fz, s.splat(0.0)]);
            for l in 0..4 {
                let f = &mut force[j[l] as usize];
                *f = s.to_array(s.add(s.from_array(*f), rows[l]));
            }
        }
    }
}

impl LanesOp for Limit<'_> {
    type Output = ();
    #[inline(always)]
    fn run<S: Lanes>(mut self, s: S) {
        let n = self.row_start.len() - 1;
        let c = [s.splat(-KAPPA), s.splat(CUT), s.splat(PREF * self.reff), s.splat(0.0)];
        for i in 0..n {
            let r = RowCtx {
                xyzr: self.xyzr,
                js: self.js,
                sx: self.sx,
                sy: self.sy,
                i: self.xyzr[i].map(|v| s.splat(v)),
                c,
            };
            let mut acc = [c[3]; 3];
            let (k0, k1) = (self.row_start[i] as usize, self.row_start[i + 1] as usize);
            let mut k = k0;
            if self.two_at_once {
                // two slot vectors computed before either is scattered: two
                // independent chains of sqrt → exp → div in flight
                while k + 8 <= k1 {
                    let (t0, t1) = (terms(s, &r, k), terms(s, &r, k + 4));
                    scatter(s, self.js, k, t0, &mut acc, &mut self.force);
                    scatter(s, self.js, k + 4, t1, &mut acc, &mut self.force);
                    k += 8;
                }
            }
            while k < k1 {
                let t = terms(s, &r, k);
                scatter(s, self.js, k, t, &mut acc, &mut self.force);
                k += 4;
            }
            let h = |v: [f64; 4]| v[0] + v[1] + v[2] + v[3];
            let own = acc.map(|v| h(s.to_array(v)));
            match &mut self.force {
                Force::Vec3(force) => force[i] += Vec3::from_array(own),
                Force::Padded(force) => {
                    for (f, o) in force[i].iter_mut().zip(own) {
                        *f += o;
                    }
                }
            }
        }
    }
}

/// Lane operations counted by [`Counting`]: adds and subtracts, multiplies,
/// divisions, square roots, and everything else (compares, selects,
/// min/max, masks, table look-ups, exponent bits, array moves). Not
/// counted: `splat` (broadcasts of the constants and of sphere i's
/// coordinates, once per row) and `any`.
static OPS: [AtomicU64; 5] = [const { AtomicU64::new(0) }; 5];
const ADD: usize = 0;
const MUL: usize = 1;
const DIV: usize = 2;
const SQRT: usize = 3;
const OTHER: usize = 4;

/// The portable backend with a counter per kind of operation (each call
/// counts its four lanes).
#[derive(Clone, Copy)]
struct Counting;

fn count(kind: usize) {
    OPS[kind].fetch_add(LANES as u64, Relaxed);
}

impl Lanes for Counting {
    type F = [f64; LANES];
    type M = [bool; LANES];
    fn splat(self, x: f64) -> Self::F {
        Scalar4.splat(x)
    }
    fn from_array(self, a: [f64; LANES]) -> Self::F {
        count(OTHER);
        a
    }
    fn to_array(self, v: Self::F) -> [f64; LANES] {
        count(OTHER);
        v
    }
    fn add(self, a: Self::F, b: Self::F) -> Self::F {
        count(ADD);
        Scalar4.add(a, b)
    }
    fn sub(self, a: Self::F, b: Self::F) -> Self::F {
        count(ADD);
        Scalar4.sub(a, b)
    }
    fn mul(self, a: Self::F, b: Self::F) -> Self::F {
        count(MUL);
        Scalar4.mul(a, b)
    }
    fn div(self, a: Self::F, b: Self::F) -> Self::F {
        count(DIV);
        Scalar4.div(a, b)
    }
    fn sqrt(self, a: Self::F) -> Self::F {
        count(SQRT);
        Scalar4.sqrt(a)
    }
    fn max(self, a: Self::F, b: Self::F) -> Self::F {
        count(OTHER);
        Scalar4.max(a, b)
    }
    fn min(self, a: Self::F, b: Self::F) -> Self::F {
        count(OTHER);
        Scalar4.min(a, b)
    }
    fn lt(self, a: Self::F, b: Self::F) -> Self::M {
        count(OTHER);
        Scalar4.lt(a, b)
    }
    fn le(self, a: Self::F, b: Self::F) -> Self::M {
        count(OTHER);
        Scalar4.le(a, b)
    }
    fn and(self, a: Self::M, b: Self::M) -> Self::M {
        count(OTHER);
        Scalar4.and(a, b)
    }
    fn or(self, a: Self::M, b: Self::M) -> Self::M {
        count(OTHER);
        Scalar4.or(a, b)
    }
    fn select(self, m: Self::M, a: Self::F, b: Self::F) -> Self::F {
        count(OTHER);
        Scalar4.select(m, a, b)
    }
    fn any(self, m: Self::M) -> bool {
        Scalar4.any(m)
    }
    fn mask(self, m: [bool; LANES]) -> Self::M {
        count(OTHER);
        m
    }
    fn pow2_of_rounded(self, t: Self::F) -> Self::F {
        count(OTHER);
        Scalar4.pow2_of_rounded(t)
    }
    fn lookup64(self, t: Self::F, table: &[f64; 64]) -> Self::F {
        count(OTHER);
        Scalar4.lookup64(t, table)
    }
}

/// Which arithmetic a [`Peak`] chain repeats.
#[derive(Clone, Copy)]
enum PeakKind {
    /// `a ← a + c` and `m ← m · g` on independent chains (flops).
    AddMul,
    /// `q ← c / q` (lane divisions).
    Div,
    /// `r ← g · √r` (lane square roots; the multiply runs on other pipes).
    Sqrt,
}

/// Chains of vector arithmetic, independent so that the latency of each
/// hides behind the others: the throughput limit. `CHAINS` divisions or
/// square roots, or `CHAINS / 2` adds beside `CHAINS / 2` multiplies (so
/// that every chain stays in one of the 16 vector registers).
struct Peak {
    iters: usize,
    kind: PeakKind,
}

const CHAINS: usize = 12;

impl Peak {
    /// Lane operations per run (flops for `AddMul`).
    fn ops(&self) -> u64 {
        let per_iter = match self.kind {
            PeakKind::AddMul => CHAINS,
            PeakKind::Div | PeakKind::Sqrt => CHAINS,
        };
        (self.iters * per_iter * LANES) as u64
    }
}

impl LanesOp for Peak {
    type Output = f64;
    #[inline(always)]
    fn run<S: Lanes>(self, s: S) -> f64 {
        // opaque constants: nothing folds or hoists
        let c = s.splat(black_box(1e-9));
        let g = s.splat(black_box(1.000_000_1));
        let mut a: [S::F; CHAINS] = std::array::from_fn(|k| s.splat(black_box(1.0 + k as f64)));
        match self.kind {
            PeakKind::AddMul => {
                let (add, mul) = a.split_at_mut(CHAINS / 2);
                for _ in 0..self.iters {
                    for (x, y) in add.iter_mut().zip(mul.iter_mut()) {
                        *x = s.add(*x, c);
                        *y = s.mul(*y, g);
                    }
                }
            }
            PeakKind::Div => {
                let two = s.splat(black_box(2.0));
                for _ in 0..self.iters {
                    for q in &mut a {
                        *q = s.div(two, *q);
                    }
                }
            }
            PeakKind::Sqrt => {
                let g = s.splat(black_box(1.5));
                for _ in 0..self.iters {
                    for r in &mut a {
                        *r = s.mul(g, s.sqrt(*r));
                    }
                }
            }
        }
        a.iter().map(|x| s.to_array(*x).iter().sum::<f64>()).sum()
    }
}

/// Counts the limit kernel's lane operations over one evaluation of the
/// list and prints them per listed pair, with the bound they give.
fn print_counts(op: Limit<'_>, pairs: usize) {
    for o in &OPS {
        o.store(0, Relaxed);
    }
    op.run(Counting);
    let per = |k: usize| OPS[k].load(Relaxed) as f64 / pairs as f64;
    eprintln!(
        "limit kernel, lane operations per listed pair (padding slots included): add/sub {:.1}, mul {:.1}, \
         div {:.2}, sqrt {:.2}, other {:.1}; flops (add, sub, mul, div, sqrt) {:.1}",
        per(ADD),
        per(MUL),
        per(DIV),
        per(SQRT),
        per(OTHER),
        per(ADD) + per(MUL) + per(DIV) + per(SQRT)
    );
}

fn bench(c: &mut Criterion) {
    let (p, d) = film();
    let mut list = RadialList::new(5e-9).unwrap();
    list.update(&p, &d, CUT, false).unwrap();
    let pairs = list.num_pairs();
    let n = p.len();
    eprintln!("{pairs} pairs ({:.2} per sphere), {} slots", pairs as f64 / n as f64, list.num_slots());
    let mut g = c.benchmark_group("radial_limit");
    g.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4)).sample_size(20);
    g.throughput(Throughput::Elements(pairs as u64));
    let mut f = vec![Vec3::ZERO; n];
    g.bench_function(BenchmarkId::new("production", "double-layer"), |b| {
        b.iter(|| list.accumulate(&Dl, &p, None, &d, &mut f, false).unwrap())
    });
    // the limit kernel on the same list: shifts per slot, ghost padding kept
    let (row_start, js) = list.rows();
    let mut xyzr: Vec<[f64; 4]> = p.pos().iter().zip(p.radius()).map(|(x, &r)| [x.x, x.y, x.z, r]).collect();
    xyzr.push([0.0, 0.0, 1e100, 0.0]);
    let (mut sx, mut sy) = (vec![0.0; js.len()], vec![0.0; js.len()]);
    for i in 0..n {
        for k in row_start[i] as usize..row_start[i + 1] as usize {
            let j = js[k] as usize;
            if j < n {
                let raw = p.pos()[j] - p.pos()[i];
                let m = d.min_image(raw);
                sx[k] = m.x - raw.x;
                sy[k] = m.y - raw.y;
            }
        }
    }
    let mut fl = vec![Vec3::ZERO; n + 1];
    let mut fp = vec![[0.0; 4]; n + 1];
    print_counts(
        Limit {
            xyzr: &xyzr,
            row_start,
            js,
            sx: &sx,
            sy: &sy,
            reff: 12.5e-9,
            force: Force::Vec3(&mut fl),
            two_at_once: false,
        },
        pairs,
    );
    for (name, backend, padded, two_at_once) in [
        ("limit", Backend::Auto, false, false),
        ("limit-padded", Backend::Auto, true, false),
        ("limit-two", Backend::Auto, false, true),
        ("limit-padded-two", Backend::Auto, true, true),
        ("limit-portable", Backend::Portable, false, false),
    ] {
        g.bench_function(BenchmarkId::new(name, "double-layer"), |b| {
            b.iter(|| {
                let force = if padded { Force::Padded(&mut fp) } else { Force::Vec3(&mut fl) };
                let op = Limit { xyzr: &xyzr, row_start, js, sx: &sx, sy: &sy, reff: 12.5e-9, force, two_at_once };
                dispatch(backend, op)
            })
        });
    }
    g.finish();
}

fn peak(c: &mut Criterion) {
    let mut g = c.benchmark_group("peak");
    g.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3)).sample_size(20);
    for (name, kind) in [("add-mul", PeakKind::AddMul), ("div", PeakKind::Div), ("sqrt", PeakKind::Sqrt)] {
        let iters = 100_000;
        g.throughput(Throughput::Elements(Peak { iters, kind }.ops()));
        g.bench_function(name, |b| b.iter(|| dispatch(Backend::Auto, Peak { iters, kind })));
    }
    g.finish();
}

criterion_group!(benches, bench, peak);
criterion_main!(benches);
