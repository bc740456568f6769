//! A network that is not a lattice: the Delaunay triangulation of random
//! points in the paper's strip (`fracnet network random`), written as a
//! LAMMPS data file that `fracnet run --lattice` runs on the network kernel.
//!
//! The strip is the triangular lattice's of the same `nx` x `ny`: width
//! (nx - 1) sqrt(3)/2, height ny - 1. Its clamps are two rows of sites one
//! spacing apart on y = 0 (bottom, atom type 3) and y = ny - 1 (top, type
//! 4); between them as many points as the lattice has atoms left,
//! uniformly at random with a hard core (no two points nearer than
//! [`HARD_CORE`] spacings: random sequential addition, so that no bond is
//! vanishingly short), at least half a spacing from the clamp rows. The
//! points within one column spacing of a side are damped (type 2). The
//! notch is the lattice's: the points inside its triangle are removed, and
//! so is every edge whose midpoint lies in it (the triangulation spans the
//! hole) or longer than [`LONGEST`] (slivers along the hull). Every bond's
//! rest length is its initial length, so the network starts at rest: bonds
//! of many lengths and directions, atoms of 3 to 9 or more neighbours.

use crate::error::{Error, Result};
use crate::lattice::{notch, role, BondState, Network};
use crate::units::COLUMN_SPACING;
use rand::{RngExt, SeedableRng};

/// Smallest distance between two points, in lattice spacings.
pub const HARD_CORE: f64 = 0.4;
/// Longest edge kept, in spacings.
pub const LONGEST: f64 = 2.5;

/// What `fracnet network random` builds.
#[derive(Clone, Copy, Debug)]
pub struct RandomStrip {
    /// Columns of the lattice of the same strip.
    pub nx: usize,
    /// Rows of the same.
    pub ny: usize,
    /// Notch side, in spacings (0: none).
    pub notch: usize,
    /// Seed of the points.
    pub seed: u64,
}

