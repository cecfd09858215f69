//! The worst runout shape of a given total indicated runout (docs/model.md
//! §12c, eqs. (62)–(63)).
//!
//! The catenary is linear in the wobble, so a runout
//! r(θ) = Σ_m (a_m sin mθ + b_m cos mθ) of orders 1…M gives the midspan
//! y(t) = Σ_m (a_m S_m(t) + b_m C_m(t)), S_m and C_m the responses to 1 mm
//! of sin mθ and cos mθ:
//!
//!   y(t) = (1/π) ∫₀^{2π} r(θ) K_M(t, θ) dθ,   K_M = Σ_{m≤M} S_m(t) sin mθ + C_m(t) cos mθ.
//!
//! Among the shapes whose peak-to-peak (TIR) is at most X (K_M has no mean,
//! so r can be centred) the largest y(t) is reached by r = (X/2)·sign K_M,
//! and it is X·F_M(t) with
//!
//!   F_M(t) = (1/2π) ∫₀^{2π} |K_M(t, θ)| dθ,
//!
//! so every shape of TIR X keeps the midspan within X·max_t F_M(t). The
//! integral is exact up to the zeros of K_M: they are bracketed on a grid
//! of [`GRID_PER_ORDER`]·M angles and placed by regula falsi, and K_M is
//! integrated between them by its antiderivative A(θ) = Σ_m (C_m sin mθ −
//! S_m cos mθ)/m. An error δ in a zero moves the integral by about
//! |K'|·δ², so the placement is far finer than the grid.

use crate::solve::hermite::Hermite;

/// Angles of the zero-bracketing grid per order of K_M.
pub const GRID_PER_ORDER: usize = 16;

/// K_M(θ) = Σ_j s_j sin((j+1)θ) + c_j cos((j+1)θ), the sines and cosines
/// of the orders by the angle-addition recurrence.
fn kernel(s: &[f64], c: &[f64], theta: f64) -> f64 {
    let (s1, c1) = theta.sin_cos();
    let (mut sn, mut cs) = (s1, c1);
    let mut k = 0.0;
    for (a, b) in s.iter().zip(c) {
        k += a * sn + b * cs;
        (sn, cs) = (sn * c1 + cs * s1, cs * c1 - sn * s1);
    }
    k
}

/// The antiderivative of [`kernel`] in θ (no constant term).
fn antiderivative(s: &[f64], c: &[f64], theta: f64) -> f64 {
    let (s1, c1) = theta.sin_cos();
    let (mut sn, mut cs) = (s1, c1);
    let mut k = 0.0;
    for (j, (a, b)) in s.iter().zip(c).enumerate() {
        k += (b * sn - a * cs) / (j + 1) as f64;
        (sn, cs) = (sn * c1 + cs * s1, cs * c1 - sn * s1);
    }
    k
}

/// sin(mθ_i), cos(mθ_i) of orders 1…M at the grid angles θ_i = 2πi/n of
/// [`zeros`]: the row of sin mθ_i over i, then that of cos mθ_i, order by
/// order (built once per thread and M).
fn grid_table(m: usize) -> std::rc::Rc<Vec<f64>> {
    thread_local! {
        static TABLES: std::cell::RefCell<std::collections::HashMap<usize, std::rc::Rc<Vec<f64>>>> = Default::default();
    }
    TABLES.with(|t| {
        t.borrow_mut()
            .entry(m)
            .or_insert_with(|| {
                let n = GRID_PER_ORDER * m;
                let mut v = vec![0.0; n * 2 * m];
                for i in 0..n {
                    let th = std::f64::consts::TAU * i as f64 / n as f64;
                    for k in 1..=m {
                        let (sn, cs) = (k as f64 * th).sin_cos();
                        v[2 * (k - 1) * n + i] = sn;
                        v[(2 * k - 1) * n + i] = cs;
                    }
                }
                std::rc::Rc::new(v)
            })
            .clone()
    })
}

