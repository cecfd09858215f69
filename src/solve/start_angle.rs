//! The worst start angle of a sheave whose orders have fixed relative
//! phases (docs/model.md §12c, eq. (63b)): a measured runout trace fixes
//! the phases φ_m between the orders, but not the sheave's angle θ₀ when a
//! trip starts, which changes from trip to trip. Order m then starts at
//! φ_m + m θ₀, and the midspan is
//!
//!   y(t; θ₀) = Σ_m A_m [S_m(t) cos(φ_m + m θ₀) + C_m(t) sin(φ_m + m θ₀)],
//!
//! S_m and C_m the responses to 1 mm of sin mθ and cos mθ. At each instant
//! g(t) = max_θ₀ |y(t; θ₀)| is the sup-norm of a trigonometric polynomial
//! in θ₀; max_t g(t) is the worst trip. It lies between the study's phases
//! (θ₀ = 0) and the worst-phase envelope Σ_m A_m Z_m (every order at its
//! own worst phase), which bounds it at every instant.

use crate::solve::hermite::Hermite;

/// Angles of the sampling grid per order of the highest order.
pub const GRID_PER_ORDER: usize = 16;

/// The best instant so far.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StartAnglePeak {
    /// max_t max_θ₀ |y| [m].
    pub max: f64,
    /// When [s].
    pub time: f64,
    /// The worst start angle θ₀ [rad] in [0, 2π).
    pub theta0_rad: f64,
}

/// y(θ₀) for the columns (s_j, c_j) of orders m_j with amplitudes a_j and
/// phases φ_j.
fn y_at(s: &[f64], c: &[f64], a: &[f64], phase: &[f64], orders: &[f64], theta0: f64) -> f64 {
    (0..s.len())
        .map(|j| {
            let (sn, cs) = (phase[j] + orders[j] * theta0).sin_cos();
            a[j] * (s[j] * cs + c[j] * sn)
        })
        .sum()
}

/// max_θ₀ |y(θ₀)| and the θ₀ that reaches it [rad]: the best of
/// [`GRID_PER_ORDER`]·max m samples, every local maximum within 2 % of the
/// largest refined by golden section to 1e-9 rad.
pub fn max_over_start_angle(s: &[f64], c: &[f64], a: &[f64], phase: &[f64], orders: &[f64]) -> (f64, f64) {
    let top = orders.iter().copied().fold(1.0, f64::max);
    let n = GRID_PER_ORDER * top.ceil() as usize;
    let tau = std::f64::consts::TAU;
    let h = tau / n as f64;
    let f = |th: f64| y_at(s, c, a, phase, orders, th).abs();
    let v: Vec<f64> = (0..n).map(|i| f(i as f64 * h)).collect();
    let mut peaks: Vec<usize> = (0..n)
        .filter(|&i| v[i] >= v[(i + n - 1) % n] && v[i] >= v[(i + 1) % n])
        .collect();
    peaks.sort_by(|&i, &j| v[j].total_cmp(&v[i]));
    // A sampled peak is within π²/(2·16²) ≈ 1.9 % of the true one
    // (Bernstein): every sampled peak within 2 % of the best is refined.
    let top_sample = peaks.first().map_or(0.0, |&i| v[i]);
    let mut best = (0.0, 0.0);
    for &i in peaks.iter().take_while(|&&i| v[i] >= 0.98 * top_sample) {
        let (th, val) = crate::golden::maximise((i as f64 - 1.0) * h, (i as f64 + 1.0) * h, 1e-9, f);
        let (th, val) = if val >= v[i] { (th, val) } else { (i as f64 * h, v[i]) };
        if val > best.0 {
            let th = th.rem_euclid(tau);
            best = (val, if th >= tau { 0.0 } else { th });
        }
    }
    best
}

