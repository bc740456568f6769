//! The two sides of a cavity across the load (the paper's Fig. 10, its
//! stage 3): the contour cut into its upper and lower walls, each a profile
//! y(x), their roughness by AWC and their dimension by average mass.
//!
//! The load pulls along y, so the walls normal to it are the contour's
//! highest and lowest points in each column: the contour's points are put
//! into bins of width `dx` along x (the lattice's column spacing), and a
//! bin's largest y is the upper side's height there, its smallest the lower
//! side's. The bins between the contour's ends that hold no point (a wall
//! steeper than a column) take the height interpolated between their
//! neighbours. A side is the bins from the contour's leftmost to its
//! rightmost point: its AWC exponent is fitted at the scales
//! [`SIDE_LEVELS`] (2^3 to 2^6 columns: 6.9 to 55 spacings on the
//! triangular lattice, the paper's 6-50), its average-mass dimension over
//! the points that are the bins' extremes.

use crate::awc::{self, Awc};
use crate::mass;
use serde::Serialize;

/// The AWC levels of a side's fit, [j_min, j_max]: 2^3 to 2^6 columns.
pub const SIDE_LEVELS: [usize; 2] = [3, 6];

/// One side of a cavity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Side {
    /// Heights, one per column from the leftmost to the rightmost.
    pub heights: Vec<f64>,
    /// The contour's points that are a column's extreme (x, y).
    pub points: Vec<[f64; 2]>,
}

/// The upper and lower sides of `contour` in columns `dx` wide; `None`
/// for a contour spanning fewer than two columns.
pub fn sides(contour: &[[f64; 2]], dx: f64) -> Option<[Side; 2]> {
    let x0 = contour.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let x1 = contour.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max);
    if !(dx > 0.0 && x1 - x0 >= dx) {
        return None;
    }
    let column = |x: f64| ((x - x0) / dx).round() as usize;
    let n = column(x1) + 1;
    // Per column: the highest and the lowest point.
    let mut top: Vec<Option<[f64; 2]>> = vec![None; n];
    let mut bottom: Vec<Option<[f64; 2]>> = vec![None; n];
    for &p in contour {
        let k = column(p[0]);
        if top[k].is_none_or(|t| p[1] > t[1]) {
            top[k] = Some(p);
        }
        if bottom[k].is_none_or(|b| p[1] < b[1]) {
            bottom[k] = Some(p);
        }
    }
    let side = |ext: &[Option<[f64; 2]>]| {
        let known: Vec<(usize, f64)> = ext
            .iter()
            .enumerate()
            .filter_map(|(k, p)| p.map(|p| (k, p[1])))
            .collect();
        let mut heights = vec![0.0; n];
        for w in known.windows(2) {
            let ((ka, ya), (kb, yb)) = (w[0], w[1]);
            for (k, h) in heights.iter_mut().enumerate().take(kb + 1).skip(ka) {
                *h = ya + (yb - ya) * (k - ka) as f64 / (kb - ka) as f64;
            }
        }
        Side {
            heights,
            points: ext.iter().flatten().copied().collect(),
        }
    };
    Some([side(&top), side(&bottom)])
}

/// A side's measures.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SideMeasure {
    /// Columns of the side.
    pub columns: usize,
    /// AWC exponent over [`SIDE_LEVELS`] (`None`: the side is too short,
    /// under 2^7 columns, or flat).
    pub zeta: Option<f64>,
    /// Average-mass dimension of its points (`None` under ten points).
    pub dimension: Option<f64>,
}

