//! The paper's 29 claims about its simulations (`CLAIMS.md` of the study),
//! each judged from the cells' runs: the samples it is about, the paper's
//! value in the cells' convention, fracnet's, a verdict computed by the
//! rules below, and the figure it is seen in. No verdict is typed in.
//!
//! The rules, fixed before looking at the numbers:
//! - **a value** agrees where fracnet's mean lies within the paper's stated
//!   spread or two standard errors of the paper's value ([`Stat::verdict`](super::Stat::verdict));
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

mod breaking;
mod roughness_and_cavities;
mod rules;
mod strength;

use super::statistics::CellReport;
use serde::Serialize;

pub use rules::Verdict;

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
pub(super) struct Cells<'a> {
    hot: Option<&'a CellReport>,
    cold: Option<&'a CellReport>,
    intact_hot: Option<&'a CellReport>,
    intact_cold: Option<&'a CellReport>,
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
    let mut out = strength::strength(&k);
    out.extend(breaking::breaking(&k));
    out.extend(roughness_and_cavities::roughness_and_cavities(&k));
    out
}

/// A claim's row.
#[allow(clippy::too_many_arguments)]
fn row(
    number: usize,
    claim: &'static str,
    samples: &'static str,
    paper: String,
    fracnet: String,
    verdict: Verdict,
    why: String,
    figure: &'static str,
) -> Claim {
    Claim {
        number,
        claim,
        samples,
        paper,
        fracnet,
        verdict,
        why,
        figure,
    }
}

/// `f` of each cell of `cs`, `not measurable` where it was not run.
fn each(cs: &[Option<&CellReport>], f: &dyn Fn(&CellReport) -> Verdict) -> Vec<Verdict> {
    cs.iter().map(|c| c.map_or(Verdict::NotMeasurable, f)).collect()
}

/// "scene: f(cell)" for each cell run, joined.
fn per_cell(cs: &[Option<&CellReport>], f: &dyn Fn(&CellReport) -> String) -> String {
    cs.iter()
        .flatten()
        .map(|c| format!("{}: {}", c.scene, f(c)))
        .collect::<Vec<_>>()
        .join("; ")
}

impl<'a> Cells<'a> {
    /// The intact cells, the porous cells, all four (each hot then cold).
    #[allow(clippy::type_complexity)]
    fn groups(
        &self,
    ) -> (
        [Option<&'a CellReport>; 2],
        [Option<&'a CellReport>; 2],
        [Option<&'a CellReport>; 4],
    ) {
        (
            [self.intact_hot, self.intact_cold],
            [self.hot, self.cold],
            [self.intact_hot, self.intact_cold, self.hot, self.cold],
        )
    }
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

    #[test]
    fn without_runs_every_claim_is_listed_and_none_is_judged() {
        let claims = judge(&[]);
        assert_eq!(claims.len(), 29);
        assert!(claims.iter().enumerate().all(|(k, c)| c.number == k + 1));
        assert!(claims.iter().all(|c| c.verdict == Verdict::NotMeasurable), "{claims:?}");
    }
}
