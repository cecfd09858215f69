//! `hoist optimize` as a library call: the rope-tension check of the
//! baseline, the wobble-tolerance specification, the preload search and the
//! multi-variable design (docs/model.md §12), with their verdicts.

use super::design::{self, DesignSearches, PreloadSettings};
use super::tolerance::{self, ToleranceSpec};
use super::verdict::{Outcome, Status, Verdict};
use super::{StudyInfo, TensionSection};
use crate::error::{Error, Result};
use crate::progress::Progress;
use crate::study::{HoistKind, Study};

/// Values a caller may set instead of the study's `[design]` section.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// Thresholds [mm] (empty: the study's amplitude threshold, then `design.thresholds_mm`).
    pub thresholds_mm: Vec<f64>,
    /// Smallest tolerance per order [mm] (None: the study's lower bound, `design.tolerance_mm[0]`).
    pub min_tolerance_mm: Option<f64>,
    /// Largest tolerance per order [mm] (None: the study's upper bound, `design.tolerance_mm[1]`).
    pub max_tolerance_mm: Option<f64>,
    /// Upper bound of the added preload [kg] (the scan starts at 0).
    pub preload_to_kg: Option<f64>,
    /// Coarse step of the preload scan [kg] (None: `design.preload_step_kg`).
    pub preload_step_kg: Option<f64>,
    /// Resolution of the refined preload [kg] (None: `design.preload_tolerance_kg`).
    pub preload_tol_kg: Option<f64>,
    /// Criterion orders (None: `design.orders`; empty: every order of the
    /// study alone and all together).
    pub orders: Option<Vec<u32>>,
    /// Skip the multi-variable design.
    pub no_design: bool,
}

/// The settings of one optimisation, resolved and checked.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Settings {
    /// Amplitude thresholds Y_thr to design for [mm].
    pub thresholds_mm: Vec<f64>,
    /// Bounds (min, max) of every per-order tolerance B_m [mm].
    pub tolerance_bounds_mm: (f64, f64),
    /// Orders of the amplitude criterion of the preload and design searches (empty: every order
    /// alone and all together).
    pub criterion_orders: Vec<u32>,
    /// The preload scan (None: no preload search).
    pub preload: Option<PreloadSettings>,
    /// Run the multi-variable design (it runs only with a catenary-length or speed range).
    pub run_design: bool,
    /// `criterion_orders` come from `--order`, not from `design.orders`.
    pub orders_from_option: bool,
}

use crate::error::non_negative_option as non_negative;

impl Settings {
    /// The study's `[design]` values with the overrides applied; values out
    /// of range are usage errors naming the option.
    pub fn resolve(study: &Study, o: &Overrides) -> Result<Settings> {
        if study.kind == HoistKind::DrumWinder {
            return Err(Error::Usage {
                option: "STUDY".into(),
                value: study.source.display().to_string(),
                allowed: "a friction-hoist study: the tolerance specification uses the catenary load sweep (drum winders: see the admissible B in `hoist run`)".into(),
            });
        }
        let design = &study.design;
        let mut thresholds = Vec::new();
        for &t in &o.thresholds_mm {
            thresholds.push(non_negative("--threshold-mm", t)?);
        }
        if thresholds.is_empty() {
            // The study's own threshold first, as `hoist run` searches it.
            thresholds.push(crate::output::mm_of(study.amplitude_threshold));
            for t in design.thresholds.iter().map(|&t| crate::output::mm_of(t)) {
                if !thresholds.contains(&t) {
                    thresholds.push(t);
                }
            }
        }
        if thresholds.contains(&0.0) {
            return Err(Error::Usage {
                option: "--threshold-mm".into(),
                value: "0".into(),
                allowed: "must be > 0".into(),
            });
        }
        let lo_b = non_negative(
            "--min-tolerance-mm",
            o.min_tolerance_mm.unwrap_or(design.tolerance_range.0 * 1e3),
        )?;
        let hi_b = non_negative(
            "--max-tolerance-mm",
            o.max_tolerance_mm.unwrap_or(design.tolerance_range.1 * 1e3),
        )?;
        if !(lo_b > 0.0 && hi_b >= lo_b) {
            return Err(Error::Usage {
                option: "--max-tolerance-mm".into(),
                value: format!("{hi_b} (with --min-tolerance-mm {lo_b})"),
                allowed: "0 < --min-tolerance-mm ≤ --max-tolerance-mm".into(),
            });
        }
        let criterion_orders = o.orders.clone().unwrap_or_else(|| design.orders.clone());
        let all: Vec<u32> = study.active_orders().iter().map(|x| x.m).collect();
        if let Some(m) = criterion_orders.iter().find(|m| !all.contains(m)) {
            return Err(Error::Usage {
                option: "--order".into(),
                value: m.to_string(),
                allowed: format!(
                    "one of the study's orders with an amplitude: {}",
                    all.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
                ),
            });
        }
        let range = match o.preload_to_kg {
            Some(to) => Some((0.0, non_negative("--preload-to-kg", to)?)),
            None => design.preload_range,
        };
        let preload = match range {
            Some(range) => Some(PreloadSettings::new(
                range,
                non_negative("--preload-step-kg", o.preload_step_kg.unwrap_or(design.preload_step))?,
                non_negative("--preload-tol-kg", o.preload_tol_kg.unwrap_or(design.preload_tolerance))?,
                "--preload-step-kg",
            )?),
            None => None,
        };
        Ok(Settings {
            thresholds_mm: thresholds,
            tolerance_bounds_mm: (lo_b, hi_b),
            criterion_orders,
            preload,
            run_design: !o.no_design,
            orders_from_option: o.orders.is_some(),
        })
    }
}

