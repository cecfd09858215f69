//! The measured sheave runout trace and its fitted harmonics (docs/model.md
//! eq. (10b)).

use super::{Figure, Panel, Series};
use crate::model::runout::Fit;
use crate::output::num;

/// The chart of the trace and its fit.
pub fn trace(name: &str, f: &Fit) -> Figure {
    let n = 720;
    let fitted: Vec<(f64, f64)> = (0..=n)
        .map(|i| {
            let th = std::f64::consts::TAU * i as f64 / n as f64;
            (th.to_degrees(), f.at(th) * 1e3)
        })
        .collect();
    Figure {
        panels: vec![Panel {
            title: format!(
                "{name}: sheave axial runout, TIR {} mm (trace), residual RMS {} mm",
                num((f.trace_tir_m * 1e3 * 1e4).round() / 1e4),
                num((f.residual_rms_m * 1e3 * 1e4).round() / 1e4)
            ),
            x_label: "rim angle θ [°]".into(),
            y_label: "axial runout [mm]".into(),
            series: vec![
                Series {
                    label: "measured trace".into(),
                    points: f.trace.iter().map(|&(a, r)| (a.to_degrees(), r * 1e3)).collect(),
                    color: 0,
                    dashed: false,
                },
                Series {
                    label: format!("fit of orders 1…{}", f.harmonics.len()),
                    points: fitted,
                    color: 1,
                    dashed: true,
                },
            ],
            ..Default::default()
        }],
        width: super::figures::W,
        height: 500,
    }
}
