//! Sheave wobble tolerances by convex optimisation (clarabel).
//!
//! The catenary model is linear in each order's amplitude, so with per-order
//! gains g_m(load) = max|y(L_c/2)| / B_m of order m alone (mm of response per
//! mm of wobble, from a sweep over the operating load range), the bound
//!
//!   Σ_m g_m(load_k) · B_m ≤ threshold   for every load k on the grid
//!
//! guarantees the amplitude limit for any phase between the orders (the sum
//! of the maxima bounds the maximum of the sum). The largest admissible
//! tolerances maximise Σ_m w_m log B_m subject to these bounds and
//! B_min,m ≤ B_m ≤ B_max,m: an exponential-cone program,
//!
//!   minimise −Σ w_m t_m  s.t.  (t_m, 1, B_m) ∈ K_exp (t_m ≤ log B_m),
//!                              G B ≤ threshold, bounds,
//!
//! whose optimum balances the orders by their weights (with one binding
//! load k: B_m = w_m·threshold / (g_km Σ w)).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, ExponentialConeT, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
};

/// What the solver concluded.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Optimal tolerances found.
    Solved,
    /// No tolerances satisfy the bounds (e.g. the lower bounds already
    /// exceed the threshold at some load).
    Infeasible,
    /// The solver stopped without a solution (its status).
    Failed(String),
}

/// The tolerance plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TolerancePlan {
    /// Solver outcome.
    pub status: Status,
    /// Admissible amplitude per order, in the units of the bounds.
    pub tolerances: Vec<f64>,
    /// Indices of the loads whose bound is active (within 1e-6 relative).
    pub binding_loads: Vec<usize>,
    /// Largest Σ_m g_km B_m over the loads (≤ threshold when solved).
    pub worst_bound: f64,
}

/// Maximise Σ w_m log B_m subject to Σ_m gains[k][m]·B_m ≤ threshold for
/// every k and `bounds[m]` = (min, max) with min > 0. `gains` is loads ×
/// orders, non-negative.
pub fn admissible_tolerances(
    gains: &[Vec<f64>],
    threshold: f64,
    weights: &[f64],
    bounds: &[(f64, f64)],
) -> TolerancePlan {
    let m = weights.len();
    let fail = |status: Status| TolerancePlan {
        status,
        tolerances: Vec::new(),
        binding_loads: Vec::new(),
        worst_bound: f64::NAN,
    };
    if m == 0 || bounds.len() != m || gains.iter().any(|g| g.len() != m) {
        return fail(Status::Failed("inconsistent problem sizes".into()));
    }
    if bounds.iter().any(|&(lo, hi)| !(lo > 0.0 && hi >= lo && hi.is_finite())) {
        return fail(Status::Failed("bounds must satisfy 0 < min ≤ max < ∞".into()));
    }
    // Quick infeasibility test: the lower bounds alone.
    let bound_at = |b: &[f64], g: &[f64]| g.iter().zip(b).map(|(a, x)| a * x).sum::<f64>();
    let lows: Vec<f64> = bounds.iter().map(|b| b.0).collect();
    if gains.iter().any(|g| bound_at(&lows, g) > threshold) {
        return fail(Status::Infeasible);
    }
    // Loads whose gains are all below another load's are never binding:
    // drop them (the sweep grid has hundreds of nearly parallel rows, which
    // stalls the interior-point iteration).
    let kept: Vec<&Vec<f64>> = gains
        .iter()
        .enumerate()
        .filter(|(i, g)| {
            !gains
                .iter()
                .enumerate()
                .any(|(j, h)| j != *i && h.iter().zip(g.iter()).all(|(a, b)| a >= b) && (h != *g || j < *i))
        })
        .map(|(_, g)| g)
        .collect();
    // Variables x = [B_1..B_m, t_1..t_m]. Rows: the kept load bounds, m
    // upper, m lower (non-negative cone), then 3 rows per exponential cone.
    let n = 2 * m;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut b: Vec<f64> = Vec::new();
    for g in kept {
        let mut r = vec![0.0; n];
        r[..m].copy_from_slice(g);
        rows.push(r);
        b.push(threshold);
    }
    for (i, &(lo, hi)) in bounds.iter().enumerate() {
        let mut up = vec![0.0; n];
        up[i] = 1.0;
        rows.push(up);
        b.push(hi);
        let mut down = vec![0.0; n];
        down[i] = -1.0;
        rows.push(down);
        b.push(-lo);
    }
    let linear = rows.len();
    for i in 0..m {
        // s = b − A x = (t_i, 1, B_i) ∈ K_exp
        let mut r1 = vec![0.0; n];
        r1[m + i] = -1.0;
        rows.push(r1);
        b.push(0.0);
        rows.push(vec![0.0; n]);
        b.push(1.0);
        let mut r3 = vec![0.0; n];
        r3[i] = -1.0;
        rows.push(r3);
        b.push(0.0);
    }
    let a = dense_to_csc(&rows, n);
    let p = CscMatrix::<f64>::zeros((n, n));
    let mut q = vec![0.0; n];
    for (i, w) in weights.iter().enumerate() {
        q[m + i] = -w;
    }
    let mut cones: Vec<SupportedConeT<f64>> = vec![NonnegativeConeT(linear)];
    cones.extend((0..m).map(|_| ExponentialConeT()));
    let settings = match DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(1e-9)
        .tol_gap_rel(1e-9)
        .tol_feas(1e-9)
        .build()
    {
        Ok(s) => s,
        Err(e) => return fail(Status::Failed(format!("settings: {e:?}"))),
    };
    let mut solver = match DefaultSolver::new(&p, &q, &a, &b, &cones, settings) {
        Ok(s) => s,
        Err(e) => return fail(Status::Failed(format!("setup: {e:?}"))),
    };
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => return fail(Status::Infeasible),
        other => return fail(Status::Failed(format!("{other:?}"))),
    }
    let tol: Vec<f64> = solver.solution.x[..m].to_vec();
    let per_load: Vec<f64> = gains.iter().map(|g| bound_at(&tol, g)).collect();
    let worst = per_load.iter().copied().fold(0.0, f64::max);
    let binding = per_load
        .iter()
        .enumerate()
        .filter(|(_, v)| **v >= threshold * (1.0 - 1e-6))
        .map(|(i, _)| i)
        .collect();
    TolerancePlan {
        status: Status::Solved,
        tolerances: tol,
        binding_loads: binding,
        worst_bound: worst,
    }
}

