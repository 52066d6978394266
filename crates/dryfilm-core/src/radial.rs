//! Radial laws: central, history-free, velocity-free sphere–sphere forces.
//!
//! A [`RadialForce`] maps one pair — its surface gap H, the radii r_i, r_j
//! (and R* = r_i r_j/(r_i + r_j)) and the two spheres' [`Tag`]s — to a signed
//! force magnitude along the line of centres (positive = repulsive). That is
//! all a double layer, a van der Waals law, a Yukawa or a depletion law
//! needs: no velocities, no history, no torque. In exchange the engine runs
//! such laws on its fast path: a structure-of-arrays neighbour list of their
//! own and a branch-free loop over four pairs at a time ([`Lanes`]),
//! vectorised with the CPU's widest supported instructions.
//!
//! * Write [`RadialForce::force`] (and [`RadialForce::energy`] when the law is
//!   conservative): the law works, on the fast path, evaluated lane by lane.
//! * Also write [`RadialForce::force_lanes`] with the [`Lanes`] operations
//!   (everything `#[inline(always)]`) and it is vectorised too. It must return
//!   the same bits as `force` lane by lane (tests check it for the built-in laws).
//!
//! Composition as for the other traits: `()` is the zero law, `Option<R>` a
//! runtime switch, a tuple of up to 8 laws a law (forces summed in order,
//! cutoff the largest). [`Central`] turns a radial law into a [`PairForce`]
//! (for the test kit, the tabulation helpers or a scene's ordinary pair slot).
//!
//! Units: gaps and radii \[m\], forces \[N\], energies \[J\].

use crate::force::{sum_stiffness, Body, PairForce, PairGeom, PairOut, Stiffness};
use crate::lanes::{Lanes, LANES};

/// A small per-sphere word the engine hands to radial laws: the species in
/// the low 16 bits and the wet/dry state in bit 16 (dry: the sphere's bottom
/// is at or above the gas–liquid interface, max(z − r, 0) ≥ h over a substrate; `dryfilm::sim::is_dry`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Tag(pub u32);

impl Tag {
    /// The dry bit.
    pub const DRY: u32 = 1 << 16;
    /// The tag of a sphere of `species`, dry or wet.
    #[inline(always)]
    #[must_use]
    pub const fn new(species: u16, dry: bool) -> Self {
        Tag(species as u32 | if dry { Self::DRY } else { 0 })
    }
    /// The tag of `body` (its species and dry flag).
    #[inline(always)]
    #[must_use]
    pub const fn of(body: &Body) -> Self {
        Self::new(body.species, body.dry)
    }
    /// Species (material index).
    #[inline(always)]
    #[must_use]
    pub const fn species(self) -> u16 {
        (self.0 & 0xffff) as u16
    }
    /// True when the sphere is out of the liquid.
    #[inline(always)]
    #[must_use]
    pub const fn is_dry(self) -> bool {
        self.0 & Self::DRY != 0
    }
}

/// One pair as a radial law sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialPair {
    /// Surface gap H = |x_j − x_i| − r_i − r_j \[m\]; negative means overlap.
    pub gap: f64,
    /// Radius of sphere i \[m\].
    pub ri: f64,
    /// Radius of sphere j \[m\].
    pub rj: f64,
    /// Effective radius R* = r_i r_j/(r_i + r_j) \[m\].
    pub reff: f64,
    /// Tag of sphere i.
    pub ti: Tag,
    /// Tag of sphere j.
    pub tj: Tag,
}

impl RadialPair {
    /// The pair at gap `gap` \[m\] of spheres of radii `ri`, `rj` \[m\] with tags `ti`, `tj`.
    #[inline(always)]
    #[must_use]
    pub fn new(gap: f64, ri: f64, rj: f64, ti: Tag, tj: Tag) -> Self {
        Self { gap, ri, rj, reff: ri * rj / (ri + rj), ti, tj }
    }
    /// The pair of a [`PairGeom`] (its gap, radii and the bodies' tags).
    #[inline(always)]
    #[must_use]
    pub fn of(g: &PairGeom) -> Self {
        Self::new(g.gap, g.i.radius, g.j.radius, Tag::of(&g.i), Tag::of(&g.j))
    }
}

