//! Checkpoint files: the whole state of a run ([`Checkpoint`], plain data
//! from dryfilm-core) in a versioned binary file, through [`CheckpointFile`].
//!
//! # File layout (format version 2)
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
//! Version 2 (dryfilm 0.1 since the lossless restore) appended three fields
//! to the checkpoint: `list_reference` (the positions at the last
//! neighbour-list build), `many_state` (the many-body laws' saved state,
//! e.g. the lateral capillary force's visibility list) and `dt_epoch` (when
//! the current time step took over). Files of version 1 are still read:
//! their checkpoint lacks these fields, which come back empty (the epoch
//! `(0, 0.0)`), so a run restored from one rebuilds its lists at the next step
//! and starts the lateral force with a fresh visibility search (what every
//! restore did before version 2: a valid continuation, but not the path
//! the run that wrote it would have taken). Other versions are refused
//! with an error naming the version.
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
//! the first are `Error::Malformed`. No input makes it panic.
//!
//! [`CheckpointFile::write_atomic`] writes a temporary file in the same folder,
//! fsyncs it and renames it over the target: a crash leaves either the old
//! checkpoint or the new one, never a half-written file, and no temporary
//! file is left behind on success or on error.

use crate::fsutil::{io_err, write_atomic_with};
pub use dryfilm_core::checkpoint::{Checkpoint, CheckpointRef, ForceState, InterfaceRecord, SeqOf, StatePart};
use dryfilm_core::{Domain, Error, History, Particles, Result, Vec3};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::Path;

/// The first 8 bytes of every checkpoint file.
pub const CHECKPOINT_MAGIC: [u8; 8] = *b"DRYFCKPT";
/// The format version this crate writes.
pub const CHECKPOINT_VERSION: u32 = 2;
/// The oldest format version this crate reads (see the [module docs](self)).
pub const CHECKPOINT_OLDEST_VERSION: u32 = 1;

/// The checkpoint of format version 1: [`Checkpoint`]'s fields up to
/// `created_by`, in order (postcard encodes a struct as its fields in
/// order, so this reads a version-1 payload).
#[derive(Deserialize)]
#[serde(bound(deserialize = "H: DeserializeOwned, W: DeserializeOwned"))]
struct CheckpointV1<H, W> {
    particles: Particles,
    pair_histories: Vec<(u64, H)>,
    wall_histories: Vec<W>,
    step: u64,
    time: f64,
    dt: f64,
    seed: u64,
    interface: InterfaceRecord,
    integrator: String,
    domain: Domain,
    diameter: f64,
    forces: Vec<Vec3>,
    torques: Vec<Vec3>,
    extra: BTreeMap<String, Vec<u8>>,
    created_by: String,
}

impl<H: History, W: History> From<CheckpointV1<H, W>> for Checkpoint<H, W> {
    /// No list reference, no many-body state (both empty), dt epoch `(0, 0.0)`.
    fn from(v: CheckpointV1<H, W>) -> Self {
        let mut c = Checkpoint::new(v.particles, v.domain, v.step, v.time, v.dt, v.seed);
        c.pair_histories = v.pair_histories;
        c.wall_histories = v.wall_histories;
        c.interface = v.interface;
        c.integrator = v.integrator;
        c.diameter = v.diameter;
        c.forces = v.forces;
        c.torques = v.torques;
        c.extra = v.extra;
        c.created_by = v.created_by;
        c
    }
}
/// Size of the fixed header before the payload \[bytes\].
pub const HEADER_LEN: usize = 28;

