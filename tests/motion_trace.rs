//! A logged trip as the hoisting cycle (`cycle.profile = "trace"`,
//! docs/model.md eq. (3d)): a jerk-limited profile sampled on its own knots
//! is in the spline's space and comes back to round-off, from positions
//! and from speeds; a trapezoid sampled at 10 Hz with logger noise comes
//! back within its stated smoothing error; the speed variable scales the
//! trip's time and the other direction runs it backwards; bad traces are
//! named by file and row.

mod common;

use common::{Keys, edited, normals, study_text};
use hoist::model::drive::Case;
use hoist::model::excitation::Order;
use hoist::model::motion::{MotionTrace, Profile, Shape};
use hoist::solve::cycle::simulate_cycle;
use hoist::study::{Study, parse};
use std::path::Path;
use toml::Value;

const BASE: &str = "p16-friction-hoist.toml";

/// The friction-hoist study with `keys` changed, written into `dir` (next
/// to its trace) and loaded.
fn study_in(dir: &Path, keys: &Keys) -> hoist::Result<Study> {
    let path = dir.join("study.toml");
    let text = edited(&study_text(BASE), keys);
    std::fs::write(&path, &text).unwrap();
    parse(&text, &path)
}

/// The study's cycle replaced by the trace `file` (travel `travel` m) with
/// the `extra` keys.
fn traced(dir: &Path, travel: f64, extra: &[(&str, Option<Value>)]) -> hoist::Result<Study> {
    let mut keys: Keys = vec![
        ("cycle.stage_durations_s", None),
        ("cycle.acceleration_m_per_s2", None),
        ("cycle.max_speed_m_per_s", None),
        ("cycle.profile", Some("trace".into())),
        ("cycle.motion_trace", Some("trip.csv".into())),
        ("cycle.travel_m", Some(travel.into())),
    ];
    keys.extend(extra.iter().cloned());
    study_in(dir, &keys)
}

/// A jerk-limited profile whose stage ends all fall on whole seconds:
/// a = j = 0.5 (1 s ramps), 6 m/s (11 s holds), 678 m (100 s at top speed).
fn s_curve(dir: &Path) -> Study {
    study_in(
        dir,
        &vec![
            ("cycle.stage_durations_s", None),
            ("cycle.profile", Some("s_curve".into())),
            ("cycle.max_speed_m_per_s", Some(6.0.into())),
            ("cycle.travel_m", Some(678.0.into())),
            ("cycle.acceleration_m_per_s2", Some(0.5.into())),
            ("cycle.jerk_m_per_s3", Some(0.5.into())),
        ],
    )
    .unwrap()
}

/// `profile` sampled every `dt` s: (t, s, v).
fn samples(profile: &Profile, dt: f64) -> Vec<(f64, f64, f64)> {
    let n = (profile.motion_end() / dt).round() as usize;
    (0..=n)
        .map(|i| {
            let t = profile.motion_end() * i as f64 / n as f64;
            let k = profile.at(t);
            (t, k.s, k.v)
        })
        .collect()
}

fn write_csv(dir: &Path, header: &str, rows: impl Iterator<Item = (f64, f64)>) {
    let mut s = format!("# synthetic log\n{header}\n");
    for (t, y) in rows {
        s.push_str(&format!("{t:.4},{y:.9}\n"));
    }
    std::fs::write(dir.join("trip.csv"), s).unwrap();
}

fn trace_of(s: &Study) -> &MotionTrace {
    match s.profile.shape() {
        Shape::Trace { trace, .. } => trace,
        other => panic!("not a trace: {other:?}"),
    }
}

fn worst_at(s: &Study, load: f64) -> (f64, f64) {
    let case = Case {
        payload: load,
        orders: vec![Order::new(2, 1e-3), Order::new(3, 1e-3)],
    };
    let r = simulate_cycle(s, &case, false).unwrap();
    (r.max_abs_midspan, r.time_of_max)
}

