//! `hoist run`: everything the study asks for, written as a report under
//! `reports/<study>/`: each analysis load with each wobble order alone and
//! all orders together, a results table, a verdict against the amplitude
//! threshold, and the time history of the governing case.

use super::simulate::{Summary, history_csv, history_name};
use super::{OrderChoice, Outcome};
use crate::error::{Error, Result};
use crate::output::{Csv, write_atomic};
use crate::solve::{Case, CycleResult, simulate_cycle};
use crate::study::{self, Study, derived};
use std::fmt::Write;
use std::path::{Path, PathBuf};

struct Row {
    choice: OrderChoice,
    case: Case,
    outcome: std::result::Result<CycleResult, Error>,
}

/// Numerical convergence of the governing case: the maximum midspan
/// amplitude with N and 2N modes, and with rtol and rtol/10.
struct Convergence {
    label: String,
    base: f64,
    double_modes: f64,
    tight_rtol: f64,
}

impl Convergence {
    fn change(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }
    fn converged(&self) -> bool {
        Self::change(self.base, self.double_modes) < 0.01 && Self::change(self.base, self.tight_rtol) < 0.01
    }
}

fn convergence(study: &Study, case: &Case, label: String) -> Result<Convergence> {
    let base = simulate_cycle(study, case, false)?.max_abs_midspan;
    let mut more = study.clone();
    more.modes *= 2;
    let double_modes = simulate_cycle(&more, case, false)?.max_abs_midspan;
    let mut tight = study.clone();
    tight.solver.rtol = (tight.solver.rtol / 10.0).max(1e-13);
    let tight_rtol = simulate_cycle(&tight, case, false)?.max_abs_midspan;
    Ok(Convergence {
        label,
        base,
        double_modes,
        tight_rtol,
    })
}

