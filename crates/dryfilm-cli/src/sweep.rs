//! `dryfilm sweep`: the final per-layer metrics of a study's runs against
//! its varied parameters (docs/studies.md). The runs come from the shared
//! study runner ([`crate::study`]); this module computes only what a sweep
//! reports:
//!
//! * `sweep.csv`: one row per run ([`collect::runs_table`]): the varied
//!   keys in their scene units, the seed, the status, the cost, the final
//!   counts, fraction on the substrate, IOF and ⟨|ψ6|⟩ per layer;
//! * `plots/sweep_vs_<key>.png`: each metric against each varied key, one
//!   curve per combination of the other keys, the mean over seeds with
//!   error bars of ± one standard deviation over seeds;
//! * `plots/map_<x>_<y>.png` for each pair of varied keys with two values
//!   or more: the mean fraction of spheres above layer 1 (over seeds and
//!   the other keys) on the grid of the two, with a line where it crosses
//!   [`BILAYER_THRESHOLD`]: where monolayers turn into bilayers.

use crate::study::collect::{self, RunRecord};
use crate::study::plots;
use crate::study::stats::Sample;
use crate::study::Study;
use crate::CliResult;
use dryfilm::plot::plot_panels;
use std::path::PathBuf;

/// The table of a sweep.
pub const TABLE: &str = "sweep.csv";

/// The fraction of spheres above layer 1 taken as the boundary between a
/// monolayer and a bilayer on the map: half of an ideal bilayer's 0.5.
pub const BILAYER_THRESHOLD: f64 = 0.25;

/// The distinct values of varied key `i` in `--vary` order, and whether
/// they are all numbers.
fn axis(records: &[RunRecord], i: usize) -> (Vec<String>, bool) {
    let mut vals: Vec<String> = Vec::new();
    for r in records {
        if !vals.contains(&r.values[i]) {
            vals.push(r.values[i].clone());
        }
    }
    let numeric = vals.iter().all(|v| v.parse::<f64>().is_ok_and(f64::is_finite));
    if numeric {
        vals.sort_by(|a, b| a.parse::<f64>().unwrap_or(0.0).total_cmp(&b.parse::<f64>().unwrap_or(0.0)));
    }
    // (names keep the order of --vary: the runs come in that order)
    (vals, numeric)
}

fn position(vals: &[String], v: &str, numeric: bool) -> f64 {
    if numeric {
        v.parse().unwrap_or(f64::NAN)
    } else {
        vals.iter().position(|x| x == v).map_or(f64::NAN, |k| k as f64)
    }
}

/// Writes `sweep.csv` and the sweep's pictures into the study folder;
/// returns the files written and a message for each picture that could
/// not be drawn.
pub fn write(study: &Study, records: &[RunRecord]) -> CliResult<(Vec<PathBuf>, Vec<String>)> {
    let layers = collect::table_layers(records);
    let table = study.dir.join(TABLE);
    collect::write_table(&table, &collect::runs_table(study, records, layers))?;
    let mut written = vec![table];
    let mut problems = Vec::new();
    let plots_dir = study.dir.join("plots");
    if let Err(e) = std::fs::create_dir_all(&plots_dir) {
        problems.push(format!("{} cannot be created: {e}", plots_dir.display()));
        return Ok((written, problems));
    }
    let columns = study.varied_columns();
    let finished: Vec<&RunRecord> = records.iter().filter(|r| r.metrics.is_some()).collect();
    let nv = columns.len();
    let axes: Vec<(Vec<String>, bool)> = (0..nv).map(|i| axis(records, i)).collect();
    for i in 0..nv {
        let (vals, numeric) = &axes[i];
        let x_label = if *numeric {
            columns[i].clone()
        } else {
            let map: Vec<String> = vals.iter().enumerate().map(|(k, v)| format!("{k} = {v}")).collect();
            format!("{} ({})", columns[i], map.join(", "))
        };
        // groups: the other keys' values
        let mut groups: Vec<String> = Vec::new();
        let group_of = |r: &RunRecord| -> String {
            (0..nv).filter(|&j| j != i).map(|j| format!("{}={}", columns[j], r.values[j])).collect::<Vec<_>>().join(" ")
        };
        for r in &finished {
            let g = group_of(r);
            if !groups.contains(&g) {
                groups.push(g);
            }
        }
        let mut panels = Vec::new();
        for o in &collect::OBSERVABLES {
            let mut curves = Vec::new();
            for g in &groups {
                let mut bars = Vec::new();
                for v in vals {
                    let ys: Vec<f64> = finished
                        .iter()
                        .filter(|r| &r.values[i] == v && &group_of(r) == g)
                        .filter_map(|r| r.metrics.as_ref().map(o.value))
                        .collect();
                    let s = Sample::of(&ys);
                    if s.n > 0 {
                        bars.push((position(vals, v, *numeric), s.mean, s.sd));
                    }
                }
                let label = if g.is_empty() { "mean ± s.d. over seeds".to_string() } else { g.clone() };
                curves.push((label, bars));
            }
            panels.push(plots::with_error_bars(o.title, &x_label, o.quantity, &curves));
        }
        let path = plots_dir.join(format!("sweep_vs_{}.png", file_part(&columns[i])));
        match plot_panels(&panels, 3).save_png(&path) {
            Ok(()) => written.push(path),
            Err(e) => problems.push(format!("{} not written: {}", path.display(), crate::message(&e))),
        }
    }
    // maps over each pair of keys with two values or more
    for i in 0..nv {
        for j in (i + 1)..nv {
            let ((xv, _), (yv, _)) = (&axes[i], &axes[j]);
            if xv.len() < 2 || yv.len() < 2 {
                continue;
            }
            let mut values = vec![vec![f64::NAN; xv.len()]; yv.len()];
            let mut counts = vec![vec![0usize; xv.len()]; yv.len()];
            for (iy, y) in yv.iter().enumerate() {
                for (ix, x) in xv.iter().enumerate() {
                    let v: Vec<f64> = finished
                        .iter()
                        .filter(|r| &r.values[i] == x && &r.values[j] == y)
                        .filter_map(|r| r.metrics.as_ref().map(|m| m.fraction_above_layer1()))
                        .collect();
                    let s = Sample::of(&v);
                    values[iy][ix] = s.mean;
                    counts[iy][ix] = s.n;
                }
            }
            let others = if nv > 2 { " (mean over seeds and the other keys)" } else { " (mean over seeds)" };
            let fig = plots::map(
                &format!("Fraction of spheres above layer 1{others}; red line: {BILAYER_THRESHOLD} (mono | bilayer)"),
                &columns[i],
                xv,
                &columns[j],
                yv,
                &values,
                &counts,
                "fraction above layer 1 [-]",
                BILAYER_THRESHOLD,
            );
            let path = plots_dir.join(format!("map_{}_{}.png", file_part(&columns[i]), file_part(&columns[j])));
            match fig.save_png(&path) {
                Ok(()) => written.push(path),
                Err(e) => problems.push(format!("{} not written: {}", path.display(), crate::message(&e))),
            }
        }
    }
    Ok((written, problems))
}

/// A key as part of a file name (`integrator.dt_ns` → `integrator.dt_ns`, other characters → `_`).
#[must_use]
pub fn file_part(key: &str) -> String {
    key.chars().map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' }).collect()
}
