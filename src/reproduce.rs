//! The reproduction of the paper's Table 1: the four cells (c = 0 and 0.3,
//! N = 1e5 and 1e6, the `paper*` scenes), several seeds each, at the
//! paper's scale or at a reduced one; the statistics over seeds next to the
//! paper's values, and the figures.
//!
//! The runs themselves are driven by the `fracnet reproduce` command (one
//! run directory per cell and seed, resumable); this module plans them
//! ([`plan`]) and turns finished run directories into the report
//! ([`CellReport`], [`markdown`], [`write_figures`]).
//!
//! **Reduced scale.** The lattice is 256 x 41 (a quarter of the width, a
//! fifth of the height, a power of two for the wavelets), the notch 10 (a
//! fifth), and N a fifth of the paper's (2e4 and 2e5): the number of sound
//! crossings of the sample per strain step is kept (the crossing time
//! scales with the height), and with it the decay of the ringing after each
//! jump. T* is a total kinetic energy; the reduced lattice has 1/20 of the
//! paper's atoms, so `t_star_paper_lattice` (T* times the ratio of the atom
//! counts) is the number to set against the paper's. How far the reduced
//! numbers sit from the full ones is measured in the report when both exist.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::integrate::Precision;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Which lattice the cells run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// 64 x 21, notch 5, N / 200: the whole pipeline in seconds, for tests.
    Tiny,
    /// 256 x 41, N / 5 (see the module doc).
    Reduced,
    /// The paper's: 1024 x 201, N = 1e5 and 1e6.
    Full,
}

impl Scale {
    /// Its name in directories and reports.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Tiny => "tiny",
            Scale::Reduced => "reduced",
            Scale::Full => "full",
        }
    }
}

/// A value of the paper, with its stated spread when it gives one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperValue {
    /// The value.
    pub value: f64,
    /// Its "+-", if stated.
    pub spread: Option<f64>,
}

const fn paper(value: f64) -> Option<PaperValue> {
    Some(PaperValue { value, spread: None })
}

const fn paper_pm(value: f64, spread: f64) -> Option<PaperValue> {
    Some(PaperValue {
        value,
        spread: Some(spread),
    })
}

/// One cell of Table 1 and what the paper reports for it.
#[derive(Clone, Copy, Debug)]
pub struct Cell {
    /// The scene that runs it at full scale.
    pub scene: &'static str,
    /// Porosity c.
    pub c: f64,
    /// MD steps per strain step at full scale.
    pub n: u64,
    /// The paper's T*.
    pub t_star: f64,
    /// Strain at sigma_max.
    pub eps_at_sigma_max: Option<PaperValue>,
    /// sigma_max.
    pub sigma_max: Option<PaperValue>,
    /// Strain at complete failure.
    pub eps_max: Option<PaperValue>,
    /// Stiffness after eps = 0.005.
    pub stiffness: Option<PaperValue>,
    /// Intercept of the stiffness fit.
    pub stress_offset: Option<PaperValue>,
    /// Bonds broken at the end.
    pub broken_bonds: Option<PaperValue>,
    /// AWC roughness exponent.
    pub zeta_awc: Option<PaperValue>,
    /// Min-max roughness exponent.
    pub zeta_minmax: Option<PaperValue>,
}

