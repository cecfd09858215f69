//! Markdown report → one self-contained HTML file: tables and text from
//! the Markdown (pulldown-cmark), every `![..](chart.svg)` replaced by the
//! SVG itself, CSS inline. No external files, fonts or network.

use crate::error::{Error, Result};
use pulldown_cmark::{Event, Options, Parser, Tag, TagEnd, html};
use std::path::Path;

const CSS: &str = "body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1050px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\
table{border-collapse:collapse;margin:1em 0;font-size:0.92em}th,td{border:1px solid #bbb;padding:0.3em 0.6em;text-align:left}\
th{background:#f0f0f0}code{background:#f5f5f5;padding:0 0.2em}figure{margin:1.5em 0}svg{max-width:100%;height:auto}\
h1{border-bottom:2px solid #444}h2{border-bottom:1px solid #ccc;margin-top:2em}";

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Render `markdown` to HTML, inlining the SVG charts found in `dir`.
pub fn render(markdown: &str, title: &str, dir: &Path) -> Result<String> {
    let input: Vec<Event> = Parser::new_ext(markdown, Options::ENABLE_TABLES).collect();
    let mut events = Vec::new();
    let mut in_image = false;
    // A chart alone in its paragraph becomes a <figure> outside any <p>
    // (a <figure> may not sit inside a <p>).
    let mut drop_paragraph_end = false;
    for (i, ev) in input.iter().enumerate() {
        match ev {
            Event::Start(Tag::Paragraph) if matches!(input.get(i + 1), Some(Event::Start(Tag::Image { .. }))) => {
                drop_paragraph_end = true;
            }
            Event::End(TagEnd::Paragraph) if drop_paragraph_end => drop_paragraph_end = false,
            Event::Start(Tag::Image { dest_url, .. }) => {
                let path = dir.join(dest_url.as_ref());
                let svg = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
                let start = svg.find("<svg").unwrap_or(0);
                events.push(Event::Html(format!("<figure>{}</figure>\n", &svg[start..]).into()));
                in_image = true;
            }
            Event::End(TagEnd::Image) => in_image = false,
            _ if in_image => {}
            other => events.push(other.clone()),
        }
    }
    let mut body = String::new();
    html::push_html(&mut body, events.into_iter());
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape(title)
    ))
}

/// Write `report.md` and its self-contained rendering `report.html` into
/// `dir` (both atomically).
pub fn write_documents(dir: &Path, markdown: &str, title: &str) -> Result<()> {
    crate::output::write_atomic(&dir.join("report.md"), markdown.as_bytes())?;
    let html = render(markdown, title, dir)?;
    crate::output::write_atomic(&dir.join("report.html"), html.as_bytes())
}
