//! Uncertainty bands (`[uncertainty]`, docs/model.md §12b): the load sweep
//! of the criterion run for Latin-hypercube samples of the uncertain model
//! parameters, and one parameter at a time at its bounds (the tornado).
//!
//! Case 0 is the study itself (nominal); cases 1…2P put parameter i at its
//! lower (1 + 2i) and upper (2 + 2i) bound with the others nominal; the n
//! samples follow. Every case runs the same tasks as the load sweep (with
//! the worst-phase criterion one envelope per load; with a tension
//! deviation the extended grid and the worst-rope fold) on the band's load
//! grid at one amplitude, and its worst-case amplitude at a load is the
//! largest row there: each order alone, all together, worst phases, worst
//! rope. A task's result is a function of its case and load alone, so the
//! bands are identical sequential or parallel, sharded or not, resumed or
//! not.

use super::journal::Journal;
use super::load::{self, LoadRow, Task};
use super::{Progress, map_cases};
use crate::solve::family::FamilyCache;
use crate::study::uncertainty::{Parameter, UncertaintySpec};
use crate::study::{Revision, Study};

/// One parameter set of the bands.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Case {
    /// "nominal", "<key>=min", "<key>=max" or "sample k" (1-based).
    pub label: String,
    /// The value of each uncertain parameter, in the order of the spec.
    pub values: Vec<f64>,
}

/// The cases of the bands: nominal, the tornado's bounds, the samples.
pub fn cases(study: &Study, spec: &UncertaintySpec) -> Vec<Case> {
    let nominal: Vec<f64> = spec.parameters.iter().map(|u| u.parameter.nominal(study)).collect();
    let mut out = vec![Case {
        label: "nominal".into(),
        values: nominal.clone(),
    }];
    for (i, u) in spec.parameters.iter().enumerate() {
        let (lo, hi) = u.distribution.bounds();
        for (end, v) in [("min", lo), ("max", hi)] {
            let mut values = nominal.clone();
            values[i] = v;
            out.push(Case {
                label: format!("{}={end}", u.parameter.key()),
                values,
            });
        }
    }
    let u = super::lhs::latin_hypercube(spec.seed, spec.samples, spec.parameters.len());
    for (k, row) in u.iter().enumerate() {
        out.push(Case {
            label: format!("sample {}", k + 1),
            values: spec
                .parameters
                .iter()
                .zip(row)
                .map(|(p, &x)| p.distribution.quantile(x))
                .collect(),
        });
    }
    out
}

/// The study of one case: the parameters set, the sweep on the band's load
/// grid at the band's amplitude and tolerance, no random-phase samples.
pub fn case_study(study: &Study, spec: &UncertaintySpec, values: &[f64]) -> Result<Study, String> {
    // The study's own value is left as it is (re-deriving the speed
    // profile would move its stage durations by rounding).
    let changed = spec
        .parameters
        .iter()
        .zip(values)
        .filter(|(u, v)| v.to_bits() != u.parameter.nominal(study).to_bits())
        .map(|(u, &v)| u.parameter.revision(v));
    let settings = [
        Revision::SweepLoadsKg(spec.loads.clone()),
        Revision::SweepAmplitudesM(vec![spec.amplitude]),
        Revision::SweepPhaseSamples(0),
        Revision::Rtol(spec.rtol),
        Revision::MagnusAcceleratingStages(spec.magnus_accelerating_stages),
        Revision::WithoutUncertainty,
    ];
    study.revised(changed.chain(settings)).map_err(|e| e.to_string())
}

/// A case ready to run: its study and, with Magnus stages, the cache of
/// the stages every load of the case shares (eq. (33f)); runtime state
/// kept beside the study, not in it.
pub struct BuiltCase {
    /// The case's study (see [`case_study`]).
    pub study: Study,
    /// With Magnus stages, the cache of the stages its loads share (eq. (33f)); None otherwise.
    pub families: Option<FamilyCache>,
}

