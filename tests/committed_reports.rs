//! The committed reports under `reports/` are what the engine computes now.
//! Each bundled study is run again through the real binary into a temporary
//! folder (`hoist -q run studies/<study>.toml --out <tmp>/<study>`, from the
//! package root, as the README's regeneration command does without `--out`).
//! Then every file of the committed folder is compared with the fresh run:
//!
//! - **File set**: the committed folder and the fresh folder hold the same
//!   file names. A file the fresh run writes that is not committed fails, and
//!   so does the reverse. In a git checkout of this package, the folder on
//!   disk must also be exactly what git tracks under `reports/<study>/`.
//! - **JSON** (every `*.json`): parsed and compared recursively. Keys must
//!   match exactly and arrays must have the same length. Numbers agree to
//!   [`RTOL`] and strings agree as text with their numbers to [`RTOL`]. The
//!   keys of [`MASKED_KEYS`] (wall times, dates, the source revision and the
//!   machine's thread count) are compared by JSON kind only. `command` is
//!   compared after the fresh run's `--out <tmp>` is removed.
//! - **CSV** (every `*.csv`): the header row must be identical. Every row of
//!   both files must have as many cells as the header, and the row counts
//!   must be equal. Numeric cells agree to [`RTOL`] and text cells exactly.
//! - **`report.md`**: same line count. Each line is masked ([`mask_line`]:
//!   the `generated` date, the source revision, the `--out` of the command,
//!   the wall times of the sweep, the uncertainty bands and the drum-winder
//!   search) and then compared as text with its numbers to [`RTOL`].
//! - **`recommended.toml`** (the recommended design as a study file): like
//!   `report.md`, line by line with its numbers to [`RTOL`].
//! - **`report.html`**: in both folders it must be, byte for byte, the
//!   engine's rendering (`hoist::report::html::render`) of that folder's
//!   `report.md` with that folder's SVG charts inline. `report.md` and the
//!   SVGs are compared with the fresh run, so the HTML is too.
//! - **SVG**: parsed (roxmltree). The same elements must come in the same
//!   order with the same attributes. Text content is compared like
//!   `report.md` lines. Geometry attributes (coordinates, sizes, `points`,
//!   `d`, `transform`) agree to [`PIXEL`], because plotters rounds positions
//!   to whole pixels. Other attributes agree like text.
//! - **PNG**: presence (the file set), a PNG signature, and the same width
//!   and height. The pixels are not compared: the SVG twin of every PNG is.
//!
//! Any other kind of file in a report folder fails until this test learns to
//! compare it.
//!
//! Regenerate with the README's command after a change that moves the
//! reports, and say why in the commit. This is the slowest test of the suite
//! (every bundled study end to end, with its sweep and design searches; one
//! `hoist run` per study, and the three tests run in parallel).

#[path = "committed_reports/compare.rs"]
mod compare;

use compare::*;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

fn check(study: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let committed = root.join("reports").join(study);
    let committed_files = listing(&committed);
    for f in ["manifest.json", "summary.json", "report.md", "report.html"] {
        assert!(
            committed_files.contains(f),
            "{}: no {f}; regenerate with the README's command",
            committed.display()
        );
    }

    let dir = tempfile::tempdir().unwrap();
    let fresh = dir.path().join(study);
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .current_dir(root)
        .args(["-q", "run", &format!("studies/{study}.toml"), "--out"])
        .arg(&fresh)
        .output()
        .unwrap();
    // The exit code follows the run's outcome: 1 exactly when a verdict of
    // the fresh summary fails (and its outcome says so), else 0.
    let summary: Value = serde_json::from_str(&std::fs::read_to_string(fresh.join("summary.json")).unwrap_or_else(
        |e| {
            panic!(
                "{study}: no fresh summary.json ({e}): {}",
                String::from_utf8_lossy(&run.stderr)
            )
        },
    ))
    .unwrap();
    let fails = summary["verdicts"]
        .as_array()
        .expect("summary.json lists its verdicts")
        .iter()
        .any(|v| v["status"] == "fail");
    assert_eq!(
        summary["outcome"],
        if fails { "criterion_fails" } else { "pass" },
        "{study}: the outcome of summary.json disagrees with its verdicts"
    );
    assert_eq!(
        run.status.code(),
        Some(i32::from(fails)),
        "{study}: exit code against the outcome ({}): {}",
        summary["outcome"],
        String::from_utf8_lossy(&run.stderr)
    );
    let fresh_files = listing(&fresh);
    let out = fresh.display().to_string();

    let mut report = Report::default();
    let mut set = Sink::default();
    for f in committed_files.difference(&fresh_files) {
        set.push(format!("{f} is committed but the fresh run does not write it"));
    }
    for f in fresh_files.difference(&committed_files) {
        set.push(format!("{f} is written by the fresh run but not committed"));
    }
    match git_tracked(root, study) {
        Some(tracked) => {
            for f in committed_files.difference(&tracked) {
                set.push(format!(
                    "{f} is in the folder but not tracked by git (git add it, or delete it)"
                ));
            }
            for f in tracked.difference(&committed_files) {
                set.push(format!("{f} is tracked by git but missing from the folder"));
            }
        }
        None => {
            eprintln!("{study}: not a git checkout of the package; the folder on disk stands for the committed files")
        }
    }
    report.add(&format!("reports/{study}/"), set);
    for name in committed_files.intersection(&fresh_files) {
        report.add(name, compare_file(name, &committed, &fresh, &out));
    }

    let shown = report.lines.len().min(SHOWN);
    assert!(
        report.total == 0,
        "{study}: the committed report differs from a fresh run: {} differences in {} files (regenerate with the README's command if the change is intended; masked: JSON keys {MASKED_KEYS:?} by kind only, and in report.md the generated date, the source revision, the --out of the command and the wall times). First {shown} lines, committed vs fresh:\n{}",
        report.total,
        report.files,
        report.lines[..shown].join("\n")
    );
}

