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
use super::verdict::Verdict;
use super::winder::{LoadMaximum, admissible_amplitude, span_verdict};
use super::winder_worst::worst_spans;
use crate::error::Result;
use crate::progress::Progress;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, simulate_span};
use crate::study::{PhaseCriterion, Study};
use crate::sweep::orders::run_order_sets;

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
    /// Every analysis load in the study's direction.
    pub loads: Vec<LoadMaximum>,
    /// The phases judged (the study's criterion).
    pub phases: PhaseCriterion,
    /// The load with the largest maximum [kg]: the convergence check's.
    pub governing_load_kg: f64,
    /// The convergence check at the governing load (docs/model.md eq. (47)).
    pub convergence: Check,
    /// With `vertical.longitudinal_modes` > 0 under the worst-phase criterion:
    /// what the bound leaves out.
    pub coupling: Option<Coupling>,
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

/// Judge the vertical rope of the friction hoist `study` at every analysis load.
pub fn judge(study: &Study, progress: &dyn Progress) -> Result<VerticalRope> {
    let s = judged_study(study)?;
    let thr = s.amplitude_threshold;
    let direction = s.ropes.direction;
    let jobs = [(SpanKind::Vertical, direction)];
    let orders = s.active_orders();
    let mut loads = Vec::new();
    for &load in &s.analysis_loads {
        if s.phase_criterion == PhaseCriterion::Worst {
            let w = worst_spans(&s, load, &jobs, progress)?;
            loads.extend(w.iter().map(|w| LoadMaximum {
                load_kg: load,
                span: w.span,
                direction: w.direction,
                max_mm: w.worst_mm,
                time_s: w.time_s,
                admissible_equal_mm: w.admissible_equal_mm(thr * 1e3),
            }));
        } else {
            progress.start(orders.len() as u64 + 1, "vertical rope, per-order runs");
            let sets = run_order_sets(&[(&s, SpanKind::Vertical, direction)], load, &orders, None, progress);
            progress.finish();
            loads.extend(sets?.iter().map(|set| LoadMaximum {
                load_kg: load,
                span: set.span,
                direction: set.direction,
                max_mm: set.combined.max_abs_midspan * 1e3,
                time_s: set.combined.time_of_max,
                admissible_equal_mm: admissible_amplitude(set, thr) * 1e3,
            }));
        }
    }
    let top = loads
        .iter()
        .max_by(|a, b| a.max_mm.total_cmp(&b.max_mm))
        .map_or(s.payload_range.0, |m| m.load_kg);
    let case = Case {
        payload: top,
        orders: orders.clone(),
    };
    let known: Vec<_> = loads
        .iter()
        .filter(|m| m.load_kg == top)
        .map(|m| (m.span, m.direction, m.max_mm))
        .collect();
    let checks = convergence::spans(&s, &case, &jobs, &known, progress)?;
    let convergence = checks
        .into_iter()
        .next()
        .ok_or_else(|| crate::error::Error::Simulation {
            time_s: None,
            reason: "the vertical rope's convergence check has no run at the study's modes and tolerance".into(),
        })?;
    let coupling = if study.vertical.longitudinal_modes > 0 && study.phase_criterion == PhaseCriterion::Worst {
        progress.note("vertical rope: the coupled model at the study's phases");
        let coupled = simulate_span(study, &case, SpanKind::Vertical, None, false)?;
        let transverse = simulate_span(&s, &case, SpanKind::Vertical, None, false)?;
        Some(Coupling {
            longitudinal_modes: study.vertical.longitudinal_modes,
            coupled_mm: coupled.max_abs_midspan * 1e3,
            transverse_mm: transverse.max_abs_midspan * 1e3,
        })
    } else {
        None
    };
    Ok(VerticalRope {
        loads,
        phases: s.phase_criterion,
        governing_load_kg: top,
        convergence,
        coupling,
    })
}

/// The amplitude verdict of the vertical rope over the analysis loads.
pub fn verdict(study: &Study, v: &VerticalRope) -> Verdict {
    let mut out = span_verdict(study, SpanKind::Vertical, &v.loads);
    out.title = format!(
        "vertical rope {} at every analysis load, {} (the catenary's criteria do not cover it)",
        out.title.trim_start_matches("vertical "),
        study.ropes.direction.name()
    );
    if let Some(c) = &v.coupling {
        out.detail.push_str(&format!(
            "; on the transverse model: vertical.longitudinal_modes = {} couples a longitudinal field that is not linear in the wobble, so the bound for any phases leaves it out; at the study's phases at {} kg the coupled model gives {:.2} mm against {:.2} mm without it",
            c.longitudinal_modes,
            crate::output::num(v.governing_load_kg),
            c.coupled_mm,
            c.transverse_mm
        ));
    }
    out
}
