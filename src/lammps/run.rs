//! Running LAMMPS on a generated deck and reading what it wrote.

use crate::error::{Error, Result};

/// Returns early with an [`Error::Lammps`] built like `format!`.
macro_rules! bail {
    ($($arg:tt)*) => {
        return Err(Error::Lammps(format!($($arg)*)))
    };
}
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// How to start LAMMPS.
#[derive(Clone, Debug)]
pub struct Lammps {
    /// The `lmp` executable.
    pub bin: PathBuf,
}

/// One line of the deck's per-strain-step output (totals).
#[derive(Clone, Debug, PartialEq)]
pub struct LammpsRow {
    /// Strain step, from 1.
    pub strain_step: usize,
    /// MD step.
    pub md_step: u64,
    /// Strain.
    pub strain: f64,
    /// Total y force on the top clamps (`f_hold_top[2]`).
    pub top_force: f64,
    /// Total y force on the bottom clamps.
    pub bottom_force: f64,
    /// Total kinetic energy (`compute ke`, `thermo_modify norm no`).
    pub kinetic_energy: f64,
    /// Bonds broken so far (`f_breaking[2]`).
    pub broken_total: usize,
    /// Kinetic energy averaged over the window (`fix ave/time`).
    pub kinetic_energy_mean: f64,
    /// Top clamp force averaged over the window.
    pub top_force_mean: f64,
    /// Bottom clamp force averaged over the window.
    pub bottom_force_mean: f64,
}

/// A finished LAMMPS run.
#[derive(Clone, Debug)]
pub struct LammpsRun {
    /// The rows.
    pub rows: Vec<LammpsRow>,
    /// Sum of LAMMPS's "Loop time" over the runs (seconds of MD, no setup).
    pub loop_seconds: f64,
    /// MD steps counted in those loops.
    pub loop_steps: u64,
    /// Wall time of the whole process.
    pub wall_seconds: f64,
}

/// Positions of one dump frame, indexed by LAMMPS id - 1.
#[derive(Clone, Debug)]
pub struct Frame {
    /// MD step.
    pub step: u64,
    /// x by id - 1.
    pub x: Vec<f64>,
    /// y by id - 1.
    pub y: Vec<f64>,
}

impl Lammps {
    /// `LAMMPS_BIN`, else `lmp` on the PATH.
    pub fn find() -> Result<Lammps> {
        if let Some(bin) = std::env::var_os("LAMMPS_BIN") {
            let bin = PathBuf::from(bin);
            if !bin.is_file() {
                bail!(
                    "LAMMPS_BIN={} is not a file; point it at the lmp executable",
                    bin.display()
                );
            }
            return Ok(Lammps { bin });
        }
        let path = std::env::var_os("PATH").unwrap_or_default();
        for dir in std::env::split_paths(&path) {
            let p = dir.join("lmp");
            if p.is_file() {
                return Ok(Lammps { bin: p });
            }
        }
        bail!("LAMMPS (lmp) is not installed: install the Debian package `lammps` (apt-get install lammps) or set LAMMPS_BIN to the lmp executable")
    }

