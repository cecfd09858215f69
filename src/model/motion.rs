//! Hoisting-cycle kinematics (docs/model.md §3, eqs. (1)–(3b)): a profile
//! is a list of stages of constant jerk — the three-stage trapezoid of P16
//! Fig. 4 (jerk 0) or a jerk-limited profile with creep stages
//! ([`super::scurve`]), followed by a standing time at rest when the study
//! asks for one — and every model reads the cycle stage by stage.
//!
//! Symbols: `v` hoisting speed v_h [m/s] (always ≥ 0: the magnitude along
//! the direction of travel), `a` its rate a_h [m/s²], `s` travel [m],
//! `t` time [s] from the start of the cycle.

pub use super::motion_trace::MotionTrace;
pub use super::scurve::{SCurve, SCurveError};
pub use super::stage::{Kinematics, Stage, StageKind};

/// Interior instants of a stage with a jerk at which [`Profile::stage_ends`]
/// also samples the kinematics.
pub const JERK_STAGE_SAMPLES: usize = 15;

/// How the speed follows the travel.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// The three-stage trapezoid of eq. (1): durations [s] of acceleration,
    /// constant speed and deceleration.
    Trapezoid {
        /// t_a, t_v, t_d [s].
        durations: [f64; 3],
    },
    /// A jerk-limited profile with optional creep stages (eq. (3b)).
    SCurve(SCurve),
    /// A logged trip smoothed into stages of constant jerk (eq. (3d)), run
    /// `speed_scale` times as fast as logged (its time divided by it) and,
    /// when `reversed`, backwards in time.
    Trace {
        /// The fit and what is said about it.
        trace: std::sync::Arc<MotionTrace>,
        /// k = v_max / (the logged top speed): speeds ×k, accelerations
        /// ×k², jerks ×k³, times ÷k.
        speed_scale: f64,
        /// Whether the trip is run backwards (the other direction).
        reversed: bool,
    },
    /// A cycle of the `base` shape stopped by the safety brake (eq. (3c)).
    Stopped {
        /// The cycle the brake interrupts.
        base: Box<Shape>,
        /// Travel s_b at which the brake is applied [m].
        brake_travel: f64,
        /// Time t_b at which the brake is applied [s].
        brake_time: f64,
        /// Brake deceleration d_b [m/s²].
        deceleration: f64,
    },
}

/// A hoisting cycle: the travel (the three-stage trapezoid of eq. (1) or a
/// jerk-limited profile, eq. (3b)) and an optional standing time at rest
/// after it (eq. (3a)). Built by [`Profile::trapezoid`] or
/// [`Profile::s_curve`]; its stages are read by index k.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    max_speed: f64,
    shape: Shape,
    dwell: f64,
    stages: Vec<Stage>,
}

impl Profile {
    /// The trapezoid of top speed `max_speed` v_max [m/s] and stage
    /// durations `durations` [s] (acceleration, constant speed,
    /// deceleration), with no standing time.
    pub fn trapezoid(max_speed: f64, durations: [f64; 3]) -> Profile {
        let v = max_speed;
        let [d1, d2, d3] = durations;
        let stage = |kind, start: f64, end: f64, s0: f64, v0: f64, a: f64| Stage {
            kind,
            start,
            end,
            s0,
            v0,
            a,
            jerk: 0.0,
        };
        let stages = vec![
            stage(StageKind::Accelerating, 0.0, d1, 0.0, 0.0, v / d1),
            stage(StageKind::ConstantSpeed, d1, d1 + d2, 0.5 * v * d1, v, 0.0),
            stage(
                StageKind::Decelerating,
                d1 + d2,
                d1 + d2 + d3,
                0.5 * v * d1 + v * d2,
                v,
                -v / d3,
            ),
        ];
        Profile {
            max_speed,
            shape: Shape::Trapezoid { durations },
            dwell: 0.0,
            stages,
        }
    }

    /// The jerk-limited profile of `spec` (eq. (3b)), with no standing time.
    pub fn s_curve(spec: SCurve) -> Result<Profile, SCurveError> {
        Ok(Profile {
            max_speed: spec.max_speed,
            stages: spec.stages()?,
            shape: Shape::SCurve(spec),
            dwell: 0.0,
        })
    }

