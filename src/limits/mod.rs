//! Rope-tension limits (issue 5, item 2): the required safety factor from a
//! rule table kept as data ([`rules`]), and the checks of a design against
//! the rope's minimum breaking force, the permitted static tension and the
//! permitted static tension difference over the hoisting cycle ([`check`]).

pub mod check;
pub mod rules;

pub use check::{Constraint, Reading, TensionCheck, both_readings, check};
pub use rules::SafetyRule;

/// How the permitted static tension of the machine is read (physics.md
/// §2.4: P16's "permitted maximum tension of a rope 900 kN" fits the
/// machine's total static tension of one side far better than one rope).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticReading {
    /// Sum of the static tensions of all head ropes on the heavy side.
    SideTotal,
    /// The maximum (quasistatic, accelerating) tension of one rope, the
    /// comparison P16 makes (240.13 kN ≪ 900 kN).
    PerRope,
    /// Both must hold.
    Both,
}

/// Where the required safety factor comes from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SafetySource {
    /// A rule of the table, evaluated at the suspended length.
    Rule(SafetyRule),
    /// A value written in the study file.
    Given { factor: f64 },
}

/// The rope-tension criteria of a study (all optional; a missing one is
/// NOT CHECKED in reports).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct TensionLimits {
    /// Minimum breaking force of one head rope F_b [N].
    pub minimum_breaking_force: Option<f64>,
    /// The required safety factor n (with `minimum_breaking_force`).
    pub safety: Option<SafetySource>,
    /// Permitted static tension [N] and how it is read.
    pub permitted_static_tension: Option<(f64, StaticReading)>,
    /// Permitted static tension difference between the two sides [N].
    pub permitted_difference: Option<f64>,
}

impl TensionLimits {
    /// True if no rope-tension criterion is set.
    pub fn is_empty(&self) -> bool {
        self.safety.is_none() && self.permitted_static_tension.is_none() && self.permitted_difference.is_none()
    }
}
