//! A drum winder is judged at every analysis load: both ends of the payload
//! range by default, each span and direction at its worst phases, each
//! maximum equal to a direct envelope run at that load; the detailed result
//! sets follow at the governing load.

mod common;

use hoist::progress::Silent;
use hoist::solve::Case;
use hoist::solve::span_cycle::SpanKind;
use hoist::solve::span_envelope::simulate_span_envelope;

/// A small version of the bundled drum winder carrying a 12 t payload on a
/// 38 t conveyance (the same 50 t when full), without its design searches.
fn loaded_winder() -> hoist::study::Study {
    hoist::study::parse(&loaded_winder_text(), "loaded-winder.toml".as_ref()).unwrap()
}

/// The text of [`loaded_winder`].
fn loaded_winder_text() -> String {
    let t = common::small_winder_text(&[
        ("self_mass_kg = 50000", "self_mass_kg = 38000"),
        ("full_payload_kg = 0 ", "full_payload_kg = 12000 "),
    ]);
    // its published values are for the bundled geometry
    t.split("\n[[reference.published]]").next().unwrap().to_string()
}

#[test]
fn every_analysis_load_is_judged() {
    let study = loaded_winder();
    assert_eq!(study.analysis_loads, vec![0.0, 12000.0]);
    let run = hoist::analysis::winder::run(&study, &Silent).unwrap();
    assert_eq!(run.loads.len(), 8, "2 loads × 2 spans × 2 directions");
    let orders = study.active_orders();
    for m in &run.loads {
        let s = study.in_direction(m.direction);
        let case = Case {
            payload: m.load_kg,
            orders: orders.clone(),
        };
        let direct = simulate_span_envelope(&s, &case, m.span, None).unwrap().worst.max * 1e3;
        assert!(
            (m.max_mm - direct).abs() <= 1e-9 * direct,
            "{} kg {:?} {:?}: {} vs {direct}",
            m.load_kg,
            m.span,
            m.direction,
            m.max_mm
        );
    }
    // the payload matters: the full vertical rope differs from the empty one
    let vertical = |load: f64| {
        run.loads
            .iter()
            .filter(|m| m.span == SpanKind::Vertical && m.load_kg == load)
            .map(|m| m.max_mm)
            .fold(0.0, f64::max)
    };
    assert!((vertical(0.0) - vertical(12000.0)).abs() > 1e-3 * vertical(0.0));
    // the governing load is the largest maximum; each span's verdict judges
    // the largest over both loads and names its load
    let top = run.loads.iter().max_by(|a, b| a.max_mm.total_cmp(&b.max_mm)).unwrap();
    assert_eq!(run.payload_kg, top.load_kg);
    for span in SpanKind::ALL {
        let v = run
            .verdicts
            .iter()
            .find(|v| v.criterion == format!("{}_amplitude", span.name()))
            .unwrap();
        let worst = run
            .loads
            .iter()
            .filter(|m| m.span == span)
            .max_by(|a, b| a.max_mm.total_cmp(&b.max_mm))
            .unwrap();
        assert!((v.value.unwrap() - worst.max_mm).abs() < 1e-9 * worst.max_mm);
        assert!(
            v.detail.contains(&format!(
                "load {} kg, {}",
                hoist::output::num(worst.load_kg),
                worst.direction.name()
            )),
            "{}",
            v.detail
        );
        assert!(v.detail.contains("of 4 cases"), "{}", v.detail);
    }
    // the worst-phase table is the governing load's: each row equals that
    // load's maximum, and differs from the other load's
    assert_eq!(run.worst_phase.len(), 4);
    let other = if run.payload_kg == 0.0 { 12000.0 } else { 0.0 };
    for w in &run.worst_phase {
        let at = |load: f64| {
            run.loads
                .iter()
                .find(|m| m.load_kg == load && m.span == w.span && m.direction == w.direction)
                .unwrap()
                .max_mm
        };
        assert_eq!(w.worst_mm, at(run.payload_kg));
        assert_ne!(w.worst_mm, at(other));
    }
    // and so are the study-phase sets: their combined run equals the
    // envelope's own study-phase value at the same load
    for set in &run.sets {
        let w = run
            .worst_phase
            .iter()
            .find(|w| w.span == set.span && w.direction == set.direction)
            .unwrap();
        let combined = set.combined.max_abs_midspan * 1e3;
        assert!(
            (combined - w.study_mm).abs() < 1e-3 * w.study_mm,
            "{:?} {:?}: {combined} vs {}",
            set.span,
            set.direction,
            w.study_mm
        );
    }
    // the design search judges the same loads: the current design's worst
    // case is the largest over every analysis load, span and direction; with
    // the full payload as the only analysis load, the full payload's
    // (the lower end of the payload range, 0 kg, is no longer judged)
    let design_worst = |s: &hoist::study::Study| {
        let base = hoist::optimize::design::Space::from_study(s).baseline;
        let thr = s.amplitude_threshold * 1e3;
        hoist::analysis::winder_design::evaluate_design(s, thr, base)
            .worst_mm
            .expect("the current design is evaluated")
    };
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b;
    assert!(
        close(design_worst(&study), top.max_mm),
        "{} vs {}",
        design_worst(&study),
        top.max_mm
    );
    let full_only = loaded_winder_text().replace("[criteria]", "[analysis]\nloads_kg = [12000]\n\n[criteria]");
    let full_only = hoist::study::parse(&full_only, "full-only.toml".as_ref()).unwrap();
    assert_eq!(full_only.analysis_loads, vec![12000.0]);
    let at_full = run
        .loads
        .iter()
        .filter(|m| m.load_kg == 12000.0)
        .map(|m| m.max_mm)
        .fold(0.0, f64::max);
    assert!(
        !close(at_full, top.max_mm),
        "the loads must differ for this to test anything"
    );
    assert!(
        close(design_worst(&full_only), at_full),
        "{} vs {at_full}",
        design_worst(&full_only)
    );
}

