//! `hoist run` for drum-winder studies: the P19 result set (physics.md §4.2)
//! under `reports/<study>/`:
//!
//! * per-order midpoint histories of the catenary (at l_c/2) and the
//!   vertical rope (at l_v(t)/2), lifting and lowering (P19 Figs. 3–6);
//! * the eq. (22) totals |Σ_m w_m| next to the combined-excitation run
//!   (Figs. 7–10), under the study's phase law and the other one;
//! * the distance proportion under both definitions of §6.8 and the
//!   tolerance curves for B = 3, 4, 6, 7 mm (Figs. 11–12);
//! * a mode-convergence table of the vertical rope (N = 4, 10, 20, 30, the
//!   study's N and 1.5 N) and of the catenary (N, 2N), and rtol/10.

use super::Outcome;
use crate::chart::{self, figures};
use crate::error::Result;
use crate::model::excitation::PhaseLaw;
use crate::model::tension::Direction;
use crate::output::{Csv, num, write_atomic};
use crate::report::manifest::Laps;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, simulate_span};
use crate::study::Study;
use crate::sweep::orders::{OrderSet, distance_proportion, run_orders};
use rayon::prelude::*;
use std::fmt::Write;
use std::path::{Path, PathBuf};

const SPANS: [SpanKind; 2] = [SpanKind::Catenary, SpanKind::Vertical];
const DIRECTIONS: [Direction; 2] = [Direction::Lifting, Direction::Lowering];

/// The other phase law (for the comparison table).
fn other_law(law: PhaseLaw) -> PhaseLaw {
    match law {
        PhaseLaw::RopeTravel => PhaseLaw::Paper,
        PhaseLaw::Paper => PhaseLaw::RopeTravel,
    }
}

/// P19's published totals at B = 3 mm [m] (physics.md §4.2), for the table.
fn published_total(span: SpanKind, dir: Direction) -> f64 {
    match (span, dir) {
        (SpanKind::Catenary, Direction::Lifting) => 0.0404,
        (SpanKind::Catenary, Direction::Lowering) => 0.0564,
        (SpanKind::Vertical, Direction::Lifting) => 0.0667,
        (SpanKind::Vertical, Direction::Lowering) => 0.1148,
    }
}

/// One row of the mode-convergence table.
struct ConvRow {
    span: SpanKind,
    direction: Direction,
    modes: usize,
    rtol: f64,
    max_mm: f64,
}

fn stem(span: SpanKind, dir: Direction) -> String {
    format!("{}_{}", span.name(), dir.name())
}

/// Wobble amplitudes of the tolerance curves [m]: the study's largest and
/// P19's 3, 4, 6, 7 mm.
fn tolerance_amplitudes(study: &Study) -> Vec<f64> {
    let mut b: Vec<f64> = vec![3e-3, 4e-3, 6e-3, 7e-3];
    let own = study.active_orders().iter().map(|o| o.amplitude).fold(0.0, f64::max);
    if !b.iter().any(|x| (x - own).abs() < 1e-12) {
        b.push(own);
    }
    b.sort_by(f64::total_cmp);
    b
}

