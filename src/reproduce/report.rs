//! `report.md`: Table 1 side by side with the paper.

use super::*;

fn fmt(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "-".into()
    }
}

/// The sentence on a run not finished yet: where it stands, its stress
/// so far and its T* so far (a quasi-static run: where it stands and its
/// stress; it has no MD steps and no T*).
fn unfinished_line(u: &Unfinished, quasi_static: bool) -> String {
    let head = format!(
        "Seed {} not finished (checkpointed; the same command goes on with it), not in the table: strain step {} of at most {} ",
        u.seed, u.strain_steps, u.max_strain_steps
    );
    let stress = match u.peak_so_far {
        Some([eps, sigma]) => format!(
            " Its stress so far peaked at {} at eps = {}, and is {} now.",
            fmt(sigma, 4),
            fmt(eps, 4),
            fmt(u.stress_now, 4)
        ),
        None => String::new(),
    };
    if quasi_static {
        // No bound on what is left: a step that breaks bonds relaxes for far longer.
        return format!(
            "{head}(eps = {}, {:.0} s, {:.0} s a strain step so far), {} bonds broken; the steps that break bonds take longer.{stress}",
            fmt(u.strain, 4),
            u.wall_seconds,
            u.wall_seconds / u.strain_steps.max(1) as f64,
            u.broken_bonds
        );
    }
    let pace = format!(
        "At its pace so far, at most {:.1} h to go.",
        u.seconds_left_at_most() / 3600.0
    );
    // The last few strain steps: enough to see whether T* has levelled off.
    let tail = &u.t_star[u.t_star.len().saturating_sub(5)..];
    let t: Vec<String> = tail.iter().map(|t| fmt(*t, 1)).collect();
    format!(
        "{head}(eps = {}, {:.2e} MD steps, {:.0} s), {} bonds broken; T* over the last {} strain steps: {}.{stress} {pace}",
        fmt(u.strain, 4),
        u.md_steps as f64,
        u.wall_seconds,
        u.broken_bonds,
        tail.len(),
        t.join(", "),
    )
}

/// One entry of the summary table: `mean +- stderr (paper)`, the paper's
/// value only where it gives one, the error only over two values or more.
fn entry(s: &Stat, digits: usize) -> String {
    if s.n_seeds == 0 {
        return "-".into();
    }
    let mut e = fmt(s.mean, digits);
    if s.stderr.is_finite() {
        e.push_str(&format!(" +- {}", fmt(s.stderr, digits)));
    }
    if let Some(p) = s.paper {
        e.push_str(&format!(" ({})", fmt(p, digits)));
    }
    e
}

/// Table 1 in one table, a line per cell (the paper's values in brackets,
/// in the cells' convention): the summary the README quotes.
pub fn summary_table(cells: &[CellReport]) -> String {
    use std::fmt::Write as _;
    let mut md = String::from(
        "| cell | c | T* (paper lattice) | runs | eps at sigma_max | sigma_max | eps_max | stiffness past the soft stage | broken bonds | at the clamps | zeta AWC | zeta min-max |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in cells {
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.scene,
            c.c,
            entry(&c.t_star_paper_lattice, 1),
            c.runs.len(),
            entry(&c.eps_at_sigma_max, 4),
            entry(&c.sigma_max, 4),
            entry(&c.eps_max, 4),
            entry(&c.stiffness_past_soft_stage, 3),
            entry(&c.broken_bonds, 0),
            entry(&c.clamp_share, 2),
            entry(&c.zeta_awc, 2),
            entry(&c.zeta_minmax, 2),
        );
    }
    md
}

