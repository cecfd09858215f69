//! Hermite interpolation of a scalar signal over one step (docs/model.md
//! eq. (33b)): quintic from its values, rates and accelerations at both
//! ends (dense output of order 5, error ≈ (ωh)⁶/46 080 of the amplitude
//! for content at ω), septic where the jerks are known too (the exact
//! constant-speed stage, eq. (33d); error ≈ (ωh)⁸/10 321 920).
//!
//! The accelerations come free: the integrator has the state derivative at
//! both ends of every step, and the second derivative of a linear
//! functional of the positions is the same functional of the derivative's
//! velocity half.

/// The largest coefficient count (degree 7).
const COEFFS: usize = 8;

/// p(s) = Σ c_k s^k, k = 0 … 7, on s ∈ [0, 1], t = t0 + s h (the
/// coefficients above the interpolant's degree are zero).
#[derive(Debug, Clone, Copy)]
pub struct Hermite {
    c: [f64; COEFFS],
    t0: f64,
    h: f64,
}

/// The value, rate and acceleration of a signal at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub struct Jet {
    /// The value p of the signal.
    pub value: f64,
    /// Its rate dp/dt [signal unit/s].
    pub rate: f64,
    /// Its acceleration d²p/dt² [signal unit/s²].
    pub acc: f64,
}

impl Hermite {
    /// The quintic from the jets of the signal at t0 and t1.
    pub fn new(t0: f64, a: Jet, t1: f64, b: Jet) -> Self {
        let h = t1 - t0;
        let (c0, c1, c2) = (a.value, a.rate * h, 0.5 * a.acc * h * h);
        // p(1), p'(1), p''(1) less the part of c0 + c1 s + c2 s².
        let d = b.value - (c0 + c1 + c2);
        let e = b.rate * h - (c1 + 2.0 * c2);
        let f = b.acc * h * h - 2.0 * c2;
        Hermite {
            c: [
                c0,
                c1,
                c2,
                10.0 * d - 4.0 * e + 0.5 * f,
                -15.0 * d + 7.0 * e - f,
                6.0 * d - 3.0 * e + 0.5 * f,
                0.0,
                0.0,
            ],
            t0,
            h,
        }
    }

    /// The septic from the jets and the jerks `ja`, `jb` (third time
    /// derivatives) of the signal at t0 and t1.
    pub fn septic(t0: f64, a: Jet, ja: f64, t1: f64, b: Jet, jb: f64) -> Self {
        let h = t1 - t0;
        let (c0, c1, c2, c3) = (a.value, a.rate * h, 0.5 * a.acc * h * h, ja * h * h * h / 6.0);
        // p(1), p'(1), p''(1), p'''(1) less the part of c0 + … + c3 s³.
        let d0 = b.value - (c0 + c1 + c2 + c3);
        let d1 = b.rate * h - (c1 + 2.0 * c2 + 3.0 * c3);
        let d2 = b.acc * h * h - (2.0 * c2 + 6.0 * c3);
        let d3 = jb * h * h * h - 6.0 * c3;
        // The inverse of [[1, 1, 1, 1], [4, 5, 6, 7], [12, 20, 30, 42],
        // [24, 60, 120, 210]] (the conditions on c4 … c7).
        Hermite {
            c: [
                c0,
                c1,
                c2,
                c3,
                35.0 * d0 - 15.0 * d1 + 2.5 * d2 - d3 / 6.0,
                -84.0 * d0 + 39.0 * d1 - 7.0 * d2 + 0.5 * d3,
                70.0 * d0 - 34.0 * d1 + 6.5 * d2 - 0.5 * d3,
                -20.0 * d0 + 10.0 * d1 - 2.0 * d2 + d3 / 6.0,
            ],
            t0,
            h,
        }
    }

    /// p ≡ 0 over [t0, t1].
    pub fn zero(t0: f64, t1: f64) -> Self {
        Hermite {
            c: [0.0; COEFFS],
            t0,
            h: t1 - t0,
        }
    }

    /// k·p.
    pub fn scaled(&self, k: f64) -> Self {
        Hermite {
            c: self.c.map(|c| k * c),
            ..*self
        }
    }

