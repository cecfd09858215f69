//! The sheave-wobble tolerance specification of a friction hoist
//! (docs/model.md eq. (48)): per-order gains over the operating payload range
//! from a load sweep at 1 mm per order, the largest admissible tolerances by
//! Clarabel for each threshold, and a time-domain confirmation under the
//! combined excitation at the binding loads.
//!
//! Under the worst-phase criterion the gains are each order's worst-phase
//! maximum max_t Z_m (eq. (52)), so Σ_m g_m B_m ≤ threshold bounds the
//! response for any phases (it bounds Σ_m B_m Z_m(t) at every instant), and
//! the confirmation is the worst over all phases at the answer. That bound
//! adds maxima reached at different instants; the exact plan
//! ([`EnvelopePlan`], eq. (48b)) asks Σ_m Z_m(t, load) B_m ≤ threshold at every
//! instant and load, by constraint generation: solve with the cuts found so
//! far, find each load's worst instant at the answer (one envelope run per
//! load), add the violated ones, repeat. Under the study's phases the gains
//! are the single-order maxima at those phases, and the plan holds for those
//! phases only. With a rope tension deviation the loads include the
//! equivalent payloads of eq. (54) (of every cell of eq. (54d), each with
//! its tension factor), so the plans hold for the worst rope.

use crate::error::{Error, Result};
use crate::model::excitation::Order;
use crate::optimize::tolerance::{Status, TolerancePlan, admissible_tolerances};
use crate::progress::Progress;
use crate::solve::envelope::simulate_envelope;
use crate::solve::{Case, simulate_cycle};
use crate::study::PhaseCriterion;
use crate::study::deviation::rope_study;
use crate::study::{Revision, Study};

/// One order's tolerance.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderTolerance {
    /// Wobble order m.
    pub order: u32,
    /// Admissible wobble amplitude B_m of the order [mm].
    pub tolerance_mm: f64,
}

/// The combined-excitation run at one binding load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Confirmation {
    /// The binding payload [kg].
    pub load_kg: f64,
    /// The simulated rope's tension factor at `load_kg` (a cell of
    /// docs/model.md eq. (54d); left out for the mean rope).
    #[serde(skip_serializing_if = "is_one")]
    pub tension_factor: f64,
    /// Largest midspan amplitude with every order at its tolerance [mm]: over all phases under
    /// the worst-phase criterion, else at the study's phases.
    pub combined_max_mm: f64,
    /// `combined_max_mm` is at most the threshold.
    pub within_threshold: bool,
}

/// The plan at one threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ThresholdPlan {
    /// Amplitude threshold Y_thr [mm].
    pub threshold_mm: f64,
    /// What the solver concluded.
    pub status: Status,
    /// The admissible tolerance of each order (eq. (48)); under the worst-phase criterion, the
    /// any-phase bound.
    pub tolerances_mm: Vec<OrderTolerance>,
    /// The payloads whose constraint is active at the answer [kg].
    pub binding_loads_kg: Vec<f64>,
    /// The simulated rope's tension factor at each binding load (cells of
    /// eq. (54d); left out when all are the mean rope's).
    #[serde(skip_serializing_if = "all_one")]
    pub binding_tension_factors: Vec<f64>,
    /// Each tolerance at its upper bound (a manufacturing limit binds, not the rope).
    pub at_upper_bound: Vec<bool>,
    /// Largest Σ_m g_m B_m over the loads [mm] (≤ the threshold when solved).
    pub worst_bound_mm: f64,
    /// The combined-excitation runs at the first binding loads (at most five).
    pub confirmation: Vec<Confirmation>,
    /// Under the worst-phase criterion: the exact plan on the phase envelope.
    pub exact: Option<EnvelopePlan>,
    /// Under the worst-phase criterion, for comparison: the plan from each
    /// order's maximum at the study's phases (not a bound for every phase).
    pub study_phase_mm: Option<Vec<OrderTolerance>>,
}

