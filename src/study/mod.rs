//! Study files: load (TOML → [`file::StudyFile`]) and validate
//! (→ [`Study`], SI units, every range and cross-field rule checked).
//!
//! After validation the physics code has no invalid-input paths: only
//! numerical trouble can fail a simulation.

pub mod derived;
pub mod deviation;
pub mod edit;
pub mod file;
pub mod limits;
mod revision;
pub mod safety_rules;
pub mod toml_error;
pub mod uncertainty;
mod validate;
pub mod warnings;

use crate::error::{Error, Result};
use crate::model::excitation::{Excitation, Order, OrderChoice, PhaseLaw};
use crate::model::motion::Profile;
use crate::model::tension::{RopeSystem, TensionLaw};
pub use file::{HoistKind, PhaseCriterion, ProportionOf};
pub use revision::{MAX_REVISED_MODES, Revision};
use std::path::{Path, PathBuf};

/// Integrator settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SolverOptions {
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance on the modal displacements [m]; None: rtol × Σ|A_m|.
    pub atol: Option<f64>,
    /// Interval of the written time history [s].
    pub output_interval: f64,
    /// Solve the constant-speed stage exactly when it is linear
    /// time-invariant (`constant_speed_stage = "exact"`, default), or
    /// time-step it like the other stages (`"time_stepping"`).
    pub exact_constant_speed: bool,
    /// Propagate the accelerating and decelerating stages interval by
    /// interval with the fourth-order Magnus exponential
    /// (`accelerating_stages = "magnus"`, docs/model.md eq. (33e)) where
    /// the model allows it, or time-step them (`"time_stepping"`, default).
    pub magnus_accelerating_stages: bool,
}

/// What `hoist sweep` covers (the `[sweep]` section, defaults applied).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepSpec {
    /// Payload grid [kg], ascending.
    pub loads: Vec<f64>,
    /// Orders simulated one at a time.
    pub orders: Vec<u32>,
    /// Amplitudes [m]; each order and the combined case at each.
    pub amplitudes: Vec<f64>,
    /// Also simulate all orders together (each at the amplitude).
    pub combined: bool,
    /// Resonance margin band, as a fraction (0.05 = ±5 %).
    pub margin: f64,
    /// Payload of the amplitude–frequency curve [kg].
    pub frequency_load: f64,
    /// Excitation angular-frequency range of that curve [rad/s].
    pub frequency_range: (f64, f64),
    /// Points on that curve.
    pub frequency_points: usize,
    /// Maximum-speed range of the speed resonance map [m/s].
    pub speed_range: (f64, f64),
    /// Random wobble-phase samples of the combined case per load (0: none).
    pub phase_samples: u32,
    /// Seed of the phase samples; each case's phases follow from the seed,
    /// its load and its sample number (not from the thread or shard).
    pub phase_seed: u64,
}

/// The vertical rope model of a study (the `[vertical]` section, the
/// roller guides of `[conveyance]` and the minimum length of `[cycle]`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct VerticalSpec {
    /// Lateral sine modes N (default: the mode-count rule of docs/model.md §7 at the longest length).
    pub modes: usize,
    /// The conveyance end: clamped, or guided (a lateral degree of freedom).
    pub conveyance_end: crate::model::span::FarEnd,
    /// Roller-guide stiffness k [N/m] of the whole conveyance.
    pub guide_stiffness: f64,
    /// Roller-guide damping c [N·s/m] of the whole conveyance.
    pub guide_damping: f64,
    /// Shortest vertical rope length allowed in the cycle l_min [m] (docs/model.md §3).
    pub minimum_length: f64,
    /// Longitudinal modes coupled into the vertical rope (0: transverse only).
    pub longitudinal_modes: usize,
}

