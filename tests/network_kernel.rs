//! The network kernel (`dynamics.kernel = "network"`, any network) against
//! the reference loop it must follow: to the bit on the portable path (the
//! same IEEE operations in the same order), to rounding on the vector paths
//! (1/len from the hardware's estimate and Newton steps); the same bits for
//! any thread count; its order of the atoms invisible (bond ids, the breaks'
//! steps, the state in the network's numbering); f32 and `mixed` within
//! their precision; a lattice read back from its data file as the lattice
//! kernel runs it. `.ci/run` runs this file on every vector path of the CPU.

mod common;

use fracnet::breaking::BreakRule;
use fracnet::config::{Config, KernelChoice};
use fracnet::integrate::{Precision, VectorIsa};
use fracnet::simulation::Simulation;

/// The 48 x 30 notched porous lattice of the kernel tests, loaded by clamp
/// jumps that break bonds within four strain steps.
fn scene(rule: BreakRule, edit: impl Fn(&mut Config)) -> Config {
    let mut cfg = Config::scene("quick").unwrap();
    cfg.strain.mode = fracnet::protocol::StrainMode::Boundary;
    cfg.lattice.nx = 48;
    cfg.lattice.ny = 30;
    cfg.lattice.notch = 10;
    cfg.lattice.damped_rows = 0;
    cfg.strain.steps_between = 400;
    // Jumps of 0.0068 x 29 / 2 = 0.0986 at the clamps, just below d* - d:
    // bonds break within the four strain steps.
    cfg.strain.increment = 0.0068;
    cfg.dynamics.breaking = rule;
    edit(&mut cfg);
    cfg
}

/// Four strain steps of `cfg` on `kernel` in `precision` on `threads` threads.
fn run(cfg: &Config, kernel: KernelChoice, precision: Precision, threads: usize) -> Simulation {
    let mut c = cfg.clone();
    c.dynamics.kernel = kernel;
    c.dynamics.precision = precision;
    c.dynamics.threads = threads;
    let mut sim = fracnet::build::simulation(&c).unwrap();
    for _ in 0..4 {
        sim.strain_step().unwrap();
    }
    sim
}

