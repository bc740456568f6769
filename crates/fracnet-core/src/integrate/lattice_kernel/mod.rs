//! The fused kernel of the triangular lattice.
//!
//! State is struct-of-arrays in column-major order and bonds are found by
//! index arithmetic (see [`crate::lattice::triangular`]), with one alive mask
//! per forward direction. One step streams the lattice once, column by column:
//!
//! 1. forces of the column's forward bonds (`column.rs`, `bond_forces.rs`), added to the
//!    column and to the next column's accumulator; under rule `all` the
//!    breaking test of the step's start positions happens in the same loop;
//! 2. the column's force is then complete: kick and drift it at once
//!    (`leapfrog.rs`; its old positions are no longer needed: the next
//!    column's bonds only reach forward);
//! 3. under rule `lammps`, with a lag of one column, the squared lengths of
//!    the bonds whose two atoms have both moved are tested against d*^2: the
//!    check of the next step, done while the data are in cache.
//!
//! The state is f64 ([`LatticeKernel`]) or f32, in the kernel's own copy
//! whose columns start on 64-byte lines (`float.rs`: column c at c times
//! `Float::stride`, atom index c ny + r everywhere else). Runs of steps
//! without measurements may advance several steps per sweep, with threads
//! sharing a sweep by steps (`time_tiling.rs`).
//!
//! **Threads, one step per sweep.** The columns are cut into strips, one per
//! thread, on threads that stay for a run of steps and meet between steps
//! (`strips.rs`). A strip reads copies of the positions of its two neighbouring
//! columns taken before the step (halos), recomputes the diagonal bonds from
//! the column on its left exactly as the serial sweep does (same operations,
//! same order, hence the same bits), and leaves the check of the bonds that
//! cross its left edge to a serial pass after the strips are done. Kinetic energies are summed
//! per column and added in column order, candidates are sorted by bond id:
//! the results are bit-identical for any thread count.
//!
//! With periodic x, column 0 waits for the last column and moves at the end
//! (one strip only).
//!
//! Where the CPU has AVX-512 or AVX2, a column's steps 1 and 2 are one pass
//! over its rows (`lanes/column_pass.rs`), the same operations in the same
//! order as the four sweeps of `column.rs` (kept for the portable path, the
//! thermostat, the periodic column 0, and `dynamics.simd = "avx512-sweeps"`
//! or `"avx2-sweeps"`).
//!
//! Files, each importing only those below it: `column.rs` (a column's step,
//! a strip's sweep), `strips.rs` (steps of the lattice at one step per
//! sweep, on the threads), `time_tiling.rs` (several steps per sweep),
//! `../sync.rs` (how their threads wait for one another, shared with the network kernel), `breaking_check.rs`
//! (the bonds against d*, the breaks), `dispatch.rs` (the one dispatch of
//! the arithmetic onto a vector path), `lanes/` (the paths: `portable.rs`,
//! the registers of AVX-512 and AVX2, `vector.rs` and `column_pass.rs`, a
//! column's step in one pass, written once over them, and `entry_points.rs`),
//! `bond_forces.rs` (a block of bonds), `leapfrog.rs` (kick and drift),
//! `float.rs` (the f64 or f32 state and its layout); this file holds the
//! kernel's tables and its [`Kernel`] implementation.

// `Lattice<T>` is public for T = f64 and f32 only; its bound `Real` stays
// private to this module (a sealed trait).
#![allow(private_bounds)]

use super::{
    mean_velocity, Advance, Dynamics, EnergyFlows, Kernel, Precision, Sample, Sampling, SimdPath, State, StepReport,
};
use crate::breaking::{self, BreakRule, Candidate};
use crate::lattice::triangular::DIRECTIONS;
use crate::lattice::{role, BondState, Network, Triangular};
use bond_forces::{Block, Fuse, GRIP, INTACT};
use breaking_check::{apply_breaks, check_column, fuses_check, rows};
use dispatch::Real;
use float::Arrays;
use strips::{reborrow, report};

