//! Rope-tension checks of a design over the hoisting cycle.
//!
//! Tensions are at the top of the vertical rope (the head sheave), per head
//! rope, from eq. (30) of P16 (physics.md §1.4):
//! T = [(M_c + M_l)/n_h + ρ_t'·l_t + ρ·l_v]·(g + a_c).
//! Within a stage a_c is constant and the masses are linear in the travel,
//! so the extremes lie at the stage ends; both directions are checked (the
//! rope runs both ways in service) with the heaviest operating payload.
//! Drum winders: the catenary's own weight between sheave and drum is not
//! added (it is below 1 % of the suspended weight for P19).

use super::{SafetySource, StaticReading};
use crate::model::tension::RopeSystem;
use crate::study::Study;

/// One checked criterion.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Constraint {
    /// Machine-readable name, e.g. `rope_safety_factor`.
    pub name: &'static str,
    /// What was compared, in words.
    pub description: String,
    /// The design's value (in `unit`).
    pub value: f64,
    /// The limit (in `unit`).
    pub limit: f64,
    /// "kN" or "" (a ratio).
    pub unit: &'static str,
    /// How far inside the limit (negative: violated), in `unit`.
    pub margin: f64,
    /// The criterion holds.
    pub passes: bool,
    /// The limit comes from a rule not checked against the regulation text.
    pub unverified_rule: bool,
}

/// The tensions of a design and the criteria checked on them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TensionCheck {
    /// Added conveyance preload of this design [kg].
    pub added_preload_kg: f64,
    /// Maximum quasistatic tension of one head rope over the cycle [N].
    pub max_rope_tension_n: f64,
    /// Maximum static tension of one head rope [N].
    pub max_static_rope_tension_n: f64,
    /// Total static tension of the head ropes on the heavy side [N].
    pub side_static_total_n: f64,
    /// Largest static tension difference between the sides (loaded against
    /// empty conveyance) over the cycle [N].
    pub static_difference_n: f64,
    /// Maximum suspended length H [m].
    pub suspended_length_m: f64,
    /// F_b / max quasistatic tension.
    pub safety_factor_dynamic: Option<f64>,
    /// F_b / max static tension.
    pub safety_factor_static: Option<f64>,
    /// The required factor at H.
    pub required_safety_factor: Option<f64>,
    /// Every criterion the study sets, in a fixed order.
    pub constraints: Vec<Constraint>,
}

impl TensionCheck {
    /// Every checked criterion holds.
    pub fn passes(&self) -> bool {
        self.constraints.iter().all(|c| c.passes)
    }

    /// The first violated criterion, if any.
    pub fn violated(&self) -> Option<&Constraint> {
        self.constraints.iter().find(|c| !c.passes)
    }

    /// The criterion with a name.
    pub fn get(&self, name: &str) -> Option<&Constraint> {
        self.constraints.iter().find(|c| c.name == name)
    }
}

fn stage_ends(study: &Study) -> Vec<crate::model::motion::Kinematics> {
    let b = study.profile.boundaries();
    (0..3)
        .flat_map(|k| [b[k], b[k + 1]].map(|t| study.profile.in_stage(k, t)))
        .collect()
}

/// Per-rope quasistatic and static maxima of one side carrying `payload`.
fn side_maxima(ropes: &RopeSystem, study: &Study, payload: f64) -> (f64, f64) {
    let travel = study.profile.travel();
    let dynamic = stage_ends(study)
        .iter()
        .map(|k| ropes.top_tension(payload, k))
        .fold(0.0, f64::max);
    let stat = [0.0, travel]
        .iter()
        .map(|&s| ropes.static_top_tension(payload, s))
        .fold(0.0, f64::max);
    (dynamic, stat)
}

fn le(name: &'static str, description: String, value: f64, limit: f64) -> Constraint {
    Constraint {
        name,
        description,
        value: value / 1e3,
        limit: limit / 1e3,
        unit: "kN",
        margin: (limit - value) / 1e3,
        passes: value <= limit,
        unverified_rule: false,
    }
}

