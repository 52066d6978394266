//! The whole state of a run as plain data: [`Checkpoint`], what
//! [`Simulation::checkpoint`](https://docs.rs/dryfilm) returns and
//! `restore` takes. It derives serde's traits, so any serde format can carry
//! it; dryfilm-io's `CheckpointFile` writes and reads it as a versioned,
//! checksummed binary file (postcard), atomically.
//!
//! A checkpoint is **lossless**: besides the particles and the histories it
//! keeps what the dynamics depend on that is not a function of the current
//! state alone, namely the positions at the last neighbour-list build
//! ([`Checkpoint::list_reference`]: the restored engine rebuilds its lists
//! from them, so the radial fast path sums the same lanes) and the state of
//! the many-body laws ([`Checkpoint::many_state`], a [`ForceState`]: the
//! lateral capillary force's visibility list). A run of N steps and a run
//! checkpointed at step k, restored and continued for N − k steps are then
//! the same, bit for bit.

use crate::{Domain, Error, History, InterfaceLaw, ParticleId, Particles, Result, Vec3};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::collections::{BTreeMap, HashSet};
use std::iter::Copied;
use std::slice;

/// What a checkpoint records about the interface: the law itself is code,
/// so the file keeps its state at the checkpoint time for a consistency
/// check on restart ([`Checkpoint::check_interface`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InterfaceRecord {
    /// Time at which the state was taken \[s\] (the checkpoint's time).
    pub time: f64,
    /// Film thickness h(time) \[m\] (`+∞` without interface).
    pub height: f64,
    /// dh/dt at that time \[m/s\].
    pub velocity: f64,
    /// Free-form description of the law (e.g. `constant-rate h0=1.5e-7 m rate=0.01 m/s`).
    pub law: String,
}

impl InterfaceRecord {
    /// Records the state of `law` at time `t` \[s\].
    pub fn from_law(law: &dyn InterfaceLaw, t: f64, description: impl Into<String>) -> Self {
        Self { time: t, height: law.height(t), velocity: law.velocity(t), law: description.into() }
    }
}

/// The saved state of a many-body law ([`crate::Force::save_state`]):
/// caches that the law's future forces depend on (the lateral capillary
/// force's visibility list, its reference positions and age), as serde
/// data. Empty for laws without such state.
///
/// A composite law (a tuple) keeps its members' parts side by side, each
/// with the member indices that lead to it in [`StatePart::path`] (a
/// flat list, so that decoding a file never recurses).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ForceState {
    /// One part per law that keeps state.
    pub parts: Vec<StatePart>,
}

/// One law's saved state within a [`ForceState`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StatePart {
    /// Member indices from the outermost composite down to the law (empty
    /// for a law that is the whole slot).
    pub path: Vec<u32>,
    /// Who wrote it (e.g. `dryfilm-capillary::LateralCapillary`): a law
    /// refuses a part written by another.
    pub law: String,
    /// Layout version of `data`, chosen by the law.
    pub version: u32,
    /// The law's state, in the [postcard](https://docs.rs/postcard) encoding
    /// (f64 as their IEEE-754 bits: lossless).
    pub data: Vec<u8>,
}

impl ForceState {
    /// No state.
    #[must_use]
    pub fn empty() -> Self {
        Self::default()
    }

    /// Whether no law keeps state here.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The state of one law named `law` (layout `version`), `value` encoded.
    ///
    /// `T`'s `Serialize` must not fail (derived implementations for plain
    /// data never do); if it does, the part holds no data and
    /// [`decode`](Self::decode) reports it as malformed on restore.
    #[must_use]
    pub fn encode<T: Serialize>(law: &str, version: u32, value: &T) -> Self {
        // sized first, then encoded into a buffer of exactly that size: a
        // growing buffer would hold up to twice the state (the lateral
        // force's list at 10⁶ spheres: ≈ 0.2 GB)
        let data = postcard::experimental::serialized_size(value)
            .and_then(|n| postcard::to_extend(value, Vec::with_capacity(n)))
            .unwrap_or_default();
        Self { parts: vec![StatePart { path: Vec::new(), law: law.to_string(), version, data }] }
    }