mod bond_forces;
mod breaking_check;
mod column;
mod dispatch;
mod float;
mod lanes;
mod leapfrog;
mod strips;
mod time_tiling;

/// Narrowest strip, in columns.
const MIN_STRIP: usize = 32;
/// Smallest strip the automatic thread count hands to a thread, in atoms.
/// Threads that meet at every step lose when a neighbour takes CPU time from
/// one of them, which on a shared machine is the common case: `fracnet bench
/// --interleave 5` with two other runs on the cores (Intel Xeon, 2 cores),
/// two threads over one on the quick lattice (8 192 atoms) 0.78x (f64) and
/// 0.64x (f32), on the paper lattice (205 k) 1.19x and 1.42x; whole `quick`
/// runs 14.9 and 13.5 s on one thread against 22.3 and 18.2 s on two. On a
/// quiet machine two threads won from 2 000 atoms on (64 x 32: 0.0070 against
/// 0.0083 ms/step), but a default that is 1.3x slow when quiet beats one that
/// is 1.5x slow when busy. Two threads from 32 000 atoms on.
const AUTO_STRIP_ATOMS: usize = 16_000;
/// Steps at one step per sweep that one start of the strips' threads runs
/// (at most): a start costs about what a step of a small lattice does.
const STRIP_RUN: u64 = 4096;
/// Smallest lattice, in atoms, that time tiles by default on two threads or
/// more. On two threads, the strips at one step per sweep against tiles of
/// 64 steps, ms/step (two rounds in turns, the paper's aspect and porosity):
/// f64 0.30 against 0.35-0.52 at 205 k atoms, 1.10-1.14 against 1.21-1.25 at
/// 816 k, 6.4-6.6 against 5.6-5.8 at 3.26 M; f32 0.14 against 0.17-0.18,
/// 0.50 against 0.54-0.59, 2.4-2.6 against 2.3-2.4: one step per sweep is
/// faster up to 816 k atoms, the tiles at 3.26 M.
pub const TILE_ATOMS: usize = 2_000_000;
/// Steps per sweep of memory where the lattice tiles by default. Measured on
/// the paper lattice, two threads, ms/step in two runs: f32 0.317 and 0.308
/// with 32 steps, 0.295 and 0.299 with 64, 0.296 and 0.290 with 128, 0.312
/// and 0.300 with 256; f64 0.511 and 0.519 (32), 0.505 and 0.515 (64), 0.528
/// and 0.526 (128). Longer tiles spend less of their time filling and
/// draining the wavefront, until their work space leaves L2.
pub const DEFAULT_DEPTH: usize = 64;

/// The lattice kernel for `precision` (f32 state for [`Precision::F32`]),
/// with `time_tile` steps per sweep (see [`Lattice::with_depth`]), or `None`
/// if `net` is not a plain triangular lattice.
pub fn build(
    net: &Network,
    threads: usize,
    precision: Precision,
    time_tile: usize,
    simd: SimdPath,
) -> Option<Box<dyn Kernel>> {
    Some(match precision {
        Precision::F32 => Box::new(Lattice::<f32>::new(net, threads, precision, simd)?.with_depth(time_tile)),
        _ => Box::new(Lattice::<f64>::new(net, threads, precision, simd)?.with_depth(time_tile)),
    })
}

/// The fused kernel on an f64 state (precisions `f64` and `mixed`).
pub type LatticeKernel = Lattice<f64>;

