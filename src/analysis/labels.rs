//! Words for what a verdict judges, shared by the verdicts and the reports.

use crate::study::{PhaseCriterion, Study};

/// The phases an amplitude verdict holds for, in words.
pub fn phases_text(study: &Study) -> &'static str {
    phase_criterion_text(study.phase_criterion)
}

/// A phase criterion in words.
pub fn phase_criterion_text(phases: PhaseCriterion) -> &'static str {
    match phases {
        PhaseCriterion::Worst => "any wobble phases",
        PhaseCriterion::Study => "the study's wobble phases",
    }
}

/// Which rope an amplitude criterion judges: with a rope tension deviation
/// the sweep judges the worst rope (`rope = true`), the analysis cases the
/// mean rope; "" without a deviation.
pub fn rope_text(study: &Study, rope: bool) -> String {
    let d = study.rope_tension_deviation;
    let measured = &study.rope_tension_factors;
    match (crate::study::deviation::judges_ropes(study), rope) {
        (false, _) => String::new(),
        (true, true) if !measured.is_empty() => format!(
            ", each of the {} ropes at its measured tension factor (and the mean rope)",
            measured.len()
        ),
        (true, true) => format!(
            ", any rope within ±{} % of the mean tension",
            crate::output::num(d * 100.0)
        ),
        (true, false) => ", the mean rope tension".into(),
    }
}
