//! `[strain]`: the loading protocol.

use super::{finite, positive};
use crate::error::{Error, Result};
use crate::protocol::{Convention, StrainMode};
use serde::{Deserialize, Serialize};

/// The loading protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StrainConfig {
    /// "boundary" (both clamp rows move apart by de H / 2, default), "top" (only the top clamps, by de H) or "affine" (every atom moves).
    pub mode: StrainMode,
    /// Strain increment de per strain step (dimensionless). Default 0.000725.
    pub increment: f64,
    /// MD steps N between two strain increases. Default 100000.
    pub steps_between: u64,
    /// Strain at which the test stops if the sample has not failed. Default 0.06.
    pub max_strain: f64,
    /// Fraction of each interval, at its end, over which the kinetic energy and the stresses are averaged (`*_mean` columns), in (0, 1]. Default 0.5.
    pub ke_window: f64,
    /// Steps between two samples of that window, counted back from its last
    /// step (the measurement): 1 samples every step; it must divide
    /// `steps_between`. Default 1.
    pub sample_every: u64,
    /// The sample has failed when, past the peak, `stress_sum` falls to this
    /// fraction of `sigma_max` or below (a floppy path may still join the
    /// clamps), in [0, 1); 0 leaves only the connectivity test. Default 0.05.
    pub stop_stress_fraction: f64,
    /// Move the clamps at constant speed over the whole interval instead of
    /// in one jump at its start (`boundary` and `top` modes, MD only). Default false.
    pub ramp: bool,
    /// How the paper's strain and stress are read: "separation" (its strain
    /// is the clamps' separation over H, its stress the sum of both clamps'
    /// reactions; default) or "per-clamp" (each clamp's displacement over H,
    /// one clamp's reaction: its numbers are half fracnet's). It changes no
    /// physics: the reproduction's paper columns are converted by it, and a
    /// scene read so takes the paper's de as a real step of 2 de.
    pub convention: Convention,
}

impl StrainConfig {
    /// Strain steps of a test that runs to `max_strain`: the least k with
    /// k de >= max_strain. The ratio is rounded down by 1e-9 of a step first,
    /// so that a `max_strain` written as a multiple of the increment (0.00725
    /// = 10 x 0.000725, which divides to 10.000000000000002) gives that
    /// multiple. The run loop, the stop rule, the progress bar and the LAMMPS
    /// deck all count by this.
    pub fn steps(&self) -> usize {
        (self.max_strain / self.increment - 1e-9).ceil().max(0.0) as usize
    }

    /// Integer steps w of an interval's averaging window, the last of them its
    /// measurement: ceil(`ke_window` N), at least 1 and at most N. The run
    /// loop and the LAMMPS deck both count by this.
    pub fn window_steps(&self) -> u64 {
        let n = self.steps_between;
        ((self.ke_window * n as f64).ceil() as u64).clamp(1, n)
    }
}

impl Default for StrainConfig {
    fn default() -> Self {
        StrainConfig {
            mode: StrainMode::Boundary,
            increment: 0.000725,
            steps_between: 100_000,
            max_strain: 0.06,
            ke_window: 0.5,
            sample_every: 1,
            stop_stress_fraction: 0.05,
            ramp: false,
            convention: Convention::Separation,
        }
    }
}

impl StrainConfig {
    /// Checks the loading protocol; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        let s = self;
        positive("strain.increment", s.increment)?;
        if s.steps_between == 0 {
            return Err(Error::invalid("strain.steps_between", 0, "must be at least 1"));
        }
        positive("strain.max_strain", s.max_strain)?;
        if !(finite("strain.ke_window", s.ke_window)? > 0.0 && s.ke_window <= 1.0) {
            return Err(Error::invalid("strain.ke_window", s.ke_window, "must lie in (0, 1]"));
        }
        if s.sample_every == 0 || !s.steps_between.is_multiple_of(s.sample_every) {
            return Err(Error::invalid(
                "strain.sample_every",
                s.sample_every,
                &format!(
                    "must be at least 1 and divide strain.steps_between ({})",
                    s.steps_between
                ),
            ));
        }
        if !(finite("strain.stop_stress_fraction", s.stop_stress_fraction)? >= 0.0 && s.stop_stress_fraction < 1.0) {
            return Err(Error::invalid(
                "strain.stop_stress_fraction",
                s.stop_stress_fraction,
                "must lie in [0, 1)",
            ));
        }
        if s.ramp && s.mode == StrainMode::Affine {
            return Err(Error::invalid(
                "strain.ramp",
                true,
                "a ramp moves the clamps only: use strain.mode = \"boundary\" or \"top\"",
            ));
        }
        Ok(())
    }
}
