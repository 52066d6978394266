//! The studies' pictures, drawn with `dryfilm-plot`'s [`LinePlot`] and
//! [`Figure`]: a metric against a parameter with seed error bars, a 2-D
//! map of a metric over two parameters, and error against wall time on
//! log–log axes with the Pareto front.

use dryfilm::plot::{text_width, viridis, Figure, HAlign, Item, LinePlot, Rgba, Series, VAlign, PALETTE};

/// One point of a curve with its spread: x, mean, error-bar half-height.
pub type Bar = (f64, f64, f64);

/// A metric against a parameter: one curve per group (the other varied
/// keys' values), the mean over seeds with a marker, and a vertical error
/// bar of ± `half` (NaN: no bar).
pub fn with_error_bars(title: &str, x_label: &str, y_label: &str, groups: &[(String, Vec<Bar>)]) -> LinePlot {
    let mut p = LinePlot::new(title, x_label, y_label);
    p.width = 560;
    p.height = 400;
    // x range with a margin, so that end points and their bars are not on the frame
    let xs: Vec<f64> = groups.iter().flat_map(|g| g.1.iter().map(|b| b.0)).filter(|x| x.is_finite()).collect();
    if let (Some(lo), Some(hi)) = (xs.iter().copied().reduce(f64::min), xs.iter().copied().reduce(f64::max)) {
        let pad = if hi > lo { 0.06 * (hi - lo) } else { 0.5 };
        p = p.x_range(lo - pad, hi + pad);
    }
    let cap = xs.iter().copied().reduce(f64::max).zip(xs.iter().copied().reduce(f64::min)).map_or(0.05, |(a, b)| {
        if a > b {
            0.012 * (a - b)
        } else {
            0.05
        }
    });
    for (k, (label, bars)) in groups.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let mut pts: Vec<(f64, f64)> = bars.iter().map(|b| (b.0, b.1)).collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        p = p.with_series(Series::new(label.clone(), pts).color(c).markers());
        let mut seg = Vec::new();
        for &(x, m, h) in bars {
            if x.is_finite() && m.is_finite() && h.is_finite() && h > 0.0 {
                seg.extend([(x, m - h), (x, m + h), (f64::NAN, f64::NAN)]);
                seg.extend([(x - cap, m - h), (x + cap, m - h), (f64::NAN, f64::NAN)]);
                seg.extend([(x - cap, m + h), (x + cap, m + h), (f64::NAN, f64::NAN)]);
            }
        }
        if !seg.is_empty() {
            let mut s = Series::new("", seg).color(c);
            s.width = 1.2;
            p = p.with_series(s);
        }
    }
    p
}

