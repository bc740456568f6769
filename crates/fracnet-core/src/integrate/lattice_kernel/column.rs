//! One column's step, and a strip's sweep over its columns: the forces of
//! the column's forward bonds (within the column and the two diagonals to
//! the next), then, the column's force complete, the Langevin force, the
//! sample (full-step v^2, clamp forces), the energy exchanged, and the kick
//! and drift of its mobile rows.

use super::*;

impl<T: Real> Worker<T> {
    pub(super) fn new(ny: usize) -> Self {
        let z = || vec![T::ZERO; ny];
        Worker {
            fcur: [z(), z()],
            fnext: [z(), z()],
            fsave: [z(), z()],
            bx: z(),
            by: z(),
            candidates: Vec::new(),
            #[cfg(target_arch = "x86_64")]
            ends: Default::default(),
            #[cfg(target_arch = "x86_64")]
            outs: Vec::new(),
        }
    }

    /// Block `n` of bonds of direction `dir` owned by the atoms from
    /// `first_atom` on, with owner and partner positions.
    pub(super) fn block<'a>(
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
    pub(super) fn diagonals(&mut self, ctx: &Ctx, c: usize, own: [&[T]; 2], next: [&[T]; 2], to_own: bool) {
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
    pub(super) fn column_forces(&mut self, ctx: &Ctx, cols: &Cols<T>, c: usize) {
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
    pub(super) fn move_column(ctx: &Ctx, cols: &mut Cols<T>, c: usize, f: &mut [Vec<T>; 2]) -> ColumnStep {
        let ny = ctx.t.lat.ny;
        let d = ctx.d;
        let g = if ctx.t.damped_column[c] { d.gamma } else { 0.0 };
        let (dt, kick) = (d.dt, ctx.kick);
        let o = (c - cols.c0) * cols.stride;
        let (lo, hi) = (o + 1, o + ny - 1);
        let [fx, fy] = f;
        let mut sample = Sample::default();
        let mut flows = EnergyFlows::default();
        if ctx.want_sample {
            // Rows 0 and ny - 1 are the clamps; their forces are complete here.
            sample.bottom_force = fy[0].wide();
            sample.top_force = fy[ny - 1].wide();
        }
        flows.clamp_work = ramp_clamps(ctx, cols, o, [fy[0].wide(), fy[ny - 1].wide()]);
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
            v2 += T::kick_drift(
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
                ctx.want_sample.then_some(half_dt),
            );
        }
        sample.kinetic_energy = v2;
        ColumnStep { sample, flows }
    }

    /// Forces of column `c` (completing those its left neighbour's bonds
    /// left in `fnext`), then its kick and drift; returns what it measured (see
    /// [`Self::move_column`]).
    ///
    /// Written into `step` rather than returned: a returned struct, stored
    /// field by field and then copied with wider loads, stalled the sweep at
    /// every column (the loads wait for the stores).
    pub(super) fn column_step(&mut self, ctx: &Ctx, cols: &mut Cols<T>, c: usize, step: &mut ColumnStep) {
        #[cfg(target_arch = "x86_64")]
        if ctx.t.simd.one_pass() && ctx.d.langevin.is_none() && ctx.t.lat.ny >= 2 {
            return self.one_pass(ctx, cols, c, step);
        }
        self.column_forces(ctx, cols, c);
        let mut f = std::mem::take(&mut self.fcur);
        *step = Self::move_column(ctx, cols, c, &mut f);
        self.fcur = f;
    }

    /// [`Self::column_step`] in one pass over the column's rows
    /// (`column_pass.rs`, AVX-512 and AVX2; no thermostat): the same bits.
    #[cfg(target_arch = "x86_64")]
    fn one_pass(&mut self, ctx: &Ctx, cols: &mut Cols<T>, c: usize, step: &mut ColumnStep) {
        self.one_pass_columns(ctx, cols, c..c + 1, std::slice::from_mut(step));
    }

    /// The step of columns `cs` of the strip `cols` (no thermostat, rule
    /// `all`, not periodic; the incoming forces of the first in `fnext`),
    /// every column's step in one pass, all in one call
    /// ([`column_pass::sweep`](super::lanes::column_pass::sweep)); per-column
    /// results into `ke`. Leaves the buffers as [`Self::column_step`] column
    /// by column does: the last column's incoming forces in `fcur`, its
    /// forces on the next column in `fnext`.
    #[cfg(target_arch = "x86_64")]
    fn one_pass_columns(&mut self, ctx: &Ctx, cols: &mut Cols<T>, cs: std::ops::Range<usize>, ke: &mut [ColumnStep]) {
        use super::lanes::column_pass::{Out, Strip};
        let (nx, ny, stride) = (ctx.t.lat.nx, ctx.t.lat.ny, cols.stride);
        let n = cs.len();
        assert!(ke.len() == n);
        let p = pass_params(ctx);
        self.outs.resize(n, Out::default());
        {
            let Worker {
                fcur: [bx, by],
                fnext: [ax, ay],
                candidates,
                ends,
                outs,
                ..
            } = self;
            let cn = ctx.t.lat.next_column(cs.end - 1);
            let (u, v, right) = cols.columns_and_next(cs.clone(), cn);
            let strip = Strip {
                c0: cs.start,
                nx,
                ny,
                stride,
                u,
                v,
                right,
                alive: [&ctx.t.alive[0], &ctx.t.alive[1], &ctx.t.alive[2]],
                damped_column: &ctx.t.damped_column,
                f: [[&mut ax[..], &mut ay[..]], [&mut bx[..], &mut by[..]]],
            };
            if ctx.t.mixed {
                T::column_pass_sweep::<true>(ctx.t.simd, strip, &p, ends, candidates, outs)
            } else {
                T::column_pass_sweep::<false>(ctx.t.simd, strip, &p, ends, candidates, outs)
            }
        }
        // The pass alternates the buffers from `fnext` on: after an odd
        // number of columns the last one's forces on the next column are
        // in `fcur`.
        if n % 2 == 1 {
            std::mem::swap(&mut self.fcur, &mut self.fnext);
        }
        let o = (cs.start - cols.c0) * stride;
        for (i, (step, out)) in ke.iter_mut().zip(&self.outs).enumerate() {
            *step = pass_step(ctx, cols, o + i * stride, out.v2, out.damping, out.clamp_fy);
        }
    }

    /// One step of the strip `cols`; per-column samples into `ke`.
    pub(super) fn sweep(&mut self, ctx: &Ctx, mut cols: Cols<T>, ke: &mut [ColumnStep]) {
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
        #[cfg(target_arch = "x86_64")]
        if ctx.t.simd.one_pass() && ctx.d.langevin.is_none() && ctx.t.lat.ny >= 2 && !periodic && !ctx.lagged_check {
            return self.one_pass_columns(ctx, &mut cols, c0..c1, ke);
        }
        for c in c0..c1 {
            if periodic && c == 0 {
                // Column 0 still waits for the last column's bonds.
                self.column_forces(ctx, &cols, c);
                std::mem::swap(&mut self.fsave, &mut self.fcur);
                continue;
            }
            self.column_step(ctx, &mut cols, c, &mut ke[c - c0]);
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

/// The one pass's constants for a step of `ctx`, with the damping of an
/// undamped column (see [`Params::for_column`](super::lanes::column_pass::Params::for_column)).
#[cfg(target_arch = "x86_64")]
fn pass_params(ctx: &Ctx) -> super::lanes::column_pass::Params {
    let d = ctx.d;
    super::lanes::column_pass::Params {
        alpha: d.spring.alpha,
        lim2: ctx.fused_check.then_some(d.break_length * d.break_length),
        gamma: d.gamma,
        damped: super::lanes::column_pass::Damped::Rows(ctx.t.damped_rows),
        kick: ctx.kick,
        dt: d.dt,
        sample: ctx.want_sample,
    }
}

/// A column's [`ColumnStep`] from what its one pass measured (the sample
/// only when asked for), its clamps moved by the ramp.
#[cfg(target_arch = "x86_64")]
fn pass_step<T: Real>(
    ctx: &Ctx,
    cols: &mut Cols<T>,
    o: usize,
    v2: f64,
    damping: f64,
    clamp_fy: [f64; 2],
) -> ColumnStep {
    let sample = if ctx.want_sample {
        Sample {
            kinetic_energy: v2,
            bottom_force: clamp_fy[0],
            top_force: clamp_fy[1],
        }
    } else {
        Sample::default()
    };
    let flows = EnergyFlows {
        damping,
        clamp_work: ramp_clamps(ctx, cols, o, clamp_fy),
        ..EnergyFlows::default()
    };
    ColumnStep { sample, flows }
}

/// The clamps of a strain ramp (`clamp_velocity`), in a column at offset `o`
/// of `cols` whose clamp rows feel the y forces `[bottom, top]`: the clamp
/// rows moved by this step's share of the ramp, and the work the clamps did
/// (the trapezoid rule over the ramp: the first step, a half kick, weighs
/// half); 0 without a ramp. The clamp rows are never kicked or removed (the
/// notch stays clear of them), so it may run before or after the kick.
fn ramp_clamps<T: Real>(ctx: &Ctx, cols: &mut Cols<T>, o: usize, [fb, ft]: [f64; 2]) -> f64 {
    let [vb, vt] = ctx.d.clamp_velocity;
    if vb == 0.0 && vt == 0.0 {
        return 0.0;
    }
    let (dt, ny) = (ctx.d.dt, ctx.t.lat.ny);
    cols.uy[o] += T::of(dt * vb);
    cols.uy[o + ny - 1] += T::of(dt * vt);
    -(fb * vb + ft * vt) * ctx.kick
}
