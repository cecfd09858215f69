//! The drum winder's load-sweep chart: one panel per span, the maximum of
//! each direction against the payload on the governing criterion, with the
//! threshold and the operating range.

use super::{Figure, Panel, RefLine, Series};
use crate::analysis::winder_sweep::WinderSweep;
use crate::model::tension::Direction;
use crate::solve::span_cycle::SpanKind;
use crate::study::Study;

/// Both spans' maxima against the payload, lifting and lowering.
pub fn load_sweep(study: &Study, sweep: &WinderSweep) -> Figure {
    let thr = study.amplitude_threshold * 1e3;
    let phases = if study.phase_criterion == crate::study::PhaseCriterion::Worst {
        "at their worst phases"
    } else {
        "at the study's phases"
    };
    let top = sweep.maxima.iter().map(|m| m.max_mm).fold(thr, f64::max);
    let panels = SpanKind::ALL
        .iter()
        .enumerate()
        .map(|(k, &span)| {
            let series = Direction::ALL
                .iter()
                .enumerate()
                .map(|(i, &d)| Series {
                    label: d.name().into(),
                    points: sweep
                        .maxima
                        .iter()
                        .filter(|m| m.span == span && m.direction == d)
                        .map(|m| (m.load_kg, m.max_mm))
                        .collect(),
                    color: i,
                    dashed: false,
                })
                .collect();
            let what = format!("{} midpoint amplitude, all orders together {phases}", span.name());
            Panel {
                title: if k == 0 {
                    format!("{}: governing criterion, load sweep: {what}", study.name)
                } else {
                    what
                },
                x_label: "payload [kg]".into(),
                y_label: "max |w(l/2)| [mm]".into(),
                series,
                hlines: vec![RefLine {
                    at: thr,
                    label: format!("threshold {}", study.threshold_text()),
                }],
                x_band: Some((
                    study.payload_range.0,
                    study.payload_range.1,
                    "operating load range".into(),
                )),
                y_range: Some((0.0, 1.15 * top)),
                ..Default::default()
            }
        })
        .collect();
    super::figures::stacked(panels)
}
