//! The one dispatch of the kernel's arithmetic onto its vector paths: each
//! step of a column goes to the AVX-512 or AVX2 lanes when the run's
//! [`SimdPath`] says the CPU has them, else to the portable ones. Written
//! once for both float types.

use super::bond_forces::{Block, Forces};
use super::float::Float;
use super::lanes::portable;
use super::lanes::Paths;
use super::leapfrog::Rows;
use crate::breaking::Candidate;
use crate::integrate::SimdPath;
#[cfg(target_arch = "x86_64")]
use crate::integrate::{Precision, VectorIsa};

#[cfg(target_arch = "x86_64")]
use super::lanes::column_pass;
#[cfg(target_arch = "x86_64")]
use super::lanes::entry_points::{avx2, avx512};

/// A float type the lattice kernel runs in: its state's type ([`Float`])
/// with every path's arithmetic.
pub(super) trait Real: Float + Paths {
    /// Bonds within a column on path `simd` (see [`bond_forces`](super::bond_forces));
    /// `scratch` holds `n` values.
    fn chain<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        f: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        // f32 has no mixed arithmetic.
        #[cfg(target_arch = "x86_64")]
        let f32 = Self::PRECISION == Precision::F32;
        match simd.isa() {
            // SAFETY: `SimdPath::isa` is `Avx512` only where the CPU has AVX-512 F/BW/VL.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx512 if f32 => unsafe { avx512::chain::<Self, false>(b, f, out) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx512 => unsafe { avx512::chain::<Self, MIXED>(b, f, out) },
            // SAFETY: `SimdPath::isa` is `Avx2` only where the CPU has AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx2 if f32 => unsafe { avx2::chain::<Self, false>(b, f, out) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx2 => unsafe { avx2::chain::<Self, MIXED>(b, f, out) },
            _ => portable::chain::<Self, MIXED>(b, f, scratch, out),
        }
    }

    /// Bonds to the next column on path `simd` (see [`bond_forces`](super::bond_forces)).
    fn cross<const MIXED: bool>(
        simd: SimdPath,
        b: Block<Self>,
        fi: Option<Forces<Self>>,
        fj: Forces<Self>,
        scratch: Forces<Self>,
        out: &mut Vec<Candidate>,
    ) {
        #[cfg(target_arch = "x86_64")]
        let f32 = Self::PRECISION == Precision::F32;
        match simd.isa() {
            // SAFETY: `SimdPath::isa` is `Avx512` only where the CPU has AVX-512 F/BW/VL.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx512 if f32 => unsafe { avx512::cross::<Self, false>(b, fi, fj, out) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx512 => unsafe { avx512::cross::<Self, MIXED>(b, fi, fj, out) },
            // SAFETY: `SimdPath::isa` is `Avx2` only where the CPU has AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx2 if f32 => unsafe { avx2::cross::<Self, false>(b, fi, fj, out) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx2 => unsafe { avx2::cross::<Self, MIXED>(b, fi, fj, out) },
            _ => portable::cross::<Self, MIXED>(b, fi, fj, scratch, out),
        }
    }

    /// Kick and drift on path `simd` (see [`leapfrog`](super::leapfrog));
    /// with `sample = Some(dt / 2)`, also the sum over rows of the full-step
    /// |v(t)|^2 (0 without).
    fn kick_drift(simd: SimdPath, r: Rows<Self>, g: Self, kick: Self, dt: Self, sample: Option<Self>) -> f64 {
        match simd.isa() {
            // SAFETY: `SimdPath::isa` is `Avx512` only where the CPU has AVX-512 F/BW/VL.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx512 => unsafe { avx512::kick_drift::<Self>(r, g, kick, dt, sample) },
            // SAFETY: `SimdPath::isa` is `Avx2` only where the CPU has AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            VectorIsa::Avx2 => unsafe { avx2::kick_drift::<Self>(r, g, kick, dt, sample) },
            _ => portable::kick_drift(r, g, kick, dt, sample),
        }
    }

    /// Every column's step in one pass each (see [`column_pass::sweep`]), on
    /// path `simd`, which is a vector one ([`SimdPath::one_pass`]).
    #[cfg(target_arch = "x86_64")]
    fn column_pass_sweep<const MIXED: bool>(
        simd: SimdPath,
        s: column_pass::Strip<Self>,
        p: &column_pass::Params,
        ends: &mut column_pass::EndRegisters,
        out: &mut Vec<Candidate>,
        res: &mut [column_pass::Out],
    ) {
        match simd.isa() {
            // SAFETY: `SimdPath::isa` is `Avx512` only where the CPU has AVX-512 F/BW/VL.
            VectorIsa::Avx512 => unsafe { avx512::sweep::<Self, MIXED>(s, p, ends, out, res) },
            // SAFETY: `SimdPath::isa` is `Avx2` only where the CPU has AVX2 and FMA.
            VectorIsa::Avx2 => unsafe { avx2::sweep::<Self, MIXED>(s, p, ends, out, res) },
            VectorIsa::Portable => unreachable!("the one pass runs on the vector paths only"),
        }
    }
}

impl<T: Float + Paths> Real for T {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{kicked, Simd};
    use portable::{lane_sum, V2_LANES};

    /// 37 rows of made-up state (not a multiple of 8 or 16: masked tails).
    fn rows<T: Real>() -> [Vec<T>; 6] {
        std::array::from_fn(|a| {
            (0..37)
                .map(|k| T::of(((k * 7 + a * 13) % 11) as f64 * 0.173 - 0.8))
                .collect()
        })
    }

    fn run<T: Real>(simd: SimdPath, sample: Option<T>) -> ([Vec<T>; 6], f64) {
        let mut s = rows::<T>();
        let [ux, uy, vx, vy, fx, fy] = &mut s;
        let v2 = T::kick_drift(
            simd,
            Rows { ux, uy, vx, vy, fx, fy },
            T::of(0.3),
            T::of(0.01),
            T::of(0.01),
            sample,
        );
        (s, v2)
    }

    fn same_on_both_paths<T: Real + std::fmt::Debug>() {
        let half = Some(T::of(0.005));
        // The sum by hand, lane k mod 8 in row order, then pairwise.
        let s = rows::<T>();
        let mut acc = [0.0; V2_LANES];
        for k in 0..37 {
            let (wx, wy) = (
                kicked(s[2][k], s[4][k], T::of(0.3), T::of(0.005)),
                kicked(s[3][k], s[5][k], T::of(0.3), T::of(0.005)),
            );
            acc[k % V2_LANES] += (wx * wx + wy * wy).wide();
        }
        let portable = run::<T>(SimdPath::PORTABLE, half);
        assert_eq!(portable.1, lane_sum(&acc));
        // Sampling leaves the step alone.
        assert_eq!(run::<T>(SimdPath::PORTABLE, None).0, portable.0);
        for choice in [Simd::Avx512, Simd::Avx2] {
            match choice.resolve(None) {
                Ok(path) => {
                    let wide = run::<T>(path, half);
                    assert_eq!(
                        wide.1,
                        portable.1,
                        "the {} sum is the portable one to the bit",
                        path.name()
                    );
                    assert_eq!(wide.0, portable.0, "{}", path.name());
                }
                Err(_) => eprintln!("SKIPPED on this CPU (no {}): its full-step v^2 sum", choice.name()),
            }
        }
    }

    #[test]
    fn the_full_step_v2_sum_is_the_same_on_every_path_f64() {
        same_on_both_paths::<f64>();
    }

    #[test]
    fn the_full_step_v2_sum_is_the_same_on_every_path_f32() {
        same_on_both_paths::<f32>();
    }
}
