//! The report of a friction-hoist run: `report.md` and `report.html`,
//! `cases.csv`, `summary.json`, the governing history, and the files of
//! the sweep and the design searches.

use crate::analysis::friction::FrictionRun;
use crate::error::Result;
use crate::output::{Csv, num};
use crate::study::Study;
use std::fmt::Write;
use std::path::Path;

/// Phases [deg] for a table cell: "0;90;180".
fn degrees(p: &[f64]) -> String {
    p.iter().map(|d| format!("{d:.1}")).collect::<Vec<_>>().join(";")
}

/// `cases.csv`: one row per analysis case, each order's amplitude in its
/// own column.
pub fn cases_csv(study: &Study, run: &FrictionRun) -> Csv {
    let orders: Vec<u32> = study.active_orders().iter().map(|o| o.m).collect();
    let mut cols = vec!["load_kg".to_string(), "order".to_string()];
    cols.extend(orders.iter().map(|m| format!("amplitude_order{m}_mm")));
    for c in [
        "max_abs_midspan_mm",
        "time_of_max_s",
        "f1_min_hz",
        "f1_max_hz",
        "max_tension_kn",
        "status",
        "phases",
        "phases_deg",
    ] {
        cols.push(c.into());
    }
    let refs: Vec<&str> = cols.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&refs);
    for r in &run.cases {
        let mut row = vec![num(r.load_kg), r.order.clone()];
        for m in &orders {
            let a = r.amplitudes_mm.iter().find(|(k, _)| k == m).map_or(0.0, |x| x.1);
            row.push(num(a));
        }
        match (&r.summary, &r.error) {
            (Some(s), _) => row.extend([
                format!("{:.4}", s.max_abs_midspan_mm),
                format!("{:.3}", s.time_of_max_s),
                format!("{:.5}", s.catenary_f1_hz_min),
                format!("{:.5}", s.catenary_f1_hz_max),
                format!("{:.3}", s.max_tension_kn),
                "ok".into(),
                s.phases.into(),
                degrees(&s.phases_deg),
            ]),
            (None, e) => {
                row.extend(std::iter::repeat_n(String::new(), 5));
                row.push(format!("failed: {}", e.as_deref().unwrap_or("").replace(',', ";")));
                row.extend([String::new(), String::new()]);
            }
        }
        csv.row(&row);
    }
    csv
}

/// The engine value of a published quantity of a friction hoist.
fn engine_value(run: &FrictionRun, quantity: &str) -> Option<f64> {
    let t = &run.tension.baseline;
    match quantity {
        // Published tensions are of the mean rope.
        "max_rope_tension_kn" => Some(t.max_rope_tension_n / t.heaviest_rope_factor / 1e3),
        "max_static_rope_tension_kn" => Some(t.max_static_rope_tension_n / t.heaviest_rope_factor / 1e3),
        _ => None,
    }
}

/// `summary.json`.
pub fn summary_json(study: &Study, run: &FrictionRun) -> serde_json::Value {
    let cases: Vec<serde_json::Value> = run
        .cases
        .iter()
        .map(|r| match &r.summary {
            Some(s) => serde_json::to_value(s).expect("summary serialises"),
            None => serde_json::json!({
                "load_kg": r.load_kg, "order": r.order,
                "status": format!("failed: {}", r.error.as_deref().unwrap_or(""))
            }),
        })
        .collect();
    serde_json::json!({
        "engine_version": run.study.engine_version,
        "study": run.study.name,
        "study_file": run.study.file,
        "study_sha256": run.study.sha256,
        "amplitude_threshold_mm": study.amplitude_threshold * 1e3,
        "cases": cases,
        "failed_cases": run.cases.iter().filter(|r| r.summary.is_none()).count(),
        "cases_above_threshold": run.cases.iter().filter(|r| r.summary.as_ref().is_some_and(|s| s.exceeds_threshold)).count(),
        "convergence": run.convergence,
        "convergence_case": run.convergence_case,
        "vertical_rope": run.vertical,
        "criterion": run.criterion,
        "remedies": run.remedies,
        "tolerance_specification": run.specification,
        "tolerance_specification_error": run.specification_error,
        "recommendation": crate::analysis::recommend::governing(&run.recommendations),
        "uncertainty": run.sweep.as_ref().and_then(|s| s.uncertainty.as_ref()).map(super::uncertainty::summary_json),
        "published": super::published_json(study, |q| engine_value(run, q)),
        "verdicts": run.verdicts,
        "outcome": crate::analysis::Outcome::of(&run.verdicts),
    })
}

