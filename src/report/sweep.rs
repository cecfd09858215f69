//! The files and the report section of a load sweep: `load_sweep.csv/json`,
//! `resonance_map.json`, `crossings.csv`, `amplitude_frequency.csv`,
//! `sweep_summary.json` and the charts.

use crate::analysis::sweep::SweepAnalysis;
use crate::chart::{self, figures};
use crate::error::Result;
use crate::output::{Csv, num, write_atomic};
use crate::study::Study;
use crate::sweep::load::LoadRow;
use std::fmt::Write;
use std::path::Path;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_default()
}

/// `load_sweep.csv`.
pub fn load_sweep_csv(rows: &[LoadRow]) -> Csv {
    let mut csv = Csv::new(&crate::sweep::load::COLUMNS);
    for r in rows {
        csv.row(&[
            num(r.load_kg),
            r.order.clone(),
            num(r.amplitude_mm),
            opt(r.max_abs_midspan_mm, 6),
            opt(r.time_of_max_s, 4),
            opt(r.f1_min_hz, 6),
            opt(r.f1_max_hz, 6),
            opt(r.max_tension_kn, 4),
            r.status.clone(),
            r.phases_deg.clone(),
            opt(r.tension_factor, 6),
        ]);
    }
    csv
}

/// The orders with a chart: each sweep order, and `all` when combined.
fn charted_orders(study: &Study) -> Vec<String> {
    let mut orders: Vec<String> = study.sweep.orders.iter().map(|m| m.to_string()).collect();
    if study.sweep.combined && study.sweep.orders.len() > 1 {
        orders.push("all".into());
        if study.phase_criterion == crate::study::PhaseCriterion::Worst {
            orders.push("worst".into());
        }
    }
    orders
}

/// The load-sweep rows as files (written first: the journal of a resumable
/// sweep may be removed once they exist).
pub fn write_rows(dir: &Path, s: &SweepAnalysis) -> Result<()> {
    load_sweep_csv(&s.rows).write(&dir.join("load_sweep.csv"))?;
    write_atomic(
        &dir.join("load_sweep.json"),
        serde_json::to_string(&s.rows).expect("rows serialise").as_bytes(),
    )
}

