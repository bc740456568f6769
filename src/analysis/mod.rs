//! Crack and cavity analysis (SPEC section 3).
//!
//! * [`profile`]: the two fracture surfaces of a failed sample, as
//!   single-valued profiles z(x) and as ordered contours with overhangs;
//! * [`wavelet`]: the orthonormal periodic DWT (Daubechies db4, db12), checked
//!   against PyWavelets;
//! * [`awc`]: the average wavelet coefficient method for the roughness exponent;
//! * [`minmax`]: the min-max (detrended range) method;
//! * [`mass`]: the average mass method for the fractal dimension of a contour;
//! * [`cavity`]: cavities (connected sets of open lattice triangles), their
//!   contours, and their tracking across snapshots;
//! * [`synthetic`]: self-affine profiles (Davies-Harte fBm) and Koch curves
//!   of known exponent, to measure the estimators' accuracy;
//! * [`fit`]: the power-law fits all of them report;
//! * [`input`]: reading profile and contour files.

pub mod awc;
pub mod cavity;
pub mod fit;
pub mod input;
pub mod mass;
pub mod minmax;
pub mod profile;
pub mod report;
pub mod synthetic;
pub mod wavelet;
