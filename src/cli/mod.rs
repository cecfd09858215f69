//! The command line: `hoist check`, `simulate`, `sweep`, `merge`,
//! `optimize`, `evaluate`, `run`.
//!
//! Exit codes: 0 ran and every checked criterion passes; 1 ran but a
//! criterion fails (e.g. the midspan amplitude exceeds the threshold);
//! 2 invalid input or an error.

mod check;
mod evaluate;
mod optimize;
mod progress;
mod run;
mod simulate;
pub mod sweep;
mod winder;

use crate::error::{Error, Result};
pub use crate::model::excitation::OrderChoice;
use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// The study `hoist run` uses when none is given.
pub const DEFAULT_STUDY: &str = "studies/p16-reproduction.toml";

/// Lateral vibration of mine-hoist ropes under head-sheave axial wobble.
#[derive(Debug, Parser)]
#[command(
    name = "hoist",
    version,
    about,
    after_help = "Exit codes: 0 ran and every checked criterion passes; 1 ran but a criterion fails (amplitude, rope safety factor, static tension or tension difference); 2 invalid input or an error. `hoist evaluate`: 0 evaluated (feasible or not), 1 the design could not be evaluated (FAIL written), 2 invalid input."
)]
pub struct Cli {
    /// No progress or summary on stderr.
    #[arg(short, long, global = true)]
    pub quiet: bool,
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a study and print the resolved inputs with defaults and derived values.
    Check {
        /// Study file (TOML).
        study: PathBuf,
        /// Print the derived values as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Simulate one hoisting cycle of one case and write its time history.
    Simulate(simulate::Args),
    /// Load sweep, resonance map, amplitude–frequency curve and charts under reports/<study>/.
    Sweep(sweep::Args),
    /// Check that sweep shards cover the whole grid and write the files of an unsharded sweep.
    Merge(sweep::MergeArgs),
    /// Sheave wobble tolerances per order (clarabel) that keep the catenary under the threshold(s) over the operating load range.
    Optimize(optimize::Args),
    /// Evaluate one design for an external driver (Dakota fork interface or JSON): objective and constraint values.
    Evaluate(evaluate::Args),
    /// Run everything the study asks for and write a report under reports/<study>/.
    Run {
        /// Study file (TOML); default: studies/p16-reproduction.toml.
        study: Option<PathBuf>,
        /// Output folder; default: reports/<study name>.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// What a command concluded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Ran; every checked criterion passes (or none was checked).
    Pass,
    /// Ran; at least one criterion fails.
    CriterionFails,
}

impl Outcome {
    /// The process exit code.
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Pass => 0,
            Outcome::CriterionFails => 1,
        }
    }
}

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<Outcome> {
    match cli.command {
        Command::Check { study, json } => check::run(&study, json),
        Command::Simulate(args) => simulate::run(&args, cli.quiet),
        Command::Sweep(args) => sweep::run(&args, cli.quiet),
        Command::Merge(args) => sweep::merge(&args, cli.quiet),
        Command::Optimize(args) => optimize::run(&args, cli.quiet),
        Command::Evaluate(args) => evaluate::run(&args, cli.quiet),
        Command::Run { study, out } => {
            let study = study.unwrap_or_else(|| PathBuf::from(DEFAULT_STUDY));
            run::run(&study, out, cli.quiet)
        }
    }
}

/// Parse a non-negative finite number given on the command line.
pub fn non_negative_arg(option: &str, v: f64) -> Result<f64> {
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
