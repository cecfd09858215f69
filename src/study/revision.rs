//! Changing a validated study: one function, [`Study::revised`], applies
//! a list of [`Revision`]s and checks the result again: each changed value
//! as its study-file field, and the whole study as a loaded one is checked.
//! The engine's own derived studies (its sub-sweeps, a rope cell, the
//! convergence check's runs) take the same value checks without the
//! whole-study ones (`Study::derived`, crate-private), because their runs
//! check each payload themselves.
//!
//! Why a function and not private fields with accessors: a study is read
//! in some 600 places of the library, always as plain fields, and changed in about
//! thirty (the design searches, the uncertainty bands, the rope cells of a
//! tension deviation, the convergence check, the sub-sweeps of the tolerance
//! plan). [`Study`] dereferences to its [`super::StudyData`] for reading
//! and offers no way to assign; the few changes are named here, each with
//! the check of the study-file field it stands for (the ranges are the
//! engine's where it goes beyond a file's, e.g. [`MAX_REVISED_MODES`]).
//! Besides these, only [`Study::reversed`] makes a study from another: the
//! same hoist run in the other direction.

use super::validate::{self, Checker};
use super::{PhaseCriterion, Study};
use crate::error::Result;
use crate::model::excitation::PhaseLaw;

/// Most catenary modes a revised study may use: twice the study file's
/// largest `model.modes` (200), so that the convergence check can double
/// any study's N.
pub const MAX_REVISED_MODES: usize = 400;

/// One change to a validated study. Masses in kg, lengths in m, angles in
/// rad, amplitudes in m, speeds in m/s (SI, like [`super::StudyData`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Revision {
    /// The safety brake applied at travel `at_m` [m], stopping at
    /// `deceleration_m_per_s2` [m/s²], then `standing_s` [s] at rest
    /// (docs/model.md eq. (3c)).
    EmergencyStop {
        /// Travel s_b at which the brake is applied [m].
        at_m: f64,
        /// Brake deceleration d_b [m/s²].
        deceleration_m_per_s2: f64,
        /// Standing time after the stop [s].
        standing_s: f64,
    },
    /// Add a mass to the conveyance M_c [kg] (a preload; may be negative
    /// while M_c stays > 0).
    AddedMassKg(f64),
    /// The catenary length L_c [m] (> 0).
    CatenaryLengthM(f64),
    /// The catenary slope to the horizontal θ [rad] (0 ≤ θ < π/2).
    CatenaryAngleRad(f64),
    /// Raise the head sheave by ΔH [m]: the vertical rope is ΔH longer at
    /// every point of the cycle (its initial and minimum lengths); it must
    /// stay longer than 0 m.
    SheaveRaiseM(f64),
    /// Multiply every order's wobble amplitude B_m by a factor (> 0).
    ScaleAmplitudes(f64),
    /// Set every order with an amplitude > 0 to the amplitude B [m] (> 0).
    EqualAmplitudesM(f64),
    /// The maximum speed v_max [m/s] at the same travel and stage
    /// accelerations.
    MaxSpeedMPerS(f64),
    /// The head rope's linear density ρ [kg/m] (> 0).
    RopeDensityKgPerM(f64),
    /// The tail ropes' linear density ρ_t [kg/m] (> 0 with tail ropes).
    TailRopeDensityKgPerM(f64),
    /// The head rope's axial stiffness EA [N] (> 0).
    AxialStiffnessN(f64),
    /// The head-sheave radius R [m] (> 0).
    SheaveRadiusM(f64),
    /// The modal damping ratio ζ (0 ≤ ζ < 1).
    DampingRatio(f64),
    /// The analysed rope's tension factor f (docs/model.md eq. (53); > 0).
    RopeTensionFactor(f64),
    /// The excitation's phase law.
    PhaseLaw(PhaseLaw),
    /// The amplitude threshold Y_thr [m] (> 0), given as a distance: it
    /// replaces a threshold set as a distance proportion.
    AmplitudeThresholdM(f64),
    /// Which phases the amplitude criteria judge.
    PhaseCriterion(PhaseCriterion),
    /// Catenary Galerkin modes N (1 to [`MAX_REVISED_MODES`]).
    Modes(usize),
    /// The vertical rope without its longitudinal field
    /// (`vertical.longitudinal_modes` = 0: transverse only).
    TransverseOnly,
    /// The integrator's relative tolerance (1e-13 to 1e-2).
    Rtol(f64),
    /// Magnus stages for the accelerating stages on or off.
    MagnusAcceleratingStages(bool),
    /// The constant-speed stage by its exact propagator (on) or time-stepped.
    ExactConstantSpeed(bool),
    /// The load sweep's payloads [kg] (finite, ≥ 0, at least one).
    SweepLoadsKg(Vec<f64>),
    /// The load sweep's orders (each ≥ 1, at least one).
    SweepOrders(Vec<u32>),
    /// The load sweep's wobble amplitudes [m] (each > 0, at least one).
    SweepAmplitudesM(Vec<f64>),
    /// The load sweep also runs its orders together.
    SweepCombined(bool),
    /// Random-phase samples of the load sweep (0 to 10 000).
    SweepPhaseSamples(u32),
    /// Add a payload [kg] to the analysis loads (if not already there).
    AnalysisLoadKg(f64),
    /// Drop the uncertainty bands (a band's own case study runs without).
    WithoutUncertainty,
    /// `hoist run` runs the load sweep (as a `[sweep]` section asks).
    RunSweep(bool),
    /// `hoist run` runs the design searches (as a `[design]` section asks).
    RunDesignSearches(bool),
}

