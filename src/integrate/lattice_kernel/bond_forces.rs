//! Forces of the bonds of one direction along a column: the innermost
//! loops of the lattice kernel.
//!
//! A block is `n` consecutive bonds of one direction `e` owned by
//! consecutive atoms of a column: `r = e + u_j - u_i`, force `b = s r` on
//! atom i and `-b` on atom j, with `s = alpha (len - 1) / len` and `s = 0`
//! for dead slots. [`chain`] does the bonds within a column (atom j is the
//! next row), [`cross`] those to the next column. `r^2` is `rx rx + ry ry`
//! in this order, without fused multiply-add, in every path, so the
//! breaking tests see the same bits as the bond-list kernel and LAMMPS
//! (ties between mirror bonds stay exact ties).
//!
//! Two implementations:
//!
//! * with AVX-512 (when the build targets a CPU that has it), eight bonds at
//!   a time, the forces added to the atoms in the same pass, and `s = alpha
//!   (1 - y)` with `y = 1/len` from the hardware's 14-bit reciprocal square
//!   root refined by Newton steps `y <- y (3/2 - r^2 y^2 / 2)`: two for
//!   [`Precision::F64`](crate::integrate::Precision) (relative error of y
//!   ~1e-16, the rounding of a square root and a division), one for `Mixed`
//!   (~1e-8); no division, no square root, no scalar tail (masked lanes);
//! * elsewhere, four at a time with `wide` into a buffer, then added:
//!   `alpha (len - 1) / len` with the IEEE square root and division, or their
//!   f32 versions for `Mixed`.

use crate::breaking::Candidate;
#[cfg(not(avx512))]
use wide::{f32x4, f64x4};

/// The breaking check done inside the force pass (rule `all`): bonds of
/// this block longer than sqrt(lim2) exert no force and are reported.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fuse {
    pub lim2: f64,
    pub dir: usize,
    pub first_atom: usize,
}

/// One block of bonds: positions of the owners `ui` and of the partners
/// `uj` (row k of both for bond k), and the bonds' alive mask.
#[derive(Clone, Copy)]
pub(super) struct Block<'a, T> {
    pub alpha: f64,
    pub e: [f64; 2],
    pub ui: [&'a [T]; 2],
    pub uj: [&'a [T]; 2],
    pub alive: &'a [u8],
    pub fuse: Option<Fuse>,
}

/// A force accumulator (x and y).
pub(super) type Forces<'a, T> = [&'a mut [T]; 2];

