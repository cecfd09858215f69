//! Emergency stops (`[stops]`, docs/model.md eq. (3c)): the stopped cycle's
//! kinematics, a brake that coincides with the normal deceleration gives
//! the normal cycle, the scan in the report with its verdicts, and bad
//! input.

mod common;

use common::{Keys, edited, study_path, study_text};
use hoist::model::drive::Case;
use hoist::model::excitation::Order;
use hoist::model::motion::{Profile, StageKind};
use hoist::solve::cycle::simulate_cycle;
use hoist::study::{Revision, parse};
use toml::Value;

const REPRO: &str = "p16-reproduction.toml";

/// The brake at s_b in the constant-speed stage: the cycle follows the
/// trapezoid to t_b = t₁ + (s_b − s(t₁))/v, then decelerates at d_b to rest
/// at s_b + v²/(2 d_b), then stands.
#[test]
fn the_stopped_cycle_by_hand() {
    let p = Profile::trapezoid(9.31, [13.3, 59.4, 13.3]);
    let (s_b, d_b) = (300.0, 2.5);
    let q = p.emergency_stop(s_b, d_b, 10.0).unwrap();
    let s1 = 0.5 * 9.31 * 13.3;
    let t_b = 13.3 + (s_b - s1) / 9.31;
    let braking = q.stages().iter().find(|s| s.kind == StageKind::Braking).unwrap();
    assert!((braking.start - t_b).abs() < 1e-9, "{} vs {t_b}", braking.start);
    assert!((braking.s0 - s_b).abs() < 1e-9 && (braking.v0 - 9.31).abs() < 1e-12);
    assert!((braking.end - (t_b + 9.31 / d_b)).abs() < 1e-9);
    let want_travel = s_b + 9.31 * 9.31 / (2.0 * d_b);
    assert!(
        (q.travel() - want_travel).abs() < 1e-9,
        "{} vs {want_travel}",
        q.travel()
    );
    assert!((q.duration() - (t_b + 9.31 / d_b + 10.0)).abs() < 1e-9);
    let last = q.stages().last().unwrap();
    assert_eq!(last.kind, StageKind::Standing);
    assert!((last.s0 - want_travel).abs() < 1e-9);
    // The brake during acceleration: the speed there, no constant-speed stage.
    let early = p.emergency_stop(20.0, d_b, 0.0).unwrap();
    assert!(early.stages().iter().all(|s| s.kind != StageKind::ConstantSpeed));
    let v = (2.0 * 0.7 * 20.0f64).sqrt();
    let b = early.stages().iter().find(|s| s.kind == StageKind::Braking).unwrap();
    assert!((b.v0 - v).abs() < 1e-9 * v, "{} vs {v}", b.v0);
    assert!(p.emergency_stop(0.0, d_b, 0.0).is_none() && p.emergency_stop(700.0, d_b, 0.0).is_none());
}

/// A brake applied where the normal deceleration starts, at the normal
/// deceleration, is the normal cycle: same maximum (bit for bit up to the
/// integrator's step sequence), order 2 at 3000 kg.
#[test]
fn a_brake_that_is_the_normal_deceleration_is_the_normal_cycle() {
    let s = parse(&study_text(REPRO), &study_path(REPRO)).unwrap();
    let t2 = 13.3 + 59.4;
    let s_b = s.profile.at(t2).s;
    let d = 9.31 / 13.3;
    let stopped = s
        .revised([Revision::EmergencyStop {
            at_m: s_b,
            deceleration_m_per_s2: d,
            standing_s: 0.0,
        }])
        .unwrap();
    let case = Case {
        payload: 3000.0,
        orders: vec![Order::new(2, 1e-3)],
    };
    let a = simulate_cycle(&s, &case, false).unwrap().max_abs_midspan;
    let b = simulate_cycle(&stopped, &case, false).unwrap().max_abs_midspan;
    assert!((a - b).abs() < 1e-7 * a, "{a} vs {b}");
}

/// The reproduction study made quick (no sweep, no searches, one load, no
/// order table) with `[stops]`.
fn quick_with_stops(stops: &[(&str, Option<Value>)]) -> String {
    let mut keys: Vec<(&str, Option<Value>)> = vec![
        ("sweep", None),
        ("design", None),
        ("uncertainty", None),
        ("reference", None),
        (
            "analysis.loads_kg",
            Some(Value::Array(vec![1000.0.into(), 3000.0.into()])),
        ),
        ("excitation.sensitivity_orders", Some(0.into())),
        ("stops.deceleration_m_per_s2", Some(2.5.into())),
        ("stops.positions", Some(40.into())),
    ];
    keys.extend(stops.iter().cloned());
    edited(&study_text(REPRO), &keys)
}

