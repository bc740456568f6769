//! What a run is built from, and what it refuses before it starts: the
//! network of a configuration, the dynamics' parameters, the stability
//! limit of the time step and the clamp jump of a strain step.

use super::*;

/// Builds the network a configuration describes: the lattice (or the data
/// file), then the porosity, then the notch.
pub fn build_network(cfg: &Config) -> Result<Network> {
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

/// Refuses a time step at which leap-frog diverges on `net`: dt at or above
/// 2 / omega_max, or a border damping with gamma dt >= 2 (the velocity
/// factor 1 - gamma dt of a damped atom then grows in size). On a network cut
/// from the triangular lattice omega_max is at most sqrt(6 alpha), the
/// highest frequency of the infinite lattice (removing bonds or clamping
/// atoms only lowers it; the clamped 40 x 24 lattice has 2.444 against
/// sqrt(6) = 2.449); any other network gets a power iteration.
pub fn check_stability(cfg: &Config, net: &Network) -> Result<()> {
    let d = &cfg.dynamics;
    if d.solver == Solver::QuasiStatic {
        return Ok(());
    }
    let omega = if net.lattice.is_some() {
        (6.0 * d.alpha).sqrt()
    } else {
        crate::quasistatic::omega_max(net, &Harmonic { alpha: d.alpha })
    };
    let limit = 2.0 / omega;
    if d.dt >= limit {
        return Err(Error::invalid(
            "dynamics.dt",
            d.dt,
            &format!("at or above the stability limit 2/omega_max = {limit:.4} of this network (omega_max = {omega:.4}): leap-frog diverges"),
        ));
    }
    if d.gamma * d.dt >= 2.0 {
        return Err(Error::invalid(
            "dynamics.gamma",
            d.gamma,
            &format!(
                "gamma dt = {} >= 2: the damped atoms' velocities grow instead of decaying",
                d.gamma * d.dt
            ),
        ));
    }
    Ok(())
}

/// Refuses a test that cannot measure anything: a network whose clamps no
/// path of intact bonds joins before loading (porosity past the connectivity
/// threshold c_p = 0.653, a notch across the sample), or a strain step whose
/// jump of the clamps stretches their bonds past the breaking length at once
/// (unless grips hold them).
pub fn check_loading(cfg: &Config, net: &Network) -> Result<()> {
    if !connectivity::spans(net) {
        return Err(Error::invalid(
            "lattice",
            format!("c = {}, notch {}", cfg.lattice.porosity, cfg.lattice.notch),
            "no path of intact bonds joins the clamped rows before any strain (past the connectivity threshold c_p = 0.653, or a notch across the sample)",
        ));
    }
    let s = &cfg.strain;
    let jump = match s.mode {
        protocol::StrainMode::Boundary => 0.5 * s.increment * net.height,
        protocol::StrainMode::Top => s.increment * net.height,
        // Every bond stretches by at most de times its length.
        protocol::StrainMode::Affine => s.increment,
    };
    let room = cfg.dynamics.break_length - 1.0;
    // Grips take the jump on bonds that never break.
    if !s.ramp && cfg.dynamics.solver == Solver::Md && jump >= room && net.unbreakable.is_empty() {
        return Err(Error::invalid(
            "strain.increment",
            crate::config::show_number(s.increment),
            &format!(
                "each strain step moves the clamps by {} at once, at or past the breaking stretch d* - d = {room:.4}: their bonds would break outright",
                crate::config::show_number((jump * 1e4).round() / 1e4)
            ),
        ));
    }
    Ok(())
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
