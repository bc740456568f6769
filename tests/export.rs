//! `fracnet export`: the trajectory holds the states it was made from, and
//! LAMMPS reads it back (`read_data` + `read_dump`) to the same positions.

use approx::assert_abs_diff_eq;
use std::path::{Path, PathBuf};
use std::process::Command;

fn fracnet(dir: &Path, args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_fracnet"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the fracnet binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// A small run that breaks bonds, with a snapshot every other strain step, exported.
fn exported(dir: &Path) -> PathBuf {
    fracnet(
        dir,
        &[
            "run",
            "quick",
            "--out",
            "r",
            "--quiet",
            // Clamp jumps, no damped rows: the loading this test is sized for.
            "--set",
            "strain.mode=boundary",
            "--set",
            "lattice.damped_rows=0",
            "--set",
            "lattice.nx=32",
            "--set",
            "lattice.ny=16",
            "--set",
            "lattice.notch=4",
            "--set",
            "strain.steps_between=500",
            "--set",
            "strain.increment=0.004",
            "--set",
            "strain.max_strain=0.04",
            "--set",
            "output.snapshot_every=2",
        ],
    );
    fracnet(dir, &["export", "r"]);
    dir.join("r")
}

/// (timestep, per-atom lines) of each frame of a LAMMPS text dump.
fn dump_frames(text: &str) -> Vec<(u64, Vec<Vec<f64>>)> {
    let lines: Vec<&str> = text.lines().collect();
    let mut frames = Vec::new();
    let mut k = 0;
    while k < lines.len() {
        assert_eq!(lines[k], "ITEM: TIMESTEP");
        let step = lines[k + 1].parse().unwrap();
        let n: usize = lines[k + 3].parse().unwrap();
        let first = k + 9;
        let rows = lines[first..first + n]
            .iter()
            .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
            .collect();
        frames.push((step, rows));
        k = first + n;
    }
    frames
}

#[test]
fn the_trajectory_holds_every_state_and_its_intact_bonds() {
    let tmp = tempfile::tempdir().unwrap();
    let run = exported(tmp.path());
    let files = fracnet::export::frames(&run).unwrap();
    let traj = dump_frames(&std::fs::read_to_string(run.join("export/trajectory.lammpstrj")).unwrap());
    let bonds = dump_frames(&std::fs::read_to_string(run.join("export/bonds.local")).unwrap());
    assert!(files.len() >= 3 && traj.len() == files.len() && bonds.len() == files.len());
    let final_state = fracnet::output::state::read(&run.join("final.state")).unwrap();
    assert!(
        final_state.net.count(fracnet::lattice::BondState::Broken) > 0,
        "the run must break bonds"
    );
    for ((file, (step, atoms)), (_, b)) in files.iter().zip(&traj).zip(&bonds) {
        let s = fracnet::output::state::read(file).unwrap();
        assert_eq!(*step, s.state.step);
        assert_eq!(b.len(), s.net.count(fracnet::lattice::BondState::Intact));
        let ids = fracnet::lammps::data::atom_ids(&s.net);
        for a in (0..s.net.atoms()).filter(|&a| ids[a] > 0) {
            let row = &atoms[ids[a] as usize - 1];
            assert_eq!(row[0] as u32, ids[a]);
            // Written with 11 significant digits.
            assert_abs_diff_eq!(
                row[2],
                (s.net.ref_x[a] + s.state.ux[a]),
                epsilon = 1e-8 * (1.0 + row[2].abs())
            );
            assert_abs_diff_eq!(
                row[3],
                (s.net.ref_y[a] + s.state.uy[a]),
                epsilon = 1e-8 * (1.0 + row[3].abs())
            );
        }
    }
    // The topology holds every bond loaded, the broken ones included.
    let topo = fracnet::lammps::data::read(&run.join("export/topology.data")).unwrap();
    let loaded = final_state.net.count(fracnet::lattice::BondState::Intact)
        + final_state.net.count(fracnet::lattice::BondState::Broken);
    assert_eq!(topo.count(fracnet::lattice::BondState::Intact), loaded);
    // A second export into the same directory needs --force (like `run`).
    let again = Command::new(env!("CARGO_BIN_EXE_fracnet"))
        .args(["export", "r", "--format", "extxyz"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    fracnet(tmp.path(), &["export", "r", "--format", "extxyz", "--force"]);
    let xyz = std::fs::read_to_string(run.join("export/trajectory.extxyz")).unwrap();
    assert_eq!(xyz.matches("Properties=species:S:1:pos:R:3").count(), files.len());
}

#[test]
#[ignore = "needs lmp: run with --include-ignored, as .ci/run does"]
fn lammps_reads_the_trajectory_back() {
    let tmp = tempfile::tempdir().unwrap();
    let run = exported(tmp.path());
    let exp = run.join("export");
    let last = fracnet::output::state::read(&run.join("final.state")).unwrap();
    let deck = format!(
        "units lj\ndimension 2\natom_style bond\nboundary f f p\nbond_style harmonic\nread_data topology.data\n\
         read_dump trajectory.lammpstrj {} x y box no\nwrite_dump all custom back.txt id x y modify sort id\n",
        last.state.step
    );
    std::fs::write(exp.join("in.read"), deck).unwrap();
    let lmp = std::env::var("LAMMPS_BIN").unwrap_or_else(|_| "lmp".into());
    let o = Command::new(lmp)
        .args(["-in", "in.read", "-log", "none"])
        .current_dir(&exp)
        .output()
        .expect("this test needs LAMMPS (lmp on the PATH or LAMMPS_BIN)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
    let back = dump_frames(&std::fs::read_to_string(exp.join("back.txt")).unwrap());
    let ids = fracnet::lammps::data::atom_ids(&last.net);
    let mut checked = 0;
    for a in (0..last.net.atoms()).filter(|&a| ids[a] > 0) {
        let row = &back[0].1[ids[a] as usize - 1];
        // LAMMPS writes 6 significant digits by default.
        assert_abs_diff_eq!(
            row[1],
            (last.net.ref_x[a] + last.state.ux[a]),
            epsilon = 1e-4 * (1.0 + row[1].abs())
        );
        assert_abs_diff_eq!(
            row[2],
            (last.net.ref_y[a] + last.state.uy[a]),
            epsilon = 1e-4 * (1.0 + row[2].abs())
        );
        checked += 1;
    }
    assert_eq!(checked, back[0].1.len());
}