    /// The value stored by [`encode`](Self::encode) for `law` at layout
    /// `version`: `Ok(None)` when empty; [`Error::Mismatch`] when the state
    /// is another law's or of another version (naming both);
    /// [`Error::Malformed`] when it has several parts or does not decode.
    pub fn decode<T: DeserializeOwned>(&self, law: &str, version: u32) -> Result<Option<T>> {
        let part = match self.parts.as_slice() {
            [] => return Ok(None),
            [p] if p.path.is_empty() => p,
            _ => {
                return Err(Error::malformed(
                    "checkpoint",
                    format!(
                        "the many-body state for `{law}` has {} parts or a member path; expected one",
                        self.parts.len()
                    ),
                ))
            }
        };
        if part.law != law || part.version != version {
            return Err(Error::Mismatch {
                what: "many-body force state",
                expected: format!("`{law}` version {version} (this scene's law)"),
                found: format!("`{}` version {}", part.law, part.version),
            });
        }
        let (v, rest): (T, &[u8]) = postcard::take_from_bytes(&part.data).map_err(|e| {
            Error::malformed("checkpoint", format!("the many-body state of `{law}` does not decode: {e}"))
        })?;
        if !rest.is_empty() {
            return Err(Error::malformed(
                "checkpoint",
                format!("the many-body state of `{law}` has {} undecoded bytes", rest.len()),
            ));
        }
        Ok(Some(v))
    }

    /// The parts of composite member `index`, with that index taken off
    /// their paths (for a tuple's [`crate::Force::load_state`]).
    #[must_use]
    pub fn member(&self, index: u32) -> Self {
        let parts = self
            .parts
            .iter()
            .filter(|p| p.path.first() == Some(&index))
            .map(|p| StatePart { path: p.path[1..].to_vec(), ..p.clone() })
            .collect();
        Self { parts }
    }

    /// Adds `member`'s parts as those of composite member `index` (for a
    /// tuple's [`crate::Force::save_state`]).
    pub fn push_member(&mut self, index: u32, member: Self) {
        for mut p in member.parts {
            p.path.insert(0, index);
            self.parts.push(p);
        }
    }
}

/// Who writes a checkpoint by default (`created_by`).
const CREATED_BY: &str = concat!("dryfilm ", env!("CARGO_PKG_VERSION"));

/// The whole state of a run.
///
/// `H` is the pair-force history type (`PairForce::History` of the scene's
/// pair laws), `W` the wall-force history type. Everything is SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "H: Serialize, W: Serialize", deserialize = "H: DeserializeOwned, W: DeserializeOwned"))]
pub struct Checkpoint<H, W> {
    /// All particle arrays, ids and the next id, in storage order.
    pub particles: Particles,
    /// Per-pair histories keyed by [`crate::pair_key`] of the two ids.
    pub pair_histories: Vec<(u64, H)>,
    /// Per-sphere wall histories, in the storage order of `particles`.
    pub wall_histories: Vec<W>,
    /// Steps taken.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    /// Time step \[s\].
    pub dt: f64,
    /// Seed of the Brownian noise.
    pub seed: u64,
    /// Interface state at `time`.
    pub interface: InterfaceRecord,
    /// Integrator name (e.g. `explicit-euler`).
    pub integrator: String,
    /// The box.
    pub domain: Domain,
    /// Reference diameter d for h/d \[m\].
    pub diameter: f64,
    /// Systematic forces at this state \[N\], in storage order (empty: not stored, recompute).
    pub forces: Vec<Vec3>,
    /// Systematic torques at this state \[N m\], in storage order (empty: not stored).
    pub torques: Vec<Vec3>,
    /// Opaque extra state by name (integrator memory, scene text…), for
    /// whoever needs more.
    pub extra: BTreeMap<String, Vec<u8>>,
    /// Who wrote it (`dryfilm <version>` by default).
    pub created_by: String,
    /// Positions at the last neighbour-list build \[m\], in storage order
    /// (empty: the lists are rebuilt from the current positions at the
    /// next step, as after a storage sort; what a checkpoint of file
    /// format 1 restores to).
    pub list_reference: Vec<Vec3>,
    /// The many-body laws' saved state ([`crate::Force::save_state`];
    /// empty: they start afresh, e.g. the lateral capillary force with a
    /// fresh visibility search).
    pub many_state: ForceState,
    /// `(step, time [s])` at which the current `dt` took over (a phase
    /// schedule or `Simulation::set_dt`): the time after step n is
    /// `time + (n − step)·dt`. `(0, 0.0)` when `dt` has been the step since
    /// the start (and in files of format 1).
    pub dt_epoch: (u64, f64),
}

