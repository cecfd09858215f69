//! `[excitation]`, `[model]`, `[vertical]` modes and `[solver]`.

use super::{Checker, list};
use crate::error::Result;
use crate::model::excitation::{Order, PhaseLaw};
use crate::model::motion::Profile;
use crate::study::SolverOptions;
use crate::study::file::StudyFile;

/// The wobble orders and the phase law (`[excitation]`).
pub(super) fn excitation(c: &Checker, raw: &StudyFile) -> Result<(Vec<Order>, PhaseLaw)> {
    // Excitation.
    let amps = &raw.excitation.amplitudes_mm;
    if amps.is_empty() {
        return c.fail(
            "excitation.amplitudes_mm",
            "[]",
            "must list at least one order's amplitude (order 1 first) in mm",
        );
    }
    let phases = raw.excitation.phases_deg.clone().unwrap_or_default();
    if phases.len() > amps.len() {
        return c.fail(
            "excitation.phases_deg",
            list(&phases),
            format!(
                "must have at most one phase per order ({} amplitudes given)",
                amps.len()
            ),
        );
    }
    let mut orders = Vec::with_capacity(amps.len());
    for (i, &a) in amps.iter().enumerate() {
        let a = c.non_negative(&format!("excitation.amplitudes_mm[{i}]"), a)?;
        let phase = match phases.get(i) {
            Some(&p) if p.is_finite() && p.abs() <= 360.0 => p.to_radians(),
            Some(&p) => {
                return c.fail(
                    &format!("excitation.phases_deg[{i}]"),
                    p,
                    "must be a finite angle from −360 to 360 degrees",
                );
            }
            None => 0.0,
        };
        orders.push(Order {
            m: i as u32 + 1,
            amplitude: a / 1e3,
            phase,
        });
    }
    if orders.iter().all(|o| o.amplitude == 0.0) {
        return c.fail(
            "excitation.amplitudes_mm",
            list(amps),
            "at least one amplitude must be > 0",
        );
    }
    if amps.len() > 50 {
        return c.fail(
            "excitation.amplitudes_mm",
            format!("({} values)", amps.len()),
            "at most 50 orders",
        );
    }
    let phase_law = raw.excitation.phase_law.unwrap_or(PhaseLaw::RopeTravel);

    Ok((orders, phase_law))
}

/// The Galerkin models and the integrator (`[model]`, `[vertical]` modes,
/// `[solver]`).
pub(super) struct ModelAndSolver {
    /// Catenary sine modes N.
    pub modes: usize,
    /// Vertical-rope modes (0: the mode-count rule decides).
    pub vertical_modes: usize,
    /// Modal damping ratio ζ.
    pub damping_ratio: f64,
    pub solver: SolverOptions,
}

pub(super) fn model_and_solver(c: &Checker, raw: &StudyFile, profile: &Profile) -> Result<ModelAndSolver> {
    // Model and solver.
    let modes = c.in_range("model.modes", raw.model.modes.unwrap_or(10), 1, 200)? as usize;
    let vertical_modes = match raw.vertical.modes {
        Some(n) => c.in_range("vertical.modes", n, 1, 200)? as usize,
        None => 0, // resolved below by the mode-count rule of docs/model.md §7
    };
    let damping_ratio = c.damping_ratio(raw.model.modal_damping_ratio.unwrap_or(0.0))?;
    let rtol = c.rtol(raw.solver.rtol.unwrap_or(1e-8))?;
    let atol = match raw.solver.atol_mm {
        Some(v) => Some(c.positive("solver.atol_mm", v)? / 1e3),
        None => None,
    };
    let output_interval = c.positive("solver.output_interval_s", raw.solver.output_interval_s.unwrap_or(0.01))?;
    if output_interval > profile.duration() {
        return c.fail(
            "solver.output_interval_s",
            output_interval,
            format!("must not exceed the cycle time {:.3} s", profile.duration()),
        );
    }

    Ok(ModelAndSolver {
        modes,
        vertical_modes,
        damping_ratio,
        solver: SolverOptions {
            rtol,
            atol,
            output_interval,
            exact_constant_speed: raw.solver.constant_speed_stage
                != Some(crate::study::file::ConstantSpeedStage::TimeStepping),
            magnus_accelerating_stages: raw.solver.accelerating_stages
                == Some(crate::study::file::AcceleratingStages::Magnus),
        },
    })
}
