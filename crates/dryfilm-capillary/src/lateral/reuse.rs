//! The cached visibility list of [`LateralCapillary`](super::LateralCapillary):
//! the screened pairs (i, j, β) of the last fresh search, their separations
//! at that time and the reference positions, reused like a Verlet list
//! while every protruding sphere stays within δ_β of its reference.

use super::LateralLaw;
use crate::bessel::k0_k1;
use dryfilm_core::{SystemView, Vec3};
use serde::{Deserialize, Serialize};

/// One directed visibility found by a fresh search: sphere `i` sees `j`
/// with the one-sided ratio `beta`; separation x_j − x_i = (dx, dy) \[m\].
#[derive(Debug, Clone, Copy)]
pub(super) struct Directed {
    pub i: u32,
    pub j: u32,
    pub beta: f64,
    pub dx: f64,
    pub dy: f64,
}

/// The directed visibilities of one fresh search, where the search left
/// them: `blocks[k].found` holds those seen from the protruding spheres
/// `active[k·block .. (k+1)·block]` (ascending storage indices), in
/// (i, distance, id) order.
pub(super) struct Found<'a> {
    pub active: &'a [u32],
    pub block: usize,
    pub blocks: &'a [super::Block],
}

impl Found<'_> {
    /// The one-sided β of `i` seeing `j`, if the search found it.
    fn beta(&self, i: u32, j: u32) -> Option<f64> {
        let k = self.active.binary_search(&i).ok()? / self.block;
        let found = &self.blocks.get(k)?.found;
        let lo = found.partition_point(|e| e.i < i);
        found[lo..].iter().take_while(|e| e.i == i).find(|e| e.j == j).map(|e| e.beta)
    }
}

/// One cached pair a–b: F_a += 2πγ Q_a Q_b g(L̂)/L̂ β_a d, F_b −= … β_b d,
/// with d = (dx, dy) + u_b − u_a the separation at the last build plus the
/// horizontal displacements since then.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(super) struct Link {
    pub a: u32,
    pub b: u32,
    pub beta_a: f64,
    pub beta_b: f64,
    pub dx: f64,
    pub dy: f64,
    /// Contact distance r_a + r_b \[m\].
    pub lc: f64,
}

/// The visibility list and what it was built from: everything the reuse
/// decision and the reused forces read, so a copy (a checkpoint's,
/// through serde) takes the same decisions.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct VisCache {
    /// A list is held and may be reused (subject to the checks).
    pub valid: bool,
    /// Evaluations served by the current list, the building one included.
    pub age: u64,
    lx: f64,
    ly: f64,
    ids: Vec<u32>,
    radius: Vec<f64>,
    protr: Vec<bool>,
    /// Horizontal positions at the build \[m\].
    reference: Vec<[f64; 2]>,
    /// Horizontal displacement since the build, minimum image \[m\]
    /// (filled for protruding spheres by [`reusable`](Self::reusable)).
    disp: Vec<[f64; 2]>,
    /// Squared rebuild threshold (δ_β r_min)² \[m²\].
    threshold2: f64,
    pub links: Vec<Link>,
}

impl VisCache {
    /// Drops the list (the next evaluation searches afresh).
    pub fn clear(&mut self) {
        self.valid = false;
        self.links.clear();
    }

    /// Checks that a deserialised cache is consistent (so that its use
    /// cannot index out of bounds): one id, radius, protrusion flag,
    /// reference and displacement per sphere; every link a < b between
    /// spheres of the list; no links without a valid list. `Err` says what is wrong.
    pub fn check_consistent(&self) -> Result<(), String> {
        let n = self.ids.len();
        let lens = [
            ("radii", self.radius.len()),
            ("protrusion flags", self.protr.len()),
            ("reference positions", self.reference.len()),
            ("displacements", self.disp.len()),
        ];
        for (what, len) in lens {
            if len != n {
                return Err(format!("{len} {what} for {n} ids"));
            }
        }
        if !self.valid && !self.links.is_empty() {
            return Err(format!("{} links without a valid list", self.links.len()));
        }
        if let Some(l) = self.links.iter().find(|l| !(l.a < l.b && (l.b as usize) < n)) {
            return Err(format!("link ({}, {}) does not name two spheres a < b of {n}", l.a, l.b));
        }
        Ok(())
    }

