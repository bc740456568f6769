//! The notch: an equilateral triangle of atoms removed at the left border.
//!
//! Its base, of length `side` atom spacings, lies on the left border (x = 0)
//! centred on the mid-height of the sample, `y_c = (ny - 1)/2 + 1/4` (the
//! middle between the lowest and highest atoms, odd columns being shifted by
//! 1/2); its apex points along +x at `x = side sqrt(3)/2`. An atom at (x, y)
//! is removed when `|y - y_c| < side/2 - x/sqrt(3)`; with `y_c` on a quarter
//! no atom lies exactly on the edge, so the shape has no ties.

use super::{BondState, Network, Triangular};

/// Whether the site (x, y) lies inside the notch of the given side.
pub fn inside(x: f64, y: f64, side: f64, y_centre: f64) -> bool {
    (y - y_centre).abs() < 0.5 * side - x / 3f64.sqrt()
}

/// Mid-height of a lattice, the notch's axis.
pub fn centre(lat: &Triangular) -> f64 {
    (lat.ny - 1) as f64 / 2.0 + 0.25
}

/// Removes the atoms of a notch of `side` spacings and their bonds; returns
/// how many atoms were removed. `side = 0` means no notch.
pub fn carve(net: &mut Network, lat: &Triangular, side: usize) -> usize {
    if side == 0 {
        return 0;
    }
    let yc = centre(lat);
    let remove: Vec<bool> = (0..net.atoms())
        .map(|a| inside(net.ref_x[a], net.ref_y[a], side as f64, yc))
        .collect();
    net.remove_atoms(&remove, BondState::Notch);
    remove.iter().filter(|&&r| r).count()
}

/// Columns from the left border that the notch of `net` cuts into (the
/// notch's side: column c of a notch of side n holds n - c removed atoms);
/// 0 without a notch. Read from the network, as carved.
pub fn columns(net: &Network, lat: &Triangular) -> usize {
    use super::role;
    (0..lat.nx)
        .take_while(|&c| (0..lat.ny).any(|r| net.flags[lat.index(c, r)] & role::REMOVED != 0))
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::role;

    #[test]
    fn notch_is_a_triangle_pointing_along_x() {
        let lat = Triangular {
            nx: 64,
            ny: 41,
            periodic_x: false,
        };
        let mut net = lat.build(1);
        let removed = carve(&mut net, &lat, 20);
        // Column c holds the rows with |y - yc| < (20 - c)/2: 20 - c rows
        // (one fewer where the quarter offset cuts a row), so the count per
        // column falls by one per column and reaches 0 at the apex column 20.
        let per_column: Vec<usize> = (0..lat.nx)
            .map(|c| {
                (0..lat.ny)
                    .filter(|&r| net.flags[lat.index(c, r)] & role::REMOVED != 0)
                    .count()
            })
            .collect();
        assert_eq!(per_column[0], 20);
        assert_eq!(columns(&net, &lat), 20);
        // The analysis reads the side back from the network, for any side.
        for side in [1, 2, 5, 10, 33, 50] {
            let lat = Triangular {
                nx: 128,
                ny: 121,
                periodic_x: false,
            };
            let mut net = lat.build(1);
            carve(&mut net, &lat, side);
            assert_eq!(columns(&net, &lat), side, "side {side}");
        }
        for c in 0..20 {
            assert_eq!(per_column[c], 20 - c, "column {c}");
        }
        assert!(per_column[20..].iter().all(|&n| n == 0));
        assert_eq!(removed, (1..=20).sum::<usize>());
        // The removed rows are centred on mid-height.
        let rows: Vec<usize> = (0..lat.ny)
            .filter(|&r| net.flags[lat.index(0, r)] & role::REMOVED != 0)
            .collect();
        assert_eq!((rows[0], *rows.last().unwrap()), (11, 30));
        // No bond of a removed atom stays intact.
        for b in 0..net.slots() {
            let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
            if net.flags[i] & role::REMOVED != 0 || net.flags[j] & role::REMOVED != 0 {
                assert!(matches!(net.bond_state[b], BondState::Notch | BondState::Absent));
            }
        }
    }
}
