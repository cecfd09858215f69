//! One hoisting cycle of one case: the friction-hoist catenary of
//! docs/model.md §6 driven by the kinematics, tension and sheave wobble of
//! the study through the one cycle driver ([`super::driver`]).

use super::dop853::{Stats, Tolerances};
use super::driver::{self, CycleModel, Midpoint};
use super::family::FamilyCache;
use super::lti::ConstantStage;
use super::stages;
use crate::error::Result;
use crate::model::catenary::Catenary;
pub use crate::model::drive::Case;
use crate::model::drive::Drive;
use crate::model::excitation::EndMotion;
use crate::study::Study;
use std::f64::consts::PI;

/// One row of the time history.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time [s].
    pub t: f64,
    /// Midspan displacement y(L_c/2) [m].
    pub midspan: f64,
    /// Sheave-end excitation e [m].
    pub excitation: f64,
    /// Hoisting speed v_h [m/s].
    pub speed: f64,
    /// Quasistatic rope tension at the head sheave, docs/model.md eq. (6) [N].
    pub rope_tension: f64,
    /// Catenary tension used by the model (tension law) [N].
    pub catenary_tension: f64,
}

/// What one cycle produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CycleResult {
    /// max_t |y(L_c/2, t)| [m].
    pub max_abs_midspan: f64,
    /// Time of that maximum [s].
    pub time_of_max: f64,
    /// Maximum quasistatic rope tension at the head sheave, docs/model.md eq. (6) [N].
    pub max_rope_tension: f64,
    /// Minimum and maximum catenary tension over the cycle [N].
    pub catenary_tension_range: (f64, f64),
    /// Catenary f₁ (moving string, eq. (21); eq. (66) with the bending
    /// stiffness) at the start and end of the constant-speed stage [Hz].
    pub f1_constant_speed: (f64, f64),
    /// Lowest and highest catenary f₁ over the cycle [Hz].
    pub f1_range: (f64, f64),
    /// Integrator statistics summed over the stages.
    pub stats: Stats,
    /// Time history at the study's output interval (empty unless asked for).
    pub history: Vec<Sample>,
}

/// The catenary of one case as a [`CycleModel`].
struct CatenaryCycle<'a> {
    cat: Catenary,
    drive: Drive<'a>,
    families: Option<&'a FamilyCache>,
}

impl CycleModel for CatenaryCycle<'_> {
    fn dim(&self) -> usize {
        self.cat.dim()
    }

    fn derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64]) {
        self.cat.derivative(&self.drive.op(k, t), y, dy);
    }

    fn stage_jump(&self, k: usize, t: f64, y: &mut [f64]) {
        driver::midpoint_stage_jump(self, k, t, y);
    }

    fn exact_stage(&self, k: usize, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        stages::constant_stage_of(
            &self.drive,
            &self.cat,
            std::slice::from_ref(self.drive.excitation()),
            k,
            (t1, t2),
            dt_max,
        )
    }

    fn sheave_angle(&self, k: usize, t: f64) -> f64 {
        self.drive.excitation().angle(t, &self.drive.kinematics(k, t)).0
    }

    fn varying_stage(&self, k: usize, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        stages::varying_stage_of(
            &self.drive,
            self.families,
            &self.cat,
            std::slice::from_ref(self.drive.excitation()),
            k,
            (t1, t2),
            dt_max,
        )
    }

    fn exact_jerk_signals(&self) -> usize {
        1
    }

    fn exact_derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64], jerks: &mut [f64]) {
        let (mut op, kin) = self.drive.op_without_end(k, t);
        let (end, eddd) = self.drive.excitation().at_with_jerk(t, &kin);
        op.end = end;
        self.cat.derivative(&op, y, dy);
        jerks[0] = self.cat.midspan_jerk(&op, self.drive.c2_rate_at(k, t), y, dy, eddd);
    }
}

impl Midpoint for CatenaryCycle<'_> {
    type Sample = Sample;

    fn end(&self, k: usize, t: f64) -> EndMotion {
        self.drive.end(k, t)
    }

    fn midspan(&self, y: &[f64], e: f64) -> f64 {
        self.cat.midspan(y, e)
    }

    fn midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        self.cat.midspan_rate(y, ed)
    }

    fn apply_end_velocity_jump(&self, y: &mut [f64], jump: f64) {
        self.cat.apply_end_velocity_jump(y, jump);
    }

    fn sample(&self, k: usize, t: f64, _y: &[f64], midspan: f64) -> Sample {
        let d = &self.drive;
        let kin = d.kinematics(k, t);
        Sample {
            t,
            midspan,
            excitation: d.end(k, t).e,
            speed: kin.v,
            rope_tension: d.inputs().ropes.top_tension(d.payload, &kin),
            catenary_tension: d.catenary_tension(k, t),
        }
    }
}

