//! Elastic constants of the perfect lattice against their analytic values
//! (SPEC section 4): C22 = 3 sqrt(3)/4 under uniaxial strain with x periodic,
//! and the free-sided 128 x 48 top-reaction slope 1.2513 of a linear static
//! solve, reached both by energy minimisation and by damped MD.

use approx::{assert_abs_diff_eq, assert_relative_eq};
use fracnet::bond::Harmonic;
use fracnet::config::Config;
use fracnet::integrate::{spring_forces, State};
use fracnet::lattice::Triangular;
use fracnet::measure::clamp_reactions;
use fracnet::protocol::{apply_strain, strain_weights, StrainMode};
use fracnet::quasistatic::{relax, Fire};

const C22: f64 = 1.299_038_105_676_658; // 3 sqrt(3) / 4
const FREE_128X48_TOP: f64 = 1.2513;

fn top_stress(net: &fracnet::lattice::Network, state: &State) -> f64 {
    let n = net.atoms();
    let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
    spring_forces(net, state, &Harmonic { alpha: 1.0 }, &mut fx, &mut fy);
    -clamp_reactions(net, &fy).0 / net.length
}

#[test]
fn periodic_lattice_under_uniaxial_strain_gives_c22() {
    let lat = Triangular {
        nx: 32,
        ny: 21,
        periodic_x: true,
    };
    let net = lat.build(0);
    let mut state = State::at_rest(net.atoms());
    let eps = 1e-4;
    apply_strain(&net, &mut state, StrainMode::Affine, eps, &strain_weights(&net));
    let ratio = top_stress(&net, &state) / eps / C22;
    // The affine state is the exact equilibrium of a Bravais lattice; the only
    // departure from C22 is the nonlinearity of the bond geometry, O(eps) = 1e-4.
    assert_abs_diff_eq!(ratio, 1.0, epsilon = 5e-3);
    assert_abs_diff_eq!(ratio, 1.0, epsilon = 1e-3);
}

/// Top-stress / (eps C22) of a periodic lattice after a boundary-mode step,
/// relaxed by energy minimisation.
fn periodic_boundary_static_ratio(ny: usize) -> f64 {
    let net = Triangular {
        nx: 16,
        ny,
        periodic_x: true,
    }
    .build(0);
    let mut state = State::at_rest(net.atoms());
    apply_strain(&net, &mut state, StrainMode::Boundary, 1e-4, &[]);
    let r = relax(&net, &mut state, &Harmonic { alpha: 1.0 }, &Fire::default());
    assert!(r.converged, "{r:?}");
    top_stress(&net, &state) / 1e-4 / C22
}

#[test]
fn periodic_lattice_relaxes_to_c22_from_a_boundary_step() {
    // In boundary mode both clamp rows move rigidly, although the clamps of
    // odd columns sit half a spacing off the even ones: a boundary layer of a
    // few rows that stiffens the sample by O(1/H). It must vanish as 1/H.
    let (r21, r41) = (periodic_boundary_static_ratio(21), periodic_boundary_static_ratio(41));
    // Within the 0.5% the specification asks of a laterally uniform lattice at ny = 41.
    assert_abs_diff_eq!(r41, 1.0, epsilon = 5e-3);
    // 1/H scaling: doubling H (20 -> 40) halves the excess; 20% slack covers
    // the O(1/H^2) terms and the O(eps) nonlinearity.
    let scaling = (r21 - 1.0) / (r41 - 1.0);
    assert!(
        (1.6..2.4).contains(&scaling),
        "excess ratio {scaling} (r21 {r21}, r41 {r41})"
    );

    // Damped MD everywhere reaches the same state as the minimisation.
    let mut cfg = Config::scene("quick").unwrap();
    // Clamp jumps, no damped rows: the loading this test is sized for (not
    // the `quick` scene's affine steps).
    cfg.strain.mode = fracnet::protocol::StrainMode::Boundary;
    cfg.lattice.damped_rows = 0;
    cfg.lattice.periodic_x = true;
    let mut net = Triangular {
        nx: 16,
        ny: 21,
        periodic_x: true,
    }
    .build(0);
    for f in net.flags.iter_mut() {
        *f |= fracnet::lattice::role::DAMPED;
    }
    cfg.dynamics.gamma = 0.3;
    cfg.strain.increment = 1e-4;
    cfg.strain.steps_between = 20_000;
    let mut sim = fracnet::build::simulation_with_network(&cfg, net).unwrap();
    let row = sim.strain_step().unwrap();
    // The slowest mode (wavelength 40, omega ~ 0.17) decays in ~20 time units
    // under gamma = 0.3; 200 time units leave e^-10 of it, far below 1e-4.
    let md = row.stress_top / 1e-4 / C22;
    assert_abs_diff_eq!(md, r21, epsilon = 1e-4);
    // Both clamps carry the same reaction at equilibrium.
    assert_abs_diff_eq!(row.stress_top, row.stress_bottom, epsilon = 1e-4 * row.stress_top);
}

