//! Scene configuration: versioned TOML with every parameter of a run.
//!
//! Every field has a default (the paper's values, `paper` scene), so a file
//! only names what it changes; unknown keys are rejected. A configuration is
//! checked by [`Config::validate`] before anything is built from it, and each
//! problem comes back as one sentence naming the key and the value.
//!
//! ```toml
//! version = 1
//! name = "my-scene"
//! seed = 7
//! [lattice]
//! nx = 256
//! ny = 101
//! porosity = 0.3
//! [strain]
//! steps_between = 20000
//! ```

mod overrides;
mod scenes;

pub use overrides::{apply_overrides, Source};
pub use scenes::{scene_names, SCENES};

use crate::breaking::BreakRule;
use crate::error::{Error, Result};
use crate::protocol::StrainMode;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The configuration format version this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// A complete run configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Format version of the file (must be 1; required in a file).
    pub version: u32,
    /// Name of the scene, copied into the outputs. Default "paper".
    pub name: String,
    /// Seed of every random draw (porosity, thermostat noise). Default 1.
    pub seed: u64,
    /// The network.
    pub lattice: LatticeConfig,
    /// Force law, integrator and breaking.
    pub dynamics: DynamicsConfig,
    /// The loading protocol.
    pub strain: StrainConfig,
    /// Optional Langevin thermostat.
    pub thermostat: ThermostatConfig,
    /// How the outcome is measured.
    pub measure: MeasureConfig,
    /// What is saved besides the per-step table.
    pub output: OutputConfig,
}

/// The network: a triangular lattice, or a LAMMPS data file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LatticeConfig {
    /// Number of columns along x (the crack direction). Default 1024.
    pub nx: usize,
    /// Atoms per column along y. Default 201.
    pub ny: usize,
    /// Fraction c of bonds removed at random, in [0, 1). Default 0.3.
    pub porosity: f64,
    /// Side of the triangular notch in atom spacings (0: no notch). Default 50.
    pub notch: usize,
    /// Number of damped border columns on each side. Default 1.
    pub damped_columns: usize,
    /// Number of damped rows next to each clamped row (not in the paper,
    /// whose damping is on the side borders only; see `docs/protocol.md`). Default 0.
    pub damped_rows: usize,
    /// Periodic along x (no border, no damping; for elastic checks). Default false.
    pub periodic_x: bool,
    /// A LAMMPS data file holding the network instead of the lattice (atom
    /// types: 1 mobile, 2 damped, 3 bottom clamp, 4 top clamp). Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
}

/// Largest `dynamics.time_tile`: a tile's work space (two columns of forces
/// per step) grows with it and leaves L2 beyond a few hundred steps.
pub const MAX_TIME_TILE: usize = 256;

/// Force law, integrator and breaking.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsConfig {
    /// Time step dt (time units). Default 0.01.
    pub dt: f64,
    /// Damping coefficient gamma of the border atoms (1/time). Default 1.0.
    pub gamma: f64,
    /// Spring constant alpha (energy/length^2). Default 1.0.
    pub alpha: f64,
    /// Breaking length d* (length). Default 1.1.
    pub break_length: f64,
    /// Breaking rule: "all" (paper) or "lammps" (mutual longest, one per atom per step). Default "all".
    pub breaking: BreakRule,
    /// Kernel: "auto", "lattice" (fused, triangular only) or "bond-list". Default "auto".
    pub kernel: KernelChoice,
    /// Threads of the lattice kernel (0: all cores); results do not depend on it. Default 0.
    pub threads: usize,
    /// Arithmetic of the lattice kernel: "f64", "mixed" (f64 state, force factor at f32 precision) or "f32" (state and arithmetic in f32). Default "f64".
    pub precision: crate::integrate::Precision,
    /// Vector instructions of the lattice kernel: "auto" (AVX-512 where the CPU has it, else portable; the environment variable FRACNET_SIMD overrides it), "portable" or "avx512". Default "auto".
    pub simd: crate::integrate::Simd,
    /// Steps the lattice kernel advances per sweep of memory (0: automatic, 64 with two threads or more and 1 with one; 1 to 256: that many); results do not depend on it. Default 0.
    pub time_tile: usize,
    /// "md" (leap-frog, N steps per strain step) or "quasi-static" (energy
    /// minimisation per strain step: the T* -> 0 limit; N is then unused). Default "md".
    pub solver: Solver,
}

