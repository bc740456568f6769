//! # fracnet
//!
//! Fracture of 2D networks of elastic bonds: the model of Auradou, Zei and
//! Bouchaud (a triangular lattice of harmonic springs that break at 1.1 times
//! their rest length, made porous, notched and pulled apart in small strain
//! steps), as a library.
//!
//! The physics core knows nothing of files or command lines:
//!
//! * [`lattice`]: the network (sites, roles, bond states), with the
//!   [`lattice::porosity`] and the [`lattice::notch`];
//! * [`bond`]: the harmonic force law;
//! * [`breaking`]: which bonds break at a check;
//! * [`integrate`]: leap-frog with border damping, two kernels;
//! * [`protocol`]: the strain steps (`boundary` or `affine`);
//! * [`measure`]: reactions, stress, kinetic energy, temperature;
//! * [`connectivity`]: whether the top and bottom clamps are still joined;
//! * [`failure`]: peak stress, failure strain, stiffness fit;
//! * [`simulation`]: the strain test that ties them together.
//!
//! Around it: [`config`] (versioned TOML scenes) and [`output`] (run
//! directories).
//!
//! ```
//! use fracnet::config::Config;
//! use fracnet::simulation::Simulation;
//!
//! let mut cfg = Config::scene("quick").unwrap();
//! cfg.lattice.nx = 16;
//! cfg.lattice.ny = 12;
//! cfg.lattice.notch = 0;
//! cfg.strain.steps_between = 50;
//! cfg.strain.max_strain = 0.002;
//! let mut sim = Simulation::new(&cfg).unwrap();
//! let rows = sim.run_to_end(|_| {}).unwrap();
//! assert!(rows.last().unwrap().stress_sum > 0.0);
//! ```

pub mod accuracy;
pub mod analysis;
pub mod bench;
pub mod bond;
pub mod break_study;
pub mod breaking;
pub mod calibration;
pub mod config;
pub mod connectivity;
pub mod error;
pub mod export;
pub mod failure;
pub mod integrate;
pub mod lammps;
pub mod lattice;
pub mod measure;
pub mod output;
pub mod plot;
pub mod protocol;
pub mod quasistatic;
pub mod render;
pub mod reproduce;
pub mod run_loop;
pub mod simulation;
pub mod static_modulus;
pub mod statistics;
pub mod units;

pub use error::{Error, Result};

/// The version written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
