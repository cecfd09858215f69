//! `[reference]`: the sources and the published values a report shows.

use super::Checker;
use crate::error::Result;

/// The `[reference]` section: every published value names a listed source
/// and an engine quantity of the hoist kind.
pub(super) fn reference(
    c: &Checker,
    raw: &crate::study::file::ReferenceSection,
    kind: crate::study::HoistKind,
) -> Result<crate::study::Reference> {
    let mut sources = Vec::new();
    for (i, r) in raw.sources.iter().enumerate() {
        if r.label.trim().is_empty() || r.citation.trim().is_empty() {
            return c.fail(
                &format!("reference.sources[{i}]"),
                format!("label {:?}, citation {:?}", r.label, r.citation),
                "needs a non-empty label and citation (authors, title, journal, year)",
            );
        }
        if sources.iter().any(|s: &crate::study::Source| s.label == r.label.trim()) {
            return c.fail(
                &format!("reference.sources[{i}].label"),
                format!("{:?}", r.label),
                "must differ from the labels of the other sources",
            );
        }
        sources.push(crate::study::Source {
            label: r.label.trim().into(),
            citation: r.citation.trim().into(),
            doi: r.doi.clone(),
        });
    }
    let allowed = crate::study::Published::quantities(kind);
    let mut published = Vec::new();
    for (i, p) in raw.published.iter().enumerate() {
        if !sources
            .iter()
            .any(|s: &crate::study::Source| s.label == p.source.trim())
        {
            let labels: Vec<&str> = sources.iter().map(|s| s.label.as_str()).collect();
            return c.fail(
                &format!("reference.published[{i}].source"),
                format!("{:?}", p.source),
                format!(
                    "must be the label of a [[reference.sources]] entry: {}",
                    labels.join(", ")
                ),
            );
        }
        if !allowed.contains(&p.quantity.as_str()) {
            return c.fail(
                &format!("reference.published[{i}].quantity"),
                format!("{:?}", p.quantity),
                format!("must be one of: {}", allowed.join(", ")),
            );
        }
        if !(p.value.is_finite() && p.value != 0.0) {
            return c.fail(
                &format!("reference.published[{i}].value"),
                p.value,
                "must be a finite, non-zero number",
            );
        }
        published.push(crate::study::Published {
            source: p.source.trim().into(),
            quantity: p.quantity.clone(),
            value: p.value,
            description: p.description.clone(),
            note: p.note.clone(),
        });
    }
    Ok(crate::study::Reference { sources, published })
}
