//! Scene files: a whole drying scene in TOML, with the unit of every
//! quantity in its key name (`radius_nm`, `dt_ns`, `zeta_mV`…).
//!
//! The schema, with every key, its unit, default and valid range, and a
//! complete example, is in `docs/io.md`. In short:
//!
//! | section | what |
//! |---|---|
//! | top level | `format_version` (1), `name`, `description` |
//! | `[box]` | periodic base `lx_nm`, `ly_nm` |
//! | `[particles.random]` or `[[particles.sphere]]` | the generation recipe (count, radius, film thickness, seed, sweeps, clearance) or an explicit list |
//! | `[materials.sphere]`, `[materials.substrate]` | density, Young's modulus, Poisson's ratio |
//! | `[solvent]` | viscosity, temperature |
//! | `[forces.contact]`, `[forces.dlvo]`, `[forces.capillary]`, `[forces.drag]`, `[forces.brownian]` | each force's switch and parameters |
//! | `[integrator]` | scheme and time step |
//! | `[interface.constant_rate]` or `[interface.tabulated]` | the law h(t) |
//! | `[run]` | end time and/or h/d to stop at, threads, noise seed |
//! | `[output]` | folder, every-N steps for XYZ / CSV / pictures / checkpoints, snapshot h/d list |
//!
//! Unknown keys are errors (`deny_unknown_fields`); missing keys inside a
//! section take the paper's values (those the paper does not give are
//! the documented assumptions of docs/physics.md); `[box]`, `[particles]`,
//! `[interface]` and `[run]` must be given. Every value is validated
//! ([`SceneFile::validate`]) with an error naming the field, e.g.
//! ``invalid parameter `forces.contact.restitution` = 1.5: must be in (0, 1]``.

use crate::fsutil::{bad_file, io_err, write_atomic};
use crate::xyz::LengthUnit;
use dryfilm_core::error::{check_non_negative, check_positive, check_range};
use dryfilm_core::units::{celsius, mm_per_s, mn_per_m, nm, ns, us, GPa, ZERO_CELSIUS};
use dryfilm_core::{
    ConstantEvaporation, Domain, Error, InterfaceLaw, Material, Result, Solvent, TabulatedInterface, Vec3,
};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The scene-file format version this crate reads and writes.
pub const SCENE_FORMAT_VERSION: u32 = 1;

fn format_version_default() -> u32 {
    SCENE_FORMAT_VERSION
}
fn is_empty(s: &str) -> bool {
    s.is_empty()
}

/// A complete drying scene as stored in a TOML scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Scene-file format version (must be [`SCENE_FORMAT_VERSION`]).
    #[serde(default = "format_version_default")]
    pub format_version: u32,
    /// Short name of the scene.
    #[serde(default, skip_serializing_if = "is_empty")]
    pub name: String,
    /// Free text.
    #[serde(default, skip_serializing_if = "is_empty")]
    pub description: String,
    /// The periodic box.
    #[serde(rename = "box")]
    pub domain: BoxSection,
    /// The spheres: a random-packing recipe or an explicit list.
    pub particles: ParticlesSection,
    /// Sphere and substrate materials.
    #[serde(default)]
    pub materials: MaterialsSection,
    /// The liquid.
    #[serde(default)]
    pub solvent: SolventSection,
    /// Force laws and their parameters.
    #[serde(default)]
    pub forces: ForcesSection,
    /// Integration scheme and time step.
    #[serde(default)]
    pub integrator: IntegratorSection,
    /// The gas–liquid interface law h(t).
    pub interface: InterfaceSection,
    /// When to stop, threads, noise seed.
    pub run: RunSection,
    /// What to write, where and how often.
    #[serde(default)]
    pub output: OutputSection,
}

/// `[box]`: the periodic base of the domain (substrate at z = 0, open above).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSection {
    /// Box length in x \[nm\], > 0.
    pub lx_nm: f64,
    /// Box length in y \[nm\], > 0.
    pub ly_nm: f64,
}

/// `[particles]`: exactly one of `[particles.random]` and `[[particles.sphere]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSection {
    /// Random non-overlapping packing in the initial film.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random: Option<RandomParticles>,
    /// Explicit spheres.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sphere: Vec<ExplicitSphere>,
}

