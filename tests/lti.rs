//! The exact constant-speed stage agrees with full time stepping (within
//! 1e-4 of the maximum at the study's rtol; 1e-7 at rtol 1e-11 when the
//! tension drifts over the stage), and is used only where the stage is
//! linear time-invariant or its tension drifts by at most 10 %.

mod common;

use hoist::model::excitation::{Order, PhaseLaw};
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Revision, Study};

fn both(s: &Study, payload: f64, orders: Vec<Order>) -> (f64, f64, u64) {
    let case = Case { payload, orders };
    let exact = s.revised([Revision::ExactConstantSpeed(true)]).unwrap();
    let stepped = s.revised([Revision::ExactConstantSpeed(false)]).unwrap();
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
    let s = study::load(&common::study_path("p16-reproduction.toml"))
        .unwrap()
        .revised([Revision::DampingRatio(0.01), Revision::PhaseLaw(PhaseLaw::Paper)])
        .unwrap();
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
/// stage is then solved interval by interval by the Magnus exponential at
/// the midpoint of each (docs/model.md eq. (33c)). At tight tolerances
/// (rtol 1e-11, so that the time-stepped stages contribute about 1e-9) it
/// agrees with time stepping of the whole cycle to 1e-7 of the maximum
/// (5.8e-8 seen: the septic interpolation (33d) at the step limit; at half
/// of it 3.9e-9), with and without damping, one order and all orders.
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
        let s = base
            .revised([
                Revision::RopeDensityKgPerM(rho),
                Revision::DampingRatio(zeta),
                Revision::Rtol(1e-11),
            ])
            .unwrap();
        let (a, b, intervals) = both(&s, payload, orders.clone());
        assert!(intervals > 0, "ρ = {rho}: the stage must be propagated");
        assert!(
            (a - b).abs() < 1e-7 * b,
            "ρ = {rho}, ζ = {zeta}, {payload} kg, {} orders: propagated {a} vs stepped {b}",
            orders.len()
        );
    }
}

/// Near the 10 % limit: tail ropes of 7.0 kg/m (against the balanced
/// 10.27) make T_c fall by about 8.9 % over the stage at 0 kg. With the
/// Magnus correction of eq. (33c) the error does not grow with the drift
/// rate: against time stepping at rtol 1e-11 it is within 1e-7 of the
/// maximum (2.4e-8 seen).
#[test]
fn a_drift_near_the_limit_stays_within_1e_7() {
    let s = study::load(&common::study_path("p16-friction-hoist.toml"))
        .unwrap()
        .revised([Revision::TailRopeDensityKgPerM(7.0), Revision::Rtol(1e-11)])
        .unwrap();
    let all: Vec<Order> = (1..=3).map(|m| Order::new(m, 1e-3)).collect();
    for (payload, orders) in [
        (0.0, all.clone()),
        (3000.0, vec![Order::new(3, 1e-3)]),
        (20_000.0, vec![Order::new(2, 1e-3)]),
    ] {
        let (a, b, intervals) = both(&s, payload, orders);
        assert!(intervals > 0, "{payload} kg: the stage must be propagated");
        assert!((a - b).abs() < 1e-7 * b, "{payload} kg: propagated {a} vs stepped {b}");
    }
}

/// A tail far off balance (6 kg/m: T_c falls by about 11.7 % over the
/// stage) is beyond the 10 % limit: it is time-stepped (no propagated
/// interval), and accurately: within 1e-6 of the maximum (4.4e-8 seen) of an independent
/// reference, time stepping at rtol 1e-11 (a thousand times tighter than
/// the study's).
#[test]
fn not_used_when_the_tension_varies_much() {
    let s = study::load(&common::study_path("p16-friction-hoist.toml"))
        .unwrap()
        .revised([Revision::TailRopeDensityKgPerM(6.0)])
        .unwrap();
    let orders = vec![Order::new(2, 1e-3)];
    let (a, _, intervals) = both(&s, 0.0, orders.clone());
    assert_eq!(intervals, 0);
    let tight = s
        .revised([Revision::ExactConstantSpeed(false), Revision::Rtol(1e-11)])
        .unwrap();
    let reference = simulate_cycle(&tight, &Case { payload: 0.0, orders }, false)
        .unwrap()
        .max_abs_midspan;
    assert!(
        (a - reference).abs() < 1e-6 * reference,
        "time-stepped {a} vs rtol 1e-11 {reference}"
    );
}

/// The drifting stage's propagation alone (eq. (33c)): the state at the
/// end of a 20 s stage whose c² falls by 10 %, against DOP853 at rtol 1e-12
/// of the same non-autonomous ODE, for intervals of 0.02 and 0.01 s (four
/// modes, so that ω_N Δ ≤ 0.84 and the expansions are in their asymptotic
/// range). With the Magnus term the error falls at least 2^3.5-fold (8.4e-9
/// → 5.4e-10 seen: fourth order); without it (the exponential midpoint rule,
/// `c2_rate` = 0) 2^1.5–2^2.5-fold (2.3e-6 → 5.6e-7: second order), and is
/// more than 100 times larger.
#[test]
fn the_drifting_stage_is_fourth_order_in_the_interval() {
    use hoist::model::catenary::{Catenary, OperatingPoint};
    use hoist::model::motion::Kinematics;
    use hoist::solve::lti::ConstantStage;
    let cat = Catenary::new(4, 43.88, 0.003);
    let (speed, radius) = (9.31, 2.25);
    let (t0, t1) = (13.3, 33.3);
    let (c2_start, c2_rate) = (2.2e4, -0.1 * 2.2e4 / 20.0);
    let c2_at = |t: f64| c2_start + c2_rate * (t - t0);
    let exc = common::two_order_wobble(radius);
    let kin = |t: f64| Kinematics {
        s: speed * t,
        v: speed,
        a: 0.0,
    };
    let op = |t: f64| OperatingPoint {
        c2: c2_at(t),
        v: -speed,
        ax: 0.0,
        end: exc.at(t, &kin(t)),
    };
    let (y0, reference) = common::stage_reference(&cat, op, (t0, t1));
    // `rate` = 0 drops the commutator: the exponential midpoint rule.
    let error = |dt: f64, rate: f64| {
        let stage = ConstantStage::drifting(
            &cat,
            &op(0.5 * (t0 + t1)),
            c2_at,
            rate,
            std::slice::from_ref(&exc),
            speed / radius,
            (t0, t1),
            dt,
        )
        .expect("the series converges");
        let mut y = y0.clone();
        stage.propagate(&mut y, |t| kin(t).s / radius, |_, _, _, _| {});
        common::relative_error(&y, &reference)
    };
    let (coarse, fine) = (error(0.02, c2_rate), error(0.01, c2_rate));
    let (mid_coarse, mid_fine) = (error(0.02, 0.0), error(0.01, 0.0));
    let detail = format!("Magnus {coarse:.3e} → {fine:.3e}, midpoint {mid_coarse:.3e} → {mid_fine:.3e}");
    assert!(coarse / fine > 2f64.powf(3.5), "not fourth order: {detail}");
    let mid_order = (mid_coarse / mid_fine).log2();
    assert!(
        (1.5..2.5).contains(&mid_order),
        "the midpoint rule is second order: {detail}"
    );
    assert!(fine < 0.01 * mid_fine, "{detail}");
}