/// Everything else the sweep writes: the map, the curves, the summary and,
/// with `charts`, the figures.
pub fn write_rest(dir: &Path, study: &Study, s: &SweepAnalysis, charts: bool) -> Result<()> {
    let map = &s.map;
    write_atomic(
        &dir.join("resonance_map.json"),
        serde_json::to_string(map).expect("map serialises").as_bytes(),
    )?;
    let mut cx = Csv::new(&[
        "order",
        "mode",
        "axis",
        "value",
        "band_from",
        "band_to",
        "frequency_hz",
        "at_load_kg",
    ]);
    for c in &map.crossings {
        cx.row(&[
            c.order.to_string(),
            c.mode.to_string(),
            c.axis.to_string(),
            format!("{:.4}", c.value),
            format!("{:.4}", c.band.0),
            format!("{:.4}", c.band.1),
            format!("{:.5}", c.frequency_hz),
            num(c.at_load_kg),
        ]);
    }
    cx.write(&dir.join("crossings.csv"))?;
    let mut af = Csv::new(&["frequency_rad_per_s", "time_domain_mm", "closed_form_mm"]);
    for p in &s.frequency {
        af.row(&[
            format!("{:.5}", p.frequency_rad_per_s),
            opt(p.time_domain_mm, 6),
            format!("{:.6}", p.closed_form_mm),
        ]);
    }
    af.write(&dir.join("amplitude_frequency.csv"))?;
    if let Some(b) = &s.uncertainty {
        let phases = crate::analysis::sweep::phase_swing(study, &s.rows);
        super::uncertainty::write(dir, study, b, charts, phases.as_ref())?;
    }
    if charts {
        let banded = chart::uncertainty::band_chart(study);
        for o in charted_orders(study) {
            let mut fig = figures::load_sweep(study, &s.rows, &o);
            if let Some(b) = s.uncertainty.as_ref().filter(|_| o == banded) {
                chart::uncertainty::add_bands(&mut fig.panels[0], b);
            }
            chart::write(&fig, dir, &format!("load_sweep_order{o}"))?;
        }
        let amp = s.frequency_amplitude_mm * 1e-3;
        chart::write(
            &figures::amplitude_frequency(study, s.frequency_load_kg, amp, &s.frequency),
            dir,
            "amplitude_frequency",
        )?;
        chart::write(&figures::resonance_map(study, map), dir, "resonance_map")?;
        chart::write(&figures::motion_profile(study), dir, "motion_profile")?;
        chart::write(&figures::excitation(study, amp), dir, "excitation")?;
        for h in &s.histories {
            chart::write(
                &figures::midspan_histories(&format!("{}: midspan, {}", study.name, h.what), &h.cases),
                dir,
                &h.stem,
            )?;
        }
    }
    let judged = s.rows.iter().filter(|r| crate::analysis::sweep::judged(study, r));
    let (failed, above) = judged.fold((0, 0), |(f, a), r| {
        (
            f + usize::from(r.status != "ok"),
            a + usize::from(
                r.max_abs_midspan_mm
                    .is_some_and(|m| m > study.amplitude_threshold * 1e3),
            ),
        )
    });
    let summary = serde_json::json!({
        "study": study.name,
        "cases": s.rows.len(),
        "failed_cases": s.rows.iter().filter(|r| r.status != "ok").count(),
        "judged_cases_failed": failed,
        "judged_cases_above_threshold": above,
        "verdict": s.verdict,
        "verdict_rule": "operating load range, amplitude up to the study's design amplitude",
        "load_sweep_wall_s": s.wall_s,
        "uncertainty_wall_s": s.uncertainty.as_ref().map(|_| s.uncertainty_wall_s),
        "tasks_resumed_from_journal": s.resumed,
        "threads": s.threads,
        "parallel": s.parallel,
    });
    write_atomic(
        &dir.join("sweep_summary.json"),
        serde_json::to_string_pretty(&summary).expect("json").as_bytes(),
    )
}

/// The *Robustness* section: at the governing load of the sweep (the largest
/// judged row at the study's amplitude), the response at the study's phases
/// beside the worst phases, the random samples and the worst rope, with the
/// phases and the tension factor that reach them, and which unknown moves
/// the answer most.
pub fn robustness(study: &Study, sw: &SweepAnalysis) -> String {
    let mut o = String::new();
    let design_mm = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max) * 1e3;
    let at_design = |r: &&LoadRow| judged_at_design(study, design_mm, r);
    let Some(governing) = sw
        .rows
        .iter()
        .filter(at_design)
        .filter(|r| r.max_abs_midspan_mm.is_some() && !crate::sweep::deviation::is_rope(r))
        .reduce(|a, b| {
            if b.max_abs_midspan_mm > a.max_abs_midspan_mm {
                b
            } else {
                a
            }
        })
    else {
        return o;
    };
    let load = governing.load_kg;
    let here: Vec<&LoadRow> = sw.rows.iter().filter(at_design).filter(|r| r.load_kg == load).collect();
    let combined = study.sweep.combined && study.sweep.orders.len() > 1;
    let worst_criterion = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    let rope_label = if combined && worst_criterion {
        "worst"
    } else if combined {
        "all"
    } else {
        ""
    };
    let lines = robustness_cases(study, &here, combined, rope_label);
    robustness_table(&mut o, study, load, design_mm, &lines);
    let mut swings = (None, None);
    if combined {
        swings = phases_paragraph(&mut o, study, &sw.rows, &here, design_mm, rope_label);
        deviation_paragraph(&mut o, study);
    }
    measured_factors_paragraph(&mut o, study);
    if let Some(b) = &sw.uncertainty {
        o.push_str(&super::uncertainty::markdown(
            study,
            b,
            sw.uncertainty_wall_s,
            swings.0,
            swings.1,
            crate::analysis::sweep::phase_swing(study, &sw.rows).as_ref(),
        ));
    }
    o
}

