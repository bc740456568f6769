//! The two fracture surfaces of a failed sample.
//!
//! After failure the intact bonds split the atoms into clusters; the upper
//! surface belongs to the cluster of the top clamps, the lower one to that of
//! the bottom clamps. For each column, the single-valued profiles are the
//! lowest atom of the top cluster and the highest atom of the bottom cluster
//! (at the column's reference x, so profiles are evenly spaced). The full
//! contours, with overhangs, are the cluster's atoms that have a lattice
//! neighbour outside the cluster, ordered from left to right by walking to
//! the nearest unvisited one.

use crate::connectivity::clusters;
use crate::error::{Error, Result};
use crate::integrate::State;
use crate::lattice::{BondState, Network};
use serde::Serialize;

/// Profiles and contours of both fracture surfaces.
#[derive(Clone, Debug, Serialize)]
pub struct Surfaces {
    /// Reference x of each column.
    pub x: Vec<f64>,
    /// Upper surface: lowest y of the top cluster per column.
    pub top: Vec<f64>,
    /// Lower surface: highest y of the bottom cluster per column.
    pub bottom: Vec<f64>,
    /// Ordered contour of the upper surface (x, y).
    pub top_contour: Vec<[f64; 2]>,
    /// Ordered contour of the lower surface.
    pub bottom_contour: Vec<[f64; 2]>,
}

/// Orders points into a chain: from the leftmost, always to the nearest
/// unvisited point.
pub fn order_chain(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    if pts.is_empty() {
        return pts;
    }
    let start = (0..pts.len())
        .min_by(|&a, &b| pts[a][0].total_cmp(&pts[b][0]))
        .expect("non-empty");
    pts.swap(0, start);
    for k in 1..pts.len() {
        let last = pts[k - 1];
        let next = (k..pts.len())
            .min_by(|&a, &b| {
                let da = (pts[a][0] - last[0]).powi(2) + (pts[a][1] - last[1]).powi(2);
                let db = (pts[b][0] - last[0]).powi(2) + (pts[b][1] - last[1]).powi(2);
                da.total_cmp(&db)
            })
            .expect("k < len");
        pts.swap(k, next);
    }
    pts
}

/// The fracture surfaces of a lattice whose clamps are no longer joined.
pub fn surfaces(net: &Network, state: &State) -> Result<Surfaces> {
    let lat = net.lattice.ok_or_else(|| {
        Error::Analysis("crack profiles need a triangular lattice (columns), not a general network".into())
    })?;
    let n = net.atoms();
    let mut uf = clusters(net);
    let (top_root, bottom_root) = (uf.find(n), uf.find(n + 1));
    if top_root == bottom_root {
        return Err(Error::Analysis(
            "the sample has not failed (an intact path still joins the clamps): there is no crack profile".into(),
        ));
    }
    let root: Vec<usize> = (0..n).map(|a| uf.find(a)).collect();
    let y = |a: usize| net.ref_y[a] + state.uy[a];
    let x = |a: usize| net.ref_x[a] + state.ux[a];
    let (mut top, mut bottom, mut xs) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..lat.nx {
        let col = (0..lat.ny).map(|r| lat.index(c, r));
        let t = col
            .clone()
            .filter(|&a| root[a] == top_root)
            .map(y)
            .fold(f64::INFINITY, f64::min);
        let b = col
            .filter(|&a| root[a] == bottom_root)
            .map(y)
            .fold(f64::NEG_INFINITY, f64::max);
        xs.push(lat.site(c, 0)[0]);
        top.push(t);
        bottom.push(b);
    }
    // Boundary atoms: a lattice neighbour (any bond slot that exists) outside the cluster.
    let mut on_edge = [vec![false; n], vec![false; n]];
    for b in 0..net.slots() {
        if net.bond_state[b] == BondState::Absent {
            continue;
        }
        let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
        for (k, r) in [top_root, bottom_root].into_iter().enumerate() {
            if (root[i] == r) != (root[j] == r) {
                let inside = if root[i] == r { i } else { j };
                on_edge[k][inside] = true;
            }
        }
    }
    let contour = |k: usize| order_chain((0..n).filter(|&a| on_edge[k][a]).map(|a| [x(a), y(a)]).collect());
    Ok(Surfaces {
        x: xs,
        top,
        bottom,
        top_contour: contour(0),
        bottom_contour: contour(1),
    })
}
