//! Multi-variable design: added preload, catenary length
//! and maximum hoisting speed, chosen to minimise a documented cost subject
//! to the amplitude criterion and the rope-tension limits.
//!
//! **Cost** (`[design]` weights, [`CostWeights`]): the weighted change from
//! the baseline, J = w_p·Δp/1000 kg + w_L·|L_c − L_c0| + w_v·max(0, v₀ − v);
//! a speed reduction costs throughput, a speed increase costs nothing.
//!
//! **Constraints**: a design is feasible when its worst case is at most the
//! threshold and every tension (and fleet-angle) constraint holds; the
//! violation V = max(0, worst/threshold − 1) + Σ (violated tension margins
//! ÷ limits) ranks the infeasible ones. The amplitude is not smooth in the
//! variables (resonance bands), so the answer of a search is the cheapest
//! design **evaluated** feasible, never an extrapolation (the search is
//! `analysis::design_search`: a grid refined to a stated resolution).

use crate::error::Result;
use crate::limits::{Constraint, TensionCheck};
use crate::model::tension::Direction;
use crate::solve::span_cycle::SpanKind;
use crate::study::{CostWeights, Revision, Study};

/// One design: the values of all its variables (fixed ones at baseline).
/// A drum winder's design also carries the head-sheave position and the
/// wobble tolerance (None for a friction hoist); its catenary length and
/// slope follow from the position (docs/model.md eq. (58)).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Design {
    /// Added conveyance preload on both conveyances [kg].
    pub added_preload_kg: f64,
    /// Catenary length L_c [m].
    pub catenary_length_m: f64,
    /// Maximum hoisting speed v_max [m/s].
    pub max_speed_m_per_s: f64,
    /// Drum winder: head-sheave height above the drum axis H [m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sheave_height_m: Option<f64>,
    /// Drum winder: horizontal distance from the drum axis to the head-sheave axis D [m].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sheave_distance_m: Option<f64>,
    /// Drum winder: catenary slope θ [°] (eq. (58)).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub catenary_angle_deg: Option<f64>,
    /// Drum winder: the equal per-order wobble tolerance B [mm].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance_mm: Option<f64>,
}

impl Design {
    /// A friction-hoist design.
    pub fn friction(added_preload_kg: f64, catenary_length_m: f64, max_speed_m_per_s: f64) -> Design {
        Design {
            added_preload_kg,
            catenary_length_m,
            max_speed_m_per_s,
            sheave_height_m: None,
            sheave_distance_m: None,
            catenary_angle_deg: None,
            tolerance_mm: None,
        }
    }

    /// A drum-winder design: head sheave at (H, D) [m], speed [m/s],
    /// tolerance B [mm]; the catenary follows from eq. (58).
    pub fn winder(height_m: f64, distance_m: f64, max_speed_m_per_s: f64, tolerance_mm: f64) -> Design {
        let mut d = Design::friction(0.0, 0.0, max_speed_m_per_s);
        d.tolerance_mm = Some(tolerance_mm);
        d.place_sheave(height_m, distance_m);
        d
    }

    /// Move the head sheave to (H, D) [m] and update the catenary.
    fn place_sheave(&mut self, height_m: f64, distance_m: f64) {
        let (l, th) = crate::model::headframe::catenary_of(height_m, distance_m);
        self.sheave_height_m = Some(height_m);
        self.sheave_distance_m = Some(distance_m);
        self.catenary_length_m = l;
        self.catenary_angle_deg = Some(th.to_degrees());
    }
}

/// A design variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Friction hoist: added conveyance preload Δp on both conveyances [kg].
    AddedPreload,
    /// Friction hoist: catenary length L_c [m].
    CatenaryLength,
    /// Maximum hoisting speed v_max [m/s].
    MaxSpeed,
    /// Drum winder: head-sheave height H.
    SheaveHeight,
    /// Drum winder: head-sheave horizontal distance D.
    SheaveDistance,
    /// Drum winder: equal per-order wobble tolerance B.
    Tolerance,
}

