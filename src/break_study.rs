//! Where the sample breaks (`fracnet break-study`, `docs/break_study.md`):
//! which loading, under which reading of the paper's strain and stress,
//! cracks the paper's lattice from its notch, and how close that comes to
//! Table 1.
//!
//! Each [`Candidate`] is a loading (clamp jumps, affine steps, the ramp, with
//! or without damped rows next to the clamps, with or without grips) and a
//! [`Convention`]: under `per-clamp` the paper's de = 0.000725 is a real step
//! of 0.00145. One run per (candidate, porosity) on the full lattice, to
//! failure, is a plain `fracnet run` directory; [`measure`] reads it.
//!
//! The rule that chooses among them is fixed before any run is looked at
//! ([`passes`], [`distance`]):
//! (a) in every run at most 5% of all broken bonds, and of the first tenth,
//!     join a clamp row or the row next to it (with grips: a clamp row, its
//!     grip rows or the row next to them), and the sample fails (by
//!     connectivity or fallen stress) before twice the paper's eps_max in
//!     the candidate's convention;
//! (b) then the smallest mean |ln(fracnet / paper)| over the paper's eps at
//!     sigma_max, sigma_max and eps_max of every cell run, and the
//!     stiffnesses.

use crate::analysis::break_sites::{median_tip_distance, read_pairs, BreakSites};
use crate::error::{Error, Result};
use crate::lattice::Triangular;
use crate::protocol::Convention;
use crate::reproduce::{Cell, CELLS};
use serde::Serialize;
use std::path::Path;

pub use crate::loadings::{candidate, Candidate, CANDIDATES};

/// What one run of the study measured.
#[derive(Clone, Debug, Serialize)]
pub struct RunMetrics {
    /// Porosity c.
    pub c: f64,
    /// MD steps per strain step.
    pub n: u64,
    /// The real strain step.
    pub increment: f64,
    /// Where the bonds broke.
    pub sites: BreakSites,
    /// Median distance of the first tenth of the broken bonds (their
    /// midpoints, reference positions) to the notch tip, in spacings.
    pub first_tenth_notch_distance: f64,
    /// Whether the run failed (connectivity or fallen stress) before its max_strain.
    pub failed: bool,
    /// How it ended.
    pub stop_reason: String,
    /// Strain at sigma_max.
    pub eps_at_sigma_max: f64,
    /// sigma_max (`stress_sum_mean`).
    pub sigma_max: f64,
    /// Strain at the end.
    pub eps_max: f64,
    /// Bonds broken.
    pub broken_bonds: f64,
    /// Stiffness of the linear part.
    pub stiffness: f64,
    /// T* (window means): the mean over the test, the mean over the strain
    /// steps before the first bond broke, and the largest.
    pub t_star: [f64; 3],
}

/// Reads the finished run in `dir` of a lattice `lat` with notch side `notch_side`.
pub fn measure(dir: &Path, lat: &Triangular, notch_side: usize) -> Result<RunMetrics> {
    let text = std::fs::read_to_string(dir.join("summary.json")).map_err(|e| {
        Error::Analysis(format!(
            "{}: no summary.json ({e}): the run has not finished",
            dir.display()
        ))
    })?;
    let s: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::Analysis(format!("{}/summary.json: {e}", dir.display())))?;
    let num = |k: &str| s.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
    let cfg = crate::config::Config::from_file(&dir.join("config.toml"))?;
    let pairs = read_pairs(&dir.join("breaks.csv"), lat)?;
    let sites = BreakSites::with_grips(lat, &pairs, cfg.lattice.grip_rows);
    let median = median_tip_distance(lat, &pairs, sites.first, notch_side);
    let t = read_t_star(&dir.join("steps.csv"))?;
    let stop = s.get("stop_reason").and_then(|v| v.as_str()).unwrap_or("").to_string();
    Ok(RunMetrics {
        c: cfg.lattice.porosity,
        n: cfg.strain.steps_between,
        increment: cfg.strain.increment,
        sites,
        first_tenth_notch_distance: median,
        failed: s.get("failed").and_then(|v| v.as_bool()).unwrap_or(false),
        stop_reason: stop,
        eps_at_sigma_max: num("eps_at_sigma_max"),
        sigma_max: num("sigma_max"),
        eps_max: num("eps_max"),
        broken_bonds: num("broken_bonds"),
        stiffness: num("stiffness"),
        t_star: t,
    })
}