/// The four cells, with the values of `SPEC.md` section 2 (the paper's
/// Table 1 and text). The paper gives the stress offset and the broken
/// bonds for c = 0.3 only, and the roughness without saying which porosity.
pub const CELLS: [Cell; 4] = [
    Cell {
        scene: "paper-intact",
        c: 0.0,
        n: 100_000,
        t_star: 80.0,
        eps_at_sigma_max: paper(0.014),
        sigma_max: paper(0.029),
        eps_max: paper(0.024),
        stiffness: paper_pm(2.5, 0.2),
        stress_offset: None,
        broken_bonds: None,
        zeta_awc: paper_pm(0.60, 0.07),
        zeta_minmax: paper_pm(0.65, 0.1),
    },
    Cell {
        scene: "paper-intact-cold",
        c: 0.0,
        n: 1_000_000,
        t_star: 8.0,
        eps_at_sigma_max: paper(0.0096),
        sigma_max: paper(0.024),
        eps_max: paper(0.012),
        stiffness: paper_pm(2.5, 0.2),
        stress_offset: None,
        broken_bonds: None,
        zeta_awc: paper_pm(0.55, 0.1),
        zeta_minmax: paper_pm(0.55, 0.02),
    },
    Cell {
        scene: "paper",
        c: 0.3,
        n: 100_000,
        t_star: 80.0,
        eps_at_sigma_max: paper(0.023),
        sigma_max: paper(0.017),
        eps_max: paper(0.029),
        stiffness: paper_pm(0.70, 0.04),
        stress_offset: paper(2e-3),
        broken_bonds: paper(241.0),
        zeta_awc: paper_pm(0.60, 0.07),
        zeta_minmax: paper_pm(0.65, 0.1),
    },
    Cell {
        scene: "paper-cold",
        c: 0.3,
        n: 1_000_000,
        t_star: 8.0,
        eps_at_sigma_max: paper(0.022),
        sigma_max: paper(0.013),
        eps_max: paper(0.026),
        stiffness: paper_pm(0.70, 0.04),
        stress_offset: paper(2e-4),
        broken_bonds: paper(209.0),
        zeta_awc: paper_pm(0.55, 0.1),
        zeta_minmax: paper_pm(0.55, 0.02),
    },
];

/// The reduced lattice: columns, atoms per column, notch, and the divisor of N.
pub const REDUCED: (usize, usize, usize, u64) = (256, 41, 10, 5);

/// The tiny lattice of the tests: columns, atoms per column, notch, divisor of N.
pub const TINY: (usize, usize, usize, u64) = (64, 21, 5, 200);

/// What a reproduction runs besides its scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Which lattice.
    pub scale: Scale,
    /// Seeds 1..=seeds per cell.
    pub seeds: u64,
    /// Arithmetic of the kernel.
    pub precision: Precision,
    /// Time step (N scaled to keep the physical time of a strain step); `None`: the scenes' 0.01.
    pub dt: Option<f64>,
}

/// One run of the plan.
#[derive(Clone, Debug)]
pub struct Planned {
    /// Index into [`CELLS`].
    pub cell: usize,
    /// Its seed.
    pub seed: u64,
    /// The configuration it runs.
    pub config: Config,
    /// Its directory, relative to the reproduction's.
    pub dir: PathBuf,
}

/// The configuration of `cell` with `seed` under `opts`.
pub fn config_for(cell: &Cell, seed: u64, opts: &Options) -> Result<Config> {
    let mut c = Config::scene(cell.scene)?;
    c.seed = seed;
    c.dynamics.precision = opts.precision;
    let shrink = match opts.scale {
        Scale::Full => None,
        Scale::Reduced => Some(REDUCED),
        Scale::Tiny => Some(TINY),
    };
    if opts.scale == Scale::Tiny {
        // Strain steps large enough for the tiny sample to break in a few.
        c.strain.increment = 0.004;
    }
    if let Some((nx, ny, notch, n_div)) = shrink {
        c.lattice.nx = nx;
        c.lattice.ny = ny;
        c.lattice.notch = notch;
        c.strain.steps_between = cell.n / n_div;
    }
    if let Some(dt) = opts.dt {
        let base = c.dynamics.dt;
        c.strain.steps_between = ((c.strain.steps_between as f64) * base / dt).round().max(1.0) as u64;
        c.dynamics.dt = dt;
    }
    // Every strain step's state, for the damage maps and the cavities.
    c.output.snapshot_every = 1;
    c.validate()?;
    Ok(c)
}