/// The tolerance plan on the exact phase envelope (docs/model.md eq. (48b)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EnvelopePlan {
    /// `converged` (the worst case at the answer within 0.1 % of the
    /// threshold before the final scaling), `iteration_limit`, or why the
    /// solver found none.
    pub status: String,
    /// The admissible tolerances, scaled by min(1, threshold / worst) so that
    /// the worst case over all phases and loads holds exactly.
    pub tolerances_mm: Vec<OrderTolerance>,
    /// Solve–check rounds and the cutting planes (load, instant) added.
    pub rounds: usize,
    /// Cutting planes of the last solve, each load's first one included.
    pub cuts: usize,
    /// The worst case over all phases and loads at the answer, from envelope
    /// runs [mm] (≤ the threshold), where, and at which phases.
    pub worst_mm: f64,
    /// The payload where it is reached [kg].
    pub worst_load_kg: f64,
    /// The simulated rope's tension factor there (eq. (54d); left out for
    /// the mean rope).
    #[serde(skip_serializing_if = "is_one")]
    pub worst_tension_factor: f64,
    /// The phases that reach it [deg].
    pub worst_phases_deg: Vec<f64>,
}

fn is_one(f: &f64) -> bool {
    *f == 1.0
}

fn all_one(v: &[f64]) -> bool {
    v.iter().all(is_one)
}

/// Solve–check rounds of the exact plan before it stops.
const MAX_ROUNDS: usize = 25;

/// One point's worst case over all phases at a tolerance plan (a load of a
/// friction hoist, a span and direction of a drum winder).
#[derive(Debug, Clone)]
pub(crate) struct PointWorst {
    /// max_t Σ_m B_m Z_m(t) [mm].
    pub(crate) max_mm: f64,
    /// The cut Z_m(t*) [mm per mm].
    pub(crate) cut: Vec<f64>,
    /// The phases that reach it [deg].
    pub(crate) phases_deg: Vec<f64>,
}

/// What constraint generation found ([`generate_plan`]).
pub(crate) struct Generated {
    /// `converged`, `iteration_limit`, or why the solver found none.
    pub(crate) status: String,
    /// The admissible tolerances [mm] (empty when none was found).
    pub(crate) tolerances_mm: Vec<f64>,
    /// Solve–check rounds.
    pub(crate) rounds: usize,
    /// Cuts of the last solve.
    pub(crate) cuts: usize,
    /// The worst case at the answer [mm].
    pub(crate) worst_mm: f64,
    /// The point that reaches it.
    pub(crate) worst_point: usize,
    /// The phases that reach it [deg].
    pub(crate) worst_phases_deg: Vec<f64>,
}

/// The exact plan by constraint generation (docs/model.md eq. (48b)): solve
/// with the cuts found so far, run every point's worst case at the answer
/// (`check`), add the violated cuts, repeat until the worst is within 0.1 %
/// of `thr` [mm] or [`MAX_ROUNDS`] rounds; then scale by min(1, thr/worst)
/// (the response is linear in B), so the worst case holds exactly. The
/// tolerances are ordered as the cuts' columns.
pub(crate) fn generate_plan(
    first_cuts: &[Vec<f64>],
    thr: f64,
    weights: &[f64],
    bounds: &[(f64, f64)],
    check: &dyn Fn(&[f64]) -> Result<Vec<PointWorst>>,
) -> Result<Generated> {
    let mut cuts: Vec<Vec<f64>> = first_cuts.to_vec();
    let mut round = 0;
    loop {
        round += 1;
        let plan = admissible_tolerances(&cuts, thr, weights, bounds);
        if plan.status != Status::Solved {
            return Ok(Generated {
                status: super::tolerance_status_text(&plan.status),
                tolerances_mm: Vec::new(),
                rounds: round,
                cuts: cuts.len(),
                worst_mm: f64::NAN,
                worst_point: 0,
                worst_phases_deg: Vec::new(),
            });
        }
        let b = plan.tolerances;
        let at = check(&b)?;
        let (k, worst) = at
            .iter()
            .enumerate()
            .map(|(k, a)| (k, a.max_mm))
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap_or((0, 0.0));
        let converged = worst <= thr * (1.0 + 1e-3);
        if converged || round == MAX_ROUNDS {
            // The response is linear in B: scaling by thr/worst makes the
            // worst case over all phases and points exactly the threshold.
            let scale = (thr / worst).min(1.0);
            return Ok(Generated {
                status: if converged { "converged" } else { "iteration_limit" }.into(),
                tolerances_mm: b.iter().map(|x| x * scale).collect(),
                rounds: round,
                cuts: cuts.len(),
                worst_mm: worst * scale,
                worst_point: k,
                worst_phases_deg: at.get(k).map(|a| a.phases_deg.clone()).unwrap_or_default(),
            });
        }
        cuts.extend(at.into_iter().filter(|a| a.max_mm > thr * (1.0 + 1e-9)).map(|a| a.cut));
    }
}

