//! Where the friction-hoist design search looks first (docs/model.md §12,
//! the design search's seeds): the designs at which a wobble order's line
//! f = m·v/(2πR) meets a catenary frequency f_n = n(c² − V²)/(2cL_c)
//! (eq. (21); eq. (66) with the bending stiffness) at an edge of the judged load range — a crossing entering or
//! leaving the operating range — at constant speed (the resonance map's
//! steady-speed crossings), at the end of the accelerating stage and at the
//! start of the decelerating one (at full speed, with those stages'
//! tensions: where a crossing passed during the stage enters or leaves
//! it), on the crossing itself and on the edges of its resonance margin
//! band, f/f_n = 1 ± margin, all at zero added preload.
//!
//! The amplitude changes fastest near these designs, and a passing window
//! between two crossings can be narrower than the grid's spacing. When the
//! grid holds no passing design, the seeds are evaluated before the search
//! concludes that nothing passes ([`crate::optimize::refine::search`]): a
//! window bounded by crossings is then probed at its edges, and a seed that
//! passes starts the refinement there. When the grid holds a passing design
//! the seeds are not needed: every cell that could hold a cheaper one is
//! refined to the resolution anyway, and no evaluation is skipped because
//! of them.

use crate::model::drive::{Case, Drive};
use crate::model::excitation::order_frequency_hz;
use crate::optimize::design::{self as dz, Space, Variable};
use crate::study::Study;

/// Catenary modes whose crossings seed the search (those of the resonance map).
const MODES: u32 = crate::sweep::resonance::MODES;

/// Samples of the root axis on which the crossings are bracketed.
const SAMPLES: usize = 64;

/// One seed: a design on a crossing edge.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Seed {
    /// Wobble order m.
    pub order: u32,
    /// Catenary mode n.
    pub mode: u32,
    /// The edge of the judged load range the crossing sits at [kg] (at zero added preload).
    pub load_kg: f64,
    /// Where in the cycle: "constant speed", "end of acceleration" or "start of deceleration".
    pub stage: &'static str,
    /// f/f_n there: 1 on the crossing, 1 ± margin on its band's edges.
    pub ratio: f64,
    /// The searched variables there, in the order of the design space, in
    /// the units of [`Variable::label`].
    pub at: Vec<f64>,
}

/// An instant of the cycle, by name: the end of the last stage of held
/// acceleration before the top-speed stage, the top-speed stage's start,
/// the start of the first stage of held deceleration after it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Instant {
    EndOfAcceleration,
    ConstantSpeed,
    StartOfDeceleration,
}

impl Instant {
    fn name(self) -> &'static str {
        match self {
            Instant::EndOfAcceleration => "end of acceleration",
            Instant::ConstantSpeed => "constant speed",
            Instant::StartOfDeceleration => "start of deceleration",
        }
    }

    /// The stage k and the time t [s] of this instant in `profile` (for the
    /// trapezoid: the end of stage 0, the start of stage 1, the start of
    /// stage 2; for a jerk-limited profile the held accelerations, where
    /// the tension differs most from the top speed's).
    fn at(self, profile: &crate::model::motion::Profile) -> (usize, f64) {
        let (top, last_top) = profile.top_speed_phase();
        let stages = profile.stages();
        let held = |k: &usize| stages[*k].jerk == 0.0 && stages[*k].a != 0.0;
        match self {
            Instant::EndOfAcceleration => {
                let k = (0..top).rev().find(held).unwrap_or(top.saturating_sub(1));
                (k, stages[k].end)
            }
            Instant::ConstantSpeed => (top, stages[top].start),
            Instant::StartOfDeceleration => {
                // a logged trip has no held stage: the first after its top phase
                let after = (last_top + 1).min(stages.len() - 1);
                let k = (last_top + 1..stages.len())
                    .find(held)
                    .unwrap_or(if after > last_top { after } else { top });
                (k, stages[k].start)
            }
        }
    }
}

/// The three instants of the cycle at which a crossing meets a stage's edge.
const INSTANTS: [Instant; 3] = [
    Instant::EndOfAcceleration,
    Instant::ConstantSpeed,
    Instant::StartOfDeceleration,
];

/// f₁,exc/f₁ at the design `x` [-], the wobble's first order over the
/// catenary's first mode at `load` [kg] and the instant `at` of [`INSTANTS`]
/// (None when the design cannot be built), with each mode's stiffening
/// s_n = f_n/(n f₁) for n = 1 … [`MODES`] (1 for the string; above 1 with
/// the bending stiffness, eq. (66)): order m meets mode n where
/// (m/n)·(f₁,exc/f₁)/s_n = 1.
fn base_ratio(ds: &Study, space: &Space, x: &[f64], load: f64, at: &Instant) -> Option<(f64, Vec<f64>)> {
    let st = dz::apply(ds, &space.design_at(x)).ok()?;
    let drive = Drive::new(
        st.catenary_inputs(),
        &Case {
            payload: load,
            orders: vec![],
        },
    );
    let (k, t) = at.at(&st.profile);
    let f_1 = drive.f1(k, t);
    let f = order_frequency_hz(1, st.profile.max_speed(), st.sheave_radius);
    let stiffening = (1..=MODES)
        .map(|n| {
            if st.high_orders.bending_stiffness == 0.0 {
                1.0
            } else {
                drive.f_n(n, k, t) / (f64::from(n) * f_1)
            }
        })
        .collect();
    (f_1 > 0.0 && f.is_finite()).then(|| (f / f_1, stiffening))
}

