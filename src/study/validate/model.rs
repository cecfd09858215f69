//! `[excitation]`, `[model]`, `[vertical]` modes and `[solver]`.

use super::{Checker, list};
use crate::error::Result;
use crate::model::excitation::{Order, PhaseLaw};
use crate::model::motion::Profile;
use crate::model::runout::{self, Fit};
use crate::study::SolverOptions;
use crate::study::file::StudyFile;

/// The orders 1…M of the order-sensitivity table (`excitation.sensitivity_orders`, 0–50): default 24
/// for a friction hoist, 0 (none) for a drum winder, whose two span tables cost minutes (asked for).
pub(super) fn sensitivity_orders(c: &Checker, raw: &StudyFile) -> Result<u32> {
    let field = "excitation.sensitivity_orders";
    let default = match raw.hoist.kind {
        crate::study::HoistKind::Friction => 24,
        crate::study::HoistKind::DrumWinder => 0,
    };
    Ok(c.in_range(field, raw.excitation.sensitivity_orders.unwrap_or(default), 0, 50)? as u32)
}

/// The emergency stops of `[stops]` (docs/model.md eq. (3c)): the
/// rope-travel phase law, a brake deceleration below g.
/// `profile` is the study's own cycle.
pub(super) fn stops(
    c: &Checker,
    raw: &StudyFile,
    profile: &crate::model::motion::Profile,
) -> Result<Option<crate::study::StopsSpec>> {
    let Some(st) = &raw.stops else { return Ok(None) };
    if raw.excitation.phase_law == Some(PhaseLaw::Paper) {
        return c.fail(
            "stops",
            "(given)",
            "cannot be used with excitation.phase_law = \"paper\": the papers' θ = v·t/R has no meaning for a stop; use the default phase law \"rope_travel\" (θ = s/R)",
        );
    }
    let g = raw.hoist.gravity_m_per_s2.unwrap_or(9.81);
    let deceleration = c.positive("stops.deceleration_m_per_s2", st.deceleration_m_per_s2)?;
    if deceleration >= g {
        return c.fail(
            "stops.deceleration_m_per_s2",
            deceleration,
            format!("must be below g = {g} m/s² (the rope would go slack)"),
        );
    }
    // A drum winder is stopped in both directions, and the other one
    // decelerates at the cycle's acceleration (the trip run backwards).
    let (a, d) = profile.accelerations();
    let normal = if raw.hoist.kind == crate::study::HoistKind::DrumWinder {
        a.max(d)
    } else {
        d
    };
    if deceleration < normal {
        return c.fail(
            "stops.deceleration_m_per_s2",
            deceleration,
            format!(
                "must be at least {} m/s², {}: a softer brake applied while the conveyance slows down normally would carry it past the end of the travel",
                crate::output::num(normal),
                if raw.hoist.kind == crate::study::HoistKind::DrumWinder {
                    "the larger of the cycle's own acceleration and deceleration (a drum winder is stopped in both directions, and the other one brakes from the cycle's acceleration)"
                } else {
                    "the cycle's own deceleration"
                }
            ),
        );
    }
    let standing = c.non_negative("stops.standing_s", st.standing_s.unwrap_or(10.0))?;
    if standing > 3600.0 {
        return c.fail("stops.standing_s", standing, "must be at most 3600 s");
    }
    Ok(Some(crate::study::StopsSpec {
        deceleration,
        positions: c.in_range("stops.positions", st.positions.unwrap_or(400), 2, 2000)? as usize,
        standing,
    }))
}

/// The wobble orders, the phase law and the fit of a measured runout
/// trace (`[excitation]`).
pub(super) fn excitation(c: &Checker, raw: &StudyFile) -> Result<(Vec<Order>, PhaseLaw, Option<Fit>)> {
    use crate::study::file::ProfileKind;
    let phase_law = raw.excitation.phase_law.unwrap_or(PhaseLaw::RopeTravel);
    if phase_law == PhaseLaw::Paper && matches!(raw.cycle.profile, Some(ProfileKind::SCurve | ProfileKind::Trace)) {
        return c.fail(
            "excitation.phase_law",
            "paper",
            "cannot be used with cycle.profile = \"s_curve\" or \"trace\": the papers' θ = v·t/R assumes a constant acceleration within each stage; use the default phase law \"rope_travel\" (θ = s/R)",
        );
    }
    if let Some(dwell) = raw.cycle.dwell_s.filter(|&d| phase_law == PhaseLaw::Paper && d > 0.0) {
        return c.fail(
            "cycle.dwell_s",
            dwell,
            "cannot be used with excitation.phase_law = \"paper\": the papers' θ = v·t/R falls back to 0 once the conveyance stops (its rate jumps from a·t₃/R to 0), so the sheave would seem to turn back; use the default phase law \"rope_travel\" (θ = s/R) for a standing time",
        );
    }
    let x = &raw.excitation;
    match (&x.amplitudes_mm, &x.runout_trace) {
        (Some(_), Some(t)) => c.fail(
            "excitation.runout_trace",
            format!("{t:?}"),
            "give either excitation.amplitudes_mm (with phases_deg) or excitation.runout_trace, not both: the trace's harmonics are the amplitudes and phases",
        ),
        (None, None) => c.fail(
            "excitation.amplitudes_mm",
            "(missing)",
            "required: the wobble amplitudes of orders 1, 2, 3, … in mm (or excitation.runout_trace, a measured trace)",
        ),
        (None, Some(t)) => {
            if let Some(p) = &x.phases_deg {
                return c.fail(
                    "excitation.phases_deg",
                    list(p),
                    "not with excitation.runout_trace: the trace's fit sets the phases",
                );
            }
            let m = c.in_range("excitation.runout_orders", x.runout_orders.unwrap_or(3), 1, 50)? as u32;
            let path = c.path.parent().unwrap_or(std::path::Path::new("")).join(t);
            let trace = read_trace(&path, "excitation.runout_trace")?;
            let fit = runout::fit(&trace, m, "excitation.runout_trace")?;
            // a flat trace fits harmonics at round-off, not exactly zero
            let flat = 1e-9 * fit.trace_tir_m.max(fit.mean_m.abs()).max(1e-12);
            if fit.harmonics.iter().all(|h| h.amplitude_m <= flat) {
                return c.fail(
                    "excitation.runout_trace",
                    format!("{t:?}"),
                    format!("a trace with runout: orders 1…{m} fitted to it are all zero"),
                );
            }
            let orders = fit
                .harmonics
                .iter()
                .map(|h| Order {
                    m: h.order,
                    amplitude: h.amplitude_m,
                    phase: h.phase_rad,
                })
                .collect();
            Ok((orders, phase_law, Some(fit)))
        }
        (Some(amps), None) => {
            if let Some(m) = x.runout_orders {
                return c.fail("excitation.runout_orders", m, "only with excitation.runout_trace");
            }
            Ok((amplitudes(c, raw, amps)?, phase_law, None))
        }
    }
}

