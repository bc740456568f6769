//! The two fracture surfaces of a failed sample.
//!
//! After failure the intact bonds split the atoms into clusters; the upper
//! surface belongs to the cluster of the top clamps, the lower one to that of
//! the bottom clamps. For each column, the single-valued profiles are the
//! lowest atom of the top cluster and the highest atom of the bottom cluster
//! (at the column's reference x, so profiles are evenly spaced). If a floppy
//! path of intact bonds still joins the clamps after the stress has fallen,
//! each column's widest gap between consecutive atoms marks the crack instead. The full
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
    /// How the surfaces were found: "clusters" (the clamps are no longer
    /// joined) or "gap" (a floppy path still joins them: in each column the
    /// crack is the widest gap between consecutive atoms).
    pub method: &'static str,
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

pub use fracnet_analysis::contour::order_chain;

/// The fracture surfaces of a lattice whose clamps are no longer joined.
pub fn surfaces(net: &Network, state: &State) -> Result<Surfaces> {
    let lat = net.lattice.ok_or_else(|| {
        Error::Analysis("crack profiles need a triangular lattice (columns), not a general network".into())
    })?;
    let n = net.atoms();
    let mut uf = clusters(net);
    let (mut top_root, mut bottom_root) = (uf.find(n), uf.find(n + 1));
    let (root, method): (Vec<usize>, &'static str) = if top_root != bottom_root {
        ((0..n).map(|a| uf.find(a)).collect(), "clusters")
    } else {
        // Labels no atom index can take.
        (top_root, bottom_root) = (usize::MAX - 1, usize::MAX - 2);
        (gap_sides(net, state, &lat, top_root, bottom_root)?, "gap")
    };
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
        method,
        x: xs,
        top,
        bottom,
        top_contour: contour(0),
        bottom_contour: contour(1),
    })
}

/// Labels every atom above the widest gap of its column `top`, below it
/// `bottom` (removed atoms, and atoms beyond the column's clamps, neither). Fails when a column's widest gap is not
/// wider than 1.25 spacings: then there is no open crack.
fn gap_sides(
    net: &Network,
    state: &State,
    lat: &crate::lattice::Triangular,
    top: usize,
    bottom: usize,
) -> Result<Vec<usize>> {
    let mut side = vec![usize::MAX; net.atoms()];
    for c in 0..lat.nx {
        // Atoms that flew off beyond the clamps are debris, not surface.
        let y_of = |a: usize| net.ref_y[a] + state.uy[a];
        let (lo, hi) = (y_of(lat.index(c, 0)) - 0.5, y_of(lat.index(c, lat.ny - 1)) + 0.5);
        let mut col: Vec<(f64, usize)> = (0..lat.ny)
            .map(|r| lat.index(c, r))
            .filter(|&a| net.flags[a] & crate::lattice::role::REMOVED == 0)
            .map(|a| (y_of(a), a))
            .filter(|&(y, _)| y >= lo && y <= hi)
            .collect();
        col.sort_by(|p, q| p.0.total_cmp(&q.0));
        let (k, gap) = col
            .windows(2)
            .enumerate()
            .map(|(k, w)| (k, w[1].0 - w[0].0))
            .fold((0, 0.0), |b, g| if g.1 > b.1 { g } else { b });
        if gap < 1.25 {
            return Err(Error::Analysis(format!(
                "no open crack: column {c} has no gap wider than 1.25 spacings (widest {gap:.2}), and an intact path still joins the clamps"
            )));
        }
        for (i, &(_, a)) in col.iter().enumerate() {
            side[a] = if i <= k { bottom } else { top };
        }
    }
    Ok(side)
}