    /// The logged trip of `trace` fitted into `stages` (eq. (3d)), as
    /// logged, with no standing time.
    pub fn from_trace(trace: MotionTrace, stages: Vec<Stage>) -> Profile {
        Profile {
            max_speed: trace.top_speed_m_per_s,
            shape: Shape::Trace {
                trace: std::sync::Arc::new(trace),
                speed_scale: 1.0,
                reversed: false,
            },
            dwell: 0.0,
            stages,
        }
    }

    /// How the speed follows the travel.
    pub fn shape(&self) -> &Shape {
        &self.shape
    }

    /// Whether any stage has a jerk (a jerk-limited profile).
    pub fn has_jerk(&self) -> bool {
        self.stages.iter().any(|s| s.jerk != 0.0)
    }

    /// The same travel followed by `dwell` t_w [s] at rest at its end
    /// (replacing any standing time it had; 0: none).
    pub fn with_dwell(mut self, dwell: f64) -> Profile {
        self.stages.retain(|s| s.kind != StageKind::Standing);
        self.dwell = dwell;
        if dwell > 0.0 {
            let end = self.motion_end();
            self.stages.push(Stage {
                kind: StageKind::Standing,
                start: end,
                end: end + dwell,
                s0: self.travel(),
                v0: 0.0,
                a: 0.0,
                jerk: 0.0,
            });
        }
        self
    }

    /// Maximum speed v_max [m/s].
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// The durations of the three phases of the travel [s]: speeding up (to
    /// the top-speed stage), at top speed, slowing down (to rest); for the
    /// trapezoid its stage durations t_a, t_v, t_d.
    pub fn durations(&self) -> [f64; 3] {
        match &self.shape {
            Shape::Trapezoid { durations } => *durations,
            Shape::SCurve(_) | Shape::Stopped { .. } => {
                let top = self.stage(self.top_speed_stage());
                [top.start, top.duration(), self.motion_end() - top.end]
            }
            Shape::Trace { .. } => {
                let at_top = |s: &&Stage| s.kind == StageKind::ConstantSpeed;
                let first = self.stages.iter().find(at_top).map_or(0.0, |s| s.start);
                let last = self.stages.iter().rev().find(at_top).map_or(first, |s| s.end);
                [first, last - first, self.motion_end() - last]
            }
        }
    }

    /// The acceleration and deceleration a, d [m/s²] (both > 0): the
    /// trapezoid's, or the jerk-limited profile's limits.
    pub fn accelerations(&self) -> (f64, f64) {
        match &self.shape {
            Shape::Trapezoid { .. } => (self.stages[0].a, -self.stages[2].a),
            Shape::SCurve(s) => (s.acceleration, s.deceleration),
            Shape::Stopped { deceleration, .. } => (self.peak_acceleration(), *deceleration),
            Shape::Trace { .. } => {
                let d = self.stages.iter().map(|s| -s.a.min(s.at(s.end).a)).fold(0.0, f64::max);
                (self.peak_acceleration(), d)
            }
        }
    }

    /// The highest acceleration of any stage [m/s²] (≥ 0; linear in t
    /// within a stage, so at one of its ends).
    fn peak_acceleration(&self) -> f64 {
        self.stages.iter().map(|s| s.a.max(s.at(s.end).a)).fold(0.0, f64::max)
    }

    /// The standing time after the travel, t_w [s] (0: none).
    pub fn dwell(&self) -> f64 {
        self.dwell
    }

    /// The stages in time order.
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// Stage `k`.
    pub fn stage(&self, k: usize) -> &Stage {
        &self.stages[k]
    }

    /// The phases of the cycle as tables show them, (kind, first stage,
    /// last stage): each stage alone, but a logged trip's knot intervals
    /// of one kind (speeding up, at top speed, slowing down) together.
    pub fn phases(&self) -> Vec<(StageKind, usize, usize)> {
        let mut out: Vec<(StageKind, usize, usize)> = Vec::new();
        let merge = matches!(self.shape, Shape::Trace { .. });
        for (k, s) in self.stages.iter().enumerate() {
            match out.last_mut() {
                Some(last) if merge && last.0 == s.kind => last.2 = k,
                _ => out.push((s.kind, k, k)),
            }
        }
        out
    }

