//! Cubic Hermite interpolation of a scalar signal over one step, from its
//! values and rates at both ends (dense output of order 3, error
//! ≈ (ωh)⁴/384 of the amplitude for content at ω).

/// p(s) = a s³ + b s² + c s + d on s ∈ [0, 1], t = t0 + s h.
#[derive(Debug, Clone, Copy)]
pub struct Cubic {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    t0: f64,
    h: f64,
}

impl Cubic {
    /// From m(t0) = m0, m'(t0) = r0, m(t1) = m1, m'(t1) = r1.
    pub fn new(t0: f64, m0: f64, r0: f64, t1: f64, m1: f64, r1: f64) -> Self {
        let h = t1 - t0;
        Cubic {
            a: 2.0 * (m0 - m1) + h * (r0 + r1),
            b: 3.0 * (m1 - m0) - h * (2.0 * r0 + r1),
            c: h * r0,
            d: m0,
            t0,
            h,
        }
    }

    /// p ≡ 0 over [t0, t1].
    pub fn zero(t0: f64, t1: f64) -> Self {
        Cubic {
            a: 0.0,
            b: 0.0,
            c: 0.0,
            d: 0.0,
            t0,
            h: t1 - t0,
        }
    }

    /// k·p.
    pub fn scaled(&self, k: f64) -> Self {
        Cubic {
            a: k * self.a,
            b: k * self.b,
            c: k * self.c,
            d: k * self.d,
            ..*self
        }
    }

    /// p + q of two cubics over the same step.
    pub fn plus(&self, q: &Cubic) -> Self {
        Cubic {
            a: self.a + q.a,
            b: self.b + q.b,
            c: self.c + q.c,
            d: self.d + q.d,
            ..*self
        }
    }

    /// Value at time t.
    pub fn at(&self, t: f64) -> f64 {
        let s = (t - self.t0) / self.h;
        ((self.a * s + self.b) * s + self.c) * s + self.d
    }

    /// max |p| over the step and the time where it occurs.
    pub fn max_abs(&self) -> (f64, f64) {
        let mut best = (self.d.abs(), 0.0);
        let mut consider = |s: f64| {
            if (0.0..=1.0).contains(&s) {
                let v = (((self.a * s + self.b) * s + self.c) * s + self.d).abs();
                if v > best.0 {
                    best = (v, s);
                }
            }
        };
        consider(1.0);
        // p'(s) = 3a s² + 2b s + c = 0
        let (qa, qb, qc) = (3.0 * self.a, 2.0 * self.b, self.c);
        if qa.abs() > 1e-300 {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc >= 0.0 {
                let r = disc.sqrt();
                let q = -0.5 * (qb + qb.signum() * r);
                if q != 0.0 {
                    consider(q / qa);
                    consider(qc / q);
                }
            }
        } else if qb.abs() > 1e-300 {
            consider(-qc / qb);
        }
        (best.0, self.t0 + best.1 * self.h)
    }
}

use crate::model::excitation::EndMotion;

/// The cubic Hermite interpolant of a midpoint signal over one step, from
/// the states and end motions at both ends; `value(y, e)` and `rate(y, ė)`
/// give the midpoint and its rate of a state.
#[allow(clippy::too_many_arguments)]
pub fn midspan_cubic(
    t0: f64,
    y0: &[f64],
    e0: &EndMotion,
    t1: f64,
    y1: &[f64],
    e1: &EndMotion,
    value: impl Fn(&[f64], f64) -> f64,
    rate: impl Fn(&[f64], f64) -> f64,
) -> Cubic {
    Cubic::new(
        t0,
        value(y0, e0.e),
        rate(y0, e0.ed),
        t1,
        value(y1, e1.e),
        rate(y1, e1.ed),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_and_finds_its_extremum() {
        // m(t) = (t − 1)³ − 3(t − 1) on [0, 3]: extrema at t = 0 and 2.
        let m = |t: f64| (t - 1.0).powi(3) - 3.0 * (t - 1.0);
        let r = |t: f64| 3.0 * (t - 1.0).powi(2) - 3.0;
        let p = Cubic::new(0.5, m(0.5), r(0.5), 2.5, m(2.5), r(2.5));
        for t in [0.5, 1.0, 1.7, 2.5] {
            assert!((p.at(t) - m(t)).abs() < 1e-12);
        }
        let (v, t) = p.max_abs();
        assert!((v - 2.0).abs() < 1e-12 && (t - 2.0).abs() < 1e-9, "{v} at {t}");
    }

    #[test]
    fn sine_peak_inside_a_step_is_not_missed() {
        let w = 2.0;
        let (t0, t1) = (0.6, 0.95); // peak of sin(2t) at π/4 ≈ 0.785
        let p = Cubic::new(
            t0,
            (w * t0).sin(),
            w * (w * t0).cos(),
            t1,
            (w * t1).sin(),
            w * (w * t1).cos(),
        );
        let (v, t) = p.max_abs();
        // The documented error bound (ωh)⁴/384 of the amplitude.
        let bound = (w * (t1 - t0)).powi(4) / 384.0;
        assert!((v - 1.0).abs() < 1.5 * bound, "{v}, bound {bound}");
        assert!((t - std::f64::consts::FRAC_PI_4).abs() < 1e-2);
    }
}
