//! The design searches of a friction hoist (docs/model.md §12): the
//! smallest added preload per threshold (the slip factors' bound by
//! bisection, then a scan on the load grid from one continued sweep, eq.
//! (54c), and Brent refinement) and, with a
//! catenary-length or speed range, the
//! multi-variable design (contour grid, Nelder–Mead from its cheapest
//! feasible point), each confirmed on the sweep's load grid. Results are
//! values; `report` renders them.

use crate::error::{Error, Result};
use crate::limits::TensionCheck;
use crate::optimize::design::{self as dz, Design, DesignOutcome, DesignStatus, Evaluation, Space, Variable};
use crate::optimize::preload::{self, PreloadStatus};
use crate::progress::Progress;
use crate::study::{CostWeights, Revision, Study};
use std::collections::HashMap;
use std::sync::Mutex;

/// Largest coarse preload grid (each point is a full load sweep).
pub const MAX_PRELOAD_POINTS: usize = 1000;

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

/// The coarse preload scan [kg].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PreloadSettings {
    /// Bounds of the added preload.
    pub range: (f64, f64),
    /// Coarse step.
    pub step: f64,
    /// Resolution of the refinement.
    pub tol: f64,
}

impl PreloadSettings {
    /// Checked settings: step and resolution > 0, at most
    /// [`MAX_PRELOAD_POINTS`] coarse points. `option` names the command-line
    /// flag (or study key) in the error.
    pub fn new(range: (f64, f64), step: f64, tol: f64, option: &str) -> Result<Self> {
        if !(step > 0.0 && tol > 0.0) {
            return Err(Error::Usage {
                option: format!("{option} / the refinement resolution"),
                value: format!("{step} / {tol}"),
                allowed: "must be > 0".into(),
            });
        }
        let points = (range.1 - range.0) / step;
        if points > MAX_PRELOAD_POINTS as f64 {
            return Err(Error::Usage {
                option: option.into(),
                value: format!("{step} (with a preload range of {} – {} kg)", range.0, range.1),
                allowed: format!(
                    "the coarse scan would need {:.0} load sweeps; at most {MAX_PRELOAD_POINTS}: give a larger step (the refinement resolves to the given resolution)",
                    points.ceil() + 1.0
                ),
            });
        }
        Ok(PreloadSettings { range, step, tol })
    }
}

/// One evaluated preload.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PreloadPoint {
    /// Added preload on both conveyances Δp [kg].
    pub added_preload_kg: f64,
    /// Worst-case catenary amplitude over the criterion's load sweep at that preload [mm].
    pub worst_case_mm: f64,
}

/// The preload search at one threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PreloadResult {
    /// Amplitude threshold Y_thr of this search [mm].
    pub threshold_mm: f64,
    /// Wobble orders of the amplitude criterion, each alone.
    pub orders: Vec<u32>,
    /// The criterion also runs all orders together.
    pub combined: bool,
    /// Wobble amplitude of every criterion order [mm] (the study's largest).
    pub amplitude_mm: f64,
    /// Bounds of the added preload searched [kg].
    pub bounds_kg: [f64; 2],
    /// The outcome over every criterion.
    pub status: PreloadStatus,
    /// The outcome of the amplitude criterion alone (None: not evaluated,
    /// because no preload within the bounds passes the slip criteria).
    pub amplitude_status: Option<PreloadStatus>,
    /// The constraint that decides an infeasible outcome.
    pub binding_constraint: Option<String>,
    /// Smallest added preload Δp at which the slip and amplitude criteria hold [kg] (None if
    /// none within the bounds does); `status` says whether the other tension criteria hold there.
    pub added_preload_kg: Option<f64>,
    /// Worst-case amplitude at `added_preload_kg` [mm].
    pub worst_case_mm: Option<f64>,
    /// Threshold − worst case at `added_preload_kg` [mm].
    pub amplitude_margin_mm: Option<f64>,
    /// Maximum quasistatic tension of the heaviest head rope without added preload [kN]
    /// (docs/model.md eq. (6)).
    pub max_rope_tension_kn_before: f64,
    /// The same at `added_preload_kg` [kN].
    pub max_rope_tension_kn_after: Option<f64>,
    /// The rope-tension check without added preload.
    pub tension_before: TensionCheck,
    /// The rope-tension check at `added_preload_kg`.
    pub tension_after: Option<TensionCheck>,
    /// Preloads evaluated (the points of `curve`).
    pub evaluations: usize,
    /// The step of the scan [kg]: the load step when every scan point is
    /// the load sweep shifted by the preload (`load_shift`), else the
    /// coarse step with a sweep per point.
    pub scan_step_kg: f64,
    /// Whether the scan points come from one continued sweep (eq. (54c)).
    pub load_shift: bool,
    /// Wall time of the search [s].
    pub wall_s: f64,
    /// (preload [kg], worst case [mm]) sorted by preload.
    pub curve: Vec<(f64, f64)>,
    /// The tension check at each point of `curve` (in the curve's CSV, not
    /// in the JSON: one full check per point of a load-step scan would
    /// swell it to megabytes).
    #[serde(skip)]
    pub curve_tensions: Vec<TensionCheck>,
    /// The evaluations in the order they were made.
    pub history: Vec<PreloadPoint>,
}

