//! The rules a claim is judged by, and their pieces: a verdict, the value,
//! direction and "does not depend on" rules over two cells' statistics,
//! and how a claim of several parts combines them (the module doc of
//! `claims` states them).

use super::super::statistics::{CellReport, Stat};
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
    pub(super) fn all(parts: &[Verdict]) -> Verdict {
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

/// `mean +- stderr (n)`, to `digits`.
pub(super) fn show(s: &Stat, digits: usize) -> String {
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
pub(super) fn paper_of(s: &Stat, digits: usize) -> String {
    match (s.paper, s.paper_spread) {
        (Some(v), Some(sp)) => format!("{v:.digits$} +- {sp:.digits$}"),
        (Some(v), None) => format!("{v:.digits$}"),
        _ => "-".into(),
    }
}

pub(super) fn measured(s: &Stat) -> bool {
    s.n_seeds > 0 && s.mean.is_finite()
}

/// The value rule on `s` against its paper value.
pub(super) fn value(s: &Stat) -> Verdict {
    match s.verdict {
        "agree" => Verdict::Agree,
        "differ" => Verdict::Differ,
        _ => Verdict::NotMeasurable,
    }
}

/// a - b and its standard error, a cell of one run taken as exact.
pub(super) fn difference(a: &Stat, b: &Stat) -> (f64, f64) {
    let err = |s: &Stat| if s.n_seeds == 1 { 0.0 } else { s.stderr };
    (a.mean - b.mean, err(a).hypot(err(b)))
}

/// The direction rule: `a` above `b` (`up`) or below it.
pub(super) fn direction(a: &Stat, b: &Stat, up: bool) -> Verdict {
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
pub(super) fn same(a: &Stat, b: &Stat) -> Verdict {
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
pub(super) fn direction_and_values(a: &Stat, b: &Stat, up: bool) -> Verdict {
    match direction(a, b, up) {
        Verdict::Agree if value(a) == Verdict::Agree && value(b) == Verdict::Agree => Verdict::Agree,
        Verdict::Agree => Verdict::Partly,
        v => v,
    }
}

/// "x: A vs B" for two statistics.
pub(super) fn versus(label: &str, a: &Stat, b: &Stat, digits: usize) -> String {
    format!("{label}: {} vs {}", show(a, digits), show(b, digits))
}

/// A statistic of two cells where both exist.
pub(super) fn pair<'a, F: Fn(&'a CellReport) -> &'a Stat>(
    a: Option<&'a CellReport>,
    b: Option<&'a CellReport>,
    f: F,
) -> Option<(&'a Stat, &'a Stat)> {
    Some((f(a?), f(b?)))
}

/// The verdict of a part that needs two cells, `not measurable` without them.
pub(super) fn part<'a, F: Fn(&'a CellReport) -> &'a Stat>(
    a: Option<&'a CellReport>,
    b: Option<&'a CellReport>,
    f: F,
    rule: impl Fn(&Stat, &Stat) -> Verdict,
) -> Verdict {
    pair(a, b, f).map_or(Verdict::NotMeasurable, |(x, y)| rule(x, y))
}

/// Text of a part, or "cell not run".
pub(super) fn text<'a, F: Fn(&'a CellReport) -> &'a Stat>(
    label: &str,
    a: Option<&'a CellReport>,
    b: Option<&'a CellReport>,
    f: F,
    digits: usize,
) -> String {
    pair(a, b, f).map_or(format!("{label}: a cell not run"), |(x, y)| versus(label, x, y, digits))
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
}
