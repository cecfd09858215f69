//! One hoisting cycle of any model, stage by stage (docs/model.md §9): the
//! one driver behind the friction-hoist catenary ([`super::cycle`]) and the
//! span models ([`super::span_cycle`]).
//!
//! Every stage starts a fresh adaptive integration (the forcing or its
//! derivatives are discontinuous at the stage boundaries); with the papers'
//! phase law the interior velocity is kept continuous across the jump of ė
//! (eq. (22)); a steady stage the model can solve exactly (eq. (33)) is
//! propagated instead of stepped, and so is a stage of constant
//! acceleration with the Magnus option (eq. (33e)); a stage with a jerk is
//! always stepped. The
//! maximum |w(½, t)| is taken over the quintic Hermite interpolant of every
//! accepted step (eq. (33b)) — the septic of every exact interval when the
//! model gives the midpoint's jerks (eq. (33d)) — and the history is
//! sampled from it.

use super::dop853::{Dop853, Stats, StepObserver, Tolerances};
use super::hermite::midspan_interpolant;
use super::lti::ConstantStage;
use crate::error::{Error, Result};
use crate::model::excitation::{EndMotion, PhaseLaw};
use crate::study::Study;

/// What the driver needs of a model in a hoisting cycle. Stage `k` (an
/// index into the study's profile) selects the kinematic formula, so a
/// boundary is approached from the stage being integrated.
pub trait CycleModel {
    /// State dimension.
    fn dim(&self) -> usize;
    /// dy/dt at (k, t); no allocation (the hot path).
    fn derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64]);
    /// At the start `t` of stage `k` with the papers' phase law, keep the
    /// interior velocities continuous across the jump of ė (eq. (22)).
    fn stage_jump(&self, k: usize, t: f64, y: &mut [f64]);
    /// The exact propagator of the steady stage `k` (constant speed, or
    /// standing) over [t1, t2] sampled at most `dt_max` apart, if the model
    /// has one there (eqs. (33), (33c)).
    fn exact_stage(&self, _k: usize, _t1: f64, _t2: f64, _dt_max: f64) -> Option<ConstantStage> {
        None
    }
    /// The propagator of the accelerating or decelerating stage `k` over
    /// [t1, t2] sampled at most `dt_max` apart, interval by interval
    /// (eq. (33e)), if the model has one.
    fn varying_stage(&self, _k: usize, _t1: f64, _t2: f64, _dt_max: f64) -> Option<ConstantStage> {
        None
    }
    /// The number of midpoint signals whose jerks
    /// [`CycleModel::exact_derivative`] gives in a propagated stage (0:
    /// none; the stage is then sampled twice as finely and interpolated by
    /// quintics).
    fn exact_jerk_signals(&self) -> usize {
        0
    }
    /// dy/dt at (k, t) of a propagated stage, and the jerks y⃛(½) [m/s³] of
    /// the midpoint signals (one per block) into `jerks` (eq. (33d)).
    fn exact_derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64], _jerks: &mut [f64]) {
        self.derivative(k, t, y, dy);
    }
    /// The sheave angle θ at (k, t) (for the exact stage) [rad].
    fn sheave_angle(&self, _k: usize, _t: f64) -> f64 {
        0.0
    }
    /// Factors w_i (given as 1) of the absolute tolerances at (k, t), for a
    /// model whose modal frequencies change along the cycle (the rates'
    /// tolerances follow ω_i(t), docs/model.md §9).
    fn error_weights(&self, _k: usize, _t: f64, _w: &mut [f64]) {}
}

/// One accepted step (or exact interval): the states y and their
/// derivatives f = dy/dt at both ends, and in an exact interval the jerks
/// of the model's midpoint signals at both ends (for septic interpolants).
#[derive(Debug, Clone, Copy)]
pub struct Step<'a> {
    /// Start time t₀ [s].
    pub t0: f64,
    /// State y at t₀.
    pub y0: &'a [f64],
    /// Derivative f = dy/dt at t₀.
    pub f0: &'a [f64],
    /// End time t₁ [s].
    pub t1: f64,
    /// State y at t₁.
    pub y1: &'a [f64],
    /// Derivative f = dy/dt at t₁.
    pub f1: &'a [f64],
    /// The jerks y⃛(½) [m/s³] of the midpoint signals at t₀ and t₁ (one per signal), in an exact
    /// interval of a model that gives them (eq. (33d)); None for an integrator step.
    pub jerks: Option<(&'a [f64], &'a [f64])>,
}

/// Follows the state of a model through a cycle.
pub trait Observer<M: CycleModel> {
    /// The initial state at t = 0.
    fn begin(&mut self, model: &M, y0: &[f64]);
    /// Stage `k` starts.
    fn stage(&mut self, k: usize);
    /// One accepted step (or exact interval).
    fn accepted(&mut self, model: &M, step: &Step);
}

