//! Emergency stops (`[stops]`, docs/model.md eq. (3c) and §11): the safety
//! brake applied anywhere in the shaft, the conveyance stopped at the brake
//! deceleration and then standing while the ropes ring on. The governing
//! criterion's case is run with the brake applied at each point of an even
//! grid over the travel; the three largest local maxima are refined by
//! golden section to [`RESOLUTION_M`] of travel. A friction hoist's drive
//! must not slip while it brakes: the slip factor over the braking stage
//! (eq. (46)) is reported at every position.

use crate::error::Result;
use crate::model::stage::StageKind;
use crate::study::{Revision, StopsSpec, Study};
use rayon::prelude::*;

/// The travel resolution of the refined worst brake position [m].
pub const RESOLUTION_M: f64 = 0.05;

/// Local maxima of the grid refined.
const REFINED: usize = 3;

/// One brake position.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StopRow {
    /// Travel s_b at which the brake is applied [m].
    pub brake_travel_m: f64,
    /// When [s].
    pub brake_time_s: f64,
    /// Hoisting speed at that instant [m/s].
    pub brake_speed_m_per_s: f64,
    /// Largest judged amplitude over the whole stopped cycle — the travel
    /// up to the brake, the braking and the standing time [mm]: the
    /// catenary midspan, for a drum winder the larger of both spans' midpoints
    /// (None: the run failed).
    pub max_mm: Option<f64>,
    /// When it is reached [s].
    pub time_of_max_s: Option<f64>,
    /// The smallest slip factor of the friction drive while braking
    /// (None without `hoist.pulley_friction_coefficient` and
    /// `hoist.wrap_angle_deg`).
    pub slip_factor: Option<f64>,
    /// Why the run failed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Whether the position comes from the refinement (else the grid).
    pub refined: bool,
}

/// The scan of the brake position over the shaft at one load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StopScan {
    /// The case judged, in words (the governing criterion's).
    pub case: String,
    /// Its payload [kg].
    pub load_kg: f64,
    /// Brake deceleration d_b [m/s²].
    pub deceleration_m_per_s2: f64,
    /// Standing time after the stop [s].
    pub standing_s: f64,
    /// The brake positions, grid and refined, by travel.
    pub rows: Vec<StopRow>,
    /// The largest amplitude of the case without a stop (the normal cycle) [mm].
    pub normal_max_mm: f64,
    /// Resolution of the refined positions [m].
    pub resolution_m: f64,
    /// The convergence check (N against 2N, rtol against rtol/10, eq. (47))
    /// of the worst stop, or why it could not be made (None: not run).
    pub convergence: Option<std::result::Result<super::convergence::Check, String>>,
    /// The worst stop's history of the judged midpoint, (t [s], y [mm]),
    /// or why it could not be made (None: not run; made in the scan that
    /// holds the worst stop of all).
    #[serde(skip)]
    pub history: Option<std::result::Result<Trace, String>>,
}

/// A history of the judged midpoint: what it is (e.g. "catenary midspan")
/// and (t [s], y [mm]).
pub type Trace = (String, Vec<(f64, f64)>);

/// The history of the judged case under a study.
pub type History<'a> = &'a dyn Fn(&Study) -> Result<Trace>;

impl StopScan {
    /// The worst stop's convergence check by `check` (the study stopped at
    /// it) and its history by `history`.
    pub fn judge_worst(
        &mut self,
        study: &Study,
        check: &dyn Fn(&Study) -> Result<super::convergence::Check>,
        history: History,
    ) {
        let Some(stopped) = self.worst_study(study) else { return };
        let stopped = stopped.map_err(|e| e.to_string());
        self.convergence = Some(stopped.clone().and_then(|s| check(&s).map_err(|e| e.to_string())));
        self.history = Some(stopped.and_then(|s| history(&s).map_err(|e| e.to_string())));
    }

    /// The study stopped at the worst position, for its convergence check.
    pub fn worst_study(&self, study: &Study) -> Option<Result<Study>> {
        self.worst().map(|w| {
            study.revised([Revision::EmergencyStop {
                at_m: w.brake_travel_m,
                deceleration_m_per_s2: self.deceleration_m_per_s2,
                standing_s: self.standing_s,
            }])
        })
    }
}

impl StopScan {
    /// The row of the largest amplitude.
    pub fn worst(&self) -> Option<&StopRow> {
        self.rows
            .iter()
            .filter(|r| r.max_mm.is_some())
            .max_by(|a, b| a.max_mm.unwrap_or(0.0).total_cmp(&b.max_mm.unwrap_or(0.0)))
    }

    /// The row of the smallest slip factor while braking.
    pub fn least_slip(&self) -> Option<&StopRow> {
        self.rows
            .iter()
            .filter(|r| r.slip_factor.is_some())
            .min_by(|a, b| a.slip_factor.unwrap_or(0.0).total_cmp(&b.slip_factor.unwrap_or(0.0)))
    }
}

/// The maximum [m] and its time [s] of the judged case under a study.
pub type Peak<'a> = &'a (dyn Fn(&Study) -> Result<(f64, f64)> + Sync);

