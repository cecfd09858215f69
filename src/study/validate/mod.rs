//! Checks every field of a study file and converts it to SI units: one
//! function per section of the file (its own module), then the
//! cross-field checks of the whole study.

mod criteria;
mod design;
mod hoist;
mod model;
mod reference;
mod sweep;

use super::file::StudyFile;
use super::{Study, StudyData};
use crate::error::{Error, Result};
use crate::model::motion::StageKind;
use std::path::Path;

/// Checks of single values; a failure names the study file, the field,
/// the value and what is allowed.
pub(super) struct Checker<'a> {
    pub(super) path: &'a Path,
}

impl Checker<'_> {
    pub(super) fn fail<T>(&self, field: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> Result<T> {
        Err(Error::Invalid {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        })
    }

    pub(super) fn positive(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            self.fail(field, v, "must be a finite number > 0")
        }
    }

    pub(super) fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            self.fail(field, v, "must be a finite number ≥ 0")
        }
    }

    /// Two positive bounds of an axis, the upper above the lower.
    pub(super) fn axis(&self, lo_field: &str, lo: f64, hi_field: &str, hi: f64) -> Result<(f64, f64)> {
        let lo = self.positive(lo_field, lo)?;
        let hi = self.positive(hi_field, hi)?;
        if hi <= lo {
            return self.fail(hi_field, hi, format!("must be > {lo_field} = {lo}"));
        }
        Ok((lo, hi))
    }

    /// A tail rope's linear density ρ_t [kg/m]: > 0 with tail ropes, ≥ 0
    /// without (`rope.tail_linear_density_kg_per_m`).
    pub(super) fn tail_density(&self, tail_ropes: u32, v: f64) -> Result<f64> {
        const FIELD: &str = "rope.tail_linear_density_kg_per_m";
        if tail_ropes == 0 {
            self.non_negative(FIELD, v)
        } else {
            self.positive(FIELD, v)
        }
    }

    /// The modal damping ratio ζ: 0 ≤ ζ < 1 (`model.modal_damping_ratio`).
    pub(super) fn damping_ratio(&self, z: f64) -> Result<f64> {
        if z.is_finite() && (0.0..1.0).contains(&z) {
            Ok(z)
        } else {
            self.fail(
                "model.modal_damping_ratio",
                z,
                "must be ≥ 0 and < 1 (a fraction of critical damping, e.g. 0.01)",
            )
        }
    }

    /// The integrator's relative tolerance: 1e-13 to 1e-2 (`solver.rtol`).
    pub(super) fn rtol(&self, r: f64) -> Result<f64> {
        if r.is_finite() && (1e-13..=1e-2).contains(&r) {
            Ok(r)
        } else {
            self.fail("solver.rtol", r, "must be from 1e-13 to 1e-2")
        }
    }

    pub(super) fn in_range(&self, field: &str, v: i64, lo: i64, hi: i64) -> Result<i64> {
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            self.fail(field, v, format!("must be an integer from {lo} to {hi}"))
        }
    }
}

fn list(v: &[f64]) -> String {
    let short = |x: f64| {
        if x != 0.0 && x.is_finite() && !(1e-4..1e15).contains(&x.abs()) {
            format!("{x:e}")
        } else {
            x.to_string()
        }
    };
    let items: Vec<String> = v.iter().map(|&x| short(x)).collect();
    format!("[{}]", items.join(", "))
}

