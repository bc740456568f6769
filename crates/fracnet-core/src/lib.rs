//! # fracnet-core
//!
//! The physics of fracnet: the model of Auradou, Zei and Bouchaud (a
//! triangular lattice of harmonic springs that break at 1.1 times their rest
//! length, made porous, notched and pulled apart in small strain steps). It
//! reads no file, no configuration and no environment; `fracnet` builds its
//! simulations from a scene.
//!
//! * [`lattice`]: the network (sites, roles, bond states), with the
//!   [`lattice::porosity`] and the [`lattice::notch`];
//! * [`bond`]: the harmonic force law;
//! * [`breaking`]: which bonds break at a check;
//! * [`integrate`]: leap-frog with border damping, two kernels;
//! * [`protocol`]: the loading (the strain steps);
//! * [`measure`]: reactions, stress, kinetic energy, temperature;
//! * [`connectivity`]: whether the top and bottom clamps are still joined;
//! * [`min_cut`]: the fewest bonds whose loss parts the clamps;
//! * [`failure`]: peak stress, failure strain, stiffness fit;
//! * [`quasistatic`]: energy minimisation (Newton on the sparse Hessian, FIRE), the T* -> 0 limit;
//! * [`static_modulus`]: the exact linear modulus of a network;
//! * [`statistics`]: mean, standard deviation and standard error;
//! * [`simulation`]: the strain test that ties them together.
//!
//! ```
//! use fracnet_core::bond::Harmonic;
//! use fracnet_core::breaking::BreakRule;
//! use fracnet_core::integrate::{Dynamics, KernelChoice, KernelSpec, Precision, SimdPath};
//! use fracnet_core::lattice::Triangular;
//! use fracnet_core::protocol::{Loading, Solver, StrainMode};
//! use fracnet_core::quasistatic::Minimiser;
//! use fracnet_core::simulation::Simulation;
//!
//! let net = Triangular { nx: 16, ny: 12, periodic_x: false }.build(1);
//! let dynamics = Dynamics {
//!     dt: 0.01,
//!     gamma: 1.0,
//!     spring: Harmonic { alpha: 1.0 },
//!     break_length: 1.1,
//!     rule: BreakRule::All,
//!     langevin: None,
//!     clamp_velocity: [0.0, 0.0],
//! };
//! let loading = Loading {
//!     mode: StrainMode::Boundary,
//!     increment: 0.000725,
//!     ramp: false,
//!     strain_steps: 3,
//!     steps_between: 50,
//!     window_steps: 25,
//!     sample_every: 1,
//!     stop_stress_fraction: 0.05,
//!     solver: Solver::Md,
//!     minimiser: Minimiser::Newton,
//! };
//! let kernel = KernelSpec {
//!     choice: KernelChoice::Auto,
//!     threads: 1,
//!     precision: Precision::F64,
//!     time_tile: 0,
//!     simd: SimdPath::PORTABLE,
//! };
//! let mut sim = Simulation::new(net, dynamics, loading, kernel).unwrap();
//! let rows = sim.run_to_end(|_| {}).unwrap();
//! assert!(rows.last().unwrap().stress_sum > 0.0);
//! ```

pub mod bond;
pub mod breaking;
pub mod connectivity;
pub mod error;
pub mod failure;
pub mod integrate;
pub mod lattice;
pub mod measure;
pub mod min_cut;
pub mod protocol;
pub mod quasistatic;
pub mod simulation;
pub mod static_modulus;
pub mod units;

pub use error::{Error, Result};
/// Mean, standard error and the least-squares line (the crate `fracnet-stats`).
pub use fracnet_stats as statistics;
