//! `fracnet reproduce`: the runs of Table 1 side by side, resumable, then the report.

use super::run::{catch_signals, drive, finish, interrupted};
use anyhow::{bail, Context, Result};
use fracnet::integrate::Precision;
use fracnet::output::{checkpoint, RunDir};
use fracnet::reproduce::{self, CellReport, Options, Planned, Scale, CELLS};
use fracnet::run_loop::Ended;
use std::collections::VecDeque;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::Instant;

/// Arguments of `fracnet reproduce`.
#[derive(clap::Args, Debug)]
pub struct ReproduceArgs {
    /// `reduced` (256 x 41, N / 5: about an hour on two cores; the default, said when it starts), `full` (the paper's lattice and N: a day and more; see `--plan` for a cluster) or `tiny` (64 x 21, N / 250: seconds, a test of the pipeline).
    #[arg(long, value_enum)]
    pub scale: Option<ScaleArg>,
    /// Seeds per cell (default 5 reduced, 3 full).
    #[arg(long)]
    pub seeds: Option<u64>,
    /// Runs side by side (default: one per core).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Kernel threads of each run (default: the cores over the jobs).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Kernel arithmetic.
    #[arg(long, value_enum, default_value = "f32")]
    pub precision: PrecisionArg,
    /// Time step, N scaled to keep the physical time of a strain step (default: the scenes' 0.01).
    #[arg(long)]
    pub dt: Option<f64>,
    /// Sample the averaging window every K-th step (`strain.sample_every`; it must divide each cell's N).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub sample_every: u64,
    /// Directory of the runs and the report.
    #[arg(long, default_value = "runs/reproduce")]
    pub out: PathBuf,
    /// Cells to run, by scene (comma-separated; default: all six, the four MD cells of Table 1 and the two
    /// quasi-static rows).
    #[arg(long, value_delimiter = ',', value_name = "SCENES")]
    pub cells: Vec<String>,
    /// The cost-against-error study: the reproduction in f64 at dt 0.01 (the
    /// reference) and in f32 at dt 0.01, 0.02 and 0.04 (and 0.04 with the
    /// window sampled every tenth step), then
    /// `OUT/cost_error-SCALE.md` (each Table 1 number's shift in units of its
    /// spread over seeds, and the wall clock).
    #[arg(long, conflicts_with_all = ["precision", "dt", "sample_every"])]
    pub cost_error: bool,
    /// Write the report from the finished runs there are; run nothing.
    #[arg(long)]
    pub report_only: bool,
    /// Run nothing: write a job plan into DIR for a cluster's scheduler
    /// (`jobs.txt`, one requeue-safe `fracnet run` a line, longest first;
    /// `slurm.sbatch`, a job array over it; `README.txt`). The jobs write the
    /// very run directories under `--out` that this command would.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["report_only", "cost_error"])]
    pub plan: Option<PathBuf>,
}

/// `--scale`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum ScaleArg {
    Tiny,
    Reduced,
    Full,
}

/// `--precision`.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum PrecisionArg {
    F32,
    F64,
}

use fracnet::output::status::{run_status as status, RunStatus as Status};

/// The shared progress of the runs.
struct Board {
    /// Work of each run (N times its strain steps so far) and an estimate of its total.
    done: Vec<f64>,
    total: Vec<f64>,
    /// Each run's cell (index into [`CELLS`]), and whether it has finished.
    cell: Vec<usize>,
    ended: Vec<bool>,
    started: Instant,
    /// Work done in this invocation (not reused or resumed), for the ETA.
    fresh: f64,
    /// When the last line went to a log (stderr not a terminal).
    logged: Option<Instant>,
}

impl Board {
    /// Run `k` finished with `done[k]` of work: the guess for the runs of its
    /// cell still going (their seeds fail, or reach max_strain, near where it
    /// did).
    fn finish(&mut self, k: usize) {
        self.ended[k] = true;
        for j in 0..self.done.len() {
            if self.cell[j] == self.cell[k] && !self.ended[j] {
                self.total[j] = self.done[k].max(self.done[j]);
            }
        }
    }

