//! LAMMPS as a second engine: data files of the very same network, and input
//! decks that reproduce the protocol.
//!
//! Conventions that differ between fracnet and LAMMPS, converted here:
//!
//! | fracnet | LAMMPS |
//! |---------|--------|
//! | spring energy `alpha/2 (r - 1)^2` | `bond_style harmonic`, `E = K (r - r0)^2`, **K = alpha/2**, r0 = 1 |
//! | atom index `c ny + r`, removed (notch) atoms skipped | atom id 1, 2, ... over present atoms in index order |
//! | bond slot `3 a + dir`, intact ones | bond id 1, 2, ... over intact bonds in slot order |
//! | roles | atom types 1 mobile, 2 damped border, 3 bottom clamp, 4 top clamp |
//! | kinetic energy, reactions (totals) | thermo values divided by the atom count unless `thermo_modify norm no` |

pub mod data;
pub mod deck;
pub mod run;

/// Atom types used in data files.
pub mod atom_type {
    /// Mobile, undamped.
    pub const MOBILE: u32 = 1;
    /// Damped border atom.
    pub const DAMPED: u32 = 2;
    /// Bottom clamp.
    pub const BOTTOM: u32 = 3;
    /// Top clamp.
    pub const TOP: u32 = 4;
}
