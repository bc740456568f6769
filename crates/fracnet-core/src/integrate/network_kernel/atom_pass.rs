//! One step of the mobile atoms, block by block: the forces of a block's
//! slots summed row by row (the breaking test of the step's start positions
//! fused in under rule `all`), then its kick and drift from the old
//! positions into the other buffer. Written once over the float type and
//! the path (`paths.rs`: the gathers and 1/len) and compiled three times:
//! inside an AVX-512 entry point, an AVX2 one and a plain one, where the
//! compiler turns each row's loops over the [`BLOCK`] lanes into vector
//! instructions of the path. The portable path writes no fused multiply-add
//! (none is contracted), so it computes the reference kernel's operations
//! (its trajectory to the bit in f64); the vector paths take 1/len from the
//! hardware's estimate and fuse the force factor and the force sums. Every
//! path gives the same bits for any thread count. A block with no damped
//! place kicks without the damping terms and sums no damping power (the same
//! bits, see `undamped_kick`).

use super::neighbour_table::{RestLength, Table, GATHER};
use super::paths::{self, Path};
use super::{Real, BLOCK};
use crate::breaking::Candidate;
use crate::integrate::{kicked, mean_velocity, Langevin, VectorIsa};

/// What every block of a step reads.
pub(super) struct Pass<'a, T> {
    /// The table.
    pub t: &'a Table<T>,
    /// Damping coefficient of each mobile place.
    pub g: &'a [T],
    /// Whether each block has a damped place (else its `g` is not read).
    pub g_block: &'a [bool],
    /// Network atom of each place (the thermostat's noise is drawn per atom).
    pub order: &'a [u32],
    /// Positions at the step's start, every place.
    pub ux: &'a [T],
    /// y of the same.
    pub uy: &'a [T],
    /// d*, in rest lengths.
    pub dstar: T,
    /// Whether the breaking test of the start positions is fused in.
    pub fuse: bool,
    /// Spring constant.
    pub alpha: T,
    /// The kick (dt, or dt/2 after a measurement).
    pub kick: T,
    /// The kick in f64, for the energy flows.
    pub kick64: f64,
    /// Time step.
    pub dt: T,
    /// dt/2: the full-step velocity of the sampled kinetic energy.
    pub half: T,
    /// Whether the kinetic energy is summed.
    pub want_sample: bool,
    /// The thermostat and its noise amplitude.
    pub thermostat: Option<(Langevin, f64)>,
    /// The integer step the positions are at.
    pub step: u64,
}

/// Sums of one block, added block by block in order (so that they do not
/// depend on the threads).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Sums {
    /// Sum of |v|^2 of the full-step velocities (want_sample).
    pub v2: f64,
    /// Energy the damping took.
    pub damping: f64,
    /// Energy the thermostat took.
    pub thermostat: f64,
}

/// What a run of consecutive blocks writes.
pub(super) struct Out<'a, T> {
    /// The first block.
    pub first_block: usize,
    /// New positions of the blocks' places.
    pub ux: &'a mut [T],
    /// y of the same.
    pub uy: &'a mut [T],
    /// Velocities of the blocks' places, updated in place.
    pub vx: &'a mut [T],
    /// y of the same.
    pub vy: &'a mut [T],
    /// One per block.
    pub sums: &'a mut [Sums],
    /// The bonds over d* (fused test), unsorted, a bond maybe twice.
    pub over: &'a mut Vec<Candidate>,
}

/// Force factor `alpha (len - r0) / len` (f64 and f32, as
/// [`crate::bond::Harmonic::force`]), or in mixed precision from f32 square
/// root and division.
#[inline(always)]
fn factor<T: Real, const MIXED: bool>(alpha: T, r2: T, r0: T) -> T {
    if MIXED {
        T::mixed_factor(alpha, r2, r0)
    } else {
        let len = r2.sqrt();
        alpha * (len - r0) / len
    }
}

/// [`kicked`]`(v, f, 0, kick)` as `v + kick f`, the same to the bit: `f - 0 v`
/// differs from `f` only in the sign of a zero force, and `v + kick (+-0) = v`
/// for every `v` but -0, which no velocity is (each starts at +0 or a drawn
/// value and only has kicks added to it; a sum is -0 only when both terms
/// are). As the lattice kernel kicks its undamped rows.
#[inline(always)]
fn undamped_kick<T: Real>(v: T, f: T, kick: T) -> T {
    v + kick * f
}

/// The arrays of one row of slots or of one block's places.
#[inline(always)]
fn row<T>(v: &[T], at: usize) -> &[T; BLOCK] {
    v[at..at + BLOCK].try_into().expect("a row holds a block")
}

