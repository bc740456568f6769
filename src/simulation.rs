//! The strain test: build the network, then strain step after strain step,
//! run the dynamics and measure.
//!
//! One strain step, as the LAMMPS deck does it with one `run N` per step:
//!
//! 1. the strain rises by `de` ([`crate::protocol::apply_strain`]);
//! 2. N leap-frog steps; the first one starts from the full-step velocity of
//!    the last measurement with a half kick (LAMMPS's `setup` + velocity
//!    Verlet across two `run` commands), the kinetic energy is averaged over
//!    the last `ke_window` of them;
//! 3. measurement at the integer step: forces, full-step velocities
//!    `v = v(t - dt/2) + dt/2 (F - gamma v(t - dt/2))`, reactions, kinetic
//!    energy, and whether the clamps are still joined.

use crate::config::{Config, KernelChoice, Solver};
use crate::error::{Error, Result};
use crate::failure::{self, FitRange, Outcome};
use crate::integrate::{self, bond_list::BondListKernel, Dynamics, Kernel, Langevin, Sample, State};
use crate::lattice::{notch, porosity, role, Network, Triangular};
use crate::measure::{self, Row};
use crate::{bond::Harmonic, connectivity, protocol, units};
use std::time::Instant;

/// A bond that broke, when and where.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BreakEvent {
    /// Bond slot id.
    pub bond: u32,
    /// MD step of the check that broke it.
    pub md_step: u64,
    /// Strain at that time.
    pub strain: f64,
}

/// Builds the network a configuration describes: the lattice (or the data
/// file), then the porosity, then the notch.
pub fn build_network(cfg: &Config) -> Result<Network> {
    let l = &cfg.lattice;
    let mut net = match &l.file {
        Some(path) => crate::lammps::data::read(path)?,
        None => {
            let lat = Triangular {
                nx: l.nx,
                ny: l.ny,
                periodic_x: l.periodic_x,
            };
            let mut net = lat.build(l.damped_columns);
            lat.damp_rows(&mut net, l.damped_rows);
            net
        }
    };
    porosity::apply(&mut net, l.porosity, cfg.seed);
    if let (Some(lat), None) = (net.lattice, &l.file) {
        notch::carve(&mut net, &lat, l.notch);
    }
    Ok(net)
}

/// The dynamics a configuration describes, for a network of `mobile` atoms.
pub fn dynamics(cfg: &Config, mobile: usize) -> Dynamics {
    let d = &cfg.dynamics;
    let eps_c = units::breaking_energy(d.alpha, d.break_length);
    Dynamics {
        dt: d.dt,
        gamma: d.gamma,
        spring: Harmonic { alpha: d.alpha },
        break_length: d.break_length,
        rule: d.breaking,
        langevin: cfg.thermostat.t_star.map(|t| Langevin {
            kt: t * eps_c / mobile.max(1) as f64,
            damp: cfg.thermostat.damp,
            seed: cfg.seed,
        }),
        clamp_velocity: [0.0, 0.0],
    }
}

/// A strain test in progress.
pub struct Simulation {
    /// The configuration it runs.
    pub config: Config,
    /// The network, with the bond states as they are now.
    pub net: Network,
    /// Positions and velocities.
    pub state: State,
    /// The dynamics.
    pub dynamics: Dynamics,
    kernel: Box<dyn Kernel>,
    weights: Vec<f64>,
    fx: Vec<f64>,
    fy: Vec<f64>,
    strain_step: usize,
    strain: f64,
    broken_total: usize,
    connected: bool,
    /// Every bond broken so far, in order.
    pub breaks: Vec<BreakEvent>,
    /// The measurements so far.
    pub rows: Vec<Row>,
    started: Instant,
}

impl Simulation {
    /// Validates `cfg` and builds the network, the state and the kernel.
    pub fn new(cfg: &Config) -> Result<Self> {
        cfg.validate()?;
        let net = build_network(cfg)?;
        Self::with_network(cfg, net)
    }

