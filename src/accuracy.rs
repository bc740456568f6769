//! Speed against error (`fracnet accuracy`): what each shortcut costs in
//! accuracy, measured on one mid-size lattice against a dt = 0.0025 f64
//! reference.
//!
//! * **Strain tests** (64 x 32, c = 0.1, notch 8, de = 0.002, 20 time units
//!   between strain steps, to failure) for every dt of the sweep, both
//!   kernels, both precisions, and the quasi-static solver: the largest
//!   deviation of the stress-strain curve from the reference (over the common
//!   strain steps, relative to the reference sigma_max), the differences of
//!   eps_max and of the mean T*, and the wall time per unit of simulated time.
//! * **Energy drift** without damping or loading (the lattice jiggled at
//!   random and left alone for 200 time units): the largest relative change
//!   of the total energy, for each dt.
//! * **Stability limit**: leap-frog is stable for dt < 2 / omega_max; the
//!   highest lattice frequency omega_max is found by power iteration on the
//!   stiffness matrix of the perfect lattice.
//! * **T* against N** on the 128 x 64 lattice, to compare with the paper's
//!   E ~ 1/N (N = 1e5: T* = 80, N = 1e6: T* = 8 on its 1024 x 201 lattice).

use crate::config::{Config, KernelChoice, Solver};
use crate::error::Result;
use crate::integrate::{self, Precision, State};
use crate::lattice::{role, Triangular};
use crate::plot::{Figure, Mark, Series};
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One strain test of the sweep.
#[derive(Clone, Debug, Serialize)]
pub struct Case {
    /// Kernel name.
    pub kernel: String,
    /// Precision name.
    pub precision: String,
    /// Solver.
    pub solver: String,
    /// Time step (0 for the quasi-static solver).
    pub dt: f64,
    /// Wall-clock milliseconds per unit of simulated time (quasi-static: per strain step).
    pub ms_per_time_unit: f64,
    /// Largest |stress_sum - reference| over the strain steps before the
    /// reference's first break, / reference sigma_max: the discretisation error.
    pub stress_error_before_break: f64,
    /// Largest |stress_sum - reference| over all common strain steps, / reference
    /// sigma_max: after the first break it also holds the chaotic divergence.
    pub stress_curve_error: f64,
    /// |eps_max - reference|.
    pub eps_max_error: f64,
    /// |mean T* - reference| / reference.
    pub t_star_error: f64,
    /// Whether the run stayed finite.
    pub stable: bool,
}

/// Energy drift of an undamped, unloaded lattice.
#[derive(Clone, Debug, Serialize)]
pub struct Drift {
    /// Time step.
    pub dt: f64,
    /// Largest |E(t) - E(0)| / E(0) over 200 time units (f64 state).
    pub relative_drift: f64,
    /// The same with the f32 state.
    pub relative_drift_f32: f64,
}

/// T* against N.
#[derive(Clone, Debug, Serialize)]
pub struct TStar {
    /// MD steps between strain steps.
    pub n: u64,
    /// Mean window-averaged T* over the strain steps.
    pub t_star: f64,
    /// T* N (constant if E ~ 1/N).
    pub t_star_times_n: f64,
}

/// The whole report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Highest lattice frequency.
    pub omega_max: f64,
    /// 2 / omega_max.
    pub dt_stability_limit: f64,
    /// The strain tests.
    pub cases: Vec<Case>,
    /// Energy drift per dt.
    pub drift: Vec<Drift>,
    /// T* against N.
    pub t_star_vs_n: Vec<TStar>,
}

/// omega_max of the perfect (unit spring, unit mass) 40 x 24 lattice with
/// clamped rows (see [`crate::quasistatic::omega_max`]).
pub fn omega_max() -> f64 {
    let net = Triangular {
        nx: 40,
        ny: 24,
        periodic_x: false,
    }
    .build(1);
    crate::quasistatic::omega_max(&net, &crate::bond::Harmonic { alpha: 1.0 })
}

