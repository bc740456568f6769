//! The `fracnet` executable, run for real in temporary directories.

use approx::assert_abs_diff_eq;
use std::path::Path;
use std::process::{Command, Output};

fn fracnet(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_fracnet"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the fracnet binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn run_quick_writes_the_run_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let o = fracnet(tmp.path(), &["run", "quick", "--out", "r", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = tmp.path().join("r");
    for f in ["config.toml", "steps.csv", "summary.json", "final.state", "breaks.csv"] {
        assert!(dir.join(f).is_file(), "missing {f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "eps_at_sigma_max",
        "sigma_max",
        "eps_max",
        "stiffness",
        "stiffness_intercept",
        "t_star_mean",
        "t_star_std",
        "broken_bonds",
        "atoms",
        "bonds",
        "md_steps",
        "wall_seconds",
        "seed",
        "version",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["failed"], true, "the quick scene must fail: {summary}");
    let steps = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    let header = steps.lines().next().unwrap();
    assert!(header.starts_with(
        "strain_step,md_step,strain,stress_top,stress_bottom,stress_sum,stress_top_mean,stress_bottom_mean,stress_sum_mean,kinetic_energy,t_star"
    ));
    let reason = summary["stop_reason"].as_str().unwrap();
    assert!(reason == "connectivity" || reason == "stress_fallen", "{reason}");
    assert_eq!(
        steps.lines().count() - 1,
        summary["strain_steps"].as_u64().unwrap() as usize
    );
    // The resolved configuration reruns as a file.
    let cfg = fracnet::config::Config::from_file(&dir.join("config.toml")).unwrap();
    assert_eq!(cfg, fracnet::config::Config::scene("quick").unwrap());
    // The final state reads back with the run's bond states.
    let snap = fracnet::output::state::read(&dir.join("final.state")).unwrap();
    let broken = snap.net.count(fracnet::lattice::BondState::Broken);
    assert_eq!(broken as u64, summary["broken_bonds"].as_u64().unwrap());

    // A second run into the same directory is refused and leaves it intact.
    let before = std::fs::read(dir.join("summary.json")).unwrap();
    let o = fracnet(
        tmp.path(),
        &[
            "run",
            "quick",
            "--out",
            "r",
            "--quiet",
            "--set",
            "strain.max_strain=0.001",
        ],
    );
    assert!(!o.status.success());
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(dir.join("summary.json")).unwrap(), before);
    // With --force it is replaced.
    let o = fracnet(
        tmp.path(),
        &[
            "run",
            "quick",
            "--out",
            "r",
            "--quiet",
            "--force",
            "--set",
            "strain.max_strain=0.001",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(std::fs::read(dir.join("summary.json")).unwrap(), before);
}

#[test]
fn bad_input_gets_one_clear_line_and_a_non_zero_exit() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("unknown.toml"),
        "version = 1\n[lattice]\nnx = 64\nporsity = 0.2\n",
    )
    .unwrap();
    std::fs::write(tmp.path().join("nan.toml"), "version = 1\n[dynamics]\ndt = nan\n").unwrap();
    std::fs::write(tmp.path().join("no-version.toml"), "[lattice]\nnx = 64\n").unwrap();
    std::fs::write(tmp.path().join("not-utf8.toml"), [0xff, 0xfe, 0x00]).unwrap();
    let cases: [(&[&str], &str); 27] = [
        // Type errors in words, not Rust's type names.
        (&["run", "--set", "lattice.nx=abc"], "expected a whole number >= 0"),
        (&["run", "--set", "lattice.porosity=yes"], "expected a number"),
        // A run directory that is not there, or not finished: one sentence for
        // every command that reads it.
        (&["analyze", "nowhere"], "nowhere does not exist (a run directory"),
        (&["render", "nowhere"], "nowhere does not exist (a run directory"),
        // Nothing to report is a failure, not an empty report.
        (
            &["reproduce", "--scale", "tiny", "--report-only", "--out", "empty"],
            "there is nothing to report in empty",
        ),
        (&["run", "--set", "dynamics.simd=avx9"], "avx9"),
        (&["run", "--set", "lattice.porosity=1.0"], "lattice.porosity"),
        (&["run", "--set", "lattice.porosity=-0.1"], "lattice.porosity"),
        (&["run", "--set", "dynamics.dt=0"], "dynamics.dt"),
        (&["run", "--set", "dynamics.dt=-0.01"], "dynamics.dt"),
        (&["run", "--set", "dynamics.dt=nan"], "dynamics.dt"),
        (&["run", "--config", "nan.toml"], "dynamics.dt"),
        (&["run", "--config", "no-version.toml"], "version"),
        (&["run", "--config", "unknown.toml"], "porsity"),
        (&["run", "--config", "missing.toml"], "missing.toml"),
        (&["run", "--set", "dynamics.time_tile=1000"], "dynamics.time_tile"),
        (&["run", "--set", "dynamics.precision=f16"], "f16"),
        (&["run", "--set", "dynamics.simd=sse9"], "sse9"),
        // Past the stability limit 2/sqrt(6) = 0.8165: refused, not run to a "fracture".
        (
            &["run", "--set", "dynamics.dt=5"],
            "stability limit 2/omega_max = 0.8165",
        ),
        (&["run", "--set", "dynamics.dt=0.9"], "stability limit"),
        (&["run", "--set", "dynamics.gamma=250"], "gamma dt = 2.5"),
        (&["run", "--set", "lattice.damped_rows=40"], "lattice.damped_rows"),
        (&["run", "--config", "not-utf8.toml"], "not-utf8.toml"),
        // A jump of 0.2 x 63 / 2 at the clamps, past d* - d = 0.1.
        (&["run", "--set", "strain.increment=0.2"], "break outright"),
        (&["run", "--set", "lattice.porosity=0.8"], "no path of intact bonds"),
        // 8000 steps between strain increases (the quick scene) in samples of 3.
        (
            &["run", "--set", "strain.sample_every=3"],
            "divide strain.steps_between",
        ),
        (&["run", "--set", "strain.sample_every=0"], "strain.sample_every"),
    ];
    for (args, needle) in cases {
        let o = fracnet(tmp.path(), args);
        let err = stderr(&o);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: not one line: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        // Each cause once: no "X: X" chains.
        let halves: Vec<&str> = err.trim().splitn(3, ": ").collect();
        assert!(
            halves.len() < 3 || halves[1] != halves[2],
            "{args:?}: repeated cause: {err}"
        );
    }
    let o = fracnet(tmp.path(), &["run", "no-such-scene"]);
    assert!(!o.status.success() && stderr(&o).contains("fracnet scenes"));
    // Nothing was written by the failed runs.
    assert!(!tmp.path().join("runs").exists());
    // Input that cannot be used: status 1 (`fracnet --help`); a command line
    // that does not parse: 2.
    assert_eq!(
        fracnet(tmp.path(), &["run", "--set", "lattice.nx=abc"]).status.code(),
        Some(1)
    );
    assert_eq!(fracnet(tmp.path(), &["run", "--no-such-option"]).status.code(), Some(2));
    let help = String::from_utf8_lossy(&fracnet(tmp.path(), &["--help"]).stdout).into_owned();
    assert!(help.contains("Exit status: 0 done; 1 "), "{help}");
}

