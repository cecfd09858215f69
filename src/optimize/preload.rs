//! Preload search: the smallest added conveyance preload
//! p that brings the worst-case catenary amplitude over the operating load
//! range under the threshold.
//!
//! 1. Scan p on a grid (each point `worst(p)` supplied by the caller: a
//!    full parallel load sweep, or a read of one continued sweep, see
//!    [`ShiftedSweep`]).
//! 2. If p = lower bound already passes: done. Otherwise take the first grid
//!    point that passes; the bracket is [previous point, that point].
//! 3. Refine the crossing worst(p) = threshold in the bracket with argmin's
//!    Brent root finder to `tol_kg`; the reported preload is the upper end of
//!    the final bracket, so it is feasible by evaluation.
//!
//! Outcomes are values: feasible (with the preload and its margin),
//! already feasible, or infeasible within the bounds.

use crate::error::{Error, Result};
use crate::study::Revision;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::brent::BrentRoot;
use std::sync::Mutex;

/// What the search concluded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PreloadStatus {
    /// The design passes without added preload.
    AlreadyFeasible,
    /// The smallest passing preload was found.
    Converged,
    /// No preload within the bounds passes (the amplitude constraint binds).
    InfeasibleWithinBounds,
}

/// The search result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PreloadOutcome {
    /// What the search concluded.
    pub status: PreloadStatus,
    /// Smallest passing added preload [kg] (None when infeasible).
    pub preload_kg: Option<f64>,
    /// Worst-case amplitude at that preload [mm].
    pub worst_mm: Option<f64>,
    /// threshold − worst [mm].
    pub margin_mm: Option<f64>,
    /// Every evaluation (preload [kg], worst-case amplitude [mm]), sorted by preload.
    pub curve: Vec<(f64, f64)>,
    /// The same evaluations in the order they were made (the coarse grid,
    /// then the Brent iterations): the iteration history.
    pub history: Vec<(f64, f64)>,
}

/// worst(p) − threshold for argmin, recording every evaluation.
struct Crossing<'a> {
    worst: &'a (dyn Fn(f64) -> Result<f64> + Sync),
    threshold: f64,
    seen: &'a Mutex<Vec<(f64, f64)>>,
}

impl CostFunction for Crossing<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, p: &f64) -> std::result::Result<f64, argmin::core::Error> {
        let w = (self.worst)(*p).map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        if let Ok(mut s) = self.seen.lock() {
            s.push((*p, w));
        }
        Ok(w - self.threshold)
    }
}

/// Search `grid` (ascending preloads [kg]) for the smallest preload with
/// worst(p) ≤ threshold [mm]; refine to `tol_kg`.
pub fn search(
    grid: &[f64],
    threshold: f64,
    tol_kg: f64,
    worst: &(dyn Fn(f64) -> Result<f64> + Sync),
    progress: &dyn crate::progress::Progress,
) -> Result<PreloadOutcome> {
    use rayon::prelude::*;
    progress.start(grid.len() as u64, "preload scan");
    let coarse = grid
        .par_iter()
        .map(|&p| {
            let w = worst(p).map(|w| (p, w));
            progress.advance();
            w
        })
        .collect::<Result<Vec<_>>>();
    progress.finish();
    let coarse: Vec<(f64, f64)> = coarse?;
    let seen = Mutex::new(coarse.clone());
    let finish = |status, best: Option<(f64, f64)>, seen: Mutex<Vec<(f64, f64)>>| {
        let history = seen.into_inner().unwrap_or_default();
        let mut curve = history.clone();
        curve.sort_by(|a, b| a.0.total_cmp(&b.0));
        curve.dedup_by(|a, b| a.0 == b.0);
        PreloadOutcome {
            status,
            preload_kg: best.map(|b| b.0),
            worst_mm: best.map(|b| b.1),
            margin_mm: best.map(|b| threshold - b.1),
            curve,
            history,
        }
    };
    let Some(first_ok) = coarse.iter().position(|&(_, w)| w <= threshold) else {
        return Ok(finish(PreloadStatus::InfeasibleWithinBounds, None, seen));
    };
    if first_ok == 0 {
        return Ok(finish(PreloadStatus::AlreadyFeasible, Some(coarse[0]), seen));
    }
    let (lo, hi) = (coarse[first_ok - 1], coarse[first_ok]);
    let problem = Crossing {
        worst,
        threshold,
        seen: &seen,
    };
    let solver = BrentRoot::new(lo.0, hi.0, tol_kg);
    let run = Executor::new(problem, solver)
        .configure(|s| s.param(0.5 * (lo.0 + hi.0)).max_iters(60))
        .run()
        .map_err(|e| Error::Simulation {
            time_s: None,
            reason: format!("preload refinement: {e}"),
        })?;
    let _ = run.state().get_best_param();
    // The smallest evaluated preload in the bracket that passes.
    let best = {
        let s = seen.lock().map(|s| s.clone()).unwrap_or_default();
        s.iter()
            .copied()
            .filter(|&(p, w)| p >= lo.0 && p <= hi.0 && w <= threshold)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap_or(hi)
    };
    Ok(finish(PreloadStatus::Converged, Some(best), seen))
}