/// Cost weights of the multi-variable design (`[design]`): the cost of a
/// design is the weighted change from the baseline,
/// J = w_p·Δp/1000 kg + w_L·|ΔL_c| + w_v·max(0, v₀ − v).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CostWeights {
    /// Per tonne of added preload (rope tension, energy).
    pub per_tonne_preload: f64,
    /// Per metre of catenary length change (civil work).
    pub per_m_catenary: f64,
    /// Per m/s of maximum-speed reduction (throughput).
    pub per_m_per_s_speed_loss: f64,
    /// Drum winder: per metre of head-sheave height change (headframe).
    #[serde(skip_serializing_if = "is_zero")]
    pub per_m_sheave_height: f64,
    /// Drum winder: per metre of head-sheave horizontal shift (headframe, winder house).
    #[serde(skip_serializing_if = "is_zero")]
    pub per_m_sheave_distance: f64,
    /// Drum winder: per mm of wobble tolerance tightened below the study's amplitude (machining).
    #[serde(skip_serializing_if = "is_zero")]
    pub per_mm_tolerance: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The design variables and optimiser settings (`[design]`, defaults applied).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignSpec {
    /// Bounds of the added conveyance preload [kg] (None: not a variable).
    pub preload_range: Option<(f64, f64)>,
    /// Coarse step of the preload scan [kg].
    pub preload_step: f64,
    /// Resolution of the refined preload [kg].
    pub preload_tolerance: f64,
    /// Bounds of the catenary length L_c [m] (None: fixed).
    pub catenary_length_range: Option<(f64, f64)>,
    /// Bounds of the maximum hoisting speed [m/s] (None: fixed).
    pub speed_range: Option<(f64, f64)>,
    /// Bounds of the wobble tolerance per order [m].
    pub tolerance_range: (f64, f64),
    /// Amplitude thresholds to design for [m] (default: the criterion's).
    pub thresholds: Vec<f64>,
    /// Orders the amplitude criterion covers (empty: every order alone and all together).
    pub orders: Vec<u32>,
    /// Cost weights of the multi-variable design.
    pub cost: CostWeights,
    /// Payload step of the design-evaluation sweeps [kg].
    pub load_step: f64,
    /// Grid points per axis of the contour chart.
    pub contour_points: usize,
    /// Evaluation budget of the multi-variable design search.
    pub max_evaluations: usize,
    /// Resolution the multi-variable search refines lengths to (catenary
    /// length, head-sheave position) [m].
    pub length_resolution: f64,
    /// Resolution the multi-variable search refines the maximum speed to [m/s].
    pub speed_resolution: f64,
    /// Drum winder: bounds of the head-sheave height above the drum axis H [m].
    pub sheave_height_range: Option<(f64, f64)>,
    /// Drum winder: bounds of the horizontal distance D from the drum axis
    /// to the head-sheave axis [m].
    pub sheave_distance_range: Option<(f64, f64)>,
    /// Drum winder: the equal per-order wobble tolerance B is a design
    /// variable within `tolerance_range` (`design.tolerance_mm` given).
    pub tolerance_variable: bool,
    /// Drum winder: the equal per-order wobble amplitudes B [m] at which the
    /// cheapest change of geometry and speed is searched, one search each
    /// (`design.wobble_amplitudes_mm`; empty: the study's amplitudes).
    pub wobble_amplitudes: Vec<f64>,
    /// Drum winder: the chosen design is checked again at v_max (1 ± this),
    /// a fraction (`design.check_speed_percent` / 100).
    pub check_speed_fraction: f64,
    /// Drum winder: … and with the head sheave moved by ± this in H and in D [m]
    /// (`design.check_position_m`).
    pub check_position: f64,
}

impl DesignSpec {
    /// Points of the multi-variable search's first grid on each of `axes`
    /// searched variables: `contour_points` on the first two (the contour
    /// chart), three (the bounds and the middle) on the others
    /// (docs/model.md eq. (50a)).
    pub fn grid_points(&self, axes: usize) -> Vec<usize> {
        grid_points(self.contour_points, axes)
    }
}

/// [`DesignSpec::grid_points`] with `contour_points` = `n`.
pub fn grid_points(n: usize, axes: usize) -> Vec<usize> {
    (0..axes).map(|i| if i < 2 { n } else { 3 }).collect()
}

/// A publication a study reproduces.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Source {
    /// Short label used in reports, e.g. "P19".
    pub label: String,
    /// Authors, title, journal, year, article.
    pub citation: String,
    /// The DOI, if any; the report links it as `https://doi.org/<doi>`.
    pub doi: Option<String>,
}

