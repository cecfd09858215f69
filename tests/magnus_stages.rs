//! The accelerating and decelerating stages propagated interval by interval
//! by the fourth-order Magnus exponential (docs/model.md eq. (33e),
//! `solver.accelerating_stages = "magnus"`) agree with DOP853 time stepping
//! at a tight tolerance, and their error falls at fourth order in the
//! interval.

mod common;

use hoist::model::catenary::{Catenary, OperatingPoint};
use hoist::model::excitation::Order;
use hoist::model::motion::Kinematics;
use hoist::solve::envelope::simulate_worst;
use hoist::solve::lti::ConstantStage;
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Revision, Study};

/// An accelerating stage of a four-mode damped catenary from a nonzero
/// state: V from 0 to 9.31 m/s in 13.3 s, c² quadratic in time (as under a
/// tension law that counts the rope's weight), orders 2 and 3 on the
/// sheave angle θ = s/R, which accelerates with the rope. The end state
/// against DOP853 at rtol 1e-12, with intervals of 40 and 20 ms: the
/// error falls at least 2^3.5-fold (1.1e-6 → 6.6e-8 seen: fourth order).
#[test]
fn the_accelerating_stage_is_fourth_order_in_the_interval() {
    let cat = Catenary::new(4, 43.88, 0.003);
    let (accel, radius, (t0, t1)) = (0.7, 2.25, (0.0, 13.3));
    let c2_at = |t: f64| 2.2e4 * (1.0 + 0.004 * t - 0.0002 * t * t);
    let exc = common::two_order_wobble(radius);
    let kin = |t: f64| Kinematics {
        s: 0.5 * accel * t * t,
        v: accel * t,
        a: accel,
    };
    // Lifting: the rope runs from the sheave to the pulley (V < 0).
    let op = |t: f64| OperatingPoint {
        c2: c2_at(t),
        v: -kin(t).v,
        ax: -accel,
        end: exc.at(t, &kin(t)),
    };
    let (y0, reference) = common::stage_reference(&cat, op, (t0, t1));
    let error = |dt: f64| {
        let stage = ConstantStage::varying(
            &cat,
            std::slice::from_ref(&exc),
            (t0, t1),
            dt,
            |t| OperatingPoint {
                end: Default::default(),
                ..op(t)
            },
            |t| {
                let (_, thd, thdd) = exc.angle(t, &kin(t));
                (thd, thdd)
            },
        )
        .expect("the series converges");
        let mut y = y0.clone();
        stage.propagate(&mut y, |t| exc.angle(t, &kin(t)).0, |_, _, _, _| {});
        common::relative_error(&y, &reference)
    };
    let (coarse, fine) = (error(0.04), error(0.02));
    println!("Magnus: {coarse:.2e} (Δ = 40 ms) → {fine:.2e} (Δ = 20 ms)");
    assert!(coarse < 3e-6, "Δ = 40 ms: {coarse:e}");
    assert!(
        coarse / fine > 2f64.powf(3.5),
        "{coarse:e} → {fine:e}: not fourth order"
    );
}

fn bundled(name: &str) -> Study {
    study::load(&common::study_path(name)).unwrap()
}

/// The bundled friction studies' worst-phase maxima (all three orders, six
/// forcing columns) and one order alone with the accelerating and
/// decelerating stages propagated by eq. (33e) at the step limit, against
/// DOP853 at rtol 1e-11, at loads from empty to full: within 5e-6 of the
/// maximum (up to 1.5e-6 seen), no step of the stages time-stepped.
#[test]
fn magnus_stages_match_time_stepping() {
    for name in ["p16-friction-hoist.toml", "p16-reproduction.toml"] {
        let magnus = bundled(name)
            .revised([Revision::Rtol(1e-6), Revision::MagnusAcceleratingStages(true)])
            .unwrap();
        let stepped = bundled(name).revised([Revision::Rtol(1e-11)]).unwrap();
        for payload in [0.0, 3000.0, 20_000.0] {
            let case = Case {
                payload,
                orders: magnus.active_orders(),
            };
            let a = simulate_worst(&magnus, &case).unwrap();
            let b = simulate_worst(&stepped, &case).unwrap();
            assert_eq!(a.stats.steps, 0, "{name} {payload} kg: every stage propagated");
            let rel = (a.worst.max - b.worst.max).abs() / b.worst.max;
            println!(
                "{name} {payload} kg worst phase: {} vs {} mm ({rel:.1e})",
                a.worst.max * 1e3,
                b.worst.max * 1e3
            );
            assert!(
                rel < 5e-6,
                "{name} {payload} kg: {} vs {} ({rel:e})",
                a.worst.max,
                b.worst.max
            );
            let one = Case {
                payload,
                orders: vec![Order::new(2, 1e-3)],
            };
            let (a, b) = (
                simulate_cycle(&magnus, &one, false).unwrap(),
                simulate_cycle(&stepped, &one, false).unwrap(),
            );
            assert_eq!(a.stats.steps, 0);
            let rel = (a.max_abs_midspan - b.max_abs_midspan).abs() / b.max_abs_midspan;
            assert!(
                rel < 5e-6,
                "{name} {payload} kg order 2: {} vs {} ({rel:e})",
                a.max_abs_midspan,
                b.max_abs_midspan
            );
        }
    }
}

