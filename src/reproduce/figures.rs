//! The report's figures: the paper's Figs. 2-10 from the runs.

use super::*;
use crate::output::steps::read_rows;

/// The figures a report writes, with what each shows.
pub const FIGURES: [(&str, &str); 9] = [
    (
        "fig9_cavity-CELL.png",
        "the cavity of seed 1 followed over the most saved stages, its contour at the first, middle and last of them, with its distance to the crack tip and D (Fig. 9)",
    ),
    (
        "fig10_cavity_mass-CELL.png",
        "average mass M(r) of that cavity's contour at the three stages, with the fits whose slope is D (Fig. 10)",
    ),
    ("fig10_cavity_dimension.png", "cavity dimension D against distance to the crack tip, all stages of all seeds, with the paper's 1.5 and 1.35 (Fig. 10)"),
    ("fig3_damage-CELL.png", "damage maps of seed 1 where a quarter, a half and three quarters of its bonds had broken (each saved state once: one panel where the crack crossed within a strain step): intact bonds grey, broken red, porosity white (Figs. 3-4)"),
    (
        "fig2_stress_strain.png",
        "window-averaged stress against strain, seed 1 of each cell, with the paper's peaks (Fig. 2)",
    ),
    (
        "fig5_broken_bonds.png",
        "broken bonds against strain, seed 1 of each cell (Fig. 5)",
    ),
    ("fig6_profiles-CELL.png", "the crack profiles of seed 1 (Fig. 6)"),
    (
        "fig7_awc-CELL.png",
        "AWC wavelet coefficients against scale with the fits, seed 1 (Fig. 7)",
    ),
    (
        "fig8_minmax-CELL.png",
        "min-max widths against window with the fits, seed 1 (Fig. 8)",
    ),
];

/// Up to three damage maps of a run, stacked: at the strain steps where the
/// broken bonds first reach a quarter, a half and three quarters of their
/// final count (the crack growing), each saved state once (a crack that
/// crosses the sample within one strain step gives one panel); `None`
/// without breaks or snapshots.
pub fn damage_panels(run: &Path, rows: &[crate::measure::Row]) -> Result<Option<crate::render::Image>> {
    let Some(last) = rows.last().filter(|r| r.broken_total > 0) else {
        return Ok(None);
    };
    let mut steps: Vec<usize> = [0.25, 0.5, 0.75]
        .iter()
        .filter_map(|q| {
            let target = (q * last.broken_total as f64).ceil() as usize;
            rows.iter().find(|r| r.broken_total >= target).map(|r| r.strain_step)
        })
        .collect();
    steps.dedup();
    let mut img: Option<crate::render::Image> = None;
    for step in steps {
        let p = run.join("snapshots").join(format!("strain-step-{step:05}.state"));
        if !p.is_file() {
            return Ok(None);
        }
        let snap = crate::output::state::read(&p)?;
        let broken = rows
            .iter()
            .find(|r| r.strain_step == step)
            .map_or(0, |r| r.broken_total);
        let panel = crate::render::damage_figure(
            &snap,
            1600,
            &format!(
                "{}: strain step {step}, strain {:.5}, {broken} of the run's {} broken bonds",
                run.display(),
                snap.strain,
                last.broken_total
            ),
        );
        img = Some(match img {
            None => panel,
            Some(above) => above.stacked(&panel, 12),
        });
    }
    Ok(img)
}

