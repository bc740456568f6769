//! Checkpoints: everything a run needs to go on where it stopped, in one
//! file written atomically (`checkpoint.state` in the run directory).
//!
//! The file is a [`super::state`] file whose header also holds the run's
//! [`Progress`] (rows, broken bonds, the strain step in progress). Resuming
//! builds the network again from `config.toml` (porosity and notch are
//! seeded), checks that it has the same atoms and bond slots, and puts the
//! bond states, positions, velocities and progress back: the rest of the run
//! is bit for bit the run that was interrupted.

use super::state;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::simulation::{Progress, Simulation};
use std::path::{Path, PathBuf};

/// File name of the checkpoint in a run directory.
pub const FILE: &str = "checkpoint.state";

/// The checkpoint path of run directory `dir`.
pub fn path(dir: &Path) -> PathBuf {
    dir.join(FILE)
}

/// Saves `sim` into `dir`.
pub fn write(dir: &Path, sim: &Simulation) -> Result<()> {
    let progress = serde_json::to_value(sim.progress()).expect("progress always serialises");
    state::write_with(&path(dir), sim.net(), sim.state(), sim.strain(), Some(progress))
}

/// The simulation of run directory `dir` and its configuration (its
/// `config.toml`), put back where its checkpoint left it, on `threads` kernel threads if given (else the
/// count in `config.toml`): the results are bit-identical for any count, so
/// a run started on one thread may go on on two.
pub fn resume(dir: &Path, threads: Option<usize>) -> Result<(Simulation, Config)> {
    if !dir.is_dir() {
        return Err(Error::io(dir, std::io::Error::other("no such run directory to resume")));
    }
    let mut cfg = Config::from_file(&dir.join("config.toml"))?;
    if let Some(t) = threads {
        cfg.dynamics.threads = t;
    }
    let file = path(dir);
    if !file.is_file() {
        return Err(Error::io(
            &file,
            std::io::Error::other("no checkpoint to resume from (the run wrote none yet, or finished)"),
        ));
    }
    let snap = state::read(&file)?;
    let bad = |m: &str| Error::Parse {
        path: file.clone(),
        line: 1,
        message: m.to_string(),
    };
    let progress: Progress = match snap.progress {
        Some(v) => serde_json::from_value(v).map_err(|e| bad(&format!("the progress record is damaged ({e})")))?,
        None => return Err(bad("a state file without a progress record, not a checkpoint")),
    };
    let mut sim = crate::build::simulation(&cfg)?;
    if snap.net.flags != sim.net().flags || snap.net.bond_i != sim.net().bond_i || snap.net.bond_j != sim.net().bond_j {
        return Err(bad("the checkpoint's network is not the one config.toml builds"));
    }
    sim.resume(&snap.net.bond_state, snap.state, progress)?;
    Ok((sim, cfg))
}
