//! The analysis pipeline: everything a study asks for, run from Rust and
//! returned as typed, serialisable results with their verdicts. The command
//! line only parses, shows progress, calls this and writes what `report`
//! renders; a Rust program (or a binding) gets the same results:
//!
//! ```no_run
//! use hoist::analysis::{self, Analysis};
//! let study = hoist::study::load("studies/p16-reproduction.toml".as_ref())?;
//! let run = analysis::run(&study, analysis::friction::Options::default(), &hoist::progress::Silent)?;
//! for v in run.verdicts() {
//!     println!("{}: {} ({})", v.title, v.status.label(), v.detail);
//! }
//! # Ok::<(), hoist::Error>(())
//! ```
//!
//! * [`friction`]: `hoist run` of a friction hoist (cases, governing case,
//!   convergence, sweep, design searches);
//! * [`winder`]: `hoist run` of a drum winder;
//! * [`optimize`]: `hoist optimize` (tolerances, preload, design);
//! * [`simulate`]: one case (`hoist simulate`);
//! * [`verdict`]: PASS / FAIL / NOT CHECKED, decided in one place.

pub mod convergence;
pub mod criterion;
pub mod design;
pub mod design_search;
pub mod design_seeds;
pub mod friction;
pub mod labels;
pub mod optimize;
pub mod order_sensitivity;
pub mod preload_search;
pub mod recommend;
pub mod remedy;
pub mod simulate;
pub mod span_loads;
pub mod specification;
pub mod start_angle;
pub mod stops;
pub mod sweep;
pub mod tolerance;
pub mod verdict;
pub mod vertical;
pub mod winder;
pub mod winder_design;
pub mod winder_stops;
pub mod winder_sweep;
pub mod winder_worst;

pub use verdict::{Outcome, Status, Verdict};

use crate::error::Result;
use crate::limits::{Reading, StaticReading, TensionCheck, TensionLimits};
use crate::progress::Progress;
use crate::study::{HoistKind, Study};

/// What produced a result: the engine and the study.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StudyInfo {
    /// Version of the engine that produced the result (the crate version).
    pub engine_version: String,
    /// The study's short name (used for the report folder).
    pub name: String,
    /// Path of the study file as loaded.
    pub file: String,
    /// SHA-256 of the study file's bytes.
    pub sha256: String,
    /// The study's free-text description.
    pub description: String,
    /// Hoist kind: friction hoist or drum winder.
    pub kind: HoistKind,
}

impl StudyInfo {
    /// The identity of `study`.
    pub fn of(study: &Study) -> Self {
        StudyInfo {
            engine_version: env!("CARGO_PKG_VERSION").into(),
            name: study.name.clone(),
            file: study.source.display().to_string(),
            sha256: study.sha256.clone(),
            description: study.description.clone(),
            kind: study.kind,
        }
    }
}

/// The rope tensions of the baseline design and, with a permitted static
/// tension, both of its readings (docs/model.md eq. (44)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TensionSection {
    /// The rope-tension check of the baseline design (no added preload).
    pub baseline: TensionCheck,
    /// The study's rope-tension criteria (docs/model.md eqs. (43)–(46)).
    pub limits: TensionLimits,
    /// The permitted static tension read as the side total and per rope (None without
    /// `criteria.permitted_static_tension_n`).
    pub permitted_static_tension_readings: Option<[Reading; 2]>,
    /// The reading the study checks (`criteria.static_tension_reading`).
    pub permitted_static_tension_checked_as: Option<StaticReading>,
}

impl TensionSection {
    /// The baseline of `study` (no added preload).
    pub fn of(study: &Study) -> Self {
        let c = crate::limits::check(study, 0.0);
        let readings = study
            .limits
            .permitted_static_tension
            .map(|(limit, reading)| (crate::limits::both_readings(&c, limit), reading));
        TensionSection {
            permitted_static_tension_readings: readings.as_ref().map(|r| r.0.clone()),
            permitted_static_tension_checked_as: readings.map(|r| r.1),
            baseline: c,
            limits: study.limits.clone(),
        }
    }
}

