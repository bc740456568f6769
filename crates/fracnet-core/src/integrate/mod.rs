//! Time integration: leap-frog with border damping, bond breaking after each
//! position update, and an optional Langevin thermostat.
//!
//! One step from integer time t, with `v` the velocity at t - dt/2:
//!
//! ```text
//! F(t)        = spring forces at x(t)            (+ Langevin force)
//! v(t + dt/2) = v + kick (F(t) - gamma v) / m     (kick = dt)
//! x(t + dt)   = x(t) + dt v(t + dt/2)
//! check bonds at x(t + dt); the broken ones exert no force from then on
//! ```
//!
//! The damping force uses the previous half-step velocity, which is step for
//! step what LAMMPS velocity-Verlet with `fix viscous` computes. After a
//! measurement the velocity is the full-step `v(t)` and the next step uses
//! `kick = dt/2`, exactly as LAMMPS does across two `run` commands (see
//! [`crate::simulation`]). Clamped and removed atoms never move.
//!
//! Three kernels implement [`Kernel`]: [`lattice_kernel::LatticeKernel`],
//! fused and found by index arithmetic on the triangular lattice;
//! [`network_kernel::NetworkKernel`], for any network (a table of each
//! atom's bonds, vectorised and threaded); and [`reference::ReferenceKernel`],
//! the plain loop over the bonds the other two are tested against. All give
//! the same results to rounding (the network kernel in f64 the reference's
//! trajectory to the bit).

pub mod lattice_kernel;
pub mod network_kernel;
pub mod reference;
pub mod simd;
mod sync;

pub use simd::{Simd, SimdPath, VectorIsa, SIMD_ENV};

/// Where the time of a kernel's threads went (see [`Kernel::time_phases`];
/// `fracnet bench --phases`): in time tiles, or at one step per sweep with
/// the strips on threads that meet between steps. Seconds.
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PhaseTimes {
    /// Tiles timed.
    pub tiles: u64,
    /// Steps timed at one step per sweep.
    pub steps: u64,
    /// Before the threads start: the tables copied for each thread, work
    /// space cleared (tiles); the halos taken and the strips' threads
    /// started (steps).
    pub setup: f64,
    /// The threads' part, from their start to the last one's end (tiles;
    /// steps: of every step).
    pub parallel: f64,
    /// After it: the bonds each step broke applied to the network, the
    /// reports summed (and at one step per sweep the next step's halos, the
    /// bonds across strip edges).
    pub serial: f64,
    /// Per thread (the first is the calling one): time in its columns.
    pub work: Vec<f64>,
    /// Per thread: time spent waiting: in a tile, for the thread before it
    /// (what is left of `parallel` beside a thread's work and wait, it was
    /// not in its tile: started late, a thread is started per tile, or done
    /// early); at one step per sweep, the first thread for the others to
    /// finish the step, the others for the next step (the serial part
    /// included).
    pub wait: Vec<f64>,
}

use crate::bond::Harmonic;
use crate::breaking::BreakRule;
use crate::lattice::{role, BondState, Network};

/// Which integrator kernel runs the dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum KernelChoice {
    /// The fastest that handles the network: the lattice kernel on a plain
    /// triangular lattice, the network kernel on any other.
    Auto,
    /// The fused triangular-lattice kernel.
    Lattice,
    /// The network kernel: any network, vectorised and threaded
    /// ([`network_kernel`]).
    Network,
    /// The reference: one plain f64 loop over the bonds in id order, on one
    /// thread ([`reference`](mod@reference)), the kernel the others are tested against.
    /// (Also read as `"bond-list"`, its former name.)
    #[cfg_attr(feature = "serde", serde(alias = "bond-list"))]
    Reference,
}

/// The kernel a simulation runs on, and how (none of it changes a result).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KernelSpec {
    /// Which kernel.
    pub choice: KernelChoice,
    /// Threads of the lattice kernel (0: one per 16 000 atoms, at most the cores).
    pub threads: usize,
    /// Arithmetic of the lattice kernel.
    pub precision: Precision,
    /// Steps per sweep of memory (0: automatic).
    pub time_tile: usize,
    /// The vector instructions (see [`Simd::resolve`]).
    pub simd: SimdPath,
}

