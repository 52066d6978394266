//! Checks of `[box]`-dependent `[particles]`: the recipe or the explicit list, against the box and the film.

use super::limits::*;
use super::{Ck, Issue, Spheres};
use crate::fsutil::fmt_f64;
use crate::scene::schema::*;
use crate::scene::SceneFile;

impl SceneFile {
    pub(super) fn check_particles(&self, c: &mut Ck, box_ok: bool) -> Option<Spheres> {
        let p = &self.particles;
        match (&p.random, p.sphere.is_empty()) {
            (Some(_), false) => {
                c.err("particles", "particles: give either [particles.random] or [[particles.sphere]], not both");
                None
            }
            (None, true) => {
                c.err(
                    "particles",
                    "particles: give [particles.random] (a recipe) or at least one [[particles.sphere]]",
                );
                None
            }
            (Some(r), true) => self.check_random(c, r, box_ok),
            (None, false) => {
                if let Some(x) = p.coverage {
                    c.err(
                        "particles.coverage",
                        format!(
                            "invalid parameter `particles.coverage` = {}: a coverage sets the count of \
                             [particles.random]; an explicit [[particles.sphere]] list has its own count (drop \
                             `particles.coverage`)",
                            fmt_f64(x)
                        ),
                    );
                }
                self.check_explicit(c, box_ok)
            }
        }
    }

    /// `particles.coverage` (when given): its range, the count it gives in
    /// this box, and that `particles.random.count` is that count. Returns
    /// false when it gives no usable count (the count's own errors are then
    /// not repeated).
    fn check_coverage(&self, c: &mut Ck, r: &RandomParticles, box_ok: bool, r_ok: bool) -> bool {
        let Some(x) = self.particles.coverage else {
            return true;
        };
        if !c.open_closed("particles.coverage", x, 0.0, MAX_COVERAGE, "in (0, 1000] and finite") {
            return false;
        }
        c.usual(
            "particles.coverage",
            x,
            0.1,
            4.0,
            "0.1 to 4",
            "the paper's films have coverage 1 and 2 (one and two close-packed layers' worth of spheres)",
        );
        if !(box_ok && r_ok) {
            return false;
        }
        let (lx, ly) = (self.domain.lx_nm, self.domain.ly_nm);
        let real = spheres_for_coverage(x, lx, ly, r.radius_nm);
        match count_for_coverage(x, lx, ly, r.radius_nm) {
            Some(n) if (1..=MAX_PARTICLES).contains(&n) => {
                if r.count != n {
                    c.err(
                        "particles.random.count",
                        format!(
                            "invalid parameter `particles.random.count` = {}: `particles.coverage` = {} gives {n} \
                             spheres in this box; the count follows the coverage (SceneFile::apply_coverage, done \
                             whenever a scene is read): set one of them, not both",
                            r.count,
                            fmt_f64(x)
                        ),
                    );
                }
                true
            }
            _ => {
                c.err(
                    "particles.coverage",
                    format!(
                        "invalid parameter `particles.coverage` = {}: gives {} spheres in this {} x {} nm box \
                         (radius {} nm), must give 1 to {MAX_PARTICLES}",
                        fmt_f64(x),
                        fmt_f64(real.floor()),
                        fmt_f64(lx),
                        fmt_f64(ly),
                        fmt_f64(r.radius_nm)
                    ),
                );
                false
            }
        }
    }