/// The contour grid of the multi-variable design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContourGrid {
    /// Grid points per axis (`design.contour_points`).
    pub points_per_axis: usize,
    /// The two variables on the axes (None with fewer than two variables).
    pub axes: Option<[Variable; 2]>,
    /// Values of the first axis variable, in its unit (`Variable::label`).
    pub x: Vec<f64>,
    /// Values of the second axis variable, in its unit.
    pub y: Vec<f64>,
    /// Worst case [mm] at (x[i], y[j]) (NaN: the design could not run).
    pub worst_mm: Vec<Vec<f64>>,
    /// The study's design on the two axes.
    pub baseline: Option<[f64; 2]>,
    /// The other variables of the search, held at the study's values on
    /// the grid (the map is a slice through them).
    pub others_at_baseline: Vec<(Variable, f64)>,
}

/// The chosen design checked on the sweep's finer load grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Confirmation {
    /// Load step of the sweep's load grid [kg] (None with a single load).
    pub load_step_kg: Option<f64>,
    /// Worst case of the chosen design on that grid [mm] (None if it could not run).
    pub worst_case_mm: Option<f64>,
    /// Why the chosen design could not run on that grid.
    pub error: Option<String>,
    /// The worst case on that grid is at most the threshold.
    pub within_threshold: bool,
}

/// The multi-variable design at one threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignResult {
    /// Amplitude threshold Y_thr of this search [mm].
    pub threshold_mm: f64,
    /// What the optimiser concluded.
    pub status: DesignStatus,
    /// The cheapest design evaluated feasible (None if none is).
    pub best: Option<Evaluation>,
    /// The constraint that binds at the least-violating design when none is feasible.
    pub binding_constraint: Option<String>,
    /// Nelder–Mead iterations.
    pub iterations: u64,
    /// Designs evaluated, the contour grid included.
    pub evaluations: usize,
    /// The grid of the first two variables: the search's start and the contour chart.
    pub contour_grid: ContourGrid,
    /// Every evaluation in order (the grid first).
    pub history: Vec<Evaluation>,
    /// The optimiser's evaluations after the grid, on the contour axes.
    pub path: Vec<(f64, f64)>,
    /// The chosen design on the sweep's finer load grid (None without a chosen design, and for a
    /// drum winder).
    pub confirmation: Option<Confirmation>,
    /// Wall time of the search [s].
    pub wall_s: f64,
}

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

/// The preload search of one criterion study; worst cases are shared
/// between thresholds.
struct PreloadRun<'a> {
    study: &'a Study,
    settings: PreloadSettings,
    memo: Mutex<HashMap<u64, f64>>,
    /// The worst case at every multiple of the load step, from one sweep
    /// (docs/model.md eq. (54c)), run by the first search that needs it;
    /// None when the load grid is not uniform.
    shifted: std::sync::OnceLock<Option<preload::ShiftedSweep>>,
}

