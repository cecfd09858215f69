//! Two studies of hoists the papers never described, written from the docs
//! as a new user would (`tests/studies/`): a deep six-rope Koepe hoist with
//! a 0.5 mm wobble on orders 1–4 and its cycle given as travel, speed and
//! acceleration, and a single-rope drum winder with a 12 t payload. Each
//! runs end to end through `hoist run`; the verdicts are pinned, and so is
//! what they must judge: the Koepe hoist's load sweep at the study's own
//! 0.5 mm (not NOT CHECKED), the winder's full payload and its load sweep.

mod common;

use std::path::Path;

/// `hoist run` of a test study into a scratch folder: the summary.
fn run(name: &str) -> serde_json::Value {
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/studies/{name}.toml"));
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("own-studies").join(name);
    let _ = std::fs::remove_dir_all(&out);
    let run = common::hoist_run(&study, &out);
    common::assert_run_exit(&run, &out);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // a user's report carries none of the papers' wording
    for paper in ["P16", "P19", "Yaoqiao", "as printed in the papers"] {
        assert!(!md.contains(paper), "{name}: the report mentions {paper}");
    }
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// The verdict `criterion` of a summary: (status, value).
fn verdict(summary: &serde_json::Value, criterion: &str) -> (String, f64) {
    let v = summary["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["criterion"] == criterion)
        .unwrap_or_else(|| panic!("no {criterion} verdict"));
    (
        v["status"].as_str().unwrap().to_string(),
        v["value"].as_f64().unwrap_or(f64::NAN),
    )
}

/// The pinned values below were those of this engine revision when the
/// studies were written (regression pins, 1e-4 relative).
fn pinned(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= 1e-4 * want,
        "{what}: {got} against the pinned {want}"
    );
}

#[test]
fn a_deep_six_rope_koepe_hoist() {
    let s = run("deep-koepe");
    assert_eq!(s["outcome"], "pass");
    // The sweep judges the study's 0.5 mm (its default amplitude) and finds
    // the peak the two analysis loads (0 and 25 000 kg) miss.
    let (status, sweep) = verdict(&s, "sweep_amplitude");
    assert_eq!(status, "pass");
    pinned("sweep peak [mm]", sweep, 105.854558);
    let (status, loads) = verdict(&s, "amplitude");
    assert_eq!(status, "pass");
    assert!(loads < 0.5 * sweep, "{loads} vs {sweep}");
    assert!(
        s["convergence_case"]["case"].as_str().unwrap().contains("8000 kg"),
        "{}",
        s["convergence_case"]
    );
    // its 1330 m vertical ropes are judged too, at every analysis load
    let (status, vertical) = verdict(&s, "vertical_amplitude");
    assert_eq!(status, "pass");
    pinned("vertical rope [mm]", vertical, 21.274395);
    let (status, factor) = verdict(&s, "rope_safety_factor");
    assert_eq!(status, "pass");
    pinned("safety factor", factor, 8.576327);
}

#[test]
fn a_single_drum_winder_with_a_payload() {
    let s = run("single-drum");
    assert_eq!(s["outcome"], "pass");
    assert_eq!(s["governing_load_kg"], 12000.0);
    assert_eq!(s["analysis_loads"].as_array().unwrap().len(), 8);
    let (status, catenary) = verdict(&s, "catenary_amplitude");
    assert_eq!(status, "pass");
    pinned("catenary [mm]", catenary, 97.907218);
    let (status, vertical) = verdict(&s, "vertical_amplitude");
    assert_eq!(status, "pass");
    pinned("vertical rope [mm]", vertical, 36.588051);
    // judged at the full payload, where both spans are largest
    let full = |span: &str| {
        s["analysis_loads"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["span"] == span)
            .max_by(|a, b| a["max_mm"].as_f64().unwrap().total_cmp(&b["max_mm"].as_f64().unwrap()))
            .unwrap()["load_kg"]
            .clone()
    };
    assert_eq!(full("catenary"), 12000.0);
    assert_eq!(full("vertical"), 12000.0);
    // the load sweep is the governing criterion: every load of its grid,
    // both spans, both directions; it finds the vertical rope's peak that
    // the two analysis loads miss
    let (status, sweep) = verdict(&s, "sweep_amplitude");
    assert_eq!(status, "pass");
    let maxima = s["load_sweep"]["maxima"].as_array().unwrap();
    assert_eq!(maxima.len(), 13 * 4);
    let top = maxima.iter().map(|m| m["max_mm"].as_f64().unwrap()).fold(0.0, f64::max);
    assert!((sweep - top).abs() <= 1e-9 * top);
    assert!(sweep >= catenary * (1.0 - 1e-9), "{sweep} vs {catenary}");
    let vertical_sweep = maxima
        .iter()
        .filter(|m| m["span"] == "vertical")
        .map(|m| m["max_mm"].as_f64().unwrap())
        .fold(0.0, f64::max);
    pinned("vertical rope over the sweep [mm]", vertical_sweep, 44.740351);
    assert!(vertical_sweep > 1.1 * vertical, "{vertical_sweep} vs {vertical}");
}
