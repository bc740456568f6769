//! How well the roughness estimators recover a known exponent: their mean
//! and spread over synthetic fBm profiles (`fracnet analyze --accuracy`).

use super::{awc, minmax, synthetic, wavelet::Daubechies};
use serde::Serialize;
use std::fmt::Write as _;

/// One row of the accuracy table.
#[derive(Clone, Debug, Serialize)]
pub struct AccuracyRow {
    /// True Hurst exponent.
    pub h: f64,
    /// Method.
    pub method: String,
    /// Mean estimate over the realisations.
    pub mean: f64,
    /// Standard deviation of the estimates.
    pub std: f64,
}

/// Mean and spread of each estimator over `realisations` fBm profiles of
/// 1024 points (seeds 1000 + k) for H = 0.3, 0.4, ..., 0.9.
pub fn accuracy(realisations: usize) -> Vec<AccuracyRow> {
    let mut rows = Vec::new();
    for i in 3..=9 {
        let h = i as f64 / 10.0;
        let profiles: Vec<Vec<f64>> = (0..realisations)
            .map(|k| synthetic::fbm(1024, h, 1000 + k as u64))
            .collect();
        type Estimator = Box<dyn Fn(&[f64]) -> f64>;
        let methods: [(&str, Estimator); 4] = [
            (
                "AWC db4 abs",
                Box::new(|z| {
                    awc::estimate(z, 1.0, &awc::Awc::default())
                        .map(|r| r.zeta)
                        .unwrap_or(f64::NAN)
                }),
            ),
            (
                "AWC db12 abs",
                Box::new(|z| {
                    awc::estimate(
                        z,
                        1.0,
                        &awc::Awc {
                            wavelet: Daubechies::Db12,
                            ..awc::Awc::default()
                        },
                    )
                    .map(|r| r.zeta)
                    .unwrap_or(f64::NAN)
                }),
            ),
            (
                "AWC db4 squared",
                Box::new(|z| {
                    awc::estimate(
                        z,
                        1.0,
                        &awc::Awc {
                            form: awc::Form::Squared,
                            ..awc::Awc::default()
                        },
                    )
                    .map(|r| r.zeta)
                    .unwrap_or(f64::NAN)
                }),
            ),
            (
                "min-max",
                Box::new(|z| minmax::estimate(z, 1.0, None, None).map(|r| r.zeta).unwrap_or(f64::NAN)),
            ),
        ];
        for (name, f) in methods.iter() {
            let est: Vec<f64> = profiles.iter().map(|z| f(z)).collect();
            let n = est.len() as f64;
            let mean = est.iter().sum::<f64>() / n;
            let std = (est.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
            rows.push(AccuracyRow {
                h,
                method: name.to_string(),
                mean,
                std,
            });
        }
    }
    rows
}

/// The accuracy rows as a Markdown table (one row per H).
pub fn accuracy_table(rows: &[AccuracyRow]) -> String {
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    let mut s = String::from("| H |");
    for m in &methods {
        let _ = write!(s, " {m} |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(methods.len()));
    s.push('\n');
    let mut hs: Vec<f64> = rows.iter().map(|r| r.h).collect();
    hs.dedup();
    for h in hs {
        let _ = write!(s, "| {h:.1} |");
        for m in &methods {
            if let Some(r) = rows.iter().find(|r| r.h == h && r.method == *m) {
                let _ = write!(s, " {:.3} +- {:.3} |", r.mean, r.std);
            }
        }
        s.push('\n');
    }
    s
}
