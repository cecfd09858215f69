//! The standing time after the travel (`cycle.dwell_s`, docs/model.md
//! eq. (3a)): the conveyance at rest, the sheave still, the ropes vibrating
//! freely. Checked against the closed form of a damped string at rest
//! (period 2π/(ω₁√(1 − ζ²)), ω₁ = (π/L)√(T/ρ), and peak-to-peak amplitudes
//! that fall by e^{ζω₁T_d} per period), on both hoist kinds, and the exact
//! propagator of the standing stage against time stepping.

mod common;

use common::{edited, small_winder_text, study_path, study_text};
use hoist::model::drive::Case;
use hoist::model::excitation::Order;
use hoist::solve::cycle::simulate_cycle;
use hoist::solve::span_cycle::{SpanKind, simulate_span};
use hoist::study::{Study, parse};
use std::f64::consts::PI;
use toml::Value;

/// Damping ratio of the closed-form checks.
const ZETA: f64 = 0.01;

/// The times and values of the interior extrema of a sampled signal, each
/// refined by the parabola through it and its neighbours.
fn extrema(samples: &[(f64, f64)]) -> Vec<(f64, f64)> {
    samples
        .windows(3)
        .filter(|w| (w[1].1 - w[0].1) * (w[2].1 - w[1].1) < 0.0)
        .map(|w| {
            let h = w[1].0 - w[0].0;
            let (a, b, c) = (w[0].1, w[1].1, w[2].1);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            (w[1].0 + d * h, b - 0.25 * (a - c) * d)
        })
        .collect()
}

/// The mean period between like extrema and the mean ratio of successive
/// peak-to-peak amplitudes of a free, damped, single-mode vibration.
fn period_and_decay(samples: &[(f64, f64)]) -> (f64, f64) {
    let ext = extrema(samples);
    assert!(ext.len() >= 10, "only {} extrema", ext.len());
    let n = ext.len();
    let period = (ext[n - 1].0 - ext[n - 3].0 + ext[2].0 - ext[0].0) / 2.0;
    let spans: Vec<f64> = ext.windows(2).map(|w| (w[1].1 - w[0].1).abs()).collect();
    // Peak-to-peak of consecutive half periods, two apart: one period.
    let ratios: Vec<f64> = spans.windows(3).map(|w| w[0] / w[2]).collect();
    let period_mean = {
        let like: Vec<f64> = ext.windows(3).map(|w| w[2].0 - w[0].0).collect();
        let m = like.iter().sum::<f64>() / like.len() as f64;
        assert!((m - period).abs() < 1e-3 * period, "{m} vs {period}");
        m
    };
    (period_mean, ratios.iter().sum::<f64>() / ratios.len() as f64)
}

/// Check period and decay against the closed form at tension `tension` [N],
/// density `rho` [kg/m] and length `length` [m].
fn assert_closed_form(what: &str, samples: &[(f64, f64)], tension: f64, rho: f64, length: f64) {
    let omega = PI / length * (tension / rho).sqrt();
    let damped = omega * (1.0 - ZETA * ZETA).sqrt();
    let (period, decay) = period_and_decay(samples);
    let want_period = 2.0 * PI / damped;
    let want_decay = (ZETA * omega * want_period).exp();
    eprintln!("{what}: period {period:.6} s (closed form {want_period:.6}), decay {decay:.6} ({want_decay:.6})");
    assert!(
        (period - want_period).abs() < 1e-4 * want_period,
        "{what}: period {period} s, closed form {want_period} s"
    );
    assert!(
        (decay - want_decay).abs() < 1e-4 * want_decay,
        "{what}: decay per period {decay}, closed form {want_decay}"
    );
}

fn reproduction(keys: &[(&str, Option<Value>)]) -> Study {
    let name = "p16-reproduction.toml";
    let mut all: Vec<(&str, Option<Value>)> = vec![
        ("model.modes", Some(1.into())),
        ("model.modal_damping_ratio", Some(ZETA.into())),
        ("catenary.tension_law", None),
        ("cycle.dwell_s", Some(12.0.into())),
        ("solver.output_interval_s", Some(0.002.into())),
        ("solver.rtol", Some(1e-10.into())),
    ];
    all.extend(keys.iter().cloned());
    parse(&edited(&study_text(name), &all), &study_path(name)).unwrap()
}

