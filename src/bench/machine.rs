//! What this machine's cores can do for the kernel: the vector
//! instructions an atom's step takes on each path (counted by hand from the
//! source), the ports' costs of the slow ones and the clock, measured, and
//! from them the compute floor of a step.

use crate::integrate::{Precision, VectorIsa};
use serde::Serialize;
use std::time::Instant;

/// Vector FP instructions per atom-step of path `isa` in `precision`, each
/// counted as one slot of the multiply rate [`vector_rate`] measures for
/// that path's registers (loads, stores and integer bookkeeping left out).
///
/// **AVX-512** (`lanes/column_pass.rs`, the one pass over a column's rows;
/// `objdump -d` of its loop over whole registers agrees): a register of
/// bonds costs 13 + 3 per Newton step (r: 4, r^2: 3, the breaking test's
/// compare: 1, 1/len: 1 + 1 and 3 per Newton step, factor: 1, force: 2; two
/// Newton steps in f64, one in `mixed` and f32, where the last step folded
/// into the factor leaves no r^2/2 to take: one less), less one in f32 where
/// r^2 is one multiply and one fused multiply-add; three registers of bonds
/// per register of atoms, less one for the chain's r (its rest vector has no
/// x); the chain's share of the atoms adds 6 (two lane shifts, two
/// subtractions, two additions), the diagonals' 10 (four additions to the
/// owners; two lane shifts and four subtractions for the partners), kick and
/// drift 8 (no damping in the interior: v + kick f, then u + dt v; 4 fused in
/// f32); all per register of 8 (f64) or 16 (f32) atoms. f64: 10.0, mixed:
/// 8.5, f32: 3.8.
///
/// **AVX2** (the same pass, `avx2_registers.rs`): the same operations, and
/// per register of bonds 4 more (the alive bytes widened and compared with
/// zero: 2; the `and` that zeroes the dead lanes, which AVX-512 does in the
/// masked multiply-add: 1; `vtestp` after the breaking test's compare: 1),
/// one Newton step more in f64 (three), `mixed` and f32 (two), and in f64
/// and `mixed` 2 for the conversions to f32 and back around `vrsqrtps`; per
/// register of atoms 4 more (each of the four lane shifts is two
/// instructions); per register of 4 (f64) or 8 (f32) atoms. f64: 27.75,
/// mixed: 25.5, f32: 11.1.
///
/// **Portable** (`lanes/portable.rs`, four sweeps per column through a
/// buffer; `wide` on 128-bit registers: SSE2 on x86-64, NEON on aarch64): a
/// register of bonds costs 22 (r: 4, r^2: 3, the square root: 1, the factor
/// alpha (len - 1) / len: 3, the alive bytes to a mask: 3, the breaking
/// test: 3, the select: 3, force: 2; `mixed`: the same count, its square
/// root and division in f32 among conversions counted as 2 more), and adding
/// it to the atoms 4 (two coordinates, owner and partner); three blocks per
/// atom, then kick and drift 12 per register of atoms (v + kick (f - g v)
/// and u + dt v in each coordinate, unfused); per register of 2 (f64) or 4
/// (f32) lanes. f64: 45.0, mixed: 48.0, f32: 22.5. The square root and the
/// division are counted as one slot each: what they cost beyond it shows
/// in the ratio.
pub fn vector_ops_per_atom(isa: VectorIsa, precision: Precision) -> f64 {
    match isa {
        VectorIsa::Avx512 => {
            let (block, lanes) = block_and_lanes(precision);
            let kick_drift = if precision == Precision::F32 { 4.0 } else { 8.0 };
            (3.0 * block - 1.0 + 6.0 + 10.0 + kick_drift) / lanes
        }
        VectorIsa::Avx2 => {
            let (newton, fused, convert, lanes) = match precision {
                Precision::F64 => (3.0, 0.0, 2.0, 4.0),
                Precision::Mixed => (2.0, 0.0, 2.0, 4.0),
                Precision::F32 => (2.0, 1.0, 0.0, 8.0),
            };
            let block = 12.0 + 1.0 + 3.0 * newton - fused + 4.0 + convert;
            let kick_drift = if precision == Precision::F32 { 4.0 } else { 8.0 };
            (3.0 * block - 1.0 + 6.0 + 10.0 + 4.0 + kick_drift) / lanes
        }
        VectorIsa::Portable => {
            let (block, lanes) = match precision {
                Precision::F64 => (22.0, 2.0),
                Precision::Mixed => (24.0, 2.0),
                Precision::F32 => (22.0, 4.0),
            };
            (3.0 * (block + 4.0) + 12.0) / lanes
        }
    }
}

