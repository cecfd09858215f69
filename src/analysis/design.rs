//! The design searches of a friction hoist (docs/model.md §12): the
//! smallest added preload per threshold (the slip factors' bound by
//! bisection, then a scan on the load grid from one continued sweep, eq.
//! (54c), and Brent refinement) and, with a
//! catenary-length or speed range, the
//! multi-variable design (the preload solved exactly at each catenary
//! length and speed, those searched on a grid refined to a stated
//! resolution: `super::design_search`), each confirmed on the sweep's load
//! grid. Results are values; `report` renders them.

use crate::error::Result;
use crate::optimize::design::{self as dz, Design, DesignStatus, Evaluation, Space, Variable};
use crate::optimize::preload::{self, PreloadStatus};
use crate::progress::Progress;
use crate::study::{CostWeights, Revision, Study};
use std::collections::HashMap;
use std::sync::Mutex;

/// The study whose load sweep is the amplitude criterion of the searches:
/// with `orders` empty, the governing criterion's cases (the sweep's
/// orders, alone and, as the sweep runs them, all together, at the
/// amplitude the sweep verdict judges: docs/model.md eq. (41a)); with
/// `orders`, those orders each alone at that amplitude (a narrowing). Under
/// the worst-phase criterion without random-phase samples, which the
/// worst-phase row bounds.
pub fn criterion_study(s: &Study, orders: &[u32]) -> Result<Study> {
    let amplitude = super::criterion::judged_amplitude(s);
    let (orders, combined) = if orders.is_empty() {
        (s.sweep.orders.clone(), s.sweep.combined)
    } else {
        (orders.to_vec(), false)
    };
    without_bounded_samples(s.derived([
        Revision::SweepOrders(orders),
        Revision::SweepAmplitudesM(vec![amplitude]),
        Revision::SweepCombined(combined),
    ])?)
}

/// The study whose load sweep is the governing criterion on `s`'s load
/// grid (docs/model.md eq. (41a)).
pub fn governing_study(s: &Study) -> Result<Study> {
    criterion_study(s, &[])
}

/// Under the worst-phase criterion the worst-phase row bounds every
/// random-phase sample; the samples would only cost runs (and keep a
/// preload scan off the continued sweep), so they are dropped.
fn without_bounded_samples(s: Study) -> Result<Study> {
    if s.phase_criterion == crate::study::PhaseCriterion::Worst && s.sweep.phase_samples > 0 {
        s.derived([Revision::SweepPhaseSamples(0)])
    } else {
        Ok(s)
    }
}

/// The study on its operating payload range: the load sweep's own loads
/// inside the range (what the sweep verdict judges), or without a sweep
/// (or with fewer than two of its loads inside) the range every 1/100 of
/// its width.
pub fn operating_study(base: &Study) -> Result<Study> {
    let (lo, hi) = base.payload_range;
    let tiny = 1e-9 * hi.abs().max(1.0);
    let inside: Vec<f64> = base
        .sweep
        .loads
        .iter()
        .copied()
        .filter(|&l| l >= lo - tiny && l <= hi + tiny)
        .collect();
    let loads = if base.sweep_requested && inside.len() >= 2 {
        inside
    } else {
        crate::grid::uniform(lo, hi, (hi - lo) / 100.0)
    };
    base.derived([Revision::SweepLoadsKg(loads)])
}

pub use super::design_search::{Confirmation, ContourGrid, DesignResult};
use super::preload_search::PreloadRun;
pub use super::preload_search::{
    MAX_PRELOAD_POINTS, PreloadPoint, PreloadResult, PreloadSettings, smallest_passing_preload,
};

