//! Warnings about a valid study: choices the engine accepts but an
//! engineer should know about before signing its answer, and notes on what
//! the engine cannot judge for it. `hoist check` prints both (`--strict`
//! makes a warning an error) and every report lists them under its inputs.

use super::limits::SafetySource;
use super::{HoistKind, PhaseCriterion, Study};
use crate::output::num;

/// The warnings of `study`, each one sentence with the fix.
pub fn warnings(study: &Study) -> Vec<String> {
    let mut w = study.inert_keys.clone();
    let recommended = super::recommended_vertical_modes(study);
    if study.vertical.modes < recommended {
        w.push(format!(
            "vertical.modes = {} is below the {} the mode-count rule of docs/model.md §7 recommends for the vertical rope this study judges: raise it, or check convergence",
            study.vertical.modes, recommended,
        ));
    }
    if let crate::model::motion::Shape::Trace { trace, .. } = study.profile.shape() {
        let over: Vec<&str> = [
            ("position", &trace.position, "cycle.trace_position_tolerance_mm"),
            ("speed", &trace.speed, "cycle.trace_speed_tolerance_m_per_s"),
            (
                "acceleration",
                &trace.acceleration,
                "cycle.trace_acceleration_tolerance_m_per_s2",
            ),
        ]
        .iter()
        .filter(|(_, m, _)| !m.within())
        .map(|(_, _, key)| *key)
        .collect();
        if !over.is_empty() {
            w.push(format!(
                "the smoothing of cycle.motion_trace misses {}: {} — the cycle follows the fit, not the trace; check the trace's chart, and raise the tolerance only where the trace's noise (not the fit) explains the difference",
                over.join(" and "),
                trace.misfits()
            ));
        }
    }
    let half = 0.5 * study.rope_spacing;
    if study.amplitude_threshold > half * (1.0 + 1e-12) {
        let key = match study.distance_proportion {
            Some(_) => "the threshold set by criteria.distance_proportion_percent",
            None => "criteria.amplitude_threshold_mm",
        };
        w.push(format!(
            "{key} = {} mm is above half the rope spacing ({} mm): adjacent catenaries swinging towards each other can touch before either reaches it",
            num(study.amplitude_threshold * 1e3),
            num(half * 1e3)
        ));
    }
    if let Some(SafetySource::Rule(r)) = &study.limits.safety
        && !r.verified
    {
        w.push(format!(
            "criteria.safety_factor_rule = \"{}\" is marked UNVERIFIED (not checked against the regulation text: {}): confirm the required factor before relying on its verdict; to pass `--strict`, give the factor you have confirmed as criteria.required_safety_factor instead of the rule",
            r.id, r.source
        ));
    }
    let active: Vec<u32> = study.active_orders().iter().map(|o| o.m).collect();
    let unexcited: Vec<String> = study
        .sweep
        .orders
        .iter()
        .filter(|m| !active.contains(m))
        .map(|m| m.to_string())
        .collect();
    if study.sweep_requested && study.kind == HoistKind::Friction && !unexcited.is_empty() {
        w.push(format!(
            "sweep.orders lists {} without an amplitude in {}: the sweep runs {} at sweep.amplitudes_mm (alone and, combined, with the others) although the study's wobble has none: give {} an amplitude, or leave {} out of sweep.orders",
            unexcited.join(", "),
            if study.runout.is_some() { "the fit of excitation.runout_trace (excitation.runout_orders)" } else { "excitation.amplitudes_mm" },
            if unexcited.len() == 1 { "it" } else { "them" },
            if unexcited.len() == 1 { "it" } else { "them" },
            if unexcited.len() == 1 { "it" } else { "them" }
        ));
    }
    let missing: Vec<String> = active
        .iter()
        .filter(|m| !study.sweep.orders.contains(m))
        .map(|m| m.to_string())
        .collect();
    if study.sweep_requested && study.kind == HoistKind::Friction && !missing.is_empty() {
        w.push(format!(
            "sweep.orders leaves out the excited order{} {}: the load sweep, which is the governing criterion, does not judge {}: add {} to sweep.orders (or leave the key out for every excited order)",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            if missing.len() == 1 { "it" } else { "them" },
            if missing.len() == 1 { "it" } else { "them" }
        ));
    }
    if study.design_requested && study.kind == HoistKind::Friction && study.narrows_to(&study.design.orders) {
        use crate::model::excitation::orders_text;
        w.push(format!(
            "design.orders narrows the design searches to {}: the governing criterion judges {}, so the recommended change does not address it (the report says so): leave design.orders out to search on the governing criterion",
            orders_text(&study.design.orders, false),
            orders_text(&active, active.len() > 1)
        ));
    }
    if study.design_requested && !study.sweep_requested && study.kind == HoistKind::Friction {
        w.push(
            "[design] without [sweep]: the design searches judge the whole operating range, the amplitude verdict only analysis.loads_kg: add a [sweep] section so that the verdict judges what the searches do".to_string(),
        );
    }
    if study.sweep_requested && study.kind == HoistKind::Friction && !study.sweep.combined && active.len() > 1 {
        w.push(
            "sweep.combined = false: the load sweep, which is the governing criterion, judges each order alone but never all orders together: leave the key out (default true)".to_string(),
        );
    }
    // A coupled drum winder can only be judged at the study's phases (a note, below).
    let could_be_worst = study.kind == HoistKind::Friction || study.vertical.longitudinal_modes == 0;
    if study.phase_criterion == PhaseCriterion::Study && could_be_worst {
        w.push(
            "criteria.phases = \"study\": the amplitudes hold for the study's wobble phases only, not for every phase (leave the key out for the worst phase)".to_string(),
        );
    }
    w
}

/// A payload [kg] asked for outside the study's operating range: the
/// warning to show beside its result (None inside the range).
pub fn payload_outside_range(study: &Study, payload: f64) -> Option<String> {
    let (lo, hi) = study.payload_range;
    let tiny = 1e-9 * hi.abs().max(1.0);
    if (lo - tiny..=hi + tiny).contains(&payload) {
        return None;
    }
    Some(format!(
        "the payload {} kg is outside the study's payload range {}–{} kg (conveyance.payload_range_kg; full payload {} kg): the case runs, but the hoist is not operated there",
        num(payload),
        num(lo),
        num(hi),
        num(study.full_payload)
    ))
}

/// Notes about a study: limits of what the engine can judge for it that
/// no key of the study can change (not errors under `hoist check --strict`).
pub fn notes(study: &Study) -> Vec<String> {
    let mut n = Vec::new();
    if study.kind == HoistKind::DrumWinder && study.vertical.longitudinal_modes > 0 {
        n.push(format!(
            "vertical.longitudinal_modes = {} couples the longitudinal chain, which is not linear in the wobble: the spans are judged at the study's wobble phases, and the amplitudes are not a bound for every phase",
            study.vertical.longitudinal_modes
        ));
    }
    n
}
