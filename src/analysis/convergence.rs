//! Numerical convergence, one rule for both hoist kinds (docs/model.md
//! eq. (47)): the governing case run again with twice the modes and with a
//! tenth of the integrator tolerance (the accelerating stages time-stepped,
//! docs/model.md eq. (33e)); each change at most the study's limit
//! (`criteria.convergence_limit_percent`, default 1 %). A judged vertical
//! rope is also run over a mode ladder (N/8, N/4, N/2, N, 2N), whose trend
//! must have settled at the study's N.

use super::verdict::{Status, Verdict};
use crate::error::Result;
use crate::model::tension::Direction;
use crate::solve::Case;
use crate::solve::span_cycle::{SpanKind, simulate_span};
use crate::study::{Revision, Study};
use rayon::prelude::*;

/// One run of the ladder.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Rung {
    /// Sine modes N.
    pub modes: usize,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Maximum midpoint amplitude [mm].
    pub max_mm: f64,
}

/// The convergence of one span (and direction) of the governing case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Check {
    /// "catenary" or "vertical".
    pub span: String,
    /// The direction of the run (drum winders run both).
    pub direction: Direction,
    /// The study's N and rtol.
    pub base: Rung,
    /// 2N.
    pub double_modes: Rung,
    /// rtol/10 (floored at 1e-13).
    pub tight_rtol: Rung,
    /// Every run of this span and direction at the study's rtol, by N.
    pub ladder: Vec<Rung>,
    /// |Y_N − Y_2N| / |Y_2N|.
    pub modes_change: f64,
    /// |Y_rtol − Y_rtol/10| / |Y_rtol/10|.
    pub rtol_change: f64,
    /// For a ladder: the change to N from the largest rung at most N/2 (else
    /// the largest below N), if there is one.
    pub previous_change: Option<f64>,
    /// For a ladder: the change from N to 2N is no larger than the change
    /// from the rung below N to N (or below a tenth of the limit); None
    /// without a ladder.
    pub trend_settled: Option<bool>,
    /// The limit ε as a fraction.
    pub limit: f64,
    /// Both changes are at most `limit` and the ladder's trend, if any, has settled (eq. (47)).
    pub passes: bool,
}