/// Where the runs of `opts` go, under the reproduction's directory.
pub fn variant_dir(opts: &Options) -> PathBuf {
    let mut name = opts.scale.name().to_string();
    if opts.precision != Precision::F32 {
        name.push('-');
        name.push_str(opts.precision.name());
    }
    if let Some(dt) = opts.dt {
        name.push_str(&format!("-dt{dt}"));
    }
    PathBuf::from(name)
}

/// Seeds a cell runs: an intact lattice without a thermostat has nothing
/// random in it (the seed draws the porosity and the thermostat's noise),
/// so its seeds would repeat the same run to the bit: it runs seed 1 alone.
pub fn seeds_of(cell: &Cell, seeds: u64) -> u64 {
    if cell.c == 0.0 {
        1
    } else {
        seeds
    }
}

/// Every run of a reproduction, the longest first.
pub fn plan(opts: &Options) -> Result<Vec<Planned>> {
    if opts.seeds == 0 {
        return Err(Error::invalid("--seeds", "0", "needs at least one seed per cell"));
    }
    let mut runs = Vec::new();
    for (k, cell) in CELLS.iter().enumerate() {
        for seed in 1..=seeds_of(cell, opts.seeds) {
            runs.push(Planned {
                cell: k,
                seed,
                config: config_for(cell, seed, opts)?,
                dir: variant_dir(opts).join(cell.scene).join(format!("seed{seed}")),
            });
        }
    }
    runs.sort_by_key(|r| std::cmp::Reverse(r.config.strain.steps_between));
    Ok(runs)
}

/// Whether two configurations run the same physics: they may differ in
/// what is written and in how many threads compute it (the results are
/// bit-identical for any thread count and time tile).
pub fn same_run(a: &Config, b: &Config) -> bool {
    let norm = |c: &Config| {
        let mut c = c.clone();
        c.output = Default::default();
        c.dynamics.threads = 0;
        c.dynamics.time_tile = 0;
        c.to_toml()
    };
    norm(a) == norm(b)
}

/// Mean, standard error and seed count of one quantity, with the paper's value.
#[derive(Clone, Debug, Serialize)]
pub struct Stat {
    /// Mean over seeds.
    pub mean: f64,
    /// Standard error of the mean (NaN with one value).
    pub stderr: f64,
    /// Values it is made of.
    pub n_seeds: usize,
    /// The paper's value, if it gives one.
    pub paper: Option<f64>,
    /// The paper's stated spread.
    pub paper_spread: Option<f64>,
    /// `agree` (within two standard errors or the paper's spread), `differ`,
    /// `no paper value`, or `not measured` (no run gave it).
    pub verdict: &'static str,
}

impl Stat {
    /// The statistics of `values` (NaN ones left out) against `paper`.
    pub fn of(values: &[f64], paper: Option<PaperValue>) -> Stat {
        let v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        let n = v.len();
        let mean = if n == 0 {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / n as f64
        };
        let stderr = if n < 2 {
            f64::NAN
        } else {
            let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64;
            (var / n as f64).sqrt()
        };
        let verdict = match paper {
            _ if n == 0 => "not measured",
            None => "no paper value",
            Some(p) => {
                let tol = p
                    .spread
                    .unwrap_or(0.0)
                    .max(if stderr.is_finite() { 2.0 * stderr } else { 0.0 });
                if (mean - p.value).abs() <= tol {
                    "agree"
                } else {
                    "differ"
                }
            }
        };
        Stat {
            mean,
            stderr,
            n_seeds: n,
            paper: paper.map(|p| p.value),
            paper_spread: paper.and_then(|p| p.spread),
            verdict,
        }
    }
}

