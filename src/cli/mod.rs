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

use clap::{Parser, Subcommand};
pub use hoist::analysis::Outcome;
use hoist::analysis::{Status, Verdict};
use hoist::error::Result;
pub use hoist::model::excitation::OrderChoice;
use std::path::PathBuf;

/// The study `hoist run` uses when none is given.
pub const DEFAULT_STUDY: &str = "studies/p16-reproduction.toml";

/// Lateral vibration of mine-hoist ropes under head-sheave axial wobble.
#[derive(Debug, Parser)]
#[command(
    name = "hoist",
    version,
    about,
    after_help = "Exit codes: 0 ran and every checked criterion passes; 1 ran but a criterion fails (amplitude or a case that could not be simulated, convergence, rope safety factor, static tension, tension difference, slip factors; for `optimize` also a tolerance or search that fails); 2 invalid input or an error (and `hoist check --strict` with a warning); 3 ran, none fails, but a criterion the study asks for could not be checked (⚠ NOT CHECKED: its row says what to add). A criterion the study does not ask for (○ NOT CHECKED) does not change the exit code. `hoist evaluate`: 0 evaluated (feasible or not), 1 the design could not be evaluated (FAIL written), 2 invalid input."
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
        /// Treat warnings (mode count below the recommendation, an
        /// unverified rule, a threshold above half the spacing, …) as
        /// errors: exit 2.
        #[arg(long)]
        strict: bool,
        /// Also print the order-sensitivity table at this payload [kg]
        /// (orders 1…`excitation.sensitivity_orders`, or 1…24 when that is
        /// 0): a few seconds of simulation for a friction hoist; one table
        /// per span for a drum winder, minutes on a long vertical rope.
        #[arg(long, value_name = "KG")]
        orders_at: Option<f64>,
    },
    /// Simulate one hoisting cycle of one case and write its time history.
    Simulate(simulate::Args),
    /// Load sweep, resonance map, amplitude–frequency curve and charts under hoist-out/<study>/.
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

/// Run a parsed command line.
pub fn run(cli: Cli) -> Result<Outcome> {
    match cli.command {
        Command::Check {
            study,
            json,
            strict,
            orders_at,
        } => check::run(&study, json, strict, orders_at),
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

/// One line per criterion on stderr: status, title, detail and reason.
pub fn print_verdict_lines(verdicts: &[Verdict]) {
    for v in verdicts {
        let detail = match (&v.reason, v.status) {
            (Some(r), Status::NotChecked | Status::Unchecked) if v.detail.is_empty() => r.clone(),
            (Some(r), _) if v.detail.is_empty() => r.clone(),
            (Some(r), _) => format!("{}; {r}", v.detail),
            (None, _) => v.detail.clone(),
        };
        eprintln!("{:>11}  {}: {detail}", v.status.label(), v.title);
    }
}

/// Print the verdicts of a run on stderr (unless `quiet`): one line per
/// checked criterion, then the overall verdict.
pub fn print_verdicts(verdicts: &[Verdict], quiet: bool) {
    if quiet {
        return;
    }
    print_verdict_lines(verdicts);
    let failed = verdicts.iter().filter(|v| v.status == Status::Fail).count();
    let unchecked = verdicts.iter().filter(|v| v.status == Status::Unchecked).count();
    if failed == 0 && unchecked > 0 {
        eprintln!(
            "overall: NOT CHECKED ({} the study asks for could not be checked)",
            hoist::output::count(unchecked, "criterion").replace("criterions", "criteria")
        );
    } else if failed == 0 {
        eprintln!("overall: PASS");
    } else {
        let what = if failed == 1 {
            "criterion fails"
        } else {
            "criteria fail"
        };
        eprintln!("overall: FAIL ({failed} {what})");
    }
}

/// The folder of `hoist run`'s report: the one given, else
/// `reports/<study name>` (the committed reports of the bundled studies).
pub fn report_dir(out: &Option<PathBuf>, study: &hoist::study::Study) -> PathBuf {
    out.clone()
        .unwrap_or_else(|| std::path::Path::new("reports").join(&study.name))
}

/// The output folder of `simulate`, `sweep`, `merge` and `optimize`: the
/// one given, else `hoist-out/<study name>`, so that everyday use does not
/// add files to a report folder (`hoist-out/` is ignored by git here).
pub fn out_dir(out: &Option<PathBuf>, study: &hoist::study::Study) -> PathBuf {
    out.clone()
        .unwrap_or_else(|| std::path::Path::new(DEFAULT_OUT).join(&study.name))
}

/// The default parent folder of [`out_dir`].
pub const DEFAULT_OUT: &str = "hoist-out";

/// Parse a non-negative finite number given on the command line.
pub use hoist::error::non_negative_option as non_negative_arg;