#[test]
fn free_sided_128x48_static_slope_matches_the_linear_solve() {
    let lat = Triangular {
        nx: 128,
        ny: 48,
        periodic_x: false,
    };
    let net = lat.build(1);
    let mut state = State::at_rest(net.atoms());
    let eps = 1e-4;
    apply_strain(&net, &mut state, StrainMode::Boundary, eps, &[]);
    let r = relax(
        &net,
        &mut state,
        &Harmonic { alpha: 1.0 },
        &Fire {
            force_tol: 1e-11,
            ..Fire::default()
        },
    );
    assert!(r.converged, "{r:?}");
    let slope = top_stress(&net, &state) / eps;
    // SPEC gives 1.2513 (4 digits); the nonlinearity at eps = 1e-4 is 1e-4.
    // 1% is the bound the specification asks for; the 0.1% check shows how close it is.
    assert_relative_eq!(slope, FREE_128X48_TOP, max_relative = 1e-2);
    assert_relative_eq!(slope, FREE_128X48_TOP, max_relative = 1e-3);
}

#[test]
fn free_sided_128x48_damped_md_slope_matches_the_linear_solve() {
    let mut cfg = Config::scene("quick").unwrap();
    cfg.lattice.nx = 128;
    cfg.lattice.ny = 48;
    cfg.lattice.porosity = 0.0;
    cfg.lattice.notch = 0;
    cfg.lattice.damped_columns = 64; // every column damped
    cfg.dynamics.gamma = 0.15;
    cfg.strain.increment = 1e-4;
    cfg.strain.steps_between = 40_000;
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    let row = sim.strain_step().unwrap();
    // gamma = 0.15 is near critical for the slowest stretching mode
    // (omega ~ 0.07); 400 time units leave its amplitude below 1e-3.
    let slope = row.stress_top / 1e-4;
    assert_relative_eq!(slope, FREE_128X48_TOP, max_relative = 1e-2);
    // The sum convention doubles it (SPEC: 2.5026).
    assert!(
        (row.stress_sum / 1e-4 / 2.5026 - 1.0).abs() < 1e-2,
        "sum {}",
        row.stress_sum / 1e-4
    );
}

#[test]
fn the_quasi_static_solver_matches_slow_damped_md() {
    // Intact, unnotched 48 x 24 lattice, two strain steps of 1e-3: the
    // quasi-static solver against MD relaxed by damping on every column.
    let mut cfg = Config::scene("quick").unwrap();
    cfg.lattice.nx = 48;
    cfg.lattice.ny = 24;
    cfg.lattice.porosity = 0.0;
    cfg.lattice.notch = 0;
    cfg.strain.increment = 1e-3;
    let mut qs = cfg.clone();
    qs.dynamics.solver = fracnet::config::Solver::QuasiStatic;
    let mut md = cfg.clone();
    md.lattice.damped_columns = 24;
    md.dynamics.gamma = 0.2;
    md.strain.steps_between = 30_000;
    let (mut a, mut b) = (
        fracnet::build::simulation(&qs).unwrap(),
        fracnet::build::simulation(&md).unwrap(),
    );
    for _ in 0..2 {
        let (ra, rb) = (a.strain_step().unwrap(), b.strain_step().unwrap());
        assert_eq!(ra.kinetic_energy, 0.0);
        // Slowest stretching mode (omega ~ 0.13) under gamma = 0.2 decays over
        // ~15 time units; 300 leave nothing; the minimiser stops at force 1e-9.
        assert!(
            (ra.stress_sum / rb.stress_sum - 1.0).abs() < 1e-3,
            "{} vs {}",
            ra.stress_sum,
            rb.stress_sum
        );
    }
}

/// The stiffness fit of `cfg` (the small scene, intact, notched), with bonds
/// made unbreakable so that the fit sees the elastic lattice only.
fn small_stiffness(edit: impl Fn(&mut Config)) -> f64 {
    let mut cfg = Config::scene("small").unwrap();
    cfg.dynamics.break_length = 2.0;
    cfg.strain.max_strain = 0.012;
    cfg.measure.fit_start = 0.002;
    cfg.measure.fit_end = Some(0.012);
    edit(&mut cfg);
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    sim.run_to_end(|_| {}).unwrap();
    sim.outcome(fracnet::build::fit_range(&cfg)).unwrap().stiffness
}

