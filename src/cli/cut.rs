//! `fracnet cut`: the fewest bonds whose loss parts the clamps, of a scene's
//! network or of a saved state.

use super::render::state_file;
use super::SceneArgs;
use anyhow::{bail, Context, Result};
use fracnet::lattice::Network;
use fracnet::min_cut::{min_cut, Bonds};
use fracnet::output::state;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `fracnet cut`.
#[derive(clap::Args, Debug)]
pub struct CutArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// A run directory or a `.state` file instead of a scene: the cut of its
    /// intact bonds now and of the bonds it was loaded with.
    #[arg(long, conflicts_with_all = ["scene", "config", "lattice", "sets"])]
    pub state: Option<PathBuf>,
    /// With --state: the first snapshot at or above this strain (default: `final.state`).
    #[arg(long, requires = "state", conflicts_with = "snapshot")]
    pub strain: Option<f64>,
    /// With --state: the snapshot of this strain step.
    #[arg(long, requires = "state")]
    pub snapshot: Option<usize>,
    /// Write the bonds of the cut (of the intact bonds) as CSV: `bond,atom_i,atom_j,x,y` (reference midpoints).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// One cut's line, and its bonds.
fn report(what: &str, net: &Network, bonds: Bonds) -> Result<Vec<usize>> {
    let t = std::time::Instant::now();
    let Some(cut) = min_cut(net, bonds) else {
        bail!("{what}: bonds that never break join the clamps, so no cut parts them");
    };
    let columns = net
        .lattice
        .map(|l| format!(" ({:.3} a column of {})", cut.bonds.len() as f64 / l.nx as f64, l.nx));
    println!(
        "{what}: {} bonds{}  ({:.2} s)",
        cut.bonds.len(),
        columns.unwrap_or_default(),
        t.elapsed().as_secs_f64()
    );
    Ok(cut.bonds)
}

fn write_cut(path: &Path, net: &Network, bonds: &[usize]) -> Result<()> {
    let mut f = std::io::BufWriter::new(
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?,
    );
    writeln!(f, "bond,atom_i,atom_j,x,y")?;
    for &b in bonds {
        let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
        let (x, y) = (0.5 * (net.ref_x[i] + net.ref_x[j]), 0.5 * (net.ref_y[i] + net.ref_y[j]));
        writeln!(f, "{b},{i},{j},{x},{y}")?;
    }
    f.flush()?;
    Ok(())
}

pub fn run(a: CutArgs) -> Result<ExitCode> {
    println!("the fewest bonds whose loss parts the clamps (a floor under the bonds any separating crack breaks):");
    let (net, cut) = match &a.state {
        Some(run) => {
            let file = state_file(run, a.strain, a.snapshot)?;
            let snap = state::read(&file)?;
            let what = format!("{} (strain {:.5})", file.display(), snap.strain);
            report(&format!("{what}, as loaded"), &snap.net, Bonds::Loaded)?;
            let now = report(&format!("{what}, intact now"), &snap.net, Bonds::Intact)?;
            (snap.net, now)
        }
        None => {
            let cfg = a.scene.resolve()?;
            let net = fracnet::build::network(&cfg)?;
            let cut = report(&format!("{} (seed {})", cfg.name, cfg.seed), &net, Bonds::Intact)?;
            (net, cut)
        }
    };
    if let Some(out) = &a.out {
        write_cut(out, &net, &cut)?;
        println!("its bonds: {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}
