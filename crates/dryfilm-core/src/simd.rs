//! Run-time choice of the SIMD backend for the [`Lanes`] kernels.
//!
//! * x86-64 with AVX2 and FMA (the `x86-64-v3` level, detected once at run
//!   time through `pulp`): [`Avx2`], four lanes in one 256-bit register.
//! * anything else: [`Scalar4`], the portable backend.
//!
//! Both give bit-identical results (see [`crate::lanes`]): the choice
//! changes speed, never results. A plain `cargo build --release` gets the
//! fast path; no `-C target-cpu=native` is needed. (An AVX-512 machine runs
//! the AVX2 path: the kernels are four lanes wide.) `DRYFILM_SIMD=portable`
//! in the environment forces the portable backend (for comparisons).

use crate::lanes::{Lanes, Scalar4, LANES};

/// A computation generic over the [`Lanes`] backend, run by [`dispatch`].
pub trait LanesOp {
    /// What it returns.
    type Output;
    /// Runs with backend `s`. Must be `#[inline(always)]`, and so must
    /// everything it calls, for the backend's instructions to be used.
    fn run<S: Lanes>(self, s: S) -> Self::Output;
}

/// Which backend [`dispatch`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// The fastest the CPU supports (AVX2 where present), unless the
    /// environment variable `DRYFILM_SIMD=portable` is set.
    #[default]
    Auto,
    /// Always the portable [`Scalar4`] backend.
    Portable,
}

impl Backend {
    /// Name of the backend this choice resolves to on this machine:
    /// `"avx2"` or `"portable"`.
    #[must_use]
    pub fn resolved_name(self) -> &'static str {
        if self.use_avx2() {
            "avx2"
        } else {
            "portable"
        }
    }

    fn use_avx2(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            self == Backend::Auto && !portable_forced() && pulp::x86::V3::is_available()
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }
}

fn portable_forced() -> bool {
    use std::sync::OnceLock;
    static FORCED: OnceLock<bool> = OnceLock::new();
    *FORCED.get_or_init(|| std::env::var("DRYFILM_SIMD").is_ok_and(|v| v.eq_ignore_ascii_case("portable")))
}

/// Runs `op` with the backend `backend` resolves to.
#[inline]
pub fn dispatch<O: LanesOp>(backend: Backend, op: O) -> O::Output {
    #[cfg(target_arch = "x86_64")]
    {
        // one feature check per call (the MDR law calls this per contact)
        if backend == Backend::Auto && !portable_forced() {
            if let Some(v3) = pulp::x86::V3::try_new() {
                return v3.vectorize(Wrap(op, v3));
            }
        }
    }
    let _ = backend;
    op.run(Scalar4)
}

#[cfg(target_arch = "x86_64")]
struct Wrap<O>(O, pulp::x86::V3);

