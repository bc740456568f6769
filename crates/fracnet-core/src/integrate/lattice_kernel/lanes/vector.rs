//! The vector kernels: bond forces and leap-frog, written once over the
//! [`Lanes`] of a register of an instruction set `I` (AVX-512: eight f64 or
//! sixteen f32; AVX2: four f64 or eight f32).
//!
//! The generic bodies and the lane operations are `#[inline(always)]`; the
//! entry points of each instruction set (`entry_points.rs`) are `unsafe fn`s
//! compiled with its `#[target_feature]`s, so that these bodies are compiled
//! inside them with those features. The kernel calls an entry point only
//! with a [`SimdPath`](crate::integrate::SimdPath) that found the features
//! on this CPU.
//!
//! Per block of bonds: `r = e + (u_j - u_i)` and `r^2` (as
//! [`stretch`](crate::integrate::stretch); see [`Lanes::madd`]), the alive
//! mask from the bytes,
//! the fused breaking check, then `s = alpha (1 - y)` with `y = 1/len` from
//! the hardware's estimate of the reciprocal square root ([`Lanes::rsqrt_estimate`]:
//! 14 bits on AVX-512, 12 on AVX2) refined by Newton steps
//! `y <- y (3/2 - r^2 y^2 / 2)`, each of which doubles the correct bits
//! ([`Lanes::newton_steps`]; AVX-512: two for f64, relative error ~1e-16, one
//! for `mixed`, ~1e-8, and for f32, ~28 bits, beyond its 24; AVX2 one more
//! where the precision needs it), the forces added to the atoms in the same
//! pass. No division, no square root, no scalar tail: the last lanes are masked.
//!
//! **Fused multiply-add in f32 only.** The f64 lanes round every product
//! and sum as the bond-list kernel does, so that the f64 kernels keep its
//! bits; f32 has no such twin (its portable path takes IEEE square roots and
//! divisions, other bits already), and there `r^2`, the kick and the drift
//! are fused ([`Lanes::madd`], [`Lanes::kicked`], [`Lanes::kick`]): seven
//! instructions fewer per register of atoms (`r^2` in each of the
//! three blocks of bonds, the kick and the drift of each coordinate), one
//! rounding fewer each.

use super::super::bond_forces::{Block, Forces, INTACT};
use super::super::float::Float;
use super::super::leapfrog::Rows;
use super::registers::{lanes, Isa, Lanes};
use crate::breaking::Candidate;

/// The forces of bonds `k..k + N` of `b` (lanes `m`): (bx, by), zero on
/// dead and masked lanes and on bonds over threshold, which are reported.
///
/// # Safety
/// The instructions of `I` on this CPU; lanes of `m` in bounds of all of `b`'s slices.
#[inline(always)]
unsafe fn bonds<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool>(
    b: &Block<L>,
    k: usize,
    m: u32,
    out: &mut Vec<Candidate>,
) -> [L::V; 2] {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let load = |v: &[L]| L::loadu(m, v.as_ptr().add(k));
        let ui = [load(b.ui[0]), load(b.ui[1])];
        let uj = [load(b.uj[0]), load(b.uj[1])];
        let live = L::nonzero_bytes(m, b.alive.as_ptr().add(k));
        let fuse = b
            .fuse
            .filter(|_| FUSE)
            .map(|f| (f.lim2, f.dir, f.first_atom + k, b.alive.as_ptr().add(k)));
        bond_forces::<I, L, MIXED, FUSE>(b.alpha, b.e, ui, uj, live, fuse, out)
    }
}

/// The forces (bx, by) of the bonds of rest vector `e` between the lanes of
/// `ui` and `uj`, on the lanes `live` (zero elsewhere and on bonds longer
/// than `sqrt(lim2)` of `fuse = (lim2, dir, atom of lane 0, alive bytes
/// from lane 0)`, which are reported, but for grip bonds). Plain numbers,
/// not a [`Fuse`](super::super::bond_forces::Fuse): a struct for the cold
/// call was built on the stack at every register (three stores per block).
///
/// # Safety
/// The instructions of `I` on this CPU; the alive bytes of `fuse` in bounds on the lanes of `live`.
#[inline(always)]
pub(in crate::integrate::lattice_kernel) unsafe fn bond_forces<
    I: Isa,
    L: Lanes<I>,
    const MIXED: bool,
    const FUSE: bool,
