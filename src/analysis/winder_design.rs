//! The drum-winder design (docs/model.md §12, eqs. (58)–(60)): the cheapest
//! change of head-sheave position, maximum speed and wobble tolerance that
//! keeps both spans, in both directions, under the threshold with all
//! orders together at the phases of `criteria.phases` (the worst, by the
//! span envelope, or the study's), the rope-tension criteria and the fleet
//! angle as constraints.
//!
//! **Structure used.** The spans are transverse-only (the study must have
//! `vertical.longitudinal_modes = 0`), so a response is linear in the wobble:
//! each span and direction is run once per geometry and speed at 1 mm on
//! the largest order (the others in proportion) and scaled by B. The
//! vertical rope does not depend on the catenary: it sees the sheave height
//! (raising the sheave by ΔH lengthens it by ΔH) and the speed, not the
//! horizontal distance, so a move of the sheave away from the drum re-runs
//! only the catenary. With the tolerance a variable, it
//! is not searched: at each position and speed the loosest tolerance up to
//! the study's that keeps the worst case under the threshold follows from
//! the linearity, B = min(B₀, Y_thr / Y₁), Y₁ the worst case per mm.
//!
//! Runs are shared between all evaluations and searches (one memo); the
//! runs an evaluation (or the contour grid) needs are made together in one
//! parallel batch.

use super::design::DesignResult;
use crate::error::{Error, Result};
use crate::model::tension::Direction;
use crate::optimize::design::{self as dz, Design, Evaluation, Space, SpanMaximum, Variable};
use crate::progress::Progress;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, simulate_span};
use crate::study::{CostWeights, Revision, Study};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::Mutex;

/// One span run: what its maximum depends on among what a design changes.
/// A [`Criterion`] serves the designs of one study, so what no design
/// changes (payload, masses, phases, travel, accelerations) is left out.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct Key {
    span: SpanKind,
    direction: Direction,
    speed: u64,
    /// Initial and minimum vertical rope length bits (the sheave height);
    /// the catenary's tension follows the vertical rope's.
    vertical: [u64; 2],
    /// Catenary length and slope bits (0 for the vertical rope).
    catenary: [u64; 2],
    /// Order amplitudes relative to the largest.
    shape: Vec<u64>,
    /// The loads the governing criterion judges and the conveyance mass (bits).
    loads: Vec<u64>,
}

/// The criterion of the drum-winder design with its memo of span runs.
pub struct Criterion {
    memo: Mutex<HashMap<Key, std::result::Result<f64, String>>>,
}

impl Default for Criterion {
    fn default() -> Self {
        Self::new()
    }
}

/// The largest order amplitude of a study [m].
fn top_amplitude(s: &Study) -> f64 {
    s.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max)
}

fn key(s: &Study, span: SpanKind, direction: Direction) -> Key {
    let top = top_amplitude(s);
    Key {
        span,
        direction,
        speed: s.profile.max_speed().to_bits(),
        vertical: [s.ropes.vertical_length0.to_bits(), s.vertical.minimum_length.to_bits()],
        catenary: match span {
            SpanKind::Catenary => [s.catenary_length.to_bits(), s.catenary_angle.to_bits()],
            SpanKind::Vertical => [0, 0],
        },
        shape: s.orders.iter().map(|o| (o.amplitude / top).to_bits()).collect(),
        loads: super::span_loads::governing_loads(s)
            .iter()
            .chain([&s.ropes.conveyance_mass])
            .map(|l| l.to_bits())
            .collect(),
    }
}

