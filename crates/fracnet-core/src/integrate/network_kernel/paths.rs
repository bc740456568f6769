//! What the vector paths do differently in the network kernel: fetch the
//! neighbours' positions of a row ([`Path::gather`]: one gather instruction
//! per register on AVX-512 and AVX2) and the reciprocal bond lengths
//! ([`Path::inv_len`]: the hardware's estimate, 14 bits on AVX-512, 12 on
//! AVX2, refined by Newton steps `y <- y (3/2 - r^2 y^2 / 2)`, each doubling
//! the correct bits: AVX-512 two for f64 (~1e-16), one for `mixed` and f32;
//! AVX2 three, two and two). The portable path loads one lane at a time and
//! takes IEEE square roots and divisions ([`Path::EXACT`]): the reference
//! kernel's own operations, hence its bits in f64.

use super::{Real, BLOCK};

/// A vector path of the network kernel.
///
/// # Safety
/// Its methods run the path's instructions: call them only from code
/// compiled with its target features on a CPU that has them.
pub(super) unsafe trait Path {
    /// Whether the force factor is the IEEE `alpha (len - r0) / len`
    /// ([`Path::inv_len`] unused).
    const EXACT: bool;
    /// `base[idx[l]]` for each lane.
    ///
    /// # Safety
    /// Every index below `base.len()` and below 2^31; the path's features on.
    unsafe fn gather<T: Real>(idx: &[u32; BLOCK], base: &[T]) -> [T; BLOCK];
    /// `1 / sqrt(r2)` per lane, to f64 precision, or to f32's where `mixed`.
    ///
    /// # Safety
    /// The path's features on.
    unsafe fn inv_len<T: Real>(r2: &[T; BLOCK], mixed: bool) -> [T; BLOCK];
}

/// One lane at a time, IEEE arithmetic.
pub(super) struct Plain;

// SAFETY: plain Rust, no instruction beyond the build's target.
unsafe impl Path for Plain {
    const EXACT: bool = true;
    #[inline(always)]
    unsafe fn gather<T: Real>(idx: &[u32; BLOCK], base: &[T]) -> [T; BLOCK] {
        // SAFETY: the caller keeps every index below `base.len()`.
        std::array::from_fn(|l| unsafe { *base.get_unchecked(idx[l] as usize) })
    }
    #[inline(always)]
    unsafe fn inv_len<T: Real>(r2: &[T; BLOCK], _mixed: bool) -> [T; BLOCK] {
        std::array::from_fn(|l| T::ONE / r2[l].sqrt())
    }
}

/// AVX-512 F (gathers, `vrsqrt14`).
#[cfg(target_arch = "x86_64")]
pub(super) struct Avx512;

/// AVX2 and FMA (gathers, `vrsqrtps`).
#[cfg(target_arch = "x86_64")]
pub(super) struct Avx2;

#[cfg(target_arch = "x86_64")]
// SAFETY: every method is `unsafe`, its callers compiled with AVX-512 F/BW/VL/DQ and FMA.
unsafe impl Path for Avx512 {
    const EXACT: bool = false;
    #[inline(always)]
    unsafe fn gather<T: Real>(idx: &[u32; BLOCK], base: &[T]) -> [T; BLOCK] {
        // SAFETY: the caller's contract (indices in bounds, features on).
        unsafe { T::gather_avx512(idx, base) }
    }
    #[inline(always)]
    unsafe fn inv_len<T: Real>(r2: &[T; BLOCK], mixed: bool) -> [T; BLOCK] {
        // SAFETY: the caller's contract.
        unsafe { T::inv_len_avx512(r2, mixed) }
    }
}

#[cfg(target_arch = "x86_64")]
// SAFETY: every method is `unsafe`, its callers compiled with AVX2 and FMA.
unsafe impl Path for Avx2 {
    const EXACT: bool = false;
    #[inline(always)]
    unsafe fn gather<T: Real>(idx: &[u32; BLOCK], base: &[T]) -> [T; BLOCK] {
        // SAFETY: the caller's contract.
        unsafe { T::gather_avx2(idx, base) }
    }
    #[inline(always)]
    unsafe fn inv_len<T: Real>(r2: &[T; BLOCK], mixed: bool) -> [T; BLOCK] {
        // SAFETY: the caller's contract.
        unsafe { T::inv_len_avx2(r2, mixed) }
    }
}