/// Figs. 9 and 10 of `scene` from its tracked cavity (nothing when there is none).
fn cavity_figures(out: &Path, scene: &str, cavity: &[CavityStage]) -> Result<()> {
    use crate::plot::{write_png, Figure, Mark, Series};
    let Some(first) = cavity.first() else {
        return Ok(());
    };
    let label = |c: &CavityStage| {
        format!(
            "stage {} (eps {:.4}): {} triangles, {:.0} from the tip, D = {}",
            c.stage,
            c.strain,
            c.size,
            c.distance_to_tip,
            c.dimension.map_or("-".into(), |d| format!("{d:.2}"))
        )
    };
    let contours: Vec<Series> = cavity
        .iter()
        .map(|c| Series {
            label: label(c),
            // Dots: a contour of several loops (a cavity with islands) is not one polyline.
            points: c.contour.iter().map(|p| (p[0], p[1])).collect(),
            mark: Mark::Points,
        })
        .collect();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in cavity.iter().flat_map(|c| &c.contour) {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    // The picture's shape follows the cavity's, within limits, so that it is not squashed.
    let aspect = ((hi[1] - lo[1]) / (hi[0] - lo[0]).max(1e-9)).clamp(0.4, 1.5);
    write_png(
        &Figure {
            title: format!("{scene}, seed 1: cavity {} at three stages", first.id),
            x_label: "x (lattice spacings)".into(),
            y_label: "y (lattice spacings)".into(),
            log_axes: false,
            series: contours,
        },
        &out.join(format!("fig9_cavity-{scene}.png")),
        1000,
        (300.0 + 700.0 * aspect) as u32,
    )?;
    let mut mass = Vec::new();
    for c in cavity {
        if let Ok(m) = crate::analysis::mass::estimate(&c.contour, None, None) {
            mass.extend(crate::plot::power_law_series(
                &m.fit,
                &format!("stage {} (eps {:.4})", c.stage, c.strain),
            ));
        }
    }
    write_png(
        &Figure {
            title: format!("{scene}, seed 1: average mass of cavity {}'s contour", first.id),
            x_label: "r (lattice spacings)".into(),
            y_label: "M(r), contour points within r".into(),
            log_axes: true,
            series: mass,
        },
        &out.join(format!("fig10_cavity_mass-{scene}.png")),
        1000,
        640,
    )
}

/// Writes the figures of [`FIGURES`] into `out` from the first run of each cell.
pub fn write_figures(out: &Path, cells: &[CellReport]) -> Result<()> {
    use crate::plot::{write_png, Figure, Mark, Series};
    let mut stress = Vec::new();
    let mut broken = Vec::new();
    let mut peaks = Vec::new();
    for c in cells {
        let label = format!("{} (c = {}, N = {})", c.scene, c.c, c.n);
        if let (Some(e), Some(s)) = (c.eps_at_sigma_max.paper, c.sigma_max.paper) {
            peaks.push((e, s));
        }
        // Seed 1's curves; in a cell with no finished run yet, its first
        // unfinished run's so far (and no other figure).
        let (rows, label, run) = match (c.runs.first(), c.unfinished.first()) {
            (Some(run), _) => (read_rows(&run.dir)?, label, Some(run)),
            (None, Some(u)) => (
                read_rows(&u.dir)?,
                format!("{label}, seed {} running (to eps = {:.4})", u.seed, u.strain),
                None,
            ),
            (None, None) => continue,
        };
        stress.push(Series {
            label: label.clone(),
            points: rows.iter().map(|r| (r.strain, r.stress_sum_mean)).collect(),
            mark: Mark::Line,
        });
        broken.push(Series {
            label,
            points: rows.iter().map(|r| (r.strain, r.broken_total as f64)).collect(),
            mark: Mark::Line,
        });
        let Some(run) = run else { continue };
        if let Some(img) = damage_panels(&run.dir, &rows)? {
            let p = out.join(format!("fig3_damage-{}.png", c.scene));
            img.write_png(&p)?;
        }
        cavity_figures(out, c.scene, &run.tracked_cavity)?;
        for (from, to) in [
            ("profiles.png", "fig6_profiles"),
            ("awc.png", "fig7_awc"),
            ("minmax.png", "fig8_minmax"),
        ] {
            let src = run.dir.join("analysis").join(from);
            if src.is_file() {
                let dst = out.join(format!("{to}-{}.png", c.scene));
                std::fs::copy(&src, &dst).map_err(|e| Error::io(&dst, e))?;
            }
        }
    }
    stress.push(Series {
        label: "the paper's (eps at sigma_max, sigma_max)".into(),
        points: peaks,
        mark: Mark::Points,
    });
    let fig = |title: &str, y: &str, series| Figure {
        title: title.into(),
        x_label: "strain".into(),
        y_label: y.into(),
        log_axes: false,
        series,
    };
    write_png(
        &fig(
            "stress against strain (seed 1 of each cell)",
            "stress (window average, sum convention)",
            stress,
        ),
        &out.join("fig2_stress_strain.png"),
        1000,
        640,
    )?;
    let mut dims: Vec<Series> = cells
        .iter()
        .filter(|c| !c.cavity_dimension.is_empty())
        .map(|c| Series {
            label: format!("{} (all seeds)", c.scene),
            points: c.cavity_dimension.iter().map(|&(lo, d, _)| (lo + 25.0, d)).collect(),
            mark: Mark::Line,
        })
        .collect();
    let far = cells
        .iter()
        .flat_map(|c| c.cavity_dimension.iter().map(|b| b.0 + 50.0))
        .fold(100.0, f64::max);
    for (d, what) in [(1.5, "paper: 1.5 far from the tip"), (1.35, "paper: 1.35 closer")] {
        dims.push(Series {
            label: what.into(),
            // A horizontal line across the distances, sampled so that the
            // legend's placement sees it.
            points: (0..=20).map(|k| (far * k as f64 / 20.0, d)).collect(),
            mark: Mark::Line,
        });
    }
    write_png(
        &Figure {
            title: "cavity dimension against distance to the crack tip".into(),
            x_label: "distance to the tip (spacings, bin centres)".into(),
            y_label: "D (average mass)".into(),
            log_axes: false,
            series: dims,
        },
        &out.join("fig10_cavity_dimension.png"),
        1000,
        640,
    )?;
    write_png(
        &fig(
            "broken bonds against strain (seed 1 of each cell)",
            "broken bonds",
            broken,
        ),
        &out.join("fig5_broken_bonds.png"),
        1000,
        640,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_crack_that_crosses_within_one_strain_step_is_one_panel() {
        use crate::integrate::State;
        use crate::lattice::Triangular;
        let net = Triangular {
            nx: 8,
            ny: 6,
            periodic_x: false,
        }
        .build(1);
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("snapshots")).unwrap();
        for step in 1..=3 {
            let p = dir.path().join(format!("snapshots/strain-step-{step:05}.state"));
            crate::output::state::write(&p, &net, &State::at_rest(net.atoms()), 0.001 * step as f64).unwrap();
        }
        let rows = |broken: [usize; 3]| -> Vec<crate::measure::Row> {
            (1..=3)
                .map(|k| crate::measure::Row {
                    strain_step: k,
                    broken_total: broken[k - 1],
                    ..Default::default()
                })
                .collect()
        };
        let height = |broken| damage_panels(dir.path(), &rows(broken)).unwrap().unwrap().height;
        // Every bond broken in the last strain step: that state once. Broken
        // over three strain steps: three panels, 12 rows apart, each the
        // height of that one (three copies of one state would be 3x taller).
        let one = height([0, 0, 40]);
        assert_eq!(height([10, 25, 40]), 3 * one + 2 * 12);
    }

    #[test]
    fn a_followed_cavity_gets_its_two_figures() {
        // A cavity growing as a circle of radius 3, 4, 5 (40 contour points each).
        let stages: Vec<CavityStage> = (0..3)
            .map(|k| {
                let r = 3.0 + k as f64;
                CavityStage {
                    id: 7,
                    stage: 10 + k,
                    strain: 0.01 * (k + 1) as f64,
                    size: 30 * (k + 1),
                    distance_to_tip: 100.0 - 10.0 * k as f64,
                    dimension: Some(1.0),
                    contour: (0..40)
                        .map(|i| {
                            let a = std::f64::consts::TAU * i as f64 / 40.0;
                            [50.0 + r * a.cos(), 20.0 + r * a.sin()]
                        })
                        .collect(),
                }
            })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        cavity_figures(dir.path(), "paper", &stages).unwrap();
        for f in ["fig9_cavity-paper.png", "fig10_cavity_mass-paper.png"] {
            let bytes = std::fs::read(dir.path().join(f)).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f} is a PNG");
            assert!(bytes.len() > 10_000, "{f}: {} bytes, a drawn figure", bytes.len());
        }
        // No cavity followed: no figure, no error.
        let empty = tempfile::tempdir().unwrap();
        cavity_figures(empty.path(), "paper", &[]).unwrap();
        assert_eq!(std::fs::read_dir(empty.path()).unwrap().count(), 0);
    }
}
