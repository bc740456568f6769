//! `[thermostat]`: the optional Langevin thermostat.

use super::positive;
use crate::error::Result;
use serde::{Deserialize, Serialize};

/// Optional Langevin thermostat (LAMMPS `fix langevin`) on the mobile atoms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThermostatConfig {
    /// Target T* = E/eps_c (dimensionless); absent: no thermostat. Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_star: Option<f64>,
    /// Damping time of the thermostat (time units). Default 1.0.
    pub damp: f64,
}

impl Default for ThermostatConfig {
    fn default() -> Self {
        ThermostatConfig {
            t_star: None,
            damp: 1.0,
        }
    }
}

impl ThermostatConfig {
    /// Checks the thermostat; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        if let Some(t) = self.t_star {
            positive("thermostat.t_star", t)?;
        }
        positive("thermostat.damp", self.damp)?;
        Ok(())
    }
}