fn base() -> Config {
    let mut c = Config::scene("small-porous").expect("built in");
    c.name = "accuracy".into();
    c.lattice.porosity = 0.1;
    c.dynamics.breaking = crate::breaking::BreakRule::All;
    c.dynamics.threads = 1;
    c.strain.increment = 0.002;
    c.strain.max_strain = 0.1;
    c
}

/// The rows of a strain test, its seconds, and whether it stayed stable: a
/// dt past the stability limit is refused by [`Simulation::new`], a blow-up
/// ends it with [`fracnet_core::Error::BlowUp`], and a kinetic energy above
/// 1e6 (thousands of times what the loading puts in) counts as one too.
fn run(cfg: &Config) -> (Vec<crate::measure::Row>, f64, bool) {
    let Ok(mut sim) = crate::build::simulation(cfg) else {
        return (Vec::new(), 0.0, false);
    };
    let t = Instant::now();
    while !sim.finished() {
        match sim.strain_step() {
            Ok(r) if r.kinetic_energy <= 1e6 => {}
            _ => return (sim.rows().to_vec(), t.elapsed().as_secs_f64(), false),
        }
    }
    (sim.rows().to_vec(), t.elapsed().as_secs_f64(), true)
}

fn drift(dt: f64, precision: Precision) -> f64 {
    let mut net = Triangular {
        nx: 64,
        ny: 32,
        periodic_x: false,
    }
    .build(1);
    crate::lattice::porosity::apply(&mut net, 0.1, 3);
    let mut s = State::at_rest(net.atoms());
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
    for a in 0..net.atoms() {
        if net.flags[a] & role::FROZEN == 0 {
            s.ux[a] = 0.05 * (rng.random::<f64>() - 0.5);
            s.uy[a] = 0.05 * (rng.random::<f64>() - 0.5);
        }
    }
    let mut cfg = base();
    cfg.dynamics.dt = dt;
    let mut d = crate::build::dynamics(&cfg, &net);
    d.gamma = 0.0;
    d.break_length = 1e9;
    // The path of a default run (a bad FRACNET_SIMD fails the run's own check first).
    let simd = crate::build::simd(cfg.dynamics.simd).unwrap_or(integrate::SimdPath::PORTABLE);
    let mut k = integrate::best_kernel(&net, 1, precision, 1, simd);
    let spring = d.spring;
    let energy = |s: &State, net: &crate::lattice::Network, k: &mut Box<dyn integrate::Kernel>| {
        let mut probe = s.clone();
        let mut n2 = net.clone();
        let ke = k
            .step(&mut n2, &mut probe, &d, d.dt, true)
            .sample
            .map_or(0.0, |m| m.kinetic_energy);
        ke + integrate::potential_energy(net, s, &spring)
    };
    let e0 = energy(&s, &net, &mut k);
    k.step(&mut net, &mut s, &d, 0.5 * dt, false);
    let steps = (200.0 / dt).round() as usize;
    let mut worst: f64 = 0.0;
    for i in 1..steps {
        k.step(&mut net, &mut s, &d, dt, false);
        if i % (steps / 50).max(1) == 0 {
            let e = energy(&s, &net, &mut k);
            if !e.is_finite() {
                return f64::INFINITY;
            }
            worst = worst.max((e - e0).abs() / e0);
        }
    }
    worst
}

