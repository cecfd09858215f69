//! Rendering: Markdown, self-contained HTML, CSV and JSON from the typed
//! results of [`crate::analysis`] (and the study they came from), and the
//! run manifest. The Markdown is the one source of the report; the HTML is
//! rendered from it, so both carry the same numbers.

pub mod criteria;
pub mod design;
pub mod friction;
pub mod history;
pub mod html;
pub mod inputs;
pub mod manifest;
pub mod motion_trace;
pub mod orders;
pub mod runout;
pub mod span_tables;
pub mod specification;
pub mod stops;
pub mod sweep;
pub mod uncertainty;
pub mod winder;

use crate::analysis::StudyInfo;
use crate::model::excitation::PhaseLaw;
use crate::model::tension::TensionLaw;
use crate::output::num;
use crate::study::Study;
use std::fmt::Write;

/// The files every report ends with: `summary.json`, `report.md`, its
/// self-contained `report.html` and `manifest.json` (with the command's own
/// `extra` fields).
pub struct Documents<'a> {
    /// The contents of `summary.json`.
    pub summary: serde_json::Value,
    /// The report as Markdown: `report.md`, and the source of `report.html`.
    pub markdown: String,
    /// The title of `report.html`.
    pub title: String,
    /// Wall time of each step of the run: (step, wall time [s]), in order, for `manifest.json`.
    pub steps: &'a [(String, f64)],
    /// The command's own fields, merged into `manifest.json`.
    pub extra: serde_json::Value,
}

/// Write `docs` into `dir` (each file whole).
pub fn write_documents(
    dir: &std::path::Path,
    study: &Study,
    docs: Documents,
    started_unix_s: f64,
) -> crate::Result<()> {
    crate::output::write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&docs.summary).expect("json").as_bytes(),
    )?;
    runout::write(dir, study)?;
    motion_trace::write(dir, study)?;
    html::write_documents(dir, &docs.markdown, &docs.title)?;
    manifest::write(dir, study, started_unix_s, docs.steps, docs.extra)
}

/// The header block under a report's title: study, engine version and
/// source revision, date, the study file's full SHA-256 and the command
/// that produced the report.
pub fn provenance(s: &StudyInfo) -> String {
    let mut o = String::from("| report of | |\n|---|---|\n");
    let _ = writeln!(o, "| study | {} ({}) |", text(&s.name), text(&s.file));
    let _ = writeln!(
        o,
        "| engine | hoist {}, source revision `{}` |",
        s.engine_version,
        manifest::SOURCE_REVISION
    );
    let _ = writeln!(o, "| generated | {} |", manifest::iso_utc(manifest::unix_now()));
    let _ = writeln!(o, "| study SHA-256 | `{}` |", s.sha256);
    let _ = writeln!(o, "| command | `{}` |", manifest::command_line());
    o.push('\n');
    o
}

/// A chart in the Markdown with the line under it that says what it shows.
pub fn figure(alt: &str, stem: &str, caption: &str) -> String {
    format!("\n![{alt}]({stem}.svg)\n\n*{caption}*\n")
}

/// Text from the study (a description, a note, a citation) as Markdown
/// text: one line, every character Markdown could read as markup
/// backslash-escaped, and a leading list, heading or quote marker escaped,
/// so it shows as written and cannot open a heading, a table cell, a link,
/// an image, emphasis or raw HTML.
pub fn text(s: &str) -> String {
    let joined = s.split_whitespace().collect::<Vec<_>>().join(" ");
    // A leading "- ", "+ ", "> ", "1. " or "1) " (or the marker alone)
    // would open a list or a quote, and a line of "=" a heading underline.
    let first_word = joined.split(' ').next().unwrap_or("");
    let marker_at = if ["-", "+", ">", "*"].contains(&first_word)
        || (!first_word.is_empty() && first_word.chars().all(|c| c == '='))
    {
        Some(0)
    } else {
        let digits = first_word.len() - first_word.trim_start_matches(|c: char| c.is_ascii_digit()).len();
        let rest = &first_word[digits..];
        (digits > 0 && (rest == "." || rest == ")")).then_some(digits)
    };
    let mut o = String::with_capacity(joined.len() + 8);
    for (i, ch) in joined.char_indices() {
        // `$` (GitHub's maths), `@` (its mentions) and the dot of `www.`
        // (its bare autolinks) as well: report.md is read on GitHub too.
        let www = ch == '.' && i >= 3 && joined.get(i - 3..i).is_some_and(|w| w.eq_ignore_ascii_case("www"));
        let markup = "\\`*_[]<>|!#&~$@".contains(ch) || www;
        if markup || Some(i) == marker_at {
            o.push('\\');
        }
        o.push(ch);
    }
    o
}

/// Engine text as one Markdown table cell: `|` escaped and line breaks
/// joined (its own Markdown, code spans and emphasis, kept). Study text goes
/// through [`text`] instead.
pub fn cell(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ").replace('|', "\\|")
}

