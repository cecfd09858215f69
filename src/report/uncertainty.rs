//! The files and the report text of the uncertainty bands:
//! `uncertainty_bands.csv`, `uncertainty_cases.csv`, `uncertainty_tornado.csv`,
//! `uncertainty.json` and the exceedance and tornado charts.

use crate::analysis::sweep::PhaseSwing;
use crate::chart;
use crate::error::Result;
use crate::output::{Csv, num, unit_suffix, write_atomic};
use crate::study::Study;
use crate::study::uncertainty::Distribution;
use crate::sweep::uncertainty::{Bands, CaseResult, TornadoBar};
use std::fmt::Write;
use std::path::Path;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_default()
}

/// The first reason a case has no result at some load ("ok" if none).
fn status(c: &CaseResult) -> String {
    c.status
        .iter()
        .find(|s| *s != "ok")
        .map_or("ok".into(), |s| s.replace(['\n', ','], " "))
}

/// Write the files (and, with `charts`, the charts) of the bands; `phases`
/// is the load sweep's swing of the wobble phases (a bar of the tornado).
pub fn write(dir: &Path, study: &Study, b: &Bands, charts: bool, phases: Option<&PhaseSwing>) -> Result<()> {
    let mut bands = Csv::new(&[
        "load_kg",
        "nominal_mm",
        "p5_mm",
        "p50_mm",
        "p95_mm",
        "exceedance_probability",
        "samples",
        "failed_samples",
    ]);
    for (i, x) in b.bands.iter().enumerate() {
        let s = x.spread.as_ref();
        bands.row(&[
            num(x.load_kg),
            opt(b.nominal.worst_mm[i], 6),
            opt(s.map(|s| s.p5_mm), 6),
            opt(s.map(|s| s.p50_mm), 6),
            opt(s.map(|s| s.p95_mm), 6),
            opt(s.map(|s| s.exceedance), 6),
            s.map_or(0, |s| s.count).to_string(),
            x.failed.to_string(),
        ]);
    }
    bands.write(&dir.join("uncertainty_bands.csv"))?;
    let mut columns = vec!["case"];
    columns.extend(b.spec.parameters.iter().map(|u| u.parameter.key()));
    columns.extend(["peak_mm", "peak_load_kg"]);
    // With the cells of docs/model.md eq. (54d), the peak's rope factor.
    let all = || std::iter::once(&b.nominal).chain(&b.bounds).chain(&b.samples);
    let cells = all().any(|c| c.peak_tension_factor.is_some());
    if cells {
        columns.push("peak_tension_factor");
    }
    columns.extend(["grid_peak_mm", "status"]);
    let mut cases = Csv::new(&columns);
    for c in all() {
        let mut row = vec![c.label.clone()];
        row.extend(c.values.iter().map(|&v| format!("{v:e}")));
        row.extend([opt(c.peak_mm, 6), c.peak_load_kg.map(num).unwrap_or_default()]);
        if cells {
            row.push(opt(Some(c.peak_tension_factor.unwrap_or(1.0)), 6));
        }
        row.extend([opt(c.grid_peak_mm, 6), status(c)]);
        cases.row(&row);
    }
    cases.write(&dir.join("uncertainty_cases.csv"))?;
    let mut tornado = Csv::new(&[
        "parameter",
        "nominal_value",
        "min_value",
        "max_value",
        "peak_at_min_mm",
        "peak_at_max_mm",
        "nominal_peak_mm",
        "swing_mm",
        "study_value_outside",
    ]);
    for t in &b.tornado {
        tornado.row(&[
            t.parameter.key().into(),
            format!("{:e}", t.study_value),
            format!("{:e}", t.min_value),
            format!("{:e}", t.max_value),
            opt(t.min_peak_mm, 6),
            opt(t.max_peak_mm, 6),
            opt(b.nominal.peak_mm, 6),
            opt(t.swing_mm, 6),
            t.study_value_outside.to_string(),
        ]);
    }
    tornado.write(&dir.join("uncertainty_tornado.csv"))?;
    write_atomic(
        &dir.join("uncertainty.json"),
        serde_json::to_string(b).expect("bands serialise").as_bytes(),
    )?;
    if charts {
        chart::write(&chart::uncertainty::exceedance(study, b), dir, "uncertainty_exceedance")?;
        chart::write(
            &chart::uncertainty::tornado(study, b, phases),
            dir,
            "uncertainty_tornado",
        )?;
    }
    Ok(())
}

