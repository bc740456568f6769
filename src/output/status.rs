//! Where a run directory stands for a configuration, one answer for every
//! front end that goes on with runs (`fracnet run --continue`, `fracnet
//! reproduce`, `fracnet break-study`).

use super::checkpoint;
use crate::config::Config;
use crate::error::{Error, Result};
use std::path::Path;

/// What a run directory needs to become a finished run of a configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunStatus {
    /// Nothing there yet (or begun and stopped before its first checkpoint): start it.
    Start,
    /// A checkpoint of this configuration's run: go on from it (also when
    /// the final files were being written: the run ends at once and writes them again).
    Resume,
    /// Finished (`summary.json`, no checkpoint): nothing to do.
    Finished,
}

/// Whether two configurations run the same physics: they may differ in
/// what is written, in how many threads compute it (the results are
/// bit-identical for any thread count and time tile) and in the reading of
/// the paper they are compared under (`strain.convention`).
pub fn same_run(a: &Config, b: &Config) -> bool {
    let norm = |c: &Config| {
        let mut c = c.clone();
        c.output = Default::default();
        c.dynamics.threads = 0;
        c.dynamics.time_tile = 0;
        c.strain.convention = Default::default();
        c.to_toml()
    };
    norm(a) == norm(b)
}

/// Where `dir` stands for a run of `cfg`. Refuses a directory that holds a
/// run of another configuration, or files but no `config.toml`.
pub fn run_status(dir: &Path, cfg: &Config) -> Result<RunStatus> {
    let stored = dir.join("config.toml");
    if !stored.is_file() {
        let empty = match std::fs::read_dir(dir) {
            Ok(mut entries) => entries.next().is_none(),
            Err(_) => !dir.exists(),
        };
        if empty {
            return Ok(RunStatus::Start);
        }
        return Err(Error::NotARun(dir.to_path_buf()));
    }
    if !same_run(&Config::from_file(&stored)?, cfg) {
        return Err(Error::OtherRun(dir.to_path_buf()));
    }
    Ok(if checkpoint::path(dir).is_file() {
        RunStatus::Resume
    } else if dir.join("summary.json").is_file() {
        RunStatus::Finished
    } else {
        RunStatus::Start
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_state_of_a_directory_gets_its_answer() {
        let tmp = tempfile::tempdir().unwrap();
        let cfg = Config::scene("quick").unwrap();
        let dir = tmp.path().join("run");
        assert_eq!(run_status(&dir, &cfg).unwrap(), RunStatus::Start);
        std::fs::create_dir(&dir).unwrap();
        assert_eq!(run_status(&dir, &cfg).unwrap(), RunStatus::Start);
        std::fs::write(dir.join("notes.txt"), "mine").unwrap();
        assert!(matches!(run_status(&dir, &cfg), Err(Error::NotARun(_))));
        std::fs::write(dir.join("config.toml"), cfg.to_toml()).unwrap();
        assert_eq!(run_status(&dir, &cfg).unwrap(), RunStatus::Start);
        std::fs::write(dir.join("summary.json"), "{}").unwrap();
        assert_eq!(run_status(&dir, &cfg).unwrap(), RunStatus::Finished);
        std::fs::write(checkpoint::path(&dir), "").unwrap();
        assert_eq!(run_status(&dir, &cfg).unwrap(), RunStatus::Resume);
        // Threads do not change the run; the seed does.
        let mut other = cfg.clone();
        other.dynamics.threads = 2;
        assert_eq!(run_status(&dir, &other).unwrap(), RunStatus::Resume);
        other.seed += 1;
        assert!(matches!(run_status(&dir, &other), Err(Error::OtherRun(_))));
    }
}