impl Study {
    /// The study with `changes` applied in order, checked again: each
    /// change's value as the study-file field it stands for, then the whole
    /// study by the cross-field checks of a loaded study (the cycle at the
    /// study's payloads, the resolution of a tension deviation on its load
    /// grid). The error names the field (as in the study file), the value
    /// and what is allowed.
    pub fn revised(&self, changes: impl IntoIterator<Item = Revision>) -> Result<Study> {
        let study = self.derived(changes)?;
        validate::check_tension_over_cycle(&study)?;
        validate::check_deviation_resolution(&study)?;
        Ok(study)
    }

    /// A study the engine derives for its own runs: each change's value
    /// checked as in [`Study::revised`], without the whole-study checks.
    /// What those judge, these changes leave as it was (solver settings,
    /// the phase law, amplitudes, the orders run), or the runs check at
    /// each payload before it runs (`check_load`: a rope cell of a tension
    /// deviation, a search's or a continued sweep's load grid), where a
    /// case that cannot run is a failed row and the sweep goes on.
    pub(crate) fn derived(&self, changes: impl IntoIterator<Item = Revision>) -> Result<Study> {
        let mut s = self.data.clone();
        let c = &Checker { path: &self.source };
        for change in changes {
            apply(c, &mut s, change)?;
        }
        Ok(Study { data: s })
    }
}

