//! Sweeps: parallel = sequential bit for bit, linear amplitude scaling,
//! failed cases recorded, resonance-map crossings where the time domain
//! peaks, amplitude–frequency curves, and the `hoist sweep` files.

mod common;

use hoist::model::excitation::Order;
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Revision, Study};
use hoist::sweep::frequency::{self, Window};
use hoist::sweep::{Silent, load, resonance};
use std::process::Command;

fn small(name: &str) -> Study {
    study::load(&common::study_path(name))
        .unwrap()
        .revised([
            Revision::SweepLoadsKg((0..=10).map(|i| 3000.0 * i as f64).collect()),
            Revision::SweepAmplitudesM(vec![1e-3, 4e-3]),
        ])
        .unwrap()
}

#[test]
fn parallel_equals_sequential_bit_for_bit() {
    for name in ["p16-reproduction.toml", "p16-friction-hoist.toml"] {
        let s = small(name);
        let par = load::run(&s, true, &Silent);
        let seq = load::run(&s, false, &Silent);
        // 3 orders, all together, the worst phases and (physical study) 8
        // random-phase samples.
        assert_eq!(par.len(), 11 * (5 + s.sweep.phase_samples as usize) * 2);
        assert_eq!(
            par.iter().filter(|r| r.order.starts_with("all#")).count() > 0,
            s.sweep.phase_samples > 0
        );
        for (a, b) in par.iter().zip(&seq) {
            assert_eq!(a.load_kg.to_bits(), b.load_kg.to_bits());
            assert_eq!(a.order, b.order);
            assert_eq!(
                a.max_abs_midspan_mm.map(f64::to_bits),
                b.max_abs_midspan_mm.map(f64::to_bits),
                "{a:?} vs {b:?}"
            );
            assert_eq!(a.time_of_max_s.map(f64::to_bits), b.time_of_max_s.map(f64::to_bits));
            assert_eq!(a.phases_deg, b.phases_deg);
        }
    }
}

#[test]
fn rows_are_in_grid_order_and_scale_linearly() {
    let s = small("p16-friction-hoist.toml");
    let rows = load::run(&s, true, &Silent);
    let mut k = 0;
    let mut labels: Vec<String> = ["1", "2", "3", "all", "worst"].map(String::from).to_vec();
    labels.extend((1..=s.sweep.phase_samples).map(|k| format!("all#{k}")));
    for &l in &s.sweep.loads {
        for o in &labels {
            for a in [1.0, 4.0] {
                assert_eq!(
                    (rows[k].load_kg, rows[k].order.as_str(), rows[k].amplitude_mm),
                    (l, o.as_str(), a)
                );
                k += 1;
            }
        }
    }
    // The 4 mm row (scaled, at its worst phase) against a direct 4 mm
    // simulation at the phase the row reports.
    let r = rows
        .iter()
        .find(|r| r.load_kg == 6000.0 && r.order == "2" && r.amplitude_mm == 4.0)
        .unwrap();
    let phase = r.phases_deg.parse::<f64>().unwrap().to_radians();
    let direct = simulate_cycle(
        &s,
        &Case {
            payload: 6000.0,
            orders: vec![Order {
                m: 2,
                amplitude: 4e-3,
                phase,
            }],
        },
        false,
    )
    .unwrap();
    let scaled = r.max_abs_midspan_mm.unwrap();
    assert!(
        (scaled - direct.max_abs_midspan * 1e3).abs() < 1e-4 * scaled,
        "{scaled} vs {}",
        direct.max_abs_midspan * 1e3
    );
}

#[test]
fn infeasible_case_is_recorded_and_the_sweep_completes() {
    // At 80 m/s the lightest payloads drop the catenary wave speed below
    // the rope speed while decelerating; the heavy ones do not.
    let text = common::fast_hoist_text();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fast.toml");
    std::fs::write(&path, text).unwrap();
    let s = study::load(&path)
        .unwrap()
        .revised([
            Revision::SweepLoadsKg(vec![0.0, 20_000.0]),
            Revision::SweepAmplitudesM(vec![1e-3]),
        ])
        .unwrap();
    let rows = load::run(&s, true, &Silent);
    assert_eq!(rows.len(), 2 * 5);
    for r in &rows {
        if r.load_kg == 0.0 {
            assert!(
                r.status.starts_with("infeasible") && r.status.contains("wave speed"),
                "{}",
                r.status
            );
            assert!(r.max_abs_midspan_mm.is_none());
        } else {
            assert_eq!(r.status, "ok");
            assert!(r.max_abs_midspan_mm.unwrap().is_finite());
        }
    }
}

