//! One hoisting cycle of one case: the friction-hoist catenary of
//! docs/model.md §6 driven by the kinematics, tension and sheave wobble of
//! the study through the one cycle driver ([`super::driver`]).

use super::dop853::{Stats, Tolerances};
use super::driver::{self, CycleModel, Midpoint};
use super::lti::ConstantStage;
use crate::error::Result;
use crate::model::catenary::{Catenary, OperatingPoint, moving_string_frequency};
use crate::model::excitation::{EndMotion, Excitation, Order};
use crate::model::motion::Kinematics;
use crate::study::Study;
use std::f64::consts::PI;

/// Largest relative change of T_c over the constant-speed stage that is
/// solved interval by interval at frozen tensions (see
/// `Drive::constant_stage`); beyond it the stage is time-stepped.
pub const MAX_DRIFT: f64 = 0.1;

/// One simulated case: a payload and the wobble orders applied together.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Payload M_l [kg].
    pub payload: f64,
    /// Orders applied simultaneously, e(t) = Σ A_m sin(mθ).
    pub orders: Vec<Order>,
}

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
    /// Catenary f₁ (moving string) at the start and end of the
    /// constant-speed stage [Hz].
    pub f1_constant_speed: (f64, f64),
    /// Lowest and highest catenary f₁ over the cycle [Hz].
    pub f1_range: (f64, f64),
    /// Integrator statistics summed over the stages.
    pub stats: Stats,
    /// Time history at the study's output interval (empty unless asked for).
    pub history: Vec<Sample>,
}

/// The hoist as seen by the catenary at time t of stage k.
pub struct Drive<'a> {
    study: &'a Study,
    /// Payload M_l of the case [kg].
    pub payload: f64,
    excitation: Excitation,
    /// Sign of the rope speed along x (pulley → sheave): −1 lifting, +1 lowering.
    v_sign: f64,
    /// dc²/dt over the constant-speed stage [m²/s³] (c² is linear in the
    /// travel there; 0 without the stage).
    c2_rate: f64,
}

impl<'a> Drive<'a> {
    /// The drive of one case.
    pub fn new(study: &'a Study, case: &Case) -> Self {
        let mut drive = Drive {
            study,
            payload: case.payload,
            excitation: study.excitation(case.orders.clone()),
            v_sign: -study.ropes.direction.sign(),
            c2_rate: 0.0,
        };
        let b = study.profile.boundaries();
        if b[2] > b[1] {
            drive.c2_rate = (drive.op_without_end(1, b[2]).0.c2 - drive.op_without_end(1, b[1]).0.c2) / (b[2] - b[1]);
        }
        drive
    }

    /// The kinematics at (k, t).
    pub fn kinematics(&self, k: usize, t: f64) -> Kinematics {
        self.study.profile.in_stage(k, t)
    }

    /// Catenary tension T_c [N] at (k, t).
    pub fn catenary_tension(&self, k: usize, t: f64) -> f64 {
        self.study
            .ropes
            .catenary_tension(self.study.tension_law, self.payload, &self.kinematics(k, t))
    }

    /// Sheave-end motion at (k, t).
    pub fn end(&self, k: usize, t: f64) -> EndMotion {
        self.excitation.at(t, &self.kinematics(k, t))
    }

    /// Operating point of the catenary ODE at (k, t).
    pub fn op(&self, k: usize, t: f64) -> OperatingPoint {
        let (mut op, kin) = self.op_without_end(k, t);
        // 3. sheave-end forcing
        op.end = self.excitation.at(t, &kin);
        op
    }

    /// The operating point at (k, t) without the sheave-end motion, and the
    /// kinematics it came from.
    pub fn op_without_end(&self, k: usize, t: f64) -> (OperatingPoint, Kinematics) {
        // 1. kinematics at t
        let kin = self.kinematics(k, t);
        // 2. tension (docs/model.md eqs. (8a)–(8c))
        let tc = self
            .study
            .ropes
            .catenary_tension(self.study.tension_law, self.payload, &kin);
        let op = OperatingPoint {
            c2: tc / self.study.ropes.rho,
            v: self.v_sign * kin.v,
            ax: self.v_sign * kin.a,
            end: EndMotion::default(),
        };
        (op, kin)
    }

    /// The sheave wobble of the case.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }

    /// The exact propagator of the constant-speed stage [t1, t2], when V,
    /// the sheave angle rate and A_x = 0 are constant: with a constant
    /// catenary tension the stage is linear time-invariant (eq. (33)); a
    /// tension that drifts with the travel (a tail off balance, by a
    /// relative `r` ≤ [`MAX_DRIFT`] over the stage) is solved interval by
    /// interval at each interval's midpoint tension (eq. (33c)). None:
    /// time-step the stage.
    pub fn constant_stage(&self, cat: &Catenary, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        self.constant_stage_of(cat, std::slice::from_ref(&self.excitation), t1, t2, dt_max)
    }

