//! `hoist run` for a drum winder: the catenary (at l_c/2) and the vertical
//! rope (at l_v(t)/2), lifting and lowering, each wobble order alone and
//! all together, under the study's phase law and the other one; the totals
//! of the single-order histories ([P19] eq. (22)); tolerance curves; the
//! admissible equal wobble amplitude; per-order tolerances for any phase;
//! the convergence ladder; the design searches of a `[design]` section
//! (`analysis::winder_design`); and the verdicts.

use super::convergence::{self, Check};
use super::span_loads::{AtLoad, LoadMaximum, governing, maxima_at};
use super::verdict::{self, Judged, Verdict};
use super::{Laps, StudyInfo, TensionSection};
use crate::error::Result;
use crate::model::excitation::PhaseLaw;
use crate::model::tension::Direction;
use crate::optimize::tolerance::{TolerancePlan, admissible_tolerances};
use crate::progress::Progress;
use crate::solve::Case;
use crate::solve::span_cycle::SpanKind;
use crate::study::{Revision, Study};
use crate::sweep::orders::{OrderSet, run_order_sets};

/// The other phase law (for the comparison table).
pub fn other_law(law: PhaseLaw) -> PhaseLaw {
    match law {
        PhaseLaw::RopeTravel => PhaseLaw::Paper,
        PhaseLaw::Paper => PhaseLaw::RopeTravel,
    }
}

/// Per-order tolerances of one span for any phase between the orders.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AnyPhase {
    /// The span the tolerances hold for.
    pub span: SpanKind,
    /// Amplitude limit of the span Y_thr [mm].
    pub limit_mm: f64,
    /// The wobble orders (the columns of the gains).
    pub orders: Vec<u32>,
    /// g_m per direction [mm per mm].
    pub gains_mm_per_mm_by_direction: Vec<Vec<f64>>,
    /// The admissible tolerances B_m [mm] (docs/model.md eq. (48)); its binding rows index the
    /// directions.
    pub plan: TolerancePlan,
    /// The directions whose constraint is active at the answer.
    pub binding_directions: Vec<Direction>,
}

/// The range searched for each per-order tolerance B_m [mm]: a value at
/// the upper end means the order is not what limits the span.
pub const TOLERANCE_BOUNDS_MM: (f64, f64) = (0.01, 10.0);

/// Per-order tolerances B_m that keep each span under `limit` [m] for any
/// phase between the orders: Clarabel on the gains g_m = max|w_m| / A_m of
/// both directions (Σ_m g_m B_m ≤ limit, maximise Σ log B_m; docs/model.md
/// eq. (48)), B_m within [`TOLERANCE_BOUNDS_MM`].
pub fn any_phase_plans(sets: &[OrderSet], limit: f64) -> Vec<AnyPhase> {
    let mut out = Vec::new();
    for span in SpanKind::ALL {
        let of: Vec<&OrderSet> = sets.iter().filter(|s| s.span == span).collect();
        let Some(first) = of.first() else { continue };
        let gains: Vec<Vec<f64>> = of
            .iter()
            .map(|set| {
                set.orders
                    .iter()
                    .map(|(ord, r)| r.max_abs_midspan / ord.amplitude)
                    .collect()
            })
            .collect();
        let n = first.orders.len();
        let plan = admissible_tolerances(&gains, limit * 1e3, &vec![1.0; n], &vec![TOLERANCE_BOUNDS_MM; n]);
        out.push(AnyPhase {
            span,
            limit_mm: limit * 1e3,
            orders: first.orders.iter().map(|(ord, _)| ord.m).collect(),
            binding_directions: plan.binding_loads.iter().map(|&k| of[k].direction).collect(),
            gains_mm_per_mm_by_direction: gains,
            plan,
        });
    }
    out
}

