//! The quasi-static solver's two minimisers: Newton's method on the sparse
//! Hessian and FIRE reach the same energy minimum, on an intact lattice
//! (whose minimum is unique) and on a porous one with floppy parts, in
//! tension and in compression; and a whole quasi-static strain test gives
//! the same curve and the same broken bonds with either.

use fracnet::bond::Harmonic;
use fracnet::config::{Config, Minimiser, Solver};
use fracnet::integrate::{potential_energy, spring_forces, State};
use fracnet::lattice::{role, Network};
use fracnet::protocol::{apply_strain, strain_weights};
use fracnet::quasistatic::newton::{Newton, NewtonSettings};
use fracnet::quasistatic::{relax_until, Fire};

const SPRING: Harmonic = Harmonic { alpha: 1.0 };
/// The tolerance of the quasi-static solver's own relaxations.
const FORCE_TOL: f64 = 1e-9;

fn largest_force(net: &Network, state: &State) -> f64 {
    let n = net.atoms();
    let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
    spring_forces(net, state, &SPRING, &mut fx, &mut fy);
    (0..n)
        .filter(|&a| net.flags[a] & role::FROZEN == 0)
        .map(|a| fx[a].hypot(fy[a]))
        .fold(0.0, f64::max)
}

/// A scene's network strained by `strain` as its strain mode does, relaxed
/// by Newton and by FIRE: (Newton's state, its iterations, FIRE's state).
fn both(scene: &str, porosity: f64, strain: f64) -> (Network, State, usize, State) {
    let mut cfg = Config::scene(scene).unwrap();
    cfg.lattice.porosity = porosity;
    let net = fracnet::build::network(&cfg).unwrap();
    let mut start = State::at_rest(net.atoms());
    apply_strain(&net, &mut start, cfg.strain.mode, strain, &strain_weights(&net));
    let mut newton_state = start.clone();
    let settings = NewtonSettings {
        force_tol: FORCE_TOL,
        max_iter: 200,
        patches: true,
    };
    let r = Newton::new(&net)
        .unwrap()
        .relax_until(&net, &mut newton_state, &SPRING, &settings, &mut || false)
        .unwrap();
    assert!(r.converged, "Newton: {r:?}");
    assert!(largest_force(&net, &newton_state) < FORCE_TOL);
    let mut fire_state = start;
    let fire = Fire {
        force_tol: FORCE_TOL,
        max_iter: 2_000_000,
        ..Fire::default()
    };
    let f = relax_until(&net, &mut fire_state, &SPRING, &fire, &mut || false).unwrap();
    assert!(f.converged, "FIRE: {f:?}");
    (net, newton_state, r.iterations, fire_state)
}

