//! A branchy minimum-image helper for the hot loops.

use dryfilm_core::{Domain, Vec3};

/// Minimum image with precomputed half periods: a component is only reduced
/// when it exceeds half its period, so the common case (a short separation)
/// costs three comparisons instead of divisions and roundings. When it does
/// reduce, it uses the same formula as [`Domain::min_image`], so results agree
/// with it except at separations of exactly half a period (where both images
/// are equally near).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MinImage {
    l: [f64; 3],
    half: [f64; 3],
}

impl MinImage {
    pub(crate) fn new(domain: &Domain) -> Self {
        let lz = domain.lz();
        Self {
            l: [domain.lx(), domain.ly(), lz.unwrap_or(f64::INFINITY)],
            half: [0.5 * domain.lx(), 0.5 * domain.ly(), lz.map_or(f64::INFINITY, |l| 0.5 * l)],
        }
    }

    #[inline(always)]
    pub(crate) fn apply(&self, mut d: Vec3) -> Vec3 {
        if d.x.abs() > self.half[0] {
            d.x -= self.l[0] * (d.x / self.l[0]).round();
        }
        if d.y.abs() > self.half[1] {
            d.y -= self.l[1] * (d.y / self.l[1]).round();
        }
        if d.z.abs() > self.half[2] {
            d.z -= self.l[2] * (d.z / self.l[2]).round();
        }
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_domain_min_image() {
        let film = Domain::film(3.0, 5.0).unwrap();
        let bulk = Domain::periodic(3.0, 5.0, 7.0).unwrap();
        let mut s = 0x1234_5678_9abc_def0_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..10_000 {
            let d = Vec3::new(40.0 * next() - 20.0, 40.0 * next() - 20.0, 40.0 * next() - 20.0);
            for dom in [film, bulk] {
                let a = MinImage::new(&dom).apply(d);
                let b = dom.min_image(d);
                assert!((a - b).abs().max_element() < 1e-12, "{a} vs {b}");
            }
        }
        // film: z is never reduced
        assert_eq!(MinImage::new(&film).apply(Vec3::new(0.0, 0.0, 1e9)).z, 1e9);
    }
}
