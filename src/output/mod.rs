//! Run directories and the files in them.
//!
//! A run directory holds:
//!
//! | file | content |
//! |------|---------|
//! | `config.toml` | the resolved configuration (rerun it with `fracnet run --config`) |
//! | `steps.csv` | one row per strain step, see [`steps`] for the columns |
//! | `breaks.csv` | every broken bond: `bond,atom_i,atom_j,md_step,strain` |
//! | `summary.json` | the outcome, see [`Summary`] |
//! | `final.state` | positions, velocities and bond states at the end, see [`state`] |
//! | `snapshots/` | optional states during the run, `strain-step-NNNNN.state` |
//!
//! Rows are written and flushed as they come, so an interrupted run keeps
//! what it measured.

pub mod checkpoint;
mod recorder;
pub mod state;
pub mod status;
pub mod steps;

pub use recorder::Recorder;

use crate::config::Config;
use crate::error::{Error, Result};
use crate::failure::Outcome;
use crate::measure::Row;
use crate::simulation::{BreakEvent, Simulation};
use serde::Serialize;
use std::fs::File;
use std::path::{Path, PathBuf};

/// `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// fracnet version.
    pub version: String,
    /// Scene name.
    pub scene: String,
    /// Seed.
    pub seed: u64,
    /// Kernel that ran the dynamics.
    pub kernel: String,
    /// Its vector instructions: "avx512", "avx2" or "portable" (the last bits of
    /// every number depend on it; see `integrate::simd`).
    #[serde(default)]
    pub simd: String,
    /// Strain mode ("boundary", "top" or "affine").
    pub strain_mode: crate::protocol::StrainMode,
    /// Whether the clamps were ramped over each interval instead of jumping.
    pub strain_ramp: bool,
    /// Damped columns on each side.
    pub damped_columns: usize,
    /// Damped rows next to each clamp.
    pub damped_rows: usize,
    /// Their damping gamma.
    pub gamma: f64,
    /// Energy minimisations of the quasi-static solver that ended before
    /// their force tolerance (a floppy network); 0 with MD.
    pub unconverged_minimisations: usize,
    /// Breaking rule ("all" or "lammps").
    pub breaking: crate::breaking::BreakRule,
    /// Stress convention of sigma_max and stiffness.
    pub stress_convention: &'static str,
    /// Atoms present.
    pub atoms: usize,
    /// Bonds before loading.
    pub bonds: usize,
    /// Bonds removed by the porosity.
    pub porous_bonds: usize,
    /// MD steps run.
    pub md_steps: u64,
    /// Strain steps run.
    pub strain_steps: usize,
    /// Wall-clock seconds of the run.
    pub wall_seconds: f64,
    /// The measured outcome.
    #[serde(flatten)]
    pub outcome: Outcome,
}

impl Summary {
    /// The summary of a finished (or stopped) simulation of `cfg`; `None` before the first strain step.
    pub fn of(sim: &Simulation, cfg: &Config, wall_seconds: f64) -> Option<Summary> {
        let mut outcome = sim.outcome(crate::build::fit_range(cfg))?;
        // A strain is a whole number of steps: written as those steps give it
        // (0.036, not 0.036000000000000004).
        let de = cfg.strain.increment;
        outcome.eps_at_sigma_max = on_steps(outcome.eps_at_sigma_max, de);
        outcome.eps_max = on_steps(outcome.eps_max, de);
        Some(Summary {
            version: crate::VERSION.to_string(),
            scene: cfg.name.clone(),
            seed: cfg.seed,
            kernel: sim.kernel_name().to_string(),
            simd: sim.kernel_simd().name().to_string(),
            strain_mode: cfg.strain.mode,
            strain_ramp: cfg.strain.ramp,
            damped_columns: cfg.lattice.damped_columns,
            damped_rows: cfg.lattice.damped_rows,
            gamma: cfg.dynamics.gamma,
            unconverged_minimisations: sim.unconverged(),
            breaking: cfg.dynamics.breaking,
            stress_convention: "sum of top and bottom reactions per unit length",
            atoms: sim.net().present_atoms(),
            bonds: sim.net().loaded_bonds(),
            porous_bonds: sim.net().count(crate::lattice::BondState::Porous),
            md_steps: sim.state().step,
            strain_steps: sim.rows().len(),
            wall_seconds,
            outcome,
        })
    }
}