/// Parameters of the dynamics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Time step.
    pub dt: f64,
    /// Damping coefficient of the border atoms.
    pub gamma: f64,
    /// The spring.
    pub spring: Harmonic,
    /// Breaking length d* in units of a bond's rest length: a bond breaks
    /// past `break_length r0` (on the lattice, r0 = 1: the absolute length
    /// of LAMMPS `fix bond/break`'s Rmax). The lattice kernel, whose bonds
    /// all have r0 = 1, tests `r^2 > d*^2`.
    pub break_length: f64,
    /// Which candidates break at a check.
    pub rule: BreakRule,
    /// Langevin thermostat on the mobile atoms, if any.
    pub langevin: Option<Langevin>,
    /// Velocities along y of the bottom and top clamps (strain ramps); the
    /// clamps move by dt times them every step, after the drift.
    pub clamp_velocity: [f64; 2],
}

/// A Langevin thermostat, as LAMMPS `fix langevin` with its default uniform noise:
/// `F += -m v / damp + sqrt(24 kT m / (damp dt)) (U - 1/2)` per component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Langevin {
    /// Target kT per atom (energy units). In 2D the mean kinetic energy of
    /// n mobile atoms is n kT, so T* = n kT / eps_c.
    pub kt: f64,
    /// Damping time.
    pub damp: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Langevin {
    /// Amplitude of the uniform noise for a time step `dt` (unit mass).
    pub fn amplitude(&self, dt: f64) -> f64 {
        (24.0 * self.kt / (self.damp * dt)).sqrt()
    }

    /// Noise in [-1/2, 1/2) for one atom, component and step. It is a hash of
    /// (seed, step, atom, component) (SplitMix64 finaliser), so it does not
    /// depend on the order in which atoms are visited or on the thread count.
    #[inline]
    pub fn noise(&self, step: u64, atom: usize, component: u64) -> f64 {
        let mut z = self
            .seed
            .wrapping_add(step.wrapping_mul(0x9E37_79B9_7F4A_7C15))
            .wrapping_add((atom as u64).wrapping_mul(0xD1B5_4A32_D192_ED03))
            .wrapping_add(component.wrapping_mul(0x8CB9_2BA7_2F3D_8DD7));
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64) - 0.5
    }

    /// The thermostat's force on `atom` with velocity `v` at `step`:
    /// `-v / damp + amp (U - 1/2)` per component, with `amp` from
    /// [`Self::amplitude`] and the noise of streams `stream` (x) and
    /// `stream + 1` (y). The kernels' steps draw streams 0 and 1, the
    /// measurement's half kick 2 and 3.
    #[inline]
    pub fn force(&self, amp: f64, v: [f64; 2], step: u64, atom: usize, stream: u64) -> [f64; 2] {
        [
            -v[0] / self.damp + amp * self.noise(step, atom, stream),
            -v[1] / self.damp + amp * self.noise(step, atom, stream + 1),
        ]
    }
}

/// Positions and velocities. Positions are displacements `u` from the
/// reference sites, so that a 1e-4 strain step is not lost in the rounding of
/// absolute coordinates near 900.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Displacement along x.
    pub ux: Vec<f64>,
    /// Displacement along y.
    pub uy: Vec<f64>,
    /// Velocity along x (half-step between steps, full-step after a measurement).
    pub vx: Vec<f64>,
    /// Velocity along y.
    pub vy: Vec<f64>,
    /// Integer time steps done so far.
    pub step: u64,
}

impl State {
    /// All atoms at their sites, at rest.
    pub fn at_rest(n: usize) -> Self {
        State {
            ux: vec![0.0; n],
            uy: vec![0.0; n],
            vx: vec![0.0; n],
            vy: vec![0.0; n],
            step: 0,
        }
    }

    /// Kinetic energy sum 0.5 m v^2 (unit mass), summed in atom order.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self
            .vx
            .iter()
            .zip(&self.vy)
            .map(|(vx, vy)| vx * vx + vy * vy)
            .sum::<f64>()
    }
}

/// What is measured at one integer time: the kinetic energy (from the
/// full-step velocity) and the clamp reactions (the spring forces along y on
/// the top and on the bottom clamps, see [`crate::measure`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Kinetic energy sum 0.5 m v^2.
    pub kinetic_energy: f64,
    /// Sum of the y forces on the top clamps.
    pub top_force: f64,
    /// Sum of the y forces on the bottom clamps.
    pub bottom_force: f64,
}

impl std::ops::AddAssign for Sample {
    fn add_assign(&mut self, o: Sample) {
        self.kinetic_energy += o.kinetic_energy;
        self.top_force += o.top_force;
        self.bottom_force += o.bottom_force;
    }
}