/// Four pairs (one per lane) as a radial law sees them on the fast path:
/// sphere i with four partners j. The tags are read on demand
/// ([`RadialLanes::ti`], [`RadialLanes::tj`]), so a law that ignores them
/// costs no loads.
#[derive(Debug, Clone, Copy)]
pub struct RadialLanes<'a, S: Lanes> {
    /// Surface gaps \[m\].
    pub gap: S::F,
    /// Radii of the spheres i \[m\].
    pub ri: S::F,
    /// Radii of the spheres j \[m\].
    pub rj: S::F,
    /// Effective radii R* = r_i r_j/(r_i + r_j) \[m\].
    pub reff: S::F,
    /// Tags of all spheres (storage order), with one extra entry at the end
    /// for padding lanes.
    pub tags: &'a [Tag],
    /// Storage indices of the spheres i of the four lanes.
    pub i: [u32; LANES],
    /// Storage indices of the partners j.
    pub j: [u32; LANES],
}

impl<S: Lanes> RadialLanes<'_, S> {
    /// Tag of sphere i of lane `k`.
    #[inline(always)]
    #[must_use]
    pub fn ti(&self, k: usize) -> Tag {
        self.tags.get(self.i[k] as usize).copied().unwrap_or_default()
    }
    /// Tag of partner j of lane `k`.
    #[inline(always)]
    #[must_use]
    pub fn tj(&self, k: usize) -> Tag {
        self.tags.get(self.j[k] as usize).copied().unwrap_or_default()
    }
    /// A lane mask: lanes whose two spheres satisfy `f(ti, tj)`.
    #[inline(always)]
    #[must_use]
    pub fn tag_mask(&self, s: S, f: impl Fn(Tag, Tag) -> bool) -> S::M {
        s.mask([
            f(self.ti(0), self.tj(0)),
            f(self.ti(1), self.tj(1)),
            f(self.ti(2), self.tj(2)),
            f(self.ti(3), self.tj(3)),
        ])
    }
    /// Lane `k` as a scalar [`RadialPair`].
    #[inline(always)]
    #[must_use]
    pub fn lane(&self, s: S, k: usize) -> RadialPair {
        RadialPair {
            gap: s.to_array(self.gap)[k],
            ri: s.to_array(self.ri)[k],
            rj: s.to_array(self.rj)[k],
            reff: s.to_array(self.reff)[k],
            ti: self.ti(k),
            tj: self.tj(k),
        }
    }
}

/// A central, history-free, velocity-free sphere–sphere law (see the
/// [module docs](self)).
pub trait RadialForce: Send + Sync {
    /// Largest surface gap \[m\] with a non-zero force; the law must return
    /// zero beyond it. `f64::NEG_INFINITY` means the law never acts.
    fn cutoff(&self) -> f64;
    /// Signed force magnitude \[N\] along the line of centres, positive =
    /// repulsive (sphere i is pushed away from j). Must be finite for every
    /// finite pair, including overlap.
    fn force(&self, p: &RadialPair) -> f64;
    /// Potential energy \[J\] with F = −dU/dH when the law is conservative, else `None`.
    fn energy(&self, _p: &RadialPair) -> Option<f64> {
        None
    }
    /// False when the law is switched off (lets the engine skip work).
    fn active(&self) -> bool {
        true
    }
    /// The law's effective stiffness |dF/dH| for spheres of radii `ri`, `rj`
    /// \[m\] under a compressive reference load `load` \[N\], for the
    /// time-step advisor ([`Stiffness`]; a radial law is velocity-free, so
    /// its damping is 0). Default `None`: unknown.
    fn stiffness(&self, _ri: f64, _rj: f64, _load: f64) -> Option<Stiffness> {
        None
    }
    /// [`force`](Self::force) for four pairs at once. The default evaluates
    /// the lanes one by one; override it with [`Lanes`] operations (all
    /// `#[inline(always)]`) for a vectorised law. It must return exactly
    /// `force` lane by lane.
    #[inline(always)]
    fn force_lanes<S: Lanes>(&self, s: S, p: &RadialLanes<'_, S>) -> S::F {
        s.from_array([
            self.force(&p.lane(s, 0)),
            self.force(&p.lane(s, 1)),
            self.force(&p.lane(s, 2)),
            self.force(&p.lane(s, 3)),
        ])
    }
}