    /// A simulation of a given network (the lattice part of `cfg` is ignored).
    pub fn with_network(cfg: &Config, net: Network) -> Result<Self> {
        cfg.validate()?;
        let kernel: Box<dyn Kernel> = match cfg.dynamics.kernel {
            KernelChoice::Auto => integrate::best_kernel(
                &net,
                cfg.dynamics.threads,
                cfg.dynamics.precision,
                cfg.dynamics.time_tile,
            ),
            KernelChoice::BondList => Box::new(BondListKernel::new(&net)),
            KernelChoice::Lattice => crate::integrate::lattice_kernel::build(
                &net,
                cfg.dynamics.threads,
                cfg.dynamics.precision,
                cfg.dynamics.time_tile,
            )
            .ok_or_else(|| {
                Error::invalid(
                    "dynamics.kernel",
                    "lattice",
                    "the network is not a plain triangular lattice; use \"auto\" or \"bond-list\"",
                )
            })?,
        };
        let mobile = net.flags.iter().filter(|&&f| f & role::FROZEN == 0).count();
        let n = net.atoms();
        Ok(Simulation {
            dynamics: dynamics(cfg, mobile),
            config: cfg.clone(),
            state: State::at_rest(n),
            weights: protocol::strain_weights(&net),
            kernel,
            fx: vec![0.0; n],
            fy: vec![0.0; n],
            strain_step: 0,
            strain: 0.0,
            broken_total: 0,
            connected: true,
            breaks: Vec::new(),
            rows: Vec::new(),
            started: Instant::now(),
            net,
        })
    }

    /// Arithmetic of the kernel's force factor.
    pub fn kernel_precision(&self) -> crate::integrate::Precision {
        self.kernel.precision()
    }

    /// Steps the kernel advances per sweep of memory.
    pub fn kernel_time_tile(&self) -> usize {
        self.kernel.time_tile(&self.dynamics)
    }

    /// Threads the kernel runs on.
    pub fn kernel_threads(&self) -> usize {
        self.kernel.threads()
    }

