//! A column's whole step in one pass over its rows (AVX-512 and AVX2): for each
//! register of rows, the three forward bonds (within the column, and the two
//! diagonals to the next column), the force of those rows completed in the
//! register, the kick and drift, and the next column's share of the diagonals
//! stored once.
//!
//! The passes of `column.rs` do the same work in four sweeps of the column
//! (the chain, each diagonal, the kick and drift), reading back through memory
//! the force each sweep left; here the force stays in the register, and the
//! next column's accumulator is written, not read and written. Every
//! arithmetic operation is the one those sweeps do, in the same order
//! (masked adds keep the lanes a sweep does not touch), so the trajectory
//! keeps every bit; only the sum of the sampled v^2 is taken in another
//! order (one sum over the column instead of one per damping band).
//!
//! Why the diagonals fit one register: atom row r of column c is bonded to
//! rows r + s1 (+30 deg) and r - s2 (-30 deg) of column c + 1, with
//! s1 + s2 = 1. On the owner rows [k, k + N) both diagonals' forces land on
//! the owners' lanes. The partner rows [k - s2, k - s2 + N) receive the -30
//! deg bonds of the same lanes and the +30 deg bonds of owners k - 1 + l:
//! those one lane up, the last lane of the previous register coming in, as
//! the chain does for its own partners.

use super::super::float::Float;
use super::column_shape::{damped_rows, Ends, Masks};
pub(in crate::integrate::lattice_kernel) use super::column_shape::{Damped, EndRegisters, Out, Params, Strip};
use super::registers::{Isa, Lanes};
use super::vector::bond_forces;
use crate::breaking::Candidate;
use crate::integrate::kicked;
use crate::lattice::triangular::{Triangular, DIRECTIONS};

