//! The load sweep of a drum winder (a `[sweep]` section, docs/model.md
//! eq. (41c)): both spans in both directions at every load of the sweep's
//! grid, all orders together on the amplitude criterion (their worst
//! phases, or the study's) at the study's amplitudes. Its verdict judges
//! the loads inside the operating payload range and is the study's
//! governing criterion; a load that cannot be simulated is recorded and
//! the sweep goes on.

use super::span_loads::{LoadMaximum, maxima_at};
use super::verdict::{self, Judged, Verdict};
use crate::progress::{Progress, Silent};
use crate::study::Study;
use rayon::prelude::*;

/// A sweep load that could not be simulated.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FailedLoad {
    /// The payload [kg].
    pub load_kg: f64,
    /// Why, in words.
    pub reason: String,
}

/// The drum winder's load sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WinderSweep {
    /// The sweep's payloads [kg], ascending.
    pub loads_kg: Vec<f64>,
    /// Every load, span and direction that ran, by load.
    pub maxima: Vec<LoadMaximum>,
    /// The loads that could not be simulated.
    pub failed: Vec<FailedLoad>,
}

impl WinderSweep {
    /// The largest maximum inside the operating payload range (None if none ran).
    pub fn governing(&self, study: &Study) -> Option<&LoadMaximum> {
        self.maxima
            .iter()
            .filter(|m| study.in_operating_range(m.load_kg))
            .max_by(|a, b| a.max_mm.total_cmp(&b.max_mm))
    }
}

/// Run the sweep: the loads in parallel (each load's four spans and
/// directions in one batch), one progress unit per load.
pub fn run(study: &Study, progress: &dyn Progress) -> WinderSweep {
    let loads = study.sweep.loads.clone();
    let jobs = super::winder_worst::every_span();
    progress.start(loads.len() as u64, "drum-winder load sweep");
    let runs: Vec<(f64, crate::error::Result<Vec<LoadMaximum>>)> = loads
        .par_iter()
        .map(|&load| {
            let r = maxima_at(study, load, &jobs, &Silent).map(|(m, _)| m);
            progress.advance();
            (load, r)
        })
        .collect();
    progress.finish();
    let mut maxima = Vec::new();
    let mut failed = Vec::new();
    for (load, r) in runs {
        match r {
            Ok(m) => maxima.extend(m),
            Err(e) => failed.push(FailedLoad {
                load_kg: load,
                reason: e.to_string(),
            }),
        }
    }
    WinderSweep {
        loads_kg: loads,
        maxima,
        failed,
    }
}

/// The criterion in words: "both spans' midpoint amplitude ≤ 100 mm over
/// the operating range 0–12000 kg every 1000 kg (lifting and lowering, all
/// orders together at the study's amplitudes, any wobble phases)".
pub fn title(study: &Study) -> String {
    let (lo, hi) = study.payload_range;
    let num = crate::output::num;
    let loads = &study.sweep.loads;
    let step = if loads.len() > 1 { loads[1] - loads[0] } else { 0.0 };
    let phases = if study.phase_criterion == crate::study::PhaseCriterion::Worst {
        "any wobble phases"
    } else {
        "the study's wobble phases"
    };
    format!(
        "both spans' midpoint amplitude ≤ {} over the operating range {}–{} kg{} (lifting and lowering, all orders together at the study's amplitudes, {phases})",
        study.threshold_text(),
        num(lo),
        num(hi),
        if step > 0.0 {
            format!(" every {} kg", num(step))
        } else {
            String::new()
        }
    )
}

/// The sweep verdict: every load inside the operating range, span and
/// direction; a failed load is a case that is not established.
pub fn verdict(study: &Study, sweep: &WinderSweep) -> Verdict {
    let mut judged: Vec<Judged> = sweep
        .maxima
        .iter()
        .filter(|m| study.in_operating_range(m.load_kg))
        .map(|m| Judged {
            case: format!(
                "load {} kg, {} {}",
                crate::output::num(m.load_kg),
                m.span.name(),
                m.direction.name()
            ),
            max: Ok((m.max_mm * 1e-3, m.time_s)),
        })
        .collect();
    judged.extend(
        sweep
            .failed
            .iter()
            .filter(|f| study.in_operating_range(f.load_kg))
            .map(|f| Judged {
                case: format!("load {} kg", crate::output::num(f.load_kg)),
                max: Err(f.reason.clone()),
            }),
    );
    let title = format!("governing criterion: {}", title(study));
    let mut v = verdict::amplitude("sweep_amplitude", title, study.amplitude_threshold, &judged);
    if v.status == verdict::Status::Unchecked {
        v.reason = Some(format!(
            "no case to judge: none of the sweep's loads ({}–{} kg) lies in the operating range {}–{} kg: set sweep.load_from_kg and sweep.load_to_kg inside conveyance.payload_range_kg",
            crate::output::num(sweep.loads_kg.first().copied().unwrap_or(0.0)),
            crate::output::num(sweep.loads_kg.last().copied().unwrap_or(0.0)),
            crate::output::num(study.payload_range.0),
            crate::output::num(study.payload_range.1)
        ));
    }
    v
}