impl PreloadRun<'_> {
    fn worst(&self, p: f64) -> Result<f64> {
        if let Some(w) = self.shifted.get().and_then(Option::as_ref).and_then(|s| s.worst(p)) {
            return w;
        }
        if let Some(w) = self.memo.lock().ok().and_then(|m| m.get(&p.to_bits()).copied()) {
            return Ok(w);
        }
        let w = preload::worst_case(self.study, p)?;
        if let Ok(mut m) = self.memo.lock() {
            m.insert(p.to_bits(), w);
        }
        Ok(w)
    }

    /// Search at one threshold [mm].
    fn run(&self, thr: f64, progress: &dyn Progress) -> Result<PreloadResult> {
        let (lo, hi) = self.settings.range;
        let check = |p: f64| crate::limits::check(self.study, p);
        let started = std::time::Instant::now();
        // 1. The slip factors rise with the preload: the smallest preload at
        //    which they hold bounds the search from below (no simulation).
        let Some(p0) = smallest_passing_preload(self.study, lo, hi, self.settings.tol) else {
            let c = check(hi);
            let v = c.constraints.iter().find(|k| k.improves_with_preload && !k.passes);
            return Ok(self.infeasible(thr, v.map(|k| binding_text(k, hi)), started));
        };
        // 2. The amplitude from there on.
        //    With the continued sweep every multiple of the load step is
        //    free, so the scan runs on the load grid itself; otherwise on
        //    the coarse step, a sweep per point.
        self.shifted
            .get_or_init(|| preload::ShiftedSweep::run(self.study, self.settings.range.1));
        let (scan_step, load_shift) = self.scan_step();
        let mut grid = vec![p0];
        grid.extend(crate::grid::covering(lo, hi, scan_step).into_iter().filter(|&g| g > p0));
        let mut out = preload::search(&grid, thr, self.settings.tol, &|p| self.worst(p), progress)?;
        if p0 > lo && out.status == PreloadStatus::AlreadyFeasible {
            out.status = PreloadStatus::Converged;
        }
        let wall = started.elapsed().as_secs_f64();
        // 3. The other tension criteria get worse with the preload: if the
        //    smallest passing preload breaks one, every larger one does too.
        let at = out.preload_kg.map(check);
        let violated = at.as_ref().and_then(|c| c.violated().cloned());
        let status = match (&out.status, &violated) {
            (_, Some(_)) => PreloadStatus::InfeasibleWithinBounds,
            (s, None) => *s,
        };
        let binding = match (&violated, out.status) {
            (Some(c), _) => Some(binding_text(c, out.preload_kg.unwrap_or(0.0))),
            (None, PreloadStatus::InfeasibleWithinBounds) => Some(format!(
                "amplitude: worst {:.2} mm > {thr} mm at every preload up to {hi} kg",
                out.curve.iter().map(|c| c.1).fold(f64::INFINITY, f64::min)
            )),
            _ => None,
        };
        let before = check(0.0);
        Ok(PreloadResult {
            threshold_mm: thr,
            orders: self.study.sweep.orders.clone(),
            combined: self.study.sweep.combined,
            amplitude_mm: self.study.sweep.amplitudes[0] * 1e3,
            bounds_kg: [lo, hi],
            status,
            amplitude_status: Some(out.status),
            binding_constraint: binding,
            added_preload_kg: out.preload_kg,
            worst_case_mm: out.worst_mm,
            amplitude_margin_mm: out.margin_mm,
            max_rope_tension_kn_before: before.max_rope_tension_n / 1e3,
            max_rope_tension_kn_after: at.as_ref().map(|c| c.max_rope_tension_n / 1e3),
            tension_before: before,
            tension_after: at,
            evaluations: out.curve.len(),
            scan_step_kg: scan_step,
            load_shift,
            wall_s: wall,
            curve_tensions: out.curve.iter().map(|&(p, _)| check(p)).collect(),
            curve: out.curve,
            history: out
                .history
                .iter()
                .map(|&(p, w)| PreloadPoint {
                    added_preload_kg: p,
                    worst_case_mm: w,
                })
                .collect(),
        })
    }
}

