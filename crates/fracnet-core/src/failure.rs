//! What a finished strain test yields: peak stress, failure strain, the
//! stiffness of the linear part and the temperature statistics.

use crate::measure::Row;

pub use crate::statistics::{fit_line, LineFit};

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

/// Which rule ended a strain test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum StopReason {
    /// No intact path of bonds joins the clamps any more.
    Connectivity,
    /// Past the peak, with bonds broken, the averaged stress fell to
    /// `strain.stop_stress_fraction` of sigma_max.
    StressFallen,
    /// The strain reached `strain.max_strain` first.
    MaxStrain,
    /// Neither: the rows end before any rule ended the test.
    Unfinished,
}

impl StopReason {
    /// The name used in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Connectivity => "connectivity",
            StopReason::StressFallen => "stress_fallen",
            StopReason::MaxStrain => "max_strain",
            StopReason::Unfinished => "unfinished",
        }
    }
}

/// The numbers of `summary.json` that come from the rows.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Outcome {
    /// Strain at the peak of `stress_sum_mean`.
    pub eps_at_sigma_max: f64,
    /// Peak of `stress_sum_mean` (the time-averaged stress): the strength;
    /// `None` (JSON `null`) when no row has a positive stress, which is no
    /// strength to report.
    pub sigma_max: Option<f64>,
    /// Strain at complete failure (first row with no spanning path or with
    /// the stress fallen to zero, see [`failure_row`]), or the last strain
    /// reached if the sample never failed.
    pub eps_max: f64,
    /// Whether the sample failed before the maximum strain.
    pub failed: bool,
    /// The rule that ended the test.
    pub stop_reason: StopReason,
    /// Stiffness: slope of `stress_sum_mean` against strain over `fit_range`.
    pub stiffness: f64,
    /// Intercept of that fit (the stress offset).
    pub stiffness_intercept: f64,
    /// Standard error of the stiffness.
    pub stiffness_stderr: f64,
    /// Strain range [lo, hi] of the rows used in the fit.
    pub fit_range: [f64; 2],
    /// Rows used in the fit.
    pub fit_points: usize,
    /// Secant modulus of the first strain step, `stress_sum_mean / strain`:
    /// the infinitesimal modulus, before any stiffening, as far as the
    /// window average of the first interval has settled (with the
    /// quasi-static solver, exactly the static one).
    pub initial_stiffness: f64,
    /// Mean of the instantaneous T* over all rows.
    pub t_star_mean: f64,
    /// Standard deviation of the instantaneous T* over all rows.
    pub t_star_std: f64,
    /// Mean of the window-averaged T* over all rows.
    pub t_star_window_mean: f64,
    /// Bonds broken at the end.
    pub broken_bonds: usize,
    /// The network carries (almost) no load: its initial stiffness is not
    /// positive, or the fitted stiffness is within two standard errors of
    /// zero (a porosity past rigidity percolation, c_r = 0.3398, on a large
    /// lattice). Its sigma_max is the residue of a finite sample, not a
    /// strength.
    #[cfg_attr(feature = "serde", serde(default))]
    pub floppy: bool,
}

/// Index of the first row at which the sample has failed, and the rule: no
/// intact path joins the clamps, or, once bonds have broken and past the
/// peak, `stress_sum_mean <= stop_fraction * peak` (without the breaking
/// condition a soft start could pass for a failure).
pub fn failure_row(rows: &[Row], stop_fraction: f64) -> Option<(usize, StopReason)> {
    let mut peak = f64::NEG_INFINITY;
    for (k, r) in rows.iter().enumerate() {
        if !r.connected {
            return Some((k, StopReason::Connectivity));
        }
        let s = r.stress_sum_mean;
        let past_peak = peak > 0.0 && s < peak && r.broken_total > 0;
        if stop_fraction > 0.0 && past_peak && s <= stop_fraction * peak {
            return Some((k, StopReason::StressFallen));
        }
        peak = peak.max(s);
    }
    None
}

