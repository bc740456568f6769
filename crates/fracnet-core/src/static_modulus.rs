//! The exact linear-elastic modulus of a network: its static response to an
//! infinitesimal strain of the clamps, from one sparse linear solve. It is
//! the reference the quasi-static solver's and the MD's moduli are checked
//! against (`tests/elastic_constants.rs`).
//!
//! Linearised about the rest state, a harmonic bond of rest vector `e`
//! (length L, direction n = e / L) between atoms i and j pulls i with
//! `alpha n n^T (u_j - u_i)`: the stiffness matrix K gets `alpha n n^T` in
//! blocks (i, i) and (j, j) and `-alpha n n^T` in (i, j) and (j, i). The
//! clamps are displaced as the strain mode moves them for a unit strain,
//! the mobile atoms solve `K_ff u_f = -K_fc u_c` (conjugate gradients with a
//! Jacobi preconditioner on a `nalgebra-sparse` CSR matrix: K_ff is
//! symmetric positive semi-definite, its null space the floppy parts, which
//! carry no load and which CG started from zero never enters), and the
//! modulus is the stress of the clamp reactions, as the runs measure it.

use crate::error::{Error, Result};
use crate::lattice::{role, BondState, Network};
use crate::measure;
use crate::protocol::{apply_strain, strain_weights, StrainMode};
use nalgebra::DVector;
use nalgebra_sparse::{CooMatrix, CsrMatrix};

/// The static modulus and how the solve went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticModulus {
    /// d(stress_sum)/d(strain) at zero strain.
    pub modulus: f64,
    /// The same for the top and bottom reactions alone.
    pub top: f64,
    /// See `top`.
    pub bottom: f64,
    /// CG iterations taken.
    pub iterations: usize,
    /// Final |K_ff u_f + K_fc u_c| / |K_fc u_c|.
    pub residual: f64,
}

/// The relative residual the solve stops at: the modulus is then exact to
/// about its square (CG's error in the energy norm), far below any
/// tolerance it is compared with.
pub const TOLERANCE: f64 = 1e-12;

/// The static modulus of `net` (springs of constant `alpha`) under `mode`:
/// the clamps where a unit strain of that mode puts them (in `Affine` mode
/// those of odd columns, half a spacing higher, move de/2 more), every other
/// atom at its equilibrium.
pub fn static_modulus(net: &Network, mode: StrainMode, alpha: f64) -> Result<StaticModulus> {
    let n = net.atoms();
    // Prescribed displacements of a unit strain (linear: the scale is free).
    let mut prescribed = crate::integrate::State::at_rest(n);
    apply_strain(net, &mut prescribed, mode, 1.0, &strain_weights(net));
    let u_c: Vec<f64> = (0..2 * n)
        .map(|d| {
            if d % 2 == 0 {
                prescribed.ux[d / 2]
            } else {
                prescribed.uy[d / 2]
            }
        })
        .collect();
    let free: Vec<bool> = net.flags.iter().map(|&f| f & role::FROZEN == 0).collect();
    let k = stiffness(net, alpha);
    // b = -K_fc u_c on the free degrees of freedom.
    let mut b = DVector::zeros(2 * n);
    spmv(
        &k,
        &DVector::from_iterator(2 * n, (0..2 * n).map(|d| if free[d / 2] { 0.0 } else { u_c[d] })),
        &mut b,
    );
    for d in 0..2 * n {
        b[d] = if free[d / 2] { -b[d] } else { 0.0 };
    }
    let (u_f, iterations, residual) = conjugate_gradients(&k, &free, &b)?;
    // The whole displacement, and the clamp reactions it needs: f = -K u.
    let u = DVector::from_iterator(2 * n, (0..2 * n).map(|d| if free[d / 2] { u_f[d] } else { u_c[d] }));
    let mut ku = DVector::zeros(2 * n);
    spmv(&k, &u, &mut ku);
    let fy: Vec<f64> = (0..n).map(|a| -ku[2 * a + 1]).collect();
    let (top_force, bottom_force) = measure::clamp_reactions(net, &fy);
    let (top, bottom, sum) = measure::stresses(top_force, bottom_force, net.length);
    Ok(StaticModulus {
        modulus: sum,
        top,
        bottom,
        iterations,
        residual,
    })
}