/// A published value to show beside the engine's own.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Published {
    /// Label of its source.
    pub source: String,
    /// The engine quantity it compares with (see [`Published::QUANTITIES`]).
    pub quantity: String,
    /// The published value, in the unit the quantity name ends with.
    pub value: f64,
    /// What was published, in words (figure, case).
    pub description: String,
    /// Why the engine's value differs, if it does.
    pub note: Option<String>,
}

impl Published {
    /// Engine quantities a published value may be compared with, by hoist
    /// kind: the maximum quasistatic and static rope tension of the baseline
    /// at the heaviest operating payload (friction hoist); the maxima of the summed
    /// single-order histories at the study amplitudes and the admissible
    /// equal wobble amplitude of each span (drum winder).
    pub fn quantities(kind: HoistKind) -> &'static [&'static str] {
        match kind {
            HoistKind::Friction => &["max_rope_tension_kn", "max_static_rope_tension_kn"],
            HoistKind::DrumWinder => &[
                "catenary_lifting_total_mm",
                "catenary_lowering_total_mm",
                "vertical_lifting_total_mm",
                "vertical_lowering_total_mm",
                "catenary_admissible_b_mm",
                "vertical_admissible_b_mm",
            ],
        }
    }
}

/// The `[reference]` section: sources and published values.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Reference {
    /// The publications (`[[reference.sources]]`), each with its own label.
    pub sources: Vec<Source>,
    /// The published values (`[[reference.published]]`), each naming a listed source.
    pub published: Vec<Published>,
    /// The sources' own design changes (`[[reference.remedy]]`), each naming a listed source.
    pub remedies: Vec<Remedy>,
    /// Drum winders: run the other phase law too and show it beside the
    /// study's (`reference.compare_phase_laws`).
    pub compare_phase_laws: bool,
}

/// A source's own design change, reproduced beside the recommendation: a
/// preload added to both conveyances, judged on the source's criterion
/// (`orders` each alone at the study's phases) and on the governing one.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Remedy {
    /// Label of the source.
    pub source: String,
    /// What the source does, in words.
    pub description: String,
    /// The preload added to both conveyances Δp [kg].
    pub added_preload_kg: f64,
    /// The orders the source judges, each alone.
    pub orders: Vec<u32>,
}

/// What bounds the high orders of the friction-hoist catenary
/// (`[model]` keys, docs/model.md §12d): zero is the plain string.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HighOrders {
    /// Bending stiffness EI of one rope [N·m²] (eq. (64)).
    pub bending_stiffness: f64,
    /// Where EI comes from (given whenever EI > 0).
    pub bending_source: Option<String>,
    /// Stiffness-proportional damping coefficient β [s] (eq. (65)).
    pub stiffness_damping: f64,
}

/// The emergency stops of a study (`[stops]`, docs/model.md eq. (3c)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StopsSpec {
    /// Brake deceleration d_b [m/s²].
    pub deceleration: f64,
    /// Brake positions on the even grid over the travel.
    pub positions: usize,
    /// Standing time after the stop t_w [s].
    pub standing: f64,
}

