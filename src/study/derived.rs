//! Derived quantities of a validated study that an engineer checks before
//! simulating: wave speeds, catenary natural frequencies by stage and load,
//! excitation frequencies at maximum speed, rope tensions.

use super::Study;
use crate::model::drive::{Case, Drive};

/// Values of one quantity at the start and end of a stage.
pub type Range = (f64, f64);

/// One stage of the cycle at one payload.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageRow {
    /// Payload M_l [kg] (one of [`reference_loads`]).
    pub payload_kg: f64,
    /// "acceleration", "constant speed" or "deceleration".
    pub stage: &'static str,
    /// Time t at the stage's start and end [s].
    pub time_s: Range,
    /// Catenary tension T_c per head rope under the study's tension law at the stage's start and
    /// end [kN] (docs/model.md eqs. (8a)–(8c)).
    pub catenary_tension_kn: Range,
    /// Transverse wave speed c = √(T_c/ρ) of the catenary at the stage's start and end [m/s]
    /// (docs/model.md eq. (16)).
    pub wave_speed_m_per_s: Range,
    /// Catenary fundamental f₁ of the moving string at the stage's start and end [Hz]
    /// (docs/model.md eq. (21)).
    pub catenary_f1_hz: Range,
    /// Quasistatic tension T of one head rope at the head sheave at the stage's start and end
    /// [kN] (docs/model.md eq. (6)).
    pub rope_tension_kn: Range,
}

/// One wobble order at maximum speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderRow {
    /// Wobble order m.
    pub order: u32,
    /// Wobble amplitude A_m [mm].
    pub amplitude_mm: f64,
    /// Angular excitation frequency ω_m = m v_max/R [rad/s] (docs/model.md eq. (12)).
    pub frequency_rad_per_s: f64,
    /// Excitation frequency f_m = m v_max/(2πR) [Hz] (docs/model.md eq. (12)).
    pub frequency_hz: f64,
}

/// Static tensions at one payload at the start of the cycle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StaticRow {
    /// Payload M_l [kg] (one of [`reference_loads`]).
    pub payload_kg: f64,
    /// Static tension of one head rope at the head sheave [kN].
    pub static_tension_per_rope_kn: f64,
    /// Sum over the head ropes of this side [kN].
    pub static_tension_side_kn: f64,
    /// Maximum quasistatic (dynamic, g + a) tension of one rope over the cycle [kN].
    pub max_rope_tension_kn: f64,
}

/// Everything `hoist check` prints after the inputs.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Derived {
    /// Head-sheave radius R [m].
    pub sheave_radius_m: f64,
    /// Total travel of the cycle s(t₃) [m] (docs/model.md eq. (2)).
    pub travel_m: f64,
    /// Total cycle time [s].
    pub cycle_time_s: f64,
    /// Vertical rope length l at the end of the travel [m] (docs/model.md eq. (3)).
    pub final_vertical_rope_length_m: f64,
    /// Tail rope length l_t at the end of the travel [m] (docs/model.md eq. (3)).
    pub final_tail_rope_length_m: f64,
    /// One row per stage of nonzero duration at each reference payload.
    pub stages: Vec<StageRow>,
    /// One row per wobble order of the study.
    pub orders: Vec<OrderRow>,
    /// One row per reference payload.
    pub static_tensions: Vec<StaticRow>,
}

/// The payloads worth showing: range ends, full payload and analysis loads.
pub fn reference_loads(study: &Study) -> Vec<f64> {
    let mut loads = vec![study.payload_range.0, study.full_payload, study.payload_range.1];
    loads.extend(&study.analysis_loads);
    loads.sort_by(f64::total_cmp);
    loads.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    loads
}

/// Compute the derived quantities.
pub fn derive(study: &Study) -> Derived {
    let mut stages = Vec::new();
    let mut statics = Vec::new();
    for payload in reference_loads(study) {
        let drive = Drive::new(
            study.catenary_inputs(),
            &Case {
                payload,
                orders: vec![],
            },
        );
        for (kind, first, last) in study.profile.phases() {
            let ends = [study.profile.stage(first).start, study.profile.stage(last).end];
            if ends[1] <= ends[0] {
                continue;
            }
            // Each end by its own stage's formula.
            let at = |f: &dyn Fn(usize, f64) -> f64| (f(first, ends[0]), f(last, ends[1]));
            let rope = at(&|k, t| study.ropes.top_tension(payload, &study.profile.in_stage(k, t)) / 1e3);
            stages.push(StageRow {
                payload_kg: payload,
                stage: kind.noun(),
                time_s: (ends[0], ends[1]),
                catenary_tension_kn: at(&|k, t| drive.catenary_tension(k, t) / 1e3),
                wave_speed_m_per_s: at(&|k, t| (drive.catenary_tension(k, t) / study.ropes.rho).sqrt()),
                catenary_f1_hz: at(&|k, t| drive.f1(k, t)),
                rope_tension_kn: rope,
            });
        }
        let per_rope = study.ropes.static_top_tension(payload, 0.0) / 1e3;
        statics.push(StaticRow {
            payload_kg: payload,
            static_tension_per_rope_kn: per_rope,
            static_tension_side_kn: per_rope * f64::from(study.ropes.head_ropes),
            max_rope_tension_kn: study.ropes.max_top_tension(&study.profile, payload) / 1e3,
        });
    }
    let orders = study
        .orders
        .iter()
        .map(|o| OrderRow {
            order: o.m,
            amplitude_mm: o.amplitude * 1e3,
            frequency_rad_per_s: crate::model::excitation::order_angular_frequency(
                o.m,
                study.profile.max_speed(),
                study.sheave_radius,
            ),
            frequency_hz: crate::model::excitation::order_frequency_hz(
                o.m,
                study.profile.max_speed(),
                study.sheave_radius,
            ),
        })
        .collect();
    let travel = study.profile.travel();
    Derived {
        sheave_radius_m: study.sheave_radius,
        travel_m: travel,
        cycle_time_s: study.profile.duration(),
        final_vertical_rope_length_m: study.ropes.vertical_length(travel),
        final_tail_rope_length_m: study.ropes.tail_length(travel),
        stages,
        orders,
        static_tensions: statics,
    }
}
