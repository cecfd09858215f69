//! The order-sensitivity table (docs/model.md §12c, eq. (61)): which
//! orders resonate follows from the string's harmonic spectrum, each gain
//! is the order's own worst-phase maximum, and the mode ladder converges.

mod common;

use hoist::analysis::order_sensitivity::{self, TOLERANCE};
use hoist::model::excitation::Order;
use hoist::solve::Case;
use hoist::solve::envelope::simulate_worst;
use hoist::study::{self, Revision};

fn reproduction() -> study::Study {
    study::load(&common::study_path("p16-reproduction.toml")).unwrap()
}

/// On the reproduction study at 3000 kg (the governing load of its
/// report), orders 1…16: f/f₁ of order m is m times that of order 1 and
/// its frequency is m·v/(2πR) (eq. (61)'s table against the closed form);
/// the orders whose ratio is within 0.05 of an odd integer (2, 6, 10, 14:
/// they meet modes 1, 3, 5, 7, which move the midspan) have gains at
/// least five times every other order's, those at an even integer (4, 8,
/// 12, 16: modes 2, 4, 6, 8, with a node at midspan) included; every order
/// converges in the modes.
#[test]
fn the_orders_that_meet_an_odd_mode_are_the_ones_that_resonate() {
    let s = reproduction();
    let t = order_sensitivity::friction(&s, 3000.0, 16).unwrap();
    assert!(t.converged, "{:?}", t.mode_counts);
    assert_eq!(t.rows.len(), 16);
    let f_e = s.profile.max_speed / (2.0 * std::f64::consts::PI * s.sheave_radius);
    let r1 = t.rows[0].ratio_to_f1.0;
    let near = |x: f64, k: f64| (x - k).abs() < 0.05;
    let mut resonant = Vec::new();
    for r in &t.rows {
        let m = r.order as f64;
        assert!((r.excitation_hz - m * f_e).abs() < 1e-12 * m * f_e);
        assert!((r.ratio_to_f1.0 - m * r1).abs() < 1e-12 * m * r1);
        let x = r.ratio_to_f1.0;
        if [1.0, 3.0, 5.0, 7.0].iter().any(|&k| near(x, k)) {
            resonant.push(r.order);
        }
        let last = *r.gains_by_modes.last().unwrap();
        assert_eq!(r.gain_mm_per_mm, last);
        assert!(r.modes_needed.is_some(), "order {}", r.order);
        assert!((r.amplitude_alone_mm * r.gain_mm_per_mm - 175.0).abs() < 1e-9);
    }
    assert_eq!(resonant, vec![2, 6, 10, 14]);
    let gain = |m: u32| t.rows[m as usize - 1].gain_mm_per_mm;
    let low = resonant.iter().map(|&m| gain(m)).fold(f64::INFINITY, f64::min);
    for r in t.rows.iter().filter(|r| !resonant.contains(&r.order)) {
        assert!(
            low > 5.0 * r.gain_mm_per_mm,
            "order {}: {} vs {low}",
            r.order,
            r.gain_mm_per_mm
        );
    }
    // The last step of the ladder moves no gain by more than the tolerance.
    for r in &t.rows {
        let g = &r.gains_by_modes;
        let (a, b) = (g[g.len() - 2], g[g.len() - 1]);
        assert!((a - b).abs() <= TOLERANCE * b, "order {}: {a} → {b}", r.order);
    }
}

/// Each gain is that order's worst-phase maximum at 1 mm: orders 3 and 6
/// run alone (two columns, their own step limit) at the table's last mode
/// count agree with the table (all orders' columns in one run) within 1e-5.
#[test]
fn each_gain_is_the_order_run_alone() {
    let s = reproduction();
    let t = order_sensitivity::friction(&s, 8000.0, 6).unwrap();
    let n = *t.mode_counts.last().unwrap();
    let alone = s.revised([Revision::Modes(n)]).unwrap();
    for m in [3u32, 6] {
        let case = Case {
            payload: 8000.0,
            orders: vec![Order::new(m, 1e-3)],
        };
        let direct = simulate_worst(&alone, &case).unwrap().worst.max / 1e-3;
        let table = t.rows[m as usize - 1].gain_mm_per_mm;
        assert!(
            (direct - table).abs() < 1e-5 * direct,
            "order {m}: alone {direct} vs table {table}"
        );
    }
}
