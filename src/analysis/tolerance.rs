//! The sheave-wobble tolerance specification of a friction hoist
//! (docs/model.md eq. (48)): per-order gains over the operating payload range
//! from a load sweep at 1 mm per order, the largest admissible tolerances by
//! Clarabel for each threshold, and a time-domain confirmation under the
//! combined excitation at the binding loads.
//!
//! Under the worst-phase criterion the gains are each order's worst-phase
//! maximum max_t Z_m (eq. (52)), so Σ_m g_m B_m ≤ threshold bounds the
//! response for any phases (it bounds Σ_m B_m Z_m(t) at every instant), and
//! the confirmation is the worst over all phases at the answer. Under the
//! study's phases the gains are the single-order maxima at those phases, and
//! the plan holds for those phases only.

use crate::error::{Error, Result};
use crate::model::excitation::Order;
use crate::optimize::tolerance::{Status, TolerancePlan, admissible_tolerances};
use crate::progress::Progress;
use crate::solve::envelope::simulate_envelope;
use crate::solve::{Case, simulate_cycle};
use crate::study::PhaseCriterion;
use crate::study::Study;

/// One order's tolerance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderTolerance {
    pub order: u32,
    pub tolerance_mm: f64,
}

/// The combined-excitation run at one binding load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Confirmation {
    pub load_kg: f64,
    pub combined_max_mm: f64,
    pub within_threshold: bool,
}

/// The plan at one threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ThresholdPlan {
    pub threshold_mm: f64,
    pub status: Status,
    pub tolerances_mm: Vec<OrderTolerance>,
    pub binding_loads_kg: Vec<f64>,
    /// Each tolerance at its upper bound (a manufacturing limit binds, not the rope).
    pub at_upper_bound: Vec<bool>,
    pub worst_bound_mm: f64,
    pub confirmation: Vec<Confirmation>,
}

impl ThresholdPlan {
    /// Solved, and every confirmation run stays under the threshold.
    pub fn passes(&self) -> bool {
        self.status == Status::Solved && self.confirmation.iter().all(|c| c.within_threshold)
    }
}

/// The whole specification.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ToleranceSpec {
    /// The payload grid of the gains [kg].
    pub loads_kg: Vec<f64>,
    pub orders: Vec<u32>,
    /// g_m(load) [mm per mm], loads × orders.
    pub gains: Vec<Vec<f64>>,
    /// Bounds of every B_m [mm].
    pub bounds_mm: (f64, f64),
    pub plans: Vec<ThresholdPlan>,
}

/// At most this many binding loads are confirmed in the time domain.
const CONFIRMED_LOADS: usize = 5;

/// Gains of each order alone at 1 mm over the operating loads of `s` (the
/// operating study), then a plan per threshold [mm] within `bounds_mm`.
pub fn specify(s: &Study, thresholds: &[f64], bounds_mm: (f64, f64), progress: &dyn Progress) -> Result<ToleranceSpec> {
    let orders: Vec<u32> = s.active_orders().iter().map(|o| o.m).collect();
    let mut g = s.clone();
    g.sweep.orders = orders.clone();
    g.sweep.amplitudes = vec![1e-3];
    g.sweep.combined = false;
    g.sweep.phase_samples = 0;
    let rows = crate::sweep::load::run(&g, true, progress);
    let loads = g.sweep.loads.clone();
    let mut gains = vec![vec![f64::NAN; orders.len()]; loads.len()];
    let mut failed = Vec::new();
    for r in &rows {
        let (Some(k), Some(j)) = (
            loads.iter().position(|l| (l - r.load_kg).abs() < 1e-9),
            orders.iter().position(|m| m.to_string() == r.order),
        ) else {
            continue;
        };
        match r.max_abs_midspan_mm {
            Some(v) => gains[k][j] = v / r.amplitude_mm,
            None => failed.push(format!("{} kg order {}: {}", r.load_kg, r.order, r.status)),
        }
    }
    if !failed.is_empty() {
        return Err(Error::Simulation {
            time_s: None,
            reason: format!("gain sweep cases failed: {}", failed.join("; ")),
        });
    }
    let weights = vec![1.0; orders.len()];
    let bounds = vec![bounds_mm; orders.len()];
    let mut plans = Vec::new();
    for &thr in thresholds {
        let plan: TolerancePlan = admissible_tolerances(&gains, thr, &weights, &bounds);
        let mut confirmation = Vec::new();
        if plan.status == Status::Solved {
            for &k in plan.binding_loads.iter().take(CONFIRMED_LOADS) {
                let case = Case {
                    payload: loads[k],
                    orders: orders
                        .iter()
                        .zip(&plan.tolerances)
                        .map(|(&m, b)| Order::new(m, b * 1e-3))
                        .collect(),
                };
                // Under the worst-phase criterion the confirmation is the
                // worst over all phases (docs/model.md eq. (52)).
                let max = match s.phase_criterion {
                    PhaseCriterion::Worst => simulate_envelope(s, &case, &[])?.worst.max,
                    PhaseCriterion::Study => simulate_cycle(s, &case, false)?.max_abs_midspan,
                };
                confirmation.push(Confirmation {
                    load_kg: loads[k],
                    combined_max_mm: max * 1e3,
                    within_threshold: max * 1e3 <= thr * (1.0 + 1e-6),
                });
            }
        }
        plans.push(ThresholdPlan {
            threshold_mm: thr,
            tolerances_mm: orders
                .iter()
                .zip(&plan.tolerances)
                .map(|(&m, &b)| OrderTolerance {
                    order: m,
                    tolerance_mm: b,
                })
                .collect(),
            binding_loads_kg: plan.binding_loads.iter().map(|&k| loads[k]).collect(),
            at_upper_bound: plan
                .tolerances
                .iter()
                .map(|b| *b >= bounds_mm.1 * (1.0 - 1e-6))
                .collect(),
            worst_bound_mm: plan.worst_bound,
            status: plan.status,
            confirmation,
        });
    }
    Ok(ToleranceSpec {
        loads_kg: loads,
        orders,
        gains,
        bounds_mm,
        plans,
    })
}
