//! The rope-tension criteria of a study (docs/model.md eqs. (43)–(46)), as
//! data: what the checks of `crate::limits` judge a design against.

use super::safety_rules::SafetyRule;

/// How the permitted static tension of the machine is read (docs/model.md
/// eq. (44) and §13.1: P16's "permitted maximum tension of a rope 900 kN"
/// fits the machine's total static tension of one side far better than one
/// rope).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticReading {
    /// Sum of the static tensions of all head ropes on the heavy side.
    SideTotal,
    /// The maximum static tension of one rope.
    PerRope,
    /// Both must hold.
    Both,
}

/// What hangs on the other side of a friction pulley (docs/model.md eq. (46)).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OtherSide {
    /// The second conveyance, empty (the lower end of the payload range).
    #[default]
    EmptyConveyance,
    /// The second conveyance, loaded like the first.
    LoadedConveyance,
    /// A counterweight of `hoist.counterweight_mass_kg`.
    Counterweight,
}

/// The friction drive of a Koepe hoist and its required slip factors.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SlipSpec {
    /// Rope–pulley friction coefficient μ [-].
    pub friction_coefficient: f64,
    /// Wrap angle α [rad].
    pub wrap_angle: f64,
    /// Required static and dynamic slip safety factors (None: computed, not checked).
    pub required_static: Option<f64>,
    /// Required slip safety factor while accelerating and decelerating
    /// (`criteria.required_dynamic_slip_factor`); None: computed, not checked.
    pub required_dynamic: Option<f64>,
}

/// Where the required safety factor comes from.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum SafetySource {
    /// A rule of the table, evaluated at the suspended length.
    Rule(SafetyRule),
    /// A value written in the study file.
    Given {
        /// The required safety factor n (`criteria.required_safety_factor`, ≥ 1).
        factor: f64,
    },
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
    /// The friction drive (Koepe hoists), if the study describes it.
    pub slip: Option<SlipSpec>,
    /// What hangs on the other side of the pulley (friction hoists).
    pub other_side: OtherSide,
    /// Counterweight mass [kg] (with `OtherSide::Counterweight`).
    pub counterweight_mass: f64,
}

impl TensionLimits {
    /// True if no rope-tension criterion is set.
    pub fn is_empty(&self) -> bool {
        self.safety.is_none()
            && self.permitted_static_tension.is_none()
            && self.permitted_difference.is_none()
            && self
                .slip
                .as_ref()
                .is_none_or(|s| s.required_static.is_none() && s.required_dynamic.is_none())
    }
}