pub(super) fn validate(raw: StudyFile, path: &Path) -> Result<Study> {
    let c = &Checker { path };

    let name = study_name(c, &raw)?;
    let inert_keys = inert_keys(&raw);
    let hoist::HoistAndCycle {
        ea,
        full_payload,
        payload_range,
        profile,
        ropes,
        minimum_vertical_length,
    } = hoist::hoist_and_cycle(c, &raw)?;
    let hoist::Geometry {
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
    } = hoist::geometry(c, &raw, ropes.head_ropes)?;
    let (orders, phase_law, runout) = model::excitation(c, &raw)?;
    let sensitivity_orders = model::sensitivity_orders(c, &raw)?;
    let stops = model::stops(c, &raw, &profile)?;
    let model::ModelAndSolver {
        modes,
        vertical_modes,
        damping_ratio,
        high_orders,
        solver,
    } = model::model_and_solver(c, &raw, &profile)?;
    let criteria::Criteria {
        rope_spacing,
        distance_proportion,
        amplitude_threshold,
        convergence_limit,
        tolerance_curves,
        tolerance_margin,
        tolerance_weights,
    } = criteria::criteria(c, &raw, orders.iter().filter(|o| o.amplitude > 0.0).count())?;
    let limits = criteria::tension_limits(c, &raw.hoist, &raw.criteria, raw.hoist.kind)?;
    let analysis_loads = sweep::analysis_loads(c, &raw, payload_range)?;

    let sweep_requested = raw.sweep.is_some();
    let raw_sweep = raw.sweep.unwrap_or_default();
    let sweep = sweep::sweep_spec(
        c,
        &raw_sweep,
        payload_range,
        full_payload,
        &orders,
        profile.max_speed(),
        sheave_radius,
    )?;

    let raw_uncertainty = raw.uncertainty.clone();
    let design_requested = raw.design.is_some();
    let raw_design = raw.design.unwrap_or_default();
    design::design_keys_for_kind(c, &raw_design, raw.hoist.kind)?;
    let design = design_of(
        c,
        (raw.hoist.kind, raw.vertical.longitudinal_modes),
        &raw_design,
        design_requested,
        amplitude_threshold,
        &orders,
        payload_range,
    )?;
    let (drum_rope_width, max_fleet_angle) = criteria::fleet_angle_inputs(c, &raw.hoist, &raw.criteria)?;

    // Checked in this order before the study is built.
    let longitudinal_modes = c.in_range(
        "vertical.longitudinal_modes",
        raw.vertical.longitudinal_modes.unwrap_or(0),
        0,
        50,
    )? as usize;
    let excited: Vec<u32> = orders.iter().filter(|o| o.amplitude > 0.0).map(|o| o.m).collect();
    let reference = reference::reference(c, &raw.reference, raw.hoist.kind, &excited)?;
    if reference.compare_phase_laws && (profile.has_jerk() || profile.dwell() > 0.0) {
        return c.fail(
            "reference.compare_phase_laws",
            "true",
            "compares the papers' θ = v·t/R, which holds for the trapezoid without a standing time only (it assumes a constant acceleration within each stage and a conveyance that never stops turning the sheave back): leave it out with cycle.profile = \"s_curve\" or cycle.dwell_s",
        );
    }
    let phase_criterion = criteria::phase_criterion(
        c,
        raw.hoist.kind,
        raw.criteria.phases,
        longitudinal_modes,
        raw.excitation.runout_trace.is_some(),
    )?;
    let study = StudyData {
        source: path.to_path_buf(),
        name,
        description: raw.study.description.unwrap_or_default(),
        kind: raw.hoist.kind,
        ropes,
        axial_stiffness: ea,
        full_payload,
        payload_range,
        profile,
        catenary_length,
        tension_law,
        sheave_radius,
        orders,
        phase_law,
        runout,
        sensitivity_orders,
        stops,
        modes,
        damping_ratio,
        high_orders,
        solver,
        rope_spacing,
        amplitude_threshold,
        analysis_loads,
        sweep,
        sweep_requested,
        inert_keys,
        cycle_from_travel: raw.cycle.travel_m.is_some(),
        catenary_angle: angle_deg.to_radians(),
        sheave_inertia,
        vertical: super::VerticalSpec {
            modes: vertical_modes,
            conveyance_end: vertical_end,
            guide_stiffness: guide_stiffness.unwrap_or(0.0),
            guide_damping,
            minimum_length: minimum_vertical_length,
            longitudinal_modes,
        },
        limits,
        design,
        design_requested,
        sha256: String::new(),
        convergence_limit: convergence_limit / 100.0,
        distance_proportion,
        tolerance_curves,
        tolerance_margin,
        tolerance_weights,
        reference,
        phase_criterion,
        rope_tension_deviation,
        rope_tension_factors,
        uncertainty: None,
        drum_rope_width,
        max_fleet_angle,
    };
    finish(c, study, raw_uncertainty.as_ref())
}