/// `strain`, a whole number of steps of `de` reached by sums in f64,
/// rounded to the decimals of `de` plus those of the step count (which the
/// exact product has at most): the value those steps give, without the
/// sums' last-bit noise. A strain that is no multiple of `de` (a
/// quasi-static run stopped in a step) is left as it is.
pub fn on_steps(strain: f64, de: f64) -> f64 {
    let Some(decimals) = (0..=12).find(|&d| {
        let p = 10f64.powi(d);
        ((de * p).round() / p - de).abs() <= 1e-15 * de.abs()
    }) else {
        return strain;
    };
    let k = (strain / de).round();
    if !(de > 0.0) || !strain.is_finite() || (strain - k * de).abs() > 1e-9 * de {
        return strain;
    }
    let p = 10f64.powi(decimals);
    (k * (de * p).round()) / p
}

/// An open run directory.
pub struct RunDir {
    path: PathBuf,
    steps: csv::Writer<File>,
}

/// The first of `base`, `base-2`, `base-3`, ... that does not exist yet.
pub fn fresh_path(base: &Path) -> PathBuf {
    if !base.exists() {
        return base.to_path_buf();
    }
    (2..)
        .map(|k| PathBuf::from(format!("{}-{k}", base.display())))
        .find(|p| !p.exists())
        .expect("some suffix is free")
}