/// The largest difference of the displacements.
fn deviation(a: &Simulation, b: &Simulation) -> f64 {
    let (s, t) = (a.state(), b.state());
    s.ux.iter()
        .zip(&t.ux)
        .chain(s.uy.iter().zip(&t.uy))
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

/// (bond, MD step) of every break.
fn breaks(s: &Simulation) -> Vec<(u32, u64)> {
    s.breaks().iter().map(|e| (e.bond, e.md_step)).collect()
}

/// A variant of the scene: its name, its rule and its change.
type Case = (&'static str, BreakRule, fn(&mut Config));

#[test]
fn the_network_kernel_follows_the_reference_loop() {
    let cases: [Case; 6] = [
        ("rule all", BreakRule::All, |_| {}),
        ("rule lammps", BreakRule::Lammps, |_| {}),
        ("damped rows", BreakRule::All, |c| c.lattice.damped_rows = 2),
        // Jumps of 0.116: every grip bond at the clamps goes past d* and keeps its force.
        ("grips", BreakRule::All, |c| {
            c.lattice.grip_rows = 2;
            c.strain.increment = 0.008;
        }),
        ("thermostat", BreakRule::All, |c| c.thermostat.t_star = Some(20.0)),
        ("ramp", BreakRule::All, |c| c.strain.ramp = true),
    ];
    for (name, rule, edit) in cases {
        let cfg = scene(rule, edit);
        let reference = run(&cfg, KernelChoice::Reference, Precision::F64, 1);
        let network = run(&cfg, KernelChoice::Network, Precision::F64, 1);
        assert_eq!(network.kernel_name(), "network");
        assert!(
            !reference.breaks().is_empty() || name == "ramp",
            "{name}: the test must break bonds"
        );
        if network.kernel_simd().isa() == VectorIsa::Portable {
            // The reference's operations in its order: the same bits.
            assert_eq!(reference.state(), network.state(), "{name}");
        } else {
            // 1/len to ~1e-16 instead of the IEEE quotient: differences start
            // at an ulp and grow over 1600 steps of mildly chaotic dynamics
            // (measured 1e-16 to 7e-16 on AVX-512 and AVX2); 1e-10 leaves room
            // for that growth on longer runs and is far below a real
            // discrepancy (a missing bond moves atoms by ~1e-3).
            let dev = deviation(&reference, &network);
            eprintln!("{name}: largest position difference {dev:.1e}");
            assert!(dev < 1e-10, "{name}: positions differ by {dev}");
        }
        assert_eq!(breaks(&reference), breaks(&network), "{name}");
        assert_eq!(reference.net().bond_state, network.net().bond_state, "{name}");
    }
}

#[test]
fn threads_change_no_bit() {
    let cfg = scene(BreakRule::All, |c| c.thermostat.t_star = Some(5.0));
    for precision in [Precision::F64, Precision::Mixed, Precision::F32] {
        let one = run(&cfg, KernelChoice::Network, precision, 1);
        for threads in [2, 3] {
            let many = run(&cfg, KernelChoice::Network, precision, threads);
            assert_eq!(many.kernel_threads(), threads);
            assert_eq!(one.state(), many.state(), "{} on {threads} threads", precision.name());
            assert_eq!(breaks(&one), breaks(&many));
        }
    }
}

#[test]
fn f32_and_mixed_follow_f64_to_their_precision() {
    let cfg = scene(BreakRule::All, |_| {});
    let f64_run = run(&cfg, KernelChoice::Network, Precision::F64, 1);
    for (precision, bound) in [
        // The force factor at f32 precision (~1e-7 relative) on an f64 state:
        // measured 2.8e-8 (AVX-512), 1.8e-9 (portable: f32 square root and
        // division), 8.5e-15 (AVX2: two Newton steps from 12 bits, 24 bits
        // and more); the bound leaves a factor of 35.
        (Precision::Mixed, 1e-6),
        // State and arithmetic in f32 (displacements ~0.1, ulp ~1e-8, over
        // 1600 steps): measured 3.8e-7 to 4.1e-7 on the three paths; a
        // factor of 25.
        (Precision::F32, 1e-5),
    ] {
        let other = run(&cfg, KernelChoice::Network, precision, 1);
        assert_eq!(other.kernel_precision(), precision);
        let dev = deviation(&f64_run, &other);
        eprintln!("{}: largest position difference from f64 {dev:.1e}", precision.name());
        assert!(dev < bound, "{}: positions differ by {dev}", precision.name());
        // Breaks near d* may move by a step in a lower precision, not in number.
        let (a, b) = (f64_run.breaks().len() as f64, other.breaks().len() as f64);
        assert!(
            (a - b).abs() <= 0.05 * a,
            "{}: {a} against {b} breaks",
            precision.name()
        );
    }
}

#[test]
fn a_lattice_read_back_from_its_data_file_runs_as_on_the_lattice_kernel() {
    let cfg = scene(BreakRule::All, |c| c.lattice.damped_rows = 1);
    let lattice = run(&cfg, KernelChoice::Lattice, Precision::F64, 1);
    let net = fracnet::build::network(&cfg).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("lattice.data");
    fracnet::lammps::data::write(&path, &net, &fracnet::integrate::State::at_rest(net.atoms()), "test").unwrap();
    let mut file_cfg = cfg.clone();
    file_cfg.lattice.file = Some(path);
    file_cfg.lattice.porosity = 0.0;
    let network = run(&file_cfg, KernelChoice::Auto, Precision::F64, 1);
    assert_eq!(
        network.kernel_name(),
        "network",
        "auto picks the network kernel for a data file"
    );
    // The file holds the present atoms in order and the intact bonds: map the
    // lattice's atoms onto the file's.
    let present: Vec<usize> = (0..net.atoms())
        .filter(|&a| net.flags[a] & fracnet::lattice::role::REMOVED == 0)
        .collect();
    let dev = present
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let (s, t) = (lattice.state(), network.state());
            (s.ux[a] - t.ux[k]).abs().max((s.uy[a] - t.uy[k]).abs())
        })
        .fold(0.0, f64::max);
    eprintln!("lattice kernel against the network kernel on the data file: {dev:.1e}");
    // Same model; the coordinates' 17-digit round trip and the sums' order
    // differ at ~1e-16, grown over 1600 steps (measured 5.2e-15 to 5.3e-15
    // on the three paths): 1e-10 as between the kernels.
    assert!(dev < 1e-10, "positions differ by {dev}");
    assert_eq!(lattice.breaks().len(), network.breaks().len());
}