>(
    alpha: f64,
    e: [f64; 2],
    ui: [L::V; 2],
    uj: [L::V; 2],
    mut live: L::Live,
    fuse: Option<(f64, usize, usize, *const u8)>,
    out: &mut Vec<Candidate>,
) -> [L::V; 2] {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        // `stretch`'s r = e + (uj - ui), r^2 = rx^2 + ry^2, but for the chain
        // (e = (0, 1)) rx = uj - ui: it differs from 0 + (uj - ui) only when that
        // is -0, and then only in the sign of a zero force, which no velocity
        // feels (`column_pass::kick`); the y forces (the clamps') are untouched.
        let d = [uj[0] - ui[0], uj[1] - ui[1]];
        let rx = if e[0] == 0.0 {
            d[0]
        } else {
            L::splat(L::of(e[0])) + d[0]
        };
        let ry = L::splat(L::of(e[1])) + d[1];
        let r2 = L::madd(ry, ry, rx * rx);
        if let Some((lim2, dir, first, alive)) = fuse.filter(|_| FUSE) {
            let over = L::cmp_gt(live, r2, L::splat(L::of(lim2)));
            if over != 0 {
                let mut v = [L::ZERO; 16];
                L::storeu(L::ALL, v.as_mut_ptr(), r2);
                live = L::without(live, report(dir, first, over, &v[..L::N], alive, out));
            }
        }
        // Masked lanes have r^2 = |e|^2 = 1: no infinities.
        let mut y = L::rsqrt_estimate(r2);
        let steps = L::newton_steps(MIXED);
        if steps > 1 {
            let (h, three_halves) = (L::splat(L::of(0.5)) * r2, L::splat(L::of(1.5)));
            for _ in 1..steps {
                y = y * L::fnmadd(h, y * y, three_halves);
            }
        }
        // The last step doubled, w = y (3 - r^2 y^2) = 2 y (3/2 - (r^2/2) y^2),
        // and s = alpha - (alpha/2) w: scaling by 2 is exact and commutes with
        // rounding, so each rounded result is twice the undoubled one and s keeps
        // every bit of alpha - alpha y', with no r^2/2 to take where this is the
        // only step (f32, `mixed`).
        let w = y * L::fnmadd(r2, y * y, L::splat(L::of(3.0)));
        let s = L::maskz_fnmadd(live, L::splat(L::of(0.5 * alpha)), w, L::splat(L::of(alpha)));
        [s * rx, s * ry]
    }
}

/// The rare lanes over threshold (rule `all`, checked in the force pass):
/// they break before this step's forces, but for grip bonds (their byte in
/// `alive` is not [`INTACT`]), which keep theirs. Returns the lanes reported.
///
/// # Safety
/// `alive` in bounds on the lanes of `over`.
#[cold]
#[inline(never)]
unsafe fn report<T: Float>(
    dir: usize,
    first: usize,
    over: u32,
    r2: &[T],
    alive: *const u8,
    out: &mut Vec<Candidate>,
) -> u32 {
    let mut reported = 0;
    for (l, r2) in r2.iter().enumerate().filter(|&(l, _)| over & (1 << l) != 0) {
        // SAFETY: lane l is one of `over`'s, in bounds by this function's `# Safety`.
        if unsafe { *alive.add(l) } == INTACT {
            reported |= 1 << l;
            out.push(Candidate {
                bond: (3 * (first + l) + dir) as u32,
                r2: r2.wide(),
            });
        }
    }
    reported
}

/// `f[k..k + N] += d` on lanes `m`.
///
/// # Safety
/// The instructions of `I` on this CPU; lanes of `m` in bounds of `f`.
#[inline(always)]
unsafe fn add<I: Isa, L: Lanes<I>>(f: &mut [L], k: usize, m: u32, d: L::V) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let p = f.as_mut_ptr().add(k);
        L::storeu(m, p, L::loadu(m, p) + d);
    }
}

/// `f[k..k + N] -= d` on lanes `m`.
///
/// # Safety
/// The instructions of `I` on this CPU; lanes of `m` in bounds of `f`.
#[inline(always)]
unsafe fn sub<I: Isa, L: Lanes<I>>(f: &mut [L], k: usize, m: u32, d: L::V) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let p = f.as_mut_ptr().add(k);
        L::storeu(m, p, L::loadu(m, p) - d);
    }
}

/// Bonds within a column (see [`bond_forces::chain`](super::super::bond_forces)).
///
/// # Safety
/// The CPU has the instructions of `I`, and this runs inside an entry
/// point compiled with them (`entry_points.rs`).
#[inline(always)]
pub(in crate::integrate::lattice_kernel) unsafe fn chain<I: Isa, L: Lanes<I>, const MIXED: bool>(
    b: Block<L>,
    f: Forces<L>,
    out: &mut Vec<Candidate>,
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        if b.fuse.is_some() {
            chain_with::<I, L, MIXED, true>(b, f, out)
        } else {
            chain_with::<I, L, MIXED, false>(b, f, out)
        }
    }
}

