//! # hoist
//!
//! A design-optimisation and resonance-avoidance engine for mine hoist
//! ropes. Head sheaves wobble axially; wobble order m excites the rope at
//! m·v/R. When an order meets a natural frequency of a hoisting catenary
//! or a vertical rope, the rope resonates and adjacent ropes may collide.
//! The engine simulates the transverse vibration of catenaries and of
//! vertical ropes of time-varying length (optionally with the coupled
//! longitudinal motion) of friction (Koepe) hoists and drum winders through
//! a real hoisting cycle (Galerkin ODEs, adaptive Runge–Kutta) and checks
//! it against an amplitude threshold.
//!
//! ```text
//! studies/<name>.toml
//!   │ study::load        raw serde structs (deny_unknown_fields)  -> StudyFile
//!   │ study::validate    SI units, ranges, cross-field checks      -> Study
//!   │ model::*           kinematics, tension, excitation, catenary, span, vertical rope
//!   │ solve::*           ODE integration of one case               -> CycleResult
//!   │ sweep::*, limits, optimize::*   sweeps, tension checks, design search
//!   └ cli::*             check / simulate / sweep / optimize / evaluate / run -> reports/<name>/
//! ```
//!
//! Module map: [`study`] (input), [`model`] (physics), [`solve`]
//! (integration), [`sweep`] (load sweeps, resonance map, random phases),
//! [`limits`] (rope-tension criteria and the safety-factor rule table),
//! [`optimize`] (tolerances, preload search, multi-variable design, external
//! drivers), [`chart`] and [`report`] (figures, Markdown/HTML, manifest),
//! [`output`] (atomic file writing, CSV), [`cli`] (commands), [`error`] (the
//! one error type).
//!
//! Physics and equation numbers follow `docs/model.md` (its §14 gives the
//! full references of the two source papers, [P16] and [P19]); the checks
//! are listed in `docs/validation.md`.

pub mod analysis;
pub mod chart;
pub mod cli;
pub mod error;
pub mod golden;
pub mod grid;
pub mod limits;
pub mod model;
pub mod optimize;
pub mod output;
pub mod progress;
pub mod report;
pub mod solve;
pub mod study;
pub mod sweep;

pub use error::{Error, Result};