/// What the design searches of a study produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignSearches {
    /// The study's governing criterion (docs/model.md §11).
    pub criterion: super::criterion::Criterion,
    /// The searches judge fewer orders than the governing criterion (`design.orders`): a stated
    /// exception (None: they judge the governing criterion's orders).
    pub narrowed: Option<super::criterion::Narrowed>,
    /// The preload search at each threshold (empty without a preload range).
    pub preload: Vec<PreloadResult>,
    /// The free design variables with their bounds, and the baseline design.
    pub design_space: Space,
    /// Cost weights of the multi-variable design (docs/model.md eq. (49)).
    pub design_cost: CostWeights,
    /// The multi-variable design at each threshold (empty without a catenary-length or speed range,
    /// or when it is skipped).
    pub design: Vec<DesignResult>,
}

impl DesignSearches {
    /// No search ended infeasible and every confirmation held.
    pub fn passes(&self) -> bool {
        self.preload
            .iter()
            .all(|p| p.status != PreloadStatus::InfeasibleWithinBounds)
            && self.design.iter().all(|d| {
                d.status != DesignStatus::InfeasibleWithinBounds
                    && d.confirmation.as_ref().is_none_or(|c| c.within_threshold)
            })
    }
}

/// A design at the catenary length and speed of `d` (its preload replaced)
/// with the cheapest added preload in `range` [kg] that keeps the criterion
/// of `ds` under `threshold_mm`: a preload is a shift of the load
/// (docs/model.md eq. (54c)), so one load sweep of that design continued by
/// the preload range gives the worst case at every multiple of the load
/// step, and the smallest passing one is exact on the load grid; the slip
/// factors, which rise with the preload, bound it from below in closed
/// form. The returned evaluation is at that preload (its tension criteria
/// decide feasibility), or, when none in the range passes, at the
/// least-violating multiple scanned. Also returns the preload found (None
/// when none passes the amplitude). Needs a uniform load grid in `ds`.
pub fn exact_preload_evaluation(
    ds: &Study,
    weights: &CostWeights,
    base: &Design,
    threshold_mm: f64,
    range: (f64, f64),
    d: Design,
) -> (Evaluation, Option<f64>) {
    let run = |st: &Study, to: f64| {
        preload::ShiftedSweep::run(st, to)
            .map(std::sync::Arc::new)
            .ok_or_else(|| {
                "the design's load grid is not uniform: the preload cannot be read as a shift of the load".to_string()
            })
    };
    let settings = PreloadSettings {
        range,
        step: ds.design.preload_step,
        tol: ds.design.preload_tolerance,
    };
    exact_preload_with(ds, weights, base, threshold_mm, settings, None, d, &run)
}

/// The continued sweep of a design at zero added preload up to a preload
/// [kg] (or why there is none).
type ShiftedOf<'a> =
    dyn Fn(&Study, f64) -> std::result::Result<std::sync::Arc<preload::ShiftedSweep>, String> + Sync + 'a;

