//! The 256-bit registers of the AVX2 path (x86-64-v3: AVX2 and FMA): the
//! [`Lanes`] of four f64 or eight f32, and the operations the kernels run on
//! them.
//!
//! AVX2 has no mask registers: a mask of bits becomes a vector of all-ones
//! lanes (three instructions) where a blend, a masked load or a masked store
//! (`vmaskmov`, which touches no memory outside its lanes) needs one. The
//! interior registers of a column never pay for it: their masks are the
//! constant "all lanes", and every masked operation tests for it first,
//! which the compiler folds. The alive lanes of a block of bonds, met at
//! every register, are kept as a vector ([`Lanes::Live`]): the bytes widened
//! and compared with zero, then used by `and`, with no bits in between.
//!
//! AVX2 has no 14-bit reciprocal square root and none in f64: `vrsqrtps`
//! gives 12 bits (relative error at most 1.5 2^-12, Intel's bound), for f64
//! through a conversion to f32 and back. So one Newton step more than on
//! AVX-512 where the precision needs it: three in f64 (error ~1e-16 after
//! 3.7e-4, 2e-7, 6e-14), two in `mixed` (6e-14), two in f32 (beyond its
//! 24 bits; one would leave 2e-7, two ulps).

use super::portable::lane_sum;
use super::registers::{register_operators, Avx2, Isa, Lanes};
use crate::integrate::kicked;
use std::arch::x86_64::*;

// SAFETY: its registers' methods are AVX2 and FMA instructions.
unsafe impl Isa for Avx2 {
    /// Rows 0-3 (mod 8) and rows 4-7.
    type Acc = [__m256d; 2];
    type Wide = f64;
    #[inline(always)]
    unsafe fn acc_zero() -> [__m256d; 2] {
        // SAFETY: AVX is enabled here: the `Isa` contract, which the caller keeps.
        unsafe { [_mm256_setzero_pd(); 2] }
    }
    #[inline(always)]
    unsafe fn acc_sum(a: [__m256d; 2]) -> f64 {
        let mut l = [0.0f64; 8];
        // SAFETY: AVX is enabled here (the `Isa` contract); `l` holds eight f64.
        unsafe {
            _mm256_storeu_pd(l.as_mut_ptr(), a[0]);
            _mm256_storeu_pd(l.as_mut_ptr().add(4), a[1]);
        }
        lane_sum(&l)
    }
}

/// Four f64 lanes.
#[derive(Clone, Copy)]
pub(in crate::integrate::lattice_kernel) struct F64x4(__m256d);

/// Eight f32 lanes.
#[derive(Clone, Copy)]
pub(in crate::integrate::lattice_kernel) struct F32x8(__m256);

register_operators!(F64x4, _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
register_operators!(F32x8, _mm256_add_ps, _mm256_sub_ps, _mm256_mul_ps);

/// The four lanes of the bits of `m` as all-ones 64-bit lanes.
///
/// # Safety
/// AVX2.
#[inline(always)]
unsafe fn mask64(m: u32) -> __m256i {
    // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
    unsafe {
        let bits = _mm256_setr_epi64x(1, 2, 4, 8);
        _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_set1_epi64x(m as i64), bits), bits)
    }
}

/// The eight lanes of the bits of `m` as all-ones 32-bit lanes.
///
/// # Safety
/// AVX2.
#[inline(always)]
unsafe fn mask32(m: u32) -> __m256i {
    // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
    unsafe {
        let bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
        _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(m as i32), bits), bits)
    }
}

/// The bytes `p[0..n]` of the lanes of `m` (zero elsewhere) as one little-endian
/// word: one unaligned read when `m` holds every lane, byte by byte in an
/// end register (no byte outside `m` is read).
///
/// # Safety
/// The bytes of the lanes of `m` are in bounds.
#[inline(always)]
unsafe fn bytes_of(m: u32, all: u32, n: usize, p: *const u8) -> u64 {
    // SAFETY: the bytes read are those of the lanes of `m`, in bounds by this function's `# Safety`.
    unsafe {
        if m == all {
            let mut w = [0u8; 8];
            std::ptr::copy_nonoverlapping(p, w.as_mut_ptr(), n);
            u64::from_le_bytes(w)
        } else {
            (0..n)
                .filter(|l| m & (1 << l) != 0)
                .fold(0, |w, l| w | (*p.add(l) as u64) << (8 * l))
        }
    }
}

