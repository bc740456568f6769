//! The entry points of the vector kernels, one set per instruction set:
//! each an `unsafe fn` compiled with that set's `#[target_feature]`s around
//! the generic bodies of `vector.rs` and `column_pass.rs` (which are
//! `#[inline(always)]`, and so compiled with those features inside them).
//! Only [`dispatch`](super::super::dispatch) calls them, with a
//! [`SimdPath`](crate::integrate::SimdPath) that found the features on this CPU.

/// The entry points of instruction set `$isa`, compiled with `$features`.
macro_rules! entry_points {
    ($module:ident, $isa:ident, $features:literal, $doc:literal) => {
        #[doc = $doc]
        pub(in crate::integrate::lattice_kernel) mod $module {
            use super::super::super::bond_forces::{Block, Forces};
            use super::super::super::leapfrog::Rows;
            use super::super::column_pass::{self, EndRegisters, Out, Params, Strip};
            use super::super::registers::{$isa, Lanes};
            use super::super::vector;
            use crate::breaking::Candidate;

            /// Bonds within a column ([`vector::chain`]).
            ///
            /// # Safety
            /// The CPU has these entry points' features.
            #[target_feature(enable = $features)]
            pub(in crate::integrate::lattice_kernel) unsafe fn chain<L: Lanes<$isa>, const MIXED: bool>(
                b: Block<L>,
                f: Forces<L>,
                out: &mut Vec<Candidate>,
            ) {
                // SAFETY: the features are enabled here and on this CPU (the caller's word).
                unsafe { vector::chain::<$isa, L, MIXED>(b, f, out) }
            }

            /// Bonds to the next column ([`vector::cross`]).
            ///
            /// # Safety
            /// The CPU has these entry points' features.
            #[target_feature(enable = $features)]
            pub(in crate::integrate::lattice_kernel) unsafe fn cross<L: Lanes<$isa>, const MIXED: bool>(
                b: Block<L>,
                fi: Option<Forces<L>>,
                fj: Forces<L>,
                out: &mut Vec<Candidate>,
            ) {
                // SAFETY: the features are enabled here and on this CPU (the caller's word).
                unsafe { vector::cross::<$isa, L, MIXED>(b, fi, fj, out) }
            }

            /// Kick and drift ([`vector::kick_drift`]).
            ///
            /// # Safety
            /// The CPU has these entry points' features.
            #[target_feature(enable = $features)]
            pub(in crate::integrate::lattice_kernel) unsafe fn kick_drift<L: Lanes<$isa>>(
                r: Rows<L>,
                g: L,
                kick: L,
                dt: L,
                sample: Option<L>,
            ) -> f64 {
                // SAFETY: the features are enabled here and on this CPU (the caller's word).
                unsafe { vector::kick_drift::<$isa, L>(r, g, kick, dt, sample) }
            }

            /// Every column's step of a strip in one pass each ([`column_pass::sweep`]).
            ///
            /// # Safety
            /// The CPU has these entry points' features.
            #[target_feature(enable = $features)]
            pub(in crate::integrate::lattice_kernel) unsafe fn sweep<L: Lanes<$isa>, const MIXED: bool>(
                s: Strip<L>,
                p: &Params,
                ends: &mut EndRegisters,
                out: &mut Vec<Candidate>,
                res: &mut [Out],
            ) {
                // SAFETY: the features are enabled here and on this CPU (the caller's word).
                unsafe { column_pass::sweep::<$isa, L, MIXED>(s, p, ends, out, res) }
            }
        }
    };
}

entry_points!(
    avx512,
    Avx512,
    "avx512f,avx512bw,avx512vl",
    "The AVX-512 entry points (F, BW and VL)."
);
entry_points!(
    avx2,
    Avx2,
    "avx2,fma",
    "The AVX2 entry points (AVX2 and FMA: x86-64-v3)."
);
