//! Command-line interface: argument parsing and the subcommands. The work is
//! done by the library; this is glue.

mod accuracy;
mod analyze;
mod bench;
mod break_study;
mod calibrate;
mod cut;
mod export;
mod lammps;
mod modulus;
mod network;
mod render;
mod reproduce;
mod run;

use anyhow::Result;
use clap::{Parser, Subcommand};
use fracnet::config::{self, Config};
use std::path::PathBuf;
use std::process::ExitCode;

/// Fracture of 2D networks of elastic bonds.
#[derive(Parser, Debug)]
#[command(name = "fracnet", version, about, long_about = None, after_help = fracnet::EXIT_CODES)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Where a configuration comes from: a scene name or a file, plus overrides.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SceneArgs {
    /// Built-in scene (see `fracnet scenes`); default `quick`.
    pub scene: Option<String>,
    /// TOML configuration file instead of a scene.
    #[arg(long, conflicts_with = "scene")]
    pub config: Option<PathBuf>,
    /// Override a value: `--set seed=7 --set strain.steps_between=20000`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Run on the network of a LAMMPS data file (atom types 1 mobile, 2 damped, 3/4 bottom/top clamp); porosity 0 unless set.
    #[arg(long, value_name = "FILE.data")]
    pub lattice: Option<PathBuf>,
}

/// `s` as one shell word: as it stands when it holds only characters no
/// shell reads specially, else in single quotes (a quote inside closed,
/// escaped and reopened). For the command lines the plans write.
pub(crate) fn shell_quote(s: &str) -> String {
    if s.chars().all(|c| c.is_ascii_alphanumeric() || "-_=./,+:".contains(c)) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// Arguments of `fracnet show`.
#[derive(clap::Args, Debug)]
pub struct ShowArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Print every configuration key with its default and meaning (the text of `docs/config.md`) instead.
    #[arg(long)]
    pub keys: bool,
}

impl SceneArgs {
    /// The resolved, validated configuration.
    pub fn resolve(&self) -> Result<Config> {
        Ok(config::Source {
            scene: self.scene.as_deref(),
            file: self.config.as_deref(),
            lattice: self.lattice.as_deref(),
            sets: &self.sets,
        }
        .resolve("quick")?)
    }
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run the strain test of a scene and write its results.
    Run(run::RunArgs),
    /// List the built-in scenes.
    Scenes,
    /// Print a scene's resolved configuration as TOML.
    Show(ShowArgs),
    /// Time MD steps of the native kernels.
    Bench(bench::BenchArgs),
    /// The speed-against-error report (dt sweep, precisions, kernels, quasi-static).
    Accuracy(accuracy::AccuracyArgs),
    /// Crack roughness and cavities of a run, or of profile/contour files.
    Analyze(analyze::AnalyzeArgs),
    /// Write the LAMMPS deck and data file of a scene.
    Lammps(lammps::LammpsArgs),
    /// The loading-protocol study: which loading gives the paper's temperature (docs/protocol.md).
    Calibrate(calibrate::CalibrateArgs),
    /// Where the paper's lattice breaks under each candidate loading, and the rule that chooses the `paper*` scenes (docs/break_study.md).
    BreakStudy(break_study::BreakStudyArgs),
    /// The exact linear-elastic (static) modulus of a scene's network, from one sparse solve.
    Modulus(modulus::ModulusArgs),
    /// Table 1 and the figures of the paper: the four cells over seeds and the two quasi-static rows, resumable, and the report.
    Reproduce(reproduce::ReproduceArgs),
    /// The fewest bonds whose loss parts the clamps (a minimum cut), of a scene's network or a saved state.
    Cut(cut::CutArgs),
    /// Draw a saved state (a run's final state or a snapshot) as a damage map PNG: intact bonds grey, broken ones red, clamp rows blue.
    Render(render::RenderArgs),
    /// Write a run's snapshots as a trajectory (LAMMPS dump + bonds, or extended XYZ) for OVITO.
    Export(export::ExportArgs),
    /// Write a network that is not a lattice (the Delaunay triangulation of random points) as a LAMMPS data file for `run --lattice`.
    Network(network::NetworkArgs),
}

/// Parses the command line and runs it.
pub fn main() -> Result<ExitCode> {
    let cli = Cli::parse();
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Scenes => {
            // The names in one column as wide as the longest.
            let width = config::SCENES.iter().map(|(n, _)| n.len()).max().unwrap_or(0);
            for (name, about) in config::SCENES {
                println!("{name:<width$}  {about}");
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Show(args) => {
            if args.keys {
                print!("{}", config::keys::markdown());
            } else {
                print!("{}", args.scene.resolve()?.to_toml());
            }
            Ok(ExitCode::SUCCESS)
        }
        Command::Bench(args) => bench::run(args),
        Command::Lammps(args) => lammps::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Accuracy(args) => accuracy::run(args),
        Command::Calibrate(args) => calibrate::run(args),
        Command::BreakStudy(args) => break_study::run(args),
        Command::Modulus(args) => modulus::run(args),
        Command::Reproduce(args) => reproduce::run(args),
        Command::Render(args) => render::run(args),
        Command::Cut(args) => cut::run(args),
        Command::Export(args) => export::run(args),
        Command::Network(args) => network::run(args),
    }
}