/// [`exact_preload_evaluation`] within `settings.range`, the continued
/// sweep of each design from `shifted` (a memo shares it between
/// thresholds); `cap` [kg], below the range's top, ends the scan early: a
/// design that needs more is dearer than the study's own design with its
/// cheapest preload, and is reported as not passing up to it. Without a
/// continued sweep (a single load, random-phase samples) the preload search
/// runs on the design's own sweeps (coarse step, then refined).
#[allow(clippy::too_many_arguments)]
fn exact_preload_with(
    ds: &Study,
    weights: &CostWeights,
    base: &Design,
    threshold_mm: f64,
    settings: PreloadSettings,
    cap: Option<f64>,
    d: Design,
    shifted: &ShiftedOf,
) -> (Evaluation, Option<f64>) {
    let range = (settings.range.0, cap.unwrap_or(settings.range.1).min(settings.range.1));
    let at0 = Design {
        added_preload_kg: 0.0,
        ..d
    };
    let fail = |e: String| (Evaluation::not_evaluated(weights, base, at0, e), None);
    let st = match dz::apply(ds, &at0) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    let at = |p: f64, w: f64| {
        dz::evaluate(
            ds,
            weights,
            base,
            threshold_mm,
            &|_| Ok(w),
            Design {
                added_preload_kg: p,
                ..d
            },
        )
    };
    let shifted = match shifted(&st, range.1) {
        Ok(s) => s,
        Err(_) => {
            // No continued sweep: the preload search on the design's own sweeps.
            let run = PreloadRun::new(&st, PreloadSettings { range, ..settings });
            return match run.run(threshold_mm, &crate::progress::Silent) {
                Ok(r) => match (r.added_preload_kg, r.worst_case_mm) {
                    (Some(p), Some(w)) => (at(p, w), (w <= threshold_mm).then_some(p)),
                    _ => fail(r.binding_constraint.unwrap_or_else(|| "no preload passes".into())),
                },
                Err(e) => fail(e.to_string()),
            };
        }
    };
    let h = shifted.step_kg;
    // The slip factors' bound, then every multiple of the step above it.
    let from = smallest_passing_preload(&st, range.0, range.1, 0.5 * h).unwrap_or(range.1);
    let first = (from / h - 1e-9).ceil().max(0.0) as usize;
    let last = (range.1 / h + 1e-9).floor() as usize;
    let mut least: Option<(f64, f64)> = None;
    for k in first..=last.max(first) {
        let p = k as f64 * h;
        let w = match shifted.worst(p) {
            Some(Ok(w)) => w,
            Some(Err(e)) => return fail(e.to_string()),
            None => break,
        };
        if w <= threshold_mm {
            return (at(p, w), Some(p));
        }
        if least.is_none_or(|(_, lw)| w < lw) {
            least = Some((p, w));
        }
    }
    match least {
        Some((p, w)) => {
            let mut e = at(p, w);
            e.binding = Some(format!(
                "amplitude: worst > {} mm at every added preload up to {} kg (least {w:.2} mm at +{p} kg){}",
                crate::output::num(threshold_mm),
                crate::output::num(range.1),
                if range.1 < settings.range.1 {
                    "; a larger preload costs more than the study's design with its own cheapest preload"
                } else {
                    ""
                }
            ));
            (e, None)
        }
        None => fail(format!("no preload up to {} kg keeps the slip factors", range.1)),
    }
}

/// The memo of continued sweeps, one per catenary length and speed.
type ShiftedMemo = Mutex<HashMap<[u64; 2], std::result::Result<std::sync::Arc<preload::ShiftedSweep>, String>>>;

/// The chosen design checked on `fine`, the operating load grid at the
/// sweep's step: with the preload solved (`preload` its settings), the preload
/// re-solved there to `design.preload_tolerance_kg` at the design's
/// catenary length and speed; else its worst case there.
fn confirm(fine: &Study, thr: f64, settings: Option<PreloadSettings>, b: &Evaluation) -> Confirmation {
    let load_step_kg = fine.sweep.loads.get(1).map(|l| l - fine.sweep.loads[0]);
    let unconfirmed = |e: String| Confirmation {
        load_step_kg,
        worst_case_mm: None,
        added_preload_kg: None,
        error: Some(e),
        within_threshold: false,
    };
    let Some(settings) = settings else {
        let w = dz::apply(fine, &b.design).and_then(|st| preload::worst_case(&st, 0.0));
        return Confirmation {
            load_step_kg,
            worst_case_mm: w.as_ref().ok().copied(),
            added_preload_kg: None,
            error: w.as_ref().err().map(|e| e.to_string()),
            within_threshold: w.as_ref().is_ok_and(|w| *w <= thr),
        };
    };
    let at = Design {
        added_preload_kg: 0.0,
        ..b.design
    };
    let st = match dz::apply(fine, &at) {
        Ok(s) => s,
        Err(e) => return unconfirmed(e.to_string()),
    };
    // No preload needed on the design's grid: one sweep on the fine grid
    // decides whether none is needed there either.
    let range = settings.range;
    if b.design.added_preload_kg <= range.0 {
        let w = preload::worst_case(&st, range.0);
        if let Ok(w) = w
            && w <= thr
        {
            return Confirmation {
                load_step_kg,
                worst_case_mm: Some(w),
                added_preload_kg: Some(range.0),
                error: None,
                within_threshold: true,
            };
        }
    }
    let run = PreloadRun::new(&st, settings);
    match run.run(thr, &crate::progress::Silent) {
        Ok(p) if p.status != PreloadStatus::InfeasibleWithinBounds => Confirmation {
            load_step_kg,
            worst_case_mm: p.worst_case_mm,
            added_preload_kg: p.added_preload_kg,
            error: None,
            within_threshold: p.worst_case_mm.is_some_and(|w| w <= thr),
        },
        Ok(p) => unconfirmed(format!(
            "no added preload up to {} kg passes on the sweep's load grid{}",
            crate::output::num(range.1),
            p.binding_constraint.map(|b| format!(" ({b})")).unwrap_or_default()
        )),
        Err(e) => unconfirmed(e.to_string()),
    }
}

