//! The order-sensitivity chart (docs/model.md §12c): each wobble order's
//! worst-phase gain at the table's load, as bars, beside the gain at which
//! 1 mm of that order alone reaches the study's threshold.

use super::{Bar, Figure, Panel, RefLine};
use crate::analysis::order_sensitivity::OrderSensitivity;
use crate::output::num;

/// The chart of `table`; `threshold_mm` is the study's Y_thr [mm].
pub fn order_sensitivity(name: &str, table: &OrderSensitivity, threshold_mm: f64) -> Figure {
    let bars: Vec<Bar> = table
        .rows
        .iter()
        .map(|r| Bar {
            x: (r.order as f64 - 0.35, r.order as f64 + 0.35),
            y: (0.0, r.gain_mm_per_mm),
            color: if r.modes_needed.is_some() { 0 } else { 1 },
        })
        .collect();
    let top = table.rows.iter().map(|r| r.gain_mm_per_mm).fold(threshold_mm, f64::max);
    let mut legend = vec![(
        0,
        format!("converged in the modes (≤ {} % per step)", num(table.tolerance * 100.0)),
    )];
    if !table.converged {
        legend.push((
            1,
            format!(
                "not converged within {} modes",
                table.mode_counts.last().copied().unwrap_or(0)
            ),
        ));
    }
    Figure {
        panels: vec![Panel {
            title: format!(
                "{name}: worst-phase gain of each order alone at {} kg ({} modes)",
                num(table.load_kg),
                table.mode_counts.last().copied().unwrap_or(0)
            ),
            x_label: "wobble order m".into(),
            y_label: format!("max {} midspan per mm of wobble [mm/mm]", table.span),
            bars,
            bar_legend: legend,
            hlines: vec![RefLine {
                at: threshold_mm,
                label: format!("1 mm of one order reaches the threshold {} mm", num(threshold_mm)),
            }],
            y_range: Some((0.0, 1.1 * top)),
            ..Default::default()
        }],
        width: super::figures::W,
        height: 600,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::order_sensitivity::OrderGain;

    #[test]
    fn every_order_is_a_bar_and_the_threshold_is_in_range() {
        let row = |m: u32, g: f64, needed: Option<usize>| OrderGain {
            order: m,
            excitation_hz: 0.6 * m as f64,
            ratio_to_f1: (0.5, 0.5),
            gain_mm_per_mm: g,
            gains_by_modes: vec![g],
            modes_needed: needed,
            amplitude_alone_mm: Some(175.0 / g),
        };
        let t = OrderSensitivity {
            span: "catenary".into(),
            criterion: String::new(),
            load_kg: 3050.0,
            case: String::new(),
            mode_counts: vec![10, 15],
            tolerance: 0.01,
            converged: false,
            rows: vec![row(1, 0.7, Some(10)), row(2, 250.0, None)],
            tir: Vec::new(),
            mode_positions: Vec::new(),
            wall_s: 0.0,
        };
        let f = order_sensitivity("s", &t, 175.0);
        let p = &f.panels[0];
        assert_eq!(p.bars.len(), 2);
        assert_eq!(p.bars[1].y, (0.0, 250.0));
        assert_eq!(p.bars[1].color, 1);
        assert_eq!(p.bar_legend.len(), 2);
        assert!(p.y_range.unwrap().1 > 250.0);
    }
}
