//! The multi-variable design search of both hoist kinds (docs/model.md
//! §12): the study's design first, then a grid over the searched variables
//! refined to a stated resolution ([`crate::optimize::refine`]) wherever
//! feasibility changes between neighbouring designs or the cost can still
//! fall below the best found. A variable whose cheapest value follows
//! exactly at each design (a friction hoist's added preload, a drum
//! winder's tolerance) is solved inside the evaluation and not searched.
//!
//! The answer is the cheapest design evaluated feasible. What the
//! resolution guarantees: no cell of the refined grid wider than the
//! resolution can hold a cheaper feasible design, because every such cell
//! was split until its lower bound of the cost (the cost of its point
//! nearest the study's design, eq. (49)) reached the best found. What it
//! does not: a passing window narrower than the resolution between two
//! failing designs can be missed.

use super::design_seeds::Seed;
use crate::optimize::design::{self as dz, Design, DesignStatus, Evaluation, Space, Variable};
use crate::optimize::refine::{self, Axis, Value};
use crate::study::DesignSpec;
use std::collections::HashMap;
use std::sync::Mutex;

/// The contour grid of the multi-variable design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContourGrid {
    /// Grid points per axis (`design.contour_points`).
    pub points_per_axis: usize,
    /// The two variables on the axes (None with fewer than two variables).
    pub axes: Option<[Variable; 2]>,
    /// Values of the first axis variable, in its unit (`Variable::label`).
    pub x: Vec<f64>,
    /// Values of the second axis variable, in its unit.
    pub y: Vec<f64>,
    /// Worst case [mm] at (x[i], y[j]) (NaN: the design could not run).
    pub worst_mm: Vec<Vec<f64>>,
    /// The study's design on the two axes.
    pub baseline: Option<[f64; 2]>,
    /// The other searched variables on this slice of the grid: each at its
    /// grid value nearest the study's (the map is a slice through them).
    pub others_at: Vec<(Variable, f64)>,
}

/// The chosen design checked on the sweep's finer load grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Confirmation {
    /// Load step of the sweep's load grid [kg] (None with a single load).
    pub load_step_kg: Option<f64>,
    /// Worst case of the chosen design on that grid [mm] (None if it could not run).
    pub worst_case_mm: Option<f64>,
    /// With the preload solved at each design: the cheapest added preload on
    /// that grid at the chosen catenary length and speed [kg], to
    /// `design.preload_tolerance_kg` (the recommended preload).
    pub added_preload_kg: Option<f64>,
    /// Why the chosen design could not run on that grid.
    pub error: Option<String>,
    /// The worst case on that grid is at most the threshold.
    pub within_threshold: bool,
}

/// The multi-variable design at one threshold.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignResult {
    /// Amplitude threshold Y_thr of this search [mm].
    pub threshold_mm: f64,
    /// What the optimiser concluded.
    pub status: DesignStatus,
    /// The cheapest design evaluated feasible (None if none is).
    pub best: Option<Evaluation>,
    /// The constraint that binds at the least-violating design when none is feasible.
    pub binding_constraint: Option<String>,
    /// Refinement rounds after the grid.
    pub rounds: usize,
    /// The resolution each searched variable was refined to, in its unit.
    pub resolution: Vec<(Variable, f64)>,
    /// Designs evaluated: the study's design, the grid and its refinement.
    pub evaluations: usize,
    /// The grid of the first two variables (the contour chart).
    pub contour_grid: ContourGrid,
    /// Every evaluation in order (the study's design first, then the grid).
    pub history: Vec<Evaluation>,
    /// The refinement's evaluations off the contour grid, on its axes.
    pub path: Vec<(f64, f64)>,
    /// The designs on resonance-crossing edges evaluated because neither
    /// the study's design nor the grid passed ([`super::design_seeds`],
    /// each clamped into the bounds as evaluated; empty otherwise, and for
    /// a drum winder).
    pub seeds: Vec<Seed>,
    /// The chosen design on the sweep's finer load grid (None without a chosen design, and for a
    /// drum winder).
    pub confirmation: Option<Confirmation>,
    /// Wall time of the search [s].
    pub wall_s: f64,
}

impl DesignResult {
    /// The least-violating evaluated design (the nearest to passing) when
    /// none passes.
    pub fn nearest(&self) -> Option<&Evaluation> {
        if self.best.is_some() {
            return None;
        }
        self.history.iter().min_by(|a, b| a.violation.total_cmp(&b.violation))
    }
}