/// `report.md`: Table 1 side by side with the paper, one block per cell.
pub fn markdown(scale: Scale, cells: &[CellReport], wall_seconds: f64) -> String {
    use std::fmt::Write as _;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Table 1 of the paper, reproduced by fracnet ({} scale)\n",
        scale.name()
    );
    let _ = writeln!(
        md,
        "Each number is the mean over seeds +- its standard error (n = seeds; for zeta, seeds x two surfaces). \
         `agree`: within two standard errors or the paper's stated spread of the paper's value; `differ` otherwise. \
         The paper's values are single samples. Wall clock of the runs, summed: {:.0} s.\n",
        wall_seconds
    );
    if scale == Scale::Tiny {
        let _ = writeln!(
            md,
            "**Tiny scale: a test of the pipeline, not of the paper.** A lattice this small, with strain steps this large, \
             says nothing about Table 1; run `--scale reduced` or `--scale full` for numbers.\n"
        );
    }
    if scale == Scale::Reduced {
        let (nx, ny, notch, d) = REDUCED;
        let _ = writeln!(
            md,
            "Reduced scale: {nx} x {ny} lattice, notch {notch}, N / {d} (see `src/reproduce/mod.rs`). \
             T* is a total kinetic energy: `T* (paper lattice)` multiplies it by the paper lattice's atoms over these.\n"
        );
    }
    let _ = writeln!(
        md,
        "## Summary\n\nMean +- standard error over the finished runs (the paper's value in brackets, in fracnet's units); the cells' sections below give the verdicts.\n\n{}",
        summary_table(cells)
    );
    let _ = writeln!(md, "{}", super::claims::markdown(&super::claims::judge(cells)));
    for c in cells {
        let what = if c.quasi_static {
            "quasi-static: T* -> 0, a row the paper does not have".to_string()
        } else {
            format!("N = {}, paper: T* = {}", c.n, c.paper_t_star)
        };
        let _ = writeln!(
            md,
            "## {} (c = {}, {what})\n\n{}. The paper's strains and stresses read as `{}` (`strain.convention`), in fracnet's units.{}\n",
            c.scene,
            c.c,
            match c.runs.len() {
                0 => "No finished run yet".to_string(),
                n => format!("{n} finished run(s), {} atoms", c.atoms),
            },
            c.convention,
            if c.c == 0.0 {
                " An intact lattice has nothing random in it: one seed is the whole ensemble."
            } else {
                ""
            }
        );
        let _ = writeln!(md, "| quantity | fracnet | paper | |\n|---|---|---|---|");
        for (name, s, d) in c.rows() {
            let err = if s.stderr.is_finite() {
                format!(" +- {}", fmt(s.stderr, d))
            } else {
                String::new()
            };
            let p = match (s.paper, s.paper_spread) {
                (Some(v), Some(e)) => format!("{} +- {}", fmt(v, d), fmt(e, d)),
                (Some(v), None) => fmt(v, d.max(1)),
                _ => "-".into(),
            };
            let verdict = if s.verdict == "no paper value" { "" } else { s.verdict };
            let _ = writeln!(
                md,
                "| {name} | {}{err} (n = {}) | {p} | {verdict} |",
                fmt(s.mean, d),
                s.n_seeds
            );
        }
        for r in &c.runs {
            if let Some(note) = &r.analysis_note {
                let _ = writeln!(md, "\nSeed {}: {note}.", r.seed);
            }
        }
        let (surfaces, straight) = c.crossover_surfaces;
        if surfaces > 0 {
            let _ = writeln!(
                md,
                "\nCrossover length (`fracnet analyze`, the min-max broken-line fit): found on {} of {surfaces} surfaces; the other {straight} are self-affine over every window width up to a quarter of the profile.",
                surfaces - straight
            );
        }
        if !c.cavity_dimension.is_empty() {
            let bins: Vec<String> = c
                .cavity_dimension
                .iter()
                .map(|(lo, d, n)| format!("{lo:.0}-{:.0}: {d:.2} ({n})", lo + 50.0))
                .collect();
            // The paper measures one cavity of a porous sample at T* = 80 (CLAIMS.md, 26).
            let paper = if c.scene == "paper" {
                " (paper, one cavity of a c = 0.3, T* = 80 sample: 1.5 far, 1.35 closer, 1.0 just before coalescence)"
            } else {
                " (the paper measures cavities of the c = 0.3, T* = 80 samples only)"
            };
            let _ = writeln!(
                md,
                "\nCavity dimension D against distance to the tip (spacings: D (cavities)), all stages of all seeds: {}{paper}.",
                bins.join(", ")
            );
        }
        if c.runs.first().is_some_and(|r| r.tracked_cavity.is_empty()) {
            let _ = writeln!(
                md,
                "\nNo cavity of seed 1 is seen in two saved states or more, so this cell has no Figs. 9-10 (`fig9_cavity`, `fig10_cavity_mass`)."
            );
        }
        // This row's stiffness, or, before it has a run, the MD cells' of its porosity.
        let md_stiffness = crate::statistics::Summary::of(
            cells
                .iter()
                .filter(|o| !o.quasi_static && o.c == c.c)
                .map(|o| o.stiffness.mean)
                .filter(|k| k.is_finite()),
        )
        .mean;
        let stiffness = match c.stiffness.mean.is_finite() {
            true => Some((c.stiffness.mean, "this row's stiffness")),
            false => md_stiffness
                .is_finite()
                .then_some((md_stiffness, "the MD cells' stiffness at this c")),
        };
        let scene = crate::config::Config::scene(c.scene).ok().filter(|_| c.quasi_static);
        if let (Some(scene), Some((k, whose))) = (scene, stiffness) {
            // The strip's height H = ny - 1 in spacings (the rows are one apart).
            let rows = match scale {
                Scale::Full => scene.lattice.ny,
                Scale::Reduced => REDUCED.1,
                Scale::Tiny => TINY.1,
            };
            let height = (rows - 1) as f64;
            let d = &scene.dynamics;
            let (eps, sigma) = crate::break_study::griffith_strip(height, c.c, k, d.alpha, d.break_length);
            let _ = writeln!(
                md,
                "\nGriffith's estimate for the notch (a long edge crack in a strip held by its clamps, {whose}, {k:.3}): eps_c = {eps:.4}, sigma = {sigma:.4}."
            );
        }
        for u in &c.unfinished {
            let _ = writeln!(md, "\n{}", unfinished_line(u, c.quasi_static));
        }
        let _ = writeln!(md);
    }
    let _ = writeln!(md, "\n## Where fracnet differs from the paper\n");
    for c in cells {
        let differ: Vec<&str> = c
            .rows()
            .iter()
            .filter(|r| r.1.verdict == "differ")
            .map(|r| r.0)
            .collect();
        if differ.is_empty() {
            continue;
        }
        let _ = writeln!(
            md,
            "- **{}**: {} differ. Measured with it: T* {} on the paper lattice's scale against the paper's {} (the loading chosen in \
             docs/break_study.md), stiffness {} against {}.{}",
            c.scene,
            differ.join(", "),
            fmt(c.t_star_paper_lattice.mean, 1),
            c.paper_t_star,
            fmt(c.stiffness_past_soft_stage.mean, 3),
            c.stiffness_past_soft_stage.paper.map_or("-".into(), |v| fmt(v, 2)),
            where_it_broke(c),
        );
    }
    let _ = writeln!(md, "\n## Figures\n");
    for (file, what) in FIGURES {
        let _ = writeln!(md, "- `{file}`: {what}");
    }
    let _ = writeln!(md, "\n## Runs\n");
    for c in cells {
        for r in &c.runs {
            let _ = writeln!(md, "- {} seed {}: `{}`", c.scene, r.seed, r.dir.display());
        }
    }
    md
}

