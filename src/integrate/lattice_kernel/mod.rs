//! The fused kernel of the triangular lattice.
//!
//! State is struct-of-arrays in column-major order and bonds are found by
//! index arithmetic (see [`crate::lattice::triangular`]), with one alive mask
//! per forward direction. One step streams the lattice once, column by column:
//!
//! 1. forces of the column's forward bonds (`bond_forces.rs`), added to the
//!    column and to the next column's accumulator; under rule `all` the
//!    breaking test of the step's start positions happens in the same loop;
//! 2. the column's force is then complete: kick and drift it at once
//!    (`leapfrog.rs`; its old positions are no longer needed: the next
//!    column's bonds only reach forward);
//! 3. under rule `lammps`, with a lag of one column, the squared lengths of
//!    the bonds whose two atoms have both moved are tested against d*^2: the
//!    check of the next step, done while the data are in cache.
//!
//! The state is f64 ([`LatticeKernel`]) or f32 (`real.rs`). Runs of steps
//! without measurements may advance several steps per sweep, with threads
//! sharing a sweep by steps (`time_tiling.rs`).
//!
//! **Threads, one step per sweep.** The columns are cut into strips, one per
//! thread. A strip reads copies of the positions of its two neighbouring
//! columns taken before the step (halos), recomputes the diagonal bonds from
//! the column on its left exactly as the serial sweep does (same operations,
//! same order, hence the same bits), and leaves the check of the bonds that
//! cross its left edge to a serial pass after the strips are done. Kinetic energies are summed
//! per column and added in column order, candidates are sorted by bond id:
//! the results are bit-identical for any thread count.
//!
//! With periodic x, column 0 waits for the last column and moves at the end
//! (one strip only).

// `Lattice<T>` is public for T = f64 and f32 only; its bound `Real` stays
// private to this module (a sealed trait).
#![allow(private_bounds)]

use super::{
    kicked, mean_velocity, Advance, Dynamics, EnergyFlows, Kernel, Precision, Sample, SimdPath, State, StepReport,
};
use crate::breaking::{self, BreakRule, Candidate};
use crate::lattice::triangular::DIRECTIONS;
use crate::lattice::{role, BondState, Network, Triangular};
use bond_forces::{Block, Fuse};
use rayon::prelude::*;
use real::{Arrays, Real};

#[cfg(target_arch = "x86_64")]
mod avx512;
mod bond_forces;
mod leapfrog;
mod portable;
mod real;
mod time_tiling;

/// Narrowest strip, in columns.
const MIN_STRIP: usize = 32;
/// Smallest strip the automatic thread count hands to a thread, in atoms.
const AUTO_STRIP_ATOMS: usize = 50_000;
/// Steps per sweep of memory by default on two threads or more. Measured on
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
    /// The kernel's own copy of the state when `T` is not f64.
    buf: [Vec<T>; 4],
    column_sample: Vec<ColumnStep>,
    pool: Option<rayon::ThreadPool>,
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
    /// `alive[dir][atom]`: 1 while the bond slot holds an intact bond.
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
}

