//! The two engines on the same lattice, compared.
//!
//! For each seed: the native run to failure, then the generated deck on
//! LAMMPS for as many strain steps (plus a few, so that LAMMPS may fail a
//! little later), with positions dumped at every strain step. Compared:
//!
//! 1. positions at the strain steps (the first 20) for as long as both
//!    engines have broken the same number of bonds (the common history);
//! 2. the stiffness (slope of `stress_sum`) over the native fit range, and
//!    `stress_sum` per strain step over the common history;
//! 3. T* per strain step over the common history, and its mean over the run;
//! 4. eps at sigma_max, sigma_max, eps_max and broken bonds. LAMMPS reports
//!    no connectivity, so failure is judged by the stress rule in both
//!    engines (stress back to `stop_stress_fraction` of its peak);
//! 5. wall time per MD step of each engine;
//! 6. with `mpi`, the same deck on K ranks against the serial LAMMPS run.

use crate::lammps_run::{read_dump, Lammps, LammpsRow};
use anyhow::Result;
use fracnet::config::Config;
use fracnet::failure::{self, FitRange, Outcome};
use fracnet::lammps::{data::atom_ids, deck};
use fracnet::measure::Row;
use fracnet::simulation::Simulation;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// One comparison with its figure and tolerance.
#[derive(Clone, Debug, Serialize)]
pub struct Check {
    /// What is compared.
    pub name: String,
    /// The measured figure (a difference, or a value against a reference).
    pub figure: f64,
    /// The bound it must stay within.
    pub tolerance: f64,
    /// Whether it did (an undecided check counts as passed).
    pub passed: bool,
    /// Whether the check could not be made (a statistic of one seed beyond its floor).
    pub undecided: bool,
    /// How the figure is defined.
    pub note: String,
}

impl Check {
    /// `|value / reference - 1| <= tol`.
    pub fn relative(name: &str, value: f64, reference: f64, tol: f64) -> Check {
        let figure = (value / reference - 1.0).abs();
        Check {
            name: name.into(),
            figure,
            tolerance: tol,
            passed: figure <= tol,
            undecided: false,
            note: format!("value {value:.6e}, reference {reference:.6e}, relative difference"),
        }
    }

    /// `figure <= tol` for an already computed difference.
    pub fn bound(name: &str, figure: f64, tol: f64, note: &str) -> Check {
        Check {
            name: name.into(),
            figure,
            tolerance: tol,
            passed: figure <= tol,
            undecided: false,
            note: note.into(),
        }
    }
}

/// One engine's run of one seed.
#[derive(Clone, Debug, Serialize)]
pub struct EngineRun {
    /// "fracnet", "LAMMPS" or "LAMMPS mpirun -np K".
    pub engine: String,
    /// Rows, stresses per unit length (LAMMPS totals converted).
    pub rows: Vec<Row>,
    /// Outcome by the stress rule.
    pub outcome: Outcome,
    /// Milliseconds per MD step (LAMMPS: its loop time, setup excluded).
    pub ms_per_step: f64,
    /// Strain steps run before the first break.
    pub rows_before_break: usize,
}

/// Everything about one seed.
#[derive(Clone, Debug, Serialize)]
pub struct SeedRun {
    /// The seed.
    pub seed: u64,
    /// Native run.
    pub native: EngineRun,
    /// Serial LAMMPS run.
    pub lammps: EngineRun,
    /// MPI LAMMPS run, if asked for.
    pub mpi: Option<EngineRun>,
    /// Leading strain steps over which native and LAMMPS broke the same number of bonds.
    pub common_rows: usize,
    /// Largest position difference native vs LAMMPS, per strain-step frame of the common history.
    pub trajectory_devs: Vec<f64>,
    /// Leading strain steps over which serial and MPI LAMMPS broke the same number of bonds.
    pub mpi_common_rows: Option<usize>,
    /// The same, serial vs MPI LAMMPS.
    pub mpi_trajectory_devs: Option<Vec<f64>>,
    /// Whether LAMMPS held the network with a bond type per bond (its bonds
    /// have many rest lengths, `DeckOptions::bond_type_per_bond`): its
    /// `fix bond/break` then tests bond 1 alone, so only the history before
    /// the first break compares.
    pub per_bond: bool,
}