    /// The work of all runs as far as it is known: the finished runs' own, the
    /// others' guesses (an unfinished run past its guess taken to be a tenth
    /// from its end).
    fn expected(&self) -> f64 {
        (0..self.done.len())
            .map(|k| match self.ended[k] {
                true => self.done[k],
                false => self.total[k].max(1.1 * self.done[k]),
            })
            .sum()
    }

    /// Runs finished so far.
    fn finished(&self) -> usize {
        self.ended.iter().filter(|&&e| e).count()
    }

    /// Redraws the progress line (on a terminal; elsewhere a line per finished run).
    fn show(&mut self, runs: usize, run_finished: bool) {
        let tty = std::io::stderr().is_terminal();
        // To a log: a line when a run finishes, and at most one a minute between.
        if !tty && !run_finished && self.logged.is_some_and(|t| t.elapsed().as_secs() < 60) {
            return;
        }
        if !tty {
            self.logged = Some(Instant::now());
        }
        let (done, total) = (self.done.iter().sum::<f64>(), self.expected());
        let secs = self.started.elapsed().as_secs_f64();
        let eta = if self.fresh > 0.0 {
            fracnet::units::duration(secs / self.fresh * (total - done))
        } else {
            "-".into()
        };
        let line = format!(
            "reproduce: {}/{runs} runs done, {:.0}% of the MD steps, {} so far, ETA {eta}",
            self.finished(),
            100.0 * done / total.max(1.0),
            fracnet::units::duration(secs)
        );
        if tty {
            eprint!("\r{line}   ");
        } else {
            eprintln!("{line}");
        }
        let _ = std::io::stderr().flush();
    }
}

/// Runs one planned run to its end (or to an interruption) in `root`.
fn run_one(root: &Path, p: &Planned, threads: usize, board: &Mutex<Board>, k: usize, runs: usize) -> Result<Ended> {
    let dir = root.join(&p.dir);
    let (mut sim, mut run_dir, cfg) = match status(&dir, &p.config)? {
        Status::Finished => return Ok(Ended::Finished),
        Status::Resume => {
            let (sim, cfg) = checkpoint::resume(&dir, Some(threads))?;
            let run_dir = RunDir::reopen(&dir, sim.rows())?;
            (sim, run_dir, cfg)
        }
        Status::Start => {
            let mut cfg = p.config.clone();
            cfg.dynamics.threads = threads;
            let sim = fracnet::build::simulation(&cfg)?;
            let run_dir = RunDir::create(&dir, true, &cfg.to_toml())?;
            (sim, run_dir, cfg)
        }
    };
    let n = reproduce::step_work(&CELLS[p.cell], &p.config) as f64;
    let ended = drive(&mut sim, &cfg, &mut run_dir, |row| {
        let mut b = board.lock().expect("no thread panics holding the board");
        b.done[k] = n * row.strain_step as f64;
        b.fresh += n;
        b.show(runs, false);
    })?;
    if ended == Ended::Finished {
        finish(&sim, &cfg, &run_dir)?;
        let mut b = board.lock().expect("no thread panics holding the board");
        b.finish(k);
        b.show(runs, true);
    }
    Ok(ended)
}

