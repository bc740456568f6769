//! `fracnet bench`: MD steps per second of the native kernels.

use anyhow::Result;
use fracnet::bench::{self, BenchRow};
use std::process::ExitCode;

/// `--lattice`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum LatticeArg {
    Paper,
    Quick,
    Both,
}

/// Arguments of `fracnet bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Lattices to time: `paper` (1024 x 201, c = 0.3), `quick` (128 x 64), or both.
    #[arg(long, value_enum, default_value = "both")]
    pub lattice: LatticeArg,
    /// MD steps per timed repeat (default: about 0.5 s of work each).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Timed repeats; the median is reported.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Print JSON rows instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Skip the LAMMPS rows even when `lmp` is installed.
    #[arg(long)]
    pub no_lammps: bool,
    /// Instead: the size sweep, 8 k to 3.3 M atoms, f64 and f32, one thread and every core.
    #[arg(long, conflicts_with = "interleave")]
    pub sizes: bool,
    /// Instead: about 205 000 atoms in columns of 51 to 801 atoms, one thread, f64 and f32, every vector path
    /// (what a column costs beyond its atoms).
    #[arg(long, conflicts_with_all = ["interleave", "sizes", "phases"])]
    pub columns: bool,
    /// Instead: one thread against every core in turns (1, 2, 1, 2, ...), this many pairs, at the default `time_tile`, on `--lattice`.
    #[arg(long, value_name = "PAIRS")]
    pub interleave: Option<usize>,
    /// Instead: where the kernel's time goes (set-up, threads, serial part; each thread's work and wait), f64
    /// and f32, one thread and every core, at one step per sweep and in time tiles, on `--lattice`.
    #[arg(long, conflicts_with_all = ["interleave", "sizes"])]
    pub phases: bool,
    /// Only the networks read from data files: the network kernel (every precision, one thread and every
    /// core) and the reference loop on `--lattice`'s own data file and on a random network of its size,
    /// beside the lattice kernel on the lattice (f64 and f32, one thread) and serial LAMMPS on the lattice
    /// and on the random network (a bond type per bond, its break test on bond 1 alone: a lower bound).
    #[arg(long, conflicts_with_all = ["interleave", "sizes", "columns", "phases"])]
    pub networks: bool,
}

/// How the floors of the table are counted: per path this CPU runs, the
/// instructions counted and the multiply rate measured now.
fn floor_note() -> String {
    use fracnet::integrate::{Precision, Simd, VectorIsa};
    let clock = bench::clock_ghz();
    let mut note = "/floor: ms/step over the compute floor of the row's path: its vector FP instructions per \
                    atom-step, counted in the source (src/bench/machine.rs), at the rate one core completes \
                    independent multiplies of that path's registers, measured after each row; now:"
        .to_string();
    for (isa, simd, bits) in [
        (VectorIsa::Avx512, Simd::Avx512, 512),
        (VectorIsa::Avx2, Simd::Avx2, 256),
        (VectorIsa::Portable, Simd::Portable, 128),
    ] {
        let ops = |p| bench::vector_ops_per_atom(isa, p);
        let counts = format!(
            "{:.2} (f64), {:.2} (mixed), {:.2} (f32)",
            ops(Precision::F64),
            ops(Precision::Mixed),
            ops(Precision::F32)
        );
        note += &match (simd.resolve(None).ok().and_then(|_| bench::vector_rate(isa)), clock) {
            (Some(r), Some(g)) => format!(
                "\n  {}: {counts}; {bits}-bit multiplies {r:.2} per ns ({:.2} per cycle at the {g:.2} GHz /proc/cpuinfo reads)",
                simd.name(),
                r / g
            ),
            (Some(r), None) => format!("\n  {}: {counts}; {bits}-bit multiplies {r:.2} per ns", simd.name()),
            (None, _) => format!("\n  {}: {counts}; not on this CPU", simd.name()),
        };
    }
    if let Some(c) = bench::port_costs() {
        let slots = |p| bench::port_slots_per_atom(p, &c);
        note += &format!(
            "\n/slots (AVX-512 only): over the floor of the port slots at that rate: {:.2} (f64), {:.2} (mixed), {:.2} (f32) per \
             atom-step, the count above with the costs measured now in multiply slots: vrsqrt14ps {:.2}, vrsqrt14pd \
             {:.2}, compare and kortest {:.2} (counted as 1), vptestmb {:.2} (three alive masks per register, not \
             counted); vpermt2ps {:.2} (counted as 1, not corrected)",
            slots(Precision::F64),
            slots(Precision::Mixed),
            slots(Precision::F32),
            c.rsqrt14_ps,
            c.rsqrt14_pd,
            c.compare_and_test,
            c.byte_test,
            c.lane_shift
        );
    }
    note
}

