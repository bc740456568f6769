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
//! percolation the floppy parts (an atom on two bonds in a line, a cluster
//! hinged on one atom) move far and nonlinearly to their minimum, tens to
//! hundreds of iterations, long after the rest of the network is at its
//! minimum. So once at most a tenth of the atoms carry a force over the
//! tolerance, Newton works on patches around them alone (the atoms within
//! two bonds of them free, the others held: `patch.rs`), a factorisation of the patch
//! alone an iteration, then the whole network's force again. Where Newton
//! stalls even so, the quasi-static step hands the relaxation over to FIRE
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

mod patch;

use super::Relaxed;
use crate::bond::Harmonic;
use crate::integrate::{bond_vector, State};
use crate::lattice::{role, BondState, Network};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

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

/// A patch is solved instead of the whole network when at most this share
/// of the free atoms carry a force over the tolerance.
const PATCH_SHARE: usize = 10;

/// Patches of one relaxation, after which it ends unconverged (for FIRE
/// to finish: on the full porous lattice's first relaxation the last 45
/// atoms out of balance, a floppy part, kept Newton at 1e-8 for 50
/// iterations after the hundredth patch; FIRE finished them in 46).
const PATCH_ROUNDS: usize = 100;

/// Newton settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonSettings {
    /// Stop when the largest force on a mobile atom is below this.
    pub force_tol: f64,
    /// Give up after this many Newton iterations of the whole network.
    pub max_iter: usize,
    /// Whether patches around the atoms still over the tolerance are
    /// solved alone once few are left (see [`Newton::relax_until`]).
    pub patches: bool,
}

/// Newton's method on a set of free atoms of one network (the others held
/// where they are): the Hessian's sparsity pattern (every bond intact or
/// broken with a free end: for the whole network the same whenever it is
/// built, so that a run resumed from a checkpoint factorises the same
/// matrices in the same order) and its symbolic factorisation.
pub struct Newton {
    /// First degree of freedom (x; y is the next) of each atom, `NONE` for a held one.
    dof: Vec<u32>,
    /// The free atoms, ascending.
    free: Vec<u32>,
    /// Bond slots of the pattern, ascending.
    bonds: Vec<u32>,
    /// Bond slots intact or broken when the pattern was made (what it covers).
    covered: Vec<bool>,
    /// Entries of each bond of `bonds` in `values`: (i, i) 00, 10, 11; (j, j) 00, 10, 11;
    /// the off-diagonal block (rows of the later atom, columns of the earlier) 00, 01, 10, 11.
    slots: Vec<[u32; 10]>,
    /// The diagonal entry of each degree of freedom.
    diag: Vec<u32>,
    /// The lower triangle's pattern, checked once.
    pattern: SymbolicSparseColMat<usize>,
    values: Vec<f64>,
    symbolic: SymbolicCholesky<usize>,
    /// The factor's values and the factorisation's and solve's workspace,
    /// kept from one iteration to the next: fresh memory each factorisation
    /// took about a tenth of an avalanche round of the full intact row in
    /// page faults (a profile); its first four strain steps 10.9 s against
    /// 11.8 s, side by side, the same bits.
    factor: Vec<f64>,
    workspace: MemBuffer,
    /// The step, a trial's force and the step's start, kept likewise.
    d: Vec<f64>,
    g_trial: Vec<f64>,
    start: Vec<[f64; 2]>,
}

/// Levenberg-Marquardt's shift, carried from one iteration to the next.
struct Shift {
    mu: f64,
}

/// How one Newton iteration ended.
enum Iteration {
    /// A step was taken, or none helped and the shift grew.
    Went,
    /// Not positive definite below `MU_MAX`: nothing a Newton step can do.
    Hopeless,
}

impl Newton {
    /// The pattern and the symbolic factorisation of `net` with its mobile
    /// atoms free; `None` if it has no mobile atom (nothing to solve for)
    /// or faer cannot analyse it (out of memory).
    pub fn new(net: &Network) -> Option<Self> {
        let free: Vec<bool> = net.flags.iter().map(|&f| f & role::FROZEN == 0).collect();
        let covered = net
            .bond_state
            .iter()
            .map(|s| matches!(s, BondState::Intact | BondState::Broken))
            .collect();
        Self::on(net, &free, covered)
    }

