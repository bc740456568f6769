//! The paper's 29 claims about its simulations (`CLAIMS.md` of the study),
//! each judged from the cells' runs: the samples it is about, the paper's
//! value in the cells' convention, fracnet's, a verdict computed by the
//! rules below, and the figure it is seen in. No verdict is typed in.
//!
//! The rules, fixed before looking at the numbers:
//! - **a value** agrees where fracnet's mean lies within the paper's stated
//!   spread or two standard errors of the paper's value ([`Stat::verdict`]);
//! - **a direction** ("A is larger than B") agrees where the difference lies
//!   in the paper's direction by more than two standard errors of the
//!   difference (the two means' errors added in quadrature), is `partly`
//!   where it lies in that direction by less (not resolved), and `differs`
//!   where it lies the other way;
//! - **"does not depend on"** agrees where the difference is within two
//!   standard errors, and differs where it is resolved;
//! - a cell of one run counts as exact in a difference (the intact cells:
//!   an intact lattice has nothing random, its one run is its value); a
//!   porous cell of one seed would then resolve any difference: run more;
//!   two single runs are "the same" within 1% of their size;
//! - a claim of several parts (both T*, both c, a direction and its numbers)
//!   agrees where every part agrees, differs where every part differs, and
//!   is `partly` otherwise; a direction resolved with numbers that differ is
//!   `partly`;
//! - `not measurable` says why.

use super::statistics::{CellReport, Stat};
use serde::Serialize;

/// A verdict, in CLAIMS.md's words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Within the paper's spread or two standard errors; the direction resolved.
    Agree,
    /// The same direction or shape, not the number.
    Partly,
    /// Neither.
    Differ,
    /// Not measured (the row says why).
    NotMeasurable,
}

impl Verdict {
    /// The word of the report.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Agree => "agree",
            Verdict::Partly => "partly",
            Verdict::Differ => "differ",
            Verdict::NotMeasurable => "not measurable",
        }
    }

    /// A claim of these parts (the rule of the module's doc).
    fn all(parts: &[Verdict]) -> Verdict {
        let measured: Vec<Verdict> = parts.iter().copied().filter(|v| *v != Verdict::NotMeasurable).collect();
        if measured.is_empty() {
            Verdict::NotMeasurable
        } else if measured.len() == parts.len() && measured.iter().all(|v| *v == Verdict::Agree) {
            Verdict::Agree
        } else if measured.iter().all(|v| *v == Verdict::Differ) {
            Verdict::Differ
        } else {
            Verdict::Partly
        }
    }
}

/// One claim of the paper, judged.
#[derive(Clone, Debug, Serialize)]
pub struct Claim {
    /// Its number in CLAIMS.md.
    pub number: usize,
    /// What the paper says.
    pub claim: &'static str,
    /// The samples it is about.
    pub samples: &'static str,
    /// The paper's value (in the cells' convention where it is a number).
    pub paper: String,
    /// fracnet's (mean +- standard error, n seeds).
    pub fracnet: String,
    /// The verdict.
    pub verdict: Verdict,
    /// How the verdict follows (or why it cannot be measured).
    pub why: String,
    /// Where it is seen: the paper's figure, the report's file.
    pub figure: &'static str,
}

/// The four cells, found by scene.
struct Cells<'a> {
    hot: Option<&'a CellReport>,
    cold: Option<&'a CellReport>,
    intact_hot: Option<&'a CellReport>,
    intact_cold: Option<&'a CellReport>,
}

/// `mean +- stderr (n)`, to `digits`.
fn show(s: &Stat, digits: usize) -> String {
    if s.n_seeds == 0 || !s.mean.is_finite() {
        return "not measured".into();
    }
    if s.stderr.is_finite() {
        format!("{:.digits$} +- {:.digits$} (n = {})", s.mean, s.stderr, s.n_seeds)
    } else {
        format!("{:.digits$} (n = {})", s.mean, s.n_seeds)
    }
}

