//! Bond breaking: which bonds over the threshold length break at a check.
//!
//! A check runs after every position update and before the forces (so a bond
//! broken at a step exerts no force in that step), over the intact bonds
//! longer than `d*` (strictly: `r^2 > d*^2`, as LAMMPS). Two rules:
//!
//! * [`BreakRule::All`] (the paper): every candidate breaks;
//! * [`BreakRule::Lammps`] (`fix bond/break`): every atom picks its longest
//!   candidate, ties going to the first in bond-id order (LAMMPS's bond order
//!   with `atom_modify sort 0 0.0`); a bond breaks only if both its atoms
//!   picked it, so an atom loses at most one bond per check.
//!
//! Breaking is irreversible: a broken bond is never a candidate again.

use crate::bond::Harmonic;
use crate::lattice::{BondState, Network};

/// Which candidates of a check break.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum BreakRule {
    /// Every bond over threshold breaks at once (the paper's rule).
    All,
    /// Mutual longest, at most one bond per atom per check (LAMMPS `fix bond/break`).
    Lammps,
}

/// A bond over threshold at a check, with its squared length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Bond slot id.
    pub bond: u32,
    /// Squared length at the check.
    pub r2: f64,
}

/// Reusable work space for [`select`], sized to the atom count.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    best_r2: Vec<f64>,
    best_bond: Vec<u32>,
}

/// Chooses which candidates break under `rule`, marks them
/// [`BondState::Broken`] in `net` and returns them in increasing id order.
///
/// `candidates` may come in any order; they are sorted by bond id first, so
/// the result does not depend on how the kernel found them.
pub fn select(
    net: &mut Network,
    candidates: &mut Vec<Candidate>,
    rule: BreakRule,
    scratch: &mut Scratch,
) -> Vec<Candidate> {
    if candidates.is_empty() {
        return Vec::new();
    }
    // Grip bonds stretch past d* without breaking.
    if !net.unbreakable.is_empty() {
        candidates.retain(|c| net.breakable(c.bond as usize));
    }
    candidates.sort_unstable_by_key(|c| c.bond);
    // A kernel may find a bond twice (threads recompute the bonds at strip edges).
    candidates.dedup_by_key(|c| c.bond);
    let broken: Vec<Candidate> = match rule {
        BreakRule::All => candidates.clone(),
        BreakRule::Lammps => {
            let n = net.atoms();
            if scratch.best_r2.len() != n {
                scratch.best_r2 = vec![0.0; n];
                scratch.best_bond = vec![u32::MAX; n];
            }
            for c in candidates.iter() {
                for a in [net.bond_i[c.bond as usize], net.bond_j[c.bond as usize]] {
                    let a = a as usize;
                    // Strict '>' keeps the first of tied bonds, like LAMMPS.
                    if c.r2 > scratch.best_r2[a] {
                        scratch.best_r2[a] = c.r2;
                        scratch.best_bond[a] = c.bond;
                    }
                }
            }
            let chosen = candidates
                .iter()
                .copied()
                .filter(|c| {
                    let b = c.bond;
                    let (i, j) = (net.bond_i[b as usize] as usize, net.bond_j[b as usize] as usize);
                    scratch.best_bond[i] == b && scratch.best_bond[j] == b
                })
                .collect();
            for c in candidates.iter() {
                for a in [net.bond_i[c.bond as usize], net.bond_j[c.bond as usize]] {
                    scratch.best_r2[a as usize] = 0.0;
                    scratch.best_bond[a as usize] = u32::MAX;
                }
            }
            chosen
        }
    };
    for c in &broken {
        net.bond_state[c.bond as usize] = BondState::Broken;
    }
    candidates.clear();
    broken
}

/// Ids of the `broken` bonds and the elastic energy they held at their
/// check (the energy a break takes out of the network).
pub fn ids_and_energy(net: &Network, broken: &[Candidate], spring: &Harmonic) -> (Vec<u32>, f64) {
    let energy = broken
        .iter()
        .map(|c| spring.energy(c.r2.sqrt(), net.rest_length[c.bond as usize]))
        .sum();
    (broken.iter().map(|c| c.bond).collect(), energy)
}