/// The resolution the search refines `v` to, in the unit of
/// [`Variable::label`] (`design.resolution_m`, `design.speed_resolution_m_per_s`).
pub fn resolution(spec: &DesignSpec, v: Variable) -> f64 {
    match v {
        Variable::MaxSpeed => spec.speed_resolution,
        Variable::AddedPreload => spec.preload_tolerance,
        Variable::Tolerance => 0.01,
        Variable::CatenaryLength | Variable::SheaveHeight | Variable::SheaveDistance => spec.length_resolution,
    }
}

/// A lower bound of the cost J (eq. (49)/(60)) of every design in `cell`:
/// the cost of its point nearest the baseline in each variable (the terms
/// are separable and each grows away from the baseline), with the terms of
/// what the evaluation solves (preload, tolerance) and, when the sheave
/// moves, the catenary-length term (not monotone in the position) left out.
fn lower_bound(space: &Space, weights: &crate::study::CostWeights, cell: &[(f64, f64)]) -> f64 {
    let base = &space.baseline;
    let mut d = *base;
    for ((v, _), &(a, b)) in space.variables.iter().zip(cell) {
        v.set(&mut d, v.get(base).clamp(a, b));
    }
    if d.sheave_height_m.is_some() {
        d.catenary_length_m = base.catenary_length_m;
    }
    d.added_preload_kg = base.added_preload_kg;
    d.tolerance_mm = base.tolerance_mm;
    dz::cost(weights, base, &d)
}

/// The value of an evaluation to the refined search.
fn value(e: &Evaluation) -> Value {
    Value {
        cost: e.feasible.then_some(e.cost),
        violation: e.violation,
    }
}

/// The search at one threshold [mm] over `space.variables` (the caller
/// leaves out what `eval` solves exactly): the baseline, then the refined
/// grid (with the `seeds` when the grid holds no passing design), at most
/// `design.max_evaluations` designs in all.
pub(crate) fn design_run(
    space: &Space,
    spec: &DesignSpec,
    thr: f64,
    seeds: &[Seed],
    eval: &(dyn Fn(Design) -> Evaluation + Sync),
) -> DesignResult {
    let started = std::time::Instant::now();
    let vars = &space.variables;
    let baseline = eval(space.baseline);
    let resolution: Vec<(Variable, f64)> = vars.iter().map(|(v, _)| (*v, resolution(spec, *v))).collect();
    let nothing_to_change = baseline.feasible && baseline.cost <= 0.0;
    let refined = (!nothing_to_change && !vars.is_empty()).then(|| {
        let axes: Vec<Axis> = vars
            .iter()
            .zip(&resolution)
            .map(|(&(_, (lo, hi)), &(_, r))| Axis { lo, hi, resolution: r })
            .collect();
        let found: Mutex<HashMap<Vec<u64>, Evaluation>> = Default::default();
        let point = |x: &[f64]| {
            let e = eval(space.design_at(x));
            let v = value(&e);
            if let Ok(mut m) = found.lock() {
                m.insert(x.iter().map(|v| v.to_bits()).collect(), e);
            }
            v
        };
        let lb = |c: &[(f64, f64)]| lower_bound(space, &spec.cost, c);
        let r = refine::search(
            &axes,
            &spec.grid_points(axes.len()),
            &seeds.iter().map(|s| s.at.clone()).collect::<Vec<_>>(),
            baseline.feasible.then_some(baseline.cost),
            spec.max_evaluations.saturating_sub(1),
            &lb,
            &point,
        );
        let found = found.into_inner().unwrap_or_default();
        let evals: Vec<Evaluation> = r
            .points
            .iter()
            .filter_map(|(x, _)| found.get(&x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()).cloned())
            .collect();
        (r, evals)
    });
    let mut history = vec![baseline.clone()];
    let (rounds, exhausted, probed) = match &refined {
        Some((r, evals)) => {
            history.extend(evals.iter().cloned());
            (r.rounds, r.exhausted, r.probed)
        }
        None => (0, false, false),
    };
    let best = history
        .iter()
        .filter(|e| e.feasible)
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .cloned();
    let status = match &best {
        _ if nothing_to_change => DesignStatus::AlreadyFeasible,
        _ if exhausted => DesignStatus::EvaluationLimit,
        Some(_) => DesignStatus::Resolved,
        None => DesignStatus::InfeasibleWithinBounds,
    };
    let binding = match &best {
        Some(_) => None,
        None => history
            .iter()
            .min_by(|a, b| a.violation.total_cmp(&b.violation))
            .and_then(|e| e.binding.clone()),
    };
    let contour_grid = contour(space, spec, &history);
    let path: Vec<(f64, f64)> = match contour_grid.axes {
        Some([ax, ay]) => history[1..]
            .iter()
            .filter(|e| !on_grid(&contour_grid, ax.get(&e.design), ay.get(&e.design)))
            .map(|e| (ax.get(&e.design), ay.get(&e.design)))
            .collect(),
        None => Vec::new(),
    };
    DesignResult {
        threshold_mm: thr,
        status,
        best,
        binding_constraint: binding,
        rounds,
        resolution,
        evaluations: history.len(),
        contour_grid,
        history,
        path,
        seeds: if probed {
            seeds
                .iter()
                .map(|x| Seed {
                    at: x
                        .at
                        .iter()
                        .zip(vars)
                        .map(|(&v, (_, (lo, hi)))| v.clamp(*lo, hi.max(*lo)))
                        .collect(),
                    ..x.clone()
                })
                .collect()
        } else {
            Vec::new()
        },
        confirmation: None,
        wall_s: started.elapsed().as_secs_f64(),
    }
}

