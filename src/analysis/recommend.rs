//! The recommended design change of a friction hoist: per searched
//! threshold, the cheapest passing answer of the design searches by the
//! study's cost weights (a preload alone costs w_p·Δp/1000 kg,
//! docs/model.md eq. (49)), or none needed, or none found. The one at the
//! study's threshold on the governing criterion is *the* recommendation;
//! the others answer other questions and are labelled so.

use super::design::{DesignResult, DesignSearches};
use super::status_text;
use crate::optimize::design::{Design, DesignStatus};
use crate::optimize::preload::PreloadStatus;
use crate::output::num;

/// How a search at one threshold ended for the recommendation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The study's design already passes: no change.
    AlreadyPasses,
    /// A change within the bounds passes.
    Change,
    /// No change within the bounds passes (or the answer was not confirmed).
    NoneFound,
}

/// One threshold's recommended design change.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Recommendation {
    /// The amplitude threshold Y_thr the change is for [mm].
    pub threshold_mm: f64,
    /// This is the study's question: its own threshold on the governing criterion.
    pub governing: bool,
    /// How it ended.
    pub outcome: Outcome,
    /// The recommended design (None: no change needed, or none found).
    pub design: Option<Design>,
    /// Its cost J (docs/model.md eq. (49)).
    pub cost: Option<f64>,
    /// The worst case of the recommended design (or of the study's design when it already passes)
    /// on the searches' criterion [mm].
    pub worst_mm: Option<f64>,
    /// Threshold − worst case [mm].
    pub margin_mm: Option<f64>,
    /// The change in words ("add 4108 kg preload to each conveyance").
    pub change: String,
    /// How the search that found it ended, in words.
    pub status: String,
    /// The amplitude criterion of the searches, in words; for a narrowed
    /// search or another threshold, also that it is not the study's question.
    pub criterion: String,
}

/// Per searched threshold: no change when the baseline passes; else the
/// cheaper of the smallest passing preload and the multi-variable design
/// (feasible and confirmed), by the study's cost weights. `base` is the
/// study's design (its preload, catenary length and speed).
pub fn recommendations(s: &DesignSearches) -> Vec<Recommendation> {
    let mut thresholds: Vec<f64> = s
        .preload
        .iter()
        .map(|p| p.threshold_mm)
        .chain(s.design.iter().map(|d| d.threshold_mm))
        .collect();
    thresholds.sort_by(f64::total_cmp);
    thresholds.dedup();
    // The study's threshold first.
    thresholds.sort_by_key(|&t| t != s.criterion.threshold_mm);
    thresholds.into_iter().map(|t| at_threshold(s, t)).collect()
}

/// The recommendation at the study's threshold on the governing criterion
/// (None when the searches did not judge it).
pub fn governing(recs: &[Recommendation]) -> Option<&Recommendation> {
    recs.iter().find(|r| r.governing)
}

/// The criterion words of a search at threshold `t` [mm].
fn criterion_text(s: &DesignSearches, t: f64) -> (bool, String) {
    let governing_threshold = t == s.criterion.threshold_mm;
    let widened = match s.criterion.loads {
        // Without a sweep the verdict judges the analysis loads; the
        // searches judge the whole operating range, a stronger question.
        super::criterion::Loads::AnalysisLoads { .. } => {
            "; the searches judge the whole operating range, the study's verdict only its analysis loads (add a [sweep] section to judge the range)"
        }
        super::criterion::Loads::OperatingRange { .. } => "",
    };
    match (&s.narrowed, governing_threshold) {
        (None, true) => (
            true,
            format!("the governing criterion: {}{widened}", s.criterion.title()),
        ),
        (None, false) => (
            false,
            format!(
                "another threshold ({} mm, `design.thresholds_mm`) on the governing criterion's cases; not the study's question (its threshold is {} mm)",
                num(t),
                num(s.criterion.threshold_mm)
            ),
        ),
        (Some(n), _) => (
            false,
            format!(
                "{} at {} mm: this change does not address the governing criterion ({})",
                n.text(),
                num(t),
                s.criterion.title()
            ),
        ),
    }
}

