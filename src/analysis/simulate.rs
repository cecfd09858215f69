//! One hoisting cycle of one case (`hoist simulate`, and every case of
//! `hoist run`): the run and its typed summary.

use crate::error::{Error, Result};
use crate::model::excitation::OrderChoice;
use crate::solve::envelope::{Envelope, Peak};
use crate::solve::span_cycle::{SpanKind, SpanResult, SpanSample, simulate_span};
use crate::solve::{Case, CycleResult, simulate_cycle};
use crate::study::{HoistKind, Revision, Study};
use crate::sweep::orders::{OrderSet, run_orders};

/// The summary of one simulated cycle (one JSON object of `hoist simulate
/// --json`, one entry of a report's `cases`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The study's short name.
    pub study: String,
    /// The simulated span: catenary or vertical.
    pub span: &'static str,
    /// Payload M_l [kg].
    pub load_kg: f64,
    /// The order choice: `1`, `2`, …, `all` or `worst`.
    pub order: String,
    /// (order, amplitude [mm]) applied together.
    pub amplitudes_mm: Vec<(u32, f64)>,
    /// The catenary tension law (`catenary.tension_law`, docs/model.md eqs. (8a)–(8c)).
    pub tension_law: &'static str,
    /// The wobble phase law (`excitation.phase_law`, docs/model.md eqs. (11a), (11b)).
    pub phase_law: &'static str,
    /// The hoisting direction: `lifting` or `lowering`.
    pub direction: &'static str,
    /// Sine modes N of the simulated span.
    pub modes: usize,
    /// Modal damping ratio ζ (`model.modal_damping_ratio`).
    pub modal_damping_ratio: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// max_t |w(l/2, t)| of the span [mm].
    pub max_abs_midspan_mm: f64,
    /// Time of that maximum in the cycle [s].
    pub time_of_max_s: f64,
    /// Catenary f₁ (for the vertical span: its f₁ at the longest length).
    pub catenary_f1_hz_constant_speed: f64,
    /// Lowest f₁ of the simulated span over the cycle [Hz].
    pub catenary_f1_hz_min: f64,
    /// Highest f₁ of the simulated span over the cycle [Hz].
    pub catenary_f1_hz_max: f64,
    /// Maximum quasistatic rope tension at the head sheave, docs/model.md eq. (6) [kN].
    pub max_tension_kn: f64,
    /// Maximum tension of the simulated span at the sheave [kN].
    pub max_catenary_tension_kn: f64,
    /// With `--order all` on the span model: max_t |Σ_m w_m(t)| of the
    /// orders simulated one at a time [mm] ([P19] eq. (22); equal to the
    /// combined run for this linear model, up to the 0.01 s sampling).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orders_summed_max_mm: Option<f64>,
    /// With `--order all` on the span model: each order's own maximum [mm].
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
    /// Amplitude threshold Y_thr [mm].
    pub amplitude_threshold_mm: f64,
    /// The maximum exceeds the threshold.
    pub exceeds_threshold: bool,
    /// Accepted integrator steps.
    pub steps: u64,
    /// Rejected integrator steps.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_calls: u64,
    /// Sample intervals of the exact constant-speed stage (0: time-stepped).
    pub exact_intervals: u64,
    /// Where the time history was written (set by the caller).
    pub history_csv: Option<String>,
    /// The phases of the case [deg]: the worst phases that reach a
    /// worst-phase maximum (docs/model.md eq. (51)), else the study's.
    pub phases_deg: Vec<f64>,
    /// How the phases were chosen: "worst" or "study".
    pub phases: &'static str,
}

/// The threshold in mm without float noise (175.00000000000003 → 175).
fn threshold_mm(study: &Study) -> f64 {
    (study.amplitude_threshold * 1e12).round() / 1e9
}

impl Summary {
    /// The fields every span shares; the caller sets the rest.
    #[allow(clippy::too_many_arguments)]
    fn common(
        study: &Study,
        case: &Case,
        choice: OrderChoice,
        span: SpanKind,
        modes: usize,
        max_abs_midspan: f64,
        time_of_max: f64,
        stats: &crate::solve::Stats,
    ) -> Self {
        Summary {
            study: study.name.clone(),
            span: span.name(),
            load_kg: case.payload,
            order: choice.to_string(),
            amplitudes_mm: case.orders.iter().map(|o| (o.m, o.amplitude * 1e3)).collect(),
            tension_law: study.tension_law.name(),
            phase_law: study.phase_law.name(),
            direction: study.ropes.direction.name(),
            modes,
            modal_damping_ratio: study.damping_ratio,
            rtol: study.solver.rtol,
            max_abs_midspan_mm: max_abs_midspan * 1e3,
            time_of_max_s: time_of_max,
            catenary_f1_hz_constant_speed: 0.0,
            catenary_f1_hz_min: 0.0,
            catenary_f1_hz_max: 0.0,
            max_tension_kn: 0.0,
            max_catenary_tension_kn: 0.0,
            amplitude_threshold_mm: threshold_mm(study),
            exceeds_threshold: max_abs_midspan > study.amplitude_threshold,
            steps: stats.steps,
            rejected_steps: stats.rejected,
            rhs_calls: stats.rhs_calls,
            exact_intervals: stats.exact_intervals,
            history_csv: None,
            orders_summed_max_mm: None,
            per_order_max_mm: None,
            max_sheave_transverse_strain: None,
            max_sheave_longitudinal_strain: None,
            max_vibratory_axial_force_kn: None,
            phases_deg: case.orders.iter().map(|o| o.phase.to_degrees()).collect(),
            phases: "study",
        }
    }