/// A map of `values[iy][ix]` (NaN: no data) over two parameters, each cell
/// coloured by its value on the viridis scale from 0 to `vmax`, labelled
/// with the value and the number of runs `counts[iy][ix]`; a red line
/// is drawn between neighbouring cells on opposite sides of `threshold`.
#[allow(clippy::too_many_arguments)]
pub fn map(
    title: &str,
    x_label: &str,
    x_ticks: &[String],
    y_label: &str,
    y_ticks: &[String],
    values: &[Vec<f64>],
    counts: &[Vec<usize>],
    value_label: &str,
    threshold: f64,
) -> Figure {
    let (nx, ny) = (x_ticks.len().max(1), y_ticks.len().max(1));
    let cell = (440.0 / nx.max(ny) as f32).clamp(40.0, 110.0);
    let (left, top) = (120.0f32, 64.0f32);
    let (gw, gh) = (cell * nx as f32, cell * ny as f32);
    let bar_x = left + gw + 40.0;
    let width = (bar_x + 120.0).ceil() as u32;
    let height = (top + gh + 80.0).ceil() as u32;
    let width = width.max(text_width(title, 16.0).ceil() as u32 + 40).max(420);
    let mut fig = Figure::new(width, height);
    let vmax = values.iter().flatten().copied().filter(|v| v.is_finite()).fold(0.0f64, f64::max);
    let vmax = ((vmax.max(threshold * 2.0).max(0.1) * 10.0).ceil() / 10.0).clamp(0.1, 1.0);
    let black = Rgba::BLACK;
    fig.push(Item::Text {
        x: width as f32 / 2.0,
        y: 14.0,
        text: title.to_string(),
        size: 16.0,
        color: black,
        halign: HAlign::Middle,
        valign: VAlign::Top,
        vertical: false,
    });
    // cells: row 0 at the bottom
    let cell_xy = |ix: usize, iy: usize| (left + ix as f32 * cell, top + (ny - 1 - iy) as f32 * cell);
    for iy in 0..ny {
        for ix in 0..nx {
            let v = values.get(iy).and_then(|r| r.get(ix)).copied().unwrap_or(f64::NAN);
            let n = counts.get(iy).and_then(|r| r.get(ix)).copied().unwrap_or(0);
            let (x, y) = cell_xy(ix, iy);
            let fill = if v.is_finite() { viridis(v / vmax) } else { Rgba::rgb(235, 235, 235) };
            fig.rect(x, y, cell, cell, Some(fill), Some((Rgba::rgb(255, 255, 255), 1.0)));
            let light = v.is_finite() && v / vmax > 0.6;
            let tc = if light || !v.is_finite() { black } else { Rgba::WHITE };
            let text = if v.is_finite() { format!("{v:.2}") } else { "–".into() };
            let size = (cell * 0.22).clamp(10.0, 16.0);
            fig.push(Item::Text {
                x: x + cell / 2.0,
                y: y + cell / 2.0 - 2.0,
                text,
                size,
                color: tc,
                halign: HAlign::Middle,
                valign: VAlign::Bottom,
                vertical: false,
            });
            fig.push(Item::Text {
                x: x + cell / 2.0,
                y: y + cell / 2.0 + 3.0,
                text: format!("n={n}"),
                size: size * 0.75,
                color: tc,
                halign: HAlign::Middle,
                valign: VAlign::Top,
                vertical: false,
            });
        }
    }
    // the boundary between cells below and above the threshold
    let get = |ix: usize, iy: usize| values.get(iy).and_then(|r| r.get(ix)).copied().unwrap_or(f64::NAN);
    let side = |v: f64| if v.is_finite() { Some(v >= threshold) } else { None };
    for iy in 0..ny {
        for ix in 0..nx {
            let (x, y) = cell_xy(ix, iy);
            if ix + 1 < nx {
                if let (Some(a), Some(b)) = (side(get(ix, iy)), side(get(ix + 1, iy))) {
                    if a != b {
                        fig.line(vec![(x + cell, y), (x + cell, y + cell)], Rgba::rgb(255, 60, 60), 4.0);
                    }
                }
            }
            if iy + 1 < ny {
                if let (Some(a), Some(b)) = (side(get(ix, iy)), side(get(ix, iy + 1))) {
                    if a != b {
                        fig.line(vec![(x, y), (x + cell, y)], Rgba::rgb(255, 60, 60), 4.0);
                    }
                }
            }
        }
    }
    fig.rect(left, top, gw, gh, None, Some((black, 1.2)));
    // ticks
    for (ix, t) in x_ticks.iter().enumerate() {
        let (x, _) = cell_xy(ix, 0);
        fig.text(x + cell / 2.0, top + gh + 6.0, t.clone(), 12.0, HAlign::Middle, VAlign::Top);
    }
    for (iy, t) in y_ticks.iter().enumerate() {
        let (_, y) = cell_xy(0, iy);
        fig.text(left - 6.0, y + cell / 2.0, t.clone(), 12.0, HAlign::End, VAlign::Middle);
    }
    fig.text(left + gw / 2.0, top + gh + 30.0, x_label.to_string(), 14.0, HAlign::Middle, VAlign::Top);
    fig.push(Item::Text {
        x: 14.0,
        y: top + gh / 2.0,
        text: y_label.to_string(),
        size: 14.0,
        color: black,
        halign: HAlign::Middle,
        valign: VAlign::Top,
        vertical: true,
    });
    // colour bar
    let steps = 50;
    for k in 0..steps {
        let t0 = k as f32 / steps as f32;
        let y = top + gh * (1.0 - t0) - gh / steps as f32;
        fig.rect(bar_x, y, 18.0, gh / steps as f32 + 0.5, Some(viridis(t0 as f64)), None);
    }
    fig.rect(bar_x, top, 18.0, gh, None, Some((black, 1.0)));
    for k in 0..=4 {
        let v = vmax * k as f64 / 4.0;
        let y = top + gh * (1.0 - k as f32 / 4.0);
        fig.line(vec![(bar_x + 18.0, y), (bar_x + 22.0, y)], black, 1.0);
        fig.text(bar_x + 25.0, y, format!("{v:.2}"), 11.0, HAlign::Start, VAlign::Middle);
    }
    let ty = top + gh * (1.0 - (threshold / vmax).min(1.0) as f32);
    fig.line(vec![(bar_x - 3.0, ty), (bar_x + 21.0, ty)], Rgba::rgb(255, 60, 60), 3.0);
    fig.push(Item::Text {
        x: bar_x + 78.0,
        y: top + gh / 2.0,
        text: value_label.to_string(),
        size: 12.0,
        color: black,
        halign: HAlign::Middle,
        valign: VAlign::Top,
        vertical: true,
    });
    fig
}

/// One point of an error-against-cost plot.
#[derive(Debug, Clone, PartialEq)]
pub struct CostPoint {
    /// The group (colour): the integrator.
    pub group: String,
    /// Mean wall time \[s\].
    pub wall: f64,
    /// The error (|Δ|, or the noise level t·SE when inside the noise).
    pub error: f64,
    /// Inside the statistical noise: `error` is an upper bound.
    pub inside_noise: bool,
}