/// The verdicts of the rope-tension criteria of a design (docs/model.md
/// eqs. (43)–(46)).
pub fn tension_verdicts(study: &Study, c: &TensionCheck) -> Vec<Verdict> {
    use verdict::constraint;
    let kn = |what: &'static str| move |k: &crate::limits::Constraint| format!("{what} ≤ {:.0} kN", k.limit);
    let at_least =
        |what: &'static str| move |k: &crate::limits::Constraint| format!("{what} ≥ {}", crate::output::num(k.limit));
    let mut out = vec![constraint(
        c,
        "rope_safety_factor",
        |k| format!("rope safety factor ≥ {:.3}", k.limit),
        "rope safety factor",
        "no `criteria.rope_minimum_breaking_force_n` with a `safety_factor_rule` or `required_safety_factor`",
    )];
    match study.limits.permitted_static_tension {
        Some(_) => {
            for (name, what) in [
                ("static_tension_side_total", "static tension of one side"),
                ("static_tension_per_rope", "static tension per rope"),
            ] {
                if c.get(name).is_some() {
                    out.push(constraint(c, name, kn(what), "", ""));
                }
            }
        }
        None => out.push(Verdict::not_checked(
            "static_tension",
            "static tension",
            "no `criteria.permitted_static_tension_n`".into(),
        )),
    }
    out.push(constraint(
        c,
        "static_tension_difference",
        kn("static tension difference"),
        "static tension difference",
        "no `criteria.permitted_static_tension_difference_n`",
    ));
    if study.kind == HoistKind::Friction {
        let missing = |which: &str, value: Option<f64>| match value {
            Some(v) => format!("computed {v:.3}; no `criteria.required_{which}_slip_factor`"),
            None => format!(
                "no `hoist.pulley_friction_coefficient` and `hoist.wrap_angle_deg` with `criteria.required_{which}_slip_factor`"
            ),
        };
        out.push(constraint(
            c,
            "slip_factor_static",
            at_least("static slip factor of the friction drive"),
            "static slip factor of the friction drive",
            &missing("static", c.slip_factor_static),
        ));
        out.push(constraint(
            c,
            "slip_factor_dynamic",
            at_least("dynamic slip factor of the friction drive"),
            "dynamic slip factor of the friction drive",
            &missing("dynamic", c.slip_factor_dynamic),
        ));
    }
    out
}

/// The verdicts of the design searches of `hoist optimize`: each search
/// must end feasible and its confirmation hold.
pub fn search_verdicts(s: &design::DesignSearches) -> Vec<Verdict> {
    use crate::optimize::design::DesignStatus;
    use crate::optimize::preload::PreloadStatus;
    let mut out = Vec::new();
    for p in &s.preload {
        let t = crate::output::num(p.threshold_mm);
        let ok = p.status != PreloadStatus::InfeasibleWithinBounds;
        out.push(Verdict {
            criterion: "preload_search".into(),
            title: format!("a preload within the bounds keeps the catenary ≤ {t} mm"),
            status: if ok { Status::Pass } else { Status::Fail },
            detail: match p.added_preload_kg {
                Some(kg) if ok => format!(
                    "+{} kg ({}), worst {:.2} mm",
                    crate::output::num(kg.round()),
                    status_text(&p.status),
                    p.worst_case_mm.unwrap_or(f64::NAN)
                ),
                _ => status_text(&p.status),
            },
            reason: p.binding_constraint.clone().filter(|_| !ok),
            value: p.added_preload_kg,
            limit: Some(p.bounds_kg[1]),
            unit: "kg".into(),
        });
    }
    for d in &s.design {
        let t = crate::output::num(d.threshold_mm);
        let confirmed = d.confirmation.as_ref().is_none_or(|c| c.within_threshold);
        let ok = d.status != DesignStatus::InfeasibleWithinBounds && confirmed;
        out.push(Verdict {
            criterion: "design_search".into(),
            title: format!("a design within the bounds keeps the catenary ≤ {t} mm"),
            status: if ok { Status::Pass } else { Status::Fail },
            detail: match &d.confirmation {
                Some(c) if !confirmed => format!(
                    "on its own load grid the search ends {} after {}, but the chosen design {} on the sweep's finer load grid{}",
                    status_text(&d.status),
                    evaluations_text(d),
                    match (c.worst_case_mm, &c.error) {
                        (Some(w), _) => format!("reaches {w:.2} mm > {t} mm"),
                        (None, Some(e)) => format!("could not be confirmed ({e})"),
                        (None, None) => "could not be confirmed".into(),
                    },
                    c.load_step_kg
                        .map_or(String::new(), |s| format!(" (every {} kg)", crate::output::num(s)))
                ),
                _ => format!("{}, {}", status_text(&d.status), evaluations_text(d)),
            },
            reason: if !confirmed {
                Some("the chosen design exceeds the threshold on the sweep's finer load grid".into())
            } else if !ok {
                d.binding_constraint.clone()
            } else {
                None
            },
            value: d.best.as_ref().map(|b| b.cost),
            limit: None,
            unit: String::new(),
        });
    }
    out
}

