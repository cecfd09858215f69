//! The comparisons of `tests/committed_reports.rs`: file sets, JSON, CSV,
//! `report.md` lines, SVG and PNG files of a committed and a fresh report.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::Path;

/// The bundled studies, each with its committed report under `reports/`.
pub(super) const STUDIES: [&str; 4] = [
    "p16-friction-hoist",
    "p16-reproduction",
    "p16-site-inputs",
    "p19-winding-hoist",
];

/// Relative tolerance of every compared number. On the kind of processor
/// the reports are made on (AVX2 and FMA) a fresh run reproduces every
/// compared value to the bit, so this only lets a change below 1e-6 of a
/// value pass unseen (the bands are integrated at rtol 1e-6, the P19
/// verdicts at 1e-7). On a processor without FMA the span model's values
/// differ by up to 3e-4 (docs/model.md §9) and this check fails there: the
/// reports must then be regenerated on that machine.
pub(super) const RTOL: f64 = 1e-6;

/// Absolute tolerance [px] of SVG geometry (plotters rounds coordinates to
/// whole pixels, so a value moved within [`RTOL`] can shift a point by one).
pub(super) const PIXEL: f64 = 1.0;

/// JSON keys whose values change from run to run or from machine to
/// machine. They are compared by kind only (number, string, null, ...):
/// wall times (`manifest.json`, the design searches of `optimization.json`,
/// `sweep_summary.json`), start and end dates, the engine's git revision,
/// and the thread count with the `parallel` flag derived from it.
pub(super) const MASKED_KEYS: [&str; 8] = [
    "wall_s",
    "load_sweep_wall_s",
    "uncertainty_wall_s",
    "started_utc",
    "finished_utc",
    "source_revision",
    "threads",
    "parallel",
];

/// The wall times in `report.md`, as (text before, text after) a number of
/// seconds: `(39065 rows, 11.7 s)` (load sweep), `(41 cases, 21.4 s)`
/// (uncertainty bands), `(224 span runs in 12 s)` (drum-winder design).
pub(super) const MD_WALL_TIMES: [(&str, &str); 3] =
    [(" rows, ", " s)"), (" cases, ", " s)"), (" span runs in ", " s)")];

/// SVG attributes compared to [`PIXEL`].
pub(super) const SVG_GEOMETRY: [&str; 17] = [
    "x",
    "y",
    "x1",
    "y1",
    "x2",
    "y2",
    "cx",
    "cy",
    "r",
    "rx",
    "ry",
    "width",
    "height",
    "points",
    "d",
    "transform",
    "viewBox",
];

/// Differences shown per file, and in all, in the failure message.
pub(super) const PER_FILE: usize = 8;
pub(super) const SHOWN: usize = 30;

pub(super) fn close(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= RTOL * a.abs().max(b.abs()).max(1e-9)
}

pub(super) fn close_px(a: f64, b: f64) -> bool {
    close(a, b) || (a - b).abs() <= PIXEL
}

/// The differences found in one file: the first [`PER_FILE`] and a count.
#[derive(Default)]
pub(super) struct Sink {
    pub(super) shown: Vec<String>,
    pub(super) count: usize,
}

impl Sink {
    pub(super) fn push(&mut self, what: String) {
        self.count += 1;
        if self.shown.len() < PER_FILE {
            self.shown.push(what);
        }
    }
}

/// The differences of a study's folder, file by file.
#[derive(Default)]
pub(super) struct Report {
    pub(super) lines: Vec<String>,
    pub(super) total: usize,
    pub(super) files: usize,
}

impl Report {
    pub(super) fn add(&mut self, file: &str, d: Sink) {
        if d.count == 0 {
            return;
        }
        self.total += d.count;
        self.files += 1;
        let hidden = d.count - d.shown.len();
        self.lines.extend(d.shown.into_iter().map(|s| format!("{file}: {s}")));
        if hidden > 0 {
            self.lines
                .push(format!("{file}: … and {hidden} more differences in this file"));
        }
    }
}

// ---------------------------------------------------------------- text