/// Whether a row is judged and at the study's design amplitude `design_mm`
/// [mm].
fn judged_at_design(study: &Study, design_mm: f64, r: &LoadRow) -> bool {
    crate::analysis::sweep::judged(study, r) && (r.amplitude_mm - design_mm).abs() < 1e-9 * design_mm.max(1.0)
}

/// The cases of the robustness table, each with its row at the governing
/// load (`here`): all orders at the study's phases, at their worst phases
/// and the worst random phase set (when `combined`), each order alone, and
/// the worst rope (`rope_label` names its row).
fn robustness_cases<'a>(
    study: &Study,
    here: &[&'a LoadRow],
    combined: bool,
    rope_label: &str,
) -> Vec<(String, &'a LoadRow)> {
    let find = |label: &str| here.iter().find(|r| r.order == label).copied();
    let worst_criterion = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    let mut lines: Vec<(String, &LoadRow)> = Vec::new();
    if combined {
        if let Some(r) = find("all") {
            lines.push(("all orders, the study's phases (nominal)".into(), r));
        }
        if let Some(r) = find("worst") {
            lines.push(("all orders, their worst phases (eq. (52))".into(), r));
        }
        let samples = here.iter().filter(|r| r.order.starts_with("all#")).max_by(|a, b| {
            a.max_abs_midspan_mm
                .unwrap_or(0.0)
                .total_cmp(&b.max_abs_midspan_mm.unwrap_or(0.0))
        });
        if let Some(r) = samples {
            lines.push((
                format!(
                    "all orders, the worst of {} random phase sets",
                    study.sweep.phase_samples
                ),
                r,
            ));
        }
    }
    for m in &study.sweep.orders {
        if let Some(r) = find(&m.to_string()) {
            let what = if worst_criterion {
                "at its worst phase"
            } else {
                "at its study phase"
            };
            lines.push((format!("order {m} alone, {what}"), r));
        }
    }
    if crate::study::deviation::judges_ropes(study)
        && !rope_label.is_empty()
        && let Some(r) = find(&format!("{rope_label}{}", crate::sweep::deviation::ROPE))
    {
        lines.push((
            format!(
                "all orders at {}, {} (eq. ({}))",
                if worst_criterion {
                    "their worst phases"
                } else {
                    "the study's phases"
                },
                crate::study::deviation::worst_rope_label(study),
                if study.rope_tension_factors.is_empty() {
                    "54"
                } else {
                    "54e"
                }
            ),
            r,
        ));
    }
    lines
}

