//! The reproduction of the paper's Table 1: the four cells (c = 0 and 0.3,
//! N = 1e5 and 1e6, the `paper*` scenes), several seeds each, at the
//! paper's scale or at a reduced one; the statistics over seeds next to the
//! paper's values, and the figures.
//!
//! The runs themselves are driven by the `fracnet reproduce` command (one
//! run directory per cell and seed, resumable); this module plans them
//! ([`plan`]) and turns finished run directories into the report
//! ([`CellReport`], [`markdown`], [`write_figures`]).
//!
//! **Reduced scale.** The lattice is 256 x 41 (a quarter of the width, a
//! fifth of the height, a power of two for the wavelets), the notch 10 (a
//! fifth), and N a fifth of the paper's (2e4 and 2e5): the number of sound
//! crossings of the sample per strain step is kept (the crossing time
//! scales with the height), and with it the decay of the ringing after each
//! jump. T* is a total kinetic energy; the reduced lattice has 1/20 of the
//! paper's atoms, so `t_star_paper_lattice` (T* times the ratio of the atom
//! counts) is the number to set against the paper's. How far the reduced
//! numbers sit from the full ones is measured in the report when both exist.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::integrate::Precision;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Which lattice the cells run on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// 64 x 21, notch 5, N / 250: the whole pipeline in seconds, for tests.
    Tiny,
    /// 256 x 41, N / 5 (see the module doc).
    Reduced,
    /// The paper's: 1024 x 201, N = 1e5 and 1e6.
    Full,
}

impl Scale {
    /// Its name in directories and reports.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Tiny => "tiny",
            Scale::Reduced => "reduced",
            Scale::Full => "full",
        }
    }
}

mod cells;
pub mod claims;
pub mod cost_error;
mod figures;
pub mod loading_history;
mod report;
mod run_result;
mod statistics;

use cells::paper;
pub use cells::{Cell, PaperValue, CELLS};
pub use figures::{damage_panels, write_figures, FIGURES};
pub use report::markdown;
pub use run_result::{read_run, tracked_cavity, CavityStage, RunResult};
pub use statistics::{read_unfinished, CellReport, Stat, Unfinished, PAPER_ATOMS};

/// The reduced lattice: columns, atoms per column, notch, and the divisor of N.
pub const REDUCED: (usize, usize, usize, u64) = (256, 41, 10, 5);

/// The tiny lattice of the tests: columns, atoms per column, notch, divisor of N.
/// (N / 250 keeps N a multiple of 10 at dt = 0.04, for the cost-against-error study's `sample_every = 10`.)
pub const TINY: (usize, usize, usize, u64) = (64, 21, 5, 250);

/// What a reproduction runs besides its scale.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Which lattice.
    pub scale: Scale,
    /// Seeds 1..=seeds per cell.
    pub seeds: u64,
    /// Arithmetic of the kernel.
    pub precision: Precision,
    /// Time step (N scaled to keep the physical time of a strain step); `None`: the scenes' 0.01.
    pub dt: Option<f64>,
    /// `strain.sample_every` of every run (1: every step of the window).
    pub sample_every: u64,
    /// Scenes of the cells to run (empty: all four).
    pub cells: Vec<String>,
}

impl Options {
    /// Whether the cell of `scene` is in these options' plan.
    pub fn runs_cell(&self, scene: &str) -> bool {
        self.cells.is_empty() || self.cells.iter().any(|c| c == scene)
    }
}

/// One run of the plan.
#[derive(Clone, Debug)]
pub struct Planned {
    /// Index into [`CELLS`].
    pub cell: usize,
    /// Its seed.
    pub seed: u64,
    /// The configuration it runs.
    pub config: Config,
    /// Its directory, relative to the reproduction's.
    pub dir: PathBuf,
}

