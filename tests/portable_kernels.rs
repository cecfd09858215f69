//! The AVX2 copies of the kernels against their portable path, forced by
//! `HOIST_PORTABLE=1` (src/model/matvec.rs): `hoist simulate --json` run
//! both ways.
//!
//! - The catenary's kernels (the worst-phase columns' right-hand side, the
//!   DOP853 stage sums, the exact stage's block propagator, the drifting and
//!   Magnus stages' interval advance) claim the same arithmetic in the same
//!   order in both copies: their output must be byte-identical.
//! - The span model's matrix–vector product uses fused multiply–adds on
//!   AVX2 (one rounding instead of two), so its results differ by rounding
//!   carried through the adaptive steps: within 1e-6 relative of every
//!   number (7.1e-8 seen on the bundled P19 study at rtol 1e-7), and on a
//!   processor with AVX2 and FMA not identical (which shows that the switch
//!   took effect).

mod common;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// The exit code and the JSON of one run (1 exactly when the amplitude
/// exceeds the threshold, as the reproduction study's does at 3000 kg).
fn simulate(args: &[&str], portable: bool) -> (Option<i32>, String) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_hoist"));
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["-q", "simulate", "--json"])
        .args(args);
    if portable {
        cmd.env("HOIST_PORTABLE", "1");
    } else {
        cmd.env_remove("HOIST_PORTABLE");
    }
    let out = cmd.output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    let json: Value = serde_json::from_str(&text)
        .unwrap_or_else(|e| panic!("{args:?}: {e}: {}", String::from_utf8_lossy(&out.stderr)));
    let exceeds = json["exceeds_threshold"].as_bool().expect("exceeds_threshold");
    assert_eq!(
        out.status.code(),
        Some(i32::from(exceeds)),
        "{args:?}: exit code against the verdict"
    );
    (out.status.code(), text)
}

/// The largest relative difference between the numbers of `a` and `b`
/// (same keys, same array lengths, same strings).
fn largest_difference(a: &Value, b: &Value, path: &str) -> f64 {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.keys().collect::<Vec<_>>(), y.keys().collect::<Vec<_>>(), "{path}");
            x.iter()
                .map(|(k, v)| largest_difference(v, &y[k], &format!("{path}.{k}")))
                .fold(0.0, f64::max)
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            x.iter()
                .zip(y)
                .enumerate()
                .map(|(i, (u, v))| largest_difference(u, v, &format!("{path}[{i}]")))
                .fold(0.0, f64::max)
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if x == y {
                0.0
            } else {
                (x - y).abs() / x.abs().max(y.abs())
            }
        }
        _ => {
            assert_eq!(a, b, "{path}");
            0.0
        }
    }
}

fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[test]
fn catenary_kernels_round_alike_on_both_paths() {
    let dir = tempfile::tempdir().unwrap();
    // A tail off balance (the constant-speed tension drifts, eq. (33c)) and
    // the Magnus accelerating stages (eq. (33e)).
    let drift = dir.path().join("drift.toml");
    let text = common::study_text("p16-friction-hoist.toml");
    let replace_once = |text: &str, from: &str, to: &str| {
        assert_eq!(text.matches(from).count(), 1, "{from}");
        text.replace(from, to)
    };
    let text = replace_once(
        &text,
        "tail_linear_density_kg_per_m = 10.27",
        "tail_linear_density_kg_per_m = 8.0",
    );
    let text = replace_once(&text, "rtol = 1e-8 ", "accelerating_stages = \"magnus\"\nrtol = 1e-8 ");
    std::fs::write(&drift, text).unwrap();
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    let drift = drift.to_str().unwrap();
    for args in [
        ["studies/p16-reproduction.toml", "--order", "worst", "--load-kg", "3000"],
        ["studies/p16-reproduction.toml", "--order", "2", "--load-kg", "3000"],
        [drift, "--order", "worst", "--load-kg", "3000"],
        [drift, "--order", "all", "--load-kg", "12000"],
    ] {
        let mut a: Vec<&str> = args.to_vec();
        a.extend(["--out", out]);
        let fast = simulate(&a, false);
        // The propagated stages ran (the block propagator, and for the
        // drifting study the drifting stage's advance).
        let json: Value = serde_json::from_str(&fast.1).unwrap();
        assert!(
            json["exact_intervals"].as_u64().unwrap() > 0,
            "{args:?}: no propagated interval"
        );
        assert_eq!(fast, simulate(&a, true), "{args:?}");
    }
    if !has_avx2_fma() {
        println!("no AVX2 and FMA here: both runs took the portable path");
    }
}

#[test]
fn span_kernels_agree_to_rounding() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    for args in [
        ["studies/p19-winding-hoist.toml", "--span", "vertical", "--order", "all"],
        ["studies/p19-winding-hoist.toml", "--span", "catenary", "--order", "all"],
        [
            "studies/p16-friction-hoist.toml",
            "--span",
            "vertical",
            "--load-kg",
            "3000",
        ],
    ] {
        let mut a: Vec<&str> = args.to_vec();
        a.extend(["--out", out]);
        let ((code, fast), (code_portable, portable)) = (simulate(&a, false), simulate(&a, true));
        assert_eq!(code, code_portable, "{args:?}");
        let d = largest_difference(
            &serde_json::from_str(&fast).unwrap(),
            &serde_json::from_str(&portable).unwrap(),
            "",
        );
        println!("{args:?}: largest relative difference {d:.1e}");
        assert!(d < 1e-6, "{args:?}: {d:e}");
        if has_avx2_fma() {
            assert_ne!(
                fast, portable,
                "{args:?}: HOIST_PORTABLE=1 must run the portable kernels"
            );
        }
    }
    assert!(Path::new(out).exists());
}
