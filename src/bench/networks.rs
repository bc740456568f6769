//! The rows of networks read from data files (`fracnet bench --networks`,
//! and the end of the full bench): the network kernel and the reference loop
//! on a bench lattice's own data file and on a random network of its strip.

use super::{lattice_config, time_config, BenchRow};
use crate::config::{Config, KernelChoice};
use crate::error::Result;
use crate::integrate::Precision;
use crate::lattice::Network;

/// The rows of `fracnet bench --networks`: the lattice kernel on lattice
/// `name` (f64 and f32, one thread, the CPU's path) beside the network
/// kernel (every precision, one thread and every core) and the reference
/// loop on `name`'s own data file and on a random network of its strip and
/// size ([`DataFile`]).
pub fn networks(name: &str, steps: Option<u64>, repeats: usize) -> Result<Vec<BenchRow>> {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = if cores > 1 { vec![1, cores] } else { vec![1] };
    let mut rows = Vec::new();
    for precision in [Precision::F64, Precision::F32] {
        let mut cfg = lattice_config(name)?;
        cfg.dynamics.kernel = KernelChoice::Lattice;
        cfg.dynamics.threads = 1;
        cfg.dynamics.precision = precision;
        cfg.dynamics.time_tile = 1;
        rows.push(time_config(name, &cfg, steps, repeats)?);
    }
    rows.extend(data_file_rows(name, &threads, steps, repeats)?);
    Ok(rows)
}

/// Lattice `name` read back from its LAMMPS data file (what a user's own
/// network runs on), then a random network of the same strip and size
/// ([`crate::random_network`]): the network kernel in every precision on
/// each thread count of `threads`, and the reference loop.
pub(super) fn data_file_rows(
    name: &str,
    threads: &[usize],
    steps: Option<u64>,
    repeats: usize,
) -> Result<Vec<BenchRow>> {
    let mut rows = data_rows(&DataFile::of_lattice(name)?, threads, steps, repeats)?;
    rows.extend(data_rows(&DataFile::random_like(name)?, threads, steps, repeats)?);
    Ok(rows)
}

/// The rows of one data file.
fn data_rows(file: &DataFile, threads: &[usize], steps: Option<u64>, repeats: usize) -> Result<Vec<BenchRow>> {
    let mut cases = Vec::new();
    for precision in [Precision::F64, Precision::Mixed, Precision::F32] {
        for &t in threads {
            cases.push((KernelChoice::Network, t, precision));
        }
    }
    cases.push((KernelChoice::Reference, 1, Precision::F64));
    let mut rows = Vec::new();
    for (kernel, threads, precision) in cases {
        let mut cfg = file.config.clone();
        cfg.dynamics.kernel = kernel;
        cfg.dynamics.threads = threads;
        cfg.dynamics.precision = precision;
        rows.push(time_config(&file.label, &cfg, steps, repeats)?);
    }
    Ok(rows)
}

/// The random network of `cfg`'s strip, as many points as its sites, its notch, seed 1.
pub(super) fn random_strip(cfg: &Config) -> Result<Network> {
    let l = &cfg.lattice;
    crate::random_network::RandomStrip {
        nx: l.nx,
        ny: l.ny,
        notch: l.notch,
        seed: 1,
    }
    .build()
}

/// A bench lattice written to a LAMMPS data file, and the configuration
/// that runs it from there (the file holds the porosity and the notch).
pub struct DataFile {
    /// The row label: `paper.data`.
    pub label: String,
    /// The bench configuration with `lattice.file` naming the file.
    pub config: Config,
    _dir: tempfile::TempDir,
}

impl DataFile {
    /// Lattice `name`'s network in a data file in a temporary directory.
    pub fn of_lattice(name: &str) -> Result<DataFile> {
        let cfg = lattice_config(name)?;
        let net = crate::build::network(&cfg)?;
        Self::of_network(name, cfg, &net)
    }

    /// A random network in the strip of lattice `name`, as many points as
    /// its sites, its notch, seed 1 (`random-NAME.data`).
    pub fn random_like(name: &str) -> Result<DataFile> {
        let cfg = lattice_config(name)?;
        let net = random_strip(&cfg)?;
        Self::of_network(&format!("random-{name}"), cfg, &net)
    }

    /// `net` in a data file `NAME.data`, run as `cfg` runs its lattice.
    fn of_network(name: &str, mut cfg: Config, net: &Network) -> Result<DataFile> {
        let dir = tempfile::tempdir().map_err(|e| crate::error::Error::io(std::env::temp_dir(), e))?;
        let path = dir.path().join(format!("{name}.data"));
        crate::lammps::data::write(
            &path,
            net,
            &crate::integrate::State::at_rest(net.atoms()),
            "fracnet bench",
        )?;
        cfg.lattice.file = Some(path);
        cfg.lattice.porosity = 0.0;
        Ok(DataFile {
            label: format!("{name}.data"),
            config: cfg,
            _dir: dir,
        })
    }
}