/// One series in time and payload for every load of a range (docs/model.md
/// eq. (33f), as the uncertainty bands use it): the worst-phase maxima of
/// both bundled friction studies at loads inside the range (two of them
/// between its nodes) agree with each load's own Magnus stages and with
/// DOP853 at rtol 1e-11 within 5e-6; a load outside the range and a study
/// that is not the cache's (another rope density, a rope's tension cell),
/// even when it comes first, build their own.
#[test]
fn a_payload_family_matches_each_loads_own_stages() {
    use hoist::solve::envelope::simulate_worst_shared;
    use hoist::solve::family::FamilyCache;
    for name in ["p16-friction-hoist.toml", "p16-reproduction.toml"] {
        let own = bundled(name)
            .revised([Revision::Rtol(1e-6), Revision::MagnusAcceleratingStages(true)])
            .unwrap();
        let cache = FamilyCache::new(&own, 0.0, 20_000.0);
        let shared = Some(&cache);
        // A study of another rope density that reaches the cache first
        // neither uses nor builds it.
        let other = own
            .revised([Revision::RopeDensityKgPerM(own.ropes.rho * 1.01)])
            .unwrap();
        let at_3000 = Case {
            payload: 3000.0,
            orders: own.active_orders(),
        };
        assert_eq!(
            simulate_worst_shared(&other, &at_3000, shared).unwrap().worst.max,
            simulate_worst(&other, &at_3000).unwrap().worst.max
        );
        // Nor does a rope's cell of eq. (54d) cloned from the case study
        // (its tension scaled), the one such caller of the bands.
        let cell = own.revised([Revision::RopeTensionFactor(0.97)]).unwrap();
        assert_eq!(
            simulate_worst_shared(&cell, &at_3000, shared).unwrap().worst.max,
            simulate_worst(&cell, &at_3000).unwrap().worst.max
        );
        assert_eq!(
            (cache.built(), cache.uses()),
            (vec![false, false], 0),
            "{name}: a foreign study left the cache"
        );
        let stepped = bundled(name).revised([Revision::Rtol(1e-11)]).unwrap();
        for payload in [0.0, 3000.0, 7345.0, 16_020.0, 20_000.0] {
            let case = Case {
                payload,
                orders: own.active_orders(),
            };
            let a = simulate_worst_shared(&own, &case, shared).unwrap().worst.max;
            let b = simulate_worst(&own, &case).unwrap().worst.max;
            let c = simulate_worst(&stepped, &case).unwrap().worst.max;
            let (ab, ac) = ((a - b).abs() / b, (a - c).abs() / c);
            println!("{name} {payload} kg: family {a:.9e} own {b:.9e} stepped {c:.9e} ({ab:.1e}, {ac:.1e})");
            assert!(ab < 5e-6 && ac < 5e-6, "{name} {payload} kg: {a} vs {b} vs {c}");
        }
        assert_eq!(cache.built(), vec![true, true], "{name}: both stages from the family");
        assert_eq!(cache.uses(), 10, "{name}: five loads, two stages each");
        // Outside the range: its own stages, the same numbers as without
        // the cache.
        let outside = Case {
            payload: 20_500.0,
            orders: own.active_orders(),
        };
        assert_eq!(
            simulate_worst_shared(&own, &outside, shared).unwrap().worst.max,
            simulate_worst(&own, &outside).unwrap().worst.max
        );
        assert_eq!(cache.uses(), 10);
    }
}
