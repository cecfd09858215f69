//! The drum-winder design (docs/model.md §12, eqs. (58)–(60)) on a small
//! synthetic winder (the P19 rope and conveyance on a 300 m shaft): escapes
//! known by construction (the tolerance from the linearity, the sheave
//! distance from the fleet angle), a tension criterion that makes every
//! design infeasible, and `hoist optimize` end to end.

mod common;

use hoist::analysis::winder_design;
use hoist::model::tension::Direction;
use hoist::optimize::design::DesignStatus;
use hoist::solve::span_cycle::SpanKind;
use hoist::study::{Revision, Study};
use hoist::sweep::orders::run_orders;

/// The P19 winder on a 300 m shaft at 5 m/s, few modes, with `design`
/// as its `[design]` section and `extra` replacements.
fn small_winder(design: &str, extra: &[(&str, &str)]) -> String {
    let mut t = common::small_winder_text(extra);
    // The design machinery is checked against order sets at the study's
    // phases; `the_worst_phase_design_judges_the_span_envelopes` checks the
    // default (worst-phase) criterion.
    if !t.contains("\nphases = ") {
        t = t.replacen("[criteria]\n", "[criteria]\nphases = \"study\"\n", 1);
    }
    format!("{t}\n[design]\n{design}\n")
}

/// Under the default worst-phase criterion the design judges the span
/// envelopes: each per-span maximum of the current design equals a span
/// envelope run at the study's amplitudes (all orders at their worst
/// phases), independently of the design's memo at 1 mm.
#[test]
fn the_worst_phase_design_judges_the_span_envelopes() {
    let text = small_winder("sheave_distance_m = [40, 80]", &[]).replacen("phases = \"study\"\n", "", 1);
    let (_dir, s) = load(&text);
    assert_eq!(s.phase_criterion, hoist::study::PhaseCriterion::Worst);
    let base = hoist::optimize::design::Space::from_study(&s).baseline;
    let e = winder_design::evaluate_design(&s, 125.0, base);
    let case = hoist::solve::Case {
        payload: s.payload_range.0,
        orders: s.active_orders(),
    };
    assert_eq!(e.spans.len(), 4);
    for m in &e.spans {
        let env =
            hoist::solve::span_envelope::simulate_span_envelope(&s.in_direction(m.direction), &case, m.span, None)
                .unwrap();
        let want = env.worst.max * 1e3;
        assert!((m.max_mm / want - 1.0).abs() < 1e-6, "{m:?} vs {want}");
    }
}

fn load(text: &str) -> (tempfile::TempDir, Study) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("winder.toml");
    std::fs::write(&path, text).unwrap();
    let s = hoist::study::load(&path).unwrap();
    (dir, s)
}

/// The worst combined maximum over both spans and directions [mm] from the
/// order sets of `hoist run` (an independent path: `run_orders`, one
/// combined run per span and direction at the study amplitudes).
fn worst_from_order_sets(s: &Study) -> f64 {
    let mut worst: f64 = 0.0;
    for span in [SpanKind::Catenary, SpanKind::Vertical] {
        for d in [Direction::Lifting, Direction::Lowering] {
            let set = run_orders(s, span, d, 0.0, &s.active_orders(), None, &hoist::progress::Silent).unwrap();
            worst = worst.max(set.combined.max_abs_midspan * 1e3);
        }
    }
    worst
}