/// Maximum |w(l/2)| [mm] per mm of the largest amplitude over the loads
/// the governing criterion judges (the load sweep's inside the operating
/// range, else the analysis loads): one cycle of `span` in
/// `direction` per load, all orders together at their worst phases under
/// the worst-phase criterion (one integration of the 2M forcing columns),
/// else at the study's phases.
fn run_one(s: &Study, span: SpanKind, direction: Direction) -> Result<f64> {
    let own = s.in_direction(direction);
    let unit = own.derived([Revision::ScaleAmplitudes(1e-3 / top_amplitude(&own))])?;
    let at = |payload: f64| {
        let case = Case {
            payload,
            orders: unit.active_orders(),
        };
        match unit.phase_criterion {
            crate::study::PhaseCriterion::Worst => {
                crate::solve::span_envelope::simulate_span_envelope(&unit, &case, span, None).map(|e| e.worst.max)
            }
            crate::study::PhaseCriterion::Study => {
                simulate_span(&unit, &case, span, None, false).map(|r| r.max_abs_midspan)
            }
        }
    };
    let max = super::span_loads::governing_loads(&unit)
        .iter()
        .try_fold(0.0_f64, |top, &l| at(l).map(|m| top.max(m)));
    max.map(|m| m * 1e3).map_err(|e| match e {
        Error::Simulation { time_s, reason } => Error::Simulation {
            time_s,
            reason: format!("{} {}: {reason}", span.name(), direction.name()),
        },
        other => other,
    })
}

impl Criterion {
    /// A criterion with an empty memo.
    pub fn new() -> Self {
        Criterion {
            memo: Mutex::new(HashMap::new()),
        }
    }

    /// Distinct span runs made so far (two designs evaluated at once can
    /// both make a run they share; it counts once).
    pub fn runs(&self) -> usize {
        self.memo.lock().map(|m| m.len()).unwrap_or(0)
    }

    /// Make, in one parallel batch, every span run the studies need that
    /// is not yet in the memo.
    pub fn prepare(&self, studies: &[Study]) {
        let mut todo: Vec<(Key, &Study, SpanKind, Direction)> = Vec::new();
        {
            let Ok(memo) = self.memo.lock() else { return };
            let mut queued = std::collections::HashSet::new();
            for s in studies {
                for span in SpanKind::ALL {
                    for d in Direction::ALL {
                        let k = key(s, span, d);
                        if !memo.contains_key(&k) && queued.insert(k.clone()) {
                            todo.push((k, s, span, d));
                        }
                    }
                }
            }
        }
        let done: Vec<(Key, std::result::Result<f64, String>)> = todo
            .into_par_iter()
            .map(|(k, s, span, d)| (k, run_one(s, span, d).map_err(|e| e.to_string())))
            .collect();
        if let Ok(mut memo) = self.memo.lock() {
            memo.extend(done);
        }
    }

    /// The maximum of every span and direction [mm] of a study (runs made
    /// as needed), and the worst of them.
    pub fn maxima(&self, s: &Study) -> Result<(f64, Vec<SpanMaximum>)> {
        self.prepare(std::slice::from_ref(s));
        let b = top_amplitude(s) * 1e3;
        let memo = self.memo.lock().map_err(|_| Error::Simulation {
            time_s: None,
            reason: "the run memo was poisoned by a panic".into(),
        })?;
        let mut spans = Vec::new();
        for span in SpanKind::ALL {
            for d in Direction::ALL {
                let per_mm = memo
                    .get(&key(s, span, d))
                    .cloned()
                    .unwrap_or_else(|| Err("not run".into()))
                    .map_err(|reason| Error::Simulation { time_s: None, reason })?;
                if !(per_mm.is_finite() && b.is_finite()) {
                    return Err(Error::Simulation {
                        time_s: None,
                        reason: format!(
                            "{} {}: the maximum is not a finite number (B = {b} mm)",
                            span.name(),
                            d.name()
                        ),
                    });
                }
                spans.push(SpanMaximum {
                    span,
                    direction: d,
                    max_mm: per_mm * b,
                });
            }
        }
        let worst = spans.iter().map(|m| m.max_mm).fold(0.0, f64::max);
        Ok((worst, spans))
    }
}

