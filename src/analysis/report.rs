//! The analysis of a run directory: crack profiles and their roughness,
//! cavities over the snapshots, written into `RUN/analysis/`; and the
//! accuracy table of the estimators on synthetic profiles.

use super::{awc, cavity, mass, minmax, profile, synthetic, wavelet::Daubechies};
use crate::error::{Error, Result};
use crate::output::state;
use crate::plot::{self, Figure, Mark, Series};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Roughness of one fracture surface.
#[derive(Clone, Debug, Serialize)]
pub struct Roughness {
    /// AWC estimate (db4, |d|).
    pub awc: awc::AwcResult,
    /// AWC with db12.
    pub awc_db12: awc::AwcResult,
    /// Min-max estimate.
    pub minmax: minmax::MinMaxResult,
    /// Average-mass dimension of the full contour.
    pub contour_dimension: Option<f64>,
}

/// Cavity statistics of one stage.
#[derive(Clone, Debug, Serialize)]
pub struct Stage {
    /// Stage number (snapshots in order, then the final state).
    pub stage: usize,
    /// State file.
    pub file: PathBuf,
    /// Strain.
    pub strain: f64,
    /// Crack tip (rightmost point of the main crack).
    pub tip: [f64; 2],
    /// The cavities.
    pub cavities: Vec<cavity::Cavity>,
}

/// `analysis/roughness.json` and friends.
#[derive(Clone, Debug, Serialize)]
pub struct RunAnalysis {
    /// Upper surface.
    pub top: Option<Roughness>,
    /// Lower surface.
    pub bottom: Option<Roughness>,
    /// Mean of the two AWC exponents.
    pub zeta_awc: Option<f64>,
    /// Mean of the two min-max exponents.
    pub zeta_minmax: Option<f64>,
    /// Why there are no profiles, if there are none.
    pub profile_note: Option<String>,
    /// Columns of the notch left out of the roughness fits.
    pub notch_columns: usize,
    /// Cavities per stage.
    pub stages: Vec<Stage>,
    /// Mergers of cavities.
    pub merges: Vec<cavity::Merge>,
    /// Mean cavity dimension by distance to the tip: (lower bound of the bin, mean D, count).
    pub dimension_by_distance: Vec<(f64, f64, usize)>,
}

fn roughness(z: &[f64], dx: f64, contour: &[[f64; 2]]) -> Result<Roughness> {
    Ok(Roughness {
        awc: awc::estimate(z, dx, &awc::Awc::default())?,
        awc_db12: awc::estimate(
            z,
            dx,
            &awc::Awc {
                wavelet: Daubechies::Db12,
                ..awc::Awc::default()
            },
        )?,
        minmax: minmax::estimate(z, dx, None, None)?,
        contour_dimension: mass::estimate(contour, None, None).ok().map(|m| m.dimension),
    })
}

fn write_csv(path: &Path, header: &str, rows: impl Iterator<Item = String>) -> Result<()> {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(&r);
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| Error::io(path, e))
}

