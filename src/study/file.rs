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
    /// `[study]`: the study's name and description.
    pub study: StudySection,
    /// `[hoist]`: the hoist kind, the rope counts, gravity, the friction drive and the rope tension factors.
    pub hoist: HoistSection,
    /// `[rope]`: the head and tail ropes.
    pub rope: RopeSection,
    /// `[conveyance]`: the conveyance's masses and roller guides.
    pub conveyance: ConveyanceSection,
    /// `[cycle]`: the speed profile of the hoisting cycle and the initial rope lengths.
    pub cycle: CycleSection,
    /// `[catenary]`: the rope from the head sheave to the friction pulley or the drum.
    pub catenary: CatenarySection,
    /// `[sheave]`: the head sheave.
    pub sheave: SheaveSection,
    /// `[excitation]`: the axial wobble of the head sheave.
    pub excitation: ExcitationSection,
    /// `[model]`: the catenary's Galerkin modes and the modal damping; all defaults when left out.
    #[serde(default)]
    pub model: ModelSection,
    /// `[solver]`: the integrator settings; all defaults when left out.
    #[serde(default)]
    pub solver: SolverSection,
    /// `[criteria]`: the amplitude, convergence and rope-tension criteria; all defaults when left out.
    #[serde(default)]
    pub criteria: CriteriaSection,
    /// `[analysis]`: the payloads `hoist run` simulates; all defaults when left out.
    #[serde(default)]
    pub analysis: AnalysisSection,
    /// `[sweep]`: the load sweep of a friction hoist; when present, `hoist run` also runs it.
    pub sweep: Option<SweepSection>,
    /// `[vertical]`: the vertical rope model; all defaults when left out.
    #[serde(default)]
    pub vertical: VerticalSection,
    /// `[design]`: the design optimiser's input; when present, `hoist run` also runs the design searches.
    pub design: Option<DesignSection>,
    /// `[uncertainty]`: the uncertainty bands of the load sweep (friction hoists with a `[sweep]`); none when left out.
    pub uncertainty: Option<UncertaintySection>,
    /// `[reference]`: the publications the study reproduces and their published values; none when left out.
    #[serde(default)]
    pub reference: ReferenceSection,
    /// `[stops]`: emergency stops by the safety brake (docs/model.md eq. (3c)); when present,
    /// `hoist run` scans the brake position over the shaft.
    pub stops: Option<StopsSection>,
}

/// `[stops]`: the safety brake applied anywhere in the shaft (docs/model.md eq. (3c)).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopsSection {
    /// Brake deceleration d_b [m/s²], > 0 and below g; required.
    pub deceleration_m_per_s2: f64,
    /// Brake positions on an even grid over the travel (its ends left out), 2–2000; default 400. The three
    /// largest local maxima are refined by golden section to 0.05 m of travel.
    pub positions: Option<i64>,
    /// Standing time after the conveyance has stopped [s], ≥ 0; default 10.
    pub standing_s: Option<f64>,
}

/// Publications the study reproduces and their published values
/// (`[[reference.sources]]`, `[[reference.published]]`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSection {
    /// `[[reference.sources]]`: one entry per publication; default none.
    #[serde(default)]
    pub sources: Vec<SourceEntry>,
    /// `[[reference.published]]`: one entry per published value; default none.
    #[serde(default)]
    pub published: Vec<PublishedEntry>,
    /// `[[reference.remedy]]`: a source's own design change, reproduced on its criterion beside the
    /// governing one (friction hoists); default none.
    #[serde(default)]
    pub remedy: Vec<RemedyEntry>,
    /// Drum winders: also run every span under the other phase law and show
    /// it beside the study's (the papers' law θ = v(t)·t/R against the rope
    /// travel, docs/model.md §13.3), a reproduction aid; default false.
    pub compare_phase_laws: Option<bool>,
}

/// One `[[reference.remedy]]` entry: a preload a source adds to escape a
/// resonance, judged on the source's narrower criterion (some orders alone,
/// at the study's phases) and on the study's governing criterion.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RemedyEntry {
    /// The `label` of the `[[reference.sources]]` entry the remedy comes from.
    pub source: String,
    /// What the source does and why, in words (section, case).
    pub description: String,
    /// The preload the source adds to both conveyances [kg]; finite, > 0.
    pub added_preload_kg: f64,
    /// The orders the source judges, each alone at the study's phases; each 1–50 with a non-zero excitation
    /// amplitude.
    pub orders: Vec<i64>,
}