/// A status value in words (`infeasible_within_bounds` → "infeasible within bounds").
pub fn status_text(status: &impl serde::Serialize) -> String {
    serde_json::to_value(status)
        .ok()
        .and_then(|v| v.as_str().map(|s| s.replace('_', " ")))
        .unwrap_or_default()
}

/// A search's evaluations in words: "107 evaluations (the study's design,
/// a grid of 9 and 6 refinement rounds)".
pub fn evaluations_text(d: &design::DesignResult) -> String {
    let grid: usize = crate::study::grid_points(d.contour_grid.points_per_axis, d.resolution.len())
        .iter()
        .product();
    if d.resolution.is_empty() || d.evaluations <= 1 {
        return format!("{} evaluations", d.evaluations);
    }
    format!(
        "{} evaluations (the study's design, a grid of {grid} and {} refinement rounds)",
        d.evaluations, d.rounds
    )
}

/// A tolerance-solver status in words.
pub fn tolerance_status_text(status: &crate::optimize::tolerance::Status) -> String {
    match status {
        crate::optimize::tolerance::Status::Failed(why) => format!("solver failed ({why})"),
        other => status_text(other),
    }
}

/// Wall times of the steps of a run.
#[derive(Debug)]
pub struct Laps {
    clock: std::time::Instant,
    /// (step, wall time [s]) in order.
    pub steps: Vec<(String, f64)>,
}

impl Laps {
    /// Start timing now.
    pub fn start() -> Self {
        Laps {
            clock: std::time::Instant::now(),
            steps: Vec::new(),
        }
    }

    /// Close the current step under `name` and start the next.
    pub fn lap(&mut self, name: &str) {
        self.steps.push((name.into(), self.clock.elapsed().as_secs_f64()));
        self.clock = std::time::Instant::now();
    }
}

/// What `hoist run` produced, by hoist kind.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "hoist_kind", rename_all = "snake_case")]
#[allow(clippy::large_enum_variant)]
pub enum Analysis {
    /// `hoist run` of a friction hoist.
    Friction(friction::FrictionRun),
    /// `hoist run` of a drum winder.
    DrumWinder(winder::WinderRun),
}

impl Analysis {
    /// The verdicts of the run.
    pub fn verdicts(&self) -> &[Verdict] {
        match self {
            Analysis::Friction(r) => &r.verdicts,
            Analysis::DrumWinder(r) => &r.verdicts,
        }
    }

    /// PASS, or a criterion fails.
    pub fn outcome(&self) -> Outcome {
        Outcome::of(self.verdicts())
    }

    /// The study's identity.
    pub fn study(&self) -> &StudyInfo {
        match self {
            Analysis::Friction(r) => &r.study,
            Analysis::DrumWinder(r) => &r.study,
        }
    }

    /// Wall time per step [s].
    pub fn steps(&self) -> &[(String, f64)] {
        match self {
            Analysis::Friction(r) => &r.steps,
            Analysis::DrumWinder(r) => &r.steps,
        }
    }
}

/// Run everything `study` asks for (`hoist run`).
pub fn run(study: &Study, options: friction::Options, progress: &dyn Progress) -> Result<Analysis> {
    Ok(match study.kind {
        HoistKind::Friction => Analysis::Friction(friction::run(study, options, progress)?),
        HoistKind::DrumWinder => Analysis::DrumWinder(winder::run(study, progress)?),
    })
}
