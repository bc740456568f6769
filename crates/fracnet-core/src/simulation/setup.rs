//! What a run refuses before it starts: a time step past the stability
//! limit, a network whose clamps are not joined, and a clamp jump that
//! breaks bonds outright.

use super::*;

/// Refuses a time step at which leap-frog diverges on `net`: dt at or above
/// 2 / omega_max, or a border damping with gamma dt >= 2 (the velocity
/// factor 1 - gamma dt of a damped atom then grows in size). On a network cut
/// from the triangular lattice omega_max is at most sqrt(6 alpha), the
/// highest frequency of the infinite lattice (removing bonds or clamping
/// atoms only lowers it; the clamped 40 x 24 lattice has 2.444 against
/// sqrt(6) = 2.449); any other network is stable below 2 / its bound
/// [`crate::quasistatic::omega_bound`] (no more to compute: the scenes' dt
/// are far below it), and gets a power iteration above it.
pub fn check_stability(net: &Network, d: &Dynamics, solver: Solver) -> Result<()> {
    if solver == Solver::QuasiStatic {
        return Ok(());
    }
    let omega = if net.lattice.is_some() {
        (6.0 * d.spring.alpha).sqrt()
    } else {
        let bound = crate::quasistatic::omega_bound(net, &d.spring);
        if d.dt < 2.0 / bound {
            bound
        } else {
            crate::quasistatic::omega_max(net, &d.spring)
        }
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
pub fn check_loading(net: &Network, s: &Loading, break_length: f64) -> Result<()> {
    if !connectivity::spans(net) {
        return Err(Error::invalid(
            "lattice",
            format!(
                "{} atoms, {} intact bonds",
                net.present_atoms(),
                net.count(crate::lattice::BondState::Intact)
            ),
            "no path of intact bonds joins the clamped rows before any strain (past the connectivity threshold c_p = 0.653, or a notch across the sample)",
        ));
    }
    let jump = match s.mode {
        protocol::StrainMode::Boundary => 0.5 * s.increment * net.height,
        protocol::StrainMode::Top => s.increment * net.height,
        // Every bond stretches by at most de times its length.
        protocol::StrainMode::Affine => s.increment,
    };
    let room = break_length - 1.0;
    // Grips take the jump on bonds that never break.
    if !s.ramp && s.solver == Solver::Md && jump >= room && net.unbreakable.is_empty() {
        return Err(Error::invalid(
            "strain.increment",
            crate::units::show_number(s.increment),
            &format!(
                "each strain step moves the clamps by {} at once, at or past the breaking stretch d* - d = {room:.4}: their bonds would break outright",
                crate::units::show_number((jump * 1e4).round() / 1e4)
            ),
        ));
    }
    Ok(())
}
