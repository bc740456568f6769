//! Forces of a block of bonds of one direction: the innermost loop of the
//! lattice kernel.
//!
//! A block is `n` consecutive bonds of one direction `e` owned by
//! consecutive atoms of a column: `r = e + u_j - u_i`, force `b = s r` on
//! atom i with `s = alpha (len - 1) / len`, and `s = 0` for dead slots.
//! `r^2` is `rx rx + ry ry` in this order, without fused multiply-add, in
//! every path, so the breaking tests see the same bits as the bond-list
//! kernel and LAMMPS (ties between mirror bonds stay exact ties).
//!
//! Two implementations of the force factor:
//!
//! * with AVX-512 (when the build targets a CPU that has it), eight bonds at
//!   a time and `s = alpha (1 - y)` with `y = 1/len` from the hardware's
//!   14-bit reciprocal square root refined by Newton steps `y <- y (3/2 -
//!   r^2 y^2 / 2)`: two for [`Precision::F64`](crate::integrate::Precision)
//!   (relative error of y ~1e-16, the rounding of a square root and a
//!   division), one for `Mixed` (~1e-8); no division and no square root;
//! * elsewhere, four at a time with `wide`: `alpha (len - 1) / len` with the
//!   IEEE square root and division, or their f32 versions for `Mixed`.

use crate::breaking::Candidate;
use wide::{f32x4, f64x4};

/// The breaking check done inside the force pass (rule `all`): bonds of
/// this block longer than sqrt(lim2) exert no force and are reported.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fuse {
    pub lim2: f64,
    pub dir: usize,
    pub first_atom: usize,
}

/// Portable path: four bonds at a time, `s = alpha (len - 1) / len`. With
/// `s = alpha (len - 1) / len`. With `MIXED`, `s = alpha (r^2 - 1) / (len
/// (len + 1))` with r^2 - 1 in f64 and the denominator (which needs no more
/// than its relative precision) in f32: the costly square root and division
/// run at single precision.
#[allow(dead_code)] // used only where AVX-512 is missing
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn portable<const MIXED: bool>(
    alpha: f64,
    e: [f64; 2],
    uxi: &[f64],
    uyi: &[f64],
    uxj: &[f64],
    uyj: &[f64],
    alive: &[u8],
    bx: &mut [f64],
    by: &mut [f64],
    lim2: f64,
) -> bool {
    let n = alive.len();
    let (uxi, uyi, uxj, uyj) = (&uxi[..n], &uyi[..n], &uxj[..n], &uyj[..n]);
    let (bx, by) = (&mut bx[..n], &mut by[..n]);
    // Explicit 4-wide SIMD (stable Rust, `wide`): the same IEEE operations
    // as the scalar tail, so the results do not depend on the split.
    const W: usize = 4;
    let factor = |r2: f64| -> f64 {
        if MIXED {
            let l = (r2 as f32).sqrt();
            alpha * (r2 - 1.0) * (1.0 / (l * (l + 1.0))) as f64
        } else {
            let len = r2.sqrt();
            alpha * (len - 1.0) / len
        }
    };
    let mut over = false;
    let full = n / W * W;
    let load = |v: &[f64], k: usize| f64x4::from(<[f64; W]>::try_from(&v[k..k + W]).expect("W values"));
    let (ex, ey, a, one, zero) = (
        f64x4::splat(e[0]),
        f64x4::splat(e[1]),
        f64x4::splat(alpha),
        f64x4::splat(1.0),
        f64x4::splat(0.0),
    );
    let (onef, lim) = (f32x4::splat(1.0), f64x4::splat(lim2));
    for k in (0..full).step_by(W) {
        let rx = ex + (load(uxj, k) - load(uxi, k));
        let ry = ey + (load(uyj, k) - load(uyi, k));
        let r2 = rx * rx + ry * ry;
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
        let rx = e[0] + (uxj[k] - uxi[k]);
        let ry = e[1] + (uyj[k] - uyi[k]);
        let r2 = rx * rx + ry * ry;
        over |= alive[k] != 0 && r2 > lim2;
        let s = if alive[k] != 0 { factor(r2) } else { 0.0 };
        bx[k] = s * rx;
        by[k] = s * ry;
    }
    over
}