#[test]
fn a_floppy_network_has_a_modulus_of_zero_said_as_such() {
    let tmp = tempfile::tempdir().unwrap();
    // c = 0.5: past rigidity percolation, the clamps still joined.
    let o = fracnet(tmp.path(), &["modulus", "quick", "--set", "lattice.porosity=0.5"]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.contains("static modulus: 0 (") && out.contains("floppy"), "{out}");
    assert!(!out.contains("-0.0000"), "{out}");
    // A rigid one prints its number.
    let o = fracnet(tmp.path(), &["modulus", "quick"]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(out.contains("static modulus (stress_sum / strain): "), "{out}");
}

#[test]
fn an_interrupted_run_is_named_as_such_where_its_final_state_is_asked_for() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("r");
    std::fs::create_dir(&run).unwrap();
    std::fs::write(run.join("checkpoint.state"), "").unwrap();
    for cmd in ["analyze", "render"] {
        let o = fracnet(tmp.path(), &[cmd, "r"]);
        let err = stderr(&o);
        assert!(!o.status.success(), "{cmd}: {err}");
        assert!(
            err.contains("its run was interrupted") && err.contains("fracnet run --resume r"),
            "{cmd}: {err}"
        );
    }
}

#[test]
fn scenes_lists_every_built_in_scene() {
    let tmp = tempfile::tempdir().unwrap();
    let o = fracnet(tmp.path(), &["scenes"]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    for name in ["quick", "paper", "paper-cold", "paper-intact", "paper-intact-cold"] {
        assert!(out.lines().any(|l| l.starts_with(name)), "{name} missing from:\n{out}");
    }
    // The descriptions start in one column, however long the name.
    let columns: std::collections::BTreeSet<usize> = out
        .lines()
        .map(|l| l.find(' ').unwrap() + l[l.find(' ').unwrap()..].len() - l[l.find(' ').unwrap()..].trim_start().len())
        .collect();
    assert_eq!(columns.len(), 1, "descriptions in several columns:\n{out}");
}

#[test]
fn analyze_reads_profiles_contours_and_run_directories() {
    let tmp = tempfile::tempdir().unwrap();
    let z = fracnet::analysis::synthetic::fbm(1024, 0.7, 3);
    let text: String = std::iter::once("x,z\n".to_string())
        .chain(z.iter().enumerate().map(|(i, v)| format!("{i},{v}\n")))
        .collect();
    std::fs::write(tmp.path().join("p.csv"), text).unwrap();
    for method in ["awc", "minmax"] {
        let o = fracnet(
            tmp.path(),
            &[
                "analyze",
                "--profile",
                "p.csv",
                "--method",
                method,
                "--json",
                "--plot",
                "fit.png",
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let zeta = v["zeta"].as_f64().unwrap();
        // One realisation: AWC within 0.15, min-max (reads high) within 0.25.
        assert!((zeta - 0.7).abs() < 0.25, "{method}: {zeta}");
        assert!(tmp.path().join("fit.png").is_file());
    }
    let koch: String = fracnet::analysis::synthetic::koch(6)
        .iter()
        .map(|p| format!("{},{}\n", p[0], p[1]))
        .collect();
    std::fs::write(tmp.path().join("c.csv"), koch).unwrap();
    let o = fracnet(
        tmp.path(),
        &["analyze", "--contour", "c.csv", "--method", "mass", "--json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_abs_diff_eq!(v["dimension"].as_f64().unwrap(), 1.2619, epsilon = 0.03);
    // Bad input: one line, non-zero exit.
    std::fs::write(tmp.path().join("bad.csv"), "x,z\n0,1\n1,nan\n").unwrap();
    std::fs::write(tmp.path().join("empty.csv"), "").unwrap();
    for f in ["bad.csv", "empty.csv", "missing.csv"] {
        let o = fracnet(tmp.path(), &["analyze", "--profile", f, "--method", "awc"]);
        assert!(
            !o.status.success() && stderr(&o).trim().lines().count() == 1 && stderr(&o).contains(f),
            "{f}: {}",
            stderr(&o)
        );
    }
    // A run directory of a scene that fails, 128 columns: 120 after the
    // notch, of which AWC takes the centred 64; its levels 2..4 are too few
    // scales for an exponent, and the analysis says so.
    let o = fracnet(
        tmp.path(),
        &["run", "small", "--out", "short", "--quiet", "--set", "lattice.nx=128"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = fracnet(tmp.path(), &["analyze", "short"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("short/analysis/analysis.json")).unwrap())
            .unwrap();
    assert!(a["zeta_awc"].is_null(), "{a}");
    assert!(
        a["profile_note"]
            .as_str()
            .unwrap()
            .contains("too short for an exponent"),
        "{a}"
    );
    // 520 columns: 512 after the notch, AWC levels 2..6 and min-max windows
    // 16..128, enough scales: profiles, roughness, cavities.
    let o = fracnet(
        tmp.path(),
        &[
            "run",
            "small",
            "--out",
            "r",
            "--quiet",
            "--set",
            "output.snapshot_every=5",
            "--set",
            "lattice.nx=520",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = fracnet(tmp.path(), &["analyze", "r"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("r/analysis/analysis.json")).unwrap()).unwrap();
    assert!(a["zeta_awc"].as_f64().is_some(), "{}", a["profile_note"]);
    let profiles = std::fs::read_to_string(tmp.path().join("r/analysis/profiles.csv")).unwrap();
    assert_eq!(profiles.lines().count(), 1 + 520, "one row per column");
    assert!(
        a["stages"].as_array().unwrap().len() >= 2,
        "snapshots and the final state"
    );
    for f in [
        "awc.png",
        "minmax.png",
        "profiles.png",
        "cavities.csv",
        "contour_top.csv",
    ] {
        assert!(tmp.path().join("r/analysis").join(f).is_file(), "{f}");
    }
}

/// A small run that fails in a few seconds.
const TINY: [&str; 10] = [
    "--set",
    "lattice.nx=32",
    "--set",
    "lattice.ny=16",
    "--set",
    "lattice.notch=4",
    "--set",
    "strain.steps_between=500",
    "--set",
    "strain.max_strain=0.006",
];

#[cfg(target_os = "linux")]
#[test]
fn a_full_disk_is_a_clear_error_that_keeps_what_was_written() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("r");
    std::fs::create_dir(&dir).unwrap();
    // The summary's temporary file lands on /dev/full: every write to it
    // fails with "no space left on device", as on a full disk.
    std::os::unix::fs::symlink("/dev/full", dir.join(".summary.json.tmp")).unwrap();
    let mut args = vec!["run", "quick", "--out", "r", "--force", "--quiet"];
    args.extend(TINY);
    let o = fracnet(tmp.path(), &args);
    let err = stderr(&o);
    assert!(!o.status.success());
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(
        err.contains(".summary.json.tmp") && err.to_lowercase().contains("no space"),
        "{err}"
    );
    // What was written stays: every strain step's row, and the checkpoint
    // to go on from.
    let steps = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    assert_eq!(steps.lines().count(), 1 + 4, "{steps}");
    assert!(dir.join("checkpoint.state").is_file());
    assert!(!dir.join("summary.json").exists());
}

#[cfg(target_os = "linux")]
#[test]
fn an_unwritable_directory_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    // Not even root creates directories in /proc.
    let mut args = vec!["run", "quick", "--out", "/proc/fracnet-run", "--quiet"];
    args.extend(TINY);
    let o = fracnet(tmp.path(), &args);
    let err = stderr(&o);
    assert!(!o.status.success());
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(err.contains("/proc/fracnet-run"), "{err}");
}

/// `run --continue`: a finished run of the same configuration is left
/// alone; one of another configuration is refused in one sentence.
#[test]
fn run_continue_skips_a_finished_run_and_refuses_another_configuration() {
    let tmp = tempfile::tempdir().unwrap();
    let mut args = vec!["run", "quick", "--out", "r", "--quiet"];
    args.extend(TINY);
    assert!(fracnet(tmp.path(), &args).status.success());
    let summary = std::fs::read(tmp.path().join("r/summary.json")).unwrap();
    let mut again = vec!["run", "quick", "--out", "r", "--continue", "--quiet"];
    again.extend(TINY);
    let o = fracnet(tmp.path(), &again);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("finished"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(tmp.path().join("r/summary.json")).unwrap(),
        summary,
        "a finished run was rerun"
    );
    let mut other = again.clone();
    other.extend(["--set", "seed=2"]);
    let o = fracnet(tmp.path(), &other);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("another configuration"), "{}", stderr(&o));
}

/// The count of bonds on the line of `out` that starts with `what`.
fn cut_count(out: &str, what: &str) -> usize {
    let line = out
        .lines()
        .find(|l| l.contains(what))
        .unwrap_or_else(|| panic!("no {what} in {out}"));
    let after = &line[line.rfind(": ").unwrap() + 2..];
    after.split(' ').next().unwrap().parse().unwrap()
}

#[test]
fn cut_counts_the_bonds_a_run_must_break() {
    let tmp = tempfile::tempdir().unwrap();
    let run = fracnet(tmp.path(), &["run", "quick", "--out", "r", "--quiet"]);
    assert!(run.status.success(), "{}", stderr(&run));
    let scene = fracnet(tmp.path(), &["cut", "quick"]);
    assert!(scene.status.success(), "{}", stderr(&scene));
    let of_scene = cut_count(&String::from_utf8_lossy(&scene.stdout), "quick (seed 1)");
    let o = fracnet(tmp.path(), &["cut", "--state", "r", "--out", "cut.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let (loaded, now) = (cut_count(&out, "as loaded"), cut_count(&out, "intact now"));
    // The run was loaded with the scene's network.
    assert_eq!(loaded, of_scene);
    assert!(loaded > 0);
    // A broken bond takes at most one bond off each cut.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("r/summary.json")).unwrap()).unwrap();
    assert!(summary["broken_bonds"].as_u64().unwrap() as usize >= loaded - now);
    // No cut left exactly when the run's own connectivity check (union-find) found the clamps apart.
    let steps = std::fs::read_to_string(tmp.path().join("r/steps.csv")).unwrap();
    let header: Vec<&str> = steps.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|&h| h == "connected").unwrap();
    let connected = steps.lines().last().unwrap().split(',').nth(col).unwrap() == "true";
    assert_eq!(now > 0, connected, "{out}");
    let csv = std::fs::read_to_string(tmp.path().join("cut.csv")).unwrap();
    assert_eq!(csv.lines().count(), now + 1);
    let bad = fracnet(tmp.path(), &["cut", "--state", "nowhere"]);
    let err = stderr(&bad);
    assert!(
        !bad.status.success() && err.contains("nowhere") && err.trim().lines().count() == 1,
        "{err}"
    );
}

#[test]
fn network_random_writes_a_network_that_runs_and_that_no_deck_takes() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "network", "random", "--nx", "24", "--ny", "16", "--notch", "4", "--out", "net.data",
    ];
    let o = fracnet(tmp.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    // A second time without --force: refused, the file kept.
    let before = std::fs::read(tmp.path().join("net.data")).unwrap();
    let o = fracnet(tmp.path(), &args);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("pass --force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(tmp.path().join("net.data")).unwrap(), before);
    // Too small a strip: one sentence, exit 1.
    let o = fracnet(
        tmp.path(),
        &["network", "random", "--nx", "2", "--ny", "10", "--out", "small.data"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("at least 4 x 4"), "{}", stderr(&o));
    // It runs, on the network kernel.
    let o = fracnet(
        tmp.path(),
        &[
            "run",
            "--lattice",
            "net.data",
            "--out",
            "r",
            "--quiet",
            "--set",
            "strain.steps_between=300",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("r/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["kernel"], "network");
    // Its bonds have many rest lengths: `fracnet lammps` writes no deck of it.
    let o = fracnet(tmp.path(), &["lammps", "--lattice", "net.data", "--out", "deck"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("rest length other than 1"), "{}", stderr(&o));
    assert!(!tmp.path().join("deck/in.fracnet").exists());
}
