//! Whole-step timings of the kernels (`fracnet bench`). Setup is kept out of
//! the timed region; each row is the median of several repeats.

use crate::config::{Config, KernelChoice};
use crate::error::Result;
use crate::integrate::{Precision, Simd, VectorIsa};
use crate::lattice::BondState;
use crate::simulation::Simulation;
use serde::Serialize;
use std::time::Instant;

mod machine;
mod networks;

use machine::floor_ms_of;
pub use machine::{
    clock_ghz, compute_floor_ms, port_costs, port_slots_per_atom, vector_ops_per_atom, vector_rate, PortCosts,
};
use networks::data_file_rows;
pub use networks::{networks, DataFile};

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
    /// Vector instructions: "avx512", "avx512-sweeps", "avx2", "avx2-sweeps" or "portable".
    pub simd: String,
    /// Threads used.
    pub threads: usize,
    /// Steps per sweep of memory (time tile; 1: one at a time).
    pub time_tile: usize,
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
    /// LAMMPS ms/step on the same lattice in the same run divided by this
    /// row's (absent when LAMMPS did not run).
    pub speedup_vs_lammps: Option<f64>,
    /// The row's compute floor ([`compute_floor_ms`] of its path, at the
    /// issue rate [`vector_rate`] measures for that path right after the
    /// row), for the lattice kernel; absent for the bond-list kernel.
    pub floor_ms: Option<f64>,
    /// `ms_per_step / floor_ms`.
    pub floor_ratio: Option<f64>,
    /// The floor of the port slots ([`port_slots_per_atom`], the costs
    /// measured right after the row) at the same rate; the AVX-512 path's
    /// only (the others' slow instructions are not measured).
    pub slot_floor_ms: Option<f64>,
    /// `ms_per_step / slot_floor_ms`.
    pub slot_floor_ratio: Option<f64>,
}

/// Memory bandwidth of this machine on the kernel's working set.
#[derive(Clone, Debug, Serialize)]
pub struct Bandwidth {
    /// Lattice name.
    pub lattice: String,
    /// Bytes read and written per pass (4 f64 arrays of the atom count, read and written).
    pub bytes_per_pass: f64,
    /// Median GB/s.
    pub gb_per_s: f64,
    /// Bytes the fused kernel streams per step (positions, velocities read
    /// and written, three alive masks and the mobile mask read).
    pub kernel_bytes_per_step: f64,
    /// The kernel's floor at that bandwidth, ms/step.
    pub floor_ms_per_step: f64,
    /// Steps per sweep of memory of the default time tile.
    pub time_tile: usize,
    /// The memory floor with that tile: the state streams once per tile.
    pub tiled_floor_ms_per_step: f64,
    /// The vector path `simd = "auto"` takes on this CPU ("avx512", "avx2" or "portable").
    pub simd: String,
    /// Vector floating-point instructions per atom-step of that path in
    /// f64, counted in the source ([`vector_ops_per_atom`]).
    pub vector_ops_per_atom: f64,
    /// Nominal clock of this machine (GHz, from /proc/cpuinfo), when known.
    pub clock_ghz: Option<f64>,
    /// Multiplies of that path's registers one core completes per ns, measured ([`vector_rate`]).
    pub vector_rate_per_ns: Option<f64>,
    /// The compute floor on one core: the vector instructions at that rate, ms/step.
    pub compute_floor_ms_per_step: Option<f64>,
}

/// Streams four arrays of the lattice's atom count (read and write, as the
/// kernel does with ux, uy, vx, vy) and reports the bandwidth.
pub fn bandwidth(name: &str, repeats: usize) -> Result<Bandwidth> {
    let cfg = lattice_config(name)?;
    let n = cfg.lattice.nx * cfg.lattice.ny;
    let (mut ux, mut uy, mut vx, mut vy) = (vec![0.0f64; n], vec![1.0f64; n], vec![0.5f64; n], vec![0.25f64; n]);
    let mut times = Vec::new();
    for _ in 0..repeats.max(3) * 10 {
        let t = Instant::now();
        for k in 0..n {
            vx[k] += 1e-3 * ux[k];
            vy[k] += 1e-3 * uy[k];
            ux[k] += 1e-2 * vx[k];
            uy[k] += 1e-2 * vy[k];
        }
        times.push(t.elapsed().as_secs_f64());
    }
    std::hint::black_box((&ux, &uy, &vx, &vy));
    times.sort_by(f64::total_cmp);
    let bytes = 64.0 * n as f64;
    let gbs = bytes / times[times.len() / 2] / 1e9;
    let kernel_bytes = n as f64 * (64.0 + 4.0);
    let tile = crate::integrate::lattice_kernel::DEFAULT_DEPTH;
    let clock = clock_ghz();
    let isa = crate::build::simd(Simd::Auto)?.isa();
    let rate = vector_rate(isa);
    Ok(Bandwidth {
        lattice: name.to_string(),
        bytes_per_pass: bytes,
        gb_per_s: gbs,
        kernel_bytes_per_step: kernel_bytes,
        floor_ms_per_step: kernel_bytes / (gbs * 1e9) * 1e3,
        time_tile: tile,
        tiled_floor_ms_per_step: kernel_bytes / tile as f64 / (gbs * 1e9) * 1e3,
        simd: format!("{isa:?}").to_lowercase(),
        vector_ops_per_atom: vector_ops_per_atom(isa, Precision::F64),
        clock_ghz: clock,
        vector_rate_per_ns: rate,
        compute_floor_ms_per_step: rate.map(|r| compute_floor_ms(n, isa, Precision::F64, 1, r)),
    })
}

