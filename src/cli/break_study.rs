//! `fracnet break-study`: where the paper's lattice breaks under each
//! candidate loading (`docs/break_study.md`).

use super::shell_quote;
use anyhow::{bail, Context, Result};
use fracnet::break_study::{self, Candidate, RunMetrics, CANDIDATES};
use fracnet::config::Config;
use fracnet::output::status::{run_status, RunStatus as Status};
use fracnet::reproduce::Cell;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// Arguments of `fracnet break-study`.
#[derive(clap::Args, Debug)]
pub struct BreakStudyArgs {
    /// Candidates, comma-separated (default: all; `--list` names them).
    #[arg(long, value_delimiter = ',')]
    pub candidates: Vec<String>,
    /// Porosities c, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.3,0")]
    pub porosity: Vec<f64>,
    /// The cold N too (N dt = 10 000: 250 000 steps at dt 0.04), beside the hot one.
    #[arg(long)]
    pub cold: bool,
    /// Study directory: `runs/` (one `fracnet run` directory a run), `report.md`, `report.json`, `maps/`.
    #[arg(long, default_value = "runs/break-study")]
    pub out: PathBuf,
    /// Runs side by side.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Write `jobs.txt` (one `fracnet run` a line, for the runs not finished) and run nothing.
    #[arg(long)]
    pub plan: bool,
    /// Run nothing: the report from the runs finished so far.
    #[arg(long)]
    pub report_only: bool,
    /// List the candidates and exit.
    #[arg(long)]
    pub list: bool,
}

/// What every run of the study shares: the paper scene at the fastest
/// settings the cost-against-error study admits, f32, one thread, to a
/// strain every candidate's sample fails by.
const BASE: [&str; 7] = [
    "dynamics.dt=0.04",
    "strain.sample_every=10",
    "dynamics.precision=f32",
    "dynamics.threads=1",
    "strain.max_strain=0.12",
    "output.checkpoint_minutes=5",
    "output.snapshot_every=0",
];
const DT: f64 = 0.04;

/// One run of the study.
struct Planned {
    cand: &'static Candidate,
    dir: PathBuf,
    config: Config,
}

fn plan(a: &BreakStudyArgs) -> Result<Vec<Planned>> {
    let cands: Vec<&'static Candidate> = if a.candidates.is_empty() {
        CANDIDATES.iter().collect()
    } else {
        a.candidates
            .iter()
            .map(|n| break_study::candidate(n))
            .collect::<fracnet::error::Result<_>>()?
    };
    let mut ns = vec![("", 25_000u64)];
    if a.cold {
        ns.push(("-cold", 250_000));
    }
    let mut out = Vec::new();
    for &(suffix, n) in &ns {
        for &c in &a.porosity {
            for &cand in &cands {
                let mut sets: Vec<String> = BASE.iter().map(|s| s.to_string()).collect();
                sets.push(format!("strain.steps_between={n}"));
                sets.push(format!("lattice.porosity={c}"));
                sets.extend(cand.sets.iter().map(|s| s.to_string()));
                sets.push(format!("strain.convention={}", cand.convention.name()));
                // The paper lattice with the defaults' loading; each candidate sets its own.
                let base = Config {
                    name: "paper".into(),
                    ..Config::default()
                };
                let mut config = fracnet::config::apply_overrides(&base, &sets)?;
                if c == 0.0 {
                    // No porosity: how it would be read changes nothing.
                    config.lattice.porosity_kind = Default::default();
                    config.lattice.pore_radius = Config::default().lattice.pore_radius;
                }
                // A candidate whose run of this cell is another's (the same
                // physics: the intact runs of the porosity readings) shares it.
                let shared = out
                    .iter()
                    .find(|p: &&Planned| fracnet::reproduce::same_run(&p.config, &config))
                    .map(|p| p.dir.clone());
                let dir = shared.unwrap_or_else(|| a.out.join("runs").join(format!("{}-c{c}{suffix}", cand.name)));
                out.push(Planned { cand, dir, config });
            }
        }
    }
    Ok(out)
}

/// Where a planned run stands.
fn status(p: &Planned) -> Result<Status> {
    Ok(run_status(&p.dir, &p.config)?)
}

