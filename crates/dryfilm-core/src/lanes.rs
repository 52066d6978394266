//! Four `f64` lanes: the unit of the engine's vectorised kernels.
//!
//! [`Lanes`] is a tiny SIMD vocabulary (arithmetic, comparisons, selects and
//! the two bit tricks [`exp`] needs) with a fixed width of four lanes. Two
//! backends implement it:
//!
//! * [`Scalar4`] here: plain Rust on `[f64; 4]`, any CPU (the fallback);
//! * an AVX2 backend in [`crate::simd`], chosen at run time when the CPU has it.
//!
//! Every operation is an IEEE-754 operation on each lane (no fused
//! multiply–add, no approximate reciprocals), so both backends produce
//! **bit-identical** results: a kernel written once against [`Lanes`] gives the
//! same bits on every CPU, vectorised or not.
//!
//! A law that wants the vectorised path writes its force with these
//! operations (see [`crate::radial::RadialForce::force_lanes`]); everything it
//! calls must be `#[inline(always)]`, so that the code is compiled inside the
//! backend's target-feature context.
//!
//! Units: none (plain numbers); the callers' units apply lane by lane.

use std::fmt::Debug;

/// Number of lanes of every [`Lanes`] vector.
pub const LANES: usize = 4;

/// A SIMD backend of four `f64` lanes (see the [module docs](self)).
///
/// Semantics are those of the scalar expressions lane by lane; `max` and `min`
/// follow the x86 convention (`max(a, b) = if a > b { a } else { b }`, so a
/// NaN in `a` yields `b`).
pub trait Lanes: Copy + Send + Sync + 'static {
    /// Four `f64` values.
    type F: Copy + Debug;
    /// Four lane masks (all bits set = true).
    type M: Copy + Debug;
    /// All lanes equal to `x`.
    fn splat(self, x: f64) -> Self::F;
    /// The lanes `a[0..4]`.
    #[allow(clippy::wrong_self_convention)]
    fn from_array(self, a: [f64; LANES]) -> Self::F;
    /// The lanes as an array.
    fn to_array(self, v: Self::F) -> [f64; LANES];
    /// `a + b`.
    fn add(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a − b`.
    fn sub(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a · b`.
    fn mul(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a / b`.
    fn div(self, a: Self::F, b: Self::F) -> Self::F;
    /// `√a` (correctly rounded).
    fn sqrt(self, a: Self::F) -> Self::F;
    /// `if a > b { a } else { b }`.
    fn max(self, a: Self::F, b: Self::F) -> Self::F;
    /// `if a < b { a } else { b }`.
    fn min(self, a: Self::F, b: Self::F) -> Self::F;
    /// `a < b`.
    fn lt(self, a: Self::F, b: Self::F) -> Self::M;
    /// `a <= b`.
    fn le(self, a: Self::F, b: Self::F) -> Self::M;
    /// Lane-wise `a && b`.
    fn and(self, a: Self::M, b: Self::M) -> Self::M;
    /// Lane-wise `a || b`.
    fn or(self, a: Self::M, b: Self::M) -> Self::M;
    /// `if m { a } else { b }` lane by lane.
    fn select(self, m: Self::M, a: Self::F, b: Self::F) -> Self::F;
    /// True when any lane of `m` is set.
    fn any(self, m: Self::M) -> bool;
    /// A mask from booleans.
    fn mask(self, m: [bool; LANES]) -> Self::M;
    /// `2^e` where `t = k + 1.5·2⁵²` holds an integer `k = 64 e + j`
    /// (0 ≤ j < 64) in its low mantissa bits: the exponent part of [`exp`].
    /// Valid for −1022 ≤ e ≤ 1023.
    fn pow2_of_rounded(self, t: Self::F) -> Self::F;
    /// `table[j]` for the low six bits `j` of each lane's bit pattern (the
    /// table part of [`exp`]).
    fn lookup64(self, t: Self::F, table: &[f64; 64]) -> Self::F;
    /// Four rows `[x, y, z, w]` transposed into the lanes of x, y, z and w
    /// (a structure-of-arrays gather of four records).
    #[inline(always)]
    fn transpose4(self, rows: [&[f64; 4]; 4]) -> [Self::F; 4] {
        let [a, b, c, d] = rows;
        [
            self.from_array([a[0], b[0], c[0], d[0]]),
            self.from_array([a[1], b[1], c[1], d[1]]),
            self.from_array([a[2], b[2], c[2], d[2]]),
            self.from_array([a[3], b[3], c[3], d[3]]),
        ]
    }
    /// The 4 × 4 transpose of four vectors: lane l of the result k is lane
    /// k of `v[l]`. Applied to the lanes of x, y, z and w it gives the four
    /// records `[x_l, y_l, z_l, w_l]` (the scatter's inverse of
    /// [`transpose4`](Self::transpose4)); it is its own inverse.
    #[inline(always)]
    fn transpose4v(self, v: [Self::F; 4]) -> [Self::F; 4] {
        let [a, b, c, d] = v.map(|x| self.to_array(x));
        std::array::from_fn(|l| self.from_array([a[l], b[l], c[l], d[l]]))
    }
}

/// The portable backend: four scalar lanes (`[f64; 4]`), bit-identical to
/// every other backend.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Scalar4;

macro_rules! lanewise {
    ($a:expr, $b:expr, |$x:ident, $y:ident| $e:expr) => {{
        let (a, b) = ($a, $b);
        [
            {
                let ($x, $y) = (a[0], b[0]);
                $e
            },
            {
                let ($x, $y) = (a[1], b[1]);
                $e
            },
            {
                let ($x, $y) = (a[2], b[2]);
                $e
            },
            {
                let ($x, $y) = (a[3], b[3]);
                $e
            },
        ]
    }};
}

impl Lanes for Scalar4 {
    type F = [f64; LANES];
    type M = [bool; LANES];
    #[inline(always)]
    fn splat(self, x: f64) -> Self::F {
        [x; LANES]
    }
    #[inline(always)]
    fn from_array(self, a: [f64; LANES]) -> Self::F {
        a
    }
    #[inline(always)]
    fn to_array(self, v: Self::F) -> [f64; LANES] {
        v
    }
    #[inline(always)]
    fn add(self, a: Self::F, b: Self::F) -> Self::F {
        lanewise!(a, b, |x, y| x + y)
    }
    #[inline(always)]
    fn sub(self, a: Self::F, b: Self::F) -> Self::F {
        lanewise!(a, b, |x, y| x - y)
    }
    #[inline(always)]
    fn mul(self, a: Self::F, b: Self::F) -> Self::F {
        lanewise!(a, b, |x, y| x * y)
    }
    #[inline(always)]
    fn div(self, a: Self::F, b: Self::F) -> Self::F {
        lanewise!(a, b, |x, y| x / y)
    }
    #[inline(always)]
    fn sqrt(self, a: Self::F) -> Self::F {
        lanewise!(a, a, |x, _y| x.sqrt())
    }
    #[inline(always)]
    fn max(self, a: Self::F, b: Self::F) -> Self::F {
        lanewise!(a, b, |x, y| if x > y { x } else { y })
    }
    #[inline(always)]
    fn min(self, a: Self::F, b: Self::F) -> Self::F {
        lanewise!(a, b, |x, y| if x < y { x } else { y })
    }
    #[inline(always)]
    fn lt(self, a: Self::F, b: Self::F) -> Self::M {
        lanewise!(a, b, |x, y| x < y)
    }
    #[inline(always)]
    fn le(self, a: Self::F, b: Self::F) -> Self::M {
        lanewise!(a, b, |x, y| x <= y)
    }
    #[inline(always)]
    fn and(self, a: Self::M, b: Self::M) -> Self::M {
        lanewise!(a, b, |x, y| x & y)
    }
    #[inline(always)]
    fn or(self, a: Self::M, b: Self::M) -> Self::M {
        lanewise!(a, b, |x, y| x | y)
    }
    #[inline(always)]
    fn select(self, m: Self::M, a: Self::F, b: Self::F) -> Self::F {
        [
            if m[0] { a[0] } else { b[0] },
            if m[1] { a[1] } else { b[1] },
            if m[2] { a[2] } else { b[2] },
            if m[3] { a[3] } else { b[3] },
        ]
    }
    #[inline(always)]
    fn any(self, m: Self::M) -> bool {
        m[0] | m[1] | m[2] | m[3]
    }
    #[inline(always)]
    fn mask(self, m: [bool; LANES]) -> Self::M {
        m
    }
    #[inline(always)]
    fn pow2_of_rounded(self, t: Self::F) -> Self::F {
        lanewise!(t, t, |x, _y| pow2_of_rounded_scalar(x))
    }
    #[inline(always)]
    fn lookup64(self, t: Self::F, table: &[f64; 64]) -> Self::F {
        lanewise!(t, t, |x, _y| table[(x.to_bits() & 63) as usize])
    }
}

/// The scalar form of [`Lanes::pow2_of_rounded`]: the bit pattern
/// `((bits(t) >> 6) + 1023) << 52` (two's-complement wrapping, as the SIMD
/// backends compute it).
#[inline(always)]
#[must_use]
pub fn pow2_of_rounded_scalar(t: f64) -> f64 {
    f64::from_bits(((t.to_bits() >> 6).wrapping_add(1023)) << 52)
}

/// 1.5·2⁵²: adding it rounds a double of magnitude < 2⁵¹ to an integer held
/// in the low mantissa bits.
pub const ROUNDING_MAGIC: f64 = 6_755_399_441_055_744.0;

/// 2^(j/64) for j = 0..64, each correctly rounded (computed to 60 digits).
pub const EXP2_TABLE: [f64; 64] = [
    1.0,
    1.0108892860517005,
    1.0218971486541166,
    1.0330248790212284,
    1.0442737824274138,
    1.0556451783605572,
    1.0671404006768237,
    1.0787607977571199,
    1.0905077326652577,
    1.102382583307841,
    1.1143867425958924,
    1.1265216186082418,
    1.1387886347566916,
    1.1511892299529827,
    1.1637248587775775,
    1.1763969916502812,
    1.189207115002721,
    1.202156731452703,
    1.215247359980469,
    1.22848053610687,
    1.241857812073484,
    1.255380757024691,
    1.2690509571917332,
    1.2828700160787783,
    1.2968395546510096,
    1.3109612115247644,
    1.3252366431597413,
    1.339667524053303,
    1.3542555469368927,
    1.3690024229745905,
    1.383909881963832,
    1.3989796725383112,
    std::f64::consts::SQRT_2,
    1.42961333839197,
    1.4451808069770467,
    1.460917794180647,
    1.4768261459394993,
    1.4929077282912648,
    1.5091644275934228,
    1.5255981507445384,
    1.5422108254079407,
    1.559004400237837,
    1.5759808451078865,
    1.593142151342267,
    1.6104903319492543,
    1.6280274218573478,
    1.645755478153965,
    1.6636765803267364,
    1.681792830507429,
    1.7001063537185235,
    1.718619298122478,
    1.7373338352737062,
    1.7562521603732995,
    1.7753764925265212,
    1.7947090750031072,
    1.8142521755003989,
    1.8340080864093424,
    1.8539791250833855,
    1.8741676341103,
    1.8945759815869656,
    1.9152065613971474,
    1.9360617934922943,
    1.9571441241754002,
    1.978456026387951,
];

/// 64/ln 2.
const INV_LN2_64: f64 = 92.332_482_616_893_66;
/// ln 2 / 64, high part (32 significant bits: k · hi is exact for |k| < 2²⁰).
const LN2_64_HI: f64 = 0.010_830_424_696_905_538;
/// ln 2 / 64 − `LN2_64_HI`.
const LN2_64_LO: f64 = -6.563_929_801_064_195e-13;
/// Largest |x| [`exp`] accepts before clamping.
pub const EXP_ARG_LIMIT: f64 = 700.0;
/// Bound on the relative error of [`exp`] against `f64::exp` over
/// |x| ≤ 700 (≈ 2.3 ulp), asserted by this module's tests on 2·10⁶ evenly
/// spaced points and random proptest cases. Measured maximum: 4.39e-16
/// (the three roundings of p · 2^(j/64) · 2^e plus the polynomial's; the
/// truncation of the degree-5 polynomial is below 4e-17).
pub const EXP_MAX_REL_ERROR: f64 = 5.0e-16;

/// e^x lane by lane, inlined and branch-free, for any [`Lanes`] backend.
///
/// Method: x = (64e + j)·ln2/64 + r with |r| ≤ ln2/128, e^x = 2^e · 2^(j/64)
/// · p(r), p the degree-5 Taylor polynomial (truncation < 4e-17 relative);
/// the table 2^(j/64) is correctly rounded ([`EXP2_TABLE`]). Maximum
/// relative error [`EXP_MAX_REL_ERROR`]. Arguments are clamped to
/// ±[`EXP_ARG_LIMIT`] (e^−700 ≈ 1e-304, still normal), so the result is
/// finite and positive for every finite input; NaN lanes give unspecified
/// finite values (callers mask them).
#[inline(always)]
pub fn exp<S: Lanes>(s: S, x: S::F) -> S::F {
    let x = s.min(s.max(x, s.splat(-EXP_ARG_LIMIT)), s.splat(EXP_ARG_LIMIT));
    let t = s.add(s.mul(x, s.splat(INV_LN2_64)), s.splat(ROUNDING_MAGIC));
    let k = s.sub(t, s.splat(ROUNDING_MAGIC));
    let r = s.sub(s.sub(x, s.mul(k, s.splat(LN2_64_HI))), s.mul(k, s.splat(LN2_64_LO)));
    let r2 = s.mul(r, r);
    // 1 + r + r²(1/2 + r/6) + r⁴(1/24 + r/120)
    let p01 = s.add(s.splat(1.0), r);
    let p23 = s.add(s.splat(0.5), s.mul(r, s.splat(1.0 / 6.0)));
    let p45 = s.add(s.splat(1.0 / 24.0), s.mul(r, s.splat(1.0 / 120.0)));
    let p = s.add(p01, s.mul(r2, s.add(p23, s.mul(r2, p45))));
    s.mul(s.mul(p, s.lookup64(t, &EXP2_TABLE)), s.pow2_of_rounded(t))
}

/// The scalar form of [`exp`]: the same operations in the same order, so the
/// same bits as every lane of the vector form (asserted by the tests).
#[inline(always)]
#[must_use]
pub fn exp_scalar(x: f64) -> f64 {
    let x = if x > -EXP_ARG_LIMIT { x } else { -EXP_ARG_LIMIT };
    let x = if x < EXP_ARG_LIMIT { x } else { EXP_ARG_LIMIT };
    let t = x * INV_LN2_64 + ROUNDING_MAGIC;
    let k = t - ROUNDING_MAGIC;
    let r = (x - k * LN2_64_HI) - k * LN2_64_LO;
    let r2 = r * r;
    let p01 = 1.0 + r;
    let p23 = 0.5 + r * (1.0 / 6.0);
    let p45 = 1.0 / 24.0 + r * (1.0 / 120.0);
    let p = p01 + r2 * (p23 + r2 * p45);
    (p * EXP2_TABLE[(t.to_bits() & 63) as usize]) * pow2_of_rounded_scalar(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_two_to_the_j_over_64() {
        for (j, &v) in EXP2_TABLE.iter().enumerate() {
            let exact = (j as f64 / 64.0).exp2();
            assert!((v - exact).abs() <= exact * 2.3e-16, "j = {j}: {v} vs {exact}");
        }
        // the split of ln2/64 sums to it
        assert!(((LN2_64_HI + LN2_64_LO) - std::f64::consts::LN_2 / 64.0).abs() < 1e-19);
        assert!((INV_LN2_64 * std::f64::consts::LN_2 / 64.0 - 1.0).abs() < 2e-16);
    }

    #[test]
    fn exp_is_within_its_stated_error_over_the_whole_range() {
        let n = 2_000_000;
        let mut worst: f64 = 0.0;
        for k in 0..=n {
            let x = -EXP_ARG_LIMIT + 2.0 * EXP_ARG_LIMIT * k as f64 / n as f64;
            let e = exp_scalar(x);
            let r = ((e - x.exp()) / x.exp()).abs();
            worst = worst.max(r);
        }
        assert!(worst <= EXP_MAX_REL_ERROR, "worst relative error {worst:e}");
    }

    #[test]
    fn exp_edges() {
        assert_eq!(exp_scalar(0.0), 1.0);
        for x in [-0.0, 1e-300, -1e-300, f64::MIN_POSITIVE, 5e-324] {
            assert_eq!(exp_scalar(x), 1.0, "x = {x:e}");
        }
        // near powers of two (range-reduction boundaries), against std
        for e in [-60i32, -1, 1, 10, 500] {
            let x = e as f64 * std::f64::consts::LN_2;
            let want = x.exp();
            assert!(((exp_scalar(x) - want) / want).abs() <= EXP_MAX_REL_ERROR, "e = {e}");
        }
        // clamped, finite and positive for huge and infinite arguments
        for x in [-1e300, f64::NEG_INFINITY, -701.0] {
            let v = exp_scalar(x);
            assert!(v > 0.0 && v.is_finite() && v <= 1.1 * (-EXP_ARG_LIMIT).exp(), "x = {x}: {v:e}");
        }
        for x in [1e300, f64::INFINITY] {
            let v = exp_scalar(x);
            assert!(v.is_finite() && v >= 0.9 * EXP_ARG_LIMIT.exp(), "x = {x}: {v:e}");
        }
        // lanes are independent
        let v = exp(Scalar4, [0.0, 1.0, -1.0, 2.0]);
        assert_eq!(v, [exp_scalar(0.0), exp_scalar(1.0), exp_scalar(-1.0), exp_scalar(2.0)]);
    }

    #[test]
    fn scalar_form_has_the_bits_of_the_lane_form() {
        let n = 100_000;
        for k in 0..=n {
            let x = -750.0 + 1500.0 * k as f64 / n as f64;
            let v = exp(Scalar4, [x, -x, 0.5 * x, x * 1e-3]);
            let w = [exp_scalar(x), exp_scalar(-x), exp_scalar(0.5 * x), exp_scalar(x * 1e-3)];
            assert_eq!(v.map(f64::to_bits), w.map(f64::to_bits), "x = {x}");
        }
    }

    /// `transpose4v` on every backend: lane l of result k is lane k of
    /// input l, and a second transpose gives the input back (bit patterns,
    /// NaN and −0 included).
    #[test]
    fn transpose4v_is_the_transpose_on_every_backend() {
        use crate::simd::{dispatch, Backend, LanesOp};
        struct T([[f64; LANES]; 4]);
        impl LanesOp for T {
            type Output = ([[f64; LANES]; 4], [[f64; LANES]; 4]);
            fn run<S: Lanes>(self, s: S) -> Self::Output {
                let v = self.0.map(|a| s.from_array(a));
                let t = s.transpose4v(v);
                (t.map(|x| s.to_array(x)), s.transpose4v(t).map(|x| s.to_array(x)))
            }
        }
        let input: [[f64; LANES]; 4] = std::array::from_fn(|l| {
            std::array::from_fn(|k| if (l, k) == (2, 1) { f64::NAN } else { -(l as f64) * 0.5 - k as f64 * 1e-300 })
        });
        let bits = |m: &[[f64; LANES]; 4]| m.map(|r| r.map(f64::to_bits));
        for backend in [Backend::Auto, Backend::Portable] {
            let (t, back) = dispatch(backend, T(input));
            for k in 0..4 {
                for l in 0..LANES {
                    assert_eq!(t[k][l].to_bits(), input[l][k].to_bits(), "{backend:?}: result {k}, lane {l}");
                }
            }
            assert_eq!(bits(&back), bits(&input), "{backend:?}");
        }
    }

    #[test]
    fn max_min_follow_the_x86_convention() {
        let s = Scalar4;
        let nan = f64::NAN;
        assert_eq!(s.max([nan, 1.0, -0.0, 2.0], [0.5, nan, 0.0, 1.0])[0], 0.5);
        assert!(s.max([nan, 1.0, -0.0, 2.0], [0.5, nan, 0.0, 1.0])[1].is_nan());
        assert_eq!(s.max([nan, 1.0, -0.0, 2.0], [0.5, nan, 0.0, 1.0])[2].to_bits(), 0.0f64.to_bits());
        assert_eq!(s.min([3.0, 1.0, 0.0, 2.0], [0.5, 2.0, -0.0, 1.0]), [0.5, 1.0, -0.0, 1.0]);
    }

    proptest::proptest! {
        #[test]
        fn exp_matches_std_on_random_arguments(x in -EXP_ARG_LIMIT..EXP_ARG_LIMIT) {
            let e = exp_scalar(x);
            proptest::prop_assert!(((e - x.exp()) / x.exp()).abs() <= EXP_MAX_REL_ERROR);
        }
    }
}