/// The configuration of `cell` with `seed` under `opts`.
pub fn config_for(cell: &Cell, seed: u64, opts: &Options) -> Result<Config> {
    let mut c = Config::scene(cell.scene)?;
    c.seed = seed;
    c.dynamics.precision = opts.precision;
    let shrink = match opts.scale {
        Scale::Full => None,
        Scale::Reduced => Some(REDUCED),
        Scale::Tiny => Some(TINY),
    };
    if opts.scale == Scale::Tiny {
        // Strain steps large enough for the tiny sample to break in a few.
        c.strain.increment = 0.004;
    }
    if let Some((nx, ny, notch, _)) = shrink {
        c.lattice.nx = nx;
        c.lattice.ny = ny;
        c.lattice.notch = notch;
    }
    if cell.is_quasi_static() {
        // No time: dt, N and the sampling of a window do not apply.
        c.output.snapshot_every = 1;
        c.validate()?;
        return Ok(c);
    }
    if let Some((_, _, _, n_div)) = shrink {
        c.strain.steps_between = cell.n / n_div;
    }
    if let Some(dt) = opts.dt {
        let base = c.dynamics.dt;
        c.strain.steps_between = ((c.strain.steps_between as f64) * base / dt).round().max(1.0) as u64;
        c.dynamics.dt = dt;
    }
    c.strain.sample_every = opts.sample_every;
    // Every strain step's state, for the damage maps and the cavities.
    c.output.snapshot_every = 1;
    c.validate()?;
    Ok(c)
}

/// Where the runs of `cell` under `opts` go, under the reproduction's
/// directory: the MD cells' in [`variant_dir`], the quasi-static ones, which
/// no time step, sampling or kernel precision changes, in one directory of
/// the scale (`full-quasi-static`) that every variant shares.
pub fn cell_dir(cell: &Cell, opts: &Options) -> PathBuf {
    if cell.is_quasi_static() {
        PathBuf::from(format!("{}-quasi-static", opts.scale.name())).join(cell.scene)
    } else {
        variant_dir(opts).join(cell.scene)
    }
}

/// Where the MD runs of `opts` go, under the reproduction's directory, and its report.
pub fn variant_dir(opts: &Options) -> PathBuf {
    let mut name = opts.scale.name().to_string();
    if opts.precision != Precision::F32 {
        name.push('-');
        name.push_str(opts.precision.name());
    }
    if let Some(dt) = opts.dt {
        name.push_str(&format!("-dt{dt}"));
    }
    if opts.sample_every != 1 {
        name.push_str(&format!("-every{}", opts.sample_every));
    }
    PathBuf::from(name)
}

/// Seeds a cell runs: an intact lattice without a thermostat has nothing
/// random in it (the seed draws the porosity and the thermostat's noise),
/// so its seeds would repeat the same run to the bit: it runs seed 1 alone.
/// A quasi-static row runs seed 1 alone too: a reference for the static
/// limit, at the cost of tens of MD runs' strain steps (docs/reproduce.md).
pub fn seeds_of(cell: &Cell, seeds: u64) -> u64 {
    if cell.c == 0.0 || cell.is_quasi_static() {
        1
    } else {
        seeds
    }
}

/// Every run of a reproduction, the longest first.
pub fn plan(opts: &Options) -> Result<Vec<Planned>> {
    if opts.seeds == 0 {
        return Err(Error::invalid("--seeds", "0", "needs at least one seed per cell"));
    }
    if let Some(bad) = opts
        .cells
        .iter()
        .find(|c| !CELLS.iter().any(|cell| cell.scene == c.as_str()))
    {
        let names: Vec<&str> = CELLS.iter().map(|c| c.scene).collect();
        return Err(Error::invalid(
            "--cells",
            bad,
            &format!("is not a cell of Table 1; the cells are {}", names.join(", ")),
        ));
    }
    let mut runs = Vec::new();
    for (k, cell) in CELLS.iter().enumerate().filter(|(_, c)| opts.runs_cell(c.scene)) {
        for seed in 1..=seeds_of(cell, opts.seeds) {
            runs.push(Planned {
                cell: k,
                seed,
                config: config_for(cell, seed, opts)?,
                dir: cell_dir(cell, opts).join(format!("seed{seed}")),
            });
        }
    }
    // Stable: runs expected to cost the same keep the cells' order.
    runs.sort_by(|a, b| expected_cost(b).total_cmp(&expected_cost(a)));
    Ok(runs)
}

