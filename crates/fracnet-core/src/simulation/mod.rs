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

use crate::error::{Error, Result};
use crate::failure::{self, FitRange, Outcome};
use crate::integrate::{
    self, reference::ReferenceKernel, Dynamics, EnergyFlows, Kernel, KernelChoice, KernelSpec, Sample, State,
};
use crate::lattice::Network;
use crate::measure::{self, Row};
use crate::protocol::{Loading, Solver};
use crate::{connectivity, protocol, units};
use std::time::Instant;

mod measurement;
mod progress;
mod quasi_static_step;
pub mod run_loop;
mod setup;

pub use progress::{Interval, Progress};
pub use setup::{check_loading, check_stability};

/// A bond that broke, when and where.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BreakEvent {
    /// Bond slot id.
    pub bond: u32,
    /// MD step of the positions whose check broke it (the bond was longer
    /// than d* there).
    pub md_step: u64,
    /// Strain at that time.
    pub strain: f64,
}

/// The most MD steps of one run of the kernel within a strain step (a few
/// seconds on the paper lattice); its `pause` is asked more often, after
/// about [`PAUSE_SECONDS`] of steps (see [`Simulation::strain_step_paused`]).
pub const PIECE: u64 = 10_000;

/// The samples of a run of steps from integer time `a` of an interval of
/// `n` steps, inside its averaging window: the times g >= a with n - g a
/// multiple of `every` (counted back from the measurement at n, as LAMMPS's
/// `fix ave/time every ...` does), as steps of that run.
fn window_sampling(a: u64, n: u64, every: u64) -> integrate::Sampling {
    let first = n - (n - a) / every * every;
    integrate::Sampling { from: first - a, every }
}

/// A strain test in progress.
pub struct Simulation {
    /// How the sample is pulled.
    loading: Loading,
    /// The network, with the bond states as they are now.
    net: Network,
    /// Positions and velocities.
    state: State,
    /// The dynamics.
    dynamics: Dynamics,
    kernel: Box<dyn Kernel>,
    weights: Vec<f64>,
    fx: Vec<f64>,
    fy: Vec<f64>,
    strain_step: usize,
    strain: f64,
    broken_total: usize,
    connected: bool,
    /// Every bond broken so far, in order.
    breaks: Vec<BreakEvent>,
    /// The measurements so far.
    rows: Vec<Row>,
    /// The strain step in progress, when paused inside one.
    interval: Option<Interval>,
    /// Energy minimisations (quasi-static solver) that stopped before the force tolerance.
    unconverged: usize,
    /// The Newton minimiser's Hessian pattern and analysis, made at the first quasi-static step.
    newton: Option<crate::quasistatic::newton::Newton>,
    /// Energy exchanged up to the last measurement (the ledger's terms).
    flows: EnergyFlows,
    /// Elastic plus kinetic energy at the start.
    energy_start: f64,
    /// Whether `flows` holds the whole run (not after a resume from a
    /// checkpoint that did not keep them).
    ledger_known: bool,
    started: Instant,
    /// MD steps between two asks of a strain step's `pause` (see
    /// [`PAUSE_SECONDS`]), from the pace measured so far; where a run of steps
    /// is cut changes no bit.
    pause_chunk: u64,
    /// Whether `pause_chunk` was fixed by [`Simulation::fix_pause_chunk`].
    pause_chunk_fixed: bool,
    /// Where the MD steps done so far are told ([`Simulation::report_progress`]).
    progress: Option<std::sync::Arc<std::sync::atomic::AtomicU64>>,
}

/// Wall-clock seconds of MD between two asks of a strain step's `pause`
/// (Ctrl-C, a checkpoint due): whatever the kernel's speed, a signal is seen
/// within about this long.
pub const PAUSE_SECONDS: f64 = 0.2;