/// The design searches for each threshold [mm]: the preload search on
/// `fine` (the operating load grid at the sweep step) and, with
/// `run_design` and a catenary-length or speed range, the multi-variable
/// design on the `[design]` load step, confirmed on `fine`. They judge the
/// governing criterion's orders unless `narrowed` lists others (each
/// alone: [`super::criterion::Narrowed::of`]).
pub fn searches(
    base: &Study,
    fine: &Study,
    thresholds: &[f64],
    narrowed: Option<super::criterion::Narrowed>,
    preload: Option<PreloadSettings>,
    run_design: bool,
    progress: &dyn Progress,
) -> Result<DesignSearches> {
    let spec = &base.design;
    let crit_orders: &[u32] = narrowed.as_ref().map_or(&[], |n| &n.orders);
    let mut preload_results = Vec::new();
    if let Some(settings) = preload {
        let eval_study = criterion_study(fine, crit_orders)?;
        let search = PreloadRun::new(&eval_study, settings);
        for &thr in thresholds {
            progress.note(&format!("preload search at {} mm", crate::output::num(thr)));
            preload_results.push(search.run(thr, progress)?);
        }
    }

    let space = Space::from_study(base);
    let mut design_results = Vec::new();
    let multi = space.variables.iter().any(|v| v.0 != Variable::AddedPreload);
    if multi && run_design {
        // The design's load grid: `design.load_step_kg`, shortened so that
        // it divides the payload range (a uniform grid, which the preload
        // as a shift of the load needs). The evaluations run the
        // accelerating and decelerating stages by the Magnus path, every
        // load of a design sharing one series (eqs. (33e)-(33f)); the
        // chosen design is confirmed on the study's own solver.
        let (lo, hi) = base.payload_range;
        let loads = if hi > lo {
            crate::grid::linspace(lo, hi, ((hi - lo) / spec.load_step - 1e-9).ceil().max(1.0) as usize + 1)
        } else {
            vec![lo]
        };
        let ds = criterion_study(base, crit_orders)?
            .derived([Revision::SweepLoadsKg(loads), Revision::MagnusAcceleratingStages(true)])?;
        let fine = criterion_study(fine, crit_orders)?;
        // The preload is solved exactly at each design, not searched.
        let preload = space
            .variables
            .iter()
            .find(|v| v.0 == Variable::AddedPreload)
            .map(|v| PreloadSettings {
                range: v.1,
                step: spec.preload_step,
                tol: spec.preload_tolerance,
            });
        let mut searched = space.clone();
        searched.variables.retain(|v| v.0 != Variable::AddedPreload);
        let memo: ShiftedMemo = Default::default();
        let shifted = |st: &Study, to: f64| {
            let key = [st.catenary_length.to_bits(), st.profile.max_speed().to_bits()];
            if let Some(r) = memo.lock().ok().and_then(|m| m.get(&key).cloned())
                && r.as_ref().map_or(true, |s| s.reach_kg() + 1e-9 >= to)
            {
                return r;
            }
            let r = preload::ShiftedSweep::run(st, to)
                .map(std::sync::Arc::new)
                .ok_or_else(|| "the design's load grid is not uniform".to_string());
            if let Ok(mut m) = memo.lock() {
                m.insert(key, r.clone());
            }
            r
        };
        let worst = |st: &Study| -> Result<f64> {
            match shifted(st, 0.0).ok().and_then(|s| s.worst(0.0)) {
                Some(w) => w,
                None => preload::worst_case(st, 0.0),
            }
        };
        let is_baseline = |d: &Design| {
            d.catenary_length_m == space.baseline.catenary_length_m
                && d.max_speed_m_per_s == space.baseline.max_speed_m_per_s
        };
        let exact = |thr: f64, cap: Option<f64>, d: Design, p: PreloadSettings| {
            exact_preload_with(&ds, &spec.cost, &space.baseline, thr, p, cap, d, &shifted)
        };
        // The study's own design over the whole preload range at every
        // threshold: a design that needs more than the largest of its
        // cheapest preloads costs more than it (eq. (49)), so that preload
        // ends the other designs' scans.
        let cap = preload.and_then(|p| {
            let own: Vec<Option<f64>> = thresholds
                .iter()
                .map(|&thr| exact(thr, None, space.baseline, p).1)
                .collect();
            (spec.cost.per_tonne_preload > 0.0 && own.iter().all(Option::is_some))
                .then(|| own.into_iter().flatten().fold(p.range.0, f64::max))
        });
        // The crossing edges, computed once (no time integration): each
        // threshold's search evaluates them when its grid holds no passing
        // design.
        let resolutions: Vec<f64> = searched
            .variables
            .iter()
            .map(|v| super::design_search::resolution(spec, v.0))
            .collect();
        let seeds = super::design_seeds::friction(
            &ds,
            &searched,
            &spec.grid_points(searched.variables.len()),
            &resolutions,
        );
        progress.start((thresholds.len() * spec.max_evaluations) as u64, "design evaluations");
        for &thr in thresholds {
            let eval = |d: Design| {
                let e = match preload {
                    Some(p) => exact(thr, if is_baseline(&d) { None } else { cap }, d, p).0,
                    None => dz::evaluate(&ds, &spec.cost, &space.baseline, thr, &worst, d),
                };
                progress.advance();
                e
            };
            let mut r = super::design_search::design_run(&searched, spec, thr, &seeds, &eval);
            r.confirmation = r.best.as_ref().map(|b| confirm(&fine, thr, preload, b));
            // The preload re-solved on the sweep's grid is the answer.
            if let (Some(b), Some(c)) = (&mut r.best, &r.confirmation)
                && let (Some(p), Some(w)) = (c.added_preload_kg, c.worst_case_mm)
            {
                *b = dz::evaluate(
                    &fine,
                    &spec.cost,
                    &space.baseline,
                    thr,
                    &|_| Ok(w),
                    Design {
                        added_preload_kg: p,
                        ..b.design
                    },
                );
            }
            design_results.push(r);
        }
        progress.finish();
    }
    Ok(DesignSearches {
        criterion: super::criterion::Criterion::of(base),
        narrowed,
        preload: preload_results,
        design_space: space,
        design_cost: spec.cost.clone(),
        design: design_results,
    })
}