/// Read and check a trace file (`field` names the study key in errors).
fn read_trace(path: &std::path::Path, field: &str) -> Result<runout::Trace> {
    let (text, sha256) = read_csv(path, field, "the sheave's axial runout")?;
    let mut t = runout::parse(&text, path)?;
    t.sha256 = sha256;
    Ok(t)
}

/// The text of the CSV file at `path` and the SHA-256 of its bytes
/// (`field` names the study key and `what` the content in errors).
pub(super) fn read_csv(path: &std::path::Path, field: &str, what: &str) -> Result<(String, String)> {
    let bytes = std::fs::read(path).map_err(|e| crate::error::Error::Invalid {
        path: path.to_path_buf(),
        field: field.into(),
        value: path.display().to_string(),
        allowed: format!("a readable CSV file of {what}: {e}"),
    })?;
    let sha256 = crate::output::sha256_hex(&bytes);
    let text = String::from_utf8(bytes).map_err(|_| crate::error::Error::Invalid {
        path: path.to_path_buf(),
        field: field.into(),
        value: "(not UTF-8)".into(),
        allowed: "a text CSV file".into(),
    })?;
    Ok((text, sha256))
}

/// The orders of `excitation.amplitudes_mm` and `phases_deg`.
fn amplitudes(c: &Checker, raw: &StudyFile, amps: &[f64]) -> Result<Vec<Order>> {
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
    Ok(orders)
}

/// The Galerkin models and the integrator (`[model]`, `[vertical]` modes,
/// `[solver]`).
pub(super) struct ModelAndSolver {
    /// Catenary sine modes N.
    pub modes: usize,
    /// Vertical-rope modes (0: the mode-count rule decides).
    pub vertical_modes: usize,
    /// Modal damping ratio ζ.
    pub damping_ratio: f64,
    /// Bending stiffness and stiffness-proportional damping.
    pub high_orders: crate::study::HighOrders,
    pub solver: SolverOptions,
}

pub(super) fn model_and_solver(c: &Checker, raw: &StudyFile, profile: &Profile) -> Result<ModelAndSolver> {
    // Model and solver.
    let modes = c.in_range("model.modes", raw.model.modes.unwrap_or(10), 1, 200)? as usize;
    let vertical_modes = match raw.vertical.modes {
        Some(n) => c.in_range("vertical.modes", n, 1, 200)? as usize,
        None => 0, // resolved below by the mode-count rule of docs/model.md §7
    };
    let damping_ratio = c.damping_ratio(raw.model.modal_damping_ratio.unwrap_or(0.0))?;
    let high_orders = high_orders(c, raw)?;
    let rtol = c.rtol(raw.solver.rtol.unwrap_or(1e-8))?;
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

    Ok(ModelAndSolver {
        modes,
        vertical_modes,
        damping_ratio,
        high_orders,
        solver: SolverOptions {
            rtol,
            atol,
            output_interval,
            exact_constant_speed: raw.solver.constant_speed_stage
                != Some(crate::study::file::ConstantSpeedStage::TimeStepping),
            magnus_accelerating_stages: raw.solver.accelerating_stages
                == Some(crate::study::file::AcceleratingStages::Magnus),
        },
    })
}

/// The catenary's bending stiffness EI with its source, and the
/// stiffness-proportional damping β (`[model]`, docs/model.md §12d).
fn high_orders(c: &Checker, raw: &StudyFile) -> Result<crate::study::HighOrders> {
    let m = &raw.model;
    let ei = c.non_negative("model.bending_stiffness_n_m2", m.bending_stiffness_n_m2.unwrap_or(0.0))?;
    let source = m
        .bending_stiffness_source
        .as_deref()
        .map(str::trim)
        .filter(|s| !s.is_empty());
    // (on a drum winder the key has no effect and is named by a warning)
    if ei > 0.0 && source.is_none() && raw.hoist.kind == crate::study::HoistKind::Friction {
        return c.fail(
            "model.bending_stiffness_source",
            "(not given)",
            "is required with model.bending_stiffness_n_m2 > 0: say where EI comes from (e.g. \"rope maker's datasheet, EI at 20 % of the breaking load\")",
        );
    }
    let beta = c.non_negative("model.stiffness_damping_s", m.stiffness_damping_s.unwrap_or(0.0))?;
    Ok(crate::study::HighOrders {
        bending_stiffness: ei,
        bending_source: source.map(str::to_string),
        stiffness_damping: beta,
    })
}
