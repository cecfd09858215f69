//! `hoist run` for a friction hoist: every analysis load with each wobble
//! order alone and all together, the governing case with its history and
//! its convergence check, the load sweep when the study has `[sweep]`, the
//! design searches when it has `[design]`, the rope-tension criteria, and
//! the verdicts.

use super::convergence::{self, Check};
use super::criterion::Criterion;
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
#[derive(Clone)]
enum Measure {
    /// A direct run of the case.
    Direct(Case),
    /// One maximum of the worst-phase envelope of the case.
    Envelope(Case, Pick),
}

/// The case the convergence check runs again: the one with the smallest
/// margin on the governing criterion (docs/model.md §11).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConvergenceCase {
    /// The case in words, e.g. "load 3000 kg, all orders at their worst phases, A = 1 mm".
    pub case: String,
    /// Where it comes from: `sweep` (the governing row of the load sweep) or `analysis_cases`.
    pub source: String,
    /// Its maximum where it was found [mm].
    pub max_mm: f64,
    /// Why it is not the sweep's governing row, when there is a sweep.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// Which maximum of an envelope.
#[derive(Clone, Copy)]
enum Pick {
    Order(usize),
    Study,
    Worst,
}

impl Measure {
    /// The case's payload M_l [kg].
    fn payload(&self) -> f64 {
        match self {
            Measure::Direct(c) | Measure::Envelope(c, _) => c.payload,
        }
    }

    /// The case's maximum [m] under `study` (a variant of the study).
    fn max(&self, study: &Study) -> Result<f64> {
        Ok(self.peak(study)?.0)
    }

    /// The case's midspan history under `study`, (t [s], y [mm]): at the
    /// phases that reach its maximum (for an envelope's worst case, the
    /// worst phases of the envelope under `study`).
    fn history(&self, study: &Study) -> Result<Vec<(f64, f64)>> {
        let case = match self {
            Measure::Direct(c) => c.clone(),
            Measure::Envelope(c, pick) => {
                let env = simulate_envelope(study, c, &[])?;
                let at =
                    |o: &crate::model::excitation::Order, phase: f64| crate::model::excitation::Order { phase, ..*o };
                let orders = match pick {
                    Pick::Order(j) => vec![at(&c.orders[*j], env.worst_per_order[*j].phases[0])],
                    Pick::Study => c.orders.clone(),
                    Pick::Worst => c.orders.iter().zip(&env.worst.phases).map(|(o, &p)| at(o, p)).collect(),
                };
                Case {
                    payload: c.payload,
                    orders,
                }
            }
        };
        let r = simulate_cycle(study, &case, true)?;
        Ok(r.history.iter().map(|s| (s.t, s.midspan * 1e3)).collect())
    }