/// What a strip sees: its own columns (mutable) and the halo copies.
struct Cols<'a, T> {
    c0: usize,
    c1: usize,
    ny: usize,
    ux: &'a mut [T],
    uy: &'a mut [T],
    vx: &'a mut [T],
    vy: &'a mut [T],
    /// Positions (x, y) of column c0 - 1 and c1 before the step, when they exist.
    left: Option<[&'a [T]; 2]>,
    right: Option<[&'a [T]; 2]>,
}

impl<T> Cols<'_, T> {
    fn u(&self, c: usize) -> [&[T]; 2] {
        let ny = self.ny;
        if c >= self.c0 && c < self.c1 {
            let o = (c - self.c0) * ny;
            [&self.ux[o..o + ny], &self.uy[o..o + ny]]
        } else if c == self.c1 {
            self.right.expect("right halo")
        } else {
            self.left.expect("left halo")
        }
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

/// Pushes the alive bonds of one block longer than sqrt(lim2).
#[allow(clippy::too_many_arguments)]
fn check_block<T: Real>(
    lim2: f64,
    e: [f64; 2],
    dir: usize,
    first_atom: usize,
    uxi: &[T],
    uyi: &[T],
    uxj: &[T],
    uyj: &[T],
    alive: &[u8],
    out: &mut Vec<Candidate>,
) {
    let n = alive.len();
    let (uxi, uyi, uxj, uyj) = (&uxi[..n], &uyi[..n], &uxj[..n], &uyj[..n]);
    let (ex, ey, lim2) = (T::of(e[0]), T::of(e[1]), T::of(lim2));
    let r2_of = |k: usize| {
        let rx = ex + (uxj[k] - uxi[k]);
        let ry = ey + (uyj[k] - uyi[k]);
        rx * rx + ry * ry
    };
    let mut over = false;
    for k in 0..n {
        over |= alive[k] != 0 && r2_of(k) > lim2;
    }
    if over {
        for k in 0..n {
            let r2 = r2_of(k);
            if alive[k] != 0 && r2 > lim2 {
                out.push(Candidate {
                    bond: (3 * (first_atom + k) + dir) as u32,
                    r2: r2.wide(),
                });
            }
        }
    }
}

/// Rows of the owner column and of the partner column for direction `dir`
/// of column `c`: (owner start, partner start, count).
#[inline]
fn rows(dir: usize, c: usize, ny: usize) -> (usize, usize, usize) {
    match dir {
        0 => (0, 1, ny - 1),
        1 => {
            let s1 = Triangular::s1(c);
            (0, s1, ny - s1)
        }
        _ => {
            let s2 = Triangular::s2(c);
            (s2, 0, ny - s2)
        }
    }
}

/// Tests the bonds `dirs` owned by column `c`, with positions `own` (column
/// c) and `next` (the partner column of the diagonals).
fn check_column<T: Real>(
    ctx: &Ctx,
    c: usize,
    own: [&[T]; 2],
    next: Option<[&[T]; 2]>,
    dirs: &[usize],
    out: &mut Vec<Candidate>,
) {
    let ny = ctx.t.lat.ny;
    let lim2 = ctx.d.break_length * ctx.d.break_length;
    let base = c * ny;
    for &dir in dirs {
        let other = if dir == 0 {
            own
        } else if let Some(n) = next {
            n
        } else {
            continue;
        };
        let (oi, oj, n) = rows(dir, c, ny);
        check_block(
            lim2,
            DIRECTIONS[dir],
            dir,
            base + oi,
            &own[0][oi..oi + n],
            &own[1][oi..oi + n],
            &other[0][oj..oj + n],
            &other[1][oj..oj + n],
            &ctx.t.alive[dir][base + oi..base + oi + n],
            out,
        );
    }
}

impl<T: Real> Worker<T> {
    fn new(ny: usize) -> Self {
        let z = || vec![T::ZERO; ny];
        Worker {
            fcur: [z(), z()],
            fnext: [z(), z()],
            fsave: [z(), z()],
            bx: z(),
            by: z(),
            candidates: Vec::new(),
        }
    }

    /// Block `n` of bonds of direction `dir` owned by the atoms from
    /// `first_atom` on, with owner and partner positions.
    fn block<'a>(
        ctx: &'a Ctx,
        dir: usize,
        first_atom: usize,
        ui: [&'a [T]; 2],
        uj: [&'a [T]; 2],
        n: usize,
    ) -> Block<'a, T> {
        Block {
            alpha: ctx.d.spring.alpha,
            e: DIRECTIONS[dir],
            ui,
            uj,
            alive: &ctx.t.alive[dir][first_atom..first_atom + n],
            fuse: ctx.fused_check.then_some(Fuse {
                lim2: ctx.d.break_length * ctx.d.break_length,
                dir,
                first_atom,
            }),
        }
    }

    /// Adds the forces of the diagonal bonds owned by column `c` (positions
    /// `own`, partner column `next`) to `fcur` (column c, when `to_own`) and
    /// `fnext` (next column).
    fn diagonals(&mut self, ctx: &Ctx, c: usize, own: [&[T]; 2], next: [&[T]; 2], to_own: bool) {
        let ny = ctx.t.lat.ny;
        let base = c * ny;
        let Worker {
            fcur: [fx, fy],
            fnext: [gx, gy],
            bx,
            by,
            candidates,
            ..
        } = self;
        for dir in [1, 2] {
            let (oi, oj, n) = rows(dir, c, ny);
            let b = Self::block(
                ctx,
                dir,
                base + oi,
                [&own[0][oi..], &own[1][oi..]],
                [&next[0][oj..], &next[1][oj..]],
                n,
            );
            let fi = to_own.then(|| [&mut fx[oi..], &mut fy[oi..]]);
            let fj = [&mut gx[oj..], &mut gy[oj..]];
            if ctx.t.mixed {
                T::cross::<true>(ctx.t.simd, b, fi, fj, [&mut *bx, &mut *by], candidates);
            } else {
                T::cross::<false>(ctx.t.simd, b, fi, fj, [&mut *bx, &mut *by], candidates);
            }
        }
    }

    /// Moves to column `c`: the forces its left neighbour's bonds left in
    /// `fnext` become `fcur`, then the forces of `c`'s forward bonds are
    /// added to `fcur` and to a cleared `fnext`.
    fn column_forces(&mut self, ctx: &Ctx, cols: &Cols<T>, c: usize) {
        std::mem::swap(&mut self.fcur, &mut self.fnext);
        for v in self.fnext.iter_mut() {
            v.fill(T::ZERO);
        }
        let ny = ctx.t.lat.ny;
        let own = cols.u(c);
        let b = Self::block(ctx, 0, c * ny, own, [&own[0][1..], &own[1][1..]], ny - 1);
        let Worker {
            fcur: [fx, fy],
            bx,
            by,
            candidates,
            ..
        } = self;
        if ctx.t.mixed {
            T::chain::<true>(ctx.t.simd, b, [&mut *fx, &mut *fy], [&mut *bx, &mut *by], candidates);
        } else {
            T::chain::<false>(ctx.t.simd, b, [&mut *fx, &mut *fy], [&mut *bx, &mut *by], candidates);
        }
        if let Some(cn) = ctx.t.lat.next_column(c) {
            self.diagonals(ctx, c, own, cols.u(cn), true);
        }
    }

    /// Kick and drift of column `c` with the force `f`; the column's sum of
    /// full-step v^2 and its clamp forces when `want_sample` (see
    /// [`report`]), and the energy it exchanged (see [`EnergyFlows`]).
    fn move_column(ctx: &Ctx, cols: &mut Cols<T>, c: usize, f: &mut [Vec<T>; 2]) -> ColumnStep {
        let ny = ctx.t.lat.ny;
        let d = ctx.d;
        let g = if ctx.t.damped_column[c] { d.gamma } else { 0.0 };
        let (dt, kick) = (d.dt, ctx.kick);
        let o = (c - cols.c0) * ny;
        let (lo, hi) = (o + 1, o + ny - 1);
        let [fx, fy] = f;
        let mut sample = Sample::default();
        let mut flows = EnergyFlows::default();
        if ctx.want_sample {
            // Rows 0 and ny - 1 are the clamps; their forces are complete here.
            sample.bottom_force = fy[0].wide();
            sample.top_force = fy[ny - 1].wide();
        }
        let [vb, vt] = d.clamp_velocity;
        if vb != 0.0 || vt != 0.0 {
            // The trapezoid rule over the ramp: the first step (a half kick) weighs half.
            flows.clamp_work = -(fy[0].wide() * vb + fy[ny - 1].wide() * vt) * kick;
        }
        let m = ny - 2;
        // Damped rows next to each clamp in an undamped column (none in a damped one).
        let nb = if g == 0.0 { ctx.t.damped_rows.min(m / 2) } else { 0 };
        let (fx, fy) = (&mut fx[1..ny - 1], &mut fy[1..ny - 1]);
        let (ux, uy) = (&mut cols.ux[lo..hi], &mut cols.uy[lo..hi]);
        let (vx, vy) = (&mut cols.vx[lo..hi], &mut cols.vy[lo..hi]);
        if let Some(l) = &d.langevin {
            let amp = l.amplitude(dt);
            let first = c * ny + 1;
            let mobile = &ctx.t.mobile[first..first + ny - 2];
            let mut work = 0.0;
            for k in 0..ny - 2 {
                if mobile[k] != 0 {
                    let a = first + k;
                    let [lx, ly] = l.force(amp, [vx[k].wide(), vy[k].wide()], ctx.step, a, 0);
                    fx[k] += T::of(lx);
                    fy[k] += T::of(ly);
                    let gk = if k < nb || k >= m - nb { d.gamma } else { g };
                    let (mx, my) = (
                        mean_velocity(vx[k].wide(), fx[k].wide(), gk, kick),
                        mean_velocity(vy[k].wide(), fy[k].wide(), gk, kick),
                    );
                    work += kick * (lx * mx + ly * my);
                }
            }
            flows.thermostat = -work;
        }
        let half_dt = T::of(0.5 * dt);
        // Mobile rows [0, m) of the column in bands of one damping each: the
        // rows next to the clamps and the middle (one band without damped rows).
        let bands = [(0, nb, d.gamma), (nb, m - nb, g), (m - nb, m, d.gamma)];
        let mut v2 = 0.0;
        for &(lo, hi, g) in bands.iter().filter(|b| b.1 > b.0) {
            let gt = T::of(g);
            if ctx.want_sample {
                for k in lo..hi {
                    let (wx, wy) = (kicked(vx[k], fx[k], gt, half_dt), kicked(vy[k], fy[k], gt, half_dt));
                    v2 += (wx * wx + wy * wy).wide();
                }
            }
            if g != 0.0 {
                // Power of the damping force -g v(t - dt/2) on the mean velocity.
                for k in lo..hi {
                    let (ox, oy) = (vx[k].wide(), vy[k].wide());
                    let (mx, my) = (
                        mean_velocity(ox, fx[k].wide(), g, kick),
                        mean_velocity(oy, fy[k].wide(), g, kick),
                    );
                    flows.damping += kick * g * (ox * mx + oy * my);
                }
            }
            T::kick_drift(
                ctx.t.simd,
                leapfrog::Rows {
                    ux: &mut ux[lo..hi],
                    uy: &mut uy[lo..hi],
                    vx: &mut vx[lo..hi],
                    vy: &mut vy[lo..hi],
                    fx: &fx[lo..hi],
                    fy: &fy[lo..hi],
                },
                gt,
                T::of(kick),
                T::of(dt),
            );
        }
        sample.kinetic_energy = v2;
        // Clamps in a strain ramp (never removed: the notch stays clear of them).
        if vb != 0.0 || vt != 0.0 {
            cols.uy[o] += T::of(dt * vb);
            cols.uy[o + ny - 1] += T::of(dt * vt);
        }
        ColumnStep { sample, flows }
    }

    /// Forces of column `c` (completing those its left neighbour's bonds
    /// left in `fnext`), then its kick and drift; returns what it measured (see
    /// [`Self::move_column`]).
    fn column_step(&mut self, ctx: &Ctx, cols: &mut Cols<T>, c: usize) -> ColumnStep {
        self.column_forces(ctx, cols, c);
        let mut f = std::mem::take(&mut self.fcur);
        let ke = Self::move_column(ctx, cols, c, &mut f);
        self.fcur = f;
        ke
    }

    /// One step of the strip `cols`; per-column samples into `ke`.
    fn sweep(&mut self, ctx: &Ctx, mut cols: Cols<T>, ke: &mut [ColumnStep]) {
        let nx = ctx.t.lat.nx;
        let periodic = ctx.t.lat.periodic_x;
        let (c0, c1) = (cols.c0, cols.c1);
        for v in self.fnext.iter_mut() {
            v.fill(T::ZERO);
        }
        if c0 > 0 {
            // Column c0 - 1's diagonals into column c0, exactly as its own strip computes them.
            let left = cols.left.expect("left halo");
            let own = cols.u(c0);
            self.diagonals(ctx, c0 - 1, left, own, false);
        }
        for c in c0..c1 {
            if periodic && c == 0 {
                // Column 0 still waits for the last column's bonds.
                self.column_forces(ctx, &cols, c);
                std::mem::swap(&mut self.fsave, &mut self.fcur);
                continue;
            }
            ke[c - c0] = self.column_step(ctx, &mut cols, c);
            if ctx.lagged_check {
                let own = cols.u(c);
                check_column(ctx, c, own, None, &[0], &mut self.candidates);
                if c > c0 && !(periodic && c == 1) {
                    check_column(ctx, c - 1, cols.u(c - 1), Some(own), &[1, 2], &mut self.candidates);
                }
            }
        }
        if periodic {
            let mut f = std::mem::take(&mut self.fsave);
            for k in 0..2 {
                for (a, &b) in f[k].iter_mut().zip(&self.fnext[k]) {
                    *a += b;
                }
            }
            ke[0] = Self::move_column(ctx, &mut cols, 0, &mut f);
            self.fsave = f;
            if ctx.lagged_check {
                check_column(ctx, 0, cols.u(0), Some(cols.u(1)), &[0, 1, 2], &mut self.candidates);
                check_column(
                    ctx,
                    nx - 1,
                    cols.u(nx - 1),
                    Some(cols.u(0)),
                    &[1, 2],
                    &mut self.candidates,
                );
            }
        }
    }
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
        // AUTO_STRIP_ATOMS atoms (below that, handing work to a pool costs more
        // than it saves: measured on the 8 000-atom quick lattice).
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
        let pool = (strips > 1)
            .then(|| rayon::ThreadPoolBuilder::new().num_threads(strips).build().ok())
            .flatten();
        let mut k = Lattice {
            t: Tables {
                lat,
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
            pool,
            candidates: Vec::new(),
            scratch: breaking::Scratch::default(),
            depth: 1,
            levels: Vec::new(),
            level_sample: Vec::new(),
            group_tables: Vec::new(),
        };
        k.sync_bonds(net);
        Some(k)
    }

    /// Sets how many steps one sweep of memory advances (see
    /// `time_tiling.rs`; 1 turns the tiling off, 0 picks [`DEFAULT_DEPTH`]
    /// on two threads or more and 1 on one: a single core is compute-bound
    /// either way, and untiled its work space stays in L1).
    pub fn with_depth(mut self, depth: usize) -> Self {
        self.depth = match depth {
            0 if self.workers.len() > 1 => DEFAULT_DEPTH,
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

/// Whether a step with `kick` tests its start positions inside its force
/// pass: rule `all`, and not the first step after a measurement (a half
/// kick: those positions were checked before it, or just moved by a strain
/// step).
fn fuses_check(d: &Dynamics, kick: f64) -> bool {
    d.rule == BreakRule::All && kick == d.dt
}

/// Breaks the chosen candidates in `net` and clears their alive masks;
/// returns their ids and the energy they held.
fn apply_breaks(
    alive: &mut [Vec<u8>; 3],
    net: &mut Network,
    candidates: &mut Vec<Candidate>,
    d: &Dynamics,
    scratch: &mut breaking::Scratch,
) -> (Vec<u32>, f64) {
    let broken = breaking::select(net, candidates, d.rule, scratch);
    let (ids, energy) = breaking::ids_and_energy(net, &broken, &d.spring);
    for &b in &ids {
        alive[b as usize % 3][b as usize / 3] = 0;
    }
    (ids, energy)
}

impl<T: Real> Lattice<T> {
    /// One step of the arrays `a` (ux, uy, vx, vy) from integer time `step`.
    fn step_arrays(
        &mut self,
        net: &mut Network,
        a: Arrays<T>,
        step: u64,
        d: &Dynamics,
        kick: f64,
        want_sample: bool,
    ) -> StepReport {
        let ny = self.t.lat.ny;
        let ctx = self.t.ctx(
            d,
            kick,
            want_sample,
            step,
            fuses_check(d, kick),
            d.rule == BreakRule::Lammps,
        );
        let [sux, suy, svx, svy] = a;
        let strips = self.workers.len();
        // Halos: the positions of each strip's neighbour columns before the step.
        for (k, h) in self.halos.iter_mut().enumerate() {
            let (c0, c1) = (self.bounds[k], self.bounds[k + 1]);
            if c0 > 0 {
                h[0].copy_from_slice(&sux[(c0 - 1) * ny..c0 * ny]);
                h[1].copy_from_slice(&suy[(c0 - 1) * ny..c0 * ny]);
            }
            if c1 < self.t.lat.nx {
                h[2].copy_from_slice(&sux[c1 * ny..(c1 + 1) * ny]);
                h[3].copy_from_slice(&suy[c1 * ny..(c1 + 1) * ny]);
            }
        }
        {
            let mut jobs = Vec::with_capacity(strips);
            let (mut ux, mut uy, mut vx, mut vy) = (&mut sux[..], &mut suy[..], &mut svx[..], &mut svy[..]);
            let mut ke = &mut self.column_sample[..];
            for (k, (w, h)) in self.workers.iter_mut().zip(&self.halos).enumerate() {
                let (c0, c1) = (self.bounds[k], self.bounds[k + 1]);
                let len = (c1 - c0) * ny;
                let (a, rest) = std::mem::take(&mut ux).split_at_mut(len);
                ux = rest;
                let (b, rest) = std::mem::take(&mut uy).split_at_mut(len);
                uy = rest;
                let (e, rest) = std::mem::take(&mut vx).split_at_mut(len);
                vx = rest;
                let (f, rest) = std::mem::take(&mut vy).split_at_mut(len);
                vy = rest;
                let (kk, rest) = std::mem::take(&mut ke).split_at_mut(c1 - c0);
                ke = rest;
                jobs.push((w, c0, c1, a, b, e, f, kk, h));
            }
            type Job<'a, T> = (
                &'a mut Worker<T>,
                usize,
                usize,
                &'a mut [T],
                &'a mut [T],
                &'a mut [T],
                &'a mut [T],
                &'a mut [ColumnStep],
                &'a [Vec<T>; 4],
            );
            let run = |(w, c0, c1, ux, uy, vx, vy, ke, h): Job<T>| {
                let cols = Cols {
                    c0,
                    c1,
                    ny,
                    ux,
                    uy,
                    vx,
                    vy,
                    left: (c0 > 0).then(|| [&h[0][..], &h[1][..]]),
                    right: (c1 < ctx.t.lat.nx).then(|| [&h[2][..], &h[3][..]]),
                };
                w.sweep(&ctx, cols, ke);
            };
            match &self.pool {
                Some(pool) => pool.install(|| jobs.into_par_iter().for_each(run)),
                None => jobs.into_iter().for_each(run),
            }
        }
        // Bonds across strip edges: both columns have moved now.
        for k in (1..strips).filter(|_| ctx.lagged_check) {
            let c = self.bounds[k];
            let (own, next) = (
                [&sux[(c - 1) * ny..c * ny], &suy[(c - 1) * ny..c * ny]],
                [&sux[c * ny..(c + 1) * ny], &suy[c * ny..(c + 1) * ny]],
            );
            check_column(&ctx, c - 1, own, Some(next), &[1, 2], &mut self.candidates);
        }
        for w in self.workers.iter_mut() {
            self.candidates.append(&mut w.candidates);
        }
        let (broken, energy) = apply_breaks(&mut self.t.alive, net, &mut self.candidates, d, &mut self.scratch);
        report(broken, energy, want_sample, &self.column_sample)
    }
}

/// The report of a step from its bonds broken (and their `energy`) and its
/// columns' measurements, summed in column order whatever the thread count.
fn report(broken: Vec<u32>, energy: f64, want_sample: bool, columns: &[ColumnStep]) -> StepReport {
    let (mut sample, mut flows) = (Sample::default(), EnergyFlows::default());
    for c in columns {
        sample += c.sample;
        flows += c.flows;
    }
    sample.kinetic_energy *= 0.5;
    flows.breaking = energy;
    StepReport {
        broken,
        sample: want_sample.then_some(sample),
        flows,
    }
}

/// The arrays again, for a shorter borrow.
fn reborrow<'b, T>(a: &'b mut Arrays<'_, T>) -> Arrays<'b, T> {
    let [u, v, w, x] = a;
    [&mut **u, &mut **v, &mut **w, &mut **x]
}

impl<T: Real> Kernel for Lattice<T> {
    fn step(&mut self, net: &mut Network, s: &mut State, d: &Dynamics, kick: f64, want_sample: bool) -> StepReport {
        let mut buf = std::mem::take(&mut self.buf);
        T::load([&s.ux, &s.uy, &s.vx, &s.vy], &mut buf);
        let a = T::view([&mut s.ux, &mut s.uy, &mut s.vx, &mut s.vy], &mut buf);
        let report = self.step_arrays(net, a, s.step, d, kick, want_sample);
        s.step += 1;
        T::store(&buf, [&mut s.ux, &mut s.uy, &mut s.vx, &mut s.vy]);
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
        sample_from: u64,
        out: &mut Advance,
    ) {
        let mut buf = std::mem::take(&mut self.buf);
        T::load([&s.ux, &s.uy, &s.vx, &s.vy], &mut buf);
        let mut a = T::view([&mut s.ux, &mut s.uy, &mut s.vx, &mut s.vy], &mut buf);
        let plan = |j: u64| {
            let first_half = kick_first && j == 0;
            time_tiling::Plan {
                kick: if first_half { 0.5 * d.dt } else { d.dt },
                want_sample: j >= sample_from && !first_half,
            }
        };
        let mut k = 0;
        while k < n {
            let step0 = s.step;
            if self.tiles(d) {
                let plans: Vec<time_tiling::Plan> = (k..n.min(k + self.depth as u64)).map(plan).collect();
                for (i, r) in self
                    .tile(net, reborrow(&mut a), step0, d, &plans)
                    .into_iter()
                    .enumerate()
                {
                    out.add(step0 + i as u64 + 1, r);
                }
                s.step += plans.len() as u64;
                k += plans.len() as u64;
            } else {
                let p = plan(k);
                let r = self.step_arrays(net, reborrow(&mut a), step0, d, p.kick, p.want_sample);
                s.step += 1;
                out.add(s.step, r);
                k += 1;
            }
        }
        T::store(&buf, [&mut s.ux, &mut s.uy, &mut s.vx, &mut s.vy]);
        self.buf = buf;
    }

    fn sync_bonds(&mut self, net: &Network) {
        for (b, st) in net.bond_state.iter().enumerate() {
            self.t.alive[b % 3][b / 3] = u8::from(*st == BondState::Intact);
        }
    }

    fn name(&self) -> &'static str {
        "lattice"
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
        if T::PRECISION == Precision::F32 {
            Precision::F32
        } else if self.t.mixed {
            Precision::Mixed
        } else {
            Precision::F64
        }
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
