//! The float type of the kernel's state: f64, or f32 (sixteen lanes per
//! AVX-512 instruction instead of eight, half the bytes).
//!
//! With f32 the kernel keeps its own f32 copy of the displacements and
//! velocities: [`Real::load`] rounds the f64 [`State`](crate::integrate::State)
//! to it when a run of steps starts and [`Real::store`] writes it back when
//! the run ends (at every measurement), so everything outside the kernel stays
//! f64. With f64 the kernel works on the state's own arrays.

use super::bond_forces::{Block, Forces};
use super::leapfrog::Rows;
use super::portable;
use crate::breaking::Candidate;
use crate::integrate::{Precision, SimdPath};
use std::ops::{Add, AddAssign, Mul, Sub, SubAssign};

/// The four state arrays: ux, uy, vx, vy.
pub(super) type Arrays<'a, T> = [&'a mut [T]; 4];

/// A float type the lattice kernel runs in.
pub(super) trait Real:
    Copy
    + Default
    + PartialOrd
    + Send
    + Sync
    + std::fmt::Debug
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + AddAssign
    + SubAssign
{
    /// Zero.
    const ZERO: Self;
    /// The precision this type gives the kernel (f64 means the `precision`
    /// setting decides between `f64` and `mixed`).
    const PRECISION: Precision;
    /// Rounds an f64.
    fn of(x: f64) -> Self;
    /// Widens to f64 (exact).
    fn wide(self) -> f64;
    /// Bonds within a column on path `simd` (see [`bond_forces`](super::bond_forces));
    /// `scratch` holds `n` values.
    fn chain<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        f: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    );
    /// Bonds to the next column on path `simd` (see [`bond_forces`](super::bond_forces)).
    fn cross<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    );
    /// Kick and drift on path `simd` (see [`leapfrog`](super::leapfrog));
    /// with `sample = Some(dt / 2)`, also the sum over rows of the full-step
    /// |v(t)|^2 (0 without).
    fn kick_drift(simd: SimdPath, r: Rows<Self>, g: Self, kick: Self, dt: Self, sample: Option<Self>) -> f64;
    /// One column's whole step in one pass (see [`column_pass`](super::column_pass)).
    ///
    /// # Safety
    /// The CPU has AVX-512 F, BW and VL.
    #[cfg(target_arch = "x86_64")]
    unsafe fn column_pass<const MIXED: bool>(
        c: super::column_pass::Column<Self>,
        p: &super::column_pass::Params,
        out: &mut Vec<Candidate>,
    ) -> super::column_pass::Out;
    /// Copies the state into the kernel's arrays `buf` (nothing for f64).
    fn load(s: [&[f64]; 4], buf: &mut [Vec<Self>; 4]);
    /// The arrays the kernel works on: the state's (f64) or `buf`.
    fn view<'a>(s: [&'a mut Vec<f64>; 4], buf: &'a mut [Vec<Self>; 4]) -> Arrays<'a, Self>;
    /// Writes `buf` back into the state (nothing for f64).
    fn store(buf: &[Vec<Self>; 4], s: [&mut Vec<f64>; 4]);
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const PRECISION: Precision = Precision::F64;
    fn of(x: f64) -> Self {
        x
    }
    fn wide(self) -> f64 {
        self
    }
    fn chain<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        f: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        match simd.avx512() {
            // SAFETY: `SimdPath::avx512` is true only where the CPU has AVX-512 F/BW/VL.
            #[cfg(target_arch = "x86_64")]
            true => unsafe { super::avx512::chain::<Self, MIXED>(b, f, out) },
            _ => portable::chain_f64::<MIXED>(b, f, scratch, out),
        }
    }
    fn cross<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        match simd.avx512() {
            // SAFETY: as for `chain`.
            #[cfg(target_arch = "x86_64")]
            true => unsafe { super::avx512::cross::<Self, MIXED>(b, fi, fj, out) },
            _ => portable::cross_f64::<MIXED>(b, fi, fj, scratch, out),
        }
    }
    fn kick_drift(simd: SimdPath, r: Rows<Self>, g: Self, kick: Self, dt: Self, sample: Option<Self>) -> f64 {
        match simd.avx512() {
            // SAFETY: as for `chain`.
            #[cfg(target_arch = "x86_64")]
            true => unsafe { super::avx512::kick_drift::<Self>(r, g, kick, dt, sample) },
            _ => portable::kick_drift(r, g, kick, dt, sample),
        }
    }
    #[cfg(target_arch = "x86_64")]
    unsafe fn column_pass<const MIXED: bool>(
        c: super::column_pass::Column<Self>,
        p: &super::column_pass::Params,
        out: &mut Vec<Candidate>,
    ) -> super::column_pass::Out {
        // SAFETY: the caller's.
        unsafe { super::column_pass::step::<Self, MIXED>(c, p, out) }
    }
    fn load(_: [&[f64]; 4], _: &mut [Vec<Self>; 4]) {}
    fn view<'a>(s: [&'a mut Vec<f64>; 4], _: &'a mut [Vec<Self>; 4]) -> Arrays<'a, Self> {
        s.map(|v| &mut v[..])
    }
    fn store(_: &[Vec<Self>; 4], _: [&mut Vec<f64>; 4]) {}
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const PRECISION: Precision = Precision::F32;
    fn of(x: f64) -> Self {
        x as f32
    }
    fn wide(self) -> f64 {
        self as f64
    }
    fn chain<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        f: Forces<Self>,
        _scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        match simd.avx512() {
            // SAFETY: `SimdPath::avx512` is true only where the CPU has AVX-512 F/BW/VL.
            #[cfg(target_arch = "x86_64")]
            true => unsafe { super::avx512::chain::<Self, false>(b, f, out) },
            _ => portable::chain_f32(b, f, out),
        }
    }
    fn cross<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        _scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        match simd.avx512() {
            // SAFETY: as for `chain`.
            #[cfg(target_arch = "x86_64")]
            true => unsafe { super::avx512::cross::<Self, false>(b, fi, fj, out) },
            _ => portable::cross_f32(b, fi, fj, out),
        }
    }
    fn kick_drift(simd: SimdPath, r: Rows<Self>, g: Self, kick: Self, dt: Self, sample: Option<Self>) -> f64 {
        match simd.avx512() {
            // SAFETY: as for `chain`.
            #[cfg(target_arch = "x86_64")]
            true => unsafe { super::avx512::kick_drift::<Self>(r, g, kick, dt, sample) },
            _ => portable::kick_drift(r, g, kick, dt, sample),
        }
    }
    #[cfg(target_arch = "x86_64")]
    unsafe fn column_pass<const MIXED: bool>(
        c: super::column_pass::Column<Self>,
        p: &super::column_pass::Params,
        out: &mut Vec<Candidate>,
    ) -> super::column_pass::Out {
        // SAFETY: the caller's.
        unsafe { super::column_pass::step::<Self, MIXED>(c, p, out) }
    }
    fn load(s: [&[f64]; 4], buf: &mut [Vec<Self>; 4]) {
        for (b, s) in buf.iter_mut().zip(s) {
            b.clear();
            b.extend(s.iter().map(|&x| x as f32));
        }
    }
    fn view<'a>(_: [&'a mut Vec<f64>; 4], buf: &'a mut [Vec<Self>; 4]) -> Arrays<'a, Self> {
        let [a, b, c, d] = buf;
        [&mut a[..], &mut b[..], &mut c[..], &mut d[..]]
    }
    fn store(buf: &[Vec<Self>; 4], s: [&mut Vec<f64>; 4]) {
        for (b, s) in buf.iter().zip(s) {
            for (s, &b) in s.iter_mut().zip(b) {
                *s = b as f64;
            }
        }
    }
}
