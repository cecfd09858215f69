//! The report's *Emergency stops* section (docs/model.md eq. (3c)): the
//! amplitude against the brake position over the shaft, its worst
//! positions, the slip factor while braking, and the files behind them.

use crate::analysis::stops::{StopRow, StopScan, Trace};
use crate::chart::{Figure, Marker, MarkerShape, Panel, RefLine, Series};
use crate::error::Result;
use crate::output::{Csv, num};
use crate::study::Study;
use std::fmt::Write;
use std::path::Path;

/// The stem of the chart and the CSV.
pub const STEM: &str = "emergency_stops";

/// Rows of the worst positions shown in the table.
const SHOWN: usize = 8;

/// The amplitude against the brake position, with the threshold and the
/// normal cycle's maximum.
pub fn chart(study: &Study, scan: &StopScan) -> Figure {
    // Grid and refined positions on one line, by travel (the rows are sorted).
    let points: Vec<(f64, f64)> = scan
        .rows
        .iter()
        .filter_map(|r| r.max_mm.map(|m| (r.brake_travel_m, m)))
        .collect();
    let grid = scan.rows.iter().filter(|r| !r.refined).count();
    let series = vec![Series {
        label: format!(
            "{grid} brake positions on a grid, {} more refining the largest",
            scan.rows.len() - grid
        ),
        points,
        color: 0,
        dashed: false,
    }];
    let markers = scan
        .worst()
        .map(|w| Marker {
            at: (w.brake_travel_m, w.max_mm.unwrap_or(0.0)),
            shape: MarkerShape::Circle,
            label: format!(
                "worst: {:.2} mm, brake at s_b = {:.2} m",
                w.max_mm.unwrap_or(f64::NAN),
                w.brake_travel_m
            ),
        })
        .into_iter()
        .collect();
    let threshold = study.amplitude_threshold * 1e3;
    Figure {
        panels: vec![Panel {
            title: format!(
                "{}: emergency stop at {} m/s², then {} s standing — {}",
                study.name,
                num(scan.deceleration_m_per_s2),
                num(scan.standing_s),
                scan.case
            ),
            x_label: "travel at which the brake is applied s_b [m]".into(),
            y_label: format!("largest {} amplitude [mm]", crate::analysis::stops::judged_spans(study)),
            series,
            markers,
            hlines: vec![
                RefLine {
                    at: threshold,
                    label: format!("threshold {} mm", num(threshold)),
                },
                RefLine {
                    at: scan.normal_max_mm,
                    label: format!("the normal cycle, {:.2} mm", scan.normal_max_mm),
                },
            ],
            ..Panel::default()
        }],
        width: crate::chart::figures::W,
        height: 520,
    }
}

/// The stem of the worst stop's history chart and CSV.
pub const HISTORY_STEM: &str = "emergency_stop_history";

/// Points of the history chart at most (the CSV has every sample).
const HISTORY_POINTS: usize = 6000;

/// The scan that holds the worst stop of all (the one whose history was
/// made) and that history.
fn worst_history<'a>(scan: &'a StopScan, by_load: &'a [StopScan]) -> Option<(&'a StopScan, &'a Trace)> {
    std::iter::once(scan).chain(by_load).find_map(|s| match &s.history {
        Some(Ok(h)) => Some((s, h)),
        _ => None,
    })
}

/// The worst stop's history: the judged midpoint against time with the
/// instant the brake is applied, the instant the conveyance stops (the
/// standing time shaded after it) and the threshold.
pub fn history_chart(study: &Study, scan: &StopScan, (what, history): &Trace) -> Figure {
    let threshold = study.amplitude_threshold * 1e3;
    let top = history.iter().map(|p| p.1.abs()).fold(threshold, f64::max);
    let w = scan.worst();
    let brake = w.map_or(f64::NAN, |r| r.brake_time_s);
    let stop = w.map_or(f64::NAN, |r| {
        r.brake_time_s + r.brake_speed_m_per_s / scan.deceleration_m_per_s2
    });
    let end = history.last().map_or(stop, |p| p.0);
    let markers = w
        .and_then(|r| Some((r.time_of_max_s?, r.max_mm?)))
        .map(|(t, m)| {
            let y = history
                .iter()
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
                .map_or(m, |p| if p.1 < 0.0 { -m } else { m });
            Marker {
                at: (t, y),
                shape: MarkerShape::Circle,
                label: format!("largest {m:.2} mm at t = {t:.2} s"),
            }
        })
        .into_iter()
        .collect();
    Figure {
        panels: vec![Panel {
            title: format!(
                "{}: the worst emergency stop, brake at s_b = {:.2} m — {}",
                study.name,
                w.map_or(f64::NAN, |r| r.brake_travel_m),
                scan.case
            ),
            x_label: "time [s]".into(),
            y_label: format!("{what} [mm]"),
            series: vec![Series {
                label: "the stopped cycle: travel, braking, standing".into(),
                points: crate::chart::figures::decimate(history, HISTORY_POINTS),
                color: 0,
                dashed: false,
            }],
            hlines: vec![
                RefLine {
                    at: threshold,
                    label: format!("threshold ±{} mm", num(threshold)),
                },
                RefLine {
                    at: -threshold,
                    label: String::new(),
                },
            ],
            vlines: vec![
                RefLine {
                    at: brake,
                    label: format!("brake applied, t_b = {brake:.2} s"),
                },
                RefLine {
                    at: stop,
                    label: format!("conveyance at rest, t = {stop:.2} s"),
                },
            ],
            x_band: (end > stop).then(|| (stop, end, format!("standing {} s", num(scan.standing_s)))),
            // room above the threshold (or a larger history) for the instants' labels
            y_range: Some((-1.1 * top, 1.4 * top)),
            markers,
            ..Panel::default()
        }],
        width: crate::chart::figures::W,
        height: 480,
    }
}