/// |a − b| / |b|.
pub fn change(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// The tightened tolerance of the check: rtol/10, at least 1e-13.
pub fn tight(rtol: f64) -> f64 {
    (rtol / 10.0).max(1e-13)
}

/// Judge one span from its runs (eq. (47)). `ladder` holds every run at the
/// base rtol, including N and 2N; with fewer than three rungs there is no
/// trend to check.
pub fn judge(span: SpanKind, direction: Direction, base: Rung, tight_rtol: Rung, ladder: &[Rung], limit: f64) -> Check {
    let mut ladder = ladder.to_vec();
    ladder.sort_by_key(|r| r.modes);
    ladder.dedup_by_key(|r| r.modes);
    let double_modes = *ladder
        .iter()
        .find(|r| r.modes == 2 * base.modes)
        .or(ladder.last())
        .unwrap_or(&base);
    let modes_change = change(base.max_mm, double_modes.max_mm);
    let rtol_change = change(base.max_mm, tight_rtol.max_mm);
    // The rung the trend is judged from: the largest at most N/2 (so that the
    // step below N is as large as the step N → 2N), else the largest below N.
    let below = ladder
        .iter()
        .rev()
        .find(|r| 2 * r.modes <= base.modes)
        .or_else(|| ladder.iter().rev().find(|r| r.modes < base.modes));
    let previous_change = (ladder.len() >= 3)
        .then(|| below.map(|r| change(r.max_mm, base.max_mm)))
        .flatten();
    let trend_settled = previous_change.map(|p| modes_change <= p || modes_change <= 0.1 * limit);
    let passes = modes_change <= limit && rtol_change <= limit && trend_settled.unwrap_or(true);
    Check {
        span: span.name().into(),
        direction,
        base,
        double_modes,
        tight_rtol,
        ladder,
        modes_change,
        rtol_change,
        previous_change,
        trend_settled,
        limit,
        passes,
    }
}

/// The verdict over the checks of a run.
pub fn verdict(checks: &[Check], limit: f64) -> Verdict {
    let title = format!(
        "numerical convergence (N vs 2N, rtol vs rtol/10, ≤ {} %)",
        crate::output::num(limit * 100.0)
    );
    if checks.is_empty() {
        return Verdict::not_checked(
            "convergence",
            &title,
            "no case ran, so there is no governing case".into(),
        );
    }
    let parts: Vec<String> = checks
        .iter()
        .map(|c| {
            let mut s = format!(
                "{} {}: N = {} → {}: {:.2} %, rtol/10: {:.2} %",
                c.span,
                c.direction.name(),
                c.base.modes,
                c.double_modes.modes,
                100.0 * c.modes_change,
                100.0 * c.rtol_change
            );
            if let (Some(p), Some(settled)) = (c.previous_change, c.trend_settled) {
                s.push_str(&format!(
                    ", previous rung {:.2} % ({})",
                    100.0 * p,
                    if settled { "settled" } else { "not settled" }
                ));
            }
            let m: Vec<f64> = c.ladder.iter().map(|r| r.max_mm).collect();
            let monotonic = m.windows(2).all(|w| w[1] >= w[0]) || m.windows(2).all(|w| w[1] <= w[0]);
            if !monotonic {
                s.push_str(&format!(
                    " (the ladder's maxima {} mm at N = {} are not monotonic: the verdict rests on the change from N to 2N and its fall from the rung before, not on a monotonic approach)",
                    m.iter().map(|x| format!("{x:.2}")).collect::<Vec<_>>().join(" / "),
                    c.ladder.iter().map(|r| r.modes.to_string()).collect::<Vec<_>>().join(" / ")
                ));
            }
            s
        })
        .collect();
    let worst = checks
        .iter()
        .map(|c| c.modes_change.max(c.rtol_change))
        .fold(0.0, f64::max);
    Verdict {
        criterion: "convergence".into(),
        title,
        status: if checks.iter().all(|c| c.passes) {
            Status::Pass
        } else {
            Status::Fail
        },
        detail: parts.join("; "),
        reason: checks
            .iter()
            .any(|c| c.trend_settled == Some(false))
            .then(|| "the mode ladder has not settled: the change grows again at the study's N".into()),
        value: Some(100.0 * worst),
        limit: Some(100.0 * limit),
        unit: "%".into(),
    }
}

/// The friction-hoist catenary: the governing case's maximum [m], as
/// `measure` computes it for a study variant, at N, 2N and rtol/10.
pub fn catenary(
    study: &Study,
    measure: &(dyn Fn(&Study) -> Result<f64> + Sync),
    progress: &dyn crate::progress::Progress,
) -> Result<Check> {
    let more = study.derived([Revision::Modes(study.modes * 2)])?;
    // The Magnus stages' error is set by their interval, not by rtol: the
    // tightened run time-steps them, so the check measures it too.
    let tighter = study.derived([
        Revision::Rtol(tight(study.solver.rtol)),
        Revision::MagnusAcceleratingStages(false),
    ])?;
    progress.start(3, "convergence runs");
    let runs: Vec<Result<f64>> = [study, &more, &tighter]
        .par_iter()
        .map(|s| {
            let m = measure(s).map(|m| m * 1e3);
            progress.advance();
            m
        })
        .collect();
    progress.finish();
    let [base, double, tightened]: [Result<f64>; 3] = runs.try_into().unwrap_or_else(|_| unreachable!());
    let (base, double, tightened) = (base?, double?, tightened?);
    let rung = |modes, rtol, max_mm| Rung { modes, rtol, max_mm };
    let base = rung(study.modes, study.solver.rtol, base);
    Ok(judge(
        SpanKind::Catenary,
        study.ropes.direction,
        base,
        rung(study.modes, tighter.solver.rtol, tightened),
        &[base, rung(more.modes, study.solver.rtol, double)],
        study.convergence_limit,
    ))
}

/// The vertical rope's mode ladder: ⌈N/8⌉, ⌈N/4⌉, ⌊N/2⌋ (each at least 2
/// modes, and only those below N), N and 2N, so the trend is judged from the
/// rung at N/2, a step as large as N → 2N (docs/model.md eq. (47)).
pub fn vertical_ladder(n: usize) -> Vec<usize> {
    let mut rungs: Vec<usize> = [n.div_ceil(8), n.div_ceil(4), n / 2]
        .into_iter()
        .map(|k| k.max(2))
        .filter(|&k| k < n)
        .chain([n, 2 * n])
        .collect();
    rungs.sort_unstable();
    rungs.dedup();
    rungs
}

/// The spans and directions `jobs` under `case` (all orders at their worst
/// phases under the worst-phase criterion, else at the study's): the
/// vertical rope over [`vertical_ladder`], the catenary at N and 2N, each
/// also at rtol/10, all in parallel. `known` holds maxima [mm] of `case`
/// already simulated at the study's N and rtol (span, direction, max):
/// those runs are not repeated. The checks come in the order of `jobs`.
pub fn spans(
    study: &Study,
    case: &Case,
    spans: &[(SpanKind, Direction)],
    known: &[(SpanKind, Direction, f64)],
    progress: &dyn crate::progress::Progress,
) -> Result<Vec<Check>> {
    let nv = study.vertical.modes;
    let nc = study.modes;
    let rtol = study.solver.rtol;
    let tol = tight(rtol);
    let mut jobs: Vec<(SpanKind, Direction, usize, f64)> = Vec::new();
    for &(span, d) in spans {
        let (n, rungs) = match span {
            SpanKind::Vertical => (nv, vertical_ladder(nv)),
            SpanKind::Catenary => (nc, vec![nc, 2 * nc]),
        };
        for k in rungs {
            jobs.push((span, d, k, rtol));
        }
        jobs.push((span, d, n, tol));
    }
    let study_n = |span: SpanKind| if span == SpanKind::Vertical { nv } else { nc };
    let known_max = |&(span, d, n, r): &(SpanKind, Direction, usize, f64)| {
        (n == study_n(span) && r == rtol)
            .then(|| known.iter().find(|k| k.0 == span && k.1 == d).map(|k| k.2))
            .flatten()
    };
    let to_run = jobs.iter().filter(|j| known_max(j).is_none()).count();
    progress.start(to_run as u64, "convergence runs");
    let runs: Result<Vec<Rung>> = jobs
        .par_iter()
        .map(|&(span, d, n, r)| {
            if let Some(max_mm) = known_max(&(span, d, n, r)) {
                return Ok(Rung {
                    modes: n,
                    rtol: r,
                    max_mm,
                });
            }
            let rung = study
                .in_direction(d)
                .derived([Revision::Rtol(r)])
                .and_then(|s| match s.phase_criterion {
                    // The criterion's maximum: all orders at their worst phases.
                    crate::study::PhaseCriterion::Worst => {
                        crate::solve::span_envelope::simulate_span_envelope(&s, case, span, Some(n))
                            .map(|e| e.worst.max)
                    }
                    crate::study::PhaseCriterion::Study => {
                        simulate_span(&s, case, span, Some(n), false).map(|r| r.max_abs_midspan)
                    }
                })
                .map(|max| Rung {
                    modes: n,
                    rtol: r,
                    max_mm: max * 1e3,
                });
            progress.advance();
            rung
        })
        .collect::<Result<Vec<_>>>();
    progress.finish();
    let runs = runs?;
    let mut checks = Vec::new();
    for &(span, d) in spans {
        let n = if span == SpanKind::Vertical { nv } else { nc };
        let mine: Vec<Rung> = jobs
            .iter()
            .zip(&runs)
            .filter(|(j, _)| j.0 == span && j.1 == d)
            .map(|(_, r)| *r)
            .collect();
        let ladder: Vec<Rung> = mine.iter().copied().filter(|r| r.rtol == rtol).collect();
        let (Some(base), Some(tight_rung)) = (
            ladder.iter().copied().find(|r| r.modes == n),
            mine.iter().copied().find(|r| r.rtol != rtol),
        ) else {
            continue;
        };
        checks.push(judge(span, d, base, tight_rung, &ladder, study.convergence_limit));
    }
    Ok(checks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(modes: usize, max_mm: f64) -> Rung {
        Rung {
            modes,
            rtol: 1e-8,
            max_mm,
        }
    }

    #[test]
    fn two_rungs_judge_the_changes_only() {
        let c = judge(
            SpanKind::Catenary,
            Direction::Lifting,
            r(10, 100.0),
            r(10, 100.05),
            &[r(10, 100.0), r(20, 100.5)],
            0.01,
        );
        assert!(c.passes && c.trend_settled.is_none());
        assert!((c.modes_change - 0.5 / 100.5).abs() < 1e-15);
        let c = judge(
            SpanKind::Catenary,
            Direction::Lifting,
            r(10, 100.0),
            r(10, 100.0),
            &[r(10, 100.0), r(20, 102.0)],
            0.01,
        );
        assert!(!c.passes);
    }

    /// A ladder that settles (30 → 60: 7 %, 60 → 120: 0.3 %) passes; one
    /// whose change grows again at N fails even if N → 2N alone is small
    /// enough.
    #[test]
    fn the_vertical_ladder_halves_down_from_n() {
        assert_eq!(vertical_ladder(60), vec![8, 15, 30, 60, 120]);
        assert_eq!(vertical_ladder(48), vec![6, 12, 24, 48, 96]);
        // Small N: rungs below 2 modes are raised to 2 and merged.
        assert_eq!(vertical_ladder(4), vec![2, 4, 8]);
        // N and 2N are always on it
        assert_eq!(vertical_ladder(2), vec![2, 4]);
        assert_eq!(vertical_ladder(1), vec![1, 2]);
    }

    #[test]
    fn the_ladder_trend_must_have_settled() {
        let settled = [r(4, 38.6), r(10, 56.6), r(30, 83.6), r(60, 77.8), r(120, 78.0)];
        let c = judge(
            SpanKind::Vertical,
            Direction::Lifting,
            r(60, 77.8),
            r(60, 77.8),
            &settled,
            0.01,
        );
        assert_eq!(c.trend_settled, Some(true));
        assert!(c.passes);
        assert_eq!(c.double_modes.modes, 120);
        let bouncing = [r(10, 50.0), r(30, 80.0), r(60, 80.01), r(120, 80.7)];
        let c = judge(
            SpanKind::Vertical,
            Direction::Lifting,
            r(60, 80.01),
            r(60, 80.01),
            &bouncing,
            0.01,
        );
        assert_eq!(c.trend_settled, Some(false));
        assert!(!c.passes);
    }
}
