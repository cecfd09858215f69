//! Report sections shared by both hoist kinds: the summary table of the
//! verdicts, the rope-tension section with the rule provenance, and the
//! design-search section.

use crate::analysis::design::DesignSearches;
use crate::analysis::{Outcome, Status, TensionSection, Verdict, status_text};
use crate::limits::SafetySource;
use crate::output::num;
use crate::study::Study;
use std::fmt::Write as _;

/// The verdict as printed in a table: symbol and word, PASS and FAIL
/// bold (the HTML colours them: `report::html`).
pub fn status_cell(s: Status) -> String {
    match s {
        Status::NotChecked => format!("{} {}", s.symbol(), s.label()),
        Status::Pass | Status::Fail | Status::Unchecked => format!("**{} {}**", s.symbol(), s.label()),
    }
}

/// The summary: the overall verdict, then one row per criterion and the
/// `extra` rows (e.g. the recommended design change).
pub fn summary(verdicts: &[Verdict], extra: &str) -> String {
    let mut o = String::from("## Summary\n\n");
    let failed: Vec<&str> = verdicts
        .iter()
        .filter(|v| v.status == Status::Fail)
        .map(|v| v.title.as_str())
        .collect();
    let checked = verdicts.iter().filter(|v| v.status.checked()).count();
    let unchecked: Vec<&str> = verdicts
        .iter()
        .filter(|v| v.status == Status::Unchecked)
        .map(|v| v.title.as_str())
        .collect();
    let _ = match Outcome::of(verdicts) {
        Outcome::Pass => writeln!(
            o,
            "**Overall: ✔ PASS**: all {checked} checked criteria pass ({} not checked: not asked for by the study).\n",
            verdicts.len() - checked
        ),
        Outcome::CriterionFails => writeln!(
            o,
            "**Overall: ✘ FAIL**: {} of {checked} checked criteria fail: {}.\n",
            failed.len(),
            failed.join("; ")
        ),
        Outcome::Unchecked => writeln!(
            o,
            "**Overall: ⚠ NOT CHECKED**: {} the study asks for could not be checked (the row says why and what to add): {}. {}.\n",
            if unchecked.len() == 1 {
                "1 criterion".to_string()
            } else {
                format!("{} criteria", unchecked.len())
            },
            unchecked.join("; "),
            match checked {
                0 => "No criterion was checked".to_string(),
                1 => "The 1 checked criterion passes".to_string(),
                n => format!("The {n} checked criteria pass"),
            }
        ),
    };
    headline_amplitude(&mut o, verdicts);
    o.push_str("| criterion | verdict | detail |\n|---|---|---|\n");
    for v in verdicts {
        let mut detail = v.detail.clone();
        if let Some(r) = &v.reason {
            if !detail.is_empty() {
                detail.push_str("; ");
            }
            detail.push_str(r);
        }
        let _ = writeln!(o, "| {} | {} | {} |", v.title, status_cell(v.status), detail);
    }
    o.push_str(extra);
    o
}

/// The largest amplitude the amplitude verdicts judged, when more than one
/// judges it (the analysis loads and the load sweep of a friction hoist,
/// the spans of a drum winder): the headline is the governing case over
/// them together.
fn headline_amplitude(o: &mut String, verdicts: &[Verdict]) {
    let amplitude = |v: &&Verdict| {
        v.unit == "mm" && (v.criterion == "amplitude" || v.criterion.ends_with("_amplitude")) && v.status.checked()
    };
    let judged: Vec<&Verdict> = verdicts.iter().filter(amplitude).collect();
    let worst = judged
        .iter()
        .filter_map(|v| v.value.map(|x| (x, *v)))
        .max_by(|a, b| a.0.total_cmp(&b.0));
    if let (true, Some((x, v))) = (judged.len() > 1, worst) {
        let _ = writeln!(
            o,
            "Largest amplitude judged, over {} together: **{x:.2} mm**{}, from {}.\n",
            judged
                .iter()
                .map(|v| where_judged(&v.criterion))
                .collect::<Vec<_>>()
                .join(" and "),
            v.limit.map_or(String::new(), |l| format!(" against {} mm", num(l))),
            where_judged(&v.criterion)
        );
    }
}

/// What an amplitude verdict judges, by its id.
fn where_judged(criterion: &str) -> String {
    match criterion {
        "amplitude" => "the analysis loads".into(),
        "sweep_amplitude" => "the load sweep".into(),
        "vertical_amplitude" => "the vertical rope".into(),
        other => format!("the {}", other.trim_end_matches("_amplitude").replace('_', " ")),
    }
}

