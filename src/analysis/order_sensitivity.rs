//! The order-sensitivity table (docs/model.md §12c): the worst-phase gain of
//! each wobble order 1…M alone at one load, in mm of midspan amplitude per
//! mm of wobble, with the modes it needs: of the friction hoist's catenary,
//! and of each span of a drum winder.
//!
//! One integration follows all orders (two unit columns each, the envelope
//! of eq. (52)), so each mode count costs one run. The mode count starts
//! at the study's and grows by half (at least 5 modes) until every order's
//! gain changes by at most [`TOLERANCE`] from one count to the next, or
//! [`MAX_MODES`] (or the study's count, if higher) is reached; at least two
//! counts are run. An order's "modes needed" is the first count from which
//! it does not move by more than that.

use crate::error::{Error, Result};
use crate::model::excitation::Order;
use crate::solve::Case;
use crate::solve::envelope::{Envelope, simulate_envelope};
use crate::solve::span_cycle::SpanKind;
use crate::solve::span_envelope::simulate_span_envelope;
use crate::study::{Revision, Study};

/// Relative change of a gain between two successive mode counts below
/// which it counts as converged in the modes (1 %).
pub const TOLERANCE: f64 = 0.01;

/// The loosest integration tolerance of the table: the gains are judged to
/// 1 % in the modes, so the runs use rtol = max(the study's, 10⁻⁶) and
/// propagate the accelerating and decelerating stages by the Magnus
/// exponential (eq. (33e), within 5·10⁻⁶ of tight time stepping).
pub const RTOL: f64 = 1e-6;

/// The most catenary modes the table uses (unless the study has more: then
/// the study's count and one step above it).
pub const MAX_MODES: usize = 80;

/// Gains below this [mm/mm] count as converged whatever their relative
/// change (an order that does not move the midspan at all).
const NEGLIGIBLE: f64 = 1e-9;

/// One order's row.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderGain {
    /// Wobble order m.
    pub order: u32,
    /// Its excitation frequency at top speed, m·v_max/(2πR) [Hz].
    pub excitation_hz: f64,
    /// That frequency over the catenary's f₁ through the constant-speed
    /// stage (start, end): near an odd integer n the order meets mode n,
    /// which moves the midspan (near f_n/f₁ of
    /// [`OrderSensitivity::mode_positions`] with the bending stiffness).
    pub ratio_to_f1: (f64, f64),
    /// Worst-phase maximum midspan amplitude per mm of this order's wobble
    /// at the largest mode count run [mm/mm].
    pub gain_mm_per_mm: f64,
    /// The gain at each mode count of [`OrderSensitivity::mode_counts`] [mm/mm].
    pub gains_by_modes: Vec<f64>,
    /// The fewest modes from which the gain changes by at most
    /// [`TOLERANCE`] per step (None: not within [`MAX_MODES`]).
    pub modes_needed: Option<usize>,
    /// The largest wobble amplitude of this order alone that keeps the
    /// midspan under the study's threshold, Y_thr / gain [mm] (None: the
    /// order does not move the midspan).
    pub amplitude_alone_mm: Option<f64>,
}

/// The admissible total indicated runout over orders 1…K at one mode count
/// (eqs. (62)–(63)).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TirRow {
    /// Orders K of the runout shapes (harmonics 1…K).
    pub orders: usize,
    /// Catenary modes N.
    pub modes: usize,
    /// max_t F_K(t): the largest midspan amplitude per mm of TIR [mm/mm].
    pub gain_mm_per_mm: f64,
    /// When [s].
    pub time_s: f64,
    /// The largest TIR that keeps every shape under the threshold,
    /// X* = Y_thr / max_t F_K [mm] (None: the orders do not move the
    /// midspan).
    pub tir_mm: Option<f64>,
    /// The harmonics (B_m [mm], φ_m [°]) of orders 1…K of the worst shape of
    /// TIR X* (½X*·sign K_K at the worst instant).
    pub worst_shape: Vec<(f64, f64)>,
}

/// The table at one load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OrderSensitivity {
    /// The span whose midspan the gains are of: "catenary" or (drum
    /// winders) "vertical rope".
    pub span: String,
    /// What each gain judges.
    pub criterion: String,
    /// The load of the table [kg].
    pub load_kg: f64,
    /// Where the load comes from, e.g. "the load sweep's governing row
    /// (order 2, 3000 kg)" or "given" (`hoist check --orders-at`).
    pub case: String,
    /// The mode counts run, ascending.
    pub mode_counts: Vec<usize>,
    /// The convergence tolerance of the gains in the modes (fraction).
    pub tolerance: f64,
    /// Every order's gain converged within [`MAX_MODES`].
    pub converged: bool,
    /// Orders 1…M.
    pub rows: Vec<OrderGain>,
    /// The admissible TIR by the number of orders K (3, 6, 12, 24 up to
    /// M/2, and M) at the last mode count, and over all M orders at the one
    /// before it.
    pub tir: Vec<TirRow>,
    /// Where the catenary's modes sit against f₁ with the bending stiffness
    /// (docs/model.md eq. (66)): f_n/f₁ for n = 1, 2, … up to the highest
    /// order's ratio, at the start of the constant-speed stage; empty for
    /// the string, whose f_n/f₁ = n.
    pub mode_positions: Vec<f64>,
    /// Wall time [s].
    pub wall_s: f64,
}

