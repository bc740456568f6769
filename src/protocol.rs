//! The loading protocol: strain steps of the clamped rows.
//!
//! The strain is `eps = (top displacement) / H`, with `H` the distance
//! between the clamped rows (`ny - 1` on the lattice). It rises by `de` per
//! strain step and the dynamics runs `N` steps between two increases.
//!
//! * [`StrainMode::Boundary`] (the paper, default): only the top clamps move,
//!   by `de H`; the interior answers dynamically, and the wave each step
//!   launches is the source of the residual kinetic energy (the temperature).
//! * [`StrainMode::Affine`]: every atom moves by `de H w_a`, with `w_a` its
//!   [`strain_weights`] (its fractional height between the clamps: 0 on the
//!   bottom clamps, 1 on the top ones), so the clamps follow the same path as
//!   in `boundary` mode. LAMMPS does the same with `displace_atoms ... move`
//!   and an atom-style variable read from a file of the weights.

use crate::integrate::State;
use crate::lattice::{role, Network};
use serde::{Deserialize, Serialize};

/// How a strain step moves the atoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StrainMode {
    /// Only the top clamps move.
    Boundary,
    /// Every atom moves in proportion to its height.
    Affine,
}

/// Fraction of the top displacement that an affine strain step gives each
/// atom: `row / (ny - 1)` on the lattice; for other networks the reference
/// height between the lowest bottom clamp and the highest top clamp (clamps
/// themselves get exactly 0 and 1).
pub fn strain_weights(net: &Network) -> Vec<f64> {
    if let Some(lat) = net.lattice {
        return (0..net.atoms())
            .map(|a| lat.column_row(a).1 as f64 / (lat.ny - 1) as f64)
            .collect();
    }
    let ys = |bit: u8| {
        net.ref_y
            .iter()
            .zip(&net.flags)
            .filter(move |(_, &f)| f & bit != 0)
            .map(|(y, _)| *y)
    };
    let lo = ys(role::CLAMP_BOTTOM).fold(f64::INFINITY, f64::min);
    let hi = ys(role::CLAMP_TOP).fold(f64::NEG_INFINITY, f64::max);
    net.ref_y
        .iter()
        .zip(&net.flags)
        .map(|(&y, &f)| {
            if f & role::CLAMP_BOTTOM != 0 {
                0.0
            } else if f & role::CLAMP_TOP != 0 {
                1.0
            } else {
                ((y - lo) / (hi - lo)).clamp(0.0, 1.0)
            }
        })
        .collect()
}

/// Applies one strain increment `de`: moves the atoms as `mode` says.
/// Velocities are left as they are.
pub fn apply_strain(net: &Network, state: &mut State, mode: StrainMode, de: f64, weights: &[f64]) {
    let dy = de * net.height;
    match mode {
        StrainMode::Boundary => {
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