/// What one finished run gave.
#[derive(Clone, Debug, Serialize)]
pub struct RunResult {
    /// Its seed.
    pub seed: u64,
    /// Its directory.
    pub dir: PathBuf,
    /// `summary.json`.
    pub summary: serde_json::Value,
    /// The roughness exponents of its two surfaces (AWC, min-max), when the analysis gave them.
    pub zeta_awc: Vec<f64>,
    /// Min-max exponents of the two surfaces.
    pub zeta_minmax: Vec<f64>,
    /// Mean cavity dimension by distance to the tip: (bin start, D, count).
    pub dimension_by_distance: Vec<(f64, f64, usize)>,
    /// Why the analysis gave no roughness, if it gave none.
    pub analysis_note: Option<String>,
}

impl RunResult {
    fn number(&self, key: &str) -> f64 {
        self.summary.get(key).and_then(|v| v.as_f64()).unwrap_or(f64::NAN)
    }
}

/// One cell of the report.
#[derive(Clone, Debug, Serialize)]
pub struct CellReport {
    /// Its scene.
    pub scene: &'static str,
    /// Porosity.
    pub c: f64,
    /// MD steps per strain step of these runs.
    pub n: u64,
    /// Atoms of these runs' lattice.
    pub atoms: usize,
    /// The paper's T* for the cell.
    pub paper_t_star: f64,
    /// T* (mean over each run's rows), this lattice.
    pub t_star: Stat,
    /// T* times the paper lattice's atoms over these runs' (the same as `t_star` at full scale).
    pub t_star_paper_lattice: Stat,
    /// Strain at sigma_max.
    pub eps_at_sigma_max: Stat,
    /// sigma_max.
    pub sigma_max: Stat,
    /// Strain at failure.
    pub eps_max: Stat,
    /// Stiffness after eps = 0.005.
    pub stiffness: Stat,
    /// Its intercept.
    pub stress_offset: Stat,
    /// Bonds broken at the end.
    pub broken_bonds: Stat,
    /// AWC exponent over seeds and both surfaces.
    pub zeta_awc: Stat,
    /// Min-max exponent over seeds and both surfaces.
    pub zeta_minmax: Stat,
    /// Cavity dimension D (average mass) against distance to the crack tip,
    /// pooled over the runs' stages: (bin start in spacings, mean D, cavities).
    pub cavity_dimension: Vec<(f64, f64, usize)>,
    /// Wall-clock seconds of its runs, summed.
    pub wall_seconds: f64,
    /// The runs.
    pub runs: Vec<RunResult>,
}

/// The runs' D-by-distance bins pooled: each bin's mean weighted by its cavities.
fn pooled_dimension(runs: &[RunResult]) -> Vec<(f64, f64, usize)> {
    let mut bins: std::collections::BTreeMap<i64, (f64, usize)> = Default::default();
    for r in runs {
        for &(lo, d, n) in &r.dimension_by_distance {
            let e = bins.entry(lo.round() as i64).or_default();
            e.0 += d * n as f64;
            e.1 += n;
        }
    }
    bins.into_iter()
        .filter(|(_, (_, n))| *n > 0)
        .map(|(lo, (s, n))| (lo as f64, s / n as f64, n))
        .collect()
}

/// Atoms of the paper lattice (1024 x 201).
pub const PAPER_ATOMS: f64 = 1024.0 * 201.0;

