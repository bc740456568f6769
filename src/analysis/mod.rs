//! Crack and cavity analysis (SPEC section 3): the estimators on profiles and
//! contours are the crate `fracnet-analysis` (re-exported here); this module
//! takes the profiles and contours out of a run.
//!
//! * [`profile`]: the two fracture surfaces of a failed sample, as
//!   single-valued profiles z(x) and as ordered contours with overhangs;
//! * [`wavelet`]: the orthonormal periodic DWT (Daubechies db4, db12), checked
//!   against PyWavelets;
//! * [`awc`]: the average wavelet coefficient method for the roughness exponent;
//! * [`minmax`]: the min-max (detrended range) method;
//! * [`crossover`]: the scale above which a profile stops being self-affine;
//! * [`mass`]: the average mass method for the fractal dimension of a contour;
//! * [`cavity`]: cavities (connected sets of open lattice triangles), their
//!   contours, and their tracking across snapshots;
//! * [`synthetic`]: self-affine profiles (Davies-Harte fBm) and Koch curves
//!   of known exponent, to measure the estimators' accuracy;
//! * [`fit`]: the power-law fits all of them report;
//! * [`input`]: reading profile and contour files;
//! * [`run_analysis`]: all of it on a finished run, without I/O, and
//!   [`report`]: reading a run directory into it and writing `RUN/analysis/`;
//! * [`estimator_accuracy`]: the estimators on profiles of known exponent;
//! * [`break_sites`]: where the bonds broke (along the clamps, or in the sample).

// The analyses of any profile or contour, from `fracnet-analysis`.
pub use fracnet_analysis::{awc, contour, crossover, estimator_accuracy, fit, mass, minmax, synthetic, wavelet};

pub mod break_sites;
pub mod cavity;
pub mod input;
pub mod profile;
pub mod report;
pub mod run_analysis;
