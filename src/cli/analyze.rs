//! `fracnet analyze`: crack roughness, cavities, and the estimators' accuracy.

use anyhow::{bail, Result};
use fracnet::analysis::{awc, estimator_accuracy, input, mass, minmax, report, wavelet::Daubechies};
use fracnet::plot::{self, Figure};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `fracnet analyze`.
/// `--method`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Awc,
    Minmax,
    Mass,
}

impl Method {
    fn name(self) -> &'static str {
        match self {
            Method::Awc => "awc",
            Method::Minmax => "minmax",
            Method::Mass => "mass",
        }
    }
}

/// `--wavelet`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum WaveletArg {
    Db4,
    Db12,
}

/// `--form`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum FormArg {
    Abs,
    Squared,
}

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
    /// awc or minmax (with --profile), mass (with --contour); default by the file given.
    #[arg(long, value_enum)]
    pub method: Option<Method>,
    /// AWC wavelet.
    #[arg(long, value_enum, default_value = "db4")]
    pub wavelet: WaveletArg,
    /// AWC average: abs (<|d|>) or squared (<|d|^2>).
    #[arg(long, value_enum, default_value = "abs")]
    pub form: FormArg,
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
    let series = fracnet::plot::power_law_series(f, "data");
    plot::write_png(
        &Figure {
            title: title.into(),
            x_label: "scale a or r (the input's units)".into(),
            y_label: "W(a), <dz(r)> or <N(r)>".into(),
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
        let rows = estimator_accuracy::accuracy(a.realisations);
        if a.json {
            println!("{}", serde_json::to_string_pretty(&rows)?);
        } else {
            print!("{}", estimator_accuracy::accuracy_table(&rows));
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
                _ => println!("no roughness exponent: {}", r.profile_note.clone().unwrap_or_default()),
            }
            for (side, surface) in [("top", &r.top), ("bottom", &r.bottom)] {
                if let Some(c) = surface.as_ref().and_then(|s| s.crossover.as_ref()) {
                    match c.length {
                        Some(l) => println!(
                            "  {side}: crossover at {l:.0} spacings (slope {:.2} under it, {:.2} over it)",
                            c.slope_below, c.slope_above
                        ),
                        None => println!(
                            "  {side}: self-affine over every width to {:.0} spacings (slope {:.2}, then {:.2}): no crossover",
                            c.largest_width, c.slope_below, c.slope_above
                        ),
                    }
                }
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
                    "  mean D = {dim:.3} over the {n} cavities (all stages) {d:.0}..{:.0} spacings from the crack tip",
                    d + 50.0
                );
            }
            // The one cavity `cavity_mass.png` draws (its fit's slope is its D).
            if let Some(c) = last.cavities.iter().find(|c| !c.is_crack && c.dimension.is_some()) {
                println!(
                    "  cavity_mass.png: cavity {} of the last stage alone ({} triangles, {:.0} spacings from the tip): D = {:.3}",
                    c.id,
                    c.size,
                    c.distance_to_tip,
                    c.dimension.unwrap_or(f64::NAN)
                );
            }
            println!("written to {}", run.join("analysis").display());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let method = a
        .method
        .unwrap_or(if a.contour.is_some() { Method::Mass } else { Method::Awc });
    for (name, v) in [("--fit-min", a.fit_min), ("--fit-max", a.fit_max)] {
        if let Some(v) = v.filter(|v| !(*v >= 0.0) || (method != Method::Mass && v.fract() != 0.0)) {
            bail!("{name} {v} is not a whole number >= 0 (a level or a window of points; a radius for mass)");
        }
    }
    let whole = |v: Option<f64>| v.map(|v| v as usize);
    let (value, key, fit) = match (method, &a.profile, &a.contour) {
        (Method::Awc, Some(p), None) => {
            let pairs = input::read_pairs(p)?;
            let z = input::profile(&pairs, p, 16)?;
            let opts = awc::Awc {
                wavelet: match a.wavelet {
                    WaveletArg::Db4 => Daubechies::Db4,
                    WaveletArg::Db12 => Daubechies::Db12,
                },
                form: match a.form {
                    FormArg::Abs => awc::Form::Abs,
                    FormArg::Squared => awc::Form::Squared,
                },
                j_min: whole(a.fit_min).unwrap_or(2),
                j_max: whole(a.fit_max),
            };
            let r = awc::estimate(&z, input::spacing(&pairs), &opts)?;
            (serde_json::to_value(&r)?, "zeta", r.fit)
        }
        (Method::Minmax, Some(p), None) => {
            let pairs = input::read_pairs(p)?;
            let z = input::profile(&pairs, p, 2 * minmax::MIN_WINDOW)?;
            let r = minmax::estimate(&z, input::spacing(&pairs), whole(a.fit_min), whole(a.fit_max))?;
            (serde_json::to_value(&r)?, "zeta", r.fit)
        }
        (Method::Mass, None, Some(p)) => {
            let pts = input::read_pairs(p)?;
            let r = mass::estimate(&pts, a.fit_min, a.fit_max)?;
            (serde_json::to_value(&r)?, "dimension", r.fit)
        }
        (Method::Awc | Method::Minmax, None, _) => bail!("--method {} needs --profile FILE (CSV x,z)", method.name()),
        (Method::Mass, _, None) => bail!("--method mass needs --contour FILE (CSV x,y)"),
        (m, _, _) => bail!(
            "--method {} does not go with that file: awc or minmax with --profile, mass with --contour",
            m.name()
        ),
    };
    if let Some(p) = &a.plot {
        fit_plot(p, &format!("{}: {key} from the slope", method.name()), &fit)?;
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