    /// The first and the last stage of the phase at top speed (both the
    /// top-speed stage but for a logged trip, whose knot intervals at top
    /// speed make one phase).
    pub fn top_speed_phase(&self) -> (usize, usize) {
        let k = self.top_speed_stage();
        self.phases()
            .into_iter()
            .find(|&(_, first, last)| first <= k && k <= last)
            .map_or((k, k), |(_, first, last)| (first, last))
    }

    /// Stage boundaries t_0 = 0, t_1, …, t_n [s] (n stages).
    pub fn boundaries(&self) -> Vec<f64> {
        std::iter::once(0.0).chain(self.stages.iter().map(|s| s.end)).collect()
    }

    /// Total time of the cycle, standing time included [s].
    pub fn duration(&self) -> f64 {
        self.motion_end() + self.dwell
    }

    /// The end of the travel t₃ [s] (the conveyance is at rest from here).
    pub fn motion_end(&self) -> f64 {
        match &self.shape {
            Shape::Trapezoid { durations } => durations.iter().sum(),
            Shape::SCurve(_) | Shape::Stopped { .. } | Shape::Trace { .. } => {
                self.last_moving_stage().map_or(0.0, |s| s.end)
            }
        }
    }

    /// The last stage before any standing time.
    fn last_moving_stage(&self) -> Option<&Stage> {
        self.stages.iter().rev().find(|s| s.kind != StageKind::Standing)
    }

    /// Acceleration of stage k [m/s²] (trapezoid: +v/t₁, 0, −v/t₃).
    pub fn stage_acceleration(&self, k: usize) -> f64 {
        self.stages[k].a
    }

    /// The stage of constant top speed v_max (the trapezoid's middle one,
    /// possibly of no duration; never a creep stage); in a cycle the brake
    /// stops before it, the braking stage (it starts at the highest speed).
    pub fn top_speed_stage(&self) -> usize {
        self.stages
            .iter()
            .position(|s| s.kind == StageKind::ConstantSpeed)
            .or_else(|| self.stages.iter().position(|s| s.kind == StageKind::Braking))
            .unwrap_or(0)
    }

    /// Total travel of the cycle [m].
    pub fn travel(&self) -> f64 {
        match &self.shape {
            Shape::Trapezoid { durations } => {
                let v = self.max_speed;
                let [d1, d2, d3] = *durations;
                0.5 * v * d1 + v * d2 + 0.5 * v * d3
            }
            Shape::SCurve(s) => s.travel,
            Shape::Stopped { .. } | Shape::Trace { .. } => self.last_moving_stage().map_or(0.0, |s| s.at(s.end).s),
        }
    }

    /// Kinematics at time t evaluated with the formula of stage k, so that a
    /// stage boundary is approached from the stage being integrated.
    pub fn in_stage(&self, k: usize, t: f64) -> Kinematics {
        self.stages[k].at(t)
    }

    /// The stage that contains t (boundaries belong to the later stage;
    /// times past the end belong to the last stage).
    pub fn stage_of(&self, t: f64) -> usize {
        self.stages.iter().rposition(|s| t >= s.start).unwrap_or(0)
    }

    /// Kinematics at time t.
    pub fn at(&self, t: f64) -> Kinematics {
        self.in_stage(self.stage_of(t), t)
    }

    /// The kinematics at both ends of each stage, each evaluated with its
    /// own stage's formula: where quantities linear in the travel and the
    /// acceleration within a stage of constant acceleration, such as the
    /// tensions of docs/model.md eq. (6), take their extremes over the
    /// cycle. A stage with a jerk adds [`JERK_STAGE_SAMPLES`] interior
    /// instants (there the travel is cubic in t, so an extreme can lie
    /// inside).
    pub fn stage_ends(&self) -> Vec<Kinematics> {
        self.stages
            .iter()
            .flat_map(|s| {
                let inner = if s.jerk == 0.0 { 0 } else { JERK_STAGE_SAMPLES };
                let mut at = vec![s.at(s.start)];
                at.extend((1..=inner).map(|i| s.at(s.start + s.duration() * i as f64 / (inner + 1) as f64)));
                at.push(s.at(s.end));
                at
            })
            .collect()
    }