#[cfg(target_arch = "x86_64")]
impl<O: LanesOp> pulp::NullaryFnOnce for Wrap<O> {
    type Output = O::Output;
    #[inline(always)]
    fn call(self) -> O::Output {
        self.0.run(Avx2(self.1))
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx2::Avx2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::*;
    use core::arch::x86_64::__m256d;
    use pulp::x86::V3;
    use pulp::{cast, f64x4, m64x4, u64x4};

    /// The AVX2 backend: four lanes in one 256-bit register (a proof token
    /// that the CPU supports x86-64-v3; obtained only through [`dispatch`]).
    #[derive(Debug, Clone, Copy)]
    pub struct Avx2(pub(super) V3);

    impl Lanes for Avx2 {
        type F = f64x4;
        type M = m64x4;
        #[inline(always)]
        fn splat(self, x: f64) -> f64x4 {
            self.0.splat_f64x4(x)
        }
        #[inline(always)]
        fn from_array(self, a: [f64; LANES]) -> f64x4 {
            cast(a)
        }
        #[inline(always)]
        fn to_array(self, v: f64x4) -> [f64; LANES] {
            cast(v)
        }
        #[inline(always)]
        fn add(self, a: f64x4, b: f64x4) -> f64x4 {
            self.0.add_f64x4(a, b)
        }
        #[inline(always)]
        fn sub(self, a: f64x4, b: f64x4) -> f64x4 {
            self.0.sub_f64x4(a, b)
        }
        #[inline(always)]
        fn mul(self, a: f64x4, b: f64x4) -> f64x4 {
            self.0.mul_f64x4(a, b)
        }
        #[inline(always)]
        fn div(self, a: f64x4, b: f64x4) -> f64x4 {
            self.0.div_f64x4(a, b)
        }
        #[inline(always)]
        fn sqrt(self, a: f64x4) -> f64x4 {
            self.0.sqrt_f64x4(a)
        }
        #[inline(always)]
        fn max(self, a: f64x4, b: f64x4) -> f64x4 {
            // vmaxpd: a > b ? a : b (the second operand on NaN or equal)
            cast(self.0.avx._mm256_max_pd(cast::<f64x4, __m256d>(a), cast::<f64x4, __m256d>(b)))
        }
        #[inline(always)]
        fn min(self, a: f64x4, b: f64x4) -> f64x4 {
            cast(self.0.avx._mm256_min_pd(cast::<f64x4, __m256d>(a), cast::<f64x4, __m256d>(b)))
        }
        #[inline(always)]
        fn lt(self, a: f64x4, b: f64x4) -> m64x4 {
            self.0.cmp_lt_f64x4(a, b)
        }
        #[inline(always)]
        fn le(self, a: f64x4, b: f64x4) -> m64x4 {
            self.0.cmp_le_f64x4(a, b)
        }
        #[inline(always)]
        fn and(self, a: m64x4, b: m64x4) -> m64x4 {
            self.0.and_m64x4(a, b)
        }
        #[inline(always)]
        fn or(self, a: m64x4, b: m64x4) -> m64x4 {
            self.0.or_m64x4(a, b)
        }
        #[inline(always)]
        fn select(self, m: m64x4, a: f64x4, b: f64x4) -> f64x4 {
            self.0.select_f64x4(m, a, b)
        }
        #[inline(always)]
        fn any(self, m: m64x4) -> bool {
            self.0.avx._mm256_movemask_pd(cast::<m64x4, __m256d>(m)) != 0
        }
        #[inline(always)]
        fn mask(self, m: [bool; LANES]) -> m64x4 {
            let w = |b: bool| if b { u64::MAX } else { 0 };
            cast([w(m[0]), w(m[1]), w(m[2]), w(m[3])])
        }
        #[inline(always)]
        fn pow2_of_rounded(self, t: f64x4) -> f64x4 {
            let v = self.0;
            let bits: u64x4 = cast(t);
            let e = v.wrapping_add_u64x4(v.shr_const_u64x4::<6>(bits), v.splat_u64x4(1023));
            cast(v.shl_const_u64x4::<52>(e))
        }
        #[inline(always)]
        fn lookup64(self, t: f64x4, table: &[f64; 64]) -> f64x4 {
            let b: [u64; LANES] = cast(t);
            f64x4(
                table[(b[0] & 63) as usize],
                table[(b[1] & 63) as usize],
                table[(b[2] & 63) as usize],
                table[(b[3] & 63) as usize],
            )
        }
        /// Four loads and eight shuffles.
        #[inline(always)]
        fn transpose4(self, a: [&[f64; 4]; 4]) -> [f64x4; 4] {
            let av = self.0.avx;
            let l = |r: &[f64; 4]| -> __m256d { cast(*r) };
            let (a0, a1, a2, a3) = (l(a[0]), l(a[1]), l(a[2]), l(a[3]));
            let t0 = av._mm256_unpacklo_pd(a0, a1); // x0 x1 z0 z1
            let t1 = av._mm256_unpackhi_pd(a0, a1); // y0 y1 w0 w1
            let t2 = av._mm256_unpacklo_pd(a2, a3); // x2 x3 z2 z3
            let t3 = av._mm256_unpackhi_pd(a2, a3); // y2 y3 w2 w3
            [
                cast(av._mm256_permute2f128_pd::<0x20>(t0, t2)),
                cast(av._mm256_permute2f128_pd::<0x20>(t1, t3)),
                cast(av._mm256_permute2f128_pd::<0x31>(t0, t2)),
                cast(av._mm256_permute2f128_pd::<0x31>(t1, t3)),
            ]
        }
        /// Four unpacks and four lane permutes (the shuffles of
        /// `transpose4`, without its loads).
        #[inline(always)]
        fn transpose4v(self, v: [f64x4; 4]) -> [f64x4; 4] {
            let av = self.0.avx;
            let [a0, a1, a2, a3] = v.map(cast::<f64x4, __m256d>);
            let t0 = av._mm256_unpacklo_pd(a0, a1);
            let t1 = av._mm256_unpackhi_pd(a0, a1);
            let t2 = av._mm256_unpacklo_pd(a2, a3);
            let t3 = av._mm256_unpackhi_pd(a2, a3);
            [
                cast(av._mm256_permute2f128_pd::<0x20>(t0, t2)),
                cast(av._mm256_permute2f128_pd::<0x20>(t1, t3)),
                cast(av._mm256_permute2f128_pd::<0x31>(t0, t2)),
                cast(av._mm256_permute2f128_pd::<0x31>(t1, t3)),
            ]
        }
    }
}