pub fn run(args: BenchArgs) -> Result<ExitCode> {
    let lattices: Vec<&str> = match args.lattice {
        LatticeArg::Both => vec!["paper", "quick"],
        LatticeArg::Paper => vec!["paper"],
        LatticeArg::Quick => vec!["quick"],
    };
    if args.repeats == 0 {
        anyhow::bail!("--repeats must be at least 1");
    }
    if args.steps == Some(0) {
        anyhow::bail!("--steps must be at least 1");
    }
    if args.interleave == Some(0) {
        anyhow::bail!("--interleave must be at least 1");
    }
    if args.sizes || args.columns {
        let rows = if args.sizes {
            bench::sizes(args.steps, args.repeats)?
        } else {
            bench::columns(args.steps, args.repeats)?
        };
        if args.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({ "rows": rows }))?
            );
        } else {
            print!("{}", bench::table(&rows));
            println!("{}", floor_note());
        }
        return Ok(ExitCode::SUCCESS);
    }
    if args.phases {
        let mut all = Vec::new();
        for l in &lattices {
            all.extend(bench::phases(l, args.steps)?);
        }
        if args.json {
            let rows: Vec<_> = all
                .iter()
                .map(|(r, p)| serde_json::json!({ "row": r, "phases": p }))
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({ "phases": rows }))?
            );
        } else {
            print!("{}", bench::phase_table(&all));
        }
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(pairs) = args.interleave {
        let mut all = Vec::new();
        for l in &lattices {
            all.extend(bench::interleaved(l, pairs, args.steps, args.repeats)?);
        }
        if args.json {
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({ "interleaved": all }))?
            );
        } else {
            for r in &all {
                let f = |v: &[f64]| v.iter().map(|x| format!("{x:.3}")).collect::<Vec<_>>().join(" ");
                println!(
                    "{} {}: 1 thread {} ms; {} threads {} ms; median speed-up {:.2}x",
                    r.lattice,
                    r.precision,
                    f(&r.one_thread_ms),
                    r.threads,
                    f(&r.many_threads_ms),
                    r.median_speedup
                );
            }
        }
        return Ok(ExitCode::SUCCESS);
    }
    let mut rows: Vec<BenchRow> = Vec::new();
    let mut memory = Vec::new();
    for l in lattices {
        let mut native = if args.networks {
            bench::networks(l, args.steps, args.repeats)?
        } else {
            bench::native(l, args.steps, args.repeats)?
        };
        if !args.no_lammps {
            let steps = if l == "paper" { 300 } else { 3000 };
            if let Some(lmp) = bench::lammps(l, steps)? {
                for r in native.iter_mut().filter(|r| !r.lattice.starts_with("random")) {
                    r.speedup_vs_lammps = Some(lmp.ms_per_step / r.ms_per_step);
                }
                native.push(lmp);
            }
            // The random network's rows against LAMMPS on the same network
            // (a bond type per bond: a lower bound of its time).
            if native.iter().any(|r| r.lattice.starts_with("random")) {
                if let Some(lmp) = bench::lammps_random(l, steps)? {
                    for r in native.iter_mut().filter(|r| r.lattice == lmp.lattice) {
                        r.speedup_vs_lammps = Some(lmp.ms_per_step / r.ms_per_step);
                    }
                    native.push(lmp);
                }
            }
        }
        rows.extend(native);
        memory.push(bench::bandwidth(l, args.repeats)?);
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "rows": rows, "memory": memory }))?
        );
    } else {
        print!("{}", bench::table(&rows));
        println!("{}", floor_note());
        for m in &memory {
            println!(
                "{}: streaming 4 state arrays runs at {:.1} GB/s; one sweep moves {:.1} MB, a floor of {:.3} ms/step, \
                 {:.3} ms/step with time tiles of {} steps",
                m.lattice,
                m.gb_per_s,
                m.kernel_bytes_per_step / 1e6,
                m.floor_ms_per_step,
                m.tiled_floor_ms_per_step,
                m.time_tile
            );
            if let (Some(rate), Some(floor)) = (m.vector_rate_per_ns, m.compute_floor_ms_per_step) {
                println!(
                    "{}: {:.1} FP instructions per atom-step of the {} path at {:.2} per ns: a compute floor of {:.3} ms/step \
                     on one core",
                    m.lattice, m.vector_ops_per_atom, m.simd, rate, floor
                );
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}