/// Serial LAMMPS (`fix bond/break` every step) on the same lattice: `steps`
/// MD steps of one strain step, its loop time only. `Ok(None)` without `lmp`.
pub fn lammps(name: &str, steps: u64) -> Result<Option<BenchRow>> {
    let cfg = lattice_config(name)?;
    let net = crate::build::network(&cfg)?;
    lammps_on(name, &cfg, &net, steps, false)
}

/// Serial LAMMPS on the random network of lattice `name`'s strip and size
/// (`random-NAME.data`, [`DataFile::random_like`]), timed as [`lammps`]:
/// one bond type per bond, the only way its harmonic bonds take a rest
/// length each, and `fix bond/break` every step on bond 1 alone (it takes
/// one Rmax per type): a loop over every bond each step, as on the lattice,
/// but one length tested where the model tests all, so its time is a lower
/// bound of a LAMMPS run of the network.
pub fn lammps_random(name: &str, steps: u64) -> Result<Option<BenchRow>> {
    let cfg = lattice_config(name)?;
    let net = networks::random_strip(&cfg)?;
    lammps_on(&format!("random-{name}.data"), &cfg, &net, steps, true)
}

/// Serial LAMMPS on `net` with the parameters of `cfg` (row label `label`).
fn lammps_on(
    label: &str,
    cfg: &Config,
    net: &crate::lattice::Network,
    steps: u64,
    per_bond: bool,
) -> Result<Option<BenchRow>> {
    let Ok(lmp) = crate::lammps::run::Lammps::find() else {
        return Ok(None);
    };
    let mut cfg = cfg.clone();
    cfg.strain.steps_between = steps;
    let dir = std::env::temp_dir().join(format!("fracnet-bench-{}-{label}", std::process::id()));
    let deck = crate::lammps::deck::generate(
        &cfg,
        net,
        &crate::lammps::deck::DeckOptions {
            strain_steps: Some(1),
            bond_type_per_bond: per_bond,
            ..Default::default()
        },
    );
    crate::lammps::deck::write(&dir, &deck)?;
    let run = lmp
        .run(&dir, 1, 1)
        .map_err(|e| crate::error::Error::Analysis(format!("{e:#}")));
    let _ = std::fs::remove_dir_all(&dir);
    let run = run?;
    let ms = run.loop_seconds * 1e3 / run.loop_steps.max(1) as f64;
    let bonds = net.count(BondState::Intact);
    Ok(Some(BenchRow {
        lattice: label.to_string(),
        atoms: net.present_atoms(),
        bonds,
        kernel: "LAMMPS".into(),
        precision: "f64".into(),
        simd: "-".into(),
        threads: 1,
        time_tile: 1,
        steps: run.loop_steps,
        ms_per_step: ms,
        ms_per_step_min: ms,
        ns_per_bond_step: ms * 1e6 / bonds as f64,
        atom_steps_per_s: net.present_atoms() as f64 / (ms * 1e-3),
        speedup_vs_lammps: Some(1.0),
        floor_ms: None,
        floor_ratio: None,
        slot_floor_ms: None,
        slot_floor_ratio: None,
    }))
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
    let tile = crate::integrate::lattice_kernel::DEFAULT_DEPTH;
    let threads = if cores > 1 { vec![1, cores] } else { vec![1] };
    // One step per sweep (the whole strip in one call) and time tiles, on
    // one thread and on every core; `mixed` at the default `time_tile`.
    for precision in [Precision::F64, Precision::Mixed, Precision::F32] {
        let tiles: &[usize] = if precision == Precision::Mixed {
            &[0]
        } else {
            &[1, tile]
        };
        for &t in &threads {
            for &depth in tiles {
                cases.push((KernelChoice::Lattice, t, precision, depth, Simd::Auto));
            }
        }
    }
    let auto = crate::build::simd(Simd::Auto)?;
    // Each column's step in four sweeps, as before the one pass: the same bits.
    let sweeps = match auto.isa() {
        VectorIsa::Avx512 => Some(Simd::Avx512Sweeps),
        VectorIsa::Avx2 => Some(Simd::Avx2Sweeps),
        VectorIsa::Portable => None,
    };
    if let Some(sweeps) = sweeps {
        cases.push((KernelChoice::Lattice, 1, Precision::F64, 1, sweeps));
        cases.push((KernelChoice::Lattice, 1, Precision::F32, tile, sweeps));
    }
    // What a CPU with fewer vector instructions runs: every slower path this
    // one has, f64 and f32, one thread and every core, one step per sweep.
    let slower: &[Simd] = match auto.isa() {
        VectorIsa::Avx512 => &[Simd::Avx2, Simd::Portable],
        VectorIsa::Avx2 => &[Simd::Portable],
        VectorIsa::Portable => &[],
    };
    for &simd in slower {
        for precision in [Precision::F64, Precision::F32] {
            for &t in &threads {
                cases.push((KernelChoice::Lattice, t, precision, 1, simd));
            }
        }
    }
    for (kernel, threads, precision, time_tile, simd) in cases {
        let mut cfg = lattice_config(name)?;
        cfg.dynamics.simd = simd;
        cfg.dynamics.kernel = kernel;
        cfg.dynamics.threads = threads;
        cfg.dynamics.precision = precision;
        cfg.dynamics.time_tile = time_tile;
        rows.push(time_config(name, &cfg, steps, repeats)?);
    }
    rows.extend(data_file_rows(name, &threads, steps, repeats)?);
    Ok(rows)
}

