//! The portable kernels, for any CPU: the bond forces of a block with the
//! IEEE square root and division (f64 four bonds at a time with `wide`
//! into a buffer, then added; f32 in a plain loop), and the leap-frog in a
//! plain loop the compiler vectorises.
//!
//! With `mixed` the f64 force factor is `alpha (r^2 - 1) / (len (len + 1))`
//! with r^2 - 1 in f64 and the denominator (which needs no more than its
//! relative precision) in f32: the costly square root and division run at
//! single precision.

use super::super::bond_forces::{Block, Forces, Fuse, INTACT};
use super::super::float::Float;
use super::super::leapfrog::Rows;
use crate::breaking::Candidate;
use crate::integrate::{kicked, stretch};
use wide::{f32x4, f64x4};

/// Bonds within a column, f64 (see [`bond_forces`](super::super::bond_forces)).
pub(in crate::integrate::lattice_kernel) fn chain_f64<const MIXED: bool>(
    b: Block<f64>,
    f: Forces<f64>,
    scratch: Forces<f64>,
    out: &mut Vec<Candidate>,
) {
    let n = b.alive.len();
    let [sx, sy] = scratch;
    forces_into::<MIXED>(b, [&mut *sx, &mut *sy], out);
    for (f, s) in f.into_iter().zip([sx, sy]) {
        let s = &s[..n];
        for (f, b) in f[..n].iter_mut().zip(s) {
            *f += b;
        }
        for (f, b) in f[1..n + 1].iter_mut().zip(s) {
            *f -= b;
        }
    }
}

/// Bonds to the next column, f64 (see [`bond_forces`](super::super::bond_forces)).
pub(in crate::integrate::lattice_kernel) fn cross_f64<const MIXED: bool>(
    b: Block<f64>,
    fi: Option<Forces<f64>>,
    fj: Forces<f64>,
    scratch: Forces<f64>,
    out: &mut Vec<Candidate>,
) {
    let n = b.alive.len();
    let [sx, sy] = scratch;
    forces_into::<MIXED>(b, [&mut *sx, &mut *sy], out);
    let scratch = [sx, sy];
    if let Some(fi) = fi {
        for (f, s) in fi.into_iter().zip(&scratch) {
            for (f, b) in f[..n].iter_mut().zip(&s[..n]) {
                *f += b;
            }
        }
    }
    for (f, s) in fj.into_iter().zip(&scratch) {
        for (f, b) in f[..n].iter_mut().zip(&s[..n]) {
            *f -= b;
        }
    }
}

/// The forces of block `b` into `bf`, the bonds over threshold zeroed and reported.
fn forces_into<const MIXED: bool>(b: Block<f64>, bf: Forces<f64>, out: &mut Vec<Candidate>) {
    let [bx, by] = bf;
    let lim2 = b.fuse.map_or(f64::INFINITY, |f| f.lim2);
    if four_wide::<MIXED>(&b, bx, by, lim2) {
        if let Some(f) = b.fuse {
            breaks_in_block(f, &b, bx, by, out);
        }
    }
}

/// The force factor `s` of one bond (f64, `mixed` or not).
#[inline(always)]
fn factor<const MIXED: bool>(alpha: f64, r2: f64) -> f64 {
    if MIXED {
        let l = (r2 as f32).sqrt();
        alpha * (r2 - 1.0) * (1.0 / (l * (l + 1.0))) as f64
    } else {
        let len = r2.sqrt();
        alpha * (len - 1.0) / len
    }
}