#[test]
fn md_stiffness_from_the_averaged_stress_matches_the_quasi_static_one() {
    let qs = small_stiffness(|c| c.dynamics.solver = fracnet::config::Solver::QuasiStatic);
    // The static modulus of this notched 64 x 32 lattice (measured 2.327).
    assert_abs_diff_eq!(qs, 2.33, epsilon = 0.02);
    type Edit = dyn Fn(&mut Config);
    let modes: [(&str, &Edit); 4] = [
        ("boundary", &|_| {}),
        ("top", &|c| c.strain.mode = StrainMode::Top),
        ("affine", &|c| c.strain.mode = StrainMode::Affine),
        ("ramp", &|c| c.strain.ramp = true),
    ];
    for (name, edit) in modes {
        let md = small_stiffness(|c| {
            // 200 time units per strain step, half of them averaged: about
            // two periods of the slowest vertical mode (omega ~ pi c_l / H
            // ~ 0.1), which the side damping hardly touches.
            c.strain.steps_between = 20_000;
            c.strain.ke_window = 0.5;
            edit(c);
        });
        // 5%: what the averaged stress is asked to reach (measured 0.6% or
        // better in every mode; one instantaneous sample at N = 4000 reads
        // 3.98 in `boundary` mode, 71% off).
        assert!((md / qs - 1.0).abs() < 0.05, "{name}: MD {md} vs quasi-static {qs}");
    }
}

#[test]
fn the_exact_static_modulus_is_the_analytic_one_and_the_limit_of_the_solvers() {
    use fracnet::static_modulus::static_modulus;
    // Periodic x: the affine state is the equilibrium, the modulus C22 to rounding.
    let periodic = Triangular {
        nx: 32,
        ny: 21,
        periodic_x: true,
    }
    .build(0);
    let s = static_modulus(&periodic, StrainMode::Affine, 1.0).unwrap();
    // Tolerance: the CG residual 1e-12 and rounding over ~1300 unknowns.
    assert_relative_eq!(s.top, C22, max_relative = 1e-9);
    assert_relative_eq!(s.bottom, C22, max_relative = 1e-9);
    // The free-sided 128 x 48 lattice: SPEC's 1.2513, given to 4 digits.
    let free = Triangular {
        nx: 128,
        ny: 48,
        periodic_x: false,
    }
    .build(1);
    let s = static_modulus(&free, StrainMode::Boundary, 1.0).unwrap();
    assert_relative_eq!(s.top, FREE_128X48_TOP, max_relative = 5e-5);
    // A porous notched network, where no formula exists: the quasi-static
    // solver's first strain step and the MD stiffness fit reach it.
    let mut cfg = Config::scene("small").unwrap();
    cfg.lattice.porosity = 0.2;
    cfg.dynamics.break_length = 2.0;
    let net = fracnet::build::network(&cfg).unwrap();
    let exact = static_modulus(&net, cfg.strain.mode, 1.0).unwrap();
    assert!(exact.modulus > 0.0 && exact.residual < 1e-12, "{exact:?}");
    let mut qs = cfg.clone();
    qs.dynamics.solver = fracnet::config::Solver::QuasiStatic;
    // FIRE from the affine start stays on the linear response. Newton finds
    // the lower minimum where compressed floppy chains have buckled (a
    // nonlinear effect the linear solve leaves out): its energy is below
    // FIRE's and its stress 0.18% lower, measured.
    qs.dynamics.minimiser = fracnet::config::Minimiser::Fire;
    qs.strain.increment = 1e-5;
    qs.strain.max_strain = qs.strain.increment;
    let first_step = |qs: &Config| {
        let mut sim = fracnet::build::simulation(qs).unwrap();
        sim.run_to_end(|_| {}).unwrap();
        let energy = fracnet::integrate::potential_energy(sim.net(), sim.state(), &Harmonic { alpha: 1.0 });
        (
            sim.outcome(fracnet::build::fit_range(qs)).unwrap().initial_stiffness,
            energy,
        )
    };
    let (first, fire_energy) = first_step(&qs);
    qs.dynamics.minimiser = fracnet::config::Minimiser::Newton;
    let (newton_first, newton_energy) = first_step(&qs);
    assert!(
        newton_energy <= fire_energy,
        "Newton {newton_energy:e} above FIRE {fire_energy:e}"
    );
    // The buckled chains carry no load: a fraction of a percent of it here.
    assert_relative_eq!(newton_first, exact.modulus, max_relative = 5e-3);
    // A small strain step: the secant departs from the tangent at 0 by the
    // network's nonlinearity, measured ~7 de relative here (at the scene's
    // de = 0.000725 the secant is 0.9483 against 0.9436, +0.5%: the porous
    // network stiffens as it is pulled); at de = 1e-5 that is 7e-5, and
    // FIRE's force tolerance adds less (measured 3.7e-5 in all).
    assert_relative_eq!(first, exact.modulus, max_relative = 2e-4);
    eprintln!(
        "exact {:.6} ({} CG iterations), quasi-static first step {first:.6}",
        exact.modulus, exact.iterations
    );
}