/// The keys the study gives that have no effect for its hoist kind, each
/// a warning naming the key and why (`hoist check --strict` refuses them).
fn inert_keys(raw: &StudyFile) -> Vec<String> {
    use super::HoistKind::{DrumWinder, Friction};
    let kind = raw.hoist.kind;
    let mut w = Vec::new();
    if kind == Friction && raw.catenary.angle_deg.is_some() {
        w.push(
            "catenary.angle_deg has no effect on a friction hoist: its catenary tension does not vary along the span (the slope enters the drum winder's tension only, docs/model.md eq. (9)): remove the key".to_string(),
        );
    }
    if kind == Friction && raw.criteria.tolerance_curve_amplitudes_mm.is_some() {
        w.push(
            "criteria.tolerance_curve_amplitudes_mm has no effect on a friction hoist: its tolerance curves are the load sweep's amplitudes (`sweep.amplitudes_mm`); the key is for drum winders: remove it".to_string(),
        );
    }
    if kind == Friction
        && raw.model.bending_stiffness_source.is_some()
        && raw.model.bending_stiffness_n_m2.is_none_or(|v| v == 0.0)
    {
        w.push(
            "model.bending_stiffness_source has no effect without model.bending_stiffness_n_m2 > 0: give EI or remove the source"
                .to_string(),
        );
    }
    for (key, given) in [
        (
            "model.bending_stiffness_n_m2",
            raw.model.bending_stiffness_n_m2.is_some_and(|v| v != 0.0),
        ),
        (
            "model.bending_stiffness_source",
            raw.model.bending_stiffness_source.is_some(),
        ),
        (
            "model.stiffness_damping_s",
            raw.model.stiffness_damping_s.is_some_and(|v| v != 0.0),
        ),
    ] {
        if kind == DrumWinder && given {
            w.push(format!(
                "{key} has no effect on a drum winder: its spans are modelled as strings (the bending stiffness and the stiffness-proportional damping of docs/model.md §12d are built for the friction-hoist catenary only): remove the key"
            ));
        }
    }
    if raw.hoist.tail_ropes == 0
        && let Some(l) = raw.cycle.initial_tail_rope_length_m.filter(|&l| l != 0.0)
    {
        w.push(format!(
            "cycle.initial_tail_rope_length_m = {} has no effect with hoist.tail_ropes = 0 (there is no tail rope): remove the key",
            crate::output::num(l)
        ));
    }
    if raw.criteria.rope_spacing_mm.is_none() {
        let uses = match (
            raw.criteria.amplitude_threshold_mm,
            raw.criteria.distance_proportion_percent,
        ) {
            (None, None) => "so the amplitude threshold is d/2 = 175 mm",
            (None, Some(_)) => "so the threshold set by criteria.distance_proportion_percent is a proportion of it",
            (Some(_), _) => {
                "for the distance proportions the report states (P of d/2) and the check of the threshold against d/2"
            }
        };
        w.push(format!(
            "criteria.rope_spacing_mm is not given: the default d = 350 mm is used, {uses}: give the centre distance of this hoist's adjacent ropes (or, for a single rope, the clearance to the nearest rope or steelwork that sets its limit)"
        ));
    }
    if kind == DrumWinder
        && let Some(sw) = &raw.sweep
    {
        let given = [
            ("orders", sw.orders.is_some()),
            ("amplitudes_mm", sw.amplitudes_mm.is_some()),
            ("combined", sw.combined.is_some()),
            ("margin_percent", sw.margin_percent.is_some()),
            ("frequency_load_kg", sw.frequency_load_kg.is_some()),
            ("frequency_from_rad_per_s", sw.frequency_from_rad_per_s.is_some()),
            ("frequency_to_rad_per_s", sw.frequency_to_rad_per_s.is_some()),
            ("frequency_points", sw.frequency_points.is_some()),
            ("speed_from_m_per_s", sw.speed_from_m_per_s.is_some()),
            ("speed_to_m_per_s", sw.speed_to_m_per_s.is_some()),
            ("phase_samples", sw.phase_samples.is_some()),
            ("phase_seed", sw.phase_seed.is_some()),
        ];
        for (key, _) in given.iter().filter(|(_, g)| *g) {
            w.push(format!(
                "sweep.{key} has no effect on a drum winder: its load sweep runs both spans with all orders together at the study's amplitudes on the criterion (docs/model.md eq. (41c)), and only sweep.load_from_kg, load_to_kg and load_step_kg apply: remove it"
            ));
        }
    }
    w
}

/// `study.name`: letters, digits, `-`, `_` and `.` only, starting with a
/// letter or digit (it names the output folder: `.`, `..` or a hidden
/// folder would leave or hide it).
fn study_name(c: &Checker, raw: &StudyFile) -> Result<String> {
    let name = raw.study.name.trim().to_string();
    let first_ok = name.starts_with(|ch: char| ch.is_ascii_alphanumeric());
    if !first_ok || !name.chars().all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch)) {
        return c.fail(
            "study.name",
            format!("{:?}", raw.study.name),
            "must start with a letter or digit and use only letters, digits, '-', '_' or '.' (it names the report folder, so \".\", \"..\" and hidden names are refused)",
        );
    }
    Ok(name)
}