/// Analyses `run` (its `final.state` and `snapshots/`), writing into `run/analysis/`.
pub fn analyze_run(run: &Path, min_triangles: usize) -> Result<RunAnalysis> {
    let final_path = run.join("final.state");
    if !final_path.is_file() {
        return Err(Error::Analysis(format!(
            "{} has no final.state: is it a finished fracnet run?",
            run.display()
        )));
    }
    let out = run.join("analysis");
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let fin = state::read(&final_path)?;
    let (mut top, mut bottom, mut note) = (None, None, None);
    let mut notch_columns = 0;
    match profile::surfaces(&fin.net, &fin.state) {
        Ok(s) => {
            let pairs = |v: &[[f64; 2]]| v.iter().map(|p| format!("{},{}", p[0], p[1])).collect::<Vec<_>>();
            write_csv(
                &out.join("profiles.csv"),
                "column,x,top,bottom",
                s.x.iter()
                    .enumerate()
                    .map(|(c, x)| format!("{c},{x},{},{}", s.top[c], s.bottom[c])),
            )?;
            write_csv(&out.join("contour_top.csv"), "x,y", pairs(&s.top_contour).into_iter())?;
            write_csv(
                &out.join("contour_bottom.csv"),
                "x,y",
                pairs(&s.bottom_contour).into_iter(),
            )?;
            let line = |label: &str, z: &[f64]| Series {
                label: label.into(),
                points: s.x.iter().zip(z).map(|(a, b)| (*a, *b)).collect(),
                mark: Mark::Line,
            };
            let series = vec![line("upper surface", &s.top), line("lower surface", &s.bottom)];
            let fig = Figure {
                title: format!("crack profiles ({})", s.method),
                x_label: "x".into(),
                y_label: "y".into(),
                log_axes: false,
                series,
            };
            plot::write_png(&fig, &out.join("profiles.png"), 1000, 400)?;
            let dx = crate::units::COLUMN_SPACING;
            // The notch's straight edges are not crack: leave its columns out.
            let skip = fin
                .net
                .lattice
                .map_or(0, |lat| crate::lattice::notch::columns(&fin.net, &lat))
                .min(s.x.len() / 2);
            notch_columns = skip;
            match (
                roughness(&s.top[skip..], dx, &s.top_contour),
                roughness(&s.bottom[skip..], dx, &s.bottom_contour),
            ) {
                (Ok(t), Ok(b)) => (top, bottom) = (Some(t), Some(b)),
                (Err(e), _) | (_, Err(e)) => note = Some(format!("profiles written, but no roughness: {e}")),
            }
        }
        Err(e) => note = Some(e.to_string()),
    }
    if let (Some(t), Some(b)) = (&top, &bottom) {
        for (name, title, y, pick) in [
            ("awc.png", "AWC (db4): W(a) ~ a^(zeta + 1/2)", "W(a)", 0),
            ("minmax.png", "min-max: <max - min> ~ r^zeta", "<dz(r)>", 1),
        ] {
            let fit = |r: &Roughness| {
                if pick == 0 {
                    r.awc.fit.clone()
                } else {
                    r.minmax.fit.clone()
                }
            };
            let mut series = fit(t).plot_series("top");
            series.extend(fit(b).plot_series("bottom"));
            let fig = Figure {
                title: title.into(),
                x_label: "scale".into(),
                y_label: y.into(),
                log_axes: true,
                series,
            };
            plot::write_png(&fig, &out.join(name), 800, 560)?;
        }
    }
    // Cavities over the snapshots, then the final state.
    let mut files: Vec<PathBuf> = std::fs::read_dir(run.join("snapshots"))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "state"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files.push(final_path);
    let mut tracker = cavity::Tracker::default();
    let mut stages = Vec::new();
    for (k, f) in files.iter().enumerate() {
        let snap = if k + 1 == files.len() {
            fin.clone()
        } else {
            state::read(f)?
        };
        let (mut cavities, tip) = cavity::find(&snap.net, &snap.state, min_triangles)?;
        tracker.assign(k, &mut cavities);
        stages.push(Stage {
            stage: k,
            file: f.clone(),
            strain: snap.strain,
            tip,
            cavities,
        });
    }
    write_csv(
        &out.join("cavities.csv"),
        "stage,strain,id,size,centroid_x,centroid_y,distance_to_tip,dimension,is_crack,contour_points",
        stages.iter().flat_map(|s| {
            s.cavities.iter().map(move |c| {
                format!(
                    "{},{},{},{},{},{},{},{},{},{}",
                    s.stage,
                    s.strain,
                    c.id,
                    c.size,
                    c.centroid[0],
                    c.centroid[1],
                    c.distance_to_tip,
                    c.dimension.map(|d| d.to_string()).unwrap_or_default(),
                    c.is_crack,
                    c.contour.len()
                )
            })
        }),
    )?;
    // D against distance to the tip, in bins of 50 spacings, over all stages.
    let mut bins: std::collections::BTreeMap<i64, (f64, usize)> = Default::default();
    for s in &stages {
        for c in s.cavities.iter().filter(|c| !c.is_crack) {
            if let Some(d) = c.dimension {
                let e = bins.entry((c.distance_to_tip / 50.0).floor() as i64).or_default();
                e.0 += d;
                e.1 += 1;
            }
        }
    }
    // Figure 10 of the paper: the average mass of the largest cavity (not the crack) of the last stage.
    if let Some(c) = stages
        .last()
        .and_then(|s| s.cavities.iter().find(|c| !c.is_crack && c.dimension.is_some()))
    {
        if let Ok(m) = mass::estimate(&c.contour, None, None) {
            let series = m.fit.plot_series(&format!("cavity {} ({} triangles)", c.id, c.size));
            let fig = Figure {
                title: "average mass: <N(r)> ~ r^D".into(),
                x_label: "r".into(),
                y_label: "<N(r)>".into(),
                log_axes: true,
                series,
            };
            plot::write_png(&fig, &out.join("cavity_mass.png"), 800, 560)?;
        }
    }
    let dimension_by_distance = bins
        .into_iter()
        .map(|(b, (s, n))| (b as f64 * 50.0, s / n as f64, n))
        .collect();
    let mean = |a: &Option<Roughness>, b: &Option<Roughness>, f: fn(&Roughness) -> f64| match (a, b) {
        (Some(x), Some(y)) => Some(0.5 * (f(x) + f(y))),
        _ => None,
    };
    let result = RunAnalysis {
        zeta_awc: mean(&top, &bottom, |r| r.awc.zeta),
        zeta_minmax: mean(&top, &bottom, |r| r.minmax.zeta),
        top,
        bottom,
        profile_note: note,
        notch_columns,
        stages,
        merges: tracker.merges.clone(),
        dimension_by_distance,
    };
    let p = out.join("analysis.json");
    std::fs::write(&p, serde_json::to_string_pretty(&result).expect("serialises") + "\n")
        .map_err(|e| Error::io(&p, e))?;
    Ok(result)
}