/// The zeros of K in [0, 2π), ascending: bracketed on a grid of
/// [`GRID_PER_ORDER`]·M angles and placed by three steps of regula falsi.
fn zeros(s: &[f64], c: &[f64]) -> Vec<f64> {
    let m = s.len().max(1);
    let n = GRID_PER_ORDER * m;
    let tau = std::f64::consts::TAU;
    let table = grid_table(s.len());
    // K at the grid angles, order by order over contiguous rows (the lanes
    // are independent, so this vectorises)
    let mut grid = vec![0.0; n];
    for (j, (a, b)) in s.iter().zip(c).enumerate() {
        let (sines, cosines) = table[2 * j * n..(2 * j + 2) * n].split_at(n);
        for ((k, x), y) in grid.iter_mut().zip(sines).zip(cosines) {
            *k += a * x + b * y;
        }
    }
    let at = |i: usize| {
        let th = tau * i as f64 / n as f64;
        if i == n || s.is_empty() {
            return (th, kernel(s, c, th));
        }
        (th, grid[i])
    };
    let mut out = Vec::new();
    let mut prev = at(0);
    for i in 1..=n {
        let next = at(i);
        let ((a, ka), (b, kb)) = (prev, next);
        if ka == 0.0 {
            out.push(a);
        } else if ka * kb < 0.0 {
            let (mut lo, mut klo, mut hi, mut khi) = (a, ka, b, kb);
            let mut z = lo - klo * (hi - lo) / (khi - klo);
            for _ in 0..3 {
                let kz = kernel(s, c, z);
                if kz == 0.0 {
                    break;
                }
                if kz * klo < 0.0 {
                    (hi, khi) = (z, kz);
                } else {
                    (lo, klo) = (z, kz);
                }
                z = lo - klo * (hi - lo) / (khi - klo);
            }
            out.push(z);
        }
        prev = next;
    }
    out
}

/// F = (1/2π) ∫₀^{2π} |K(θ)| dθ of the trigonometric polynomial with sine
/// coefficients `s` and cosine coefficients `c` of orders 1, 2, … (eq. (62)).
pub fn mean_abs(s: &[f64], c: &[f64]) -> f64 {
    let mut z = zeros(s, c);
    if z.is_empty() {
        // K has no mean, so it changes sign unless it is zero.
        return 0.0;
    }
    let tau = std::f64::consts::TAU;
    z.push(z[0] + tau);
    let total: f64 = z
        .windows(2)
        .map(|w| (antiderivative(s, c, w[1]) - antiderivative(s, c, w[0])).abs())
        .sum();
    total / tau
}

/// An upper bound of F = (1/2π)∫|K| when each order's amplitude is at most
/// Z_m (`z`): the root mean square √(½ Σ Z_m²) (Cauchy–Schwarz), or the
/// largest order's own mean (2/π)·Z_j plus the root mean square of the
/// others (the triangle inequality), whichever is less — the second is the
/// tighter when one order dominates, as at a resonance.
fn mean_abs_bound(z: &[f64]) -> f64 {
    let sq: f64 = z.iter().map(|z| z * z).sum();
    let top = z.iter().copied().fold(0.0, f64::max);
    let split = std::f64::consts::FRAC_2_PI * top + (0.5 * (sq - top * top).max(0.0)).sqrt();
    (0.5 * sq).sqrt().min(split)
}

/// The harmonics (a_m, b_m) of orders 1…M of the worst shape of unit TIR,
/// r = ½·sign K (eq. (63)): r = Σ a_m sin mθ + b_m cos mθ + (orders above
/// M, which the catenary of orders 1…M does not see). Zero when K is.
pub fn worst_shape(s: &[f64], c: &[f64]) -> Vec<(f64, f64)> {
    let mut z = zeros(s, c);
    let m = s.len();
    if z.is_empty() {
        return vec![(0.0, 0.0); m];
    }
    let tau = std::f64::consts::TAU;
    z.push(z[0] + tau);
    (1..=m)
        .map(|k| {
            let k = k as f64;
            // a = (1/π)∫ ½ sign K sin kθ, b = (1/π)∫ ½ sign K cos kθ
            let (mut a, mut b) = (0.0, 0.0);
            for w in z.windows(2) {
                let mid = 0.5 * (w[0] + w[1]);
                let sign = kernel(s, c, mid).signum();
                a += sign * ((k * w[0]).cos() - (k * w[1]).cos()) / k;
                b += sign * ((k * w[1]).sin() - (k * w[0]).sin()) / k;
            }
            (a / (2.0 * std::f64::consts::PI), b / (2.0 * std::f64::consts::PI))
        })
        .collect()
}