pub fn run(args: ReproduceArgs) -> Result<ExitCode> {
    let scale = match args.scale {
        Some(ScaleArg::Tiny) => Scale::Tiny,
        Some(ScaleArg::Reduced) => Scale::Reduced,
        Some(ScaleArg::Full) => Scale::Full,
        None => {
            if args.plan.is_none() && !args.report_only {
                eprintln!(
                    "reproduce: no --scale given: the reduced scale (256 x 41, about an hour on two cores); \
                     --scale tiny runs in seconds, --scale full is the paper's lattice"
                );
            }
            Scale::Reduced
        }
    };
    let opts = Options {
        scale,
        seeds: args.seeds.unwrap_or(if scale == Scale::Full { 3 } else { 5 }),
        precision: match args.precision {
            PrecisionArg::F32 => Precision::F32,
            PrecisionArg::F64 => Precision::F64,
        },
        dt: args.dt,
        sample_every: args.sample_every,
        cells: args.cells.clone(),
    };
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    if let Some(dir) = &args.plan {
        write_plan(dir, &args.out, &opts)?;
        return Ok(ExitCode::SUCCESS);
    }
    catch_signals();
    if !args.cost_error {
        return Ok(match execute(&args, &opts)? {
            Some(_) => ExitCode::SUCCESS,
            None => ExitCode::from(130),
        });
    }
    let mut measured = Vec::new();
    for v in reproduce::cost_error::variants(&opts) {
        eprintln!(
            "reproduce: cost against error, variant {}",
            reproduce::cost_error::label(&v)
        );
        match execute(&args, &v)? {
            Some(cells) => measured.push((v, cells)),
            None => return Ok(ExitCode::from(130)),
        }
    }
    let rows = reproduce::cost_error::compare(&measured);
    let base = args.out.join(format!("cost_error-{}", scale.name()));
    let md = base.with_extension("md");
    std::fs::write(&md, reproduce::cost_error::markdown(scale, &measured, &rows))
        .with_context(|| format!("cannot write {}", md.display()))?;
    let json = serde_json::to_string_pretty(&rows)? + "\n";
    fracnet::output::state::write_atomic(&base.with_extension("json"), json.as_bytes())?;
    eprintln!("reproduce: cost against error in {}", md.display());
    Ok(ExitCode::SUCCESS)
}

/// Runs (unless `--report-only`) the plan of `opts` and writes its report;
/// the cells' statistics, or `None` when interrupted.
fn execute(args: &ReproduceArgs, opts: &Options) -> Result<Option<Vec<CellReport>>> {
    let scale = opts.scale;
    let plan = reproduce::plan(opts)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args.jobs.unwrap_or(cores).max(1).min(plan.len());
    let threads = args.threads.unwrap_or(cores / jobs).max(1);
    if args.report_only {
        let begun = plan
            .iter()
            .filter(|p| !matches!(status(&args.out.join(&p.dir), &p.config), Ok(Status::Start)))
            .count();
        if begun == 0 {
            bail!(
                "there is nothing to report in {}: none of the {} runs of this selection has begun (run the same command \
                 without --report-only, or name their directory with --out)",
                args.out.display(),
                plan.len()
            );
        }
    } else {
        // The ETA's guess of each run's work: all its strain steps to max_strain
        // (fracnet's porous samples run there; the paper's eps_max is no guide),
        // until a run of its cell finishes; the runs there are already, counted.
        let mut board = Board {
            done: vec![0.0; plan.len()],
            total: plan
                .iter()
                .map(|p| reproduce::md_steps_equivalent(&CELLS[p.cell], &p.config) as f64)
                .collect(),
            cell: plan.iter().map(|p| p.cell).collect(),
            ended: vec![false; plan.len()],
            started: Instant::now(),
            fresh: 0.0,
            logged: None,
        };
        for (k, p) in plan.iter().enumerate() {
            let dir = args.out.join(&p.dir);
            let st = status(&dir, &p.config)?;
            if st != Status::Start {
                let last = fracnet::output::steps::read_rows(&dir)
                    .ok()
                    .and_then(|rows| rows.last().map(|r| r.strain_step));
                board.done[k] = reproduce::step_work(&CELLS[p.cell], &p.config) as f64 * last.unwrap_or(0) as f64;
            }
            if st == Status::Finished {
                board.finish(k);
            }
        }
        let board = Mutex::new(board);
        let queue = Mutex::new((0..plan.len()).collect::<VecDeque<usize>>());
        let failures = Mutex::new(Vec::new());
        eprintln!(
            "reproduce: {} runs ({} cells, {} seeds each with porosity, one intact or quasi-static) at {} scale in {}, {jobs} side by side on {threads} thread(s) each",
            plan.len(),
            CELLS.iter().filter(|c| opts.runs_cell(c.scene)).count(),
            opts.seeds,
            scale.name(),
            args.out.display()
        );
        std::thread::scope(|s| {
            for _ in 0..jobs {
                s.spawn(|| loop {
                    if interrupted() {
                        break;
                    }
                    let Some(k) = queue.lock().expect("no thread panics holding the queue").pop_front() else {
                        break;
                    };
                    if let Err(e) = run_one(&args.out, &plan[k], threads, &board, k, plan.len()) {
                        failures
                            .lock()
                            .expect("no thread panics holding the failures")
                            .push(format!("{}: {e:#}", plan[k].dir.display()));
                    }
                });
            }
        });
        eprintln!();
        let failures = failures.into_inner().expect("no thread panicked");
        if let Some(first) = failures.first() {
            bail!("{} run(s) failed; the first: {first}", failures.len());
        }
        if interrupted() {
            eprintln!(
                "fracnet: reproduce interrupted; every unfinished run has a checkpoint. Go on with the same command."
            );
            return Ok(None);
        }
    }
    let (report, cells) = report(&args.out, opts, &plan)?;
    eprintln!("reproduce: report in {}", report.display());
    Ok(Some(cells))
}

