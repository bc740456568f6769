//! The analysis of a finished run, without I/O: the two crack profiles and
//! their roughness (AWC db4 and db12, min-max, the contour's average-mass
//! dimension), and the cavities of every saved stage with their dimension
//! against the distance to the crack tip. [`report`](super::report) reads a
//! run directory into it and writes the results.

use super::{awc, cavity, crossover, mass, minmax, profile, wavelet::Daubechies};
use crate::error::Result;
use crate::output::state::Snapshot;
use serde::Serialize;
use std::path::PathBuf;

/// Roughness of one fracture surface.
#[derive(Clone, Debug, Serialize)]
pub struct Roughness {
    /// AWC estimate (db4, |d|).
    pub awc: awc::AwcResult,
    /// AWC with db12.
    pub awc_db12: awc::AwcResult,
    /// Min-max estimate.
    pub minmax: minmax::MinMaxResult,
    /// Average-mass dimension of the full contour.
    pub contour_dimension: Option<f64>,
    /// The crossover of the profile (absent when it is too short for one).
    pub crossover: Option<crossover::Crossover>,
    /// Where the AWC and min-max power laws start.
    pub lower_cutoffs: LowerCutoffs,
}

/// The lower cut-offs of the profile's AWC (db4) and min-max power laws and
/// of fractional Brownian motion of its length and h = 0.6, all in the
/// profile's x units ([`fracnet_analysis::lower_cutoff`]).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LowerCutoffs {
    /// AWC's on the profile.
    pub awc: f64,
    /// Min-max's on the profile.
    pub minmax: f64,
    /// AWC's on fBm: the geometric mean over [`FBM_SEEDS`] profiles.
    pub fbm_awc: f64,
    /// Min-max's on fBm, the same.
    pub fbm_minmax: f64,
}

/// Profiles of fractional Brownian motion the cut-offs are read against.
pub const FBM_SEEDS: u64 = 20;

impl LowerCutoffs {
    fn of(z: &[f64], dx: f64, awc: &awc::AwcResult, minmax: &minmax::MinMaxResult) -> LowerCutoffs {
        use fracnet_analysis::lower_cutoff::{fbm_cutoffs, lower_cutoff, TOLERANCE};
        let fbm = fbm_cutoffs(z.len(), 0.6, FBM_SEEDS);
        let geo = |k: usize| {
            let n = fbm.len().max(1) as f64;
            dx * 2f64.powf(fbm.iter().map(|c| c[k].log2()).sum::<f64>() / n)
        };
        LowerCutoffs {
            awc: lower_cutoff(&awc.fit, TOLERANCE),
            minmax: lower_cutoff(&minmax.fit, TOLERANCE),
            fbm_awc: if fbm.is_empty() { f64::NAN } else { geo(0) },
            fbm_minmax: if fbm.is_empty() { f64::NAN } else { geo(1) },
        }
    }
}

/// Cavity statistics of one stage.
#[derive(Clone, Debug, Serialize)]
pub struct Stage {
    /// Stage number (snapshots in order, then the final state).
    pub stage: usize,
    /// State file.
    pub file: PathBuf,
    /// Strain.
    pub strain: f64,
    /// Crack tip (rightmost point of the main crack).
    pub tip: [f64; 2],
    /// The cavities.
    pub cavities: Vec<cavity::Cavity>,
}

/// `analysis/roughness.json` and friends.
#[derive(Clone, Debug, Serialize)]
pub struct RunAnalysis {
    /// Upper surface.
    pub top: Option<Roughness>,
    /// Lower surface.
    pub bottom: Option<Roughness>,
    /// Mean of the two AWC exponents.
    pub zeta_awc: Option<f64>,
    /// Mean of the two min-max exponents.
    pub zeta_minmax: Option<f64>,
    /// Why there are no profiles, if there are none.
    pub profile_note: Option<String>,
    /// Columns of the notch left out of the roughness fits.
    pub notch_columns: usize,
    /// Cavities per stage.
    pub stages: Vec<Stage>,
    /// Mergers of cavities.
    pub merges: Vec<cavity::Merge>,
    /// Mean cavity dimension by distance to the tip: (lower bound of the bin, mean D, count).
    pub dimension_by_distance: Vec<(f64, f64, usize)>,
}

