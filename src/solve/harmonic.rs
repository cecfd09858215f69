//! The catenary at a fixed operating point (constant tension and rope
//! speed) under a harmonic end motion e = A sin(Ωt): the time-domain
//! counterpart of the closed forms of docs/model.md eqs. (35)–(36), used by the
//! amplitude–frequency curve (P16 Fig. 19b) and the tests.

use super::dop853::{Dop853, Stats, StepObserver, Tolerances};
use super::hermite::midspan_interpolant;
use crate::error::Result;
use crate::model::catenary::{Catenary, OperatingPoint};
use crate::model::excitation::EndMotion;
use std::f64::consts::PI;

/// A fixed operating point with a harmonic end motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// c² = T/ρ [m²/s²].
    pub c2: f64,
    /// Axial rope speed V [m/s].
    pub v: f64,
    /// End amplitude A [m].
    pub amplitude: f64,
    /// Excitation angular frequency Ω [rad/s].
    pub omega: f64,
}

impl Harmonic {
    /// e, ė, ë at time t.
    pub fn end(&self, t: f64) -> EndMotion {
        let (s, c) = (self.omega * t).sin_cos();
        let a = self.amplitude;
        EndMotion {
            e: a * s,
            ed: a * self.omega * c,
            edd: -a * self.omega * self.omega * s,
        }
    }

    /// Closed-form steady-state midspan amplitude |Y(L/2)| [m] of the
    /// continuous undamped moving string (docs/model.md eq. (36)):
    /// A / |2 cos(Ω c L / (2(c² − V²)))|.
    pub fn steady_midspan(&self, length: f64) -> f64 {
        let c = self.c2.sqrt();
        let arg = self.omega * c * length / (2.0 * (self.c2 - self.v * self.v));
        self.amplitude / (2.0 * arg.cos()).abs()
    }
}

struct MaxObserver<'a> {
    cat: &'a Catenary,
    h: &'a Harmonic,
    max_abs: f64,
}

impl StepObserver for MaxObserver<'_> {
    fn accepted(&mut self, t0: f64, y0: &[f64], f0: &[f64], t1: f64, y1: &[f64], f1: &[f64]) {
        let cat = self.cat;
        let p = midspan_interpolant(
            t0,
            (y0, f0),
            &self.h.end(t0),
            t1,
            (y1, f1),
            &self.h.end(t1),
            None,
            |y, e| cat.midspan(y, e),
            |y, ed| cat.midspan_rate(y, ed),
        );
        if let Some((v, _)) = p.max_abs_above(self.max_abs) {
            self.max_abs = v;
        }
    }
}

/// Integrate from state `y` over [t0, t1] and return max |y(L/2)| over
/// that window [m]; `y` holds the final state.
pub fn max_midspan(
    cat: &Catenary,
    h: &Harmonic,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    rtol: f64,
    stats: &mut Stats,
) -> Result<f64> {
    let n = cat.dim();
    let w1 = PI * h.c2.sqrt() / cat.length;
    let mut atol = vec![rtol * h.amplitude.max(1e-6); n];
    for (m, a) in atol[cat.modes..].iter_mut().enumerate() {
        *a *= w1 * (m + 1) as f64;
    }
    let tol = Tolerances { rtol, atol };
    let mut obs = MaxObserver { cat, h, max_abs: 0.0 };
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        let op = OperatingPoint {
            c2: h.c2,
            v: h.v,
            ax: 0.0,
            end: h.end(t),
        };
        cat.derivative(&op, y, dy)
    };
    let hmax = 0.1 * 2.0 * PI / h.omega.max(w1);
    let mut solver = Dop853::new(n);
    solver.integrate(rhs, t0, t1, y, None, hmax, &tol, stats, &mut obs)?;
    Ok(obs.max_abs)
}
