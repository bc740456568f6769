//! Kick and drift of the mobile rows of a column:
//! `v += kick (f - gamma v)`, then `u += dt v`, in this order of operations
//! and, in f64, without fused multiply-add in every path (the same bits as
//! the bond-list kernel's update; the vector paths fuse them in f32, see
//! `lanes/vector.rs`): the AVX-512 or AVX2 `kick_drift` (`lanes/entry_points.rs`) or
//! [`portable::kick_drift`](super::lanes::portable), dispatched by
//! [`Real`](super::dispatch::Real). Removed atoms have no bonds and no velocity:
//! f = v = 0 keeps them still.

/// One column's rows (all slices of the same length).
pub(super) struct Rows<'a, T> {
    pub ux: &'a mut [T],
    pub uy: &'a mut [T],
    pub vx: &'a mut [T],
    pub vy: &'a mut [T],
    pub fx: &'a [T],
    pub fy: &'a [T],
}
