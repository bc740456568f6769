//! The built-in scenes.

use super::Config;
use crate::error::{Error, Result};

/// Name and one-line description of each built-in scene. The `paper*`
/// scenes are the four cells of the paper's Table 1 on its 1024 x 201
/// lattice (notch 50), with the loading chosen in `docs/protocol.md`: the
/// clamps jump apart at each increase, the side columns and the row next to
/// each clamp are damped (gamma = 1). The T* quoted is what that loading gave
/// over its first strain steps (`fracnet calibrate`), not the paper's.
pub const SCENES: [(&str, &str); 7] = [
    (
        "quick",
        "128 x 64 porous (c = 0.1) notched lattice, de = 0.0015, N = 8000: fails in about 15 s on one core (default)",
    ),
    (
        "small",
        "64 x 32 intact notched lattice, LAMMPS breaking rule, de = 0.002, N = 4000: the deterministic cross-check",
    ),
    ("small-porous", "as small with c = 0.2: the cross-check over seeds"),
    (
        "paper",
        "Table 1, c = 0.3, N = 1e5 (paper: T* = 80); measured T* 25, 44, 59, 75 over the first strain steps, still rising (docs/protocol.md)",
    ),
    (
        "paper-cold",
        "Table 1, c = 0.3, N = 1e6 (paper: T* = 8); measured T* 8.6, 12.9 over the first strain steps, rising (docs/protocol.md)",
    ),
    (
        "paper-intact",
        "Table 1, c = 0, N = 1e5 (paper: T* = 80); measured T* 72, 108, 144, 198 over the first strain steps, still rising (docs/protocol.md)",
    ),
    (
        "paper-intact-cold",
        "Table 1, c = 0, N = 1e6 (paper: T* = 8); measured T* 8.96 after the first strain step (docs/protocol.md)",
    ),
];

/// The names of the built-in scenes.
pub fn scene_names() -> Vec<&'static str> {
    SCENES.iter().map(|(n, _)| *n).collect()
}

pub(super) fn build(name: &str) -> Result<Config> {
    let mut c = Config {
        name: name.to_string(),
        ..Config::default()
    };
    match name {
        "quick" => {
            c.lattice.nx = 128;
            c.lattice.ny = 64;
            c.lattice.porosity = 0.1;
            c.lattice.notch = 16;
            c.strain.increment = 0.0015;
            c.strain.steps_between = 8000;
            c.measure.fit_start = 0.003;
        }
        "small" | "small-porous" => {
            c.lattice.nx = 64;
            c.lattice.ny = 32;
            c.lattice.porosity = if name == "small" { 0.0 } else { 0.2 };
            c.lattice.notch = 8;
            c.dynamics.breaking = crate::breaking::BreakRule::Lammps;
            c.strain.increment = 0.002;
            c.strain.steps_between = 4000;
            c.strain.max_strain = 0.08;
            c.measure.fit_start = 0.004;
        }
        "paper" | "paper-cold" | "paper-intact" | "paper-intact-cold" => {
            c.lattice.damped_rows = 1;
            if name.ends_with("cold") {
                c.strain.steps_between = 1_000_000;
            }
            if name.starts_with("paper-intact") {
                c.lattice.porosity = 0.0;
            }
        }
        _ => return Err(Error::UnknownScene(name.to_string())),
    }
    Ok(c)
}
