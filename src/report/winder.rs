//! The report of a drum-winder run: `report.md` and `report.html`, the
//! per-order and tolerance CSVs and charts, `cases.csv` and `summary.json`.

use crate::analysis::span_loads::admissible_amplitude;
use crate::analysis::winder::{AnyPhase, TOLERANCE_BOUNDS_MM, WinderRun};
use crate::analysis::winder_design::WinderDesign;
use crate::chart::{self, figures};
use crate::error::Result;
use crate::model::span::FarEnd;
use crate::optimize::tolerance::Status;
use crate::output::{Csv, num};
use crate::study::Study;
use crate::sweep::orders::{OrderSet, distance_proportion};
use std::fmt::Write;
use std::path::Path;

fn stem(set: &OrderSet) -> String {
    format!("{}_{}", set.span.name(), set.direction.name())
}

/// The engine value of a published quantity of a drum winder.
fn engine_value(run: &WinderRun, threshold: f64, quantity: &str) -> Option<f64> {
    if let Some(s) = run.sets.iter().find(|s| quantity == format!("{}_total_mm", stem(s))) {
        return Some(s.summed_max().0 * 1e3);
    }
    let span = quantity.strip_suffix("_admissible_b_mm")?;
    let b = run
        .sets
        .iter()
        .filter(|s| s.span.name() == span)
        .map(|s| admissible_amplitude(s, threshold))
        .fold(f64::INFINITY, f64::min);
    b.is_finite().then_some(b * 1e3)
}

/// The vertical rope lengths l_v the cycle runs between [m]: from l₀ by
/// the travel, down when lifting, up when lowering.
fn vertical_range(study: &Study) -> (f64, f64) {
    let (l0, s) = (study.ropes.vertical_length0, study.profile.travel());
    match study.ropes.direction {
        crate::model::tension::Direction::Lifting => (l0 - s, l0),
        crate::model::tension::Direction::Lowering => (l0, l0 + s),
    }
}

fn orders_csv(set: &OrderSet) -> Csv {
    let mut cols: Vec<String> = vec!["time_s".into(), "length_m".into()];
    for (o, _) in &set.orders {
        cols.push(format!("order{}_mm", o.m));
    }
    cols.push("sum_of_orders_mm".into());
    cols.push("combined_mm".into());
    let refs: Vec<&str> = cols.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&refs);
    let sum = set.summed_at_study();
    for (k, s) in set.combined.history.iter().enumerate().take(sum.len()) {
        let mut row = vec![format!("{:.4}", s.t), format!("{:.4}", s.length)];
        for (_, r) in &set.orders {
            row.push(format!("{:.6}", r.history[k].midspan * 1e3));
        }
        row.push(format!("{:.6}", sum[k] * 1e3));
        row.push(format!("{:.6}", s.midspan * 1e3));
        csv.row(&row);
    }
    csv
}

fn tolerance_csv(set: &OrderSet, amplitudes: &[f64], spacing: f64) -> Csv {
    let mut cols: Vec<String> = vec!["time_s".into()];
    for &b in amplitudes {
        cols.push(format!("total_mm_b{}mm", num(b * 1e3)));
    }
    for &b in amplitudes {
        cols.push(format!("proportion_half_spacing_percent_b{}mm", num(b * 1e3)));
    }
    for &b in amplitudes {
        cols.push(format!("proportion_spacing_percent_b{}mm", num(b * 1e3)));
    }
    let refs: Vec<&str> = cols.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&refs);
    let totals: Vec<Vec<f64>> = amplitudes.iter().map(|&b| set.summed_at(b)).collect();
    for (k, t) in set.times().iter().enumerate().take(totals[0].len()) {
        let mut row = vec![format!("{t:.4}")];
        row.extend(totals.iter().map(|w| format!("{:.6}", w[k].abs() * 1e3)));
        for half in [true, false] {
            row.extend(
                totals
                    .iter()
                    .map(|w| format!("{:.5}", distance_proportion(w[k], spacing, half))),
            );
        }
        csv.row(&row);
    }
    csv
}

