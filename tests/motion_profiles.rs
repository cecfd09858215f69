//! Jerk-limited profiles with creep stages (`cycle.profile = "s_curve"`,
//! docs/model.md eq. (3b)) through the models: the response tends to the
//! trapezoid's as the jerk limit grows (both hoist kinds), the exact and
//! Magnus stages of such a profile agree with time stepping, the tension
//! extremes are found, and bad inputs are named.

mod common;

use common::{Keys, edited, small_winder_text, study_path, study_text};
use hoist::model::drive::Case;
use hoist::model::excitation::Order;
use hoist::model::motion::StageKind;
use hoist::solve::cycle::simulate_cycle;
use hoist::solve::span_cycle::{SpanKind, simulate_span};
use hoist::study::{Study, parse};
use toml::Value;

const REPRO: &str = "p16-reproduction.toml";

/// The reproduction study as a jerk-limited profile of the same travel,
/// speed and accelerations, with the `extra` keys.
fn s_curve(extra: &[(&str, Option<Value>)]) -> Study {
    let mut keys: Vec<(&str, Option<Value>)> = vec![
        ("cycle.stage_durations_s", None),
        ("cycle.profile", Some("s_curve".into())),
        ("cycle.travel_m", Some(676.837.into())),
        ("cycle.acceleration_m_per_s2", Some(0.7.into())),
        ("cycle.jerk_m_per_s3", Some(0.5.into())),
    ];
    keys.extend(extra.iter().cloned());
    parse(&edited(&study_text(REPRO), &keys), &study_path(REPRO)).unwrap()
}

fn order_2_at_3000() -> Case {
    Case {
        payload: 3000.0,
        orders: vec![Order::new(2, 1e-3)],
    }
}

/// Friction hoist, order 2 at 3000 kg (near its resonance): as the jerk
/// limit j grows the S-curve's stages tend to the trapezoid's and so does
/// the maximum; the gap shrinks about tenfold per tenfold j (the speed
/// changes are shifted by O(a/j) in time).
#[test]
fn friction_response_tends_to_the_trapezoids_as_the_jerk_grows() {
    let trapezoid = parse(&study_text(REPRO), &study_path(REPRO)).unwrap();
    let want = simulate_cycle(&trapezoid, &order_2_at_3000(), false)
        .unwrap()
        .max_abs_midspan;
    let gaps: Vec<f64> = [1.0, 10.0, 100.0]
        .iter()
        .map(|&j| {
            let s = s_curve(&[("cycle.jerk_m_per_s3", Some(j.into()))]);
            let got = simulate_cycle(&s, &order_2_at_3000(), false).unwrap().max_abs_midspan;
            eprintln!("j = {j} m/s³: {:.4} mm (trapezoid {:.4} mm)", got * 1e3, want * 1e3);
            (got - want).abs() / want
        })
        .collect();
    assert!(gaps[1] < gaps[0] / 4.0 && gaps[2] < gaps[1] / 4.0, "{gaps:?}");
    assert!(gaps[2] < 2e-3, "{gaps:?}");
}

/// The same on the drum winder's span model (the small winder, vertical
/// rope and catenary).
#[test]
fn drum_winder_response_tends_to_the_trapezoids_as_the_jerk_grows() {
    let base = small_winder_text(&[("compare_phase_laws = true", "compare_phase_laws = false")]);
    let path = study_path("p19-winding-hoist.toml");
    let trapezoid = parse(&base, &path).unwrap();
    let case = Case {
        payload: trapezoid.full_payload,
        orders: vec![Order::new(1, 1e-3), Order::new(2, 1e-3)],
    };
    for span in [SpanKind::Catenary, SpanKind::Vertical] {
        let want = simulate_span(&trapezoid, &case, span, None, false)
            .unwrap()
            .max_abs_midspan;
        let gaps: Vec<f64> = [1.0, 10.0, 100.0]
            .iter()
            .map(|&j| {
                let text = edited(
                    &base,
                    &[
                        ("cycle.stage_durations_s", None),
                        ("cycle.profile", Some("s_curve".into())),
                        ("cycle.travel_m", Some(300.0.into())),
                        ("cycle.jerk_m_per_s3", Some(j.into())),
                    ],
                );
                let s = parse(&text, &path).unwrap();
                let got = simulate_span(&s, &case, span, None, false).unwrap().max_abs_midspan;
                eprintln!(
                    "{span:?}, j = {j} m/s³: {:.4} mm (trapezoid {:.4} mm)",
                    got * 1e3,
                    want * 1e3
                );
                (got - want).abs() / want
            })
            .collect();
        assert!(gaps[2] < gaps[0] / 10.0, "{span:?}: {gaps:?}");
        assert!(gaps[2] < 5e-3, "{span:?}: {gaps:?}");
    }
}