/// The *Sources' remedies* section: each `[[reference.remedy]]` on the
/// source's criterion and on the governing one (a reproduction, not the
/// recommendation).
fn remedies_md(rs: &[crate::analysis::remedy::RemedyResult]) -> String {
    let mut o = String::new();
    if rs.is_empty() {
        return o;
    }
    let mm = |v: Option<f64>| v.map_or("–".into(), |v| format!("{v:.2}"));
    let _ = writeln!(
        o,
        "\n## Reproduction of the sources' remedies\n\nA source's own design change, judged on the source's criterion and on this study's governing criterion, each the worst case over the operating range. A reproduction, not the recommendation: the recommended change is the one the searches find on the governing criterion (*Design optimisation*).\n\n| source | remedy | source's criterion | before → after [mm] | governing criterion before → after [mm] | governing verdict |\n|---|---|---|---:|---:|---|"
    );
    for r in rs {
        let trend = match r.governing_mm {
            [Some(a), Some(b)] if b > a => format!(" (worse by {:.2} mm)", b - a),
            [Some(a), Some(b)] if b < a => format!(" (better by {:.2} mm)", a - b),
            _ => String::new(),
        };
        let verdict = match (&r.error, r.passes_governing()) {
            (Some(e), _) => format!("could not run: {e}"),
            (None, true) => format!("✔ within {} mm{trend}", num(r.threshold_mm)),
            (None, false) => format!("✘ above {} mm{trend}", num(r.threshold_mm)),
        };
        let _ = writeln!(
            o,
            "| {} | +{} kg preload on both conveyances: {} | {} | {} → {} | {} → {} | {verdict} |",
            super::text(&r.remedy.source),
            num(r.remedy.added_preload_kg),
            super::text(&r.remedy.description),
            r.source_criterion,
            mm(r.source_mm[0]),
            mm(r.source_mm[1]),
            mm(r.governing_mm[0]),
            mm(r.governing_mm[1]),
        );
    }
    o
}

