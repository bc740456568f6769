//! Checkpoints and resume: a run stopped anywhere, even by SIGKILL, goes on
//! from its checkpoint to the bits of the run that was never stopped.

use fracnet::config::Config;
use fracnet::output::checkpoint;
use fracnet::simulation::Simulation;
use std::path::Path;
use std::process::Command;

/// A small porous notched lattice whose strain steps span three pieces of
/// the kernel ([`fracnet::simulation::PIECE`] = 10 000 MD steps), with bonds
/// breaking from the third strain step on.
fn config(threads: usize) -> Config {
    let mut c = Config::scene("quick").unwrap();
    // Clamp jumps, no damped rows: the loading this test is sized for (not
    // the `quick` scene's affine steps).
    c.strain.mode = fracnet::protocol::StrainMode::Boundary;
    c.lattice.damped_rows = 0;
    // 64 columns: two strips of the kernel's smallest width (32), so that the
    // two-thread run really runs on two threads.
    c.lattice.nx = 64;
    c.lattice.ny = 24;
    c.lattice.notch = 6;
    c.strain.steps_between = 25_000;
    c.strain.increment = 0.006;
    c.strain.max_strain = 0.03;
    c.dynamics.threads = threads;
    c
}

/// `cfg` run to its end in runs of [`PIECE`](fracnet::simulation::PIECE)
/// MD steps, never paused.
fn run_through(cfg: &Config) -> Simulation {
    let mut sim = fracnet::build::simulation(cfg).unwrap();
    sim.fix_pause_chunk(fracnet::simulation::PIECE);
    sim.run_to_end(|_| {}).unwrap();
    sim
}

fn assert_same(a: &Simulation, b: &Simulation) {
    assert_eq!(a.rows().len(), b.rows().len());
    // Rows hold no wall clock: they compare whole.
    assert_eq!(a.rows(), b.rows(), "rows differ");
    assert_eq!(a.breaks(), b.breaks());
    assert_eq!(a.net().bond_state, b.net().bond_state);
    assert_eq!(a.state(), b.state(), "positions or velocities differ");
}

#[test]
fn a_run_paused_and_resumed_from_its_checkpoint_file_is_bit_identical() {
    for threads in [1, 2] {
        let cfg = config(threads);
        let whole = run_through(&cfg);
        assert!(
            whole.rows().last().unwrap().broken_total > 0,
            "the test must break bonds"
        );
        // Runs of 777 steps, not of the whole run's 10 000 (where a run of
        // steps is cut changes no bit); stop at every fifth pause point, save,
        // and go on in a new simulation read from the file.
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("config.toml"), cfg.to_toml()).unwrap();
        let mut sim = fracnet::build::simulation(&cfg).unwrap();
        let mut asked = 0;
        let mut resumes = 0;
        while !sim.finished() {
            sim.fix_pause_chunk(777);
            let mut pause = || {
                asked += 1;
                asked % 5 == 0
            };
            if sim
                .strain_step_paused(&[], &mut Vec::new(), &mut pause)
                .unwrap()
                .is_none()
            {
                checkpoint::write(dir.path(), &sim).unwrap();
                // Alternate the thread count: a run may go on on another number of threads.
                let other = if resumes % 2 == 0 { 3 - threads } else { threads };
                sim = checkpoint::resume(dir.path(), Some(other)).unwrap().0;
                assert_eq!(sim.kernel_threads(), other);
                resumes += 1;
            }
        }
        assert!(resumes >= 2, "paused {resumes} times");
        assert_same(&whole, &sim);
    }
}

/// `fracnet run -q --config TOML --out OUT`, to be started.
fn run_config(toml: &Path, out: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_fracnet"));
    c.args(["run", "-q", "--config"]).arg(toml).arg("--out").arg(out);
    c
}