/// One `[[reference.sources]]` entry: a publication the study reproduces.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SourceEntry {
    /// Short label used in reports and named by `[[reference.published]]` entries; required, non-empty, unique
    /// among the sources.
    pub label: String,
    /// Authors, title, journal, year and article; required, non-empty.
    pub citation: String,
    /// The DOI, if any.
    pub doi: Option<String>,
}

/// One `[[reference.published]]` entry: a published value shown beside the engine's own.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PublishedEntry {
    /// The `label` of the `[[reference.sources]]` entry the value comes from.
    pub source: String,
    /// The engine quantity it compares with: one of the hoist kind's quantities (`Published::quantities`), e.g.
    /// `max_rope_tension_kn` (friction hoist) or `catenary_lifting_total_mm` (drum winder).
    pub quantity: String,
    /// The published value, in the unit the quantity name ends with (`_kn`, `_mm`); finite and non-zero.
    pub value: f64,
    /// What was published, in words (figure, case).
    pub description: String,
    /// Why the engine's value differs, if it does.
    pub note: Option<String>,
}

/// `[study]`: the study's identity.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Short name; names the report folder `reports/<name>/`. Required; after trimming non-empty and only ASCII
    /// letters, digits, `-`, `_` and `.`.
    pub name: String,
    /// Free text shown in reports; default empty.
    pub description: Option<String>,
}

/// `[hoist]`: the kind of hoist, its ropes, gravity, the friction drive and the rope tension factors.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HoistSection {
    /// Friction (Koepe) hoist or drum winder: decides what `hoist run` computes and which commands accept the study.
    pub kind: HoistKind,
    /// Number of head (hoisting) ropes n_h, 1–64; a drum winder's parallel ropes are written as one equivalent rope.
    pub head_ropes: i64,
    /// Number of tail (balance) ropes n_t, 0–64 (a drum winder has none); > 0 needs
    /// `rope.tail_linear_density_kg_per_m`.
    pub tail_ropes: i64,
    /// Gravitational acceleration g [m/s²] used in every tension; > 0, default 9.81.
    pub gravity_m_per_s2: Option<f64>,
    /// Rope–pulley friction coefficient μ of the slip check (docs/model.md eq. (46)), 0 < μ ≤ 1; friction hoists
    /// only, together with `wrap_angle_deg`, and required with any slip factor. Default none (no slip check).
    pub pulley_friction_coefficient: Option<f64>,
    /// Wrap angle α [°] of the ropes on the friction pulley, 0 < α ≤ 720; friction hoists only, together with
    /// `pulley_friction_coefficient`.
    pub wrap_angle_deg: Option<f64>,
    /// What hangs on the other side of the friction pulley; default `"empty_conveyance"`; friction hoists only.
    pub other_side: Option<super::limits::OtherSide>,
    /// Mass of the counterweight [kg], > 0; required with, and only with, `other_side = "counterweight"`.
    pub counterweight_mass_kg: Option<f64>,
    /// Each head rope's tension lies within ±d [%] of the mean (docs/model.md eq. (53)); 0 ≤ d < 100, default 0
    /// (equal shares). A value > 0 on friction hoists only: the load sweep is then judged for the worst rope.
    pub rope_tension_deviation_percent: Option<f64>,
    /// Measured tension factors of the head ropes, each rope's tension over the mean (docs/model.md eq. (54e)): one
    /// per head rope, each 0 < f < 2, averaging 1 within 0.005; friction hoists only, not with a deviation > 0.
    pub rope_tension_factors: Option<Vec<f64>>,
    /// Width W [m] of the drum face the rope is wound across, for the fleet angle (docs/model.md eq. (59)),
    /// 0 < W ≤ 20; drum winders only. Default none (the fleet angle is not checked).
    pub drum_rope_width_m: Option<f64>,
}

/// `[rope]`: the head and tail ropes.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RopeSection {
    /// Linear density ρ of one head rope [kg/m]; > 0, required.
    pub linear_density_kg_per_m: f64,
    /// Axial stiffness EA of one head rope [N]; > 0, required. Enters only through the longitudinal coupling
    /// (`vertical.longitudinal_modes` > 0).
    pub axial_stiffness_n: f64,
    /// Linear density ρ_t of one tail rope [kg/m] (docs/model.md eq. (4)): required, and > 0, when
    /// `hoist.tail_ropes` > 0; otherwise ≥ 0 and unused (default 0).
    pub tail_linear_density_kg_per_m: Option<f64>,
}

