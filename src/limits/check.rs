//! Rope-tension checks of a design over the hoisting cycle
//! (docs/model.md eqs. (43)–(46)).
//!
//! Tensions are at the top of the vertical rope (the head sheave), per head
//! rope: quasistatic T = [m + ρ l](g + a_c) (eq. (6)) and static
//! T_s = [m + ρ l] g (eq. (7)). Within a stage a_c is constant and the masses
//! are linear in the travel, so the extremes lie at the stage ends; both
//! directions are checked (the rope runs both ways in service) with the
//! heaviest operating payload. The other side of a friction hoist is the
//! same rope system seen from the other conveyance (`RopeSystem::reversed`).
//! Drum winders: the catenary's own weight between sheave and drum is not
//! added (it is below 1 % of the suspended weight for the P19 hoist).

use super::{OtherSide, SafetySource, SlipSpec, StaticReading};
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
    /// The criterion improves as preload is added to both conveyances (the
    /// slip factors with a conveyance on the other side); the others get
    /// worse or stay.
    pub improves_with_preload: bool,
}

/// The tensions of a design and the criteria checked on them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TensionCheck {
    /// Added conveyance preload of this design [kg].
    pub added_preload_kg: f64,
    /// Maximum quasistatic tension of the heaviest head rope over the cycle [N].
    pub max_rope_tension_n: f64,
    /// Maximum static tension of the heaviest head rope [N].
    pub max_static_rope_tension_n: f64,
    /// The heaviest rope's share of the mean tension, 1 + d (docs/model.md
    /// eq. (53)); 1 when the ropes share the load equally.
    pub heaviest_rope_factor: f64,
    /// Total static tension of the head ropes on the heavy side [N].
    pub side_static_total_n: f64,
    /// Largest static tension difference between the sides (loaded against
    /// empty conveyance) over the cycle [N].
    pub static_difference_n: f64,
    /// Maximum suspended length H [m].
    pub suspended_length_m: f64,
    /// F_b / max quasistatic tension.
    pub safety_factor_dynamic: Option<f64>,
    /// F_b / max static tension (the factor the rules define).
    pub safety_factor_static: Option<f64>,
    /// The required factor at H.
    pub required_safety_factor: Option<f64>,
    /// Slip safety factors of the friction drive, at rest and in
    /// acceleration and deceleration (eq. (46)); None without `[hoist]`
    /// friction-drive keys.
    pub slip_factor_static: Option<f64>,
    /// Smallest slip safety factor σ while accelerating or decelerating, the loaded conveyance
    /// rising and descending (eq. (46)); None without the friction-drive keys.
    pub slip_factor_dynamic: Option<f64>,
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

/// Per-rope quasistatic and static maxima of one side carrying `payload`.
fn side_maxima(ropes: &RopeSystem, study: &Study, payload: f64) -> (f64, f64) {
    let travel = study.profile.travel();
    let dynamic = ropes.max_top_tension(&study.profile, payload);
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
        improves_with_preload: false,
    }
}

/// σ = (e^{μα} − 1) T_light / (T_heavy − T_light) of two side totals
/// (docs/model.md eq. (46)); infinite when the sides balance.
pub fn slip_factor(mu: f64, alpha: f64, a: f64, b: f64) -> f64 {
    let (heavy, light) = if a >= b { (a, b) } else { (b, a) };
    if heavy - light <= 0.0 {
        return f64::INFINITY;
    }
    ((mu * alpha).exp() - 1.0) * light / (heavy - light)
}

/// The other side of the pulley at the same instant of the same cycle, seen
/// from `ropes`: the other conveyance (the same rope system from the other
/// end of the shaft), or the counterweight in its place, which carries
/// neither payload nor the conveyances' preload.
fn other_side(ropes: &RopeSystem, study: &Study) -> RopeSystem {
    let mut other = ropes.reversed(study.profile.travel());
    if study.limits.other_side == OtherSide::Counterweight {
        other.conveyance_mass = study.limits.counterweight_mass;
    }
    other
}

/// The payload pairs (this conveyance, the other side) the slip and
/// difference checks compare.
fn payload_pairs(study: &Study) -> Vec<(f64, f64)> {
    let (lo, hi) = study.payload_range;
    match study.limits.other_side {
        OtherSide::EmptyConveyance => vec![(hi, lo)],
        OtherSide::LoadedConveyance => vec![(hi, hi)],
        OtherSide::Counterweight => vec![(hi, 0.0), (lo, 0.0)],
    }
}

