//! The bonds as the network kernel reads them: for each block of
//! [`BLOCK`] atoms (in the kernel's order, see `renumber.rs`), rows of
//! `BLOCK` slots, each lane holding one bond of its atom (the neighbour's
//! place, the rest vector seen from the atom, the rest length, the state).
//! Every bond is in the table twice, once per mobile atom, with opposite
//! rest vectors: the force on an atom is the sum over its own lanes, written
//! by no other atom, so blocks run on any thread without atomics, and a
//! row's lanes are vector instructions. Each lane takes its atom's bonds in
//! increasing bond id, row after row, so an atom's force is summed in the
//! order of the reference kernel's (`reference.rs`); lanes without a bond
//! in a row are padding (not live: no force, whatever their arithmetic).
//!
//! Rows are built greedily, block by block. Where at least
//! [`MIN_OFFSET_LANES`] lanes' next bonds reach their neighbours at the
//! same offset `d` in places, or the lanes' next bonds reach them at no
//! more than [`GATHER_ROWS`] offsets in all (the few bonds a block's lanes
//! have left where it spans two columns of a lattice), the bonds of the most
//! common offset make a row **of one offset**: its neighbours' positions are
//! the `BLOCK` places from `base + d`, read with plain vector loads;
//! otherwise the row takes every lane's next bond and gathers the
//! neighbours' positions ([`GATHER`]). A row whose bonds share
//! one rest vector (bit for bit) stores it once. On a lattice (its data
//! file) in the kernel's order almost every row is of one offset and one
//! rest vector, so a row reads its atoms' positions, their neighbours' and
//! two bit masks (its intact lanes, and those that may break: [`Table::live`],
//! [`Table::brk`]); a random network's rows
//! gather and carry a rest vector a slot. One rest length serves all bonds where they share it
//! ([`RestLength::All`]), else each slot carries its own.

use super::renumber::Numbering;
use super::{Real, BLOCK};
use crate::lattice::{role, BondState, Network};

/// A row whose lanes meet their neighbours at different offsets.
pub(super) const GATHER: i32 = i32::MIN;
/// Fewest lanes of one offset that make a row of it: a row costs its
/// arithmetic on all `BLOCK` lanes, so one of few lanes is worth less than
/// the gathers it saves (measured: see docs/network_kernel.md).
pub(super) const MIN_OFFSET_LANES: usize = 8;
/// What a gathering row costs in rows of one offset: the next bonds of a
/// block's lanes at no more than this many offsets in all are served by
/// rows of one offset, however few lanes each has (on the paper lattice's
/// data file, f64 on AVX-512, a gathering row took about four times a row
/// of one offset; see docs/network_kernel.md).
pub(super) const GATHER_ROWS: usize = 4;
/// No slot: a bond's end on a frozen atom, which has no row in the table.
pub(super) const NO_SLOT: u32 = u32::MAX;

/// The slots of the mobile atoms' bonds, block by block.
#[derive(Clone, Debug)]
pub(super) struct Table<T> {
    /// First row of each block, and the rows of all blocks at the end.
    pub block_row: Vec<u32>,
    /// Per row: the offset `d` of its neighbours in places (lane `l` of a
    /// block at place `base` meets place `base + l + d`), or [`GATHER`].
    pub row_offset: Vec<i32>,
    /// Kernel place of the slot's neighbour.
    pub nbr: Vec<u32>,
    /// Rest vectors from the slots' atoms to their neighbours, x: one per
    /// row where every bond of the row has the same ([`Table::rest_of`]),
    /// else one per slot.
    pub ex: Vec<T>,
    /// Rest vectors, y.
    pub ey: Vec<T>,
    /// Per row: where its rest vectors start in `ex`, `ey`, and whether it
    /// has one for all its lanes.
    pub row_rest: Vec<(u32, bool)>,
    /// The rest lengths.
    pub r0: RestLength<T>,
    /// Per row, the lanes whose bond is intact, a bit a lane (clear: broken,
    /// or padding).
    pub live: Vec<u32>,
    /// Per row, the lanes whose bond is intact and may break (not a grip).
    pub brk: Vec<u32>,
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
    tabled_state(net.bond_state[b])
}

/// Whether a bond in state `s` has a place in the kernel.
fn tabled_state(s: BondState) -> bool {
    matches!(s, BondState::Intact | BondState::Broken)
}