/// `hoist run` with `[stops]`: the report's section, its chart and CSV, the
/// scan of the other analysis load (1000 kg; 3000 kg is the governing
/// case), and the two verdicts (the amplitude over every brake position of
/// both, the slip factor while braking) in the summary; the worst row of
/// the two CSVs is the verdict's value.
#[test]
fn a_run_scans_the_brake_position_and_judges_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("stops.toml");
    std::fs::write(&path, quick_with_stops(&[])).unwrap();
    let out = dir.path().join("out");
    let run = common::hoist_run(&path, &out);
    common::assert_run_exit(&run, &out);
    let md = assert_section(&out);
    let csv = std::fs::read_to_string(out.join("emergency_stops.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 40, "grid and refined rows: {}", rows.len());
    let by_load = std::fs::read_to_string(out.join("emergency_stops_by_load.csv")).unwrap();
    let loads: Vec<Vec<&str>> = by_load.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(loads.len(), 1, "{by_load}");
    assert_eq!(loads[0][0], "1000");
    assert!(md.contains("At each analysis load its largest case is scanned"));
    let (worst, verdicts) = judged_worst(&out, &rows, &loads);
    let stop = verdicts.iter().find(|v| v["criterion"] == "emergency_stop").unwrap();
    assert_eq!(stop["limit"].as_f64().unwrap(), 175.0);
    assert_history(&out, worst);
    // The slip verdict reports the least slip factor of the CSV's rows.
    let least = rows
        .iter()
        .filter_map(|r| r[5].parse::<f64>().ok())
        .chain(loads.iter().filter_map(|r| r[5].parse::<f64>().ok()))
        .fold(f64::INFINITY, f64::min);
    assert!(least.is_finite() && least > 0.0, "slip factors in the CSV");
    let slip = verdicts
        .iter()
        .find(|v| v["criterion"] == "slip_factor_braking")
        .unwrap();
    match slip["value"].as_f64() {
        Some(v) => assert!((v - least).abs() < 1e-9 * least, "{slip} vs {least}"),
        None => assert!(
            slip["reason"]
                .as_str()
                .unwrap()
                .contains(&format!("computed {least:.3}")),
            "{slip} vs {least}"
        ),
    }
}

/// Bad `[stops]` sections are refused naming the key.
#[test]
fn bad_stops_are_named() {
    let cases: Vec<(Keys, &[&str])> = vec![
        (
            vec![("stops.deceleration_m_per_s2", Some(10.0.into()))],
            &["stops.deceleration_m_per_s2", "below g"],
        ),
        (
            vec![("stops.deceleration_m_per_s2", Some((-1.0).into()))],
            &["stops.deceleration_m_per_s2", "> 0"],
        ),
        (vec![("stops.positions", Some(1.into()))], &["stops.positions"]),
        (
            vec![("stops.deceleration_m_per_s2", Some(0.5.into()))],
            &[
                "stops.deceleration_m_per_s2",
                "at least 0.7 m/s², the cycle's own deceleration",
            ],
        ),
        (
            vec![("stops.standing_s", Some(4000.0.into()))],
            &["stops.standing_s", "at most 3600 s"],
        ),
        (
            vec![("stops.standing_s", Some((-1.0).into()))],
            &["stops.standing_s", "≥ 0"],
        ),
        (
            vec![("excitation.phase_law", Some("paper".into()))],
            &["stops", "rope_travel"],
        ),
    ];
    for (keys, want) in cases {
        let err = parse(&quick_with_stops(&keys), &study_path(REPRO))
            .unwrap_err()
            .to_string();
        for w in want {
            assert!(err.contains(w), "{keys:?}: {err:?} lacks {w:?}");
        }
    }
    // A drum winder accelerating at 1.25 m/s² and decelerating at 1 m/s²:
    // a brake of 1.1 m/s² would overrun in the other direction.
    let steep = small_winder(&[
        ("stage_durations_s = [5, 55, 5]", "stage_durations_s = [4, 55, 5]"),
        ("acceleration_m_per_s2 = 1.0 ", "acceleration_m_per_s2 = 1.25 "),
    ]);
    let winder = format!("{steep}\n[stops]\ndeceleration_m_per_s2 = 1.1\n");
    let err = parse(&winder, &study_path(P19)).unwrap_err().to_string();
    assert!(
        err.contains("stops.deceleration_m_per_s2")
            && err.contains("at least 1.25 m/s², the larger of the cycle's own acceleration and deceleration"),
        "{err}"
    );
    // The same brake on a friction hoist that decelerates at 0.7 m/s² is taken.
    parse(
        &quick_with_stops(&[("stops.deceleration_m_per_s2", Some(1.1.into()))]),
        &study_path(REPRO),
    )
    .expect("a brake above the friction hoist's own deceleration");
}

const P19: &str = "p19-winding-hoist.toml";

/// The small drum winder (5 m/s, stages 5–55–5 s) without the comparison
/// with the papers' phase law, edited by `extra`.
fn small_winder(extra: &[(&str, &str)]) -> String {
    let mut edits = vec![("compare_phase_laws = true", "compare_phase_laws = false")];
    edits.extend_from_slice(extra);
    common::small_winder_text(&edits)
}

/// A drum winder braked where its normal deceleration starts, at the
/// normal deceleration (1 m/s²), is its normal cycle: both spans, all
/// orders at their worst phases, in the study's own direction.
#[test]
fn a_winder_brake_that_is_the_normal_deceleration_is_the_normal_cycle() {
    use hoist::analysis::span_loads::maxima_at;
    let s = parse(&small_winder(&[]), &study_path(P19)).unwrap();
    let s_b = s.profile.at(60.0).s;
    let stopped = s
        .revised([Revision::EmergencyStop {
            at_m: s_b,
            deceleration_m_per_s2: 1.0,
            standing_s: 0.0,
        }])
        .unwrap();
    assert_eq!(stopped.profile.duration(), s.profile.duration());
    let d = s.ropes.direction;
    let jobs = [
        (hoist::solve::span_cycle::SpanKind::Catenary, d),
        (hoist::solve::span_cycle::SpanKind::Vertical, d),
    ];
    let silent = hoist::progress::Silent;
    let (a, _) = maxima_at(&s, s.full_payload, &jobs, &silent).unwrap();
    let (b, _) = maxima_at(&stopped, s.full_payload, &jobs, &silent).unwrap();
    assert_eq!((a.len(), b.len()), (2, 2));
    for (a, b) in a.iter().zip(&b) {
        assert!(a.max_mm > 1.0, "{a:?}");
        assert!((a.max_mm - b.max_mm).abs() < 1e-6 * a.max_mm, "{a:?} vs {b:?}");
    }
}

/// `hoist run` on a drum winder with `[stops]`: the section with its chart
/// and CSVs, both spans judged, the scan of the other analysis load, the
/// amplitude verdict equal to the worst row of the two CSVs, no slip
/// verdict (no friction drive).
#[test]
fn a_winder_run_scans_the_stops_on_both_spans() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("winder.toml");
    let text = format!(
        "{}\n[stops]\ndeceleration_m_per_s2 = 2\npositions = 12\nstanding_s = 5\n\n[analysis]\nloads_kg = [0, 3000]\n",
        small_winder(&[])
    );
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("out");
    let run = common::hoist_run(&path, &out);
    common::assert_run_exit(&run, &out);
    let md = assert_section(&out);
    assert!(
        md.contains("catenary and vertical-rope midpoint amplitude"),
        "both spans"
    );
    let csv = std::fs::read_to_string(out.join("emergency_stops.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 12, "grid and refined rows: {}", rows.len());
    assert!(!csv.lines().next().unwrap().contains("slip"), "no slip factor: {csv}");
    assert!(!md.contains("slip factor"), "no slip factor in the report");
    let by_load = std::fs::read_to_string(out.join("emergency_stops_by_load.csv")).unwrap();
    let loads: Vec<Vec<&str>> = by_load.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(loads.len(), 1, "{by_load}");
    let (worst, verdicts) = judged_worst(&out, &rows, &loads);
    assert!(verdicts.iter().all(|v| v["criterion"] != "slip_factor_braking"));
    assert_history(&out, worst);
}

/// The report of a run in `out` with `[stops]`: its section with the chart
/// and the worst stop's convergence line, and the chart's files.
fn assert_section(out: &std::path::Path) -> String {
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("\n## Emergency stops\n"), "section");
    assert!(md.contains("(emergency_stops.svg)"));
    assert!(
        md.contains("Convergence of the worst stop, ") && md.contains("(eq. (47), N against 2N"),
        "the worst stop's check"
    );
    for ext in ["csv", "svg", "png"] {
        assert!(out.join(format!("emergency_stops.{ext}")).is_file(), "{ext}");
    }
    md
}

/// The worst row of a run's stop CSVs (`rows`, and `loads` by load) [mm],
/// which the run's `emergency_stop` verdict must give; and the verdicts.
fn judged_worst(out: &std::path::Path, rows: &[Vec<&str>], loads: &[Vec<&str>]) -> (f64, Vec<serde_json::Value>) {
    let worst = rows
        .iter()
        .filter_map(|r| r[3].parse::<f64>().ok())
        .chain(loads.iter().filter_map(|r| r[2].parse::<f64>().ok()))
        .fold(0.0f64, f64::max);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let verdicts = summary["verdicts"].as_array().unwrap().clone();
    let stop = verdicts.iter().find(|v| v["criterion"] == "emergency_stop").unwrap();
    assert!(
        (stop["value"].as_f64().unwrap() - worst).abs() < 1e-6,
        "{stop} vs {worst}"
    );
    (worst, verdicts)
}

/// The worst stop's history in a run's folder `out`: its chart and CSV,
/// the CSV's largest |y| the worst stop's `worst` [mm] from below, within
/// the sampling of the history (the maximum is exact between samples).
fn assert_history(out: &std::path::Path, worst: f64) {
    for ext in ["csv", "svg", "png"] {
        assert!(out.join(format!("emergency_stop_history.{ext}")).is_file(), "{ext}");
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("(emergency_stop_history.svg)"), "the history in the report");
    let csv = std::fs::read_to_string(out.join("emergency_stop_history.csv")).unwrap();
    let top = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0f64, f64::max);
    assert!(top <= worst * (1.0 + 1e-6) && top >= worst * 0.999, "{top} vs {worst}");
}
