//! The files of the design searches and of `hoist optimize`:
//! `preload_curve_<T>mm.*`, `design_history_<T>mm.csv`,
//! `design_contour_<T>mm.*`, `tolerance_gains.csv` and `optimization.json`.

use crate::analysis::design::{DesignResult, DesignSearches, PreloadResult};
use crate::analysis::optimize::{OptimizeRun, WinderOptimizeRun};
use crate::analysis::winder_design::{WinderDesign, WinderSearch};
use crate::analysis::{StudyInfo, TensionSection};
use crate::chart::{self, RefLine};
use crate::error::Result;
use crate::limits::{SafetySource, StaticReading, TensionCheck};
use crate::optimize::design::Variable;
use crate::output::{Csv, num, write_atomic};
use crate::study::Study;
use std::path::Path;

/// Per-rope tension limits to draw on the preload chart [kN].
fn tension_lines(study: &Study, baseline: &TensionCheck) -> Vec<RefLine> {
    let l = &study.limits;
    let mut lines = Vec::new();
    if let (Some(fb), Some(src), Some(n)) = (l.minimum_breaking_force, &l.safety, baseline.required_safety_factor) {
        let name = match src {
            SafetySource::Rule(r) => format!("rule {}{}", r.id, if r.verified { "" } else { ", UNVERIFIED" }),
            SafetySource::Given { .. } => "study file".to_string(),
        };
        lines.push(RefLine {
            at: fb / n / 1e3,
            label: format!("F_b/n = {:.0} kN ({name})", fb / n / 1e3),
        });
    }
    if let Some((limit, reading)) = l.permitted_static_tension {
        if matches!(reading, StaticReading::PerRope | StaticReading::Both) {
            lines.push(RefLine {
                at: limit / 1e3,
                label: format!("permitted {:.0} kN (per-rope reading)", limit / 1e3),
            });
        }
        if matches!(reading, StaticReading::SideTotal | StaticReading::Both) {
            let n = f64::from(study.ropes.head_ropes);
            lines.push(RefLine {
                at: limit / n / 1e3,
                label: format!("permitted {:.0} kN side total ÷ {n} ropes (static)", limit / 1e3),
            });
        }
    }
    lines
}

/// The curve CSV and chart of one preload search.
fn write_preload(dir: &Path, study: &Study, p: &PreloadResult, criterion: &str) -> Result<()> {
    let mut csv = Csv::new(&[
        "added_preload_kg",
        "worst_case_mm",
        "max_rope_tension_kn",
        "max_static_rope_tension_kn",
        "side_static_total_kn",
        "tension_criteria_pass",
    ]);
    for (&(kg, w), c) in p.curve.iter().zip(&p.curve_tensions) {
        csv.row(&[
            format!("{kg}"),
            format!("{w:.4}"),
            format!("{:.3}", c.max_rope_tension_n / 1e3),
            format!("{:.3}", c.max_static_rope_tension_n / 1e3),
            format!("{:.3}", c.side_static_total_n / 1e3),
            c.passes().to_string(),
        ]);
    }
    let stem = format!("preload_curve_{}mm", num(p.threshold_mm));
    csv.write(&dir.join(format!("{stem}.csv")))?;
    let kn = |f: fn(&TensionCheck) -> f64| -> Vec<(f64, f64)> {
        p.curve
            .iter()
            .zip(&p.curve_tensions)
            .map(|(&(kg, _), c)| (kg, f(c) / 1e3))
            .collect()
    };
    chart::write(
        &chart::design::preload_curve(
            &p.curve,
            &kn(|c| c.max_rope_tension_n),
            &kn(|c| c.max_static_rope_tension_n),
            &tension_lines(study, &p.tension_before),
            p.threshold_mm,
            p.added_preload_kg,
            criterion,
        ),
        dir,
        &stem,
    )
}

