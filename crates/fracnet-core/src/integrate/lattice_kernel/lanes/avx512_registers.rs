//! The 512-bit registers of the AVX-512 path: the [`Lanes`] of eight f64 or
//! sixteen f32, and the operations the kernels run on them, each one
//! instruction (or a fixed few) of AVX-512 F/BW/VL. Masks live in mask
//! registers, so the alive lanes are bits like every other mask.

use super::portable::lane_sum;
use super::registers::{register_operators, Avx512, Isa, Lanes};
use crate::integrate::kicked;
use std::arch::x86_64::*;

// SAFETY: its registers' methods are AVX-512 F/BW/VL instructions.
unsafe impl Isa for Avx512 {
    type Acc = __m512d;
    type Wide = f64;
    #[inline(always)]
    unsafe fn acc_zero() -> __m512d {
        // SAFETY: AVX-512 F is enabled here: the `Isa` contract, which the caller keeps.
        unsafe { _mm512_setzero_pd() }
    }
    #[inline(always)]
    unsafe fn acc_sum(a: __m512d) -> f64 {
        let mut l = [0.0f64; 8];
        // SAFETY: AVX-512 F is enabled here (the `Isa` contract); `l` holds eight f64.
        unsafe { _mm512_storeu_pd(l.as_mut_ptr(), a) };
        lane_sum(&l)
    }
}

/// Eight f64 lanes.
#[derive(Clone, Copy)]
pub(in crate::integrate::lattice_kernel) struct F64x8(__m512d);

impl F64x8 {
    /// Lane `j`, moved to lane 0 in the register ([`Lanes::lane`]).
    ///
    /// # Safety
    /// AVX-512 F.
    #[inline(always)]
    pub(in crate::integrate::lattice_kernel) unsafe fn lane(self, j: usize) -> f64 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_cvtsd_f64(_mm512_permutexvar_pd(_mm512_set1_epi64(j as i64), self.0)) }
    }
}

/// Sixteen f32 lanes.
#[derive(Clone, Copy)]
pub(in crate::integrate::lattice_kernel) struct F32x16(__m512);

register_operators!(F64x8, _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd);
register_operators!(F32x16, _mm512_add_ps, _mm512_sub_ps, _mm512_mul_ps);

