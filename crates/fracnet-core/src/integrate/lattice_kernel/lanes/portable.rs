//! The portable kernels, for any CPU: the bond forces of a block with the
//! IEEE square root and division, a register of `wide` at a time (four f64
//! or eight f32: on x86-64 SSE2 pairs without further target features, on
//! aarch64 NEON) into a buffer, then added; and the leap-frog in a plain loop
//! the compiler vectorises. The same operations in every lane and in the
//! scalar tail, so the results do not depend on the split.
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
use std::ops::{Add, Div, Mul, Sub};
use wide::{f32x4, f32x8, f64x4};

/// Bonds within a column (see [`bond_forces`](super::super::bond_forces)):
/// adds `b[k]` to `f[k]` and `-b[k]` to `f[k + 1]`.
pub(in crate::integrate::lattice_kernel) fn chain<T: Portable, const MIXED: bool>(
    b: Block<T>,
    f: Forces<T>,
    scratch: Forces<T>,
    out: &mut Vec<Candidate>,
) {
    let n = b.alive.len();
    let [sx, sy] = scratch;
    forces_into::<T, MIXED>(b, [&mut *sx, &mut *sy], out);
    for (f, s) in f.into_iter().zip([sx, sy]) {
        let s = &s[..n];
        for (f, b) in f[..n].iter_mut().zip(s) {
            *f += *b;
        }
        for (f, b) in f[1..n + 1].iter_mut().zip(s) {
            *f -= *b;
        }
    }
}

/// Bonds to the next column (see [`bond_forces`](super::super::bond_forces)):
/// adds `b[k]` to `fi[k]` (when given) and `-b[k]` to `fj[k]`.
pub(in crate::integrate::lattice_kernel) fn cross<T: Portable, const MIXED: bool>(
    b: Block<T>,
    fi: Option<Forces<T>>,
    fj: Forces<T>,
    scratch: Forces<T>,
    out: &mut Vec<Candidate>,
) {
    let n = b.alive.len();
    let [sx, sy] = scratch;
    forces_into::<T, MIXED>(b, [&mut *sx, &mut *sy], out);
    let scratch = [sx, sy];
    if let Some(fi) = fi {
        for (f, s) in fi.into_iter().zip(&scratch) {
            for (f, b) in f[..n].iter_mut().zip(&s[..n]) {
                *f += *b;
            }
        }
    }
    for (f, s) in fj.into_iter().zip(&scratch) {
        for (f, b) in f[..n].iter_mut().zip(&s[..n]) {
            *f -= *b;
        }
    }
}

/// The forces of block `b` into `bf`, the bonds over threshold zeroed and reported.
fn forces_into<T: Portable, const MIXED: bool>(b: Block<T>, bf: Forces<T>, out: &mut Vec<Candidate>) {
    let [bx, by] = bf;
    let lim2 = b.fuse.map_or(f64::INFINITY, |f| f.lim2);
    if wide_forces::<T, MIXED>(&b, bx, by, T::of(lim2)) {
        if let Some(f) = b.fuse {
            breaks_in_block(f, &b, bx, by, out);
        }
    }
}

/// A register of `wide` lanes of a float type, and what the bond loop asks of it.
pub(in crate::integrate::lattice_kernel) trait Portable: Float {
    /// The register.
    type W: Copy + Add<Output = Self::W> + Sub<Output = Self::W> + Mul<Output = Self::W> + Div<Output = Self::W>;
    /// Lanes per register.
    const LANES: usize;
    /// Every lane `x`.
    fn splat(x: Self) -> Self::W;
    /// `v[k..k + LANES]`.
    fn load_lanes(v: &[Self], k: usize) -> Self::W;
    /// `v[k..k + LANES] = w`.
    fn store_lanes(w: Self::W, v: &mut [Self], k: usize);
    /// All-ones lanes where the byte `alive[lane]` is not zero.
    fn alive(alive: &[u8]) -> Self::W;
    /// Whether a lane of `mask` has `r2 > lim2`.
    fn any_over(mask: Self::W, r2: Self::W, lim2: Self::W) -> bool;
    /// `s` on the lanes of `mask`, zero elsewhere.
    fn select(mask: Self::W, s: Self::W) -> Self::W;
    /// The force factor of a register of bonds (`mixed` or not, in f64).
    fn wide_factor<const MIXED: bool>(alpha: Self::W, r2: Self::W) -> Self::W;
    /// The force factor of one bond, by the same operations.
    fn factor<const MIXED: bool>(alpha: Self, r2: Self) -> Self;
}

