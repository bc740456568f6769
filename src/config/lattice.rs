//! `[lattice]`: the network, a triangular lattice or a LAMMPS data file.

use super::finite;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The network: a triangular lattice, or a LAMMPS data file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LatticeConfig {
    /// Number of columns along x (the crack direction). Default 1024.
    pub nx: usize,
    /// Atoms per column along y. Default 201.
    pub ny: usize,
    /// Fraction c of bonds removed at random, in [0, 1). Default 0.3.
    pub porosity: f64,
    /// What the porosity removes: "bonds" (each bond with probability c,
    /// default), "sites" (atoms with their bonds, until c of the bonds are
    /// gone) or "pores" (discs of radius `pore_radius` of missing bonds, until
    /// c of the bonds are gone). See `crates/fracnet-core/src/lattice/porosity.rs`.
    pub porosity_kind: crate::lattice::porosity::PorosityKind,
    /// Radius of the pores of `porosity_kind = "pores"`, in spacings. Default 3.
    pub pore_radius: f64,
    /// Side of the triangular notch in atom spacings (0: no notch). Default 50.
    pub notch: usize,
    /// Number of damped border columns on each side. Default 1.
    pub damped_columns: usize,
    /// Number of damped rows next to each clamped row (not in the paper,
    /// whose damping is on the side borders only; see `docs/protocol.md`). Default 0.
    pub damped_rows: usize,
    /// Grips: the rows next to each clamped row whose bonds (among
    /// themselves and to the clamp) never break and are spared by the
    /// porosity; LAMMPS bond type 2, outside `fix bond/break`. Default 0.
    pub grip_rows: usize,
    /// Periodic along x (no border, no damping; for elastic checks). Default false.
    pub periodic_x: bool,
    /// A LAMMPS data file holding the network instead of the lattice (atom
    /// types: 1 mobile, 2 damped, 3 bottom clamp, 4 top clamp). Default none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
}

impl Default for LatticeConfig {
    fn default() -> Self {
        LatticeConfig {
            nx: 1024,
            ny: 201,
            porosity: 0.3,
            porosity_kind: crate::lattice::porosity::PorosityKind::Bonds,
            pore_radius: 3.0,
            notch: 50,
            damped_columns: 1,
            damped_rows: 0,
            grip_rows: 0,
            periodic_x: false,
            file: None,
        }
    }
}

impl LatticeConfig {
    /// The shape of the triangular lattice it describes (not used with `file`).
    pub fn triangular(&self) -> crate::lattice::Triangular {
        crate::lattice::Triangular {
            nx: self.nx,
            ny: self.ny,
            periodic_x: self.periodic_x,
        }
    }

    /// Checks the lattice; the first problem comes back as an error.
    pub fn validate(&self) -> Result<()> {
        let l = self;
        if l.file.is_none() {
            if l.nx < 2 {
                return Err(Error::invalid("lattice.nx", l.nx, "needs at least 2 columns"));
            }
            if l.ny < 3 {
                return Err(Error::invalid(
                    "lattice.ny",
                    l.ny,
                    "needs at least 3 rows (two are clamped)",
                ));
            }
            if l.nx.checked_mul(l.ny).is_none_or(|n| n > u32::MAX as usize / 3) {
                return Err(Error::invalid(
                    "lattice.nx",
                    l.nx,
                    "the lattice is too large for 32-bit bond ids",
                ));
            }
            if l.periodic_x && (!l.nx.is_multiple_of(2) || l.nx < 4) {
                return Err(Error::invalid(
                    "lattice.nx",
                    l.nx,
                    "a periodic lattice needs an even number of columns, at least 4",
                ));
            }
            if l.notch > 0 && (l.notch + 2 >= l.ny || l.notch >= l.nx) {
                return Err(Error::invalid(
                    "lattice.notch",
                    l.notch,
                    "the notch must be smaller than ny - 2 and nx",
                ));
            }
            if 2 * l.damped_rows > l.ny - 2 {
                return Err(Error::invalid(
                    "lattice.damped_rows",
                    l.damped_rows,
                    "more damped rows than the lattice has mobile rows",
                ));
            }
            if 2 * l.grip_rows > l.ny - 2 {
                return Err(Error::invalid(
                    "lattice.grip_rows",
                    l.grip_rows,
                    "more grip rows than the lattice has mobile rows",
                ));
            }
            if 2 * l.damped_columns > l.nx {
                return Err(Error::invalid(
                    "lattice.damped_columns",
                    l.damped_columns,
                    "more damped columns than the lattice has",
                ));
            }
        }
        if !(finite("lattice.pore_radius", l.pore_radius)? >= 0.5) {
            return Err(Error::invalid(
                "lattice.pore_radius",
                l.pore_radius,
                "must be at least 0.5 spacings (a pore holds at least one bond's midpoint)",
            ));
        }
        if l.porosity_kind != crate::lattice::porosity::PorosityKind::Bonds && l.porosity > 0.6 {
            return Err(Error::invalid(
                "lattice.porosity",
                l.porosity,
                "sites and pores remove at most 0.6 of the bonds (past it no network spans the sample)",
            ));
        }
        if !(finite("lattice.porosity", l.porosity)? >= 0.0 && l.porosity < 1.0) {
            return Err(Error::invalid("lattice.porosity", l.porosity, "must lie in [0, 1)"));
        }
        Ok(())
    }
}
