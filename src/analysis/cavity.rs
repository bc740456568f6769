//! Cavities: connected sets of lattice triangles joined across missing or
//! broken bonds.
//!
//! Every atom (c, r) owns two triangles of the lattice: A = (a, (c, r+1),
//! (c+1, r+s1)) and B = (a, (c+1, r+s1), (c+1, r-s2)). Two triangles that
//! share a bond which is not intact (porous, notch or broken) belong to the
//! same cavity; a cavity is kept if it has at least `min_triangles`
//! triangles. Its contour is the ordered set of its vertices that also belong
//! to a triangle outside it. The main crack is the cavity that holds the
//! notch (or, without a notch, the largest); its tip is its rightmost point.
//!
//! [`Tracker`] follows cavities across snapshots: a cavity keeps the id of
//! the earlier cavity it overlaps most, and a cavity that overlaps several
//! earlier ones records their merger.

use super::mass;
use crate::connectivity::UnionFind;
use crate::error::{Error, Result};
use crate::integrate::State;
use crate::lattice::{BondState, Network, Triangular};
use fracnet_analysis::contour::order_chain;
use serde::Serialize;
use std::collections::HashMap;

/// The triangles of a lattice: vertices and the bond slots of their edges.
#[derive(Clone, Debug)]
pub struct Triangles {
    /// Vertex atoms.
    pub vertices: Vec<[u32; 3]>,
    /// Edge bond slots.
    pub edges: Vec<[u32; 3]>,
}

/// All triangles of `lat`.
pub fn triangles(lat: &Triangular) -> Triangles {
    let mut t = Triangles {
        vertices: Vec::new(),
        edges: Vec::new(),
    };
    for c in 0..lat.nx {
        let Some(cn) = lat.next_column(c) else { continue };
        let (s1, s2) = (Triangular::s1(c), Triangular::s2(c));
        for r in 0..lat.ny {
            let a = lat.index(c, r);
            if r + s1 >= lat.ny {
                continue;
            }
            let d1 = lat.index(cn, r + s1);
            if r + 1 < lat.ny {
                let up = lat.index(c, r + 1);
                t.vertices.push([a as u32, up as u32, d1 as u32]);
                t.edges.push([(3 * a) as u32, (3 * a + 1) as u32, (3 * up + 2) as u32]);
            }
            if r >= s2 {
                let d2 = lat.index(cn, r - s2);
                t.vertices.push([a as u32, d1 as u32, d2 as u32]);
                t.edges.push([(3 * a + 1) as u32, (3 * a + 2) as u32, (3 * d2) as u32]);
            }
        }
    }
    t
}

/// One cavity at one stage.
#[derive(Clone, Debug, Serialize)]
pub struct Cavity {
    /// Id, stable across stages under [`Tracker`].
    pub id: usize,
    /// Number of triangles.
    pub size: usize,
    /// Centroid of its triangles (current positions).
    pub centroid: [f64; 2],
    /// Whether this is the main crack.
    pub is_crack: bool,
    /// Distance from the centroid to the crack tip.
    pub distance_to_tip: f64,
    /// Average-mass dimension of the contour (when it has enough points).
    pub dimension: Option<f64>,
    /// Ordered contour.
    pub contour: Vec<[f64; 2]>,
    /// Triangle indices.
    #[serde(skip)]
    pub triangles: Vec<u32>,
}

