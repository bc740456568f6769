//! The fewest bonds whose loss parts the clamps: a minimum cut between the
//! top and the bottom clamp rows.
//!
//! Any crack that separates a sample breaks at least this many bonds, so it
//! is a floor under the broken-bond count of a failure (and, on a damaged
//! network, the number of bonds still holding it together). By Menger's
//! theorem it equals the largest number of bond-disjoint paths from clamp to
//! clamp: Dinic's maximum flow with a capacity of one per bond (grip bonds,
//! which never break, carry any flow), then the bonds leaving the atoms the
//! residual network reaches from the top clamp are the cut.

use crate::lattice::{role, BondState, Network};
use std::collections::VecDeque;

/// Which bonds a cut may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bonds {
    /// The intact bonds now.
    Intact,
    /// The bonds the sample was loaded with: intact or broken since.
    Loaded,
}

/// A minimum cut between the clamps.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MinCut {
    /// The bond slots of one minimum cut, ascending; empty when no path of
    /// bonds joins the clamps.
    pub bonds: Vec<usize>,
}

/// Capacity of a bond that never breaks: more than all the others together.
const UNCUTTABLE: i32 = i32::MAX / 4;

/// The flow network: the two clamps contracted to a source and a sink, each
/// bond an undirected edge, i.e. arcs `2k` and `2k + 1` both ways, each the
/// other's reverse.
struct FlowNet {
    source: usize,
    sink: usize,
    /// `start[u]..start[u + 1]` index `arcs` for the arcs leaving node `u`.
    start: Vec<usize>,
    arcs: Vec<u32>,
    head: Vec<u32>,
    cap: Vec<i32>,
    /// The bond slot of each edge.
    slot: Vec<usize>,
}

impl FlowNet {
    fn new(net: &Network, bonds: Bonds) -> FlowNet {
        let n = net.atoms();
        let (source, sink) = (n, n + 1);
        let node = |a: u32| {
            let f = net.flags[a as usize];
            if f & role::CLAMP_TOP != 0 {
                source
            } else if f & role::CLAMP_BOTTOM != 0 {
                sink
            } else {
                a as usize
            }
        };
        let counted = |s: BondState| s == BondState::Intact || (bonds == Bonds::Loaded && s == BondState::Broken);
        let (mut tail, mut head, mut cap, mut slot) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for b in 0..net.slots() {
            let (u, v) = (node(net.bond_i[b]), node(net.bond_j[b]));
            if u == v || !counted(net.bond_state[b]) {
                continue;
            }
            let c = if net.breakable(b) { 1 } else { UNCUTTABLE };
            tail.extend([u as u32, v as u32]);
            head.extend([v as u32, u as u32]);
            cap.extend([c, c]);
            slot.push(b);
        }
        let mut start = vec![0usize; n + 3];
        for &t in &tail {
            start[t as usize + 1] += 1;
        }
        for u in 0..n + 2 {
            start[u + 1] += start[u];
        }
        let mut fill = start.clone();
        let mut arcs = vec![0u32; tail.len()];
        for (a, &t) in tail.iter().enumerate() {
            arcs[fill[t as usize]] = a as u32;
            fill[t as usize] += 1;
        }
        FlowNet {
            source,
            sink,
            start,
            arcs,
            head,
            cap,
            slot,
        }
    }

    fn nodes(&self) -> usize {
        self.start.len() - 1
    }

    /// Breadth-first distances from the source over arcs with room left
    /// (`u32::MAX`: not reached).
    fn levels(&self) -> Vec<u32> {
        let mut level = vec![u32::MAX; self.nodes()];
        level[self.source] = 0;
        let mut queue = VecDeque::from([self.source]);
        while let Some(u) = queue.pop_front() {
            for &a in &self.arcs[self.start[u]..self.start[u + 1]] {
                let v = self.head[a as usize] as usize;
                if self.cap[a as usize] > 0 && level[v] == u32::MAX {
                    level[v] = level[u] + 1;
                    queue.push_back(v);
                }
            }
        }
        level
    }

    /// Pushes one unit along each of as many shortest paths as the level
    /// graph holds (a blocking flow), by a depth-first walk kept on a stack
    /// of arcs (paths run to thousands of atoms); returns the units pushed,
    /// stopping once they reach `limit`.
    fn blocking_flow(&mut self, level: &mut [u32], limit: usize) -> usize {
        let mut next = self.start[..self.nodes()].to_vec();
        let mut path: Vec<u32> = Vec::new();
        let mut pushed = 0;
        let mut u = self.source;
        loop {
            if u == self.sink {
                for &a in &path {
                    self.cap[a as usize] -= 1;
                    self.cap[(a ^ 1) as usize] += 1;
                }
                pushed += 1;
                if pushed >= limit {
                    return pushed;
                }
                path.clear();
                u = self.source;
                continue;
            }
            let mut step = None;
            while next[u] < self.start[u + 1] {
                let a = self.arcs[next[u]];
                let v = self.head[a as usize] as usize;
                if self.cap[a as usize] > 0 && level[v] == level[u] + 1 {
                    step = Some((a, v));
                    break;
                }
                next[u] += 1;
            }
            match step {
                Some((a, v)) => {
                    path.push(a);
                    u = v;
                }
                None if u == self.source => return pushed,
                None => {
                    // A dead end: off the level graph, and back one arc.
                    level[u] = u32::MAX;
                    let a = path
                        .pop()
                        .expect("a node other than the source has an arc into it on the path");
                    u = self.head[(a ^ 1) as usize] as usize;
                    next[u] += 1;
                }
            }
        }
    }
}

