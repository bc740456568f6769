//! The lanes: the bond loops and the leap-frog of the kernel on each vector
//! path, for each float type. A leaf: nothing here knows of the kernel's
//! strips, tiles or dispatch; they call in (through [`dispatch`](super::dispatch)).
//!
//! * [`portable`]: any CPU (`wide` four-wide f64, plain f32 loops);
//! * `registers`: the [`Lanes`](registers::Lanes) of a 512-bit register and their operations;
//! * `avx512`: the AVX-512 entry points over them;
//! * `column_pass`: a column's whole step in one pass over its rows (AVX-512),
//!   and `column_shape`: what a pass is given and the masks of its end registers.

#[cfg(target_arch = "x86_64")]
pub(super) mod avx512;
#[cfg(target_arch = "x86_64")]
pub(super) mod column_pass;
#[cfg(target_arch = "x86_64")]
mod column_shape;
pub(super) mod portable;
#[cfg(target_arch = "x86_64")]
pub(super) mod registers;

/// A float type that runs on every path this CPU may take: the portable
/// loops, and on x86-64 the AVX-512 lanes.
#[cfg(target_arch = "x86_64")]
pub(super) trait Paths: portable::Portable + registers::Lanes {}
#[cfg(target_arch = "x86_64")]
impl<T: portable::Portable + registers::Lanes> Paths for T {}
/// A float type that runs on every path this CPU may take: the portable loops.
#[cfg(not(target_arch = "x86_64"))]
pub(super) trait Paths: portable::Portable {}
#[cfg(not(target_arch = "x86_64"))]
impl<T: portable::Portable> Paths for T {}
