//! `dryfilm precision`: run time against error (docs/studies.md). The
//! runs come from the shared study runner ([`crate::study`]): the product
//! of the varied settings plus one reference setting, each over the same
//! seeds. This module computes only what a precision study reports:
//!
//! * for each setting, the cost: mean stepping wall time per run, the
//!   particle-steps per second over all its runs, the force evaluations
//!   (one per step for every integrator) and the radial pair evaluations;
//! * for each setting and observable, the error against the reference
//!   with its seed-to-seed 95 % confidence interval (Welch,
//!   [`crate::study::stats`]); a difference inside the noise (|Δ| ≤ t·SE)
//!   is reported as such (`within_noise = yes`), not as an error;
//! * the observables: final count, IOF and ⟨|ψ6|⟩ of layers 1 and 2,
//!   the fraction on the substrate, the h/d of the deposition rise (where
//!   the smoothed layer-1 IOF first reaches half its final value, as in
//!   `scripts/reproduce.py`), and the layer-1 IOF(h/d) curve as a distance
//!   to the reference curve ([`curve_distance`]);
//! * `runs.csv` (one row per run, as `sweep.csv`), `precision.csv` (one
//!   row per setting and observable) and `plots/error_vs_wall.png` (log–log,
//!   one panel per observable, one colour per integrator, the Pareto front
//!   dashed).

use crate::study::collect::{self, Metrics, RunRecord};
use crate::study::plots::{self, CostPoint};
use crate::study::stats::{self, Difference, Sample};
use crate::study::Study;
use crate::CliResult;
use dryfilm::plot::plot_panels;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The table of a precision study (one row per setting and observable).
pub const TABLE: &str = "precision.csv";
/// The per-run table of a precision study.
pub const RUNS_TABLE: &str = "runs.csv";
/// Points of the common h/d grid on which IOF curves are compared.
pub const CURVE_POINTS: usize = 101;

/// The scalar observables, in table order: the studies' common list
/// ([`collect::OBSERVABLES`]) less those that follow from another one.
pub fn observables() -> impl Iterator<Item = &'static collect::Observable> {
    collect::OBSERVABLES.iter().filter(|o| o.in_precision)
}

/// The name of the curve observable.
pub const CURVE: &str = "iof_curve_layer1";

/// Linear interpolation of `curve` (any order of h) at `h` (NaN outside it).
fn interpolate(curve: &[(f64, f64)], h: f64) -> f64 {
    let mut pts: Vec<(f64, f64)> = curve.to_vec();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = pts.partition_point(|p| p.0 < h);
    match (k.checked_sub(1).and_then(|i| pts.get(i)), pts.get(k)) {
        (_, Some(b)) if b.0 == h => b.1,
        (Some(a), Some(b)) if b.0 > a.0 => a.1 + (b.1 - a.1) * (h - a.0) / (b.0 - a.0),
        _ => f64::NAN,
    }
}

/// The distance between the layer-1 IOF(h/d) curves of a setting (one per
/// seed, `x`) and of the reference (`y`): on [`CURVE_POINTS`] points of the
/// h/d range every curve covers, D = √(mean over h of (x̄(h) − ȳ(h))²), the
/// RMS difference of the seed-mean curves, and its noise level N =
/// √(mean over h of (s_x²(h)/n + s_y²(h)/m)), the RMS standard error of that
/// difference (E\[D²\] = N² when the curves do not differ). Reported as
/// `delta` = D, `se` = N, with t at n + m − 2 degrees of freedom; inside
/// the noise when D ≤ t·N (an approximation: the grid points are not
/// independent).
pub fn curve_distance(x: &[&[(f64, f64)]], y: &[&[(f64, f64)]]) -> Difference {
    let nan = Difference::undecided(f64::NAN);
    let all: Vec<&[(f64, f64)]> = x.iter().chain(y).copied().collect();
    if x.is_empty() || y.is_empty() || all.iter().any(|c| c.len() < 2) {
        return nan;
    }
    let lo = all.iter().map(|c| c.iter().map(|p| p.0).fold(f64::INFINITY, f64::min)).fold(f64::NEG_INFINITY, f64::max);
    let hi = all.iter().map(|c| c.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max)).fold(f64::INFINITY, f64::min);
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return nan;
    }
    let (mut d2, mut n2, mut points) = (0.0, 0.0, 0usize);
    for k in 0..CURVE_POINTS {
        let h = lo + (hi - lo) * k as f64 / (CURVE_POINTS - 1) as f64;
        let sx = Sample::of(&x.iter().map(|c| interpolate(c, h)).collect::<Vec<_>>());
        let sy = Sample::of(&y.iter().map(|c| interpolate(c, h)).collect::<Vec<_>>());
        if sx.n != x.len() || sy.n != y.len() {
            continue;
        }
        d2 += (sx.mean - sy.mean).powi(2);
        if sx.n > 1 && sy.n > 1 {
            n2 += sx.sd * sx.sd / sx.n as f64 + sy.sd * sy.sd / sy.n as f64;
        }
        points += 1;
    }
    if points == 0 {
        return nan;
    }
    let d = (d2 / points as f64).sqrt();
    if x.len() < 2 || y.len() < 2 {
        return Difference { delta: d, ..nan };
    }
    let se = (n2 / points as f64).sqrt();
    let df = (x.len() + y.len() - 2) as f64;
    let t = stats::t_factor(stats::CONFIDENCE, df);
    Difference {
        delta: d,
        se,
        df,
        t,
        lo: (d - t * se).max(0.0),
        hi: d + t * se,
        within_noise: Some(d <= t * se || d == 0.0),
    }
}