fn cases_csv(study: &Study, run: &WinderRun) -> Csv {
    let mut csv = Csv::new(&[
        "load_kg",
        "span",
        "direction",
        "phase_law",
        "order",
        "amplitude_mm",
        "modes",
        "max_abs_midspan_mm",
        "time_of_max_s",
        "proportion_half_spacing_percent",
        "proportion_spacing_percent",
    ]);
    for (law, group) in [(run.phase_law, &run.sets), (run.other_law, &run.other_sets)] {
        for set in group {
            let mut rows: Vec<(String, f64, f64, f64)> = set
                .orders
                .iter()
                .map(|(o, r)| (o.m.to_string(), o.amplitude, r.max_abs_midspan, r.time_of_max))
                .collect();
            let amp = set.orders.iter().map(|(o, _)| o.amplitude).fold(0.0, f64::max);
            let (sum, t_sum) = set.summed_max();
            rows.push(("sum".into(), amp, sum, t_sum));
            rows.push((
                "all".into(),
                amp,
                set.combined.max_abs_midspan,
                set.combined.time_of_max,
            ));
            for (order, a, w, t) in rows {
                csv.row(&[
                    num(run.payload_kg),
                    set.span.name().into(),
                    set.direction.name().into(),
                    law.name().into(),
                    order,
                    num(a * 1e3),
                    set.modes.to_string(),
                    format!("{:.4}", w * 1e3),
                    format!("{t:.3}"),
                    format!("{:.4}", distance_proportion(w, study.rope_spacing, true)),
                    format!("{:.4}", distance_proportion(w, study.rope_spacing, false)),
                ]);
            }
        }
    }
    csv
}

fn any_phase_json(a: &AnyPhase) -> serde_json::Value {
    serde_json::json!({
        "span": a.span.name(),
        "limit_mm": a.limit_mm,
        "orders": a.orders,
        "gains_mm_per_mm_by_direction": a.gains_mm_per_mm_by_direction,
        "status": a.plan.status,
        "tolerances_mm": a.plan.tolerances,
        "binding_directions": a.binding_directions.iter().map(|d| d.name()).collect::<Vec<_>>(),
    })
}

/// `summary.json`.
pub fn summary_json(study: &Study, run: &WinderRun) -> serde_json::Value {
    let d = study.rope_spacing;
    let thr = study.amplitude_threshold;
    let block = |set: &OrderSet, law: crate::model::excitation::PhaseLaw| {
        serde_json::json!({
            "span": set.span.name(),
            "direction": set.direction.name(),
            "phase_law": law.name(),
            "modes": set.modes,
            "per_order_max_mm": set.orders.iter().map(|(o, r)| serde_json::json!({
                "order": o.m, "amplitude_mm": o.amplitude * 1e3,
                "max_mm": r.max_abs_midspan * 1e3, "time_s": r.time_of_max })).collect::<Vec<_>>(),
            "sum_of_orders_max_mm": set.summed_max().0 * 1e3,
            "combined_max_mm": set.combined.max_abs_midspan * 1e3,
            "combined_time_of_max_s": set.combined.time_of_max,
            "proportion_half_spacing_percent": distance_proportion(set.combined.max_abs_midspan, d, true),
            "proportion_spacing_percent": distance_proportion(set.combined.max_abs_midspan, d, false),
            "admissible_b_mm_threshold": admissible_amplitude(set, thr) * 1e3,
        })
    };
    let mut results: Vec<serde_json::Value> = run.sets.iter().map(|s| block(s, run.phase_law)).collect();
    results.extend(run.other_sets.iter().map(|s| block(s, run.other_law)));
    serde_json::json!({
        "engine_version": run.study.engine_version,
        "study": run.study.name,
        "study_file": run.study.file,
        "study_sha256": run.study.sha256,
        "amplitude_threshold_mm": thr * 1e3,
        "rope_spacing_mm": d * 1e3,
        // The governing maxima: at the worst phases under that criterion,
        // at every analysis load; the result sets at the governing load.
        "phases": run.phases,
        "governing_load_kg": run.payload_kg,
        "analysis_loads": run.loads,
        "load_sweep": run.sweep,
        "cases_above_threshold": run.loads.iter().filter(|m| m.max_mm > thr * 1e3).count(),
        "worst_phase": run.worst_phase,
        "exact_plans": run.exact_plans,
        "converged": run.convergence.iter().all(|c| c.passes),
        "results": results,
        "any_phase_tolerances": run.any_phase.iter().map(any_phase_json).collect::<Vec<_>>(),
        "convergence": run.convergence,
        "published": super::published_json(study, |q| engine_value(run, thr, q)),
        "verdicts": run.verdicts,
        "outcome": crate::analysis::Outcome::of(&run.verdicts),
    })
}