/// `hoist run` for a loaded drum-winder study (`study_bytes`: its file,
/// for the manifest hash; `laps`: the run's step timer).
pub fn run(study: &Study, study_bytes: &[u8], out: Option<PathBuf>, quiet: bool, mut laps: Laps) -> Result<Outcome> {
    let dir = out.unwrap_or_else(|| Path::new("reports").join(&study.name));
    let payload = study.payload_range.0;
    let say = |m: String| {
        if !quiet {
            eprintln!("{m}");
        }
    };

    // 1. per-order runs, both spans and directions, the study's phase law
    let mut sets = Vec::new();
    for span in SPANS {
        for d in DIRECTIONS {
            say(format!(
                "{} {}: orders one at a time and combined",
                span.name(),
                d.name()
            ));
            sets.push(run_orders(study, span, d, payload, &study.active_orders(), None)?);
        }
    }
    laps.lap("per-order runs");
    // 2. the same under the other phase law (maxima only)
    let mut other = study.clone();
    other.phase_law = other_law(study.phase_law);
    let mut other_sets = Vec::new();
    for span in SPANS {
        for d in DIRECTIONS {
            say(format!(
                "{} {}: phase law {}",
                span.name(),
                d.name(),
                other.phase_law.name()
            ));
            other_sets.push(run_orders(&other, span, d, payload, &other.active_orders(), None)?);
        }
    }
    laps.lap("other phase law");
    // 3. convergence: modes and tolerance, combined excitation
    say("convergence runs".into());
    let conv = convergence(study, payload)?;
    laps.lap("convergence");

    // 4. files
    let amplitudes = tolerance_amplitudes(study);
    for set in &sets {
        orders_csv(set).write(&dir.join(format!("orders_{}.csv", stem(set.span, set.direction))))?;
        tolerance_csv(set, &amplitudes, study.rope_spacing)
            .write(&dir.join(format!("tolerance_{}.csv", stem(set.span, set.direction))))?;
        let title = format!("{} {}", set.span.name(), set.direction.name());
        chart::write(
            &figures::order_histories(&title, set),
            &dir,
            &format!("orders_{}", stem(set.span, set.direction)),
        )?;
        chart::write(
            &figures::tolerance_curves(&title, set, &amplitudes, study.rope_spacing, study.amplitude_threshold),
            &dir,
            &format!("tolerance_{}", stem(set.span, set.direction)),
        )?;
    }
    cases_csv(study, &sets, &other_sets).write(&dir.join("cases.csv"))?;
    let exceed = sets
        .iter()
        .filter(|s| s.combined.max_abs_midspan > study.amplitude_threshold)
        .count();
    let summary = summary_json(study, &sets, &other_sets, &conv, exceed);
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&summary).expect("json").as_bytes(),
    )?;
    laps.lap("files and charts");
    let (report, tension_fails) = markdown(study, &sets, &other_sets, &conv, &amplitudes);
    crate::report::html::write_documents(&dir, &report, &format!("Rope vibration report: {}", study.name))?;
    laps.lap("report");
    crate::report::manifest::write(
        &dir,
        study,
        study_bytes,
        &laps,
        serde_json::json!({
            "hoist_kind": "drum_winder",
            "vertical_modes": study.vertical.modes,
            "conveyance_end": study.vertical.conveyance_end.name(),
        }),
    )?;
    say(format!("report written to {}", dir.join("report.md").display()));
    Ok(if exceed > 0 || !converged(&conv) || tension_fails {
        Outcome::CriterionFails
    } else {
        Outcome::Pass
    })
}

/// Combined-excitation maxima over a mode ladder (vertical: 4, 10, 20, 30,
/// N, 1.5N; catenary: N, 2N) and at rtol/10 with the study's N, for both
/// directions, in parallel.
fn convergence(study: &Study, payload: f64) -> Result<Vec<ConvRow>> {
    let nv = study.vertical.modes;
    let mut ladder: Vec<usize> = vec![4, 10, 20, 30, nv, (3 * nv).div_ceil(2)];
    ladder.sort_unstable();
    ladder.dedup();
    let rtol = study.solver.rtol;
    let tight = (rtol / 10.0).max(1e-13);
    let mut jobs: Vec<(SpanKind, Direction, usize, f64)> = Vec::new();
    for d in DIRECTIONS {
        for &n in &ladder {
            jobs.push((SpanKind::Vertical, d, n, rtol));
        }
        jobs.push((SpanKind::Vertical, d, nv, tight));
        for n in [study.modes, 2 * study.modes] {
            jobs.push((SpanKind::Catenary, d, n, rtol));
        }
        jobs.push((SpanKind::Catenary, d, study.modes, tight));
    }
    let case = Case {
        payload,
        orders: study.active_orders(),
    };
    jobs.par_iter()
        .map(|&(span, d, n, tol)| {
            let mut s = study.in_direction(d);
            s.solver.rtol = tol;
            let r = simulate_span(&s, &case, span, Some(n), false)?;
            Ok(ConvRow {
                span,
                direction: d,
                modes: n,
                rtol: tol,
                max_mm: r.max_abs_midspan * 1e3,
            })
        })
        .collect()
}

/// The study's N against the next-finer rung and against rtol/10, per span
/// and direction: (span, direction, N, value, finer N, finer value, tight value).
type ConvCheck = (SpanKind, Direction, usize, f64, usize, f64, f64);