/// (x, y) is a point of the grid.
fn on_grid(g: &ContourGrid, x: f64, y: f64) -> bool {
    g.x.contains(&x) && g.y.contains(&y)
}

/// The first two variables' initial grid, read from the evaluations, on the
/// slice of the other variables' grid values nearest the baseline's.
fn contour(space: &Space, spec: &DesignSpec, history: &[Evaluation]) -> ContourGrid {
    let vars = &space.variables;
    let n = spec.contour_points;
    let mut g = ContourGrid {
        points_per_axis: n,
        axes: None,
        x: Vec::new(),
        y: Vec::new(),
        worst_mm: Vec::new(),
        baseline: None,
        others_at: Vec::new(),
    };
    if vars.len() < 2 || history.len() <= 1 {
        return g;
    }
    let ticks = |(lo, hi): (f64, f64), n: usize| {
        if hi > lo {
            crate::grid::linspace(lo, hi, n)
        } else {
            vec![lo]
        }
    };
    let (ax, ay) = (vars[0].0, vars[1].0);
    g.axes = Some([ax, ay]);
    g.x = ticks(vars[0].1, n);
    g.y = ticks(vars[1].1, n);
    g.baseline = Some([ax.get(&space.baseline), ay.get(&space.baseline)]);
    g.others_at = vars[2..]
        .iter()
        .map(|&(v, b)| {
            let b0 = v.get(&space.baseline);
            let at = ticks(b, 3)
                .into_iter()
                .min_by(|p, q| (p - b0).abs().total_cmp(&(q - b0).abs()))
                .unwrap_or(b0);
            (v, at)
        })
        .collect();
    let on_slice = |e: &Evaluation| g.others_at.iter().all(|&(v, at)| v.get(&e.design) == at);
    g.worst_mm =
        g.x.iter()
            .map(|&x| {
                g.y.iter()
                    .map(|&y| {
                        history[1..]
                            .iter()
                            .find(|e| ax.get(&e.design) == x && ay.get(&e.design) == y && on_slice(e))
                            .and_then(|e| e.worst_mm)
                            .unwrap_or(f64::NAN)
                    })
                    .collect()
            })
            .collect();
    g
}