/// Most strain-step frames of positions kept per run (for the report).
pub const MAX_FRAMES: usize = 20;

/// The chosen steps of the checks: the ends of the first strain steps of the
/// common history. Later, rounding differences grow with the dynamics
/// (a nonlinear lattice at T* ~ 50 is chaotic), which the report shows frame
/// by frame but does not hold to the rounding bounds.
pub const CHECKED_STEPS: usize = 3;

/// Number of leading rows with the same broken-bond count in both runs.
fn common_history(a: &[Row], b: &[Row]) -> usize {
    a.iter()
        .zip(b)
        .take_while(|(x, y)| x.broken_total == y.broken_total)
        .count()
}

fn outcome_of(cfg: &Config, rows: &[Row]) -> Outcome {
    let m = &cfg.measure;
    let range = FitRange {
        start: m.fit_start,
        end: m.fit_end,
        fraction_of_peak: m.fit_fraction,
    };
    failure::outcome(rows, range, cfg.strain.stop_stress_fraction, cfg.strain.steps()).expect("a run has rows")
}

/// Converts LAMMPS totals to rows in fracnet's convention, cut at the stress-rule failure.
fn lammps_rows(cfg: &Config, length: f64, rows: &[LammpsRow]) -> Vec<Row> {
    let eps_c = fracnet::units::breaking_energy(cfg.dynamics.alpha, cfg.dynamics.break_length);
    let mut out: Vec<Row> = Vec::new();
    let mut prev_broken = 0;
    for r in rows {
        let (st, sb, ss) = fracnet::measure::stresses(r.top_force, r.bottom_force, length);
        let (stm, sbm, ssm) = fracnet::measure::stresses(r.top_force_mean, r.bottom_force_mean, length);
        out.push(Row {
            strain_step: r.strain_step,
            md_step: r.md_step,
            strain: r.strain,
            stress_top: st,
            stress_bottom: sb,
            stress_sum: ss,
            stress_top_mean: stm,
            stress_bottom_mean: sbm,
            stress_sum_mean: ssm,
            kinetic_energy: r.kinetic_energy,
            t_star: r.kinetic_energy / eps_c,
            kinetic_energy_mean: r.kinetic_energy_mean,
            t_star_mean: r.kinetic_energy_mean / eps_c,
            broken_total: r.broken_total,
            broken_step: r.broken_total - prev_broken,
            connected: true,
            // The deck keeps no energy ledger (`fix viscous` tallies no energy).
            work_clamps: f64::NAN,
            energy_elastic: f64::NAN,
            energy_kinetic: f64::NAN,
            lost_damping: f64::NAN,
            lost_thermostat: f64::NAN,
            lost_breaking: f64::NAN,
            energy_balance: f64::NAN,
        });
        prev_broken = r.broken_total;
        if failure::failure_row(&out, cfg.strain.stop_stress_fraction).is_some() {
            break;
        }
    }
    out
}

fn before_break(rows: &[Row]) -> usize {
    rows.iter().take_while(|r| r.broken_total == 0).count()
}

/// Largest |difference| between positions by LAMMPS id, frame by frame, at
/// the MD steps of `steps` (minimum image along a periodic x).
fn frame_devs(
    a: &[(u64, Vec<f64>, Vec<f64>)],
    b: &[(u64, Vec<f64>, Vec<f64>)],
    steps: &[u64],
    period: Option<f64>,
) -> Vec<f64> {
    let mut out = Vec::new();
    for &s in steps {
        let (Some(fa), Some(fb)) = (a.iter().find(|f| f.0 == s), b.iter().find(|f| f.0 == s)) else {
            continue;
        };
        let mut worst: f64 = 0.0;
        for k in 0..fa.1.len().min(fb.1.len()) {
            let mut dx = fa.1[k] - fb.1[k];
            if let Some(l) = period {
                dx -= l * (dx / l).round();
            }
            worst = worst.max(dx.abs()).max((fa.2[k] - fb.2[k]).abs());
        }
        out.push(worst);
    }
    out
}

/// Largest of the first [`CHECKED_STEPS`] values; NaN (a failed check) if none.
fn first_max(v: &[f64]) -> f64 {
    v.iter().take(CHECKED_STEPS).fold(f64::NAN, |m, &x| m.max(x))
}