impl PreloadRun<'_> {
    /// The step [kg] of the preload scan: the load step when the continued
    /// sweep gives every multiple of it, else the coarse step.
    /// Whether it reads the continued sweep.
    fn scan_step(&self) -> (f64, bool) {
        match self.shifted.get().and_then(Option::as_ref) {
            Some(s) if s.worst(self.settings.range.0).is_some() => (s.step_kg, true),
            _ => (self.settings.step, false),
        }
    }

    /// The result when no preload within the bounds passes a criterion that
    /// improves with preload (no amplitude run needed).
    fn infeasible(&self, thr: f64, binding: Option<String>, started: std::time::Instant) -> PreloadResult {
        let before = crate::limits::check(self.study, 0.0);
        PreloadResult {
            threshold_mm: thr,
            orders: self.study.sweep.orders.clone(),
            combined: self.study.sweep.combined,
            amplitude_mm: self.study.sweep.amplitudes[0] * 1e3,
            bounds_kg: [self.settings.range.0, self.settings.range.1],
            status: PreloadStatus::InfeasibleWithinBounds,
            amplitude_status: None,
            binding_constraint: binding,
            added_preload_kg: None,
            worst_case_mm: None,
            amplitude_margin_mm: None,
            max_rope_tension_kn_before: before.max_rope_tension_n / 1e3,
            max_rope_tension_kn_after: None,
            tension_before: before,
            tension_after: None,
            evaluations: 0,
            scan_step_kg: self.settings.step,
            load_shift: false,
            wall_s: started.elapsed().as_secs_f64(),
            curve: Vec::new(),
            curve_tensions: Vec::new(),
            history: Vec::new(),
        }
    }
}

/// "name: value vs limit limit unit at +p kg".
fn binding_text(c: &crate::limits::Constraint, preload: f64) -> String {
    format!(
        "{}: {:.3} vs limit {:.3} {} at +{} kg",
        c.name, c.value, c.limit, c.unit, preload
    )
}

/// The smallest preload in [lo, hi] (to `tol` kg) at which every criterion
/// that improves with preload holds (the slip factors); None if even `hi`
/// fails. Bisection: those criteria are monotonic in the preload.
pub fn smallest_passing_preload(study: &Study, lo: f64, hi: f64, tol: f64) -> Option<f64> {
    let ok = |p: f64| {
        crate::limits::check(study, p)
            .constraints
            .iter()
            .filter(|c| c.improves_with_preload)
            .all(|c| c.passes)
    };
    if ok(lo) {
        return Some(lo);
    }
    if !ok(hi) {
        return None;
    }
    let (mut a, mut b) = (lo, hi);
    while b - a > tol {
        let m = 0.5 * (a + b);
        if ok(m) { b = m } else { a = m }
    }
    Some(b)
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
    let at = Design {
        added_preload_kg: 0.0,
        ..d
    };
    let fail = |e: String| (Evaluation::not_evaluated(weights, base, at, e), None);
    let st = match dz::apply(ds, &at) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    let Some(shifted) = preload::ShiftedSweep::run(&st, range.1) else {
        return fail("the design's load grid is not uniform: the preload cannot be read as a shift of the load".into());
    };
    let h = shifted.step_kg;
    // The slip factors' bound, then every multiple of the step above it.
    let from = smallest_passing_preload(&st, range.0, range.1, 0.5 * h).unwrap_or(range.1);
    let first = (from / h - 1e-9).ceil().max(0.0) as usize;
    let last = (range.1 / h + 1e-9).floor() as usize;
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
        Some((p, w)) => (at(p, w), None),
        None => fail(format!("no preload up to {} kg keeps the slip factors", range.1)),
    }
}

