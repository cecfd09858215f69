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
//!   │ study::validate    SI units, ranges, cross-field checks      -> Study (data only)
//!   │ model::*           kinematics, tension, excitation, catenary, span, vertical rope
//!   │ solve::*           ODE integration of one case               -> CycleResult
//!   │ sweep::*, limits, optimize::*   sweeps, tension checks, design search
//!   │ analysis::*        every analysis a command runs, with its verdicts
//!   └ report::*          Markdown/HTML report, charts, manifest    -> reports/<name>/
//! ```
//!
//! **Entry point: [`analysis`].** A study loaded with [`study::load`] is
//! run by [`analysis::run`] (what `hoist run` does: the cases, the sweep,
//! the convergence check, the design searches and the verdict per
//! criterion) or by the narrower [`analysis::simulate`],
//! [`analysis::sweep`] and [`analysis::optimize`]; [`report`] writes what
//! they return. The binary `hoist` (its command line in `src/cli/`, not
//! part of the library) only parses arguments, calls these and prints.
//!
//! Module map: [`study`] (input, and the data a validated study holds),
//! [`model`] (physics), [`solve`] (integration of one case), [`sweep`]
//! (load sweeps, resonance map, random phases, uncertainty bands),
//! [`limits`] (rope-tension checks), [`optimize`] (tolerances, preload
//! search, multi-variable design, external drivers), [`analysis`] (the
//! analyses and their verdicts), [`report`] and [`chart`] (Markdown/HTML,
//! figures, manifest), [`output`] (atomic file writing, CSV),
//! [`progress`] (progress reporting), [`error`] (the one error type).
//!
//! Physics and equation numbers follow `docs/model.md` (its §14 gives the
//! full references of the two source papers, [P16] and [P19]); the checks
//! are listed in `docs/validation.md`.

#![warn(missing_docs)]

pub mod analysis;
pub mod chart;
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
