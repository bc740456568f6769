//! Bond breaking: the threshold, irreversibility, and the LAMMPS rule's one
//! bond per atom per step.

use fracnet::breaking::{select, BreakRule, Candidate, Scratch};
use fracnet::build::dynamics;
use fracnet::config::Config;
use fracnet::integrate::{lattice_kernel::LatticeKernel, reference::ReferenceKernel, Kernel, State};
use fracnet::lattice::{role, BondState, Network, Triangular};

mod common;
use common::simd;

/// A chain of `n` atoms along x with unit bonds; the first atom is a bottom
/// clamp and the last a top clamp (so it is a valid network).
fn chain(n: usize) -> Network {
    let mut net = Network {
        ref_x: (0..n).map(|i| i as f64).collect(),
        ref_y: vec![0.0; n],
        flags: vec![0; n],
        bond_i: (0..n as u32 - 1).collect(),
        bond_j: (1..n as u32).collect(),
        bond_rest: vec![[1.0, 0.0]; n - 1],
        rest_length: vec![1.0; n - 1],
        bond_state: vec![BondState::Intact; n - 1],
        unbreakable: Vec::new(),
        lattice: None,
        length: 1.0,
        height: 1.0,
        periodic_x: None,
    };
    net.flags[0] = role::CLAMP_BOTTOM;
    net.flags[n - 1] = role::CLAMP_TOP;
    net
}

fn dyn_with(rule: BreakRule) -> fracnet::integrate::Dynamics {
    let mut d = dynamics(&Config::scene("quick").unwrap(), &chain(2));
    d.rule = rule;
    d.gamma = 0.0;
    d
}

#[test]
fn a_bond_breaks_just_above_the_threshold_and_never_below() {
    for rule in [BreakRule::All, BreakRule::Lammps] {
        for (stretch, breaks) in [
            (1.1 - 1e-12, false),
            (1.1 + 1e-12, true),
            (1.0999, false),
            (1.1001, true),
        ] {
            let mut net = chain(2);
            let mut s = State::at_rest(2);
            s.ux[1] = stretch - 1.0; // bond length = stretch
            let d = dyn_with(rule);
            let mut k = ReferenceKernel::new(&net);
            // Both atoms are clamps: the step moves nothing and checks the bond.
            let r = k.step(&mut net, &mut s, &d, d.dt, false);
            assert_eq!(!r.broken.is_empty(), breaks, "rule {rule:?}, length {stretch}");
            assert_eq!(net.bond_state[0] == BondState::Broken, breaks);
        }
    }
}

#[test]
fn broken_bonds_never_reform_and_exert_no_force() {
    let lat = Triangular {
        nx: 8,
        ny: 6,
        periodic_x: false,
    };
    let mut net = lat.build(1);
    let mut s = State::at_rest(net.atoms());
    let a = lat.index(3, 2);
    s.uy[a] = 0.2; // the vertical bond (3,2)-(3,3) is 0.8, (3,1)-(3,2) is 1.2
    let d = dyn_with(BreakRule::All);
    let mut k = LatticeKernel::new(&net, 1, fracnet::integrate::Precision::F64, simd()).unwrap();
    let r = k.step(&mut net, &mut s, &d, d.dt, false);
    assert!(r.broken.contains(&((3 * lat.index(3, 1)) as u32)), "{:?}", r.broken);
    // Bring the atom back: the bond stays broken, and the dynamics is
    // bit for bit that of a lattice that never had the bond.
    let b = 3 * lat.index(3, 1);
    let mut never = net.clone();
    never.bond_state[b] = BondState::Porous;
    let mut k_never = LatticeKernel::new(&never, 1, fracnet::integrate::Precision::F64, simd()).unwrap();
    s = State::at_rest(net.atoms());
    s.uy[a] = 0.05;
    let mut s_never = s.clone();
    for _ in 0..200 {
        let r = k.step(&mut net, &mut s, &d, d.dt, false);
        assert!(r.broken.is_empty());
        k_never.step(&mut never, &mut s_never, &d, d.dt, false);
    }
    assert_eq!(net.bond_state[b], BondState::Broken);
    assert_eq!(s, s_never, "a broken bond still acts");
    // The lattice did move: the comparison is not one of two idle lattices.
    assert!(s.ux.iter().any(|&u| u != 0.0));
}

#[test]
fn lammps_rule_breaks_one_bond_per_atom_per_step_on_a_stretched_chain() {
    // A uniformly stretched chain: every bond over threshold, all tied.
    let n = 9;
    let mut net = chain(n);
    let mut s = State::at_rest(n);
    for a in 0..n {
        s.ux[a] = 0.25 * a as f64; // every bond exactly 1.25 long: exact ties
    }
    for a in 0..n {
        net.flags[a] = role::CLAMP_BOTTOM; // hold everything still
    }
    let d = dyn_with(BreakRule::Lammps);
    let mut k = ReferenceKernel::new(&net);
    let mut steps = 0;
    let mut per_step = Vec::new();
    while net.count(BondState::Intact) > 0 {
        let r = k.step(&mut net, &mut s, &d, d.dt, false);
        // No atom loses two bonds in one step.
        let mut seen = std::collections::HashSet::new();
        for &b in &r.broken {
            assert!(
                seen.insert(net.bond_i[b as usize]) && seen.insert(net.bond_j[b as usize]),
                "atom lost two bonds"
            );
        }
        per_step.push(r.broken.clone());
        steps += 1;
        assert!(steps < 10);
    }
    // Ties go to the first bond in id order: atom k picks bond k - 1, so only
    // bond 0 is mutual (atom 0 has no other); the chain unzips one bond per step.
    let expected: Vec<Vec<u32>> = (0..n as u32 - 1).map(|b| vec![b]).collect();
    assert_eq!(per_step, expected);
    // The paper's rule breaks them all at once.
    let mut net = chain(n);
    let r = ReferenceKernel::new(&net).step(&mut net, &mut s.clone(), &dyn_with(BreakRule::All), 0.01, false);
    assert_eq!(r.broken.len(), n - 1);
}

#[test]
fn lammps_rule_prefers_the_longest_candidate() {
    let mut net = chain(4);
    let mut c = vec![
        Candidate { bond: 0, r2: 1.3 },
        Candidate { bond: 1, r2: 1.5 },
        Candidate { bond: 2, r2: 1.4 },
    ];
    let broken: Vec<u32> = select(&mut net, &mut c, BreakRule::Lammps, &mut Scratch::default())
        .iter()
        .map(|c| c.bond)
        .collect();
    // Atom 1 and atom 2 both pick bond 1 (longest); atom 3's only bond 2 is
    // not picked by atom 2, atom 0's bond 0 not by atom 1.
    assert_eq!(broken, vec![1]);
}
