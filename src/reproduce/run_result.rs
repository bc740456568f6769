//! One finished run as the report reads it: its `summary.json`, `steps.csv`
//! and `breaks.csv`, and its analysis (roughness, cavities, profiles).

use super::*;
use crate::analysis::break_sites::{median_tip_distance, read_pairs, BreakSites};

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
    /// Crossover lengths of the two surfaces (spacings; NaN where the
    /// surface is self-affine over every width measured).
    pub crossover: Vec<f64>,
    /// The lower cut-offs of the two surfaces' AWC and min-max laws, with
    /// fBm's of their length (spacings).
    pub lower_cutoffs: Vec<crate::analysis::run_analysis::LowerCutoffs>,
    /// Mean cavity dimension by distance to the tip: (bin start, D, count).
    pub dimension_by_distance: Vec<(f64, f64, usize)>,
    /// Why the analysis gave no roughness, if it gave none.
    pub analysis_note: Option<String>,
    /// The cavity followed longest across the saved stages, at three of them (Fig. 9).
    pub tracked_cavity: Vec<CavityStage>,
    /// Where its bonds broke (`breaks.csv`): along the clamps or in the sample.
    pub break_sites: BreakSites,
    /// The median distance of the first tenth of its broken bonds to the
    /// notch tip (spacings): where the damage started.
    pub first_tip_distance: f64,
    /// The fewest bonds of the network it was loaded with whose loss parts
    /// the clamps: a floor under the bonds its crack broke.
    pub min_cut: f64,
    /// The stiffness fitted from the end of the paper's soft stage on
    /// (`SOFT_STAGE_END` of the paper's strain, in fracnet's units by the
    /// run's `strain.convention`) instead of `measure.fit_start`.
    pub stiffness_past_soft_stage: f64,
    /// Its loading history (`steps.csv`, `breaks.csv`).
    pub history: super::loading_history::History,
    /// Cavities (not the crack) of at least `CAVITY_MIN_TRIANGLES`
    /// triangles in the saved state nearest the peak (NaN without one).
    pub cavities_at_peak: f64,
    /// The upper and lower sides of the tracked cavity at its last stage
    /// (Fig. 10's stage 3): AWC exponent and average-mass dimension of each.
    pub cavity_sides: Vec<fracnet_analysis::cavity_sides::SideMeasure>,
    /// The crack profiles' amplitude: the standard deviation of each
    /// surface's heights past the notch columns (`analysis/profiles.csv`),
    /// the mean of the two surfaces (spacings; NaN without profiles).
    pub profile_amplitude: f64,
}

/// The smallest cavity counted at the peak, in triangles of missing or
/// broken bonds: above the single pores the porosity leaves (a bond-diluted
/// lattice at c = 0.3 has many holes of one to a few triangles), a cavity
/// the loading opened.
pub const CAVITY_MIN_TRIANGLES: usize = 10;

/// Where the paper's soft first stage ends, in its own strain: its
/// stiffness is "after eps = 0.005" (CLAIMS.md, 4).
pub const SOFT_STAGE_END: f64 = 0.005;

/// One cavity at one stage, for the paper's Figs. 9-10.
#[derive(Clone, Debug, Serialize)]
pub struct CavityStage {
    /// Its id (the same at every stage).
    pub id: usize,
    /// The stage.
    pub stage: usize,
    /// Strain of the stage.
    pub strain: f64,
    /// Triangles.
    pub size: usize,
    /// Distance from its centroid to the crack tip (spacings).
    pub distance_to_tip: f64,
    /// Average-mass dimension of its contour.
    pub dimension: Option<f64>,
    /// The contour (current positions).
    #[serde(skip)]
    pub contour: Vec<[f64; 2]>,
}