    /// p + q of two interpolants over the same step.
    pub fn plus(&self, q: &Hermite) -> Self {
        Hermite {
            c: std::array::from_fn(|i| self.c[i] + q.c[i]),
            ..*self
        }
    }

    /// The derivative dp/dt over the same step (a polynomial of one degree
    /// less).
    pub fn derivative(&self) -> Self {
        Hermite {
            c: std::array::from_fn(|k| {
                if k + 1 < COEFFS {
                    (k + 1) as f64 * self.c[k + 1] / self.h
                } else {
                    0.0
                }
            }),
            ..*self
        }
    }

    /// Value at time t.
    pub fn at(&self, t: f64) -> f64 {
        horner(&self.c, (t - self.t0) / self.h)
    }

    /// An upper bound of |p| over the step (s ∈ [0, 1]): the largest
    /// |β_k| of p in the Bernstein basis of its degree n (5 for a quintic,
    /// else 7), β_k = Σ_{j≤k} C(k, j)/C(n, j) c_j. p is a convex
    /// combination of the β_k on [0, 1], so the bound holds, and max|β_k| is
    /// never above Σ|c_k| (each weight is at most 1) — far below it when the
    /// step's terms cancel. The margin 1e-12·max|β_k| + 16ε·Σ|c_k| covers
    /// the rounding of the β_k and of an evaluation of p (both of the order
    /// of ε·Σ|c_k|, whatever the cancellation); a coefficient that is not a
    /// number makes the bound NaN, and a NaN bound skips no step (no
    /// comparison with it holds).
    pub fn bound(&self) -> f64 {
        let rows: &[[f64; COEFFS]] = if self.c[6] == 0.0 && self.c[7] == 0.0 {
            &BERNSTEIN_5
        } else {
            &BERNSTEIN_7
        };
        let top = rows
            .iter()
            .map(|w| w.iter().zip(&self.c).map(|(w, c)| w * c).sum::<f64>().abs())
            .fold(0.0, f64::max);
        let sum: f64 = self.c.iter().map(|c| c.abs()).sum();
        top * (1.0 + 1e-12) + 16.0 * f64::EPSILON * sum
    }

    /// [`Hermite::max_abs`] if it exceeds `best`; most steps lie well below
    /// the maximum so far, and [`Hermite::bound`] says so without the roots.
    pub fn max_abs_above(&self, best: f64) -> Option<(f64, f64)> {
        if self.bound() <= best {
            return None;
        }
        let (v, t) = self.max_abs();
        (v > best).then_some((v, t))
    }

    /// max |p| over the step and the time where it occurs: at an end or at
    /// a root of p' (found by [`unit_roots`]).
    pub fn max_abs(&self) -> (f64, f64) {
        let mut best = (self.c[0].abs(), 0.0);
        let mut consider = |s: f64| {
            let v = horner(&self.c, s).abs();
            if v > best.0 {
                best = (v, s);
            }
        };
        consider(1.0);
        let d: [f64; COEFFS - 1] = std::array::from_fn(|k| (k + 1) as f64 * self.c[k + 1]);
        let mut roots = [0.0; COEFFS - 1];
        let count = unit_roots(&d, &mut roots);
        for &s in &roots[..count] {
            consider(s);
        }
        (best.0, self.t0 + best.1 * self.h)
    }
}

/// The monomial-to-Bernstein weights of degree `N` (`N` + 1 rows; row k
/// holds C(k, j)/C(N, j) for j ≤ k, zeros elsewhere).
const fn bernstein<const R: usize>() -> [[f64; COEFFS]; R] {
    let n = R - 1;
    let mut w = [[0.0; COEFFS]; R];
    let mut k = 0;
    while k <= n {
        let mut j = 0;
        while j <= k {
            w[k][j] = binomial(k, j) / binomial(n, j);
            j += 1;
        }
        k += 1;
    }
    w
}

/// C(n, k) as a float (exact for the small n used here).
const fn binomial(n: usize, k: usize) -> f64 {
    let mut r = 1.0;
    let mut i = 0;
    while i < k {
        r = r * (n - i) as f64 / (i + 1) as f64;
        i += 1;
    }
    r
}

/// [`bernstein`] of degrees 5 (quintics) and 7 (septics).
const BERNSTEIN_5: [[f64; COEFFS]; 6] = bernstein::<6>();
const BERNSTEIN_7: [[f64; COEFFS]; 8] = bernstein::<8>();