fn convergence_checks(conv: &[ConvRow]) -> Vec<ConvCheck> {
    let mut out = Vec::new();
    for span in SPANS {
        for d in DIRECTIONS {
            let rows: Vec<&ConvRow> = conv.iter().filter(|r| r.span == span && r.direction == d).collect();
            let base_rtol = rows.iter().map(|r| r.rtol).fold(0.0, f64::max);
            let tight_row = rows.iter().find(|r| r.rtol < base_rtol);
            let ladder: Vec<&&ConvRow> = rows.iter().filter(|r| r.rtol == base_rtol).collect();
            let (Some(tight_row), Some(finest)) = (tight_row, ladder.iter().max_by_key(|r| r.modes)) else {
                continue;
            };
            let base = ladder.iter().find(|r| r.modes == tight_row.modes).unwrap_or(finest);
            out.push((
                span,
                d,
                base.modes,
                base.max_mm,
                finest.modes,
                finest.max_mm,
                tight_row.max_mm,
            ));
        }
    }
    out
}

/// Relative change in %.
fn change(a: f64, b: f64) -> f64 {
    100.0 * (a - b).abs() / b.abs().max(1e-300)
}

/// Converged: the study's N within 2 % of the finer rung and of rtol/10.
fn converged(conv: &[ConvRow]) -> bool {
    convergence_checks(conv)
        .iter()
        .all(|c| change(c.3, c.5) < 2.0 && change(c.3, c.6) < 2.0)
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
        row.extend(
            totals
                .iter()
                .map(|w| format!("{:.5}", distance_proportion(w[k], spacing, true))),
        );
        row.extend(
            totals
                .iter()
                .map(|w| format!("{:.5}", distance_proportion(w[k], spacing, false))),
        );
        csv.row(&row);
    }
    csv
}

