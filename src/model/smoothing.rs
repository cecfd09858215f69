//! The smoothing spline of a logged trip (docs/model.md §3, eq. (3d)): a
//! cubic spline s(t) on P uniform knot intervals of width h over [0, T],
//! written in the uniform cubic B-spline basis, s(t) = Σ_j c_j B_j(t),
//! that starts and ends at rest (s'(0) = s'(T) = 0) and minimises
//!
//!   Σ_i (s(t_i) − y_i)²  [or Σ_i (s'(t_i) − y_i)² for a speed trace]
//!     + λ ∫₀ᵀ s'''(t)² dt,
//!
//! the misfit to the samples plus λ times the jerk's energy. A cubic has
//! a constant jerk, so every knot interval is one [`super::stage::Stage`]
//! of constant jerk and the engine takes the fit exactly as it takes a
//! jerk-limited profile. The normal equations are banded (half-bandwidth
//! 3), so a fit costs O(P) and λ can be found by bisection.
//!
//! Symbols: t time [s], s travel [m], h knot spacing [s], c_j the B-spline
//! coefficients [m], λ the smoothing weight [s⁵ for a position trace].

/// Half-bandwidth of the normal equations.
const W: usize = 3;

/// What the samples measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Observed {
    /// The travel s(t_i) [m].
    Position,
    /// The speed s'(t_i) [m/s].
    Speed,
}

/// A fitted spline: P knot intervals of width h and the P + 3
/// coefficients c_0 … c_{P+2} [m].
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    /// Knot spacing h [s].
    pub h: f64,
    /// The B-spline coefficients [m].
    pub coef: Vec<f64>,
}