/// Everything `hoist run` computes for a drum winder.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WinderRun {
    /// The study that was run.
    pub study: StudyInfo,
    /// The governing load [kg]: with a load sweep its largest maximum inside
    /// the operating range, else the analysis load with the largest maximum
    /// on the criterion; the result sets, tolerance plans and convergence
    /// checks below are at it.
    pub payload_kg: f64,
    /// The load sweep of a study with a `[sweep]` section (docs/model.md eq. (41c)).
    pub sweep: Option<super::winder_sweep::WinderSweep>,
    /// Every analysis load (`analysis.loads_kg`), span and direction on the
    /// amplitude criterion: what the verdicts judge.
    pub loads: Vec<LoadMaximum>,
    /// The study's phase law.
    pub phase_law: PhaseLaw,
    /// The other phase law, for the comparison table.
    pub other_law: PhaseLaw,
    /// Span × direction under the study's phase law, in report order.
    pub sets: Vec<OrderSet>,
    /// The same under the other phase law (empty unless the study asks for
    /// the comparison: `reference.compare_phase_laws`).
    pub other_sets: Vec<OrderSet>,
    /// Convergence checks of both spans in both directions (docs/model.md eq. (47)).
    pub convergence: Vec<Check>,
    /// The order-sensitivity tables of the catenary and the vertical rope
    /// at the governing load (`excitation.sensitivity_orders`; empty when
    /// 0), or why one could not be made.
    pub order_sensitivity: Vec<std::result::Result<super::order_sensitivity::OrderSensitivity, String>>,
    /// Equal wobble amplitudes of the tolerance curves [m].
    pub tolerance_amplitudes: Vec<f64>,
    /// Per-order tolerances of each span for any phase between the orders.
    pub any_phase: Vec<AnyPhase>,
    /// The wobble phases the verdicts judge (`criteria.phases`).
    pub phases: crate::study::PhaseCriterion,
    /// Under the worst-phase criterion: each span in each direction at the worst phases (empty
    /// otherwise).
    pub worst_phase: Vec<super::winder_worst::WorstSpan>,
    /// Under the worst-phase criterion: the exact per-order tolerance plan of each span on the
    /// envelope (docs/model.md eq. (48b); empty otherwise).
    pub exact_plans: Vec<super::winder_worst::ExactSpanPlan>,
    /// The rope tensions of the baseline design.
    pub tension: TensionSection,
    /// The verdicts: each span's amplitude, convergence, then the rope-tension criteria.
    pub verdicts: Vec<Verdict>,
    /// The design searches of a study with a `[design]` section.
    pub design: Option<super::winder_design::WinderDesign>,
    /// The emergency stops of a study with `[stops]` at the governing load
    /// (its worse direction; docs/model.md eq. (3c)).
    pub stops: Option<super::stops::StopScan>,
    /// The same at every other analysis load.
    pub stops_by_load: Vec<super::stops::StopScan>,
    /// Wall time per step [s].
    pub steps: Vec<(String, f64)>,
}

/// The amplitude verdict of one span over every analysis load and both
/// directions (`maxima`): all orders together at the worst phases or at
/// the study's, with the distance proportion and the admissible equal
/// wobble amplitude (rounded down) in the detail.
pub(super) fn span_verdict(
    study: &Study,
    span: SpanKind,
    maxima: &[LoadMaximum],
    failed: &[super::winder_sweep::FailedLoad],
) -> Verdict {
    let thr = study.amplitude_threshold;
    let worst = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    let phases = if worst {
        "any wobble phases"
    } else {
        "the study's wobble phases"
    };
    let of: Vec<&LoadMaximum> = maxima.iter().filter(|m| m.span == span).collect();
    let judged: Vec<Judged> = of
        .iter()
        .map(|m| Judged {
            case: format!(
                "load {} kg, {}{}",
                crate::output::num(m.load_kg),
                m.direction.name(),
                if worst {
                    ", all orders at their worst phases"
                } else {
                    ""
                }
            ),
            max: Ok((m.max_mm * 1e-3, m.time_s)),
        })
        .chain(failed.iter().map(|f| Judged {
            case: format!("load {} kg", crate::output::num(f.load_kg)),
            max: Err(f.reason.clone()),
        }))
        .collect();
    let b = of
        .iter()
        .map(|m| m.admissible_equal_mm * 1e-3)
        .fold(f64::INFINITY, f64::min);
    let mut v = verdict::amplitude(
        &format!("{}_amplitude", span.name()),
        format!(
            "{} midpoint amplitude ≤ {} (all orders together, {phases})",
            span.name(),
            study.threshold_text()
        ),
        thr,
        &judged,
    );
    let top = v.value.unwrap_or(0.0) * 1e-3;
    let of = study
        .distance_proportion
        .map_or(crate::study::ProportionOf::HalfSpacing, |p| p.1);
    v.detail.push_str(&format!(
        "; {:.2} % of {}; equal wobble amplitudes up to B = {} mm keep it under the limit ({phases})",
        100.0 * top / of.reference(study.rope_spacing),
        of.symbol(),
        crate::output::floor_text(b * 1e3, 2)
    ));
    v
}