impl CellReport {
    /// The statistics of `cell` over its finished `runs`, planned with `n` MD steps per strain step.
    pub fn of(cell: &Cell, n: u64, runs: Vec<RunResult>) -> CellReport {
        let col = |key: &str| runs.iter().map(|r| r.number(key)).collect::<Vec<f64>>();
        let atoms = runs.first().map_or(f64::NAN, |r| r.number("atoms"));
        let t = col("t_star_mean");
        let scale = PAPER_ATOMS / atoms;
        let flat =
            |f: fn(&RunResult) -> &Vec<f64>| runs.iter().flat_map(|r| f(r).iter().copied()).collect::<Vec<f64>>();
        CellReport {
            scene: cell.scene,
            c: cell.c,
            n,
            atoms: atoms as usize,
            paper_t_star: cell.t_star,
            t_star: Stat::of(&t, None),
            t_star_paper_lattice: Stat::of(&t.iter().map(|x| x * scale).collect::<Vec<_>>(), paper(cell.t_star)),
            eps_at_sigma_max: Stat::of(&col("eps_at_sigma_max"), cell.eps_at_sigma_max),
            sigma_max: Stat::of(&col("sigma_max"), cell.sigma_max),
            eps_max: Stat::of(&col("eps_max"), cell.eps_max),
            stiffness: Stat::of(&col("stiffness"), cell.stiffness),
            stress_offset: Stat::of(&col("stiffness_intercept"), cell.stress_offset),
            broken_bonds: Stat::of(&col("broken_bonds"), cell.broken_bonds),
            zeta_awc: Stat::of(&flat(|r| &r.zeta_awc), cell.zeta_awc),
            zeta_minmax: Stat::of(&flat(|r| &r.zeta_minmax), cell.zeta_minmax),
            wall_seconds: col("wall_seconds").iter().filter(|x| x.is_finite()).sum(),
            cavity_dimension: pooled_dimension(&runs),
            runs,
        }
    }

    /// The rows of Table 1 for this cell: (name, statistic, format precision).
    pub fn rows(&self) -> [(&'static str, &Stat, usize); 10] {
        [
            ("T* (paper lattice)", &self.t_star_paper_lattice, 1),
            ("eps at sigma_max", &self.eps_at_sigma_max, 4),
            ("sigma_max", &self.sigma_max, 4),
            ("eps_max", &self.eps_max, 4),
            ("stiffness", &self.stiffness, 3),
            ("stress offset", &self.stress_offset, 5),
            ("broken bonds", &self.broken_bonds, 0),
            ("zeta AWC", &self.zeta_awc, 2),
            ("zeta min-max", &self.zeta_minmax, 2),
            ("T* (this lattice)", &self.t_star, 1),
        ]
    }
}

/// Reads a finished run directory (its `summary.json`; the roughness and
/// cavities from `analysis` when given).
pub fn read_run(
    dir: &Path,
    seed: u64,
    analysis: Option<&crate::analysis::run_analysis::RunAnalysis>,
) -> Result<RunResult> {
    let p = dir.join("summary.json");
    let text = std::fs::read_to_string(&p).map_err(|e| Error::io(&p, e))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::Analysis(format!("{}: {e}", p.display())))?;
    let zetas = |f: fn(&crate::analysis::run_analysis::Roughness) -> f64| {
        analysis
            .map(|a| [&a.top, &a.bottom].iter().filter_map(|r| r.as_ref().map(f)).collect())
            .unwrap_or_default()
    };
    Ok(RunResult {
        seed,
        dir: dir.to_path_buf(),
        summary,
        zeta_awc: zetas(|r| r.awc.zeta),
        zeta_minmax: zetas(|r| r.minmax.zeta),
        dimension_by_distance: analysis.map(|a| a.dimension_by_distance.clone()).unwrap_or_default(),
        analysis_note: analysis.and_then(|a| a.profile_note.clone()),
    })
}