/// The resolution of a search in words: "0.05 m of catenary length, 0.05 m/s of speed".
pub fn resolution_text(resolution: &[(Variable, f64)]) -> String {
    let parts: Vec<String> = resolution
        .iter()
        .map(|(v, r)| {
            let unit = v.label().rsplit_once('[').map_or("", |(_, u)| u.trim_end_matches(']'));
            format!("{} {unit} of {}", crate::output::num(*r), v.short_name())
        })
        .collect();
    if parts.is_empty() {
        "no variable (the study's design only)".into()
    } else {
        parts.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> DesignSpec {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml");
        let mut d = crate::study::load(&path).unwrap().design.clone();
        d.contour_points = 9;
        d.max_evaluations = 400;
        d.length_resolution = 0.05;
        d.cost.per_tonne_preload = 1.0;
        d.cost.per_m_catenary = 1.0;
        d
    }

    fn space() -> Space {
        Space {
            variables: vec![(Variable::CatenaryLength, (35.0, 55.0))],
            baseline: Design::friction(0.0, 43.88, 9.31),
        }
    }

    /// A design with the preload `p` [kg] the evaluation solved, feasible or not.
    fn evaluation(s: &DesignSpec, d: Design, p: f64, violation: f64) -> Evaluation {
        let d = Design {
            added_preload_kg: p,
            ..d
        };
        Evaluation {
            design: d,
            worst_mm: Some(100.0 * (1.0 + violation)),
            tension: None,
            cost: dz::cost(&s.cost, &space().baseline, &d),
            violation,
            feasible: violation == 0.0,
            binding: (violation > 0.0).then(|| "amplitude: synthetic".to_string()),
            error: None,
            fleet_angle: None,
            spans: Vec::new(),
        }
    }

    /// The boundary p/1000 kg + 2|L_c − 43.88 m| ≥ 6 with the preload
    /// solved at each length: J(L_c) = 6 − |ΔL_c| for |ΔL_c| < 3, else
    /// |ΔL_c|, so the cheapest escape is J = 3 at |ΔL_c| = 3 m (no preload),
    /// not the 6 t of preload at the study's length. Refined to 0.05 m the
    /// answer is within 0.05 of it.
    #[test]
    fn the_refined_search_finds_the_synthetic_escape_to_its_resolution() {
        let s = spec();
        let eval = |d: Design| {
            let dl = (d.catenary_length_m - 43.88).abs();
            evaluation(&s, d, (6000.0 - 2000.0 * dl).max(0.0), 0.0)
        };
        let r = design_run(&space(), &s, 100.0, &[], &eval);
        assert_eq!(r.status, DesignStatus::Resolved);
        let b = r.best.as_ref().unwrap();
        assert!(b.cost >= 3.0 - 1e-9 && b.cost <= 3.05 + 1e-9, "J = {}", b.cost);
        let dl = (b.design.catenary_length_m - 43.88).abs();
        assert!((dl - 3.0).abs() <= 0.05 + 1e-9, "ΔL = {dl}");
        // the study's design first, then the search: every cell within 3 m
        // of the study's length (where the cost bound is below J = 3) is
        // refined to 0.05 m, about 120 cells, and no cell beyond it; a
        // 0.05 m grid over the 20 m box would be 401 points (169 when written)
        assert_eq!(r.history[0].design.catenary_length_m, 43.88);
        assert!(r.evaluations < 200, "{} evaluations", r.evaluations);
        assert_eq!(r.resolution, vec![(Variable::CatenaryLength, 0.05)]);
    }

    /// A study's design that passes with no change is not searched; a box
    /// where nothing passes names the nearest design, found to the
    /// resolution, and what binds there; a budget too small for the
    /// resolution says so.
    #[test]
    fn statuses_are_values() {
        let s = spec();
        let passes = |d: Design| evaluation(&s, d, 0.0, 0.0);
        let r = design_run(&space(), &s, 100.0, &[], &passes);
        assert_eq!((r.status, r.evaluations), (DesignStatus::AlreadyFeasible, 1));
        let never = |d: Design| evaluation(&s, d, 0.0, 0.1 + (d.catenary_length_m - 50.3).abs());
        let r = design_run(&space(), &s, 100.0, &[], &never);
        assert_eq!(r.status, DesignStatus::InfeasibleWithinBounds);
        let n = r.nearest().unwrap();
        assert!((n.design.catenary_length_m - 50.3).abs() <= 0.05, "{:?}", n.design);
        assert_eq!(r.binding_constraint.as_deref(), Some("amplitude: synthetic"));
        let mut small = spec();
        small.max_evaluations = 10;
        let eval = |d: Design| {
            let dl = (d.catenary_length_m - 43.88).abs();
            evaluation(&small, d, (6000.0 - 2000.0 * dl).max(0.0), 0.0)
        };
        let r = design_run(&space(), &small, 100.0, &[], &eval);
        assert_eq!(r.status, DesignStatus::EvaluationLimit);
        assert!(r.evaluations <= 10, "{}", r.evaluations);
    }

    /// The lower bound is the cost of the cell's point nearest the study's
    /// design: 0 in a cell holding it, the distance to the nearer edge
    /// otherwise (w_L = 1), and a speed cell below the study's speed costs
    /// w_v × the loss at its top.
    #[test]
    fn the_lower_bound_is_the_nearest_point_of_the_cell() {
        let s = spec();
        let sp = space();
        assert_eq!(lower_bound(&sp, &s.cost, &[(40.0, 45.0)]), 0.0);
        assert!((lower_bound(&sp, &s.cost, &[(45.0, 47.0)]) - 1.12).abs() < 1e-12);
        assert!((lower_bound(&sp, &s.cost, &[(35.0, 40.0)]) - 3.88).abs() < 1e-12);
        let two = Space {
            variables: vec![
                (Variable::CatenaryLength, (35.0, 55.0)),
                (Variable::MaxSpeed, (8.0, 9.31)),
            ],
            baseline: sp.baseline,
        };
        let lb = lower_bound(&two, &s.cost, &[(44.0, 45.0), (8.0, 9.0)]);
        assert!(
            (lb - (0.12 + s.cost.per_m_per_s_speed_loss * 0.31)).abs() < 1e-9,
            "{lb}"
        );
    }
}