/// Summarises the rows of a test of `strain_steps` strain steps (see
/// [`Loading::strain_steps`](crate::protocol::Loading::strain_steps)); `None` without rows.
pub fn outcome(rows: &[Row], range: FitRange, stop_fraction: f64, strain_steps: usize) -> Option<Outcome> {
    let first = rows.first()?;
    let peak = rows.iter().fold(first, |best, r| {
        if r.stress_sum_mean > best.stress_sum_mean {
            r
        } else {
            best
        }
    });
    let failure = failure_row(rows, stop_fraction);
    let broken = failure.map(|(k, _)| &rows[k]);
    let last = rows.last()?;
    let stop_reason = match failure {
        Some((_, why)) => why,
        None if last.strain_step >= strain_steps => StopReason::MaxStrain,
        None => StopReason::Unfinished,
    };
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
    let ys: Vec<f64> = used.iter().map(|r| r.stress_sum_mean).collect();
    let fit = fit_line(&xs, &ys);
    let t = crate::statistics::Summary::of(rows.iter().map(|r| r.t_star));
    let (t_mean, t_std) = (t.mean, t.std);
    let tw_mean = crate::statistics::Summary::of(rows.iter().map(|r| r.t_star_mean)).mean;
    let initial_stiffness = first.stress_sum_mean / first.strain;
    let floppy = !(initial_stiffness > 0.0) || fit.is_some_and(|f| !(f.slope > 2.0 * f.slope_stderr));
    Some(Outcome {
        eps_at_sigma_max: peak.strain,
        sigma_max: (peak.stress_sum_mean > 0.0).then_some(peak.stress_sum_mean),
        eps_max: broken.unwrap_or(last).strain,
        failed: broken.is_some(),
        stop_reason,
        stiffness: fit.map_or(f64::NAN, |f| f.slope),
        stiffness_intercept: fit.map_or(f64::NAN, |f| f.intercept),
        stiffness_stderr: fit.map_or(f64::NAN, |f| f.slope_stderr),
        fit_range: [
            xs.first().copied().unwrap_or(f64::NAN),
            xs.last().copied().unwrap_or(f64::NAN),
        ],
        fit_points: xs.len(),
        initial_stiffness,
        t_star_mean: t_mean,
        t_star_std: t_std,
        t_star_window_mean: tw_mean,
        broken_bonds: last.broken_total,
        floppy,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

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

    fn row(k: usize, stress: f64, mean: f64, broken: usize, connected: bool) -> Row {
        Row {
            strain_step: k,
            md_step: 100 * k as u64,
            strain: 0.001 * k as f64,
            stress_top: 0.5 * stress,
            stress_bottom: 0.5 * stress,
            stress_sum: stress,
            stress_top_mean: 0.5 * mean,
            stress_bottom_mean: 0.5 * mean,
            stress_sum_mean: mean,
            kinetic_energy: 0.0,
            t_star: 0.0,
            kinetic_energy_mean: 0.0,
            t_star_mean: 0.0,
            broken_total: broken,
            broken_step: 0,
            connected,
            ..Default::default()
        }
    }

    #[test]
    fn the_stop_rules_read_the_averaged_stress_and_say_which_ended_the_test() {
        let range = FitRange {
            start: 0.0,
            end: None,
            fraction_of_peak: 1.0,
        };
        // A ringing sample below 5% of the peak does not end the test: its average is high.
        let ringing = [
            row(1, 0.010, 0.010, 0, true),
            row(2, 0.020, 0.020, 3, true),
            row(3, 0.0001, 0.015, 9, true),
        ];
        assert_eq!(failure_row(&ringing, 0.05), None);
        let o = outcome(&ringing, range, 0.05, 3).unwrap();
        assert_eq!(
            (o.stop_reason, o.sigma_max, o.failed),
            (StopReason::MaxStrain, Some(0.020), false)
        );
        assert_eq!(
            outcome(&ringing, range, 0.05, 10).unwrap().stop_reason,
            StopReason::Unfinished
        );
        // The averaged stress falls back: stress_fallen.
        let fallen = [
            row(1, 0.01, 0.01, 0, true),
            row(2, 0.02, 0.02, 3, true),
            row(3, 0.03, 0.0005, 9, true),
        ];
        assert_eq!(failure_row(&fallen, 0.05), Some((2, StopReason::StressFallen)));
        // No spanning path: connectivity, whatever the stress.
        let cut = [row(1, 0.01, 0.01, 0, true), row(2, 0.02, 0.02, 3, false)];
        let o = outcome(&cut, range, 0.05, 60).unwrap();
        assert_eq!(
            (o.stop_reason, o.eps_max, o.failed),
            (StopReason::Connectivity, 0.002, true)
        );
        // The initial stiffness is the averaged secant of the first row.
        assert_eq!(o.initial_stiffness, 0.01 / 0.001);
        assert!(!o.floppy);
    }

    #[test]
    fn a_network_that_carries_no_load_is_floppy_and_has_no_strength() {
        let range = FitRange {
            start: 0.0,
            end: None,
            fraction_of_peak: 1.0,
        };
        // Stress noise about zero, all of it negative: no sigma_max.
        let slack = [
            row(1, -0.001, -0.0010, 0, true),
            row(2, -0.002, -0.0005, 0, true),
            row(3, -0.001, -0.0020, 0, true),
        ];
        let o = outcome(&slack, range, 0.05, 3).unwrap();
        assert_eq!((o.sigma_max, o.floppy), (None, true));
        // Positive but flat within its scatter: floppy, the peak kept as the residue.
        let flat = [
            row(1, 0.001, 0.0010, 0, true),
            row(2, 0.001, 0.0002, 0, true),
            row(3, 0.001, 0.0011, 0, true),
            row(4, 0.001, 0.0003, 0, true),
        ];
        let o = outcome(&flat, range, 0.05, 4).unwrap();
        assert_eq!((o.sigma_max, o.floppy), (Some(0.0011), true));
    }

    /// A hand-made Table 1 curve: rows every 0.001 of strain; linear with
    /// slope 2.5 and offset -0.01 from 0.004 on (a soft start before),
    /// the peak at 0.010, the averaged stress down to 4% of it at 0.013.
    fn table1_curve() -> Vec<Row> {
        let stress = |k: usize| match k {
            1..=3 => 0.0005 * k as f64,
            4..=10 => 2.5 * (0.001 * k as f64) - 0.01,
            11 => 0.010,
            12 => 0.004,
            _ => 0.0006,
        };
        let broken = |k: usize| if k < 9 { 0 } else { 10 * (k - 8) };
        (1..=14)
            .map(|k| row(k, stress(k), stress(k), broken(k), true))
            .collect()
    }

    #[test]
    fn the_table1_numbers_of_a_hand_made_curve() {
        let rows = table1_curve();
        let range = FitRange {
            start: 0.004,
            end: None,
            fraction_of_peak: 0.8,
        };
        let o = outcome(&rows, range, 0.05, 60).unwrap();
        // The peak: row 10, 2.5 x 0.010 - 0.01.
        assert_eq!(o.eps_at_sigma_max, rows[9].strain);
        assert_relative_eq!(o.sigma_max.unwrap(), 0.015, max_relative = 1e-12);
        // Failure: the first row past the peak with the average <= 5% of it
        // (row 13: 0.0006 <= 0.00075), not row 12 (0.004).
        assert_eq!((o.stop_reason, o.failed), (StopReason::StressFallen, true));
        assert_eq!(o.eps_max, rows[12].strain);
        assert_eq!(o.broken_bonds, 60);
        // The fit: rows with 0.004 <= strain <= 0.8 x 0.010, the line exactly
        // (tolerances: rounding of sums of seven values near 0.01).
        assert_eq!((o.fit_points, o.fit_range), (5, [rows[3].strain, rows[7].strain]));
        assert_relative_eq!(o.stiffness, 2.5, max_relative = 1e-10);
        assert_relative_eq!(o.stiffness_intercept, -0.01, max_relative = 1e-9);
        assert!(
            o.stiffness_stderr < 1e-10,
            "exact data has no scatter: {}",
            o.stiffness_stderr
        );
        assert_relative_eq!(o.initial_stiffness, 0.0005 / 0.001, max_relative = 1e-12);
        assert!(!o.floppy);
    }

    #[test]
    fn the_fit_range_follows_its_settings_and_falls_back_to_the_whole_rise() {
        let rows = table1_curve();
        // A fixed end: rows 0.004..=0.006.
        let fixed = FitRange {
            start: 0.004,
            end: Some(0.006),
            fraction_of_peak: 0.8,
        };
        let o = outcome(&rows, fixed, 0.05, 60).unwrap();
        assert_eq!((o.fit_points, o.fit_range), (3, [rows[3].strain, rows[5].strain]));
        assert_relative_eq!(o.stiffness, 2.5, max_relative = 1e-10);
        // Fewer than three rows in range: every row up to the peak (ten of
        // them, soft start included, so the slope is no longer 2.5).
        let narrow = FitRange {
            start: 0.004,
            end: Some(0.005),
            fraction_of_peak: 0.8,
        };
        let o = outcome(&rows, narrow, 0.05, 60).unwrap();
        assert_eq!((o.fit_points, o.fit_range), (10, [rows[0].strain, rows[9].strain]));
        assert!(o.stiffness < 2.5);
        // No stop rule: the last strain is eps_max, and not a failure.
        let o = outcome(&rows, narrow, 0.0, 14).unwrap();
        assert_eq!(
            (o.stop_reason, o.failed, o.eps_max),
            (StopReason::MaxStrain, false, rows[13].strain)
        );
    }
}
