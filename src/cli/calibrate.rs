//! `fracnet calibrate`: the loading-protocol study of `docs/protocol.md`.

use super::SceneArgs;
use anyhow::{Context, Result};
use fracnet::calibration::{self, StudyRun};
use fracnet::plot::{self, Figure, Mark, Series};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `fracnet calibrate`.
#[derive(clap::Args, Debug)]
pub struct CalibrateArgs {
    /// The base scene (default `paper`: 1024 x 201, notch 50) and its overrides.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Candidates to run, comma-separated (default: all; `--list` names them).
    #[arg(long, value_delimiter = ',')]
    pub candidates: Vec<String>,
    /// Porosities c, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.3,0")]
    pub porosity: Vec<f64>,
    /// MD steps N per strain step, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "100000")]
    pub steps_between: Vec<u64>,
    /// Strain steps per run.
    #[arg(long, default_value_t = 4)]
    pub strain_steps: usize,
    /// Report directory; finished runs found there are reused.
    #[arg(long, default_value = "calibration")]
    pub out: PathBuf,
    /// List the candidates and exit.
    #[arg(long)]
    pub list: bool,
    /// Run nothing: write the report from the runs already in the directory.
    #[arg(long)]
    pub reuse_only: bool,
}

pub fn run(mut a: CalibrateArgs) -> Result<ExitCode> {
    if a.list {
        for c in &calibration::CANDIDATES {
            println!("{:<14} {}", c.name, c.why);
        }
        return Ok(ExitCode::SUCCESS);
    }
    if a.scene.scene.is_none() && a.scene.config.is_none() {
        a.scene.scene = Some("paper".into());
    }
    // The fast kernel unless told otherwise: the study is about the loading, not rounding.
    if !a
        .scene
        .sets
        .iter()
        .any(|s| s.trim_start().starts_with("dynamics.precision"))
    {
        a.scene.sets.push("dynamics.precision=f32".into());
    }
    let base = a.scene.resolve()?;
    if a.strain_steps == 0 {
        anyhow::bail!("--strain-steps must be at least 1");
    }
    let cands: Vec<&calibration::Candidate> = if a.candidates.is_empty() {
        calibration::CANDIDATES.iter().collect()
    } else {
        a.candidates
            .iter()
            .map(|n| calibration::candidate(n))
            .collect::<fracnet::error::Result<_>>()?
    };
    let runs_dir = a.out.join("runs");
    std::fs::create_dir_all(&runs_dir).with_context(|| format!("cannot create {}", runs_dir.display()))?;
    let mut runs = Vec::new();
    for &n in &a.steps_between {
        for &c in &a.porosity {
            for cand in &cands {
                let cfg = calibration::configure(&base, cand, c, n, a.strain_steps);
                cfg.validate()?;
                let file = runs_dir.join(format!("{}.json", cfg.name));
                if let Some(done) = reuse(&file, &cfg) {
                    eprintln!("{}: reused", cfg.name);
                    runs.push(done);
                    continue;
                }
                if a.reuse_only {
                    continue;
                }
                eprintln!("{}: {} strain steps of {n} MD steps", cfg.name, a.strain_steps);
                let (run, ke) = calibration::run(&cfg, cand, &mut |r| {
                    eprintln!(
                        "  step {:>2}  eps {:.6}  T* {:10.4}  stress_sum_mean {:.3e}  broken {}",
                        r.strain_step, r.strain, r.t_star, r.stress_sum_mean, r.broken_total
                    )
                })?;
                let net = fracnet::build::network(&cfg)?;
                calibration::write_energy_map(&net, &ke, &runs_dir.join(format!("{}-energy.png", cfg.name)))?;
                let text = serde_json::to_string_pretty(&(cfg.to_toml(), &run)).expect("a run serialises");
                fracnet::output::state::write_atomic(&file, text.as_bytes())?;
                runs.push(run);
            }
        }
    }
    write_report(&a.out, &runs, &cands)?;
    eprintln!("written to {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}

/// A finished run stored at `file` for the same configuration (keys the
/// stored one lacks take their defaults).
fn reuse(file: &Path, cfg: &fracnet::config::Config) -> Option<StudyRun> {
    let text = std::fs::read_to_string(file).ok()?;
    let (toml, run): (String, StudyRun) = serde_json::from_str(&text).ok()?;
    let stored = fracnet::config::Config::from_toml(&toml, &file.display().to_string()).ok()?;
    (stored == *cfg).then_some(run)
}

fn write_report(out: &Path, runs: &[StudyRun], cands: &[&calibration::Candidate]) -> Result<()> {
    let mut md = String::from("# Loading-protocol study\n\nCandidates:\n\n");
    for c in cands {
        md.push_str(&format!("- `{}`: {}\n", c.name, c.why));
    }
    md.push_str("\nT* is the kinetic energy at the last MD step before each increase, / eps_c (the paper's);\n");
    md.push_str("E_in the largest kinetic energy in the first interval; the decay exponent the slope of\n");
    md.push_str("log E against log t over its last decade; slope and offset a line through stress_sum_mean.\n\n");
    md.push_str(&calibration::table(runs));
    let mut keys: Vec<(u64, String)> = runs
        .iter()
        .map(|r| (r.steps_between, format!("{}", r.porosity)))
        .collect();
    keys.dedup();
    md.push_str("\nClosest to the paper (|ln(T*/T*_paper)| + |ln(growth)|):\n\n");
    for (n, c) in &keys {
        let group: Vec<&StudyRun> = runs
            .iter()
            .filter(|r| r.steps_between == *n && format!("{}", r.porosity) == *c)
            .collect();
        if let Some(best) = group
            .iter()
            .min_by(|a, b| calibration::distance_from_paper(a).total_cmp(&calibration::distance_from_paper(b)))
        {
            let (m, _) = best.steady_t_star();
            md.push_str(&format!(
                "- c = {c}, N = {n}: `{}`, steady T* {m:.3} (paper {:.0}), growth {:.2}\n",
                best.candidate,
                calibration::paper_t_star(*n),
                best.growth()
            ));
        }
        let tag = format!("c{c}-N{n}");
        let t_fig = Figure {
            title: format!("T* before each increase, c = {c}, N = {n}"),
            x_label: "strain step".into(),
            y_label: "T*".into(),
            log_axes: true,
            series: group
                .iter()
                .map(|r| Series {
                    label: r.candidate.clone(),
                    points: r.rows.iter().map(|x| (x.strain_step as f64, x.t_star)).collect(),
                    mark: Mark::Line,
                })
                .chain(std::iter::once(Series {
                    label: "the paper".into(),
                    points: (1..=group.iter().map(|r| r.rows.len()).max().unwrap_or(1))
                        .map(|k| (k as f64, calibration::paper_t_star(*n)))
                        .collect(),
                    mark: Mark::Points,
                }))
                .collect(),
        };
        plot::write_png(&t_fig, &out.join(format!("t_star-{tag}.png")), 900, 600)?;
        let d_fig = Figure {
            title: format!("kinetic energy after the first increase, c = {c}, N = {n}"),
            x_label: "MD steps after the increase".into(),
            y_label: "E".into(),
            log_axes: true,
            series: group
                .iter()
                .map(|r| Series {
                    label: r.candidate.clone(),
                    points: r.decay.iter().map(|&(t, e)| (t as f64, e)).collect(),
                    mark: Mark::Line,
                })
                .collect(),
        };
        plot::write_png(&d_fig, &out.join(format!("decay-{tag}.png")), 900, 600)?;
    }
    std::fs::write(out.join("calibration.md"), &md).with_context(|| format!("cannot write {}", out.display()))?;
    std::fs::write(
        out.join("calibration.json"),
        serde_json::to_string_pretty(runs).expect("runs serialise"),
    )
    .with_context(|| format!("cannot write {}", out.display()))?;
    print!("{md}");
    Ok(())
}
