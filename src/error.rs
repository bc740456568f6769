//! Typed errors of the library. Each one reads as a sentence that names what
//! is wrong and, where it helps, how to fix it.

use std::path::PathBuf;

/// Everything that can go wrong when a user's input is turned into a run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// What the physics refuses or meets (a value outside its range, named
    /// by its configuration key; dynamics that blew up), as it says it.
    #[error(transparent)]
    Core(#[from] fracnet_core::Error),
    /// A configuration file or `--set` override that does not parse.
    #[error("cannot read the configuration {origin}: {message}")]
    Config { origin: String, message: String },
    /// A scene name that is not built in.
    #[error("unknown scene `{0}` (run `fracnet scenes` for the list, or pass --config FILE)")]
    UnknownScene(String),
    /// A malformed input file (lattice, profile, contour, state), with its line.
    #[error("{path}:{line}: {message}")]
    Parse {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// A file or directory that cannot be read or written. (The I/O error
    /// is part of the message, not a separate cause, so that an error chain
    /// prints it once.)
    #[error("{path}: {cause}")]
    Io { path: PathBuf, cause: std::io::Error },
    /// A run directory that holds a run of another configuration.
    #[error("{0} holds a run of another configuration (an older fracnet, or other options): move it away or choose another --out")]
    OtherRun(PathBuf),
    /// A directory to go on with that holds files but no `config.toml`.
    #[error("{0} holds files but no config.toml: it is not a run directory; move it away or choose another --out")]
    NotARun(PathBuf),
    /// An output directory that already holds a run.
    #[error("{0} already exists and is not empty; pass --force to overwrite it or choose another --out")]
    OutputExists(PathBuf),
    /// LAMMPS missing, failing, or writing less than expected.
    #[error("{0}")]
    Lammps(String),
    /// An analysis that cannot be carried out on the data it was given.
    #[error("{0}")]
    Analysis(String),
}

impl Error {
    /// A configuration value outside its allowed range (the physics' own
    /// [`InvalidValue`](fracnet_core::Error::InvalidValue), one message for both).
    pub fn invalid(key: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        Error::Core(fracnet_core::Error::invalid(key, value, reason))
    }

    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            cause: source,
        }
    }
}

impl From<fracnet_analysis::Error> for Error {
    fn from(e: fracnet_analysis::Error) -> Self {
        match e {
            fracnet_analysis::Error::Analysis(m) => Error::Analysis(m),
        }
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;
