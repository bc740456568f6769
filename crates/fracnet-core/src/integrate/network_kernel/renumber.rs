//! The order the network kernel keeps its atoms in: slabs across the
//! network's long axis, half a mean bond length wide, each slab's atoms in
//! order along the short axis; the mobile atoms first and in whole blocks,
//! then the frozen ones. Every bond then joins atoms at most a few slabs
//! apart (on the paper lattice's data file 99% of the bonds within 850
//! places, against 9 200 along a Hilbert curve), so that the positions a
//! block reads of its neighbours were read a moment before and are still in
//! the cache. On the triangular lattice (columns sqrt(3)/2 apart) each
//! column is a slab of its own, its sites in order along it, so that the
//! atoms of a block see their neighbours at the same six offsets in places
//! (the columns are alike): the table's rows of one offset read them with
//! plain vector loads (`neighbour_table.rs`).
//!
//! [`Numbering::new`] with `by_bonds` sorts the mobile atoms by their number
//! of bonds within windows of [`WINDOW_BLOCKS`] blocks, so that a block's
//! atoms have about as many bonds and few slots of the table are padding:
//! the order for networks without such offsets (random ones). The order is
//! the kernel's alone: [`Numbering::load`] moves the state into it and the
//! kernel's `store` back into the network's own numbering, which every
//! output keeps.

use super::neighbour_table::tabled as bonds_tabled;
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

impl Numbering {
    /// The order of `net`'s atoms, `bonds[a]` being the table's bonds of
    /// atom `a`; sorted by bond count within windows where `by_bonds`.
    pub fn new(net: &Network, bonds: &[usize], by_bonds: bool) -> Numbering {
        let n = net.atoms();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for a in 0..n {
            x0 = x0.min(net.ref_x[a]);
            x1 = x1.max(net.ref_x[a]);
            y0 = y0.min(net.ref_y[a]);
            y1 = y1.max(net.ref_y[a]);
        }
        let (mut sum, mut count) = (0.0, 0usize);
        for b in (0..net.slots()).filter(|&b| bonds_tabled(net, b)) {
            sum += net.rest_length[b];
            count += 1;
        }
        let mean = if count > 0 && sum > 0.0 {
            sum / count as f64
        } else {
            1.0
        };
        let along_x = x1 - x0 >= y1 - y0;
        // Slab k holds the long coordinates [k - 1/4, k + 3/4) half-lengths
        // from the start: sites at whole half-lengths (a square lattice's
        // columns) sit inside their slabs, not on an edge rounding could
        // move them across.
        let key = |a: usize| {
            let (long, short) = if along_x {
                (net.ref_x[a] - x0, net.ref_y[a] - y0)
            } else {
                (net.ref_y[a] - y0, net.ref_x[a] - x0)
            };
            ((long / (0.5 * mean) + 0.25).floor() as i64, short)
        };
        let frozen = |a: usize| net.flags[a] & role::FROZEN != 0;
        let by_key = |a: &u32, b: &u32| {
            let (ka, kb) = (key(*a as usize), key(*b as usize));
            ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1)).then(a.cmp(b))
        };
        let mut mobile: Vec<u32> = (0..n as u32).filter(|&a| !frozen(a as usize)).collect();
        let mut still: Vec<u32> = (0..n as u32).filter(|&a| frozen(a as usize)).collect();
        mobile.sort_by(by_key);
        still.sort_by(by_key);
        if by_bonds {
            for w in mobile.chunks_mut(WINDOW_BLOCKS * BLOCK) {
                w.sort_by_key(|&a| std::cmp::Reverse(bonds[a as usize]));
            }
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