/// The paper's value of a statistic, to `digits`.
fn paper_of(s: &Stat, digits: usize) -> String {
    match (s.paper, s.paper_spread) {
        (Some(v), Some(sp)) => format!("{v:.digits$} +- {sp:.digits$}"),
        (Some(v), None) => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

fn measured(s: &Stat) -> bool {
    s.n_seeds > 0 && s.mean.is_finite()
}

/// The value rule on `s` against its paper value.
fn value(s: &Stat) -> Verdict {
    match s.verdict {
        "agree" => Verdict::Agree,
        "differ" => Verdict::Differ,
        _ => Verdict::NotMeasurable,
    }
}

/// a - b and its standard error, a cell of one run taken as exact.
fn difference(a: &Stat, b: &Stat) -> (f64, f64) {
    let err = |s: &Stat| if s.n_seeds == 1 { 0.0 } else { s.stderr };
    (a.mean - b.mean, err(a).hypot(err(b)))
}

/// The direction rule: `a` above `b` (`up`) or below it.
fn direction(a: &Stat, b: &Stat, up: bool) -> Verdict {
    if !measured(a) || !measured(b) {
        return Verdict::NotMeasurable;
    }
    let (d, se) = difference(a, b);
    let d = if up { d } else { -d };
    if d > 0.0 && se.is_finite() && d > 2.0 * se {
        Verdict::Agree
    } else if d > 0.0 {
        Verdict::Partly
    } else {
        Verdict::Differ
    }
}

/// The "does not depend on" rule on `a` against `b`.
fn same(a: &Stat, b: &Stat) -> Verdict {
    if !measured(a) || !measured(b) {
        return Verdict::NotMeasurable;
    }
    let (d, se) = difference(a, b);
    // Two single runs have no error: the same within 1% of their size.
    let tol = if se == 0.0 {
        0.01 * a.mean.abs().max(b.mean.abs())
    } else {
        2.0 * se
    };
    if tol.is_finite() && d.abs() <= tol {
        Verdict::Agree
    } else {
        Verdict::Differ
    }
}

/// A direction with the paper's numbers of both sides: agree where the
/// direction is resolved and both numbers agree, `partly` where the
/// direction holds but a number differs.
fn direction_and_values(a: &Stat, b: &Stat, up: bool) -> Verdict {
    match direction(a, b, up) {
        Verdict::Agree if value(a) == Verdict::Agree && value(b) == Verdict::Agree => Verdict::Agree,
        Verdict::Agree => Verdict::Partly,
        v => v,
    }
}

/// "x: A vs B" for two statistics.
fn versus(label: &str, a: &Stat, b: &Stat, digits: usize) -> String {
    format!("{label}: {} vs {}", show(a, digits), show(b, digits))
}

/// A statistic of two cells where both exist.
fn pair<'a, F: Fn(&'a CellReport) -> &'a Stat>(
    a: Option<&'a CellReport>,
    b: Option<&'a CellReport>,
    f: F,
) -> Option<(&'a Stat, &'a Stat)> {
    Some((f(a?), f(b?)))
}

/// The verdict of a part that needs two cells, `not measurable` without them.
fn part<'a, F: Fn(&'a CellReport) -> &'a Stat>(
    a: Option<&'a CellReport>,
    b: Option<&'a CellReport>,
    f: F,
    rule: impl Fn(&Stat, &Stat) -> Verdict,
) -> Verdict {
    pair(a, b, f).map_or(Verdict::NotMeasurable, |(x, y)| rule(x, y))
}

/// Text of a part, or "cell not run".
fn text<'a, F: Fn(&'a CellReport) -> &'a Stat>(
    label: &str,
    a: Option<&'a CellReport>,
    b: Option<&'a CellReport>,
    f: F,
    digits: usize,
) -> String {
    pair(a, b, f).map_or(format!("{label}: a cell not run"), |(x, y)| versus(label, x, y, digits))
}

