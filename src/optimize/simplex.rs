//! The multi-variable design's local search: Nelder–Mead (argmin) on the
//! variables scaled to [0, 1], minimising the exterior penalty
//! Φ = J + μ·V (docs/model.md eq. (50)), with a hard budget of evaluations
//! beyond the seed designs.

use super::design::{Design, DesignOutcome, DesignStatus, Evaluation, Space, cost};
use crate::study::CostWeights;
use argmin::core::{CostFunction, Executor, State, TerminationReason, TerminationStatus};
use argmin::solver::neldermead::NelderMead;
use std::sync::Mutex;

struct Penalised<'a> {
    space: &'a Space,
    mu: f64,
    eval: &'a (dyn Fn(Design) -> Evaluation + Sync),
    seen: &'a Mutex<Vec<Evaluation>>,
    /// New evaluations the search may make (after the seeds).
    budget: usize,
    /// New evaluations made so far.
    spent: &'a std::sync::atomic::AtomicUsize,
}

impl Penalised<'_> {
    /// The evaluation of `d`: from the ones seen, else a new one (None once
    /// the budget is spent).
    fn try_evaluate(&self, d: Design) -> Option<Evaluation> {
        if let Some(e) = self
            .seen
            .lock()
            .ok()
            .and_then(|s| s.iter().find(|e| e.design == d).cloned())
        {
            return Some(e);
        }
        use std::sync::atomic::Ordering;
        if self.spent.fetch_add(1, Ordering::SeqCst) >= self.budget {
            self.spent.fetch_sub(1, Ordering::SeqCst);
            return None;
        }
        let e = (self.eval)(d);
        if let Ok(mut s) = self.seen.lock() {
            s.push(e.clone());
        }
        Some(e)
    }
}

impl CostFunction for Penalised<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> std::result::Result<f64, argmin::core::Error> {
        // Outside the box: the projected design plus the distance to the box,
        // so the simplex is pushed back inside.
        let outside: f64 = u.iter().map(|x| (x - x.clamp(0.0, 1.0)).abs()).sum();
        // Past the budget a new point is not evaluated: it ranks behind
        // every evaluated one, so the simplex contracts onto what it has.
        Ok(match self.try_evaluate(self.space.design(u)) {
            Some(e) => e.cost + self.mu * (e.violation + outside),
            None => self.mu * 1e6,
        })
    }
}

