//! The run loop: strain steps until the test is over, and what watches it.
//!
//! [`run`] is the one loop every front end uses: `fracnet run` and
//! `fracnet reproduce` (with `fracnet`'s `Recorder`, which writes the rows,
//! snapshots and checkpoints of a run directory), `validate`
//! (which keeps frames of positions) and [`Simulation::run_to_end`]. The
//! loop itself does no I/O; an [`Observer`] sees each row, and may pause a
//! strain step between two pieces of MD steps (to checkpoint it) and end the
//! run there.

use super::Simulation;
use crate::error::Error;
use crate::measure::Row;

/// What to do at a pause.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Go on with the strain step.
    Continue,
    /// End the run here (the simulation is at a pause point: it can be
    /// saved and resumed to the same bits).
    Stop,
}

/// How [`run`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// The test is over ([`Simulation::finished`]).
    Finished,
    /// An observer said [`Flow::Stop`].
    Stopped,
}

/// Watches a run; its errors are `E` (an observer that writes files has
/// more kinds of them than the physics).
pub trait Observer<E = Error> {
    /// A strain step ended with `row`; `sim` is just after it. `Flow::Stop`
    /// ends the run after this row.
    fn on_row(&mut self, sim: &Simulation, row: &Row) -> Result<Flow, E>;

    /// Asked every [`PIECE`](crate::simulation::PIECE) MD steps within a
    /// strain step, and between two rounds of breaks of a quasi-static one:
    /// whether to pause there. Default: never.
    fn pause_now(&mut self) -> bool {
        false
    }

    /// Asked during the quasi-static solver's minimisations: whether to stop
    /// (the step's first one abandons the strain step, done again on resume;
    /// a later one goes back to its round's start; `on_pause` follows).
    /// Default: never.
    fn stop_now(&mut self) -> bool {
        false
    }

    /// The strain step paused at a pause point (after `pause_now` said yes).
    /// Also after a quasi-static minimisation was stopped (`stop_now`).
    fn on_pause(&mut self, _sim: &Simulation) -> Result<Flow, E> {
        Ok(Flow::Continue)
    }
}

/// Any `FnMut(&Simulation, &Row)` observes the rows and never pauses.
impl<E, F: FnMut(&Simulation, &Row)> Observer<E> for F {
    fn on_row(&mut self, sim: &Simulation, row: &Row) -> Result<Flow, E> {
        self(sim, row);
        Ok(Flow::Continue)
    }
}

/// Runs strain steps of `sim` until its test is over or `obs` stops it.
pub fn run<E: From<Error>>(sim: &mut Simulation, obs: &mut dyn Observer<E>) -> Result<Ended, E> {
    while !sim.finished() {
        let row = {
            let obs = std::cell::RefCell::new(&mut *obs);
            let mut pause = || obs.borrow_mut().pause_now();
            let mut stop = || obs.borrow_mut().stop_now();
            sim.strain_step_interruptible(&[], &mut Vec::new(), &mut pause, &mut stop)?
        };
        let flow = match row {
            Some(row) => obs.on_row(sim, &row)?,
            None => obs.on_pause(sim)?,
        };
        if flow == Flow::Stop {
            return Ok(Ended::Stopped);
        }
    }
    Ok(Ended::Finished)
}
