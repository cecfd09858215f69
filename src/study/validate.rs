//! Checks every field of a study file and converts it to SI units.

use super::file::StudyFile;
use super::{SolverOptions, Study};
use crate::error::{Error, Result};
use crate::model::excitation::{Order, PhaseLaw};
use crate::model::motion::Profile;
use crate::model::span::FarEnd;
use crate::model::tension::{Direction, RopeSystem, TensionLaw};
use std::path::Path;

struct Checker<'a> {
    path: &'a Path,
}

impl Checker<'_> {
    fn fail<T>(&self, field: &str, value: impl std::fmt::Display, allowed: impl Into<String>) -> Result<T> {
        Err(Error::Invalid {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        })
    }

    fn positive(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            self.fail(field, v, "must be a finite number > 0")
        }
    }

    fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            self.fail(field, v, "must be a finite number ≥ 0")
        }
    }

    /// Two positive bounds of an axis, the upper above the lower.
    fn axis(&self, lo_field: &str, lo: f64, hi_field: &str, hi: f64) -> Result<(f64, f64)> {
        let lo = self.positive(lo_field, lo)?;
        let hi = self.positive(hi_field, hi)?;
        if hi <= lo {
            return self.fail(hi_field, hi, format!("must be > {lo_field} = {lo}"));
        }
        Ok((lo, hi))
    }

    fn in_range(&self, field: &str, v: i64, lo: i64, hi: i64) -> Result<i64> {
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
    let c = Checker { path };

    // Study identity.
    let name = raw.study.name.trim().to_string();
    if name.is_empty() || !name.chars().all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch)) {
        return c.fail(
            "study.name",
            format!("{:?}", raw.study.name),
            "must be non-empty and use only letters, digits, '-', '_' or '.' (it names the report folder)",
        );
    }
    // Hoist and ropes.
    let head_ropes = c.in_range("hoist.head_ropes", raw.hoist.head_ropes, 1, 64)? as u32;
    let tail_ropes = c.in_range("hoist.tail_ropes", raw.hoist.tail_ropes, 0, 64)? as u32;
    let g = c.positive("hoist.gravity_m_per_s2", raw.hoist.gravity_m_per_s2.unwrap_or(9.81))?;
    let rho = c.positive("rope.linear_density_kg_per_m", raw.rope.linear_density_kg_per_m)?;
    let ea = c.positive("rope.axial_stiffness_n", raw.rope.axial_stiffness_n)?;
    let rho_tail = match (tail_ropes, raw.rope.tail_linear_density_kg_per_m) {
        (0, None) => 0.0,
        (0, Some(v)) => c.non_negative("rope.tail_linear_density_kg_per_m", v)?,
        (_, Some(v)) => c.positive("rope.tail_linear_density_kg_per_m", v)?,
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
    let max_speed = c.positive("cycle.max_speed_m_per_s", raw.cycle.max_speed_m_per_s)?;
    let d = &raw.cycle.stage_durations_s;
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
    let profile = Profile { max_speed, durations };
    if let Some(a) = raw.cycle.acceleration_m_per_s2 {
        let a = c.positive("cycle.acceleration_m_per_s2", a)?;
        let implied = max_speed / durations[0];
        if (a - implied).abs() > 0.005 * implied {
            return c.fail(
                "cycle.acceleration_m_per_s2",
                a,
                format!("must agree within 0.5 % with max_speed_m_per_s / stage_durations_s[0] = {implied:.4} m/s²"),
            );
        }
    }
    let direction = raw.cycle.direction.unwrap_or(Direction::Lifting);
    let lv0 = c.positive(
        "cycle.initial_vertical_rope_length_m",
        raw.cycle.initial_vertical_rope_length_m,
    )?;
    let lt0 = c.non_negative("cycle.initial_tail_rope_length_m", raw.cycle.initial_tail_rope_length_m)?;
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

    // Catenary and sheave.
    let catenary_length = c.positive("catenary.length_m", raw.catenary.length_m)?;
    let tension_law = raw.catenary.tension_law.unwrap_or(TensionLaw::TopOfVerticalRope);
    let rope_tension_deviation = tension_deviation(&c, &raw)?;
    let rope_tension_factors = measured_factors(&c, &raw, head_ropes)?;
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

    // Excitation.
    let amps = &raw.excitation.amplitudes_mm;
    if amps.is_empty() {
        return c.fail(
            "excitation.amplitudes_mm",
            "[]",
            "must list at least one order's amplitude (order 1 first) in mm",
        );
    }
    let phases = raw.excitation.phases_deg.clone().unwrap_or_default();
    if phases.len() > amps.len() {
        return c.fail(
            "excitation.phases_deg",
            list(&phases),
            format!(
                "must have at most one phase per order ({} amplitudes given)",
                amps.len()
            ),
        );
    }
    let mut orders = Vec::with_capacity(amps.len());
    for (i, &a) in amps.iter().enumerate() {
        let a = c.non_negative(&format!("excitation.amplitudes_mm[{i}]"), a)?;
        let phase = match phases.get(i) {
            Some(&p) if p.is_finite() && p.abs() <= 360.0 => p.to_radians(),
            Some(&p) => {
                return c.fail(
                    &format!("excitation.phases_deg[{i}]"),
                    p,
                    "must be a finite angle from −360 to 360 degrees",
                );
            }
            None => 0.0,
        };
        orders.push(Order {
            m: i as u32 + 1,
            amplitude: a / 1e3,
            phase,
        });
    }
    if orders.iter().all(|o| o.amplitude == 0.0) {
        return c.fail(
            "excitation.amplitudes_mm",
            list(amps),
            "at least one amplitude must be > 0",
        );
    }
    if amps.len() > 50 {
        return c.fail(
            "excitation.amplitudes_mm",
            format!("({} values)", amps.len()),
            "at most 50 orders",
        );
    }
    let phase_law = raw.excitation.phase_law.unwrap_or(PhaseLaw::RopeTravel);

    // Model and solver.
    let modes = c.in_range("model.modes", raw.model.modes.unwrap_or(10), 1, 200)? as usize;
    let vertical_modes = match raw.vertical.modes {
        Some(n) => c.in_range("vertical.modes", n, 1, 200)? as usize,
        None => 0, // resolved below by the mode-count rule of docs/model.md §7
    };
    let damping_ratio = raw.model.modal_damping_ratio.unwrap_or(0.0);
    if !(damping_ratio.is_finite() && (0.0..1.0).contains(&damping_ratio)) {
        return c.fail(
            "model.modal_damping_ratio",
            damping_ratio,
            "must be ≥ 0 and < 1 (a fraction of critical damping, e.g. 0.01)",
        );
    }
    let rtol = raw.solver.rtol.unwrap_or(1e-8);
    if !(rtol.is_finite() && (1e-13..=1e-2).contains(&rtol)) {
        return c.fail("solver.rtol", rtol, "must be from 1e-13 to 1e-2");
    }
    let atol = match raw.solver.atol_mm {
        Some(v) => Some(c.positive("solver.atol_mm", v)? / 1e3),
        None => None,
    };
    let output_interval = c.positive("solver.output_interval_s", raw.solver.output_interval_s.unwrap_or(0.01))?;
    if output_interval > profile.duration() {
        return c.fail(
            "solver.output_interval_s",
            output_interval,
            format!("must not exceed the cycle time {:.3} s", profile.duration()),
        );
    }

    // Criteria.
    let rope_spacing = c.positive(
        "criteria.rope_spacing_mm",
        raw.criteria.rope_spacing_mm.unwrap_or(350.0),
    )? / 1e3;
    let distance_proportion = match (
        raw.criteria.distance_proportion_percent,
        raw.criteria.distance_proportion_of,
    ) {
        (Some(p), of) => {
            let p = c.positive("criteria.distance_proportion_percent", p)?;
            if p > 100.0 {
                return c.fail(
                    "criteria.distance_proportion_percent",
                    p,
                    "must be at most 100 (a percentage of the spacing)",
                );
            }
            Some((p / 100.0, of.unwrap_or(super::ProportionOf::HalfSpacing)))
        }
        (None, Some(of)) => {
            return c.fail(
                "criteria.distance_proportion_of",
                format!("{of:?}"),
                "only applies with criteria.distance_proportion_percent",
            );
        }
        (None, None) => None,
    };
    let amplitude_threshold = match (raw.criteria.amplitude_threshold_mm, distance_proportion) {
        (Some(v), None) => c.positive("criteria.amplitude_threshold_mm", v)? / 1e3,
        (Some(v), Some(_)) => {
            return c.fail(
                "criteria.amplitude_threshold_mm",
                v,
                "give either criteria.amplitude_threshold_mm or criteria.distance_proportion_percent, not both (the proportion sets the threshold)",
            );
        }
        (None, Some((p, of))) => p * of.reference(rope_spacing),
        (None, None) => 0.5 * rope_spacing,
    };
    let convergence_limit = c.positive(
        "criteria.convergence_limit_percent",
        raw.criteria.convergence_limit_percent.unwrap_or(1.0),
    )?;
    if convergence_limit > 50.0 {
        return c.fail(
            "criteria.convergence_limit_percent",
            convergence_limit,
            "must be at most 50 (the largest relative change between N and 2N modes, and between rtol and rtol/10, in %)",
        );
    }
    let mut tolerance_curves = Vec::new();
    for (i, &b) in raw.criteria.tolerance_curve_amplitudes_mm.iter().flatten().enumerate() {
        tolerance_curves.push(c.positive(&format!("criteria.tolerance_curve_amplitudes_mm[{i}]"), b)? / 1e3);
    }
    if tolerance_curves.len() > 20 {
        return c.fail(
            "criteria.tolerance_curve_amplitudes_mm",
            format!("({} values)", tolerance_curves.len()),
            "at most 20 amplitudes",
        );
    }

    let limits = tension_limits(&c, &raw.hoist, &raw.criteria, raw.hoist.kind)?;

    // Analysis.
    let analysis_loads = match raw.analysis.loads_kg {
        Some(v) if v.is_empty() => return c.fail("analysis.loads_kg", "[]", "must list at least one payload in kg"),
        Some(v) => {
            for (i, &x) in v.iter().enumerate() {
                c.non_negative(&format!("analysis.loads_kg[{i}]"), x)?;
            }
            v
        }
        None => {
            let mut v = vec![payload_range.0];
            if payload_range.1 > payload_range.0 {
                v.push(payload_range.1);
            }
            v
        }
    };

    let sweep_requested = raw.sweep.is_some();
    let raw_sweep = raw.sweep.unwrap_or_default();
    let sweep = sweep_spec(
        &c,
        &raw_sweep,
        payload_range,
        full_payload,
        &orders,
        max_speed,
        sheave_radius,
    )?;

    let raw_uncertainty = raw.uncertainty.clone();
    let design_requested = raw.design.is_some();
    let raw_design = raw.design.unwrap_or_default();
    design_keys_for_kind(&c, &raw_design, raw.hoist.kind)?;
    let mut design = design_spec(&c, &raw_design, amplitude_threshold, &orders, payload_range)?;
    if raw.hoist.kind == super::HoistKind::DrumWinder {
        winder_design(&c, &raw_design, &orders, &mut design)?;
        if design_requested && raw.vertical.longitudinal_modes.unwrap_or(0) > 0 {
            return c.fail(
                "vertical.longitudinal_modes",
                raw.vertical.longitudinal_modes.unwrap_or(0),
                "must be 0 with a [design] section: the drum-winder design scales the response with the wobble amplitude, which holds for the transverse-only (linear) model only",
            );
        }
    }
    let (drum_rope_width, max_fleet_angle) = fleet_angle_inputs(&c, &raw.hoist, &raw.criteria)?;

    let study = Study {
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
        modes,
        damping_ratio,
        solver: SolverOptions {
            rtol,
            atol,
            output_interval,
            exact_constant_speed: raw.solver.constant_speed_stage
                != Some(super::file::ConstantSpeedStage::TimeStepping),
            magnus_accelerating_stages: raw.solver.accelerating_stages == Some(super::file::AcceleratingStages::Magnus),
        },
        rope_spacing,
        amplitude_threshold,
        analysis_loads,
        sweep,
        sweep_requested,
        catenary_angle: angle_deg.to_radians(),
        sheave_inertia,
        vertical: super::VerticalSpec {
            modes: vertical_modes,
            conveyance_end: vertical_end,
            guide_stiffness: guide_stiffness.unwrap_or(0.0),
            guide_damping,
            minimum_length: minimum_vertical_length,
            longitudinal_modes: c.in_range(
                "vertical.longitudinal_modes",
                raw.vertical.longitudinal_modes.unwrap_or(0),
                0,
                50,
            )? as usize,
        },
        limits,
        design,
        design_requested,
        sha256: String::new(),
        convergence_limit: convergence_limit / 100.0,
        distance_proportion,
        tolerance_curves,
        reference: reference(&c, &raw.reference, raw.hoist.kind)?,
        phase_criterion: match (raw.hoist.kind, raw.criteria.phases) {
            (super::HoistKind::Friction, p) => p.unwrap_or(super::PhaseCriterion::Worst),
            (super::HoistKind::DrumWinder, Some(super::PhaseCriterion::Worst)) => {
                return c.fail(
                    "criteria.phases",
                    "\"worst\"",
                    "the exact worst-phase envelope covers the friction-hoist catenary; a drum winder's spans are judged at the study's phases: give \"study\" or leave the key out",
                );
            }
            (super::HoistKind::DrumWinder, _) => super::PhaseCriterion::Study,
        },
        rope_tension_deviation,
        rope_tension_factors,
        uncertainty: None,
        drum_rope_width,
        max_fleet_angle,
    };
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
    check_tension_over_cycle(&study)?;
    check_deviation_resolution(&study)?;
    let mut study = study;
    if study.vertical.modes == 0 {
        study.vertical.modes = super::recommended_vertical_modes(&study);
    }
    if let Some(u) = &raw_uncertainty {
        study.uncertainty = Some(super::uncertainty::validate(&study, u)?);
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
    if t > MAX_CYCLE_S {
        let c = &Checker { path: &s.source };
        return c.fail(
            "cycle.stage_durations_s",
            list(&s.profile.durations),
            format!(
                "the cycle lasts {t:.0} s at v_max = {} m/s; at most {MAX_CYCLE_S} s (every case integrates the whole cycle)",
                s.profile.max_speed
            ),
        );
    }
    let mut loads: Vec<f64> = vec![s.payload_range.0, s.payload_range.1, s.full_payload];
    loads.extend(&s.analysis_loads);
    check_loads(s, &loads)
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
    for k in 0..3 {
        for j in 0..=samples {
            let t = b[k] + (b[k + 1] - b[k]) * j as f64 / samples as f64;
            let kin = s.profile.in_stage(k, t);
            for law in [s.tension_law, crate::model::tension::TensionLaw::TopOfVerticalRope] {
                let tc = s.ropes.catenary_tension(law, lightest, &kin);
                if tc <= 0.0 {
                    return c.fail(
                        "cycle.stage_durations_s",
                        list(&s.profile.durations),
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
            s.profile.max_speed,
            format!(
                "must stay below the catenary transverse wave speed c = √(T_c/ρ) = {worst_c:.2} m/s (lightest payload {lightest} kg); at or above it the moving string is divergence-unstable"
            ),
        );
    }
    Ok(())
}

fn sweep_spec(
    c: &Checker,
    raw: &super::file::SweepSection,
    payload_range: (f64, f64),
    full_payload: f64,
    orders: &[Order],
    max_speed: f64,
    sheave_radius: f64,
) -> Result<super::SweepSpec> {
    let from = c.non_negative("sweep.load_from_kg", raw.load_from_kg.unwrap_or(payload_range.0))?;
    let to = c.non_negative("sweep.load_to_kg", raw.load_to_kg.unwrap_or(payload_range.1.max(from)))?;
    if to < from {
        return c.fail("sweep.load_to_kg", to, format!("must be ≥ sweep.load_from_kg = {from}"));
    }
    let default_step = if to > from { (to - from) / 100.0 } else { 1.0 };
    let step = c.positive("sweep.load_step_kg", raw.load_step_kg.unwrap_or(default_step))?;
    let count = ((to - from) / step + 1e-9).floor() as usize + 1;
    if count > 100_000 {
        return c.fail(
            "sweep.load_step_kg",
            step,
            format!("gives {count} loads; at most 100000"),
        );
    }
    let loads = crate::grid::uniform(from, to, step);
    let sweep_orders: Vec<u32> = match &raw.orders {
        Some(list) => {
            if list.is_empty() {
                return c.fail("sweep.orders", "[]", "must list at least one wobble order (1, 2, 3, …)");
            }
            let mut v = Vec::new();
            for (i, &m) in list.iter().enumerate() {
                v.push(c.in_range(&format!("sweep.orders[{i}]"), m, 1, 50)? as u32);
            }
            v
        }
        None => orders.iter().filter(|o| o.amplitude > 0.0).map(|o| o.m).collect(),
    };
    let amplitudes = match &raw.amplitudes_mm {
        Some(list) if list.is_empty() => {
            return c.fail("sweep.amplitudes_mm", "[]", "must list at least one amplitude in mm");
        }
        Some(list) => {
            let mut v = Vec::new();
            for (i, &a) in list.iter().enumerate() {
                v.push(c.positive(&format!("sweep.amplitudes_mm[{i}]"), a)? / 1e3);
            }
            v
        }
        None => vec![1e-3],
    };
    let margin = c.positive("sweep.margin_percent", raw.margin_percent.unwrap_or(5.0))? / 100.0;
    if margin >= 1.0 {
        return c.fail("sweep.margin_percent", margin * 100.0, "must be below 100");
    }
    let frequency_load = c.non_negative(
        "sweep.frequency_load_kg",
        raw.frequency_load_kg.unwrap_or(payload_range.0.min(full_payload)),
    )?;
    // Default frequency axis: a quarter of the order-1 frequency at maximum
    // speed up to one order beyond the highest order.
    let w = |m: u32| crate::model::excitation::order_angular_frequency(m, max_speed, sheave_radius);
    let top_order = orders.iter().map(|o| o.m).max().unwrap_or(3);
    let (w_lo, w_hi) = c.axis(
        "sweep.frequency_from_rad_per_s",
        raw.frequency_from_rad_per_s.unwrap_or(0.25 * w(1)),
        "sweep.frequency_to_rad_per_s",
        raw.frequency_to_rad_per_s.unwrap_or(w(top_order + 1)),
    )?;
    let points = c.in_range(
        "sweep.frequency_points",
        raw.frequency_points.unwrap_or(300),
        2,
        100_000,
    )? as usize;
    let (v_lo, v_hi) = c.axis(
        "sweep.speed_from_m_per_s",
        raw.speed_from_m_per_s.unwrap_or(0.25 * max_speed),
        "sweep.speed_to_m_per_s",
        raw.speed_to_m_per_s.unwrap_or(2.0 * max_speed),
    )?;
    let phase_samples = c.in_range("sweep.phase_samples", raw.phase_samples.unwrap_or(0), 0, 10_000)? as u32;
    let combined = raw.combined.unwrap_or(true);
    if phase_samples > 0 && !(combined && sweep_orders.len() > 1) {
        return c.fail(
            "sweep.phase_samples",
            phase_samples,
            "samples the phases of the combined case: needs sweep.combined = true and at least two orders",
        );
    }
    let phase_seed = c.in_range("sweep.phase_seed", raw.phase_seed.unwrap_or(0), 0, i64::MAX)? as u64;
    Ok(super::SweepSpec {
        loads,
        orders: sweep_orders,
        amplitudes,
        combined,
        margin,
        frequency_load,
        frequency_range: (w_lo, w_hi),
        frequency_points: points,
        speed_range: (v_lo, v_hi),
        phase_samples,
        phase_seed,
    })
}

/// The rope-tension criteria of `[criteria]`.
fn tension_limits(
    c: &Checker,
    hoist: &super::file::HoistSection,
    raw: &super::file::CriteriaSection,
    kind: super::HoistKind,
) -> Result<super::limits::TensionLimits> {
    use super::limits::{SafetySource, StaticReading, TensionLimits};
    use super::safety_rules as rules;
    let fb = raw
        .rope_minimum_breaking_force_n
        .map(|v| c.positive("criteria.rope_minimum_breaking_force_n", v))
        .transpose()?;
    let safety = match (&raw.safety_factor_rule, raw.required_safety_factor) {
        (Some(_), Some(n)) => {
            return c.fail(
                "criteria.required_safety_factor",
                n,
                "give either criteria.safety_factor_rule or criteria.required_safety_factor, not both",
            );
        }
        (Some(id), None) => {
            let table = rules::table()?;
            let Some(rule) = table.iter().find(|r| &r.id == id) else {
                let ids: Vec<&str> = table.iter().map(|r| r.id.as_str()).collect();
                return c.fail(
                    "criteria.safety_factor_rule",
                    format!("{id:?}"),
                    format!("must be one of the rule table's ids: {}", ids.join(", ")),
                );
            };
            let kind_name = match kind {
                super::HoistKind::Friction => "friction",
                super::HoistKind::DrumWinder => "drum_winder",
            };
            if rule.winder != kind_name {
                return c.fail(
                    "criteria.safety_factor_rule",
                    format!("{id:?}"),
                    format!("is a rule for {} hoists, but hoist.kind = {kind_name:?}", rule.winder),
                );
            }
            Some(SafetySource::Rule(rule.clone()))
        }
        (None, Some(n)) => {
            let n = c.positive("criteria.required_safety_factor", n)?;
            if n < 1.0 {
                return c.fail("criteria.required_safety_factor", n, "must be ≥ 1");
            }
            Some(SafetySource::Given { factor: n })
        }
        (None, None) => None,
    };
    match (fb, &safety) {
        (None, Some(_)) => {
            return c.fail(
                "criteria.rope_minimum_breaking_force_n",
                "(missing)",
                "required with a safety factor rule or required_safety_factor (the factor is F_b ÷ rope tension)",
            );
        }
        (Some(v), None) => {
            return c.fail(
                "criteria.rope_minimum_breaking_force_n",
                v,
                "needs criteria.safety_factor_rule or criteria.required_safety_factor to check against",
            );
        }
        _ => {}
    }
    let reading = raw.static_tension_reading.unwrap_or(StaticReading::SideTotal);
    let permitted_static_tension = raw
        .permitted_static_tension_n
        .map(|v| {
            c.positive("criteria.permitted_static_tension_n", v)
                .map(|v| (v, reading))
        })
        .transpose()?;
    if raw.static_tension_reading.is_some() && permitted_static_tension.is_none() {
        return c.fail(
            "criteria.static_tension_reading",
            format!("{reading:?}"),
            "only applies with criteria.permitted_static_tension_n",
        );
    }
    let permitted_difference = raw
        .permitted_static_tension_difference_n
        .map(|v| c.positive("criteria.permitted_static_tension_difference_n", v))
        .transpose()?;
    let (slip, other_side, counterweight_mass) = slip_spec(c, hoist, raw, kind)?;
    Ok(TensionLimits {
        minimum_breaking_force: fb,
        safety,
        permitted_static_tension,
        permitted_difference,
        slip,
        other_side,
        counterweight_mass,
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
    if raw.hoist.kind == super::HoistKind::DrumWinder {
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
    if raw.hoist.kind == super::HoistKind::DrumWinder {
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

/// The friction drive of `[hoist]` and the slip factors of `[criteria]`
/// (docs/model.md eq. (46)): μ and α together, the factors only with them,
/// friction hoists only.
fn slip_spec(
    c: &Checker,
    hoist: &super::file::HoistSection,
    raw: &super::file::CriteriaSection,
    kind: super::HoistKind,
) -> Result<(Option<super::limits::SlipSpec>, super::limits::OtherSide, f64)> {
    use super::limits::{OtherSide, SlipSpec};
    let drive = [
        (
            "hoist.pulley_friction_coefficient",
            hoist.pulley_friction_coefficient.is_some(),
        ),
        ("hoist.wrap_angle_deg", hoist.wrap_angle_deg.is_some()),
        ("hoist.other_side", hoist.other_side.is_some()),
        ("hoist.counterweight_mass_kg", hoist.counterweight_mass_kg.is_some()),
        (
            "criteria.required_static_slip_factor",
            raw.required_static_slip_factor.is_some(),
        ),
        (
            "criteria.required_dynamic_slip_factor",
            raw.required_dynamic_slip_factor.is_some(),
        ),
    ];
    let Some((first, _)) = drive.iter().find(|d| d.1) else {
        return Ok((None, OtherSide::EmptyConveyance, 0.0));
    };
    if kind == super::HoistKind::DrumWinder {
        return c.fail(
            first,
            "(given)",
            "the friction drive and the other side of the pulley belong to a Koepe hoist; a drum winder has neither",
        );
    }
    // The other side: also used by the tension difference, so it stands
    // without the friction keys.
    let other_side = hoist.other_side.unwrap_or(OtherSide::EmptyConveyance);
    let counterweight_mass = match (other_side, hoist.counterweight_mass_kg) {
        (OtherSide::Counterweight, Some(m)) => c.positive("hoist.counterweight_mass_kg", m)?,
        (OtherSide::Counterweight, None) => {
            return c.fail(
                "hoist.counterweight_mass_kg",
                "(missing)",
                "required with hoist.other_side = \"counterweight\"",
            );
        }
        (_, Some(m)) => {
            return c.fail(
                "hoist.counterweight_mass_kg",
                m,
                "only applies with hoist.other_side = \"counterweight\"",
            );
        }
        (_, None) => 0.0,
    };
    let friction_keys = drive
        .iter()
        .filter(|d| !d.0.contains("other_side") && !d.0.contains("counterweight"));
    let Some((first, _)) = friction_keys.clone().find(|d| d.1) else {
        return Ok((None, other_side, counterweight_mass));
    };
    let (Some(mu), Some(alpha)) = (hoist.pulley_friction_coefficient, hoist.wrap_angle_deg) else {
        let missing = if hoist.pulley_friction_coefficient.is_none() {
            "hoist.pulley_friction_coefficient"
        } else {
            "hoist.wrap_angle_deg"
        };
        return c.fail(
            missing,
            "(missing)",
            format!("required with {first}: the slip check needs the friction coefficient μ and the wrap angle α"),
        );
    };
    let mu = c.positive("hoist.pulley_friction_coefficient", mu)?;
    if mu > 1.0 {
        return c.fail(
            "hoist.pulley_friction_coefficient",
            mu,
            "must be at most 1 (rope on a pulley liner: about 0.2–0.25)",
        );
    }
    let alpha = c.positive("hoist.wrap_angle_deg", alpha)?;
    if alpha > 720.0 {
        return c.fail("hoist.wrap_angle_deg", alpha, "must be at most 720 degrees");
    }
    let factor = |field: &str, v: Option<f64>| -> Result<Option<f64>> {
        match v {
            Some(v) => {
                let v = c.positive(field, v)?;
                if v < 1.0 {
                    return c.fail(field, v, "must be ≥ 1 (a safety factor against slip)");
                }
                Ok(Some(v))
            }
            None => Ok(None),
        }
    };
    let spec = SlipSpec {
        friction_coefficient: mu,
        wrap_angle: alpha.to_radians(),
        required_static: factor("criteria.required_static_slip_factor", raw.required_static_slip_factor)?,
        required_dynamic: factor(
            "criteria.required_dynamic_slip_factor",
            raw.required_dynamic_slip_factor,
        )?,
    };
    Ok((Some(spec), other_side, counterweight_mass))
}

/// The `[reference]` section: every published value names a listed source
/// and an engine quantity of the hoist kind.
fn reference(c: &Checker, raw: &super::file::ReferenceSection, kind: super::HoistKind) -> Result<super::Reference> {
    let mut sources = Vec::new();
    for (i, r) in raw.sources.iter().enumerate() {
        if r.label.trim().is_empty() || r.citation.trim().is_empty() {
            return c.fail(
                &format!("reference.sources[{i}]"),
                format!("label {:?}, citation {:?}", r.label, r.citation),
                "needs a non-empty label and citation (authors, title, journal, year)",
            );
        }
        if sources.iter().any(|s: &super::Source| s.label == r.label.trim()) {
            return c.fail(
                &format!("reference.sources[{i}].label"),
                format!("{:?}", r.label),
                "must differ from the labels of the other sources",
            );
        }
        sources.push(super::Source {
            label: r.label.trim().into(),
            citation: r.citation.trim().into(),
            doi: r.doi.clone(),
        });
    }
    let allowed = super::Published::quantities(kind);
    let mut published = Vec::new();
    for (i, p) in raw.published.iter().enumerate() {
        if !sources.iter().any(|s: &super::Source| s.label == p.source.trim()) {
            let labels: Vec<&str> = sources.iter().map(|s| s.label.as_str()).collect();
            return c.fail(
                &format!("reference.published[{i}].source"),
                format!("{:?}", p.source),
                format!(
                    "must be the label of a [[reference.sources]] entry: {}",
                    labels.join(", ")
                ),
            );
        }
        if !allowed.contains(&p.quantity.as_str()) {
            return c.fail(
                &format!("reference.published[{i}].quantity"),
                format!("{:?}", p.quantity),
                format!("must be one of: {}", allowed.join(", ")),
            );
        }
        if !(p.value.is_finite() && p.value != 0.0) {
            return c.fail(
                &format!("reference.published[{i}].value"),
                p.value,
                "must be a finite, non-zero number",
            );
        }
        published.push(super::Published {
            source: p.source.trim().into(),
            quantity: p.quantity.clone(),
            value: p.value,
            description: p.description.clone(),
            note: p.note.clone(),
        });
    }
    Ok(super::Reference { sources, published })
}

/// Bounds written as [lower, upper].
fn bounds(c: &Checker, field: &str, v: &[f64], positive: bool) -> Result<(f64, f64)> {
    let [lo, hi] = v else {
        return c.fail(field, list(v), "must have two values: [lower, upper]");
    };
    let check = |i: usize, x: f64| {
        let f = format!("{field}[{i}]");
        if positive {
            c.positive(&f, x)
        } else {
            c.non_negative(&f, x)
        }
    };
    let (lo, hi) = (check(0, *lo)?, check(1, *hi)?);
    if hi < lo {
        return c.fail(field, list(v), "must be [lower, upper] with upper ≥ lower");
    }
    Ok((lo, hi))
}

/// Keys of `[design]` that only one hoist kind has: a drum winder has no
/// preload, payload range or catenary length of its own (the catenary
/// follows from the head-sheave position, docs/model.md eq. (58)); a
/// friction hoist has no head-sheave position or wobble-amplitude list.
fn design_keys_for_kind(c: &Checker, raw: &super::file::DesignSection, kind: super::HoistKind) -> Result<()> {
    let (present, why): (Vec<(&str, bool)>, &str) = match kind {
        super::HoistKind::DrumWinder => (
            vec![
                ("design.added_preload_kg", raw.added_preload_kg.is_some()),
                ("design.preload_step_kg", raw.preload_step_kg.is_some()),
                ("design.preload_tolerance_kg", raw.preload_tolerance_kg.is_some()),
                ("design.cost_per_tonne_preload", raw.cost_per_tonne_preload.is_some()),
                ("design.catenary_length_m", raw.catenary_length_m.is_some()),
                ("design.cost_per_m_catenary", raw.cost_per_m_catenary.is_some()),
                ("design.load_step_kg", raw.load_step_kg.is_some()),
                ("design.thresholds_mm", raw.thresholds_mm.is_some()),
                ("design.orders", raw.orders.is_some()),
            ],
            "a friction-hoist key: a drum winder's design varies the head-sheave position (design.sheave_height_m, design.sheave_distance_m), design.max_speed_m_per_s and design.tolerance_mm, against the study's threshold with all orders together",
        ),
        super::HoistKind::Friction => (
            vec![
                ("design.sheave_height_m", raw.sheave_height_m.is_some()),
                ("design.sheave_distance_m", raw.sheave_distance_m.is_some()),
                ("design.wobble_amplitudes_mm", raw.wobble_amplitudes_mm.is_some()),
                (
                    "design.cost_per_m_sheave_height",
                    raw.cost_per_m_sheave_height.is_some(),
                ),
                (
                    "design.cost_per_m_sheave_distance",
                    raw.cost_per_m_sheave_distance.is_some(),
                ),
                ("design.cost_per_mm_tolerance", raw.cost_per_mm_tolerance.is_some()),
                ("design.check_speed_percent", raw.check_speed_percent.is_some()),
                ("design.check_position_m", raw.check_position_m.is_some()),
            ],
            "a drum-winder key: a friction hoist's design varies design.added_preload_kg, design.catenary_length_m and design.max_speed_m_per_s",
        ),
    };
    match present.iter().find(|(_, p)| *p) {
        Some((field, _)) => c.fail(field, "(given)", why),
        None => Ok(()),
    }
}

/// The drum-winder part of `[design]` (docs/model.md §12, eqs. (58)–(60)).
fn winder_design(
    c: &Checker,
    raw: &super::file::DesignSection,
    orders: &[Order],
    spec: &mut super::DesignSpec,
) -> Result<()> {
    spec.sheave_height_range = raw
        .sheave_height_m
        .as_deref()
        .map(|v| bounds(c, "design.sheave_height_m", v, true))
        .transpose()?;
    spec.sheave_distance_range = raw
        .sheave_distance_m
        .as_deref()
        .map(|v| bounds(c, "design.sheave_distance_m", v, true))
        .transpose()?;
    spec.tolerance_variable = raw.tolerance_mm.is_some();
    let active: Vec<f64> = orders.iter().map(|o| o.amplitude).filter(|&a| a > 0.0).collect();
    let equal = active.windows(2).all(|w| (w[0] - w[1]).abs() <= 1e-12 * w[0].max(w[1]));
    if spec.tolerance_variable && !equal {
        return c.fail(
            "design.tolerance_mm",
            list(raw.tolerance_mm.as_deref().unwrap_or_default()),
            format!(
                "the tolerance variable sets one amplitude B on every order; the study's excitation.amplitudes_mm differ ({}): make them equal or leave design.tolerance_mm out",
                list(&active.iter().map(|a| a * 1e3).collect::<Vec<_>>())
            ),
        );
    }
    if let Some(v) = raw.wobble_amplitudes_mm.as_deref() {
        if spec.tolerance_variable {
            return c.fail(
                "design.wobble_amplitudes_mm",
                list(v),
                "give either design.wobble_amplitudes_mm (searches at fixed tolerances) or design.tolerance_mm (the tolerance as a variable), not both",
            );
        }
        if v.is_empty() || v.len() > 10 {
            return c.fail(
                "design.wobble_amplitudes_mm",
                list(v),
                "must list 1 to 10 amplitudes in mm",
            );
        }
        for (i, &b) in v.iter().enumerate() {
            let b = c.positive(&format!("design.wobble_amplitudes_mm[{i}]"), b)?;
            if b > 1000.0 {
                return c.fail(
                    &format!("design.wobble_amplitudes_mm[{i}]"),
                    b,
                    "must be at most 1000 mm",
                );
            }
            spec.wobble_amplitudes.push(b / 1e3);
        }
    }
    let weight = |field: &str, v: Option<f64>, default: f64| c.non_negative(field, v.unwrap_or(default));
    spec.cost.per_tonne_preload = 0.0;
    spec.cost.per_m_catenary = 0.0;
    spec.cost.per_m_sheave_height = weight("design.cost_per_m_sheave_height", raw.cost_per_m_sheave_height, 1.0)?;
    spec.cost.per_m_sheave_distance = weight("design.cost_per_m_sheave_distance", raw.cost_per_m_sheave_distance, 1.0)?;
    spec.cost.per_mm_tolerance = weight("design.cost_per_mm_tolerance", raw.cost_per_mm_tolerance, 10.0)?;
    let pct = c.non_negative("design.check_speed_percent", raw.check_speed_percent.unwrap_or(1.0))?;
    if pct > 20.0 {
        return c.fail("design.check_speed_percent", pct, "must be at most 20 (%)");
    }
    spec.check_speed_fraction = pct / 100.0;
    let dx = c.non_negative("design.check_position_m", raw.check_position_m.unwrap_or(0.5))?;
    if dx > 10.0 {
        return c.fail("design.check_position_m", dx, "must be at most 10 m");
    }
    spec.check_position = dx;
    Ok(())
}

/// `hoist.drum_rope_width_m` [m] and `criteria.max_fleet_angle_deg` [rad]
/// (docs/model.md eq. (59)); the limit defaults to 1.5°.
fn fleet_angle_inputs(
    c: &Checker,
    hoist: &super::file::HoistSection,
    criteria: &super::file::CriteriaSection,
) -> Result<(Option<f64>, f64)> {
    let width = match hoist.drum_rope_width_m {
        None => None,
        Some(_) if hoist.kind == super::HoistKind::Friction => {
            return c.fail(
                "hoist.drum_rope_width_m",
                "(given)",
                "applies to drum winders only (a friction hoist's rope does not travel across a drum)",
            );
        }
        Some(w) => {
            let w = c.positive("hoist.drum_rope_width_m", w)?;
            if w > 20.0 {
                return c.fail("hoist.drum_rope_width_m", w, "must be at most 20 m");
            }
            Some(w)
        }
    };
    let limit = match (criteria.max_fleet_angle_deg, width) {
        (Some(a), None) => {
            return c.fail(
                "criteria.max_fleet_angle_deg",
                a,
                "only applies with hoist.drum_rope_width_m (the fleet angle follows from the drum's rope width and the catenary length)",
            );
        }
        (Some(a), Some(_)) => {
            let a = c.positive("criteria.max_fleet_angle_deg", a)?;
            if a >= 10.0 {
                return c.fail("criteria.max_fleet_angle_deg", a, "must be below 10 degrees");
            }
            a
        }
        (None, _) => 1.5,
    };
    Ok((width, limit.to_radians()))
}

/// The `[design]` section with defaults.
fn design_spec(
    c: &Checker,
    raw: &super::file::DesignSection,
    amplitude_threshold: f64,
    orders: &[Order],
    payload_range: (f64, f64),
) -> Result<super::DesignSpec> {
    let preload_range = raw
        .added_preload_kg
        .as_deref()
        .map(|v| bounds(c, "design.added_preload_kg", v, false))
        .transpose()?;
    let catenary_length_range = raw
        .catenary_length_m
        .as_deref()
        .map(|v| bounds(c, "design.catenary_length_m", v, true))
        .transpose()?;
    let speed_range = raw
        .max_speed_m_per_s
        .as_deref()
        .map(|v| bounds(c, "design.max_speed_m_per_s", v, true))
        .transpose()?;
    let (tlo, thi) = match raw.tolerance_mm.as_deref() {
        Some(v) => bounds(c, "design.tolerance_mm", v, true)?,
        None => (0.01, 10.0),
    };
    let thresholds = match raw.thresholds_mm.as_deref() {
        None => vec![amplitude_threshold],
        Some([]) => return c.fail("design.thresholds_mm", "[]", "must list at least one threshold in mm"),
        Some(v) => {
            let mut t = Vec::new();
            for (i, &x) in v.iter().enumerate() {
                t.push(c.positive(&format!("design.thresholds_mm[{i}]"), x)? / 1e3);
            }
            t
        }
    };
    let active: Vec<u32> = orders.iter().filter(|o| o.amplitude > 0.0).map(|o| o.m).collect();
    let mut design_orders = Vec::new();
    for (i, &m) in raw.orders.iter().flatten().enumerate() {
        let field = format!("design.orders[{i}]");
        let m = c.in_range(&field, m, 1, 50)? as u32;
        if !active.contains(&m) {
            return c.fail(
                &field,
                m,
                format!("must be an order with a non-zero excitation amplitude: {active:?}"),
            );
        }
        design_orders.push(m);
    }
    let preload_step = c.positive("design.preload_step_kg", raw.preload_step_kg.unwrap_or(1000.0))?;
    if let Some((lo, hi)) = preload_range {
        let points = (hi - lo) / preload_step;
        if points > 1000.0 {
            return c.fail(
                "design.preload_step_kg",
                preload_step,
                format!(
                    "the coarse scan of design.added_preload_kg would need {:.0} load sweeps; at most 1000",
                    points.ceil() + 1.0
                ),
            );
        }
    }
    let weight = |field: &str, v: Option<f64>, default: f64| c.non_negative(field, v.unwrap_or(default));
    let span = payload_range.1 - payload_range.0;
    Ok(super::DesignSpec {
        preload_range,
        preload_step,
        preload_tolerance: c.positive("design.preload_tolerance_kg", raw.preload_tolerance_kg.unwrap_or(10.0))?,
        catenary_length_range,
        speed_range,
        tolerance_range: (tlo / 1e3, thi / 1e3),
        thresholds,
        orders: design_orders,
        cost: super::CostWeights {
            per_tonne_preload: weight("design.cost_per_tonne_preload", raw.cost_per_tonne_preload, 1.0)?,
            per_m_catenary: weight("design.cost_per_m_catenary", raw.cost_per_m_catenary, 1.0)?,
            per_m_per_s_speed_loss: weight(
                "design.cost_per_m_per_s_speed_loss",
                raw.cost_per_m_per_s_speed_loss,
                10.0,
            )?,
            per_m_sheave_height: 0.0,
            per_m_sheave_distance: 0.0,
            per_mm_tolerance: 0.0,
        },
        load_step: c.positive(
            "design.load_step_kg",
            raw.load_step_kg.unwrap_or(if span > 0.0 { span / 100.0 } else { 1.0 }),
        )?,
        contour_points: c.in_range("design.contour_points", raw.contour_points.unwrap_or(9), 2, 101)? as usize,
        max_evaluations: c.in_range("design.max_evaluations", raw.max_evaluations.unwrap_or(80), 4, 10_000)? as usize,
        sheave_height_range: None,
        sheave_distance_range: None,
        tolerance_variable: false,
        wobble_amplitudes: Vec::new(),
        check_speed_fraction: 0.0,
        check_position: 0.0,
    })
}
