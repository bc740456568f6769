//! Claims 10-17: the cavities and the breaks (onset, spread, count), the
//! stress offset, the kinetic energy over the test and T*.

use super::rules::*;
use super::{each, per_cell, row, Cells, Claim};
use crate::reproduce::statistics::{CellReport, Stat};

/// Claims 10-17.
pub(super) fn breaking(k: &Cells) -> Vec<Claim> {
    let mut out = Vec::new();
    let (_, porous, all4) = k.groups();
    // 10: cavities.
    fn cav(c: &CellReport) -> &Stat {
        &c.cavities_at_peak
    }
    out.push(row(
        10,
        "more damage cavities when hot",
        "c = 0.3",
        "Figs. 3, 4 (a count seen)".into(),
        text(
            &format!(
                "cavities of {} triangles or more at the peak, hot vs cold",
                crate::reproduce::run_result::CAVITY_MIN_TRIANGLES
            ),
            k.hot,
            k.cold,
            cav,
            1,
        ),
        part(k.hot, k.cold, cav, |a, b| direction(a, b, true)),
        "the direction".into(),
        "Figs. 3-4; fig3_damage-CELL.png",
    ));
    // 11: the breaks' onset and spread.
    fn first(c: &CellReport) -> &Stat {
        &c.first_break_strain
    }
    let onset = part(k.hot, k.cold, first, |a, b| direction(a, b, false));
    let widths = [k.hot, k.cold].map(|c| {
        c.map(|c| {
            let (w, se) = difference(&c.break_window_end, &c.break_window_start);
            Stat {
                mean: w,
                stderr: se,
                n_seeds: c.break_window_end.n_seeds.min(c.break_window_start.n_seeds),
                paper: None,
                paper_spread: None,
                verdict: "no paper value",
            }
        })
    });
    let spread = match &widths {
        [Some(h), Some(c)] => direction(h, c, true),
        _ => Verdict::NotMeasurable,
    };
    out.push(row(
        11,
        "bonds start breaking at a lower strain when hot; cold: the count is almost a step at crack onset, hot: broader",
        "c = 0.3",
        "Fig. 5 (shapes)".into(),
        format!(
            "{}; 10-90% window width, hot vs cold: {}",
            text("first break, hot vs cold", k.hot, k.cold, first, 4),
            match &widths {
                [Some(h), Some(c)] => format!("{} vs {}", show(h, 4), show(c, 4)),
                _ => "a cell not run".into(),
            }
        ),
        Verdict::all(&[onset, spread]),
        "two directions: the first break earlier hot, the window holding 10-90% of the breaks wider hot (its error from the two ends' in quadrature)".into(),
        "Fig. 5; fig5_broken_bonds.png",
    ));
    // 12-14: the broken bonds.
    fn broken(c: &CellReport) -> &Stat {
        &c.broken_bonds
    }
    out.push(row(
        12,
        "total broken bonds",
        "c = 0.3",
        per_cell(&porous, &|c| paper_of(broken(c), 0)),
        per_cell(&porous, &|c| show(broken(c), 0)),
        Verdict::all(&each(&porous, &|c| value(broken(c)))),
        "value rule, each cell (docs/break_study.md: the paper's count is a third of the fewest bonds any crack across this lattice breaks)".into(),
        "Fig. 5; fig5_broken_bonds.png",
    ));
    let (rel, rel_se) = match (k.hot, k.cold) {
        (Some(h), Some(c)) if measured(broken(h)) && measured(broken(c)) => {
            let r = broken(h).mean / broken(c).mean;
            let se = r * (broken(h).stderr / broken(h).mean).hypot(broken(c).stderr / broken(c).mean);
            (r - 1.0, se)
        }
        _ => (f64::NAN, f64::NAN),
    };
    let slight = if !rel.is_finite() {
        Verdict::NotMeasurable
    } else if rel.abs() <= 0.15 + if rel_se.is_finite() { 2.0 * rel_se } else { 0.0 } {
        Verdict::Agree
    } else if rel > 0.0 {
        Verdict::Partly
    } else {
        Verdict::Differ
    };
    out.push(row(
        13,
        "the count changes only slightly with T*",
        "c = 0.3",
        "+15% hot over cold".into(),
        if rel.is_finite() {
            format!("{:+.0}% +- {:.0}% hot over cold", 100.0 * rel, 100.0 * rel_se)
        } else {
            "a cell not run".into()
        },
        slight,
        "\"slightly\" read as within the paper's 15% and two standard errors; more, in the paper's direction: partly"
            .into(),
        "Fig. 5; fig5_broken_bonds.png",
    ));
    let share = |c: &CellReport| {
        let bonds: Vec<f64> = c
            .runs
            .iter()
            .map(|r| r.number("bonds"))
            .filter(|b| b.is_finite())
            .collect();
        let b = bonds.iter().sum::<f64>() / bonds.len().max(1) as f64;
        Stat {
            mean: 100.0 * c.broken_bonds.mean / b,
            stderr: 100.0 * c.broken_bonds.stderr / b,
            n_seeds: c.broken_bonds.n_seeds,
            paper: Some(0.15),
            paper_spread: None,
            verdict: "no paper value",
        }
    };
    let shares: Vec<Stat> = porous.iter().flatten().map(|c| share(c)).collect();
    let share_verdicts: Vec<Verdict> = shares
        .iter()
        .map(|s| {
            if !measured(s) {
                Verdict::NotMeasurable
            } else if (s.mean - 0.15).abs() <= if s.stderr.is_finite() { 2.0 * s.stderr } else { 0.0 } {
                Verdict::Agree
            } else {
                Verdict::Differ
            }
        })
        .collect();
    out.push(row(
        14,
        "the count is ~0.15% of the springs",
        "c = 0.3",
        "0.15% (its 209-241 bonds are 0.05% of the lattice's springs: a contradiction of the paper's)".into(),
        porous
            .iter()
            .flatten()
            .zip(&shares)
            .map(|(c, s)| format!("{}: {}%", c.scene, show(s, 3)))
            .collect::<Vec<_>>()
            .join("; "),
        Verdict::all(&share_verdicts),
        "broken bonds over the intact bonds at the start (value rule)".into(),
        "Fig. 5",
    ));
    // 15: the stress offset.
    fn offset(c: &CellReport) -> &Stat {
        &c.stress_offset
    }
    out.push(row(
        15,
        "a positive stress offset, proportional to T*, independent of the disorder",
        "all four cells",
        per_cell(&all4, &|c| paper_of(offset(c), 5)),
        per_cell(&all4, &|c| show(offset(c), 5)),
        Verdict::all(&each(&all4, &|c| value(offset(c)))),
        "value rule, each cell (the intercept of the fit from measure.fit_start)".into(),
        "Fig. 2; fig2_stress_strain.png",
    ));
    // 16: <E> constant, fluctuating ~10%.
    fn fluct(c: &CellReport) -> &Stat {
        &c.kinetic_energy_fluctuation
    }
    out.push(row(
        16,
        "<E> constant over the whole test, fluctuating ~10%",
        "all",
        "~10%".into(),
        per_cell(&all4, &|c| show(fluct(c), 2)),
        Verdict::all(&each(&all4, &|c| {
            let s = fluct(c);
            if !measured(s) {
                Verdict::NotMeasurable
            } else if (0.05..=0.2).contains(&s.mean) {
                Verdict::Agree
            } else {
                Verdict::Differ
            }
        })),
        "the standard deviation of the window-mean kinetic energy over its mean, through the test; \"~10%\" read as 5-20%".into(),
        "-; steps.csv",
    ));
    // 17: T*.
    fn t(c: &CellReport) -> &Stat {
        &c.t_star_paper_lattice
    }
    out.push(row(
        17,
        "N = 1e5 and 1e6 give T* = 80 and 8",
        "all",
        per_cell(&all4, &|c| format!("{}", c.paper_t_star)),
        per_cell(&all4, &|c| {
            format!(
                "{} (before the first break {})",
                show(t(c), 1),
                show(&c.t_star_before_first_break, 1)
            )
        }),
        Verdict::all(&each(&all4, &|c| {
            let s = t(c);
            if !measured(s) {
                Verdict::NotMeasurable
            } else if (s.mean - c.paper_t_star).abs() <= if s.stderr.is_finite() { 2.0 * s.stderr } else { 0.0 } {
                Verdict::Agree
            } else if (0.5..=2.0).contains(&(s.mean / c.paper_t_star)) {
                Verdict::Partly
            } else {
                Verdict::Differ
            }
        })),
        "the whole test's mean T* on the paper lattice against the paper's (value rule); partly within a factor of 2"
            .into(),
        "-; steps.csv",
    ));
    out
}