/// The bonds of each atom in the table, for the order's sort.
pub(super) fn bond_counts(net: &Network) -> Vec<usize> {
    net.bonds_per_atom(tabled_state)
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
        let places = num.places() as i64;
        // Each block's rows: the end of each lane's atom on each row, and
        // the row's offset where every lane of it meets its neighbour at
        // the same distance in places.
        let mut rows: Vec<Vec<Option<End>>> = Vec::new();
        let mut row_offset = Vec::new();
        let mut block_row = Vec::with_capacity(blocks + 1);
        for blk in 0..blocks {
            block_row.push(rows.len() as u32);
            let base = (blk * BLOCK) as i64;
            let atoms = &num.order[blk * BLOCK..(blk + 1) * BLOCK];
            let lane_ends: Vec<&[End]> = (0..BLOCK)
                .map(|lane| match atoms[lane] {
                    super::renumber::PADDING => &[][..],
                    a => ends(a),
                })
                .collect();
            let offset = |lane: usize, e: &End| i64::from(num.rank[e.1 as usize]) - (base + lane as i64);
            let mut next = [0usize; BLOCK];
            loop {
                // The offset most lanes' next bonds share (the smallest of equals).
                let mut count: Vec<(i64, usize)> = Vec::new();
                for lane in 0..BLOCK {
                    if let Some(e) = lane_ends[lane].get(next[lane]) {
                        let d = offset(lane, e);
                        match count.iter_mut().find(|c| c.0 == d) {
                            Some(c) => c.1 += 1,
                            None => count.push((d, 1)),
                        }
                    }
                }
                let Some(&(d, n)) = count.iter().max_by(|a, b| a.1.cmp(&b.1).then(b.0.cmp(&a.0))) else {
                    break;
                };
                // A row of one offset loads `BLOCK` places from `base + d`.
                let fits = base + d >= 0 && base + d + BLOCK as i64 <= places;
                let row: Vec<Option<End>> = if (n >= MIN_OFFSET_LANES || count.len() <= GATHER_ROWS) && fits {
                    row_offset.push(d as i32);
                    (0..BLOCK)
                        .map(|lane| match lane_ends[lane].get(next[lane]) {
                            Some(e) if offset(lane, e) == d => {
                                next[lane] += 1;
                                Some(*e)
                            }
                            _ => None,
                        })
                        .collect()
                } else {
                    row_offset.push(GATHER);
                    (0..BLOCK)
                        .map(|lane| {
                            let e = lane_ends[lane].get(next[lane]).copied();
                            next[lane] += usize::from(e.is_some());
                            e
                        })
                        .collect()
                };
                rows.push(row);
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
        let mut t = Table::<T> {
            block_row,
            row_offset,
            nbr,
            ex: Vec::new(),
            ey: Vec::new(),
            row_rest: Vec::with_capacity(rows.len()),
            r0: match one_length {
                Some(bits) if shared_length => RestLength::All(T::of(f64::from_bits(bits))),
                None => RestLength::All(T::ONE),
                Some(_) => RestLength::Slots(r0),
            },
            live: vec![0; slots / BLOCK],
            brk: vec![0; slots / BLOCK],
            bond,
            slots_of,
        };
        // One rest vector for a row whose bonds all have the same.
        for k in 0..rows.len() {
            let lanes = k * BLOCK..(k + 1) * BLOCK;
            let mut present = lanes.clone().filter(|&s| t.bond[s] != u32::MAX);
            let first = present.next().map(|s| (ex[s].wide().to_bits(), ey[s].wide().to_bits()));
            let uniform = present.all(|s| Some((ex[s].wide().to_bits(), ey[s].wide().to_bits())) == first);
            t.row_rest.push((t.ex.len() as u32, uniform));
            if uniform {
                let s = lanes.clone().find(|&s| t.bond[s] != u32::MAX).unwrap_or(lanes.start);
                t.ex.push(ex[s]);
                t.ey.push(ey[s]);
            } else {
                t.ex.extend_from_slice(&ex[lanes.clone()]);
                t.ey.extend_from_slice(&ey[lanes]);
            }
        }
        t.sync(net);
        t
    }

    /// The rest vector of slot `s`.
    #[inline]
    pub fn rest_of(&self, s: usize) -> (T, T) {
        let (at, uniform) = self.row_rest[s / BLOCK];
        let i = at as usize + if uniform { 0 } else { s % BLOCK };
        (self.ex[i], self.ey[i])
    }

    /// The rest length of slot `s`.
    #[inline]
    pub fn rest_length(&self, s: usize) -> T {
        match &self.r0 {
            RestLength::All(r0) => *r0,
            RestLength::Slots(r0) => r0[s],
        }
    }

    /// The share of the bonds' slots that lie in rows of one offset.
    pub fn offset_share(&self) -> f64 {
        let (mut on, mut all) = (0usize, 0usize);
        for (k, &d) in self.row_offset.iter().enumerate() {
            let n = self.bond[k * BLOCK..(k + 1) * BLOCK]
                .iter()
                .filter(|&&b| b != u32::MAX)
                .count();
            all += n;
            if d != GATHER {
                on += n;
            }
        }
        if all == 0 {
            0.0
        } else {
            on as f64 / all as f64
        }
    }

    /// Blocks of the table.
    pub fn blocks(&self) -> usize {
        self.block_row.len() - 1
    }

    /// Re-reads every slot's state from `net`.
    pub fn sync(&mut self, net: &Network) {
        self.live.fill(0);
        self.brk.fill(0);
        for (s, &b) in self.bond.iter().enumerate() {
            if b != u32::MAX && net.bond_state[b as usize] == BondState::Intact {
                let bit = 1u32 << (s % BLOCK);
                self.live[s / BLOCK] |= bit;
                if net.breakable(b as usize) {
                    self.brk[s / BLOCK] |= bit;
                }
            }
        }
    }

    /// Whether the bond of slot `s` is intact and may break.
    #[inline]
    pub fn breakable(&self, s: usize) -> bool {
        (self.brk[s / BLOCK] >> (s % BLOCK)) & 1 != 0
    }

    /// Clears the slots of the broken bonds `ids`.
    pub fn cut(&mut self, ids: &[u32]) {
        for &b in ids {
            for s in self.slots_of[b as usize] {
                if s != NO_SLOT {
                    let s = s as usize;
                    let off = !(1u32 << (s % BLOCK));
                    self.live[s / BLOCK] &= off;
                    self.brk[s / BLOCK] &= off;
                }
            }
        }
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
