//! `hoist run` reports: a self-contained HTML with every chart inline, the
//! same numbers in Markdown, HTML and JSON, a manifest that identifies the
//! study, and committed reports that are current.

#[path = "common/browser.rs"]
mod browser;
mod common;

use std::path::{Path, PathBuf};

/// A fresh output folder under the test target's scratch space, kept after
/// the test so its browser screenshot can be looked at.
fn kept_out(name: &str) -> PathBuf {
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report").join(name);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    out
}

fn quick_study(dir: &Path) -> std::path::PathBuf {
    let path = dir.join("quick.toml");
    let text = common::study_text("p16-reproduction.toml")
        .replace("name = \"p16-reproduction\"", "name = \"quick\"")
        .replace("load_step_kg = 50", "load_step_kg = 10000")
        .replace("frequency_points = 300", "frequency_points = 12")
        .replace("preload_step_kg = 1000", "preload_step_kg = 5000")
        .replace("preload_tolerance_kg = 10 ", "preload_tolerance_kg = 500 ")
        .replace("load_step_kg = 200 ", "load_step_kg = 10000 ")
        .replace("contour_points = 9 ", "contour_points = 3 ")
        .replace("max_evaluations = 80 ", "max_evaluations = 8 ");
    assert!(text.contains("contour_points = 3"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn html_is_self_contained_and_carries_the_json_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick_study(dir.path());
    let out = kept_out("quick");
    let run = common::hoist_run(&study, &out);
    // the exit code follows the verdicts written in summary.json
    common::assert_run_exit(&run, &out);

    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let doc = scraper::Html::parse_document(&html);
    assert!(doc.errors.is_empty(), "HTML parse errors: {:?}", doc.errors);
    let sel = |s: &str| scraper::Selector::parse(s).unwrap();
    // every chart of the Markdown is an inline SVG in the HTML; nothing is fetched
    let charts = md.matches("![").count();
    assert!(charts >= 10, "{charts} charts");
    assert_eq!(doc.select(&sel("figure > svg")).count(), charts);
    assert_eq!(doc.select(&sel("img, link, script")).count(), 0);
    assert!(doc.select(&sel("[src]")).next().is_none());
    // links: DOIs, and the data files the report names, which exist
    let mut linked = 0;
    for a in doc.select(&sel("a[href]")) {
        let href = a.value().attr("href").unwrap();
        if !href.starts_with("https://doi.org/") {
            assert!(out.join(href).is_file(), "link to a missing file: {href}");
            linked += 1;
        }
    }
    assert!(linked >= 3, "{linked} data files linked");
    assert!(md.contains("[`cases.csv`](cases.csv)"), "report.md links its files");
    assert_eq!(doc.select(&sel("style")).count(), 1);
    assert!(doc.select(&sel("table")).count() >= 5);

    // the per-case amplitudes of summary.json appear in both renderings
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let text: String = doc.root_element().text().collect();
    for case in summary["cases"].as_array().unwrap() {
        let v = format!("{:.2}", case["max_abs_midspan_mm"].as_f64().unwrap());
        assert!(md.contains(&v), "report.md lacks {v}");
        assert!(text.contains(&v), "report.html lacks {v}");
    }

    // the manifest names the study by its hash
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let hash = hoist::report::manifest::sha256_hex(&std::fs::read(&study).unwrap());
    assert_eq!(manifest["study_sha256"], hash.as_str());
    assert!(manifest["steps"].as_array().unwrap().len() >= 4);
    assert!(manifest["finished_utc"].as_str().unwrap() >= manifest["started_utc"].as_str().unwrap());

    // and a real browser renders it: no errors, every chart visible (skipped,
    // with a message, only when no Chromium is found and HOIST_REQUIRE_BROWSER
    // is not 1)
    match browser::check_report(&out, charts) {
        Ok(browser::Checked::Rendered | browser::Checked::Skipped) => {}
        Err(e) => panic!("browser check of {}: {e}", out.display()),
    }
}

#[test]
fn rerun_overwrites_and_keeps_unrelated_files() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::study_text("p16-friction-hoist.toml");
    let text = text[..text.find("\n[sweep]").unwrap()]
        .replace("loads_kg = [0, 2500, 5000, 10000, 20000]", "loads_kg = [20000]");
    let study = dir.path().join("small.toml");
    std::fs::write(&study, text).unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    for _ in 0..2 {
        let run = common::hoist_run(&study, &out);
        assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    }
    assert_eq!(std::fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

/// The committed reports under reports/ were made from the current
/// bundled studies (regenerate: see README).
#[test]
fn committed_reports_are_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for entry in std::fs::read_dir(root.join("studies")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let study = hoist::study::load(&path).unwrap();
        let dir = root.join("reports").join(&study.name);
        let manifest: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("manifest.json"))
                .unwrap_or_else(|_| panic!("{}: no manifest; regenerate the reports", dir.display())),
        )
        .unwrap();
        let hash = hoist::report::manifest::sha256_hex(&std::fs::read(&path).unwrap());
        assert_eq!(
            manifest["study_sha256"],
            hash.as_str(),
            "{} changed since its report was made; regenerate",
            path.display()
        );
        for f in ["report.md", "report.html", "summary.json", "cases.csv"] {
            assert!(dir.join(f).is_file(), "{}/{f} missing", dir.display());
        }
    }
}

