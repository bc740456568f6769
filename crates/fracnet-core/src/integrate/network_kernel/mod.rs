//! The network kernel: leap-frog on any network of bonds (a network read
//! from a LAMMPS data file: random, diluted, a lattice of another code).
//!
//! At build the atoms are put in an order of their own (`renumber.rs`:
//! slabs across the long axis, mobile atoms in whole blocks of [`BLOCK`]),
//! and the bonds into a table of slots per block of atoms
//! (`neighbour_table.rs`: every bond once per mobile end, rows of `BLOCK`
//! lanes, rows whose lanes meet their neighbours at one offset read them
//! with vector loads, the others gather). Where fewer than
//! [`MIN_OFFSET_SHARE`] of the slots lie in rows of one offset (a random
//! network), the table is built again on the order sorted by bond count
//! within windows, whose gathering rows have little padding. A step is one pass over the blocks (`atom_pass.rs`): a block's
//! force is the sum over its rows, then its kick and drift write the other
//! of two position buffers, so no block waits for another and blocks run
//! on any thread (`crew.rs`: the threads, started once for a run of steps,
//! each on a run of blocks of about equal work). The frozen atoms (clamps, removed atoms) move after the
//! pass; the clamps' reactions are summed from their own bonds when a step
//! is sampled or the clamps are moving.
//!
//! Breaking as in the lattice kernel: under rule `all` the test of a step's
//! start positions is fused into its pass (the bond over d* exerts no force
//! and breaks), a step after a measurement (kick dt/2) and every step under
//! rule `lammps` is followed by a test of its end positions over all bonds
//! (the reference kernel's and LAMMPS's check).
//!
//! The order is invisible: the state is moved into the kernel's order when
//! a run of steps starts and back when it ends, bonds keep their ids, the
//! thermostat's noise is drawn per network atom, the clamp reactions are
//! summed in network order. On the portable path the f64 kernel's
//! trajectory is the reference kernel's to the bit (an atom's bonds summed
//! in bond id order; its sampled kinetic energy and energy flows are sums in
//! another order, equal to rounding); on every path any thread count gives the same bits.

use super::{Advance, Dynamics, EnergyFlows, Kernel, Precision, Sample, Sampling, SimdPath, State, StepReport};
use crate::breaking::{self, BreakRule, Candidate};
use crate::lattice::{role, BondState, Network};
use atom_pass::{Pass, Sums};
use crew::{Crew, Job};
use neighbour_table::{bond_counts, clamp_of, tabled, Table};
use renumber::Numbering;

mod atom_pass;
mod crew;
mod neighbour_table;
mod paths;
mod real;
mod renumber;

use real::Real;

/// Atoms per block: the lanes of one row of the table. Four AVX-512 f64
/// registers (two f32) a row, so that the compiler's loop over the lanes is
/// whole vectors; the force accumulators of a block stay in L1.
pub const BLOCK: usize = 32;

/// Below this share of the slots in rows of one offset, the table is built
/// on the order sorted by bond count, whose rows have less padding.
pub const MIN_OFFSET_SHARE: f64 = 0.5;

/// Smallest share of the atoms the automatic thread count hands a thread
/// (as the lattice kernel's strips: below it a thread's start costs about
/// what its share of a step does).
pub const AUTO_THREAD_ATOMS: usize = 16_000;

/// The network kernel for `precision` (f32 state for [`Precision::F32`])
/// on `threads` threads (0: one per [`AUTO_THREAD_ATOMS`] atoms, at most the cores).
pub fn build(net: &Network, threads: usize, precision: Precision, simd: SimdPath) -> Box<dyn Kernel> {
    match precision {
        Precision::F32 => Box::new(NetworkKernel::<f32>::new(net, threads, precision, simd)),
        _ => Box::new(NetworkKernel::<f64>::new(net, threads, precision, simd)),
    }
}

