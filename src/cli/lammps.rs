//! `fracnet lammps`: the LAMMPS deck of a scene.

use super::SceneArgs;
use anyhow::Result;
use fracnet::build::network as build_network;
use fracnet::lammps::deck::{self, DeckOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet lammps`.
#[derive(clap::Args, Debug)]
pub struct LammpsArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Directory for `in.fracnet` and `lattice.data`.
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite a deck already there.
    #[arg(long)]
    pub force: bool,
    /// Strain steps to run (default: up to the scene's max strain).
    #[arg(long)]
    pub strain_steps: Option<usize>,
    /// Also dump positions every this many MD steps (traj.dump).
    #[arg(long)]
    pub dump_every: Option<u64>,
    /// Relax every strain step by `minimize` instead of MD (the static limit).
    #[arg(long)]
    pub minimize: bool,
}

pub fn run(args: LammpsArgs) -> Result<ExitCode> {
    let cfg = args.scene.resolve()?;
    if !args.force && args.out.join(deck::INPUT_FILE).exists() {
        anyhow::bail!(
            "{} already holds a deck; pass --force to overwrite it",
            args.out.display()
        );
    }
    if args.dump_every == Some(0) {
        anyhow::bail!("--dump-every must be at least 1");
    }
    let net = build_network(&cfg)?;
    deck::check_network(&net)?;
    let opts = DeckOptions {
        strain_steps: args.strain_steps,
        dump_every: args.dump_every,
        minimize: args.minimize,
        bond_type_per_bond: false,
    };
    let d = deck::generate(&cfg, &net, &opts);
    if cfg.dynamics.breaking == fracnet::breaking::BreakRule::All {
        eprintln!(
            "note: the scene breaks every bond over d* at once (dynamics.breaking = \"all\"); fix bond/break cannot, and the deck uses LAMMPS's rule (at most one bond per atom per step), as dynamics.breaking = \"lammps\" does in fracnet"
        );
    }
    deck::write(&args.out, &d)?;
    std::fs::write(args.out.join("config.toml"), cfg.to_toml())?;
    // `deck/` and `deck` name the same directory: said without the slash.
    let out = args.out.components().collect::<std::path::PathBuf>();
    eprintln!(
        "wrote {}/{{{},{},config.toml}}; run it with: cd {} && lmp -in {}",
        out.display(),
        deck::INPUT_FILE,
        deck::DATA_FILE,
        out.display(),
        deck::INPUT_FILE
    );
    Ok(ExitCode::SUCCESS)
}
