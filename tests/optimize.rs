//! `hoist optimize`: the tolerance specification end to end through the
//! binary on a coarse P16 load grid; the solved tolerances respect the
//! bounds, the linear bound Σ g_m B_m ≤ threshold holds at every load of the
//! written gains, and the combined-excitation confirmation stays under the
//! threshold. Bad values are usage errors (exit 2).

mod common;

use std::process::Command;

fn quick(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("quick.toml");
    let text = common::study_text("p16-reproduction.toml").replace("load_step_kg = 50", "load_step_kg = 500");
    std::fs::write(&path, text).unwrap();
    path
}

/// `hoist -q optimize STUDY ARGS --out OUT`: must exit 0; returns optimization.json.
fn optimize_ok(study: &std::path::Path, args: &[&str], out: &std::path::Path) -> serde_json::Value {
    let run = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "optimize"])
        .arg(study)
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("optimization.json")).unwrap()).unwrap()
}

#[test]
fn tolerances_are_solved_bounded_and_confirmed() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick(dir.path());
    let out = dir.path().join("out");
    let j = optimize_ok(
        &study,
        &[
            "--threshold-mm",
            "175",
            "--threshold-mm",
            "50",
            "--max-tolerance-mm",
            "5",
        ],
        &out,
    );
    let gains: Vec<Vec<f64>> = std::fs::read_to_string(out.join("tolerance_gains.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(gains.len(), 41);
    let mut previous: Option<Vec<f64>> = None;
    for r in j["results"].as_array().unwrap() {
        assert_eq!(r["status"], "solved");
        let thr = r["threshold_mm"].as_f64().unwrap();
        let b: Vec<f64> = r["tolerances_mm"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["tolerance_mm"].as_f64().unwrap())
            .collect();
        assert!(b.iter().all(|&x| (0.01 - 1e-9..=5.0 + 1e-6).contains(&x)), "{b:?}");
        for g in &gains {
            let s: f64 = g.iter().zip(&b).map(|(a, x)| a * x).sum();
            assert!(s <= thr * (1.0 + 1e-5), "{s} > {thr}");
        }
        assert!(!r["binding_loads_kg"].as_array().unwrap().is_empty());
        for c in r["confirmation"].as_array().unwrap() {
            assert_eq!(c["within_threshold"], true, "{c}");
        }
        // A lower threshold never allows larger tolerances.
        if let Some(p) = &previous {
            assert!(b.iter().zip(p).all(|(x, y)| x <= &(y * (1.0 + 1e-6))), "{b:?} vs {p:?}");
        }
        previous = Some(b);
    }
}

#[test]
fn bad_values_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick(dir.path());
    for args in [
        vec!["--threshold-mm", "-3"],
        vec!["--threshold-mm", "0"],
        vec!["--max-tolerance-mm", "0.001", "--min-tolerance-mm", "0.01"],
    ] {
        let run = Command::new(env!("CARGO_BIN_EXE_hoist"))
            .args(["-q", "optimize"])
            .arg(&study)
            .args(&args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains("--") && !err.contains("panicked"), "{err}");
    }
}

/// The preload search through the binary: order 2 of the P16 reproduction
/// at 1 mm under a 50 mm threshold needs added preload; the answer passes
/// (by its own evaluation), the coarse point before it fails, and the
/// rope tension grows with the preload.
#[test]
fn preload_search_brackets_and_refines() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("quick.toml");
    let text = common::study_text("p16-reproduction.toml").replace("load_step_kg = 50", "load_step_kg = 2000");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("out");
    let j = optimize_ok(
        &path,
        &[
            "--threshold-mm",
            "50",
            "--order",
            "2",
            "--preload-to-kg",
            "10000",
            "--preload-step-kg",
            "2000",
            "--preload-tol-kg",
            "50",
        ],
        &out,
    );
    let p = &j["preload"][0];
    assert_eq!(p["status"], "converged", "{p}");
    let preload = p["added_preload_kg"].as_f64().unwrap();
    assert!(preload > 0.0 && preload <= 10_000.0, "{preload}");
    assert!(p["worst_case_mm"].as_f64().unwrap() <= 50.0);
    let curve: Vec<(f64, f64)> = p["curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c[0].as_f64().unwrap(), c[1].as_f64().unwrap()))
        .collect();
    let before = curve
        .iter()
        .rfind(|c| c.0 < preload && (c.0 / 2000.0).fract() == 0.0)
        .unwrap();
    assert!(before.1 > 50.0, "coarse point before the answer must fail: {before:?}");
    assert!(preload - before.0 <= 2000.0);
    assert!(p["max_rope_tension_kn_after"].as_f64().unwrap() > p["max_rope_tension_kn_before"].as_f64().unwrap());
    assert!(out.join("preload_curve_50mm.csv").is_file());
}
