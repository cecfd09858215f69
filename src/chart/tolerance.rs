//! The friction-hoist tolerance chart: the admissible equal wobble
//! tolerance against payload on the governing criterion, with the value the
//! report specifies (the smallest, where it binds).

use super::figures::W;
use super::{Figure, Panel, RefLine, Series};
use crate::analysis::specification::Specification;
use crate::output::{floor_text, num};

/// B_adm(M_l) = required · A / worst(M_l) over the operating range.
pub fn equal_tolerance(study_name: &str, s: &Specification) -> Figure {
    let mut hlines = Vec::new();
    if let (Some(b), Some(at)) = (s.equal_mm, s.equal_binding_load_kg) {
        hlines.push(RefLine {
            at: b,
            label: format!(
                "specified: B = {} mm on every order (binds at {} kg)",
                floor_text(b, 3),
                num(at)
            ),
        });
    }
    // The decision is the lowest point: the axis shows four times it, and
    // payloads far from resonance (whose admissible B is much larger) are
    // drawn at the top edge.
    let y_top = s.equal_mm.map_or(s.bounds_mm.1, |b| 4.0 * b);
    let points: Vec<(f64, f64)> = s.equal_by_load.iter().map(|&(l, b)| (l, b.min(y_top))).collect();
    Figure {
        panels: vec![Panel {
            title: format!(
                "{study_name}: admissible equal wobble tolerance per payload ({}; ≤ {} mm, {} % margin)",
                s.criterion.short(),
                num(s.required_mm),
                num(s.margin_percent)
            ),
            x_label: "hoisting load [kg]".into(),
            y_label: "admissible B on every order [mm]".into(),
            series: vec![Series {
                label: format!(
                    "largest equal B that keeps this payload's worst case within the margin (drawn up to {:.2} mm)",
                    y_top
                ),
                points,
                color: 0,
                dashed: false,
            }],
            hlines,
            y_range: Some((0.0, y_top)),
            ..Default::default()
        }],
        width: W,
        height: 450,
    }
}
