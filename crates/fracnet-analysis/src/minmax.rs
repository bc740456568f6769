//! The min-max method for the roughness exponent: windows of r points, each
//! with its least-squares line removed; <max - min> over the windows scales
//! as r^zeta. Windows slide by r/2. On 1024-point profiles it reads high by
//! about 0.05-0.12 (see the accuracy table in the README).

use super::fit::PowerLaw;
use crate::{Error, Result};
use serde::Serialize;

/// Smallest window, in points.
pub const MIN_WINDOW: usize = 4;

/// A min-max estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MinMaxResult {
    /// Roughness exponent.
    pub zeta: f64,
    /// Its standard error (from the fit).
    pub zeta_stderr: f64,
    /// The fit of <max - min> against the window width.
    pub fit: PowerLaw,
}

/// Mean over windows of width `r` (sliding by r/2) of the range of the
/// detrended profile.
pub fn mean_range(z: &[f64], r: usize) -> f64 {
    let step = (r / 2).max(1);
    let mut total = 0.0;
    let mut count = 0;
    let mut start = 0;
    let xm = (r - 1) as f64 / 2.0;
    let sxx: f64 = (0..r).map(|i| (i as f64 - xm).powi(2)).sum();
    while start + r <= z.len() {
        let w = &z[start..start + r];
        let zm = w.iter().sum::<f64>() / r as f64;
        let slope = w
            .iter()
            .enumerate()
            .map(|(i, v)| (i as f64 - xm) * (v - zm))
            .sum::<f64>()
            / sxx;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (i, v) in w.iter().enumerate() {
            let res = v - zm - slope * (i as f64 - xm);
            lo = lo.min(res);
            hi = hi.max(res);
        }
        total += hi - lo;
        count += 1;
        start += step;
    }
    total / count as f64
}

/// The min-max estimate for a profile sampled every `dx`, fitted over
/// window widths `r_min..=r_max` points (powers of two, default 16 .. n/4:
/// the smallest windows read far higher still, +0.2 at r = 4; under 256
/// points, 4 .. n/2).
pub fn estimate(z: &[f64], dx: f64, r_min: Option<usize>, r_max: Option<usize>) -> Result<MinMaxResult> {
    let n = z.len();
    if n < 2 * MIN_WINDOW {
        return Err(Error::Analysis(format!(
            "min-max needs at least {} points, the profile has {n}",
            2 * MIN_WINDOW
        )));
    }
    let mut widths = Vec::new();
    let mut r = MIN_WINDOW;
    while r <= n / 2 {
        widths.push(r);
        r *= 2;
    }
    let points: Vec<[f64; 2]> = widths.iter().map(|&r| [r as f64 * dx, mean_range(z, r)]).collect();
    // Short profiles (under 256 points) keep every window up to n/2.
    let (lo_default, hi_default) = if n >= 256 { (16, n / 4) } else { (MIN_WINDOW, n / 2) };
    let lo = r_min.unwrap_or(lo_default) as f64 * dx;
    let hi = r_max.unwrap_or(hi_default) as f64 * dx;
    let fit = PowerLaw::fit(points, lo, hi)
        .ok_or_else(|| {
            Error::Analysis("min-max: fewer than two window widths in the fit range, or a flat profile".into())
        })?
        .exponent("min-max")?;
    Ok(MinMaxResult {
        zeta: fit.slope,
        zeta_stderr: fit.slope_stderr,
        fit,
    })
}
