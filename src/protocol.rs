//! The loading protocol: strain steps of the clamped rows.
//!
//! The strain is `eps = (top displacement) / H`, with `H` the distance
//! between the clamped rows (`ny - 1` on the lattice). It rises by `de` per
//! strain step and the dynamics runs `N` steps between two increases.
//!
//! * [`StrainMode::Boundary`] (the paper, default): only the top clamps move,
//!   by `de H`; the interior answers dynamically, and the wave each step
//!   launches is the source of the residual kinetic energy (the temperature).
//! * [`StrainMode::Affine`]: every atom moves by `de H w_a` with `w_a =
//!   (y_a - y_0) / H` its [`strain_weights`] (y_a its reference height, y_0
//!   that of the lowest bottom clamp): a uniform strain of the reference
//!   lattice, clamps included. On the lattice the clamps of odd columns, half
//!   a spacing higher, therefore move by `de/2` more than in `boundary` mode
//!   (bottom: `de/2`, top: `de (H + 1/2)`). LAMMPS does the same with
//!   `displace_atoms ... move` and an atom-style variable read from a file of
//!   the weights.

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

/// Fraction of `de H` that an affine strain step gives each atom:
/// `(y_a - y_0) / H`, with y_0 the lowest reference height of a bottom clamp.
pub fn strain_weights(net: &Network) -> Vec<f64> {
    let y0 = net
        .ref_y
        .iter()
        .zip(&net.flags)
        .filter(|(_, &f)| f & role::CLAMP_BOTTOM != 0)
        .map(|(y, _)| *y)
        .fold(f64::INFINITY, f64::min);
    net.ref_y.iter().map(|&y| (y - y0) / net.height).collect()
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
