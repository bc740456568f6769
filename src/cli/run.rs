//! `fracnet run`.

use super::SceneArgs;
use anyhow::{Context, Result};
use fracnet::output::{self, RunDir, Summary};
use fracnet::simulation::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `fracnet run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Run directory (default `runs/SCENE`, or `runs/SCENE-2`, ... if taken).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing run directory.
    #[arg(long)]
    pub force: bool,
    /// No progress bar, no final report.
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(args: RunArgs) -> Result<ExitCode> {
    let cfg = args.scene.resolve()?;
    let out = match &args.out {
        Some(p) => p.clone(),
        None => output::fresh_path(&PathBuf::from("runs").join(&cfg.name)),
    };
    let mut sim = Simulation::new(&cfg)?;
    let mut dir = RunDir::create(&out, args.force, &cfg.to_toml())?;
    let total = (cfg.strain.max_strain / cfg.strain.increment).ceil() as u64;
    let bar = if args.quiet || !std::io::stderr().is_terminal() {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(total);
        b.set_style(
            ProgressStyle::with_template("{bar:30} {pos}/{len} strain steps  {msg}  ETA {eta}")
                .expect("the template is valid"),
        );
        b
    };
    let started = Instant::now();
    let snap_every = cfg.output.snapshot_every;
    let mut snap_strains = cfg.output.snapshot_strains.clone();
    snap_strains.sort_by(f64::total_cmp);
    let mut next_strain = 0;
    while !sim.finished() {
        let row = sim.strain_step();
        dir.write_row(&row)?;
        let mut snap = snap_every > 0 && row.strain_step % snap_every == 0;
        while next_strain < snap_strains.len() && row.strain >= snap_strains[next_strain] - 1e-12 {
            snap = true;
            next_strain += 1;
        }
        if snap {
            dir.write_snapshot(&sim)?;
        }
        bar.set_position(row.strain_step as u64);
        bar.set_message(format!(
            "eps {:.5}  T* {:.1}  broken {}",
            row.strain, row.t_star, row.broken_total
        ));
    }
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    let summary = Summary::of(&sim, wall);
    dir.finish(&sim, summary.as_ref())
        .context("cannot write the final files")?;
    if !args.quiet {
        if let Some(s) = &summary {
            eprintln!(
                "{}: {} atoms, {} bonds, {} MD steps in {:.1} s ({})",
                dir.path().display(),
                s.atoms,
                s.bonds,
                s.md_steps,
                wall,
                s.kernel
            );
            eprintln!(
                "sigma_max {:.5} at eps {:.5}; eps_max {:.5} ({}); stiffness {:.4}; T* {:.2} +- {:.2}; broken bonds {}",
                s.outcome.sigma_max,
                s.outcome.eps_at_sigma_max,
                s.outcome.eps_max,
                s.outcome.stop_reason.name(),
                s.outcome.stiffness,
                s.outcome.t_star_mean,
                s.outcome.t_star_std,
                s.outcome.broken_bonds
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