fn cases_csv(study: &Study, sets: &[OrderSet], other: &[OrderSet]) -> Csv {
    let mut csv = Csv::new(&[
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
    for (law, group) in [(study.phase_law, sets), (other_law(study.phase_law), other)] {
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

/// Largest equal wobble amplitude B [m] keeping the total under `limit` [m].
/// Per-order tolerances of one span for any phase between the orders.
struct AnyPhase {
    span: SpanKind,
    orders: Vec<u32>,
    /// g_m per direction [mm per mm].
    gains: Vec<Vec<f64>>,
    plan: crate::optimize::tolerance::TolerancePlan,
    binding: Vec<Direction>,
}

/// Per-order tolerances B_m that keep each span under `limit` [m] for any
/// phase between the orders: clarabel on the gains g_m = max|w_m| / A_m of
/// both directions (Σ_m g_m B_m ≤ limit, maximise Σ log B_m; issue 5, item 5).
fn any_phase_plans(sets: &[OrderSet], limit: f64) -> Vec<AnyPhase> {
    use crate::optimize::tolerance::admissible_tolerances;
    let mut out = Vec::new();
    for span in [SpanKind::Catenary, SpanKind::Vertical] {
        let of: Vec<&OrderSet> = sets.iter().filter(|s| s.span == span).collect();
        let Some(first) = of.first() else { continue };
        let gains: Vec<Vec<f64>> = of
            .iter()
            .map(|set| {
                set.orders
                    .iter()
                    .map(|(ord, r)| r.max_abs_midspan / ord.amplitude)
                    .collect()
            })
            .collect();
        let n = first.orders.len();
        let plan = admissible_tolerances(&gains, limit * 1e3, &vec![1.0; n], &vec![(0.01, 10.0); n]);
        out.push(AnyPhase {
            span,
            orders: first.orders.iter().map(|(ord, _)| ord.m).collect(),
            binding: plan.binding_loads.iter().map(|&k| of[k].direction).collect(),
            gains,
            plan,
        });
    }
    out
}

fn any_phase_json(sets: &[OrderSet], limit: f64) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = any_phase_plans(sets, limit)
        .iter()
        .map(|a| {
            serde_json::json!({
                "span": a.span.name(),
                "limit_mm": limit * 1e3,
                "orders": a.orders,
                "gains_mm_per_mm_by_direction": a.gains,
                "status": a.plan.status,
                "tolerances_mm": a.plan.tolerances,
                "binding_directions": a.binding.iter().map(|d| d.name()).collect::<Vec<_>>(),
            })
        })
        .collect();
    serde_json::json!(rows)
}

fn any_phase_tolerances(sets: &[OrderSet], limit: f64) -> String {
    use crate::optimize::tolerance::Status;
    let mut o = format!(
        "\nPer-order tolerances for **any phase** between the orders (clarabel: maximise Σ log B_m subject to Σ_m g_m·B_m ≤ {} mm in both directions, g_m = max |w_m| per mm of order m alone, 0.01 ≤ B_m ≤ 10 mm). They hold whatever the phases; the equal-B values above hold for the phases of the runs only.\n\n| span | orders | B_m [mm] | binding direction |\n|---|---|---|---|\n",
        num(limit * 1e3)
    );
    for a in any_phase_plans(sets, limit) {
        let b = if a.plan.status == Status::Solved {
            a.plan
                .tolerances
                .iter()
                .map(|b| format!("{b:.3}"))
                .collect::<Vec<_>>()
                .join(" / ")
        } else {
            format!("{:?}", a.plan.status)
        };
        let orders: Vec<String> = a.orders.iter().map(u32::to_string).collect();
        let binding: Vec<&str> = a.binding.iter().map(|d| d.name()).collect();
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

fn admissible_amplitude(set: &OrderSet, limit: f64) -> f64 {
    limit / set.summed_max_at(1.0)
}

fn summary_json(
    study: &Study,
    sets: &[OrderSet],
    other: &[OrderSet],
    conv: &[ConvRow],
    exceed: usize,
) -> serde_json::Value {
    let d = study.rope_spacing;
    let block = |set: &OrderSet, law: PhaseLaw| {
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
            "published_total_mm": published_total(set.span, set.direction) * 1e3,
            "proportion_half_spacing_percent": distance_proportion(set.combined.max_abs_midspan, d, true),
            "proportion_spacing_percent": distance_proportion(set.combined.max_abs_midspan, d, false),
            "admissible_b_mm_5pct_half_spacing": admissible_amplitude(set, 0.05 * 0.5 * d) * 1e3,
            "admissible_b_mm_5pct_spacing": admissible_amplitude(set, 0.05 * d) * 1e3,
            "admissible_b_mm_threshold": admissible_amplitude(set, study.amplitude_threshold) * 1e3,
        })
    };
    let mut results: Vec<serde_json::Value> = sets.iter().map(|s| block(s, study.phase_law)).collect();
    results.extend(other.iter().map(|s| block(s, other_law(study.phase_law))));
    serde_json::json!({
        "engine_version": env!("CARGO_PKG_VERSION"),
        "study": study.name,
        "study_file": study.source.display().to_string(),
        "amplitude_threshold_mm": study.amplitude_threshold * 1e3,
        "rope_spacing_mm": d * 1e3,
        "spans_above_threshold": exceed,
        "converged": converged(conv),
        "results": results,
        "any_phase_tolerances_5pct_half_spacing": any_phase_json(sets, 0.05 * 0.5 * d),
        "convergence": conv.iter().map(|r| serde_json::json!({
            "span": r.span.name(), "direction": r.direction.name(), "modes": r.modes,
            "rtol": r.rtol, "combined_max_mm": r.max_mm })).collect::<Vec<_>>(),
    })
}

fn markdown(study: &Study, sets: &[OrderSet], other: &[OrderSet], conv: &[ConvRow], amps: &[f64]) -> (String, bool) {
    let mut o = String::new();
    let thr = study.amplitude_threshold;
    let d = study.rope_spacing;
    let law = study.phase_law.name();
    let _ = writeln!(o, "# Rope vibration report: {}\n", study.name);
    if !study.description.is_empty() {
        let _ = writeln!(o, "{}\n", study.description.trim());
    }
    // Summary
    let _ = writeln!(o, "## Summary\n\n| criterion | verdict | detail |\n|---|---|---|");
    for span in SPANS {
        let worst = sets
            .iter()
            .filter(|s| s.span == span)
            .max_by(|a, b| a.combined.max_abs_midspan.total_cmp(&b.combined.max_abs_midspan));
        if let Some(w) = worst {
            let m = w.combined.max_abs_midspan;
            let b_adm = sets
                .iter()
                .filter(|s| s.span == span)
                .map(|s| admissible_amplitude(s, thr))
                .fold(f64::INFINITY, f64::min);
            let _ = writeln!(
                o,
                "| {} midpoint amplitude ≤ {} mm (all orders together) | **{}** | worst {:.2} mm ({:.2} % of d/2) {} at t = {:.2} s; the limit holds for equal wobble amplitudes up to B = {:.2} mm |",
                span.name(),
                num(thr * 1e3),
                if m > thr { "FAIL" } else { "PASS" },
                m * 1e3,
                distance_proportion(m, d, true),
                w.direction.name(),
                w.combined.time_of_max,
                b_adm * 1e3
            );
        }
    }
    let checks = convergence_checks(conv);
    let ok = converged(conv);
    let detail: Vec<String> = checks
        .iter()
        .map(|c| {
            format!(
                "{} {}: N = {} → {}: {:.2} %, rtol/10: {:.2} %",
                c.0.name(),
                c.1.name(),
                c.2,
                c.4,
                change(c.3, c.5),
                change(c.3, c.6)
            )
        })
        .collect();
    let _ = writeln!(
        o,
        "| numerical convergence (< 2 %) | **{}** | {} |",
        if ok { "PASS" } else { "FAIL" },
        detail.join("; ")
    );
    let tension_fails = super::run::criteria_rows_and_inputs(&mut o, study, "");

    // Totals
    let _ = writeln!(
        o,
        "\n## Totals at the study amplitudes (P19 Figs. 7–10)\n\nMaximum over the cycle of the midpoint displacement: each order alone, the sum of the single-order histories (P19 eq. 22), and one run with all orders together (phase law `{law}`). For this linear model the last two agree up to the 0.01 s sampling of the sum. Distance proportion against half the spacing d/2 = {} m (P19's reading, physics.md §6.8) and against d.\n\n| span | direction | order 1 / 2 / 3 [mm] | Σ orders, eq. 22 [mm] | combined [mm] | at t [s] | P (d/2) [%] | P (d) [%] | P19 published [mm] |\n|---|---|---|---|---|---|---|---|---|",
        num(0.5 * d)
    );
    for set in sets {
        let per: Vec<String> = set
            .orders
            .iter()
            .map(|(_, r)| format!("{:.2}", r.max_abs_midspan * 1e3))
            .collect();
        let m = set.combined.max_abs_midspan;
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} |",
            set.span.name(),
            set.direction.name(),
            per.join(" / "),
            set.summed_max().0 * 1e3,
            m * 1e3,
            set.combined.time_of_max,
            distance_proportion(m, d, true),
            distance_proportion(m, d, false),
            published_total(set.span, set.direction) * 1e3
        );
    }
    let _ = writeln!(
        o,
        "\nThe same under phase law `{}` (physics.md §5 E1: the paper's θ = c(t)·t/R doubles the frequency while accelerating and sweeps spurious frequencies while decelerating):\n\n| span | direction | order 1 / 2 / 3 [mm] | Σ orders [mm] | combined [mm] | P19 published [mm] |\n|---|---|---|---|---|---|",
        other_law(study.phase_law).name()
    );
    for set in other {
        let per: Vec<String> = set
            .orders
            .iter()
            .map(|(_, r)| format!("{:.2}", r.max_abs_midspan * 1e3))
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.2} | {:.2} | {:.1} |",
            set.span.name(),
            set.direction.name(),
            per.join(" / "),
            set.summed_max().0 * 1e3,
            set.combined.max_abs_midspan * 1e3,
            published_total(set.span, set.direction) * 1e3
        );
    }
    for set in sets {
        let s = stem(set.span, set.direction);
        let _ = writeln!(
            o,
            "\n![{} {}: per-order histories](orders_{s}.svg)",
            set.span.name(),
            set.direction.name()
        );
    }
    let _ = writeln!(
        o,
        "\nRead these as P19 Figs. 3–10: each order alone, then their sum with the combined run dashed on top. Where the total approaches the threshold the adjacent ropes can touch."
    );

    // Tolerances
    let _ = writeln!(
        o,
        "\n## Wobble tolerance (P19 Figs. 11–12)\n\nTotals and distance proportions for equal wobble amplitudes B = {} mm on every order (linear scaling of the single-order runs). The largest admissible B keeps the total under the limit over the whole cycle:\n\n| span | direction | total at B = {} mm [mm] | B for 5 % of d/2 [mm] | B for 5 % of d [mm] | B for the {} mm threshold [mm] |\n|---|---|---|---|---|---|",
        amps.iter().map(|b| num(b * 1e3)).collect::<Vec<_>>().join(", "),
        amps.iter().map(|b| num(b * 1e3)).collect::<Vec<_>>().join(" / "),
        num(thr * 1e3)
    );
    for set in sets {
        let totals: Vec<String> = amps
            .iter()
            .map(|&b| format!("{:.1}", set.summed_max_at(b) * 1e3))
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} |",
            set.span.name(),
            set.direction.name(),
            totals.join(" / "),
            admissible_amplitude(set, 0.05 * 0.5 * d) * 1e3,
            admissible_amplitude(set, 0.05 * d) * 1e3,
            admissible_amplitude(set, thr) * 1e3
        );
    }
    o.push_str(&any_phase_tolerances(sets, 0.05 * 0.5 * d));
    for set in sets {
        let s = stem(set.span, set.direction);
        let _ = writeln!(
            o,
            "\n![{} {}: tolerance curves](tolerance_{s}.svg)",
            set.span.name(),
            set.direction.name()
        );
    }

    // Convergence
    let _ = writeln!(
        o,
        "\n## Convergence\n\nMaximum midpoint amplitude under the combined excitation against the number of sine modes and the integrator tolerance (physics.md §5 F8: the 1600 m vertical rope has f₁ ≈ 0.08 Hz, so the excitation meets modes 11–34; P19 used 4).\n\n| span | direction | N | rtol | max [mm] |\n|---|---|---|---|---|"
    );
    for r in conv {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:e} | {:.3} |",
            r.span.name(),
            r.direction.name(),
            r.modes,
            r.rtol,
            r.max_mm
        );
    }

    // Model
    let _ = writeln!(
        o,
        "\n## Model and limitations\n\n- Both spans: transverse Galerkin model of a rope span with a linearly varying tension, x from the head sheave, excited by the wobble at the sheave end (physics.md §3.6 with fixes F1 and F3). Catenary: l_c = {} m, θ = {}°, tension from P19 eq. (6) falling by ρ g l_c sin θ towards the drum; {} sine modes. Vertical rope: length l_v(t) between {} m and {} m, {} sine modes, conveyance end `{}`{}.\n- Tension law `{}`; phase law `{}`; modal damping ζ = {} (undamped: resonant peaks grow with the dwell time).\n- {}\n- Integrator: DOP853, rtol = {:e}; maxima over the cubic Hermite interpolant of every step.\n- Rope safety factors and static-tension limits are not modelled yet.",
        num(study.catenary_length),
        num(study.catenary_angle.to_degrees()),
        study.modes,
        num(study.vertical.minimum_length.min(study.ropes.vertical_length0)),
        num(study.longest_vertical_length()),
        study.vertical.modes,
        study.vertical.conveyance_end.name(),
        if study.vertical.conveyance_end == crate::model::span::FarEnd::Guided {
            format!(
                " (roller guides k = {} N/m, c = {} N·s/m as a lateral degree of freedom, fix F2)",
                num(study.vertical.guide_stiffness),
                num(study.vertical.guide_damping)
            )
        } else {
            String::new()
        },
        study.tension_law.name(),
        law,
        study.damping_ratio,
        if study.vertical.longitudinal_modes > 0 {
            format!(
                "Longitudinal chain coupled in: drum → catenary → sheave (J_s/R² = {} kg, no slip, fix F4) → vertical rope → conveyance mass, {} sine modes per span, through the Green strain of both spans (weakly nonlinear: the orders no longer superpose exactly).",
                num(study.sheave_inertia.unwrap_or(0.0) / (study.sheave_radius * study.sheave_radius)),
                study.vertical.longitudinal_modes
            )
        } else {
            "The longitudinal rope motion is not coupled in (`vertical.longitudinal_modes = 0`); the sheave-end lateral displacement is prescribed, so the two spans interact only through their tensions.".to_string()
        },
        study.solver.rtol
    );
    (o, tension_fails)
}