/// The instructions of one register of bonds of the AVX-512 path
/// ([`vector_ops_per_atom`]) and the atoms per register.
fn block_and_lanes(precision: Precision) -> (f64, f64) {
    let (newton, fused, lanes) = match precision {
        Precision::F64 => (2.0, 0.0, 8.0),
        Precision::Mixed => (1.0, 0.0, 8.0),
        Precision::F32 => (1.0, 1.0, 16.0),
    };
    let half_r2 = if newton > 1.0 { 1.0 } else { 0.0 };
    (12.0 + half_r2 + 3.0 * newton - fused, lanes)
}

/// The port slots per atom-step of the AVX-512 path: the instructions of
/// [`vector_ops_per_atom`], each reciprocal square root and breaking test at
/// its measured cost in multiply slots instead of one ([`PortCosts`]), and the
/// three alive-mask byte tests per register that the count leaves out.
pub fn port_slots_per_atom(precision: Precision, c: &PortCosts) -> f64 {
    let (_, lanes) = block_and_lanes(precision);
    let rsqrt = match precision {
        Precision::F32 => c.rsqrt14_ps,
        Precision::F64 | Precision::Mixed => c.rsqrt14_pd,
    };
    // Never below the count: a measurement that a neighbour's load made
    // noisy can put an instruction under the slot it takes at least.
    let extra = 3.0 * ((rsqrt - 1.0).max(0.0) + (c.compare_and_test - 1.0).max(0.0) + c.byte_test.max(0.0));
    vector_ops_per_atom(VectorIsa::Avx512, precision) + extra / lanes
}

/// The compute floor of `atoms` atom-steps of path `isa` on `threads`
/// cores: the vector instructions of [`vector_ops_per_atom`] at `rate` per
/// ns per core (see [`vector_rate`]), ms per step.
pub fn compute_floor_ms(atoms: usize, isa: VectorIsa, precision: Precision, threads: usize, rate: f64) -> f64 {
    floor_ms_of(atoms, vector_ops_per_atom(isa, precision), threads, rate)
}

/// `per_atom` multiply slots on each of `atoms` at `rate` per ns on each of
/// `threads` cores, ms.
pub(super) fn floor_ms_of(atoms: usize, per_atom: f64, threads: usize, rate: f64) -> f64 {
    atoms as f64 * per_atom / (rate * 1e9) * 1e3 / threads.max(1) as f64
}