/// The maxima of F over the cycle, one per number of orders M followed
/// (each a prefix 1…M of the case's orders 1, 2, …), by branch and bound:
/// every step's interpolants are kept with a bound of F over the step, and
/// at the end the steps are searched in the order of their bounds until
/// the next bound is below the maximum found (no step below it can hold a
/// larger F).
#[derive(Debug, Clone)]
pub struct RunoutFollow {
    /// The numbers of orders M followed.
    pub prefixes: Vec<usize>,
    /// max F_M [m per mm of TIR] and when [s], per prefix.
    pub best: Vec<(f64, f64)>,
    /// S_m and C_m [m per mm] of orders 1…M at that instant, per prefix.
    pub columns: Vec<(Vec<f64>, Vec<f64>)>,
    /// The steps kept: (t0, t1, the first 2·max(M) column interpolants).
    steps: Vec<(f64, f64, Vec<Hermite>)>,
    /// Per prefix, the bound of F over each kept step.
    bounds: Vec<Vec<f64>>,
    /// Per prefix, a lower bound of max_t F seen so far: at the end of each
    /// step F ≥ mean(K²)/max|K| ≥ (½ Σ Z_m²)/(Σ Z_m). A step whose bound is
    /// at most it cannot hold the maximum and is dropped.
    floor: Vec<f64>,
    /// The number of steps kept when they were last compacted.
    compacted: usize,
}

impl RunoutFollow {
    /// Follow F over the first M orders for each M of `prefixes`.
    pub fn new(prefixes: &[usize]) -> Self {
        RunoutFollow {
            prefixes: prefixes.to_vec(),
            best: vec![(0.0, 0.0); prefixes.len()],
            columns: vec![(Vec::new(), Vec::new()); prefixes.len()],
            steps: Vec::new(),
            bounds: vec![Vec::new(); prefixes.len()],
            floor: vec![0.0; prefixes.len()],
            compacted: 0,
        }
    }

    /// Keep one step's column interpolants (sine then cosine column of each
    /// order at 1 mm) with each order's bound of Z_m = √(S_m² + C_m²) over
    /// the step; the step's bound of F_M is [`mean_abs_bound`] of them.
    pub(super) fn record(&mut self, interps: &[Hermite], z_bound: &[f64], t0: f64, t1: f64) {
        let top = self.prefixes.iter().copied().max().unwrap_or(0);
        debug_assert!(interps.len() >= 2 * top && z_bound.len() >= top);
        let z_end: Vec<f64> = interps[..2 * top]
            .chunks_exact(2)
            .map(|sc| sc[0].at(t1).hypot(sc[1].at(t1)))
            .collect();
        let mut keep = false;
        for (i, &m) in self.prefixes.iter().enumerate() {
            let (sq, sum) = z_end[..m].iter().fold((0.0, 0.0), |(q, s), z| (q + z * z, s + z));
            if sum > 0.0 {
                self.floor[i] = self.floor[i].max(0.5 * sq / sum);
            }
            let bound = mean_abs_bound(&z_bound[..m]);
            keep |= bound > self.floor[i];
            self.bounds[i].push(bound);
        }
        if !keep {
            for b in &mut self.bounds {
                b.pop();
            }
            return;
        }
        self.steps.push((t0, t1, interps[..2 * top].to_vec()));
        if self.steps.len() >= 2 * self.compacted.max(1024) {
            self.compact();
        }
    }

