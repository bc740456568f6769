//! The triangular lattice of the paper, with bonds found by index arithmetic.
//!
//! Atoms stand in columns along y: atom `(c, r)` (column `c` in `0..nx`, row
//! `r` in `0..ny`) has index `c * ny + r` and sits at
//! `x = c sqrt(3)/2`, `y = r + (c odd ? 1/2 : 0)`. Each atom owns three
//! forward bond slots, with id `3 * index + dir`:
//!
//! | dir | angle from x | partner |
//! |-----|--------------|---------|
//! | 0   | 90 deg       | `(c, r + 1)` |
//! | 1   | +30 deg      | `(c + 1, r + s1)`, `s1 = 1` if `c` is odd else 0 |
//! | 2   | -30 deg      | `(c + 1, r - s2)`, `s2 = 1` if `c` is even else 0 |
//!
//! A slot whose partner falls outside the lattice is [`BondState::Absent`].
//! With `periodic_x` the last column bonds to the first (nx must be even).

use super::{role, BondState, Network};
use crate::units::COLUMN_SPACING;

/// Rest vector of the three forward directions.
pub const DIRECTIONS: [[f64; 2]; 3] = [[0.0, 1.0], [COLUMN_SPACING, 0.5], [COLUMN_SPACING, -0.5]];

/// Shape of a triangular lattice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Triangular {
    /// Number of columns (along x).
    pub nx: usize,
    /// Number of atoms per column (along y).
    pub ny: usize,
    /// Whether column `nx - 1` bonds to column 0.
    pub periodic_x: bool,
}

impl Triangular {
    /// Atom index of `(c, r)`.
    #[inline]
    pub fn index(&self, c: usize, r: usize) -> usize {
        c * self.ny + r
    }

    /// Column and row of atom `a`.
    #[inline]
    pub fn column_row(&self, a: usize) -> (usize, usize) {
        (a / self.ny, a % self.ny)
    }

    /// Row offset of the +30 deg partner in the next column.
    #[inline]
    pub fn s1(c: usize) -> usize {
        c & 1
    }

    /// Row offset (downwards) of the -30 deg partner in the next column.
    #[inline]
    pub fn s2(c: usize) -> usize {
        1 - (c & 1)
    }

    /// The column after `c`, if it exists (wrapping when periodic).
    #[inline]
    pub fn next_column(&self, c: usize) -> Option<usize> {
        if c + 1 < self.nx {
            Some(c + 1)
        } else if self.periodic_x {
            Some(0)
        } else {
            None
        }
    }

    /// Partner atom of slot `dir` of atom `(c, r)`, if it exists.
    pub fn partner(&self, c: usize, r: usize, dir: usize) -> Option<usize> {
        match dir {
            0 => (r + 1 < self.ny).then(|| self.index(c, r + 1)),
            1 => {
                let c2 = self.next_column(c)?;
                let r2 = r + Self::s1(c);
                (r2 < self.ny).then(|| self.index(c2, r2))
            }
            2 => {
                let c2 = self.next_column(c)?;
                let r2 = r.checked_sub(Self::s2(c))?;
                Some(self.index(c2, r2))
            }
            _ => None,
        }
    }

    /// Reference position of atom `(c, r)`.
    pub fn site(&self, c: usize, r: usize) -> [f64; 2] {
        [c as f64 * COLUMN_SPACING, r as f64 + 0.5 * (c & 1) as f64]
    }

    /// Sample length for stress: `(nx - 1) sqrt(3)/2` with free sides (the
    /// distance between the border columns, SPEC section 4), `nx sqrt(3)/2`
    /// when periodic (the box length).
    pub fn length(&self) -> f64 {
        if self.periodic_x {
            self.nx as f64 * COLUMN_SPACING
        } else {
            (self.nx - 1) as f64 * COLUMN_SPACING
        }
    }

