//! The crossover length of a crack profile: the scale above which it stops
//! being self-affine (the paper: ~100 spacings at T* = 8, larger at T* = 80).
//!
//! The min-max mean range <max - min>(r) is measured at four window widths
//! per octave, from 8 points (below, the range reads high: see
//! [`minmax`](super::minmax)) to a quarter of the profile (over it, too few
//! windows: fractional Brownian motion itself bends there). A continuous broken line
//! in log-log coordinates (slope `below` under a breakpoint, slope `above`
//! over it) is fitted by least squares for every breakpoint on a fine grid
//! between the third-smallest and third-largest width; the best one is the
//! crossover when the slope over it is less than [`BEND`] times the slope
//! under it (a bend towards saturation, not scatter about one power law).
//! Otherwise the profile is self-affine over every width measured and the
//! crossover lies beyond a quarter of its length.
//!
//! Measured on 1024-point profiles (the tests): fractional Brownian motion
//! (no crossover; h = 0.4, 0.6, 0.8, ten seeds each) gives slope ratios
//! 0.63-1.07; profiles with a built-in crossover xi = 8 and 16 give
//! 0.32-0.53, with the breakpoint at 2.6-5 xi, and xi = 32 gives 0.48-0.68
//! (one in five missed), the breakpoint at 1.5-2.6 xi. So the estimate is
//! the scale of the bend to a factor of about 3, found when it lies under a
//! tenth of the profile.

use super::minmax::mean_range;
use crate::{Error, Result};
use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

/// Smallest window, in points.
pub const MIN_WINDOW: usize = 8;

/// Window widths per octave.
pub const PER_OCTAVE: f64 = 4.0;

/// Largest ratio of the slope over the break to the slope under it for the
/// break to count as a crossover: under the 0.63 that fractional Brownian
/// motion reached at least (see the module doc).
pub const BEND: f64 = 0.6;

/// A crossover estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Crossover {
    /// The crossover length (units of the sampling step times `dx`), or
    /// `None` when the profile is self-affine over every width measured.
    pub length: Option<f64>,
    /// The best breakpoint of the broken line, crossover or not.
    pub breakpoint: f64,
    /// Log-log slope under the breakpoint (the roughness exponent there).
    pub slope_below: f64,
    /// Log-log slope over it.
    pub slope_above: f64,
    /// The largest window width measured (a quarter of the profile).
    pub largest_width: f64,
    /// (width, mean range) at every width measured.
    pub points: Vec<[f64; 2]>,
}

/// The window widths: four per octave from [`MIN_WINDOW`] to n / 4, rounded, without repeats.
fn widths(n: usize) -> Vec<usize> {
    let mut w = Vec::new();
    let mut k = 0.0;
    loop {
        let r = (MIN_WINDOW as f64 * 2f64.powf(k / PER_OCTAVE)).round() as usize;
        if r > n / 4 {
            return w;
        }
        if w.last() != Some(&r) {
            w.push(r);
        }
        k += 1.0;
    }
}

/// Least squares of y = a + s1 min(x - b, 0) + s2 max(x - b, 0): (a, s1, s2) and the residual sum.
fn broken_line(x: &[f64], y: &[f64], b: f64) -> Option<(Vector3<f64>, f64)> {
    let mut ata = Matrix3::zeros();
    let mut aty = Vector3::zeros();
    let row = |xi: f64| Vector3::new(1.0, (xi - b).min(0.0), (xi - b).max(0.0));
    for (&xi, &yi) in x.iter().zip(y) {
        let r = row(xi);
        ata += r * r.transpose();
        aty += r * yi;
    }
    let p = ata.cholesky()?.solve(&aty);
    let sse = x.iter().zip(y).map(|(&xi, &yi)| (yi - row(xi).dot(&p)).powi(2)).sum();
    Some((p, sse))
}

