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

mod dynamics;
pub mod keys;
mod lattice;
mod measure;
mod output;
mod overrides;
mod scenes;
mod strain;
mod thermostat;

pub use dynamics::{DynamicsConfig, KernelChoice, Minimiser, Solver, MAX_TIME_TILE};
pub use lattice::LatticeConfig;
pub use measure::MeasureConfig;
pub use output::OutputConfig;
pub use overrides::{apply_overrides, Source};
pub use scenes::{scene_names, LITERAL_LOADING, PAPER_LOADING, SCENES};
pub use strain::StrainConfig;
pub use thermostat::ThermostatConfig;

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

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

/// `v` if finite, else the error naming `key`.
fn finite(key: &str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::invalid(key, v, "must be a finite number"))
    }
}

pub use crate::units::show_number;

/// Line and column (1-based) of byte `at` in `text`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = &text[..at.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The parser's message with the place it points at, in plain words.
fn toml_message(e: &toml::de::Error, text: &str) -> String {
    let message = plain_words(e.message().trim());
    match e.span() {
        Some(span) => {
            let (line, col) = line_column(text, span.start);
            let source = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line}, column {col} (`{source}`): {message}")
        }
        None => message,
    }
}

/// A deserialiser's message with the Rust type names it expects said in
/// words ("expected usize" reads "expected a whole number >= 0").
pub(crate) fn plain_words(message: &str) -> String {
    const WORDS: [(&str, &str); 11] = [
        ("expected usize", "expected a whole number >= 0"),
        ("expected u64", "expected a whole number >= 0"),
        ("expected u32", "expected a whole number >= 0"),
        ("expected u16", "expected a whole number >= 0"),
        ("expected u8", "expected a whole number >= 0"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected a boolean", "expected true or false"),
        ("expected a string", "expected a quoted string"),
    ];
    WORDS
        .iter()
        .fold(message.to_string(), |m, (rust, plain)| m.replace(rust, plain))
}

/// Ok if `v` is a finite number above 0, else the error naming `key`.
fn positive(key: &str, v: f64) -> Result<()> {
    if finite(key, v)? > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(key, show_number(v), "must be greater than 0"))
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
            message: toml_message(&e, text),
        })?;
        // Every other key has a default; the version does not, so that a
        // file of another format is refused instead of read as this one.
        let table: toml::Table = toml::from_str(text).map_err(|e| Error::Config {
            origin: origin.to_string(),
            message: toml_message(&e, text),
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
        let mut cfg = Self::from_toml(&text, &path.display().to_string())?;
        // A file without a `name` is named after itself (its runs go to
        // runs/STEM, not to runs/paper).
        let named = toml::from_str::<toml::Table>(&text).is_ok_and(|t| t.contains_key("name"));
        if !named {
            if let Some(stem) = path.file_stem().and_then(|s| s.to_str()) {
                cfg.name = stem.to_string();
            }
        }
        Ok(cfg)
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
        self.lattice.validate()?;
        self.dynamics.validate()?;
        self.strain.validate()?;
        if self.strain.ramp && self.dynamics.solver == Solver::QuasiStatic {
            return Err(Error::invalid(
                "strain.ramp",
                true,
                "the quasi-static solver has no time to ramp over",
            ));
        }
        self.thermostat.validate()?;
        self.measure.validate()?;
        self.output.validate()?;
        Ok(())
    }
}
