//! `[measure]`: how the outcome is measured (the stiffness fit).

use super::finite;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// How the outcome is measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasureConfig {
    /// Lowest strain of the stiffness fit (after the soft start). Default 0.005.
    pub fit_start: f64,
    /// Highest strain of the stiffness fit; absent: `fit_fraction` x strain at sigma_max. Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_end: Option<f64>,
    /// Fraction of the strain at sigma_max that ends the fit when `fit_end` is absent. Default 0.8.
    pub fit_fraction: f64,
}

impl Default for MeasureConfig {
    fn default() -> Self {
        MeasureConfig {
            fit_start: 0.005,
            fit_end: None,
            fit_fraction: 0.8,
        }
    }
}

impl MeasureConfig {
    /// Checks the fit settings; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        let m = self;
        if finite("measure.fit_start", m.fit_start)? < 0.0 {
            return Err(Error::invalid("measure.fit_start", m.fit_start, "must not be negative"));
        }
        if let Some(e) = m.fit_end {
            if finite("measure.fit_end", e)? <= m.fit_start {
                return Err(Error::invalid("measure.fit_end", e, "must exceed measure.fit_start"));
            }
        }
        if !(finite("measure.fit_fraction", m.fit_fraction)? > 0.0 && m.fit_fraction <= 1.0) {
            return Err(Error::invalid(
                "measure.fit_fraction",
                m.fit_fraction,
                "must lie in (0, 1]",
            ));
        }
        Ok(())
    }
}