/// A profile with creep stages at both ends and four jerk limits: the
/// exact steady stages (top speed and creep, eq. (33)) and the Magnus
/// stages of constant acceleration (eq. (33e)) against DOP853 over every
/// stage, within 1e-6 of the maximum.
#[test]
fn creep_and_jerk_stages_by_propagator_and_by_time_stepping() {
    let profile: Vec<(&str, Option<Value>)> = vec![
        (
            "cycle.jerk_m_per_s3",
            Some(Value::Array(vec![0.5.into(), 0.4.into(), 0.3.into(), 0.6.into()])),
        ),
        ("cycle.creep_speed_m_per_s", Some(0.5.into())),
        ("cycle.creep_start_m", Some(2.0.into())),
        ("cycle.creep_end_m", Some(3.0.into())),
        ("solver.rtol", Some(1e-10.into())),
    ];
    let mut fast = profile.clone();
    fast.push(("solver.accelerating_stages", Some("magnus".into())));
    let mut stepped = profile.clone();
    stepped.push(("solver.constant_speed_stage", Some("time_stepping".into())));
    let steady_only = s_curve(&profile);
    let (fast, stepped) = (s_curve(&fast), s_curve(&stepped));
    let kinds: Vec<StageKind> = fast.profile.stages().iter().map(|s| s.kind).collect();
    assert_eq!(kinds.iter().filter(|k| **k == StageKind::Creep).count(), 2, "{kinds:?}");
    assert!(
        fast.profile.stages().iter().any(|s| s.jerk == 0.0 && s.a != 0.0),
        "a stage of constant acceleration"
    );
    let case = Case {
        payload: 3000.0,
        orders: vec![Order::new(2, 1e-3), Order::new(3, 1e-3)],
    };
    let a = simulate_cycle(&fast, &case, true).unwrap();
    let b = simulate_cycle(&stepped, &case, true).unwrap();
    let c = simulate_cycle(&steady_only, &case, false).unwrap();
    assert!(
        c.stats.exact_intervals > 0 && b.stats.exact_intervals == 0,
        "the steady stages are propagated"
    );
    assert!(
        a.stats.exact_intervals > c.stats.exact_intervals,
        "the held accelerations are propagated by Magnus: {} against {} intervals",
        a.stats.exact_intervals,
        c.stats.exact_intervals
    );
    let scale = a.max_abs_midspan;
    eprintln!(
        "max {:.6} mm against {:.6} mm",
        a.max_abs_midspan * 1e3,
        b.max_abs_midspan * 1e3
    );
    assert!((a.max_abs_midspan - b.max_abs_midspan).abs() < 1e-6 * scale);
    let end = |r: &hoist::solve::cycle::CycleResult| r.history.last().unwrap().midspan;
    assert!((end(&a) - end(&b)).abs() < 1e-6 * scale);
}

/// The largest head-sheave tension of a jerk-limited profile (its stage
/// ends and interior samples of the jerk stages) against a dense scan of
/// every stage: within 1e-6. (On this rope system the largest tension lies
/// at a stage end, so this checks that nothing is lost, not the interior
/// samples themselves.)
#[test]
fn tension_extremes_of_a_jerk_limited_profile() {
    let s = s_curve(&[
        ("cycle.jerk_m_per_s3", Some(0.2.into())),
        ("cycle.creep_speed_m_per_s", Some(0.5.into())),
        ("cycle.creep_start_m", Some(2.0.into())),
    ]);
    for payload in [0.0, 20000.0] {
        let got = s.ropes.max_top_tension(&s.profile, payload);
        let dense = s
            .profile
            .stages()
            .iter()
            .flat_map(|st| (0..=20000).map(move |i| st.at(st.start + st.duration() * f64::from(i) / 20000.0)))
            .map(|k| s.ropes.top_tension(payload, &k))
            .fold(0.0, f64::max);
        assert!(
            got <= dense * (1.0 + 1e-12) && got >= dense * (1.0 - 1e-6),
            "{got} vs {dense}"
        );
    }
}