/// With only the tolerance free, the cheapest escape is known from the
/// linearity: B* = Y_thr × B₀ / Y(B₀), at cost w_B (B₀ − B*).
#[test]
fn the_tolerance_escape_follows_from_the_linearity() {
    let (_dir, s) = load(&small_winder(
        "tolerance_mm = [0.1, 10]\ncost_per_mm_tolerance = 2",
        &[],
    ));
    let y0 = worst_from_order_sets(&s);
    // A threshold at 70 % of the study's worst case: B* = 0.7 × 3 mm.
    let thr = 0.7 * y0;
    let st = s.revised([Revision::AmplitudeThresholdM(thr * 1e-3)]).unwrap();
    let w = winder_design::searches(&st, &hoist::progress::Silent).unwrap();
    assert_eq!(w.searches.len(), 1);
    let r = &w.searches[0].result;
    assert_eq!(r.status, DesignStatus::Resolved, "{:?}", r.binding_constraint);
    let best = r.best.as_ref().unwrap();
    // To the integrator's tolerance (the memo runs at 1 mm and scales).
    let b = best.design.tolerance_mm.unwrap();
    assert!((b / 2.1 - 1.0).abs() < 1e-4, "B = {b} mm, expected 2.1 mm");
    assert!((best.cost - 2.0 * (3.0 - b)).abs() < 1e-9, "cost {}", best.cost);
    assert!(best.worst_mm.unwrap() <= thr && best.worst_mm.unwrap() > thr * (1.0 - 1e-9));
    // The admissible tolerance at the current design is the same B*.
    assert!((w.admissible_tolerance_mm.unwrap() / 2.1 - 1.0).abs() < 1e-4);
}

/// With the tolerance and the sheave distance free, the baseline passes
/// with a tighter tolerance; the search still runs (a sheave move may cost
/// less) and ends no dearer than the tolerance alone.
#[test]
fn a_tolerance_that_passes_does_not_end_the_search() {
    let (_dir, s) = load(&small_winder(
        "tolerance_mm = [0.1, 10]\nsheave_distance_m = [40, 80]\ncost_per_mm_tolerance = 50\nmax_evaluations = 12",
        &[],
    ));
    let y0 = worst_from_order_sets(&s);
    let st = s.revised([Revision::AmplitudeThresholdM(0.7 * y0 * 1e-3)]).unwrap();
    let w = winder_design::searches(&st, &hoist::progress::Silent).unwrap();
    let r = &w.searches[0].result;
    assert_ne!(r.status, DesignStatus::AlreadyFeasible);
    assert!(r.evaluations > 2, "{} evaluations", r.evaluations);
    // 12 evaluations cannot refine 40 m of sheave distance to 0.05 m
    assert_eq!(r.status, DesignStatus::EvaluationLimit);
    assert!(r.evaluations <= 12);
    let best = r.best.as_ref().unwrap();
    assert!(best.cost <= 50.0 * 0.9 + 1e-9, "cost {}", best.cost);
    assert!(best.worst_mm.unwrap() <= 0.7 * y0);
}

/// The memo serves a moved sheave with fresh runs: the per-span maxima of a
/// design equal the order sets of the applied study, and raising the sheave
/// by 10 m lengthens the vertical rope by 10 m.
#[test]
fn a_moved_sheave_is_run_afresh() {
    let (_dir, s) = load(&small_winder(
        "sheave_height_m = [40, 80]\nsheave_distance_m = [40, 80]",
        &[],
    ));
    let base = hoist::optimize::design::Space::from_study(&s).baseline;
    let h0 = base.sheave_height_m.unwrap();
    let mut d = base;
    hoist::optimize::design::Variable::SheaveHeight.set(&mut d, h0 + 10.0);
    hoist::optimize::design::Variable::SheaveDistance.set(&mut d, 65.0);
    let applied = hoist::optimize::design::apply(&s, &d).unwrap();
    assert!((applied.ropes.vertical_length0 - (s.ropes.vertical_length0 + 10.0)).abs() < 1e-9);
    assert!((applied.vertical.minimum_length - (s.vertical.minimum_length + 10.0)).abs() < 1e-9);
    assert!((applied.catenary_length - (h0 + 10.0).hypot(65.0)).abs() < 1e-9);
    let e0 = winder_design::evaluate_design(&s, 125.0, base);
    let e = winder_design::evaluate_design(&s, 125.0, d);
    for m in &e.spans {
        let set = run_orders(
            &applied,
            m.span,
            m.direction,
            0.0,
            &applied.active_orders(),
            None,
            &hoist::progress::Silent,
        )
        .unwrap();
        // The memo's run is at 1 mm and scaled; the order set's at 3 mm: the
        // adaptive steps differ, so they agree to the integrator's tolerance
        // (rtol 1e-6 here), not to rounding.
        let want = set.combined.max_abs_midspan * 1e3;
        assert!((m.max_mm / want - 1.0).abs() < 1e-4, "{m:?} vs {want}");
        let before = e0
            .spans
            .iter()
            .find(|b| b.span == m.span && b.direction == m.direction)
            .unwrap();
        assert_ne!(before.max_mm, m.max_mm, "{m:?}: the moved sheave must change the run");
    }
}