/// Whether the tables carry the slip factor while braking: a friction
/// drive's (a drum winder has none).
fn with_slip(study: &Study) -> bool {
    study.kind == crate::study::HoistKind::Friction
}

/// `cells` without the one at `k` unless `keep`.
fn keep_cell<T: Clone>(cells: &[T], k: usize, keep: bool) -> Vec<T> {
    cells
        .iter()
        .enumerate()
        .filter(|&(i, _)| keep || i != k)
        .map(|(_, c)| c.clone())
        .collect()
}

/// A Markdown table row of `cells`.
fn md_row(cells: &[String]) -> String {
    format!("| {} |", cells.join(" | "))
}

/// Every brake position as a table (the slip factor for a friction drive).
pub fn csv(study: &Study, scan: &StopScan) -> Csv {
    let slip = with_slip(study);
    let mut csv = Csv::new(&keep_cell(
        &[
            "brake_travel_m",
            "brake_time_s",
            "brake_speed_m_per_s",
            "max_abs_midspan_mm",
            "time_of_max_s",
            "slip_factor_braking",
            "refined",
            "error",
        ],
        5,
        slip,
    ));
    let opt = |v: Option<f64>| v.map_or(String::new(), num);
    for r in &scan.rows {
        csv.row(&keep_cell(
            &[
                num(r.brake_travel_m),
                num(r.brake_time_s),
                num(r.brake_speed_m_per_s),
                opt(r.max_mm),
                opt(r.time_of_max_s),
                opt(r.slip_factor),
                r.refined.to_string(),
                r.error.clone().unwrap_or_default(),
            ],
            5,
            slip,
        ));
    }
    csv
}

/// Write the chart and the CSV into `dir`.
pub fn write(dir: &Path, study: &Study, scan: &StopScan, by_load: &[StopScan]) -> Result<()> {
    crate::chart::write(&chart(study, scan), dir, STEM)?;
    csv(study, scan).write(&dir.join(format!("{STEM}.csv")))?;
    if let Some((sc, h)) = worst_history(scan, by_load) {
        crate::chart::write(&history_chart(study, sc, h), dir, HISTORY_STEM)?;
        let mut t = Csv::new(&["time_s", "midpoint_mm"]);
        for (time, y) in &h.1 {
            t.row(&[format!("{time:.4}"), format!("{y:.6}")]);
        }
        t.write(&dir.join(format!("{HISTORY_STEM}.csv")))?;
    }
    if by_load.is_empty() {
        return Ok(());
    }
    let slip = with_slip(study);
    let mut t = Csv::new(&keep_cell(
        &[
            "load_kg",
            "normal_max_mm",
            "worst_max_mm",
            "brake_travel_m",
            "brake_speed_m_per_s",
            "least_slip_factor_braking",
        ],
        5,
        slip,
    ));
    let opt = |v: Option<f64>| v.map_or(String::new(), num);
    for sc in by_load {
        let w = sc.worst();
        t.row(&keep_cell(
            &[
                num(sc.load_kg),
                num(sc.normal_max_mm),
                opt(w.and_then(|r| r.max_mm)),
                opt(w.map(|r| r.brake_travel_m)),
                opt(w.map(|r| r.brake_speed_m_per_s)),
                opt(sc.least_slip().and_then(|r| r.slip_factor)),
            ],
            5,
            slip,
        ));
    }
    t.write(&dir.join(format!("{STEM}_by_load.csv")))
}