/// One design evaluated for an external driver (`hoist evaluate`): the
/// criterion of `hoist optimize` (the worst case over the operating load
/// range at the sweep's load step for `design.orders`, at the study's
/// largest wobble amplitude) against `threshold_mm`, with the tension
/// criteria as constraints and the cost of docs/model.md eq. (49).
pub fn evaluate_design(study: &Study, threshold_mm: f64, design: Design) -> Evaluation {
    let baseline = Space::from_study(study).baseline;
    let fine = match operating_study(study).and_then(|s| criterion_study(&s, &study.design.orders)) {
        Ok(fine) => fine,
        Err(e) => return dz::Evaluation::not_evaluated(&study.design.cost, &baseline, design, e.to_string()),
    };
    let worst = |s: &Study| preload::worst_case(s, 0.0);
    dz::evaluate(&fine, &study.design.cost, &baseline, threshold_mm, &worst, design)
}

/// The amplitude verdict of one evaluated design against `threshold_mm`:
/// "worst W mm{at} (margin M mm)", or the reason it could not be evaluated.
pub fn evaluated_amplitude(title: String, threshold_mm: f64, e: &Evaluation, at: &str) -> super::Verdict {
    let worst = match (e.worst_mm, &e.error) {
        (Some(w), _) => Ok(w),
        (None, Some(err)) => Err(err.clone()),
        (None, None) => Err("no worst case".into()),
    };
    worst_case_verdict(title, threshold_mm, worst, at)
}