/// `[conveyance]`: the conveyance's masses and roller guides.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConveyanceSection {
    /// Mass M_c of the whole conveyance, preload included [kg]; > 0, required. Shared over the head ropes.
    pub self_mass_kg: f64,
    /// Rated payload M_l [kg]; ≥ 0, required.
    pub full_payload_kg: f64,
    /// Operating payload range `[min, max]` [kg]: two values, each ≥ 0, max ≥ min; default `[0, full_payload_kg]`.
    pub payload_range_kg: Option<Vec<f64>>,
    /// Roller-guide stiffness k of the whole conveyance [N/m], ≥ 0 (0: laterally free). Required for a guided
    /// conveyance end; if given, `vertical.conveyance_end` defaults to `"guided"`.
    pub guide_stiffness_n_per_m: Option<f64>,
    /// Roller-guide damping c of the whole conveyance [N·s/m], ≥ 0; default 0. Used only with a guided end.
    pub guide_damping_n_s_per_m: Option<f64>,
}

/// `[cycle]`: the speed profile of the hoisting cycle (a trapezoid, docs/model.md eqs. (1)–(3), or jerk-limited, eq. (3b)), the standing
/// time after it (eq. (3a)) and the initial rope lengths.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleSection {
    /// Direction of the analysed conveyance: `"lifting"` (default, l = l₀ − s) or `"lowering"` (l = l₀ + s).
    pub direction: Option<Direction>,
    /// Speed profile: `"trapezoid"` (default: constant acceleration, speed and deceleration, docs/model.md eq. (1)),
    /// `"s_curve"` (jerk-limited speed changes with optional creep stages, eq. (3b); needs `travel_m`,
    /// `acceleration_m_per_s2` and `jerk_m_per_s3`) or `"trace"` (a logged trip, eq. (3d); needs `motion_trace`
    /// and `travel_m`, the shaft's travel it is checked against).
    pub profile: Option<ProfileKind>,
    /// Jerk limits of an `"s_curve"` [m/s³], each > 0: one value for all, or four — at the start and the end of a
    /// speed-up, at the start and the end of a slow-down.
    pub jerk_m_per_s3: Option<OneOrMore>,
    /// Creep speed v_c of an `"s_curve"` [m/s], 0 < v_c < v_max; required with a creep distance.
    pub creep_speed_m_per_s: Option<f64>,
    /// Distance travelled at the creep speed at the start of the travel (out of the loading pocket) [m], ≥ 0;
    /// default 0 (no creep stage).
    pub creep_start_m: Option<f64>,
    /// Distance travelled at the creep speed at the end of the travel (into the tipping position) [m], ≥ 0;
    /// default 0 (no creep stage).
    pub creep_end_m: Option<f64>,
    /// Speed v_max of the constant-speed stage [m/s]; > 0 and below the catenary's transverse wave speed; required
    /// except with `profile = "trace"`, where it is the logged trip's top speed when left out, and given it runs
    /// the trip that much faster or slower (times scaled, docs/model.md eq. (3d)).
    pub max_speed_m_per_s: Option<f64>,
    /// A logged trip with `profile = "trace"`: a CSV file (path relative to the study file) with the header
    /// `time_s` or `time_ms`, then `position_m`, `position_mm`, `speed_m_per_s` or `speed_mm_per_s`, and one row per
    /// sample from rest to rest (docs/model.md eq. (3d)).
    pub motion_trace: Option<String>,
    /// RMS position error allowed to the smoothing of `motion_trace` [mm], > 0, default 1: for a position trace the
    /// smoothest spline within it is taken (set it to the logger's noise).
    pub trace_position_tolerance_mm: Option<f64>,
    /// RMS speed error allowed to the smoothing of `motion_trace` [m/s], > 0, default 0.01: for a speed trace the
    /// smoothest spline within it is taken.
    pub trace_speed_tolerance_m_per_s: Option<f64>,
    /// RMS acceleration error allowed to the smoothing of `motion_trace` [m/s²], > 0, default 0.05 (checked and
    /// reported).
    pub trace_acceleration_tolerance_m_per_s2: Option<f64>,
    /// Durations `[t₁, t₂, t₃]` of acceleration, constant speed and deceleration [s]: t₁ > 0, t₂ ≥ 0, t₃ > 0,
    /// at most 3600 s in all, and the rope taut throughout; required unless `travel_m` is given.
    pub stage_durations_s: Option<Vec<f64>>,
    /// The conveyance's travel s_end over the cycle [m], > 0: with `acceleration_m_per_s2` (and optionally
    /// `deceleration_m_per_s2`) instead of `stage_durations_s`, the durations follow (docs/model.md eq. (3)).
    pub travel_m: Option<f64>,
    /// Acceleration a₁ [m/s²], > 0: with `travel_m`, it sets t₁ = v_max/a₁; with `stage_durations_s`, an optional
    /// cross-check within 0.5 % of v_max/t₁ that never changes the profile.
    pub acceleration_m_per_s2: Option<f64>,
    /// Deceleration a₃ [m/s²], > 0: with `travel_m`, t₃ = v_max/a₃ (default: the acceleration); with
    /// `stage_durations_s`, an optional cross-check within 0.5 % of v_max/t₃.
    pub deceleration_m_per_s2: Option<f64>,
    /// Vertical rope length l₀ from the head sheave to the conveyance at t = 0 [m]; > 0, longer than the lifting
    /// travel, and never shorter than `minimum_vertical_rope_length_m` over the cycle; required.
    pub initial_vertical_rope_length_m: f64,
    /// Tail rope length l_t0 at t = 0 [m]; ≥ 0; required with tail ropes (then at least the travel when
    /// lowering); without tail ropes it may be left out (0).
    pub initial_tail_rope_length_m: Option<f64>,
    /// Shortest vertical rope length l_min the cycle may reach [m]; > 0, default 10.
    pub minimum_vertical_rope_length_m: Option<f64>,
    /// Standing time t_w after the travel [s], ≥ 0, default 0: the conveyance stands at its end position with
    /// the sheave at rest while the ropes keep vibrating, and every criterion judges that time too
    /// (docs/model.md eq. (3a)). Not with `excitation.phase_law = "paper"`.
    pub dwell_s: Option<f64>,
}

