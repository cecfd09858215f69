//! One stage of a hoisting cycle (docs/model.md §3): constant jerk over
//! an interval, its kinematics and what it does. [`super::motion`] builds
//! profiles from stages; [`super::scurve`] builds the jerk-limited ones.
//!
//! Symbols: `v` hoisting speed v_h [m/s] (≥ 0), `a` its rate a_h [m/s²],
//! `s` travel [m], `t` time [s] from the start of the cycle.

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
    /// Speeding up (a ≥ 0): from rest, or from a creep speed.
    Accelerating,
    /// Travelling at the top speed v_max (a = 0).
    ConstantSpeed,
    /// Travelling at a creep speed below v_max (a = 0): out of the loading
    /// pocket or into the tipping position.
    Creep,
    /// Slowing down to rest (a < 0).
    Decelerating,
    /// The safety brake stopping the conveyance from where it was applied
    /// (a = −d_b, eq. (3c)).
    Braking,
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
            StageKind::Creep => "creep",
            StageKind::Decelerating => "decelerating",
            StageKind::Braking => "braking",
            StageKind::Standing => "standing",
        }
    }

    /// The noun of tables ("acceleration", "standing").
    pub fn noun(self) -> &'static str {
        match self {
            StageKind::Accelerating => "acceleration",
            StageKind::ConstantSpeed => "constant speed",
            StageKind::Creep => "creep",
            StageKind::Decelerating => "deceleration",
            StageKind::Braking => "emergency braking",
            StageKind::Standing => "standing",
        }
    }
}

/// One stage of constant jerk j over [start, end] (j = 0: constant
/// acceleration).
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
    /// Acceleration at the start [m/s²] (throughout when j = 0).
    pub a: f64,
    /// Jerk j within the stage [m/s³].
    pub jerk: f64,
}

impl Stage {
    /// Duration t_{k+1} − t_k [s].
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }

    /// Kinematics at time t by this stage's formula (also outside it).
    pub fn at(&self, t: f64) -> Kinematics {
        let tau = t - self.start;
        if self.jerk == 0.0 {
            return Kinematics {
                s: self.s0 + self.v0 * tau + 0.5 * self.a * tau * tau,
                v: self.v0 + self.a * tau,
                a: self.a,
            };
        }
        let j = self.jerk;
        Kinematics {
            s: self.s0 + tau * (self.v0 + tau * (0.5 * self.a + tau * j / 6.0)),
            v: self.v0 + tau * (self.a + 0.5 * j * tau),
            a: self.a + j * tau,
        }
    }

    /// Whether the operating point is constant in time but for the travel
    /// (a = j = 0: top speed, creep or standing), the stages the exact
    /// propagator of eq. (33) can take.
    pub fn is_steady(&self) -> bool {
        self.a == 0.0 && self.jerk == 0.0
    }

    /// Whether the acceleration is constant (j = 0), the stages the Magnus
    /// propagator of eq. (33e) can take.
    pub fn has_constant_acceleration(&self) -> bool {
        self.jerk == 0.0
    }
}