impl<H: History, W: History> Checkpoint<H, W> {
    /// A checkpoint of `particles` in `domain` at `step`, `time` \[s\] with
    /// time step `dt` \[s\] and noise `seed`; no histories, interface `+∞`,
    /// integrator name empty, diameter = mean diameter; fill in the rest.
    #[must_use]
    pub fn new(particles: Particles, domain: Domain, step: u64, time: f64, dt: f64, seed: u64) -> Self {
        let n = particles.len();
        let diameter = mean_diameter(&particles);
        Self {
            particles,
            pair_histories: Vec::new(),
            wall_histories: vec![W::default(); n],
            step,
            time,
            dt,
            seed,
            interface: InterfaceRecord { time, height: f64::INFINITY, velocity: 0.0, law: "none".into() },
            integrator: String::new(),
            domain,
            diameter,
            forces: Vec::new(),
            torques: Vec::new(),
            extra: BTreeMap::new(),
            created_by: CREATED_BY.to_string(),
            list_reference: Vec::new(),
            many_state: ForceState::empty(),
            dt_epoch: (0, 0.0),
        }
    }

    /// Checks the state for consistency: every particle array has the same
    /// length, ids are unique and below the next id, radii, masses and
    /// inertias are positive and positions/velocities finite; one wall
    /// history per sphere; pair keys unique and naming existing ids; forces
    /// and torques absent or one per sphere; the list reference absent or
    /// one finite position per sphere; time, the dt epoch, dt, the
    /// reference diameter and the interface record consistent.
    pub fn validate(&self) -> Result<()> {
        self.borrowed().validate()
    }

    /// This checkpoint as a [`CheckpointRef`] (borrowed, nothing copied but
    /// the interface record).
    #[must_use]
    pub fn borrowed(&self) -> BorrowedCheckpoint<'_, H, W> {
        CheckpointRef {
            particles: &self.particles,
            pair_histories: SeqOf::new(self.pair_histories.len(), self.pair_histories.iter().copied()),
            wall_histories: SeqOf::new(self.wall_histories.len(), self.wall_histories.iter().copied()),
            step: self.step,
            time: self.time,
            dt: self.dt,
            seed: self.seed,
            interface: self.interface.clone(),
            integrator: &self.integrator,
            domain: self.domain,
            diameter: self.diameter,
            forces: &self.forces,
            torques: &self.torques,
            extra: Cow::Borrowed(&self.extra),
            created_by: Cow::Borrowed(&self.created_by),
            list_reference: &self.list_reference,
            many_state: Cow::Borrowed(&self.many_state),
            dt_epoch: self.dt_epoch,
        }
    }

    /// Checks that `law` gives, at the checkpoint's time, exactly the
    /// recorded interface height and velocity (bit for bit: the same law
    /// code gives the same numbers). Errors name both values.
    pub fn check_interface(&self, law: &dyn InterfaceLaw) -> Result<()> {
        let (h, v) = (law.height(self.time), law.velocity(self.time));
        if h.to_bits() != self.interface.height.to_bits() || v.to_bits() != self.interface.velocity.to_bits() {
            return Err(Error::Mismatch {
                what: "interface law",
                expected: format!("h = {h:e} m, dh/dt = {v:e} m/s at t = {:e} s (this scene's law)", self.time),
                found: format!(
                    "h = {:e} m, dh/dt = {:e} m/s (recorded by the checkpoint's law: {})",
                    self.interface.height, self.interface.velocity, self.interface.law
                ),
            });
        }
        Ok(())
    }
}