/// One change, checked as its study-file field.
fn apply(c: &Checker, s: &mut super::StudyData, change: Revision) -> Result<()> {
    match change {
        Revision::AddedMassKg(kg) => {
            let m = s.ropes.conveyance_mass + kg;
            c.positive("conveyance.self_mass_kg (with the added preload)", m)?;
            s.ropes.conveyance_mass = m;
        }
        Revision::CatenaryLengthM(l) => s.catenary_length = c.positive("catenary.length_m", l)?,
        Revision::CatenaryAngleRad(th) => {
            if !(th.is_finite() && (0.0..std::f64::consts::FRAC_PI_2).contains(&th)) {
                return c.fail("catenary.angle_deg", th.to_degrees(), "must be from 0° to below 90°");
            }
            s.catenary_angle = th;
        }
        Revision::SheaveRaiseM(dh) => {
            let l0 = s.ropes.vertical_length0 + dh;
            let end = l0 - s.ropes.direction.sign() * s.profile.travel();
            if !(l0.is_finite() && l0 > 0.0 && end > 0.0) {
                return c.fail(
                    "cycle.initial_vertical_rope_length_m (with the sheave's rise)",
                    l0,
                    format!("the vertical rope must stay longer than 0 m over the cycle ({end} m at its end)"),
                );
            }
            s.ropes.vertical_length0 = l0;
            s.vertical.minimum_length += dh;
        }
        Revision::ScaleAmplitudes(k) => {
            c.positive("excitation.amplitudes_mm (scale factor)", k)?;
            for o in s.orders.iter_mut() {
                o.amplitude *= k;
            }
        }
        Revision::EqualAmplitudesM(b) => {
            c.positive("excitation.amplitudes_mm", b * 1e3)?;
            for o in s.orders.iter_mut().filter(|o| o.amplitude > 0.0) {
                o.amplitude = b;
            }
        }
        Revision::EmergencyStop {
            at_m,
            deceleration_m_per_s2,
            standing_s,
        } => {
            c.positive("stops.deceleration_m_per_s2", deceleration_m_per_s2)?;
            c.non_negative("stops.standing_s", standing_s)?;
            s.profile = match s.profile.emergency_stop(at_m, deceleration_m_per_s2, standing_s) {
                Some(p) => p,
                None => {
                    return c.fail(
                        "stops (brake position)",
                        at_m,
                        format!(
                            "must lie inside the travel, 0 < s_b < {:.3} m, where the conveyance moves",
                            s.profile.travel()
                        ),
                    );
                }
            };
        }
        Revision::MaxSpeedMPerS(v) => {
            c.positive("cycle.max_speed_m_per_s", v)?;
            s.profile = match s.profile.with_max_speed(v) {
                Some(p) => p,
                None => {
                    return c.fail(
                        "cycle.max_speed_m_per_s",
                        v,
                        format!(
                            "the cycle cannot reach this speed: the travel {:.1} m is too short at the study's accelerations, or the speed is not above the creep speed",
                            s.profile.travel()
                        ),
                    );
                }
            };
        }
        Revision::RopeDensityKgPerM(rho) => s.ropes.rho = c.positive("rope.linear_density_kg_per_m", rho)?,
        Revision::TailRopeDensityKgPerM(rho) => s.ropes.rho_tail = c.tail_density(s.ropes.tail_ropes, rho)?,
        Revision::AxialStiffnessN(ea) => s.axial_stiffness = c.positive("rope.axial_stiffness_n", ea)?,
        Revision::SheaveRadiusM(r) => s.sheave_radius = c.positive("sheave.diameter_m (half)", r)?,
        Revision::DampingRatio(z) => s.damping_ratio = c.damping_ratio(z)?,
        Revision::RopeTensionFactor(f) => s.ropes.tension_factor = c.positive("hoist.rope_tension_factors", f)?,
        Revision::PhaseLaw(law) => s.phase_law = law,
        Revision::AmplitudeThresholdM(y) => {
            c.positive("criteria.amplitude_threshold_mm", y * 1e3)?;
            s.amplitude_threshold = y;
            s.distance_proportion = None;
        }
        Revision::PhaseCriterion(p) => s.phase_criterion = p,
        Revision::Modes(n) => s.modes = c.in_range("model.modes", n as i64, 1, MAX_REVISED_MODES as i64)? as usize,
        Revision::TransverseOnly => s.vertical.longitudinal_modes = 0,
        Revision::Rtol(r) => s.solver.rtol = c.rtol(r)?,
        Revision::MagnusAcceleratingStages(on) => s.solver.magnus_accelerating_stages = on,
        Revision::ExactConstantSpeed(on) => s.solver.exact_constant_speed = on,
        Revision::SweepLoadsKg(loads) => {
            if loads.is_empty() {
                return c.fail("sweep.load_from_kg", "[]", "at least one payload");
            }
            for &l in &loads {
                c.non_negative("sweep.load_from_kg", l)?;
            }
            s.sweep.loads = loads;
        }
        Revision::SweepOrders(orders) => {
            if orders.is_empty() || orders.contains(&0) {
                return c.fail("sweep.orders", format!("{orders:?}"), "at least one order, each ≥ 1");
            }
            s.sweep.orders = orders;
        }
        Revision::SweepAmplitudesM(amplitudes) => {
            if amplitudes.is_empty() {
                return c.fail("sweep.amplitudes_mm", "[]", "at least one amplitude");
            }
            for &a in &amplitudes {
                c.positive("sweep.amplitudes_mm", a * 1e3)?;
            }
            s.sweep.amplitudes = amplitudes;
        }
        Revision::SweepCombined(on) => s.sweep.combined = on,
        Revision::SweepPhaseSamples(n) => {
            s.sweep.phase_samples = c.in_range("sweep.phase_samples", i64::from(n), 0, 10_000)? as u32;
        }
        Revision::AnalysisLoadKg(l) => {
            c.non_negative("analysis.loads_kg", l)?;
            if !s.analysis_loads.iter().any(|&x| (x - l).abs() < 1e-9) {
                s.analysis_loads.push(l);
            }
        }
        Revision::WithoutUncertainty => s.uncertainty = None,
        Revision::RunSweep(on) => s.sweep_requested = on,
        Revision::RunDesignSearches(on) => s.design_requested = on,
    }
    Ok(())
}
