//! The CI regression against real LAMMPS: the elastic constants of both
//! engines against their analytic values, and `validate` on the small scenes.
//!
//! The tests that need `lmp` are marked ignored, so that `cargo test` says
//! so in its summary where LAMMPS is missing; `.ci/run` runs them with
//! `--include-ignored`, and there a missing LAMMPS fails them.

use std::process::Command;
use validate::lammps_run::Lammps;

fn lammps() -> Lammps {
    Lammps::find().unwrap_or_else(|e| panic!("this test needs LAMMPS: {e}"))
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn elastic_constants_of_both_engines_match_the_analytic_values() {
    let lmp = lammps();
    let tmp = tempfile::tempdir().unwrap();
    let checks = validate::elastic::checks(&lmp, tmp.path()).unwrap();
    assert_eq!(checks.len(), 4);
    for c in &checks {
        assert!(c.passed, "{c:?}");
    }
}

fn validate(args: &[&str]) -> (bool, String) {
    let tmp = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_validate"))
        .args(args)
        .arg("--out")
        .arg(tmp.path().join("r"))
        .output()
        .unwrap();
    let report = std::fs::read_to_string(tmp.path().join("r/report.md")).unwrap_or_default();
    let text = format!(
        "{}\n{}\n{report}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        tmp.path().join("r/report.json").is_file() && tmp.path().join("r/stress_strain.png").is_file(),
        "{text}"
    );
    (o.status.success(), text)
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn validate_passes_on_the_deterministic_small_scene_serial_and_mpi() {
    lammps();
    let (ok, text) = validate(&["small", "--mpi", "2"]);
    assert!(ok, "{text}");
    assert!(
        text.contains("positions, first strain steps") && text.contains("mpirun -np 2"),
        "{text}"
    );
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn validate_passes_over_seeds_on_the_porous_scene() {
    lammps();
    let (ok, text) = validate(&["small-porous", "--seeds", "2", "--set", "strain.max_strain=0.05"]);
    assert!(ok, "{text}");
}

#[test]
fn validate_reports_a_missing_lammps_in_one_sentence() {
    let o = Command::new(env!("CARGO_BIN_EXE_validate"))
        .args(["small"])
        .env("LAMMPS_BIN", "/nonexistent/lmp")
        .output()
        .unwrap();
    // An input that cannot be used: status 1, as for fracnet (`fracnet --help`).
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("LAMMPS_BIN") && err.trim().lines().count() == 1, "{err}");
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn validate_passes_with_the_window_sampled_every_tenth_step() {
    lammps();
    // `fix ave/time 10 ...` against fracnet's `strain.sample_every = 10`: the
    // window averages agree to 1e-8 only if both take the same steps (a
    // shifted phase moves them by ~1e-4 on this scene).
    let (ok, text) = validate(&[
        "small",
        "--set",
        "strain.sample_every=10",
        "--set",
        "strain.max_strain=0.01",
    ]);
    assert!(ok, "{text}");
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn validate_passes_with_the_clamp_ramp() {
    lammps();
    // `fix move linear` on the clamps against the native clamp velocity.
    let (ok, text) = validate(&["small", "--set", "strain.ramp=true", "--set", "strain.max_strain=0.02"]);
    assert!(ok, "{text}");
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn validate_passes_with_the_rows_next_to_the_clamps_damped() {
    lammps();
    // The paper scenes' protocol (docs/protocol.md): damped rows are atoms of
    // type 2 in the data file, under the deck's `fix viscous`.
    let (ok, text) = validate(&[
        "small",
        "--set",
        "lattice.damped_rows=1",
        "--set",
        "strain.max_strain=0.03",
    ]);
    assert!(ok, "{text}");
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn validate_passes_on_a_random_network_before_its_first_break() {
    lammps();
    // A Delaunay network of many rest lengths (3 to 9 neighbours an atom):
    // LAMMPS holds it with a bond type per bond, and the positions, T* and
    // stresses of the strain steps before the first break must agree to the
    // same bounds as on the lattice.
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("random.data");
    let net = fracnet::random_network::RandomStrip {
        nx: 40,
        ny: 20,
        notch: 6,
        seed: 2,
    }
    .build()
    .unwrap();
    fracnet::lammps::data::write(&file, &net, &fracnet::integrate::State::at_rest(net.atoms()), "random").unwrap();
    let (ok, text) = validate(&[
        "small",
        "--set",
        &format!("lattice.file=\"{}\"", file.display()),
        "--set",
        "strain.max_strain=0.02",
    ]);
    assert!(ok, "{text}");
    assert!(text.contains("positions, first strain steps"), "{text}");
    assert!(
        text.contains("quantities after the first break: not compared"),
        "{text}"
    );
}