/// The [`case_study`] of `values` with its empty [`FamilyCache`] over the
/// band's loads.
pub fn build_case(study: &Study, spec: &UncertaintySpec, values: &[f64]) -> Result<BuiltCase, String> {
    let s = case_study(study, spec, values)?;
    let families = spec.magnus_accelerating_stages.then(|| {
        let lo = spec.loads.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = spec.loads.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        FamilyCache::new(&s, lo, hi)
    });
    Ok(BuiltCase { study: s, families })
}

/// One simulation of the bands: a load-sweep task of one case.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseTask {
    /// Index of the case in [`cases`] (0: nominal).
    pub case: usize,
    /// The load-sweep task run for that case.
    pub task: Task,
}

/// The load-sweep tasks of every case: the band's grid and, with a rope
/// tension deviation, its continuation over the widest window of any case
/// (under the laws that count the rope's weight the window of eq. (54)
/// grows with the rope density), so that no case's window is cut. The same
/// list for every case, in load order.
fn case_tasks(study: &Study, spec: &UncertaintySpec) -> Vec<Task> {
    let mut all: Vec<Task> = Vec::new();
    for c in cases(study, spec) {
        let Ok(s) = case_study(study, spec, &c.values) else {
            continue;
        };
        for t in load::tasks(&s) {
            let seen = all.iter().any(|a| {
                a.load.to_bits() == t.load.to_bits()
                    && a.choice == t.choice
                    && a.sample == t.sample
                    && a.factor.to_bits() == t.factor.to_bits()
            });
            if !seen {
                all.push(t);
            }
        }
    }
    // Stable: the tasks of one load keep the order the sweep gives them
    // (the cells in ascending factor).
    all.sort_by(|a, b| a.factor.total_cmp(&b.factor).then(a.load.total_cmp(&b.load)));
    all
}

/// Every task of the bands, case by case in the order of [`cases`].
pub fn tasks(study: &Study, spec: &UncertaintySpec) -> Vec<CaseTask> {
    let n = cases(study, spec).len();
    let per_case = case_tasks(study, spec);
    (0..n)
        .flat_map(|case| per_case.iter().map(move |&task| CaseTask { case, task }))
        .collect()
}

/// The journal id of a task of case `c`.
pub fn id(journal: &Journal, c: &Case, t: &CaseTask, spec: &UncertaintySpec) -> String {
    let values: Vec<String> = c.values.iter().map(|v| format!("{:016x}", v.to_bits())).collect();
    journal.id_scoped(
        &format!(
            "uncertainty|{}|{}|rtol {:016x}{}",
            c.label,
            values.join(","),
            spec.rtol.to_bits(),
            if spec.magnus_accelerating_stages { "|magnus" } else { "" }
        ),
        &t.task,
        &[spec.amplitude],
    )
}

/// The rows of one task (failed rows when its case has no valid study).
fn run_one(built: &Result<BuiltCase, String>, t: &CaseTask, spec: &UncertaintySpec) -> Vec<LoadRow> {
    match built {
        Ok(c) => load::run_bounding_task(&c.study, c.families.as_ref(), &t.task),
        Err(why) => {
            vec![LoadRow::pending(t.task.load, t.task.label(), spec.amplitude * 1e3, String::new()).failed(why)]
        }
    }
}

/// Run `tasks` (a subset of [`tasks`]), taking finished ones from `journal`
/// and recording new ones in it; rows per task in the list's order.
pub fn run_tasks(
    study: &Study,
    spec: &UncertaintySpec,
    tasks: &[CaseTask],
    parallel: bool,
    progress: &dyn Progress,
    journal: Option<&Journal>,
) -> crate::Result<Vec<Vec<LoadRow>>> {
    let cases = cases(study, spec);
    let built: Vec<Result<BuiltCase, String>> = cases.iter().map(|c| build_case(study, spec, &c.values)).collect();
    progress.start(tasks.len() as u64, "uncertainty bands");
    let rows = map_cases(tasks, parallel, progress, |t| match journal {
        Some(j) => {
            let id = id(j, &cases[t.case], t, spec);
            if let Some(rows) = j.finished(&id) {
                return Ok(rows.clone());
            }
            let rows = run_one(&built[t.case], t, spec);
            j.record(&id, &rows)?;
            Ok(rows)
        }
        None => Ok(run_one(&built[t.case], t, spec)),
    });
    progress.finish();
    rows.into_iter().collect()
}

