//! `[design]`: the design variables, bounds and costs.

use super::{Checker, list};
use crate::error::Result;
use crate::model::excitation::Order;

/// Bounds written as [lower, upper].
fn bounds(c: &Checker, field: &str, v: &[f64], positive: bool) -> Result<(f64, f64)> {
    let [lo, hi] = v else {
        return c.fail(field, list(v), "must have two values: [lower, upper]");
    };
    let check = |i: usize, x: f64| {
        let f = format!("{field}[{i}]");
        if positive {
            c.positive(&f, x)
        } else {
            c.non_negative(&f, x)
        }
    };
    let (lo, hi) = (check(0, *lo)?, check(1, *hi)?);
    if hi < lo {
        return c.fail(field, list(v), "must be [lower, upper] with upper ≥ lower");
    }
    Ok((lo, hi))
}

/// Keys of `[design]` that only one hoist kind has: a drum winder has no
/// preload, payload range or catenary length of its own (the catenary
/// follows from the head-sheave position, docs/model.md eq. (58)); a
/// friction hoist has no head-sheave position or wobble-amplitude list.
pub(super) fn design_keys_for_kind(
    c: &Checker,
    raw: &crate::study::file::DesignSection,
    kind: crate::study::HoistKind,
) -> Result<()> {
    let (present, why): (Vec<(&str, bool)>, &str) = match kind {
        crate::study::HoistKind::DrumWinder => (
            vec![
                ("design.added_preload_kg", raw.added_preload_kg.is_some()),
                ("design.preload_step_kg", raw.preload_step_kg.is_some()),
                ("design.preload_tolerance_kg", raw.preload_tolerance_kg.is_some()),
                ("design.cost_per_tonne_preload", raw.cost_per_tonne_preload.is_some()),
                ("design.catenary_length_m", raw.catenary_length_m.is_some()),
                ("design.cost_per_m_catenary", raw.cost_per_m_catenary.is_some()),
                ("design.load_step_kg", raw.load_step_kg.is_some()),
                ("design.thresholds_mm", raw.thresholds_mm.is_some()),
                ("design.orders", raw.orders.is_some()),
            ],
            "a friction-hoist key: a drum winder's design varies the head-sheave position (design.sheave_height_m, design.sheave_distance_m), design.max_speed_m_per_s and design.tolerance_mm, against the study's threshold with all orders together",
        ),
        crate::study::HoistKind::Friction => (
            vec![
                ("design.sheave_height_m", raw.sheave_height_m.is_some()),
                ("design.sheave_distance_m", raw.sheave_distance_m.is_some()),
                ("design.wobble_amplitudes_mm", raw.wobble_amplitudes_mm.is_some()),
                (
                    "design.cost_per_m_sheave_height",
                    raw.cost_per_m_sheave_height.is_some(),
                ),
                (
                    "design.cost_per_m_sheave_distance",
                    raw.cost_per_m_sheave_distance.is_some(),
                ),
                ("design.cost_per_mm_tolerance", raw.cost_per_mm_tolerance.is_some()),
                ("design.check_speed_percent", raw.check_speed_percent.is_some()),
                ("design.check_position_m", raw.check_position_m.is_some()),
            ],
            "a drum-winder key: a friction hoist's design varies design.added_preload_kg, design.catenary_length_m and design.max_speed_m_per_s",
        ),
    };
    match present.iter().find(|(_, p)| *p) {
        Some((field, _)) => c.fail(field, "(given)", why),
        None => Ok(()),
    }
}