    /// Whether the list may serve the system `sys` whose protrusion flags
    /// are `protr`: same spheres in the same storage order (ids), radii,
    /// box and protrusion set, the list younger than `max_age`
    /// evaluations, and no protruding sphere displaced horizontally by more
    /// than the threshold (a non-finite displacement also fails). On
    /// success the displacements are stored and the age advanced; on
    /// failure the list is dropped.
    pub fn reusable(&mut self, sys: &SystemView<'_>, protr: &[bool], max_age: u64) -> bool {
        let ok = self.check(sys, protr, max_age);
        self.settle(ok);
        ok
    }

    /// Acts on a reuse decision taken by [`check`](Self::check): advances
    /// the age (reuse) or drops the list.
    pub fn settle(&mut self, reuse: bool) {
        if reuse {
            self.age += 1;
        } else {
            self.clear();
        }
    }

    /// The decision [`reusable`](Self::reusable) would take, without
    /// advancing the age or dropping the list.
    pub fn would_reuse(&mut self, sys: &SystemView<'_>, protr: &[bool], max_age: u64) -> bool {
        self.check(sys, protr, max_age)
    }

    fn check(&mut self, sys: &SystemView<'_>, protr: &[bool], max_age: u64) -> bool {
        let p = sys.particles;
        if !self.valid
            || self.age >= max_age
            || sys.domain.lx() != self.lx
            || sys.domain.ly() != self.ly
            || p.ids() != self.ids.as_slice()
            || p.radius() != self.radius.as_slice()
            || protr != self.protr.as_slice()
        {
            return false;
        }
        let thr2 = self.threshold2;
        let (half_x, half_y) = (0.5 * self.lx, 0.5 * self.ly);
        for (k, x) in p.pos().iter().enumerate() {
            if protr[k] {
                let r = self.reference[k];
                let (mut ux, mut uy) = (x.x - r[0], x.y - r[1]);
                // minimum image (only needed beyond half a period)
                if ux.abs() > half_x || uy.abs() > half_y {
                    let u = sys.domain.min_image(Vec3::new(ux, uy, 0.0));
                    (ux, uy) = (u.x, u.y);
                }
                let u2 = ux * ux + uy * uy;
                if u2 > thr2 || u2.is_nan() {
                    return false;
                }
                self.disp[k] = [ux, uy];
            }
        }
        true
    }

    /// Turns the directed visibilities of a fresh search (`found`) into the
    /// pair list and stores the reference state. `delta` is δ_β/r \[-\]
    /// (> 0); the threshold is δ_β times the smallest protruding radius.
    ///
    /// Each pair a < b becomes one link, in (a, b) order, with β_ab and β_ba
    /// (0 for a direction the search did not find) and the separation seen
    /// from a. The records are read where the search left them (the
    /// reverse of each found by binary search), not copied and sorted: a
    /// copy is 32 B per directed visible pair, ≈ 470 B per sphere of peak
    /// RSS in a protruding monolayer (measured, `examples/scaling.rs`).
    pub fn build(&mut self, sys: &SystemView<'_>, protr: &[bool], found: &Found<'_>, symmetric: bool, delta: f64) {
        let p = sys.particles;
        let n = p.len();
        if n > u32::MAX as usize {
            self.clear();
            return;
        }
        let radius = p.radius();
        self.lx = sys.domain.lx();
        self.ly = sys.domain.ly();
        self.ids.clear();
        self.ids.extend_from_slice(p.ids());
        self.radius.clear();
        self.radius.extend_from_slice(radius);
        self.protr.clear();
        self.protr.extend_from_slice(protr);
        self.reference.clear();
        self.reference.extend(p.pos().iter().map(|x| [x.x, x.y]));
        self.disp.clear();
        self.disp.resize(n, [0.0; 2]);
        let r_min = radius.iter().zip(protr).filter(|(_, &on)| on).map(|(&r, _)| r).fold(f64::INFINITY, f64::min);
        let t = delta * r_min;
        self.threshold2 = t * t;
        // sized exactly (a record from i is a link unless j's record of i
        // lists the pair): a list grown by doubling would hold up to twice
        // its ≈ 3.6 links per protruding sphere, 48 B each
        let count =
            found.blocks.iter().flat_map(|b| &b.found).filter(|e| e.i < e.j || found.beta(e.j, e.i).is_none()).count();
        self.links.clear();
        if self.links.capacity() > count + count / 8 {
            self.links = Vec::new();
        }
        self.links.reserve_exact(count);
        for e in found.blocks.iter().flat_map(|b| &b.found) {
            // (a, b, β_ab, β_ba, separation x_b − x_a), a < b
            let (a, b, b_ab, b_ba, dx, dy) = if e.i < e.j {
                (e.i, e.j, e.beta, found.beta(e.j, e.i).unwrap_or(0.0), e.dx, e.dy)
            } else if found.beta(e.j, e.i).is_none() {
                (e.j, e.i, 0.0, e.beta, -e.dx, -e.dy)
            } else {
                continue; // listed with the record seen from e.j
            };
            let (beta_a, beta_b) = if symmetric {
                let m = 0.5 * (b_ab + b_ba);
                (m, m)
            } else {
                (b_ab, b_ba)
            };
            let lc = radius[a as usize] + radius[b as usize];
            self.links.push(Link { a, b, beta_a, beta_b, dx, dy, lc });
        }
        // (a, b) is unique: the order is that of a sort of the records by (a, b, seen from b)
        self.links.sort_unstable_by_key(|l| (l.a, l.b));
        self.valid = true;
        self.age = 1;
    }

