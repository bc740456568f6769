//! `fracnet run`.

use super::SceneArgs;
use anyhow::{Context, Result};
use fracnet::config::Config;
use fracnet::output::status::{run_status, RunStatus};
use fracnet::output::{self, checkpoint, Recorder, RunDir, Summary};
use fracnet::run_loop::{self, Ended};
use fracnet::simulation::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

/// Arguments of `fracnet run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Run directory (default `runs/SCENE`, or `runs/SCENE-2`, ... if taken).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing run directory.
    #[arg(long)]
    pub force: bool,
    /// Go on with the interrupted run in this directory, from its checkpoint.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "force", "scene", "config", "sets", "lattice"])]
    pub resume: Option<PathBuf>,
    /// Kernel threads (replaces `dynamics.threads`; with `--resume` too: the
    /// results are bit-identical for any count).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress bar, no final report.
    #[arg(long, short)]
    pub quiet: bool,
    /// Requeue-safe: with `--out DIR`, go on with the run in DIR if it holds
    /// this configuration's checkpoint, do nothing if it holds this
    /// configuration's finished run, start it otherwise (a job of a
    /// `fracnet reproduce --plan`); a run of another configuration is refused.
    #[arg(long = "continue", requires = "out", conflicts_with_all = ["force", "resume"])]
    pub continue_run: bool,
}

/// Set by SIGINT or SIGTERM.
static INTERRUPTED: std::sync::LazyLock<Arc<AtomicBool>> =
    std::sync::LazyLock::new(|| Arc::new(AtomicBool::new(false)));

/// The first SIGINT or SIGTERM sets [`INTERRUPTED`] and says so on stderr
/// (the run writes a checkpoint and stops within about
/// [`PAUSE_SECONDS`](fracnet::simulation::PAUSE_SECONDS) of steps); a second
/// one says that it ends the process, and ends it at once (exit status
/// 128 + the signal), the last checkpoint standing.
pub(super) fn catch_signals() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    #[cfg(unix)]
    ONCE.call_once(|| {
        use signal_hook::consts::{SIGINT, SIGTERM};
        for sig in [SIGINT, SIGTERM] {
            let flag = Arc::clone(&INTERRUPTED);
            let handler = move || {
                const FIRST: &[u8] =
                    b"\nfracnet: stopping: writing a checkpoint (a second Ctrl-C ends at once, without it)\n";
                const SECOND: &[u8] = b"\nfracnet: second signal: ending now; the last checkpoint written stands\n";
                if flag.swap(true, Ordering::SeqCst) {
                    // SAFETY: write(2) and _exit(2) are async-signal-safe; the
                    // buffer is a static byte string.
                    unsafe {
                        libc::write(2, SECOND.as_ptr().cast(), SECOND.len());
                        libc::_exit(128 + sig);
                    }
                }
                // SAFETY: as above.
                unsafe {
                    libc::write(2, FIRST.as_ptr().cast(), FIRST.len());
                }
            };
            // SAFETY: the handler only swaps an atomic flag and calls the
            // async-signal-safe write(2) and _exit(2).
            if let Err(e) = unsafe { signal_hook::low_level::register(sig, handler) } {
                eprintln!("fracnet: note: cannot catch signal {sig} ({e}): Ctrl-C will not write a checkpoint");
            }
        }
    });
}

