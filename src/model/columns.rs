//! Two-column CSV traces with their units in the header (the sheave's
//! runout trace, [`super::runout`], and the logged motion of a trip,
//! [`super::motion_trace`]): the header names each column with its unit,
//! every other line holds two finite numbers. Errors name the file, the
//! line and what is allowed.

use crate::error::{Error, Result};
use std::path::Path;

/// The header names one column may have, each with the factor that turns
/// its unit into SI.
pub type Units = &'static [(&'static str, f64)];

/// A parsed trace: the values in SI, the header name each column matched,
/// and each row's line number and text (for the callers' own errors).
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The first column [SI].
    pub first: Vec<f64>,
    /// The second column [SI].
    pub second: Vec<f64>,
    /// The header names the two columns matched.
    pub names: [&'static str; 2],
    /// Line number (from 1) and text of each row.
    pub rows: Vec<(usize, String)>,
}

/// The error for `row` (e.g. "line 12") of the trace at `path`.
pub fn bad_row(path: &Path, row: String, value: String, allowed: String) -> Error {
    Error::Invalid {
        path: path.to_path_buf(),
        field: row,
        value,
        allowed,
    }
}

/// The names of `units` for a message: "`a`, `b`".
fn known(units: Units) -> String {
    units
        .iter()
        .map(|(n, _)| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Parse `text` (the file at `path`): a header whose two names are among
/// `units[0]` and `units[1]` (described as `what[0]` and `what[1]` in
/// errors), then rows of two finite numbers. Blank lines and lines
/// starting with `#` are skipped; a UTF-8 byte-order mark is allowed.
pub fn parse(text: &str, path: &Path, units: [Units; 2], what: [&str; 2]) -> Result<Columns> {
    let bad = |row: String, value: String, allowed: String| bad_row(path, row, value, allowed);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines.next().ok_or_else(|| {
        bad(
            "header".into(),
            "(empty file)".into(),
            "a header line, then the trace".into(),
        )
    })?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let [first, second] = names.as_slice() else {
        return Err(bad(
            format!("line {hline} (header)"),
            header.into(),
            format!(
                "two columns: the {} ({}) and the {} ({})",
                what[0],
                known(units[0]),
                what[1],
                known(units[1])
            ),
        ));
    };
    let mut matched = [("", 1.0); 2];
    for (col, name) in [first, second].into_iter().enumerate() {
        matched[col] = *units[col].iter().find(|(n, _)| n == name).ok_or_else(|| {
            bad(
                format!("line {hline} (header), column {}", col + 1),
                (*name).into(),
                format!("the {} column with its unit: {}", what[col], known(units[col])),
            )
        })?;
    }
    let mut out = Columns {
        first: Vec::new(),
        second: Vec::new(),
        names: [matched[0].0, matched[1].0],
        rows: Vec::new(),
    };
    for (line, l) in lines {
        let cells: Vec<&str> = l.split(',').map(str::trim).collect();
        let number = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
        let [a, b] = cells.as_slice() else {
            return Err(bad(
                format!("line {line}"),
                l.into(),
                format!("two values: {}, {}", what[0], what[1]),
            ));
        };
        let (Some(a), Some(b)) = (number(a), number(b)) else {
            return Err(bad(format!("line {line}"), l.into(), "two finite numbers".into()));
        };
        out.first.push(a * matched[0].1);
        out.second.push(b * matched[1].1);
        out.rows.push((line, l.to_string()));
    }
    Ok(out)
}
