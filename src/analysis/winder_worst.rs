//! A drum winder at the worst wobble phase (docs/model.md eqs. (51)–(52),
//! (48b)): both spans are transverse and linear in the wobble, so each span
//! in each direction is one integration of its 2M forcing columns
//! (`solve::span_envelope`), which gives every order alone and all orders
//! together at their worst phases (a bound for any phases) and at the
//! study's; the admissible equal tolerance follows from the envelope at 1 mm
//! per order, and the per-order tolerances from the exact plan on the
//! envelope by constraint generation.

use super::tolerance::{PointWorst, generate_plan};
use crate::error::Result;
use crate::model::excitation::Order;
use crate::model::tension::Direction;
use crate::progress::Progress;
use crate::solve::Case;
use crate::solve::span_cycle::SpanKind;
use crate::solve::span_envelope::simulate_span_envelope;
use crate::study::Study;
use rayon::prelude::*;

/// One span in one direction at the worst phases.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WorstSpan {
    /// The span.
    pub span: SpanKind,
    /// The direction of the analysed conveyance.
    pub direction: Direction,
    /// The wobble orders.
    pub orders: Vec<u32>,
    /// All orders together at the study's amplitudes and their worst phases [mm].
    pub worst_mm: f64,
    /// When [s].
    pub time_s: f64,
    /// The phases that reach it [deg].
    pub phases_deg: Vec<f64>,
    /// Each order alone at its study amplitude and worst phase [mm].
    pub per_order_mm: Vec<f64>,
    /// All orders at the study's phases, from the same columns [mm].
    pub study_mm: f64,
    /// max_t Σ_m Z_m(t) with every order at 1 mm [mm per mm]: the worst case per mm of an equal
    /// tolerance on every order.
    pub equal_gain: f64,
    /// Z_m at the instant of that maximum [mm per mm]: the first cut of the exact plan.
    pub equal_cut: Vec<f64>,
}

impl WorstSpan {
    /// The largest equal wobble amplitude B on every order [mm] that keeps
    /// the span under `limit_mm` for any phases.
    pub fn admissible_equal_mm(&self, limit_mm: f64) -> f64 {
        limit_mm / self.equal_gain
    }
}

/// Every span in both directions: a drum winder's spans, in report order.
pub fn every_span() -> Vec<(SpanKind, Direction)> {
    SpanKind::ALL
        .iter()
        .flat_map(|&s| Direction::ALL.map(|d| (s, d)))
        .collect()
}

/// The spans and directions `jobs` at `payload`, all runs in one parallel
/// pool; with unequal study amplitudes a second envelope at 1 mm per order
/// gives the equal-amplitude gain.
pub fn worst_spans(
    study: &Study,
    payload: f64,
    jobs: &[(SpanKind, Direction)],
    progress: &dyn Progress,
) -> Result<Vec<WorstSpan>> {
    let orders = study.active_orders();
    let top = orders.iter().map(|o| o.amplitude).fold(0.0, f64::max);
    let equal = orders.iter().all(|o| (o.amplitude - top).abs() <= 1e-12 * top);
    progress.start(jobs.len() as u64, "worst-phase envelopes");
    let out: Result<Vec<WorstSpan>> = jobs
        .par_iter()
        .map(|&(span, direction)| {
            let s = study.in_direction(direction);
            let case = Case {
                payload,
                orders: orders.clone(),
            };
            let env = simulate_span_envelope(&s, &case, span, None)?;
            let (equal_gain, equal_cut) = if equal {
                (env.worst.max / top, env.worst_unit.iter().map(|z| z * 1e3).collect())
            } else {
                let unit = Case {
                    payload,
                    orders: orders.iter().map(|o| Order { amplitude: 1e-3, ..*o }).collect(),
                };
                let u = simulate_span_envelope(&s, &unit, span, None)?;
                (u.worst.max / 1e-3, u.worst_unit.iter().map(|z| z * 1e3).collect())
            };
            progress.advance();
            Ok(WorstSpan {
                span,
                direction,
                orders: orders.iter().map(|o| o.m).collect(),
                worst_mm: env.worst.max * 1e3,
                time_s: env.worst.time,
                phases_deg: env.worst.phases.iter().map(|p| p.to_degrees()).collect(),
                per_order_mm: env.worst_per_order.iter().map(|p| p.max * 1e3).collect(),
                study_mm: env.study.max * 1e3,
                equal_gain,
                equal_cut,
            })
        })
        .collect();
    progress.finish();
    out
}