/// `[particles.random]`: `count` equal spheres placed at random (lattice +
/// hard-sphere Monte Carlo) in the slab `r ≤ z ≤ film_thickness − r`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomParticles {
    /// Number of spheres, ≥ 1.
    pub count: usize,
    /// Sphere radius \[nm\], > 0.
    pub radius_nm: f64,
    /// Thickness of the slab the centres are placed in \[nm\], ≥ 2 radius and
    /// at most the initial interface height.
    pub film_thickness_nm: f64,
    /// Seed of the placement's random stream (default 0).
    #[serde(default)]
    pub seed: u64,
    /// Hard-sphere Monte Carlo sweeps (default 500).
    #[serde(default = "default_sweeps")]
    pub sweeps: usize,
    /// Smallest surface gap between spheres and to the slab faces \[nm\], ≥ 0 (default 0).
    #[serde(default)]
    pub clearance_nm: f64,
    /// Species index of the spheres (default 0).
    #[serde(default)]
    pub species: u16,
}

fn default_sweeps() -> usize {
    500
}

/// `[[particles.sphere]]`: one sphere, at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExplicitSphere {
    /// Centre x \[nm\] (wrapped into the box).
    pub x_nm: f64,
    /// Centre y \[nm\] (wrapped into the box).
    pub y_nm: f64,
    /// Centre height above the substrate z \[nm\], ≥ 0.
    pub z_nm: f64,
    /// Radius \[nm\], > 0.
    pub radius_nm: f64,
    /// Species index (default 0).
    #[serde(default)]
    pub species: u16,
}

impl ExplicitSphere {
    /// Centre \[m\].
    pub fn position(&self) -> Vec3 {
        Vec3::new(nm(self.x_nm), nm(self.y_nm), nm(self.z_nm))
    }
    /// Radius \[m\].
    pub fn radius(&self) -> f64 {
        nm(self.radius_nm)
    }
}

/// `[materials]`: sphere and substrate materials (default: silica and glass, assumed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialsSection {
    /// The spheres.
    pub sphere: MaterialSpec,
    /// The substrate.
    pub substrate: MaterialSpec,
}

/// `[materials.sphere]` / `[materials.substrate]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialSpec {
    /// Density ρ \[kg/m³\], > 0 (default 2200, silica).
    pub density_kg_per_m3: f64,
    /// Young's modulus E \[GPa\], > 0 (default 73).
    #[serde(rename = "youngs_modulus_GPa")]
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio ν \[-\], in (−1, 0.5) (default 0.17).
    pub poisson_ratio: f64,
}

impl Default for MaterialSpec {
    fn default() -> Self {
        Self { density_kg_per_m3: 2200.0, youngs_modulus_gpa: 73.0, poisson_ratio: 0.17 }
    }
}

impl MaterialSpec {
    /// As a validated [`Material`] (SI).
    pub fn to_material(&self) -> Result<Material> {
        Material::new(self.density_kg_per_m3, GPa(self.youngs_modulus_gpa), self.poisson_ratio)
    }
}

/// `[solvent]`: the liquid (default: water at 20 °C, the paper).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolventSection {
    /// Dynamic viscosity μ \[Pa s\], > 0 (default 1.0e-3).
    #[serde(rename = "viscosity_Pa_s")]
    pub viscosity_pa_s: f64,
    /// Temperature \[°C\], > −273.15 (default 20).
    #[serde(rename = "temperature_C")]
    pub temperature_c: f64,
}

impl Default for SolventSection {
    fn default() -> Self {
        Self { viscosity_pa_s: 1.0e-3, temperature_c: 20.0 }
    }
}

/// `[forces]`: each force law's switch and parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ForcesSection {
    /// Hertz–Mindlin contact (sphere–sphere and sphere–substrate).
    pub contact: ContactSection,
    /// DLVO: electrostatic double layer and van der Waals.
    pub dlvo: DlvoSection,
    /// Capillary forces: vertical and lateral immersion.
    pub capillary: CapillarySection,
    /// Stokes drag.
    pub drag: DragSection,
    /// Brownian force.
    pub brownian: BrownianSection,
}

/// Tangential spring model of the contact law.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TangentialModel {
    /// Stored spring energy kept when the overlap changes (default).
    #[default]
    EnergyConserving,
    /// Spring displacement kept (LAMMPS `mindlin`).
    Displacement,
}

/// `[forces.contact]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactSection {
    /// Switch (default true).
    pub enabled: bool,
    /// Restitution coefficient of sphere–sphere impacts e \[-\], in (0, 1] (default 0.5, assumed).
    pub restitution: f64,
    /// Restitution coefficient of sphere–substrate impacts \[-\], in (0, 1] (default 0.5, assumed).
    pub restitution_substrate: f64,
    /// Friction coefficient sphere–sphere μ \[-\], ≥ 0 (default 0.2, the paper).
    pub friction_sphere: f64,
    /// Friction coefficient sphere–substrate \[-\], ≥ 0 (default 0.02, the paper).
    pub friction_substrate: f64,
    /// Tangential spring model (default `energy-conserving`).
    pub tangential: TangentialModel,
}

