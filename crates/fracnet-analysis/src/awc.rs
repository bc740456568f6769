//! The average wavelet coefficient method (Simonsen, Hansen and Nes, PRE 58,
//! 2779, 1998) for the roughness exponent zeta of a self-affine profile.
//!
//! 1. The profile is cut to the largest power of two 2^J of points, centred
//!    (the dropped points are reported), and the line joining its end points
//!    is subtracted (end matching);
//! 2. orthonormal periodic DWT ([`super::wavelet`]) down to level J - 1; the
//!    details d_{j,k} of level j stand for the scale a = 2^j (times the x
//!    spacing);
//! 3. W(a) = <|d_{j,k}|>_k ~ a^(zeta + 1/2) (form `abs`, the original AWC), or
//!    W(a) = <|d_{j,k}|^2>_k ~ a^(2 zeta + 1) (form `squared`);
//! 4. a least-squares line through log W against log a over levels
//!    j_min..j_max (default 2..J - 2: the finest level is left out, as are the
//!    two coarsest, which hold one to four coefficients).

use super::fit::PowerLaw;
use super::wavelet::{wavedec, Daubechies};
use crate::{Error, Result};
use serde::{Deserialize, Serialize};

/// Which average of the wavelet coefficients.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Form {
    /// <|d|> ~ a^(zeta + 1/2).
    Abs,
    /// <|d|^2> ~ a^(2 zeta + 1).
    Squared,
}

/// AWC settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Awc {
    /// The wavelet.
    pub wavelet: Daubechies,
    /// The average.
    pub form: Form,
    /// Finest level of the fit (default 2).
    pub j_min: usize,
    /// Coarsest level of the fit (default J - 2).
    pub j_max: Option<usize>,
}

impl Default for Awc {
    fn default() -> Self {
        Awc {
            wavelet: Daubechies::Db4,
            form: Form::Abs,
            j_min: 2,
            j_max: None,
        }
    }
}

/// An AWC estimate.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AwcResult {
    /// Roughness exponent.
    pub zeta: f64,
    /// Its standard error (from the fit).
    pub zeta_stderr: f64,
    /// Points of the profile used (a power of two).
    pub points_used: usize,
    /// Points dropped to reach it.
    pub points_dropped: usize,
    /// Levels fitted, [j_min, j_max].
    pub levels: [usize; 2],
    /// The fit of W against a.
    pub fit: PowerLaw,
}

/// The centred power-of-two part of `z`, end-matched.
pub fn prepare(z: &[f64]) -> Vec<f64> {
    let n = 1usize << (usize::BITS - 1 - z.len().leading_zeros());
    let start = (z.len() - n) / 2;
    let z = &z[start..start + n];
    let (z0, z1) = (z[0], z[n - 1]);
    z.iter()
        .enumerate()
        .map(|(i, v)| v - (z0 + (z1 - z0) * i as f64 / (n - 1) as f64))
        .collect()
}

/// The AWC estimate of zeta for a profile sampled every `dx`.
pub fn estimate(z: &[f64], dx: f64, opts: &Awc) -> Result<AwcResult> {
    if z.len() < 16 {
        return Err(Error::Analysis(format!(
            "AWC needs at least 16 points, the profile has {}",
            z.len()
        )));
    }
    let p = prepare(z);
    let n = p.len();
    let levels = n.trailing_zeros() as usize - 1;
    let j_max = opts.j_max.unwrap_or(levels.saturating_sub(2)).min(levels);
    if opts.j_min < 1 || j_max < opts.j_min + 1 {
        return Err(Error::Analysis(format!(
            "AWC fit levels {}..{j_max} leave fewer than two scales for {n} points",
            opts.j_min
        )));
    }
    let coeffs = wavedec(&p, opts.wavelet, levels);
    // coeffs = [a_L, d_L, ..., d_1]: d_j is coeffs[levels + 1 - j].
    let points: Vec<[f64; 2]> = (1..=levels)
        .map(|j| {
            let d = &coeffs[levels + 1 - j];
            let w = match opts.form {
                Form::Abs => d.iter().map(|v| v.abs()).sum::<f64>() / d.len() as f64,
                Form::Squared => d.iter().map(|v| v * v).sum::<f64>() / d.len() as f64,
            };
            [(1u64 << j) as f64 * dx, w]
        })
        .collect();
    let lo = (1u64 << opts.j_min) as f64 * dx;
    let hi = (1u64 << j_max) as f64 * dx;
    let fit = PowerLaw::fit(points, lo, hi)
        .ok_or_else(|| Error::Analysis("AWC: the profile is flat".into()))?
        .exponent("AWC")?;
    let (zeta, zeta_stderr) = match opts.form {
        Form::Abs => (fit.slope - 0.5, fit.slope_stderr),
        Form::Squared => ((fit.slope - 1.0) / 2.0, fit.slope_stderr / 2.0),
    };
    Ok(AwcResult {
        zeta,
        zeta_stderr,
        points_used: n,
        points_dropped: z.len() - n,
        levels: [opts.j_min, j_max],
        fit,
    })
}
