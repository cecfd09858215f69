//! A logged trip as the hoisting cycle (docs/model.md §3, eq. (3d)): the
//! winder controller's record of position or speed against time, a CSV
//! file with its units in the header, smoothed by the spline of
//! [`super::smoothing`] into stages of constant jerk.
//!
//! The smoothing is the smoothest that fits the samples within the
//! study's tolerance (RMS, in the quantity the trace measures). What it
//! costs in the other quantities is stated against their own tolerances:
//! the fit's position, speed and acceleration against the trace's (for a
//! position trace: its central differences; for a speed trace: the speed,
//! its integral and its differences). The differences of a noisy trace
//! carry the noise too, so those two errors are upper estimates.

use super::columns::{self, Units};
use super::smoothing::{self, Observed, Spline};
use super::stage::{Stage, StageKind};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

const TIMES: Units = &[("time_s", 1.0), ("time_ms", 1e-3)];
const VALUES: Units = &[
    ("position_m", 1.0),
    ("position_mm", 1e-3),
    ("speed_m_per_s", 1.0),
    ("speed_mm_per_s", 1e-3),
];

/// Fewest rows a trace may have.
pub const MIN_ROWS: usize = 10;
/// A step between rows longer than this many times the median step is a
/// gap in the record.
pub const GAP_FACTOR: f64 = 10.0;
/// The finest knot spacing [s]: a faster log still fits on knots this far
/// apart (every sample is fitted).
pub const MIN_KNOT_SPACING_S: f64 = 0.1;
/// A knot interval whose speeds are all within this fraction of the top
/// speed is at top speed.
const TOP_SPEED_BAND: f64 = 0.01;

/// A trace as read: times from its first row [s] and the values [SI].
#[derive(Debug, Clone, PartialEq)]
pub struct Samples {
    /// The file it came from.
    pub path: PathBuf,
    /// What the second column measures.
    pub observed: Observed,
    /// t_i − t_0 [s], strictly increasing.
    pub time_s: Vec<f64>,
    /// Travel [m] or speed [m/s] at each time.
    pub value: Vec<f64>,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
}

/// The tolerances a study sets for the smoothing (RMS over the trace).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Tolerances {
    /// Position [m].
    pub position_m: f64,
    /// Speed [m/s].
    pub speed_m_per_s: f64,
    /// Acceleration [m/s²].
    pub acceleration_m_per_s2: f64,
}

/// One quantity's smoothing error: the fit minus the trace's value (or
/// its difference), over the rows where it is defined.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Misfit {
    /// RMS [SI].
    pub rms: f64,
    /// Largest magnitude [SI].
    pub max: f64,
    /// The study's tolerance on the RMS [SI].
    pub tolerance: f64,
}

impl Misfit {
    /// Whether the RMS is within the tolerance.
    pub fn within(&self) -> bool {
        self.rms <= self.tolerance
    }

    fn of(errors: &[f64], tolerance: f64) -> Misfit {
        let n = errors.len().max(1) as f64;
        Misfit {
            rms: (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            max: errors.iter().fold(0.0, |m, e| m.max(e.abs())),
            tolerance,
        }
    }
}

/// The fitted trace: what the report states about it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MotionTrace {
    /// The trace file.
    pub path: PathBuf,
    /// SHA-256 of the trace file.
    pub sha256: String,
    /// What the trace measures.
    pub observed: Observed,
    /// Rows of the trace.
    pub points: usize,
    /// Duration of the trace [s].
    pub duration_s: f64,
    /// Knot spacing h of the spline [s] (one stage per knot interval).
    pub knot_spacing_s: f64,
    /// Travel of the fit from rest to rest [m].
    pub travel_m: f64,
    /// Top speed of the fit [m/s].
    pub top_speed_m_per_s: f64,
    /// Smoothing error in position [m].
    pub position: Misfit,
    /// Smoothing error in speed [m/s].
    pub speed: Misfit,
    /// Smoothing error in acceleration [m/s²].
    pub acceleration: Misfit,
    /// (t [s], the trace's value [SI]) for the chart.
    #[serde(skip)]
    pub samples: Vec<(f64, f64)>,
    /// The fit's travel [m] (from the trace's origin), speed [m/s] and
    /// acceleration [m/s²] at each sample, as logged, for the chart.
    #[serde(skip)]
    pub fitted: Vec<(f64, f64, f64)>,
    /// The acceleration the trace's differences give [m/s²] at the rows
    /// where it is defined, (t [s], a), for the chart.
    #[serde(skip)]
    pub differenced_acceleration: Vec<(f64, f64)>,
}

