//! Extended XYZ trajectories, readable by OVITO and ASE.
//!
//! # Format written
//!
//! One frame per observation, frames back to back in one file:
//!
//! ```text
//! 2
//! Lattice="13500.0 0 0 0 13500.0 0 0 0 1500.0" Properties=species:S:1:pos:R:3:radius:R:1:id:I:1:velo:R:3 pbc="T T F" step=0 time=0.0 h=1500.0 diameter=500.0 h_over_d=3.0 length_unit="A" velocity_unit="A/s" time_unit="s" species_names="Si" program="dryfilm"
//! Si 6750 6750 250 250 0 0 0 0
//! Si 1000.5 2000.25 750 250 1 0 0 -1.5e-2
//! ```
//!
//! * Line 1: number of spheres N. Line 2: `key=value` pairs as the extxyz
//!   specification (libAtoms/extxyz) defines them: `Lattice` (three cell
//!   vectors, 9 numbers, row by row), `Properties` (the columns:
//!   `name:type:count` triplets, types `S` string, `R` real, `I` integer,
//!   `L` logical), `pbc` (periodic in x, y, z), and dryfilm's keys: `step`
//!   (an integer; every other number is written as a real, e.g. `1500.0`, so
//!   that type-inferring readers always see a float),
//!   `time` \[s\], `dt` \[s\], `h` (film thickness, in the length unit),
//!   `diameter` (reference d), `h_over_d`, `length_unit`, `velocity_unit`,
//!   `time_unit`, `species_names` (the name of species 0, 1, … in order) and
//!   `program`. Strings are quoted. A key whose value is unknown (NaN, or
//!   h = ∞ without interface) is left out.
//! * Columns: `species` (a chemical symbol, so that ASE accepts the file:
//!   species 0 is `Si` for silica, species k the element k places after Si,
//!   unless [`XyzOptions::species_names`] says otherwise), `pos` (centre),
//!   `radius`, `id` (stable particle id), then optionally `velo` (velocity,
//!   the spec's name, which OVITO maps to *Velocity*) and `omega` (angular
//!   velocity \[rad/s\]).
//! * Length unit: Å by default ([`LengthUnit`]), the customary unit of OVITO
//!   and ASE; nm or m on request. Positions, radii, the lattice and h are in
//!   that unit, velocities in unit/s. The unit is written into the header
//!   (`length_unit`) and the reader converts back to metres.
//! * Numbers are written in Rust's shortest round-trip form, so a value in
//!   the file unit reads back bit for bit; the conversion to metres adds at
//!   most a few ulp (relative error < 1e-15).
//! * The film box is periodic in x and y and open above the substrate:
//!   `pbc="T T F"` and the cell height Lz is a display height, the largest
//!   of h (when finite) and the top of the highest sphere. A domain periodic
//!   in z writes its period and `pbc="T T T"`.
//!
//! # Reading
//!
//! [`read_xyz`] / [`parse_xyz`] read every frame of such a file (and of
//! extxyz files from other programs: plain 4-column XYZ, any `Properties`,
//! `vel` accepted for `velo`), checking the header syntax, the column count
//! of every line and the values' types. Errors name the file, the frame and
//! the line.

use crate::fsutil::{bad_file, ensure_parent, fmt_f64, fmt_real, io_err};
use crate::snapshot::Snapshot;
use dryfilm_core::{Domain, Error, Particles, Result, Vec3};
use std::fmt::Write as _;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Unit of lengths in an XYZ file (velocities are in this unit per second).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
pub enum LengthUnit {
    /// Ångström, 1e-10 m (default: OVITO's and ASE's customary unit).
    #[default]
    #[serde(rename = "A")]
    Angstrom,
    /// Nanometre, 1e-9 m.
    #[serde(rename = "nm")]
    Nanometre,
    /// Metre (SI, as dryfilm stores positions).
    #[serde(rename = "m")]
    Metre,
}

