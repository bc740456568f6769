//! Newton's method for the static limit: each iteration solves for the whole
//! displacement at once with a sparse Cholesky factorisation of the Hessian
//! (faer's supernodal LL^T; the fill-reducing ordering and the symbolic
//! analysis are done once per network and reused).
//!
//! FIRE's iterations grow with the square root of the stiffness matrix's
//! condition number, thousands a relaxation on the paper lattice. A Newton
//! iteration costs one factorisation (about a second on the paper lattice,
//! 204 549 atoms) whatever the condition number, and 3 to 7 of them relax
//! the intact lattice after a break. On a porous network near rigidity
//! percolation, chains of bonds at no tension or in compression (about to
//! buckle) make the energy far from quadratic and Newton stalls; the
//! quasi-static step then hands the relaxation over to FIRE
//! (`simulation/quasi_static_step.rs`).
//!
//! The Hessian of a bond of rest length r0, length r and direction n is
//! `K = alpha [n n^T + (1 - r0/r)(I - n n^T)]` in the blocks (i, i) and
//! (j, j), `-K` in (i, j) and (j, i). Levenberg-Marquardt's shift `mu I`
//! keeps it positive definite: the floppy parts of a diluted or cracked
//! network (a cluster no longer joined to a clamp, an atom with one bond
//! left) make it singular, and a compressed bond's transverse term is
//! negative, so that away from a minimum it may be indefinite. `mu` starts
//! at `1e-8 alpha`; it grows tenfold when the factorisation finds the
//! shifted Hessian not positive definite or the step had to be shortened
//! more than eightfold, a hundredfold when no step along the direction
//! helped, and shrinks tenfold after a full step (with a hundredfold growth
//! on a failed factorisation, the shift of the full porous sample's first
//! relaxation swung between 1e-2 and 1e-1 instead of settling). Each relaxation starts afresh, so
//! that it depends on the network and the positions alone (a strain step
//! undone and done again, or resumed from a checkpoint, gives the same bits).
//!
//! The step is at most [`MAX_MOVE`] for any atom (a trust region: along a
//! near-floppy direction the shifted Hessian's step is the force over `mu`,
//! far beyond where its quadratic model holds). From there a step
//! `u + a d` (a halved up to 12 times) is taken when it lowers the
//! energy by Armijo's sufficient decrease or lowers the norm of the force
//! without raising the energy beyond its rounding: near the minimum the
//! energy's change falls below its rounding and the force's norm decides.

use super::Relaxed;
use crate::bond::Harmonic;
use crate::integrate::{bond_vector, potential_energy, spring_forces, State};
use crate::lattice::{role, BondState, Network};
use faer::linalg::solvers::SolveCore;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Side};

/// No degree of freedom / no entry.
const NONE: u32 = u32::MAX;

/// Starting and smallest shift, in units of alpha: far below the softest
/// elastic mode of the paper lattice (~(pi/200)^2 ~ 2.5e-4), far above the
/// rounding of a factorisation of entries of order 1.
const MU_MIN: f64 = 1e-8;

/// Halvings of the step before it is given up for a larger shift.
const HALVINGS: usize = 12;

/// The largest move of an atom in one Newton step, in lattice spacings: a
/// quarter of a spacing stretches a bond 2.5 times past its breaking strain.
pub const MAX_MOVE: f64 = 0.25;

/// The shift past which no Newton step is tried (units of alpha): the
/// Hessian of bonds of stiffness alpha has no eigenvalue below -alpha, so
/// past it the trouble is not the Hessian.
const MU_MAX: f64 = 1e3;

/// Newton settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    /// Stop when the largest force on a mobile atom is below this.
    pub force_tol: f64,
    /// Give up after this many Newton iterations.
    pub max_iter: usize,
}