    /// Newton on the atoms `is_free` says, `covered` the slots it is to
    /// answer for (see [`Self::covers`]; empty for a patch).
    fn on(net: &Network, is_free: &[bool], covered: Vec<bool>) -> Option<Self> {
        let n = net.atoms();
        let mut dof = vec![NONE; n];
        let mut free = Vec::new();
        let mut m = 0u32;
        for a in 0..n {
            if is_free[a] {
                dof[a] = m;
                free.push(a as u32);
                m += 2;
            }
        }
        let m = m as usize;
        if m == 0 {
            return None;
        }
        let bonds: Vec<u32> = (0..net.slots())
            .filter(|&b| {
                matches!(net.bond_state[b], BondState::Intact | BondState::Broken)
                    && (is_free[net.bond_i[b] as usize] || is_free[net.bond_j[b] as usize])
            })
            .map(|b| b as u32)
            .collect();
        // Lower-triangle rows of each column.
        let mut cols: Vec<Vec<u32>> = vec![Vec::new(); m];
        for d in (0..m).step_by(2) {
            cols[d].extend([d as u32, d as u32 + 1]);
            cols[d + 1].push(d as u32 + 1);
        }
        let ends = |b: u32| {
            (
                dof[net.bond_i[b as usize] as usize],
                dof[net.bond_j[b as usize] as usize],
            )
        };
        for &b in &bonds {
            let (p, q) = ends(b);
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
                let (p, q) = ends(b);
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
        let values = vec![0.0; row_idx.len()];
        let pattern = SymbolicSparseColMat::new_checked(m, m, col_ptr, None, row_idx);
        // faer's defaults (AMD ordering, supernodal), as its `SymbolicLlt`.
        let symbolic =
            factorize_symbolic_cholesky(pattern.as_ref(), Side::Lower, Default::default(), Default::default()).ok()?;
        let mut factor = Vec::new();
        factor.try_reserve_exact(symbolic.len_val()).ok()?;
        factor.resize(symbolic.len_val(), 0.0);
        let need = symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let workspace = MemBuffer::try_new(need).ok()?;
        let n_free = free.len();
        Some(Newton {
            dof,
            free,
            bonds,
            covered,
            slots,
            diag,
            pattern,
            values,
            symbolic,
            factor,
            workspace,
            d: vec![0.0; m],
            g_trial: vec![0.0; m],
            start: vec![[0.0; 2]; n_free],
        })
    }

    /// Whether the pattern holds every intact bond of `net` (it does for
    /// the network it was built from, whatever has broken since).
    pub fn covers(&self, net: &Network) -> bool {
        self.covered.len() == net.slots()
            && self.dof.len() == net.atoms()
            && (0..net.slots()).all(|b| self.covered[b] || net.bond_state[b] != BondState::Intact)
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

    /// The force on the free atoms into `g` (x, y by degree of freedom),
    /// its norm and the largest atom force. The pattern holds every bond
    /// of a free atom, so these are the whole forces, summed in slot order
    /// as [`crate::integrate::spring_forces`] sums them.
    fn forces(&self, net: &Network, state: &State, spring: &Harmonic, g: &mut [f64]) -> (f64, f64) {
        g.fill(0.0);
        for &b in &self.bonds {
            let b = b as usize;
            if net.bond_state[b] != BondState::Intact {
                continue;
            }
            let (rx, ry) = bond_vector(net, state, b);
            let (f_x, f_y) = spring.force(rx, ry, net.rest_length[b]);
            let (p, q) = (self.dof[net.bond_i[b] as usize], self.dof[net.bond_j[b] as usize]);
            if p != NONE {
                g[p as usize] += f_x;
                g[p as usize + 1] += f_y;
            }
            if q != NONE {
                g[q as usize] -= f_x;
                g[q as usize + 1] -= f_y;
            }
        }
        let (mut norm2, mut max2) = (0.0f64, 0.0f64);
        for f in g.chunks_exact(2) {
            let f2 = f[0] * f[0] + f[1] * f[1];
            norm2 += f2;
            max2 = max2.max(f2);
        }
        (norm2.sqrt(), max2.sqrt())
    }

    /// The energy of the pattern's intact bonds (every bond a free atom's move changes).
    fn energy(&self, net: &Network, state: &State, spring: &Harmonic) -> f64 {
        let mut e = 0.0;
        for &b in &self.bonds {
            let b = b as usize;
            if net.bond_state[b] == BondState::Intact {
                let (rx, ry) = bond_vector(net, state, b);
                e += spring.energy((rx * rx + ry * ry).sqrt(), net.rest_length[b]);
            }
        }
        e
    }

    /// The free atoms on which the force `g` is at least `tol`.
    fn over(&self, g: &[f64], tol: f64) -> Vec<u32> {
        let tol2 = tol * tol;
        self.free
            .iter()
            .zip(g.chunks_exact(2))
            .filter(|(_, f)| f[0] * f[0] + f[1] * f[1] >= tol2)
            .map(|(&a, _)| a)
            .collect()
    }

    /// One Newton iteration from `state`, whose force on the free atoms is
    /// `g` (updated, with `force` = (norm, largest), to the new state's).
    fn iteration(
        &mut self,
        net: &Network,
        state: &mut State,
        spring: &Harmonic,
        shift: &mut Shift,
        g: &mut Vec<f64>,
        force: &mut (f64, f64),
    ) -> Iteration {
        let m = self.diag.len();
        loop {
            self.assemble(net, state, spring, shift.mu);
            let a = SparseColMatRef::new(self.pattern.as_ref(), &self.values);
            let stack = MemStack::new(&mut self.workspace);
            let factorised = self
                .symbolic
                .factorize_numeric_llt(
                    &mut self.factor,
                    a,
                    Side::Lower,
                    Default::default(),
                    Par::Seq,
                    stack,
                    Default::default(),
                )
                .is_ok();
            if factorised {
                break;
            }
            shift.mu *= 10.0;
            if !(shift.mu < MU_MAX * spring.alpha) {
                return Iteration::Hopeless;
            }
        }
        let (mut d, mut g_trial, mut start) = (
            std::mem::take(&mut self.d),
            std::mem::take(&mut self.g_trial),
            std::mem::take(&mut self.start),
        );
        d.copy_from_slice(g);
        LltRef::new(&self.symbolic, &self.factor).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(&mut d, m, 1),
            Par::Seq,
            MemStack::new(&mut self.workspace),
        );
        let slope: f64 = g.iter().zip(&d).map(|(a, b)| a * b).sum();
        // The step's start, to try from again.
        for (s, &a) in start.iter_mut().zip(&self.free) {
            *s = [state.ux[a as usize], state.uy[a as usize]];
        }
        let energy = self.energy(net, state, spring);
        let longest = d.chunks_exact(2).map(|s| s[0].hypot(s[1])).fold(0.0, f64::max);
        let full = if longest > MAX_MOVE { MAX_MOVE / longest } else { 1.0 };
        let mut step = full;
        let mut went = false;
        for _ in 0..=HALVINGS {
            for (k, &a) in self.free.iter().enumerate() {
                state.ux[a as usize] = start[k][0] + step * d[2 * k];
                state.uy[a as usize] = start[k][1] + step * d[2 * k + 1];
            }
            let trial = self.forces(net, state, spring, &mut g_trial);
            let energy_t = self.energy(net, state, spring);
            // The rounding of a sum of positive bond energies.
            let rounding = 1e-13 * energy.abs();
            let armijo = energy_t <= energy - 1e-4 * step * slope;
            if armijo || (trial.0 < force.0 && energy_t <= energy + rounding) {
                *force = trial;
                std::mem::swap(g, &mut g_trial);
                if step == 1.0 {
                    shift.mu = (shift.mu / 10.0).max(MU_MIN * spring.alpha);
                } else if step < 0.125 * full {
                    shift.mu *= 10.0;
                }
                went = true;
                break;
            }
            step *= 0.5;
        }
        if !went {
            for (k, &a) in self.free.iter().enumerate() {
                state.ux[a as usize] = start[k][0];
                state.uy[a as usize] = start[k][1];
            }
            shift.mu *= 100.0;
        }
        (self.d, self.g_trial, self.start) = (d, g_trial, start);
        Iteration::Went
    }

    /// Relaxes the mobile atoms of `net` to the nearest energy minimum, as
    /// [`super::relax_until`] does with FIRE: `stop` is asked before every
    /// iteration, `None` when it said to give up (`state` is then part way).
    /// Once at most a tenth of the atoms carry a force over the tolerance
    /// (the rest of the network is at its minimum; what is left are
    /// floppy parts, whose nonlinear motion takes many iterations), Newton
    /// works on a patch around them alone, a small factorisation an
    /// iteration, and comes back to the whole network when a patch did not
    /// leave fewer atoms over the tolerance. It ends unconverged after
    /// `max_iter` iterations of the whole network or `PATCH_ROUNDS` (100)
    /// patches. The velocities of `state` are zero afterwards. `net` must
    /// be [`covered`](Self::covers).
    pub fn relax_until(
        &mut self,
        net: &Network,
        state: &mut State,
        spring: &Harmonic,
        settings: &NewtonSettings,
        stop: &mut dyn FnMut() -> bool,
    ) -> Option<Relaxed> {
        state.vx.fill(0.0);
        state.vy.fill(0.0);
        let (mut g, mut force, mut shift) = self.start(net, state, spring);
        let (mut iterations, mut patches, mut over_before) = (0, 0, usize::MAX);
        let mut asked = false;
        loop {
            if force.1 < settings.force_tol || iterations == settings.max_iter || patches == PATCH_ROUNDS {
                return Some(Relaxed {
                    iterations,
                    max_force: force.1,
                    converged: force.1 < settings.force_tol,
                });
            }
            if asked && stop() {
                return None;
            }
            asked = true;
            let over = self.over(&g, settings.force_tol);
            if settings.patches && over.len() * PATCH_SHARE <= self.free.len() && over.len() < over_before {
                over_before = over.len();
                patches += 1;
                if let Some(mut patch) = Newton::patch(net, &over) {
                    patch.relax_alone(net, state, spring, settings.force_tol, stop)?;
                    force = self.forces(net, state, spring, &mut g);
                    continue;
                }
            }
            over_before = usize::MAX;
            iterations += 1;
            if let Iteration::Hopeless = self.iteration(net, state, spring, &mut shift, &mut g, &mut force) {
                return Some(Relaxed {
                    iterations,
                    max_force: force.1,
                    converged: false,
                });
            }
        }
    }

    /// The force on the free atoms (by degree of freedom), its norm and
    /// largest atom force, and the shift a relaxation starts from.
    fn start(&self, net: &Network, state: &State, spring: &Harmonic) -> (Vec<f64>, (f64, f64), Shift) {
        let mut g = vec![0.0; self.diag.len()];
        let force = self.forces(net, state, spring, &mut g);
        let shift = Shift {
            mu: MU_MIN * spring.alpha,
        };
        (g, force, shift)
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