/// Fused leap-frog on a triangular lattice, with state in `T` (see `real.rs`).
pub struct Lattice<T: Real> {
    t: Tables,
    /// Strips: first column of each, plus `nx` at the end.
    bounds: Vec<usize>,
    workers: Vec<Worker<T>>,
    /// Per strip: x and y of the column left of it, then of the column right of it.
    halos: Vec<[Vec<T>; 4]>,
    /// The kernel's own copy of the state (see `real.rs`).
    buf: [Vec<T>; 4],
    column_sample: Vec<ColumnStep>,
    candidates: Vec<Candidate>,
    scratch: breaking::Scratch,
    /// Steps per sweep of memory (see `time_tiling.rs`); 1: one at a time.
    depth: usize,
    /// Work space of each step of a tile.
    levels: Vec<Worker<T>>,
    /// Per step of a tile: what each column measured.
    level_sample: Vec<Vec<ColumnStep>>,
    /// Copies of the tables for the threads of a tile after the first.
    group_tables: Vec<Tables>,
    /// Phase times of the tiles, while timed.
    phases: Option<crate::integrate::PhaseTimes>,
}

/// What one column's step measured: its sample (when asked for) and the
/// energy it exchanged (every step).
#[derive(Clone, Copy, Debug, Default)]
struct ColumnStep {
    sample: Sample,
    flows: EnergyFlows,
}

/// What every pass reads about the lattice.
#[derive(Clone, Debug)]
struct Tables {
    lat: Triangular,
    /// Values between two columns' starts in the state arrays the kernel
    /// works on ([`float::Float::stride`]); `lat.ny` atoms each.
    stride: usize,
    /// `alive[dir][atom]`: [`INTACT`] while the bond slot holds an intact
    /// bond, [`GRIP`] for an intact grip bond, 0 otherwise.
    alive: [Vec<u8>; 3],
    /// 1 for atoms the integrator moves (not clamped, not removed).
    mobile: Vec<u8>,
    /// Whether each column is damped.
    damped_column: Vec<bool>,
    /// Damped rows next to each clamp in the other columns.
    damped_rows: usize,
    /// Force factor with f32 square root and division.
    mixed: bool,
    /// The vector instructions the passes use.
    simd: SimdPath,
}

/// Work space of one strip.
#[derive(Clone, Debug)]
struct Worker<T> {
    fcur: [Vec<T>; 2],
    fnext: [Vec<T>; 2],
    fsave: [Vec<T>; 2],
    bx: Vec<T>,
    by: Vec<T>,
    candidates: Vec<Candidate>,
    /// The one pass's end registers of the column shapes met so far.
    #[cfg(target_arch = "x86_64")]
    ends: lanes::column_pass::EndRegisters,
    /// What each column's one pass measured, in a sweep of a strip in one call.
    #[cfg(target_arch = "x86_64")]
    outs: Vec<lanes::column_pass::Out>,
}

/// What a strip sees: its own columns (mutable) and the halo copies.
struct Cols<'a, T> {
    c0: usize,
    c1: usize,
    ny: usize,
    /// Values between two columns' starts in `ux` .. `vy` (see [`Tables::stride`]).
    stride: usize,
    ux: &'a mut [T],
    uy: &'a mut [T],
    vx: &'a mut [T],
    vy: &'a mut [T],
    /// Positions (x, y) of column c0 - 1 and c1 before the step, when they exist.
    left: Option<[&'a [T]; 2]>,
    right: Option<[&'a [T]; 2]>,
}

impl<T> Cols<'_, T> {
    /// The displacements and velocities of columns `cs` (in the strip), to
    /// move, `(cs.len() - 1) * stride + ny` values from the first's row 0,
    /// and the displacements of column `cn` (in the strip or a halo), to read.
    #[allow(clippy::type_complexity)]
    #[cfg(target_arch = "x86_64")]
    fn columns_and_next(
        &mut self,
        cs: std::ops::Range<usize>,
        cn: Option<usize>,
    ) -> ([&mut [T]; 2], [&mut [T]; 2], Option<[&[T]; 2]>) {
        let (ny, c0, stride) = (self.ny, self.c0, self.stride);
        assert!(c0 <= cs.start && cs.start < cs.end && cs.end <= self.c1);
        let o = (cs.start - c0) * stride;
        let len = (cs.len() - 1) * stride + ny;
        let inside = cn.filter(|&n| n >= c0 && n < self.c1).map(|n| {
            assert!(!cs.contains(&n), "the next column is not one of those moved");
            (n - c0) * stride
        });
        let (ox, nx) = split_column(&mut *self.ux, o, len, ny, inside);
        let (oy, ny_) = split_column(&mut *self.uy, o, len, ny, inside);
        let next = match (nx, ny_) {
            (Some(x), Some(y)) => Some([x, y]),
            _ => match cn {
                Some(n) if n == self.c1 => Some(self.right.expect("right halo")),
                Some(_) => Some(self.left.expect("left halo")),
                None => None,
            },
        };
        let v = [&mut self.vx[o..o + len], &mut self.vy[o..o + len]];
        ([ox, oy], v, next)
    }

    fn u(&self, c: usize) -> [&[T]; 2] {
        let ny = self.ny;
        if c >= self.c0 && c < self.c1 {
            let o = (c - self.c0) * self.stride;
            [&self.ux[o..o + ny], &self.uy[o..o + ny]]
        } else if c == self.c1 {
            self.right.expect("right halo")
        } else {
            self.left.expect("left halo")
        }
    }
}