/// The speed profile of `[cycle]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileKind {
    /// Constant acceleration, constant speed, constant deceleration (eq. (1)).
    Trapezoid,
    /// Jerk-limited speed changes with optional creep stages (eq. (3b)).
    SCurve,
    /// A logged trip, `cycle.motion_trace`, smoothed by a spline (eq. (3d)).
    Trace,
}

/// A number, or a list of numbers.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum OneOrMore {
    /// One value for all.
    One(f64),
    /// One value each.
    More(Vec<f64>),
}

/// `[catenary]`: the rope from the head sheave to the friction pulley (friction hoist) or the drum (drum winder).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatenarySection {
    /// Catenary length L_c [m]; > 0, required.
    pub length_m: f64,
    /// Which tension the catenary carries (docs/model.md eqs. (8a)–(8c)); default `"top_of_vertical_rope"`.
    pub tension_law: Option<TensionLaw>,
    /// Slope θ of the catenary to the horizontal [°], 0 ≤ θ < 90; default 0. Drum winder only: the tension falls
    /// towards the drum (docs/model.md eq. (9)); the friction-hoist catenary does not use it.
    pub angle_deg: Option<f64>,
}

/// `[sheave]`: the head sheave.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheaveSection {
    /// Head-sheave diameter D [m]; > 0, required. R = D/2 sets the wobble angle (docs/model.md eqs. (11a), (11b)).
    pub diameter_m: f64,
    /// Head-sheave moment of inertia J_s [kg·m²], > 0. Required for a drum winder with
    /// `vertical.longitudinal_modes` > 0 (the rim inertia J_s/R² couples the catenary and the vertical rope).
    pub inertia_kg_m2: Option<f64>,
}

/// The vertical rope model (`hoist simulate --span vertical`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerticalSection {
    /// Transverse sine modes of the vertical rope, 1–200; default the mode-count rule of docs/model.md §7 at the
    /// longest rope length.
    pub modes: Option<i64>,
    /// Condition at the conveyance end: `"clamped"` or `"guided"` (needs `conveyance.guide_stiffness_n_per_m`);
    /// default `"guided"` if that stiffness is given, else `"clamped"`.
    pub conveyance_end: Option<crate::model::span::FarEnd>,
    /// Longitudinal sine modes coupled to the transverse motion (docs/model.md §8), 0–50; default 0 (transverse
    /// only). A drum winder needs `sheave.inertia_kg_m2` for > 0, and 0 with a `[design]` section.
    pub longitudinal_modes: Option<i64>,
}

