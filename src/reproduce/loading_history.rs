//! What a run's own files say of its loading history, beyond Table 1: when
//! its bonds began to break and over which strains most of them broke (the
//! paper's Fig. 5), its temperature before the first break and how much the
//! kinetic energy fluctuated over the test, and how sharply the stress fell
//! after the peak (Fig. 2). From `steps.csv` and `breaks.csv` only.

use crate::error::{Error, Result};
use crate::measure::Row;
use serde::Serialize;
use std::path::Path;

/// The loading history of one run (NaN where a number has no data: no
/// break, no row before the first break, no row after the peak).
#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct History {
    /// Strain of the first broken bond.
    pub first_break_strain: f64,
    /// Strains at which a tenth and nine tenths of the broken bonds had broken.
    pub break_window: [f64; 2],
    /// Mean T* (window means) over the strain steps before the first break.
    pub t_star_before_first_break: f64,
    /// Standard deviation over mean of the window-mean kinetic energy over
    /// every strain step of the test (the paper: "constant ... fluctuating ~10%").
    pub kinetic_energy_fluctuation: f64,
    /// The largest fall of the window-mean stress in one strain step after
    /// the peak, over sigma_max (1: all of it in one step).
    pub largest_drop_after_peak: f64,
}

impl History {
    /// The history of the rows `rows` and the strains `break_strains` of the
    /// broken bonds (in the order they broke).
    pub fn of(rows: &[Row], break_strains: &[f64]) -> History {
        let nan = f64::NAN;
        let quantile = |q: f64| {
            let n = break_strains.len();
            if n == 0 {
                return nan;
            }
            // The strain at which the ceil(q n)-th bond broke.
            break_strains[((q * n as f64).ceil() as usize).clamp(1, n) - 1]
        };
        let before: Vec<f64> = rows
            .iter()
            .take_while(|r| r.broken_total == 0)
            .map(|r| r.t_star_mean)
            .collect();
        let ke: Vec<f64> = rows.iter().map(|r| r.kinetic_energy_mean).collect();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let fluctuation = if ke.len() >= 2 {
            let m = mean(&ke);
            let var = ke.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (ke.len() - 1) as f64;
            var.sqrt() / m
        } else {
            nan
        };
        let peak = rows
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.stress_sum_mean.total_cmp(&b.1.stress_sum_mean))
            .map(|(k, r)| (k, r.stress_sum_mean));
        let drop = match peak {
            Some((k, s)) if k + 1 < rows.len() && s > 0.0 => rows[k..]
                .windows(2)
                .map(|w| (w[0].stress_sum_mean - w[1].stress_sum_mean) / s)
                .fold(f64::NEG_INFINITY, f64::max),
            _ => nan,
        };
        History {
            first_break_strain: break_strains.iter().copied().fold(nan, f64::min),
            break_window: [quantile(0.1), quantile(0.9)],
            t_star_before_first_break: if before.is_empty() { nan } else { mean(&before) },
            kinetic_energy_fluctuation: fluctuation,
            largest_drop_after_peak: drop,
        }
    }

    /// [`History::of`] the rows `rows` of the run directory `dir` (its
    /// `steps.csv`, read by the caller) and its `breaks.csv`.
    pub fn read(dir: &Path, rows: &[Row]) -> Result<History> {
        let path = dir.join("breaks.csv");
        let bad = |e: csv::Error| Error::Analysis(format!("{}: {e}", path.display()));
        let mut r = csv::Reader::from_path(&path).map_err(bad)?;
        #[derive(serde::Deserialize)]
        struct Break {
            strain: f64,
        }
        let strains = r
            .deserialize::<Break>()
            .map(|b| b.map(|b| b.strain).map_err(bad))
            .collect::<Result<Vec<f64>>>()?;
        Ok(History::of(rows, &strains))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: usize, stress: f64, ke: f64, broken: usize) -> Row {
        Row {
            strain_step: step,
            strain: 0.001 * step as f64,
            stress_sum_mean: stress,
            kinetic_energy_mean: ke,
            t_star_mean: ke * 200.0,
            broken_total: broken,
            ..Row::default()
        }
    }

    #[test]
    fn the_history_reads_breaks_temperature_and_the_fall_after_the_peak() {
        let rows = [
            row(1, 0.01, 1.0, 0),
            row(2, 0.02, 3.0, 0),
            row(3, 0.03, 2.0, 4),
            row(4, 0.024, 2.0, 9),
            row(5, 0.003, 2.0, 10),
        ];
        let strains: Vec<f64> = (1..=10).map(|k| 0.002 + 0.0001 * k as f64).collect();
        let h = History::of(&rows, &strains);
        assert_eq!(h.first_break_strain, strains[0]);
        // The 1st and the 9th of ten bonds.
        assert_eq!(h.break_window, [strains[0], strains[8]]);
        // The two steps before the first break: T* 200 and 600.
        assert_eq!(h.t_star_before_first_break, 400.0);
        // Kinetic energies 1, 3, 2, 2, 2: mean 2, sample variance 0.5.
        assert!((h.kinetic_energy_fluctuation - 0.5f64.sqrt() / 2.0).abs() < 1e-15);
        // Falls after the peak at 0.03: 0.006 then 0.021, the larger over 0.03.
        assert!((h.largest_drop_after_peak - 0.7).abs() < 1e-12);
        // No breaks, no row after the peak: no numbers, not zeros.
        let h = History::of(&rows[..3], &[]);
        assert!(h.first_break_strain.is_nan() && h.break_window[0].is_nan() && h.largest_drop_after_peak.is_nan());
    }
}
