//! Checks of `[interface]`, `[run]` and `[output]`: the film, the stop rule and what is written.

use super::limits::*;
use super::{Ck, Issue, Spheres};
use crate::fsutil::fmt_f64;
use crate::scene::SceneFile;

impl SceneFile {
    /// Checks the interface law; returns h(0) \[nm\] when valid.
    pub(super) fn check_interface(&self, c: &mut Ck, spheres: Option<Spheres>, dt_ok: bool) -> Option<f64> {
        let i = &self.interface;
        // the largest step moves the interface furthest (the early one when larger)
        let dt_ns = self.max_dt_ns();
        let dt_key = if dt_ns > self.integrator.dt_ns { "integrator.early_dt_ns" } else { "integrator.dt_ns" };
        // Largest interface speed [nm/ns = m/s] and h(0) [nm].
        let (h0, speed) = match (&i.constant_rate, &i.tabulated) {
            (Some(_), Some(_)) => {
                c.err(
                    "interface",
                    "interface: give either [interface.constant_rate] or [interface.tabulated], not both",
                );
                return None;
            }
            (None, None) => {
                c.err(
                    "interface",
                    "interface: give [interface.constant_rate] (h0_nm, rate_mm_per_s) or [interface.tabulated] (points_us_nm)",
                );
                return None;
            }
            (Some(k), None) => {
                let h_ok = c.open_closed(
                    "interface.constant_rate.h0_nm",
                    k.h0_nm,
                    0.0,
                    MAX_FILM_NM,
                    "in (0, 1e6] nm (a thin film, at most 1 mm) and finite",
                );
                let v_ok = c.closed(
                    "interface.constant_rate.rate_mm_per_s",
                    k.rate_mm_per_s,
                    0.0,
                    1e5,
                    "in [0, 1e5] mm/s (at most 100 m/s) and finite",
                );
                if v_ok {
                    c.usual(
                        "interface.constant_rate.rate_mm_per_s",
                        k.rate_mm_per_s,
                        0.0,
                        100.0,
                        "0 to 100 mm/s",
                        "faster than any evaporation (the paper: 10 mm/s, already fast)",
                    );
                }
                if !(h_ok && v_ok) {
                    return None;
                }
                (k.h0_nm, k.rate_mm_per_s * 1e-3)
            }
            (None, Some(t)) => {
                let pts = &t.points_us_nm;
                if pts.is_empty() {
                    c.err(
                        "interface.tabulated.points_us_nm",
                        "invalid parameter `interface.tabulated.points_us_nm`: needs at least one [t_us, h_nm] point",
                    );
                    return None;
                }
                if pts.len() > MAX_TABLE_POINTS {
                    c.err(
                        "interface.tabulated.points_us_nm",
                        format!(
                            "invalid parameter `interface.tabulated.points_us_nm`: {} rows, at most {MAX_TABLE_POINTS}",
                            pts.len()
                        ),
                    );
                    return None;
                }
                let mut ok = true;
                let mut speed = 0.0f64;
                for (k, p) in pts.iter().enumerate() {
                    let field = |part: &str| format!("interface.tabulated.points_us_nm[{k}] ({part})");
                    if !(p[0].is_finite() && p[0].abs() <= 1e12) {
                        c.push(Issue::out_of_range(field("time"), p[0], "finite, |t| <= 1e12 us"));
                        ok = false;
                    } else if k > 0 && p[0] <= pts[k - 1][0] {
                        c.push(Issue::out_of_range(field("time"), p[0], "strictly increasing"));
                        ok = false;
                    }
                    if !(p[1].is_finite() && p[1] >= 0.0 && p[1] <= MAX_FILM_NM) {
                        c.push(Issue::out_of_range(field("height"), p[1], ">= 0 and <= 1e6 nm, finite"));
                        ok = false;
                    }
                    if ok && k > 0 {
                        // nm per us = 1e-3 m/s
                        let v = (p[1] - pts[k - 1][1]).abs() / (p[0] - pts[k - 1][0]) * 1e-3;
                        speed = speed.max(v);
                    }
                }
                if !ok {
                    return None;
                }
                (pts[0][1], speed)
            }
        };
        if let Some(s) = spheres {
            if dt_ok {
                // distance per step [nm] = speed [m/s] * dt [ns]
                let step = speed * dt_ns;
                let lim = INTERFACE_STEP_FRACTION * s.r_min;
                if step > lim {
                    let field = if i.constant_rate.is_some() {
                        "interface.constant_rate.rate_mm_per_s"
                    } else {
                        "interface.tabulated.points_us_nm"
                    };
                    c.err(
                        field,
                        format!(
                            "invalid `{field}` with `{dt_key}` = {}: the interface moves {} nm in one step, \
                             more than 0.1 of the smallest radius ({} nm); the capture by the interface would not be \
                             resolved: slow the interface or shorten dt",
                            fmt_f64(dt_ns),
                            fmt_f64(step),
                            fmt_f64(lim)
                        ),
                    );
                }
            }
            let hd = h0 / s.diameter;
            if hd > 20.0 {
                c.warn(
                    "interface",
                    format!(
                        "the initial film is {} sphere diameters thick (h(0) = {} nm; the paper: 3): most of the run \
                         is spent before the interface reaches the spheres",
                        fmt_f64((hd * 100.0).round() / 100.0),
                        fmt_f64(h0)
                    ),
                );
            }
            if let Some(r) = &self.particles.random {
                if r.film_thickness_nm.is_finite() && r.film_thickness_nm > h0 * (1.0 + 1e-12) {
                    c.err(
                        "particles.random.film_thickness_nm",
                        format!(
                            "invalid parameter `particles.random.film_thickness_nm` = {}: exceeds the initial interface \
                             height h(0) = {} nm: spheres would start above the liquid",
                            fmt_f64(r.film_thickness_nm),
                            fmt_f64(h0)
                        ),
                    );
                }
            }
        }
        Some(h0)
    }