/// The summary table's row of the bands: the probability that the design
/// exceeds the threshold anywhere in the operating range (a spread of the
/// answer, not a verdict), beside the largest probability at one load.
pub fn summary_row(b: &Bands) -> String {
    let Some(p) = &b.peak else {
        return String::new();
    };
    let at_one = b
        .bands
        .iter()
        .filter_map(|x| x.spread.map(|s| s.exceedance))
        .fold(0.0, f64::max);
    format!(
        "| uncertainty: probability of exceeding {} mm anywhere in the operating range | – | {:.0} % ({} of {} samples of {}{}; at most {:.0} % at any one band load); a spread of the answer, not a verdict (details under *Uncertainty bands*) |\n",
        num(b.threshold_mm),
        100.0 * p.exceedance,
        p.exceeding(),
        p.count,
        chart::uncertainty::parameters(b),
        if b.failed_samples > 0 {
            format!("; {} more failed and are left out", b.failed_samples)
        } else {
            String::new()
        },
        100.0 * at_one
    )
}

/// `summary.json`'s "uncertainty": the probability of exceeding the
/// threshold anywhere in the operating range and at the worst band load.
pub fn summary_json(b: &Bands) -> serde_json::Value {
    let at_one = b
        .bands
        .iter()
        .filter_map(|x| x.spread.map(|s| (x.load_kg, s.exceedance)))
        .max_by(|a, c| a.1.total_cmp(&c.1));
    serde_json::json!({
        "threshold_mm": b.threshold_mm,
        "samples": b.spec.samples,
        "failed_samples": b.failed_samples,
        "exceedance_anywhere_probability": b.peak.map(|p| p.exceedance),
        "samples_exceeding_anywhere": b.peak.as_ref().map(|p| p.exceeding()),
        "largest_exceedance_at_one_load": at_one.map(|a| serde_json::json!({"load_kg": a.0, "probability": a.1})),
    })
}

/// A distribution in words.
fn describe(d: Distribution, unit: &str) -> String {
    let u = unit_suffix(unit);
    match d {
        Distribution::Uniform { min, max } => format!("uniform {} – {}{u}", num(min), num(max)),
        Distribution::LogUniform { min, max } => format!("log-uniform {} – {}{u}", num(min), num(max)),
        Distribution::Normal {
            mean,
            std_dev,
            min,
            max,
        } => format!(
            "normal, mean {}, σ {}, truncated at {} – {}{u}",
            num(mean),
            num(std_dev),
            num(min),
            num(max)
        ),
    }
}

/// The *Uncertainty bands* part of the Robustness section; `phase_swing_mm`
/// and `rope_swing_mm` are what the phases and the rope deviation move at
/// the governing load (for the comparison of the unknowns), `phases` the
/// phases' swing of the peak over the operating range (the tornado's bar).
pub fn markdown(
    study: &Study,
    b: &Bands,
    wall_s: f64,
    phase_swing_mm: Option<f64>,
    rope_swing_mm: Option<f64>,
    phases: Option<&PhaseSwing>,
) -> String {
    let mut o = String::new();
    parameters_table(&mut o, study, b, wall_s);
    outside_paragraph(&mut o, b);
    peak_paragraph(&mut o, b);
    tornado_table(&mut o, study, b, phases);
    unknowns_paragraph(&mut o, study, b, phase_swing_mm, rope_swing_mm, phases);
    let _ = writeln!(
        o,
        "\nFiles: `uncertainty_bands.csv` (per load), `uncertainty_cases.csv` (per case), `uncertainty_tornado.csv`, `uncertainty.json`. The bands describe the spread of the answer; the PASS/FAIL verdicts above are for the study's values."
    );
    o
}

