//! The 512-bit registers of the AVX-512 path: the [`Lanes`] of eight f64 or
//! sixteen f32, and the operations the kernels run on them, each one
//! instruction (or a fixed few) of AVX-512 F/BW/VL.

use super::super::float::Float;
use crate::integrate::kicked;
use std::arch::x86_64::*;
use std::ops::{Add, Mul, Sub};

/// One 512-bit register of lanes of `Self`, and the operations the kernels
/// use on it. Masks are the low `N` bits of a `u32`.
///
/// # Safety
/// Every method runs AVX-512 F/BW/VL instructions: call them only from code
/// compiled with those features on a CPU that has them (the entry points below).
pub(in crate::integrate::lattice_kernel) unsafe trait Lanes: Float {
    /// The register.
    type V: Copy + Add<Output = Self::V> + Sub<Output = Self::V> + Mul<Output = Self::V>;
    /// Lanes per register.
    const N: usize;
    /// All lanes.
    const ALL: u32;
    /// Newton steps after the 14-bit reciprocal square root (`mixed`: the
    /// f64 kernel's force factor at f32 precision).
    fn newton_steps(mixed: bool) -> usize;
    /// Every lane `x`.
    unsafe fn splat(x: Self) -> Self::V;
    /// `p[0..N]` on lanes `m`, zero elsewhere.
    unsafe fn loadu(m: u32, p: *const Self) -> Self::V;
    /// `p[0..N] = v` on lanes `m`.
    unsafe fn storeu(m: u32, p: *mut Self, v: Self::V);
    /// [`Self::loadu`] as one masked load whatever `m` (no test of `m`).
    unsafe fn loadu_masked(m: u32, p: *const Self) -> Self::V;
    /// [`Self::storeu`] as one masked store whatever `m` (no test of `m`).
    unsafe fn storeu_masked(m: u32, p: *mut Self, v: Self::V);
    /// `c - a b`, one rounding.
    unsafe fn fnmadd(a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// `a b + c`: fused in f32, two roundings in f64 (`a * b + c`, the
    /// bond-list kernel's bits).
    unsafe fn madd(a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// [`kicked`]`(v, f, g, kick)` = `v + kick (f - g v)`: in f64 as written,
    /// in f32 fused as `fma(kick, fnma(g, v, f), v)`.
    unsafe fn kicked(v: Self::V, f: Self::V, g: Self::V, kick: Self::V) -> Self::V;
    /// `v + kick f`, [`Self::kicked`] with `g = 0` to the bit (see
    /// `column_pass::kick`): in f32 `fma(kick, f, v)`.
    unsafe fn kick(v: Self::V, f: Self::V, kick: Self::V) -> Self::V;
    /// `c - a b` on lanes `m`, zero elsewhere.
    unsafe fn maskz_fnmadd(m: u32, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// Reciprocal square root to 14 bits.
    unsafe fn rsqrt14(v: Self::V) -> Self::V;
    /// `v` moved one lane up, the last lane of `prev` coming in at lane 0.
    unsafe fn shift_in(v: Self::V, prev: Self::V) -> Self::V;
    /// Lanes of `m` where `a > b` (ordered).
    unsafe fn cmp_gt(m: u32, a: Self::V, b: Self::V) -> u32;
    /// Lanes of `m` whose byte `p[lane]` is not zero.
    unsafe fn nonzero_bytes(m: u32, p: *const u8) -> u32;
    /// `acc` plus the lanes of `v` widened to f64, lane j of `v` on lane j mod 8 of `acc`.
    unsafe fn add_wide(acc: __m512d, v: Self::V) -> __m512d;
    /// Lanes `8 h..8 h + 8` of `v` widened to f64 (`h` = 0, or 1 for f32).
    unsafe fn wide_half(v: Self::V, h: usize) -> F64x8;
    /// Lane `j` of `v`, widened to f64: moved to lane 0 in the register, not
    /// stored and read back (a scalar load from a vector store just made
    /// waits for the store).
    unsafe fn lane(v: Self::V, j: usize) -> f64;
    /// `a + b` on lanes `m`, `a` elsewhere.
    unsafe fn mask_add(m: u32, a: Self::V, b: Self::V) -> Self::V;
    /// `a - b` on lanes `m`, `a` elsewhere.
    unsafe fn mask_sub(m: u32, a: Self::V, b: Self::V) -> Self::V;
    /// `v` on lanes `m`, zero elsewhere.
    unsafe fn maskz_mov(m: u32, v: Self::V) -> Self::V;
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

/// The arithmetic operators of a register (IEEE, one rounding each).
macro_rules! operators {
    ($v:ident, $add:ident, $sub:ident, $mul:ident) => {
        impl Add for $v {
            type Output = $v;
            #[inline(always)]
            fn add(self, o: $v) -> $v {
                // SAFETY: a register exists only in code running with AVX-512 (see `Lanes`).
                $v(unsafe { $add(self.0, o.0) })
            }
        }
        impl Sub for $v {
            type Output = $v;
            #[inline(always)]
            fn sub(self, o: $v) -> $v {
                // SAFETY: as for `add`.
                $v(unsafe { $sub(self.0, o.0) })
            }
        }
        impl Mul for $v {
            type Output = $v;
            #[inline(always)]
            fn mul(self, o: $v) -> $v {
                // SAFETY: as for `add`.
                $v(unsafe { $mul(self.0, o.0) })
            }
        }
    };
}

operators!(F64x8, _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd);
operators!(F32x16, _mm512_add_ps, _mm512_sub_ps, _mm512_mul_ps);

// SAFETY: every method is an AVX-512 F/BW/VL instruction on its arguments.
unsafe impl Lanes for f64 {
    type V = F64x8;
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
            if m == Self::ALL {
                F64x8(_mm512_loadu_pd(p))
            } else {
                Self::loadu_masked(m, p)
            }
        }
    }
    #[inline(always)]
    unsafe fn storeu(m: u32, p: *mut f64, v: F64x8) {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == Self::ALL {
                _mm512_storeu_pd(p, v.0)
            } else {
                Self::storeu_masked(m, p, v)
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
    unsafe fn maskz_fnmadd(m: u32, a: F64x8, b: F64x8, c: F64x8) -> F64x8 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F64x8(_mm512_maskz_fnmadd_pd(m as __mmask8, a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn rsqrt14(v: F64x8) -> F64x8 {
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
    unsafe fn cmp_gt(m: u32, a: F64x8, b: F64x8) -> u32 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(m as __mmask8, a.0, b.0) as u32 }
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
    unsafe fn add_wide(acc: __m512d, v: F64x8) -> __m512d {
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

// SAFETY: every method is an AVX-512 F/BW/VL instruction on its arguments.
unsafe impl Lanes for f32 {
    type V = F32x16;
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
            if m == Self::ALL {
                F32x16(_mm512_loadu_ps(p))
            } else {
                Self::loadu_masked(m, p)
            }
        }
    }
    #[inline(always)]
    unsafe fn storeu(m: u32, p: *mut f32, v: F32x16) {
        // SAFETY: AVX-512 F/BW/VL are enabled here, and lanes `m` of the pointer are in bounds: the `Lanes` contract, which the caller keeps.
        unsafe {
            if m == Self::ALL {
                _mm512_storeu_ps(p, v.0)
            } else {
                Self::storeu_masked(m, p, v)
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
        unsafe { Self::madd(kick, Self::fnmadd(g, v, f), v) }
    }
    #[inline(always)]
    unsafe fn kick(v: F32x16, f: F32x16, kick: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { Self::madd(kick, f, v) }
    }
    #[inline(always)]
    unsafe fn maskz_fnmadd(m: u32, a: F32x16, b: F32x16, c: F32x16) -> F32x16 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { F32x16(_mm512_maskz_fnmadd_ps(m as __mmask16, a.0, b.0, c.0)) }
    }
    #[inline(always)]
    unsafe fn rsqrt14(v: F32x16) -> F32x16 {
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
    unsafe fn cmp_gt(m: u32, a: F32x16, b: F32x16) -> u32 {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe { _mm512_mask_cmp_ps_mask::<_CMP_GT_OQ>(m as __mmask16, a.0, b.0) as u32 }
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
    unsafe fn add_wide(acc: __m512d, v: F32x16) -> __m512d {
        // SAFETY: AVX-512 F/BW/VL are enabled here: the `Lanes` contract, which the caller keeps; the register operations touch no memory.
        unsafe {
            // Lanes 0..8 then 8..16: row k lands on lane k mod 8 in the order of the rows.
            _mm512_add_pd(_mm512_add_pd(acc, Self::wide_half(v, 0).0), Self::wide_half(v, 1).0)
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

/// Lanes `k..k + N` that are below `n`.
#[inline(always)]
pub(in crate::integrate::lattice_kernel) fn lanes<L: Lanes>(n: usize, k: usize) -> u32 {
    lanes_of(L::N, n, k)
}

/// Lanes `k..k + n_lanes` of a register of `n_lanes` lanes that are below `n`.
#[inline(always)]
pub(in crate::integrate::lattice_kernel) fn lanes_of(n_lanes: usize, n: usize, k: usize) -> u32 {
    match n.saturating_sub(k) {
        r if r >= n_lanes => u32::MAX >> (32 - n_lanes),
        r => (1u32 << r) - 1,
    }
}
