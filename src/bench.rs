//! Whole-step timings of the kernels (`fracnet bench`). Setup is kept out of
//! the timed region; each row is the median of several repeats.

use crate::config::{Config, KernelChoice};
use crate::error::Result;
use crate::integrate::{Precision, Simd};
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
    /// Vector instructions: "avx512" or "portable".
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
    /// The row's compute floor ([`compute_floor_ms`], at the issue rate
    /// [`vector_rate`] measures right after the row), for the AVX-512
    /// lattice kernel; absent elsewhere.
    pub floor_ms: Option<f64>,
    /// `ms_per_step / floor_ms`.
    pub floor_ratio: Option<f64>,
    /// The floor of the port slots ([`port_slots_per_atom`], the costs
    /// measured right after the row) at the same rate; absent where
    /// `floor_ms` is.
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
    /// Vector floating-point instructions per atom-step of the AVX-512
    /// path in f64, counted in the source ([`vector_ops_per_atom`]).
    pub vector_ops_per_atom: f64,
    /// Nominal clock of this machine (GHz, from /proc/cpuinfo), when known.
    pub clock_ghz: Option<f64>,
    /// 512-bit multiplies one core completes per ns, measured ([`vector_rate`]).
    pub vector_rate_per_ns: Option<f64>,
    /// The compute floor on one core: the vector instructions at that rate, ms/step.
    pub compute_floor_ms_per_step: Option<f64>,
}

/// AVX-512 FP instructions per atom-step of the AVX-512 path in
/// `precision`, counted in `integrate/lattice_kernel/column_pass.rs` (the
/// one pass over a column's rows; `objdump -d` of its loop over whole
/// registers agrees): a register of bonds costs 13 + 3 per Newton step (r:
/// 4, r^2: 3, the breaking test's compare: 1, 1/len: 1 + 1 and 3 per Newton
/// step, factor: 1, force: 2; two Newton steps in f64, one in `mixed` and
/// f32, where the last step folded into the factor leaves no r^2/2 to
/// take: one less), less one in f32 where r^2 is one multiply and one fused
/// multiply-add; three registers of bonds per register of atoms, less one
/// for the chain's r (its rest vector has no x); the chain's share of the
/// atoms adds 6 (two lane shifts, two subtractions, two additions), the
/// diagonals' 10 (four additions to the owners; two lane shifts and four
/// subtractions for the partners), kick and drift 8 (no damping in the
/// interior: v + kick f, then u + dt v; 4 fused in f32); all per register
/// of 8 (f64) or 16 (f32) atoms. f64: 10.0, mixed: 8.5, f32: 3.8.
pub fn vector_ops_per_atom(precision: Precision) -> f64 {
    let (block, lanes) = block_and_lanes(precision);
    let kick_drift = if precision == Precision::F32 { 4.0 } else { 8.0 };
    (3.0 * block - 1.0 + 6.0 + 10.0 + kick_drift) / lanes
}

/// The instructions of one register of bonds ([`vector_ops_per_atom`]) and
/// the atoms per register.
fn block_and_lanes(precision: Precision) -> (f64, f64) {
    let (newton, fused, lanes) = match precision {
        Precision::F64 => (2.0, 0.0, 8.0),
        Precision::Mixed => (1.0, 0.0, 8.0),
        Precision::F32 => (1.0, 1.0, 16.0),
    };
    let half_r2 = if newton > 1.0 { 1.0 } else { 0.0 };
    (12.0 + half_r2 + 3.0 * newton - fused, lanes)
}

/// The port slots per atom-step of the AVX-512 path: the instructions of
/// [`vector_ops_per_atom`], each reciprocal square root and breaking test at
/// its measured cost in multiply slots instead of one ([`PortCosts`]), and the
/// three alive-mask byte tests per register that the count leaves out.
pub fn port_slots_per_atom(precision: Precision, c: &PortCosts) -> f64 {
    let (_, lanes) = block_and_lanes(precision);
    let rsqrt = match precision {
        Precision::F32 => c.rsqrt14_ps,
        Precision::F64 | Precision::Mixed => c.rsqrt14_pd,
    };
    // Never below the count: a measurement that a neighbour's load made
    // noisy can put an instruction under the slot it takes at least.
    let extra = 3.0 * ((rsqrt - 1.0).max(0.0) + (c.compare_and_test - 1.0).max(0.0) + c.byte_test.max(0.0));
    vector_ops_per_atom(precision) + extra / lanes
}

/// The compute floor of `atoms` atom-steps on `threads` cores: the vector
/// instructions of [`vector_ops_per_atom`] at `rate` per ns per core (see
/// [`vector_rate`]), ms per step.
pub fn compute_floor_ms(atoms: usize, precision: Precision, threads: usize, rate: f64) -> f64 {
    floor_ms_of(atoms, vector_ops_per_atom(precision), threads, rate)
}

