//! The loading-protocol study (`fracnet calibrate`, `docs/protocol.md`): which
//! way of applying the strain steps, and which damping, gives the paper's
//! temperature (T* = 80 at N = 1e5, 8 at N = 1e6, flat over the test, for
//! c = 0 and c = 0.3).
//!
//! Each candidate is a set of changes to a base scene. One run per
//! (candidate, porosity, N) records, strain step by strain step, the paper's
//! T* (the kinetic energy at the last step before the next increase), its
//! window mean, the averaged stress and the broken bonds; within the first
//! interval, the kinetic energy at log-spaced times (the decay after a single
//! step, which gives E_in and the decay law); and at the end, where the
//! kinetic energy sits (a per-atom map, and the fractions in the side bands,
//! the bands next to the clamps and the bulk).

use crate::config::Config;
use crate::error::{Error, Result};
use crate::failure::fit_line;
use crate::lattice::role;
use crate::measure::Row;
use crate::protocol::StrainMode;
use crate::simulation::Simulation;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A loading protocol to try: a name, why it is tried, and what it changes.
pub struct Candidate {
    /// Short name (used in file names).
    pub name: &'static str,
    /// What it does and why it is a candidate.
    pub why: &'static str,
    /// The changes to the base configuration.
    pub apply: fn(&mut Config),
}

/// The candidates, in the order of the study.
pub const CANDIDATES: [Candidate; 9] = [
    Candidate {
        name: "jump",
        why: "both clamp rows jump apart by de H/2 at each increase; one damped column per side, gamma = 1 as a force -gamma v (the paper's text read literally)",
        apply: |_| {},
    },
    Candidate {
        name: "jump-wide",
        why: "the jump with 20 damped columns per side: the damped band the paper may have meant by 'borders'",
        apply: |c| c.lattice.damped_columns = 20,
    },
    Candidate {
        name: "jump-reset",
        why: "the jump with 'complete damping' read as a velocity factor: gamma = 1/dt = 100 sets the border velocities to dt F every step",
        apply: |c| c.dynamics.gamma = 1.0 / c.dynamics.dt,
    },
    Candidate {
        name: "jump-matched",
        why: "the jump with gamma = 0.02: a border damped at gamma >> omega holds still and reflects slow waves (omega ~ 0.02 between the clamps); gamma ~ omega absorbs them",
        apply: |c| c.dynamics.gamma = 0.02,
    },
    Candidate {
        name: "jump-rows",
        why: "the jump with the row next to each clamp damped too (gamma = 1): the jump puts its energy next to the clamps, in standing waves that never reach the side borders",
        apply: |c| c.lattice.damped_rows = 1,
    },
    Candidate {
        name: "ramp",
        why: "the clamps move at constant speed over each interval: no jump, the gentlest loading through the clamps",
        apply: |c| c.strain.ramp = true,
    },
    Candidate {
        name: "affine",
        why: "every atom moves with the affine strain at each increase ('a deformation of each spring, hence into atoms motion'): energy only where the network is not affine (pores, notch, free sides)",
        apply: |c| c.strain.mode = StrainMode::Affine,
    },
    Candidate {
        name: "affine-rows",
        why: "affine steps with the rows next to the clamps damped",
        apply: |c| {
            c.strain.mode = StrainMode::Affine;
            c.lattice.damped_rows = 1;
        },
    },
    Candidate {
        name: "ramp-rows",
        why: "the ramp with the rows next to the clamps damped",
        apply: |c| {
            c.strain.ramp = true;
            c.lattice.damped_rows = 1;
        },
    },
];

/// The candidate called `name`.
pub fn candidate(name: &str) -> Result<&'static Candidate> {
    CANDIDATES.iter().find(|c| c.name == name).ok_or_else(|| {
        let names: Vec<&str> = CANDIDATES.iter().map(|c| c.name).collect();
        Error::invalid("candidate", name, &format!("is not one of {}", names.join(", ")))
    })
}

/// The paper's T* at `n` MD steps per strain step: 80 at 1e5, 8 at 1e6 (E N constant).
pub fn paper_t_star(n: u64) -> f64 {
    8e6 / n as f64
}

/// Where the kinetic energy sits at the end of a run, as fractions of the total.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergyPlaces {
    /// Within 10 columns of the left or right border.
    pub side_bands: f64,
    /// Within 10 rows of a clamped row (outside the side bands).
    pub clamp_bands: f64,
    /// Everywhere else.
    pub bulk: f64,
}

