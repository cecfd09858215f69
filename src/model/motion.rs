//! Hoisting-cycle kinematics: the three-stage trapezoidal speed profile of
//! docs/model.md §3, eqs. (1)–(3) (P16 Fig. 4).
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

/// A three-stage trapezoid: constant acceleration from rest, constant
/// speed, constant deceleration to rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Maximum speed v_max [m/s].
    pub max_speed: f64,
    /// Stage durations [s]: acceleration, constant speed, deceleration.
    pub durations: [f64; 3],
}

impl Profile {
    /// Stage boundaries t_0 = 0, t_1, t_2, t_3 [s].
    pub fn boundaries(&self) -> [f64; 4] {
        let [d1, d2, d3] = self.durations;
        [0.0, d1, d1 + d2, d1 + d2 + d3]
    }

    /// Total cycle time [s].
    pub fn duration(&self) -> f64 {
        self.durations.iter().sum()
    }

    /// Acceleration of stage k (0, 1, 2) [m/s²]: +v/t₁, 0, −v/t₃.
    pub fn stage_acceleration(&self, k: usize) -> f64 {
        match k {
            0 => self.max_speed / self.durations[0],
            1 => 0.0,
            _ => -self.max_speed / self.durations[2],
        }
    }

    /// Travel covered at the end of each stage [m].
    fn travel_at_stage_start(&self, k: usize) -> f64 {
        let v = self.max_speed;
        let [d1, d2, _] = self.durations;
        match k {
            0 => 0.0,
            1 => 0.5 * v * d1,
            _ => 0.5 * v * d1 + v * d2,
        }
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
        let t0 = self.boundaries()[k];
        let v0 = if k == 0 { 0.0 } else { self.max_speed };
        let a = self.stage_acceleration(k);
        let tau = t - t0;
        Kinematics {
            s: self.travel_at_stage_start(k) + v0 * tau + 0.5 * a * tau * tau,
            v: v0 + a * tau,
            a,
        }
    }

    /// The stage that contains t (boundaries belong to the later stage;
    /// times past the end belong to the last stage).
    pub fn stage_of(&self, t: f64) -> usize {
        let b = self.boundaries();
        if t < b[1] {
            0
        } else if t < b[2] {
            1
        } else {
            2
        }
    }

    /// Kinematics at time t.
    pub fn at(&self, t: f64) -> Kinematics {
        self.in_stage(self.stage_of(t), t)
    }

    /// The kinematics at both ends of each stage, each evaluated with its
    /// own stage's formula: where quantities linear in the travel within a
    /// stage, such as the tensions of docs/model.md eq. (6), take their
    /// extremes over the cycle.
    pub fn stage_ends(&self) -> [Kinematics; 6] {
        let b = self.boundaries();
        [
            self.in_stage(0, b[0]),
            self.in_stage(0, b[1]),
            self.in_stage(1, b[1]),
            self.in_stage(1, b[2]),
            self.in_stage(2, b[2]),
            self.in_stage(2, b[3]),
        ]
    }

    /// The same travel and stage accelerations at another maximum speed v
    /// [m/s] (a design variable: the cycle time follows from the travel).
    /// None if the travel is too short to reach v (no constant-speed stage
    /// would remain).
    pub fn with_max_speed(&self, v: f64) -> Option<Profile> {
        let (a1, a3) = (self.stage_acceleration(0), -self.stage_acceleration(2));
        Profile::from_travel(self.travel(), v, a1, a3)
    }

    /// The trapezoid that covers `travel` s_end [m] at top speed `v` v_max
    /// [m/s], accelerating at `a` [m/s²] and decelerating at `d` [m/s²]
    /// (both > 0): t₁ = v/a, t₃ = v/d, t₂ = (s_end − v(t₁ + t₃)/2)/v
    /// (docs/model.md eq. (3)). None if the travel is too short to reach v
    /// ([`Profile::reachable_speed`]).
    pub fn from_travel(travel: f64, v: f64, a: f64, d: f64) -> Option<Profile> {
        let (d1, d3) = (v / a, v / d);
        let d2 = (travel - 0.5 * v * (d1 + d3)) / v;
        (v > 0.0 && d2 >= 0.0 && d2.is_finite()).then_some(Profile {
            max_speed: v,
            durations: [d1, d2, d3],
        })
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
        let p = Profile {
            max_speed: 9.31,
            durations: [13.3, 59.4, 13.3],
        };
        let q = p.with_max_speed(7.0).unwrap();
        assert!((q.travel() - p.travel()).abs() < 1e-9);
        assert!((q.stage_acceleration(0) - p.stage_acceleration(0)).abs() < 1e-12);
        assert!(q.duration() > p.duration());
        assert!(p.with_max_speed(100.0).is_none());
        assert!(p.with_max_speed(0.0).is_none());
    }

    fn p16() -> Profile {
        Profile {
            max_speed: 9.31,
            durations: [13.3, 59.4, 13.3],
        }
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