/// How a strain step is resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Molecular dynamics.
    Md,
    /// Energy minimisation (FIRE) and breaking until no bond is over threshold.
    QuasiStatic,
}

/// Which integrator kernel runs the dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum KernelChoice {
    /// The fastest that handles the network.
    Auto,
    /// The fused triangular-lattice kernel.
    Lattice,
    /// The general bond-list kernel.
    BondList,
}

/// The loading protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StrainConfig {
    /// "boundary" (both clamp rows move apart by de H / 2, default), "top" (only the top clamps, by de H) or "affine" (every atom moves).
    pub mode: StrainMode,
    /// Strain increment de per strain step (dimensionless). Default 0.000725.
    pub increment: f64,
    /// MD steps N between two strain increases. Default 100000.
    pub steps_between: u64,
    /// Strain at which the test stops if the sample has not failed. Default 0.06.
    pub max_strain: f64,
    /// Fraction of each interval, at its end, over which the kinetic energy and the stresses are averaged (`*_mean` columns), in (0, 1]. Default 0.5.
    pub ke_window: f64,
    /// The sample has failed when, past the peak, `stress_sum` falls to this
    /// fraction of `sigma_max` or below (a floppy path may still join the
    /// clamps), in [0, 1); 0 leaves only the connectivity test. Default 0.05.
    pub stop_stress_fraction: f64,
    /// Move the clamps at constant speed over the whole interval instead of
    /// in one jump at its start (`boundary` and `top` modes, MD only). Default false.
    pub ramp: bool,
}

impl StrainConfig {
    /// Strain steps of a test that runs to `max_strain`: the least k with
    /// k de >= max_strain. The ratio is rounded down by 1e-9 of a step first,
    /// so that a `max_strain` written as a multiple of the increment (0.00725
    /// = 10 x 0.000725, which divides to 10.000000000000002) gives that
    /// multiple. The run loop, the stop rule, the progress bar and the LAMMPS
    /// deck all count by this.
    pub fn steps(&self) -> usize {
        (self.max_strain / self.increment - 1e-9).ceil().max(0.0) as usize
    }
}

/// Optional Langevin thermostat (LAMMPS `fix langevin`) on the mobile atoms.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThermostatConfig {
    /// Target T* = E/eps_c (dimensionless); absent: no thermostat. Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t_star: Option<f64>,
    /// Damping time of the thermostat (time units). Default 1.0.
    pub damp: f64,
}

/// How the outcome is measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeasureConfig {
    /// Lowest strain of the stiffness fit (after the soft start). Default 0.005.
    pub fit_start: f64,
    /// Highest strain of the stiffness fit; absent: `fit_fraction` x strain at sigma_max. Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit_end: Option<f64>,
    /// Fraction of the strain at sigma_max that ends the fit when `fit_end` is absent. Default 0.8.
    pub fit_fraction: f64,
}

/// What a run saves besides `steps.csv` and `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Save a state snapshot every k strain steps (0: none). Default 0.
    pub snapshot_every: usize,
    /// Also save snapshots at these strains (the first row at or above each). Default none.
    pub snapshot_strains: Vec<f64>,
    /// Write `checkpoint.state` every k strain steps (0: not by strain steps). Default 1.
    pub checkpoint_every: usize,
    /// Also write it when this many minutes have passed since the last one,
    /// inside a strain step if need be (0: not by time). Default 10.
    pub checkpoint_minutes: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            version: FORMAT_VERSION,
            name: "paper".into(),
            seed: 1,
            lattice: LatticeConfig::default(),
            dynamics: DynamicsConfig::default(),
            strain: StrainConfig::default(),
            thermostat: ThermostatConfig::default(),
            measure: MeasureConfig::default(),
            output: OutputConfig::default(),
        }
    }
}

