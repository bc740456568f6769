//! The average mass method for the fractal dimension of a contour: for each
//! contour point, N(r) = the number of contour points within distance r
//! (itself included); <N(r)> over all centres scales as r^D.
//!
//! Neighbours are found with a cell list of cell size r_max, so the cost is
//! the number of pairs closer than r_max, not n^2.

use super::fit::PowerLaw;
use crate::{Error, Result};
use serde::Serialize;
use std::collections::HashMap;

/// An average-mass estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MassResult {
    /// Fractal dimension.
    pub dimension: f64,
    /// Its standard error (from the fit).
    pub dimension_stderr: f64,
    /// Points of the contour.
    pub points: usize,
    /// The fit of <N(r)> against r.
    pub fit: PowerLaw,
}

/// Median distance from each point to its nearest other point (on a sample
/// of up to 2000 centres).
pub fn typical_spacing(pts: &[[f64; 2]]) -> f64 {
    let step = (pts.len() / 2000).max(1);
    let mut d: Vec<f64> = (0..pts.len())
        .step_by(step)
        .map(|i| {
            // Neighbours in index order are the nearest along an ordered contour.
            let near = [i.wrapping_sub(1), i + 1];
            near.iter()
                .filter(|&&j| j < pts.len())
                .map(|&j| (pts[i][0] - pts[j][0]).hypot(pts[i][1] - pts[j][1]))
                .filter(|&v| v > 0.0)
                .fold(f64::INFINITY, f64::min)
        })
        .filter(|v| v.is_finite())
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
}

/// <N(r)> for each radius (ascending).
pub fn mean_mass(pts: &[[f64; 2]], radii: &[f64]) -> Vec<f64> {
    let rmax = *radii.last().expect("at least one radius");
    let cell = |p: &[f64; 2]| ((p[0] / rmax).floor() as i64, (p[1] / rmax).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in pts.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i);
    }
    let r2: Vec<f64> = radii.iter().map(|r| r * r).collect();
    let mut counts = vec![0u64; radii.len()];
    for p in pts {
        let (cx, cy) = cell(p);
        for dx in -1..=1 {
            for dy in -1..=1 {
                let Some(list) = grid.get(&(cx + dx, cy + dy)) else {
                    continue;
                };
                for &j in list {
                    let q = &pts[j];
                    let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                    // radii ascend: count d2 <= r^2 for each.
                    let first = r2.partition_point(|&r| r < d2);
                    for c in counts[first..].iter_mut() {
                        *c += 1;
                    }
                }
            }
        }
    }
    counts.iter().map(|&c| c as f64 / pts.len() as f64).collect()
}

/// The average-mass dimension over radii from `r_min` to `r_max` (default:
/// 3 typical spacings to a fifth of the contour's extent), 16 log-spaced radii.
pub fn estimate(pts: &[[f64; 2]], r_min: Option<f64>, r_max: Option<f64>) -> Result<MassResult> {
    if pts.len() < 10 {
        return Err(Error::Analysis(format!(
            "the average mass method needs at least 10 contour points, not {}",
            pts.len()
        )));
    }
    let (x0, x1, y0, y1) = pts.iter().fold(
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY),
        |a, p| (a.0.min(p[0]), a.1.max(p[0]), a.2.min(p[1]), a.3.max(p[1])),
    );
    let extent = (x1 - x0).hypot(y1 - y0);
    let lo = r_min.unwrap_or(3.0 * typical_spacing(pts));
    let hi = r_max.unwrap_or(extent / 5.0);
    if !(lo > 0.0 && hi > lo) {
        return Err(Error::Analysis(format!(
            "the average mass radii {lo}..{hi} are not an increasing positive range"
        )));
    }
    let k = 16;
    let radii: Vec<f64> = (0..k).map(|i| lo * (hi / lo).powf(i as f64 / (k - 1) as f64)).collect();
    let m = mean_mass(pts, &radii);
    let points = radii.iter().zip(&m).map(|(r, n)| [*r, *n]).collect();
    let fit =
        PowerLaw::fit(points, lo, hi).ok_or_else(|| Error::Analysis("average mass: degenerate contour".into()))?;
    Ok(MassResult {
        dimension: fit.slope,
        dimension_stderr: fit.slope_stderr,
        points: pts.len(),
        fit,
    })
}