pub fn run(path: &Path, out: Option<PathBuf>, quiet: bool) -> Result<Outcome> {
    let mut laps = crate::report::manifest::Laps::start();
    let study_bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let study = study::load(path)?;
    if study.kind == study::HoistKind::DrumWinder {
        return super::winder::run(&study, &study_bytes, out, quiet, laps);
    }
    let dir = out.unwrap_or_else(|| Path::new("reports").join(&study.name));
    let mut choices: Vec<OrderChoice> = study.active_orders().iter().map(|o| OrderChoice::One(o.m)).collect();
    if choices.len() > 1 {
        choices.push(OrderChoice::All);
    }
    let mut rows = Vec::new();
    let total = study.analysis_loads.len() * choices.len();
    for &payload in &study.analysis_loads {
        for &choice in &choices {
            let case = Case {
                payload,
                orders: study.orders_for(choice, None)?,
            };
            if !quiet {
                eprintln!("[{}/{total}] load {payload} kg, order {choice}", rows.len() + 1);
            }
            let outcome = simulate_cycle(&study, &case, false);
            rows.push(Row { choice, case, outcome });
        }
    }

    // Governing case: the largest amplitude; re-run it with its history.
    let governing = rows
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|o| (r, o.max_abs_midspan)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(r, _)| (r.case.clone(), r.choice));
    laps.lap("analysis cases");
    let mut history_file = None;
    let mut conv = None;
    if let Some((case, choice)) = &governing {
        let r = simulate_cycle(&study, case, true)?;
        let name = history_name(case, *choice);
        history_csv(&r).write(&dir.join(&name))?;
        history_file = Some(name);
        laps.lap("governing history");
        conv = Some(convergence(
            &study,
            case,
            format!("load {} kg, order {choice}", case.payload),
        )?);
        laps.lap("convergence check");
    }

    let mut csv = Csv::new(&crate::sweep::load::COLUMNS);
    let mut summaries = Vec::new();
    let mut failures = 0;
    let mut exceed = 0;
    for r in &rows {
        let amp: f64 = r.case.orders.iter().map(|o| o.amplitude * 1e3).sum();
        match &r.outcome {
            Ok(o) => {
                let s = Summary::new(&study, &r.case, r.choice, o);
                if s.exceeds_threshold {
                    exceed += 1;
                }
                csv.row(&[
                    r.case.payload.to_string(),
                    r.choice.to_string(),
                    format!("{amp}"),
                    format!("{:.4}", s.max_abs_midspan_mm),
                    format!("{:.3}", s.time_of_max_s),
                    format!("{:.5}", s.catenary_f1_hz_min),
                    format!("{:.5}", s.catenary_f1_hz_max),
                    format!("{:.3}", s.max_tension_kn),
                    "ok".into(),
                    String::new(),
                ]);
                summaries.push(serde_json::to_value(&s).expect("summary serialises"));
            }
            Err(e) => {
                failures += 1;
                let msg = e.to_string().replace(',', ";");
                csv.row(&[
                    r.case.payload.to_string(),
                    r.choice.to_string(),
                    format!("{amp}"),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    String::new(),
                    format!("failed: {msg}"),
                    String::new(),
                ]);
                summaries.push(serde_json::json!({
                    "load_kg": r.case.payload, "order": r.choice.to_string(), "status": format!("failed: {e}")
                }));
            }
        }
    }
    csv.write(&dir.join("cases.csv"))?;
    let json = serde_json::json!({
        "engine_version": env!("CARGO_PKG_VERSION"),
        "study": study.name,
        "study_file": study.source.display().to_string(),
        "amplitude_threshold_mm": study.amplitude_threshold * 1e3,
        "cases": summaries,
        "failed_cases": failures,
        "cases_above_threshold": exceed,
    });
    write_atomic(
        &dir.join("summary.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )?;
    let sweep = if study.sweep_requested {
        let bar = super::progress::Bar::new(quiet);
        let sw = super::sweep::write_all(&study, &dir, true, true, &bar)?;
        laps.lap("sweep, map and charts");
        Some(sw)
    } else {
        None
    };
    let sweep_fails = sweep.as_ref().is_some_and(|s| s.outcome == Outcome::CriterionFails);
    let (design_row, design_md) = if study.design_requested {
        let (row, md) = design_step(&study, &dir, quiet)?;
        laps.lap("design optimisation");
        (row, md)
    } else {
        (String::new(), String::new())
    };
    let (mut report, tension_fails) = markdown(
        &study,
        &rows,
        exceed,
        failures,
        history_file.as_deref(),
        sweep.as_ref(),
        conv.as_ref(),
        &design_row,
    );
    if let Some(sw) = &sweep {
        report.push_str(&sweep_markdown(&study, sw));
    }
    report.push_str(&design_md);
    crate::report::html::write_documents(&dir, &report, &format!("Catenary vibration report: {}", study.name))?;
    laps.lap("report");
    crate::report::manifest::write(
        &dir,
        &study,
        &study_bytes,
        &laps,
        serde_json::json!({
            "constant_speed_stage": if study.solver.exact_constant_speed { "exact" } else { "time_stepping" },
        }),
    )?;
    if !quiet {
        eprintln!("report written to {}", dir.join("report.md").display());
    }
    Ok(if exceed > 0 || failures > 0 || sweep_fails || tension_fails {
        Outcome::CriterionFails
    } else {
        Outcome::Pass
    })
}

/// The load-sweep and resonance-map section of the report.
fn sweep_markdown(study: &Study, sw: &super::sweep::SweepOutputs) -> String {
    let mut o = String::new();
    let thr = study.amplitude_threshold * 1e3;
    let spec = &study.sweep;
    let _ = writeln!(
        o,
        "\n## Load sweep\n\n{} loads from {} to {} kg, orders {:?} one at a time{}, amplitudes {:?} mm ({} rows, {:.1} s). Files: `load_sweep.csv`, `load_sweep.json`.\n",
        spec.loads.len(),
        spec.loads.first().copied().unwrap_or(0.0),
        spec.loads.last().copied().unwrap_or(0.0),
        spec.orders,
        if spec.combined { " and all together" } else { "" },
        spec.amplitudes.iter().map(|a| a * 1e3).collect::<Vec<_>>(),
        sw.rows.len(),
        sw.wall_s
    );
    let _ = writeln!(
        o,
        "| order | amplitude [mm] | peak [mm] | at load [kg] | loads above {} mm [kg] |\n|---|---|---|---|---|",
        crate::output::num(thr)
    );
    let mut orders: Vec<String> = spec.orders.iter().map(|m| m.to_string()).collect();
    if spec.combined && spec.orders.len() > 1 {
        orders.push("all".into());
    }
    for ord in &orders {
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
                (Some(lo), Some(hi)) => format!("{lo} – {hi} ({} loads)", above.len()),
                _ => "none".into(),
            };
            if let Some((m, l)) = peak {
                let _ = writeln!(
                    o,
                    "| {ord} | {} | {m:.2} | {l} | {above_text} |",
                    crate::output::num(a * 1e3)
                );
            }
        }
    }
    for ord in &orders {
        let _ = writeln!(o, "\n![load sweep, order {ord}](load_sweep_order{ord}.svg)");
    }
    let _ = writeln!(
        o,
        "\nRead these charts as P16 Figs. 10–12: the shaded band is the operating load range; where a curve crosses the threshold line inside it, adjacent catenaries can collide. The model is undamped unless the study sets a damping ratio, so resonance peaks scale with the time spent at the resonant speed.\n"
    );
    let _ = writeln!(
        o,
        "## Resonance map\n\nCatenary natural frequencies f_n = n(c² − V²)/(2cL_c) at maximum speed against load, and against maximum speed at {} kg, with the wobble-order lines m·v/(2πR). Crossings, with the ±{}% band:\n\n| order | mode | axis | crossing | band |\n|---|---|---|---|---|",
        sw.map.speed_map_load_kg,
        crate::output::num(sw.map.margin * 100.0)
    );
    if sw.map.crossings.is_empty() {
        let _ = writeln!(o, "| – | – | – | no crossing in the mapped ranges | – |");
    }
    for c in &sw.map.crossings {
        let unit = if c.axis == "load" { "kg" } else { "m/s" };
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.2} {unit} | {:.2} – {:.2} {unit} |",
            c.order, c.mode, c.axis, c.value, c.band.0, c.band.1
        );
    }
    for (title, stem) in [
        ("resonance map", "resonance_map"),
        ("amplitude–frequency", "amplitude_frequency"),
        ("motion profile", "motion_profile"),
        ("sheave-end excitation", "excitation"),
        ("midspan, full load", "midspan_full_load"),
        ("midspan, no load", "midspan_no_load"),
    ] {
        let _ = writeln!(o, "\n![{title}]({stem}.svg)");
    }
    o
}