/// Worst-case catenary amplitude [mm] over the study's sweep grid (loads,
/// orders alone and, if set, together, at the sweep amplitude) with
/// `added_preload` [kg] on the conveyance: one parallel load sweep. A case
/// that cannot run is an error naming it.
pub fn worst_case(study: &crate::study::Study, added_preload: f64) -> Result<f64> {
    let t = study.derived([Revision::AddedMassKg(added_preload)])?;
    let rows = crate::sweep::load::run_bounding(&t, true, &crate::sweep::Silent, None);
    let mut w: f64 = 0.0;
    for r in &rows {
        match r.max_abs_midspan_mm {
            Some(v) => w = w.max(v),
            None => {
                return Err(Error::Simulation {
                    time_s: None,
                    reason: format!(
                        "preload {added_preload} kg, load {} kg, order {}: {}",
                        r.load_kg, r.order, r.status
                    ),
                });
            }
        }
    }
    Ok(w)
}

/// The preload as a shift of the load (docs/model.md eq. (54c)): a preload
/// p adds to the conveyance what a payload adds, and the catenary depends
/// on the load only through its tension, so the case (p, M_l) is the case
/// (0, M_l + p) — under every tension law, and with a rope tension
/// deviation too (its window, eq. (54), is a function of the total mass).
/// One load sweep over the study's grid continued on its own step by the
/// largest preload then gives worst(k h) for every multiple k h of the step
/// h as a sliding maximum, with no sweep of its own.
#[derive(Debug, Clone)]
pub struct ShiftedSweep {
    /// The load step h [kg].
    pub step_kg: f64,
    /// The first own load [kg] and the number of own loads n.
    first: f64,
    own: usize,
    /// The largest row at each load of the continued grid (Err: why that
    /// load has no result).
    largest: Vec<std::result::Result<f64, String>>,
}

impl ShiftedSweep {
    /// Run the continued sweep for preloads up to `max_preload` [kg]; None
    /// when the study's load grid is not uniform (or has one load).
    pub fn run(study: &crate::study::Study, max_preload: f64) -> Option<ShiftedSweep> {
        // Random-phase samples are drawn per load value: shifted, they would
        // be other samples than a direct sweep's.
        let spec = &study.sweep;
        if spec.phase_samples > 0 && spec.combined && spec.orders.len() > 1 {
            return None;
        }
        let loads = &study.sweep.loads;
        let (first, own, step) = (*loads.first()?, loads.len(), crate::grid::step(loads)?);
        let uniform = step > 0.0 && loads.windows(2).all(|w| ((w[1] - w[0]) - step).abs() <= 1e-9 * step);
        if !uniform {
            return None;
        }
        let extra = (max_preload.max(0.0) / step - 1e-9).ceil().max(0.0) as usize;
        // The continued loads are ≥ 0 (the first is the study's own), so
        // the revision cannot fail; None would only fall back to direct sweeps.
        let t = study
            .derived([Revision::SweepLoadsKg(
                (0..own + extra).map(|j| first + j as f64 * step).collect(),
            )])
            .ok()?;
        // With Magnus stages every load shares one series in time and
        // payload (eq. (33f)).
        let families = t.solver.magnus_accelerating_stages.then(|| {
            let l = &t.sweep.loads;
            crate::solve::family::FamilyCache::new(&t, l[0], l[l.len() - 1])
        });
        let rows = crate::sweep::load::run_bounding(&t, true, &crate::sweep::Silent, families.as_ref());
        let mut largest: Vec<std::result::Result<f64, String>> = vec![Ok(f64::MIN); t.sweep.loads.len()];
        for r in &rows {
            let j = ((r.load_kg - first) / step).round();
            if j < 0.0 || (r.load_kg - (first + j * step)).abs() > 1e-6 * step {
                continue;
            }
            let Some(slot) = largest.get_mut(j as usize) else {
                continue;
            };
            match (r.max_abs_midspan_mm, slot.as_mut()) {
                (Some(v), Ok(w)) => *w = w.max(v),
                (None, Ok(_)) => {
                    *slot = Err(format!("load {} kg, order {}: {}", r.load_kg, r.order, r.status));
                }
                (_, Err(_)) => {}
            }
        }
        Some(ShiftedSweep {
            step_kg: step,
            first,
            own,
            largest,
        })
    }