/// End (byte index) of a number `-?d+(.d+)?([eE][+-]?d+)?` starting at `i`.
pub(super) fn number_at(s: &str, i: usize) -> Option<usize> {
    let b = s.as_bytes();
    let digits = |mut k: usize| {
        while k < b.len() && b[k].is_ascii_digit() {
            k += 1;
        }
        k
    };
    let mut j = i;
    if b.get(j) == Some(&b'-') {
        j += 1;
    }
    let k = digits(j);
    if k == j {
        return None;
    }
    j = k;
    if b.get(j) == Some(&b'.') && b.get(j + 1).is_some_and(u8::is_ascii_digit) {
        j = digits(j + 1);
    }
    if matches!(b.get(j), Some(b'e' | b'E')) {
        let mut k = j + 1;
        if matches!(b.get(k), Some(b'+' | b'-')) {
            k += 1;
        }
        if b.get(k).is_some_and(u8::is_ascii_digit) {
            j = digits(k);
        }
    }
    Some(j)
}

/// A piece of text: a run of characters, or a number standing alone (not
/// glued to letters, digits or `_` on either side, so `175mm`, `p16` and hex
/// hashes stay text).
pub(super) enum Tok<'a> {
    Text(&'a str),
    Num(f64),
}

pub(super) fn tokens(s: &str) -> Vec<Tok<'_>> {
    let word = |c: char| c.is_alphanumeric() || c == '_';
    let mut out = Vec::new();
    let (mut text_start, mut i) = (0, 0);
    let mut prev: Option<char> = None;
    while let Some(c) = s[i..].chars().next() {
        let boundary = prev.is_none_or(|p| !(word(p) || p == '.'));
        if boundary
            && (c.is_ascii_digit() || c == '-')
            && let Some(end) = number_at(s, i)
            && s[end..].chars().next().is_none_or(|n| !word(n))
        {
            if text_start < i {
                out.push(Tok::Text(&s[text_start..i]));
            }
            out.push(Tok::Num(s[i..end].parse().unwrap()));
            text_start = end;
            i = end;
            prev = s[..end].chars().next_back();
            continue;
        }
        prev = Some(c);
        i += c.len_utf8();
    }
    if text_start < s.len() {
        out.push(Tok::Text(&s[text_start..]));
    }
    out
}

/// Equal as text, with the numbers in it equal to `near`.
pub(super) fn same_text(a: &str, b: &str, near: fn(f64, f64) -> bool) -> bool {
    if a == b {
        return true;
    }
    let (x, y) = (tokens(a), tokens(b));
    x.len() == y.len()
        && x.iter().zip(&y).all(|pair| match pair {
            (Tok::Text(u), Tok::Text(v)) => u == v,
            (Tok::Num(p), Tok::Num(q)) => near(*p, *q),
            _ => false,
        })
}

/// The two texts around their first difference (at most 90 characters).
pub(super) fn excerpts(a: &str, b: &str) -> (String, String) {
    let common = a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count();
    let skip = common.saturating_sub(30);
    let cut = |s: &str| {
        let t: String = s.chars().skip(skip).take(90).collect();
        let more = s.chars().count() > skip + 90;
        format!("{}{t}{}", if skip > 0 { "…" } else { "" }, if more { "…" } else { "" })
    };
    (cut(a), cut(b))
}

/// `s` without the fresh run's ` --out <out>` (quoted when it has spaces,
/// as `hoist::report::manifest::command_line` writes it).
pub(super) fn strip_out(s: &str, out: &str) -> String {
    s.replace(&format!(" --out '{out}'"), "")
        .replace(&format!(" --out {out}"), "")
}