fn any_phase_section(run: &WinderRun) -> String {
    let limit = run.any_phase.first().map_or(0.0, |a| a.limit_mm);
    let mut o = format!(
        "\nPer-order tolerances from the single-order maxima (docs/model.md eq. (48), Clarabel: maximise Σ log B_m subject to Σ_m g_m·B_m ≤ {} mm in both directions, g_m = max |w_m| per mm of order m alone at its study phase, {} ≤ B_m ≤ {} mm; a B_m marked \"(upper bound)\" is not limited by the threshold, only by the search range). The sum of the maxima bounds the total for any relative phase between the orders, but each order's own maximum is taken at its study phase only (from rest it changes by a few per cent with the phase), so this is not a bound for every phase; the equal-B values above hold for the study's phases.\n\n| span | orders | B_m [mm] | binding direction |\n|---|---|---|---|\n",
        num(limit),
        num(TOLERANCE_BOUNDS_MM.0),
        num(TOLERANCE_BOUNDS_MM.1)
    );
    for a in &run.any_phase {
        let b = if a.plan.status == Status::Solved {
            a.plan
                .tolerances
                .iter()
                .map(|&b| {
                    let t = crate::output::floor_text(b, 2);
                    if b >= TOLERANCE_BOUNDS_MM.1 * (1.0 - 1e-4) {
                        format!("{t} (upper bound)")
                    } else {
                        t
                    }
                })
                .collect::<Vec<_>>()
                .join(" / ")
        } else {
            crate::analysis::tolerance_status_text(&a.plan.status)
        };
        let orders: Vec<String> = a.orders.iter().map(u32::to_string).collect();
        let binding: Vec<&str> = a.binding_directions.iter().map(|d| d.name()).collect();
        let _ = writeln!(
            o,
            "| {} | {} | {b} | {} |",
            a.span.name(),
            orders.join(" / "),
            binding.join(", ")
        );
    }
    o
}