/// A validated study in SI units: the values of a [`Study`], read through
/// it (`study.modes`); a `Study` is changed only by [`Study::revised`].
#[derive(Debug, Clone)]
pub struct StudyData {
    /// The file it came from (for messages).
    pub source: PathBuf,
    /// Short name (used for the report folder).
    pub name: String,
    /// Free text.
    pub description: String,
    /// Hoist kind.
    pub kind: HoistKind,
    /// Ropes, masses and lengths of the analysed side.
    pub ropes: RopeSystem,
    /// EA of a head rope [N].
    pub axial_stiffness: f64,
    /// Full payload M_l [kg].
    pub full_payload: f64,
    /// Operating payload range [kg].
    pub payload_range: (f64, f64),
    /// Speed profile.
    pub profile: Profile,
    /// Catenary length L_c [m].
    pub catenary_length: f64,
    /// Catenary tension law.
    pub tension_law: TensionLaw,
    /// Head-sheave radius R [m].
    pub sheave_radius: f64,
    /// Wobble orders with their amplitudes [m] as written (zeros kept).
    pub orders: Vec<Order>,
    /// Phase law of the excitation.
    pub phase_law: PhaseLaw,
    /// The least-squares fit of `excitation.runout_trace`, whose harmonics
    /// are `orders` (None: the amplitudes were given).
    pub runout: Option<crate::model::runout::Fit>,
    /// Orders 1…M of the order-sensitivity table (0: none; docs/model.md §12c).
    pub sensitivity_orders: u32,
    /// The emergency stops `hoist run` scans (`[stops]`; None: none).
    pub stops: Option<StopsSpec>,
    /// Galerkin modes N of the catenary.
    pub modes: usize,
    /// Modal damping ratio ζ.
    pub damping_ratio: f64,
    /// The catenary's bending stiffness and stiffness-proportional damping
    /// (docs/model.md §12d; both zero by default).
    pub high_orders: HighOrders,
    /// Integrator settings.
    pub solver: SolverOptions,
    /// Centre distance of adjacent ropes [m].
    pub rope_spacing: f64,
    /// Amplitude threshold for collision [m].
    pub amplitude_threshold: f64,
    /// Payloads analysed by `hoist run` [kg].
    pub analysis_loads: Vec<f64>,
    /// The load sweep, resonance map and amplitude–frequency settings.
    pub sweep: SweepSpec,
    /// The study file has a `[sweep]` section: `hoist run` runs the sweep.
    pub sweep_requested: bool,
    /// Warnings for keys the study gives that have no effect for its hoist
    /// kind (each names the key and why).
    pub inert_keys: Vec<String>,
    /// The cycle was given as travel and accelerations (`cycle.travel_m`),
    /// not as stage durations: errors about it name those keys.
    pub cycle_from_travel: bool,
    /// Catenary slope to the horizontal θ [rad] (0: uniform catenary tension).
    pub catenary_angle: f64,
    /// Head-sheave moment of inertia J_s [kg·m²], if given.
    pub sheave_inertia: Option<f64>,
    /// The vertical rope model.
    pub vertical: VerticalSpec,
    /// Rope-tension criteria (safety factor, static tension, difference).
    pub limits: limits::TensionLimits,
    /// Design variables and optimiser settings.
    pub design: DesignSpec,
    /// The study file has a `[design]` section.
    pub design_requested: bool,
    /// SHA-256 of the study file's bytes (lowercase hex).
    pub sha256: String,
    /// Largest relative change allowed by the convergence check ε
    /// (docs/model.md eq. (47)), a fraction.
    pub convergence_limit: f64,
    /// The threshold as a distance proportion: (fraction, reference), when
    /// the study gives it that way (docs/model.md eq. (42)).
    pub distance_proportion: Option<(f64, ProportionOf)>,
    /// Equal wobble amplitudes of the drum-winder tolerance curves [m]
    /// (`criteria.tolerance_curve_amplitudes_mm`).
    pub tolerance_curves: Vec<f64>,
    /// Required margin of a friction-hoist tolerance specification below the threshold, a
    /// fraction (`criteria.tolerance_margin_percent`).
    pub tolerance_margin: f64,
    /// Weights w_m of the per-order tolerance plan, one per excited order (`criteria.tolerance_weights`).
    pub tolerance_weights: Vec<f64>,
    /// Sources and published values (`[reference]`).
    pub reference: Reference,
    /// Which phases the amplitude criteria judge (`criteria.phases`).
    pub phase_criterion: PhaseCriterion,
    /// Rope-to-rope tension deviation d (`hoist.rope_tension_deviation_percent`),
    /// a fraction: each head rope carries a factor f ∈ [1 − d, 1 + d] of the
    /// mean tension (docs/model.md eqs. (53)–(54)). 0 for a drum winder.
    pub rope_tension_deviation: f64,
    /// Measured tension factors f_i of the head ropes, one per rope, relative
    /// to the mean (`hoist.rope_tension_factors`, docs/model.md eq. (54e));
    /// empty when not measured. Exclusive with the deviation d.
    pub rope_tension_factors: Vec<f64>,
    /// The uncertainty bands (`[uncertainty]`), if the study asks for them.
    pub uncertainty: Option<uncertainty::UncertaintySpec>,
    /// Drum winder: width of the drum face the rope is wound across W [m]
    /// (`hoist.drum_rope_width_m`), for the fleet angle (docs/model.md eq. (59)).
    pub drum_rope_width: Option<f64>,
    /// Largest fleet angle allowed α_max [rad] (`criteria.max_fleet_angle_deg`).
    pub max_fleet_angle: f64,
}