/// The `len` values from `o` of `a`, to write, and the `ny` from `other`
/// (another column of `a`, outside them), to read.
#[cfg(target_arch = "x86_64")]
fn split_column<T>(a: &mut [T], o: usize, len: usize, ny: usize, other: Option<usize>) -> (&mut [T], Option<&[T]>) {
    match other {
        Some(p) if p > o => {
            let (own, rest) = a[o..].split_at_mut(len);
            (own, Some(&rest[p - o - len..p - o - len + ny]))
        }
        Some(p) => {
            let (before, rest) = a.split_at_mut(o);
            (&mut rest[..len], Some(&before[p..p + ny]))
        }
        None => (&mut a[o..o + len], None),
    }
}

/// Shared, read-only inputs of a step.
struct Ctx<'a> {
    t: &'a Tables,
    d: &'a Dynamics,
    kick: f64,
    want_sample: bool,
    step: u64,
    /// Rule `all`: the check of this step's start positions is done inside
    /// the force pass (see [`fuses_check`]).
    fused_check: bool,
    /// Rule `lammps`: the check of the next step runs lagged in this pass.
    lagged_check: bool,
}

impl<T: Real> Lattice<T> {
    /// The kernel for `net` on `threads` threads (0: all cores), or `None` if
    /// `net` is not a plain triangular lattice (unit rest lengths, clamps on
    /// the first and last rows, the same damping on every atom of a column).
    pub fn new(net: &Network, threads: usize, precision: Precision, simd: SimdPath) -> Option<Self> {
        let lat = net.lattice?;
        let (nx, ny) = (lat.nx, lat.ny);
        if net.rest_length.iter().any(|&r| r != 1.0) || ny < 3 {
            return None;
        }
        let mut damped_column = vec![false; nx];
        // Rows next to the clamps damped in the undamped columns, read off the first such column.
        let band = (0..nx)
            .find(|&c| net.flags[lat.index(c, 0)] & role::DAMPED == 0)
            .map_or(0, |c| {
                (1..ny - 1)
                    .take_while(|&r| net.flags[lat.index(c, r)] & role::DAMPED != 0)
                    .count()
            });
        let in_band = |r: usize| r > 0 && r < ny - 1 && (r <= band || r + band >= ny - 1);
        for c in 0..nx {
            let d = net.flags[lat.index(c, 0)] & role::DAMPED != 0;
            for r in 0..ny {
                let f = net.flags[lat.index(c, r)];
                if f & role::REMOVED != 0 {
                    // Notch atoms lose their roles; they have no bonds and never move.
                    continue;
                }
                let clamp = if r == 0 {
                    role::CLAMP_BOTTOM
                } else if r == ny - 1 {
                    role::CLAMP_TOP
                } else {
                    0
                };
                if (f & role::DAMPED != 0) != (d || in_band(r)) || (f & role::CLAMPED) != clamp {
                    return None;
                }
            }
            damped_column[c] = d;
        }
        // Automatic: a thread per core, but only for strips of at least
        // AUTO_STRIP_ATOMS atoms.
        let threads = if threads == 0 {
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            cores.min((nx * ny / AUTO_STRIP_ATOMS).max(1))
        } else {
            threads
        };
        let strips = if lat.periodic_x {
            1
        } else {
            threads.min(nx / MIN_STRIP).max(1)
        };
        let bounds: Vec<usize> = (0..=strips).map(|k| k * nx / strips).collect();
        let mut k = Lattice {
            t: Tables {
                lat,
                stride: T::stride(ny),
                alive: [vec![0; nx * ny], vec![0; nx * ny], vec![0; nx * ny]],
                mobile: net.flags.iter().map(|&f| u8::from(f & role::FROZEN == 0)).collect(),
                damped_column,
                damped_rows: band,
                mixed: precision == Precision::Mixed && T::PRECISION == Precision::F64,
                simd,
            },
            buf: Default::default(),
            workers: (0..strips).map(|_| Worker::new(ny)).collect(),
            halos: (0..strips)
                .map(|_| {
                    [
                        vec![T::ZERO; ny],
                        vec![T::ZERO; ny],
                        vec![T::ZERO; ny],
                        vec![T::ZERO; ny],
                    ]
                })
                .collect(),
            bounds,
            column_sample: vec![ColumnStep::default(); nx],
            candidates: Vec::new(),
            scratch: breaking::Scratch::default(),
            depth: 1,
            levels: Vec::new(),
            level_sample: Vec::new(),
            group_tables: Vec::new(),
            phases: None,
        };
        k.sync_bonds(net);
        Some(k)
    }

