//! `fracnet export`: a run's states as a trajectory for OVITO or LAMMPS.

use anyhow::Result;
use fracnet::export::{self, Format};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet export`.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The run directory.
    pub run: PathBuf,
    /// `lammps-dump` (data file, text dump, `dump local` of the bonds) or `extxyz`.
    #[arg(long, value_enum, default_value = "lammps-dump")]
    pub format: FormatArg,
    /// Output directory (default `RUN/export`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `--format`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FormatArg {
    LammpsDump,
    Extxyz,
}

pub fn run(args: ExportArgs) -> Result<ExitCode> {
    let format = match args.format {
        FormatArg::LammpsDump => Format::LammpsDump,
        FormatArg::Extxyz => Format::Extxyz,
    };
    let out = args.out.unwrap_or_else(|| args.run.join("export"));
    for p in export::export(&args.run, format, &out)? {
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
