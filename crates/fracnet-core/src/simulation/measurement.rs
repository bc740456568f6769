//! The measurement at the end of a strain step: the forces, the full-step
//! velocities and the sample of that integer time, and the energy ledger of
//! the row.

use super::Simulation;
use crate::integrate::{self, EnergyFlows, Sample};
use crate::lattice::role;
use crate::measure::{self, Row};
use crate::protocol::Solver;

impl Simulation {
    /// Forces at the current positions, full-step velocities written into the
    /// state, and the sample of this integer time; the half kick's exchanged
    /// energy is added to `flows`.
    pub(super) fn measure_now(&mut self, flows: &mut EnergyFlows) -> Sample {
        integrate::spring_forces(
            &self.net,
            &self.state,
            &self.dynamics.spring,
            &mut self.fx,
            &mut self.fy,
        );
        let (top_force, bottom_force) = measure::clamp_reactions(&self.net, &self.fy);
        let mut sample = Sample {
            kinetic_energy: 0.0,
            top_force,
            bottom_force,
        };
        if self.loading.solver == Solver::QuasiStatic {
            // At rest by construction: the minimiser leaves zero velocities.
            return sample;
        }
        let (dt, gamma) = (self.dynamics.dt, self.dynamics.gamma);
        let s = &mut self.state;
        for a in 0..self.net.atoms() {
            let f = self.net.flags[a];
            if f & role::FROZEN != 0 {
                continue;
            }
            let (mut fx, mut fy) = (self.fx[a], self.fy[a]);
            let (mut lx, mut ly) = (0.0, 0.0);
            if let Some(l) = &self.dynamics.langevin {
                let amp = l.amplitude(dt);
                [lx, ly] = l.force(amp, [s.vx[a], s.vy[a]], s.step, a, 2);
                fx += lx;
                fy += ly;
            }
            let g = integrate::damping_of(f, gamma);
            let (ox, oy) = (s.vx[a], s.vy[a]);
            s.vx[a] = integrate::kicked(ox, fx, g, 0.5 * dt);
            s.vy[a] = integrate::kicked(oy, fy, g, 0.5 * dt);
            // As in the kernels (see `EnergyFlows`), over this half kick.
            let (mx, my) = (0.5 * (ox + s.vx[a]), 0.5 * (oy + s.vy[a]));
            flows.damping += 0.5 * dt * g * (ox * mx + oy * my);
            flows.thermostat -= 0.5 * dt * (lx * mx + ly * my);
        }
        sample.kinetic_energy = s.kinetic_energy();
        sample
    }

    /// `row` with the energy ledger now (its kinetic energy just measured).
    pub(super) fn with_ledger(&self, row: Row) -> Row {
        let f = &self.flows;
        let elastic = integrate::potential_energy(&self.net, &self.state, &self.dynamics.spring);
        let kinetic = row.kinetic_energy;
        if !self.ledger_known {
            let nan = f64::NAN;
            return Row {
                work_clamps: nan,
                energy_elastic: elastic,
                energy_kinetic: kinetic,
                lost_damping: nan,
                lost_thermostat: nan,
                lost_breaking: nan,
                energy_balance: nan,
                ..row
            };
        }
        Row {
            work_clamps: f.clamp_work,
            energy_elastic: elastic,
            energy_kinetic: kinetic,
            lost_damping: f.damping,
            lost_thermostat: f.thermostat,
            lost_breaking: f.breaking,
            energy_balance: self.energy_start + f.clamp_work
                - f.damping
                - f.thermostat
                - f.breaking
                - elastic
                - kinetic,
            ..row
        }
    }
}