    /// Adds the forces of the cached pairs at the current charges `charge`
    /// \[m\] and displacements; `two_pi_gamma` = 2πγ \[N/m\].
    pub fn evaluate(&self, charge: &[f64], law: LateralLaw, two_pi_gamma: f64, force: &mut [Vec3]) {
        match law {
            // g(L̂)/L̂ = 1/L̂², L̂ = max(L, lc)
            LateralLaw::InverseDistance => {
                self.evaluate_with(charge, two_pi_gamma, force, |l2, lc| 1.0 / l2.max(lc * lc))
            }
            LateralLaw::BesselK1 { q } => self.evaluate_with(charge, two_pi_gamma, force, move |l2, lc| {
                let lh = l2.sqrt().max(lc);
                q * k0_k1(q * lh).1 / lh
            }),
        }
    }

    #[inline(always)]
    fn evaluate_with<K: Fn(f64, f64) -> f64>(&self, charge: &[f64], c: f64, force: &mut [Vec3], kern: K) {
        let disp = &self.disp;
        let links = &self.links[..];
        // links are sorted by a: sphere a's share is summed in registers
        let mut k = 0;
        while k < links.len() {
            let a = links[k].a;
            let ai = a as usize;
            let ua = disp[ai];
            let ca = c * charge[ai];
            let (mut sx, mut sy) = (0.0, 0.0);
            while k < links.len() && links[k].a == a {
                let l = &links[k];
                let bi = l.b as usize;
                let ub = disp[bi];
                let dx = l.dx + (ub[0] - ua[0]);
                let dy = l.dy + (ub[1] - ua[1]);
                let fac = ca * charge[bi] * kern(dx * dx + dy * dy, l.lc);
                let (fx, fy) = (fac * dx, fac * dy);
                sx += l.beta_a * fx;
                sy += l.beta_a * fy;
                let fb = &mut force[bi];
                fb.x -= l.beta_b * fx;
                fb.y -= l.beta_b * fy;
                k += 1;
            }
            let fa = &mut force[ai];
            fa.x += sx;
            fa.y += sy;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(a: u32, b: u32) -> Link {
        Link { a, b, beta_a: 1.0, beta_b: 1.0, dx: 0.0, dy: 0.0, lc: 1.0 }
    }

    #[test]
    fn consistency_check_names_what_is_wrong() {
        let ok = VisCache {
            valid: true,
            age: 1,
            ids: vec![0, 1, 2],
            radius: vec![1.0; 3],
            protr: vec![true; 3],
            reference: vec![[0.0; 2]; 3],
            disp: vec![[0.0; 2]; 3],
            links: vec![link(0, 1), link(1, 2)],
            ..VisCache::default()
        };
        assert_eq!(ok.check_consistent(), Ok(()));
        assert_eq!(VisCache::default().check_consistent(), Ok(()));
        type Case = (&'static str, fn(&mut VisCache));
        let cases: [Case; 5] = [
            ("2 radii for 3 ids", |c| c.radius.truncate(2)),
            ("4 displacements", |c| c.disp.push([0.0; 2])),
            ("link (1, 3)", |c| c.links.push(link(1, 3))),
            ("link (2, 1)", |c| c.links.push(link(2, 1))),
            ("2 links without a valid list", |c| c.valid = false),
        ];
        for (want, f) in cases {
            let mut c = ok.clone();
            f(&mut c);
            let e = c.check_consistent().unwrap_err();
            assert!(e.contains(want), "{want}: {e}");
        }
    }
}
