//! The bond forces of [`bond_forces`](super::bond_forces) on an f32 state:
//! `r`, `r^2`, the force factor and the sums all in f32. With AVX-512,
//! sixteen bonds per instruction and `1/len` from the 14-bit reciprocal
//! square root and one Newton step (~28 bits, beyond f32's 24); elsewhere a
//! plain loop with the IEEE square root and division. The rest vectors and
//! the breaking length are rounded to f32 once.

use super::bond_forces::{Block, Forces};
use crate::breaking::Candidate;

/// Bonds within a column: adds `b[k]` to `f[k]` and `-b[k]` to `f[k + 1]`.
pub(super) fn chain(b: Block<f32>, f: Forces<f32>, scratch: Forces<f32>, out: &mut Vec<Candidate>) {
    let _ = scratch;
    #[cfg(avx512)]
    avx512::chain(b, f, out);
    #[cfg(not(avx512))]
    {
        let n = b.alive.len();
        let [fx, fy] = f;
        for k in 0..n {
            let (bx, by) = bond(&b, k, out);
            fx[k] += bx;
            fy[k] += by;
            fx[k + 1] -= bx;
            fy[k + 1] -= by;
        }
    }
}

/// Bonds to the next column: adds `b[k]` to `fi[k]` (when given) and
/// `-b[k]` to `fj[k]`.
pub(super) fn cross(
    b: Block<f32>,
    fi: Option<Forces<f32>>,
    fj: Forces<f32>,
    scratch: Forces<f32>,
    out: &mut Vec<Candidate>,
) {
    let _ = scratch;
    #[cfg(avx512)]
    avx512::cross(b, fi, fj, out);
    #[cfg(not(avx512))]
    {
        let n = b.alive.len();
        let [fjx, fjy] = fj;
        let mut fi = fi;
        for k in 0..n {
            let (bx, by) = bond(&b, k, out);
            if let Some([fix, fiy]) = fi.as_mut() {
                fix[k] += bx;
                fiy[k] += by;
            }
            fjx[k] -= bx;
            fjy[k] -= by;
        }
    }
}