/// The gathers and reciprocal square roots of one float type, per instruction set.
#[cfg(target_arch = "x86_64")]
pub(super) mod x86 {
    use super::BLOCK;
    use std::arch::x86_64::*;

    /// `y (3/2 - (r2/2) y^2)`, `steps` times, on registers of `$t`.
    macro_rules! newton {
        ($y:ident, $r2:ident, $steps:expr, $set1:ident, $mul:ident, $fnmadd:ident) => {{
            let (h, three_halves) = ($mul($set1(0.5), $r2), $set1(1.5));
            for _ in 0..$steps {
                $y = $mul($y, $fnmadd(h, $mul($y, $y), three_halves));
            }
            $y
        }};
    }

    /// f64 on AVX-512.
    ///
    /// # Safety
    /// AVX-512 F on; every index below `base.len()` and 2^31.
    #[inline(always)]
    pub unsafe fn gather_f64_avx512(idx: &[u32; BLOCK], base: &[f64]) -> [f64; BLOCK] {
        let mut out = [0.0; BLOCK];
        for c in 0..BLOCK / 8 {
            // SAFETY: the reads are `idx[8c..8c + 8]` and `base` at those
            // indices (the caller's bound), the store `out[8c..8c + 8]`.
            unsafe {
                let i = _mm256_loadu_si256(idx.as_ptr().add(8 * c).cast());
                let v = _mm512_i32gather_pd::<8>(i, base.as_ptr());
                _mm512_storeu_pd(out.as_mut_ptr().add(8 * c), v);
            }
        }
        out
    }

    /// f32 on AVX-512.
    ///
    /// # Safety
    /// As [`gather_f64_avx512`].
    #[inline(always)]
    pub unsafe fn gather_f32_avx512(idx: &[u32; BLOCK], base: &[f32]) -> [f32; BLOCK] {
        let mut out = [0.0; BLOCK];
        for c in 0..BLOCK / 16 {
            // SAFETY: as in `gather_f64_avx512`, sixteen lanes.
            unsafe {
                let i = _mm512_loadu_si512(idx.as_ptr().add(16 * c).cast());
                let v = _mm512_i32gather_ps::<4>(i, base.as_ptr());
                _mm512_storeu_ps(out.as_mut_ptr().add(16 * c), v);
            }
        }
        out
    }

    /// f64 on AVX2.
    ///
    /// # Safety
    /// AVX2 on; every index below `base.len()` and 2^31.
    #[inline(always)]
    pub unsafe fn gather_f64_avx2(idx: &[u32; BLOCK], base: &[f64]) -> [f64; BLOCK] {
        let mut out = [0.0; BLOCK];
        for c in 0..BLOCK / 4 {
            // SAFETY: as in `gather_f64_avx512`, four lanes.
            unsafe {
                let i = _mm_loadu_si128(idx.as_ptr().add(4 * c).cast());
                let v = _mm256_i32gather_pd::<8>(base.as_ptr(), i);
                _mm256_storeu_pd(out.as_mut_ptr().add(4 * c), v);
            }
        }
        out
    }

    /// f32 on AVX2.
    ///
    /// # Safety
    /// As [`gather_f64_avx2`].
    #[inline(always)]
    pub unsafe fn gather_f32_avx2(idx: &[u32; BLOCK], base: &[f32]) -> [f32; BLOCK] {
        let mut out = [0.0; BLOCK];
        for c in 0..BLOCK / 8 {
            // SAFETY: as in `gather_f64_avx512`, eight lanes.
            unsafe {
                let i = _mm256_loadu_si256(idx.as_ptr().add(8 * c).cast());
                let v = _mm256_i32gather_ps::<4>(base.as_ptr(), i);
                _mm256_storeu_ps(out.as_mut_ptr().add(8 * c), v);
            }
        }
        out
    }