/// Analyses the finished runs of `plan` and writes the report of `opts` into
/// its directory; the report's path and the cells' statistics.
fn report(root: &Path, opts: &Options, plan: &[Planned]) -> Result<(PathBuf, Vec<CellReport>)> {
    let out = root.join(reproduce::variant_dir(opts));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut cells = Vec::new();
    for (k, cell) in CELLS.iter().enumerate().filter(|(_, c)| opts.runs_cell(c.scene)) {
        let mut runs = Vec::new();
        let mut mine: Vec<&Planned> = plan.iter().filter(|p| p.cell == k).collect();
        mine.sort_by_key(|p| p.seed);
        // Every cell has seed 1 in the plan.
        let n = mine[0].config.strain.steps_between;
        let convention = mine[0].config.strain.convention;
        let mut unfinished = Vec::new();
        for p in mine {
            let dir = root.join(&p.dir);
            match status(&dir, &p.config).ok() {
                Some(Status::Finished) => {}
                Some(Status::Resume) => {
                    unfinished.extend(reproduce::read_unfinished(&dir, p.seed, &p.config)?);
                    continue;
                }
                _ => continue,
            }
            // Cavities of 20 triangles and more, as `fracnet analyze` by default.
            let analysis = fracnet::analysis::report::analyze_run(&dir, 20);
            let mut run = reproduce::read_run(&dir, p.seed, &p.config, analysis.as_ref().ok())?;
            if let Err(e) = analysis {
                run.analysis_note = Some(format!("the analysis failed: {e}"));
            }
            runs.push(run);
        }
        // The paper's columns in the convention the cell's scene reads it by.
        let mut report = CellReport::of(&cell.in_convention(convention), n, runs);
        report.convention = convention.name();
        report.unfinished = unfinished;
        cells.push(report);
    }
    // Summed from 0.0: an empty float sum is -0.0, which prints as "-0".
    let wall = cells.iter().fold(0.0, |a, c| a + c.wall_seconds);
    reproduce::write_figures(&out, &cells)?;
    // The figure list names only the figures this report has.
    let scenes: Vec<&str> = cells.iter().map(|c| c.scene).collect();
    let md: String = reproduce::markdown(opts.scale, &cells, wall)
        .lines()
        .filter(|l| {
            let Some(file) = l
                .strip_prefix("- `")
                .and_then(|r| r.split('`').next())
                .filter(|f| f.ends_with(".png"))
            else {
                return true;
            };
            if file.contains("CELL") {
                scenes.iter().any(|s| out.join(file.replace("CELL", s)).is_file())
            } else {
                out.join(file).is_file()
            }
        })
        .map(|l| format!("{l}\n"))
        .collect();
    let p = out.join("report.md");
    std::fs::write(&p, md).with_context(|| format!("cannot write {}", p.display()))?;
    let json = serde_json::json!({
        "scale": opts.scale,
        "seeds": opts.seeds,
        "precision": opts.precision.name(),
        "dt": opts.dt.unwrap_or(0.01),
        "sample_every": opts.sample_every,
        "wall_seconds": wall,
        "claims": reproduce::claims::judge(&cells),
        "cells": cells,
    });
    let p = out.join("report.json");
    fracnet::output::state::write_atomic(&p, (serde_json::to_string_pretty(&json)? + "\n").as_bytes())?;
    Ok((out.join("report.md"), cells))
}

/// MD steps timed per cell to measure a plan's pace.
const PACE_STEPS: u64 = 200;

