//! The loading protocol: strain steps of the clamped rows.
//!
//! The strain is `eps = (top displacement) / H`, with `H` the distance
//! between the clamped rows (`ny - 1` on the lattice). It rises by `de` per
//! strain step and the dynamics runs `N` steps between two increases.
//!
//! * [`StrainMode::Boundary`] (default): the strain "acts vertically along
//!   the upper and lower sides" (the paper): the top clamps move up by
//!   `de H / 2` and the bottom clamps down by as much; the interior answers
//!   dynamically, and the wave each step launches is the source of the
//!   residual kinetic energy (the temperature). Splitting the step keeps the
//!   jump a bond next to a clamp takes at `de H / 2` (0.0725 on the paper's
//!   lattice, under the 0.1 that breaks it; moving one side by 0.145 would
//!   break every vertical bond at that clamp on the first step).
//! * [`StrainMode::Top`]: only the top clamps move, by `de H` (SPEC section 4's
//!   static setting; the same static state up to a rigid shift).
//! * [`StrainMode::Affine`]: every atom moves by `de H w_a` with
//!   `w_a = (y_a - y_mid) / H` its [`strain_weights`] (y_a its reference
//!   height, y_mid the mid-height between the lowest bottom clamp and the
//!   top clamps): a uniform strain of the reference lattice, clamps included.
//!   On the lattice the clamps of even columns move as in `boundary` mode;
//!   those of odd columns, half a spacing higher, by `de/2` more upwards.
//!   LAMMPS does the same with `displace_atoms ... move` and an atom-style
//!   variable of the initial heights.

use crate::integrate::State;
use crate::lattice::{role, Network};

/// How a strain step is resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Solver {
    /// Molecular dynamics.
    Md,
    /// Energy minimisation and breaking until no bond is over threshold.
    QuasiStatic,
}

/// The strain test's loading: how far and how the sample is pulled, and
/// how each strain step settles before it is measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Loading {
    /// How a strain step moves the atoms.
    pub mode: StrainMode,
    /// Strain increment de of one strain step.
    pub increment: f64,
    /// Whether the clamps move at constant speed over the N steps instead of jumping.
    pub ramp: bool,
    /// Strain steps at most (the test ends earlier when the sample fails).
    pub strain_steps: usize,
    /// MD steps N per strain step.
    pub steps_between: u64,
    /// Integer steps of the averaging window, the last of them the measurement (1..=N).
    pub window_steps: u64,
    /// Every how many integer steps of the window a sample is taken (counted back from N).
    pub sample_every: u64,
    /// The sample has failed when the stress falls below this fraction of its peak.
    pub stop_stress_fraction: f64,
    /// How a strain step settles.
    pub solver: Solver,
    /// The minimiser of the quasi-static solver.
    pub minimiser: crate::quasistatic::Minimiser,
}

/// How a strain step moves the atoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum StrainMode {
    /// Both clamp rows move apart, by half the step each.
    Boundary,
    /// Only the top clamps move.
    Top,
    /// Every atom moves in proportion to its height.
    Affine,
}

/// How the paper's strain and stress map onto fracnet's (SPEC section 1,
/// "Stress and strain: two readings"). fracnet always measures the strain
/// as the clamps' separation over H and `stress_sum` as the sum of both
/// clamps' reactions per unit length; the convention says which numbers of
/// the paper those are to be compared with (the reproduction's paper
/// columns are converted into fracnet's units), and so which real strain
/// step the paper's de = 0.000725 is. The intact stiffness 2.5 is the same
/// under both.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum Convention {
    /// Reading 1: the paper's strain is the clamps' separation over H and its
    /// stress the sum of both reactions: its numbers are fracnet's as they stand.
    #[default]
    Separation,
    /// Reading 2: the paper's strain is each clamp's displacement over H and
    /// its stress the reaction on one clamp: in fracnet's units every strain
    /// and stress of the paper is doubled (and its de is a real step of 0.00145).
    PerClamp,
}

impl Convention {
    /// What a strain or a stress of the paper is multiplied by to be in
    /// fracnet's units (the stiffness, their ratio, is unchanged).
    pub fn paper_factor(self) -> f64 {
        match self {
            Convention::Separation => 1.0,
            Convention::PerClamp => 2.0,
        }
    }

    /// The name used in configuration files.
    pub fn name(self) -> &'static str {
        match self {
            Convention::Separation => "separation",
            Convention::PerClamp => "per-clamp",
        }
    }
}

/// Fraction of `de H` that an affine strain step gives each atom:
/// `(y_a - y_mid) / H`, with `y_mid = y_0 + H/2` and y_0 the lowest reference
/// height of a bottom clamp.
pub fn strain_weights(net: &Network) -> Vec<f64> {
    let ymid = mid_height(net);
    net.ref_y.iter().map(|&y| (y - ymid) / net.height).collect()
}

/// `y_0 + H/2`, y_0 the lowest reference height of a bottom clamp.
pub fn mid_height(net: &Network) -> f64 {
    let y0 = net
        .ref_y
        .iter()
        .zip(&net.flags)
        .filter(|(_, &f)| f & role::CLAMP_BOTTOM != 0)
        .map(|(y, _)| *y)
        .fold(f64::INFINITY, f64::min);
    y0 + 0.5 * net.height
}

/// Applies one strain increment `de`: moves the atoms as `mode` says.
/// Velocities are left as they are.
pub fn apply_strain(net: &Network, state: &mut State, mode: StrainMode, de: f64, weights: &[f64]) {
    let dy = de * net.height;
    match mode {
        StrainMode::Boundary => {
            for (u, &f) in state.uy.iter_mut().zip(&net.flags) {
                if f & role::CLAMP_TOP != 0 {
                    *u += 0.5 * dy;
                } else if f & role::CLAMP_BOTTOM != 0 {
                    *u -= 0.5 * dy;
                }
            }
        }
        StrainMode::Top => {
            for (u, &f) in state.uy.iter_mut().zip(&net.flags) {
                if f & role::CLAMP_TOP != 0 {
                    *u += dy;
                }
            }
        }
        StrainMode::Affine => {
            for ((u, &w), &f) in state.uy.iter_mut().zip(weights).zip(&net.flags) {
                if f & role::REMOVED == 0 {
                    *u += dy * w;
                }
            }
        }
    }
}