impl MotionTrace {
    /// One line on the trip as the cycle uses it, `speed_scale` k times as
    /// fast as logged and, when `reversed`, backwards.
    pub fn describe(&self, speed_scale: f64, reversed: bool) -> String {
        let num = crate::output::num;
        let name = self
            .path
            .file_name()
            .map_or_else(|| self.path.display().to_string(), |n| n.to_string_lossy().into());
        let mut out = format!(
            "logged trip (eq. (3d)): {name} (SHA-256 {}…), {} {} rows over {} s, smoothed by a spline with knots every {} s (one stage each); travel {} m, top speed {} m/s as logged",
            &self.sha256[..self.sha256.len().min(12)],
            self.points,
            match self.observed {
                Observed::Position => "position",
                Observed::Speed => "speed",
            },
            num((self.duration_s * 1e3).round() / 1e3),
            num((self.knot_spacing_s * 1e4).round() / 1e4),
            num((self.travel_m * 1e3).round() / 1e3),
            num((self.top_speed_m_per_s * 1e3).round() / 1e3),
        );
        if (speed_scale - 1.0).abs() > 1e-12 {
            out += &format!(
                "; run {}× as fast (times ÷{0}, accelerations ×{0}², jerks ×{0}³)",
                num((speed_scale * 1e4).round() / 1e4)
            );
        }
        if reversed {
            out += "; run backwards in time (the other direction)";
        }
        out
    }

    /// The three smoothing errors against their tolerances, in mm, mm/s
    /// and m/s².
    pub fn misfits(&self) -> String {
        let one = |name: &str, m: &Misfit, scale: f64, unit: &str, digits: usize| {
            format!(
                "{name} {:.d$} ({:.d$}) {unit} against {:.d$}{}",
                m.rms * scale,
                m.max * scale,
                m.tolerance * scale,
                if m.within() { "" } else { " — ABOVE the tolerance" },
                d = digits
            )
        };
        let fitted = match self.observed {
            Observed::Position => "position (fitted: the tolerance sets the smoothing)",
            Observed::Speed => "position (integral of the speed)",
        };
        let speed = match self.observed {
            Observed::Position => "speed (against central differences)",
            Observed::Speed => "speed (fitted: the tolerance sets the smoothing)",
        };
        [
            one(fitted, &self.position, 1e3, "mm", 2),
            one(speed, &self.speed, 1e3, "mm/s", 1),
            one("acceleration (against differences)", &self.acceleration, 1.0, "m/s²", 3),
        ]
        .join("; ")
    }
}

/// Parse a trace: a header `time_s|time_ms, position_m|position_mm|
/// speed_m_per_s|speed_mm_per_s`, then the rows of one trip, times strictly
/// increasing, at least [`MIN_ROWS`] of them, no step longer than
/// [`GAP_FACTOR`] times the median. Errors name the file and the row.
pub fn parse(text: &str, path: &Path) -> Result<Samples> {
    let cols = columns::parse(text, path, [TIMES, VALUES], ["time", "position or speed"])?;
    let n = cols.first.len();
    if n < MIN_ROWS {
        return Err(columns::bad_row(
            path,
            "rows".into(),
            format!("{n} rows"),
            format!("at least {MIN_ROWS} rows: the whole trip from rest to rest"),
        ));
    }
    for i in 1..n {
        if cols.first[i] <= cols.first[i - 1] {
            let (line, l) = &cols.rows[i];
            return Err(columns::bad_row(
                path,
                format!("line {line}"),
                l.clone(),
                "times strictly increasing: sort the trace by time and remove repeated rows".into(),
            ));
        }
    }
    let mut steps: Vec<f64> = cols.first.windows(2).map(|w| w[1] - w[0]).collect();
    let (widest, at) = steps
        .iter()
        .enumerate()
        .fold((0.0, 0), |(m, k), (i, &d)| if d > m { (d, i) } else { (m, k) });
    steps.sort_by(f64::total_cmp);
    let median = steps[steps.len() / 2];
    if widest > GAP_FACTOR * median {
        let (line, l) = &cols.rows[at + 1];
        return Err(columns::bad_row(
            path,
            format!("line {line}"),
            l.clone(),
            format!(
                "no gap in the record: {widest:.3} s since the row before, more than {GAP_FACTOR} times the median step of {median:.3} s; log the whole trip at a steady rate"
            ),
        ));
    }
    let t0 = cols.first[0];
    Ok(Samples {
        path: path.to_path_buf(),
        observed: if cols.names[1].starts_with("speed") {
            Observed::Speed
        } else {
            Observed::Position
        },
        time_s: cols.first.iter().map(|t| t - t0).collect(),
        value: cols.second,
        sha256: String::new(),
    })
}

/// Central differences of `y` over `t` at the interior rows.
fn differences(t: &[f64], y: &[f64]) -> Vec<f64> {
    (1..t.len() - 1)
        .map(|i| (y[i + 1] - y[i - 1]) / (t[i + 1] - t[i - 1]))
        .collect()
}