/// The kernel's order of the atoms (`renumber.rs`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Slabs, unless fewer than [`MIN_OFFSET_SHARE`] of the slots then lie
    /// in rows of one offset: then sorted by bond count ([`NetworkKernel::new`]).
    Auto,
    /// Slabs, each in order along the short axis.
    Slabs,
    /// Slabs, the atoms sorted by bond count within windows of blocks.
    ByBonds,
}

/// The network kernel on an f64 state (precisions `f64` and `mixed`) or an f32 one.
#[allow(private_bounds)]
pub struct NetworkKernel<T: Real> {
    num: Numbering,
    table: Table<T>,
    /// Damping coefficient of each mobile place, for the damping `g_of`.
    g: Vec<T>,
    g_of: f64,
    /// Whether each block has a damped place (a nonzero `g`).
    g_block: Vec<bool>,
    /// Whether each mobile place is damped.
    damped: Vec<bool>,
    /// The two position buffers, x and y; `cur` is the one of the current positions.
    ux: [Vec<T>; 2],
    uy: [Vec<T>; 2],
    cur: usize,
    vx: Vec<T>,
    vy: Vec<T>,
    /// Per frozen place (from `num.mobile` on): 0 still, 1 bottom clamp, 2 top clamp.
    clamp: Vec<u8>,
    /// The clamp atoms (network ids, in order) and their tabled bonds.
    clamp_atoms: Vec<u32>,
    clamp_bonds: Vec<Vec<u32>>,
    /// Bonds between atoms of different frozen groups (they stretch as the clamps move).
    frozen_bonds: Vec<u32>,
    /// The y forces of the clamp atoms, zero elsewhere (network order).
    fy_clamp: Vec<f64>,
    sums: Vec<Sums>,
    candidates: Vec<Candidate>,
    scratch: breaking::Scratch,
    threads: usize,
    /// The blocks of each thread (the calling thread's first).
    runs: Vec<std::ops::Range<usize>>,
    mixed: bool,
    simd: SimdPath,
}

#[allow(private_bounds)]
impl<T: Real> NetworkKernel<T> {
    /// A kernel for `net` (`precision` `mixed` on an f64 state).
    pub fn new(net: &Network, threads: usize, precision: Precision, simd: SimdPath) -> Self {
        Self::with_order(net, threads, precision, simd, Order::Auto)
    }

    /// [`NetworkKernel::new`] on the order `order`.
    pub fn with_order(net: &Network, threads: usize, precision: Precision, simd: SimdPath, order: Order) -> Self {
        let bonds = bond_counts(net);
        let mut num = Numbering::new(net, &bonds, order == Order::ByBonds);
        let mut table = Table::new(net, &num);
        if order == Order::Auto && table.offset_share() < MIN_OFFSET_SHARE {
            num = Numbering::new(net, &bonds, true);
            table = Table::new(net, &num);
        }
        let places = num.places();
        // The gathers take 32-bit signed indices.
        assert!(
            places < i32::MAX as usize,
            "{places} atoms: the network kernel takes fewer than 2^31"
        );
        let clamp = num.order[num.mobile..]
            .iter()
            .map(|&a| clamp_of(net.flags[a as usize]))
            .collect();
        let clamp_atoms: Vec<u32> = (0..net.atoms() as u32)
            .filter(|&a| net.flags[a as usize] & role::CLAMPED != 0)
            .collect();
        let mut clamp_bonds = vec![Vec::new(); clamp_atoms.len()];
        let mut frozen_bonds = Vec::new();
        let at: std::collections::HashMap<u32, usize> = clamp_atoms.iter().enumerate().map(|(k, &a)| (a, k)).collect();
        for b in (0..net.slots()).filter(|&b| tabled(net, b)) {
            let (i, j) = (net.bond_i[b], net.bond_j[b]);
            for a in [i, j] {
                if let Some(&k) = at.get(&a) {
                    clamp_bonds[k].push(b as u32);
                }
            }
            let (fi, fj) = (net.flags[i as usize], net.flags[j as usize]);
            if fi & role::FROZEN != 0 && fj & role::FROZEN != 0 && clamp_of(fi) != clamp_of(fj) {
                frozen_bonds.push(b as u32);
            }
        }
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let blocks = table.blocks();
        let threads = match threads {
            0 => (net.atoms() / AUTO_THREAD_ATOMS).clamp(1, cores),
            t => t,
        }
        .clamp(1, blocks.max(1));
        let runs = crew::runs_of(&table.block_row, threads);
        NetworkKernel {
            g: Vec::new(),
            g_of: f64::NAN,
            g_block: Vec::new(),
            damped: (0..num.mobile)
                .map(|p| num.order[p] != renumber::PADDING && net.flags[num.order[p] as usize] & role::DAMPED != 0)
                .collect(),
            ux: [vec![T::ZERO; places], vec![T::ZERO; places]],
            uy: [vec![T::ZERO; places], vec![T::ZERO; places]],
            cur: 0,
            vx: vec![T::ZERO; places],
            vy: vec![T::ZERO; places],
            clamp,
            clamp_atoms,
            clamp_bonds,
            frozen_bonds,
            fy_clamp: vec![0.0; net.atoms()],
            sums: vec![Sums::default(); blocks],
            candidates: Vec::new(),
            scratch: breaking::Scratch::default(),
            threads,
            runs,
            mixed: T::PRECISION == Precision::F64 && precision == Precision::Mixed,
            simd,
            num,
            table,
        }
    }

