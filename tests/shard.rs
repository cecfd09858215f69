//! Sharded sweeps: N shards run as separate processes and merged equal the
//! unsharded run bit for bit; a merge with a missing shard lists what is
//! missing and writes nothing.

mod common;

use std::path::Path;
use std::process::Command;

fn hoist(args: &[&str], paths: &[&Path]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hoist"));
    c.arg("-q").args(args);
    for p in paths {
        c.arg(p);
    }
    c.output().unwrap()
}

#[test]
fn three_shards_merge_to_the_unsharded_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let study = d.join("shards.toml");
    let text = common::study_text("p16-friction-hoist.toml")
        .replace("name = \"p16-friction-hoist\"", "name = \"shards\"")
        .replace("load_step_kg = 50", "load_step_kg = 1500")
        .replace("frequency_points = 300", "frequency_points = 4")
        .replace("phase_samples = 8 ", "phase_samples = 2 ")
        .replace("phase_seed = 2026 ", "phase_seed = 11 ")
        // the uncertainty bands shard with the sweep (one task numbering)
        .replace(
            "\n[design]",
            "\n[uncertainty]\nsamples = 3\nload_step_kg = 10000\nmax_speed_m_per_s = { distribution = \"uniform\", min = 9.0, max = 9.5 }\n\n[design]",
        );
    assert!(text.contains("phase_samples = 2") && text.contains("[uncertainty]"));
    std::fs::write(&study, text).unwrap();

    // three shard processes, each in its own folder
    let children: Vec<_> = (0..3)
        .map(|i| {
            Command::new(env!("CARGO_BIN_EXE_hoist"))
                .args(["-q", "sweep"])
                .arg(&study)
                .args(["--shard", &i.to_string(), "--of", "3", "--threads", "1", "--out"])
                .arg(d.join(format!("s{i}")))
                .spawn()
                .unwrap()
        })
        .collect();
    for mut c in children {
        assert!(c.wait().unwrap().success());
    }
    for i in 0..3 {
        assert!(d.join(format!("s{i}/load_sweep.shard-{i}-of-3.jsonl")).is_file());
        assert!(
            !d.join(format!("s{i}/load_sweep.csv")).exists(),
            "a shard writes only its results"
        );
    }

    // a merge that lacks shard 2 fails and names the missing tasks
    let out = hoist(
        &["merge"],
        &[
            &study,
            &d.join("s0"),
            &d.join("s1"),
            Path::new("--out"),
            &d.join("partial"),
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("tasks are missing") && err.contains("kg, order"), "{err}");
    assert!(!d.join("partial/load_sweep.csv").exists());

    // the full merge and an unsharded run
    let merged = hoist(
        &["merge", "--no-charts"],
        &[
            &study,
            &d.join("s0"),
            &d.join("s1"),
            &d.join("s2"),
            Path::new("--out"),
            &d.join("m"),
        ],
    );
    common::assert_sweep_exit(&merged, &d.join("m"));
    let whole = hoist(&["sweep", "--no-charts"], &[&study, Path::new("--out"), &d.join("u")]);
    common::assert_sweep_exit(&whole, &d.join("u"));
    assert_eq!(
        merged.status.code(),
        whole.status.code(),
        "merged and unsharded verdicts"
    );
    for f in [
        "load_sweep.csv",
        "load_sweep.json",
        "crossings.csv",
        "amplitude_frequency.csv",
        "uncertainty_bands.csv",
        "uncertainty_cases.csv",
        "uncertainty.json",
    ] {
        let same = std::fs::read(d.join("m").join(f)).unwrap() == std::fs::read(d.join("u").join(f)).unwrap();
        assert!(same, "{f} differs between merged and unsharded");
    }
}

#[test]
fn bad_shard_numbers_are_usage_errors() {
    let study = common::study_path("p16-reproduction.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = hoist(&["sweep", "--shard", "3", "--of", "3", "--out"], &[dir.path(), &study]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("0 ≤ shard < of"));
}