/// The cavity (not the crack) seen at the most stages, the largest at its
/// last one among equals, at its first, middle and last stage (fewer when
/// it is seen at fewer); empty when no cavity is seen twice.
pub fn tracked_cavity(a: &crate::analysis::run_analysis::RunAnalysis) -> Vec<CavityStage> {
    use crate::analysis::cavity::Cavity;
    // Per cavity id, its appearances (stage, cavity) in stage order. The
    // final state repeats the last snapshot when the run ended on a strain
    // step: one appearance per strain.
    let mut seen: std::collections::BTreeMap<usize, Vec<(&crate::analysis::run_analysis::Stage, &Cavity)>> =
        Default::default();
    for s in &a.stages {
        for c in s.cavities.iter().filter(|c| !c.is_crack && c.dimension.is_some()) {
            let v = seen.entry(c.id).or_default();
            if v.last().is_none_or(|(last, _)| last.strain != s.strain) {
                v.push((s, c));
            }
        }
    }
    let Some(best) = seen
        .into_values()
        .filter(|v| v.len() >= 2)
        .max_by_key(|v| (v.len(), v.last().map_or(0, |(_, c)| c.size)))
    else {
        return Vec::new();
    };
    // First, middle and last, each once (the contours of these alone copied).
    let n = best.len();
    let mut keep = vec![0, n / 2, n - 1];
    keep.dedup();
    keep.into_iter()
        .map(|k| {
            let (s, c) = best[k];
            CavityStage {
                id: c.id,
                stage: s.stage,
                strain: s.strain,
                size: c.size,
                distance_to_tip: c.distance_to_tip,
                dimension: c.dimension,
                contour: c.contour.clone(),
            }
        })
        .collect()
}

impl RunResult {
    pub(super) fn number(&self, key: &str) -> f64 {
        self.summary.get(key).and_then(|v| v.as_f64()).unwrap_or(f64::NAN)
    }
}

/// Reads a finished run directory of `cfg` (its `summary.json` and
/// `breaks.csv`; the roughness and cavities from `analysis` when given).
pub fn read_run(
    dir: &Path,
    seed: u64,
    cfg: &Config,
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
    let lat = cfg.lattice.triangular();
    let pairs = read_pairs(&dir.join("breaks.csv"), &lat)?;
    let sites = BreakSites::of(&lat, &pairs);
    // The network it was loaded with, built again from its configuration
    // (the analysis has read `final.state` already; this is cheaper).
    let loaded = crate::build::network(cfg)?;
    let min_cut =
        crate::min_cut::min_cut(&loaded, crate::min_cut::Bonds::Intact).map_or(f64::INFINITY, |c| c.bonds.len() as f64);
    let rows = crate::output::steps::read_rows(dir)?;
    let past_soft_stage = crate::failure::FitRange {
        start: SOFT_STAGE_END * cfg.strain.convention.paper_factor(),
        ..crate::build::fit_range(cfg)
    };
    let stiffness_past_soft_stage = crate::failure::outcome(
        &rows,
        past_soft_stage,
        cfg.strain.stop_stress_fraction,
        cfg.strain.steps(),
    )
    .map_or(f64::NAN, |o| o.stiffness);
    let history = super::loading_history::History::read(dir, &rows)?;
    let peak = summary
        .get("eps_at_sigma_max")
        .and_then(|v| v.as_f64())
        .unwrap_or(f64::NAN);
    let cavities_at_peak = analysis
        .and_then(|a| {
            a.stages
                .iter()
                .min_by(|x, y| (x.strain - peak).abs().total_cmp(&(y.strain - peak).abs()))
        })
        .map_or(f64::NAN, |s| {
            s.cavities
                .iter()
                .filter(|c| !c.is_crack && c.size >= CAVITY_MIN_TRIANGLES)
                .count() as f64
        });
    let tracked = analysis.map(tracked_cavity).unwrap_or_default();
    let profile_amplitude = analysis
        .map(|a| profile_amplitude(&dir.join("analysis").join("profiles.csv"), a.notch_columns))
        .transpose()?
        .unwrap_or(f64::NAN);
    Ok(RunResult {
        seed,
        dir: dir.to_path_buf(),
        summary,
        zeta_awc: zetas(|r| r.awc.zeta),
        zeta_minmax: zetas(|r| r.minmax.zeta),
        lower_cutoffs: analysis
            .map(|a| {
                [&a.top, &a.bottom]
                    .iter()
                    .filter_map(|r| r.as_ref().map(|r| r.lower_cutoffs))
                    .collect()
            })
            .unwrap_or_default(),
        crossover: zetas(|r| r.crossover.as_ref().and_then(|c| c.length).unwrap_or(f64::NAN)),
        dimension_by_distance: analysis.map(|a| a.dimension_by_distance.clone()).unwrap_or_default(),
        analysis_note: analysis.and_then(|a| a.profile_note.clone()),
        cavity_sides: tracked.last().map(|t| cavity_sides(&t.contour)).unwrap_or_default(),
        tracked_cavity: tracked,
        break_sites: sites,
        first_tip_distance: median_tip_distance(&lat, &pairs, sites.first, cfg.lattice.notch),
        min_cut,
        stiffness_past_soft_stage,
        history,
        cavities_at_peak,
        profile_amplitude,
    })
}

