//! # fracnet
//!
//! Fracture of 2D networks of elastic bonds: the model of Auradou, Zei and
//! Bouchaud (a triangular lattice of harmonic springs that break at 1.1 times
//! their rest length, made porous, notched and pulled apart in small strain
//! steps), as a library.
//!
//! The physics is the crate `fracnet-core` (re-exported here under the same
//! paths); it knows nothing of files, configurations or command lines:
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
//! Around it: [`config`] (versioned TOML scenes), [`build`] (a scene into a
//! simulation), [`output`] (run directories), [`lammps`] (decks and data
//! files), [`analysis`] (cracks and cavities of a run) and the studies.
//!
//! ```
//! use fracnet::config::Config;
//!
//! let mut cfg = Config::scene("quick").unwrap();
//! cfg.lattice.nx = 16;
//! cfg.lattice.ny = 12;
//! cfg.lattice.notch = 0;
//! cfg.strain.steps_between = 50;
//! cfg.strain.max_strain = 0.002;
//! let mut sim = fracnet::build::simulation(&cfg).unwrap();
//! let rows = sim.run_to_end(|_| {}).unwrap();
//! assert!(rows.last().unwrap().stress_sum > 0.0);
//! ```

pub mod accuracy;
pub mod analysis;
pub mod bench;
pub mod break_study;
pub mod build;
pub mod calibration;
pub mod config;
pub mod error;
pub mod export;
pub mod lammps;
pub mod loadings;
pub mod output;
pub mod plot;
pub mod random_network;
pub mod render;
pub mod reproduce;

// The physics, from `fracnet-core`, under the paths it has always had here.
pub use fracnet_core::simulation::run_loop;
pub use fracnet_core::{
    bond, breaking, connectivity, failure, integrate, lattice, measure, min_cut, protocol, quasistatic, simulation,
    static_modulus, statistics, units,
};

pub use error::{Error, Result};

/// The exit statuses of `fracnet` and `validate`, one convention for both.
pub const EXIT_CODES: &str = "Exit status: 0 done; 1 what was asked cannot be done (a bad configuration, file or \
option value, or a file that cannot be read or written: one sentence on stderr, results already written are kept); \
2 a command line that does not parse (an unknown option, a missing value); 3 (validate only) the checks ran and one \
failed; 130 or 143 stopped by Ctrl-C or SIGTERM after writing a checkpoint (a second signal ends at once).";

/// The version written into every output.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
