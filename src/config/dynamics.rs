//! `[dynamics]`: the force law, the integrator, its kernel and the breaking rule.

use super::{finite, positive};
use crate::breaking::BreakRule;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Largest `dynamics.time_tile`: a tile's work space (two columns of forces
/// per step) grows with it and leaves L2 beyond a few hundred steps.
pub const MAX_TIME_TILE: usize = 256;

/// Force law, integrator and breaking.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DynamicsConfig {
    /// Time step dt (time units). Default 0.01.
    pub dt: f64,
    /// Damping coefficient gamma of the border atoms (1/time). Default 1.0.
    pub gamma: f64,
    /// Spring constant alpha (energy/length^2). Default 1.0.
    pub alpha: f64,
    /// Breaking length d* (length). Default 1.1.
    pub break_length: f64,
    /// Breaking rule: "all" (paper) or "lammps" (mutual longest, one per atom per step). Default "all".
    pub breaking: BreakRule,
    /// Kernel: "auto" (the lattice kernel on a triangular lattice, the network kernel on any other network), "lattice" (fused, triangular only), "network" (any network) or "reference" (the plain f64 loop the others are tested against). Default "auto".
    pub kernel: KernelChoice,
    /// Threads of the lattice kernel (0: all cores, a thread per 16 000 atoms at most: one on the quick scene, two on the paper lattice); results do not depend on it. Default 0.
    pub threads: usize,
    /// Arithmetic of the lattice kernel: "f64", "mixed" (f64 state, force factor at f32 precision) or "f32" (state and arithmetic in f32). Default "f64".
    pub precision: crate::integrate::Precision,
    /// Vector instructions of the lattice kernel: "auto" (the fastest path the CPU has: AVX-512, else AVX2 with FMA, else portable; the environment variable FRACNET_SIMD overrides it), "avx512", "avx2", "portable", or "avx512-sweeps" and "avx2-sweeps" (each column's step in four sweeps instead of one pass: the same bits, slower, for comparison). Default "auto".
    pub simd: crate::integrate::Simd,
    /// Steps the lattice kernel advances per sweep of memory (0: automatic, 64 with two threads or more on lattices of 2 M atoms or more, else 1; 1 to 256: that many); results do not depend on it. Default 0.
    pub time_tile: usize,
    /// "md" (leap-frog, N steps per strain step) or "quasi-static" (energy
    /// minimisation per strain step: the T* -> 0 limit; N is then unused). Default "md".
    pub solver: Solver,
    /// Minimiser of the quasi-static solver: "newton" (Newton's method on the sparse Hessian, on
    /// patches around the last atoms out of balance once few are left, FIRE finishing a relaxation
    /// that 300 Newton iterations did not) or "fire" (FIRE alone, as LAMMPS's `min_style fire`). Both stop at a largest force of 1e-9. Default "newton".
    pub minimiser: Minimiser,
}

pub use crate::integrate::KernelChoice;
pub use crate::protocol::Solver;
pub use crate::quasistatic::Minimiser;

impl Default for DynamicsConfig {
    fn default() -> Self {
        DynamicsConfig {
            dt: 0.01,
            gamma: 1.0,
            alpha: 1.0,
            break_length: 1.1,
            breaking: BreakRule::All,
            kernel: KernelChoice::Auto,
            threads: 0,
            time_tile: 0,
            precision: crate::integrate::Precision::F64,
            simd: crate::integrate::Simd::Auto,
            solver: Solver::Md,
            minimiser: Minimiser::Newton,
        }
    }
}

impl DynamicsConfig {
    /// Checks the dynamics; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        let d = self;
        positive("dynamics.dt", d.dt)?;
        if finite("dynamics.gamma", d.gamma)? < 0.0 {
            return Err(Error::invalid("dynamics.gamma", d.gamma, "must not be negative"));
        }
        positive("dynamics.alpha", d.alpha)?;
        if d.time_tile > MAX_TIME_TILE {
            return Err(Error::invalid(
                "dynamics.time_tile",
                d.time_tile,
                &format!("must lie in 0..={MAX_TIME_TILE}"),
            ));
        }
        if finite("dynamics.break_length", d.break_length)? <= 1.0 {
            return Err(Error::invalid(
                "dynamics.break_length",
                d.break_length,
                "must exceed the rest length 1",
            ));
        }
        Ok(())
    }
}