#[allow(clippy::too_many_arguments)]
fn markdown(
    study: &Study,
    rows: &[Row],
    exceed: usize,
    failures: usize,
    history: Option<&str>,
    sweep: Option<&super::sweep::SweepOutputs>,
    conv: Option<&Convergence>,
    design_row: &str,
) -> (String, bool) {
    let mut o = String::new();
    let thr = crate::output::num(study.amplitude_threshold * 1e3);
    let worst = rows
        .iter()
        .filter_map(|r| r.outcome.as_ref().ok().map(|x| (r, x)))
        .max_by(|a, b| a.1.max_abs_midspan.total_cmp(&b.1.max_abs_midspan));
    let _ = writeln!(o, "# Catenary vibration report: {}\n", study.name);
    if !study.description.is_empty() {
        let _ = writeln!(o, "{}\n", study.description.trim());
    }
    let _ = writeln!(o, "## Summary\n");
    let verdict = if failures > 0 {
        "NOT CHECKED (some cases failed to simulate)"
    } else if exceed > 0 {
        "FAIL"
    } else {
        "PASS"
    };
    let _ = writeln!(o, "| criterion | verdict | detail |\n|---|---|---|");
    if let Some((r, x)) = worst {
        let _ = writeln!(
            o,
            "| catenary midspan amplitude ≤ {thr} mm | **{verdict}** | worst case {:.2} mm at load {} kg, order {}, t = {:.2} s; {exceed} of {} cases above the threshold |",
            x.max_abs_midspan * 1e3,
            r.case.payload,
            r.choice,
            x.time_of_max,
            rows.len()
        );
    }
    if let Some(sw) = sweep {
        let judged: Vec<_> = sw.rows.iter().filter(|r| super::sweep::verdict_row(study, r)).collect();
        let above = judged
            .iter()
            .filter(|r| {
                r.max_abs_midspan_mm
                    .is_some_and(|m| m > study.amplitude_threshold * 1e3)
            })
            .count();
        let failed = judged.iter().filter(|r| r.status != "ok").count();
        let worst = judged
            .iter()
            .filter_map(|r| r.max_abs_midspan_mm.map(|m| (m, r)))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let v = if failed > 0 {
            "NOT CHECKED"
        } else if above > 0 {
            "FAIL"
        } else {
            "PASS"
        };
        if let Some((m, r)) = worst {
            let _ = writeln!(
                o,
                "| load sweep over the operating range ≤ {thr} mm | **{v}** | worst {m:.2} mm at {} kg, order {}, A = {} mm; {above} of {} judged rows above, {failed} failed |",
                r.load_kg,
                r.order,
                crate::output::num(r.amplitude_mm),
                judged.len()
            );
        }
    }
    if let Some(c) = conv {
        let _ = writeln!(
            o,
            "| numerical convergence (N vs 2N, rtol vs rtol/10, < 1 %) | **{}** | governing case {}: {:.3} / {:.3} / {:.3} mm |",
            if c.converged() { "PASS" } else { "FAIL" },
            c.label,
            c.base * 1e3,
            c.double_modes * 1e3,
            c.tight_rtol * 1e3
        );
    }
    let tension_fails = criteria_rows_and_inputs(&mut o, study, design_row);
    let d = derived::derive(study);
    let _ = writeln!(
        o,
        "\n## Catenary natural frequency by stage\n\nMoving-string f₁ = (c² − V²)/(2cL_c), c = √(T_c/ρ), at the start and end of each stage.\n\n| load [kg] | stage | T_c [kN] | f₁ [Hz] | rope tension [kN] |\n|---|---|---|---|---|"
    );
    for r in &d.stages {
        let _ = writeln!(
            o,
            "| {} | {} | {:.2} → {:.2} | {:.4} → {:.4} | {:.2} → {:.2} |",
            r.payload_kg,
            r.stage,
            r.catenary_tension_kn.0,
            r.catenary_tension_kn.1,
            r.catenary_f1_hz.0,
            r.catenary_f1_hz.1,
            r.rope_tension_kn.0,
            r.rope_tension_kn.1
        );
    }
    let _ = writeln!(
        o,
        "\nExcitation at maximum speed:\n\n| order | amplitude [mm] | ω [rad/s] | f [Hz] |\n|---|---|---|---|"
    );
    for r in &d.orders {
        let _ = writeln!(
            o,
            "| {} | {} | {:.4} | {:.4} |",
            r.order, r.amplitude_mm, r.frequency_rad_per_s, r.frequency_hz
        );
    }
    let _ = writeln!(
        o,
        "\n## Results\n\nMaximum |y(L_c/2, t)| over the whole hoisting cycle, from rest.\n\n| load [kg] | order | max midspan [mm] | t of max [s] | f₁ range [Hz] | max rope tension [kN] | status |\n|---|---|---|---|---|---|---|"
    );
    for r in rows {
        match &r.outcome {
            Ok(x) => {
                let _ = writeln!(
                    o,
                    "| {} | {} | {:.3} | {:.2} | {:.4} – {:.4} | {:.2} | {} |",
                    r.case.payload,
                    r.choice,
                    x.max_abs_midspan * 1e3,
                    x.time_of_max,
                    x.f1_range.0,
                    x.f1_range.1,
                    x.max_rope_tension / 1e3,
                    if x.max_abs_midspan > study.amplitude_threshold {
                        "above threshold"
                    } else {
                        "ok"
                    }
                );
            }
            Err(e) => {
                let _ = writeln!(o, "| {} | {} | – | – | – | – | failed: {e} |", r.case.payload, r.choice);
            }
        }
    }
    if let Some(h) = history {
        let _ = writeln!(
            o,
            "\nThe time history of the governing case is in `{h}`; all cases are in `cases.csv` and `summary.json`."
        );
    }
    if let Some(c) = conv {
        let _ = writeln!(
            o,
            "\n## Convergence\n\nThe governing case ({}) run again with twice the modes and a tenth of the tolerance:\n\n| setting | max midspan [mm] | change |\n|---|---|---|\n| N = {}, rtol = {:e} | {:.4} | – |\n| N = {} | {:.4} | {:.3} % |\n| rtol = {:e} | {:.4} | {:.3} % |",
            c.label,
            study.modes,
            study.solver.rtol,
            c.base * 1e3,
            2 * study.modes,
            c.double_modes * 1e3,
            100.0 * Convergence::change(c.base, c.double_modes),
            (study.solver.rtol / 10.0).max(1e-13),
            c.tight_rtol * 1e3,
            100.0 * Convergence::change(c.base, c.tight_rtol)
        );
    }
    let _ = writeln!(
        o,
        "\n## Model and limitations\n\n- Catenary: axially moving string of constant length, Galerkin with {} sine modes (physics.md §1.5 eqs. 32–34), fixed at the friction pulley and driven by the head-sheave wobble at the sheave end.\n- Tension law `{}`; phase law `{}`; modal damping ζ = {}.\n- {}\n- Integrator: DOP853 with rtol = {:e}; the maximum is taken over the cubic Hermite interpolant of every step.\n- Rope tensions are quasistatic (eq. 30); the vibratory rope force is not added to them.",
        study.modes,
        study.tension_law.name(),
        study.phase_law.name(),
        study.damping_ratio,
        if study.damping_ratio == 0.0 {
            "The model is undamped: at resonance the peak grows with the dwell time (≈ 2·A·f₁·t), so peak values depend on the stage durations."
        } else {
            "Modal damping is applied at the moving-string frequency of each mode."
        },
        study.solver.rtol
    );
    (o, tension_fails)
}