/// `[excitation]`: the axial wobble of the head sheave, e(t) = Σ_m A_m sin(m θ(t) + φ_m) (docs/model.md
/// eq. (10)).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExcitationSection {
    /// Amplitudes A_m [mm] of orders m = 1, 2, 3, … in list order: 1–50 values, each ≥ 0, at least one > 0;
    /// required unless `runout_trace` is given.
    pub amplitudes_mm: Option<Vec<f64>>,
    /// Phases φ_m [°] of the orders: at most one per amplitude, each from −360 to 360; missing entries are 0
    /// (default all 0).
    pub phases_deg: Option<Vec<f64>>,
    /// How the sheave angle θ follows the motion (docs/model.md eqs. (11a), (11b)); default `"rope_travel"`.
    pub phase_law: Option<PhaseLaw>,
    /// Orders 1…M of the order-sensitivity table of `hoist run` (docs/model.md §12c), 0–50; default 24 for a
    /// friction hoist (0: no table); drum winders: 0 only (not yet built for them).
    pub sensitivity_orders: Option<i64>,
    /// A measured axial runout trace of the head sheave (docs/model.md eq. (10b)): a CSV file, relative to
    /// the study file, with the header `angle_deg` or `angle_rad`, then `runout_mm`, `runout_um` or
    /// `runout_m`, and one revolution of rows; its harmonics 1…`runout_orders` by least squares are the
    /// amplitudes and phases. Not with `amplitudes_mm` or `phases_deg`.
    pub runout_trace: Option<String>,
    /// Orders 1…M fitted to `runout_trace`, 1–50; default 3; only with `runout_trace`.
    pub runout_orders: Option<i64>,
}

/// `[model]`: the catenary's Galerkin model and the modal damping.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSection {
    /// Galerkin sine modes N of the catenary, 1–200; default 10.
    pub modes: Option<i64>,
    /// Modal damping ratio ζ on every transverse sine mode, a fraction of critical, 0 ≤ ζ < 1; default 0
    /// (undamped).
    pub modal_damping_ratio: Option<f64>,
    /// Bending stiffness EI of one rope [N·m²], ≥ 0; default 0 (the string
    /// of docs/model.md eq. (16)). Friction-hoist catenary only (eq. (64)).
    pub bending_stiffness_n_m2: Option<f64>,
    /// Where EI comes from (a datasheet, a test, a formula and its inputs);
    /// required when `bending_stiffness_n_m2` > 0.
    pub bending_stiffness_source: Option<String>,
    /// Stiffness-proportional damping coefficient β [s], ≥ 0; default 0:
    /// mode m of the rope at rest gets the damping ratio β ω_m/2 on top of
    /// ζ (docs/model.md eq. (65)). Friction-hoist catenary only.
    pub stiffness_damping_s: Option<f64>,
}

/// `[solver]`: the integrator settings (docs/model.md §9).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverSection {
    /// Relative tolerance of the adaptive DOP853 integrator, 1e-13 to 1e-2; default 1e-8.
    pub rtol: Option<f64>,
    /// Absolute tolerance on the modal displacements [mm], > 0; default rtol × max(Σ|A_m|, 1e-6 m) of the case
    /// (a unit amplitude for the worst-phase envelope runs).
    pub atol_mm: Option<f64>,
    /// Interval of the written time history [s], > 0 and at most the cycle time; default 0.01.
    pub output_interval_s: Option<f64>,
    /// How the constant-speed stage (and a standing time) is solved; default `"exact"`.
    pub constant_speed_stage: Option<ConstantSpeedStage>,
    /// How the accelerating and decelerating stages are solved; default `"time_stepping"`.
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