/// One run of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StudyRun {
    /// Candidate name.
    pub candidate: String,
    /// Porosity c.
    pub porosity: f64,
    /// MD steps per strain step.
    pub steps_between: u64,
    /// The measurements after each strain step.
    pub rows: Vec<Row>,
    /// Kinetic energy in the first interval: (MD steps after the increase, E).
    pub decay: Vec<(u64, f64)>,
    /// Largest kinetic energy in the first interval (the energy one step sets in motion).
    pub e_in: f64,
    /// MD steps after the first increase at which E first fell below e_in / 2 (none: never).
    pub half_life: Option<u64>,
    /// Slope of log E against log t over the last decade of the first interval.
    pub decay_exponent: f64,
    /// Where the kinetic energy sits at the end.
    pub places: EnergyPlaces,
    /// Slope and intercept of stress_sum_mean against strain over the rows.
    pub slope: f64,
    /// Its intercept (the stress offset, at these strains).
    pub intercept: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
}

impl StudyRun {
    /// The paper's T* of each strain step (the kinetic energy just before the next increase).
    pub fn t_star(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r.t_star).collect()
    }

    /// Mean and relative spread (std / mean) of T* over the strain steps
    /// after the first (the steady state, if there is one).
    pub fn steady_t_star(&self) -> (f64, f64) {
        let t: Vec<f64> = self.t_star().into_iter().skip(1).collect();
        let t = if t.is_empty() { self.t_star() } else { t };
        let n = t.len() as f64;
        let m = t.iter().sum::<f64>() / n;
        let var = t.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
        (m, var.sqrt() / m)
    }

    /// Ratio of the last T* to the second: 1 when flat, above when it grows;
    /// NaN with fewer than three strain steps (nothing to compare).
    pub fn growth(&self) -> f64 {
        let t = self.t_star();
        match (t.get(1), t.last()) {
            (Some(a), Some(b)) if t.len() >= 3 => b / a,
            _ => f64::NAN,
        }
    }
}

/// Log-spaced trace points (1, 2, 5 per decade) from 100 MD steps to `n`.
pub fn trace_points(n: u64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut decade = 100;
    while decade < n {
        for m in [1, 2, 5] {
            let t = m * decade;
            if t < n {
                out.push(t);
            }
        }
        decade *= 10;
    }
    out
}

/// The configuration of one run: `base` without damped rows (the paper's
/// text), then the candidate's changes, the porosity and N.
pub fn configure(base: &Config, cand: &Candidate, porosity: f64, n: u64, strain_steps: usize) -> Config {
    let mut cfg = base.clone();
    // Every candidate starts from the paper's text: damping on the side borders only.
    cfg.lattice.damped_rows = 0;
    (cand.apply)(&mut cfg);
    cfg.name = format!("{}-c{porosity}-N{n}", cand.name);
    cfg.lattice.porosity = porosity;
    cfg.strain.steps_between = n;
    cfg.strain.max_strain = strain_steps as f64 * cfg.strain.increment;
    // The study watches the loading: no stop rule cuts a run short.
    cfg.strain.stop_stress_fraction = 0.0;
    cfg
}

/// Runs one candidate: `strain_steps` strain steps of `cfg` (from
/// [`configure`]), calling `on_row` after each. Returns the run and the
/// per-atom kinetic energy at the end (0 for atoms that are not present).
pub fn run(cfg: &Config, cand: &Candidate, on_row: &mut dyn FnMut(&Row)) -> Result<(StudyRun, Vec<f64>)> {
    let started = std::time::Instant::now();
    let mut sim = crate::build::simulation(cfg)?;
    let n = cfg.strain.steps_between;
    let (first, decay) = sim.strain_step_traced(&trace_points(n))?;
    on_row(&first);
    let mut decay = decay;
    decay.push((n, first.kinetic_energy));
    while !sim.finished() {
        let row = sim.strain_step()?;
        on_row(&row);
    }
    let e_in = decay.iter().map(|d| d.1).fold(0.0, f64::max);
    let half_life = decay.iter().find(|d| d.1 < 0.5 * e_in).map(|d| d.0);
    let late: Vec<&(u64, f64)> = decay.iter().filter(|d| d.0 * 10 >= n && d.1 > 0.0).collect();
    let decay_exponent = fit_line(
        &late.iter().map(|d| (d.0 as f64).ln()).collect::<Vec<_>>(),
        &late.iter().map(|d| d.1.ln()).collect::<Vec<_>>(),
    )
    .map_or(f64::NAN, |f| f.slope);
    let ke: Vec<f64> = (0..sim.net().atoms())
        .map(|a| 0.5 * (sim.state().vx[a].powi(2) + sim.state().vy[a].powi(2)))
        .collect();
    let places = places(&sim, &ke);
    let xs: Vec<f64> = sim.rows().iter().map(|r| r.strain).collect();
    let ys: Vec<f64> = sim.rows().iter().map(|r| r.stress_sum_mean).collect();
    let fit = fit_line(&xs, &ys);
    Ok((
        StudyRun {
            candidate: cand.name.to_string(),
            porosity: cfg.lattice.porosity,
            steps_between: n,
            rows: sim.rows().to_vec(),
            decay,
            e_in,
            half_life,
            decay_exponent,
            places,
            slope: fit.map_or(f64::NAN, |f| f.slope),
            intercept: fit.map_or(f64::NAN, |f| f.intercept),
            wall_seconds: started.elapsed().as_secs_f64(),
        },
        ke,
    ))
}