/// The drum-winder part of `[design]` (docs/model.md §12, eqs. (58)–(60)).
pub(super) fn winder_design(
    c: &Checker,
    raw: &crate::study::file::DesignSection,
    orders: &[Order],
    spec: &mut crate::study::DesignSpec,
) -> Result<()> {
    spec.sheave_height_range = raw
        .sheave_height_m
        .as_deref()
        .map(|v| bounds(c, "design.sheave_height_m", v, true))
        .transpose()?;
    spec.sheave_distance_range = raw
        .sheave_distance_m
        .as_deref()
        .map(|v| bounds(c, "design.sheave_distance_m", v, true))
        .transpose()?;
    spec.tolerance_variable = raw.tolerance_mm.is_some();
    let active: Vec<f64> = orders.iter().map(|o| o.amplitude).filter(|&a| a > 0.0).collect();
    let equal = active.windows(2).all(|w| (w[0] - w[1]).abs() <= 1e-12 * w[0].max(w[1]));
    if spec.tolerance_variable && !equal {
        return c.fail(
            "design.tolerance_mm",
            list(raw.tolerance_mm.as_deref().unwrap_or_default()),
            format!(
                "the tolerance variable sets one amplitude B on every order; the study's excitation.amplitudes_mm differ ({}): make them equal or leave design.tolerance_mm out",
                list(&active.iter().map(|a| a * 1e3).collect::<Vec<_>>())
            ),
        );
    }
    if let Some(v) = raw.wobble_amplitudes_mm.as_deref() {
        if spec.tolerance_variable {
            return c.fail(
                "design.wobble_amplitudes_mm",
                list(v),
                "give either design.wobble_amplitudes_mm (searches at fixed tolerances) or design.tolerance_mm (the tolerance as a variable), not both",
            );
        }
        if v.is_empty() || v.len() > 10 {
            return c.fail(
                "design.wobble_amplitudes_mm",
                list(v),
                "must list 1 to 10 amplitudes in mm",
            );
        }
        for (i, &b) in v.iter().enumerate() {
            let b = c.positive(&format!("design.wobble_amplitudes_mm[{i}]"), b)?;
            if b > 1000.0 {
                return c.fail(
                    &format!("design.wobble_amplitudes_mm[{i}]"),
                    b,
                    "must be at most 1000 mm",
                );
            }
            spec.wobble_amplitudes.push(b / 1e3);
        }
    }
    let weight = |field: &str, v: Option<f64>, default: f64| c.non_negative(field, v.unwrap_or(default));
    spec.cost.per_tonne_preload = 0.0;
    spec.cost.per_m_catenary = 0.0;
    spec.cost.per_m_sheave_height = weight("design.cost_per_m_sheave_height", raw.cost_per_m_sheave_height, 1.0)?;
    spec.cost.per_m_sheave_distance = weight("design.cost_per_m_sheave_distance", raw.cost_per_m_sheave_distance, 1.0)?;
    spec.cost.per_mm_tolerance = weight("design.cost_per_mm_tolerance", raw.cost_per_mm_tolerance, 10.0)?;
    let pct = c.non_negative("design.check_speed_percent", raw.check_speed_percent.unwrap_or(1.0))?;
    if pct > 20.0 {
        return c.fail("design.check_speed_percent", pct, "must be at most 20 (%)");
    }
    spec.check_speed_fraction = pct / 100.0;
    let dx = c.non_negative("design.check_position_m", raw.check_position_m.unwrap_or(0.5))?;
    if dx > 10.0 {
        return c.fail("design.check_position_m", dx, "must be at most 10 m");
    }
    spec.check_position = dx;
    Ok(())
}

/// The multi-variable search's first grid (`design.contour_points` on each
/// of the first two searched variables, 3 on the others) and the study's
/// design fit in `design.max_evaluations`.
pub(super) fn grid_fits_budget(
    c: &Checker,
    kind: crate::study::HoistKind,
    spec: &crate::study::DesignSpec,
) -> Result<()> {
    let searched = if kind == crate::study::HoistKind::DrumWinder {
        [spec.sheave_distance_range, spec.speed_range, spec.sheave_height_range]
            .iter()
            .filter(|r| r.is_some())
            .count()
    } else {
        [spec.catenary_length_range, spec.speed_range]
            .iter()
            .filter(|r| r.is_some())
            .count()
    };
    let n = spec.contour_points;
    let grid: usize = spec.grid_points(searched).iter().product();
    if searched > 0 && grid + 1 > spec.max_evaluations {
        return c.fail(
            "design.max_evaluations",
            spec.max_evaluations,
            format!(
                "must be at least {}: the study's design and the search's first grid of {grid} designs ({n} on each of the first two variables, 3 on a third; `design.contour_points`)",
                grid + 1
            ),
        );
    }
    Ok(())
}

