//! Which vector instructions the lattice kernel runs on, chosen at run time.
//!
//! One binary runs on every x86-64 CPU (and builds for any other target):
//! the AVX-512 kernels are compiled with `#[target_feature]` and taken only
//! where [`is_x86_feature_detected!`] finds AVX-512 F, BW and VL; elsewhere
//! the portable kernels run (four-wide f64 with `wide`, plain f32 loops,
//! IEEE square root and division). The two paths differ in the last bits:
//! AVX-512 takes `1/len` from a 14-bit reciprocal square root refined by
//! Newton steps, so `summary.json` and `fracnet bench` name the path taken.

use crate::error::{Error, Result};

/// The `dynamics.simd` setting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Simd {
    /// AVX-512 where the CPU has it, else portable; the environment
    /// variable [`SIMD_ENV`] (`portable`, `avx512` or `avx512-sweeps`) overrides it.
    #[default]
    Auto,
    /// The portable kernels, on any CPU.
    Portable,
    /// The AVX-512 kernels; an error on a CPU without AVX-512 F, BW and VL.
    Avx512,
    /// The AVX-512 kernels with each column's step in four sweeps (its
    /// chain, each diagonal, the kick and drift) instead of one pass over its
    /// rows: the same bits, slower; the reference the one pass is tested
    /// against, and a row of `fracnet bench`.
    #[cfg_attr(feature = "serde", serde(rename = "avx512-sweeps"))]
    Avx512Sweeps,
}

/// The environment variable that replaces `simd = "auto"`: lets one build
/// test both paths (`.ci/run` runs the kernel tests again with
/// `FRACNET_SIMD=portable`).
pub const SIMD_ENV: &str = "FRACNET_SIMD";

/// A resolved choice: only [`Simd::resolve`] makes one that uses AVX-512,
/// after checking the CPU, so the kernels may trust it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SimdPath {
    avx512: bool,
    sweeps: bool,
}

impl SimdPath {
    /// The portable kernels.
    pub const PORTABLE: SimdPath = SimdPath {
        avx512: false,
        sweeps: false,
    };

    /// Whether the AVX-512 kernels run (the CPU has been checked).
    pub fn avx512(self) -> bool {
        self.avx512
    }

    /// Whether a column's step runs in one pass over its rows (AVX-512, not
    /// [`Simd::Avx512Sweeps`]).
    pub fn one_pass(self) -> bool {
        self.avx512 && !self.sweeps
    }

    /// "avx512", "avx512-sweeps" or "portable", as in `summary.json`.
    pub fn name(self) -> &'static str {
        match (self.avx512, self.sweeps) {
            (true, false) => "avx512",
            (true, true) => "avx512-sweeps",
            _ => "portable",
        }
    }

    /// The fastest path this CPU runs.
    pub fn detect() -> SimdPath {
        SimdPath {
            avx512: avx512_available(),
            sweeps: false,
        }
    }
}

/// Whether this CPU has AVX-512 F, BW and VL (the kernels' instructions).
pub fn avx512_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx512f")
            && is_x86_feature_detected!("avx512bw")
            && is_x86_feature_detected!("avx512vl")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl Simd {
    /// The name used in configurations.
    pub fn name(self) -> &'static str {
        match self {
            Simd::Auto => "auto",
            Simd::Portable => "portable",
            Simd::Avx512 => "avx512",
            Simd::Avx512Sweeps => "avx512-sweeps",
        }
    }

    /// The path this choice takes on this CPU. `Auto` takes `override_value`
    /// instead when one is given: the value of the environment variable
    /// [`SIMD_ENV`], which the front end reads and passes in.
    pub fn resolve(self, override_value: Option<&str>) -> Result<SimdPath> {
        let choice = match self {
            Simd::Auto => match override_value {
                Some(v) => match v {
                    "" | "auto" => Simd::Auto,
                    "portable" => Simd::Portable,
                    "avx512" => Simd::Avx512,
                    "avx512-sweeps" => Simd::Avx512Sweeps,
                    _ => {
                        return Err(Error::invalid(
                            SIMD_ENV,
                            v,
                            "expected auto, portable, avx512 or avx512-sweeps",
                        ))
                    }
                },
                None => Simd::Auto,
            },
            other => other,
        };
        match choice {
            Simd::Auto => Ok(SimdPath::detect()),
            Simd::Portable => Ok(SimdPath::PORTABLE),
            Simd::Avx512 | Simd::Avx512Sweeps if avx512_available() => Ok(SimdPath {
                avx512: true,
                sweeps: choice == Simd::Avx512Sweeps,
            }),
            Simd::Avx512 | Simd::Avx512Sweeps => Err(Error::invalid(
                "dynamics.simd",
                choice.name(),
                "this CPU lacks AVX-512 F, BW or VL; use \"auto\" or \"portable\"",
            )),
        }
    }
}