/// The speed as a design variable keeps the travel, the limits and the
/// creep stages of a jerk-limited profile.
#[test]
fn another_top_speed_keeps_the_s_curves_travel_and_limits() {
    let s = s_curve(&[
        ("cycle.creep_speed_m_per_s", Some(0.5.into())),
        ("cycle.creep_end_m", Some(3.0.into())),
        ("cycle.dwell_s", Some(5.0.into())),
    ]);
    let q = s.profile.with_max_speed(7.0).unwrap();
    let last = q.stages().last().unwrap();
    assert_eq!(last.kind, StageKind::Standing);
    assert!((last.s0 - 676.837).abs() < 1e-9);
    assert_eq!(q.shape(), &{
        let hoist::model::motion::Shape::SCurve(c) = s.profile.shape() else {
            unreachable!()
        };
        hoist::model::motion::Shape::SCurve(hoist::model::scurve::SCurve {
            max_speed: 7.0,
            ..c.clone()
        })
    });
    assert!(q.duration() > s.profile.duration());
    assert!(s.profile.with_max_speed(0.4).is_none(), "below the creep speed");
    assert!(s.profile.with_max_speed(60.0).is_none(), "beyond the travel");
}

/// Study keys to set or remove.
/// Bad jerk-limited profiles are refused naming the key and the fix.
#[test]
fn bad_jerk_limited_profiles_are_named() {
    let base = study_text(REPRO);
    let s_curve_keys = |extra: &[(&'static str, Option<Value>)]| {
        let mut k: Vec<(&str, Option<Value>)> = vec![
            ("cycle.stage_durations_s", None),
            ("cycle.profile", Some("s_curve".into())),
            ("cycle.travel_m", Some(676.837.into())),
            ("cycle.jerk_m_per_s3", Some(0.5.into())),
        ];
        k.extend(extra.iter().cloned());
        k
    };
    let cases: Vec<(Keys, &[&str])> = vec![
        (
            vec![("cycle.jerk_m_per_s3", Some(0.5.into()))],
            &["cycle.jerk_m_per_s3", "s_curve"],
        ),
        (
            s_curve_keys(&[(
                "cycle.stage_durations_s",
                Some(Value::Array(vec![13.3.into(), 59.4.into(), 13.3.into()])),
            )]),
            &["cycle.stage_durations_s", "travel_m"],
        ),
        (
            s_curve_keys(&[("cycle.travel_m", None)]),
            &["cycle.travel_m", "required"],
        ),
        (
            s_curve_keys(&[("cycle.jerk_m_per_s3", None)]),
            &["cycle.jerk_m_per_s3", "required"],
        ),
        (
            s_curve_keys(&[("cycle.jerk_m_per_s3", Some(Value::Array(vec![0.5.into(), 0.5.into()])))]),
            &["cycle.jerk_m_per_s3", "one value or four"],
        ),
        (
            s_curve_keys(&[("cycle.jerk_m_per_s3", Some((-1.0).into()))]),
            &["cycle.jerk_m_per_s3", "> 0"],
        ),
        (
            s_curve_keys(&[("cycle.creep_start_m", Some(2.0.into()))]),
            &["cycle.creep_speed_m_per_s", "required"],
        ),
        (
            s_curve_keys(&[
                ("cycle.creep_start_m", Some(2.0.into())),
                ("cycle.creep_speed_m_per_s", Some(10.0.into())),
            ]),
            &["cycle.creep_speed_m_per_s", "below cycle.max_speed_m_per_s"],
        ),
        (
            s_curve_keys(&[("cycle.travel_m", Some(100.0.into()))]),
            &["cycle.travel_m", "shorter than", "m the speed changes"],
        ),
        (
            s_curve_keys(&[("excitation.phase_law", Some("paper".into()))]),
            &["excitation.phase_law", "s_curve"],
        ),
    ];
    for (keys, want) in cases {
        let err = parse(&edited(&base, &keys), &study_path(REPRO))
            .unwrap_err()
            .to_string();
        for w in want {
            assert!(err.contains(w), "{keys:?}: {err:?} lacks {w:?}");
        }
    }
}

/// The other direction starts where the cycle ends: the creep stages swap
/// ends (out of the tipping position first), the limits stay.
#[test]
fn the_other_direction_swaps_the_creep_stages() {
    let s = s_curve(&[
        ("cycle.creep_speed_m_per_s", Some(0.5.into())),
        ("cycle.creep_start_m", Some(2.0.into())),
        ("cycle.creep_end_m", Some(5.0.into())),
    ]);
    let back = s.reversed();
    let hoist::model::motion::Shape::SCurve(c) = back.profile.shape() else {
        panic!("still a jerk-limited profile")
    };
    assert_eq!(c.creep_distances, [5.0, 2.0]);
    assert!((back.profile.travel() - s.profile.travel()).abs() < 1e-12);
    assert!((back.profile.duration() - s.profile.duration()).abs() < 1e-9);
}