/// `per_atom` multiply slots on each of `atoms` at `rate` per ns on each of
/// `threads` cores, ms.
fn floor_ms_of(atoms: usize, per_atom: f64, threads: usize, rate: f64) -> f64 {
    atoms as f64 * per_atom / (rate * 1e9) * 1e3 / threads.max(1) as f64
}

/// How many independent 512-bit multiplies one core completes per ns now
/// (`None` without AVX-512): twelve independent chains of `vmulps` (more
/// than the two FP ports times their four cycles of latency, so only the
/// ports limit), the best of seven runs of 4e5 rounds (about 2 ms each, so
/// that the neighbours' share of the core is mostly left out). Two per
/// cycle at the clock the core runs 512-bit code at: the issue rate the
/// floors assume, measured instead of read from the nominal clock.
pub fn vector_rate() -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    if crate::integrate::simd::avx512_available() {
        const ROUNDS: usize = 400_000;
        let best = (0..7)
            .map(|_| {
                let t = Instant::now();
                // SAFETY: the CPU has AVX-512 F (checked above).
                std::hint::black_box(unsafe { multiply_chains(ROUNDS) });
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min);
        return Some(12.0 * ROUNDS as f64 / best / 1e9);
    }
    None
}

/// Twelve chains of `rounds` dependent 512-bit multiplies each.
///
/// # Safety
/// The CPU has AVX-512 F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn multiply_chains(rounds: usize) -> f32 {
    use std::arch::x86_64::*;
    let a = _mm512_set1_ps(std::hint::black_box(1.000_000_1));
    let mut x = [_mm512_set1_ps(1.0); 12];
    for _ in 0..rounds {
        for x in x.iter_mut() {
            *x = _mm512_mul_ps(*x, a);
        }
    }
    let s = x.iter().fold(_mm512_setzero_ps(), |s, &x| _mm512_add_ps(s, x));
    _mm512_reduce_add_ps(s)
}

/// What the instructions of the kernel that are not plain 512-bit
/// arithmetic cost on the two vector ports, in multiply slots (the port time
/// of one independent `vmulps`), measured: four of them next to sixteen
/// independent multiplies per round, the time they add to the multiplies
/// alone, per instruction (the best of five runs each). The count of
/// [`vector_ops_per_atom`] takes each reciprocal square root and each
/// compare of the breaking test as one slot, the mask test after it and the
/// byte tests of the alive masks as none.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PortCosts {
    /// `vrsqrt14ps` (f32): the 14-bit reciprocal square root.
    pub rsqrt14_ps: f64,
    /// `vrsqrt14pd` (f64 and `mixed`).
    pub rsqrt14_pd: f64,
    /// A compare into a mask register and `kortestw` of it (the fused breaking test).
    pub compare_and_test: f64,
    /// `vptestmb` of sixteen bytes (an alive mask).
    pub byte_test: f64,
    /// `vpermt2ps`, the lane shift of the chain and the diagonals (counted as 1).
    pub lane_shift: f64,
}