/// K of the intact bonds, degrees of freedom (x, y) of atom a at 2a, 2a + 1.
fn stiffness(net: &Network, alpha: f64) -> CsrMatrix<f64> {
    let n = net.atoms();
    let mut coo = CooMatrix::new(2 * n, 2 * n);
    for b in 0..net.slots() {
        if net.bond_state[b] != BondState::Intact {
            continue;
        }
        let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
        let e = nalgebra::Vector2::from(net.bond_rest[b]);
        let nn = e * e.transpose() * (alpha / e.norm_squared());
        for (p, q, sign) in [(i, i, 1.0), (j, j, 1.0), (i, j, -1.0), (j, i, -1.0)] {
            for (r, c) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                coo.push(2 * p + r, 2 * q + c, sign * nn[(r, c)]);
            }
        }
    }
    CsrMatrix::from(&coo)
}

/// y = K x.
fn spmv(k: &CsrMatrix<f64>, x: &DVector<f64>, y: &mut DVector<f64>) {
    for (i, row) in k.row_iter().enumerate() {
        y[i] = row
            .col_indices()
            .iter()
            .zip(row.values())
            .map(|(&j, &v)| v * x[j])
            .sum();
    }
}

/// Solves K_ff x = b on the free degrees of freedom (x and b zero on the
/// others), Jacobi-preconditioned CG from x = 0.
fn conjugate_gradients(k: &CsrMatrix<f64>, free: &[bool], b: &DVector<f64>) -> Result<(DVector<f64>, usize, f64)> {
    let m = b.len();
    let on = |d: usize| free[d / 2];
    let diag: Vec<f64> = (0..m)
        .map(|d| {
            let row = k.row(d);
            let v = row
                .col_indices()
                .iter()
                .zip(row.values())
                .find(|(&j, _)| j == d)
                .map_or(0.0, |(_, &v)| v);
            // A free degree of freedom without stiffness (an atom whose bonds
            // are all gone): nothing to scale.
            if on(d) && v > 0.0 {
                v
            } else {
                1.0
            }
        })
        .collect();
    let norm_b = b.norm();
    let mut x = DVector::zeros(m);
    if norm_b == 0.0 {
        return Ok((x, 0, 0.0));
    }
    let mut r = b.clone();
    let mut z = DVector::from_iterator(m, (0..m).map(|d| r[d] / diag[d]));
    let mut p = z.clone();
    let mut rz = r.dot(&z);
    let mut kp = DVector::zeros(m);
    // CG on n unknowns ends in n steps in exact arithmetic; rounding on a
    // large lattice asks for a few times more.
    let max_iterations = 10 * m;
    for it in 1..=max_iterations {
        spmv(k, &p, &mut kp);
        for d in 0..m {
            if !on(d) {
                kp[d] = 0.0;
            }
        }
        let pkp = p.dot(&kp);
        if !(pkp > 0.0) {
            return Err(Error::Analysis(format!(
                "the static solve met a direction of no stiffness (p.Kp = {pkp:e}) at iteration {it}: is the network connected?"
            )));
        }
        let a = rz / pkp;
        x.axpy(a, &p, 1.0);
        r.axpy(-a, &kp, 1.0);
        let res = r.norm() / norm_b;
        if res < TOLERANCE {
            return Ok((x, it, res));
        }
        for d in 0..m {
            z[d] = r[d] / diag[d];
        }
        let rz_new = r.dot(&z);
        p.axpy(1.0, &z, rz_new / rz);
        rz = rz_new;
    }
    Err(Error::Analysis(format!(
        "the static solve did not reach a residual of {TOLERANCE:e} in {max_iterations} iterations"
    )))
}