/// The tensions and frequencies of a case over the cycle, at the stage ends
/// (tension is linear in the travel within a stage, so its extremes lie
/// there).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Ranges {
    /// Maximum quasistatic rope tension at the head sheave, docs/model.md eq. (6) [N].
    pub max_rope_tension: f64,
    /// Minimum and maximum catenary tension [N].
    pub catenary_tension_range: (f64, f64),
    /// Catenary f₁ at the start and end of the constant-speed stage (a
    /// logged trip's phase at top speed) [Hz].
    pub f1_constant_speed: (f64, f64),
    /// Lowest and highest catenary f₁ [Hz].
    pub f1_range: (f64, f64),
}

/// The [`Ranges`] of the case `drive` drives.
pub fn ranges(study: &Study, drive: &Drive) -> Ranges {
    let mut tc_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut f1_range = (f64::INFINITY, f64::NEG_INFINITY);
    for (k, s) in study.profile.stages().iter().enumerate() {
        for t in [s.start, s.end] {
            let tc = drive.catenary_tension(k, t);
            tc_range = (tc_range.0.min(tc), tc_range.1.max(tc));
            let f1 = drive.f1(k, t);
            f1_range = (f1_range.0.min(f1), f1_range.1.max(f1));
        }
    }
    Ranges {
        // The simulated rope's share (1 for the mean rope, exactly).
        max_rope_tension: study.ropes.tension_factor * study.ropes.max_top_tension(&study.profile, drive.payload),
        catenary_tension_range: tc_range,
        f1_constant_speed: f1_at_top_speed(study, drive),
        f1_range,
    }
}

/// Catenary f₁ at the start and end of the constant-speed stage (a
/// logged trip's phase at top speed) [Hz].
pub(crate) fn f1_at_top_speed(study: &Study, drive: &Drive) -> (f64, f64) {
    let (first, last) = study.profile.top_speed_phase();
    let (start, end) = (study.profile.stage(first).start, study.profile.stage(last).end);
    (drive.f1(first, start), drive.f1(last, end))
}

/// Tolerances in the energy norm for `blocks` copies of a catenary state of
/// dimension `n` (docs/model.md §9): modal displacements q_m to atol [m]
/// (default rtol × `amp`), modal velocities q̇_m to atol·ω_m (ω_m = m ω₁),
/// i.e. every mode's error is measured as a displacement amplitude.
pub(crate) fn tolerances(study: &Study, drive: &Drive, n: usize, amp: f64, blocks: usize) -> Tolerances {
    let atol_q = study.solver.atol.unwrap_or(study.solver.rtol * amp);
    let omega1 = 2.0 * PI * drive.f1(0, 0.0);
    let mut atol = vec![atol_q; n];
    for (m, a) in atol[n / 2..].iter_mut().enumerate() {
        *a *= omega1 * (m + 1) as f64;
    }
    Tolerances {
        rtol: study.solver.rtol,
        atol: atol.repeat(blocks),
    }
}

/// Run one hoisting cycle of `case` from rest.
pub fn simulate_cycle(study: &Study, case: &Case, record_history: bool) -> Result<CycleResult> {
    simulate_cycle_shared(study, case, record_history, None)
}

/// [`simulate_cycle`] with the Magnus stages `families` shares among the
/// loads of an uncertainty-band case (docs/model.md eq. (33f)), where it
/// serves this case.
pub fn simulate_cycle_shared(
    study: &Study,
    case: &Case,
    record_history: bool,
    families: Option<&FamilyCache>,
) -> Result<CycleResult> {
    let inputs = study.catenary_inputs();
    let drive = Drive::new(inputs, case);
    let cat = inputs.catenary();
    let n = cat.dim();

    let amp = drive.excitation().total_amplitude().max(1e-6);
    let tol = tolerances(study, &drive, n, amp, 1);
    let hmax = super::step_limit(drive.reference_frequency());

    let model = CatenaryCycle { cat, drive, families };
    let run = driver::track(&model, study, &tol, hmax, record_history)?;
    let r = ranges(study, &model.drive);
    Ok(CycleResult {
        max_abs_midspan: run.max_abs_midspan,
        time_of_max: run.time_of_max,
        max_rope_tension: r.max_rope_tension,
        catenary_tension_range: r.catenary_tension_range,
        f1_constant_speed: r.f1_constant_speed,
        f1_range: r.f1_range,
        stats: run.stats,
        history: run.history,
    })
}
