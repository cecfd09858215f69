//! The jerk-limited hoisting profile (docs/model.md §3, eq. (3b)): every
//! change of speed is an S-curve — the acceleration ramps up at a jerk
//! limit, holds at its limit, ramps down at another — and the travel may
//! start and end with a creep stage (slow travel out of the loading pocket
//! and into the tipping position).
//!
//! Symbols: v_max top speed [m/s], a and d the acceleration and
//! deceleration limits [m/s²], j₁…j₄ the jerk limits [m/s³] (start and end
//! of a speed-up, start and end of a slow-down), v_c the creep speed [m/s],
//! s_c1 and s_c2 the creep distances at the start and the end [m].

use super::stage::{Stage, StageKind};

/// The inputs of a jerk-limited profile.
#[derive(Debug, Clone, PartialEq)]
pub struct SCurve {
    /// Travel s_end [m], > 0.
    pub travel: f64,
    /// Top speed v_max [m/s], > 0.
    pub max_speed: f64,
    /// Acceleration limit a [m/s²], > 0.
    pub acceleration: f64,
    /// Deceleration limit d [m/s²], > 0.
    pub deceleration: f64,
    /// Jerk limits [m/s³], each > 0: at the start and the end of a speed-up,
    /// at the start and the end of a slow-down.
    pub jerks: [f64; 4],
    /// Creep speed v_c [m/s], 0 < v_c < v_max (unused when both creep
    /// distances are 0).
    pub creep_speed: f64,
    /// Creep distances at the start and at the end of the travel [m], ≥ 0.
    pub creep_distances: [f64; 2],
}

/// Why a profile cannot be built, for the study's error message.
#[derive(Debug, Clone, PartialEq)]
pub enum SCurveError {
    /// The creep speed is not above 0 and below v_max.
    CreepSpeed,
    /// The travel is shorter than the speed changes and creep stages need
    /// [m].
    TooShort(f64),
    /// The limits give no finite profile (e.g. a jerk or an acceleration
    /// so small that a speed change never ends).
    NotFinite,
}

/// The stages of one S-curve speed change from `from` to `to` [m/s],
/// starting at time `t` and travel `s`, at the acceleration limit `limit`
/// [m/s²] with the jerk `j_in` ramping the acceleration up and `j_out`
/// ramping it down [m/s³]. The peak acceleration is the limit when the
/// change is large enough, a_p = √(2Δv/(1/j_in + 1/j_out)) below it
/// (eq. (3b)).
fn speed_change(
    out: &mut Vec<Stage>,
    kind: StageKind,
    (t, s): (f64, f64),
    (from, to): (f64, f64),
    limit: f64,
    (j_in, j_out): (f64, f64),
) -> (f64, f64) {
    let dv = (to - from).abs();
    let sign = (to - from).signum();
    let ramps = 0.5 * (1.0 / j_in + 1.0 / j_out);
    let peak = limit.min((dv / ramps).sqrt());
    // No hold when the change is too small to reach the limit.
    let hold = if peak < limit {
        0.0
    } else {
        (dv - peak * peak * ramps) / peak
    };
    let durations = [peak / j_in, hold.max(0.0), peak / j_out];
    let jerks = [sign * j_in, 0.0, -sign * j_out];
    // The acceleration at each stage's start: 0, then the peak (exact, so
    // that the hold has a constant acceleration).
    let accelerations = [0.0, sign * peak, sign * peak];
    let (mut t, mut s, mut v) = (t, s, from);
    for ((d, jerk), a) in durations.into_iter().zip(jerks).zip(accelerations) {
        if d.is_nan() || d <= 0.0 {
            continue;
        }
        let stage = Stage {
            kind,
            start: t,
            end: t + d,
            s0: s,
            v0: v,
            a,
            jerk,
        };
        let end = stage.at(stage.end);
        out.push(stage);
        (t, s, v) = (t + d, end.s, end.v);
    }
    (t, s)
}

/// A stage at constant speed `v` [m/s] over the distance `distance` [m]
/// from (t, s).
fn steady(out: &mut Vec<Stage>, kind: StageKind, (t, s): (f64, f64), v: f64, distance: f64) -> (f64, f64) {
    let d = distance / v;
    out.push(Stage {
        kind,
        start: t,
        end: t + d,
        s0: s,
        v0: v,
        a: 0.0,
        jerk: 0.0,
    });
    (t + d, s + distance)
}