impl OrderSensitivity {
    /// The mode counts run, as "10, 15, 23".
    pub fn counts_text(&self) -> String {
        self.mode_counts
            .iter()
            .map(|n| n.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The rows by gain, largest first.
    pub fn ranked(&self) -> Vec<&OrderGain> {
        let mut r: Vec<&OrderGain> = self.rows.iter().collect();
        r.sort_by(|a, b| b.gain_mm_per_mm.total_cmp(&a.gain_mm_per_mm));
        r
    }
}

/// The next mode count after `n`: half as many again, at least 5 more.
fn next_count(n: usize) -> usize {
    (n + n.div_ceil(2)).max(n + 5)
}

/// The fewest of the mode `counts` from which every later step moves the
/// `gains` (one per count) by at most [`TOLERANCE`] of the later one; None
/// when even the last step moves it more (or only one count was run).
pub fn modes_needed(counts: &[usize], gains: &[f64]) -> Option<usize> {
    let close = |w: &[f64]| settled(w[0], w[1]);
    (0..gains.len().saturating_sub(1))
        .find(|&i| gains[i..].windows(2).all(close))
        .map(|i| counts[i])
}

/// Two successive gains [mm/mm] agree within [`TOLERANCE`] (or are both
/// negligible).
fn settled(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * b.abs() || a.abs().max(b.abs()) < NEGLIGIBLE
}

/// The study as the table integrates it: `modes` catenary modes, rtol =
/// max(the study's, [`RTOL`]), the accelerating and decelerating stages by
/// the Magnus exponential.
fn at_modes(study: &Study, modes: usize) -> Result<Study> {
    study.revised([
        Revision::Modes(modes),
        Revision::Rtol(study.solver.rtol.max(RTOL)),
        Revision::MagnusAcceleratingStages(true),
    ])
}

/// The envelope of orders 1…`max_order` at 1 mm each at `payload` [kg] with
/// `modes` catenary modes.
fn run(study: &Study, payload: f64, max_order: u32, modes: usize) -> Result<Envelope> {
    let s = at_modes(study, modes)?;
    simulate_envelope(&s, &unit_case(payload, max_order), &[])
}

/// The TIR rows: orders 3, 6, 12, 24 (those up to `m`/2) and `m` at the last
/// of `counts`, and `m` at the one before.
fn tir_rows(study: &Study, payload: f64, m: usize, counts: &[usize]) -> Result<Vec<TirRow>> {
    let mut prefixes: Vec<usize> = [3, 6, 12, 24].into_iter().filter(|&k| 2 * k <= m).collect();
    prefixes.push(m);
    let threshold_mm = study.amplitude_threshold * 1e3;
    let case = Case {
        payload,
        orders: (1..=m as u32).map(|k| Order::new(k, 1e-3)).collect(),
    };
    let mut out = Vec::new();
    let last = counts.len() - 1;
    for (i, &n) in counts.iter().enumerate().skip(last.saturating_sub(1)) {
        let ks: &[usize] = if i == last { &prefixes } else { &[m] };
        let s = at_modes(study, n)?;
        let (_, follow) = crate::solve::envelope::simulate_runout_bound(&s, &case, ks)?;
        for ((&k, &(f, t)), (sc, cc)) in ks.iter().zip(&follow.best).zip(&follow.columns) {
            let gain = f / 1e-3;
            let tir_mm = (gain >= NEGLIGIBLE).then(|| threshold_mm / gain);
            let shape = match tir_mm {
                Some(x) => crate::solve::runout_bound::worst_shape(sc, cc)
                    .into_iter()
                    .map(|(a, b)| (a.hypot(b) * x, b.atan2(a).to_degrees()))
                    .collect(),
                None => Vec::new(),
            };
            out.push(TirRow {
                orders: k,
                modes: n,
                gain_mm_per_mm: gain,
                time_s: t,
                tir_mm,
                worst_shape: shape,
            });
        }
    }
    Ok(out)
}

/// The tables at `payload` [kg] for a caller that gives the load (`hoist
/// check --orders-at`): orders 1…`excitation.sensitivity_orders` (1…24
/// when that is 0); the catenary's of a friction hoist, and each span's of
/// a drum winder (catenary, then vertical rope). A negative payload or one
/// the ropes cannot carry is refused with the field that decides it.
pub fn at_load(study: &Study, payload: f64) -> Result<Vec<OrderSensitivity>> {
    if !(payload.is_finite() && payload >= 0.0) {
        return Err(Error::Invalid {
            path: study.source.clone(),
            field: "payload of the order-sensitivity table [kg]".into(),
            value: crate::output::num(payload),
            allowed: "a payload ≥ 0 kg".into(),
        });
    }
    crate::study::check_load(study, payload)?;
    let m = if study.sensitivity_orders > 0 {
        study.sensitivity_orders
    } else {
        24
    };
    match study.kind {
        crate::study::HoistKind::Friction => Ok(vec![friction(study, payload, m, "given")?]),
        crate::study::HoistKind::DrumWinder => SpanKind::ALL
            .iter()
            .map(|&k| winder(study, payload, k, m, "given"))
            .collect(),
    }
}

/// Orders 1…M of a table: M from 1 to 50.
fn check_orders(max_order: u32) -> Result<()> {
    if (1..=50).contains(&max_order) {
        Ok(())
    } else {
        Err(Error::Simulation {
            time_s: None,
            reason: format!("the order-sensitivity table takes orders 1…M with M from 1 to 50, not {max_order}"),
        })
    }
}

/// Orders 1…`max_order` at 1 mm each at `payload` [kg].
fn unit_case(payload: f64, max_order: u32) -> Case {
    Case {
        payload,
        orders: (1..=max_order).map(|m| Order::new(m, 1e-3)).collect(),
    }
}

/// The mode ladder from `start` modes: `run(n)` at N₀ = `start`, N_{k+1} =
/// [`next_count`] until every order's gain settles from one count to the
/// next or the cap ([`MAX_MODES`], or one step above `start` when that is
/// higher) is reached: the counts run, each count's gains [mm/mm] and the
/// first count's envelope.
fn ladder(start: usize, run: impl Fn(usize) -> Result<Envelope>) -> Result<(Vec<usize>, Vec<Vec<f64>>, Envelope)> {
    let cap = if start >= MAX_MODES {
        next_count(start)
    } else {
        MAX_MODES
    };
    let mut counts = vec![start];
    let mut gains: Vec<Vec<f64>> = Vec::new();
    let mut first: Option<Envelope> = None;
    loop {
        let n = *counts.last().expect("one count");
        let env = run(n)?;
        gains.push(env.worst_per_order.iter().map(|p| p.max / 1e-3).collect());
        first.get_or_insert(env);
        let done = gains.len() >= 2 && {
            let (a, b) = (&gains[gains.len() - 2], &gains[gains.len() - 1]);
            a.iter().zip(b).all(|(x, y)| settled(*x, *y))
        };
        if done || n >= cap {
            break;
        }
        counts.push(next_count(n).min(cap));
    }
    Ok((counts, gains, first.expect("one run")))
}

/// The rows of orders 1…`max_order` from the ladder's `counts` and `gains`,
/// with the span's f₁ at the ends of the constant-speed stage [Hz].
fn rows(study: &Study, max_order: u32, counts: &[usize], gains: &[Vec<f64>], f1: (f64, f64)) -> Vec<OrderGain> {
    let (f_start, f_end) = f1;
    let theta_dot = study.profile.max_speed() / study.sheave_radius;
    let threshold_mm = study.amplitude_threshold * 1e3;
    (1..=max_order)
        .map(|m| {
            let j = (m - 1) as usize;
            let by_modes: Vec<f64> = gains.iter().map(|g| g[j]).collect();
            let gain = *by_modes.last().expect("one count");
            let needed = modes_needed(counts, &by_modes);
            let f = m as f64 * theta_dot / (2.0 * std::f64::consts::PI);
            OrderGain {
                order: m,
                excitation_hz: f,
                ratio_to_f1: (f / f_start, f / f_end),
                gain_mm_per_mm: gain,
                gains_by_modes: by_modes,
                modes_needed: needed,
                amplitude_alone_mm: (gain >= NEGLIGIBLE).then(|| threshold_mm / gain),
            }
        })
        .collect()
}

/// The table of a friction hoist's catenary: orders 1…`max_order` at
/// `payload` [kg]; `case` says where the load comes from.
pub fn friction(study: &Study, payload: f64, max_order: u32, case: &str) -> Result<OrderSensitivity> {
    check_orders(max_order)?;
    let started = std::time::Instant::now();
    let (counts, gains, env) = ladder(study.modes, |n| run(study, payload, max_order, n))?;
    let rows = rows(study, max_order, &counts, &gains, env.ranges.f1_constant_speed);
    let tir = tir_rows(study, payload, max_order as usize, &counts)?;
    let mode_positions = if study.high_orders.bending_stiffness > 0.0 {
        let top = rows
            .iter()
            .map(|r| r.ratio_to_f1.0.max(r.ratio_to_f1.1))
            .fold(1.0, f64::max);
        let drive = crate::model::drive::Drive::new(
            study.catenary_inputs(),
            &Case {
                payload,
                orders: vec![],
            },
        );
        let k = study.profile.top_speed_stage();
        let t = study.profile.stage(k).start;
        let f1 = drive.f_n(1, k, t);
        (1..=top.ceil() as u32 + 1).map(|n| drive.f_n(n, k, t) / f1).collect()
    } else {
        Vec::new()
    };
    let criterion = format!(
        "each order alone at its worst phase, 1 mm of wobble: the largest catenary midspan amplitude over the cycle at {} kg, per mm",
        crate::output::num(payload)
    );
    Ok(OrderSensitivity {
        span: "catenary".into(),
        tir,
        mode_positions,
        ..table(criterion, payload, case, counts, rows, started)
    })
}

/// A table of `rows` from the ladder's `counts` judging `criterion`, its
/// TIR rows and mode positions empty, timed from `started`.
fn table(
    criterion: String,
    payload: f64,
    case: &str,
    counts: Vec<usize>,
    rows: Vec<OrderGain>,
    started: std::time::Instant,
) -> OrderSensitivity {
    OrderSensitivity {
        span: String::new(),
        criterion,
        load_kg: payload,
        case: case.into(),
        converged: rows.iter().all(|r| r.modes_needed.is_some()),
        mode_counts: counts,
        tolerance: TOLERANCE,
        rows,
        tir: Vec::new(),
        mode_positions: Vec::new(),
        wall_s: started.elapsed().as_secs_f64(),
    }
}

/// The table of one span of a drum winder: orders 1…`max_order` at
/// `payload` [kg] in the study's hoisting direction, each order alone at
/// its worst phase on the span model of docs/model.md §7 (eq. (52)), the
/// modes of that span run up the ladder of [`friction`] at rtol =
/// max(the study's, [`RTOL`]); `case` says where the load comes from. The
/// admissible TIR (eqs. (62)–(63)) is not computed for the span model in
/// this version (`tir` is empty).
pub fn winder(study: &Study, payload: f64, kind: SpanKind, max_order: u32, case: &str) -> Result<OrderSensitivity> {
    check_orders(max_order)?;
    let started = std::time::Instant::now();
    let s = study.revised([Revision::Rtol(study.solver.rtol.max(RTOL))])?;
    let unit = unit_case(payload, max_order);
    let start = match kind {
        SpanKind::Catenary => study.modes,
        SpanKind::Vertical => study.vertical.modes,
    };
    let (counts, gains, env) = ladder(start, |n| simulate_span_envelope(&s, &unit, kind, Some(n)))?;
    let rows = rows(study, max_order, &counts, &gains, env.ranges.f1_constant_speed);
    let span = match kind {
        SpanKind::Catenary => "catenary",
        SpanKind::Vertical => "vertical rope",
    };
    let criterion = format!(
        "each order alone at its worst phase, 1 mm of wobble: the largest {span} midspan amplitude over the {} cycle at {} kg, per mm",
        study.ropes.direction.name(),
        crate::output::num(payload)
    );
    Ok(OrderSensitivity {
        span: span.into(),
        ..table(criterion, payload, case, counts, rows, started)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mode_counts_grow_by_half_at_least_five() {
        assert_eq!(next_count(10), 15);
        assert_eq!(next_count(15), 23);
        assert_eq!(next_count(4), 9);
        assert_eq!(next_count(1), 6);
    }

    #[test]
    fn an_order_needs_the_first_count_from_which_it_stays_within_the_tolerance() {
        let counts = [10, 15, 23, 35];
        // settles from 15 on (0.5 %, 0.2 %)
        assert_eq!(modes_needed(&counts, &[100.0, 130.0, 130.65, 130.4]), Some(15));
        // a step within the tolerance followed by a jump does not count
        assert_eq!(modes_needed(&counts, &[100.0, 100.5, 120.0, 120.1]), Some(23));
        // still moving at the last step
        assert_eq!(modes_needed(&counts, &[100.0, 100.2, 100.3, 110.0]), None);
        assert_eq!(modes_needed(&[10], &[5.0]), None);
        assert_eq!(modes_needed(&counts[..2], &[5.0, 5.01]), Some(10));
    }
}
