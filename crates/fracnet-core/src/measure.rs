//! Measurements taken just before each strain increase.
//!
//! * Reactions: the total spring force along y on the top clamps and on the
//!   bottom clamps. Stresses are per unit sample length `L` (force/length),
//!   positive in tension: `stress_top = -F_top / L`, `stress_bottom =
//!   F_bottom / L`, and `stress_sum = stress_top + stress_bottom`, the
//!   paper's convention (its stiffness 2.5 of the intact lattice is the sum).
//! * Averaged stresses: `stress_*_mean` are the time averages of the same
//!   reactions over the window of the kinetic-energy average (the last
//!   `strain.ke_window` of the interval, its last step included). The lattice
//!   rings after each strain increase; one sample at the end of the interval
//!   catches it at an arbitrary phase. `sigma_max`, the stiffness fit and the
//!   failure rule use `stress_sum_mean`.
//! * Kinetic energy: `E = sum 0.5 m v^2` from the full-step velocities at the
//!   integer time step, as LAMMPS `compute ke` reports it.
//! * Temperature: `T* = E / eps_c`, eps_c = 0.5 alpha (d* - 1)^2.
//! * Energy ledger, from the start of the run: the clamps' work
//!   (`work_clamps`) goes into elastic and kinetic energy or is taken out by
//!   the damping, the thermostat and the bonds that break (their elastic
//!   energy at the check that broke them): `energy_balance = E_0 +
//!   work_clamps - lost_damping - lost_thermostat - lost_breaking -
//!   energy_elastic - energy_kinetic` is zero up to the leap-frog's energy
//!   error, O(dt^2) (`tests/energy_ledger.rs` states the bounds measured).
//!   A jump of the clamps does the work of the elastic energy it adds; a ramp
//!   `-f . dx` each step (`f` the spring force on a clamp atom). Under the
//!   quasi-static solver the balance is what the minimiser took out.

use crate::lattice::{role, Network};

/// One row of `steps.csv`: the state just before a strain increase.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Row {
    /// Strain step number, from 1.
    pub strain_step: usize,
    /// MD steps done so far.
    pub md_step: u64,
    /// Strain eps.
    pub strain: f64,
    /// Stress from the top reaction (force per unit length).
    pub stress_top: f64,
    /// Stress from the bottom reaction.
    pub stress_bottom: f64,
    /// Their sum, the paper's convention.
    pub stress_sum: f64,
    /// `stress_top` averaged over the window.
    pub stress_top_mean: f64,
    /// `stress_bottom` averaged over the window.
    pub stress_bottom_mean: f64,
    /// `stress_sum` averaged over the window: the stress of `sigma_max`, the
    /// stiffness and the failure rule.
    pub stress_sum_mean: f64,
    /// Kinetic energy at this integer step.
    pub kinetic_energy: f64,
    /// T* = kinetic_energy / eps_c.
    pub t_star: f64,
    /// Mean kinetic energy over the last part of the interval (the averaging window).
    pub kinetic_energy_mean: f64,
    /// Mean T* over the same window.
    pub t_star_mean: f64,
    /// Bonds broken since the start.
    pub broken_total: usize,
    /// Bonds broken during this interval.
    pub broken_step: usize,
    /// Whether an intact path still joins the clamps.
    pub connected: bool,
    // The energy ledger (see the module doc), from the start of the run.
    /// Work done on the network by the clamps.
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub work_clamps: f64,
    /// Elastic energy of the intact bonds now.
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub energy_elastic: f64,
    /// Kinetic energy now (as `kinetic_energy`).
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub energy_kinetic: f64,
    /// Energy removed by the damping of the border atoms.
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub lost_damping: f64,
    /// Energy removed by the thermostat (negative when it heated).
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub lost_thermostat: f64,
    /// Elastic energy the broken bonds held.
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub lost_breaking: f64,
    /// What the other terms leave unexplained.
    #[cfg_attr(feature = "serde", serde(default = "unknown", deserialize_with = "unknown_if_null"))]
    pub energy_balance: f64,
}

/// A ledger term a row does not have (written before the ledger existed, or
/// resumed from such a checkpoint): NaN, which JSON writes as `null`.
#[cfg(feature = "serde")]
fn unknown() -> f64 {
    f64::NAN
}

#[cfg(feature = "serde")]
fn unknown_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(<Option<f64> as serde::Deserialize>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Sums of the y forces on the top and bottom clamps.
pub fn clamp_reactions(net: &Network, fy: &[f64]) -> (f64, f64) {
    let (mut top, mut bottom) = (0.0, 0.0);
    for (&f, &flags) in fy.iter().zip(&net.flags) {
        if flags & role::CLAMP_TOP != 0 {
            top += f;
        }
        if flags & role::CLAMP_BOTTOM != 0 {
            bottom += f;
        }
    }
    (top, bottom)
}

/// Stresses (top, bottom, sum) from the clamp reactions, per unit length `length`.
pub fn stresses(top_force: f64, bottom_force: f64, length: f64) -> (f64, f64, f64) {
    let top = -top_force / length;
    let bottom = bottom_force / length;
    (top, bottom, top + bottom)
}
