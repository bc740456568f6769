//! A strain step under the quasi-static solver: relax, break, relax again;
//! a pause between two rounds (the state is then at a round's start, and a
//! relaxation depends on that state alone, so the step goes on from there
//! to the same bits); and the undoing of a step abandoned in the middle of
//! its first minimisation.

use super::{BreakEvent, Interval, Simulation};
use crate::integrate::{self, Dynamics, State};

/// The largest force on a mobile atom at which a relaxation has reached its
/// minimum (units of alpha times a spacing): 1e-8 of the 0.1 a bond at its
/// breaking length exerts.
const FORCE_TOL: f64 = 1e-9;

/// Newton iterations of the whole network in one relaxation before FIRE
/// takes over: an intact lattice needs 2 to 10, the reduced porous
/// sample's relaxations 15 to 39; the full porous lattice's first one
/// (from the affine step: the largest non-affine relaxation, its Hessian
/// indefinite, the shift at 1e-3 to 1e-5) about 190 before the patches
/// took over, its next eight 48 to 96 (measured). FIRE from where the
/// whole network is still out of balance takes far longer (not done in 9
/// minutes there); a relaxation that has used its patches also ends here.
const NEWTON_ITERATIONS: usize = 300;

/// How [`Simulation::relax_and_break`] ended.
pub(super) enum Rounds {
    /// No bond is over threshold at the minimum: the step is done.
    Done,
    /// Paused at the start of a round (after `pause` said yes, or after
    /// `stop` did in a later round's relaxation, which is then undone).
    Paused,
    /// `stop` said yes in the step's first relaxation.
    Abandoned,
}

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
    /// none is over threshold; the bonds broken and the energy they held go
    /// into `iv`. `fresh`: the step's first round is to come (else the state
    /// is at the start of a later round, as a pause left it). `pause` is
    /// asked at the start of every later round, `stop` during the
    /// relaxations (see [`Rounds`]).
    pub(super) fn relax_and_break(
        &mut self,
        iv: &mut Interval,
        fresh: bool,
        pause: &mut dyn FnMut() -> bool,
        stop: &mut dyn FnMut() -> bool,
    ) -> Rounds {
        let mut first = fresh;
        loop {
            if !first && pause() {
                return Rounds::Paused;
            }
            let round_start = (!first).then(|| self.state.clone());
            let Some(r) = self.relax(stop) else {
                return self.stopped(round_start);
            };
            first = false;
            if !r.converged {
                self.unconverged += 1;
            }
            let mut candidates = Vec::new();
            integrate::over_threshold(&self.net, &self.state, self.dynamics.break_length, &mut candidates);
            let now = crate::breaking::select(
                &mut self.net,
                &mut candidates,
                self.dynamics.rule,
                &mut Default::default(),
            );
            if now.is_empty() {
                return Rounds::Done;
            }
            let (now, e) = crate::breaking::ids_and_energy(&self.net, &now, &self.dynamics.spring);
            iv.flows.breaking += e;
            for &b in &now {
                self.breaks.push(BreakEvent {
                    bond: b,
                    md_step: self.state.step,
                    strain: self.strain,
                });
            }
            iv.broken += now.len();
            self.kernel.sync_bonds(&self.net);
        }
    }

    /// One relaxation by the loading's minimiser; `None` when `stop` said yes.
    fn relax(&mut self, stop: &mut dyn FnMut() -> bool) -> Option<crate::quasistatic::Relaxed> {
        use crate::quasistatic::{newton, relax_until, Fire, Minimiser};
        let fire = Fire {
            force_tol: FORCE_TOL,
            ..Default::default()
        };
        let spring = &self.dynamics.spring;
        if self.loading.minimiser == Minimiser::Newton {
            if !self.newton.as_ref().is_some_and(|n| n.covers(&self.net)) {
                self.newton = newton::Newton::new(&self.net);
            }
            // No mobile atom, or faer could not analyse the Hessian (out of
            // memory): FIRE needs no matrix.
            if let Some(n) = self.newton.as_mut() {
                let settings = newton::NewtonSettings {
                    force_tol: FORCE_TOL,
                    max_iter: NEWTON_ITERATIONS,
                    patches: true,
                };
                let r = n.relax_until(&self.net, &mut self.state, spring, &settings, stop)?;
                if r.converged {
                    return Some(r);
                }
                // Near-floppy parts (a chain of bonds at no tension, buckling)
                // leave Newton's quadratic model poor: FIRE finishes from where it stopped.
            }
        }
        relax_until(&self.net, &mut self.state, spring, &fire, stop)
    }

    /// A relaxation stopped: the first round's abandons the step; a later
    /// round's goes back to that round's start, `round_start`, and pauses there.
    fn stopped(&mut self, round_start: Option<crate::integrate::State>) -> Rounds {
        match round_start {
            Some(s) => {
                self.state = s;
                Rounds::Paused
            }
            None => Rounds::Abandoned,
        }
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