impl Default for ContactSection {
    fn default() -> Self {
        Self {
            enabled: true,
            restitution: 0.5,
            restitution_substrate: 0.5,
            friction_sphere: 0.2,
            friction_substrate: 0.02,
            tangential: TangentialModel::EnergyConserving,
        }
    }
}

/// Van der Waals expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VdwForm {
    /// The paper's Derjaguin small-gap form A R*/(6H²) (default).
    #[default]
    SmallGap,
    /// Hamaker's full sphere–sphere / sphere–plate expressions.
    Hamaker,
}

/// `[forces.dlvo]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DlvoSection {
    /// Switch (default true).
    pub enabled: bool,
    /// Particle zeta potential ζ \[mV\], |ζ| ≤ 1000 (default −50, the paper).
    #[serde(rename = "zeta_mV")]
    pub zeta_mv: f64,
    /// Substrate zeta potential \[mV\], |ζ| ≤ 1000 (default −50, assumed).
    #[serde(rename = "substrate_zeta_mV")]
    pub substrate_zeta_mv: f64,
    /// Salt concentration \[mol/L\], in (0, 10] (default 1e-3, assumed).
    #[serde(rename = "electrolyte_mol_per_L")]
    pub electrolyte_mol_per_l: f64,
    /// Ionic valency Z of the symmetric electrolyte \[-\], in 1..=10 (default 1).
    pub valency: u32,
    /// Relative permittivity ε_r \[-\], ≥ 1 (default 80.2, assumed).
    pub relative_permittivity: f64,
    /// Sphere–solvent–sphere Hamaker constant A \[J\], |A| ≤ 1e-16 (default 0.8e-20, assumed).
    #[serde(rename = "hamaker_J")]
    pub hamaker_j: f64,
    /// Sphere–solvent–substrate Hamaker constant \[J\], |A| ≤ 1e-16 (default 0.8e-20, assumed).
    #[serde(rename = "hamaker_substrate_J")]
    pub hamaker_substrate_j: f64,
    /// Van der Waals gap clamp H_min \[nm\], > 0 (default 0.4, assumed).
    pub h_min_nm: f64,
    /// Van der Waals expression (default `small-gap`).
    pub vdw_form: VdwForm,
    /// Cutoff tolerance relative to each law's contact force \[-\], in (0, 1) (default 1e-3).
    pub tolerance: f64,
}

impl Default for DlvoSection {
    fn default() -> Self {
        Self {
            enabled: true,
            zeta_mv: -50.0,
            substrate_zeta_mv: -50.0,
            electrolyte_mol_per_l: 1e-3,
            valency: 1,
            relative_permittivity: 80.2,
            hamaker_j: 0.8e-20,
            hamaker_substrate_j: 0.8e-20,
            h_min_nm: 0.4,
            vdw_form: VdwForm::SmallGap,
            tolerance: 1e-3,
        }
    }
}

/// How the visible ratio enters the lateral capillary force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Screening {
    /// β symmetrised, Newton's third law kept (default).
    #[default]
    Symmetric,
    /// The paper's one-sided form.
    OneSided,
}

/// Where the contact line sits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Closure {
    /// The paper's flat-film closure (contact line at the far-field height; default).
    #[default]
    Flat,
    /// Single-particle K₀ meniscus closure (uses `capillary_length_mm`).
    K0,
}

/// Distance dependence of the lateral immersion force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LateralLaw {
    /// 1/L, the paper's Eq. 6a (default).
    #[default]
    InverseDistance,
    /// q K₁(qL) (uses `capillary_length_mm`).
    BesselK1,
}

/// `[forces.capillary]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CapillarySection {
    /// Switch for both capillary forces (default true).
    pub enabled: bool,
    /// Surface tension γ \[mN/m\], > 0 (default 72.75, water at 20 °C, assumed).
    #[serde(rename = "surface_tension_mN_per_m")]
    pub surface_tension_mn_per_m: f64,
    /// Contact angle θ \[deg\], in \[0, 180\] (default 60, the paper).
    pub contact_angle_deg: f64,
    /// Vertical capillary force on (default true).
    pub vertical: bool,
    /// Lateral immersion force on (default true).
    pub lateral: bool,
    /// Visible-ratio screening (default `symmetric`).
    pub screening: Screening,
    /// Meniscus closure (default `flat`).
    pub closure: Closure,
    /// Lateral distance law (default `inverse-distance`).
    pub lateral_law: LateralLaw,
    /// Capillary length 1/q \[mm\], > 0, used by the `k0` closure and the
    /// `bessel-k1` law (default 2.72, water: √(γ/(Δρ g))).
    pub capillary_length_mm: f64,
    /// Visibility-list rebuild threshold δ_β / r of the lateral force
    /// \[-\], ≥ 0 (default 0.02, the capillary crate's
    /// `RECOMMENDED_REBUILD_THRESHOLD`): the screening β is searched afresh
    /// once a protruding sphere has moved horizontally by this fraction of
    /// a radius, and reused in between (forces follow the current
    /// positions and charges; only β is frozen). 0 searches at every step
    /// (exact screening: the paper presets' step 4–6× dearer, measured). A numerical approximation the
    /// paper does not make; its measured error is in docs/physics.md.
    pub lateral_rebuild_threshold: f64,
}

