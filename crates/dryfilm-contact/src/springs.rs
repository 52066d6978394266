//! One step of the MDR spring row of a contact, four springs per lane
//! vector ([`dryfilm_core::lanes`]), AVX2 where the CPU has it.
//!
//! The row is the [`TangentialModel::Mdr`](crate::TangentialModel::Mdr)
//! law's inner loop: for each spring k in contact, rotate its displacement
//! into the current tangent plane with its magnitude kept, add the step's
//! tangential displacement, and clamp it to its Coulomb limit. Every lane
//! performs the IEEE operations of the scalar loop in the scalar loop's
//! order (no fused multiply–add), and the springs' sum is taken in spring
//! order afterwards, so the result is bit-identical to the scalar loop on
//! every backend (tested below against that loop, `row_scalar` in the
//! tests, and through the contact laws' closed-form tests).
//!
//! Units: displacements \[m\], `w`, `delta`, `r_eff` \[m\], `lim_per_uz`
//! \[1\] (the Coulomb limit \[m\] of a spring per metre of its normal
//! displacement).

use crate::law::MDR_SPRINGS;
use dryfilm_core::lanes::{Lanes, LANES};
use dryfilm_core::simd::{dispatch, Backend, LanesOp};
use dryfilm_core::Vec3;

const _: () = assert!(MDR_SPRINGS == 2 * LANES, "the row is two lane vectors");

/// One step of the spring row (all lengths \[m\]).
pub(crate) struct Row<'a> {
    /// Spring displacements; those from `n_in` on are set to zero.
    pub springs: &'a mut [Vec3; MDR_SPRINGS],
    /// Springs in contact (1..=`MDR_SPRINGS`).
    pub n_in: usize,
    /// Unit contact normal.
    pub n: Vec3,
    /// Tangential displacement of this step, `dt · u_t`.
    pub du: Vec3,
    /// Spring spacing.
    pub w: f64,
    /// Overlap δ.
    pub delta: f64,
    /// R*.
    pub r_eff: f64,
    /// Coulomb limit per unit normal displacement of a spring.
    pub lim_per_uz: f64,
}

impl Row<'_> {
    /// Steps the row and returns the sum of the springs in contact \[m\].
    #[inline]
    pub(crate) fn step(self) -> Vec3 {
        dispatch(Backend::Auto, self)
    }
}