/// [`PortCosts`] on this core now (`None` without AVX-512).
pub fn port_costs() -> Option<PortCosts> {
    #[cfg(target_arch = "x86_64")]
    if crate::integrate::simd::avx512_available() {
        let best = |f: unsafe fn(u64)| {
            (0..5)
                .map(|_| {
                    let t = Instant::now();
                    // SAFETY: the CPU has AVX-512 F/BW/VL (checked above).
                    unsafe { f(PORT_ROUNDS) };
                    t.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let alone = best(port_loops::multiplies);
        let slot = alone / 16.0;
        // The time the four instructions add to the round, in slots, per instruction.
        let cost = |t: f64| (t - alone) / slot / 4.0;
        return Some(PortCosts {
            rsqrt14_ps: cost(best(port_loops::rsqrt14_ps)),
            rsqrt14_pd: cost(best(port_loops::rsqrt14_pd)),
            compare_and_test: cost(best(port_loops::compare_and_test)),
            byte_test: cost(best(port_loops::byte_test)),
            lane_shift: cost(best(port_loops::lane_shift)),
        });
    }
    None
}

/// Rounds of each loop of [`port_costs`] (~2 ms each at two multiplies per ns).
const PORT_ROUNDS: u64 = 200_000;

/// The loops [`port_costs`] times: sixteen independent multiplies per
/// round, alone or with four of the instruction measured (independent of
/// each other and of the multiplies).
#[cfg(target_arch = "x86_64")]
mod port_loops {
    use std::arch::asm;

    macro_rules! port_loop {
        ($name:ident, [$($extra:literal),*]) => {
            /// # Safety
            /// The CPU has AVX-512 F/BW/VL.
            #[target_feature(enable = "avx512f,avx512bw,avx512vl")]
            pub(super) unsafe fn $name(rounds: u64) {
                asm!(
                    "vxorps zmm8, zmm8, zmm8",
                    "vxorps zmm9, zmm9, zmm9",
                    "vxorps xmm22, xmm22, xmm22",
                    "2:",
                    $($extra,)*
                    "vmulps zmm0, zmm8, zmm9", "vmulps zmm1, zmm8, zmm9", "vmulps zmm2, zmm8, zmm9", "vmulps zmm3, zmm8, zmm9",
                    "vmulps zmm4, zmm8, zmm9", "vmulps zmm5, zmm8, zmm9", "vmulps zmm6, zmm8, zmm9", "vmulps zmm7, zmm8, zmm9",
                    "vmulps zmm10, zmm8, zmm9", "vmulps zmm11, zmm8, zmm9", "vmulps zmm12, zmm8, zmm9", "vmulps zmm13, zmm8, zmm9",
                    "vmulps zmm14, zmm8, zmm9", "vmulps zmm15, zmm8, zmm9", "vmulps zmm16, zmm8, zmm9", "vmulps zmm17, zmm8, zmm9",
                    "dec {n}",
                    "jnz 2b",
                    n = inout(reg) rounds => _,
                    out("zmm0") _, out("zmm1") _, out("zmm2") _, out("zmm3") _, out("zmm4") _, out("zmm5") _,
                    out("zmm6") _, out("zmm7") _, out("zmm8") _, out("zmm9") _, out("zmm10") _, out("zmm11") _,
                    out("zmm12") _, out("zmm13") _, out("zmm14") _, out("zmm15") _, out("zmm16") _, out("zmm17") _,
                    out("zmm18") _, out("zmm19") _, out("zmm20") _, out("zmm21") _, out("zmm22") _,
                    out("k1") _, out("k2") _, out("k3") _, out("k4") _,
                    options(nostack),
                );
            }
        };
    }

    port_loop!(multiplies, []);
    port_loop!(
        rsqrt14_ps,
        [
            "vrsqrt14ps zmm18, zmm8",
            "vrsqrt14ps zmm19, zmm8",
            "vrsqrt14ps zmm20, zmm8",
            "vrsqrt14ps zmm21, zmm8"
        ]
    );
    port_loop!(
        rsqrt14_pd,
        [
            "vrsqrt14pd zmm18, zmm8",
            "vrsqrt14pd zmm19, zmm8",
            "vrsqrt14pd zmm20, zmm8",
            "vrsqrt14pd zmm21, zmm8"
        ]
    );
    port_loop!(
        compare_and_test,
        [
            "vcmpps k1, zmm8, zmm9, 14",
            "kortestw k1, k1",
            "vcmpps k2, zmm8, zmm9, 14",
            "kortestw k2, k2",
            "vcmpps k3, zmm8, zmm9, 14",
            "kortestw k3, k3",
            "vcmpps k4, zmm8, zmm9, 14",
            "kortestw k4, k4"
        ]
    );
    port_loop!(
        lane_shift,
        [
            "vpermt2ps zmm18, zmm22, zmm9",
            "vpermt2ps zmm19, zmm22, zmm9",
            "vpermt2ps zmm20, zmm22, zmm9",
            "vpermt2ps zmm21, zmm22, zmm9"
        ]
    );
    port_loop!(
        byte_test,
        [
            "vptestmb k1, xmm22, xmm22",
            "vptestmb k2, xmm22, xmm22",
            "vptestmb k3, xmm22, xmm22",
            "vptestmb k4, xmm22, xmm22"
        ]
    );
}

/// Nominal clock from /proc/cpuinfo, GHz.
pub fn clock_ghz() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("cpu MHz"))?;
    let mhz: f64 = line.split(':').nth(1)?.trim().parse().ok()?;
    (mhz > 0.0).then_some(mhz / 1e3)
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
    let rate = vector_rate();
    Ok(Bandwidth {
        lattice: name.to_string(),
        bytes_per_pass: bytes,
        gb_per_s: gbs,
        kernel_bytes_per_step: kernel_bytes,
        floor_ms_per_step: kernel_bytes / (gbs * 1e9) * 1e3,
        time_tile: tile,
        tiled_floor_ms_per_step: kernel_bytes / tile as f64 / (gbs * 1e9) * 1e3,
        vector_ops_per_atom: vector_ops_per_atom(Precision::F64),
        clock_ghz: clock,
        vector_rate_per_ns: rate,
        compute_floor_ms_per_step: rate.map(|r| compute_floor_ms(n, Precision::F64, 1, r)),
    })
}

/// Serial LAMMPS (`fix bond/break` every step) on the same lattice: `steps`
/// MD steps of one strain step, its loop time only. `Ok(None)` without `lmp`.
pub fn lammps(name: &str, steps: u64) -> Result<Option<BenchRow>> {
    let Ok(lmp) = crate::lammps::run::Lammps::find() else {
        return Ok(None);
    };
    let mut cfg = lattice_config(name)?;
    cfg.strain.steps_between = steps;
    let net = crate::build::network(&cfg)?;
    let dir = std::env::temp_dir().join(format!("fracnet-bench-{}-{name}", std::process::id()));
    let deck = crate::lammps::deck::generate(
        &cfg,
        &net,
        &crate::lammps::deck::DeckOptions {
            strain_steps: Some(1),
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
        lattice: name.to_string(),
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
    if crate::build::simd(Simd::Auto)?.avx512() {
        // Each column's step in four sweeps, as before the one pass: the same bits.
        cases.push((KernelChoice::Lattice, 1, Precision::F64, 1, Simd::Avx512Sweeps));
        cases.push((KernelChoice::Lattice, 1, Precision::F32, tile, Simd::Avx512Sweeps));
        // What a CPU without AVX-512 runs, on one thread.
        cases.push((KernelChoice::Lattice, 1, Precision::F64, tile, Simd::Portable));
        cases.push((KernelChoice::Lattice, 1, Precision::F32, tile, Simd::Portable));
    }
    cases.push((KernelChoice::BondList, 1, Precision::F64, 1, Simd::Auto));
    for (kernel, threads, precision, time_tile, simd) in cases {
        let mut cfg = lattice_config(name)?;
        cfg.dynamics.simd = simd;
        cfg.dynamics.kernel = kernel;
        cfg.dynamics.threads = threads;
        cfg.dynamics.precision = precision;
        cfg.dynamics.time_tile = time_tile;
        rows.push(time_config(name, &cfg, steps, repeats)?);
    }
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
    let rate = (sim.kernel_name() == "lattice" && sim.kernel_simd().avx512())
        .then(vector_rate)
        .flatten();
    let floor_ms = rate.map(|r| compute_floor_ms(atoms, precision, threads, r));
    let slot_floor_ms = rate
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
/// CPU runs (AVX-512 in one pass and in four sweeps, portable): what a
/// column costs beyond its atoms.
pub fn columns(steps: Option<u64>, repeats: usize) -> Result<Vec<BenchRow>> {
    let mut paths = vec![Simd::Portable];
    if crate::build::simd(Simd::Auto)?.avx512() {
        paths = vec![Simd::Avx512, Simd::Avx512Sweeps, Simd::Portable];
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_counts_are_the_documented_ones_and_free_ports_add_no_slots() {
        // The per-atom counts the doc of `vector_ops_per_atom` gives (exact
        // sums of whole instructions over 8 or 16 lanes).
        assert_eq!(vector_ops_per_atom(Precision::F64), 80.0 / 8.0);
        assert_eq!(vector_ops_per_atom(Precision::Mixed), 68.0 / 8.0);
        assert_eq!(vector_ops_per_atom(Precision::F32), 61.0 / 16.0);
        // Costs of one slot each and a free byte test: the slots are the count.
        let free = PortCosts {
            rsqrt14_ps: 1.0,
            rsqrt14_pd: 1.0,
            compare_and_test: 1.0,
            byte_test: 0.0,
            lane_shift: 1.0,
        };
        for p in [Precision::F64, Precision::Mixed, Precision::F32] {
            assert_eq!(port_slots_per_atom(p, &free), vector_ops_per_atom(p));
        }
        // rsqrt at 3 slots, compare and test at 2, byte tests at 1: 3 (2 + 1 + 1)
        // = 12 slots more per register of 16 f32 atoms.
        let measured = PortCosts {
            rsqrt14_ps: 3.0,
            rsqrt14_pd: 3.0,
            compare_and_test: 2.0,
            byte_test: 1.0,
            lane_shift: 1.0,
        };
        assert_eq!(port_slots_per_atom(Precision::F32, &measured), (61.0 + 12.0) / 16.0);
        // Costs measured under the count (noise) leave the count as it is.
        let noisy = PortCosts {
            rsqrt14_ps: 0.8,
            rsqrt14_pd: 0.8,
            compare_and_test: 0.9,
            byte_test: -0.1,
            lane_shift: 0.8,
        };
        assert_eq!(
            port_slots_per_atom(Precision::F64, &noisy),
            vector_ops_per_atom(Precision::F64)
        );
    }
}