/// Forces of one block into `bx`, `by` (see the module header).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn bond_block<const MIXED: bool>(
    alpha: f64,
    e: [f64; 2],
    uxi: &[f64],
    uyi: &[f64],
    uxj: &[f64],
    uyj: &[f64],
    alive: &[u8],
    bx: &mut [f64],
    by: &mut [f64],
    fuse: Option<Fuse>,
    out: &mut Vec<Candidate>,
) {
    #[cfg(all(
        target_arch = "x86_64",
        target_feature = "avx512f",
        target_feature = "avx512bw",
        target_feature = "avx512vl"
    ))]
    let over = avx512::<MIXED>(
        alpha,
        e,
        uxi,
        uyi,
        uxj,
        uyj,
        alive,
        bx,
        by,
        fuse.map_or(f64::INFINITY, |f| f.lim2),
    );
    #[cfg(not(all(
        target_arch = "x86_64",
        target_feature = "avx512f",
        target_feature = "avx512bw",
        target_feature = "avx512vl"
    )))]
    let over = portable::<MIXED>(
        alpha,
        e,
        uxi,
        uyi,
        uxj,
        uyj,
        alive,
        bx,
        by,
        fuse.map_or(f64::INFINITY, |f| f.lim2),
    );
    if let (true, Some(f)) = (over, fuse) {
        breaks_in_block(f, e, uxi, uyi, uxj, uyj, alive, bx, by, out);
    }
}

/// The rare case of a block with bonds over threshold (rule `all`, checked
/// in the force pass): they break before this step's forces, so they exert
/// none, and they are reported.
#[cold]
#[allow(clippy::too_many_arguments)]
fn breaks_in_block(
    f: Fuse,
    e: [f64; 2],
    uxi: &[f64],
    uyi: &[f64],
    uxj: &[f64],
    uyj: &[f64],
    alive: &[u8],
    bx: &mut [f64],
    by: &mut [f64],
    out: &mut Vec<Candidate>,
) {
    for k in 0..alive.len() {
        let rx = e[0] + (uxj[k] - uxi[k]);
        let ry = e[1] + (uyj[k] - uyi[k]);
        let r2 = rx * rx + ry * ry;
        if alive[k] != 0 && r2 > f.lim2 {
            bx[k] = 0.0;
            by[k] = 0.0;
            out.push(Candidate {
                bond: (3 * (f.first_atom + k) + f.dir) as u32,
                r2,
            });
        }
    }
}

/// AVX-512 path: eight bonds per iteration, the last iteration masked (no
/// scalar tail). Returns whether an alive bond has `r^2 > lim2`.
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx512f",
    target_feature = "avx512bw",
    target_feature = "avx512vl"
))]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn avx512<const MIXED: bool>(
    alpha: f64,
    e: [f64; 2],
    uxi: &[f64],
    uyi: &[f64],
    uxj: &[f64],
    uyj: &[f64],
    alive: &[u8],
    bx: &mut [f64],
    by: &mut [f64],
    lim2: f64,
) -> bool {
    use std::arch::x86_64::*;
    let n = alive.len();
    assert!(uxi.len() >= n && uyi.len() >= n && uxj.len() >= n && uyj.len() >= n);
    assert!(bx.len() >= n && by.len() >= n);
    let mut over: __mmask8 = 0;
    // SAFETY: the target features are enabled for the whole build (cfg
    // above); every load and store is masked to lanes k + l < n, in bounds
    // of all slices by the asserts.
    unsafe {
        let (ex, ey) = (_mm512_set1_pd(e[0]), _mm512_set1_pd(e[1]));
        let (a, half, three_halves, lim) = (
            _mm512_set1_pd(alpha),
            _mm512_set1_pd(0.5),
            _mm512_set1_pd(1.5),
            _mm512_set1_pd(lim2),
        );
        let mut k = 0;
        while k < n {
            let m: __mmask8 = if n - k >= 8 {
                0xff
            } else {
                ((1u32 << (n - k)) - 1) as u8
            };
            let load = |v: &[f64]| _mm512_maskz_loadu_pd(m, v.as_ptr().add(k));
            let rx = _mm512_add_pd(ex, _mm512_sub_pd(load(uxj), load(uxi)));
            let ry = _mm512_add_pd(ey, _mm512_sub_pd(load(uyj), load(uyi)));
            let r2 = _mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(ry, ry));
            let bytes = _mm_maskz_loadu_epi8(m as __mmask16, alive.as_ptr().add(k) as *const i8);
            let live = _mm_test_epi8_mask(bytes, bytes) as __mmask8 & m;
            over |= _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(live, r2, lim);
            // Dead and padding lanes have r^2 = |e|^2 = 1: no infinities.
            let h = _mm512_mul_pd(half, r2);
            let mut y = _mm512_rsqrt14_pd(r2);
            for _ in 0..if MIXED { 1 } else { 2 } {
                y = _mm512_mul_pd(y, _mm512_fnmadd_pd(h, _mm512_mul_pd(y, y), three_halves));
            }
            let s = _mm512_maskz_fnmadd_pd(live, a, y, a);
            _mm512_mask_storeu_pd(bx.as_mut_ptr().add(k), m, _mm512_mul_pd(s, rx));
            _mm512_mask_storeu_pd(by.as_mut_ptr().add(k), m, _mm512_mul_pd(s, ry));
            k += 8;
        }
    }
    over != 0
}