/// Follows max_t g(t) step by step beside the worst-phase envelope.
#[derive(Debug, Clone)]
pub(super) struct StartAngleFollow {
    /// The orders m_j (ascending, the columns' order).
    orders: Vec<f64>,
    /// The best so far.
    pub best: StartAnglePeak,
}

impl StartAngleFollow {
    pub(super) fn new(orders: &[u32]) -> Self {
        StartAngleFollow {
            orders: orders.iter().map(|&m| m as f64).collect(),
            best: StartAnglePeak {
                max: 0.0,
                time: 0.0,
                theta0_rad: 0.0,
            },
        }
    }

    /// One step [t0, t1] of the column interpolants (sine then cosine column
    /// of each order at 1 mm), amplitudes `a` (A_m / 1 mm) and phases φ_m;
    /// `bound` is the worst-phase envelope's bound over the step, which
    /// bounds g too (a step below the best so far is skipped).
    pub(super) fn judge(
        &mut self,
        interps: &[Hermite],
        a: &[f64],
        phase: &[f64],
        (t0, t1): (f64, f64),
        bound: f64,
        step_max: impl Fn(f64, f64, f64, &dyn Fn(f64) -> f64) -> (f64, f64),
    ) {
        if bound <= self.best.max {
            return;
        }
        let columns =
            |t: f64| -> (Vec<f64>, Vec<f64>) { interps.chunks_exact(2).map(|sc| (sc[0].at(t), sc[1].at(t))).unzip() };
        let g = |t: f64| {
            let (s, c) = columns(t);
            max_over_start_angle(&s, &c, a, phase, &self.orders).0
        };
        let (v, t) = step_max(t0, t1, self.best.max, &g);
        if v > self.best.max {
            let (s, c) = columns(t);
            let (max, theta0_rad) = max_over_start_angle(&s, &c, a, phase, &self.orders);
            self.best = StartAnglePeak {
                max,
                time: t,
                theta0_rad,
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One order: the start angle reaches every phase, so the maximum is
    /// A·Z, at φ + θ₀ = atan2(S, C)… the phase that aligns with (S, C).
    #[test]
    fn one_order_reaches_its_worst_phase() {
        let (v, th) = max_over_start_angle(&[3.0], &[4.0], &[2.0], &[0.3], &[2.0]);
        assert!((v - 10.0).abs() < 1e-12, "{v}");
        // y = 2(3 cos ψ + 4 sin ψ), ψ = 0.3 + 2θ₀: |y| = 10 at ψ = atan2(4, 3) (mod π)
        let psi = (0.3 + 2.0 * th).rem_euclid(std::f64::consts::PI);
        // (a flat maximum places its argument to about √ε)
        assert!((psi - 4.0f64.atan2(3.0)).abs() < 1e-6, "{psi}");
    }

    /// Against a brute-force scan of 200 000 angles, between the study's
    /// phases (θ₀ = 0) and the worst-phase bound Σ A Z.
    #[test]
    fn matches_a_brute_force_scan_and_lies_between_its_bounds() {
        let (s, c) = ([0.3, -1.2, 0.7], [1.1, 0.2, -0.6]);
        let (a, phase, orders) = ([1.0, 0.5, 2.0], [0.0, 0.7, -1.3], [1.0, 2.0, 3.0]);
        let (v, th) = max_over_start_angle(&s, &c, &a, &phase, &orders);
        let n = 200_000;
        let brute = (0..n)
            .map(|i| y_at(&s, &c, &a, &phase, &orders, std::f64::consts::TAU * i as f64 / n as f64).abs())
            .fold(0.0, f64::max);
        assert!(v >= brute - 1e-12 && v - brute < 1e-8, "{v} vs {brute}");
        assert!((y_at(&s, &c, &a, &phase, &orders, th).abs() - v).abs() < 1e-12);
        let bound: f64 = (0..3).map(|j| a[j] * s[j].hypot(c[j])).sum();
        assert!(v <= bound && v >= y_at(&s, &c, &a, &phase, &orders, 0.0).abs());
    }
}
