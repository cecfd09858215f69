//! Harmonic end excitation of a string against its closed forms
//! (docs/model.md eqs. (35)–(37)) and the Wickert–Mote functional (eq. (38)).

mod common;

use common::run_harmonic;
use hoist::model::catenary::Catenary;
use std::f64::consts::PI;

const L: f64 = 43.88;
const RHO: f64 = 7.706;
const T: f64 = 150_000.0;

/// |Y(L/2)|/A of the steady state (docs/model.md eqs. (35)–(36)), stationary or moving.
fn midspan_ratio(omega: f64, c: f64, v: f64) -> f64 {
    hoist::solve::harmonic::Harmonic {
        c2: c * c,
        v,
        amplitude: 1.0,
        omega,
    }
    .steady_midspan(L)
}

#[test]
fn closed_form_ratios_match_the_published_checks() {
    let c = (T / RHO).sqrt();
    let cases = [
        (0.6586, 0.6284, 0.6298),
        (1.3172, 1.8792, 1.9197),
        (1.9758, 1.3432, 1.3146),
    ];
    for (f, stationary, moving) in cases {
        let w = 2.0 * PI * f;
        assert!((midspan_ratio(w, c, 0.0) - stationary).abs() < 1e-3);
        assert!((midspan_ratio(w, c, 9.31) - moving).abs() < 1e-3);
    }
}

/// Steady-state midspan amplitude from the time-domain model: light modal
/// damping removes the start-up transient, then the maximum over the last
/// 20 s is compared with the undamped closed form (damping ζ = 0.01 shifts
/// these off-resonance amplitudes by < 0.1 %).
#[test]
fn steady_state_midspan_within_one_percent() {
    let c2 = T / RHO;
    let c = c2.sqrt();
    let a = 1e-3;
    let cat = Catenary::new(12, L, 0.01);
    for v in [0.0, 9.31] {
        for f in [0.6586, 1.3172, 1.9758] {
            let w = 2.0 * PI * f;
            let mut y = vec![0.0; cat.dim()];
            run_harmonic(&cat, c2, v, a, w, &mut y, 0.0, 250.0, 1e-9);
            let got = run_harmonic(&cat, c2, v, a, w, &mut y, 250.0, 270.0, 1e-9) / a;
            let want = midspan_ratio(w, c, v);
            assert!((got - want).abs() < 0.01 * want, "V = {v}, f = {f}: {got} vs {want}");
        }
    }
}

/// Undamped exact resonance from rest: |y(L/2)| grows like 2·A·f₁·t.
#[test]
fn resonance_growth_rate() {
    let c2 = T / RHO;
    let cat = Catenary::new(10, L, 0.0);
    let f1 = c2.sqrt() / (2.0 * L);
    let w = 2.0 * PI * f1;
    let a = 1e-3;
    let mut y = vec![0.0; cat.dim()];
    run_harmonic(&cat, c2, 0.0, a, w, &mut y, 0.0, 29.0, 1e-9);
    let early = run_harmonic(&cat, c2, 0.0, a, w, &mut y, 29.0, 30.0, 1e-9);
    run_harmonic(&cat, c2, 0.0, a, w, &mut y, 30.0, 59.0, 1e-9);
    let late = run_harmonic(&cat, c2, 0.0, a, w, &mut y, 59.0, 60.0, 1e-9);
    let rate = (late - early) / 30.0;
    let want = 2.0 * a * f1;
    assert!(
        (rate - want).abs() < 0.01 * want,
        "growth {rate} m/s vs 2·A·f1 = {want}"
    );
    // and the amplitude itself is within a few per cent of 2·A·f1·t
    assert!(
        (late - want * 60.0).abs() < 0.03 * want * 60.0,
        "{late} vs {}",
        want * 60.0
    );
}

/// docs/model.md eq. (38): at constant V and T the Wickert–Mote functional is
/// conserved (drift < 1e-6 over 100 periods) while the plain energy is not.
#[test]
fn wickert_mote_functional_is_conserved() {
    let c2 = T / RHO;
    let v = 9.31;
    let cat = Catenary::new(8, L, 0.0);
    let mut y = vec![0.0; cat.dim()];
    y[0] = 1e-2;
    y[2] = 3e-3;
    y[8 + 1] = 0.05;
    let h0 = cat.wickert_mote(&y, c2, v);
    let energy = |y: &[f64]| cat.wickert_mote(y, c2, 0.0);
    let e0 = energy(&y);
    let period = 1.0 / hoist::model::catenary::moving_string_frequency(1, c2, v, L);
    let mut max_drift: f64 = 0.0;
    let mut max_energy_change: f64 = 0.0;
    common::free_periods(&cat, c2, v, &mut y, period, 100, |y| {
        max_drift = max_drift.max(((cat.wickert_mote(y, c2, v) - h0) / h0).abs());
        max_energy_change = max_energy_change.max(((energy(y) - e0) / e0).abs());
    });
    eprintln!("Wickert–Mote drift {max_drift:e}, plain energy change {max_energy_change:e}");
    assert!(max_drift < 1e-6, "Wickert–Mote drift {max_drift}");
    assert!(
        max_energy_change > 5e-6,
        "plain energy should vary at V ≠ 0: {max_energy_change}"
    );
}