/// The history CSV and the contour chart of one multi-variable design;
/// `criterion` names what its worst case judges, `study_threshold_mm` the
/// study's own threshold [mm].
fn write_design(
    dir: &Path,
    d: &DesignResult,
    criterion: &str,
    study_threshold_mm: f64,
    preload_solved: bool,
) -> Result<()> {
    let tag = num(d.threshold_mm);
    let mut csv = Csv::new(&[
        "evaluation",
        "added_preload_kg",
        "catenary_length_m",
        "max_speed_m_per_s",
        "worst_case_mm",
        "max_rope_tension_kn",
        "cost",
        "violation",
        "feasible",
        "binding",
    ]);
    for (k, e) in d.history.iter().enumerate() {
        csv.row(&[
            k.to_string(),
            format!("{}", e.design.added_preload_kg),
            format!("{}", e.design.catenary_length_m),
            format!("{}", e.design.max_speed_m_per_s),
            e.worst_mm.map_or("".into(), |w| format!("{w:.4}")),
            e.tension
                .as_ref()
                .map_or("".into(), |t| format!("{:.3}", t.max_rope_tension_n / 1e3)),
            format!("{:.6}", e.cost),
            format!("{:.6}", e.violation),
            e.feasible.to_string(),
            e.binding.clone().unwrap_or_default().replace(',', ";"),
        ]);
    }
    csv.write(&dir.join(format!("design_history_{tag}mm.csv")))?;
    let title = format!(
        "worst case over the operating range, {criterion}{}",
        if (d.threshold_mm - study_threshold_mm).abs() > 1e-9 {
            format!("; this search's threshold {tag} mm")
        } else {
            String::new()
        }
    );
    if let Some(fig) = contour_figure(title.clone(), d) {
        chart::write(&fig, dir, &format!("design_contour_{tag}mm"))?;
    }
    if let Some(fig) = profile_figure(&title, d, preload_solved) {
        chart::write(&fig, dir, &format!("design_search_{tag}mm"))?;
    }
    Ok(())
}

/// The chart of a one-variable search (None with another number of variables).
fn profile_figure(title: &str, d: &DesignResult, preload_solved: bool) -> Option<chart::Figure> {
    let [(v, _)] = d.resolution.as_slice() else {
        return None;
    };
    let points: Vec<chart::design::ProfilePoint> = d
        .history
        .iter()
        .map(|e| chart::design::ProfilePoint {
            x: v.get(&e.design),
            worst_mm: e.worst_mm.unwrap_or(f64::NAN),
            preload_kg: e.design.added_preload_kg,
            cost: e.cost,
            feasible: e.feasible,
        })
        .collect();
    let resolution = format!(
        "refined to {}",
        crate::analysis::design_search::resolution_text(&d.resolution)
    );
    Some(chart::design::design_profile(&chart::design::ProfileInput {
        title,
        x_label: v.label(),
        points: &points,
        threshold_mm: d.threshold_mm,
        baseline: d.history.first().map_or(f64::NAN, |e| v.get(&e.design)),
        chosen: d.best.as_ref().map(|b| (v.get(&b.design), b.cost)),
        preload_solved,
        resolution: &resolution,
    }))
}

/// A design variable's value in words, to 2 decimals: "head-sheave height
/// above the drum axis 56.57 m".
fn value_text(v: crate::optimize::design::Variable, x: f64) -> String {
    let label = v.label();
    match label.rsplit_once(" [") {
        Some((name, unit)) => format!("{name} {x:.2} {}", unit.trim_end_matches(']')),
        None => format!("{label} {x:.2}"),
    }
}