/// The stages of `spline`, one per knot interval, with the travel counted
/// from its start; kinds: at top speed where every speed of the interval
/// is within [`TOP_SPEED_BAND`] of the top, speeding up before the first
/// such interval, slowing down after the last.
fn stages(spline: &Spline) -> (Vec<Stage>, f64) {
    let p = spline.pieces();
    let h = spline.h;
    let s_origin = spline.at(0.0).0;
    let mut stages: Vec<Stage> = (0..p)
        .map(|k| {
            let (s, v, a) = spline.at(k as f64 * h);
            Stage {
                kind: StageKind::Accelerating,
                start: k as f64 * h,
                end: (k + 1) as f64 * h,
                s0: s - s_origin,
                v0: v,
                a,
                jerk: spline.jerk(k),
            }
        })
        .collect();
    let (lo, hi): (Vec<f64>, Vec<f64>) = stages.iter().map(speed_range).unzip();
    let top = hi.iter().copied().fold(0.0, f64::max);
    let at_top: Vec<bool> = lo.iter().map(|&l| l >= top * (1.0 - TOP_SPEED_BAND)).collect();
    // A trip without a plateau: the interval that holds the top speed.
    let peak = hi.iter().position(|&h| h >= top).unwrap_or(0);
    let first = at_top.iter().position(|&b| b).unwrap_or(peak);
    let last = at_top.iter().rposition(|&b| b).unwrap_or(peak);
    for (k, st) in stages.iter_mut().enumerate() {
        st.kind = if k < first {
            StageKind::Accelerating
        } else if k <= last {
            StageKind::ConstantSpeed
        } else {
            StageKind::Decelerating
        };
    }
    (stages, top)
}

/// The lowest and highest speed within a stage [m/s] (v is quadratic in
/// t: its ends and the turning point a + j τ = 0).
pub fn speed_range(st: &Stage) -> (f64, f64) {
    let mut vs = vec![st.v0, st.at(st.end).v];
    if st.jerk != 0.0 {
        let tau = -st.a / st.jerk;
        if tau > 0.0 && tau < st.duration() {
            vs.push(st.at(st.start + tau).v);
        }
    }
    vs.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)))
}

/// Why a trace cannot be fitted.
fn fit_error(samples: &Samples, field: &str, value: String, allowed: String) -> Error {
    Error::Invalid {
        path: samples.path.clone(),
        field: field.into(),
        value,
        allowed,
    }
}

