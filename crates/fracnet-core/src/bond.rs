//! The force law: harmonic central springs.
//!
//! A bond of rest length `r0` between atoms i and j, with bond vector
//! `r = x_j - x_i`, stores the energy `E = alpha/2 (|r| - r0)^2` and pushes
//! atom i with `f_i = alpha (|r| - r0) r / |r|` (and j with `-f_i`): a
//! stretched bond pulls its atoms together. (LAMMPS `bond_style harmonic`
//! writes `E = K (r - r0)^2`, hence `K = alpha / 2`.)

/// A harmonic spring of stiffness `alpha` (energy per squared length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// Spring constant alpha (1 in the paper).
    pub alpha: f64,
}

impl Harmonic {
    /// Force on atom i, `alpha (|r| - r0) r/|r|`, for the bond vector
    /// `r = (rx, ry) = x_j - x_i`.
    ///
    /// ```
    /// let spring = fracnet_core::bond::Harmonic { alpha: 1.0 };
    /// // Stretched by 0.1 along x: atom i is pulled towards j with force 0.1.
    /// let (fx, fy) = spring.force(1.1, 0.0, 1.0);
    /// assert!((fx - 0.1).abs() < 1e-12 && fy == 0.0);
    /// ```
    #[inline(always)]
    pub fn force(&self, rx: f64, ry: f64, r0: f64) -> (f64, f64) {
        let len = (rx * rx + ry * ry).sqrt();
        let s = self.alpha * (len - r0) / len;
        (s * rx, s * ry)
    }

    /// Energy `alpha/2 (len - r0)^2` of a bond of length `len`.
    ///
    /// ```
    /// let spring = fracnet_core::bond::Harmonic { alpha: 1.0 };
    /// // A bond at the breaking length 1.1 holds eps_c = 0.005.
    /// assert!((spring.energy(1.1, 1.0) - 0.005).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn energy(&self, len: f64, r0: f64) -> f64 {
        0.5 * self.alpha * (len - r0) * (len - r0)
    }
}
