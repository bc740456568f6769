//! LAMMPS files: the golden decks regenerate exactly, data files round-trip
//! into the native engine, and malformed data files are refused with the line.

use approx::assert_relative_eq;
use fracnet::build::network as build_network;
use fracnet::config::Config;
use fracnet::integrate::State;
use fracnet::lammps::{data, deck};
use std::path::{Path, PathBuf};

fn golden_dirs() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("lammps_inputs/golden");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    dirs
}

#[test]
fn golden_decks_regenerate_exactly() {
    let dirs = golden_dirs();
    assert!(dirs.len() >= 2, "lammps_inputs/golden should hold two scenes");
    for dir in dirs {
        let cfg = Config::from_file(&dir.join("config.toml")).unwrap();
        let net = build_network(&cfg).unwrap();
        let d = deck::generate(&cfg, &net, &deck::DeckOptions::default());
        let remint = format!(
            "{} is out of date; if the change is intended, re-mint it with: cargo run --release -- lammps --config {0}/config.toml --out {0} --force",
            dir.display()
        );
        assert_eq!(
            std::fs::read_to_string(dir.join(deck::INPUT_FILE)).unwrap(),
            d.input,
            "{remint}"
        );
        assert_eq!(
            std::fs::read_to_string(dir.join(deck::DATA_FILE)).unwrap(),
            d.data,
            "{remint}"
        );
    }
}

#[test]
fn the_deck_carries_the_lammps_conventions() {
    let cfg = Config::scene("small").unwrap();
    let net = build_network(&cfg).unwrap();
    let d = deck::generate(&cfg, &net, &deck::DeckOptions::default());
    for needle in [
        "bond_coeff      1 0.5 1.0",  // K = alpha / 2
        "atom_modify     sort 0 0.0", // tie order of bond/break
        "fix             breaking all bond/break 1 1 ${rmax}",
        "thermo_modify   norm no",
        "variable        N       index 4000",
        "displace_atoms  top move 0.0 $(0.5*v_dY) 0.0 units box",
        "displace_atoms  bottom move 0.0 $(-0.5*v_dY) 0.0 units box",
        // The window averages of steps.csv's *_mean columns.
        "variable        window  index 0.5",
        "fix             window all ave/time 1 $(ceil(v_window*v_N):%.0f) ${N} c_ke f_hold_top[2] f_hold_bottom[2]",
        "# Breaking rule \"lammps\", as in the scene",
    ] {
        assert!(d.input.contains(needle), "deck lacks `{needle}`");
    }
    // setforce comes after every other force-changing fix.
    let pos = |s: &str| d.input.find(s).unwrap();
    assert!(pos("fix             hold_top") > pos("fix             damping"));
    assert!(pos("fix             hold_top") > pos("fix             breaking"));
    // Atoms: the present ones; bonds: the intact ones.
    assert!(d.data.contains(&format!("{} atoms", net.present_atoms())));
    assert!(d
        .data
        .contains(&format!("{} bonds", net.count(fracnet::lattice::BondState::Intact))));
}

#[test]
fn a_data_file_runs_on_the_native_engine_as_the_lattice_does() {
    let mut cfg = Config::scene("small-porous").unwrap();
    cfg.strain.steps_between = 300;
    cfg.strain.increment = 0.005;
    let net = build_network(&cfg).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("lattice.data");
    data::write(&path, &net, &State::at_rest(net.atoms()), "test").unwrap();
    let read = data::read(&path).unwrap();
    assert_eq!(read.atoms(), net.present_atoms());
    assert_eq!(read.slots(), net.count(fracnet::lattice::BondState::Intact));
    assert!((read.length - net.length).abs() < 1e-12 && (read.height - net.height).abs() < 1e-12);
    let mut file_cfg = cfg.clone();
    file_cfg.lattice.porosity = 0.0;
    let mut a = fracnet::build::simulation(&cfg).unwrap();
    let mut b = fracnet::build::simulation_with_network(&file_cfg, read).unwrap();
    assert_eq!(b.kernel_name(), "network");
    for _ in 0..4 {
        let (ra, rb) = (a.strain_step().unwrap(), b.strain_step().unwrap());
        // Same network, same arithmetic up to the order of force sums and the
        // 17-digit round trip of the coordinates (~1e-16 relative).
        assert!(
            (ra.stress_sum - rb.stress_sum).abs() < 1e-9 * ra.stress_sum.abs().max(1e-3),
            "{ra:?}\n{rb:?}"
        );
        assert_relative_eq!(ra.kinetic_energy, rb.kinetic_energy, max_relative = 1e-9);
        assert_eq!(ra.broken_total, rb.broken_total);
    }
    assert!(
        a.rows().last().unwrap().broken_total > 0,
        "the comparison should cover breaking"
    );
}