    pub(super) fn check_run(&self, c: &mut Ck, spheres: Option<Spheres>, dt_ok: bool, h0: Option<f64>) {
        let r = &self.run;
        let dt_ns = self.integrator.dt_ns;
        if r.end_time_us.is_none() && r.stop_at_h_over_d.is_none() {
            c.err("run", "run: no stop condition: set run.end_time_us and/or run.stop_at_h_over_d");
        }
        if let Some(t) = r.end_time_us {
            if c.range("run.end_time_us", t, t.is_finite() && t > 0.0, "> 0 and finite") && dt_ok {
                let steps = t * 1e3 / dt_ns;
                if steps > MAX_STEPS {
                    c.err(
                        "run.end_time_us",
                        format!(
                            "invalid parameter `run.end_time_us` = {}: unreachable: {:.3e} steps of dt = {} ns, at most \
                             {MAX_STEPS:e}",
                            fmt_f64(t),
                            steps,
                            fmt_f64(dt_ns)
                        ),
                    );
                } else if steps < 0.5 {
                    c.warn(
                        "run.end_time_us",
                        format!(
                            "`run.end_time_us` = {} is shorter than half a step (dt = {} ns): the run takes no step",
                            fmt_f64(t),
                            fmt_f64(dt_ns)
                        ),
                    );
                }
            }
        }
        if let Some(x) = r.stop_at_h_over_d {
            let ok = c.range("run.stop_at_h_over_d", x, x.is_finite() && x >= 0.0, ">= 0 and finite");
            if let (true, Some(h0), Some(s)) = (ok, h0, spheres) {
                let target_nm = x * s.diameter;
                if target_nm >= h0 {
                    c.warn(
                        "run.stop_at_h_over_d",
                        format!(
                            "`run.stop_at_h_over_d` = {} is at or above the initial h/d = {}: the run stops at step 0",
                            fmt_f64(x),
                            fmt_f64(h0 / s.diameter)
                        ),
                    );
                } else if r.end_time_us.is_none() {
                    self.check_reachable(c, x, target_nm, h0, dt_ok);
                }
            }
        }
        if r.threads > MAX_THREADS {
            c.range("run.threads", r.threads as f64, false, "in 0..=1024 (0 = all cores)");
        }
    }

    /// Without an end time, h/d must fall to `x` (h = `target_nm`) in at most MAX_STEPS steps.
    fn check_reachable(&self, c: &mut Ck, x: f64, target_nm: f64, h0: f64, dt_ok: bool) {
        let dt_ns = self.integrator.dt_ns;
        match (&self.interface.constant_rate, &self.interface.tabulated) {
            (Some(k), None) => {
                if k.rate_mm_per_s == 0.0 {
                    c.err(
                        "run.stop_at_h_over_d",
                        format!(
                            "invalid parameter `run.stop_at_h_over_d` = {}: never reached: the interface does not move \
                             (interface.constant_rate.rate_mm_per_s = 0) and run.end_time_us is not set",
                            fmt_f64(x)
                        ),
                    );
                } else if dt_ok {
                    // (h0 - target) [nm] / rate [mm/s = 1e-3 nm/ns] / dt [ns]
                    let steps = (h0 - target_nm) / (k.rate_mm_per_s * 1e-3) / dt_ns;
                    if steps > MAX_STEPS {
                        c.err(
                            "run.stop_at_h_over_d",
                            format!(
                                "invalid parameter `run.stop_at_h_over_d` = {}: unreachable: the interface needs \
                                 {steps:.3e} steps to get there, at most {MAX_STEPS:e}",
                                fmt_f64(x)
                            ),
                        );
                    }
                }
            }
            (None, Some(t)) => {
                let lowest = t.points_us_nm.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
                if lowest > target_nm {
                    c.err(
                        "run.stop_at_h_over_d",
                        format!(
                            "invalid parameter `run.stop_at_h_over_d` = {}: never reached: the tabulated film is never \
                             thinner than {} nm (h/d = {}) and run.end_time_us is not set",
                            fmt_f64(x),
                            fmt_f64(lowest),
                            fmt_f64(lowest / target_nm * x)
                        ),
                    );
                }
            }
            _ => {}
        }
    }