impl Default for LatticeConfig {
    fn default() -> Self {
        LatticeConfig {
            nx: 1024,
            ny: 201,
            porosity: 0.3,
            notch: 50,
            damped_columns: 1,
            damped_rows: 0,
            periodic_x: false,
            file: None,
        }
    }
}

impl Default for DynamicsConfig {
    fn default() -> Self {
        DynamicsConfig {
            dt: 0.01,
            gamma: 1.0,
            alpha: 1.0,
            break_length: 1.1,
            breaking: BreakRule::All,
            kernel: KernelChoice::Auto,
            threads: 0,
            time_tile: 0,
            precision: crate::integrate::Precision::F64,
            simd: crate::integrate::Simd::Auto,
            solver: Solver::Md,
        }
    }
}

impl Default for StrainConfig {
    fn default() -> Self {
        StrainConfig {
            mode: StrainMode::Boundary,
            increment: 0.000725,
            steps_between: 100_000,
            max_strain: 0.06,
            ke_window: 0.5,
            stop_stress_fraction: 0.05,
            ramp: false,
        }
    }
}

impl Default for ThermostatConfig {
    fn default() -> Self {
        ThermostatConfig {
            t_star: None,
            damp: 1.0,
        }
    }
}

impl Default for MeasureConfig {
    fn default() -> Self {
        MeasureConfig {
            fit_start: 0.005,
            fit_end: None,
            fit_fraction: 0.8,
        }
    }
}

impl Default for OutputConfig {
    fn default() -> Self {
        OutputConfig {
            snapshot_every: 0,
            snapshot_strains: Vec::new(),
            checkpoint_every: 1,
            checkpoint_minutes: 10.0,
        }
    }
}

fn finite(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "must be a finite number"))
    }
}

fn positive(key: &str, v: f64) -> Result<()> {
    if finite(key, v)? > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(key, v, "must be greater than 0"))
    }
}

impl Config {
    /// A built-in scene by name.
    pub fn scene(name: &str) -> Result<Config> {
        scenes::build(name)
    }

