//! The float type of the kernel's state: f64, or f32 (sixteen lanes per
//! AVX-512 instruction instead of eight, half the bytes).
//!
//! With f32 the kernel keeps its own f32 copy of the displacements and
//! velocities: [`Real::load`] rounds the f64 [`State`](crate::integrate::State)
//! to it when a run of steps starts and [`Real::store`] writes it back when
//! the run ends (at every measurement), so everything outside the kernel stays
//! f64. With f64 the kernel works on the state's own arrays.

use super::bond_forces::{self, Block, Forces};
use super::bond_forces_f32;
use super::leapfrog::{self, Rows};
use crate::breaking::Candidate;
use crate::integrate::Precision;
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
    /// See [`bond_forces::chain`].
    fn chain<const MIXED: bool>(b: Block<Self>, f: Forces<Self>, scratch: Forces<Self>, out: &mut Vec<Candidate>);
    /// See [`bond_forces::cross`].
    fn cross<const MIXED: bool>(
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    );
    /// See [`leapfrog::kick_drift`].
    fn kick_drift(r: Rows<Self>, g: Self, kick: Self, dt: Self);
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
    fn chain<const MIXED: bool>(b: Block<Self>, f: Forces<Self>, scratch: Forces<Self>, out: &mut Vec<Candidate>) {
        bond_forces::chain::<MIXED>(b, f, scratch, out);
    }
    fn cross<const MIXED: bool>(
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        bond_forces::cross::<MIXED>(b, fi, fj, scratch, out);
    }
    fn kick_drift(r: Rows<Self>, g: Self, kick: Self, dt: Self) {
        leapfrog::kick_drift(r, g, kick, dt);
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
    fn chain<const MIXED: bool>(b: Block<Self>, f: Forces<Self>, scratch: Forces<Self>, out: &mut Vec<Candidate>) {
        bond_forces_f32::chain(b, f, scratch, out);
    }
    fn cross<const MIXED: bool>(
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        bond_forces_f32::cross(b, fi, fj, scratch, out);
    }
    fn kick_drift(r: Rows<Self>, g: Self, kick: Self, dt: Self) {
        leapfrog::kick_drift_f32(r, g, kick, dt);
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