/// A drum face so wide that the 80 m catenary breaks the fleet-angle limit:
/// with only the sheave distance free and a threshold no design reaches,
/// the cheapest escape is the distance where atan(W/(2 l_c)) = α_max, i.e.
/// l_c = W / (2 tan α_max), D = √(l_c² − H²).
#[test]
fn the_fleet_angle_escape_is_the_distance_that_meets_the_limit() {
    let text = small_winder(
        "sheave_distance_m = [40, 120]\nmax_evaluations = 400\ncontour_points = 3\nresolution_m = 0.25",
        &[
            ("head_ropes = 1 ", "drum_rope_width_m = 5.0\nhead_ropes = 1 "),
            ("distance_proportion_percent = 5 ", "distance_proportion_percent = 100 "),
        ],
    );
    let (_dir, s) = load(&text);
    let h = 80.0 / 2f64.sqrt();
    let l_star = 2.5 / 1.5f64.to_radians().tan();
    let d_star = (l_star * l_star - h * h).sqrt();
    let w = winder_design::searches(&s, &hoist::progress::Silent).unwrap();
    let r = &w.searches[0].result;
    let baseline = &w.searches[0].baseline;
    assert!(!baseline.feasible);
    assert!(
        baseline.binding.as_deref().unwrap_or("").starts_with("fleet_angle"),
        "{:?}",
        baseline.binding
    );
    let best = r.best.as_ref().expect("a feasible design");
    let d = best.design.sheave_distance_m.unwrap();
    assert!(d >= d_star - 1e-9, "D = {d} below the limit {d_star}");
    // to the search's resolution, 0.25 m
    assert!(d - d_star <= 0.25, "D = {d} m, expected {d_star:.3} m");
    assert_eq!(r.status, DesignStatus::Resolved);
    // Cost w_D |ΔD| with w_D = 1.
    assert!((best.cost - (d - h)).abs() < 1e-9);
    let fa = best.fleet_angle.as_ref().unwrap();
    assert!(fa.passes && (fa.value - 1.5).abs() < 0.02, "{fa:?}");
}

/// A minimum breaking force no design can meet: every design is infeasible
/// and the search names the tension criterion.
#[test]
fn a_violated_tension_criterion_makes_every_design_infeasible() {
    let text = small_winder(
        "sheave_distance_m = [40, 70]\nmax_speed_m_per_s = [4, 5]\ncontour_points = 2\nmax_evaluations = 100\nresolution_m = 1\nspeed_resolution_m_per_s = 0.25",
        &[(
            "distance_proportion_percent = 5 ",
            "rope_minimum_breaking_force_n = 1e6\nrequired_safety_factor = 7.5\ndistance_proportion_percent = 5 ",
        )],
    );
    let (_dir, s) = load(&text);
    let w = winder_design::searches(&s, &hoist::progress::Silent).unwrap();
    let r = &w.searches[0].result;
    assert_eq!(r.status, DesignStatus::InfeasibleWithinBounds);
    assert!(
        r.binding_constraint
            .as_deref()
            .unwrap_or("")
            .contains("rope_safety_factor"),
        "{:?}",
        r.binding_constraint
    );
    let v = winder_design::verdicts(&w);
    assert_eq!(v[0].status, hoist::analysis::verdict::Status::Fail);
    assert!(v[0].reason.as_deref().unwrap_or("").contains("rope_safety_factor"));
}

