//! The orthonormal periodic discrete wavelet transform with Daubechies
//! filters, as PyWavelets computes it (`pywt.wavedec(x, w, mode="periodization")`).
//!
//! With the low-pass decomposition filter `h` (length F, sum sqrt(2)) and the
//! high-pass `g[j] = (-1)^(j+1) h[F-1-j]`, one level of a signal x of even
//! length n gives, for k in 0..n/2,
//!
//! ```text
//! a[k] = sum_j h[j] x[(2k + F/2 - j) mod n]      d[k] = sum_j g[j] x[(2k + F/2 - j) mod n]
//! ```
//!
//! The index shift F/2 is PyWavelets's; `tests/fixtures/dwt_fixture.json`
//! (made by `tests/fixtures/make_dwt_fixture.py`) holds its coefficients,
//! which this transform matches to 1e-12.

use serde::{Deserialize, Serialize};

/// The Daubechies filters offered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Daubechies {
    /// 4 vanishing moments, 8 taps.
    Db4,
    /// 12 vanishing moments, 24 taps.
    Db12,
}

/// db4 low-pass decomposition filter (PyWavelets `dec_lo`).
const DB4: [f64; 8] = [
    -0.010597401785069032,
    0.0328830116668852,
    0.030841381835560764,
    -0.18703481171909309,
    -0.027983769416859854,
    0.6308807679298589,
    0.7148465705529157,
    0.2303778133088965,
];

/// db12 low-pass decomposition filter (PyWavelets `dec_lo`).
const DB12: [f64; 24] = [
    -1.529071758068511e-06,
    1.2776952219379767e-05,
    -2.4241545757030785e-05,
    -8.850410920820432e-05,
    0.00038865306282093143,
    6.545128212509596e-06,
    -0.0021795036186277603,
    0.0022486072409952378,
    0.00671149900879551,
    -0.012840825198300683,
    -0.01221864906974828,
    0.04154627749508444,
    0.010849130255822185,
    -0.09643212009650708,
    0.00535956967435215,
    0.18247860592757967,
    -0.023779257256069726,
    -0.3161784537527855,
    -0.04476388565377463,
    0.5158864784278157,
    0.6571987225793071,
    0.37735513521421266,
    0.10956627282118515,
    0.013112257957229518,
];

impl Daubechies {
    /// The low-pass decomposition filter.
    pub fn low_pass(self) -> &'static [f64] {
        match self {
            Daubechies::Db4 => &DB4,
            Daubechies::Db12 => &DB12,
        }
    }

    /// The high-pass decomposition filter, `g[j] = (-1)^(j+1) h[F-1-j]`.
    pub fn high_pass(self) -> Vec<f64> {
        let h = self.low_pass();
        let f = h.len();
        (0..f)
            .map(|j| if j % 2 == 0 { -h[f - 1 - j] } else { h[f - 1 - j] })
            .collect()
    }
}

/// One periodic analysis step: (approximation, detail) of half length.
pub fn step(x: &[f64], w: Daubechies) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let h = w.low_pass();
    let g = w.high_pass();
    let f = h.len();
    let half = n / 2;
    let (mut a, mut d) = (vec![0.0; half], vec![0.0; half]);
    for k in 0..half {
        let (mut sa, mut sd) = (0.0, 0.0);
        for j in 0..f {
            let idx = (2 * k + f / 2 + n * f - j) % n;
            sa += h[j] * x[idx];
            sd += g[j] * x[idx];
        }
        a[k] = sa;
        d[k] = sd;
    }
    (a, d)
}

/// Multilevel transform in PyWavelets's order: `[a_level, d_level, ..., d_1]`.
/// `x.len()` must be divisible by `2^level`.
pub fn wavedec(x: &[f64], w: Daubechies, level: usize) -> Vec<Vec<f64>> {
    let mut details = Vec::with_capacity(level);
    let mut a = x.to_vec();
    for _ in 0..level {
        let (na, d) = step(&a, w);
        details.push(d);
        a = na;
    }
    let mut out = vec![a];
    out.extend(details.into_iter().rev());
    out
}