/// The design scales each run with the wobble amplitude: only the
/// transverse-only (linear) model allows that.
pub fn check_linear(study: &Study) -> Result<()> {
    if study.vertical.longitudinal_modes > 0 {
        return Err(Error::Invalid {
            path: study.source.clone(),
            field: "vertical.longitudinal_modes".into(),
            value: study.vertical.longitudinal_modes.to_string(),
            allowed: "0 for the drum-winder design: it scales the response with the wobble amplitude, which holds for the transverse-only (linear) model only".into(),
        });
    }
    Ok(())
}

/// One search of the drum-winder design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WinderSearch {
    /// The fixed equal wobble amplitude B of this search [mm] (None: the
    /// tolerance is a variable).
    pub wobble_amplitude_mm: Option<f64>,
    /// The design at the study's geometry and speed.
    pub baseline: Evaluation,
    /// Which spans exceed the threshold at the baseline, and which
    /// variables can act on them.
    pub levers: String,
    /// The search: the grid refined to the stated resolution (`super::design_search`).
    pub result: DesignResult,
    /// The chosen design checked again at its neighbours.
    pub neighbourhood: Option<Neighbourhood>,
}

/// The chosen design checked at v_max (1 ± p) and with the head sheave
/// moved by ± δ in H and in D: the amplitude of an undamped span can jump
/// across a resonance band within a small change, so a design that passes
/// only at its own point is not one to build.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Neighbourhood {
    /// p [%].
    pub speed_percent: f64,
    /// δ [m].
    pub position_m: f64,
    /// The neighbours as evaluated.
    pub points: Vec<Evaluation>,
    /// The largest worst case among them [mm] (None if one could not run).
    pub worst_mm: Option<f64>,
    /// The neighbour that reaches it, in words.
    pub worst_at: Option<String>,
    /// Every neighbour keeps the amplitude under the threshold (the
    /// tension and fleet-angle constraints change smoothly and are not
    /// judged here).
    pub holds: bool,
}

/// The neighbours of a design: speed × (1 ± p), and H ± δ and D ± δ when
/// the design has a sheave position.
fn neighbours(d: &Design, p: f64, delta: f64) -> Vec<Design> {
    let mut out = Vec::new();
    if p > 0.0 {
        for f in [1.0 - p, 1.0 + p] {
            let mut n = *d;
            Variable::MaxSpeed.set(&mut n, d.max_speed_m_per_s * f);
            out.push(n);
        }
    }
    if delta > 0.0 {
        for v in [Variable::SheaveHeight, Variable::SheaveDistance] {
            let x = v.get(d);
            if x.is_finite() {
                for s in [-delta, delta] {
                    let mut n = *d;
                    v.set(&mut n, x + s);
                    out.push(n);
                }
            }
        }
    }
    out
}

/// What the drum-winder design produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WinderDesign {
    /// Amplitude threshold Y_thr [mm] (the study's criterion).
    pub threshold_mm: f64,
    /// The free design variables with their bounds, and the baseline design.
    pub space: Space,
    /// Cost weights (docs/model.md eq. (60)).
    pub cost: CostWeights,
    /// Each span and direction at the current design, per mm of wobble on
    /// the largest order [mm/mm].
    pub current_per_mm: Vec<SpanMaximum>,
    /// The largest equal tolerance that keeps both spans under the
    /// threshold at the current design [mm] (Y_thr / the worst per mm).
    pub admissible_tolerance_mm: Option<f64>,
    /// One search per `design.wobble_amplitudes_mm`, or one with the tolerance a variable or at
    /// the study's amplitudes.
    pub searches: Vec<WinderSearch>,
    /// Which wobble phases the amplitude constraint judges (`criteria.phases`).
    pub phases: crate::study::PhaseCriterion,
    /// Distinct span runs made.
    pub span_runs: usize,
    /// Wall time of the design searches [s].
    pub wall_s: f64,
}

impl WinderDesign {
    /// No search ended infeasible.
    pub fn passes(&self) -> bool {
        self.searches
            .iter()
            .all(|s| s.result.status != dz::DesignStatus::InfeasibleWithinBounds)
    }
}

