//! Counter-based Gaussian noise.
//!
//! Every random number is a pure function of `(seed, particle id, step,
//! stream, component)`: no generator state is carried between steps or
//! shared between threads, so a run's noise does not depend on the thread
//! count, on the storage order of the particles or on where a run was
//! restarted from a checkpoint.
//!
//! Construction: the counter is hashed with the SplitMix64 finaliser
//! (Stafford's "Mix13", a bijection on u64 with full avalanche), chained
//! over the inputs,
//!
//! ```text
//! k  = mix(mix(mix(seed + φ) ^ (stream << 32 | id)) ^ step)
//! z_j = mix(k + (j+1) φ),    j = 0..3,   φ = 0x9E3779B97F4A7C15
//! ```
//!
//! i.e. the first four outputs of a SplitMix64 stream seeded with the key k
//! (SplitMix64 passes BigCrush). Each z_j gives a uniform in the open
//! interval (0, 1) with 53 random bits, u = (⌊z/2¹¹⌋ + ½)·2⁻⁵³ ([`uniform`]);
//! normals come from the ziggurat method fed by the same stream (see
//! [`gaussian3`]).

use dryfilm_core::{ParticleId, Vec3};

/// Stream of the translational Brownian force.
pub const STREAM_TRANSLATION: u32 = 0;
/// Stream of the rotational Brownian torque.
pub const STREAM_ROTATION: u32 = 1;
/// First stream number free for users (streams below are reserved for dryfilm).
pub const STREAM_USER: u32 = 16;

const PHI: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 finaliser (bijective mixing of 64 bits).
#[inline(always)]
#[must_use]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64-bit key of one counter `(seed, id, step, stream)`.
#[inline(always)]
#[must_use]
pub fn key(seed: u64, id: ParticleId, step: u64, stream: u32) -> u64 {
    key_from_seed_key(seed_key(seed), id, step, stream)
}

/// The part of [`key`] that depends on the seed only (the same for every
/// sphere and step: computed once per run or step, not per sample).
#[inline(always)]
#[must_use]
pub fn seed_key(seed: u64) -> u64 {
    mix64(seed.wrapping_add(PHI))
}

/// [`key`] from a [`seed_key`].
#[inline(always)]
#[must_use]
pub fn key_from_seed_key(seed_key: u64, id: ParticleId, step: u64, stream: u32) -> u64 {
    let k = mix64(seed_key ^ (((stream as u64) << 32) | id as u64));
    mix64(k ^ step)
}

