//! What a vector register is to the kernels: the [`Lanes`] of one register
//! of an instruction set ([`Isa`]: AVX-512 or AVX2) and the operations the
//! kernels run on them. The bond loops, the leap-frog and the one-pass
//! column step are written once over them (`vector.rs`, `column_pass.rs`)
//! and compiled once per instruction set inside that set's entry points
//! (`entry_points.rs`); the registers themselves are in
//! `avx512_registers.rs` (eight f64 or sixteen f32 lanes, masks in mask
//! registers) and `avx2_registers.rs` (four f64 or eight f32, masks as
//! vectors of all-ones lanes, masked loads and stores by `vmaskmov`).

use super::super::float::Float;
use std::ops::{Add, Mul, Sub};

/// An instruction set the vector kernels are compiled for.
///
/// # Safety
/// Its [`Lanes`] run its instructions: only code compiled with its target
/// features on a CPU that has them may call them.
pub(in crate::integrate::lattice_kernel) unsafe trait Isa:
    Copy + 'static
{
    /// Eight f64 accumulators of the sampled |v|^2: row k on lane k mod 8,
    /// as in the portable path (so that the sum has the same bits on every
    /// path).
    type Acc: Copy;
    /// The f64 lanes of this instruction set (the damping's power is summed in f64).
    type Wide: Lanes<Self>;
    /// Accumulators at zero.
    unsafe fn acc_zero() -> Self::Acc;
    /// The eight accumulators added pairwise
    /// ([`lane_sum`](super::portable::lane_sum)).
    unsafe fn acc_sum(a: Self::Acc) -> f64;
}

/// AVX-512 F, BW and VL (`avx512_registers.rs`).
#[derive(Clone, Copy, Debug)]
pub(in crate::integrate::lattice_kernel) struct Avx512;

/// AVX2 and FMA, x86-64-v3 (`avx2_registers.rs`).
#[derive(Clone, Copy, Debug)]
pub(in crate::integrate::lattice_kernel) struct Avx2;

/// One register of lanes of `Self` in instruction set `I`, and the
/// operations the kernels use on it. Masks are the low `N` bits of a `u32`,
/// but the alive lanes of a block of bonds, which are [`Lanes::Live`]: a
/// mask register on AVX-512, a vector on AVX2 (where a mask of bits would be
/// turned into a vector at every register).
///
/// # Safety
/// Every method runs instructions of `I`: call them only from code compiled
/// with its features on a CPU that has them (the entry points).
pub(in crate::integrate::lattice_kernel) unsafe trait Lanes<I: Isa>:
    Float
{
    /// The register.
    type V: Copy + Add<Output = Self::V> + Sub<Output = Self::V> + Mul<Output = Self::V>;
    /// The alive lanes of a block of bonds.
    type Live: Copy;
    /// Lanes per register.
    const N: usize;
    /// All lanes.
    const ALL: u32;
    /// Newton steps after [`Lanes::rsqrt_estimate`] for this float type's
    /// precision (`mixed`: the f64 kernel's force factor at f32 precision).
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
    /// [`kicked`](crate::integrate::kicked)`(v, f, g, kick)` = `v + kick (f - g v)`:
    /// in f64 as written, in f32 fused as `fma(kick, fnma(g, v, f), v)`.
    unsafe fn kicked(v: Self::V, f: Self::V, g: Self::V, kick: Self::V) -> Self::V;
    /// `v + kick f`, [`Self::kicked`] with `g = 0` to the bit (see
    /// `column_pass::kick`): in f32 `fma(kick, f, v)`.
    unsafe fn kick(v: Self::V, f: Self::V, kick: Self::V) -> Self::V;
    /// `c - a b` on the lanes of `live`, zero elsewhere.
    unsafe fn maskz_fnmadd(live: Self::Live, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// The hardware's estimate of the reciprocal square root (AVX-512: 14
    /// bits; AVX2: 12 bits, f64 through f32).
    unsafe fn rsqrt_estimate(v: Self::V) -> Self::V;
    /// `v` moved one lane up, the last lane of `prev` coming in at lane 0.
    unsafe fn shift_in(v: Self::V, prev: Self::V) -> Self::V;
    /// Lanes of `live` where `a > b` (ordered), as bits.
    unsafe fn cmp_gt(live: Self::Live, a: Self::V, b: Self::V) -> u32;
    /// The lanes of `live` but those of the bits `gone`.
    unsafe fn without(live: Self::Live, gone: u32) -> Self::Live;
    /// Lanes of `m` whose byte `p[lane]` is not zero (no byte outside `m` read).
    unsafe fn nonzero_bytes(m: u32, p: *const u8) -> Self::Live;
    /// `acc` plus the lanes of `v` (rows `k..k + N`) widened to f64, row r on
    /// accumulator r mod 8.
    unsafe fn add_wide(acc: I::Acc, v: Self::V, k: usize) -> I::Acc;
    /// Lanes `h W..(h + 1) W` of `v` widened to f64, `W` the lanes of
    /// [`Isa::Wide`] (`h` = 0, or 1 for f32).
    unsafe fn wide_half(v: Self::V, h: usize) -> <I::Wide as Lanes<I>>::V;
    /// Lane `j` of `v`, widened to f64.
    unsafe fn lane(v: Self::V, j: usize) -> f64;
    /// `a + b` on lanes `m`, `a` elsewhere.
    unsafe fn mask_add(m: u32, a: Self::V, b: Self::V) -> Self::V;
    /// `a - b` on lanes `m`, `a` elsewhere.
    unsafe fn mask_sub(m: u32, a: Self::V, b: Self::V) -> Self::V;
    /// `v` on lanes `m`, zero elsewhere.
    unsafe fn maskz_mov(m: u32, v: Self::V) -> Self::V;
}

/// The arithmetic operators of a register type `$v` wrapping an intrinsic
/// vector (IEEE, one rounding each), from its add, subtract and multiply
/// intrinsics.
macro_rules! register_operators {
    ($v:ident, $add:ident, $sub:ident, $mul:ident) => {
        impl std::ops::Add for $v {
            type Output = $v;
            #[inline(always)]
            fn add(self, o: $v) -> $v {
                // SAFETY: a register exists only in code running with its
                // instruction set (see `Lanes`), whose intrinsic this is.
                $v(unsafe { $add(self.0, o.0) })
            }
        }
        impl std::ops::Sub for $v {
            type Output = $v;
            #[inline(always)]
            fn sub(self, o: $v) -> $v {
                // SAFETY: as for `add`.
                $v(unsafe { $sub(self.0, o.0) })
            }
        }
        impl std::ops::Mul for $v {
            type Output = $v;
            #[inline(always)]
            fn mul(self, o: $v) -> $v {
                // SAFETY: as for `add`.
                $v(unsafe { $mul(self.0, o.0) })
            }
        }
    };
}
pub(super) use register_operators;

/// Lanes `k..k + N` that are below `n`.
#[inline(always)]
pub(in crate::integrate::lattice_kernel) fn lanes<I: Isa, L: Lanes<I>>(n: usize, k: usize) -> u32 {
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
