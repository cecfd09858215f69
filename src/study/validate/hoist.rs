//! `[hoist]`, `[rope]`, `[conveyance]`, `[cycle]`, `[catenary]` and
//! `[sheave]`: the ropes, the cycle and the geometry.

use super::{Checker, list};
use crate::error::Result;
use crate::model::motion::Profile;
use crate::model::span::FarEnd;
use crate::model::tension::{Direction, RopeSystem, TensionLaw};
use crate::study::file::{CycleSection, ProfileKind, StudyFile};

/// The ropes, the conveyance and payload, and the hoisting cycle
/// (`[hoist]`, `[rope]`, `[conveyance]`, `[cycle]`).
pub(super) struct HoistAndCycle {
    /// Axial stiffness EA of a head rope [N].
    pub ea: f64,
    /// Full payload [kg].
    pub full_payload: f64,
    /// Operating payload range [kg].
    pub payload_range: (f64, f64),
    pub profile: Profile,
    pub ropes: RopeSystem,
    /// Shortest vertical rope length allowed l_min [m].
    pub minimum_vertical_length: f64,
}

pub(super) fn hoist_and_cycle(c: &Checker, raw: &StudyFile) -> Result<HoistAndCycle> {
    // Hoist and ropes.
    let head_ropes = c.in_range("hoist.head_ropes", raw.hoist.head_ropes, 1, 64)? as u32;
    let tail_ropes = c.in_range("hoist.tail_ropes", raw.hoist.tail_ropes, 0, 64)? as u32;
    let g = c.positive("hoist.gravity_m_per_s2", raw.hoist.gravity_m_per_s2.unwrap_or(9.81))?;
    let rho = c.positive("rope.linear_density_kg_per_m", raw.rope.linear_density_kg_per_m)?;
    let ea = c.positive("rope.axial_stiffness_n", raw.rope.axial_stiffness_n)?;
    let rho_tail = match (tail_ropes, raw.rope.tail_linear_density_kg_per_m) {
        (0, None) => 0.0,
        (n, Some(v)) => c.tail_density(n, v)?,
        (_, None) => {
            return c.fail(
                "rope.tail_linear_density_kg_per_m",
                "(missing)",
                "required when hoist.tail_ropes > 0",
            );
        }
    };

    // Conveyance and payload.
    let conveyance_mass = c.positive("conveyance.self_mass_kg", raw.conveyance.self_mass_kg)?;
    let full_payload = c.non_negative("conveyance.full_payload_kg", raw.conveyance.full_payload_kg)?;
    let payload_range = match raw.conveyance.payload_range_kg.as_deref() {
        None => (0.0, full_payload),
        Some([lo, hi]) => {
            let lo = c.non_negative("conveyance.payload_range_kg[0]", *lo)?;
            let hi = c.non_negative("conveyance.payload_range_kg[1]", *hi)?;
            if hi < lo {
                return c.fail(
                    "conveyance.payload_range_kg",
                    list(&[lo, hi]),
                    "must be [min, max] with max ≥ min",
                );
            }
            (lo, hi)
        }
        Some(other) => {
            return c.fail(
                "conveyance.payload_range_kg",
                list(other),
                "must have two values: [min_kg, max_kg]",
            );
        }
    };

    // Hoisting cycle.
    let profile = profile(c, &raw.cycle)?;
    let direction = raw.cycle.direction.unwrap_or(Direction::Lifting);
    let lv0 = c.positive(
        "cycle.initial_vertical_rope_length_m",
        raw.cycle.initial_vertical_rope_length_m,
    )?;
    let lt0 = match (tail_ropes, raw.cycle.initial_tail_rope_length_m) {
        (_, Some(v)) => c.non_negative("cycle.initial_tail_rope_length_m", v)?,
        (0, None) => 0.0,
        (_, None) => {
            return c.fail(
                "cycle.initial_tail_rope_length_m",
                "(missing)",
                "required when hoist.tail_ropes > 0: the tail rope's length l_t0 at t = 0 [m]",
            );
        }
    };
    let travel = profile.travel();
    let ropes = RopeSystem {
        head_ropes,
        tail_ropes,
        rho,
        rho_tail,
        g,
        conveyance_mass,
        vertical_length0: lv0,
        tail_length0: lt0,
        direction,
        tension_factor: 1.0,
    };
    if ropes.vertical_length(travel) <= 0.0 {
        return c.fail(
            "cycle.initial_vertical_rope_length_m",
            lv0,
            format!("the cycle travels {travel:.3} m while lifting, so the vertical rope must start longer than that"),
        );
    }
    let minimum_vertical_length = c.positive(
        "cycle.minimum_vertical_rope_length_m",
        raw.cycle.minimum_vertical_rope_length_m.unwrap_or(10.0),
    )?;
    let shortest = ropes.vertical_length(0.0).min(ropes.vertical_length(travel));
    if shortest < minimum_vertical_length * (1.0 - 1e-6) {
        return c.fail(
            "cycle.initial_vertical_rope_length_m",
            lv0,
            format!(
                "the vertical rope would shorten to {shortest:.3} m during the cycle (travel {travel:.3} m, {}), below cycle.minimum_vertical_rope_length_m = {minimum_vertical_length} m (docs/model.md §3: the 1/l terms blow up as l → 0)",
                direction.name()
            ),
        );
    }
    if tail_ropes > 0 && ropes.tail_length(travel) < 0.0 {
        return c.fail(
            "cycle.initial_tail_rope_length_m",
            lt0,
            format!("the cycle travels {travel:.3} m while lowering, so the tail rope must start at least that long"),
        );
    }

    Ok(HoistAndCycle {
        ea,
        full_payload,
        payload_range,
        profile,
        ropes,
        minimum_vertical_length,
    })
}

