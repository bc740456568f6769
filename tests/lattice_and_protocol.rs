//! The network a scene builds (porosity statistics, seeds) and the loading
//! protocol (clamps move only by strain steps), and bit-for-bit
//! reproducibility.

use approx::assert_relative_eq;
use fracnet::build::network as build_network;
use fracnet::config::Config;
use fracnet::integrate::Precision;
use fracnet::lattice::{porosity, role, BondState, Triangular};
use fracnet::protocol::StrainMode;

#[test]
fn porosity_removes_the_asked_fraction_within_statistical_bounds() {
    let lat = Triangular {
        nx: 200,
        ny: 100,
        periodic_x: false,
    };
    for (c, seed) in [(0.1, 1), (0.3, 2), (0.5, 3)] {
        let mut net = lat.build(1);
        let bonds = net.count(BondState::Intact) as f64;
        let removed = porosity::apply(&mut net, c, seed) as f64;
        let sigma = (c * (1.0 - c) / bonds).sqrt();
        // Binomial: 4 standard deviations, a 6e-5 two-sided chance per case.
        assert!(
            (removed / bonds - c).abs() < 4.0 * sigma,
            "c = {c}: removed {}",
            removed / bonds
        );
        assert_eq!(net.count(BondState::Porous) as f64, removed);
    }
}

fn small(seed: u64) -> Config {
    let mut cfg = Config::scene("quick").unwrap();
    // Clamp jumps, no damped rows: the loading this test is sized for (not
    // the `quick` scene's affine steps).
    cfg.strain.mode = fracnet::protocol::StrainMode::Boundary;
    cfg.lattice.damped_rows = 0;
    cfg.seed = seed;
    cfg.lattice.nx = 40;
    cfg.lattice.ny = 24;
    cfg.lattice.notch = 8;
    cfg.lattice.porosity = 0.2;
    cfg.strain.steps_between = 300;
    cfg.strain.increment = 0.002;
    cfg
}

#[test]
fn the_same_seed_gives_the_same_lattice_and_different_seeds_differ() {
    let a = build_network(&small(11)).unwrap();
    let b = build_network(&small(11)).unwrap();
    let c = build_network(&small(12)).unwrap();
    assert_eq!(a.bond_state, b.bond_state);
    assert_ne!(a.bond_state, c.bond_state);
    let differing = a.bond_state.iter().zip(&c.bond_state).filter(|(x, y)| x != y).count();
    // Independent draws at c = 0.2 differ on 2 c (1 - c) = 32% of the bonds.
    assert!(differing > a.loaded_bonds() / 5, "only {differing} bonds differ");
}

#[test]
fn the_same_seed_gives_the_same_bits() {
    let mut cfg = small(5);
    cfg.strain.increment = 0.005;
    let run = || {
        let mut sim = fracnet::build::simulation(&cfg).unwrap();
        let rows: Vec<_> = (0..6).map(|_| sim.strain_step().unwrap()).collect();
        (sim.state().clone(), sim.net().bond_state.clone(), rows)
    };
    let (s1, b1, r1) = run();
    let (s2, b2, r2) = run();
    assert_eq!(s1, s2);
    assert_eq!(b1, b2);
    for (x, y) in r1.iter().zip(&r2) {
        assert_eq!(x.stress_sum.to_bits(), y.stress_sum.to_bits());
        assert_eq!(x.kinetic_energy.to_bits(), y.kinetic_energy.to_bits());
        assert_eq!(x.broken_total, y.broken_total);
    }
    assert!(
        r1.last().unwrap().broken_total > 0,
        "the comparison should cover breaking"
    );
}

/// Runs `steps` strain steps and, after each, checks every clamp: no motion
/// along x, no velocity, and `uy = expected(flags, ref_y, eps, H)` within `tol`.
fn check_clamps(cfg: &Config, steps: usize, tol: f64, expected: impl Fn(u8, f64, f64, f64) -> f64) {
    let mut sim = fracnet::build::simulation(cfg).unwrap();
    let h = sim.net().height;
    for k in 1..=steps {
        sim.strain_step().unwrap();
        let eps = k as f64 * cfg.strain.increment;
        for a in 0..sim.net().atoms() {
            let f = sim.net().flags[a];
            if f & role::CLAMPED == 0 {
                continue;
            }
            assert_eq!(sim.state().ux[a], 0.0, "a clamp moved along x");
            assert_eq!((sim.state().vx[a], sim.state().vy[a]), (0.0, 0.0));
            let want = expected(f, sim.net().ref_y[a], eps, h);
            assert!(
                (sim.state().uy[a] - want).abs() < tol,
                "{:?} atom {a}: {} vs {want}",
                cfg.strain.mode,
                sim.state().uy[a]
            );
        }
    }
}

