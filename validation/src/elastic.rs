//! The elastic-constant regression (SPEC section 4), from both engines:
//!
//! * a periodic perfect lattice under a uniaxial (affine) strain gives
//!   stress = C22 eps, C22 = 3 sqrt(3)/4;
//! * the free-sided 128 x 48 lattice, top row displaced and relaxed to its
//!   static equilibrium, gives a top-reaction slope of 1.2513.
//!
//! fracnet relaxes with FIRE, LAMMPS with `minimize`.

use crate::cross_check::Check;
use crate::lammps_run::Lammps;
use anyhow::Result;
use fracnet::bond::Harmonic;
use fracnet::config::Config;
use fracnet::integrate::{spring_forces, State};
use fracnet::lammps::deck::{self, DeckOptions};
use fracnet::measure::clamp_reactions;
use fracnet::protocol::{apply_strain, strain_weights, StrainMode};
use fracnet::quasistatic::{relax, Fire};
use std::path::Path;

/// C22 of the triangular lattice, 3 sqrt(3)/4 (unit spring).
pub const C22: f64 = 1.299_038_105_676_658;
/// Top-reaction slope of the free-sided 128 x 48 lattice (SPEC section 4).
pub const FREE_128X48: f64 = 1.2513;
const EPS: f64 = 1e-4;

fn case(name: &str, periodic: bool) -> Config {
    let mut c = Config::scene("quick").expect("quick is built in");
    c.name = name.into();
    c.lattice.porosity = 0.0;
    c.lattice.notch = 0;
    c.lattice.periodic_x = periodic;
    (c.lattice.nx, c.lattice.ny) = if periodic { (32, 21) } else { (128, 48) };
    c.strain.mode = if periodic {
        StrainMode::Affine
    } else {
        StrainMode::Boundary
    };
    c.strain.increment = EPS;
    c.strain.max_strain = EPS;
    c
}

fn native_top_slope(cfg: &Config) -> Result<f64> {
    let net = fracnet::build::network(cfg)?;
    let mut s = State::at_rest(net.atoms());
    apply_strain(&net, &mut s, cfg.strain.mode, EPS, &strain_weights(&net));
    let spring = Harmonic { alpha: 1.0 };
    let r = relax(
        &net,
        &mut s,
        &spring,
        &Fire {
            force_tol: 1e-12,
            ..Fire::default()
        },
    );
    anyhow::ensure!(r.converged, "FIRE did not converge on {}: {r:?}", cfg.name);
    let (mut fx, mut fy) = (vec![0.0; net.atoms()], vec![0.0; net.atoms()]);
    spring_forces(&net, &s, &spring, &mut fx, &mut fy);
    Ok(-clamp_reactions(&net, &fy).0 / net.length / EPS)
}

fn lammps_top_slope(cfg: &Config, lmp: &Lammps, dir: &Path) -> Result<f64> {
    let net = fracnet::build::network(cfg)?;
    let d = deck::generate(
        cfg,
        &net,
        &DeckOptions {
            strain_steps: Some(1),
            dump_every: None,
            minimize: true,
            bond_type_per_bond: false,
        },
    );
    deck::write(dir, &d)?;
    let run = lmp.run(dir, 1, 1)?;
    Ok(-run.rows[0].top_force / net.length / EPS)
}

/// Runs the four elastic checks; LAMMPS work goes under `dir`.
pub fn checks(lmp: &Lammps, dir: &Path) -> Result<Vec<Check>> {
    let periodic = case("elastic-periodic-32x21", true);
    let free = case("elastic-free-128x48", false);
    let mut out = Vec::new();
    // Tolerances: the affine state is exact up to the O(eps) = 1e-4 bond
    // nonlinearity, so 0.5% (the bound asked for) is loose; the free-sided
    // value is quoted to 4 digits from a linear solve: 1%.
    for (engine, slope) in [
        ("fracnet", native_top_slope(&periodic)?),
        ("LAMMPS", lammps_top_slope(&periodic, lmp, &dir.join("periodic"))?),
    ] {
        out.push(Check::relative(
            &format!("C22 (periodic 32 x 21, affine), {engine}"),
            slope,
            C22,
            5e-3,
        ));
    }
    for (engine, slope) in [
        ("fracnet", native_top_slope(&free)?),
        ("LAMMPS", lammps_top_slope(&free, lmp, &dir.join("free"))?),
    ] {
        out.push(Check::relative(
            &format!("top slope (free 128 x 48, static), {engine}"),
            slope,
            FREE_128X48,
            1e-2,
        ));
    }
    Ok(out)
}
