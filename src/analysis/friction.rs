//! `hoist run` for a friction hoist: every analysis load with each wobble
//! order alone and all together, the governing case with its history and
//! its convergence check, the load sweep when the study has `[sweep]`, the
//! design searches when it has `[design]`, the rope-tension criteria, and
//! the verdicts.

use super::convergence::{self, Check};
use super::design::{self, DesignSearches};
use super::labels;
use super::simulate::Summary;
use super::sweep::{self, SweepAnalysis};
use super::verdict::{self, Judged, Verdict};
use super::{Laps, StudyInfo, TensionSection};
use crate::error::Result;
use crate::model::excitation::{Order, OrderChoice};
use crate::progress::Progress;
use crate::solve::envelope::simulate_envelope;
use crate::solve::{Case, Sample, simulate_cycle};
use crate::study::PhaseCriterion;
use crate::study::Study;
use crate::study::derived::{self, Derived};
use crate::sweep::journal::Journal;

/// One analysis case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseRow {
    /// Payload M_l of the case [kg].
    pub load_kg: f64,
    /// "1", "2", … or "all".
    pub order: String,
    /// (order, amplitude [mm]) applied together.
    pub amplitudes_mm: Vec<(u32, f64)>,
    /// The result, or None if the case could not run.
    pub summary: Option<Summary>,
    /// Why the case could not run.
    pub error: Option<String>,
}

impl CaseRow {
    /// The case in words.
    pub fn label(&self) -> String {
        format!(
            "load {} kg, {}",
            crate::output::num(self.load_kg),
            crate::model::excitation::order_words(&self.order)
        )
    }

    /// The case as one direct run: its orders at its phases.
    pub fn direct_case(&self) -> Case {
        let phases = self.summary.as_ref().map(|s| s.phases_deg.clone()).unwrap_or_default();
        Case {
            payload: self.load_kg,
            orders: self
                .amplitudes_mm
                .iter()
                .enumerate()
                .map(|(j, &(m, a))| Order {
                    m,
                    amplitude: a * 1e-3,
                    phase: phases.get(j).map_or(0.0, |p| p.to_radians()),
                })
                .collect(),
        }
    }
}

/// How a case's maximum is computed, again for the convergence check.
enum Measure {
    /// A direct run of the case.
    Direct(Case),
    /// One maximum of the worst-phase envelope of the case.
    Envelope(Case, Pick),
}

/// Which maximum of an envelope.
#[derive(Clone, Copy)]
enum Pick {
    Order(usize),
    Study,
    Worst,
}

impl Measure {
    /// The case's maximum [m] under `study` (a variant of the study).
    fn max(&self, study: &Study) -> Result<f64> {
        match self {
            Measure::Direct(c) => Ok(simulate_cycle(study, c, false)?.max_abs_midspan),
            Measure::Envelope(c, pick) => {
                let env = simulate_envelope(study, c, &[])?;
                Ok(match pick {
                    Pick::Order(j) => env.worst_per_order[*j].max,
                    Pick::Study => env.study.max,
                    Pick::Worst => env.worst.max,
                })
            }
        }
    }
}

/// The analysis cases and how to measure each again: with the worst-phase
/// criterion one envelope per load gives each order alone at its worst
/// phase, all together at the study's phases and at the worst phases; with
/// the study's phases, one run per case.
fn analysis_cases(study: &Study, progress: &dyn Progress) -> Result<(Vec<CaseRow>, Vec<Measure>)> {
    if study.phase_criterion == PhaseCriterion::Study {
        let list = cases(study)?;
        progress.start(list.len() as u64, "analysis cases");
        let results = crate::sweep::map_cases(&list, true, progress, |(case, _)| simulate_cycle(study, case, false));
        progress.finish();
        let rows = list
            .iter()
            .zip(&results)
            .map(|((case, choice), r)| CaseRow {
                load_kg: case.payload,
                order: choice.to_string(),
                amplitudes_mm: case.orders.iter().map(|o| (o.m, o.amplitude * 1e3)).collect(),
                summary: r.as_ref().ok().map(|r| Summary::new(study, case, *choice, r)),
                error: r.as_ref().err().map(|e| e.to_string()),
            })
            .collect();
        let measures = list.into_iter().map(|(c, _)| Measure::Direct(c)).collect();
        return Ok((rows, measures));
    }
    let orders = study.active_orders();
    let loads = &study.analysis_loads;
    progress.start(loads.len() as u64, "analysis cases (worst phase)");
    let envelopes = crate::sweep::map_cases(loads, true, progress, |&payload| {
        let case = Case {
            payload,
            orders: orders.clone(),
        };
        let env = simulate_envelope(study, &case, &[]);
        (case, env)
    });
    progress.finish();
    let (mut rows, mut measures) = (Vec::new(), Vec::new());
    for (case, env) in envelopes {
        let mut entries: Vec<(String, Vec<Order>, Pick)> = orders
            .iter()
            .enumerate()
            .map(|(j, o)| (o.m.to_string(), vec![*o], Pick::Order(j)))
            .collect();
        if orders.len() > 1 {
            entries.push(("all".into(), orders.clone(), Pick::Study));
            entries.push(("worst".into(), orders.clone(), Pick::Worst));
        }
        for (label, os, pick) in entries {
            let one = Case {
                payload: case.payload,
                orders: os.clone(),
            };
            let summary = env.as_ref().ok().map(|e| {
                let (peak, worst) = match pick {
                    Pick::Order(j) => (&e.worst_per_order[j], true),
                    Pick::Study => (&e.study, false),
                    Pick::Worst => (&e.worst, true),
                };
                Summary::of_peak(study, &one, &label, peak, e, worst)
            });
            rows.push(CaseRow {
                load_kg: case.payload,
                order: label,
                amplitudes_mm: os.iter().map(|o| (o.m, o.amplitude * 1e3)).collect(),
                summary,
                error: env.as_ref().err().map(|e| e.to_string()),
            });
            measures.push(Measure::Envelope(case.clone(), pick));
        }
    }
    Ok((rows, measures))
}