/// The tasks `index % of == shard` of the bands, counting on from the load
/// sweep's `offset` tasks (one numbering over both, as `hoist sweep --shard`).
pub fn shard_tasks(study: &Study, spec: &UncertaintySpec, offset: usize, shard: usize, of: usize) -> Vec<CaseTask> {
    tasks(study, spec)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| (i + offset) % of == shard)
        .map(|(_, t)| t)
        .collect()
}

/// The worst-case amplitude of one case at each band load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseResult {
    /// The case's label (as [`Case::label`]).
    pub label: String,
    /// The value of each uncertain parameter, in the order of the spec.
    pub values: Vec<f64>,
    /// Worst-case amplitude [mm] at each load of the band (None: failed).
    pub worst_mm: Vec<Option<f64>>,
    /// "ok" or why the load has no result.
    pub status: Vec<String>,
    /// The peak over the operating range [mm] (None if a load failed): the
    /// largest of `worst_mm`, refined by golden-section search on the load
    /// within one load step of it (see [`refine`]).
    pub peak_mm: Option<f64>,
    /// The load of the peak [kg] (with a rope tension deviation, the
    /// equivalent payload of the rope that reaches it, in its cell of
    /// docs/model.md eq. (54d)).
    pub peak_load_kg: Option<f64>,
    /// The simulated rope's tension factor at `peak_load_kg`: None for the
    /// mean rope, the cell's factor f_k for another cell of eq. (54d).
    pub peak_tension_factor: Option<f64>,
    /// The largest of `worst_mm` on the band's grid [mm].
    pub grid_peak_mm: Option<f64>,
}

impl CaseResult {
    /// A case from its folded rows.
    fn of(case: &Case, spec: &UncertaintySpec, rows: &[LoadRow]) -> CaseResult {
        let mut worst_mm = Vec::with_capacity(spec.loads.len());
        let mut status = Vec::with_capacity(spec.loads.len());
        for &l in &spec.loads {
            let at: Vec<&LoadRow> = rows.iter().filter(|r| r.load_kg == l).collect();
            let failed = at.iter().find(|r| r.max_abs_midspan_mm.is_none());
            match (failed, at.is_empty()) {
                (Some(r), _) => {
                    worst_mm.push(None);
                    status.push(r.status.clone());
                }
                (None, true) => {
                    worst_mm.push(None);
                    status.push(rows.first().map_or("no rows".into(), |r| r.status.clone()));
                }
                (None, false) => {
                    worst_mm.push(at.iter().filter_map(|r| r.max_abs_midspan_mm).reduce(f64::max));
                    status.push("ok".into());
                }
            }
        }
        let all_ok = worst_mm.iter().all(Option::is_some);
        let peak = worst_mm
            .iter()
            .zip(&spec.loads)
            .filter_map(|(w, &l)| w.map(|w| (w, l)))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .filter(|_| all_ok);
        CaseResult {
            label: case.label.clone(),
            values: case.values.clone(),
            worst_mm,
            status,
            peak_mm: peak.map(|p| p.0),
            peak_load_kg: peak.map(|p| p.1),
            peak_tension_factor: None,
            grid_peak_mm: peak.map(|p| p.0),
        }
    }
}