/// Half the clamp displacement, up for the top row and down for the bottom one.
fn split(f: u8, eps: f64, h: f64) -> f64 {
    if f & role::CLAMP_TOP != 0 {
        0.5 * eps * h
    } else {
        -0.5 * eps * h
    }
}

#[test]
fn clamped_rows_move_only_by_strain_steps() {
    // Increments are summed step by step: a few ulps of eps h ~ 0.2.
    let tol = 1e-14;
    let mut cfg = small(3);
    cfg.strain.mode = StrainMode::Boundary;
    check_clamps(&cfg, 4, tol, |f, _, eps, h| split(f, eps, h));
    cfg.strain.mode = StrainMode::Top;
    check_clamps(
        &cfg,
        4,
        tol,
        |f, _, eps, h| if f & role::CLAMP_TOP != 0 { eps * h } else { 0.0 },
    );
    cfg.strain.mode = StrainMode::Affine;
    check_clamps(&cfg, 4, tol, |_, y, eps, h| eps * (y - 0.5 * h));
}

#[test]
fn the_lammps_rule_and_langevin_runs_are_reproducible_too() {
    let mut cfg = small(8);
    cfg.dynamics.breaking = fracnet::breaking::BreakRule::Lammps;
    cfg.thermostat.t_star = Some(50.0);
    let run = || {
        let mut sim = fracnet::build::simulation(&cfg).unwrap();
        (0..3)
            .map(|_| sim.strain_step().unwrap().kinetic_energy.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}

#[test]
fn the_langevin_thermostat_holds_the_asked_temperature() {
    let mut cfg = small(4);
    cfg.lattice.porosity = 0.0;
    cfg.lattice.notch = 0;
    cfg.strain.increment = 1e-6; // no breaking, negligible loading
    cfg.strain.steps_between = 2000;
    cfg.thermostat.t_star = Some(40.0);
    cfg.thermostat.damp = 0.5;
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    sim.strain_step().unwrap(); // equilibrate (20 time units = 40 damping times)
    let t: Vec<f64> = (0..10).map(|_| sim.strain_step().unwrap().t_star_mean).collect();
    let mean = t.iter().sum::<f64>() / t.len() as f64;
    // E = n kT in 2D. The window means fluctuate by ~ 1/sqrt(n_atoms x
    // correlated samples) ~ 2%; leap-frog at dt = 0.01 shifts T by O(dt/damp) = 2%,
    // and the border damping takes a little. 10% covers it.
    assert_relative_eq!(mean, 40.0, max_relative = 0.1);
}

#[test]
fn results_are_bit_identical_for_any_thread_count() {
    // Wide enough for several strips (32 columns each), hot enough to break
    // bonds; under both rules (the paper's checks the bonds across strip
    // edges after the strips have moved).
    for rule in [fracnet::breaking::BreakRule::All, fracnet::breaking::BreakRule::Lammps] {
        bit_identical_for_any_thread_count(rule);
    }
}

fn bit_identical_for_any_thread_count(rule: fracnet::breaking::BreakRule) {
    let mut cfg = small(6);
    cfg.lattice.nx = 160;
    // The largest jump the 24-row lattice takes (0.092 < d* - d = 0.1), so
    // that the crack reaches the strip edges within the steps run.
    cfg.strain.increment = 0.008;
    cfg.thermostat.t_star = Some(30.0);
    cfg.dynamics.breaking = rule;
    let run = |threads| {
        let mut c = cfg.clone();
        c.dynamics.threads = threads;
        let mut sim = fracnet::build::simulation(&c).unwrap();
        let rows: Vec<_> = (0..6).map(|_| sim.strain_step().unwrap()).collect();
        (
            sim.kernel_threads(),
            sim.state().clone(),
            sim.net().bond_state.clone(),
            rows,
        )
    };
    let (t1, s1, b1, r1) = run(1);
    assert_eq!(t1, 1);
    // Broken diagonals from column m - 1 to m: bonds across an edge of the
    // five strips (edges at columns 32, 64, 96, 128).
    let ny = cfg.lattice.ny;
    let across = b1
        .iter()
        .enumerate()
        .filter(|&(b, st)| {
            let c = b / 3 / ny + 1;
            *st == BondState::Broken && b % 3 != 0 && c.is_multiple_of(32)
        })
        .count();
    assert!(across > 0, "the comparison should cover breaking across strip edges");
    for threads in [2, 3, 5] {
        let (t, s, b, r) = run(threads);
        assert_eq!(t, threads, "160 columns hold {threads} strips of 32");
        assert_eq!(s, s1, "{threads} threads, rule {rule:?}");
        assert_eq!(b, b1, "{threads} threads, rule {rule:?}");
        for (x, y) in r.iter().zip(&r1) {
            assert_eq!(x.kinetic_energy.to_bits(), y.kinetic_energy.to_bits());
            assert_eq!(x.stress_sum.to_bits(), y.stress_sum.to_bits());
        }
    }
}

#[test]
fn strips_at_one_step_per_sweep_change_no_bit() {
    // No thermostat and the rule `all`, so that each strip's columns take the
    // one pass (on AVX-512), one call per strip with its halos; damped rows
    // next to the clamps for the end registers; strained until bonds break.
    let mut cfg = small(6);
    cfg.lattice.nx = 160;
    cfg.lattice.damped_rows = 1;
    // The largest jump the 24-row lattice takes (0.092 < d* - d = 0.1).
    cfg.strain.increment = 0.008;
    cfg.dynamics.time_tile = 1;
    let run = |precision, threads| {
        let mut c = cfg.clone();
        c.dynamics.precision = precision;
        c.dynamics.threads = threads;
        let mut sim = fracnet::build::simulation(&c).unwrap();
        assert_eq!(sim.kernel_threads(), threads, "160 columns hold {threads} strips of 32");
        let rows: Vec<_> = (0..6).map(|_| sim.strain_step().unwrap()).collect();
        (sim.state().clone(), sim.breaks().to_vec(), rows)
    };
    for precision in [Precision::F64, Precision::F32] {
        let (s1, e1, r1) = run(precision, 1);
        assert!(!e1.is_empty(), "the comparison should cover breaking");
        for threads in [2, 3, 5] {
            let (s, e, r) = run(precision, threads);
            let what = format!("{precision:?}, {threads} threads");
            assert_eq!(s, s1, "{what}");
            assert_eq!(e.len(), e1.len(), "{what}: as many breaks");
            for (x, y) in r.iter().zip(&r1) {
                assert_eq!(x.kinetic_energy.to_bits(), y.kinetic_energy.to_bits(), "{what}");
                assert_eq!(x.stress_sum.to_bits(), y.stress_sum.to_bits(), "{what}");
            }
        }
    }
}

#[test]
fn time_tiles_change_no_bit() {
    // Hot, breaking, with a ramp (clamps move every step) and the paper's
    // rule: everything a tile must carry from one step to the next.
    let mut cfg = small(6);
    cfg.lattice.nx = 96;
    cfg.strain.increment = 0.01;
    cfg.strain.ramp = true;
    cfg.thermostat.t_star = Some(30.0);
    tiles_and_threads_change_no_bit(&cfg);
    // Grips under clamp jumps of 0.01 x 23 / 2 = 0.115 > d* - d: the grip bonds
    // at the clamps go past d* at every jump and keep their force, in the
    // check fused into the force pass as in a tile.
    cfg.strain.ramp = false;
    cfg.lattice.grip_rows = 2;
    tiles_and_threads_change_no_bit(&cfg);
}

/// Four strain steps of `cfg` in f64 and f32, with time tiles and threads
/// and without: the same bits, the same bonds broken at the same steps.
fn tiles_and_threads_change_no_bit(cfg: &Config) {
    let run = |precision, tile, threads| {
        let mut c = cfg.clone();
        c.dynamics.precision = precision;
        c.dynamics.time_tile = tile;
        c.dynamics.threads = threads;
        let mut sim = fracnet::build::simulation(&c).unwrap();
        assert_eq!(sim.kernel_precision(), precision);
        let rows: Vec<_> = (0..4).map(|_| sim.strain_step().unwrap()).collect();
        (
            sim.state().clone(),
            sim.net().bond_state.clone(),
            sim.breaks().to_vec(),
            rows,
        )
    };
    // 300 steps per strain step: 16 and 7 leave partial tiles, 64 is the
    // largest; threads share a tile by steps (3 threads on a tile of 7 give
    // groups of 3, 2, 2; 2 threads on 64 give 32 each).
    let f64_cases = [(7, 1), (16, 1), (64, 1), (7, 3), (16, 2), (64, 2)];
    let f32_cases = [(16, 1), (7, 3), (64, 2)];
    for (precision, cases) in [(Precision::F64, &f64_cases[..]), (Precision::F32, &f32_cases[..])] {
        let (s1, b1, e1, r1) = run(precision, 1, 1);
        assert!(
            e1.len() > 10,
            "the comparison should cover breaking ({} breaks)",
            e1.len()
        );
        for &(tile, threads) in cases {
            let (s, b, e, r) = run(precision, tile, threads);
            let what = format!("{precision:?}, time tile {tile}, {threads} threads");
            assert_eq!(e.len(), e1.len(), "{what}: as many breaks");
            assert_eq!(s, s1, "{what}");
            assert_eq!(b, b1);
            assert_eq!(e, e1, "{what}: the same bonds break at the same steps");
            for (x, y) in r.iter().zip(&r1) {
                assert_eq!(x.kinetic_energy.to_bits(), y.kinetic_energy.to_bits());
                assert_eq!(x.kinetic_energy_mean.to_bits(), y.kinetic_energy_mean.to_bits());
                assert_eq!(x.stress_sum.to_bits(), y.stress_sum.to_bits());
            }
        }
        // No grip bond broke (none where there are no grips).
        let sim = fracnet::build::simulation(cfg).unwrap();
        let net = sim.net();
        assert!((0..net.slots()).all(|b| net.breakable(b) || b1[b] == BondState::Intact));
    }
}

#[test]
fn a_ramp_moves_the_clamps_by_the_whole_increment_over_the_interval() {
    let mut cfg = small(3);
    cfg.strain.ramp = true;
    cfg.strain.steps_between = 200;
    // 400 additions of dt v: rounding ~ 400 ulps of 0.05.
    check_clamps(&cfg, 2, 1e-12, |f, _, eps, h| split(f, eps, h));
    let mut bad = small(3);
    bad.strain.ramp = true;
    bad.strain.mode = StrainMode::Affine;
    assert!(fracnet::build::simulation(&bad)
        .err()
        .expect("ramp with affine is refused")
        .to_string()
        .contains("strain.ramp"));
}

/// Grips: the bonds among the clamp row and the `grip_rows` rows next to it
/// are spared by the porosity and never break, on both kernels' paths and in
/// the data file (bond type 2); every other bond may.
#[test]
fn grip_bonds_are_spared_by_the_porosity_never_break_and_are_type_2_in_the_data_file() {
    let mut cfg = small(3);
    cfg.lattice.grip_rows = 2;
    cfg.strain.increment = 0.01;
    cfg.strain.max_strain = 0.3;
    let ny = cfg.lattice.ny;
    let in_grip = |a: u32| {
        let r = a as usize % ny;
        r <= 2 || r + 2 >= ny - 1
    };
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    let net = &sim.net();
    let grips: Vec<usize> = (0..net.slots()).filter(|&b| !net.breakable(b)).collect();
    assert!(!grips.is_empty());
    for b in 0..net.slots() {
        let both = in_grip(net.bond_i[b]) && in_grip(net.bond_j[b]) && net.bond_state[b] != BondState::Absent;
        assert_eq!(!net.breakable(b), both, "bond {b}");
        if both {
            assert_eq!(net.bond_state[b], BondState::Intact, "the porosity took grip bond {b}");
        }
    }
    // Strain steps of 0.01 (a clamp jump of 0.115) until the sample fails:
    // the grips' bonds are stretched past d* at every jump, and stay.
    let rows = sim.run_to_end(|_| {}).unwrap();
    assert!(rows.last().unwrap().broken_total > 0, "the test should cover breaking");
    // A grip bond over d* keeps its force: the kinetic energy never exceeds
    // the work the clamps did (a kernel that dropped its force as if it
    // broke, and kept the bond, pumped energy in without bound).
    for r in &rows {
        assert!(
            r.kinetic_energy.is_finite() && r.kinetic_energy <= r.work_clamps,
            "strain step {}: kinetic energy {} against the clamps' work {}",
            r.strain_step,
            r.kinetic_energy,
            r.work_clamps
        );
    }
    for &b in &grips {
        assert_eq!(sim.net().bond_state[b], BondState::Intact, "grip bond {b} broke");
    }
    let text = fracnet::lammps::data::write_string(sim.net(), sim.state(), "grips");
    assert!(text.contains("\n2 bond types\n") && text.contains("\n2 0.5 1.0\n"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("grips.data");
    std::fs::write(&path, &text).unwrap();
    let back = fracnet::lammps::data::read(&path).unwrap();
    let intact: Vec<usize> = (0..sim.net().slots())
        .filter(|&b| sim.net().bond_state[b] == BondState::Intact)
        .collect();
    // The file holds the intact bonds in slot order, each with its type.
    assert_eq!(back.slots(), intact.len());
    for (k, &b) in intact.iter().enumerate() {
        assert_eq!(back.breakable(k), sim.net().breakable(b), "bond {b}");
    }
}