/// The governing case: the largest amplitude, with its history.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Governing {
    /// Index into `cases`.
    pub index: usize,
    /// Midspan time history of the governing case at its phases (for a worst-phase case, the
    /// phases that reach it).
    pub history: Vec<Sample>,
}

/// Everything `hoist run` computes for a friction hoist.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrictionRun {
    /// The study that was run.
    pub study: StudyInfo,
    /// The derived values `hoist check` prints (sheave radius, travel, cycle time, stages, orders).
    pub derived: Derived,
    /// The analysis cases, by load: each order alone, then all together (under the worst-phase
    /// criterion each order at its worst phases, and all together at the study's and at the worst phases).
    pub cases: Vec<CaseRow>,
    /// The case with the largest amplitude (None if no case ran).
    pub governing: Option<Governing>,
    /// Convergence check of the governing case (docs/model.md eq. (47); None if no case ran).
    pub convergence: Option<Check>,
    /// The load sweep (None when the study does not ask for it: no `[sweep]`
    /// section, or [`crate::study::Revision::RunSweep`] off).
    pub sweep: Option<SweepAnalysis>,
    /// The design searches (None when the study does not ask for them: no
    /// `[design]` section, or [`crate::study::Revision::RunDesignSearches`] off).
    pub design: Option<DesignSearches>,
    /// The rope tensions of the baseline design.
    pub tension: TensionSection,
    /// The verdicts: amplitude, load sweep, convergence, then the rope-tension criteria.
    pub verdicts: Vec<Verdict>,
    /// Wall time per step [s].
    pub steps: Vec<(String, f64)>,
}

/// How to run.
#[derive(Clone, Copy, Default)]
pub struct Options<'a> {
    /// Journal of the load sweep (resumable); None: not resumable.
    pub journal: Option<&'a Journal>,
    /// Compute the midspan histories of the sweep charts.
    pub histories: bool,
}

/// The analysis cases of a study: each load × each active order alone and,
/// with two or more, all together.
pub fn cases(study: &Study) -> Result<Vec<(Case, OrderChoice)>> {
    let mut choices: Vec<OrderChoice> = study.active_orders().iter().map(|o| OrderChoice::One(o.m)).collect();
    if choices.len() > 1 {
        choices.push(OrderChoice::All);
    }
    let mut out = Vec::new();
    for &payload in &study.analysis_loads {
        for &choice in &choices {
            out.push((
                Case {
                    payload,
                    orders: study.orders_for(choice, None)?,
                },
                choice,
            ));
        }
    }
    Ok(out)
}

/// Run everything the study asks for.
pub fn run(study: &Study, options: Options, progress: &dyn Progress) -> Result<FrictionRun> {
    let mut laps = Laps::start();
    // 1. the analysis cases
    let (rows, measures) = analysis_cases(study, progress)?;
    laps.lap("analysis cases");

    // 2. the governing case: its history and its convergence
    let governing = rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.summary.as_ref().map(|s| (i, s.max_abs_midspan_mm)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    let mut conv = None;
    let mut gov = None;
    if let Some(i) = governing {
        progress.note(&format!("governing case {}: history and convergence", rows[i].label()));
        // The history at the case's phases (for a worst-phase case, the
        // phases that reach it).
        let history = simulate_cycle(study, &rows[i].direct_case(), true)?.history;
        gov = Some(Governing { index: i, history });
        laps.lap("governing history");
        conv = Some(convergence::catenary(study, &|s: &Study| measures[i].max(s), progress)?);
        laps.lap("convergence check");
    }

    // 3. the load sweep
    let sweep = if study.sweep_requested {
        let s = sweep::run(study, options.journal, true, options.histories, progress)?;
        laps.lap("sweep, map and curves");
        Some(s)
    } else {
        None
    };

    // 4. the design searches
    let design = if study.design_requested {
        let d = design::from_study(study, progress)?;
        laps.lap("design searches");
        Some(d)
    } else {
        None
    };

    // 5. verdicts
    let tension = TensionSection::of(study);
    let judged: Vec<Judged> = rows
        .iter()
        .map(|r| Judged {
            case: r.label(),
            max: match &r.summary {
                Some(s) => Ok((s.max_abs_midspan_mm * 1e-3, s.time_of_max_s)),
                None => Err(r.error.clone().unwrap_or_default()),
            },
        })
        .collect();
    let mut verdicts = vec![verdict::amplitude(
        "amplitude",
        format!(
            "catenary midspan amplitude ≤ {} mm ({}{})",
            crate::output::num(study.amplitude_threshold * 1e3),
            labels::phases_text(study),
            labels::rope_text(study, false)
        ),
        study.amplitude_threshold,
        &judged,
    )];
    if let Some(s) = &sweep {
        verdicts.push(s.verdict.clone());
    }
    verdicts.push(convergence::verdict(conv.as_slice(), study.convergence_limit));
    verdicts.extend(super::tension_verdicts(study, &tension.baseline));
    laps.lap("verdicts");
    Ok(FrictionRun {
        study: StudyInfo::of(study),
        derived: derived::derive(study),
        cases: rows,
        governing: gov,
        convergence: conv,
        sweep,
        design,
        tension,
        verdicts,
        steps: laps.steps,
    })
}