    /// The case's maximum [m] under `study` and when it is reached [s].
    fn peak(&self, study: &Study) -> Result<(f64, f64)> {
        match self {
            Measure::Direct(c) => {
                let r = simulate_cycle(study, c, false)?;
                Ok((r.max_abs_midspan, r.time_of_max))
            }
            Measure::Envelope(c, pick) => {
                let env = simulate_envelope(study, c, &[])?;
                let p = match pick {
                    Pick::Order(j) => &env.worst_per_order[*j],
                    Pick::Study => &env.study,
                    Pick::Worst => &env.worst,
                };
                Ok((p.max, p.time))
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

/// The governing row `r` of the load sweep as a case to run again: the
/// study (with the rope's tension factor for a worst-rope row) and how to
/// measure the row, or why it cannot be run again.
fn sweep_measure(study: &Study, r: &crate::sweep::load::LoadRow) -> std::result::Result<(Study, Measure), String> {
    let rope = crate::sweep::deviation::is_rope(r);
    let label = r.order.trim_end_matches(crate::sweep::deviation::ROPE);
    let st = match (rope, r.tension_factor) {
        (true, Some(f)) => study
            .derived([crate::study::Revision::RopeTensionFactor(f)])
            .map_err(|e| e.to_string())?,
        _ => study.clone(),
    };
    let amplitude = r.amplitude_mm * 1e-3;
    let phase_of = |m: u32| study.orders.iter().find(|o| o.m == m).map_or(0.0, |o| o.phase);
    let ms = &study.sweep.orders;
    let at = |phases: &[f64]| -> Vec<Order> {
        ms.iter()
            .zip(phases)
            .map(|(&m, &phase)| Order { m, amplitude, phase })
            .collect()
    };
    let study_phases: Vec<f64> = ms.iter().map(|&m| phase_of(m)).collect();
    let case = |orders| Case {
        payload: r.load_kg,
        orders,
    };
    let unknown = || format!("the sweep row's order `{}` names no case to run", r.order);
    let measure = if let Some((_, k)) = label.split_once('#') {
        // A random-phase sample: its phases follow from (seed, load, k);
        // a worst-rope row was reached at another (equivalent) load, so its
        // phases are read from the row.
        let phases: Vec<f64> = if rope {
            r.phases_deg
                .split(';')
                .map(|p| p.trim().parse::<f64>().map(f64::to_radians))
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| unknown())?
        } else {
            let k: u32 = k.parse().map_err(|_| unknown())?;
            crate::sweep::phases::sample(study.sweep.phase_seed, r.load_kg, k, ms.len())
        };
        Measure::Direct(case(at(&phases)))
    } else if study.phase_criterion == PhaseCriterion::Worst {
        let pick = match label {
            "worst" => Pick::Worst,
            "all" => Pick::Study,
            m => Pick::Order(ms.iter().position(|&x| x.to_string() == m).ok_or_else(unknown)?),
        };
        Measure::Envelope(case(at(&study_phases)), pick)
    } else if label == "all" {
        Measure::Direct(case(at(&study_phases)))
    } else {
        let m: u32 = label.parse().map_err(|_| unknown())?;
        Measure::Direct(case(vec![Order {
            m,
            amplitude,
            phase: phase_of(m),
        }]))
    };
    Ok((st, measure))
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
    /// The governing criterion every verdict, search and chart of the run judges.
    pub criterion: Criterion,
    /// The case with the largest amplitude (None if no case ran).
    pub governing: Option<Governing>,
    /// Convergence check of the governing case (docs/model.md eq. (47); None if no case ran).
    pub convergence: Option<Check>,
    /// The case the convergence check ran: the smallest margin on the governing criterion.
    pub convergence_case: Option<ConvergenceCase>,
    /// The order-sensitivity table at the governing case's load
    /// (`excitation.sensitivity_orders`; None when 0 or no case ran), or
    /// why it could not be made.
    pub order_sensitivity: Option<std::result::Result<super::order_sensitivity::OrderSensitivity, String>>,
    /// The vertical rope at every analysis load, judged on its own.
    pub vertical: super::vertical::VerticalRope,
    /// The worst start angle of a measured runout at the governing case
    /// (None without `excitation.runout_trace`; the error of a scan that
    /// failed).
    pub start_angle: Option<std::result::Result<super::start_angle::StartAngleScan, String>>,
    /// The emergency stops of the largest analysis case at each analysis
    /// load (`[stops]`; empty without).
    pub stops_by_load: Vec<super::stops::StopScan>,
    /// The emergency stops at the governing case (`[stops]`; None without
    /// the section, or when no case ran).
    pub stops: Option<super::stops::StopScan>,
    /// The load sweep (None when the study does not ask for it: no `[sweep]`
    /// section, or [`crate::study::Revision::RunSweep`] off).
    pub sweep: Option<SweepAnalysis>,
    /// The wobble-tolerance specification on the governing criterion (None without a sweep, or
    /// when it could not be solved: `specification_error`).
    pub specification: Option<super::specification::Specification>,
    /// Why the tolerance specification could not be made.
    pub specification_error: Option<String>,
    /// The sources' remedies (`[[reference.remedy]]`) reproduced on their criterion and the governing one.
    pub remedies: Vec<super::remedy::RemedyResult>,
    /// The recommended change per searched threshold, the study's threshold on the governing
    /// criterion first (empty without design searches).
    pub recommendations: Vec<super::recommend::Recommendation>,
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

    // The largest analysis case at each load, for its emergency stops.
    let per_load: Vec<(String, f64, Measure)> = match &study.stops {
        None => Vec::new(),
        Some(_) => study
            .analysis_loads
            .iter()
            .filter_map(|&load| {
                rows.iter()
                    .enumerate()
                    .filter(|(_, r)| r.load_kg == load)
                    .filter_map(|(i, r)| r.summary.as_ref().map(|s| (i, s.max_abs_midspan_mm)))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(i, mm)| (rows[i].label(), mm, measures[i].clone()))
            })
            .collect(),
    };

    // 2. the governing case: its history and its convergence
    let governing = rows
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.summary.as_ref().map(|s| (i, s.max_abs_midspan_mm)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    let mut gov = None;
    if let Some(i) = governing {
        progress.note(&format!("governing analysis case {}: history", rows[i].label()));
        // The history at the case's phases (for a worst-phase case, the
        // phases that reach it).
        let history = simulate_cycle(study, &rows[i].direct_case(), true)?.history;
        gov = Some(Governing { index: i, history });
        laps.lap("governing history");
    }

    // 2b. the vertical rope, a criterion of its own, and 3. the load sweep,
    //     side by side: they share nothing, and the vertical rope's longest
    //     run (the coupled model, one integration) would leave a core idle.
    //     The sweep reports progress; the vertical rope runs silently.
    let (vertical, sweep) = if study.sweep_requested {
        progress.note("vertical rope at every analysis load, beside the load sweep");
        let (vertical, sweep) = rayon::join(
            || super::vertical::judge(study, &crate::progress::Silent),
            || sweep::run(study, options.journal, true, options.histories, progress),
        );
        let both = (vertical?, Some(sweep?));
        laps.lap("vertical rope beside the sweep, map and curves");
        both
    } else {
        progress.note("vertical rope at every analysis load");
        let vertical = super::vertical::judge(study, progress)?;
        laps.lap("vertical rope");
        (vertical, None)
    };

    // 4. the convergence check at the governing criterion's case: the
    //    sweep's governing row, else the governing analysis case.
    let from_sweep = sweep.as_ref().map(|s| match sweep::governing_row(study, &s.rows) {
        Some(r) => sweep_measure(study, r).map(|(st, m)| {
            (
                ConvergenceCase {
                    case: format!("load sweep: {}", sweep::row_case(r)),
                    source: "sweep".into(),
                    max_mm: r.max_abs_midspan_mm.unwrap_or(f64::NAN),
                    note: None,
                },
                st,
                m,
            )
        }),
        None => Err("no judged row of the load sweep has a result".into()),
    });
    let target = match from_sweep {
        Some(Ok(t)) => Some(t),
        // Without a sweep, or when its governing row cannot be run again:
        // the largest analysis case, saying why.
        other => governing.map(|i| {
            (
                ConvergenceCase {
                    case: rows[i].label(),
                    source: "analysis_cases".into(),
                    max_mm: rows[i].summary.as_ref().map_or(f64::NAN, |s| s.max_abs_midspan_mm),
                    note: other
                        .and_then(|r| r.err())
                        .map(|why| format!("the largest analysis case, not the sweep's governing row: {why}")),
                },
                study.clone(),
                measures.into_iter().nth(i).unwrap_or_else(|| unreachable!()),
            )
        }),
    };
    let mut stops_by_load = Vec::new();
    let (mut conv, mut conv_case) = (None, None);
    let mut sensitivity_at = None;
    let mut stops = None;
    let mut start_angle = None;
    if let Some((case, st, measure)) = target {
        progress.note(&format!("convergence check at the governing case {}", case.case));
        conv = Some(convergence::catenary(&st, &|s: &Study| measure.max(s), progress)?);
        laps.lap("convergence check");
        // 4a. emergency stops at the same case: the brake anywhere in the shaft.
        if let Some(spec) = &study.stops {
            progress.note(&format!(
                "emergency stops: the brake at {} positions over the shaft, case {}",
                spec.positions, case.case
            ));
            let peak = |s: &Study| measure.peak(s);
            let mut scan = super::stops::scan(
                &st,
                spec,
                &case.case,
                measure.payload(),
                conv.as_ref().map_or(case.max_mm, |c| c.base.max_mm) * 1e-3,
                &peak,
            );
            // ... and at every analysis load, its largest case.
            // (the governing case itself is not scanned twice)
            for (label, max_mm, m) in per_load.iter().filter(|(label, ..)| *label != case.case) {
                let peak = |s: &Study| m.peak(s);
                stops_by_load.push(super::stops::scan(
                    study,
                    spec,
                    label,
                    m.payload(),
                    max_mm * 1e-3,
                    &peak,
                ));
            }
            // The worst stop's own convergence check (the brake is a step in
            // the acceleration, which the normal cycle's check does not see),
            // in the scan that holds the worst of all.
            let top = |s: &super::stops::StopScan| s.worst().and_then(|r| r.max_mm).unwrap_or(f64::NEG_INFINITY);
            let worst_load = (0..stops_by_load.len())
                .max_by(|&a, &b| top(&stops_by_load[a]).total_cmp(&top(&stops_by_load[b])))
                .filter(|&k| top(&stops_by_load[k]) > top(&scan));
            let judge = |sc: &mut super::stops::StopScan, st: &Study, m: &Measure| {
                sc.judge_worst(
                    st,
                    &|w: &Study| convergence::catenary(w, &|s: &Study| m.max(s), &crate::progress::Silent),
                    &|w: &Study| m.history(w).map(|h| ("catenary midspan".to_string(), h)),
                )
            };
            match worst_load {
                Some(k) => {
                    let m = per_load
                        .iter()
                        .find(|(label, ..)| *label == stops_by_load[k].case)
                        .map(|p| &p.2);
                    if let Some(m) = m {
                        judge(&mut stops_by_load[k], study, m);
                    }
                }
                None => judge(&mut scan, &st, &measure),
            }
            stops = Some(scan);
            laps.lap("emergency stops");
        }
        if study.runout.is_some() {
            progress.note(&format!("start angle of the measured runout, case {}", case.case));
            start_angle = Some(super::start_angle::scan(&st, &case.case, measure.payload()).map_err(|e| e.to_string()));
            laps.lap("start angle of the measured runout");
        }
        sensitivity_at = Some((st, measure.payload(), case.case.clone()));
        conv_case = Some(case);
    }

    // The wobble tolerance on the governing criterion (a failed solve is
    // reported, not fatal), beside 4b. the order-sensitivity table at the
    // convergence case's load and rope (one integration per mode count,
    // which would leave a core idle; a failed table is reported too).
    let specify = || match &sweep {
        Some(s) => match super::specification::specify(study, s, progress) {
            Ok(t) => (Some(t), None),
            Err(e) => (None, Some(e.to_string())),
        },
        None => (None, None),
    };
    let sensitivity_at = sensitivity_at.filter(|_| study.sensitivity_orders > 0);
    if sensitivity_at.is_some() {
        progress.note(&format!(
            "order sensitivity: orders 1…{}, beside the tolerance specification",
            study.sensitivity_orders
        ));
    }
    let table = || {
        sensitivity_at.map(|(st, payload, case)| {
            super::order_sensitivity::friction(
                &st,
                payload,
                study.sensitivity_orders,
                &format!("the convergence case: {case}"),
            )
            .map_err(|e| e.to_string())
        })
    };
    let ((specification, specification_error), sensitivity) = rayon::join(specify, table);
    match (sweep.is_some(), sensitivity.is_some()) {
        (true, true) => laps.lap("tolerance specification beside the order sensitivity"),
        (true, false) => laps.lap("tolerance specification"),
        (false, true) => laps.lap("order sensitivity"),
        (false, false) => {}
    }

    // The sources' own remedies, reproduced beside the recommendation.
    let remedies = super::remedy::reproduce(study, sweep.as_ref().and_then(|s| s.verdict.value))?;
    if !remedies.is_empty() {
        laps.lap("sources' remedies");
    }

    // 5. the design searches
    let design = if study.design_requested {
        let d = design::from_study(study, progress)?;
        laps.lap("design searches");
        Some(d)
    } else {
        None
    };

    // 6. verdicts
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
    let criterion = Criterion::of(study);
    let title = if sweep.is_some() {
        // The sweep judges the whole operating range: this row is a
        // sample of it, labelled so it is not read as the study's answer.
        format!(
            "analysis loads only (the load sweep is the governing criterion): catenary midspan amplitude ≤ {} mm ({}{})",
            crate::output::num(criterion.threshold_mm),
            labels::phases_text(study),
            labels::rope_text(study, false)
        )
    } else {
        format!("governing criterion: {}", criterion.title())
    };
    let mut verdicts = vec![verdict::amplitude(
        "amplitude",
        title,
        study.amplitude_threshold,
        &judged,
    )];
    if let Some(s) = &sweep {
        verdicts.push(s.verdict.clone());
    }
    verdicts.push(super::vertical::verdict(study, &vertical));
    // The catenary's check is the verdict's base: without it the verdict is
    // not checked, whatever the vertical rope's says.
    let checks: Vec<Check> = match &conv {
        Some(c) => std::iter::once(c)
            .chain(vertical.convergence.as_ref().ok())
            .cloned()
            .collect(),
        None => Vec::new(),
    };
    let mut converged = convergence::verdict(&checks, study.convergence_limit);
    if let Some(c) = &conv_case {
        converged.detail = format!(
            "{} (catenary at the governing case, {}; {})",
            converged.detail,
            c.case,
            match (&vertical.convergence, vertical.governing_load_kg) {
                (Ok(_), Some(load)) => format!(
                    "vertical rope at its governing analysis load, {} kg",
                    crate::output::num(load)
                ),
                (Err(why), _) => format!("the vertical rope's check could not be made: {why}"),
                (Ok(_), None) => "the vertical rope has no governing load".into(),
            }
        );
        if let Err(why) = &vertical.convergence {
            // a check the study asks for that did not run is not a pass
            if converged.status == super::verdict::Status::Pass {
                converged.status = super::verdict::Status::Unchecked;
                converged.reason = Some(format!(
                    "the vertical rope's convergence check could not be made: {why}"
                ));
            }
        }
    }
    verdicts.push(converged);
    if let Some(spec) = &study.stops {
        verdicts.extend(super::stops::verdicts(study, spec, stops.as_ref(), &stops_by_load));
    }
    verdicts.extend(super::tension_verdicts(study, &tension.baseline));
    laps.lap("verdicts");
    Ok(FrictionRun {
        study: StudyInfo::of(study),
        derived: derived::derive(study),
        cases: rows,
        criterion,
        governing: gov,
        convergence: conv,
        convergence_case: conv_case,
        order_sensitivity: sensitivity,
        vertical,
        stops,
        stops_by_load,
        start_angle,
        sweep,
        specification,
        specification_error,
        remedies,
        recommendations: design
            .as_ref()
            .map(super::recommend::recommendations)
            .unwrap_or_default(),
        design,
        tension,
        verdicts,
        steps: laps.steps,
    })
}
