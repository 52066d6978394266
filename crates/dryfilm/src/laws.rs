//! The force set: every law of a simulation in one value, one slot per kind.
//!
//! | slot | trait | evaluated on | path |
//! |---|---|---|---|
//! | `pair` | [`PairForce`] | listed sphere pairs, with per-pair history (contact) | general pair loop |
//! | `radial` | [`RadialForce`] | listed sphere pairs, central and history-free (DLVO, Yukawa…) | vectorised fast path |
//! | `wall` | [`WallForce`] | each sphere vs the substrate | per-sphere pass |
//! | `body` | [`BodyForce`] | each sphere, with the interface | per-sphere pass |
//! | `many` | [`Force`] | the whole system through a neighbour query | many-body pass |
//!
//! Each slot is statically typed (a tuple of laws is a law, `()` is
//! nothing at zero cost, `Option` a runtime switch), and every slot is
//! reachable after [`Scene::build`](crate::Scene::build) through
//! [`Simulation::laws`](crate::Simulation::laws) and
//! [`Simulation::laws_mut`](crate::Simulation::laws_mut).

use dryfilm_core::{BodyForce, Force, PairForce, RadialForce, WallForce};

/// Every force law of a simulation (see the [module docs](self)).
///
/// ```
/// use dryfilm::laws::Forces;
/// use dryfilm::prelude::*;
/// let f = Forces::new().pair(HertzMindlin::paper()).radial(dryfilm::dlvo::paper_pair());
/// assert!(f.pair.restitution() > 0.0);
/// ```
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Forces<P = (), R = (), W = (), B = (), M = ()> {
    /// Sphere–sphere laws with per-pair history (contact), [`PairForce`].
    pub pair: P,
    /// Central, history-free sphere–sphere laws on the fast path, [`RadialForce`].
    pub radial: R,
    /// Sphere–substrate laws, [`WallForce`].
    pub wall: W,
    /// One-body laws that see the interface, [`BodyForce`].
    pub body: B,
    /// Many-body laws, [`Force`].
    pub many: M,
}

impl Forces {
    /// No laws at all.
    #[must_use]
    pub const fn new() -> Self {
        Forces { pair: (), radial: (), wall: (), body: (), many: () }
    }
}

impl<P, R, W, B, M> Forces<P, R, W, B, M> {
    /// The same set with the pair slot replaced.
    #[must_use]
    pub fn pair<P2: PairForce>(self, pair: P2) -> Forces<P2, R, W, B, M> {
        Forces { pair, radial: self.radial, wall: self.wall, body: self.body, many: self.many }
    }
    /// The same set with the radial slot replaced.
    #[must_use]
    pub fn radial<R2: RadialForce>(self, radial: R2) -> Forces<P, R2, W, B, M> {
        Forces { pair: self.pair, radial, wall: self.wall, body: self.body, many: self.many }
    }
    /// The same set with the wall slot replaced.
    #[must_use]
    pub fn wall<W2: WallForce>(self, wall: W2) -> Forces<P, R, W2, B, M> {
        Forces { pair: self.pair, radial: self.radial, wall, body: self.body, many: self.many }
    }
    /// The same set with the body slot replaced.
    #[must_use]
    pub fn body<B2: BodyForce>(self, body: B2) -> Forces<P, R, W, B2, M> {
        Forces { pair: self.pair, radial: self.radial, wall: self.wall, body, many: self.many }
    }
    /// The same set with the many-body slot replaced.
    #[must_use]
    pub fn many<M2: Force>(self, many: M2) -> Forces<P, R, W, B, M2> {
        Forces { pair: self.pair, radial: self.radial, wall: self.wall, body: self.body, many }
    }
}

/// What the engine needs of a force set: the five slots, each a law of its
/// kind. Implemented by [`Forces`]; a program may implement it for its own
/// struct of laws.
pub trait ForceSet: Send + Sync {
    /// The pair slot.
    type Pair: PairForce;
    /// The radial slot.
    type Radial: RadialForce;
    /// The wall slot.
    type Wall: WallForce;
    /// The body slot.
    type Body: BodyForce;
    /// The many-body slot.
    type Many: Force;
    /// The pair laws.
    fn pair_laws(&self) -> &Self::Pair;
    /// The radial laws.
    fn radial_laws(&self) -> &Self::Radial;
    /// The wall laws.
    fn wall_laws(&self) -> &Self::Wall;
    /// The body laws.
    fn body_laws(&self) -> &Self::Body;
    /// The many-body laws.
    fn many_laws(&self) -> &Self::Many;
    /// The many-body laws, mutably (they keep caches).
    fn many_laws_mut(&mut self) -> &mut Self::Many;
    /// The pair and radial laws with the many-body laws mutably, at once:
    /// the engine evaluates the three side by side.
    fn split_mut(&mut self) -> (&Self::Pair, &Self::Radial, &mut Self::Many);
}

impl<P: PairForce, R: RadialForce, W: WallForce, B: BodyForce, M: Force> ForceSet for Forces<P, R, W, B, M> {
    type Pair = P;
    type Radial = R;
    type Wall = W;
    type Body = B;
    type Many = M;
    #[inline(always)]
    fn pair_laws(&self) -> &P {
        &self.pair
    }
    #[inline(always)]
    fn radial_laws(&self) -> &R {
        &self.radial
    }
    #[inline(always)]
    fn wall_laws(&self) -> &W {
        &self.wall
    }
    #[inline(always)]
    fn body_laws(&self) -> &B {
        &self.body
    }
    #[inline(always)]
    fn many_laws(&self) -> &M {
        &self.many
    }
    #[inline(always)]
    fn many_laws_mut(&mut self) -> &mut M {
        &mut self.many
    }
    #[inline(always)]
    fn split_mut(&mut self) -> (&P, &R, &mut M) {
        (&self.pair, &self.radial, &mut self.many)
    }
}