    /// 1/sqrt in f64 on AVX-512: 14-bit estimate, two Newton steps (one `mixed`).
    ///
    /// # Safety
    /// AVX-512 F and FMA on.
    #[inline(always)]
    pub unsafe fn inv_len_f64_avx512(r2: &[f64; BLOCK], mixed: bool) -> [f64; BLOCK] {
        let mut out = [0.0; BLOCK];
        let steps = if mixed { 1 } else { 2 };
        for c in 0..BLOCK / 8 {
            // SAFETY: loads and stores of lanes 8c..8c + 8 of arrays of BLOCK.
            unsafe {
                let r = _mm512_loadu_pd(r2.as_ptr().add(8 * c));
                let mut y = _mm512_rsqrt14_pd(r);
                let y = newton!(y, r, steps, _mm512_set1_pd, _mm512_mul_pd, _mm512_fnmadd_pd);
                _mm512_storeu_pd(out.as_mut_ptr().add(8 * c), y);
            }
        }
        out
    }

    /// 1/sqrt in f32 on AVX-512: 14-bit estimate, one Newton step (~28 bits).
    ///
    /// # Safety
    /// AVX-512 F and FMA on.
    #[inline(always)]
    pub unsafe fn inv_len_f32_avx512(r2: &[f32; BLOCK]) -> [f32; BLOCK] {
        let mut out = [0.0; BLOCK];
        for c in 0..BLOCK / 16 {
            // SAFETY: loads and stores of lanes 16c..16c + 16.
            unsafe {
                let r = _mm512_loadu_ps(r2.as_ptr().add(16 * c));
                let mut y = _mm512_rsqrt14_ps(r);
                let y = newton!(y, r, 1, _mm512_set1_ps, _mm512_mul_ps, _mm512_fnmadd_ps);
                _mm512_storeu_ps(out.as_mut_ptr().add(16 * c), y);
            }
        }
        out
    }

    /// 1/sqrt in f64 on AVX2: the 12-bit f32 estimate, three Newton steps (two `mixed`).
    ///
    /// # Safety
    /// AVX2 and FMA on.
    #[inline(always)]
    pub unsafe fn inv_len_f64_avx2(r2: &[f64; BLOCK], mixed: bool) -> [f64; BLOCK] {
        let mut out = [0.0; BLOCK];
        let steps = if mixed { 2 } else { 3 };
        for c in 0..BLOCK / 4 {
            // SAFETY: loads and stores of lanes 4c..4c + 4.
            unsafe {
                let r = _mm256_loadu_pd(r2.as_ptr().add(4 * c));
                let mut y = _mm256_cvtps_pd(_mm_rsqrt_ps(_mm256_cvtpd_ps(r)));
                let y = newton!(y, r, steps, _mm256_set1_pd, _mm256_mul_pd, _mm256_fnmadd_pd);
                _mm256_storeu_pd(out.as_mut_ptr().add(4 * c), y);
            }
        }
        out
    }

    /// 1/sqrt in f32 on AVX2: 12-bit estimate, two Newton steps.
    ///
    /// # Safety
    /// AVX2 and FMA on.
    #[inline(always)]
    pub unsafe fn inv_len_f32_avx2(r2: &[f32; BLOCK]) -> [f32; BLOCK] {
        let mut out = [0.0; BLOCK];
        for c in 0..BLOCK / 8 {
            // SAFETY: loads and stores of lanes 8c..8c + 8.
            unsafe {
                let r = _mm256_loadu_ps(r2.as_ptr().add(8 * c));
                let mut y = _mm256_rsqrt_ps(r);
                let y = newton!(y, r, 2, _mm256_set1_ps, _mm256_mul_ps, _mm256_fnmadd_ps);
                _mm256_storeu_ps(out.as_mut_ptr().add(8 * c), y);
            }
        }
        out
    }
}