/// The crossover of profile `z` sampled every `dx`.
pub fn estimate(z: &[f64], dx: f64) -> Result<Crossover> {
    let w = widths(z.len());
    // Three widths on each side of any breakpoint, and two octaves in all.
    if w.len() < 2 * 3 + 2 {
        return Err(Error::Analysis(format!(
            "crossover: a profile of {} points gives {} window widths from {MIN_WINDOW} to a quarter of its length; {} are needed",
            z.len(),
            w.len(),
            2 * 3 + 2
        )));
    }
    let points: Vec<[f64; 2]> = w.iter().map(|&r| [r as f64 * dx, mean_range(z, r)]).collect();
    if points.iter().any(|p| !(p[1] > 0.0)) {
        return Err(Error::Analysis("crossover: a window of the profile is flat".into()));
    }
    let x: Vec<f64> = points.iter().map(|p| p[0].log10()).collect();
    let y: Vec<f64> = points.iter().map(|p| p[1].log10()).collect();
    let (lo, hi) = (x[2], x[x.len() - 3]);
    // 200 breakpoints over the range: finer than the widths (13 per decade at four per octave).
    let mut best: Option<(f64, Vector3<f64>, f64)> = None;
    for k in 0..=200 {
        let b = lo + (hi - lo) * k as f64 / 200.0;
        if let Some((p, sse)) = broken_line(&x, &y, b) {
            if best.as_ref().is_none_or(|&(_, _, s)| sse < s) {
                best = Some((b, p, sse));
            }
        }
    }
    let (b, p, _) = best.ok_or_else(|| Error::Analysis("crossover: the broken-line fit is singular".into()))?;
    let (below, above) = (p[1], p[2]);
    let bend = below > 0.0 && above < BEND * below;
    Ok(Crossover {
        length: bend.then(|| 10f64.powf(b)),
        breakpoint: 10f64.powf(b),
        slope_below: below,
        slope_above: above,
        largest_width: points.last().expect("eight widths")[0],
        points,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::fbm;

    /// A profile self-affine (exponent `h`) at scales under `xi` and
    /// saturated over it: z(x) = B(x + xi) - B(x) for a fractional Brownian
    /// motion B, whose increments over r << xi are B's and whose width stops
    /// growing for r >> xi.
    fn saturating(n: usize, h: f64, xi: usize, seed: u64) -> Vec<f64> {
        let b = fbm(n + xi, h, seed);
        (0..n).map(|i| b[i + xi] - b[i]).collect()
    }

    #[test]
    fn the_crossover_grows_with_the_built_in_one() {
        // Built-in crossovers 8, 16, 32 spacings on 1024 points, five profiles each.
        let breakpoints = |xi: usize| {
            let found: Vec<Crossover> = (0..5)
                .map(|s| estimate(&saturating(1024, 0.6, xi, s), 1.0).unwrap())
                .collect();
            // Four of five bends found at least (xi = 32 misses one: its bend is near the largest widths).
            assert!(
                found.iter().filter(|c| c.length.is_some()).count() >= 4,
                "xi {xi}: {found:?}"
            );
            let mut v: Vec<f64> = found.iter().map(|c| c.breakpoint).collect();
            v.sort_by(f64::total_cmp);
            v[2]
        };
        let (a, b, c) = (breakpoints(8), breakpoints(16), breakpoints(32));
        // Doubling xi doubles the median breakpoint, to within the scatter of
        // five profiles (a factor 1.6 between profiles of one xi).
        for (lo, hi) in [(a, b), (b, c)] {
            assert!(hi / lo > 1.3 && hi / lo < 3.0, "{a} {b} {c}");
        }
    }

    #[test]
    fn fractional_brownian_motion_has_no_crossover() {
        for h in [0.4, 0.6, 0.8] {
            for seed in 0..10 {
                let c = estimate(&fbm(1024, h, seed), 1.0).unwrap();
                assert!(c.length.is_none(), "h {h} seed {seed}: {c:?}");
            }
        }
    }

    #[test]
    fn a_short_profile_is_refused_with_its_length() {
        let e = estimate(&fbm(40, 0.6, 1), 1.0).unwrap_err().to_string();
        assert!(e.contains("40 points"), "{e}");
    }
}
