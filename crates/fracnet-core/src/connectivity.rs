//! Whether an intact path of bonds still joins the top clamps to the bottom
//! ones: union-find over the intact bonds (path halving, union by size). Run
//! at strain steps only; O(bonds) each time.

use crate::lattice::{role, BondState, Network};

/// Disjoint sets over `n` elements.
#[derive(Clone, Debug)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons.
    pub fn new(n: usize) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    /// Representative of `a`'s set.
    pub fn find(&mut self, mut a: usize) -> usize {
        while self.parent[a] as usize != a {
            let p = self.parent[a] as usize;
            self.parent[a] = self.parent[p];
            a = self.parent[a] as usize;
        }
        a
    }

    /// Joins the sets of `a` and `b`.
    pub fn union(&mut self, a: usize, b: usize) {
        let (mut ra, mut rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        if self.size[ra] < self.size[rb] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb] = ra as u32;
        self.size[ra] += self.size[rb];
    }
}

/// Union-find of the atoms joined by intact bonds, with two extra nodes:
/// `n` joined to every top clamp and `n + 1` to every bottom clamp.
pub fn clusters(net: &Network) -> UnionFind {
    let n = net.atoms();
    let mut uf = UnionFind::new(n + 2);
    for (a, &f) in net.flags.iter().enumerate() {
        if f & role::CLAMP_TOP != 0 {
            uf.union(a, n);
        }
        if f & role::CLAMP_BOTTOM != 0 {
            uf.union(a, n + 1);
        }
    }
    for b in 0..net.slots() {
        if net.bond_state[b] == BondState::Intact {
            uf.union(net.bond_i[b] as usize, net.bond_j[b] as usize);
        }
    }
    uf
}

/// Whether an intact path joins the top and bottom clamps.
pub fn spans(net: &Network) -> bool {
    let n = net.atoms();
    let mut uf = clusters(net);
    uf.find(n) == uf.find(n + 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::Triangular;

    #[test]
    fn cutting_every_bond_across_a_row_separates_the_clamps() {
        let lat = Triangular {
            nx: 8,
            ny: 6,
            periodic_x: false,
        };
        let mut net = lat.build(1);
        assert!(spans(&net));
        // Bonds between rows 2 and 3: vertical (c,2)->(c,3) and the diagonals
        // whose ends sit on either side of y = 2.75.
        for b in 0..net.slots() {
            if net.bond_state[b] != BondState::Intact {
                continue;
            }
            let (yi, yj) = (net.ref_y[net.bond_i[b] as usize], net.ref_y[net.bond_j[b] as usize]);
            if (yi < 2.75) != (yj < 2.75) {
                net.bond_state[b] = BondState::Broken;
            }
        }
        assert!(!spans(&net));
    }
}
