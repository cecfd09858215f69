//! Per-order histories of one span and their totals (P19 §4, eq. (22)):
//! each wobble order simulated alone, the summed history |Σ_m w_m(t)|, the
//! simulation under the combined excitation (equal to the sum for this
//! linear model, up to the integration error: a check), and the tolerance
//! curves — total and "distance proportion" against time for other
//! wobble amplitudes B (P19 Figs. 11–12), by linear scaling of the orders.
//!
//! Distance proportion (docs/model.md eq. (42)), both definitions:
//! * `half_spacing`: P = w_sum/(d/2) × 100 % (reproduces P19's thresholds);
//! * `spacing`: P = w_sum/d × 100 %.

use crate::error::Result;
use crate::model::excitation::Order;
use crate::model::tension::Direction;
use crate::progress::Progress;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, SpanResult, simulate_span};
use crate::study::Study;
use rayon::prelude::*;

/// The runs of one span in one direction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderSet {
    /// The span.
    pub span: SpanKind,
    /// The direction of the analysed conveyance.
    pub direction: Direction,
    /// Sine modes used.
    pub modes: usize,
    /// Each order alone at its study amplitude.
    pub orders: Vec<(Order, SpanResult)>,
    /// All orders together.
    pub combined: SpanResult,
}

/// Maximum of |Σ_m s_m w_m(t)| and its time: the largest sample, refined
/// by the parabola through it and its neighbours (the samples are 0.01 s
/// apart, so a plain sample maximum would lose (ω·Δt)²/8, ~2 % at 6 Hz).
fn max_abs_sum(runs: &[(Order, SpanResult)], scale: &dyn Fn(&Order) -> f64) -> (f64, f64) {
    let len = runs.iter().map(|(_, r)| r.history.len()).min().unwrap_or(0);
    let w = |k: usize| -> f64 { runs.iter().map(|(o, r)| scale(o) * r.history[k].midspan).sum() };
    let t = |k: usize| runs[0].1.history[k].t;
    let Some(k) = (0..len).max_by(|&a, &b| w(a).abs().total_cmp(&w(b).abs())) else {
        return (0.0, 0.0);
    };
    let peak = w(k).abs();
    if k == 0 || k + 1 >= len {
        return (peak, t(k));
    }
    let (a, b, c) = (w(k - 1).abs(), peak, w(k + 1).abs());
    let curvature = a - 2.0 * b + c;
    if curvature >= 0.0 {
        return (peak, t(k));
    }
    // Vertex of the parabola through (−1, a), (0, b), (1, c).
    let s = (0.5 * (a - c) / curvature).clamp(-0.5, 0.5);
    let refined = b - 0.25 * (a - c) * s;
    (refined.max(peak), t(k) + s * (t(k + 1) - t(k)))
}

impl OrderSet {
    /// Sample times [s] shared by all histories.
    pub fn times(&self) -> Vec<f64> {
        self.combined.history.iter().map(|s| s.t).collect()
    }

    /// Eq. (22): max_t |Σ_m w_m(t)| at the study amplitudes [m] and its time [s].
    pub fn summed_max(&self) -> (f64, f64) {
        max_abs_sum(&self.orders, &|_| 1.0)
    }

    /// Σ_m w_m(t) at the study amplitudes [m].
    pub fn summed_at_study(&self) -> Vec<f64> {
        let len = self.orders.iter().map(|(_, r)| r.history.len()).min().unwrap_or(0);
        (0..len)
            .map(|k| self.orders.iter().map(|(_, r)| r.history[k].midspan).sum())
            .collect()
    }

    /// Σ_m w_m(t) with every order at amplitude `b` [m] (linear scaling).
    pub fn summed_at(&self, b: f64) -> Vec<f64> {
        let len = self.orders.iter().map(|(_, r)| r.history.len()).min().unwrap_or(0);
        (0..len)
            .map(|k| {
                self.orders
                    .iter()
                    .map(|(o, r)| b / o.amplitude * r.history[k].midspan)
                    .sum()
            })
            .collect()
    }

    /// max_t |Σ_m w_m(t)| with every order at amplitude `b` [m].
    pub fn summed_max_at(&self, b: f64) -> f64 {
        max_abs_sum(&self.orders, &|o| b / o.amplitude).0
    }
}