/// Every ISO 8601 UTC time `dddd-dd-ddTdd:dd:ddZ` replaced by `<time>`.
pub(super) fn mask_timestamps(s: &str) -> String {
    const PATTERN: &[u8; 20] = b"0000-00-00T00:00:00Z";
    let b = s.as_bytes();
    let mut out = String::with_capacity(s.len());
    let (mut i, mut last) = (0, 0);
    while i + PATTERN.len() <= b.len() {
        let hit = PATTERN
            .iter()
            .zip(&b[i..])
            .all(|(p, c)| if *p == b'0' { c.is_ascii_digit() } else { p == c });
        if hit {
            out.push_str(&s[last..i]);
            out.push_str("<time>");
            i += PATTERN.len();
            last = i;
        } else {
            i += 1;
        }
    }
    out.push_str(&s[last..]);
    out
}

/// The text between each `open` and the next `end` replaced by `with`.
pub(super) fn mask_delimited(s: &str, open: &str, end: &str, with: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(k) = rest.find(open) {
        let after = &rest[k + open.len()..];
        let Some(e) = after.find(end) else { break };
        out.push_str(&rest[..k + open.len()]);
        out.push_str(with);
        out.push_str(end);
        rest = &after[e + end.len()..];
    }
    out.push_str(rest);
    out
}

/// A number between `before` and `after` replaced by `<wall time>`.
pub(super) fn mask_number_between(s: &str, before: &str, after: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(k) = rest.find(before) {
        let start = k + before.len();
        out.push_str(&rest[..start]);
        rest = &rest[start..];
        if let Some(end) = number_at(rest, 0).filter(|&e| rest[e..].starts_with(after)) {
            out.push_str("<wall time>");
            rest = &rest[end..];
        }
    }
    out.push_str(rest);
    out
}

/// A `report.md` line with what changes from run to run masked: the
/// `| generated | … |` date (any ISO 8601 UTC time), the text in
/// ``source revision `…` ``, the fresh run's `--out <tmp>` in the command
/// line, and the wall times of [`MD_WALL_TIMES`].
pub(super) fn mask_line(line: &str, out: &str) -> String {
    let mut s = mask_timestamps(&strip_out(line, out));
    s = mask_delimited(&s, "source revision `", "`", "<revision>");
    for (before, after) in MD_WALL_TIMES {
        s = mask_number_between(&s, before, after);
    }
    s
}

/// Both files end with a line break, or neither does.
pub(super) fn compare_final_newline(a: &str, b: &str, d: &mut Sink) {
    if a.ends_with('\n') != b.ends_with('\n') {
        let says = |s: &str| {
            if s.ends_with('\n') {
                "ends with a line break"
            } else {
                "has no final line break"
            }
        };
        d.push(format!("the committed file {}, the fresh one {}", says(a), says(b)));
    }
}

// ---------------------------------------------------------------- file kinds

pub(super) fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

pub(super) fn brief(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 80 {
        format!("{}…", s.chars().take(80).collect::<String>())
    } else {
        s
    }
}

/// Differences between two JSON values, as "path: committed vs fresh".
pub(super) fn compare_json(path: &str, a: &Value, b: &Value, out: &str, d: &mut Sink) {
    let at = if path.is_empty() { "(root)" } else { path };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                let p = format!("{path}.{k}");
                match y.get(k) {
                    None => d.push(format!("{p}: only in the committed file")),
                    Some(w) if MASKED_KEYS.contains(&k.as_str()) => {
                        if kind(v) != kind(w) {
                            d.push(format!("{p} (masked, kind only): {} vs {}", kind(v), kind(w)));
                        }
                    }
                    Some(w) if k == "command" => match (v, w) {
                        (Value::String(s), Value::String(t)) if strip_out(s, out) == strip_out(t, out) => {}
                        (Value::String(s), Value::String(t)) => d.push(format!(
                            "{p}: {s:?} vs {:?} (the fresh one without its --out)",
                            strip_out(t, out)
                        )),
                        _ => d.push(format!("{p}: {} vs {}", brief(v), brief(w))),
                    },
                    Some(w) => compare_json(&p, v, w, out, d),
                }
            }
            for k in y.keys().filter(|k| !x.contains_key(*k)) {
                d.push(format!("{path}.{k}: only in the fresh run"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                d.push(format!("{at}: {} elements vs {}", x.len(), y.len()));
            } else {
                for (i, (v, w)) in x.iter().zip(y).enumerate() {
                    compare_json(&format!("{path}[{i}]"), v, w, out, d);
                }
            }
        }
        (Value::Number(x), Value::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(p), Some(q)) if close(p, q) => {}
            _ => d.push(format!("{at}: {x} vs {y}")),
        },
        (Value::String(s), Value::String(t)) => {
            if !same_text(s, t, close) {
                let (u, v) = excerpts(s, t);
                d.push(format!("{at}: {u:?} vs {v:?}"));
            }
        }
        _ if a == b => {}
        _ => d.push(format!("{at}: {} vs {}", brief(a), brief(b))),
    }
}