/// One brake position `at` [m] of `study`.
fn row(study: &Study, spec: &StopsSpec, at: f64, peak: Peak, refined: bool) -> StopRow {
    let (t_b, brake) = study.profile.at_travel(at);
    let v_b = brake.v;
    let mut r = StopRow {
        brake_travel_m: at,
        brake_time_s: t_b,
        brake_speed_m_per_s: v_b,
        max_mm: None,
        time_of_max_s: None,
        slip_factor: None,
        error: None,
        refined,
    };
    // `revised`: the stopped cycle takes the whole-study checks (cycle
    // length, taut rope, wave speed at every analysed load).
    let stopped = study.revised([Revision::EmergencyStop {
        at_m: at,
        deceleration_m_per_s2: spec.deceleration,
        standing_s: spec.standing,
    }]);
    let travel = study.profile.travel();
    match stopped.and_then(|s| {
        let braking = s
            .profile
            .stages()
            .iter()
            .find(|st| st.kind == StageKind::Braking)
            .copied();
        r.slip_factor = braking.and_then(|b| crate::limits::braking_slip_factor(study, &b));
        let overrun = s.profile.travel() - travel;
        if overrun > 1e-9 * travel {
            return Err(crate::error::Error::Simulation {
                time_s: Some(t_b),
                reason: format!("the stop overruns the end of the travel by {overrun:.3} m"),
            });
        }
        peak(&s)
    }) {
        Ok((m, t)) => {
            r.max_mm = Some(m * 1e3);
            r.time_of_max_s = Some(t);
        }
        Err(e) => r.error = Some(e.to_string()),
    }
    r
}

/// Scan the brake position of `spec` over the travel of `study` for the
/// case `case` at `load_kg`, whose maximum `peak` gives under a study;
/// `normal` is that maximum without a stop [m].
pub fn scan(study: &Study, spec: &StopsSpec, case: &str, load_kg: f64, normal: f64, peak: Peak) -> StopScan {
    let travel = study.profile.travel();
    let n = spec.positions;
    let grid: Vec<f64> = (1..=n).map(|i| travel * i as f64 / (n + 1) as f64).collect();
    let mut rows: Vec<StopRow> = grid.par_iter().map(|&at| row(study, spec, at, peak, false)).collect();
    // The largest local maxima of the grid, each refined in its bracket.
    let value = |r: &StopRow| r.max_mm.unwrap_or(f64::NEG_INFINITY);
    let mut peaks: Vec<usize> = (0..rows.len())
        .filter(|&i| {
            let v = value(&rows[i]);
            v.is_finite() && (i == 0 || v > value(&rows[i - 1])) && (i + 1 == rows.len() || v >= value(&rows[i + 1]))
        })
        .collect();
    peaks.sort_by(|&a, &b| value(&rows[b]).total_cmp(&value(&rows[a])));
    peaks.truncate(REFINED);
    let step = travel / (n + 1) as f64;
    let refined: Vec<Vec<StopRow>> = peaks
        .par_iter()
        .map(|&i| {
            let centre = grid[i];
            let (lo, hi) = (
                (centre - step).max(0.5 * step),
                (centre + step).min(travel - 0.5 * step),
            );
            refine(study, spec, (lo, hi), peak)
        })
        .collect();
    rows.extend(refined.into_iter().flatten());
    rows.sort_by(|a, b| a.brake_travel_m.total_cmp(&b.brake_travel_m));
    StopScan {
        case: case.to_string(),
        load_kg,
        deceleration_m_per_s2: spec.deceleration,
        standing_s: spec.standing,
        rows,
        normal_max_mm: normal * 1e3,
        resolution_m: RESOLUTION_M,
        convergence: None,
        history: None,
    }
}

/// Golden-section search for the largest amplitude over brake positions
/// in [lo, hi] [m], to [`RESOLUTION_M`]; every evaluated position is a row.
fn refine(study: &Study, spec: &StopsSpec, (mut lo, mut hi): (f64, f64), peak: Peak) -> Vec<StopRow> {
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let mut out = Vec::new();
    let eval = |at: f64, out: &mut Vec<StopRow>| {
        let r = row(study, spec, at, peak, true);
        let v = r.max_mm.unwrap_or(f64::NEG_INFINITY);
        out.push(r);
        v
    };
    let (mut x1, mut x2) = (hi - inv_phi * (hi - lo), lo + inv_phi * (hi - lo));
    let (mut f1, mut f2) = (eval(x1, &mut out), eval(x2, &mut out));
    while hi - lo > RESOLUTION_M {
        if f1 >= f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - inv_phi * (hi - lo);
            f1 = eval(x1, &mut out);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + inv_phi * (hi - lo);
            f2 = eval(x2, &mut out);
        }
    }
    out
}

/// What a stop judges, in words: the catenary's midspan, and a drum
/// winder's vertical rope at its midpoint too.
pub fn judged_spans(study: &Study) -> &'static str {
    match study.kind {
        crate::study::HoistKind::Friction => "catenary midspan",
        crate::study::HoistKind::DrumWinder => "catenary and vertical-rope midpoint",
    }
}

