//! A friction hoist's vertical rope, judged as a criterion of its own: the
//! span model of docs/model.md §6 (the one `hoist simulate --span vertical`
//! runs) at every analysis load, in the study's direction, all orders
//! together at the criterion's phases, against the study's threshold; its
//! convergence over the mode ladder at its governing load (eq. (47)).
//!
//! With `vertical.longitudinal_modes` > 0 the coupled rope is not linear in
//! the wobble, so the worst-phase bound (eqs. (51)–(52)) is taken on the
//! transverse model, and one coupled run at the study's phases at the
//! governing load says how much the longitudinal field moves it.

use super::convergence::{self, Check};
use super::span_loads::{LoadMaximum, governing, maxima_at};
use super::verdict::Verdict;
use super::winder::span_verdict;
use super::winder_sweep::FailedLoad;
use crate::error::Result;
use crate::progress::Progress;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, simulate_span};
use crate::study::{PhaseCriterion, Study};

/// The longitudinal field's effect on the transverse maximum, at the study's
/// phases and the governing load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Coupling {
    /// `vertical.longitudinal_modes`.
    pub longitudinal_modes: usize,
    /// The coupled model's midpoint maximum [mm].
    pub coupled_mm: f64,
    /// The transverse model's midpoint maximum [mm].
    pub transverse_mm: f64,
}

/// The vertical rope of a friction hoist on the amplitude criterion.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VerticalRope {
    /// Every analysis load in the study's direction that ran.
    pub loads: Vec<LoadMaximum>,
    /// The analysis loads that could not be simulated.
    pub failed: Vec<FailedLoad>,
    /// The phases judged (the study's criterion).
    pub phases: PhaseCriterion,
    /// The load with the largest maximum [kg]: the convergence check's (None if no load ran).
    pub governing_load_kg: Option<f64>,
    /// The convergence check at the governing load (docs/model.md eq. (47)), or why there is none.
    pub convergence: std::result::Result<Check, String>,
    /// With `vertical.longitudinal_modes` > 0 under the worst-phase criterion:
    /// what the bound leaves out, or why the coupled run failed.
    pub coupling: Option<std::result::Result<Coupling, String>>,
}

/// The study the bound is taken on: under the worst-phase criterion the
/// transverse model (a coupled rope is not linear in the wobble).
fn judged_study(study: &Study) -> Result<Study> {
    if study.phase_criterion == PhaseCriterion::Worst && study.vertical.longitudinal_modes > 0 {
        study.derived([crate::study::Revision::TransverseOnly])
    } else {
        Ok(study.clone())
    }
}

/// Judge the vertical rope of the friction hoist `study` at every analysis
/// load. A load, the convergence check or the coupled run that cannot be
/// simulated is recorded, not fatal (the run's other criteria stand).
pub fn judge(study: &Study, progress: &dyn Progress) -> Result<VerticalRope> {
    let s = judged_study(study)?;
    let direction = s.ropes.direction;
    let jobs = [(SpanKind::Vertical, direction)];
    let mut loads = Vec::new();
    let mut failed = Vec::new();
    for &load in &s.analysis_loads {
        match maxima_at(&s, load, &jobs, progress) {
            Ok((m, _)) => loads.extend(m),
            Err(e) => failed.push(FailedLoad {
                load_kg: load,
                reason: e.to_string(),
            }),
        }
    }
    let Some(top) = governing(&loads).map(|m| m.load_kg) else {
        return Ok(VerticalRope {
            loads,
            failed,
            phases: s.phase_criterion,
            governing_load_kg: None,
            convergence: Err("no analysis load of the vertical rope could be simulated".into()),
            coupling: None,
        });
    };
    let case = Case {
        payload: top,
        orders: s.active_orders(),
    };
    let known: Vec<_> = loads
        .iter()
        .filter(|m| m.load_kg == top)
        .map(|m| (m.span, m.direction, m.max_mm))
        .collect();
    // The convergence runs and the coupled model's pair side by side (the
    // coupled model is one long integration).
    let coupled = study.vertical.longitudinal_modes > 0 && study.phase_criterion == PhaseCriterion::Worst;
    if coupled {
        progress.note("vertical rope: the coupled model at the study's phases, beside the convergence runs");
    }
    let (convergence, coupling) = rayon::join(
        || {
            convergence::spans(&s, &case, &jobs, &known, progress)
                .map_err(|e| e.to_string())
                .and_then(|c| {
                    c.into_iter()
                        .next()
                        .ok_or_else(|| "no run at the study's modes and tolerance".to_string())
                })
        },
        || {
            coupled.then(|| {
                let run = |st: &Study| {
                    simulate_span(st, &case, SpanKind::Vertical, None, false).map(|r| r.max_abs_midspan * 1e3)
                };
                match rayon::join(|| run(study), || run(&s)) {
                    (Ok(coupled_mm), Ok(transverse_mm)) => Ok(Coupling {
                        longitudinal_modes: study.vertical.longitudinal_modes,
                        coupled_mm,
                        transverse_mm,
                    }),
                    (Err(e), _) | (_, Err(e)) => Err(e.to_string()),
                }
            })
        },
    );
    Ok(VerticalRope {
        loads,
        failed,
        phases: s.phase_criterion,
        governing_load_kg: Some(top),
        convergence,
        coupling,
    })
}

/// The amplitude verdict of the vertical rope over the analysis loads.
pub fn verdict(study: &Study, v: &VerticalRope) -> Verdict {
    let mut out = span_verdict(study, SpanKind::Vertical, &v.loads, &v.failed);
    out.title = format!(
        "vertical rope {} at every analysis load, {} (the catenary's criteria do not cover it)",
        out.title.trim_start_matches("vertical "),
        study.ropes.direction.name()
    );
    if let Some(Err(why)) = &v.coupling {
        out.detail.push_str(&format!(
            "; on the transverse model (vertical.longitudinal_modes = {} is not linear in the wobble); the coupled run could not be made: {why}",
            study.vertical.longitudinal_modes
        ));
    }
    if let (Some(Ok(c)), Some(load)) = (&v.coupling, v.governing_load_kg) {
        out.detail.push_str(&format!(
            "; on the transverse model: vertical.longitudinal_modes = {} couples a longitudinal field that is not linear in the wobble, so the bound for any phases leaves it out; at the study's phases at {} kg the coupled model gives {:.2} mm against {:.2} mm without it",
            c.longitudinal_modes,
            crate::output::num(load),
            c.coupled_mm,
            c.transverse_mm
        ));
    }
    out
}