/// Check `study` with `added_preload` [kg] on both conveyances against its
/// rope-tension criteria.
pub fn check(study: &Study, added_preload: f64) -> TensionCheck {
    let mut ropes = study.ropes.clone();
    ropes.conveyance_mass += added_preload;
    let travel = study.profile.travel();
    let other = ropes.reversed(travel);
    let (lo, hi) = study.payload_range;
    let (dyn_a, stat_a) = side_maxima(&ropes, study, hi);
    let (dyn_b, stat_b) = side_maxima(&other, study, hi);
    let max_dynamic = dyn_a.max(dyn_b);
    let max_static = stat_a.max(stat_b);
    let n = f64::from(ropes.head_ropes);
    let mut difference: f64 = 0.0;
    for s in [0.0, travel] {
        let a = ropes.static_top_tension(hi, s) - other.static_top_tension(lo, s);
        let b = other.static_top_tension(hi, s) - ropes.static_top_tension(lo, s);
        difference = difference.max(n * a.abs()).max(n * b.abs());
    }
    let h = study.longest_vertical_length();
    let limits = &study.limits;
    let mut constraints = Vec::new();
    let mut required = None;
    let fb = limits.minimum_breaking_force;
    if let (Some(fb), Some(source)) = (fb, &limits.safety) {
        let (n_req, unverified, from) = match source {
            SafetySource::Rule(r) => (
                r.required(h),
                !r.verified,
                format!("rule {} ({}, {}: {})", r.id, r.jurisdiction, r.service, r.formula()),
            ),
            SafetySource::Given { factor } => (*factor, false, "study file".to_string()),
        };
        required = Some(n_req);
        let sf = fb / max_dynamic;
        constraints.push(Constraint {
            name: "rope_safety_factor",
            description: format!(
                "F_b / max rope tension = {:.0} kN / {:.2} kN ≥ {n_req:.3} from {from} at H = {h:.1} m",
                fb / 1e3,
                max_dynamic / 1e3
            ),
            value: sf,
            limit: n_req,
            unit: "",
            margin: sf - n_req,
            passes: sf >= n_req,
            unverified_rule: unverified,
        });
    }
    if let Some((limit, reading)) = limits.permitted_static_tension {
        if matches!(reading, StaticReading::SideTotal | StaticReading::Both) {
            constraints.push(le(
                "static_tension_side_total",
                format!(
                    "total static tension of the {} head ropes on the heavy side",
                    ropes.head_ropes
                ),
                n * max_static,
                limit,
            ));
        }
        if matches!(reading, StaticReading::PerRope | StaticReading::Both) {
            constraints.push(le(
                "static_tension_per_rope",
                "maximum quasistatic tension of one rope (P16's comparison)".into(),
                max_dynamic,
                limit,
            ));
        }
    }
    if let Some(limit) = limits.permitted_difference {
        constraints.push(le(
            "static_tension_difference",
            "static tension difference, loaded against empty conveyance".into(),
            difference,
            limit,
        ));
    }
    TensionCheck {
        added_preload_kg: added_preload,
        max_rope_tension_n: max_dynamic,
        max_static_rope_tension_n: max_static,
        side_static_total_n: n * max_static,
        static_difference_n: difference,
        suspended_length_m: h,
        safety_factor_dynamic: fb.map(|f| f / max_dynamic),
        safety_factor_static: fb.map(|f| f / max_static),
        required_safety_factor: required,
        constraints,
    }
}

/// One reading of the permitted static tension (physics.md §2.4).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Reading {
    /// `side_total` or `per_rope`.
    pub reading: &'static str,
    /// What is compared, in words.
    pub description: &'static str,
    pub value_kn: f64,
    pub limit_kn: f64,
    pub margin_kn: f64,
    pub passes: bool,
}

/// Both readings of a permitted static tension `limit` [N], whichever the
/// study checks: the machine total of one side, and P16's per-rope reading.
pub fn both_readings(c: &TensionCheck, limit: f64) -> [Reading; 2] {
    let row = |reading, description, value: f64| Reading {
        reading,
        description,
        value_kn: value / 1e3,
        limit_kn: limit / 1e3,
        margin_kn: (limit - value) / 1e3,
        passes: value <= limit,
    };
    [
        row(
            "side_total",
            "machine total: static tension of all head ropes on the heavy side",
            c.side_static_total_n,
        ),
        row(
            "per_rope",
            "per rope: maximum quasistatic tension of one rope (P16's comparison)",
            c.max_rope_tension_n,
        ),
    ]
}