    /// Name of the kernel in use.
    pub fn kernel_name(&self) -> &'static str {
        self.kernel.name()
    }

    /// Current strain.
    pub fn strain(&self) -> f64 {
        self.strain
    }

    /// eps_c, the energy that breaks one bond.
    pub fn breaking_energy(&self) -> f64 {
        units::breaking_energy(self.dynamics.spring.alpha, self.dynamics.break_length)
    }

    /// Whether the test is over: the sample has failed (see
    /// [`failure::failure_row`]), or the maximum strain is reached.
    pub fn finished(&self) -> bool {
        failure::failure_row(&self.rows, self.config.strain.stop_stress_fraction).is_some()
            || self.strain >= self.config.strain.max_strain - 1e-12
    }

    /// Runs `n` MD steps; `kick_first` gives the first one a half kick (the
    /// velocities are then full-step ones). Returns (bonds broken, sum and
    /// count of the samples at the integer steps k >= `sample_from`).
    fn advance(&mut self, n: u64, kick_first: bool, sample_from: u64) -> (usize, Sample, usize) {
        let a = self.kernel.advance(
            &mut self.net,
            &mut self.state,
            &self.dynamics,
            n,
            kick_first,
            sample_from,
        );
        for &(md_step, bond) in &a.breaks {
            self.breaks.push(BreakEvent {
                bond,
                md_step,
                strain: self.strain,
            });
        }
        (a.breaks.len(), a.sample_sum, a.samples)
    }

    /// The static limit of a strain step: relax to the energy minimum, break
    /// the bonds over threshold (by the breaking rule), relax again, until
    /// none is over threshold. Returns the bonds broken.
    fn relax_and_break(&mut self) -> usize {
        let fire = crate::quasistatic::Fire {
            force_tol: 1e-9,
            ..Default::default()
        };
        let lim2 = self.dynamics.break_length * self.dynamics.break_length;
        let mut broken = 0;
        loop {
            crate::quasistatic::relax(&self.net, &mut self.state, &self.dynamics.spring, &fire);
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
        broken
    }

    /// The breaking check of the current positions, if the kernel left it to
    /// the next step; returns how many bonds broke.
    fn pending_check(&mut self) -> usize {
        let broken = self.kernel.check_pending(&mut self.net, &self.state, &self.dynamics);
        for &b in &broken {
            self.breaks.push(BreakEvent {
                bond: b,
                md_step: self.state.step,
                strain: self.strain,
            });
        }
        broken.len()
    }

    /// Forces at the current positions, full-step velocities written into the
    /// state, and the sample of this integer time.
    fn measure_now(&mut self) -> Sample {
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
        if self.config.dynamics.solver == Solver::QuasiStatic {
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
            if let Some(l) = &self.dynamics.langevin {
                let amp = l.amplitude(dt);
                fx += -s.vx[a] / l.damp + amp * l.noise(s.step, a, 2);
                fy += -s.vy[a] / l.damp + amp * l.noise(s.step, a, 3);
            }
            let g = integrate::damping_of(f, gamma);
            s.vx[a] += 0.5 * dt * (fx - g * s.vx[a]);
            s.vy[a] += 0.5 * dt * (fy - g * s.vy[a]);
        }
        sample.kinetic_energy = s.kinetic_energy();
        sample
    }

    /// One strain step: increase the strain, run N steps, measure. Returns the row.
    pub fn strain_step(&mut self) -> Row {
        self.strain_step_traced(&[]).0
    }

    /// [`Self::strain_step`], also returning the kinetic energy at the MD
    /// steps `trace` (offsets from the strain increase, each in 2..N - window;
    /// others are skipped) as (offset, kinetic energy) pairs. The trace
    /// changes no bit of the run: it only splits the N steps into runs.
    pub fn strain_step_traced(&mut self, trace: &[u64]) -> (Row, Vec<(u64, f64)>) {
        let cfg = &self.config.strain;
        let (n, de, mode, window) = (cfg.steps_between, cfg.increment, cfg.mode, cfg.ke_window);
        self.strain_step += 1;
        let new_strain = self.strain_step as f64 * de;
        if self.config.strain.ramp {
            // The clamps move by dt v each step: the whole increment over the N steps.
            let dy = (new_strain - self.strain) * self.net.height / (n as f64 * self.dynamics.dt);
            self.dynamics.clamp_velocity = match mode {
                protocol::StrainMode::Top => [0.0, dy],
                _ => [-0.5 * dy, 0.5 * dy],
            };
        } else {
            protocol::apply_strain(
                &self.net,
                &mut self.state,
                mode,
                new_strain - self.strain,
                &self.weights,
            );
        }
        self.strain = new_strain;
        // Integer steps k = n - w + 1 .. n are averaged; the last one is the measurement.
        let w = ((window * n as f64).ceil() as u64).clamp(1, n);
        let mut traced = Vec::new();
        let (broken, sum, count) = match self.config.dynamics.solver {
            Solver::Md => {
                let (mut broken, mut at) = (0, 0);
                for &t in trace.iter().filter(|&&t| t >= 2 && t + w < n) {
                    if t <= at {
                        continue;
                    }
                    // This run's last step starts at offset t: its sample is the kinetic energy there.
                    let len = t + 1 - at;
                    let (b, s, _) = self.advance(len, at == 0, len - 1);
                    broken += b;
                    traced.push((t, s.kinetic_energy));
                    at = t + 1;
                }
                let (b, s, c) = self.advance(n - at, at == 0, (n - w + 1) - at);
                self.dynamics.clamp_velocity = [0.0, 0.0];
                (broken + b + self.pending_check(), s, c)
            }
            Solver::QuasiStatic => (self.relax_and_break(), Sample::default(), 0),
        };
        let now = self.measure_now();
        self.connected = connectivity::spans(&self.net);
        self.broken_total += broken;
        let eps_c = self.breaking_energy();
        let mut total = sum;
        total += now;
        let mean = total.scaled((count + 1) as f64);
        let (st, sb, ss) = measure::stresses(now.top_force, now.bottom_force, self.net.length);
        let (st_mean, sb_mean, ss_mean) = measure::stresses(mean.top_force, mean.bottom_force, self.net.length);
        let row = Row {
            strain_step: self.strain_step,
            md_step: self.state.step,
            strain: self.strain,
            stress_top: st,
            stress_bottom: sb,
            stress_sum: ss,
            stress_top_mean: st_mean,
            stress_bottom_mean: sb_mean,
            stress_sum_mean: ss_mean,
            kinetic_energy: now.kinetic_energy,
            t_star: now.kinetic_energy / eps_c,
            kinetic_energy_mean: mean.kinetic_energy,
            t_star_mean: mean.kinetic_energy / eps_c,
            broken_total: self.broken_total,
            broken_step: broken,
            connected: self.connected,
            wall_seconds: self.started.elapsed().as_secs_f64(),
        };
        self.rows.push(row.clone());
        (row, traced)
    }

    /// Runs strain steps until [`Self::finished`], calling `on_row` after each.
    pub fn run_to_end(&mut self, mut on_row: impl FnMut(&Row)) -> Vec<Row> {
        while !self.finished() {
            let row = self.strain_step();
            on_row(&row);
        }
        self.rows.clone()
    }

    /// The outcome of the rows so far.
    pub fn outcome(&self) -> Option<Outcome> {
        let m = &self.config.measure;
        failure::outcome(
            &self.rows,
            FitRange {
                start: m.fit_start,
                end: m.fit_end,
                fraction_of_peak: m.fit_fraction,
            },
            self.config.strain.stop_stress_fraction,
            self.config.strain.max_strain,
        )
    }

    /// Runs `n` MD steps at the current strain with no measurement, for
    /// timings (a first step right after a measurement takes the full-step
    /// velocities for half-step ones, which a timing does not mind).
    pub fn advance_plain(&mut self, n: u64) {
        self.advance(n, false, n);
    }
}
