//! The dry-sphere laws inside the full engine, with the laws a scene file
//! maps (`dryfilm::scenes::laws`, `dryfilm::scenes::langevin` of the paper
//! presets, `[forces.dry]` on), against closed forms written here:
//!
//! * a dry free sphere thermalises at ⟨v_x²⟩ = kT/m (explicit Euler: its
//!   exact discrete value (kT/m)/(1 − ξdt/2m)) and diffuses with
//!   D = kT/ξ_air, ξ_air = 6πμr/C_c (Cunningham, Allen & Raabe), while a wet
//!   sphere in the same run keeps the water's ξ = 6πμr: the noise matches the
//!   air drag (fluctuation–dissipation), tolerances from the sample size;
//! * no double layer for a pair with a dry member or a dry sphere on the
//!   substrate, and the dry Hamaker constant for them (the engine's
//!   vectorised radial path and its wall pass), at every wet/dry
//!   combination, and the consequence in dynamics: two dry spheres 2 nm
//!   apart come into contact where wet ones are pushed apart;
//! * a touching pair that emerges from the receding film forms a pendular
//!   bridge of the Kelvin volume V = 4πR* r_K² cos²θ, a slowly ramped pull
//!   separates it at the closed-form pull-off force 4πγR* cos θ + A R*/(6D₀²),
//!   the force across the stretched bridge is Rabinovich's, and the bridge
//!   breaks at S_c = (1 + θ/2) V^{1/3}.

use dryfilm::io::{CheckpointFile, SceneFile};
use dryfilm::prelude::*;
use dryfilm::scenes;
use std::f64::consts::PI;

const R: f64 = 25e-9;
const KB: f64 = 1.380_649e-23;
const T: f64 = 293.15;
const GAMMA: f64 = 72.75e-3;
const THETA: f64 = PI / 3.0;
const A_DRY: f64 = 6.5e-20;
const D0: f64 = 0.165e-9;

fn mass(r: f64) -> f64 {
    2200.0 * 4.0 / 3.0 * PI * r * r * r
}

/// Air drag with the Cunningham correction of Allen & Raabe (1985):
/// 6πμr / (1 + Kn (1.142 + 0.558 e^{−0.999/Kn})), μ = 1.81e-5 Pa s, λ = 68 nm.
fn xi_air(r: f64) -> f64 {
    let kn = 68e-9 / r;
    6.0 * PI * 1.81e-5 * r / (1.0 + kn * (1.142 + 0.558 * (-0.999 / kn).exp()))
}

fn xi_water(r: f64) -> f64 {
    6.0 * PI * 1.0e-3 * r
}

/// The paper's bilayer scene (dry laws on), its laws and thermostat.
fn paper() -> SceneFile {
    SceneFile::paper_bilayer()
}

struct Moments {
    v2: f64,
    v2_samples: usize,
    msd: f64,
    msd_samples: usize,
}

/// Runs `n_dry` spheres above the interface and `n_wet` below it, free (no
/// force law), with `integrator` at `dt`; equilibrates for 5 τ_air, then
/// samples v_x² (per component) at 5, 7 and 9 τ_air and the displacement
/// over the window 5 τ_air … 10 τ_air. Returns (dry, wet) moments.
fn free_spheres<I: dryfilm::integrate::SphereIntegrator>(
    integrator: I,
    dt: f64,
    n_dry: usize,
    n_wet: usize,
) -> (Moments, Moments) {
    let h = 1e-6;
    let side = 60e-6;
    let domain = Domain::film(side, side).unwrap();
    let mut p = Particles::new();
    let n = n_dry + n_wet;
    let per_row = (side / 1e-6) as usize;
    for k in 0..n {
        let (x, y) = ((k % per_row) as f64 * 1e-6 + 0.5e-6, (k / per_row) as f64 * 1e-6 + 0.5e-6);
        let z = if k < n_dry { 1.5e-6 } else { 0.5e-6 };
        p.push_sphere(Vec3::new(x, y, z), R, &Material::silica(), 0).unwrap();
    }
    let mut sim = Scene::new(p, domain)
        .interface(ConstantEvaporation::new(h, 0.0).unwrap())
        .integrator(integrator)
        .dt(dt)
        .seed(12)
        .start_checks(false)
        .build()
        .unwrap();
    let tau = mass(R) / xi_air(R);
    let steps = |t: f64| (t / dt).round() as u64;
    let by_id = |p: &Particles| -> (Vec<Vec3>, Vec<Vec3>) {
        let mut x = vec![Vec3::ZERO; n];
        let mut v = vec![Vec3::ZERO; n];
        for k in 0..p.len() {
            x[p.ids()[k] as usize] = p.pos()[k];
            v[p.ids()[k] as usize] = p.vel()[k];
        }
        (x, v)
    };
    let mut dry = Moments { v2: 0.0, v2_samples: 0, msd: 0.0, msd_samples: 0 };
    let mut wet = Moments { v2: 0.0, v2_samples: 0, msd: 0.0, msd_samples: 0 };
    sim.run_steps(steps(5.0 * tau)).unwrap();
    let (x0, _) = by_id(sim.particles());
    for k in 0..3 {
        if k > 0 {
            sim.run_steps(steps(2.0 * tau)).unwrap();
        }
        let (_, v) = by_id(sim.particles());
        for (i, v) in v.iter().enumerate() {
            let m = if i < n_dry { &mut dry } else { &mut wet };
            m.v2 += v.x * v.x + v.y * v.y + v.z * v.z;
            m.v2_samples += 3;
        }
    }
    sim.run_steps(steps(10.0 * tau) - steps(9.0 * tau)).unwrap();
    let (x1, _) = by_id(sim.particles());
    for i in 0..n {
        let d = sim.domain().min_image(x1[i] - x0[i]);
        let m = if i < n_dry { &mut dry } else { &mut wet };
        m.msd += d.x * d.x + d.y * d.y + d.z * d.z;
        m.msd_samples += 3;
        // every sphere stayed in its medium
        assert_eq!(x1[i].z - R >= h, i < n_dry, "sphere {i} changed medium");
    }
    for m in [&mut dry, &mut wet] {
        m.v2 /= m.v2_samples as f64;
        m.msd /= m.msd_samples as f64;
    }
    (dry, wet)
}

