//! Time integration: the adaptive integrator and the driver that runs one
//! hoisting cycle of one case.

pub mod cycle;
pub mod dop853;
mod drifting;
pub mod driver;
pub mod envelope;
pub mod family;
pub mod harmonic;
pub mod hermite;
pub mod lti;
pub mod span_cycle;

pub use cycle::{Case, CycleResult, Sample, simulate_cycle};
pub use dop853::{Dop853, Stats, StepObserver, Tolerances};