/// Four bonds at a time into `bx`, `by`; returns whether an alive bond has
/// `r^2 > lim2`. The same IEEE operations as the scalar tail, so the results
/// do not depend on the split.
#[inline(always)]
fn four_wide<const MIXED: bool>(b: &Block<f64>, bx: &mut [f64], by: &mut [f64], lim2: f64) -> bool {
    let n = b.alive.len();
    let alive = b.alive;
    let ([uxi, uyi], [uxj, uyj]) = (b.ui.map(|u| &u[..n]), b.uj.map(|u| &u[..n]));
    let (bx, by) = (&mut bx[..n], &mut by[..n]);
    const W: usize = 4;
    let mut over = false;
    let full = n / W * W;
    let load = |v: &[f64], k: usize| f64x4::from(<[f64; W]>::try_from(&v[k..k + W]).expect("W values"));
    let (e, a, one, zero) = (
        [f64x4::splat(b.e[0]), f64x4::splat(b.e[1])],
        f64x4::splat(b.alpha),
        f64x4::splat(1.0),
        f64x4::splat(0.0),
    );
    let (onef, lim) = (f32x4::splat(1.0), f64x4::splat(lim2));
    for k in (0..full).step_by(W) {
        let ([rx, ry], r2) = stretch(e, [load(uxi, k), load(uyi, k)], [load(uxj, k), load(uyj, k)]);
        let s = if MIXED {
            let r = r2.to_array();
            let l = f32x4::from([r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32]).sqrt();
            let d = (onef / (l * (l + onef))).to_array();
            a * (r2 - one) * f64x4::from([d[0] as f64, d[1] as f64, d[2] as f64, d[3] as f64])
        } else {
            let len = r2.sqrt();
            a * (len - one) / len
        };
        let al = &alive[k..k + W];
        let mask = f64x4::from([al[0] as f64, al[1] as f64, al[2] as f64, al[3] as f64]).simd_ne(zero);
        over |= (mask & r2.simd_gt(lim)).any();
        let s = mask.bitselect(s, zero);
        bx[k..k + W].copy_from_slice(&(s * rx).to_array());
        by[k..k + W].copy_from_slice(&(s * ry).to_array());
    }
    for k in full..n {
        let ([rx, ry], r2) = stretch(b.e, [uxi[k], uyi[k]], [uxj[k], uyj[k]]);
        over |= alive[k] != 0 && r2 > lim2;
        let s = if alive[k] != 0 {
            factor::<MIXED>(b.alpha, r2)
        } else {
            0.0
        };
        bx[k] = s * rx;
        by[k] = s * ry;
    }
    over
}

/// The rare case of a block with bonds over threshold (rule `all`, checked
/// in the force pass): they break before this step's forces, so they exert
/// none, and they are reported.
#[cold]
fn breaks_in_block(f: Fuse, b: &Block<f64>, bx: &mut [f64], by: &mut [f64], out: &mut Vec<Candidate>) {
    for k in 0..b.alive.len() {
        let (_, r2) = stretch(b.e, [b.ui[0][k], b.ui[1][k]], [b.uj[0][k], b.uj[1][k]]);
        if b.alive[k] == INTACT && r2 > f.lim2 {
            bx[k] = 0.0;
            by[k] = 0.0;
            out.push(Candidate {
                bond: (3 * (f.first_atom + k) + f.dir) as u32,
                r2,
            });
        }
    }
}

/// Bonds within a column, f32: adds `b[k]` to `f[k]` and `-b[k]` to `f[k + 1]`.
pub(in crate::integrate::lattice_kernel) fn chain_f32(b: Block<f32>, f: Forces<f32>, out: &mut Vec<Candidate>) {
    let n = b.alive.len();
    let [fx, fy] = f;
    for k in 0..n {
        let (bx, by) = bond_f32(&b, k, out);
        fx[k] += bx;
        fy[k] += by;
        fx[k + 1] -= bx;
        fy[k + 1] -= by;
    }
}

/// Bonds to the next column, f32: adds `b[k]` to `fi[k]` (when given) and
/// `-b[k]` to `fj[k]`.
pub(in crate::integrate::lattice_kernel) fn cross_f32(
    b: Block<f32>,
    fi: Option<Forces<f32>>,
    fj: Forces<f32>,
    out: &mut Vec<Candidate>,
) {
    let n = b.alive.len();
    let [fjx, fjy] = fj;
    let mut fi = fi;
    for k in 0..n {
        let (bx, by) = bond_f32(&b, k, out);
        if let Some([fix, fiy]) = fi.as_mut() {
            fix[k] += bx;
            fiy[k] += by;
        }
        fjx[k] -= bx;
        fjy[k] -= by;
    }
}