impl Simulation {
    /// A strain test of `net` (at rest, unstrained) under `dynamics` and
    /// `loading`, on the kernel `kernel` asks for. Refuses a time step past
    /// the stability limit ([`check_stability`]) and a loading that cannot
    /// measure anything ([`check_loading`]).
    pub fn new(net: Network, dynamics: Dynamics, loading: Loading, kernel: KernelSpec) -> Result<Self> {
        let KernelSpec {
            choice,
            threads,
            precision,
            time_tile,
            simd,
        } = kernel;
        let kernel: Box<dyn Kernel> = match choice {
            KernelChoice::Auto => integrate::best_kernel(&net, threads, precision, time_tile, simd),
            KernelChoice::Reference => Box::new(ReferenceKernel::new(&net)),
            KernelChoice::Network => integrate::network_kernel::build(&net, threads, precision, simd),
            KernelChoice::Lattice => integrate::lattice_kernel::build(&net, threads, precision, time_tile, simd)
                .ok_or_else(|| {
                    Error::invalid(
                        "dynamics.kernel",
                        "lattice",
                        "the network is not a plain triangular lattice; use \"auto\" or \"network\"",
                    )
                })?,
        };
        check_stability(&net, &dynamics, loading.solver)?;
        check_loading(&net, &loading, dynamics.break_length)?;
        let n = net.atoms();
        let state = State::at_rest(n);
        let energy_start = integrate::potential_energy(&net, &state, &dynamics.spring);
        Ok(Simulation {
            dynamics,
            loading,
            state,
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
            interval: None,
            unconverged: 0,
            newton: None,
            flows: EnergyFlows::default(),
            energy_start,
            ledger_known: true,
            started: Instant::now(),
            pause_chunk: 1,
            pause_chunk_fixed: false,
            progress: None,
            net,
        })
    }

    /// The network, with the bond states as they are now.
    pub fn net(&self) -> &Network {
        &self.net
    }

    /// Positions and velocities now.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The dynamics' parameters.
    pub fn dynamics(&self) -> &Dynamics {
        &self.dynamics
    }

    /// The loading.
    pub fn loading(&self) -> &Loading {
        &self.loading
    }

    /// Every bond broken so far, in order.
    pub fn breaks(&self) -> &[BreakEvent] {
        &self.breaks
    }

    /// The measurements so far.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// Energy minimisations (quasi-static solver) that stopped before the
    /// force tolerance, so far.
    pub fn unconverged(&self) -> usize {
        self.unconverged
    }

    /// Arithmetic of the kernel's force factor.
    pub fn kernel_precision(&self) -> crate::integrate::Precision {
        self.kernel.precision()
    }

    /// Steps the kernel advances per sweep of memory.
    pub fn kernel_time_tile(&self) -> usize {
        self.kernel.time_tile(&self.dynamics)
    }

    /// Starts (from zero) or stops timing the kernel's phases (see [`crate::integrate::PhaseTimes`]).
    pub fn time_phases(&mut self, on: bool) {
        self.kernel.time_phases(on);
    }

    /// The kernel's phase times since [`Self::time_phases`], if it ran time tiles.
    pub fn phase_times(&self) -> Option<crate::integrate::PhaseTimes> {
        self.kernel.phase_times()
    }

    /// Threads the kernel runs on.
    pub fn kernel_threads(&self) -> usize {
        self.kernel.threads()
    }

