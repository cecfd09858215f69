//! `[criteria]` and the rope-tension criteria of `[hoist]`.

use super::Checker;
use crate::error::Result;
use crate::study::file::StudyFile;

/// The amplitude criterion and the convergence limit (`[criteria]`).
pub(super) struct Criteria {
    /// Rope spacing d [m].
    pub rope_spacing: f64,
    pub distance_proportion: Option<(f64, crate::study::ProportionOf)>,
    /// Amplitude threshold [m].
    pub amplitude_threshold: f64,
    /// Convergence limit [%].
    pub convergence_limit: f64,
    /// Wobble amplitudes of the tolerance curves [m].
    pub tolerance_curves: Vec<f64>,
    /// Required margin of a tolerance specification, a fraction.
    pub tolerance_margin: f64,
    /// Weights of the per-order tolerance plan, one per excited order.
    pub tolerance_weights: Vec<f64>,
}

pub(super) fn criteria(c: &Checker, raw: &StudyFile, excited: usize) -> Result<Criteria> {
    // Criteria.
    let rope_spacing = c.positive(
        "criteria.rope_spacing_mm",
        raw.criteria.rope_spacing_mm.unwrap_or(350.0),
    )? / 1e3;
    let distance_proportion = match (
        raw.criteria.distance_proportion_percent,
        raw.criteria.distance_proportion_of,
    ) {
        (Some(p), of) => {
            let p = c.positive("criteria.distance_proportion_percent", p)?;
            if p > 100.0 {
                return c.fail(
                    "criteria.distance_proportion_percent",
                    p,
                    "must be at most 100 (a percentage of the spacing)",
                );
            }
            Some((p / 100.0, of.unwrap_or(crate::study::ProportionOf::HalfSpacing)))
        }
        (None, Some(of)) => {
            return c.fail(
                "criteria.distance_proportion_of",
                format!("{of:?}"),
                "only applies with criteria.distance_proportion_percent",
            );
        }
        (None, None) => None,
    };
    let amplitude_threshold = match (raw.criteria.amplitude_threshold_mm, distance_proportion) {
        (Some(v), None) => c.positive("criteria.amplitude_threshold_mm", v)? / 1e3,
        (Some(v), Some(_)) => {
            return c.fail(
                "criteria.amplitude_threshold_mm",
                v,
                "give either criteria.amplitude_threshold_mm or criteria.distance_proportion_percent, not both (the proportion sets the threshold)",
            );
        }
        (None, Some((p, of))) => p * of.reference(rope_spacing),
        (None, None) => 0.5 * rope_spacing,
    };
    let convergence_limit = c.positive(
        "criteria.convergence_limit_percent",
        raw.criteria.convergence_limit_percent.unwrap_or(1.0),
    )?;
    if convergence_limit > 50.0 {
        return c.fail(
            "criteria.convergence_limit_percent",
            convergence_limit,
            "must be at most 50 (the largest relative change between N and 2N modes, and between rtol and rtol/10, in %)",
        );
    }
    let mut tolerance_curves = Vec::new();
    for (i, &b) in raw.criteria.tolerance_curve_amplitudes_mm.iter().flatten().enumerate() {
        tolerance_curves.push(c.positive(&format!("criteria.tolerance_curve_amplitudes_mm[{i}]"), b)? / 1e3);
    }
    if tolerance_curves.len() > 20 {
        return c.fail(
            "criteria.tolerance_curve_amplitudes_mm",
            format!("({} values)", tolerance_curves.len()),
            "at most 20 amplitudes",
        );
    }

    let margin = c.non_negative(
        "criteria.tolerance_margin_percent",
        raw.criteria.tolerance_margin_percent.unwrap_or(10.0),
    )?;
    if margin >= 100.0 {
        return c.fail(
            "criteria.tolerance_margin_percent",
            margin,
            "must be below 100 (a percentage of the amplitude threshold kept free)",
        );
    }
    let tolerance_weights = match &raw.criteria.tolerance_weights {
        None => vec![1.0; excited],
        Some(w) => {
            if w.len() != excited {
                return c.fail(
                    "criteria.tolerance_weights",
                    super::list(w),
                    format!("must give one weight per excited order ({excited})"),
                );
            }
            let mut out = Vec::new();
            for (i, &x) in w.iter().enumerate() {
                out.push(c.positive(&format!("criteria.tolerance_weights[{i}]"), x)?);
            }
            out
        }
    };

    Ok(Criteria {
        rope_spacing,
        distance_proportion,
        amplitude_threshold,
        convergence_limit,
        tolerance_curves,
        tolerance_margin: margin / 100.0,
        tolerance_weights,
    })
}