/// The heading of the section, what is unknown, and the table of the cases
/// at the governing load `load` [kg] and amplitude `design_mm` [mm].
fn robustness_table(o: &mut String, study: &Study, load: f64, design_mm: f64, lines: &[(String, &LoadRow)]) {
    let _ = writeln!(
        o,
        "
## Robustness

The unknowns at design time are the relative phases of the wobble orders{} At the governing load of the sweep, {} kg, A = {} mm per order:

| case | max amplitude [mm] | t [s] | phases [°] | rope tension factor |
|---|---:|---:|---|---:|",
        if !study.rope_tension_factors.is_empty() {
            " and the ropes' tensions (here measured: `hoist.rope_tension_factors`)."
        } else if study.rope_tension_deviation > 0.0 {
            " and the rope-to-rope tension deviation."
        } else {
            " (and, not set in this study, the rope-to-rope tension deviation: `hoist.rope_tension_deviation_percent`)."
        },
        num(load),
        num(design_mm)
    );
    for (what, r) in lines {
        let phases = if r.phases_deg.is_empty() {
            "the study's".to_string()
        } else {
            r.phases_deg
                .split(';')
                .filter_map(|p| p.parse::<f64>().ok())
                .map(|p| format!("{p:.0}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(
            o,
            "| {what} | {} | {} | {phases} | {} |",
            opt(r.max_abs_midspan_mm, 2),
            opt(r.time_of_max_s, 2),
            r.tension_factor.map_or("1".into(), |f| format!("{f:.4}"))
        );
    }
}

/// With the orders combined: how far the wobble phases and the worst rope
/// move the answer at the governing load (`here`), how many loads the worst
/// rope brings above the threshold, and what the verdicts judge; returns the
/// two swings [mm] (phases, rope) for the comparison of the unknowns.
fn phases_paragraph(
    o: &mut String,
    study: &Study,
    rows: &[LoadRow],
    here: &[&LoadRow],
    design_mm: f64,
    rope_label: &str,
) -> (Option<f64>, Option<f64>) {
    let thr = study.amplitude_threshold * 1e3;
    let worst_criterion = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    let value = |label: &str| {
        here.iter()
            .find(|r| r.order == label)
            .and_then(|r| r.max_abs_midspan_mm)
    };
    let mut swings = (None, None);
    let nominal = value("all");
    let phase = value("worst");
    let rope = value(&format!("{rope_label}{}", crate::sweep::deviation::ROPE));
    let mut text = String::new();
    if let (Some(n), Some(w)) = (nominal, phase) {
        swings = (Some(w - n), rope.map(|r| r - w));
        let _ = write!(
            text,
            "The wobble phases move the answer by {:+.2} mm ({:+.1} %) from the study's phases to the worst.",
            w - n,
            (w / n - 1.0) * 100.0
        );
        if let Some(r) = rope {
            let rope_full = format!("{rope_label}{}", crate::sweep::deviation::ROPE);
            let above = |label: &str| {
                let loads: Vec<f64> = rows
                    .iter()
                    .filter(|q| judged_at_design(study, design_mm, q))
                    .filter(|q| q.order == label && q.max_abs_midspan_mm.is_some_and(|v| v > thr))
                    .map(|q| q.load_kg)
                    .collect();
                match (loads.first(), loads.last()) {
                    (Some(a), Some(b)) => format!("{} loads ({} – {} kg)", loads.len(), num(*a), num(*b)),
                    _ => "no load".into(),
                }
            };
            let _ = write!(
                text,
                " The {} adds {:+.2} mm at this load; its effect is to bring neighbouring loads into resonance: above {} mm, {} for the mean rope against {} for the worst rope.",
                if study.rope_tension_factors.is_empty() {
                    "rope tension deviation"
                } else {
                    "spread of the measured rope tensions"
                },
                r - w,
                num(thr),
                above(rope_label),
                above(&rope_full)
            );
        }
    }
    let _ = writeln!(
        o,
        "
{text} The summary's amplitude verdicts judge {}{}.",
        if worst_criterion {
            "the worst phases (`criteria.phases = \"worst\"`), so they hold for any phases"
        } else {
            "the study's phases only (`criteria.phases = \"study\"`)"
        },
        if crate::study::deviation::judges_ropes(study) {
            " and, in the load sweep, the worst rope"
        } else {
            ""
        }
    );
    swings
}

/// Under a law that counts the rope's weight, how a rope tension deviation
/// reaches the worst rope (eqs. (54), (54b), (54d)).
fn deviation_paragraph(o: &mut String, study: &Study) {
    if study.rope_tension_deviation > 0.0
        && study.tension_law != crate::model::tension::TensionLaw::ConveyanceAndPayload
    {
        let dev = crate::study::deviation::carried_mass(study) - study.ropes.conveyance_mass;
        let miss = crate::study::deviation::mismatch_mass(study);
        let cells = crate::study::deviation::cell_count(study);
        let step = crate::grid::step(&study.sweep.loads).map_or("(one load)".into(), num);
        let how = if cells == 1 {
            format!(
                "each worst-rope value is the mean rope at the equivalent payload of eq. (54), counting the hanging rope mass at mid-travel W_m = {} kg, which carries the rope's tension exactly at mid-travel and within {} kg of conveyance mass elsewhere (eq. (54b), from the imbalance of the tail and head ropes), against the sweep's load step of {step} kg.",
                num(dev.round()),
                num((miss * 100.0).round() / 100.0),
            )
        } else {
            format!(
                "the imbalance of the tail and head ropes makes the equivalent payload of eq. (54) miss a rope's tension by up to {} kg of conveyance mass (eq. (54b)), more than half the sweep's load step of {step} kg, so the tension factors are cut into {cells} cells (eq. (54d)): each cell's ropes are simulated with the tension scaled by the cell's middle factor at their equivalent payloads (counting the hanging rope mass at mid-travel W_m = {} kg), within {} kg of conveyance mass, and each worst-rope value is the largest over every cell.",
                num((miss * 100.0).round() / 100.0),
                num(dev.round()),
                num((miss / cells as f64 * 100.0).round() / 100.0),
            )
        };
        let _ = writeln!(
            o,
            "
Under `catenary.tension_law = \"{}\"` ({}), the rope's own weight scales with its tension factor too: {how}",
            study.tension_law.name(),
            study.tension_law.label(),
        );
    }
}

/// The measured rope tension factors and how the worst rope is taken from
/// them (eq. (54e)).
fn measured_factors_paragraph(o: &mut String, study: &Study) {
    if !study.rope_tension_factors.is_empty() {
        let _ = writeln!(
            o,
            "
The rope tension factors are measured (`hoist.rope_tension_factors`: {}): each worst-rope value (`…/rope`) is the largest over those ropes and the mean rope, each simulated with its tension scaled by its factor at the load itself (eq. (54e): exact, no equivalent payload); the per-rope tension criteria use the heaviest, {} × the mean.",
            study
                .rope_tension_factors
                .iter()
                .map(|&f| num(f))
                .collect::<Vec<_>>()
                .join(", "),
            num(crate::study::deviation::heaviest_factor(study))
        );
    }
}

/// The load-sweep and resonance-map sections of the report.
pub fn markdown(study: &Study, sw: &SweepAnalysis) -> String {
    let mut o = String::new();
    let thr = study.amplitude_threshold * 1e3;
    let spec = &study.sweep;
    let orders: Vec<String> = spec.orders.iter().map(u32::to_string).collect();
    let amplitudes: Vec<f64> = spec.amplitudes.iter().map(|a| a * 1e3).collect();
    let _ = writeln!(
        o,
        "\n## Load sweep\n\n{} from {} to {} kg, orders {} one at a time{}, amplitudes {} ({} rows, {:.1} s). Files: `load_sweep.csv`, `load_sweep.json`.\n",
        crate::output::count(spec.loads.len(), "load"),
        num(spec.loads.first().copied().unwrap_or(0.0)),
        num(spec.loads.last().copied().unwrap_or(0.0)),
        orders.join(", "),
        if spec.combined { " and all together" } else { "" },
        crate::output::list(&amplitudes, "mm"),
        sw.rows.len(),
        sw.wall_s
    );
    let _ = writeln!(
        o,
        "| order | amplitude [mm] | peak [mm] | at load [kg] | loads above {} mm [kg] |\n|---|---|---|---|---|",
        num(thr)
    );
    let charted = charted_orders(study);
    let mut tabled = charted.clone();
    if crate::study::deviation::judges_ropes(study) {
        tabled.extend(charted.iter().map(|o| format!("{o}{}", crate::sweep::deviation::ROPE)));
    }
    for ord in &tabled {
        for &a in &spec.amplitudes {
            let sel: Vec<_> = sw
                .rows
                .iter()
                .filter(|r| &r.order == ord && (r.amplitude_mm - a * 1e3).abs() < 1e-9)
                .collect();
            let peak = sel
                .iter()
                .filter_map(|r| r.max_abs_midspan_mm.map(|m| (m, r.load_kg)))
                .max_by(|x, y| x.0.total_cmp(&y.0));
            let above: Vec<f64> = sel
                .iter()
                .filter(|r| r.max_abs_midspan_mm.is_some_and(|m| m > thr))
                .map(|r| r.load_kg)
                .collect();
            let above_text = match (above.first(), above.last()) {
                (Some(lo), Some(hi)) => format!("{} – {} ({} loads)", num(*lo), num(*hi), above.len()),
                _ => "none".into(),
            };
            if let Some((m, l)) = peak {
                let _ = writeln!(o, "| {ord} | {} | {m:.2} | {} | {above_text} |", num(a * 1e3), num(l));
            }
        }
    }
    for ord in &charted {
        o.push_str(&super::figure(
            &format!("load sweep, order {ord}"),
            &format!("load_sweep_order{ord}"),
            &format!(
                "Maximum midspan amplitude over the cycle against hoisting load, {}, one line per wobble amplitude A; dashed: the threshold; shaded: the operating load range.",
                crate::model::excitation::order_words(ord)
            ),
        ));
    }
    let _ = writeln!(
        o,
        "\nThe shaded band of each chart is the operating load range; where a curve crosses the threshold line inside it, adjacent catenaries can collide. {}\n",
        if study.damping_ratio == 0.0 && study.high_orders.stiffness_damping == 0.0 {
            "The model is undamped unless the study sets a damping ratio, so resonance peaks scale with the time spent at the resonant speed (docs/model.md eq. (37))."
        } else {
            "The study's damping bounds the resonance peaks; an undamped peak would scale with the time spent at the resonant speed (docs/model.md eq. (37))."
        }
    );
    let _ = writeln!(
        o,
        "## Resonance map\n\nCatenary natural frequencies {} at maximum speed against load, and against maximum speed at {} kg, with the wobble-order lines m·v/(2πR) (eq. (12)). Crossings, with the ±{} % band:\n\n| order | mode | axis | crossing | band |\n|---|---|---|---|---|",
        if study.high_orders.bending_stiffness > 0.0 {
            "f_n of the moving rope with its bending stiffness (docs/model.md eq. (66))"
        } else {
            "f_n = n(c² − V²)/(2cL_c) (docs/model.md eq. (21))"
        },
        num(sw.map.speed_map_load_kg),
        num(sw.map.margin * 100.0)
    );
    if sw.map.crossings.is_empty() {
        let _ = writeln!(o, "| – | – | – | no crossing in the mapped ranges | – |");
    }
    for c in &sw.map.crossings {
        // kg to 1, m/s to 0.01.
        let (unit, digits) = if c.axis == "load" { ("kg", 0) } else { ("m/s", 2) };
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.digits$} {unit} | {:.digits$} – {:.digits$} {unit} |",
            c.order, c.mode, c.axis, c.value, c.band.0, c.band.1
        );
    }
    let mut figures = vec![
        (
            "resonance map".to_string(),
            "resonance_map".to_string(),
            format!(
                "Top: the catenary's natural frequencies at maximum speed (solid) and their range over the cycle (dashed) against load, with each wobble order's excitation frequency at maximum speed (horizontal lines); shaded: the operating load range. Bottom: the same frequencies and the order lines against maximum speed at {} kg. Where an order line meets a natural frequency, that order resonates.",
                num(sw.map.speed_map_load_kg)
            ),
        ),
        (
            "amplitude–frequency".to_string(),
            "amplitude_frequency".to_string(),
            "Maximum midspan amplitude against the excitation frequency at a fixed catenary: the time-domain response from rest over the constant-speed dwell (solid) and the closed-form steady state (dashed); the grey verticals are the wobble orders at maximum speed.".to_string(),
        ),
        (
            "motion profile".to_string(),
            "motion_profile".to_string(),
            format!("The hoisting cycle: {}.", crate::chart::figures::motion_caption(study)),
        ),
        (
            "sheave-end excitation".to_string(),
            "excitation".to_string(),
            "The axial wobble of the sheave at the catenary's end, e(t), for each order alone at the chart's amplitude, over the cycle.".to_string(),
        ),
    ];
    for h in &sw.histories {
        figures.push((
            format!("midspan, {}", h.what),
            h.stem.clone(),
            format!(
                "Midspan displacement y(L_c/2, t) over the cycle at {}, one panel per wobble order alone (its load and amplitude in the panel's title).",
                h.what
            ),
        ));
    }
    for (alt, stem, caption) in figures {
        o.push_str(&super::figure(&alt, &stem, &caption));
    }
    o
}