/// The rest lengths of a row's lanes, the squares of their break lengths,
/// and `-alpha r0` (the force factor's on the vector paths).
#[derive(Clone, Copy)]
struct Lengths<T> {
    r0: [T; BLOCK],
    lim2: [T; BLOCK],
    minus_alpha_r0: [T; BLOCK],
}

impl<T: Real> Lengths<T> {
    /// `r0` on every lane, `(d* r0)^2` as each lane would compute it, and `-alpha r0`.
    #[inline(always)]
    fn of(dstar: T, alpha: T, r0: &[T; BLOCK]) -> Self {
        Self {
            r0: *r0,
            lim2: std::array::from_fn(|l| {
                let lim = dstar * r0[l];
                lim * lim
            }),
            minus_alpha_r0: std::array::from_fn(|l| T::ZERO - alpha * r0[l]),
        }
    }
}

/// Adds the forces of one row's lanes to `fx`, `fy`, from its neighbours'
/// positions `xj`, `yj` and rest vectors `ex`, `ey`; whether a bond was
/// over d* (fused test).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn row_forces<T: Real, P: Path, const MIXED: bool>(
    p: &Pass<T>,
    xj: &[T; BLOCK],
    yj: &[T; BLOCK],
    (ex, ey): (&[T; BLOCK], &[T; BLOCK]),
    len: &Lengths<T>,
    (live, brk): (u32, u32),
    (uix, uiy): (&[T; BLOCK], &[T; BLOCK]),
    (fx, fy): (&mut [T; BLOCK], &mut [T; BLOCK]),
) -> bool {
    let mut rx = [T::ZERO; BLOCK];
    let mut ry = [T::ZERO; BLOCK];
    let mut r2 = [T::ZERO; BLOCK];
    for l in 0..BLOCK {
        rx[l] = ex[l] + (xj[l] - uix[l]);
        ry[l] = ey[l] + (yj[l] - uiy[l]);
        r2[l] = rx[l] * rx[l] + ry[l] * ry[l];
    }
    let f: [T; BLOCK] = if P::EXACT {
        std::array::from_fn(|l| factor::<T, MIXED>(p.alpha, r2[l], len.r0[l]))
    } else {
        // SAFETY: the path is the one the entry point was compiled for.
        let y = unsafe { P::inv_len(&r2, MIXED) };
        // alpha - (alpha r0) / len, fused.
        std::array::from_fn(|l| len.minus_alpha_r0[l].mul_add(y[l], p.alpha))
    };
    let mut over = false;
    for l in 0..BLOCK {
        let gone = p.fuse & ((brk >> l) & 1 != 0) & (r2[l] > len.lim2[l]);
        over |= gone;
        let keep = ((live >> l) & 1 != 0) & !gone;
        if P::EXACT {
            fx[l] += if keep { f[l] * rx[l] } else { T::ZERO };
            fy[l] += if keep { f[l] * ry[l] } else { T::ZERO };
        } else {
            // A lane kept out adds 0 rx = +-0, which leaves a force sum as it
            // is (a sum from +0 is never -0).
            let f = if keep { f[l] } else { T::ZERO };
            fx[l] = f.mul_add(rx[l], fx[l]);
            fy[l] = f.mul_add(ry[l], fy[l]);
        }
    }
    over
}

/// The rest lengths of the rows' lanes, one for all or a row's own.
trait Lens<T> {
    /// The lengths of the row whose first slot is `s`.
    fn at(&self, s: usize) -> Lengths<T>;
}

/// One rest length for every bond, its lanes and break length computed once.
struct SharedLength<T>(Lengths<T>);

impl<T: Real> Lens<T> for SharedLength<T> {
    #[inline(always)]
    fn at(&self, _s: usize) -> Lengths<T> {
        self.0
    }
}

/// A rest length per slot.
struct SlotLengths<'a, T> {
    r0: &'a [T],
    dstar: T,
    alpha: T,
}

impl<T: Real> Lens<T> for SlotLengths<'_, T> {
    #[inline(always)]
    fn at(&self, s: usize) -> Lengths<T> {
        Lengths::of(self.dstar, self.alpha, row(self.r0, s))
    }
}

/// Steps the blocks of `o`.
#[inline(always)]
fn blocks<T: Real, P: Path, const MIXED: bool>(p: &Pass<T>, o: &mut Out<T>) {
    match &p.t.r0 {
        RestLength::All(r0) => {
            blocks_with::<T, P, MIXED>(p, o, SharedLength(Lengths::of(p.dstar, p.alpha, &[*r0; BLOCK])))
        }
        RestLength::Slots(r0) => blocks_with::<T, P, MIXED>(
            p,
            o,
            SlotLengths {
                r0,
                dstar: p.dstar,
                alpha: p.alpha,
            },
        ),
    }
}

