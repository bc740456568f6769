//! Test objects of known exponent: fractional Brownian motion profiles
//! (Davies-Harte circulant embedding) and Koch curves.

use rand::{RngExt, SeedableRng};
use rustfft::{num_complex::Complex, FftPlanner};

/// A fractional Brownian motion profile of `n` points with Hurst exponent
/// `h` (0 < h < 1): the cumulative sum of exact fractional Gaussian noise
/// from the Davies-Harte method, seeded (PCG-64).
pub fn fbm(n: usize, h: f64, seed: u64) -> Vec<f64> {
    let m = 2 * n;
    let gamma =
        |k: f64| 0.5 * ((k + 1.0).abs().powf(2.0 * h) - 2.0 * k.abs().powf(2.0 * h) + (k - 1.0).abs().powf(2.0 * h));
    // First row of the 2n circulant embedding of the fGn covariance.
    let mut row: Vec<Complex<f64>> = (0..m)
        .map(|k| {
            let k = if k <= n { k } else { m - k };
            Complex::new(gamma(k as f64), 0.0)
        })
        .collect();
    let mut planner = FftPlanner::new();
    let fft = planner.plan_fft_forward(m);
    fft.process(&mut row);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let mut gauss = || {
        // Box-Muller.
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    };
    let mut w: Vec<Complex<f64>> = row
        .iter()
        .map(|lam| {
            // Eigenvalues are real and non-negative for 0 < h < 1 (up to rounding).
            let s = (lam.re.max(0.0) / m as f64).sqrt();
            Complex::new(s * gauss(), s * gauss())
        })
        .collect();
    fft.process(&mut w);
    let mut z = Vec::with_capacity(n);
    let mut acc = 0.0;
    for c in w.iter().take(n) {
        acc += c.re;
        z.push(acc);
    }
    z
}

/// The points of a Koch curve of generation `g` on the unit segment
/// (4^g + 1 points, dimension ln 4 / ln 3 = 1.2619).
pub fn koch(g: u32) -> Vec<[f64; 2]> {
    let mut pts = vec![[0.0, 0.0], [1.0, 0.0]];
    let (c, s) = ((std::f64::consts::PI / 3.0).cos(), (std::f64::consts::PI / 3.0).sin());
    for _ in 0..g {
        let mut next = Vec::with_capacity(4 * pts.len());
        for w in pts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let d = [(b[0] - a[0]) / 3.0, (b[1] - a[1]) / 3.0];
            let p1 = [a[0] + d[0], a[1] + d[1]];
            let p3 = [a[0] + 2.0 * d[0], a[1] + 2.0 * d[1]];
            let p2 = [p1[0] + c * d[0] - s * d[1], p1[1] + s * d[0] + c * d[1]];
            next.extend_from_slice(&[a, p1, p2, p3]);
        }
        next.push(*pts.last().expect("two points"));
        pts = next;
    }
    pts
}
