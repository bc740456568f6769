//! `fracnet accuracy`: the speed-against-error report.

use anyhow::Result;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet accuracy`.
#[derive(clap::Args, Debug)]
pub struct AccuracyArgs {
    /// Report directory.
    #[arg(long, default_value = "accuracy")]
    pub out: PathBuf,
}

pub fn run(a: AccuracyArgs) -> Result<ExitCode> {
    let r = fracnet::accuracy::report()?;
    let md = fracnet::accuracy::write(&a.out, &r)?;
    print!("{md}");
    eprintln!("written to {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}
