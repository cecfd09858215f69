//! The `hoist` command: parse the command line, run, map the outcome to an
//! exit code (0 pass, 1 a criterion fails, 2 invalid input or error).

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = hoist::cli::Cli::parse();
    match hoist::cli::run(cli) {
        Ok(outcome) => ExitCode::from(outcome.exit_code()),
        Err(e) => {
            eprintln!("error: {e}");
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                eprintln!("  caused by: {s}");
                source = s.source();
            }
            ExitCode::from(2)
        }
    }
}