fn roughness(z: &[f64], dx: f64, contour: &[[f64; 2]]) -> Result<Roughness> {
    let awc = awc::estimate(z, dx, &awc::Awc::default())?;
    let minmax = minmax::estimate(z, dx, None, None)?;
    Ok(Roughness {
        lower_cutoffs: LowerCutoffs::of(z, dx, &awc, &minmax),
        awc,
        awc_db12: awc::estimate(
            z,
            dx,
            &awc::Awc {
                wavelet: Daubechies::Db12,
                ..awc::Awc::default()
            },
        )?,
        minmax,
        contour_dimension: mass::estimate(contour, None, None).ok().map(|m| m.dimension),
        crossover: crossover::estimate(z, dx).ok(),
    })
}

/// Width of the bins of distance to the crack tip (lattice spacings) over
/// which cavity dimensions are averaged.
pub const DISTANCE_BIN: f64 = 50.0;

/// What [`analyze`] finds: the numbers, and the surfaces they came from
/// (absent when the profiles could not be found).
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The numbers (`analysis.json`).
    pub result: RunAnalysis,
    /// The two fracture surfaces.
    pub surfaces: Option<profile::Surfaces>,
}

/// Analyses a run from its final state `fin` (file `final_file`) and its
/// snapshots in order (read one at a time: a long run has many);
/// cavities smaller than `min_triangles` triangles are left out.
pub fn analyze(
    fin: &Snapshot,
    final_file: PathBuf,
    snapshots: impl Iterator<Item = Result<(PathBuf, Snapshot)>>,
    min_triangles: usize,
) -> Result<Analysis> {
    let (mut top, mut bottom, mut note) = (None, None, None);
    let mut notch_columns = 0;
    let surfaces = match profile::surfaces(&fin.net, &fin.state) {
        Ok(s) => {
            let dx = crate::units::COLUMN_SPACING;
            // The notch's straight edges are not crack: leave its columns out.
            let skip = fin
                .net
                .lattice
                .map_or(0, |lat| crate::lattice::notch::columns(&fin.net, &lat))
                .min(s.x.len() / 2);
            notch_columns = skip;
            match (
                roughness(&s.top[skip..], dx, &s.top_contour),
                roughness(&s.bottom[skip..], dx, &s.bottom_contour),
            ) {
                (Ok(t), Ok(b)) => (top, bottom) = (Some(t), Some(b)),
                (Err(e), _) | (_, Err(e)) => note = Some(format!(
                    "the crack profiles are written (profiles.csv, profiles.png), but {e}; a lattice of 512 columns or more has room for the fits (e.g. the paper scenes)"
                )),
            }
            Some(s)
        }
        Err(e) => {
            note = Some(e.to_string());
            None
        }
    };
    // Cavities over the snapshots, then the final state.
    let mut tracker = cavity::Tracker::default();
    let mut stages = Vec::new();
    let mut add = |k: usize, file: PathBuf, snap: &Snapshot| -> Result<()> {
        let (mut cavities, tip) = cavity::find(&snap.net, &snap.state, min_triangles)?;
        tracker.assign(k, &mut cavities);
        stages.push(Stage {
            stage: k,
            file,
            strain: snap.strain,
            tip,
            cavities,
        });
        Ok(())
    };
    let mut k = 0;
    for s in snapshots {
        let (file, snap) = s?;
        add(k, file, &snap)?;
        k += 1;
    }
    add(k, final_file, fin)?;
    // D against distance to the tip, in bins, over all stages.
    let mut bins: std::collections::BTreeMap<i64, (f64, usize)> = Default::default();
    for s in &stages {
        for c in s.cavities.iter().filter(|c| !c.is_crack) {
            if let Some(d) = c.dimension {
                let e = bins
                    .entry((c.distance_to_tip / DISTANCE_BIN).floor() as i64)
                    .or_default();
                e.0 += d;
                e.1 += 1;
            }
        }
    }
    let dimension_by_distance = bins
        .into_iter()
        .map(|(b, (s, n))| (b as f64 * DISTANCE_BIN, s / n as f64, n))
        .collect();
    let mean = |a: &Option<Roughness>, b: &Option<Roughness>, f: fn(&Roughness) -> f64| match (a, b) {
        (Some(x), Some(y)) => Some(0.5 * (f(x) + f(y))),
        _ => None,
    };
    let result = RunAnalysis {
        zeta_awc: mean(&top, &bottom, |r| r.awc.zeta),
        zeta_minmax: mean(&top, &bottom, |r| r.minmax.zeta),
        top,
        bottom,
        profile_note: note,
        notch_columns,
        stages,
        merges: tracker.merges.clone(),
        dimension_by_distance,
    };
    Ok(Analysis { result, surfaces })
}
