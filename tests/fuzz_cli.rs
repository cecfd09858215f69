//! Property test of command-line values: random values
//! for the numeric and enumerated options of `simulate`, `optimize` and
//! `evaluate` never panic. Every run exits 0, 1 or 2; a usage error (2)
//! names the option or the file and says what is allowed. The number of
//! cases is bounded (each case starts the binary).

mod common;

use proptest::prelude::*;
use std::process::Command;

/// Values a person or a script might pass by mistake.
fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-inf".to_string()),
        Just("-0".to_string()),
        Just("1e400".to_string()),
        Just("".to_string()),
        Just("abc".to_string()),
        Just("all".to_string()),
        Just("0".to_string()),
        (-1e6..1e6f64).prop_map(|x| format!("{x}")),
        (0..60u32).prop_map(|x| x.to_string()),
        (-5.0..40_000.0f64).prop_map(|x| format!("{x:.1}")),
    ]
}

#[derive(Debug, Clone)]
enum Call {
    Simulate(Vec<(&'static str, String)>),
    Optimize(Vec<(&'static str, String)>),
    Evaluate(String),
}

fn call() -> impl Strategy<Value = Call> {
    let sim_opts = prop::sample::subsequence(
        vec!["--load-kg", "--amplitude-mm", "--order", "--direction", "--span"],
        1..4,
    );
    let opt_opts = prop::sample::subsequence(
        vec![
            "--threshold-mm",
            "--max-tolerance-mm",
            "--min-tolerance-mm",
            "--preload-to-kg",
            "--preload-step-kg",
            "--order",
        ],
        1..3,
    );
    prop_oneof![
        (sim_opts, prop::collection::vec(value(), 4)).prop_map(|(o, v)| Call::Simulate(o.into_iter().zip(v).collect())),
        (opt_opts, prop::collection::vec(value(), 3)).prop_map(|(o, v)| Call::Optimize(o.into_iter().zip(v).collect())),
        (value(), value(), 0..3usize).prop_map(|(a, b, k)| {
            let name = ["added_preload_kg", "catenary_length_m", "max_speed_m_per_s"][k];
            Call::Evaluate(format!(
                "{{\"variables\": {{\"{name}\": {a}}}, \"responses\": [\"{b}\"]}}"
            ))
        }),
    ]
}

fn small_study(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("small.toml");
    let text = common::reproduction_with(10000, "thresholds_mm = [50]\norders = [2]\n");
    std::fs::write(&path, text).unwrap();
    path
}

/// Whether the `error:` line of `err` names one of `names` (an option or a
/// file) and says what is allowed, in a format the binary prints: the
/// engine's `OPTION = VALUE: ALLOWED` and `FILE: FIELD = VALUE: ALLOWED`
/// (`hoist::Error::Usage`, `Invalid`; the option may stand in the field or
/// the value), `FILE: MESSAGE` (`Parse`: the JSON or TOML parser's message),
/// or clap's `invalid value 'VALUE' for 'OPTION <…>'` with the parser's
/// reason after `: ` or a `[possible values: …]` list, and `a value is
/// required for 'OPTION <…>'`.
fn names_and_explains(err: &str, names: &[&str]) -> bool {
    let Some(line) = err.lines().find_map(|l| l.strip_prefix("error: ")) else {
        return false;
    };
    let required = line.starts_with("a value is required for '");
    let clap = required || line.starts_with("invalid value '");
    names.iter().any(|&name| {
        let Some(at) = line.find(name) else {
            return false;
        };
        let after = &line[at + name.len()..];
        if clap {
            let reason = after.split_once("': ").is_some_and(|(_, why)| !why.trim().is_empty());
            line.contains(&format!("'{name} <")) && (reason || required || err.contains("[possible values: "))
        } else if name.ends_with(".toml") || name.ends_with(".json") {
            after.split_once(": ").is_some_and(|(_, why)| !why.trim().is_empty())
        } else {
            line.split_once(" = ")
                .and_then(|(_, rest)| rest.split_once(": "))
                .is_some_and(|(_, allowed)| !allowed.trim().is_empty())
        }
    })
}

proptest! {
    #![proptest_config(common::fuzz_config(40, "tests/regressions/fuzz_cli.txt"))]

    #[test]
    fn command_line_values_never_panic(c in call()) {
        let dir = tempfile::tempdir().unwrap();
        let study = small_study(dir.path());
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_hoist"));
        cmd.arg("-q");
        let named: Vec<String> = match &c {
            Call::Simulate(opts) => {
                cmd.arg("simulate").arg(&study).arg("--out").arg(dir.path().join("h.csv"));
                for (o, v) in opts {
                    cmd.arg(format!("{o}={v}"));
                }
                opts.iter().map(|o| o.0.to_string()).collect()
            }
            Call::Optimize(opts) => {
                cmd.arg("optimize").arg(&study).arg("--out").arg(dir.path().join("o"));
                for (o, v) in opts {
                    cmd.arg(format!("{o}={v}"));
                }
                // bound the preload scan so a valid case stays quick
                if !opts.iter().any(|o| o.0 == "--preload-step-kg") {
                    cmd.arg("--preload-step-kg=10000");
                }
                opts.iter().map(|o| o.0.to_string()).collect()
            }
            Call::Evaluate(json) => {
                let p = dir.path().join("p.json");
                std::fs::write(&p, json).unwrap();
                cmd.arg("evaluate").arg(&study).arg(&p).arg(dir.path().join("r.json"));
                vec!["p.json".into()]
            }
        };
        let out = cmd.output().unwrap();
        let code = out.status.code();
        let err = String::from_utf8_lossy(&out.stderr);
        if std::env::var_os("HOIST_FUZZ_TRACE").is_some() {
            eprintln!("exit {code:?}: {}", err.lines().next().unwrap_or(""));
        }
        prop_assert!(matches!(code, Some(0..=2)), "{c:?}: exit {code:?}: {err}");
        prop_assert!(!err.contains("panicked"), "{c:?}: {err}");
        if code == Some(2) {
            let mut names: Vec<&str> = named.iter().map(String::as_str).collect();
            names.push("small.toml");
            prop_assert!(
                names_and_explains(&err, &names),
                "{c:?}: the error must name the option or file and say what is allowed: {err}"
            );
        }
    }
}
