//! Emergency stops of a drum winder (`[stops]`, docs/model.md eq. (3c)):
//! at each judged load the direction whose spans reach the larger maximum
//! on the amplitude criterion is stopped anywhere in the shaft
//! ([`super::stops::scan`]); the stopped cycle is judged on both spans —
//! the catenary at l_c/2 and the vertical rope at l_v(t)/2 — all orders
//! together on the criterion's phases (the span envelope of eqs.
//! (51)–(52), or the study's phases).

use super::span_loads::LoadMaximum;
use super::stops::{StopScan, scan};
use crate::error::Result;
use crate::model::tension::Direction;
use crate::progress::Silent;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, simulate_span};
use crate::solve::span_envelope::simulate_span_envelope;
use crate::study::{PhaseCriterion, StopsSpec, Study};

/// One span of `study` (already in its direction) at `load` [kg] on the
/// amplitude criterion: its maximum [m], when [s], and the case that
/// reaches it (all orders at the worst phases of the span envelope, eqs.
/// (51)–(52), or at the study's).
fn span_peak(study: &Study, load: f64, span: SpanKind) -> Result<(f64, f64, Case)> {
    let mut case = Case {
        payload: load,
        orders: study.active_orders(),
    };
    if study.phase_criterion == PhaseCriterion::Worst {
        let env = simulate_span_envelope(study, &case, span, None)?;
        for (o, &p) in case.orders.iter_mut().zip(&env.worst.phases) {
            o.phase = p;
        }
        Ok((env.worst.max, env.worst.time, case))
    } else {
        let r = simulate_span(study, &case, span, None, false)?;
        Ok((r.max_abs_midspan, r.time_of_max, case))
    }
}

/// The larger maximum of both spans of `study` (already in its direction)
/// at `load` [kg]: its value [m], time [s], span and case.
fn peak(study: &Study, load: f64) -> Result<(f64, f64, SpanKind, Case)> {
    let (a, b) = rayon::join(
        || span_peak(study, load, SpanKind::Catenary),
        || span_peak(study, load, SpanKind::Vertical),
    );
    let ((ma, ta, ca), (mb, tb, cb)) = (a?, b?);
    Ok(if mb > ma {
        (mb, tb, SpanKind::Vertical, cb)
    } else {
        (ma, ta, SpanKind::Catenary, ca)
    })
}

/// The history of the span of the larger maximum of `study` at `load` [kg]
/// at the phases that reach it: the span's name and (t [s], y [mm]).
fn history(study: &Study, load: f64) -> Result<(String, Vec<(f64, f64)>)> {
    let (_, _, span, case) = peak(study, load)?;
    let r = simulate_span(study, &case, span, None, true)?;
    let name = match span {
        SpanKind::Catenary => "catenary midpoint",
        SpanKind::Vertical => "vertical-rope midpoint",
    };
    Ok((name.into(), r.history.iter().map(|s| (s.t, s.midspan * 1e3)).collect()))
}

/// The direction of the larger maximum among `maxima` (one load), with it [m].
fn worst_direction(maxima: &[&LoadMaximum]) -> Option<(Direction, f64)> {
    maxima
        .iter()
        .max_by(|a, b| a.max_mm.total_cmp(&b.max_mm))
        .map(|m| (m.direction, m.max_mm * 1e-3))
}

/// The scan of the stops at `load` [kg] in `direction`, whose normal cycle
/// reaches `normal` [m]; `case` names it.
fn scan_at(study: &Study, spec: &StopsSpec, case: &str, load: f64, direction: Direction, normal: f64) -> StopScan {
    let own = study.in_direction(direction);
    let judge = |s: &Study| peak(s, load).map(|(m, t, ..)| (m, t));
    scan(&own, spec, case, load, normal, &judge)
}

/// The case of one load and direction in words.
fn case_text(prefix: &str, load: f64, direction: Direction) -> String {
    format!(
        "{prefix}{} kg, {}, catenary and vertical rope",
        crate::output::num(load),
        direction.name()
    )
}

/// The stops of a drum winder: the governing load `payload` [kg] in the
/// direction of the larger of `known` (span, direction, max [mm] at it),
/// and every other analysis load of `maxima` in its own worst direction;
/// the worst stop of all gets its convergence check (N against 2N, rtol
/// against rtol/10, eq. (47)) on the span that reaches it.
pub fn scans(
    study: &Study,
    spec: &StopsSpec,
    payload: f64,
    known: &[(SpanKind, Direction, f64)],
    maxima: &[LoadMaximum],
) -> (Option<StopScan>, Vec<StopScan>) {
    let Some(&(_, direction, max_mm)) = known.iter().max_by(|a, b| a.2.total_cmp(&b.2)) else {
        return (None, Vec::new());
    };
    let mut first = scan_at(
        study,
        spec,
        &case_text("the governing load, ", payload, direction),
        payload,
        direction,
        max_mm * 1e-3,
    );
    let mut loads: Vec<f64> = maxima.iter().map(|m| m.load_kg).filter(|&l| l != payload).collect();
    loads.sort_by(f64::total_cmp);
    loads.dedup();
    let mut by_load: Vec<(StopScan, Direction)> = loads
        .into_iter()
        .filter_map(|load| {
            let at: Vec<&LoadMaximum> = maxima.iter().filter(|m| m.load_kg == load).collect();
            let (d, normal) = worst_direction(&at)?;
            Some((scan_at(study, spec, &case_text("load ", load, d), load, d, normal), d))
        })
        .collect();
    // The worst stop's own convergence check (the brake is a step in the
    // acceleration, which the normal cycle's check does not see), in the
    // scan that holds the worst of all.
    let top = |s: &StopScan| s.worst().and_then(|r| r.max_mm).unwrap_or(f64::NEG_INFINITY);
    let worst = (0..by_load.len())
        .max_by(|&a, &b| top(&by_load[a].0).total_cmp(&top(&by_load[b].0)))
        .filter(|&k| top(&by_load[k].0) > top(&first));
    let judge = |sc: &mut StopScan, d: Direction| {
        let load = sc.load_kg;
        let check = |s: &Study| {
            let (max, _, span, _) = peak(s, load)?;
            let case = Case {
                payload: load,
                orders: s.active_orders(),
            };
            super::convergence::spans(s, &case, &[(span, d)], &[(span, d, max * 1e3)], &Silent)?
                .into_iter()
                .next()
                .ok_or_else(|| crate::error::Error::Simulation {
                    time_s: None,
                    reason: "no convergence check was made".into(),
                })
        };
        sc.judge_worst(&study.in_direction(d), &check, &|s: &Study| history(s, load));
    };
    match worst {
        Some(k) => {
            let d = by_load[k].1;
            judge(&mut by_load[k].0, d);
        }
        None => judge(&mut first, direction),
    }
    (Some(first), by_load.into_iter().map(|(s, _)| s).collect())
}