impl RadialForce for () {
    fn cutoff(&self) -> f64 {
        f64::NEG_INFINITY
    }
    #[inline(always)]
    fn force(&self, _: &RadialPair) -> f64 {
        0.0
    }
    fn energy(&self, _: &RadialPair) -> Option<f64> {
        Some(0.0)
    }
    fn active(&self) -> bool {
        false
    }
    #[inline(always)]
    fn force_lanes<S: Lanes>(&self, s: S, _: &RadialLanes<'_, S>) -> S::F {
        s.splat(0.0)
    }
}

impl<R: RadialForce> RadialForce for Option<R> {
    fn cutoff(&self) -> f64 {
        self.as_ref().map_or(f64::NEG_INFINITY, R::cutoff)
    }
    #[inline(always)]
    fn force(&self, p: &RadialPair) -> f64 {
        match self {
            Some(r) => r.force(p),
            None => 0.0,
        }
    }
    fn energy(&self, p: &RadialPair) -> Option<f64> {
        self.as_ref().map_or(Some(0.0), |r| r.energy(p))
    }
    fn active(&self) -> bool {
        self.as_ref().is_some_and(R::active)
    }
    fn stiffness(&self, ri: f64, rj: f64, load: f64) -> Option<Stiffness> {
        self.as_ref().and_then(|r| r.stiffness(ri, rj, load))
    }
    #[inline(always)]
    fn force_lanes<S: Lanes>(&self, s: S, p: &RadialLanes<'_, S>) -> S::F {
        match self {
            Some(r) => r.force_lanes(s, p),
            None => s.splat(0.0),
        }
    }
}

macro_rules! impl_radial_tuples {
    ($($name:ident $idx:tt),+) => {
        impl<$($name: RadialForce),+> RadialForce for ($($name,)+) {
            fn cutoff(&self) -> f64 {
                f64::NEG_INFINITY $(.max(self.$idx.cutoff()))+
            }
            #[inline(always)]
            fn force(&self, p: &RadialPair) -> f64 {
                0.0 $(+ self.$idx.force(p))+
            }
            fn energy(&self, p: &RadialPair) -> Option<f64> {
                [$(self.$idx.energy(p)),+].iter().try_fold(0.0, |acc, e| e.map(|e| acc + e))
            }
            fn active(&self) -> bool {
                false $(|| self.$idx.active())+
            }
            fn stiffness(&self, ri: f64, rj: f64, load: f64) -> Option<Stiffness> {
                sum_stiffness(&[$(self.$idx.stiffness(ri, rj, load)),+])
            }
            #[inline(always)]
            fn force_lanes<S: Lanes>(&self, s: S, p: &RadialLanes<'_, S>) -> S::F {
                let acc = s.splat(0.0);
                $( let acc = s.add(acc, self.$idx.force_lanes(s, p)); )+
                acc
            }
        }
    };
}

impl_radial_tuples!(A 0);
impl_radial_tuples!(A 0, B 1);
impl_radial_tuples!(A 0, B 1, C 2);
impl_radial_tuples!(A 0, B 1, C 2, D 3);
impl_radial_tuples!(A 0, B 1, C 2, D 3, E 4);
impl_radial_tuples!(A 0, B 1, C 2, D 3, E 4, F 5);
impl_radial_tuples!(A 0, B 1, C 2, D 3, E 4, F 5, G 6);
impl_radial_tuples!(A 0, B 1, C 2, D 3, E 4, F 5, G 6, H 7);

/// A radial law used as an ordinary [`PairForce`]: force −F n on i (F the
/// law's signed magnitude), no torques, no history. For the test kit, the
/// tabulation helpers, or a scene's `pair` slot (the `radial` slot is the
/// fast path).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Central<R>(pub R);

