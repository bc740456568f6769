//! The force law and the integrator: Newton's third law, F = -dE/dr,
//! energy conservation without damping and loading, energy loss only through
//! the damped border atoms, and the two kernels agreeing to rounding.

use approx::{assert_abs_diff_eq, assert_relative_eq};
use fracnet::bond::Harmonic;
use fracnet::build::dynamics;
use fracnet::config::{Config, KernelChoice};
use fracnet::integrate::Simd;
use fracnet::integrate::{
    lattice_kernel::LatticeKernel, potential_energy, reference::ReferenceKernel, spring_forces, Dynamics, Kernel, State,
};
use fracnet::lattice::{porosity, role, Network, Triangular};
use fracnet::measure::Row;
use rand::{RngExt, SeedableRng};

mod common;
use common::{simd, skipped};

const SPRING: Harmonic = Harmonic { alpha: 1.0 };

/// A porous lattice with every mobile atom displaced at random by up to `amp`.
fn jiggled(nx: usize, ny: usize, amp: f64, seed: u64) -> (Network, State) {
    let mut net = Triangular {
        nx,
        ny,
        periodic_x: false,
    }
    .build(1);
    porosity::apply(&mut net, 0.2, seed);
    let mut s = State::at_rest(net.atoms());
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    for a in 0..net.atoms() {
        if net.flags[a] & role::FROZEN == 0 {
            s.ux[a] = amp * (rng.random::<f64>() - 0.5);
            s.uy[a] = amp * (rng.random::<f64>() - 0.5);
        }
    }
    (net, s)
}

fn forces(net: &Network, s: &State) -> (Vec<f64>, Vec<f64>) {
    let (mut fx, mut fy) = (vec![0.0; net.atoms()], vec![0.0; net.atoms()]);
    spring_forces(net, s, &SPRING, &mut fx, &mut fy);
    (fx, fy)
}

#[test]
fn internal_forces_sum_to_zero() {
    let (net, s) = jiggled(24, 16, 0.2, 3);
    let (fx, fy) = forces(&net, &s);
    let (sx, sy): (f64, f64) = (fx.iter().sum(), fy.iter().sum());
    let scale: f64 = fx.iter().map(|f| f.abs()).sum();
    // Each bond adds +f and -f: the sum is rounding only, ~1e-16 per term.
    assert!(
        sx.abs() < 1e-13 * scale && sy.abs() < 1e-13 * scale,
        "{sx} {sy} (scale {scale})"
    );
    assert!(scale > 1.0, "the test needs real forces");
}

#[test]
fn force_is_minus_the_energy_gradient() {
    let (net, mut s) = jiggled(12, 10, 0.2, 5);
    let (fx, fy) = forces(&net, &s);
    let h = 1e-6;
    for a in [13usize, 37, 58, 71] {
        for comp in 0..2 {
            let u = if comp == 0 { &mut s.ux } else { &mut s.uy };
            let u0 = u[a];
            u[a] = u0 + h;
            let ep = potential_energy(&net, &s, &SPRING);
            let u = if comp == 0 { &mut s.ux } else { &mut s.uy };
            u[a] = u0 - h;
            let em = potential_energy(&net, &s, &SPRING);
            let u = if comp == 0 { &mut s.ux } else { &mut s.uy };
            u[a] = u0;
            let numeric = -(ep - em) / (2.0 * h);
            let analytic = if comp == 0 { fx[a] } else { fy[a] };
            // Central differences: truncation O(h^2 E''') ~ 1e-12, rounding
            // O(eps E / h) ~ 1e-16 * 1 / 1e-6 = 1e-10.
            assert!(
                (numeric - analytic).abs() < 1e-8,
                "atom {a} comp {comp}: {numeric} vs {analytic}"
            );
        }
    }
}

fn undamped(d: &mut Dynamics) {
    d.gamma = 0.0;
    d.break_length = 1e9; // nothing breaks
}

fn total_energy(net: &Network, s: &State, k: &mut dyn Kernel, d: &Dynamics, net_mut: &mut Network) -> f64 {
    // E at an integer step: potential at x(t) + kinetic from the full-step
    // velocity, which the next step reports.
    let mut probe = s.clone();
    let ke = k
        .step(net_mut, &mut probe, d, d.dt, true)
        .sample
        .unwrap()
        .kinetic_energy;
    ke + potential_energy(net, s, &SPRING)
}

