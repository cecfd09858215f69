//! `hoist simulate`: one hoisting cycle of one case (`analysis::simulate`),
//! its history written as CSV and its summary printed.

use super::{OrderChoice, Outcome, non_negative_arg};
use hoist::analysis::simulate::{Simulated, Summary, case_verdict, revalidated_for_load, simulate};
use hoist::error::{Error, Result};
use hoist::model::tension::Direction;
use hoist::report::history;
use hoist::solve::Case;
use hoist::solve::span_cycle::SpanKind;
use hoist::study;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Payload [kg]; default: the study's full payload.
    #[arg(long, allow_hyphen_values = true)]
    pub load_kg: Option<f64>,
    /// Wobble order to apply (1, 2, 3, …), `all` for the combined excitation Σ A_m sin(mθ) at the
    /// study's phases, or `worst` for all orders at their worst phases; default: the study's
    /// criterion (`worst` under `criteria.phases = "worst"`, else `all`).
    #[arg(long)]
    pub order: Option<OrderChoice>,
    /// Amplitude [mm] of the chosen order (with `all`: of every order); default: the study's.
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude_mm: Option<f64>,
    /// Print one JSON object instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// Folder for the time-history CSV; default: hoist-out/<study name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Span to simulate: the catenary, or the vertical rope (default: catenary).
    #[arg(long, value_enum, default_value = "catenary")]
    pub span: SpanKind,
    /// Direction of the analysed conveyance; default: the study's. The other
    /// direction runs the cycle backwards (it starts where the study's ends).
    #[arg(long, value_enum)]
    pub direction: Option<Direction>,
}

pub fn run(args: &Args, quiet: bool) -> Result<Outcome> {
    let study = study::load(&args.study)?;
    let payload = match args.load_kg {
        Some(v) => non_negative_arg("--load-kg", v)?,
        None => study.full_payload,
    };
    let amplitude = args
        .amplitude_mm
        .map(|a| non_negative_arg("--amplitude-mm", a))
        .transpose()?
        .map(|a| a * 1e-3);
    let choice = args.order.unwrap_or(match study.phase_criterion {
        // A vertical rope coupled to its longitudinal field is not linear in
        // the wobble: its default is the study's phases.
        hoist::study::PhaseCriterion::Worst
            if args.span == SpanKind::Catenary || study.vertical.longitudinal_modes == 0 =>
        {
            OrderChoice::Worst
        }
        _ => OrderChoice::All,
    });
    let orders = study.orders_for(choice, amplitude)?;
    if orders.is_empty() {
        return Err(Error::Usage {
            option: "--amplitude-mm".into(),
            value: "0".into(),
            allowed: "at least one order needs an amplitude > 0".into(),
        });
    }
    let case = Case { payload, orders };
    let study = revalidated_for_load(study, payload)?;
    if let Some(w) = study::warnings::payload_outside_range(&study, payload) {
        let source = if args.load_kg.is_some() {
            "--load-kg"
        } else {
            "the full payload"
        };
        eprintln!("warning: {source}: {w}");
    }
    let study = match args.direction {
        Some(d) => study.in_direction(d),
        None => study,
    };
    let dir = super::out_dir(&args.out, &study);
    let order = choice.to_string();
    if !quiet {
        eprintln!(
            "simulating one {} cycle of the {} span at {} kg, {}…",
            study.ropes.direction.name(),
            args.span.name(),
            hoist::output::num(payload),
            hoist::model::excitation::order_words(&order)
        );
    }
    let bar = super::progress::Bar::new(quiet);
    let (mut summary, result) = match simulate(&study, &case, choice, args.span, &bar) {
        Ok(r) => r,
        // A diverging run is a FAIL of the amplitude criterion (exit 1), as
        // a case that cannot be simulated is in `hoist run`.
        Err(e @ Error::Simulation { .. }) => {
            let verdict = case_verdict(
                args.span.name(),
                payload,
                &order,
                study.amplitude_threshold,
                Err(e.to_string()),
            );
            if args.json {
                let failed = serde_json::json!({
                    "study": study.name,
                    "span": args.span.name(),
                    "load_kg": payload,
                    "order": order,
                    "error": e.to_string(),
                    "time_s": match &e { Error::Simulation { time_s, .. } => *time_s, _ => None },
                    "verdict": verdict,
                });
                println!("{}", serde_json::to_string_pretty(&failed).expect("summary serialises"));
            } else if quiet {
                eprintln!("{e}");
            }
            super::print_verdicts(std::slice::from_ref(&verdict), quiet);
            return Ok(Outcome::of(&[verdict]));
        }
        Err(e) => return Err(e),
    };
    let path = match &result {
        Simulated::Span(r, _) => {
            let path = dir.join(history::span_history_name(
                payload,
                &order,
                args.span,
                study.ropes.direction,
            ));
            history::span_history_csv(&r.history).write(&path)?;
            path
        }
        Simulated::Catenary(r) => {
            let path = dir.join(history::history_name(payload, &order));
            history::history_csv(&r.history).write(&path)?;
            path
        }
    };
    summary.history_csv = Some(path.display().to_string());
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).expect("summary serialises")
        );
    } else {
        print_summary(&summary, quiet);
    }
    let verdict = summary.verdict(study.amplitude_threshold);
    super::print_verdicts(std::slice::from_ref(&verdict), quiet);
    Ok(Outcome::of(&[verdict]))
}

fn print_summary(s: &Summary, quiet: bool) {
    if quiet {
        return;
    }
    println!(
        "{}: {} span, {}, load {} kg, {}, {} law, {} phase law, {} modes",
        s.study,
        s.span,
        s.direction,
        hoist::output::num(s.load_kg),
        hoist::model::excitation::order_words(&s.order),
        s.tension_law.replace('_', " "),
        s.phase_law.replace('_', " "),
        s.modes
    );
    println!(
        "  max |midspan| {:.3} mm at t = {:.3} s (threshold {} mm: {})",
        s.max_abs_midspan_mm,
        s.time_of_max_s,
        s.amplitude_threshold_mm,
        if s.exceeds_threshold { "EXCEEDED" } else { "ok" }
    );
    if let (Some(et), Some(el), Some(f)) = (
        s.max_sheave_transverse_strain,
        s.max_sheave_longitudinal_strain,
        s.max_vibratory_axial_force_kn,
    ) {
        println!(
            "  sheave end: max transverse strain {et:.3e}, longitudinal strain {el:.3e}, vibratory axial force {f:.3} kN"
        );
    }
    if s.phases == "worst" && !s.phases_deg.is_empty() {
        println!(
            "  wobble phases φ_m that reach it: {}",
            s.phases_deg
                .iter()
                .map(|x| format!("{x:.1}°"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if let Some(sum) = s.orders_summed_max_mm {
        println!("  orders one at a time, summed: max {sum:.3} mm");
    }
    println!(
        "  {} f1 {:.4} Hz at constant speed ({:.4} – {:.4} Hz over the cycle)",
        s.span, s.catenary_f1_hz_constant_speed, s.catenary_f1_hz_min, s.catenary_f1_hz_max
    );
    println!(
        "  max rope tension {:.2} kN, max {} tension {:.2} kN",
        s.max_tension_kn, s.span, s.max_catenary_tension_kn
    );
    println!(
        "  {} steps ({} rejected), {} rhs calls",
        s.steps, s.rejected_steps, s.rhs_calls
    );
    if let Some(p) = &s.history_csv {
        println!("  history: {p}");
    }
}