/// The uniform cubic B-spline weights of the four coefficients of a knot
/// interval at u ∈ [0, 1] (u = t/h − k), for the value (`derivative` 0),
/// the first and the second derivative in u.
fn weights(u: f64, derivative: u8) -> [f64; 4] {
    let w = 1.0 - u;
    match derivative {
        0 => [
            w * w * w / 6.0,
            (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
            (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0,
            u * u * u / 6.0,
        ],
        1 => [
            -0.5 * w * w,
            0.5 * (3.0 * u * u - 4.0 * u),
            0.5 * (-3.0 * u * u + 2.0 * u + 1.0),
            0.5 * u * u,
        ],
        _ => [w, 3.0 * u - 2.0, 1.0 - 3.0 * u, u],
    }
}

impl Spline {
    /// Number of knot intervals P.
    pub fn pieces(&self) -> usize {
        self.coef.len() - 3
    }

    /// The interval k holding t and u = t/h − k (t is clamped to [0, T]).
    fn locate(&self, t: f64) -> (usize, f64) {
        let x = (t / self.h).max(0.0);
        let k = (x.floor() as usize).min(self.pieces() - 1);
        (k, (x - k as f64).min(1.0))
    }

    /// s(t) [m], s'(t) [m/s] and s''(t) [m/s²].
    pub fn at(&self, t: f64) -> (f64, f64, f64) {
        let (k, u) = self.locate(t);
        let c = &self.coef[k..k + 4];
        let dot = |w: [f64; 4]| w.iter().zip(c).map(|(w, c)| w * c).sum::<f64>();
        (
            dot(weights(u, 0)),
            dot(weights(u, 1)) / self.h,
            dot(weights(u, 2)) / (self.h * self.h),
        )
    }

    /// The constant jerk s''' of interval k [m/s³].
    pub fn jerk(&self, k: usize) -> f64 {
        let c = &self.coef[k..k + 4];
        (-c[0] + 3.0 * c[1] - 3.0 * c[2] + c[3]) / self.h.powi(3)
    }
}

/// A banded symmetric matrix: `band[i][d]` = A[i][i − d], d = 0 … W.
#[derive(Debug, Clone)]
struct Band {
    band: Vec<[f64; W + 1]>,
}

impl Band {
    fn zeros(n: usize) -> Band {
        Band {
            band: vec![[0.0; W + 1]; n],
        }
    }

    /// Add `weight`·r rᵀ for the sparse row r (index, value).
    fn add_outer(&mut self, row: &[(usize, f64)], weight: f64) {
        for &(i, a) in row {
            for &(j, b) in row {
                if j <= i {
                    self.band[i][i - j] += weight * a * b;
                }
            }
        }
    }

    /// Solve A x = b by the banded Cholesky factorisation; None unless A is
    /// positive definite.
    fn solve(&self, b: &[f64]) -> Option<Vec<f64>> {
        let n = self.band.len();
        let mut l = vec![[0.0; W + 1]; n];
        for i in 0..n {
            for d in (0..=W.min(i)).rev() {
                let j = i - d;
                let mut sum = self.band[i][d];
                // Σ_k L[i][k] L[j][k] over k < j within both bands.
                for k in i.saturating_sub(W)..j {
                    sum -= l[i][i - k] * l[j][j - k];
                }
                if d == 0 {
                    if sum.is_nan() || sum <= 0.0 {
                        return None;
                    }
                    l[i][0] = sum.sqrt();
                } else {
                    l[i][d] = sum / l[j][0];
                }
            }
        }
        let mut y = b.to_vec();
        for i in 0..n {
            for k in i.saturating_sub(W)..i {
                y[i] -= l[i][i - k] * y[k];
            }
            y[i] /= l[i][0];
        }
        for i in (0..n).rev() {
            for k in i + 1..(i + W + 1).min(n) {
                y[i] -= l[k][k - i] * y[k];
            }
            y[i] /= l[i][0];
        }
        Some(y)
    }
}

/// The normal equations of one trace on P intervals: the data part AᵀA,
/// Aᵀy, the jerk penalty and yᵀy.
struct Normal {
    pieces: usize,
    h: f64,
    data: Band,
    rhs: Vec<f64>,
    penalty: Band,
}

/// The unknowns z = (c_1 … c_{P+1}): the rest conditions s'(0) = 0 and
/// s'(T) = 0 are c_0 = c_2 and c_{P+2} = c_P.
fn unknown(j: usize, pieces: usize) -> usize {
    if j == 0 {
        1
    } else if j == pieces + 2 {
        pieces - 1
    } else {
        j - 1
    }
}

/// The sparse row in z of the weights `w` on c_k … c_{k+3}.
fn row(k: usize, w: [f64; 4], pieces: usize) -> Vec<(usize, f64)> {
    let mut r: Vec<(usize, f64)> = Vec::with_capacity(4);
    for (r_, &wr) in w.iter().enumerate() {
        let z = unknown(k + r_, pieces);
        match r.iter_mut().find(|(i, _)| *i == z) {
            Some(e) => e.1 += wr,
            None => r.push((z, wr)),
        }
    }
    r
}

impl Normal {
    fn new(t: &[f64], y: &[f64], observed: Observed, pieces: usize, duration: f64) -> Normal {
        let h = duration / pieces as f64;
        let n = pieces + 1;
        let mut data = Band::zeros(n);
        let mut rhs = vec![0.0; n];
        let spline = Spline {
            h,
            coef: vec![0.0; pieces + 3],
        };
        let (derivative, scale) = match observed {
            Observed::Position => (0, 1.0),
            Observed::Speed => (1, 1.0 / h),
        };
        for (&ti, &yi) in t.iter().zip(y) {
            let (k, u) = spline.locate(ti);
            let r = row(k, weights(u, derivative).map(|w| w * scale), pieces);
            data.add_outer(&r, 1.0);
            for &(i, a) in &r {
                rhs[i] += a * yi;
            }
        }
        if observed == Observed::Speed {
            // A speed trace leaves the travel's origin free: fix s(0) = 0.
            data.add_outer(&row(0, weights(0.0, 0), pieces), 1.0);
        }
        let mut penalty = Band::zeros(n);
        let d = 1.0 / h.powi(3);
        for k in 0..pieces {
            penalty.add_outer(&row(k, [-d, 3.0 * d, -3.0 * d, d], pieces), h);
        }
        Normal {
            pieces,
            h,
            data,
            rhs,
            penalty,
        }
    }

    /// The fit at smoothing weight λ; None if the system is singular.
    fn solve(&self, lambda: f64) -> Option<Spline> {
        let mut m = self.data.clone();
        for (a, p) in m.band.iter_mut().zip(&self.penalty.band) {
            for d in 0..=W {
                a[d] += lambda * p[d];
            }
        }
        let z = m.solve(&self.rhs)?;
        let p = self.pieces;
        let coef = (0..p + 3).map(|j| z[unknown(j, p)]).collect();
        Some(Spline { h: self.h, coef })
    }

    /// The scale of λ at which the penalty weighs as much as the data.
    fn lambda_scale(&self) -> f64 {
        let tr = |b: &Band| b.band.iter().map(|r| r[0]).sum::<f64>();
        tr(&self.data) / tr(&self.penalty).max(f64::MIN_POSITIVE)
    }
}

/// The RMS misfit of `spline` to the samples (in the observed quantity).
pub fn rms_misfit(spline: &Spline, t: &[f64], y: &[f64], observed: Observed) -> f64 {
    let sum: f64 = t
        .iter()
        .zip(y)
        .map(|(&ti, &yi)| {
            let (s, v, _) = spline.at(ti);
            let fit = if observed == Observed::Position { s } else { v };
            (fit - yi).powi(2)
        })
        .sum();
    (sum / t.len() as f64).sqrt()
}

/// The fit at smoothing weight λ (relative to the data's own scale, so
/// that 1 weighs the jerk and the misfit alike) on `pieces` knot intervals
/// over [0, `duration`]; None if the samples do not fix the spline.
pub fn fit(t: &[f64], y: &[f64], observed: Observed, pieces: usize, duration: f64, lambda: f64) -> Option<Spline> {
    let normal = Normal::new(t, y, observed, pieces, duration);
    normal.solve(lambda * normal.lambda_scale())
}

/// Relative λ range of the search of [`fit_to_misfit`].
const LAMBDA_DECADES: f64 = 14.0;

/// The smoothest fit whose RMS misfit is at most `target` (the study's
/// tolerance in the observed quantity): the largest λ with
/// rms(λ) ≤ target, by bisection in log λ (the misfit grows with λ).
/// `Err(closest)` with the smallest misfit reached when even the least
/// smoothing misses the target.
pub fn fit_to_misfit(
    t: &[f64],
    y: &[f64],
    observed: Observed,
    pieces: usize,
    duration: f64,
    target: f64,
) -> Result<Spline, f64> {
    let normal = Normal::new(t, y, observed, pieces, duration);
    let scale = normal.lambda_scale();
    let misfit = |log_l: f64| {
        normal
            .solve(scale * 10f64.powf(log_l))
            .map(|s| (rms_misfit(&s, t, y, observed), s))
    };
    if let Some((m, s)) = misfit(LAMBDA_DECADES)
        && m <= target
    {
        return Ok(s);
    }
    // The least smoothing that solves: samples that leave a mode of the
    // spline free (speeds on the knots do) need some λ to fix it.
    let mut lo = -LAMBDA_DECADES;
    let mut start = misfit(lo);
    while start.is_none() && lo < LAMBDA_DECADES {
        lo += 1.0;
        start = misfit(lo);
    }
    let mut hi = LAMBDA_DECADES;
    let mut best = match start {
        Some((m, s)) if m <= target => s,
        Some((m, _)) => return Err(m),
        None => return Err(f64::INFINITY),
    };
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        match misfit(mid) {
            Some((m, s)) if m <= target => {
                best = s;
                lo = mid;
            }
            _ => hi = mid,
        }
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic that starts and ends at rest is in the spline space, so the
    /// least smoothing recovers it from its samples (exact data), and its
    /// jerk is the cubic's.
    #[test]
    fn recovers_a_cubic_at_rest_at_both_ends() {
        // s = 3t² − t³ on [0, 2]: s' = 6t − 3t² = 0 at 0 and 2; s''' = −6.
        let t: Vec<f64> = (0..=40).map(|i| i as f64 * 0.05).collect();
        let y: Vec<f64> = t.iter().map(|t| 3.0 * t * t - t * t * t).collect();
        let s = fit(&t, &y, Observed::Position, 10, 2.0, 1e-12).unwrap();
        for &ti in &[0.0, 0.37, 1.0, 1.93, 2.0] {
            let (p, v, a) = s.at(ti);
            assert!((p - (3.0 * ti * ti - ti.powi(3))).abs() < 1e-9, "{ti}: {p}");
            assert!((v - (6.0 * ti - 3.0 * ti * ti)).abs() < 1e-8);
            assert!((a - (6.0 - 6.0 * ti)).abs() < 1e-7);
        }
        assert!((0..10).all(|k| (s.jerk(k) + 6.0).abs() < 1e-6));
        // The same from the speed samples.
        let v: Vec<f64> = t.iter().map(|t| 6.0 * t - 3.0 * t * t).collect();
        let s = fit(&t, &v, Observed::Speed, 10, 2.0, 1e-12).unwrap();
        assert!((s.at(1.3).0 - (3.0 * 1.69 - 1.3f64.powi(3))).abs() < 1e-9);
        assert!((0..10).all(|k| (s.jerk(k) + 6.0).abs() < 1e-6));
    }

    /// The bisection meets the target misfit on noisy samples, and heavier
    /// smoothing never fits closer (the misfit grows with λ).
    #[test]
    fn meets_the_target_misfit() {
        let t: Vec<f64> = (0..=200).map(|i| i as f64 * 0.1).collect();
        // s = t − (T/2π) sin(2πt/T) starts and ends at rest; deterministic
        // "noise" of RMS ≈ 0.6 mm
        let period = 20.0 / (2.0 * std::f64::consts::PI);
        let y: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, t)| t - period * (t / period).sin() + 1e-3 * ((i * 7919 % 13) as f64 / 6.0 - 1.0))
            .collect();
        let s = fit_to_misfit(&t, &y, Observed::Position, 200, 20.0, 2e-3).unwrap();
        let m = rms_misfit(&s, &t, &y, Observed::Position);
        assert!(m <= 2e-3 && m > 1.9e-3, "{m}");
        let misfits: Vec<f64> = (-8..=8)
            .map(|d| {
                let s = fit(&t, &y, Observed::Position, 200, 20.0, 10f64.powi(d)).unwrap();
                rms_misfit(&s, &t, &y, Observed::Position)
            })
            .collect();
        assert!(misfits.windows(2).all(|w| w[1] >= w[0] * (1.0 - 1e-9)), "{misfits:?}");
        // 50 intervals for 200 samples cannot follow the noise.
        assert!(fit_to_misfit(&t, &y, Observed::Position, 50, 20.0, 1e-6).is_err());
    }
}
