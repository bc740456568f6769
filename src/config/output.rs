//! `[output]`: snapshots and checkpoints.

use super::finite;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// What a run saves besides `steps.csv` and `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Save a state snapshot every k strain steps (0: none). Default 0.
    pub snapshot_every: usize,
    /// Also save snapshots at these strains (the first row at or above each). Default none.
    pub snapshot_strains: Vec<f64>,
    /// Write `checkpoint.state` every k strain steps (0: not by strain steps). Default 1.
    pub checkpoint_every: usize,
    /// Also write it when this many minutes have passed since the last one,
    /// inside a strain step if need be (0: not by time). Default 10.
    pub checkpoint_minutes: f64,
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            snapshot_every: 0,
            snapshot_strains: Vec::new(),
            checkpoint_every: 1,
            checkpoint_minutes: 10.0,
        }
    }
}

impl OutputConfig {
    /// Checks the output settings; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        if finite("output.checkpoint_minutes", self.checkpoint_minutes)? < 0.0 {
            return Err(Error::invalid(
                "output.checkpoint_minutes",
                self.checkpoint_minutes,
                "must not be negative",
            ));
        }
        for &e in &self.snapshot_strains {
            if finite("output.snapshot_strains", e)? < 0.0 {
                return Err(Error::invalid(
                    "output.snapshot_strains",
                    e,
                    "strains must not be negative",
                ));
            }
        }
        Ok(())
    }
}