    /// Drop the kept steps whose bounds are at most the floors of every
    /// prefix.
    fn compact(&mut self) {
        let keep: Vec<bool> = (0..self.steps.len())
            .map(|j| (0..self.prefixes.len()).any(|i| self.bounds[i][j] > self.floor[i]))
            .collect();
        let mut k = keep.iter();
        self.steps.retain(|_| *k.next().unwrap_or(&true));
        for b in &mut self.bounds {
            let mut k = keep.iter();
            b.retain(|_| *k.next().unwrap_or(&true));
        }
        self.compacted = self.steps.len();
    }

    /// Search the kept steps, in the order of their bounds, each by
    /// [`step_search`].
    pub(super) fn finish(&mut self) {
        for (i, &m) in self.prefixes.iter().enumerate() {
            let mut order: Vec<usize> = (0..self.steps.len()).collect();
            order.sort_by(|&a, &b| self.bounds[i][b].total_cmp(&self.bounds[i][a]));
            for j in order {
                if self.bounds[i][j] <= self.best[i].0 {
                    break;
                }
                let (t0, t1, interps) = &self.steps[j];
                let cols = &interps[..2 * m];
                if let Some((v, t)) = step_search(cols, (*t0, *t1), self.best[i].0) {
                    self.best[i] = (v, t);
                    self.columns[i] = columns_at(cols, t);
                }
            }
        }
        self.steps = Vec::new();
        self.bounds = vec![Vec::new(); self.prefixes.len()];
    }
}

/// The Lipschitz constant L of F over the step of `cols` in the sheave's
/// turning frame ([`step_search`]), c fitted at `tm`.
fn lipschitz(cols: &[Hermite], tm: f64) -> f64 {
    let rates: Vec<Hermite> = cols.iter().map(Hermite::derivative).collect();
    // c* = Σ m (C_m' S_m − S_m' C_m) / Σ m² (S_m² + C_m²) minimises the
    // root mean square at tm
    let (mut num, mut den) = (0.0, 0.0);
    for (k, (sc, rc)) in cols.chunks_exact(2).zip(rates.chunks_exact(2)).enumerate() {
        let m = (k + 1) as f64;
        let (s, c, ds, dc) = (sc[0].at(tm), sc[1].at(tm), rc[0].at(tm), rc[1].at(tm));
        num += m * (dc * s - ds * c);
        den += m * m * (s * s + c * c);
    }
    let w = if den > 0.0 { num / den } else { 0.0 };
    let sq: f64 = cols
        .chunks_exact(2)
        .zip(rates.chunks_exact(2))
        .enumerate()
        .map(|(k, (sc, rc))| {
            let mw = (k + 1) as f64 * w;
            rc[0].plus(&sc[1].scaled(mw)).bound().powi(2) + rc[1].plus(&sc[0].scaled(-mw)).bound().powi(2)
        })
        .sum();
    (0.5 * sq).sqrt()
}

/// S_m(t) and C_m(t) of the column interpolants (sine, cosine of each order).
fn columns_at(cols: &[Hermite], t: f64) -> (Vec<f64>, Vec<f64>) {
    cols.chunks_exact(2).map(|sc| (sc[0].at(t), sc[1].at(t))).unzip()
}

/// Depth of the bisection of a step before its surviving pieces are
/// refined by golden section (pieces of 1/8 of the step).
const SPLITS: u32 = 3;