/// *At the worst wobble phase*: the governing criterion of a drum winder
/// under `criteria.phases = "worst"` — each span and direction at the
/// phases that maximise it, the admissible equal tolerance and the exact
/// per-order plan, admissible values rounded down.
fn worst_phase_section(study: &Study, run: &WinderRun) -> String {
    let mut o = String::new();
    if run.worst_phase.is_empty() {
        return o;
    }
    let thr_mm = study.amplitude_threshold * 1e3;
    let d = study.rope_spacing;
    let _ = writeln!(
        o,
        "\n## At the worst wobble phase (the governing criterion)\n\nThe relative phases of the wobble orders are not known at design time. Both spans are linear in the wobble, so each span in each direction is one integration of its 2M forcing columns (sin and cos of every order at 1 mm), and Σ_m A_m √(S_m² + C_m²) bounds the midpoint for any phases at every instant and is reached at the phases listed (docs/model.md eqs. (51)–(52)). At the governing load these are the maxima the verdicts judge (they judge every analysis load: *Analysis loads*), the convergence check runs on them, and the design search judges the same envelopes at every load of the governing criterion (the load sweep's inside the operating range, else the analysis loads). The admissible equal tolerance B keeps the span under {} for any phases (printed rounded down); the totals, tolerance curves and per-order charts further on are at the study's phases.\n\n| span | direction | all orders, worst phases [mm] | at t [s] | phases [°] | each order alone, worst phase [mm] | all orders, study's phases [mm] | P (d/2) [%] | admissible equal B [mm] |\n|---|---|---:|---:|---|---|---:|---:|---:|",
        study.threshold_text()
    );
    for w in &run.worst_phase {
        let _ = writeln!(
            o,
            "| {} | {} | {:.2} | {:.2} | {} | {} | {:.2} | {:.2} | {} |",
            w.span.name(),
            w.direction.name(),
            w.worst_mm,
            w.time_s,
            w.phases_deg
                .iter()
                .map(|p| format!("{p:.0}"))
                .collect::<Vec<_>>()
                .join(", "),
            w.per_order_mm
                .iter()
                .map(|v| format!("{v:.2}"))
                .collect::<Vec<_>>()
                .join(" / "),
            w.study_mm,
            distance_proportion(w.worst_mm * 1e-3, d, true),
            crate::output::floor_text(w.admissible_equal_mm(thr_mm), 2)
        );
    }
    let _ = writeln!(
        o,
        "\nPer-order tolerances for any phases, exactly (docs/model.md eq. (48b)): Clarabel maximises Σ log B_m subject to Σ_m Z_m(t) B_m ≤ {} mm at the instants found so far in both directions, {} ≤ B_m ≤ {} mm; each round runs both directions' envelopes at the answer and adds the instants that exceed the threshold, until the worst case is within 0.1 %; the answer is then scaled so that the worst case over all phases is the threshold. Equal weights apportion the budget by Σ log B_m (each order's tolerance as large as the others allow); values rounded down; \"(upper bound)\" marks a value the search range, not the rope, limits.\n\n| span | B_m [mm] (orders {}) | worst over all phases [mm] | direction | status |\n|---|---|---:|---|---|",
        num(thr_mm),
        num(TOLERANCE_BOUNDS_MM.0),
        num(TOLERANCE_BOUNDS_MM.1),
        run.exact_plans.first().map_or(String::new(), |p| p
            .orders
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join(" / "))
    );
    for p in &run.exact_plans {
        let b = if p.tolerances_mm.is_empty() {
            "–".to_string()
        } else {
            p.tolerances_mm
                .iter()
                .zip(&p.at_upper_bound)
                .map(|(&b, &up)| {
                    let t = crate::output::floor_text(b, 2);
                    if up { format!("{t} (upper bound)") } else { t }
                })
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let solved = !p.tolerances_mm.is_empty();
        let _ = writeln!(
            o,
            "| {} | {b} | {} | {} | {}{} |",
            p.span.name(),
            if solved {
                format!("{:.2}", p.worst_mm)
            } else {
                "–".into()
            },
            if solved { p.worst_direction.name() } else { "–" },
            p.status.replace('_', " "),
            if solved {
                format!(
                    " ({} round{}, {} cuts)",
                    p.rounds,
                    if p.rounds == 1 { "" } else { "s" },
                    p.cuts
                )
            } else {
                String::new()
            }
        );
    }
    o
}

/// The *Analysis loads* section: every load, span and direction the
/// amplitude verdicts judge, and which load the detailed sections are at.
fn loads_section(study: &Study, run: &WinderRun) -> String {
    let mut o = String::new();
    let worst = run.phases == crate::study::PhaseCriterion::Worst;
    let _ = writeln!(
        o,
        "\n## Analysis loads\n\nThe amplitude verdicts judge every analysis load (`analysis.loads_kg` = {} kg; by default the ends of the payload range), both spans and both directions, all orders together at {}, and their admissible equal B is the smallest over all of them. The sections below (worst-phase table, per-order plans, totals, tolerance curves, convergence) are at the governing load, **{} kg**, {}: for a span whose own worst load is another, they are not its worst case.\n\n| load [kg] | span | direction | max [mm] | at t [s] | admissible equal B [mm] |\n|---:|---|---|---:|---:|---:|",
        study
            .analysis_loads
            .iter()
            .map(|&l| num(l))
            .collect::<Vec<_>>()
            .join(", "),
        if worst {
            "their worst phases"
        } else {
            "the study's phases"
        },
        num(run.payload_kg),
        if run.sweep.is_some() {
            "the load sweep's largest maximum inside the operating range"
        } else {
            "the one with the largest maximum"
        }
    );
    o.push_str(&super::span_tables::load_rows(&run.loads));
    if let Some(sw) = &run.sweep {
        o.push_str(&super::span_tables::sweep_section(study, sw));
    }
    o
}

/// The Markdown report.
pub fn markdown(study: &Study, run: &WinderRun) -> String {
    let mut o = String::new();
    let thr = study.amplitude_threshold;
    let d = study.rope_spacing;
    let amps = &run.tolerance_amplitudes;
    let _ = writeln!(o, "# Rope vibration report: {}\n", study.name);
    o.push_str(&super::provenance(&run.study));
    if !study.description.is_empty() {
        let _ = writeln!(o, "{}\n", super::text(&study.description));
    }
    let design_row = run.design.as_ref().map_or(String::new(), |w| {
        format!(
            "| recommended design change | – | {}; at the current design equal tolerances up to B = {} keep both spans under {} mm (details under *Design*) |\n",
            w.searches
                .iter()
                .map(crate::analysis::winder_design::recommendation)
                .collect::<Vec<_>>()
                .join("; "),
            w.admissible_tolerance_mm
                .map_or("–".into(), |b| format!("{} mm", crate::output::floor_text(b, 2))),
            num(w.threshold_mm)
        )
    });
    o.push_str(&super::criteria::summary(&run.verdicts, &design_row));
    o.push_str(&super::inputs_section(study));
    o.push_str(&super::criteria::tension_section(study, &run.tension));
    o.push_str(&loads_section(study, run));
    o.push_str(&worst_phase_section(study, run));

    // Totals
    let _ = writeln!(
        o,
        "\n## Totals at the study's phases and amplitudes\n\nMaximum over the cycle of the midpoint displacement: each order alone, the sum of the single-order histories, and one run with all orders together (phase law {}, docs/model.md eq. ({})). For this linear model the last two agree up to the 0.01 s sampling of the sum. Distance proportion (eq. (42)) against half the spacing d/2 = {} m and against d.\n\n| span | direction | per order [mm] | Σ orders [mm] | combined [mm] | at t [s] | P (d/2) [%] | P (d) [%] |\n|---|---|---:|---:|---:|---:|---:|---:|",
        run.phase_law.label(),
        super::phase_law_equation(run.phase_law),
        num(0.5 * d)
    );
    let per = |set: &OrderSet| -> String {
        set.orders
            .iter()
            .map(|(_, r)| format!("{:.2}", r.max_abs_midspan * 1e3))
            .collect::<Vec<_>>()
            .join(" / ")
    };
    for set in &run.sets {
        let m = set.combined.max_abs_midspan;
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
            set.span.name(),
            set.direction.name(),
            per(set),
            set.summed_max().0 * 1e3,
            m * 1e3,
            set.combined.time_of_max,
            distance_proportion(m, d, true),
            distance_proportion(m, d, false)
        );
    }
    // The other phase law only when the study asks for it
    // (`reference.compare_phase_laws`).
    if !run.other_sets.is_empty() {
        let _ = writeln!(
            o,
            "\nThe same under phase law {} (eq. ({}); §13.3 explains why the papers' law θ = v(t)·t/R doubles the frequency while accelerating and sweeps spurious frequencies while decelerating):\n\n| span | direction | per order [mm] | Σ orders [mm] | combined [mm] |\n|---|---|---:|---:|---:|",
            run.other_law.label(),
            super::phase_law_equation(run.other_law)
        );
        for set in &run.other_sets {
            let _ = writeln!(
                o,
                "| {} | {} | {} | {:.2} | {:.2} |",
                set.span.name(),
                set.direction.name(),
                per(set),
                set.summed_max().0 * 1e3,
                set.combined.max_abs_midspan * 1e3
            );
        }
    }
    // The sources computed their totals at their own phases: so are the
    // engine's values beside them, whatever the verdicts judge.
    let basis = if study.phase_criterion == crate::study::PhaseCriterion::Worst {
        "The engine's values are at the study's wobble phases, as the sources computed theirs (the study-phase result set above), not at the worst phases the verdicts and the tolerance plans judge."
    } else {
        ""
    };
    o.push_str(&super::published_section(study, basis, |q| engine_value(run, thr, q)));
    o.push_str(&super::figure(
        "motion profile",
        "motion_profile",
        &format!(
            "The hoisting cycle ({}): {}.",
            study.ropes.direction.name(),
            crate::chart::figures::motion_caption(study)
        ),
    ));
    for set in &run.sets {
        o.push_str(&super::figure(
            &format!("{} {}: per-order histories", set.span.name(), set.direction.name()),
            &format!("orders_{}", stem(set)),
            &format!(
                "Midpoint displacement of the {} span, {}, against time: each order alone, then their sum with the combined run dashed on top and the ±threshold lines; where the total approaches them the adjacent ropes can touch.",
                set.span.name(),
                set.direction.name()
            ),
        ));
    }

    // Tolerances
    let list: Vec<String> = amps.iter().map(|b| num(b * 1e3)).collect();
    let _ = writeln!(
        o,
        "\n## Wobble tolerance at the study's phases\n\nTotals for equal wobble amplitudes B = {} mm on every order at the study's phases (linear scaling of the single-order runs). The largest admissible B keeps the total under the {} threshold over the whole cycle at those phases{}:\n\n| span | direction | total at B = {} mm [mm] | admissible B [mm] |\n|---|---|---|---:|",
        list.join(", "),
        study.threshold_text(),
        if run.worst_phase.is_empty() {
            ""
        } else {
            " (not a bound for other phases: the governing values are under *At the worst wobble phase*)"
        },
        list.join(" / ")
    );
    for set in &run.sets {
        let totals: Vec<String> = amps
            .iter()
            .map(|&b| format!("{:.2}", set.summed_max_at(b) * 1e3))
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} | {} |",
            set.span.name(),
            set.direction.name(),
            totals.join(" / "),
            crate::output::floor_text(admissible_amplitude(set, thr) * 1e3, 2)
        );
    }
    o.push_str(&any_phase_section(run));
    for set in &run.sets {
        o.push_str(&super::figure(
            &format!("{} {}: tolerance curves", set.span.name(), set.direction.name()),
            &format!("tolerance_{}", stem(set)),
            &format!(
                "{} span, {}: the envelope of the total midpoint displacement over {} s windows for each equal wobble amplitude B, with the threshold (top), and the same as a distance proportion of the rope spacing (bottom).",
                set.span.name(),
                set.direction.name(),
                num(figures::ENVELOPE_S)
            ),
        ));
    }

    o.push_str(&convergence_section(study, run));
    if let Some(s) = &run.stops {
        o.push_str(&super::stops::section(study, s, &run.stops_by_load));
    }
    o.push_str(&super::orders::winder_section(study, &run.order_sensitivity));

    if let Some(w) = &run.design {
        o.push_str(&design_section(study, w));
    }

    o.push_str(&model_section(study, run));
    o.push_str(&super::sources(study));
    o
}

