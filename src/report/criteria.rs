//! Report sections on the rope-tension criteria and the design optimiser,
//! shared by the friction-hoist and drum-winder reports: the summary rows
//! with PASS / FAIL / NOT CHECKED, the rule provenance table, and the
//! design-optimisation section built from the `optimization.json` values.

use crate::limits::{SafetySource, StaticReading, both_readings, check};
use crate::study::Study;
use std::fmt::Write as _;

fn verdict(pass: bool) -> &'static str {
    if pass { "PASS" } else { "FAIL" }
}

/// The summary-table rows of the rope-tension criteria of the baseline
/// design, and whether any checked one fails.
pub fn tension_rows(study: &Study) -> (String, bool) {
    let c = check(study, 0.0);
    let l = &study.limits;
    let mut o = String::new();
    match (c.get("rope_safety_factor"), &l.safety) {
        (Some(sf), Some(src)) => {
            let from = match src {
                SafetySource::Rule(r) => format!(
                    "rule `{}` ({}, {}: {} at H = {:.0} m){}",
                    r.id,
                    r.jurisdiction,
                    r.service,
                    r.formula(),
                    c.suspended_length_m,
                    if r.verified {
                        ""
                    } else {
                        "; **UNVERIFIED rule**, see Rule provenance"
                    }
                ),
                SafetySource::Given { .. } => "given in the study file".into(),
            };
            let _ = writeln!(
                o,
                "| rope safety factor ≥ {:.3} | **{}** | F_b / max rope tension = {:.0} kN / {:.2} kN = {:.3} (margin {:+.3}; static {:.3}); required factor {from} |",
                sf.limit,
                verdict(sf.passes),
                l.minimum_breaking_force.unwrap_or(f64::NAN) / 1e3,
                c.max_rope_tension_n / 1e3,
                sf.value,
                sf.margin,
                c.safety_factor_static.unwrap_or(f64::NAN),
            );
        }
        _ => {
            let _ = writeln!(
                o,
                "| rope safety factor | NOT CHECKED | no `criteria.rope_minimum_breaking_force_n` with a `safety_factor_rule` or `required_safety_factor`; max rope tension {:.2} kN per rope |",
                c.max_rope_tension_n / 1e3
            );
        }
    }
    match l.permitted_static_tension {
        Some((limit, reading)) => {
            let [total, rope] = both_readings(&c, limit);
            let checked: Vec<_> = match reading {
                StaticReading::SideTotal => vec![&total],
                StaticReading::PerRope => vec![&rope],
                StaticReading::Both => vec![&total, &rope],
            };
            let pass = checked.iter().all(|r| r.passes);
            let _ = writeln!(
                o,
                "| static tension ≤ {:.0} kN (read as {}) | **{}** | machine total of one side {:.2} kN (margin {:.2} kN); per rope, max quasistatic {:.2} kN (margin {:.2} kN) |",
                limit / 1e3,
                match reading {
                    StaticReading::SideTotal => "side total",
                    StaticReading::PerRope => "per rope",
                    StaticReading::Both => "side total and per rope",
                },
                verdict(pass),
                total.value_kn,
                total.margin_kn,
                rope.value_kn,
                rope.margin_kn
            );
        }
        None => {
            let _ = writeln!(
                o,
                "| static tension | NOT CHECKED | no `criteria.permitted_static_tension_n`; side total {:.2} kN |",
                c.side_static_total_n / 1e3
            );
        }
    }
    match c.get("static_tension_difference") {
        Some(d) => {
            let _ = writeln!(
                o,
                "| static tension difference ≤ {:.0} kN | **{}** | {:.2} kN, loaded against empty conveyance (margin {:.2} kN) |",
                d.limit,
                verdict(d.passes),
                d.value,
                d.margin
            );
        }
        None => {
            let _ = writeln!(
                o,
                "| static tension difference | NOT CHECKED | no `criteria.permitted_static_tension_difference_n`; computed {:.2} kN |",
                c.static_difference_n / 1e3
            );
        }
    }
    (o, !c.passes())
}