    pub(super) fn check_output(&self, c: &mut Ck, spheres: Option<Spheres>, dt_ok: bool) {
        let o = &self.output;
        if o.directory.trim().is_empty() {
            c.err("output.directory", "invalid parameter `output.directory`: must not be empty");
        } else if o.directory.len() > MAX_PATH_BYTES || o.directory.contains('\0') {
            c.err(
                "output.directory",
                format!("invalid parameter `output.directory`: must be a path of at most {MAX_PATH_BYTES} bytes without NUL"),
            );
        }
        if o.csv_layers > MAX_CSV_LAYERS {
            c.range("output.csv_layers", o.csv_layers as f64, false, "in 0..=1000");
        }
        if o.snapshot_h_over_d.len() > MAX_SNAPSHOT_TARGETS {
            c.err(
                "output.snapshot_h_over_d",
                format!(
                    "invalid parameter `output.snapshot_h_over_d`: {} values, at most {MAX_SNAPSHOT_TARGETS} (the \
                     Fig. 5 grid keeps a copy of the spheres for each)",
                    o.snapshot_h_over_d.len()
                ),
            );
        } else {
            for (k, &x) in o.snapshot_h_over_d.iter().enumerate() {
                if !(x.is_finite() && (0.0..=1e6).contains(&x)) {
                    c.push(Issue::out_of_range(format!("output.snapshot_h_over_d[{k}]"), x, ">= 0 and <= 1e6, finite"));
                }
            }
        }
        let ci = o.checkpoint_interval_s;
        c.closed("output.checkpoint_interval_s", ci, 0.0, 1e7, "in [0, 1e7] s (0 = no timed checkpoints)");
        if (1..100).contains(&o.checkpoint_every) {
            c.warn(
                "output.checkpoint_every",
                format!(
                    "`output.checkpoint_every` = {}: a checkpoint every few steps slows the run (each one rebuilds the \
                     simulation)",
                    o.checkpoint_every
                ),
            );
        }
        // The time series is kept in memory for the plots: bound it.
        if let (Some(_), true, true) = (spheres, dt_ok, o.csv_every > 0 && o.csv_layers <= MAX_CSV_LAYERS) {
            if let Some(steps) = self.step_bound().filter(|&s| s <= MAX_STEPS) {
                let rows = steps / o.csv_every as f64 + 2.0;
                let bytes = rows * (10 + 6 * o.csv_layers) as f64 * 8.0;
                if bytes > MAX_SERIES_BYTES {
                    c.err(
                        "output.csv_every",
                        format!(
                            "invalid parameter `output.csv_every` = {}: {rows:.3e} rows of {} columns would be kept in \
                             memory for the plots ({:.1} GiB, at most 4 GiB): write rows less often",
                            o.csv_every,
                            10 + 6 * o.csv_layers,
                            bytes / (1u64 << 30) as f64
                        ),
                    );
                }
            }
        }
    }

    /// An upper bound on the steps of the run (from the end time, or from
    /// the constant-rate interface reaching the h/d stop), when known.
    #[must_use]
    pub fn step_bound(&self) -> Option<f64> {
        let dt_ns = self.integrator.dt_ns;
        if !(dt_ns.is_finite() && dt_ns > 0.0) {
            return None;
        }
        let from_end = self.run.end_time_us.map(|t| t * 1e3 / dt_ns);
        let from_stop = match (&self.interface.constant_rate, self.run.stop_at_h_over_d) {
            (Some(k), Some(x)) if k.rate_mm_per_s > 0.0 => {
                let d_nm = self.diameter() * 1e9;
                Some(((k.h0_nm - x * d_nm).max(0.0) / (k.rate_mm_per_s * 1e-3) / dt_ns).ceil())
            }
            _ => None,
        };
        match (from_end, from_stop) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b).filter(|s| s.is_finite()),
        }
    }
}