/// `[criteria]`: the amplitude criterion, the convergence limit and the rope-tension criteria (docs/model.md §11).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriteriaSection {
    /// Centre distance d of adjacent ropes [mm], > 0; default 350.
    pub rope_spacing_mm: Option<f64>,
    /// Collision threshold on the largest midspan amplitude [mm] (docs/model.md eq. (41)), > 0; default d/2, or
    /// from `distance_proportion_percent` (not both).
    pub amplitude_threshold_mm: Option<f64>,
    /// Minimum breaking force F_b of one head rope [N], > 0, for the safety factor (docs/model.md eq. (43)); given
    /// if and only if `safety_factor_rule` or `required_safety_factor` is.
    pub rope_minimum_breaking_force_n: Option<f64>,
    /// Id of a rule of `src/study/safety_rules.toml` for this `hoist.kind`, giving the required safety factor; not
    /// with `required_safety_factor`.
    pub safety_factor_rule: Option<String>,
    /// Required rope safety factor written directly, ≥ 1; not with `safety_factor_rule`.
    pub required_safety_factor: Option<f64>,
    /// Permitted static tension [N], > 0 (docs/model.md eq. (44)), read as `static_tension_reading` says.
    pub permitted_static_tension_n: Option<f64>,
    /// How `permitted_static_tension_n` is read; default `"side_total"`; only with that key.
    pub static_tension_reading: Option<super::limits::StaticReading>,
    /// Permitted static tension difference between the two sides [N], > 0 (docs/model.md eq. (45)).
    pub permitted_static_tension_difference_n: Option<f64>,
    /// Least static slip safety factor of the friction drive (docs/model.md eq. (46)), ≥ 1; needs
    /// `hoist.pulley_friction_coefficient` and `hoist.wrap_angle_deg`.
    pub required_static_slip_factor: Option<f64>,
    /// Least dynamic slip safety factor (accelerating and decelerating, both directions), ≥ 1; needs
    /// `hoist.pulley_friction_coefficient` and `hoist.wrap_angle_deg`.
    pub required_dynamic_slip_factor: Option<f64>,
    /// Largest relative change ε [%] of the governing maximum between N and 2N modes and between rtol and rtol/10
    /// (docs/model.md eq. (47)), 0 < ε ≤ 50; default 1.
    pub convergence_limit_percent: Option<f64>,
    /// The amplitude threshold as a distance proportion P [%] of `distance_proportion_of` (docs/model.md eq. (42)),
    /// 0 < P ≤ 100; not with `amplitude_threshold_mm`.
    pub distance_proportion_percent: Option<f64>,
    /// Reference length of `distance_proportion_percent`; default `"half_spacing"`; only with that key.
    pub distance_proportion_of: Option<ProportionOf>,
    /// Equal wobble amplitudes [mm] of the drum-winder tolerance curves, each > 0, at most 20 values; the study's
    /// own largest amplitude is always added.
    pub tolerance_curve_amplitudes_mm: Option<Vec<f64>>,
    /// Which wobble phases the amplitude criteria judge; default `"worst"` (`"study"` for a drum winder with
    /// `vertical.longitudinal_modes` > 0, which takes `"study"` only).
    pub phases: Option<PhaseCriterion>,
    /// Required margin of a wobble-tolerance specification below the amplitude threshold [%], 0 ≤ margin < 100
    /// (friction hoist): the specified tolerances keep the governing criterion at most (1 − margin/100)·Y_thr;
    /// default 10.
    pub tolerance_margin_percent: Option<f64>,
    /// Weights w_m of the per-order tolerance plan, one per excited order in order, each > 0 (friction hoist):
    /// the plan maximises Σ_m w_m log B_m, so a larger weight gives that order a larger share of the budget;
    /// default all 1.
    pub tolerance_weights: Option<Vec<f64>>,
    /// Largest fleet angle the drum-winder design accepts [°] (docs/model.md eq. (59)), 0 < α_max < 10; default 1.5;
    /// only with `hoist.drum_rope_width_m`.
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
    /// Friction hoist: bounds `[lower, upper]` of the preload added to both conveyances [kg], each ≥ 0; default
    /// none (no preload variable).
    pub added_preload_kg: Option<Vec<f64>>,
    /// Friction hoist: step of the coarse preload scan when it cannot run on the load grid [kg], > 0, with
    /// (upper − lower)/step ≤ 1000; default 1000.
    pub preload_step_kg: Option<f64>,
    /// Friction hoist: resolution of the refined (Brent) preload [kg], > 0; default 10.
    pub preload_tolerance_kg: Option<f64>,
    /// Friction hoist: bounds `[lower, upper]` of the catenary length [m], each > 0; default none (fixed).
    pub catenary_length_m: Option<Vec<f64>>,
    /// Bounds `[lower, upper]` of the maximum speed [m/s], each > 0 (the cycle keeps its travel and accelerations);
    /// default none (fixed).
    pub max_speed_m_per_s: Option<Vec<f64>>,
    /// Bounds `[lower, upper]` of the wobble tolerance per order [mm], each > 0; default `[0.01, 10]`. On a drum
    /// winder, giving it makes the equal per-order tolerance a variable (the study's amplitudes must then be
    /// equal); left out, the tolerance stays fixed.
    pub tolerance_mm: Option<Vec<f64>>,
    /// Friction hoist: amplitude thresholds to design for [mm], at least one, each > 0; default the criteria's
    /// amplitude threshold.
    pub thresholds_mm: Option<Vec<f64>>,
    /// Friction hoist: orders the amplitude criterion covers, each 1–50 with a non-zero excitation amplitude;
    /// default every excited order alone and all together.
    pub orders: Option<Vec<i64>>,
    /// Friction hoist: cost weight w_p per tonne of added preload (docs/model.md eq. (49)), ≥ 0; default 1.
    pub cost_per_tonne_preload: Option<f64>,
    /// Friction hoist: cost weight w_L per metre of catenary length change (docs/model.md eq. (49)), ≥ 0; default 1.
    pub cost_per_m_catenary: Option<f64>,
    /// Cost weight w_v per m/s of maximum-speed reduction (docs/model.md eqs. (49), (60)), ≥ 0; default 10.
    pub cost_per_m_per_s_speed_loss: Option<f64>,
    /// Friction hoist: payload step of the design evaluations [kg], > 0; default the payload-range width / 100
    /// (1 if the width is 0).
    pub load_step_kg: Option<f64>,
    /// Contour-grid points per axis, 2–101; default 9.
    pub contour_points: Option<i64>,
    /// Evaluation budget of the multi-variable design search (the grid, its refinement and the baseline),
    /// 4–10 000; default 400.
    pub max_evaluations: Option<i64>,
    /// Resolution the multi-variable search refines catenary length and head-sheave position to [m], > 0;
    /// default 0.05.
    pub resolution_m: Option<f64>,
    /// Resolution the multi-variable search refines the maximum speed to [m/s], > 0; default 0.05.
    pub speed_resolution_m_per_s: Option<f64>,
    /// Drum winder: bounds `[lower, upper]` of the head-sheave height H above the drum axis [m]
    /// (docs/model.md eq. (58)), each > 0; default none (fixed at L_c sin θ).
    pub sheave_height_m: Option<Vec<f64>>,
    /// Drum winder: bounds `[lower, upper]` of the horizontal distance D from the drum axis to the head-sheave
    /// axis [m] (docs/model.md eq. (58)), each > 0; default none (fixed at L_c cos θ).
    pub sheave_distance_m: Option<Vec<f64>>,
    /// Drum winder: equal per-order wobble amplitudes [mm], one search each; 1–10 values, each > 0 and ≤ 1000;
    /// default the study's amplitudes; not with `tolerance_mm`.
    pub wobble_amplitudes_mm: Option<Vec<f64>>,
    /// Drum winder: cost weight w_H per metre of head-sheave height change (docs/model.md eq. (60)), ≥ 0; default 1.
    pub cost_per_m_sheave_height: Option<f64>,
    /// Drum winder: cost weight w_D per metre of head-sheave distance change (docs/model.md eq. (60)), ≥ 0;
    /// default 1.
    pub cost_per_m_sheave_distance: Option<f64>,
    /// Drum winder: cost weight w_B per mm of wobble tolerance tightened below the study's amplitude
    /// (docs/model.md eq. (60)), ≥ 0; default 10.
    pub cost_per_mm_tolerance: Option<f64>,
    /// Drum winder: the chosen design is checked again at v_max × (1 ± this) [%], 0–20; default 1.
    pub check_speed_percent: Option<f64>,
    /// Drum winder: … and with the head sheave moved by ± this in H and in D [m], 0–10; default 0.5.
    pub check_position_m: Option<f64>,
}