/// The convergence ladder of both spans and directions.
fn convergence_section(study: &Study, run: &WinderRun) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Convergence\n\nMaximum midpoint amplitude {} against the number of sine modes N and the integrator tolerance (docs/model.md eq. (47), limit {} %). A long vertical rope has a low f₁, so the excitation meets modes far up the series (§7); the change between rungs, not the maxima, must settle.\n\n| span | direction | N | rtol | max [mm] | change from the previous rung |\n|---|---|---:|---|---:|---:|",
        if study.phase_criterion == crate::study::PhaseCriterion::Worst {
            "with all orders at their worst phases (the span envelope)"
        } else {
            "under the combined excitation at the study's phases"
        },
        num(study.convergence_limit * 100.0)
    );
    o.push_str(&super::span_tables::ladder_rows(&run.convergence));
    o
}

/// The model and its limitations.
fn model_section(study: &Study, run: &WinderRun) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Model and limitations\n\n- Both spans: transverse Galerkin model of a rope span with a linearly varying tension, x from the head sheave, excited by the wobble at the sheave end (docs/model.md §7, eqs. (23)–(27)). Catenary: l_c = {} m, θ = {}°, tension falling by ρ g l_c sin θ towards the drum (eq. (9)); {} sine modes. Vertical rope: length l_v(t) between {} m and {} m, {} sine modes, conveyance end `{}`{}.\n- Tension law `{}` (eq. ({})); phase law `{}`; modal damping ζ = {} (undamped: resonant peaks grow with the dwell time).\n- {}\n- Integrator: DOP853, rtol = {:e}; maxima over the quintic Hermite interpolant of every step (§9, eq. (33b)).",
        num(study.catenary_length),
        num(study.catenary_angle.to_degrees()),
        study.modes,
        // The lengths the cycle passes through (both directions cover the
        // same range), not the minimum the study allows.
        num(vertical_range(study).0),
        num(vertical_range(study).1),
        study.vertical.modes,
        study.vertical.conveyance_end.name(),
        if study.vertical.conveyance_end == FarEnd::Guided {
            format!(
                " (roller guides k = {} N/m, c = {} N·s/m as a lateral degree of freedom, eq. (25))",
                num(study.vertical.guide_stiffness),
                num(study.vertical.guide_damping)
            )
        } else {
            String::new()
        },
        study.tension_law.label(),
        super::tension_law_equation(study.tension_law),
        run.phase_law.label(),
        study.damping_ratio,
        if study.vertical.longitudinal_modes > 0 {
            format!(
                "Longitudinal chain coupled in (§8): drum → catenary → sheave (J_s/R² = {} kg, no slip) → vertical rope → conveyance mass, {} sine modes per span, through the Green strain of both spans (weakly nonlinear: the orders no longer superpose exactly).",
                num(study.sheave_inertia.unwrap_or(0.0) / (study.sheave_radius * study.sheave_radius)),
                study.vertical.longitudinal_modes
            )
        } else {
            "The longitudinal rope motion is not coupled in (`vertical.longitudinal_modes = 0`); the sheave-end lateral displacement is prescribed, so the two spans interact only through their tensions.".to_string()
        },
        study.solver.rtol
    );
    o.push_str(&super::standing_line(study));
    o
}

