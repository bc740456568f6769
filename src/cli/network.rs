//! `fracnet network`: networks that are not lattices, written as LAMMPS
//! data files for `fracnet run --lattice`.

use anyhow::Result;
use fracnet::integrate::State;
use fracnet::random_network::RandomStrip;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet network`.
#[derive(clap::Args, Debug)]
pub struct NetworkArgs {
    #[command(subcommand)]
    pub kind: Kind,
}

/// The networks.
#[derive(clap::Subcommand, Debug)]
pub enum Kind {
    /// The Delaunay triangulation of random points (hard core 0.4) in the strip of an nx x ny lattice,
    /// clamp rows at the top and bottom, the sides damped, rest lengths the initial lengths, the lattice's notch.
    Random(RandomArgs),
}

/// Arguments of `fracnet network random`.
#[derive(clap::Args, Debug)]
pub struct RandomArgs {
    /// Columns of the lattice whose strip it fills.
    #[arg(long, default_value_t = 128)]
    pub nx: usize,
    /// Rows of the same (as many points as that lattice has atoms).
    #[arg(long, default_value_t = 64)]
    pub ny: usize,
    /// Notch side in spacings (0: none).
    #[arg(long, default_value_t = 10)]
    pub notch: usize,
    /// Seed of the points.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The data file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing file.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: NetworkArgs) -> Result<ExitCode> {
    let Kind::Random(a) = args.kind;
    if !a.force && a.out.exists() {
        anyhow::bail!("{} exists; pass --force to overwrite it", a.out.display());
    }
    let net = RandomStrip {
        nx: a.nx,
        ny: a.ny,
        notch: a.notch,
        seed: a.seed,
    }
    .build()?;
    let title = format!("random network {} x {} seed {} notch {}", a.nx, a.ny, a.seed, a.notch);
    fracnet::lammps::data::write(&a.out, &net, &State::at_rest(net.atoms()), &title)?;
    println!(
        "wrote {}: {} atoms, {} bonds; run it with: fracnet run quick --lattice {}",
        a.out.display(),
        net.present_atoms(),
        net.slots(),
        a.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