impl Sample {
    /// Each quantity divided by `n`.
    pub fn scaled(self, n: f64) -> Sample {
        Sample {
            kinetic_energy: self.kinetic_energy / n,
            top_force: self.top_force / n,
            bottom_force: self.bottom_force / n,
        }
    }
}

/// Energy that crossed the network's boundary, summed over steps (the terms
/// of the energy ledger besides the elastic and kinetic energies, see
/// [`crate::measure::Row`]). Over one step from `v(t - dt/2)` to `v(t + dt/2)`
/// a force `f` on a mobile atom changes its kinetic energy by exactly
/// `kick f . (v(t - dt/2) + v(t + dt/2))/2`: the damping and the thermostat
/// terms are that, for their forces; the clamps' work is `-f . dx` with the
/// spring force `f` on a clamp atom and its displacement `dx` in the step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct EnergyFlows {
    /// Work done on the network by the moving clamps (a ramp: `-f . v kick`
    /// per step, the last term of the trapezoid rule being the measurement's;
    /// the jumps of the clamps are accounted by the strain step that makes them).
    pub clamp_work: f64,
    /// Energy removed by the damping of the border atoms.
    pub damping: f64,
    /// Energy removed by the Langevin thermostat (negative when it heats).
    pub thermostat: f64,
    /// Elastic energy the broken bonds held when they broke.
    pub breaking: f64,
}

impl std::ops::AddAssign for EnergyFlows {
    fn add_assign(&mut self, o: EnergyFlows) {
        self.clamp_work += o.clamp_work;
        self.damping += o.damping;
        self.thermostat += o.thermostat;
        self.breaking += o.breaking;
    }
}

/// What one step did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Bonds broken at this step's check, in id order.
    pub broken: Vec<u32>,
    /// The measurements at the integer time the step started from, when asked for.
    pub sample: Option<Sample>,
    /// The energy the step exchanged (always computed: its cost is the
    /// border atoms' and, with a thermostat, one product per atom).
    pub flows: EnergyFlows,
}

/// Which steps of a [`Kernel::advance`] are sampled: step k (k = 0..n)
/// when k >= `from` and k - `from` is a multiple of `every`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sampling {
    /// The first sampled step.
    pub from: u64,
    /// Steps from one sample to the next (at least 1).
    pub every: u64,
}

impl Sampling {
    /// Every step from `from` on.
    pub fn every_step_from(from: u64) -> Self {
        Sampling { from, every: 1 }
    }

    /// Whether step `k` is sampled.
    pub fn takes(&self, k: u64) -> bool {
        k >= self.from && (k - self.from).is_multiple_of(self.every.max(1))
    }
}

/// What a run of several steps did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Advance {
    /// Bonds broken, as (integer step of the positions whose check broke
    /// them, bond id), in step order and by id within a step.
    pub breaks: Vec<(u64, u32)>,
    /// Sum of the samples asked for.
    pub sample_sum: Sample,
    /// How many samples that sum holds.
    pub samples: usize,
    /// The energy exchanged, summed in step order.
    pub flows: EnergyFlows,
}

impl Advance {
    /// Adds the report of the step that ended at integer time `step`.
    pub fn add(&mut self, step: u64, report: StepReport) {
        if let Some(e) = report.sample {
            self.sample_sum += e;
            self.samples += 1;
        }
        self.flows += report.flows;
        self.breaks.extend(report.broken.into_iter().map(|b| (step, b)));
    }
}

/// An integrator of the network's dynamics.
pub trait Kernel: Send {
    /// Advances one step. `kick` is `dt` when the velocities are half-step
    /// ones and `dt/2` right after a measurement. With `want_sample` the step
    /// also returns the kinetic energy and the clamp reactions at its
    /// starting integer time.
    fn step(
        &mut self,
        net: &mut Network,
        state: &mut State,
        dynamics: &Dynamics,
        kick: f64,
        want_sample: bool,
    ) -> StepReport;

    /// Advances `n` steps with no measurement in between. With `kick_first`
    /// the velocities are full-step ones and the first step kicks by dt/2.
    /// The samples ([`Sample`]) at the starting integer times of the steps k
    /// (k = 0..n) that `sampling` takes are summed, except the first step's after a
    /// half kick (it was measured already), into `out`, which may hold
    /// earlier runs' samples: the sum goes on in step order, so that one run
    /// of n steps and several shorter ones give the same bits. The default runs
    /// [`Kernel::step`] `n` times; a kernel may do several steps per sweep of
    /// memory, with the same results to the bit.
    fn advance(
        &mut self,
        net: &mut Network,
        state: &mut State,
        dynamics: &Dynamics,
        n: u64,
        kick_first: bool,
        sampling: Sampling,
        out: &mut Advance,
    ) {
        step_by_step(self, net, state, dynamics, n, kick_first, sampling, out)
    }