/// The variables that act on a span: the vertical rope sees the sheave
/// height (its length) but not the sheave's distance from the drum
/// (docs/model.md §12).
pub fn acts_on(v: Variable, span: SpanKind) -> bool {
    match v {
        Variable::SheaveDistance | Variable::CatenaryLength => span == SpanKind::Catenary,
        Variable::SheaveHeight | Variable::MaxSpeed | Variable::Tolerance => true,
        Variable::AddedPreload => false,
    }
}

/// "the vertical rope exceeds …: only the speed or the tolerance can act on it".
fn levers_text(space: &Space, e: &Evaluation, threshold_mm: f64) -> String {
    let over: Vec<SpanKind> = SpanKind::ALL
        .into_iter()
        .filter(|&span| e.spans.iter().any(|m| m.span == span && m.max_mm > threshold_mm))
        .collect();
    if e.spans.is_empty() {
        return "the current design could not be evaluated".into();
    }
    if over.is_empty() {
        return format!(
            "both spans stay under {} mm at the current design",
            crate::output::num(threshold_mm)
        );
    }
    let names = |span: SpanKind| -> String {
        let free: Vec<&str> = space
            .variables
            .iter()
            .filter(|(v, _)| acts_on(*v, span))
            .map(|(v, _)| v.short_name())
            .collect();
        match free.len() {
            0 => "none of the design's variables acts on it".into(),
            1 => format!("only the {} can act on it", free[0]),
            _ => format!(
                "the {} and the {} can act on it",
                free[..free.len() - 1].join(", the "),
                free[free.len() - 1]
            ),
        }
    };
    over.iter()
        .map(|&span| {
            let worst = e
                .spans
                .iter()
                .filter(|m| m.span == span)
                .map(|m| m.max_mm)
                .fold(0.0, f64::max);
            let what = match span {
                SpanKind::Catenary => "the catenary",
                SpanKind::Vertical => "the vertical rope (it does not see the sheave's distance from the drum)",
            };
            format!(
                "{what} exceeds {} mm ({worst:.2} mm): {}",
                crate::output::num(threshold_mm),
                names(span)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The study with every order's amplitude set to `b` [m].
fn at_equal_amplitude(s: &Study, b: f64) -> Result<Study> {
    s.derived([Revision::EqualAmplitudesM(b)])
}

/// Evaluate a design against `threshold_mm`; with the tolerance a variable
/// (`bounds_mm`), the design's tolerance is replaced by the loosest one up
/// to the baseline's that the linearity admits, clamped to the bounds.
fn evaluate(
    study: &Study,
    criterion: &Criterion,
    weights: &CostWeights,
    base: &Design,
    threshold_mm: f64,
    tolerance_bounds_mm: Option<(f64, f64)>,
    d: Design,
) -> Evaluation {
    let parts = |s: &Study| criterion.maxima(s);
    let mut d = d;
    if let (Some((lo, hi)), Some(b0)) = (tolerance_bounds_mm, base.tolerance_mm)
        && let Ok((worst, _)) = dz::apply(study, &d).and_then(|s| criterion.maxima(&s))
    {
        let per_mm = worst / d.tolerance_mm.unwrap_or(b0);
        // A hair under Y_thr / Y₁, so that rescaling cannot round it over.
        let b = if per_mm > 0.0 {
            threshold_mm / per_mm * (1.0 - 1e-12)
        } else {
            hi
        };
        d.tolerance_mm = Some(b.min(b0).min(hi).max(lo));
    }
    dz::evaluate_parts(study, weights, base, threshold_mm, &parts, d)
}

/// The drum-winder design searches of a study: one per
/// `design.wobble_amplitudes_mm` (the tolerance fixed), or one with the
/// tolerance a variable, or one at the study's amplitudes.
pub fn searches(study: &Study, progress: &dyn Progress) -> Result<WinderDesign> {
    check_linear(study)?;
    let started = std::time::Instant::now();
    let spec = &study.design;
    let thr = study.amplitude_threshold * 1e3;
    let criterion = Criterion::new();
    let space = Space::from_study(study);
    // 1. The current design per mm.
    progress.note("drum-winder design: the current design");
    let current = criterion.maxima(study).ok().map(|(w, spans)| {
        let b = top_amplitude(study) * 1e3;
        (
            w / b,
            spans
                .into_iter()
                .map(|m| SpanMaximum {
                    max_mm: m.max_mm / b,
                    ..m
                })
                .collect::<Vec<_>>(),
        )
    });
    let amplitudes: Vec<Option<f64>> = if spec.wobble_amplitudes.is_empty() {
        vec![None]
    } else {
        spec.wobble_amplitudes.iter().map(|&b| Some(b)).collect()
    };
    let tolerance_bounds = spec
        .tolerance_variable
        .then_some((spec.tolerance_range.0 * 1e3, spec.tolerance_range.1 * 1e3));
    progress.start(
        (amplitudes.len() * spec.max_evaluations) as u64,
        "drum-winder design evaluations",
    );
    let mut out = Vec::new();
    for b in amplitudes {
        let s = match b {
            Some(b) => at_equal_amplitude(study, b)?,
            None => study.clone(),
        };
        let search_started = std::time::Instant::now();
        let mut sp = Space::from_study(&s);
        // The tolerance follows from the linearity, not from the search.
        sp.variables.retain(|(v, _)| *v != Variable::Tolerance);
        let eval = |d: Design| evaluate(&s, &criterion, &spec.cost, &sp.baseline, thr, tolerance_bounds, d);
        let baseline = eval(sp.baseline);
        let counted = |d: Design| {
            let e = eval(d);
            progress.advance();
            e
        };
        let mut result = super::design_search::design_run(&sp, spec, thr, &[], &counted);
        // The baseline's runs belong to this search's time.
        result.wall_s = search_started.elapsed().as_secs_f64();
        let designs = result.best.as_ref().map_or(Vec::new(), |b| {
            neighbours(&b.design, spec.check_speed_fraction, spec.check_position)
        });
        let neighbourhood = (!designs.is_empty()).then(|| {
            let studies: Vec<Study> = designs.iter().filter_map(|d| dz::apply(&s, d).ok()).collect();
            criterion.prepare(&studies);
            // At the chosen tolerance: the neighbours do not re-choose it.
            let points: Vec<Evaluation> = designs
                .into_iter()
                .map(|d| evaluate(&s, &criterion, &spec.cost, &sp.baseline, thr, None, d))
                .collect();
            let worst = points.iter().max_by(|a, b| {
                a.worst_mm
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.worst_mm.unwrap_or(f64::INFINITY))
            });
            Neighbourhood {
                speed_percent: spec.check_speed_fraction * 100.0,
                position_m: spec.check_position,
                worst_mm: if points.iter().all(|e| e.worst_mm.is_some()) {
                    worst.and_then(|e| e.worst_mm)
                } else {
                    None
                },
                worst_at: worst.map(|e| design_text(&e.design)),
                holds: points.iter().all(|e| e.worst_mm.is_some_and(|w| w <= thr)),
                points,
            }
        });
        out.push(WinderSearch {
            wobble_amplitude_mm: b.map(|b| b * 1e3),
            levers: levers_text(&Space::from_study(&s), &baseline, thr),
            baseline,
            result,
            neighbourhood,
        });
    }
    progress.finish();
    let (admissible, per_mm) = match current {
        Some((w, spans)) => ((w > 0.0).then(|| thr / w), spans),
        None => (None, Vec::new()),
    };
    Ok(WinderDesign {
        threshold_mm: thr,
        space,
        cost: spec.cost.clone(),
        current_per_mm: per_mm,
        admissible_tolerance_mm: admissible,
        searches: out,
        phases: study.phase_criterion,
        span_runs: criterion.runs(),
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// One drum-winder design evaluated for an external driver (`hoist
/// evaluate`): both spans and directions against `threshold_mm`, with the
/// tension criteria and the fleet angle as constraints and the cost of
/// docs/model.md eq. (60).
pub fn evaluate_design(study: &Study, threshold_mm: f64, design: Design) -> Evaluation {
    let criterion = Criterion::new();
    let base = Space::from_study(study).baseline;
    evaluate(study, &criterion, &study.design.cost, &base, threshold_mm, None, design)
}

/// A design in words: "sheave H = 56.57 m, D = 60.00 m (l_c = 82.46 m at
/// 43.3°), v_max = 14.00 m/s, B = 6.00 mm per order".
pub fn design_text(d: &Design) -> String {
    let mut parts = Vec::new();
    if let (Some(h), Some(x), Some(th)) = (d.sheave_height_m, d.sheave_distance_m, d.catenary_angle_deg) {
        parts.push(format!(
            "sheave H = {h:.2} m, D = {x:.2} m (l_c = {:.2} m at {th:.1}°)",
            d.catenary_length_m
        ));
    }
    parts.push(format!("v_max = {:.2} m/s", d.max_speed_m_per_s));
    if let Some(b) = d.tolerance_mm {
        parts.push(format!("B = {} mm per order", crate::output::floor_text(b, 2)));
    }
    parts.join(", ")
}

/// The verdicts of the drum-winder design: one per search.
pub fn verdicts(w: &WinderDesign) -> Vec<super::Verdict> {
    use super::verdict::{Status, Verdict};
    use crate::optimize::design::DesignStatus;
    let t = crate::output::num(w.threshold_mm);
    w.searches
        .iter()
        .map(|s| {
            let r = &s.result;
            let holds = s.neighbourhood.as_ref().is_none_or(|n| n.holds);
            let found = r.status != DesignStatus::InfeasibleWithinBounds;
            let ok = found && holds;
            let near = match &s.neighbourhood {
                Some(n) if !n.holds => format!(
                    "; but not at its neighbours (speed ± {} %, sheave ± {} m): {} reaches {}",
                    crate::output::num(n.speed_percent),
                    crate::output::num(n.position_m),
                    n.worst_at.as_deref().unwrap_or("a neighbour"),
                    n.worst_mm
                        .map_or("a value that could not be computed".into(), |w| format!("{w:.2} mm"))
                ),
                Some(n) => format!(
                    "; holds at its neighbours (speed ± {} %, sheave ± {} m; worst {:.2} mm)",
                    crate::output::num(n.speed_percent),
                    crate::output::num(n.position_m),
                    n.worst_mm.unwrap_or(f64::NAN)
                ),
                None => String::new(),
            };
            let at = s.wobble_amplitude_mm.map_or(String::new(), |b| {
                format!(" at B = {} mm per order", crate::output::num(b))
            });
            Verdict {
                criterion: "design_search".into(),
                title: format!("a design within the bounds keeps both spans ≤ {t} mm{at}"),
                status: if ok { Status::Pass } else { Status::Fail },
                detail: match (&r.best, r.status) {
                    (Some(b), DesignStatus::AlreadyFeasible) => format!(
                        "no change needed: worst {:.2} mm at the current design",
                        b.worst_mm.unwrap_or(f64::NAN)
                    ),
                    (Some(b), st) => format!(
                        "{} (cost {:.2}, worst {:.2} mm; {}, {})",
                        design_text(&b.design),
                        b.cost,
                        b.worst_mm.unwrap_or(f64::NAN),
                        super::status_text(&st),
                        super::evaluations_text(r)
                    ),
                    (None, st) => format!(
                        "{}, {}; {}",
                        super::status_text(&st),
                        super::evaluations_text(r),
                        s.levers
                    ),
                } + &near,
                reason: if !found {
                    r.binding_constraint.clone()
                } else if !holds {
                    Some("the chosen design passes at its own point only: a neighbour exceeds the threshold".into())
                } else {
                    None
                },
                value: r.best.as_ref().map(|b| b.cost),
                limit: None,
                unit: String::new(),
            }
        })
        .collect()
}

/// Per search, the answer in words for the report's summary: "no change",
/// the chosen design, or none within the bounds (with why).
pub fn recommendation(s: &WinderSearch) -> String {
    use crate::optimize::design::DesignStatus;
    let at = s.wobble_amplitude_mm.map_or("the study's amplitudes".to_string(), |b| {
        format!("B = {} mm", crate::output::num(b))
    });
    let holds = s.neighbourhood.as_ref().is_none_or(|n| n.holds);
    match (&s.result.best, s.result.status) {
        (Some(_), DesignStatus::AlreadyFeasible) if holds => format!("{at}: no change needed"),
        (Some(_), DesignStatus::AlreadyFeasible) => format!(
            "{at}: the current design passes, but not at all its neighbours (worst {})",
            s.neighbourhood
                .as_ref()
                .and_then(|n| n.worst_mm)
                .map_or("–".into(), |w| format!("{w:.2} mm"))
        ),
        (Some(b), _) if holds => format!("{at}: {} (cost {:.2})", design_text(&b.design), b.cost),
        (Some(b), _) => format!(
            "{at}: no design found that holds at its neighbours; the cheapest evaluated pass ({}) reaches {} at a neighbour",
            design_text(&b.design),
            s.neighbourhood
                .as_ref()
                .and_then(|n| n.worst_mm)
                .map_or("–".into(), |w| format!("{w:.2} mm"))
        ),
        (None, DesignStatus::EvaluationLimit) => format!(
            "{at}: none of the {} designs evaluated passes, and the evaluation budget (`design.max_evaluations`) ran out before the closest ({}) was resolved",
            s.result.evaluations,
            s.result
                .binding_constraint
                .as_deref()
                .unwrap_or("no design could be evaluated")
        ),
        (None, _) => format!(
            "{at}: none of the {} designs evaluated within the bounds passes (closest: {}{}, refined to {}; a passing region narrower than the grid's spacing can be missed)",
            s.result.evaluations,
            s.result
                .binding_constraint
                .as_deref()
                .unwrap_or("no design could be evaluated"),
            s.result
                .nearest()
                .map(|e| format!(", at {}", design_text(&e.design)))
                .unwrap_or_default(),
            super::design_search::resolution_text(&s.result.resolution)
        ),
    }
}

/// The verdicts of one evaluated drum-winder design (`hoist evaluate`): its
/// amplitude criterion against `threshold_mm`, its rope-tension criteria,
/// then the fleet angle when the study gives a drum rope width.
pub fn evaluation_verdicts(study: &Study, threshold_mm: f64, e: &Evaluation) -> Vec<super::Verdict> {
    use super::verdict::{Status, Verdict};
    let at = e
        .spans
        .iter()
        .max_by(|a, b| a.max_mm.total_cmp(&b.max_mm))
        .map_or(String::new(), |m| format!(", {} {}", m.span.name(), m.direction.name()));
    let v = super::design::evaluated_amplitude(
        format!(
            "worst of both spans and directions ≤ {} mm (all orders together, {})",
            crate::output::num(threshold_mm),
            super::labels::phases_text(study)
        ),
        threshold_mm,
        e,
        &at,
    );
    let mut out = vec![v];
    if let Some(t) = &e.tension {
        out.extend(super::tension_verdicts(study, t));
    }
    out.push(match &e.fleet_angle {
        Some(c) => Verdict {
            criterion: "fleet_angle".into(),
            title: format!("fleet angle ≤ {:.2}°", c.limit),
            status: if c.passes { Status::Pass } else { Status::Fail },
            detail: format!("{:.3}° ({})", c.value, c.description),
            reason: None,
            value: Some(c.value),
            limit: Some(c.limit),
            unit: "°".into(),
        },
        None => Verdict {
            criterion: "fleet_angle".into(),
            title: "fleet angle".into(),
            status: Status::NotChecked,
            detail: String::new(),
            reason: Some("no `hoist.drum_rope_width_m`".into()),
            value: None,
            limit: None,
            unit: "°".into(),
        },
    });
    out
}