/// The smallest static and dynamic slip factors over the cycle, with the
/// loaded conveyance rising and descending.
fn slip_factors(ropes: &RopeSystem, study: &Study, spec: &SlipSpec) -> (f64, f64) {
    let n = f64::from(ropes.head_ropes);
    let travel = study.profile.travel();
    let (mu, alpha) = (spec.friction_coefficient, spec.wrap_angle);
    let (mut stat, mut dynamic) = (f64::INFINITY, f64::INFINITY);
    for this in [ropes.clone(), ropes.reversed(travel)] {
        let other = other_side(&this, study);
        for (p, q) in payload_pairs(study) {
            for s in [0.0, travel] {
                let a = n * this.static_top_tension(p, s);
                let b = n * other.static_top_tension(q, s);
                stat = stat.min(slip_factor(mu, alpha, a, b));
            }
            // Accelerating or decelerating instants (the ends of a jerk
            // ramp can carry a rounding residue of a ≈ 1e-16).
            for k in study.profile.stage_ends().iter().filter(|k| k.a.abs() > 1e-9) {
                let a = n * this.top_tension(p, k);
                let b = n * other.top_tension(q, k);
                dynamic = dynamic.min(slip_factor(mu, alpha, a, b));
            }
        }
    }
    (stat, dynamic)
}

/// The smallest slip factor of the friction drive (eq. (46)) while the
/// safety brake stops the conveyance over the braking stage `brake` (its
/// deceleration in `brake.a` < 0, docs/model.md eq. (3c)), with the loaded
/// conveyance rising and descending, at the stage's ends (the tensions are
/// linear in the travel within it, so the linear-fractional σ is extreme
/// there); None when the study gives no friction drive
/// (`hoist.pulley_friction_coefficient`, `hoist.wrap_angle_deg`). `study`
/// is the study before the stop: the other side follows its travel.
pub fn braking_slip_factor(study: &Study, brake: &crate::model::stage::Stage) -> Option<f64> {
    let spec = study.limits.slip.as_ref()?;
    let ropes = study.ropes.clone();
    let n = f64::from(ropes.head_ropes);
    let travel = study.profile.travel();
    let mut least = f64::INFINITY;
    for this in [ropes.clone(), ropes.reversed(travel)] {
        let other = other_side(&this, study);
        for (p, q) in payload_pairs(study) {
            for k in [brake.at(brake.start), brake.at(brake.end)] {
                let a = n * this.top_tension(p, &k);
                let b = n * other.top_tension(q, &k);
                least = least.min(slip_factor(spec.friction_coefficient, spec.wrap_angle, a, b));
            }
        }
    }
    Some(least)
}

fn ge(name: &'static str, description: String, value: f64, limit: f64, improves_with_preload: bool) -> Constraint {
    Constraint {
        name,
        description,
        value,
        limit,
        unit: "",
        margin: value - limit,
        passes: value >= limit,
        unverified_rule: false,
        improves_with_preload,
    }
}