/// [`Checkpoint::borrowed`]: a [`CheckpointRef`] over an owned checkpoint's vectors.
pub type BorrowedCheckpoint<'a, H, W> =
    CheckpointRef<'a, SeqOf<Copied<slice::Iter<'a, (u64, H)>>>, SeqOf<Copied<slice::Iter<'a, W>>>>;

/// A sequence serialized from an iterator, as a `Vec` of its items would
/// be: `len` items, produced by a clone of `items` for each pass (so a
/// [`CheckpointRef`] can both check and write it without collecting it).
#[derive(Debug, Clone)]
pub struct SeqOf<I> {
    len: usize,
    items: I,
}

impl<I: Iterator + Clone> SeqOf<I> {
    /// The `len` items of `items`. Serializing fails if `items` yields
    /// another number of them.
    #[must_use]
    pub fn new(len: usize, items: I) -> Self {
        Self { len, items }
    }
    /// Number of items.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The items (a fresh pass).
    #[must_use]
    pub fn iter(&self) -> I {
        self.items.clone()
    }
}

impl<I> Serialize for SeqOf<I>
where
    I: Iterator + Clone,
    I::Item: Serialize,
{
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::{Error as _, SerializeSeq};
        let mut seq = serializer.serialize_seq(Some(self.len))?;
        let mut n = 0usize;
        for item in self.items.clone() {
            n += 1;
            if n > self.len {
                break;
            }
            seq.serialize_element(&item)?;
        }
        if n != self.len {
            return Err(S::Error::custom(format!("a sequence announced {} items but has {n} or more", self.len)));
        }
        seq.end()
    }
}

/// A [`Checkpoint`] that borrows the run's state instead of copying it:
/// the particle arrays, forces and list reference by reference, the pair
/// and wall histories as sequences read from the engine's stores while
/// they are written. Serialized (with any serde format), it gives the
/// bytes of the [`Checkpoint`] it stands for, field by field, so a file
/// written from it reads back as that `Checkpoint`.
///
/// Writing a run's state through it needs no second copy of that state
/// in memory (a checkpoint of a late-phase film holds ≈ 1.2 KB per sphere).
/// `Simulation::checkpoint_ref` makes one; dryfilm-io writes it.
/// `pair_histories` are `(pair key, H)` sorted by key, `wall_histories`
/// one `W` per sphere in storage order, as in [`Checkpoint`].
#[derive(Debug, Serialize)]
#[serde(rename = "Checkpoint")]
pub struct CheckpointRef<'a, P, Wl> {
    /// See [`Checkpoint::particles`].
    pub particles: &'a Particles,
    /// See [`Checkpoint::pair_histories`] (sorted by key).
    pub pair_histories: P,
    /// See [`Checkpoint::wall_histories`].
    pub wall_histories: Wl,
    /// Steps taken.
    pub step: u64,
    /// Simulated time \[s\].
    pub time: f64,
    /// Time step \[s\].
    pub dt: f64,
    /// Seed of the Brownian noise.
    pub seed: u64,
    /// Interface state at `time`.
    pub interface: InterfaceRecord,
    /// Integrator name.
    pub integrator: &'a str,
    /// The box.
    pub domain: Domain,
    /// Reference diameter d for h/d \[m\].
    pub diameter: f64,
    /// Systematic forces \[N\] (empty: not stored).
    pub forces: &'a [Vec3],
    /// Systematic torques \[N m\] (empty: not stored).
    pub torques: &'a [Vec3],
    /// See [`Checkpoint::extra`].
    pub extra: Cow<'a, BTreeMap<String, Vec<u8>>>,
    /// Who wrote it.
    pub created_by: Cow<'a, str>,
    /// See [`Checkpoint::list_reference`] \[m\].
    pub list_reference: &'a [Vec3],
    /// See [`Checkpoint::many_state`].
    pub many_state: Cow<'a, ForceState>,
    /// See [`Checkpoint::dt_epoch`].
    pub dt_epoch: (u64, f64),
}

