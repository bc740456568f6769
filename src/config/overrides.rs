//! `--set key=value` overrides on top of a scene or file.

use super::Config;
use crate::error::{Error, Result};

/// Where a run's configuration comes from: a built-in scene or a TOML file,
/// a LAMMPS data file for the network, and `--set` overrides. The command
/// line and `validate` resolve their arguments by this.
#[derive(Clone, Debug, Default)]
pub struct Source<'a> {
    /// Built-in scene name.
    pub scene: Option<&'a str>,
    /// TOML file (instead of a scene).
    pub file: Option<&'a std::path::Path>,
    /// LAMMPS data file of the network (porosity 0 unless set).
    pub lattice: Option<&'a std::path::Path>,
    /// `key=value` overrides.
    pub sets: &'a [String],
}

impl Source<'_> {
    /// The validated configuration; `default_scene` when neither a scene nor a file is named.
    pub fn resolve(&self, default_scene: &str) -> Result<Config> {
        let mut base = match (self.file, self.scene) {
            (Some(path), _) => Config::from_file(path)?,
            (None, name) => Config::scene(name.unwrap_or(default_scene))?,
        };
        if let Some(file) = self.lattice {
            base.lattice.file = Some(file.to_path_buf());
            base.lattice.porosity = 0.0;
        }
        apply_overrides(&base, self.sets)
    }
}

/// Applies `key=value` overrides (dotted keys, TOML values; a value that is
/// not valid TOML is taken as a string) and validates the result.
pub fn apply_overrides(cfg: &Config, sets: &[String]) -> Result<Config> {
    if sets.is_empty() {
        return Ok(cfg.clone());
    }
    let mut root = toml::Table::try_from(cfg).expect("a Config always serialises");
    for set in sets {
        let bad = |message: String| Error::Config {
            origin: format!("override `{set}`"),
            message,
        };
        let (key, raw) = set.split_once('=').ok_or_else(|| bad("expected KEY=VALUE".into()))?;
        let key = key.trim();
        let raw = raw.trim();
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_string()));
        let parts: Vec<&str> = key.split('.').collect();
        let (last, parents) = parts.split_last().expect("split yields at least one part");
        let mut table = &mut root;
        for p in parents {
            table = table
                .entry(p.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
                .as_table_mut()
                .ok_or_else(|| bad(format!("`{p}` is not a section")))?;
        }
        table.insert(last.to_string(), value);
        // Read back after each override, so that a wrong key or value is
        // named by the override that brought it.
        let text = toml::to_string(&root).expect("a table always serialises");
        if let Err(e) = toml::from_str::<Config>(&text) {
            return Err(bad(format!("`{key}`: {}", super::plain_words(e.message().trim()))));
        }
    }
    let text = toml::to_string(&root).expect("a table always serialises");
    Config::from_toml(&text, "after --set overrides")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overrides_reach_nested_keys_and_unknown_keys_fail() {
        let base = Config::scene("paper").unwrap();
        let c = apply_overrides(
            &base,
            &[
                "seed=7".into(),
                "strain.steps_between=20000".into(),
                // The paper scenes ramp the clamps; affine steps replace the ramp.
                "strain.ramp=false".into(),
                "strain.mode=affine".into(),
            ],
        )
        .unwrap();
        assert_eq!(c.seed, 7);
        assert_eq!(c.strain.steps_between, 20000);
        assert_eq!(c.strain.mode, crate::protocol::StrainMode::Affine);
        let err = apply_overrides(&base, &["strain.steps_betwen=1".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("steps_betwen"), "{err}");
        let err = apply_overrides(&base, &["lattice.porosity=1.5".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("lattice.porosity") && err.contains("[0, 1)"), "{err}");
        let err = apply_overrides(&base, &["seed=3".into(), "lattice.nx=abc".into()])
            .unwrap_err()
            .to_string();
        assert!(err.contains("lattice.nx") && err.contains("abc"), "{err}");
    }

    #[test]
    fn a_malformed_file_is_refused_with_its_line_and_column() {
        let err = Config::from_toml("version = 1\n[lattice]\nnx = = 3\n", "my.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("my.toml") && err.contains("line 3"), "{err}");
        let err = Config::from_toml("version = 1\n[lattice]\nnx = \"abc\"\n", "my.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 3") && err.contains("nx"), "{err}");
    }
}