/// What a run is expected to cost, to start the longest first: its work per
/// strain step ([`step_work`]) times the strain its cell fails at in the
/// paper (a quasi-static row: the paper's hot cell of its porosity; at most
/// `strain.max_strain`). At the same N the porous cells run further than
/// the intact ones (the paper's eps_max 0.026 against 0.012 at N = 1e6), so
/// a long porous seed is not started last, after an intact run, on a core
/// of its own.
fn expected_cost(r: &Planned) -> f64 {
    let s = &r.config.strain;
    let cell = &CELLS[r.cell];
    // A quasi-static row: the largest eps_max the paper gives at its porosity (its hot cell's).
    let paper_eps = match cell.is_quasi_static() {
        true => CELLS
            .iter()
            .filter(|h| !h.is_quasi_static() && h.c == cell.c)
            .filter_map(|h| h.eps_max)
            .map(|e| e.value)
            .reduce(f64::max),
        false => cell.eps_max.map(|e| e.value),
    };
    let eps = paper_eps.map_or(s.max_strain, |e| e.min(s.max_strain));
    step_work(cell, &r.config) as f64 * eps
}

/// The wall clock of one quasi-static strain step of the paper lattice in
/// MD steps of its kernel on the same core: 39 s a strain step (FIRE to
/// 1e-9 and the breaks, c = 0, clamp steps of 0.000725, to eps 0.0326),
/// against 0.33 ms an MD step (f32, one thread), on an Intel Xeon core
/// (docs/reproduce.md). A lower bound for the plan's hours and order: Newton
/// (the default minimiser) is a few times faster where no bond breaks, but
/// the steps where the crack runs, and every step of the porous lattice (a
/// floppy network, which Newton hands over to FIRE), cost far more
/// (docs/reproduce.md).
pub const QUASI_STATIC_STEP_IN_MD_STEPS: u64 = 120_000;

/// MD steps of a strain step of `cell` under `config`, or their equivalent
/// in wall clock for a quasi-static one: the unit of work of the ETA and the plan.
pub fn step_work(cell: &Cell, config: &Config) -> u64 {
    if cell.is_quasi_static() {
        QUASI_STATIC_STEP_IN_MD_STEPS
    } else {
        config.strain.steps_between
    }
}

/// [`step_work`] of a run taken to its `max_strain`.
pub fn md_steps_equivalent(cell: &Cell, config: &Config) -> u64 {
    step_work(cell, config) * config.strain.steps() as u64
}

pub use crate::output::status::same_run;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_every_reaches_each_run_and_names_its_directory() {
        let opts = Options {
            scale: Scale::Full,
            seeds: 1,
            precision: Precision::F32,
            dt: Some(0.04),
            sample_every: 10,
            cells: Vec::new(),
        };
        // N = 1e5 at dt 0.04: 25 000 steps per strain step, sampled every 10th.
        let c = config_for(&CELLS[0], 1, &opts).unwrap();
        assert_eq!((c.strain.steps_between, c.strain.sample_every), (25_000, 10));
        assert_eq!(variant_dir(&opts), PathBuf::from("full-dt0.04-every10"));
        // A K that does not divide a cell's N is refused, by name.
        let odd = Options {
            sample_every: 7,
            ..opts
        };
        let e = config_for(&CELLS[0], 1, &odd).unwrap_err().to_string();
        assert!(e.contains("strain.sample_every"), "{e}");
    }

    /// The three porous cold seeds come first, then the porous quasi-static
    /// run, the cold intact run, the intact quasi-static one, then the
    /// N = 1e5 cells, porous first: so that `--jobs 3` starts the three
    /// longest runs together.
    #[test]
    fn the_plan_starts_the_longest_runs_first() {
        let opts = Options {
            scale: Scale::Full,
            seeds: 3,
            precision: Precision::F32,
            dt: Some(0.04),
            sample_every: 10,
            cells: Vec::new(),
        };
        let order: Vec<(&str, u64)> = plan(&opts)
            .unwrap()
            .iter()
            .map(|r| (CELLS[r.cell].scene, r.seed))
            .collect();
        let want = [
            ("paper-cold", 1),
            ("paper-cold", 2),
            ("paper-cold", 3),
            ("paper-quasi-static", 1),
            ("paper-intact-cold", 1),
            ("paper-intact-quasi-static", 1),
            ("paper", 1),
            ("paper", 2),
            ("paper", 3),
            ("paper-intact", 1),
        ];
        assert_eq!(order, want);
    }
}