/// `fracnet run -q --resume DIR`, run to its end; asserts that it succeeded.
fn resume_to_end(dir: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_fracnet"))
        .args(["run", "-q", "--resume"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap()
}

/// steps.csv without its last column (the wall clock).
fn steps_without_clock(dir: &Path) -> Vec<String> {
    read(&dir.join("steps.csv"))
        .lines()
        .map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string())
        .collect()
}

#[test]
fn a_run_killed_with_sigkill_resumes_to_the_same_files() {
    let fracnet = env!("CARGO_BIN_EXE_fracnet");
    let tmp = tempfile::tempdir().unwrap();
    let mut cfg = config(2);
    // A checkpoint at every pause point: the kill lands between two of them.
    cfg.output.checkpoint_minutes = 1e-6;
    let toml = tmp.path().join("scene.toml");
    std::fs::write(&toml, cfg.to_toml()).unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let status = run_config(&toml, &a).status().unwrap();
    assert!(status.success());
    let mut child = run_config(&toml, &b).spawn().unwrap();
    // Kill it once it has written a row and a checkpoint after it.
    let t = std::time::Instant::now();
    loop {
        let rows = std::fs::read_to_string(b.join("steps.csv")).map_or(0, |s| s.lines().count());
        if rows >= 3 && checkpoint::path(&b).is_file() {
            break;
        }
        assert!(t.elapsed().as_secs() < 120, "the run wrote no checkpoint");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it was killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(!b.join("summary.json").exists(), "killed before the end");
    resume_to_end(&b);
    assert_eq!(steps_without_clock(&a), steps_without_clock(&b));
    assert_eq!(read(&a.join("breaks.csv")), read(&b.join("breaks.csv")));
    assert_eq!(
        std::fs::read(a.join("final.state")).unwrap(),
        std::fs::read(b.join("final.state")).unwrap()
    );
    assert!(!checkpoint::path(&b).exists(), "a finished run keeps no checkpoint");
    // Nothing left to resume now: one sentence, non-zero exit.
    let o = Command::new(fracnet)
        .args(["run", "--resume"])
        .arg(&b)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no checkpoint") && err.trim().lines().count() == 1,
        "{err}"
    );
}

#[test]
fn sigterm_writes_a_checkpoint_and_names_the_resume_command() {
    let tmp = tempfile::tempdir().unwrap();
    let mut cfg = config(1);
    cfg.output.checkpoint_every = 0;
    cfg.output.checkpoint_minutes = 0.0;
    let toml = tmp.path().join("scene.toml");
    std::fs::write(&toml, cfg.to_toml()).unwrap();
    let b = tmp.path().join("b");
    let child = run_config(&toml, &b)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let t = std::time::Instant::now();
    while std::fs::read_to_string(b.join("steps.csv")).map_or(0, |s| s.lines().count()) < 2 {
        assert!(t.elapsed().as_secs() < 120, "no row written");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    assert!(Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("fracnet run --resume"), "{err}");
    assert!(checkpoint::path(&b).is_file());
    resume_to_end(&b);
    assert!(b.join("summary.json").is_file());
}

#[test]
fn ctrl_c_on_the_paper_lattice_stops_within_seconds_and_resumes_to_the_same_bits() {
    // The paper lattice (204 549 atoms), two strain steps of 10 000 MD steps.
    // (A shorter step than the scene's, so that the test runs in seconds.)
    let tmp = tempfile::tempdir().unwrap();
    let mut cfg = Config::scene("paper").unwrap();
    cfg.strain.steps_between = 10_000;
    cfg.strain.max_strain = 1.5 * cfg.strain.increment;
    cfg.output.checkpoint_every = 0;
    cfg.output.checkpoint_minutes = 0.0;
    let toml = tmp.path().join("scene.toml");
    std::fs::write(&toml, cfg.to_toml()).unwrap();
    let (whole, stopped) = (tmp.path().join("whole"), tmp.path().join("stopped"));
    assert!(run_config(&toml, &whole).status().unwrap().success());
    let child = run_config(&toml, &stopped)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // In the MD of the first strain step: the lattice is built in about a second.
    std::thread::sleep(std::time::Duration::from_secs(3));
    let t = std::time::Instant::now();
    assert!(Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap()
        .success());
    let o = child.wait_with_output().unwrap();
    let took = t.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("stopping: writing a checkpoint"), "{err}");
    // The signal is looked at after about 0.2 s of steps (`PAUSE_SECONDS`),
    // then the checkpoint of 204 549 atoms is written (a few MB): well under
    // a second on a quiet machine; 10 s leaves room for a loaded one, where
    // a check every 10 000 steps took up to a minute on a slow path.
    assert!(took < 10.0, "the run took {took:.1} s to stop after SIGINT: {err}");
    assert!(
        !err.contains("interrupted at MD step 0:"),
        "stopped before any MD step: {err}"
    );
    resume_to_end(&stopped);
    assert_eq!(
        std::fs::read(whole.join("final.state")).unwrap(),
        std::fs::read(stopped.join("final.state")).unwrap()
    );
    assert_eq!(steps_without_clock(&whole), steps_without_clock(&stopped));
}

/// The quasi-static solver has no point inside a strain step to pause at:
/// stopped in a minimisation, the step is abandoned and the simulation put
/// back where the step began; saved and resumed, the run does the step again
/// to the bits of the run never stopped.
#[test]
fn an_abandoned_quasi_static_step_is_done_again_to_the_same_bits() {
    let mut cfg = config(1);
    cfg.dynamics.solver = fracnet::config::Solver::QuasiStatic;
    cfg.lattice.porosity = 0.2;
    cfg.strain.increment = 0.005;
    cfg.strain.max_strain = 0.08;
    let whole = run_through(&cfg);
    assert!(
        whole.rows().last().unwrap().broken_total > 0,
        "the test must break bonds"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("config.toml"), cfg.to_toml()).unwrap();
    let mut sim = fracnet::build::simulation(&cfg).unwrap();
    let mut abandoned = 0;
    // Each strain step that asks is abandoned once, at its first question,
    // then done again to its end.
    let mut abandoned_at = None;
    while !sim.finished() {
        let (state, bonds, rows) = (sim.state().clone(), sim.net().bond_state.clone(), sim.rows().len());
        let mut stop = || abandoned_at.replace(rows) != Some(rows);
        let row = sim
            .strain_step_interruptible(&[], &mut Vec::new(), &mut || false, &mut stop)
            .unwrap();
        if row.is_none() {
            // Put back as it was before the step.
            assert_eq!(sim.state(), &state);
            assert_eq!(sim.net().bond_state, bonds);
            assert_eq!(sim.rows().len(), rows);
            checkpoint::write(dir.path(), &sim).unwrap();
            sim = checkpoint::resume(dir.path(), None).unwrap().0;
            abandoned += 1;
        }
    }
    assert!(abandoned >= 2, "abandoned {abandoned} steps");
    assert_same(&whole, &sim);
}

/// Between two rounds of breaks and relaxations of a quasi-static strain
/// step (an avalanche) the step pauses, and a stop inside a later round's
/// relaxation goes back to that round's start: saved and resumed at either,
/// the run goes on to the bits of a run never paused.
#[test]
fn a_quasi_static_avalanche_paused_between_its_rounds_resumes_to_the_same_bits() {
    // Newton forgets everything between iterations but its shift; FIRE
    // keeps velocities and a time step: both must go back to the round's start.
    for minimiser in [fracnet::config::Minimiser::Newton, fracnet::config::Minimiser::Fire] {
        let mut cfg = config(1);
        cfg.dynamics.solver = fracnet::config::Solver::QuasiStatic;
        cfg.dynamics.minimiser = minimiser;
        cfg.lattice.porosity = 0.2;
        cfg.strain.increment = 0.005;
        cfg.strain.max_strain = 0.08;
        avalanche_paused_between_rounds(&cfg);
    }
}

fn avalanche_paused_between_rounds(cfg: &Config) {
    use std::cell::{Cell, RefCell};
    use std::collections::HashSet;
    let whole = run_through(cfg);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("config.toml"), cfg.to_toml()).unwrap();
    let mut sim = fracnet::build::simulation(cfg).unwrap();
    // Once per point (the rows and the breaks so far): a pause at the first
    // round to come, then a stop in that round's relaxation.
    let (paused, stopped) = (RefCell::new(HashSet::new()), RefCell::new(HashSet::new()));
    let (pauses, stops) = (Cell::new(0), Cell::new(0));
    while !sim.finished() {
        let key = (sim.rows().len(), sim.breaks().len());
        let mut pause = || {
            let new = paused.borrow_mut().insert(key);
            pauses.set(pauses.get() + usize::from(new));
            new
        };
        let mut stop = || {
            let due = paused.borrow().contains(&key) && stopped.borrow_mut().insert(key);
            stops.set(stops.get() + usize::from(due));
            due
        };
        let row = sim
            .strain_step_interruptible(&[], &mut Vec::new(), &mut pause, &mut stop)
            .unwrap();
        if row.is_none() {
            checkpoint::write(dir.path(), &sim).unwrap();
            sim = checkpoint::resume(dir.path(), None).unwrap().0;
        }
    }
    assert!(
        pauses.get() >= 2 && stops.get() >= 2,
        "{} pauses, {} stops",
        pauses.get(),
        stops.get()
    );
    assert_same(&whole, &sim);
}