/// Runs the whole report (a few minutes on 2 cores).
pub fn report() -> Result<Report> {
    let omega = omega_max();
    let limit = 2.0 / omega;
    // The reference: dt = 0.0025, f64, lattice kernel; 20 time units per strain step.
    let interval = 20.0;
    let with = |dt: f64, kernel: KernelChoice, precision: Precision, solver: Solver| {
        let mut c = base();
        c.dynamics.dt = dt;
        c.dynamics.kernel = kernel;
        c.dynamics.precision = precision;
        c.dynamics.solver = solver;
        c.strain.steps_between = (interval / dt).round() as u64;
        c
    };
    let (ref_rows, _, _) = run(&with(0.0025, KernelChoice::Lattice, Precision::F64, Solver::Md));
    let ref_sigma = ref_rows.iter().map(|r| r.stress_sum).fold(f64::NEG_INFINITY, f64::max);
    let ref_eps = ref_rows.last().map_or(f64::NAN, |r| r.strain);
    let ref_t = ref_rows.iter().map(|r| r.t_star_mean).sum::<f64>() / ref_rows.len() as f64;
    let mut cases = Vec::new();
    let mut dts = vec![0.0025, 0.005, 0.01, 0.02, 0.04, 0.08, 0.16];
    dts.push(0.98 * limit);
    dts.push(1.02 * limit);
    dts.sort_by(f64::total_cmp);
    let mut plans: Vec<(f64, KernelChoice, Precision, Solver)> = Vec::new();
    for &dt in &dts {
        plans.push((dt, KernelChoice::Lattice, Precision::F64, Solver::Md));
        plans.push((dt, KernelChoice::Lattice, Precision::Mixed, Solver::Md));
        plans.push((dt, KernelChoice::Lattice, Precision::F32, Solver::Md));
        if dt == 0.01 || dt == 0.04 {
            plans.push((dt, KernelChoice::Reference, Precision::F64, Solver::Md));
        }
    }
    plans.push((0.01, KernelChoice::Lattice, Precision::F64, Solver::QuasiStatic));
    for (dt, kernel, precision, solver) in plans {
        let cfg = with(dt, kernel, precision, solver);
        let (rows, wall, stable) = run(&cfg);
        let common = rows.len().min(ref_rows.len());
        let curve = rows
            .iter()
            .zip(&ref_rows)
            .take(common)
            .map(|(a, b)| (a.stress_sum - b.stress_sum).abs())
            .fold(0.0, f64::max)
            / ref_sigma;
        let intact = ref_rows.iter().take_while(|r| r.broken_total == 0).count().min(common);
        let before = rows
            .iter()
            .zip(&ref_rows)
            .take(intact)
            .map(|(a, b)| (a.stress_sum - b.stress_sum).abs())
            .fold(0.0, f64::max)
            / ref_sigma;
        let t = rows.iter().map(|r| r.t_star_mean).sum::<f64>() / rows.len().max(1) as f64;
        let simulated = rows.len() as f64 * interval;
        cases.push(Case {
            kernel: match kernel {
                KernelChoice::Reference => "reference".into(),
                _ => "lattice".into(),
            },
            precision: precision.name().to_string(),
            solver: match solver {
                Solver::Md => "md".into(),
                Solver::QuasiStatic => "quasi-static".into(),
            },
            dt: if solver == Solver::QuasiStatic { 0.0 } else { dt },
            ms_per_time_unit: wall * 1e3 / simulated,
            stress_error_before_break: if stable { before } else { f64::INFINITY },
            stress_curve_error: if stable { curve } else { f64::INFINITY },
            eps_max_error: if stable {
                (rows.last().map_or(f64::NAN, |r| r.strain) - ref_eps).abs()
            } else {
                f64::INFINITY
            },
            t_star_error: if stable {
                (t - ref_t).abs() / ref_t
            } else {
                f64::INFINITY
            },
            stable,
        });
    }
    let drift = dts
        .iter()
        .map(|&dt| Drift {
            dt,
            relative_drift: drift(dt, Precision::F64),
            relative_drift_f32: drift(dt, Precision::F32),
        })
        .collect();
    let mut t_star_vs_n = Vec::new();
    for n in [4000u64, 16000, 64000, 256000] {
        let mut c = Config::scene("quick").expect("built in");
        c.strain.increment = 0.000725;
        c.strain.steps_between = n;
        c.strain.max_strain = 10.0 * 0.000725;
        // T* averaged over the last tenth of each interval, as this table was
        // first measured (the default window is half the interval now).
        c.strain.ke_window = 0.1;
        c.dynamics.threads = 1;
        let (rows, _, _) = run(&c);
        let t = rows.iter().skip(2).map(|r| r.t_star_mean).sum::<f64>() / (rows.len() - 2) as f64;
        t_star_vs_n.push(TStar {
            n,
            t_star: t,
            t_star_times_n: t * n as f64,
        });
    }
    Ok(Report {
        omega_max: omega,
        dt_stability_limit: limit,
        cases,
        drift,
        t_star_vs_n,
    })
}

