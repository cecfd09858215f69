//! `[analysis]` and `[sweep]`: the payloads and the load sweep.

use super::Checker;
use crate::error::Result;
use crate::model::excitation::Order;
use crate::study::file::StudyFile;

/// The payloads `hoist run` simulates (`analysis.loads_kg`; default the
/// ends of the payload range).
pub(super) fn analysis_loads(c: &Checker, raw: &StudyFile, payload_range: (f64, f64)) -> Result<Vec<f64>> {
    // Analysis.
    let analysis_loads = match raw.analysis.loads_kg.clone() {
        Some(v) if v.is_empty() => return c.fail("analysis.loads_kg", "[]", "must list at least one payload in kg"),
        Some(v) => {
            for (i, &x) in v.iter().enumerate() {
                c.non_negative(&format!("analysis.loads_kg[{i}]"), x)?;
            }
            v
        }
        None => {
            let mut v = vec![payload_range.0];
            if payload_range.1 > payload_range.0 {
                v.push(payload_range.1);
            }
            v
        }
    };

    Ok(analysis_loads)
}

pub(super) fn sweep_spec(
    c: &Checker,
    raw: &crate::study::file::SweepSection,
    payload_range: (f64, f64),
    full_payload: f64,
    orders: &[Order],
    max_speed: f64,
    sheave_radius: f64,
) -> Result<crate::study::SweepSpec> {
    let from = c.non_negative("sweep.load_from_kg", raw.load_from_kg.unwrap_or(payload_range.0))?;
    let to = c.non_negative("sweep.load_to_kg", raw.load_to_kg.unwrap_or(payload_range.1.max(from)))?;
    if to < from {
        return c.fail("sweep.load_to_kg", to, format!("must be ≥ sweep.load_from_kg = {from}"));
    }
    let default_step = if to > from { (to - from) / 100.0 } else { 1.0 };
    let step = c.positive("sweep.load_step_kg", raw.load_step_kg.unwrap_or(default_step))?;
    let count = ((to - from) / step + 1e-9).floor() as usize + 1;
    if count > 100_000 {
        return c.fail(
            "sweep.load_step_kg",
            step,
            format!("gives {count} loads; at most 100000"),
        );
    }
    let loads = crate::grid::uniform(from, to, step);
    let sweep_orders: Vec<u32> = match &raw.orders {
        Some(list) => {
            if list.is_empty() {
                return c.fail("sweep.orders", "[]", "must list at least one wobble order (1, 2, 3, …)");
            }
            let mut v = Vec::new();
            for (i, &m) in list.iter().enumerate() {
                v.push(c.in_range(&format!("sweep.orders[{i}]"), m, 1, 50)? as u32);
            }
            v
        }
        None => orders.iter().filter(|o| o.amplitude > 0.0).map(|o| o.m).collect(),
    };
    let amplitudes = match &raw.amplitudes_mm {
        Some(list) if list.is_empty() => {
            return c.fail("sweep.amplitudes_mm", "[]", "must list at least one amplitude in mm");
        }
        Some(list) => {
            let mut v = Vec::new();
            for (i, &a) in list.iter().enumerate() {
                v.push(c.positive(&format!("sweep.amplitudes_mm[{i}]"), a)? / 1e3);
            }
            v
        }
        // Default: the study's own wobble amplitude (the largest of its
        // orders), the amplitude the verdict judges.
        None => vec![orders.iter().map(|o| o.amplitude).fold(0.0, f64::max)],
    };
    let margin = c.positive("sweep.margin_percent", raw.margin_percent.unwrap_or(5.0))? / 100.0;
    if margin >= 1.0 {
        return c.fail("sweep.margin_percent", margin * 100.0, "must be below 100");
    }
    let frequency_load = c.non_negative(
        "sweep.frequency_load_kg",
        raw.frequency_load_kg.unwrap_or(payload_range.0.min(full_payload)),
    )?;
    // Default frequency axis: a quarter of the order-1 frequency at maximum
    // speed up to one order beyond the highest order.
    let w = |m: u32| crate::model::excitation::order_angular_frequency(m, max_speed, sheave_radius);
    let top_order = orders.iter().map(|o| o.m).max().unwrap_or(3);
    let (w_lo, w_hi) = c.axis(
        "sweep.frequency_from_rad_per_s",
        raw.frequency_from_rad_per_s.unwrap_or(0.25 * w(1)),
        "sweep.frequency_to_rad_per_s",
        raw.frequency_to_rad_per_s.unwrap_or(w(top_order + 1)),
    )?;
    let points = c.in_range(
        "sweep.frequency_points",
        raw.frequency_points.unwrap_or(300),
        2,
        100_000,
    )? as usize;
    let (v_lo, v_hi) = c.axis(
        "sweep.speed_from_m_per_s",
        raw.speed_from_m_per_s.unwrap_or(0.25 * max_speed),
        "sweep.speed_to_m_per_s",
        raw.speed_to_m_per_s.unwrap_or(2.0 * max_speed),
    )?;
    let phase_samples = c.in_range("sweep.phase_samples", raw.phase_samples.unwrap_or(0), 0, 10_000)? as u32;
    let combined = raw.combined.unwrap_or(true);
    if phase_samples > 0 && !(combined && sweep_orders.len() > 1) {
        return c.fail(
            "sweep.phase_samples",
            phase_samples,
            "samples the phases of the combined case: needs sweep.combined = true and at least two orders",
        );
    }
    let phase_seed = c.in_range("sweep.phase_seed", raw.phase_seed.unwrap_or(0), 0, i64::MAX)? as u64;
    Ok(crate::study::SweepSpec {
        loads,
        orders: sweep_orders,
        amplitudes,
        combined,
        margin,
        frequency_load,
        frequency_range: (w_lo, w_hi),
        frequency_points: points,
        speed_range: (v_lo, v_hi),
        phase_samples,
        phase_seed,
    })
}