/// The `fracnet run` arguments of a planned run in its state.
fn run_args(p: &Planned, st: &Status) -> Vec<String> {
    match st {
        Status::Resume => vec![
            "run".into(),
            "--resume".into(),
            p.dir.display().to_string(),
            "--quiet".into(),
        ],
        _ => vec![
            "run".into(),
            "--config".into(),
            beside(&p.dir, "toml").display().to_string(),
            "--out".into(),
            p.dir.display().to_string(),
            "--force".into(),
            "--quiet".into(),
        ],
    }
}

/// `DIR.ext` beside a run directory (its name holds a dot: `c0.3`, so no
/// `with_extension`).
fn beside(dir: &Path, ext: &str) -> PathBuf {
    PathBuf::from(format!("{}.{ext}", dir.display()))
}

pub fn run(a: BreakStudyArgs) -> Result<ExitCode> {
    if a.list {
        for c in &CANDIDATES {
            println!("{:<13} {:<10} {}", c.name, c.convention.name(), c.why);
        }
        return Ok(ExitCode::SUCCESS);
    }
    if a.jobs == 0 {
        bail!("--jobs must be at least 1");
    }
    let planned = plan(&a)?;
    std::fs::create_dir_all(a.out.join("runs")).with_context(|| format!("cannot create {}", a.out.display()))?;
    let exe = std::env::current_exe().context("cannot find the fracnet executable")?;
    let mut todo = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for p in &planned {
        if !seen.insert(p.dir.clone()) {
            continue;
        }
        let st = status(p)?;
        if !matches!(st, Status::Finished) {
            // Each run's configuration beside its directory, for its command line.
            let file = beside(&p.dir, "toml");
            std::fs::write(&file, p.config.to_toml()).with_context(|| format!("cannot write {}", file.display()))?;
            todo.push((p, run_args(p, &st)));
        }
    }
    if a.plan {
        let mut text = String::new();
        for (p, args) in &todo {
            let _ = write!(text, "{}", shell_quote(&exe.display().to_string()));
            for s in args {
                let _ = write!(text, " {}", shell_quote(s));
            }
            let _ = writeln!(text, " > {}.log 2>&1", shell_quote(&p.dir.display().to_string()));
        }
        let path = a.out.join("jobs.txt");
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!(
            "break-study: {} of {} runs to do, one a line in {} (e.g. `xargs -P 2 -I{{}} sh -c {{}} < {}`)",
            todo.len(),
            planned.len(),
            path.display(),
            path.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    if !a.report_only && !todo.is_empty() {
        let queue = std::sync::Mutex::new(todo.iter());
        let failures = std::sync::Mutex::new(Vec::new());
        std::thread::scope(|s| {
            for _ in 0..a.jobs.min(todo.len()) {
                s.spawn(|| loop {
                    let next = queue.lock().expect("no thread panicked").next();
                    let Some((p, args)) = next else { break };
                    eprintln!("break-study: {} ...", p.dir.display());
                    let log = beside(&p.dir, "log");
                    let ok = std::fs::File::create(&log).ok().and_then(|f| {
                        let f2 = f.try_clone().ok()?;
                        Command::new(&exe).args(args).stdout(f).stderr(f2).status().ok()
                    });
                    match ok {
                        Some(st) if st.success() => eprintln!("break-study: {} done", p.dir.display()),
                        _ => failures.lock().expect("no thread panicked").push(format!(
                            "{} (see {})",
                            p.dir.display(),
                            log.display()
                        )),
                    }
                });
            }
        });
        let failures = failures.into_inner().expect("no thread panicked");
        if let Some(first) = failures.first() {
            eprintln!("break-study: {} run(s) failed; the first: {first}", failures.len());
        }
    }
    report(&a.out, &planned)?;
    Ok(ExitCode::SUCCESS)
}

fn pct(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{:.1}%", 100.0 * x)
    }
}

fn report(out: &Path, planned: &[Planned]) -> Result<()> {
    let maps = out.join("maps");
    std::fs::create_dir_all(&maps).with_context(|| format!("cannot create {}", maps.display()))?;
    let mut rows: Vec<(&Planned, RunMetrics, &'static Cell)> = Vec::new();
    let mut missing = Vec::new();
    for p in planned {
        let lat = p.config.lattice.triangular();
        match break_study::measure(&p.dir, &lat, p.config.lattice.notch) {
            Ok(m) => {
                let Some(cell) = break_study::cell_of(&m, DT) else {
                    bail!("{}: N = {} at dt {DT} is no cell of Table 1", p.dir.display(), m.n);
                };
                let png = maps.join(format!(
                    "{}.png",
                    p.dir.file_name().unwrap_or_default().to_string_lossy()
                ));
                if !png.exists() {
                    if let Ok(snap) = fracnet::output::state::read(&p.dir.join("final.state")) {
                        let title = format!("{}: final state, strain {:.5}", p.dir.display(), snap.strain);
                        fracnet::render::damage_figure(&snap, 1024, &title).write_png(&png)?;
                    }
                }
                rows.push((p, m, cell));
            }
            Err(_) => missing.push(p.dir.display().to_string()),
        }
    }
    let mut md = String::from(
        "# Where the sample breaks: the loading study\n\n\
         Written by `fracnet break-study` from the run directories under `runs/`. \
         Full lattice (1024 x 201, notch 50), seed 1, f32, dt 0.04, `strain.sample_every = 10`, max_strain 0.12. \
         Strains and stresses in fracnet's units (separation over H, both clamps' reactions summed); \
         the paper's numbers converted by each candidate's convention.\n\n\
         The rule, fixed before the runs: (a) in every run at most 5% of all broken bonds and of the first tenth at the clamps \
         (a clamp row or the row next to it; with grips, a clamp row, its grip rows or the row next to them), and failed before twice the paper's eps_max; \
         (b) among those, the smallest distance: the mean of |ln(fracnet / paper)| over eps at sigma_max, sigma_max and \
         eps_max of every run and one stiffness per porosity.\n\n",
    );
    md.push_str(
        "| run | convention | at clamps (all / first tenth) | first tenth to notch tip | stop | eps at sigma_max | sigma_max | eps_max | broken | stiffness | T* mean / before the first break / max | paper eps at sigma_max / sigma_max / eps_max |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    // A run that two candidates share (the pores' readings and bond dilution
    // are one lattice at c = 0) is one line.
    let mut listed = std::collections::HashSet::new();
    for (p, m, cell) in rows.iter().filter(|(p, _, _)| listed.insert(p.dir.clone())) {
        let paper = cell.in_convention(p.cand.convention);
        let v = |x: Option<fracnet::reproduce::PaperValue>| x.map_or("-".into(), |p| format!("{:.4}", p.value));
        let _ = writeln!(
            md,
            "| {} | {} | {} / {} | {:.1} | {} at {:.4} | {:.4} | {:.4} | {:.4} | {:.0} | {:.3} | {:.1} / {:.1} / {:.0} | {} / {} / {} |",
            p.dir.file_name().unwrap_or_default().to_string_lossy(),
            p.cand.convention.name(),
            pct(m.sites.clamp_share()),
            pct(m.sites.first_clamp_share()),
            m.first_tenth_notch_distance,
            if m.failed { &m.stop_reason } else { "not failed" },
            m.eps_max,
            m.eps_at_sigma_max,
            m.sigma_max,
            m.eps_max,
            m.broken_bonds,
            m.stiffness,
            m.t_star[0],
            m.t_star[1],
            m.t_star[2],
            v(paper.eps_at_sigma_max),
            v(paper.sigma_max),
            v(paper.eps_max),
        );
    }
    md.push_str("\n## Scores\n\n| candidate | convention | runs | rule (a) | distance (b) | distance read the other way |\n|---|---|---|---|---|---|\n");
    let mut json = Vec::new();
    let mut best: Option<(&str, f64)> = None;
    let mut closest: Option<(&str, f64)> = None;
    for cand in CANDIDATES.iter() {
        let mine: Vec<&(&Planned, RunMetrics, &Cell)> =
            rows.iter().filter(|(p, _, _)| std::ptr::eq(p.cand, cand)).collect();
        let wanted = planned.iter().filter(|p| std::ptr::eq(p.cand, cand)).count();
        if mine.is_empty() {
            continue;
        }
        // Rule (a) speaks of every cell: a candidate with runs to go is not scored yet.
        let complete = mine.len() == wanted;
        let conv = cand.convention;
        let other = match conv {
            fracnet::protocol::Convention::Separation => fracnet::protocol::Convention::PerClamp,
            fracnet::protocol::Convention::PerClamp => fracnet::protocol::Convention::Separation,
        };
        let runs: Vec<(&RunMetrics, &Cell)> = mine.iter().map(|(_, m, c)| (m, *c)).collect();
        let verdicts: Vec<std::result::Result<(), String>> =
            mine.iter().map(|(_, m, c)| break_study::passes(m, c, conv)).collect();
        let rule_a = complete && verdicts.iter().all(|v| v.is_ok());
        let d = break_study::distance(&runs, conv);
        let d_other = break_study::distance(&runs, other);
        let why: Vec<String> = mine
            .iter()
            .zip(&verdicts)
            .filter_map(|((p, _, _), v)| {
                v.as_ref()
                    .err()
                    .map(|e| format!("{}: {e}", p.dir.file_name().unwrap_or_default().to_string_lossy()))
            })
            .collect();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {:.3} | {:.3} |",
            cand.name,
            conv.name(),
            mine.len(),
            if rule_a {
                "passes".to_string()
            } else if why.is_empty() {
                format!("{} of {wanted} runs finished", mine.len())
            } else {
                format!("fails: {}", why.join("; "))
            },
            d,
            d_other
        );
        if rule_a && best.is_none_or(|(_, b)| d < b) {
            best = Some((cand.name, d));
        }
        if complete && closest.is_none_or(|(_, b)| d < b) {
            closest = Some((cand.name, d));
        }
        json.push(serde_json::json!({
            "candidate": cand.name,
            "convention": conv.name(),
            "runs": mine.iter().map(|(p, m, _)| serde_json::json!({"dir": p.dir, "metrics": m})).collect::<Vec<_>>(),
            "rule_a": rule_a,
            "rule_a_failures": why,
            "distance": d,
            "distance_other_convention": d_other,
        }));
    }
    let _ = writeln!(
        md,
        "\n{}\n",
        match (best, closest) {
            (Some((n, d)), _) => format!("**Chosen by the rule: `{n}`** (distance {d:.3})."),
            (None, Some((n, d))) => format!("No candidate meets rule (a); the closest is `{n}` (distance {d:.3})."),
            _ => "No run has finished yet.".into(),
        }
    );
    if !missing.is_empty() {
        let _ = writeln!(md, "Not finished yet: {}.\n", missing.join(", "));
    }
    // The T* -> 0 reference of the notch: Griffith's estimate. The
    // quasi-static runs are rows of Table 1 (`fracnet reproduce`, scenes
    // `paper-quasi-static` and `paper-intact-quasi-static`).
    md.push_str("\n## The T* -> 0 reference\n\nThe quasi-static runs of the chosen loading are the rows `paper-quasi-static` and `paper-intact-quasi-static` of `fracnet reproduce`.\n\n| c | Griffith (long edge crack, fixed grips, the bond-dilution runs' mean stiffness): eps_c / stress_sum |\n|---|---|\n");
    let mut cs: Vec<f64> = rows.iter().map(|(_, m, _)| m.c).collect();
    cs.sort_by(f64::total_cmp);
    cs.dedup();
    for c in cs {
        // Random bond dilution's runs only: the pores' readings are stiffer.
        let bonds = |p: &Planned| p.config.lattice.porosity_kind == fracnet::lattice::porosity::PorosityKind::Bonds;
        let k = fracnet::statistics::Summary::of(
            rows.iter()
                .filter(|(p, m, _)| m.c == c && bonds(p))
                .map(|(_, m, _)| m.stiffness),
        )
        .mean;
        let (eps, sigma) = break_study::griffith_strip(200.0, c, k, 1.0, 1.1);
        let _ = writeln!(md, "| {c} | {eps:.4} / {sigma:.4} (stiffness {k:.3}) |");
    }
    md.push_str("\nDamage maps of the final states: `maps/RUN.png`.\n");
    std::fs::write(out.join("report.md"), &md).with_context(|| format!("cannot write {}", out.display()))?;
    let text = serde_json::to_string_pretty(&json).expect("numbers serialise");
    std::fs::write(out.join("report.json"), text)?;
    eprintln!(
        "break-study: {} runs measured; report in {}",
        rows.len(),
        out.join("report.md").display()
    );
    Ok(())
}