pub fn run(mut args: RunArgs) -> Result<ExitCode> {
    if args.continue_run {
        let out = args.out.clone().expect("clap requires --out with --continue");
        let mut cfg = args.scene.resolve()?;
        if let Some(t) = args.threads {
            cfg.dynamics.threads = t;
        }
        match run_status(&out, &cfg)? {
            RunStatus::Resume => {
                args.resume = Some(out);
                args.out = None;
                args.scene = super::SceneArgs::default();
            }
            RunStatus::Finished => {
                eprintln!("fracnet: {} is finished; nothing to do", out.display());
                return Ok(ExitCode::SUCCESS);
            }
            // Not begun, or begun and stopped before its first checkpoint: start (again).
            RunStatus::Start => args.force = out.join("config.toml").is_file(),
        }
    }
    let (mut sim, mut dir, cfg) = match &args.resume {
        Some(path) => {
            let (sim, cfg) = checkpoint::resume(path, args.threads)?;
            let dir = RunDir::reopen(path, sim.rows())?;
            (sim, dir, cfg)
        }
        None => {
            let mut cfg = args.scene.resolve()?;
            if let Some(t) = args.threads {
                cfg.dynamics.threads = t;
            }
            let out = match &args.out {
                Some(p) => p.clone(),
                None => output::fresh_path(&PathBuf::from("runs").join(&cfg.name)),
            };
            let sim = fracnet::build::simulation(&cfg)?;
            let c_r = fracnet::lattice::porosity::RIGIDITY_THRESHOLD;
            if sim.net().lattice.is_some() && cfg.lattice.porosity >= c_r {
                eprintln!(
                    "fracnet: note: porosity {} is past rigidity percolation (c_r = {c_r}): a large network is floppy, and this one's stiffness and strength are finite-size residues",
                    cfg.lattice.porosity
                );
            }
            let dir = RunDir::create(&out, args.force, &cfg.to_toml())?;
            (sim, dir, cfg)
        }
    };
    catch_signals();
    let progress = Progress::start(&mut sim, args.quiet);
    let ended = drive(&mut sim, &cfg, &mut dir, |row| progress.on_row(row))?;
    progress.finish();
    if ended == Ended::Stopped {
        eprintln!(
            "fracnet: interrupted at MD step {}: checkpoint written; go on with: fracnet run --resume {}",
            sim.state().step,
            dir.path().display()
        );
        return Ok(ExitCode::from(130));
    }
    let summary = finish(&sim, &cfg, &dir)?;
    let wall = sim.elapsed_seconds();
    if sim.unconverged() > 0 {
        eprintln!(
            "fracnet: note: {} energy minimisations stopped before their force tolerance (a floppy network?); see unconverged_minimisations in summary.json",
            sim.unconverged()
        );
    }
    // The report is the command's result: stdout (progress and notes go to stderr).
    if !args.quiet {
        if let Some(s) = &summary {
            println!(
                "{}: {} atoms, {} bonds, {} MD steps in {:.1} s ({})",
                dir.path().display(),
                s.atoms,
                s.bonds,
                s.md_steps,
                wall,
                s.kernel
            );
            let strength = match s.outcome.sigma_max {
                Some(v) => format!("sigma_max {v:.5} at eps {:.5}", s.outcome.eps_at_sigma_max),
                None => "no positive stress: no strength".to_string(),
            };
            println!(
                "{strength}; eps_max {:.5} ({}); stiffness {:.4}; T* {:.2} +- {:.2}; broken bonds {}",
                s.outcome.eps_max,
                s.outcome.stop_reason.name(),
                s.outcome.stiffness,
                s.outcome.t_star_mean,
                s.outcome.t_star_std,
                s.outcome.broken_bonds
            );
            if s.outcome.fit_points < 3 {
                eprintln!(
                    "fracnet: note: the stiffness is a fit of {} point(s) (strain {:.5} to {:.5}): too few for a slope with an error; lower measure.fit_start or the strain step",
                    s.outcome.fit_points, s.outcome.fit_range[0], s.outcome.fit_range[1]
                );
            }
            if s.outcome.floppy {
                eprintln!("fracnet: note: the network is floppy (stiffness within two standard errors of zero, or an initial stiffness <= 0): sigma_max is no strength");
            }
        }
        let snapshots = if dir.path().join("snapshots").is_dir() {
            format!(", {}/snapshots/", dir.path().display())
        } else {
            String::new()
        };
        println!(
            "files: {0}/config.toml, {0}/steps.csv, {0}/summary.json, {0}/stress_strain.png, {0}/breaks.csv, {0}/final.state{snapshots}",
            dir.path().display()
        );
        if let Some(r) = sim.rows().last().filter(|r| r.work_clamps > 0.0) {
            let pc = |x: f64| 100.0 * x / r.work_clamps;
            println!(
                "energy: the clamps did {:.4e}; now elastic {:.1}%, kinetic {:.1}%; taken out by damping {:.1}%, thermostat {:.1}%, broken bonds {:.1}%; unbalanced {:.1e}%",
                r.work_clamps,
                pc(r.energy_elastic),
                pc(r.energy_kinetic),
                pc(r.lost_damping),
                pc(r.lost_thermostat),
                pc(r.lost_breaking),
                pc(r.energy_balance)
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// What a run shows of its progress on stderr: on a terminal a bar over its
/// MD steps (within a strain step too) with the last row and the time left
/// from the pace measured so far; elsewhere (a log file) a line a minute; with
/// `--quiet` nothing. A thread reads the simulation's count of MD steps
/// ([`Simulation::report_progress`]) twice a second.
struct Progress {
    bar: ProgressBar,
    done: Arc<AtomicU64>,
    last_row: Arc<std::sync::Mutex<String>>,
    n: u64,
    stop: Arc<AtomicBool>,
    ticker: Option<std::thread::JoinHandle<()>>,
}

impl Progress {
    fn start(sim: &mut Simulation, quiet: bool) -> Progress {
        let n = sim.loading().steps_between.max(1);
        let strain_steps = sim.loading().strain_steps as u64;
        let total = strain_steps * n;
        let done = Arc::new(AtomicU64::new(sim.rows().len() as u64 * n));
        sim.report_progress(Arc::clone(&done));
        let tty = std::io::stderr().is_terminal();
        let bar = if quiet || !tty {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::new(total);
            b.set_style(ProgressStyle::with_template("{bar:30} {msg}").expect("the template is valid"));
            b
        };
        let last_row = Arc::new(std::sync::Mutex::new(String::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let ticker = (!quiet).then(|| {
            let (bar, done, last_row, stop) =
                (bar.clone(), Arc::clone(&done), Arc::clone(&last_row), Arc::clone(&stop));
            std::thread::spawn(move || {
                let (d0, t0) = (done.load(Ordering::Relaxed), std::time::Instant::now());
                let mut logged = std::time::Instant::now();
                while !stop.load(Ordering::Relaxed) {
                    std::thread::sleep(std::time::Duration::from_millis(500));
                    let d = done.load(Ordering::Relaxed);
                    let secs = t0.elapsed().as_secs_f64();
                    // The time left at the pace of this invocation, once it has one.
                    let eta = if d > d0 && secs > 1.0 {
                        fracnet::units::duration(secs / (d - d0) as f64 * total.saturating_sub(d) as f64)
                    } else {
                        "(measuring the pace)".to_string()
                    };
                    let line = format!(
                        "strain step {}/{strain_steps}, MD {:.1}%{}  ETA {eta}",
                        (d / n + 1).min(strain_steps),
                        100.0 * d as f64 / total.max(1) as f64,
                        last_row.lock().map(|r| r.clone()).unwrap_or_default()
                    );
                    if tty {
                        bar.set_position(d);
                        bar.set_message(line);
                    } else if logged.elapsed().as_secs() >= 60 {
                        eprintln!("fracnet: {line}");
                        logged = std::time::Instant::now();
                    }
                }
            })
        });
        Progress {
            bar,
            done,
            last_row,
            n,
            stop,
            ticker,
        }
    }

    /// A strain step ended with `row`.
    fn on_row(&self, row: &fracnet::measure::Row) {
        // The quasi-static solver counts strain steps only.
        self.done.fetch_max(row.strain_step as u64 * self.n, Ordering::Relaxed);
        if let Ok(mut r) = self.last_row.lock() {
            *r = format!(
                "  eps {:.5}  T* {:.1}  broken {}",
                row.strain, row.t_star, row.broken_total
            );
        }
    }

    fn finish(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.ticker.take() {
            let _ = t.join();
        }
        self.bar.finish_and_clear();
    }
}

/// Whether SIGINT or SIGTERM came (see [`catch_signals`]).
pub(super) fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Runs `sim` to the end of its test in `dir` (see [`Recorder`]), stopping
/// with a checkpoint on SIGINT or SIGTERM.
pub(super) fn drive(
    sim: &mut Simulation,
    cfg: &Config,
    dir: &mut RunDir,
    mut on_row: impl FnMut(&fracnet::measure::Row),
) -> Result<Ended> {
    let mut recorder = Recorder::new(sim, &cfg.output, dir, &interrupted, &mut on_row);
    Ok(run_loop::run(sim, &mut recorder)?)
}

/// Writes the final files of a finished run (`summary.json`, `breaks.csv`,
/// `final.state`, `stress_strain.png`) and removes its checkpoint.
pub(super) fn finish(sim: &Simulation, cfg: &Config, dir: &RunDir) -> Result<Option<Summary>> {
    let summary = Summary::of(sim, cfg, sim.elapsed_seconds());
    dir.finish(sim, &cfg.name, summary.as_ref())
        .context("cannot write the final files")?;
    // Finished: nothing left to resume.
    let ckpt = checkpoint::path(dir.path());
    if ckpt.exists() {
        std::fs::remove_file(&ckpt).with_context(|| format!("cannot remove {}", ckpt.display()))?;
    }
    Ok(summary)
}