/// Fit `samples` within `tol` (`field` names the study key in errors):
/// the stages of the cycle and what the report states about the fit.
pub fn fit(samples: &Samples, tol: Tolerances, field: &str) -> Result<(MotionTrace, Vec<Stage>)> {
    let t = &samples.time_s;
    let y = &samples.value;
    let n = t.len();
    let duration = t[n - 1];
    let mean_step = duration / (n - 1) as f64;
    // h ≥ the mean step and ≥ MIN_KNOT_SPACING_S (to round-off: a trace
    // sampled every 0.1 s gets its knots on the samples).
    let pieces = ((duration / mean_step.max(MIN_KNOT_SPACING_S) + 1e-9).floor() as usize).max(1);
    let (target, unit, what, key) = match samples.observed {
        Observed::Position => (tol.position_m, 1e3, "mm", "cycle.trace_position_tolerance_mm"),
        Observed::Speed => (tol.speed_m_per_s, 1e3, "mm/s", "cycle.trace_speed_tolerance_m_per_s"),
    };
    if samples.observed == Observed::Position {
        // From rest to rest: the first and the last step's mean speed are
        // at most half the trip's fastest (a log cut mid-trip at speed is
        // not; a coarse log of a short trip from rest may reach a quarter).
        let mean: Vec<f64> = (1..n).map(|i| (y[i] - y[i - 1]) / (t[i] - t[i - 1])).collect();
        let fastest = mean.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        for (i, v) in [(1, mean[0]), (n - 1, mean[n - 2])] {
            if v.abs() > 0.5 * fastest {
                return Err(fit_error(
                    samples,
                    field,
                    format!("{v:.3} m/s over the step to t = {:.3} s", t[i]),
                    format!(
                        "a trip from rest to rest: the first and the last step's mean speed at most half the fastest step's ({fastest:.3} m/s); the log may start or end mid-trip"
                    ),
                ));
            }
        }
    }
    if samples.observed == Observed::Speed {
        for (i, v) in [(0, y[0]), (n - 1, y[n - 1])] {
            if v.abs() > 3.0 * tol.speed_m_per_s {
                return Err(fit_error(
                    samples,
                    field,
                    format!("{v:.3} m/s at t = {:.3} s", t[i]),
                    "a trip from rest to rest: the first and the last speed within three times cycle.trace_speed_tolerance_m_per_s of 0".into(),
                ));
            }
        }
    }
    let spline = smoothing::fit_to_misfit(t, y, samples.observed, pieces, duration, target).map_err(|closest| {
        fit_error(
            samples,
            field,
            format!("{} rows on {pieces} knot intervals of {:.3} s", n, duration / pieces as f64),
            format!(
                "a trace the spline can follow within its tolerance of {:.3} {what} (RMS, {key}): the closest fit misses it by {:.3} {what}; raise {key} to the logger's noise",
                target * unit,
                closest * unit
            ),
        )
    })?;
    let (stages, top) = stages(&spline);
    let travel = stages.last().map_or(0.0, |s| s.at(s.end).s);
    if travel <= 0.0 {
        return Err(fit_error(
            samples,
            field,
            format!("a travel of {travel:.3} m"),
            "positions that grow along the direction of travel (a lowering trip's encoder may count down: negate the column)".into(),
        ));
    }
    let slowest = stages
        .iter()
        .map(|s| (speed_range(s).0, s.start))
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
    if slowest.0 < -tol.speed_m_per_s {
        return Err(fit_error(
            samples,
            field,
            format!("a fitted speed of {:.3} m/s near t = {:.2} s", slowest.0, slowest.1),
            "one trip in one direction: the speed never runs backward by more than cycle.trace_speed_tolerance_m_per_s"
                .into(),
        ));
    }
    // The smoothing's errors: the fit against the trace and its differences.
    let fitted: Vec<(f64, f64, f64)> = t.iter().map(|&ti| spline.at(ti)).collect();
    let (position, speed, acceleration, differenced) = match samples.observed {
        Observed::Position => {
            let v = differences(t, y);
            let a = differences(&t[1..n - 1], &v);
            (
                (0..n).map(|i| fitted[i].0 - y[i]).collect::<Vec<_>>(),
                (1..n - 1).map(|i| fitted[i].1 - v[i - 1]).collect::<Vec<_>>(),
                (2..n - 2).map(|i| fitted[i].2 - a[i - 2]).collect::<Vec<_>>(),
                (2..n - 2).map(|i| (t[i], a[i - 2])).collect::<Vec<_>>(),
            )
        }
        Observed::Speed => {
            let s0 = fitted[0].0;
            let mut s = vec![0.0; n];
            for i in 1..n {
                s[i] = s[i - 1] + 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]);
            }
            let a = differences(t, y);
            (
                (0..n).map(|i| fitted[i].0 - s0 - s[i]).collect(),
                (0..n).map(|i| fitted[i].1 - y[i]).collect(),
                (1..n - 1).map(|i| fitted[i].2 - a[i - 1]).collect(),
                (1..n - 1).map(|i| (t[i], a[i - 1])).collect(),
            )
        }
    };
    let trace = MotionTrace {
        path: samples.path.clone(),
        sha256: samples.sha256.clone(),
        observed: samples.observed,
        points: n,
        duration_s: duration,
        knot_spacing_s: spline.h,
        travel_m: travel,
        top_speed_m_per_s: top,
        position: Misfit::of(&position, tol.position_m),
        speed: Misfit::of(&speed, tol.speed_m_per_s),
        acceleration: Misfit::of(&acceleration, tol.acceleration_m_per_s2),
        samples: t.iter().copied().zip(y.iter().copied()).collect(),
        fitted,
        differenced_acceleration: differenced,
    };
    Ok((trace, stages))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text, Path::new("trip.csv")).unwrap_err().to_string()
    }

    /// Bad traces get errors that name the file and the row.
    #[test]
    fn bad_traces_are_refused_by_row() {
        let rows = |f: &dyn Fn(usize) -> String| (0..12).map(f).collect::<Vec<_>>().join("\n");
        let good = format!("time_s,position_m\n{}", rows(&|i| format!("{i},{}", i * i)));
        assert!(parse(&good, Path::new("trip.csv")).is_ok());
        let e = err(&format!("time_s,position_in\n{}", rows(&|i| format!("{i},{i}"))));
        assert!(
            e.contains("trip.csv") && e.contains("column 2") && e.contains("`position_mm`"),
            "{e}"
        );
        let e = err(&format!("time_s,position_m\n{}\n3,4", rows(&|i| format!("{i},{i}"))));
        assert!(e.contains("line 14") && e.contains("strictly increasing"), "{e}");
        let e = err(&format!("time_s,position_m\n{}\n100,4", rows(&|i| format!("{i},{i}"))));
        assert!(e.contains("line 14") && e.contains("gap"), "{e}");
        let e = err("time_s,speed_m_per_s\n0,0\n1,1\n2,0");
        assert!(e.contains("3 rows") && e.contains("at least 10"), "{e}");
        let e = err(&format!("time_s,position_m\n{}\n12,x", rows(&|i| format!("{i},{i}"))));
        assert!(e.contains("line 14") && e.contains("finite"), "{e}");
    }
}
