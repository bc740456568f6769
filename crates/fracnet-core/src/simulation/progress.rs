//! Where a run stands, to save it in a checkpoint and to resume it to the
//! same bits: the strain step in progress ([`Interval`]) and everything the
//! rows, the stop rules and the ledger need ([`Progress`]).

use super::*;

/// A strain step in progress: MD steps done since the increase, bonds broken
/// in them, and the window sums so far.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Interval {
    /// MD steps done since the strain increase.
    pub done: u64,
    /// Bonds broken in them.
    pub broken: usize,
    /// Sum of the window samples so far.
    pub sum: Sample,
    /// How many samples that sum holds.
    pub count: usize,
    /// Energy exchanged since the strain increase (its jump included).
    #[cfg_attr(feature = "serde", serde(default))]
    pub flows: EnergyFlows,
}

/// Where a run stands, besides its bond states and [`State`] (a checkpoint).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Progress {
    /// Strain steps begun.
    pub strain_step: usize,
    /// Current strain.
    pub strain: f64,
    /// Bonds broken so far.
    pub broken_total: usize,
    /// Whether the clamps were joined at the last measurement.
    pub connected: bool,
    /// The rows so far.
    pub rows: Vec<Row>,
    /// The bonds broken so far.
    pub breaks: Vec<BreakEvent>,
    /// The strain step in progress, if the run was paused inside one.
    pub interval: Option<Interval>,
    /// Velocities of the clamps (a ramp in progress).
    pub clamp_velocity: [f64; 2],
    /// Wall-clock seconds the run had taken.
    pub elapsed_seconds: f64,
    /// Unconverged energy minimisations so far.
    #[cfg_attr(feature = "serde", serde(default))]
    pub unconverged: usize,
    /// Energy exchanged up to the last measurement; `None` in a checkpoint
    /// written before the ledger existed (its rows then have no ledger).
    #[cfg_attr(feature = "serde", serde(default))]
    pub flows: Option<EnergyFlows>,
}

impl Simulation {
    /// Everything besides the network's bond states and the [`State`] that
    /// a run needs to go on exactly where it is (see [`Self::resume`]).
    pub fn progress(&self) -> Progress {
        Progress {
            strain_step: self.strain_step,
            strain: self.strain,
            broken_total: self.broken_total,
            connected: self.connected,
            rows: self.rows.clone(),
            breaks: self.breaks.clone(),
            interval: self.interval.clone(),
            clamp_velocity: self.dynamics.clamp_velocity,
            elapsed_seconds: self.elapsed_seconds(),
            unconverged: self.unconverged,
            flows: self.ledger_known.then_some(self.flows),
        }
    }

    /// Wall-clock seconds of the run so far (across resumes).
    pub fn elapsed_seconds(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// Puts a simulation built from the same configuration where a saved
    /// one was: its bond states (`bond_state`), positions and velocities
    /// (`state`) and `progress`. What follows is bit for bit what the saved
    /// run would have done.
    pub fn resume(&mut self, bond_state: &[crate::lattice::BondState], state: State, progress: Progress) -> Result<()> {
        if bond_state.len() != self.net.slots() || state.ux.len() != self.net.atoms() {
            return Err(Error::invalid(
                "checkpoint",
                format!("{} atoms, {} bond slots", state.ux.len(), bond_state.len()),
                &format!(
                    "does not fit this configuration's network ({} atoms, {} bond slots)",
                    self.net.atoms(),
                    self.net.slots()
                ),
            ));
        }
        self.net.bond_state.copy_from_slice(bond_state);
        self.kernel.sync_bonds(&self.net);
        self.state = state;
        self.strain_step = progress.strain_step;
        self.strain = progress.strain;
        self.broken_total = progress.broken_total;
        self.connected = progress.connected;
        self.rows = progress.rows;
        self.breaks = progress.breaks;
        self.interval = progress.interval;
        self.dynamics.clamp_velocity = progress.clamp_velocity;
        self.unconverged = progress.unconverged;
        self.ledger_known = progress.flows.is_some();
        self.flows = progress.flows.unwrap_or_default();
        self.started = Instant::now() - std::time::Duration::from_secs_f64(progress.elapsed_seconds.max(0.0));
        Ok(())
    }
}