/// The catenary, the sheave, the rope tension factors and the conveyance's
/// roller guides (`[catenary]`, `[sheave]`, `[conveyance]` guides,
/// `[vertical]` end).
pub(super) struct Geometry {
    /// Catenary length L_c [m].
    pub catenary_length: f64,
    pub tension_law: TensionLaw,
    /// Rope tension deviation d (a fraction).
    pub rope_tension_deviation: f64,
    pub rope_tension_factors: Vec<f64>,
    /// Head-sheave radius R [m].
    pub sheave_radius: f64,
    /// Catenary slope θ [deg].
    pub angle_deg: f64,
    /// Sheave inertia J_s [kg·m²].
    pub sheave_inertia: Option<f64>,
    /// Roller-guide stiffness k [N/m].
    pub guide_stiffness: Option<f64>,
    /// Roller-guide damping c [N·s/m].
    pub guide_damping: f64,
    pub vertical_end: FarEnd,
}

pub(super) fn geometry(c: &Checker, raw: &StudyFile, head_ropes: u32) -> Result<Geometry> {
    // Catenary and sheave.
    let catenary_length = c.positive("catenary.length_m", raw.catenary.length_m)?;
    let tension_law = raw.catenary.tension_law.unwrap_or(TensionLaw::TopOfVerticalRope);
    let rope_tension_deviation = tension_deviation(c, raw)?;
    let rope_tension_factors = measured_factors(c, raw, head_ropes)?;
    let sheave_radius = 0.5 * c.positive("sheave.diameter_m", raw.sheave.diameter_m)?;
    let angle_deg = raw.catenary.angle_deg.unwrap_or(0.0);
    if !(angle_deg.is_finite() && (0.0..90.0).contains(&angle_deg)) {
        return c.fail(
            "catenary.angle_deg",
            angle_deg,
            "must be ≥ 0 and < 90 (the catenary's slope to the horizontal, degrees)",
        );
    }
    let sheave_inertia = match raw.sheave.inertia_kg_m2 {
        Some(j) => Some(c.positive("sheave.inertia_kg_m2", j)?),
        None => None,
    };
    let guide_stiffness = match raw.conveyance.guide_stiffness_n_per_m {
        Some(k) => Some(c.non_negative("conveyance.guide_stiffness_n_per_m", k)?),
        None => None,
    };
    let guide_damping = c.non_negative(
        "conveyance.guide_damping_n_s_per_m",
        raw.conveyance.guide_damping_n_s_per_m.unwrap_or(0.0),
    )?;
    let vertical_end = raw.vertical.conveyance_end.unwrap_or(if guide_stiffness.is_some() {
        FarEnd::Guided
    } else {
        FarEnd::Clamped
    });
    if vertical_end == FarEnd::Guided && guide_stiffness.is_none() {
        return c.fail(
            "conveyance.guide_stiffness_n_per_m",
            "(missing)",
            "required when vertical.conveyance_end = \"guided\" (the roller-guide spring, N/m; 0 for a free conveyance)",
        );
    }

    Ok(Geometry {
        catenary_length,
        tension_law,
        rope_tension_deviation,
        rope_tension_factors,
        sheave_radius,
        angle_deg,
        sheave_inertia,
        guide_stiffness,
        guide_damping,
        vertical_end,
    })
}