/// The wobble phases an amplitude verdict holds for (`criteria.phases`);
/// `traced`: the wobble is a measured runout trace (docs/model.md eq.
/// (10b)), whose start angle only the worst phases bound (eq. (63b)).
pub(super) fn phase_criterion(
    c: &Checker,
    kind: crate::study::HoistKind,
    phases: Option<crate::study::PhaseCriterion>,
    longitudinal_modes: usize,
    traced: bool,
) -> Result<crate::study::PhaseCriterion> {
    use crate::study::{HoistKind, PhaseCriterion};
    // A drum winder's transverse spans are linear in the wobble like the
    // friction catenary (docs/model.md eq. (51)); coupled to the
    // longitudinal chain they are not, and only the study's phases hold.
    let coupled = kind == HoistKind::DrumWinder && longitudinal_modes > 0;
    if traced && (phases == Some(PhaseCriterion::Study) || coupled) {
        // The trace fixes the phases between its orders, not the sheave's
        // angle when a trip starts: the study's phases would judge one
        // start angle (the gauge's zero) among many.
        let (field, given) = if coupled {
            ("vertical.longitudinal_modes", longitudinal_modes.to_string())
        } else {
            ("criteria.phases", "\"study\"".to_string())
        };
        return c.fail(
            field,
            given,
            if coupled {
                format!(
                    "a measured runout trace fixes the phases between its orders but not the sheave's angle when a trip starts, so only the worst phases judge every trip; vertical.longitudinal_modes = {longitudinal_modes} allows the study's phases only: set vertical.longitudinal_modes = 0, or give excitation.amplitudes_mm instead of the trace"
                )
            } else {
                "a measured runout trace fixes the phases between its orders but not the sheave's angle when a trip starts, so the study's phases would judge one start angle (the gauge's zero) among many: give \"worst\" (the default), which bounds every start angle; the report gives the worst start angle of the measured sheave beside it".to_string()
            },
        );
    }
    Ok(match phases {
        Some(PhaseCriterion::Worst) if coupled => {
            return c.fail(
                "criteria.phases",
                "\"worst\"",
                format!(
                    "the exact worst-phase envelope needs spans linear in the wobble; vertical.longitudinal_modes = {longitudinal_modes} couples the longitudinal chain, whose strain is quadratic in the lateral slope: give \"study\", or set vertical.longitudinal_modes = 0"
                ),
            );
        }
        Some(p) => p,
        None if coupled => PhaseCriterion::Study,
        None => PhaseCriterion::Worst,
    })
}