/// [`blocks`] with the rest lengths `lens`.
#[inline(always)]
fn blocks_with<T: Real, P: Path, const MIXED: bool>(p: &Pass<T>, o: &mut Out<T>, lens: impl Lens<T>) {
    let t = p.t;
    for i in 0..o.sums.len() {
        let blk = o.first_block + i;
        let base = blk * BLOCK;
        let (uix, uiy) = (row(p.ux, base), row(p.uy, base));
        let mut fx = [T::ZERO; BLOCK];
        let mut fy = [T::ZERO; BLOCK];
        let mut over = false;
        let rows = t.block_row[blk] as usize..t.block_row[blk + 1] as usize;
        let heads = t.row_offset[rows.clone()].iter().zip(&t.row_rest[rows.clone()]);
        let masks = t.live[rows.clone()].iter().zip(&t.brk[rows.clone()]);
        for (k, ((&d, &(at, uniform)), (&live, &brk))) in rows.clone().zip(heads.zip(masks)) {
            let s = k * BLOCK;
            let (xj, yj) = if d != GATHER {
                // A row of one offset: `BLOCK` places from `base + d`
                // (within the places: `Table::new`; the slice is checked).
                let at = (base as i64 + i64::from(d)) as usize;
                (*row(p.ux, at), *row(p.uy, at))
            } else {
                let nbr = row(&t.nbr, s);
                // SAFETY: `Table::new` writes only kernel places (below 2^31:
                // the kernel refuses more) into `nbr`, and the position arrays
                // hold every place; the path is the one the entry point was
                // compiled for.
                unsafe { (P::gather(nbr, p.ux), P::gather(nbr, p.uy)) }
            };
            let at = at as usize;
            let (ex, ey) = if uniform {
                ([t.ex[at]; BLOCK], [t.ey[at]; BLOCK])
            } else {
                (*row(&t.ex, at), *row(&t.ey, at))
            };
            let len = lens.at(s);
            over |= row_forces::<T, P, MIXED>(
                p,
                &xj,
                &yj,
                (&ex, &ey),
                &len,
                (live, brk),
                (uix, uiy),
                (&mut fx, &mut fy),
            );
        }
        if over {
            for k in rows {
                for l in 0..BLOCK {
                    let s = k * BLOCK + l;
                    let j = t.nbr[s] as usize;
                    let (ex, ey) = t.rest_of(s);
                    let rx = ex + (p.ux[j] - uix[l]);
                    let ry = ey + (p.uy[j] - uiy[l]);
                    let r2 = rx * rx + ry * ry;
                    let lim = p.dstar * t.rest_length(s);
                    if t.breakable(s) && r2 > lim * lim {
                        o.over.push(Candidate {
                            bond: t.bond[s],
                            r2: r2.wide(),
                        });
                    }
                }
            }
        }
        let loc = i * BLOCK;
        let undamped = [T::ZERO; BLOCK];
        let g = if p.g_block[blk] { row(p.g, base) } else { &undamped };
        let vx: &mut [T; BLOCK] = (&mut o.vx[loc..loc + BLOCK]).try_into().expect("a block");
        let vy: &mut [T; BLOCK] = (&mut o.vy[loc..loc + BLOCK]).try_into().expect("a block");
        let nux: &mut [T; BLOCK] = (&mut o.ux[loc..loc + BLOCK]).try_into().expect("a block");
        let nuy: &mut [T; BLOCK] = (&mut o.uy[loc..loc + BLOCK]).try_into().expect("a block");
        let mut sums = Sums::default();
        if let Some((l, amp)) = p.thermostat {
            for k in 0..BLOCK {
                let a = p.order[base + k];
                if a == super::renumber::PADDING {
                    continue;
                }
                let (v0x, v0y, gk) = (vx[k].wide(), vy[k].wide(), g[k].wide());
                let [lx, ly] = l.force(amp, [v0x, v0y], p.step, a as usize, 0);
                let f_x = T::of(fx[k].wide() + lx);
                let f_y = T::of(fy[k].wide() + ly);
                let (mx, my) = (
                    mean_velocity(v0x, f_x.wide(), gk, p.kick64),
                    mean_velocity(v0y, f_y.wide(), gk, p.kick64),
                );
                sums.thermostat -= p.kick64 * (lx * mx + ly * my);
                sums.damping += p.kick64 * gk * (v0x * mx + v0y * my);
                if p.want_sample {
                    let (wx, wy) = (kicked(vx[k], f_x, g[k], p.half), kicked(vy[k], f_y, g[k], p.half));
                    sums.v2 += (wx * wx + wy * wy).wide();
                }
                let (nvx, nvy) = (kicked(vx[k], f_x, g[k], p.kick), kicked(vy[k], f_y, g[k], p.kick));
                vx[k] = nvx;
                vy[k] = nvy;
                nux[k] = uix[k] + p.dt * nvx;
                nuy[k] = uiy[k] + p.dt * nvy;
            }
        } else if !p.g_block[blk] {
            // No damped place: v + kick f, the bits of `kicked` with g = 0
            // (see `undamped_kick`), and no damping power to sum.
            // The sampled |v|^2 in a loop of its own, so that the kick's runs
            // on whole registers of `T` (not on the f64 lanes of the sum).
            if p.want_sample {
                let v2: [f64; BLOCK] = std::array::from_fn(|k| {
                    let (wx, wy) = (undamped_kick(vx[k], fx[k], p.half), undamped_kick(vy[k], fy[k], p.half));
                    (wx * wx + wy * wy).wide()
                });
                for v in v2 {
                    sums.v2 += v;
                }
            }
            for k in 0..BLOCK {
                let (nvx, nvy) = (undamped_kick(vx[k], fx[k], p.kick), undamped_kick(vy[k], fy[k], p.kick));
                vx[k] = nvx;
                vy[k] = nvy;
                nux[k] = uix[k] + p.dt * nvx;
                nuy[k] = uiy[k] + p.dt * nvy;
            }
        } else {
            let mut v2 = [0.0f64; BLOCK];
            let mut damping = [0.0f64; BLOCK];
            for k in 0..BLOCK {
                let (v0x, v0y) = (vx[k], vy[k]);
                if p.want_sample {
                    let (wx, wy) = (kicked(v0x, fx[k], g[k], p.half), kicked(v0y, fy[k], g[k], p.half));
                    v2[k] = (wx * wx + wy * wy).wide();
                }
                let gk = g[k].wide();
                let (mx, my) = (
                    mean_velocity(v0x.wide(), fx[k].wide(), gk, p.kick64),
                    mean_velocity(v0y.wide(), fy[k].wide(), gk, p.kick64),
                );
                damping[k] = p.kick64 * gk * (v0x.wide() * mx + v0y.wide() * my);
                let (nvx, nvy) = (kicked(v0x, fx[k], g[k], p.kick), kicked(v0y, fy[k], g[k], p.kick));
                vx[k] = nvx;
                vy[k] = nvy;
                nux[k] = uix[k] + p.dt * nvx;
                nuy[k] = uiy[k] + p.dt * nvy;
            }
            for k in 0..BLOCK {
                sums.v2 += v2[k];
                sums.damping += damping[k];
            }
        }
        o.sums[i] = sums;
    }
}

