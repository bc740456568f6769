//! Claims 18-29: the roughness exponents and the correlation length of the
//! crack profiles, the tracked cavity, where the damage lies, the profiles'
//! amplitude.

use super::rules::*;
use super::{each, per_cell, row, Cells, Claim};
use crate::reproduce::statistics::{CellReport, Stat};

/// Claims 18-29.
pub(super) fn roughness_and_cavities(k: &Cells) -> Vec<Claim> {
    let mut out = Vec::new();
    let (_, porous, _) = k.groups();
    // 18-21: the roughness exponents.
    for (number, claim, cell, f) in [
        (
            18,
            "zeta by AWC, hot",
            k.hot,
            (|c: &CellReport| &c.zeta_awc) as fn(&CellReport) -> &Stat,
        ),
        (19, "zeta by AWC, cold", k.cold, |c: &CellReport| &c.zeta_awc),
        (20, "zeta by min-max, hot", k.hot, |c: &CellReport| &c.zeta_minmax),
        (21, "zeta by min-max, cold", k.cold, |c: &CellReport| &c.zeta_minmax),
    ] {
        out.push(row(
            number,
            claim,
            "c = 0.3 profiles",
            cell.map_or("-".into(), |c| paper_of(f(c), 2)),
            cell.map_or("cell not run".into(), |c| show(f(c), 2)),
            cell.map_or(Verdict::NotMeasurable, |c| value(f(c))),
            "value rule (n: seeds x two surfaces)".into(),
            if number <= 19 {
                "Fig. 7; fig7_awc-CELL.png"
            } else {
                "Fig. 8; fig8_minmax-CELL.png"
            },
        ));
    }
    // 22: one zeta, independent of T*.
    let in_band = |s: &Stat| {
        if !measured(s) {
            Verdict::NotMeasurable
        } else if (s.mean - 0.59).abs() <= 0.07_f64.max(if s.stderr.is_finite() { 2.0 * s.stderr } else { 0.0 }) {
            Verdict::Agree
        } else {
            Verdict::Differ
        }
    };
    fn awc(c: &CellReport) -> &Stat {
        &c.zeta_awc
    }
    fn mm(c: &CellReport) -> &Stat {
        &c.zeta_minmax
    }
    let mut parts: Vec<Verdict> = porous
        .iter()
        .flatten()
        .flat_map(|c| [in_band(awc(c)), in_band(mm(c))])
        .collect();
    parts.push(part(k.hot, k.cold, awc, same));
    parts.push(part(k.hot, k.cold, mm, same));
    out.push(row(
        22,
        "zeta = 0.59 +- 0.07, independent of T*",
        "c = 0.3 profiles",
        "0.59 +- 0.07".into(),
        format!(
            "{}; {}",
            text("AWC hot vs cold", k.hot, k.cold, awc, 2),
            text("min-max", k.hot, k.cold, mm, 2)
        ),
        Verdict::all(&parts),
        "each exponent within 0.59 +- 0.07, and hot against cold the same (\"does not depend\" rule) for each method"
            .into(),
        "Figs. 7-8",
    ));
    // 23: the correlation length.
    fn cross(c: &CellReport) -> &Stat {
        &c.crossover
    }
    let cold_cross = k.cold.map_or(Verdict::NotMeasurable, |c| {
        let (analysed, none) = c.crossover_surfaces;
        if measured(cross(c)) {
            value(cross(c))
        } else if analysed > 0 && none == analysed {
            // Self-affine up to a quarter of the profile: a lower bound
            // past ~100 (read as within a factor of 1.5) for a profile of
            // 600 spacings or more.
            Verdict::Differ
        } else {
            Verdict::NotMeasurable
        }
    });
    let hot_cross = k.hot.map_or(Verdict::NotMeasurable, |c| {
        let (analysed, none) = c.crossover_surfaces;
        if analysed == 0 {
            Verdict::NotMeasurable
        } else if measured(cross(c)) && cross(c).mean < 886.0 {
            Verdict::Differ
        } else if none == analysed {
            // Self-affine over every width measured: a lower bound below 886.
            Verdict::Partly
        } else {
            Verdict::Agree
        }
    });
    out.push(row(
        23,
        "a self-affine correlation length: ~100 spacings cold, beyond 886 hot",
        "c = 0.3 profiles",
        "~100 cold; beyond 886 hot".into(),
        [k.cold, k.hot]
            .iter()
            .flatten()
            .map(|c| {
                format!(
                    "{}: {} ({} of {} surfaces self-affine over every width measured, up to a quarter of the profile)",
                    c.scene,
                    show(cross(c), 0),
                    c.crossover_surfaces.1,
                    c.crossover_surfaces.0
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        Verdict::all(&[cold_cross, hot_cross]),
        "cold: value rule, and no crossover up to a quarter of the profile (a lower bound past ~100) differs; hot: a crossover below 886 differs, no crossover up to a quarter of the profile is a lower bound short of 886 (partly)".into(),
        "Figs. 7-8; fig7_awc-CELL.png",
    ));
    // 24: per surface, how many octaves min-max's cut-off lies above AWC's,
    // less the same on fBm of the profile's length (the methods' own).
    let parting = |c: &CellReport| {
        let v: Vec<f64> = c
            .runs
            .iter()
            .flat_map(|r| &r.lower_cutoffs)
            .map(|l| (l.minmax / l.awc).log2() - (l.fbm_minmax / l.fbm_awc).log2())
            .filter(|v| v.is_finite())
            .collect();
        Stat::of(&v, None)
    };
    let cut_text = |c: &CellReport| {
        let geo = |f: fn(&crate::analysis::run_analysis::LowerCutoffs) -> f64| {
            let v: Vec<f64> = c
                .runs
                .iter()
                .flat_map(|r| &r.lower_cutoffs)
                .map(|l| f(l).log2())
                .collect();
            2f64.powf(v.iter().sum::<f64>() / v.len().max(1) as f64)
        };
        if c.runs.iter().all(|r| r.lower_cutoffs.is_empty()) {
            return "no profiles".to_string();
        }
        format!(
            "AWC from {:.1}, min-max from {:.1} spacings (fBm of the same length: {:.1}, {:.1}); min-max over AWC beyond fBm's: {} octaves",
            geo(|l| l.awc),
            geo(|l| l.minmax),
            geo(|l| l.fbm_awc),
            geo(|l| l.fbm_minmax),
            show(&parting(c), 2)
        )
    };
    let parts_them = |c: &CellReport| {
        let p = parting(c);
        if !measured(&p) {
            Verdict::NotMeasurable
        } else if p.mean.abs() > 2.0 * p.stderr {
            Verdict::Agree
        } else if 2.0 * p.stderr >= 1.0 {
            Verdict::Partly
        } else {
            Verdict::Differ
        }
    };
    out.push(row(
        24,
        "the lower cut-offs of AWC and min-max differ (overhangs)",
        "c = 0.3 profiles",
        "-".into(),
        per_cell(&[k.cold, k.hot], &cut_text),
        Verdict::all(&each(&[k.cold, k.hot], &parts_them)),
        "per surface, log2 of min-max's cut-off over AWC's less fBm's (the methods' own parting); differ from 0 by 2 SE = agree, not resolved with 2 SE >= one octave = partly, else differ; a cut-off: the smallest scale from which the curve stays within 0.1 decades of its fit (crates/fracnet-analysis/src/lower_cutoff.rs)".into(),
        "Figs. 7-8",
    ));
    // 25-27: the tracked cavity (hot porous cell).
    let tracked: Vec<&Vec<crate::reproduce::run_result::CavityStage>> = k
        .hot
        .map(|c| {
            c.runs
                .iter()
                .map(|r| &r.tracked_cavity)
                .filter(|t| t.len() >= 2)
                .collect()
        })
        .unwrap_or_default();
    let contour_change: Vec<f64> = tracked
        .iter()
        .map(|t| {
            let (a, b) = (t[0].contour.len() as f64, t[t.len() - 1].contour.len() as f64);
            (b - a).abs() / a.max(1.0)
        })
        .collect();
    let contour_atoms: Vec<f64> = tracked.iter().map(|t| t[t.len() - 1].contour.len() as f64).collect();
    let keeps = Stat::of(&contour_change, None);
    let atoms = Stat::of(&contour_atoms, None);
    let v25 = if tracked.is_empty() {
        Verdict::NotMeasurable
    } else if keeps.mean <= 0.2 && (atoms.mean / 1600.0 - 1.0).abs() <= 0.5 {
        Verdict::Agree
    } else if keeps.mean <= 0.2 {
        Verdict::Partly
    } else {
        Verdict::Differ
    };
    out.push(row(
        25,
        "a large cavity's contour keeps its atoms (1 600) over three stages",
        "c = 0.3, T* = 80",
        "1600 atoms, kept".into(),
        if tracked.is_empty() {
            "no cavity seen at two stages".into()
        } else {
            format!(
                "the cavity followed longest: contour {} atoms at its last stage, changed by {} of its first stage's",
                show(&atoms, 0),
                show(&keeps, 2)
            )
        },
        v25,
        "kept: the contour's atom count within 20% from its first stage to its last; 1600 read as within a factor of 1.5".into(),
        "Fig. 9; fig9_cavity-CELL.png",
    ));
    let d_change: Vec<f64> = tracked
        .iter()
        .filter_map(|t| Some(t[t.len() - 1].dimension? - t[0].dimension?))
        .collect();
    let nearer: Vec<f64> = tracked
        .iter()
        .map(|t| t[t.len() - 1].distance_to_tip - t[0].distance_to_tip)
        .collect();
    let dd = Stat::of(&d_change, None);
    let zero = Stat::of(&[0.0, 0.0], None);
    let v26 = if d_change.is_empty() {
        Verdict::NotMeasurable
    } else {
        direction(&dd, &zero, false)
    };
    out.push(row(
        26,
        "the cavity's D falls as the crack tip nears",
        "c = 0.3, T* = 80, one cavity at 393, 359, 355 spacings from the tip",
        "1.5, 1.35, 1.0".into(),
        if d_change.is_empty() {
            "no cavity with a dimension at two stages".into()
        } else {
            format!(
                "D at its last stage minus its first: {}; its distance to the tip changed by {}",
                show(&dd, 2),
                show(&Stat::of(&nearer, None), 0)
            )
        },
        v26,
        "the direction of the tracked cavity's D from its first stage to its last, over seeds".into(),
        "Figs. 9-10; fig10_cavity_mass-CELL.png",
    ));
    // 27: the tracked cavity's two sides at its last stage, over seeds x sides.
    let sides: Vec<&fracnet_analysis::cavity_sides::SideMeasure> = k
        .hot
        .map(|c| c.runs.iter().flat_map(|r| &r.cavity_sides).collect())
        .unwrap_or_default();
    let of = |v: Vec<f64>, paper: f64| Stat::of(&v, crate::reproduce::cells::paper(paper));
    let side_zeta = of(sides.iter().filter_map(|s| s.zeta).collect(), 0.6);
    let side_d = of(sides.iter().filter_map(|s| s.dimension).collect(), 1.0);
    let columns = Stat::of(&sides.iter().map(|s| s.columns as f64).collect::<Vec<_>>(), None);
    // Both unmeasured: `all` says not measurable.
    let v27 = Verdict::all(&[value(&side_zeta), value(&side_d)]);
    out.push(row(
        27,
        "the cavity's two sides are D = 1 and self-affine with zeta ~ 0.6 over 6-50 spacings",
        "c = 0.3, T* = 80",
        "1, 0.6".into(),
        if sides.is_empty() {
            "no tracked cavity".into()
        } else {
            format!(
                "the tracked cavity's upper and lower sides at its last stage ({} columns): D {}, zeta (AWC, 6.9-55 spacings) {}{}",
                show(&columns, 0),
                show(&side_d, 2),
                show(&side_zeta, 2),
                if measured(&side_zeta) { "" } else { " (sides under 128 columns: no exponent)" }
            )
        },
        v27,
        "value rule for D and for zeta over seeds x sides (a side: the contour's highest, resp. lowest, point of each column; zeta needs 128 columns); both agree = agree".into(),
        "Fig. 10",
    ));
    // 28: where the damage lies.
    fn tip(c: &CellReport) -> &Stat {
        &c.first_tip_distance
    }
    out.push(row(
        28,
        "cold: cavities near the notch, collinear; hot: spread over the whole sample",
        "c = 0.3",
        "Figs. 3, 4 (maps)".into(),
        text(
            "the first tenth of the breaks: median distance to the notch tip, hot vs cold",
            k.hot,
            k.cold,
            tip,
            0,
        ),
        part(k.hot, k.cold, tip, |a, b| direction(a, b, true)),
        "the direction: the first breaks farther from the notch hot".into(),
        "Figs. 3-4; fig3_damage-CELL.png",
    ));
    fn amp(c: &CellReport) -> &Stat {
        &c.profile_amplitude
    }
    out.push(row(
        29,
        "hot profiles have a larger amplitude",
        "c = 0.3",
        "Fig. 6 (profiles)".into(),
        text(
            "std of the surfaces' heights past the notch, hot vs cold",
            k.hot,
            k.cold,
            amp,
            2,
        ),
        part(k.hot, k.cold, amp, |a, b| direction(a, b, true)),
        "the direction".into(),
        "Fig. 6; fig6_profiles-CELL.png",
    ));
    out
}