    /// The share of the bonds' slots in rows of one offset (read with vector
    /// loads; the others are gathered).
    pub fn offset_share(&self) -> f64 {
        self.table.offset_share()
    }

    /// Copies the state into the kernel's order and type.
    fn load(&mut self, s: &State) {
        let num = &self.num;
        num.load(&s.ux, &mut self.ux[self.cur], T::ZERO, T::of);
        num.load(&s.uy, &mut self.uy[self.cur], T::ZERO, T::of);
        num.load(&s.vx, &mut self.vx, T::ZERO, T::of);
        num.load(&s.vy, &mut self.vy, T::ZERO, T::of);
        let (cur, other) = pair(&mut self.ux, self.cur, 1 - self.cur);
        other.copy_from_slice(cur);
        let (cur, other) = pair(&mut self.uy, self.cur, 1 - self.cur);
        other.copy_from_slice(cur);
    }

    /// Writes the state back into the network's order (the frozen atoms
    /// only where they moved, so that an f32 kernel leaves a still clamp's
    /// f64 position as it was).
    fn store(&self, s: &mut State, moved: bool) {
        let m = if moved { self.num.places() } else { self.num.mobile };
        let order = &self.num.order[..m];
        let put = |src: &[T], dst: &mut [f64]| {
            for (&a, &v) in order.iter().zip(src) {
                if a != renumber::PADDING {
                    dst[a as usize] = v.wide();
                }
            }
        };
        put(&self.ux[self.cur], &mut s.ux);
        put(&self.uy[self.cur], &mut s.uy);
        put(&self.vx, &mut s.vx);
        put(&self.vy, &mut s.vy);
    }

    /// r^2 of bond `b` at the positions `ux`, `uy` (kernel order), as the
    /// slot of its first atom computes it.
    fn r2(&self, net: &Network, ux: &[T], uy: &[T], b: usize) -> T {
        let (i, j) = (
            self.num.rank[net.bond_i[b] as usize] as usize,
            self.num.rank[net.bond_j[b] as usize] as usize,
        );
        let [ex, ey] = net.bond_rest[b];
        let rx = T::of(ex) + (ux[j] - ux[i]);
        let ry = T::of(ey) + (uy[j] - uy[i]);
        rx * rx + ry * ry
    }

    /// The breaking test of the bonds `bonds` at the current positions;
    /// pushes the candidates.
    fn check(&mut self, net: &Network, dstar: T, bonds: impl Iterator<Item = usize>) {
        let (ux, uy) = (&self.ux[self.cur], &self.uy[self.cur]);
        for b in bonds {
            if net.bond_state[b] == BondState::Intact && net.breakable(b) {
                let r2 = self.r2(net, ux, uy, b);
                let lim = dstar * T::of(net.rest_length[b]);
                if r2 > lim * lim {
                    self.candidates.push(Candidate {
                        bond: b as u32,
                        r2: r2.wide(),
                    });
                }
            }
        }
    }