/// "Rope tensions and rule provenance": the tensions of the baseline, both
/// readings of a permitted static tension, and the safety rule used.
pub fn tension_section(study: &Study, t: &TensionSection) -> String {
    let c = &t.baseline;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Rope tensions and rule provenance\n\nAt the head sheave, per head rope unless stated, heaviest operating payload, both directions (docs/model.md eqs. (6)–(7)){}.\n\n| quantity | value |\n|---|---|\n| max quasistatic rope tension (accelerating) | {:.2} kN |\n| max static rope tension | {:.2} kN |\n| total static tension of one side ({}) | {:.2} kN |\n| static tension difference (loaded against empty) | {:.2} kN |\n| maximum suspended length H | {:.1} m |",
        if c.heaviest_rope_factor > 1.0 {
            format!(
                "; per rope means the heaviest rope, {:.3} × the mean ({}); the side totals are of the mean",
                c.heaviest_rope_factor,
                if study.rope_tension_factors.is_empty() {
                    "rope tension deviation, eq. (53)"
                } else {
                    "its measured factor, eq. (54e)"
                }
            )
        } else {
            String::new()
        },
        c.max_rope_tension_n / 1e3,
        c.max_static_rope_tension_n / 1e3,
        match study.ropes.head_ropes {
            1 => "1 rope".to_string(),
            n => format!("{n} ropes"),
        },
        c.side_static_total_n / 1e3,
        c.static_difference_n / 1e3,
        c.suspended_length_m
    );
    if let (Some(s), Some(d)) = (c.slip_factor_static, c.slip_factor_dynamic) {
        let _ = writeln!(
            o,
            "| slip factor of the friction drive, static (at rest) | {s:.3} |\n| slip factor of the friction drive, dynamic (accelerating and decelerating) | {d:.3} |"
        );
    }
    if let (Some(f), Some(s)) = (c.safety_factor_static, c.safety_factor_dynamic) {
        let _ = writeln!(
            o,
            "| rope safety factor, static (F_b / max static tension) | {f:.3} |\n| rope safety factor, dynamic (F_b / max quasistatic tension) | {s:.3} |"
        );
    }
    if let (Some((limit, _)), Some(readings)) = (
        study.limits.permitted_static_tension,
        &t.permitted_static_tension_readings,
    ) {
        let _ = writeln!(
            o,
            "\nBoth readings of the permitted static tension {:.0} kN (docs/model.md eq. (44) and §13.1):\n\n| reading | compared value [kN] | margin [kN] | verdict |\n|---|---|---|---|",
            limit / 1e3
        );
        for r in readings {
            let _ = writeln!(
                o,
                "| {} | {:.2} | {:.2} | {} |",
                r.description,
                r.value_kn,
                r.margin_kn,
                status_cell(if r.passes { Status::Pass } else { Status::Fail })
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

/// "name ±margin unit; …" of a design's tension constraints ("–" if none).
fn tension_margins(c: Option<&crate::limits::TensionCheck>) -> String {
    let items: Vec<String> = c
        .map(|c| {
            c.constraints
                .iter()
                .map(|k| {
                    format!(
                        "{} {:+.2}{}",
                        k.name.replace('_', " "),
                        k.margin,
                        if k.unit.is_empty() {
                            String::new()
                        } else {
                            format!(" {}", k.unit)
                        }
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

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

fn orders_text(orders: &[u32], combined: bool) -> String {
    let list: Vec<String> = orders.iter().map(u32::to_string).collect();
    if combined {
        format!("{} alone and together", list.join(", "))
    } else {
        list.join(", ")
    }
}

/// The summary row with the recommended design change, and the "Design
/// optimisation" section.
pub fn design_section(s: &DesignSearches, rec: &[crate::analysis::recommend::Recommendation]) -> (String, String) {
    let judged = match &s.narrowed {
        None => format!(
            "the study's governing criterion ({}) at each threshold searched",
            s.criterion.what()
        ),
        Some(n) => format!(
            "narrowed to {}, a stated exception: the governing criterion judges {}, so these changes do not address it",
            n.text(),
            s.criterion.what()
        ),
    };
    let mut o = format!(
        "\n## Design optimisation\n\nThe amplitude criterion of the searches is the worst case over the operating load range of {judged}; the tension criteria are those of the summary, evaluated again for each design (docs/model.md §12). Statuses are values: already feasible, converged (the preload search), resolved (the multi-variable search: the cheapest design on its grid refined to the stated resolution), evaluation limit, infeasible within bounds.\n",
    );
    if !s.preload.is_empty() {
        let _ = writeln!(
            o,
            "\n### Smallest added preload\n\nThe smallest preload at which the slip factors hold (by bisection, where the study checks them) starts a parallel scan of the preload added to both conveyances; the first passing bracket is refined with Brent's method, and the answer is the smallest evaluated passing preload (docs/model.md §12). {}\n\n| threshold [mm] | orders | status | added preload [kg] | worst case [mm] | margin [mm] | max rope tension before → after [kN] | tension margins after | binding constraint |\n|---|---|---|---|---|---|---|---|---|",
            scan_text(&s.preload)
        );
        let mut charts = String::new();
        for p in &s.preload {
            let t = num(p.threshold_mm);
            let _ = writeln!(
                o,
                "| {t} | {} | {} | {} | {} | {} | {:.2} → {} | {} | {} |",
                orders_text(&p.orders, p.combined),
                status_text(&p.status),
                opt(p.added_preload_kg, 0),
                opt(p.worst_case_mm, 2),
                opt(p.amplitude_margin_mm, 2),
                p.max_rope_tension_kn_before,
                opt(p.max_rope_tension_kn_after, 2),
                tension_margins(p.tension_after.as_ref()),
                p.binding_constraint.as_deref().unwrap_or("–")
            );
            charts.push_str(&super::figure(
                &format!("preload curve at {t} mm"),
                &format!("preload_curve_{t}mm"),
                "Worst case against added preload with the threshold; rope tension with its limits. Read the chosen preload where the curve first stays under the threshold.",
            ));
        }
        o.push_str(&charts);
    }
    if !s.design.is_empty() {
        let preload = if s
            .design_space
            .variables
            .iter()
            .any(|v| v.0 == crate::optimize::design::Variable::AddedPreload)
        {
            "The preload is not searched: at each catenary length and speed the cheapest added preload that passes is read off that design's load sweep continued by the preload range (a preload is a shift of the load, eq. (54c); exact on the design's load grid, `design.load_step_kg` shortened to divide the payload range), above the slip factors' bound; a design that needs more than the study's own design does at any threshold costs more than it and is reported as not passing up to that preload."
        } else {
            "The added preload stays at the study's (no `design.added_preload_kg` range)."
        };
        let _ = writeln!(
            o,
            "\n### Multi-variable design\n\nCost J = w_p·Δp/1000 kg + w_L·|ΔL_c| + w_v·max(0, v₀ − v) (docs/model.md eq. (49)). {preload} The catenary length and speed are searched on a grid (`design.contour_points` per variable) refined, each cell split at its middle, to the stated resolution wherever the cost can still fall below the best found (eq. (50a)). What the resolution guarantees: no cell wider than it can hold a cheaper passing design; what it does not: a passing window narrower than the resolution can be missed. When neither the study's design nor the grid passes, the designs where a resonance crossing meets an edge of the load range at zero added preload (the search's seeds, docs/model.md §12) are evaluated first, so that a window between two crossings is probed before the search says that nothing passes. The design evaluations run the accelerating stages by the Magnus path (eq. (33e), every load of a design sharing one series, eq. (33f)), within about 1.5·10⁻⁶ of the study's solver; a design within that of the threshold could be judged either way. The answer is the cheapest design evaluated feasible, its preload re-solved on the sweep's load grid to `design.preload_tolerance_kg` with the study's solver (the confirmed worst).\n\n| threshold [mm] | status | resolution | added preload [kg] | catenary length [m] | max speed [m/s] | worst case [mm] | confirmed worst [mm] | cost J | tension margins | evaluations |\n|---|---|---|---|---|---|---|---|---|---|---|"
        );
        let mut charts = String::new();
        for d in &s.design {
            let t = num(d.threshold_mm);
            let b = d.best.as_ref();
            let _ = writeln!(
                o,
                "| {t} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                status_text(&d.status),
                crate::analysis::design_search::resolution_text(&d.resolution),
                opt(b.map(|b| b.design.added_preload_kg), 0),
                opt(b.map(|b| b.design.catenary_length_m), 2),
                opt(b.map(|b| b.design.max_speed_m_per_s), 2),
                opt(b.and_then(|b| b.worst_mm), 2),
                opt(d.confirmation.as_ref().and_then(|c| c.worst_case_mm), 2),
                opt(b.map(|b| b.cost), 3),
                tension_margins(b.and_then(|b| b.tension.as_ref())),
                d.evaluations
            );
            if d.contour_grid.axes.is_some() {
                charts.push_str(&super::figure(
                    &format!("design map at {t} mm"),
                    &format!("design_contour_{t}mm"),
                    crate::chart::design::CAPTION,
                ));
            }
            if d.resolution.len() == 1 {
                charts.push_str(&super::figure(
                    &format!("design search at {t} mm"),
                    &format!("design_search_{t}mm"),
                    crate::chart::design::PROFILE_CAPTION,
                ));
            }
        }
        for d in s.design.iter().filter(|d| !d.seeds.is_empty()) {
            let _ = writeln!(
                o,
                "\nAt {} mm the grid held no passing design: its {} crossing-edge designs were evaluated before the refinement (optimization.json lists them).",
                num(d.threshold_mm),
                d.seeds.len()
            );
        }
        o.push_str(&charts);
    }
    let row = recommendation_row(s, rec);
    if !rec.is_empty() {
        let mut table = String::from(
            "\n### Recommended design change\n\nOne change per threshold: the cheapest passing answer of the searches below by the study's cost weights (a preload alone costs w_p·Δp/1000 kg), with the status of the search that found it and the margin it keeps on the searches' criterion. The first row answers the study's question (its own threshold on the governing criterion); the other rows answer other questions and say which. The other answers of the searches are alternatives.\n\n| threshold [mm] | recommended change | status | worst [mm] | margin [mm] | criterion of the searches |\n|---:|---|---|---:|---:|---|\n",
        );
        for r in rec {
            let _ = writeln!(
                table,
                "| {} | {} | {} | {} | {} | {} |",
                num(r.threshold_mm),
                r.change,
                r.status,
                opt(r.worst_mm, 2),
                r.margin_mm.map_or("–".into(), |m| format!("{m:+.2}")),
                r.criterion
            );
        }
        let at = o.find("\n### ").unwrap_or(o.len());
        o.insert_str(at, &table);
    }
    (row, o)
}

/// The summary row of the recommended design change: the answer at the
/// study's threshold on the governing criterion, with its margin and its
/// study file, then the other thresholds' answers, each named as such.
fn recommendation_row(s: &DesignSearches, rec: &[crate::analysis::recommend::Recommendation]) -> String {
    use crate::analysis::recommend::Outcome;
    if rec.is_empty() {
        return String::new();
    }
    let margin = |r: &crate::analysis::recommend::Recommendation| match (r.worst_mm, r.margin_mm) {
        (Some(w), Some(m)) => format!("; worst {w:.2} mm, margin {m:+.2} mm"),
        _ => String::new(),
    };
    let head = match crate::analysis::recommend::governing(rec) {
        Some(r) => format!(
            "{} ({}{}){}",
            r.change,
            r.status,
            margin(r),
            if r.outcome == Outcome::Change {
                "; the study with it applied: [`recommended.toml`](recommended.toml)"
            } else {
                ""
            }
        ),
        None => match &s.narrowed {
            Some(n) => format!(
                "none for the governing criterion: the searches judge {} only, so their changes do not address it",
                n.text()
            ),
            None => format!(
                "none for the governing criterion: no search at the study's threshold {} mm",
                num(s.criterion.threshold_mm)
            ),
        },
    };
    let others: Vec<String> = rec
        .iter()
        .filter(|r| !r.governing)
        .map(|r| format!("{} mm: {} ({})", num(r.threshold_mm), r.change, r.status))
        .collect();
    format!(
        "| recommended design change | – | {head}{} (details under *Design optimisation*) |\n",
        if others.is_empty() {
            String::new()
        } else {
            format!(
                ". Not the study's question (other thresholds or orders, see the table): {}",
                others.join("; ")
            )
        }
    )
}

/// How the preload scans ran, in words.
fn scan_text(results: &[crate::analysis::design::PreloadResult]) -> String {
    let Some(p) = results.iter().find(|p| p.amplitude_status.is_some()) else {
        return String::new();
    };
    if p.load_shift {
        format!(
            "A preload adds to the conveyance what a payload adds, and the catenary depends on the load only through its tension, so the worst case at preload p is the load sweep shifted by p (eq. (54c)): one sweep continued by the largest preload gives every scan point on the load grid, every {} kg. The answer holds on that grid; a passing window of preloads narrower than {} kg can be missed, and the slip bound (when off the grid) and the refinement within the first passing bracket run a sweep per point.",
            num(p.scan_step_kg),
            num(p.scan_step_kg)
        )
    } else {
        format!(
            "The scan runs every {} kg with a load sweep per point (the load grid is not uniform, or the preload bounds are off it); a passing window of preloads narrower than the scan step can be missed.",
            num(p.scan_step_kg)
        )
    }
}
