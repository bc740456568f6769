//! The statistics over seeds of each cell's finished runs (`run_result.rs`
//! reads a run).

use super::run_result::RunResult;
use super::*;
use crate::analysis::break_sites::BreakSites;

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
        let crate::statistics::Summary { n, mean, stderr, .. } = crate::statistics::Summary::of(values.iter().copied());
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

/// One cell of the report.
#[derive(Clone, Debug, Serialize)]
pub struct CellReport {
    /// Its scene.
    pub scene: &'static str,
    /// The reading of the paper's strain and stress its paper columns are
    /// converted by (`strain.convention` of its runs).
    pub convention: &'static str,
    /// Porosity.
    pub c: f64,
    /// MD steps per strain step of these runs.
    pub n: u64,
    /// A row of the static limit (the quasi-static solver, no paper values).
    pub quasi_static: bool,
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
    /// The stiffness past the paper's soft stage ([`RunResult::stiffness_past_soft_stage`]).
    pub stiffness_past_soft_stage: Stat,
    /// Strain of the first broken bond (Fig. 5's onset).
    pub first_break_strain: Stat,
    /// Strains by which a tenth and nine tenths of the bonds had broken (Fig. 5's spread).
    pub break_window_start: Stat,
    /// See `break_window_start`.
    pub break_window_end: Stat,
    /// T* (this lattice) before the first break.
    pub t_star_before_first_break: Stat,
    /// Relative fluctuation of the window-mean kinetic energy over the test.
    pub kinetic_energy_fluctuation: Stat,
    /// The largest fall of the stress in one strain step after the peak, over sigma_max (Fig. 2's shape).
    pub largest_drop_after_peak: Stat,
    /// Cavities of 10 triangles or more in the saved state nearest the peak (Figs. 3-4).
    pub cavities_at_peak: Stat,
    /// The crack profiles' amplitude ([`RunResult::profile_amplitude`], Fig. 6).
    pub profile_amplitude: Stat,
    /// Its intercept.
    pub stress_offset: Stat,
    /// Bonds broken at the end.
    pub broken_bonds: Stat,
    /// Share of them joining an atom of a clamp row or of the row next to it.
    pub clamp_share: Stat,
    /// The same share of the first tenth to break.
    pub first_clamp_share: Stat,
    /// The first tenth's median distance to the notch tip, over seeds.
    pub first_tip_distance: Stat,
    /// The loaded network's minimum cut between the clamps, over seeds.
    pub min_cut: Stat,
    /// AWC exponent over seeds and both surfaces.
    pub zeta_awc: Stat,
    /// Min-max exponent over seeds and both surfaces.
    pub zeta_minmax: Stat,
    /// Crossover length over the surfaces that have one (spacings).
    pub crossover: Stat,
    /// Surfaces analysed for a crossover, and how many of them are self-affine
    /// over every width measured (no crossover under a quarter of the profile).
    pub crossover_surfaces: (usize, usize),
    /// Cavity dimension D (average mass) against distance to the crack tip,
    /// pooled over the runs' stages: (bin start in spacings, mean D, cavities).
    pub cavity_dimension: Vec<(f64, f64, usize)>,
    /// Wall-clock seconds of its runs, summed.
    pub wall_seconds: f64,
    /// The runs.
    pub runs: Vec<RunResult>,
    /// Runs not finished yet (checkpointed): where they stand. Not in the statistics.
    pub unfinished: Vec<Unfinished>,
}

/// Where a run that has not finished stands, from its `steps.csv`.
#[derive(Clone, Debug, Serialize)]
pub struct Unfinished {
    /// Its seed.
    pub seed: u64,
    /// Its run directory.
    pub dir: PathBuf,
    /// Strain steps done.
    pub strain_steps: u64,
    /// MD steps done.
    pub md_steps: u64,
    /// Strain reached.
    pub strain: f64,
    /// Bonds broken so far.
    pub broken_bonds: usize,
    /// T* (this lattice) over each strain step's window, in order.
    pub t_star: Vec<f64>,
    /// Wall-clock seconds so far.
    pub wall_seconds: f64,
    /// Strain steps to `max_strain` (the most it runs, if no stop rule fires first).
    pub max_strain_steps: u64,
    /// The highest window-mean stress so far, `[strain, stress_sum_mean]`
    /// (what sigma_max would be were the run to end now); `None` before a
    /// positive one.
    pub peak_so_far: Option<[f64; 2]>,
    /// The window-mean stress of its last strain step.
    pub stress_now: f64,
}

