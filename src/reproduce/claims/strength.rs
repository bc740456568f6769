//! Claims 1-9: the stiffness, the soft first stage, the strength and the
//! failure strain against porosity and temperature, the shape after the peak.

use super::rules::*;
use super::{each, per_cell, row, Cells, Claim};
use crate::reproduce::statistics::{CellReport, Stat};

/// Claims 1-9.
pub(super) fn strength(k: &Cells) -> Vec<Claim> {
    let mut out = Vec::new();
    let (both_c, porous, all4) = k.groups();
    fn stiff(c: &CellReport) -> &Stat {
        &c.stiffness_past_soft_stage
    }
    // 1-2: the stiffness past the soft stage against the paper's.
    for (number, claim, samples, cs) in [
        (1, "intact stiffness", "c = 0, both T*", both_c),
        (2, "porous stiffness", "c = 0.3, both T*", porous),
    ] {
        let v = Verdict::all(&each(&cs, &|c| value(stiff(c))));
        out.push(row(
            number,
            claim,
            samples,
            per_cell(&cs, &|c| paper_of(stiff(c), 2)),
            per_cell(&cs, &|c| show(stiff(c), 3)),
            v,
            "the fit past the paper's soft stage against its value (value rule), each cell".into(),
            "Fig. 2; fig2_stress_strain.png",
        ));
    }
    // 3: the stiffness does not depend on T*.
    let parts = [
        part(k.intact_hot, k.intact_cold, stiff, same),
        part(k.hot, k.cold, stiff, same),
    ];
    out.push(row(
        3,
        "the stiffness does not depend on T*",
        "all",
        "-".into(),
        format!(
            "{}; {}",
            text("c = 0 hot vs cold", k.intact_hot, k.intact_cold, stiff, 3),
            text("c = 0.3", k.hot, k.cold, stiff, 3)
        ),
        Verdict::all(&parts),
        "hot against cold at each c (the \"does not depend\" rule)".into(),
        "Fig. 2; fig2_stress_strain.png",
    ));
    // 4: a soft first stage: the linear part extrapolates to a negative stress at zero strain.
    let soft = each(&all4, &|c| {
        let s = &c.stress_offset;
        if !measured(s) {
            Verdict::NotMeasurable
        } else if s.mean < 0.0 && (!s.stderr.is_finite() || -s.mean > 2.0 * s.stderr) {
            Verdict::Agree
        } else if s.mean < 0.0 {
            Verdict::Partly
        } else {
            Verdict::Differ
        }
    });
    out.push(row(
        4,
        "a soft first stage, then linear",
        "all curves",
        "soft below the paper's eps 0.005".into(),
        per_cell(&all4, &|c| format!("offset {}", show(&c.stress_offset, 5))),
        Verdict::all(&soft),
        "a soft stage below a linear part leaves the linear fit a negative intercept: the intercept below zero by two standard errors, each cell (the paper's positive offset, claim 15, says the opposite)".into(),
        "Fig. 2; fig2_stress_strain.png",
    ));
    // 5-6: porous against intact, at each T*.
    for (number, claim, f, up, digits) in [
        (
            5,
            "the porous sample breaks at a lower stress",
            (|c: &CellReport| &c.sigma_max) as fn(&CellReport) -> &Stat,
            false,
            4,
        ),
        (
            6,
            "the porous sample sustains more strain",
            |c: &CellReport| &c.eps_max,
            true,
            4,
        ),
    ] {
        let parts = [
            part(k.hot, k.intact_hot, f, |a, b| direction_and_values(a, b, up)),
            part(k.cold, k.intact_cold, f, |a, b| direction_and_values(a, b, up)),
        ];
        out.push(row(
            number,
            claim,
            "both T*",
            per_cell(&all4, &|c| paper_of(f(c), digits)),
            format!(
                "{}; {}",
                text("hot porous vs intact", k.hot, k.intact_hot, f, digits),
                text("cold", k.cold, k.intact_cold, f, digits)
            ),
            Verdict::all(&parts),
            "the direction at each T*, with the paper's numbers".into(),
            "Table 1; fig2_stress_strain.png",
        ));
    }
    // 7-8: hot against cold, at each c.
    for (number, claim, f, numbers) in [
        (
            7,
            "the strain before crack propagation grows with T*",
            (|c: &CellReport| &c.eps_at_sigma_max) as fn(&CellReport) -> &Stat,
            true,
        ),
        (8, "sigma_max is higher at T* = 80", |c: &CellReport| &c.sigma_max, true),
    ] {
        let rule = |a: &Stat, b: &Stat| {
            if numbers {
                direction_and_values(a, b, true)
            } else {
                direction(a, b, true)
            }
        };
        let parts = [part(k.intact_hot, k.intact_cold, f, rule), part(k.hot, k.cold, f, rule)];
        out.push(row(
            number,
            claim,
            "both c",
            per_cell(&all4, &|c| paper_of(f(c), 4)),
            format!(
                "{}; {}",
                text("c = 0 hot vs cold", k.intact_hot, k.intact_cold, f, 4),
                text("c = 0.3", k.hot, k.cold, f, 4)
            ),
            Verdict::all(&parts),
            if number == 8 {
                "the direction at each c, with Table 1's numbers (the paper's Discussion says strength falls with T: a contradiction of the paper's)".into()
            } else {
                "the direction at each c, with Table 1's numbers".into()
            },
            "Table 1; fig2_stress_strain.png",
        ));
    }
    // 9: the shape after the peak.
    fn drop(c: &CellReport) -> &Stat {
        &c.largest_drop_after_peak
    }
    let parts = [
        part(k.intact_cold, k.intact_hot, drop, |a, b| direction(a, b, true)),
        part(k.cold, k.hot, drop, |a, b| direction(a, b, true)),
    ];
    out.push(row(
        9,
        "cold: a sharp stress drop after the peak; hot: a more rounded curve",
        "all",
        "Fig. 2 (a shape)".into(),
        format!(
            "largest fall in one strain step / sigma_max, {}; {}",
            text("c = 0 cold vs hot", k.intact_cold, k.intact_hot, drop, 2),
            text("c = 0.3", k.cold, k.hot, drop, 2)
        ),
        Verdict::all(&parts),
        "the largest fall of the stress in one strain step after the peak, cold above hot at each c".into(),
        "Fig. 2; fig2_stress_strain.png",
    ));
    out
}
