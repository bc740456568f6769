//! The table of every configuration key, made from the configuration's own
//! source: each section's fields and their doc comments (read from the
//! section files, compiled in), each default from [`Config::default`].
//! `fracnet show --keys` prints it; `docs/config.md` is it, and a test fails
//! when that file is stale.

use super::Config;

/// The source of each section, with the key prefix of its fields.
const SECTIONS: [(&str, &str, &str); 7] = [
    ("", "Config", include_str!("mod.rs")),
    ("lattice", "LatticeConfig", include_str!("lattice.rs")),
    ("dynamics", "DynamicsConfig", include_str!("dynamics.rs")),
    ("strain", "StrainConfig", include_str!("strain.rs")),
    ("thermostat", "ThermostatConfig", include_str!("thermostat.rs")),
    ("measure", "MeasureConfig", include_str!("measure.rs")),
    ("output", "OutputConfig", include_str!("output.rs")),
];

/// One key: its dotted name, its default as TOML writes it, its doc comment.
#[derive(Clone, Debug, PartialEq)]
pub struct Key {
    /// `section.field` (or `field` at the top level).
    pub name: String,
    /// The default value as TOML, or "none" for an optional key.
    pub default: String,
    /// The field's doc comment, joined into one line.
    pub doc: String,
}

/// The fields of `pub struct NAME { ... }` in `src` with their doc comments.
fn fields(src: &str, name: &str) -> Vec<(String, String)> {
    let start = format!("pub struct {name} {{");
    let Some(at) = src.find(&start) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut doc = Vec::new();
    for line in src[at + start.len()..].lines() {
        let t = line.trim();
        if t == "}" {
            break;
        }
        if let Some(d) = t.strip_prefix("///") {
            doc.push(d.trim().to_string());
        } else if let Some(rest) = t.strip_prefix("pub ") {
            if let Some((field, _)) = rest.split_once(':') {
                out.push((field.trim().to_string(), doc.join(" ")));
            }
            doc.clear();
        } else if !t.starts_with("#[") {
            doc.clear();
        }
    }
    out
}

/// Every key of the configuration, section by section; the sections
/// themselves are left out (their fields are listed).
pub fn keys() -> Vec<Key> {
    let defaults: toml::Table =
        toml::from_str(&Config::default().to_toml()).expect("the default configuration is TOML");
    let mut out = Vec::new();
    for (section, strukt, src) in SECTIONS {
        for (field, doc) in fields(src, strukt) {
            let value = if section.is_empty() {
                defaults.get(&field)
            } else {
                defaults.get(section).and_then(|s| s.get(&field))
            };
            if section.is_empty() && value.is_some_and(|v| v.is_table()) {
                continue;
            }
            let name = if section.is_empty() {
                field
            } else {
                format!("{section}.{field}")
            };
            out.push(Key {
                name,
                default: value.map_or("none".to_string(), |v| v.to_string()),
                doc,
            });
        }
    }
    out
}

/// The keys as the markdown of `docs/config.md`.
pub fn markdown() -> String {
    let mut md = String::from(
        "# Configuration keys\n\n\
         Every key of a run's configuration, its default and its meaning, made from `src/config/` by \
         `fracnet show --keys` (a test fails when this file is stale). A TOML file needs `version = 1`; \
         every other key is optional. Set one on the command line with `--set KEY=VALUE`.\n\n\
         | key | default | meaning |\n|---|---|---|\n",
    );
    for k in keys() {
        md.push_str(&format!(
            "| `{}` | `{}` | {} |\n",
            k.name,
            k.default.replace('|', "\\|"),
            k.doc.replace('|', "\\|")
        ));
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_section_has_keys_with_docs_and_the_known_ones_are_there() {
        let keys = keys();
        for name in [
            "seed",
            "lattice.nx",
            "lattice.grip_rows",
            "dynamics.dt",
            "strain.convention",
            "output.snapshot_every",
        ] {
            let k = keys
                .iter()
                .find(|k| k.name == name)
                .unwrap_or_else(|| panic!("{name} missing"));
            assert!(!k.doc.is_empty(), "{name} has no doc");
        }
        assert_eq!(keys.iter().find(|k| k.name == "lattice.nx").unwrap().default, "1024");
        assert!(keys.iter().all(|k| !k.doc.is_empty()), "a key without a doc comment");
    }
}
