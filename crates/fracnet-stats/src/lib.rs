//! Mean, standard deviation and standard error of the mean, in one place,
//! with one convention: the standard deviation is the sample one (divided by
//! n - 1), and from fewer than two values neither it nor the standard error
//! can be known, so both are NaN (never 0, which would claim an exact mean).
//! No value: all NaN. Values that are not finite are left out first.
//!
//! And the least-squares line with its standard errors ([`fit_line`]), which
//! the stiffness fit and the analysis's power laws share.

/// The statistics of a set of values.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Summary {
    /// Finite values counted.
    pub n: usize,
    /// Their mean (NaN when none).
    pub mean: f64,
    /// Sample standard deviation (NaN with fewer than two).
    pub std: f64,
    /// Standard error of the mean, std / sqrt(n) (NaN with fewer than two).
    pub stderr: f64,
}

impl Summary {
    /// The statistics of the finite ones of `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Summary {
        let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let n = v.len();
        let mean = if n == 0 {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / n as f64
        };
        let std = if n < 2 {
            f64::NAN
        } else {
            (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        };
        Summary {
            n,
            mean,
            std,
            stderr: std / (n as f64).sqrt(),
        }
    }

    /// Whether the spread is known (two values or more).
    pub fn has_spread(&self) -> bool {
        self.n >= 2
    }
}

/// A least-squares line `y = slope x + intercept` with its standard errors.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_convention_for_none_one_and_many_values() {
        let none = Summary::of([]);
        assert_eq!(none.n, 0);
        assert!(none.mean.is_nan() && none.std.is_nan() && none.stderr.is_nan());
        let one = Summary::of([2.5]);
        assert_eq!((one.n, one.mean), (1, 2.5));
        assert!(one.std.is_nan() && one.stderr.is_nan() && !one.has_spread());
        // 1, 2, 3, 4: mean 2.5, sample variance 5/3.
        let four = Summary::of([1.0, 2.0, f64::NAN, 3.0, 4.0]);
        assert_eq!(four.n, 4);
        assert_eq!(four.mean, 2.5);
        assert!((four.std - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((four.stderr - (5.0f64 / 12.0).sqrt()).abs() < 1e-15);
    }
}
