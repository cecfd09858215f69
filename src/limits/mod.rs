//! Rope-tension limits (docs/model.md eqs. (43)–(46)): the required safety
//! factor from a rule table kept as data ([`rules`]), and the checks of a
//! design against the rope's minimum breaking force, the permitted static
//! tension, the permitted static tension difference and the friction drive
//! of a Koepe hoist over the hoisting cycle ([`check`]).
//!
//! The criteria themselves are study data (`crate::study::limits`); they
//! are re-exported here beside the checks that use them.

pub mod check;

pub use crate::study::limits::{OtherSide, SafetySource, SlipSpec, StaticReading, TensionLimits};
pub use crate::study::safety_rules::{self as rules, SafetyRule};
pub use check::{Constraint, Reading, TensionCheck, both_readings, braking_slip_factor, check, slip_factor};