/// The points of `pts` on the Pareto front of (wall, error): none is both
/// cheaper and more accurate (indices, cheapest first).
#[must_use]
pub fn pareto_front(pts: &[CostPoint]) -> Vec<usize> {
    let ok = |p: &CostPoint| p.wall.is_finite() && p.error.is_finite() && p.wall > 0.0 && p.error > 0.0;
    let mut idx: Vec<usize> = (0..pts.len()).filter(|&i| ok(&pts[i])).collect();
    idx.sort_by(|&a, &b| pts[a].wall.total_cmp(&pts[b].wall).then(pts[a].error.total_cmp(&pts[b].error)));
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for i in idx {
        if pts[i].error < best {
            best = pts[i].error;
            front.push(i);
        }
    }
    front
}

/// Error against wall time, both log10, one colour per group (pale
/// markers: inside the noise, plotted at the noise level t·SE, an upper
/// bound), the Pareto front dashed, and the reference's wall time as a
/// dotted vertical line.
#[must_use]
pub fn error_vs_wall(title: &str, y_label: &str, pts: &[CostPoint], reference_wall: f64) -> LinePlot {
    let lg = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
    let finite: Vec<&CostPoint> = pts.iter().filter(|q| lg(q.wall).is_finite() && lg(q.error).is_finite()).collect();
    let title = if finite.is_empty() && !pts.is_empty() {
        format!("{title}: no resolvable difference")
    } else {
        title.to_string()
    };
    let mut p = LinePlot::new(title, "log10 wall time per run [s]", format!("log10 {y_label}"));
    p.width = 560;
    p.height = 400;
    // ranges with a margin (the reference line included)
    let xs: Vec<f64> = finite
        .iter()
        .map(|q| lg(q.wall))
        .chain(std::iter::once(lg(reference_wall)))
        .filter(|x| x.is_finite())
        .collect();
    let ys: Vec<f64> = finite.iter().map(|q| lg(q.error)).collect();
    let span = |v: &[f64]| -> Option<(f64, f64)> {
        let lo = v.iter().copied().reduce(f64::min)?;
        let hi = v.iter().copied().reduce(f64::max)?;
        let pad = if hi > lo { 0.08 * (hi - lo) } else { 0.1 };
        Some((lo - pad, hi + pad))
    };
    if let Some((lo, hi)) = span(&xs) {
        p = p.x_range(lo, hi);
    }
    let yr = span(&ys);
    if let Some((lo, hi)) = yr {
        p = p.y_range(lo, hi);
    }
    let front = pareto_front(pts);
    if front.len() > 1 {
        let line: Vec<(f64, f64)> = front.iter().map(|&i| (lg(pts[i].wall), lg(pts[i].error))).collect();
        p = p.with_series(Series::new("Pareto front", line).color(Rgba::BLACK).dashed());
    }
    if let (true, Some((lo, hi))) = (reference_wall > 0.0 && reference_wall.is_finite(), yr) {
        let mut s =
            Series::new("reference's wall time", vec![(lg(reference_wall), lo), (lg(reference_wall), hi)]).dashed();
        s.color = Some(Rgba::rgb(90, 90, 90));
        s.width = 1.0;
        p = p.with_series(s);
    }
    let mut groups: Vec<&str> = pts.iter().map(|p| p.group.as_str()).collect();
    groups.sort_unstable();
    groups.dedup();
    let scatter = |sel: &dyn Fn(&CostPoint) -> bool| -> Vec<(f64, f64)> {
        let mut v = Vec::new();
        for q in pts.iter().filter(|q| sel(q)) {
            v.extend([(lg(q.wall), lg(q.error)), (f64::NAN, f64::NAN)]);
        }
        v
    };
    let any = |v: &[(f64, f64)]| v.iter().any(|q| q.0.is_finite() && q.1.is_finite());
    for (k, g) in groups.iter().enumerate() {
        let c = PALETTE[k % PALETTE.len()];
        let outside = scatter(&|q: &CostPoint| q.group == *g && !q.inside_noise);
        if any(&outside) {
            p = p.with_series(Series::new(g.to_string(), outside).color(c).markers());
        }
        let inside = scatter(&|q: &CostPoint| q.group == *g && q.inside_noise);
        if any(&inside) {
            let label = format!("{g}: inside the noise (at t·SE)");
            p = p.with_series(Series::new(label, inside).color(c.mix(Rgba::WHITE, 0.55)).markers());
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(wall: f64, error: f64) -> CostPoint {
        CostPoint { group: "a".into(), wall, error, inside_noise: false }
    }

    #[test]
    fn pareto_front_keeps_the_undominated_points() {
        // (1, 5) (2, 3) (3, 4) (4, 1) (2, 6): (3, 4) is dominated by (2, 3), (2, 6) by (1, 5).
        let pts = [pt(1.0, 5.0), pt(2.0, 3.0), pt(3.0, 4.0), pt(4.0, 1.0), pt(2.0, 6.0), pt(f64::NAN, 0.1)];
        assert_eq!(pareto_front(&pts), vec![0, 1, 3]);
    }
}