/// The brake position in words.
fn position(r: &StopRow) -> String {
    format!(
        "brake at s_b = {:.2} m (t_b = {:.2} s, v_b = {:.2} m/s)",
        r.brake_travel_m, r.brake_time_s, r.brake_speed_m_per_s
    )
}

/// The verdicts of the emergency stops: the amplitude over every brake
/// position (the stop and the standing time after it) of the governing
/// case and of the largest case at each analysis load (`by_load`) and, for
/// a friction drive, the slip factor while braking (not for a drum winder). NOT CHECKED when no case ran (`scan` None).
pub fn verdicts(
    study: &Study,
    spec: &StopsSpec,
    scan: Option<&StopScan>,
    by_load: &[StopScan],
) -> Vec<super::verdict::Verdict> {
    use super::verdict::{Judged, Status, Verdict, amplitude};
    let num = crate::output::num;
    let title = format!(
        "emergency stop anywhere in the shaft: {} amplitude ≤ {} mm over the cycle stopped at {} m/s² and {} s standing",
        judged_spans(study),
        num(study.amplitude_threshold * 1e3),
        num(spec.deceleration),
        num(spec.standing)
    );
    let Some(scan) = scan else {
        return vec![Verdict::not_checked(
            "emergency_stop",
            &title,
            "no analysis case ran, so there is no governing case to stop".into(),
        )];
    };
    let scans: Vec<&StopScan> = std::iter::once(scan).chain(by_load).collect();
    let judged: Vec<Judged> = scans
        .iter()
        .enumerate()
        .flat_map(|(k, sc)| {
            sc.rows.iter().map(move |r| Judged {
                case: if k == 0 {
                    position(r)
                } else {
                    format!("{}: {}", sc.case, position(r))
                },
                max: match (r.max_mm, r.time_of_max_s) {
                    (Some(m), Some(t)) => Ok((m * 1e-3, t)),
                    _ => Err(r.error.clone().unwrap_or_default()),
                },
            })
        })
        .collect();
    let mut v = amplitude(
        "emergency_stop",
        format!(
            "{title} ({}{}; {} positions, the worst refined to {} m)",
            scan.case,
            if by_load.is_empty() {
                String::new()
            } else {
                format!(
                    ", and the largest case at {} other analysis load{}",
                    by_load.len(),
                    if by_load.len() == 1 { "" } else { "s" }
                )
            },
            spec.positions,
            num(scan.resolution_m)
        ),
        study.amplitude_threshold,
        &judged,
    );
    v.detail = format!("{}; without a stop {:.2} mm", v.detail, scan.normal_max_mm);
    // A worst stop that is not converged is not a pass (the check is made
    // in the scan that holds the worst of all).
    let checked = scans.iter().find_map(|s| s.convergence.as_ref());
    let unconverged = match checked {
        Some(Ok(c)) if !c.passes => Some(format!(
            "the worst stop is not converged (N → 2N {:.2} %, rtol/10 {:.2} %, limit {:.2} %)",
            c.modes_change * 100.0,
            c.rtol_change * 100.0,
            c.limit * 100.0
        )),
        Some(Err(why)) => Some(format!("the worst stop's convergence check could not be made: {why}")),
        _ => None,
    };
    if let Some(why) = unconverged {
        if v.status == Status::Pass {
            v.status = Status::Unchecked;
        }
        v.reason = Some(v.reason.map_or(why.clone(), |r| format!("{r}; {why}")));
    }
    let mut out = vec![v];
    if study.kind == crate::study::HoistKind::DrumWinder {
        // no friction drive to slip
        return out;
    }
    let slip = study.limits.slip.as_ref();
    let required = slip.and_then(|s| s.required_dynamic);
    let least = scans
        .iter()
        .filter_map(|s| s.least_slip())
        .min_by(|a, b| a.slip_factor.unwrap_or(0.0).total_cmp(&b.slip_factor.unwrap_or(0.0)));
    let slip_title = "slip factor of the friction drive while the brake stops the conveyance";
    out.push(match (required, least.and_then(|r| r.slip_factor.map(|f| (r, f)))) {
        (Some(req), Some((r, f))) => Verdict {
            criterion: "slip_factor_braking".into(),
            title: format!("{slip_title} ≥ {req} (eq. (46) over the braking stage, both directions)"),
            status: Status::of(f >= req),
            detail: format!("smallest {f:.3} ({}; margin {:+.3})", position(r), f - req),
            reason: None,
            value: Some(f),
            limit: Some(req),
            unit: String::new(),
        },
        (None, Some((r, f))) => Verdict::not_checked(
            "slip_factor_braking",
            slip_title,
            format!(
                "computed {f:.3} ({}); no `criteria.required_dynamic_slip_factor`",
                position(r)
            ),
        ),
        (_, None) => Verdict::not_checked(
            "slip_factor_braking",
            slip_title,
            "no `hoist.pulley_friction_coefficient` and `hoist.wrap_angle_deg` with `criteria.required_dynamic_slip_factor`".into(),
        ),
    });
    out
}
