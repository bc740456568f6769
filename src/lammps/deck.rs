//! LAMMPS input decks that reproduce a scene's protocol on the same network.
//!
//! The deck is `lammps_inputs/template/in.fracnet.template` with the scene's
//! values filled in; it reads the data file written by [`super::data`]. One
//! `run N` per strain step, exactly as the native engine (see
//! [`crate::simulation`]): LAMMPS's velocity Verlet with `fix viscous`
//! computes the native leap-frog step for step, and a new `run` starts with a
//! half kick from the full-step velocity, as the native engine does after a
//! measurement.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::integrate::State;
use crate::lattice::{role, Network};
use crate::protocol::StrainMode;
use std::path::Path;

/// The deck template, with `{{NAME}}` placeholders.
pub const TEMPLATE: &str = include_str!("../../lammps_inputs/template/in.fracnet.template");

/// File name of the input deck in a deck directory.
pub const INPUT_FILE: &str = "in.fracnet";
/// File name of the data file in a deck directory.
pub const DATA_FILE: &str = "lattice.data";

/// What to add to the plain deck.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DeckOptions {
    /// Strain steps to run; default `max_strain / increment` rounded up.
    pub strain_steps: Option<usize>,
    /// Dump positions (`traj.dump`, sorted by id, 17 digits) every this many MD steps.
    pub dump_every: Option<u64>,
    /// Relax each strain step by energy minimisation (`minimize`, force
    /// tolerance 1e-13) instead of N MD steps: the static limit.
    pub minimize: bool,
    /// One bond type per bond, its rest length in the data file
    /// ([`super::data::write_string_with`]): LAMMPS then holds a network of
    /// many rest lengths, but `fix bond/break` (one Rmax per type) tests
    /// bond 1 alone, so such a deck times a step and is no model run
    /// (`fracnet bench`'s random network).
    pub bond_type_per_bond: bool,
}

/// A generated deck: input text and data file text.
#[derive(Clone, Debug, PartialEq)]
pub struct Deck {
    /// `in.fracnet`.
    pub input: String,
    /// `lattice.data`.
    pub data: String,
}

fn num(v: f64) -> String {
    // Shortest text that reads back to the same f64.
    format!("{v:?}")
}

/// Refuses a network the deck cannot hold: one whose bonds have rest
/// lengths other than 1 (the deck's `bond_coeff` gives every bond r0 = 1,
/// and LAMMPS's `bond_style harmonic` and `fix bond/break` take one r0 and
/// one Rmax per bond type, where a random network has a rest length per bond).
pub fn check_network(net: &Network) -> crate::error::Result<()> {
    let intact = |b: &usize| net.bond_state[*b] == crate::lattice::BondState::Intact;
    let other = (0..net.slots())
        .filter(intact)
        .filter(|&b| net.rest_length[b] != 1.0)
        .count();
    if other == 0 {
        return Ok(());
    }
    Err(crate::error::Error::invalid(
        "lattice.file",
        format!("{other} bonds of rest length other than 1"),
        "a LAMMPS deck gives every bond the rest length 1 (bond_style harmonic and fix bond/break take one r0 and one Rmax per bond type, and this network's bonds have many): no deck is written for it",
    ))
}