/// Each point's worst case over all phases with `orders` at `b_mm` [mm].
fn worst_at(
    s: &Study,
    points: &[Point],
    orders: &[u32],
    b_mm: &[f64],
    progress: &dyn Progress,
) -> Result<Vec<PointWorst>> {
    progress.start(points.len() as u64, "exact tolerance check");
    let out = crate::sweep::map_cases(points, true, progress, |&(load, factor)| {
        let case = Case {
            payload: load,
            orders: orders
                .iter()
                .zip(b_mm)
                .map(|(&m, &b)| Order::new(m, b * 1e-3))
                .collect(),
        };
        rope_study(s, factor)
            .and_then(|t| simulate_envelope(&t, &case, &[]))
            .map(|e| PointWorst {
                max_mm: e.worst.max * 1e3,
                cut: e.worst_unit.iter().map(|z| z * 1e3).collect(),
                phases_deg: e.worst.phases.iter().map(|p| p.to_degrees()).collect(),
            })
    });
    progress.finish();
    out.into_iter().collect()
}

/// A load of the plans: (payload [kg], the simulated rope's tension factor;
/// 1 for the mean rope, another for a cell of eq. (54d)).
type Point = (f64, f64);

/// The exact plan at `thr` [mm], starting from `first_cuts` (mm per mm).
fn envelope_plan(
    s: &Study,
    loads: &[Point],
    orders: &[u32],
    first_cuts: &[Vec<f64>],
    thr: f64,
    bounds: &[(f64, f64)],
    progress: &dyn Progress,
) -> Result<EnvelopePlan> {
    let weights = weights_of(s, orders.len());
    let g = generate_plan(first_cuts, thr, &weights, bounds, &|b| {
        worst_at(s, loads, orders, b, progress)
    })?;
    let named = |b: &[f64]| -> Vec<OrderTolerance> {
        orders
            .iter()
            .zip(b)
            .map(|(&order, &tolerance_mm)| OrderTolerance { order, tolerance_mm })
            .collect()
    };
    let solved = !g.tolerances_mm.is_empty();
    Ok(EnvelopePlan {
        status: g.status,
        tolerances_mm: named(&g.tolerances_mm),
        rounds: g.rounds,
        cuts: g.cuts,
        worst_mm: g.worst_mm,
        worst_load_kg: if solved { loads[g.worst_point].0 } else { f64::NAN },
        worst_tension_factor: if solved { loads[g.worst_point].1 } else { 1.0 },
        worst_phases_deg: g.worst_phases_deg,
    })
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
    /// The simulated rope's tension factor at each of `loads_kg` (1: the
    /// mean rope; with a tail far from balance, the cells of eq. (54d)).
    pub tension_factors: Vec<f64>,
    /// The study's active wobble orders (the columns of `gains`).
    pub orders: Vec<u32>,
    /// g_m(load) [mm per mm], loads × orders.
    pub gains: Vec<Vec<f64>>,
    /// Bounds of every B_m [mm].
    pub bounds_mm: (f64, f64),
    /// The plan at each threshold.
    pub plans: Vec<ThresholdPlan>,
}

/// The weights w_m of the plan's objective Σ_m w_m log B_m: the study's
/// (one per excited order), or equal when they do not match `n` orders.
fn weights_of(s: &Study, n: usize) -> Vec<f64> {
    if s.tolerance_weights.len() == n {
        s.tolerance_weights.clone()
    } else {
        vec![1.0; n]
    }
}

/// At most this many binding loads are confirmed in the time domain.
const CONFIRMED_LOADS: usize = 5;