/// Bonds within a column (`uj` is `ui` one row on): adds `b[k]` to `f[k]`
/// and `-b[k]` to `f[k + 1]`. `scratch` holds `n` values (portable path).
pub(super) fn chain<const MIXED: bool>(b: Block<f64>, f: Forces<f64>, scratch: Forces<f64>, out: &mut Vec<Candidate>) {
    #[cfg(avx512)]
    {
        let _ = scratch;
        avx512::chain::<MIXED>(b, f, out);
    }
    #[cfg(not(avx512))]
    {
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
}

/// Bonds to the next column: adds `b[k]` to `fi[k]` (when given) and
/// `-b[k]` to `fj[k]`. `scratch` holds `n` values (portable path).
pub(super) fn cross<const MIXED: bool>(
    b: Block<f64>,
    fi: Option<Forces<f64>>,
    fj: Forces<f64>,
    scratch: Forces<f64>,
    out: &mut Vec<Candidate>,
) {
    #[cfg(avx512)]
    {
        let _ = scratch;
        avx512::cross::<MIXED>(b, fi, fj, out);
    }
    #[cfg(not(avx512))]
    {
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
}

/// Portable path: the forces of block `b` into `bf`.
#[cfg(not(avx512))]
fn forces_into<const MIXED: bool>(b: Block<f64>, bf: Forces<f64>, out: &mut Vec<Candidate>) {
    let [bx, by] = bf;
    let lim2 = b.fuse.map_or(f64::INFINITY, |f| f.lim2);
    let [uxi, uyi] = b.ui;
    let [uxj, uyj] = b.uj;
    if portable::<MIXED>(b.alpha, b.e, uxi, uyi, uxj, uyj, b.alive, bx, by, lim2) {
        if let Some(f) = b.fuse {
            breaks_in_block(f, b.e, uxi, uyi, uxj, uyj, b.alive, bx, by, out);
        }
    }
}

/// Portable path: four bonds at a time into `bx`, `by`, `s = alpha (len -
/// 1) / len`; returns whether an alive bond has `r^2 > lim2`. With `MIXED`, `s = alpha (r^2 - 1) / (len
/// (len + 1))` with r^2 - 1 in f64 and the denominator (which needs no more
/// than its relative precision) in f32: the costly square root and division
/// run at single precision.
#[cfg(not(avx512))]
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

/// The rare case of a block with bonds over threshold (rule `all`, checked
/// in the force pass): they break before this step's forces, so they exert
/// none, and they are reported.
#[cfg(not(avx512))]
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

/// AVX-512 path: eight bonds per iteration, forces added in the same pass.
#[cfg(avx512)]
mod avx512 {
    use super::{Block, Candidate, Forces};
    use std::arch::x86_64::*;

    /// Lanes `k..k + 8` that are below `n`.
    #[inline(always)]
    fn lanes(n: usize, k: usize) -> __mmask8 {
        match n.saturating_sub(k) {
            r if r >= 8 => 0xff,
            r => ((1u32 << r) - 1) as u8,
        }
    }

    /// The forces of bonds `k..k + 8` of `b` (lanes `m`): (bx, by), zero on
    /// dead and masked lanes and on bonds over threshold, which are reported.
    ///
    /// # Safety
    /// Lanes of `m` must be in bounds of all of `b`'s slices.
    #[inline(always)]
    unsafe fn bonds8<const MIXED: bool>(
        b: &Block<f64>,
        k: usize,
        m: __mmask8,
        out: &mut Vec<Candidate>,
    ) -> [__m512d; 2] {
        let load = |v: &[f64]| _mm512_maskz_loadu_pd(m, v.as_ptr().add(k));
        let rx = _mm512_add_pd(_mm512_set1_pd(b.e[0]), _mm512_sub_pd(load(b.uj[0]), load(b.ui[0])));
        let ry = _mm512_add_pd(_mm512_set1_pd(b.e[1]), _mm512_sub_pd(load(b.uj[1]), load(b.ui[1])));
        let r2 = _mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(ry, ry));
        let bytes = _mm_maskz_loadu_epi8(m as __mmask16, b.alive.as_ptr().add(k) as *const i8);
        let mut live = _mm_test_epi8_mask(bytes, bytes) as __mmask8 & m;
        if let Some(f) = b.fuse {
            let over = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(live, r2, _mm512_set1_pd(f.lim2));
            if over != 0 {
                report(f, k, over, r2, out);
                live &= !over;
            }
        }
        // Masked lanes have r^2 = |e|^2 = 1: no infinities.
        let h = _mm512_mul_pd(_mm512_set1_pd(0.5), r2);
        let newton = |y: __m512d| _mm512_mul_pd(y, _mm512_fnmadd_pd(h, _mm512_mul_pd(y, y), _mm512_set1_pd(1.5)));
        let mut y = newton(_mm512_rsqrt14_pd(r2));
        if !MIXED {
            y = newton(y);
        }
        let a = _mm512_set1_pd(b.alpha);
        let s = _mm512_maskz_fnmadd_pd(live, a, y, a);
        [_mm512_mul_pd(s, rx), _mm512_mul_pd(s, ry)]
    }

    /// The rare lanes over threshold (rule `all`, checked in the force pass):
    /// they break before this step's forces.
    #[cold]
    #[inline(never)]
    fn report(f: super::Fuse, k: usize, over: __mmask8, r2: __m512d, out: &mut Vec<Candidate>) {
        let mut v = [0.0f64; 8];
        // SAFETY: an unaligned store of 8 f64 into an array of 8.
        unsafe { _mm512_storeu_pd(v.as_mut_ptr(), r2) };
        for (l, r2) in v.into_iter().enumerate().filter(|&(l, _)| over & (1 << l) != 0) {
            out.push(Candidate {
                bond: (3 * (f.first_atom + k + l) + f.dir) as u32,
                r2,
            });
        }
    }

    /// `f[k..k + 8] += d` on lanes `m`.
    ///
    /// # Safety
    /// Lanes of `m` must be in bounds of `f`.
    #[inline(always)]
    unsafe fn add(f: &mut [f64], k: usize, m: __mmask8, d: __m512d) {
        let p = f.as_mut_ptr().add(k);
        _mm512_mask_storeu_pd(p, m, _mm512_add_pd(_mm512_maskz_loadu_pd(m, p), d));
    }

    /// `f[k..k + 8] -= d` on lanes `m`.
    ///
    /// # Safety
    /// Lanes of `m` must be in bounds of `f`.
    #[inline(always)]
    unsafe fn sub(f: &mut [f64], k: usize, m: __mmask8, d: __m512d) {
        let p = f.as_mut_ptr().add(k);
        _mm512_mask_storeu_pd(p, m, _mm512_sub_pd(_mm512_maskz_loadu_pd(m, p), d));
    }

    pub(super) fn chain<const MIXED: bool>(b: Block<f64>, f: Forces<f64>, out: &mut Vec<Candidate>) {
        let n = b.alive.len();
        assert!(b.ui.iter().chain(&b.uj).all(|u| u.len() >= n) && f.iter().all(|f| f.len() > n));
        let [fx, fy] = f;
        // SAFETY: AVX-512 F/BW/VL are enabled for the whole build (cfg);
        // bond lanes stay below n and atom lanes below n + 1, in bounds by the assert.
        unsafe {
            let (mut px, mut py) = (_mm512_setzero_pd(), _mm512_setzero_pd());
            // Atom k gets b[k] - b[k - 1]: the bonds shifted one lane up,
            // the previous iteration's last lane coming in.
            let up = |b: __m512d, prev: __m512d| {
                _mm512_castsi512_pd(_mm512_alignr_epi64::<7>(
                    _mm512_castpd_si512(b),
                    _mm512_castpd_si512(prev),
                ))
            };
            let mut k = 0;
            while k <= n {
                let [bx, by] = bonds8::<MIXED>(&b, k, lanes(n, k), out);
                let m = lanes(n + 1, k);
                add(fx, k, m, _mm512_sub_pd(bx, up(bx, px)));
                add(fy, k, m, _mm512_sub_pd(by, up(by, py)));
                (px, py) = (bx, by);
                k += 8;
            }
        }
    }

    pub(super) fn cross<const MIXED: bool>(
        b: Block<f64>,
        fi: Option<Forces<f64>>,
        fj: Forces<f64>,
        out: &mut Vec<Candidate>,
    ) {
        let n = b.alive.len();
        assert!(b.ui.iter().chain(&b.uj).all(|u| u.len() >= n) && fj.iter().all(|f| f.len() >= n));
        assert!(fi.as_ref().is_none_or(|fi| fi.iter().all(|f| f.len() >= n)));
        let [fjx, fjy] = fj;
        let mut fi = fi;
        // SAFETY: AVX-512 F/BW/VL are enabled for the whole build (cfg);
        // lanes stay below n, in bounds by the asserts.
        unsafe {
            let mut k = 0;
            while k < n {
                let m = lanes(n, k);
                let [bx, by] = bonds8::<MIXED>(&b, k, m, out);
                if let Some([fix, fiy]) = fi.as_mut() {
                    add(fix, k, m, bx);
                    add(fiy, k, m, by);
                }
                sub(fjx, k, m, bx);
                sub(fjy, k, m, by);
                k += 8;
            }
        }
    }
}