/// Σ c_k s^k.
fn horner(c: &[f64], s: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * s + ck)
}

/// The real roots in (0, 1) of the polynomial Σ c_k s^k (degree ≤ 6) into
/// `out`, returning their count. The roots of the derivative split [0, 1]
/// into pieces on which the polynomial is monotone; a piece whose ends
/// differ in sign holds one root, found by bisection to 1e-12.
fn unit_roots(c: &[f64], out: &mut [f64]) -> usize {
    let deg = match c.iter().rposition(|&v| v != 0.0) {
        Some(d) => d,
        None => return 0,
    };
    if deg == 0 {
        return 0;
    }
    let mut ends = [0.0; COEFFS];
    let mut n_ends = 1;
    if deg > 1 {
        let d: [f64; COEFFS - 1] = std::array::from_fn(|k| if k < deg { (k + 1) as f64 * c[k + 1] } else { 0.0 });
        let mut crit = [0.0; COEFFS - 1];
        let m = unit_roots(&d[..deg], &mut crit);
        ends[1..=m].copy_from_slice(&crit[..m]);
        n_ends += m;
    }
    ends[n_ends] = 1.0;
    n_ends += 1;
    let c = &c[..=deg];
    let mut count = 0;
    for w in ends[..n_ends].windows(2) {
        let (mut a, mut b) = (w[0], w[1]);
        let (fa, fb) = (horner(c, a), horner(c, b));
        if fa == 0.0 && a > 0.0 {
            out[count] = a;
            count += 1;
            continue;
        }
        if fa * fb >= 0.0 {
            continue;
        }
        let rising = fb > fa;
        while b - a > 1e-12 {
            let mid = 0.5 * (a + b);
            if (horner(c, mid) < 0.0) == rising {
                a = mid;
            } else {
                b = mid;
            }
        }
        out[count] = 0.5 * (a + b);
        count += 1;
    }
    count
}

use crate::model::excitation::EndMotion;