/// How many independent multiplies of the registers of path `isa` one core
/// completes per ns now (`None` where the CPU lacks the path): 512-bit
/// `vmulps` for AVX-512, 256-bit for AVX2, 128-bit `wide` multiplies (SSE2,
/// NEON) for the portable path; twelve independent chains (more than the
/// FP ports times their cycles of latency, so only the ports limit), the
/// best of seven runs of 4e5 rounds (about 2 ms each, so that the
/// neighbours' share of the core is mostly left out). Two per cycle on the
/// cores measured so far, at the clock the core runs that code at: the
/// issue rate the floors assume, measured instead of read from the nominal
/// clock.
pub fn vector_rate(isa: VectorIsa) -> Option<f64> {
    const ROUNDS: usize = 400_000;
    let chains: fn(usize) -> f32 = match isa {
        VectorIsa::Portable => portable_multiply_chains,
        #[cfg(target_arch = "x86_64")]
        VectorIsa::Avx2 if crate::integrate::simd::avx2_available() => |n| {
            // SAFETY: the CPU has AVX2 (checked in the guard).
            unsafe { multiply_chains_256(n) }
        },
        #[cfg(target_arch = "x86_64")]
        VectorIsa::Avx512 if crate::integrate::simd::avx512_available() => |n| {
            // SAFETY: the CPU has AVX-512 F (checked in the guard).
            unsafe { multiply_chains(n) }
        },
        _ => return None,
    };
    let best = (0..7)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(chains(ROUNDS));
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min);
    Some(12.0 * ROUNDS as f64 / best / 1e9)
}

/// Twelve chains of `rounds` dependent 512-bit multiplies each.
///
/// # Safety
/// The CPU has AVX-512 F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
unsafe fn multiply_chains(rounds: usize) -> f32 {
    use std::arch::x86_64::*;
    let a = _mm512_set1_ps(std::hint::black_box(1.000_000_1));
    let mut x = [_mm512_set1_ps(1.0); 12];
    for _ in 0..rounds {
        for x in x.iter_mut() {
            *x = _mm512_mul_ps(*x, a);
        }
    }
    let s = x.iter().fold(_mm512_setzero_ps(), |s, &x| _mm512_add_ps(s, x));
    _mm512_reduce_add_ps(s)
}

/// Twelve chains of `rounds` dependent 256-bit multiplies each.
///
/// # Safety
/// The CPU has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn multiply_chains_256(rounds: usize) -> f32 {
    use std::arch::x86_64::*;
    let a = _mm256_set1_ps(std::hint::black_box(1.000_000_1));
    // Twelve different starts: no two chains are the same computation.
    let mut x: [__m256; 12] = std::array::from_fn(|i| _mm256_set1_ps(1.0 + i as f32 * 1e-3));
    for _ in 0..rounds {
        for x in x.iter_mut() {
            *x = _mm256_mul_ps(*x, a);
        }
    }
    let s = x.iter().fold(_mm256_setzero_ps(), |s, &x| _mm256_add_ps(s, x));
    let mut l = [0.0f32; 8];
    // SAFETY: `l` holds eight f32; AVX is enabled here.
    unsafe { _mm256_storeu_ps(l.as_mut_ptr(), s) };
    l.iter().sum()
}

/// Twelve chains of `rounds` dependent multiplies of `wide`'s four f32
/// lanes each (what the portable path's registers are).
fn portable_multiply_chains(rounds: usize) -> f32 {
    use wide::f32x4;
    let a = f32x4::splat(std::hint::black_box(1.000_000_1));
    // Twelve different starts: no two chains are the same computation.
    let mut x: [f32x4; 12] = std::array::from_fn(|i| f32x4::splat(1.0 + i as f32 * 1e-3));
    for _ in 0..rounds {
        for x in x.iter_mut() {
            *x *= a;
        }
    }
    x.iter().fold(f32x4::splat(0.0), |s, &x| s + x).reduce_add()
}

/// What the instructions of the kernel that are not plain 512-bit
/// arithmetic cost on the two vector ports, in multiply slots (the port time
/// of one independent `vmulps`), measured: four of them next to sixteen
/// independent multiplies per round, the time they add to the multiplies
/// alone, per instruction (the best of five runs each). The count of
/// [`vector_ops_per_atom`] takes each reciprocal square root and each
/// compare of the breaking test as one slot, the mask test after it and the
/// byte tests of the alive masks as none.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct PortCosts {
    /// `vrsqrt14ps` (f32): the 14-bit reciprocal square root.
    pub rsqrt14_ps: f64,
    /// `vrsqrt14pd` (f64 and `mixed`).
    pub rsqrt14_pd: f64,
    /// A compare into a mask register and `kortestw` of it (the fused breaking test).
    pub compare_and_test: f64,
    /// `vptestmb` of sixteen bytes (an alive mask).
    pub byte_test: f64,
    /// `vpermt2ps`, the lane shift of the chain and the diagonals (counted as 1).
    pub lane_shift: f64,
}