    /// Parses TOML text; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Config> {
        let cfg: Config = toml::from_str(text).map_err(|e| Error::Config {
            origin: origin.to_string(),
            message: e.message().to_string(),
        })?;
        // Every other key has a default; the version does not, so that a
        // file of another format is refused instead of read as this one.
        let table: toml::Table = toml::from_str(text).map_err(|e| Error::Config {
            origin: origin.to_string(),
            message: e.message().to_string(),
        })?;
        if !table.contains_key("version") {
            return Err(Error::Config {
                origin: origin.to_string(),
                message: format!("no `version`: a fracnet scene starts with `version = {FORMAT_VERSION}`"),
            });
        }
        cfg.validate()?;
        Ok(cfg)
    }

    /// Reads and validates a TOML file.
    pub fn from_file(path: &Path) -> Result<Config> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The configuration as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a Config always serialises")
    }

    /// Checks every value; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        if self.version != FORMAT_VERSION {
            return Err(Error::invalid(
                "version",
                self.version,
                "this fracnet reads format version 1",
            ));
        }
        let l = &self.lattice;
        if l.file.is_none() {
            if l.nx < 2 {
                return Err(Error::invalid("lattice.nx", l.nx, "needs at least 2 columns"));
            }
            if l.ny < 3 {
                return Err(Error::invalid(
                    "lattice.ny",
                    l.ny,
                    "needs at least 3 rows (two are clamped)",
                ));
            }
            if l.nx.checked_mul(l.ny).is_none_or(|n| n > u32::MAX as usize / 3) {
                return Err(Error::invalid(
                    "lattice.nx",
                    l.nx,
                    "the lattice is too large for 32-bit bond ids",
                ));
            }
            if l.periodic_x && (!l.nx.is_multiple_of(2) || l.nx < 4) {
                return Err(Error::invalid(
                    "lattice.nx",
                    l.nx,
                    "a periodic lattice needs an even number of columns, at least 4",
                ));
            }
            if l.notch > 0 && (l.notch + 2 >= l.ny || l.notch >= l.nx) {
                return Err(Error::invalid(
                    "lattice.notch",
                    l.notch,
                    "the notch must be smaller than ny - 2 and nx",
                ));
            }
            if 2 * l.damped_rows > l.ny - 2 {
                return Err(Error::invalid(
                    "lattice.damped_rows",
                    l.damped_rows,
                    "more damped rows than the lattice has mobile rows",
                ));
            }
            if 2 * l.damped_columns > l.nx {
                return Err(Error::invalid(
                    "lattice.damped_columns",
                    l.damped_columns,
                    "more damped columns than the lattice has",
                ));
            }
        }
        if !(finite("lattice.porosity", l.porosity)? >= 0.0 && l.porosity < 1.0) {
            return Err(Error::invalid("lattice.porosity", l.porosity, "must lie in [0, 1)"));
        }
        let d = &self.dynamics;
        positive("dynamics.dt", d.dt)?;
        if finite("dynamics.gamma", d.gamma)? < 0.0 {
            return Err(Error::invalid("dynamics.gamma", d.gamma, "must not be negative"));
        }
        positive("dynamics.alpha", d.alpha)?;
        if d.time_tile > MAX_TIME_TILE {
            return Err(Error::invalid(
                "dynamics.time_tile",
                d.time_tile,
                &format!("must lie in 0..={MAX_TIME_TILE}"),
            ));
        }
        if finite("dynamics.break_length", d.break_length)? <= 1.0 {
            return Err(Error::invalid(
                "dynamics.break_length",
                d.break_length,
                "must exceed the rest length 1",
            ));
        }
        let s = &self.strain;
        positive("strain.increment", s.increment)?;
        if s.steps_between == 0 {
            return Err(Error::invalid("strain.steps_between", 0, "must be at least 1"));
        }
        positive("strain.max_strain", s.max_strain)?;
        if !(finite("strain.ke_window", s.ke_window)? > 0.0 && s.ke_window <= 1.0) {
            return Err(Error::invalid("strain.ke_window", s.ke_window, "must lie in (0, 1]"));
        }
        if !(finite("strain.stop_stress_fraction", s.stop_stress_fraction)? >= 0.0 && s.stop_stress_fraction < 1.0) {
            return Err(Error::invalid(
                "strain.stop_stress_fraction",
                s.stop_stress_fraction,
                "must lie in [0, 1)",
            ));
        }
        if s.ramp && s.mode == StrainMode::Affine {
            return Err(Error::invalid(
                "strain.ramp",
                true,
                "a ramp moves the clamps only: use strain.mode = \"boundary\" or \"top\"",
            ));
        }
        if s.ramp && self.dynamics.solver == Solver::QuasiStatic {
            return Err(Error::invalid(
                "strain.ramp",
                true,
                "the quasi-static solver has no time to ramp over",
            ));
        }
        if let Some(t) = self.thermostat.t_star {
            positive("thermostat.t_star", t)?;
        }
        positive("thermostat.damp", self.thermostat.damp)?;
        let m = &self.measure;
        if finite("measure.fit_start", m.fit_start)? < 0.0 {
            return Err(Error::invalid("measure.fit_start", m.fit_start, "must not be negative"));
        }
        if let Some(e) = m.fit_end {
            if finite("measure.fit_end", e)? <= m.fit_start {
                return Err(Error::invalid("measure.fit_end", e, "must exceed measure.fit_start"));
            }
        }
        if !(finite("measure.fit_fraction", m.fit_fraction)? > 0.0 && m.fit_fraction <= 1.0) {
            return Err(Error::invalid(
                "measure.fit_fraction",
                m.fit_fraction,
                "must lie in (0, 1]",
            ));
        }
        if finite("output.checkpoint_minutes", self.output.checkpoint_minutes)? < 0.0 {
            return Err(Error::invalid(
                "output.checkpoint_minutes",
                self.output.checkpoint_minutes,
                "must not be negative",
            ));
        }
        for &e in &self.output.snapshot_strains {
            if finite("output.snapshot_strains", e)? < 0.0 {
                return Err(Error::invalid(
                    "output.snapshot_strains",
                    e,
                    "strains must not be negative",
                ));
            }
        }
        Ok(())
    }
}