impl LengthUnit {
    /// How many of this unit make a metre (1e10 for Å).
    pub const fn per_metre(self) -> f64 {
        match self {
            LengthUnit::Angstrom => 1e10,
            LengthUnit::Nanometre => 1e9,
            LengthUnit::Metre => 1.0,
        }
    }
    /// The symbol written into the header: `A`, `nm` or `m`.
    pub const fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Angstrom => "A",
            LengthUnit::Nanometre => "nm",
            LengthUnit::Metre => "m",
        }
    }
    /// Parses a unit symbol (`A`, `Ang`, `angstrom`, `nm`, `nanometre`, `m`, `metre`…; case-insensitive for words).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "A" | "Å" | "Ang" => return Some(LengthUnit::Angstrom),
            "nm" => return Some(LengthUnit::Nanometre),
            "m" => return Some(LengthUnit::Metre),
            _ => {}
        }
        match s.trim().to_ascii_lowercase().as_str() {
            "angstrom" | "angstroms" | "ang" => Some(LengthUnit::Angstrom),
            "nanometre" | "nanometer" | "nanometres" | "nanometers" => Some(LengthUnit::Nanometre),
            "metre" | "meter" | "metres" | "meters" => Some(LengthUnit::Metre),
            _ => None,
        }
    }
    fn to_file(self, x: f64) -> f64 {
        x * self.per_metre()
    }
    fn to_si(self, x: f64) -> f64 {
        x / self.per_metre()
    }
}

/// Element symbols from silicon (Z = 14) on: the default species names.
const DEFAULT_SPECIES: [&str; 105] = [
    "Si", "P", "S", "Cl", "Ar", "K", "Ca", "Sc", "Ti", "V", "Cr", "Mn", "Fe", "Co", "Ni", "Cu", "Zn", "Ga", "Ge", "As",
    "Se", "Br", "Kr", "Rb", "Sr", "Y", "Zr", "Nb", "Mo", "Tc", "Ru", "Rh", "Pd", "Ag", "Cd", "In", "Sn", "Sb", "Te",
    "I", "Xe", "Cs", "Ba", "La", "Ce", "Pr", "Nd", "Pm", "Sm", "Eu", "Gd", "Tb", "Dy", "Ho", "Er", "Tm", "Yb", "Lu",
    "Hf", "Ta", "W", "Re", "Os", "Ir", "Pt", "Au", "Hg", "Tl", "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac", "Th",
    "Pa", "U", "Np", "Pu", "Am", "Cm", "Bk", "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf", "Db", "Sg", "Bh", "Hs", "Mt",
    "Ds", "Rg", "Cn", "Nh", "Fl", "Mc", "Lv", "Ts", "Og",
];

/// What an [`XyzWriter`] writes.
#[derive(Debug, Clone, PartialEq)]
pub struct XyzOptions {
    /// Length unit of the file (default Å).
    pub unit: LengthUnit,
    /// Write the `velo` columns (velocity in unit/s). Default true.
    pub velocities: bool,
    /// Write the `omega` columns (angular velocity \[rad/s\]). Default false.
    pub angular_velocities: bool,
    /// Name of species 0, 1, … (simple strings: no whitespace, quotes, `=`
    /// or `,`). Empty (default): chemical symbols from Si on, so that ASE
    /// accepts the file (`Si`, `P`, `S`, …). Use element symbols here too if
    /// the file is meant for ASE.
    pub species_names: Vec<String>,
}

impl Default for XyzOptions {
    fn default() -> Self {
        Self { unit: LengthUnit::Angstrom, velocities: true, angular_velocities: false, species_names: Vec::new() }
    }
}

impl XyzOptions {
    /// The name of species `k`.
    fn species_name(&self, k: u16) -> Result<&str> {
        let k = k as usize;
        if self.species_names.is_empty() {
            DEFAULT_SPECIES
                .get(k)
                .copied()
                .ok_or_else(|| Error::invalid("species index", k as f64, "< 105 without XyzOptions::species_names"))
        } else {
            self.species_names.get(k).map(String::as_str).ok_or_else(|| {
                Error::Inconsistent(format!(
                    "species {k} has no name: XyzOptions::species_names lists {} names",
                    self.species_names.len()
                ))
            })
        }
    }

    fn validate(&self) -> Result<()> {
        for n in &self.species_names {
            if n.is_empty() || n.chars().any(|c| c.is_whitespace() || "\"'=,{}[]\\".contains(c)) {
                return Err(Error::Inconsistent(format!(
                    "XYZ species name {n:?} must be a simple string (no whitespace, quotes, =, comma, brackets)"
                )));
            }
        }
        Ok(())
    }
}