    /// Name of the kernel in use.
    pub fn kernel_name(&self) -> &'static str {
        self.kernel.name()
    }

    /// The vector instructions the kernel runs on.
    pub fn kernel_simd(&self) -> crate::integrate::SimdPath {
        self.kernel.simd()
    }

    /// Current strain.
    pub fn strain(&self) -> f64 {
        self.strain
    }

    /// eps_c, the energy that breaks one bond.
    pub fn breaking_energy(&self) -> f64 {
        units::breaking_energy(self.dynamics.spring.alpha, self.dynamics.break_length)
    }

    /// Whether the test is over: no strain step is in progress, and the
    /// sample has failed (see [`failure::failure_row`]) or the maximum strain
    /// is reached.
    pub fn finished(&self) -> bool {
        self.interval.is_none()
            && (failure::failure_row(&self.rows, self.loading.stop_stress_fraction).is_some()
                || self.strain_step >= self.loading.strain_steps)
    }

    /// Runs `n` MD steps; `kick_first` gives the first one a half kick (the
    /// velocities are then full-step ones). The samples at the integer steps
    /// that `sampling` takes are added to (`sum`, `count`) in step order, the
    /// energy exchanged to `flows`. Returns the bonds broken.
    fn advance(
        &mut self,
        n: u64,
        kick_first: bool,
        sampling: integrate::Sampling,
        (sum, count): (&mut Sample, &mut usize),
        flows: &mut EnergyFlows,
    ) -> usize {
        let mut a = integrate::Advance {
            breaks: Vec::new(),
            sample_sum: *sum,
            samples: *count,
            flows: *flows,
        };
        self.kernel.advance(
            &mut self.net,
            &mut self.state,
            &self.dynamics,
            n,
            kick_first,
            sampling,
            &mut a,
        );
        (*sum, *count, *flows) = (a.sample_sum, a.samples, a.flows);
        for &(md_step, bond) in &a.breaks {
            self.breaks.push(BreakEvent {
                bond,
                md_step,
                strain: self.strain,
            });
        }
        a.breaks.len()
    }

    /// The breaking check of the current positions, if the kernel left it to
    /// the next step; returns how many bonds broke and the energy they held.
    fn pending_check(&mut self) -> (usize, f64) {
        let report = self.kernel.check_pending(&mut self.net, &self.state, &self.dynamics);
        for &b in &report.broken {
            self.breaks.push(BreakEvent {
                bond: b,
                md_step: self.state.step,
                strain: self.strain,
            });
        }
        (report.broken.len(), report.flows.breaking)
    }

    /// One strain step: increase the strain, run N steps, measure. Returns
    /// the row, or [`Error::BlowUp`] when the measurement is not finite.
    pub fn strain_step(&mut self) -> Result<Row> {
        Ok(self.strain_step_traced(&[])?.0)
    }

    /// [`Self::strain_step`], also returning the kinetic energy at the MD
    /// steps `trace` (offsets from the strain increase, each in 2..N - window;
    /// others are skipped) as (offset, kinetic energy) pairs. The trace
    /// changes no bit of the run: it only splits the N steps into runs.
    pub fn strain_step_traced(&mut self, trace: &[u64]) -> Result<(Row, Vec<(u64, f64)>)> {
        let mut traced = Vec::new();
        let row = self.strain_step_paused(trace, &mut traced, &mut || false)?;
        Ok((row.expect("a strain step that is never paused ends"), traced))
    }

    /// Runs a strain step, or goes on with the one in progress (see
    /// [`Progress::interval`]). `pause` is asked every [`PIECE`] MD steps;
    /// when it says yes the step stops there and `None` comes back: the
    /// simulation can then be saved ([`Self::progress`]) and the step
    /// continued by calling this again, to the same bits. Traced kinetic
    /// energies (see [`Self::strain_step_traced`]) are appended to `traced`.
    pub fn strain_step_paused(
        &mut self,
        trace: &[u64],
        traced: &mut Vec<(u64, f64)>,
        pause: &mut dyn FnMut() -> bool,
    ) -> Result<Option<Row>> {
        self.strain_step_interruptible(trace, traced, pause, &mut || false)
    }

    /// [`Self::strain_step_paused`], with `stop` asked during the quasi-static
    /// solver's minimisations (every [`STOP_EVERY`](crate::quasistatic::STOP_EVERY)
    /// FIRE iterations, every Newton iteration), which have no point to pause
    /// at and go on from to the same bits: when it says yes in the step's
    /// first minimisation the strain step is abandoned and the simulation put
    /// back where the step began; in a later one (the rounds of breaks and
    /// relaxations of an avalanche) it goes back to that round's start and
    /// pauses there. Either way `None` comes back; saved then, the run
    /// resumes to the bits of a run never stopped. Between two rounds the
    /// quasi-static step asks `pause`, as the MD asks it between pieces.
    pub fn strain_step_interruptible(
        &mut self,
        trace: &[u64],
        traced: &mut Vec<(u64, f64)>,
        pause: &mut dyn FnMut() -> bool,
        stop: &mut dyn FnMut() -> bool,
    ) -> Result<Option<Row>> {
        let l = &self.loading;
        let (n, w, every) = (l.steps_between, l.window_steps, l.sample_every);
        let quasi_static = l.solver == Solver::QuasiStatic;
        let before = (quasi_static && self.interval.is_none()).then(|| self.step_start());
        let mut iv = match self.interval.take() {
            Some(iv) => iv,
            None => self.begin_interval(),
        };
        // Integer steps k = n - w + 1 .. n are averaged, those a multiple of
        // `sample_every` before n (all of them by default); the last one is the measurement.
        let first_sampled = n - w + 1;
        if quasi_static {
            match self.relax_and_break(&mut iv, before.is_some(), pause, stop) {
                quasi_static_step::Rounds::Done => iv.done = n,
                quasi_static_step::Rounds::Paused => {
                    self.interval = Some(iv);
                    return Ok(None);
                }
                quasi_static_step::Rounds::Abandoned => {
                    self.put_back(before.expect("only a step's first relaxation abandons it"));
                    return Ok(None);
                }
            }
        }
        while iv.done < n {
            if iv.done > 0 && pause() {
                self.interval = Some(iv);
                return Ok(None);
            }
            let a = iv.done;
            // The run ends at the next piece boundary, after about
            // `PAUSE_SECONDS` of steps (where `pause` is asked again), at the
            // start of the window, after a traced step, or at n, whichever
            // comes first.
            let mut b = ((a / PIECE + 1) * PIECE).min(a + self.pause_chunk).min(n);
            if a < first_sampled {
                b = b.min(first_sampled);
            }
            let traced_at = trace.iter().copied().filter(|&t| t >= 2 && t >= a && t + w < n).min();
            if let Some(t) = traced_at {
                b = b.min(t + 1);
            }
            // Samples: the window's (the first from a on whose distance to n
            // is a multiple of `every`), or the traced step alone before it.
            let sampling = if a >= first_sampled {
                window_sampling(a, n, every)
            } else if traced_at == Some(b - 1) {
                integrate::Sampling::every_step_from(b - 1 - a)
            } else {
                integrate::Sampling::every_step_from(b - a)
            };
            let clock = Instant::now();
            if a >= first_sampled {
                iv.broken += self.advance(b - a, a == 0, sampling, (&mut iv.sum, &mut iv.count), &mut iv.flows);
            } else {
                let (mut sum, mut count) = (Sample::default(), 0);
                iv.broken += self.advance(b - a, a == 0, sampling, (&mut sum, &mut count), &mut iv.flows);
                if count > 0 {
                    traced.push((b - 1, sum.kinetic_energy));
                }
            }
            if !self.pause_chunk_fixed {
                let pace = clock.elapsed().as_secs_f64() / (b - a) as f64;
                self.pause_chunk = ((PAUSE_SECONDS / pace.max(1e-9)) as u64).clamp(1, PIECE);
            }
            if let Some(p) = &self.progress {
                p.store(self.rows.len() as u64 * n + b, std::sync::atomic::Ordering::Relaxed);
            }
            iv.done = b;
        }
        let [vb, vt] = self.dynamics.clamp_velocity;
        if self.loading.solver == Solver::Md {
            self.dynamics.clamp_velocity = [0.0, 0.0];
            let (broken, energy) = self.pending_check();
            iv.broken += broken;
            iv.flows.breaking += energy;
        }
        let (broken, sum, count) = (iv.broken, iv.sum, iv.count);
        let now = self.measure_now(&mut iv.flows);
        // The ramp's last half step of the trapezoid rule (see `EnergyFlows::clamp_work`).
        iv.flows.clamp_work -= (now.bottom_force * vb + now.top_force * vt) * 0.5 * self.dynamics.dt;
        self.flows += iv.flows;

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
            ..Default::default()
        };
        let row = self.with_ledger(row);
        let bad = [
            ("the kinetic energy", row.kinetic_energy),
            ("the window-averaged kinetic energy", row.kinetic_energy_mean),
            ("the top reaction", row.stress_top),
            ("the bottom reaction", row.stress_bottom),
        ]
        .into_iter()
        .find(|(_, v)| !v.is_finite());
        self.rows.push(row.clone());
        if let Some((what, v)) = bad {
            return Err(Error::BlowUp {
                md_step: self.state.step,
                what: format!("{what} is {v} at strain step {}", row.strain_step),
            });
        }
        Ok(Some(row))
    }

    /// Increases the strain (or starts the clamp ramp) for the next strain step.
    fn begin_interval(&mut self) -> Interval {
        let l = &self.loading;
        let (n, de, mode, ramp) = (l.steps_between, l.increment, l.mode, l.ramp);
        self.strain_step += 1;
        let new_strain = self.strain_step as f64 * de;
        if ramp {
            // The clamps move by dt v each step: the whole increment over the N steps.
            let dy = (new_strain - self.strain) * self.net.height / (n as f64 * self.dynamics.dt);
            self.dynamics.clamp_velocity = match mode {
                protocol::StrainMode::Top => [0.0, dy],
                _ => [-0.5 * dy, 0.5 * dy],
            };
        }
        let mut iv = Interval::default();
        if !ramp {
            // The jump's work: the elastic energy it adds (the velocities
            // stay). Before it, the positions are those of the last row's.
            let spring = &self.dynamics.spring;
            let before = self.rows.last().map_or(self.energy_start, |r| r.energy_elastic);
            protocol::apply_strain(
                &self.net,
                &mut self.state,
                mode,
                new_strain - self.strain,
                &self.weights,
            );
            iv.flows.clamp_work = integrate::potential_energy(&self.net, &self.state, spring) - before;
        }
        self.strain = new_strain;
        iv
    }

    /// Runs strain steps until [`Self::finished`], calling `on_row` after each.
    pub fn run_to_end(&mut self, mut on_row: impl FnMut(&Row)) -> Result<Vec<Row>> {
        run_loop::run::<Error>(self, &mut |_: &Simulation, row: &Row| on_row(row))?;
        Ok(self.rows.clone())
    }

    /// The outcome of the rows so far, the stiffness fitted over `fit`.
    pub fn outcome(&self, fit: FitRange) -> Option<Outcome> {
        failure::outcome(
            &self.rows,
            fit,
            self.loading.stop_stress_fraction,
            self.loading.strain_steps,
        )
    }

    /// Tells `to` the MD steps of the run done so far (the finished strain
    /// steps' and this one's), after each run of steps of the kernel (about
    /// every [`PAUSE_SECONDS`]): a progress display reads it from another thread.
    pub fn report_progress(&mut self, to: std::sync::Arc<std::sync::atomic::AtomicU64>) {
        self.progress = Some(to);
    }

    /// Asks a strain step's `pause` every `steps` MD steps (at most
    /// [`PIECE`]) instead of after about [`PAUSE_SECONDS`] at the pace
    /// measured: where a strain step's run of steps is cut changes no bit,
    /// which the tests check with it.
    pub fn fix_pause_chunk(&mut self, steps: u64) {
        self.pause_chunk = steps.clamp(1, PIECE);
        self.pause_chunk_fixed = true;
    }

    /// Runs `n` MD steps at the current strain with no measurement, for
    /// timings (a first step right after a measurement takes the full-step
    /// velocities for half-step ones, which a timing does not mind).
    pub fn advance_plain(&mut self, n: u64) {
        self.advance(
            n,
            false,
            integrate::Sampling::every_step_from(n),
            (&mut Sample::default(), &mut 0),
            &mut EnergyFlows::default(),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_samples_every_kth_step_back_from_the_measurement_across_pieces() {
        // An interval of 30 000 steps, the window its last 12 001, run in
        // pieces of PIECE steps (the window cut at its start), every 7th step.
        let (n, first, every) = (30_000u64, 18_000u64, 7u64);
        let mut bounds = vec![first];
        bounds.extend(
            (1..)
                .map(|k| k * PIECE)
                .skip_while(|&b| b <= first)
                .take_while(|&b| b < n),
        );
        bounds.push(n);
        let mut taken = Vec::new();
        for w in bounds.windows(2) {
            let (a, b) = (w[0], w[1]);
            let s = window_sampling(a, n, every);
            taken.extend((0..b - a).filter(|&j| s.takes(j)).map(|j| a + j));
        }
        let expected: Vec<u64> = (first..n).filter(|g| (n - g) % every == 0).collect();
        assert_eq!(taken, expected);
        // Every step when every = 1, as before the option.
        let s = window_sampling(first, n, 1);
        assert!((0..n - first).all(|j| s.takes(j)));
    }
}