    fn check_random(&self, c: &mut Ck, r: &RandomParticles, box_ok: bool) -> Option<Spheres> {
        let count_ok = r.count >= 1 && r.count <= MAX_PARTICLES;
        let r_ok = r.radius_nm.is_finite() && (RADIUS_NM.0..=RADIUS_NM.1).contains(&r.radius_nm);
        let coverage_ok = self.check_coverage(c, r, box_ok, r_ok);
        if !coverage_ok {
            // the coverage's error says it; the count it left is not the user's
        } else if r.count == 0 {
            c.range("particles.random.count", 0.0, false, ">= 1");
        } else if r.count > MAX_PARTICLES {
            c.range("particles.random.count", r.count as f64, false, "in 1..=10000000 (what one machine can run)");
        }
        let count_ok = count_ok && coverage_ok;
        let r_ok = c.closed(
            "particles.random.radius_nm",
            r.radius_nm,
            RADIUS_NM.0,
            RADIUS_NM.1,
            "in [0.5, 1e5] nm (atomic size to 100 um) and finite",
        );
        if r_ok {
            c.usual(
                "particles.random.radius_nm",
                r.radius_nm,
                5.0,
                5000.0,
                "5 nm to 5 um",
                "the force laws were validated for nanoparticles (the paper: 25 nm)",
            );
        }
        let cl = r.clearance_nm;
        let cl_ok = if !(cl.is_finite() && cl >= 0.0) {
            c.range("particles.random.clearance_nm", cl, false, ">= 0 and finite")
        } else if r_ok && cl > 10.0 * r.radius_nm {
            c.push(Issue::out_of_range("particles.random.clearance_nm", cl, "<= 10 * radius_nm"));
            false
        } else {
            true
        };
        let f = r.film_thickness_nm;
        if r_ok && cl_ok {
            let min = 2.0 * (r.radius_nm + r.clearance_nm);
            if !(f.is_finite() && f >= min) {
                c.err(
                    "particles.random.film_thickness_nm",
                    format!(
                        "invalid parameter `particles.random.film_thickness_nm` = {}: must be >= 2 * radius_nm \
                         (+ 2 * clearance_nm) = {} nm and finite (the slab must hold one sphere)",
                        fmt_f64(f),
                        fmt_f64(min)
                    ),
                );
            } else if f > MAX_FILM_NM {
                c.push(Issue::out_of_range("particles.random.film_thickness_nm", f, "<= 1e6 nm (1 mm: a thin film)"));
            }
        } else if !f.is_finite() {
            c.push(Issue::out_of_range("particles.random.film_thickness_nm", f, "finite"));
        }
        if r.sweeps > MAX_SWEEPS {
            c.range("particles.random.sweeps", r.sweeps as f64, false, "in 0..=100000");
        } else if count_ok && (r.count as f64) * (r.sweeps as f64) > 5e9 {
            c.warn(
                "particles.random.sweeps",
                format!(
                    "`particles.random.sweeps` = {} for {} spheres: {:.1e} Monte Carlo moves, the placement alone \
                     takes 20 min or more (0.3–2.6 µs per move)",
                    r.sweeps,
                    r.count,
                    r.count as f64 * r.sweeps as f64
                ),
            );
        }
        if r.species > MAX_SPECIES {
            c.range("particles.random.species", r.species as f64, false, "in 0..=104 (named in the XYZ file)");
        }
        if !(count_ok && r_ok && cl_ok && f.is_finite() && f >= 2.0 * r.radius_nm) {
            return None;
        }
        let (rad, n) = (r.radius_nm, r.count as f64);
        if box_ok {
            let (lx, ly) = (self.domain.lx_nm, self.domain.ly_nm);
            // The placement's rule (FilmPacking): two sphere diameters plus clearance across.
            let need = 2.0 * (2.0 * rad + r.clearance_nm);
            if lx.min(ly) < need * (1.0 + 1e-9) {
                let (field, v) = if lx <= ly { ("box.lx_nm", lx) } else { ("box.ly_nm", ly) };
                c.err(
                    field,
                    format!(
                        "invalid parameter `{field}` = {}: must be >= 2 * (2 * particles.random.radius_nm + \
                         clearance_nm) = {} nm (the random placement needs two spheres across the box)",
                        fmt_f64(v),
                        fmt_f64(need)
                    ),
                );
            } else {
                let area = lx * ly;
                let phi = n * 4.0 / 3.0 * std::f64::consts::PI * rad.powi(3) / (area * f);
                let close_packing = std::f64::consts::PI / 18f64.sqrt();
                if phi > close_packing {
                    c.err(
                        "particles.random.count",
                        format!(
                            "invalid parameter `particles.random.count` = {}: the volume fraction in the initial film \
                             would be {phi:.3}, beyond close packing ({close_packing:.4}); at most {} spheres fit",
                            r.count,
                            (close_packing / phi * n).floor()
                        ),
                    );
                } else if phi > 0.45 {
                    c.warn(
                        "particles.random.count",
                        format!(
                            "`particles.random.count` = {}: volume fraction {phi:.3} in the initial film (the paper's \
                             bilayer: 0.40); the placement may not reach it",
                            r.count
                        ),
                    );
                }
                let coverage = n * 2.0 * 3f64.sqrt() * rad * rad / area;
                coverage_warning(c, "particles.random.count", coverage);
            }
        }
        Some(Spheres { r_min: rad, diameter: 2.0 * rad })
    }