    /// The breaking test of every bond.
    fn check_all(&mut self, net: &Network, dstar: T) {
        self.check(net, dstar, 0..net.slots());
    }

    /// The breaking test of the bonds between frozen atoms that move apart.
    fn check_frozen(&mut self, net: &Network, dstar: T) {
        let frozen = std::mem::take(&mut self.frozen_bonds);
        self.check(net, dstar, frozen.iter().map(|&b| b as usize));
        self.frozen_bonds = frozen;
    }

    /// Breaks the chosen candidates; their ids and the energy they held.
    fn apply_breaks(&mut self, net: &mut Network, d: &Dynamics) -> (Vec<u32>, f64) {
        if self.candidates.is_empty() {
            return (Vec::new(), 0.0);
        }
        let broken = breaking::select(net, &mut self.candidates, d.rule, &mut self.scratch);
        let (ids, energy) = breaking::ids_and_energy(net, &broken, &d.spring);
        self.table.cut(&ids);
        (ids, energy)
    }

    /// The y spring forces on the clamp atoms at the current positions,
    /// each summed over its bonds in id order (as the reference kernel).
    fn clamp_forces(&mut self, net: &Network, d: &Dynamics) {
        let (ux, uy) = (&self.ux[self.cur], &self.uy[self.cur]);
        for (k, &a) in self.clamp_atoms.iter().enumerate() {
            let mut fy = 0.0;
            for &b in &self.clamp_bonds[k] {
                let b = b as usize;
                if net.bond_state[b] != BondState::Intact {
                    continue;
                }
                let (i, j) = (
                    self.num.rank[net.bond_i[b] as usize] as usize,
                    self.num.rank[net.bond_j[b] as usize] as usize,
                );
                let [ex, ey] = net.bond_rest[b];
                let rx = ex + (ux[j].wide() - ux[i].wide());
                let ry = ey + (uy[j].wide() - uy[i].wide());
                let (_, f) = d.spring.force(rx, ry, net.rest_length[b]);
                if net.bond_i[b] == a {
                    fy += f;
                } else {
                    fy -= f;
                }
            }
            self.fy_clamp[a as usize] = fy;
        }
    }

    /// One step of the kernel's arrays from integer time `step`.
    #[allow(clippy::too_many_arguments)]
    fn step_arrays(
        &mut self,
        crew: Option<&Crew<T>>,
        net: &mut Network,
        step: u64,
        d: &Dynamics,
        kick: f64,
        want_sample: bool,
    ) -> StepReport {
        let fuse = d.rule == BreakRule::All && kick == d.dt;
        let dstar = T::of(d.break_length);
        // The fused test of the frozen atoms' bonds, which have no slots.
        if fuse && !self.frozen_bonds.is_empty() {
            self.check_frozen(net, dstar);
        }
        if self.g_of.to_bits() != d.gamma.to_bits() {
            self.g = self
                .damped
                .iter()
                .map(|&on| if on { T::of(d.gamma) } else { T::ZERO })
                .collect();
            self.g_of = d.gamma;
            self.g_block = self.g.chunks(BLOCK).map(|g| g.iter().any(|&x| x != T::ZERO)).collect();
        }
        self.pass(crew, step, d, kick, want_sample, fuse, dstar);
        let mut flows = EnergyFlows::default();
        let mut v2 = 0.0;
        for s in &self.sums {
            v2 += s.v2;
            flows.damping += s.damping;
            flows.thermostat += s.thermostat;
        }
        let (mut broken, mut energy) = if fuse {
            self.apply_breaks(net, d)
        } else {
            (Vec::new(), 0.0)
        };
        let moving = d.clamp_velocity != [0.0, 0.0];
        let reactions = (want_sample || moving).then(|| {
            self.clamp_forces(net, d);
            crate::measure::clamp_reactions(net, &self.fy_clamp)
        });
        if moving {
            for &a in &self.clamp_atoms {
                let v = d.clamp_velocity[usize::from(net.flags[a as usize] & role::CLAMP_TOP != 0)];
                flows.clamp_work -= self.fy_clamp[a as usize] * v * kick;
            }
        }
        self.move_frozen(d);
        if !fuse {
            self.check_all(net, dstar);
            (broken, energy) = self.apply_breaks(net, d);
        }
        flows.breaking = energy;
        let sample = match reactions {
            Some((top_force, bottom_force)) if want_sample => Some(Sample {
                kinetic_energy: 0.5 * v2,
                top_force,
                bottom_force,
            }),
            _ => None,
        };
        StepReport { broken, sample, flows }
    }