fn read_t_star(path: &Path) -> Result<[f64; 3]> {
    let bad = |e: csv::Error| Error::Analysis(format!("{}: {e}", path.display()));
    let mut r = csv::Reader::from_path(path).map_err(bad)?;
    let headers = r.headers().map_err(bad)?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| Error::Analysis(format!("{}: no {name} column", path.display())))
    };
    let (t_col, b_col) = (col("t_star_mean")?, col("broken_total")?);
    let (mut all, mut intact) = (Vec::new(), Vec::new());
    for rec in r.records() {
        let rec = rec.map_err(bad)?;
        let num = |k: usize| rec.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
        all.push(num(t_col));
        if num(b_col) == 0.0 {
            intact.push(num(t_col));
        }
    }
    let mean = |v: &[f64]| crate::statistics::Summary::of(v.iter().copied()).mean;
    let hi = all.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Ok([mean(&all), mean(&intact), hi])
}

/// The cell of Table 1 a run stands for: its porosity and N (the hot N
/// 1e5 at dt 0.01, i.e. N dt = 1000; the cold one N dt = 10 000).
pub fn cell_of(m: &RunMetrics, dt: f64) -> Option<&'static Cell> {
    let time = m.n as f64 * dt;
    CELLS
        .iter()
        .find(|c| c.c == m.c && (c.n as f64 * 0.01 - time).abs() < 1e-6 * time)
}

/// Most broken bonds, over all and over the first tenth, that may join a
/// clamp row or its neighbour in a run that cracks from the notch.
pub const MAX_CLAMP_SHARE: f64 = 0.05;

/// Rule (a) for one run under `convention`: at most [`MAX_CLAMP_SHARE`] at
/// the clamps (all and first tenth), and failed before twice the paper's
/// eps_max of its cell. The reason when not.
pub fn passes(m: &RunMetrics, cell: &Cell, convention: Convention) -> std::result::Result<(), String> {
    let paper = cell.in_convention(convention);
    let limit = 2.0 * paper.eps_max.map_or(f64::INFINITY, |p| p.value);
    if !(m.sites.clamp_share() <= MAX_CLAMP_SHARE) {
        return Err(format!(
            "{:.0}% of the broken bonds at the clamps",
            100.0 * m.sites.clamp_share()
        ));
    }
    if !(m.sites.first_clamp_share() <= MAX_CLAMP_SHARE) {
        return Err(format!(
            "{:.0}% of the first tenth at the clamps",
            100.0 * m.sites.first_clamp_share()
        ));
    }
    if !m.failed || !(m.eps_max < limit) {
        return Err(format!(
            "not failed before 2 x the paper's eps_max = {limit:.4} (ended at {:.4}, {})",
            m.eps_max, m.stop_reason
        ));
    }
    Ok(())
}

/// The terms of rule (b) for one run: |ln(fracnet / paper)| for eps at
/// sigma_max, sigma_max, eps_max and the stiffness (NaN where a value is
/// missing or not positive).
pub fn log_distances(m: &RunMetrics, cell: &Cell, convention: Convention) -> [f64; 4] {
    let paper = cell.in_convention(convention);
    let term = |ours: f64, theirs: Option<crate::reproduce::PaperValue>| match theirs {
        Some(p) if ours > 0.0 && p.value > 0.0 => (ours / p.value).ln().abs(),
        _ => f64::NAN,
    };
    [
        term(m.eps_at_sigma_max, paper.eps_at_sigma_max),
        term(m.sigma_max, paper.sigma_max),
        term(m.eps_max, paper.eps_max),
        term(m.stiffness, paper.stiffness),
    ]
}