/// Formats one frame of `s` as extended XYZ text (see the [module docs](self)).
pub fn format_frame(s: &Snapshot<'_>, opts: &XyzOptions) -> Result<String> {
    opts.validate()?;
    let p = s.particles;
    let u = opts.unit;
    let n = p.len();
    let top = p.pos().iter().zip(p.radius()).map(|(x, r)| x.z + r).fold(0.0, f64::max);
    let lz = match s.domain.lz() {
        Some(lz) => lz,
        None => {
            let h = if s.height.is_finite() { s.height } else { 0.0 };
            let z = h.max(top);
            if z > 0.0 {
                z
            } else {
                s.domain.lx().max(s.domain.ly())
            }
        }
    };
    let max_species = p.species().iter().copied().max().unwrap_or(0);
    let mut names = Vec::with_capacity(max_species as usize + 1);
    for k in 0..=max_species {
        names.push(opts.species_name(k)?);
    }
    let mut props = String::from("species:S:1:pos:R:3:radius:R:1:id:I:1");
    if opts.velocities {
        props.push_str(":velo:R:3");
    }
    if opts.angular_velocities {
        props.push_str(":omega:R:3");
    }
    let mut out = String::with_capacity(64 + n * 96);
    let f = |x: f64| fmt_f64(u.to_file(x));
    let fr = |x: f64| fmt_real(u.to_file(x));
    let _ = writeln!(out, "{n}");
    let _ = write!(
        out,
        "Lattice=\"{} 0 0 0 {} 0 0 0 {}\" Properties={props} pbc=\"T T {}\" step={} time={}",
        fr(s.domain.lx()),
        fr(s.domain.ly()),
        fr(lz),
        if s.domain.lz().is_some() { "T" } else { "F" },
        s.step,
        fmt_real(s.time),
    );
    if s.dt.is_finite() {
        let _ = write!(out, " dt={}", fmt_real(s.dt));
    }
    if s.height.is_finite() {
        let _ = write!(out, " h={}", fr(s.height));
    }
    if s.diameter.is_finite() {
        let _ = write!(out, " diameter={}", fr(s.diameter));
    }
    if s.height.is_finite() && s.diameter.is_finite() && s.diameter > 0.0 {
        let _ = write!(out, " h_over_d={}", fmt_real(s.h_over_d()));
    }
    let _ = writeln!(
        out,
        " length_unit=\"{sym}\" velocity_unit=\"{sym}/s\" time_unit=\"s\" species_names=\"{}\" program=\"dryfilm\"",
        names.join(" "),
        sym = u.symbol(),
    );
    for i in 0..n {
        let x = p.pos()[i];
        let _ = write!(
            out,
            "{} {} {} {} {} {}",
            names[p.species()[i] as usize],
            f(x.x),
            f(x.y),
            f(x.z),
            f(p.radius()[i]),
            p.ids()[i]
        );
        if opts.velocities {
            let v = p.vel()[i];
            let _ = write!(out, " {} {} {}", f(v.x), f(v.y), f(v.z));
        }
        if opts.angular_velocities {
            let w = p.omega()[i];
            let _ = write!(out, " {} {} {}", fmt_f64(w.x), fmt_f64(w.y), fmt_f64(w.z));
        }
        out.push('\n');
    }
    Ok(out)
}

/// Writes one frame of `s` to `w` (see [`format_frame`]).
pub fn write_frame_to(w: &mut impl Write, s: &Snapshot<'_>, opts: &XyzOptions) -> Result<()> {
    let text = format_frame(s, opts)?;
    w.write_all(text.as_bytes()).map_err(|e| Error::Io { path: "<writer>".into(), message: e.to_string() })
}

/// An extended-XYZ trajectory file: each call appends one frame and flushes it.
#[derive(Debug)]
pub struct XyzWriter {
    path: PathBuf,
    out: BufWriter<File>,
    opts: XyzOptions,
    frames: u64,
}

impl XyzWriter {
    /// Creates (or truncates) the trajectory `path`; creates missing parent folders.
    pub fn create(path: impl AsRef<Path>, opts: XyzOptions) -> Result<Self> {
        Self::open(path.as_ref(), opts, false)
    }