/// The Markdown report.
pub fn markdown(study: &Study, run: &FrictionRun) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "# Catenary vibration report: {}\n", study.name);
    o.push_str(&super::provenance(&run.study));
    if !study.description.is_empty() {
        let _ = writeln!(o, "{}\n", super::text(&study.description));
    }
    let (design_row, design_md) = run
        .design
        .as_ref()
        .map(|d| super::criteria::design_section(d, &run.recommendations))
        .unwrap_or_default();
    let tolerance_row =
        super::specification::summary_row(run.specification.as_ref(), run.specification_error.as_deref());
    let uncertainty_row = run
        .sweep
        .as_ref()
        .and_then(|s| s.uncertainty.as_ref())
        .map(super::uncertainty::summary_row)
        .unwrap_or_default();
    // The searches and the specification judge the catenary: a failing
    // vertical rope is not addressed by their answers.
    let vertical_row = if run
        .verdicts
        .iter()
        .any(|v| v.criterion == "vertical_amplitude" && v.status == crate::analysis::verdict::Status::Fail)
        && (run.design.is_some() || run.specification.is_some())
    {
        "| vertical rope | – | **the recommended change and the tolerance specification do not address the vertical rope's FAIL**: they judge the catenary (the governing criterion); check the vertical rope of a changed design with `hoist run` on it (*Vertical rope*) |\n".to_string()
    } else {
        String::new()
    };
    o.push_str(&super::criteria::summary(
        &run.verdicts,
        &format!("{tolerance_row}{uncertainty_row}{design_row}{vertical_row}"),
    ));
    o.push_str(&super::inputs_section(study));
    o.push_str(&super::criteria::tension_section(study, &run.tension));
    o.push_str(&super::published_section(study, "", |q| engine_value(run, q)));
    let d = &run.derived;
    let _ = writeln!(
        o,
        "\n## Catenary natural frequency by stage\n\n{}, at the start and end of each stage.\n\n| load [kg] | stage | T_c [kN] | f₁ [Hz] | rope tension [kN] |\n|---|---|---|---|---|",
        if study.high_orders.bending_stiffness > 0.0 {
            "f₁ of the moving rope with its bending stiffness (docs/model.md eq. (66))"
        } else {
            "Moving-string f₁ = (c² − V²)/(2cL_c), c = √(T_c/ρ) (docs/model.md eq. (21))"
        }
    );
    for r in &d.stages {
        let _ = writeln!(
            o,
            "| {} | {} | {:.2} → {:.2} | {:.4} → {:.4} | {:.2} → {:.2} |",
            num(r.payload_kg),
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
        "\nExcitation at maximum speed (docs/model.md eq. (12)):\n\n| order | amplitude [mm] | ω [rad/s] | f [Hz] |\n|---|---|---|---|"
    );
    for r in &d.orders {
        let _ = writeln!(
            o,
            "| {} | {} | {:.4} | {:.4} |",
            r.order,
            num(r.amplitude_mm),
            r.frequency_rad_per_s,
            r.frequency_hz
        );
    }
    let _ = writeln!(
        o,
        "\n## Results\n\nMaximum |y(L_c/2, t)| over the whole hoisting cycle, from rest. {}\n\n| load [kg] | order | max midspan [mm] | t of max [s] | phases [°] | f₁ range [Hz] | max rope tension [kN] | status |\n|---|---|---:|---:|---|---|---:|---|",
        match study.phase_criterion {
            crate::study::PhaseCriterion::Worst =>
                "Each order alone and `worst` are at the phases that maximise them (docs/model.md eq. (51)): bounds for any phases; `all` is at the study's phases.",
            crate::study::PhaseCriterion::Study =>
                "Every case is at the study's phases (`criteria.phases = \"study\"`): the values are not bounds for other phases.",
        }
    );
    for r in &run.cases {
        match &r.summary {
            Some(x) => {
                let _ = writeln!(
                    o,
                    "| {} | {} | {:.2} | {:.2} | {} | {:.4} – {:.4} | {:.2} | {} |",
                    num(r.load_kg),
                    r.order,
                    x.max_abs_midspan_mm,
                    x.time_of_max_s,
                    degrees(&x.phases_deg).replace(';', " / "),
                    x.catenary_f1_hz_min,
                    x.catenary_f1_hz_max,
                    x.max_tension_kn,
                    if x.exceeds_threshold { "above threshold" } else { "ok" }
                );
            }
            None => {
                let _ = writeln!(
                    o,
                    "| {} | {} | – | – | – | – | – | failed: {} |",
                    num(r.load_kg),
                    r.order,
                    r.error.as_deref().unwrap_or("")
                );
            }
        }
    }
    if let Some(g) = &run.governing {
        let r = &run.cases[g.index];
        let _ = writeln!(
            o,
            "\nThe time history of the largest analysis case is in `{}`; all cases are in `cases.csv` and `summary.json`.",
            governing_name(r)
        );
    }
    if let (Some(c), Some(g)) = (&run.convergence, &run.convergence_case) {
        let _ = writeln!(
            o,
            "\n## Convergence\n\nThe case with the smallest margin on the governing criterion ({}; {:.2} mm there{}) run again with twice the modes and a tenth of the tolerance (docs/model.md eq. (47), limit {} %):\n\n| setting | max midspan [mm] | change |\n|---|---|---|\n| N = {}, rtol = {:e} | {:.4} | – |\n| N = {} | {:.4} | {:.3} % |\n| rtol = {:e} | {:.4} | {:.3} % |",
            g.case,
            g.max_mm,
            g.note.as_ref().map_or(String::new(), |n| format!("; {n}")),
            num(c.limit * 100.0),
            c.base.modes,
            c.base.rtol,
            c.base.max_mm,
            c.double_modes.modes,
            c.double_modes.max_mm,
            100.0 * c.modes_change,
            c.tight_rtol.rtol,
            c.tight_rtol.max_mm,
            100.0 * c.rtol_change
        );
    }
    o.push_str(&super::orders::section(study, run.order_sensitivity.as_ref()));
    if let Some(s) = &run.stops {
        o.push_str(&super::stops::section(study, s, &run.stops_by_load));
    }
    if let Some(s) = &run.start_angle {
        o.push_str(&super::runout::start_angle_section(study, s));
    }
    o.push_str(&vertical_md(study, &run.vertical));
    let _ = writeln!(
        o,
        "\n## Model and limitations\n\n- Catenary: axially moving {}, Galerkin with {} sine modes (docs/model.md §6, eqs. (13)–(19)), fixed at the friction pulley and driven by the head-sheave wobble at the sheave end.\n- Catenary tension: {} (eq. ({})); phase law {} (eq. ({})); modal damping ζ = {}.\n- {}\n- Integrator: DOP853 with rtol = {:e}; the maximum is taken over the quintic Hermite interpolant of every step (§9, eq. (33b)).\n- Rope tensions are quasistatic (eq. (6)); the vibratory rope force is not added to them.",
        match study.high_orders.bending_stiffness {
            0.0 => "string of constant length".to_string(),
            ei => format!(
                "rope of constant length with the bending stiffness EI = {} N·m² (eq. (64), pinned ends)",
                num(ei)
            ),
        },
        study.modes,
        study.tension_law.label(),
        super::tension_law_equation(study.tension_law),
        study.phase_law.label(),
        super::phase_law_equation(study.phase_law),
        study.damping_ratio,
        match (study.damping_ratio, study.high_orders.stiffness_damping) {
            (0.0, 0.0) => "The model is undamped: at resonance the peak grows with the dwell time (≈ 2·A·f₁·t, eq. (37)), so peak values depend on the stage durations.".to_string(),
            (_, 0.0) => "Modal damping is applied at the moving-string frequency of each mode (eq. (20)).".to_string(),
            (zeta, beta) => format!(
                "{}Stiffness-proportional damping β = {:e} s (eq. (65)): the damping ratio of mode n rises as β·ω_n/2.",
                if zeta > 0.0 { "Modal damping is applied at the moving-string frequency of each mode (eq. (20)). " } else { "" },
                beta
            ),
        },
        study.solver.rtol
    );
    o.push_str(&super::standing_line(study));
    if let Some(s) = &run.sweep {
        o.push_str(&super::sweep::robustness(study, s));
        o.push_str(&super::sweep::markdown(study, s));
    }
    o.push_str(&super::specification::section(
        &study.name,
        run.specification.as_ref(),
        run.specification_error.as_deref(),
    ));
    o.push_str(&remedies_md(&run.remedies));
    o.push_str(&design_md);
    o.push_str(&super::sources(study));
    o
}