/// Check `study` with `added_preload` [kg] on both conveyances against its
/// rope-tension criteria.
pub fn check(study: &Study, added_preload: f64) -> TensionCheck {
    let mut ropes = study.ropes.clone();
    ropes.conveyance_mass += added_preload;
    let other = other_side(&ropes, study);
    let counterweight = study.limits.other_side == OtherSide::Counterweight;
    let hi = study.payload_range.1;
    let (dyn_a, stat_a) = side_maxima(&ropes, study, hi);
    let (dyn_b, stat_b) = side_maxima(&other, study, if counterweight { 0.0 } else { hi });
    // Per rope: the heaviest rope carries (1 + d) × the mean, or its
    // measured factor (docs/model.md eqs. (53), (54e)); the side totals are
    // the mean times n_h.
    let heaviest = crate::study::deviation::heaviest_factor(study);
    let mean_static = stat_a.max(stat_b);
    let max_dynamic = heaviest * dyn_a.max(dyn_b);
    let max_static = heaviest * mean_static;
    let n = f64::from(ropes.head_ropes);
    let heaviest_text = heaviest_text(study, heaviest);
    let difference = static_difference(study, &ropes, &other, n);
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
        let sf = fb / max_static;
        constraints.push(Constraint {
            name: "rope_safety_factor",
            description: format!(
                "F_b / max static rope tension = {:.0} kN / {:.2} kN ≥ {n_req:.3} from {from} at H = {h:.1} m (dynamic factor F_b / {:.2} kN = {:.3}){heaviest_text}",
                fb / 1e3,
                max_static / 1e3,
                max_dynamic / 1e3,
                fb / max_dynamic
            ),
            value: sf,
            limit: n_req,
            unit: "",
            margin: sf - n_req,
            passes: sf >= n_req,
            unverified_rule: unverified,
            improves_with_preload: false,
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
                n * mean_static,
                limit,
            ));
        }
        if matches!(reading, StaticReading::PerRope | StaticReading::Both) {
            constraints.push(le(
                "static_tension_per_rope",
                format!("maximum static tension of one rope{heaviest_text}"),
                max_static,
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
    let slip = limits
        .slip
        .as_ref()
        .map(|spec| (spec, slip_factors(&ropes, study, spec)));
    if let Some((spec, (s, d))) = &slip {
        let what = |kind: &str| {
            format!(
                "{kind} (e^(μα) − 1)·T_light/(T_heavy − T_light), side totals at the pulley, μ = {}, α = {:.0}°",
                spec.friction_coefficient,
                spec.wrap_angle.to_degrees()
            )
        };
        // Preload on both conveyances raises the lighter side's tension and
        // leaves the static difference: the factors rise. With a
        // counterweight only one side takes it, so they need not.
        if let Some(req) = spec.required_static {
            constraints.push(ge("slip_factor_static", what("at rest:"), *s, req, !counterweight));
        }
        if let Some(req) = spec.required_dynamic {
            constraints.push(ge(
                "slip_factor_dynamic",
                what("accelerating and decelerating, both directions:"),
                *d,
                req,
                !counterweight,
            ));
        }
    }
    TensionCheck {
        added_preload_kg: added_preload,
        max_rope_tension_n: max_dynamic,
        max_static_rope_tension_n: max_static,
        heaviest_rope_factor: heaviest,
        side_static_total_n: n * mean_static,
        static_difference_n: difference,
        suspended_length_m: h,
        safety_factor_dynamic: fb.map(|f| f / max_dynamic),
        safety_factor_static: fb.map(|f| f / max_static),
        required_safety_factor: required,
        slip_factor_static: slip.as_ref().map(|(_, (s, _))| *s),
        slip_factor_dynamic: slip.as_ref().map(|(_, (_, d))| *d),
        constraints,
    }
}

/// Which rope the per-rope figures are of, for the descriptions ("" when
/// the ropes share the load equally).
fn heaviest_text(study: &Study, heaviest: f64) -> String {
    let measured_max = study.rope_tension_factors.iter().copied().fold(f64::MIN, f64::max);
    if !study.rope_tension_factors.is_empty() && measured_max < 1.0 {
        " (every measured factor is below 1: the mean rope's tension)".to_string()
    } else if !study.rope_tension_factors.is_empty() {
        format!(
            " (the heaviest rope: its measured factor {} × the mean)",
            crate::output::num(heaviest)
        )
    } else if study.rope_tension_deviation > 0.0 {
        format!(
            " (the heaviest rope: (1 + d) × the mean, d = {} %)",
            crate::output::num(study.rope_tension_deviation * 100.0)
        )
    } else {
        String::new()
    }
}

/// The largest static tension difference between the two sides [N] (all
/// `n` head ropes), loaded against empty, at both ends of the travel.
fn static_difference(study: &Study, ropes: &RopeSystem, other: &RopeSystem, n: f64) -> f64 {
    let counterweight = study.limits.other_side == OtherSide::Counterweight;
    let (lo, hi) = study.payload_range;
    let travel = study.profile.travel();
    let mut difference: f64 = 0.0;
    for s in [0.0, travel] {
        if counterweight {
            for (p, _) in payload_pairs(study) {
                difference =
                    difference.max(n * (ropes.static_top_tension(p, s) - other.static_top_tension(0.0, s)).abs());
            }
        } else {
            let a = ropes.static_top_tension(hi, s) - other.static_top_tension(lo, s);
            let b = other.static_top_tension(hi, s) - ropes.static_top_tension(lo, s);
            difference = difference.max(n * a.abs()).max(n * b.abs());
        }
    }
    difference
}

/// One reading of the permitted static tension (docs/model.md eq. (44)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Reading {
    /// `side_total` or `per_rope`.
    pub reading: &'static str,
    /// What is compared, in words.
    pub description: &'static str,
    /// The static tension compared: the side total or one rope [kN].
    pub value_kn: f64,
    /// The permitted static tension T_perm [kN].
    pub limit_kn: f64,
    /// limit − value [kN] (negative: exceeded).
    pub margin_kn: f64,
    /// value ≤ limit.
    pub passes: bool,
}

/// Both readings of a permitted static tension `limit` [N], whichever the
/// study checks: the machine total of one side, and one rope.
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
            "per rope: maximum static tension of one rope",
            c.max_static_rope_tension_n,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Euler–Eytelwein by hand: μα = ln 2 gives e^{μα} − 1 = 1; sides of 300
    /// and 100 kN leave a reserve of 100 kN against 200 kN out of balance.
    #[test]
    fn slip_factor_by_hand() {
        let alpha = std::f64::consts::PI;
        let mu = 2f64.ln() / alpha;
        assert!((slip_factor(mu, alpha, 300.0, 100.0) - 0.5).abs() < 1e-12);
        assert!((slip_factor(mu, alpha, 100.0, 300.0) - 0.5).abs() < 1e-12);
        assert!(slip_factor(mu, alpha, 100.0, 100.0).is_infinite());
    }
}