/// The `[design]` section of either hoist kind (`kind`); a drum winder's
/// design needs the transverse-only model (no `vertical.longitudinal_modes`).
fn design_of(
    c: &Checker,
    (kind, longitudinal_modes): (super::HoistKind, Option<i64>),
    raw_design: &super::file::DesignSection,
    design_requested: bool,
    amplitude_threshold: f64,
    orders: &[crate::model::excitation::Order],
    payload_range: (f64, f64),
) -> Result<super::DesignSpec> {
    let mut design = design::design_spec(c, raw_design, amplitude_threshold, orders, payload_range)?;
    if kind == super::HoistKind::DrumWinder {
        design::winder_design(c, raw_design, orders, &mut design)?;
    }
    design::grid_fits_budget(c, kind, &design)?;
    if kind == super::HoistKind::DrumWinder && design_requested && longitudinal_modes.unwrap_or(0) > 0 {
        return c.fail(
            "vertical.longitudinal_modes",
            longitudinal_modes.unwrap_or(0),
            "must be 0 with a [design] section: the drum-winder design scales the response with the wobble amplitude, which holds for the transverse-only (linear) model only",
        );
    }
    Ok(design)
}

/// The checks of the whole study (the drum winder's coupling inputs, the
/// tension over the cycle, the deviation's resolution), then what follows
/// from it: the vertical rope's mode count and the uncertainty bands.
fn finish(c: &Checker, study: StudyData, raw_uncertainty: Option<&super::file::UncertaintySection>) -> Result<Study> {
    if study.kind == super::HoistKind::DrumWinder
        && study.vertical.longitudinal_modes > 0
        && study.sheave_inertia.is_none()
    {
        return c.fail(
            "sheave.inertia_kg_m2",
            "(missing)",
            "required for a drum winder with vertical.longitudinal_modes > 0 (the sheave's rim inertia J_s/R² couples the catenary and the vertical rope longitudinally)",
        );
    }
    let mut study = Study { data: study };
    check_tension_over_cycle(&study)?;
    check_deviation_resolution(&study)?;
    if study.vertical.modes == 0 {
        study.data.vertical.modes = super::recommended_vertical_modes(&study);
    }
    if let Some(u) = raw_uncertainty {
        study.data.uncertainty = Some(super::uncertainty::validate(&study, u)?);
    }
    Ok(study)
}

/// With a rope tension deviation under a law that counts the rope's weight,
/// the equivalent payloads of eq. (54) miss the worst rope's tension by up
/// to the mass of eq. (54b); beyond half the sweep's load step (the
/// resolution the verdicts are read at) the factor range is cut into cells
/// (eq. (54d)), each a sweep of its own, at most
/// [`super::deviation::MAX_CELLS`] of them.
pub(super) fn check_deviation_resolution(s: &Study) -> Result<()> {
    let Some(step) = crate::grid::step(&s.sweep.loads).map(f64::abs) else {
        return Ok(());
    };
    let cells = super::deviation::cell_count(s);
    // Measured factors take a cell per distinct factor, as given.
    if cells <= super::deviation::MAX_CELLS || !s.rope_tension_factors.is_empty() {
        return Ok(());
    }
    let miss = super::deviation::mismatch_mass(s);
    let c = &Checker { path: &s.source };
    c.fail(
        "hoist.rope_tension_deviation_percent",
        s.rope_tension_deviation * 100.0,
        format!(
            "with this rope imbalance (n_t ρ_t − n_h ρ = {:.3} kg/m over {:.0} m of travel) the worst rope is matched by an equivalent payload only within {:.1} kg (docs/model.md eq. (54b)); at the sweep's {} kg load step that needs {cells} tension-factor cells (eq. (54d)), each a sweep of its own, and at most {} are allowed: balance the tail ropes, use a sweep.load_step_kg of at least {:.0} kg, or a smaller deviation",
            f64::from(s.ropes.head_ropes) * (s.ropes.tail_density_per_head_rope() - s.ropes.rho),
            s.profile.travel(),
            miss,
            crate::output::num(step),
            super::deviation::MAX_CELLS,
            (2.0 * miss / super::deviation::MAX_CELLS as f64).ceil()
        ),
    )
}

/// Longest hoisting cycle a study may have [s] (a slow 2 m/s hoist over
/// 2000 m takes about 1000 s).
const MAX_CYCLE_S: f64 = 3600.0;

