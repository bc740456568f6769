//! The fused kernel of the triangular lattice.
//!
//! State is struct-of-arrays in column-major order and bonds are found by
//! index arithmetic (see [`crate::lattice::triangular`]), with one alive mask
//! per forward direction. One step streams the lattice once, column by column:
//!
//! 1. forces of the column's forward bonds, first into a small per-column
//!    buffer (so the loops vectorise), then added to the column and to the
//!    next column's accumulator;
//! 2. the column's force is then complete: kick and drift it at once (its old
//!    positions are no longer needed: the next column's bonds only reach
//!    forward);
//! 3. with a lag of one column, the squared lengths of the bonds whose two
//!    atoms have both moved are tested against d*^2: the check of the next
//!    step, done while the data are in cache.
//!
//! With periodic x, column 0 waits for the last column and moves at the end.

use super::{Dynamics, Kernel, State, StepReport};
use crate::breaking::{self, Candidate};
use crate::lattice::triangular::DIRECTIONS;
use crate::lattice::{role, BondState, Network, Triangular};

/// Fused leap-frog on a triangular lattice.
#[derive(Clone, Debug)]
pub struct LatticeKernel {
    lat: Triangular,
    /// `alive[dir][atom]`: 1 while the bond slot holds an intact bond.
    alive: [Vec<u8>; 3],
    /// 1 for atoms the integrator moves (not clamped, not removed).
    mobile: Vec<u8>,
    /// Whether each column is damped.
    damped_column: Vec<bool>,
    fcur: [Vec<f64>; 2],
    fnext: [Vec<f64>; 2],
    fsave: [Vec<f64>; 2],
    bx: Vec<f64>,
    by: Vec<f64>,
    candidates: Vec<Candidate>,
    scratch: breaking::Scratch,
}

