//! Verdicts: every criterion of a run ends as PASS, FAIL or NOT CHECKED
//! (with the reason), decided here and nowhere else, for both hoist kinds
//! (docs/model.md §11). The report prints them; the exit code follows from
//! them ([`Outcome::of`]).
//!
//! Rules:
//! * amplitude criteria FAIL when any judged case exceeds the threshold, and
//!   also when a case could not be simulated (the criterion is not
//!   established; the failed cases are named), and PASS otherwise;
//! * a criterion whose study keys are absent is NOT CHECKED (the reason names
//!   the keys) and does not change the exit code;
//! * a criterion the study asks for that has nothing to judge (e.g. a load
//!   sweep none of whose amplitudes is the study's) is NOT CHECKED as
//!   [`Status::Unchecked`] (the reason says why and what to add): the overall
//!   verdict is then NOT CHECKED, never PASS (exit code 3);
//! * convergence FAILs like any other criterion (docs/model.md eq. (47)).

use crate::limits::{Constraint, TensionCheck};

/// The state of one criterion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Checked and holds.
    Pass,
    /// Checked and violated, or could not be established.
    Fail,
    /// Not asked for by the study.
    NotChecked,
    /// Asked for by the study, but nothing could be judged (the reason says
    /// why and what to add): the overall verdict cannot be PASS.
    Unchecked,
}

impl Status {
    /// The word printed in reports and on the terminal.
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "PASS",
            Status::Fail => "FAIL",
            Status::NotChecked | Status::Unchecked => "NOT CHECKED",
        }
    }

    /// The symbol printed beside the word in reports, so a verdict does
    /// not rest on colour alone: ✔ PASS, ✘ FAIL, ○ NOT CHECKED (not asked
    /// for), ⚠ NOT CHECKED (asked for, nothing judged).
    pub fn symbol(self) -> &'static str {
        match self {
            Status::Pass => "✔",
            Status::Fail => "✘",
            Status::NotChecked => "○",
            Status::Unchecked => "⚠",
        }
    }

    /// Whether the criterion was judged (PASS or FAIL).
    pub fn checked(self) -> bool {
        matches!(self, Status::Pass | Status::Fail)
    }

    pub(crate) fn of(pass: bool) -> Status {
        if pass { Status::Pass } else { Status::Fail }
    }
}

/// One criterion's verdict.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// Machine-readable id, e.g. `amplitude`, `rope_safety_factor`.
    pub criterion: String,
    /// What is required, in words with the limit, e.g. "catenary midspan amplitude ≤ 175 mm".
    pub title: String,
    /// PASS, FAIL or NOT CHECKED.
    pub status: Status,
    /// The governing value and what it was compared with, in words.
    pub detail: String,
    /// Why it is NOT CHECKED, or what made it FAIL besides the values.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The governing value and the limit, in `unit` (None: no single value).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// The limit `value` is compared with, in `unit`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
    /// Unit of `value` and `limit` (e.g. `mm`, `kN`, `kg`; empty for a ratio or a cost).
    pub unit: String,
}

impl Verdict {
    /// A criterion the study does not ask for.
    pub fn not_checked(criterion: &str, title: &str, reason: String) -> Verdict {
        Verdict {
            criterion: criterion.into(),
            title: title.into(),
            status: Status::NotChecked,
            detail: String::new(),
            reason: Some(reason),
            value: None,
            limit: None,
            unit: String::new(),
        }
    }
}

/// What a command concluded, and its exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Ran; every checked criterion passes and every criterion the study
    /// asks for was checked.
    Pass,
    /// Ran; at least one criterion fails.
    CriterionFails,
    /// Ran; none fails, but a criterion the study asks for could not be
    /// checked ([`Status::Unchecked`]; serialised `unchecked` like it).
    Unchecked,
}

impl Outcome {
    /// FAIL if any verdict fails, else NOT CHECKED if a criterion the study
    /// asks for was not checked, else PASS.
    pub fn of(verdicts: &[Verdict]) -> Outcome {
        if verdicts.iter().any(|v| v.status == Status::Fail) {
            Outcome::CriterionFails
        } else if verdicts.iter().any(|v| v.status == Status::Unchecked) {
            Outcome::Unchecked
        } else {
            Outcome::Pass
        }
    }

    /// The process exit code: 0 pass, 1 a criterion fails, 3 a criterion the
    /// study asks for was not checked (2 is for errors).
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Pass => 0,
            Outcome::CriterionFails => 1,
            Outcome::Unchecked => 3,
        }
    }
}

/// One judged case of an amplitude criterion.
#[derive(Debug, Clone, PartialEq)]
pub struct Judged {
    /// The case in words, e.g. "load 2500 kg, order 2".
    pub case: String,
    /// Its maximum amplitude [m] and the time of it [s], or why it could not run.
    pub max: std::result::Result<(f64, f64), String>,
}

