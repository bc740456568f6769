//! The lanes: the bond loops and the leap-frog of the kernel on each vector
//! path, for each float type. A leaf: nothing here knows of the kernel's
//! strips, tiles or dispatch; they call in (through [`dispatch`](super::dispatch)).
//!
//! * [`portable`]: any CPU (`wide` four-wide f64 and eight-wide f32, which
//!   `wide` maps to SSE2 on x86-64 and to NEON on aarch64);
//! * `registers`: what a register is to the kernels ([`Lanes`](registers::Lanes)
//!   of an instruction set [`Isa`](registers::Isa)), with `avx512_registers`
//!   (eight f64 or sixteen f32 lanes) and `avx2_registers` (four or eight);
//! * `vector`: the bond loops and the leap-frog over them, written once;
//! * `column_pass`: a column's whole step in one pass over its rows, written
//!   once, and `column_shape`: what a pass is given and the masks of its end
//!   registers;
//! * `entry_points`: each instruction set's entry points, compiled with its
//!   target features around the generic bodies.

#[cfg(target_arch = "x86_64")]
mod avx2_registers;
#[cfg(target_arch = "x86_64")]
mod avx512_registers;
#[cfg(target_arch = "x86_64")]
pub(super) mod column_pass;
#[cfg(target_arch = "x86_64")]
mod column_shape;
#[cfg(target_arch = "x86_64")]
pub(super) mod entry_points;
pub(super) mod portable;
#[cfg(target_arch = "x86_64")]
pub(super) mod registers;
#[cfg(target_arch = "x86_64")]
mod vector;

/// A float type that runs on every path this CPU may take: the portable
/// loops, and on x86-64 the AVX-512 and AVX2 lanes.
#[cfg(target_arch = "x86_64")]
pub(super) trait Paths:
    portable::Portable + registers::Lanes<registers::Avx512> + registers::Lanes<registers::Avx2>
{
}
#[cfg(target_arch = "x86_64")]
impl<T: portable::Portable + registers::Lanes<registers::Avx512> + registers::Lanes<registers::Avx2>> Paths for T {}
/// A float type that runs on every path this CPU may take: the portable loops.
#[cfg(not(target_arch = "x86_64"))]
pub(super) trait Paths: portable::Portable {}
#[cfg(not(target_arch = "x86_64"))]
impl<T: portable::Portable> Paths for T {}