/// Times `cfg` (a bench lattice, `steps_between` 1): one strain step so that
/// the lattice is stressed and moving, then `repeats` runs of `steps` MD
/// steps (default: about 0.5 s of work each); the row holds their median.
pub fn time_config(name: &str, cfg: &Config, steps: Option<u64>, repeats: usize) -> Result<BenchRow> {
    let mut sim = crate::build::simulation(cfg)?;
    sim.strain_step()?;
    Ok(time_simulation(name, &mut sim, steps, repeats))
}

/// [`time_config`] on a simulation already built and strained.
fn time_simulation(name: &str, sim: &mut Simulation, steps: Option<u64>, repeats: usize) -> BenchRow {
    let atoms = sim.net().present_atoms();
    let bonds = sim.net().count(BondState::Intact);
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
    // The issue rate measured right after the row, under the same load.
    let (precision, threads) = (sim.kernel_precision(), sim.kernel_threads());
    let isa = sim.kernel_simd().isa();
    let rate = (sim.kernel_name() == "lattice").then(|| vector_rate(isa)).flatten();
    let floor_ms = rate.map(|r| compute_floor_ms(atoms, isa, precision, threads, r));
    let slot_floor_ms = rate
        .filter(|_| isa == VectorIsa::Avx512)
        .zip(port_costs())
        .map(|(r, c)| floor_ms_of(atoms, port_slots_per_atom(precision, &c), threads, r));
    BenchRow {
        lattice: name.to_string(),
        atoms,
        bonds,
        kernel: sim.kernel_name().to_string(),
        precision: sim.kernel_precision().name().into(),
        simd: sim.kernel_simd().name().into(),
        threads: sim.kernel_threads(),
        time_tile: sim.kernel_time_tile(),
        steps: n,
        ms_per_step: med * 1e3,
        ms_per_step_min: times[0] * 1e3,
        ns_per_bond_step: med * 1e9 / bonds as f64,
        atom_steps_per_s: atoms as f64 / med,
        speedup_vs_lammps: None,
        floor_ms,
        floor_ratio: floor_ms.map(|f| med * 1e3 / f),
        slot_floor_ms,
        slot_floor_ratio: slot_floor_ms.map(|f| med * 1e3 / f),
    }
}