    /// Builds the perfect lattice: every slot with a partner is intact; rows 0
    /// and `ny - 1` are clamped; the `damped` outermost columns on each side
    /// (none when periodic) are damped.
    pub fn build(&self, damped: usize) -> Network {
        let (nx, ny) = (self.nx, self.ny);
        let n = nx * ny;
        let mut net = Network {
            ref_x: Vec::with_capacity(n),
            ref_y: Vec::with_capacity(n),
            flags: vec![0; n],
            bond_i: Vec::with_capacity(3 * n),
            bond_j: Vec::with_capacity(3 * n),
            bond_rest: Vec::with_capacity(3 * n),
            rest_length: vec![1.0; 3 * n],
            bond_state: Vec::with_capacity(3 * n),
            unbreakable: Vec::new(),
            lattice: Some(*self),
            length: self.length(),
            height: (ny - 1) as f64,
            periodic_x: self.periodic_x.then_some(nx as f64 * COLUMN_SPACING),
        };
        for c in 0..nx {
            let is_damped = !self.periodic_x && (c < damped || c + damped >= nx);
            for r in 0..ny {
                let [x, y] = self.site(c, r);
                net.ref_x.push(x);
                net.ref_y.push(y);
                let a = self.index(c, r);
                if r == 0 {
                    net.flags[a] |= role::CLAMP_BOTTOM;
                }
                if r == ny - 1 {
                    net.flags[a] |= role::CLAMP_TOP;
                }
                if is_damped {
                    net.flags[a] |= role::DAMPED;
                }
                for (dir, rest) in DIRECTIONS.iter().enumerate() {
                    net.bond_i.push(a as u32);
                    net.bond_rest.push(*rest);
                    match self.partner(c, r, dir) {
                        Some(j) => {
                            net.bond_j.push(j as u32);
                            net.bond_state.push(BondState::Intact);
                        }
                        None => {
                            net.bond_j.push(a as u32);
                            net.bond_state.push(BondState::Absent);
                        }
                    }
                }
            }
        }
        net
    }

    /// Damps the `rows` mobile rows next to each clamped row (rows 1..=rows
    /// and ny - 1 - rows..=ny - 2 of every column) of a network it built.
    pub fn damp_rows(&self, net: &mut Network, rows: usize) {
        let ny = self.ny;
        for c in 0..self.nx {
            for r in (1..ny - 1).filter(|&r| r <= rows || r + rows >= ny - 1) {
                net.flags[self.index(c, r)] |= role::DAMPED;
            }
        }
    }

    /// Grips: every bond whose two atoms lie in a clamped row or in the
    /// `rows` rows next to it is made unbreakable (and the porosity, drawn
    /// after this, spares it). The clamp's pull then reaches the sample
    /// through an intact band `rows` deep; 0 leaves every bond breakable.
    pub fn grip_rows(&self, net: &mut Network, rows: usize) {
        if rows == 0 {
            return;
        }
        let ny = self.ny;
        let in_grip = |a: u32| {
            let r = a as usize % ny;
            r <= rows || r + rows >= ny - 1
        };
        net.unbreakable = (0..net.slots())
            .map(|b| net.bond_state[b] != BondState::Absent && in_grip(net.bond_i[b]) && in_grip(net.bond_j[b]))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_partner_is_at_unit_distance() {
        let lat = Triangular {
            nx: 6,
            ny: 5,
            periodic_x: false,
        };
        let net = lat.build(1);
        for b in 0..net.slots() {
            if net.bond_state[b] == BondState::Absent {
                continue;
            }
            let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
            let dx = net.ref_x[j] - net.ref_x[i];
            let dy = net.ref_y[j] - net.ref_y[i];
            // The sites are exact multiples of sqrt(3)/2 and 1/2: 1e-15 is rounding.
            assert!(((dx * dx + dy * dy).sqrt() - 1.0).abs() < 1e-15, "bond {b}");
            assert!((dx - net.bond_rest[b][0]).abs() < 1e-15 && (dy - net.bond_rest[b][1]).abs() < 1e-15);
        }
        // Bulk atoms have 6 neighbours: 3 nx ny - (nx) vertical ends - 2 (ny) right
        // column - (nx - 1) missing diagonals at the top/bottom edges.
        let intact = net.count(BondState::Intact);
        assert_eq!(intact, 3 * 6 * 5 - 6 - 2 * 5 - 5);
    }

    #[test]
    fn periodic_lattice_is_six_fold_everywhere_but_the_clamped_edges() {
        let lat = Triangular {
            nx: 6,
            ny: 5,
            periodic_x: true,
        };
        let net = lat.build(1);
        let degree = net.bonds_per_atom(|s| s == BondState::Intact);
        for c in 0..6 {
            for r in 1..4 {
                assert_eq!(degree[lat.index(c, r)], 6, "atom ({c},{r})");
            }
        }
        assert_eq!(net.count_role(role::DAMPED), 0, "no damped border when periodic");
    }
}