/// Mean square displacement per component of a stationary Ornstein–Uhlenbeck
/// particle over a lag t: 2D [t − τ(1 − e^{−t/τ})].
fn ou_msd(d: f64, tau: f64, t: f64) -> f64 {
    2.0 * d * (t - tau * (1.0 - (-t / tau).exp()))
}

#[test]
fn dry_free_spheres_thermalise_and_diffuse_with_the_air_drag() {
    let scene = paper();
    let langevin = scenes::langevin(&scene).unwrap();
    assert!(langevin.dry_medium.is_some());
    let (n_dry, n_wet) = (2000, 600);
    let (m, kt) = (mass(R), KB * T);
    let tau_air = m / xi_air(R);
    let (d_air, d_water) = (kt / xi_air(R), kt / xi_water(R));
    // dt = τ_air/1740: the discretisation error of the dry spheres' moments is
    // far below the statistical one; the wet ones (τ = 0.31 ns) see ξdt/m = 0.16
    let dt = ns(0.05);
    let window = 10.0 * tau_air - 5.0 * tau_air;
    for (name, (dry, wet), v2_factor_wet, v2_factor_dry) in [
        (
            "BAOAB",
            free_spheres(Baoab::new(langevin), dt, n_dry, n_wet),
            // BAOAB samples the Maxwell distribution exactly for a free particle
            1.0,
            1.0,
        ),
        (
            "explicit Euler (the paper's)",
            free_spheres(ExplicitEuler::new(langevin), dt, n_dry, n_wet),
            // ⟨v_x²⟩ = (kT/m)/(1 − ξdt/2m) exactly for the discrete scheme
            1.0 / (1.0 - xi_water(R) * dt / (2.0 * m)),
            1.0 / (1.0 - xi_air(R) * dt / (2.0 * m)),
        ),
    ] {
        // v²: 3 samples 2τ_air apart per component (v² correlation e^{−4} between
        // them); a Gaussian's v_x² has variance 2σ⁴: relative sd √(2/K)
        let tol_v2 = |k: usize| 4.0 * (2.0 / k as f64).sqrt();
        let want = v2_factor_dry * kt / m;
        println!(
            "{name}: dry <v_x^2> m/kT = {:.4} (want {:.4} +- {:.4}), wet {:.4} (want {:.4})",
            dry.v2 * m / kt,
            want * m / kt,
            tol_v2(dry.v2_samples) * want * m / kt,
            wet.v2 * m / kt,
            v2_factor_wet
        );
        assert!((dry.v2 / want - 1.0).abs() < tol_v2(dry.v2_samples), "{name}: dry <v^2>");
        let want_wet = v2_factor_wet * kt / m;
        assert!((wet.v2 / want_wet - 1.0).abs() < tol_v2(wet.v2_samples / 3 * 3), "{name}: wet <v^2>");
        // diffusion over 5 τ_air: one displacement per component and sphere,
        // each Gaussian with the OU variance: relative sd √(2/K)
        let msd_dry = ou_msd(d_air, tau_air, window);
        let tol = 4.0 * (2.0 / dry.msd_samples as f64).sqrt();
        println!(
            "{name}: dry MSD/(2 D_air t) = {:.4}, D_measured/D_air = {:.4} +- {:.4} (D_air = {d_air:.4e} m^2/s, \
             D_water = {d_water:.4e})",
            dry.msd / (2.0 * d_air * window),
            dry.msd / msd_dry,
            tol
        );
        assert!((dry.msd / msd_dry - 1.0).abs() < tol, "{name}: dry spheres diffuse with kT/xi_air");
        // the wet ones with kT/ξ_water (τ_w ≪ the window: plain 2Dt)
        let msd_wet = ou_msd(d_water, m / xi_water(R), window);
        let tol = 4.0 * (2.0 / wet.msd_samples as f64).sqrt();
        println!("{name}: wet D_measured/D_water = {:.4} +- {tol:.4}", wet.msd / msd_wet);
        assert!((wet.msd / msd_wet - 1.0).abs() < tol, "{name}: wet spheres keep the water's drag");
    }
}

