//! The network of atoms and bonds: geometry, atom roles and bond states.
//!
//! A [`Network`] is the immutable reference geometry (sites, rest vectors) plus
//! the mutable state of every bond. Ids are stable: a bond that breaks is
//! marked [`BondState::Broken`], never removed, so atom and bond ids map one to
//! one onto the ids of a LAMMPS data file (see `fracnet::lammps`).
//!
//! * [`triangular`] builds the paper's lattice, where bonds are found by index
//!   arithmetic (three forward slots per atom);
//! * [`porosity`] removes a random fraction of bonds;
//! * [`notch`] carves the triangular notch at the left border.

pub mod notch;
pub mod porosity;
pub mod triangular;

pub use triangular::Triangular;

/// Role of an atom, as bit flags in [`Network::flags`].
pub mod role {
    /// Bottom clamp: position prescribed, reaction measured.
    pub const CLAMP_BOTTOM: u8 = 1;
    /// Top clamp: position prescribed (moved by the strain steps), reaction measured.
    pub const CLAMP_TOP: u8 = 2;
    /// Border atom under viscous damping -gamma v.
    pub const DAMPED: u8 = 4;
    /// Atom removed (by the notch): it has no bonds and never moves.
    pub const REMOVED: u8 = 8;
    /// Either clamp.
    pub const CLAMPED: u8 = CLAMP_BOTTOM | CLAMP_TOP;
    /// Atoms that the integrator does not move.
    pub const FROZEN: u8 = CLAMPED | REMOVED;
}

/// The state of one bond slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[repr(u8)]
pub enum BondState {
    /// The slot has no bond (its partner lies outside the lattice).
    Absent = 0,
    /// An intact spring.
    Intact = 1,
    /// Removed before loading by the porosity.
    Porous = 2,
    /// Removed with an atom of the notch.
    Notch = 3,
    /// Broken during the test (irreversible).
    Broken = 4,
}

impl BondState {
    /// The state from its `u8` code, as stored in state files.
    pub fn from_code(code: u8) -> Option<Self> {
        Some(match code {
            0 => BondState::Absent,
            1 => BondState::Intact,
            2 => BondState::Porous,
            3 => BondState::Notch,
            4 => BondState::Broken,
            _ => return None,
        })
    }
}

/// Atoms and bonds, with everything the integrators and the analyses need.
#[derive(Clone, Debug)]
pub struct Network {
    /// Reference (unstrained) x of each site.
    pub ref_x: Vec<f64>,
    /// Reference (unstrained) y of each site.
    pub ref_y: Vec<f64>,
    /// Role flags of each atom, see [`role`].
    pub flags: Vec<u8>,
    /// First atom of each bond slot.
    pub bond_i: Vec<u32>,
    /// Second atom of each bond slot.
    pub bond_j: Vec<u32>,
    /// Rest vector r_j - r_i of each bond in the reference state (periodic
    /// images already resolved), so a bond vector is `rest + u_j - u_i`.
    pub bond_rest: Vec<[f64; 2]>,
    /// Rest length of each bond (1 on the lattice).
    pub rest_length: Vec<f64>,
    /// State of each bond slot.
    pub bond_state: Vec<BondState>,
    /// Bonds that never break (the grips next to the clamps, LAMMPS bond
    /// type 2), one flag per slot; empty when every bond may break.
    pub unbreakable: Vec<bool>,
    /// The regular lattice this network was built from, if any.
    pub lattice: Option<Triangular>,
    /// Sample length used to turn reaction forces into stress (force per unit length).
    pub length: f64,
    /// Distance between the clamped rows, used to turn displacements into strain.
    pub height: f64,
    /// Periodic box length along x, if x is periodic.
    pub periodic_x: Option<f64>,
}

impl Network {
    /// Number of atoms (including removed ones).
    pub fn atoms(&self) -> usize {
        self.ref_x.len()
    }

    /// Number of bond slots (including absent ones).
    pub fn slots(&self) -> usize {
        self.bond_i.len()
    }

    /// Number of bonds in a given state.
    pub fn count(&self, state: BondState) -> usize {
        self.bond_state.iter().filter(|&&s| s == state).count()
    }

    /// Bonds at each atom whose state `counted` takes.
    pub fn bonds_per_atom(&self, counted: impl Fn(BondState) -> bool) -> Vec<usize> {
        let mut n = vec![0; self.atoms()];
        for b in (0..self.slots()).filter(|&b| counted(self.bond_state[b])) {
            n[self.bond_i[b] as usize] += 1;
            n[self.bond_j[b] as usize] += 1;
        }
        n
    }

    /// Number of atoms present (not removed by the notch).
    pub fn present_atoms(&self) -> usize {
        self.flags.iter().filter(|&&f| f & role::REMOVED == 0).count()
    }

    /// Number of atoms with a given role bit.
    pub fn count_role(&self, bit: u8) -> usize {
        self.flags.iter().filter(|&&f| f & bit != 0).count()
    }

    /// Whether bond slot `b` may break (it is not a grip bond).
    #[inline]
    pub fn breakable(&self, b: usize) -> bool {
        self.unbreakable.get(b).is_none_or(|&u| !u)
    }

    /// Bonds that existed before loading (intact or broken since).
    pub fn loaded_bonds(&self) -> usize {
        self.count(BondState::Intact) + self.count(BondState::Broken)
    }

    /// Marks the atoms with `remove[a]` set as removed and gives their bonds
    /// the state `why`. One pass over the bonds, whatever the number of atoms.
    pub fn remove_atoms(&mut self, remove: &[bool], why: BondState) {
        for (a, &r) in remove.iter().enumerate() {
            if r {
                self.flags[a] = role::REMOVED;
            }
        }
        for b in 0..self.slots() {
            let (i, j) = (self.bond_i[b] as usize, self.bond_j[b] as usize);
            if (remove[i] || remove[j]) && self.bond_state[b] != BondState::Absent {
                self.bond_state[b] = why;
            }
        }
    }
}