/// With a `[sweep]` the load sweep is the governing criterion: its worst
/// load inside the operating range governs even when it is not an analysis
/// load, and the detailed worst-phase table and plans are made there.
#[test]
fn the_load_sweep_governs_a_drum_winder() {
    let text = loaded_winder_text().replace("[criteria]", "[analysis]\nloads_kg = [0]\n\n[criteria]")
        + "\n[sweep]\nload_step_kg = 6000\n";
    let study = hoist::study::parse(&text, "swept-winder.toml".as_ref()).unwrap();
    assert_eq!(study.analysis_loads, vec![0.0]);
    assert_eq!(study.sweep.loads, vec![0.0, 6000.0, 12000.0]);
    let run = hoist::analysis::winder::run(&study, &Silent).unwrap();
    let sweep = run.sweep.as_ref().expect("the study asks for the sweep");
    assert_eq!(sweep.maxima.len(), 3 * 4);
    assert!(sweep.failed.is_empty());
    // each sweep maximum is a direct envelope run at its load
    let orders = study.active_orders();
    for m in &sweep.maxima {
        let case = Case {
            payload: m.load_kg,
            orders: orders.clone(),
        };
        let direct = simulate_span_envelope(&study.in_direction(m.direction), &case, m.span, None)
            .unwrap()
            .worst
            .max
            * 1e3;
        assert!((m.max_mm - direct).abs() <= 1e-9 * direct, "{} kg", m.load_kg);
    }
    let top = sweep.governing(&study).unwrap();
    assert_ne!(top.load_kg, 0.0, "the test needs a sweep peak off the analysis load");
    assert_eq!(run.payload_kg, top.load_kg);
    // the worst-phase table is at that load: its largest row is the sweep's worst
    assert_eq!(run.worst_phase.len(), 4);
    let table_top = run.worst_phase.iter().map(|w| w.worst_mm).fold(0.0, f64::max);
    assert!((table_top - top.max_mm).abs() <= 1e-9 * top.max_mm);
    assert_eq!(run.exact_plans.len(), 2, "one exact plan per span");
    // the verdicts: the sweep is the governing row, the analysis load a sample
    let v = run.verdicts.iter().find(|v| v.criterion == "sweep_amplitude").unwrap();
    assert!(v.title.starts_with("governing criterion: both spans'"), "{}", v.title);
    assert!((v.value.unwrap() - top.max_mm).abs() <= 1e-9 * top.max_mm);
    let c = run
        .verdicts
        .iter()
        .find(|v| v.criterion == "catenary_amplitude")
        .unwrap();
    assert!(c.title.starts_with("analysis loads only"), "{}", c.title);
    // and the design criterion judges the sweep's loads
    let base = hoist::optimize::design::Space::from_study(&study).baseline;
    let e = hoist::analysis::winder_design::evaluate_design(&study, study.amplitude_threshold * 1e3, base);
    assert!((e.worst_mm.unwrap() - top.max_mm).abs() <= 1e-6 * top.max_mm);
}
