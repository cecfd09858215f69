//! The measured sheave runout in a report (docs/model.md eq. (10b)): the
//! trace's harmonics, the fit's residual and TIR, and the chart of the
//! trace with its fit.

use crate::analysis::start_angle::StartAngleScan;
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
        // Refused with a trace (`criteria.phases`): one start angle among many.
        PhaseCriterion::Study => "The study-phase criterion judges the fitted phases at one start angle only.",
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

/// Stem of the start-angle chart.
pub const START_ANGLE_CHART: &str = "runout_start_angle";

/// The report's subsection on the start angle of a measured runout
/// (docs/model.md eq. (63b)): the worst trip over θ₀ at the governing
/// case, beside the fitted phases and the worst-phase bound.
pub fn start_angle_section(study: &Study, scan: &std::result::Result<StartAngleScan, String>) -> String {
    let mut o = String::from("\n### Start angle of the measured runout\n\n");
    match scan {
        Err(why) => {
            let _ = writeln!(o, "The start-angle scan failed: {}.", super::text(why));
        }
        Ok(s) => {
            let _ = writeln!(
                o,
                "The trace fixes the phases between its orders, not the sheave's angle θ₀ when a trip starts, which changes from trip to trip: order m starts at φ_m + m·θ₀ (docs/model.md eq. (63b)). At the load of the governing criterion's case ({} kg; that case: {}), all orders at the trace's own amplitudes and fitted phases, the measured runout's worst trip reaches **{:.2} mm** at θ₀ = {:.1}° (t = {:.2} s); the fitted phases as measured (θ₀ = 0) give {:.2} mm, and every order at its own worst phase — the bound of every start angle, in the form the worst-phase criterion judges, reached by no single trip unless one order governs — {:.2} mm (all at the trace's amplitudes). The study's verdict holds for {}; this scan is the measured sheave's own worst trip at that one load, against the threshold {} mm.",
                crate::output::num(s.payload_kg),
                super::text(&s.case),
                s.worst_mm,
                s.theta0_deg,
                s.time_s,
                s.fitted_phases_mm,
                s.any_phases_mm,
                crate::analysis::labels::phases_text(study),
                crate::output::num(study.amplitude_threshold * 1e3)
            );
            o.push_str(&super::figure(
                "largest midspan amplitude against the start angle",
                START_ANGLE_CHART,
                &format!(
                    "{}: the largest catenary midspan amplitude over the cycle against the sheave's angle θ₀ at the start of the trip ({} angles, and the exact worst), with the worst-phase bound.",
                    study.name,
                    crate::analysis::start_angle::GRID
                ),
            ));
        }
    }
    o
}

/// The start-angle chart into `dir`.
pub fn write_start_angle(dir: &Path, study: &Study, s: &StartAngleScan) -> crate::Result<()> {
    use crate::chart::{Figure, Marker, MarkerShape, Panel, RefLine, Series};
    let mut points = s.grid.clone();
    points.push((360.0, s.grid.first().map_or(0.0, |p| p.1)));
    let threshold = study.amplitude_threshold * 1e3;
    let figure = Figure {
        panels: vec![Panel {
            title: format!(
                "{}: worst trip over the start angle θ₀, the measured runout at {} kg",
                study.name,
                crate::output::num(s.payload_kg)
            ),
            x_label: "sheave angle at the start of the trip θ₀ [°]".into(),
            y_label: "largest midspan amplitude [mm]".into(),
            series: vec![Series {
                label: format!("the trace's phases shifted by m·θ₀, {} angles", s.grid.len()),
                points,
                color: 0,
                dashed: false,
            }],
            markers: vec![Marker {
                at: (s.theta0_deg, s.worst_mm),
                shape: MarkerShape::Circle,
                label: format!("worst trip: {:.2} mm at θ₀ = {:.1}°", s.worst_mm, s.theta0_deg),
            }],
            hlines: vec![
                RefLine {
                    at: s.any_phases_mm,
                    label: format!("every order at its worst phase (bound), {:.2} mm", s.any_phases_mm),
                },
                RefLine {
                    at: threshold,
                    label: format!("threshold {} mm", crate::output::num(threshold)),
                },
            ],
            ..Panel::default()
        }],
        width: crate::chart::figures::W,
        height: 520,
    };
    crate::chart::write(&figure, dir, START_ANGLE_CHART)
}