/// A validated study. Its values are read as fields through
/// [`StudyData`] (`study.catenary_length`); none can be assigned. A study
/// is made by [`load`] or [`parse`] from a study file, or from another
/// study by [`Study::revised`], which checks each changed value and the
/// whole study again (or by [`Study::reversed`], the same hoist run the
/// other way).
#[derive(Debug, Clone)]
pub struct Study {
    data: StudyData,
}

impl std::ops::Deref for Study {
    type Target = StudyData;
    fn deref(&self) -> &StudyData {
        &self.data
    }
}

#[cfg(test)]
impl Study {
    /// The unit tests' door to a study's values (they set up cases the
    /// study files do not hold); the library itself changes a study only
    /// through [`Study::revised`] and its crate-private `derived`.
    pub(crate) fn data_mut(&mut self) -> &mut StudyData {
        &mut self.data
    }
}

impl Study {
    /// The inputs of the friction-hoist catenary's cycle: everything a
    /// [`crate::model::drive::Drive`] and its catenary read.
    pub fn catenary_inputs(&self) -> crate::model::drive::CatenaryInputs<'_> {
        crate::model::drive::CatenaryInputs {
            ropes: &self.ropes,
            tension_law: self.tension_law,
            profile: &self.profile,
            sheave_radius: self.sheave_radius,
            phase_law: self.phase_law,
            modes: self.modes,
            catenary_length: self.catenary_length,
            damping_ratio: self.damping_ratio,
            high_orders: self.high_order_terms(),
        }
    }

    /// The catenary's bending and stiffness-proportional damping terms in
    /// the model's units: b = EI/ρ [m⁴/s²] with the head rope's ρ, and β [s];
    /// zero for a drum winder, whose spans are strings.
    pub fn high_order_terms(&self) -> crate::model::catenary::HighOrderTerms {
        if self.kind == HoistKind::DrumWinder {
            return crate::model::catenary::HighOrderTerms::default();
        }
        crate::model::catenary::HighOrderTerms {
            bending: self.high_orders.bending_stiffness / self.ropes.rho,
            rayleigh: self.high_orders.stiffness_damping,
        }
    }

    /// The sheave wobble of `orders` at the study's head sheave.
    pub fn excitation(&self, orders: Vec<Order>) -> Excitation {
        self.catenary_inputs().excitation(orders)
    }

    /// The orders of a case: the study's amplitudes, or `amplitude` [m]
    /// for the chosen order(s) (with `All`: for every listed order).
    pub fn orders_for(&self, choice: OrderChoice, amplitude: Option<f64>) -> Result<Vec<Order>> {
        let orders: Vec<Order> = match choice {
            OrderChoice::All | OrderChoice::Worst => self
                .orders
                .iter()
                .map(|o| Order {
                    m: o.m,
                    amplitude: amplitude.unwrap_or(o.amplitude),
                    phase: o.phase,
                })
                .filter(|o| o.amplitude > 0.0)
                .collect(),
            OrderChoice::One(m) => {
                let (from_study, phase) = self
                    .orders
                    .iter()
                    .find(|o| o.m == m)
                    .map_or((0.0, 0.0), |o| (o.amplitude, o.phase));
                let a = amplitude.unwrap_or(from_study);
                if a <= 0.0 {
                    return Err(Error::Usage {
                        option: "--order".into(),
                        value: m.to_string(),
                        allowed: format!(
                            "{} gives order {m} no amplitude: give --amplitude-mm or an order with a non-zero excitation.amplitudes_mm entry",
                            self.source.display()
                        ),
                    });
                }
                vec![Order { m, amplitude: a, phase }]
            }
        };
        Ok(orders)
    }

    /// The orders of the study with a non-zero amplitude.
    pub fn active_orders(&self) -> Vec<Order> {
        self.orders.iter().copied().filter(|o| o.amplitude > 0.0).collect()
    }

    /// Design-search `orders` narrow the governing criterion (docs/model.md
    /// eq. (41a)): a non-empty list judges its orders each alone, never all
    /// together, so it narrows even when it lists every order, unless the
    /// study excites that one order only.
    pub fn narrows_to(&self, orders: &[u32]) -> bool {
        let all: Vec<u32> = self.active_orders().iter().map(|o| o.m).collect();
        !(orders.is_empty() || orders == all.as_slice() && all.len() == 1)
    }
}