/// The *Vertical rope* section: every analysis load on the span model, the
/// coupling note, and the convergence ladder at its governing load.
fn vertical_md(study: &Study, v: &crate::analysis::vertical::VerticalRope) -> String {
    let mut o = String::new();
    let worst = v.phases == crate::study::PhaseCriterion::Worst;
    let _ = writeln!(
        o,
        "\n## Vertical rope\n\nThe rope between the head sheave and the conveyance is a span of time-varying length l_v(t), {} → {} m over the cycle, driven by the same wobble at the sheave end (docs/model.md §6, the model `hoist simulate --span vertical` runs, {} sine modes). It is judged on its own against {} at every analysis load, {}, all orders together at {}; the load sweep and the design searches judge the catenary only.\n\n| load [kg] | span | direction | max [mm] | at t [s] | admissible equal B [mm] |\n|---:|---|---|---:|---:|---:|",
        num(study.ropes.vertical_length(0.0)),
        num(study.ropes.vertical_length(study.profile.travel())),
        study.vertical.modes,
        study.threshold_text(),
        study.ropes.direction.name(),
        if worst {
            "their worst phases (the span envelope, eqs. (51)–(52))"
        } else {
            "the study's phases"
        }
    );
    o.push_str(&super::span_tables::load_rows(&v.loads));
    for f in &v.failed {
        let _ = writeln!(
            o,
            "\nLoad {} kg could not be simulated: {}",
            num(f.load_kg),
            super::cell(&f.reason)
        );
    }
    if let (Some(Ok(c)), Some(load)) = (&v.coupling, v.governing_load_kg) {
        let _ = writeln!(
            o,
            "\nThe bound for any phases is taken on the transverse model: `vertical.longitudinal_modes` = {} couples a longitudinal field that is not linear in the wobble. At the study's phases at {} kg the coupled model gives {:.2} mm against {:.2} mm without it ({:+.2} %).",
            c.longitudinal_modes,
            num(load),
            c.coupled_mm,
            c.transverse_mm,
            100.0 * (c.coupled_mm - c.transverse_mm) / c.transverse_mm.abs().max(1e-300)
        );
    }
    match (&v.convergence, v.governing_load_kg) {
        (Ok(c), Some(load)) => {
            let _ = writeln!(
                o,
                "\nConvergence at {} kg, the vertical rope's governing load (docs/model.md eq. (47), limit {} %; the ladder ⌈N/8⌉, ⌈N/4⌉, ⌊N/2⌋, N, 2N):\n\n| span | direction | N | rtol | max [mm] | change from the previous rung |\n|---|---|---:|---|---:|---:|",
                num(load),
                num(study.convergence_limit * 100.0)
            );
            o.push_str(&super::span_tables::ladder_rows(std::slice::from_ref(c)));
        }
        (Err(why), _) => {
            let _ = writeln!(
                o,
                "\nThe vertical rope's convergence check could not be made: {}",
                super::cell(why)
            );
        }
        (Ok(_), None) => {}
    }
    o
}