/// A model with one midpoint signal, followed by [`track`].
pub trait Midpoint: CycleModel {
    /// One row of the time history.
    type Sample;
    /// The sheave-end motion e, ė, ë at (k, t).
    fn end(&self, k: usize, t: f64) -> EndMotion;
    /// Midpoint displacement w(½) [m].
    fn midspan(&self, y: &[f64], e: f64) -> f64;
    /// ∂w(½)/∂t [m/s].
    fn midspan_rate(&self, y: &[f64], ed: f64) -> f64;
    /// Keep the interior velocity continuous when ė jumps by `jump`.
    fn apply_end_velocity_jump(&self, y: &mut [f64], jump: f64);
    /// The history row at (k, t) with the midpoint `midspan` and the state
    /// of the nearer step end.
    fn sample(&self, k: usize, t: f64, y: &[f64], midspan: f64) -> Self::Sample;
}

/// What a cycle produced, for a [`Midpoint`] model.
pub struct Driven<S> {
    /// max_t |w(½, t)| [m] and its time [s].
    pub max_abs_midspan: f64,
    /// The time t of that maximum [s].
    pub time_of_max: f64,
    /// Integrator statistics summed over the stages.
    pub stats: Stats,
    /// The history at the study's output interval (empty unless asked for).
    pub history: Vec<S>,
}

/// Follows the midpoint through every accepted step.
struct Tracker<S> {
    stage: usize,
    max_abs: f64,
    time_of_max: f64,
    dt_out: Option<f64>,
    next_sample: usize,
    history: Vec<S>,
    /// The end motion at the previous step's end (the next step's start).
    last_end: Option<(f64, EndMotion)>,
}

impl<M: Midpoint> Observer<M> for Tracker<M::Sample> {
    fn begin(&mut self, m: &M, y0: &[f64]) {
        if self.dt_out.is_some() {
            let s = m.sample(0, 0.0, y0, m.midspan(y0, m.end(0, 0.0).e));
            self.history.push(s);
        }
    }

    fn stage(&mut self, k: usize) {
        self.stage = k;
        self.last_end = None;
    }

    fn accepted(&mut self, m: &M, step: &Step) {
        let Step { t0, y0, t1, y1, .. } = *step;
        let e0 = match self.last_end {
            Some((t, e)) if t == t0 => e,
            _ => m.end(self.stage, t0),
        };
        let e1 = m.end(self.stage, t1);
        self.last_end = Some((t1, e1));
        let p = midspan_interpolant(
            t0,
            (y0, step.f0),
            &e0,
            t1,
            (y1, step.f1),
            &e1,
            step.jerks.map(|(a, b)| {
                debug_assert!(a.len() == 1, "a Midpoint model has one midpoint signal");
                (a[0], b[0])
            }),
            |y, e| m.midspan(y, e),
            |y, ed| m.midspan_rate(y, ed),
        );
        if let Some((v, t)) = p.max_abs_above(self.max_abs) {
            self.max_abs = v;
            self.time_of_max = t;
        }
        if let Some(dt) = self.dt_out {
            loop {
                let ts = self.next_sample as f64 * dt;
                if ts > t1 + 1e-9 * dt {
                    break;
                }
                // The state at ts is not at hand: quantities other than the
                // midpoint use the nearer step end.
                let y = if ts - t0 < t1 - ts { y0 } else { y1 };
                let s = m.sample(self.stage, ts, y, p.at(ts));
                self.history.push(s);
                self.next_sample += 1;
            }
        }
    }
}

/// The velocity-jump correction of a [`Midpoint`] model: ė from the two
/// stages' formulas at t.
pub fn midpoint_stage_jump<M: Midpoint>(m: &M, k: usize, t: f64, y: &mut [f64]) {
    let jump = m.end(k, t).ed - m.end(k - 1, t).ed;
    m.apply_end_velocity_jump(y, jump);
}

/// Run one cycle of a [`Midpoint`] model from rest: the maximum |w(½, t)|
/// on the Hermite interpolant of every step, and the history.
pub fn track<M: Midpoint>(
    model: &M,
    study: &Study,
    tol: &Tolerances,
    hmax: f64,
    record_history: bool,
) -> Result<Driven<M::Sample>> {
    let mut tracker = Tracker {
        stage: 0,
        max_abs: 0.0,
        time_of_max: 0.0,
        dt_out: record_history.then_some(study.solver.output_interval),
        next_sample: 1,
        history: Vec::new(),
        last_end: None,
    };
    let stats = drive(model, study, tol, hmax, &mut tracker)?;
    if !tracker.max_abs.is_finite() {
        return Err(Error::Simulation {
            time_s: Some(tracker.time_of_max),
            reason: "non-finite midspan displacement".into(),
        });
    }
    Ok(Driven {
        max_abs_midspan: tracker.max_abs,
        time_of_max: tracker.time_of_max,
        stats,
        history: tracker.history,
    })
}