/// The heading, how the bands were sampled and integrated (in `wall_s`
/// [s]), and the table of the uncertain parameters with their study values
/// and distributions.
fn parameters_table(o: &mut String, study: &Study, b: &Bands, wall_s: f64) {
    let spec = &b.spec;
    let _ = writeln!(
        o,
        "\n### Uncertainty bands\n\n{} Latin-hypercube samples (seed {}, docs/model.md eqs. (55)–(57)) of the uncertain parameters below, each sample a load sweep of the criterion (each order alone and all together, {}{}) at A = {} mm per order on {} loads every {} kg over the operating range; plus each parameter alone at its bounds ({} cases, {:.1} s). Integrated at rtol {:e} (`uncertainty.rtol`; the verdicts at {:e}){}{}. A resonance peak narrower than {} kg can fall between the band's loads.\n\n| parameter | study value | distribution |\n|---|---:|---|",
        spec.samples,
        spec.seed,
        crate::analysis::labels::phases_text(study),
        crate::analysis::labels::rope_text(study, true),
        num(spec.amplitude * 1e3),
        spec.loads.len(),
        num(spec.load_step),
        1 + 2 * spec.parameters.len() + spec.samples,
        wall_s,
        spec.rtol,
        study.solver.rtol,
        if spec.rtol <= crate::study::uncertainty::BAND_RTOL {
            ": on the bundled studies 1e-6 moved band values by under 10⁻⁵ of themselves against 1e-8 (docs/validation.md §9), far below the bands' sampling error"
        } else {
            ""
        },
        if spec.magnus_accelerating_stages {
            "; the accelerating and decelerating stages are propagated interval by interval by the fourth-order Magnus exponential (docs/model.md eq. (33e), `uncertainty.accelerating_stages`), within 1.5·10⁻⁶ of tight time stepping on the bundled studies (docs/validation.md §5.8), all loads of a case sharing one series in time and payload (eq. (33f))"
        } else {
            ""
        },
        num(spec.load_step)
    );
    for u in &spec.parameters {
        let p = u.parameter;
        let _ = writeln!(
            o,
            "| {}{} | {} | {} |",
            p.label(),
            if p.acts_on_catenary() {
                ""
            } else {
                " (does not enter the friction-hoist catenary model)"
            },
            num(p.nominal(study)),
            describe(u.distribution, p.unit())
        );
    }
}

/// Each parameter whose study value lies outside its sampled range: every
/// sample moves it the same way, so the bands are shifted from the
/// study's values rather than spread around them.
fn outside_paragraph(o: &mut String, b: &Bands) {
    for t in b.tornado.iter().filter(|t| t.study_value_outside) {
        let side = if t.study_value < t.min_value { "below" } else { "above" };
        let _ = writeln!(
            o,
            "\n**The study's {} ({}) lies {side} its sampled range ({} – {}{}).** Every sample moves it the same way, so the bands are shifted from the study's values by this parameter, not spread around them, and its tornado bar is one-sided from the study's value. The verdicts keep the study's value.",
            t.parameter.label(),
            num(t.study_value),
            num(t.min_value),
            num(t.max_value),
            unit_suffix(t.parameter.unit())
        );
    }
}