/// Minimise the cost over `space` from the best of `seeds` (the baseline
/// is always tried first), with at most `max_evaluations` evaluations
/// beyond the seeds (the search ends at its iteration limit when they are
/// spent).
pub fn minimise(
    space: &Space,
    weights: &CostWeights,
    seeds: &[Evaluation],
    max_evaluations: usize,
    eval: &(dyn Fn(Design) -> Evaluation + Sync),
) -> DesignOutcome {
    let seen = Mutex::new(seeds.to_vec());
    let spent = std::sync::atomic::AtomicUsize::new(0);
    let far = space.design(&vec![1.0; space.variables.len()]);
    let near = space.design(&vec![0.0; space.variables.len()]);
    let j_max = cost(weights, &space.baseline, &far).max(cost(weights, &space.baseline, &near));
    let problem = Penalised {
        space,
        mu: 100.0 * j_max.max(1.0),
        eval,
        seen: &seen,
        budget: max_evaluations,
        spent: &spent,
    };
    let baseline = problem
        .try_evaluate(space.baseline)
        .unwrap_or_else(|| eval(space.baseline));
    let finish = |status: DesignStatus, iterations: u64, seen: Mutex<Vec<Evaluation>>| {
        let history = seen.into_inner().unwrap_or_default();
        let best = history
            .iter()
            .filter(|e| e.feasible)
            .min_by(|a, b| a.cost.total_cmp(&b.cost))
            .cloned();
        let least = history.iter().min_by(|a, b| a.violation.total_cmp(&b.violation));
        let status = match (&best, status) {
            (None, _) => DesignStatus::InfeasibleWithinBounds,
            (Some(_), s) => s,
        };
        DesignOutcome {
            status,
            binding: if best.is_none() {
                least.and_then(|e| e.binding.clone())
            } else {
                None
            },
            best,
            iterations,
            history,
        }
    };
    // A feasible baseline that costs something (a drum winder's tolerance
    // tightened to pass) is only a start: a cheaper move may exist.
    if (baseline.feasible && baseline.cost == 0.0) || space.variables.is_empty() {
        let status = if baseline.feasible {
            DesignStatus::AlreadyFeasible
        } else {
            DesignStatus::InfeasibleWithinBounds
        };
        return finish(status, 0, seen);
    }
    let start = {
        let s = seen.lock().map(|s| s.clone()).unwrap_or_default();
        let feasible = s.iter().filter(|e| e.feasible).min_by(|a, b| a.cost.total_cmp(&b.cost));
        feasible
            .or_else(|| s.iter().min_by(|a, b| a.violation.total_cmp(&b.violation)))
            .map_or(space.baseline, |e| e.design)
    };
    let u0 = space.scaled(&start);
    let k = u0.len();
    let mut simplex = vec![u0.clone()];
    for i in 0..k {
        let mut v = u0.clone();
        v[i] = if v[i] > 0.75 { v[i] - 0.25 } else { v[i] + 0.25 };
        simplex.push(v);
    }
    let solver = match NelderMead::new(simplex).with_sd_tolerance(1e-4) {
        Ok(s) => s,
        Err(_) => return finish(DesignStatus::IterationLimit, 0, seen),
    };
    let iters = (max_evaluations.saturating_sub(k + 1) / 2).max(1) as u64;
    let run = Executor::new(problem, solver).configure(|c| c.max_iters(iters)).run();
    let spent_all = spent.load(std::sync::atomic::Ordering::SeqCst) >= max_evaluations;
    let (status, iterations) = match &run {
        Ok(r) => {
            let st = r.state();
            let status = match st.get_termination_status() {
                TerminationStatus::Terminated(TerminationReason::MaxItersReached) => DesignStatus::IterationLimit,
                TerminationStatus::Terminated(TerminationReason::SolverConverged) => DesignStatus::Converged,
                _ if spent_all => DesignStatus::IterationLimit,
                _ => DesignStatus::Converged,
            };
            (status, st.get_iter())
        }
        Err(_) => (DesignStatus::IterationLimit, 0),
    };
    finish(status, iterations, seen)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::design::{Variable, grid};

    fn weights() -> CostWeights {
        CostWeights {
            per_tonne_preload: 1.0,
            per_m_catenary: 1.0,
            per_m_per_s_speed_loss: 10.0,
            per_m_sheave_height: 0.0,
            per_m_sheave_distance: 0.0,
            per_mm_tolerance: 0.0,
        }
    }

    fn space() -> Space {
        Space {
            variables: vec![
                (Variable::AddedPreload, (0.0, 20_000.0)),
                (Variable::CatenaryLength, (30.0, 60.0)),
            ],
            baseline: Design::friction(0.0, 43.88, 9.31),
        }
    }

    /// A synthetic feasibility boundary: feasible when
    /// p/1000 + 2·|L − 43.88| ≥ 6 (preload or catenary change escape the
    /// band). With costs 1 per tonne and 1 per metre the cheapest escape is
    /// ΔL = 3 m (cost 3), not 6 t of preload (cost 6).
    fn synthetic(d: Design) -> Evaluation {
        let s = d.added_preload_kg / 1000.0 + 2.0 * (d.catenary_length_m - 43.88).abs();
        let v = (6.0 - s).max(0.0) / 6.0;
        Evaluation {
            design: d,
            worst_mm: Some(175.0 * (1.0 + v)),
            tension: None,
            cost: cost(&weights(), &space().baseline, &d),
            violation: v,
            feasible: v == 0.0,
            binding: (v > 0.0).then(|| "amplitude".into()),
            error: None,
            fleet_angle: None,
            spans: Vec::new(),
        }
    }

    #[test]
    fn finds_the_cheaper_escape_of_a_synthetic_band() {
        let sp = space();
        let (_, _, g) = grid(
            &sp,
            (Variable::AddedPreload, Variable::CatenaryLength),
            ((0.0, 20_000.0), (30.0, 60.0)),
            5,
            &synthetic,
        );
        let seeds: Vec<Evaluation> = g.into_iter().flatten().collect();
        let out = minimise(&sp, &weights(), &seeds, 200, &synthetic);
        let best = out.best.expect("feasible");
        assert!(matches!(
            out.status,
            DesignStatus::Converged | DesignStatus::IterationLimit
        ));
        assert!(best.feasible);
        // The optimum is J = 3 (ΔL = ±3 m, no preload).
        assert!(best.cost < 3.2 && best.cost >= 3.0 - 1e-9, "{best:?}");
        assert!(best.design.added_preload_kg < 300.0);
        assert!(out.history.len() > seeds.len());
    }

    #[test]
    fn the_search_never_evaluates_more_than_its_budget() {
        let sp = space();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let counted = |d: Design| {
            calls.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            synthetic(d)
        };
        let seeds = vec![synthetic(sp.design(&[0.0, 0.9]))];
        for budget in [4, 7, 12] {
            calls.store(0, std::sync::atomic::Ordering::SeqCst);
            let out = minimise(&sp, &weights(), &seeds, budget, &counted);
            let made = calls.load(std::sync::atomic::Ordering::SeqCst);
            assert!(made <= budget, "budget {budget}: {made} evaluations");
            assert_eq!(out.history.len(), seeds.len() + made);
            // a budget this small ends the search, and says so
            assert_eq!(out.status, DesignStatus::IterationLimit, "budget {budget}");
        }
    }

    #[test]
    fn a_feasible_baseline_and_an_infeasible_box_are_values() {
        let sp = space();
        let ok = |d: Design| Evaluation {
            feasible: true,
            violation: 0.0,
            ..synthetic(d)
        };
        let out = minimise(&sp, &weights(), &[], 50, &ok);
        assert_eq!(out.status, DesignStatus::AlreadyFeasible);
        assert_eq!(out.best.unwrap().cost, 0.0);
        let never = |d: Design| Evaluation {
            feasible: false,
            violation: 1.0,
            binding: Some("rope_safety_factor".into()),
            ..synthetic(d)
        };
        let out = minimise(&sp, &weights(), &[], 30, &never);
        assert_eq!(out.status, DesignStatus::InfeasibleWithinBounds);
        assert!(out.best.is_none());
        assert_eq!(out.binding.as_deref(), Some("rope_safety_factor"));
    }

    #[test]
    fn scaling_round_trips_and_clamps() {
        let sp = space();
        let d = sp.design(&[0.5, 2.0]);
        assert_eq!(d.added_preload_kg, 10_000.0);
        assert_eq!(d.catenary_length_m, 60.0);
        let u = sp.scaled(&d);
        assert!((u[0] - 0.5).abs() < 1e-12 && (u[1] - 1.0).abs() < 1e-12);
        assert_eq!(cost(&weights(), &sp.baseline, &sp.baseline), 0.0);
        let slower = Design {
            max_speed_m_per_s: 8.31,
            ..sp.baseline
        };
        assert!((cost(&weights(), &sp.baseline, &slower) - 10.0).abs() < 1e-12);
    }
}
