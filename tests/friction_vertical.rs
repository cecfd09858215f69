//! A friction hoist's vertical rope is judged as a criterion of its own
//! (docs/model.md eq. (41b)): every analysis load in the study's direction,
//! each maximum equal to a direct run of the span envelope (the model
//! `hoist simulate --span vertical --order worst` runs); its row fails when
//! the threshold is below it and names the load; a rope coupled to its
//! longitudinal field is bounded on the transverse model and the coupling
//! stated.

mod common;

use hoist::analysis::verdict::Status;
use hoist::analysis::vertical;
use hoist::progress::Silent;
use hoist::solve::Case;
use hoist::solve::span_cycle::SpanKind;
use hoist::solve::span_envelope::simulate_span_envelope;
use hoist::study::{Revision, Study};

/// `name` without its sweep, design searches and uncertainty bands.
fn bare(name: &str) -> Study {
    hoist::study::load(&common::study_path(name))
        .unwrap()
        .revised([
            Revision::RunSweep(false),
            Revision::RunDesignSearches(false),
            Revision::WithoutUncertainty,
        ])
        .unwrap()
}

/// The span envelope's maximum of all orders at `load` [mm].
fn envelope_mm(study: &Study, load: f64) -> f64 {
    let case = Case {
        payload: load,
        orders: study.active_orders(),
    };
    simulate_span_envelope(study, &case, SpanKind::Vertical, None)
        .unwrap()
        .worst
        .max
        * 1e3
}

#[test]
fn every_analysis_load_of_the_vertical_rope_is_judged() {
    let study = bare("p16-reproduction.toml");
    let run = hoist::analysis::friction::run(&study, Default::default(), &Silent).unwrap();
    let v = &run.vertical;
    assert_eq!(v.loads.len(), study.analysis_loads.len());
    for m in &v.loads {
        assert_eq!(m.span, SpanKind::Vertical);
        assert_eq!(m.direction, study.ropes.direction);
        let direct = envelope_mm(&study, m.load_kg);
        assert!(
            (m.max_mm - direct).abs() <= 1e-9 * direct,
            "{} kg: {} vs {direct}",
            m.load_kg,
            m.max_mm
        );
    }
    let worst = v.loads.iter().max_by(|a, b| a.max_mm.total_cmp(&b.max_mm)).unwrap();
    assert_eq!(v.governing_load_kg, Some(worst.load_kg));
    assert!(v.failed.is_empty());
    let row = run
        .verdicts
        .iter()
        .find(|r| r.criterion == "vertical_amplitude")
        .expect("the vertical rope has a verdict row");
    assert_eq!(row.status, Status::Pass, "{row:?}");
    assert!((row.value.unwrap() - worst.max_mm).abs() <= 1e-9 * worst.max_mm);
    // its convergence is part of the convergence verdict
    let check = v.convergence.as_ref().expect("the vertical rope's convergence ran");
    assert_eq!(check.base.modes, study.vertical.modes);
    assert_eq!(check.double_modes.modes, 2 * study.vertical.modes);
    let conv = run.verdicts.iter().find(|r| r.criterion == "convergence").unwrap();
    assert!(conv.detail.contains("vertical lifting: N = "), "{}", conv.detail);

    // a threshold below the vertical rope's worst case fails its row, and
    // the row names the load
    let low = study
        .revised([Revision::AmplitudeThresholdM(0.9 * worst.max_mm * 1e-3)])
        .unwrap();
    let judged = vertical::judge(&low, &Silent).unwrap();
    let row = vertical::verdict(&low, &judged);
    assert_eq!(row.status, Status::Fail, "{row:?}");
    assert!(
        row.detail
            .contains(&format!("load {} kg", hoist::output::num(worst.load_kg))),
        "{}",
        row.detail
    );
}

#[test]
fn a_coupled_vertical_rope_is_bounded_on_its_transverse_model() {
    let study = bare("p16-friction-hoist.toml");
    assert!(study.vertical.longitudinal_modes > 0);
    let transverse = hoist::study::parse(
        &common::study_text("p16-friction-hoist.toml").replace("longitudinal_modes = 4 ", "longitudinal_modes = 0 "),
        "transverse.toml".as_ref(),
    )
    .unwrap();
    assert_eq!(transverse.vertical.longitudinal_modes, 0);
    let v = vertical::judge(&study, &Silent).unwrap();
    for m in &v.loads {
        let direct = envelope_mm(&transverse, m.load_kg);
        assert!((m.max_mm - direct).abs() <= 1e-9 * direct, "{} kg", m.load_kg);
    }
    let c = v
        .coupling
        .as_ref()
        .expect("the coupling is stated")
        .as_ref()
        .expect("the coupled run is made");
    assert_eq!(c.longitudinal_modes, study.vertical.longitudinal_modes);
    // the coupled and the transverse rope at the study's phases: close, not equal
    assert!(c.coupled_mm > 0.0 && c.transverse_mm > 0.0);
    assert!((c.coupled_mm - c.transverse_mm).abs() < 0.2 * c.transverse_mm, "{c:?}");
    let row = vertical::verdict(&study, &v);
    assert!(row.detail.contains("vertical.longitudinal_modes = 4"), "{}", row.detail);
}