/// Differences between two CSV files (no quoting: the engine writes numbers
/// and plain words).
pub(super) fn compare_csv(a: &str, b: &str, d: &mut Sink) {
    let (ra, rb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    let (Some(ha), Some(hb)) = (ra.first(), rb.first()) else {
        if ra.is_empty() != rb.is_empty() {
            d.push(format!("{} lines vs {}", ra.len(), rb.len()));
        }
        return;
    };
    let names: Vec<&str> = ha.split(',').collect();
    if ha != hb {
        d.push(format!(
            "header `{ha}` ({} columns) vs `{hb}` ({} columns)",
            names.len(),
            hb.split(',').count()
        ));
        return;
    }
    for (which, rows) in [("committed", &ra), ("fresh", &rb)] {
        for (i, r) in rows.iter().enumerate().skip(1) {
            let n = r.split(',').count();
            if n != names.len() {
                d.push(format!(
                    "{which} line {}: {n} cells, the header has {}",
                    i + 1,
                    names.len()
                ));
            }
        }
    }
    if ra.len() != rb.len() {
        d.push(format!("{} data rows vs {}", ra.len() - 1, rb.len() - 1));
        return;
    }
    for (i, (x, y)) in ra.iter().zip(&rb).enumerate().skip(1) {
        let (cx, cy): (Vec<&str>, Vec<&str>) = (x.split(',').collect(), y.split(',').collect());
        if cx.len() != names.len() || cy.len() != names.len() {
            continue; // reported above
        }
        for ((u, v), name) in cx.iter().zip(&cy).zip(&names) {
            let same = match (u.parse::<f64>(), v.parse::<f64>()) {
                (Ok(p), Ok(q)) => close(p, q),
                _ => u == v,
            };
            if !same {
                d.push(format!("line {} column `{name}`: {u} vs {v}", i + 1));
            }
        }
    }
}

/// Differences between two masked Markdown texts, line by line.
pub(super) fn compare_lines(a: &str, b: &str, out: &str, d: &mut Sink) {
    let la: Vec<String> = a.lines().map(|l| mask_line(l, out)).collect();
    let lb: Vec<String> = b.lines().map(|l| mask_line(l, out)).collect();
    let differ = |i: usize| !same_text(&la[i], &lb[i], close);
    let show = |i: usize| {
        let (u, v) = excerpts(&la[i], &lb[i]);
        format!("line {}: `{u}` vs `{v}`", i + 1)
    };
    if la.len() != lb.len() {
        d.push(format!("{} lines vs {}", la.len(), lb.len()));
        if let Some(i) = (0..la.len().min(lb.len())).find(|&i| differ(i)) {
            d.push(format!("first difference at {}", show(i)));
        }
        return;
    }
    for i in (0..la.len()).filter(|&i| differ(i)) {
        d.push(show(i));
    }
}

/// An element (name and attributes) or a non-blank text of an SVG.
pub(super) enum SvgNode<'a> {
    Element(&'a str, Vec<(&'a str, &'a str)>),
    Text(&'a str),
}

pub(super) fn svg_nodes<'a>(doc: &'a roxmltree::Document<'_>) -> Vec<SvgNode<'a>> {
    doc.descendants()
        .filter_map(|n| {
            if n.is_element() {
                let attributes = n.attributes().map(|a| (a.name(), a.value())).collect();
                Some(SvgNode::Element(n.tag_name().name(), attributes))
            } else if n.is_text() {
                n.text().map(str::trim).filter(|t| !t.is_empty()).map(SvgNode::Text)
            } else {
                None
            }
        })
        .collect()
}

pub(super) fn compare_svg(a: &str, b: &str, d: &mut Sink) {
    let (x, y) = match (roxmltree::Document::parse(a), roxmltree::Document::parse(b)) {
        (Ok(x), Ok(y)) => (x, y),
        (x, y) => {
            for (which, r) in [("committed", x), ("fresh", y)] {
                if let Err(e) = r {
                    d.push(format!("the {which} file is not valid XML: {e}"));
                }
            }
            return;
        }
    };
    let (nx, ny) = (svg_nodes(&x), svg_nodes(&y));
    let describe = |n: &SvgNode| match n {
        SvgNode::Element(name, _) => format!("<{name}>"),
        SvgNode::Text(t) => format!("text {t:?}"),
    };
    for (i, pair) in nx.iter().zip(&ny).enumerate() {
        match pair {
            (SvgNode::Element(p, u), SvgNode::Element(q, v)) if p == q => {
                let (un, vn): (Vec<&str>, Vec<&str>) =
                    (u.iter().map(|a| a.0).collect(), v.iter().map(|a| a.0).collect());
                if un != vn {
                    d.push(format!("node {i} <{p}>: attributes {un:?} vs {vn:?}"));
                    continue;
                }
                for ((name, s), (_, t)) in u.iter().zip(v) {
                    let near = if SVG_GEOMETRY.contains(name) { close_px } else { close };
                    if !same_text(s, t, near) {
                        let (s, t) = excerpts(s, t);
                        d.push(format!("node {i} <{p}> {name}: `{s}` vs `{t}`"));
                    }
                }
            }
            (SvgNode::Text(s), SvgNode::Text(t)) => {
                if !same_text(s, t, close) {
                    let (s, t) = excerpts(s, t);
                    d.push(format!("node {i} text: `{s}` vs `{t}`"));
                }
            }
            (m, n) => {
                // The documents part here; what follows would not pair up.
                d.push(format!("node {i}: {} vs {}", describe(m), describe(n)));
                return;
            }
        }
    }
    if nx.len() != ny.len() {
        d.push(format!("{} nodes vs {}", nx.len(), ny.len()));
    }
}

/// (width, height) of a PNG from its IHDR chunk.
pub(super) fn png_size(b: &[u8]) -> Option<(u32, u32)> {
    // The signature, then the IHDR chunk (always first, 13 bytes long).
    (b.len() >= 24 && b.starts_with(b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR")).then(|| {
        (
            u32::from_be_bytes(b[16..20].try_into().unwrap()),
            u32::from_be_bytes(b[20..24].try_into().unwrap()),
        )
    })
}

/// `dir/report.html` is the engine's rendering of `dir/report.md` with the
/// charts of `dir` inline, byte for byte.
pub(super) fn check_html_is_rendering(dir: &Path, which: &str, d: &mut Sink) {
    let (Ok(html), Ok(md)) = (
        std::fs::read_to_string(dir.join("report.html")),
        std::fs::read_to_string(dir.join("report.md")),
    ) else {
        d.push(format!("the {which} report.html or report.md cannot be read"));
        return;
    };
    let Some(title) = html
        .split_once("<title>")
        .and_then(|(_, rest)| rest.split_once("</title>"))
        .map(|(t, _)| {
            t.replace("&quot;", "\"")
                .replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&")
        })
    else {
        d.push(format!("the {which} file has no <title>"));
        return;
    };
    match hoist::report::html::render(&md, &title, dir) {
        Ok(r) if r == html => {}
        Ok(r) => {
            let (la, lb): (Vec<&str>, Vec<&str>) = (html.lines().collect(), r.lines().collect());
            let i = la.iter().zip(&lb).take_while(|(x, y)| x == y).count();
            let (u, v) = excerpts(la.get(i).unwrap_or(&""), lb.get(i).unwrap_or(&""));
            d.push(format!(
                "the {which} file is not the rendering of its report.md and charts (line {}: `{u}` in the file vs `{v}` rendered)",
                i + 1
            ));
        }
        Err(e) => d.push(format!("rendering the {which} report.md failed: {e}")),
    }
}

/// Compare one file present in both folders.
pub(super) fn compare_file(name: &str, committed: &Path, fresh: &Path, out: &str) -> Sink {
    let mut d = Sink::default();
    let ext = name.rsplit_once('.').map_or("", |(_, e)| e);
    if name.ends_with('/') {
        d.push("a folder; a report is flat".into());
        return d;
    }
    if ext == "png" {
        match (std::fs::read(committed.join(name)), std::fs::read(fresh.join(name))) {
            (Ok(a), Ok(b)) => match (png_size(&a), png_size(&b)) {
                (Some(p), Some(q)) if p == q => {}
                (Some(p), Some(q)) => d.push(format!("{} × {} px vs {} × {} px", p.0, p.1, q.0, q.1)),
                (p, q) => d.push(format!("not a PNG (committed {}, fresh {})", p.is_some(), q.is_some())),
            },
            _ => d.push("cannot be read".into()),
        }
        return d;
    }
    let (Ok(a), Ok(b)) = (
        std::fs::read_to_string(committed.join(name)),
        std::fs::read_to_string(fresh.join(name)),
    ) else {
        d.push("cannot be read as UTF-8 text".into());
        return d;
    };
    match ext {
        "json" => match (serde_json::from_str::<Value>(&a), serde_json::from_str::<Value>(&b)) {
            (Ok(x), Ok(y)) => compare_json("", &x, &y, out, &mut d),
            (x, y) => d.push(format!(
                "not valid JSON (committed: {}, fresh: {})",
                x.err().map_or(String::from("ok"), |e| e.to_string()),
                y.err().map_or(String::from("ok"), |e| e.to_string())
            )),
        },
        "csv" => {
            compare_csv(&a, &b, &mut d);
            compare_final_newline(&a, &b, &mut d);
        }
        // report.md, and the recommended design's study file.
        "md" | "toml" => {
            compare_lines(&a, &b, out, &mut d);
            compare_final_newline(&a, &b, &mut d);
        }
        "svg" => compare_svg(&a, &b, &mut d),
        "html" if name == "report.html" => {
            check_html_is_rendering(committed, "committed", &mut d);
            check_html_is_rendering(fresh, "fresh", &mut d);
        }
        _ => d.push("no comparison is defined for this kind of file (extend tests/committed_reports.rs)".into()),
    }
    d
}

// ---------------------------------------------------------------- folders

/// The entries of a folder: file names, and folder names with a `/`.
pub(super) fn listing(dir: &Path) -> BTreeSet<String> {
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let e = e.unwrap();
            let name = e.file_name().to_string_lossy().into_owned();
            if e.file_type().unwrap().is_dir() {
                format!("{name}/")
            } else {
                name
            }
        })
        .collect()
}

pub(super) fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = std::process::Command::new("git")
        .arg("--no-optional-locks")
        .arg("-C")
        .arg(root)
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// What git tracks under `reports/<study>/` (names as [`listing`] gives
/// them), when the package is its own git checkout (as `src/build.rs`
/// decides it); None otherwise (an unpacked or vendored copy).
pub(super) fn git_tracked(root: &Path, study: &str) -> Option<BTreeSet<String>> {
    let top = git(root, &["rev-parse", "--show-toplevel"])?;
    if Path::new(top.trim()).canonicalize().ok()? != root.canonicalize().ok()? {
        return None;
    }
    let prefix = format!("reports/{study}/");
    let listed = git(root, &["ls-files", "-z", "--", prefix.as_str()])?;
    Some(
        listed
            .split('\0')
            .filter_map(|p| p.strip_prefix(prefix.as_str()))
            .filter(|p| !p.is_empty())
            .map(|p| match p.split_once('/') {
                Some((dir, _)) => format!("{dir}/"),
                None => p.to_string(),
            })
            .collect(),
    )
}