/// Run the drum-winder analysis of `study`.
pub fn run(study: &Study, progress: &dyn Progress) -> Result<WinderRun> {
    let mut laps = Laps::start();
    let worst_criterion = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    let thr = study.amplitude_threshold;
    // 0. every analysis load on the criterion; the detailed sets, plans and
    //    convergence follow at the governing one
    let orders = study.active_orders();
    let pairs = |s| {
        super::winder_worst::every_span()
            .into_iter()
            .map(|(span, d)| (s, span, d))
            .collect::<Vec<(&Study, SpanKind, Direction)>>()
    };
    let mut loads: Vec<f64> = study.analysis_loads.clone();
    loads.sort_by(f64::total_cmp);
    loads.dedup();
    let mut worst_by_load = Vec::new();
    let mut sets_by_load = Vec::new();
    let mut maxima = Vec::new();
    for &load in &loads {
        let (m, at) = maxima_at(study, load, &super::winder_worst::every_span(), progress)?;
        maxima.extend(m);
        match at {
            AtLoad::Worst(w) => worst_by_load.push((load, w)),
            AtLoad::Sets(s) => sets_by_load.push((load, s)),
        }
    }
    laps.lap(if worst_criterion {
        "worst-phase envelopes at every analysis load"
    } else {
        "per-order runs at every analysis load"
    });
    // 0b. the load sweep (the governing criterion when the study has one)
    let sweep = if study.sweep_requested {
        let s = super::winder_sweep::run(study, progress);
        laps.lap("load sweep");
        Some(s)
    } else {
        None
    };
    let payload = match sweep.as_ref().and_then(|s| s.governing(study)) {
        Some(m) => m.load_kg,
        None => governing(&maxima).map_or(study.payload_range.0, |m| m.load_kg),
    };
    if !loads.contains(&payload) {
        // the sweep's governing load: its detailed runs
        match maxima_at(study, payload, &super::winder_worst::every_span(), progress)?.1 {
            AtLoad::Worst(w) => worst_by_load.push((payload, w)),
            AtLoad::Sets(s) => sets_by_load.push((payload, s)),
        }
    }
    // 1. per-order runs, both spans and directions, under the study's
    //    phase law and (for the comparison table) the other one, in one
    //    parallel pool
    //    (the study's law at the governing load is step 0's under the
    //    study-phase criterion)
    let other = study.derived([Revision::PhaseLaw(other_law(study.phase_law))])?;
    let reused = sets_by_load.into_iter().find(|(l, _)| *l == payload).map(|(_, s)| s);
    // The other law only when the study asks for the comparison.
    let compare = study.reference.compare_phase_laws;
    let both: Vec<(&Study, SpanKind, Direction)> = (if reused.is_some() { Vec::new() } else { pairs(study) })
        .into_iter()
        .chain(if compare { pairs(&other) } else { Vec::new() })
        .collect();
    let what = if compare {
        "per-order runs (both phase laws)"
    } else {
        "per-order runs"
    };
    progress.start((both.len() * (orders.len() + 1)) as u64, what);
    let mut ran = run_order_sets(&both, payload, &orders, None, progress)?;
    progress.finish();
    let (sets, other_sets) = match reused {
        Some(own) => (own, ran),
        None => {
            let other_sets = ran.split_off(SpanKind::ALL.len() * Direction::ALL.len());
            (ran, other_sets)
        }
    };
    laps.lap(what);

    // 2. under the worst-phase criterion: every span and direction at the
    //    worst phases (the governing load's, from step 0), and the exact
    //    per-order plans on the envelope
    let (worst_phase, exact_plans) = if worst_criterion {
        let w = worst_by_load
            .into_iter()
            .find(|(l, _)| *l == payload)
            .map(|(_, w)| w)
            .unwrap_or_default();
        // A plan that cannot be solved is reported, not fatal.
        let plans = super::winder_worst::exact_plans(study, payload, &w, thr * 1e3, TOLERANCE_BOUNDS_MM)
            .unwrap_or_else(|e| super::winder_worst::failed_plans(&w, thr * 1e3, &e.to_string()));
        laps.lap("exact tolerance plans");
        (w, plans)
    } else {
        (Vec::new(), Vec::new())
    };

    // 3. convergence: modes and tolerance, the criterion's maximum
    let case = Case {
        payload,
        orders: study.active_orders(),
    };
    let known: Vec<(SpanKind, Direction, f64)> = if worst_criterion {
        worst_phase.iter().map(|w| (w.span, w.direction, w.worst_mm)).collect()
    } else {
        sets.iter()
            .map(|s| (s.span, s.direction, s.combined.max_abs_midspan * 1e3))
            .collect()
    };
    let conv = convergence::spans(study, &case, &super::winder_worst::every_span(), &known, progress)?;
    laps.lap("convergence");
    // 3a. emergency stops: the brake anywhere in the shaft, at the
    //     governing load and at every other analysis load
    let (stops, stops_by_load) = match &study.stops {
        Some(spec) => {
            progress.note(&format!(
                "emergency stops: the brake at {} positions over the shaft, at {} load{}",
                spec.positions,
                loads.len() + usize::from(!loads.contains(&payload)),
                if loads.len() == 1 && loads.contains(&payload) {
                    ""
                } else {
                    "s"
                }
            ));
            let s = super::winder_stops::scans(study, spec, payload, &known, &maxima);
            laps.lap("emergency stops");
            s
        }
        None => (None, Vec::new()),
    };
    // 3b. the order-sensitivity tables (`excitation.sensitivity_orders`):
    //     each span in its direction of the larger amplitude at the
    //     governing load, both spans in parallel
    let order_sensitivity = if study.sensitivity_orders > 0 {
        progress.note(&format!(
            "order sensitivity: orders 1…{} on both spans",
            study.sensitivity_orders
        ));
        let table = |span: SpanKind| {
            let direction = known
                .iter()
                .filter(|k| k.0 == span)
                .max_by(|a, b| a.2.total_cmp(&b.2))
                .map_or(study.ropes.direction, |k| k.1);
            let case = format!(
                "the governing load, {} kg, {}",
                crate::output::num(payload),
                direction.name()
            );
            super::order_sensitivity::winder(
                &study.in_direction(direction),
                payload,
                span,
                study.sensitivity_orders,
                &case,
            )
            .map_err(|e| format!("the {} span: {e}", span.name()))
        };
        let (a, b) = rayon::join(|| table(SpanKind::Catenary), || table(SpanKind::Vertical));
        laps.lap("order sensitivity");
        vec![a, b]
    } else {
        Vec::new()
    };

    // 4. verdicts
    let mut verdicts: Vec<Verdict> = SpanKind::ALL
        .iter()
        .map(|&span| {
            let mut v = span_verdict(study, span, &maxima, &[]);
            if sweep.is_some() {
                // a sample of the range, labelled so it is not read as the answer
                v.title = format!(
                    "analysis loads only (the load sweep is the governing criterion): {}",
                    v.title
                );
            }
            v
        })
        .collect();
    if let Some(s) = &sweep {
        verdicts.push(super::winder_sweep::verdict(study, s));
    }
    verdicts.push(convergence::verdict(&conv, study.convergence_limit));
    if let Some(spec) = &study.stops {
        verdicts.extend(super::stops::verdicts(study, spec, stops.as_ref(), &stops_by_load));
    }
    let tension = TensionSection::of(study);
    verdicts.extend(super::tension_verdicts(study, &tension.baseline));
    // 5. the design searches (their answers are the report's recommended
    //    change, not verdicts of the current design; `hoist optimize` judges them)
    let design = if study.design_requested {
        let d = super::winder_design::searches(study, progress)?;
        laps.lap("design searches");
        Some(d)
    } else {
        None
    };
    Ok(WinderRun {
        design,
        stops,
        stops_by_load,
        study: StudyInfo::of(study),
        payload_kg: payload,
        sweep,
        loads: maxima,
        phase_law: study.phase_law,
        other_law: other.phase_law,
        any_phase: any_phase_plans(&sets, thr),
        phases: study.phase_criterion,
        worst_phase,
        exact_plans,
        tolerance_amplitudes: study.tolerance_curve_amplitudes(),
        sets,
        other_sets,
        convergence: conv,
        order_sensitivity,
        tension,
        verdicts,
        steps: laps.steps,
    })
}
