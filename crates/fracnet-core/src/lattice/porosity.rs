//! Porosity: a fraction `c` of the bonds removed at random before loading.
//!
//! Three readings of the paper's "fraction of initially missing bonds"
//! ([`PorosityKind`]): bonds removed one by one (the default, [`apply`]),
//! atoms removed with their bonds ([`apply_sites`]: "cavities nucleate from
//! missing atoms"), or discs of missing bonds ([`apply_pores`]: "regions of
//! the sample where bonds are missing"); each removes the same fraction c of
//! the bonds. The clamp rows keep their atoms and bonds in all three.
//!
//! Each intact bond is removed independently with probability `c`, drawing
//! one uniform number per bond slot in slot order from a PCG-64 (`Pcg64Mcg`)
//! stream seeded by the run's seed. The generator is named and portable, so
//! the same seed gives the same network on every platform and crate version.
//! The removed fraction therefore fluctuates around `c` with standard
//! deviation sqrt(c (1 - c) / bonds).
//!
//! Thresholds worth knowing: connectivity percolation of bond-diluted
//! triangular lattices at c_p = 0.653, rigidity percolation at c_r = 0.3398.

use super::{BondState, Network};

/// Rigidity percolation of the bond-diluted triangular lattice of central
/// springs: past this porosity a large network carries no load.
pub const RIGIDITY_THRESHOLD: f64 = 0.3398;
use rand::{RngExt, SeedableRng};

/// Stream offset so that porosity and other random draws of a run never share numbers.
const POROSITY_STREAM: u64 = 0x504f_524f_5349_5459; // "POROSITY"

/// What "missing bonds" means (`lattice.porosity_kind`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum PorosityKind {
    /// Each bond removed independently with probability c.
    #[default]
    Bonds,
    /// Atoms removed at random, with their bonds, until c of the bonds are gone.
    Sites,
    /// Discs of radius `lattice.pore_radius` at random centres: the bonds
    /// whose midpoints lie inside are removed, until c of the bonds are gone.
    Pores,
}

impl PorosityKind {
    /// The name used in configuration files.
    pub fn name(self) -> &'static str {
        match self {
            PorosityKind::Bonds => "bonds",
            PorosityKind::Sites => "sites",
            PorosityKind::Pores => "pores",
        }
    }
}

/// Removes a fraction `c` of the intact bonds of `net` by `kind`; returns
/// how many were removed.
pub fn apply_kind(net: &mut Network, kind: PorosityKind, c: f64, pore_radius: f64, seed: u64) -> usize {
    match kind {
        PorosityKind::Bonds => apply(net, c, seed),
        PorosityKind::Sites => apply_sites(net, c, seed),
        PorosityKind::Pores => apply_pores(net, c, pore_radius, seed),
    }
}

/// Whether bond `b` may be taken by the porosity: intact, not a grip bond,
/// and not joining two clamped atoms.
fn removable(net: &Network, b: usize) -> bool {
    use super::role;
    let clamped = |a: u32| net.flags[a as usize] & role::CLAMPED != 0;
    net.bond_state[b] == BondState::Intact && net.breakable(b) && !(clamped(net.bond_i[b]) && clamped(net.bond_j[b]))
}

/// The number of bonds a fraction `c` of the removable ones makes.
fn target(net: &Network, c: f64) -> usize {
    let n = (0..net.slots()).filter(|&b| removable(net, b)).count();
    (c * n as f64).round() as usize
}

