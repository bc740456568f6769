//! `fracnet reproduce` end to end at the tiny scale: every Table 1 row of
//! every cell in `report.md`, every number in `report.json`, figures that
//! decode, and a second invocation that reuses the finished runs.

use std::path::Path;
use std::process::Command;

/// `fracnet ARGS` in `dir`.
fn fracnet(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fracnet"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the fracnet binary runs")
}

/// `fracnet reproduce --scale tiny --seeds 2 EXTRA --out r` in `dir`.
fn tiny(dir: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec!["reproduce", "--scale", "tiny", "--seeds", "2"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--out", "r"]);
    fracnet(dir, &args)
}

/// The tiny reproduction, two seeds, two jobs, into `dir/r`.
fn reproduce(dir: &Path) -> std::process::Output {
    tiny(dir, &["--jobs", "2"])
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let reader = decoder.read_info().unwrap();
    let info = reader.info();
    (info.width, info.height)
}

#[test]
fn a_tiny_reproduction_writes_every_row_number_and_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let o = reproduce(tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = tmp.path().join("r/tiny");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let scenes = [
        "paper-intact",
        "paper-intact-cold",
        "paper",
        "paper-cold",
        "paper-intact-quasi-static",
        "paper-quasi-static",
    ];
    for scene in scenes {
        assert!(md.contains(&format!("## {scene} (c = ")), "no section for {scene}");
        assert_eq!(
            md.matches(&format!("\n| `{scene}` | ")).count(),
            1,
            "no summary line for {scene}"
        );
    }
    for row in [
        "T* (paper lattice)",
        "eps at sigma_max",
        "sigma_max",
        "eps_max",
        "stiffness (fit from measure.fit_start)",
        "stiffness past the paper's soft stage (its eps 0.005 on)",
        "stress offset",
        "broken bonds",
        "of them at the clamps (share)",
        "of the first tenth at the clamps",
        "zeta AWC",
        "zeta min-max",
    ] {
        assert_eq!(md.matches(&format!("\n| {row} |")).count(), 6, "row {row}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let cells = json["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 6);
    for cell in cells {
        for key in [
            "t_star",
            "eps_at_sigma_max",
            "sigma_max",
            "eps_max",
            "stiffness",
            "stiffness_past_soft_stage",
            "first_break_strain",
            "break_window_start",
            "break_window_end",
            "t_star_before_first_break",
            "kinetic_energy_fluctuation",
            "largest_drop_after_peak",
            "cavities_at_peak",
            "profile_amplitude",
            "stress_offset",
            "broken_bonds",
            "clamp_share",
            "first_clamp_share",
            "first_tip_distance",
            "min_cut",
            "zeta_awc",
            "zeta_minmax",
        ] {
            let s = &cell[key];
            for field in ["mean", "stderr", "n_seeds", "paper"] {
                assert!(s.get(field).is_some(), "{} {key} lacks {field}", cell["scene"]);
            }
        }
        // Where each run's damage started: the first tenth's median distance to
        // the notch tip, from its breaks.csv.
        for run in cell["runs"].as_array().unwrap() {
            let dir = tmp.path().join(run["dir"].as_str().unwrap());
            let cfg = fracnet::config::Config::from_file(&dir.join("config.toml")).unwrap();
            let lat = cfg.lattice.triangular();
            let pairs = fracnet::analysis::break_sites::read_pairs(&dir.join("breaks.csv"), &lat).unwrap();
            let d = fracnet::analysis::break_sites::median_tip_distance(
                &lat,
                &pairs,
                pairs.len().div_ceil(10),
                cfg.lattice.notch,
            );
            assert!(d.is_finite() && d >= 0.0, "{}: {d}", dir.display());
            assert_eq!(run["first_tip_distance"].as_f64().unwrap(), d, "{}", dir.display());
            // The minimum cut is the loaded network's: a crack that parted the
            // clamps broke at least that many bonds.
            let net = fracnet::build::network(&cfg).unwrap();
            let cut = fracnet::min_cut::min_cut(&net, fracnet::min_cut::Bonds::Intact).unwrap();
            assert_eq!(
                run["min_cut"].as_f64().unwrap(),
                cut.bonds.len() as f64,
                "{}",
                dir.display()
            );
            if run["summary"]["stop_reason"] == "connectivity" {
                assert!(run["summary"]["broken_bonds"].as_f64().unwrap() >= cut.bonds.len() as f64);
            }
        }
        // Seeds: two with porosity, one for the intact lattice (nothing random
        // in it) and for a quasi-static row (a reference of the static limit).
        let n = cell["sigma_max"]["n_seeds"].as_u64().unwrap();
        let quasi_static = cell["quasi_static"].as_bool().unwrap();
        assert_eq!(
            n,
            if cell["c"].as_f64().unwrap() == 0.0 || quasi_static {
                1
            } else {
                2
            },
            "{}",
            cell["scene"]
        );
        // The static limit has no kinetic energy at its measurements, and no paper value.
        if quasi_static {
            assert_eq!(cell["t_star"]["mean"].as_f64(), Some(0.0), "{}", cell["scene"]);
            assert!(cell["eps_at_sigma_max"]["paper"].is_null());
        }
        assert!(cell["sigma_max"]["mean"].as_f64().unwrap() > 0.0);
        // Figs. 9-10 wherever seed 1 has a cavity followed over stages.
        let seed1 = &cell["runs"][0];
        let stages = seed1["tracked_cavity"].as_array().unwrap();
        let scene = cell["scene"].as_str().unwrap();
        for fig in ["fig9_cavity", "fig10_cavity_mass"] {
            let p = out.join(format!("{fig}-{scene}.png"));
            assert_eq!(p.is_file(), !stages.is_empty(), "{}", p.display());
            if p.is_file() {
                let (w, h) = png_size(&p);
                assert!(w >= 800 && h >= 500, "{fig}: {w} x {h}");
            }
        }
        for st in stages {
            assert_eq!(st["id"], stages[0]["id"], "one cavity across the stages");
        }
    }
    // (The tiny runs follow no cavity over two strains: the figures and the
    // choice of the cavity are tested in `reproduce::figures` and `::statistics`.)
    for fig in [
        "fig2_stress_strain.png",
        "fig5_broken_bonds.png",
        "fig10_cavity_dimension.png",
    ] {
        let (w, h) = png_size(&out.join(fig));
        assert!(w >= 800 && h >= 500, "{fig}: {w} x {h}");
    }
    // Every run drew its stress-strain curve; the quasi-static ones, which no
    // time step or sampling changes, in the scale's directory of them.
    for scene in scenes {
        let dir = if scene.ends_with("quasi-static") {
            tmp.path().join("r/tiny-quasi-static").join(scene)
        } else {
            out.join(scene)
        };
        assert!(dir.join("seed1/stress_strain.png").is_file(), "{}", dir.display());
    }
    assert_eq!(md.matches("Griffith's estimate for the notch").count(), 2, "{md}");
    // Again: the finished runs are reused (same bits), only the report is rewritten.
    let before = std::fs::read(out.join("paper/seed2/steps.csv")).unwrap();
    let o = reproduce(tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(out.join("paper/seed2/steps.csv")).unwrap(), before);
    assert_eq!(
        std::fs::read_to_string(out.join("report.md")).unwrap().lines().count(),
        md.lines().count()
    );
    // A run stopped part way (a checkpoint, no summary) is left out of the
    // statistics and reported as unfinished, with where it stands. The
    // report reads only its `steps.csv`: the checkpoint's contents are
    // tested in `tests/resume.rs`, so its last snapshot stands in for it here.
    // The intact cold cell's only run too: a cell with nothing finished, whose
    // figures draw the running run's curves.
    let seed2 = out.join("paper/seed2");
    for run in [&seed2, &out.join("paper-intact-cold/seed1")] {
        std::fs::remove_file(run.join("summary.json")).unwrap();
        let last = std::fs::read_dir(run.join("snapshots"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .max()
            .unwrap();
        std::fs::copy(last, run.join("checkpoint.state")).unwrap();
    }
    let o = tiny(tmp.path(), &["--report-only"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = std::fs::read_to_string(seed2.join("steps.csv")).unwrap();
    let last_step: u64 = rows.lines().last().unwrap().split(',').next().unwrap().parse().unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains(&format!(
            "Seed 2 not finished (checkpointed; the same command goes on with it), not in the table: strain step {last_step} of at most "
        )),
        "{md}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let paper = json["cells"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["scene"] == "paper")
        .unwrap();
    assert_eq!(paper["sigma_max"]["n_seeds"], 1);
    assert_eq!(paper["unfinished"][0]["seed"], 2);
    assert_eq!(paper["unfinished"][0]["strain_steps"], last_step);
    let cfg = fracnet::config::Config::from_file(&seed2.join("config.toml")).unwrap();
    assert_eq!(paper["unfinished"][0]["max_strain_steps"], cfg.strain.steps() as u64);
    assert_eq!(
        paper["unfinished"][0]["t_star"].as_array().unwrap().len(),
        rows.lines().count() - 1
    );
    // Its stress so far: the peak of the window means in its steps.csv, and the last one.
    let head: Vec<&str> = rows.lines().next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (eps, mean) = (col("strain"), col("stress_sum_mean"));
    let steps: Vec<(f64, f64)> = rows
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect();
            (v[eps], v[mean])
        })
        .collect();
    let peak = steps
        .iter()
        .copied()
        .fold((0.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
    let got = &paper["unfinished"][0]["peak_so_far"];
    assert_eq!((got[0].as_f64().unwrap(), got[1].as_f64().unwrap()), peak);
    assert_eq!(
        paper["unfinished"][0]["stress_now"].as_f64().unwrap(),
        steps.last().unwrap().1
    );
    assert!(
        md.contains(&format!(
            "Its stress so far peaked at {:.4} at eps = {:.4}",
            peak.1, peak.0
        )),
        "{md}"
    );
}

#[test]
fn a_directory_of_another_configuration_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("r/tiny/paper/seed1");
    std::fs::create_dir_all(&run).unwrap();
    std::fs::write(
        run.join("config.toml"),
        fracnet::config::Config::scene("quick").unwrap().to_toml(),
    )
    .unwrap();
    let o = reproduce(tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("holds a run of another configuration"), "{err}");
}

#[test]
fn the_cost_against_error_study_sets_each_variant_against_the_f64_reference() {
    let tmp = tempfile::tempdir().unwrap();
    let o = tiny(tmp.path(), &["--cells", "paper", "--cost-error"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Only the chosen cell ran, in each variant's directory.
    for dir in ["tiny-f64", "tiny", "tiny-dt0.02", "tiny-dt0.04", "tiny-dt0.04-every10"] {
        assert!(
            tmp.path()
                .join("r")
                .join(dir)
                .join("paper/seed2/summary.json")
                .is_file(),
            "{dir}"
        );
        assert!(!tmp.path().join("r").join(dir).join("paper-cold").exists(), "{dir}");
    }
    // No variant runs the quasi-static rows: nothing of theirs to vary.
    assert!(!tmp.path().join("r/tiny-quasi-static").exists());
    let md = std::fs::read_to_string(tmp.path().join("r/cost_error-tiny.md")).unwrap();
    assert!(
        md.contains("| f32, dt 0.01 | f32, dt 0.02 | f32, dt 0.04 | f32, dt 0.04, every 10 |"),
        "{md}"
    );
    let rows: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join("r/cost_error-tiny.json")).unwrap()).unwrap();
    let rows = rows.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    assert_eq!(rows[4]["sample_every"].as_u64(), Some(10));
    // The reference against itself: no shift, speed-up 1.
    assert_eq!(rows[0]["name"], "f64, dt 0.01");
    assert_eq!(rows[0]["worst_shift"].as_f64(), Some(0.0));
    assert_eq!(rows[0]["speedup"].as_f64(), Some(1.0));
    // Every variant has each Table 1 number of the cell the reference has (no roughness at this scale).
    for r in rows {
        assert!(r["shifts"].as_array().unwrap().len() >= 7, "{r}");
    }
}

#[test]
fn an_unknown_cell_is_named_in_one_sentence() {
    let tmp = tempfile::tempdir().unwrap();
    let o = fracnet(
        tmp.path(),
        &["reproduce", "--scale", "tiny", "--cells", "paper,papr", "--out", "r"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("`--cells`: papr"), "{err}");
}

#[test]
fn the_cost_against_error_study_refuses_a_sample_every_of_its_own() {
    // Its variants set `strain.sample_every` themselves.
    let tmp = tempfile::tempdir().unwrap();
    let o = fracnet(
        tmp.path(),
        &[
            "reproduce",
            "--scale",
            "tiny",
            "--cost-error",
            "--sample-every",
            "5",
            "--out",
            "r",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("--sample-every"), "{err}");
    assert!(!tmp.path().join("r").exists(), "nothing run, nothing written");
}

/// A JSON value with every wall-clock field (`wall_seconds`, anywhere) removed.
fn without_wall_clock(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !k.contains("wall"));
            m.values_mut().for_each(without_wall_clock);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(without_wall_clock),
        _ => {}
    }
}

#[test]
fn a_plan_run_by_xargs_in_shuffled_order_gives_the_in_process_report() {
    let tmp = tempfile::tempdir().unwrap();
    // The in-process reproduction into a/r, the planned one into b/r (the
    // reports name the run directories as given).
    let (inproc, d) = (tmp.path().join("a"), tmp.path().join("b"));
    std::fs::create_dir_all(&inproc).unwrap();
    std::fs::create_dir_all(&d).unwrap();
    let d = d.as_path();
    let o = reproduce(&inproc);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The plan of the same selection, into p, for runs under r.
    let o = tiny(d, &["--plan", "p"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!d.join("r/tiny").exists(), "a plan runs nothing");
    let jobs = std::fs::read_to_string(d.join("p/jobs.txt")).unwrap();
    let mut lines: Vec<&str> = jobs.lines().collect();
    // Two porous cells of two seeds, two intact cells of one, and the two
    // quasi-static rows of one.
    assert_eq!(lines.len(), 8);
    assert!(lines
        .iter()
        .all(|l| l.contains(" run --config ") && l.contains(" --continue")));
    let sbatch = std::fs::read_to_string(d.join("p/slurm.sbatch")).unwrap();
    assert!(sbatch.contains("#SBATCH --array=1-8\n"), "{sbatch}");
    assert!(
        sbatch.contains("SLURM_ARRAY_TASK_ID") && sbatch.contains("jobs.txt"),
        "{sbatch}"
    );
    assert!(
        sbatch.contains("#SBATCH --time=") && sbatch.contains("#SBATCH --requeue"),
        "{sbatch}"
    );
    let readme = std::fs::read_to_string(d.join("p/README.txt")).unwrap();
    assert!(
        readme.contains("--report-only") && readme.contains("sbatch"),
        "{readme}"
    );
    // Shuffled: the last first, the first last (any order must do).
    lines.reverse();
    lines.swap(1, 3);
    std::fs::write(d.join("shuffled.txt"), lines.join("\n") + "\n").unwrap();
    let st = Command::new("sh")
        .arg("-c")
        .arg("xargs -P 2 -I{} sh -c {} < shuffled.txt")
        .current_dir(d)
        .status()
        .unwrap();
    assert!(st.success());
    // A job run again does nothing (requeue-safe).
    let st = Command::new("sh")
        .arg("-c")
        .arg(lines[0])
        .current_dir(d)
        .status()
        .unwrap();
    assert!(st.success());
    let o = tiny(d, &["--report-only"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = |p: &Path| -> serde_json::Value {
        let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap();
        without_wall_clock(&mut v);
        v
    };
    let (a, b) = (
        read(&inproc.join("r/tiny/report.json")),
        read(&d.join("r/tiny/report.json")),
    );
    assert!(a == b, "the planned runs' report differs from the in-process one");
    // And an in-process reproduction over the planned runs reuses them all.
    let o = tiny(d, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read(&d.join("r/tiny/report.json")), b);
}
