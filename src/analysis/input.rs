//! Reading profiles (`x,z`) and contours (`x,y`) from CSV files, with the
//! checks the estimators need.

use crate::error::{Error, Result};
use std::path::Path;

/// Reads two-column numeric CSV (a header line is allowed; `#` starts a
/// comment). Every value must be finite.
pub fn read_pairs(path: &Path) -> Result<Vec<[f64; 2]>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_pairs(&text, path)
}

/// Parses two-column CSV text; `path` names it in errors.
pub fn parse_pairs(text: &str, path: &Path) -> Result<Vec<[f64; 2]>> {
    let bad = |line: usize, m: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        message: m,
    };
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let l = raw.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let w: Vec<&str> = l.split(',').map(str::trim).collect();
        if w.len() < 2 {
            return Err(bad(k + 1, format!("expected two comma-separated columns, found `{l}`")));
        }
        match (w[0].parse::<f64>(), w[1].parse::<f64>()) {
            (Ok(a), Ok(b)) => {
                if !a.is_finite() || !b.is_finite() {
                    return Err(bad(k + 1, format!("`{l}` holds a value that is not a finite number")));
                }
                out.push([a, b]);
            }
            _ if out.is_empty() && w[0].parse::<f64>().is_err() && w[1].parse::<f64>().is_err() => {} // header
            _ => return Err(bad(k + 1, format!("`{l}` is not two numbers"))),
        }
    }
    if out.is_empty() {
        return Err(bad(1, "the file holds no data".into()));
    }
    Ok(out)
}

/// A profile z(x): strictly increasing x, at least `min_points` points.
pub fn profile(pairs: &[[f64; 2]], path: &Path, min_points: usize) -> Result<Vec<f64>> {
    if pairs.len() < min_points {
        return Err(Error::Analysis(format!(
            "{}: {} points, fewer than the {min_points} the smallest window needs",
            path.display(),
            pairs.len()
        )));
    }
    for (k, w) in pairs.windows(2).enumerate() {
        if !(w[1][0] > w[0][0]) {
            return Err(Error::Analysis(format!(
                "{}: x does not increase between data points {} and {} ({} then {})",
                path.display(),
                k + 1,
                k + 2,
                w[0][0],
                w[1][0]
            )));
        }
    }
    Ok(pairs.iter().map(|p| p[1]).collect())
}

/// Mean spacing of x in a profile.
pub fn spacing(pairs: &[[f64; 2]]) -> f64 {
    (pairs[pairs.len() - 1][0] - pairs[0][0]) / (pairs.len() - 1) as f64
}