/// "Rope tensions and rule provenance": the tensions of the baseline, both
/// readings of a permitted static tension, and every safety rule used.
pub fn tension_section(study: &Study) -> String {
    let c = check(study, 0.0);
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Rope tensions and rule provenance\n\nAt the head sheave, per head rope unless stated, full operating payload, both directions (P16 eq. 30).\n\n| quantity | value |\n|---|---|\n| max quasistatic rope tension (accelerating) | {:.2} kN |\n| max static rope tension | {:.2} kN |\n| total static tension of one side ({} ropes) | {:.2} kN |\n| static tension difference (loaded against empty) | {:.2} kN |\n| maximum suspended length H | {:.1} m |",
        c.max_rope_tension_n / 1e3,
        c.max_static_rope_tension_n / 1e3,
        study.ropes.head_ropes,
        c.side_static_total_n / 1e3,
        c.static_difference_n / 1e3,
        c.suspended_length_m
    );
    if let Some((limit, _)) = study.limits.permitted_static_tension {
        let _ = writeln!(
            o,
            "\nBoth readings of the permitted static tension {:.0} kN (physics.md §2.4: P16's \"permitted maximum tension of a rope 900 kN\" fits the machine total of one side):\n\n| reading | compared value [kN] | margin [kN] | verdict |\n|---|---|---|---|",
            limit / 1e3
        );
        for r in both_readings(&c, limit) {
            let _ = writeln!(
                o,
                "| {} | {:.2} | {:.2} | {} |",
                r.description,
                r.value_kn,
                r.margin_kn,
                verdict(r.passes)
            );
        }
    }
    match &study.limits.safety {
        Some(SafetySource::Rule(r)) => {
            let _ = writeln!(
                o,
                "\n| rule | jurisdiction | hoist | service | required factor | source | verified |\n|---|---|---|---|---|---|---|\n| `{}` | {} | {} | {} | {} | {} | {} |",
                r.id,
                r.jurisdiction,
                r.winder,
                r.service,
                r.formula(),
                r.source,
                if r.verified {
                    "yes"
                } else {
                    "**NO: not checked against the regulation text**"
                }
            );
        }
        Some(SafetySource::Given { factor }) => {
            let _ = writeln!(
                o,
                "\nRequired safety factor {factor} as given in the study file (no rule)."
            );
        }
        None => {
            let _ = writeln!(o, "\nNo safety-factor rule is used (no minimum breaking force given).");
        }
    }
    o
}