/// Friction hoist, one mode, ζ = 1 %: after the stop the catenary rings at
/// the period and decay of the damped string at the static tension of the
/// end position, and the standing stage holds that tension.
#[test]
fn friction_catenary_rings_down_at_the_closed_form() {
    let study = reproduction(&[]);
    let travel_end = study.profile.motion_end();
    assert_eq!(study.profile.duration(), travel_end + 12.0);
    let case = Case {
        payload: 3000.0,
        orders: vec![Order::new(2, 1e-3)],
    };
    let r = simulate_cycle(&study, &case, true).unwrap();
    let last = r.history.last().unwrap();
    assert!(
        (last.t - (travel_end + 12.0)).abs() < 1e-9,
        "history ends at {}",
        last.t
    );
    let standing: Vec<_> = r.history.iter().filter(|s| s.t > travel_end + 0.05).collect();
    assert!(standing.iter().all(|s| s.speed == 0.0));
    // The tension law `top_of_vertical_rope` at rest is the static tension
    // at the top of the vertical rope at the end of the travel (eq. (30)).
    let static_tension = study.ropes.static_top_tension(case.payload, study.profile.travel());
    for s in &standing {
        assert!((s.catenary_tension - static_tension).abs() < 1e-9 * static_tension);
    }
    let samples: Vec<(f64, f64)> = standing.iter().map(|s| (s.t, s.midspan)).collect();
    let amplitude = samples.iter().fold(0.0f64, |m, s| m.max(s.1.abs()));
    assert!(
        amplitude > 2e-4,
        "the catenary still rings after the stop: {amplitude} m"
    );
    assert_closed_form(
        "friction catenary",
        &samples,
        static_tension,
        study.ropes.rho,
        study.catenary_length,
    );
}

/// The standing stage by the exact propagator (eq. (33) at V = 0, θ̇ = 0)
/// against DOP853 time stepping, ten modes, undamped: the maxima over the
/// run and the state at the end agree to the integration tolerance; what
/// precedes the stop is the run without a standing time.
#[test]
fn exact_standing_stage_matches_time_stepping() {
    let ten = [
        ("model.modes", Some(10.into())),
        ("model.modal_damping_ratio", Some(0.0.into())),
    ];
    let exact = reproduction(&ten);
    let mut stepped_keys = ten.to_vec();
    stepped_keys.push(("solver.constant_speed_stage", Some("time_stepping".into())));
    let stepped = reproduction(&stepped_keys);
    let mut none_keys = ten.to_vec();
    none_keys.push(("cycle.dwell_s", None));
    let without = reproduction(&none_keys);
    let case = Case {
        payload: 3000.0,
        orders: vec![Order::new(3, 1e-3)],
    };
    let a = simulate_cycle(&exact, &case, true).unwrap();
    let b = simulate_cycle(&stepped, &case, true).unwrap();
    let c = simulate_cycle(&without, &case, true).unwrap();
    assert!(
        a.stats.exact_intervals > c.stats.exact_intervals,
        "the standing stage is propagated"
    );
    let scale = a.max_abs_midspan;
    let end = |r: &hoist::solve::cycle::CycleResult| r.history.last().unwrap().midspan;
    assert!((end(&a) - end(&b)).abs() < 1e-6 * scale, "{} vs {}", end(&a), end(&b));
    assert!((a.max_abs_midspan - b.max_abs_midspan).abs() < 1e-6 * scale);
    let t3 = exact.profile.motion_end();
    let before = |r: &hoist::solve::cycle::CycleResult| {
        r.history
            .iter()
            .filter(|s| s.t <= t3)
            .fold(0.0f64, |m, s| m.max(s.midspan.abs()))
    };
    assert_eq!(before(&a), before(&c), "the travel is the same run");
    let after = a
        .history
        .iter()
        .filter(|s| s.t > t3)
        .fold(0.0f64, |m, s| m.max(s.midspan.abs()));
    eprintln!(
        "order 3 at 3000 kg: max {:.3} mm during the travel, {:.3} mm standing",
        before(&a) * 1e3,
        after * 1e3
    );
    assert!(after > 0.0);
}

