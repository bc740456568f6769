//! The reference kernel: any network given as a list of bonds, in three
//! plain f64 passes per step on one thread (forces bond by bond in id order,
//! kick and drift atom by atom, the breaking check), the model as written,
//! which the lattice and network kernels are tested against
//! (`dynamics.kernel = "reference"`).

use super::{
    damping_of, kicked, mean_velocity, spring_forces, Dynamics, EnergyFlows, Kernel, Sample, State, StepReport,
};
use crate::breaking::{self, Candidate};
use crate::lattice::{role, Network};

/// Leap-frog over the bond list, plainly.
#[derive(Clone, Debug)]
pub struct ReferenceKernel {
    fx: Vec<f64>,
    fy: Vec<f64>,
    candidates: Vec<Candidate>,
    scratch: breaking::Scratch,
}

impl ReferenceKernel {
    /// A kernel with work space for `net`.
    pub fn new(net: &Network) -> Self {
        ReferenceKernel {
            fx: vec![0.0; net.atoms()],
            fy: vec![0.0; net.atoms()],
            candidates: Vec::new(),
            scratch: breaking::Scratch::default(),
        }
    }
}

impl Kernel for ReferenceKernel {
    fn step(&mut self, net: &mut Network, s: &mut State, d: &Dynamics, kick: f64, want_sample: bool) -> StepReport {
        spring_forces(net, s, &d.spring, &mut self.fx, &mut self.fy);
        let dt = d.dt;
        let mut ke = 0.0;
        let mut flows = EnergyFlows::default();
        let amp = d.langevin.map(|l| l.amplitude(dt)).unwrap_or(0.0);
        for a in 0..net.atoms() {
            let flags = net.flags[a];
            if flags & role::FROZEN != 0 {
                let v = if flags & role::CLAMP_BOTTOM != 0 {
                    d.clamp_velocity[0]
                } else if flags & role::CLAMP_TOP != 0 {
                    d.clamp_velocity[1]
                } else {
                    0.0
                };
                if v != 0.0 {
                    // The trapezoid rule over the ramp: the first step (a half kick) weighs half.
                    flows.clamp_work -= self.fy[a] * v * kick;
                    s.uy[a] += dt * v;
                }
                continue;
            }
            let (mut fx, mut fy) = (self.fx[a], self.fy[a]);
            let (vx, vy) = (s.vx[a], s.vy[a]);
            let g = damping_of(flags, d.gamma);
            let mean = |fx: f64, fy: f64| (mean_velocity(vx, fx, g, kick), mean_velocity(vy, fy, g, kick));
            if let Some(l) = &d.langevin {
                let [lx, ly] = l.force(amp, [vx, vy], s.step, a, 0);
                fx += lx;
                fy += ly;
                let (mx, my) = mean(fx, fy);
                flows.thermostat -= kick * (lx * mx + ly * my);
            }
            if g != 0.0 {
                let (mx, my) = mean(fx, fy);
                flows.damping += kick * g * (vx * mx + vy * my);
            }
            if want_sample {
                let (wx, wy) = (kicked(vx, fx, g, 0.5 * dt), kicked(vy, fy, g, 0.5 * dt));
                ke += wx * wx + wy * wy;
            }
            let (nvx, nvy) = (kicked(vx, fx, g, kick), kicked(vy, fy, g, kick));
            s.vx[a] = nvx;
            s.vy[a] = nvy;
            s.ux[a] += dt * nvx;
            s.uy[a] += dt * nvy;
        }
        let sample = want_sample.then(|| {
            let (top_force, bottom_force) = crate::measure::clamp_reactions(net, &self.fy);
            Sample {
                kinetic_energy: 0.5 * ke,
                top_force,
                bottom_force,
            }
        });
        s.step += 1;
        super::over_threshold(net, s, d.break_length, &mut self.candidates);
        let broken = breaking::select(net, &mut self.candidates, d.rule, &mut self.scratch);
        let (broken, energy) = breaking::ids_and_energy(net, &broken, &d.spring);
        flows.breaking = energy;
        StepReport { broken, sample, flows }
    }

    fn sync_bonds(&mut self, _net: &Network) {}

    fn name(&self) -> &'static str {
        "reference"
    }
}