/// The Hermite interpolant of a midpoint signal over one step, from the
/// states y, their derivatives f and the end motions at both ends;
/// `value(y, e)` gives the midpoint of a state and `rate(y, ė)` its rate
/// (from the velocity half of y), so `rate(f, ë)` is its acceleration. A
/// quintic, or the septic when the signal's jerks at both ends are given.
#[allow(clippy::too_many_arguments)]
pub fn midspan_interpolant(
    t0: f64,
    (y0, f0): (&[f64], &[f64]),
    e0: &EndMotion,
    t1: f64,
    (y1, f1): (&[f64], &[f64]),
    e1: &EndMotion,
    jerks: Option<(f64, f64)>,
    value: impl Fn(&[f64], f64) -> f64,
    rate: impl Fn(&[f64], f64) -> f64,
) -> Hermite {
    let jet = |y: &[f64], f: &[f64], e: &EndMotion| Jet {
        value: value(y, e.e),
        rate: rate(y, e.ed),
        acc: rate(f, e.edd),
    };
    let (a, b) = (jet(y0, f0, e0), jet(y1, f1, e1));
    match jerks {
        Some((ja, jb)) => Hermite::septic(t0, a, ja, t1, b, jb),
        None => Hermite::new(t0, a, t1, b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn jet(m: impl Fn(f64) -> f64, r: impl Fn(f64) -> f64, a: impl Fn(f64) -> f64, t: f64) -> Jet {
        Jet {
            value: m(t),
            rate: r(t),
            acc: a(t),
        }
    }

    #[test]
    fn reproduces_a_quintic_and_finds_its_extrema() {
        // m(t) = u⁵ − 5u³ + 4u with u = t − 1: three interior extrema on
        // the step, the largest |m| at u ≈ 1.644.
        let m = |t: f64| {
            let u = t - 1.0;
            u.powi(5) - 5.0 * u.powi(3) + 4.0 * u
        };
        let r = |t: f64| {
            let u = t - 1.0;
            5.0 * u.powi(4) - 15.0 * u * u + 4.0
        };
        let a = |t: f64| {
            let u = t - 1.0;
            20.0 * u.powi(3) - 30.0 * u
        };
        // Not symmetric about t = 1 (m is odd about it), so the largest |m|
        // is at one extremum only.
        let (t0, t1) = (-0.3, 2.9);
        let p = Hermite::new(t0, jet(m, r, a, t0), t1, jet(m, r, a, t1));
        for t in [-0.3, 0.0, 0.7, 1.3, 2.9] {
            assert!((p.at(t) - m(t)).abs() < 1e-11, "{} vs {}", p.at(t), m(t));
        }
        // The largest |m| on [t0, t1]: at an interior root of m' or an end,
        // by brute force on a fine grid.
        let fine = (0..=200_000)
            .map(|i| t0 + (t1 - t0) * i as f64 / 200_000.0)
            .map(|t| (m(t).abs(), t))
            .fold((0.0, 0.0), |b, x| if x.0 > b.0 { x } else { b });
        let (v, t) = p.max_abs();
        assert!(
            (v - fine.0).abs() < 1e-9 && (t - fine.1).abs() < 1e-4,
            "{v} at {t}, grid {fine:?}"
        );
    }

    #[test]
    fn finds_every_root_in_the_unit_interval() {
        // (s − 0.1)(s − 0.35)(s − 0.6)(s − 0.9)(s − 1.7)
        let rs = [0.1, 0.35, 0.6, 0.9, 1.7];
        let mut c = vec![1.0];
        for r in rs {
            let mut next = vec![0.0; c.len() + 1];
            for (k, ck) in c.iter().enumerate() {
                next[k] -= r * ck;
                next[k + 1] += ck;
            }
            c = next;
        }
        let mut out = [0.0; 5];
        let n = unit_roots(&c, &mut out);
        assert_eq!(n, 4, "{:?}", &out[..n]);
        for (got, want) in out[..n].iter().zip(rs) {
            assert!((got - want).abs() < 1e-10, "{got} vs {want}");
        }
    }

    /// The Bernstein bound holds over the whole step (dense samples), is
    /// never above Σ|c_k| (but for its rounding margin), and on a step of cos(ωt) around its peak with
    /// ωh = 1 (terms that cancel) is within 3 % of the maximum, where Σ|c_k|
    /// is over 80 % above it.
    #[test]
    fn the_bernstein_bound_holds_and_is_tight() {
        for seed in 0..200u32 {
            let c: [f64; COEFFS] = std::array::from_fn(|k| {
                let x = ((seed * 37 + k as u32 * 101) % 97) as f64 / 48.5 - 1.0;
                if seed % 2 == 0 && k >= 6 {
                    0.0
                } else {
                    x * 10f64.powi(-(k as i32 % 3))
                }
            });
            let p = Hermite { c, t0: 0.0, h: 1.0 };
            let sampled = (0..=2000)
                .map(|i| horner(&c, i as f64 / 2000.0).abs())
                .fold(0.0, f64::max);
            let sum: f64 = c.iter().map(|x| x.abs()).sum();
            assert!(p.bound() >= sampled, "seed {seed}: {} < {sampled}", p.bound());
            assert!(p.bound() <= sum * (1.0 + 2e-12), "seed {seed}");
        }
        let (w, t0, t1) = (1.0, -0.5, 0.5);
        let m = |t: f64| (w * t).cos();
        let r = |t: f64| -w * (w * t).sin();
        let a = |t: f64| -w * w * (w * t).cos();
        let p = Hermite::new(t0, jet(m, r, a, t0), t1, jet(m, r, a, t1));
        let sum: f64 = p.c.iter().map(|x| x.abs()).sum();
        assert!(p.bound() < 1.03 && sum > 1.8, "bound {}, Σ|c| {sum}", p.bound());
        // A coefficient that is not a number skips no step.
        let mut c = p.c;
        c[3] = f64::NAN;
        let bad = Hermite { c, ..p };
        assert!(bad.bound().is_nan());
    }

    #[test]
    fn sine_peak_inside_a_step_is_not_missed() {
        let w = 2.0;
        let (t0, t1) = (0.6, 0.95); // peak of sin(2t) at π/4 ≈ 0.785
        let m = |t: f64| (w * t).sin();
        let r = |t: f64| w * (w * t).cos();
        let a = |t: f64| -w * w * (w * t).sin();
        let p = Hermite::new(t0, jet(m, r, a, t0), t1, jet(m, r, a, t1));
        let (v, t) = p.max_abs();
        assert!(p.bound() >= v && p.max_abs_above(v).is_none() && p.max_abs_above(0.9 * v) == Some((v, t)));
        // The documented error bound (ωh)⁶/46 080 of the amplitude.
        let bound = (w * (t1 - t0)).powi(6) / 46_080.0;
        assert!((v - 1.0).abs() < 1.5 * bound, "{v}, bound {bound}");
        assert!((t - std::f64::consts::FRAC_PI_4).abs() < 1e-3, "{t}");
    }

    #[test]
    fn interpolation_error_falls_as_the_sixth_power_of_the_step() {
        let w = 3.0;
        let m = |t: f64| (w * t).sin();
        let r = |t: f64| w * (w * t).cos();
        let a = |t: f64| -w * w * (w * t).sin();
        let err = |h: f64| {
            let p = Hermite::new(0.2, jet(m, r, a, 0.2), 0.2 + h, jet(m, r, a, 0.2 + h));
            (0..=100)
                .map(|i| 0.2 + h * i as f64 / 100.0)
                .map(|t| (p.at(t) - m(t)).abs())
                .fold(0.0, f64::max)
        };
        let order = (err(0.4) / err(0.2)).log2();
        assert!((5.6..6.4).contains(&order), "observed order {order}");
    }

    /// The septic from value, rate, acceleration and jerk at both ends
    /// reproduces any polynomial of degree 7, and finds its extrema.
    #[test]
    fn septic_reproduces_a_septic() {
        let c = [0.3, -1.2, 0.7, 2.0, -0.4, 1.1, -0.8, 0.25];
        let d = |k: usize, t: f64| -> f64 {
            // the k-th derivative of Σ c_i t^i
            (k..8)
                .map(|i| c[i] * ((i - k + 1)..=i).map(|x| x as f64).product::<f64>() * t.powi((i - k) as i32))
                .sum()
        };
        let at = |t: f64| Jet {
            value: d(0, t),
            rate: d(1, t),
            acc: d(2, t),
        };
        let (t0, t1) = (-1.1, 1.9);
        let p = Hermite::septic(t0, at(t0), d(3, t0), t1, at(t1), d(3, t1));
        for i in 0..=20 {
            let t = t0 + (t1 - t0) * i as f64 / 20.0;
            assert!(
                (p.at(t) - d(0, t)).abs() < 1e-11 * (1.0 + d(0, t).abs()),
                "{t}: {} vs {}",
                p.at(t),
                d(0, t)
            );
        }
        let fine = (0..=300_000)
            .map(|i| t0 + (t1 - t0) * i as f64 / 300_000.0)
            .map(|t| (d(0, t).abs(), t))
            .fold((0.0, 0.0), |b, x| if x.0 > b.0 { x } else { b });
        let (v, t) = p.max_abs();
        assert!(
            (v - fine.0).abs() < 1e-9 * fine.0 && (t - fine.1).abs() < 1e-4,
            "{v} at {t}, grid {fine:?}"
        );
    }

    /// The septic's error for a sinusoid falls as the eighth power of the
    /// step and is within its bound (ωh)⁸/10 321 920.
    #[test]
    fn septic_error_falls_as_the_eighth_power_of_the_step() {
        let w = 3.0;
        let m = |t: f64| (w * t).sin();
        let r = |t: f64| w * (w * t).cos();
        let a = |t: f64| -w * w * (w * t).sin();
        let j = |t: f64| -w * w * w * (w * t).cos();
        let err = |h: f64| {
            let (t0, t1) = (0.2, 0.2 + h);
            let p = Hermite::septic(t0, jet(m, r, a, t0), j(t0), t1, jet(m, r, a, t1), j(t1));
            (0..=200)
                .map(|i| t0 + h * i as f64 / 200.0)
                .map(|t| (p.at(t) - m(t)).abs())
                .fold(0.0, f64::max)
        };
        let order = (err(0.6) / err(0.3)).log2();
        assert!((7.6..8.4).contains(&order), "observed order {order}");
        for h in [0.1, 0.3, 0.6] {
            let bound = (w * h).powi(8) / 10_321_920.0;
            assert!(err(h) <= bound, "h = {h}: error {} above the bound {bound}", err(h));
        }
    }
}
