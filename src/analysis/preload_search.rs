//! The preload search of a friction hoist (docs/model.md §12): the
//! smallest added preload per threshold (the slip factors' bound by
//! bisection, then a scan on the load grid from one continued sweep, eq.
//! (54c), and Brent refinement), with the tension criteria that worsen with
//! preload checked at its answer.

use crate::error::{Error, Result};
use crate::limits::TensionCheck;
use crate::optimize::preload::{self, PreloadStatus};
use crate::progress::Progress;
use crate::study::Study;
use std::collections::HashMap;
use std::sync::Mutex;

/// Largest coarse preload grid (each point is a full load sweep).
pub const MAX_PRELOAD_POINTS: usize = 1000;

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

/// The preload search of one criterion study; worst cases are shared
/// between thresholds.
pub(crate) struct PreloadRun<'a> {
    study: &'a Study,
    settings: PreloadSettings,
    memo: Mutex<HashMap<u64, f64>>,
    /// The worst case at every multiple of the load step, from one sweep
    /// (docs/model.md eq. (54c)), run by the first search that needs it;
    /// None when the load grid is not uniform.
    shifted: std::sync::OnceLock<Option<preload::ShiftedSweep>>,
}

impl<'a> PreloadRun<'a> {
    /// The search of `study` with `settings`, nothing run yet.
    pub(crate) fn new(study: &'a Study, settings: PreloadSettings) -> Self {
        PreloadRun {
            study,
            settings,
            memo: Default::default(),
            shifted: Default::default(),
        }
    }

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
    pub(crate) fn run(&self, thr: f64, progress: &dyn Progress) -> Result<PreloadResult> {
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