// SAFETY: every method is an AVX2 or FMA instruction, or a fixed few, on its arguments.
unsafe impl Lanes<Avx2> for f64 {
    type V = F64x4;
    type Live = F64x4;
    const N: usize = 4;
    const ALL: u32 = 0xf;
    #[inline(always)]
    fn newton_steps(mixed: bool) -> usize {
        if mixed {
            2
        } else {
            3
        }
    }
    #[inline(always)]
    unsafe fn splat(x: f64) -> F64x4 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F64x4(_mm256_set1_pd(x)) }
    }
    #[inline(always)]
    unsafe fn loadu(m: u32, p: *const f64) -> F64x4 {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == 0xf {
                F64x4(_mm256_loadu_pd(p))
            } else {
                <f64 as Lanes<Avx2>>::loadu_masked(m, p)
            }
        }
    }
    #[inline(always)]
    unsafe fn storeu(m: u32, p: *mut f64, v: F64x4) {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == 0xf {
                _mm256_storeu_pd(p, v.0)
            } else {
                <f64 as Lanes<Avx2>>::storeu_masked(m, p, v)
            }
        }
    }
    #[inline(always)]
    unsafe fn loadu_masked(m: u32, p: *const f64) -> F64x4 {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds (`vmaskmovpd` reads no others): the `Lanes` contract.
        unsafe { F64x4(_mm256_maskload_pd(p, mask64(m))) }
    }
    #[inline(always)]
    unsafe fn storeu_masked(m: u32, p: *mut f64, v: F64x4) {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds (`vmaskmovpd` writes no others): the `Lanes` contract.
        unsafe { _mm256_maskstore_pd(p, mask64(m), v.0) }
    }
    #[inline(always)]
    unsafe fn fnmadd(a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F64x4(_mm256_fnmadd_pd(a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn madd(a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
        a * b + c
    }
    #[inline(always)]
    unsafe fn kicked(v: F64x4, f: F64x4, g: F64x4, kick: F64x4) -> F64x4 {
        kicked(v, f, g, kick)
    }
    #[inline(always)]
    unsafe fn kick(v: F64x4, f: F64x4, kick: F64x4) -> F64x4 {
        v + kick * f
    }
    #[inline(always)]
    unsafe fn maskz_fnmadd(live: F64x4, a: F64x4, b: F64x4, c: F64x4) -> F64x4 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F64x4(_mm256_and_pd(live.0, _mm256_fnmadd_pd(a.0, b.0, c.0))) }
    }
    #[inline(always)]
    unsafe fn rsqrt_estimate(v: F64x4) -> F64x4 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F64x4(_mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(v.0)))) }
    }
    #[inline(always)]
    unsafe fn shift_in(v: F64x4, prev: F64x4) -> F64x4 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            // [p2, p3, v0, v1], then each 128-bit half shifted by one lane: [p3, v0, v1, v2].
            let t = _mm256_permute2f128_pd::<0x21>(prev.0, v.0);
            F64x4(_mm256_castsi256_pd(_mm256_alignr_epi8::<8>(
                _mm256_castpd_si256(v.0),
                _mm256_castpd_si256(t),
            )))
        }
    }
    #[inline(always)]
    unsafe fn cmp_gt(live: F64x4, a: F64x4, b: F64x4) -> u32 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            let over = _mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0);
            if _mm256_testz_pd(live.0, over) != 0 {
                0
            } else {
                _mm256_movemask_pd(_mm256_and_pd(live.0, over)) as u32
            }
        }
    }
    #[inline(always)]
    unsafe fn without(live: F64x4, gone: u32) -> F64x4 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F64x4(_mm256_andnot_pd(_mm256_castsi256_pd(mask64(gone)), live.0)) }
    }
    #[inline(always)]
    unsafe fn nonzero_bytes(m: u32, p: *const u8) -> F64x4 {
        // SAFETY: AVX2 is enabled here, and the bytes of lanes `m` are in bounds: the `Lanes` contract.
        unsafe {
            let w = bytes_of(m, 0xf, 4, p);
            let x = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(w as i32));
            F64x4(_mm256_castsi256_pd(_mm256_cmpgt_epi64(x, _mm256_setzero_si256())))
        }
    }
    #[inline(always)]
    unsafe fn add_wide(acc: [__m256d; 2], v: F64x4, k: usize) -> [__m256d; 2] {
        // SAFETY: AVX is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            // Rows k..k + 4 are rows 0-3 or 4-7 mod 8.
            if k.is_multiple_of(8) {
                [_mm256_add_pd(acc[0], v.0), acc[1]]
            } else {
                [acc[0], _mm256_add_pd(acc[1], v.0)]
            }
        }
    }
    #[inline(always)]
    unsafe fn wide_half(v: F64x4, _: usize) -> F64x4 {
        v
    }
    #[inline(always)]
    unsafe fn lane(v: F64x4, j: usize) -> f64 {
        let mut a = [0.0f64; 4];
        // SAFETY: AVX is enabled here (the `Lanes` contract); `a` holds four f64.
        unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v.0) };
        a[j]
    }
    #[inline(always)]
    unsafe fn mask_add(m: u32, a: F64x4, b: F64x4) -> F64x4 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            match m {
                0xf => a + b,
                0 => a,
                _ => F64x4(_mm256_blendv_pd(a.0, (a + b).0, _mm256_castsi256_pd(mask64(m)))),
            }
        }
    }
    #[inline(always)]
    unsafe fn mask_sub(m: u32, a: F64x4, b: F64x4) -> F64x4 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            match m {
                0xf => a - b,
                0 => a,
                _ => F64x4(_mm256_blendv_pd(a.0, (a - b).0, _mm256_castsi256_pd(mask64(m)))),
            }
        }
    }
    #[inline(always)]
    unsafe fn maskz_mov(m: u32, v: F64x4) -> F64x4 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            match m {
                0xf => v,
                0 => F64x4(_mm256_setzero_pd()),
                _ => F64x4(_mm256_and_pd(_mm256_castsi256_pd(mask64(m)), v.0)),
            }
        }
    }
}