/// The peak over the operating range at the study's values and over the
/// samples, how many samples exceed the threshold, and the load where
/// exceeding it is most likely.
fn peak_paragraph(o: &mut String, b: &Bands) {
    let thr = b.threshold_mm;
    if let (Some(n), Some(s)) = (b.nominal.peak_mm, &b.peak) {
        let above = s.exceeding();
        let _ = writeln!(
            o,
            "\nPeak over the operating range (each case's largest band value, refined by golden-section search on the load within one step of it): {n:.2} mm at the study's values; over the samples 5 % {:.2}, median {:.2}, 95 % {:.2} mm. **{above} of {} samples ({:.0} %) exceed {} mm somewhere in the operating range.**{}",
            s.p5_mm,
            s.p50_mm,
            s.p95_mm,
            s.count,
            100.0 * s.exceedance,
            num(thr),
            if b.failed_samples > 0 {
                format!(
                    " {} samples failed at some load and are left out (`uncertainty_cases.csv` says why).",
                    b.failed_samples
                )
            } else {
                String::new()
            }
        );
    }
    let worst_load = b
        .bands
        .iter()
        .filter_map(|x| x.spread.map(|s| (x.load_kg, s.exceedance)))
        .max_by(|a, c| a.1.total_cmp(&c.1));
    if let Some((l, p)) = worst_load.filter(|w| w.1 > 0.0) {
        let _ = writeln!(
            o,
            "The probability of exceeding {} mm is highest at {} kg: {:.0} %.",
            num(thr),
            num(l),
            100.0 * p
        );
    }
}

/// The exceedance and tornado charts with their captions, and the table of
/// each parameter alone at its bounds and of the wobble phases (`phases`).
fn tornado_table(o: &mut String, study: &Study, b: &Bands, phases: Option<&PhaseSwing>) {
    let _ = writeln!(
        o,
        "\n![probability of exceeding the threshold](uncertainty_exceedance.svg)\n\n*The share of the samples whose worst-case amplitude exceeds the threshold at each load of the band, and (the dashed line) the share that exceeds it anywhere in the operating range: the probability that the design exceeds the threshold. The shaded band on the load-sweep chart `load_sweep_order{}` is the 5–95 % range of the samples, the dashed line their median.*\n\n![tornado](uncertainty_tornado.svg)\n\n*The peak worst-case amplitude over the operating range with one unknown at a time: each uncertain parameter alone at its lower bound (blue) and its upper bound (red), drawn from the study's values; a parameter whose study value lies outside its sampled range as one bar to the farther bound (green); the wobble phases as the swing between the study's phases and the worst (from the load sweep). The threshold and the study's value are the dashed lines; the two-sided bars and the phases are ranked by length, longest on top, and the one-sided bars follow them: the longest ranked bar is the unknown that matters most.*\n\n| unknown | at min [mm] | at max [mm] | largest change [mm] |\n|---|---:|---:|---:|",
        chart::uncertainty::band_chart(study)
    );
    for t in &b.tornado {
        let _ = writeln!(
            o,
            "| {} {} – {}{}{} | {} | {} | {} |",
            t.parameter.label(),
            num(t.min_value),
            num(t.max_value),
            unit_suffix(t.parameter.unit()),
            if t.study_value_outside {
                format!(" (one-sided: the study's {} lies outside)", num(t.study_value))
            } else {
                String::new()
            },
            opt(t.min_peak_mm, 2),
            opt(t.max_peak_mm, 2),
            opt(t.swing_mm, 2)
        );
    }
    if let Some(p) = phases {
        let _ = writeln!(
            o,
            "| wobble phases (the load sweep's peaks on its own load grid, mean rope) | study's phases: {:.2} at {} kg | worst phases: {:.2} at {} kg | {:.2} |",
            p.study_phases_mm,
            num(p.study_phases_load_kg),
            p.worst_phases_mm,
            num(p.worst_phases_load_kg),
            (p.worst_phases_mm - p.study_phases_mm).abs()
        );
    }
}

