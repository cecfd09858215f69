//! The recommendation closes the loop: for each bundled friction-hoist
//! study, the committed report's recommended change at the study's
//! threshold on its governing criterion, applied (`recommended.toml`), passes
//! the governing criterion when its load sweep is run again; a study whose
//! design already passes has no `recommended.toml` and its report says so.
//! For the drum winder, "no change needed" at the study's wobble holds
//! exactly when its spans pass at the worst phase.

use hoist::analysis::verdict::Status;
use serde_json::Value;
use std::path::Path;

fn check(name: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports").join(name);
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let rec = &summary["recommendation"];
    assert_eq!(
        rec["governing"],
        Value::Bool(true),
        "{name}: no governing recommendation: {rec}"
    );
    let threshold = rec["threshold_mm"].as_f64().unwrap();
    assert_eq!(Some(threshold), summary["criterion"]["threshold_mm"].as_f64());
    let file = dir.join("recommended.toml");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    match rec["outcome"].as_str().unwrap() {
        "change" => {
            let study = hoist::study::load(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            assert_eq!(study.name, format!("{name}-recommended"));
            let rows = hoist::sweep::load::run(&study, true, &hoist::sweep::Silent);
            let v = hoist::analysis::sweep::verdict(&study, &rows);
            assert_eq!(
                v.status,
                Status::Pass,
                "{name}: recommended.toml: {} {}",
                v.title,
                v.detail
            );
            let worst = v.value.unwrap();
            assert!(worst <= threshold, "{name}: {worst} mm > {threshold} mm");
            // The margin the report states is the one the file reaches.
            let stated = rec["worst_mm"].as_f64().unwrap();
            assert!(
                (worst - stated).abs() <= 1e-6 * stated,
                "{name}: {worst} mm vs stated {stated} mm"
            );
            assert!(report.contains("[`recommended.toml`](recommended.toml)"));
        }
        "already_passes" => {
            assert!(!file.exists(), "{name}: a recommended.toml without a change");
            let sweep = summary["verdicts"]
                .as_array()
                .unwrap()
                .iter()
                .find(|v| v["criterion"] == "sweep_amplitude")
                .expect("a sweep verdict");
            assert_eq!(sweep["status"], "pass");
            assert!(report.contains("none: the study's design already passes"));
        }
        other => {
            assert_eq!(other, "none_found");
            assert!(!file.exists());
            assert!(report.contains("none found within the bounds"));
        }
    }
}

#[test]
fn the_reproduction_studys_recommendation_passes_when_applied() {
    check("p16-reproduction");
}

#[test]
fn the_friction_hoist_studys_recommendation_passes_or_none_is_needed() {
    check("p16-friction-hoist");
}

/// The drum winder: the report's recommendation at the study's own wobble
/// (B = 3 mm) is "no change needed" exactly when both spans pass the
/// governing criterion (all orders at their worst phases, both directions);
/// checked against span envelopes run here.
#[test]
fn the_drum_winders_recommendation_matches_its_governing_criterion() {
    use hoist::solve::span_cycle::SpanKind;
    use hoist::solve::span_envelope::simulate_span_envelope;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let study = hoist::study::load(&root.join("studies/p19-winding-hoist.toml")).unwrap();
    assert_eq!(study.phase_criterion, hoist::study::PhaseCriterion::Worst);
    let case = hoist::solve::Case {
        payload: study.payload_range.0,
        orders: study.active_orders(),
    };
    let mut worst: f64 = 0.0;
    for kind in [SpanKind::Catenary, SpanKind::Vertical] {
        for d in hoist::model::tension::Direction::ALL {
            let e = simulate_span_envelope(&study.in_direction(d), &case, kind, None).unwrap();
            worst = worst.max(e.worst.max * 1e3);
        }
    }
    let dir = root.join("reports/p19-winding-hoist");
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let reported = summary["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v["criterion"].as_str().unwrap().ends_with("_amplitude"))
        .map(|v| v["value"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(
        (reported / worst - 1.0).abs() < 1e-9,
        "report {reported} mm vs envelope {worst} mm"
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let row = report
        .lines()
        .find(|l| l.starts_with("| recommended design change"))
        .unwrap();
    let passes = worst <= study.amplitude_threshold * 1e3;
    assert_eq!(row.contains("B = 3 mm: no change needed"), passes, "{row}");
}

/// A recommended study file lives in the run's folder: the measured trace a
/// study names relative to itself is written as an absolute path, so the
/// file loads from anywhere and fits the same runout.
#[test]
fn a_recommended_file_finds_the_studys_traces() {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-site-inputs.toml");
    let study = hoist::study::load(&source).unwrap();
    let text = std::fs::read_to_string(&source).unwrap();
    let change = hoist::study::edit::Change {
        added_preload_kg: 500.0,
        catenary_length_m: study.catenary_length,
        max_speed_m_per_s: study.profile.max_speed(),
    };
    let out = hoist::study::edit::with_design(&text, &study, &change, &[]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("recommended.toml");
    std::fs::write(&path, &out).unwrap();
    let back = hoist::study::load(&path).unwrap();
    let (a, b) = (study.runout.as_ref().unwrap(), back.runout.as_ref().unwrap());
    assert_eq!(a.sha256, b.sha256);
    assert_eq!(a.harmonics, b.harmonics);
    assert!((back.ropes.conveyance_mass - study.ropes.conveyance_mass - 500.0).abs() < 1e-9);
}