/// The multi-variable design at one threshold [mm].
pub(crate) fn design_run(
    space: &Space,
    spec: &crate::study::DesignSpec,
    thr: f64,
    eval: &(dyn Fn(Design) -> Evaluation + Sync),
) -> DesignResult {
    let started = std::time::Instant::now();
    let n = spec.contour_points;
    let vars = &space.variables;
    let (xs, ys, grid, axes) = if vars.len() >= 2 {
        let axes = (vars[0].0, vars[1].0);
        let (xs, ys, g) = dz::grid(space, axes, (vars[0].1, vars[1].1), n, eval);
        (xs, ys, g, Some(axes))
    } else {
        (vec![], vec![], vec![], None)
    };
    let seeds: Vec<Evaluation> = grid.iter().flatten().cloned().collect();
    let out: DesignOutcome = crate::optimize::simplex::minimise(space, &spec.cost, &seeds, spec.max_evaluations, eval);
    let path: Vec<(f64, f64)> = match axes {
        Some((ax, ay)) => out.history[seeds.len().min(out.history.len())..]
            .iter()
            .map(|e| (ax.get(&e.design), ay.get(&e.design)))
            .collect(),
        None => Vec::new(),
    };
    DesignResult {
        threshold_mm: thr,
        status: out.status,
        binding_constraint: out.binding,
        iterations: out.iterations,
        evaluations: out.history.len(),
        contour_grid: ContourGrid {
            points_per_axis: n,
            axes: axes.map(|(a, b)| [a, b]),
            worst_mm: grid
                .iter()
                .map(|col| col.iter().map(|e| e.worst_mm.unwrap_or(f64::NAN)).collect())
                .collect(),
            x: xs,
            y: ys,
            baseline: axes.map(|(ax, ay)| [ax.get(&space.baseline), ay.get(&space.baseline)]),
            others_at_baseline: vars.iter().skip(2).map(|(v, _)| (*v, v.get(&space.baseline))).collect(),
        },
        best: out.best,
        history: out.history,
        path,
        confirmation: None,
        wall_s: started.elapsed().as_secs_f64(),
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
        let search = PreloadRun {
            study: &eval_study,
            settings,
            memo: Default::default(),
            shifted: Default::default(),
        };
        for &thr in thresholds {
            progress.note(&format!("preload search at {} mm", crate::output::num(thr)));
            preload_results.push(search.run(thr, progress)?);
        }
    }

    let space = Space::from_study(base);
    let mut design_results = Vec::new();
    let multi = space.variables.iter().any(|v| v.0 != Variable::AddedPreload);
    if multi && run_design {
        let (lo, hi) = base.payload_range;
        let ds = criterion_study(base, crit_orders)?.derived([Revision::SweepLoadsKg(crate::grid::covering(
            lo,
            hi,
            spec.load_step,
        ))])?;
        type Memo = Mutex<HashMap<[u64; 3], std::result::Result<f64, String>>>;
        let memo: Memo = Default::default();
        let worst = |st: &Study| -> Result<f64> {
            let key = [
                st.ropes.conveyance_mass.to_bits(),
                st.catenary_length.to_bits(),
                st.profile.max_speed.to_bits(),
            ];
            if let Some(r) = memo.lock().ok().and_then(|m| m.get(&key).cloned()) {
                return r.map_err(|reason| Error::Simulation { time_s: None, reason });
            }
            let r = preload::worst_case(st, 0.0);
            if let Ok(mut m) = memo.lock() {
                m.insert(key, r.as_ref().map(|w| *w).map_err(|e| e.to_string()));
            }
            r
        };
        let fine = criterion_study(fine, crit_orders)?;
        let n = spec.contour_points;
        progress.start(
            (thresholds.len() * spec.max_evaluations + n * n) as u64,
            "design evaluations",
        );
        for &thr in thresholds {
            let eval = |d: Design| {
                let e = dz::evaluate(&ds, &spec.cost, &space.baseline, thr, &worst, d);
                progress.advance();
                e
            };
            let mut r = design_run(&space, spec, thr, &eval);
            // Confirm the chosen design on the fine load grid of the study's sweep.
            if let Some(best) = &r.best {
                let confirmed = dz::apply(&fine, &best.design).and_then(|st| preload::worst_case(&st, 0.0));
                r.confirmation = Some(Confirmation {
                    load_step_kg: fine.sweep.loads.get(1).map(|l| l - fine.sweep.loads[0]),
                    worst_case_mm: confirmed.as_ref().ok().copied(),
                    error: confirmed.as_ref().err().map(|e| e.to_string()),
                    within_threshold: confirmed.as_ref().is_ok_and(|w| *w <= thr),
                });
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