impl LatticeKernel {
    /// The kernel for `net`, or `None` if `net` is not a plain triangular
    /// lattice (unit rest lengths, clamps on the first and last rows, the same
    /// damping on every atom of a column).
    pub fn new(net: &Network) -> Option<Self> {
        let lat = net.lattice?;
        let (nx, ny) = (lat.nx, lat.ny);
        if net.rest_length.iter().any(|&r| r != 1.0) || ny < 3 {
            return None;
        }
        let mut damped_column = vec![false; nx];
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
                if (f & role::DAMPED != 0) != d || (f & role::CLAMPED) != clamp {
                    return None;
                }
            }
            damped_column[c] = d;
        }
        let mobile = net.flags.iter().map(|&f| u8::from(f & role::FROZEN == 0)).collect();
        let zeros = || vec![0.0; ny];
        let mut k = LatticeKernel {
            lat,
            alive: [vec![0; nx * ny], vec![0; nx * ny], vec![0; nx * ny]],
            mobile,
            damped_column,
            fcur: [zeros(), zeros()],
            fnext: [zeros(), zeros()],
            fsave: [zeros(), zeros()],
            bx: zeros(),
            by: zeros(),
            candidates: Vec::new(),
            scratch: breaking::Scratch::default(),
        };
        k.sync_bonds(net);
        Some(k)
    }

    /// Forces of the bonds of direction `dir` owned by column `c`, between
    /// rows `own` of column `c` and rows `other` of column `cj`, added with
    /// `+` to `fcur[own]` and with `-` to `fj[other]`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn bond_block(
        alpha: f64,
        e: [f64; 2],
        uxi: &[f64],
        uyi: &[f64],
        uxj: &[f64],
        uyj: &[f64],
        alive: &[u8],
        bx: &mut [f64],
        by: &mut [f64],
    ) {
        let n = alive.len();
        let (uxi, uyi, uxj, uyj) = (&uxi[..n], &uyi[..n], &uxj[..n], &uyj[..n]);
        let (bx, by) = (&mut bx[..n], &mut by[..n]);
        for k in 0..n {
            let rx = e[0] + (uxj[k] - uxi[k]);
            let ry = e[1] + (uyj[k] - uyi[k]);
            let len = (rx * rx + ry * ry).sqrt();
            let s = alpha * (len - 1.0) / len;
            let s = if alive[k] != 0 { s } else { 0.0 };
            bx[k] = s * rx;
            by[k] = s * ry;
        }
    }

    /// Largest squared length among the alive bonds of one block, and the
    /// candidates over `lim2` pushed with their slot ids.
    #[allow(clippy::too_many_arguments)]
    fn check_block(
        lim2: f64,
        e: [f64; 2],
        dir: usize,
        first_atom: usize,
        uxi: &[f64],
        uyi: &[f64],
        uxj: &[f64],
        uyj: &[f64],
        alive: &[u8],
        out: &mut Vec<Candidate>,
    ) {
        let n = alive.len();
        let (uxi, uyi, uxj, uyj) = (&uxi[..n], &uyi[..n], &uxj[..n], &uyj[..n]);
        let r2_of = |k: usize| {
            let rx = e[0] + (uxj[k] - uxi[k]);
            let ry = e[1] + (uyj[k] - uyi[k]);
            rx * rx + ry * ry
        };
        let mut max = 0.0f64;
        for k in 0..n {
            let r2 = if alive[k] != 0 { r2_of(k) } else { 0.0 };
            max = max.max(r2);
        }
        if max > lim2 {
            for k in 0..n {
                let r2 = r2_of(k);
                if alive[k] != 0 && r2 > lim2 {
                    out.push(Candidate {
                        bond: (3 * (first_atom + k) + dir) as u32,
                        r2,
                    });
                }
            }
        }
    }

    /// Tests the bonds of direction `dirs` owned by column `c` (all of whose
    /// atoms have moved already).
    fn check_column(&mut self, s: &State, c: usize, dirs: &[usize], lim2: f64) {
        let ny = self.lat.ny;
        let base = c * ny;
        for &dir in dirs {
            let (own, other_base, other_off) = match dir {
                0 => (0..ny - 1, base, 1usize as isize),
                _ => {
                    let Some(cn) = self.lat.next_column(c) else {
                        continue;
                    };
                    if dir == 1 {
                        let s1 = Triangular::s1(c);
                        (0..ny - s1, cn * ny, s1 as isize)
                    } else {
                        let s2 = Triangular::s2(c);
                        (s2..ny, cn * ny, -(s2 as isize))
                    }
                }
            };
            let (lo, hi) = (own.start, own.end);
            let jlo = (lo as isize + other_off) as usize;
            let jhi = (hi as isize + other_off) as usize;
            Self::check_block(
                lim2,
                DIRECTIONS[dir],
                dir,
                base + lo,
                &s.ux[base + lo..base + hi],
                &s.uy[base + lo..base + hi],
                &s.ux[other_base + jlo..other_base + jhi],
                &s.uy[other_base + jlo..other_base + jhi],
                &self.alive[dir][base + lo..base + hi],
                &mut self.candidates,
            );
        }
    }

    /// Adds the forces of column `c`'s forward bonds to `fcur` (column c) and
    /// `fnext` (the next column).
    fn column_forces(&mut self, s: &State, c: usize, alpha: f64) {
        let ny = self.lat.ny;
        let base = c * ny;
        let (ux, uy) = (&s.ux[base..base + ny], &s.uy[base..base + ny]);
        // Vertical bonds (r, r + 1).
        Self::bond_block(
            alpha,
            DIRECTIONS[0],
            ux,
            uy,
            &ux[1..],
            &uy[1..],
            &self.alive[0][base..base + ny - 1],
            &mut self.bx,
            &mut self.by,
        );
        {
            let [fx, fy] = &mut self.fcur;
            for r in 0..ny - 1 {
                fx[r] += self.bx[r];
                fy[r] += self.by[r];
            }
            for r in 0..ny - 1 {
                fx[r + 1] -= self.bx[r];
                fy[r + 1] -= self.by[r];
            }
        }
        let Some(cn) = self.lat.next_column(c) else {
            return;
        };
        let nb = cn * ny;
        let (vx, vy) = (&s.ux[nb..nb + ny], &s.uy[nb..nb + ny]);
        // +30 deg: (r, r + s1) of the next column.
        let s1 = Triangular::s1(c);
        let n1 = ny - s1;
        Self::bond_block(
            alpha,
            DIRECTIONS[1],
            &ux[..n1],
            &uy[..n1],
            &vx[s1..],
            &vy[s1..],
            &self.alive[1][base..base + n1],
            &mut self.bx,
            &mut self.by,
        );
        Self::scatter(&mut self.fcur, &mut self.fnext, &self.bx, &self.by, 0, s1, n1);
        // -30 deg: (r, r - s2) of the next column.
        let s2 = Triangular::s2(c);
        let n2 = ny - s2;
        Self::bond_block(
            alpha,
            DIRECTIONS[2],
            &ux[s2..],
            &uy[s2..],
            &vx[..n2],
            &vy[..n2],
            &self.alive[2][base + s2..base + ny],
            &mut self.bx,
            &mut self.by,
        );
        Self::scatter(&mut self.fcur, &mut self.fnext, &self.bx, &self.by, s2, 0, n2);
    }

    #[inline(always)]
    fn scatter(fi: &mut [Vec<f64>; 2], fj: &mut [Vec<f64>; 2], bx: &[f64], by: &[f64], oi: usize, oj: usize, n: usize) {
        let [fix, fiy] = fi;
        let [fjx, fjy] = fj;
        for (f, b) in fix[oi..oi + n].iter_mut().zip(&bx[..n]) {
            *f += b;
        }
        for (f, b) in fiy[oi..oi + n].iter_mut().zip(&by[..n]) {
            *f += b;
        }
        for (f, b) in fjx[oj..oj + n].iter_mut().zip(&bx[..n]) {
            *f -= b;
        }
        for (f, b) in fjy[oj..oj + n].iter_mut().zip(&by[..n]) {
            *f -= b;
        }
    }

    /// Kick and drift of column `c` with its complete force `f`; returns the
    /// column's sum of full-step v^2 when `want_ke`.
    #[allow(clippy::too_many_arguments)]
    fn move_column(
        &self,
        s: &mut State,
        c: usize,
        f: &mut [Vec<f64>; 2],
        d: &Dynamics,
        kick: f64,
        want_ke: bool,
    ) -> f64 {
        let ny = self.lat.ny;
        let base = c * ny;
        let g = if self.damped_column[c] { d.gamma } else { 0.0 };
        let dt = d.dt;
        let (lo, hi) = (base + 1, base + ny - 1);
        let [fx, fy] = f;
        let (fx, fy) = (&mut fx[1..ny - 1], &mut fy[1..ny - 1]);
        let mobile = &self.mobile[lo..hi];
        if let Some(l) = &d.langevin {
            let amp = l.amplitude(dt);
            for k in 0..ny - 2 {
                if mobile[k] != 0 {
                    let a = lo + k;
                    fx[k] += -s.vx[a] / l.damp + amp * l.noise(s.step, a, 0);
                    fy[k] += -s.vy[a] / l.damp + amp * l.noise(s.step, a, 1);
                }
            }
        }
        let (ux, uy) = (&mut s.ux[lo..hi], &mut s.uy[lo..hi]);
        let (vx, vy) = (&mut s.vx[lo..hi], &mut s.vy[lo..hi]);
        let mut ke = 0.0;
        if want_ke {
            for k in 0..ny - 2 {
                let wx = vx[k] + 0.5 * dt * (fx[k] - g * vx[k]);
                let wy = vy[k] + 0.5 * dt * (fy[k] - g * vy[k]);
                ke += wx * wx + wy * wy;
            }
        }
        for k in 0..ny - 2 {
            // Removed atoms have no bonds and no velocity: f = v = 0 keeps them still.
            let nvx = vx[k] + kick * (fx[k] - g * vx[k]);
            let nvy = vy[k] + kick * (fy[k] - g * vy[k]);
            vx[k] = nvx;
            vy[k] = nvy;
            ux[k] += dt * nvx;
            uy[k] += dt * nvy;
        }
        ke
    }
}