/// The design section of a drum winder with `[design]`.
pub fn design_section(study: &Study, w: &WinderDesign) -> String {
    use crate::optimize::design::Variable;
    let mut o = String::new();
    let thr = num(w.threshold_mm);
    let vars: Vec<String> = w
        .space
        .variables
        .iter()
        .map(|(v, (lo, hi))| format!("{} from {} to {}", v.label(), num(*lo), num(*hi)))
        .collect();
    let base = &w.space.baseline;
    let _ = writeln!(
        o,
        "\n## Design\n\nThe cheapest change that keeps both spans, lifting and lowering, under {thr} mm with all orders together, {} (docs/model.md §12, eqs. (58)–(60)), with the rope-tension criteria{} as constraints. Variables: {}. The current design: {}. Cost J = w_H·|ΔH| + w_D·|ΔD| + w_v·max(0, v₀ − v) + w_B·max(0, B₀ − B) with w_H = {} per m, w_D = {} per m, w_v = {} per m/s, w_B = {} per mm.\n\nThe search: the current design first (a design that passes as it stands is not searched), then a grid of {n} points on each of the first two variables and 3 on the others, refined (each cell split at its middle) to {} (`design.resolution_m`, `design.speed_resolution_m_per_s`) wherever neighbouring designs disagree on passing or the cost can still fall below the best found; with no passing design, around the closest one until it is resolved; at most {} evaluations (`design.max_evaluations`). The answer is the cheapest design evaluated feasible: no cell wider than the resolution can hold a cheaper passing design, but a passing window narrower than the resolution can be missed, and *infeasible within bounds* means that none of the evaluated designs passed (a passing region narrower than the grid's spacing can be missed). The spans are linear in the wobble, so each span is run once per geometry and speed at 1 mm and scaled; the vertical rope sees the sheave height (its length changes by ΔH) and the speed, not the sheave's distance from the drum, so a move away from the drum re-runs only the catenary ({} span runs in {:.0} s). Each chosen design is checked again at v_max × (1 ± {} %) and with the sheave moved by ± {} m in H and in D: an undamped span's maximum can jump across a resonance band within a small change, and a design that passes only at its own point is not one to build.",
        crate::analysis::labels::phases_text(study),
        if study.drum_rope_width.is_some() {
            format!(
                " and the fleet angle atan(W/(2 l_c)) ≤ {}° (eq. (59))",
                num(study.max_fleet_angle.to_degrees())
            )
        } else {
            " (the fleet angle is not checked: no `hoist.drum_rope_width_m`)".to_string()
        },
        if vars.is_empty() {
            "none".to_string()
        } else {
            vars.join("; ")
        },
        crate::analysis::winder_design::design_text(base),
        num(w.cost.per_m_sheave_height),
        num(w.cost.per_m_sheave_distance),
        num(w.cost.per_m_per_s_speed_loss),
        num(w.cost.per_mm_tolerance),
        w.searches.first().map_or("the stated resolution".into(), |s| {
            crate::analysis::design_search::resolution_text(&s.result.resolution)
        }),
        study.design.max_evaluations,
        w.span_runs,
        w.wall_s,
        num(study.design.check_speed_fraction * 100.0),
        num(study.design.check_position),
        n = study.design.contour_points,
    );
    let _ = writeln!(
        o,
        "\n**At the current design**, per mm of wobble on the largest order (the others in the study's proportion), and the largest tolerance that keeps both spans under {thr} mm (Y_thr ÷ the worst per mm): **B = {}**. These come from one run per span and direction, its maximum over the dense output ({}).\n\n| span | direction | max per mm [mm/mm] | admissible B [mm] | variables that act on it |\n|---|---|---:|---:|---|",
        w.admissible_tolerance_mm
            .map_or("– (the current design could not run)".into(), |b| format!(
                "{} mm",
                crate::output::floor_text(b, 2)
            )),
        if study.phase_criterion == crate::study::PhaseCriterion::Worst {
            "all orders at their worst phases, from the span envelope, as the summary's verdicts"
        } else {
            "all orders together at the study's phases; the summary's admissible amplitudes come from the sum of the single-order histories sampled every output interval and can differ in the last digit"
        }
    );
    for m in &w.current_per_mm {
        let acting: Vec<&str> = [
            Variable::SheaveHeight,
            Variable::SheaveDistance,
            Variable::MaxSpeed,
            Variable::Tolerance,
        ]
        .into_iter()
        .filter(|v| crate::analysis::winder_design::acts_on(*v, m.span))
        .map(Variable::short_name)
        .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {:.3} | {} | {} |",
            m.span.name(),
            m.direction.name(),
            m.max_mm,
            if m.max_mm > 0.0 {
                crate::output::floor_text(w.threshold_mm / m.max_mm, 2)
            } else {
                "–".into()
            },
            acting.join(", ")
        );
    }
    let _ = writeln!(
        o,
        "\n| B [mm per order] | outcome | chosen design | cost J | worst [mm] | at its neighbours | at the current design |\n|---:|---|---|---:|---:|---|---|"
    );
    for sr in &w.searches {
        let r = &sr.result;
        let b = sr.wobble_amplitude_mm.map_or("variable".to_string(), num);
        let near = match &sr.neighbourhood {
            Some(n) => format!(
                "{} (worst {})",
                if n.holds { "✔ holds" } else { "✘ fails" },
                n.worst_mm.map_or("–".into(), |x| format!("{x:.2} mm"))
            ),
            None => "–".into(),
        };
        let _ = writeln!(
            o,
            "| {b} | {} | {} | {} | {} | {near} | {} |",
            crate::analysis::status_text(&r.status),
            r.best.as_ref().map_or_else(
                || match r.nearest() {
                    Some(n) => format!(
                        "none passes; closest: {} ({})",
                        crate::analysis::winder_design::design_text(&n.design),
                        n.binding.as_deref().unwrap_or("–")
                    ),
                    None => "none feasible".into(),
                },
                |e| crate::analysis::winder_design::design_text(&e.design)
            ),
            r.best.as_ref().map_or("–".into(), |e| format!("{:.2}", e.cost)),
            r.best
                .as_ref()
                .and_then(|e| e.worst_mm)
                .map_or("–".into(), |x| format!("{x:.2}")),
            super::cell(&sr.levers)
        );
    }
    for sr in &w.searches {
        if sr.result.contour_grid.axes.is_none() || super::design::tolerance_free(w) {
            continue;
        }
        let tag = super::design::winder_tag(sr);
        let at = sr
            .wobble_amplitude_mm
            .map_or(String::new(), |b| format!(" at B = {} mm per order", num(b)));
        o.push_str(&super::figure(
            &format!("design contour{at}"),
            &format!("design_contour{tag}"),
            &format!(
                "The worst of both spans and directions over the first two design variables{at}. {} History: `design_history{tag}.csv`.",
                crate::chart::design::CAPTION
            ),
        ));
    }
    o
}

