//! What a finished strain test yields: peak stress, failure strain, the
//! stiffness of the linear part and the temperature statistics.

use crate::measure::Row;
use serde::{Deserialize, Serialize};

/// A least-squares line `y = slope x + intercept` with its standard errors.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineFit {
    /// Slope.
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
    /// Standard error of the slope (NaN-free: 0 with two points).
    pub slope_stderr: f64,
    /// Standard error of the intercept.
    pub intercept_stderr: f64,
    /// Number of points.
    pub points: usize,
}

/// Ordinary least squares; `None` with fewer than two points or no spread in x.
pub fn fit_line(x: &[f64], y: &[f64]) -> Option<LineFit> {
    let n = x.len();
    if n < 2 || y.len() != n {
        return None;
    }
    let nf = n as f64;
    let mx = x.iter().sum::<f64>() / nf;
    let my = y.iter().sum::<f64>() / nf;
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    if !(sxx > 0.0) {
        return None;
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let (slope_stderr, intercept_stderr) = if n > 2 {
        let rss: f64 = x.iter().zip(y).map(|(a, b)| (b - intercept - slope * a).powi(2)).sum();
        let s2 = rss / (nf - 2.0);
        ((s2 / sxx).sqrt(), (s2 * (1.0 / nf + mx * mx / sxx)).sqrt())
    } else {
        (0.0, 0.0)
    };
    Some(LineFit {
        slope,
        intercept,
        slope_stderr,
        intercept_stderr,
        points: n,
    })
}

/// How the stiffness fit chooses its range of strain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitRange {
    /// Lowest strain of the fit (after the soft start).
    pub start: f64,
    /// Highest strain; `None` for `fraction_of_peak` times the strain at sigma_max.
    pub end: Option<f64>,
    /// Fraction of the strain at sigma_max used when `end` is `None`.
    pub fraction_of_peak: f64,
}

/// The numbers of `summary.json` that come from the rows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Strain at the peak of `stress_sum`.
    pub eps_at_sigma_max: f64,
    /// Peak of `stress_sum`.
    pub sigma_max: f64,
    /// Strain at complete failure (first row with no spanning path or with
    /// the stress fallen to zero, see [`failure_row`]), or the last strain
    /// reached if the sample never failed.
    pub eps_max: f64,
    /// Whether the sample failed before the maximum strain.
    pub failed: bool,
    /// Stiffness: slope of `stress_sum` against strain over `fit_range`.
    pub stiffness: f64,
    /// Intercept of that fit (the stress offset).
    pub stiffness_intercept: f64,
    /// Standard error of the stiffness.
    pub stiffness_stderr: f64,
    /// Strain range [lo, hi] of the rows used in the fit.
    pub fit_range: [f64; 2],
    /// Rows used in the fit.
    pub fit_points: usize,
    /// Secant modulus of the first strain step, stress_sum / strain (the
    /// infinitesimal modulus, before any stiffening).
    pub initial_stiffness: f64,
    /// Mean of the instantaneous T* over all rows.
    pub t_star_mean: f64,
    /// Standard deviation of the instantaneous T* over all rows.
    pub t_star_std: f64,
    /// Mean of the window-averaged T* over all rows.
    pub t_star_window_mean: f64,
    /// Bonds broken at the end.
    pub broken_bonds: usize,
}

fn mean_std(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let n = v.clone().count() as f64;
    if n == 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let m = v.clone().sum::<f64>() / n;
    let var = v.map(|a| (a - m) * (a - m)).sum::<f64>() / n;
    (m, var.sqrt())
}

/// Index of the first row at which the sample has failed: no intact path
/// joins the clamps, or, once bonds have broken and past the peak,
/// `stress_sum <= stop_fraction * peak` (without the breaking condition the
/// stress oscillations of the first strain steps would pass for a failure).
pub fn failure_row(rows: &[Row], stop_fraction: f64) -> Option<usize> {
    let mut peak = f64::NEG_INFINITY;
    for (k, r) in rows.iter().enumerate() {
        if !r.connected {
            return Some(k);
        }
        let past_peak = peak > 0.0 && r.stress_sum < peak && r.broken_total > 0;
        if stop_fraction > 0.0 && past_peak && r.stress_sum <= stop_fraction * peak {
            return Some(k);
        }
        peak = peak.max(r.stress_sum);
    }
    None
}

/// Summarises the rows of a test; `None` without rows.
pub fn outcome(rows: &[Row], range: FitRange, stop_fraction: f64) -> Option<Outcome> {
    let first = rows.first()?;
    let peak = rows
        .iter()
        .fold(first, |best, r| if r.stress_sum > best.stress_sum { r } else { best });
    let broken = failure_row(rows, stop_fraction).map(|k| &rows[k]);
    let last = rows.last()?;
    let hi = range.end.unwrap_or(range.fraction_of_peak * peak.strain);
    let pick = |lo: f64, hi: f64| -> Vec<&Row> {
        rows.iter()
            .filter(|r| r.strain >= lo - 1e-12 && r.strain <= hi + 1e-12 && r.strain <= peak.strain)
            .collect()
    };
    let mut used = pick(range.start, hi);
    if used.len() < 3 {
        // Too few rows after the soft start: fit everything up to the peak.
        used = pick(0.0, peak.strain);
    }
    let xs: Vec<f64> = used.iter().map(|r| r.strain).collect();
    let ys: Vec<f64> = used.iter().map(|r| r.stress_sum).collect();
    let fit = fit_line(&xs, &ys);
    let (t_mean, t_std) = mean_std(rows.iter().map(|r| r.t_star));
    let (tw_mean, _) = mean_std(rows.iter().map(|r| r.t_star_mean));
    Some(Outcome {
        eps_at_sigma_max: peak.strain,
        sigma_max: peak.stress_sum,
        eps_max: broken.unwrap_or(last).strain,
        failed: broken.is_some(),
        stiffness: fit.map_or(f64::NAN, |f| f.slope),
        stiffness_intercept: fit.map_or(f64::NAN, |f| f.intercept),
        stiffness_stderr: fit.map_or(f64::NAN, |f| f.slope_stderr),
        fit_range: [
            xs.first().copied().unwrap_or(f64::NAN),
            xs.last().copied().unwrap_or(f64::NAN),
        ],
        fit_points: xs.len(),
        initial_stiffness: first.stress_sum / first.strain,
        t_star_mean: t_mean,
        t_star_std: t_std,
        t_star_window_mean: tw_mean,
        broken_bonds: last.broken_total,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_fit_recovers_slope_and_intercept() {
        let x: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let y: Vec<f64> = x.iter().map(|a| 2.5 * a - 0.25).collect();
        let f = fit_line(&x, &y).unwrap();
        // Exact data: only rounding, a few ulps of values near 25.
        assert!((f.slope - 2.5).abs() < 1e-12 && (f.intercept + 0.25).abs() < 1e-12);
        assert!(f.slope_stderr < 1e-12);
        assert!(fit_line(&[1.0, 1.0], &[0.0, 1.0]).is_none());
    }
}