/// One column of a [`Strip`] for [`step_with`]: `ny` rows of every slice.
struct Column<'a, T> {
    /// Atom index of the column's row 0.
    base: usize,
    /// Displacements (x, y), moved by the step.
    u: [&'a mut [T]; 2],
    /// Velocities (x, y), kicked by the step.
    v: [&'a mut [T]; 2],
    /// Displacements of the next column (the diagonals' partners), if any.
    next: Option<[&'a [T]; 2]>,
    /// Row offset of the +30 deg partner (`Triangular::s1`).
    s1: usize,
    /// Alive masks of the three directions from the column's row 0 on.
    alive: [&'a [u8]; 3],
    /// Forces the previous column's diagonals left on this column.
    fcur: [&'a [T]; 2],
    /// Forces of this column's diagonals on the next column (every row written).
    fnext: [&'a mut [T]; 2],
    /// The column's end registers ([`EndRegisters::of`] for this column).
    ends: &'a Ends,
}

/// One step of every column of the strip `s`, in order, each column's
/// step in one pass with the force buffers alternating between columns (the
/// first's forces on the second, and so on), the set-up of each column
/// reduced to moving its pointers. `p` is taken [`Params::for_column`] for
/// each. Each column's results into `res`.
///
/// # Safety
/// The CPU has the instructions of `I`, and this runs inside an entry
/// point compiled with them (`entry_points.rs`).
#[inline(always)]
pub(in crate::integrate::lattice_kernel) unsafe fn sweep<I: Isa, L: Lanes<I>, const MIXED: bool>(
    s: Strip<L>,
    p: &Params,
    ends: &mut EndRegisters,
    out: &mut Vec<Candidate>,
    res: &mut [Out],
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        match (p.lim2.is_some(), p.sample) {
            (true, true) => sweep_with::<I, L, MIXED, true, true>(s, p, ends, out, res),
            (true, false) => sweep_with::<I, L, MIXED, true, false>(s, p, ends, out, res),
            (false, true) => sweep_with::<I, L, MIXED, false, true>(s, p, ends, out, res),
            (false, false) => sweep_with::<I, L, MIXED, false, false>(s, p, ends, out, res),
        }
    }
}

/// [`sweep`] with the fused check (`FUSE`) and the sample (`SAMPLE`) decided
/// once for every column, whose steps are compiled into its loop.
#[inline(always)]
unsafe fn sweep_with<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool, const SAMPLE: bool>(
    s: Strip<L>,
    p: &Params,
    ends: &mut EndRegisters,
    out: &mut Vec<Candidate>,
    res: &mut [Out],
) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let Strip {
            c0,
            nx,
            ny,
            stride,
            u: [ux, uy],
            v: [vx, vy],
            right,
            alive,
            damped_column,
            f: [[ax, ay], [bx, by]],
        } = s;
        let n = res.len();
        assert!(
            n >= 1
                && stride >= ny
                && [ux.len(), uy.len(), vx.len(), vy.len()]
                    .iter()
                    .all(|&l| l == (n - 1) * stride + ny)
        );
        assert!(c0 + n <= nx && (right.is_some() || c0 + n == nx));
        assert!(right.is_none_or(|r| r.iter().all(|r| r.len() == ny)));
        assert!(alive.iter().all(|a| a.len() >= nx * ny) && damped_column.len() == nx);
        assert!([ax.len(), ay.len(), bx.len(), by.len()].iter().all(|&l| l == ny));
        let (pu, pv) = ([ux.as_mut_ptr(), uy.as_mut_ptr()], [vx.as_mut_ptr(), vy.as_mut_ptr()]);
        let bufs = [[ax.as_mut_ptr(), ay.as_mut_ptr()], [bx.as_mut_ptr(), by.as_mut_ptr()]];
        // SAFETY (each slice below): column c's rows [c stride, c stride + ny)
        // of arrays of (n - 1) stride + ny values (asserted), the next column's rows
        // [(c + 1) stride, ...) apart from them as stride >= ny; the two force
        // buffers are distinct arrays of ny values.
        let col = |a: *mut L, c: usize| std::slice::from_raw_parts_mut(a.add(c * stride), ny);
        let buf = |b: usize, d: usize| std::slice::from_raw_parts_mut(bufs[b][d], ny);
        for (c, r) in res.iter_mut().enumerate() {
            let (cur, nxt) = (c % 2, 1 - c % 2);
            let next = if c + 1 < n {
                Some([&*col(pu[0], c + 1), &*col(pu[1], c + 1)])
            } else {
                right
            };
            if next.is_none() {
                // Nothing reads it; cleared as `column_forces` leaves it.
                buf(nxt, 0).fill(L::ZERO);
                buf(nxt, 1).fill(L::ZERO);
            }
            // The column in the lattice.
            let g = c0 + c;
            let pc = p.for_column(damped_column[g]);
            let s1 = Triangular::s1(g);
            let base = g * ny;
            let column = Column {
                base,
                u: [col(pu[0], c), col(pu[1], c)],
                v: [col(pv[0], c), col(pv[1], c)],
                next,
                s1,
                alive: [
                    &alive[0][base..base + ny],
                    &alive[1][base..base + ny],
                    &alive[2][base..base + ny],
                ],
                fcur: [&*buf(cur, 0), &*buf(cur, 1)],
                fnext: [buf(nxt, 0), buf(nxt, 1)],
                ends: ends.of(L::N, ny, s1, &pc),
            };
            *r = step_with::<I, L, MIXED, FUSE, SAMPLE>(column, &pc, out);
        }
    }
}

/// The column's arrays as pointers, taken once from its slices.
struct Ptrs<L> {
    u: [*mut L; 2],
    v: [*mut L; 2],
    next: Option<[*const L; 2]>,
    alive: [*const u8; 3],
    fcur: [*const L; 2],
    fnext: [*mut L; 2],
}

/// One column's step with the fused check (`FUSE`) and the sample (`SAMPLE`) decided once.
#[inline(always)]
unsafe fn step_with<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool, const SAMPLE: bool>(
    c: Column<L>,
    p: &Params,
    out: &mut Vec<Candidate>,
) -> Out {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let ny = c.u[0].len();
        let s1 = c.s1;
        assert!(ny >= 2 && s1 <= 1);
        assert!([c.u[1].len(), c.v[0].len(), c.v[1].len()].iter().all(|&l| l == ny));
        assert!(c.fcur.iter().all(|f| f.len() == ny) && c.fnext.iter().all(|f| f.len() == ny));
        assert!(c.alive.iter().all(|a| a.len() >= ny));
        assert!(c.next.is_none_or(|n| n.iter().all(|n| n.len() == ny)));
        let Column {
            base,
            u: [ux, uy],
            v: [vx, vy],
            next,
            alive,
            fcur,
            fnext: [gx, gy],
            ends,
            ..
        } = c;
        let ptrs = Ptrs {
            u: [ux.as_mut_ptr(), uy.as_mut_ptr()],
            v: [vx.as_mut_ptr(), vy.as_mut_ptr()],
            next: next.map(|n| [n[0].as_ptr(), n[1].as_ptr()]),
            alive: alive.map(|a| a.as_ptr()),
            fcur: [fcur[0].as_ptr(), fcur[1].as_ptr()],
            fnext: [gx.as_mut_ptr(), gy.as_mut_ptr()],
        };
        // The masks keep every load and store in the column: they must be this column's.
        assert!(ends.n_lanes == L::N && ends.key == (ny, s1, damped_rows(p, ny)));
        let cst = Consts::<I, L>::new(p);
        let mut run = Running::<I, L>::new();
        let mut o = Out::default();
        let last = ny - 1;
        let all = Masks {
            rows: L::ALL,
            chain: L::ALL,
            up: L::ALL,
            down: L::ALL,
            up_partner: L::ALL,
            partner: L::ALL,
            mobile: L::ALL,
            damped: 0,
        };
        let mut k = 0;
        for &(end, masks) in &ends.regs {
            // The interior registers before this end register.
            while k < end {
                loop_model_marker::<I, L, MIXED, FUSE, SAMPLE, true>();
                register::<I, L, MIXED, FUSE, SAMPLE, false>(&ptrs, base, s1, p, &cst, k, all, &mut run, &mut o, out);
                loop_model_marker::<I, L, MIXED, FUSE, SAMPLE, false>();
                k += L::N;
            }
            let f =
                register::<I, L, MIXED, FUSE, SAMPLE, true>(&ptrs, base, s1, p, &cst, k, masks, &mut run, &mut o, out);
            // The clamp forces, from the registers that hold rows 0 and ny - 1 only.
            if k == 0 {
                o.clamp_fy[0] = L::lane(f[1], 0);
            }
            if (k..k + L::N).contains(&last) {
                o.clamp_fy[1] = L::lane(f[1], last - k);
            }
            k += L::N;
        }
        debug_assert!(k >= ny + 1 - s1, "the last register holds an end row");
        if SAMPLE {
            o.v2 = I::acc_sum(run.v2);
        }
        o
    }
}

/// With the feature `loop-model`, an assembly comment that opens (`begin`)
/// or closes an interior register's step for `llvm-mca`
/// (`benches/loop_model.py`): the region `interior_<lanes>_<mixed><fuse><sample>`.
/// Without it, nothing.
#[inline(always)]
fn loop_model_marker<
    I: Isa,
    L: Lanes<I>,
    const MIXED: bool,
    const FUSE: bool,
    const SAMPLE: bool,
    const BEGIN: bool,
>() {
    #[cfg(feature = "loop-model")]
    // SAFETY: a comment: no instruction.
    unsafe {
        if BEGIN {
            std::arch::asm!(
                "# LLVM-MCA-BEGIN interior_{n}_{m}{f}{s}",
                n = const L::N, m = const MIXED as u8, f = const FUSE as u8, s = const SAMPLE as u8,
                options(nomem, nostack, preserves_flags)
            );
        } else {
            std::arch::asm!(
                "# LLVM-MCA-END interior_{n}_{m}{f}{s}",
                n = const L::N, m = const MIXED as u8, f = const FUSE as u8, s = const SAMPLE as u8,
                options(nomem, nostack, preserves_flags)
            );
        }
    }
}

/// Registers of the constants.
struct Consts<I: Isa, L: Lanes<I>> {
    zero: L::V,
    gamma: L::V,
    kick: L::V,
    dt: L::V,
    half: L::V,
}

impl<I: Isa, L: Lanes<I>> Consts<I, L> {
    #[inline(always)]
    unsafe fn new(p: &Params) -> Self {
        // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
        unsafe {
            Consts {
                zero: L::splat(L::ZERO),
                gamma: L::splat(L::of(p.gamma)),
                kick: L::splat(L::of(p.kick)),
                dt: L::splat(L::of(p.dt)),
                half: L::splat(L::of(0.5 * p.dt)),
            }
        }
    }
}

/// What one register hands to the next: the last lanes of its chain and +30
/// deg bonds come in at lane 0 of the next; the sampled v^2 so far.
struct Running<I: Isa, L: Lanes<I>> {
    chain: [L::V; 2],
    up: [L::V; 2],
    v2: I::Acc,
}

impl<I: Isa, L: Lanes<I>> Running<I, L> {
    #[inline(always)]
    unsafe fn new() -> Self {
        // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
        unsafe {
            let z = L::splat(L::ZERO);
            Running {
                chain: [z, z],
                up: [z, z],
                v2: I::acc_zero(),
            }
        }
    }
}

/// One register of rows `k..k + N` (masks `m`); returns the rows' complete force.
///
/// # Safety
/// The instructions of `I` on this CPU; `q` from a column as [`step_with`] asserts it. Lanes
/// outside a load's or store's mask are not touched: there the offsets may
/// point before or past the column (`wrapping_add`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
unsafe fn register<I: Isa, L: Lanes<I>, const MIXED: bool, const FUSE: bool, const SAMPLE: bool, const EDGE: bool>(
    q: &Ptrs<L>,
    base: usize,
    s1: usize,
    p: &Params,
    cst: &Consts<I, L>,
    k: usize,
    m: Masks,
    run: &mut Running<I, L>,
    o: &mut Out,
    out: &mut Vec<Candidate>,
) -> [L::V; 2] {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        let s2 = 1 - s1;
        let fuse = |dir: usize| {
            p.lim2
                .filter(|_| FUSE)
                .map(|lim2| (lim2, dir, base + k, q.alive[dir].wrapping_add(k)))
        };
        let at = |p: *const L, off: usize| p.wrapping_add(k + off);
        let ui = [
            load::<I, L, EDGE>(m.rows, at(q.u[0], 0)),
            load::<I, L, EDGE>(m.rows, at(q.u[1], 0)),
        ];
        // Within the column (`bond_forces::chain`): its lanes past the last bond
        // exactly zero, as that sweep's masked loads make them.
        let ui0 = [L::maskz_mov(m.chain, ui[0]), L::maskz_mov(m.chain, ui[1])];
        let uj0 = [
            load::<I, L, EDGE>(m.chain, at(q.u[0], 1)),
            load::<I, L, EDGE>(m.chain, at(q.u[1], 1)),
        ];
        let live0 = L::nonzero_bytes(m.chain, q.alive[0].wrapping_add(k));
        let b0 = bond_forces::<I, L, MIXED, FUSE>(p.alpha, DIRECTIONS[0], ui0, uj0, live0, fuse(0), out);
        // The rows' force: what the previous column left, the chain, the diagonals.
        let mut f = [
            load::<I, L, EDGE>(m.rows, at(q.fcur[0], 0)),
            load::<I, L, EDGE>(m.rows, at(q.fcur[1], 0)),
        ];
        for d in 0..2 {
            f[d] = L::mask_add(m.rows, f[d], b0[d] - L::shift_in(b0[d], run.chain[d]));
        }
        run.chain = b0;
        if let Some(next) = q.next {
            let uj1 = [
                load::<I, L, EDGE>(m.up, at(next[0], s1)),
                load::<I, L, EDGE>(m.up, at(next[1], s1)),
            ];
            let live1 = L::nonzero_bytes(m.up, q.alive[1].wrapping_add(k));
            let b1 = bond_forces::<I, L, MIXED, FUSE>(p.alpha, DIRECTIONS[1], ui, uj1, live1, fuse(1), out);
            let down = |p: *const L| p.wrapping_add(k).wrapping_sub(s2);
            let uj2 = [
                load::<I, L, EDGE>(m.down, down(next[0])),
                load::<I, L, EDGE>(m.down, down(next[1])),
            ];
            let live2 = L::nonzero_bytes(m.down, q.alive[2].wrapping_add(k));
            let b2 = bond_forces::<I, L, MIXED, FUSE>(p.alpha, DIRECTIONS[2], ui, uj2, live2, fuse(2), out);
            for d in 0..2 {
                f[d] = L::mask_add(m.down, L::mask_add(m.up, f[d], b1[d]), b2[d]);
                // The next column's rows k - s2 + lane: (0 - b1) - b2, as the two
                // diagonal sweeps leave them on a cleared accumulator.
                let up = L::shift_in(b1[d], run.up[d]);
                let g = L::mask_sub(m.down, L::mask_sub(m.up_partner, cst.zero, up), b2[d]);
                store::<I, L, EDGE>(m.partner, q.fnext[d].wrapping_add(k).wrapping_sub(s2), g);
            }
            run.up = b1;
        }
        // Kick and drift of the mobile rows (`leapfrog`), the damping per lane.
        let v = [
            load::<I, L, EDGE>(m.mobile, at(q.v[0], 0)),
            load::<I, L, EDGE>(m.mobile, at(q.v[1], 0)),
        ];
        let g = L::maskz_mov(m.damped, cst.gamma);
        if m.damped != 0 {
            damping_power::<I, L>(p, m.damped, v, f, &mut o.damping);
        }
        let mut w2 = cst.zero;
        for d in 0..2 {
            if SAMPLE {
                let w = kick::<I, L>(v[d], f[d], g, cst.half, m.damped);
                w2 = w2 + w * w;
            }
            let nv = kick::<I, L>(v[d], f[d], g, cst.kick, m.damped);
            store::<I, L, EDGE>(m.mobile, q.v[d].wrapping_add(k), nv);
            store::<I, L, EDGE>(m.mobile, q.u[d].wrapping_add(k), L::madd(cst.dt, nv, ui[d]));
        }
        if SAMPLE {
            run.v2 = L::add_wide(run.v2, L::maskz_mov(m.mobile, w2), k);
        }
        f
    }
}