/// A piecewise cubic with knots on the 0.1 s grid is in the spline's space:
/// sampled there, from positions or from speeds, it comes back with the
/// profile's stages (kinematics to 1e-6) and the same response to 1e-5,
/// although the trace is time-stepped everywhere and the S-curve takes
/// the exact and Magnus propagators for its steady and held stages.
#[test]
fn an_s_curve_sampled_on_its_knots_comes_back() {
    let dir = tempfile::tempdir().unwrap();
    let sc = s_curve(dir.path());
    let want = worst_at(&sc, 5000.0);
    let rows = samples(&sc.profile, 0.1);
    for (header, tol_key, tol, speed) in [
        ("time_s,position_mm", "cycle.trace_position_tolerance_mm", 1e-6, false),
        (
            "time_s,speed_m_per_s",
            "cycle.trace_speed_tolerance_m_per_s",
            1e-9,
            true,
        ),
    ] {
        write_csv(
            dir.path(),
            header,
            rows.iter().map(|&(t, s, v)| (t, if speed { v } else { s * 1e3 })),
        );
        let tr = traced(dir.path(), 678.0, &[(tol_key, Some(tol.into()))]).unwrap();
        let m = trace_of(&tr);
        assert_eq!(m.points, rows.len());
        assert!((tr.profile.travel() - 678.0).abs() < 1e-4, "{}", tr.profile.travel());
        assert!(
            (tr.profile.max_speed() - 6.0).abs() < 1e-5,
            "{}",
            tr.profile.max_speed()
        );
        for t in [0.5, 1.0, 6.3, 12.5, 60.0, 118.7, 125.9] {
            let (a, b) = (tr.profile.at(t), sc.profile.at(t));
            assert!(
                (a.s - b.s).abs() < 1e-6 && (a.v - b.v).abs() < 1e-6 && (a.a - b.a).abs() < 1e-5,
                "{header} t = {t}: {a:?} against {b:?}"
            );
        }
        let got = worst_at(&tr, 5000.0);
        eprintln!(
            "{header}: {:.6} mm at {:.3} s (S-curve {:.6} mm at {:.3} s)",
            got.0 * 1e3,
            got.1,
            want.0 * 1e3,
            want.1
        );
        assert!((got.0 - want.0).abs() < 1e-5 * want.0, "{got:?} against {want:?}");
    }
}

/// The trapezoid's acceleration jumps are not in a C² spline: sampled at
/// 10 Hz with 0.5 mm of logger noise and fitted within 0.5 mm RMS, the
/// trip comes back with its stated acceleration error (RMS against the
/// noisy trace's second differences, so mostly the noise, σ√6/(4h²) ≈
/// 0.031 m/s²: an upper estimate), and the response moves by no more than
/// that error's share of the acceleration.
#[test]
fn a_noisy_trapezoid_comes_back_within_its_smoothing_error() {
    let dir = tempfile::tempdir().unwrap();
    let trapezoid = study_in(dir.path(), &vec![]).unwrap();
    let want = worst_at(&trapezoid, 5000.0);
    let rows = samples(&trapezoid.profile, 0.1);
    let noise = normals(34, rows.len());
    let sigma = 0.5e-3;
    write_csv(
        dir.path(),
        "time_s,position_m",
        rows.iter().zip(&noise).map(|(&(t, s, _), z)| (t, s + sigma * z)),
    );
    let tr = traced(
        dir.path(),
        676.837,
        &[("cycle.trace_position_tolerance_mm", Some(0.5.into()))],
    )
    .unwrap();
    let m = trace_of(&tr);
    eprintln!("{}", m.misfits());
    assert!(m.position.rms <= 0.5e-3 && m.position.rms > 0.45e-3, "{:?}", m.position);
    assert!((tr.profile.travel() - 676.837).abs() < 2e-3);
    let got = worst_at(&tr, 5000.0);
    let share = m.acceleration.rms / 0.7;
    eprintln!(
        "trace {:.4} mm at {:.2} s, trapezoid {:.4} mm at {:.2} s; acceleration error {:.1} % of a (RMS)",
        got.0 * 1e3,
        got.1,
        want.0 * 1e3,
        want.1,
        share * 100.0
    );
    assert!((got.0 - want.0).abs() <= share * want.0, "{got:?} against {want:?}");
}