#[test]
fn p16_friction_hoist_report_is_current() {
    check("p16-friction-hoist");
}

#[test]
fn p16_reproduction_report_is_current() {
    check("p16-reproduction");
}

#[test]
fn p16_site_inputs_report_is_current() {
    check("p16-site-inputs");
}

#[test]
fn p19_winding_hoist_report_is_current() {
    check("p19-winding-hoist");
}

/// Every bundled study has a committed report and a test above, and every
/// report folder belongs to a bundled study.
#[test]
fn every_bundled_study_report_is_checked() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let studies: BTreeSet<String> = std::fs::read_dir(root.join("studies"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    let reports: BTreeSet<String> = listing(&root.join("reports"))
        .into_iter()
        .filter_map(|f| f.strip_suffix('/').map(str::to_string))
        .collect();
    let checked: BTreeSet<String> = STUDIES.iter().map(|s| s.to_string()).collect();
    assert_eq!(studies, checked, "bundled studies vs the studies this test runs");
    assert_eq!(reports, checked, "folders under reports/ vs the studies this test runs");
}

/// The comparison itself: masks, tolerances, and changed column counts.
#[test]
fn the_comparison_catches_what_it_should() {
    let out = "/tmp/x/p";
    // Masking of report.md lines.
    assert_eq!(
        mask_line("| engine | hoist 0.1.0, source revision `6e5cc597c98c+modified` |", out),
        "| engine | hoist 0.1.0, source revision `<revision>` |"
    );
    assert_eq!(
        mask_line("| generated | 2026-12-21T16:36:13Z |", out),
        "| generated | <time> |"
    );
    assert_eq!(
        mask_line("| command | `hoist -q run studies/a.toml --out /tmp/x/p` |", out),
        "| command | `hoist -q run studies/a.toml` |"
    );
    assert_eq!(
        mask_line("amplitudes 1, 2 mm (39065 rows, 11.7 s). Files", out),
        "amplitudes 1, 2 mm (39065 rows, <wall time> s). Files"
    );
    assert_eq!(
        mask_line("bounds (41 cases, 21.4 s).", out),
        "bounds (41 cases, <wall time> s)."
    );
    assert_eq!(
        mask_line("catenary (224 span runs in 12 s).", out),
        "catenary (224 span runs in <wall time> s)."
    );
    // Simulated times are not masked.
    assert_eq!(
        mask_line("worst 20.43 mm (t = 77.73 s)", out),
        "worst 20.43 mm (t = 77.73 s)"
    );
    // Numbers within RTOL, text exact, hashes and names as text.
    assert!(same_text("worst 20.430000001 mm", "worst 20.43 mm", close));
    assert!(!same_text("worst 20.44 mm", "worst 20.43 mm", close));
    assert!(!same_text("worst 20.43 mm", "worst 20.43 m", close));
    assert!(!same_text("`6e5cc597c98c`", "`6e5cc597c98d`", close));
    assert!(!same_text("rtol 1e-8", "rtol 1e-7", close));
    assert!(same_text(
        "points=\"81,38 81,245 \"",
        "points=\"82,38 81,246 \"",
        close_px
    ));
    // CSV: a changed column count fails even where the header agrees.
    let mut d = Sink::default();
    compare_csv("a,b\n1,2\n", "a,b\n1,2,3\n", &mut d);
    assert_eq!(d.count, 1, "{:?}", d.shown);
    let mut d = Sink::default();
    compare_csv("a,b\n1,2\n", "a,b,c\n1,2,3\n", &mut d);
    assert_eq!(d.count, 1, "{:?}", d.shown);
    let mut d = Sink::default();
    compare_csv("a,b\n1,x\n3,4\n", "a,b\n1.0000000001,x\n3,4\n", &mut d);
    assert_eq!(d.count, 0, "{:?}", d.shown);
    // JSON: masked keys by kind, other keys exact, numbers within RTOL.
    let a: Value =
        serde_json::json!({"wall_s": 1.0, "steps": [{"wall_s": 2.0}], "x": 1.0, "command": "hoist -q run s.toml"});
    let b: Value = serde_json::json!({"wall_s": 9.0, "steps": [{"wall_s": 3.0}], "x": 1.0 + 1e-12, "command": "hoist -q run s.toml --out /tmp/x/p"});
    let mut d = Sink::default();
    compare_json("", &a, &b, out, &mut d);
    assert_eq!(d.count, 0, "{:?}", d.shown);
    let c: Value = serde_json::json!({"wall_s": null, "steps": [], "y": 1.0, "command": "hoist run s.toml"});
    let mut d = Sink::default();
    compare_json("", &a, &c, out, &mut d);
    // wall_s kind, steps length, x missing, y extra, command.
    assert_eq!(d.count, 5, "{:?}", d.shown);
}
