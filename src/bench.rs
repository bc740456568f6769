//! Whole-step timings of the kernels (`fracnet bench`). Setup is kept out of
//! the timed region; each row is the median of several repeats.

use crate::config::{Config, KernelChoice};
use crate::error::Result;
use crate::integrate::Precision;
use crate::lattice::BondState;
use crate::simulation::Simulation;
use serde::Serialize;
use std::time::Instant;

/// One row of the bench table.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// Lattice name.
    pub lattice: String,
    /// Atoms present.
    pub atoms: usize,
    /// Intact bonds.
    pub bonds: usize,
    /// Kernel.
    pub kernel: String,
    /// Floating-point precision.
    pub precision: String,
    /// Threads used.
    pub threads: usize,
    /// MD steps per repeat.
    pub steps: u64,
    /// Median milliseconds per MD step.
    pub ms_per_step: f64,
    /// Fastest repeat, ms per step.
    pub ms_per_step_min: f64,
    /// Nanoseconds per intact bond and step.
    pub ns_per_bond_step: f64,
    /// Atom-steps per second.
    pub atom_steps_per_s: f64,
}

/// The configuration of a bench lattice: `paper` or `quick`.
pub fn lattice_config(name: &str) -> Result<Config> {
    let mut cfg = Config::scene(name)?;
    cfg.strain.steps_between = 1;
    Ok(cfg)
}

/// Times the native kernels on a lattice.
pub fn native(name: &str, steps: Option<u64>, repeats: usize) -> Result<Vec<BenchRow>> {
    let mut rows = Vec::new();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut cases = Vec::new();
    for precision in [Precision::F64, Precision::Mixed] {
        cases.push((KernelChoice::Lattice, 1, precision));
        if cores > 1 {
            cases.push((KernelChoice::Lattice, cores, precision));
        }
    }
    cases.push((KernelChoice::BondList, 1, Precision::F64));
    for (kernel, threads, precision) in cases {
        let mut cfg = lattice_config(name)?;
        cfg.dynamics.kernel = kernel;
        cfg.dynamics.threads = threads;
        cfg.dynamics.precision = precision;
        let mut sim = Simulation::new(&cfg)?;
        // One strain step so that the lattice is stressed and moving.
        sim.strain_step();
        let atoms = sim.net.present_atoms();
        let bonds = sim.net.count(BondState::Intact);
        let n = steps.unwrap_or_else(|| ((2.5e8 / (bonds.max(1) as f64)) as u64).clamp(10, 100_000));
        let mut times = Vec::with_capacity(repeats);
        sim.advance_plain(n.min(20));
        for _ in 0..repeats {
            let t = Instant::now();
            sim.advance_plain(n);
            times.push(t.elapsed().as_secs_f64() / n as f64);
        }
        times.sort_by(f64::total_cmp);
        let med = times[times.len() / 2];
        rows.push(BenchRow {
            lattice: name.to_string(),
            atoms,
            bonds,
            kernel: sim.kernel_name().to_string(),
            precision: match sim.kernel_precision() {
                Precision::F64 => "f64".into(),
                Precision::Mixed => "mixed".into(),
            },
            threads: sim.kernel_threads(),
            steps: n,
            ms_per_step: med * 1e3,
            ms_per_step_min: times[0] * 1e3,
            ns_per_bond_step: med * 1e9 / bonds as f64,
            atom_steps_per_s: atoms as f64 / med,
        });
    }
    Ok(rows)
}

/// The rows as an aligned text table.
pub fn table(rows: &[BenchRow]) -> String {
    let mut s = format!(
        "{:<8} {:>8} {:>8} {:<10} {:<5} {:>7} {:>10} {:>10} {:>14}\n",
        "lattice", "atoms", "bonds", "kernel", "prec", "threads", "ms/step", "ns/bond", "atom-steps/s"
    );
    for r in rows {
        s += &format!(
            "{:<8} {:>8} {:>8} {:<10} {:<5} {:>7} {:>10.3} {:>10.2} {:>14.3e}\n",
            r.lattice,
            r.atoms,
            r.bonds,
            r.kernel,
            r.precision,
            r.threads,
            r.ms_per_step,
            r.ns_per_bond_step,
            r.atom_steps_per_s
        );
    }
    s
}
