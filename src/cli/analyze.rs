//! `fracnet analyze`: crack roughness, cavities, and the estimators' accuracy.

use anyhow::{bail, Result};
use fracnet::analysis::{awc, input, mass, minmax, report, wavelet::Daubechies};
use fracnet::plot::{self, Figure, Mark, Series};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet analyze`.
#[derive(clap::Args, Debug)]
pub struct AnalyzeArgs {
    /// A finished run directory: profiles, roughness and cavities into RUN/analysis/.
    pub run: Option<PathBuf>,
    /// A profile file (CSV x,z), for --method awc or minmax.
    #[arg(long, conflicts_with_all = ["run", "contour"])]
    pub profile: Option<PathBuf>,
    /// A contour file (CSV x,y), for --method mass.
    #[arg(long, conflicts_with_all = ["run", "profile"])]
    pub contour: Option<PathBuf>,
    /// awc, minmax or mass.
    #[arg(long)]
    pub method: Option<String>,
    /// AWC wavelet: db4 or db12.
    #[arg(long, default_value = "db4")]
    pub wavelet: String,
    /// AWC average: abs (<|d|>) or squared (<|d|^2>).
    #[arg(long, default_value = "abs")]
    pub form: String,
    /// Lower end of the fit range (AWC: level; min-max: window points; mass: radius).
    #[arg(long)]
    pub fit_min: Option<f64>,
    /// Upper end of the fit range.
    #[arg(long)]
    pub fit_max: Option<f64>,
    /// Smallest cavity kept, in lattice triangles.
    #[arg(long, default_value_t = 20)]
    pub min_cavity: usize,
    /// Print the estimator accuracy table on synthetic fBm profiles.
    #[arg(long, conflicts_with_all = ["run", "profile", "contour"])]
    pub accuracy: bool,
    /// Realisations per H for --accuracy.
    #[arg(long, default_value_t = 20)]
    pub realisations: usize,
    /// Write a log-log PNG of the fit.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

fn fit_plot(path: &std::path::Path, title: &str, f: &fracnet::analysis::fit::PowerLaw) -> Result<()> {
    let line: Vec<(f64, f64)> = f
        .range
        .iter()
        .map(|&x| (x, 10f64.powf(f.intercept + f.slope * x.log10())))
        .collect();
    let series = vec![
        Series {
            label: "data".into(),
            points: f.points.iter().map(|p| (p[0], p[1])).collect(),
            mark: Mark::Points,
        },
        Series {
            label: format!("fit, slope {:.3} +- {:.3}", f.slope, f.slope_stderr),
            points: line,
            mark: Mark::Line,
        },
    ];
    plot::write_png(
        &Figure {
            title: title.into(),
            x_label: "scale".into(),
            y_label: "measure".into(),
            log_axes: true,
            series,
        },
        path,
        800,
        560,
    )?;
    Ok(())
}

pub fn run(a: AnalyzeArgs) -> Result<ExitCode> {
    if a.accuracy {
        if a.realisations < 2 {
            bail!("--realisations must be at least 2");
        }
        let rows = report::accuracy(a.realisations);
        if a.json {
            println!("{}", serde_json::to_string_pretty(&rows)?);
        } else {
            print!("{}", report::accuracy_table(&rows));
        }
        return Ok(ExitCode::SUCCESS);
    }
    if let Some(run) = &a.run {
        let r = report::analyze_run(run, a.min_cavity)?;
        if a.json {
            println!("{}", serde_json::to_string_pretty(&r)?);
        } else {
            match (&r.zeta_awc, &r.zeta_minmax) {
                (Some(z), Some(m)) => println!("roughness: zeta AWC {z:.3}, min-max {m:.3} (mean of both surfaces)"),
                _ => println!("no crack profile: {}", r.profile_note.clone().unwrap_or_default()),
            }
            let last = r.stages.last().expect("the final state is a stage");
            println!(
                "cavities at the end: {}, over {} stages, {} mergers",
                last.cavities.len(),
                r.stages.len(),
                r.merges.len()
            );
            for (d, dim, n) in &r.dimension_by_distance {
                println!(
                    "  D = {dim:.3} for {n} cavities {d:.0}..{:.0} from the crack tip",
                    d + 50.0
                );
            }
            println!("written to {}", run.join("analysis").display());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let method = a
        .method
        .as_deref()
        .unwrap_or(if a.contour.is_some() { "mass" } else { "awc" });
    let (value, key, fit) = match (method, &a.profile, &a.contour) {
        ("awc", Some(p), None) => {
            let pairs = input::read_pairs(p)?;
            let z = input::profile(&pairs, p, 16)?;
            let wavelet = match a.wavelet.as_str() {
                "db4" => Daubechies::Db4,
                "db12" => Daubechies::Db12,
                w => bail!("unknown wavelet `{w}`: use db4 or db12"),
            };
            let form = match a.form.as_str() {
                "abs" => awc::Form::Abs,
                "squared" => awc::Form::Squared,
                f => bail!("unknown AWC form `{f}`: use abs or squared"),
            };
            let opts = awc::Awc {
                wavelet,
                form,
                j_min: a.fit_min.map_or(2, |v| v as usize),
                j_max: a.fit_max.map(|v| v as usize),
            };
            let r = awc::estimate(&z, input::spacing(&pairs), &opts)?;
            (serde_json::to_value(&r)?, "zeta", r.fit)
        }
        ("minmax", Some(p), None) => {
            let pairs = input::read_pairs(p)?;
            let z = input::profile(&pairs, p, 2 * minmax::MIN_WINDOW)?;
            let r = minmax::estimate(
                &z,
                input::spacing(&pairs),
                a.fit_min.map(|v| v as usize),
                a.fit_max.map(|v| v as usize),
            )?;
            (serde_json::to_value(&r)?, "zeta", r.fit)
        }
        ("mass", None, Some(p)) => {
            let pts = input::read_pairs(p)?;
            let r = mass::estimate(&pts, a.fit_min, a.fit_max)?;
            (serde_json::to_value(&r)?, "dimension", r.fit)
        }
        ("awc" | "minmax", None, _) => bail!("--method {method} needs --profile FILE (CSV x,z)"),
        ("mass", _, None) => bail!("--method mass needs --contour FILE (CSV x,y)"),
        (m, _, _) => bail!("unknown method `{m}`: use awc or minmax with --profile, mass with --contour"),
    };
    if let Some(p) = &a.plot {
        fit_plot(p, &format!("{method}: {key} from the slope"), &fit)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!(
            "{key} = {:.4} +- {:.4} (fit over {:.4}..{:.4})",
            value[key].as_f64().unwrap_or(f64::NAN),
            value[&format!("{key}_stderr")].as_f64().unwrap_or(f64::NAN),
            fit.range[0],
            fit.range[1]
        );
    }
    Ok(ExitCode::SUCCESS)
}