// SAFETY: every method is an AVX-512 F/BW/VL instruction (or a fixed few) on its arguments.
unsafe impl Lanes<Avx512> for f64 {
    type V = F64x8;
    type Live = u32;
    const N: usize = 8;
    const ALL: u32 = 0xff;
    #[inline(always)]
    fn newton_steps(mixed: bool) -> usize {
        if mixed {
            1
        } else {
            2
        }
    }
    #[inline(always)]
    unsafe fn splat(x: f64) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_set1_pd(x)) }
    }
    #[inline(always)]
    unsafe fn loadu(m: u32, p: *const f64) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == <Self as Lanes<Avx512>>::ALL {
                F64x8(_mm512_loadu_pd(p))
            } else {
                <Self as Lanes<Avx512>>::loadu_masked(m, p)
            }
        }
    }
    #[inline(always)]
    unsafe fn storeu(m: u32, p: *mut f64, v: F64x8) {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == <Self as Lanes<Avx512>>::ALL {
                _mm512_storeu_pd(p, v.0)
            } else {
                <Self as Lanes<Avx512>>::storeu_masked(m, p, v)
            }
        }
    }
    #[inline(always)]
    unsafe fn loadu_masked(m: u32, p: *const f64) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe { F64x8(_mm512_maskz_loadu_pd(m as __mmask8, p)) }
    }
    #[inline(always)]
    unsafe fn storeu_masked(m: u32, p: *mut f64, v: F64x8) {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe { _mm512_mask_storeu_pd(p, m as __mmask8, v.0) }
    }
    #[inline(always)]
    unsafe fn fnmadd(a: F64x8, b: F64x8, c: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_fnmadd_pd(a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn madd(a: F64x8, b: F64x8, c: F64x8) -> F64x8 {
        a * b + c
    }
    #[inline(always)]
    unsafe fn kicked(v: F64x8, f: F64x8, g: F64x8, kick: F64x8) -> F64x8 {
        kicked(v, f, g, kick)
    }
    #[inline(always)]
    unsafe fn kick(v: F64x8, f: F64x8, kick: F64x8) -> F64x8 {
        v + kick * f
    }
    #[inline(always)]
    unsafe fn maskz_fnmadd(live: u32, a: F64x8, b: F64x8, c: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_maskz_fnmadd_pd(live as __mmask8, a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn rsqrt_estimate(v: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_rsqrt14_pd(v.0)) }
    }
    #[inline(always)]
    unsafe fn shift_in(v: F64x8, prev: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe {
            F64x8(_mm512_castsi512_pd(_mm512_alignr_epi64::<7>(
                _mm512_castpd_si512(v.0),
                _mm512_castpd_si512(prev.0),
            )))
        }
    }
    #[inline(always)]
    unsafe fn cmp_gt(live: u32, a: F64x8, b: F64x8) -> u32 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(live as __mmask8, a.0, b.0) as u32 }
    }
    #[inline(always)]
    unsafe fn nonzero_bytes(m: u32, p: *const u8) -> u32 {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            let bytes = _mm_maskz_loadu_epi8(m as __mmask16, p as *const i8);
            _mm_mask_test_epi8_mask(m as __mmask16, bytes, bytes) as u32
        }
    }
    #[inline(always)]
    unsafe fn without(live: u32, gone: u32) -> u32 {
        live & !gone
    }
    #[inline(always)]
    unsafe fn add_wide(acc: __m512d, v: F64x8, _: usize) -> __m512d {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_add_pd(acc, v.0) }
    }
    #[inline(always)]
    unsafe fn wide_half(v: F64x8, _: usize) -> F64x8 {
        v
    }
    #[inline(always)]
    unsafe fn lane(v: F64x8, j: usize) -> f64 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { v.lane(j) }
    }
    #[inline(always)]
    unsafe fn mask_add(m: u32, a: F64x8, b: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_mask_add_pd(a.0, m as __mmask8, a.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn mask_sub(m: u32, a: F64x8, b: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_mask_sub_pd(a.0, m as __mmask8, a.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn maskz_mov(m: u32, v: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_maskz_mov_pd(m as __mmask8, v.0)) }
    }
}

// SAFETY: every method is an AVX-512 F/BW/VL instruction (or a fixed few) on its arguments.
unsafe impl Lanes<Avx512> for f32 {
    type V = F32x16;
    type Live = u32;
    const N: usize = 16;
    const ALL: u32 = 0xffff;
    #[inline(always)]
    fn newton_steps(_: bool) -> usize {
        1
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_set1_ps(x)) }
    }
    #[inline(always)]
    unsafe fn loadu(m: u32, p: *const f32) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == <Self as Lanes<Avx512>>::ALL {
                F32x16(_mm512_loadu_ps(p))
            } else {
                <Self as Lanes<Avx512>>::loadu_masked(m, p)
            }
        }
    }
    #[inline(always)]
    unsafe fn storeu(m: u32, p: *mut f32, v: F32x16) {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == <Self as Lanes<Avx512>>::ALL {
                _mm512_storeu_ps(p, v.0)
            } else {
                <Self as Lanes<Avx512>>::storeu_masked(m, p, v)
            }
        }
    }
    #[inline(always)]
    unsafe fn loadu_masked(m: u32, p: *const f32) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe { F32x16(_mm512_maskz_loadu_ps(m as __mmask16, p)) }
    }
    #[inline(always)]
    unsafe fn storeu_masked(m: u32, p: *mut f32, v: F32x16) {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe { _mm512_mask_storeu_ps(p, m as __mmask16, v.0) }
    }
    #[inline(always)]
    unsafe fn fnmadd(a: F32x16, b: F32x16, c: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_fnmadd_ps(a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn madd(a: F32x16, b: F32x16, c: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_fmadd_ps(a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn kicked(v: F32x16, f: F32x16, g: F32x16, kick: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { <Self as Lanes<Avx512>>::madd(kick, <Self as Lanes<Avx512>>::fnmadd(g, v, f), v) }
    }
    #[inline(always)]
    unsafe fn kick(v: F32x16, f: F32x16, kick: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { <Self as Lanes<Avx512>>::madd(kick, f, v) }
    }
    #[inline(always)]
    unsafe fn maskz_fnmadd(live: u32, a: F32x16, b: F32x16, c: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_maskz_fnmadd_ps(live as __mmask16, a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn rsqrt_estimate(v: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_rsqrt14_ps(v.0)) }
    }
    #[inline(always)]
    unsafe fn shift_in(v: F32x16, prev: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe {
            F32x16(_mm512_castsi512_ps(_mm512_alignr_epi32::<15>(
                _mm512_castps_si512(v.0),
                _mm512_castps_si512(prev.0),
            )))
        }
    }
    #[inline(always)]
    unsafe fn cmp_gt(live: u32, a: F32x16, b: F32x16) -> u32 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_mask_cmp_ps_mask::<_CMP_GT_OQ>(live as __mmask16, a.0, b.0) as u32 }
    }
    #[inline(always)]
    unsafe fn nonzero_bytes(m: u32, p: *const u8) -> u32 {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            let bytes = _mm_maskz_loadu_epi8(m as __mmask16, p as *const i8);
            _mm_mask_test_epi8_mask(m as __mmask16, bytes, bytes) as u32
        }
    }
    #[inline(always)]
    unsafe fn without(live: u32, gone: u32) -> u32 {
        live & !gone
    }
    #[inline(always)]
    unsafe fn add_wide(acc: __m512d, v: F32x16, _: usize) -> __m512d {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe {
            // Lanes 0..8 then 8..16: row k lands on lane k mod 8 in the order of the rows.
            _mm512_add_pd(
                _mm512_add_pd(acc, <Self as Lanes<Avx512>>::wide_half(v, 0).0),
                <Self as Lanes<Avx512>>::wide_half(v, 1).0,
            )
        }
    }
    #[inline(always)]
    unsafe fn wide_half(v: F32x16, h: usize) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe {
            F64x8(if h == 0 {
                _mm512_cvtps_pd(_mm512_castps512_ps256(v.0))
            } else {
                _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd::<1>(_mm512_castps_pd(v.0))))
            })
        }
    }
    #[inline(always)]
    unsafe fn lane(v: F32x16, j: usize) -> f64 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_cvtss_f32(_mm512_permutexvar_ps(_mm512_set1_epi32(j as i32), v.0)) as f64 }
    }
    #[inline(always)]
    unsafe fn mask_add(m: u32, a: F32x16, b: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_mask_add_ps(a.0, m as __mmask16, a.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn mask_sub(m: u32, a: F32x16, b: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_mask_sub_ps(a.0, m as __mmask16, a.0, b.0)) }
    }
    #[inline(always)]
    unsafe fn maskz_mov(m: u32, v: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_maskz_mov_ps(m as __mmask16, v.0)) }
    }
}