/// `hoist.rope_tension_deviation_percent` as a fraction (docs/model.md
/// eqs. (53)–(54)): friction hoists only, 0 ≤ d < 100 %, and only under the
/// `conveyance_and_payload` tension law, where a rope's tension factor is an
/// exact shift of the load.
fn tension_deviation(c: &Checker, raw: &StudyFile) -> Result<f64> {
    const FIELD: &str = "hoist.rope_tension_deviation_percent";
    let Some(d) = raw.hoist.rope_tension_deviation_percent else {
        return Ok(0.0);
    };
    if !(d.is_finite() && (0.0..100.0).contains(&d)) {
        return c.fail(
            FIELD,
            d,
            "a percentage 0 ≤ d < 100: each head rope's tension lies within ±d % of the mean",
        );
    }
    if d == 0.0 {
        return Ok(0.0);
    }
    if raw.hoist.kind == crate::study::HoistKind::DrumWinder {
        return c.fail(
            FIELD,
            d,
            "not applicable to a drum winder: it is modelled as one equivalent rope; leave the key out",
        );
    }
    Ok(d / 100.0)
}

/// How far the mean of the measured factors may be from 1 (they are
/// relative to the mean; rounding of four measurements to 0.01 moves it by
/// up to 0.005).
const FACTOR_MEAN_TOLERANCE: f64 = 0.005;

/// `hoist.rope_tension_factors` (docs/model.md eq. (54e)): one factor per
/// head rope, each 0 < f_i < 2, averaging 1 within
/// [`FACTOR_MEAN_TOLERANCE`]; friction hoists only, and not with a
/// deviation band.
fn measured_factors(c: &Checker, raw: &StudyFile, head_ropes: u32) -> Result<Vec<f64>> {
    const FIELD: &str = "hoist.rope_tension_factors";
    let Some(f) = &raw.hoist.rope_tension_factors else {
        return Ok(Vec::new());
    };
    let shown = list(f);
    if raw.hoist.kind == crate::study::HoistKind::DrumWinder {
        return c.fail(
            FIELD,
            shown,
            "not applicable to a drum winder: it is modelled as one equivalent rope; leave the key out",
        );
    }
    if raw.hoist.rope_tension_deviation_percent.is_some_and(|d| d > 0.0) {
        return c.fail(
            FIELD,
            shown,
            "either measured factors or hoist.rope_tension_deviation_percent (a band), not both",
        );
    }
    if f.len() != head_ropes as usize {
        return c.fail(
            FIELD,
            shown,
            format!(
                "one factor per head rope: hoist.head_ropes = {head_ropes}, {} given",
                f.len()
            ),
        );
    }
    if let Some(bad) = f.iter().find(|x| !(x.is_finite() && **x > 0.0 && **x < 2.0)) {
        return c.fail(
            FIELD,
            shown,
            format!("each factor is a rope's tension over the mean, 0 < f < 2 ({bad} is not)"),
        );
    }
    let mean = f.iter().sum::<f64>() / f.len() as f64;
    if (mean - 1.0).abs() > FACTOR_MEAN_TOLERANCE {
        let normalised: Vec<f64> = f.iter().map(|x| (x / mean * 1e4).round() / 1e4).collect();
        return c.fail(
            FIELD,
            shown,
            format!(
                "the factors are relative to the mean tension, so they average 1 (within {FACTOR_MEAN_TOLERANCE}); these average {mean:.4}: divided by their mean they are {}",
                list(&normalised)
            ),
        );
    }
    Ok(f.clone())
}

