//! Tables of span results shared by both hoist kinds' reports (the
//! analysis-load maxima, the convergence ladder) and the drum winder's
//! load-sweep section and CSV.

use crate::output::{Csv, num};
use crate::study::Study;
use std::fmt::Write;

/// The rows of a convergence-ladder table (span, direction, N, rtol, max,
/// change from the previous rung), every rung and then the tightened run.
pub(super) fn ladder_rows(checks: &[crate::analysis::convergence::Check]) -> String {
    let mut o = String::new();
    for c in checks {
        let mut prev: Option<f64> = None;
        for r in &c.ladder {
            let ch = prev.map_or("–".into(), |p| {
                format!("{:.2} %", 100.0 * (r.max_mm - p).abs() / r.max_mm.abs().max(1e-300))
            });
            let _ = writeln!(
                o,
                "| {} | {} | {} | {:e} | {:.2} | {ch} |",
                c.span,
                c.direction.name(),
                r.modes,
                r.rtol,
                r.max_mm
            );
            prev = Some(r.max_mm);
        }
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:e} | {:.2} | {:.2} % (rtol) |",
            c.span,
            c.direction.name(),
            c.tight_rtol.modes,
            c.tight_rtol.rtol,
            c.tight_rtol.max_mm,
            100.0 * c.rtol_change
        );
    }
    o
}

/// The rows of a table of analysis-load maxima (load, span, direction,
/// max, t, admissible equal B).
pub(super) fn load_rows(loads: &[crate::analysis::span_loads::LoadMaximum]) -> String {
    let mut o = String::new();
    for m in loads {
        let _ = writeln!(
            o,
            "| {} | {} | {} | {:.2} | {:.2} | {} |",
            num(m.load_kg),
            m.span.name(),
            m.direction.name(),
            m.max_mm,
            m.time_s,
            crate::output::floor_text(m.admissible_equal_mm, 2)
        );
    }
    o
}

/// The *Load sweep* section of a drum winder: the chart, the governing
/// load, one row per load with the four spans and directions, the failed
/// loads.
pub(super) fn sweep_section(study: &Study, sw: &crate::analysis::winder_sweep::WinderSweep) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "\n## Load sweep (the governing criterion)\n\nGoverning criterion: {}. Every load of the sweep ({} loads, {}–{} kg), both spans in both directions; the verdict judges the loads inside the operating range. All rows are in `load_sweep.csv`.\n\n![drum-winder load sweep](load_sweep_spans.svg)\n\n*Maximum midpoint amplitude of each span against the payload, lifting and lowering, with the threshold and the operating load range shaded.*\n",
        crate::analysis::winder_sweep::title(study),
        sw.loads_kg.len(),
        num(sw.loads_kg.first().copied().unwrap_or(0.0)),
        num(sw.loads_kg.last().copied().unwrap_or(0.0))
    );
    if let Some(g) = sw.governing(study) {
        let _ = writeln!(
            o,
            "Governing: **{:.2} mm** at {} kg, {} {} (t = {:.2} s).\n",
            g.max_mm,
            num(g.load_kg),
            g.span.name(),
            g.direction.name(),
            g.time_s
        );
    }
    let spans = crate::analysis::winder_worst::every_span();
    let _ = writeln!(
        o,
        "| load [kg] | {} | in the operating range |\n|---:|{}---|",
        spans
            .iter()
            .map(|(s, d)| format!("{} {} [mm]", s.name(), d.name()))
            .collect::<Vec<_>>()
            .join(" | "),
        "---:|".repeat(spans.len())
    );
    for &load in &sw.loads_kg {
        let cells: Vec<String> = spans
            .iter()
            .map(|&(span, d)| {
                sw.maxima
                    .iter()
                    .find(|m| m.load_kg == load && m.span == span && m.direction == d)
                    .map_or("failed".into(), |m| format!("{:.2}", m.max_mm))
            })
            .collect();
        let _ = writeln!(
            o,
            "| {} | {} | {} |",
            num(load),
            cells.join(" | "),
            if study.in_operating_range(load) { "yes" } else { "no" }
        );
    }
    for f in &sw.failed {
        let _ = writeln!(
            o,
            "\nLoad {} kg could not be simulated: {}",
            num(f.load_kg),
            super::cell(&f.reason)
        );
    }
    o
}

/// `load_sweep.csv` of a drum winder: one row per load, span and direction.
pub(super) fn sweep_csv(study: &Study, sw: &crate::analysis::winder_sweep::WinderSweep) -> Csv {
    let mut csv = Csv::new(&[
        "load_kg",
        "span",
        "direction",
        "max_abs_midspan_mm",
        "time_of_max_s",
        "admissible_equal_mm",
        "in_operating_range",
        "status",
    ]);
    for m in &sw.maxima {
        csv.row(&[
            num(m.load_kg),
            m.span.name().into(),
            m.direction.name().into(),
            format!("{:.4}", m.max_mm),
            format!("{:.3}", m.time_s),
            format!("{:.4}", m.admissible_equal_mm),
            study.in_operating_range(m.load_kg).to_string(),
            "ok".into(),
        ]);
    }
    for f in &sw.failed {
        csv.row(&[
            num(f.load_kg),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            study.in_operating_range(f.load_kg).to_string(),
            format!("failed: {}", f.reason),
        ]);
    }
    csv
}