/// The exact per-order tolerance plan of one span for any phases.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ExactSpanPlan {
    /// The span.
    pub span: SpanKind,
    /// Amplitude limit Y_thr [mm].
    pub limit_mm: f64,
    /// The wobble orders.
    pub orders: Vec<u32>,
    /// `converged`, `iteration_limit`, or why the solver found none.
    pub status: String,
    /// The admissible tolerances B_m [mm] (empty when none was found).
    pub tolerances_mm: Vec<f64>,
    /// Each tolerance at the upper bound of its search.
    pub at_upper_bound: Vec<bool>,
    /// The worst case over all phases and both directions at the answer [mm].
    pub worst_mm: f64,
    /// The direction that reaches it.
    pub worst_direction: Direction,
    /// Solve–check rounds and the cuts of the last solve.
    pub rounds: usize,
    /// Cuts of the last solve.
    pub cuts: usize,
}

/// The plans of `spans` when the exact plan could not be made: no
/// tolerances, the reason as the status.
pub fn failed_plans(spans: &[WorstSpan], limit_mm: f64, why: &str) -> Vec<ExactSpanPlan> {
    SpanKind::ALL
        .iter()
        .filter_map(|&span| spans.iter().find(|w| w.span == span))
        .map(|w| ExactSpanPlan {
            span: w.span,
            limit_mm,
            orders: w.orders.clone(),
            status: format!("could not be solved: {why}"),
            tolerances_mm: Vec::new(),
            at_upper_bound: Vec::new(),
            worst_mm: f64::NAN,
            worst_direction: w.direction,
            rounds: 0,
            cuts: 0,
        })
        .collect()
}

/// The exact plan of each span (docs/model.md eq. (48b)): Σ_m Z_m(t) B_m ≤
/// `limit_mm` at every instant of both directions, maximising Σ log B_m
/// within `bounds_mm`, by constraint generation from the equal-amplitude
/// cuts of `spans`; each round runs both directions' envelopes at the
/// answer.
pub fn exact_plans(
    study: &Study,
    payload: f64,
    spans: &[WorstSpan],
    limit_mm: f64,
    bounds_mm: (f64, f64),
) -> Result<Vec<ExactSpanPlan>> {
    let mut out = Vec::new();
    for span in SpanKind::ALL {
        let of: Vec<&WorstSpan> = spans.iter().filter(|s| s.span == span).collect();
        let Some(first) = of.first() else { continue };
        let orders = first.orders.clone();
        let base = study.active_orders();
        let check = |b: &[f64]| -> Result<Vec<PointWorst>> {
            of.par_iter()
                .map(|w| {
                    let case = Case {
                        payload,
                        orders: base
                            .iter()
                            .zip(b)
                            .map(|(o, &bm)| Order {
                                amplitude: bm * 1e-3,
                                ..*o
                            })
                            .collect(),
                    };
                    let e = simulate_span_envelope(&study.in_direction(w.direction), &case, span, None)?;
                    Ok(PointWorst {
                        max_mm: e.worst.max * 1e3,
                        cut: e.worst_unit.iter().map(|z| z * 1e3).collect(),
                        phases_deg: e.worst.phases.iter().map(|p| p.to_degrees()).collect(),
                    })
                })
                .collect()
        };
        let cuts: Vec<Vec<f64>> = of.iter().map(|w| w.equal_cut.clone()).collect();
        let n = orders.len();
        let g = generate_plan(&cuts, limit_mm, &vec![1.0; n], &vec![bounds_mm; n], &check)?;
        out.push(ExactSpanPlan {
            span,
            limit_mm,
            // The final scaling (to within 0.1 % of the threshold) may move
            // a value the bound limits just below it.
            at_upper_bound: g
                .tolerances_mm
                .iter()
                .map(|&b| b >= bounds_mm.1 * (1.0 - 2e-3))
                .collect(),
            orders,
            status: g.status,
            worst_direction: of.get(g.worst_point).map_or(Direction::Lifting, |w| w.direction),
            tolerances_mm: g.tolerances_mm,
            worst_mm: g.worst_mm,
            rounds: g.rounds,
            cuts: g.cuts,
        });
    }
    Ok(out)
}
