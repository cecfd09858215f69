//! Hoisting-cycle kinematics (docs/model.md §3, eqs. (1)–(3), (3a)): a
//! profile is a list of stages of constant acceleration — the three-stage
//! trapezoid of P16 Fig. 4, followed by a standing time at rest when the
//! study asks for one — and every model reads the cycle stage by stage.
//!
//! Symbols: `v` hoisting speed v_h [m/s] (always ≥ 0: the magnitude along
//! the direction of travel), `a` its rate a_h [m/s²], `s` travel [m],
//! `t` time [s] from the start of the cycle.

/// Kinematic state at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Travel s(t) [m] since the start of the cycle.
    pub s: f64,
    /// Hoisting speed v_h(t) [m/s] (magnitude).
    pub v: f64,
    /// Rate of the hoisting speed a_h(t) [m/s²].
    pub a: f64,
}

/// What a stage of the cycle does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageKind {
    /// Speeding up from rest (a > 0).
    Accelerating,
    /// Travelling at a constant speed v > 0 (a = 0).
    ConstantSpeed,
    /// Slowing down to rest (a < 0).
    Decelerating,
    /// At rest after the travel (v = a = 0): the sheave stands still and
    /// the ropes vibrate freely (eq. (3a)).
    Standing,
}

impl StageKind {
    /// The adjective of messages ("in the accelerating stage").
    pub fn name(self) -> &'static str {
        match self {
            StageKind::Accelerating => "accelerating",
            StageKind::ConstantSpeed => "constant-speed",
            StageKind::Decelerating => "decelerating",
            StageKind::Standing => "standing",
        }
    }

    /// The noun of tables ("acceleration", "standing").
    pub fn noun(self) -> &'static str {
        match self {
            StageKind::Accelerating => "acceleration",
            StageKind::ConstantSpeed => "constant speed",
            StageKind::Decelerating => "deceleration",
            StageKind::Standing => "standing",
        }
    }
}

/// One stage of constant acceleration a over [start, end].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    /// What the stage does.
    pub kind: StageKind,
    /// Start t_k [s].
    pub start: f64,
    /// End t_{k+1} [s] (equal to the start for a stage of no duration).
    pub end: f64,
    /// Travel at the start [m].
    pub s0: f64,
    /// Speed at the start [m/s].
    pub v0: f64,
    /// Acceleration within the stage [m/s²].
    pub a: f64,
}

impl Stage {
    /// Duration t_{k+1} − t_k [s].
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// Kinematics at time t by this stage's formula (also outside it).
    pub fn at(&self, t: f64) -> Kinematics {
        let tau = t - self.start;
        Kinematics {
            s: self.s0 + self.v0 * tau + 0.5 * self.a * tau * tau,
            v: self.v0 + self.a * tau,
            a: self.a,
        }
    }

    /// Whether the operating point is constant in time but for the travel
    /// (a = 0: constant speed or standing), the stages the exact
    /// propagator of eq. (33) can take.
    pub fn is_steady(&self) -> bool {
        self.a == 0.0
    }
}

/// A hoisting cycle: the three-stage trapezoid (constant acceleration from
/// rest, constant speed, constant deceleration to rest, eq. (1)) and an
/// optional standing time at rest after it (eq. (3a)). Built by
/// [`Profile::trapezoid`]; its stages are read by index k.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    max_speed: f64,
    durations: [f64; 3],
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
            durations,
            dwell: 0.0,
            stages,
        }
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
            });
        }
        self
    }

    /// Maximum speed v_max [m/s].
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// The trapezoid's stage durations [s]: acceleration, constant speed,
    /// deceleration.
    pub fn durations(&self) -> [f64; 3] {
        self.durations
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

    /// Stage boundaries t_0 = 0, t_1, …, t_n [s] (n stages).
    pub fn boundaries(&self) -> Vec<f64> {
        std::iter::once(0.0).chain(self.stages.iter().map(|s| s.end)).collect()
    }

    /// Total time of the cycle, standing time included [s].
    pub fn duration(&self) -> f64 {
        self.durations.iter().sum::<f64>() + self.dwell
    }

    /// The end of the travel t₃ [s] (the conveyance is at rest from here).
    pub fn motion_end(&self) -> f64 {
        self.durations.iter().sum()
    }

    /// Acceleration of stage k [m/s²] (trapezoid: +v/t₁, 0, −v/t₃).
    pub fn stage_acceleration(&self, k: usize) -> f64 {
        self.stages[k].a
    }

    /// The stage of constant top speed v_max (the trapezoid's middle one,
    /// possibly of no duration).
    pub fn top_speed_stage(&self) -> usize {
        self.stages
            .iter()
            .position(|s| s.kind == StageKind::ConstantSpeed)
            .expect("a profile has a constant-speed stage")
    }

    /// Total travel of the cycle [m].
    pub fn travel(&self) -> f64 {
        let v = self.max_speed;
        let [d1, d2, d3] = self.durations;
        0.5 * v * d1 + v * d2 + 0.5 * v * d3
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
    /// own stage's formula: where quantities linear in the travel within a
    /// stage, such as the tensions of docs/model.md eq. (6), take their
    /// extremes over the cycle.
    pub fn stage_ends(&self) -> Vec<Kinematics> {
        self.stages.iter().flat_map(|s| [s.at(s.start), s.at(s.end)]).collect()
    }

    /// The same travel, stage accelerations and standing time at another
    /// maximum speed v [m/s] (a design variable: the cycle time follows
    /// from the travel). None if the travel is too short to reach v (no
    /// constant-speed stage would remain).
    pub fn with_max_speed(&self, v: f64) -> Option<Profile> {
        let (a1, a3) = (self.stage_acceleration(0), -self.stage_acceleration(2));
        Profile::from_travel(self.travel(), v, a1, a3).map(|p| p.with_dwell(self.dwell))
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
