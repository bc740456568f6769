//! Forces of the bonds of one direction along a column: the innermost
//! loops of the lattice kernel.
//!
//! A block is `n` consecutive bonds of one direction `e` owned by
//! consecutive atoms of a column: `r = e + u_j - u_i`, force `b = s r` on
//! atom i and `-b` on atom j, with `s = alpha (len - 1) / len` and `s = 0`
//! for dead slots. `chain` does the bonds within a column (atom j is the
//! next row: adds `b[k]` to `f[k]` and `-b[k]` to `f[k + 1]`), `cross` those
//! to the next column (adds `b[k]` to `fi[k]`, when given, and `-b[k]` to
//! `fj[k]`). `r` and `r^2` come from [`stretch`](crate::integrate::stretch)
//! in every path, so the breaking tests see the same bits as the bond-list
//! kernel and LAMMPS (ties between mirror bonds stay exact ties).
//!
//! Three implementations, picked per kernel at run time
//! ([`SimdPath`](crate::integrate::SimdPath)): the AVX-512 and the AVX2 lanes
//! (`lanes/vector.rs`: reciprocal square root and Newton steps, 8 or 16 and 4
//! or 8 lanes, forces added in the same pass) and [`portable`](super::lanes::portable)
//! (IEEE square root and division). [`Real`](super::dispatch::Real) dispatches.

/// An alive mask's byte for an intact bond that may break.
pub(super) const INTACT: u8 = 1;
/// An alive mask's byte for an intact grip bond (`lattice.grip_rows`): it
/// exerts its force at any length and no check reports it.
pub(super) const GRIP: u8 = 2;

/// The breaking check done inside the force pass (rule `all`): bonds of
/// this block longer than sqrt(lim2) exert no force and are reported
/// (grip bonds neither).
#[derive(Clone, Copy, Debug)]
pub(super) struct Fuse {
    pub lim2: f64,
    pub dir: usize,
    pub first_atom: usize,
}

/// One block of bonds: positions of the owners `ui` and of the partners
/// `uj` (row k of both for bond k), and the bonds' alive mask.
#[derive(Clone, Copy)]
pub(super) struct Block<'a, T> {
    pub alpha: f64,
    pub e: [f64; 2],
    pub ui: [&'a [T]; 2],
    pub uj: [&'a [T]; 2],
    pub alive: &'a [u8],
    pub fuse: Option<Fuse>,
}

/// A force accumulator (x and y).
pub(super) type Forces<'a, T> = [&'a mut [T]; 2];
