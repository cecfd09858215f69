//! The `hoist` command: parse the command line, run, map the outcome to an
//! exit code (0 pass, 1 a criterion fails, 2 invalid input or error).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    match cli::run(cli) {
        Ok(outcome) => ExitCode::from(outcome.exit_code()),
        Err(e) => {
            let message = e.to_string();
            eprintln!("error: {message}");
            // Causes not already in the message (an I/O error's text is).
            let mut source = std::error::Error::source(&e);
            while let Some(s) = source {
                let cause = s.to_string();
                if !message.contains(&cause) {
                    eprintln!("  caused by: {cause}");
                }
                source = s.source();
            }
            ExitCode::from(2)
        }
    }
}