/// Uniform number in (0, 1) from the `j`-th output of the key's stream \[-\].
#[inline(always)]
#[must_use]
pub fn uniform_from_key(key: u64, j: u64) -> f64 {
    let z = mix64(key.wrapping_add(j.wrapping_add(1).wrapping_mul(PHI)));
    ((z >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// Uniform number in (0, 1) for the counter `(seed, id, step, stream)`,
/// component `j` (0..=3 are the ones [`gaussian3`] uses) \[-\].
#[inline]
#[must_use]
pub fn uniform(seed: u64, id: ParticleId, step: u64, stream: u32, j: u64) -> f64 {
    uniform_from_key(key(seed, id, step, stream), j)
}

/// The key's SplitMix64 stream: output `j` (1, 2, …) is
/// `mix64(key + j·φ)` (φ the golden-ratio increment).
struct CounterStream {
    key: u64,
    j: u64,
}

impl CounterStream {
    #[inline(always)]
    fn next_u64(&mut self) -> u64 {
        self.j += 1;
        mix64(self.key.wrapping_add(self.j.wrapping_mul(PHI)))
    }
    /// Uniform in (0, 1) \[-\].
    #[inline(always)]
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }
}

/// Layers of the ziggurat.
const ZIG_LAYERS: usize = 256;
/// Right edge R of the base layer of the 256-layer ziggurat of e^{−x²/2}
/// (Marsaglia & Tsang 2000).
const ZIG_R: f64 = 3.654_152_885_361_009;
/// Area of each layer, V (Marsaglia & Tsang 2000).
const ZIG_V: f64 = 0.004_928_673_233_99;

/// The ziggurat's layer edges x\[i\] (x\[0\] = V/f(R), x\[1\] = R, …,
/// x\[256\] = 0) and the ratios x\[i+1\]/x\[i\] of its fast test.
struct Ziggurat {
    x: [f64; ZIG_LAYERS + 1],
    ratio: [f64; ZIG_LAYERS],
}

fn ziggurat() -> &'static Ziggurat {
    use std::sync::OnceLock;
    static Z: OnceLock<Ziggurat> = OnceLock::new();
    Z.get_or_init(|| {
        let f = |x: f64| (-0.5 * x * x).exp();
        let mut x = [0.0; ZIG_LAYERS + 1];
        x[0] = ZIG_V / f(ZIG_R);
        x[1] = ZIG_R;
        for i in 1..ZIG_LAYERS - 1 {
            x[i + 1] = (-2.0 * (ZIG_V / x[i] + f(x[i])).ln()).sqrt();
        }
        x[ZIG_LAYERS] = 0.0;
        let ratio = std::array::from_fn(|i| x[i + 1] / x[i]);
        Ziggurat { x, ratio }
    })
}

/// One standard normal from the stream: the 256-layer ziggurat in Doornik's
/// form (ZIGNOR, Doornik 2005): one 64-bit draw and a multiply in 98.8 % of
/// the cases, the wedge test with two exponentials or Marsaglia's tail
/// method otherwise. Exact for the normal distribution (no approximation
/// but the tables' rounding).
#[inline(always)]
fn normal(z: &Ziggurat, rng: &mut CounterStream) -> f64 {
    loop {
        let bits = rng.next_u64();
        let i = (bits & 0xff) as usize;
        // uniform in [-1, 1) from the top 53 bits (independent of the layer bits)
        let u = (bits >> 11) as f64 * (1.0 / (1u64 << 52) as f64) - 1.0;
        if u.abs() < z.ratio[i] {
            return u * z.x[i];
        }
        if let Some(v) = normal_slow(z, rng, i, u) {
            return v;
        }
    }
}

/// The ziggurat's rare branches: the tail beyond R (layer 0) and the wedges.
#[cold]
#[inline(never)]
fn normal_slow(z: &Ziggurat, rng: &mut CounterStream, i: usize, u: f64) -> Option<f64> {
    if i == 0 {
        // Marsaglia (1964): the tail x > R
        loop {
            let a = -rng.uniform().ln() / ZIG_R;
            let b = -rng.uniform().ln();
            if 2.0 * b > a * a {
                return Some(if u < 0.0 { -(ZIG_R + a) } else { ZIG_R + a });
            }
        }
    }
    let x = u * z.x[i];
    let f0 = (-0.5 * (z.x[i] * z.x[i] - x * x)).exp();
    let f1 = (-0.5 * (z.x[i + 1] * z.x[i + 1] - x * x)).exp();
    (f1 + rng.uniform() * (f0 - f1) < 1.0).then_some(x)
}

/// Three independent standard normal numbers (mean 0, variance 1 each) for
/// the counter `(seed, particle id, step, stream)` \[-\].
///
/// The 256-layer ziggurat (Marsaglia & Tsang 2000, in Doornik's 2005 form)
/// draws from the key's SplitMix64 stream z_1, z_2, …; its rare rejections
/// (1.2 %) consume further outputs of the same stream, so the result is
/// still a pure function of the counter. (It replaced rand_distr's
/// `StandardNormal`, the same method behind a generic RNG interface: 172 →
/// about 90 instructions per call, measured with callgrind in the engine's
/// sphere pass; the distribution tests in tests/noise.rs hold for both.)
#[inline]
#[must_use]
pub fn gaussian3(seed: u64, id: ParticleId, step: u64, stream: u32) -> Vec3 {
    gaussian3_keyed(seed_key(seed), id, step, stream)
}

/// [`gaussian3`] from a [`seed_key`] (the same numbers).
#[inline(always)]
#[must_use]
pub fn gaussian3_keyed(seed_key: u64, id: ParticleId, step: u64, stream: u32) -> Vec3 {
    let mut rng = CounterStream { key: key_from_seed_key(seed_key, id, step, stream), j: 0 };
    let z = ziggurat();
    let x = normal(z, &mut rng);
    let y = normal(z, &mut rng);
    let w = normal(z, &mut rng);
    Vec3::new(x, y, w)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn deterministic_and_finite() {
        let a = gaussian3(1, 2, 3, 0);
        assert_eq!(a, gaussian3(1, 2, 3, 0));
        assert_ne!(a, gaussian3(1, 2, 4, 0));
        assert_ne!(a, gaussian3(1, 3, 3, 0));
        assert_ne!(a, gaussian3(1, 2, 3, 1));
        assert_ne!(a, gaussian3(2, 2, 3, 0));
        for s in [0, u64::MAX] {
            for id in [0, u32::MAX] {
                for step in [0, u64::MAX] {
                    for stream in [0, u32::MAX] {
                        assert!(gaussian3(s, id, step, stream).is_finite());
                        assert_eq!(gaussian3(s, id, step, stream), gaussian3_keyed(seed_key(s), id, step, stream));
                        let u = uniform(s, id, step, stream, 0);
                        assert!(u > 0.0 && u < 1.0);
                    }
                }
            }
        }
    }
}