/// The two sides of a cavity's contour (current positions), in the
/// lattice's columns.
fn cavity_sides(contour: &[[f64; 2]]) -> Vec<fracnet_analysis::cavity_sides::SideMeasure> {
    use fracnet_analysis::cavity_sides::{sides, SideMeasure};
    let dx = crate::units::COLUMN_SPACING;
    sides(contour, dx).map_or_else(Vec::new, |s| s.iter().map(|side| SideMeasure::of(side, dx)).collect())
}

/// The mean over the two surfaces of `profiles.csv` (`column,x,top,bottom`)
/// of the standard deviation of their heights, the first `notch` columns
/// left out (the notch's own faces); NaN for a file with fewer than two
/// columns past the notch, or none at all (a run without profiles).
fn profile_amplitude(path: &Path, notch: usize) -> Result<f64> {
    if !path.is_file() {
        return Ok(f64::NAN);
    }
    #[derive(serde::Deserialize)]
    struct Column {
        top: f64,
        bottom: f64,
    }
    let bad = |e: csv::Error| Error::Analysis(format!("{}: {e}", path.display()));
    let mut r = csv::Reader::from_path(path).map_err(bad)?;
    let cols = r
        .deserialize::<Column>()
        .skip(notch)
        .map(|c| c.map_err(bad))
        .collect::<Result<Vec<Column>>>()?;
    let std = |f: fn(&Column) -> f64| crate::statistics::Summary::of(cols.iter().map(f)).std;
    Ok(0.5 * (std(|c| c.top) + std(|c| c.bottom)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::cavity::Cavity;
    use crate::analysis::run_analysis::{RunAnalysis, Stage};

    #[test]
    fn the_profile_amplitude_is_the_heights_spread_past_the_notch() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("profiles.csv");
        // Two notch columns far off, then top 1, 3 (std sqrt 2) and bottom 0, 0 (std 0).
        std::fs::write(&p, "column,x,top,bottom\n0,0,50,-50\n1,1,50,-50\n2,2,1,0\n3,3,3,0\n").unwrap();
        let a = profile_amplitude(&p, 2).unwrap();
        assert!((a - 0.5 * 2f64.sqrt()).abs() < 1e-15, "{a}");
        assert!(profile_amplitude(&dir.path().join("none.csv"), 2).unwrap().is_nan());
    }

    fn cavity(id: usize, size: usize, is_crack: bool) -> Cavity {
        Cavity {
            id,
            size,
            centroid: [0.0, 0.0],
            is_crack,
            distance_to_tip: 10.0,
            dimension: Some(1.2),
            contour: vec![[0.0, 0.0]; size],
            triangles: Vec::new(),
        }
    }

    fn stage(k: usize, strain: f64, cavities: Vec<Cavity>) -> Stage {
        Stage {
            stage: k,
            file: PathBuf::new(),
            strain,
            tip: [0.0, 0.0],
            cavities,
        }
    }

    #[test]
    fn the_cavity_seen_longest_is_followed_at_its_first_middle_and_last_strain() {
        // Cavity 1 at stages 0-4, cavity 2 at 1-2, the crack (id 0) everywhere;
        // stage 5, the final state, repeats stage 4's strain.
        let mut stages: Vec<Stage> = (0..5)
            .map(|k| {
                let mut c = vec![cavity(0, 500, true), cavity(1, 10 + k, false)];
                if (1..=2).contains(&k) {
                    c.push(cavity(2, 90, false));
                }
                stage(k, 0.001 * k as f64, c)
            })
            .collect();
        stages.push(stage(5, 0.004, vec![cavity(0, 500, true), cavity(1, 14, false)]));
        let a = RunAnalysis {
            top: None,
            bottom: None,
            zeta_awc: None,
            zeta_minmax: None,
            profile_note: None,
            notch_columns: 0,
            stages,
            merges: Vec::new(),
            dimension_by_distance: Vec::new(),
        };
        let t = tracked_cavity(&a);
        assert_eq!(
            t.iter().map(|c| (c.id, c.stage)).collect::<Vec<_>>(),
            [(1, 0), (1, 2), (1, 4)]
        );
    }
}
