//! The exact constant-speed stage agrees with full time stepping
//! (the sweeps issue allows it if they agree to 0.5 %; they agree far
//! better), and is used only where the stage is linear time-invariant.

mod common;

use hoist::model::excitation::{Order, PhaseLaw};
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Study};

fn both(s: &Study, payload: f64, orders: Vec<Order>) -> (f64, f64, u64) {
    let case = Case { payload, orders };
    let mut exact = s.clone();
    exact.solver.exact_constant_speed = true;
    let mut stepped = s.clone();
    stepped.solver.exact_constant_speed = false;
    let a = simulate_cycle(&exact, &case, false).unwrap();
    let b = simulate_cycle(&stepped, &case, false).unwrap();
    (a.max_abs_midspan, b.max_abs_midspan, a.stats.exact_intervals)
}

#[test]
fn exact_stage_matches_time_stepping() {
    let s = study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    for payload in [0.0, 2500.0, 3000.0, 12_000.0, 30_000.0] {
        for m in [1, 2, 3] {
            let (a, b, intervals) = both(&s, payload, vec![Order::new(m, 1e-3)]);
            assert!(intervals > 0, "the reproduction law's constant-speed stage is LTI");
            assert!(
                (a - b).abs() < 1e-4 * b,
                "{payload} kg order {m}: exact {a} vs stepped {b}"
            );
        }
    }
    let all: Vec<Order> = (1..=3).map(|m| Order::new(m, 1e-3)).collect();
    let (a, b, _) = both(&s, 2500.0, all);
    assert!((a - b).abs() < 1e-4 * b, "combined: {a} vs {b}");
    // With wobble phases: the exact stage carries φ_m like the time stepping,
    // and the phases change the combined peak.
    let phased: Vec<Order> = (1..=3)
        .map(|m| Order {
            m,
            amplitude: 1e-3,
            phase: 0.7 * f64::from(m),
        })
        .collect();
    let (pa, pb, _) = both(&s, 2500.0, phased);
    assert!((pa - pb).abs() < 1e-4 * pb, "phased: {pa} vs {pb}");
    assert!((pa - a).abs() > 1e-3 * a, "phases must matter: {pa} vs {a}");
}

#[test]
fn exact_stage_with_damping_and_paper_phase() {
    let mut s = study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    s.damping_ratio = 0.01;
    s.phase_law = PhaseLaw::Paper;
    for payload in [0.0, 3000.0] {
        let (a, b, _) = both(&s, payload, vec![Order::new(2, 1e-3)]);
        assert!((a - b).abs() < 1e-4 * b, "{payload} kg: {a} vs {b}");
    }
}

/// The physical study's tail is 0.05 % off balance, so T_c drifts by
/// 1.2e-4 over the constant-speed stage; with the head rope's density at
/// the ends of its uncertainty range (7.55 and 7.86 kg/m against the
/// balanced 7.7025, ±2 %) it drifts by 0.37–0.55 % (by hand: ΔT_c/T_c =
/// (n_t ρ_t − n_h ρ)·553 m / (M_c + M_l + W) over the stage's travel). The
/// stage is then solved interval by interval at the midpoint tension of
/// each (docs/model.md eq. (33c)). At tight tolerances (rtol 1e-11, so
/// that the time-stepped stages contribute about 1e-9) it agrees with time
/// stepping of the whole cycle to 5e-8 of the maximum (2.2e-8 seen; the
/// same at rtol 1e-12, so this is the midpoint rule's own error), with and
/// without damping, one order and all orders. The frozen-tension blocks
/// this replaced were 2.5e-5 off at 3000 kg, all orders at their worst
/// phases.
#[test]
fn drifting_tension_matches_time_stepping() {
    let base = study::load(&common::study_path("p16-friction-hoist.toml")).unwrap();
    let all: Vec<Order> = (1..=3).map(|m| Order::new(m, 1e-3)).collect();
    let cases: [(f64, f64, f64, Vec<Order>); 6] = [
        (7.706, 0.0, 3000.0, all.clone()),
        (7.706, 0.0, 20_000.0, vec![Order::new(3, 1e-3)]),
        (7.86, 0.0, 3000.0, all.clone()),
        (7.86, 0.003, 12_000.0, vec![Order::new(2, 1e-3)]),
        (7.55, 0.0, 0.0, all.clone()),
        (7.55, 0.0, 29_800.0, vec![Order::new(3, 1e-3)]),
    ];
    for (rho, zeta, payload, orders) in cases {
        let mut s = base.clone();
        s.ropes.rho = rho;
        s.damping_ratio = zeta;
        s.solver.rtol = 1e-11;
        let s = study::revalidate(s).unwrap();
        let (a, b, intervals) = both(&s, payload, orders.clone());
        assert!(intervals > 0, "ρ = {rho}: the stage must be propagated");
        assert!(
            (a - b).abs() < 5e-8 * b,
            "ρ = {rho}, ζ = {zeta}, {payload} kg, {} orders: propagated {a} vs stepped {b}",
            orders.len()
        );
    }
}

/// Near the 10 % limit: tail ropes of 7.0 kg/m (against the balanced
/// 10.27) make T_c fall by about 8.9 % over the stage at 0 kg. The midpoint
/// rule's error grows with the drift rate: against time stepping at rtol
/// 1e-11 it is within 1e-6 of the maximum (4.8e-7 seen at 3000 kg, order 3;
/// the time-stepped stages at the default rtol 1e-8 are about as far).
#[test]
fn a_drift_near_the_limit_stays_within_1e_6() {
    let mut s = study::load(&common::study_path("p16-friction-hoist.toml")).unwrap();
    s.ropes.rho_tail = 7.0;
    s.solver.rtol = 1e-11;
    let s = study::revalidate(s).unwrap();
    let all: Vec<Order> = (1..=3).map(|m| Order::new(m, 1e-3)).collect();
    for (payload, orders) in [
        (0.0, all.clone()),
        (3000.0, vec![Order::new(3, 1e-3)]),
        (20_000.0, vec![Order::new(2, 1e-3)]),
    ] {
        let (a, b, intervals) = both(&s, payload, orders);
        assert!(intervals > 0, "{payload} kg: the stage must be propagated");
        assert!((a - b).abs() < 1e-6 * b, "{payload} kg: propagated {a} vs stepped {b}");
    }
}

/// A tail far off balance (6 kg/m: T_c falls by about 11.7 % over the
/// stage) is beyond the 10 % limit: it is time-stepped.
#[test]
fn not_used_when_the_tension_varies_much() {
    let mut s = study::load(&common::study_path("p16-friction-hoist.toml")).unwrap();
    s.ropes.rho_tail = 6.0;
    let s = study::revalidate(s).unwrap();
    let (a, b, intervals) = both(&s, 0.0, vec![Order::new(2, 1e-3)]);
    assert_eq!(intervals, 0);
    assert!((a - b).abs() < 1e-12 * b);
}