/// Portable path: the force of bond `k` (zero if dead or, checked, over threshold).
#[cfg(not(avx512))]
#[inline(always)]
fn bond(b: &Block<f32>, k: usize, out: &mut Vec<Candidate>) -> (f32, f32) {
    let rx = b.e[0] as f32 + (b.uj[0][k] - b.ui[0][k]);
    let ry = b.e[1] as f32 + (b.uj[1][k] - b.ui[1][k]);
    let r2 = rx * rx + ry * ry;
    if b.alive[k] == 0 {
        return (0.0, 0.0);
    }
    if let Some(f) = b.fuse {
        if r2 > f.lim2 as f32 {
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

/// AVX-512 path: sixteen bonds per iteration, forces added in the same pass.
#[cfg(avx512)]
mod avx512 {
    use super::{Block, Candidate, Forces};
    use std::arch::x86_64::*;

    /// Lanes `k..k + 16` that are below `n`.
    #[inline(always)]
    fn lanes(n: usize, k: usize) -> __mmask16 {
        match n.saturating_sub(k) {
            r if r >= 16 => 0xffff,
            r => ((1u32 << r) - 1) as u16,
        }
    }

    /// The forces of bonds `k..k + 16` of `b` (lanes `m`), zero on dead and
    /// masked lanes and on bonds over threshold, which are reported.
    ///
    /// # Safety
    /// Lanes of `m` must be in bounds of all of `b`'s slices.
    #[inline(always)]
    unsafe fn bonds16(b: &Block<f32>, k: usize, m: __mmask16, out: &mut Vec<Candidate>) -> [__m512; 2] {
        let load = |v: &[f32]| _mm512_maskz_loadu_ps(m, v.as_ptr().add(k));
        let rx = _mm512_add_ps(
            _mm512_set1_ps(b.e[0] as f32),
            _mm512_sub_ps(load(b.uj[0]), load(b.ui[0])),
        );
        let ry = _mm512_add_ps(
            _mm512_set1_ps(b.e[1] as f32),
            _mm512_sub_ps(load(b.uj[1]), load(b.ui[1])),
        );
        let r2 = _mm512_add_ps(_mm512_mul_ps(rx, rx), _mm512_mul_ps(ry, ry));
        let bytes = _mm_maskz_loadu_epi8(m, b.alive.as_ptr().add(k) as *const i8);
        let mut live = _mm_test_epi8_mask(bytes, bytes) & m;
        if let Some(f) = b.fuse {
            let over = _mm512_mask_cmp_ps_mask::<_CMP_GT_OQ>(live, r2, _mm512_set1_ps(f.lim2 as f32));
            if over != 0 {
                report(f, k, over, r2, out);
                live &= !over;
            }
        }
        // Masked lanes have r^2 = |e|^2 = 1: no infinities.
        let h = _mm512_mul_ps(_mm512_set1_ps(0.5), r2);
        let y = _mm512_rsqrt14_ps(r2);
        let y = _mm512_mul_ps(y, _mm512_fnmadd_ps(h, _mm512_mul_ps(y, y), _mm512_set1_ps(1.5)));
        let a = _mm512_set1_ps(b.alpha as f32);
        let s = _mm512_maskz_fnmadd_ps(live, a, y, a);
        [_mm512_mul_ps(s, rx), _mm512_mul_ps(s, ry)]
    }

    /// The rare lanes over threshold: they break before this step's forces.
    #[cold]
    #[inline(never)]
    fn report(f: super::super::bond_forces::Fuse, k: usize, over: __mmask16, r2: __m512, out: &mut Vec<Candidate>) {
        let mut v = [0.0f32; 16];
        // SAFETY: an unaligned store of 16 f32 into an array of 16.
        unsafe { _mm512_storeu_ps(v.as_mut_ptr(), r2) };
        for (l, r2) in v.into_iter().enumerate().filter(|&(l, _)| over & (1 << l) != 0) {
            out.push(Candidate {
                bond: (3 * (f.first_atom + k + l) + f.dir) as u32,
                r2: r2 as f64,
            });
        }
    }

    /// `f[k..k + 16] += d` on lanes `m`.
    ///
    /// # Safety
    /// Lanes of `m` must be in bounds of `f`.
    #[inline(always)]
    unsafe fn add(f: &mut [f32], k: usize, m: __mmask16, d: __m512) {
        let p = f.as_mut_ptr().add(k);
        _mm512_mask_storeu_ps(p, m, _mm512_add_ps(_mm512_maskz_loadu_ps(m, p), d));
    }

    /// `f[k..k + 16] -= d` on lanes `m`.
    ///
    /// # Safety
    /// Lanes of `m` must be in bounds of `f`.
    #[inline(always)]
    unsafe fn sub(f: &mut [f32], k: usize, m: __mmask16, d: __m512) {
        let p = f.as_mut_ptr().add(k);
        _mm512_mask_storeu_ps(p, m, _mm512_sub_ps(_mm512_maskz_loadu_ps(m, p), d));
    }

    pub(super) fn chain(b: Block<f32>, f: Forces<f32>, out: &mut Vec<Candidate>) {
        let n = b.alive.len();
        assert!(b.ui.iter().chain(&b.uj).all(|u| u.len() >= n) && f.iter().all(|f| f.len() > n));
        let [fx, fy] = f;
        // SAFETY: AVX-512 F/BW/VL are enabled for the whole build (cfg);
        // bond lanes stay below n and atom lanes below n + 1, in bounds by the assert.
        unsafe {
            let (mut px, mut py) = (_mm512_setzero_ps(), _mm512_setzero_ps());
            // Atom k gets b[k] - b[k - 1]: the bonds shifted one lane up,
            // the previous iteration's last lane coming in.
            let up = |b: __m512, prev: __m512| {
                _mm512_castsi512_ps(_mm512_alignr_epi32::<15>(
                    _mm512_castps_si512(b),
                    _mm512_castps_si512(prev),
                ))
            };
            let mut k = 0;
            while k <= n {
                let [bx, by] = bonds16(&b, k, lanes(n, k), out);
                let m = lanes(n + 1, k);
                add(fx, k, m, _mm512_sub_ps(bx, up(bx, px)));
                add(fy, k, m, _mm512_sub_ps(by, up(by, py)));
                (px, py) = (bx, by);
                k += 16;
            }
        }
    }

    pub(super) fn cross(b: Block<f32>, fi: Option<Forces<f32>>, fj: Forces<f32>, out: &mut Vec<Candidate>) {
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
                let [bx, by] = bonds16(&b, k, m, out);
                if let Some([fix, fiy]) = fi.as_mut() {
                    add(fix, k, m, bx);
                    add(fiy, k, m, by);
                }
                sub(fjx, k, m, bx);
                sub(fjy, k, m, by);
                k += 16;
            }
        }
    }
}
