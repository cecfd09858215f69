//! The worst wobble phase, exactly (docs/model.md eqs. (51)–(52)): the
//! envelope of the 2M forcing columns against simulations at chosen phases.
//! Expected values come from independent runs of the catenary model at those
//! phases (`simulate_cycle`), not from the envelope.

mod common;

use hoist::model::excitation::Order;
use hoist::solve::envelope::simulate_envelope;
use hoist::solve::{Case, simulate_cycle};

fn study() -> hoist::study::Study {
    hoist::study::load(&common::study_path("p16-reproduction.toml")).unwrap()
}

fn case(load: f64, orders: &[(u32, f64, f64)]) -> Case {
    Case {
        payload: load,
        orders: orders
            .iter()
            .map(|&(m, a, p)| Order {
                m,
                amplitude: a,
                phase: p,
            })
            .collect(),
    }
}

fn max_at(s: &hoist::study::Study, c: &Case) -> f64 {
    simulate_cycle(s, c, false).unwrap().max_abs_midspan
}

/// The envelope's study-phase maxima equal direct runs at those phases, for
/// all orders together and each alone, to solver accuracy (rel. 1e-4: the
/// columns share one step-size control, a direct run has its own).
#[test]
fn study_phases_equal_direct_runs() {
    let s = study();
    let c = case(3000.0, &[(1, 1e-3, 0.0), (2, 1e-3, 0.7), (3, 2e-3, -1.2)]);
    let env = simulate_envelope(&s, &c, &[]).unwrap();
    let direct = max_at(&s, &c);
    assert!(
        (env.study.max / direct - 1.0).abs() < 1e-4,
        "{} vs {direct}",
        env.study.max
    );
    for (j, o) in c.orders.iter().enumerate() {
        let one = max_at(
            &s,
            &Case {
                payload: 3000.0,
                orders: vec![*o],
            },
        );
        let got = env.study_per_order[j].max;
        assert!((got / one - 1.0).abs() < 1e-4, "order {}: {got} vs {one}", o.m);
    }
}

/// Worst phase against brute force over a 15° phase grid for order 2 alone
/// at 3000 kg (near its resonance): the grid's best run is never above the
/// envelope (beyond solver accuracy) and within cos 7.5° of it; a run at the
/// reported phase reproduces it.
#[test]
fn worst_phase_of_one_order_against_brute_force() {
    let s = study();
    let env = simulate_envelope(&s, &case(3000.0, &[(2, 1e-3, 0.0)]), &[]).unwrap();
    let w = env.worst_per_order[0].max;
    let mut best: f64 = 0.0;
    for k in 0..24 {
        let p = k as f64 * std::f64::consts::TAU / 24.0;
        best = best.max(max_at(&s, &case(3000.0, &[(2, 1e-3, p)])));
    }
    assert!(best <= w * (1.0 + 1e-4), "grid {best} above envelope {w}");
    assert!(best >= w * (7.5f64.to_radians()).cos(), "grid {best} vs envelope {w}");
    let at = max_at(&s, &case(3000.0, &[(2, 1e-3, env.worst_per_order[0].phases[0])]));
    assert!((at / w - 1.0).abs() < 1e-4, "direct {at} vs envelope {w}");
    println!(
        "order 2 at 3000 kg: zero phase {:.3} mm, worst {:.3} mm at {:.1}°",
        env.study.max * 1e3,
        w * 1e3,
        env.worst_per_order[0].phases[0].to_degrees()
    );
}

