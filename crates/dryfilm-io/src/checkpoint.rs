//! Checkpoints: the whole state of a run in a versioned binary file.
//!
//! # File layout (format version 1)
//!
//! | offset | size | content |
//! |---:|---:|---|
//! | 0 | 8 | magic bytes `DRYFCKPT` ([`CHECKPOINT_MAGIC`]) |
//! | 8 | 4 | format version, u32 little endian ([`CHECKPOINT_VERSION`]) |
//! | 12 | 4 | flags, u32 little endian (0; reserved) |
//! | 16 | 8 | payload length in bytes, u64 little endian |
//! | 24 | 4 | CRC-32 (IEEE 802.3) of the payload, u32 little endian |
//! | 28 | … | payload: [postcard](https://docs.rs/postcard) encoding of the type names of the two history types, then the [`Checkpoint`] |
//!
//! postcard writes `f64` as its 8 IEEE-754 bytes, so every number reads
//! back bit for bit; integers are varints, so the file is compact (about
//! 100 bytes per sphere plus the histories). Why postcard: its wire format
//! is specified and stable since 1.0, it is pure Rust, small (one
//! dependency besides serde) and actively maintained; bincode, the usual
//! alternative, was declared unmaintained in 2025 (RUSTSEC-2025-0141).
//!
//! Reading checks, in order, and reports the first problem as a typed
//! error naming the file: the file can be read (`Error::Io`); it is long
//! enough for the header, starts with the magic bytes, has a supported
//! version, holds as many payload bytes as announced and their checksum
//! matches; the payload decodes completely into the requested history types
//! (the type names stored at write time must equal those of `H` and `W`, so
//! a restart with a different force set is refused instead of decoding
//! garbage); and the state is consistent ([`Checkpoint::validate`]). All but
//! the first are `Error::Inconsistent`. No input makes it panic.
//!
//! [`Checkpoint::write_atomic`] writes a temporary file in the same folder,
//! fsyncs it and renames it over the target: a crash leaves either the old
//! checkpoint or the new one, never a half-written file, and no temporary
//! file is left behind on success or on error.

use crate::fsutil::{io_err, write_atomic};
use dryfilm_core::{Domain, Error, History, InterfaceLaw, ParticleId, Particles, Result, Vec3};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashSet};
use std::path::Path;

/// The first 8 bytes of every checkpoint file.
pub const CHECKPOINT_MAGIC: [u8; 8] = *b"DRYFCKPT";
/// The format version this crate writes (and the only one it reads).
pub const CHECKPOINT_VERSION: u32 = 1;
/// Size of the fixed header before the payload \[bytes\].
pub const HEADER_LEN: usize = 28;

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

/// The whole state of a run.
///
/// `H` is the pair-force history type (`PairForce::History` of the scene's
/// pair laws), `W` the wall-force history type. Everything is SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(bound(serialize = "H: Serialize, W: Serialize", deserialize = "H: DeserializeOwned, W: DeserializeOwned"))]
pub struct Checkpoint<H, W> {
    /// All particle arrays, ids and the next id, in storage order.
    pub particles: Particles,
    /// Per-pair histories keyed by [`dryfilm_core::pair_key`] of the two ids.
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
    /// Opaque extra state by name (integrator memory, neighbour-list
    /// reference positions, scene text…), for whoever needs more.
    pub extra: BTreeMap<String, Vec<u8>>,
    /// Who wrote it (`dryfilm-io <version>` by default).
    pub created_by: String,
}