/// Rule (b) over a candidate's runs: the mean of the failure terms of every
/// run and of one stiffness term per porosity (the paper's stiffness does not
/// depend on T*: the hot run's, or the only one's). NaN terms count as
/// missing and make the distance NaN, so that a candidate with a number
/// missing is not preferred for it.
pub fn distance(runs: &[(&RunMetrics, &Cell)], convention: Convention) -> f64 {
    let mut terms = Vec::new();
    let mut stiff_seen: Vec<f64> = Vec::new();
    for (m, cell) in runs {
        let t = log_distances(m, cell, convention);
        terms.extend_from_slice(&t[..3]);
        if !stiff_seen.contains(&m.c) {
            stiff_seen.push(m.c);
            terms.push(t[3]);
        }
    }
    if terms.is_empty() {
        return f64::NAN;
    }
    terms.iter().sum::<f64>() / terms.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn metrics(c: f64, at_clamps: usize, first_at: usize, eps_max: f64) -> RunMetrics {
        RunMetrics {
            c,
            n: 25_000,
            increment: 0.00145,
            sites: BreakSites {
                total: 100,
                at_clamps,
                first: 10,
                first_at_clamps: first_at,
            },
            first_tenth_notch_distance: 3.0,
            failed: true,
            stop_reason: "connectivity".into(),
            eps_at_sigma_max: 0.046,
            sigma_max: 0.034,
            eps_max,
            broken_bonds: 100.0,
            stiffness: 0.70,
            t_star: [80.0; 3],
        }
    }

    #[test]
    fn the_rule_refuses_a_tear_at_the_clamps_and_a_sample_that_does_not_fail() {
        let hot = &CELLS[2];
        assert!(passes(&metrics(0.3, 5, 0, 0.058), hot, Convention::PerClamp).is_ok());
        assert!(passes(&metrics(0.3, 6, 0, 0.058), hot, Convention::PerClamp).is_err());
        assert!(passes(&metrics(0.3, 0, 1, 0.058), hot, Convention::PerClamp).is_err());
        // Twice the paper's eps_max: 0.116 per clamp, 0.058 by separation.
        assert!(passes(&metrics(0.3, 0, 0, 0.1), hot, Convention::PerClamp).is_ok());
        assert!(passes(&metrics(0.3, 0, 0, 0.1), hot, Convention::Separation).is_err());
    }

    #[test]
    fn a_run_equal_to_the_paper_in_its_convention_is_at_distance_zero() {
        // The paper's hot porous cell read per clamp, in fracnet's units.
        let m = metrics(0.3, 0, 0, 0.058);
        let d = distance(&[(&m, &CELLS[2])], Convention::PerClamp);
        assert!(d.abs() < 1e-12, "{d}");
        // Read by separation every failure number is twice the paper's:
        // three terms of ln 2 and a stiffness term of 0 over four.
        let d = distance(&[(&m, &CELLS[2])], Convention::Separation);
        assert!((d - 0.75 * 2f64.ln()).abs() < 1e-12, "{d}");
    }

    #[test]
    fn the_hot_cells_are_found_by_their_physical_time() {
        let m = metrics(0.3, 0, 0, 0.058);
        assert_eq!(cell_of(&m, 0.04).unwrap().scene, "paper");
        assert_eq!(
            cell_of(&RunMetrics { c: 0.0, ..m.clone() }, 0.04).unwrap().scene,
            "paper-intact"
        );
        assert!(cell_of(&m, 0.01).is_none());
    }
}

/// The Griffith estimate of a long edge crack in a strip held by its clamps
/// (fixed grips): the energy a unit of crack advance releases is the strain
/// energy density far ahead times the height, `G = (C / 2) eps^2 H`, and it
/// must pay for the bonds it cuts, `2 gamma = n_cut (1 - c) eps_c_bond`, with
/// `n_cut = 4 / sqrt(3)` bonds crossing a unit length of a line along x of
/// the triangular lattice and `eps_c_bond = alpha (d* - 1)^2 / 2`. `C` is the
/// per-clamp modulus (half the `stress_sum` stiffness). Returns the strain
/// and the `stress_sum` (both clamps, fracnet's units) at which G = 2 gamma.
pub fn griffith_strip(height: f64, porosity: f64, stiffness_sum: f64, alpha: f64, break_length: f64) -> (f64, f64) {
    let n_cut = 4.0 / 3f64.sqrt();
    let two_gamma = n_cut * (1.0 - porosity) * crate::units::breaking_energy(alpha, break_length);
    let c = 0.5 * stiffness_sum;
    let eps = (2.0 * two_gamma / (c * height)).sqrt();
    (eps, stiffness_sum * eps)
}

#[cfg(test)]
mod griffith_tests {
    #[test]
    fn the_intact_paper_strip_cracks_at_a_strain_of_0_0094_by_griffith() {
        // C = 1.299 (C22 = 3 sqrt(3) / 4 alpha), H = 200: eps_c = sqrt(4 gamma / (C H)).
        let c22 = 3.0 * 3f64.sqrt() / 4.0;
        let (eps, sigma) = super::griffith_strip(200.0, 0.0, 2.0 * c22, 1.0, 1.1);
        let want = (2.0 * 4.0 / 3f64.sqrt() * 0.005 / (c22 * 200.0)).sqrt();
        assert!((eps - want).abs() < 1e-15 && (eps - 0.009428).abs() < 1e-6, "{eps}");
        assert!((sigma - 2.0 * c22 * eps).abs() < 1e-15);
    }
}
