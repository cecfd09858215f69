//! A logged trip and its smoothing spline (docs/model.md eq. (3d)): the
//! trace and the fit, the fit's misfit against the tolerance, and the
//! acceleration of the fit beside the trace's own differences.

use super::{Figure, Panel, Series};
use crate::model::motion_trace::MotionTrace;
use crate::model::smoothing::Observed;
use crate::output::num;

fn line(label: &str, points: Vec<(f64, f64)>, color: usize, dashed: bool) -> Series {
    Series {
        label: label.into(),
        points,
        color,
        dashed,
    }
}

/// The chart of the trace (as logged: its own time and speed) and its fit.
pub fn trace(name: &str, m: &MotionTrace) -> Figure {
    let (quantity, unit, scale, tol) = match m.observed {
        Observed::Position => ("travel", "m", 1.0, m.position.tolerance),
        Observed::Speed => ("speed", "m/s", 1.0, m.speed.tolerance),
    };
    let pick = |f: &(f64, f64, f64)| match m.observed {
        Observed::Position => f.0,
        Observed::Speed => f.1,
    };
    let times = m.samples.iter().map(|p| p.0);
    let fit: Vec<(f64, f64)> = times.clone().zip(m.fitted.iter().map(pick)).collect();
    let residual: Vec<(f64, f64)> = m
        .samples
        .iter()
        .zip(&m.fitted)
        .map(|(&(t, y), f)| (t, (pick(f) - y) * 1e3))
        .collect();
    let (t0, t1) = (0.0, m.duration_s);
    let band = |sign: f64| vec![(t0, sign * tol * 1e3), (t1, sign * tol * 1e3)];
    let small_unit = if m.observed == Observed::Position { "mm" } else { "mm/s" };
    Figure {
        panels: vec![
            Panel {
                title: format!(
                    "{name}: logged trip (as logged) and its smoothing spline, knots every {} s",
                    num((m.knot_spacing_s * 1e4).round() / 1e4)
                ),
                x_label: "time from the first row [s]".into(),
                y_label: format!("{quantity} [{unit}]"),
                series: vec![
                    line(
                        "logged trace",
                        m.samples.iter().map(|&(t, y)| (t, y * scale)).collect(),
                        0,
                        false,
                    ),
                    line("smoothing spline", fit, 1, true),
                ],
                ..Default::default()
            },
            Panel {
                title: format!(
                    "fit − trace: RMS {:.3} {small_unit} against the tolerance ±{:.3} {small_unit} (dashed)",
                    match m.observed {
                        Observed::Position => m.position.rms,
                        Observed::Speed => m.speed.rms,
                    } * 1e3,
                    tol * 1e3
                ),
                x_label: "time from the first row [s]".into(),
                y_label: format!("misfit [{small_unit}]"),
                series: vec![
                    line("fit − trace", residual, 0, false),
                    line("+ tolerance (RMS)", band(1.0), 2, true),
                    line("− tolerance (RMS)", band(-1.0), 2, true),
                ],
                ..Default::default()
            },
            Panel {
                title: format!(
                    "acceleration: the fit against the trace's differences, RMS difference {:.3} m/s² (tolerance {:.3})",
                    m.acceleration.rms, m.acceleration.tolerance
                ),
                x_label: "time from the first row [s]".into(),
                y_label: "acceleration [m/s²]".into(),
                series: vec![
                    line("differences of the trace", m.differenced_acceleration.clone(), 0, false),
                    line(
                        "smoothing spline",
                        m.samples
                            .iter()
                            .map(|p| p.0)
                            .zip(m.fitted.iter().map(|f| f.2))
                            .collect(),
                        1,
                        true,
                    ),
                ],
                ..Default::default()
            },
        ],
        width: super::figures::W,
        height: 1000,
    }
}
