//! `hoist simulate`: one hoisting cycle of one case.

use super::{OrderChoice, Outcome, non_negative_arg};
use crate::error::{Error, Result};
use crate::model::tension::Direction;
use crate::output::Csv;
use crate::solve::span_cycle::{SpanKind, SpanResult, simulate_span};
use crate::solve::{Case, CycleResult, simulate_cycle};
use crate::study::{self, HoistKind, Study};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Payload [kg]; default: the study's full payload.
    #[arg(long, allow_hyphen_values = true)]
    pub load_kg: Option<f64>,
    /// Wobble order to apply (1, 2, 3, …) or `all` for the combined excitation Σ A_m sin(mθ).
    #[arg(long, default_value = "all")]
    pub order: OrderChoice,
    /// Amplitude [mm] of the chosen order (with `all`: of every order); default: the study's.
    #[arg(long, allow_hyphen_values = true)]
    pub amplitude_mm: Option<f64>,
    /// Print one JSON object instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// Folder for the time-history CSV; default: reports/<study name>.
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

/// The JSON summary of one simulated cycle.
#[derive(Debug, serde::Serialize)]
pub struct Summary {
    pub study: String,
    /// The simulated span: catenary or vertical.
    pub span: &'static str,
    pub load_kg: f64,
    pub order: String,
    pub amplitudes_mm: Vec<(u32, f64)>,
    pub tension_law: &'static str,
    pub phase_law: &'static str,
    pub direction: &'static str,
    pub modes: usize,
    pub modal_damping_ratio: f64,
    pub rtol: f64,
    /// max_t |w(l/2, t)| of the span [mm].
    pub max_abs_midspan_mm: f64,
    pub time_of_max_s: f64,
    /// Catenary f₁ (for the vertical span: its f₁ at the longest length).
    pub catenary_f1_hz_constant_speed: f64,
    /// Lowest and highest f₁ of the simulated span over the cycle [Hz].
    pub catenary_f1_hz_min: f64,
    pub catenary_f1_hz_max: f64,
    /// Maximum rope tension at the head sheave [kN].
    pub max_tension_kn: f64,
    /// Maximum tension of the simulated span at the sheave [kN].
    pub max_catenary_tension_kn: f64,
    /// With `--order all`: eq. (22) of P19, max_t |Σ_m w_m(t)| of the orders
    /// simulated one at a time [mm] (equal to the combined run for this
    /// linear model, up to the 0.01 s sampling).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orders_summed_max_mm: Option<f64>,
    /// With `--order all`: each order's own maximum [mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per_order_max_mm: Option<Vec<(u32, f64)>>,
    /// Span runs: max |ε_T| = ½ w_x(0)² at the sheave over the history [-].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_sheave_transverse_strain: Option<f64>,
    /// Span runs: max |ε_L| = |u_x(0)| at the sheave (0 without the longitudinal field) [-].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_sheave_longitudinal_strain: Option<f64>,
    /// Span runs: max vibratory axial force |EA ε(0)| at the sheave [kN].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_vibratory_axial_force_kn: Option<f64>,
    pub amplitude_threshold_mm: f64,
    pub exceeds_threshold: bool,
    pub steps: u64,
    pub rejected_steps: u64,
    pub rhs_calls: u64,
    /// Sample intervals of the exact constant-speed stage (0: time-stepped).
    pub exact_intervals: u64,
    pub history_csv: Option<String>,
}

impl Summary {
    pub fn new(study: &Study, case: &Case, choice: OrderChoice, r: &CycleResult) -> Self {
        Summary {
            study: study.name.clone(),
            span: SpanKind::Catenary.name(),
            load_kg: case.payload,
            order: choice.to_string(),
            amplitudes_mm: case.orders.iter().map(|o| (o.m, o.amplitude * 1e3)).collect(),
            tension_law: study.tension_law.name(),
            phase_law: study.phase_law.name(),
            direction: study.ropes.direction.name(),
            modes: study.modes,
            modal_damping_ratio: study.damping_ratio,
            rtol: study.solver.rtol,
            max_abs_midspan_mm: r.max_abs_midspan * 1e3,
            time_of_max_s: r.time_of_max,
            catenary_f1_hz_constant_speed: 0.5 * (r.f1_constant_speed.0 + r.f1_constant_speed.1),
            catenary_f1_hz_min: r.f1_range.0,
            catenary_f1_hz_max: r.f1_range.1,
            max_tension_kn: r.max_rope_tension / 1e3,
            max_catenary_tension_kn: r.catenary_tension_range.1 / 1e3,
            amplitude_threshold_mm: (study.amplitude_threshold * 1e12).round() / 1e9,
            exceeds_threshold: r.max_abs_midspan > study.amplitude_threshold,
            steps: r.stats.steps,
            rejected_steps: r.stats.rejected,
            rhs_calls: r.stats.rhs_calls,
            exact_intervals: r.stats.exact_intervals,
            history_csv: None,
            orders_summed_max_mm: None,
            per_order_max_mm: None,
            max_sheave_transverse_strain: None,
            max_sheave_longitudinal_strain: None,
            max_vibratory_axial_force_kn: None,
        }
    }