/// The claims of the paper, judged from `cells`.
pub fn judge(cells: &[CellReport]) -> Vec<Claim> {
    let find = |scene: &str| cells.iter().find(|c| c.scene == scene);
    let k = Cells {
        hot: find("paper"),
        cold: find("paper-cold"),
        intact_hot: find("paper-intact"),
        intact_cold: find("paper-intact-cold"),
    };
    let mut out = Vec::with_capacity(29);
    let mut push = |number, claim, samples, paper: String, fracnet: String, verdict, why: String, figure| {
        out.push(Claim {
            number,
            claim,
            samples,
            paper,
            fracnet,
            verdict,
            why,
            figure,
        })
    };
    let each = |cs: &[Option<&CellReport>], f: &dyn Fn(&CellReport) -> Verdict| -> Vec<Verdict> {
        cs.iter().map(|c| c.map_or(Verdict::NotMeasurable, f)).collect()
    };
    let both_c = [k.intact_hot, k.intact_cold];
    let porous = [k.hot, k.cold];
    let all4 = [k.intact_hot, k.intact_cold, k.hot, k.cold];
    let cells_text = |cs: &[Option<&CellReport>], f: &dyn Fn(&CellReport) -> String| -> String {
        cs.iter()
            .flatten()
            .map(|c| format!("{}: {}", c.scene, f(c)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    let paper_text = |cs: &[Option<&CellReport>], f: &dyn Fn(&CellReport) -> String| -> String {
        cs.iter()
            .flatten()
            .map(|c| format!("{}: {}", c.scene, f(c)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    fn stiff(c: &CellReport) -> &Stat {
        &c.stiffness_past_soft_stage
    }

    // 1-2: the stiffness past the soft stage against the paper's.
    for (number, claim, samples, cs) in [
        (1, "intact stiffness", "c = 0, both T*", both_c),
        (2, "porous stiffness", "c = 0.3, both T*", porous),
    ] {
        let v = Verdict::all(&each(&cs, &|c| value(stiff(c))));
        push(
            number,
            claim,
            samples,
            paper_text(&cs, &|c| paper_of(stiff(c), 2)),
            cells_text(&cs, &|c| show(stiff(c), 3)),
            v,
            "the fit past the paper's soft stage against its value (value rule), each cell".into(),
            "Fig. 2; fig2_stress_strain.png",
        );
    }
    // 3: the stiffness does not depend on T*.
    let parts = [
        part(k.intact_hot, k.intact_cold, stiff, same),
        part(k.hot, k.cold, stiff, same),
    ];
    push(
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
    );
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
    push(
        4,
        "a soft first stage, then linear",
        "all curves",
        "soft below the paper's eps 0.005".into(),
        cells_text(&all4, &|c| format!("offset {}", show(&c.stress_offset, 5))),
        Verdict::all(&soft),
        "a soft stage below a linear part leaves the linear fit a negative intercept: the intercept below zero by two standard errors, each cell (the paper's positive offset, claim 15, says the opposite)".into(),
        "Fig. 2; fig2_stress_strain.png",
    );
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
        push(
            number,
            claim,
            "both T*",
            paper_text(&all4, &|c| paper_of(f(c), digits)),
            format!(
                "{}; {}",
                text("hot porous vs intact", k.hot, k.intact_hot, f, digits),
                text("cold", k.cold, k.intact_cold, f, digits)
            ),
            Verdict::all(&parts),
            "the direction at each T*, with the paper's numbers".into(),
            "Table 1; fig2_stress_strain.png",
        );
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
        push(
            number,
            claim,
            "both c",
            paper_text(&all4, &|c| paper_of(f(c), 4)),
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
        );
    }
    // 9: the shape after the peak.
    fn drop(c: &CellReport) -> &Stat {
        &c.largest_drop_after_peak
    }
    let parts = [
        part(k.intact_cold, k.intact_hot, drop, |a, b| direction(a, b, true)),
        part(k.cold, k.hot, drop, |a, b| direction(a, b, true)),
    ];
    push(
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
    );
    // 10: cavities.
    fn cav(c: &CellReport) -> &Stat {
        &c.cavities_at_peak
    }
    push(
        10,
        "more damage cavities when hot",
        "c = 0.3",
        "Figs. 3, 4 (a count seen)".into(),
        text(
            &format!(
                "cavities of {} triangles or more at the peak, hot vs cold",
                super::run_result::CAVITY_MIN_TRIANGLES
            ),
            k.hot,
            k.cold,
            cav,
            1,
        ),
        part(k.hot, k.cold, cav, |a, b| direction(a, b, true)),
        "the direction".into(),
        "Figs. 3-4; fig3_damage-CELL.png",
    );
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
    push(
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
    );
    // 12-14: the broken bonds.
    fn broken(c: &CellReport) -> &Stat {
        &c.broken_bonds
    }
    push(
        12,
        "total broken bonds",
        "c = 0.3",
        paper_text(&porous, &|c| paper_of(broken(c), 0)),
        cells_text(&porous, &|c| show(broken(c), 0)),
        Verdict::all(&each(&porous, &|c| value(broken(c)))),
        "value rule, each cell (docs/break_study.md: the paper's count is a third of the fewest bonds any crack across this lattice breaks)".into(),
        "Fig. 5; fig5_broken_bonds.png",
    );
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
    push(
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
    );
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
    push(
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
    );
    // 15: the stress offset.
    fn offset(c: &CellReport) -> &Stat {
        &c.stress_offset
    }
    push(
        15,
        "a positive stress offset, proportional to T*, independent of the disorder",
        "all four cells",
        paper_text(&all4, &|c| paper_of(offset(c), 5)),
        cells_text(&all4, &|c| show(offset(c), 5)),
        Verdict::all(&each(&all4, &|c| value(offset(c)))),
        "value rule, each cell (the intercept of the fit from measure.fit_start)".into(),
        "Fig. 2; fig2_stress_strain.png",
    );
    // 16: <E> constant, fluctuating ~10%.
    fn fluct(c: &CellReport) -> &Stat {
        &c.kinetic_energy_fluctuation
    }
    push(
        16,
        "<E> constant over the whole test, fluctuating ~10%",
        "all",
        "~10%".into(),
        cells_text(&all4, &|c| show(fluct(c), 2)),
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
    );
    // 17: T*.
    fn t(c: &CellReport) -> &Stat {
        &c.t_star_paper_lattice
    }
    push(
        17,
        "N = 1e5 and 1e6 give T* = 80 and 8",
        "all",
        cells_text(&all4, &|c| format!("{}", c.paper_t_star)),
        cells_text(&all4, &|c| {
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
    );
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
        push(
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
        );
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
    push(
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
    );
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
    push(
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
    );
    push(
        24,
        "the lower cut-offs of AWC and min-max differ (overhangs)",
        "c = 0.3 profiles",
        "-".into(),
        "-".into(),
        Verdict::NotMeasurable,
        "fracnet fits both exponents over a fixed range of scales (docs/analysis.md) and does not fit where each method's power law starts".into(),
        "Figs. 7-8",
    );
    // 25-27: the tracked cavity (hot porous cell).
    let tracked: Vec<&Vec<super::run_result::CavityStage>> = k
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
    push(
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
    );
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
    push(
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
    );
    push(
        27,
        "the cavity's two sides are D = 1 and self-affine with zeta ~ 0.6 over 6-50 spacings",
        "c = 0.3, T* = 80",
        "1, 0.6".into(),
        "-".into(),
        Verdict::NotMeasurable,
        "fracnet's analysis measures the average-mass D of a cavity's whole contour; it does not cut the contour into its two sides nor fit their roughness".into(),
        "Fig. 10",
    );
    // 28: where the damage lies.
    fn tip(c: &CellReport) -> &Stat {
        &c.first_tip_distance
    }
    push(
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
    );
    fn amp(c: &CellReport) -> &Stat {
        &c.profile_amplitude
    }
    push(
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
    );
    out
}

/// The tally: how many claims got each verdict.
pub fn tally(claims: &[Claim]) -> [(Verdict, usize); 4] {
    [Verdict::Agree, Verdict::Partly, Verdict::Differ, Verdict::NotMeasurable]
        .map(|v| (v, claims.iter().filter(|c| c.verdict == v).count()))
}

/// The claims section of `report.md`.
pub fn markdown(claims: &[Claim]) -> String {
    use std::fmt::Write as _;
    let mut md = String::from("## The paper's claims\n\n");
    let t = tally(claims);
    let _ = writeln!(
        md,
        "Each claim of the paper about its simulations (numbered as in the study's CLAIMS.md), judged from the runs by the \
         rules of `src/reproduce/claims.rs`: a value agrees within the paper's spread or two standard errors; a \
         direction agrees where resolved by two standard errors of the difference, is `partly` where it points the \
         paper's way unresolved, and differs the other way. Tally: {}.\n",
        t.iter()
            .map(|(v, n)| format!("{n} {}", v.word()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    md.push_str(
        "| # | claim | samples | paper | fracnet | verdict | how | seen in |\n|---|---|---|---|---|---|---|---|\n",
    );
    for c in claims {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | **{}** | {} | {} |",
            c.number,
            c.claim,
            c.samples,
            c.paper,
            c.fracnet,
            c.verdict.word(),
            c.why,
            c.figure
        );
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stat(mean: f64, stderr: f64, n: usize) -> Stat {
        Stat {
            mean,
            stderr,
            n_seeds: n,
            paper: None,
            paper_spread: None,
            verdict: "no paper value",
        }
    }

    #[test]
    fn a_direction_is_resolved_by_two_standard_errors_of_the_difference() {
        // Difference 0.3, its error sqrt(0.1^2 + 0.1^2) = 0.141: resolved.
        assert_eq!(direction(&stat(1.3, 0.1, 5), &stat(1.0, 0.1, 5), true), Verdict::Agree);
        // Difference 0.2 < 2 x 0.141: the paper's way, unresolved.
        assert_eq!(direction(&stat(1.2, 0.1, 5), &stat(1.0, 0.1, 5), true), Verdict::Partly);
        assert_eq!(direction(&stat(0.9, 0.1, 5), &stat(1.0, 0.1, 5), true), Verdict::Differ);
        assert_eq!(
            direction(&stat(0.9, 0.1, 5), &stat(1.0, 0.1, 5), false),
            Verdict::Partly
        );
        // One run a side: taken as exact, any difference resolved.
        assert_eq!(
            direction(&stat(2.0, f64::NAN, 1), &stat(1.0, f64::NAN, 1), true),
            Verdict::Agree
        );
        assert_eq!(same(&stat(2.0, f64::NAN, 1), &stat(2.0, f64::NAN, 1)), Verdict::Agree);
        assert_eq!(same(&stat(1.1, 0.1, 5), &stat(1.0, 0.1, 5)), Verdict::Agree);
        assert_eq!(same(&stat(1.5, 0.1, 5), &stat(1.0, 0.1, 5)), Verdict::Differ);
    }

    #[test]
    fn a_claim_of_parts_agrees_only_where_every_part_does() {
        use Verdict::*;
        assert_eq!(Verdict::all(&[Agree, Agree]), Agree);
        assert_eq!(Verdict::all(&[Agree, Differ]), Partly);
        assert_eq!(Verdict::all(&[Differ, Differ]), Differ);
        assert_eq!(Verdict::all(&[Agree, NotMeasurable]), Partly);
        assert_eq!(Verdict::all(&[NotMeasurable, NotMeasurable]), NotMeasurable);
    }

    #[test]
    fn without_runs_every_claim_is_listed_and_none_is_judged() {
        let claims = judge(&[]);
        assert_eq!(claims.len(), 29);
        assert!(claims.iter().enumerate().all(|(k, c)| c.number == k + 1));
        assert!(claims.iter().all(|c| c.verdict == Verdict::NotMeasurable), "{claims:?}");
    }
}
