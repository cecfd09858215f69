//! `hoist run`: everything the study asks for (`analysis::run`), written
//! as a report under `reports/<study>/` (`report::friction`,
//! `report::winder`).

use super::Outcome;
use super::progress::Bar;
use hoist::analysis::{self, Analysis};
use hoist::error::Result;
use hoist::study;
use hoist::sweep::journal::Journal;
use std::path::{Path, PathBuf};

pub fn run(path: &Path, out: Option<PathBuf>, quiet: bool) -> Result<Outcome> {
    let started = hoist::report::manifest::unix_now();
    let study = study::load(path)?;
    let dir = super::report_dir(&out, &study);
    let bar = Bar::new(quiet);
    let journal = if study.sweep_requested && study.kind == study::HoistKind::Friction {
        Some(Journal::for_study(&dir.join(hoist::sweep::journal::JOURNAL), &study)?)
    } else {
        None
    };
    let options = analysis::friction::Options {
        journal: journal.as_ref(),
        histories: true,
    };
    let result = analysis::run(&study, options, &bar)?;
    match &result {
        Analysis::Friction(r) => hoist::report::friction::write(&dir, &study, r, started)?,
        Analysis::DrumWinder(r) => hoist::report::winder::write(&dir, &study, r, started)?,
    }
    if let Some(j) = journal {
        j.finish()?;
    }
    super::print_verdicts(result.verdicts(), quiet);
    if let (Analysis::Friction(r), false) = (&result, quiet) {
        for rec in &r.recommendations {
            eprintln!(
                "recommended design change at {} mm: {} ({}; criterion: {})",
                hoist::output::num(rec.threshold_mm),
                rec.change,
                rec.status,
                rec.criterion
            );
        }
    }
    if !quiet {
        eprintln!(
            "report written to {} and {}",
            dir.join("report.html").display(),
            dir.join("report.md").display()
        );
    }
    Ok(result.outcome())
}