/// The double layer and van der Waals closed forms (paper parameters: 1 mM
/// 1:1, ε_r = 80.2, ζ = −50 mV, A = 0.8e-20 J at H_min = 0.4 nm wet, 6.5e-20 J
/// at D₀ = 0.165 nm dry), written from the formulas: the force on the
/// second sphere along the line of centres, positive = repulsive.
fn dlvo_closed_form(r_eff: f64, gap: f64, any_dry: bool) -> f64 {
    let e = 1.602_176_634e-19;
    let n = 1e-3 * 1e3 * 6.022_140_76e23;
    let kt = KB * T;
    let kappa = (2.0 * n * e * e / (8.854_187_812_8e-12 * 80.2 * kt)).sqrt();
    let th = (e * -0.05 / (4.0 * kt)).tanh();
    let dl = if any_dry || gap > 1e3f64.ln() / kappa {
        0.0
    } else {
        128.0 * PI * r_eff * n * kt * th * th * (-kappa * gap.max(0.0)).exp() / kappa
    };
    let (a, clamp) = if any_dry { (A_DRY, D0) } else { (0.8e-20, 0.4e-9) };
    let vdw = if gap > clamp / 1e-3f64.sqrt() { 0.0 } else { -a * r_eff / (6.0 * gap.max(clamp).powi(2)) };
    dl + vdw
}

#[test]
fn double_layer_off_and_dry_van_der_waals_for_dry_pairs_in_the_engine() {
    let scene = paper();
    let laws = scenes::laws(&scene).unwrap();
    let h = 80e-9;
    // pairs far apart from each other (10 µm box), each at its own gap:
    // (lower z, upper z or None for side by side, gap, lower dry, upper dry)
    struct Case {
        zi: f64,
        vertical: bool,
        gap: f64,
    }
    let cases = [
        // both wet: bottoms at 35 nm < h
        Case { zi: 60e-9, vertical: false, gap: 3e-9 },
        // both dry: bottoms at 175 nm ≥ h
        Case { zi: 200e-9, vertical: false, gap: 3e-9 },
        // stacked: lower wet (bottom 35 nm), upper dry (bottom 35 + 50 + 3 = 88 nm)
        Case { zi: 60e-9, vertical: true, gap: 3e-9 },
        // stacked, both wet: bottoms 25 and 25 + 50 + 1 = 76 nm < h (the upper
        // one beyond the substrate's double layer, 66.6 nm)
        Case { zi: 50e-9, vertical: true, gap: 1e-9 },
        // both dry at 1 nm, 4.5 nm (inside the dry cutoff 5.2 nm), 8 nm (outside)
        Case { zi: 200e-9, vertical: false, gap: 1e-9 },
        Case { zi: 200e-9, vertical: false, gap: 4.5e-9 },
        Case { zi: 200e-9, vertical: false, gap: 8e-9 },
    ];
    let domain = Domain::film(10e-6, 10e-6).unwrap();
    let mut p = Particles::new();
    for (k, c) in cases.iter().enumerate() {
        let x = 1e-6 + k as f64 * 1.2e-6;
        let lower = Vec3::new(x, 1e-6, c.zi);
        let upper = if c.vertical {
            lower + Vec3::new(0.0, 0.0, 2.0 * R + c.gap)
        } else {
            lower + Vec3::new(2.0 * R + c.gap, 0.0, 0.0)
        };
        p.push_sphere(lower, R, &Material::silica(), 0).unwrap();
        p.push_sphere(upper, R, &Material::silica(), 0).unwrap();
    }
    // spheres over the substrate (x = 9 µm, y spaced 1 µm), at gaps 1, 4 nm
    // below h (wet) and at 4 nm above the substrate with h = 2 nm below: see the
    // second simulation
    let sim = Scene::new(p, domain)
        .pair(laws.pair)
        .radial(laws.radial.clone())
        .wall(laws.wall.clone())
        .interface(ConstantEvaporation::new(h, 0.0).unwrap())
        .integrator(Baoab::new(scenes::langevin(&scene).unwrap()))
        .start_checks(false)
        .build()
        .unwrap();
    let p = sim.particles();
    let f = sim.forces();
    let mut seen = 0;
    for k in 0..cases.len() {
        let (i, j) = ((2 * k) as u32, (2 * k + 1) as u32);
        let si = p.ids().iter().position(|&id| id == i).unwrap();
        let sj = p.ids().iter().position(|&id| id == j).unwrap();
        let n = (p.pos()[sj] - p.pos()[si]).normalize();
        let gap = (p.pos()[sj] - p.pos()[si]).length() - 2.0 * R;
        let dry_i = p.pos()[si].z - R >= h;
        let dry_j = p.pos()[sj].z - R >= h;
        assert_eq!(sim.tags()[si].is_dry(), dry_i);
        assert_eq!(sim.tags()[sj].is_dry(), dry_j);
        // the force on j along n (j is beyond the reach of every wall law)
        let along = f[sj].dot(n);
        let want = dlvo_closed_form(0.5 * R, gap, dry_i || dry_j);
        println!("gap {:.2} nm, dry ({dry_i}, {dry_j}): engine {along:.5e} N, closed form {want:.5e} N", gap * 1e9);
        assert!((along - want).abs() <= 1e-9 * want.abs() + 1e-22, "case {k}: {along} vs {want}");
        seen |= 1 << (usize::from(dry_i) + 2 * usize::from(dry_j));
    }
    assert_eq!(seen, 0b1101, "wet-wet, dry-dry and wet-dry (lower wet) cases");

    // the substrate: wet at h = 100 nm, dry at h = 2 nm, sphere gaps 1 and 4 nm
    for (h, dry) in [(100e-9, false), (2e-9, true)] {
        let mut p = Particles::new();
        for (k, gap) in [1e-9, 4e-9].iter().enumerate() {
            p.push_sphere(Vec3::new(1e-6 + k as f64 * 1e-6, 1e-6, R + gap), R, &Material::silica(), 0).unwrap();
        }
        let sim = Scene::new(p, Domain::film(4e-6, 4e-6).unwrap())
            .pair(laws.pair)
            .radial(laws.radial.clone())
            .wall(laws.wall.clone())
            .interface(ConstantEvaporation::new(h, 0.0).unwrap())
            .integrator(Baoab::new(scenes::langevin(&scene).unwrap()))
            .start_checks(false)
            .build()
            .unwrap();
        for k in 0..2 {
            let gap = sim.particles().pos()[k].z - R;
            let want = dlvo_closed_form(R, gap, dry && gap >= h);
            let fz = sim.forces()[k].z;
            println!(
                "substrate gap {:.1} nm, h {:.0} nm: engine {fz:.5e} N, closed form {want:.5e} N",
                gap * 1e9,
                h * 1e9
            );
            assert!((fz - want).abs() <= 1e-9 * want.abs() + 1e-22, "{fz} vs {want}");
        }
    }

    // dynamics: two spheres 2 nm apart, no noise, 20 ns. Wet (or with the dry
    // laws off) the double layer pushes them apart (net 0.016 nN of
    // repulsion); dry the air's van der Waals pulls them into contact and a
    // bridge forms on contact.
    let run = |dry_laws: bool, z: f64| -> (f64, bool) {
        let mut s = paper();
        s.forces.dry.enabled = dry_laws;
        let laws = scenes::laws(&s).unwrap();
        let mut p = Particles::new();
        p.push_sphere(Vec3::new(1e-6, 1e-6, z), R, &Material::silica(), 0).unwrap();
        p.push_sphere(Vec3::new(1e-6 + 2.0 * R + 2e-9, 1e-6, z), R, &Material::silica(), 0).unwrap();
        let mut sim = Scene::new(p, Domain::film(4e-6, 4e-6).unwrap())
            .pair(laws.pair)
            .radial(laws.radial)
            .wall(laws.wall)
            .interface(ConstantEvaporation::new(h, 0.0).unwrap())
            .integrator(Baoab::new(scenes::langevin(&s).unwrap().without_noise()))
            .start_checks(false)
            .build()
            .unwrap();
        sim.run_steps(2000).unwrap();
        let p = sim.particles();
        let gap = (p.pos()[1] - p.pos()[0]).length() - 2.0 * R;
        (gap, sim.pair_history(0, 1).is_some_and(|h| h.1.exists()))
    };
    let (gap_dry, bridge) = run(true, 200e-9);
    let (gap_off, bridge_off) = run(false, 200e-9);
    let (gap_wet, _) = run(true, 60e-9);
    println!(
        "after 20 ns: dry {:.3} nm (bridge {bridge}), dry laws off {:.3} nm, wet {:.3} nm",
        gap_dry * 1e9,
        gap_off * 1e9,
        gap_wet * 1e9
    );
    assert!(gap_dry <= 0.0 && bridge, "dry spheres come into contact and bridge");
    assert!(gap_off > 2e-9 && !bridge_off && gap_wet > 2e-9, "wet (or dry laws off): pushed apart");
}