    /// The same travel, accelerations (jerks and creep stages) and standing
    /// time at another maximum speed v [m/s] (a design variable: the cycle
    /// time follows from the travel). None if the travel is too short to
    /// reach v (no constant-speed stage would remain) or v is not above the
    /// creep speed.
    pub fn with_max_speed(&self, v: f64) -> Option<Profile> {
        let travel = match &self.shape {
            Shape::Trapezoid { .. } => {
                let (a1, a3) = self.accelerations();
                Profile::from_travel(self.travel(), v, a1, a3)
            }
            Shape::SCurve(s) => (v > 0.0)
                .then(|| {
                    Profile::s_curve(SCurve {
                        max_speed: v,
                        ..s.clone()
                    })
                    .ok()
                })
                .flatten(),
            Shape::Trace {
                trace,
                speed_scale,
                reversed,
            } => (v > 0.0 && v.is_finite()).then(|| {
                let k = v / self.max_speed;
                let mut stages: Vec<Stage> = self.stages.clone();
                stages.retain(|s| s.kind != StageKind::Standing);
                for s in &mut stages {
                    *s = Stage {
                        start: s.start / k,
                        end: s.end / k,
                        v0: s.v0 * k,
                        a: s.a * k * k,
                        jerk: s.jerk * k * k * k,
                        ..*s
                    };
                }
                Profile {
                    max_speed: v,
                    shape: Shape::Trace {
                        trace: trace.clone(),
                        speed_scale: speed_scale * k,
                        reversed: *reversed,
                    },
                    dwell: 0.0,
                    stages,
                }
            }),
            // A stop is judged at the study's own speed.
            Shape::Stopped { .. } => None,
        };
        travel.map(|p| p.with_dwell(self.dwell))
    }

    /// The same drive run in the other direction, from where this cycle
    /// ends: the creep stages of a jerk-limited profile swap ends (the
    /// creep into the tipping position becomes the creep out of it); a
    /// logged trip runs backwards in time, s̃(t) = s_end − s(T − t); the
    /// trapezoid, the limits and the standing time stay.
    pub fn reversed(&self) -> Profile {
        match &self.shape {
            Shape::Trace {
                trace,
                speed_scale,
                reversed,
            } => {
                let (end, travel) = (self.motion_end(), self.travel());
                let stages = self
                    .stages
                    .iter()
                    .rev()
                    .filter(|s| s.kind != StageKind::Standing)
                    .map(|s| {
                        let at_end = s.at(s.end);
                        Stage {
                            kind: match s.kind {
                                StageKind::Accelerating => StageKind::Decelerating,
                                StageKind::Decelerating => StageKind::Accelerating,
                                k => k,
                            },
                            start: end - s.end,
                            end: end - s.start,
                            s0: travel - at_end.s,
                            v0: at_end.v,
                            a: -at_end.a,
                            jerk: s.jerk,
                        }
                    })
                    .collect();
                Profile {
                    max_speed: self.max_speed,
                    shape: Shape::Trace {
                        trace: trace.clone(),
                        speed_scale: *speed_scale,
                        reversed: !reversed,
                    },
                    dwell: 0.0,
                    stages,
                }
                .with_dwell(self.dwell)
            }
            Shape::SCurve(s) if s.creep_distances[0] != s.creep_distances[1] => {
                let [c1, c2] = s.creep_distances;
                Profile::s_curve(SCurve {
                    creep_distances: [c2, c1],
                    ..s.clone()
                })
                .map_or_else(|_| self.clone(), |p| p.with_dwell(self.dwell))
            }
            _ => self.clone(),
        }
    }