impl RunDir {
    /// Creates the directory (refusing a non-empty one unless `force`) and
    /// writes `config.toml`.
    pub fn create(path: &Path, force: bool, config_toml: &str) -> Result<RunDir> {
        if path.is_file() {
            return Err(Error::io(path, std::io::Error::other("is a file, not a directory")));
        }
        if path.is_dir() {
            let non_empty = std::fs::read_dir(path)
                .map_err(|e| Error::io(path, e))?
                .next()
                .is_some();
            if non_empty && !force {
                return Err(Error::OutputExists(path.to_path_buf()));
            }
            let snaps = path.join("snapshots");
            if snaps.is_dir() {
                std::fs::remove_dir_all(&snaps).map_err(|e| Error::io(&snaps, e))?;
            }
        }
        std::fs::create_dir_all(path).map_err(|e| Error::io(path, e))?;
        let cfg = path.join("config.toml");
        std::fs::write(&cfg, config_toml).map_err(|e| Error::io(&cfg, e))?;
        let steps_path = path.join("steps.csv");
        std::fs::write(&steps_path, steps::header()).map_err(|e| Error::io(&steps_path, e))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&steps_path)
            .map_err(|e| Error::io(&steps_path, e))?;
        Ok(RunDir {
            path: path.to_path_buf(),
            steps: steps::writer(file),
        })
    }

    /// Opens the directory of an interrupted run to go on writing it:
    /// `steps.csv` is written anew with `rows` (the rows of its checkpoint;
    /// a row written after the checkpoint is computed again), each with the
    /// wall clock its line had.
    pub fn reopen(path: &Path, rows: &[Row]) -> Result<RunDir> {
        let steps_path = path.join("steps.csv");
        let walls: std::collections::HashMap<usize, f64> = if steps_path.is_file() {
            steps::read_walls(path).unwrap_or_default().into_iter().collect()
        } else {
            Default::default()
        };
        let mut w = steps::writer(steps::header());
        for r in rows {
            let wall = walls.get(&r.strain_step).copied().unwrap_or(f64::NAN);
            steps::write_line(&mut w, r, wall).map_err(|e| Error::io(&steps_path, e.into()))?;
        }
        let bytes = w.into_inner().map_err(|e| Error::io(&steps_path, e.into_error()))?;
        state::write_atomic(&steps_path, &bytes)?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&steps_path)
            .map_err(|e| Error::io(&steps_path, e))?;
        Ok(RunDir {
            path: path.to_path_buf(),
            steps: steps::writer(file),
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Appends a row to `steps.csv`, written `wall_seconds` into the run, and flushes it.
    pub fn write_row(&mut self, row: &Row, wall_seconds: f64) -> Result<()> {
        let p = self.path.join("steps.csv");
        steps::write_line(&mut self.steps, row, wall_seconds).map_err(|e| Error::io(&p, e.into()))?;
        self.steps.flush().map_err(|e| Error::io(&p, e))
    }

    /// Writes a snapshot of the simulation's state.
    pub fn write_snapshot(&self, sim: &Simulation) -> Result<PathBuf> {
        let dir = self.path.join("snapshots");
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let p = dir.join(format!("strain-step-{:05}.state", sim.rows().len()));
        state::write(&p, sim.net(), sim.state(), sim.strain())?;
        Ok(p)
    }

    /// Writes `breaks.csv`, `summary.json`, `final.state` and (with the
    /// `plots` feature) `stress_strain.png`, titled `scene`.
    pub fn finish(&self, sim: &Simulation, scene: &str, summary: Option<&Summary>) -> Result<()> {
        #[cfg(not(feature = "plots"))]
        let _ = scene;
        write_breaks(&self.path.join("breaks.csv"), sim, sim.breaks())?;
        #[cfg(feature = "plots")]
        crate::plot::write_png(
            &stress_strain_figure(scene, sim.rows()),
            &self.path.join("stress_strain.png"),
            900,
            600,
        )?;
        if let Some(s) = summary {
            let p = self.path.join("summary.json");
            let text = serde_json::to_string_pretty(s).expect("a summary always serialises");
            state::write_atomic(&p, (text + "\n").as_bytes())?;
        }
        state::write(&self.path.join("final.state"), sim.net(), sim.state(), sim.strain())
    }
}

/// The stress-strain curve of a run: the window-averaged stress (the one
/// sigma_max reads) and the stress at the end of each interval.
pub fn stress_strain_figure(name: &str, rows: &[Row]) -> crate::plot::Figure {
    use crate::plot::{Figure, Mark, Series};
    let curve = |f: fn(&Row) -> f64| rows.iter().map(|r| (r.strain, f(r))).collect();
    Figure {
        title: format!("{name}: stress against strain"),
        x_label: "strain".into(),
        y_label: "stress (top + bottom reaction / length, alpha units)".into(),
        log_axes: false,
        series: vec![
            Series {
                label: "window average (stress_sum_mean)".into(),
                points: curve(|r| r.stress_sum_mean),
                mark: Mark::Line,
            },
            Series {
                label: "end of each interval (stress_sum)".into(),
                points: curve(|r| r.stress_sum),
                mark: Mark::Points,
            },
        ],
    }
}

fn write_breaks(path: &Path, sim: &Simulation, breaks: &[BreakEvent]) -> Result<()> {
    /// One row of `breaks.csv`.
    #[derive(Serialize)]
    struct BreakRow {
        bond: u32,
        atom_i: u32,
        atom_j: u32,
        md_step: u64,
        strain: f64,
    }
    let bad = |e: csv::Error| Error::io(path, e.into());
    let mut w = csv::Writer::from_path(path).map_err(bad)?;
    for e in breaks {
        let b = e.bond as usize;
        w.serialize(BreakRow {
            bond: e.bond,
            atom_i: sim.net().bond_i[b],
            atom_j: sim.net().bond_j[b],
            md_step: e.md_step,
            strain: e.strain,
        })
        .map_err(bad)?;
    }
    if breaks.is_empty() {
        w.write_record(["bond", "atom_i", "atom_j", "md_step", "strain"])
            .map_err(bad)?;
    }
    w.flush().map_err(|e| Error::io(path, e))
}

/// The `final.state` of run directory `run`, or the one sentence that says
/// why there is none, the same for every command that reads it (`analyze`,
/// `render`, `cut --state`): the directory is missing, is no run directory,
/// or holds an interrupted run (its `checkpoint.state`), which
/// `fracnet run --resume RUN` finishes.
pub fn final_state(run: &Path) -> Result<PathBuf> {
    let file = run.join("final.state");
    if file.is_file() {
        return Ok(file);
    }
    let r = run.display();
    let why = if !run.exists() {
        format!("{r} does not exist (a run directory of `fracnet run` was expected)")
    } else if !run.is_dir() {
        format!("{r} is not a run directory (a directory written by `fracnet run` was expected)")
    } else if checkpoint::path(run).is_file() {
        format!(
            "{r} has no final.state: its run was interrupted (it holds a checkpoint.state); finish it with `fracnet run --resume {r}`"
        )
    } else {
        format!("{r} has no final.state: it is not a finished fracnet run")
    };
    Err(Error::Analysis(why))
}

#[cfg(test)]
mod strain_digit_tests {
    use super::on_steps;

    #[test]
    fn strains_of_whole_steps_have_the_steps_digits() {
        // 24 x 0.0015 in f64 is 0.036000000000000004.
        assert_eq!(on_steps(24.0 * 0.0015, 0.0015), 0.036);
        assert_eq!(on_steps((0..24).map(|_| 0.0015).sum(), 0.0015), 0.036);
        assert_eq!(on_steps(83.0 * 0.000725, 0.000725), 0.060175);
        assert_eq!(on_steps(0.0, 0.000725), 0.0);
        // Not a whole number of steps: left alone.
        assert_eq!(on_steps(0.0123456, 0.0015), 0.0123456);
    }
}
