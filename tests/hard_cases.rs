//! Hard cases, each with the behaviour it must have: tiny lattices, one MD
//! step per strain step, a single strain step, avalanches, atoms that lose
//! every bond, networks near and past rigidity percolation.

use approx::assert_abs_diff_eq;
use fracnet::config::{Config, Solver};
use fracnet::lattice::{role, BondState};
use fracnet::protocol::StrainMode;
use fracnet::simulation::Simulation;

fn small(edit: impl Fn(&mut Config)) -> Config {
    let mut c = Config::scene("quick").unwrap();
    // Clamp jumps, no damped rows: the loading this test is sized for (not
    // the `quick` scene's affine steps).
    c.strain.mode = StrainMode::Boundary;
    c.lattice.damped_rows = 0;
    c.lattice.nx = 32;
    c.lattice.ny = 16;
    c.lattice.notch = 4;
    c.strain.steps_between = 500;
    c.strain.increment = 0.002;
    c.strain.max_strain = 0.02;
    edit(&mut c);
    c
}

fn finite(sim: &Simulation) -> bool {
    sim.rows()
        .iter()
        .all(|r| r.stress_sum.is_finite() && r.stress_sum_mean.is_finite() && r.kinetic_energy.is_finite())
        && sim.state().ux.iter().chain(&sim.state().uy).all(|u| u.is_finite())
}

#[test]
fn a_two_column_lattice_runs_to_the_end() {
    let cfg = small(|c| {
        c.lattice.nx = 2;
        c.lattice.notch = 0;
    });
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    sim.run_to_end(|_| {}).unwrap();
    assert!(!sim.rows().is_empty() && finite(&sim));
}

#[test]
fn a_notch_as_large_as_the_sample_is_refused() {
    let cfg = small(|c| c.lattice.notch = 20);
    let err = fracnet::build::simulation(&cfg).err().expect("refused").to_string();
    assert!(err.contains("lattice.notch"), "{err}");
}

#[test]
fn one_md_step_per_strain_step_runs() {
    // N = 1: the half kick and the measurement only; the window is that step.
    let cfg = small(|c| c.strain.steps_between = 1);
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    sim.run_to_end(|_| {}).unwrap();
    assert_eq!(sim.rows().len(), 10);
    assert_eq!(sim.state().step, 10);
    assert!(finite(&sim));
}

#[test]
fn a_max_strain_below_one_increment_runs_one_strain_step() {
    let cfg = small(|c| c.strain.max_strain = 0.0005);
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    sim.run_to_end(|_| {}).unwrap();
    assert_eq!(sim.rows().len(), 1);
    assert_eq!(
        sim.outcome(fracnet::build::fit_range(&cfg)).unwrap().stop_reason,
        fracnet::failure::StopReason::MaxStrain
    );
}

#[test]
fn an_avalanche_breaks_hundreds_of_bonds_in_one_step_and_stays_finite() {
    // Affine steps of de = 0.05 (half the breaking stretch at once): the
    // second one breaks bonds all over the lattice.
    let cfg = small(|c| {
        c.strain.mode = StrainMode::Affine;
        c.strain.increment = 0.05;
        c.strain.max_strain = 0.15;
        c.strain.stop_stress_fraction = 0.0;
    });
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    sim.run_to_end(|_| {}).unwrap();
    let most = sim.rows().iter().map(|r| r.broken_step).max().unwrap();
    assert!(most > 100, "largest avalanche {most} bonds");
    assert!(finite(&sim));
}

#[test]
fn near_and_past_rigidity_the_static_modulus_falls_toward_zero_and_says_so() {
    // Unnotched 48 x 24, quasi-static: stiffness from the first strain step.
    let modulus = |c: f64| {
        let cfg = small(|k| {
            k.lattice.nx = 48;
            k.lattice.ny = 24;
            k.lattice.notch = 0;
            k.lattice.porosity = c;
            k.dynamics.solver = Solver::QuasiStatic;
            k.strain.increment = 1e-4;
            k.strain.max_strain = 1e-4;
        });
        let mut sim = fracnet::build::simulation(&cfg).unwrap();
        sim.run_to_end(|_| {}).unwrap();
        (
            sim.outcome(fracnet::build::fit_range(&cfg)).unwrap().initial_stiffness,
            sim.unconverged(),
        )
    };
    let (k0, u0) = modulus(0.0);
    let (k3, _) = modulus(0.3);
    let (k36, u36) = modulus(0.36);
    // Intact: 2.5 in the sum convention (SPEC 2.5026 for 128 x 48); porous
    // c = 0.3: a few tenths; past c_r = 0.3398 the network is floppy and a
    // finite lattice keeps only a small, size-dependent residue.
    assert_abs_diff_eq!(k0, 2.5, epsilon = 0.1);
    assert!(k3 < 0.5 * k0 && k3 > 0.0, "c = 0.3: {k3}");
    // Measured: 2.514, 0.247, 0.0025.
    assert!(k36 < 0.05 * k3, "c = 0.36: {k36} against {k3} at c = 0.3");
    // The minimiser reaches its force tolerance on both (the count of those
    // that do not goes to summary.json).
    assert_eq!((u0, u36), (0, 0), "unconverged minimisations");
}

