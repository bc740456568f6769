//! `fracnet render`: a saved state as a damage map.

use anyhow::{bail, Context, Result};
use fracnet::output::state;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// A run directory, or a `.state` file.
    pub run: PathBuf,
    /// The first snapshot at or above this strain (default: `final.state`).
    #[arg(long, conflicts_with = "snapshot")]
    pub strain: Option<f64>,
    /// The snapshot of this strain step.
    #[arg(long)]
    pub snapshot: Option<usize>,
    /// Width in pixels.
    #[arg(long, default_value_t = 1600)]
    pub width: u32,
    /// Output PNG (default: beside the state, `.png` for `.state`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let file = if args.run.is_file() {
        args.run.clone()
    } else if let Some(k) = args.snapshot {
        args.run.join("snapshots").join(format!("strain-step-{k:05}.state"))
    } else if let Some(eps) = args.strain {
        let dir = args.run.join("snapshots");
        let mut best: Option<(f64, PathBuf)> = None;
        for e in std::fs::read_dir(&dir).with_context(|| format!("{} has no snapshots", args.run.display()))? {
            let p = e?.path();
            if p.extension().is_none_or(|x| x != "state") {
                continue;
            }
            let s = state::read(&p)?.strain;
            if s >= eps - 1e-12 && best.as_ref().is_none_or(|(b, _)| s < *b) {
                best = Some((s, p));
            }
        }
        match best {
            Some((_, p)) => p,
            None => bail!("no snapshot of {} is at strain {eps} or above", args.run.display()),
        }
    } else {
        args.run.join("final.state")
    };
    if !file.is_file() {
        bail!("{} does not exist", file.display());
    }
    if args.width < 16 || args.width > 20_000 {
        bail!("--width {} is not in 16..=20000 pixels", args.width);
    }
    let snap = state::read(&file)?;
    let img = fracnet::render::damage_map(&snap, args.width);
    let out = args.out.unwrap_or_else(|| file.with_extension("png"));
    img.write_png(&out)?;
    println!("{} (strain {:.5}): {}", file.display(), snap.strain, out.display());
    Ok(ExitCode::SUCCESS)
}