/// Which unknown moves the answer most: the wobble phases and the rope
/// deviation (their swings at the governing load), the parameter with the
/// longest tornado bar and the parameters together, largest first.
fn unknowns_paragraph(
    o: &mut String,
    study: &Study,
    b: &Bands,
    phase_swing_mm: Option<f64>,
    rope_swing_mm: Option<f64>,
    phases: Option<&PhaseSwing>,
) {
    let mut unknowns: Vec<(String, f64)> = Vec::new();
    // The phases as the tornado draws them (peak over the range), else at
    // the governing load.
    match (phases, phase_swing_mm) {
        (Some(p), _) => unknowns.push((
            "the wobble phases (study's → worst, peak over the range)".into(),
            (p.worst_phases_mm - p.study_phases_mm).abs(),
        )),
        (None, Some(v)) => unknowns.push((
            "the wobble phases (study's → worst, at the governing load)".into(),
            v.abs(),
        )),
        (None, None) => {}
    }
    if let Some(v) = rope_swing_mm {
        // Measured rope tensions are known, not an unknown.
        if study.rope_tension_factors.is_empty() {
            unknowns.push(("the rope tension deviation (at the governing load)".into(), v.abs()));
        }
    }
    // A parameter whose study value lies outside its sampled range is a
    // shift, not an unknown around the study's value: said apart.
    if let Some(t) = b.tornado.iter().find(|t| !t.study_value_outside)
        && let Some(v) = t.swing_mm
    {
        unknowns.push((
            format!("{} alone at its bounds (peak over the range)", t.parameter.label()),
            v,
        ));
    }
    // With such a parameter the samples do not straddle the study's values
    // either: their spread is said apart too.
    let shifted: Vec<&TornadoBar> = b.tornado.iter().filter(|t| t.study_value_outside).collect();
    let together = match (b.nominal.peak_mm, &b.peak) {
        (Some(n), Some(s)) => Some(s.p95_mm - n),
        _ => None,
    };
    if let Some(v) = together.filter(|_| shifted.is_empty()) {
        unknowns.push((
            "the parameters together (95 % of the samples' peaks − the study's peak)".into(),
            v.abs(),
        ));
    }
    unknowns.sort_by(|a, c| c.1.total_cmp(&a.1));
    if let Some((what, v)) = unknowns.first() {
        let rest: Vec<String> = unknowns[1..].iter().map(|(w, v)| format!("{w} {v:.2} mm")).collect();
        let _ = writeln!(
            o,
            "\n**The unknown that moves the amplitude most is {what}: {v:.2} mm**{}.",
            if rest.is_empty() {
                String::new()
            } else {
                format!(" (then {})", rest.join("; "))
            }
        );
    }
    let Some(n) = b.nominal.peak_mm else {
        return;
    };
    for (k, t) in shifted.iter().enumerate() {
        if let Some(v) = t.swing_mm {
            let far = [t.min_peak_mm, t.max_peak_mm]
                .into_iter()
                .flatten()
                .max_by(|a, c| (a - n).abs().total_cmp(&(c - n).abs()))
                .unwrap_or(n);
            let _ = writeln!(
                o,
                "\n{} is not ranked among the unknowns: its sampled range lies on one side of the study's value, so it {} the peak (by up to {v:.2} mm).{}",
                capitalised(t.parameter.label()),
                match t.same_side(n) {
                    Some(true) if far < n => "can only lower",
                    Some(true) => "can only raise",
                    _ => "shifts rather than spreads",
                },
                together.filter(|_| k == 0).map_or(String::new(), |d| format!(
                    " Nor are the parameters together: every sample carries it, and 95 % of the samples' peaks lie {} {:.2} mm {} the study's peak.",
                    if d <= 0.0 { "at least" } else { "at most" },
                    d.abs(),
                    if d <= 0.0 { "below" } else { "above" }
                ))
            );
        }
    }
}

/// `text` with its first letter upper-case.
fn capitalised(text: &str) -> String {
    let mut c = text.chars();
    c.next().map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}