impl Variable {
    /// Name with unit, as in the study file.
    pub fn label(self) -> &'static str {
        match self {
            Variable::AddedPreload => "added preload [kg]",
            Variable::CatenaryLength => "catenary length [m]",
            Variable::MaxSpeed => "maximum speed [m/s]",
            Variable::SheaveHeight => "head-sheave height above the drum axis [m]",
            Variable::SheaveDistance => "head-sheave distance from the drum axis [m]",
            Variable::Tolerance => "wobble tolerance per order [mm]",
        }
    }

    /// Its name in a sentence ("the … can act on it").
    pub fn short_name(self) -> &'static str {
        match self {
            Variable::AddedPreload => "preload",
            Variable::CatenaryLength => "catenary length",
            Variable::MaxSpeed => "speed",
            Variable::SheaveHeight => "sheave height",
            Variable::SheaveDistance => "sheave distance",
            Variable::Tolerance => "tolerance",
        }
    }

    /// Its value in a design (NaN when the design does not have it).
    pub fn get(self, d: &Design) -> f64 {
        match self {
            Variable::AddedPreload => d.added_preload_kg,
            Variable::CatenaryLength => d.catenary_length_m,
            Variable::MaxSpeed => d.max_speed_m_per_s,
            Variable::SheaveHeight => d.sheave_height_m.unwrap_or(f64::NAN),
            Variable::SheaveDistance => d.sheave_distance_m.unwrap_or(f64::NAN),
            Variable::Tolerance => d.tolerance_mm.unwrap_or(f64::NAN),
        }
    }

    /// Set its value in a design (the sheave position also moves the catenary).
    pub fn set(self, d: &mut Design, v: f64) {
        match self {
            Variable::AddedPreload => d.added_preload_kg = v,
            Variable::CatenaryLength => d.catenary_length_m = v,
            Variable::MaxSpeed => d.max_speed_m_per_s = v,
            Variable::SheaveHeight => d.place_sheave(v, d.sheave_distance_m.unwrap_or(0.0)),
            Variable::SheaveDistance => d.place_sheave(d.sheave_height_m.unwrap_or(0.0), v),
            Variable::Tolerance => d.tolerance_mm = Some(v),
        }
    }
}

/// The free variables with their bounds, and the baseline design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Space {
    /// The free variables with their bounds (lower, upper), in the unit of [`Variable::label`].
    pub variables: Vec<(Variable, (f64, f64))>,
    /// The design the cost is measured from; the variables not listed keep its values.
    pub baseline: Design,
}

impl Space {
    /// The design at the values `x` of the variables, in their order (the
    /// others at the baseline's).
    pub fn design_at(&self, x: &[f64]) -> Design {
        let mut d = self.baseline;
        for ((v, _), &xi) in self.variables.iter().zip(x) {
            v.set(&mut d, xi);
        }
        d
    }