    /// The largest preload it reads [kg]: the continuation beyond the own loads.
    pub fn reach_kg(&self) -> f64 {
        self.largest.len().saturating_sub(self.own) as f64 * self.step_kg
    }

    /// worst(p) [mm] when p is a multiple of the step within the range run
    /// (None otherwise): the largest row over the own loads shifted by p.
    pub fn worst(&self, p: f64) -> Option<Result<f64>> {
        let k = (p / self.step_kg).round();
        if k < 0.0 || (p - k * self.step_kg).abs() > 1e-9 * self.step_kg.max(1.0) {
            return None;
        }
        let k = k as usize;
        let window = self.largest.get(k..k + self.own)?;
        let mut w = f64::MIN;
        for (j, v) in window.iter().enumerate() {
            match v {
                Ok(v) => w = w.max(*v),
                Err(why) => {
                    return Some(Err(Error::Simulation {
                        time_s: None,
                        reason: format!(
                            "preload {p} kg (the load {} kg shifted): {why}",
                            crate::output::num(self.first + (j as f64) * self.step_kg)
                        ),
                    }));
                }
            }
        }
        Some(Ok(w))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A resonance band placed by construction: the response to a total
    /// mass M is r(M) = 10 + 190·exp(−((M − 5000)/1000)²) and the operating
    /// range is [p, p + 20 000], so worst(p) = max r over it = 200 while the
    /// band is inside and r(p) once it is below; the edge is
    /// p* = 5000 + 1000·√ln(190/165).
    #[test]
    fn finds_the_band_edge_of_a_synthetic_resonance() {
        let r = |m: f64| 10.0 + 190.0 * (-((m - 5000.0) / 1000.0).powi(2)).exp();
        let f = |p: f64| -> Result<f64> { Ok(if p <= 5000.0 { r(5000.0) } else { r(p) }) };
        let grid: Vec<f64> = (0..=20).map(|i| i as f64 * 1000.0).collect();
        let out = search(&grid, 175.0, 1.0, &f, &crate::sweep::Silent).unwrap();
        let exact = 5000.0 + 1000.0 * (190.0f64 / 165.0).ln().sqrt();
        assert_eq!(out.status, PreloadStatus::Converged);
        let p = out.preload_kg.unwrap();
        assert!(p >= exact - 1e-6 && p - exact < 2.0, "{p} vs {exact}");
        assert!(out.margin_mm.unwrap() >= 0.0);
        assert!(out.curve.len() > grid.len());
    }

    #[test]
    fn already_feasible_and_infeasible_are_values() {
        let grid = [0.0, 1000.0, 2000.0];
        let low = search(&grid, 175.0, 1.0, &|_| Ok(100.0), &crate::sweep::Silent).unwrap();
        assert_eq!(low.status, PreloadStatus::AlreadyFeasible);
        assert_eq!(low.preload_kg, Some(0.0));
        let high = search(&grid, 175.0, 1.0, &|_| Ok(300.0), &crate::sweep::Silent).unwrap();
        assert_eq!(high.status, PreloadStatus::InfeasibleWithinBounds);
        assert_eq!(high.preload_kg, None);
        assert_eq!(high.curve.len(), 3);
    }
}