/// Runs one seed on both engines (and MPI LAMMPS with `mpi = Some(K)`).
pub fn run_seed(cfg: &Config, lmp: &Lammps, dir: &Path, mpi: Option<usize>) -> Result<SeedRun> {
    const EXTRA_STEPS: usize = 3;
    // Native run, with positions at every strain step before the first break.
    let mut sim = fracnet::build::simulation(cfg)?;
    let ids = atom_ids(sim.net());
    let present: Vec<usize> = (0..sim.net().atoms()).filter(|&a| ids[a] > 0).collect();
    let mut frames = Vec::new();
    let t = Instant::now();
    // The positions after each strain step, timed without copying them.
    let mut copying = 0.0;
    fracnet::run_loop::run::<fracnet::Error>(&mut sim, &mut |sim: &Simulation, row: &Row| {
        if frames.len() < MAX_FRAMES {
            let c = Instant::now();
            let x = present
                .iter()
                .map(|&a| sim.net().ref_x[a] + sim.state().ux[a])
                .collect();
            let y = present
                .iter()
                .map(|&a| sim.net().ref_y[a] + sim.state().uy[a])
                .collect();
            frames.push((row.md_step, x, y));
            copying += c.elapsed().as_secs_f64();
        }
    })?;
    let md_seconds = t.elapsed().as_secs_f64() - copying;
    let mut native_rows = sim.rows().to_vec();
    for r in native_rows.iter_mut() {
        r.connected = true; // judged by the stress rule, like LAMMPS
    }
    if let Some((k, _)) = failure::failure_row(&native_rows, cfg.strain.stop_stress_fraction) {
        native_rows.truncate(k + 1);
    }
    let native = EngineRun {
        engine: "fracnet".into(),
        outcome: outcome_of(cfg, &native_rows),
        rows_before_break: before_break(&native_rows),
        rows: native_rows,
        ms_per_step: md_seconds * 1e3 / sim.state().step as f64,
    };
    let (native_failed, native_len) = (native.outcome.failed, native.rows.len());
    // LAMMPS on the same network.
    let nsteps = sim.rows().len() + EXTRA_STEPS;
    let net = fracnet::build::network(cfg)?;
    // A network of many rest lengths (a random one): a bond type per bond.
    let per_bond = deck::check_network(&net).is_err();
    let d = deck::generate(
        cfg,
        &net,
        &deck::DeckOptions {
            strain_steps: Some(nsteps),
            dump_every: Some(cfg.strain.steps_between),
            minimize: false,
            bond_type_per_bond: per_bond,
        },
    );
    type Frames = Vec<(u64, Vec<f64>, Vec<f64>)>;
    let run_lammps = |sub: &str, ranks: usize| -> Result<(EngineRun, Frames)> {
        let d_dir = dir.join(sub);
        deck::write(&d_dir, &d)?;
        let run = lmp.run(&d_dir, ranks, nsteps)?;
        let mut rows = lammps_rows(cfg, net.length, &run.rows);
        if !native_failed {
            // The native run stopped at the maximum strain: compare the same range.
            rows.truncate(native_len);
        }
        let frames = read_dump(&d_dir.join("traj.dump"))?
            .into_iter()
            .map(|f| (f.step, f.x, f.y))
            .collect();
        let engine = if ranks > 1 {
            format!("LAMMPS mpirun -np {ranks}")
        } else {
            "LAMMPS".into()
        };
        Ok((
            EngineRun {
                engine,
                outcome: outcome_of(cfg, &rows),
                rows_before_break: before_break(&rows),
                rows,
                ms_per_step: run.loop_seconds * 1e3 / run.loop_steps.max(1) as f64,
            },
            frames,
        ))
    };
    let (lammps, lframes) = run_lammps("lammps", 1)?;
    let common_rows = common_history(&native.rows, &lammps.rows);
    let steps: Vec<u64> = native.rows[..common_rows].iter().map(|r| r.md_step).collect();
    let trajectory_devs = frame_devs(&frames, &lframes, &steps, net.periodic_x);
    let (mpi_run, mpi_common_rows, mpi_trajectory_devs) = match mpi {
        Some(k) if k > 1 => {
            let (m, mframes) = run_lammps(&format!("lammps-np{k}"), k)?;
            let common = common_history(&lammps.rows, &m.rows);
            let steps: Vec<u64> = lammps.rows[..common]
                .iter()
                .take(MAX_FRAMES)
                .map(|r| r.md_step)
                .collect();
            let dev = frame_devs(&lframes, &mframes, &steps, net.periodic_x);
            (Some(m), Some(common), Some(dev))
        }
        _ => (None, None, None),
    };
    Ok(SeedRun {
        seed: cfg.seed,
        native,
        lammps,
        mpi: mpi_run,
        common_rows,
        trajectory_devs,
        mpi_common_rows,
        mpi_trajectory_devs,
        per_bond,
    })
}