impl SideMeasure {
    /// The measures of `side`, its columns `dx` apart.
    pub fn of(side: &Side, dx: f64) -> SideMeasure {
        let opts = Awc {
            j_min: SIDE_LEVELS[0],
            j_max: Some(SIDE_LEVELS[1]),
            ..Awc::default()
        };
        // The fit's coarsest level must be below the profile's last one:
        // 2^7 columns at least.
        let long_enough = side.heights.len() >= 1 << (SIDE_LEVELS[1] + 1);
        SideMeasure {
            columns: side.heights.len(),
            zeta: long_enough
                .then(|| awc::estimate(&side.heights, dx, &opts).ok().map(|r| r.zeta))
                .flatten(),
            dimension: mass::estimate(&side.points, None, None).ok().map(|m| m.dimension),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::fbm;

    /// A closed contour: `upper` and `lower` (heights per column, `dx`
    /// apart) joined at their ends by vertical walls of points one apart.
    fn contour(upper: &[f64], lower: &[f64], dx: f64) -> Vec<[f64; 2]> {
        let mut c: Vec<[f64; 2]> = upper.iter().enumerate().map(|(k, &y)| [k as f64 * dx, y]).collect();
        let end = (upper.len() - 1) as f64 * dx;
        let (hi, lo) = (upper[upper.len() - 1], lower[lower.len() - 1]);
        let mut y = hi - 1.0;
        while y > lo {
            c.push([end, y]);
            y -= 1.0;
        }
        c.extend(lower.iter().enumerate().rev().map(|(k, &y)| [k as f64 * dx, y]));
        let (hi, lo) = (upper[0], lower[0]);
        let mut y = lo + 1.0;
        while y < hi {
            c.push([0.0, y]);
            y += 1.0;
        }
        c
    }

    #[test]
    fn the_sides_of_a_contour_are_its_walls_and_their_exponents_the_walls() {
        let dx = 3f64.sqrt() / 2.0;
        let n = 256;
        for seed in 1..=5 {
            let upper: Vec<f64> = fbm(n, 0.6, seed).iter().map(|v| 40.0 + v).collect();
            let lower: Vec<f64> = fbm(n, 0.6, seed + 100).iter().map(|v| -40.0 + v).collect();
            let [top, bottom] = sides(&contour(&upper, &lower, dx), dx).unwrap();
            // The walls' own points and their ends' vertical runs: the
            // highest and lowest of each column are the walls' heights.
            assert_eq!(top.heights, upper, "seed {seed}");
            assert_eq!(bottom.heights, lower, "seed {seed}");
            let direct = awc::estimate(
                &upper,
                dx,
                &Awc {
                    j_min: SIDE_LEVELS[0],
                    j_max: Some(SIDE_LEVELS[1]),
                    ..Awc::default()
                },
            )
            .unwrap()
            .zeta;
            let m = SideMeasure::of(&top, dx);
            assert_eq!(m.zeta, Some(direct), "seed {seed}");
            // Over the default radii (three point spacings to a fifth of
            // the extent) a self-affine side whose topothesy is under the
            // spacing reads D = 1, the paper's point (measured 1.01-1.04).
            let d = m.dimension.unwrap();
            eprintln!("seed {seed}: zeta {direct:.3}, D {d:.3}");
            assert!((0.95..1.15).contains(&d), "seed {seed}: D {d}");
        }
    }

    #[test]
    fn a_column_without_points_takes_the_height_between_its_neighbours() {
        let pts = [[0.0, 1.0], [0.0, -1.0], [2.0, 3.0], [2.0, -3.0]];
        let [top, bottom] = sides(&pts, 1.0).unwrap();
        assert_eq!(top.heights, vec![1.0, 2.0, 3.0]);
        assert_eq!(bottom.heights, vec![-1.0, -2.0, -3.0]);
        assert_eq!(top.points.len(), 2);
        assert!(
            sides(&[[0.0, 0.0], [0.1, 1.0]], 1.0).is_none(),
            "one column has no sides"
        );
    }

    #[test]
    fn a_short_side_has_no_exponent() {
        let side = Side {
            heights: fbm(100, 0.6, 3),
            points: (0..100).map(|k| [k as f64, 0.0]).collect(),
        };
        let m = SideMeasure::of(&side, 1.0);
        assert_eq!(m.zeta, None, "100 columns are under 2^7");
        // A straight row of points: D = 1 but for its ends, where a circle
        // holds fewer points, up to radii of a fifth of the row (measured
        // 0.94).
        let d = m.dimension.unwrap();
        assert!((d - 1.0).abs() < 0.1, "D of a line: {d}");
    }
}