/// A minimum cut between the top and bottom clamps of `net` over `bonds`;
/// `None` when bonds that never break join the clamps (no cut exists).
pub fn min_cut(net: &Network, bonds: Bonds) -> Option<MinCut> {
    let mut g = FlowNet::new(net, bonds);
    let breakable = g.cap.iter().filter(|&&c| c == 1).count() / 2;
    let mut flow = 0;
    loop {
        let mut level = g.levels();
        if level[g.sink] == u32::MAX {
            break;
        }
        // More units than breakable bonds: a path of grip bonds alone.
        flow += g.blocking_flow(&mut level, breakable + 1 - flow);
        if flow > breakable {
            return None;
        }
    }
    let reached = g.levels();
    let side = |a: u32| reached[a as usize] != u32::MAX;
    let cut: Vec<usize> = (0..g.slot.len())
        .filter(|&k| side(g.head[2 * k + 1]) != side(g.head[2 * k]))
        .map(|k| g.slot[k])
        .collect();
    debug_assert_eq!(cut.len(), flow, "max-flow min-cut");
    Some(MinCut { bonds: cut })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::connectivity::spans;
    use crate::lattice::{notch, porosity, Triangular};

    fn cut_apart(net: &Network, bonds: &[usize]) -> Network {
        let mut cut = net.clone();
        for &b in bonds {
            cut.bond_state[b] = BondState::Broken;
        }
        cut
    }

    /// The smallest number of intact bonds whose loss parts the clamps, by
    /// trying every set of bonds of each size in turn (tiny networks only).
    fn brute_force(net: &Network) -> usize {
        let intact: Vec<usize> = (0..net.slots())
            .filter(|&b| net.bond_state[b] == BondState::Intact)
            .collect();
        fn parts(net: &Network, intact: &[usize], from: usize, left: usize, chosen: &mut Vec<usize>) -> bool {
            if left == 0 {
                return !spans(&cut_apart(net, chosen));
            }
            (from..intact.len()).any(|i| {
                chosen.push(intact[i]);
                let found = parts(net, intact, i + 1, left - 1, chosen);
                chosen.pop();
                found
            })
        }
        (0..=intact.len())
            .find(|&k| parts(net, &intact, 0, k, &mut Vec::new()))
            .expect("cutting every bond parts the clamps")
    }

    #[test]
    fn an_intact_strip_is_cut_across_a_row() {
        // Each row gap of an intact strip nx columns wide is crossed by nx
        // vertical bonds and nx - 1 diagonals (`connectivity`'s test cuts
        // them): no cut is smaller.
        let lat = Triangular {
            nx: 8,
            ny: 6,
            periodic_x: false,
        };
        let net = lat.build(1);
        let cut = min_cut(&net, Bonds::Intact).unwrap();
        assert_eq!(cut.bonds.len(), 2 * 8 - 1);
        assert!(!spans(&cut_apart(&net, &cut.bonds)));
    }

    #[test]
    fn the_cut_is_the_smallest_on_diluted_notched_networks() {
        let lat = Triangular {
            nx: 5,
            ny: 5,
            periodic_x: false,
        };
        let mut seen = std::collections::BTreeSet::new();
        for seed in 1..=12 {
            let mut net = lat.build(1);
            notch::carve(&mut net, &lat, 1);
            porosity::apply(&mut net, 0.2, seed);
            let cut = min_cut(&net, Bonds::Intact).unwrap();
            assert_eq!(cut.bonds.len(), brute_force(&net), "seed {seed}");
            assert!(!spans(&cut_apart(&net, &cut.bonds)), "seed {seed}");
            seen.insert(cut.bonds.len());
        }
        // The seeds give cuts of several sizes, so the check is not of one case.
        assert!(seen.len() >= 3, "{seen:?}");
    }

    #[test]
    fn broken_bonds_count_only_for_the_loaded_network() {
        let lat = Triangular {
            nx: 6,
            ny: 6,
            periodic_x: false,
        };
        let mut net = lat.build(1);
        let whole = min_cut(&net, Bonds::Intact).unwrap().bonds;
        let b = whole[0];
        net.bond_state[b] = BondState::Broken;
        assert_eq!(min_cut(&net, Bonds::Loaded).unwrap().bonds.len(), whole.len());
        assert_eq!(min_cut(&net, Bonds::Intact).unwrap().bonds.len(), whole.len() - 1);
        let apart = cut_apart(&net, &whole);
        assert_eq!(min_cut(&apart, Bonds::Intact).unwrap().bonds, Vec::<usize>::new());
    }

    #[test]
    fn grip_bonds_are_never_cut_and_a_grip_across_leaves_no_cut() {
        let lat = Triangular {
            nx: 6,
            ny: 8,
            periodic_x: false,
        };
        let mut net = lat.build(1);
        let plain = min_cut(&net, Bonds::Intact).unwrap().bonds.len();
        net.unbreakable = (0..net.slots())
            .map(|b| net.ref_y[net.bond_i[b] as usize] < 2.0)
            .collect();
        let cut = min_cut(&net, Bonds::Intact).unwrap();
        assert!(cut.bonds.iter().all(|&b| net.breakable(b)));
        assert_eq!(cut.bonds.len(), plain);
        net.unbreakable = vec![true; net.slots()];
        assert_eq!(min_cut(&net, Bonds::Intact), None);
    }
}