type PullSim = Simulation<Forces<scenes::FilmPair, scenes::FilmRadial, scenes::FilmWall, Pull, ()>, Baoab>;

/// Pulls species 0 along −x and species 1 along +x with F(t) = rate·(t − t0)
/// for t > t0.
struct Pull {
    t0: f64,
    rate: f64,
}

impl Pull {
    fn at(&self, t: f64) -> f64 {
        self.rate * (t - self.t0).max(0.0)
    }
}

impl BodyForce for Pull {
    fn eval(&self, _pos: Vec3, b: &Body, env: &Environment) -> BodyOut {
        let f = self.at(env.time);
        let sign = if b.species == 0 { -1.0 } else { 1.0 };
        BodyOut { force: Vec3::new(sign * f, 0.0, 0.0), torque: Vec3::ZERO }
    }
}

/// Kelvin radius of water at 20 °C, RH 50 %: γ V_m / (R_g T ln 2).
fn kelvin_radius() -> f64 {
    GAMMA * (18.015e-3 / 998.2) / (8.314_462_618 * T * 2f64.ln())
}

/// Touching pair, side by side at z = 200 nm (far from the substrate), in a
/// film whose interface falls at 1 m/s from 180 nm: both emerge at
/// t = 5 ns. From t0 = 30 ns a pull ramps at `rate`. Returns
/// (bridge before emergence, volume after, pull at separation, gap at
/// rupture, largest gap with the bridge, force check residual).
fn pull_off(dry_laws: bool, rate: f64) -> (bool, f64, f64, f64, f64, f64) {
    let mut s = paper();
    s.forces.dry.enabled = dry_laws;
    let laws = scenes::laws(&s).unwrap();
    let z = 200e-9;
    let mut p = Particles::new();
    p.push_sphere(Vec3::new(1e-6, 1e-6, z), R, &Material::silica(), 0).unwrap();
    p.push_sphere(Vec3::new(1e-6 + 2.0 * R - 0.01e-9, 1e-6, z), R, &Material::silica(), 1).unwrap();
    let pull = Pull { t0: 30e-9, rate };
    let mut sim: PullSim = Scene::new(p, Domain::film(4e-6, 4e-6).unwrap())
        .pair(laws.pair)
        .radial(laws.radial)
        .wall(laws.wall)
        .body(pull)
        .interface(ConstantEvaporation::new(180e-9, 1.0).unwrap())
        .integrator(Baoab::new(scenes::langevin(&s).unwrap().without_noise()))
        .dt(ns(0.01))
        .start_checks(false)
        .build()
        .unwrap();
    let pull = Pull { t0: 30e-9, rate };
    let gap = |p: &Particles| (p.pos()[1] - p.pos()[0]).length() - 2.0 * R;
    let bridge = |sim: &PullSim| sim.pair_history(0, 1).map_or(0.0, |h| h.1.volume);
    // wet until the bottoms (175 nm) are out at t = 5 ns
    sim.run_steps(450).unwrap();
    let wet_bridge = bridge(&sim) > 0.0;
    sim.run_steps(100).unwrap();
    let volume = bridge(&sim);
    let mut separated_at = f64::NAN;
    let mut rupture_gap = f64::NAN;
    let mut last_bridged_gap = f64::NAN;
    let mut residual: f64 = 0.0;
    let kelvin = 4.0 * PI * 0.5 * R * (2.0 * kelvin_radius() * THETA.cos()).powi(2) / 4.0;
    for _ in 0..2_000_000 {
        sim.step().unwrap();
        let g = gap(sim.particles());
        if separated_at.is_nan() && g > 1e-9 {
            separated_at = pull.at(sim.time());
        }
        let v = bridge(&sim);
        if v > 0.0 {
            last_bridged_gap = g;
            // the force on sphere 1 along +x across the stretched bridge:
            // pull − Rabinovich − dry van der Waals
            if dry_laws && g > 0.5e-9 {
                let b2 = kelvin / (PI * 0.5 * R);
                let f_bridge = 4.0 * PI * GAMMA * 0.5 * R * THETA.cos() * (1.0 - g / (g * g + b2).sqrt());
                let f_vdw = if g > D0 / 1e-3f64.sqrt() { 0.0 } else { A_DRY * 0.5 * R / (6.0 * g * g) };
                let p = sim.particles();
                let k1 = p.ids().iter().position(|&id| id == 1).unwrap();
                let n = (p.pos()[k1] - p.pos()[1 - k1]).normalize();
                let want = pull.at(sim.time()) - f_bridge - f_vdw;
                residual = residual.max((sim.forces()[k1].dot(n) - want).abs() / f_bridge.max(1e-12));
            }
        } else if !separated_at.is_nan() && g > 0.0 {
            rupture_gap = g;
            break;
        }
        if !dry_laws && !separated_at.is_nan() {
            break;
        }
    }
    (wet_bridge, volume, separated_at, rupture_gap, last_bridged_gap, residual)
}