/// A dense row list as a compressed-sparse-column matrix (zeros dropped).
fn dense_to_csc(rows: &[Vec<f64>], n: usize) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    for j in 0..n {
        for (i, r) in rows.iter().enumerate() {
            if r[j] != 0.0 {
                rowval.push(i);
                nzval.push(r[j]);
            }
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows.len(), n, colptr, rowval, nzval)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two orders, three loads; by symmetry the optimum is B₁ = B₂ = T/12
    /// with the third load binding (the others sit at 11T/12).
    #[test]
    fn hand_checkable_two_orders_three_loads() {
        let gains = vec![vec![10.0, 1.0], vec![1.0, 10.0], vec![6.0, 6.0]];
        let plan = admissible_tolerances(&gains, 175.0, &[1.0, 1.0], &[(0.01, 100.0), (0.01, 100.0)]);
        assert_eq!(plan.status, Status::Solved);
        for b in &plan.tolerances {
            assert!((b - 175.0 / 12.0).abs() < 1e-5 * 175.0, "{:?}", plan.tolerances);
        }
        assert_eq!(plan.binding_loads, vec![2]);
        assert!(plan.worst_bound <= 175.0 * (1.0 + 1e-7));
    }

    /// Weights 2:1 with one load: B_m = w_m T/(g_m Σw).
    #[test]
    fn weights_share_the_budget() {
        let plan = admissible_tolerances(&[vec![4.0, 2.0]], 120.0, &[2.0, 1.0], &[(1e-3, 1e3), (1e-3, 1e3)]);
        assert_eq!(plan.status, Status::Solved);
        let want = [2.0 * 120.0 / (4.0 * 3.0), 120.0 / (2.0 * 3.0)];
        for (b, w) in plan.tolerances.iter().zip(want) {
            assert!((b - w).abs() < 1e-5 * w, "{:?} vs {want:?}", plan.tolerances);
        }
    }

    /// An upper bound caps one order; the other takes the rest.
    #[test]
    fn upper_bound_binds() {
        let plan = admissible_tolerances(&[vec![1.0, 1.0]], 10.0, &[1.0, 1.0], &[(0.1, 2.0), (0.1, 100.0)]);
        assert_eq!(plan.status, Status::Solved);
        assert!(
            (plan.tolerances[0] - 2.0).abs() < 1e-5 && (plan.tolerances[1] - 8.0).abs() < 1e-4,
            "{:?}",
            plan.tolerances
        );
    }

    #[test]
    fn infeasible_and_malformed_are_values() {
        let p = admissible_tolerances(&[vec![100.0, 100.0]], 10.0, &[1.0, 1.0], &[(1.0, 2.0), (1.0, 2.0)]);
        assert_eq!(p.status, Status::Infeasible);
        let p = admissible_tolerances(&[vec![1.0]], 10.0, &[1.0, 1.0], &[(1.0, 2.0), (1.0, 2.0)]);
        assert!(matches!(p.status, Status::Failed(_)));
        let p = admissible_tolerances(&[vec![1.0, 1.0]], 10.0, &[1.0, 1.0], &[(0.0, 2.0), (1.0, 2.0)]);
        assert!(matches!(p.status, Status::Failed(_)));
    }
}
