//! # fracnet-analysis
//!
//! Crack and cavity analysis on any profile z(x) or contour (SPEC section 3):
//! it knows nothing of the lattice or the engine that made them.
//!
//! * [`wavelet`]: the orthonormal periodic DWT (Daubechies db4, db12), checked
//!   against PyWavelets;
//! * [`awc`]: the average wavelet coefficient method for the roughness exponent;
//! * [`minmax`]: the min-max (detrended range) method;
//! * [`crossover`]: the scale above which a profile stops being self-affine;
//! * [`mass`]: the average mass method for the fractal dimension of a contour;
//! * [`contour`]: points ordered into a chain;
//! * [`synthetic`]: self-affine profiles (Davies-Harte fBm) and Koch curves
//!   of known exponent, to measure the estimators' accuracy;
//! * [`fit`]: the power-law fits all of them report;
//! * [`estimator_accuracy`]: the estimators on profiles of known exponent.
//!
//! ```
//! use fracnet_analysis::{awc, synthetic};
//!
//! let z = synthetic::fbm(1024, 0.7, 1);
//! let r = awc::estimate(&z, 1.0, &awc::Awc::default()).unwrap();
//! assert!((r.zeta - 0.7).abs() < 0.15);
//! ```

pub mod awc;
pub mod cavity_sides;
pub mod contour;
pub mod crossover;
pub mod estimator_accuracy;
pub mod fit;
pub mod lower_cutoff;
pub mod mass;
pub mod minmax;
pub mod synthetic;
pub mod wavelet;

/// An analysis that cannot be carried out on the data it was given.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// What is missing, in one sentence.
    #[error("{0}")]
    Analysis(String),
}

/// The result type of the analyses.
pub type Result<T> = std::result::Result<T, Error>;