    /// The pass over the blocks, one run of blocks per thread (the calling
    /// thread's, and the crew's); leaves the new positions of the mobile
    /// places in the other buffer and the fused test's candidates in
    /// `candidates`.
    #[allow(clippy::too_many_arguments)]
    fn pass(
        &mut self,
        crew: Option<&Crew<T>>,
        step: u64,
        d: &Dynamics,
        kick: f64,
        want_sample: bool,
        fuse: bool,
        dstar: T,
    ) {
        let other = 1 - self.cur;
        let (cur_x, new_x) = pair(&mut self.ux, self.cur, other);
        let (cur_y, new_y) = pair(&mut self.uy, self.cur, other);
        let pass = Pass {
            t: &self.table,
            g: &self.g,
            g_block: &self.g_block,
            order: &self.num.order,
            ux: cur_x,
            uy: cur_y,
            dstar,
            fuse,
            alpha: T::of(d.spring.alpha),
            kick: T::of(kick),
            kick64: kick,
            dt: T::of(d.dt),
            half: T::of(0.5 * d.dt),
            want_sample,
            thermostat: d.langevin.map(|l| (l, l.amplitude(d.dt))),
            step,
        };
        let job = Job {
            pass: std::ptr::from_ref(&pass).cast::<Pass<'static, T>>(),
            ux: new_x.as_mut_ptr(),
            uy: new_y.as_mut_ptr(),
            vx: self.vx.as_mut_ptr(),
            vy: self.vy.as_mut_ptr(),
            sums: self.sums.as_mut_ptr(),
            isa: self.simd.isa(),
            mixed: self.mixed,
        };
        if let Some(crew) = crew {
            // SAFETY: the crew's last step was waited for (below); `pass` and
            // the arrays outlive the wait below, and this thread steps only
            // its own run, which no worker has.
            unsafe { crew.hand_out(Some(job)) };
        }
        let mine = if crew.is_some() {
            self.runs[0].clone()
        } else {
            0..self.table.blocks()
        };
        let candidates = &mut self.candidates;
        // The workers read `pass` until their ends are waited for: this
        // thread waits for them even if its own run panics.
        let own = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            // SAFETY: the arrays hold every block (`sums` one per block, the
            // others every place), `pass` lives past this call, and the
            // crew's workers step only their own runs.
            unsafe { crew::run_blocks(&job, mine, candidates) }
        }));
        if let Some(crew) = crew {
            crew.wait(candidates);
        }
        if let Err(panic) = own {
            std::panic::resume_unwind(panic);
        }
    }

    /// Runs `f` with a crew of the kernel's threads past the first (none on
    /// one thread), started once for all the steps `f` takes.
    fn with_crew<R>(&mut self, f: impl FnOnce(&mut Self, Option<&Crew<T>>) -> R) -> R {
        let runs = self.runs.clone();
        crew::with_crew(&runs, self, f)
    }

    /// The frozen places into the other buffer (the clamps moved by dt
    /// times their velocity), which becomes the current one.
    fn move_frozen(&mut self, d: &Dynamics) {
        let (cur, other, mobile) = (self.cur, 1 - self.cur, self.num.mobile);
        for (k, &c) in self.clamp.iter().enumerate() {
            let p = mobile + k;
            self.ux[other][p] = self.ux[cur][p];
            let v = match c {
                0 => 0.0,
                c => d.clamp_velocity[usize::from(c - 1)],
            };
            self.uy[other][p] = if v == 0.0 {
                self.uy[cur][p]
            } else {
                T::of(self.uy[cur][p].wide() + d.dt * v)
            };
        }
        self.cur = other;
    }

    /// Whether the clamps move under `d` (a frozen place then changes).
    fn moves(d: &Dynamics) -> bool {
        d.clamp_velocity != [0.0, 0.0]
    }

    /// The breaking test of every bond at the positions of `s` (network order).
    fn check_state(&mut self, net: &Network, s: &State, dstar: T) {
        for b in 0..net.slots() {
            if net.bond_state[b] == BondState::Intact && net.breakable(b) {
                let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
                let [ex, ey] = net.bond_rest[b];
                let rx = T::of(ex) + (T::of(s.ux[j]) - T::of(s.ux[i]));
                let ry = T::of(ey) + (T::of(s.uy[j]) - T::of(s.uy[i]));
                let r2 = rx * rx + ry * ry;
                let lim = dstar * T::of(net.rest_length[b]);
                if r2 > lim * lim {
                    self.candidates.push(Candidate {
                        bond: b as u32,
                        r2: r2.wide(),
                    });
                }
            }
        }
    }
}

