//! A scene into a simulation: the network, the dynamics, the loading and
//! the kernel a configuration describes, handed to the physics
//! ([`Simulation::new`]). The one place where the library reads the
//! environment: [`SIMD_ENV`] overrides `dynamics.simd = "auto"`.

use crate::bond::Harmonic;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::failure::FitRange;
use crate::integrate::{Dynamics, KernelSpec, Langevin, Simd, SimdPath, SIMD_ENV};
use crate::lattice::{notch, porosity, role, Network};
use crate::protocol::Loading;
use crate::simulation::Simulation;
use crate::units;

/// Validates `cfg` and builds its simulation.
pub fn simulation(cfg: &Config) -> Result<Simulation> {
    cfg.validate()?;
    let net = network(cfg)?;
    assemble(cfg, net)
}

/// The simulation of `cfg` on a given network (the lattice part of `cfg`
/// names it in messages, nothing more).
pub fn simulation_with_network(cfg: &Config, net: Network) -> Result<Simulation> {
    cfg.validate()?;
    assemble(cfg, net)
}

/// The simulation of a validated `cfg` on `net`.
fn assemble(cfg: &Config, net: Network) -> Result<Simulation> {
    let dynamics = dynamics(cfg, &net);
    Simulation::new(net, dynamics, loading(cfg), kernel(cfg)?).map_err(|e| match e {
        // The network's clamps are not joined: say which lattice.
        fracnet_core::Error::InvalidValue { key, reason, .. } if key == "lattice" => {
            Error::Core(fracnet_core::Error::InvalidValue {
                key,
                value: format!("c = {}, notch {}", cfg.lattice.porosity, cfg.lattice.notch),
                reason,
            })
        }
        e => e.into(),
    })
}

/// Builds the network a configuration describes: the lattice (or the data
/// file), then the porosity, then the notch.
pub fn network(cfg: &Config) -> Result<Network> {
    let l = &cfg.lattice;
    let mut net = match &l.file {
        Some(path) => crate::lammps::data::read(path)?,
        None => {
            let lat = l.triangular();
            let mut net = lat.build(l.damped_columns);
            lat.damp_rows(&mut net, l.damped_rows);
            lat.grip_rows(&mut net, l.grip_rows);
            net
        }
    };
    porosity::apply_kind(&mut net, l.porosity_kind, l.porosity, l.pore_radius, cfg.seed);
    if let (Some(lat), None) = (net.lattice, &l.file) {
        notch::carve(&mut net, &lat, l.notch);
    }
    Ok(net)
}

/// The dynamics a configuration describes on `net` (the thermostat's kT
/// shares its T* among the mobile atoms).
pub fn dynamics(cfg: &Config, net: &Network) -> Dynamics {
    let d = &cfg.dynamics;
    let mobile = net.flags.iter().filter(|&&f| f & role::FROZEN == 0).count();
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

/// The loading a configuration describes.
pub fn loading(cfg: &Config) -> Loading {
    let s = &cfg.strain;
    Loading {
        mode: s.mode,
        increment: s.increment,
        ramp: s.ramp,
        strain_steps: s.steps(),
        steps_between: s.steps_between,
        window_steps: s.window_steps(),
        sample_every: s.sample_every,
        stop_stress_fraction: s.stop_stress_fraction,
        solver: cfg.dynamics.solver,
        minimiser: cfg.dynamics.minimiser,
    }
}

/// The kernel a configuration asks for, its vector path resolved on this
/// CPU (and by [`SIMD_ENV`] when `dynamics.simd` is `"auto"`).
pub fn kernel(cfg: &Config) -> Result<KernelSpec> {
    let d = &cfg.dynamics;
    Ok(KernelSpec {
        choice: d.kernel,
        threads: d.threads,
        precision: d.precision,
        time_tile: d.time_tile,
        simd: simd(d.simd)?,
    })
}

/// The vector path `choice` takes on this CPU, [`SIMD_ENV`] read for `"auto"`.
pub fn simd(choice: Simd) -> Result<SimdPath> {
    let from_env = std::env::var(SIMD_ENV).ok();
    Ok(choice.resolve(from_env.as_deref())?)
}

/// The stiffness fit's range a configuration describes.
pub fn fit_range(cfg: &Config) -> FitRange {
    let m = &cfg.measure;
    FitRange {
        start: m.fit_start,
        end: m.fit_end,
        fraction_of_peak: m.fit_fraction,
    }
}