/// [`PortCosts`] on this core now (`None` without AVX-512).
pub fn port_costs() -> Option<PortCosts> {
    #[cfg(target_arch = "x86_64")]
    if crate::integrate::simd::avx512_available() {
        let best = |f: unsafe fn(u64)| {
            (0..5)
                .map(|_| {
                    let t = Instant::now();
                    // SAFETY: the CPU has AVX-512 F/BW/VL (checked above).
                    unsafe { f(PORT_ROUNDS) };
                    t.elapsed().as_secs_f64()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let alone = best(port_loops::multiplies);
        let slot = alone / 16.0;
        // The time the four instructions add to the round, in slots, per instruction.
        let cost = |t: f64| (t - alone) / slot / 4.0;
        return Some(PortCosts {
            rsqrt14_ps: cost(best(port_loops::rsqrt14_ps)),
            rsqrt14_pd: cost(best(port_loops::rsqrt14_pd)),
            compare_and_test: cost(best(port_loops::compare_and_test)),
            byte_test: cost(best(port_loops::byte_test)),
            lane_shift: cost(best(port_loops::lane_shift)),
        });
    }
    None
}

/// Rounds of each loop of [`port_costs`] (~2 ms each at two multiplies per ns).
#[cfg(target_arch = "x86_64")]
const PORT_ROUNDS: u64 = 200_000;

/// The loops [`port_costs`] times: sixteen independent multiplies per
/// round, alone or with four of the instruction measured (independent of
/// each other and of the multiplies).
#[cfg(target_arch = "x86_64")]
mod port_loops {
    use std::arch::asm;

    macro_rules! port_loop {
        ($name:ident, [$($extra:literal),*]) => {
            /// # Safety
            /// The CPU has AVX-512 F/BW/VL.
            #[target_feature(enable = "avx512f,avx512bw,avx512vl")]
            pub(super) unsafe fn $name(rounds: u64) {
                // SAFETY: the instructions are AVX-512 F/BW/VL, which the
                // caller vouches for; they touch no memory and no stack, and
                // every register they write is declared clobbered.
                unsafe { asm!(
                    "vxorps zmm8, zmm8, zmm8",
                    "vxorps zmm9, zmm9, zmm9",
                    "vxorps xmm22, xmm22, xmm22",
                    "2:",
                    $($extra,)*
                    "vmulps zmm0, zmm8, zmm9", "vmulps zmm1, zmm8, zmm9", "vmulps zmm2, zmm8, zmm9", "vmulps zmm3, zmm8, zmm9",
                    "vmulps zmm4, zmm8, zmm9", "vmulps zmm5, zmm8, zmm9", "vmulps zmm6, zmm8, zmm9", "vmulps zmm7, zmm8, zmm9",
                    "vmulps zmm10, zmm8, zmm9", "vmulps zmm11, zmm8, zmm9", "vmulps zmm12, zmm8, zmm9", "vmulps zmm13, zmm8, zmm9",
                    "vmulps zmm14, zmm8, zmm9", "vmulps zmm15, zmm8, zmm9", "vmulps zmm16, zmm8, zmm9", "vmulps zmm17, zmm8, zmm9",
                    "dec {n}",
                    "jnz 2b",
                    n = inout(reg) rounds => _,
                    out("zmm0") _, out("zmm1") _, out("zmm2") _, out("zmm3") _, out("zmm4") _, out("zmm5") _,
                    out("zmm6") _, out("zmm7") _, out("zmm8") _, out("zmm9") _, out("zmm10") _, out("zmm11") _,
                    out("zmm12") _, out("zmm13") _, out("zmm14") _, out("zmm15") _, out("zmm16") _, out("zmm17") _,
                    out("zmm18") _, out("zmm19") _, out("zmm20") _, out("zmm21") _, out("zmm22") _,
                    out("k1") _, out("k2") _, out("k3") _, out("k4") _,
                    options(nostack),
                ) };
            }
        };
    }

    port_loop!(multiplies, []);
    port_loop!(
        rsqrt14_ps,
        [
            "vrsqrt14ps zmm18, zmm8",
            "vrsqrt14ps zmm19, zmm8",
            "vrsqrt14ps zmm20, zmm8",
            "vrsqrt14ps zmm21, zmm8"
        ]
    );
    port_loop!(
        rsqrt14_pd,
        [
            "vrsqrt14pd zmm18, zmm8",
            "vrsqrt14pd zmm19, zmm8",
            "vrsqrt14pd zmm20, zmm8",
            "vrsqrt14pd zmm21, zmm8"
        ]
    );
    port_loop!(
        compare_and_test,
        [
            "vcmpps k1, zmm8, zmm9, 14",
            "kortestw k1, k1",
            "vcmpps k2, zmm8, zmm9, 14",
            "kortestw k2, k2",
            "vcmpps k3, zmm8, zmm9, 14",
            "kortestw k3, k3",
            "vcmpps k4, zmm8, zmm9, 14",
            "kortestw k4, k4"
        ]
    );
    port_loop!(
        lane_shift,
        [
            "vpermt2ps zmm18, zmm22, zmm9",
            "vpermt2ps zmm19, zmm22, zmm9",
            "vpermt2ps zmm20, zmm22, zmm9",
            "vpermt2ps zmm21, zmm22, zmm9"
        ]
    );
    port_loop!(
        byte_test,
        [
            "vptestmb k1, xmm22, xmm22",
            "vptestmb k2, xmm22, xmm22",
            "vptestmb k3, xmm22, xmm22",
            "vptestmb k4, xmm22, xmm22"
        ]
    );
}

/// Nominal clock from /proc/cpuinfo, GHz.
pub fn clock_ghz() -> Option<f64> {
    let info = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("cpu MHz"))?;
    let mhz: f64 = line.split(':').nth(1)?.trim().parse().ok()?;
    (mhz > 0.0).then_some(mhz / 1e3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_ports_add_no_slots_and_costly_ones_add_theirs() {
        // Costs of one slot each and a free byte test: the slots are the count.
        let free = PortCosts {
            rsqrt14_ps: 1.0,
            rsqrt14_pd: 1.0,
            compare_and_test: 1.0,
            byte_test: 0.0,
            lane_shift: 1.0,
        };
        for p in [Precision::F64, Precision::Mixed, Precision::F32] {
            assert_eq!(port_slots_per_atom(p, &free), vector_ops_per_atom(VectorIsa::Avx512, p));
        }
        // rsqrt at 3 slots, compare and test at 2, byte tests at 1: 3 (2 + 1 + 1)
        // = 12 slots more per register of 16 f32 atoms.
        let measured = PortCosts {
            rsqrt14_ps: 3.0,
            rsqrt14_pd: 3.0,
            compare_and_test: 2.0,
            byte_test: 1.0,
            lane_shift: 1.0,
        };
        assert_eq!(port_slots_per_atom(Precision::F32, &measured), (61.0 + 12.0) / 16.0);
        // Costs measured under the count (noise) leave the count as it is.
        let noisy = PortCosts {
            rsqrt14_ps: 0.8,
            rsqrt14_pd: 0.8,
            compare_and_test: 0.9,
            byte_test: -0.1,
            lane_shift: 0.8,
        };
        assert_eq!(
            port_slots_per_atom(Precision::F64, &noisy),
            vector_ops_per_atom(VectorIsa::Avx512, Precision::F64)
        );
    }
}