#[test]
fn energy_is_conserved_without_damping_or_loading() {
    let (mut net, mut s) = jiggled(32, 24, 0.1, 7);
    let cfg = Config::scene("quick").unwrap();
    let mut d = dynamics(&cfg, &net);
    undamped(&mut d);
    let mut k = LatticeKernel::new(&net, 1, fracnet::integrate::Precision::F64, simd()).unwrap();
    let mut net2 = net.clone();
    let e0 = total_energy(&net, &s, &mut k, &d, &mut net2);
    let mut worst: f64 = 0.0;
    // First step from rest: half kick, then 20 000 leap-frog steps (200 time units).
    k.step(&mut net, &mut s, &d, 0.5 * d.dt, false);
    for i in 0..20_000 {
        k.step(&mut net, &mut s, &d, d.dt, false);
        if i % 1000 == 999 {
            let e = total_energy(&net, &s, &mut k, &d, &mut net2);
            worst = worst.max((e - e0).abs() / e0);
        }
    }
    // Leap-frog is symplectic: the energy error does not drift, it oscillates
    // with amplitude ~ (omega_max dt)^2 / 8 (omega_max = sqrt(6) ~ 2.45 for
    // this lattice: 7.5e-5 at dt = 0.01), times the share of the energy in
    // the fastest modes. 2e-4 bounds it; a drifting (non-symplectic) scheme
    // would exceed it by orders of magnitude over 20 000 steps.
    assert!(worst < 2e-4, "relative energy error {worst}");
    assert!(worst > 0.0);
}

#[test]
fn damping_removes_energy_only_through_the_border_atoms() {
    let (mut net, mut s) = jiggled(32, 24, 0.1, 9);
    let cfg = Config::scene("quick").unwrap();
    let mut d = dynamics(&cfg, &net);
    d.break_length = 1e9;
    d.gamma = 0.5;
    let mut k = ReferenceKernel::new(&net);
    let mut net2 = net.clone();
    let e0 = total_energy(&net, &s, &mut k, &d, &mut net2);
    let dt = d.dt;
    let mut dissipated = 0.0;
    let mut first = true;
    for _ in 0..5000 {
        let (vx0, vy0) = (s.vx.clone(), s.vy.clone());
        let kick = if first { 0.5 * dt } else { dt };
        k.step(&mut net, &mut s, &d, kick, false);
        // Work of the damping force -gamma v(t - dt/2) over the step, on the
        // mean velocity of the step: only damped atoms contribute.
        for a in 0..net.atoms() {
            if net.flags[a] & role::DAMPED != 0 && net.flags[a] & role::FROZEN == 0 {
                let vbar_x = 0.5 * (vx0[a] + s.vx[a]);
                let vbar_y = 0.5 * (vy0[a] + s.vy[a]);
                dissipated += kick * d.gamma * (vx0[a] * vbar_x + vy0[a] * vbar_y);
            }
        }
        first = false;
    }
    let e1 = total_energy(&net, &s, &mut k, &d, &mut net2);
    assert!(
        dissipated > 0.05 * e0,
        "the border must dissipate a real share: {dissipated} of {e0}"
    );
    // Energy balance: E0 - E1 = work of the border damping, up to the O(dt^2)
    // discretisation of that work and of E (1% of the dissipated energy).
    assert!(
        ((e0 - e1) - dissipated).abs() < 1e-2 * dissipated,
        "lost {} dissipated {dissipated}",
        e0 - e1
    );

    // Damping only the border: with gamma on and every velocity outside the
    // border zero, a step changes nothing that an undamped step would not.
    let (net_b, s_b) = jiggled(16, 12, 0.0, 1);
    let mut s_b = s_b;
    for a in 0..net_b.atoms() {
        if net_b.flags[a] & (role::DAMPED | role::FROZEN) == 0 {
            s_b.vx[a] = 0.01 * (a % 7) as f64;
        }
    }
    let (mut n1, mut n2) = (net_b.clone(), net_b.clone());
    let (mut s1, mut s2) = (s_b.clone(), s_b.clone());
    let mut d0 = d;
    d0.gamma = 0.0;
    ReferenceKernel::new(&n1).step(&mut n1, &mut s1, &d, dt, false);
    ReferenceKernel::new(&n2).step(&mut n2, &mut s2, &d0, dt, false);
    assert_eq!(s1, s2, "damping acted on an atom outside the border");
}

