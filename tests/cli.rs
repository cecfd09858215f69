//! The real binary end to end: `simulate --json`, `check`, `run` (default
//! study and a study built to fail), exit codes.

mod common;

use std::process::Command;

fn hoist() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hoist"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// A payload outside the study's range runs, with a warning that names
/// the range and its key; one inside gives none.
#[test]
fn simulate_warns_for_a_payload_outside_the_range() {
    let dir = tempfile::tempdir().unwrap();
    let run = |load: &str| {
        let out = hoist()
            .args([
                "simulate",
                "studies/p16-reproduction.toml",
                "-q",
                "--json",
                "--order",
                "2",
            ])
            .args(["--load-kg", load, "--out"])
            .arg(dir.path())
            .output()
            .unwrap();
        assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let outside = run("50000");
    assert!(
        outside.contains("warning: --load-kg: the payload 50000 kg is outside the study's payload range 0–20000 kg (conveyance.payload_range_kg"),
        "{outside}"
    );
    assert!(!run("20000").contains("warning"));
}

#[test]
fn simulate_json_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = hoist()
        .args([
            "simulate",
            "studies/p16-reproduction.toml",
            "--load-kg",
            "3000",
            "--order",
            "2",
            "--amplitude-mm",
            "1",
            "--json",
            "--out",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    let num = |k: &str| j[k].as_f64().unwrap_or_else(|| panic!("{k} missing in {stdout}"));
    // Independent closed forms: tension law (8b) (M_c + M_l)/4 · g at constant
    // speed; f1 = (c² − V²)/(2cL); eq. (30) top tension at t = 0⁺.
    let rho = 7.706;
    let c2 = (39_500.0 + 3000.0) / 4.0 * 9.8 / rho;
    let f1 = (c2 - 9.31f64.powi(2)) / (2.0 * c2.sqrt() * 43.88);
    assert!((num("catenary_f1_hz_constant_speed") - f1).abs() < 1e-9, "{f1}");
    let top = ((39_500.0 + 3000.0) / 4.0 + 0.75 * 10.27 * 14.0 + rho * 699.0) * (9.8 + 0.7) / 1e3;
    assert!((num("max_tension_kn") - top).abs() < 1e-6, "{top}");
    let amp = num("max_abs_midspan_mm");
    assert!(amp > 50.0 && amp < 400.0, "near the order-2 resonance: {amp}");
    assert_eq!(j["exceeds_threshold"].as_bool().unwrap(), amp > 175.0);
    assert_eq!(out.status.code().unwrap() == 1, amp > 175.0);
    let t = num("time_of_max_s");
    assert!((0.0..=86.0).contains(&t));
    assert!(num("rhs_calls") > num("steps") && num("steps") > 100.0);
    // The history CSV: header with units and one row per 0.01 s.
    let csv = std::fs::read_to_string(dir.path().join("history_load3000kg_order2.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,midspan_mm,excitation_mm,speed_m_per_s,tension_kn,catenary_tension_kn"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 8601);
    let max_row = rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
    assert!(
        max_row <= amp * (1.0 + 1e-9) && max_row > 0.98 * amp,
        "sampled {max_row} vs tracked {amp}"
    );
    assert!(rows.iter().all(|r| r[2].abs() <= 1.0 + 1e-9));
}

#[test]
fn check_json_has_published_numbers() {
    let out = hoist()
        .args(["check", "studies/p16-friction-hoist.toml", "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!((j["travel_m"].as_f64().unwrap() - 676.837).abs() < 1e-3);
    let full = j["static_tensions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["payload_kg"] == 20000.0)
        .unwrap();
    assert!((full["max_rope_tension_kn"].as_f64().unwrap() - 213.88).abs() < 0.02);
    let w: Vec<f64> = j["orders"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["frequency_rad_per_s"].as_f64().unwrap())
        .collect();
    for (got, want) in w.iter().zip([4.1378, 8.2756, 12.4133]) {
        assert!((got - want).abs() < 1e-4);
    }
}

/// `hoist check --orders-at` prints the order-sensitivity table (and puts
/// it in the JSON as a list of tables naming their spans: a drum winder's
/// two); a negative
/// payload is refused with the option named.
#[test]
fn check_prints_the_order_sensitivity_table() {
    let out = hoist()
        .args([
            "check",
            "studies/p16-friction-hoist.toml",
            "--json",
            "--orders-at",
            "20000",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let table = &j["order_sensitivity"][0];
    assert_eq!(table["span"], "catenary");
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 24);
    assert_eq!(table["load_kg"], 20000.0);
    assert!(rows.iter().all(|r| r["gain_mm_per_mm"].as_f64().unwrap() > 0.0));
    let tir = table["tir"].as_array().unwrap();
    assert!(tir.iter().any(|r| r["orders"] == 24) && tir.iter().all(|r| r["tir_mm"].as_f64().is_some_and(|x| x > 0.0)));
    let out = hoist()
        .args(["check", "studies/p16-friction-hoist.toml", "--orders-at=-5"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("order-sensitivity") && err.contains("a payload ≥ 0 kg"),
        "{err}"
    );
    // the small drum winder, orders 1…3: one table per span
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("winder.toml");
    let text = common::small_winder_text(&[("[excitation]\n", "[excitation]\nsensitivity_orders = 3\n")]);
    std::fs::write(&path, text).unwrap();
    let out = hoist()
        .args(["check", "--json", "--orders-at", "2000"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let tables = j["order_sensitivity"].as_array().unwrap();
    let spans: Vec<&str> = tables.iter().map(|t| t["span"].as_str().unwrap()).collect();
    assert_eq!(spans, ["catenary", "vertical rope"]);
    assert!(tables.iter().all(|t| t["rows"].as_array().unwrap().len() == 3));
}

#[test]
fn run_default_study_writes_a_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = hoist().args(["-q", "run", "--out"]).arg(dir.path()).output().unwrap();
    let code = out.status.code().unwrap();
    assert!(code == 0 || code == 1, "{}", String::from_utf8_lossy(&out.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["study"], "p16-reproduction");
    let above = summary["cases_above_threshold"].as_u64().unwrap();
    assert!(above == 0 || code == 1);
    assert_eq!(
        code == 1,
        summary["outcome"] == "criterion_fails",
        "{}",
        summary["verdicts"]
    );
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.contains("## Summary") && report.contains("conveyance_and_payload"));
    let cases = std::fs::read_to_string(dir.path().join("cases.csv")).unwrap();
    // 5 loads × (3 orders at their worst phases + all at the study's + worst)
    assert_eq!(cases.lines().count(), 1 + 25);
    // The report carries the same worst amplitude as the JSON.
    let worst = summary["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["max_abs_midspan_mm"].as_f64().unwrap())
        .fold(0.0, f64::max);
    assert!(report.contains(&format!("worst {worst:.2} mm (")), "{worst}");
    // The Robustness section: at the governing load the worst phases are
    // never below the study's phases and carry the sweep verdict's value.
    let cell = |row: &str| -> f64 {
        let line = report
            .lines()
            .find(|l| l.starts_with(row))
            .unwrap_or_else(|| panic!("no row {row:?}"));
        line.split('|').nth(2).unwrap().trim().parse().unwrap()
    };
    assert!(report.contains("## Robustness"));
    let nominal = cell("| all orders, the study's phases (nominal) |");
    let worst_phase = cell("| all orders, their worst phases (eq. (52)) |");
    assert!(worst_phase >= nominal, "{worst_phase} < {nominal}");
    let sweep = summary["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["criterion"] == "sweep_amplitude")
        .unwrap()["value"]
        .as_f64()
        .unwrap();
    assert!((worst_phase - sweep).abs() < 0.006, "{worst_phase} vs {sweep}");
}

#[test]
fn run_exits_1_when_the_threshold_is_exceeded() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("strict.toml");
    // The study without its [sweep] section: `run` then simulates the analysis loads only.
    let full = common::study_text("p16-friction-hoist.toml");
    let text = full[..full.find("\n[sweep]").unwrap()]
        .replace("name = \"p16-friction-hoist\"", "name = \"strict\"")
        .replace("amplitude_threshold_mm = 175", "amplitude_threshold_mm = 0.5")
        .replace("loads_kg = [0, 2500, 5000, 10000, 20000]", "loads_kg = [20000]")
        .replace("amplitudes_mm = [1.0, 1.0, 1.0]", "amplitudes_mm = [0, 1.0]");
    std::fs::write(&path, text).unwrap();
    let out = common::hoist_run(&path, &dir.path().join("r"));
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let report = std::fs::read_to_string(dir.path().join("r/report.md")).unwrap();
    assert!(report.contains("**✘ FAIL**"));
    // and passes with the real threshold
    let relaxed = std::fs::read_to_string(&path)
        .unwrap()
        .replace("amplitude_threshold_mm = 0.5", "amplitude_threshold_mm = 175");
    std::fs::write(&path, relaxed).unwrap();
    let out = common::hoist_run(&path, &dir.path().join("r"));
    assert_eq!(out.status.code(), Some(0));
}

/// The rope-tension verdicts of the report: a permitted static tension
/// below the side total fails the run (exit 1) with the criterion named,
/// and a safety-factor rule from the table is marked UNVERIFIED.
#[test]
fn run_reports_tension_verdicts_and_rule_provenance() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tension.toml");
    let full = common::study_text("p16-friction-hoist.toml");
    let base = full[..full.find("\n[sweep]").unwrap()]
        .replace("name = \"p16-friction-hoist\"", "name = \"tension\"")
        .replace("loads_kg = [0, 2500, 5000, 10000, 20000]", "loads_kg = [20000]");
    let strict = base.replace(
        "permitted_static_tension_n = 900e3",
        "permitted_static_tension_n = 500e3\nrope_minimum_breaking_force_n = 1.6e6\nsafety_factor_rule = \"cn-friction-material\"",
    );
    assert!(strict.contains("500e3"));
    std::fs::write(&path, &strict).unwrap();
    let out = common::hoist_run(&path, &dir.path().join("r"));
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let report = std::fs::read_to_string(dir.path().join("r/report.md")).unwrap();
    // 4 × 199.62 kN = 798.48 kN on one side > 500 kN; one rope's 199.62 kN < 500 kN
    assert!(
        report.contains("| static tension of one side ≤ 500 kN | **✘ FAIL** |"),
        "{report}"
    );
    assert!(
        report.contains("| static tension per rope ≤ 500 kN | **✔ PASS** |"),
        "{report}"
    );
    // The factor the rules define: 1.6 MN / 199.62 kN static = 8.015 ≥ 7.2 − 0.0005·699 = 6.85
    // (the dynamic factor 1.6 MN / 213.88 kN = 7.48 is shown beside it).
    assert!(
        report.contains("| rope safety factor ≥ 6.851 | **✔ PASS** |"),
        "{report}"
    );
    assert!(
        report.contains("1600 kN / 199.62 kN") && report.contains("= 7.481)"),
        "{report}"
    );
    assert!(report.contains("UNVERIFIED") && report.contains("cn-friction-material"));
    assert!(report.contains("| static tension difference | ○ NOT CHECKED |"));
    // With the published 900 kN it passes.
    std::fs::write(&path, strict.replace("500e3", "900e3")).unwrap();
    let out = common::hoist_run(&path, &dir.path().join("r"));
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

/// `hoist check` lists the warnings of a valid study, and `--strict` turns
/// them into an error (exit 2) that names them.
#[test]
fn check_warns_and_strict_refuses() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("warn.toml");
    let text = common::study_text("p16-friction-hoist.toml")
        .replace("modes = 48 ", "modes = 10 ")
        .replace("amplitude_threshold_mm = 175", "amplitude_threshold_mm = 200");
    std::fs::write(&path, text).unwrap();
    let run = |strict: bool| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"));
        c.arg("check");
        if strict {
            c.arg("--strict");
        }
        c.arg(&path).output().unwrap()
    };
    let out = run(false);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("valid, with 2 warnings"), "{text}");
    assert!(text.contains("warning: vertical.modes = 10 is below the 48"), "{text}");
    assert!(text.contains("above half the rope spacing (175 mm)"), "{text}");
    let out = run(true);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--strict") && err.contains("vertical.modes = 10"), "{err}");
    // the bundled friction study has none
    let clean = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["check", "--strict"])
        .arg(common::study_path("p16-friction-hoist.toml"))
        .output()
        .unwrap();
    assert_eq!(
        clean.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&clean.stdout)
    );
}

/// A sweep order the study's wobble does not excite is named by a warning
/// (the sweep would run it at its own amplitudes); the study is valid.
#[test]
fn a_sweep_order_without_an_amplitude_is_named() {
    let s = common::study_with(
        "p16-friction-hoist.toml",
        &[("sweep.orders", Some(vec![1, 2, 4].into()))],
    );
    let w = hoist::study::warnings::warnings(&s);
    assert!(
        w.iter()
            .any(|w| w.starts_with("sweep.orders lists 4 without an amplitude in excitation.amplitudes_mm")),
        "{w:?}"
    );
    let all = common::study_with("p16-friction-hoist.toml", &[]);
    assert!(
        !hoist::study::warnings::warnings(&all)
            .iter()
            .any(|w| w.starts_with("sweep.orders"))
    );
}

/// Without `--out`, `hoist simulate` writes under `hoist-out/<study>/` of
/// the working directory, not into a report folder; it ends with its
/// verdict on stderr.
#[test]
fn simulate_defaults_to_hoist_out_and_prints_its_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .current_dir(dir.path())
        .arg("simulate")
        .arg(common::study_path("p16-reproduction.toml"))
        .args(["--load-kg", "3000", "--order", "2"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(
        dir.path()
            .join("hoist-out/p16-reproduction/history_load3000kg_order2.csv")
            .is_file()
    );
    assert!(!dir.path().join("reports").exists());
    assert!(
        stderr.contains("PASS  catenary midpoint amplitude ≤ 175 mm"),
        "{stderr}"
    );
    assert!(stderr.contains("overall: PASS"), "{stderr}");
}

/// Keys with no effect for the study's hoist kind are named by a warning
/// with the reason (an error under `--strict`): the catenary slope and the
/// tolerance-curve amplitudes on a friction hoist, the friction-hoist keys
/// of `[sweep]` on a drum winder.
#[test]
fn keys_with_no_effect_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let check = |text: &str, strict: bool| {
        let path = dir.path().join("inert.toml");
        std::fs::write(&path, text).unwrap();
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"));
        c.arg("check");
        if strict {
            c.arg("--strict");
        }
        c.arg(&path).output().unwrap()
    };
    let friction = common::study_text("p16-friction-hoist.toml")
        .replacen("[catenary]\n", "[catenary]\nangle_deg = 10\n", 1)
        .replacen("[criteria]\n", "[criteria]\ntolerance_curve_amplitudes_mm = [2]\n", 1);
    let out = check(&friction, false);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("catenary.angle_deg has no effect on a friction hoist"),
        "{text}"
    );
    assert!(
        text.contains("criteria.tolerance_curve_amplitudes_mm has no effect on a friction hoist"),
        "{text}"
    );
    let out = check(&friction, true);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("catenary.angle_deg"));
    // a drum winder's sweep takes its loads; its friction-hoist keys are named
    let winder = format!(
        "{}\n[sweep]\nload_step_kg = 1000\norders = [2]\nfrequency_points = 50\n",
        common::study_text("p19-winding-hoist.toml")
    );
    let out = check(&winder, false);
    let text = String::from_utf8_lossy(&out.stdout);
    for key in ["sweep.orders", "sweep.frequency_points"] {
        assert!(
            text.contains(&format!("{key} has no effect on a drum winder")),
            "{text}"
        );
    }
    assert!(!text.contains("sweep.load_step_kg has no effect"), "{text}");
    // the catenary's bending stiffness and stiffness-proportional damping
    // are built for the friction hoist only
    let winder = common::study_text("p19-winding-hoist.toml").replacen(
        "[model]\n",
        "[model]\nbending_stiffness_n_m2 = 2e4\nstiffness_damping_s = 1e-4\n",
        1,
    );
    let out = check(&winder, false);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    for key in ["model.bending_stiffness_n_m2", "model.stiffness_damping_s"] {
        assert!(
            text.contains(&format!("{key} has no effect on a drum winder")),
            "{text}"
        );
    }
    // a source without EI says nothing on a friction hoist
    let friction = common::study_text("p16-friction-hoist.toml").replacen(
        "[model]\n",
        "[model]\nbending_stiffness_source = \"datasheet\"\n",
        1,
    );
    let out = check(&friction, false);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("model.bending_stiffness_source has no effect without model.bending_stiffness_n_m2 > 0"),
        "{text}"
    );
    // a tail-rope length without tail ropes, and the rope spacing left to
    // its default, are named with the value used
    let winder = common::study_text("p19-winding-hoist.toml")
        .replacen("initial_tail_rope_length_m = 0", "initial_tail_rope_length_m = 5", 1)
        .replacen("rope_spacing_mm = 5000", "# no spacing", 1);
    let out = check(&winder, false);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("cycle.initial_tail_rope_length_m = 5 has no effect with hoist.tail_ropes = 0"),
        "{text}"
    );
    assert!(
        text.contains("criteria.rope_spacing_mm is not given: the default d = 350 mm is used"),
        "{text}"
    );
    assert_eq!(check(&winder, true).status.code(), Some(2));
}