/// `[analysis]`: the payloads `hoist run` simulates.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSection {
    /// Payloads [kg] `hoist run` simulates, at least one, each ≥ 0; default the two ends of the payload range (one
    /// if they are equal).
    pub loads_kg: Option<Vec<f64>>,
}

/// `[sweep]`: the load sweep of a friction hoist (`hoist sweep`; `hoist run` also runs it when the section is
/// present).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSection {
    /// First payload of the sweep [kg], ≥ 0; default the lower end of the payload range.
    pub load_from_kg: Option<f64>,
    /// Last payload of the sweep [kg], ≥ `load_from_kg`; default the upper end of the payload range (at least
    /// `load_from_kg`).
    pub load_to_kg: Option<f64>,
    /// Payload step [kg], > 0, at most 100 000 loads; default (to − from)/100, or 1 if to = from.
    pub load_step_kg: Option<f64>,
    /// Wobble orders simulated one at a time, at least one, each 1–50; default the orders with a non-zero amplitude.
    pub orders: Option<Vec<i64>>,
    /// Amplitudes per order [mm], at least one, each > 0, one curve each; default `[1]`.
    pub amplitudes_mm: Option<Vec<f64>>,
    /// Also run all orders together; default true.
    pub combined: Option<bool>,
    /// ± band [%] around each crossing in the resonance map, > 0 and < 100; default 5.
    pub margin_percent: Option<f64>,
    /// Payload of the amplitude–frequency curve [kg], ≥ 0; default the smaller of the payload-range minimum and
    /// `conveyance.full_payload_kg`.
    pub frequency_load_kg: Option<f64>,
    /// Start of that curve's excitation-frequency axis [rad/s], > 0; default 0.25 ω₁, with ω₁ = v_max/R.
    pub frequency_from_rad_per_s: Option<f64>,
    /// End of that axis [rad/s], > the start; default (M + 1) ω₁, M the number of `excitation.amplitudes_mm`
    /// entries.
    pub frequency_to_rad_per_s: Option<f64>,
    /// Points on that curve, 2–100 000; default 300.
    pub frequency_points: Option<i64>,
    /// Start of the maximum-speed axis of the resonance map [m/s], > 0; default 0.25 v_max.
    pub speed_from_m_per_s: Option<f64>,
    /// End of that axis [m/s], > the start; default 2 v_max.
    pub speed_to_m_per_s: Option<f64>,
    /// Random-phase cases of the combined excitation per load (φ_m uniform in [0, 2π)), 0–10 000; default 0.
    /// More than 0 needs `combined = true` and at least two sweep orders.
    pub phase_samples: Option<i64>,
    /// Seed of the phase samples, ≥ 0; default 0. Each sample's phases follow from the seed, its load and its
    /// sample number.
    pub phase_seed: Option<i64>,
}