    /// Re-reads the bond states of `net` (after they were changed outside the kernel).
    fn sync_bonds(&mut self, net: &Network);

    /// A short name for reports.
    fn name(&self) -> &'static str;

    /// Threads it runs on.
    fn threads(&self) -> usize {
        1
    }

    /// The vector instructions it runs on.
    fn simd(&self) -> SimdPath {
        SimdPath::PORTABLE
    }

    /// Arithmetic of the force factor.
    fn precision(&self) -> Precision {
        Precision::F64
    }

    /// Steps [`Kernel::advance`] does per sweep of memory under `d`.
    fn time_tile(&self, _d: &Dynamics) -> usize {
        1
    }

    /// Starts (`true`, from zero) or stops timing the phases of the steps
    /// (kernels that run time tiles; a no-op elsewhere).
    fn time_phases(&mut self, _on: bool) {}

    /// The phase times since [`Kernel::time_phases`] started them, if it did
    /// and the kernel ran time tiles.
    fn phase_times(&self) -> Option<PhaseTimes> {
        None
    }

    /// Runs the breaking check of the current positions if the kernel has
    /// not done it yet (the fused kernel checks at the start of the next
    /// step under rule `all`); call it before measuring. Returns the broken
    /// bonds (and the energy they held in `flows.breaking`).
    fn check_pending(&mut self, _net: &mut Network, _state: &State, _d: &Dynamics) -> StepReport {
        StepReport::default()
    }
}

/// [`Kernel::advance`] by `n` calls of [`Kernel::step`].
#[allow(clippy::too_many_arguments)]
pub fn step_by_step<K: Kernel + ?Sized>(
    kernel: &mut K,
    net: &mut Network,
    state: &mut State,
    d: &Dynamics,
    n: u64,
    kick_first: bool,
    sampling: Sampling,
    out: &mut Advance,
) {
    for k in 0..n {
        let first_half = kick_first && k == 0;
        let kick = if first_half { 0.5 * d.dt } else { d.dt };
        let report = kernel.step(net, state, d, kick, sampling.takes(k) && !first_half);
        out.add(state.step, report);
    }
}

/// The bond vector `r = e + (u_j - u_i)` of a bond with rest vector `e`
/// between atoms displaced by `u_i` and `u_j`, and its squared length
/// `rx rx + ry ry` (no fused multiply-add). Every f64 kernel, at every width
/// (scalars, `wide` vectors, AVX-512 lanes), computes `r` and `r^2` so (by
/// these two functions, or as the AVX-512 path spells them out), so they
/// round the same way everywhere: the breaking tests of all f64 kernels (and
/// LAMMPS's, which computes them so too) see the same bits. The AVX-512 f32
/// path fuses `r^2` (see `lattice_kernel::avx512`).
#[inline(always)]
pub fn stretch<V>(e: [V; 2], ui: [V; 2], uj: [V; 2]) -> ([V; 2], V)
where
    V: Copy + std::ops::Add<Output = V> + std::ops::Sub<Output = V> + std::ops::Mul<Output = V>,
{
    let r = [e[0] + (uj[0] - ui[0]), e[1] + (uj[1] - ui[1])];
    (r, r[0] * r[0] + r[1] * r[1])
}

/// Bond vector `x_j - x_i` of slot `b`: its rest vector plus the difference
/// of the displacements (see [`stretch`]).
#[inline]
pub fn bond_vector(net: &Network, state: &State, b: usize) -> (f64, f64) {
    let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
    let ([rx, ry], _) = stretch(net.bond_rest[b], [state.ux[i], state.uy[i]], [state.ux[j], state.uy[j]]);
    (rx, ry)
}

/// The intact bonds longer than `break_length` times their rest length, in
/// slot order: the candidates of a breaking check over the whole network.
/// A bond's threshold is `lim = break_length r0`, tested as `r^2 > lim lim`
/// (on the lattice, r0 = 1: d*^2).
pub fn over_threshold(net: &Network, state: &State, break_length: f64, out: &mut Vec<crate::breaking::Candidate>) {
    for b in 0..net.slots() {
        if net.bond_state[b] != BondState::Intact {
            continue;
        }
        let (rx, ry) = bond_vector(net, state, b);
        let r2 = rx * rx + ry * ry;
        let lim = break_length * net.rest_length[b];
        if r2 > lim * lim {
            out.push(crate::breaking::Candidate { bond: b as u32, r2 });
        }
    }
}