    /// The summary of a span simulation (`--span vertical`, or any span of a drum winder).
    pub fn of_span(study: &Study, case: &Case, choice: OrderChoice, span: SpanKind, r: &SpanResult) -> Self {
        let r_top = case_top_tension(study, case);
        Summary {
            study: study.name.clone(),
            span: span.name(),
            load_kg: case.payload,
            order: choice.to_string(),
            amplitudes_mm: case.orders.iter().map(|o| (o.m, o.amplitude * 1e3)).collect(),
            tension_law: study.tension_law.name(),
            phase_law: study.phase_law.name(),
            direction: study.ropes.direction.name(),
            modes: match span {
                SpanKind::Vertical => study.vertical.modes,
                SpanKind::Catenary => study.modes,
            },
            modal_damping_ratio: study.damping_ratio,
            rtol: study.solver.rtol,
            max_abs_midspan_mm: r.max_abs_midspan * 1e3,
            time_of_max_s: r.time_of_max,
            catenary_f1_hz_constant_speed: r.f1_range.0,
            catenary_f1_hz_min: r.f1_range.0,
            catenary_f1_hz_max: r.f1_range.1,
            max_tension_kn: r_top / 1e3,
            max_catenary_tension_kn: r.tension_range.1 / 1e3,
            amplitude_threshold_mm: (study.amplitude_threshold * 1e12).round() / 1e9,
            exceeds_threshold: r.max_abs_midspan > study.amplitude_threshold,
            steps: r.stats.steps,
            rejected_steps: r.stats.rejected,
            rhs_calls: r.stats.rhs_calls,
            exact_intervals: 0,
            history_csv: None,
            orders_summed_max_mm: None,
            per_order_max_mm: None,
            max_sheave_transverse_strain: Some(peak(r, |s| s.sheave_transverse_strain)),
            max_sheave_longitudinal_strain: Some(peak(r, |s| s.sheave_longitudinal_strain)),
            max_vibratory_axial_force_kn: Some(peak(r, |s| s.vibratory_axial_force) / 1e3),
        }
    }
}

/// max |f(sample)| over a span history.
fn peak(r: &SpanResult, f: impl Fn(&crate::solve::span_cycle::SpanSample) -> f64) -> f64 {
    r.history.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
}

/// Maximum quasistatic rope tension at the head sheave over the cycle [N]
/// (at the stage ends: the tension is linear in the travel within a stage).
fn case_top_tension(study: &Study, case: &Case) -> f64 {
    let b = study.profile.boundaries();
    let mut t: f64 = 0.0;
    for k in 0..3 {
        for tb in [b[k], b[k + 1]] {
            let kin = study.profile.in_stage(k, tb);
            t = t.max(study.ropes.catenary_tension(study.tension_law, case.payload, &kin));
            t = t.max(study.ropes.top_tension(case.payload, &kin));
        }
    }
    t
}

/// The time history of a span as CSV with units in the column names.
pub fn span_history_csv(r: &SpanResult) -> Csv {
    let mut csv = Csv::new(&[
        "time_s",
        "midspan_mm",
        "excitation_mm",
        "length_m",
        "sheave_tension_kn",
        "conveyance_lateral_mm",
        "sheave_transverse_strain",
        "sheave_longitudinal_strain",
        "vibratory_axial_force_kn",
    ]);
    for s in &r.history {
        csv.row(&[
            format!("{:.4}", s.t),
            format!("{:.6}", s.midspan * 1e3),
            format!("{:.6}", s.excitation * 1e3),
            format!("{:.4}", s.length),
            format!("{:.4}", s.sheave_tension / 1e3),
            format!("{:.6}", s.conveyance * 1e3),
            format!("{:.6e}", s.sheave_transverse_strain),
            format!("{:.6e}", s.sheave_longitudinal_strain),
            format!("{:.6e}", s.vibratory_axial_force / 1e3),
        ]);
    }
    csv
}