    /// Sets how many steps one sweep of memory advances (see
    /// `time_tiling.rs`; 1 turns the tiling off, 0 picks [`DEFAULT_DEPTH`]
    /// on two threads or more for lattices of [`TILE_ATOMS`] atoms or more,
    /// and 1 otherwise).
    pub fn with_depth(mut self, depth: usize) -> Self {
        self.depth = match depth {
            0 if self.workers.len() > 1 && self.t.lat.nx * self.t.lat.ny >= TILE_ATOMS => DEFAULT_DEPTH,
            0 => 1,
            d => d,
        };
        self
    }

    /// Number of strips (threads) the kernel runs on.
    pub fn strips(&self) -> usize {
        self.workers.len()
    }
}

/// The integer step of the positions whose check broke the bonds of the
/// step that ended at `step` with `kick`: its start under the fused check,
/// its end under the lagged one (as the bond-list kernel and LAMMPS count).
fn checked_at(step: u64, d: &Dynamics, kick: f64) -> u64 {
    if fuses_check(d, kick) {
        step - 1
    } else {
        step
    }
}

impl Tables {
    /// The inputs of one pass.
    fn ctx<'a>(
        &'a self,
        d: &'a Dynamics,
        kick: f64,
        want_sample: bool,
        step: u64,
        fused_check: bool,
        lagged_check: bool,
    ) -> Ctx<'a> {
        Ctx {
            t: self,
            d,
            kick,
            want_sample,
            step,
            fused_check,
            lagged_check,
        }
    }
}

