//! The quasi-static limit (T* -> 0): the network relaxed to its nearest
//! energy minimum with the clamps held, by Newton's method on the sparse
//! Hessian ([`newton`], the default) or by FIRE (Bitzek et al., PRL 97,
//! 170201, 2006) with its standard parameters (what LAMMPS's `min_style
//! fire` does, kept to check the other against).

use crate::bond::Harmonic;
use crate::integrate::{spring_forces, State};
use crate::lattice::{role, BondState, Network};

pub mod newton;

/// Which minimiser relaxes a quasi-static strain step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Minimiser {
    /// Newton's method with a sparse Cholesky factorisation ([`newton`]).
    #[default]
    Newton,
    /// FIRE ([`relax_until`]).
    Fire,
}

/// FIRE settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fire {
    /// Stop when the largest force on a mobile atom is below this.
    pub force_tol: f64,
    /// Give up after this many iterations.
    pub max_iter: usize,
    /// Initial time step (the maximum is 10 times it).
    pub dt: f64,
}

impl Default for Fire {
    fn default() -> Self {
        Fire {
            force_tol: 1e-10,
            max_iter: 200_000,
            dt: 0.05,
        }
    }
}

/// How a relaxation ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Relaxed {
    /// Iterations done.
    pub iterations: usize,
    /// Largest remaining force on a mobile atom.
    pub max_force: f64,
    /// Whether `max_force < force_tol`.
    pub converged: bool,
}

/// Relaxes the mobile atoms of `net` (clamped and removed ones stay put).
/// The velocities of `state` are zero afterwards.
pub fn relax(net: &Network, state: &mut State, spring: &Harmonic, fire: &Fire) -> Relaxed {
    relax_until(net, state, spring, fire, &mut || false).expect("never stopped")
}

/// FIRE iterations between two questions of [`relax_until`]'s `stop`.
pub const STOP_EVERY: usize = 100;

/// [`relax`], asking `stop` every [`STOP_EVERY`] iterations whether to give
/// up: `None` when it said yes (`state` is then part way to the minimum).
pub fn relax_until(
    net: &Network,
    state: &mut State,
    spring: &Harmonic,
    fire: &Fire,
    stop: &mut dyn FnMut() -> bool,
) -> Option<Relaxed> {
    const N_MIN: usize = 5;
    const F_INC: f64 = 1.1;
    const F_DEC: f64 = 0.5;
    const ALPHA_START: f64 = 0.1;
    const F_ALPHA: f64 = 0.99;
    let n = net.atoms();
    let mobile: Vec<usize> = (0..n).filter(|&a| net.flags[a] & role::FROZEN == 0).collect();
    let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
    state.vx.fill(0.0);
    state.vy.fill(0.0);
    let (mut dt, dt_max) = (fire.dt, 10.0 * fire.dt);
    let mut alpha = ALPHA_START;
    let mut since_negative = 0;
    let mut max_force = f64::INFINITY;
    for it in 0..fire.max_iter {
        if it > 0 && it % STOP_EVERY == 0 && stop() {
            return None;
        }
        spring_forces(net, state, spring, &mut fx, &mut fy);
        max_force = mobile.iter().map(|&a| fx[a].hypot(fy[a])).fold(0.0, f64::max);
        if max_force < fire.force_tol {
            state.vx.fill(0.0);
            state.vy.fill(0.0);
            return Some(Relaxed {
                iterations: it,
                max_force,
                converged: true,
            });
        }
        let (mut p, mut vv, mut ff) = (0.0, 0.0, 0.0);
        for &a in &mobile {
            p += fx[a] * state.vx[a] + fy[a] * state.vy[a];
            vv += state.vx[a] * state.vx[a] + state.vy[a] * state.vy[a];
            ff += fx[a] * fx[a] + fy[a] * fy[a];
        }
        if p > 0.0 {
            let scale = if ff > 0.0 { alpha * (vv / ff).sqrt() } else { 0.0 };
            for &a in &mobile {
                state.vx[a] = (1.0 - alpha) * state.vx[a] + scale * fx[a];
                state.vy[a] = (1.0 - alpha) * state.vy[a] + scale * fy[a];
            }
            since_negative += 1;
            if since_negative > N_MIN {
                dt = (dt * F_INC).min(dt_max);
                alpha *= F_ALPHA;
            }
        } else {
            since_negative = 0;
            dt *= F_DEC;
            alpha = ALPHA_START;
            for &a in &mobile {
                state.vx[a] = 0.0;
                state.vy[a] = 0.0;
            }
        }
        // Semi-implicit Euler, unit mass.
        for &a in &mobile {
            state.vx[a] += dt * fx[a];
            state.vy[a] += dt * fy[a];
            state.ux[a] += dt * state.vx[a];
            state.uy[a] += dt * state.vy[a];
        }
    }
    state.vx.fill(0.0);
    state.vy.fill(0.0);
    Some(Relaxed {
        iterations: fire.max_iter,
        max_force,
        converged: false,
    })
}

/// An upper bound of [`omega_max`] (unit mass), from the bonds alone: at
/// rest a bond's stiffness is `alpha e e^T` along its direction `e`, so
/// `u.K u = sum_b alpha (e.(u_i - u_j))^2 <= sum_b 2 alpha (|u_i|^2 + |u_j|^2)
/// <= 2 alpha n_max |u|^2`, `n_max` the most intact bonds at one atom (a
/// frozen end's `u` is 0, which only lowers the sum): `omega_max <= sqrt(2
/// alpha n_max)`. On the triangular lattice, sqrt(12) against its sqrt(6).
pub fn omega_bound(net: &Network, spring: &Harmonic) -> f64 {
    let most = net
        .bonds_per_atom(|s| s == BondState::Intact)
        .into_iter()
        .max()
        .unwrap_or(0);
    (2.0 * spring.alpha * most as f64).sqrt()
}

/// The highest frequency omega_max of `net` with its frozen atoms held (unit
/// mass): power iteration on v -> K v, K the stiffness matrix at rest (F =
/// -K u for small u, from the spring forces at u = h v), 400 iterations from
/// a seeded random start.
pub fn omega_max(net: &Network, spring: &Harmonic) -> f64 {
    use rand::{RngExt, SeedableRng};
    let n = net.atoms();
    let mut s = State::at_rest(n);
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    let mut v: Vec<f64> = (0..2 * n).map(|_| rng.random::<f64>() - 0.5).collect();
    let (mut fx, mut fy) = (vec![0.0; n], vec![0.0; n]);
    let mut lambda: f64 = 0.0;
    let h = 1e-7;
    for _ in 0..400 {
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm > 0.0) {
            return 0.0; // nothing moves: no frequency
        }
        for a in 0..n {
            let free = net.flags[a] & crate::lattice::role::FROZEN == 0;
            s.ux[a] = if free { h * v[2 * a] / norm } else { 0.0 };
            s.uy[a] = if free { h * v[2 * a + 1] / norm } else { 0.0 };
        }
        crate::integrate::spring_forces(net, &s, spring, &mut fx, &mut fy);
        for a in 0..n {
            let free = net.flags[a] & crate::lattice::role::FROZEN == 0;
            v[2 * a] = if free { -fx[a] / h } else { 0.0 };
            v[2 * a + 1] = if free { -fy[a] / h } else { 0.0 };
        }
        lambda = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    }
    lambda.sqrt()
}