/// A [`Checkpoint`] as a file (see the [module docs](self)): bring the
/// trait into scope (`use dryfilm_io::CheckpointFile;`) to call
/// `Checkpoint::read(path)` or `checkpoint.write_atomic(path)`.
pub trait CheckpointFile: Sized {
    /// The file contents: header + payload.
    fn to_bytes(&self) -> Result<Vec<u8>>;
    /// Decodes file contents `bytes`; `source` names the file in errors.
    /// Validates as described in the [module docs](self).
    fn from_bytes(bytes: &[u8], source: &str) -> Result<Self>;
    /// Writes the checkpoint to `path` atomically (temporary file in the
    /// same folder, fsync, rename). Validates first: an inconsistent state
    /// is never written.
    fn write_atomic(&self, path: impl AsRef<Path>) -> Result<()>;
    /// Reads and validates the checkpoint `path`.
    fn read(path: impl AsRef<Path>) -> Result<Self>;
}

impl<H: History, W: History> CheckpointFile for Checkpoint<H, W> {
    fn to_bytes(&self) -> Result<Vec<u8>> {
        encode::<H, W, _>(self)
    }

    fn from_bytes(bytes: &[u8], source: &str) -> Result<Self> {
        let bad = |what: String| Error::malformed(format!("checkpoint {source}"), what);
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
        if !(CHECKPOINT_OLDEST_VERSION..=CHECKPOINT_VERSION).contains(&version) {
            return Err(bad(format!(
                "format version {version} is not supported (this build reads versions \
                 {CHECKPOINT_OLDEST_VERSION} to {CHECKPOINT_VERSION}{})",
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
        let undecodable =
            |e: postcard::Error| bad(format!("cannot decode the payload (format version {version}): {e}"));
        let (ckpt, rest): (Self, &[u8]) = if version == 1 {
            let (v1, rest): (CheckpointV1<H, W>, &[u8]) = postcard::take_from_bytes(rest).map_err(undecodable)?;
            (v1.into(), rest)
        } else {
            postcard::take_from_bytes(rest).map_err(undecodable)?
        };
        if !rest.is_empty() {
            return Err(bad(format!(
                "{} undecoded bytes at the end of the payload (format version {version})",
                rest.len()
            )));
        }
        ckpt.validate().map_err(|e| match e {
            Error::Malformed { what, .. } => bad(what),
            e => bad(e.to_string()),
        })?;
        Ok(ckpt)
    }

    /// Streams the encoding into the temporary file (the bytes of
    /// [`to_bytes`](CheckpointFile::to_bytes), never all in memory: a
    /// checkpoint of 10⁶ spheres is 0.45–1.2 GB), the header's length and
    /// checksum written last.
    fn write_atomic(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        self.validate().map_err(|e| e.context(format!("checkpoint {}", path.display())))?;
        stream_atomic::<H, W, _>(path, self)
    }

    fn read(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| io_err(path, e))?;
        Self::from_bytes(&bytes, &path.display().to_string())
    }
}

/// A [`CheckpointRef`] (a run's state, borrowed) as a file: the same bytes
/// as [`CheckpointFile`] writes for the [`Checkpoint`] it stands for, so
/// `Checkpoint::read` reads it back; no copy of the state is made (bring
/// the trait into scope to call `checkpoint_ref.write_atomic(path)`).
pub trait CheckpointRefFile {
    /// The file contents: header + payload.
    fn to_bytes(&self) -> Result<Vec<u8>>;
    /// Validates the state, then writes it to `path` atomically, streamed
    /// (as [`CheckpointFile::write_atomic`]).
    fn write_atomic(&self, path: impl AsRef<Path>) -> Result<()>;
}

impl<H, W, PI, WI> CheckpointRefFile for CheckpointRef<'_, SeqOf<PI>, SeqOf<WI>>
where
    H: History,
    W: History,
    PI: Iterator<Item = (u64, H)> + Clone,
    WI: Iterator<Item = W> + Clone,
{
    fn to_bytes(&self) -> Result<Vec<u8>> {
        encode::<H, W, _>(self)
    }

    fn write_atomic(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        self.validate().map_err(|e| e.context(format!("checkpoint {}", path.display())))?;
        stream_atomic::<H, W, _>(path, self)
    }
}

/// The type names of the two history types, as the payload starts with them.
fn types<H, W>() -> (&'static str, &'static str) {
    (std::any::type_name::<H>(), std::any::type_name::<W>())
}

/// Header + payload of `state` (a [`Checkpoint`] or a [`CheckpointRef`]
/// with histories `H`, `W`) in one buffer.
fn encode<H, W, T: Serialize>(state: &T) -> Result<Vec<u8>> {
    // the payload is encoded behind the header in the one buffer, and the
    // header's length and checksum filled in after: no second copy of
    // the payload (≈ 450–1200 B per sphere)
    let out = header(0, 0).to_vec();
    let mut out =
        postcard::to_extend(&(types::<H, W>(), state), out).map_err(|e| Error::failed("encoding the checkpoint", e))?;
    let len = (out.len() - HEADER_LEN) as u64;
    let crc = crc32(&out[HEADER_LEN..]);
    out[..HEADER_LEN].copy_from_slice(&header(len, crc));
    Ok(out)
}

/// Streams header + payload of `state` (see [`encode`]) atomically to `path`.
fn stream_atomic<H, W, T: Serialize>(path: &Path, state: &T) -> Result<()> {
    write_atomic_with(path, |f| {
        f.write_all(&header(0, 0))?;
        let mut w =
            Summing { inner: BufWriter::with_capacity(1 << 20, &mut *f), crc: Crc32::new(), len: 0, failed: None };
        if let Err(e) = postcard::to_io(&(types::<H, W>(), state), &mut w) {
            // postcard reports a failed write as its own error: pass the
            // write's on (a full disk must say so)
            return Err(w
                .failed
                .take()
                .unwrap_or_else(|| std::io::Error::other(format!("encoding the checkpoint: {e}"))));
        }
        w.inner.flush()?;
        let (len, crc) = (w.len, w.crc.finish());
        drop(w);
        f.seek(SeekFrom::Start(0))?;
        f.write_all(&header(len, crc))
    })
}

/// The file header: magic, version, flags (0), payload length, CRC-32 of the payload.
fn header(len: u64, crc: u32) -> [u8; HEADER_LEN] {
    let mut h = [0u8; HEADER_LEN];
    h[..8].copy_from_slice(&CHECKPOINT_MAGIC);
    h[8..12].copy_from_slice(&CHECKPOINT_VERSION.to_le_bytes());
    h[16..24].copy_from_slice(&len.to_le_bytes());
    h[24..28].copy_from_slice(&crc.to_le_bytes());
    h
}

/// A writer that passes bytes on and keeps their count and CRC-32, and
/// the first write error (kind and message).
struct Summing<Wr: Write> {
    inner: Wr,
    crc: Crc32,
    len: u64,
    failed: Option<std::io::Error>,
}

impl<Wr: Write> Write for Summing<Wr> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let k = self.inner.write(buf).inspect_err(|e| self.note(e))?;
        self.crc.update(&buf[..k]);
        self.len += k as u64;
        Ok(k)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush().inspect_err(|e| self.note(e))
    }
}

impl<Wr: Write> Summing<Wr> {
    /// Keeps (kind and message of) the first write error.
    fn note(&mut self, e: &std::io::Error) {
        if self.failed.is_none() {
            self.failed = Some(std::io::Error::new(e.kind(), e.to_string()));
        }
    }
}

const CRC_TABLE: [u32; 256] = {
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

/// Running CRC-32 ([`crc32`] of everything passed to `update`).
struct Crc32(u32);

impl Crc32 {
    fn new() -> Self {
        Self(0xFFFF_FFFF)
    }
    fn update(&mut self, data: &[u8]) {
        let mut c = self.0;
        for &b in data {
            c = CRC_TABLE[((c ^ b as u32) & 0xFF) as usize] ^ (c >> 8);
        }
        self.0 = c;
    }
    fn finish(&self) -> u32 {
        self.0 ^ 0xFFFF_FFFF
    }
}

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of `data`.
#[must_use]
pub fn crc32(data: &[u8]) -> u32 {
    let mut c = Crc32::new();
    c.update(data);
    c.finish()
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