/// The seeds of the friction-hoist search over `space` (its variables
/// without the preload) on the design study `ds`, whose load grid is the
/// judged range and whose sweep orders are the judged orders, at zero
/// added preload: the roots in the catenary length (in the speed when the
/// length is not searched) at every grid value of the other variable and
/// at the study's (when inside its bounds), bracketed on [`SAMPLES`]
/// points and bisected; seeds closer than `resolution` on the root axis
/// are merged.
pub fn friction(ds: &Study, space: &Space, grid: &[usize], resolution: &[f64]) -> Vec<Seed> {
    let vars = &space.variables;
    let Some(axis) = vars
        .iter()
        .position(|v| v.0 == Variable::CatenaryLength)
        .or_else(|| vars.iter().position(|v| v.0 == Variable::MaxSpeed))
    else {
        return Vec::new();
    };
    let (Some(&lo_load), Some(&hi_load)) = (ds.sweep.loads.first(), ds.sweep.loads.last()) else {
        return Vec::new();
    };
    // The orders the criterion judges (`design.orders` narrows them).
    let orders: Vec<u32> = ds.sweep.orders.clone();
    let margin = ds.sweep.margin;
    // The other variables at their grid values and the study's.
    let choices: Vec<Vec<f64>> = vars
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != axis)
        .map(|(i, (v, (lo, hi)))| {
            let mut values = if hi > lo {
                crate::grid::linspace(*lo, *hi, grid.get(i).copied().unwrap_or(2).max(2))
            } else {
                vec![*lo]
            };
            let own = v.get(&space.baseline);
            if (*lo..=*hi).contains(&own) {
                values.push(own);
            }
            values
        })
        .collect();
    let others = crate::optimize::refine::product(&choices);
    let (lo, hi) = vars[axis].1;
    let ticks = crate::grid::linspace(lo, hi, SAMPLES + 1);
    let point = |other: &[f64], x: f64| {
        let mut p = other.to_vec();
        p.insert(axis, x);
        p
    };
    let mut seeds: Vec<Seed> = Vec::new();
    for other in &others {
        for load in [lo_load, hi_load] {
            for instant in &INSTANTS {
                let base = |x: f64| base_ratio(ds, space, &point(other, x), load, instant);
                let sampled: Vec<Option<(f64, Vec<f64>)>> = ticks.iter().map(|&x| base(x)).collect();
                for &order in &orders {
                    for mode in 1..=MODES {
                        let scale = f64::from(order) / f64::from(mode);
                        let n = mode as usize - 1;
                        for ratio in [1.0 - margin, 1.0, 1.0 + margin] {
                            let gap = |b: &(f64, Vec<f64>)| scale * b.0 / b.1[n] - ratio;
                            let g = |x: f64| base(x).map(|b| gap(&b));
                            let at_ticks: Vec<Option<f64>> = sampled.iter().map(|b| b.as_ref().map(gap)).collect();
                            for x in roots(&ticks, &at_ticks, &g, resolution[axis]) {
                                seeds.push(Seed {
                                    order,
                                    mode,
                                    load_kg: load,
                                    stage: instant.name(),
                                    ratio,
                                    at: point(other, x),
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    merge(seeds, axis, resolution[axis])
}

/// The roots of `g` on the sampled axis `ticks` (`values` = g there),
/// each bisected to a tenth of `tol`.
fn roots(ticks: &[f64], values: &[Option<f64>], g: &dyn Fn(f64) -> Option<f64>, tol: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 1..ticks.len() {
        let (Some(ga), Some(gb)) = (values[i - 1], values[i]) else {
            continue;
        };
        if ga == 0.0 {
            out.push(ticks[i - 1]);
            continue;
        }
        if ga * gb > 0.0 {
            continue;
        }
        let (mut a, mut b, mut fa) = (ticks[i - 1], ticks[i], ga);
        let mut bracketed = true;
        while bracketed && b - a > 0.1 * tol {
            let m = 0.5 * (a + b);
            match g(m) {
                Some(fm) if fm * fa <= 0.0 => b = m,
                Some(fm) => (a, fa) = (m, fm),
                // A design that cannot be built inside the bracket: no root is claimed.
                None => bracketed = false,
            }
        }
        if bracketed {
            out.push(0.5 * (a + b));
        }
    }
    out
}

/// The seeds with those closer than `tol` on the root axis to one kept
/// before them (with the same other values) left out: one design per
/// place, labelled by the first crossing found there.
fn merge(seeds: Vec<Seed>, axis: usize, tol: f64) -> Vec<Seed> {
    let mut kept: Vec<Seed> = Vec::new();
    for s in seeds {
        let near = kept.iter().any(|k| {
            k.at.iter()
                .zip(&s.at)
                .enumerate()
                .all(|(i, (a, b))| if i == axis { (a - b).abs() < tol } else { a == b })
        });
        if !near {
            kept.push(s);
        }
    }
    kept
}
