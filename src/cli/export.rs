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
    /// Overwrite an output directory that already holds files.
    #[arg(long)]
    pub force: bool,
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
    let taken = std::fs::read_dir(&out).is_ok_and(|mut d| d.next().is_some());
    if taken && !args.force {
        anyhow::bail!(
            "{} already holds files: add --force to overwrite them, or choose another --out",
            out.display()
        );
    }
    for p in export::export(&args.run, format, &out)? {
        println!("{}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}