/// Write every file of a drum-winder run into `dir`.
pub fn write(dir: &Path, study: &Study, run: &WinderRun, started_unix_s: f64) -> Result<()> {
    let amps = &run.tolerance_amplitudes;
    for set in &run.sets {
        let s = stem(set);
        orders_csv(set).write(&dir.join(format!("orders_{s}.csv")))?;
        tolerance_csv(set, amps, study.rope_spacing).write(&dir.join(format!("tolerance_{s}.csv")))?;
        let title = format!("{} {}", set.span.name(), set.direction.name());
        let threshold = (study.amplitude_threshold * 1e3, study.threshold_text());
        chart::write(
            &figures::order_histories(&title, set, (threshold.0, &threshold.1)),
            dir,
            &format!("orders_{s}"),
        )?;
        chart::write(
            &figures::tolerance_curves(&title, set, amps, study.rope_spacing, study.amplitude_threshold),
            dir,
            &format!("tolerance_{s}"),
        )?;
    }
    cases_csv(study, run).write(&dir.join("cases.csv"))?;
    if let Some(s) = &run.stops {
        super::stops::write(dir, study, s, &run.stops_by_load)?;
    }
    chart::write(&figures::motion_profile(study), dir, "motion_profile")?;
    super::orders::write_spans(
        dir,
        &study.name,
        &run.order_sensitivity,
        study.amplitude_threshold * 1e3,
    )?;
    if let Some(sw) = &run.sweep {
        super::span_tables::sweep_csv(study, sw).write(&dir.join("load_sweep.csv"))?;
        chart::write(
            &crate::chart::winder_sweep::load_sweep(study, sw),
            dir,
            "load_sweep_spans",
        )?;
    }
    if let Some(w) = &run.design {
        super::design::write_winder_searches(dir, w, crate::analysis::labels::phases_text(study))?;
        super::design::write_winder_run_json(dir, &run.study, &run.tension, w)?;
    }
    let docs = super::Documents {
        summary: summary_json(study, run),
        markdown: markdown(study, run),
        title: format!("Rope vibration report: {}", study.name),
        steps: &run.steps,
        extra: serde_json::json!({
            "hoist_kind": "drum_winder",
            "vertical_modes": study.vertical.modes,
            "conveyance_end": study.vertical.conveyance_end.name(),
        }),
    };
    super::write_documents(dir, study, docs, started_unix_s)
}