/// Spring forces on every atom at the current positions (no damping, no
/// noise), summed bond by bond in id order. Used by the bond-list kernel and
/// by the measurements.
pub fn spring_forces(net: &Network, state: &State, spring: &Harmonic, fx: &mut [f64], fy: &mut [f64]) {
    fx.fill(0.0);
    fy.fill(0.0);
    for b in 0..net.slots() {
        if net.bond_state[b] != BondState::Intact {
            continue;
        }
        let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
        let (rx, ry) = bond_vector(net, state, b);
        let (f_x, f_y) = spring.force(rx, ry, net.rest_length[b]);
        fx[i] += f_x;
        fy[i] += f_y;
        fx[j] -= f_x;
        fy[j] -= f_y;
    }
}

/// Elastic energy of the intact bonds.
pub fn potential_energy(net: &Network, state: &State, spring: &Harmonic) -> f64 {
    let mut e = 0.0;
    for b in 0..net.slots() {
        if net.bond_state[b] != BondState::Intact {
            continue;
        }
        let (rx, ry) = bond_vector(net, state, b);
        e += spring.energy((rx * rx + ry * ry).sqrt(), net.rest_length[b]);
    }
    e
}

/// The mean of the half-step velocities before and after a kick of
/// `kick` by the force `f` with damping `g` from the velocity `v`:
/// `v + kick/2 (f - g v)`. A force `p` of that kick exchanges the energy
/// `kick p mean` (see [`EnergyFlows`]).
#[inline(always)]
pub fn mean_velocity(v: f64, f: f64, g: f64, kick: f64) -> f64 {
    kicked(v, f, g, 0.5 * kick)
}

/// The velocity after a kick of length `kick` from `v`, under the force `f`
/// and the damping `-g v` of the velocity before it: `v + kick (f - g v)`,
/// in this order of operations in every kernel and at every width. A
/// leap-frog step kicks by dt (dt/2 after a measurement); the full-step
/// velocity v(t) is a kick of dt/2 from v(t - dt/2).
#[inline(always)]
pub fn kicked<T>(v: T, f: T, g: T, kick: T) -> T
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<Output = T>,
{
    v + kick * (f - g * v)
}

/// Damping coefficient of atom `a`: `gamma` on damped atoms, 0 elsewhere.
#[inline]
pub fn damping_of(flags: u8, gamma: f64) -> f64 {
    if flags & role::DAMPED != 0 {
        gamma
    } else {
        0.0
    }
}

/// Arithmetic of the lattice and network kernels (the reference kernel is always f64).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Precision {
    /// Everything in f64.
    F64,
    /// State in f64, the force factor at f32 precision: with AVX-512 one
    /// Newton step for 1/len instead of two; elsewhere square root and
    /// division in f32 on the form `alpha (r^2 - 1) / (len (len + 1))` with
    /// r^2 - 1 in f64. Relative force error ~1e-7.
    Mixed,
    /// The lattice kernel's state (displacements, velocities) and all its
    /// arithmetic in f32: twice the numbers per vector instruction, half the
    /// bytes; the state is rounded to f32 at each run of steps and widened
    /// back at each measurement (lattice kernel only).
    F32,
}

impl Precision {
    /// A kernel's precision from the type of its state (`F32` or `F64`)
    /// and whether an f64 state takes the force factor at f32 precision.
    pub fn of_kernel(state: Precision, mixed: bool) -> Precision {
        match state {
            Precision::F32 => Precision::F32,
            _ if mixed => Precision::Mixed,
            _ => Precision::F64,
        }
    }

    /// The name used in configurations and reports.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::Mixed => "mixed",
            Precision::F32 => "f32",
        }
    }
}

/// Builds the fastest kernel that handles `net`: the fused lattice kernel on
/// a triangular lattice with unit rest lengths (on `threads` threads, 0: all
/// cores, `time_tile` steps per sweep), the network kernel otherwise.
pub fn best_kernel(
    net: &Network,
    threads: usize,
    precision: Precision,
    time_tile: usize,
    simd: SimdPath,
) -> Box<dyn Kernel> {
    match lattice_kernel::build(net, threads, precision, time_tile, simd) {
        Some(k) => k,
        None => network_kernel::build(net, threads, precision, simd),
    }
}
