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
//! interval (0, 1) with 53 random bits, u = (⌊z/2¹¹⌋ + ½)·2⁻⁵³, and two
//! Box–Muller pairs give four independent standard normals of which three
//! are returned. The largest magnitude reachable is √(−2 ln(2⁻⁵⁴)) ≈ 8.65.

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
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The 64-bit key of one counter `(seed, id, step, stream)`.
#[inline(always)]
pub fn key(seed: u64, id: ParticleId, step: u64, stream: u32) -> u64 {
    let k = mix64(seed.wrapping_add(PHI));
    let k = mix64(k ^ (((stream as u64) << 32) | id as u64));
    mix64(k ^ step)
}

/// Uniform number in (0, 1) from the `j`-th output of the key's stream [-].
#[inline(always)]
pub fn uniform_from_key(key: u64, j: u64) -> f64 {
    let z = mix64(key.wrapping_add(j.wrapping_add(1).wrapping_mul(PHI)));
    ((z >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// Uniform number in (0, 1) for the counter `(seed, id, step, stream)`,
/// component `j` (0..=3 are the ones [`gaussian3`] uses) [-].
#[inline]
pub fn uniform(seed: u64, id: ParticleId, step: u64, stream: u32, j: u64) -> f64 {
    uniform_from_key(key(seed, id, step, stream), j)
}

/// Three independent standard normal numbers (mean 0, variance 1 each) for
/// the counter `(seed, particle id, step, stream)` [-].
#[inline]
pub fn gaussian3(seed: u64, id: ParticleId, step: u64, stream: u32) -> Vec3 {
    let k = key(seed, id, step, stream);
    let u1 = uniform_from_key(k, 0);
    let u2 = uniform_from_key(k, 1);
    let u3 = uniform_from_key(k, 2);
    let u4 = uniform_from_key(k, 3);
    let r1 = (-2.0 * u1.ln()).sqrt();
    let r2 = (-2.0 * u3.ln()).sqrt();
    let (s1, c1) = (std::f64::consts::TAU * u2).sin_cos();
    let c2 = (std::f64::consts::TAU * u4).cos();
    Vec3::new(r1 * c1, r1 * s1, r2 * c2)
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
                        let u = uniform(s, id, step, stream, 0);
                        assert!(u > 0.0 && u < 1.0);
                    }
                }
            }
        }
    }
}
