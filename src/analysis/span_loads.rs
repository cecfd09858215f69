//! The maxima of spans at one payload on the amplitude criterion: each
//! span and direction of a job list, all orders together at their worst
//! phases (the span envelope, docs/model.md eqs. (51)–(52)) or at the
//! study's, with the admissible equal wobble amplitude; shared by the drum
//! winder's analysis loads and load sweep and the friction hoist's vertical
//! rope; and the loads a drum winder's governing criterion judges.

use crate::error::Result;
use crate::model::tension::Direction;
use crate::progress::Progress;
use crate::solve::span_cycle::SpanKind;
use crate::study::Study;
use crate::sweep::orders::{OrderSet, run_order_sets};

/// The largest equal wobble amplitude B on every order [m] that keeps the
/// sum of the single-order histories of `set` ([P19] eq. (22)) under `limit` [m] over the whole cycle.
pub fn admissible_amplitude(set: &OrderSet, limit: f64) -> f64 {
    limit / set.summed_max_at(1.0)
}

/// One span in one direction at one analysis load: what the amplitude
/// verdict judges there.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LoadMaximum {
    /// The payload [kg].
    pub load_kg: f64,
    /// The span.
    pub span: SpanKind,
    /// The direction of the analysed conveyance.
    pub direction: Direction,
    /// All orders together on the criterion (their worst phases, or the
    /// study's under `criteria.phases = "study"`) [mm].
    pub max_mm: f64,
    /// When [s].
    pub time_s: f64,
    /// The largest equal wobble amplitude on every order that keeps it
    /// under the threshold [mm] (for the study's phases: from the sum of
    /// the single-order histories, [P19] eq. (22)).
    pub admissible_equal_mm: f64,
}

/// What the maxima at one load came from.
pub enum AtLoad {
    /// Under the worst-phase criterion: each span's envelope.
    Worst(Vec<super::winder_worst::WorstSpan>),
    /// Under the study-phase criterion: each span's runs of every order
    /// alone and all together.
    Sets(Vec<OrderSet>),
}

/// The spans and directions `jobs` at `load` on the amplitude criterion:
/// all orders together at their worst phases (the span envelope, docs/model.md
/// eqs. (51)–(52)) or at the study's, each with its admissible equal
/// wobble amplitude; and the runs they came from.
pub fn maxima_at(
    study: &Study,
    load: f64,
    jobs: &[(SpanKind, Direction)],
    progress: &dyn Progress,
) -> Result<(Vec<LoadMaximum>, AtLoad)> {
    let thr = study.amplitude_threshold;
    if study.phase_criterion == crate::study::PhaseCriterion::Worst {
        let w = super::winder_worst::worst_spans(study, load, jobs, progress)?;
        let m = w
            .iter()
            .map(|w| LoadMaximum {
                load_kg: load,
                span: w.span,
                direction: w.direction,
                max_mm: w.worst_mm,
                time_s: w.time_s,
                admissible_equal_mm: w.admissible_equal_mm(thr * 1e3),
            })
            .collect();
        Ok((m, AtLoad::Worst(w)))
    } else {
        let orders = study.active_orders();
        let own: Vec<(&Study, SpanKind, Direction)> = jobs.iter().map(|&(span, d)| (study, span, d)).collect();
        progress.start((own.len() * (orders.len() + 1)) as u64, "per-order runs");
        let sets = run_order_sets(&own, load, &orders, None, progress);
        progress.finish();
        let sets = sets?;
        let m = sets
            .iter()
            .map(|s| LoadMaximum {
                load_kg: load,
                span: s.span,
                direction: s.direction,
                max_mm: s.combined.max_abs_midspan * 1e3,
                time_s: s.combined.time_of_max,
                admissible_equal_mm: admissible_amplitude(s, thr) * 1e3,
            })
            .collect();
        Ok((m, AtLoad::Sets(sets)))
    }
}

/// The largest of the maxima (None if empty).
pub fn governing(maxima: &[LoadMaximum]) -> Option<&LoadMaximum> {
    maxima.iter().max_by(|a, b| a.max_mm.total_cmp(&b.max_mm))
}

/// The loads the drum winder's governing criterion judges [kg], ascending:
/// with a load sweep its loads inside the operating range, else the
/// analysis loads.
pub fn governing_loads(study: &Study) -> Vec<f64> {
    let mut loads: Vec<f64> = if study.sweep_requested {
        study
            .sweep
            .loads
            .iter()
            .copied()
            .filter(|&l| study.in_operating_range(l))
            .collect()
    } else {
        study.analysis_loads.clone()
    };
    if loads.is_empty() {
        loads = study.analysis_loads.clone();
    }
    loads.sort_by(f64::total_cmp);
    loads.dedup();
    loads
}