/// The sample percentile q ∈ [0, 1] of ascending `sorted` values, linear
/// between order statistics at h = (n − 1) q (Hyndman–Fan type 7, eq. (57)).
pub fn percentile(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Percentiles and the exceedance probability of a set of values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Spread {
    /// 5th percentile [mm] (docs/model.md eq. (57)).
    pub p5_mm: f64,
    /// Median (50th percentile) [mm] (docs/model.md eq. (57)).
    pub p50_mm: f64,
    /// 95th percentile [mm] (docs/model.md eq. (57)).
    pub p95_mm: f64,
    /// Fraction of the samples above the threshold.
    pub exceedance: f64,
    /// Samples with a result.
    pub count: usize,
}

impl Spread {
    /// How many samples exceed the threshold.
    pub fn exceeding(&self) -> usize {
        (self.exceedance * self.count as f64).round() as usize
    }

    /// The spread of `values` [mm] against `threshold_mm` (None: no values).
    pub fn of(values: impl Iterator<Item = f64>, threshold_mm: f64) -> Option<Spread> {
        let mut v: Vec<f64> = values.collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        Some(Spread {
            p5_mm: percentile(&v, 0.05),
            p50_mm: percentile(&v, 0.5),
            p95_mm: percentile(&v, 0.95),
            exceedance: v.iter().filter(|&&x| x > threshold_mm).count() as f64 / v.len() as f64,
            count: v.len(),
        })
    }
}

/// The band at one load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Band {
    /// The band's payload [kg].
    pub load_kg: f64,
    /// The spread of the samples' worst-case amplitudes at this load (None: no sample has one).
    pub spread: Option<Spread>,
    /// Samples whose case failed at this load.
    pub failed: usize,
}

/// One bar of the tornado: the peak over the operating range with one
/// parameter at each bound, the others nominal.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TornadoBar {
    /// The parameter varied.
    pub parameter: Parameter,
    /// Its lower bound, in the unit of [`Parameter::unit`].
    pub min_value: f64,
    /// Its upper bound, in the same unit.
    pub max_value: f64,
    /// The peak with the parameter at its lower bound [mm] (None: the case failed).
    pub min_peak_mm: Option<f64>,
    /// The peak with the parameter at its upper bound [mm] (None: the case failed).
    pub max_peak_mm: Option<f64>,
    /// The larger |change| of the peak from the nominal peak [mm].
    pub swing_mm: Option<f64>,
    /// The study's own value, in the same unit.
    pub study_value: f64,
    /// The study's value lies outside [min, max] (e.g. ζ = 0 against a
    /// log-uniform range): both bounds move the peak the same way, so the
    /// bar is a one-sided shift from the study's value, not a spread around it.
    pub study_value_outside: bool,
}

impl TornadoBar {
    /// Whether both bounds move the peak to the same side of `nominal_mm`
    /// (None: a bound failed).
    pub fn same_side(&self, nominal_mm: f64) -> Option<bool> {
        let (a, b) = (self.min_peak_mm?, self.max_peak_mm?);
        Some((a - nominal_mm).signum() == (b - nominal_mm).signum())
    }
}

/// Everything the bands produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bands {
    /// The `[uncertainty]` section the bands ran with.
    pub spec: UncertaintySpec,
    /// The amplitude threshold Y_thr the exceedance counts against [mm].
    pub threshold_mm: f64,
    /// The case of the study's own parameter values (case 0).
    pub nominal: CaseResult,
    /// The tornado's cases: each parameter at its min, then at its max.
    pub bounds: Vec<CaseResult>,
    /// The Latin-hypercube samples, in order (docs/model.md eq. (55)).
    pub samples: Vec<CaseResult>,
    /// The band at each load.
    pub bands: Vec<Band>,
    /// The spread of each sample's peak over the operating range (its
    /// exceedance: the probability that the threshold is exceeded
    /// somewhere in the range).
    pub peak: Option<Spread>,
    /// Samples that failed somewhere (no peak).
    pub failed_samples: usize,
    /// Bars, largest swing first.
    pub tornado: Vec<TornadoBar>,
}