/// The maximum of F over one step [t0, t1] of the columns `cols` if it
/// exceeds `best`, by branch and bound on a Lipschitz constant of F in t.
///
/// F is 1-Lipschitz in the mean of |K| (|F − F'| ≤ (1/2π)∫|K − K'|), and
/// ∫ sign(K) ∂_θK dθ = ∫ ∂_θ|K| dθ = 0, so for any constant c
/// |dF/dt| = |(1/2π)∫ sign(K) (∂_tK − c ∂_θK) dθ| ≤ RMS(∂_tK − c ∂_θK)
/// = √(½ Σ_m (S_m' + m c C_m)² + (C_m' − m c S_m)²). A steady response
/// turns with the sheave (order m as mθ + mΩt), so with c near ±Ω this is
/// far below the columns' own rates: c is the least-squares choice at the
/// step's midpoint, and L is the bound of that root mean square over the
/// step from the interpolants' Bernstein coefficients. Then
/// F(t) ≤ F(t_m) + L·|t − t_m|: a piece whose midpoint value plus L times
/// its half width is at most the best so far cannot hold a larger F and is
/// left. The step is bisected [`SPLITS`] times; each surviving piece is
/// refined by golden section to 1e-3 of the step (the value then within
/// about 1e-7 of the piece's maximum, if the piece holds one peak).
fn step_search(cols: &[Hermite], (t0, t1): (f64, f64), best: f64) -> Option<(f64, f64)> {
    let f = |t: f64| {
        let (s, c) = columns_at(cols, t);
        mean_abs(&s, &c)
    };
    let lipschitz = lipschitz(cols, 0.5 * (t0 + t1));
    let (mut top, mut at) = (best, None);
    let mut pieces = vec![(t0, t1, 0u32)];
    while let Some((a, b, depth)) = pieces.pop() {
        let mid = 0.5 * (a + b);
        let v = f(mid);
        if v > top {
            (top, at) = (v, Some(mid));
        }
        if (v + lipschitz * 0.5 * (b - a)) * (1.0 + 1e-12) <= top {
            continue;
        }
        if depth < SPLITS {
            pieces.push((a, mid, depth + 1));
            pieces.push((mid, b, depth + 1));
        } else {
            let (t, v) = crate::golden::maximise(a, b, 1e-3 * (t1 - t0), f);
            if v > top {
                (top, at) = (v, Some(t));
            }
        }
    }
    at.map(|t| (top, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (1/2π)∫|sin mθ| = 2/π for any order; (1/2π)∫|a sin θ + b cos θ| =
    /// (2/π)√(a² + b²); a square wave's partial sums approach the mean of
    /// |sign| = 1 only slowly, but sin θ + sin 3θ/3 is known in closed form.
    #[test]
    fn the_mean_absolute_value_is_exact_on_closed_forms() {
        let two_over_pi = std::f64::consts::FRAC_2_PI;
        assert!((mean_abs(&[1.0], &[0.0]) - two_over_pi).abs() < 1e-14);
        assert!((mean_abs(&[0.0, 0.0, 0.0, 0.0, 2.5], &[0.0; 5]) - 2.5 * two_over_pi).abs() < 1e-13);
        assert!((mean_abs(&[3.0], &[4.0]) - 5.0 * two_over_pi).abs() < 1e-13);
        // sin θ + sin 3θ / 3 ≥ 0 on [0, π]: ∫₀^π = 2 + 2/9, so the mean of
        // |·| over the turn is (2 + 2/9)/π.
        let v = mean_abs(&[1.0, 0.0, 1.0 / 3.0], &[0.0, 0.0, 0.0]);
        assert!((v - (2.0 + 2.0 / 9.0) / std::f64::consts::PI).abs() < 1e-13, "{v}");
    }

    /// The branch and bound finds the maximum that searching every step
    /// finds: synthetic steps of two orders whose columns beat, searched
    /// with the floor, the step bounds and the bisection, against every
    /// step sampled densely and refined by golden section.
    #[test]
    fn the_branch_and_bound_equals_the_exhaustive_search() {
        use crate::solve::hermite::Jet;
        let col = |t: f64, w: f64, p: f64| {
            // a beat that peaks at t = 5 s
            let a = 1.0 + 3.0 * (-(t - 5.0) * (t - 5.0)).exp();
            Jet {
                value: a * (w * t + p).sin(),
                rate: a * w * (w * t + p).cos(),
                acc: -a * w * w * (w * t + p).sin(),
            }
        };
        let steps: Vec<(f64, f64, Vec<Hermite>)> = (0..400)
            .map(|i| {
                let (t0, t1) = (0.05 * i as f64, 0.05 * (i + 1) as f64);
                let cols = [(3.0, 0.0), (3.0, 1.0), (6.1, 0.3), (6.1, 2.0)]
                    .iter()
                    .map(|&(w, p)| Hermite::new(t0, col(t0, w, p), t1, col(t1, w, p)))
                    .collect();
                (t0, t1, cols)
            })
            .collect();
        let mut pruned = RunoutFollow::new(&[1, 2]);
        for (t0, t1, cols) in &steps {
            let z: Vec<f64> = cols
                .chunks_exact(2)
                .map(|sc| sc[0].bound().hypot(sc[1].bound()))
                .collect();
            pruned.record(cols, &z, *t0, *t1);
        }
        pruned.compact();
        let kept = pruned.steps.len();
        pruned.finish();
        // Every step sampled at 65 instants and refined by golden section
        // around its best sample to 1e-9 of the step.
        for (i, m) in [1usize, 2].into_iter().enumerate() {
            let f = |cols: &[Hermite], t: f64| {
                let (s, c) = columns_at(&cols[..2 * m], t);
                mean_abs(&s, &c)
            };
            let every = steps
                .iter()
                .map(|(t0, t1, cols)| {
                    let h = (t1 - t0) / 64.0;
                    let k: usize = (0..=64)
                        .max_by(|&a, &b| f(cols, t0 + h * a as f64).total_cmp(&f(cols, t0 + h * b as f64)))
                        .unwrap();
                    let (a, b) = (t0 + h * k.saturating_sub(1) as f64, t0 + h * (k + 1).min(64) as f64);
                    crate::golden::maximise(a, b, 1e-9 * (t1 - t0), |t| f(cols, t)).1
                })
                .fold(f64::NEG_INFINITY, f64::max);
            let (got, _) = pruned.best[i];
            // the refinement to 1e-3 of the step leaves the value within ~1e-7
            assert!((got - every).abs() < 1e-7 * every, "M = {m}: {got} vs {every}");
        }
        assert!(kept < steps.len() / 2, "{kept} of {} steps kept", steps.len());
    }

    /// The worst shape of a single order is a square wave: its fundamental
    /// has amplitude (½)(4/π) = 2/π per unit TIR, in phase with K; and the
    /// shape's response Σ a S + b C is F (the bound is reached).
    #[test]
    fn the_worst_shape_reaches_the_bound() {
        let h = worst_shape(&[3.0], &[4.0]);
        let (a, b) = h[0];
        assert!((a.hypot(b) - std::f64::consts::FRAC_2_PI).abs() < 1e-13);
        assert!((b.atan2(a) - 4.0_f64.atan2(3.0)).abs() < 1e-12);
        let (s, c) = ([0.3, -1.2, 0.7, 0.05], [1.1, 0.2, -0.6, 0.8]);
        let h = worst_shape(&s, &c);
        let y: f64 = h
            .iter()
            .zip(s.iter().zip(&c))
            .map(|((a, b), (sm, cm))| a * sm + b * cm)
            .sum();
        assert!((y - mean_abs(&s, &c)).abs() < 1e-12, "{y} vs {}", mean_abs(&s, &c));
    }

    /// Against a fine midpoint sum on a polynomial with many zeros.
    #[test]
    fn the_mean_absolute_value_matches_a_fine_quadrature() {
        let s = [0.3, -1.2, 0.7, 0.05, -0.4, 0.9];
        let c = [1.1, 0.2, -0.6, 0.8, 0.3, -0.25];
        let n = 2_000_000;
        let fine: f64 = (0..n)
            .map(|i| kernel(&s, &c, std::f64::consts::TAU * (i as f64 + 0.5) / n as f64).abs())
            .sum::<f64>()
            / n as f64;
        let v = mean_abs(&s, &c);
        assert!((v - fine).abs() < 1e-9 * fine, "{v} vs {fine}");
    }
}