    /// [`Drive::constant_stage`] for one block per excitation of `excs`
    /// (the forcing columns of the worst-phase envelope).
    pub fn constant_stage_of(
        &self,
        cat: &Catenary,
        excs: &[Excitation],
        t1: f64,
        t2: f64,
        dt_max: f64,
    ) -> Option<ConstantStage> {
        let (a, b) = (self.op(1, t1), self.op(1, t2));
        if a.ax != 0.0 || (a.v - b.v).abs() > 1e-12 * a.v.abs().max(1.0) {
            return None;
        }
        let omega = self.excitation.angle(t1, &self.kinematics(1, t1)).1;
        let omega2 = self.excitation.angle(t2, &self.kinematics(1, t2)).1;
        if (omega - omega2).abs() > 1e-12 * omega.abs().max(1.0) {
            return None;
        }
        let drift = (a.c2 - b.c2).abs() / a.c2;
        if drift > MAX_DRIFT {
            return None;
        }
        let mid = self.op(1, 0.5 * (t1 + t2));
        if drift <= 1e-12 {
            ConstantStage::blocks(cat, &mid, excs, omega, t1, t2, dt_max)
        } else {
            ConstantStage::drifting(
                cat,
                &mid,
                |t| self.op(1, t).c2,
                self.c2_rate,
                excs,
                omega,
                (t1, t2),
                dt_max,
            )
        }
    }

    /// The propagator of the accelerating or decelerating stage `k` over
    /// [t1, t2] (eq. (33e)) for one block per excitation of `excs`; None
    /// when its propagators cannot be interpolated.
    pub fn varying_stage_of(
        &self,
        cat: &Catenary,
        excs: &[Excitation],
        k: usize,
        (t1, t2): (f64, f64),
        dt_max: f64,
    ) -> Option<ConstantStage> {
        if let Some(stage) = super::family::stage(self, cat, excs, k, (t1, t2), dt_max) {
            return Some(stage);
        }
        ConstantStage::varying(
            cat,
            excs,
            (t1, t2),
            dt_max,
            |t| self.op_without_end(k, t).0,
            |t| self.sheave_rates(k, t),
        )
    }

    /// The sheave angle's rate θ̇ [rad/s] and acceleration θ̈ [rad/s²] at (k, t).
    pub fn sheave_rates(&self, k: usize, t: f64) -> (f64, f64) {
        let (_, thd, thdd) = self.excitation.angle(t, &self.kinematics(k, t));
        (thd, thdd)
    }

    /// The study of the drive.
    pub fn study(&self) -> &Study {
        self.study
    }

    /// dc²/dt at (k, t) [m²/s³]: the constant-speed stage's rate in stage
    /// 1, else by a central difference over ±10 ms (c² is quadratic in t
    /// within a stage, so the difference is exact but for rounding).
    pub fn c2_rate_at(&self, k: usize, t: f64) -> f64 {
        if k == 1 {
            return self.c2_rate;
        }
        let d = 1e-2;
        (self.op_without_end(k, t + d).0.c2 - self.op_without_end(k, t - d).0.c2) / (2.0 * d)
    }

    /// Catenary f₁ (moving-string formula) at (k, t) [Hz].
    pub fn f1(&self, k: usize, t: f64) -> f64 {
        let op = self.op(k, t);
        moving_string_frequency(1, op.c2, op.v, self.study.catenary_length)
    }

    /// The highest frequency the solution must resolve [Hz]: the catenary
    /// f₁ or the fastest excitation over the cycle.
    pub fn reference_frequency(&self) -> f64 {
        let b = self.study.profile.boundaries();
        let mut f = self.excitation.fastest_frequency_hz(&self.study.profile);
        for k in 0..3 {
            for t in [b[k], 0.5 * (b[k] + b[k + 1]), b[k + 1]] {
                f = f.max(self.f1(k, t));
            }
        }
        f
    }
}

/// The catenary of one case as a [`CycleModel`].
struct CatenaryCycle<'a> {
    cat: Catenary,
    drive: Drive<'a>,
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

    fn exact_stage(&self, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        self.drive.constant_stage(&self.cat, t1, t2, dt_max)
    }

    fn sheave_angle(&self, k: usize, t: f64) -> f64 {
        self.drive.excitation.angle(t, &self.drive.kinematics(k, t)).0
    }

    fn varying_stage(&self, k: usize, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        self.drive.varying_stage_of(
            &self.cat,
            std::slice::from_ref(&self.drive.excitation),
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
        let (end, eddd) = self.drive.excitation.at_with_jerk(t, &kin);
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
            rope_tension: d.study.ropes.top_tension(d.payload, &kin),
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
    /// Catenary f₁ at the start and end of the constant-speed stage [Hz].
    pub f1_constant_speed: (f64, f64),
    /// Lowest and highest catenary f₁ [Hz].
    pub f1_range: (f64, f64),
}

/// The [`Ranges`] of the case `drive` drives.
pub fn ranges(study: &Study, drive: &Drive) -> Ranges {
    let b = study.profile.boundaries();
    let mut tc_range = (f64::INFINITY, f64::NEG_INFINITY);
    let mut f1_range = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..3 {
        for t in [b[k], b[k + 1]] {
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
        f1_constant_speed: (drive.f1(1, b[1]), drive.f1(1, b[2])),
        f1_range,
    }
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
    let drive = Drive::new(study, case);
    let cat = Catenary::new(study.modes, study.catenary_length, study.damping_ratio);
    let n = cat.dim();

    let amp = drive.excitation.total_amplitude().max(1e-6);
    let tol = tolerances(study, &drive, n, amp, 1);
    let hmax = 0.1 / drive.reference_frequency();

    let model = CatenaryCycle { cat, drive };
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
