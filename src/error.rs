//! The crate-wide error type.
//!
//! `Err` is for bad input, I/O and numerical failure of a simulation; design
//! outcomes ("amplitude above threshold") are values in results, not errors.

use std::path::PathBuf;

/// Every error the engine reports. Messages name the file, the field, the
/// value and what is allowed, so a person can fix the input without reading
/// code.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },

    /// The study file is not valid TOML or does not match the schema
    /// (unknown key, wrong type, missing field). The TOML message carries
    /// the line, column and key.
    #[error("{path}: {message}")]
    Parse {
        /// The file that could not be parsed.
        path: PathBuf,
        /// The parser's message (for TOML with the line, column and key).
        message: String,
    },

    /// A field has a value outside what the model allows.
    #[error("{path}: {field} = {value}: {allowed}")]
    Invalid {
        /// The file holding the value (usually the study file).
        path: PathBuf,
        /// The field concerned, usually its dotted key (e.g. `design.tolerance_mm`).
        field: String,
        /// The value given, as text.
        value: String,
        /// What the model allows, in words.
        allowed: String,
    },

    /// The simulation of one case failed numerically (at `time_s` when
    /// known), or a search could not evaluate a case.
    #[error("{}", simulation_message(*time_s, reason))]
    Simulation {
        /// Simulation time t of the failure [s]; None when not known or not tied to an instant.
        time_s: Option<f64>,
        /// What failed, in words, with the case it concerns where known.
        reason: String,
    },

    /// A chart could not be drawn or encoded.
    #[error("chart {name}: {reason}")]
    Chart {
        /// The step that failed (`drawing` or `PNG encoding`), after the chart's file stem when known.
        name: String,
        /// The drawing backend's or the PNG encoder's message.
        reason: String,
    },

    /// A command-line value is outside what is allowed.
    #[error("{option} = {value}: {allowed}")]
    Usage {
        /// The command-line option or argument, e.g. `--threads`.
        option: String,
        /// The value given, as text.
        value: String,
        /// What is allowed, in words.
        allowed: String,
    },
}

fn simulation_message(time_s: Option<f64>, reason: &str) -> String {
    match time_s {
        Some(t) if t.is_finite() => format!("simulation failed at t = {t:.6} s: {reason}"),
        _ => format!("simulation failed: {reason}"),
    }
}

/// A command-line (or override) value that must be a finite number ≥ 0.
pub fn non_negative_option(option: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::Usage {
            option: option.into(),
            value: v.to_string(),
            allowed: "must be a finite number ≥ 0".into(),
        })
    }
}

/// Result with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Wrap an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