/// The summary rows of the rope-tension criteria and `extra_rows` (e.g.
/// the recommended design change), closing the summary table, then the
/// inputs table and the rope-tension section (shared by every report).
/// Returns true if a checked tension criterion fails.
pub(super) fn criteria_rows_and_inputs(o: &mut String, study: &Study, extra_rows: &str) -> bool {
    let (rows, fails) = crate::report::criteria::tension_rows(study);
    let _ = writeln!(o, "{rows}{extra_rows}");
    let _ = writeln!(o, "## Inputs\n\n| quantity | value |\n|---|---|");
    for (k, v) in super::check::inputs_table(study) {
        let _ = writeln!(o, "| {k} | {v} |");
    }
    o.push_str(&crate::report::criteria::tension_section(study));
    fails
}

/// The study's `[design]` searches (preload, multi-variable) at its design
/// thresholds, written to `optimization.json` and the charts; returns the
/// summary row and the report section.
fn design_step(study: &Study, dir: &Path, quiet: bool) -> Result<(String, String)> {
    let d = &study.design;
    let fine = super::optimize::operating_study(study);
    let thresholds: Vec<f64> = d.thresholds.iter().map(|&t| crate::output::mm_of(t)).collect();
    let preload = d.preload_range.map(|range| super::optimize::PreloadSettings {
        range,
        step: d.preload_step,
        tol: d.preload_tolerance,
    });
    let steps = super::optimize::design_steps(study, &fine, &thresholds, &d.orders, preload, true, dir, quiet)?;
    let json = serde_json::json!({
        "engine_version": env!("CARGO_PKG_VERSION"),
        "study": study.name,
        "tension": super::optimize::tension_section(study),
        "preload": steps.preload,
        "design_space": steps.space,
        "design": steps.design,
    });
    write_atomic(
        &dir.join("optimization.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )?;
    Ok(crate::report::criteria::design_section(&steps.preload, &steps.design))
}