/// A random network (Delaunay of random points, `fracnet network random`)
/// as `fracnet run --lattice` reads it: bonds of many lengths and
/// directions, atoms of 3 to 9 or more neighbours.
fn random_network(seed: u64) -> (Config, tempfile::TempDir) {
    let net = fracnet::random_network::RandomStrip {
        nx: 40,
        ny: 30,
        notch: 8,
        seed,
    }
    .build()
    .unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("random.data");
    fracnet::lammps::data::write(&path, &net, &fracnet::integrate::State::at_rest(net.atoms()), "test").unwrap();
    let mut cfg = Config::scene("quick").unwrap();
    cfg.lattice.file = Some(path);
    cfg.lattice.porosity = 0.0;
    cfg.strain.steps_between = 400;
    // Affine steps of 0.01: bonds break from the second step on.
    cfg.strain.increment = 0.01;
    (cfg, tmp)
}

#[test]
fn on_a_random_network_the_kernel_follows_the_reference_on_any_thread_count() {
    for seed in [1, 2] {
        let (cfg, _tmp) = random_network(seed);
        let reference = run(&cfg, KernelChoice::Reference, Precision::F64, 1);
        let rest = &reference.net().rest_length;
        assert!(rest.iter().any(|&r| (r - 1.0).abs() > 0.2), "bonds of many lengths");
        let network = run(&cfg, KernelChoice::Network, Precision::F64, 1);
        assert!(!reference.breaks().is_empty(), "seed {seed}: the test must break bonds");
        if network.kernel_simd().isa() == VectorIsa::Portable {
            assert_eq!(reference.state(), network.state(), "seed {seed}");
        } else {
            let dev = deviation(&reference, &network);
            eprintln!("random network seed {seed}: largest position difference {dev:.1e}");
            // As on the lattice (the same arithmetic per bond; measured 7.8e-16
            // on AVX-512 for both seeds).
            assert!(dev < 1e-10, "seed {seed}: positions differ by {dev}");
        }
        assert_eq!(breaks(&reference), breaks(&network), "seed {seed}");
        for threads in [2, 3] {
            let many = run(&cfg, KernelChoice::Network, Precision::F64, threads);
            assert_eq!(network.state(), many.state(), "seed {seed}, {threads} threads");
            assert_eq!(breaks(&network), breaks(&many));
        }
    }
}

#[test]
fn a_lattice_reads_its_neighbours_with_vector_loads_and_a_random_network_gathers() {
    use fracnet::integrate::network_kernel::{NetworkKernel, Order};
    let simd = fracnet::build::simd(fracnet::integrate::Simd::Auto).unwrap();
    let lattice = fracnet::build::network(&scene(BreakRule::All, |_| {})).unwrap();
    let share = |net, order| NetworkKernel::<f64>::with_order(net, 1, Precision::F64, simd, order).offset_share();
    // The 48 x 30 porous lattice in slabs: every row of one offset but a few
    // of the blocks that hold the end of one column of 28 mobile atoms and
    // the start of the next (most blocks here), the notch's and the clamps'.
    // Measured 0.965; 0.83 when the bonds such a block has left at a few
    // offsets are gathered instead (`GATHER_ROWS`), hence the bound between.
    let on_lattice = share(&lattice, Order::Auto);
    eprintln!("rows of one offset: lattice {on_lattice:.3}");
    assert!(on_lattice > 0.9, "lattice: {on_lattice}");
    let random = fracnet::random_network::RandomStrip {
        nx: 40,
        ny: 30,
        notch: 8,
        seed: 1,
    }
    .build()
    .unwrap();
    // Delaunay neighbours share offsets by chance only (measured 0.018):
    // `Auto` then takes the order by bond count, whose rows gather.
    let slabs = share(&random, Order::Slabs);
    eprintln!("rows of one offset: random network in slabs {slabs:.3}");
    assert!(slabs < 0.5, "random network in slabs: {slabs}");
    assert_eq!(share(&random, Order::Auto), share(&random, Order::ByBonds));
}