#[test]
fn malformed_data_files_are_refused_with_the_line() {
    let good = "fracnet t\n\n2 atoms\n1 bonds\n4 atom types\n1 bond types\n\n0 2 xlo xhi\n0 2 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # bond\n\n1 1 3 0.0 0.0 0.0\n2 1 4 0.0 1.0 0.0\n\nBonds\n\n1 1 1 2\n";
    data::parse(good, Path::new("good.data")).unwrap();
    let cases = [
        (good.replace("2 atoms", "3 atoms"), "announces 3 atoms"),
        (good.replace("1 1 3 0.0 0.0 0.0", "1 1 3 zero 0.0 0.0"), "good.data:14"),
        (good.replace("1 1 1 2", "1 1 1 7"), "atom 7"),
        (good.replace("2 1 4 0.0", "2 1 9 0.0"), "atom type 9"),
        (good.replace("2 1 4 0.0 1.0", "2 1 1 0.0 1.0"), "4 (top clamp)"),
        (good.replace("1 1 1 2", "1 1 1"), "good.data:19"),
        (good.replace("2 atoms\n", ""), "no `N atoms`"),
        // A line of words among the bonds is named, not taken for a section
        // that swallows the rest (then reported as a short count at the end).
        (
            good.replace("1 1 1 2", "this is not a bond"),
            "good.data:19: `this is not a bond` is neither data",
        ),
        // A header line that is not LAMMPS's, words or a count of something unknown.
        (
            good.replace("1 bond types\n", "1 bond types\nhello world\n"),
            "good.data:7: `hello world`",
        ),
        (
            good.replace("1 bond types\n", "1 bond types\n3 widgets\n"),
            "good.data:7: `3 widgets` is not a header line",
        ),
    ];
    for (text, needle) in cases {
        let err = data::parse(&text, Path::new("good.data")).unwrap_err().to_string();
        assert!(err.contains(needle), "expected `{needle}` in: {err}");
    }
}

#[test]
fn fracnet_run_reads_a_lattice_file() {
    let tmp = tempfile::tempdir().unwrap();
    let exe = env!("CARGO_BIN_EXE_fracnet");
    let o = std::process::Command::new(exe)
        .args(["lammps", "small", "--out", "deck"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = std::process::Command::new(exe)
        .args([
            "run",
            "small",
            "--lattice",
            "deck/lattice.data",
            "--out",
            "r",
            "--quiet",
            "--set",
            "strain.max_strain=0.004",
        ])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = std::fs::read_to_string(tmp.path().join("r/summary.json")).unwrap();
    assert!(summary.contains("\"kernel\": \"network\""), "{summary}");
    std::fs::write(tmp.path().join("bad.data"), "fracnet\n\n2 atoms\n").unwrap();
    let o = std::process::Command::new(exe)
        .args(["run", "--lattice", "bad.data", "--out", "r2", "--quiet"])
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.data:") && err.trim().lines().count() == 1, "{err}");
}

#[test]
fn a_deck_says_when_it_cannot_express_the_scene_breaking_rule() {
    let cfg = Config::scene("quick").unwrap(); // rule "all"
    let net = build_network(&cfg).unwrap();
    let d = deck::generate(&cfg, &net, &deck::DeckOptions::default());
    assert!(
        d.input
            .contains("# NOTE: the scene breaks every bond over d* at once (rule \"all\")"),
        "{}",
        d.input
    );
}

#[test]
fn a_deck_of_a_bond_type_per_bond_holds_every_rest_length_of_a_random_network() {
    let net = fracnet::random_network::RandomStrip {
        nx: 24,
        ny: 12,
        notch: 4,
        seed: 3,
    }
    .build()
    .unwrap();
    let cfg = Config::scene("quick").unwrap();
    let opts = deck::DeckOptions {
        bond_type_per_bond: true,
        ..Default::default()
    };
    let d = deck::generate(&cfg, &net, &opts);
    let intact: Vec<usize> = (0..net.slots())
        .filter(|&b| net.bond_state[b] == fracnet::lattice::BondState::Intact)
        .collect();
    assert!(d.data.contains(&format!("\n{} bond types\n", intact.len())));
    // Each bond id is its own type, and its coefficients are K = alpha/2 and
    // the bond's rest length, which must read back to the same f64 (the
    // springs LAMMPS holds are then exactly the network's).
    let section = |name: &str| -> Vec<Vec<String>> {
        let start = d.data.find(&format!("\n{name}")).expect(name);
        d.data[start..]
            .lines()
            .skip(3)
            .take_while(|l| !l.trim().is_empty())
            .map(|l| l.split_whitespace().map(String::from).collect())
            .collect()
    };
    let coeffs = section("Bond Coeffs");
    let bonds = section("Bonds");
    assert_eq!(coeffs.len(), intact.len());
    assert_eq!(bonds.len(), intact.len());
    let lengths: std::collections::BTreeSet<u64> = intact.iter().map(|&b| net.rest_length[b].to_bits()).collect();
    assert!(
        lengths.len() > intact.len() / 2,
        "a random network has many rest lengths"
    );
    for (k, &b) in intact.iter().enumerate() {
        assert_eq!(coeffs[k][0], (k + 1).to_string());
        assert_eq!(coeffs[k][1].parse::<f64>().unwrap(), 0.5 * cfg.dynamics.alpha);
        assert_eq!(
            coeffs[k][2].parse::<f64>().unwrap().to_bits(),
            net.rest_length[b].to_bits()
        );
        assert_eq!(
            bonds[k][1],
            (k + 1).to_string(),
            "bond {} of type {}",
            bonds[k][0],
            bonds[k][1]
        );
    }
    // The input sets no coefficient of its own, and fix bond/break still runs
    // (on type 1: the deck times a step, it is no model run).
    assert!(!d.input.contains("\nbond_coeff"), "{}", d.input);
    assert!(d.input.contains("fix             breaking all bond/break 1 1 ${rmax}"));
    assert!(d.input.contains("tests bond 1 alone"));
}
