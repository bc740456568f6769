//! `validate`: fracnet and LAMMPS on the same lattice, compared with numbers.
//!
//! * [`lammps_run`] starts `lmp` (serial or under `mpirun`) on a generated
//!   deck and reads its output;
//! * [`cross_check`] runs both engines per seed and compares trajectories,
//!   stiffness, temperature, failure and speed;
//! * [`elastic`] checks both engines' elastic constants against their
//!   analytic values;
//! * [`report`] writes the Markdown, JSON and PNG report.

pub mod cross_check;
pub mod elastic;
pub mod lammps_run;
pub mod report;