/// Golden-section iterations of the peak refinement: the bracket of two
/// load steps shrinks to 2 × 0.618¹⁴ ≈ 1.5e-3 of a step.
const REFINE_WIDTH: f64 = 1.5e-3;

/// The worst-case amplitude [mm] of a case at payload `load` [kg] for the
/// mean rope: the largest row of the tasks `at` moved to `load` (None if
/// the load cannot run).
fn mean_rope_at(c: &BuiltCase, at: &[Task], load: f64) -> Option<f64> {
    at.iter()
        .flat_map(|t| load::run_bounding_task(&c.study, c.families.as_ref(), &Task { load, ..*t }))
        .map(|r| r.max_abs_midspan_mm)
        .try_fold(f64::MIN, |m, v| v.map(|v| m.max(v)))
}

/// Refine the peak of a case between the band's loads: the largest
/// simulated row over every cell's simulated loads (with a rope tension
/// deviation these cover every window of the operating range, so their
/// maximum is the worst rope's peak, eqs. (54), (54d)), then a golden-section
/// search of the load within one step on either side of it, in its cell (a
/// local maximum: a resonance peak narrower than the step is found if the
/// grid point nearest it is the best). Returns (peak [mm], its load [kg],
/// the simulated rope's tension factor there); None if the case failed.
pub fn refine(c: &BuiltCase, rows: &[LoadRow]) -> Option<(f64, f64, f64)> {
    let s = &c.study;
    let cells = crate::study::deviation::simulated(s);
    let mut best: Option<(f64, f64, usize)> = None;
    for (k, (cell, simulated)) in cells.iter().enumerate() {
        // The tasks cover the widest case's windows; this case's own reach
        // ends at its simulated loads.
        let (first, last) = (simulated.first()?, simulated.last()?);
        let inside = rows
            .iter()
            .filter(|r| !super::deviation::is_rope(r))
            .filter(|r| super::deviation::cell_of(r) == cell.factor)
            .filter(|r| r.load_kg >= *first && r.load_kg <= *last);
        for r in inside {
            let v = r.max_abs_midspan_mm?;
            if best.is_none_or(|b| v > b.0) {
                best = Some((v, r.load_kg, k));
            }
        }
    }
    let (value, at_load, k) = best?;
    let (cell, simulated) = &cells[k];
    let i = simulated.iter().position(|&l| l == at_load)?;
    let lo = simulated[i.saturating_sub(1)];
    let hi = simulated[(i + 1).min(simulated.len() - 1)];
    if hi <= lo {
        return Some((value, at_load, cell.factor));
    }
    let at: Vec<Task> = load::tasks(s)
        .into_iter()
        .filter(|t| t.load == at_load && t.factor == cell.factor)
        .collect();
    let (load, v) = crate::golden::maximise(lo, hi, REFINE_WIDTH * (hi - lo), |l| {
        mean_rope_at(c, &at, l).unwrap_or(f64::MIN)
    });
    Some(if v > value {
        (v, load, cell.factor)
    } else {
        (value, at_load, cell.factor)
    })
}

