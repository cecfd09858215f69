//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hoist::model::catenary::{Catenary, OperatingPoint};
use hoist::model::excitation::EndMotion;
use hoist::solve::hermite::Cubic;
use hoist::solve::{Dop853, Stats, StepObserver, Tolerances};
use std::path::{Path, PathBuf};

/// Path of a bundled study.
pub fn study_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

/// Text of a bundled study.
pub fn study_text(name: &str) -> String {
    std::fs::read_to_string(study_path(name)).unwrap()
}

/// A harmonic sheave-end motion e = A sin(Ωt).
pub fn harmonic(a: f64, omega: f64, t: f64) -> EndMotion {
    EndMotion {
        e: a * (omega * t).sin(),
        ed: a * omega * (omega * t).cos(),
        edd: -a * omega * omega * (omega * t).sin(),
    }
}

/// Records max |y(L/2)| over the Hermite interpolant of every step.
pub struct MidspanMax<'a, F: Fn(f64) -> EndMotion> {
    pub cat: &'a Catenary,
    pub end: F,
    pub max_abs: f64,
}

impl<F: Fn(f64) -> EndMotion> StepObserver for MidspanMax<'_, F> {
    fn accepted(&mut self, t0: f64, y0: &[f64], _: &[f64], t1: f64, y1: &[f64], _: &[f64]) {
        let (e0, e1) = ((self.end)(t0), (self.end)(t1));
        let p = Cubic::new(
            t0,
            self.cat.midspan(y0, e0.e),
            self.cat.midspan_rate(y0, e0.ed),
            t1,
            self.cat.midspan(y1, e1.e),
            self.cat.midspan_rate(y1, e1.ed),
        );
        self.max_abs = self.max_abs.max(p.max_abs().0);
    }
}

/// Integrate a catenary at constant c² and V with a harmonic end motion
/// from `y` over [t0, t1]; returns max |y(L/2)| over that window.
#[allow(clippy::too_many_arguments)]
pub fn run_harmonic(
    cat: &Catenary,
    c2: f64,
    v: f64,
    a: f64,
    omega: f64,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    rtol: f64,
) -> f64 {
    let n = cat.dim();
    let mut solver = Dop853::new(n);
    let mut atol = vec![rtol * a.max(1e-6); n];
    let w1 = std::f64::consts::PI * c2.sqrt() / cat.length;
    atol[cat.modes..].iter_mut().for_each(|x| *x *= w1);
    let tol = Tolerances { rtol, atol };
    let mut stats = Stats::default();
    let end = |t: f64| harmonic(a, omega, t);
    let mut obs = MidspanMax { cat, end, max_abs: 0.0 };
    let rhs = |t: f64, y: &[f64], dy: &mut [f64]| {
        let op = OperatingPoint {
            c2,
            v,
            ax: 0.0,
            end: harmonic(a, omega, t),
        };
        cat.derivative(&op, y, dy)
    };
    let hmax = 0.1 * 2.0 * std::f64::consts::PI / omega.max(w1);
    solver
        .integrate(rhs, t0, t1, y, None, hmax, &tol, &mut stats, &mut obs)
        .unwrap();
    obs.max_abs
}