impl<'a, H, W, PI, WI> CheckpointRef<'a, SeqOf<PI>, SeqOf<WI>>
where
    H: History,
    W: History,
    PI: Iterator<Item = (u64, H)> + Clone,
    WI: Iterator<Item = W> + Clone,
{
    /// The state of `particles` in `domain` at `step`, `time` \[s\] with time
    /// step `dt` \[s\] and noise `seed`, with these histories; the other
    /// fields as [`Checkpoint::new`] sets them (fill in the rest).
    #[must_use]
    pub fn new(
        particles: &'a Particles,
        pair_histories: SeqOf<PI>,
        wall_histories: SeqOf<WI>,
        (domain, step, time, dt, seed): (Domain, u64, f64, f64, u64),
    ) -> Self {
        Self {
            particles,
            pair_histories,
            wall_histories,
            step,
            time,
            dt,
            seed,
            interface: InterfaceRecord { time, height: f64::INFINITY, velocity: 0.0, law: "none".into() },
            integrator: "",
            domain,
            diameter: mean_diameter(particles),
            forces: &[],
            torques: &[],
            extra: Cow::Owned(BTreeMap::new()),
            created_by: Cow::Borrowed(CREATED_BY),
            list_reference: &[],
            many_state: Cow::Owned(ForceState::empty()),
            dt_epoch: (0, 0.0),
        }
    }

    /// [`Checkpoint::validate`] of the state this stands for, without
    /// copying it.
    pub fn validate(&self) -> Result<()> {
        let bad = |s: String| Err(Error::malformed("checkpoint", s));
        let p = self.particles;
        let n = p.len();
        let lens = [
            ("vel", p.vel().len()),
            ("omega", p.omega().len()),
            ("radius", p.radius().len()),
            ("mass", p.mass().len()),
            ("inertia", p.inertia().len()),
            ("species", p.species().len()),
            ("id", p.ids().len()),
        ];
        for (name, len) in lens {
            if len != n {
                return bad(format!("particle array `{name}` has {len} entries but `pos` has {n}"));
            }
        }
        let mut ids = HashSet::with_capacity(n);
        for &id in p.ids() {
            if !ids.insert(id) {
                return bad(format!("particle id {id} appears twice"));
            }
        }
        if let Some(next) = next_id(p) {
            if let Some(&max) = p.ids().iter().max() {
                if max >= next {
                    return bad(format!("particle id {max} is not below the next id {next}"));
                }
            }
        }
        for i in 0..n {
            let id = p.ids()[i];
            for (name, v) in [("radius", p.radius()[i]), ("mass", p.mass()[i]), ("inertia", p.inertia()[i])] {
                if !(v.is_finite() && v > 0.0) {
                    return bad(format!("particle id {id}: {name} = {v} is not positive and finite"));
                }
            }
            for (name, v) in [("position", p.pos()[i]), ("velocity", p.vel()[i]), ("angular velocity", p.omega()[i])] {
                if !v.is_finite() {
                    return bad(format!("particle id {id}: {name} {v} is not finite"));
                }
            }
        }
        if self.wall_histories.len() != n {
            return bad(format!("{} wall histories for {n} particles", self.wall_histories.len()));
        }
        let mut keys = HashSet::with_capacity(self.pair_histories.len());
        for (key, _) in self.pair_histories.iter() {
            if !keys.insert(key) {
                return bad(format!("pair history key {key:#x} appears twice"));
            }
            let (lo, hi) = ((key >> 32) as ParticleId, (key & 0xffff_ffff) as ParticleId);
            if lo >= hi || !ids.contains(&lo) || !ids.contains(&hi) {
                return bad(format!("pair history key {key:#x} (ids {lo}, {hi}) does not name two existing particles"));
            }
        }
        for (name, len) in [("forces", self.forces.len()), ("torques", self.torques.len())] {
            if len != 0 && len != n {
                return bad(format!("{len} {name} for {n} particles",));
            }
        }
        if !self.list_reference.is_empty() {
            if self.list_reference.len() != n {
                return bad(format!("{} list reference positions for {n} particles", self.list_reference.len()));
            }
            if let Some(k) = self.list_reference.iter().position(|x| !x.is_finite()) {
                return bad(format!(
                    "list reference position {} of particle id {} is not finite",
                    self.list_reference[k],
                    p.ids()[k]
                ));
            }
        }
        if !self.time.is_finite() {
            return bad(format!("time {} is not finite", self.time));
        }
        let (es, et) = self.dt_epoch;
        if !(et.is_finite() && es <= self.step && et <= self.time) {
            return bad(format!(
                "dt epoch (step {es}, time {et:e} s) is not finite or lies after the checkpoint (step {}, time {:e} s)",
                self.step, self.time
            ));
        }
        if !(self.dt.is_finite() && self.dt >= 0.0) {
            return bad(format!("dt {} is not >= 0 and finite", self.dt));
        }
        if n > 0 && !(self.diameter.is_finite() && self.diameter > 0.0) {
            return bad(format!("reference diameter {} is not positive and finite", self.diameter));
        }
        if self.interface.time.to_bits() != self.time.to_bits() {
            return bad(format!(
                "interface record time {} differs from the checkpoint time {}",
                self.interface.time, self.time
            ));
        }
        Ok(())
    }

    /// The owned [`Checkpoint`] (a copy of everything).
    #[must_use]
    pub fn to_checkpoint(&self) -> Checkpoint<H, W> {
        Checkpoint {
            particles: self.particles.clone(),
            pair_histories: self.pair_histories.iter().collect(),
            wall_histories: self.wall_histories.iter().collect(),
            step: self.step,
            time: self.time,
            dt: self.dt,
            seed: self.seed,
            interface: self.interface.clone(),
            integrator: self.integrator.to_string(),
            domain: self.domain,
            diameter: self.diameter,
            forces: self.forces.to_vec(),
            torques: self.torques.to_vec(),
            extra: self.extra.clone().into_owned(),
            created_by: self.created_by.clone().into_owned(),
            list_reference: self.list_reference.to_vec(),
            many_state: self.many_state.clone().into_owned(),
            dt_epoch: self.dt_epoch,
        }
    }
}