/// One row of the accuracy table.
#[derive(Clone, Debug, Serialize)]
pub struct AccuracyRow {
    /// True Hurst exponent.
    pub h: f64,
    /// Method.
    pub method: String,
    /// Mean estimate over the realisations.
    pub mean: f64,
    /// Standard deviation of the estimates.
    pub std: f64,
}

/// Mean and spread of each estimator over `realisations` fBm profiles of
/// 1024 points (seeds 1000 + k) for H = 0.3, 0.4, ..., 0.9.
pub fn accuracy(realisations: usize) -> Vec<AccuracyRow> {
    let mut rows = Vec::new();
    for i in 3..=9 {
        let h = i as f64 / 10.0;
        let profiles: Vec<Vec<f64>> = (0..realisations)
            .map(|k| synthetic::fbm(1024, h, 1000 + k as u64))
            .collect();
        type Estimator = Box<dyn Fn(&[f64]) -> f64>;
        let methods: [(&str, Estimator); 4] = [
            (
                "AWC db4 abs",
                Box::new(|z| {
                    awc::estimate(z, 1.0, &awc::Awc::default())
                        .map(|r| r.zeta)
                        .unwrap_or(f64::NAN)
                }),
            ),
            (
                "AWC db12 abs",
                Box::new(|z| {
                    awc::estimate(
                        z,
                        1.0,
                        &awc::Awc {
                            wavelet: Daubechies::Db12,
                            ..awc::Awc::default()
                        },
                    )
                    .map(|r| r.zeta)
                    .unwrap_or(f64::NAN)
                }),
            ),
            (
                "AWC db4 squared",
                Box::new(|z| {
                    awc::estimate(
                        z,
                        1.0,
                        &awc::Awc {
                            form: awc::Form::Squared,
                            ..awc::Awc::default()
                        },
                    )
                    .map(|r| r.zeta)
                    .unwrap_or(f64::NAN)
                }),
            ),
            (
                "min-max",
                Box::new(|z| minmax::estimate(z, 1.0, None, None).map(|r| r.zeta).unwrap_or(f64::NAN)),
            ),
        ];
        for (name, f) in methods.iter() {
            let est: Vec<f64> = profiles.iter().map(|z| f(z)).collect();
            let n = est.len() as f64;
            let mean = est.iter().sum::<f64>() / n;
            let std = (est.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
            rows.push(AccuracyRow {
                h,
                method: name.to_string(),
                mean,
                std,
            });
        }
    }
    rows
}

/// The accuracy rows as a Markdown table (one row per H).
pub fn accuracy_table(rows: &[AccuracyRow]) -> String {
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.method.as_str()) {
            methods.push(&r.method);
        }
    }
    let mut s = String::from("| H |");
    for m in &methods {
        let _ = write!(s, " {m} |");
    }
    s.push_str("\n|---|");
    s.push_str(&"---|".repeat(methods.len()));
    s.push('\n');
    let mut hs: Vec<f64> = rows.iter().map(|r| r.h).collect();
    hs.dedup();
    for h in hs {
        let _ = write!(s, "| {h:.1} |");
        for m in &methods {
            if let Some(r) = rows.iter().find(|r| r.h == h && r.method == *m) {
                let _ = write!(s, " {:.3} +- {:.3} |", r.mean, r.std);
            }
        }
        s.push('\n');
    }
    s
}
