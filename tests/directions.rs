//! Lifting and lowering: the same hoist run both ways.

mod common;

use hoist::model::catenary::{Catenary, OperatingPoint};
use hoist::model::drive::Drive;
use hoist::model::excitation::{EndMotion, Order};
use hoist::model::tension::Direction;
use hoist::solve::dop853::NoObserver;
use hoist::solve::{Case, Dop853, Stats, Tolerances, simulate_cycle};
use hoist::study::{self, Study};

/// The reproduction study lifting, and lowering from where the lift ends.
fn both_ways() -> (Study, Study) {
    let lift = study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    let travel = lift.profile.travel();
    let lower = common::study_with(
        "p16-reproduction.toml",
        &[
            ("cycle.direction", Some("lowering".into())),
            (
                "cycle.initial_vertical_rope_length_m",
                Some(lift.ropes.vertical_length(travel).into()),
            ),
            (
                "cycle.initial_tail_rope_length_m",
                Some(lift.ropes.tail_length(travel).into()),
            ),
        ],
    );
    assert_eq!(lower.ropes.direction, Direction::Lowering);
    (lift, lower)
}

fn full_load_order_2() -> Case {
    Case {
        payload: 20_000.0,
        orders: vec![Order::new(2, 1e-3)],
    }
}

/// Under the conveyance-and-payload law the catenary sees g + a while
/// lifting and g − a while lowering, so the stage-1 and stage-3 tensions
/// swap and the f₁ range over the cycle is the same. The maxima from rest
/// differ: the lift reversed in time ends at rest but does not start from
/// rest (the lift ends in free vibration); the exact relation between the
/// directions is `lowering_is_lifting_reversed_in_time`.
#[test]
fn lowering_mirrors_lifting_frequencies() {
    let (lift, lower) = both_ways();
    let case = full_load_order_2();
    let a = simulate_cycle(&lift, &case, false).unwrap();
    let b = simulate_cycle(&lower, &case, false).unwrap();
    assert!((a.f1_range.0 - b.f1_range.0).abs() < 1e-12 && (a.f1_range.1 - b.f1_range.1).abs() < 1e-12);
    assert!((a.catenary_tension_range.0 - b.catenary_tension_range.0).abs() < 1e-6);
    assert!(
        (a.max_abs_midspan - b.max_abs_midspan).abs() > 1e-9,
        "the two directions must not coincide"
    );
}

/// The catenary under `op(k, t)` over the stages with boundaries `b`, from
/// the state `y` (DOP853 at rtol 1e-12), in steps of about 0.1 s: the
/// midspan at the start and at the end of every step; `y` ends as the
/// final state.
fn midspans(cat: &Catenary, b: &[f64], op: impl Fn(usize, f64) -> OperatingPoint, y: &mut [f64]) -> Vec<f64> {
    let n = cat.dim();
    let tol = Tolerances {
        rtol: 1e-12,
        atol: vec![1e-15; n],
    };
    let mut solver = Dop853::new(n);
    let mut h = None;
    let mut mid = vec![cat.midspan(y, op(0, b[0]).end.e)];
    for k in 0..3 {
        let steps = ((b[k + 1] - b[k]) / 0.1).round() as usize;
        let at = |j: usize| b[k] + (b[k + 1] - b[k]) * j as f64 / steps as f64;
        for j in 0..steps {
            let (t0, t1) = (at(j), at(j + 1));
            let next = solver
                .integrate(
                    |t, x, dx| cat.derivative(&op(k, t), x, dx),
                    t0,
                    t1,
                    y,
                    h,
                    0.01,
                    &tol,
                    &mut Stats::default(),
                    &mut NoObserver,
                )
                .unwrap();
            h = Some(next);
            mid.push(cat.midspan(y, op(k, t1).end.e));
        }
    }
    mid
}

/// Time reversal. The undamped catenary equation (16) is unchanged by
/// t → t₃ − t with V → −V, q̇ → −q̇ and ė → −ė. Lowering over a symmetric
/// profile (t_a = t_d) from where the lift ends has at t the lift's c² and
/// A_x at t₃ − t and minus its V (g ∓ a swaps with the stages, l(t) runs
/// back). So the lift's history run backwards is a lowering history: from
/// the lift's final state with the velocities negated, driven by the lift's
/// wobble backwards (the same sheave turning back), the lowering catenary —
/// on the operating points of the lowering study, which `simulate_cycle`
/// integrates — passes the lift's midspan values in reverse order and ends
/// at rest, both to 1e-9 (4e-12 and 8e-11 seen).
#[test]
fn lowering_is_lifting_reversed_in_time() {
    let (lift, lower) = both_ways();
    let [ta, _, td] = lift.profile.durations();
    assert_eq!(ta, td, "the relation needs a symmetric profile");
    assert_eq!(lift.damping_ratio, 0.0, "damping is not reversible");
    let case = full_load_order_2();
    let up = Drive::new(lift.catenary_inputs(), &case);
    let down = Drive::new(lower.catenary_inputs(), &case);
    let cat = lift.catenary_inputs().catenary();
    let b = lift.profile.boundaries();
    assert_eq!(b, lower.profile.boundaries());
    let t3 = b[3];

    let mut y = vec![0.0; cat.dim()];
    let lifting = midspans(&cat, &b, |k, t| up.op(k, t), &mut y);
    let moving = y.iter().map(|x| x * x).sum::<f64>().sqrt();
    for v in &mut y[cat.modes..] {
        *v = -*v;
    }
    let backwards = |k: usize, s: f64| {
        let e = up.end(2 - k, t3 - s);
        OperatingPoint {
            end: EndMotion {
                e: e.e,
                ed: -e.ed,
                edd: e.edd,
            },
            ..down.op_without_end(k, s).0
        }
    };
    let lowering = midspans(&cat, &b, backwards, &mut y);

    let peak = lifting.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak > 1e-4, "the lift responds: {peak} m");
    assert_eq!(lifting.len(), lowering.len());
    let worst = lowering
        .iter()
        .zip(lifting.iter().rev())
        .map(|(l, u)| (l - u).abs())
        .fold(0.0f64, f64::max);
    assert!(
        worst < 1e-9 * peak,
        "lowering against the lift reversed: {worst:e} m of {peak:e} m"
    );
    let left = y.iter().map(|x| x * x).sum::<f64>().sqrt();
    println!("reversed lift: worst {worst:.2e} m of peak {peak:.3e} m; left {left:.2e} of {moving:.2e}");
    assert!(
        left < 1e-9 * moving,
        "the lowering run must end at rest: |y(t₃)| = {left:e} against {moving:e} at the lift's end"
    );
}
