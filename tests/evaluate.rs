//! `hoist evaluate` through the binary, as Dakota's fork interface calls it
//! (`hoist evaluate STUDY params.in results.out`) and with JSON files: the
//! responses equal those of the library's design evaluation, a design that
//! cannot run writes `FAIL` (exit 1), and bad parameters are errors (exit 2)
//! that name the file.

mod common;

use hoist::study::Revision;
use std::process::Command;

fn study(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("eval.toml");
    let text = common::reproduction_with(2000, "thresholds_mm = [50]\norders = [2]\n");
    std::fs::write(&path, text).unwrap();
    path
}

fn evaluate(args: &[&std::ffi::OsStr]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "evaluate"])
        .args(args)
        .output()
        .unwrap()
}

/// Dakota's parameters file: 4200 kg, 41 m; responses cost,
/// amplitude_excess_mm and a third one Dakota calls `response_fn_3`, which is
/// taken by position (the third response, amplitude_excess_mm).
fn params_text() -> String {
    std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/drivers/dakota-params-example.in"),
    )
    .unwrap()
    .replace("ASV_3:response_fn_3", "ASV_3:static_tension_side_total_excess")
}

#[test]
fn dakota_files_carry_the_library_evaluation() {
    let dir = tempfile::tempdir().unwrap();
    let s = study(dir.path());
    let params = dir.path().join("params.in");
    let results = dir.path().join("results.out");
    std::fs::write(&params, params_text()).unwrap();
    let run = evaluate(&[s.as_os_str(), params.as_os_str(), results.as_os_str()]);
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    // Without -q the terminal says the verdict of each criterion, in words.
    let loud = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .arg("evaluate")
        .args([s.as_os_str(), params.as_os_str(), results.as_os_str()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&loud.stderr);
    assert!(
        err.contains("worst catenary amplitude over the operating loads ≤")
            && err.contains("static tension of one side ≤ 900 kN")
            && err.contains("design: preload +4200 kg")
            && !err.contains("overall: "),
        "{err}"
    );
    let text = std::fs::read_to_string(&results).unwrap();
    let rows: Vec<(f64, String)> = text
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace();
            (it.next().unwrap().parse().unwrap(), it.next().unwrap().to_string())
        })
        .collect();
    let names: Vec<&str> = rows.iter().map(|r| r.1.as_str()).collect();
    assert_eq!(
        names,
        ["cost", "amplitude_excess_mm", "static_tension_side_total_excess"]
    );

    // The same design through the library.
    let st = hoist::study::load(&s).unwrap();
    let space = hoist::optimize::design::Space::from_study(&st);
    let d = hoist::optimize::design::Design {
        added_preload_kg: 4200.0,
        catenary_length_m: 41.0,
        ..space.baseline
    };
    let applied = hoist::optimize::design::apply(&st, &d).unwrap();
    let crit = applied
        .revised([
            Revision::SweepOrders(vec![2]),
            Revision::SweepAmplitudesM(vec![1e-3]),
            Revision::SweepCombined(false),
            Revision::SweepLoadsKg((0..=10).map(|i| f64::from(i) * 2000.0).collect()),
        ])
        .unwrap();
    let worst = hoist::optimize::preload::worst_case(&crit, 0.0).unwrap();
    let check = hoist::limits::check(&applied, 0.0);
    // J = 4.2 t × 1 + 2.88 m × 1
    assert!((rows[0].0 - (4.2 + 2.88)).abs() < 1e-9, "{}", rows[0].0);
    assert!((rows[1].0 - (worst - 50.0)).abs() < 1e-9, "{} vs {worst}", rows[1].0);
    let side = check.get("static_tension_side_total").unwrap();
    assert!((rows[2].0 + side.margin).abs() < 1e-9);

    // JSON with flags gives the same numbers.
    let pj = dir.path().join("p.json");
    let rj = dir.path().join("r.json");
    std::fs::write(
        &pj,
        r#"{"variables": {"added_preload_kg": 4200, "catenary_length_m": 41}}"#,
    )
    .unwrap();
    let run = evaluate(&[
        s.as_os_str(),
        "--params".as_ref(),
        pj.as_os_str(),
        "--results".as_ref(),
        rj.as_os_str(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    let j: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&rj).unwrap()).unwrap();
    assert_eq!(j["status"], "ok");
    assert_eq!(j["responses"]["amplitude_excess_mm"].as_f64().unwrap(), rows[1].0);
    assert_eq!(j["responses"]["worst_case_mm"].as_f64().unwrap(), worst);
    assert_eq!(j["feasible"], worst <= 50.0);
}

#[test]
fn a_design_that_cannot_run_fails_and_bad_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let s = study(dir.path());
    let params = dir.path().join("params.in");
    let results = dir.path().join("results.out");
    // Faster than the travel allows: not evaluated, Dakota's FAIL.
    std::fs::write(
        &params,
        "1 variables\n60 max_speed_m_per_s\n1 functions\n1 ASV_1:cost\n",
    )
    .unwrap();
    let run = evaluate(&[s.as_os_str(), params.as_os_str(), results.as_os_str()]);
    assert_eq!(run.status.code(), Some(1), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(std::fs::read_to_string(&results).unwrap().starts_with("FAIL"));
    for (text, part) in [
        (
            "1 variables\n5 preload\n1 functions\n1 ASV_1:cost\n",
            "added_preload_kg",
        ),
        (
            "1 variables\n5 added_preload_kg\n1 functions\n2 ASV_1:cost\n",
            "numerical_gradients",
        ),
        ("2 variables\n", "variable"),
    ] {
        std::fs::write(&params, text).unwrap();
        let run = evaluate(&[s.as_os_str(), params.as_os_str(), results.as_os_str()]);
        assert_eq!(run.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(
            err.contains("params.in") && err.contains(part) && !err.contains("panicked"),
            "{err}"
        );
    }
    let run = evaluate(&[s.as_os_str(), params.as_os_str()]);
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--results"));
}