/// `[uncertainty]` as written.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySection {
    /// Latin-hypercube samples n (docs/model.md eq. (55)), 1–100 000; default 64.
    pub samples: Option<i64>,
    /// Seed of the sampler, ≥ 0; default 1. The samples follow from the seed alone.
    pub seed: Option<i64>,
    /// Load step of the bands over the operating payload range [kg], > 0, at most 10 001 loads; default the
    /// range width / 100 (1 if the width is 0).
    pub load_step_kg: Option<f64>,
    /// Relative tolerance of the bands' integrations, 1e-13 to 1e-2; default the larger of `solver.rtol` and 1e-6.
    pub rtol: Option<f64>,
    /// How the bands integrate the accelerating and decelerating stages; default `"magnus"` when the bands'
    /// `rtol` is at least 1e-6, else `solver.accelerating_stages`.
    pub accelerating_stages: Option<AcceleratingStages>,
    /// Distribution of the head-rope linear density ρ [kg/m], min > 0; default not varied.
    pub rope_linear_density_kg_per_m: Option<DistributionEntry>,
    /// Distribution of the axial stiffness EA of a head rope [N], min > 0; default not varied (it does not enter
    /// the friction-hoist catenary).
    pub axial_stiffness_n: Option<DistributionEntry>,
    /// Distribution of the catenary length L_c [m], min > 0; default not varied.
    pub catenary_length_m: Option<DistributionEntry>,
    /// Distribution of the head-sheave diameter 2R [m], min > 0; default not varied.
    pub sheave_diameter_m: Option<DistributionEntry>,
    /// Distribution of the maximum speed v_max [m/s] (travel and accelerations kept), min > 0; default not varied.
    pub max_speed_m_per_s: Option<DistributionEntry>,
    /// Distribution of the modal damping ratio ζ, min ≥ 0 and max < 1; default not varied.
    pub modal_damping_ratio: Option<DistributionEntry>,
}

/// One uncertain parameter as written, e.g.
/// `catenary_length_m = { distribution = "uniform", min = 43.5, max = 44.3 }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistributionEntry {
    /// `"uniform"`, `"normal"` (truncated at `min` and `max`) or `"log_uniform"` (ln x uniform; needs min > 0).
    pub distribution: String,
    /// Lower bound of the support, finite and below `max`, in the parameter's unit.
    pub min: f64,
    /// Upper bound of the support, finite and above `min`, in the parameter's unit.
    pub max: f64,
    /// Mean μ of a `"normal"` distribution, within [min, max]; required by `"normal"` and refused by the others.
    pub mean: Option<f64>,
    /// Standard deviation σ > 0 of a `"normal"` distribution; required by `"normal"` and refused by the others.
    pub std_dev: Option<f64>,
}
