//! The harness's error: a library error, or what only a harness meets — a
//! malformed scene file, an I/O failure, a plot that cannot be drawn.

use std::path::PathBuf;

/// Everything that can go wrong in a scene run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An error of the numerics library (parameters, domains, non-finite
    /// values, convergence).
    #[error(transparent)]
    Lib(#[from] ipmc3d::Error),
    /// A scene file is malformed or out of range.
    #[error("{}: at `{key}`: {message}", file.display())]
    Scene {
        /// The scene file.
        file: PathBuf,
        /// JSON path of the offending key ("" for the whole file).
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// An I/O failure with the path it concerns.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A plot could not be drawn.
    #[error("plot {file}: {message}")]
    Plot {
        /// Output file name.
        file: String,
        /// The backend's message.
        message: String,
    },
}

/// Harness-wide result alias.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Shorthand for the library's [`ipmc3d::Error::InvalidParameter`].
    pub fn invalid(name: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        Error::Lib(ipmc3d::Error::invalid(name, value, allowed))
    }

    /// Shorthand for a [`ipmc3d::Error::NonFinite`].
    pub fn non_finite(stage: &str, quantity: &str, value: f64) -> Self {
        Error::Lib(ipmc3d::Error::NonFinite {
            stage: stage.to_string(),
            quantity: quantity.to_string(),
            value,
        })
    }
}

/// Returns `value` if finite, else a non-finite error naming stage and quantity.
pub fn finite(stage: &str, quantity: &str, value: f64) -> Result<f64> {
    Ok(ipmc3d::error::finite(stage, quantity, value)?)
}

/// Builds a [`Error::Scene`]: `key` of `file` is wrong, `message` says how
/// and what is allowed.
pub fn scene_error(
    file: &std::path::Path,
    key: impl Into<String>,
    message: impl Into<String>,
) -> Error {
    Error::Scene {
        file: file.to_path_buf(),
        key: key.into(),
        message: message.into(),
    }
}