/// A synthetic hoist with a long constant-speed stage: the time-domain
/// peak of the order-2 sweep sits at the map's order-2/mode-1 crossing.
#[test]
fn crossing_agrees_with_time_domain_peak() {
    let s = common::study_with(
        "p16-reproduction.toml",
        &[
            ("cycle.stage_durations_s", Some(vec![13.3, 200.0, 13.3].into())),
            ("cycle.acceleration_m_per_s2", None),
            ("cycle.initial_vertical_rope_length_m", Some(2500.0.into())),
        ],
    )
    .revised([
        Revision::SweepLoadsKg((0..=100).map(|i| 1500.0 + 30.0 * i as f64).collect()),
        Revision::SweepOrders(vec![2]),
        Revision::SweepAmplitudesM(vec![1e-3]),
        Revision::SweepCombined(false),
    ])
    .unwrap();
    assert_eq!(s.profile.durations(), [13.3, 200.0, 13.3]);
    let map = resonance::map(&s);
    let crossing = map
        .crossings
        .iter()
        .find(|c| c.axis == "load" && c.order == 2 && c.mode == 1)
        .expect("order 2 meets f1");
    let rows = load::run(&s, true, &Silent);
    let peak = rows
        .iter()
        .max_by(|a, b| a.max_abs_midspan_mm.unwrap().total_cmp(&b.max_abs_midspan_mm.unwrap()))
        .unwrap();
    assert!(
        (peak.load_kg - crossing.value).abs() <= 60.0,
        "peak at {} kg, crossing at {} kg",
        peak.load_kg,
        crossing.value
    );
    assert!(crossing.band.0 < crossing.value && crossing.value < crossing.band.1);
}

/// Speed crossings solve n(c² − v²)/(2cL) = m v/(2πR) exactly.
#[test]
fn speed_crossings_satisfy_their_equation() {
    let s = study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    let map = resonance::map(&s);
    let (c2, _) = frequency::operating_point(&s, map.speed_map_load_kg);
    let speed: Vec<_> = map.crossings.iter().filter(|c| c.axis == "speed").collect();
    assert!(!speed.is_empty());
    for c in speed {
        let fnat = hoist::model::catenary::moving_string_frequency(c.mode, c2, c.value, s.catenary_length);
        let fexc = f64::from(c.order) * c.value / (2.0 * std::f64::consts::PI * s.sheave_radius);
        assert!((fnat - fexc).abs() < 1e-9 * fnat, "{c:?}");
    }
}

#[test]
fn amplitude_frequency_agrees_with_closed_form_away_from_resonance() {
    let s = study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    // Light damping and a long hold remove the start-up transient.
    let window = Window {
        dwell: 300.0,
        start: 250.0,
        damping_ratio: 0.02,
    };
    let omegas = [3.0, 5.0, 11.0, 13.0];
    let pts = frequency::curve(&s, 0.0, 1e-3, &omegas, window, true, &Silent);
    for p in &pts {
        let td = p.time_domain_mm.unwrap();
        assert!((td - p.closed_form_mm).abs() < 0.02 * p.closed_form_mm, "{p:?}");
    }
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

#[test]
fn hoist_sweep_writes_csv_json_and_charts() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("quick.toml");
    let text = common::study_text("p16-reproduction.toml")
        .replace("name = \"p16-reproduction\"", "name = \"quick\"")
        .replace("load_step_kg = 50", "load_step_kg = 10000")
        .replace("frequency_points = 300", "frequency_points = 12");
    std::fs::write(&study, text).unwrap();
    let out = dir.path().join("out");
    let status = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "sweep"])
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    // the exit code follows the verdict written in sweep_summary.json
    common::assert_sweep_exit(&status, &out);
    let csv = std::fs::read_to_string(out.join("load_sweep.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "load_kg,order,amplitude_mm,max_abs_midspan_mm,time_of_max_s,f1_min_hz,f1_max_hz,max_tension_kn,status,phases_deg,tension_factor"
    );
    assert_eq!(lines.count(), 4 * 5 * 5);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("load_sweep.json")).unwrap()).unwrap();
    assert_eq!(json.as_array().unwrap().len(), 100);
    for stem in [
        "load_sweep_order1",
        "load_sweep_order2",
        "load_sweep_order3",
        "load_sweep_orderall",
        "amplitude_frequency",
        "resonance_map",
        "motion_profile",
        "excitation",
        "midspan_full_load",
        "midspan_no_load",
    ] {
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert!(
            doc.descendants()
                .filter(|n| n.has_tag_name("polyline") || n.has_tag_name("path"))
                .count()
                > 0,
            "{stem}: no lines"
        );
        assert!(svg.contains("<text"), "{stem}: no text");
        let png = std::fs::read(out.join(format!("{stem}.png"))).unwrap();
        let (w, h) = png_size(&png);
        assert_eq!(w, 1000, "{stem}");
        assert!(h >= 300, "{stem}");
        assert!(png.len() > 5_000, "{stem}: {} bytes", png.len());
    }
}

/// rtol 1e-6 is enough for the sweep's maxima: against rtol 1e-8 they
/// agree within 1e-4 relative over the load range, orders 1–3.
#[test]
fn loose_tolerance_sweep_agrees_with_the_default() {
    let s = study::load(&common::study_path("p16-reproduction.toml"))
        .unwrap()
        .revised([
            Revision::SweepLoadsKg((0..=12).map(|i| 2500.0 * i as f64).collect()),
            Revision::SweepAmplitudesM(vec![1e-3]),
            Revision::SweepCombined(false),
        ])
        .unwrap();
    let tight = load::run(&s, true, &Silent);
    let loose = load::run(&s.revised([Revision::Rtol(1e-6)]).unwrap(), true, &Silent);
    for (a, b) in tight.iter().zip(&loose) {
        let (x, y) = (a.max_abs_midspan_mm.unwrap(), b.max_abs_midspan_mm.unwrap());
        assert!(
            (x - y).abs() < 1e-4 * x,
            "{} kg order {}: {x} vs {y}",
            a.load_kg,
            a.order
        );
    }
}
