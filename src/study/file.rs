//! The study file as written: a serde mirror of the TOML with units in
//! every key. Unknown keys are rejected by name (`deny_unknown_fields`).
//! Optional keys are `Option`s here; defaults are applied in `validate`.

use crate::model::excitation::PhaseLaw;
use crate::model::tension::{Direction, TensionLaw};
use serde::Deserialize;

/// Kind of hoist.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HoistKind {
    /// Multirope friction (Koepe) hoist: P16.
    Friction,
    /// Drum (winding) hoist: P19.
    DrumWinder,
}

/// The whole study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    pub study: StudySection,
    pub hoist: HoistSection,
    pub rope: RopeSection,
    pub conveyance: ConveyanceSection,
    pub cycle: CycleSection,
    pub catenary: CatenarySection,
    pub sheave: SheaveSection,
    pub excitation: ExcitationSection,
    #[serde(default)]
    pub model: ModelSection,
    #[serde(default)]
    pub solver: SolverSection,
    #[serde(default)]
    pub criteria: CriteriaSection,
    #[serde(default)]
    pub analysis: AnalysisSection,
    pub sweep: Option<SweepSection>,
    #[serde(default)]
    pub vertical: VerticalSection,
    pub design: Option<DesignSection>,
    pub uncertainty: Option<UncertaintySection>,
    #[serde(default)]
    pub reference: ReferenceSection,
}

