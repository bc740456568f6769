//! `RUN/analysis/`: reads a run directory's `final.state` and `snapshots/`
//! into [`run_analysis::analyze`] and writes what it finds: the profiles
//! (`profiles.csv`, `contour_*.csv`, `profiles.png`), the AWC and min-max
//! fits (`awc.png`, `minmax.png`), the cavities (`cavities.csv`,
//! `cavity_mass.png`) and every number (`analysis.json`).

use super::run_analysis::{self, Analysis, Roughness, RunAnalysis};
use super::{mass, profile};
use crate::error::{Error, Result};
use crate::output::state;
use crate::plot::{self, Figure, Mark, Series};
use std::path::{Path, PathBuf};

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
    let final_path = crate::output::final_state(run)?;
    let out = run.join("analysis");
    std::fs::create_dir_all(&out).map_err(|e| Error::io(&out, e))?;
    let fin = state::read(&final_path)?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(run.join("snapshots"))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "state"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    let snapshots = files.into_iter().map(|f| state::read(&f).map(|s| (f, s)));
    let Analysis { result, surfaces } = run_analysis::analyze(&fin, final_path, snapshots, min_triangles)?;
    if let Some(s) = &surfaces {
        write_profiles(&out, s)?;
    }
    if let (Some(t), Some(b)) = (&result.top, &result.bottom) {
        write_fits(&out, t, b)?;
    }
    write_cavities(&out, &result)?;
    let p = out.join("analysis.json");
    std::fs::write(&p, serde_json::to_string_pretty(&result).expect("serialises") + "\n")
        .map_err(|e| Error::io(&p, e))?;
    Ok(result)
}

/// `profiles.csv`, `contour_top.csv`, `contour_bottom.csv`, `profiles.png`.
fn write_profiles(out: &Path, s: &profile::Surfaces) -> Result<()> {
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
    let fig = Figure {
        title: format!("crack profiles ({})", s.method),
        x_label: "x along the crack (lattice spacings)".into(),
        y_label: "surface height y (lattice spacings)".into(),
        log_axes: false,
        series: vec![line("upper surface", &s.top), line("lower surface", &s.bottom)],
    };
    plot::write_png(&fig, &out.join("profiles.png"), 1000, 400)
}

/// `awc.png` and `minmax.png`: both surfaces' fits.
fn write_fits(out: &Path, t: &Roughness, b: &Roughness) -> Result<()> {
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
        let mut series = plot::power_law_series(&fit(t), "top");
        series.extend(plot::power_law_series(&fit(b), "bottom"));
        let fig = Figure {
            title: title.into(),
            x_label: "scale a or r (lattice spacings)".into(),
            y_label: y.into(),
            log_axes: true,
            series,
        };
        plot::write_png(&fig, &out.join(name), 800, 560)?;
    }
    Ok(())
}

/// `cavities.csv`, and `cavity_mass.png` (Figure 10 of the paper: the
/// average mass of the largest cavity, not the crack, of the last stage).
fn write_cavities(out: &Path, result: &RunAnalysis) -> Result<()> {
    let stages = &result.stages;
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
    if let Some(c) = stages
        .last()
        .and_then(|s| s.cavities.iter().find(|c| !c.is_crack && c.dimension.is_some()))
    {
        if let Ok(m) = mass::estimate(&c.contour, None, None) {
            let series = plot::power_law_series(&m.fit, &format!("cavity {} ({} triangles)", c.id, c.size));
            let fig = Figure {
                title: format!(
                    "cavity {} of the last stage: average mass <N(r)> ~ r^D (D: the fit's slope)",
                    c.id
                ),
                x_label: "radius r (lattice spacings)".into(),
                y_label: "<N(r)> (fraction of the contour's points)".into(),
                log_axes: true,
                series,
            };
            plot::write_png(&fig, &out.join("cavity_mass.png"), 800, 560)?;
        }
    }
    Ok(())
}
