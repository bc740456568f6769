//! `fracnet bench`: MD steps per second of the native kernels.

use anyhow::Result;
use fracnet::bench::{self, BenchRow};
use std::process::ExitCode;

/// Arguments of `fracnet bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// Lattices to time: `paper` (1024 x 201, c = 0.3), `quick` (128 x 64), or both.
    #[arg(long, default_value = "both")]
    pub lattice: String,
    /// MD steps per timed repeat (default: about 0.5 s of work each).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Timed repeats; the median is reported.
    #[arg(long, default_value_t = 5)]
    pub repeats: usize,
    /// Print JSON rows instead of a table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: BenchArgs) -> Result<ExitCode> {
    let lattices: Vec<&str> = match args.lattice.as_str() {
        "both" => vec!["paper", "quick"],
        "paper" => vec!["paper"],
        "quick" => vec!["quick"],
        other => anyhow::bail!("unknown bench lattice `{other}`: use paper, quick or both"),
    };
    if args.repeats == 0 {
        anyhow::bail!("--repeats must be at least 1");
    }
    let mut rows: Vec<BenchRow> = Vec::new();
    for l in lattices {
        rows.extend(bench::native(l, args.steps, args.repeats)?);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        print!("{}", bench::table(&rows));
    }
    Ok(ExitCode::SUCCESS)
}
