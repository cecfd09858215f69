//! The *Wobble tolerance* section of a friction-hoist report and its
//! summary row: the admissible equal tolerance and the per-order plan on the
//! governing criterion with the required margin, admissible values rounded
//! down (`analysis::specification`).

use crate::analysis::specification::Specification;
use crate::output::{floor_text, num};
use std::fmt::Write as _;

/// The file stem of the tolerance chart.
pub const CHART: &str = "tolerance_by_load";

/// The per-order plan in words: "B₁ = 10.000 (search bound) / B₂ = 0.517 / …".
fn plan_text(s: &Specification) -> String {
    let p = s.per_order();
    if p.is_empty() {
        return "none found".into();
    }
    p.iter()
        .map(|&(m, b, at_bound)| {
            format!(
                "B{m} = {} mm{}",
                floor_text(b, 3),
                if at_bound { " (at its search bound)" } else { "" }
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The summary row.
pub fn summary_row(spec: Option<&Specification>, error: Option<&str>) -> String {
    match (spec, error) {
        (Some(s), _) => format!(
            "| wobble tolerance (sheave runout per order) | – | equal B ≤ {} mm on every order, or per order {}, keep the governing criterion ≤ {} mm ({} % margin below {} mm; details under *Wobble tolerance*) |\n",
            s.equal_mm.map_or("–".into(), |b| floor_text(b, 3)),
            plan_text(s),
            num(s.required_mm),
            num(s.margin_percent),
            num(s.criterion.threshold_mm)
        ),
        (None, Some(e)) => format!("| wobble tolerance (sheave runout per order) | – | could not be solved: {e} |\n"),
        (None, None) => String::new(),
    }
}

/// The section.
pub fn section(study_name: &str, spec: Option<&Specification>, error: Option<&str>) -> String {
    let mut o = String::new();
    let Some(s) = spec else {
        if let Some(e) = error {
            let _ = writeln!(
                o,
                "\n## Wobble tolerance\n\nThe tolerance specification could not be solved: {e}."
            );
        }
        return o;
    };
    let _ = writeln!(
        o,
        "\n## Wobble tolerance\n\nThe sheave wobble each order may have, on the governing criterion ({}), with the required margin `criteria.tolerance_margin_percent` = {} % (default 10 %): the tolerances keep the worst case at most {} mm. The response is linear in the wobble, so the worst case at an equal tolerance B on every order is B/A times the load sweep's W(M) at A = {} mm, and the admissible equal tolerance is B_eq = (1 − m)·Y_thr·A / max_M W(M) over the operating range (not limited by `design.tolerance_mm`). The per-order plan (docs/model.md eq. ({})) maximises Σ_m w_m log B_m with the weights `criteria.tolerance_weights` = {} within `design.tolerance_mm` = [{}, {}] mm: the budget goes where it costs the rope least, and an order the rope barely feels gets a large tolerance; a larger weight gives an order a larger share, and a value marked \"at its search bound\" is limited by that range, not by the rope. Admissible values are printed rounded down.\n",
        s.criterion.title(),
        num(s.margin_percent),
        num(s.required_mm),
        num(s.criterion.amplitude_mm),
        if s.plan.exact.is_some() { "48b" } else { "48" },
        s.weights.iter().map(|w| num(*w)).collect::<Vec<_>>().join(", "),
        num(s.bounds_mm.0),
        num(s.bounds_mm.1)
    );
    let _ = writeln!(
        o,
        "| specification | tolerance [mm] | {} [mm] | where |\n|---|---|---:|---|",
        if s.plan.exact.is_some() {
            "worst case at it"
        } else {
            "worst case at it (the plan: the bound Σ_m g_m B_m)"
        }
    );
    if let (Some(b), Some(at)) = (s.equal_mm, s.equal_binding_load_kg) {
        let _ = writeln!(
            o,
            "| equal tolerance on every order | {} | {:.2} | {} kg |",
            floor_text(b, 3),
            s.required_mm,
            num(at)
        );
    }
    let worst = s.plan_worst();
    let _ = writeln!(
        o,
        "| per-order plan ({}) | {} | {} | {} |",
        if s.plan.exact.is_some() {
            "exact on the phase envelope, by constraint generation"
        } else {
            "Σ_m g_m B_m at the study's phases"
        },
        plan_text(s),
        worst.map_or("–".into(), |w| format!("{:.2}", w.0)),
        worst.map_or("–".into(), |w| format!("{} kg", num(w.1)))
    );
    o.push_str(&super::figure(
        "admissible equal wobble tolerance per payload",
        CHART,
        &format!(
            "{study_name}: the largest equal tolerance that keeps each payload's worst case on the governing criterion within the margin; the specified value is the lowest point (horizontal line). Payloads near a resonance set it."
        ),
    ));
    o
}
