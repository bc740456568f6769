//! `--set key=value` overrides on top of a scene or file.

use super::Config;
use crate::error::{Error, Result};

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
    }
}