/// The `next_id` field of `p`.
fn next_id(p: &Particles) -> Option<ParticleId> {
    Some(p.next_id())
}

/// Mean diameter 2⟨r⟩ of `p` \[m\] (NaN when empty).
fn mean_diameter(p: &Particles) -> f64 {
    if p.is_empty() {
        f64::NAN
    } else {
        2.0 * p.radius().iter().sum::<f64>() / p.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Force, NeighbourQuery, SystemView};

    /// A many-body law whose state is a counter.
    #[derive(Debug, Default)]
    struct Counter(u64, &'static str);
    impl Force for Counter {
        fn accumulate<Q: NeighbourQuery>(
            &mut self,
            _: &SystemView<'_>,
            _: &Q,
            _: &mut [Vec3],
            _: &mut [Vec3],
        ) -> Result<()> {
            self.0 += 1;
            Ok(())
        }
        fn invalidate(&mut self) {
            self.0 = 0;
        }
        fn save_state(&self) -> ForceState {
            ForceState::encode(self.1, 1, &self.0)
        }
        fn load_state(&mut self, s: &ForceState) -> Result<()> {
            self.0 = s.decode(self.1, 1)?.unwrap_or(0);
            Ok(())
        }
    }

    /// A law without state.
    struct Plain;
    impl Force for Plain {
        fn accumulate<Q: NeighbourQuery>(
            &mut self,
            _: &SystemView<'_>,
            _: &Q,
            _: &mut [Vec3],
            _: &mut [Vec3],
        ) -> Result<()> {
            Ok(())
        }
    }

    #[test]
    fn composites_save_and_load_each_members_state() {
        assert!(().save_state().is_empty() && Plain.save_state().is_empty());
        assert!(Option::<Counter>::None.save_state().is_empty());
        let a = (Counter(3, "a"), Plain, (Counter(5, "b"), Some(Counter(7, "c"))));
        let s = a.save_state();
        let paths: Vec<(&[u32], &str)> = s.parts.iter().map(|p| (p.path.as_slice(), p.law.as_str())).collect();
        assert_eq!(paths, [(&[0][..], "a"), (&[2, 0][..], "b"), (&[2, 1][..], "c")]);
        let mut b = (Counter(0, "a"), Plain, (Counter(0, "b"), Some(Counter(0, "c"))));
        b.load_state(&s).unwrap();
        assert_eq!((b.0 .0, b.2 .0 .0, b.2 .1.as_ref().unwrap().0), (3, 5, 7));
        // an empty state (a checkpoint of format 1) starts every law afresh
        b.load_state(&ForceState::empty()).unwrap();
        assert_eq!((b.0 .0, b.2 .0 .0, b.2 .1.as_ref().unwrap().0), (0, 0, 0));
        // a law switched off drops its part; a law without state ignores one
        let mut off = (Counter(0, "a"), Plain, (Counter(0, "b"), None::<Counter>));
        off.load_state(&s).unwrap();
        assert_eq!((off.0 .0, off.2 .0 .0), (3, 5));
        Plain.load_state(&s).unwrap();
        // members in another order: the law names do not match
        let mut swapped = (Counter(0, "b"), Plain, (Counter(0, "a"), None::<Counter>));
        let e = swapped.load_state(&s).unwrap_err();
        assert!(matches!(&e, Error::Mismatch { .. }), "{e}");
        assert!(e.to_string().contains("`b` version 1") && e.to_string().contains("`a` version 1"), "{e}");
    }

    #[test]
    fn decode_refuses_other_versions_and_bad_data() {
        let s = ForceState::encode("x", 2, &(1.5f64, vec![1u32, 2]));
        let v: (f64, Vec<u32>) = s.decode("x", 2).unwrap().unwrap();
        assert_eq!(v, (1.5, vec![1, 2]));
        assert!(matches!(s.decode::<(f64, Vec<u32>)>("x", 1), Err(Error::Mismatch { .. })));
        assert!(matches!(s.decode::<(f64, Vec<u32>, u8)>("x", 2), Err(Error::Malformed { .. })));
        assert!(matches!(s.decode::<f64>("x", 2), Err(Error::Malformed { .. })), "undecoded bytes");
        let mut nested = s.clone();
        nested.parts[0].path = vec![0];
        assert!(matches!(nested.decode::<(f64, Vec<u32>)>("x", 2), Err(Error::Malformed { .. })));
        assert_eq!(nested.member(0), s);
        assert!(nested.member(1).is_empty());
        assert_eq!(ForceState::empty().decode::<f64>("x", 2).unwrap(), None);
    }
}