/// [`chain`] with the fused breaking check (`FUSE`) or without, so that the
/// loop does not ask at every register.
#[inline(always)]
unsafe fn chain_with<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool>(
    b: Block<L>,
    f: Forces<L>,
    out: &mut Vec<Candidate>,
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let n = b.alive.len();
        assert!(b.ui.iter().chain(&b.uj).all(|u| u.len() >= n) && f.iter().all(|f| f.len() > n));
        let [fx, fy] = f;
        // Atom k gets b[k] - b[k - 1]: the bonds shifted one lane up, the
        // previous iteration's last lane coming in. Bond lanes stay below n and
        // atom lanes below n + 1, in bounds by the assert.
        let mut prev = [L::splat(L::ZERO), L::splat(L::ZERO)];
        let mut k = 0;
        // Whole registers first: every lane in range, no mask to compute.
        while k + L::N <= n {
            chain_register::<I, L, MIXED, FUSE>(&b, [&mut *fx, &mut *fy], k, L::ALL, L::ALL, &mut prev, out);
            k += L::N;
        }
        // The tail: the last bonds and the last atom (n bonds move n + 1 atoms).
        while k <= n {
            let (bond_lanes, atom_lanes) = (lanes::<I, L>(n, k), lanes::<I, L>(n + 1, k));
            chain_register::<I, L, MIXED, FUSE>(&b, [&mut *fx, &mut *fy], k, bond_lanes, atom_lanes, &mut prev, out);
            k += L::N;
        }
    }
}

/// One register of [`chain_with`]: the bonds from `k` on (lanes
/// `bond_lanes`), added to the atoms from `k` on (lanes `atom_lanes`) less
/// the bonds one lane down, the last of `prev` coming in; `prev` becomes
/// these bonds.
///
/// # Safety
/// The instructions of `I` on this CPU; the lanes in bounds.
#[inline(always)]
unsafe fn chain_register<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool>(
    b: &Block<L>,
    f: Forces<L>,
    k: usize,
    bond_lanes: u32,
    atom_lanes: u32,
    prev: &mut [L::V; 2],
    out: &mut Vec<Candidate>,
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let [bx, by] = bonds::<I, L, MIXED, FUSE>(b, k, bond_lanes, out);
        let [fx, fy] = f;
        add::<I, L>(fx, k, atom_lanes, bx - L::shift_in(bx, prev[0]));
        add::<I, L>(fy, k, atom_lanes, by - L::shift_in(by, prev[1]));
        *prev = [bx, by];
    }
}

/// Bonds to the next column (see [`bond_forces::cross`](super::super::bond_forces)).
///
/// # Safety
/// The CPU has the instructions of `I`, and this runs inside an entry
/// point compiled with them (`entry_points.rs`).
#[inline(always)]
pub(in crate::integrate::lattice_kernel) unsafe fn cross<I: Isa, L: Lanes<I>, const MIXED: bool>(
    b: Block<L>,
    fi: Option<Forces<L>>,
    fj: Forces<L>,
    out: &mut Vec<Candidate>,
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        match (b.fuse.is_some(), fi) {
            (true, Some(fi)) => cross_with::<I, L, MIXED, true, true>(b, Some(fi), fj, out),
            (true, None) => cross_with::<I, L, MIXED, true, false>(b, None, fj, out),
            (false, Some(fi)) => cross_with::<I, L, MIXED, false, true>(b, Some(fi), fj, out),
            (false, None) => cross_with::<I, L, MIXED, false, false>(b, None, fj, out),
        }
    }
}

/// [`cross`] with or without the fused check (`FUSE`) and the owners'
/// forces (`TO_OWN`), decided once per block.
#[inline(always)]
unsafe fn cross_with<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool, const TO_OWN: bool>(
    b: Block<L>,
    fi: Option<Forces<L>>,
    fj: Forces<L>,
    out: &mut Vec<Candidate>,
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let n = b.alive.len();
        assert!(b.ui.iter().chain(&b.uj).all(|u| u.len() >= n) && fj.iter().all(|f| f.len() >= n));
        assert!(fi.as_ref().is_none_or(|fi| fi.iter().all(|f| f.len() >= n)));
        let [fjx, fjy] = fj;
        let mut fi = fi;
        // Lanes stay below n, in bounds by the asserts.
        let mut k = 0;
        while k + L::N <= n {
            cross_register::<I, L, MIXED, FUSE, TO_OWN>(&b, fi.as_mut(), [&mut *fjx, &mut *fjy], k, L::ALL, out);
            k += L::N;
        }
        if k < n {
            cross_register::<I, L, MIXED, FUSE, TO_OWN>(
                &b,
                fi.as_mut(),
                [&mut *fjx, &mut *fjy],
                k,
                lanes::<I, L>(n, k),
                out,
            );
        }
    }
}

