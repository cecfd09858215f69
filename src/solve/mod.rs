//! Time integration: the adaptive integrator and the driver that runs one
//! hoisting cycle of one case.

mod columns;
pub mod cycle;
pub mod dop853;
mod drifting;
pub mod driver;
pub mod envelope;
pub mod family;
pub mod harmonic;
pub mod hermite;
mod kernels;
pub mod lti;
pub mod runout_bound;
pub mod span_cycle;
pub mod span_envelope;
pub mod stages;
pub mod start_angle;

pub use cycle::{Case, CycleResult, Sample, simulate_cycle};
pub use dop853::{Dop853, Stats, StepObserver, Tolerances};

/// The largest step [s] of a cycle whose fastest motion has the frequency
/// `reference_frequency_hz` [Hz]: a tenth of its period, the step limit of
/// every stage, time-stepped or propagated.
pub fn step_limit(reference_frequency_hz: f64) -> f64 {
    0.1 / reference_frequency_hz
}
