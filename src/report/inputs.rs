//! The resolved inputs of a study as a table (every report, `hoist check`)
//! and the text of `hoist check`.

use crate::model::motion::Shape;
use crate::output::num;
use crate::study::{Study, derived};
use std::fmt::Write;

/// The resolved inputs (SI, defaults applied) as text.
pub fn inputs_table(s: &Study) -> Vec<(String, String)> {
    let mut rows = hoist_rows(s);
    rows.extend(cycle_and_wobble_rows(s));
    rows.extend(model_and_criteria_rows(s));
    rows
}

/// The hoist, its ropes and their tension factors.
fn hoist_rows(s: &Study) -> Vec<(String, String)> {
    let r = &s.ropes;
    let mut rows: Vec<(String, String)> = vec![
        ("study".into(), format!("{} ({})", s.name, s.source.display())),
        (
            "hoist kind".into(),
            match s.kind {
                crate::study::HoistKind::Friction => "friction (Koepe)".into(),
                crate::study::HoistKind::DrumWinder => "drum winder".into(),
            },
        ),
        (
            "head / tail ropes".into(),
            format!("{} / {}", r.head_ropes, r.tail_ropes),
        ),
        ("rope linear density ρ".into(), format!("{} kg/m", r.rho)),
        (
            "tail rope linear density ρ_t".into(),
            if r.tail_ropes == 0 {
                "– (no tail rope)".into()
            } else {
                format!("{} kg/m", r.rho_tail)
            },
        ),
        (
            "rope axial stiffness EA".into(),
            format!("{} MN", num(s.axial_stiffness / 1e6)),
        ),
        ("gravity g".into(), format!("{} m/s²", r.g)),
        (
            "friction drive (slip check)".into(),
            match &s.limits.slip {
                _ if s.kind == crate::study::HoistKind::DrumWinder => "– (a drum winder has no friction drive)".into(),
                Some(d) => format!(
                    "μ = {}, α = {}°, other side: {}",
                    num(d.friction_coefficient),
                    num(d.wrap_angle.to_degrees()),
                    other_side_text(s)
                ),
                None => format!("not given (other side: {})", other_side_text(s)),
            },
        ),
    ];
    if !s.rope_tension_factors.is_empty() {
        rows.push((
            "rope tension factors (measured)".into(),
            format!(
                "{} × the mean, one per head rope (eq. (54e))",
                s.rope_tension_factors
                    .iter()
                    .map(|&f| num(f))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    if s.rope_tension_deviation > 0.0 {
        let cells = crate::study::deviation::cell_count(s);
        rows.push((
            "rope tension deviation".into(),
            format!(
                "±{} % of the mean per head rope (eq. (53)){}",
                num(s.rope_tension_deviation * 100.0),
                if cells > 1 {
                    format!(
                        "; {cells} tension-factor cells (eq. (54d): the equivalent payloads miss by up to {} kg, eq. (54b))",
                        num((crate::study::deviation::mismatch_mass(s) * 10.0).round() / 10.0)
                    )
                } else {
                    String::new()
                }
            ),
        ));
    }
    rows
}

/// The conveyance, the cycle, the catenary, the sheave and its wobble.
fn cycle_and_wobble_rows(s: &Study) -> Vec<(String, String)> {
    let r = &s.ropes;
    let orders: Vec<String> = s
        .orders
        .iter()
        .map(|o| {
            if s.runout.is_some() {
                format!(
                    "{}: {:.4} mm at φ = {:.2}°",
                    o.m,
                    o.amplitude * 1e3,
                    o.phase.to_degrees()
                )
            } else if s.orders.iter().any(|q| q.phase != 0.0) {
                format!(
                    "{}: {} mm at φ = {}°",
                    o.m,
                    num(o.amplitude * 1e3),
                    num(o.phase.to_degrees())
                )
            } else {
                format!("{}: {} mm", o.m, num(o.amplitude * 1e3))
            }
        })
        .collect();
    let mut rows = vec![
        ("conveyance self-mass M_c".into(), format!("{} kg", r.conveyance_mass)),
        ("full payload".into(), format!("{} kg", num(s.full_payload))),
        (
            "payload range".into(),
            if s.payload_range.0 == s.payload_range.1 {
                format!(
                    "{} kg only{}",
                    num(s.payload_range.0),
                    if s.full_payload == 0.0 {
                        " (no payload: the conveyance mass is the whole suspended end mass)"
                    } else {
                        ""
                    }
                )
            } else {
                format!("{} – {} kg", num(s.payload_range.0), num(s.payload_range.1))
            },
        ),
        ("direction".into(), r.direction.name().into()),
        ("maximum speed".into(), format!("{} m/s", s.profile.max_speed())),
        (
            match s.profile.shape() {
                Shape::Trapezoid { .. } => "stage durations".into(),
                Shape::SCurve(_) | Shape::Stopped { .. } | Shape::Trace { .. } => {
                    "speeding up / top speed / slowing down".into()
                }
            },
            {
                // Derived durations (from the travel) to 0.1 ms.
                let t = |k: usize| num((s.profile.durations()[k] * 1e4).round() / 1e4);
                format!("{} / {} / {} s", t(0), t(1), t(2))
            },
        ),
        (
            "travel s_end".into(),
            format!("{} m", num((s.profile.travel() * 1e3).round() / 1e3)),
        ),
        (
            "acceleration / deceleration".into(),
            format!(
                "{} / {} m/s²",
                num((s.profile.accelerations().0 * 1e4).round() / 1e4),
                num((s.profile.accelerations().1 * 1e4).round() / 1e4)
            ),
        ),
    ];
    if let Shape::SCurve(c) = s.profile.shape() {
        rows.push((
            "speed profile".into(),
            format!(
                "jerk-limited (eq. (3b)): jerks {} m/s³ (start and end of a speed-up, of a slow-down); {}; {} stages",
                c.jerks.map(num).join(" / "),
                if c.has_creep() {
                    format!(
                        "creep at {} m/s over {} m at the start and {} m at the end",
                        num(c.creep_speed),
                        num(c.creep_distances[0]),
                        num(c.creep_distances[1])
                    )
                } else {
                    "no creep stages".to_string()
                },
                s.profile.stages().len()
            ),
        ));
    }
    if let Shape::Trace {
        trace,
        speed_scale,
        reversed,
    } = s.profile.shape()
    {
        rows.push(("speed profile".into(), trace.describe(*speed_scale, *reversed)));
        rows.push(("smoothing error of the logged trip (RMS, max)".into(), trace.misfits()));
    }
    if let Some(st) = &s.stops {
        rows.push((
            "emergency stops".into(),
            format!(
                "brake at {} m/s² at {} positions over the travel, then {} s standing (eq. (3c))",
                num(st.deceleration),
                st.positions,
                num(st.standing)
            ),
        ));
    }
    if s.profile.dwell() > 0.0 {
        rows.push((
            "standing time after the travel t_w".into(),
            format!(
                "{} s (the sheave at rest, the ropes vibrating freely; judged with the travel, eq. (3a))",
                num(s.profile.dwell())
            ),
        ));
    }
    rows.extend([
        (
            "initial vertical / tail rope length".into(),
            format!("{} / {} m", r.vertical_length0, r.tail_length0),
        ),
        (
            "minimum vertical rope length".into(),
            format!("{} m", s.vertical.minimum_length),
        ),
        ("catenary length L_c".into(), format!("{} m", s.catenary_length)),
        (
            "catenary slope θ".into(),
            format!("{}°", num(s.catenary_angle.to_degrees())),
        ),
        (
            "catenary tension law".into(),
            law_text(
                s.tension_law.label(),
                super::tension_law_equation(s.tension_law),
                s.tension_law.name(),
            ),
        ),
        ("head sheave radius R".into(), format!("{} m", s.sheave_radius)),
        (
            "wobble amplitudes".into(),
            match &s.runout {
                Some(f) => format!(
                    "{} (fit of the measured runout trace {}, residual RMS {:.4} mm)",
                    orders.join(", "),
                    f.path.display(),
                    f.residual_rms_m * 1e3
                ),
                None => orders.join(", "),
            },
        ),
        (
            "phase law".into(),
            law_text(
                s.phase_law.label(),
                super::phase_law_equation(s.phase_law),
                s.phase_law.name(),
            ),
        ),
        (
            "random phase samples of the combined case".into(),
            if s.sweep.phase_samples == 0 {
                "none (the study's phases)".into()
            } else {
                format!("{} per load, seed {}", s.sweep.phase_samples, s.sweep.phase_seed)
            },
        ),
    ]);
    rows
}

/// The models, the integrator, the criteria, the analysis loads and the
/// uncertainty bands.
fn model_and_criteria_rows(s: &Study) -> Vec<(String, String)> {
    vec![
        ("Galerkin modes N".into(), s.modes.to_string()),
        (
            "vertical rope modes N_v".into(),
            format!(
                "{} (the mode-count rule of docs/model.md §7 recommends ≥ {})",
                s.vertical.modes,
                crate::study::recommended_vertical_modes(s)
            ),
        ),
        (
            "conveyance end (vertical rope)".into(),
            match s.vertical.conveyance_end {
                crate::model::span::FarEnd::Clamped => "clamped (laterally fixed)".into(),
                crate::model::span::FarEnd::Guided => format!(
                    "guided: k = {} N/m, c = {} N·s/m",
                    num(s.vertical.guide_stiffness),
                    num(s.vertical.guide_damping)
                ),
            },
        ),
        ("modal damping ratio ζ".into(), s.damping_ratio.to_string()),
        (
            "catenary bending stiffness EI".into(),
            match (&s.kind, &s.high_orders) {
                (crate::study::HoistKind::DrumWinder, _) => "– (the drum winder's spans are strings)".into(),
                (_, h) if h.bending_stiffness == 0.0 => "0: the catenary is a string (docs/model.md §12d)".into(),
                (_, h) => format!(
                    "{} N·m² ({}; eq. (64))",
                    num(h.bending_stiffness),
                    h.bending_source.as_deref().unwrap_or("source not given")
                ),
            },
        ),
        (
            "stiffness-proportional damping β".into(),
            match (&s.kind, s.high_orders.stiffness_damping) {
                (crate::study::HoistKind::DrumWinder, _) => "–".into(),
                (_, 0.0) => "0: none".into(),
                (_, b) => format!("{b:e} s: mode n gets ζ_n = β·ω_n/2 more (eq. (65))"),
            },
        ),
        (
            "integrator".into(),
            format!(
                "DOP853, rtol {:e}, atol {}",
                s.solver.rtol,
                s.solver
                    .atol
                    .map(|a| format!("{} mm", a * 1e3))
                    .unwrap_or_else(|| "rtol × Σ_m A_m (the sum of the wobble amplitudes)".into())
            ),
        ),
        ("history interval".into(), format!("{} s", s.solver.output_interval)),
        ("rope spacing".into(), format!("{} mm", num(s.rope_spacing * 1e3))),
        ("amplitude threshold".into(), s.threshold_text()),
        (
            "wobble phases judged".into(),
            match s.phase_criterion {
                crate::study::PhaseCriterion::Worst => {
                    "worst (any phases: the exact envelope of docs/model.md eq. (51))".into()
                }
                crate::study::PhaseCriterion::Study => "the study's phases only (`criteria.phases = \"study\"`)".into(),
            },
        ),
        (
            "convergence limit ε".into(),
            format!("{} % (N vs 2N, rtol vs rtol/10)", num(s.convergence_limit * 100.0)),
        ),
        ("analysis loads".into(), crate::output::list(&s.analysis_loads, "kg")),
        (
            "uncertainty bands".into(),
            match &s.uncertainty {
                None => "none (no `[uncertainty]` section)".into(),
                Some(u) => format!(
                    "{} Latin-hypercube samples (seed {}) of {}; {} every {} kg; {} (case, load) runs with the tornado's bounds, at rtol {:e}",
                    u.samples,
                    u.seed,
                    u.parameters
                        .iter()
                        .map(|p| p.parameter.label())
                        .collect::<Vec<_>>()
                        .join(", "),
                    crate::output::count(u.loads.len(), "load"),
                    num(u.load_step),
                    crate::sweep::uncertainty::tasks(s, u).len(),
                    u.rtol
                ),
            },
        ),
    ]
}

/// The other side of the pulley in words.
fn other_side_text(s: &Study) -> String {
    match s.limits.other_side {
        crate::limits::OtherSide::Counterweight => format!("counterweight of {} kg", num(s.limits.counterweight_mass)),
        other => crate::analysis::status_text(&other),
    }
}

/// The text `hoist check` prints: the inputs, the cycle, the excitation,
/// the catenary by stage and the rope tensions.
pub fn render(s: &Study, d: &derived::Derived) -> String {
    let mut o = String::new();
    let warnings = crate::study::warnings::warnings(s);
    match warnings.len() {
        0 => {
            let _ = writeln!(o, "Study {} is valid.", s.name);
        }
        n => {
            let _ = writeln!(
                o,
                "Study {} is valid, with {n} warning{} (listed at the end).",
                s.name,
                if n == 1 { "" } else { "s" }
            );
        }
    }
    let _ = writeln!(o, "\nInputs (defaults applied):");
    for (k, v) in inputs_table(s) {
        let _ = writeln!(o, "  {k:<38} {v}");
    }
    let _ = writeln!(
        o,
        "\nCycle: {:.3} m travel in {:.2} s{}; vertical rope {:.3} → {:.3} m, {}.",
        d.travel_m,
        s.profile.motion_end(),
        if s.profile.dwell() > 0.0 {
            format!(", then {} s standing", num(s.profile.dwell()))
        } else {
            String::new()
        },
        s.ropes.vertical_length0,
        d.final_vertical_rope_length_m,
        if s.ropes.tail_ropes == 0 {
            "no tail rope".to_string()
        } else {
            format!(
                "tail rope {:.3} → {:.3} m",
                s.ropes.tail_length0, d.final_tail_rope_length_m
            )
        }
    );
    let _ = writeln!(o, "\nExcitation at maximum speed (R = {} m):", d.sheave_radius_m);
    for r in &d.orders {
        let _ = writeln!(
            o,
            "  order {:>2}: {:>8.4} rad/s = {:.4} Hz ({} mm)",
            r.order, r.frequency_rad_per_s, r.frequency_hz, r.amplitude_mm
        );
    }
    let _ = writeln!(
        o,
        "\nCatenary by stage (start → end; {}):\n  {:>9} {:<15} {:>17} {:>17} {:>15} {:>17}",
        s.tension_law.label(),
        "load_kg",
        "stage",
        "T_c [kN]",
        "c [m/s]",
        "f1 [Hz]",
        "rope T [kN]"
    );
    for r in &d.stages {
        let _ = writeln!(
            o,
            "  {:>9} {:<15} {:>8.2} → {:>6.2} {:>8.2} → {:>6.2} {:>6.4} → {:.4} {:>8.2} → {:>6.2}",
            r.payload_kg,
            r.stage,
            r.catenary_tension_kn.0,
            r.catenary_tension_kn.1,
            r.wave_speed_m_per_s.0,
            r.wave_speed_m_per_s.1,
            r.catenary_f1_hz.0,
            r.catenary_f1_hz.1,
            r.rope_tension_kn.0,
            r.rope_tension_kn.1
        );
    }
    let _ = writeln!(
        o,
        "\nRope tensions at the head sheave (start of cycle):\n  {:>9} {:>20} {:>20} {:>22}",
        "load_kg", "static/rope [kN]", "static/side [kN]", "max dynamic/rope [kN]"
    );
    for r in &d.static_tensions {
        let _ = writeln!(
            o,
            "  {:>9} {:>20.2} {:>20.2} {:>22.2}",
            r.payload_kg, r.static_tension_per_rope_kn, r.static_tension_side_kn, r.max_rope_tension_kn
        );
    }
    for (heading, tag, lines) in [
        ("Warnings", "warning", warnings),
        ("Notes", "note", crate::study::warnings::notes(s)),
    ] {
        if !lines.is_empty() {
            let _ = writeln!(o, "\n{heading}:");
            for l in &lines {
                let _ = writeln!(o, "  {tag}: {l}");
            }
        }
    }
    o
}

/// A law in words with its equation and study-file name.
fn law_text(label: &str, equation: &str, name: &str) -> String {
    format!("{label} (docs/model.md eq. ({equation}); `{name}`)")
}