    /// Opens `path` to append frames (e.g. after a restart); creates it when missing.
    pub fn append(path: impl AsRef<Path>, opts: XyzOptions) -> Result<Self> {
        Self::open(path.as_ref(), opts, true)
    }

    fn open(path: &Path, opts: XyzOptions, append: bool) -> Result<Self> {
        opts.validate()?;
        ensure_parent(path)?;
        let mut o = OpenOptions::new();
        o.create(true);
        if append {
            o.append(true);
        } else {
            o.write(true).truncate(true);
        }
        let file = o.open(path).map_err(|e| io_err(path, e))?;
        Ok(Self { path: path.to_path_buf(), out: BufWriter::new(file), opts, frames: 0 })
    }

    /// Appends the frame `s` and flushes it to the operating system.
    pub fn write(&mut self, s: &Snapshot<'_>) -> Result<()> {
        let text = format_frame(s, &self.opts)?;
        self.out.write_all(text.as_bytes()).and_then(|_| self.out.flush()).map_err(|e| io_err(&self.path, e))?;
        self.frames += 1;
        Ok(())
    }

    /// Appends a frame at `step`, time `time` \[s\], film thickness `h` \[m\]
    /// (reference diameter: the mean diameter).
    pub fn write_frame(&mut self, step: u64, time: f64, h: f64, particles: &Particles, domain: &Domain) -> Result<()> {
        self.write(&Snapshot::new(step, time, h, particles, domain))
    }

    /// Flushes buffered output (each `write` already does).
    pub fn flush(&mut self) -> Result<()> {
        self.out.flush().map_err(|e| io_err(&self.path, e))
    }

    /// Frames written by this writer.
    pub fn frames_written(&self) -> u64 {
        self.frames
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The options.
    pub fn options(&self) -> &XyzOptions {
        &self.opts
    }
}

/// A per-particle column of an extxyz file that dryfilm does not interpret,
/// as raw tokens.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraProperty {
    /// Column name from `Properties`.
    pub name: String,
    /// Type letter: `S`, `R`, `I` or `L`.
    pub kind: char,
    /// Number of columns (components).
    pub components: usize,
    /// Tokens, particle by particle (`components` per particle).
    pub values: Vec<String>,
}

/// One frame read from an extended XYZ file, converted to SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct XyzFrame {
    /// Every `key=value` pair of the comment line, in order, values unquoted.
    pub info: Vec<(String, String)>,
    /// Cell vectors a, b, c (row by row) \[m\], when `Lattice` is given.
    pub lattice: Option<[f64; 9]>,
    /// Periodicity in x, y, z.
    pub pbc: [bool; 3],
    /// Length unit of the file (from `length_unit`; Å when absent).
    pub unit: LengthUnit,
    /// `step`, when given.
    pub step: Option<u64>,
    /// `time` \[s\], when given.
    pub time: Option<f64>,
    /// Time step `dt` \[s\], when given.
    pub dt: Option<f64>,
    /// Film thickness `h` \[m\], when given.
    pub height: Option<f64>,
    /// Reference diameter `diameter` \[m\], when given.
    pub diameter: Option<f64>,
    /// Species name of each particle.
    pub species_names: Vec<String>,
    /// Species index of each particle: the position of its name in the
    /// header's `species_names` list, or (without that key) in the order of
    /// first appearance.
    pub species: Vec<u16>,
    /// Centres \[m\].
    pub pos: Vec<Vec3>,
    /// Radii \[m\] (`radius` column).
    pub radius: Option<Vec<f64>>,
    /// Stable ids (`id` column).
    pub id: Option<Vec<u32>>,
    /// Velocities \[m/s\] (`velo` or `vel` column).
    pub vel: Option<Vec<Vec3>>,
    /// Angular velocities \[rad/s\] (`omega` column).
    pub omega: Option<Vec<Vec3>>,
    /// Other columns, uninterpreted.
    pub extra: Vec<ExtraProperty>,
}