    fn check_explicit(&self, c: &mut Ck, box_ok: bool) -> Option<Spheres> {
        let s = &self.particles.sphere;
        if s.len() > MAX_PARTICLES {
            c.err(
                "particles.sphere",
                format!("invalid parameter `particles.sphere`: {} spheres, at most {MAX_PARTICLES}", s.len()),
            );
            return None;
        }
        let h0 = self.initial_height();
        let (lx, ly) = (self.domain.lx_nm, self.domain.ly_nm);
        let mut ok = true;
        let (mut r_min, mut r_max, mut r_sum) = (f64::INFINITY, 0.0f64, 0.0);
        let (mut outside, mut protruding) = (0usize, 0usize);
        let mut above = Vec::new();
        for (k, e) in s.iter().enumerate() {
            let f = |name: &str| format!("particles.sphere[{k}].{name}");
            let r = e.radius_nm;
            let r_ok = r.is_finite() && (RADIUS_NM.0..=RADIUS_NM.1).contains(&r);
            if r_ok {
                r_min = r_min.min(r);
                r_max = r_max.max(r);
                r_sum += r;
            } else {
                c.push(Issue::out_of_range(f("radius_nm"), r, "in [0.5, 1e5] nm (atomic size to 100 um) and finite"));
                ok = false;
            }
            for (name, v, l) in [("x_nm", e.x_nm, lx), ("y_nm", e.y_nm, ly)] {
                if !v.is_finite() {
                    c.push(Issue::out_of_range(f(name), v, "finite"));
                    ok = false;
                } else if box_ok && v.abs() > 1e3 * l {
                    c.push(Issue::out_of_range(
                        f(name),
                        v,
                        "within 1000 box lengths of the box (it is wrapped into the box; farther out, precision is lost)",
                    ));
                    ok = false;
                } else if box_ok && !(0.0..l).contains(&v) {
                    outside += 1;
                }
            }
            let z = e.z_nm;
            if !z.is_finite() {
                c.push(Issue::out_of_range(f("z_nm"), z, "finite"));
                ok = false;
            } else if !r_ok {
                // The rules below need the radius.
            } else if z < r * (1.0 - 1e-12) {
                c.err(
                    f("z_nm"),
                    format!(
                        "invalid parameter `{}` = {}: must be >= radius_nm = {} (above the substrate): the sphere \
                         would overlap the substrate by {} nm",
                        f("z_nm"),
                        fmt_f64(z),
                        fmt_f64(r),
                        fmt_f64(r - z)
                    ),
                );
                ok = false;
            } else if h0.is_finite() && z - r >= h0 * 1e9 {
                // above the film top: allowed only resting on another sphere (checked below)
                above.push(k);
            } else if h0.is_finite() && z + r > h0 * 1e9 {
                protruding += 1;
            }
            if e.species > MAX_SPECIES {
                c.push(Issue::out_of_range(f("species"), e.species as f64, "in 0..=104 (named in the XYZ file)"));
                ok = false;
            }
        }
        // A sphere entirely above the film top must rest on another one (a
        // frame of a drying run: the upper layer), else nothing brings it down.
        for &k in &above {
            let e = &s[k];
            if !box_ok || !supported(s, k, lx, ly) {
                c.err(
                    format!("particles.sphere[{k}].z_nm"),
                    format!(
                        "invalid parameter `particles.sphere[{k}].z_nm` = {}: the sphere (radius {} nm) starts \
                         entirely above the film top h(0) = {} nm and touches no other sphere (within {SUPPORT_GAP_NM} \
                         nm); it must be below z = h(0) + radius_nm or rest on a sphere (nothing brings it down: the \
                         model has no gravity)",
                        fmt_f64(e.z_nm),
                        fmt_f64(e.radius_nm),
                        fmt_f64(h0 * 1e9)
                    ),
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        if box_ok && 2.0 * r_max >= lx.min(ly) {
            let k = s.iter().position(|e| e.radius_nm == r_max).unwrap_or(0);
            c.err(
                format!("particles.sphere[{k}].radius_nm"),
                format!(
                    "invalid parameter `particles.sphere[{k}].radius_nm` = {}: the sphere's diameter must be smaller \
                     than the box ({} x {} nm): it would overlap its own periodic image",
                    fmt_f64(r_max),
                    fmt_f64(lx),
                    fmt_f64(ly)
                ),
            );
            return None;
        }
        if outside > 0 {
            c.warn(
                "particles.sphere",
                format!("{outside} sphere coordinates lie outside the box [0, lx) x [0, ly): they are wrapped into it"),
            );
        }
        if protruding > 0 {
            c.warn(
                "particles.sphere",
                format!(
                    "{protruding} spheres protrude from the film at the start (z + radius > h(0) = {} nm): the \
                     capillary forces act from step 0",
                    fmt_f64(h0 * 1e9)
                ),
            );
        }
        if box_ok {
            let coverage = r_sum_sq(s) * 2.0 * 3f64.sqrt() / (lx * ly);
            coverage_warning(c, "particles.sphere", coverage);
        }
        let n = s.len();
        Some(Spheres { r_min, diameter: 2.0 * r_sum / n as f64 })
    }
}

/// The largest surface gap \[nm\] at which a sphere above the film top
/// counts as resting on another sphere.
const SUPPORT_GAP_NM: f64 = 1.0;

/// Whether sphere `k` touches another sphere below its centre (surface gap
/// ≤ [`SUPPORT_GAP_NM`], minimum image in x and y over the box `lx` × `ly` nm).
fn supported(s: &[ExplicitSphere], k: usize, lx: f64, ly: f64) -> bool {
    let a = &s[k];
    s.iter().enumerate().any(|(j, b)| {
        let dx = (b.x_nm - a.x_nm) - lx * ((b.x_nm - a.x_nm) / lx).round();
        let dy = (b.y_nm - a.y_nm) - ly * ((b.y_nm - a.y_nm) / ly).round();
        let dz = b.z_nm - a.z_nm;
        let reach = a.radius_nm + b.radius_nm + SUPPORT_GAP_NM;
        j != k && dz < 0.0 && dx * dx + dy * dy + dz * dz <= reach * reach
    })
}

fn r_sum_sq(s: &[ExplicitSphere]) -> f64 {
    s.iter().map(|e| e.radius_nm * e.radius_nm).sum()
}

fn coverage_warning(c: &mut Ck, field: &str, coverage: f64) {
    if coverage < 0.05 {
        c.warn(
            field,
            format!(
                "coverage ratio {} (spheres' hexagonal area / box area; the paper: 1 and 2): so dilute that the \
                 spheres rarely meet and no layer forms",
                fmt_f64((coverage * 1e4).round() / 1e4)
            ),
        );
    } else if coverage > 6.0 {
        c.warn(
            field,
            format!(
                "coverage ratio {} (the paper: 1 and 2): more than six layers' worth of spheres",
                fmt_f64((coverage * 100.0).round() / 100.0)
            ),
        );
    }
}
