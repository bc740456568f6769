//! A patch: the atoms still out of balance once the rest of the network is
//! at its minimum, and the mobile atoms within a few bonds of them, solved
//! alone with the others held (see [`Newton::relax_until`]).

use super::{Iteration, Newton};
use crate::bond::Harmonic;
use crate::integrate::State;
use crate::lattice::{role, BondState, Network};

/// Bonds between a patch's outermost atoms and the atoms over tolerance it
/// grew from: the force on an atom outside it changes only through the
/// atoms at its border, which hardly move.
const PATCH_RADIUS: usize = 2;

/// Newton iterations of one patch.
const PATCH_ITERATIONS: usize = 200;

impl Newton {
    /// The atoms within [`PATCH_RADIUS`] intact bonds of `seeds`, the
    /// mobile ones, free; the rest held.
    pub(super) fn patch(net: &Network, seeds: &[u32]) -> Option<Self> {
        let mobile = |a: usize| net.flags[a] & role::FROZEN == 0;
        let mut free = vec![false; net.atoms()];
        for &a in seeds {
            free[a as usize] = true;
        }
        let mut grown = free.clone();
        for _ in 0..PATCH_RADIUS {
            for b in 0..net.slots() {
                if net.bond_state[b] != BondState::Intact {
                    continue;
                }
                let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
                if free[i] && mobile(j) {
                    grown[j] = true;
                }
                if free[j] && mobile(i) {
                    grown[i] = true;
                }
            }
            free.copy_from_slice(&grown);
        }
        Self::on(net, &free, Vec::new())
    }

    /// Newton iterations on these free atoms alone, until the force on
    /// them is below `force_tol` or [`PATCH_ITERATIONS`] have been done;
    /// `None` when `stop` said to give up.
    pub(super) fn relax_alone(
        &mut self,
        net: &Network,
        state: &mut State,
        spring: &Harmonic,
        force_tol: f64,
        stop: &mut dyn FnMut() -> bool,
    ) -> Option<()> {
        let (mut g, mut force, mut shift) = self.start(net, state, spring);
        for _ in 0..PATCH_ITERATIONS {
            if force.1 < force_tol {
                break;
            }
            if stop() {
                return None;
            }
            if let Iteration::Hopeless = self.iteration(net, state, spring, &mut shift, &mut g, &mut force) {
                break;
            }
        }
        Some(())
    }
}