/// Adapts an [`Observer`] to the integrator's step callback.
struct Steps<'a, M: CycleModel, O: Observer<M>> {
    model: &'a M,
    observer: &'a mut O,
}

impl<M: CycleModel, O: Observer<M>> StepObserver for Steps<'_, M, O> {
    fn accepted(&mut self, t0: f64, y0: &[f64], f0: &[f64], t1: f64, y1: &[f64], f1: &[f64]) {
        let step = Step {
            t0,
            y0,
            f0,
            t1,
            y1,
            f1,
            jerks: None,
        };
        self.observer.accepted(self.model, &step);
    }
}

/// Advance `y` over stage `k` by the propagator `exact` (eqs. (33)–(33e)),
/// showing `observer` every interval with the derivatives (and, for
/// `signals` > 0, the midpoint jerks) at its ends.
fn propagate<M: CycleModel, O: Observer<M>>(
    model: &M,
    k: usize,
    exact: &ConstantStage,
    signals: usize,
    y: &mut [f64],
    observer: &mut O,
    stats: &mut Stats,
) {
    let n = model.dim();
    // The derivatives (and jerks) at the interval ends, for the observer's
    // interpolants (the end of one interval is the start of the next).
    let (mut f0, mut f1) = (vec![0.0; n], vec![0.0; n]);
    let (mut j0, mut j1) = (vec![0.0; signals], vec![0.0; signals]);
    let mut f0_at = None;
    let mut calls = 0u64;
    exact.propagate(
        y,
        |t| model.sheave_angle(k, t),
        |t0, y0, t1, y1| {
            if f0_at != Some(t0) {
                model.exact_derivative(k, t0, y0, &mut f0, &mut j0);
                calls += 1;
            }
            model.exact_derivative(k, t1, y1, &mut f1, &mut j1);
            calls += 1;
            let step = Step {
                t0,
                y0,
                f0: &f0,
                t1,
                y1,
                f1: &f1,
                jerks: (signals > 0).then_some((&j0[..], &j1[..])),
            };
            observer.accepted(model, &step);
            std::mem::swap(&mut f0, &mut f1);
            std::mem::swap(&mut j0, &mut j1);
            f0_at = Some(t1);
        },
    );
    stats.exact_intervals += exact.intervals as u64;
    stats.rhs_calls += calls;
}

/// Run one cycle of `model` from rest with the study's stages, phase law
/// and exact-stage option; `observer` sees every step. Returns the
/// integrator statistics.
pub fn drive<M: CycleModel, O: Observer<M>>(
    model: &M,
    study: &Study,
    tol: &Tolerances,
    hmax: f64,
    observer: &mut O,
) -> Result<Stats> {
    let n = model.dim();
    let b = study.profile.boundaries();
    let mut y = vec![0.0; n];
    let mut solver = Dop853::new(n);
    let mut stats = Stats::default();
    observer.begin(model, &y);
    let mut h = None;
    for (k, stage) in study.profile.stages().iter().enumerate() {
        if b[k + 1] <= b[k] {
            continue;
        }
        if k > 0 && study.phase_law == PhaseLaw::Paper {
            model.stage_jump(k, b[k], &mut y);
        }
        observer.stage(k);
        // With the jerks of the midpoint signals a propagated stage is
        // sampled at the step limit and interpolated by septics (eq. (33d)),
        // else at half of it by quintics.
        let signals = model.exact_jerk_signals();
        let dt_exact = if signals > 0 { hmax } else { hmax / 2.0 };
        let propagated = if stage.is_steady() {
            study
                .solver
                .exact_constant_speed
                .then(|| model.exact_stage(k, b[k], b[k + 1], dt_exact))
                .flatten()
        } else if stage.has_constant_acceleration() {
            study
                .solver
                .magnus_accelerating_stages
                .then(|| model.varying_stage(k, b[k], b[k + 1], dt_exact))
                .flatten()
        } else {
            // A stage with a jerk is time-stepped.
            None
        };
        if let Some(exact) = propagated {
            propagate(model, k, &exact, signals, &mut y, observer, &mut stats);
            if !y.iter().all(|v| v.is_finite()) {
                return Err(Error::Simulation {
                    time_s: Some(b[k + 1]),
                    reason: format!("non-finite state in the {} stage", stage.kind.name()),
                });
            }
            continue;
        }
        let rhs = |t: f64, y: &[f64], dy: &mut [f64]| model.derivative(k, t, y, dy);
        let mut weights = |t: f64, w: &mut [f64]| model.error_weights(k, t, w);
        let mut steps = Steps { model, observer };
        let h_next = solver.integrate_weighted(
            rhs,
            b[k],
            b[k + 1],
            &mut y,
            h,
            hmax,
            tol,
            Some(&mut weights),
            &mut stats,
            &mut steps,
        )?;
        h = Some(h_next);
    }
    Ok(stats)
}
