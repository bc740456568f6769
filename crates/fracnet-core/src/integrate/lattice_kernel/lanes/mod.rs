//! The lanes: the bond loops and the leap-frog of the kernel on each vector
//! path, for each float type. A leaf: nothing here knows of the kernel's
//! strips, tiles or dispatch; they call in (through [`dispatch`](super::dispatch)).
//!
//! * [`portable`]: any CPU (`wide` four-wide f64, plain f32 loops);
//! * `avx512`: the AVX-512 entry points over the [`Lanes`](avx512::Lanes) of a register;
//! * `column_pass`: a column's whole step in one pass over its rows (AVX-512).

#[cfg(target_arch = "x86_64")]
pub(super) mod avx512;
#[cfg(target_arch = "x86_64")]
pub(super) mod column_pass;
pub(super) mod portable;

/// A float type that runs on every path this CPU may take: the portable
/// loops, and on x86-64 the AVX-512 lanes.
#[cfg(target_arch = "x86_64")]
pub(super) trait Paths: portable::Portable + avx512::Lanes {}
#[cfg(target_arch = "x86_64")]
impl<T: portable::Portable + avx512::Lanes> Paths for T {}
/// A float type that runs on every path this CPU may take: the portable loops.
#[cfg(not(target_arch = "x86_64"))]
pub(super) trait Paths: portable::Portable {}
#[cfg(not(target_arch = "x86_64"))]
impl<T: portable::Portable> Paths for T {}