fn largest_difference(a: &State, b: &State) -> f64 {
    a.ux.iter()
        .zip(&b.ux)
        .chain(a.uy.iter().zip(&b.uy))
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn newton_and_fire_reach_the_same_minimum_of_an_intact_lattice() {
    for strain in [0.01, -0.005] {
        let (net, newton, iterations, fire) = both("small", 0.0, strain);
        // An intact lattice is stiff in every direction (its softest mode
        // ~ (pi / 31)^2 ~ 0.01 alpha): a force of 1e-9 leaves each atom
        // within ~1e-7 of the minimum, in either relaxation.
        let du = largest_difference(&newton, &fire);
        assert!(du < 2e-7, "strain {strain}: positions differ by {du:e}");
        // Newton's convergence is quadratic: a handful of iterations.
        assert!(iterations <= 10, "strain {strain}: {iterations} Newton iterations");
        let (e_n, e_f) = (
            potential_energy(&net, &newton, &SPRING),
            potential_energy(&net, &fire, &SPRING),
        );
        // Energy at a minimum is second order in the position error: ~1e-14.
        assert!(
            (e_n - e_f).abs() < 1e-10 * e_f,
            "strain {strain}: energies {e_n} and {e_f}"
        );
    }
}

#[test]
fn newton_relaxes_a_porous_lattice_with_floppy_parts_to_fires_energy() {
    // c = 0.3 of the bonds gone on the small scene: dangling atoms and
    // floating clusters make the Hessian singular (the shift's case).
    for strain in [0.005, -0.002] {
        let (net, newton, _, fire) = both("small", 0.3, strain);
        let (e_n, e_f) = (
            potential_energy(&net, &newton, &SPRING),
            potential_energy(&net, &fire, &SPRING),
        );
        // Floppy parts may sit anywhere at no cost, so positions need not
        // agree. FIRE stops as soon as the force is below 1e-9; along a soft
        // mode of stiffness k that leaves it f^2 / 2k above the minimum,
        // 1e-12 for k ~ 1e-6 (measured: 3.4e-12, 1.0e-8 relative, in
        // compression), where Newton's last, quadratic, step lands far below
        // the tolerance: Newton's energy is the lower one, by at most that.
        assert!(
            e_n <= e_f * (1.0 + 1e-13),
            "strain {strain}: Newton {e_n} above FIRE {e_f}"
        );
        assert!(e_f - e_n < 1e-7 * e_f, "strain {strain}: energies {e_n} and {e_f}");
    }
}

#[test]
fn a_quasi_static_test_breaks_the_same_bonds_with_either_minimiser() {
    let mut cfg = Config::scene("small").unwrap();
    cfg.dynamics.solver = Solver::QuasiStatic;
    cfg.strain.increment = 0.004;
    let run = |m: Minimiser| {
        let mut c = cfg.clone();
        c.dynamics.minimiser = m;
        let mut sim = fracnet::build::simulation(&c).unwrap();
        let rows = sim.run_to_end(|_| {}).unwrap();
        let broken: Vec<u32> = sim.breaks().iter().map(|b| b.bond).collect();
        (rows, broken)
    };
    let (newton_rows, newton_broken) = run(Minimiser::Newton);
    let (fire_rows, fire_broken) = run(Minimiser::Fire);
    assert!(
        newton_broken.len() > 10,
        "the sample must crack: {} bonds",
        newton_broken.len()
    );
    assert_eq!(newton_broken, fire_broken);
    assert_eq!(newton_rows.len(), fire_rows.len());
    for (n, f) in newton_rows.iter().zip(&fire_rows) {
        // Stress is a sum of bond forces, each exact to the position error
        // ~1e-7 of the force tolerance (above), over ~30 clamp atoms.
        assert!(
            (n.stress_sum - f.stress_sum).abs() < 1e-6,
            "strain step {}: {} against {}",
            n.strain_step,
            n.stress_sum,
            f.stress_sum
        );
    }
}

#[test]
fn newton_on_patches_reaches_the_minimum_of_newton_on_the_whole_network() {
    // The porous small scene (as above): after a few iterations of the
    // whole network the force over the tolerance is left on its floppy
    // parts, where the patches take over.
    for strain in [0.005, -0.002] {
        let mut cfg = Config::scene("small").unwrap();
        cfg.lattice.porosity = 0.3;
        let net = fracnet::build::network(&cfg).unwrap();
        let mut start = State::at_rest(net.atoms());
        apply_strain(&net, &mut start, cfg.strain.mode, strain, &strain_weights(&net));
        let relax = |patches: bool| {
            let mut s = start.clone();
            let settings = NewtonSettings {
                force_tol: FORCE_TOL,
                max_iter: 400,
                patches,
            };
            let r = Newton::new(&net)
                .unwrap()
                .relax_until(&net, &mut s, &SPRING, &settings, &mut || false)
                .unwrap();
            assert!(r.converged, "patches {patches}: {r:?}");
            assert!(largest_force(&net, &s) < FORCE_TOL, "patches {patches}");
            (potential_energy(&net, &s, &SPRING), r.iterations)
        };
        let ((e_p, it_p), (e_w, it_w)) = (relax(true), relax(false));
        // Both stop within the force tolerance of one minimum: the energies
        // differ by the f^2 / 2k of the softest modes (above); measured
        // 3.4e-13 and 3.9e-13 relative.
        assert!((e_p - e_w).abs() < 1e-11 * e_w, "strain {strain}: {e_p} against {e_w}");
        // The patches take over from the whole network's iterations
        // (measured: 23 against 41, 53 against 65).
        assert!(
            it_p < it_w,
            "strain {strain}: {it_p} iterations with patches, {it_w} without"
        );
    }
}