// SAFETY: every method is an AVX2 or FMA instruction, or a fixed few, on its arguments.
unsafe impl Lanes<Avx2> for f32 {
    type V = F32x8;
    type Live = F32x8;
    const N: usize = 8;
    const ALL: u32 = 0xff;
    #[inline(always)]
    fn newton_steps(_: bool) -> usize {
        2
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> F32x8 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_set1_ps(x)) }
    }
    #[inline(always)]
    unsafe fn loadu(m: u32, p: *const f32) -> F32x8 {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == 0xff {
                F32x8(_mm256_loadu_ps(p))
            } else {
                <f32 as Lanes<Avx2>>::loadu_masked(m, p)
            }
        }
    }
    #[inline(always)]
    unsafe fn storeu(m: u32, p: *mut f32, v: F32x8) {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == 0xff {
                _mm256_storeu_ps(p, v.0)
            } else {
                <f32 as Lanes<Avx2>>::storeu_masked(m, p, v)
            }
        }
    }
    #[inline(always)]
    unsafe fn loadu_masked(m: u32, p: *const f32) -> F32x8 {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds (`vmaskmovps` reads no others): the `Lanes` contract.
        unsafe { F32x8(_mm256_maskload_ps(p, mask32(m))) }
    }
    #[inline(always)]
    unsafe fn storeu_masked(m: u32, p: *mut f32, v: F32x8) {
        // SAFETY: AVX2 is enabled here, and lanes `m` of the pointer are in bounds (`vmaskmovps` writes no others): the `Lanes` contract.
        unsafe { _mm256_maskstore_ps(p, mask32(m), v.0) }
    }
    #[inline(always)]
    unsafe fn fnmadd(a: F32x8, b: F32x8, c: F32x8) -> F32x8 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_fnmadd_ps(a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn madd(a: F32x8, b: F32x8, c: F32x8) -> F32x8 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_fmadd_ps(a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn kicked(v: F32x8, f: F32x8, g: F32x8, kick: F32x8) -> F32x8 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_fmadd_ps(kick.0, _mm256_fnmadd_ps(g.0, v.0, f.0), v.0)) }
    }
    #[inline(always)]
    unsafe fn kick(v: F32x8, f: F32x8, kick: F32x8) -> F32x8 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_fmadd_ps(kick.0, f.0, v.0)) }
    }
    #[inline(always)]
    unsafe fn maskz_fnmadd(live: F32x8, a: F32x8, b: F32x8, c: F32x8) -> F32x8 {
        // SAFETY: AVX2 and FMA are enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_and_ps(live.0, _mm256_fnmadd_ps(a.0, b.0, c.0))) }
    }
    #[inline(always)]
    unsafe fn rsqrt_estimate(v: F32x8) -> F32x8 {
        // SAFETY: AVX is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_rsqrt_ps(v.0)) }
    }
    #[inline(always)]
    unsafe fn shift_in(v: F32x8, prev: F32x8) -> F32x8 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            // [p4..p7, v0..v3], then each 128-bit half shifted by one lane: [p7, v0, .., v6].
            let t = _mm256_permute2f128_ps::<0x21>(prev.0, v.0);
            F32x8(_mm256_castsi256_ps(_mm256_alignr_epi8::<12>(
                _mm256_castps_si256(v.0),
                _mm256_castps_si256(t),
            )))
        }
    }
    #[inline(always)]
    unsafe fn cmp_gt(live: F32x8, a: F32x8, b: F32x8) -> u32 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            let over = _mm256_cmp_ps::<_CMP_GT_OQ>(a.0, b.0);
            if _mm256_testz_ps(live.0, over) != 0 {
                0
            } else {
                _mm256_movemask_ps(_mm256_and_ps(live.0, over)) as u32
            }
        }
    }
    #[inline(always)]
    unsafe fn without(live: F32x8, gone: u32) -> F32x8 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe { F32x8(_mm256_andnot_ps(_mm256_castsi256_ps(mask32(gone)), live.0)) }
    }
    #[inline(always)]
    unsafe fn nonzero_bytes(m: u32, p: *const u8) -> F32x8 {
        // SAFETY: AVX2 is enabled here, and the bytes of lanes `m` are in bounds: the `Lanes` contract.
        unsafe {
            let w = bytes_of(m, 0xff, 8, p);
            let x = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(w as i64));
            F32x8(_mm256_castsi256_ps(_mm256_cmpgt_epi32(x, _mm256_setzero_si256())))
        }
    }
    #[inline(always)]
    unsafe fn add_wide(acc: [__m256d; 2], v: F32x8, _: usize) -> [__m256d; 2] {
        // SAFETY: AVX is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            // Rows k..k + 8 (k a multiple of 8): 0-3 and 4-7 mod 8.
            [
                _mm256_add_pd(acc[0], <f32 as Lanes<Avx2>>::wide_half(v, 0).0),
                _mm256_add_pd(acc[1], <f32 as Lanes<Avx2>>::wide_half(v, 1).0),
            ]
        }
    }
    #[inline(always)]
    unsafe fn wide_half(v: F32x8, h: usize) -> F64x4 {
        // SAFETY: AVX is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            F64x4(if h == 0 {
                _mm256_cvtps_pd(_mm256_castps256_ps128(v.0))
            } else {
                _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(v.0))
            })
        }
    }
    #[inline(always)]
    unsafe fn lane(v: F32x8, j: usize) -> f64 {
        let mut a = [0.0f32; 8];
        // SAFETY: AVX is enabled here (the `Lanes` contract); `a` holds eight f32.
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), v.0) };
        a[j] as f64
    }
    #[inline(always)]
    unsafe fn mask_add(m: u32, a: F32x8, b: F32x8) -> F32x8 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            match m {
                0xff => a + b,
                0 => a,
                _ => F32x8(_mm256_blendv_ps(a.0, (a + b).0, _mm256_castsi256_ps(mask32(m)))),
            }
        }
    }
    #[inline(always)]
    unsafe fn mask_sub(m: u32, a: F32x8, b: F32x8) -> F32x8 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            match m {
                0xff => a - b,
                0 => a,
                _ => F32x8(_mm256_blendv_ps(a.0, (a - b).0, _mm256_castsi256_ps(mask32(m)))),
            }
        }
    }
    #[inline(always)]
    unsafe fn maskz_mov(m: u32, v: F32x8) -> F32x8 {
        // SAFETY: AVX2 is enabled here: the `Lanes` contract, which the caller keeps; registers only.
        unsafe {
            match m {
                0xff => v,
                0 => F32x8(_mm256_setzero_ps()),
                _ => F32x8(_mm256_and_ps(_mm256_castsi256_ps(mask32(m)), v.0)),
            }
        }
    }
}