impl Portable for f64 {
    type W = f64x4;
    const LANES: usize = 4;
    #[inline(always)]
    fn splat(x: f64) -> f64x4 {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn load_lanes(v: &[f64], k: usize) -> f64x4 {
        f64x4::from(<[f64; 4]>::try_from(&v[k..k + 4]).expect("4 values"))
    }
    #[inline(always)]
    fn store_lanes(w: f64x4, v: &mut [f64], k: usize) {
        v[k..k + 4].copy_from_slice(&w.to_array());
    }
    #[inline(always)]
    fn alive(a: &[u8]) -> f64x4 {
        f64x4::from([a[0] as f64, a[1] as f64, a[2] as f64, a[3] as f64]).simd_ne(f64x4::splat(0.0))
    }
    #[inline(always)]
    fn any_over(mask: f64x4, r2: f64x4, lim2: f64x4) -> bool {
        (mask & r2.simd_gt(lim2)).any()
    }
    #[inline(always)]
    fn select(mask: f64x4, s: f64x4) -> f64x4 {
        mask.bitselect(s, f64x4::splat(0.0))
    }
    #[inline(always)]
    fn wide_factor<const MIXED: bool>(a: f64x4, r2: f64x4) -> f64x4 {
        let one = f64x4::splat(1.0);
        if MIXED {
            let onef = f32x4::splat(1.0);
            let r = r2.to_array();
            let l = f32x4::from([r[0] as f32, r[1] as f32, r[2] as f32, r[3] as f32]).sqrt();
            let d = (onef / (l * (l + onef))).to_array();
            a * (r2 - one) * f64x4::from([d[0] as f64, d[1] as f64, d[2] as f64, d[3] as f64])
        } else {
            let len = r2.sqrt();
            a * (len - one) / len
        }
    }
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
}

/// f32 has no mixed arithmetic.
impl Portable for f32 {
    type W = f32x8;
    const LANES: usize = 8;
    #[inline(always)]
    fn splat(x: f32) -> f32x8 {
        f32x8::splat(x)
    }
    #[inline(always)]
    fn load_lanes(v: &[f32], k: usize) -> f32x8 {
        f32x8::from(<[f32; 8]>::try_from(&v[k..k + 8]).expect("8 values"))
    }
    #[inline(always)]
    fn store_lanes(w: f32x8, v: &mut [f32], k: usize) {
        v[k..k + 8].copy_from_slice(&w.to_array());
    }
    #[inline(always)]
    fn alive(a: &[u8]) -> f32x8 {
        let a: [u8; 8] = a[..8].try_into().expect("8 bytes");
        f32x8::from(a.map(|b| b as f32)).simd_ne(f32x8::splat(0.0))
    }
    #[inline(always)]
    fn any_over(mask: f32x8, r2: f32x8, lim2: f32x8) -> bool {
        (mask & r2.simd_gt(lim2)).any()
    }
    #[inline(always)]
    fn select(mask: f32x8, s: f32x8) -> f32x8 {
        mask.bitselect(s, f32x8::splat(0.0))
    }
    #[inline(always)]
    fn wide_factor<const MIXED: bool>(a: f32x8, r2: f32x8) -> f32x8 {
        let len = r2.sqrt();
        a * (len - f32x8::splat(1.0)) / len
    }
    #[inline(always)]
    fn factor<const MIXED: bool>(alpha: f32, r2: f32) -> f32 {
        let len = r2.sqrt();
        alpha * (len - 1.0) / len
    }
}

/// A register of bonds at a time into `bx`, `by`, then the scalar tail;
/// returns whether an alive bond has `r^2 > lim2`.
#[inline(always)]
fn wide_forces<T: Portable, const MIXED: bool>(b: &Block<T>, bx: &mut [T], by: &mut [T], lim2: T) -> bool {
    let n = b.alive.len();
    let alive = b.alive;
    let ([uxi, uyi], [uxj, uyj]) = (b.ui.map(|u| &u[..n]), b.uj.map(|u| &u[..n]));
    let (bx, by) = (&mut bx[..n], &mut by[..n]);
    let w = T::LANES;
    let mut over = false;
    let full = n / w * w;
    let e = [T::of(b.e[0]), T::of(b.e[1])];
    let (ew, a, lim) = (
        [T::splat(e[0]), T::splat(e[1])],
        T::splat(T::of(b.alpha)),
        T::splat(lim2),
    );
    for k in (0..full).step_by(w) {
        let load = |v: &[T]| T::load_lanes(v, k);
        let ([rx, ry], r2) = stretch(ew, [load(uxi), load(uyi)], [load(uxj), load(uyj)]);
        let s = T::wide_factor::<MIXED>(a, r2);
        let mask = T::alive(&alive[k..k + w]);
        over |= T::any_over(mask, r2, lim);
        let s = T::select(mask, s);
        T::store_lanes(s * rx, bx, k);
        T::store_lanes(s * ry, by, k);
    }
    for k in full..n {
        let ([rx, ry], r2) = stretch(e, [uxi[k], uyi[k]], [uxj[k], uyj[k]]);
        over |= alive[k] != 0 && r2 > lim2;
        let s = if alive[k] != 0 {
            T::factor::<MIXED>(T::of(b.alpha), r2)
        } else {
            T::ZERO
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
fn breaks_in_block<T: Portable>(f: Fuse, b: &Block<T>, bx: &mut [T], by: &mut [T], out: &mut Vec<Candidate>) {
    let e = [T::of(b.e[0]), T::of(b.e[1])];
    for k in 0..b.alive.len() {
        let (_, r2) = stretch(e, [b.ui[0][k], b.ui[1][k]], [b.uj[0][k], b.uj[1][k]]);
        if b.alive[k] == INTACT && r2 > T::of(f.lim2) {
            bx[k] = T::ZERO;
            by[k] = T::ZERO;
            out.push(Candidate {
                bond: (3 * (f.first_atom + k) + f.dir) as u32,
                r2: r2.wide(),
            });
        }
    }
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
/// count and tile). The vector paths sum the same way, on eight f64 lanes.
pub(in crate::integrate::lattice_kernel) const V2_LANES: usize = 8;

/// The lanes added pairwise: ((0 + 1) + (2 + 3)) + ((4 + 5) + (6 + 7)).
pub(in crate::integrate::lattice_kernel) fn lane_sum(a: &[f64; V2_LANES]) -> f64 {
    ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]))
}
