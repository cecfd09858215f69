//! The worst wobble phase of a transverse span, exactly (docs/model.md
//! eqs. (51)–(52)): the drum winder's catenary and vertical rope (and the
//! friction hoist's vertical rope without its longitudinal field) are linear
//! in the sheave-end motion, like the friction-hoist catenary, so the
//! response to Σ_m A_m sin(mθ + φ_m) is Σ_m A_m (cos φ_m S_m + sin φ_m C_m)
//! with S_m, C_m the responses to sin(mθ) and cos(mθ) at 1 mm. The 2M
//! columns are integrated together as one state with one step-size control,
//! so they share one time grid and the cost grows by the columns, not by
//! another run; the envelope Σ_m A_m √(S_m² + C_m²) is followed on the
//! interpolants of every step as for the catenary ([`super::envelope`]).
//! A span coupled to a longitudinal field is not linear in the wobble and is
//! refused.

use super::driver::CycleModel;
use super::envelope::{ColumnModel, Envelope, UNIT, envelope_with, sorted, unit_columns};
use super::span_cycle::{ErrorScales, SpanDrive, SpanKind};
use crate::error::{Error, Result};
use crate::model::drive::Case;
use crate::model::excitation::{EndMotion, Excitation};
use crate::model::span::{FarEnd, Span};
use crate::study::Study;

/// The 2M forcing columns of one span.
struct SpanColumns<'a> {
    span: Span,
    /// The case's drive: its tensions, lengths and speeds (its own wobble
    /// sets the step limit; the columns carry the forcing).
    drive: SpanDrive<'a>,
    /// Column 2j: sin(m_j θ), column 2j + 1: cos(m_j θ), 1 mm each.
    columns: Vec<Excitation>,
    scales: ErrorScales,
}

impl ColumnModel for SpanColumns<'_> {
    fn column_count(&self) -> usize {
        self.columns.len()
    }

    fn block(&self) -> usize {
        self.span.dim()
    }

    fn column_ends(&self, k: usize, t: f64, out: &mut [EndMotion]) {
        let kin = self.drive.kinematics(k, t);
        for (o, c) in out.iter_mut().zip(&self.columns) {
            *o = c.at(t, &kin);
        }
    }

    fn column_midspan(&self, y: &[f64], e: f64) -> f64 {
        self.span.midspan(y, e)
    }

    fn column_midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        self.span.midspan_rate(y, ed)
    }
}

impl CycleModel for SpanColumns<'_> {
    fn dim(&self) -> usize {
        self.span.dim() * self.columns.len()
    }

    fn derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64]) {
        let n = self.span.dim();
        let mut op = self.drive.op(k, t);
        let kin = self.drive.kinematics(k, t);
        for ((c, yb), dyb) in self.columns.iter().zip(y.chunks_exact(n)).zip(dy.chunks_exact_mut(n)) {
            op.end = c.at(t, &kin);
            self.span.derivative(&op, yb, dyb);
        }
    }

    fn error_weights(&self, k: usize, t: f64, w: &mut [f64]) {
        // Every column has the same weights: compute the first block's
        // (f₁ at (k, t)) once and copy it.
        let n = self.span.dim();
        let (first, rest) = w.split_at_mut(n);
        self.scales.weights(&self.drive, k, t, first);
        for wb in rest.chunks_exact_mut(n) {
            wb.copy_from_slice(first);
        }
    }

    fn stage_jump(&self, k: usize, t: f64, y: &mut [f64]) {
        let (before, after) = (self.drive.kinematics(k - 1, t), self.drive.kinematics(k, t));
        for (c, yb) in self.columns.iter().zip(y.chunks_exact_mut(self.span.dim())) {
            let jump = c.at(t, &after).ed - c.at(t, &before).ed;
            self.span.apply_end_velocity_jump(yb, jump);
        }
    }
}

/// The worst-phase and study-phase maxima of `case` on the transverse span
/// `kind` over one cycle from rest, with `modes` sine modes (None: the
/// study's for that span): each order alone and all orders together at
/// their worst phases and at the study's, from one integration of the 2M
/// forcing columns. The `ranges` of the result are the span's: its largest
/// sheave-end tension (`max_rope_tension`), its sheave-end tension range
/// (`catenary_tension_range`) and its f₁ (`f1_range`; `f1_constant_speed`
/// at the ends of the constant-speed stage).
pub fn simulate_span_envelope(study: &Study, case: &Case, kind: SpanKind, modes: Option<usize>) -> Result<Envelope> {
    if study.vertical.longitudinal_modes > 0 {
        return Err(Error::Simulation {
            time_s: None,
            reason: format!(
                "the worst-phase envelope needs a span linear in the wobble: vertical.longitudinal_modes = {} couples the longitudinal field, whose strain is quadratic in the lateral slope (set it to 0, or judge the study's phases)",
                study.vertical.longitudinal_modes
            ),
        });
    }
    let sorted = sorted(case, &[])?;
    let drive = SpanDrive::new(study, case, kind);
    let span = match kind {
        SpanKind::Vertical => Span::new(
            modes.unwrap_or(study.vertical.modes),
            study.vertical.conveyance_end,
            study.damping_ratio,
        ),
        SpanKind::Catenary => Span::new(modes.unwrap_or(study.modes), FarEnd::Clamped, study.damping_ratio),
    };
    let columns = unit_columns(&sorted.orders, |o| study.excitation(o));
    let plain = super::span_cycle::Model::Plain(span);
    let scales = ErrorScales::new(study, &drive, &plain);
    let one = scales.tolerances(study, &plain, UNIT);
    let tol = super::dop853::Tolerances {
        rtol: one.rtol,
        atol: one.atol.repeat(columns.len()),
    };
    let (f1_range, tension_range) = super::span_cycle::ranges_of(study, &drive);
    let hmax = super::step_limit(drive.excitation.fastest_frequency_hz(&study.profile).max(f1_range.0));
    let super::span_cycle::Model::Plain(span) = plain else {
        unreachable!("built as a plain span above")
    };
    let model = SpanColumns {
        span,
        drive,
        columns,
        scales,
    };
    let (first, last) = study.profile.top_speed_phase();
    let (top_start, top_end) = (study.profile.stage(first).start, study.profile.stage(last).end);
    envelope_with(&model, study, &tol, hmax, sorted, false, |m| super::cycle::Ranges {
        max_rope_tension: tension_range.1,
        catenary_tension_range: tension_range,
        f1_constant_speed: (m.drive.f1(first, top_start), m.drive.f1(last, top_end)),
        f1_range,
    })
}