/// Gains of each order alone at 1 mm over the operating loads of `s` (the
/// operating study), then a plan per threshold [mm] within `bounds_mm`,
/// maximising Σ_m w_m log B_m with the study's `criteria.tolerance_weights`.
pub fn specify(s: &Study, thresholds: &[f64], bounds_mm: (f64, f64), progress: &dyn Progress) -> Result<ToleranceSpec> {
    let orders: Vec<u32> = s.active_orders().iter().map(|o| o.m).collect();
    let g = s.derived([
        Revision::SweepOrders(orders.clone()),
        Revision::SweepAmplitudesM(vec![1e-3]),
        Revision::SweepCombined(false),
        Revision::SweepPhaseSamples(0),
    ])?;
    let worst = s.phase_criterion == PhaseCriterion::Worst;
    // Under the worst criterion every simulated payload (with a deviation,
    // the equivalent ones of eq. (54) too) is a load of the plans.
    let loads: Vec<Point> = if worst {
        crate::study::deviation::simulated(&g)
            .into_iter()
            .flat_map(|(cell, loads)| loads.into_iter().map(move |l| (l, cell.factor)))
            .collect()
    } else {
        g.sweep.loads.iter().map(|&l| (l, 1.0)).collect()
    };
    let Gains {
        gains,
        study_gains,
        first_cuts,
        failed,
    } = if worst {
        envelope_gains(s, &loads, &orders, progress)
    } else {
        sweep_gains(s, &g, &loads, &orders, progress)
    };
    if !failed.is_empty() {
        return Err(Error::Simulation {
            time_s: None,
            reason: format!("gain sweep cases failed: {}", failed.join("; ")),
        });
    }
    let weights = weights_of(s, orders.len());
    let bounds = vec![bounds_mm; orders.len()];
    let mut plans = Vec::new();
    for &thr in thresholds {
        let plan: TolerancePlan = admissible_tolerances(&gains, thr, &weights, &bounds);
        let confirmation = confirm(s, &loads, &orders, &plan, thr)?;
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
            binding_loads_kg: plan.binding_loads.iter().map(|&k| loads[k].0).collect(),
            binding_tension_factors: plan.binding_loads.iter().map(|&k| loads[k].1).collect(),
            at_upper_bound: plan
                .tolerances
                .iter()
                .map(|b| *b >= bounds_mm.1 * (1.0 - 1e-6))
                .collect(),
            worst_bound_mm: plan.worst_bound,
            status: plan.status,
            confirmation,
            exact: if worst {
                Some(envelope_plan(s, &loads, &orders, &first_cuts, thr, &bounds, progress)?)
            } else {
                None
            },
            study_phase_mm: worst.then(|| {
                let p = admissible_tolerances(&study_gains, thr, &weights, &bounds);
                orders
                    .iter()
                    .zip(&p.tolerances)
                    .map(|(&order, &tolerance_mm)| OrderTolerance { order, tolerance_mm })
                    .collect()
            }),
        });
    }
    Ok(ToleranceSpec {
        loads_kg: loads.iter().map(|p| p.0).collect(),
        tension_factors: loads.iter().map(|p| p.1).collect(),
        orders,
        gains,
        bounds_mm,
        plans,
    })
}

/// The gains of the plans at each load, loads × orders [mm per mm] (NaN
/// where a case failed), and the cases that failed.
struct Gains {
    /// g_m(load): under the worst-phase criterion each order's worst-phase
    /// maximum (eq. (52)), else its maximum at the study's phases.
    gains: Vec<Vec<f64>>,
    /// Under the worst-phase criterion, each order's maximum at the study's
    /// phases (NaN otherwise).
    study_gains: Vec<Vec<f64>>,
    /// Under the worst-phase criterion, each load's worst cut Z_m(t*) at
    /// 1 mm per order: the first cuts of the exact plan (empty otherwise).
    first_cuts: Vec<Vec<f64>>,
    /// Each failed case, in words.
    failed: Vec<String>,
}