impl<H: History, W: History> Checkpoint<H, W> {
    /// A checkpoint of `particles` in `domain` at `step`, `time` \[s\] with
    /// time step `dt` \[s\] and noise `seed`; no histories, interface `+∞`,
    /// integrator name empty, diameter = mean diameter; fill in the rest.
    pub fn new(particles: Particles, domain: Domain, step: u64, time: f64, dt: f64, seed: u64) -> Self {
        let n = particles.len();
        let diameter = crate::snapshot::mean_diameter(&particles);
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
            created_by: concat!("dryfilm-io ", env!("CARGO_PKG_VERSION")).to_string(),
        }
    }

    /// The file contents: header + payload (see the [module docs](self)).
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let types = (std::any::type_name::<H>(), std::any::type_name::<W>());
        let payload = postcard::to_stdvec(&(types, self))
            .map_err(|e| Error::Inconsistent(format!("cannot encode checkpoint: {e}")))?;
        let mut out = Vec::with_capacity(HEADER_LEN + payload.len());
        out.extend_from_slice(&CHECKPOINT_MAGIC);
        out.extend_from_slice(&CHECKPOINT_VERSION.to_le_bytes());
        out.extend_from_slice(&0u32.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&crc32(&payload).to_le_bytes());
        out.extend_from_slice(&payload);
        Ok(out)
    }

    /// Decodes file contents `bytes`; `source` names the file in errors.
    /// Validates as described in the [module docs](self).
    pub fn from_bytes(bytes: &[u8], source: &str) -> Result<Self> {
        let bad = |what: String| Error::Inconsistent(format!("checkpoint {source}: {what}"));
        if bytes.len() < HEADER_LEN {
            if bytes.len() >= 8 && bytes[..8] != CHECKPOINT_MAGIC {
                return Err(bad("not a dryfilm checkpoint (wrong magic bytes)".into()));
            }
            return Err(bad(format!("truncated: {} bytes, the header alone has {HEADER_LEN}", bytes.len())));
        }
        if bytes[..8] != CHECKPOINT_MAGIC {
            return Err(bad(format!(
                "not a dryfilm checkpoint (wrong magic bytes {:?}, expected {:?})",
                String::from_utf8_lossy(&bytes[..8]),
                String::from_utf8_lossy(&CHECKPOINT_MAGIC)
            )));
        }
        let u32_at = |k: usize| u32::from_le_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
        let version = u32_at(8);
        if version != CHECKPOINT_VERSION {
            return Err(bad(format!(
                "format version {version} is not supported (this build reads version {CHECKPOINT_VERSION}{})",
                if version > CHECKPOINT_VERSION { "; the file was written by a newer dryfilm" } else { "" }
            )));
        }
        let flags = u32_at(12);
        if flags != 0 {
            return Err(bad(format!("unknown flags {flags:#x}")));
        }
        let mut len8 = [0u8; 8];
        len8.copy_from_slice(&bytes[16..24]);
        let len = u64::from_le_bytes(len8);
        let have = (bytes.len() - HEADER_LEN) as u64;
        if have < len {
            return Err(bad(format!("truncated: the header announces {len} payload bytes, the file has {have}")));
        }
        if have > len {
            return Err(bad(format!("{} unexpected bytes after the payload", have - len)));
        }
        let payload = &bytes[HEADER_LEN..];
        let crc = u32_at(24);
        let actual = crc32(payload);
        if crc != actual {
            return Err(bad(format!("corrupted: payload checksum {actual:#010x} does not match {crc:#010x}")));
        }
        let ((pair_type, wall_type), rest): ((String, String), &[u8]) =
            postcard::take_from_bytes(payload).map_err(|e| bad(format!("cannot decode the payload: {e}")))?;
        let (want_pair, want_wall) = (std::any::type_name::<H>(), std::any::type_name::<W>());
        if pair_type != want_pair || wall_type != want_wall {
            return Err(bad(format!(
                "history types differ: the file holds pair `{pair_type}` / wall `{wall_type}`, \
                 this simulation uses pair `{want_pair}` / wall `{want_wall}` (a different force set?)"
            )));
        }
        let (ckpt, rest): (Self, &[u8]) =
            postcard::take_from_bytes(rest).map_err(|e| bad(format!("cannot decode the payload: {e}")))?;
        if !rest.is_empty() {
            return Err(bad(format!("{} undecoded bytes at the end of the payload", rest.len())));
        }
        ckpt.validate().map_err(|e| bad(e.to_string()))?;
        Ok(ckpt)
    }

    /// Writes the checkpoint to `path` atomically (temporary file in the
    /// same folder, fsync, rename). Validates first: an inconsistent state
    /// is never written.
    pub fn write_atomic(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        self.validate().map_err(|e| Error::Inconsistent(format!("checkpoint {}: {e}", path.display())))?;
        write_atomic(path, &self.to_bytes()?)
    }

    /// Reads and validates the checkpoint `path`.
    pub fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| io_err(path, e))?;
        Self::from_bytes(&bytes, &path.display().to_string())
    }

    /// Checks the state for consistency: every particle array has the same
    /// length, ids are unique and below the next id, radii, masses and
    /// inertias are positive and positions/velocities finite; one wall
    /// history per sphere; pair keys unique and naming existing ids; forces
    /// and torques absent or one per sphere; time, dt, the reference
    /// diameter and the interface record consistent.
    pub fn validate(&self) -> Result<()> {
        let bad = |s: String| Err(Error::Inconsistent(s));
        let p = &self.particles;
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
        for (key, _) in &self.pair_histories {
            if !keys.insert(*key) {
                return bad(format!("pair history key {key:#x} appears twice"));
            }
            let (lo, hi) = ((key >> 32) as ParticleId, (*key & 0xffff_ffff) as ParticleId);
            if lo >= hi || !ids.contains(&lo) || !ids.contains(&hi) {
                return bad(format!("pair history key {key:#x} (ids {lo}, {hi}) does not name two existing particles"));
            }
        }
        for (name, v) in [("forces", &self.forces), ("torques", &self.torques)] {
            if !v.is_empty() && v.len() != n {
                return bad(format!("{} {name} for {n} particles", v.len()));
            }
        }
        if !self.time.is_finite() {
            return bad(format!("time {} is not finite", self.time));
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

    /// Checks that `law` gives, at the checkpoint's time, exactly the
    /// recorded interface height and velocity (bit for bit: the same law
    /// code gives the same numbers). Errors name both values.
    pub fn check_interface(&self, law: &dyn InterfaceLaw) -> Result<()> {
        let (h, v) = (law.height(self.time), law.velocity(self.time));
        if h.to_bits() != self.interface.height.to_bits() || v.to_bits() != self.interface.velocity.to_bits() {
            return Err(Error::Inconsistent(format!(
                "interface law differs from the checkpoint's ({}): at t = {:e} s it gives h = {h:e} m, dh/dt = {v:e} m/s; \
                 the checkpoint recorded h = {:e} m, dh/dt = {:e} m/s",
                self.interface.law, self.time, self.interface.height, self.interface.velocity
            )));
        }
        Ok(())
    }
}

/// The `next_id` field of `p`.
fn next_id(p: &Particles) -> Option<ParticleId> {
    Some(p.next_id())
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of `data`.
pub fn crc32(data: &[u8]) -> u32 {
    const TABLE: [u32; 256] = {
        let mut t = [0u32; 256];
        let mut i = 0;
        while i < 256 {
            let mut c = i as u32;
            let mut k = 0;
            while k < 8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
                k += 1;
            }
            t[i] = c;
            i += 1;
        }
        t
    };
    let mut c = 0xFFFF_FFFFu32;
    for &b in data {
        c = TABLE[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }
}