    /// The summary of one maximum of the worst-phase envelope of `case`
    /// (its orders at their amplitudes): `peak` with its phases, labelled
    /// `label` ("1", …, "all", "worst").
    pub fn of_peak(study: &Study, case: &Case, label: &str, peak: &Peak, env: &Envelope, worst: bool) -> Self {
        let s = Self::common(
            study,
            case,
            OrderChoice::All,
            SpanKind::Catenary,
            study.modes,
            peak.max,
            peak.time,
            &env.stats,
        );
        let r = &env.ranges;
        Summary {
            order: label.into(),
            catenary_f1_hz_constant_speed: 0.5 * (r.f1_constant_speed.0 + r.f1_constant_speed.1),
            catenary_f1_hz_min: r.f1_range.0,
            catenary_f1_hz_max: r.f1_range.1,
            max_tension_kn: r.max_rope_tension / 1e3,
            max_catenary_tension_kn: r.catenary_tension_range.1 / 1e3,
            phases_deg: peak.phases.iter().map(|p| p.to_degrees()).collect(),
            phases: if worst { "worst" } else { "study" },
            ..s
        }
    }

    /// The summary of a catenary cycle of a friction hoist.
    pub fn new(study: &Study, case: &Case, choice: OrderChoice, r: &CycleResult) -> Self {
        let s = Self::common(
            study,
            case,
            choice,
            SpanKind::Catenary,
            study.modes,
            r.max_abs_midspan,
            r.time_of_max,
            &r.stats,
        );
        Summary {
            catenary_f1_hz_constant_speed: 0.5 * (r.f1_constant_speed.0 + r.f1_constant_speed.1),
            catenary_f1_hz_min: r.f1_range.0,
            catenary_f1_hz_max: r.f1_range.1,
            max_tension_kn: r.max_rope_tension / 1e3,
            max_catenary_tension_kn: r.catenary_tension_range.1 / 1e3,
            ..s
        }
    }

    /// The summary of a span simulation (`--span vertical`, or any span of a drum winder).
    pub fn of_span(study: &Study, case: &Case, choice: OrderChoice, span: SpanKind, r: &SpanResult) -> Self {
        let modes = match span {
            SpanKind::Vertical => study.vertical.modes,
            SpanKind::Catenary => study.modes,
        };
        let s = Self::common(
            study,
            case,
            choice,
            span,
            modes,
            r.max_abs_midspan,
            r.time_of_max,
            &r.stats,
        );
        Summary {
            catenary_f1_hz_constant_speed: r.f1_range.0,
            catenary_f1_hz_min: r.f1_range.0,
            catenary_f1_hz_max: r.f1_range.1,
            max_tension_kn: study.ropes.max_top_tension(&study.profile, case.payload) / 1e3,
            max_catenary_tension_kn: r.tension_range.1 / 1e3,
            exact_intervals: 0,
            max_sheave_transverse_strain: Some(peak(r, |s| s.sheave_transverse_strain)),
            max_sheave_longitudinal_strain: Some(peak(r, |s| s.sheave_longitudinal_strain)),
            max_vibratory_axial_force_kn: Some(peak(r, |s| s.vibratory_axial_force) / 1e3),
            ..s
        }
    }
}

/// max |f(sample)| over a span history.
fn peak(r: &SpanResult, f: impl Fn(&SpanSample) -> f64) -> f64 {
    r.history.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
}

impl Summary {
    /// The amplitude verdict of this one case (docs/model.md eq. (41)).
    pub fn verdict(&self, threshold: f64) -> super::Verdict {
        case_verdict(
            self.span,
            self.load_kg,
            &self.order,
            threshold,
            Ok((self.max_abs_midspan_mm * 1e-3, self.time_of_max_s)),
        )
    }
}