/// Under the worst-phase criterion: the gains from one envelope run per
/// load (`loads`, each on its rope) with every order at 1 mm.
fn envelope_gains(s: &Study, loads: &[Point], orders: &[u32], progress: &dyn Progress) -> Gains {
    let mut gains = vec![vec![f64::NAN; orders.len()]; loads.len()];
    let mut study_gains = gains.clone();
    let mut first_cuts = Vec::new();
    let mut failed = Vec::new();
    progress.start(loads.len() as u64, "tolerance gains");
    let unit: Vec<Order> = orders.iter().map(|&m| Order::new(m, 1e-3)).collect();
    let runs = crate::sweep::map_cases(loads, true, progress, |&(payload, factor)| {
        rope_study(s, factor).and_then(|t| {
            crate::study::check_load(&t, payload)?;
            let case = Case {
                payload,
                orders: unit.clone(),
            };
            simulate_envelope(&t, &case, &[])
        })
    });
    progress.finish();
    for (k, run) in runs.into_iter().enumerate() {
        match run {
            Ok(e) => {
                gains[k] = e.worst_per_order.iter().map(|p| p.max * 1e3).collect();
                study_gains[k] = e.study_per_order.iter().map(|p| p.max * 1e3).collect();
                first_cuts.push(e.worst_unit.iter().map(|z| z * 1e3).collect());
            }
            Err(e) => failed.push(format!("{} kg: {e}", loads[k].0)),
        }
    }
    Gains {
        gains,
        study_gains,
        first_cuts,
        failed,
    }
}

/// Under the study's phases: the gains from the load sweep of `g` (each
/// order alone at 1 mm; with a deviation, each order's worst rope).
fn sweep_gains(s: &Study, g: &Study, loads: &[Point], orders: &[u32], progress: &dyn Progress) -> Gains {
    let mut gains = vec![vec![f64::NAN; orders.len()]; loads.len()];
    let study_gains = gains.clone();
    let mut failed = Vec::new();
    let rows = crate::sweep::load::run(g, true, progress);
    // With a deviation, each order's worst rope (docs/model.md eq. (54)).
    let suffix = if crate::study::deviation::judges_ropes(s) {
        crate::sweep::deviation::ROPE
    } else {
        ""
    };
    for r in &rows {
        let (Some(k), Some(j)) = (
            loads.iter().position(|l| (l.0 - r.load_kg).abs() < 1e-9),
            orders.iter().position(|m| format!("{m}{suffix}") == r.order),
        ) else {
            continue;
        };
        match r.max_abs_midspan_mm {
            Some(v) => gains[k][j] = v / r.amplitude_mm,
            None => failed.push(format!("{} kg order {}: {}", r.load_kg, r.order, r.status)),
        }
    }
    Gains {
        gains,
        study_gains,
        first_cuts: Vec::new(),
        failed,
    }
}

/// The combined-excitation runs of a solved `plan` at its first binding
/// loads (at most [`CONFIRMED_LOADS`]): under the worst-phase criterion the
/// worst over all phases, else at the study's phases; with measured rope
/// factors under the study criterion, the largest over every rope.
fn confirm(s: &Study, loads: &[Point], orders: &[u32], plan: &TolerancePlan, thr: f64) -> Result<Vec<Confirmation>> {
    let worst = s.phase_criterion == PhaseCriterion::Worst;
    let mut confirmation = Vec::new();
    if plan.status == Status::Solved {
        for &k in plan.binding_loads.iter().take(CONFIRMED_LOADS) {
            let (payload, point_factor) = loads[k];
            let case = Case {
                payload,
                orders: orders
                    .iter()
                    .zip(&plan.tolerances)
                    .map(|(&m, b)| Order::new(m, b * 1e-3))
                    .collect(),
            };
            // The study criterion's gains are the worst rope's at the
            // load: with measured factors every rope is confirmed there
            // (docs/model.md eq. (54e)), the largest kept.
            let factors: Vec<f64> = if !worst && !s.rope_tension_factors.is_empty() {
                crate::study::deviation::cells(s).iter().map(|c| c.factor).collect()
            } else {
                vec![point_factor]
            };
            let (mut max, mut factor) = (f64::MIN, point_factor);
            for f in factors {
                let t = rope_study(s, f)?;
                // Under the worst-phase criterion the confirmation is the
                // worst over all phases (docs/model.md eq. (52)).
                let v = match s.phase_criterion {
                    PhaseCriterion::Worst => simulate_envelope(&t, &case, &[])?.worst.max,
                    PhaseCriterion::Study => simulate_cycle(&t, &case, false)?.max_abs_midspan,
                };
                if v > max {
                    (max, factor) = (v, f);
                }
            }
            confirmation.push(Confirmation {
                load_kg: payload,
                tension_factor: factor,
                combined_max_mm: max * 1e3,
                within_threshold: max * 1e3 <= thr * (1.0 + 1e-6),
            });
        }
    }
    Ok(confirmation)
}
