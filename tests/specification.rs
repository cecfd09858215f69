//! The report's wobble-tolerance specification holds as printed: applied
//! the way a user would (every order at the printed equal tolerance, or each
//! at its printed per-order value), the governing criterion's worst case
//! over the operating range stays within the required margin. The check
//! runs the worst-phase envelope of every load at those amplitudes
//! (`simulate_envelope`), not the plan solver.

mod common;

use hoist::analysis::specification::specify;
use hoist::model::excitation::Order;
use hoist::solve::Case;
use hoist::solve::envelope::simulate_envelope;

/// The P16 reproduction study on a 500 kg grid (its order-2 band at
/// 3000 kg is on it), without design searches or bands.
fn study() -> hoist::study::Study {
    let text = common::edited(
        &common::reproduction_with(500, ""),
        &[("uncertainty", None), ("reference", None)],
    );
    hoist::study::parse(&text, &common::study_path("p16-reproduction.toml")).unwrap()
}

/// The worst case over all phases and the operating loads with `orders`.
fn worst_over_range(s: &hoist::study::Study, orders: &[Order]) -> f64 {
    let fine = hoist::analysis::design::operating_study(s).unwrap();
    fine.sweep
        .loads
        .iter()
        .map(|&payload| {
            let case = Case {
                payload,
                orders: orders.to_vec(),
            };
            simulate_envelope(s, &case, &[]).unwrap().worst.max * 1e3
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_printed_tolerances_hold_on_the_governing_criterion() {
    let s = study();
    let sweep = hoist::analysis::sweep::run(&s, None, true, false, &hoist::sweep::Silent).unwrap();
    let spec = specify(&s, &sweep, &hoist::sweep::Silent).unwrap();
    assert!((spec.required_mm - 175.0 * 0.9).abs() < 1e-9, "{}", spec.required_mm);
    // Printed as the report prints them: three decimals, rounded down.
    let printed = |b: f64| hoist::output::floor_text(b, 3).parse::<f64>().unwrap();
    let equal = printed(spec.equal_mm.unwrap());
    let orders: Vec<u32> = s.active_orders().iter().map(|o| o.m).collect();
    let at = |b: &[f64]| -> Vec<Order> { orders.iter().zip(b).map(|(&m, &b)| Order::new(m, b * 1e-3)).collect() };
    let w_equal = worst_over_range(&s, &at(&vec![equal; orders.len()]));
    assert!(
        w_equal <= spec.required_mm,
        "equal B = {equal} mm: {w_equal} mm > {} mm",
        spec.required_mm
    );
    // Linear in B and binding at one load: the printed value uses nearly all of the budget.
    assert!(
        w_equal >= spec.required_mm * (1.0 - 2e-3),
        "equal B = {equal} mm leaves {w_equal} mm"
    );
    let plan: Vec<f64> = spec.per_order().iter().map(|p| printed(p.1)).collect();
    assert_eq!(plan.len(), orders.len());
    let w_plan = worst_over_range(&s, &at(&plan));
    assert!(
        w_plan <= spec.required_mm,
        "plan {plan:?} mm: {w_plan} mm > {} mm",
        spec.required_mm
    );
    // The equal tolerance is within the plan's budget: no order of an optimal
    // plan can be below the equal value on every order at once.
    assert!(plan.iter().any(|&b| b >= equal), "{plan:?} vs equal {equal}");
}

/// A margin and weights given in the study are used: with four times the
/// weight on order 3, order 3 gets a clearly larger tolerance and order 2
/// (limited by the rope, not its bound) none larger than with equal weights
/// at the same margin.
#[test]
fn the_margin_and_weights_are_the_studys() {
    let with = |weights: &[f64]| {
        let text = common::edited(
            &common::reproduction_with(500, ""),
            &[
                ("criteria.tolerance_margin_percent", Some(20.0.into())),
                (
                    "criteria.tolerance_weights",
                    Some(toml::Value::Array(weights.iter().map(|&w| w.into()).collect())),
                ),
            ],
        );
        let s = hoist::study::parse(&text, &common::study_path("p16-reproduction.toml")).unwrap();
        let sweep = hoist::analysis::sweep::run(&s, None, true, false, &hoist::sweep::Silent).unwrap();
        specify(&s, &sweep, &hoist::sweep::Silent).unwrap()
    };
    let equal = with(&[1.0, 1.0, 1.0]);
    let heavy = with(&[1.0, 1.0, 4.0]);
    assert!((equal.required_mm - 140.0).abs() < 1e-9);
    assert_eq!(heavy.weights, vec![1.0, 1.0, 4.0]);
    let (e, h) = (equal.per_order(), heavy.per_order());
    assert!(h[2].1 > 1.05 * e[2].1, "order 3: {} vs {} mm", h[2].1, e[2].1);
    // (An order at its search bound stays there, up to the final scaling.)
    assert!(!e[1].2, "order 2 is limited by the rope: the test compares it");
    for j in (0..2).filter(|&j| !e[j].2) {
        assert!(
            h[j].1 <= e[j].1 * (1.0 + 1e-6),
            "order {}: {} vs {} mm",
            j + 1,
            h[j].1,
            e[j].1
        );
    }
}