/// The f32 force of bond `k` (zero if dead or, checked, over threshold).
#[inline(always)]
fn bond_f32(b: &Block<f32>, k: usize, out: &mut Vec<Candidate>) -> (f32, f32) {
    let e = [b.e[0] as f32, b.e[1] as f32];
    let ([rx, ry], r2) = stretch(e, [b.ui[0][k], b.ui[1][k]], [b.uj[0][k], b.uj[1][k]]);
    if b.alive[k] == 0 {
        return (0.0, 0.0);
    }
    if let Some(f) = b.fuse {
        if r2 > f.lim2 as f32 && b.alive[k] == INTACT {
            out.push(Candidate {
                bond: (3 * (f.first_atom + k) + f.dir) as u32,
                r2: r2 as f64,
            });
            return (0.0, 0.0);
        }
    }
    let len = r2.sqrt();
    let s = b.alpha as f32 * (len - 1.0) / len;
    (s * rx, s * ry)
}

/// Kick and drift of `r` with damping `g` in any float type, in a plain
/// loop (the compiler vectorises it); with `sample = Some(dt / 2)` the sum
/// of the full-step |v(t)|^2 = |v + dt/2 (f - g v)|^2 of the rows (see
/// [`V2_LANES`]).
pub(in crate::integrate::lattice_kernel) fn kick_drift<T: Float>(
    r: Rows<T>,
    g: T,
    kick: T,
    dt: T,
    sample: Option<T>,
) -> f64 {
    let mut acc = [0.0f64; V2_LANES];
    for k in 0..r.ux.len() {
        if let Some(h) = sample {
            let (wx, wy) = (kicked(r.vx[k], r.fx[k], g, h), kicked(r.vy[k], r.fy[k], g, h));
            acc[k % V2_LANES] += (wx * wx + wy * wy).wide();
        }
        let nvx = kicked(r.vx[k], r.fx[k], g, kick);
        let nvy = kicked(r.vy[k], r.fy[k], g, kick);
        r.vx[k] = nvx;
        r.vy[k] = nvy;
        r.ux[k] += dt * nvx;
        r.uy[k] += dt * nvy;
    }
    lane_sum(&acc)
}

/// Accumulators of the full-step v^2 sum: row k goes to lane k mod 8, in
/// order, so that the sum is not one chain of dependent additions (a
/// latency of 4 cycles per atom, which made a sampled step cost twice a plain
/// one) and its order is fixed by the column alone (the same for any thread
/// count and tile). The AVX-512 path sums the same way, eight f64 lanes.
pub(in crate::integrate::lattice_kernel) const V2_LANES: usize = 8;

/// The lanes added pairwise: ((0 + 1) + (2 + 3)) + ((4 + 5) + (6 + 7)).
pub(in crate::integrate::lattice_kernel) fn lane_sum(a: &[f64; V2_LANES]) -> f64 {
    ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]))
}

/// The portable path's bond loops of a float type: four-wide `wide` f64
/// (`scratch` holds its forces), plain f32 loops.
pub(in crate::integrate::lattice_kernel) trait Portable: Float {
    /// Bonds within a column.
    fn portable_chain<const MIXED: bool>(
        b: Block<Self>,
        f: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    );
    /// Bonds to the next column.
    fn portable_cross<const MIXED: bool>(
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    );
}

impl Portable for f64 {
    fn portable_chain<const MIXED: bool>(
        b: Block<f64>,
        f: Forces<f64>,
        scratch: Forces<f64>,
        out: &mut Vec<Candidate>,
    ) {
        chain_f64::<MIXED>(b, f, scratch, out)
    }
    fn portable_cross<const MIXED: bool>(
        b: Block<f64>,
        fi: Option<Forces<f64>>,
        fj: Forces<f64>,
        scratch: Forces<f64>,
        out: &mut Vec<Candidate>,
    ) {
        cross_f64::<MIXED>(b, fi, fj, scratch, out)
    }
}

/// f32 has no mixed arithmetic, and its loops need no scratch.
impl Portable for f32 {
    fn portable_chain<const MIXED: bool>(
        b: Block<f32>,
        f: Forces<f32>,
        _scratch: Forces<f32>,
        out: &mut Vec<Candidate>,
    ) {
        chain_f32(b, f, out)
    }
    fn portable_cross<const MIXED: bool>(
        b: Block<f32>,
        fi: Option<Forces<f32>>,
        fj: Forces<f32>,
        _scratch: Forces<f32>,
        out: &mut Vec<Candidate>,
    ) {
        cross_f32(b, fi, fj, out)
    }
}