/// Writes `accuracy.md`, `accuracy.json` and `cost_vs_error.png` into `dir`.
pub fn write(dir: &Path, r: &Report) -> Result<String> {
    std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    let mut md = String::new();
    let _ = writeln!(md, "# Speed against error\n");
    let _ = writeln!(md, "Highest lattice frequency omega_max = {:.4} (power iteration): leap-frog is stable for dt < 2/omega_max = {:.4}.\n", r.omega_max, r.dt_stability_limit);
    let _ = writeln!(md, "Strain tests: 64 x 32, c = 0.1, notch 8, de = 0.002, 20 time units per strain step, rule `all`, one thread; errors against dt = 0.0025, f64, lattice kernel.\n");
    let _ = writeln!(md, "| kernel | precision | solver | dt | ms per time unit | stress error before the first break | stress error, whole curve | eps_max error | T* error | stable |\n|---|---|---|---|---|---|---|---|---|---|");
    for c in &r.cases {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.4} | {:.3} | {:.2e} | {:.2e} | {:.4} | {:.3} | {} |",
            c.kernel,
            c.precision,
            c.solver,
            c.dt,
            c.ms_per_time_unit,
            c.stress_error_before_break,
            c.stress_curve_error,
            c.eps_max_error,
            c.t_star_error,
            c.stable
        );
    }
    let _ = writeln!(md, "\nErrors are relative to the reference sigma_max. Before the first break the error is the integrator's (it scales as dt^2); after it, rounding-level differences are amplified by the chaotic crack dynamics, so the whole-curve error and the failure strain saturate at the spread between two realisations (compare the seed-to-seed spread in validate reports).");
    let _ = writeln!(md, "\nQuasi-static: ms per strain step in the ms column; its T* is 0 by construction.\n\n## Energy drift (no damping, no loading, 200 time units)\n\n| dt | max relative energy error, f64 | f32 |\n|---|---|---|");
    for d in &r.drift {
        let _ = writeln!(
            md,
            "| {:.4} | {:.2e} | {:.2e} |",
            d.dt, d.relative_drift, d.relative_drift_f32
        );
    }
    let _ = writeln!(
        md,
        "\n## T* against N (128 x 64, c = 0.1, notch 16, de = 0.000725)\n\n| N | T* | T* N |\n|---|---|---|"
    );
    for t in &r.t_star_vs_n {
        let _ = writeln!(md, "| {} | {:.2} | {:.0} |", t.n, t.t_star, t.t_star_times_n);
    }
    std::fs::write(dir.join("accuracy.md"), &md).map_err(|e| crate::Error::io(dir, e))?;
    std::fs::write(
        dir.join("accuracy.json"),
        serde_json::to_string_pretty(r).expect("serialises") + "\n",
    )
    .map_err(|e| crate::Error::io(dir, e))?;
    let mut series = Vec::new();
    for (kernel, precision) in [
        ("lattice", "f64"),
        ("lattice", "mixed"),
        ("lattice", "f32"),
        ("reference", "f64"),
    ] {
        let pts: Vec<(f64, f64)> = r
            .cases
            .iter()
            .filter(|c| {
                c.kernel == kernel
                    && c.precision == precision
                    && c.solver == "md"
                    && c.stable
                    && c.stress_curve_error > 0.0
            })
            .map(|c| (c.ms_per_time_unit, c.stress_error_before_break))
            .collect();
        series.push(Series {
            label: format!("{kernel} {precision}"),
            points: pts,
            mark: Mark::Points,
        });
    }
    crate::plot::write_png(
        &Figure {
            title: "cost against error (stress before the first break vs dt = 0.0025)".into(),
            x_label: "ms per time unit".into(),
            y_label: "max stress error / sigma_max".into(),
            log_axes: true,
            series,
        },
        &dir.join("cost_vs_error.png"),
        800,
        560,
    )?;
    Ok(md)
}