impl Default for CapillarySection {
    fn default() -> Self {
        Self {
            enabled: true,
            surface_tension_mn_per_m: 72.75,
            contact_angle_deg: 60.0,
            vertical: true,
            lateral: true,
            screening: Screening::Symmetric,
            closure: Closure::Flat,
            lateral_law: LateralLaw::InverseDistance,
            capillary_length_mm: 2.72,
            lateral_rebuild_threshold: 0.02,
        }
    }
}

impl CapillarySection {
    /// Surface tension \[N/m\].
    pub fn surface_tension(&self) -> f64 {
        mn_per_m(self.surface_tension_mn_per_m)
    }
    /// Contact angle \[rad\].
    pub fn contact_angle(&self) -> f64 {
        self.contact_angle_deg.to_radians()
    }
    /// Inverse capillary length q \[1/m\].
    pub fn inverse_capillary_length(&self) -> f64 {
        1e3 / self.capillary_length_mm
    }
}

impl DlvoSection {
    /// Particle zeta potential \[V\].
    pub fn zeta(&self) -> f64 {
        self.zeta_mv * 1e-3
    }
    /// Substrate zeta potential \[V\].
    pub fn substrate_zeta(&self) -> f64 {
        self.substrate_zeta_mv * 1e-3
    }
    /// Van der Waals gap clamp \[m\].
    pub fn h_min(&self) -> f64 {
        nm(self.h_min_nm)
    }
}

/// `[forces.drag]`: Stokes drag.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DragSection {
    /// Translational drag 6πμr on (default true).
    pub enabled: bool,
    /// Rotational drag 8πμr³ (and rotational noise) on (default false, as in the paper).
    pub rotational: bool,
}

impl Default for DragSection {
    fn default() -> Self {
        Self { enabled: true, rotational: false }
    }
}

/// `[forces.brownian]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BrownianSection {
    /// Brownian force on (default true; requires drag).
    pub enabled: bool,
}

impl Default for BrownianSection {
    fn default() -> Self {
        Self { enabled: true }
    }
}

/// Integration scheme names (as `dryfilm_integrate::Scheme` parses them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeName {
    /// The paper's explicit Euler.
    ExplicitEuler,
    /// Semi-implicit (symplectic) Euler.
    SemiImplicitEuler,
    /// BAOAB (default).
    #[default]
    Baoab,
    /// Grønbech-Jensen–Farago.
    Gjf,
    /// Overdamped Brownian dynamics.
    Overdamped,
}

impl SchemeName {
    /// The name in scene files and on the command line.
    pub const fn as_str(self) -> &'static str {
        match self {
            SchemeName::ExplicitEuler => "explicit-euler",
            SchemeName::SemiImplicitEuler => "semi-implicit-euler",
            SchemeName::Baoab => "baoab",
            SchemeName::Gjf => "gjf",
            SchemeName::Overdamped => "overdamped",
        }
    }
}

/// `[integrator]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegratorSection {
    /// Scheme (default `baoab`; the paper used `explicit-euler`).
    pub scheme: SchemeName,
    /// Time step \[ns\], > 0 (default 0.01, the paper).
    pub dt_ns: f64,
}

impl Default for IntegratorSection {
    fn default() -> Self {
        Self { scheme: SchemeName::Baoab, dt_ns: 0.01 }
    }
}

/// `[interface]`: exactly one of `[interface.constant_rate]` and `[interface.tabulated]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct InterfaceSection {
    /// h(t) = max(h0 − v t, 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub constant_rate: Option<ConstantRate>,
    /// Tabulated h(t), linearly interpolated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tabulated: Option<Tabulated>,
}

/// `[interface.constant_rate]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantRate {
    /// Initial film thickness h0 \[nm\], > 0.
    pub h0_nm: f64,
    /// Evaporation rate v_e \[mm/s\], ≥ 0.
    pub rate_mm_per_s: f64,
}

/// `[interface.tabulated]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tabulated {
    /// Points `[t_us, h_nm]`: time \[µs\] strictly increasing, thickness \[nm\] ≥ 0;
    /// h is held constant before the first and after the last point.
    pub points_us_nm: Vec<[f64; 2]>,
}