#[test]
fn bridge_forms_on_emergence_pulls_off_at_its_contact_force_and_breaks_at_the_rupture_distance() {
    let re = 0.5 * R;
    let volume = 4.0 * PI * re * (kelvin_radius() * THETA.cos()).powi(2);
    let sc = (1.0 + THETA / 2.0) * volume.cbrt();
    let f_max = 4.0 * PI * GAMMA * re * THETA.cos() + A_DRY * re / (6.0 * D0 * D0);
    // 0.05 nN/ns: 10.7 nN after 214 ns
    let rate = 0.05e-9 / 1e-9;
    let (wet_bridge, v, f_sep, rupture, last, residual) = pull_off(true, rate);
    println!(
        "volume {v:.4e} m^3 (Kelvin {volume:.4e}); pull-off {:.4} nN (closed form {:.4} nN); rupture at \
         {:.4} nm, last bridged gap {:.4} nm (S_c {:.4} nm); force residual {residual:.2e} of the bridge force",
        f_sep * 1e9,
        f_max * 1e9,
        rupture * 1e9,
        last * 1e9,
        sc * 1e9
    );
    assert!(!wet_bridge, "no bridge while the pair is in the liquid");
    assert!((v / volume - 1.0).abs() < 1e-9, "the bridge formed on emergence with the Kelvin volume");
    // quasi-static pull: separation a little after the pull exceeds F_max
    // (the lag of a runaway under a ramp of 0.05 nN/ns is ≈ 1 %)
    assert!(f_sep > f_max && f_sep < 1.02 * f_max, "pull-off {f_sep} vs {f_max}");
    // the bridge holds to S_c and breaks in the step it is passed
    assert!(last <= sc && rupture > sc, "bridged up to S_c ({last}), broken beyond ({rupture}), S_c = {sc}");
    assert!(rupture - last < 0.2 * sc, "the last step before rupture is close to S_c");
    assert!(residual < 1e-6, "the engine's force across the bridge is Rabinovich's + dry vdW + the pull");
    // with the dry laws off the pair separates at the wet van der Waals well
    // (≈ 0.1 nN), two orders of magnitude below
    let (_, v_off, f_off, ..) = pull_off(false, rate);
    println!("dry laws off: bridge volume {v_off}, pull-off {:.4} nN", f_off * 1e9);
    assert!(v_off == 0.0 && f_off < 0.05 * f_max);
}

