//! The order the network kernel keeps its atoms in: along a Hilbert curve
//! through the reference sites (atoms near in space near in memory, so
//! that the positions a block of atoms reads of its neighbours share cache
//! lines), the mobile atoms first and in whole blocks, then the frozen ones.
//! Within windows of [`WINDOW_BLOCKS`] blocks the mobile atoms are sorted by
//! their number of bonds, so that a block's atoms have about as many bonds
//! and few slots of the table are padding. The order is the kernel's
//! alone: [`Numbering::load`] moves the state into it and the kernel's
//! `store` back into the network's own numbering, which every output keeps.

use super::BLOCK;
use crate::lattice::{role, Network};

/// Blocks per window of the sort by bond count: wide enough to find atoms
/// of equal count, narrow enough that a block's atoms stay neighbours.
pub(super) const WINDOW_BLOCKS: usize = 16;

/// Marks a padding place: an atom of no bonds that never moves.
pub(super) const PADDING: u32 = u32::MAX;

/// The kernel's order of the atoms.
#[derive(Clone, Debug)]
pub(super) struct Numbering {
    /// Network atom at each kernel place ([`PADDING`] for padding).
    pub order: Vec<u32>,
    /// Kernel place of each network atom.
    pub rank: Vec<u32>,
    /// Places of mobile atoms (and padding): a whole number of blocks.
    pub mobile: usize,
}

/// Index of (x, y) along the Hilbert curve of a 2^`bits` square grid.
fn hilbert_index(bits: u32, mut x: u64, mut y: u64) -> u64 {
    let n = 1u64 << bits;
    let mut d = 0;
    let mut s = n / 2;
    while s > 0 {
        let rx = u64::from(x & s != 0);
        let ry = u64::from(y & s != 0);
        d += s * s * ((3 * rx) ^ ry);
        // Rotate the quadrant so that the curve inside it runs as at the top level.
        if ry == 0 {
            if rx == 1 {
                x = n - 1 - x;
                y = n - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s /= 2;
    }
    d
}

impl Numbering {
    /// The order of `net`'s atoms, `bonds[a]` being the table's bonds of atom `a`.
    pub fn new(net: &Network, bonds: &[usize]) -> Numbering {
        const BITS: u32 = 16;
        let n = net.atoms();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for a in 0..n {
            x0 = x0.min(net.ref_x[a]);
            x1 = x1.max(net.ref_x[a]);
            y0 = y0.min(net.ref_y[a]);
            y1 = y1.max(net.ref_y[a]);
        }
        // One scale for both axes, so that the curve's cells are squares.
        let span = (x1 - x0).max(y1 - y0).max(f64::MIN_POSITIVE);
        let cells = ((1u64 << BITS) - 1) as f64;
        let key = |a: usize| {
            let q = |v: f64, v0: f64| (((v - v0) / span * cells).round() as u64).min((1 << BITS) - 1);
            hilbert_index(BITS, q(net.ref_x[a], x0), q(net.ref_y[a], y0))
        };
        let frozen = |a: usize| net.flags[a] & role::FROZEN != 0;
        let mut mobile: Vec<u32> = (0..n as u32).filter(|&a| !frozen(a as usize)).collect();
        let mut still: Vec<u32> = (0..n as u32).filter(|&a| frozen(a as usize)).collect();
        mobile.sort_by_key(|&a| (key(a as usize), a));
        still.sort_by_key(|&a| (key(a as usize), a));
        for w in mobile.chunks_mut(WINDOW_BLOCKS * BLOCK) {
            w.sort_by_key(|&a| std::cmp::Reverse(bonds[a as usize]));
        }
        let padded = mobile.len().next_multiple_of(BLOCK);
        let mut order = mobile;
        order.resize(padded, PADDING);
        order.extend(still);
        let mut rank = vec![0u32; n];
        for (p, &a) in order.iter().enumerate() {
            if a != PADDING {
                rank[a as usize] = p as u32;
            }
        }
        Numbering {
            order,
            rank,
            mobile: padded,
        }
    }

    /// Kernel places, padding included.
    pub fn places(&self) -> usize {
        self.order.len()
    }

    /// `dst[p] = of(src[order[p]])`, zero on padding.
    pub fn load<T: Copy>(&self, src: &[f64], dst: &mut Vec<T>, zero: T, of: impl Fn(f64) -> T) {
        dst.clear();
        dst.extend(
            self.order
                .iter()
                .map(|&a| if a == PADDING { zero } else { of(src[a as usize]) }),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hilbert_curve_visits_every_cell_once_and_steps_to_a_neighbour() {
        let bits = 4;
        let side = 1u64 << bits;
        let mut at = vec![(0, 0); (side * side) as usize];
        let mut seen = vec![false; at.len()];
        for x in 0..side {
            for y in 0..side {
                let d = hilbert_index(bits, x, y) as usize;
                assert!(!seen[d], "cell index {d} twice");
                seen[d] = true;
                at[d] = (x as i64, y as i64);
            }
        }
        for w in at.windows(2) {
            let step = (w[0].0 - w[1].0).abs() + (w[0].1 - w[1].1).abs();
            assert_eq!(step, 1, "{:?} to {:?} is not one cell", w[0], w[1]);
        }
    }
}