/// Where the time of the lattice kernel's threads goes on lattice `name`:
/// f64 and f32, on one thread and on every core, at one step per sweep and
/// in tiles of [`DEFAULT_DEPTH`](crate::integrate::lattice_kernel::DEFAULT_DEPTH)
/// steps; `steps` MD steps (default: about 2 s of work) after one strain step.
pub fn phases(name: &str, steps: Option<u64>) -> Result<Vec<(BenchRow, crate::integrate::PhaseTimes)>> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out = Vec::new();
    let threads = if cores > 1 { vec![1, cores] } else { vec![1] };
    let cases = [1, crate::integrate::lattice_kernel::DEFAULT_DEPTH]
        .into_iter()
        .flat_map(|tile| threads.iter().map(move |&t| (t, tile)));
    for precision in [Precision::F64, Precision::F32] {
        for (threads, tile) in cases.clone() {
            let mut cfg = lattice_config(name)?;
            cfg.dynamics.kernel = KernelChoice::Lattice;
            cfg.dynamics.threads = threads;
            cfg.dynamics.precision = precision;
            cfg.dynamics.time_tile = tile;
            let mut sim = crate::build::simulation(&cfg)?;
            sim.strain_step()?;
            // 64 steps for the row's description and a first estimate of the cost.
            let mut row = time_simulation(name, &mut sim, Some(64), 1);
            let n = steps.unwrap_or_else(|| ((2.0 / (row.ms_per_step * 1e-3)) as u64).clamp(64, 1_000_000));
            sim.time_phases(true);
            let t = Instant::now();
            sim.advance_plain(n);
            let wall = t.elapsed().as_secs_f64();
            let Some(ph) = sim.phase_times() else {
                continue;
            };
            row.steps = n;
            row.ms_per_step = wall * 1e3 / n as f64;
            row.floor_ratio = row.floor_ms.map(|f| row.ms_per_step / f);
            out.push((row, ph));
        }
    }
    Ok(out)
}

/// The table of [`phases`]: per row, each phase's share of the wall clock
/// and each thread's work and wait.
pub fn phase_table(rows: &[(BenchRow, crate::integrate::PhaseTimes)]) -> String {
    let mut s = String::from(
        "prec  threads  tile   steps  ms/step   setup  parallel  serial   per thread: work / wait (share of the parallel part)\n",
    );
    for (r, p) in rows {
        let total = p.setup + p.parallel + p.serial;
        let pct = |x: f64| format!("{:>5.1}%", 100.0 * x / total);
        let threads: Vec<String> = p
            .work
            .iter()
            .zip(&p.wait)
            .map(|(w, q)| format!("{:.1}% / {:.1}%", 100.0 * w / p.parallel, 100.0 * q / p.parallel))
            .collect();
        s.push_str(&format!(
            "{:<5} {:>7} {:>5} {:>7} {:>8.3}  {}  {}  {}   {}\n",
            r.precision,
            r.threads,
            r.time_tile,
            r.steps,
            r.ms_per_step,
            pct(p.setup),
            pct(p.parallel),
            pct(p.serial),
            threads.join(", ")
        ));
    }
    s
}

/// Lattices of 8 k to 3.3 M atoms (the paper's aspect, c = 0.3, notched)
/// for the size sweep: (nx, ny).
pub const SWEEP_SIZES: [(usize, usize); 5] = [(200, 41), (448, 91), (1024, 201), (2048, 401), (4096, 801)];

/// The size sweep: the lattice kernel (AVX-512 where the CPU has it) in f64
/// and f32, on one thread and on every core, over [`SWEEP_SIZES`].
pub fn sizes(steps: Option<u64>, repeats: usize) -> Result<Vec<BenchRow>> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = if cores > 1 { vec![1, cores] } else { vec![1] };
    let mut rows = Vec::new();
    for (nx, ny) in SWEEP_SIZES {
        for precision in [Precision::F64, Precision::F32] {
            for &t in &threads {
                let cfg = shape_config(nx, ny, precision, t, 0, Simd::Auto)?;
                rows.push(time_config(&format!("{nx}x{ny}"), &cfg, steps, repeats)?);
            }
        }
    }
    Ok(rows)
}

/// About 205 000 atoms in columns of 51 to 801 (nx, ny), for the column sweep.
pub const COLUMN_SHAPES: [(usize, usize); 5] = [(4096, 51), (2048, 101), (1024, 201), (512, 401), (256, 801)];

/// The column sweep: the same atom count in columns of [`COLUMN_SHAPES`],
/// one thread, one step per sweep, f64 and f32, on every vector path this
/// CPU runs (AVX-512 and AVX2, each in one pass and in four sweeps, and
/// portable): what a
/// column costs beyond its atoms.
pub fn columns(steps: Option<u64>, repeats: usize) -> Result<Vec<BenchRow>> {
    let paths: Vec<Simd> = Simd::PATHS.into_iter().filter(|p| p.resolve(None).is_ok()).collect();
    let mut rows = Vec::new();
    for (nx, ny) in COLUMN_SHAPES {
        for precision in [Precision::F64, Precision::F32] {
            for &simd in &paths {
                let cfg = shape_config(nx, ny, precision, 1, 1, simd)?;
                rows.push(time_config(&format!("{nx}x{ny}"), &cfg, steps, repeats)?);
            }
        }
    }
    Ok(rows)
}