/// The speed variable runs the logged trip faster or slower (times ÷k,
/// speeds ×k) at the same travel; the other direction runs it backwards,
/// s̃(t) = s_end − s(T − t).
#[test]
fn the_speed_scales_the_trip_and_the_other_direction_reverses_it() {
    let dir = tempfile::tempdir().unwrap();
    let sc = s_curve(dir.path());
    let rows = samples(&sc.profile, 0.1);
    write_csv(dir.path(), "time_s,position_m", rows.iter().map(|&(t, s, _)| (t, s)));
    let logged = traced(dir.path(), 678.0, &[]).unwrap();
    // The phases: speeding up 13 s, at top speed 100 s, slowing down 13 s
    // (to a knot interval: the top phase is where all speeds are within 1 %).
    let [up, top, down] = logged.profile.durations();
    assert!(
        (up - 13.0).abs() < 0.35 && (top - 100.0).abs() < 0.7 && (down - 13.0).abs() < 0.35,
        "{up} {top} {down}"
    );
    let slower = traced(dir.path(), 678.0, &[("cycle.max_speed_m_per_s", Some(4.5.into()))]).unwrap();
    let k = 4.5 / logged.profile.max_speed();
    assert!((slower.profile.max_speed() - 4.5).abs() < 1e-12);
    assert!((slower.profile.travel() - logged.profile.travel()).abs() < 1e-9);
    assert!((slower.profile.motion_end() - logged.profile.motion_end() / k).abs() < 1e-9);
    for t in [3.0, 50.0, 110.0] {
        let (a, b) = (slower.profile.at(t / k), logged.profile.at(t));
        assert!((a.s - b.s).abs() < 1e-9 && (a.v - k * b.v).abs() < 1e-9 && (a.a - k * k * b.a).abs() < 1e-9);
    }
    let back = logged.reversed();
    let (end, travel) = (logged.profile.motion_end(), logged.profile.travel());
    for t in [0.0, 0.35, 12.2, 70.0, 125.0] {
        let (a, b) = (back.profile.at(t), logged.profile.at(end - t));
        assert!(
            (a.s - (travel - b.s)).abs() < 1e-9 && (a.v - b.v).abs() < 1e-9 && (a.a + b.a).abs() < 1e-9,
            "t = {t}: {a:?} against {b:?}"
        );
    }
}

/// Bad traces and keys are refused, naming the file, the row or the key.
#[test]
fn bad_traces_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let sc = s_curve(dir.path());
    let rows = samples(&sc.profile, 0.1);
    write_csv(dir.path(), "time_s,position_m", rows.iter().map(|&(t, s, _)| (t, s)));
    let err = |travel: f64, extra: &[(&str, Option<Value>)]| traced(dir.path(), travel, extra).unwrap_err().to_string();
    let e = err(700.0, &[]);
    assert!(
        e.contains("cycle.travel_m") && e.contains("678.0") && e.contains("0.5 %"),
        "{e}"
    );
    let e = err(678.0, &[("cycle.motion_trace", Some("missing.csv".into()))]);
    assert!(e.contains("missing.csv") && e.contains("cycle.motion_trace"), "{e}");
    let e = err(678.0, &[("cycle.acceleration_m_per_s2", Some(0.5.into()))]);
    assert!(
        e.contains("cycle.acceleration_m_per_s2") && e.contains("logged trip sets"),
        "{e}"
    );
    let e = err(678.0, &[("cycle.travel_m", None)]);
    assert!(e.contains("cycle.travel_m") && e.contains("shaft's travel"), "{e}");
    let e = study_in(dir.path(), &vec![("cycle.motion_trace", Some("trip.csv".into()))])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cycle.motion_trace") && e.contains("profile = \"trace\""),
        "{e}"
    );
    let e = err(678.0, &[("cycle.trace_position_tolerance_mm", Some(0.0.into()))]);
    assert!(e.contains("cycle.trace_position_tolerance_mm"), "{e}");
    // Units, order and gaps, by row.
    std::fs::write(dir.path().join("trip.csv"), "time_s,position_ft\n0,0\n").unwrap();
    let e = err(678.0, &[]);
    assert!(
        e.contains("trip.csv") && e.contains("column 2") && e.contains("`speed_m_per_s`"),
        "{e}"
    );
    let mut text = String::from("time_s,position_m\n");
    for &(t, s, _) in &rows[..20] {
        text.push_str(&format!("{t},{s}\n"));
    }
    std::fs::write(dir.path().join("trip.csv"), format!("{text}1.0,3\n")).unwrap();
    let e = err(678.0, &[]);
    assert!(e.contains("line 22") && e.contains("strictly increasing"), "{e}");
    // A trip that runs backward, and a speed log cut before the end.
    write_csv(
        dir.path(),
        "time_s,position_m",
        rows.iter().map(|&(t, s, _)| (t, 678.0 - s)),
    );
    let e = err(678.0, &[]);
    assert!(e.contains("negate the column"), "{e}");
    write_csv(
        dir.path(),
        "time_s,speed_m_per_s",
        rows[..600].iter().map(|&(t, _, v)| (t, v)),
    );
    let e = err(678.0, &[]);
    assert!(e.contains("from rest to rest"), "{e}");
}