impl Kernel for LatticeKernel {
    fn step(&mut self, net: &mut Network, s: &mut State, d: &Dynamics, kick: f64, want_ke: bool) -> StepReport {
        let nx = self.lat.nx;
        let periodic = self.lat.periodic_x;
        let alpha = d.spring.alpha;
        let lim2 = d.break_length * d.break_length;
        for v in self.fnext.iter_mut() {
            v.fill(0.0);
        }
        let mut ke = 0.0;
        for c in 0..nx {
            std::mem::swap(&mut self.fcur, &mut self.fnext);
            for v in self.fnext.iter_mut() {
                v.fill(0.0);
            }
            self.column_forces(s, c, alpha);
            if periodic && c == 0 {
                // Column 0 still waits for the last column's bonds.
                std::mem::swap(&mut self.fsave, &mut self.fcur);
                continue;
            }
            let mut f = std::mem::take(&mut self.fcur);
            ke += self.move_column(s, c, &mut f, d, kick, want_ke);
            self.fcur = f;
            self.check_column(s, c, &[0], lim2);
            if c >= 1 && !(periodic && c == 1) {
                self.check_column(s, c - 1, &[1, 2], lim2);
            }
        }
        if periodic {
            let mut f = std::mem::take(&mut self.fsave);
            for k in 0..2 {
                for (a, b) in f[k].iter_mut().zip(&self.fnext[k]) {
                    *a += b;
                }
            }
            // Column 0's KE is added last: the sum order is fixed, so the result is too.
            ke += self.move_column(s, 0, &mut f, d, kick, want_ke);
            self.fsave = f;
            self.check_column(s, 0, &[0, 1, 2], lim2);
            self.check_column(s, nx - 1, &[1, 2], lim2);
        }
        s.step += 1;
        let broken = breaking::select(net, &mut self.candidates, d.rule, &mut self.scratch);
        for &b in &broken {
            self.alive[b as usize % 3][b as usize / 3] = 0;
        }
        StepReport {
            broken,
            kinetic_energy: want_ke.then_some(0.5 * ke),
        }
    }

    fn sync_bonds(&mut self, net: &Network) {
        for (b, st) in net.bond_state.iter().enumerate() {
            self.alive[b % 3][b / 3] = u8::from(*st == BondState::Intact);
        }
    }

    fn name(&self) -> &'static str {
        "lattice"
    }
}