    /// The variables the study's `[design]` section gives bounds for. A
    /// drum winder's baseline sheave position follows from the study's
    /// catenary (eq. (58)) and its baseline tolerance is the largest study
    /// amplitude; its variables come in the order distance, speed, height
    /// (the contour chart shows the first two), then the tolerance.
    pub fn from_study(study: &Study) -> Space {
        let d = &study.design;
        let mut variables = Vec::new();
        if study.kind == crate::study::HoistKind::DrumWinder {
            let (h, dist) = crate::model::headframe::position_of(study.catenary_length, study.catenary_angle);
            let b0 = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max) * 1e3;
            let pairs = [
                (Variable::SheaveDistance, d.sheave_distance_range),
                (Variable::MaxSpeed, d.speed_range),
                (Variable::SheaveHeight, d.sheave_height_range),
                (
                    Variable::Tolerance,
                    d.tolerance_variable
                        .then_some((d.tolerance_range.0 * 1e3, d.tolerance_range.1 * 1e3)),
                ),
            ];
            variables.extend(pairs.into_iter().filter_map(|(v, b)| b.map(|b| (v, b))));
            return Space {
                variables,
                baseline: Design::winder(h, dist, study.profile.max_speed(), b0),
            };
        }
        if let Some(b) = d.preload_range {
            variables.push((Variable::AddedPreload, b));
        }
        if let Some(b) = d.catenary_length_range {
            variables.push((Variable::CatenaryLength, b));
        }
        if let Some(b) = d.speed_range {
            variables.push((Variable::MaxSpeed, b));
        }
        Space {
            variables,
            baseline: Design::friction(0.0, study.catenary_length, study.profile.max_speed()),
        }
    }

    /// The design at scaled coordinates u (each clamped to [0, 1]).
    pub fn design(&self, u: &[f64]) -> Design {
        let mut d = self.baseline;
        for (&(var, (lo, hi)), &ui) in self.variables.iter().zip(u) {
            var.set(&mut d, lo + (hi - lo) * ui.clamp(0.0, 1.0));
        }
        d
    }

    /// Scaled coordinates of a design (the baseline clamped into the box).
    pub fn scaled(&self, d: &Design) -> Vec<f64> {
        self.variables
            .iter()
            .map(|&(var, (lo, hi))| {
                if hi > lo {
                    ((var.get(d) - lo) / (hi - lo)).clamp(0.0, 1.0)
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// J: the weighted change of a design from the baseline (docs/model.md
/// eqs. (49) and (60)).
pub fn cost(w: &CostWeights, base: &Design, d: &Design) -> f64 {
    let change = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => (a - b).abs(),
        _ => 0.0,
    };
    let tightened = match (base.tolerance_mm, d.tolerance_mm) {
        (Some(b0), Some(b)) => (b0 - b).max(0.0),
        _ => 0.0,
    };
    w.per_tonne_preload * (d.added_preload_kg - base.added_preload_kg).abs() / 1000.0
        + w.per_m_catenary * (d.catenary_length_m - base.catenary_length_m).abs()
        + w.per_m_per_s_speed_loss * (base.max_speed_m_per_s - d.max_speed_m_per_s).max(0.0)
        + w.per_m_sheave_height * change(d.sheave_height_m, base.sheave_height_m)
        + w.per_m_sheave_distance * change(d.sheave_distance_m, base.sheave_distance_m)
        + w.per_mm_tolerance * tightened
}

/// The study with a design applied (preload added, catenary length and the
/// speed profile at the same travel and accelerations; for a drum winder
/// also the catenary slope of the sheave position, the vertical rope
/// lengthened by the rise of the sheave ΔH, and the tolerance B as the
/// largest order amplitude, the others in proportion), checked again.
pub fn apply(study: &Study, d: &Design) -> Result<Study> {
    let invalid = |field: &str, value: String, allowed: String| crate::Error::Invalid {
        path: study.source.clone(),
        field: field.into(),
        value,
        allowed,
    };
    let mut changes = vec![
        Revision::AddedMassKg(d.added_preload_kg),
        Revision::CatenaryLengthM(d.catenary_length_m),
    ];
    if let Some(th) = d.catenary_angle_deg {
        if !(th.is_finite() && (0.0..90.0).contains(&th)) {
            return Err(invalid(
                "design",
                format!("catenary slope {th}°"),
                "a head sheave above the drum axis and away from it (H > 0, D > 0: 0° ≤ θ < 90°)".into(),
            ));
        }
        changes.push(Revision::CatenaryAngleRad(th.to_radians()));
    }
    // Raising the head sheave by ΔH lengthens the vertical rope by ΔH at
    // every point of the cycle (the shaft's stations stay where they are).
    if let Some(h) = d.sheave_height_m {
        let h0 = study.catenary_length * study.catenary_angle.sin();
        changes.push(Revision::SheaveRaiseM(h - h0));
    }
    if let Some(b) = d.tolerance_mm {
        if !(b.is_finite() && b > 0.0) {
            return Err(invalid(
                "design.tolerance_mm",
                b.to_string(),
                "a tolerance > 0 mm".into(),
            ));
        }
        // B is the largest amplitude; the others keep their ratios to it
        // (equal amplitudes when the tolerance is a variable).
        let top = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max);
        if top > 0.0 {
            changes.push(Revision::ScaleAmplitudes(b * 1e-3 / top));
        }
    }
    if !(d.catenary_length_m.is_finite() && d.catenary_length_m > 0.0) {
        return Err(invalid(
            "design",
            format!("catenary length {} m", d.catenary_length_m),
            "a catenary longer than 0 m (a head sheave away from the drum axis)".into(),
        ));
    }
    if d.max_speed_m_per_s != study.profile.max_speed() {
        if study.profile.with_max_speed(d.max_speed_m_per_s).is_none() {
            return Err(invalid(
                "design.max_speed_m_per_s",
                d.max_speed_m_per_s.to_string(),
                format!(
                    "the cycle cannot reach this speed: the travel {:.1} m is too short at the study's accelerations, or the speed is not above the creep speed",
                    study.profile.travel()
                ),
            ));
        }
        changes.push(Revision::MaxSpeedMPerS(d.max_speed_m_per_s));
    }
    study.revised(changes)
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Evaluation {
    /// The design evaluated.
    pub design: Design,
    /// Worst-case amplitude over the operating loads and orders [mm].
    pub worst_mm: Option<f64>,
    /// The rope-tension check.
    pub tension: Option<TensionCheck>,
    /// J.
    pub cost: f64,
    /// Normalised constraint violation V (0: feasible).
    pub violation: f64,
    /// V = 0: the amplitude criterion and every tension (and fleet-angle) constraint hold.
    pub feasible: bool,
    /// The violated (or, if none, the tightest) constraint.
    pub binding: Option<String>,
    /// Why the design could not be evaluated.
    pub error: Option<String>,
    /// Drum winder with `hoist.drum_rope_width_m`: the fleet-angle constraint
    /// (docs/model.md eq. (59)), in degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fleet_angle: Option<Constraint>,
    /// Drum winder: the maximum of each span and direction [mm].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub spans: Vec<SpanMaximum>,
}

impl Evaluation {
    /// A design that could not be evaluated, and why: infeasible, with the
    /// violation V = 1000 that ranks it behind every evaluated design.
    pub fn not_evaluated(weights: &CostWeights, base: &Design, d: Design, error: String) -> Evaluation {
        Evaluation {
            design: d,
            worst_mm: None,
            tension: None,
            cost: cost(weights, base, &d),
            violation: 1e3,
            feasible: false,
            binding: Some("design could not be evaluated".into()),
            error: Some(error),
            fleet_angle: None,
            spans: Vec::new(),
        }
    }
}

/// The maximum midpoint amplitude of one span in one direction.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpanMaximum {
    /// The span: catenary or vertical rope.
    pub span: SpanKind,
    /// The direction of the conveyance: lifting or lowering.
    pub direction: Direction,
    /// max_t |w(½, t)| of the span over the cycle [mm].
    pub max_mm: f64,
}

/// The fleet-angle constraint of a drum-winder study with a drum rope
/// width (docs/model.md eq. (59)): α = atan(W / (2 l_c)) ≤ α_max, in degrees.
pub fn fleet_angle_check(s: &Study) -> Option<Constraint> {
    let w = s.drum_rope_width?;
    let a = crate::model::headframe::fleet_angle(w, s.catenary_length).to_degrees();
    let limit = s.max_fleet_angle.to_degrees();
    Some(Constraint {
        name: "fleet_angle",
        description: format!(
            "fleet angle atan(W / (2 l_c)) with W = {w} m and l_c = {:.2} m",
            s.catenary_length
        ),
        value: a,
        limit,
        unit: "°",
        margin: limit - a,
        passes: a <= limit,
        unverified_rule: false,
        improves_with_preload: false,
    })
}

/// Evaluate one design: `worst` gives the worst-case amplitude [mm] of a
/// study (one parallel load sweep); tensions come from [`crate::limits::check`].
pub fn evaluate(
    study: &Study,
    weights: &CostWeights,
    base: &Design,
    threshold_mm: f64,
    worst: &(dyn Fn(&Study) -> Result<f64> + Sync),
    d: Design,
) -> Evaluation {
    let parts = |s: &Study| worst(s).map(|w| (w, Vec::new()));
    evaluate_parts(study, weights, base, threshold_mm, &parts, d)
}

/// A criterion that gives the worst case [mm] and the maximum of each span
/// and direction of a study.
pub type SpanCriterion<'a> = dyn Fn(&Study) -> Result<(f64, Vec<SpanMaximum>)> + Sync + 'a;

/// [`evaluate`] with a criterion that also gives the maximum of each span
/// and direction (drum winders); the fleet angle joins the constraints.
pub fn evaluate_parts(
    study: &Study,
    weights: &CostWeights,
    base: &Design,
    threshold_mm: f64,
    worst: &SpanCriterion,
    d: Design,
) -> Evaluation {
    let j = cost(weights, base, &d);
    let fail = |e: String| Evaluation::not_evaluated(weights, base, d, e);
    let s = match apply(study, &d) {
        Ok(s) => s,
        Err(e) => return fail(e.to_string()),
    };
    let (w, spans) = match worst(&s) {
        Ok(w) => w,
        Err(e) => return fail(e.to_string()),
    };
    // The preload is already in `s`.
    let tension = crate::limits::check(&s, 0.0);
    let fleet = fleet_angle_check(&s);
    let mut v = (w / threshold_mm - 1.0).max(0.0);
    let mut binding = (w > threshold_mm).then(|| format!("amplitude: worst {w:.2} mm > threshold {threshold_mm} mm"));
    for c in tension.constraints.iter().chain(&fleet) {
        if !c.passes {
            v += (-c.margin / c.limit.abs().max(1e-12)).max(0.0);
            binding.get_or_insert_with(|| format!("{}: {:.4} vs limit {:.4} {}", c.name, c.value, c.limit, c.unit));
        }
    }
    Evaluation {
        design: d,
        worst_mm: Some(w),
        feasible: v == 0.0,
        tension: Some(tension),
        cost: j,
        violation: v,
        binding,
        error: None,
        fleet_angle: fleet,
        spans,
    }
}

/// What the optimiser concluded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignStatus {
    /// The baseline is feasible: no change needed.
    AlreadyFeasible,
    /// The cheapest feasible design on the grid refined to the stated resolution.
    Resolved,
    /// The evaluation budget (`design.max_evaluations`) ran out before the
    /// resolution was reached; the best feasible design so far is given (or,
    /// with none, the least-violating one, not yet resolved).
    EvaluationLimit,
    /// No evaluated design is feasible.
    InfeasibleWithinBounds,
}