/// One register of [`cross_with`]: the bonds from `k` on (lanes `m`), added
/// to their owners (when `TO_OWN`) and taken from their partners.
///
/// # Safety
/// The instructions of `I` on this CPU; the lanes in bounds.
#[inline(always)]
unsafe fn cross_register<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool, const TO_OWN: bool>(
    b: &Block<L>,
    fi: Option<&mut Forces<L>>,
    fj: Forces<L>,
    k: usize,
    m: u32,
    out: &mut Vec<Candidate>,
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let [bx, by] = bonds::<I, L, MIXED, FUSE>(b, k, m, out);
        if TO_OWN {
            if let Some([fix, fiy]) = fi {
                add::<I, L>(fix, k, m, bx);
                add::<I, L>(fiy, k, m, by);
            }
        }
        let [fjx, fjy] = fj;
        sub::<I, L>(fjx, k, m, bx);
        sub::<I, L>(fjy, k, m, by);
    }
}

/// Kick and drift (see [`leapfrog`](super::super::leapfrog)): `v += kick (f - g v)`,
/// then `u += dt v`, fused in f32 only ([`Lanes::kicked`], [`Lanes::madd`]);
/// with `sample = Some(dt / 2)`, the sum of the full-step
/// |v + dt/2 (f - g v)|^2 of the rows, each square
/// widened to f64 and summed on eight f64 lanes (row k on lane k mod 8, as
/// in the portable path), then pairwise.
///
/// # Safety
/// The CPU has the instructions of `I`, and this runs inside an entry
/// point compiled with them (`entry_points.rs`).
#[inline(always)]
pub(in crate::integrate::lattice_kernel) unsafe fn kick_drift<I: Isa, L: Lanes<I>>(
    mut r: Rows<L>,
    g: L,
    kick: L,
    dt: L,
    sample: Option<L>,
) -> f64 {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let n = r.ux.len();
        assert!([r.uy.len(), r.vx.len(), r.vy.len(), r.fx.len(), r.fy.len()]
            .iter()
            .all(|&l| l == n));
        let c = [L::splat(g), L::splat(kick), L::splat(dt)];
        match sample {
            None => {
                kick_drift_rows::<I, L, false>(&mut r, c, c[0]);
                0.0
            }
            Some(h) => I::acc_sum(kick_drift_rows::<I, L, true>(&mut r, c, L::splat(h))),
        }
    }
}

/// The registers of [`kick_drift`], whole ones then the masked tail; with
/// `SAMPLE` (and `half` = dt/2), the full-step |v|^2 summed on eight f64
/// lanes (zero without).
///
/// # Safety
/// The instructions of `I` on this CPU; every slice of `r` as long as `r.ux`.
#[inline(always)]
unsafe fn kick_drift_rows<I: Isa, L: Lanes<I>, const SAMPLE: bool>(
    r: &mut Rows<L>,
    c: [L::V; 3],
    half: L::V,
) -> I::Acc {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let n = r.ux.len();
        let mut acc = I::acc_zero();
        // Whole registers with the all-lanes mask, then one masked tail (no
        // closure: it would not inherit the entry point's target features).
        let mut k = 0;
        while k + L::N <= n {
            let w2 = kick_drift_register::<I, L, SAMPLE>(r, k, L::ALL, c, half);
            if SAMPLE {
                acc = L::add_wide(acc, w2, k);
            }
            k += L::N;
        }
        if k < n {
            let w2 = kick_drift_register::<I, L, SAMPLE>(r, k, lanes::<I, L>(n, k), c, half);
            if SAMPLE {
                acc = L::add_wide(acc, w2, k);
            }
        }
        acc
    }
}

/// One register of [`kick_drift`]: rows from `k` on (lanes `m`); with
/// `SAMPLE`, the full-step |v|^2 of its lanes (0 on masked lanes).
///
/// # Safety
/// The instructions of `I` on this CPU; the lanes in bounds.
#[inline(always)]
unsafe fn kick_drift_register<I: Isa, L: Lanes<I>, const SAMPLE: bool>(
    r: &mut Rows<L>,
    k: usize,
    m: u32,
    [g, kick, dt]: [L::V; 3],
    half: L::V,
) -> L::V {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let mut w2 = L::splat(L::ZERO);
        for (u, v, f) in [(&mut *r.ux, &mut *r.vx, r.fx), (&mut *r.uy, &mut *r.vy, r.fy)] {
            let (pu, pv) = (u.as_mut_ptr().add(k), v.as_mut_ptr().add(k));
            let (vk, fk) = (L::loadu(m, pv), L::loadu(m, f.as_ptr().add(k)));
            if SAMPLE {
                let w = L::kicked(vk, fk, g, half);
                w2 = w2 + w * w;
            }
            let nv = L::kicked(vk, fk, g, kick);
            L::storeu(m, pv, nv);
            L::storeu(m, pu, L::madd(dt, nv, L::loadu(m, pu)));
        }
        w2
    }
}