impl Study {
    /// The same study run in the other direction: the cycle starts where
    /// the study's own cycle ends (docs/model.md §3: lifting l_v = L₀ − s,
    /// lowering l_v = l_min + s).
    pub fn reversed(&self) -> Study {
        Study {
            data: StudyData {
                ropes: self.ropes.reversed(self.profile.travel()),
                profile: self.profile.reversed(),
                ..self.data.clone()
            },
        }
    }

    /// The study in the given direction (itself, or [`Study::reversed`]).
    pub fn in_direction(&self, direction: crate::model::tension::Direction) -> Study {
        if self.ropes.direction == direction {
            self.clone()
        } else {
            self.reversed()
        }
    }

    /// `load` [kg] lies in the operating payload range (to 1e-9 kg).
    pub fn in_operating_range(&self, load: f64) -> bool {
        let (lo, hi) = self.payload_range;
        load >= lo - 1e-9 && load <= hi + 1e-9
    }

    /// The longest vertical rope length of the cycle [m].
    pub fn longest_vertical_length(&self) -> f64 {
        let r = &self.ropes;
        r.vertical_length(0.0).max(r.vertical_length(self.profile.travel()))
    }

    /// The amplitude threshold in words: "175 mm", or "125 mm (5 % of d/2)".
    pub fn threshold_text(&self) -> String {
        let mm = crate::output::num(self.amplitude_threshold * 1e3);
        match self.distance_proportion {
            Some((p, of)) => format!("{mm} mm ({} % of {})", crate::output::num(p * 100.0), of.symbol()),
            None => format!("{mm} mm"),
        }
    }

    /// The equal wobble amplitudes of the tolerance curves [m]: the study's
    /// list and its own largest amplitude, ascending.
    pub fn tolerance_curve_amplitudes(&self) -> Vec<f64> {
        let mut b = self.tolerance_curves.clone();
        let own = self.active_orders().iter().map(|o| o.amplitude).fold(0.0, f64::max);
        if !b.iter().any(|x| (x - own).abs() < 1e-12) {
            b.push(own);
        }
        b.sort_by(f64::total_cmp);
        b
    }

    /// The highest excitation frequency at constant speed, max order × v/R [Hz].
    pub fn top_excitation_frequency(&self) -> f64 {
        let top = self.active_orders().iter().map(|o| o.m).max().unwrap_or(1);
        crate::model::excitation::order_frequency_hz(top, self.profile.max_speed(), self.sheave_radius)
    }
}

/// The mode-count rule of docs/model.md §7: N ≥ 2 f_max/f₁(l) + 4 at the longest vertical length
/// (f₁ from the mean static tension of the empty conveyance), capped at 200.
pub fn recommended_vertical_modes(study: &Study) -> usize {
    let r = &study.ropes;
    let l = study.longest_vertical_length();
    let m = r.suspended_mass_per_rope(study.payload_range.0);
    let t_mean = (m + 0.5 * r.rho * l) * r.g;
    let f1 = crate::model::catenary::moving_string_frequency(1, t_mean / r.rho, 0.0, l);
    let n = (2.0 * study.top_excitation_frequency() / f1).ceil() as usize + 4;
    n.clamp(4, 200)
}

/// Parse a study from TOML text; `path` is used in messages only.
pub fn parse(text: &str, path: &Path) -> Result<Study> {
    let raw: file::StudyFile = toml::from_str(text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: toml_error::describe(&e, text),
    })?;
    let mut study = validate::validate(raw, path)?;
    study.data.sha256 = crate::output::sha256_hex(text.as_bytes());
    Ok(study)
}

/// Can the catenary run at this payload over the whole cycle? (taut rope,
/// rope speed below the transverse wave speed). The error names the field
/// that would have to change.
pub fn check_load(study: &Study, payload: f64) -> Result<()> {
    validate::check_loads(study, &[payload])
}

/// Read, parse and validate a study file.
pub fn load(path: &Path) -> Result<Study> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(&text, path)
}