/// A setting's cost over its finished runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cost {
    /// Mean stepping wall time per run \[s\].
    pub wall_time_s: f64,
    /// Particle-steps per second over all its runs \[1/s\].
    pub particle_steps_per_s: f64,
    /// Mean force evaluations (steps) per run.
    pub force_evaluations: f64,
    /// Mean radial pair evaluations per run.
    pub pair_evaluations: f64,
}

fn cost(ms: &[&Metrics]) -> Cost {
    let wall: f64 = ms.iter().map(|m| m.wall_time_s).sum();
    let work: f64 = ms.iter().map(|m| m.n_total as f64 * m.steps as f64).sum();
    let n = ms.len() as f64;
    Cost {
        wall_time_s: wall / n,
        particle_steps_per_s: if wall > 0.0 { work / wall } else { f64::NAN },
        force_evaluations: ms.iter().map(|m| m.steps as f64).sum::<f64>() / n,
        pair_evaluations: ms.iter().map(|m| m.pair_evaluations as f64).sum::<f64>() / n,
    }
}

/// One row of `precision.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Setting index.
    pub setting: usize,
    /// Observable name.
    pub observable: &'static str,
    /// The setting's sample (NaN for the curve).
    pub x: Sample,
    /// The reference's sample.
    pub y: Sample,
    /// The comparison.
    pub d: Difference,
}

fn yes_no(w: Option<bool>) -> &'static str {
    match w {
        Some(true) => "yes",
        Some(false) => "no",
        None => "undetermined",
    }
}

