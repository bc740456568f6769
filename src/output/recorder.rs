//! The observer of a run that writes its directory as it goes: a row of
//! `steps.csv` per strain step, the snapshots and checkpoints the
//! configuration's `[output]` asks for, and a checkpoint and a stop when the
//! caller's `interrupted` says so (SIGINT or SIGTERM in the command line).

use super::{checkpoint, RunDir};
use crate::config::OutputConfig;
use crate::error::{Error, Result};
use crate::measure::Row;
use crate::run_loop::{Flow, Observer};
use crate::simulation::Simulation;
use std::time::{Duration, Instant};

/// Writes a run directory during [`run_loop::run`](crate::run_loop::run).
pub struct Recorder<'a> {
    dir: &'a mut RunDir,
    interrupted: &'a dyn Fn() -> bool,
    on_row: &'a mut dyn FnMut(&Row),
    snapshot_every: usize,
    checkpoint_every: usize,
    checkpoint_after: Duration,
    /// The strains of `output.snapshot_strains`, sorted, and the next one due.
    snapshot_strains: Vec<f64>,
    next_strain: usize,
    last_checkpoint: Instant,
}

impl<'a> Recorder<'a> {
    /// A recorder of `sim`'s run (fresh or resumed) into `dir`, as `out`
    /// asks; `on_row` sees each row after it is written.
    pub fn new(
        sim: &Simulation,
        out: &OutputConfig,
        dir: &'a mut RunDir,
        interrupted: &'a dyn Fn() -> bool,
        on_row: &'a mut dyn FnMut(&Row),
    ) -> Self {
        let mut snapshot_strains = out.snapshot_strains.clone();
        snapshot_strains.sort_by(f64::total_cmp);
        // A resumed run has passed some of them already.
        let next_strain = snapshot_strains
            .iter()
            .take_while(|&&e| sim.rows().last().is_some_and(|r| r.strain >= e - 1e-12))
            .count();
        Recorder {
            dir,
            interrupted,
            on_row,
            snapshot_every: out.snapshot_every,
            checkpoint_every: out.checkpoint_every,
            checkpoint_after: Duration::from_secs_f64(out.checkpoint_minutes * 60.0),
            snapshot_strains,
            next_strain,
            last_checkpoint: Instant::now(),
        }
    }

    fn checkpoint(&mut self, sim: &Simulation) -> Result<()> {
        checkpoint::write(self.dir.path(), sim)?;
        self.last_checkpoint = Instant::now();
        Ok(())
    }
}

impl Observer<Error> for Recorder<'_> {
    fn on_row(&mut self, sim: &Simulation, row: &Row) -> Result<Flow> {
        self.dir.write_row(row, sim.elapsed_seconds())?;
        let mut snap = self.snapshot_every > 0 && row.strain_step.is_multiple_of(self.snapshot_every);
        // The strains are reached to rounding: k x de for a strain written as such.
        while self.next_strain < self.snapshot_strains.len()
            && row.strain >= self.snapshot_strains[self.next_strain] - 1e-12
        {
            snap = true;
            self.next_strain += 1;
        }
        if snap {
            self.dir.write_snapshot(sim)?;
        }
        if (self.interrupted)() {
            self.checkpoint(sim)?;
            return Ok(Flow::Stop);
        }
        if self.checkpoint_every > 0 && row.strain_step.is_multiple_of(self.checkpoint_every) {
            self.checkpoint(sim)?;
        }
        (self.on_row)(row);
        Ok(Flow::Continue)
    }

    fn pause_now(&mut self) -> bool {
        (self.interrupted)()
            || (!self.checkpoint_after.is_zero() && self.last_checkpoint.elapsed() >= self.checkpoint_after)
    }

    fn stop_now(&mut self) -> bool {
        (self.interrupted)()
    }

    fn on_pause(&mut self, sim: &Simulation) -> Result<Flow> {
        self.checkpoint(sim)?;
        Ok(if (self.interrupted)() {
            Flow::Stop
        } else {
            Flow::Continue
        })
    }
}
