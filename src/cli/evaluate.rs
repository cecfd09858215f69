//! `hoist evaluate`: one design evaluation for an external driver (Dakota,
//! OpenMDAO, pymoo); formats in `optimize::external`.
//!
//! The amplitude criterion is the one of `hoist optimize`: for a friction
//! hoist the worst case over the operating load range at the sweep's load
//! step, for the `[design]` orders (default every order alone and all
//! together), at the study's largest wobble amplitude; for a drum winder the
//! worst of both spans and directions with all orders together. Exit codes: 0 evaluated (feasible or
//! not: the numbers say which), 1 the design could not be evaluated (the
//! results file says `FAIL`, Dakota's failure capturing), 2 invalid input.

use super::Outcome;
use hoist::error::{Error, Result};
use hoist::optimize::design::Space;
use hoist::optimize::external::{self, Format};
use hoist::output::write_atomic;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML): the baseline design and the criteria.
    pub study: PathBuf,
    /// Parameters file; Dakota passes it as the next-to-last argument.
    #[arg(value_name = "PARAMS")]
    pub params_pos: Option<PathBuf>,
    /// Results file; Dakota passes it as the last argument.
    #[arg(value_name = "RESULTS")]
    pub results_pos: Option<PathBuf>,
    /// Parameters file (instead of the positional PARAMS).
    #[arg(long, conflicts_with = "params_pos")]
    pub params: Option<PathBuf>,
    /// Results file (instead of the positional RESULTS).
    #[arg(long, conflicts_with = "results_pos")]
    pub results: Option<PathBuf>,
    /// File format; default: json for a `.json` parameters file, else dakota.
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Amplitude threshold [mm]; default: the first of `design.thresholds_mm`,
    /// else `criteria.amplitude_threshold_mm`.
    #[arg(long)]
    pub threshold_mm: Option<f64>,
}

fn required(v: &Option<PathBuf>, name: &str) -> Result<PathBuf> {
    v.clone().ok_or_else(|| Error::Usage {
        option: name.into(),
        value: "(missing)".into(),
        allowed: format!("give {name} FILE or the positional PARAMS RESULTS (as Dakota's fork interface does)"),
    })
}

pub fn run(args: &Args, quiet: bool) -> Result<Outcome> {
    let params_path = required(&args.params.clone().or(args.params_pos.clone()), "--params")?;
    let results_path = required(&args.results.clone().or(args.results_pos.clone()), "--results")?;
    let study = hoist::study::load(&args.study)?;
    let winder = study.kind == hoist::study::HoistKind::DrumWinder;
    if winder {
        hoist::analysis::winder_design::check_linear(&study)?;
    }
    let format = args.format.unwrap_or(
        if params_path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
            Format::Json
        } else {
            Format::Dakota
        },
    );
    let text = std::fs::read_to_string(&params_path).map_err(|e| Error::io(&params_path, e))?;
    let params = match format {
        Format::Dakota => external::parse_dakota(&text, &params_path)?,
        Format::Json => external::parse_json(&text, &params_path)?,
    };
    let threshold = match args.threshold_mm {
        Some(t) if t.is_finite() && t > 0.0 => t,
        Some(t) => {
            return Err(Error::Usage {
                option: "--threshold-mm".into(),
                value: t.to_string(),
                allowed: "must be a finite number > 0".into(),
            });
        }
        None => hoist::output::mm_of(study.design.thresholds[0]),
    };
    let design = external::design_of(&params, Space::from_study(&study).baseline, &params_path)?;
    let e = if winder {
        hoist::analysis::winder_design::evaluate_design(&study, threshold, design)
    } else {
        hoist::analysis::design::evaluate_design(&study, threshold, design)
    };
    let selected = match external::responses(&e, threshold) {
        Some(all) => Some(external::select(&params, &all, &params_path)?),
        None => None,
    };
    let text = external::results_text(format, selected.as_deref(), &e, threshold);
    write_atomic(&results_path, text.as_bytes())?;
    if !quiet {
        eprintln!(
            "design: {}; cost J = {:.3}; {}",
            if winder {
                hoist::analysis::winder_design::design_text(&e.design)
            } else {
                format!(
                    "preload +{} kg, L_c = {} m, v = {} m/s",
                    hoist::output::num(e.design.added_preload_kg),
                    hoist::output::num(e.design.catenary_length_m),
                    hoist::output::num(e.design.max_speed_m_per_s)
                )
            },
            e.cost,
            match (&e.error, e.feasible) {
                (Some(err), _) => format!("could not be evaluated: {err}"),
                (None, true) => "feasible".into(),
                (None, false) => format!(
                    "infeasible ({})",
                    e.binding.as_deref().unwrap_or("a constraint is violated")
                ),
            }
        );
    }
    if !quiet {
        // The verdicts of the design; the exit code says only whether it
        // could be evaluated (Dakota's convention), so no overall line.
        super::print_verdict_lines(&if winder {
            hoist::analysis::winder_design::evaluation_verdicts(&study, threshold, &e)
        } else {
            hoist::analysis::design::evaluation_verdicts(&study, threshold, &e)
        });
        eprintln!("results written to {}", results_path.display());
    }
    Ok(if selected.is_some() {
        Outcome::Pass
    } else {
        Outcome::CriterionFails
    })
}
