//! Cost against error on the observables: the same reproduction (same
//! scale, cells and seeds) in f64 at the paper's dt = 0.01, the reference,
//! and in f32 at dt = 0.01, 0.02 and 0.04 (N scaled to keep the physical
//! time of a strain step), the last also with the averaging window sampled
//! every tenth step (`strain.sample_every`), the fastest settings. Each Table 1 number of a variant is set against
//! the reference's in units of the reference's spread over seeds (the
//! standard deviation of one sample, not the standard error of the mean): a
//! shift below 1 is an error smaller than the sample-to-sample scatter the
//! paper's single samples carry anyway.

use super::*;

/// The variants of the study, the reference first: (precision, dt, `strain.sample_every`;
/// dt `None` is the scenes' 0.01).
pub const VARIANTS: [(Precision, Option<f64>, u64); 5] = [
    (Precision::F64, None, 1),
    (Precision::F32, None, 1),
    (Precision::F32, Some(0.02), 1),
    (Precision::F32, Some(0.04), 1),
    (Precision::F32, Some(0.04), 10),
];

/// The row of T* on the run's own lattice: the same number as T* on the
/// paper lattice, scaled.
const THIS_LATTICE: &str = "T* (this lattice)";

/// The options of every variant, on the scale, seeds and MD cells of `base`
/// (a quasi-static row has no time step, sampling or precision to vary).
pub fn variants(base: &Options) -> Vec<Options> {
    let cells: Vec<String> = CELLS
        .iter()
        .filter(|c| !c.is_quasi_static() && base.runs_cell(c.scene))
        .map(|c| c.scene.to_string())
        .collect();
    VARIANTS
        .iter()
        .map(|&(precision, dt, sample_every)| Options {
            precision,
            dt,
            sample_every,
            cells: cells.clone(),
            ..base.clone()
        })
        .collect()
}

/// The name of a variant in the tables: "f64, dt 0.01", "f32, dt 0.04, every 10".
pub fn label(opts: &Options) -> String {
    let name = format!("{}, dt {}", opts.precision.name(), opts.dt.unwrap_or(0.01));
    match opts.sample_every {
        1 => name,
        k => format!("{name}, every {k}"),
    }
}

/// One Table 1 number of one variant against the reference.
#[derive(Clone, Debug, Serialize)]
pub struct Shift {
    /// The cell's scene.
    pub scene: &'static str,
    /// The Table 1 row.
    pub quantity: &'static str,
    /// The reference's mean.
    pub reference: f64,
    /// The reference's spread over seeds (standard deviation; NaN with one value).
    pub spread: f64,
    /// The variant's mean.
    pub value: f64,
    /// (value - reference) / spread: 0 where they are equal, infinite where
    /// they differ and the seeds agreed to the bit, NaN with one seed.
    pub shift: f64,
    /// (value - reference) / |reference|.
    pub relative: f64,
}

/// One variant's summary.
#[derive(Clone, Debug, Serialize)]
pub struct VariantRow {
    /// "f32, dt 0.02".
    pub name: String,
    /// Its precision.
    pub precision: &'static str,
    /// Its time step.
    pub dt: f64,
    /// Its `strain.sample_every`.
    pub sample_every: u64,
    /// Wall-clock seconds of its finished runs, summed.
    pub wall_seconds: f64,
    /// The reference's wall clock over this one's.
    pub speedup: f64,
    /// MD steps of its finished runs, summed.
    pub md_steps: f64,
    /// The reference's MD steps over this one's (what dt saves, free of the machine's noise).
    pub step_ratio: f64,
    /// Its numbers against the reference's.
    pub shifts: Vec<Shift>,
    /// The largest |shift| over the numbers of cells with two seeds or more.
    pub worst_shift: f64,
    /// Whether every such shift is below 1 and every cell of the reference was run.
    pub below_spread: bool,
}

/// The spread over seeds of a statistic: its standard error times sqrt(n).
fn spread(s: &Stat) -> f64 {
    s.stderr * (s.n_seeds as f64).sqrt()
}

/// Each variant (after the reference, `measured[0]`) against the reference.
pub fn compare(measured: &[(Options, Vec<CellReport>)]) -> Vec<VariantRow> {
    let Some((_, reference)) = measured.first() else {
        return Vec::new();
    };
    let ref_wall: f64 = reference.iter().map(|c| c.wall_seconds).sum();
    let steps = |cells: &[CellReport]| -> f64 { cells.iter().map(|c| c.md_steps()).sum() };
    let ref_steps = steps(reference);
    measured
        .iter()
        .map(|(opts, cells)| {
            let mut shifts = Vec::new();
            let mut complete = true;
            for r in reference {
                let Some(v) = cells.iter().find(|c| c.scene == r.scene) else {
                    complete = false;
                    continue;
                };
                for ((quantity, a, _), (_, b, _)) in
                    r.rows().into_iter().zip(v.rows()).filter(|r| r.0 .0 != THIS_LATTICE)
                {
                    if a.n_seeds == 0 || b.n_seeds == 0 {
                        complete &= a.n_seeds == 0;
                        continue;
                    }
                    let sd = spread(a);
                    let d = b.mean - a.mean;
                    shifts.push(Shift {
                        scene: r.scene,
                        quantity,
                        reference: a.mean,
                        spread: sd,
                        value: b.mean,
                        shift: if a.n_seeds < 2 {
                            f64::NAN
                        } else if sd > 0.0 {
                            d / sd
                        } else if d == 0.0 {
                            0.0
                        } else {
                            d.signum() * f64::INFINITY
                        },
                        relative: d / a.mean.abs(),
                    });
                }
            }
            let worst = shifts
                .iter()
                .map(|s| s.shift.abs())
                .filter(|x| !x.is_nan())
                .fold(0.0, f64::max);
            let wall: f64 = cells.iter().map(|c| c.wall_seconds).sum();
            VariantRow {
                name: label(opts),
                precision: opts.precision.name(),
                dt: opts.dt.unwrap_or(0.01),
                sample_every: opts.sample_every,
                wall_seconds: wall,
                speedup: ref_wall / wall,
                md_steps: steps(cells),
                step_ratio: ref_steps / steps(cells),
                worst_shift: worst,
                below_spread: complete && worst < 1.0,
                shifts,
            }
        })
        .collect()
}