/// The time history as CSV with units in the column names.
pub fn history_csv(r: &CycleResult) -> Csv {
    let mut csv = Csv::new(&[
        "time_s",
        "midspan_mm",
        "excitation_mm",
        "speed_m_per_s",
        "tension_kn",
        "catenary_tension_kn",
    ]);
    for s in &r.history {
        csv.row(&[
            format!("{:.4}", s.t),
            format!("{:.6}", s.midspan * 1e3),
            format!("{:.6}", s.excitation * 1e3),
            format!("{:.5}", s.speed),
            format!("{:.4}", s.rope_tension / 1e3),
            format!("{:.4}", s.catenary_tension / 1e3),
        ]);
    }
    csv
}

/// File name of a span history.
pub fn span_history_name(case: &Case, choice: OrderChoice, span: SpanKind, direction: Direction) -> String {
    format!(
        "history_{}_{}_load{}kg_order{}.csv",
        span.name(),
        direction.name(),
        case.payload,
        choice
    )
}

/// File name of a case's history.
pub fn history_name(case: &Case, choice: OrderChoice) -> String {
    format!("history_load{}kg_order{}.csv", case.payload, choice)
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
    let orders = study.orders_for(args.order, amplitude)?;
    if orders.is_empty() {
        return Err(Error::Usage {
            option: "--amplitude-mm".into(),
            value: "0".into(),
            allowed: "at least one order needs an amplitude > 0".into(),
        });
    }
    let case = Case { payload, orders };
    let study = revalidated_for_load(study, payload)?;
    let study = match args.direction {
        Some(d) => study.in_direction(d),
        None => study,
    };
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("reports").join(&study.name));
    let uses_span_model = args.span == SpanKind::Vertical || study.kind == HoistKind::DrumWinder;
    let summary = if uses_span_model {
        let result = simulate_span(&study, &case, args.span, None, true)?;
        let path = dir.join(span_history_name(&case, args.order, args.span, study.ropes.direction));
        span_history_csv(&result).write(&path)?;
        let mut summary = Summary::of_span(&study, &case, args.order, args.span, &result);
        summary.history_csv = Some(path.display().to_string());
        if args.order == OrderChoice::All && case.orders.len() > 1 {
            let set = crate::sweep::orders::run_orders(
                &study,
                args.span,
                study.ropes.direction,
                payload,
                &case.orders,
                None,
            )?;
            summary.orders_summed_max_mm = Some(set.summed_max().0 * 1e3);
            summary.per_order_max_mm = Some(set.orders.iter().map(|(o, r)| (o.m, r.max_abs_midspan * 1e3)).collect());
        }
        summary
    } else {
        let result = simulate_cycle(&study, &case, true)?;
        let path = dir.join(history_name(&case, args.order));
        history_csv(&result).write(&path)?;
        let mut summary = Summary::new(&study, &case, args.order, &result);
        summary.history_csv = Some(path.display().to_string());
        summary
    };
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&summary).expect("summary serialises")
        );
    } else {
        print_summary(&summary, quiet);
    }
    Ok(if summary.exceeds_threshold {
        Outcome::CriterionFails
    } else {
        Outcome::Pass
    })
}

/// A payload given on the command line must pass the same tension and
/// wave-speed checks as the study's own loads.
pub fn revalidated_for_load(mut study: Study, payload: f64) -> Result<Study> {
    if !study.analysis_loads.iter().any(|&l| (l - payload).abs() < 1e-9) {
        study.analysis_loads.push(payload);
        let text = format!("{:?}", study.analysis_loads);
        study = study::revalidate(study).map_err(|e| match e {
            Error::Invalid {
                path,
                field,
                value,
                allowed,
            } => Error::Invalid {
                path,
                field: format!("{field} (with --load-kg {payload}; analysis loads {text})"),
                value,
                allowed,
            },
            other => other,
        })?;
    }
    Ok(study)
}

fn print_summary(s: &Summary, quiet: bool) {
    if quiet {
        return;
    }
    println!(
        "{}: {} span, {}, load {} kg, order {}, {} law, {} phase, {} modes",
        s.study, s.span, s.direction, s.load_kg, s.order, s.tension_law, s.phase_law, s.modes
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
    if let Some(sum) = s.orders_summed_max_mm {
        println!("  orders one at a time, summed (P19 eq. 22): max {sum:.3} mm");
    }
    println!(
        "  {} f1 {:.4} Hz at constant speed ({:.4} – {:.4} Hz over the cycle)",
        s.span, s.catenary_f1_hz_constant_speed, s.catenary_f1_hz_min, s.catenary_f1_hz_max
    );
    println!(
        "  max rope tension {:.2} kN, max catenary tension {:.2} kN",
        s.max_tension_kn, s.max_catenary_tension_kn
    );
    println!(
        "  {} steps ({} rejected), {} rhs calls",
        s.steps, s.rejected_steps, s.rhs_calls
    );
    if let Some(p) = &s.history_csv {
        println!("  history: {p}");
    }
}
