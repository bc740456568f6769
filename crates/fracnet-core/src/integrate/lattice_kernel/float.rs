//! The float type of the kernel's state: f64, or f32 (sixteen lanes per
//! AVX-512 instruction instead of eight, half the bytes).
//!
//! The kernel keeps its own copy of the displacements and velocities:
//! [`Float::load`] rounds the f64 [`State`](crate::integrate::State) to it
//! (f32) or copies it (f64) when a run of steps starts, and [`Float::store`]
//! writes it back when the run ends (at every measurement), so everything
//! outside the kernel keeps the state's f64 layout.
//!
//! The copy lays each column out on a whole number of 64-byte lines
//! ([`Float::stride`]: 201 rows take 208 slots, the last 7 zero and never
//! read), the first column on a line of its own: every register of rows
//! k..k + N (k a multiple of N, the lanes of a register) is then one aligned
//! load or store, not one split over two cache lines.

use crate::integrate::Precision;
use std::ops::{Add, AddAssign, Mul, Sub, SubAssign};

/// The four state arrays: ux, uy, vx, vy.
pub(super) type Arrays<'a, T> = [&'a mut [T]; 4];

/// A float type the lattice kernel's state is kept in, and its layout.
pub(super) trait Float:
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
    /// Values between the starts of two columns in the kernel's arrays for
    /// columns of `ny` atoms: `ny` rounded up to whole 64-byte lines.
    fn stride(ny: usize) -> usize {
        ny.next_multiple_of(line::<Self>())
    }
    /// Copies the state (columns of `ny` atoms) into the kernel's arrays
    /// `buf`, columns [`Float::stride`] apart, rounded to `Self`.
    fn load(s: [&[f64]; 4], ny: usize, buf: &mut [Vec<Self>; 4]) {
        let stride = Self::stride(ny);
        for (b, s) in buf.iter_mut().zip(s) {
            let len = s.len() / ny * stride;
            b.clear();
            b.reserve(len + line::<Self>() - 1);
            // No reallocation from here on: the offset holds until the next load.
            let pad = line_offset(b);
            b.resize(pad + len, Self::ZERO);
            for (d, s) in b[pad..].chunks_exact_mut(stride).zip(s.chunks_exact(ny)) {
                for (d, &x) in d.iter_mut().zip(s) {
                    *d = Self::of(x);
                }
            }
        }
    }
    /// The arrays the kernel works on: `buf` from its first 64-byte line.
    fn view(buf: &mut [Vec<Self>; 4]) -> Arrays<'_, Self> {
        buf.each_mut().map(|b| {
            let pad = line_offset(b);
            &mut b[pad..]
        })
    }
    /// Writes `buf` back into the state (exact: the values are f64 or f32).
    fn store(buf: &[Vec<Self>; 4], ny: usize, s: [&mut Vec<f64>; 4]) {
        let stride = Self::stride(ny);
        for (b, s) in buf.iter().zip(s) {
            for (s, b) in s.chunks_exact_mut(ny).zip(b[line_offset(b)..].chunks_exact(stride)) {
                for (s, &b) in s.iter_mut().zip(b) {
                    *s = b.wide();
                }
            }
        }
    }
}

/// Values of `T` in a 64-byte cache line.
fn line<T>() -> usize {
    64 / std::mem::size_of::<T>()
}

/// Values from the start of `b` to its first 64-byte boundary (`Vec`
/// aligns its values to their size at least, so the distance is whole).
fn line_offset<T>(b: &[T]) -> usize {
    let p = b.as_ptr() as usize;
    (64 - p % 64) % 64 / std::mem::size_of::<T>()
}

impl Float for f64 {
    const ZERO: Self = 0.0;
    const PRECISION: Precision = Precision::F64;
    fn of(x: f64) -> Self {
        x
    }
    fn wide(self) -> f64 {
        self
    }
}

impl Float for f32 {
    const ZERO: Self = 0.0;
    const PRECISION: Precision = Precision::F32;
    fn of(x: f64) -> Self {
        x as f32
    }
    fn wide(self) -> f64 {
        self as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kernel's copy: each column on its own 64-byte lines, the state's
    /// values in place, and back unchanged (values f32 holds exactly).
    fn round_trip<T: Float>() {
        let (nx, ny) = (5, 21);
        let state: Vec<Vec<f64>> = (0..4)
            .map(|a| (0..nx * ny).map(|i| (a * 1000 + i) as f64 * 0.25).collect())
            .collect();
        let stride = T::stride(ny);
        assert!(stride >= ny && (stride * std::mem::size_of::<T>()).is_multiple_of(64));
        let mut buf: [Vec<T>; 4] = Default::default();
        T::load([&state[0], &state[1], &state[2], &state[3]], ny, &mut buf);
        let view = T::view(&mut buf);
        for (a, v) in view.iter().enumerate() {
            assert_eq!(v.len(), nx * stride);
            assert!((v.as_ptr() as usize).is_multiple_of(64), "array {a} off its line");
            for c in 0..nx {
                for r in 0..stride {
                    let want = if r < ny { state[a][c * ny + r] } else { 0.0 };
                    assert_eq!(v[c * stride + r].wide(), want, "array {a} column {c} row {r}");
                }
            }
        }
        let mut back: Vec<Vec<f64>> = vec![vec![f64::NAN; nx * ny]; 4];
        {
            let [a, b, c, d] = &mut back[..] else { unreachable!() };
            T::store(&buf, ny, [a, b, c, d]);
        }
        assert_eq!(back, state);
    }

    #[test]
    fn the_kernel_copy_puts_each_column_on_whole_cache_lines_f64() {
        round_trip::<f64>();
    }

    #[test]
    fn the_kernel_copy_puts_each_column_on_whole_cache_lines_f32() {
        round_trip::<f32>();
    }
}
