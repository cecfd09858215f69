//! The sheave-wobble tolerance a friction-hoist report specifies, on the
//! study's governing criterion (docs/model.md eqs. (41a), (48), (48b)): the
//! admissible equal tolerance B on every order, and the per-order plan, both
//! keeping the governing worst case at most (1 − margin)·Y_thr, the margin
//! `criteria.tolerance_margin_percent`. The equal tolerance follows from the
//! load sweep by linearity (the worst case at B is B/A times the sweep's at
//! A); the per-order plan is the exact envelope plan under the worst-phase
//! criterion, the study-phase plan otherwise (`analysis::tolerance`).

use super::criterion::Criterion;
use super::sweep::SweepAnalysis;
use super::tolerance::{self, ThresholdPlan};
use crate::error::Result;
use crate::progress::Progress;
use crate::study::{PhaseCriterion, Study};

/// The tolerance specification of a friction-hoist report.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Specification {
    /// The governing criterion it holds on.
    pub criterion: Criterion,
    /// The required margin below the threshold [%] (`criteria.tolerance_margin_percent`).
    pub margin_percent: f64,
    /// The amplitude the tolerances keep the governing worst case under [mm]: (1 − margin)·Y_thr.
    pub required_mm: f64,
    /// The search range of every B_m [mm] (`design.tolerance_mm`).
    pub bounds_mm: (f64, f64),
    /// The weights w_m of Σ_m w_m log B_m (`criteria.tolerance_weights`).
    pub weights: Vec<f64>,
    /// The admissible equal tolerance B on every order [mm] (None: the sweep judged no case).
    pub equal_mm: Option<f64>,
    /// The payload where it binds [kg].
    pub equal_binding_load_kg: Option<f64>,
    /// The admissible equal tolerance at each payload of the sweep's range [kg, mm] (the chart).
    pub equal_by_load: Vec<(f64, f64)>,
    /// The per-order plan at `required_mm`.
    pub plan: ThresholdPlan,
    /// The orders of the plan, in its order.
    pub orders: Vec<u32>,
}

impl Specification {
    /// The per-order tolerances the specification states [mm] (the exact
    /// envelope plan under the worst-phase criterion), with each one's
    /// at-the-bound flag; empty when the solver found none.
    pub fn per_order(&self) -> Vec<(u32, f64, bool)> {
        let hi = self.bounds_mm.1;
        let named: Vec<(u32, f64)> = match &self.plan.exact {
            Some(e) => e.tolerances_mm.iter().map(|t| (t.order, t.tolerance_mm)).collect(),
            None if self.plan.status == crate::optimize::tolerance::Status::Solved => self
                .plan
                .tolerances_mm
                .iter()
                .map(|t| (t.order, t.tolerance_mm))
                .collect(),
            None => Vec::new(),
        };
        // The exact plan's final scaling (within 0.1 %) may move a bound value just below it.
        named.into_iter().map(|(m, b)| (m, b, b >= hi * (1.0 - 2e-3))).collect()
    }

    /// The worst case over the operating range at the per-order plan [mm]
    /// and its payload [kg] (the exact plan's; else the any-phase bound's).
    pub fn plan_worst(&self) -> Option<(f64, f64)> {
        match &self.plan.exact {
            Some(e) if !e.tolerances_mm.is_empty() => Some((e.worst_mm, e.worst_load_kg)),
            Some(_) => None,
            None => self
                .plan
                .binding_loads_kg
                .first()
                .map(|&l| (self.plan.worst_bound_mm, l)),
        }
    }
}

/// The specification of `study` from its load sweep `sweep`, the per-order
/// plan solved on the operating range (one envelope per load and round
/// under the worst-phase criterion).
pub fn specify(study: &Study, sweep: &SweepAnalysis, progress: &dyn Progress) -> Result<Specification> {
    let criterion = Criterion::of(study);
    let required_mm = criterion.threshold_mm * (1.0 - study.tolerance_margin);
    let a_mm = criterion.amplitude_mm;
    // The governing worst case per load at the judged amplitude.
    let mut by_load: Vec<(f64, f64)> = Vec::new();
    for r in sweep.rows.iter().filter(|r| super::sweep::judged(study, r)) {
        let (Some(m), true) = (r.max_abs_midspan_mm, (r.amplitude_mm - a_mm).abs() <= 1e-9 * a_mm) else {
            continue;
        };
        match by_load.iter_mut().find(|(l, _)| *l == r.load_kg) {
            Some(e) => e.1 = e.1.max(m),
            None => by_load.push((r.load_kg, m)),
        }
    }
    by_load.sort_by(|a, b| a.0.total_cmp(&b.0));
    let equal_by_load: Vec<(f64, f64)> = by_load
        .iter()
        .filter(|(_, w)| *w > 0.0)
        .map(|&(l, w)| (l, required_mm * a_mm / w))
        .collect();
    let binding = equal_by_load.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
    let fine = super::design::operating_study(study)?;
    let bounds_mm = (
        study.design.tolerance_range.0 * 1e3,
        study.design.tolerance_range.1 * 1e3,
    );
    let spec = tolerance::specify(&fine, &[required_mm], bounds_mm, progress)?;
    let plan = spec.plans.into_iter().next().ok_or_else(|| crate::Error::Simulation {
        time_s: None,
        reason: "the tolerance solver returned no plan".into(),
    })?;
    debug_assert!(study.phase_criterion == PhaseCriterion::Study || plan.exact.is_some());
    Ok(Specification {
        criterion,
        margin_percent: study.tolerance_margin * 100.0,
        required_mm,
        bounds_mm,
        weights: study.tolerance_weights.clone(),
        equal_mm: binding.map(|b| b.1),
        equal_binding_load_kg: binding.map(|b| b.0),
        equal_by_load,
        plan,
        orders: spec.orders,
    })
}