    /// The stage and the first instant t [s] at which the travel reaches
    /// `at` [m] (s is monotone in t, v ≥ 0: bisection to round-off); None
    /// beyond the travel.
    fn reaching(&self, at: f64) -> Option<(usize, f64)> {
        let k = self
            .stages
            .iter()
            .position(|s| s.kind != StageKind::Standing && s.at(s.end).s >= at)?;
        let st = self.stages[k];
        let (mut lo, mut hi) = (st.start, st.end);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if st.at(mid).s < at {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some((k, hi))
    }

    /// The instant t [s] at which the travel reaches `at` [m] and the
    /// kinematics there (the end of the travel beyond it).
    pub fn at_travel(&self, at: f64) -> (f64, Kinematics) {
        match self.reaching(at) {
            Some((k, t)) => (t, self.stages[k].at(t)),
            None => {
                let t = self.motion_end();
                (t, self.at(t))
            }
        }
    }

    /// The cycle with the safety brake applied when the travel reaches `at`
    /// s_b [m] (docs/model.md eq. (3c)): this profile up to that instant t_b,
    /// then a constant deceleration `deceleration` d_b [m/s²] to rest over
    /// v(t_b)/d_b, then `standing` t_w [s] at rest. None unless 0 < s_b <
    /// the travel and d_b > 0 (a brake where the conveyance moves).
    pub fn emergency_stop(&self, at: f64, deceleration: f64, standing: f64) -> Option<Profile> {
        if !(at > 0.0 && at < self.travel() && deceleration > 0.0 && deceleration.is_finite()) {
            return None;
        }
        let (k, t_b) = self.reaching(at)?;
        let st = self.stages[k];
        let brake = st.at(t_b);
        if brake.v <= 0.0 {
            return None;
        }
        let mut stages = self.stages[..k].to_vec();
        if t_b > st.start {
            stages.push(Stage { end: t_b, ..st });
        }
        stages.push(Stage {
            kind: StageKind::Braking,
            start: t_b,
            end: t_b + brake.v / deceleration,
            s0: brake.s,
            v0: brake.v,
            a: -deceleration,
            jerk: 0.0,
        });
        let stopped = Profile {
            max_speed: self.max_speed,
            shape: Shape::Stopped {
                base: Box::new(self.shape.clone()),
                brake_travel: at,
                brake_time: t_b,
                deceleration,
            },
            dwell: 0.0,
            stages,
        };
        Some(stopped.with_dwell(standing))
    }

    /// The trapezoid that covers `travel` s_end [m] at top speed `v` v_max
    /// [m/s], accelerating at `a` [m/s²] and decelerating at `d` [m/s²]
    /// (both > 0): t₁ = v/a, t₃ = v/d, t₂ = (s_end − v(t₁ + t₃)/2)/v
    /// (docs/model.md eq. (3)). None if the travel is too short to reach v
    /// ([`Profile::reachable_speed`]).
    pub fn from_travel(travel: f64, v: f64, a: f64, d: f64) -> Option<Profile> {
        let (d1, d3) = (v / a, v / d);
        let d2 = (travel - 0.5 * v * (d1 + d3)) / v;
        (v > 0.0 && d2 >= 0.0 && d2.is_finite()).then(|| Profile::trapezoid(v, [d1, d2, d3]))
    }

    /// The highest top speed [m/s] a travel `travel` [m] reaches at the
    /// accelerations `a` and `d` [m/s²] (a triangle, no constant-speed
    /// stage): v = √(2 s a d / (a + d)).
    pub fn reachable_speed(travel: f64, a: f64, d: f64) -> f64 {
        (2.0 * travel * a * d / (a + d)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn another_max_speed_keeps_travel_and_accelerations() {
        let p = Profile::trapezoid(9.31, [13.3, 59.4, 13.3]);
        let q = p.with_max_speed(7.0).unwrap();
        assert!((q.travel() - p.travel()).abs() < 1e-9);
        assert!((q.stage_acceleration(0) - p.stage_acceleration(0)).abs() < 1e-12);
        assert!(q.duration() > p.duration());
        assert!(p.with_max_speed(100.0).is_none());
        assert!(p.with_max_speed(0.0).is_none());
    }

    fn p16() -> Profile {
        Profile::trapezoid(9.31, [13.3, 59.4, 13.3])
    }

    /// Eq. (2) for P16 by hand: travel at the key instants.
    #[test]
    fn p16_travel_at_key_instants() {
        let p = p16();
        assert!((p.at(13.3).s - 61.9115).abs() < 1e-3);
        assert!((p.at(72.7).s - 614.9255).abs() < 1e-3);
        assert!((p.in_stage(2, 86.0).s - 676.837).abs() < 1e-3);
        assert!((p.travel() - 676.837).abs() < 1e-3);
        assert!(p.in_stage(2, 86.0).v.abs() < 1e-12);
        assert!((p.stage_acceleration(0) - 0.7).abs() < 1e-12);
    }

    #[test]
    fn stages_join_continuously() {
        let p = p16();
        for (k, &tb) in p.boundaries()[1..3].iter().enumerate() {
            let left = p.in_stage(k, tb);
            let right = p.in_stage(k + 1, tb);
            assert!((left.s - right.s).abs() < 1e-9);
            assert!((left.v - right.v).abs() < 1e-12);
        }
    }
}