/// The `[design]` section with defaults.
pub(super) fn design_spec(
    c: &Checker,
    raw: &crate::study::file::DesignSection,
    amplitude_threshold: f64,
    orders: &[Order],
    payload_range: (f64, f64),
) -> Result<crate::study::DesignSpec> {
    let preload_range = raw
        .added_preload_kg
        .as_deref()
        .map(|v| bounds(c, "design.added_preload_kg", v, false))
        .transpose()?;
    let catenary_length_range = raw
        .catenary_length_m
        .as_deref()
        .map(|v| bounds(c, "design.catenary_length_m", v, true))
        .transpose()?;
    let speed_range = raw
        .max_speed_m_per_s
        .as_deref()
        .map(|v| bounds(c, "design.max_speed_m_per_s", v, true))
        .transpose()?;
    let (tlo, thi) = match raw.tolerance_mm.as_deref() {
        Some(v) => bounds(c, "design.tolerance_mm", v, true)?,
        None => (0.01, 10.0),
    };
    let thresholds = match raw.thresholds_mm.as_deref() {
        None => vec![amplitude_threshold],
        Some([]) => return c.fail("design.thresholds_mm", "[]", "must list at least one threshold in mm"),
        Some(v) => {
            let mut t = Vec::new();
            for (i, &x) in v.iter().enumerate() {
                t.push(c.positive(&format!("design.thresholds_mm[{i}]"), x)? / 1e3);
            }
            t
        }
    };
    let active: Vec<u32> = orders.iter().filter(|o| o.amplitude > 0.0).map(|o| o.m).collect();
    let mut design_orders = Vec::new();
    for (i, &m) in raw.orders.iter().flatten().enumerate() {
        let field = format!("design.orders[{i}]");
        let m = c.in_range(&field, m, 1, 50)? as u32;
        if !active.contains(&m) {
            return c.fail(
                &field,
                m,
                format!("must be an order with a non-zero excitation amplitude: {active:?}"),
            );
        }
        design_orders.push(m);
    }
    let preload_step = c.positive("design.preload_step_kg", raw.preload_step_kg.unwrap_or(1000.0))?;
    if let Some((lo, hi)) = preload_range {
        let points = (hi - lo) / preload_step;
        if points > 1000.0 {
            return c.fail(
                "design.preload_step_kg",
                preload_step,
                format!(
                    "the coarse scan of design.added_preload_kg would need {:.0} load sweeps; at most 1000",
                    points.ceil() + 1.0
                ),
            );
        }
    }
    let weight = |field: &str, v: Option<f64>, default: f64| c.non_negative(field, v.unwrap_or(default));
    let span = payload_range.1 - payload_range.0;
    Ok(crate::study::DesignSpec {
        preload_range,
        preload_step,
        preload_tolerance: c.positive("design.preload_tolerance_kg", raw.preload_tolerance_kg.unwrap_or(10.0))?,
        catenary_length_range,
        speed_range,
        tolerance_range: (tlo / 1e3, thi / 1e3),
        thresholds,
        orders: design_orders,
        cost: crate::study::CostWeights {
            per_tonne_preload: weight("design.cost_per_tonne_preload", raw.cost_per_tonne_preload, 1.0)?,
            per_m_catenary: weight("design.cost_per_m_catenary", raw.cost_per_m_catenary, 1.0)?,
            per_m_per_s_speed_loss: weight(
                "design.cost_per_m_per_s_speed_loss",
                raw.cost_per_m_per_s_speed_loss,
                10.0,
            )?,
            per_m_sheave_height: 0.0,
            per_m_sheave_distance: 0.0,
            per_mm_tolerance: 0.0,
        },
        load_step: c.positive(
            "design.load_step_kg",
            raw.load_step_kg.unwrap_or(if span > 0.0 { span / 100.0 } else { 1.0 }),
        )?,
        contour_points: c.in_range("design.contour_points", raw.contour_points.unwrap_or(9), 2, 101)? as usize,
        max_evaluations: c.in_range("design.max_evaluations", raw.max_evaluations.unwrap_or(400), 4, 10_000)? as usize,
        length_resolution: c.positive("design.resolution_m", raw.resolution_m.unwrap_or(0.05))?,
        speed_resolution: c.positive(
            "design.speed_resolution_m_per_s",
            raw.speed_resolution_m_per_s.unwrap_or(0.05),
        )?,
        sheave_height_range: None,
        sheave_distance_range: None,
        tolerance_variable: false,
        wobble_amplitudes: Vec::new(),
        check_speed_fraction: 0.0,
        check_position: 0.0,
    })
}
