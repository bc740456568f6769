//! Where a method's power law starts: the lower cut-off of the scaling
//! domain of an AWC or min-max curve (the paper: the two methods' lower
//! cut-offs differ on its profiles, which it puts down to overhangs).
//!
//! The cut-off is the smallest scale from which every measured point, up to
//! the top of the method's fit, lies within [`TOLERANCE`] decades of the
//! fitted line: the points are walked down from the fit's largest scale and
//! the walk stops at the first one off the line. The scales are dyadic (AWC
//! 2, 4, 8 ... points, min-max 4, 8, 16 ...), so a cut-off is known to a
//! factor of two, and each method has a floor of its own: min-max reads high
//! in small windows, AWC's finest level is off the line too. So a cut-off is
//! read against the same method's on fractional Brownian motion of the
//! profile's length ([`fbm_cutoffs`]): the methods' own difference there is
//! what a profile without overhangs shows.

use crate::awc::{self, Awc};
use crate::fit::PowerLaw;
use crate::minmax;
use crate::synthetic::fbm;

/// Largest distance of a point from the fitted line, in decades, for it to
/// be on the power law: 0.1 (a factor 1.26), above the scatter of the
/// points of one profile of 1024 points of fractional Brownian motion about
/// their own fit (the tests).
pub const TOLERANCE: f64 = 0.1;

/// The lower cut-off of `fit` (the x of its points): the smallest scale from
/// which every point up to the fit's largest scale lies within `tol`
/// decades of the fitted line.
pub fn lower_cutoff(fit: &PowerLaw, tol: f64) -> f64 {
    let mut pts: Vec<[f64; 2]> = fit
        .points
        .iter()
        .copied()
        .filter(|p| p[0] > 0.0 && p[1] > 0.0 && p[0] <= fit.range[1] * (1.0 + 1e-12))
        .collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let off = |p: &[f64; 2]| (p[1].log10() - (fit.intercept + fit.slope * p[0].log10())).abs();
    let mut cut = fit.range[1];
    for p in pts.iter().rev() {
        if off(p) > tol {
            break;
        }
        cut = p[0];
    }
    cut
}

/// (AWC, min-max) cut-offs, in points, of `seeds` profiles of `n` points of
/// fractional Brownian motion with Hurst exponent `h`, each method at its
/// default fit (seeds 1 to `seeds`; a method that cannot fit the length is
/// left out of that pair).
pub fn fbm_cutoffs(n: usize, h: f64, seeds: u64) -> Vec<[f64; 2]> {
    (1..=seeds)
        .filter_map(|seed| {
            let z = fbm(n, h, seed);
            let a = awc::estimate(&z, 1.0, &Awc::default()).ok()?;
            let m = minmax::estimate(&z, 1.0, None, None).ok()?;
            Some([lower_cutoff(&a.fit, TOLERANCE), lower_cutoff(&m.fit, TOLERANCE)])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Mean of log2 of the values.
    fn octaves(v: impl Iterator<Item = f64>) -> f64 {
        let v: Vec<f64> = v.map(f64::log2).collect();
        v.iter().sum::<f64>() / v.len() as f64
    }

    #[test]
    fn a_power_law_holds_from_its_smallest_scale_and_a_bent_one_from_the_bend() {
        let line: Vec<[f64; 2]> = (0..8)
            .map(|j| [2f64.powi(j), 3.0 * 2f64.powf(0.6 * j as f64)])
            .collect();
        let fit = PowerLaw::fit(line.clone(), 4.0, 128.0).unwrap();
        assert_eq!(lower_cutoff(&fit, TOLERANCE), 1.0);
        // Below 8 the curve flattens to a floor: twice as high at 1.
        let bent: Vec<[f64; 2]> = line
            .iter()
            .map(|p| {
                [
                    p[0],
                    if p[0] < 8.0 {
                        p[1] * 8f64.powf(0.6) / p[0].powf(0.6)
                    } else {
                        p[1]
                    },
                ]
            })
            .collect();
        let fit = PowerLaw::fit(bent, 8.0, 128.0).unwrap();
        assert_eq!(lower_cutoff(&fit, TOLERANCE), 8.0);
    }

    #[test]
    fn on_fractional_brownian_motion_each_method_reaches_its_floor_and_noise_parts_them() {
        let (n, h) = (1024, 0.6);
        let clean = fbm_cutoffs(n, h, 20);
        let (awc0, mm0) = (octaves(clean.iter().map(|c| c[0])), octaves(clean.iter().map(|c| c[1])));
        eprintln!("fBm: AWC cut-off 2^{awc0:.2}, min-max 2^{mm0:.2} points");
        // AWC's smallest scale is 2 points, min-max's 4; on fBm each
        // follows its law down to a few points, min-max from larger windows
        // (its small ones read high): the methods' own floors (measured
        // 2^2.35 and 2^3.20 over 20 seeds).
        assert!(awc0 <= 3.0, "AWC on fBm: 2^{awc0}");
        assert!(mm0 <= 4.0, "min-max on fBm: 2^{mm0}");
        // White noise of standard deviation 3 over fBm of unit steps
        // dominates below the lag where r^h = 3 sqrt 2 (11 points). AWC's
        // law then starts higher (measured 2^5.60: the noise also tilts the
        // fit); min-max's does not move (2^2.80): its fit takes the noise
        // into a lower slope. So disorder at small scales parts the two
        // methods' cut-offs, as the paper saw.
        let noisy: Vec<[f64; 2]> = (1..=20)
            .filter_map(|seed| {
                let mut z = fbm(n, h, seed);
                let w = fbm(n + 1, 0.5, seed + 1000);
                for (k, v) in z.iter_mut().enumerate() {
                    *v += 3.0 * (w[k + 1] - w[k]);
                }
                let a = awc::estimate(&z, 1.0, &Awc::default()).ok()?;
                let m = minmax::estimate(&z, 1.0, None, None).ok()?;
                Some([lower_cutoff(&a.fit, TOLERANCE), lower_cutoff(&m.fit, TOLERANCE)])
            })
            .collect();
        let (awc1, mm1) = (octaves(noisy.iter().map(|c| c[0])), octaves(noisy.iter().map(|c| c[1])));
        eprintln!("fBm + noise: AWC cut-off 2^{awc1:.2}, min-max 2^{mm1:.2} points");
        assert!(awc1 >= awc0 + 2.0, "AWC: 2^{awc0} clean, 2^{awc1} noisy");
        assert!((mm1 - mm0).abs() <= 1.0, "min-max: 2^{mm0} clean, 2^{mm1} noisy");
    }
}
