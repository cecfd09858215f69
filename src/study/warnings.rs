//! Warnings about a valid study: choices the engine accepts but an
//! engineer should know about before signing its answer, and notes on what
//! the engine cannot judge for it. `hoist check` prints both (`--strict`
//! makes a warning an error) and every report lists them under its inputs.

use super::limits::SafetySource;
use super::{HoistKind, PhaseCriterion, Study};
use crate::output::num;

/// The warnings of `study`, each one sentence with the fix.
pub fn warnings(study: &Study) -> Vec<String> {
    let mut w = Vec::new();
    let recommended = super::recommended_vertical_modes(study);
    let vertical_judged = study.kind == HoistKind::DrumWinder;
    if study.vertical.modes < recommended {
        w.push(format!(
            "vertical.modes = {} is below the {} the mode-count rule of docs/model.md §7 recommends{}: raise it, or check convergence",
            study.vertical.modes,
            recommended,
            if vertical_judged {
                " for the vertical rope this study judges"
            } else {
                " (used by `hoist simulate --span vertical`)"
            }
        ));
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
            "criteria.safety_factor_rule = \"{}\" is marked UNVERIFIED (not checked against the regulation text: {}): confirm the required factor before relying on its verdict",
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
            "sweep.orders lists {} without an amplitude in excitation.amplitudes_mm: the sweep runs {} at sweep.amplitudes_mm (alone and, combined, with the others) although the study's wobble has none: give {} an amplitude, or leave {} out of sweep.orders",
            unexcited.join(", "),
            if unexcited.len() == 1 { "it" } else { "them" },
            if unexcited.len() == 1 { "it" } else { "them" },
            if unexcited.len() == 1 { "it" } else { "them" }
        ));
    }
    if study.phase_criterion == PhaseCriterion::Study && study.kind == HoistKind::Friction {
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
    if study.kind == HoistKind::DrumWinder {
        n.push("a drum winder's spans are judged at the study's wobble phases (the worst-phase envelope covers the friction-hoist catenary only): the amplitudes are not a bound for every phase".to_string());
    }
    n
}