/// What `hoist optimize` produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OptimizeRun {
    /// The study that was run.
    pub study: StudyInfo,
    /// The settings it ran with.
    pub settings: Settings,
    /// The rope tensions of the baseline design.
    pub tension: TensionSection,
    /// The wobble-tolerance specification (docs/model.md eq. (48)).
    pub tolerance: ToleranceSpec,
    /// The preload search and the multi-variable design.
    pub searches: DesignSearches,
    /// The verdicts: the study's design on the governing criterion, the rope-tension criteria, the
    /// tolerance plans, then the searches.
    pub verdicts: Vec<Verdict>,
}

impl OptimizeRun {
    /// The exit outcome.
    pub fn outcome(&self) -> Outcome {
        Outcome::of(&self.verdicts)
    }
}

/// Run the optimisation of a friction-hoist study.
pub fn run(study: &Study, settings: &Settings, progress: &dyn Progress) -> Result<OptimizeRun> {
    let tension = TensionSection::of(study);
    let fine = design::operating_study(study)?;
    let spec = tolerance::specify(&fine, &settings.thresholds_mm, settings.tolerance_bounds_mm, progress)?;
    let searches = design::searches(
        study,
        &fine,
        &settings.thresholds_mm,
        super::criterion::Narrowed::of(
            study,
            &settings.criterion_orders,
            if settings.orders_from_option {
                "--order"
            } else {
                "design.orders"
            },
        ),
        settings.preload,
        settings.run_design,
        progress,
    )?;
    let mut verdicts = vec![baseline_verdict(study, &fine, &searches)];
    verdicts.extend(super::tension_verdicts(study, &tension.baseline));
    let list = |b: &[super::tolerance::OrderTolerance]| {
        b.iter()
            .map(|b| format!("B{} = {:.3} mm", b.order, b.tolerance_mm))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for p in &spec.plans {
        let t = crate::output::num(p.threshold_mm);
        if let Some(e) = &p.exact {
            let solved = !e.tolerances_mm.is_empty();
            verdicts.push(Verdict {
                criterion: "tolerance_specification".into(),
                title: format!("wobble tolerances keep the catenary ≤ {t} mm for any phases (exact envelope)"),
                status: if solved && e.worst_mm <= p.threshold_mm * (1.0 + 1e-6) {
                    Status::Pass
                } else {
                    Status::Fail
                },
                detail: if solved {
                    format!(
                        "{} ({}, {} rounds, {} cuts; worst over all phases and loads {:.2} mm at {} kg); the simpler any-phase bound Σ B_m max_t Z_m gives {}; the maxima at the study's phases alone (not a bound for every phase) would give {}",
                        list(&e.tolerances_mm),
                        e.status,
                        e.rounds,
                        e.cuts,
                        e.worst_mm,
                        crate::output::num(e.worst_load_kg),
                        list(&p.tolerances_mm),
                        p.study_phase_mm.as_deref().map_or("–".into(), list)
                    )
                } else {
                    format!("no tolerances: {}", e.status)
                },
                reason: None,
                value: solved.then_some(e.worst_mm),
                limit: Some(p.threshold_mm),
                unit: "mm".into(),
            });
            continue;
        }
        verdicts.push(Verdict {
            criterion: "tolerance_specification".into(),
            title: format!("wobble tolerances keep the catenary ≤ {t} mm"),
            status: if p.passes() { Status::Pass } else { Status::Fail },
            detail: match p.status {
                crate::optimize::tolerance::Status::Solved => format!(
                    "{}; confirmed by {} combined-excitation runs",
                    p.tolerances_mm
                        .iter()
                        .map(|b| format!("B{} = {:.3} mm", b.order, b.tolerance_mm))
                        .collect::<Vec<_>>()
                        .join(", "),
                    p.confirmation.len()
                ),
                ref other => format!("no tolerances: {}", super::tolerance_status_text(other)),
            },
            reason: p.confirmation.iter().find(|c| !c.within_threshold).map(|c| {
                format!(
                    "the combined run at {} kg reaches {:.2} mm",
                    c.load_kg, c.combined_max_mm
                )
            }),
            value: None,
            limit: Some(p.threshold_mm),
            unit: "mm".into(),
        });
    }
    verdicts.extend(super::search_verdicts(&searches));
    Ok(OptimizeRun {
        study: StudyInfo::of(study),
        settings: settings.clone(),
        tension,
        tolerance: spec,
        searches,
        verdicts,
    })
}

/// The governing criterion at the study's own design, so `hoist optimize`
/// answers the question `hoist run` answers: read from the preload search
/// when it judged the governing criterion from zero preload, else one load
/// sweep of the governing criterion on `fine` (the operating range).
fn baseline_verdict(study: &Study, fine: &Study, searches: &DesignSearches) -> Verdict {
    let criterion = super::criterion::Criterion::of(study);
    let from_search = searches
        .preload
        .iter()
        .filter(|_| searches.narrowed.is_none())
        .find_map(|p| p.curve.first().filter(|c| c.0 == 0.0).map(|c| c.1));
    let worst = match from_search {
        Some(w) => Ok(w),
        None => design::governing_study(fine).and_then(|s| crate::optimize::preload::worst_case(&s, 0.0)),
    };
    design::worst_case_verdict(
        format!("governing criterion at the study's design: {}", criterion.title()),
        criterion.threshold_mm,
        worst.map_err(|e| e.to_string()),
        "",
    )
}

/// What `hoist optimize` produced for a drum winder.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WinderOptimizeRun {
    /// The study that was run.
    pub study: StudyInfo,
    /// The rope tensions of the baseline design.
    pub tension: TensionSection,
    /// The drum-winder design searches (docs/model.md eqs. (58)–(60)).
    pub design: super::winder_design::WinderDesign,
    /// The verdicts: the rope-tension criteria, then one per design search.
    pub verdicts: Vec<Verdict>,
}

impl WinderOptimizeRun {
    /// The exit outcome.
    pub fn outcome(&self) -> Outcome {
        Outcome::of(&self.verdicts)
    }
}

/// Run the design optimisation of a drum-winder study: the rope-tension
/// check of the baseline and the drum-winder design searches
/// (`analysis::winder_design`).
pub fn run_winder(study: &Study, progress: &dyn Progress) -> Result<WinderOptimizeRun> {
    if study.kind != HoistKind::DrumWinder {
        return Err(Error::Usage {
            option: "STUDY".into(),
            value: study.source.display().to_string(),
            allowed: "a drum-winder study".into(),
        });
    }
    let tension = TensionSection::of(study);
    let design = super::winder_design::searches(study, progress)?;
    let mut verdicts = super::tension_verdicts(study, &tension.baseline);
    verdicts.extend(super::winder_design::verdicts(&design));
    Ok(WinderOptimizeRun {
        study: StudyInfo::of(study),
        tension,
        design,
        verdicts,
    })
}
