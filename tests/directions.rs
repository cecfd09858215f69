//! Lifting and lowering: the same hoist run both ways.

mod common;

use hoist::model::excitation::Order;
use hoist::model::tension::Direction;
use hoist::solve::{Case, simulate_cycle};
use hoist::study;

/// Under the conveyance-and-payload law the catenary sees g + a while
/// lifting and g − a while lowering, so the stage-1 and stage-3 tensions
/// swap and the f₁ range over the cycle is the same; the response differs
/// (the gyroscopic terms change sign with V and the stages swap) but stays
/// of the same order away from resonance.
#[test]
fn lowering_mirrors_lifting_frequencies() {
    let lift = study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    let mut lower = lift.clone();
    lower.ropes.direction = Direction::Lowering;
    lower.ropes.vertical_length0 = lift.ropes.vertical_length(lift.profile.travel());
    lower.ropes.tail_length0 = lift.ropes.tail_length(lift.profile.travel());
    let lower = study::revalidate(lower).unwrap();
    let case = Case {
        payload: 20_000.0,
        orders: vec![Order::new(2, 1e-3)],
    };
    let a = simulate_cycle(&lift, &case, false).unwrap();
    let b = simulate_cycle(&lower, &case, false).unwrap();
    assert!((a.f1_range.0 - b.f1_range.0).abs() < 1e-12 && (a.f1_range.1 - b.f1_range.1).abs() < 1e-12);
    assert!((a.catenary_tension_range.0 - b.catenary_tension_range.0).abs() < 1e-6);
    let ratio = b.max_abs_midspan / a.max_abs_midspan;
    assert!(ratio > 0.3 && ratio < 3.0, "lowering/lifting = {ratio}");
    assert!(
        (a.max_abs_midspan - b.max_abs_midspan).abs() > 1e-9,
        "the two directions must not coincide"
    );
}
