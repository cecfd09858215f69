//! A source's own remedy reproduced (`[[reference.remedy]]`): the preload a
//! paper adds to both conveyances, judged on the paper's narrower
//! criterion (some orders alone, at the study's phases) and on the study's
//! governing criterion (docs/model.md eq. (41a)), each over the operating
//! range before and after. A reproduction row of the report, never the
//! recommendation: it shows whether the paper's reasoning holds on the
//! question the study asks.

use super::criterion::{Criterion, orders_text};
use crate::error::Result;
use crate::optimize::preload::worst_case;
use crate::study::{PhaseCriterion, Remedy, Revision, Study};

/// One remedy, reproduced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RemedyResult {
    /// The remedy as the study states it.
    pub remedy: Remedy,
    /// The source's criterion in words.
    pub source_criterion: String,
    /// Worst case over the operating range on the source's criterion without / with the preload [mm]
    /// (None: could not run, see `error`).
    pub source_mm: [Option<f64>; 2],
    /// The same on the governing criterion [mm].
    pub governing_mm: [Option<f64>; 2],
    /// The governing threshold Y_thr [mm].
    pub threshold_mm: f64,
    /// The first error of a run that failed.
    pub error: Option<String>,
}

impl RemedyResult {
    /// The remedy keeps the governing criterion within its threshold.
    pub fn passes_governing(&self) -> bool {
        self.governing_mm[1].is_some_and(|w| w <= self.threshold_mm)
    }
}

/// Reproduce each remedy of `study` on its operating range (the load
/// sweep's grid). `governing_before_mm` is the governing worst case of the
/// study's design when the caller has it (the sweep's verdict).
pub fn reproduce(study: &Study, governing_before_mm: Option<f64>) -> Result<Vec<RemedyResult>> {
    let remedies = &study.reference.remedies;
    if remedies.is_empty() {
        return Ok(Vec::new());
    }
    let fine = super::design::operating_study(study)?;
    let governing = super::design::governing_study(&fine)?;
    let criterion = Criterion::of(study);
    let mut out = Vec::new();
    for r in remedies {
        let source = fine.derived([
            Revision::PhaseCriterion(PhaseCriterion::Study),
            Revision::SweepOrders(r.orders.clone()),
            Revision::SweepCombined(false),
            Revision::SweepPhaseSamples(0),
            Revision::SweepAmplitudesM(vec![criterion.amplitude_mm * 1e-3]),
        ])?;
        let mut error = None;
        let mut keep = |w: Result<f64>| match w {
            Ok(w) => Some(w),
            Err(e) => {
                error.get_or_insert(e.to_string());
                None
            }
        };
        let source_mm = [
            keep(worst_case(&source, 0.0)),
            keep(worst_case(&source, r.added_preload_kg)),
        ];
        let before = match governing_before_mm {
            Some(w) => Some(w),
            None => keep(worst_case(&governing, 0.0)),
        };
        let governing_mm = [before, keep(worst_case(&governing, r.added_preload_kg))];
        out.push(RemedyResult {
            remedy: r.clone(),
            source_criterion: format!(
                "{} at the study's phases, {} mm{}",
                orders_text(&r.orders, false),
                crate::output::num(criterion.amplitude_mm),
                criterion.rope
            ),
            source_mm,
            governing_mm,
            threshold_mm: criterion.threshold_mm,
            error,
        });
    }
    Ok(out)
}
