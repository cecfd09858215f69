//! `[reference]`: the sources, the published values and the sources'
//! remedies a report shows.

use super::Checker;
use crate::error::Result;

/// The `[reference]` section: every published value names a listed source
/// and an engine quantity of the hoist kind.
pub(super) fn reference(
    c: &Checker,
    raw: &crate::study::file::ReferenceSection,
    kind: crate::study::HoistKind,
    excited: &[u32],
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
    let mut remedies = Vec::new();
    for (i, r) in raw.remedy.iter().enumerate() {
        let field = |k: &str| format!("reference.remedy[{i}].{k}");
        if kind != crate::study::HoistKind::Friction {
            return c.fail(
                &field("source"),
                format!("{:?}", r.source),
                "a friction-hoist entry: a remedy is a preload judged on the load sweep",
            );
        }
        if !sources.iter().any(|s| s.label == r.source.trim()) {
            let labels: Vec<&str> = sources.iter().map(|s| s.label.as_str()).collect();
            return c.fail(
                &field("source"),
                format!("{:?}", r.source),
                format!(
                    "must be the label of a [[reference.sources]] entry: {}",
                    labels.join(", ")
                ),
            );
        }
        let kg = c.positive(&field("added_preload_kg"), r.added_preload_kg)?;
        if r.orders.is_empty() {
            return c.fail(&field("orders"), "[]", "must list at least one order");
        }
        let mut orders = Vec::new();
        for (j, &m) in r.orders.iter().enumerate() {
            let f = format!("{}[{j}]", field("orders"));
            let m = c.in_range(&f, m, 1, 50)? as u32;
            if !excited.contains(&m) {
                return c.fail(
                    &f,
                    m,
                    format!("must be an order with a non-zero excitation amplitude: {excited:?}"),
                );
            }
            orders.push(m);
        }
        remedies.push(crate::study::Remedy {
            source: r.source.trim().into(),
            description: r.description.clone(),
            added_preload_kg: kg,
            orders,
        });
    }
    let compare_phase_laws = raw.compare_phase_laws.unwrap_or(false);
    if compare_phase_laws && kind != crate::study::HoistKind::DrumWinder {
        return c.fail(
            "reference.compare_phase_laws",
            "true",
            "is for drum winders (their per-order span runs); a friction hoist's report has no phase-law comparison",
        );
    }
    Ok(crate::study::Reference {
        sources,
        published,
        remedies,
        compare_phase_laws,
    })
}