/// The amplitude verdict of one worst case [mm] (or why there is none)
/// against `threshold_mm`: "worst W mm{at} (margin M mm)".
pub fn worst_case_verdict(
    title: String,
    threshold_mm: f64,
    worst_mm: std::result::Result<f64, String>,
    at: &str,
) -> super::Verdict {
    use super::verdict::{Judged, amplitude};
    let w = worst_mm.as_ref().ok().copied();
    let mut v = amplitude(
        "amplitude",
        title,
        threshold_mm * 1e-3,
        &[Judged {
            case: "the design".into(),
            max: worst_mm.map(|w| (w * 1e-3, f64::NAN)),
        }],
    );
    if let Some(w) = w {
        v.detail = format!("worst {w:.2} mm{at} (margin {:+.2} mm)", threshold_mm - w);
    }
    v
}

/// The verdicts of one evaluated design (`hoist evaluate`): its amplitude
/// criterion against `threshold_mm`, then its rope-tension criteria.
pub fn evaluation_verdicts(study: &Study, threshold_mm: f64, e: &Evaluation) -> Vec<super::Verdict> {
    let list: Vec<String> = study.design.orders.iter().map(u32::to_string).collect();
    let orders = match list.len() {
        0 => "every order alone and all together".to_string(),
        1 => format!("order {} alone (`design.orders`)", list[0]),
        _ => format!("orders {} each alone (`design.orders`)", list.join(", ")),
    };
    let v = evaluated_amplitude(
        format!(
            "worst catenary amplitude over the operating loads ≤ {} mm ({orders})",
            crate::output::num(threshold_mm)
        ),
        threshold_mm,
        e,
        "",
    );
    let mut out = vec![v];
    if let Some(t) = &e.tension {
        out.extend(super::tension_verdicts(study, t));
    }
    out
}

/// The searches `hoist run` makes for a study with a `[design]` section:
/// at the study's amplitude threshold and the other `design.thresholds_mm`,
/// on the governing criterion unless `design.orders` narrows it.
pub fn from_study(study: &Study, progress: &dyn Progress) -> Result<DesignSearches> {
    let d = &study.design;
    let fine = operating_study(study)?;
    // The study's own threshold always, then the others the study lists.
    let mut thresholds = vec![crate::output::mm_of(study.amplitude_threshold)];
    for t in d.thresholds.iter().map(|&t| crate::output::mm_of(t)) {
        if !thresholds.contains(&t) {
            thresholds.push(t);
        }
    }
    let preload = d.preload_range.map(|range| PreloadSettings {
        range,
        step: d.preload_step,
        tol: d.preload_tolerance,
    });
    let narrowed = super::criterion::Narrowed::of(study, &d.orders, "design.orders");
    searches(study, &fine, &thresholds, narrowed, preload, true, progress)
}
