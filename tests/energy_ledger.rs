//! The energy ledger of `steps.csv` (see `fracnet::measure`): the work of
//! the clamps against the elastic and kinetic energy and what the damping,
//! the thermostat and the broken bonds took out. Its balance is the
//! leap-frog's energy error: it must shrink as dt^2, be the same in every
//! kernel, and stay small once bonds break.

use fracnet::config::{Config, KernelChoice, Solver};
use fracnet::integrate::Precision;
use fracnet::measure::Row;

/// A 48 x 24 porous notched lattice, damped side columns and clamp rows,
/// `steps` strain steps at time step `dt` (N scaled to the same physical time).
fn lattice(dt: f64, steps: usize, edit: impl Fn(&mut Config)) -> Vec<Row> {
    let mut c = Config::scene("quick").unwrap();
    // Clamp jumps, no damped rows: the loading this test is sized for (not
    // the `quick` scene's affine steps).
    c.strain.mode = fracnet::protocol::StrainMode::Boundary;
    c.lattice.nx = 48;
    c.lattice.ny = 24;
    c.lattice.notch = 6;
    c.lattice.damped_rows = 1;
    c.dynamics.dt = dt;
    c.dynamics.threads = 1;
    c.strain.steps_between = (10.0 / dt).round() as u64;
    c.strain.increment = 0.0015;
    edit(&mut c);
    c.strain.max_strain = c.strain.increment * steps as f64;
    let mut sim = fracnet::build::simulation(&c).unwrap();
    sim.run_to_end(|_| {}).unwrap()
}

/// |balance| / work of the clamps, the largest over the rows.
fn worst(rows: &[Row]) -> f64 {
    rows.iter()
        .map(|r| (r.energy_balance / r.work_clamps).abs())
        .fold(0.0, f64::max)
}

#[test]
fn before_any_break_the_balance_is_the_leap_frogs_dt_squared_error() {
    let coarse = lattice(0.01, 4, |_| {});
    let fine = lattice(0.005, 4, |_| {});
    assert!(coarse.iter().chain(&fine).all(|r| r.broken_total == 0));
    let r = coarse.last().unwrap();
    // The terms are real: the clamps did work, the damping took a share of it.
    assert!(r.work_clamps > 0.05 && r.lost_damping > 0.05 * r.work_clamps, "{r:?}");
    let (e_coarse, e_fine) = (worst(&coarse), worst(&fine));
    // Measured 2.9e-5 at dt = 0.01 (1.8e-5 on the `quick` scene): each strain
    // step's restart from full-step velocities costs (dt^2/8) |F|^2 of the
    // jump's forces. The bound leaves a factor of 3.
    assert!(e_coarse < 1e-4, "balance {e_coarse} of the work at dt = 0.01");
    // An error of the integrator, not of the bookkeeping: it scales as dt^2
    // (4.00 measured; a missing term would not shrink with dt, a first-order
    // one would give 2).
    let ratio = e_coarse / e_fine;
    assert!((3.5..4.5).contains(&ratio), "dt = 0.01 / dt = 0.005: {ratio}");
}

#[test]
fn every_kernel_and_precision_keeps_the_same_ledger() {
    let reference = lattice(0.01, 3, |c| c.dynamics.kernel = KernelChoice::Reference);
    let fused = lattice(0.01, 3, |c| c.dynamics.kernel = KernelChoice::Lattice);
    let network = lattice(0.01, 3, |c| c.dynamics.kernel = KernelChoice::Network);
    let network_two = lattice(0.01, 3, |c| {
        c.dynamics.kernel = KernelChoice::Network;
        c.dynamics.threads = 2;
    });
    let two = lattice(0.01, 3, |c| c.dynamics.threads = 2);
    let f32 = lattice(0.01, 3, |c| c.dynamics.precision = Precision::F32);
    let terms = |r: &Row| {
        [
            r.work_clamps,
            r.energy_elastic,
            r.energy_kinetic,
            r.lost_damping,
            r.lost_breaking,
        ]
    };
    for (k, a) in reference.iter().enumerate() {
        for (b, tol) in [
            // Two f64 kernels: the trajectories agree to rounding, ~1e-12.
            (&fused[k], 1e-9),
            (&network[k], 1e-9),
            // f32 state and arithmetic: the trajectory itself moves by ~1e-5.
            (&f32[k], 1e-3),
        ] {
            for (x, y) in terms(a).into_iter().zip(terms(b)) {
                assert!((x - y).abs() <= tol * a.work_clamps, "step {}: {x} against {y}", k + 1);
            }
        }
        // Threads change no bit.
        assert_eq!(fused[k].energy_balance.to_bits(), two[k].energy_balance.to_bits());
        assert_eq!(
            network[k].energy_balance.to_bits(),
            network_two[k].energy_balance.to_bits()
        );
    }
}

#[test]
fn a_ramp_and_a_thermostat_are_booked_too() {
    // A ramp: the clamps' work is -f . dx each step, inside the kernel.
    let ramp = lattice(0.01, 3, |c| c.strain.ramp = true);
    assert!(ramp.iter().all(|r| r.broken_total == 0));
    // Measured 1.6e-7: no jump, the trapezoid rule over the clamps' path;
    // what is left is the leap-frog's bounded energy error.
    assert!(worst(&ramp) < 1e-6, "ramp: {}", worst(&ramp));
    // A thermostat at T* = 20 (the strained lattice rings at T* ~ 1) pours energy in: lost_thermostat < 0, and the
    // balance stays a small part of the energy it moved.
    let hot = lattice(0.01, 3, |c| c.thermostat.t_star = Some(20.0));
    let r = hot.last().unwrap();
    assert!(r.lost_thermostat < -0.1 * r.work_clamps, "{r:?}");
    let moved = r.work_clamps + r.lost_thermostat.abs();
    // Measured 3.5e-6 of the energy moved; the bound leaves a factor of 10
    // for the noise's kicks (a force sqrt(24 kT / (damp dt)) each step).
    assert!(r.energy_balance.abs() < 3.5e-5 * moved, "{r:?}");
}

#[test]
fn the_quasi_static_minimiser_only_takes_energy_out() {
    let rows = lattice(0.01, 4, |c| c.dynamics.solver = Solver::QuasiStatic);
    for w in rows.windows(2) {
        // The balance is what FIRE dissipated: it never decreases (up to the
        // force tolerance 1e-9 times the displacements).
        assert!(w[1].energy_balance >= w[0].energy_balance - 1e-9, "{w:?}");
    }
    let r = rows.last().unwrap();
    assert_eq!(r.energy_kinetic, 0.0);
    assert!(r.energy_balance > 0.0 && r.energy_balance < r.work_clamps, "{r:?}");
}

#[test]
fn through_a_fracture_the_balance_stays_a_small_part_of_the_work() {
    let rows = lattice(0.01, 40, |c| c.strain.increment = 0.004);
    let r = rows.last().unwrap();
    assert!(r.broken_total > 100 && r.lost_breaking > 0.0, "{r:?}");
    // A bond that breaks between two steps leaves an error of order
    // f . v dt / 2 (the half step it was not integrated over); measured
    // 2.0e-4 of the work over 147 breaks. The bound leaves a factor of 10.
    assert!(worst(&rows) < 2e-3, "{}", worst(&rows));
}
