//! The amplitude–frequency curve (P16 Fig. 19b): maximum midspan amplitude
//! against the excitation angular frequency at the constant-speed operating
//! point of one load, from the time-domain model (excitation held at a
//! fixed frequency for the constant-speed dwell, from rest, with the
//! bending stiffness and the stiffness-proportional damping where given)
//! and from the steady-state closed form of the string, docs/model.md
//! eq. (36), on the same axes.

use super::{Progress, map_cases};
use crate::model::catenary::Catenary;
use crate::model::drive::{Case, Drive};
use crate::solve::Stats;
use crate::solve::harmonic::{Harmonic, max_midspan};
use crate::study::Study;

/// One point of the curve.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrequencyPoint {
    /// Excitation angular frequency ω [rad/s], held over the window.
    pub frequency_rad_per_s: f64,
    /// max |y(L/2)| over the window, time domain [mm]; None if it failed.
    pub time_domain_mm: Option<f64>,
    /// Undamped steady-state |Y(L/2)| of the continuous string, without the
    /// bending stiffness (docs/model.md §12d) [mm].
    pub closed_form_mm: f64,
}

/// How the time-domain curve is measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// Hold time from rest [s].
    pub dwell: f64,
    /// Maximum taken over [start, dwell] [s].
    pub start: f64,
    /// Modal damping ratio used.
    pub damping_ratio: f64,
}

/// The constant-speed operating point of a payload: c² and the signed V.
pub fn operating_point(study: &Study, load: f64) -> (f64, f64) {
    let drive = Drive::new(
        study.catenary_inputs(),
        &Case {
            payload: load,
            orders: vec![],
        },
    );
    let k = study.profile.top_speed_stage();
    let op = drive.op(k, study.profile.stage(k).start);
    (op.c2, op.v)
}

/// The window that matches the hoisting cycle: from rest, over the
/// constant-speed stage, with the study's damping.
pub fn cycle_window(study: &Study) -> Window {
    Window {
        dwell: study.profile.durations()[1].max(1.0),
        start: 0.0,
        damping_ratio: study.damping_ratio,
    }
}

/// The curve at `load` for amplitude `amplitude` [m] at `omegas` [rad/s].
pub fn curve(
    study: &Study,
    load: f64,
    amplitude: f64,
    omegas: &[f64],
    window: Window,
    parallel: bool,
    progress: &dyn Progress,
) -> Vec<FrequencyPoint> {
    let (c2, v) = operating_point(study, load);
    let cat = Catenary::new(study.modes, study.catenary_length, window.damping_ratio)
        .with_high_orders(study.high_order_terms());
    progress.start(omegas.len() as u64, "amplitude–frequency");
    let out = map_cases(omegas, parallel, progress, |&omega| {
        let h = Harmonic {
            c2,
            v,
            amplitude,
            omega,
        };
        let mut y = vec![0.0; cat.dim()];
        let mut stats = Stats::default();
        let td = (|| {
            if window.start > 0.0 {
                max_midspan(&cat, &h, &mut y, 0.0, window.start, study.solver.rtol, &mut stats)?;
            }
            max_midspan(
                &cat,
                &h,
                &mut y,
                window.start,
                window.dwell,
                study.solver.rtol,
                &mut stats,
            )
        })();
        FrequencyPoint {
            frequency_rad_per_s: omega,
            time_domain_mm: td.ok().map(|m| m * 1e3),
            closed_form_mm: h.steady_midspan(study.catenary_length) * 1e3,
        }
    });
    progress.finish();
    out
}

/// The study's frequency grid [rad/s].
pub fn grid(study: &Study) -> Vec<f64> {
    let (a, b) = study.sweep.frequency_range;
    crate::grid::linspace(a, b, study.sweep.frequency_points)
}