fn kernels_agree(rule: fracnet::breaking::BreakRule, damped_rows: usize, grip_rows: usize) {
    let mut cfg = Config::scene("quick").unwrap();
    // Clamp jumps: the loading whose jumps the increments below are sized for.
    cfg.strain.mode = fracnet::protocol::StrainMode::Boundary;
    cfg.lattice.damped_rows = damped_rows;
    cfg.lattice.grip_rows = grip_rows;
    cfg.lattice.nx = 48;
    cfg.lattice.ny = 30;
    cfg.lattice.notch = 10;
    cfg.strain.steps_between = 400;
    // Jumps of 0.0068 x 29 / 2 = 0.0986 at the clamps, just below d* - d:
    // bonds break within the four strain steps.
    cfg.strain.increment = 0.0068;
    if grip_rows > 0 {
        // Jumps of 0.116: every grip bond at the clamps goes past d* and keeps its force.
        cfg.strain.increment = 0.008;
    }
    cfg.dynamics.breaking = rule;
    let run = |kernel| {
        let mut c = cfg.clone();
        c.dynamics.kernel = kernel;
        let mut sim = fracnet::build::simulation(&c).unwrap();
        let row = (0..4).map(|_| sim.strain_step().unwrap()).last().unwrap();
        (sim, row)
    };
    let (a, ra) = run(KernelChoice::Lattice);
    let (b, rb) = run(KernelChoice::Reference);
    assert_eq!(a.kernel_name(), "lattice");
    assert_eq!(b.kernel_name(), "reference");
    let dev = a
        .state()
        .ux
        .iter()
        .zip(&b.state().ux)
        .chain(a.state().uy.iter().zip(&b.state().uy))
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    // Same arithmetic per bond, different summation order of the forces on an
    // atom: differences start at 1 ulp (~1e-16) and grow over 1600 steps of
    // mildly chaotic dynamics; 1e-10 is far above rounding growth and far
    // below any real discrepancy (a missing bond moves atoms by ~1e-3).
    assert!(dev < 1e-10, "max position difference {dev}");
    assert_eq!(ra.broken_total, rb.broken_total);
    assert!(ra.broken_total > 0, "the test must break bonds");
    assert_abs_diff_eq!(ra.stress_sum, rb.stress_sum, epsilon = 1e-10);
    // The window averages sum the kernels' samples (the same bound).
    assert_abs_diff_eq!(ra.stress_sum_mean, rb.stress_sum_mean, epsilon = 1e-10);
    assert_relative_eq!(ra.kinetic_energy_mean, rb.kinetic_energy_mean, max_relative = 1e-10);
    assert_eq!(a.net().bond_state, b.net().bond_state);
    // Each break at the MD step of the positions that were over d*, whichever
    // kernel and check (fused or lagged) found it.
    let when = |s: &fracnet::simulation::Simulation| s.breaks().iter().map(|e| (e.bond, e.md_step)).collect::<Vec<_>>();
    assert_eq!(when(&a), when(&b));
}

#[test]
fn lattice_and_reference_kernels_agree_to_rounding() {
    // The LAMMPS rule (lagged check in the lattice kernel) and the paper's
    // rule (check fused into the force pass): both must match the plain kernel.
    kernels_agree(fracnet::breaking::BreakRule::Lammps, 0, 0);
    kernels_agree(fracnet::breaking::BreakRule::All, 0, 0);
    // Damped rows next to the clamps: bands of one damping per column in the lattice kernel.
    kernels_agree(fracnet::breaking::BreakRule::All, 2, 0);
    // Grips: bonds past d* that never break (rule `all`: the fused check passes
    // over them; rule `lammps`: the lagged check reports them and none breaks).
    kernels_agree(fracnet::breaking::BreakRule::All, 0, 2);
    kernels_agree(fracnet::breaking::BreakRule::Lammps, 0, 2);
}

/// Three strain steps of a 48 x 30 lattice in f64 and in `precision`: the
/// largest |uy| difference at the end and both runs' rows.
fn against_f64(precision: fracnet::integrate::Precision) -> (f64, Vec<Row>, Vec<Row>) {
    let mut cfg = Config::scene("quick").unwrap();
    cfg.lattice.nx = 48;
    cfg.lattice.ny = 30;
    cfg.lattice.notch = 10;
    cfg.strain.steps_between = 400;
    cfg.strain.increment = 0.002;
    cfg.dynamics.kernel = KernelChoice::Lattice;
    let run = |p| {
        let mut c = cfg.clone();
        c.dynamics.precision = p;
        let mut sim = fracnet::build::simulation(&c).unwrap();
        assert_eq!(sim.kernel_precision(), p);
        let rows: Vec<_> = (0..3).map(|_| sim.strain_step().unwrap()).collect();
        (sim, rows)
    };
    let (a, ra) = run(fracnet::integrate::Precision::F64);
    let (b, rb) = run(precision);
    let dev = a
        .state()
        .uy
        .iter()
        .zip(&b.state().uy)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    (dev, ra, rb)
}