/// Publications the study reproduces and their published values
/// (`[[reference.sources]]`, `[[reference.published]]`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSection {
    #[serde(default)]
    pub sources: Vec<SourceEntry>,
    #[serde(default)]
    pub published: Vec<PublishedEntry>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceEntry {
    pub label: String,
    pub citation: String,
    pub doi: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PublishedEntry {
    pub source: String,
    pub quantity: String,
    pub value: f64,
    pub description: String,
    pub note: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    pub name: String,
    pub description: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoistSection {
    pub kind: HoistKind,
    pub head_ropes: i64,
    pub tail_ropes: i64,
    pub gravity_m_per_s2: Option<f64>,
    pub pulley_friction_coefficient: Option<f64>,
    pub wrap_angle_deg: Option<f64>,
    pub other_side: Option<super::limits::OtherSide>,
    pub counterweight_mass_kg: Option<f64>,
    pub rope_tension_deviation_percent: Option<f64>,
    pub rope_tension_factors: Option<Vec<f64>>,
    pub drum_rope_width_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RopeSection {
    pub linear_density_kg_per_m: f64,
    pub axial_stiffness_n: f64,
    pub tail_linear_density_kg_per_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConveyanceSection {
    pub self_mass_kg: f64,
    pub full_payload_kg: f64,
    pub payload_range_kg: Option<Vec<f64>>,
    pub guide_stiffness_n_per_m: Option<f64>,
    pub guide_damping_n_s_per_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleSection {
    pub direction: Option<Direction>,
    pub max_speed_m_per_s: f64,
    pub stage_durations_s: Vec<f64>,
    pub acceleration_m_per_s2: Option<f64>,
    pub initial_vertical_rope_length_m: f64,
    pub initial_tail_rope_length_m: f64,
    pub minimum_vertical_rope_length_m: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatenarySection {
    pub length_m: f64,
    pub tension_law: Option<TensionLaw>,
    pub angle_deg: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheaveSection {
    pub diameter_m: f64,
    pub inertia_kg_m2: Option<f64>,
}

/// The vertical rope model (`hoist simulate --span vertical`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerticalSection {
    pub modes: Option<i64>,
    pub conveyance_end: Option<crate::model::span::FarEnd>,
    pub longitudinal_modes: Option<i64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSection {
    pub amplitudes_mm: Vec<f64>,
    pub phases_deg: Option<Vec<f64>>,
    pub phase_law: Option<PhaseLaw>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    pub modes: Option<i64>,
    pub modal_damping_ratio: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    pub rtol: Option<f64>,
    pub atol_mm: Option<f64>,
    pub output_interval_s: Option<f64>,
    pub constant_speed_stage: Option<ConstantSpeedStage>,
    pub accelerating_stages: Option<AcceleratingStages>,
}

/// How the accelerating and decelerating stages are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AcceleratingStages {
    /// DOP853 with adaptive steps.
    TimeStepping,
    /// Interval by interval by the fourth-order Magnus exponential.
    Magnus,
}

/// How the constant-speed stage is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstantSpeedStage {
    /// Closed form (modal/exponential) when the stage is linear time-invariant.
    Exact,
    /// DOP853 like the other stages.
    TimeStepping,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriteriaSection {
    pub rope_spacing_mm: Option<f64>,
    pub amplitude_threshold_mm: Option<f64>,
    pub rope_minimum_breaking_force_n: Option<f64>,
    pub safety_factor_rule: Option<String>,
    pub required_safety_factor: Option<f64>,
    pub permitted_static_tension_n: Option<f64>,
    pub static_tension_reading: Option<super::limits::StaticReading>,
    pub permitted_static_tension_difference_n: Option<f64>,
    pub required_static_slip_factor: Option<f64>,
    pub required_dynamic_slip_factor: Option<f64>,
    pub convergence_limit_percent: Option<f64>,
    pub distance_proportion_percent: Option<f64>,
    pub distance_proportion_of: Option<ProportionOf>,
    pub tolerance_curve_amplitudes_mm: Option<Vec<f64>>,
    pub phases: Option<PhaseCriterion>,
    pub max_fleet_angle_deg: Option<f64>,
}

/// Which wobble phases the amplitude criteria judge (docs/model.md §11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseCriterion {
    /// The worst phases, exactly (eq. (51)): a bound for any phases.
    Worst,
    /// The study's phases (zero, or `excitation.phases_deg`).
    Study,
}

impl PhaseCriterion {
    /// The name used in study files and reports.
    pub fn name(self) -> &'static str {
        match self {
            PhaseCriterion::Worst => "worst",
            PhaseCriterion::Study => "study",
        }
    }
}

/// What a distance proportion is measured against (docs/model.md eq. (42)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ProportionOf {
    /// Half the rope spacing d/2: two ropes swinging towards each other.
    HalfSpacing,
    /// The whole spacing d.
    Spacing,
}

impl ProportionOf {
    /// The reference length for a spacing `d` [m].
    pub fn reference(self, d: f64) -> f64 {
        match self {
            ProportionOf::HalfSpacing => 0.5 * d,
            ProportionOf::Spacing => d,
        }
    }

    /// "d/2" or "d".
    pub fn symbol(self) -> &'static str {
        match self {
            ProportionOf::HalfSpacing => "d/2",
            ProportionOf::Spacing => "d",
        }
    }
}

/// Design variables, their bounds and the optimiser settings (`hoist optimize`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSection {
    pub added_preload_kg: Option<Vec<f64>>,
    pub preload_step_kg: Option<f64>,
    pub preload_tolerance_kg: Option<f64>,
    pub catenary_length_m: Option<Vec<f64>>,
    pub max_speed_m_per_s: Option<Vec<f64>>,
    pub tolerance_mm: Option<Vec<f64>>,
    pub thresholds_mm: Option<Vec<f64>>,
    pub orders: Option<Vec<i64>>,
    pub cost_per_tonne_preload: Option<f64>,
    pub cost_per_m_catenary: Option<f64>,
    pub cost_per_m_per_s_speed_loss: Option<f64>,
    pub load_step_kg: Option<f64>,
    pub contour_points: Option<i64>,
    pub max_evaluations: Option<i64>,
    pub sheave_height_m: Option<Vec<f64>>,
    pub sheave_distance_m: Option<Vec<f64>>,
    pub wobble_amplitudes_mm: Option<Vec<f64>>,
    pub cost_per_m_sheave_height: Option<f64>,
    pub cost_per_m_sheave_distance: Option<f64>,
    pub cost_per_mm_tolerance: Option<f64>,
    pub check_speed_percent: Option<f64>,
    pub check_position_m: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSection {
    pub loads_kg: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    pub load_from_kg: Option<f64>,
    pub load_to_kg: Option<f64>,
    pub load_step_kg: Option<f64>,
    pub orders: Option<Vec<i64>>,
    pub amplitudes_mm: Option<Vec<f64>>,
    pub combined: Option<bool>,
    pub margin_percent: Option<f64>,
    pub frequency_load_kg: Option<f64>,
    pub frequency_from_rad_per_s: Option<f64>,
    pub frequency_to_rad_per_s: Option<f64>,
    pub frequency_points: Option<i64>,
    pub speed_from_m_per_s: Option<f64>,
    pub speed_to_m_per_s: Option<f64>,
    pub phase_samples: Option<i64>,
    pub phase_seed: Option<i64>,
}

/// `[uncertainty]` as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySection {
    pub samples: Option<i64>,
    pub seed: Option<i64>,
    pub load_step_kg: Option<f64>,
    pub rtol: Option<f64>,
    pub accelerating_stages: Option<AcceleratingStages>,
    pub rope_linear_density_kg_per_m: Option<DistributionEntry>,
    pub axial_stiffness_n: Option<DistributionEntry>,
    pub catenary_length_m: Option<DistributionEntry>,
    pub sheave_diameter_m: Option<DistributionEntry>,
    pub max_speed_m_per_s: Option<DistributionEntry>,
    pub modal_damping_ratio: Option<DistributionEntry>,
}

/// One uncertain parameter as written, e.g.
/// `catenary_length_m = { distribution = "uniform", min = 43.5, max = 44.3 }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistributionEntry {
    pub distribution: String,
    pub min: f64,
    pub max: f64,
    pub mean: Option<f64>,
    pub std_dev: Option<f64>,
}