fn at_threshold(s: &DesignSearches, t: f64) -> Recommendation {
    let (governing, criterion) = criterion_text(s, t);
    let base = &s.design_space.baseline;
    let rec = |outcome: Outcome,
               design: Option<Design>,
               cost: Option<f64>,
               worst: Option<f64>,
               change: String,
               status: String| {
        Recommendation {
            threshold_mm: t,
            governing,
            outcome,
            design,
            cost,
            worst_mm: worst,
            margin_mm: worst.map(|w| t - w),
            change,
            status,
            criterion: criterion.clone(),
        }
    };
    let confirmed = |d: &DesignResult| d.confirmation.as_ref().is_none_or(|c| c.within_threshold);
    let preload = s.preload.iter().find(|p| p.threshold_mm == t);
    let design = s.design.iter().find(|d| d.threshold_mm == t);
    let none_needed = |worst: Option<f64>| {
        rec(
            Outcome::AlreadyPasses,
            None,
            Some(0.0),
            worst,
            "none: the study's design already passes".into(),
            "already feasible".into(),
        )
    };
    // (cost, design, worst, words, status)
    let mut options: Vec<(f64, Design, Option<f64>, String, String)> = Vec::new();
    if let Some(p) = preload {
        match (p.status, p.added_preload_kg) {
            (PreloadStatus::AlreadyFeasible, Some(_)) => return none_needed(p.worst_case_mm),
            (PreloadStatus::Converged, Some(kg)) => options.push((
                s.design_cost.per_tonne_preload * kg / 1000.0,
                Design {
                    added_preload_kg: base.added_preload_kg + kg,
                    ..*base
                },
                p.worst_case_mm,
                format!("add {kg:.0} kg preload to each conveyance"),
                "preload search converged".into(),
            )),
            _ => {}
        }
    }
    if preload.is_none()
        && let Some(d) = design
        && d.status == DesignStatus::AlreadyFeasible
        && confirmed(d)
    {
        return none_needed(d.confirmation.as_ref().and_then(|c| c.worst_case_mm));
    }
    if let Some(d) = design
        && let Some(b) = &d.best
        && d.status != DesignStatus::InfeasibleWithinBounds
        && confirmed(d)
    {
        let status = match d.status {
            DesignStatus::EvaluationLimit => {
                "design search stopped at its evaluation budget (`design.max_evaluations`): a cheaper design may exist"
                    .to_string()
            }
            DesignStatus::Resolved => format!(
                "cheapest design of the search refined to {}",
                super::design_search::resolution_text(&d.resolution)
            ),
            other => format!("design search {}", status_text(&other)),
        };
        options.push((
            b.cost,
            b.design,
            d.confirmation.as_ref().and_then(|c| c.worst_case_mm).or(b.worst_mm),
            format!(
                "{}, L_c = {:.2} m, v = {:.2} m/s (cost J = {:.3})",
                if b.design.added_preload_kg > 0.0 {
                    format!("preload +{:.0} kg", b.design.added_preload_kg)
                } else {
                    "no added preload".to_string()
                },
                b.design.catenary_length_m,
                b.design.max_speed_m_per_s,
                b.cost
            ),
            status,
        ));
    }
    if let Some((cost, d, worst, change, status)) = options.into_iter().min_by(|a, b| a.0.total_cmp(&b.0)) {
        return rec(Outcome::Change, Some(d), Some(cost), worst, change, status);
    }
    // Why none: the design's failed confirmation, else a binding constraint.
    let unconfirmed = design.and_then(|d| {
        d.confirmation
            .as_ref()
            .filter(|c| !c.within_threshold)
            .map(|c| match (c.worst_case_mm, &c.error) {
                (Some(w), _) => format!(
                    "the design search's answer reaches {w:.2} mm > {} mm on the sweep's finer load grid",
                    num(t)
                ),
                (None, Some(e)) => format!("the design search's answer could not be confirmed: {e}"),
                (None, None) => "the design search's answer could not be confirmed".into(),
            })
    });
    let status = if unconfirmed.is_some() {
        "design not confirmed"
    } else {
        "infeasible within bounds"
    };
    let why = unconfirmed
        .or_else(|| preload.and_then(|p| p.binding_constraint.clone()))
        .or_else(|| design.and_then(|d| d.binding_constraint.clone()))
        .unwrap_or_else(|| "see the searches below".into());
    rec(
        Outcome::NoneFound,
        None,
        None,
        None,
        format!("none found within the bounds ({why})"),
        status.into(),
    )
}