/// Writes `runs.csv`, `precision.csv` and `plots/error_vs_wall.png` into
/// the study folder; returns the files written, a message for each
/// picture that could not be drawn, and a short text summary.
pub fn write(study: &Study, records: &[RunRecord]) -> CliResult<(Vec<PathBuf>, Vec<String>, String)> {
    let layers = collect::table_layers(records);
    let runs_path = study.dir.join(RUNS_TABLE);
    collect::write_table(&runs_path, &collect::runs_table(study, records, layers))?;
    let mut written = vec![runs_path];
    let mut problems = Vec::new();
    let reference = study.settings.iter().position(|s| s.reference).unwrap_or(study.settings.len().saturating_sub(1));
    let finished = |s: usize| -> Vec<&Metrics> {
        records.iter().filter(|r| r.setting == s).filter_map(|r| r.metrics.as_ref()).collect()
    };
    let ref_m = finished(reference);
    let mut rows: Vec<Row> = Vec::new();
    let mut costs = Vec::new();
    for s in &study.settings {
        let ms = finished(s.index);
        costs.push(if ms.is_empty() { None } else { Some(cost(&ms)) });
        for o in observables() {
            let x = Sample::of(&ms.iter().map(|m| (o.value)(m)).collect::<Vec<_>>());
            let y = Sample::of(&ref_m.iter().map(|m| (o.value)(m)).collect::<Vec<_>>());
            rows.push(Row { setting: s.index, observable: o.key, x, y, d: stats::welch(&x, &y) });
        }
        let xc: Vec<&[(f64, f64)]> = ms.iter().map(|m| m.iof_curve.as_slice()).collect();
        let yc: Vec<&[(f64, f64)]> = ref_m.iter().map(|m| m.iof_curve.as_slice()).collect();
        let none = Sample { n: xc.len(), mean: f64::NAN, sd: f64::NAN };
        rows.push(Row {
            setting: s.index,
            observable: CURVE,
            x: none,
            y: Sample { n: yc.len(), ..none },
            d: curve_distance(&xc, &yc),
        });
    }
    // integrator of each setting
    let scheme: Vec<String> = study
        .settings
        .iter()
        .map(|s| {
            study
                .runs
                .iter()
                .position(|r| r.setting == s.index)
                .and_then(|k| study.scene_of(k, 1).ok())
                .map_or_else(String::new, |sc| sc.integrator.scheme.as_str().to_string())
        })
        .collect();
    let status = |s: usize| -> String {
        let rs: Vec<&RunRecord> = records.iter().filter(|r| r.setting == s).collect();
        let done = rs.iter().filter(|r| r.metrics.is_some()).count();
        let failed: Vec<String> = rs
            .iter()
            .filter_map(|r| match &r.status {
                collect::RunStatus::Failed(m) => Some(format!("seed {}: {m}", r.seed)),
                _ => None,
            })
            .collect();
        let mut t = format!("{done}/{} finished", rs.len());
        if !failed.is_empty() {
            t.push_str(&format!("; failed {}", failed.join(" | ")));
        }
        t
    };
    // precision.csv
    let columns = study.varied_columns();
    let mut header: Vec<String> = vec!["setting".into()];
    header.extend(columns.iter().cloned());
    header.extend(
        [
            "reference",
            "integrator",
            "observable",
            "runs",
            "reference_runs",
            "mean",
            "sd",
            "reference_mean",
            "reference_sd",
            "delta",
            "se",
            "df",
            "t",
            "ci_low",
            "ci_high",
            "within_noise",
            "error",
            "relative_error",
            "wall_time_s",
            "particle_steps_per_s",
            "force_evaluations",
            "pair_evaluations",
            "status",
        ]
        .map(String::from),
    );
    let mut text = header.iter().map(|h| collect::cell(h)).collect::<Vec<_>>().join(",");
    text.push('\n');
    let values_of = |s: usize| -> Vec<String> {
        study
            .runs
            .iter()
            .position(|r| r.setting == s)
            .map_or_else(|| vec![String::new(); columns.len()], |k| study.varied_values(k))
    };
    for r in &rows {
        let setting = &study.settings[r.setting];
        let c = costs[r.setting];
        let error = match r.d.within_noise {
            Some(true) => f64::NAN,
            _ => r.d.delta.abs(),
        };
        let rel = if r.y.mean.is_finite() && r.y.mean != 0.0 { error / r.y.mean.abs() } else { f64::NAN };
        let mut row: Vec<String> = vec![r.setting.to_string()];
        row.extend(values_of(r.setting).iter().map(|v| collect::cell(v)));
        row.extend([
            setting.reference.to_string(),
            scheme[r.setting].clone(),
            r.observable.to_string(),
            r.x.n.to_string(),
            r.y.n.to_string(),
            collect::num(r.x.mean),
            collect::num(r.x.sd),
            collect::num(r.y.mean),
            collect::num(r.y.sd),
            collect::num(r.d.delta),
            collect::num(r.d.se),
            collect::num(r.d.df),
            collect::num(r.d.t),
            collect::num(r.d.lo),
            collect::num(r.d.hi),
            yes_no(r.d.within_noise).into(),
            collect::num(error),
            collect::num(rel),
            collect::num(c.map_or(f64::NAN, |c| c.wall_time_s)),
            collect::num(c.map_or(f64::NAN, |c| c.particle_steps_per_s)),
            collect::num(c.map_or(f64::NAN, |c| c.force_evaluations)),
            collect::num(c.map_or(f64::NAN, |c| c.pair_evaluations)),
            collect::cell(&status(r.setting)),
        ]);
        text.push_str(&row.join(","));
        text.push('\n');
    }
    let table = study.dir.join(TABLE);
    collect::write_table(&table, &text)?;
    written.push(table);
    // the picture: one panel per observable
    let plots_dir = study.dir.join("plots");
    let ref_wall = costs[reference].map_or(f64::NAN, |c| c.wall_time_s);
    let mut panels = Vec::new();
    let labels: Vec<(&str, String)> = observables()
        .map(|o| (o.key, format!("|Δ {}|", o.quantity.trim_end_matches(" [-]"))))
        .chain(std::iter::once((CURVE, "RMS distance of the layer-1 IOF(h/d) curve".to_string())))
        .collect();
    for (name, label) in &labels {
        let pts: Vec<CostPoint> = rows
            .iter()
            .filter(|r| r.observable == *name && r.setting != reference)
            .filter_map(|r| {
                let c = costs[r.setting]?;
                let inside = r.d.within_noise == Some(true);
                let error = if inside { r.d.t * r.d.se } else { r.d.delta.abs() };
                Some(CostPoint { group: scheme[r.setting].clone(), wall: c.wall_time_s, error, inside_noise: inside })
            })
            .collect();
        panels.push(plots::error_vs_wall(name, label, &pts, ref_wall));
    }
    match std::fs::create_dir_all(&plots_dir) {
        Err(e) => problems.push(format!("{} cannot be created: {e}", plots_dir.display())),
        Ok(()) => {
            let path = plots_dir.join("error_vs_wall.png");
            match plot_panels(&panels, 3).save_png(&path) {
                Ok(()) => written.push(path),
                Err(e) => problems.push(format!("{} not written: {}", path.display(), crate::message(&e))),
            }
        }
    }
    // a summary for the terminal
    let mut summary = String::new();
    let names: Vec<String> =
        study
            .settings
            .iter()
            .map(|s| {
                if s.reference {
                    "reference: ".to_string() + &s.assignments.join(" ")
                } else {
                    s.assignments.join(" ")
                }
            })
            .collect();
    let w = names.iter().map(|n| n.chars().count()).max().unwrap_or(7).max(7);
    let _ = writeln!(
        summary,
        "{:<w$} {:>12} {:>14} {:>12}  outside the noise (of {})",
        "setting",
        "wall/run [s]",
        "particle-st/s",
        "steps",
        observables().count() + 1
    );
    for s in &study.settings {
        let name = &names[s.index];
        let c = costs[s.index];
        let outside: Vec<&str> = rows
            .iter()
            .filter(|r| r.setting == s.index && r.d.within_noise == Some(false))
            .map(|r| r.observable)
            .collect();
        let _ = writeln!(
            summary,
            "{:<w$} {:>12} {:>14} {:>12}  {}",
            name,
            c.map_or("-".into(), |c| format!("{:.2}", c.wall_time_s)),
            c.map_or("-".into(), |c| format!("{:.3e}", c.particle_steps_per_s)),
            c.map_or("-".into(), |c| format!("{:.0}", c.force_evaluations)),
            if c.is_none() {
                format!("no finished run ({})", status(s.index))
            } else if outside.is_empty() {
                "none".into()
            } else {
                outside.join(", ")
            }
        );
    }
    Ok((written, problems, summary))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_distance_of_shifted_curves_is_the_shift() {
        // Two seeds each; the setting's curves are the reference's + 0.1
        // everywhere: D = 0.1 exactly, and the noise is the seed spread.
        let r1: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 / 49.0, 0.2 + 0.5 * k as f64 / 49.0)).collect();
        let r2: Vec<(f64, f64)> = r1.iter().map(|p| (p.0, p.1 + 0.02)).collect();
        let s1: Vec<(f64, f64)> = r1.iter().map(|p| (p.0, p.1 + 0.1)).collect();
        let s2: Vec<(f64, f64)> = r2.iter().map(|p| (p.0, p.1 + 0.1)).collect();
        let d = curve_distance(&[&s1, &s2], &[&r1, &r2]);
        assert!((d.delta - 0.1).abs() < 1e-12, "{d:?}");
        // s.d. of two values 0.02 apart: 0.02/√2; SE² = 2 · (0.02²/2)/2 = 0.0002
        assert!((d.se - 0.0002f64.sqrt()).abs() < 1e-12, "{d:?}");
        assert_eq!(d.df, 2.0);
        assert_eq!(d.within_noise, Some(0.1 <= d.t * d.se));
        let same = curve_distance(&[&r1, &r2], &[&r1, &r2]);
        assert_eq!((same.delta, same.within_noise), (0.0, Some(true)));
    }

    #[test]
    fn interpolation_is_linear_and_nan_outside() {
        let c = [(1.0, 10.0), (0.0, 0.0)];
        assert_eq!(interpolate(&c, 0.25), 2.5);
        assert_eq!(interpolate(&c, 1.0), 10.0);
        assert!(interpolate(&c, 1.5).is_nan());
    }
}