/// Writes the job plan of `opts` into `dir`: one configuration file and one
/// `fracnet run --continue` line per run (longest first, as the in-process
/// queue), a Slurm job array over the lines, and how to use them.
fn write_plan(dir: &Path, out: &Path, opts: &Options) -> Result<()> {
    let plan = reproduce::plan(opts)?;
    let configs = dir.join("configs");
    std::fs::create_dir_all(&configs).with_context(|| format!("cannot create {}", configs.display()))?;
    std::fs::create_dir_all(dir.join("logs")).with_context(|| format!("cannot create {}/logs", dir.display()))?;
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let exe = abs(&std::env::current_exe().context("cannot find the fracnet executable")?);
    let quote = |p: &Path| super::shell_quote(&p.display().to_string());
    // The pace of each cell's lattice, one thread, in seconds per MD step.
    let mut pace: Vec<Option<f64>> = vec![None; CELLS.len()];
    let mut jobs = String::new();
    let mut hours = Vec::new();
    for p in &plan {
        let seconds_per_step = match pace[p.cell] {
            Some(s) => s,
            None => {
                let mut cfg = p.config.clone();
                cfg.dynamics.threads = 1;
                let mut sim = fracnet::build::simulation(&cfg)?;
                // Warm: the first steps pay for the pages and the caches.
                sim.advance_plain(50);
                let t = Instant::now();
                sim.advance_plain(PACE_STEPS);
                let s = t.elapsed().as_secs_f64() / PACE_STEPS as f64;
                pace[p.cell] = Some(s);
                s
            }
        };
        let md_steps = reproduce::md_steps_equivalent(&CELLS[p.cell], &p.config);
        hours.push(seconds_per_step * md_steps as f64 / 3600.0);
        let name = format!("{}-seed{}.toml", CELLS[p.cell].scene, p.seed);
        let cfg_path = configs.join(&name);
        let mut cfg = p.config.clone();
        cfg.dynamics.threads = 1;
        std::fs::write(&cfg_path, cfg.to_toml()).with_context(|| format!("cannot write {}", cfg_path.display()))?;
        let run_dir = abs(&out.join(&p.dir));
        let log = abs(&dir.join("logs").join(name.replace(".toml", ".log")));
        jobs.push_str(&format!(
            "{} run --config {} --out {} --continue --quiet --threads 1 > {} 2>&1\n",
            quote(&exe),
            quote(&abs(&cfg_path)),
            quote(&run_dir),
            quote(&log)
        ));
    }
    let jobs_path = dir.join("jobs.txt");
    std::fs::write(&jobs_path, &jobs).with_context(|| format!("cannot write {}", jobs_path.display()))?;
    // One time limit for the whole array: the longest run's estimate to
    // max_strain at the measured pace, with room for a slower node (x 1.5),
    // whole minutes, at least 10.
    let longest = hours.iter().copied().fold(0.0, f64::max);
    let minutes = ((longest * 60.0 * 1.5).ceil() as u64).max(10);
    let core_hours: f64 = hours.iter().sum();
    let n = plan.len();
    let sbatch = format!(
        "#!/bin/bash\n\
         # Table 1 of fracnet reproduce ({scale}), {n} runs: a job array over jobs.txt, one line a task.\n\
         # Requeue-safe: a task that finds its run's checkpoint goes on from it; a finished run is left alone.\n\
         #SBATCH --job-name=fracnet-table1\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --time={h}:{m:02}:00\n\
         #SBATCH --requeue\n\
         #SBATCH --signal=TERM@120\n\
         #SBATCH --output={logs}/slurm-%A_%a.out\n\
         line=$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" {jobs})\n\
         exec bash -c \"$line\"\n",
        scale = opts.scale.name(),
        h = minutes / 60,
        m = minutes % 60,
        logs = quote(&abs(&dir.join("logs"))),
        jobs = quote(&abs(&jobs_path)),
    );
    std::fs::write(dir.join("slurm.sbatch"), sbatch)
        .with_context(|| format!("cannot write {}/slurm.sbatch", dir.display()))?;
    let flags = plan_flags(opts);
    let readme = format!(
        "fracnet reproduce plan: {n} runs at {scale} scale, {core_hours:.2} core-hours estimated\n\
         (each run to max_strain at the pace measured when the plan was written: {pace}).\n\n\
         Submit (Slurm):      sbatch {dir}/slurm.sbatch\n\
         Or any machine(s):   xargs -P CORES -I{{}} sh -c {{}} < {dir}/jobs.txt\n\
         Or GNU parallel:     parallel -j CORES < {dir}/jobs.txt\n\n\
         Each line is one run; the lines may run in any order, on any machines that share {out}.\n\
         A line run again goes on from its run's checkpoint (Ctrl-C, SIGTERM, a time limit, a lost node)\n\
         or does nothing if the run has finished. Logs: {dir}/logs/.\n\n\
         Watch or gather, at any moment (the report covers the runs finished so far):\n\
         \x20   fracnet reproduce{flags} --out {out} --report-only\n\
         The same command without --report-only reuses every finished run and runs what is left here.\n\n\
         The fracnet binary of the lines is {exe}: on another machine, put fracnet there\n\
         or edit the path (the same version: its run directories must match this plan's configurations).\n{qs}",
        qs = if plan.iter().any(|p| CELLS[p.cell].is_quasi_static()) {
            "\nThe quasi-static runs' hours are a lower bound: a strain step is counted as the wall clock of the intact\n\
             lattice's steps without breaks; the steps that break bonds, and the porous lattice's, take far longer\n\
             (docs/reproduce.md).\n"
        } else {
            ""
        },
        scale = opts.scale.name(),
        pace = CELLS
            .iter()
            .zip(&pace)
            .filter_map(|(c, p)| p.map(|s| format!("{} {:.3} ms/step", c.scene, 1e3 * s)))
            .collect::<Vec<_>>()
            .join(", "),
        dir = quote(&abs(dir)),
        out = quote(&abs(out)),
        exe = exe.display(),
    );
    std::fs::write(dir.join("README.txt"), readme)
        .with_context(|| format!("cannot write {}/README.txt", dir.display()))?;
    eprintln!(
        "reproduce: a plan of {n} runs in {} ({core_hours:.2} core-hours estimated; the longest {longest:.2} h, array time limit {}:{:02}); nothing run",
        dir.display(),
        minutes / 60,
        minutes % 60
    );
    Ok(())
}