/// Newton's method on one network: the Hessian's sparsity pattern (every
/// bond intact or broken, between the mobile atoms: the same whenever it is
/// built, so that a run resumed from a checkpoint factorises the same
/// matrices in the same order) and its symbolic factorisation.
pub struct Newton {
    /// First degree of freedom (x; y is the next) of each atom, `NONE` for a frozen one.
    dof: Vec<u32>,
    /// Bond slots of the pattern.
    bonds: Vec<u32>,
    /// Whether each slot is in the pattern.
    in_pattern: Vec<bool>,
    /// Entries of each bond of `bonds` in `values`: (i, i) 00, 10, 11; (j, j) 00, 10, 11;
    /// the off-diagonal block (rows of the later atom, columns of the earlier) 00, 01, 10, 11.
    slots: Vec<[u32; 10]>,
    /// The diagonal entry of each degree of freedom.
    diag: Vec<u32>,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    symbolic: SymbolicLlt<usize>,
}

impl Newton {
    /// The pattern and the symbolic factorisation of `net`; `None` if it
    /// has no mobile atom (nothing to solve for) or faer cannot analyse it
    /// (out of memory).
    pub fn new(net: &Network) -> Option<Self> {
        let n = net.atoms();
        let mut dof = vec![NONE; n];
        let mut m = 0u32;
        for a in 0..n {
            if net.flags[a] & role::FROZEN == 0 {
                dof[a] = m;
                m += 2;
            }
        }
        let m = m as usize;
        if m == 0 {
            return None;
        }
        let bonds: Vec<u32> = (0..net.slots() as u32)
            .filter(|&b| matches!(net.bond_state[b as usize], BondState::Intact | BondState::Broken))
            .collect();
        let mut in_pattern = vec![false; net.slots()];
        // Lower-triangle rows of each column.
        let mut cols: Vec<Vec<u32>> = vec![Vec::new(); m];
        for d in (0..m).step_by(2) {
            cols[d].extend([d as u32, d as u32 + 1]);
            cols[d + 1].push(d as u32 + 1);
        }
        for &b in &bonds {
            in_pattern[b as usize] = true;
            let (p, q) = (
                dof[net.bond_i[b as usize] as usize],
                dof[net.bond_j[b as usize] as usize],
            );
            if p == NONE || q == NONE {
                continue;
            }
            let (hi, lo) = (p.max(q), p.min(q));
            for c in 0..2 {
                cols[(lo + c) as usize].extend([hi, hi + 1]);
            }
        }
        let mut col_ptr = Vec::with_capacity(m + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for c in cols.iter_mut() {
            c.sort_unstable();
            c.dedup();
            row_idx.extend(c.iter().map(|&r| r as usize));
            col_ptr.push(row_idx.len());
        }
        drop(cols);
        let entry = |r: u32, c: u32| -> u32 {
            let (lo, hi) = (col_ptr[c as usize], col_ptr[c as usize + 1]);
            let k = row_idx[lo..hi].binary_search(&(r as usize)).expect("in the pattern");
            (lo + k) as u32
        };
        let diag_block = |p: u32| -> [u32; 3] {
            if p == NONE {
                [NONE; 3]
            } else {
                [entry(p, p), entry(p + 1, p), entry(p + 1, p + 1)]
            }
        };
        let slots = bonds
            .iter()
            .map(|&b| {
                let (p, q) = (
                    dof[net.bond_i[b as usize] as usize],
                    dof[net.bond_j[b as usize] as usize],
                );
                let (di, dj) = (diag_block(p), diag_block(q));
                let off = if p == NONE || q == NONE {
                    [NONE; 4]
                } else {
                    let (hi, lo) = (p.max(q), p.min(q));
                    [
                        entry(hi, lo),
                        entry(hi, lo + 1),
                        entry(hi + 1, lo),
                        entry(hi + 1, lo + 1),
                    ]
                };
                [di[0], di[1], di[2], dj[0], dj[1], dj[2], off[0], off[1], off[2], off[3]]
            })
            .collect();
        let diag = (0..m as u32).map(|d| entry(d, d)).collect();
        let symbolic = {
            let pattern = SymbolicSparseColMatRef::new_checked(m, m, &col_ptr, None, &row_idx);
            SymbolicLlt::try_new(pattern, Side::Lower).ok()?
        };
        let values = vec![0.0; row_idx.len()];
        Some(Newton {
            dof,
            bonds,
            in_pattern,
            slots,
            diag,
            col_ptr,
            row_idx,
            values,
            symbolic,
        })
    }

    /// Whether the pattern holds every intact bond of `net` (it does for
    /// the network it was built from, whatever has broken since).
    pub fn covers(&self, net: &Network) -> bool {
        self.in_pattern.len() == net.slots()
            && self.dof.len() == net.atoms()
            && (0..net.slots()).all(|b| self.in_pattern[b] || net.bond_state[b] != BondState::Intact)
    }

    /// The Hessian of the intact bonds plus `mu` on the diagonal into `values`.
    fn assemble(&mut self, net: &Network, state: &State, spring: &Harmonic, mu: f64) {
        let v = &mut self.values;
        v.fill(0.0);
        for (k, &b) in self.bonds.iter().enumerate() {
            let b = b as usize;
            if net.bond_state[b] != BondState::Intact {
                continue;
            }
            let (rx, ry) = bond_vector(net, state, b);
            let r = (rx * rx + ry * ry).sqrt();
            let (nx, ny) = (rx / r, ry / r);
            let t = 1.0 - net.rest_length[b] / r;
            let a = spring.alpha;
            let (k00, k01, k11) = (
                a * (nx * nx + t * (1.0 - nx * nx)),
                a * nx * ny * (1.0 - t),
                a * (ny * ny + t * (1.0 - ny * ny)),
            );
            let s = &self.slots[k];
            for (slot, value) in s.iter().zip([k00, k01, k11, k00, k01, k11, -k00, -k01, -k01, -k11]) {
                if *slot != NONE {
                    v[*slot as usize] += value;
                }
            }
        }
        for &d in &self.diag {
            v[d as usize] += mu;
        }
    }

    /// The force on the mobile degrees of freedom, its norm and largest atom force.
    fn gather(&self, fx: &[f64], fy: &[f64], g: &mut [f64]) -> (f64, f64) {
        let (mut norm2, mut max2) = (0.0f64, 0.0f64);
        for (a, &p) in self.dof.iter().enumerate() {
            if p != NONE {
                let (x, y) = (fx[a], fy[a]);
                g[p as usize] = x;
                g[p as usize + 1] = y;
                let f2 = x * x + y * y;
                norm2 += f2;
                max2 = max2.max(f2);
            }
        }
        (norm2.sqrt(), max2.sqrt())
    }

    /// Relaxes the mobile atoms of `net` to the nearest energy minimum, as
    /// [`super::relax_until`] does with FIRE: `stop` is asked before every
    /// iteration, `None` when it said to give up (`state` is then part way).
    /// The velocities of `state` are zero afterwards. `net` must be
    /// [`covered`](Self::covers).
    pub fn relax_until(
        &mut self,
        net: &Network,
        state: &mut State,
        spring: &Harmonic,
        settings: &NewtonSettings,
        stop: &mut dyn FnMut() -> bool,
    ) -> Option<Relaxed> {
        let n = net.atoms();
        let m = self.diag.len();
        state.vx.fill(0.0);
        state.vy.fill(0.0);
        let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
        let (mut g, mut g_trial, mut d) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        spring_forces(net, state, spring, &mut fx, &mut fy);
        let (mut norm, mut max_force) = self.gather(&fx, &fy, &mut g);
        let mut energy = potential_energy(net, state, spring);
        let mut mu = MU_MIN * spring.alpha;
        for it in 0..settings.max_iter {
            if max_force < settings.force_tol {
                return Some(Relaxed {
                    iterations: it,
                    max_force,
                    converged: true,
                });
            }
            if it > 0 && stop() {
                return None;
            }
            let llt = loop {
                self.assemble(net, state, spring, mu);
                let a = SparseColMatRef::new(
                    SymbolicSparseColMatRef::new_checked(m, m, &self.col_ptr, None, &self.row_idx),
                    &self.values,
                );
                match Llt::try_new_with_symbolic(self.symbolic.clone(), a, Side::Lower) {
                    Ok(llt) => break llt,
                    Err(_) => mu *= 10.0,
                }
                if !(mu < MU_MAX * spring.alpha) {
                    // Not positive definite even so: nothing a Newton step can do.
                    return Some(Relaxed {
                        iterations: it,
                        max_force,
                        converged: false,
                    });
                }
            };
            d.copy_from_slice(&g);
            llt.solve_in_place_with_conj(Conj::No, MatMut::from_column_major_slice_mut(&mut d, m, 1));
            drop(llt);
            let slope: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
            // The step's start, to try from again.
            let (ux_start, uy_start) = (state.ux.clone(), state.uy.clone());
            let longest = (0..m / 2).map(|k| d[2 * k].hypot(d[2 * k + 1])).fold(0.0, f64::max);
            let full = if longest > MAX_MOVE { MAX_MOVE / longest } else { 1.0 };
            let mut step = full;
            let mut taken = None;
            for _ in 0..=HALVINGS {
                for (a, &p) in self.dof.iter().enumerate() {
                    if p != NONE {
                        state.ux[a] = ux_start[a] + step * d[p as usize];
                        state.uy[a] = uy_start[a] + step * d[p as usize + 1];
                    }
                }
                spring_forces(net, state, spring, &mut fx, &mut fy);
                let (norm_t, max_t) = self.gather(&fx, &fy, &mut g_trial);
                let energy_t = potential_energy(net, state, spring);
                // The rounding of a sum of positive bond energies.
                let rounding = 1e-13 * energy.abs();
                let armijo = energy_t <= energy - 1e-4 * step * slope;
                if armijo || (norm_t < norm && energy_t <= energy + rounding) {
                    taken = Some((norm_t, max_t, energy_t));
                    break;
                }
                step *= 0.5;
            }
            match taken {
                Some((norm_t, max_t, energy_t)) => {
                    (norm, max_force, energy) = (norm_t, max_t, energy_t);
                    std::mem::swap(&mut g, &mut g_trial);
                    if step == 1.0 {
                        mu = (mu / 10.0).max(MU_MIN * spring.alpha);
                    } else if step < 0.125 * full {
                        mu *= 10.0;
                    }
                }
                None => {
                    state.ux.copy_from_slice(&ux_start);
                    state.uy.copy_from_slice(&uy_start);
                    mu *= 100.0;
                }
            }
        }
        Some(Relaxed {
            iterations: settings.max_iter,
            max_force,
            converged: max_force < settings.force_tol,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Triangular;

    fn lattice() -> Network {
        Triangular {
            nx: 8,
            ny: 5,
            periodic_x: true,
        }
        .build(0)
    }

    #[test]
    fn a_network_without_mobile_atoms_has_nothing_to_solve() {
        let mut net = lattice();
        net.flags.fill(role::CLAMP_BOTTOM);
        assert!(Newton::new(&net).is_none());
    }

    #[test]
    fn the_pattern_covers_its_network_whatever_breaks_and_nothing_else() {
        let mut net = lattice();
        let newton = Newton::new(&net).unwrap();
        let b = net.bond_state.iter().position(|&s| s == BondState::Intact).unwrap();
        net.bond_state[b] = BondState::Broken;
        assert!(newton.covers(&net));
        // A network with one more atom is another network.
        let bigger = Triangular {
            nx: 9,
            ny: 5,
            periodic_x: true,
        }
        .build(0);
        assert!(!newton.covers(&bigger));
    }
}