impl<T: Real> Kernel for Lattice<T> {
    fn step(&mut self, net: &mut Network, s: &mut State, d: &Dynamics, kick: f64, want_sample: bool) -> StepReport {
        let mut buf = std::mem::take(&mut self.buf);
        let ny = self.t.lat.ny;
        T::load([&s.ux, &s.uy, &s.vx, &s.vy], ny, &mut buf);
        let a = T::view(&mut buf);
        let report = self.step_arrays(net, a, s.step, d, kick, want_sample);
        s.step += 1;
        T::store(&buf, ny, [&mut s.ux, &mut s.uy, &mut s.vx, &mut s.vy]);
        self.buf = buf;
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
        let mut buf = std::mem::take(&mut self.buf);
        let ny = self.t.lat.ny;
        T::load([&s.ux, &s.uy, &s.vx, &s.vy], ny, &mut buf);
        let mut a = T::view(&mut buf);
        let plan = |j: u64| {
            let first_half = kick_first && j == 0;
            time_tiling::Plan {
                kick: if first_half { 0.5 * d.dt } else { d.dt },
                want_sample: sampling.takes(j) && !first_half,
            }
        };
        let mut k = 0;
        while k < n {
            let step0 = s.step;
            if self.tiles(d) {
                let plans: Vec<time_tiling::Plan> = (k..n.min(k + self.depth as u64)).map(plan).collect();
                for (i, (r, p)) in self
                    .tile(net, reborrow(&mut a), step0, d, &plans)
                    .into_iter()
                    .zip(&plans)
                    .enumerate()
                {
                    out.add(checked_at(step0 + i as u64 + 1, d, p.kick), r);
                }
                s.step += plans.len() as u64;
                k += plans.len() as u64;
            } else {
                let plans: Vec<time_tiling::Plan> = (k..n.min(k + STRIP_RUN)).map(plan).collect();
                let mut step = step0;
                let mut kicks = plans.iter().map(|p| p.kick);
                self.run_strips(net, reborrow(&mut a), step0, d, &plans, |r| {
                    step += 1;
                    out.add(checked_at(step, d, kicks.next().expect("a report a plan")), r);
                });
                s.step += plans.len() as u64;
                k += plans.len() as u64;
            }
        }
        T::store(&buf, ny, [&mut s.ux, &mut s.uy, &mut s.vx, &mut s.vy]);
        self.buf = buf;
    }

    fn sync_bonds(&mut self, net: &Network) {
        for (b, st) in net.bond_state.iter().enumerate() {
            self.t.alive[b % 3][b / 3] = match *st {
                BondState::Intact if net.breakable(b) => INTACT,
                BondState::Intact => GRIP,
                _ => 0,
            };
        }
    }

    fn name(&self) -> &'static str {
        "lattice"
    }

    fn time_phases(&mut self, on: bool) {
        self.phases = on.then(Default::default);
    }

    fn phase_times(&self) -> Option<crate::integrate::PhaseTimes> {
        self.phases.clone().filter(|p| p.tiles > 0 || p.steps > 0)
    }

    fn simd(&self) -> SimdPath {
        self.t.simd
    }

    fn threads(&self) -> usize {
        self.workers.len()
    }

    fn time_tile(&self, d: &Dynamics) -> usize {
        if self.tiles(d) {
            self.depth
        } else {
            1
        }
    }

    fn precision(&self) -> Precision {
        Precision::of_kernel(T::PRECISION, self.t.mixed)
    }

    fn check_pending(&mut self, net: &mut Network, s: &State, d: &Dynamics) -> StepReport {
        if d.rule != BreakRule::All {
            return StepReport::default(); // the lagged check already covered these positions
        }
        let ny = self.t.lat.ny;
        let ctx = self.t.ctx(d, d.dt, false, s.step, false, true);
        for c in 0..self.t.lat.nx {
            let own = [&s.ux[c * ny..(c + 1) * ny], &s.uy[c * ny..(c + 1) * ny]];
            let next = self
                .t
                .lat
                .next_column(c)
                .map(|n| [&s.ux[n * ny..(n + 1) * ny], &s.uy[n * ny..(n + 1) * ny]]);
            check_column(&ctx, c, own, next, &[0, 1, 2], &mut self.candidates);
        }
        let (broken, energy) = apply_breaks(&mut self.t.alive, net, &mut self.candidates, d, &mut self.scratch);
        report(broken, energy, false, &[])
    }
}
