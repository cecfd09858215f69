//! Markdown report → one self-contained HTML file: tables and text from
//! the Markdown (pulldown-cmark), every `![..](chart.svg)` replaced by the
//! SVG itself, CSS inline. No external files, fonts or network.

use crate::error::{Error, Result};
use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd, html};
use std::path::Path;

const CSS: &str = "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1050px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
table{border-collapse:collapse;margin:1em 0;font-size:0.92em}th,td{border:1px solid #bbb;padding:0.3em 0.6em;text-align:left}\
th{background:#f0f0f0}code{background:#f5f5f5;padding:0 0.2em}figure{margin:1.5em 0}svg{max-width:100%;height:auto}\
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #ccc;margin-top:2em}td{font-variant-numeric:tabular-nums}\
.verdict-pass{color:#1b6e2d}.verdict-fail{color:#b3261e}.verdict-nc{color:#666}.verdict-warn{color:#8a5a00}\
.overall{padding:0.6em 1em;border-left:6px solid #666;background:#f4f4f4;font-size:1.1em}\
.overall.verdict-pass{border-color:#1b6e2d;background:#e7f4ea;color:#222}.overall.verdict-fail{border-color:#b3261e;background:#fbe9e7;color:#222}.overall.verdict-warn{border-color:#8a5a00;background:#fdf3e1;color:#222}\
@media print{body{max-width:none;margin:0;font-size:10pt}h2{break-before:page}h2:first-of-type{break-before:auto}\
figure,svg,tr{break-inside:avoid}h2,h3{break-after:avoid}a{color:inherit;text-decoration:none}\
.overall,.verdict-pass,.verdict-fail,.verdict-warn{-webkit-print-color-adjust:exact;print-color-adjust:exact}}";

/// Colour the verdicts the Markdown marks with their symbols
/// (`report::criteria::status_cell`): the word keeps its symbol, so the
/// verdict does not rest on colour alone.
fn mark_verdicts(body: &str) -> String {
    body.replace(
        "<strong>✔ PASS</strong>",
        "<strong class=\"verdict-pass\">✔ PASS</strong>",
    )
    .replace(
        "<strong>✘ FAIL</strong>",
        "<strong class=\"verdict-fail\">✘ FAIL</strong>",
    )
    .replace(
        "<td>○ NOT CHECKED</td>",
        "<td><span class=\"verdict-nc\">○ NOT CHECKED</span></td>",
    )
    .replace(
        "<p><strong>Overall: ✔ PASS</strong>",
        "<p class=\"overall verdict-pass\"><strong>Overall: ✔ PASS</strong>",
    )
    .replace(
        "<p><strong>Overall: ✘ FAIL</strong>",
        "<p class=\"overall verdict-fail\"><strong>Overall: ✘ FAIL</strong>",
    )
    .replace(
        "<strong>⚠ NOT CHECKED</strong>",
        "<strong class=\"verdict-warn\">⚠ NOT CHECKED</strong>",
    )
    .replace(
        "<p><strong>Overall: ⚠ NOT CHECKED</strong>",
        "<p class=\"overall verdict-warn\"><strong>Overall: ⚠ NOT CHECKED</strong>",
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The report's Content-Security-Policy: nothing is fetched or run (no
/// scripts, no external files); the inline style sheet and the inline SVG
/// charts' styles are all it needs.
const CSP: &str = "default-src 'none'; style-src 'unsafe-inline'; img-src data:; base-uri 'none'; form-action 'none'";

/// A link target the report may carry: `http(s)://…`, or a relative path
/// (no scheme, not protocol-relative). Anything else (`javascript:`,
/// `data:`, `file:`) is dropped and its text kept.
fn allowed_link(dest: &str) -> bool {
    let d = dest.trim();
    let lower = d.to_ascii_lowercase();
    if lower.starts_with("https://") || lower.starts_with("http://") {
        return true;
    }
    let scheme = d
        .find(':')
        .is_some_and(|c| d.find(['/', '?', '#']).is_none_or(|s| c < s));
    !scheme && !d.starts_with("//") && !d.contains('\\') && !d.chars().any(char::is_control)
}

/// A chart the report may inline: a plain `name.svg` in the report's own
/// folder (no path, no `..`); it must exist (reading it is an error if not).
fn inlined_chart(dest: &str, dir: &Path) -> Option<std::path::PathBuf> {
    let plain = dest.ends_with(".svg")
        && !dest.starts_with('.')
        && dest.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c));
    // A chart of the report that is missing stays an error when read.
    plain.then(|| dir.join(dest))
}

/// Render `markdown` to HTML, inlining the SVG charts found in `dir`.
///
/// Study text reaches the Markdown escaped (`report::text`); here, as a
/// second guard, raw HTML in the Markdown is rendered as text, links other
/// than http(s) and relative ones lose their target, and an image that is
/// not one of the report's own charts is its alt text.
pub fn render(markdown: &str, title: &str, dir: &Path) -> Result<String> {
    let input: Vec<Event> = Parser::new_ext(markdown, Options::ENABLE_TABLES).collect();
    let mut events = Vec::new();
    // Inside an image: `Some(true)` an inlined chart (its alt text dropped),
    // `Some(false)` another image (its alt text kept as text).
    let mut in_image: Option<bool> = None;
    // Whether each open link was kept: a dropped link's end tag goes too.
    let mut open_links: Vec<bool> = Vec::new();
    // A chart alone in its paragraph becomes a <figure> outside any <p>
    // (a <figure> may not sit inside a <p>).
    let mut drop_paragraph_end = false;
    for (i, ev) in input.iter().enumerate() {
        match ev {
            Event::Start(Tag::Paragraph) if matches!(input.get(i + 1), Some(Event::Start(Tag::Image { dest_url, .. })) if inlined_chart(dest_url, dir).is_some()) =>
            {
                drop_paragraph_end = true;
            }
            Event::End(TagEnd::Paragraph) if drop_paragraph_end => drop_paragraph_end = false,
            Event::Start(Tag::Image { dest_url, .. }) => match inlined_chart(dest_url, dir) {
                Some(path) => {
                    let svg = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
                    let start = svg.find("<svg").unwrap_or(0);
                    events.push(Event::Html(format!("<figure>{}</figure>\n", &svg[start..]).into()));
                    in_image = Some(true);
                }
                None => in_image = Some(false),
            },
            Event::End(TagEnd::Image) => in_image = None,
            _ if in_image == Some(true) => {}
            Event::Start(Tag::Link { dest_url, .. }) => {
                let keep = allowed_link(dest_url);
                open_links.push(keep);
                if keep {
                    events.push(ev.clone());
                }
            }
            Event::End(TagEnd::Link) => {
                if open_links.pop().unwrap_or(true) {
                    events.push(ev.clone());
                }
            }
            // Raw HTML from the Markdown is shown, not run.
            Event::Html(h) | Event::InlineHtml(h) => events.push(Event::Text(h.clone())),
            other => events.push(other.clone()),
        }
    }
    let mut body = String::new();
    html::push_html(&mut body, events.into_iter());
    let body = mark_verdicts(&body);
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta http-equiv=\"Content-Security-Policy\" content=\"{CSP}\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape(title)
    ))
}

/// The data files a report names: every `` `name.csv` `` or `` `name.json` ``
/// (inline code, a plain file name) that exists in `dir` becomes a relative
/// link, so the reader of either rendering can open it.
pub fn link_files(markdown: &str, dir: &Path) -> String {
    let mut out = String::with_capacity(markdown.len());
    let mut rest = markdown;
    while let Some(start) = rest.find('`') {
        let after = &rest[start + 1..];
        let Some(len) = after.find('`') else { break };
        let name = &after[..len];
        let is_file = (name.ends_with(".csv") || name.ends_with(".json"))
            && name.chars().all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
            && dir.join(name).is_file();
        let preceded = rest[..start].ends_with('[');
        out.push_str(&rest[..start]);
        if is_file && !preceded {
            out.push_str(&format!("[`{name}`]({name})"));
        } else {
            out.push_str(&rest[start..start + len + 2]);
        }
        rest = &after[len + 1..];
    }
    out.push_str(rest);
    out
}

/// Right-align the numeric columns of every Markdown table: a column whose
/// body cells all start with a number (a unit may follow) or are a dash.
pub fn align_numeric_columns(markdown: &str) -> String {
    let lines: Vec<&str> = markdown.lines().collect();
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    let cells = |l: &str| -> Vec<String> {
        let t = l.trim();
        let t = t.strip_prefix('|').unwrap_or(t);
        let t = t.strip_suffix('|').unwrap_or(t);
        // A `\|` inside a cell is text, not a column break.
        t.replace("\\|", "\u{1}")
            .split('|')
            .map(|c| c.trim().replace('\u{1}', "|"))
            .collect()
    };
    let is_rule = |l: &str| {
        let t = l.trim();
        t.starts_with('|') && t.len() > 2 && t.chars().all(|c| "|-: ".contains(c))
    };
    let mut i = 1;
    while i < lines.len() {
        if !(is_rule(lines[i]) && lines[i - 1].trim_start().starts_with('|')) {
            i += 1;
            continue;
        }
        let rule = cells(lines[i]);
        let mut end = i + 1;
        while end < lines.len() && lines[end].trim_start().starts_with('|') {
            end += 1;
        }
        let body: Vec<Vec<String>> = lines[i + 1..end].iter().map(|l| cells(l)).collect();
        let aligned: Vec<String> = rule
            .iter()
            .enumerate()
            .map(|(j, r)| {
                let column: Vec<&str> = body.iter().filter_map(|row| row.get(j).map(String::as_str)).collect();
                let numeric = column.iter().any(|c| numeric_cell(c) == Some(true))
                    && column.iter().all(|c| numeric_cell(c).is_some());
                if numeric && !r.contains(':') {
                    "---:".to_string()
                } else {
                    r.clone()
                }
            })
            .collect();
        out[i] = format!("|{}|", aligned.join("|"));
        i = end;
    }
    let mut s = out.join("\n");
    if markdown.ends_with('\n') {
        s.push('\n');
    }
    s
}

/// Some(true) for a number (with an optional short unit or range after it),
/// Some(false) for an empty or dash cell, None for text.
fn numeric_cell(cell: &str) -> Option<bool> {
    let c = cell.trim_matches('*').trim();
    if c.is_empty() || c == "–" || c == "-" || c == "—" {
        return Some(false);
    }
    let c = c
        .strip_prefix('−')
        .or_else(|| c.strip_prefix(['+', '-', '≤', '≥', '~']))
        .unwrap_or(c);
    let digits = c
        .find(|ch: char| !(ch.is_ascii_digit() || ch == '.' || ch == ','))
        .unwrap_or(c.len());
    let head = &c[..digits];
    (!head.is_empty() && head.starts_with(|ch: char| ch.is_ascii_digit()) && c.len() - digits <= 16).then_some(true)
}

/// Write `report.md` and its self-contained rendering `report.html` into
/// `dir` (both atomically), after the data files: the files the report
/// names are linked and numeric table columns right-aligned.
pub fn write_documents(dir: &Path, markdown: &str, title: &str) -> Result<()> {
    let markdown = align_numeric_columns(&link_files(markdown, dir));
    let markdown = markdown.as_str();
    crate::output::write_atomic(&dir.join("report.md"), markdown.as_bytes())?;
    let html = render(markdown, title, dir)?;
    crate::output::write_atomic(&dir.join("report.html"), html.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `|` in study text stays inside its cell, in both renderings.
    #[test]
    fn a_pipe_in_study_text_stays_in_its_cell() {
        let dir = std::env::temp_dir();
        let note = super::super::cell("max |w| over\nthe cycle");
        assert_eq!(note, "max \\|w\\| over the cycle");
        let md = format!("| quantity | note |\n|---|---|\n| 12.5 mm | {note} |\n");
        let html = render(&md, "t", &dir).unwrap();
        assert_eq!(html.matches("<td").count(), 2, "{html}");
        assert!(html.contains("max |w| over the cycle"), "{html}");
        // The alignment pass counts the escaped pipe as text: two columns.
        let aligned = align_numeric_columns(&md);
        assert!(aligned.contains("|---:|---|"), "{aligned}");
    }

    /// Raw HTML in the Markdown is text; links keep only http(s) and
    /// relative targets; an image that is not a chart of the report's own
    /// folder is its alt text.
    #[test]
    fn raw_html_links_and_images_are_guarded() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("chart.svg"), "<svg></svg>").unwrap();
        let md = "<script>alert(1)</script>\n\nA <b onclick=x>b</b> [j](javascript:alert(2)) [J](JAVASCRIPT:x) [d](data:text/html,x) [p](//evil.example/x) [h](https://doi.org/10.1/x) [f](cases.csv)\n\n![outside](../secret.svg) ![own](chart.svg)\n";
        // a chart of the report that is missing is an error, not alt text
        assert!(render("![gone](missing.svg)", "t", dir.path()).is_err());
        let html = render(md, "t", dir.path()).unwrap();
        assert!(!html.contains("<script"), "{html}");
        assert!(html.contains("&lt;script&gt;alert(1)&lt;/script&gt;"), "{html}");
        assert!(!html.contains("<b onclick"), "{html}");
        for dropped in ["javascript:", "JAVASCRIPT:", "data:", "//evil"] {
            assert!(!html.contains(&format!("href=\"{dropped}")), "{dropped}: {html}");
        }
        assert!(html.contains("<a href=\"https://doi.org/10.1/x\">h</a>"), "{html}");
        assert!(html.contains("<a href=\"cases.csv\">f</a>"), "{html}");
        assert!(!html.contains("<img"), "{html}");
        assert!(html.contains("outside"), "{html}");
        assert_eq!(html.matches("<figure><svg></svg></figure>").count(), 1, "{html}");
        assert!(html.contains("Content-Security-Policy"), "{html}");
    }

    /// Study text reaches the Markdown as text: markup characters and a
    /// leading list marker escaped, lines joined.
    #[test]
    fn study_text_is_escaped_for_markdown() {
        use super::super::text;
        assert_eq!(text("# a\n| b |"), "\\# a \\| b \\|");
        assert_eq!(text("- x"), "\\- x");
        assert_eq!(text("> q"), "\\> q");
        assert_eq!(text("12.5 mm - and 3. too"), "12.5 mm - and 3. too");
        assert_eq!(text("12. x"), "12\\. x");
        assert_eq!(text("B < 6 mm (Fig. 11)"), "B \\< 6 mm (Fig. 11)");
        // GitHub-only constructs: maths, mentions, bare www autolinks
        assert_eq!(text("$x$ @user www.a.org"), "\\$x\\$ \\@user www\\.a.org");
        // (a multi-byte character before a dot is no `www`, and no panic)
        assert_eq!(text("éé. ü."), "éé. ü.");
        assert_eq!(
            text("**b** [l](u) ![i](p) `c` &amp;"),
            "\\*\\*b\\*\\* \\[l\\](u) \\!\\[i\\](p) \\`c\\` \\&amp;"
        );
        let html = render(&text("<b>x</b> **y**"), "t", std::path::Path::new(".")).unwrap();
        assert!(html.contains("&lt;b&gt;x&lt;/b&gt; **y**"), "{html}");
    }
}