/// The P19 drum-winder study end to end through the real binary: every
/// chart inline, the JSON totals in the Markdown and HTML, exit code 0
/// (both spans under the 125 mm threshold, converged).
#[test]
fn drum_winder_report_end_to_end() {
    let out = kept_out("p19");
    let run = common::hoist_run(&common::study_path("p19-winding-hoist.toml"), &out);
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let doc = scraper::Html::parse_document(&html);
    assert!(doc.errors.is_empty(), "HTML parse errors: {:?}", doc.errors);
    let sel = |s: &str| scraper::Selector::parse(s).unwrap();
    let charts = md.matches("![").count();
    // The motion profile, 8 charts of the spans, one design contour per
    // search that runs (B = 4 and 6 mm; the design passes as it stands at
    // B = 3 mm and is not searched).
    assert_eq!(charts, 1 + 8 + 2);
    assert!(out.join("motion_profile.svg").is_file());
    assert_eq!(doc.select(&sel("figure > svg")).count(), charts);
    assert_eq!(doc.select(&sel("img, link, script")).count(), 0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let text: String = doc.root_element().text().collect();
    let results = summary["results"].as_array().unwrap();
    assert_eq!(results.len(), 8);
    for r in results {
        let v = format!("{:.2}", r["combined_max_mm"].as_f64().unwrap());
        assert!(md.contains(&v), "report.md lacks {v}");
        assert!(text.contains(&v), "report.html lacks {v}");
        let sum = r["sum_of_orders_max_mm"].as_f64().unwrap();
        let all = r["combined_max_mm"].as_f64().unwrap();
        assert!((sum / all - 1.0).abs() < 0.03, "{r}");
    }
    assert_eq!(summary["converged"], true);
    // The design answer: one search per wobble amplitude, and the admissible
    // tolerance at the current design on the governing criterion (the worst
    // phase): equal to the smallest admissible B of the analysis's span
    // envelopes (the design's own runs are at 1 mm on the largest order),
    // and below the study-phase value of the order sets (the summed
    // single-order histories), which is not a bound for every phase.
    let opt: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimization.json")).unwrap()).unwrap();
    let w = &opt["drum_winder_design"];
    assert_eq!(w["searches"].as_array().unwrap().len(), 3);
    assert_eq!(summary["phases"], "worst");
    // The design states the criterion it searches on.
    assert_eq!(w["phases"], "worst");
    assert!(
        w["problem"].as_str().unwrap().contains("any wobble phases"),
        "{}",
        w["problem"]
    );
    let threshold = summary["amplitude_threshold_mm"].as_f64().unwrap();
    let from_envelopes = summary["worst_phase"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| threshold / r["equal_gain"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let from_sets = results[..4]
        .iter()
        .map(|r| r["admissible_b_mm_threshold"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let adm = w["admissible_tolerance_mm"].as_f64().unwrap();
    assert!((adm / from_envelopes - 1.0).abs() < 1e-6, "{adm} vs {from_envelopes}");
    assert!(adm < from_sets, "{adm} vs the study-phase {from_sets}");
    assert!(md.contains("| recommended design change |") && md.contains("\n## Design\n"));
    for tag in ["_B3mm", "_B4mm", "_B6mm"] {
        assert!(out.join(format!("design_history{tag}.csv")).is_file(), "{tag}");
    }
    // Per-order tolerances for any phase: Σ g_m B_m ≤ limit in every
    // direction, equal in a binding one, and the report carries them.
    let any = summary["any_phase_tolerances"].as_array().unwrap();
    assert_eq!(any.len(), 2);
    for a in any {
        assert_eq!(a["status"], "solved", "{a}");
        let limit = a["limit_mm"].as_f64().unwrap();
        let b: Vec<f64> = a["tolerances_mm"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let mut tightest: f64 = 0.0;
        for g in a["gains_mm_per_mm_by_direction"].as_array().unwrap() {
            let total: f64 = g
                .as_array()
                .unwrap()
                .iter()
                .zip(&b)
                .map(|(g, b)| g.as_f64().unwrap() * b)
                .sum();
            assert!(total <= limit * (1.0 + 1e-6), "{a}");
            tightest = tightest.max(total);
        }
        assert!(tightest > limit * (1.0 - 1e-4), "a direction binds: {a}");
        // mm to 0.01 rounded down; a tolerance at the search's 10 mm bound is marked.
        let row = b
            .iter()
            .map(|&x| {
                // Admissible values are printed rounded down.
                let t = hoist::output::floor_text(x, 2);
                if x >= 10.0 * (1.0 - 1e-4) {
                    format!("{t} (upper bound)")
                } else {
                    t
                }
            })
            .collect::<Vec<_>>()
            .join(" / ");
        assert!(md.contains(&row), "report.md lacks {row}");
    }
    for f in [
        "orders_vertical_lowering.csv",
        "tolerance_catenary_lifting.csv",
        "cases.csv",
        "manifest.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let tol = std::fs::read_to_string(out.join("tolerance_vertical_lifting.csv")).unwrap();
    let header = tol.lines().next().unwrap();
    for b in ["3", "4", "6", "7"] {
        assert!(header.contains(&format!("total_mm_b{b}mm")), "{header}");
        assert!(
            header.contains(&format!("proportion_half_spacing_percent_b{b}mm")),
            "{header}"
        );
        assert!(
            header.contains(&format!("proportion_spacing_percent_b{b}mm")),
            "{header}"
        );
    }
    match browser::check_report(&out, charts) {
        Ok(browser::Checked::Rendered | browser::Checked::Skipped) => {}
        Err(e) => panic!("browser check of {}: {e}", out.display()),
    }
}

/// Study text is data: a description, a published note, a remedy and a
/// reference carrying scripts, event handlers, `javascript:` links, an
/// image of a file outside the report and Markdown markup reach report.md
/// escaped and report.html as plain text; the HTML runs nothing and links
/// nowhere but http(s) and its own files, under a Content-Security-Policy.
#[test]
fn hostile_study_text_is_inert() {
    let dir = tempfile::tempdir().unwrap();
    let path = quick_study(dir.path());
    let hostile = "# Heading\n| a | b |\n**bold** <script>alert(1)</script><img src=x onerror=alert(2)> [click](javascript:alert(3)) ![x](../../etc/passwd) 1. item &amp; `code`";
    let text = std::fs::read_to_string(&path).unwrap();
    let start = text.find("description = \"\"\"").unwrap();
    let end = start + text[start..].find("\"\"\"\n").unwrap() + 4;
    let end = end + text[end..].find("\"\"\"").unwrap() + 3;
    let mut text = format!("{}description = {hostile:?}{}", &text[..start], &text[end..]);
    for (from, to) in [
        (
            "note = \"ρ and ρ_t",
            "note = \"</td><script>alert(5)</script> | [x](javascript:alert(6)) ρ and ρ_t",
        ),
        ("citation = \"J. Yao", "citation = \"<svg onload=alert(7)> J. Yao"),
        (
            "doi = \"10.1155/2016/8598749\"",
            "doi = \"10.1155/x)(javascript:alert(8)\"",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        text = text.replacen(from, to, 1);
    }
    std::fs::write(&path, &text).unwrap();
    let out = kept_out("hostile");
    let run = common::hoist_run(&path, &out);
    common::assert_run_exit(&run, &out);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    // report.md: the description is one escaped paragraph
    assert!(
        md.contains("\\# Heading \\| a \\| b \\| \\*\\*bold\\*\\* \\<script\\>"),
        "{md}"
    );
    let doc = scraper::Html::parse_document(&html);
    let sel = |s: &str| scraper::Selector::parse(s).unwrap();
    assert_eq!(doc.select(&sel("script, img, iframe, object, embed, link")).count(), 0);
    assert_eq!(doc.select(&sel("h1")).count(), 1, "only the report's title");
    for el in doc.root_element().descendants().filter_map(scraper::ElementRef::wrap) {
        for (name, value) in el.value().attrs() {
            assert!(
                !name.starts_with("on"),
                "event handler {name}={value:?} on <{}>",
                el.value().name()
            );
        }
        if let Some(href) = el.value().attr("href") {
            assert!(
                href.starts_with("https://") || out.join(href).is_file(),
                "link {href:?}"
            );
        }
    }
    let csp = doc
        .select(&sel("meta[http-equiv=\"Content-Security-Policy\"]"))
        .next()
        .and_then(|m| m.value().attr("content"))
        .unwrap();
    assert!(csp.contains("default-src 'none'"), "{csp}");
    // the hostile text is shown as written
    let shown: String = doc.root_element().text().collect();
    for s in [
        "<script>alert(1)</script><img src=x onerror=alert(2)>",
        "[click](javascript:alert(3))",
        "</td><script>alert(5)</script> | [x](javascript:alert(6))",
        "<svg onload=alert(7)> J. Yao",
    ] {
        assert!(shown.contains(s), "{s} not shown as text");
    }
    assert!(
        html.contains("https://doi.org/10.1155/x%29%28javascript%3Aalert%288"),
        "the DOI link is encoded"
    );
}

/// A criterion the study asks for that ends NOT CHECKED (a load sweep none
/// of whose amplitudes is the study's 1 mm) makes the overall verdict NOT
/// CHECKED, never PASS: exit code 3, the row says why and what to add.
#[test]
fn a_criterion_asked_for_and_not_checked_is_not_a_pass() {
    let dir = tempfile::tempdir().unwrap();
    let path = quick_study(dir.path());
    let text = std::fs::read_to_string(&path).unwrap();
    let from = "amplitudes_mm = [1, 2, 3, 4, 5]";
    assert!(text.contains(from));
    // (The bands, which need a judged amplitude, are not in the quick study.)
    assert!(!text.contains("[uncertainty]"));
    std::fs::write(&path, text.replacen(from, "amplitudes_mm = [2, 3]", 1)).unwrap();
    let out = kept_out("not-checked");
    let run = common::hoist_run(&path, &out);
    assert_eq!(run.status.code(), Some(3), "{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["outcome"], "unchecked");
    let sweep = summary["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .find(|v| v["criterion"] == "sweep_amplitude")
        .unwrap();
    assert_eq!(sweep["status"], "unchecked");
    let reason = sweep["reason"].as_str().unwrap();
    assert!(reason.contains("add 1 to `sweep.amplitudes_mm`"), "{reason}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("**Overall: ⚠ NOT CHECKED**: 1 criterion the study asks for"),
        "{md}"
    );
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("class=\"overall verdict-warn\""));
}