impl RandomStrip {
    /// The network.
    pub fn build(&self) -> Result<Network> {
        if self.nx < 4 || self.ny < 4 {
            return Err(Error::invalid(
                "--nx/--ny",
                format!("{} x {}", self.nx, self.ny),
                "a random strip needs at least 4 x 4",
            ));
        }
        let (width, height) = ((self.nx - 1) as f64 * COLUMN_SPACING, (self.ny - 1) as f64);
        let mut rng = rand_pcg::Pcg64::seed_from_u64(self.seed);
        let mut points: Vec<(f64, f64, u8)> = Vec::new();
        let row = width.floor() as usize;
        for k in 0..=row {
            points.push((k as f64 * width / row as f64, 0.0, role::CLAMP_BOTTOM));
            points.push((k as f64 * width / row as f64, height, role::CLAMP_TOP));
        }
        // Random sequential addition on a grid of cells one hard core wide.
        let cell = HARD_CORE;
        let (cx, cy) = ((width / cell).ceil() as usize + 1, (height / cell).ceil() as usize + 1);
        let mut grid: Vec<Vec<usize>> = vec![Vec::new(); cx * cy];
        let at = |x: f64, y: f64| ((x / cell) as usize).min(cx - 1) + cx * ((y / cell) as usize).min(cy - 1);
        for (i, p) in points.iter().enumerate() {
            grid[at(p.0, p.1)].push(i);
        }
        let wanted = self.nx * self.ny;
        let mut tries = 0usize;
        while points.len() < wanted && tries < 200 * wanted {
            tries += 1;
            let x = rng.random_range(0.0..width);
            let y = rng.random_range(0.5..height - 0.5);
            let (ix, iy) = ((x / cell) as usize, (y / cell) as usize);
            let near = (iy.saturating_sub(1)..=(iy + 1).min(cy - 1))
                .flat_map(|j| (ix.saturating_sub(1)..=(ix + 1).min(cx - 1)).map(move |i| i + cx * j))
                .flat_map(|c| grid[c].iter())
                .any(|&q| {
                    let (dx, dy) = (points[q].0 - x, points[q].1 - y);
                    dx * dx + dy * dy < HARD_CORE * HARD_CORE
                });
            if near {
                continue;
            }
            let flags = if x < COLUMN_SPACING || x > width - COLUMN_SPACING {
                role::DAMPED
            } else {
                0
            };
            grid[at(x, y)].push(points.len());
            points.push((x, y, flags));
        }
        let centre = height / 2.0 + 0.25;
        let side = self.notch as f64;
        points.retain(|p| p.2 & role::CLAMPED != 0 || !notch::inside(p.0, p.1, side, centre));
        let tri = delaunator::triangulate(
            &points
                .iter()
                .map(|p| delaunator::Point { x: p.0, y: p.1 })
                .collect::<Vec<_>>(),
        );
        let mut net = Network {
            ref_x: points.iter().map(|p| p.0).collect(),
            ref_y: points.iter().map(|p| p.1).collect(),
            flags: points.iter().map(|p| p.2).collect(),
            bond_i: Vec::new(),
            bond_j: Vec::new(),
            bond_rest: Vec::new(),
            rest_length: Vec::new(),
            bond_state: Vec::new(),
            unbreakable: Vec::new(),
            lattice: None,
            length: width,
            height,
            periodic_x: None,
        };
        for e in 0..tri.triangles.len() {
            let twin = tri.halfedges[e];
            if twin != delaunator::EMPTY && twin < e {
                continue; // the edge was taken from its twin
            }
            let (a, b) = (tri.triangles[e], tri.triangles[delaunator::next_halfedge(e)]);
            let (i, j) = (a.min(b), a.max(b));
            let (dx, dy) = (net.ref_x[j] - net.ref_x[i], net.ref_y[j] - net.ref_y[i]);
            let len = (dx * dx + dy * dy).sqrt();
            let (mx, my) = (net.ref_x[i] + 0.5 * dx, net.ref_y[i] + 0.5 * dy);
            if len > LONGEST || notch::inside(mx, my, side, centre) {
                continue;
            }
            net.bond_i.push(i as u32);
            net.bond_j.push(j as u32);
            net.bond_rest.push([dx, dy]);
            net.rest_length.push(len);
            net.bond_state.push(BondState::Intact);
        }
        // Bonds in the order of their first atom, then their second.
        let mut order: Vec<usize> = (0..net.slots()).collect();
        order.sort_by_key(|&b| (net.bond_i[b], net.bond_j[b]));
        net.bond_i = order.iter().map(|&b| net.bond_i[b]).collect();
        net.bond_j = order.iter().map(|&b| net.bond_j[b]).collect();
        net.bond_rest = order.iter().map(|&b| net.bond_rest[b]).collect();
        net.rest_length = order.iter().map(|&b| net.rest_length[b]).collect();
        Ok(net)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_strip_is_a_connected_network_of_many_lengths_and_neighbour_counts() {
        let net = RandomStrip {
            nx: 40,
            ny: 30,
            notch: 8,
            seed: 3,
        }
        .build()
        .unwrap();
        assert!(crate::connectivity::spans(&net), "the clamps must be joined");
        let mut degree = vec![0usize; net.atoms()];
        for b in 0..net.slots() {
            degree[net.bond_i[b] as usize] += 1;
            degree[net.bond_j[b] as usize] += 1;
        }
        let interior: Vec<usize> = (0..net.atoms())
            .filter(|&a| net.flags[a] == 0)
            .map(|a| degree[a])
            .collect();
        let (lo, hi) = (interior.iter().min().unwrap(), interior.iter().max().unwrap());
        // A Delaunay triangulation of random points: its interior atoms have
        // 6 neighbours on average, 3 or 4 at the fewest, 9 or more at the most.
        assert!(*lo <= 4 && *hi >= 9, "neighbours {lo}..{hi}");
        let mean = interior.iter().sum::<usize>() as f64 / interior.len() as f64;
        assert!((5.5..6.5).contains(&mean), "mean neighbours {mean}");
        let (short, long) = net
            .rest_length
            .iter()
            .fold((f64::MAX, 0.0f64), |(s, l), &r| (s.min(r), l.max(r)));
        assert!(
            short >= HARD_CORE && long <= LONGEST && long > 1.5 * short,
            "{short}..{long}"
        );
        // The notch took its points: none inside its triangle.
        let centre = net.height / 2.0 + 0.25;
        assert!((0..net.atoms()).all(|a| !notch::inside(net.ref_x[a], net.ref_y[a], 8.0, centre)));
    }
}
