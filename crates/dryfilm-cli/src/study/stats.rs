//! Seed-to-seed statistics of a study: means, standard deviations, and
//! the difference of two means with its confidence interval (Welch).
//!
//! A difference Δ = x̄ − ȳ of two means over n and m seeds has the
//! standard error SE = √(s_x²/n + s_y²/m) and, with Welch–Satterthwaite's
//! degrees of freedom ν, the 95 % confidence interval Δ ± t₀.₉₇₅,ν · SE.
//! A difference with |Δ| ≤ t₀.₉₇₅,ν · SE (the interval holds 0) is inside
//! the statistical noise: the study cannot tell it from no difference.

use statrs::distribution::{ContinuousCDF, StudentsT};

/// The two-sided confidence level of the intervals.
pub const CONFIDENCE: f64 = 0.95;

/// Mean and spread of a sample (non-finite values left out).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Values used.
    pub n: usize,
    /// Mean (NaN without values).
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator; NaN below 2 values).
    pub sd: f64,
}

impl Sample {
    /// Of the finite values of `xs`.
    #[must_use]
    pub fn of(xs: &[f64]) -> Self {
        let v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Self { n, mean: f64::NAN, sd: f64::NAN };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd =
            if n > 1 { (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt() } else { f64::NAN };
        Self { n, mean, sd }
    }
    /// Standard error of the mean s / √n (NaN below 2 values).
    #[must_use]
    pub fn se(&self) -> f64 {
        self.sd / (self.n as f64).sqrt()
    }
}

/// The two-sided `level` quantile factor of Student's t with `df` degrees
/// of freedom: t such that P(|T| ≤ t) = level (12.706 for df = 1, 1.960
/// for df → ∞ at 95 %). NaN for df ≤ 0 or NaN.
#[must_use]
pub fn t_factor(level: f64, df: f64) -> f64 {
    if df.is_nan() || df <= 0.0 {
        return f64::NAN;
    }
    let p = 0.5 + 0.5 * level;
    if df > 1e7 {
        return statrs::distribution::Normal::standard().inverse_cdf(p);
    }
    StudentsT::new(0.0, 1.0, df).map_or(f64::NAN, |t| t.inverse_cdf(p))
}

/// The difference of two means with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Difference {
    /// x̄ − ȳ.
    pub delta: f64,
    /// Its standard error.
    pub se: f64,
    /// Welch–Satterthwaite degrees of freedom (∞ when both spreads are 0).
    pub df: f64,
    /// The t factor of [`CONFIDENCE`] at `df`.
    pub t: f64,
    /// Lower end of the interval.
    pub lo: f64,
    /// Upper end of the interval.
    pub hi: f64,
    /// `Some(true)` when |Δ| ≤ t · SE (inside the noise), `Some(false)` when
    /// outside, `None` when a side has fewer than 2 values (no spread known).
    pub within_noise: Option<bool>,
}

impl Difference {
    /// A difference `delta` whose noise is unknown (too few samples):
    /// standard error, interval and t NaN, `within_noise` undecided.
    #[must_use]
    pub fn undecided(delta: f64) -> Self {
        Difference { delta, se: f64::NAN, df: f64::NAN, t: f64::NAN, lo: f64::NAN, hi: f64::NAN, within_noise: None }
    }
}

/// Welch's comparison of `x` with `y` (e.g. a setting with the reference).
#[must_use]
pub fn welch(x: &Sample, y: &Sample) -> Difference {
    let delta = x.mean - y.mean;
    if x.n < 2 || y.n < 2 || !delta.is_finite() {
        return Difference::undecided(delta);
    }
    let (vx, vy) = (x.sd * x.sd / x.n as f64, y.sd * y.sd / y.n as f64);
    let se = (vx + vy).sqrt();
    if se == 0.0 {
        // Every seed gave the same value on both sides: any difference is real.
        return Difference {
            delta,
            se,
            df: f64::INFINITY,
            t: t_factor(CONFIDENCE, f64::INFINITY),
            lo: delta,
            hi: delta,
            within_noise: Some(delta == 0.0),
        };
    }
    let df = (vx + vy).powi(2) / (vx * vx / (x.n - 1) as f64 + vy * vy / (y.n - 1) as f64);
    let t = t_factor(CONFIDENCE, df);
    Difference { delta, se, df, t, lo: delta - t * se, hi: delta + t * se, within_noise: Some(delta.abs() <= t * se) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_factors_equal_the_tables() {
        // Two-sided 95 % critical values of Student's t (any statistics table).
        for (df, t) in [(1.0, 12.706), (2.0, 4.303), (5.0, 2.571), (10.0, 2.228), (30.0, 2.042), (1e9, 1.960)] {
            assert!((t_factor(0.95, df) - t).abs() < 1e-3, "df {df}: {} vs {t}", t_factor(0.95, df));
        }
        assert!(t_factor(0.95, 0.0).is_nan());
    }

    #[test]
    fn welch_matches_the_textbook_formula() {
        // x = 1, 2, 3 (mean 2, s² = 1); y = 4, 6 (mean 5, s² = 2):
        // SE² = 1/3 + 2/2 = 4/3; ν = (4/3)² / ((1/3)²/2 + 1²/1) = 16/9 / (19/18) = 32/19.
        let d = welch(&Sample::of(&[1.0, 2.0, 3.0]), &Sample::of(&[4.0, 6.0]));
        assert!((d.delta + 3.0).abs() < 1e-15);
        assert!((d.se - (4.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((d.df - 32.0 / 19.0).abs() < 1e-12);
        assert!((d.hi - d.lo - 2.0 * d.t * d.se).abs() < 1e-12);
        assert_eq!(d.within_noise, Some(3.0 <= d.t * d.se));
        // Equal samples: no difference, inside the noise.
        let e = welch(&Sample::of(&[1.0, 2.0]), &Sample::of(&[2.0, 1.0]));
        assert_eq!((e.delta, e.within_noise), (0.0, Some(true)));
        // No spread on either side: a difference is a difference.
        let f = welch(&Sample::of(&[3.0, 3.0]), &Sample::of(&[2.0, 2.0]));
        assert_eq!(f.within_noise, Some(false));
        // One value: undetermined.
        assert_eq!(welch(&Sample::of(&[3.0]), &Sample::of(&[2.0, 2.5])).within_noise, None);
    }
}