/// Drum winder, catenary level (θ = 0) with one mode and ζ = 1 %: after
/// the stop it rings at the damped string's period and decay at its
/// sheave-end tension, which is the static one of the end position.
#[test]
fn drum_winder_catenary_rings_down_at_the_closed_form() {
    let text = small_winder_text(&[
        ("compare_phase_laws = true", "compare_phase_laws = false"),
        ("angle_deg = 45 ", "angle_deg = 0 "),
        ("modes = 6 ", "modes = 1 "),
        ("modal_damping_ratio = 0.0 ", "modal_damping_ratio = 0.01 "),
        ("output_interval_s = 0.01", "output_interval_s = 0.002"),
        ("rtol = 1e-6", "rtol = 1e-10"),
        (
            "minimum_vertical_rope_length_m = 20",
            "minimum_vertical_rope_length_m = 20\ndwell_s = 10",
        ),
    ]);
    let study = parse(&text, &study_path("p19-winding-hoist.toml")).unwrap();
    let t3 = study.profile.motion_end();
    let case = Case {
        payload: study.full_payload,
        orders: vec![Order::new(1, 1e-3), Order::new(2, 1e-3)],
    };
    let r = simulate_span(&study, &case, SpanKind::Catenary, None, true).unwrap();
    assert!((r.history.last().unwrap().t - (t3 + 10.0)).abs() < 1e-9);
    let standing: Vec<_> = r.history.iter().filter(|s| s.t > t3 + 0.05).collect();
    let tension = standing[0].sheave_tension;
    assert!(standing.iter().all(|s| s.sheave_tension == tension), "steady tension");
    let static_tension = study.ropes.static_top_tension(case.payload, study.profile.travel());
    assert!(
        (tension - static_tension).abs() < 1e-9 * static_tension,
        "{tension} vs {static_tension}"
    );
    let samples: Vec<(f64, f64)> = standing.iter().map(|s| (s.t, s.midspan)).collect();
    assert_closed_form(
        "drum-winder catenary",
        &samples,
        tension,
        study.ropes.rho,
        study.catenary_length,
    );
}

/// A standing time with the papers' phase law is refused, naming the key.
#[test]
fn standing_time_with_the_papers_phase_law_is_refused() {
    let name = "p16-reproduction.toml";
    let text = edited(
        &study_text(name),
        &[
            ("cycle.dwell_s", Some(5.0.into())),
            ("excitation.phase_law", Some("paper".into())),
        ],
    );
    let err = parse(&text, &study_path(name)).unwrap_err().to_string();
    assert!(err.contains("cycle.dwell_s") && err.contains("rope_travel"), "{err}");
    let text = edited(&study_text(name), &[("cycle.dwell_s", Some((-1.0).into()))]);
    let err = parse(&text, &study_path(name)).unwrap_err().to_string();
    assert!(err.contains("cycle.dwell_s") && err.contains("≥ 0"), "{err}");
}

/// `hoist run` on the small drum winder with a standing time: the report
/// states it in the inputs table and under "Model and limitations".
#[test]
fn a_report_states_the_standing_time() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("winder.toml");
    let text = small_winder_text(&[
        ("compare_phase_laws = true", "compare_phase_laws = false"),
        (
            "minimum_vertical_rope_length_m = 20",
            "minimum_vertical_rope_length_m = 20\ndwell_s = 15",
        ),
    ]);
    std::fs::write(&path, &text).unwrap();
    let out = dir.path().join("out");
    let run = common::hoist_run(&path, &out);
    common::assert_run_exit(&run, &out);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| standing time after the travel t_w | 15 s"), "inputs row");
    assert!(
        md.contains("- Standing time: after the travel ends at t₃ = 65 s the conveyance stands for t_w = 15 s"),
        "model line"
    );
}

/// The drum winder's comparison with the papers' phase law holds for the
/// trapezoid without a standing time only: with one it is refused.
#[test]
fn the_phase_law_comparison_is_refused_with_a_standing_time() {
    let text = small_winder_text(&[(
        "minimum_vertical_rope_length_m = 20",
        "minimum_vertical_rope_length_m = 20\ndwell_s = 15",
    )]);
    let err = parse(&text, &study_path("p19-winding-hoist.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("reference.compare_phase_laws") && err.contains("cycle.dwell_s"),
        "{err}"
    );
}