/// The sentence on where a cell's bonds broke: along the clamps (a tear, not
/// the paper's crack from the notch) or in the sample.
fn where_it_broke(c: &CellReport) -> String {
    let (all, first) = (&c.clamp_share, &c.first_clamp_share);
    if !all.mean.is_finite() {
        return String::new();
    }
    let pct = |x: f64| format!("{:.0}%", 100.0 * x);
    let what = if all.mean > 0.5 {
        "the sample tears along its clamps rather than cracking from the notch, so its failure numbers and roughness are \
         those of that tear"
    } else if first.mean > 0.5 {
        "the damage starts at the clamps, and most of it is in the sample"
    } else {
        "the damage is in the sample, not along the clamps"
    };
    format!(
        " {} of its broken bonds ({} of the first tenth to break) join a clamp row or the row next to it: {what}.",
        pct(all.mean),
        pct(first.mean)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn where_a_cell_broke_is_told_from_its_clamp_shares() {
        let mut c = CellReport::of(&CELLS[2], 100, Vec::new());
        assert_eq!(where_it_broke(&c), "", "no run, no sentence");
        let mut told = |all: f64, first: f64| {
            c.clamp_share = Stat::of(&[all], None);
            c.first_clamp_share = Stat::of(&[first], None);
            where_it_broke(&c)
        };
        let tear = told(0.82, 1.0);
        assert!(
            tear.contains(" 82% of its broken bonds (100% of the first tenth"),
            "{tear}"
        );
        assert!(tear.contains("tears along its clamps"), "{tear}");
        assert!(told(0.3, 0.9).contains("starts at the clamps"));
        assert!(told(0.01, 0.0).contains("is in the sample, not along the clamps"));
    }

    #[test]
    fn a_summary_entry_gives_the_error_over_two_values_and_the_paper_where_it_has_one() {
        let p = paper(0.046);
        assert_eq!(entry(&Stat::of(&[0.05, 0.06], p), 4), "0.0550 +- 0.0050 (0.0460)");
        assert_eq!(entry(&Stat::of(&[0.05], p), 4), "0.0500 (0.0460)");
        assert_eq!(entry(&Stat::of(&[0.05], None), 4), "0.0500");
        assert_eq!(entry(&Stat::of(&[], p), 4), "-");
        // A quasi-static row: no paper value anywhere, T* zero.
        let qs = CellReport::of(&CELLS[5], 1, Vec::new());
        let line = summary_table(&[qs]).lines().nth(2).unwrap().to_string();
        assert_eq!(
            line,
            "| `paper-quasi-static` | 0.3 | - | 0 | - | - | - | - | - | - | - | - |"
        );
    }
}
