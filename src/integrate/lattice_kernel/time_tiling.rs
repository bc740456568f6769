//! Time tiling: several leap-frog steps in one sweep of memory.
//!
//! A step sweeps the columns from left to right, and the update of column c
//! reads only columns c and c + 1 (its forward bonds) and the forces its
//! left neighbour's bonds left behind (see the parent module). So step k + 1
//! may sweep column c as soon as step k has moved column c + 1: `depth`
//! steps run as a wavefront, step k at column p - k at stage p, and each
//! column meets all of them while it is in cache. The state streams through
//! memory once per `depth` steps instead of once per step.
//!
//! Every step does the same operations in the same order as in a plain
//! sweep, so the results are the same to the bit (tested). A bond that step
//! k breaks (rule `all`: found in its force pass) is marked dead at the end
//! of the stage, before step k + 1 reaches it at the next stage.
//!
//! Used for rule `all` on one strip of a lattice that is not periodic in x;
//! the other cases step one sweep at a time.

use super::{apply_breaks, Cols, LatticeKernel, Worker};
use crate::breaking::BreakRule;
use crate::integrate::{Dynamics, State, StepReport};
use crate::lattice::Network;

/// One step of a tile.
#[derive(Clone, Copy, Debug)]
pub(super) struct Plan {
    /// Kick of the step (dt, or dt/2 after a measurement).
    pub kick: f64,
    /// Whether the step reports its kinetic energy.
    pub want_ke: bool,
}

impl LatticeKernel {
    /// Whether [`Self::tile`] applies to runs under `d`.
    pub(super) fn tiles(&self, d: &Dynamics) -> bool {
        self.depth > 1 && d.rule == BreakRule::All && !self.t.lat.periodic_x && self.workers.len() == 1
    }

    /// Runs the steps `plans` (at most a few dozen) in one wavefront sweep;
    /// one report per step.
    pub(super) fn tile(&mut self, net: &mut Network, s: &mut State, d: &Dynamics, plans: &[Plan]) -> Vec<StepReport> {
        let (nx, ny) = (self.t.lat.nx, self.t.lat.ny);
        let depth = plans.len();
        while self.levels.len() < depth {
            self.levels.push(Worker::new(ny));
        }
        self.level_ke.resize(depth, Vec::new());
        for (w, ke) in self.levels.iter_mut().zip(&mut self.level_ke).take(depth) {
            for v in w.fnext.iter_mut() {
                v.fill(0.0);
            }
            w.candidates.clear();
            ke.resize(nx, 0.0);
        }
        let mut applied = vec![0; depth];
        let step0 = s.step;
        for p in 0..nx + depth - 1 {
            let mut cols = Cols {
                c0: 0,
                c1: nx,
                ny,
                ux: &mut s.ux,
                uy: &mut s.uy,
                vx: &mut s.vx,
                vy: &mut s.vy,
                left: None,
                right: None,
            };
            for (k, (w, plan)) in self.levels.iter_mut().zip(plans).enumerate().take(p + 1) {
                let c = p - k;
                if c >= nx {
                    continue;
                }
                let fused = d.rule == BreakRule::All && plan.kick == d.dt;
                let ctx = self.t.ctx(d, plan.kick, plan.want_ke, step0 + k as u64, fused, false);
                self.level_ke[k][c] = w.column_step(&ctx, &mut cols, c);
            }
            // Bonds broken at this stage: dead before the next step meets them.
            for (w, done) in self.levels.iter().zip(applied.iter_mut()) {
                for cand in &w.candidates[*done..] {
                    self.t.alive[cand.bond as usize % 3][cand.bond as usize / 3] = 0;
                }
                *done = w.candidates.len();
            }
        }
        let mut reports = Vec::with_capacity(depth);
        for (k, plan) in plans.iter().enumerate() {
            self.candidates.append(&mut self.levels[k].candidates);
            let broken = apply_breaks(&mut self.t.alive, net, &mut self.candidates, d, &mut self.scratch);
            let ke = self.level_ke[k].iter().sum::<f64>();
            reports.push(StepReport {
                broken,
                kinetic_energy: plan.want_ke.then_some(0.5 * ke),
            });
        }
        s.step += depth as u64;
        reports
    }
}
