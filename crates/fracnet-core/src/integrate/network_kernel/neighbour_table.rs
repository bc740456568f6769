//! The bonds as the network kernel reads them: for each block of
//! [`BLOCK`] atoms (in the kernel's order, see `renumber.rs`), rows of
//! `BLOCK` slots, row k holding the k-th bond of every atom of the block
//! (its neighbour's place, its rest vector seen from the atom, its rest
//! length, its state). Every bond is in the table twice, once per mobile
//! atom, with opposite rest vectors: the force on an atom is the sum over
//! its own row entries, written by no other atom, so blocks run on any
//! thread without atomics, and a row's lanes are one vector instruction.
//! An atom's bonds lie in increasing bond id, so its force is summed in the
//! order of the reference kernel's (`reference.rs`). A block has as many
//! rows as its atom of most bonds; the slots an atom does not fill are
//! padding (state 0: no force, whatever its arithmetic; the atom's own place).
//!
//! One rest length serves all bonds where they share it
//! ([`RestLength::All`]: a lattice's data file), else each slot carries its
//! own. (The rest vectors could be gathered as differences of the sites'
//! reference positions, a slot then 5 bytes: measured on the paper
//! lattice's data file, AMD EPYC Zen 5, AVX-512, that is 2.15 ms a step
//! against 1.43 with the vectors in the slots: the two more gathers cost
//! more than the bytes they save.)

use super::renumber::Numbering;
use super::{Real, BLOCK};
use crate::lattice::{role, BondState, Network};

/// Slot state bit: the bond is intact.
pub(super) const INTACT: u8 = 1;
/// Slot state bit: the bond may break (not a grip).
pub(super) const BREAKABLE: u8 = 2;
/// No slot: a bond's end on a frozen atom, which has no row in the table.
pub(super) const NO_SLOT: u32 = u32::MAX;

/// The slots of the mobile atoms' bonds, block by block.
#[derive(Clone, Debug)]
pub(super) struct Table<T> {
    /// First row of each block, and the rows of all blocks at the end.
    pub block_row: Vec<u32>,
    /// Kernel place of the slot's neighbour.
    pub nbr: Vec<u32>,
    /// Rest vector from the slot's atom to its neighbour, x.
    pub ex: Vec<T>,
    /// Rest vector, y.
    pub ey: Vec<T>,
    /// The rest lengths.
    pub r0: RestLength<T>,
    /// [`INTACT`] | [`BREAKABLE`] bits (0: broken, or padding).
    pub state: Vec<u8>,
    /// Bond id of the slot (`u32::MAX` for padding).
    pub bond: Vec<u32>,
    /// The two slots of each bond (of its first atom, of its second), or
    /// [`NO_SLOT`] for an end on a frozen atom.
    pub slots_of: Vec<[u32; 2]>,
}

/// A slot's rest length.
#[derive(Clone, Debug)]
pub(super) enum RestLength<T> {
    /// One for every bond.
    All(T),
    /// Per slot.
    Slots(Vec<T>),
}

/// Whether bond `b` of `net` has a place in the kernel: it exists, and is
/// intact or broken (a removed bond never comes back).
pub(super) fn tabled(net: &Network, b: usize) -> bool {
    matches!(net.bond_state[b], BondState::Intact | BondState::Broken)
}

/// The bonds of each atom in the table, for the order's sort.
pub(super) fn bond_counts(net: &Network) -> Vec<usize> {
    let mut count = vec![0; net.atoms()];
    for b in (0..net.slots()).filter(|&b| tabled(net, b)) {
        count[net.bond_i[b] as usize] += 1;
        count[net.bond_j[b] as usize] += 1;
    }
    count
}

/// A bond seen from one of its atoms: (bond, the other atom, whether the
/// rest vector is reversed).
type End = (u32, u32, bool);