/// `hoist optimize` on a drum winder writes optimization.json, the history
/// and the contour chart, and refuses a friction-hoist option.
#[test]
fn hoist_optimize_runs_a_drum_winder() {
    let text = small_winder(
        "sheave_distance_m = [40, 70]\nmax_speed_m_per_s = [4, 5]\nwobble_amplitudes_mm = [3, 6]\ncontour_points = 3\nmax_evaluations = 10",
        &[],
    );
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("winder.toml");
    std::fs::write(&study, &text).unwrap();
    let out = dir.path().join("out");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "optimize"])
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        matches!(run.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimization.json")).unwrap()).unwrap();
    let searches = json["drum_winder_design"]["searches"].as_array().unwrap();
    assert_eq!(searches.len(), 2);
    assert_eq!(searches[1]["wobble_amplitude_mm"], 6.0);
    // The baseline at B = 3 mm is the study itself: its worst case equals
    // the order sets' (one combined run per span and direction).
    let (_d, s) = load(&text);
    let want = worst_from_order_sets(&s);
    let got = searches[0]["baseline"]["worst_mm"].as_f64().unwrap();
    assert!((got / want - 1.0).abs() < 1e-4, "{got} vs {want}");
    // The exit code follows the verdicts.
    let fails = json["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .any(|v| v["status"] == "fail");
    assert_eq!(run.status.code(), Some(i32::from(fails)));
    for (k, tag) in ["_B3mm", "_B6mm"].iter().enumerate() {
        let csv = std::fs::read_to_string(out.join(format!("design_history{tag}.csv"))).unwrap();
        // a design that passes as it stands is not searched: its history is
        // the study's design alone
        if searches[k]["result"]["status"] == "already_feasible" {
            assert_eq!(csv.lines().count(), 2, "{tag}: {csv}");
        } else {
            assert!(csv.lines().count() > 9, "{tag}: {csv}");
            assert!(out.join(format!("design_contour{tag}.svg")).exists());
        }
    }
    let refused = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "optimize"])
        .arg(&study)
        .args(["--preload-to-kg", "1000"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--preload-to-kg"));
}

/// `hoist evaluate` on a drum winder: the sheave distance and the speed in,
/// the cost of eq. (60), the worst case and the per-span maxima out; a
/// friction-hoist variable is refused.
#[test]
fn hoist_evaluate_takes_drum_winder_variables() {
    let (dir, _) = load(&small_winder("sheave_distance_m = [40, 90]", &[]));
    let study = dir.path().join("winder.toml");
    let params = dir.path().join("params.json");
    let results = dir.path().join("results.json");
    std::fs::write(
        &params,
        r#"{"variables": {"sheave_distance_m": 70, "max_speed_m_per_s": 4.5}}"#,
    )
    .unwrap();
    let evaluate = || {
        std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
            .args(["-q", "evaluate"])
            .arg(&study)
            .arg("--params")
            .arg(&params)
            .arg("--results")
            .arg(&results)
            .output()
            .unwrap()
    };
    let run = evaluate();
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    let h = 80.0 / 2f64.sqrt();
    let cost = (70.0 - h) + 10.0 * 0.5;
    assert!((r["responses"]["cost"].as_f64().unwrap() - cost).abs() < 1e-9, "{r}");
    assert_eq!(r["design"]["sheave_distance_m"], 70.0);
    let l = (70.0f64).hypot(h);
    assert!((r["design"]["catenary_length_m"].as_f64().unwrap() - l).abs() < 1e-9);
    let spans = r["spans"].as_array().unwrap();
    assert_eq!(spans.len(), 4);
    let worst = spans.iter().map(|m| m["max_mm"].as_f64().unwrap()).fold(0.0, f64::max);
    assert_eq!(r["responses"]["worst_case_mm"].as_f64().unwrap(), worst);
    std::fs::write(&params, r#"{"variables": {"added_preload_kg": 1000}}"#).unwrap();
    let refused = evaluate();
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains("added_preload_kg") && err.contains("sheave_distance_m"),
        "{err}"
    );
}