impl XyzFrame {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    /// True for a frame without particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
    /// The raw value of header key `key` (exact match first, then case-insensitive).
    pub fn info(&self, key: &str) -> Option<&str> {
        self.info
            .iter()
            .find(|(k, _)| k == key)
            .or_else(|| self.info.iter().find(|(k, _)| k.eq_ignore_ascii_case(key)))
            .map(|(_, v)| v.as_str())
    }
    /// The box as a [`Domain`]: film (periodic in x, y) when z is not
    /// periodic, else fully periodic. Needs an orthorhombic `Lattice`.
    pub fn domain(&self) -> Result<Domain> {
        let l = self.lattice.ok_or_else(|| Error::Inconsistent("XYZ frame has no Lattice".into()))?;
        if [l[1], l[2], l[3], l[5], l[6], l[7]].iter().any(|&v| v != 0.0) {
            return Err(Error::Inconsistent("XYZ Lattice is not orthorhombic (off-diagonal entries)".into()));
        }
        if self.pbc[2] {
            Domain::periodic(l[0], l[4], l[8])
        } else {
            Domain::film(l[0], l[4])
        }
    }
}

/// Reads every frame of the extended XYZ file `path`.
pub fn read_xyz(path: impl AsRef<Path>) -> Result<Vec<XyzFrame>> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    parse_xyz(&text, &path.display().to_string())
}

/// Parses every frame of extended XYZ `text`; `source` names it in errors.
pub fn parse_xyz(text: &str, source: &str) -> Result<Vec<XyzFrame>> {
    let lines: Vec<&str> = text.lines().collect();
    let mut frames = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        if lines[k..].iter().all(|l| l.trim().is_empty()) {
            break; // blank lines are allowed at the end only
        }
        let frame_no = frames.len();
        let loc = |line: usize| format!("{source}: frame {frame_no}, line {}", line + 1);
        let n: usize = lines[k].trim().parse().map_err(|_| {
            Error::Inconsistent(format!("{}: expected the number of particles, found {:?}", loc(k), lines[k]))
        })?;
        if k + 1 >= lines.len() {
            return Err(Error::Inconsistent(format!("{}: truncated frame (no comment line)", loc(k))));
        }
        if k + 2 + n > lines.len() {
            return Err(Error::Inconsistent(format!(
                "{}: truncated frame: {n} particle lines announced, {} present",
                loc(k),
                lines.len() - k - 2
            )));
        }
        let frame = parse_frame(lines[k + 1], &lines[k + 2..k + 2 + n], k + 1, &loc)?;
        frames.push(frame);
        k += 2 + n;
    }
    Ok(frames)
}

/// Splits an extxyz comment line into `key=value` pairs (values unquoted,
/// escapes resolved). A key without `=` gets the value `T`.
pub fn parse_comment_line(line: &str) -> std::result::Result<Vec<(String, String)>, String> {
    let c: Vec<char> = line.chars().collect();
    let mut i = 0;
    let mut out = Vec::new();
    let special = |ch: char| ch.is_whitespace() || "=\",{}[]".contains(ch);
    while i < c.len() {
        if c[i].is_whitespace() {
            i += 1;
            continue;
        }
        let key = if c[i] == '"' {
            let (s, j) = quoted(&c, i)?;
            i = j;
            s
        } else {
            let start = i;
            while i < c.len() && !special(c[i]) {
                i += 1;
            }
            if i == start {
                return Err(format!("unexpected character {:?} at column {}", c[i], i + 1));
            }
            c[start..i].iter().collect()
        };
        let mut j = i;
        while j < c.len() && c[j].is_whitespace() {
            j += 1;
        }
        if j < c.len() && c[j] == '=' {
            j += 1;
            while j < c.len() && c[j].is_whitespace() {
                j += 1;
            }
            if j >= c.len() {
                return Err(format!("key `{key}` has `=` but no value"));
            }
            let value = match c[j] {
                '"' => {
                    let (s, e) = quoted(&c, j)?;
                    j = e;
                    s
                }
                open @ ('{' | '[') => {
                    let close = if open == '{' { '}' } else { ']' };
                    let mut depth = 0usize;
                    let start = j;
                    loop {
                        if j >= c.len() {
                            return Err(format!("value of `{key}`: unclosed {open}"));
                        }
                        if c[j] == open {
                            depth += 1;
                        } else if c[j] == close {
                            depth -= 1;
                            if depth == 0 {
                                j += 1;
                                break;
                            }
                        }
                        j += 1;
                    }
                    let inner: String = c[start + 1..j - 1].iter().collect();
                    if open == '{' {
                        inner
                    } else {
                        c[start..j].iter().collect()
                    }
                }
                _ => {
                    let start = j;
                    while j < c.len() && !special(c[j]) {
                        j += 1;
                    }
                    if j == start {
                        return Err(format!("value of `{key}`: unexpected character {:?}", c[j]));
                    }
                    c[start..j].iter().collect()
                }
            };
            out.push((key, value));
            i = j;
        } else {
            out.push((key, "T".into()));
            i = j;
        }
    }
    Ok(out)
}

