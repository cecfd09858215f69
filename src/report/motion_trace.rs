//! A logged trip in a report (docs/model.md eq. (3d)): the trace, how it
//! was smoothed, the smoothing's error against the study's tolerances,
//! and the chart of the trace with its fit.

use crate::model::motion::{MotionTrace, Shape};
use crate::study::Study;
use std::path::Path;

/// Stem of the chart.
pub const CHART: &str = "motion_trace";

/// The logged trip the study's cycle runs, with its time scale and
/// direction (None for the other profiles).
fn logged(study: &Study) -> Option<(&MotionTrace, f64, bool)> {
    match study.profile.shape() {
        Shape::Trace {
            trace,
            speed_scale,
            reversed,
        } => Some((trace.as_ref(), *speed_scale, *reversed)),
        _ => None,
    }
}

/// The subsection of the inputs (empty unless the cycle is a logged trip).
pub fn section(study: &Study) -> String {
    let Some((m, scale, reversed)) = logged(study) else {
        return String::new();
    };
    let within = [&m.position, &m.speed, &m.acceleration].iter().all(|e| e.within());
    let mut o = format!(
        "\n### Logged trip\n\nThe hoisting cycle is a {}.\n\nThe spline is the smoothest cubic with knots every {:.4} s that starts and ends at rest and fits the trace within the tolerance of the quantity it measures (RMS); each knot interval is one stage of constant jerk, integrated by time stepping. Its errors, RMS (largest): {}. {}\n",
        super::text(&m.describe(scale, reversed)),
        m.knot_spacing_s,
        m.misfits(),
        if within {
            "All three are within the study's tolerances."
        } else {
            "**Not all three are within the study's tolerances**: the cycle follows the fit, not the trace. The speed and acceleration errors are measured against the trace's differences, which carry its noise (amplified by 1/h and 1/h²), so for a noisy trace they overstate the smoothing error; look at the chart."
        }
    );
    o.push_str(&super::figure(
        "logged trip and its smoothing spline",
        CHART,
        &format!(
            "{}: the logged trace and the spline the cycle follows (as logged: its own time and speed), their difference against the tolerance, and the fit's acceleration beside the trace's differences.",
            study.name
        ),
    ));
    o
}

/// Write the chart into `dir` (nothing unless the cycle is a logged trip).
pub fn write(dir: &Path, study: &Study) -> crate::Result<()> {
    match logged(study) {
        Some((m, _, _)) => crate::chart::write(&crate::chart::motion_trace::trace(&study.name, m), dir, CHART),
        None => Ok(()),
    }
}