/// [`Lanes::loadu`]; in an end register (`EDGE`) one masked load whatever
/// the mask, so that its masks, known only at run time, are not tested.
///
/// # Safety
/// As [`Lanes::loadu`].
#[inline(always)]
unsafe fn load<I: Isa, L: Lanes<I>, const EDGE: bool>(m: u32, p: *const L) -> L::V {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        if EDGE {
            L::loadu_masked(m, p)
        } else {
            L::loadu(m, p)
        }
    }
}

/// [`Lanes::storeu`], as [`load`].
///
/// # Safety
/// As [`Lanes::storeu`].
#[inline(always)]
unsafe fn store<I: Isa, L: Lanes<I>, const EDGE: bool>(m: u32, p: *mut L, v: L::V) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        if EDGE {
            L::storeu_masked(m, p, v)
        } else {
            L::storeu(m, p, v)
        }
    }
}

/// [`Lanes::kicked`]`(v, f, g, kick)`; with no lane damped, [`Lanes::kick`]
/// (v + kick f), the same to the bit: f - 0 v (in f32 fnma(0, v, f))
/// differs from f only in the sign of a zero force, and v + kick (+-0) = v
/// (in f32 fma(kick, +-0, v)) for every v but -0, which no velocity is (each
/// starts at +0 or a drawn value and only has kicks added to it; a sum is -0
/// only when both terms are). Two operations per coordinate fewer (f64; one
/// in f32).
///
/// # Safety
/// The instructions of `I` on this CPU.
#[inline(always)]
unsafe fn kick<I: Isa, L: Lanes<I>>(v: L::V, f: L::V, g: L::V, kick: L::V, damped: u32) -> L::V {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        if damped == 0 {
            L::kick(v, f, kick)
        } else {
            L::kicked(v, f, g, kick)
        }
    }
}

