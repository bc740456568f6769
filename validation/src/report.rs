//! The validation report: Markdown for people, JSON for programs, and a PNG
//! overlay of the stress-strain curves.

use crate::cross_check::{Check, SeedRun};
use anyhow::Result;
use fracnet::config::Config;
use fracnet::plot::{self, Figure, Mark, Series};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// `report.json`.
#[derive(Serialize)]
pub struct Report<'a> {
    /// fracnet version.
    pub version: &'a str,
    /// The scene's configuration.
    pub config: &'a Config,
    /// Every check.
    pub checks: &'a [Check],
    /// Whether all passed.
    pub passed: bool,
    /// Per-seed runs.
    pub seeds: &'a [SeedRun],
}

/// Writes `report.md`, `report.json` and `stress_strain.png` into `dir`.
pub fn write(dir: &Path, cfg: &Config, checks: &[Check], runs: &[SeedRun], lammps_bin: &Path) -> Result<()> {
    let passed = checks.iter().all(|c| c.passed);
    let json = Report {
        version: fracnet::VERSION,
        config: cfg,
        checks,
        passed,
        seeds: runs,
    };
    std::fs::write(dir.join("report.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    let mut md = String::new();
    let _ = writeln!(md, "# fracnet vs LAMMPS: scene `{}`\n", cfg.name);
    let _ = writeln!(
        md,
        "fracnet {} against `{}`; {} seed(s) from {}; breaking rule `{:?}`, strain mode `{:?}`, N = {}, de = {}, dt = {}.\n",
        fracnet::VERSION,
        lammps_bin.display(),
        runs.len(),
        cfg.seed,
        cfg.dynamics.breaking,
        cfg.strain.mode,
        cfg.strain.steps_between,
        cfg.strain.increment,
        cfg.dynamics.dt
    );
    let _ = writeln!(
        md,
        "**{}**: {} of {} checks passed.\n",
        if passed { "PASS" } else { "FAIL" },
        checks.iter().filter(|c| c.passed).count(),
        checks.len()
    );
    let _ = writeln!(
        md,
        "| check | figure | tolerance | result | how |\n|---|---|---|---|---|"
    );
    for c in checks {
        let _ = writeln!(
            md,
            "| {} | {:.3e} | {:.3e} | {} | {} |",
            c.name,
            c.figure,
            c.tolerance,
            if c.undecided {
                "undecided"
            } else if c.passed {
                "pass"
            } else {
                "FAIL"
            },
            c.note
        );
    }
    let _ = writeln!(md, "\nOver their common history (the strain steps over which both engines have broken the same number of bonds) the engines integrate the same equations with the same operations up to their order, and agree to rounding (~1e-12). Once a near tie of the breaking rule goes the other way, the crack paths can part and the dynamics amplifies the difference: failure quantities are then compared as means over seeds.\n");
    let _ = writeln!(md, "## Per seed\n\n| seed | engine | stiffness | eps at sigma_max | sigma_max | eps_max | broken | T* mean | strain steps before 1st break | ms / MD step |\n|---|---|---|---|---|---|---|---|---|---|");
    for r in runs {
        for e in std::iter::once(&r.native)
            .chain(std::iter::once(&r.lammps))
            .chain(r.mpi.iter())
        {
            let o = &e.outcome;
            let _ = writeln!(
                md,
                "| {} | {} | {:.4} | {:.5} | {:.5} | {:.5} | {} | {:.2} | {} | {:.4} |",
                r.seed,
                e.engine,
                o.stiffness,
                o.eps_at_sigma_max,
                o.sigma_max.unwrap_or(f64::NAN),
                o.eps_max,
                o.broken_bonds,
                o.t_star_mean,
                e.rows_before_break,
                e.ms_per_step
            );
        }
    }
    let _ = writeln!(md, "\n## Position differences, strain step by strain step\n\nLargest |x_fracnet - x_LAMMPS| at the end of each strain step of the common history (first {} kept); the checks hold the first {} to 1e-9, the rest shows how the dynamics amplifies rounding.\n", crate::cross_check::MAX_FRAMES, crate::cross_check::CHECKED_STEPS);
    for r in runs {
        let devs: Vec<String> = r.trajectory_devs.iter().map(|d| format!("{d:.1e}")).collect();
        let _ = writeln!(md, "- seed {}: {}", r.seed, devs.join(", "));
        if let Some(m) = &r.mpi_trajectory_devs {
            let devs: Vec<String> = m.iter().map(|d| format!("{d:.1e}")).collect();
            let _ = writeln!(md, "- seed {} serial vs MPI LAMMPS: {}", r.seed, devs.join(", "));
        }
    }
    let _ = writeln!(md, "\n## Speed (same lattice, same machine, one after the other)\n");
    for r in runs {
        let _ = writeln!(
            md,
            "- seed {}: fracnet {:.4} ms/step, LAMMPS {:.4} ms/step: fracnet is {:.1}x faster{}",
            r.seed,
            r.native.ms_per_step,
            r.lammps.ms_per_step,
            r.lammps.ms_per_step / r.native.ms_per_step,
            r.mpi
                .as_ref()
                .map(|m| format!("; {} {:.4} ms/step", m.engine, m.ms_per_step))
                .unwrap_or_default()
        );
    }
    std::fs::write(dir.join("report.md"), md)?;
    if let Some(r) = runs.first() {
        let series = std::iter::once(&r.native)
            .chain(std::iter::once(&r.lammps))
            .chain(r.mpi.iter())
            .map(|e| Series {
                label: e.engine.clone(),
                points: e.rows.iter().map(|x| (x.strain, x.stress_sum)).collect(),
                mark: if e.engine == "fracnet" {
                    Mark::Line
                } else {
                    Mark::Points
                },
            })
            .collect();
        let fig = Figure {
            title: format!("{} (seed {}): stress-strain, both engines", cfg.name, r.seed),
            x_label: "strain".into(),
            y_label: "stress (top + bottom reactions / L)".into(),
            log_axes: false,
            series,
        };
        plot::write_png(&fig, &dir.join("stress_strain.png"), 900, 600)?;
    }
    Ok(())
}