/// The rope-tension criteria of `[criteria]`.
pub(super) fn tension_limits(
    c: &Checker,
    hoist: &crate::study::file::HoistSection,
    raw: &crate::study::file::CriteriaSection,
    kind: crate::study::HoistKind,
) -> Result<crate::study::limits::TensionLimits> {
    use crate::study::limits::{SafetySource, StaticReading, TensionLimits};
    use crate::study::safety_rules as rules;
    let fb = raw
        .rope_minimum_breaking_force_n
        .map(|v| c.positive("criteria.rope_minimum_breaking_force_n", v))
        .transpose()?;
    let safety = match (&raw.safety_factor_rule, raw.required_safety_factor) {
        (Some(_), Some(n)) => {
            return c.fail(
                "criteria.required_safety_factor",
                n,
                "give either criteria.safety_factor_rule or criteria.required_safety_factor, not both",
            );
        }
        (Some(id), None) => {
            let table = rules::table()?;
            let Some(rule) = table.iter().find(|r| &r.id == id) else {
                let ids: Vec<&str> = table.iter().map(|r| r.id.as_str()).collect();
                return c.fail(
                    "criteria.safety_factor_rule",
                    format!("{id:?}"),
                    format!("must be one of the rule table's ids: {}", ids.join(", ")),
                );
            };
            let kind_name = match kind {
                crate::study::HoistKind::Friction => "friction",
                crate::study::HoistKind::DrumWinder => "drum_winder",
            };
            if rule.winder != kind_name {
                return c.fail(
                    "criteria.safety_factor_rule",
                    format!("{id:?}"),
                    format!("is a rule for {} hoists, but hoist.kind = {kind_name:?}", rule.winder),
                );
            }
            Some(SafetySource::Rule(rule.clone()))
        }
        (None, Some(n)) => {
            let n = c.positive("criteria.required_safety_factor", n)?;
            if n < 1.0 {
                return c.fail("criteria.required_safety_factor", n, "must be ≥ 1");
            }
            Some(SafetySource::Given { factor: n })
        }
        (None, None) => None,
    };
    match (fb, &safety) {
        (None, Some(_)) => {
            return c.fail(
                "criteria.rope_minimum_breaking_force_n",
                "(missing)",
                "required with a safety factor rule or required_safety_factor (the factor is F_b ÷ rope tension)",
            );
        }
        (Some(v), None) => {
            return c.fail(
                "criteria.rope_minimum_breaking_force_n",
                v,
                "needs criteria.safety_factor_rule or criteria.required_safety_factor to check against",
            );
        }
        _ => {}
    }
    let reading = raw.static_tension_reading.unwrap_or(StaticReading::SideTotal);
    let permitted_static_tension = raw
        .permitted_static_tension_n
        .map(|v| {
            c.positive("criteria.permitted_static_tension_n", v)
                .map(|v| (v, reading))
        })
        .transpose()?;
    if raw.static_tension_reading.is_some() && permitted_static_tension.is_none() {
        return c.fail(
            "criteria.static_tension_reading",
            format!("{reading:?}"),
            "only applies with criteria.permitted_static_tension_n",
        );
    }
    let permitted_difference = raw
        .permitted_static_tension_difference_n
        .map(|v| c.positive("criteria.permitted_static_tension_difference_n", v))
        .transpose()?;
    let (slip, other_side, counterweight_mass) = slip_spec(c, hoist, raw, kind)?;
    Ok(TensionLimits {
        minimum_breaking_force: fb,
        safety,
        permitted_static_tension,
        permitted_difference,
        slip,
        other_side,
        counterweight_mass,
    })
}