/// The cycle of `[cycle]`: its travel (a trapezoid, a jerk-limited
/// profile or a logged trip) and the standing time after it (docs/model.md
/// eqs. (3a), (3b), (3d)).
fn profile(c: &Checker, cycle: &CycleSection) -> Result<Profile> {
    let dwell = c.non_negative("cycle.dwell_s", cycle.dwell_s.unwrap_or(0.0))?;
    let kind = cycle.profile.unwrap_or(ProfileKind::Trapezoid);
    foreign_keys(c, cycle, kind)?;
    let travel = match kind {
        ProfileKind::Trapezoid => trapezoid(c, cycle, top_speed(c, cycle)?)?,
        ProfileKind::SCurve => s_curve(c, cycle, top_speed(c, cycle)?)?,
        ProfileKind::Trace => trace(c, cycle)?,
    };
    Ok(travel.with_dwell(dwell))
}

/// `cycle.max_speed_m_per_s`, required unless a logged trip gives it.
fn top_speed(c: &Checker, cycle: &CycleSection) -> Result<f64> {
    match cycle.max_speed_m_per_s {
        Some(v) => c.positive("cycle.max_speed_m_per_s", v),
        None => c.fail(
            "cycle.max_speed_m_per_s",
            "(missing)",
            "required: the top speed v_max in m/s (only a logged trip, cycle.profile = \"trace\", has its own)",
        ),
    }
}