/// Removes atoms at random (never a clamp), each with its intact bonds,
/// until `c` of the removable bonds are gone (the last atom may overshoot by
/// at most its six bonds); returns the bonds removed. The atoms are drawn in
/// the order of a seeded shuffle (PCG-64, its own stream).
pub fn apply_sites(net: &mut Network, c: f64, seed: u64) -> usize {
    use super::role;
    use rand::seq::SliceRandom;
    if c <= 0.0 {
        return 0;
    }
    let want = target(net, c);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed ^ SITES_STREAM);
    let mut order: Vec<usize> = (0..net.atoms())
        .filter(|&a| net.flags[a] & (role::CLAMPED | role::REMOVED) == 0)
        .collect();
    order.shuffle(&mut rng);
    let mut bonds_of: Vec<Vec<u32>> = vec![Vec::new(); net.atoms()];
    for b in 0..net.slots() {
        if removable(net, b) {
            bonds_of[net.bond_i[b] as usize].push(b as u32);
            bonds_of[net.bond_j[b] as usize].push(b as u32);
        }
    }
    let mut removed = 0;
    let mut gone = vec![false; net.atoms()];
    for a in order {
        if removed >= want {
            break;
        }
        // An atom whose bonds are all grip or clamp bonds stays.
        if bonds_of[a].is_empty() {
            continue;
        }
        gone[a] = true;
        for &b in &bonds_of[a] {
            if net.bond_state[b as usize] == BondState::Intact {
                net.bond_state[b as usize] = BondState::Porous;
                removed += 1;
            }
        }
    }
    for (a, &g) in gone.iter().enumerate() {
        if g {
            net.flags[a] = role::REMOVED;
        }
    }
    removed
}

/// Removes discs of bonds: centres drawn uniformly over the sample's
/// reference box, every removable bond whose midpoint lies within `radius`
/// of a centre removed (discs may overlap), until `c` of the removable bonds
/// are gone (the last disc may overshoot); returns the bonds removed.
pub fn apply_pores(net: &mut Network, c: f64, radius: f64, seed: u64) -> usize {
    use rand::RngExt as _;
    if c <= 0.0 {
        return 0;
    }
    let want = target(net, c);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed ^ PORES_STREAM);
    let (xmax, ymax) = net
        .ref_x
        .iter()
        .zip(&net.ref_y)
        .fold((0.0f64, 0.0f64), |(x, y), (a, b)| (x.max(*a), y.max(*b)));
    // Bonds by their midpoint's cell of a grid of side `radius`.
    let side = radius.max(0.5);
    let (gx, gy) = ((xmax / side) as usize + 1, (ymax / side) as usize + 1);
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); gx * gy];
    let mid = |b: usize| {
        let i = net.bond_i[b] as usize;
        (
            net.ref_x[i] + 0.5 * net.bond_rest[b][0],
            net.ref_y[i] + 0.5 * net.bond_rest[b][1],
        )
    };
    for b in 0..net.slots() {
        if removable(net, b) {
            let (x, y) = mid(b);
            let (cx, cy) = (((x / side) as usize).min(gx - 1), ((y / side) as usize).min(gy - 1));
            grid[cy * gx + cx].push(b as u32);
        }
    }
    let mut removed = 0;
    let reach = (radius / side).ceil() as isize;
    while removed < want {
        let (x0, y0): (f64, f64) = (rng.random::<f64>() * xmax, rng.random::<f64>() * ymax);
        let (cx, cy) = ((x0 / side) as isize, (y0 / side) as isize);
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let (x, y) = (cx + dx, cy + dy);
                if x < 0 || y < 0 || x >= gx as isize || y >= gy as isize {
                    continue;
                }
                for &b in &grid[y as usize * gx + x as usize] {
                    let b = b as usize;
                    let (mx, my) = mid(b);
                    if net.bond_state[b] == BondState::Intact
                        && (mx - x0).powi(2) + (my - y0).powi(2) <= radius * radius
                    {
                        net.bond_state[b] = BondState::Porous;
                        removed += 1;
                    }
                }
            }
        }
    }
    removed
}

/// Stream offsets of the other two readings.
const SITES_STREAM: u64 = 0x5349_5445_5300_0001;
const PORES_STREAM: u64 = 0x504f_5245_5300_0002;

/// Removes each intact bond with probability `c`; returns how many were removed.
pub fn apply(net: &mut Network, c: f64, seed: u64) -> usize {
    if c <= 0.0 {
        return 0;
    }
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed ^ POROSITY_STREAM);
    let mut removed = 0;
    for (b, state) in net.bond_state.iter_mut().enumerate() {
        // Grip bonds stay (and take no draw, so that without grips the
        // network is the one drawn before they existed).
        if *state != BondState::Intact || net.unbreakable.get(b).is_some_and(|&u| u) {
            continue;
        }
        let u: f64 = rng.random();
        if u < c {
            *state = BondState::Porous;
            removed += 1;
        }
    }
    removed
}