/// All orders: a direct run at the reported worst phases reproduces the
/// worst case, and no random phases exceed it.
#[test]
fn worst_phases_of_all_orders_are_attained_and_not_exceeded() {
    let s = study();
    let orders = [(1, 1e-3, 0.0), (2, 1e-3, 0.0), (3, 1e-3, 0.0)];
    let samples: Vec<Vec<f64>> = (1..=16)
        .map(|k| hoist::sweep::phases::sample(2026, 3000.0, k, 3))
        .collect();
    let env = simulate_envelope(&s, &case(3000.0, &orders), &samples).unwrap();
    let w = env.worst.max;
    let attained: Vec<(u32, f64, f64)> = orders
        .iter()
        .zip(&env.worst.phases)
        .map(|(&(m, a, _), &p)| (m, a, p))
        .collect();
    let at = max_at(&s, &case(3000.0, &attained));
    assert!((at / w - 1.0).abs() < 1e-4, "direct {at} vs envelope {w}");
    for k in 1..=16 {
        let p = hoist::sweep::phases::sample(2026, 3000.0, k, 3);
        let random: Vec<(u32, f64, f64)> = orders.iter().zip(&p).map(|(&(m, a, _), &q)| (m, a, q)).collect();
        let r = max_at(&s, &case(3000.0, &random));
        assert!(r <= w * (1.0 + 1e-4), "sample {k}: {r} above {w}");
        // The same sample from the envelope's columns, without a run of its own.
        let from_columns = env.samples[k as usize - 1].max;
        assert!(
            (from_columns / r - 1.0).abs() < 1e-4,
            "sample {k}: {from_columns} vs {r}"
        );
    }
    println!(
        "all orders at 3000 kg: zero phase {:.3} mm, worst {:.3} mm at {:?} deg, t = {:.2} s",
        env.study.max * 1e3,
        w * 1e3,
        env.worst
            .phases
            .iter()
            .map(|p| p.to_degrees().round())
            .collect::<Vec<_>>(),
        env.worst.time
    );
}

/// Orders given out of order give the same worst case, with each order's
/// phase reported against that order, and the worst case is never below the
/// study phases' case.
#[test]
fn unsorted_orders_give_the_same_worst_case() {
    let s = study();
    let sorted = [(1, 1e-3, 0.0), (2, 2e-3, 0.0), (3, 1e-3, 0.0)];
    let shuffled = [(3, 1e-3, 0.0), (1, 1e-3, 0.0), (2, 2e-3, 0.0)];
    let a = simulate_envelope(&s, &case(2500.0, &sorted), &[]).unwrap();
    let b = simulate_envelope(&s, &case(2500.0, &shuffled), &[]).unwrap();
    assert!(
        (a.worst.max / b.worst.max - 1.0).abs() < 1e-12,
        "{} vs {}",
        a.worst.max,
        b.worst.max
    );
    assert!(a.worst.max >= a.study.max);
    for (j, &(m, _, _)) in shuffled.iter().enumerate() {
        let i = sorted.iter().position(|o| o.0 == m).unwrap();
        let d = (a.worst.phases[i] - b.worst.phases[j]).rem_euclid(std::f64::consts::TAU);
        assert!(
            d.min(std::f64::consts::TAU - d) < 1e-9,
            "order {m}: {} vs {}",
            a.worst.phases[i],
            b.worst.phases[j]
        );
        assert!((a.worst_per_order[i].max / b.worst_per_order[j].max - 1.0).abs() < 1e-12);
    }
}

/// The worst-only run (`simulate_worst`, used by the uncertainty bands)
/// gives the full envelope's all-orders worst case, bit for bit (the same
/// integration; only the other maxima are skipped), and that worst case
/// is at least every other maximum of the case: each order alone at its
/// worst phase, the study's phases, and random phase sets.
#[test]
fn worst_only_run_bounds_every_other_maximum() {
    let s = study();
    let c = case(3000.0, &[(1, 1e-3, 0.3), (2, 1e-3, 1.1), (3, 1e-3, 2.0)]);
    let sets: Vec<Vec<f64>> = (0..6)
        .map(|k| (0..3).map(|j| ((k * 7 + j * 3) % 11) as f64 * 0.57).collect())
        .collect();
    let full = simulate_envelope(&s, &c, &sets).unwrap();
    let worst = hoist::solve::envelope::simulate_worst(&s, &c).unwrap();
    assert_eq!(worst.worst, full.worst);
    assert_eq!(worst.worst_unit, full.worst_unit);
    let others = full
        .worst_per_order
        .iter()
        .chain(full.study_per_order.iter())
        .chain(std::iter::once(&full.study))
        .chain(full.samples.iter());
    for p in others {
        // The envelope is sampled between steps (docs/model.md §9): a
        // maximum of another curve may stand above it by that error only.
        assert!(
            p.max <= worst.worst.max * (1.0 + 1e-6),
            "{} above the worst case {}",
            p.max,
            worst.worst.max
        );
    }
}