impl<T: Real> Table<T> {
    /// The table of `net`'s bonds in the order `num`.
    pub fn new(net: &Network, num: &Numbering) -> Self {
        let n = net.atoms();
        // Bonds of each atom, in bond id order.
        let mut start = vec![0usize; n + 1];
        for b in (0..net.slots()).filter(|&b| tabled(net, b)) {
            start[net.bond_i[b] as usize + 1] += 1;
            start[net.bond_j[b] as usize + 1] += 1;
        }
        for a in 0..n {
            start[a + 1] += start[a];
        }
        let mut fill = start.clone();
        let mut list: Vec<End> = vec![(0, 0, false); start[n]];
        for b in (0..net.slots()).filter(|&b| tabled(net, b)) {
            let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
            list[fill[i]] = (b as u32, j as u32, false);
            fill[i] += 1;
            list[fill[j]] = (b as u32, i as u32, true);
            fill[j] += 1;
        }
        let ends = |a: u32| &list[start[a as usize]..start[a as usize + 1]];
        let blocks = num.mobile / BLOCK;
        // Each block's rows: the ends of each lane's atom on each row.
        let mut rows: Vec<Vec<Option<End>>> = Vec::new();
        let mut block_row = Vec::with_capacity(blocks + 1);
        for blk in 0..blocks {
            block_row.push(rows.len() as u32);
            let atoms = &num.order[blk * BLOCK..(blk + 1) * BLOCK];
            let lane_ends = |lane: usize| match atoms[lane] {
                super::renumber::PADDING => &[][..],
                a => ends(a),
            };
            let most = (0..BLOCK).map(|l| lane_ends(l).len()).max().unwrap_or(0);
            for k in 0..most {
                rows.push((0..BLOCK).map(|l| lane_ends(l).get(k).copied()).collect());
            }
        }
        block_row.push(rows.len() as u32);
        let slots = rows.len() * BLOCK;
        let (mut ex, mut ey, mut r0) = (vec![T::ZERO; slots], vec![T::ZERO; slots], vec![T::ONE; slots]);
        let mut nbr = vec![0u32; slots];
        let mut bond = vec![u32::MAX; slots];
        let mut slots_of = vec![[NO_SLOT; 2]; net.slots()];
        let mut one_length = None::<u64>;
        let mut shared_length = true;
        for blk in 0..blocks {
            for k in block_row[blk] as usize..block_row[blk + 1] as usize {
                for lane in 0..BLOCK {
                    let (s, me) = (k * BLOCK + lane, blk * BLOCK + lane);
                    nbr[s] = me as u32;
                    let Some((b, other, reverse)) = rows[k][lane] else {
                        continue;
                    };
                    let there = num.rank[other as usize] as usize;
                    nbr[s] = there as u32;
                    let [x, y] = net.bond_rest[b as usize];
                    let (x, y) = if reverse { (-x, -y) } else { (x, y) };
                    let len = net.rest_length[b as usize];
                    shared_length &= *one_length.get_or_insert(len.to_bits()) == len.to_bits();
                    ex[s] = T::of(x);
                    ey[s] = T::of(y);
                    r0[s] = T::of(len);
                    bond[s] = b;
                    slots_of[b as usize][usize::from(reverse)] = s as u32;
                }
            }
        }
        let mut t = Table {
            block_row,
            nbr,
            ex,
            ey,
            r0: match one_length {
                Some(bits) if shared_length => RestLength::All(T::of(f64::from_bits(bits))),
                None => RestLength::All(T::ONE),
                Some(_) => RestLength::Slots(r0),
            },
            state: vec![0; slots],
            bond,
            slots_of,
        };
        t.sync(net);
        t
    }

    /// The rest length of slot `s`.
    #[inline]
    pub fn rest_length(&self, s: usize) -> T {
        match &self.r0 {
            RestLength::All(r0) => *r0,
            RestLength::Slots(r0) => r0[s],
        }
    }

    /// Blocks of the table.
    pub fn blocks(&self) -> usize {
        self.block_row.len() - 1
    }

    /// Re-reads every slot's state from `net`.
    pub fn sync(&mut self, net: &Network) {
        for (st, &b) in self.state.iter_mut().zip(&self.bond) {
            *st = match b {
                u32::MAX => 0,
                b => slot_state(net, b as usize),
            };
        }
    }

    /// Clears the slots of the broken bonds `ids`.
    pub fn cut(&mut self, ids: &[u32]) {
        for &b in ids {
            for s in self.slots_of[b as usize] {
                if s != NO_SLOT {
                    self.state[s as usize] = 0;
                }
            }
        }
    }
}

/// The slot state of bond `b`.
pub(super) fn slot_state(net: &Network, b: usize) -> u8 {
    match net.bond_state[b] {
        BondState::Intact if net.breakable(b) => INTACT | BREAKABLE,
        BondState::Intact => INTACT,
        _ => 0,
    }
}

/// Which way a frozen atom moves: 0 not at all, 1 with the bottom clamp, 2 with the top one.
pub(super) fn clamp_of(flags: u8) -> u8 {
    if flags & role::REMOVED != 0 {
        0
    } else if flags & role::CLAMP_BOTTOM != 0 {
        1
    } else if flags & role::CLAMP_TOP != 0 {
        2
    } else {
        0
    }
}