/// File name of the governing history.
fn governing_name(r: &crate::analysis::friction::CaseRow) -> String {
    super::history::history_name(r.load_kg, &r.order)
}

/// Write every file of a friction-hoist run into `dir`; the sweep rows
/// first (the caller may then drop the sweep's journal).
pub fn write(dir: &Path, study: &Study, run: &FrictionRun, started_unix_s: f64) -> Result<()> {
    if let Some(s) = &run.sweep {
        super::sweep::write_rows(dir, s)?;
    }
    if let Some(g) = &run.governing {
        super::history::history_csv(&g.history).write(&dir.join(governing_name(&run.cases[g.index])))?;
    }
    cases_csv(study, run).write(&dir.join("cases.csv"))?;
    if let Some(s) = &run.sweep {
        super::sweep::write_rest(dir, study, s, true)?;
    }
    if let Some(t) = &run.specification {
        crate::chart::write(
            &crate::chart::tolerance::equal_tolerance(&study.name, t),
            dir,
            super::specification::CHART,
        )?;
    }
    if let Some(Ok(t)) = &run.order_sensitivity {
        super::orders::write(dir, &study.name, t, study.amplitude_threshold * 1e3)?;
    }
    if let Some(s) = &run.stops {
        super::stops::write(dir, study, s, &run.stops_by_load)?;
    }
    if let Some(Ok(s)) = &run.start_angle {
        super::runout::write_start_angle(dir, study, s)?;
    }
    if let Some(d) = &run.design {
        super::design::write_searches(dir, study, d)?;
        super::design::write_recommended(dir, study, d, &run.recommendations)?;
        super::design::write_run_json(dir, &run.study, &run.tension, d, &run.recommendations)?;
    }
    let docs = super::Documents {
        summary: summary_json(study, run),
        markdown: markdown(study, run),
        title: format!("Catenary vibration report: {}", study.name),
        steps: &run.steps,
        extra: serde_json::json!({
            "constant_speed_stage": if study.solver.exact_constant_speed { "exact" } else { "time_stepping" },
            "accelerating_stages": if study.solver.magnus_accelerating_stages { "magnus" } else { "time_stepping" },
        }),
    };
    super::write_documents(dir, study, docs, started_unix_s)
}