    /// Runs `in.fracnet` in `dir`, on `ranks` MPI ranks (1: no mpirun), and
    /// reads its output, which must hold `expected_rows` strain steps.
    pub fn run(&self, dir: &Path, ranks: usize, expected_rows: usize) -> Result<LammpsRun> {
        let mut cmd = if ranks > 1 {
            let mut c = Command::new("mpirun");
            c.args(["--oversubscribe", "-np", &ranks.to_string()]).arg(&self.bin);
            // Open MPI refuses root without these; harmless otherwise.
            c.env("OMPI_ALLOW_RUN_AS_ROOT", "1")
                .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1");
            c
        } else {
            Command::new(&self.bin)
        };
        cmd.args(["-in", "in.fracnet", "-log", "lammps.log", "-screen", "none"])
            .current_dir(dir);
        let t = Instant::now();
        let out = cmd
            .output()
            .map_err(|e| Error::Lammps(format!("cannot start {} in {}: {e}", self.bin.display(), dir.display())))?;
        let wall_seconds = t.elapsed().as_secs_f64();
        let log_path = dir.join("lammps.log");
        let log = std::fs::read_to_string(&log_path).unwrap_or_default();
        let lammps_error = || {
            log.lines()
                .chain(String::from_utf8_lossy(&out.stderr).lines())
                .find(|l| l.contains("ERROR"))
                .map(str::to_string)
        };
        if !out.status.success() {
            match lammps_error() {
                Some(e) => bail!("LAMMPS failed in {}: {e} (see {})", dir.display(), log_path.display()),
                None => bail!(
                    "LAMMPS exited with {} in {} and no ERROR line (see {})",
                    out.status,
                    dir.display(),
                    log_path.display()
                ),
            }
        }
        let steps = dir.join("steps.txt");
        let rows = read_steps(&steps)?;
        if rows.len() != expected_rows {
            bail!(
                "{} holds {} strain steps, {} expected: LAMMPS stopped early{}",
                steps.display(),
                rows.len(),
                expected_rows,
                lammps_error().map(|e| format!(" ({e})")).unwrap_or_default()
            );
        }
        let (mut loop_seconds, mut loop_steps) = (0.0, 0);
        for l in log.lines() {
            // "Loop time of 0.00453531 on 1 procs for 500 steps with 326 atoms"
            if let Some(rest) = l.strip_prefix("Loop time of ") {
                let w: Vec<&str> = rest.split_whitespace().collect();
                if let (Some(t), Some(n)) = (
                    w.first().and_then(|s| s.parse::<f64>().ok()),
                    w.get(5).and_then(|s| s.parse::<u64>().ok()),
                ) {
                    loop_seconds += t;
                    loop_steps += n;
                }
            }
        }
        Ok(LammpsRun {
            rows,
            loop_seconds,
            loop_steps,
            wall_seconds,
        })
    }
}

/// Reads the deck's `steps.txt`.
pub fn read_steps(path: &Path) -> Result<Vec<LammpsRow>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Lammps(format!("LAMMPS wrote no {} ({e})", path.display())))?;
    let mut rows = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let w: Vec<&str> = line.split_whitespace().collect();
        let bad = || Error::Parse {
            path: path.to_path_buf(),
            line: k + 1,
            message: format!("expected 10 numbers, found `{line}`"),
        };
        if w.len() != 10 {
            return Err(bad());
        }
        let f = |i: usize| w[i].parse::<f64>().map_err(|_| bad());
        rows.push(LammpsRow {
            strain_step: f(0)? as usize,
            md_step: f(1)? as u64,
            strain: f(2)?,
            top_force: f(3)?,
            bottom_force: f(4)?,
            kinetic_energy: f(5)?,
            broken_total: f(6)? as usize,
            kinetic_energy_mean: f(7)?,
            top_force_mean: f(8)?,
            bottom_force_mean: f(9)?,
        });
    }
    Ok(rows)
}

/// Reads a `dump custom ... id x y` file sorted by id.
pub fn read_dump(path: &Path) -> Result<Vec<Frame>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| Error::Lammps(format!("LAMMPS wrote no {} ({e})", path.display())))?;
    let mut frames = Vec::new();
    let mut lines = text.lines().enumerate();
    while let Some((_, l)) = lines.next() {
        if !l.starts_with("ITEM: TIMESTEP") {
            continue;
        }
        let bad = |k: usize| Error::Parse {
            path: path.to_path_buf(),
            line: k + 1,
            message: "malformed dump".into(),
        };
        let (k, s) = lines.next().ok_or_else(|| bad(0))?;
        let step: u64 = s.trim().parse().map_err(|_| bad(k))?;
        lines.next();
        let (k, s) = lines.next().ok_or_else(|| bad(k))?;
        let n: usize = s.trim().parse().map_err(|_| bad(k))?;
        for _ in 0..5 {
            lines.next();
        }
        let (mut x, mut y) = (vec![f64::NAN; n], vec![f64::NAN; n]);
        for _ in 0..n {
            let (k, s) = lines.next().ok_or_else(|| bad(0))?;
            let w: Vec<&str> = s.split_whitespace().collect();
            let id: usize = w.first().and_then(|v| v.parse().ok()).ok_or_else(|| bad(k))?;
            if id == 0 || id > n || w.len() < 3 {
                return Err(bad(k));
            }
            x[id - 1] = w[1].parse().map_err(|_| bad(k))?;
            y[id - 1] = w[2].parse().map_err(|_| bad(k))?;
        }
        frames.push(Frame { step, x, y });
    }
    Ok(frames)
}