/// One sphere resting on the substrate while the last of the film
/// evaporates (h: 0.5 nm → 0 at 1 m/s), the paper's laws with the dry ones
/// on, BAOAB without noise. Once h = 0 the film is gone: the sphere must be
/// dry at every step although its adhesion presses it into the substrate
/// (z − r < 0), and it must settle at the Hertz overlap under that adhesion,
/// the substrate bridge's contact force plus the dry van der Waals force at
/// D₀: F = 4πγr cos θ + A r/(6D₀²) = 21.4 nN, δ = (3F/(4E*√r))^{2/3} with
/// 1/E* = 2(1 − ν²)/E (silica on glass = silica) = 0.194 nm. A sphere taken
/// as wet while its bottom dips below the substrate keeps the double layer
/// and loses the bridge there, and flips between the two states with its
/// contact vibration instead.
#[test]
fn a_sphere_pressed_into_the_substrate_is_dry_once_the_film_is_gone() {
    let mut s = paper();
    s.forces.dry.enabled = true;
    let laws = scenes::laws(&s).unwrap();
    let mut p = Particles::new();
    p.push_sphere(Vec3::new(1e-6, 1e-6, R), R, &Material::silica(), 0).unwrap();
    let dt = ns(0.005);
    let mut sim = Scene::new(p, Domain::film(2e-6, 2e-6).unwrap())
        .pair(laws.pair)
        .radial(laws.radial)
        .wall(laws.wall)
        .interface(ConstantEvaporation::new(0.5e-9, 1.0).unwrap())
        .integrator(Baoab::new(scenes::langevin(&s).unwrap().without_noise()))
        .dt(dt)
        .start_checks(false)
        .build()
        .unwrap();
    // the film is gone after 0.5 ns = 100 steps
    sim.run_steps(101).unwrap();
    assert_eq!(sim.interface_state().height, 0.0);
    let mut wet_steps = 0;
    let mut min_bottom = f64::INFINITY;
    for _ in 0..8000 {
        sim.step().unwrap();
        wet_steps += usize::from(sim.stats().dry != 1);
        min_bottom = min_bottom.min(sim.particles().pos()[0].z - R);
    }
    let f = 4.0 * PI * GAMMA * R * THETA.cos() + A_DRY * R / (6.0 * D0 * D0);
    let e_star = 73e9 / (2.0 * (1.0 - 0.17 * 0.17));
    let delta = (3.0 * f / (4.0 * e_star * R.sqrt())).powf(2.0 / 3.0);
    let overlap = R - sim.particles().pos()[0].z;
    println!(
        "steps wet after h = 0: {wet_steps}; lowest bottom {:.4} nm; overlap {:.5} nm (Hertz under {:.3} nN: {:.5} nm)",
        min_bottom * 1e9,
        overlap * 1e9,
        f * 1e9,
        delta * 1e9
    );
    assert!(min_bottom < 0.0, "the adhesion presses the sphere into the substrate");
    assert_eq!(wet_steps, 0, "a sphere on the substrate is dry once the film is gone");
    assert!((overlap / delta - 1.0).abs() < 1e-3, "settled at the Hertz overlap under bridge + dry vdW");
}

