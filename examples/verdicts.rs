//! Run a bundled study through the library, without the command line, and
//! print its verdicts:
//!
//! ```sh
//! cargo run --release --example verdicts -- studies/p19-winding-hoist.toml
//! ```
//!
//! With no argument it runs `studies/p16-friction-hoist.toml` without its
//! load sweep and design searches (a quick check, about a second).

use hoist::analysis::{self, Status};
use hoist::study::Revision;
use std::process::ExitCode;

fn main() -> ExitCode {
    let arg = std::env::args().nth(1);
    let path = arg.as_deref().unwrap_or("studies/p16-friction-hoist.toml");
    let study = match hoist::study::load(path.as_ref()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    // The quick default: the analysis cases and their verdicts only.
    let quick = [Revision::RunSweep(false), Revision::RunDesignSearches(false)];
    let study = match arg {
        Some(_) => study,
        None => match study.revised(quick) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        },
    };
    let run = match analysis::run(&study, analysis::friction::Options::default(), &hoist::progress::Silent) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!("{} ({})", run.study().name, run.study().file);
    for v in run.verdicts() {
        let text = match (v.status, &v.reason) {
            (Status::NotChecked, Some(r)) => r.clone(),
            _ => v.detail.clone(),
        };
        println!("{:>11}  {}: {text}", v.status.label(), v.title);
    }
    let outcome = run.outcome();
    println!(
        "overall: {}",
        if outcome == analysis::Outcome::Pass {
            "PASS"
        } else {
            "FAIL"
        }
    );
    ExitCode::from(outcome.exit_code())
}
