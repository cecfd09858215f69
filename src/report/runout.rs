//! The measured sheave runout in a report (docs/model.md eq. (10b)): the
//! trace's harmonics, the fit's residual and TIR, and the chart of the
//! trace with its fit.

use crate::study::{PhaseCriterion, Study};
use std::fmt::Write as _;
use std::path::Path;

/// Stem of the chart.
pub const CHART: &str = "runout_trace";

/// The subsection of the inputs (empty when the study gives amplitudes).
pub fn section(study: &Study) -> String {
    let Some(f) = &study.runout else {
        return String::new();
    };
    let mut o = String::new();
    let judged = match study.phase_criterion {
        PhaseCriterion::Worst => {
            "The worst-phase criterion judges these amplitudes at any phases, which bounds every angle the sheave may have when a trip starts (the trace fixes the phases between the orders, not that angle)."
        }
        PhaseCriterion::Study => {
            "The study-phase criterion judges the fitted phases with the trace's zero angle at the start of the trip; the sheave's angle at the start changes from trip to trip, so this is one trip among many (the worst-phase criterion bounds them all)."
        }
    };
    let _ = writeln!(
        o,
        "\n### Measured sheave runout\n\nThe wobble is the least-squares fit of orders 1…{} to the measured axial runout trace `{}` ({} points over the revolution, SHA-256 `{}`): r(θ) ≈ r₀ + Σ B_m sin(mθ + φ_m) (docs/model.md eq. (10b)). Mean r₀ = {:.4} mm (the gauge's zero; it does not excite the rope); residual RMS {:.4} mm, largest {:.4} mm; total indicated runout (peak-to-peak) of the trace {:.4} mm, of the fit {:.4} mm. {}\n\n| order m | B_m [mm] | φ_m [°] |\n|---:|---:|---:|",
        f.harmonics.len(),
        super::text(
            &f.path
                .file_name()
                .map_or(String::new(), |n| n.to_string_lossy().into_owned())
        ),
        f.points,
        f.sha256,
        f.mean_m * 1e3,
        f.residual_rms_m * 1e3,
        f.residual_max_m * 1e3,
        f.trace_tir_m * 1e3,
        f.fit_tir_m * 1e3,
        judged
    );
    for h in &f.harmonics {
        let _ = writeln!(
            o,
            "| {} | {:.4} | {:.2} |",
            h.order,
            h.amplitude_m * 1e3,
            h.phase_rad.to_degrees()
        );
    }
    o.push_str(&super::figure(
        "measured runout trace and its fit",
        CHART,
        &format!(
            "{}: the measured axial runout over one revolution and the fit of its orders 1…{}.",
            study.name,
            f.harmonics.len()
        ),
    ));
    o
}

/// Write the chart into `dir` (nothing when the study gives amplitudes).
pub fn write(dir: &Path, study: &Study) -> crate::Result<()> {
    match &study.runout {
        Some(f) => crate::chart::write(&crate::chart::runout::trace(&study.name, f), dir, CHART),
        None => Ok(()),
    }
}