/// Distance proportion P [%] of a lateral amplitude `w` [m] for rope
/// spacing `d` [m]: against half the spacing (P19's reading) or the spacing.
pub fn distance_proportion(w: f64, d: f64, half_spacing: bool) -> f64 {
    use crate::study::ProportionOf;
    let of = if half_spacing {
        ProportionOf::HalfSpacing
    } else {
        ProportionOf::Spacing
    };
    100.0 * w.abs() / of.reference(d)
}

/// Run each of `orders` alone and all together on `span` in `direction`
/// at `payload`, with `modes` sine modes (None: the study's), in parallel;
/// histories at the study's output interval. `progress` advances once per
/// finished run (orders + 1 of them); the caller starts and finishes it.
pub fn run_orders(
    study: &Study,
    span: SpanKind,
    direction: Direction,
    payload: f64,
    orders: &[Order],
    modes: Option<usize>,
    progress: &dyn Progress,
) -> Result<OrderSet> {
    let mut sets = run_order_sets(&[(study, span, direction)], payload, orders, modes, progress)?;
    Ok(sets.pop().expect("one set asked for"))
}

/// [`run_orders`] for several (study, span, direction) sets at once, every
/// run of every set in one parallel pool (so that no core waits for the
/// longest run of a set), the sets returned in the order asked for.
/// `progress` advances once per finished run (sets × (orders + 1)); when
/// several runs fail, the error is one of theirs (not necessarily the
/// first in set order), naming its span, direction and phase law.
pub fn run_order_sets(
    sets: &[(&Study, SpanKind, Direction)],
    payload: f64,
    orders: &[Order],
    modes: Option<usize>,
    progress: &dyn Progress,
) -> Result<Vec<OrderSet>> {
    let studies: Vec<Study> = sets.iter().map(|&(s, _, d)| s.in_direction(d)).collect();
    let mut cases: Vec<Vec<Order>> = orders.iter().map(|o| vec![*o]).collect();
    cases.push(orders.to_vec());
    let combined_index = cases.len() - 1;
    // Every (set, case) pair; the vertical rope's runs (the long ones)
    // first, so that the pool tends to end on short ones (rayon's work
    // stealing takes from both ends, so this is a hint, not an order).
    let mut tasks: Vec<(usize, usize)> = (0..sets.len())
        .flat_map(|k| (0..cases.len()).map(move |c| (k, c)))
        .collect();
    tasks.sort_by_key(|&(k, _)| sets[k].1 != SpanKind::Vertical);
    let results: Vec<((usize, usize), Result<SpanResult>)> = tasks
        .par_iter()
        .map(|&(k, c)| {
            let case = Case {
                payload,
                orders: cases[c].clone(),
            };
            let r = simulate_span(&studies[k], &case, sets[k].1, modes, true);
            progress.advance();
            // A failed run says which of the set it was.
            let r = r.map_err(|e| match e {
                crate::error::Error::Simulation { time_s, reason } => crate::error::Error::Simulation {
                    time_s,
                    reason: format!(
                        "{} {} ({} phase law), {}: {reason}",
                        sets[k].1.name(),
                        sets[k].2.name(),
                        studies[k].phase_law.name(),
                        if c == combined_index {
                            "all orders together".to_string()
                        } else {
                            format!("order {} alone", cases[c][0].m)
                        }
                    ),
                },
                other => other,
            });
            ((k, c), r)
        })
        .collect();
    let mut by_set: Vec<Vec<Option<SpanResult>>> = vec![vec![None; cases.len()]; sets.len()];
    for ((k, c), r) in results {
        by_set[k][c] = Some(r?);
    }
    Ok(by_set
        .into_iter()
        .zip(sets.iter().zip(&studies))
        .map(|(mut runs, (&(_, span, direction), s))| {
            let combined = runs.pop().flatten().expect("every run of the set finished");
            let used = modes.unwrap_or(match span {
                SpanKind::Vertical => s.vertical.modes,
                SpanKind::Catenary => s.modes,
            });
            OrderSet {
                span,
                direction,
                modes: used,
                orders: orders.iter().copied().zip(runs.into_iter().flatten()).collect(),
                combined,
            }
        })
        .collect())
}