impl Unfinished {
    /// Seconds the strain steps left would take at the pace so far, if none stops it first.
    pub fn seconds_left_at_most(&self) -> f64 {
        let left = self.max_strain_steps.saturating_sub(self.strain_steps);
        self.wall_seconds / self.strain_steps.max(1) as f64 * left as f64
    }
}

/// Where the unfinished run of `cfg` in `dir` stands; `None` before its first strain step.
pub fn read_unfinished(dir: &Path, seed: u64, cfg: &Config) -> Result<Option<Unfinished>> {
    if !dir.join("steps.csv").is_file() {
        return Ok(None);
    }
    let rows = crate::output::steps::read_rows(dir)?;
    let wall = crate::output::steps::read_walls(dir)?.last().map_or(f64::NAN, |w| w.1);
    Ok(rows.last().map(|last| Unfinished {
        seed,
        dir: dir.to_path_buf(),
        strain_steps: last.strain_step as u64,
        md_steps: last.md_step,
        strain: last.strain,
        broken_bonds: last.broken_total,
        t_star: rows.iter().map(|r| r.t_star_mean).collect(),
        wall_seconds: wall,
        max_strain_steps: cfg.strain.steps() as u64,
        peak_so_far: rows
            .iter()
            .filter(|r| r.stress_sum_mean > 0.0)
            .fold(None::<&crate::measure::Row>, |best, r| match best {
                Some(b) if b.stress_sum_mean >= r.stress_sum_mean => Some(b),
                _ => Some(r),
            })
            .map(|r| [r.strain, r.stress_sum_mean]),
        stress_now: last.stress_sum_mean,
    }))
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
        let crossover = flat(|r| &r.crossover);
        let sites = |f: fn(&BreakSites) -> f64| runs.iter().map(|r| f(&r.break_sites)).collect::<Vec<f64>>();
        let hist =
            |f: fn(&super::loading_history::History) -> f64| runs.iter().map(|r| f(&r.history)).collect::<Vec<f64>>();
        CellReport {
            scene: cell.scene,
            convention: crate::protocol::Convention::Separation.name(),
            c: cell.c,
            n,
            quasi_static: cell.is_quasi_static(),
            atoms: atoms as usize,
            paper_t_star: cell.t_star,
            t_star: Stat::of(&t, None),
            t_star_paper_lattice: Stat::of(
                &t.iter().map(|x| x * scale).collect::<Vec<_>>(),
                if cell.is_quasi_static() {
                    None
                } else {
                    paper(cell.t_star)
                },
            ),
            eps_at_sigma_max: Stat::of(&col("eps_at_sigma_max"), cell.eps_at_sigma_max),
            sigma_max: Stat::of(&col("sigma_max"), cell.sigma_max),
            eps_max: Stat::of(&col("eps_max"), cell.eps_max),
            // The paper's stiffness is that past its soft stage; the fit from
            // `measure.fit_start` is shown beside it with no paper value (the
            // porous network stiffens as it is pulled: the two differ).
            stiffness: Stat::of(&col("stiffness"), None),
            stiffness_past_soft_stage: Stat::of(
                &runs.iter().map(|r| r.stiffness_past_soft_stage).collect::<Vec<_>>(),
                cell.stiffness,
            ),
            first_break_strain: Stat::of(&hist(|h| h.first_break_strain), None),
            break_window_start: Stat::of(&hist(|h| h.break_window[0]), None),
            break_window_end: Stat::of(&hist(|h| h.break_window[1]), None),
            t_star_before_first_break: Stat::of(&hist(|h| h.t_star_before_first_break), None),
            kinetic_energy_fluctuation: Stat::of(&hist(|h| h.kinetic_energy_fluctuation), None),
            largest_drop_after_peak: Stat::of(&hist(|h| h.largest_drop_after_peak), None),
            cavities_at_peak: Stat::of(&runs.iter().map(|r| r.cavities_at_peak).collect::<Vec<_>>(), None),
            profile_amplitude: Stat::of(&runs.iter().map(|r| r.profile_amplitude).collect::<Vec<_>>(), None),
            stress_offset: Stat::of(&col("stiffness_intercept"), cell.stress_offset),
            broken_bonds: Stat::of(&col("broken_bonds"), cell.broken_bonds),
            clamp_share: Stat::of(&sites(BreakSites::clamp_share), None),
            first_clamp_share: Stat::of(&sites(BreakSites::first_clamp_share), None),
            first_tip_distance: Stat::of(&runs.iter().map(|r| r.first_tip_distance).collect::<Vec<_>>(), None),
            min_cut: Stat::of(&runs.iter().map(|r| r.min_cut).collect::<Vec<_>>(), None),
            zeta_awc: Stat::of(&flat(|r| &r.zeta_awc), cell.zeta_awc),
            zeta_minmax: Stat::of(&flat(|r| &r.zeta_minmax), cell.zeta_minmax),
            crossover: Stat::of(&crossover, cell.crossover),
            crossover_surfaces: (crossover.len(), crossover.iter().filter(|x| x.is_nan()).count()),
            wall_seconds: col("wall_seconds").iter().filter(|x| x.is_finite()).sum(),
            cavity_dimension: pooled_dimension(&runs),
            runs,
            unfinished: Vec::new(),
        }
    }

    /// MD steps of its runs, summed.
    pub fn md_steps(&self) -> f64 {
        self.runs
            .iter()
            .map(|r| r.number("md_steps"))
            .filter(|x| x.is_finite())
            .sum()
    }

    /// The rows of Table 1 for this cell: (name, statistic, format precision).
    pub fn rows(&self) -> [(&'static str, &Stat, usize); 24] {
        [
            ("T* (paper lattice)", &self.t_star_paper_lattice, 1),
            ("eps at sigma_max", &self.eps_at_sigma_max, 4),
            ("sigma_max", &self.sigma_max, 4),
            ("eps_max", &self.eps_max, 4),
            ("stiffness (fit from measure.fit_start)", &self.stiffness, 3),
            (
                "stiffness past the paper's soft stage (its eps 0.005 on)",
                &self.stiffness_past_soft_stage,
                3,
            ),
            ("stress offset", &self.stress_offset, 5),
            ("broken bonds", &self.broken_bonds, 0),
            ("of them at the clamps (share)", &self.clamp_share, 2),
            ("of the first tenth at the clamps", &self.first_clamp_share, 2),
            (
                "first tenth: median distance to the notch tip",
                &self.first_tip_distance,
                0,
            ),
            ("fewest bonds that part the clamps (minimum cut)", &self.min_cut, 0),
            ("zeta AWC", &self.zeta_awc, 2),
            ("zeta min-max", &self.zeta_minmax, 2),
            ("crossover length", &self.crossover, 0),
            ("T* (this lattice)", &self.t_star, 1),
            (
                "T* (this lattice) before the first break",
                &self.t_star_before_first_break,
                1,
            ),
            (
                "kinetic energy: std / mean over the test",
                &self.kinetic_energy_fluctuation,
                2,
            ),
            ("strain of the first break", &self.first_break_strain, 4),
            (
                "strain by which a tenth of the bonds broke",
                &self.break_window_start,
                4,
            ),
            ("strain by which nine tenths broke", &self.break_window_end, 4),
            (
                "largest stress fall in a strain step after the peak / sigma_max",
                &self.largest_drop_after_peak,
                2,
            ),
            (
                "cavities of 10 triangles or more at the peak",
                &self.cavities_at_peak,
                1,
            ),
            (
                "profile amplitude (std of the heights past the notch, spacings)",
                &self.profile_amplitude,
                2,
            ),
        ]
    }
}
