//! **Regression pins** of the bundled studies' verdicts: the status of every
//! criterion in the committed `reports/<study>/summary.json` (which
//! `tests/committed_reports.rs` checks against a fresh run). A PASS that turns
//! into FAIL (or back) fails here; a change that moves a verdict on purpose
//! updates this table and says why in its commit.
//!
//! These are pins, not validation: the expected values are the engine's own
//! earlier verdicts. What backs them physically is in docs/validation.md.

use std::path::Path;

/// (study, [(criterion, status)]) as committed.
const PINS: [(&str, &[(&str, &str)]); 4] = [
    (
        "p16-friction-hoist",
        &[
            ("amplitude", "pass"),
            ("sweep_amplitude", "pass"),
            // the vertical rope, judged since issue 32 (docs/model.md eq. (41b)): 35.57 mm
            ("vertical_amplitude", "pass"),
            ("convergence", "pass"),
            ("rope_safety_factor", "not_checked"),
            ("static_tension_side_total", "pass"),
            ("static_tension_per_rope", "pass"),
            ("static_tension_difference", "not_checked"),
            ("slip_factor_static", "pass"),
            ("slip_factor_dynamic", "pass"),
        ],
    ),
    (
        "p16-reproduction",
        &[
            ("amplitude", "pass"),
            // FAIL under the worst-phase criterion (`criteria.phases =
            // "worst"`, the default): all orders at their worst phases reach
            // 183.14 mm at 3000 kg (172.55 mm at zero phase).
            ("sweep_amplitude", "fail"),
            ("vertical_amplitude", "pass"),
            ("convergence", "pass"),
            ("rope_safety_factor", "not_checked"),
            ("static_tension_side_total", "pass"),
            ("static_tension_per_rope", "pass"),
            ("static_tension_difference", "not_checked"),
            ("slip_factor_static", "pass"),
            ("slip_factor_dynamic", "pass"),
        ],
    ),
    (
        "p16-site-inputs",
        &[
            ("amplitude", "pass"),
            ("sweep_amplitude", "pass"),
            ("vertical_amplitude", "pass"),
            ("convergence", "pass"),
            // the worst stop over the shaft at 1.5 m/s², then 10 s standing
            ("emergency_stop", "pass"),
            // at 1.5 m/s²; 2.5 m/s² would slip (0.967 < 1.25)
            ("slip_factor_braking", "pass"),
            ("rope_safety_factor", "not_checked"),
            ("static_tension_side_total", "pass"),
            ("static_tension_difference", "not_checked"),
            ("slip_factor_static", "pass"),
            ("slip_factor_dynamic", "pass"),
        ],
    ),
    (
        "p19-winding-hoist",
        &[
            ("catenary_amplitude", "pass"),
            ("vertical_amplitude", "pass"),
            ("convergence", "pass"),
            ("rope_safety_factor", "not_checked"),
            ("static_tension", "not_checked"),
            ("static_tension_difference", "not_checked"),
        ],
    ),
];

#[test]
fn bundled_study_verdicts_are_pinned() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports");
    for (study, pins) in PINS {
        let path = root.join(study).join("summary.json");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())))
                .unwrap();
        let got: Vec<(String, String)> = summary["verdicts"]
            .as_array()
            .unwrap_or_else(|| panic!("{}: no verdicts", path.display()))
            .iter()
            .map(|v| {
                (
                    v["criterion"].as_str().unwrap().to_string(),
                    v["status"].as_str().unwrap().to_string(),
                )
            })
            .collect();
        let want: Vec<(String, String)> = pins.iter().map(|(c, s)| (c.to_string(), s.to_string())).collect();
        assert_eq!(got, want, "{study}: the verdicts moved; update the pin only on purpose");
        let outcome = if want.iter().any(|(_, s)| s == "fail") {
            "criterion_fails"
        } else {
            "pass"
        };
        assert_eq!(summary["outcome"], outcome, "{study}");
    }
}