#[test]
fn mixed_precision_stays_close_to_f64() {
    let (dev, ra, rb) = against_f64(fracnet::integrate::Precision::Mixed);
    // f32 square root and division: relative force error ~6e-8 per step
    // (half an f32 ulp), on displacements ~0.1 over 1200 steps: ~1e-7 to
    // 1e-6; 1e-5 bounds it with room, and a wrong formula misses by far more.
    assert!(dev < 1e-5 && dev > 0.0, "max |uy_f64 - uy_mixed| = {dev}");
    for (x, y) in ra.iter().zip(&rb) {
        assert!(
            (x.stress_sum - y.stress_sum).abs() < 1e-4 * x.stress_sum.abs().max(1e-3),
            "{x:?} {y:?}"
        );
    }
}

#[test]
fn f32_state_stays_close_to_f64() {
    let (dev, ra, rb) = against_f64(fracnet::integrate::Precision::F32);
    assert_eq!(ra.last().unwrap().broken_total, 0, "a comparison of the elastic part");
    // Displacements reach 0.006 x 29 / 2 = 0.09 at the clamps; f32 rounds
    // them to ~4e-9 and the rest vectors to 3e-8, which the 1200 steps carry
    // into the positions (measured: 1.7e-7). 1e-5 bounds that with room;
    // a wrong force (a missing bond, a wrong sign) moves atoms by 1e-3 or more.
    assert!(dev < 1e-5 && dev > 0.0, "max |uy_f64 - uy_f32| = {dev}");
    for (x, y) in ra.iter().zip(&rb) {
        // Stress: a sum over a clamp row of forces with relative error ~1e-5.
        assert!(
            (x.stress_sum - y.stress_sum).abs() < 1e-3 * x.stress_sum.abs().max(1e-3),
            "{x:?} {y:?}"
        );
    }
}

#[test]
#[should_panic(expected = "handed to the kernel")]
fn a_time_tiled_kernel_refuses_a_state_of_the_wrong_size() {
    let net = Triangular {
        nx: 40,
        ny: 12,
        periodic_x: false,
    }
    .build(1);
    let cfg = Config::scene("quick").unwrap();
    let d = dynamics(&cfg, &net);
    let mut k =
        fracnet::integrate::lattice_kernel::build(&net, 2, fracnet::integrate::Precision::F64, 16, simd()).unwrap();
    // Half the atoms: the tile's raw pointers would run past the end.
    let mut s = State::at_rest(net.atoms() / 2);
    let mut n2 = net.clone();
    k.advance(
        &mut n2,
        &mut s,
        &d,
        32,
        false,
        fracnet::integrate::Sampling::every_step_from(32),
        &mut Default::default(),
    );
}