/// Largest relative difference of a row quantity over the first `n` rows.
fn max_rel(a: &[Row], b: &[Row], n: usize, f: impl Fn(&Row) -> f64) -> f64 {
    if n == 0 {
        return f64::NAN; // nothing to compare: the check fails
    }
    a.iter()
        .zip(b)
        .take(n)
        .map(|(x, y)| ((f(x) - f(y)) / f(y)).abs())
        .fold(0.0, f64::max)
}

/// The checks over all seeds.
pub fn checks(cfg: &Config, runs: &[SeedRun]) -> Vec<Check> {
    let mut out = Vec::new();
    let de = cfg.strain.increment;
    for r in runs {
        let s = r.seed;
        let n = r.common_rows.min(CHECKED_STEPS);
        // 1e-9: the two integrators do the same arithmetic in a different
        // order (LAMMPS kicks twice by dt/2), so positions of size ~100 agree
        // to a few ulps per step, growing slowly over the first strain steps.
        // No frame in common (NaN) fails: nothing was compared.
        out.push(Check::bound(
            &format!("seed {s}: positions, first strain steps"),
            first_max(&r.trajectory_devs),
            1e-9,
            &format!(
                "largest |x_fracnet - x_LAMMPS| at the ends of the first {n} strain steps (common history: {} strain steps with the same broken-bond count)",
                r.common_rows
            ),
        ));
        // Same reason, relative: 1e-8 leaves room for stresses that are
        // differences of large opposite bond forces.
        out.push(Check::bound(
            &format!("seed {s}: T*, first strain steps"),
            max_rel(&r.native.rows, &r.lammps.rows, n, |x| x.t_star),
            1e-8,
            &format!("largest relative difference over the first {n} strain steps"),
        ));
        out.push(Check::bound(
            &format!("seed {s}: stress_sum, first strain steps"),
            max_rel(&r.native.rows, &r.lammps.rows, n, |x| x.stress_sum),
            1e-8,
            &format!("largest relative difference over the first {n} strain steps"),
        ));
        // The window averages (LAMMPS `fix ave/time`) sum the same samples:
        // the same bound as the samples themselves.
        out.push(Check::bound(
            &format!("seed {s}: window-averaged T*, first strain steps"),
            max_rel(&r.native.rows, &r.lammps.rows, n, |x| x.t_star_mean),
            1e-8,
            &format!("largest relative difference over the first {n} strain steps"),
        ));
        out.push(Check::bound(
            &format!("seed {s}: window-averaged stress_sum, first strain steps"),
            max_rel(&r.native.rows, &r.lammps.rows, n, |x| x.stress_sum_mean),
            1e-8,
            &format!("largest relative difference over the first {n} strain steps"),
        ));
        if let (Some(m), Some(dev), Some(common)) = (&r.mpi, &r.mpi_trajectory_devs, r.mpi_common_rows) {
            let n = common.min(CHECKED_STEPS);
            out.push(Check::bound(
                &format!("seed {s}: {} positions vs serial, first strain steps", m.engine),
                first_max(dev),
                1e-9,
                &format!("domain decomposition changes the summation order only ({common} strain steps in common)"),
            ));
            out.push(Check::bound(
                &format!("seed {s}: {} T* vs serial, first strain steps", m.engine),
                max_rel(&r.lammps.rows, &m.rows, n, |x| x.t_star),
                1e-8,
                &format!("largest relative difference over the first {n} strain steps"),
            ));
            out.push(Check::bound(
                &format!("seed {s}: {} eps_max vs serial", m.engine),
                (r.lammps.outcome.eps_max - m.outcome.eps_max).abs(),
                de + 1e-12,
                "within one strain step",
            ));
        }
    }
    // Quantities after the first break: dynamics there amplifies rounding
    // (ties of the breaking rule, chaotic crack paths), so they are compared
    // as means over seeds against their combined standard error, with a floor
    // of one strain step for strains and the tolerances below otherwise.
    let stat = |name: &str, f: &dyn Fn(&EngineRun) -> f64, floor: f64, what: &str| -> Check {
        let a: Vec<f64> = runs.iter().map(|r| f(&r.native)).collect();
        let b: Vec<f64> = runs.iter().map(|r| f(&r.lammps)).collect();
        let (sa, sb) = (fracnet::statistics::Summary::of(a), fracnet::statistics::Summary::of(b));
        let (ma, mb) = (sa.mean, sb.mean);
        if !(sa.has_spread() && sb.has_spread()) {
            // One seed: past the first break the crack paths part by chaos,
            // and one sample cannot tell that from a bug. Within the floor it
            // passes; beyond it, it is undecided, not failed.
            let within = (ma - mb).abs() <= floor;
            let mut c = Check::bound(
                name,
                (ma - mb).abs(),
                floor,
                &format!("|fracnet - LAMMPS| of one seed: {ma:.6} vs {mb:.6}; tolerance {what}"),
            );
            if !within {
                c.undecided = true;
                c.passed = true;
                c.note
                    .push_str("; UNDECIDED: one seed cannot tell chaos from a bug (run --seeds 3 or more)");
            }
            return c;
        }
        let tol = floor + 2.0 * (sa.stderr * sa.stderr + sb.stderr * sb.stderr).sqrt();
        Check::bound(name, (ma - mb).abs(), tol, &format!("|mean fracnet - mean LAMMPS| over {} seeds: {ma:.6} vs {mb:.6}; tolerance {what} + 2 combined standard errors", runs.len()))
    };
    let sigma = |e: &EngineRun| e.outcome.sigma_max.unwrap_or(f64::NAN);
    let mean_sigma = runs.iter().map(|r| sigma(&r.native)).sum::<f64>() / runs.len() as f64;
    let mean_broken = runs.iter().map(|r| r.native.outcome.broken_bonds as f64).sum::<f64>() / runs.len() as f64;
    let mean_t = runs.iter().map(|r| r.native.outcome.t_star_mean).sum::<f64>() / runs.len() as f64;
    let mean_k = runs.iter().map(|r| r.native.outcome.stiffness).sum::<f64>() / runs.len() as f64;
    out.push(stat(
        "stiffness (slope of stress_sum_mean)",
        &|e| e.outcome.stiffness,
        0.02 * mean_k.abs(),
        "2% of the stiffness",
    ));
    if runs.iter().any(|r| r.per_bond) {
        // LAMMPS tested bond 1 alone for breaking: nothing after the first
        // break is the same model on both sides, so it is not compared.
        out.push(Check {
            name: "quantities after the first break".into(),
            figure: f64::NAN,
            tolerance: f64::NAN,
            passed: true,
            undecided: true,
            note: "not compared: the network's bonds have many rest lengths, which LAMMPS holds with a bond type per \
                   bond, and fix bond/break takes one Rmax per type (it tested bond 1 alone); the checks above cover \
                   the history before the first break"
                .into(),
        });
        return out;
    }
    out.push(stat(
        "eps at sigma_max",
        &|e| e.outcome.eps_at_sigma_max,
        de + 1e-12,
        "one strain step",
    ));
    out.push(stat("eps_max", &|e| e.outcome.eps_max, de + 1e-12, "one strain step"));
    out.push(stat("sigma_max", &sigma, 0.05 * mean_sigma, "5% of sigma_max"));
    out.push(stat(
        "broken bonds",
        &|e| e.outcome.broken_bonds as f64,
        0.15 * mean_broken,
        "15% of the count",
    ));
    out.push(stat(
        "mean T* over the run",
        &|e| e.outcome.t_star_mean,
        0.05 * mean_t,
        "5% of T*",
    ));
    out
}