/// Parses a double-quoted string starting at `c\[i\] == '"'`; returns the
/// unescaped content and the index after the closing quote.
fn quoted(c: &[char], i: usize) -> std::result::Result<(String, usize), String> {
    let mut s = String::new();
    let mut j = i + 1;
    while j < c.len() {
        match c[j] {
            '\\' if j + 1 < c.len() => {
                s.push(if c[j + 1] == 'n' { '\n' } else { c[j + 1] });
                j += 2;
            }
            '"' => return Ok((s, j + 1)),
            ch => {
                s.push(ch);
                j += 1;
            }
        }
    }
    Err(format!("unterminated quoted string starting at column {}", i + 1))
}

/// One `name:type:count` triplet of `Properties`.
#[derive(Debug, Clone, PartialEq)]
struct Prop {
    name: String,
    kind: char,
    count: usize,
}

fn parse_properties(s: &str) -> std::result::Result<Vec<Prop>, String> {
    let parts: Vec<&str> = s.split(':').collect();
    if !parts.len().is_multiple_of(3) || parts.is_empty() {
        return Err(format!("Properties={s:?} is not a list of name:type:count triplets"));
    }
    let mut props = Vec::new();
    for t in parts.chunks(3) {
        let name = t[0];
        if name.is_empty() || name.chars().any(|c| c.is_whitespace()) {
            return Err(format!("Properties: invalid column name {name:?}"));
        }
        let kind = match t[1] {
            "S" | "R" | "I" | "L" => t[1].chars().next().unwrap_or('S'),
            other => return Err(format!("Properties: column `{name}` has type {other:?}, expected S, R, I or L")),
        };
        let count: usize = t[2]
            .parse()
            .ok()
            .filter(|&m| m > 0)
            .ok_or_else(|| format!("Properties: column `{name}` has count {:?}, expected an integer > 0", t[2]))?;
        props.push(Prop { name: name.to_string(), kind, count });
    }
    Ok(props)
}

fn parse_bool(s: &str) -> Option<bool> {
    match s {
        "T" | "true" | "True" | "TRUE" => Some(true),
        "F" | "false" | "False" | "FALSE" => Some(false),
        _ => None,
    }
}

/// Parses a number as the extxyz spec allows (Fortran `d` exponents too).
fn parse_real(s: &str) -> Option<f64> {
    let t = if s.contains(['d', 'D']) { s.replace(['d', 'D'], "e") } else { s.to_string() };
    t.parse::<f64>().ok()
}

