//! Criterion benchmarks of the kernels, on the quick lattice (8 000 atoms,
//! cache-resident) and the paper lattice (205 000 atoms): each iteration is
//! one run of 32 MD steps (a time tile; the f32 kernel rounds the state in
//! and widens it out once per run), reported per step through the
//! throughput. Setup (lattice, one strain step) stays out of the timing.
//!
//!     cargo bench --bench kernels

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use fracnet::config::{Config, KernelChoice};
use fracnet::integrate::Precision;
use fracnet::simulation::Simulation;

/// MD steps per iteration.
const STEPS: u64 = 32;

fn sim(scene: &str, kernel: KernelChoice, precision: Precision, threads: usize) -> Simulation {
    let mut cfg = Config::scene(scene).expect("built in");
    cfg.strain.steps_between = 1;
    cfg.dynamics.kernel = kernel;
    cfg.dynamics.precision = precision;
    cfg.dynamics.threads = threads;
    let mut s = fracnet::build::simulation(&cfg).expect("valid");
    s.strain_step().unwrap();
    s.advance_plain(5);
    s
}

fn kernels(c: &mut Criterion) {
    for scene in ["quick", "paper"] {
        let mut g = c.benchmark_group(format!("md_step/{scene}"));
        g.sample_size(20);
        g.throughput(Throughput::Elements(STEPS));
        for (name, kernel, precision, threads) in [
            ("lattice-f64-1t", KernelChoice::Lattice, Precision::F64, 1),
            ("lattice-mixed-1t", KernelChoice::Lattice, Precision::Mixed, 1),
            ("lattice-f32-1t", KernelChoice::Lattice, Precision::F32, 1),
            ("lattice-f64-2t", KernelChoice::Lattice, Precision::F64, 2),
            ("lattice-f32-2t", KernelChoice::Lattice, Precision::F32, 2),
            ("bond-list-f64", KernelChoice::Reference, Precision::F64, 1),
        ] {
            let mut s = sim(scene, kernel, precision, threads);
            g.bench_function(name, |b| b.iter(|| s.advance_plain(STEPS)));
        }
        g.finish();
    }
}

criterion_group!(benches, kernels);
criterion_main!(benches);