/// Entry points compiled with an instruction set's features.
#[cfg(target_arch = "x86_64")]
macro_rules! entry_point {
    ($name:ident, $path:ident, $features:literal) => {
        /// [`blocks`] compiled for the features named.
        ///
        /// # Safety
        /// The CPU must have the features.
        #[target_feature(enable = $features)]
        unsafe fn $name<T: Real, const MIXED: bool>(p: &Pass<T>, o: &mut Out<T>) {
            blocks::<T, paths::$path, MIXED>(p, o)
        }
    };
}

#[cfg(target_arch = "x86_64")]
entry_point!(avx512, Avx512, "avx512f,avx512bw,avx512vl,avx512dq,fma");
#[cfg(target_arch = "x86_64")]
entry_point!(avx2, Avx2, "avx2,fma");

/// Steps the blocks of `o` on the path `isa` (resolved against the CPU by
/// [`crate::integrate::Simd::resolve`]).
pub(super) fn run<T: Real>(isa: VectorIsa, mixed: bool, p: &Pass<T>, o: &mut Out<T>) {
    match (isa, mixed) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: a path names AVX-512 only where the CPU has it (`SimdPath`).
        (VectorIsa::Avx512, false) => unsafe { avx512::<T, false>(p, o) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (VectorIsa::Avx512, true) => unsafe { avx512::<T, true>(p, o) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: a path names AVX2 only where the CPU has AVX2 and FMA.
        (VectorIsa::Avx2, false) => unsafe { avx2::<T, false>(p, o) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (VectorIsa::Avx2, true) => unsafe { avx2::<T, true>(p, o) },
        (_, false) => blocks::<T, paths::Plain, false>(p, o),
        (_, true) => blocks::<T, paths::Plain, true>(p, o),
    }
}