/// The cycle is at most [`MAX_CYCLE_S`] long, the rope stays taut and the
/// catenary speed below its transverse wave speed over the whole cycle and
/// every analysed payload.
pub(super) fn check_tension_over_cycle(s: &Study) -> Result<()> {
    let t = s.profile.duration();
    if t > MAX_CYCLE_S || t.is_nan() {
        let c = &Checker { path: &s.source };
        let standing = s.profile.stages().iter().position(|st| st.kind == StageKind::Standing);
        let (key, value) = if let Some(k) = standing.filter(|_| s.profile.motion_end() <= MAX_CYCLE_S) {
            cycle_key(s, k)
        } else {
            cycle_key(s, s.profile.top_speed_stage())
        };
        return c.fail(
            key,
            value,
            format!(
                "the cycle lasts {t:.0} s at v_max = {} m/s (stages {} s{}); at most {MAX_CYCLE_S} s (every case integrates the whole cycle)",
                s.profile.max_speed(),
                list(&s.profile.durations()),
                if s.profile.dwell() > 0.0 {
                    format!(", then {} s standing", crate::output::num(s.profile.dwell()))
                } else {
                    String::new()
                }
            ),
        );
    }
    let mut loads: Vec<f64> = vec![s.payload_range.0, s.payload_range.1, s.full_payload];
    loads.extend(&s.analysis_loads);
    check_loads(s, &loads)
}

/// The study-file key that sets stage `k` of the cycle, and its value: the
/// stage durations, or with the travel form the acceleration, the travel
/// or the deceleration; the standing time for the standing stage.
fn cycle_key(s: &Study, k: usize) -> (&'static str, String) {
    let kind = s.profile.stages().get(k).map_or(StageKind::ConstantSpeed, |st| st.kind);
    let stopped = matches!(s.profile.shape(), crate::model::motion::Shape::Stopped { .. });
    match kind {
        StageKind::Standing if stopped => return ("stops.standing_s", crate::output::num(s.profile.dwell())),
        StageKind::Standing => return ("cycle.dwell_s", crate::output::num(s.profile.dwell())),
        StageKind::Braking => {
            return ("stops.deceleration_m_per_s2", crate::output::num(-s.profile.stage(k).a));
        }
        _ => {}
    }
    if let crate::model::motion::Shape::Trace { trace, speed_scale, .. } = s.profile.shape() {
        // a trip run faster or slower than logged: the speed that scales it
        return if (speed_scale - 1.0).abs() > 1e-12 {
            ("cycle.max_speed_m_per_s", crate::output::num(s.profile.max_speed()))
        } else {
            ("cycle.motion_trace", trace.path.display().to_string())
        };
    }
    if !s.cycle_from_travel {
        return ("cycle.stage_durations_s", list(&s.profile.durations()));
    }
    let (a, d) = s.profile.accelerations();
    match kind {
        StageKind::Accelerating => ("cycle.acceleration_m_per_s2", crate::output::num(a)),
        StageKind::Decelerating => ("cycle.deceleration_m_per_s2", crate::output::num(d)),
        _ => ("cycle.travel_m", crate::output::num(s.profile.travel())),
    }
}

/// The checks of [`check_tension_over_cycle`] for the given payloads; the
/// lightest is the critical one (tension grows with the payload).
pub(super) fn check_loads(s: &Study, loads: &[f64]) -> Result<()> {
    let c = &Checker { path: &s.source };
    let lightest = loads.iter().copied().fold(f64::INFINITY, f64::min);
    let b = s.profile.boundaries();
    let samples = 200;
    let mut worst_ratio: f64 = 0.0;
    let mut worst_c = f64::INFINITY;
    for k in 0..s.profile.stages().len() {
        for j in 0..=samples {
            let t = b[k] + (b[k + 1] - b[k]) * j as f64 / samples as f64;
            let kin = s.profile.in_stage(k, t);
            for law in [s.tension_law, crate::model::tension::TensionLaw::TopOfVerticalRope] {
                let tc = s.ropes.catenary_tension(law, lightest, &kin);
                if tc <= 0.0 {
                    let (key, value) = cycle_key(s, k);
                    return c.fail(
                        key,
                        value,
                        format!(
                            "the rope goes slack (tension {:.1} kN ≤ 0 at t = {t:.2} s, payload {lightest} kg): the conveyance acceleration must stay below g = {} m/s²",
                            tc / 1e3,
                            s.ropes.g
                        ),
                    );
                }
                if law == s.tension_law {
                    let c2 = tc / s.ropes.rho;
                    let ratio = kin.v * kin.v / c2;
                    if ratio > worst_ratio {
                        worst_ratio = ratio;
                        worst_c = c2.sqrt();
                    }
                }
            }
        }
    }
    if worst_ratio >= 1.0 {
        return c.fail(
            "cycle.max_speed_m_per_s",
            s.profile.max_speed(),
            format!(
                "must stay below the catenary transverse wave speed c = √(T_c/ρ) = {worst_c:.2} m/s (lightest payload {lightest} kg); at or above it the moving string is divergence-unstable"
            ),
        );
    }
    Ok(())
}