fn parse_frame(comment: &str, rows: &[&str], comment_line: usize, loc: &dyn Fn(usize) -> String) -> Result<XyzFrame> {
    let bad = |line: usize, what: String| Error::Inconsistent(format!("{}: {what}", loc(line)));
    let info = parse_comment_line(comment).map_err(|e| bad(comment_line, format!("comment line: {e}")))?;
    let get = |key: &str| {
        info.iter()
            .find(|(k, _)| k == key)
            .or_else(|| info.iter().find(|(k, _)| k.eq_ignore_ascii_case(key)))
            .map(|(_, v)| v.as_str())
    };
    let unit = match get("length_unit") {
        Some(s) => LengthUnit::parse(s).ok_or_else(|| bad(comment_line, format!("unknown length_unit {s:?}")))?,
        None => LengthUnit::Angstrom,
    };
    let vel_per_metre = match get("velocity_unit") {
        Some(s) => {
            let base = s.strip_suffix("/s").ok_or_else(|| {
                bad(comment_line, format!("velocity_unit {s:?} must be a length unit per second, e.g. \"A/s\""))
            })?;
            LengthUnit::parse(base)
                .ok_or_else(|| bad(comment_line, format!("unknown velocity_unit {s:?}")))?
                .per_metre()
        }
        None => unit.per_metre(),
    };
    let number = |key: &str| -> Result<Option<f64>> {
        match get(key) {
            None => Ok(None),
            Some(v) => {
                parse_real(v).map(Some).ok_or_else(|| bad(comment_line, format!("`{key}` = {v:?} is not a number")))
            }
        }
    };
    let lattice = match get("Lattice") {
        None => None,
        Some(v) => {
            let nums: Vec<f64> = v
                .split(|c: char| c.is_whitespace() || c == ',' || c == '[' || c == ']')
                .filter(|t| !t.is_empty())
                .map(|t| parse_real(t).ok_or_else(|| bad(comment_line, format!("Lattice entry {t:?} is not a number"))))
                .collect::<Result<_>>()?;
            let l: [f64; 9] = match nums.len() {
                9 => std::array::from_fn(|k| unit.to_si(nums[k])),
                3 => {
                    let mut l = [0.0; 9];
                    l[0] = unit.to_si(nums[0]);
                    l[4] = unit.to_si(nums[1]);
                    l[8] = unit.to_si(nums[2]);
                    l
                }
                m => return Err(bad(comment_line, format!("Lattice has {m} numbers, expected 9 (or 3)"))),
            };
            Some(l)
        }
    };
    let pbc = match get("pbc") {
        None => [lattice.is_some(); 3],
        Some(v) => {
            let t: Vec<&str> = v.split(|c: char| c.is_whitespace() || c == ',').filter(|t| !t.is_empty()).collect();
            let b: Vec<bool> = t
                .iter()
                .map(|s| match *s {
                    "1" => Some(true),
                    "0" => Some(false),
                    s => parse_bool(s),
                })
                .collect::<Option<_>>()
                .ok_or_else(|| bad(comment_line, format!("pbc = {v:?}: expected three of T/F")))?;
            if b.len() != 3 {
                return Err(bad(comment_line, format!("pbc = {v:?}: expected three of T/F")));
            }
            [b[0], b[1], b[2]]
        }
    };
    let step = match get("step") {
        None => None,
        Some(v) => {
            Some(v.parse::<u64>().map_err(|_| bad(comment_line, format!("step = {v:?} is not an integer >= 0")))?)
        }
    };
    let time = number("time")?;
    let dt = number("dt")?;
    let height = number("h")?.map(|h| unit.to_si(h));
    let diameter = number("diameter")?.map(|d| unit.to_si(d));
    let table: Option<Vec<String>> = get("species_names").map(|s| s.split_whitespace().map(String::from).collect());

    let props = match get("Properties") {
        Some(p) => parse_properties(p).map_err(|e| bad(comment_line, e))?,
        None => {
            vec![Prop { name: "species".into(), kind: 'S', count: 1 }, Prop { name: "pos".into(), kind: 'R', count: 3 }]
        }
    };
    let plain = get("Properties").is_none();
    let ncols: usize = props.iter().map(|p| p.count).sum();
    let n = rows.len();
    let mut species_names = Vec::with_capacity(n);
    let mut species = Vec::with_capacity(n);
    let mut pos = Vec::with_capacity(n);
    let mut radius: Option<Vec<f64>> = None;
    let mut id: Option<Vec<u32>> = None;
    let mut vel: Option<Vec<Vec3>> = None;
    let mut omega: Option<Vec<Vec3>> = None;
    let mut extra: Vec<ExtraProperty> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    let mut has_species = false;
    let mut has_pos = false;
    for (r, row) in rows.iter().enumerate() {
        let line = comment_line + 1 + r;
        let tok: Vec<&str> = row.split_whitespace().collect();
        if tok.len() < ncols || (!plain && tok.len() != ncols) {
            return Err(bad(line, format!("{} columns, Properties announces {ncols}", tok.len())));
        }
        let mut c = 0;
        let mut extra_k = 0;
        for p in &props {
            let cols = &tok[c..c + p.count];
            c += p.count;
            let real = |k: usize| -> Result<f64> {
                parse_real(cols[k])
                    .ok_or_else(|| bad(line, format!("column `{}`: {:?} is not a number", p.name, cols[k])))
            };
            let vec3 =
                |scale: f64| -> Result<Vec3> { Ok(Vec3::new(real(0)? / scale, real(1)? / scale, real(2)? / scale)) };
            match (p.name.as_str(), p.kind, p.count) {
                ("species", 'S', 1) => {
                    has_species = true;
                    let name = cols[0].to_string();
                    let k = match &table {
                        Some(t) => t.iter().position(|x| *x == name).ok_or_else(|| {
                            bad(line, format!("species {name:?} is not in the header's species_names"))
                        })?,
                        None => match seen.iter().position(|x| *x == name) {
                            Some(k) => k,
                            None => {
                                seen.push(name.clone());
                                seen.len() - 1
                            }
                        },
                    };
                    let k = u16::try_from(k).map_err(|_| bad(line, "more than 65536 species".into()))?;
                    species.push(k);
                    species_names.push(name);
                }
                ("pos", 'R', 3) => {
                    has_pos = true;
                    pos.push(vec3(unit.per_metre())?);
                }
                ("radius", 'R', 1) => radius.get_or_insert_with(Vec::new).push(unit.to_si(real(0)?)),
                ("id", 'I', 1) => {
                    let v: u32 = cols[0].parse().map_err(|_| {
                        bad(line, format!("column `id`: {:?} is not an id (integer in 0..2^32)", cols[0]))
                    })?;
                    id.get_or_insert_with(Vec::new).push(v);
                }
                ("velo" | "vel", 'R', 3) => vel.get_or_insert_with(Vec::new).push(vec3(vel_per_metre)?),
                ("omega", 'R', 3) => omega.get_or_insert_with(Vec::new).push(vec3(1.0)?),
                (name, kind, count) => {
                    for t in cols {
                        let ok = match kind {
                            'R' => parse_real(t).is_some(),
                            'I' => t.parse::<i64>().is_ok(),
                            'L' => parse_bool(t).is_some(),
                            _ => true,
                        };
                        if !ok {
                            return Err(bad(line, format!("column `{name}` of type {kind}: {t:?} does not parse")));
                        }
                    }
                    if r == 0 {
                        extra.push(ExtraProperty {
                            name: name.to_string(),
                            kind,
                            components: count,
                            values: Vec::with_capacity(n * count),
                        });
                    }
                    extra[extra_k].values.extend(cols.iter().map(|t| t.to_string()));
                    extra_k += 1;
                }
            }
        }
    }
    if n > 0 && !has_pos {
        return Err(bad(comment_line, "Properties has no `pos:R:3` column".into()));
    }
    if n > 0 && !has_species {
        species = vec![0; n];
        species_names = vec![String::new(); n];
    }
    Ok(XyzFrame {
        info,
        lattice,
        pbc,
        unit,
        step,
        time,
        dt,
        height,
        diameter,
        species_names,
        species,
        pos,
        radius,
        id,
        vel,
        omega,
        extra,
    })
}

/// Checks that `frame` holds the state of `particles`: the same count,
/// ids and species exactly, and every position coordinate within `rel_tol`
/// of the particle's (relative to the coordinate's magnitude).
pub fn matches_particles(frame: &XyzFrame, particles: &Particles, rel_tol: f64) -> Result<()> {
    let src = "XYZ frame";
    if frame.len() != particles.len() {
        return Err(bad_file(src, format!("{} particles, expected {}", frame.len(), particles.len())));
    }
    if let Some(ids) = &frame.id {
        if ids.as_slice() != particles.ids() {
            return Err(bad_file(src, "ids differ"));
        }
    }
    if frame.species != particles.species() {
        return Err(bad_file(src, "species differ"));
    }
    for (i, (a, b)) in frame.pos.iter().zip(particles.pos()).enumerate() {
        for (x, y) in [(a.x, b.x), (a.y, b.y), (a.z, b.z)] {
            if (x - y).abs() > rel_tol * y.abs().max(f64::MIN_POSITIVE) {
                return Err(bad_file(src, format!("position of particle {i} differs: {a} vs {b}")));
            }
        }
    }
    Ok(())
}
