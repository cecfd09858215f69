//! A measured runout trace as the excitation (docs/model.md eq. (10b)):
//! its least-squares harmonics recover known ones from a noisy synthetic
//! trace within the closed-form scatter of the fit, the study built on the
//! trace gives the results of the study with those amplitudes and phases,
//! and bad traces are refused with the file and the row.

mod common;

use hoist::solve::Case;
use hoist::solve::envelope::simulate_envelope;
use hoist::study;
use std::path::Path;

/// Orders 1–3 of the reproduction study (1 mm each) at phases 0°, 40°,
/// −75°.
const PHASES_DEG: [f64; 3] = [0.0, 40.0, -75.0];

/// A trace of 360 points: 0.25 mm offset, orders 1–3 at 1 mm and
/// `PHASES_DEG`, plus white noise of `sigma_mm`, in µm.
fn trace_csv(sigma_mm: f64) -> String {
    let noise = common::normals(2026, 360);
    let mut s = String::from("# synthetic dial-gauge trace\nangle_deg,runout_um\n");
    for (i, z) in noise.iter().enumerate() {
        let deg = i as f64;
        let th = deg.to_radians();
        let r: f64 = 0.25
            + PHASES_DEG
                .iter()
                .enumerate()
                .map(|(k, p)| ((k + 1) as f64 * th + p.to_radians()).sin())
                .sum::<f64>()
            + sigma_mm * z;
        s.push_str(&format!("{deg},{}\n", r * 1e3));
    }
    s
}

/// The reproduction study with its `[excitation]` amplitudes replaced by
/// `with` (written next to a trace in `dir`).
fn variant(dir: &Path, with: &str) -> String {
    let text = common::study_text("p16-reproduction.toml");
    let from = "amplitudes_mm = [1.0, 1.0, 1.0]  # orders 1, 2, 3 (V: \"even as small as 1 mm\")";
    assert!(text.contains(from));
    let s = text.replacen(from, with, 1);
    let path = dir.join("study.toml");
    std::fs::write(&path, &s).unwrap();
    path.display().to_string()
}

/// With 2 µm of white noise on 360 points the fitted sine and cosine
/// coefficients scatter by σ√(2/n) = 0.149 µm (closed form of linear least
/// squares): every amplitude is within five of those of 1 mm, every phase
/// within five over the amplitude, the mean within 5σ/√n, and the residual
/// RMS within 10 % of σ√(1 − 7/n) (7 fitted parameters).
#[test]
fn the_fit_recovers_known_harmonics_from_a_noisy_trace() {
    let dir = tempfile::tempdir().unwrap();
    let sigma = 2e-3; // mm
    std::fs::write(dir.path().join("trace.csv"), trace_csv(sigma)).unwrap();
    let path = variant(dir.path(), "runout_trace = \"trace.csv\"");
    let s = study::load(Path::new(&path)).unwrap();
    let f = s.runout.as_ref().expect("the fit");
    assert_eq!(f.points, 360);
    let n = 360.0_f64;
    let spread = sigma * (2.0 / n).sqrt(); // mm
    for (h, p) in f.harmonics.iter().zip(PHASES_DEG) {
        assert!(
            (h.amplitude_m * 1e3 - 1.0).abs() < 5.0 * spread,
            "order {}: {}",
            h.order,
            h.amplitude_m
        );
        assert!(
            (h.phase_rad - p.to_radians()).abs() < 5.0 * spread,
            "order {}: {}",
            h.order,
            h.phase_rad
        );
    }
    assert!((f.mean_m * 1e3 - 0.25).abs() < 5.0 * sigma / n.sqrt());
    let rms = sigma * (1.0 - 7.0 / n).sqrt();
    assert!((f.residual_rms_m * 1e3 - rms).abs() < 0.1 * rms, "{}", f.residual_rms_m);
    assert_eq!(s.orders.len(), 3);
    assert!((s.orders[1].amplitude - f.harmonics[1].amplitude_m).abs() == 0.0);
    assert_eq!(f.sha256.len(), 64);
}

/// The study on the noise-free trace gives the analysis of the study
/// with amplitudes 1 mm and the trace's phases: the maxima at 3000 kg (each
/// order at its worst phase, all at the study's phases, all at the worst)
/// agree within 1e-9.
#[test]
fn a_study_on_a_trace_equals_the_study_with_its_harmonics() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("trace.csv"), trace_csv(0.0)).unwrap();
    let traced = study::load(Path::new(&variant(dir.path(), "runout_trace = \"trace.csv\""))).unwrap();
    let given = study::load(Path::new(&variant(
        dir.path(),
        "amplitudes_mm = [1.0, 1.0, 1.0]\nphases_deg = [0, 40, -75]",
    )))
    .unwrap();
    let run = |s: &study::Study| {
        let case = Case {
            payload: 3000.0,
            orders: s.active_orders(),
        };
        simulate_envelope(s, &case, &[]).unwrap()
    };
    let (a, b) = (run(&traced), run(&given));
    let close = |x: f64, y: f64| (x - y).abs() < 1e-9 * y.abs();
    assert!(close(a.worst.max, b.worst.max), "{} vs {}", a.worst.max, b.worst.max);
    assert!(close(a.study.max, b.study.max), "{} vs {}", a.study.max, b.study.max);
    for (x, y) in a.worst_per_order.iter().zip(&b.worst_per_order) {
        assert!(close(x.max, y.max));
    }
}