fn places(sim: &Simulation, ke: &[f64]) -> EnergyPlaces {
    const BAND: usize = 10;
    let Some(lat) = sim.net().lattice else {
        return EnergyPlaces {
            side_bands: f64::NAN,
            clamp_bands: f64::NAN,
            bulk: f64::NAN,
        };
    };
    let (mut side, mut clamp, mut bulk) = (0.0, 0.0, 0.0);
    for c in 0..lat.nx {
        for r in 0..lat.ny {
            let e = ke[lat.index(c, r)];
            if c < BAND || c + BAND >= lat.nx {
                side += e;
            } else if r <= BAND || r + BAND >= lat.ny - 1 {
                clamp += e;
            } else {
                bulk += e;
            }
        }
    }
    let total = side + clamp + bulk;
    EnergyPlaces {
        side_bands: side / total,
        clamp_bands: clamp / total,
        bulk: bulk / total,
    }
}

/// Writes the per-atom kinetic energy `ke` of a triangular lattice as a PNG,
/// one pixel per site (x along the columns, y up), log10 E on a colour scale
/// from 1e-8 of the largest value (dark blue) to the largest (yellow);
/// removed atoms and the clamps are grey.
pub fn write_energy_map(sim_net: &crate::lattice::Network, ke: &[f64], path: &Path) -> Result<()> {
    let lat = sim_net
        .lattice
        .ok_or_else(|| Error::invalid("lattice", "file", "an energy map needs a triangular lattice"))?;
    let (w, h) = (lat.nx as u32, lat.ny as u32);
    let top = ke.iter().copied().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let mut buf = vec![0u8; (w * h * 3) as usize];
    for c in 0..lat.nx {
        for r in 0..lat.ny {
            let a = lat.index(c, r);
            let px = ((lat.ny - 1 - r) * lat.nx + c) * 3;
            let rgb = if sim_net.flags[a] & role::FROZEN != 0 {
                [128, 128, 128]
            } else {
                let t = ((ke[a] / top).max(1e-8).log10() / 8.0 + 1.0).clamp(0.0, 1.0);
                colour(t)
            };
            buf[px..px + 3].copy_from_slice(&rgb);
        }
    }
    crate::plot::write_rgb(path, w, h, &buf)
}

/// A dark-blue to yellow scale for t in [0, 1].
fn colour(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 4] = [
        [20.0, 20.0, 90.0],
        [30.0, 140.0, 140.0],
        [120.0, 200.0, 60.0],
        [250.0, 230.0, 30.0],
    ];
    let x = t * 3.0;
    let k = (x.floor() as usize).min(2);
    let f = x - k as f64;
    let mut out = [0u8; 3];
    for i in 0..3 {
        out[i] = (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8;
    }
    out
}

/// The study's table as Markdown: one line per run.
pub fn table(runs: &[StudyRun]) -> String {
    let mut s = String::from(
        "| candidate | c | N | E_in | E half-life (steps) | decay exponent | T* per strain step | steady T* (spread) | paper | T* growth | KE sides / clamps / bulk | slope | offset |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in runs {
        let t: Vec<String> = r.t_star().iter().map(|x| format!("{x:.3}")).collect();
        let (m, spread) = r.steady_t_star();
        s.push_str(&format!(
            "| {} | {} | {:.0e} | {:.3e} | {} | {:.2} | {} | {:.3} ({:.0}%) | {:.0} | {:.2} | {:.2} / {:.2} / {:.2} | {:.3} | {:.2e} |\n",
            r.candidate,
            r.porosity,
            r.steps_between as f64,
            r.e_in,
            r.half_life.map_or("never".to_string(), |h| h.to_string()),
            r.decay_exponent,
            t.join(", "),
            m,
            100.0 * spread,
            paper_t_star(r.steps_between),
            r.growth(),
            r.places.side_bands,
            r.places.clamp_bands,
            r.places.bulk,
            r.slope,
            r.intercept
        ));
    }
    s
}

/// How far a run is from the paper: |ln(steady T* / paper T*)| plus
/// |ln(growth)| (0 for the paper's flat T* at its value); runs too short for
/// a growth are judged on the level alone.
pub fn distance_from_paper(r: &StudyRun) -> f64 {
    let (m, _) = r.steady_t_star();
    let g = r.growth();
    (m / paper_t_star(r.steps_between)).ln().abs() + if g.is_nan() { 0.0 } else { g.ln().abs() }
}