/// The travel [m] the speed change from `from` to `to` covers.
fn change_distance(from: f64, to: f64, limit: f64, jerks: (f64, f64)) -> f64 {
    let mut scratch = Vec::new();
    speed_change(
        &mut scratch,
        StageKind::Accelerating,
        (0.0, 0.0),
        (from, to),
        limit,
        jerks,
    )
    .1
}

impl SCurve {
    /// Whether the travel starts or ends with a creep stage.
    pub fn has_creep(&self) -> bool {
        self.creep_distances.iter().any(|&d| d > 0.0)
    }

    /// The speeds the travel passes through: rest, the creep speed where a
    /// creep distance is given, the top speed, and back.
    fn plateaus(&self) -> ([Option<f64>; 2], f64) {
        let creep = |d: f64| (d > 0.0).then_some(self.creep_speed);
        (
            [creep(self.creep_distances[0]), creep(self.creep_distances[1])],
            self.max_speed,
        )
    }

    /// The stages of the profile from rest at t = 0 to rest at the end of
    /// the travel: speed-up (to the creep speed, its creep stage, on to
    /// v_max), the top-speed stage, slow-down (to the creep speed, its
    /// creep stage, to rest). Errors when the creep speed is not below
    /// v_max or the travel is too short for the speed changes and creep
    /// distances (the top-speed stage would be negative).
    pub fn stages(&self) -> Result<Vec<Stage>, SCurveError> {
        let ([c1, c2], v) = self.plateaus();
        if self.has_creep() && !(self.creep_speed > 0.0 && self.creep_speed < v) {
            return Err(SCurveError::CreepSpeed);
        }
        let up = (self.jerks[0], self.jerks[1]);
        let down = (self.jerks[2], self.jerks[3]);
        let (a, d) = (self.acceleration, self.deceleration);
        let ups: Vec<f64> = std::iter::once(0.0).chain(c1).chain([v]).collect();
        let downs: Vec<f64> = std::iter::once(v).chain(c2).chain([0.0]).collect();
        let needed: f64 = ups.windows(2).map(|w| change_distance(w[0], w[1], a, up)).sum::<f64>()
            + downs
                .windows(2)
                .map(|w| change_distance(w[0], w[1], d, down))
                .sum::<f64>()
            + self.creep_distances.iter().sum::<f64>();
        if !needed.is_finite() {
            return Err(SCurveError::NotFinite);
        }
        if needed > self.travel {
            return Err(SCurveError::TooShort(needed));
        }
        let mut out = Vec::new();
        let mut at = (0.0, 0.0);
        at = speed_change(&mut out, StageKind::Accelerating, at, (0.0, c1.unwrap_or(v)), a, up);
        if let Some(vc) = c1 {
            at = steady(&mut out, StageKind::Creep, at, vc, self.creep_distances[0]);
            at = speed_change(&mut out, StageKind::Accelerating, at, (vc, v), a, up);
        }
        at = steady(&mut out, StageKind::ConstantSpeed, at, v, self.travel - needed);
        at = speed_change(&mut out, StageKind::Decelerating, at, (v, c2.unwrap_or(0.0)), d, down);
        if let Some(vc) = c2 {
            at = steady(&mut out, StageKind::Creep, at, vc, self.creep_distances[1]);
            speed_change(&mut out, StageKind::Decelerating, at, (vc, 0.0), d, down);
        }
        // Every stage finite, and the speed changes reaching their speeds
        // (a limit so small that 1/j or 1/a overflows skips a change).
        let finite = out
            .iter()
            .all(|s| [s.start, s.end, s.s0, s.v0, s.a, s.jerk].iter().all(|x| x.is_finite()));
        let last = out.last().map(|s| s.at(s.end));
        let reaches = out.iter().any(|s| s.kind == StageKind::ConstantSpeed && s.v0 == v)
            && last.is_some_and(|k| k.v.abs() <= 1e-9 * v && (k.s - self.travel).abs() <= 1e-9 * self.travel);
        if !(finite && reaches) {
            return Err(SCurveError::NotFinite);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> SCurve {
        SCurve {
            travel: 676.837,
            max_speed: 9.31,
            acceleration: 0.7,
            deceleration: 0.7,
            jerks: [0.5, 0.4, 0.3, 0.6],
            creep_speed: 0.5,
            creep_distances: [2.0, 3.0],
        }
    }

    /// Closed forms of one full S-curve speed change 0 → v at a, j_in, j_out:
    /// duration a/j_in + (v − a²(1/j_in + 1/j_out)/2)/a + a/j_out, and the
    /// kinematics continuous at every stage boundary.
    #[test]
    fn one_speed_change_by_hand() {
        let (v, a, ji, jo) = (9.31, 0.7, 0.5, 0.4);
        let mut st = Vec::new();
        let (t, s) = speed_change(&mut st, StageKind::Accelerating, (0.0, 0.0), (0.0, v), a, (ji, jo));
        let hold = (v - 0.5 * a * a * (1.0 / ji + 1.0 / jo)) / a;
        assert!((t - (a / ji + hold + a / jo)).abs() < 1e-12);
        // s = v t − (area above the speed curve): by hand for the three stages.
        let (t1, t2, t3) = (a / ji, hold, a / jo);
        let v1 = 0.5 * a * t1;
        let s1 = a * t1 * t1 / 6.0;
        let s2 = v1 * t2 + 0.5 * a * t2 * t2;
        let v2 = v1 + a * t2;
        let s3 = v2 * t3 + 0.5 * a * t3 * t3 - jo * t3 * t3 * t3 / 6.0;
        assert!((s - (s1 + s2 + s3)).abs() < 1e-9, "{s} vs {}", s1 + s2 + s3);
        let end = st.last().unwrap().at(t);
        assert!((end.v - v).abs() < 1e-12 && end.a.abs() < 1e-12);
        for w in st.windows(2) {
            let (l, r) = (w[0].at(w[0].end), w[1].at(w[1].start));
            assert!((l.s - r.s).abs() < 1e-12 && (l.v - r.v).abs() < 1e-12 && (l.a - r.a).abs() < 1e-12);
        }
    }

    /// A change too small to reach the limit peaks at √(2Δv/(1/j_in + 1/j_out)).
    #[test]
    fn a_small_change_peaks_below_the_limit() {
        let mut st = Vec::new();
        speed_change(
            &mut st,
            StageKind::Accelerating,
            (0.0, 0.0),
            (0.0, 0.1),
            0.7,
            (0.5, 0.5),
        );
        assert_eq!(st.len(), 2);
        let peak = st[0].at(st[0].end).a;
        assert!((peak - (2.0 * 0.1 / 4.0f64).sqrt()).abs() < 1e-12, "{peak}");
    }

    /// The whole profile: the travel, rest at both ends, continuity, creep
    /// stages at v_c over their distances, every |a| and |j| within its
    /// limit.
    #[test]
    fn the_profile_covers_the_travel_within_its_limits() {
        let p = spec();
        let st = p.stages().unwrap();
        let last = st.last().unwrap();
        let end = last.at(last.end);
        assert!((end.s - p.travel).abs() < 1e-9 && end.v.abs() < 1e-12 && end.a.abs() < 1e-12);
        let creeps: Vec<&Stage> = st.iter().filter(|s| s.kind == StageKind::Creep).collect();
        assert_eq!(creeps.len(), 2);
        for (c, d) in creeps.iter().zip(p.creep_distances) {
            assert_eq!(c.v0, p.creep_speed);
            assert!((c.at(c.end).s - c.s0 - d).abs() < 1e-12);
        }
        for w in st.windows(2) {
            let (l, r) = (w[0].at(w[0].end), w[1].at(w[1].start));
            assert!((l.s - r.s).abs() < 1e-9 && (l.v - r.v).abs() < 1e-12 && (l.a - r.a).abs() < 1e-12);
        }
        for s in &st {
            for k in 0..=10 {
                let x = s.at(s.start + s.duration() * f64::from(k) / 10.0);
                assert!(x.a <= p.acceleration + 1e-12 && x.a >= -p.deceleration - 1e-12);
                assert!(x.v >= -1e-12 && x.v <= p.max_speed + 1e-12);
            }
            assert!(s.jerk.abs() <= 0.6 + 1e-12);
        }
    }

    #[test]
    fn too_short_and_bad_creep_are_refused() {
        let mut p = spec();
        p.travel = 100.0;
        assert!(matches!(p.stages(), Err(SCurveError::TooShort(n)) if n > 100.0));
        let mut p = spec();
        p.creep_speed = 9.31;
        assert_eq!(p.stages(), Err(SCurveError::CreepSpeed));
        p.creep_distances = [0.0, 0.0];
        assert!(p.stages().is_ok());
    }
}