/// Adds to `acc` the power of the damping force on the lanes `lanes`, row
/// by row, as `move_column` sums it (f64, on the mean velocity of the step,
/// `mean_velocity`: a kick of half the step): each lane's term by the same
/// f64 operations as there, a register of f64 lanes at a time (those of the register's
/// halves that hold damped lanes, widened to f64), then the terms of the
/// damped lanes added to `acc` in the order of their rows.
///
/// # Safety
/// The instructions of `I` on this CPU.
#[inline(always)]
unsafe fn damping_power<I: Isa, L: Lanes<I>>(p: &Params, lanes: u32, v: [L::V; 2], f: [L::V; 2], acc: &mut f64) {
    // SAFETY: what this function's `# Safety` asks of its caller (the instructions of `I` on this CPU, and the bounds it names) is all that the operations below need.
    unsafe {
        type W<I> = <I as Isa>::Wide;
        let g = W::<I>::splat(W::<I>::of(p.gamma));
        let half = W::<I>::splat(W::<I>::of(0.5 * p.kick));
        let kg = W::<I>::splat(W::<I>::of(p.kick * p.gamma));
        let w = W::<I>::N;
        for h in 0..L::N / w {
            let mut rest = (lanes >> (w * h)) & W::<I>::ALL;
            if rest == 0 {
                continue;
            }
            let (ox, oy) = (L::wide_half(v[0], h), L::wide_half(v[1], h));
            let (mx, my) = (
                kicked(ox, L::wide_half(f[0], h), g, half),
                kicked(oy, L::wide_half(f[1], h), g, half),
            );
            let terms = kg * (ox * mx + oy * my);
            while rest != 0 {
                *acc += W::<I>::lane(terms, rest.trailing_zeros() as usize);
                rest &= rest - 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(damped: Damped, gamma: f64) -> Params {
        Params {
            alpha: 1.0,
            lim2: None,
            gamma,
            damped,
            kick: 0.01,
            dt: 0.01,
            sample: false,
        }
    }

    /// The cache hands out the masks of the shape asked for, also when the
    /// shape changes under a slot (the masks bound every load and store).
    #[test]
    fn the_end_registers_follow_the_column_shape() {
        let mut ends = EndRegisters::default();
        for (ny, s1, p) in [
            (201, 0, params(Damped::Rows(1), 1.0)),
            (201, 1, params(Damped::Rows(1), 1.0)),
            (41, 1, params(Damped::Rows(1), 1.0)),
            (41, 1, params(Damped::Rows(3), 1.0)),
            (41, 1, params(Damped::Rows(3), 0.0)),
            (41, 0, params(Damped::All, 1.0)),
            (201, 0, params(Damped::Rows(1), 1.0)),
        ] {
            for n_lanes in [8, 16] {
                let want = Ends::new(n_lanes, ny, s1, damped_rows(&p, ny));
                assert_eq!(ends.of(n_lanes, ny, s1, &p), &want, "ny {ny}, s1 {s1}, {:?}", p.damped);
            }
        }
        // 201 rows, one damped row next to each clamp, sixteen lanes: the
        // registers at rows 0 (clamp, damped row) and 192 (damped row 199,
        // clamp 200, partner row 201); eight lanes: 0, 192 and 200.
        let p = params(Damped::Rows(1), 1.0);
        let mut rows = |n| ends.of(n, 201, 0, &p).regs.iter().map(|r| r.0).collect::<Vec<_>>();
        assert_eq!(rows(16), [0, 192]);
        assert_eq!(rows(8), [0, 192, 200]);
    }
}
