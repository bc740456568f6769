//! `validate`: runs fracnet and LAMMPS on the same lattice and says, with
//! numbers, whether they agree. Exit code 0 only if every check passed.

use anyhow::Result;
use clap::Parser;
use fracnet::config;
use std::path::PathBuf;
use std::process::ExitCode;
use validate::{cross_check, elastic, lammps_run::Lammps, report};

/// Cross-check fracnet against LAMMPS.
#[derive(Parser, Debug)]
#[command(name = "validate", version, about, after_help = fracnet::EXIT_CODES)]
struct Args {
    /// Built-in fracnet scene (default `small`).
    scene: Option<String>,
    /// TOML configuration instead of a scene.
    #[arg(long, conflicts_with = "scene")]
    config: Option<PathBuf>,
    /// Override a value, as `fracnet run --set`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Number of seeds (seed, seed + 1, ...).
    #[arg(long, default_value_t = 1)]
    seeds: usize,
    /// Also run the deck under `mpirun -np K` and compare it with serial LAMMPS.
    #[arg(long, value_name = "K")]
    mpi: Option<usize>,
    /// Also run the elastic-constant regression (C22, free 128 x 48) on both engines.
    #[arg(long)]
    elastic: bool,
    /// Report directory (default `validation-runs/SCENE`, or `-2`, `-3`, ... if taken).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn run(args: Args) -> Result<bool> {
    if args.seeds == 0 {
        anyhow::bail!("--seeds must be at least 1");
    }
    if args.mpi == Some(0) {
        anyhow::bail!("--mpi must be at least 1");
    }
    let mut cfg = config::Source {
        scene: args.scene.as_deref(),
        file: args.config.as_deref(),
        lattice: None,
        sets: &args.sets,
    }
    .resolve("small")?;
    // The cross-check uses LAMMPS's rule: the paper's would differ by construction.
    cfg.dynamics.breaking = fracnet::breaking::BreakRule::Lammps;
    let lmp = Lammps::find()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| fracnet::output::fresh_path(&PathBuf::from("validation-runs").join(&cfg.name)));
    std::fs::create_dir_all(&out)?;
    let mut runs = Vec::new();
    for k in 0..args.seeds {
        let mut c = cfg.clone();
        c.seed = cfg.seed + k as u64;
        eprintln!("seed {}: fracnet and LAMMPS ...", c.seed);
        runs.push(cross_check::run_seed(
            &c,
            &lmp,
            &out.join(format!("seed-{}", c.seed)),
            if k == 0 { args.mpi } else { None },
        )?);
    }
    let mut checks = cross_check::checks(&cfg, &runs);
    if args.elastic {
        checks.extend(elastic::checks(&lmp, &out.join("elastic"))?);
    }
    report::write(&out, &cfg, &checks, &runs, &lmp.bin)?;
    for c in &checks {
        println!(
            "{:<4} {:<70} {:>11.3e} <= {:.3e}",
            if c.undecided {
                "??"
            } else if c.passed {
                "ok"
            } else {
                "FAIL"
            },
            c.name,
            c.figure,
            c.tolerance
        );
    }
    let passed = checks.iter().all(|c| c.passed);
    for c in checks.iter().filter(|c| c.undecided) {
        println!("?? {}: {}", c.name, c.note);
    }
    println!(
        "{}: {} ({})",
        if passed { "PASS" } else { "FAIL" },
        out.join("report.md").display(),
        out.join("report.json").display()
    );
    Ok(passed)
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        // A check that failed: 3, apart from the errors of input (1) and of
        // the command line (clap's 2), as `fracnet --help` states for both.
        Ok(false) => ExitCode::from(3),
        Err(e) => {
            eprintln!("validate: error: {e:#}");
            ExitCode::from(1)
        }
    }
}