#[test]
fn an_atom_that_loses_every_bond_flies_at_constant_speed() {
    let cfg = small(|c| {
        c.strain.max_strain = 0.002;
        c.dynamics.threads = 1;
    });
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    let lat = sim.net().lattice.unwrap();
    let a = lat.index(16, 8);
    let mut bond_state = sim.net().bond_state.clone();
    for b in 0..sim.net().slots() {
        if (sim.net().bond_i[b] as usize == a || sim.net().bond_j[b] as usize == a)
            && bond_state[b] == BondState::Intact
        {
            bond_state[b] = BondState::Broken;
        }
    }
    let mut state = sim.state().clone();
    state.vx[a] = 0.3;
    state.vy[a] = -0.2;
    let progress = sim.progress();
    sim.resume(&bond_state, state, progress).unwrap();
    let row = sim.strain_step().unwrap();
    // No force, no damping (an interior atom): x = N dt v, to rounding of 500 additions.
    let t = 500.0 * 0.01;
    assert_abs_diff_eq!(sim.state().ux[a], 0.3 * t, epsilon = 1e-12);
    assert!((sim.state().uy[a] + 0.2 * t).abs() < 1e-12, "{}", sim.state().uy[a]);
    assert!(row.kinetic_energy.is_finite() && row.kinetic_energy >= 0.5 * (0.09 + 0.04));
    assert!(sim.net().flags[a] & role::FROZEN == 0);
}

#[test]
fn a_porosity_past_connectivity_is_refused() {
    let cfg = small(|c| c.lattice.porosity = 0.7);
    let err = fracnet::build::simulation(&cfg).err().expect("refused").to_string();
    assert!(err.contains("no path of intact bonds"), "{err}");
}

/// A network that is not a lattice: its time step is cleared by the bond
/// bound `sqrt(2 alpha n_max)` where it lies far below it (no power
/// iteration), and refused by the power iteration just past `2 / omega_max`.
#[test]
fn a_random_network_s_time_step_is_cleared_by_its_bond_bound_and_refused_past_its_frequency() {
    let net = fracnet::random_network::RandomStrip {
        nx: 30,
        ny: 16,
        notch: 4,
        seed: 5,
    }
    .build()
    .unwrap();
    let cfg = Config::scene("quick").unwrap();
    let d = fracnet::build::dynamics(&cfg, &net);
    let omega = fracnet::quasistatic::omega_max(&net, &d.spring);
    let bound = fracnet::quasistatic::omega_bound(&net, &d.spring);
    // The bound is proven (see `omega_bound`) and the power iteration
    // approaches omega_max from below, so no tolerance is needed.
    assert!(
        omega > 0.0 && omega <= bound,
        "omega_max {omega} against its bound {bound}"
    );
    let at =
        |dt: f64| fracnet::simulation::check_stability(&net, &fracnet::integrate::Dynamics { dt, ..d }, Solver::Md);
    assert!(
        cfg.dynamics.dt < 2.0 / bound,
        "the scene's dt is cleared by the bound alone"
    );
    assert!(at(cfg.dynamics.dt).is_ok());
    // 0.1% either side of the limit: the power iteration's 400 steps
    // converge to far better than that (it is 2.444 against 2.449 for the
    // clamped lattice, whose spectrum is denser at its top).
    let err = at(2.0 / omega * 1.001).unwrap_err().to_string();
    assert!(err.contains("stability limit"), "{err}");
    assert!(
        2.0 / omega * 0.999 >= 2.0 / bound,
        "the case below takes the power iteration"
    );
    assert!(at(2.0 / omega * 0.999).is_ok());
}
