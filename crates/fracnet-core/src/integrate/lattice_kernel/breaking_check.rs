//! The lattice kernel's breaking check: the bonds of a block or a column
//! tested against d*^2 (rule `lammps`: lagged by a column in the sweep; rule
//! `all`: fused into the force pass, see [`fuses_check`]), and the chosen
//! candidates broken in the network and in the alive masks.

use super::*;

/// Pushes the alive bonds of one block longer than sqrt(lim2).
#[allow(clippy::too_many_arguments)]
pub(super) fn check_block<T: Real>(
    lim2: f64,
    e: [f64; 2],
    dir: usize,
    first_atom: usize,
    uxi: &[T],
    uyi: &[T],
    uxj: &[T],
    uyj: &[T],
    alive: &[u8],
    out: &mut Vec<Candidate>,
) {
    let n = alive.len();
    let (uxi, uyi, uxj, uyj) = (&uxi[..n], &uyi[..n], &uxj[..n], &uyj[..n]);
    let (ex, ey, lim2) = (T::of(e[0]), T::of(e[1]), T::of(lim2));
    let r2_of = |k: usize| {
        let rx = ex + (uxj[k] - uxi[k]);
        let ry = ey + (uyj[k] - uyi[k]);
        rx * rx + ry * ry
    };
    let mut over = false;
    for k in 0..n {
        over |= alive[k] == INTACT && r2_of(k) > lim2;
    }
    if over {
        for k in 0..n {
            let r2 = r2_of(k);
            if alive[k] == INTACT && r2 > lim2 {
                out.push(Candidate {
                    bond: (3 * (first_atom + k) + dir) as u32,
                    r2: r2.wide(),
                });
            }
        }
    }
}

/// Rows of the owner column and of the partner column for direction `dir`
/// of column `c`: (owner start, partner start, count).
#[inline]
pub(super) fn rows(dir: usize, c: usize, ny: usize) -> (usize, usize, usize) {
    match dir {
        0 => (0, 1, ny - 1),
        1 => {
            let s1 = Triangular::s1(c);
            (0, s1, ny - s1)
        }
        _ => {
            let s2 = Triangular::s2(c);
            (s2, 0, ny - s2)
        }
    }
}

/// Tests the bonds `dirs` owned by column `c`, with positions `own` (column
/// c) and `next` (the partner column of the diagonals).
pub(super) fn check_column<T: Real>(
    ctx: &Ctx,
    c: usize,
    own: [&[T]; 2],
    next: Option<[&[T]; 2]>,
    dirs: &[usize],
    out: &mut Vec<Candidate>,
) {
    let ny = ctx.t.lat.ny;
    let lim2 = ctx.d.break_length * ctx.d.break_length;
    let base = c * ny;
    for &dir in dirs {
        let other = if dir == 0 {
            own
        } else if let Some(n) = next {
            n
        } else {
            continue;
        };
        let (oi, oj, n) = rows(dir, c, ny);
        check_block(
            lim2,
            DIRECTIONS[dir],
            dir,
            base + oi,
            &own[0][oi..oi + n],
            &own[1][oi..oi + n],
            &other[0][oj..oj + n],
            &other[1][oj..oj + n],
            &ctx.t.alive[dir][base + oi..base + oi + n],
            out,
        );
    }
}

/// Whether a step with `kick` tests its start positions inside its force
/// pass: rule `all`, and not the first step after a measurement (a half
/// kick: those positions were checked before it, or just moved by a strain
/// step).
pub(super) fn fuses_check(d: &Dynamics, kick: f64) -> bool {
    d.rule == BreakRule::All && kick == d.dt
}

/// Breaks the chosen candidates in `net` and clears their alive masks;
/// returns their ids and the energy they held.
pub(super) fn apply_breaks(
    alive: &mut [Vec<u8>; 3],
    net: &mut Network,
    candidates: &mut Vec<Candidate>,
    d: &Dynamics,
    scratch: &mut breaking::Scratch,
) -> (Vec<u32>, f64) {
    let broken = breaking::select(net, candidates, d.rule, scratch);
    let (ids, energy) = breaking::ids_and_energy(net, &broken, &d.spring);
    for &b in &ids {
        alive[b as usize % 3][b as usize / 3] = 0;
    }
    (ids, energy)
}
