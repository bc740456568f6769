//! The built-in scenes.

use super::Config;
use crate::error::{Error, Result};

/// The loading of the `paper*` scenes: the candidate of the loading study
/// (`fracnet break-study`, `docs/break_study.md`) that its rule, fixed before
/// the runs, chose. Its `--set` overrides are applied to the paper lattice.
pub const PAPER_LOADING: &str = "affinerows2";

/// The loading of the `paper-literal*` scenes: the paper's text read
/// literally (clamp jumps of de H / 2, de = 0.000725 the real step, the rows
/// next to the clamps damped), the `paper*` scenes before the study; their
/// porous samples tear along the clamps.
pub const LITERAL_LOADING: &str = "jumprows1";

/// Name and one-line description of each built-in scene. The `paper*`
/// scenes are the four cells of the paper's Table 1 on its 1024 x 201
/// lattice (notch 50) under [`PAPER_LOADING`], and its two porosities in the
/// static limit (`*quasi-static`); the `paper-literal*` ones the four cells
/// under [`LITERAL_LOADING`].
pub const SCENES: [(&str, &str); 13] = [
    (
        "quick",
        "128 x 64 porous (c = 0.1) notched lattice, de = 0.0015, N = 8000, the paper scenes' loading (affine steps, the rows next to the clamps damped): the crack grows from the notch; about 5 s on one AMD EPYC Zen 5 core, AVX-512 path (15 s AVX2, 20 s portable) (default)",
    ),
    (
        "small",
        "64 x 32 intact notched lattice, LAMMPS breaking rule, de = 0.002, N = 4000: the deterministic cross-check",
    ),
    ("small-porous", "as small with c = 0.2: the cross-check over seeds"),
    (
        "paper",
        "Table 1, c = 0.3, N = 1e5 (paper: T* = 80): affine strain steps of 0.00145 (the paper's strain read per clamp), the rows next to the clamps damped; the crack grows from the notch (docs/break_study.md)",
    ),
    ("paper-cold", "as paper with N = 1e6 (paper: T* = 8)"),
    ("paper-intact", "as paper with c = 0"),
    ("paper-intact-cold", "as paper with c = 0 and N = 1e6"),
    (
        "paper-quasi-static",
        "as paper with the quasi-static solver (relaxed to the energy minimum before and after each break): the T* -> 0 limit",
    ),
    ("paper-intact-quasi-static", "as paper-quasi-static with c = 0"),
    (
        "paper-literal",
        "Table 1, c = 0.3, N = 1e5, the loading read literally: clamp jumps of de H / 2 (de = 0.000725), the rows next to the clamps damped; the sample tears along its clamps (docs/break_study.md)",
    ),
    ("paper-literal-cold", "as paper-literal with N = 1e6"),
    ("paper-literal-intact", "as paper-literal with c = 0"),
    ("paper-literal-intact-cold", "as paper-literal with c = 0 and N = 1e6"),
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
            // The `paper*` scenes' loading (docs/break_study.md): affine strain
            // steps, the rows next to the clamps damped; the crack grows from the notch.
            c.strain.mode = crate::protocol::StrainMode::Affine;
            c.lattice.damped_rows = 1;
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
        _ if name.starts_with("paper") && scene_names().contains(&name) => {
            let loading = if name.starts_with("paper-literal") {
                LITERAL_LOADING
            } else {
                PAPER_LOADING
            };
            let cand = crate::loadings::candidate(loading)?;
            let sets: Vec<String> = cand.sets.iter().map(|s| s.to_string()).collect();
            c = super::apply_overrides(&c, &sets)?;
            c.strain.convention = cand.convention;
            // Every sample fails before this (the study: by 0.07 under the
            // chosen loading); the literal loading's porous ones do not.
            c.strain.max_strain = 0.12;
            if name.ends_with("cold") {
                c.strain.steps_between = 1_000_000;
            }
            if name.contains("intact") {
                c.lattice.porosity = 0.0;
            }
            if name.ends_with("quasi-static") {
                c.dynamics.solver = super::Solver::QuasiStatic;
                // One measurement per strain step: the relaxed state.
                c.strain.steps_between = 1;
                c.strain.sample_every = 1;
                // The static limit is more ductile: at the reduced scale the
                // porous sample still held 80% of its peak stress at 0.12.
                c.strain.max_strain = 0.25;
            }
        }
        _ => return Err(Error::UnknownScene(name.to_string())),
    }
    Ok(c)
}