/// The friction drive of `[hoist]` and the slip factors of `[criteria]`
/// (docs/model.md eq. (46)): μ and α together, the factors only with them,
/// friction hoists only.
fn slip_spec(
    c: &Checker,
    hoist: &crate::study::file::HoistSection,
    raw: &crate::study::file::CriteriaSection,
    kind: crate::study::HoistKind,
) -> Result<(
    Option<crate::study::limits::SlipSpec>,
    crate::study::limits::OtherSide,
    f64,
)> {
    use crate::study::limits::{OtherSide, SlipSpec};
    let drive = [
        (
            "hoist.pulley_friction_coefficient",
            hoist.pulley_friction_coefficient.is_some(),
        ),
        ("hoist.wrap_angle_deg", hoist.wrap_angle_deg.is_some()),
        ("hoist.other_side", hoist.other_side.is_some()),
        ("hoist.counterweight_mass_kg", hoist.counterweight_mass_kg.is_some()),
        (
            "criteria.required_static_slip_factor",
            raw.required_static_slip_factor.is_some(),
        ),
        (
            "criteria.required_dynamic_slip_factor",
            raw.required_dynamic_slip_factor.is_some(),
        ),
    ];
    let Some((first, _)) = drive.iter().find(|d| d.1) else {
        return Ok((None, OtherSide::EmptyConveyance, 0.0));
    };
    if kind == crate::study::HoistKind::DrumWinder {
        return c.fail(
            first,
            "(given)",
            "the friction drive and the other side of the pulley belong to a Koepe hoist; a drum winder has neither",
        );
    }
    // The other side: also used by the tension difference, so it stands
    // without the friction keys.
    let other_side = hoist.other_side.unwrap_or(OtherSide::EmptyConveyance);
    let counterweight_mass = match (other_side, hoist.counterweight_mass_kg) {
        (OtherSide::Counterweight, Some(m)) => c.positive("hoist.counterweight_mass_kg", m)?,
        (OtherSide::Counterweight, None) => {
            return c.fail(
                "hoist.counterweight_mass_kg",
                "(missing)",
                "required with hoist.other_side = \"counterweight\"",
            );
        }
        (_, Some(m)) => {
            return c.fail(
                "hoist.counterweight_mass_kg",
                m,
                "only applies with hoist.other_side = \"counterweight\"",
            );
        }
        (_, None) => 0.0,
    };
    let friction_keys = drive
        .iter()
        .filter(|d| !d.0.contains("other_side") && !d.0.contains("counterweight"));
    let Some((first, _)) = friction_keys.clone().find(|d| d.1) else {
        return Ok((None, other_side, counterweight_mass));
    };
    let (Some(mu), Some(alpha)) = (hoist.pulley_friction_coefficient, hoist.wrap_angle_deg) else {
        let missing = if hoist.pulley_friction_coefficient.is_none() {
            "hoist.pulley_friction_coefficient"
        } else {
            "hoist.wrap_angle_deg"
        };
        return c.fail(
            missing,
            "(missing)",
            format!("required with {first}: the slip check needs the friction coefficient μ and the wrap angle α"),
        );
    };
    let mu = c.positive("hoist.pulley_friction_coefficient", mu)?;
    if mu > 1.0 {
        return c.fail(
            "hoist.pulley_friction_coefficient",
            mu,
            "must be at most 1 (rope on a pulley liner: about 0.2–0.25)",
        );
    }
    let alpha = c.positive("hoist.wrap_angle_deg", alpha)?;
    if alpha > 720.0 {
        return c.fail("hoist.wrap_angle_deg", alpha, "must be at most 720 degrees");
    }
    let factor = |field: &str, v: Option<f64>| -> Result<Option<f64>> {
        match v {
            Some(v) => {
                let v = c.positive(field, v)?;
                if v < 1.0 {
                    return c.fail(field, v, "must be ≥ 1 (a safety factor against slip)");
                }
                Ok(Some(v))
            }
            None => Ok(None),
        }
    };
    let spec = SlipSpec {
        friction_coefficient: mu,
        wrap_angle: alpha.to_radians(),
        required_static: factor("criteria.required_static_slip_factor", raw.required_static_slip_factor)?,
        required_dynamic: factor(
            "criteria.required_dynamic_slip_factor",
            raw.required_dynamic_slip_factor,
        )?,
    };
    Ok((Some(spec), other_side, counterweight_mass))
}

/// `hoist.drum_rope_width_m` [m] and `criteria.max_fleet_angle_deg` [rad]
/// (docs/model.md eq. (59)); the limit defaults to 1.5°.
pub(super) fn fleet_angle_inputs(
    c: &Checker,
    hoist: &crate::study::file::HoistSection,
    criteria: &crate::study::file::CriteriaSection,
) -> Result<(Option<f64>, f64)> {
    let width = match hoist.drum_rope_width_m {
        None => None,
        Some(_) if hoist.kind == crate::study::HoistKind::Friction => {
            return c.fail(
                "hoist.drum_rope_width_m",
                "(given)",
                "applies to drum winders only (a friction hoist's rope does not travel across a drum)",
            );
        }
        Some(w) => {
            let w = c.positive("hoist.drum_rope_width_m", w)?;
            if w > 20.0 {
                return c.fail("hoist.drum_rope_width_m", w, "must be at most 20 m");
            }
            Some(w)
        }
    };
    let limit = match (criteria.max_fleet_angle_deg, width) {
        (Some(a), None) => {
            return c.fail(
                "criteria.max_fleet_angle_deg",
                a,
                "only applies with hoist.drum_rope_width_m (the fleet angle follows from the drum's rope width and the catenary length)",
            );
        }
        (Some(a), Some(_)) => {
            let a = c.positive("criteria.max_fleet_angle_deg", a)?;
            if a >= 10.0 {
                return c.fail("criteria.max_fleet_angle_deg", a, "must be below 10 degrees");
            }
            a
        }
        (None, _) => 1.5,
    };
    Ok((width, limit.to_radians()))
}
