//! File-system helpers: error mapping, atomic writes, number formatting.

use dryfilm_core::{Error, Result};
use std::fs::{self, File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Maps an operating-system error on `path` to [`Error::Io`].
pub(crate) fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Io { path: path.display().to_string(), message: e.to_string() }
}

/// A malformed-file error naming the file: [`Error::Malformed`].
pub(crate) fn bad_file(path: &str, what: impl std::fmt::Display) -> Error {
    Error::malformed(path, what.to_string())
}

/// Creates the parent folder of `path` when it does not exist.
pub(crate) fn ensure_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => fs::create_dir_all(dir).map_err(|e| io_err(dir, e)),
        _ => Ok(()),
    }
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// The temporary file name used while `path` is written atomically: a hidden
/// file in the same folder, unique per process and call.
fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let k = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.tmp-{}-{k}", std::process::id()))
}

/// Writes `bytes` to `path` atomically: into a temporary file in the same
/// folder, flushed and fsynced, then renamed over `path` (and the folder
/// fsynced on Unix). Readers see either the old file or the complete new
/// one, never a half-written file; on error the temporary file is removed
/// and `path` is untouched. The parent folder is created when missing.
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path.as_ref(), |f| f.write_all(bytes))
}

/// As [`write_atomic`], with the content written by `write` into the
/// temporary file (for content streamed rather than held in memory).
pub(crate) fn write_atomic_with(path: &Path, write: impl FnOnce(&mut File) -> std::io::Result<()>) -> Result<()> {
    ensure_parent(path)?;
    let tmp = temp_path(path);
    let result = (|| -> std::io::Result<()> {
        let mut f = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        write(&mut f)?;
        f.flush()?;
        f.sync_all()?;
        drop(f);
        fs::rename(&tmp, path)?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(io_err(path, e));
    }
    sync_parent(path);
    Ok(())
}

/// Fsyncs the folder holding `path` so that a rename is durable (Unix);
/// best effort: some file systems refuse to sync folders.
fn sync_parent(path: &Path) {
    #[cfg(unix)]
    {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
    #[cfg(not(unix))]
    let _ = path;
}

/// Formats `x` so that parsing the text gives back exactly `x` (Rust's
/// shortest round-trip representation): plain decimal for 1e-4 ≤ |x| < 1e15
/// and integers, scientific otherwise; `NaN`, `inf`, `-inf` for the
/// non-finite values.
pub(crate) fn fmt_f64(x: f64) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// As [`fmt_f64`], but finite values always look like reals (`1500.0`,
/// not `1500`), so that readers that infer types (extxyz, ASE) see a float.
pub(crate) fn fmt_real(x: f64) -> String {
    let s = fmt_f64(x);
    if x.is_finite() && !s.contains(['.', 'e']) {
        s + ".0"
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn fmt_round_trips() {
        for &x in &[0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 1.5e-6, 2.5e-20, 1e300, -7.25e12, 123456.789, f64::MIN_POSITIVE] {
            let s = fmt_f64(x);
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(fmt_f64(1500.0), "1500");
        assert_eq!(fmt_f64(1.5e-6), "1.5e-6");
        assert_eq!(fmt_f64(f64::NAN), "NaN");
    }
}
