//! Porosity: a fraction `c` of the bonds removed at random before loading.
//!
//! Each intact bond is removed independently with probability `c`, drawing
//! one uniform number per bond slot in slot order from a PCG-64 (`Pcg64Mcg`)
//! stream seeded by the run's seed. The generator is named and portable, so
//! the same seed gives the same network on every platform and crate version.
//! The removed fraction therefore fluctuates around `c` with standard
//! deviation sqrt(c (1 - c) / bonds).
//!
//! Thresholds worth knowing: connectivity percolation of bond-diluted
//! triangular lattices at c_p = 0.653, rigidity percolation at c_r = 0.3398.

use super::{BondState, Network};

/// Rigidity percolation of the bond-diluted triangular lattice of central
/// springs: past this porosity a large network carries no load.
pub const RIGIDITY_THRESHOLD: f64 = 0.3398;
use rand::{RngExt, SeedableRng};

/// Stream offset so that porosity and other random draws of a run never share numbers.
const POROSITY_STREAM: u64 = 0x504f_524f_5349_5459; // "POROSITY"

/// Removes each intact bond with probability `c`; returns how many were removed.
pub fn apply(net: &mut Network, c: f64, seed: u64) -> usize {
    if c <= 0.0 {
        return 0;
    }
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed ^ POROSITY_STREAM);
    let mut removed = 0;
    for state in net.bond_state.iter_mut() {
        if *state != BondState::Intact {
            continue;
        }
        let u: f64 = rng.random();
        if u < c {
            *state = BondState::Porous;
            removed += 1;
        }
    }
    removed
}