/// Fills the template for `cfg` and the network `net` (at rest).
pub fn generate(cfg: &Config, net: &Network, opts: &DeckOptions) -> Deck {
    let state = State::at_rest(net.atoms());
    let k = 0.5 * cfg.dynamics.alpha;
    let per_bond = opts.bond_type_per_bond.then_some(k);
    let data = super::data::write_string_with(net, &state, &format!("scene {} seed {}", cfg.name, cfg.seed), per_bond);
    let nsteps = opts.strain_steps.unwrap_or_else(|| cfg.strain.steps());
    let boundary = if net.periodic_x.is_some() { "p s p" } else { "s s p" };
    let thermostat = match cfg.thermostat.t_star {
        Some(t) => {
            let mobile = net.flags.iter().filter(|&&f| f & role::FROZEN == 0).count();
            let eps_c = crate::units::breaking_energy(cfg.dynamics.alpha, cfg.dynamics.break_length);
            // E = n kT in 2D (kB = 1 in lj units): kT = T* eps_c / n_mobile.
            let kt = t * eps_c / mobile.max(1) as f64;
            format!(
                "# Langevin thermostat at T* = {t}: kT = T* eps_c / n_mobile = {kt:?}.\n\
                 variable        kT      index {kt:?}\n\
                 fix             thermostat mobile langevin ${{kT}} ${{kT}} {} {}\n",
                num(cfg.thermostat.damp),
                1 + cfg.seed % 900_000_000
            )
        }
        None => String::new(),
    };
    let ramp_moves = |bottom: &str, top: &str| {
        format!(
            "# ramp: the clamps move at constant speed over the N steps (the whole increment).\n\
             variable        vramp   equal ${{dY}}/(${{N}}*${{dt}})\n\
             fix             ramp_bottom bottom move linear 0.0 {bottom} 0.0\n\
             fix             ramp_top top move linear 0.0 {top} 0.0"
        )
    };
    let (strain_setup, displace) = match (cfg.strain.mode, cfg.strain.ramp) {
        (StrainMode::Boundary, true) => (String::new(), ramp_moves("$(-0.5*v_vramp)", "$(0.5*v_vramp)")),
        (StrainMode::Top, true) => (String::new(), ramp_moves("0.0", "${vramp}")),
        (mode, _) => match mode {
            StrainMode::Boundary => (
                String::new(),
                "# boundary mode: the clamp rows move apart by dY/2 each.\n\
             displace_atoms  top move 0.0 $(0.5*v_dY) 0.0 units box\n\
             displace_atoms  bottom move 0.0 $(-0.5*v_dY) 0.0 units box"
                    .to_string(),
            ),
            StrainMode::Top => (
                String::new(),
                "# top mode: only the top clamps move.\ndisplace_atoms  top move 0.0 ${dY} 0.0 units box".to_string(),
            ),
            StrainMode::Affine => (
                format!(
                    "\n# affine mode: every atom moves by dY (y_ref - y_mid) / H, y_ref its initial height.\n\
                 fix             yref all store/state 0 y\n\
                 variable        dyaff atom ${{dY}}*(f_yref-({}))/${{H}}\n",
                    num(crate::protocol::mid_height(net))
                ),
                "displace_atoms  all move 0.0 v_dyaff 0.0 units box".to_string(),
            ),
        },
    };
    let after_run = if cfg.strain.ramp {
        "unfix           ramp_bottom\nunfix           ramp_top\n"
    } else {
        ""
    };
    let trajectory = match opts.dump_every {
        Some(k) => format!(
            "\n# positions for the trajectory comparison\n\
             dump            traj all custom {k} traj.dump id x y\n\
             dump_modify     traj sort id format float %.17g\n"
        ),
        None => String::new(),
    };
    let every = cfg.strain.sample_every;
    let averages = if opts.minimize {
        "# static limit: the state at the end of the minimisation is the average.\n\
         variable        ke_mean equal c_ke\n\
         variable        top_mean equal f_hold_top[2]\n\
         variable        bottom_mean equal f_hold_bottom[2]"
            .to_string()
    } else {
        // Every step of the window, or every `sample_every`-th counted back
        // from its last step, as fracnet samples them.
        let ave = if every == 1 {
            "ave/time 1 $(ceil(v_window*v_N):%.0f) ${N}".to_string()
        } else {
            let w = cfg.strain.window_steps();
            format!("ave/time {every} {} ${{N}}", (w - 1) / every + 1)
        };
        format!(
            "# Averages over the last ceil(window N) steps of each run, as fracnet's\n\
             # steps.csv (kinetic_energy_mean, stress_*_mean).\n\
             fix             window all {ave} c_ke f_hold_top[2] f_hold_bottom[2]\n\
             variable        ke_mean equal f_window[1]\n\
             variable        top_mean equal f_window[2]\n\
             variable        bottom_mean equal f_window[3]"
        )
    };
    let breaking_note = match cfg.dynamics.breaking {
        crate::breaking::BreakRule::Lammps => {
            "# Breaking rule \"lammps\", as in the scene: each atom loses at most its longest\n\
             # bond over Rmax per step, and only if the other atom picked it too.\n"
                .to_string()
        }
        crate::breaking::BreakRule::All => {
            "# NOTE: the scene breaks every bond over d* at once (rule \"all\"); fix bond/break\n\
             # cannot: it breaks at most one bond per atom per step (the mutual longest).\n\
             # This deck runs LAMMPS's rule, which fracnet runs with dynamics.breaking = \"lammps\".\n"
                .to_string()
        }
    };
    // One bond type (grip bonds type 2: the same spring, never passed to fix
    // bond/break), or one per bond with its coefficients in the data file.
    let bond_coeffs = if opts.bond_type_per_bond {
        "# One bond type per bond, its K and r0 in the data file's Bond Coeffs: fix bond/break\n\
         # below tests bond 1 alone (a deck that times a step, not a model run).\n"
            .to_string()
    } else if net.unbreakable.is_empty() {
        format!("bond_coeff      1 {} 1.0\n", num(k))
    } else {
        format!(
            "bond_coeff      1 {k} 1.0\n# Grips: the bonds next to the clamps (type 2) never break.\nbond_coeff      2 {k} 1.0\n",
            k = num(k)
        )
    };
    let input = TEMPLATE
        .replace("{{VERSION}}", crate::VERSION)
        .replace("{{SCENE}}", &cfg.name)
        .replace("{{SEED}}", &cfg.seed.to_string())
        .replace("{{DATA}}", DATA_FILE)
        .replace("{{DT}}", &num(cfg.dynamics.dt))
        .replace("{{N}}", &cfg.strain.steps_between.to_string())
        .replace("{{DE}}", &num(cfg.strain.increment))
        .replace("{{NSTEPS}}", &nsteps.to_string())
        .replace("{{GAMMA}}", &num(cfg.dynamics.gamma))
        .replace("{{WINDOW}}", &num(cfg.strain.ke_window))
        .replace("{{BREAKING_NOTE}}", &breaking_note)
        .replace("{{AVERAGES}}", &averages)
        .replace("{{RMAX}}", &num(cfg.dynamics.break_length))
        .replace("{{H}}", &num(net.height))
        .replace("{{L}}", &num(net.length))
        .replace("{{BOUNDARY}}", boundary)
        .replace("{{BOND_COEFFS}}", &bond_coeffs)
        .replace("{{THERMOSTAT}}", thermostat.trim_end())
        .replace("{{STRAIN_SETUP}}", &strain_setup)
        .replace("{{TRAJECTORY}}", &trajectory)
        .replace("{{DISPLACE}}", &displace)
        .replace("{{AFTER_RUN}}", after_run);
    let input = if opts.minimize {
        input.replace(
            "run             ${N} post no",
            "# static limit: relax to the energy minimum with the clamps held.\nminimize        0.0 1.0e-13 100000 1000000",
        )
    } else {
        input
    };
    Deck { input, data }
}

/// Writes `in.fracnet` and `lattice.data` into `dir` (created if needed).
pub fn write(dir: &Path, deck: &Deck) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for (name, text) in [(INPUT_FILE, &deck.input), (DATA_FILE, &deck.data)] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| Error::io(&p, e))?;
    }
    Ok(())
}
