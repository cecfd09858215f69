//! The browser check of a report: `report.html` rendered by headless
//! Chromium (Debian package `chromium`), with no console or load errors and
//! every chart visible (a non-zero bounding box inside the page); a
//! screenshot and a print-to-PDF rendering are kept in the output folder.
//!
//! Chromium is found at `$HOIST_CHROMIUM`, else `chromium` or
//! `chromium-browser` on the PATH. Without it the check is skipped with a
//! message — unless `HOIST_REQUIRE_BROWSER=1` (set by `.ci/run`, which
//! installs the browser), when a missing browser fails the check. A browser
//! that is found must render the report: one that does not start or render
//! fails the check whether or not it is required. The caller asserts on the
//! result of [`check_report`].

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

/// What [`check_report`] did, when nothing failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Checked {
    /// Chromium rendered the report: no errors, every chart inside the
    /// page, the screenshot and the PDF written.
    Rendered,
    /// No Chromium was found and `HOIST_REQUIRE_BROWSER` is not 1: nothing
    /// was checked (a message on stderr says so).
    Skipped,
}

/// Check `dir/report.html` in the browser, writing
/// `dir/browser_screenshot.png` and `dir/browser_print.pdf`. `Err` says what
/// failed: no browser under `HOIST_REQUIRE_BROWSER=1`, a browser found that
/// does not render the report, an error in the page, a chart missing or
/// outside the page, no screenshot or no PDF.
pub fn check_report(dir: &Path, expected_charts: usize) -> Result<Checked, String> {
    let Some(exe) = chromium() else {
        if required() {
            return Err(
                "HOIST_REQUIRE_BROWSER=1 but no chromium (install the Debian package `chromium` or set HOIST_CHROMIUM)"
                    .into(),
            );
        }
        eprintln!(
            "browser check of {} SKIPPED: no chromium on the PATH (apt-get install -y chromium, or set HOIST_CHROMIUM; HOIST_REQUIRE_BROWSER=1 makes a missing browser a failure)",
            dir.join("report.html").display()
        );
        return Ok(Checked::Skipped);
    };
    let profile = tempfile::tempdir().map_err(|e| format!("browser profile folder: {e}"))?;
    let html = std::fs::read_to_string(dir.join("report.html")).map_err(|e| format!("report.html: {e}"))?;
    let probe_path = profile.path().join("probe.html");
    std::fs::write(&probe_path, html.replacen("<head>", &format!("<head>\n{PROBE}"), 1))
        .map_err(|e| format!("{}: {e}", probe_path.display()))?;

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
        return Err(format!("{} did not render the report: {why}", exe.display()));
    };
    let rest = &dom[start + "<pre id=\"hoist-browser-check\">".len()..];
    let json = &rest[..rest.find("</pre>").ok_or("the probe's <pre> is not closed")?];
    let json = json
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let v: serde_json::Value = serde_json::from_str(&json).map_err(|e| format!("the probe's JSON ({e}): {json}"))?;

    let errors = v["errors"].as_array().ok_or("the probe wrote no error list")?;
    if !errors.is_empty() {
        return Err(format!("errors in the browser: {errors:?}"));
    }
    let (Some(page_w), Some(page_h)) = (v["page"][0].as_f64(), v["page"][1].as_f64()) else {
        return Err(format!("the probe wrote no page size: {v}"));
    };
    let charts = v["charts"].as_array().ok_or("the probe wrote no chart list")?;
    if charts.len() != expected_charts {
        return Err(format!("{} charts rendered, {expected_charts} expected", charts.len()));
    }
    for (i, c) in charts.iter().enumerate() {
        let b: Vec<f64> = c
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(serde_json::Value::as_f64)
            .collect();
        let &[x, y, w, h] = b.as_slice() else {
            return Err(format!("chart {i}: box {c}"));
        };
        let large = w > 100.0 && h > 100.0;
        if !large {
            return Err(format!("chart {i} has a box of {w} × {h} px"));
        }
        let inside = x >= 0.0 && y >= 0.0 && x + w <= page_w + 0.5 && y + h <= page_h + 0.5;
        if !inside {
            return Err(format!(
                "chart {i} at ({x}, {y}) size {w} × {h} lies outside the page {page_w} × {page_h}"
            ));
        }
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
        .map_err(|e| format!("{} (screenshot): {e}", exe.display()))?;
    if !shot.is_file() {
        return Err(format!("no screenshot: {}", String::from_utf8_lossy(&s.stderr)));
    }
    let p = browser(&exe, profile.path())
        .arg("--no-pdf-header-footer")
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(&report)
        .output()
        .map_err(|e| format!("{} (print to PDF): {e}", exe.display()))?;
    let bytes = std::fs::read(&pdf).map_err(|e| format!("no PDF ({e}): {}", String::from_utf8_lossy(&p.stderr)))?;
    let is_pdf = bytes.starts_with(b"%PDF") && bytes.len() > 10_000;
    if !is_pdf {
        return Err(format!("PDF of {} bytes", bytes.len()));
    }
    Ok(Checked::Rendered)
}
