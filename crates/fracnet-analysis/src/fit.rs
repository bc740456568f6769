//! Power-law fits in log-log coordinates, with their data.

use fracnet_stats::fit_line;
use serde::Serialize;

/// A straight-line fit of log10 y against log10 x over a chosen range.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PowerLaw {
    /// Slope of log10 y against log10 x.
    pub slope: f64,
    /// Its standard error.
    pub slope_stderr: f64,
    /// Intercept (log10 y at x = 1).
    pub intercept: f64,
    /// Range of x used, [lo, hi].
    pub range: [f64; 2],
    /// All (x, y) points, used or not.
    pub points: Vec<[f64; 2]>,
    /// Which points entered the fit.
    pub used: Vec<bool>,
}

impl PowerLaw {
    /// Fits the points with `lo <= x <= hi` and y > 0; `None` with fewer than two.
    pub fn fit(points: Vec<[f64; 2]>, lo: f64, hi: f64) -> Option<PowerLaw> {
        let used: Vec<bool> = points
            .iter()
            .map(|p| p[0] >= lo * (1.0 - 1e-12) && p[0] <= hi * (1.0 + 1e-12) && p[1] > 0.0 && p[0] > 0.0)
            .collect();
        let (lx, ly): (Vec<f64>, Vec<f64>) = points
            .iter()
            .zip(&used)
            .filter(|(_, &u)| u)
            .map(|(p, _)| (p[0].log10(), p[1].log10()))
            .unzip();
        let f = fit_line(&lx, &ly)?;
        let xs: Vec<f64> = points
            .iter()
            .zip(&used)
            .filter(|(_, &u)| u)
            .map(|(p, _)| p[0])
            .collect();
        Some(PowerLaw {
            slope: f.slope,
            slope_stderr: f.slope_stderr,
            intercept: f.intercept,
            range: [xs[0], *xs.last().expect("two points")],
            points,
            used,
        })
    }

    /// The fit as an exponent of `what`, or an error saying why it is not
    /// one: fewer than [`MIN_SCALES`] scales, or scales spanning less than a
    /// factor [`MIN_SPAN`].
    pub fn exponent(self, what: &str) -> crate::Result<PowerLaw> {
        let scales = self.used.iter().filter(|&&u| u).count();
        let span = self.range[1] / self.range[0];
        if scales < MIN_SCALES || !(span >= MIN_SPAN * (1.0 - 1e-12)) {
            return Err(crate::Error::Analysis(format!(
                "{what}: the profile is too short for an exponent ({scales} scales over a factor {span:.1}; at least {MIN_SCALES} over a factor {MIN_SPAN} are needed)"
            )));
        }
        Ok(self)
    }
}

/// Fewest scales a fit needs before its slope is called an exponent.
pub const MIN_SCALES: usize = 4;
/// Smallest ratio of the largest to the smallest scale of such a fit (four
/// dyadic scales: 2^3, close to a decade).
pub const MIN_SPAN: f64 = 8.0;