fn fmt(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "-".into()
    }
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
    if scale == Scale::Reduced {
        let (nx, ny, notch, d) = REDUCED;
        let _ = writeln!(
            md,
            "Reduced scale: {nx} x {ny} lattice, notch {notch}, N / {d} (see `src/reproduce.rs`). \
             T* is a total kinetic energy: `T* (paper lattice)` multiplies it by the paper lattice's atoms over these.\n"
        );
    }
    for c in cells {
        let _ = writeln!(
            md,
            "## {} (c = {}, N = {}, paper: T* = {})\n\n{} run(s), {} atoms.{}\n",
            c.scene,
            c.c,
            c.n,
            c.paper_t_star,
            c.runs.len(),
            c.atoms,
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
        if !c.cavity_dimension.is_empty() {
            let bins: Vec<String> = c
                .cavity_dimension
                .iter()
                .map(|(lo, d, n)| format!("{lo:.0}-{:.0}: {d:.2} ({n})", lo + 50.0))
                .collect();
            let _ = writeln!(
                md,
                "\nCavity dimension D against distance to the tip (spacings: D (cavities)), all stages of all seeds: {} (paper: 1.5 far, 1.35 closer, 1.0 just before coalescence).",
                bins.join(", ")
            );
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
             docs/protocol.md), stiffness {} against {}.",
            c.scene,
            differ.join(", "),
            fmt(c.t_star_paper_lattice.mean, 1),
            c.paper_t_star,
            fmt(c.stiffness.mean, 3),
            c.stiffness.paper.map_or("-".into(), |v| fmt(v, 2)),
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

/// The figures a report writes, with what each shows.
pub const FIGURES: [(&str, &str); 7] = [
    ("fig10_cavity_dimension.png", "cavity dimension D against distance to the crack tip, all stages of all seeds, with the paper's 1.5 and 1.35 (Fig. 10)"),
    ("fig3_damage-CELL.png", "damage maps of seed 1 where a quarter, a half and three quarters of its bonds had broken: intact bonds grey, broken red, porosity white (Figs. 3-4)"),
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

/// The rows of a run's `steps.csv`.
pub fn read_steps(dir: &Path) -> Result<Vec<crate::measure::Row>> {
    let p = dir.join("steps.csv");
    let mut r = csv::Reader::from_path(&p).map_err(|e| Error::io(&p, e.into()))?;
    r.deserialize()
        .collect::<std::result::Result<Vec<_>, _>>()
        .map_err(|e| Error::Analysis(format!("{}: {e}", p.display())))
}

/// Three damage maps of a run, stacked: at the strain steps where the broken
/// bonds first reach a quarter, a half and three quarters of their final
/// count (the crack growing); `None` without breaks or snapshots.
pub fn damage_panels(run: &Path, rows: &[crate::measure::Row]) -> Result<Option<crate::render::Image>> {
    let Some(last) = rows.last().filter(|r| r.broken_total > 0) else {
        return Ok(None);
    };
    let mut img: Option<crate::render::Image> = None;
    for q in [0.25, 0.5, 0.75] {
        let target = (q * last.broken_total as f64).ceil() as usize;
        let Some(r) = rows.iter().find(|r| r.broken_total >= target) else {
            continue;
        };
        let p = run
            .join("snapshots")
            .join(format!("strain-step-{:05}.state", r.strain_step));
        if !p.is_file() {
            return Ok(None);
        }
        let panel = crate::render::damage_map(&crate::output::state::read(&p)?, 1600);
        img = Some(match img {
            None => panel,
            Some(above) => above.stacked(&panel, 12),
        });
    }
    Ok(img)
}

/// Writes the figures of [`FIGURES`] into `out` from the first run of each cell.
pub fn write_figures(out: &Path, cells: &[CellReport]) -> Result<()> {
    use crate::plot::{write_png, Figure, Mark, Series};
    let mut stress = Vec::new();
    let mut broken = Vec::new();
    let mut peaks = Vec::new();
    for c in cells {
        let Some(run) = c.runs.first() else { continue };
        let rows = read_steps(&run.dir)?;
        let label = format!("{} (c = {}, N = {})", c.scene, c.c, c.n);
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
        if let (Some(e), Some(s)) = (c.eps_at_sigma_max.paper, c.sigma_max.paper) {
            peaks.push((e, s));
        }
        if let Some(img) = damage_panels(&run.dir, &rows)? {
            let p = out.join(format!("fig3_damage-{}.png", c.scene));
            img.write_png(&p)?;
        }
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
            points: vec![(0.0, d), (far, d)],
            mark: Mark::Points,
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