impl LanesOp for Row<'_> {
    type Output = Vec3;

    #[inline(always)]
    fn run<S: Lanes>(self, s: S) -> Vec3 {
        let sp = self.springs;
        let zero = s.splat(0.0);
        let one = s.splat(1.0);
        let (nx, ny, nz) = (s.splat(self.n.x), s.splat(self.n.y), s.splat(self.n.z));
        let (dux, duy, duz) = (s.splat(self.du.x), s.splat(self.du.y), s.splat(self.du.z));
        let (w, delta, r_eff, lpu) =
            (s.splat(self.w), s.splat(self.delta), s.splat(self.r_eff), s.splat(self.lim_per_uz));
        let chunks = if self.n_in > LANES { 2 } else { 1 };
        for c in 0..chunks {
            let b = c * LANES;
            let col = |f: fn(&Vec3) -> f64| s.from_array([f(&sp[b]), f(&sp[b + 1]), f(&sp[b + 2]), f(&sp[b + 3])]);
            let (sx, sy, sz) = (col(|v| v.x), col(|v| v.y), col(|v| v.z));
            // project_spring: rotate into the plane normal to n, magnitude
            // kept; springs already in it (sn = 0: zero springs, and every
            // spring of the substrate's fixed normal) are kept as they are
            let sn = s.add(s.add(s.mul(sx, nx), s.mul(sy, ny)), s.mul(sz, nz));
            let (px, py, pz) = if s.to_array(sn).iter().all(|&x| x == 0.0) {
                (sx, sy, sz)
            } else {
                let s2 = s.add(s.add(s.mul(sx, sx), s.mul(sy, sy)), s.mul(sz, sz));
                let p2 = s.sub(s2, s.mul(sn, sn));
                let f = s.sqrt(s.div(s2, p2));
                let in_plane = s.and(s.le(sn, zero), s.le(zero, sn));
                let rotated = s.lt(zero, p2);
                let proj = |sc, nc| s.select(in_plane, sc, s.select(rotated, s.mul(s.sub(sc, s.mul(sn, nc)), f), zero));
                (proj(sx, nx), proj(sy, ny), proj(sz, nz))
            };
            let mut vx = s.add(px, dux);
            let mut vy = s.add(py, duy);
            let mut vz = s.add(pz, duz);
            // the Coulomb limit of spring k at x_k = (k + ½) w
            let bf = b as f64;
            let x = s.mul(s.from_array([bf + 0.5, bf + 1.5, bf + 2.5, bf + 3.5]), w);
            let lim = s.mul(lpu, s.max(s.sub(delta, s.div(s.mul(x, x), r_eff)), zero));
            let v2 = s.add(s.add(s.mul(vx, vx), s.mul(vy, vy)), s.mul(vz, vz));
            let g = s.select(s.lt(s.mul(lim, lim), v2), s.div(lim, s.sqrt(v2)), one);
            let inside = s.mask([b < self.n_in, b + 1 < self.n_in, b + 2 < self.n_in, b + 3 < self.n_in]);
            vx = s.select(inside, s.mul(vx, g), zero);
            vy = s.select(inside, s.mul(vy, g), zero);
            vz = s.select(inside, s.mul(vz, g), zero);
            let (ax, ay, az) = (s.to_array(vx), s.to_array(vy), s.to_array(vz));
            for l in 0..LANES {
                sp[b + l] = Vec3::new(ax[l], ay[l], az[l]);
            }
        }
        if chunks == 1 {
            sp[LANES..].fill(Vec3::ZERO);
        }
        // in spring order, as the scalar loop adds them
        let mut sum = Vec3::ZERO;
        for v in &sp[..self.n_in] {
            sum += *v;
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dryfilm_core::lanes::Scalar4;
    use proptest::prelude::*;

    /// The scalar loop's rotation of a spring into the plane normal to `n`,
    /// magnitude kept (the law's code before the lanes): springs already
    /// in the plane are returned as they are.
    fn project_spring(s: Vec3, n: Vec3) -> Vec3 {
        let sn = s.dot(n);
        if sn == 0.0 {
            return s;
        }
        let s2 = s.length_squared();
        let p2 = s2 - sn * sn;
        if p2 > 0.0 {
            (s - sn * n) * (s2 / p2).sqrt()
        } else {
            Vec3::ZERO
        }
    }

    /// The law's scalar spring loop before the lanes, which they reproduce.
    fn row_scalar(row: Row<'_>) -> Vec3 {
        let s = row.springs;
        s[row.n_in..].fill(Vec3::ZERO);
        let mut sum = Vec3::ZERO;
        for (k, sk) in s.iter_mut().enumerate().take(row.n_in) {
            let x = (k as f64 + 0.5) * row.w;
            let mut v = project_spring(*sk, row.n) + row.du;
            let lim = row.lim_per_uz * (row.delta - x * x / row.r_eff).max(0.0);
            let v2 = v.length_squared();
            if v2 > lim * lim {
                v *= lim / v2.sqrt();
            }
            *sk = v;
            sum += v;
        }
        sum
    }

    fn unit(theta: f64, phi: f64) -> Vec3 {
        Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
    }

    /// A step of a contact whose normal turned from `n0` to `n`: some
    /// springs zero, some in the old plane, some already in the new one,
    /// with limits that make some slip and some stick.
    struct Case {
        springs: [Vec3; MDR_SPRINGS],
        n_in: usize,
        n: Vec3,
        du: Vec3,
        w: f64,
        delta: f64,
        r_eff: f64,
        lim_per_uz: f64,
    }

    impl Case {
        fn new(seed: [f64; 6], n_in: usize, n_ang: (f64, f64), tilt: f64) -> Self {
            let n = unit(n_ang.0, n_ang.1);
            let n0 = unit(n_ang.0 + tilt, n_ang.1 - tilt);
            let mut springs = [Vec3::ZERO; MDR_SPRINGS];
            for (k, sk) in springs.iter_mut().enumerate() {
                let a = Vec3::new(seed[k % 6], seed[(k + 1) % 6], seed[(k + 2) % 6]) * 1e-10;
                *sk = match k % 4 {
                    0 => a - a.dot(n0) * n0,
                    1 => a - a.dot(n) * n,
                    2 if k < 4 => Vec3::ZERO,
                    _ => a,
                };
            }
            let r_eff = 12.5e-9;
            let delta = 0.3e-9 * (1.0 + seed[0].abs());
            let a = (r_eff * delta).sqrt();
            let du = Vec3::new(seed[3], seed[4], seed[5]) * 3e-11;
            Case {
                springs,
                n_in,
                n,
                du: du - du.dot(n) * n,
                w: a / (n_in as f64 - 0.25),
                delta,
                r_eff,
                // from all springs slipping to none (0.002–20 × |seed[1]|)
                lim_per_uz: 0.2 * seed[1].abs() * 10f64.powf(2.0 * seed[2]),
            }
        }

        fn row<'a>(&self, springs: &'a mut [Vec3; MDR_SPRINGS]) -> Row<'a> {
            *springs = self.springs;
            Row {
                springs,
                n_in: self.n_in,
                n: self.n,
                du: self.du,
                w: self.w,
                delta: self.delta,
                r_eff: self.r_eff,
                lim_per_uz: self.lim_per_uz,
            }
        }
    }

    fn bits(v: &[Vec3]) -> Vec<[u64; 3]> {
        v.iter().map(|x| [x.x.to_bits(), x.y.to_bits(), x.z.to_bits()]).collect()
    }

    /// Steps `c` with the scalar loop, the portable backend and the
    /// dispatched one; checks that all three agree bit for bit and returns
    /// the scalar loop's springs.
    fn same_on_every_backend(c: &Case) -> Result<[Vec3; MDR_SPRINGS], TestCaseError> {
        let [mut reference, mut portable, mut auto] = [[Vec3::ZERO; MDR_SPRINGS]; 3];
        let sum_ref = row_scalar(c.row(&mut reference));
        let sum_portable = c.row(&mut portable).run(Scalar4);
        let sum_auto = c.row(&mut auto).step();
        prop_assert_eq!(bits(&reference), bits(&portable));
        prop_assert_eq!(bits(&reference), bits(&auto));
        prop_assert_eq!(bits(&[sum_ref, sum_ref]), bits(&[sum_portable, sum_auto]));
        Ok(reference)
    }

    proptest! {
        /// Both backends give the scalar loop's springs and sum, bit for bit.
        #[test]
        fn lanes_are_the_scalar_loop_bit_for_bit(
            seed in proptest::array::uniform6(-1.0f64..1.0),
            n_in in 1usize..=MDR_SPRINGS,
            th in 0.0f64..std::f64::consts::PI, ph in -std::f64::consts::PI..std::f64::consts::PI, tilt in prop_oneof![Just(0.0), -0.1f64..0.1],
        ) {
            same_on_every_backend(&Case::new(seed, n_in, (th, ph), tilt))?;
        }

        /// The same on the substrate's fixed normal, where every spring is
        /// in the plane (z = 0) and the rotation is skipped.
        #[test]
        fn lanes_are_the_scalar_loop_on_the_substrate(
            seed in proptest::array::uniform6(-1.0f64..1.0),
            n_in in 1usize..=MDR_SPRINGS,
        ) {
            let mut c = Case::new(seed, n_in, (0.0, 0.0), 0.0);
            c.n = Vec3::Z;
            c.du.z = 0.0;
            for sk in &mut c.springs {
                sk.z = 0.0;
            }
            let springs = same_on_every_backend(&c)?;
            prop_assert!(springs.iter().all(|v| v.z == 0.0));
        }
    }

    /// A spring on its limit is clamped to it, one inside it is kept, one
    /// out of contact is cleared (values checked by hand, not by the
    /// scalar loop).
    #[test]
    fn clamp_and_clear_by_hand() {
        let n = Vec3::Z;
        let mut springs = [Vec3::new(1e-9, 0.0, 0.0); MDR_SPRINGS];
        let (r_eff, delta, w) = (1e-8, 1e-9, 1e-9);
        // spring 0 at x = 0.5 nm: u_z = δ − x²/R* = 1 − 0.025 = 0.975 nm; limit 0.5 · 0.975 nm
        // spring 1 at x = 1.5 nm: u_z = 1 − 0.225 = 0.775 nm; limit 0.3875 nm
        let sum = Row {
            springs: &mut springs,
            n_in: 2,
            n,
            du: Vec3::new(-0.6e-9, 0.0, 0.0),
            w,
            delta,
            r_eff,
            lim_per_uz: 0.5,
        }
        .step();
        // both springs at 0.4 nm: spring 0 keeps it (below 0.4875), spring 1 is clamped to 0.3875
        assert!((springs[0].x - 0.4e-9).abs() < 1e-24, "{}", springs[0].x);
        assert!((springs[1].x - 0.3875e-9).abs() < 1e-21, "{}", springs[1].x);
        assert!(springs[2..].iter().all(|v| *v == Vec3::ZERO));
        assert!((sum.x - 0.7875e-9).abs() < 1e-21);
    }
}