impl<R: RadialForce> PairForce for Central<R> {
    type History = ();
    fn cutoff(&self) -> f64 {
        self.0.cutoff()
    }
    #[inline]
    fn eval(&self, g: &PairGeom, _: &mut (), _: f64) -> PairOut {
        if g.gap > self.0.cutoff() {
            return PairOut::ZERO;
        }
        PairOut::central(-self.0.force(&RadialPair::of(g)) * g.n)
    }
    fn energy(&self, g: &PairGeom) -> Option<f64> {
        self.0.energy(&RadialPair::of(g))
    }
    fn active(&self) -> bool {
        self.0.active()
    }
    fn stiffness(&self, i: &Body, j: &Body, load: f64) -> Option<Stiffness> {
        self.0.stiffness(i.radius, j.radius, load)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::Scalar4;
    use crate::Vec3;

    /// F = a/H² for 0 < H ≤ 1, zero beyond (a toy law with a scalar form only).
    struct InvSquare(f64);
    impl RadialForce for InvSquare {
        fn cutoff(&self) -> f64 {
            1.0
        }
        fn force(&self, p: &RadialPair) -> f64 {
            if p.gap > 1.0 {
                0.0
            } else {
                self.0 / (p.gap * p.gap)
            }
        }
        fn energy(&self, p: &RadialPair) -> Option<f64> {
            Some(if p.gap > 1.0 { 0.0 } else { self.0 / p.gap - self.0 })
        }
    }

    #[test]
    fn tags_pack_species_and_state() {
        let t = Tag::new(7, true);
        assert_eq!((t.species(), t.is_dry()), (7, true));
        assert_eq!(Tag::new(u16::MAX, false).species(), u16::MAX);
        assert!(!Tag::new(u16::MAX, false).is_dry());
        let b = Body { species: 3, dry: true, ..Default::default() };
        assert_eq!(Tag::of(&b), Tag::new(3, true));
    }

    #[test]
    fn tuple_sums_in_order_and_default_lanes_match_scalar() {
        let law = (InvSquare(2.0), (), Some(InvSquare(1.0)), None::<InvSquare>);
        assert_eq!(law.cutoff(), 1.0);
        let p = RadialPair::new(0.5, 1.0, 3.0, Tag::default(), Tag::default());
        assert_eq!(p.reff, 0.75);
        assert_eq!(law.force(&p), 12.0);
        // energy: 2/0.5 − 2 + 1/0.5 − 1
        assert_eq!(law.energy(&p), Some(3.0));
        let s = Scalar4;
        let gaps = [0.5, 2.0, 0.25, 1.0];
        let tags = [Tag::default(); 2];
        let l = RadialLanes::<Scalar4> {
            gap: gaps,
            ri: [1.0; 4],
            rj: [3.0; 4],
            reff: [0.75; 4],
            tags: &tags,
            i: [0; 4],
            j: [1; 4],
        };
        let v = law.force_lanes(s, &l);
        for k in 0..4 {
            let pk = RadialPair::new(gaps[k], 1.0, 3.0, Tag::default(), Tag::default());
            assert_eq!(v[k].to_bits(), law.force(&pk).to_bits(), "lane {k}");
        }
        assert!(!RadialForce::active(&()) && !None::<InvSquare>.active() && law.active());
    }

    #[test]
    fn central_adapter_is_a_repulsion_along_the_line_of_centres() {
        let b = Body { radius: 1.0, mass: 1.0, ..Default::default() };
        let g = PairGeom::new(Vec3::new(2.5, 0.0, 0.0), b, b);
        let out = Central(InvSquare(1.0)).eval(&g, &mut (), 0.0);
        // F = 1/0.25 = 4, pushing i (at the origin) towards −x
        assert_eq!(out.force, Vec3::new(-4.0, 0.0, 0.0));
        assert_eq!(out.torque_i, Vec3::ZERO);
        let far = PairGeom::new(Vec3::new(3.5, 0.0, 0.0), b, b);
        assert_eq!(Central(InvSquare(1.0)).eval(&far, &mut (), 0.0), PairOut::ZERO);
        assert_eq!(PairForce::energy(&Central(InvSquare(1.0)), &g), Some(1.0));
    }
}
