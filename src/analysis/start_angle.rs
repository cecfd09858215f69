//! The worst start angle of a measured runout (docs/model.md eq. (63b)):
//! the trace fixes the phases between the orders, the sheave's angle θ₀
//! when a trip starts is free. At the governing case the exact worst over
//! θ₀, the maximum at each of a grid of θ₀ (from the same columns), the
//! trace's phases as fitted (θ₀ = 0) and the worst-phase bound.

use crate::error::Result;
use crate::solve::Case;
use crate::study::Study;

/// Start angles of the grid.
pub const GRID: usize = 72;

/// The start-angle scan of one case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StartAngleScan {
    /// The case, as the report names it.
    pub case: String,
    /// Its payload [kg].
    pub payload_kg: f64,
    /// The worst trip: max over θ₀ and the cycle [mm].
    pub worst_mm: f64,
    /// Its start angle θ₀ [°] in [0, 360).
    pub theta0_deg: f64,
    /// When [s].
    pub time_s: f64,
    /// The trace's phases as fitted, θ₀ = 0 [mm].
    pub fitted_phases_mm: f64,
    /// Every order at its own worst phase (the bound of any start angle) [mm].
    pub any_phases_mm: f64,
    /// (θ₀ [°], max over the cycle [mm]) on [`GRID`] angles.
    pub grid: Vec<(f64, f64)>,
}

/// Scan the start angle of `study`'s orders at `payload` [kg] (`case`
/// names it).
pub fn scan(study: &Study, case: &str, payload: f64) -> Result<StartAngleScan> {
    let orders = study.active_orders();
    let theta: Vec<f64> = (0..GRID)
        .map(|i| std::f64::consts::TAU * i as f64 / GRID as f64)
        .collect();
    let sets: Vec<Vec<f64>> = theta
        .iter()
        .map(|th| orders.iter().map(|o| o.phase + o.m as f64 * th).collect())
        .collect();
    let env = crate::solve::envelope::simulate_start_angle(study, &Case { payload, orders }, &sets)?;
    let sa = env.start_angle.expect("asked for");
    Ok(StartAngleScan {
        case: case.into(),
        payload_kg: payload,
        worst_mm: sa.max * 1e3,
        theta0_deg: sa.theta0_rad.to_degrees(),
        time_s: sa.time,
        fitted_phases_mm: env.study.max * 1e3,
        any_phases_mm: env.worst.max * 1e3,
        grid: theta
            .iter()
            .zip(&env.samples)
            .map(|(th, p)| (th.to_degrees(), p.max * 1e3))
            .collect(),
    })
}
