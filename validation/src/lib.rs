//! `validate`: fracnet and LAMMPS on the same lattice, compared with numbers.
//!
//! * [`cross_check`] runs both engines per seed and compares trajectories,
//!   stiffness, temperature, failure and speed;
//! * [`elastic`] checks both engines' elastic constants against their
//!   analytic values;
//! * [`report`] writes the Markdown, JSON and PNG report.

pub mod cross_check;
pub mod elastic;
pub mod report;

/// Running LAMMPS (it lives in fracnet, which `fracnet bench` shares).
pub use fracnet::lammps::run as lammps_run;
