//! Which vector instructions the lattice kernel runs on, chosen at run time.
//!
//! One binary runs on every x86-64 CPU (and builds for any other target):
//! the AVX-512 kernels and the AVX2 kernels are compiled with
//! `#[target_feature]` and taken only where [`is_x86_feature_detected!`]
//! finds their features (AVX-512 F, BW and VL; AVX2 and FMA); elsewhere the
//! portable kernels run (`wide`: four-wide f64 and eight-wide f32, IEEE
//! square root and division). The paths differ in the last bits: the vector
//! paths take `1/len` from the hardware's reciprocal square root estimate
//! refined by Newton steps (AVX-512 from 14 bits, AVX2 from 12), so
//! `summary.json` and `fracnet bench` name the path taken.

use crate::error::{Error, Result};

/// The `dynamics.simd` setting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Simd {
    /// The fastest path the CPU has (AVX-512, else AVX2, else portable); the
    /// environment variable [`SIMD_ENV`] (any other name of this setting) overrides it.
    #[default]
    Auto,
    /// The portable kernels, on any CPU.
    Portable,
    /// The AVX2 kernels (x86-64-v3: AVX2 and FMA); an error on a CPU without them.
    Avx2,
    /// The AVX2 kernels with each column's step in four sweeps (see [`Simd::Avx512Sweeps`]).
    #[cfg_attr(feature = "serde", serde(rename = "avx2-sweeps"))]
    Avx2Sweeps,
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
/// test every path (`.ci/run` runs the kernel tests again with
/// `FRACNET_SIMD=avx2` and `FRACNET_SIMD=portable`).
pub const SIMD_ENV: &str = "FRACNET_SIMD";

/// The instruction set of a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VectorIsa {
    /// `wide`'s portable vectors (SSE2 on x86-64, NEON on aarch64).
    Portable,
    /// AVX2 and FMA, 256-bit registers.
    Avx2,
    /// AVX-512 F, BW and VL, 512-bit registers.
    Avx512,
}

/// A resolved choice: only [`Simd::resolve`] makes one that uses AVX2 or
/// AVX-512, after checking the CPU, so the kernels may trust it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SimdPath {
    isa: VectorIsa,
    sweeps: bool,
}

impl SimdPath {
    /// The portable kernels.
    pub const PORTABLE: SimdPath = SimdPath {
        isa: VectorIsa::Portable,
        sweeps: false,
    };

    /// The instruction set the kernels run (the CPU has been checked).
    pub fn isa(self) -> VectorIsa {
        self.isa
    }

    /// Whether the AVX-512 kernels run.
    pub fn avx512(self) -> bool {
        self.isa == VectorIsa::Avx512
    }

    /// Whether a column's step runs in one pass over its rows (AVX-512 or
    /// AVX2, not their `-sweeps`).
    pub fn one_pass(self) -> bool {
        self.isa != VectorIsa::Portable && !self.sweeps
    }

    /// "avx512", "avx512-sweeps", "avx2", "avx2-sweeps" or "portable", as in `summary.json`.
    pub fn name(self) -> &'static str {
        match (self.isa, self.sweeps) {
            (VectorIsa::Avx512, false) => "avx512",
            (VectorIsa::Avx512, true) => "avx512-sweeps",
            (VectorIsa::Avx2, false) => "avx2",
            (VectorIsa::Avx2, true) => "avx2-sweeps",
            (VectorIsa::Portable, _) => "portable",
        }
    }

    /// The fastest path this CPU runs.
    pub fn detect() -> SimdPath {
        let isa = if avx512_available() {
            VectorIsa::Avx512
        } else if avx2_available() {
            VectorIsa::Avx2
        } else {
            VectorIsa::Portable
        };
        SimdPath { isa, sweeps: false }
    }
}

/// Whether this CPU has AVX-512 F, BW and VL (the AVX-512 kernels' instructions).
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

/// Whether this CPU has AVX2 and FMA (the AVX2 kernels' instructions).
pub fn avx2_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl Simd {
    /// Every setting but `Auto`, in the order of the paths' speed.
    pub const PATHS: [Simd; 5] = [
        Simd::Avx512,
        Simd::Avx512Sweeps,
        Simd::Avx2,
        Simd::Avx2Sweeps,
        Simd::Portable,
    ];

    /// The name used in configurations.
    pub fn name(self) -> &'static str {
        match self {
            Simd::Auto => "auto",
            Simd::Portable => "portable",
            Simd::Avx2 => "avx2",
            Simd::Avx2Sweeps => "avx2-sweeps",
            Simd::Avx512 => "avx512",
            Simd::Avx512Sweeps => "avx512-sweeps",
        }
    }

    /// The setting of this name.
    pub fn of_name(name: &str) -> Option<Simd> {
        std::iter::once(Simd::Auto)
            .chain(Simd::PATHS)
            .find(|s| s.name() == name)
    }

    /// The path this choice takes on this CPU. `Auto` takes `override_value`
    /// instead when one is given: the value of the environment variable
    /// [`SIMD_ENV`], which the front end reads and passes in.
    pub fn resolve(self, override_value: Option<&str>) -> Result<SimdPath> {
        let choice = match (self, override_value) {
            (Simd::Auto, Some("")) | (Simd::Auto, None) => Simd::Auto,
            (Simd::Auto, Some(v)) => Simd::of_name(v).ok_or_else(|| {
                Error::invalid(
                    SIMD_ENV,
                    v,
                    "expected auto, portable, avx2, avx2-sweeps, avx512 or avx512-sweeps",
                )
            })?,
            (other, _) => other,
        };
        let sweeps = matches!(choice, Simd::Avx512Sweeps | Simd::Avx2Sweeps);
        match choice {
            Simd::Auto => Ok(SimdPath::detect()),
            Simd::Portable => Ok(SimdPath::PORTABLE),
            Simd::Avx512 | Simd::Avx512Sweeps if avx512_available() => Ok(SimdPath {
                isa: VectorIsa::Avx512,
                sweeps,
            }),
            Simd::Avx512 | Simd::Avx512Sweeps => Err(Error::invalid(
                "dynamics.simd",
                choice.name(),
                "this CPU lacks AVX-512 F, BW or VL; use \"auto\", \"avx2\" or \"portable\"",
            )),
            Simd::Avx2 | Simd::Avx2Sweeps if avx2_available() => Ok(SimdPath {
                isa: VectorIsa::Avx2,
                sweeps,
            }),
            Simd::Avx2 | Simd::Avx2Sweeps => Err(Error::invalid(
                "dynamics.simd",
                choice.name(),
                "this CPU lacks AVX2 or FMA; use \"auto\" or \"portable\"",
            )),
        }
    }
}