/// "name ±margin unit; …" of a JSON list of constraints ("–" if none).
fn tension_margins(constraints: &serde_json::Value) -> String {
    let items: Vec<String> = constraints
        .as_array()
        .map(|cs| {
            cs.iter()
                .map(|c| {
                    format!(
                        "{} {:+.2}{}",
                        c["name"].as_str().unwrap_or("?").replace('_', " "),
                        c["margin"].as_f64().unwrap_or(f64::NAN),
                        c["unit"]
                            .as_str()
                            .filter(|u| !u.is_empty())
                            .map_or(String::new(), |u| format!(" {u}"))
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    if items.is_empty() {
        "–".into()
    } else {
        items.join("; ")
    }
}

fn num(v: &serde_json::Value) -> String {
    v.as_f64().map_or("–".into(), |x| format!("{x:.2}"))
}

/// An amplitude [mm] with three decimals (designs end on the threshold).
fn mm3(v: &serde_json::Value) -> String {
    v.as_f64().map_or("–".into(), |x| format!("{x:.3}"))
}

fn threshold(v: &serde_json::Value) -> String {
    crate::output::num(v.as_f64().unwrap_or(f64::NAN))
}

fn status(v: &serde_json::Value) -> String {
    v.as_str().unwrap_or("–").replace('_', " ")
}

/// The summary row with the recommended design change, and the
/// "Design optimisation" section, from the JSON entries of the preload
/// search and the multi-variable design.
pub fn design_section(preload: &[serde_json::Value], design: &[serde_json::Value]) -> (String, String) {
    let mut rec = Vec::new();
    let mut o = String::from(
        "\n## Design optimisation\n\nThe amplitude criterion of the optimiser is the worst case over the operating load range of the criterion orders (each alone, and all together when no orders are chosen), at the study's wobble amplitude; the tension criteria are those of the summary, re-evaluated for each design. Statuses are values: already feasible, converged, iteration limit, infeasible within bounds.\n",
    );
    if !preload.is_empty() {
        let _ = writeln!(
            o,
            "\n### Smallest added preload\n\nCoarse parallel scan of the added preload on both conveyances, the first passing bracket refined with Brent's method; the answer is the smallest evaluated passing preload.\n\n| threshold [mm] | orders | status | added preload [kg] | worst case [mm] | margin [mm] | max rope tension before → after [kN] | tension margins after | binding constraint |\n|---|---|---|---|---|---|---|---|---|"
        );
        let mut charts = String::new();
        for p in preload {
            let margins = tension_margins(&p["tension_after"]["constraints"]);
            let _ = writeln!(
                o,
                "| {} | {} | {} | {} | {} | {} | {} → {} | {margins} | {} |",
                threshold(&p["threshold_mm"]),
                p["orders"],
                status(&p["status"]),
                p["added_preload_kg"].as_f64().map_or("–".into(), |x| format!("{x:.0}")),
                mm3(&p["worst_case_mm"]),
                mm3(&p["amplitude_margin_mm"]),
                num(&p["max_rope_tension_kn_before"]),
                num(&p["max_rope_tension_kn_after"]),
                p["binding_constraint"].as_str().unwrap_or("–")
            );
            let t = crate::output::num(p["threshold_mm"].as_f64().unwrap_or(0.0));
            let _ = writeln!(
                charts,
                "\n![preload curve at {t} mm](preload_curve_{t}mm.svg)\n\n*Worst case against added preload with the threshold; rope tension with its limits. Read the chosen preload where the curve first stays under the threshold.*"
            );
            if let Some(kg) = p["added_preload_kg"].as_f64() {
                rec.push(match p["status"].as_str() {
                    Some("already_feasible") => format!("{t} mm: no preload needed"),
                    Some("converged") => format!("{t} mm: add {kg:.0} kg preload to each conveyance"),
                    _ => format!(
                        "{t} mm: preload alone cannot pass ({})",
                        p["binding_constraint"].as_str().unwrap_or("")
                    ),
                });
            } else {
                rec.push(format!(
                    "{t} mm: preload alone cannot pass ({})",
                    p["binding_constraint"].as_str().unwrap_or("")
                ));
            }
        }
        o.push_str(&charts);
    }
    if !design.is_empty() {
        let _ = writeln!(
            o,
            "\n### Multi-variable design\n\nCost J = w_p·Δp/1000 kg + w_L·|ΔL_c| + w_v·max(0, v₀ − v), minimised by Nelder–Mead with an exterior penalty from the cheapest feasible point of the contour grid; the answer is the cheapest design evaluated feasible, confirmed on the sweep's load grid.\n\n| threshold [mm] | status | added preload [kg] | catenary length [m] | max speed [m/s] | worst case [mm] | confirmed worst [mm] | cost J | tension margins | evaluations |\n|---|---|---|---|---|---|---|---|---|---|"
        );
        let mut charts = String::new();
        for d in design {
            let b = &d["best"];
            let _ = writeln!(
                o,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                threshold(&d["threshold_mm"]),
                status(&d["status"]),
                b["design"]["added_preload_kg"]
                    .as_f64()
                    .map_or("–".into(), |x| format!("{x:.0}")),
                num(&b["design"]["catenary_length_m"]),
                num(&b["design"]["max_speed_m_per_s"]),
                mm3(&b["worst_mm"]),
                mm3(&d["confirmation"]["worst_case_mm"]),
                b["cost"].as_f64().map_or("–".into(), |x| format!("{x:.3}")),
                tension_margins(&b["tension"]["constraints"]),
                d["evaluations"]
            );
            let t = crate::output::num(d["threshold_mm"].as_f64().unwrap_or(0.0));
            if d["contour_grid"]["axes"].is_array() {
                let _ = writeln!(
                    charts,
                    "\n![design map at {t} mm](design_contour_{t}mm.svg)\n\n*Worst-case amplitude over two design variables (darker is larger) with the threshold contour; designs on the light side of the solid line pass. The dashed path is the optimiser's evaluations.*"
                );
            }
            if b.is_object() {
                rec.push(format!(
                    "{t} mm, cheapest design: preload +{:.0} kg, L_c = {} m, v = {} m/s (J = {})",
                    b["design"]["added_preload_kg"].as_f64().unwrap_or(0.0),
                    num(&b["design"]["catenary_length_m"]),
                    num(&b["design"]["max_speed_m_per_s"]),
                    b["cost"].as_f64().map_or("–".into(), |x| format!("{x:.3}"))
                ));
            }
        }
        o.push_str(&charts);
    }
    let row = if rec.is_empty() {
        String::new()
    } else {
        format!("| recommended design change | – | {} |\n", rec.join("; "))
    };
    (row, o)
}