/// The paper scene on an `nx` x `ny` lattice (notch ny / 4, the paper's
/// clamp jump de H / 2 = 0.0725 at every height) for the sweeps.
fn shape_config(nx: usize, ny: usize, precision: Precision, threads: usize, tile: usize, simd: Simd) -> Result<Config> {
    let mut cfg = lattice_config("paper")?;
    cfg.lattice.nx = nx;
    cfg.lattice.ny = ny;
    cfg.lattice.notch = ny / 4;
    cfg.strain.increment = 0.000725 * 200.0 / (ny - 1) as f64;
    cfg.dynamics.kernel = KernelChoice::Lattice;
    cfg.dynamics.precision = precision;
    cfg.dynamics.threads = threads;
    cfg.dynamics.time_tile = tile;
    cfg.dynamics.simd = simd;
    Ok(cfg)
}

/// One thread against every core, timed in turns (1, 2, 1, 2, ...) so that
/// the neighbours' load falls on both alike.
#[derive(Clone, Debug, Serialize)]
pub struct Interleaved {
    /// Lattice name.
    pub lattice: String,
    /// Precision.
    pub precision: String,
    /// Threads of the second of each pair.
    pub threads: usize,
    /// ms/step of each one-thread run, in order.
    pub one_thread_ms: Vec<f64>,
    /// ms/step of each run on `threads`, in order.
    pub many_threads_ms: Vec<f64>,
    /// Median over the pairs of (one thread / `threads`): the speed-up.
    pub median_speedup: f64,
}

/// [`Interleaved`] for f64 and f32 on lattice `name`: `pairs` pairs of runs
/// of `repeats` repeats each, at the default time tile (what a run takes).
pub fn interleaved(name: &str, pairs: usize, steps: Option<u64>, repeats: usize) -> Result<Vec<Interleaved>> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out = Vec::new();
    for precision in [Precision::F64, Precision::F32] {
        let cfg = |threads: usize| -> Result<Config> {
            let mut c = lattice_config(name)?;
            c.dynamics.kernel = KernelChoice::Lattice;
            c.dynamics.precision = precision;
            c.dynamics.threads = threads;
            c.dynamics.time_tile = 0;
            Ok(c)
        };
        let (one, many) = (cfg(1)?, cfg(cores)?);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for _ in 0..pairs.max(1) {
            a.push(time_config(name, &one, steps, repeats)?.ms_per_step);
            b.push(time_config(name, &many, steps, repeats)?.ms_per_step);
        }
        let mut ratios: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x / y).collect();
        ratios.sort_by(f64::total_cmp);
        out.push(Interleaved {
            lattice: name.to_string(),
            precision: precision.name().into(),
            threads: cores,
            one_thread_ms: a,
            many_threads_ms: b,
            median_speedup: ratios[ratios.len() / 2],
        });
    }
    Ok(out)
}

/// The rows as an aligned text table.
pub fn table(rows: &[BenchRow]) -> String {
    let mut s = format!(
        "{:<8} {:>8} {:>8} {:<10} {:<5} {:<13} {:>7} {:>5} {:>10} {:>10} {:>9} {:>14} {:>9} {:>7} {:>7}\n",
        "lattice",
        "atoms",
        "bonds",
        "kernel",
        "prec",
        "simd",
        "threads",
        "tile",
        "ms/step",
        "ns/bond",
        "ns/atom",
        "atom-steps/s",
        "vs LAMMPS",
        "/floor",
        "/slots"
    );
    for r in rows {
        s += &format!(
            "{:<8} {:>8} {:>8} {:<10} {:<5} {:<13} {:>7} {:>5} {:>10.3} {:>10.2} {:>9.2} {:>14.3e} {:>9} {:>7} {:>7}\n",
            r.lattice,
            r.atoms,
            r.bonds,
            r.kernel,
            r.precision,
            r.simd,
            r.threads,
            r.time_tile,
            r.ms_per_step,
            r.ns_per_bond_step,
            1e9 / r.atom_steps_per_s,
            r.atom_steps_per_s,
            r.speedup_vs_lammps.map_or("-".to_string(), |x| format!("{x:.1}x")),
            r.floor_ratio.map_or("-".to_string(), |x| format!("{x:.2}x")),
            r.slot_floor_ratio.map_or("-".to_string(), |x| format!("{x:.2}x"))
        );
    }
    s
}