/// `cost_error.md`: per cell, each number of each variant with its shift; then the summary.
pub fn markdown(scale: Scale, measured: &[(Options, Vec<CellReport>)], rows: &[VariantRow]) -> String {
    let mut md = format!(
        "# Cost against error on the Table 1 numbers ({} scale)\n\n",
        scale.name()
    );
    md.push_str(
        "Reference: f64 at dt = 0.01. Each entry is a variant's mean over seeds and, in brackets, its shift from the \
         reference in units of the reference's spread over seeds (the standard deviation of one sample; `n/a` where \
         one seed is the whole ensemble, as for the intact lattice: then the relative change; `inf` where the seeds \
         agreed exactly and the variant does not). N is scaled with dt \
         to keep the physical time of a strain step. Wall clock is the sum over the variant's runs on a shared \
         machine: its ratios are rough.\n\n",
    );
    let Some((_, reference)) = measured.first() else {
        md.push_str("No variant has finished runs.\n");
        return md;
    };
    for r in reference {
        md.push_str(&format!("## {} (c = {}, N = {} at dt = 0.01)\n\n", r.scene, r.c, r.n));
        md.push_str("| quantity | reference (mean +- sd) |");
        for row in &rows[1..] {
            md.push_str(&format!(" {} |", row.name));
        }
        md.push_str("\n|---|---|");
        md.push_str(&"---|".repeat(rows.len() - 1));
        md.push('\n');
        for (quantity, a, digits) in r.rows().into_iter().filter(|r| r.0 != THIS_LATTICE) {
            if a.n_seeds == 0 {
                continue;
            }
            md.push_str(&format!(
                "| {quantity} | {:.digits$} +- {} (n = {}) |",
                a.mean,
                if spread(a).is_finite() {
                    format!("{:.digits$}", spread(a))
                } else {
                    "-".into()
                },
                a.n_seeds
            ));
            for row in &rows[1..] {
                match row.shifts.iter().find(|s| s.scene == r.scene && s.quantity == quantity) {
                    Some(s) if !s.shift.is_nan() => md.push_str(&format!(" {:.digits$} ({:+.2}) |", s.value, s.shift)),
                    Some(s) => md.push_str(&format!(" {:.digits$} (n/a, {:+.1}%) |", s.value, 100.0 * s.relative)),
                    None => md.push_str(" - |"),
                }
            }
            md.push('\n');
        }
        md.push('\n');
    }
    md.push_str("## Summary\n\n| variant | MD steps | fewer steps | wall clock (s) | speed-up | worst shift (spreads) | below the spread |\n|---|---|---|---|---|---|---|\n");
    for row in rows {
        md.push_str(&format!(
            "| {} | {:.3e} | {:.2}x | {:.0} | {:.2}x | {:.2} | {} |\n",
            row.name,
            row.md_steps,
            row.step_ratio,
            row.wall_seconds,
            row.speedup,
            row.worst_shift,
            if row.below_spread { "yes" } else { "no" }
        ));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(scene: &'static str, sigma: &[f64], wall: f64) -> CellReport {
        let mut c = CellReport::of(&CELLS[2], 100, Vec::new());
        c.scene = scene;
        c.sigma_max = Stat::of(sigma, None);
        c.wall_seconds = wall;
        c
    }

    #[test]
    fn a_shift_is_in_units_of_the_reference_spread_over_seeds() {
        let opts = variants(&Options {
            scale: Scale::Tiny,
            seeds: 3,
            precision: Precision::F32,
            dt: None,
            sample_every: 1,
            cells: Vec::new(),
        });
        // Reference sigma_max 1, 2, 3: mean 2, standard deviation 1.
        let measured = vec![
            (opts[0].clone(), vec![cell("paper", &[1.0, 2.0, 3.0], 100.0)]),
            (opts[1].clone(), vec![cell("paper", &[1.5, 2.5, 3.5], 50.0)]),
            (opts[2].clone(), vec![cell("paper", &[4.0, 4.0, 4.0], 25.0)]),
        ];
        let rows = compare(&measured);
        let sigma = |r: &VariantRow| r.shifts.iter().find(|s| s.quantity == "sigma_max").unwrap().clone();
        assert_eq!(rows[0].name, "f64, dt 0.01");
        assert_eq!(sigma(&rows[0]).shift, 0.0);
        // The standard deviation goes through a square root and back: a few ulps.
        approx::assert_relative_eq!(sigma(&rows[1]).shift, 0.5, max_relative = 1e-14);
        approx::assert_relative_eq!(sigma(&rows[2]).shift, 2.0, max_relative = 1e-14);
        assert_eq!(rows[1].speedup, 2.0);
        assert!(rows[1].below_spread && !rows[2].below_spread);
        let md = markdown(Scale::Tiny, &measured, &rows);
        assert!(
            md.contains("| sigma_max | 2.0000 +- 1.0000 (n = 3) | 2.5000 (+0.50) | 4.0000 (+2.00) |"),
            "{md}"
        );
    }
}