/// `[run]`: at least one of `end_time_us` and `stop_at_h_over_d`; the run
/// stops at whichever comes first.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunSection {
    /// Simulated time to stop at \[µs\], > 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_time_us: Option<f64>,
    /// Stop when h/d falls to this value or below \[-\], ≥ 0.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_at_h_over_d: Option<f64>,
    /// Worker threads (1 = serial, 0 = all cores; results do not depend on it). Default 1.
    pub threads: usize,
    /// Seed of the Brownian noise (default 0).
    pub seed: u64,
}

impl Default for RunSection {
    fn default() -> Self {
        Self { end_time_us: None, stop_at_h_over_d: None, threads: 1, seed: 0 }
    }
}

/// `[output]`: every-N values are in steps; 0 switches that output off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSection {
    /// Folder for every output file (created when missing). Default `output`.
    pub directory: String,
    /// Extended-XYZ trajectory frame every N steps (default 10000).
    pub xyz_every: u64,
    /// Length unit of the XYZ file: `A`, `nm` or `m` (default `A`).
    pub xyz_length_unit: LengthUnit,
    /// CSV time-series row every N steps (default 1000).
    pub csv_every: u64,
    /// Number of layers with columns in the CSV file (default 3).
    pub csv_layers: usize,
    /// Snapshot pictures every N steps (default 0: off).
    pub snapshot_every: u64,
    /// Snapshot pictures when h/d first falls to these values (and a grid of
    /// them at the end, like the paper's Fig. 5). Each ≥ 0. Default none.
    pub snapshot_h_over_d: Vec<f64>,
    /// Checkpoint every N steps (default 0: off; one is always written at the end).
    pub checkpoint_every: u64,
}

impl Default for OutputSection {
    fn default() -> Self {
        Self {
            directory: "output".into(),
            xyz_every: 10_000,
            xyz_length_unit: LengthUnit::Angstrom,
            csv_every: 1000,
            csv_layers: 3,
            snapshot_every: 0,
            snapshot_h_over_d: Vec::new(),
            checkpoint_every: 0,
        }
    }
}