/// The cavities of a lattice state, largest first, with the crack tip.
pub fn find(net: &Network, state: &State, min_triangles: usize) -> Result<(Vec<Cavity>, [f64; 2])> {
    let lat = net
        .lattice
        .ok_or_else(|| Error::Analysis("cavities need a triangular lattice".into()))?;
    let tri = triangles(&lat);
    let open = |b: u32| {
        matches!(
            net.bond_state[b as usize],
            BondState::Porous | BondState::Notch | BondState::Broken
        )
    };
    // Edge slot -> triangles that have it.
    let mut by_edge: HashMap<u32, Vec<u32>> = HashMap::new();
    for (k, e) in tri.edges.iter().enumerate() {
        for &b in e {
            if open(b) {
                by_edge.entry(b).or_default().push(k as u32);
            }
        }
    }
    let mut uf = UnionFind::new(tri.vertices.len());
    for list in by_edge.values() {
        for w in list.windows(2) {
            uf.union(w[0] as usize, w[1] as usize);
        }
    }
    let mut groups: HashMap<usize, Vec<u32>> = HashMap::new();
    for k in by_edge.values().flatten() {
        groups.entry(uf.find(*k as usize)).or_default().push(*k);
    }
    let pos = |a: u32| {
        [
            net.ref_x[a as usize] + state.ux[a as usize],
            net.ref_y[a as usize] + state.uy[a as usize],
        ]
    };
    let mut cavities: Vec<Cavity> = groups
        .into_values()
        .map(|mut ts| {
            ts.sort_unstable();
            ts.dedup();
            ts
        })
        .filter(|ts| ts.len() >= min_triangles)
        .map(|ts| {
            let mut inside = std::collections::HashSet::new();
            let mut sum = [0.0, 0.0];
            for &t in &ts {
                for &v in &tri.vertices[t as usize] {
                    inside.insert(v);
                    let p = pos(v);
                    sum[0] += p[0] / 3.0;
                    sum[1] += p[1] / 3.0;
                }
            }
            let centroid = [sum[0] / ts.len() as f64, sum[1] / ts.len() as f64];
            let is_crack = ts.iter().any(|&t| {
                tri.edges[t as usize]
                    .iter()
                    .any(|&b| net.bond_state[b as usize] == BondState::Notch)
            });
            Cavity {
                id: 0,
                size: ts.len(),
                centroid,
                is_crack,
                distance_to_tip: f64::NAN,
                dimension: None,
                contour: Vec::new(),
                triangles: ts,
            }
        })
        .collect();
    cavities.sort_by(|a, b| b.size.cmp(&a.size).then(a.triangles[0].cmp(&b.triangles[0])));
    if !cavities.iter().any(|c| c.is_crack) {
        if let Some(c) = cavities.first_mut() {
            c.is_crack = true;
        }
    }
    // Vertices of triangles outside each cavity: a vertex on the contour has one.
    let mut member: HashMap<u32, usize> = HashMap::new();
    for (k, c) in cavities.iter().enumerate() {
        for &t in &c.triangles {
            member.insert(t, k);
        }
    }
    let mut touches: Vec<std::collections::HashSet<u32>> = vec![Default::default(); cavities.len()];
    let mut touched_by_other = vec![false; net.atoms()];
    for (t, vs) in tri.vertices.iter().enumerate() {
        let m = member.get(&(t as u32)).copied();
        for &v in vs {
            match m {
                Some(k) => {
                    touches[k].insert(v);
                }
                None => touched_by_other[v as usize] = true,
            }
        }
    }
    let mut tip = [f64::NEG_INFINITY, 0.0];
    for (k, c) in cavities.iter_mut().enumerate() {
        let mut pts: Vec<(u32, [f64; 2])> = touches[k]
            .iter()
            .filter(|&&v| touched_by_other[v as usize])
            .map(|&v| (v, pos(v)))
            .collect();
        pts.sort_by_key(|p| p.0);
        c.contour = order_chain(pts.into_iter().map(|p| p.1).collect());
        if c.is_crack {
            for p in &c.contour {
                if p[0] > tip[0] {
                    tip = *p;
                }
            }
        }
    }
    for c in cavities.iter_mut() {
        c.distance_to_tip = (c.centroid[0] - tip[0]).hypot(c.centroid[1] - tip[1]);
        if c.contour.len() >= 30 {
            c.dimension = mass::estimate(&c.contour, None, None).ok().map(|m| m.dimension);
        }
    }
    Ok((cavities, tip))
}

/// A merger of cavities between two stages.
#[derive(Clone, Debug, Serialize)]
pub struct Merge {
    /// Stage at which the merged cavity is first seen.
    pub stage: usize,
    /// Id it keeps.
    pub into: usize,
    /// Ids of the earlier cavities it swallowed (including `into`).
    pub from: Vec<usize>,
}

/// Gives cavities stable ids across stages.
#[derive(Clone, Debug, Default)]
pub struct Tracker {
    next_id: usize,
    previous: HashMap<u32, usize>,
    /// Every merger seen.
    pub merges: Vec<Merge>,
}

impl Tracker {
    /// Assigns ids to the cavities of the next stage.
    pub fn assign(&mut self, stage: usize, cavities: &mut [Cavity]) {
        let mut taken = std::collections::HashSet::new();
        let mut now = HashMap::new();
        for c in cavities.iter_mut() {
            let mut overlap: HashMap<usize, usize> = HashMap::new();
            for t in &c.triangles {
                if let Some(&id) = self.previous.get(t) {
                    *overlap.entry(id).or_default() += 1;
                }
            }
            let mut ranked: Vec<(usize, usize)> = overlap.into_iter().collect();
            ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
            let keep = ranked.iter().map(|r| r.0).find(|id| !taken.contains(id));
            c.id = match keep {
                Some(id) => id,
                None => {
                    self.next_id += 1;
                    self.next_id - 1
                }
            };
            taken.insert(c.id);
            if ranked.len() > 1 {
                let mut from: Vec<usize> = ranked.iter().map(|r| r.0).collect();
                from.sort_unstable();
                self.merges.push(Merge {
                    stage,
                    into: c.id,
                    from,
                });
            }
            for &t in &c.triangles {
                now.insert(t, c.id);
            }
        }
        self.next_id = self.next_id.max(cavities.iter().map(|c| c.id + 1).max().unwrap_or(0));
        self.previous = now;
    }
}
