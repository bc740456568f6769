//! A strain step under the quasi-static solver: relax, break, relax again;
//! and the undoing of a step abandoned in the middle of its minimisation.

use super::{BreakEvent, Simulation};
use crate::integrate::{self, Dynamics, State};

/// The largest force on a mobile atom at which a relaxation has reached its
/// minimum (units of alpha times a spacing): 1e-8 of the 0.1 a bond at its
/// breaking length exerts.
const FORCE_TOL: f64 = 1e-9;

/// Newton iterations of one relaxation before FIRE takes over: an intact
/// lattice needs 2 to 10; past this a porous one has near-floppy parts on
/// which Newton converges no faster than FIRE.
const NEWTON_ITERATIONS: usize = 30;

/// What a strain step changes in a [`Simulation`], kept at its start to undo it.
pub(super) struct StepStart {
    state: State,
    bond_state: Vec<crate::lattice::BondState>,
    breaks: usize,
    dynamics: Dynamics,
    strain_step: usize,
    strain: f64,
    unconverged: usize,
}

impl Simulation {
    /// The static limit of a strain step: relax to the energy minimum, break
    /// the bonds over threshold (by the breaking rule), relax again, until
    /// none is over threshold. Returns the bonds broken and the energy they
    /// held; `None` when `stop` said to give up (the step is then half done).
    pub(super) fn relax_and_break(&mut self, stop: &mut dyn FnMut() -> bool) -> Option<(usize, f64)> {
        use crate::quasistatic::{newton, Minimiser};
        let fire = crate::quasistatic::Fire {
            force_tol: FORCE_TOL,
            ..Default::default()
        };
        let settings = newton::NewtonSettings {
            force_tol: FORCE_TOL,
            max_iter: NEWTON_ITERATIONS,
        };
        let lim2 = self.dynamics.break_length * self.dynamics.break_length;
        let (mut broken, mut energy) = (0, 0.0);
        loop {
            let spring = &self.dynamics.spring;
            let r = match self.loading.minimiser {
                Minimiser::Fire => crate::quasistatic::relax_until(&self.net, &mut self.state, spring, &fire, stop)?,
                Minimiser::Newton => {
                    if !self.newton.as_ref().is_some_and(|n| n.covers(&self.net)) {
                        self.newton = newton::Newton::new(&self.net);
                    }
                    let r = match self.newton.as_mut() {
                        Some(n) => Some(n.relax_until(&self.net, &mut self.state, spring, &settings, stop)?),
                        // No mobile atom, or faer could not analyse the Hessian (out of
                        // memory): FIRE needs no matrix.
                        None => None,
                    };
                    match r {
                        Some(r) if r.converged => r,
                        // Near-floppy parts (a chain of bonds at no tension,
                        // buckling) leave Newton's quadratic model poor: FIRE
                        // finishes from where it stopped.
                        _ => crate::quasistatic::relax_until(&self.net, &mut self.state, spring, &fire, stop)?,
                    }
                }
            };
            if !r.converged {
                self.unconverged += 1;
            }
            let mut candidates = Vec::new();
            integrate::over_threshold(&self.net, &self.state, lim2, &mut candidates);
            let now = crate::breaking::select(
                &mut self.net,
                &mut candidates,
                self.dynamics.rule,
                &mut Default::default(),
            );
            if now.is_empty() {
                break;
            }
            let (now, e) = crate::breaking::ids_and_energy(&self.net, &now, &self.dynamics.spring);
            energy += e;
            for &b in &now {
                self.breaks.push(BreakEvent {
                    bond: b,
                    md_step: self.state.step,
                    strain: self.strain,
                });
            }
            broken += now.len();
            self.kernel.sync_bonds(&self.net);
        }
        Some((broken, energy))
    }

    /// What a strain step changes, as it is before the step (see [`Self::put_back`]).
    pub(super) fn step_start(&self) -> StepStart {
        StepStart {
            state: self.state.clone(),
            bond_state: self.net.bond_state.clone(),
            breaks: self.breaks.len(),
            dynamics: self.dynamics,
            strain_step: self.strain_step,
            strain: self.strain,
            unconverged: self.unconverged,
        }
    }

    /// Undoes a strain step begun at `s`.
    pub(super) fn put_back(&mut self, s: StepStart) {
        self.state = s.state;
        self.net.bond_state = s.bond_state;
        self.kernel.sync_bonds(&self.net);
        self.breaks.truncate(s.breaks);
        self.dynamics = s.dynamics;
        (self.strain_step, self.strain, self.unconverged) = (s.strain_step, s.strain, s.unconverged);
        self.interval = None;
    }
}
