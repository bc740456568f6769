//! Typed errors of the physics. Each one reads as a sentence that names what
//! is wrong and, where it helps, how to fix it.

/// What can go wrong in building or running a strain test.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A parameter outside its allowed range (named by its configuration key).
    #[error("invalid value for `{key}`: {value} ({reason})")]
    InvalidValue { key: String, value: String, reason: String },
    /// An analysis of the rows that cannot be carried out on them.
    #[error("{0}")]
    Analysis(String),
    /// The dynamics produced numbers that are not physics (infinite or NaN).
    #[error("the dynamics blew up by MD step {md_step}: {what}; no result is reported (a smaller dynamics.dt, below 2/omega_max, keeps leap-frog stable)")]
    BlowUp { md_step: u64, what: String },
}

impl Error {
    /// Shorthand for [`Error::InvalidValue`].
    pub fn invalid(key: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        Error::InvalidValue {
            key: key.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }
}

/// The result type of the physics.
pub type Result<T> = std::result::Result<T, Error>;
