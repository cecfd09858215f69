//! A killed sweep resumes: re-running it takes the finished tasks from the
//! journal, computes the rest, and ends with exactly the files of an
//! uninterrupted run; nothing lost, nothing duplicated.

mod common;

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn sweep(study: &std::path::Path, out: &std::path::Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hoist"));
    c.args(["-q", "sweep"])
        .arg(study)
        .arg("--no-charts")
        .arg("--out")
        .arg(out);
    c
}

#[test]
fn killed_sweep_resumes_to_identical_results() {
    let dir = tempfile::tempdir().unwrap();
    let study = dir.path().join("resume.toml");
    let text = common::study_text("p16-reproduction.toml")
        .replace("name = \"p16-reproduction\"", "name = \"resume\"")
        .replace("load_step_kg = 50", "load_step_kg = 100")
        .replace("frequency_points = 300", "frequency_points = 4");
    std::fs::write(&study, text).unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let journal = a.join(hoist::sweep::journal::JOURNAL);

    // 1. start, wait for ≥ 100 finished tasks, kill
    let mut child = sweep(&study, &a)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    loop {
        // Complete lines only: a line being written when the run is killed
        // is dropped on resuming.
        let lines = std::fs::read_to_string(&journal)
            .map(|t| t.matches('\n').count())
            .unwrap_or(0);
        if lines >= 100 {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "the sweep wrote no journal");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the sweep ended before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(journal.is_file());
    assert!(
        !a.join("load_sweep.csv").exists(),
        "a killed sweep must not leave final files"
    );

    // 2. resume to completion; 3. an uninterrupted run; each exits as the
    // verdict of its sweep_summary.json says
    for out in [&a, &b] {
        let run = sweep(&study, out).output().unwrap();
        common::assert_sweep_exit(&run, out);
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("sweep_summary.json")).unwrap()).unwrap();
    assert!(
        summary["tasks_resumed_from_journal"].as_u64().unwrap() >= 100,
        "{summary}"
    );
    for f in ["load_sweep.csv", "load_sweep.json"] {
        let same = std::fs::read(a.join(f)).unwrap() == std::fs::read(b.join(f)).unwrap();
        assert!(same, "{f} differs after resuming");
    }
    assert!(!journal.exists(), "the journal is removed once the sweep is complete");
    let csv = std::fs::read_to_string(a.join("load_sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 301 * 5 * 5);
}

#[test]
fn a_truncated_journal_line_is_dropped() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("j.jsonl");
    std::fs::write(&path, "{\"id\":\"abc\",\"rows\":[]}\n{\"id\":\"def\",\"ro").unwrap();
    let j = hoist::sweep::journal::Journal::open(&path, b"study").unwrap();
    assert_eq!(j.finished_count(), 1);
    assert!(j.finished("abc").is_some());
    j.record("ghi", &[]).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.lines().count(), 2, "{text}");
    assert!(text.ends_with('\n'));
}
