//! `fracnet render`: a saved state as a damage map.

use anyhow::{bail, Context, Result};
use fracnet::output::state;
use std::path::{Path, PathBuf};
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

/// The state file `run` names: itself when it is a file, else the run's
/// snapshot of strain step `snapshot`, its first snapshot at or above
/// `strain`, or its `final.state`.
pub fn state_file(run: &Path, strain: Option<f64>, snapshot: Option<usize>) -> Result<PathBuf> {
    let file = if run.is_file() {
        run.to_path_buf()
    } else if !run.is_dir() {
        return Ok(fracnet::output::final_state(run)?);
    } else if let Some(k) = snapshot {
        run.join("snapshots").join(format!("strain-step-{k:05}.state"))
    } else if let Some(eps) = strain {
        let dir = run.join("snapshots");
        let mut best: Option<(f64, PathBuf)> = None;
        for e in std::fs::read_dir(&dir).with_context(|| format!("{} has no snapshots", run.display()))? {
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
            None => bail!("no snapshot of {} is at strain {eps} or above", run.display()),
        }
    } else {
        return Ok(fracnet::output::final_state(run)?);
    };
    if !file.is_file() {
        bail!("{} does not exist", file.display());
    }
    Ok(file)
}

/// The title of the damage map of `file`: the scene and seed of the run it
/// belongs to (its `config.toml`, beside it or one directory up for a
/// snapshot), the file and the strain.
pub fn title_of(file: &Path, strain: f64) -> String {
    let name = file
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let run = file
        .ancestors()
        .skip(1)
        .take(2)
        .find_map(|d| std::fs::read_to_string(d.join("config.toml")).ok())
        .and_then(|t| fracnet::config::Config::from_toml(&t, "config.toml").ok());
    match run {
        Some(c) => format!("{}, seed {}: {name}, strain {strain:.5}", c.name, c.seed),
        None => format!("{name}, strain {strain:.5}"),
    }
}

pub fn run(args: RenderArgs) -> Result<ExitCode> {
    let file = state_file(&args.run, args.strain, args.snapshot)?;
    if args.width < 16 || args.width > 20_000 {
        bail!("--width {} is not in 16..=20000 pixels", args.width);
    }
    let snap = state::read(&file)?;
    let img = fracnet::render::damage_figure(&snap, args.width, &title_of(&file, snap.strain));
    let out = args.out.unwrap_or_else(|| file.with_extension("png"));
    img.write_png(&out)?;
    println!("{} (strain {:.5}): {}", file.display(), snap.strain, out.display());
    Ok(ExitCode::SUCCESS)
}
