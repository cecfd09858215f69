//! Convergence of the maximum midspan amplitude on P16 cases: < 1 % change
//! from N to 2N modes and from rtol to rtol/10 (docs/model.md eq. (47)), for both
//! tension laws and both phase laws.

mod common;

use hoist::model::excitation::{Order, PhaseLaw};
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Revision, Study};

fn load(name: &str) -> Study {
    study::load(&common::study_path(name)).unwrap()
}

fn max_mm(s: &Study, payload: f64, m: u32) -> f64 {
    let case = Case {
        payload,
        orders: vec![Order::new(m, 1e-3)],
    };
    simulate_cycle(s, &case, false).unwrap().max_abs_midspan * 1e3
}

fn assert_converged(base: &Study, payload: f64, m: u32) {
    let a = max_mm(base, payload, m);
    let more_modes = base.revised([Revision::Modes(base.modes * 2)]).unwrap();
    let b = max_mm(&more_modes, payload, m);
    let tighter = base.revised([Revision::Rtol(base.solver.rtol / 10.0)]).unwrap();
    let c = max_mm(&tighter, payload, m);
    let label = format!("{} {} law, {payload} kg, order {m}", base.name, base.phase_law.name());
    assert!(
        (a - b).abs() < 0.01 * b,
        "{label}: N={} {a} mm vs N={} {b} mm",
        base.modes,
        more_modes.modes
    );
    assert!(
        (a - c).abs() < 0.01 * c,
        "{label}: rtol {} {a} mm vs {} {c} mm",
        base.solver.rtol,
        tighter.solver.rtol
    );
}

#[test]
fn reproduction_order2_near_resonance() {
    let s = load("p16-reproduction.toml");
    for payload in [2500.0, 3000.0] {
        assert_converged(&s, payload, 2);
    }
}

#[test]
fn physical_law_full_and_no_load() {
    let s = load("p16-friction-hoist.toml");
    for (payload, m) in [(0.0, 2), (20_000.0, 3), (20_000.0, 1)] {
        assert_converged(&s, payload, m);
    }
}

#[test]
fn paper_phase_law() {
    let s = load("p16-reproduction.toml")
        .revised([Revision::PhaseLaw(PhaseLaw::Paper)])
        .unwrap();
    assert_converged(&s, 0.0, 2);
}

/// docs/model.md §13.1 item 3: under the reproduction law (8b) order 2 resonates in a
/// narrow band of low loads, under the physical law it does not.
#[test]
fn order2_band_only_under_reproduction_law() {
    let r = load("p16-reproduction.toml");
    let p = load("p16-friction-hoist.toml");
    let peak_r = max_mm(&r, 3000.0, 2);
    let far_r = max_mm(&r, 20_000.0, 2);
    let peak_p = max_mm(&p, 3000.0, 2);
    assert!(peak_r > 100.0, "reproduction law at 3000 kg: {peak_r} mm");
    assert!(far_r < 0.1 * peak_r, "reproduction law at 20 t: {far_r} mm");
    assert!(peak_p < 10.0, "physical law at 3000 kg: {peak_p} mm");
}
