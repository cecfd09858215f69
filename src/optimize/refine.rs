//! A search whose answer is final at a stated resolution: a grid over a box
//! of variables, then every cell refined (split at its middle) while it is
//! wider than the resolution and a lower bound of the cost inside it is
//! below the best feasible cost found so far (a cell whose corners disagree
//! on feasibility is refined only then: it cannot otherwise hold a cheaper
//! design). When the refinement stops, no cell wider than
//! the resolution can hold a cheaper feasible design than the answer, as far
//! as the lower bound is a true bound; what it cannot see is a passing window
//! narrower than the resolution between two failing points (docs/model.md
//! §12, the design search).
//!
//! With no feasible point at all, one cell per round is refined: of the
//! cells around the least-violating point, the one whose corners violate
//! least on average, until a cell at the resolution holds that point, so
//! that the nearest design is found to the resolution without refining the
//! whole box. "None passes" then holds for the
//! evaluated designs: a passing region narrower than the grid's spacing can
//! be missed.

/// One variable of the search: its bounds and the resolution it is refined to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound (≥ lo).
    pub hi: f64,
    /// Cells are refined until their width is at most this (> 0).
    pub resolution: f64,
}

/// The value of one evaluated point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Value {
    /// Its cost when feasible (None: infeasible).
    pub cost: Option<f64>,
    /// Its constraint violation (0 when feasible; ranks the infeasible).
    pub violation: f64,
}

/// What the search found.
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// Every evaluated point, in evaluation order (the grid first).
    pub points: Vec<(Vec<f64>, Value)>,
    /// Index into `points` of the cheapest feasible point (None: none is feasible).
    pub best: Option<usize>,
    /// Index of the least-violating point when none is feasible.
    pub nearest: Option<usize>,
    /// Refinement rounds after the grid.
    pub rounds: usize,
    /// The refinement stopped because its next round would have passed the
    /// evaluation budget: cells wider than the resolution were left.
    pub exhausted: bool,
    /// The seeds were evaluated (the grid held no feasible point).
    pub probed: bool,
}

use std::collections::HashMap;

/// A cell: for each axis its (lo, hi) extent.
type Cell = Vec<(f64, f64)>;

/// A lower bound of the cost of every feasible point inside a cell.
pub type LowerBound<'a> = dyn Fn(&[(f64, f64)]) -> f64 + Sync + 'a;

/// Every combination of one choice per axis (the cartesian product).
pub(crate) fn product<T: Copy>(choices: &[Vec<T>]) -> Vec<Vec<T>> {
    let mut out: Vec<Vec<T>> = vec![Vec::new()];
    for options in choices {
        out = out
            .into_iter()
            .flat_map(|p| {
                options.iter().map(move |&o| {
                    let mut p = p.clone();
                    p.push(o);
                    p
                })
            })
            .collect();
    }
    out
}

/// A point's bits, the key of the evaluated points.
fn key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Evaluate, in one parallel batch, every point of `xs` not yet in `known`.
fn evaluate_all(
    xs: Vec<Vec<f64>>,
    points: &mut Vec<(Vec<f64>, Value)>,
    known: &mut HashMap<Vec<u64>, usize>,
    eval: &(dyn Fn(&[f64]) -> Value + Sync),
) {
    use rayon::prelude::*;
    let todo = new_points(xs, known);
    let values: Vec<Value> = todo.par_iter().map(|x| eval(x)).collect();
    for (x, v) in todo.into_iter().zip(values) {
        known.insert(key(&x), points.len());
        points.push((x, v));
    }
}

/// The distinct points of `xs` not yet in `known`.
fn new_points(xs: Vec<Vec<f64>>, known: &HashMap<Vec<u64>, usize>) -> Vec<Vec<f64>> {
    let mut todo: Vec<Vec<f64>> = Vec::new();
    for x in xs {
        let k = key(&x);
        if !known.contains_key(&k) && !todo.iter().any(|t| key(t) == k) {
            todo.push(x);
        }
    }
    todo
}