/// A DOI as the path of a `https://doi.org/` link: every character outside
/// the unreserved set and `/` percent-encoded (parentheses included, which
/// would end a Markdown link).
fn doi_path(doi: &str) -> String {
    let mut o = String::new();
    for b in doi.trim().bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            o.push(b as char);
        } else {
            o.push_str(&format!("%{b:02X}"));
        }
    }
    o
}

/// The inputs table of every report.
pub fn inputs_section(study: &Study) -> String {
    let mut o = String::from("\n## Inputs\n\n| quantity | value |\n|---|---|\n");
    for (k, v) in inputs::inputs_table(study) {
        let _ = writeln!(o, "| {} | {} |", cell(&k), cell(&v));
    }
    for (heading, mark, lines) in [
        (
            "**Warnings** (as `hoist check` prints them):",
            "⚠ ",
            crate::study::warnings::warnings(study),
        ),
        ("**Notes:**", "", crate::study::warnings::notes(study)),
    ] {
        if !lines.is_empty() {
            let _ = writeln!(o, "\n{heading}\n");
            for l in lines {
                let _ = writeln!(o, "- {mark}{l}");
            }
        }
    }
    o.push_str(&runout::section(study));
    o.push_str(&motion_trace::section(study));
    o
}

/// The "Model and limitations" line on a standing time after the travel
/// (docs/model.md eq. (3a)); empty without one.
pub fn standing_line(study: &Study) -> String {
    let t_w = study.profile.dwell();
    if t_w == 0.0 {
        return String::new();
    }
    format!(
        "- Standing time: after the travel ends at t₃ = {} s the conveyance stands for t_w = {} s at its end position, the sheave at rest (eq. (3a)); the ropes vibrate freely from their state at the stop, at the static tensions of that position. Every maximum in this report is over the travel and the standing time together.\n",
        crate::output::num((study.profile.motion_end() * 1e4).round() / 1e4),
        crate::output::num(t_w)
    )
}

/// The equation number of a catenary tension law in docs/model.md.
pub fn tension_law_equation(law: TensionLaw) -> &'static str {
    match law {
        TensionLaw::TopOfVerticalRope => "8a",
        TensionLaw::ConveyanceAndPayload => "8b",
        TensionLaw::Static => "8c",
    }
}

/// The equation number of a phase law in docs/model.md.
pub fn phase_law_equation(law: PhaseLaw) -> &'static str {
    match law {
        PhaseLaw::RopeTravel => "11a",
        PhaseLaw::Paper => "11b",
    }
}

/// The "References" section: the publications the study names (full
/// citation and DOI link), and where the model is documented.
pub fn sources(study: &Study) -> String {
    let mut o = String::from(
        "\n## References\n\nThe model, its equations and the errors found in the source papers are documented in `docs/model.md` of the engine; its checks in `docs/validation.md`.\n",
    );
    for r in &study.reference.sources {
        let _ = write!(o, "\n- **\\[{}\\]** {}", text(&r.label), text(&r.citation));
        if let Some(doi) = &r.doi {
            let _ = write!(o, ", doi:[{}](https://doi.org/{})", text(doi), doi_path(doi));
        }
        o.push('\n');
    }
    o
}

/// The "Published values" section: each value the study lists beside the
/// engine's own (`engine` gives the engine value of a quantity id), with
/// the study's note on the difference; `engine_basis` says what the engine
/// values assume where that differs from the verdicts (empty: nothing).
pub fn published_section(study: &Study, engine_basis: &str, engine: impl Fn(&str) -> Option<f64>) -> String {
    let p = &study.reference.published;
    if p.is_empty() {
        return String::new();
    }
    let mut o = format!(
        "\n## Published values\n\nValues the study's sources publish for this hoist, beside the engine's; the notes come from the study file.{}\n\n| source | quantity | published | engine | difference | note |\n|---|---|---:|---:|---:|---|\n",
        if engine_basis.is_empty() {
            String::new()
        } else {
            format!(" {engine_basis}")
        }
    );
    for v in p {
        let unit = match v.quantity.rsplit('_').next() {
            Some("kn") => "kN",
            Some(u) => u,
            None => "",
        };
        let e = engine(&v.quantity);
        let _ = writeln!(
            o,
            "| {} | {} | {} {unit} | {} | {} | {} |",
            text(&v.source),
            text(&v.description),
            num(v.value),
            e.map_or("–".into(), |e| format!("{e:.2} {unit}")),
            e.map_or("–".into(), |e| {
                let d = 100.0 * (e / v.value - 1.0);
                if d.abs() < 0.05 {
                    "0.0 %".into()
                } else {
                    format!("{d:+.1} %")
                }
            }),
            text(v.note.as_deref().unwrap_or(""))
        );
    }
    o
}

/// The published values with the engine's, for `summary.json`.
pub fn published_json(study: &Study, engine: impl Fn(&str) -> Option<f64>) -> serde_json::Value {
    serde_json::json!(
        study
            .reference
            .published
            .iter()
            .map(|v| serde_json::json!({
                "source": v.source, "quantity": v.quantity, "description": v.description,
                "published": v.value, "engine": engine(&v.quantity), "note": v.note,
            }))
            .collect::<Vec<_>>()
    )
}