fn row_md(r: &StopRow, slip: bool) -> String {
    md_row(&keep_cell(
        &[
            format!("{:.2}", r.brake_travel_m),
            format!("{:.2}", r.brake_time_s),
            format!("{:.2}", r.brake_speed_m_per_s),
            r.max_mm
                .map_or_else(|| r.error.clone().unwrap_or_default(), |m| format!("{m:.2}")),
            match r.time_of_max_s {
                // the normal cycle's maximum, reached before the brake
                Some(t) if t < r.brake_time_s => format!("{t:.2} (before the brake)"),
                Some(t) => format!("{t:.2}"),
                None => String::new(),
            },
            r.slip_factor.map_or("–".into(), |f| format!("{f:.3}")),
        ],
        5,
        slip,
    ))
}

/// The table of the scans at each analysis load, with the convergence of
/// the worst stop when it lies in one of them.
fn by_load_md(study: &Study, by_load: &[StopScan]) -> String {
    let mut o = String::new();
    if by_load.is_empty() {
        return o;
    }
    let slip = with_slip(study);
    let head = [
        "case",
        "without a stop [mm]",
        "worst stop [mm]",
        "brake at s_b [m]",
        "v_b [m/s]",
        "least slip factor while braking",
    ]
    .map(String::from);
    let rule = ["---", "---:", "---:", "---:", "---:", "---:"].map(String::from);
    let _ = writeln!(
        o,
        "\nAt each analysis load its largest case is scanned the same way (`{STEM}_by_load.csv`):\n\n{}\n{}",
        md_row(&keep_cell(&head, 5, slip)),
        md_row(&keep_cell(&rule, 5, slip))
    );
    for sc in by_load {
        let w = sc.worst();
        let cells = [
            super::text(&sc.case),
            format!("{:.2}", sc.normal_max_mm),
            w.and_then(|r| r.max_mm).map_or("–".into(), |m| format!("{m:.2}")),
            w.map_or("–".into(), |r| format!("{:.2}", r.brake_travel_m)),
            w.map_or("–".into(), |r| format!("{:.2}", r.brake_speed_m_per_s)),
            sc.least_slip()
                .and_then(|r| r.slip_factor)
                .map_or("–".into(), |f| format!("{f:.3}")),
        ];
        let _ = writeln!(o, "{}", md_row(&keep_cell(&cells, 5, slip)));
    }
    if let Some(sc) = by_load.iter().find(|s| s.convergence.is_some()) {
        let _ = writeln!(
            o,
            "
The worst stop of all is at {} ({:.2} mm over the threshold's {} mm).",
            super::text(&sc.case),
            sc.worst().and_then(|r| r.max_mm).unwrap_or(f64::NAN),
            num(study.amplitude_threshold * 1e3)
        );
        o.push_str(&convergence_md(sc));
    }
    o
}

/// The worst stop's convergence check in words (empty when not made).
fn convergence_md(scan: &StopScan) -> String {
    let mut o = String::new();
    match &scan.convergence {
        Some(Ok(c)) => {
            let _ = writeln!(
                o,
                "\nConvergence of the worst stop, {} (eq. (47), N against 2N and rtol against rtol/10, limit {} %): N = {} → {}: {:.2} %, rtol/10: {:.2} %{}: {}.",
                c.span,
                num(c.limit * 100.0),
                c.base.modes,
                c.double_modes.modes,
                c.modes_change * 100.0,
                c.rtol_change * 100.0,
                match c.trend_settled {
                    Some(true) => ", the mode ladder settled",
                    Some(false) => ", the mode ladder NOT settled",
                    None => "",
                },
                if c.passes {
                    "converged"
                } else {
                    "NOT converged: raise model.modes or tighten solver.rtol"
                }
            );
        }
        Some(Err(why)) => {
            let _ = writeln!(o, "\nThe worst stop's convergence check could not be made: {why}.");
        }
        None => {}
    }
    o
}

/// The section's markdown: the governing case's scan and those at each
/// analysis load (`by_load`).
pub fn section(study: &Study, scan: &StopScan, by_load: &[StopScan]) -> String {
    let mut o = String::new();
    let threshold = study.amplitude_threshold * 1e3;
    let _ = writeln!(
        o,
        "\n## Emergency stops\n\nThe safety brake applied anywhere in the shaft (docs/model.md eq. (3c)): the governing case ({}) runs the normal cycle up to the travel s_b, then stops at d_b = {} m/s² and stands {} s while the ropes ring on. Each maximum is over the whole stopped cycle: the travel up to the brake, the braking and the standing time. The brake is applied at {} positions evenly over the travel; the three largest local maxima are refined by golden section to {} m of travel. The criterion is the study's: the largest {} amplitude ≤ {} mm{}. Without a stop the case reaches {:.2} mm. Not covered: {}a brake deceleration that differs with the direction of travel.",
        scan.case,
        num(scan.deceleration_m_per_s2),
        num(scan.standing_s),
        scan.rows.iter().filter(|r| !r.refined).count(),
        num(scan.resolution_m),
        crate::analysis::stops::judged_spans(study),
        num(threshold),
        match study.kind {
            crate::study::HoistKind::Friction => "",
            crate::study::HoistKind::DrumWinder => {
                " (both spans, all orders together at the criterion's phases, in the direction whose normal cycle reaches the larger maximum at that load)"
            }
        },
        scan.normal_max_mm,
        match study.kind {
            crate::study::HoistKind::Friction => "the vertical rope, and ",
            crate::study::HoistKind::DrumWinder => "the other direction at each load, and ",
        }
    );
    if let Some(w) = scan.worst() {
        let _ = writeln!(
            o,
            "\n**Worst stop**: brake at s_b = {:.2} m (t = {:.2} s, v = {:.2} m/s): {:.2} mm at t = {:.2} s ({}).",
            w.brake_travel_m,
            w.brake_time_s,
            w.brake_speed_m_per_s,
            w.max_mm.unwrap_or(f64::NAN),
            w.time_of_max_s.unwrap_or(f64::NAN),
            if w.max_mm.unwrap_or(0.0) <= threshold {
                "within the threshold"
            } else {
                "above the threshold"
            }
        );
    }
    // The largest positions, one per stretch of two grid spacings (the
    // refined points of one peak would fill the table otherwise).
    let spacing = study.profile.travel() / (scan.rows.iter().filter(|r| !r.refined).count() + 1) as f64;
    let mut sorted: Vec<&StopRow> = scan.rows.iter().filter(|r| r.max_mm.is_some()).collect();
    sorted.sort_by(|a, b| b.max_mm.unwrap_or(0.0).total_cmp(&a.max_mm.unwrap_or(0.0)));
    let mut worst: Vec<&StopRow> = Vec::new();
    for r in sorted {
        if worst.len() < SHOWN
            && worst
                .iter()
                .all(|w| (w.brake_travel_m - r.brake_travel_m).abs() > 2.0 * spacing)
        {
            worst.push(r);
        }
    }
    let slip = with_slip(study);
    let head = [
        "brake at s_b [m]",
        "t_b [s]",
        "v_b [m/s]",
        "max [mm]",
        "at t [s]",
        "slip factor while braking",
    ]
    .map(String::from);
    let _ = writeln!(
        o,
        "\nThe {} largest, one per {:.1} m of travel (all {} positions in `{STEM}.csv`):\n\n{}\n{}",
        worst.len(),
        2.0 * spacing,
        scan.rows.len(),
        md_row(&keep_cell(&head, 5, slip)),
        md_row(&keep_cell(&vec!["---:".to_string(); 6], 5, slip))
    );
    for r in &worst {
        let _ = writeln!(o, "{}", row_md(r, slip));
    }
    o.push_str(&convergence_md(scan));
    o.push_str(&by_load_md(study, by_load));
    let failed = scan.rows.iter().filter(|r| r.max_mm.is_none()).count();
    if failed > 0 {
        let _ = writeln!(o, "\n{failed} positions could not be run (see `{STEM}.csv`).");
    }
    if let Some(r) = scan.least_slip() {
        let _ = writeln!(
            o,
            "\nThe friction drive's smallest slip factor while braking (eq. (46) at both ends of the braking stage, the loaded conveyance rising and descending): {:.3}, with the brake at s_b = {:.2} m.",
            r.slip_factor.unwrap_or(f64::NAN),
            r.brake_travel_m
        );
    }
    let _ = writeln!(
        o,
        "\nThe grid's spacing is {spacing:.2} m of travel; a peak narrower than that between two grid points that are not among the three refined can be missed.\n\n![emergency stops]({STEM}.svg)"
    );
    let worst = std::iter::once(scan).chain(by_load).find(|s| s.history.is_some());
    match worst.and_then(|s| s.history.as_ref().map(|h| (s, h))) {
        Some((sc, Ok((what, _)))) => o.push_str(&super::figure(
            "history of the worst emergency stop",
            HISTORY_STEM,
            &format!(
                "{}: the {what} over the worst stopped cycle ({}; {}) {}: the travel up to the brake, the braking at {} m/s² and the standing time (shaded), against the threshold. Every sample is in `{HISTORY_STEM}.csv`.",
                study.name,
                sc.case,
                sc.worst().map_or(String::new(), position),
                if study.phase_criterion == crate::study::PhaseCriterion::Worst {
                    "at the worst phases of the stopped cycle itself"
                } else {
                    "at the study's phases"
                },
                num(sc.deceleration_m_per_s2)
            ),
        )),
        Some((_, Err(why))) => {
            let _ = writeln!(o, "\nThe worst stop's history could not be made: {why}.");
        }
        None => {}
    }
    o
}

/// A brake position in words.
fn position(r: &StopRow) -> String {
    format!(
        "brake at s_b = {:.2} m, t_b = {:.2} s, v_b = {:.2} m/s",
        r.brake_travel_m, r.brake_time_s, r.brake_speed_m_per_s
    )
}