/// A trace with amplitudes as well, phases with a trace, fitted orders
/// without one, a missing file, a gap and an unknown unit: each refused,
/// naming the key or the file and what is allowed.
#[test]
fn bad_traces_are_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("trace.csv"), trace_csv(0.0)).unwrap();
    let err = |with: &str| {
        study::load(Path::new(&variant(dir.path(), with)))
            .expect_err("refused")
            .to_string()
    };
    let e = err("amplitudes_mm = [1.0]\nruntout = 1");
    assert!(e.contains("unknown field"), "{e}");
    let e = err("amplitudes_mm = [1.0]\nrunout_trace = \"trace.csv\"");
    assert!(e.contains("excitation.runout_trace") && e.contains("not both"), "{e}");
    let e = err("runout_trace = \"trace.csv\"\nphases_deg = [0]");
    assert!(e.contains("excitation.phases_deg") && e.contains("runout_trace"), "{e}");
    // The study's phases would judge one start angle (the gauge's zero).
    let traced = std::fs::read_to_string(variant(dir.path(), "runout_trace = \"trace.csv\"")).unwrap();
    let study_phases = common::edited(&traced, &[("criteria.phases", Some("study".into()))]);
    let e = study::parse(&study_phases, &dir.path().join("study.toml"))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("criteria.phases") && e.contains("start angle"), "{e}");
    let e = err("amplitudes_mm = [1.0]\nrunout_orders = 4");
    assert!(e.contains("excitation.runout_orders") && e.contains("only with"), "{e}");
    let e = err("runout_trace = \"missing.csv\"");
    assert!(e.contains("missing.csv") && e.contains("readable CSV"), "{e}");
    let e = err("runout_trace = \"trace.csv\"\nrunout_orders = 51");
    assert!(
        e.contains("excitation.runout_orders = 51") && e.contains("from 1 to 50"),
        "{e}"
    );
    // Twelve points cannot carry orders 1…3 …
    let short: String = std::iter::once("angle_deg,runout_mm\n".to_string())
        .chain((0..12).map(|i| format!("{},{}\n", 30 * i, (i as f64).sin())))
        .collect();
    std::fs::write(dir.path().join("short.csv"), short).unwrap();
    let e = err("runout_trace = \"short.csv\"");
    assert!(
        e.contains("short.csv") && e.contains("12 points") && e.contains("13 points"),
        "{e}"
    );
    // … and a gap of 61° does not resolve order 3 (at most 60°).
    let gappy: String = trace_csv(0.0)
        .lines()
        .filter(|l| {
            l.split(',')
                .next()
                .and_then(|a| a.parse::<f64>().ok())
                .is_none_or(|a| !(100.0..160.0).contains(&a))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(dir.path().join("gappy.csv"), gappy).unwrap();
    let e = err("runout_trace = \"gappy.csv\"");
    assert!(
        e.contains("gappy.csv") && e.contains("gap of 61.00°") && e.contains("60.00°"),
        "{e}"
    );
    std::fs::write(dir.path().join("units.csv"), "angle_deg,runout_inch\n0,1\n").unwrap();
    let e = err("runout_trace = \"units.csv\"");
    assert!(
        e.contains("units.csv") && e.contains("line 1 (header), column 2") && e.contains("runout_inch"),
        "{e}"
    );
}

/// The worst start angle θ₀ (docs/model.md eq. (63b)) of orders 1–3 at
/// phases 0°, 40°, −75° at 3000 kg: at least the maximum at each of 720
/// angles and within 1e-4 of their best (the grid's error, (m·Δθ)²/8 ≈
/// 9e-5); one time-stepped cycle with the phases φ_m + m·θ₀* (another code
/// path: the study-phase cycle, not the columns) reaches it within 1e-6;
/// it lies between the phases as given (θ₀ = 0) and the worst-phase bound.
#[test]
fn the_worst_start_angle_is_the_worst_of_every_start_angle() {
    let dir = tempfile::tempdir().unwrap();
    let given = study::load(Path::new(&variant(
        dir.path(),
        "amplitudes_mm = [1.0, 1.0, 1.0]\nphases_deg = [0, 40, -75]",
    )))
    .unwrap();
    let case = Case {
        payload: 3000.0,
        orders: given.active_orders(),
    };
    let n = 720;
    let sets: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            case.orders.iter().map(|o| o.phase + o.m as f64 * th).collect()
        })
        .collect();
    let env = hoist::solve::envelope::simulate_start_angle(&given, &case, &sets).unwrap();
    let sa = env.start_angle.unwrap();
    let grid = env.samples.iter().map(|p| p.max).fold(0.0, f64::max);
    eprintln!(
        "worst start angle {:.4} mm at θ₀ = {:.2}°, grid {:.4}, θ₀ = 0 {:.4}, worst phases {:.4}",
        sa.max * 1e3,
        sa.theta0_rad.to_degrees(),
        grid * 1e3,
        env.study.max * 1e3,
        env.worst.max * 1e3
    );
    // (the step search of the envelope is refined to about 1e-6 of a peak)
    assert!(
        sa.max >= grid * (1.0 - 1e-6) && sa.max - grid < 1e-4 * sa.max,
        "{} vs {grid}",
        sa.max
    );
    assert!(sa.max >= env.study.max * (1.0 - 1e-6) && sa.max <= env.worst.max * (1.0 + 1e-12));
    let shifted = Case {
        payload: 3000.0,
        orders: case
            .orders
            .iter()
            .map(|o| hoist::model::excitation::Order {
                phase: o.phase + o.m as f64 * sa.theta0_rad,
                ..*o
            })
            .collect(),
    };
    let cycle = hoist::solve::simulate_cycle(&given, &shifted, false).unwrap();
    assert!(
        (cycle.max_abs_midspan - sa.max).abs() < 1e-6 * sa.max,
        "{} vs {}",
        cycle.max_abs_midspan,
        sa.max
    );
}
