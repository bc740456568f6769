//! The float type of the network kernel's state (f64, or f32: twice the
//! lanes per register, half the bytes), with the x86 paths' gathers and
//! reciprocal square roots of each type (`paths.rs`).

#[cfg(target_arch = "x86_64")]
use super::{paths, BLOCK};
use crate::integrate::Precision;
use std::ops::{Add, AddAssign, Div, Mul, Sub};

/// A float type of the kernel's state.
pub(super) trait Real:
    Copy
    + Send
    + Sync
    + PartialOrd
    + std::fmt::Debug
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
{
    /// Zero.
    const ZERO: Self;
    /// One.
    const ONE: Self;
    /// The precision of this type (f64 leaves `mixed` to the kernel).
    const PRECISION: Precision;
    /// Rounds an f64.
    fn of(x: f64) -> Self;
    /// Widens to f64 (exact).
    fn wide(self) -> f64;
    /// IEEE square root.
    fn sqrt(self) -> Self;
    /// `self * a + b` rounded once (the vector paths, compiled with FMA, only).
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `alpha (len - r0) / len` as `alpha (r^2 - r0^2) / (len (len + r0))`,
    /// the numerator in this type, the square root and the division in f32.
    fn mixed_factor(alpha: Self, r2: Self, r0: Self) -> Self;
    /// [`paths::Path::gather`] on AVX-512.
    ///
    /// # Safety
    /// As [`paths::x86::gather_f64_avx512`].
    #[cfg(target_arch = "x86_64")]
    unsafe fn gather_avx512(idx: &[u32; BLOCK], base: &[Self]) -> [Self; BLOCK];
    /// [`paths::Path::gather`] on AVX2.
    ///
    /// # Safety
    /// As [`paths::x86::gather_f64_avx2`].
    #[cfg(target_arch = "x86_64")]
    unsafe fn gather_avx2(idx: &[u32; BLOCK], base: &[Self]) -> [Self; BLOCK];
    /// [`paths::Path::inv_len`] on AVX-512.
    ///
    /// # Safety
    /// AVX-512 F and FMA on.
    #[cfg(target_arch = "x86_64")]
    unsafe fn inv_len_avx512(r2: &[Self; BLOCK], mixed: bool) -> [Self; BLOCK];
    /// [`paths::Path::inv_len`] on AVX2.
    ///
    /// # Safety
    /// AVX2 and FMA on.
    #[cfg(target_arch = "x86_64")]
    unsafe fn inv_len_avx2(r2: &[Self; BLOCK], mixed: bool) -> [Self; BLOCK];
}

/// The x86 methods of [`Real`] for `$t`, from the functions of `paths::x86`.
macro_rules! x86_paths {
    ($gather512:ident, $gather2:ident, $inv512:expr, $inv2:expr) => {
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn gather_avx512(idx: &[u32; BLOCK], base: &[Self]) -> [Self; BLOCK] {
            // SAFETY: the caller's contract is the function's.
            unsafe { paths::x86::$gather512(idx, base) }
        }
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn gather_avx2(idx: &[u32; BLOCK], base: &[Self]) -> [Self; BLOCK] {
            // SAFETY: the caller's contract is the function's.
            unsafe { paths::x86::$gather2(idx, base) }
        }
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn inv_len_avx512(r2: &[Self; BLOCK], mixed: bool) -> [Self; BLOCK] {
            // SAFETY: the caller's contract is the function's.
            unsafe { $inv512(r2, mixed) }
        }
        #[cfg(target_arch = "x86_64")]
        #[inline(always)]
        unsafe fn inv_len_avx2(r2: &[Self; BLOCK], mixed: bool) -> [Self; BLOCK] {
            // SAFETY: the caller's contract is the function's.
            unsafe { $inv2(r2, mixed) }
        }
    };
}

impl Real for f64 {
    const ZERO: f64 = 0.0;
    const ONE: f64 = 1.0;
    const PRECISION: Precision = Precision::F64;
    #[inline(always)]
    fn of(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn wide(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn mul_add(self, a: f64, b: f64) -> f64 {
        f64::mul_add(self, a, b)
    }
    #[inline(always)]
    fn mixed_factor(alpha: f64, r2: f64, r0: f64) -> f64 {
        let len = (r2 as f32).sqrt();
        let num = (alpha * (r2 - r0 * r0)) as f32;
        f64::from(num / (len * (len + r0 as f32)))
    }
    x86_paths!(
        gather_f64_avx512,
        gather_f64_avx2,
        paths::x86::inv_len_f64_avx512,
        paths::x86::inv_len_f64_avx2
    );
}

impl Real for f32 {
    const ZERO: f32 = 0.0;
    const ONE: f32 = 1.0;
    const PRECISION: Precision = Precision::F32;
    #[inline(always)]
    fn of(x: f64) -> f32 {
        x as f32
    }
    #[inline(always)]
    fn wide(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn sqrt(self) -> f32 {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn mul_add(self, a: f32, b: f32) -> f32 {
        f32::mul_add(self, a, b)
    }
    #[inline(always)]
    fn mixed_factor(alpha: f32, r2: f32, r0: f32) -> f32 {
        let len = r2.sqrt();
        alpha * (len - r0) / len
    }
    x86_paths!(
        gather_f32_avx512,
        gather_f32_avx2,
        |r2, _| paths::x86::inv_len_f32_avx512(r2),
        |r2, _| paths::x86::inv_len_f32_avx2(r2)
    );
}