/// 100 spheres resting on the substrate, far apart, after the film is gone
/// (the paper's laws with the dry ones on, BAOAB with noise, no rotational
/// drag as in the paper presets). Each sphere has three kinds of mode:
/// * rolling along x and y: no slip at the contact, so neither dashpot acts;
///   the air drag on translation and its noise thermalise it at T. Its
///   kinetic energy ½(m + I/r²)v² = ½kT gives ⟨m v_x²⟩ = kT/(1 + I/(m r²))
///   = kT/1.4 for a uniform sphere (I = 2/5 m r²);
/// * sliding along x and y and the normal vibration: damped by the contact
///   dashpots (η ≈ 2e-9 kg/s) that have no noise partner, with only the air's
///   noise √(2ξ_air kT) to drive them: a damped linear mode driven by noise of
///   strength 2ξkT and damped by ξ + η has T ξ/(ξ + η) ≈ 0.001 T.
///
/// So ⟨m v_x²⟩ = ⟨m v_y²⟩ = kT/1.4 and ⟨m v_z²⟩ ≈ 0: the kinetic temperature
/// of a dry sphere in contact is below the bath's by design (the Voigt
/// dashpots dissipate without a fluctuating partner), not by a mismatch of
/// the air drag and its noise.
#[test]
fn dry_spheres_on_the_substrate_roll_at_the_bath_temperature_and_do_not_vibrate() {
    let s = paper();
    let laws = scenes::laws(&s).unwrap();
    let (n_side, pitch) = (10, 300e-9);
    let mut p = Particles::new();
    for k in 0..n_side * n_side {
        let (x, y) = ((k % n_side) as f64 * pitch + 0.5 * pitch, (k / n_side) as f64 * pitch + 0.5 * pitch);
        p.push_sphere(Vec3::new(x, y, R), R, &Material::silica(), 0).unwrap();
    }
    let side = n_side as f64 * pitch;
    let dt = ns(0.02);
    let mut sim = Scene::new(p, Domain::film(side, side).unwrap())
        .pair(laws.pair)
        .radial(laws.radial)
        .wall(laws.wall)
        .interface(ConstantEvaporation::new(0.5e-9, 1.0).unwrap())
        .integrator(Baoab::new(scenes::langevin(&s).unwrap()))
        .dt(dt)
        .seed(7)
        .start_checks(false)
        .build()
        .unwrap();
    let (m, kt) = (mass(R), KB * T);
    // rolling mode relaxation (m + I/r²)/ξ_air = 122 ns
    let tau = 1.4 * m / xi_air(R);
    let steps = (tau / dt).round() as u64;
    sim.run_steps(3 * steps).unwrap();
    let (mut lateral, mut normal, mut k_lat) = (0.0, 0.0, 0usize);
    for _ in 0..20 {
        sim.run_steps(steps).unwrap();
        assert_eq!(sim.stats().dry, n_side * n_side);
        assert_eq!(sim.stats().wall_contacts, n_side * n_side, "every sphere stays on the substrate");
        for v in sim.particles().vel() {
            lateral += m * (v.x * v.x + v.y * v.y) / kt;
            normal += m * v.z * v.z / kt;
            k_lat += 2;
        }
    }
    let (lateral, normal) = (lateral / k_lat as f64, normal / (k_lat / 2) as f64);
    // samples one rolling relaxation apart (v² correlation e^{−2} = 0.14):
    // relative sd of the mean of K Gaussian v_x² ≈ √(2/K)·√(1 + 2·0.14/(1 − 0.14))
    let tol = 4.0 * (2.0 / k_lat as f64).sqrt() * (1.0f64 + 2.0 * 0.135 / 0.865).sqrt();
    println!(
        "<m v_x^2>/kT = {lateral:.4} (closed form 1/1.4 = {:.4} +- {:.4}), <m v_z^2>/kT = {normal:.5}",
        1.0 / 1.4,
        tol / 1.4
    );
    assert!((lateral * 1.4 - 1.0).abs() < tol, "rolling thermalised at T by the air noise");
    assert!(normal < 0.02, "the normal contact vibration is damped by the dashpot");
}

/// A sphere resting in a hollow of a hexagonal layer on the substrate: 36
/// spheres in 6 rows of 6 (centres 50.5 nm apart, 0.5 nm gaps) fill a
/// periodic 303 nm × 262 nm box, their bottoms 2 nm above the substrate,
/// and a 37th sits in a hollow 0.5 nm from its three neighbours; the
/// paper's laws with `[forces.dry]` on, BAOAB with noise at 0.01 ns. The
/// interface starts 1 nm above the top sphere's bottom and falls at the
/// paper's 10 mm/s for `fall` \[m\]. Returns the top sphere's number of
/// wet/dry changes (from its tag at every step), the sum of
/// [`StepStats::wet_dry_changes`], the number of dry spheres at the end,
/// and whether the top sphere still rests above the layer (its bottom
/// higher than a radius).
fn sphere_on_a_layer_leaving_the_film(rewet_depth: f64, fall: f64) -> (usize, usize, usize, bool) {
    let s = paper();
    let laws = scenes::laws(&s).unwrap();
    let a = 2.0 * R + 0.5e-9;
    let row = 0.5 * 3f64.sqrt() * a;
    let (lx, ly) = (6.0 * a, 6.0 * row);
    let z_low = R + 2e-9;
    let mut p = Particles::new();
    for j in 0..6 {
        for i in 0..6 {
            let x = (i as f64 + 0.5 * (j % 2) as f64 + 0.25) * a;
            p.push_sphere(Vec3::new(x, (j as f64 + 0.5) * row, z_low), R, &Material::silica(), 0).unwrap();
        }
    }
    // the hollow above the triangle of spheres (2, 2), (3, 2) and (2, 3)
    let (x0, y0) = ((2.0 + 0.25) * a, 2.5 * row);
    let z_top = z_low + (a * a - a * a / 3.0).sqrt();
    p.push_sphere(Vec3::new(x0 + 0.5 * a, y0 + row / 3.0, z_top), R, &Material::silica(), 0).unwrap();
    let (dt, rate) = (ns(0.01), 10e-3);
    let mut sim = Scene::new(p, Domain::film(lx, ly).unwrap())
        .pair(laws.pair)
        .radial(laws.radial)
        .wall(laws.wall)
        .body(laws.vertical)
        .force(laws.lateral)
        .interface(ConstantEvaporation::new(z_top - R + 1e-9, rate).unwrap())
        .integrator(Baoab::new(scenes::langevin(&s).unwrap()))
        .dt(dt)
        .seed(3)
        .rewet_depth(rewet_depth)
        .start_checks(false)
        .build()
        .unwrap();
    let top = |sim: &Simulation<_, _>| -> (bool, f64) {
        let k = sim.particles().ids().iter().position(|&i| i == 36).unwrap();
        (sim.tags()[k].is_dry(), sim.particles().pos()[k].z - R)
    };
    let (mut was, mut top_changes, mut counted) = (top(&sim).0, 0, 0);
    assert!(!was, "the top sphere starts in the liquid");
    let steps = (fall / (rate * dt)).round() as u64;
    for _ in 0..steps {
        sim.step().unwrap();
        counted += sim.stats().wet_dry_changes;
        let (now, _) = top(&sim);
        top_changes += usize::from(now != was);
        was = now;
    }
    let on_top = top(&sim).1 > R;
    (top_changes, counted, sim.stats().dry, on_top)
}