/// The bands from every case's rows (in the order of [`cases`]), each
/// case's peak refined between the band's loads ([`refine`]).
pub fn summarise(
    study: &Study,
    spec: &UncertaintySpec,
    rows: Vec<Vec<LoadRow>>,
    parallel: bool,
    progress: &dyn Progress,
) -> Bands {
    let cases = cases(study, spec);
    let per_case = case_tasks(study, spec).len();
    let mut grouped = Vec::with_capacity(cases.len());
    let mut it = rows.into_iter();
    for c in &cases {
        let rows: Vec<LoadRow> = it.by_ref().take(per_case.max(1)).flatten().collect();
        grouped.push((c, build_case(study, spec, &c.values), rows));
    }
    progress.start(grouped.len() as u64, "uncertainty peaks");
    let mut results = map_cases(&grouped, parallel, progress, |(c, built, rows)| {
        let Ok(b) = built else {
            return CaseResult::of(c, spec, rows);
        };
        let mut r = CaseResult::of(c, spec, &super::deviation::fold(&b.study, rows.clone()));
        if r.peak_mm.is_some()
            && let Some((v, load, factor)) = refine(b, rows)
        {
            r.peak_mm = Some(v.max(r.peak_mm.unwrap_or(v)));
            r.peak_load_kg = Some(load);
            r.peak_tension_factor = (factor != 1.0).then_some(factor);
        }
        r
    });
    progress.finish();
    let threshold_mm = study.amplitude_threshold * 1e3;
    let p = spec.parameters.len();
    let samples = results.split_off(1 + 2 * p);
    let bounds = results.split_off(1);
    let nominal = results.pop().expect("the nominal case");
    let bands = spec
        .loads
        .iter()
        .enumerate()
        .map(|(i, &load_kg)| Band {
            load_kg,
            spread: Spread::of(samples.iter().filter_map(|s| s.worst_mm[i]), threshold_mm),
            failed: samples.iter().filter(|s| s.worst_mm[i].is_none()).count(),
        })
        .collect();
    let mut tornado: Vec<TornadoBar> = spec
        .parameters
        .iter()
        .enumerate()
        .map(|(i, u)| {
            let (lo, hi) = (&bounds[2 * i], &bounds[2 * i + 1]);
            let swing = match (nominal.peak_mm, lo.peak_mm, hi.peak_mm) {
                (Some(n), Some(a), Some(b)) => Some((a - n).abs().max((b - n).abs())),
                _ => None,
            };
            let (min_value, max_value) = u.distribution.bounds();
            let study_value = u.parameter.nominal(study);
            TornadoBar {
                parameter: u.parameter,
                min_value,
                max_value,
                min_peak_mm: lo.peak_mm,
                max_peak_mm: hi.peak_mm,
                swing_mm: swing,
                study_value,
                // A bound typed equal to the study's value is not outside.
                study_value_outside: {
                    let tol = 1e-12 * study_value.abs().max(max_value.abs()).max(f64::MIN_POSITIVE);
                    study_value < min_value - tol || study_value > max_value + tol
                },
            }
        })
        .collect();
    tornado.sort_by(|a, b| b.swing_mm.unwrap_or(-1.0).total_cmp(&a.swing_mm.unwrap_or(-1.0)));
    Bands {
        spec: spec.clone(),
        threshold_mm,
        peak: Spread::of(samples.iter().filter_map(|s| s.peak_mm), threshold_mm),
        failed_samples: samples.iter().filter(|s| s.peak_mm.is_none()).count(),
        nominal,
        bounds,
        samples,
        bands,
        tornado,
    }
}

/// Run the bands of `study` (resumable through `journal`).
pub fn run(
    study: &Study,
    spec: &UncertaintySpec,
    parallel: bool,
    progress: &dyn Progress,
    journal: Option<&Journal>,
) -> crate::Result<Bands> {
    let all = tasks(study, spec);
    let rows = run_tasks(study, spec, &all, parallel, progress, journal)?;
    Ok(summarise(study, spec, rows, parallel, progress))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_set() {
        let v: Vec<f64> = (1..=101).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.05), 6.0);
        assert_eq!(percentile(&v, 0.5), 51.0);
        assert_eq!(percentile(&v, 0.95), 96.0);
        // Between order statistics: h = 3 × 0.5 = 1.5.
        assert_eq!(percentile(&[1.0, 2.0, 4.0, 8.0], 0.5), 3.0);
        assert_eq!(percentile(&[7.0], 0.95), 7.0);
        let s = Spread::of(v.iter().copied(), 90.0).unwrap();
        assert!((s.exceedance - 11.0 / 101.0).abs() < 1e-15);
    }
}