/// The selection flags of `opts` as a command line writes them.
fn plan_flags(opts: &Options) -> String {
    let mut f = format!(" --scale {} --seeds {}", opts.scale.name(), opts.seeds);
    if opts.precision != Precision::F32 {
        f.push_str(&format!(" --precision {}", opts.precision.name()));
    }
    if let Some(dt) = opts.dt {
        f.push_str(&format!(" --dt {dt}"));
    }
    if opts.sample_every != 1 {
        f.push_str(&format!(" --sample-every {}", opts.sample_every));
    }
    if !opts.cells.is_empty() {
        f.push_str(&format!(" --cells {}", opts.cells.join(",")));
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_finished_run_sets_the_guess_of_its_cells_other_runs() {
        // Runs 0 and 1 of one cell, run 2 of another; each guessed at 100 (max_strain).
        let mut b = Board {
            done: vec![40.0, 10.0, 5.0],
            total: vec![100.0; 3],
            cell: vec![0, 0, 1],
            ended: vec![false; 3],
            started: Instant::now(),
            fresh: 0.0,
            logged: None,
        };
        assert_eq!(b.expected(), 300.0);
        b.finish(0);
        // Run 0 is its 40; run 1 is now guessed at 40; run 2 keeps its 100.
        assert_eq!((b.total[1], b.total[2], b.finished()), (40.0, 100.0, 1));
        assert_eq!(b.expected(), 180.0);
        // A run past its guess: a tenth from its end.
        b.done[1] = 50.0;
        assert_eq!(b.expected(), 40.0 + 55.0 + 100.0);
        b.finish(1);
        b.done[2] = 100.0;
        b.finish(2);
        // All finished: the work done is the whole (100%, not 110%).
        assert_eq!(b.expected(), b.done.iter().sum::<f64>());
    }
}