impl<T: Real> Kernel for NetworkKernel<T> {
    fn step(&mut self, net: &mut Network, s: &mut State, d: &Dynamics, kick: f64, want_sample: bool) -> StepReport {
        self.load(s);
        let report = self.with_crew(|k, crew| k.step_arrays(crew, net, s.step, d, kick, want_sample));
        s.step += 1;
        self.store(s, Self::moves(d));
        report
    }

    fn advance(
        &mut self,
        net: &mut Network,
        s: &mut State,
        d: &Dynamics,
        n: u64,
        kick_first: bool,
        sampling: Sampling,
        out: &mut Advance,
    ) {
        self.load(s);
        self.with_crew(|kernel, crew| {
            for k in 0..n {
                let first_half = kick_first && k == 0;
                let kick = if first_half { 0.5 * d.dt } else { d.dt };
                let fused = d.rule == BreakRule::All && kick == d.dt;
                let report = kernel.step_arrays(crew, net, s.step, d, kick, sampling.takes(k) && !first_half);
                s.step += 1;
                // A fused test broke its bonds at the step's start positions.
                out.add(if fused { s.step - 1 } else { s.step }, report);
            }
        });
        self.store(s, Self::moves(d));
    }

    fn sync_bonds(&mut self, net: &Network) {
        self.table.sync(net);
    }

    fn name(&self) -> &'static str {
        "network"
    }

    fn threads(&self) -> usize {
        self.threads
    }

    fn simd(&self) -> SimdPath {
        self.simd
    }

    fn precision(&self) -> Precision {
        Precision::of_kernel(T::PRECISION, self.mixed)
    }

    fn check_pending(&mut self, net: &mut Network, s: &State, d: &Dynamics) -> StepReport {
        if d.rule != BreakRule::All {
            return StepReport::default(); // each step's end was tested already
        }
        self.check_state(net, s, T::of(d.break_length));
        let (broken, energy) = self.apply_breaks(net, d);
        StepReport {
            broken,
            sample: None,
            flows: EnergyFlows {
                breaking: energy,
                ..EnergyFlows::default()
            },
        }
    }
}

/// The buffers `cur` (shared) and `other` (mutable) of a pair.
fn pair<T>(v: &mut [Vec<T>; 2], cur: usize, other: usize) -> (&[T], &mut [T]) {
    debug_assert_ne!(cur, other);
    let (a, b) = v.split_at_mut(1);
    if cur == 0 {
        (&a[0], &mut b[0])
    } else {
        (&b[0], &mut a[0])
    }
}