/// Search the box `axes` from a grid of `initial[i]` points on axis i (at
/// least 2; the last count repeats for axes beyond the list). When neither
/// the grid nor `incumbent` holds a feasible point, the `seeds` (points off
/// the grid where the caller expects the value to change, clamped into the
/// box) are evaluated before the refinement (`probed`): one of them can
/// lie in a passing window narrower than the grid's spacing, which the
/// refinement around the least-violating point would not reach. `lower_bound(cell)` must not exceed the cost of any feasible
/// point inside the cell; `incumbent` is the cost of a feasible design known
/// beforehand (it prunes like a feasible point); `eval` is called in
/// parallel batches, once per distinct point. A round that would take the
/// evaluated points past `budget` is not made (`exhausted`).
pub fn search(
    axes: &[Axis],
    initial: &[usize],
    seeds: &[Vec<f64>],
    incumbent: Option<f64>,
    budget: usize,
    lower_bound: &LowerBound<'_>,
    eval: &(dyn Fn(&[f64]) -> Value + Sync),
) -> Refined {
    let ticks: Vec<Vec<f64>> = axes
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let n = initial.get(i).or(initial.last()).copied().unwrap_or(2).max(2);
            if a.hi <= a.lo {
                vec![a.lo]
            } else {
                crate::grid::linspace(a.lo, a.hi, n)
            }
        })
        .collect();
    // The grid's cells and points.
    let spans: Vec<Vec<(f64, f64)>> = ticks
        .iter()
        .map(|t| {
            if t.len() == 1 {
                vec![(t[0], t[0])]
            } else {
                t.windows(2).map(|w| (w[0], w[1])).collect()
            }
        })
        .collect();
    let mut cells: Vec<Cell> = product(&spans);
    let mut points: Vec<(Vec<f64>, Value)> = Vec::new();
    let mut known: HashMap<Vec<u64>, usize> = HashMap::new();
    let corners = |c: &Cell| -> Vec<Vec<f64>> {
        let ends: Vec<Vec<f64>> = c
            .iter()
            .map(|&(a, b)| if a == b { vec![a] } else { vec![a, b] })
            .collect();
        product(&ends)
    };
    evaluate_all(cells.iter().flat_map(corners).collect(), &mut points, &mut known, eval);
    let probed = incumbent.is_none() && !seeds.is_empty() && points.iter().all(|(_, v)| v.cost.is_none());
    let mut exhausted = false;
    if probed {
        let inside: Vec<Vec<f64>> = seeds
            .iter()
            .filter(|x| x.len() == axes.len())
            .map(|x| {
                x.iter()
                    .zip(axes)
                    .map(|(&v, a)| v.clamp(a.lo, a.hi.max(a.lo)))
                    .collect()
            })
            .collect();
        let mut todo = new_points(inside, &known);
        // The seeds count against the budget like any round.
        let room = budget.saturating_sub(points.len());
        if todo.len() > room {
            todo.truncate(room);
            exhausted = true;
        }
        evaluate_all(todo, &mut points, &mut known, eval);
    }
    let wide = |c: &Cell| {
        c.iter()
            .zip(axes)
            .any(|(&(a, b), ax)| b - a > ax.resolution * (1.0 + 1e-9))
    };
    let mut rounds = 0;
    loop {
        if exhausted {
            break;
        }
        let best = points
            .iter()
            .filter_map(|(_, v)| v.cost)
            .chain(incumbent)
            .fold(f64::INFINITY, f64::min);
        let nearest = points
            .iter()
            .map(|(x, v)| (x, v.violation))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(x, _)| x.clone());
        let value_at = |x: &Vec<f64>| known.get(&key(x)).map(|&i| points[i].1);
        // None feasible yet: of the cells around the least-violating point,
        // the one whose corners violate least on average is refined.
        let contains = |c: &Cell, p: &[f64]| {
            p.iter()
                .zip(c.iter())
                .all(|(&x, &(a, b))| x >= a - 1e-12 && x <= b + 1e-12)
        };
        let mean_violation = |c: &Cell| {
            let vs: Vec<f64> = corners(c).iter().filter_map(value_at).map(|v| v.violation).collect();
            vs.iter().sum::<f64>() / vs.len().max(1) as f64
        };
        // It is resolved once a cell at the resolution holds it.
        let around: Option<Cell> = match (&nearest, best.is_finite()) {
            (Some(p), false) if cells.iter().all(|c| wide(c) || !contains(c, p)) => cells
                .iter()
                .filter(|c| contains(c, p))
                .min_by(|a, b| mean_violation(a).total_cmp(&mean_violation(b)))
                .cloned(),
            _ => None,
        };
        let (split, keep): (Vec<Cell>, Vec<Cell>) = cells.into_iter().partition(|c| {
            if !wide(c) {
                return false;
            }
            if !best.is_finite() {
                return around.as_ref() == Some(c);
            }
            // A cell whose bound is not below the best cannot hold a
            // cheaper design, whatever its corners say about passing.
            lower_bound(c) < best
        });
        if split.is_empty() {
            break;
        }
        rounds += 1;
        let halves: Vec<Cell> = split
            .iter()
            .flat_map(|c| {
                let parts: Vec<Vec<(f64, f64)>> = c
                    .iter()
                    .zip(axes)
                    .map(|(&(a, b), ax)| {
                        if b - a > ax.resolution * (1.0 + 1e-9) {
                            let m = 0.5 * (a + b);
                            vec![(a, m), (m, b)]
                        } else {
                            vec![(a, b)]
                        }
                    })
                    .collect();
                product(&parts)
            })
            .collect();
        let todo = new_points(halves.iter().flat_map(corners).collect(), &known);
        // Cells at the floating-point limit split into no new point.
        if todo.is_empty() {
            break;
        }
        if points.len() + todo.len() > budget {
            exhausted = true;
            break;
        }
        evaluate_all(todo, &mut points, &mut known, eval);
        cells = keep.into_iter().chain(halves).collect();
    }
    let best = points
        .iter()
        .enumerate()
        .filter_map(|(i, (_, v))| v.cost.map(|c| (i, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    let nearest = best.is_none().then(|| {
        points
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.1.violation.total_cmp(&b.1.1.violation))
            .map(|(i, _)| i)
    });
    Refined {
        points,
        best,
        nearest: nearest.flatten(),
        rounds,
        exhausted,
        probed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A resonance band in x: infeasible where |x − 43.88| < 1.5 except in
    /// a narrow passing window [44.0, 44.3]; cost |x − 43.88|. The cheapest
    /// feasible point is at the window's near edge, 44.0 (cost 0.12), which
    /// a 9-point grid over [35, 55] misses (its points are 2.5 apart).
    fn band(x: &[f64]) -> Value {
        let d = (x[0] - 43.88).abs();
        let window = (44.0..=44.3).contains(&x[0]);
        let feasible = d >= 1.5 || window;
        Value {
            cost: feasible.then_some(d),
            violation: if feasible { 0.0 } else { 1.5 - d },
        }
    }

    fn distance_bound(c: &[(f64, f64)]) -> f64 {
        let (a, b) = c[0];
        if (a..=b).contains(&43.88) {
            0.0
        } else {
            (a - 43.88).abs().min((b - 43.88).abs())
        }
    }

    #[test]
    fn finds_the_cheapest_window_to_its_resolution() {
        let axes = [Axis {
            lo: 35.0,
            hi: 55.0,
            resolution: 0.05,
        }];
        let r = search(&axes, &[9], &[], None, 1000, &distance_bound, &band);
        let (x, v) = &r.points[r.best.expect("a feasible point")];
        // the window's near edge, to the resolution
        assert!(x[0] >= 44.0 && x[0] <= 44.0 + 0.05, "{x:?}");
        assert!((v.cost.unwrap() - 0.12).abs() <= 0.05 + 1e-9, "{v:?}");
        // refinement where it matters: far fewer points than a 0.05 grid
        // (401); 32 when written
        assert!(r.points.len() < 80, "{} points", r.points.len());
    }

    /// Only the window [44.0, 44.3] passes, and the least violation is far
    /// from it, at 50.3: the grid and the refinement around its
    /// least-violating point miss the window. A seed inside it (where a
    /// crossing leaves the load range, say) finds it, and the refinement
    /// then closes in on its near edge to the resolution. A grid that
    /// already holds a feasible point evaluates no seed.
    #[test]
    fn a_seed_finds_a_window_the_grid_misses() {
        let axes = [Axis {
            lo: 35.0,
            hi: 55.0,
            resolution: 0.05,
        }];
        let window = |x: &[f64]| {
            let inside = (44.0..=44.3).contains(&x[0]);
            Value {
                cost: inside.then_some((x[0] - 43.88).abs()),
                violation: if inside { 0.0 } else { 0.1 + (x[0] - 50.3).abs() },
            }
        };
        let blind = search(&axes, &[9], &[], None, 1000, &distance_bound, &window);
        assert!(blind.best.is_none() && !blind.probed);
        let r = search(&axes, &[9], &[vec![44.15]], None, 1000, &distance_bound, &window);
        let (x, _) = &r.points[r.best.expect("the seed passes")];
        assert!(r.probed);
        assert!(x[0] >= 44.0 && x[0] <= 44.0 + 0.05, "{x:?}");
        // a seed outside the box is clamped onto it (here onto the grid's
        // end, a point already evaluated: nothing is added)
        let r = search(&axes, &[9], &[vec![70.0]], None, 1000, &distance_bound, &window);
        assert!(r.probed && r.points.len() == blind.points.len());
        // the seeds count against the budget
        let many: Vec<Vec<f64>> = (0..40).map(|k| vec![36.0 + 0.1 * k as f64]).collect();
        let r = search(&axes, &[9], &many, None, 20, &distance_bound, &window);
        assert!(r.exhausted && r.points.len() <= 20, "{}", r.points.len());
        let open = |x: &[f64]| Value {
            cost: Some((x[0] - 43.88).abs()),
            violation: 0.0,
        };
        let r = search(&axes, &[9], &[vec![44.15]], None, 1000, &distance_bound, &open);
        assert!(!r.probed && r.points.iter().all(|(x, _)| x[0] != 44.15));
    }

    #[test]
    fn with_nothing_feasible_the_nearest_point_is_refined() {
        let axes = [Axis {
            lo: 40.0,
            hi: 47.0,
            resolution: 0.05,
        }];
        let never = |x: &[f64]| Value {
            cost: None,
            violation: (x[0] - 45.123).abs(),
        };
        let r = search(&axes, &[8], &[], None, 1000, &distance_bound, &never);
        assert!(r.best.is_none());
        let (x, _) = &r.points[r.nearest.unwrap()];
        assert!((x[0] - 45.123).abs() <= 0.05, "{x:?}");
        assert!(r.points.len() < 40, "{} points", r.points.len());
    }

    #[test]
    fn two_variables_refine_the_feasibility_boundary() {
        // feasible above the line y = 2 − x (x, y in [0, 2]); cost x + 2y;
        // the cheapest feasible point is (2, 0) at cost 2 — on the corner —
        // and every cell the boundary crosses is refined to 0.1
        let axes = [
            Axis {
                lo: 0.0,
                hi: 2.0,
                resolution: 0.1,
            },
            Axis {
                lo: 0.0,
                hi: 2.0,
                resolution: 0.1,
            },
        ];
        let f = |x: &[f64]| {
            let s = x[0] + x[1] - 2.0;
            Value {
                cost: (s >= -1e-12).then_some(x[0] + 2.0 * x[1]),
                violation: (-s).max(0.0),
            }
        };
        let lb = |c: &[(f64, f64)]| c[0].0 + 2.0 * c[1].0;
        let r = search(&axes, &[5], &[], None, 1000, &lb, &f);
        let (x, v) = &r.points[r.best.unwrap()];
        assert!((v.cost.unwrap() - 2.0).abs() < 1e-9, "{x:?} {v:?}");
        assert!(r.rounds >= 2);
    }

    /// A design known to pass at cost 0.1 before the search prunes every
    /// cell whose bound is above it: only the cells within 0.1 of 43.88
    /// are refined. A budget smaller than the next round stops the search
    /// with cells left wider than the resolution.
    #[test]
    fn an_incumbent_prunes_and_a_budget_stops() {
        let axes = [Axis {
            lo: 35.0,
            hi: 55.0,
            resolution: 0.05,
        }];
        let open = |x: &[f64]| Value {
            cost: Some((x[0] - 43.88).abs() + 1.0),
            violation: 0.0,
        };
        let r = search(&axes, &[9], &[], Some(0.1), 1000, &distance_bound, &open);
        // 9 grid points, no round: every grid cell's bound is ≥ 0.1 except
        // the one holding 43.88, whose corners are both feasible at cost > 1
        // — it is refined down to 0.05 m around 43.88 only
        assert!(r.points.len() < 9 + 2 * 7 + 1, "{}", r.points.len());
        assert!(!r.exhausted);
        let r = search(&axes, &[9], &[], None, 10, &distance_bound, &band);
        assert!(r.exhausted && r.points.len() <= 10, "{}", r.points.len());
    }
}