#[test]
fn the_vector_kernel_matches_the_plain_one_for_every_column_length() {
    // Every path this CPU runs, whatever FRACNET_SIMD says; asking for one it
    // lacks is the one clear error, not a crash, and is reported as skipped.
    let mut paths = Vec::new();
    for choice in [Simd::Portable, Simd::Avx2, Simd::Avx512] {
        match choice.resolve(None) {
            Ok(path) => paths.push(path),
            Err(e) => {
                assert!(e.to_string().contains("dynamics.simd"), "{e}");
                skipped(
                    choice,
                    "the vector kernel against the plain one for every column length",
                );
            }
        }
    }
    let mut worst = std::collections::BTreeMap::new();
    // Columns of 3 to 20 atoms: 1 to 18 mobile rows and 2 to 19 bonds per
    // column chain, so every tail of the 8-lane (f64) and 16-lane (f32)
    // loops and the one-vector columns are met, damped side columns and a
    // damped row next to each clamp included.
    for ny in 3..=20 {
        let (net, s0) = jiggled(6, ny, 0.05, ny as u64);
        let mut cfg = Config::scene("quick").unwrap();
        cfg.lattice.damped_rows = 1;
        let mut d = dynamics(&cfg, &net);
        d.break_length = 1e9; // nothing breaks: the same network throughout
        let mut net = net;
        if ny >= 4 {
            // The rows next to the clamps damped, as `damp_rows` marks them.
            fracnet::lattice::Triangular {
                nx: 6,
                ny,
                periodic_x: false,
            }
            .damp_rows(&mut net, 1);
        }
        let run = |k: &mut dyn Kernel, net: &mut Network| {
            let mut s = s0.clone();
            k.step(net, &mut s, &d, 0.5 * d.dt, false);
            for _ in 0..200 {
                k.step(net, &mut s, &d, d.dt, false);
            }
            s
        };
        let mut n1 = net.clone();
        let plain = run(&mut ReferenceKernel::new(&net), &mut n1);
        let dev = |a: &State| {
            a.ux.iter()
                .zip(&plain.ux)
                .chain(a.uy.iter().zip(&plain.uy))
                .map(|(p, q)| (p - q).abs())
                .fold(0.0, f64::max)
        };
        for &path in &paths {
            let (mut n2, mut n3) = (net.clone(), net.clone());
            let name = path.name();
            let vector = run(
                &mut LatticeKernel::new(&net, 1, fracnet::integrate::Precision::F64, path).unwrap(),
                &mut n2,
            );
            let f32 = run(
                &mut *fracnet::integrate::lattice_kernel::build(&net, 1, fracnet::integrate::Precision::F32, 1, path)
                    .unwrap(),
                &mut n3,
            );
            // f64: the same arithmetic per bond (AVX-512 and AVX2: 1/len to
            // ~1e-16 by Newton steps instead of the IEEE division), another summation
            // order: a few ulps per step over 200 steps of displacements ~0.05,
            // < 1e-13.
            assert!(
                dev(&vector) < 1e-13,
                "ny = {ny}, {name}: f64 lattice kernel off by {}",
                dev(&vector)
            );
            // f32: rounding of the state at 6e-8 relative (positions ~ 20), 1e-5 bounds its growth.
            assert!(
                dev(&f32) < 1e-5,
                "ny = {ny}, {name}: f32 lattice kernel off by {}",
                dev(&f32)
            );
            assert!(dev(&f32) > 0.0, "ny = {ny}, {name}: the f32 kernel ran in f64?");
            worst
                .entry(name)
                .and_modify(|w: &mut (f64, f64)| *w = (w.0.max(dev(&vector)), w.1.max(dev(&f32))))
                .or_insert((dev(&vector), dev(&f32)));
        }
        // A wrong tail would leave an atom unmoved: the atoms did move.
        assert!(plain.ux.iter().zip(&s0.ux).any(|(a, b)| a != b));
    }
    for (name, (f64_dev, f32_dev)) in worst {
        eprintln!("{name}: largest deviation from the plain kernel: f64 {f64_dev:.1e}, f32 {f32_dev:.1e}");
    }
}

#[test]
fn the_phase_times_account_for_every_tile_and_step_and_leave_the_bits_alone() {
    // 64 columns: two strips of the smallest width, so two threads really run.
    let mut cfg = Config::scene("quick").unwrap();
    cfg.lattice.nx = 64;
    cfg.lattice.ny = 24;
    cfg.lattice.notch = 6;
    cfg.strain.steps_between = 100;
    cfg.dynamics.kernel = KernelChoice::Lattice;
    cfg.dynamics.threads = 2;
    let run = |tile: usize, timed: bool| {
        let mut cfg = cfg.clone();
        cfg.dynamics.time_tile = tile;
        let mut sim = fracnet::build::simulation(&cfg).unwrap();
        sim.strain_step().unwrap();
        sim.time_phases(timed);
        sim.advance_plain(100);
        (sim.state().clone(), sim.phase_times())
    };
    for tile in [16, 1] {
        let (plain, none) = run(tile, false);
        assert!(none.is_none(), "no times unless asked for");
        let (timed, phases) = run(tile, true);
        assert_eq!(plain, timed, "timing changes no bit (tile {tile})");
        let p = phases.expect("a two-thread kernel times its threads");
        assert_eq!((p.work.len(), p.wait.len()), (2, 2));
        if tile == 16 {
            // 100 steps in tiles of 16: seven tiles (the last of 4 steps).
            assert_eq!((p.tiles, p.steps), (7, 0));
            assert_eq!(p.wait[0], 0.0, "the first thread waits for no one");
            for (w, q) in p.work.iter().zip(&p.wait) {
                // A thread's work and waits lie within the threads' part (plus a
                // microsecond of clock reads per tile).
                assert!(w + q <= p.parallel + 7e-6, "{p:?}");
            }
        } else {
            // One step per sweep: the first thread's work and waits are the
            // threads' part of every step, read off the same clock reads
            // (1e-9 s: the rounding of the sums in seconds); the second one's
            // lie within the run (its waits span the serial parts), up to the
            // gaps between one step's last clock read and the next one's first
            // (a microsecond per step at most).
            assert_eq!((p.tiles, p.steps), (0, 100));
            assert!((p.work[0] + p.wait[0] - p.parallel).abs() <= 1e-9, "{p:?}");
            assert!(p.work[1] + p.wait[1] <= p.parallel + p.serial + p.setup + 1e-4, "{p:?}");
        }
        assert!(p.setup >= 0.0 && p.serial >= 0.0 && p.parallel > 0.0, "{p:?}");
    }
}