/// Keys of one speed profile given with another are refused.
fn foreign_keys(c: &Checker, cycle: &CycleSection, kind: ProfileKind) -> Result<()> {
    let s_curve = [
        ("cycle.jerk_m_per_s3", cycle.jerk_m_per_s3.is_some()),
        ("cycle.creep_speed_m_per_s", cycle.creep_speed_m_per_s.is_some()),
        ("cycle.creep_start_m", cycle.creep_start_m.is_some()),
        ("cycle.creep_end_m", cycle.creep_end_m.is_some()),
    ];
    let trace = [
        ("cycle.motion_trace", cycle.motion_trace.is_some()),
        (
            "cycle.trace_position_tolerance_mm",
            cycle.trace_position_tolerance_mm.is_some(),
        ),
        (
            "cycle.trace_speed_tolerance_m_per_s",
            cycle.trace_speed_tolerance_m_per_s.is_some(),
        ),
        (
            "cycle.trace_acceleration_tolerance_m_per_s2",
            cycle.trace_acceleration_tolerance_m_per_s2.is_some(),
        ),
    ];
    let given = |keys: &[(&'static str, bool)]| keys.iter().find(|(_, g)| *g).map(|(k, _)| *k);
    if kind != ProfileKind::SCurve
        && let Some(key) = given(&s_curve)
    {
        return c.fail(
            key,
            "(given)",
            "belongs to a jerk-limited profile: set cycle.profile = \"s_curve\" (with cycle.travel_m, cycle.acceleration_m_per_s2 and cycle.jerk_m_per_s3), or leave it out",
        );
    }
    if kind != ProfileKind::Trace
        && let Some(key) = given(&trace)
    {
        return c.fail(
            key,
            "(given)",
            "belongs to a logged trip: set cycle.profile = \"trace\" (with cycle.motion_trace and cycle.travel_m), or leave it out",
        );
    }
    if kind == ProfileKind::Trace {
        let set_by_trace = [
            ("cycle.stage_durations_s", cycle.stage_durations_s.is_some()),
            ("cycle.acceleration_m_per_s2", cycle.acceleration_m_per_s2.is_some()),
            ("cycle.deceleration_m_per_s2", cycle.deceleration_m_per_s2.is_some()),
        ];
        if let Some(key) = given(&set_by_trace) {
            return c.fail(
                key,
                "(given)",
                "not with cycle.profile = \"trace\": the logged trip sets the durations and the accelerations",
            );
        }
    }
    Ok(())
}

/// How far the logged trip's travel may be from `cycle.travel_m` (a
/// fraction).
const TRACE_TRAVEL_TOLERANCE: f64 = 0.005;

/// The logged trip of `[cycle]` (docs/model.md eq. (3d)), run at
/// `cycle.max_speed_m_per_s` when given.
fn trace(c: &Checker, cycle: &CycleSection) -> Result<Profile> {
    use crate::model::motion_trace::{self, Tolerances};
    const FIELD: &str = "cycle.motion_trace";
    let Some(file) = &cycle.motion_trace else {
        return c.fail(
            FIELD,
            "(missing)",
            "required with cycle.profile = \"trace\": the CSV file of the logged trip (header time_s and position_m or speed_m_per_s)",
        );
    };
    let Some(travel) = cycle.travel_m else {
        return c.fail(
            "cycle.travel_m",
            "(missing)",
            format!(
                "required with cycle.profile = \"trace\": the shaft's travel from loading to tipping, which the logged trip must match within {} %",
                TRACE_TRAVEL_TOLERANCE * 100.0
            ),
        );
    };
    let travel = c.positive("cycle.travel_m", travel)?;
    let tol = Tolerances {
        position_m: 1e-3
            * c.positive(
                "cycle.trace_position_tolerance_mm",
                cycle.trace_position_tolerance_mm.unwrap_or(1.0),
            )?,
        speed_m_per_s: c.positive(
            "cycle.trace_speed_tolerance_m_per_s",
            cycle.trace_speed_tolerance_m_per_s.unwrap_or(0.01),
        )?,
        acceleration_m_per_s2: c.positive(
            "cycle.trace_acceleration_tolerance_m_per_s2",
            cycle.trace_acceleration_tolerance_m_per_s2.unwrap_or(0.05),
        )?,
    };
    let path = c.path.parent().unwrap_or(std::path::Path::new("")).join(file);
    let (text, sha256) = super::model::read_csv(&path, FIELD, "the logged trip")?;
    let mut samples = motion_trace::parse(&text, &path)?;
    samples.sha256 = sha256;
    let (fit, stages) = motion_trace::fit(&samples, tol, FIELD)?;
    if (fit.travel_m - travel).abs() > TRACE_TRAVEL_TOLERANCE * travel {
        return c.fail(
            "cycle.travel_m",
            travel,
            format!(
                "disagrees with the travel of the logged trip in {file}, {:.3} m (they must agree within {} %): the trace may be of another trip or shaft, or its units are wrong",
                fit.travel_m,
                TRACE_TRAVEL_TOLERANCE * 100.0
            ),
        );
    }
    let logged = Profile::from_trace(fit, stages);
    match cycle.max_speed_m_per_s {
        None => Ok(logged),
        Some(v) => {
            let v = c.positive("cycle.max_speed_m_per_s", v)?;
            match logged.with_max_speed(v) {
                Some(p) => Ok(p),
                None => c.fail("cycle.max_speed_m_per_s", v, "a finite top speed above 0"),
            }
        }
    }
}

/// The jerk-limited profile of `[cycle]` (docs/model.md eq. (3b)).
fn s_curve(c: &Checker, cycle: &CycleSection, max_speed: f64) -> Result<Profile> {
    use crate::model::scurve::{SCurve, SCurveError};
    use crate::study::file::OneOrMore;
    let num = crate::output::num;
    if let Some(d) = &cycle.stage_durations_s {
        return c.fail(
            "cycle.stage_durations_s",
            list(d),
            "does not describe a jerk-limited profile (cycle.profile = \"s_curve\"): give cycle.travel_m, cycle.acceleration_m_per_s2 (and cycle.deceleration_m_per_s2) and cycle.jerk_m_per_s3 instead",
        );
    }
    let Some(travel) = cycle.travel_m else {
        return c.fail(
            "cycle.travel_m",
            "(missing)",
            "is required with cycle.profile = \"s_curve\": the jerk-limited profile follows from the travel, the speed, the accelerations and the jerks",
        );
    };
    let travel = c.positive("cycle.travel_m", travel)?;
    let Some(a) = cycle.acceleration_m_per_s2 else {
        return c.fail(
            "cycle.acceleration_m_per_s2",
            "(missing)",
            "is required with cycle.profile = \"s_curve\": the acceleration limit of every speed-up",
        );
    };
    let a = c.positive("cycle.acceleration_m_per_s2", a)?;
    let d = c.positive("cycle.deceleration_m_per_s2", cycle.deceleration_m_per_s2.unwrap_or(a))?;
    let jerks = match &cycle.jerk_m_per_s3 {
        None => {
            return c.fail(
                "cycle.jerk_m_per_s3",
                "(missing)",
                "is required with cycle.profile = \"s_curve\": one jerk limit in m/s³, or four (start and end of a speed-up, start and end of a slow-down)",
            );
        }
        Some(OneOrMore::One(j)) => [c.positive("cycle.jerk_m_per_s3", *j)?; 4],
        Some(OneOrMore::More(js)) if js.len() == 4 => {
            let mut out = [0.0; 4];
            for (k, (o, &j)) in out.iter_mut().zip(js).enumerate() {
                *o = c.positive(&format!("cycle.jerk_m_per_s3[{k}]"), j)?;
            }
            out
        }
        Some(OneOrMore::More(js)) => {
            return c.fail(
                "cycle.jerk_m_per_s3",
                list(js),
                "must be one value or four: start and end of a speed-up, start and end of a slow-down [m/s³]",
            );
        }
    };
    let creep_distances = [
        c.non_negative("cycle.creep_start_m", cycle.creep_start_m.unwrap_or(0.0))?,
        c.non_negative("cycle.creep_end_m", cycle.creep_end_m.unwrap_or(0.0))?,
    ];
    let creep_speed = match cycle.creep_speed_m_per_s {
        Some(v) => c.positive("cycle.creep_speed_m_per_s", v)?,
        None if creep_distances.iter().any(|&x| x > 0.0) => {
            return c.fail(
                "cycle.creep_speed_m_per_s",
                "(missing)",
                "is required with a creep distance (cycle.creep_start_m or cycle.creep_end_m > 0)",
            );
        }
        None => 0.0,
    };
    let spec = SCurve {
        travel,
        max_speed,
        acceleration: a,
        deceleration: d,
        jerks,
        creep_speed,
        creep_distances,
    };
    Profile::s_curve(spec).or_else(|e| match e {
        SCurveError::CreepSpeed => c.fail(
            "cycle.creep_speed_m_per_s",
            creep_speed,
            format!(
                "must be above 0 and below cycle.max_speed_m_per_s = {} m/s (creep is slower than the top speed)",
                num(max_speed)
            ),
        ),
        SCurveError::NotFinite => c.fail(
            "cycle.jerk_m_per_s3",
            list(&jerks),
            format!(
                "with the acceleration limits {} / {} m/s² these give no finite profile (a speed change that never ends): give jerks and accelerations of a real drive, e.g. 0.1–2 m/s³ and 0.3–1.5 m/s²",
                num(a),
                num(d)
            ),
        ),
        SCurveError::TooShort(needed) => c.fail(
            "cycle.travel_m",
            travel,
            format!(
                "is shorter than the {needed:.2} m the speed changes to {} m/s and back (at {} / {} m/s², jerks {} m/s³) and the creep stages need: lower cycle.max_speed_m_per_s, shorten the creep distances or raise the limits",
                num(max_speed),
                num(a),
                num(d),
                list(&jerks)
            ),
        ),
    })
}

/// The trapezoid of `[cycle]` at top speed `max_speed` [m/s]: from the
/// stage durations (the accelerations, if given, checked against them), or
/// from the travel and the accelerations (docs/model.md eq. (3)).
fn trapezoid(c: &Checker, cycle: &CycleSection, max_speed: f64) -> Result<Profile> {
    let num = crate::output::num;
    match (&cycle.stage_durations_s, cycle.travel_m) {
        (Some(_), Some(travel)) => c.fail(
            "cycle.travel_m",
            travel,
            "give either cycle.stage_durations_s or cycle.travel_m (with cycle.acceleration_m_per_s2), not both",
        ),
        (None, None) => c.fail(
            "cycle.stage_durations_s",
            "(missing)",
            "give the stage durations [t₁, t₂, t₃] in s, or cycle.travel_m with cycle.acceleration_m_per_s2 (and cycle.deceleration_m_per_s2 if it differs)",
        ),
        (Some(d), None) => {
            if d.len() != 3 {
                return c.fail(
                    "cycle.stage_durations_s",
                    list(d),
                    "must have three values: acceleration, constant speed, deceleration [s]",
                );
            }
            let durations = [
                c.positive("cycle.stage_durations_s[0]", d[0])?,
                c.non_negative("cycle.stage_durations_s[1]", d[1])?,
                c.positive("cycle.stage_durations_s[2]", d[2])?,
            ];
            for (key, given, k) in [
                ("cycle.acceleration_m_per_s2", cycle.acceleration_m_per_s2, 0),
                ("cycle.deceleration_m_per_s2", cycle.deceleration_m_per_s2, 2),
            ] {
                let Some(a) = given else { continue };
                let a = c.positive(key, a)?;
                let implied = max_speed / durations[k];
                if (a - implied).abs() > 0.005 * implied {
                    return c.fail(
                        key,
                        a,
                        format!(
                            "disagrees with cycle.max_speed_m_per_s / cycle.stage_durations_s[{k}] = {} m/s / {} s = {implied:.4} m/s² (the three must agree within 0.5 %): correct the one that is wrong, or leave {} out",
                            num(max_speed),
                            num(durations[k]),
                            key.trim_start_matches("cycle.")
                        ),
                    );
                }
            }
            Ok(Profile::trapezoid(max_speed, durations))
        }
        (None, Some(travel)) => {
            let travel = c.positive("cycle.travel_m", travel)?;
            let Some(a) = cycle.acceleration_m_per_s2 else {
                return c.fail(
                    "cycle.acceleration_m_per_s2",
                    "(missing)",
                    "is required with cycle.travel_m: the acceleration sets t₁ = v_max/a",
                );
            };
            let a = c.positive("cycle.acceleration_m_per_s2", a)?;
            let d = c.positive(
                "cycle.deceleration_m_per_s2",
                cycle.deceleration_m_per_s2.unwrap_or(a),
            )?;
            Profile::from_travel(travel, max_speed, a, d).map_or_else(
                || {
                    c.fail(
                        "cycle.travel_m",
                        travel,
                        format!(
                            "is shorter than the {:.1} m needed to reach {} m/s and stop again at {} / {} m/s² (v²/2a + v²/2d): at these rates this travel reaches at most {:.3} m/s; lower cycle.max_speed_m_per_s or raise the rates",
                            0.5 * max_speed * max_speed * (1.0 / a + 1.0 / d),
                            num(max_speed),
                            num(a),
                            num(d),
                            Profile::reachable_speed(travel, a, d)
                        ),
                    )
                },
                Ok,
            )
        }
    }
}
