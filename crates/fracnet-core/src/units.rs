//! Units and the fixed constants of the model.
//!
//! Everything in fracnet is dimensionless, as in the paper: the spring constant
//! `alpha`, the rest length `d` of a bond and the atom mass `m` are all 1, so
//!
//! | quantity        | unit                      |
//! |-----------------|---------------------------|
//! | length          | d (nearest-neighbour spacing) |
//! | mass            | m                         |
//! | energy          | alpha d^2                 |
//! | time            | sqrt(m / alpha)           |
//! | force           | alpha d                   |
//! | stress (2D)     | force per unit length = alpha |
//! | temperature T*  | kinetic energy / eps_c    |
//!
//! In LAMMPS `units lj` the same numbers are used unchanged, except that
//! `bond_style harmonic` writes E = K (r - r0)^2, so K = alpha / 2 (see
//! `fracnet::lammps`).

/// Horizontal spacing between two columns of the triangular lattice: sqrt(3)/2.
pub const COLUMN_SPACING: f64 = 0.866_025_403_784_438_6;

/// Energy needed to break one bond, eps_c = 0.5 alpha (d* - d)^2, with d = 1.
///
/// For the paper's alpha = 1 and d* = 1.1 this is 0.005.
pub fn breaking_energy(alpha: f64, break_length: f64) -> f64 {
    0.5 * alpha * (break_length - 1.0).powi(2)
}

/// A number as a message prints it: as written for ordinary sizes, in
/// scientific notation past 1e6 or under 1e-4 (1e300 is not 301 digits).
pub fn show_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A duration of `secs` seconds as a progress line says it: whole seconds
/// under a minute, whole minutes under two hours, hours with one decimal
/// after (never "0 min" for 34 s).
pub fn duration(secs: f64) -> String {
    match secs.max(0.0) {
        s if s < 60.0 => format!("{s:.0} s"),
        s if s < 7200.0 => format!("{:.0} min", s / 60.0),
        s => format!("{:.1} h", s / 3600.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_in_the_unit_that_fits() {
        assert_eq!(duration(34.2), "34 s");
        assert_eq!(duration(59.4), "59 s");
        assert_eq!(duration(90.0), "2 min");
        assert_eq!(duration(7199.0), "120 min");
        assert_eq!(duration(9000.0), "2.5 h");
        assert_eq!(duration(-1.0), "0 s");
    }

    #[test]
    fn paper_breaking_energy_is_0_005() {
        // 1e-15: the only error is the rounding of 1.1 - 1.0 in f64.
        assert!((breaking_energy(1.0, 1.1) - 0.005).abs() < 1e-15);
        assert!((COLUMN_SPACING - 3f64.sqrt() / 2.0).abs() < 1e-16);
    }
}