/// An amplitude criterion over `cases` against `threshold` [m].
pub fn amplitude(criterion: &str, title: String, threshold: f64, cases: &[Judged]) -> Verdict {
    let ok: Vec<(&Judged, f64, f64)> = cases
        .iter()
        .filter_map(|c| c.max.as_ref().ok().map(|&(m, t)| (c, m, t)))
        .collect();
    let failed: Vec<&Judged> = cases.iter().filter(|c| c.max.is_err()).collect();
    let above = ok.iter().filter(|(_, m, _)| *m > threshold).count();
    let worst = ok.iter().max_by(|a, b| a.1.total_cmp(&b.1));
    let mut v = Verdict {
        criterion: criterion.into(),
        title,
        status: Status::NotChecked,
        detail: String::new(),
        reason: None,
        value: worst.map(|w| w.1 * 1e3),
        limit: Some(threshold * 1e3),
        unit: "mm".into(),
    };
    if let Some((c, m, t)) = worst {
        v.detail = format!(
            "worst {:.2} mm ({}, t = {:.2} s); {above} of {} cases above the threshold",
            m * 1e3,
            c.case,
            t,
            cases.len()
        );
    }
    if !failed.is_empty() {
        let names: Vec<String> = failed
            .iter()
            .take(5)
            .map(|c| format!("{} ({})", c.case, c.max.as_ref().err().map_or("", |e| e.as_str())))
            .collect();
        v.reason = Some(format!(
            "{} of {} cases could not be simulated: {}{}",
            failed.len(),
            cases.len(),
            names.join("; "),
            if failed.len() > names.len() { "; …" } else { "" }
        ));
    }
    v.status = if cases.is_empty() {
        v.reason = Some("no case to judge".into());
        Status::Unchecked
    } else {
        Status::of(above == 0 && failed.is_empty())
    };
    v
}

/// The verdict of a checked rope-tension constraint, or NOT CHECKED with
/// the study keys that would check it.
pub fn constraint(
    check: &TensionCheck,
    criterion: &str,
    title: impl Fn(&Constraint) -> String,
    missing_title: &str,
    missing: &str,
) -> Verdict {
    match check.get(criterion) {
        Some(c) => Verdict {
            criterion: criterion.into(),
            title: title(c),
            status: Status::of(c.passes),
            detail: format!(
                "{}: {} (margin {})",
                c.description,
                fmt_value(c.value, c.unit),
                fmt_signed(c.margin, c.unit)
            ),
            reason: c
                .unverified_rule
                .then(|| "the required value comes from a rule marked UNVERIFIED (see Rule provenance)".into()),
            value: Some(c.value),
            limit: Some(c.limit),
            unit: c.unit.to_string(),
        },
        None => Verdict::not_checked(criterion, missing_title, missing.into()),
    }
}

fn fmt_signed(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{v:+.3}")
    } else {
        format!("{v:+.2} {unit}")
    }
}

fn fmt_value(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{v:.3}")
    } else {
        format!("{v:.2} {unit}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(name: &str, max: Option<f64>) -> Judged {
        Judged {
            case: name.into(),
            max: max.map(|m| (m, 1.0)).ok_or_else(|| "diverged".to_string()),
        }
    }

    #[test]
    fn an_exceeding_case_fails_even_when_others_could_not_run() {
        let v = amplitude(
            "amplitude",
            "x".into(),
            0.175,
            &[case("a", Some(0.2)), case("b", None), case("c", Some(0.1))],
        );
        assert_eq!(v.status, Status::Fail);
        assert!(
            v.reason
                .as_deref()
                .unwrap()
                .contains("1 of 3 cases could not be simulated")
        );
        assert!(v.detail.contains("worst 200.00 mm (a, t = 1.00 s)"), "{}", v.detail);
        assert_eq!(Outcome::of(&[v]), Outcome::CriterionFails);
    }

    #[test]
    fn failed_cases_alone_fail_the_criterion_and_none_is_not_checked() {
        let v = amplitude("amplitude", "x".into(), 0.175, &[case("a", Some(0.1)), case("b", None)]);
        assert_eq!(v.status, Status::Fail);
        let all_failed = amplitude("amplitude", "x".into(), 0.175, &[case("b", None)]);
        assert_eq!(all_failed.status, Status::Fail);
        assert!(all_failed.value.is_none());
        let none = amplitude("amplitude", "x".into(), 0.175, &[]);
        assert_eq!(none.status, Status::Unchecked);
        assert_eq!(Outcome::of(std::slice::from_ref(&none)), Outcome::Unchecked);
        assert_eq!(Outcome::Unchecked.exit_code(), 3);
        let pass = amplitude("amplitude", "x".into(), 0.175, &[case("a", Some(0.175))]);
        assert_eq!(pass.status, Status::Pass);
    }
}
