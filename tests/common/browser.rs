//! The browser check of a report: `report.html` rendered by headless
//! Chromium (Debian package `chromium`), with no console or load errors and
//! every chart visible (a non-zero bounding box inside the page); a
//! screenshot and a print-to-PDF rendering are kept in the output folder.
//!
//! Chromium is found at `$HOIST_CHROMIUM`, else `chromium` or
//! `chromium-browser` on the PATH. Without it the check is skipped with a
//! message — unless `HOIST_REQUIRE_BROWSER=1` (set by `.ci/run`, which
//! installs the browser), when a missing browser fails the test.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The script put first in `<head>` of a copy of the report: it records
/// every error event and `console.error` call, and after the load writes
/// the page size and each chart's box into `<pre id="hoist-browser-check">`.
const PROBE: &str = r#"<script>
window.__hoistErrors = [];
window.addEventListener('error', function (e) {
  window.__hoistErrors.push('error: ' + (e.message || (e.target && e.target.outerHTML) || e.type));
}, true);
(function () {
  var ce = console.error;
  console.error = function () {
    window.__hoistErrors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
    ce.apply(console, arguments);
  };
})();
window.addEventListener('load', function () {
  var d = document.documentElement;
  var charts = Array.prototype.map.call(document.querySelectorAll('figure > svg'), function (s) {
    var r = s.getBoundingClientRect();
    return [r.left + window.scrollX, r.top + window.scrollY, r.width, r.height];
  });
  var p = document.createElement('pre');
  p.id = 'hoist-browser-check';
  p.textContent = JSON.stringify({ errors: window.__hoistErrors, page: [d.scrollWidth, d.scrollHeight], charts: charts });
  document.body.appendChild(p);
});
</script>"#;

fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("HOIST_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

fn required() -> bool {
    std::env::var("HOIST_REQUIRE_BROWSER").is_ok_and(|v| v == "1")
}

/// Headless Chromium with the flags this machine's closed network needs.
fn browser(exe: &Path, profile: &Path) -> Command {
    let mut c = Command::new(exe);
    c.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--hide-scrollbars",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    c
}

fn file_url(p: &Path) -> String {
    format!("file://{}", p.canonicalize().unwrap().display())
}

/// Check `dir/report.html` in the browser; returns false when skipped.
/// Writes `dir/browser_screenshot.png` and `dir/browser_print.pdf`.
pub fn check_report(dir: &Path, expected_charts: usize) -> bool {
    let Some(exe) = chromium() else {
        assert!(
            !required(),
            "HOIST_REQUIRE_BROWSER=1 but no chromium (install the Debian package `chromium` or set HOIST_CHROMIUM)"
        );
        eprintln!("browser check skipped: no chromium on the PATH (apt-get install -y chromium)");
        return false;
    };
    let profile = tempfile::tempdir().unwrap();
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let probe_path = profile.path().join("probe.html");
    std::fs::write(&probe_path, html.replacen("<head>", &format!("<head>\n{PROBE}"), 1)).unwrap();

    let out = browser(&exe, profile.path())
        .args(["--window-size=1280,1600", "--dump-dom"])
        .arg(file_url(&probe_path))
        .output();
    let dom = out
        .as_ref()
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    let Some(start) = dom.find("<pre id=\"hoist-browser-check\">") else {
        let why = match &out {
            Ok(o) => String::from_utf8_lossy(&o.stderr).into_owned(),
            Err(e) => e.to_string(),
        };
        assert!(!required(), "{} did not render the report: {why}", exe.display());
        eprintln!(
            "browser check skipped: {} did not start or render ({why})",
            exe.display()
        );
        return false;
    };
    let rest = &dom[start + "<pre id=\"hoist-browser-check\">".len()..];
    let json = &rest[..rest.find("</pre>").unwrap()];
    let json = json
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();

    let errors = v["errors"].as_array().unwrap();
    assert!(errors.is_empty(), "errors in the browser: {errors:?}");
    let page_w = v["page"][0].as_f64().unwrap();
    let page_h = v["page"][1].as_f64().unwrap();
    let charts = v["charts"].as_array().unwrap();
    assert_eq!(charts.len(), expected_charts, "charts rendered");
    for (i, c) in charts.iter().enumerate() {
        let b: Vec<f64> = c.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let (x, y, w, h) = (b[0], b[1], b[2], b[3]);
        assert!(w > 100.0 && h > 100.0, "chart {i} has a box of {w} × {h} px");
        assert!(
            x >= 0.0 && y >= 0.0 && x + w <= page_w + 0.5 && y + h <= page_h + 0.5,
            "chart {i} at ({x}, {y}) size {w} × {h} lies outside the page {page_w} × {page_h}"
        );
    }

    let shot = dir.join("browser_screenshot.png");
    let pdf = dir.join("browser_print.pdf");
    let _ = std::fs::remove_file(&shot);
    let _ = std::fs::remove_file(&pdf);
    let report = file_url(&dir.join("report.html"));
    let s = browser(&exe, profile.path())
        .args(["--window-size=1280,1600"])
        .arg(format!("--screenshot={}", shot.display()))
        .arg(&report)
        .output()
        .unwrap();
    assert!(shot.is_file(), "no screenshot: {}", String::from_utf8_lossy(&s.stderr));
    let p = browser(&exe, profile.path())
        .arg("--no-pdf-header-footer")
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(&report)
        .output()
        .unwrap();
    let bytes = std::fs::read(&pdf).unwrap_or_else(|_| panic!("no PDF: {}", String::from_utf8_lossy(&p.stderr)));
    assert!(
        bytes.starts_with(b"%PDF") && bytes.len() > 10_000,
        "PDF of {} bytes",
        bytes.len()
    );
    true
}