/// The amplitude verdict of one simulated case against `threshold` [m]:
/// its maximum [m] and time [s], or why it could not be simulated (then
/// FAIL: the criterion is not established).
pub fn case_verdict(
    span: &str,
    load_kg: f64,
    order: &str,
    threshold: f64,
    max: std::result::Result<(f64, f64), String>,
) -> super::Verdict {
    let mut v = super::verdict::amplitude(
        "amplitude",
        format!("{span} midpoint amplitude ≤ {} mm", crate::output::num(threshold * 1e3)),
        threshold,
        &[super::verdict::Judged {
            case: format!(
                "load {} kg, {}",
                crate::output::num(load_kg),
                crate::model::excitation::order_words(order)
            ),
            max,
        }],
    );
    if let (Some(value), Some(limit)) = (v.value, v.limit) {
        v.detail = format!("{}; margin {:+.2} mm", v.detail, limit - value);
    }
    v
}

/// What one `hoist simulate` produced.
pub enum Simulated {
    /// The friction-hoist catenary.
    Catenary(CycleResult),
    /// A span (vertical rope, or either span of a drum winder), with the
    /// orders run one at a time for `--order all`.
    Span(SpanResult, Option<OrderSet>),
}

/// A payload given on the command line must pass the same tension and
/// wave-speed checks as the study's own loads.
pub fn revalidated_for_load(study: Study, payload: f64) -> Result<Study> {
    if !study.analysis_loads.iter().any(|&l| (l - payload).abs() < 1e-9) {
        let mut loads = study.analysis_loads.clone();
        loads.push(payload);
        let text = crate::output::list(&loads, "kg");
        return study.revised([Revision::AnalysisLoadKg(payload)]).map_err(|e| match e {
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
        });
    }
    Ok(study)
}

/// Simulate one cycle of `case` on `span` with its history; the summary and
/// the result. The span model runs for `--span vertical` and for any span of
/// a drum winder; with `All` on the span model the orders also run alone.
pub fn simulate(
    study: &Study,
    case: &Case,
    choice: OrderChoice,
    span: SpanKind,
    progress: &dyn crate::progress::Progress,
) -> Result<(Summary, Simulated)> {
    let on_span = span == SpanKind::Vertical || study.kind == HoistKind::DrumWinder;
    // `worst`, and one order under the worst-phase criterion: the envelope
    // finds the phases (docs/model.md eq. (51)), a direct run at them gives
    // the history (and reproduces the maximum).
    // (Every span is judged by the criterion, docs/model.md eq. (41b); a
    // coupled friction-hoist vertical rope is not linear in the wobble, so
    // one order there stays at its study phase.)
    let criterion_span = !on_span || study.kind == HoistKind::DrumWinder || study.vertical.longitudinal_modes == 0;
    let worst = choice == OrderChoice::Worst
        || (matches!(choice, OrderChoice::One(_))
            && criterion_span
            && study.phase_criterion == crate::study::PhaseCriterion::Worst);
    let direct = if worst {
        let env = if on_span {
            if study.vertical.longitudinal_modes > 0 {
                return Err(Error::Usage {
                    option: "--order".into(),
                    value: choice.to_string(),
                    allowed: format!(
                        "an order at the study's phase or `all`: the worst-phase envelope needs a span linear in the wobble, and vertical.longitudinal_modes = {} couples the longitudinal field",
                        study.vertical.longitudinal_modes
                    ),
                });
            }
            crate::solve::span_envelope::simulate_span_envelope(study, case, span, None)?
        } else {
            crate::solve::envelope::simulate_envelope(study, case, &[])?
        };
        let phases = if choice == OrderChoice::Worst {
            env.worst.phases
        } else {
            env.worst_per_order[0].phases.clone()
        };
        Case {
            payload: case.payload,
            orders: case
                .orders
                .iter()
                .zip(phases)
                .map(|(o, phase)| crate::model::excitation::Order { phase, ..*o })
                .collect(),
        }
    } else {
        case.clone()
    };
    let case = &direct;
    if on_span {
        // With several orders, each alone and all together in parallel (the
        // combined run of the set is the case's own run).
        let several = choice == OrderChoice::All && case.orders.len() > 1;
        progress.start(if several { case.orders.len() as u64 + 1 } else { 1 }, "span cycles");
        let (result, set) = if several {
            let s = run_orders(
                study,
                span,
                study.ropes.direction,
                case.payload,
                &case.orders,
                None,
                progress,
            );
            progress.finish();
            let s = s?;
            (s.combined.clone(), Some(s))
        } else {
            let r = simulate_span(study, case, span, None, true);
            progress.finish();
            (r?, None)
        };
        let mut summary = Summary::of_span(study, case, choice, span, &result);
        if let Some(s) = &set {
            summary.orders_summed_max_mm = Some(s.summed_max().0 * 1e3);
            summary.per_order_max_mm = Some(s.orders.iter().map(|(o, r)| (o.m, r.max_abs_midspan * 1e3)).collect());
        }
        if worst {
            summary.phases = "worst";
        }
        Ok((summary, Simulated::Span(result, set)))
    } else {
        let result = simulate_cycle(study, case, true)?;
        let mut summary = Summary::new(study, case, choice, &result);
        if worst {
            summary.phases = "worst";
        }
        Ok((summary, Simulated::Catenary(result)))
    }
}