/// Rewrites `key = 0.000000000000000000008`-style values (the TOML
/// writer never uses exponents) as `key = 8e-21`; the value is unchanged
/// (shortest round-trip form).
fn scientific_floats(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_multiline = false; // inside a multi-line string: leave alone
    for line in text.lines() {
        let was_inside = in_multiline;
        if (line.matches("\"\"\"").count() + line.matches("'''").count()) % 2 == 1 {
            in_multiline = !in_multiline;
        }
        if was_inside || in_multiline {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        let rewritten = line.split_once(" = ").and_then(|(key, value)| {
            let simple_key = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
            let numeric = value.contains('.') && value.chars().all(|c| c.is_ascii_digit() || c == '.' || c == '-');
            let x: f64 = value.parse().ok()?;
            let a = x.abs();
            (simple_key && numeric && a != 0.0 && !(1e-4..1e15).contains(&a)).then(|| format!("{key} = {x:e}"))
        });
        out.push_str(rewritten.as_deref().unwrap_or(line));
        out.push('\n');
    }
    out
}

/// An error for the `k`-th entry of a list field.
fn entry_err(field: &str, k: usize, value: f64, range: &str) -> Error {
    Error::Inconsistent(format!("invalid parameter `{field}[{k}]` = {value}: must be {range}"))
}

impl SceneFile {
    /// Parses and validates a scene from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        Self::parse(text, "scene")
    }

    fn parse(text: &str, source: &str) -> Result<Self> {
        let s: SceneFile = toml::from_str(text).map_err(|e| bad_file(source, e.to_string().trim_end()))?;
        s.validate()?;
        Ok(s)
    }

    /// The scene as TOML text (every key written, units in the key names).
    pub fn to_toml_string(&self) -> Result<String> {
        let body =
            toml::to_string(self).map_err(|e| Error::Inconsistent(format!("cannot write scene as TOML: {e}")))?;
        let body = scientific_floats(&body);
        Ok(format!(
            "# dryfilm scene file (format_version {SCENE_FORMAT_VERSION}); the unit of each value is in its key name.\n\
             # Schema: docs/io.md.\n\n{body}"
        ))
    }

    /// Reads and validates the scene file `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Writes the scene to `path` (atomically; the parent folder is created).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        write_atomic(path, self.to_toml_string()?.as_bytes())
    }

    /// The paper's monolayer scene (coverage 1.0): 841 spheres of 50 nm in
    /// a 1.35 µm × 1.35 µm box under a 150 nm film drying at 10 mm/s for
    /// 15 µs, dt = 0.01 ns, explicit Euler, ζ = −50 mV, 20 °C, μ = 1e-3 Pa s,
    /// θ = 60°, friction 0.2 / 0.02; assumed: silica, e = 0.5, γ = 72.75 mN/m,
    /// ε_r = 80.2, 1 mM, A = 0.8e-20 J, H_min = 0.4 nm.
    pub fn paper_monolayer() -> Self {
        Self::paper(841, "paper-monolayer", "Fujita & Yamaguchi, coverage ratio 1.0 (841 spheres, phi = 0.2)")
    }

    /// The paper's bilayer scene (coverage 2.0): as
    /// [`SceneFile::paper_monolayer`] with 1683 spheres.
    pub fn paper_bilayer() -> Self {
        Self::paper(1683, "paper-bilayer", "Fujita & Yamaguchi, coverage ratio 2.0 (1683 spheres, phi = 0.4)")
    }

    fn paper(count: usize, name: &str, description: &str) -> Self {
        SceneFile {
            format_version: SCENE_FORMAT_VERSION,
            name: name.into(),
            description: description.into(),
            domain: BoxSection { lx_nm: 1350.0, ly_nm: 1350.0 },
            particles: ParticlesSection {
                random: Some(RandomParticles {
                    count,
                    radius_nm: 25.0,
                    film_thickness_nm: 150.0,
                    seed: 1,
                    sweeps: 500,
                    clearance_nm: 0.0,
                    species: 0,
                }),
                sphere: Vec::new(),
            },
            materials: MaterialsSection::default(),
            solvent: SolventSection::default(),
            forces: ForcesSection::default(),
            integrator: IntegratorSection { scheme: SchemeName::ExplicitEuler, dt_ns: 0.01 },
            interface: InterfaceSection {
                constant_rate: Some(ConstantRate { h0_nm: 150.0, rate_mm_per_s: 10.0 }),
                tabulated: None,
            },
            run: RunSection { end_time_us: Some(15.0), stop_at_h_over_d: None, threads: 1, seed: 1 },
            output: OutputSection {
                directory: format!("output/{name}"),
                snapshot_h_over_d: vec![3.0, 2.0, 1.6, 1.2, 0.8, 0.5, 0.3, 0.0],
                ..OutputSection::default()
            },
        }
    }

    /// Checks every value; the first problem is returned as an error naming
    /// the field (`InvalidParameter` for a value out of range, `Inconsistent`
    /// for a combination or a list entry).
    pub fn validate(&self) -> Result<()> {
        if self.format_version != SCENE_FORMAT_VERSION {
            return Err(Error::invalid("format_version", self.format_version as f64, "1"));
        }
        check_positive("box.lx_nm", self.domain.lx_nm)?;
        check_positive("box.ly_nm", self.domain.ly_nm)?;
        self.validate_particles()?;
        self.validate_materials()?;
        check_positive("solvent.viscosity_Pa_s", self.solvent.viscosity_pa_s)?;
        let t = self.solvent.temperature_c;
        if !(t.is_finite() && t > -ZERO_CELSIUS) {
            return Err(Error::invalid("solvent.temperature_C", t, "> -273.15 and finite"));
        }
        self.validate_forces()?;
        check_positive("integrator.dt_ns", self.integrator.dt_ns)?;
        self.validate_interface()?;
        self.validate_run()?;
        if self.output.directory.trim().is_empty() {
            return Err(Error::Inconsistent("invalid parameter `output.directory`: must not be empty".into()));
        }
        for (k, &x) in self.output.snapshot_h_over_d.iter().enumerate() {
            if !(x.is_finite() && x >= 0.0) {
                return Err(entry_err("output.snapshot_h_over_d", k, x, ">= 0 and finite"));
            }
        }
        // Cross-field: the random packing must start inside the liquid.
        if let Some(r) = &self.particles.random {
            let h0 = self.interface_law()?.height(0.0);
            if nm(r.film_thickness_nm) > h0 * (1.0 + 1e-12) {
                return Err(Error::Inconsistent(format!(
                    "particles.random.film_thickness_nm = {} exceeds the initial interface height {} nm: \
                     spheres would start above the liquid",
                    r.film_thickness_nm,
                    h0 * 1e9
                )));
            }
        }
        Ok(())
    }

    fn validate_particles(&self) -> Result<()> {
        let p = &self.particles;
        match (&p.random, p.sphere.is_empty()) {
            (Some(_), false) => {
                return Err(Error::Inconsistent(
                    "particles: give either [particles.random] or [[particles.sphere]], not both".into(),
                ))
            }
            (None, true) => {
                return Err(Error::Inconsistent(
                    "particles: give [particles.random] (a recipe) or at least one [[particles.sphere]]".into(),
                ))
            }
            _ => {}
        }
        if let Some(r) = &p.random {
            if r.count == 0 {
                return Err(Error::invalid("particles.random.count", 0.0, ">= 1"));
            }
            check_positive("particles.random.radius_nm", r.radius_nm)?;
            let f = r.film_thickness_nm;
            if !(f.is_finite() && f >= 2.0 * r.radius_nm) {
                return Err(Error::invalid("particles.random.film_thickness_nm", f, ">= 2 * radius_nm and finite"));
            }
            check_non_negative("particles.random.clearance_nm", r.clearance_nm)?;
        }
        for (k, s) in p.sphere.iter().enumerate() {
            for (name, v) in [("particles.sphere.x_nm", s.x_nm), ("particles.sphere.y_nm", s.y_nm)] {
                if !v.is_finite() {
                    return Err(entry_err(name, k, v, "finite"));
                }
            }
            if !(s.z_nm.is_finite() && s.z_nm >= 0.0) {
                return Err(entry_err("particles.sphere.z_nm", k, s.z_nm, ">= 0 (above the substrate) and finite"));
            }
            if !(s.radius_nm.is_finite() && s.radius_nm > 0.0) {
                return Err(entry_err("particles.sphere.radius_nm", k, s.radius_nm, "> 0 and finite"));
            }
        }
        Ok(())
    }

    fn validate_materials(&self) -> Result<()> {
        let checks: [(&MaterialSpec, [&'static str; 3]); 2] = [
            (
                &self.materials.sphere,
                [
                    "materials.sphere.density_kg_per_m3",
                    "materials.sphere.youngs_modulus_GPa",
                    "materials.sphere.poisson_ratio",
                ],
            ),
            (
                &self.materials.substrate,
                [
                    "materials.substrate.density_kg_per_m3",
                    "materials.substrate.youngs_modulus_GPa",
                    "materials.substrate.poisson_ratio",
                ],
            ),
        ];
        for (m, names) in checks {
            check_positive(names[0], m.density_kg_per_m3)?;
            check_positive(names[1], m.youngs_modulus_gpa)?;
            let nu = m.poisson_ratio;
            if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
                return Err(Error::invalid(names[2], nu, "in (-1, 0.5)"));
            }
        }
        Ok(())
    }

    fn validate_forces(&self) -> Result<()> {
        let f = &self.forces;
        let c = &f.contact;
        let unit_open_closed = |name: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 && v <= 1.0 {
                Ok(())
            } else {
                Err(Error::invalid(name, v, "in (0, 1]"))
            }
        };
        unit_open_closed("forces.contact.restitution", c.restitution)?;
        unit_open_closed("forces.contact.restitution_substrate", c.restitution_substrate)?;
        check_non_negative("forces.contact.friction_sphere", c.friction_sphere)?;
        check_non_negative("forces.contact.friction_substrate", c.friction_substrate)?;
        let d = &f.dlvo;
        check_range("forces.dlvo.zeta_mV", d.zeta_mv, -1000.0, 1000.0, "in [-1000, 1000] mV")?;
        check_range("forces.dlvo.substrate_zeta_mV", d.substrate_zeta_mv, -1000.0, 1000.0, "in [-1000, 1000] mV")?;
        let cs = d.electrolyte_mol_per_l;
        if !(cs.is_finite() && cs > 0.0 && cs <= 10.0) {
            return Err(Error::invalid("forces.dlvo.electrolyte_mol_per_L", cs, "in (0, 10] mol/L"));
        }
        if !(1..=10).contains(&d.valency) {
            return Err(Error::invalid("forces.dlvo.valency", d.valency as f64, "an integer in 1..=10"));
        }
        check_range("forces.dlvo.relative_permittivity", d.relative_permittivity, 1.0, f64::MAX, ">= 1 and finite")?;
        check_range("forces.dlvo.hamaker_J", d.hamaker_j, -1e-16, 1e-16, "finite with |A| <= 1e-16 J")?;
        check_range(
            "forces.dlvo.hamaker_substrate_J",
            d.hamaker_substrate_j,
            -1e-16,
            1e-16,
            "finite with |A| <= 1e-16 J",
        )?;
        check_positive("forces.dlvo.h_min_nm", d.h_min_nm)?;
        if !(d.tolerance.is_finite() && d.tolerance > 0.0 && d.tolerance < 1.0) {
            return Err(Error::invalid("forces.dlvo.tolerance", d.tolerance, "in (0, 1)"));
        }
        let k = &f.capillary;
        check_positive("forces.capillary.surface_tension_mN_per_m", k.surface_tension_mn_per_m)?;
        check_range("forces.capillary.contact_angle_deg", k.contact_angle_deg, 0.0, 180.0, "in [0, 180] deg")?;
        check_positive("forces.capillary.capillary_length_mm", k.capillary_length_mm)?;
        check_non_negative("forces.capillary.lateral_rebuild_threshold", k.lateral_rebuild_threshold)?;
        if f.brownian.enabled && !f.drag.enabled {
            return Err(Error::Inconsistent(
                "forces.brownian.enabled = true requires forces.drag.enabled = true \
                 (the noise is the drag's fluctuation-dissipation partner)"
                    .into(),
            ));
        }
        Ok(())
    }

    fn validate_interface(&self) -> Result<()> {
        let i = &self.interface;
        match (&i.constant_rate, &i.tabulated) {
            (Some(_), Some(_)) => Err(Error::Inconsistent(
                "interface: give either [interface.constant_rate] or [interface.tabulated], not both".into(),
            )),
            (None, None) => Err(Error::Inconsistent(
                "interface: give [interface.constant_rate] (h0_nm, rate_mm_per_s) or [interface.tabulated] (points_us_nm)"
                    .into(),
            )),
            (Some(c), None) => {
                check_positive("interface.constant_rate.h0_nm", c.h0_nm)?;
                check_non_negative("interface.constant_rate.rate_mm_per_s", c.rate_mm_per_s)?;
                Ok(())
            }
            (None, Some(t)) => {
                if t.points_us_nm.is_empty() {
                    return Err(Error::Inconsistent(
                        "invalid parameter `interface.tabulated.points_us_nm`: needs at least one [t_us, h_nm] point"
                            .into(),
                    ));
                }
                for (k, p) in t.points_us_nm.iter().enumerate() {
                    if !p[0].is_finite() {
                        return Err(entry_err("interface.tabulated.points_us_nm (time)", k, p[0], "finite"));
                    }
                    if k > 0 && p[0] <= t.points_us_nm[k - 1][0] {
                        return Err(entry_err("interface.tabulated.points_us_nm (time)", k, p[0], "strictly increasing"));
                    }
                    if !(p[1].is_finite() && p[1] >= 0.0) {
                        return Err(entry_err("interface.tabulated.points_us_nm (height)", k, p[1], ">= 0 and finite"));
                    }
                }
                Ok(())
            }
        }
    }

    fn validate_run(&self) -> Result<()> {
        let r = &self.run;
        if r.end_time_us.is_none() && r.stop_at_h_over_d.is_none() {
            return Err(Error::Inconsistent(
                "run: no stop condition: set run.end_time_us and/or run.stop_at_h_over_d".into(),
            ));
        }
        if let Some(t) = r.end_time_us {
            check_positive("run.end_time_us", t)?;
        }
        if let Some(x) = r.stop_at_h_over_d {
            check_non_negative("run.stop_at_h_over_d", x)?;
        }
        Ok(())
    }

    /// The box as a film [`Domain`] \[m\].
    pub fn domain(&self) -> Result<Domain> {
        Domain::film(nm(self.domain.lx_nm), nm(self.domain.ly_nm))
    }

    /// The solvent (SI: Pa s, K).
    pub fn solvent(&self) -> Result<Solvent> {
        Solvent::new(self.solvent.viscosity_pa_s, celsius(self.solvent.temperature_c))
    }

    /// The interface law h(t) (SI).
    pub fn interface_law(&self) -> Result<Box<dyn InterfaceLaw>> {
        match (&self.interface.constant_rate, &self.interface.tabulated) {
            (Some(c), None) => Ok(Box::new(ConstantEvaporation::new(nm(c.h0_nm), mm_per_s(c.rate_mm_per_s))?)),
            (None, Some(t)) => {
                let pts: Vec<(f64, f64)> = t.points_us_nm.iter().map(|p| (us(p[0]), nm(p[1]))).collect();
                Ok(Box::new(TabulatedInterface::new(&pts)?))
            }
            _ => Err(Error::Inconsistent(
                "interface: give exactly one of [interface.constant_rate] and [interface.tabulated]".into(),
            )),
        }
    }

    /// Time step \[s\].
    pub fn dt(&self) -> f64 {
        ns(self.integrator.dt_ns)
    }

    /// End time \[s\], when given.
    pub fn end_time(&self) -> Option<f64> {
        self.run.end_time_us.map(us)
    }

    /// Radii of the spheres to create \[m\], in order (recipe or explicit list).
    pub fn radii(&self) -> Vec<f64> {
        match &self.particles.random {
            Some(r) => vec![nm(r.radius_nm); r.count],
            None => self.particles.sphere.iter().map(|s| s.radius()).collect(),
        }
    }

    /// Reference diameter d for h/d \[m\]: twice the mean radius.
    pub fn diameter(&self) -> f64 {
        let r = self.radii();
        if r.is_empty() {
            f64::NAN
        } else {
            2.0 * r.iter().sum::<f64>() / r.len() as f64
        }
    }
}