/// The contour chart of a multi-variable search (None with fewer than two
/// variables): `title` with the slice the grid is taken at, the study's and
/// the chosen design marked.
fn contour_figure(title: String, d: &DesignResult) -> Option<chart::Figure> {
    let [ax, ay] = d.contour_grid.axes?;
    let g = &d.contour_grid;
    let slice = if g.others_at.is_empty() {
        String::new()
    } else {
        format!(
            " (at the grid's {}, nearest the study's)",
            g.others_at
                .iter()
                .map(|(v, x)| value_text(*v, *x))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let chosen = d.best.as_ref().map(|e| {
        // The chosen design off the grid's slice: its other values named.
        let off: Vec<String> = g
            .others_at
            .iter()
            .filter(|(v, x)| (v.get(&e.design) - x).abs() > 1e-9 * x.abs().max(1.0))
            .map(|(v, _)| value_text(*v, v.get(&e.design)))
            .collect();
        (
            (ax.get(&e.design), ay.get(&e.design)),
            format!(
                "chosen design: worst {}{}",
                e.worst_mm.map_or("–".into(), |w| format!("{w:.2} mm")),
                if off.is_empty() {
                    String::new()
                } else {
                    format!(" (off this slice: {})", off.join(", "))
                }
            ),
        )
    });
    Some(chart::design::design_contour(&chart::design::ContourInput {
        title: &format!("{title}{slice}"),
        labels: (ax.label(), ay.label()),
        xs: &g.x,
        ys: &g.y,
        worst_mm: &g.worst_mm,
        threshold_mm: d.threshold_mm,
        path: &d.path,
        baseline: g.baseline.map(|[x, y]| (x, y)),
        chosen,
    }))
}

/// The curve, history and chart files of the design searches.
pub fn write_searches(dir: &Path, study: &Study, s: &DesignSearches) -> Result<()> {
    // What the curve's worst case judges: the governing criterion, or the
    // orders a `design.orders` narrowing leaves.
    let criterion = match &s.narrowed {
        None => s.criterion.short(),
        Some(n) => format!("{} (not the governing criterion)", n.text()),
    };
    for p in &s.preload {
        write_preload(dir, study, p, &criterion)?;
    }
    for d in &s.design {
        let solved = s.design_space.variables.iter().any(|v| v.0 == Variable::AddedPreload);
        write_design(
            dir,
            d,
            &criterion,
            crate::output::mm_of(study.amplitude_threshold),
            solved,
        )?;
    }
    Ok(())
}

/// `recommended.toml`: the study with the recommended change applied, when
/// the searches found one for the governing criterion (an older file is
/// removed otherwise, so a folder never shows another run's answer).
pub fn write_recommended(
    dir: &Path,
    study: &Study,
    s: &DesignSearches,
    recs: &[crate::analysis::recommend::Recommendation],
) -> Result<()> {
    let path = dir.join(RECOMMENDED);
    let rec = crate::analysis::recommend::governing(recs);
    let Some((r, d)) = rec.and_then(|r| r.design.as_ref().map(|d| (r, d))) else {
        if path.exists() {
            std::fs::remove_file(&path).map_err(|e| crate::Error::Io {
                path: path.clone(),
                source: e,
            })?;
        }
        return Ok(());
    };
    let text = std::fs::read_to_string(&study.source).map_err(|e| crate::Error::Io {
        path: study.source.clone(),
        source: e,
    })?;
    let header = vec![
        format!(
            "The recommended design of study {} ({}), written by hoist {} (`hoist run`).",
            study.name,
            study.source.display(),
            env!("CARGO_PKG_VERSION")
        ),
        format!("Change: {} ({}).", r.change, r.status),
        format!("It answers {}.", s.criterion.title()),
        match (r.worst_mm, r.margin_mm) {
            (Some(w), Some(m)) => format!(
                "Worst case of the searches at this design: {w:.2} mm, margin {m:+.2} mm to {} mm.",
                num(r.threshold_mm)
            ),
            _ => "The searches give no worst case at this design.".into(),
        },
        "Check it the way the report does: hoist run on this file judges the same criterion; changed lines say what they replace."
            .into(),
    ];
    let change = crate::study::edit::Change {
        added_preload_kg: d.added_preload_kg,
        catenary_length_m: d.catenary_length_m,
        max_speed_m_per_s: d.max_speed_m_per_s,
    };
    let out = crate::study::edit::with_design(&text, study, &change, &header)?;
    write_atomic(&path, out.as_bytes())
}

/// The file name of the recommended design's study file.
pub const RECOMMENDED: &str = "recommended.toml";

/// `optimization.json` of `hoist run`: the tensions and the searches.
pub fn write_run_json(
    dir: &Path,
    study: &StudyInfo,
    tension: &TensionSection,
    s: &DesignSearches,
    recs: &[crate::analysis::recommend::Recommendation],
) -> Result<()> {
    let json = serde_json::json!({
        "engine_version": study.engine_version,
        "study": study.name,
        "tension": tension,
        "preload": s.preload,
        "design_space": s.design_space,
        "design_cost": {
            "formula": "J = w_p·Δp/1000 kg + w_L·|ΔL_c| + w_v·max(0, v₀ − v)",
            "weights": s.design_cost,
        },
        "design": s.design,
        "criterion": s.criterion,
        "narrowed": s.narrowed,
        "recommendations": recs,
    });
    write_atomic(
        &dir.join("optimization.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )
}

/// Every file of `hoist optimize`.
pub fn write_optimize(dir: &Path, study: &Study, r: &OptimizeRun) -> Result<()> {
    let t = &r.tolerance;
    let mut cols = vec!["load_kg".to_string()];
    // With the cells of docs/model.md eq. (54d), each row's rope factor.
    let cells = t.tension_factors.iter().any(|&f| f != 1.0);
    if cells {
        cols.push("tension_factor".into());
    }
    cols.extend(t.orders.iter().map(|m| format!("gain_order{m}_mm_per_mm")));
    let refs: Vec<&str> = cols.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&refs);
    for ((l, f), g) in t.loads_kg.iter().zip(&t.tension_factors).zip(&t.gains) {
        let mut row = vec![l.to_string()];
        if cells {
            row.push(format!("{f:.6}"));
        }
        row.extend(g.iter().map(|v| format!("{v:.6}")));
        csv.row(&row);
    }
    csv.write(&dir.join("tolerance_gains.csv"))?;
    write_searches(dir, study, &r.searches)?;
    let json = serde_json::json!({
        "engine_version": r.study.engine_version,
        "study": r.study.name,
        "study_file": r.study.file,
        "problem": "tolerance specification: maximise Σ_m log B_m s.t. Σ_m g_m(load)·B_m ≤ threshold at every load of the operating range (clarabel, exponential cone; docs/model.md eq. (48))",
        "bounds_mm": [t.bounds_mm.0, t.bounds_mm.1],
        "loads_kg": [
            t.loads_kg.iter().copied().reduce(f64::min),
            t.loads_kg.iter().copied().reduce(f64::max)
        ],
        "load_count": t.loads_kg.len(),
        "orders": t.orders,
        "criterion_orders": r.settings.criterion_orders,
        "tension": r.tension,
        "results": t.plans,
        "preload": r.searches.preload,
        "design_space": r.searches.design_space,
        "design_cost": {
            "formula": "J = w_p·Δp/1000 kg + w_L·|ΔL_c| + w_v·max(0, v₀ − v)",
            "weights": r.searches.design_cost,
        },
        "design": r.searches.design,
        "verdicts": r.verdicts,
        "outcome": r.outcome(),
    });
    write_atomic(
        &dir.join("optimization.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )
}

/// The file tag of a drum-winder search: `_B6mm`, or empty when the
/// tolerance is a variable or the study's amplitudes are used.
pub fn winder_tag(s: &WinderSearch) -> String {
    s.wobble_amplitude_mm
        .map_or(String::new(), |b| format!("_B{}mm", num(b)))
}

/// The tolerance is a variable of the drum-winder design.
pub fn tolerance_free(w: &WinderDesign) -> bool {
    w.space
        .variables
        .iter()
        .any(|v| v.0 == crate::optimize::design::Variable::Tolerance)
}

/// The history CSV and the contour chart of each drum-winder search.
pub fn write_winder_searches(dir: &Path, w: &WinderDesign, phases: &str) -> Result<()> {
    use crate::model::tension::Direction;
    use crate::solve::span_cycle::SpanKind;
    let cases = [
        (SpanKind::Catenary, Direction::Lifting),
        (SpanKind::Catenary, Direction::Lowering),
        (SpanKind::Vertical, Direction::Lifting),
        (SpanKind::Vertical, Direction::Lowering),
    ];
    for s in &w.searches {
        let tag = winder_tag(s);
        let d = &s.result;
        let mut csv = Csv::new(&[
            "evaluation",
            "sheave_height_m",
            "sheave_distance_m",
            "catenary_length_m",
            "catenary_angle_deg",
            "max_speed_m_per_s",
            "tolerance_mm",
            "worst_case_mm",
            "catenary_lifting_mm",
            "catenary_lowering_mm",
            "vertical_lifting_mm",
            "vertical_lowering_mm",
            "fleet_angle_deg",
            "cost",
            "violation",
            "feasible",
            "binding",
        ]);
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
        for (k, e) in d.history.iter().enumerate() {
            let mut row = vec![
                k.to_string(),
                opt(e.design.sheave_height_m),
                opt(e.design.sheave_distance_m),
                format!("{}", e.design.catenary_length_m),
                opt(e.design.catenary_angle_deg),
                format!("{}", e.design.max_speed_m_per_s),
                opt(e.design.tolerance_mm),
                e.worst_mm.map_or(String::new(), |w| format!("{w:.4}")),
            ];
            for (span, dir) in cases {
                row.push(
                    e.spans
                        .iter()
                        .find(|m| m.span == span && m.direction == dir)
                        .map_or(String::new(), |m| format!("{:.4}", m.max_mm)),
                );
            }
            row.extend([
                e.fleet_angle
                    .as_ref()
                    .map_or(String::new(), |c| format!("{:.4}", c.value)),
                format!("{:.6}", e.cost),
                format!("{:.6}", e.violation),
                e.feasible.to_string(),
                e.binding.clone().unwrap_or_default().replace(',', ";"),
            ]);
            csv.row(&row);
        }
        csv.write(&dir.join(format!("design_history{tag}.csv")))?;
        // With the tolerance a variable every grid point is chosen to sit at
        // the threshold: the map would be flat.
        if !tolerance_free(w) {
            let at = s
                .wobble_amplitude_mm
                .map_or(String::new(), |b| format!(", B = {} mm per order", num(b)));
            let title = format!(
                "worst of both spans and directions, {phases} (threshold {} mm{at})",
                num(w.threshold_mm)
            );
            if let Some(fig) = contour_figure(title, d) {
                chart::write(&fig, dir, &format!("design_contour{tag}"))?;
            }
        }
    }
    Ok(())
}

/// The JSON of a drum-winder design (for `optimization.json`).
pub fn winder_json(w: &WinderDesign) -> serde_json::Value {
    serde_json::json!({
        "problem": format!(
            "minimise J (docs/model.md eq. (60)) over the head-sheave position, the maximum speed and the wobble tolerance, subject to both spans in both directions ≤ the threshold (all orders together, {}), the rope-tension criteria and the fleet angle",
            crate::analysis::labels::phase_criterion_text(w.phases)
        ),
        "phases": w.phases,
        "threshold_mm": w.threshold_mm,
        "design_space": w.space,
        "design_cost": {
            "formula": "J = w_H·|ΔH| + w_D·|ΔD| + w_v·max(0, v₀ − v) + w_B·max(0, B₀ − B)",
            "weights": {
                "per_m_sheave_height": w.cost.per_m_sheave_height,
                "per_m_sheave_distance": w.cost.per_m_sheave_distance,
                "per_m_per_s_speed_loss": w.cost.per_m_per_s_speed_loss,
                "per_mm_tolerance": w.cost.per_mm_tolerance,
            },
        },
        "current_per_mm": w.current_per_mm,
        "admissible_tolerance_mm": w.admissible_tolerance_mm,
        "searches": w.searches,
        "span_runs": w.span_runs,
    })
}

/// Every file of `hoist optimize` for a drum winder.
pub fn write_winder_optimize(dir: &Path, study: &Study, r: &WinderOptimizeRun) -> Result<()> {
    write_winder_searches(dir, &r.design, crate::analysis::labels::phases_text(study))?;
    let json = serde_json::json!({
        "engine_version": r.study.engine_version,
        "study": r.study.name,
        "study_file": r.study.file,
        "tension": r.tension,
        "drum_winder_design": winder_json(&r.design),
        "verdicts": r.verdicts,
        "outcome": r.outcome(),
    });
    write_atomic(
        &dir.join("optimization.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )
}

/// `optimization.json` of `hoist run` for a drum winder.
pub fn write_winder_run_json(dir: &Path, study: &StudyInfo, tension: &TensionSection, w: &WinderDesign) -> Result<()> {
    let json = serde_json::json!({
        "engine_version": study.engine_version,
        "study": study.name,
        "study_file": study.file,
        "tension": tension,
        "drum_winder_design": winder_json(w),
    });
    write_atomic(
        &dir.join("optimization.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )
}