/// The interface of a drying film only falls, so a sphere that rests on
/// others and does not fall back into the liquid leaves it once (here the
/// interface falls 5 nm past the top sphere's bottom): one change from wet
/// to dry. With the re-wetting band of 1 nm
/// ([`dryfilm::sim::DEFAULT_REWET_DEPTH`]) that is what the engine does; the
/// lower spheres, pressed onto the substrate under a film 40 nm thick, stay
/// wet. The control without the band (`rewet_depth` 0, the state a function
/// of the position alone) flips the top sphere back and forth as its bottom
/// fluctuates about the interface, and each flip switches its bridges
/// (5.7 nN each) and its van der Waals constant: the failure this band
/// removes.
#[test]
fn a_sphere_resting_on_others_leaves_the_film_once() {
    let (changes, counted, dry, on_top) = sphere_on_a_layer_leaving_the_film(dryfilm::sim::DEFAULT_REWET_DEPTH, 5e-9);
    println!("rewet depth 1 nm: top sphere changed {changes} times; {dry} dry at the end");
    assert!(on_top, "the top sphere stays on the layer");
    assert_eq!(changes, 1, "the top sphere emerges once");
    assert_eq!(counted, 1, "StepStats::wet_dry_changes counts the same change");
    assert_eq!(dry, 1, "only the top sphere is out of the liquid");
    let (changes0, counted0, _, _) = sphere_on_a_layer_leaving_the_film(0.0, 5e-9);
    println!("rewet depth 0: top sphere changed {changes0} times");
    assert_eq!(counted0, changes0, "only the top sphere changes");
    assert!(changes0 > 2, "without the band the state flips with the fluctuations ({changes0} changes)");
}

/// The wet/dry state carries the re-wetting hysteresis, so a checkpoint
/// must carry it too: a free sphere (no force law, water's drag and
/// noise) starts with its bottom at a fixed interface (dry) and diffuses;
/// with a band of 2 nm it stays dry while its bottom is above h − 2 nm. At
/// the checkpoint its bottom is below the interface (dry by hysteresis
/// only): the restored simulation has the same state, and continues bit
/// for bit, where a state taken from the positions would be wet.
#[test]
fn a_checkpoint_carries_the_wet_dry_state() {
    let h = 1e-6;
    let build = || {
        let mut p = Particles::new();
        p.push_sphere(Vec3::new(1e-6, 1e-6, h + R), R, &Material::silica(), 0).unwrap();
        Scene::new(p, Domain::film(2e-6, 2e-6).unwrap())
            .interface(ConstantEvaporation::new(h, 0.0).unwrap())
            .integrator(Baoab::new(Langevin::new(Solvent::water_20c())))
            .dt(ns(0.01))
            .seed(5)
            .rewet_depth(2e-9)
            .start_checks(false)
            .build()
            .unwrap()
    };
    let mut a = build();
    assert!(a.tags()[0].is_dry(), "its bottom at the interface: dry");
    // first step at which the bottom is below the interface but within the band
    let mut k = 0;
    while !(a.particles().pos()[0].z - R < h && a.particles().pos()[0].z - R > h - 2e-9) {
        a.step().unwrap();
        k += 1;
        assert!(k < 100_000, "the sphere never dipped below the interface");
    }
    let bottom = a.particles().pos()[0].z - R;
    println!("step {k}: bottom {:.3} nm below the interface", (h - bottom) * 1e9);
    assert!(a.tags()[0].is_dry(), "dry by hysteresis");
    assert!(!dryfilm::sim::is_dry(bottom, h, true), "the position alone says wet");
    let bytes = a.checkpoint().to_bytes().unwrap();
    let back = dryfilm::core::Checkpoint::from_bytes(&bytes, "mem").unwrap();
    let mut b = build();
    b.restore(&back).unwrap();
    assert!(b.tags()[0].is_dry(), "the restored sphere is dry, as the running one");
    a.run_steps(2000).unwrap();
    b.run_steps(2000).unwrap();
    assert_eq!(a.particles().pos()[0], b.particles().pos()[0]);
    assert_eq!(a.tags()[0], b.tags()[0]);
}
