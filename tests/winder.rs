//! The drum winder of P19 through the span model: superposition of the
//! orders (eq. 22 against the combined run), mode convergence of the
//! 1600 m vertical rope, the reversed (lowering) cycle, the roller guides in
//! a full cycle, and `hoist simulate --span … --direction …` end to end.

mod common;

use hoist::model::excitation::Order;
use hoist::model::span::FarEnd;
use hoist::model::tension::Direction;
use hoist::solve::Case;
use hoist::solve::span_cycle::{SpanKind, simulate_span};
use hoist::study::Study;
use hoist::sweep::orders::run_orders;

fn p19() -> Study {
    hoist::study::load(&common::study_path("p19-winding-hoist.toml")).unwrap()
}

fn all_orders(study: &Study) -> Case {
    Case {
        payload: 0.0,
        orders: study.active_orders(),
    }
}

/// The model is linear: the sum of the single-order histories (P19 eq. 22)
/// equals the run under the combined excitation, sample by sample.
#[test]
fn orders_superpose() {
    let study = p19();
    for (span, modes) in [(SpanKind::Catenary, 10), (SpanKind::Vertical, 16)] {
        let set = run_orders(
            &study,
            span,
            Direction::Lowering,
            0.0,
            &study.active_orders(),
            Some(modes),
            &hoist::progress::Silent,
        )
        .unwrap();
        let sum = set.summed_at_study();
        let scale = set.combined.max_abs_midspan;
        let worst = sum
            .iter()
            .zip(&set.combined.history)
            .map(|(a, b)| (a - b.midspan).abs())
            .fold(0.0, f64::max);
        assert!(worst < 2e-4 * scale, "{span:?}: {worst} vs {scale}");
        let (m, _) = set.summed_max();
        assert!((m / scale - 1.0).abs() < 5e-3, "{span:?}: {m} vs {scale}");
        // … and the sum of the maxima (P16's way, docs/model.md §13.1 item 5) is only an upper bound.
        let sum_of_max: f64 = set.orders.iter().map(|(_, r)| r.max_abs_midspan).sum();
        assert!(sum_of_max > m, "{span:?}: {sum_of_max} vs {m}");
    }
}

/// docs/model.md §13.2 item 10 and the P19 convergence table: the study's N = 60 is
/// within 2 % of N = 90 for the combined excitation while lifting, and
/// P19's N = 4 is far off (several-fold below).
#[test]
fn p19_vertical_rope_converges_with_the_study_modes() {
    let study = p19();
    let case = all_orders(&study);
    let max = |n: usize| {
        simulate_span(&study, &case, SpanKind::Vertical, Some(n), false)
            .unwrap()
            .max_abs_midspan
    };
    let table: Vec<(usize, f64)> = [4, 10, 20, 30, 60, 90].iter().map(|&n| (n, max(n))).collect();
    let reference = table[5].1;
    let rel = |v: f64| (v / reference - 1.0).abs();
    assert_eq!(study.vertical.modes, 60);
    assert!(rel(table[4].1) < 0.02, "{table:?}");
    assert!(rel(table[0].1) > 0.3, "N = 4 should be far from converged: {table:?}");
    assert!(rel(table[1].1) > rel(table[4].1), "{table:?}");
}

/// Lowering starts where lifting ends: the vertical rope grows from the
/// 20 m minimum to 1600 m, and its f₁ range is the same.
#[test]
fn lowering_runs_the_cycle_backwards() {
    let study = p19();
    let low = study.in_direction(Direction::Lowering);
    assert!((low.ropes.vertical_length(0.0) - 20.0).abs() < 1e-3);
    assert!((low.ropes.vertical_length(low.profile.travel()) - 1600.0).abs() < 1e-3);
    let case = Case {
        payload: 0.0,
        orders: vec![Order::new(1, 3e-3)],
    };
    let up = simulate_span(&study, &case, SpanKind::Vertical, Some(8), true).unwrap();
    let down = simulate_span(&low, &case, SpanKind::Vertical, Some(8), true).unwrap();
    assert!((up.f1_range.0 / down.f1_range.0 - 1.0).abs() < 1e-9);
    assert!((up.f1_range.1 / down.f1_range.1 - 1.0).abs() < 1e-9);
    assert!((up.history[0].length - 1600.0).abs() < 1e-3 && (down.history[0].length - 20.0).abs() < 1e-3);
}

/// Eq. (25) in a full cycle: with the roller guides the conveyance moves and the
/// rope response changes; very stiff guides give the clamped response.
#[test]
fn roller_guides_matter_and_stiff_guides_clamp() {
    let base = p19().in_direction(Direction::Lowering);
    let case = Case {
        payload: 0.0,
        orders: vec![Order::new(1, 3e-3)],
    };
    let run = |end: FarEnd, k: f64| {
        let s = common::study_with(
            "p19-winding-hoist.toml",
            &[
                ("vertical.conveyance_end", Some(end.name().into())),
                ("conveyance.guide_stiffness_n_per_m", Some(k.into())),
            ],
        )
        .in_direction(Direction::Lowering);
        assert_eq!((s.vertical.conveyance_end, s.vertical.guide_stiffness), (end, k));
        assert_eq!(s.vertical.guide_damping, base.vertical.guide_damping);
        simulate_span(&s, &case, SpanKind::Vertical, Some(12), true).unwrap()
    };
    let clamped = run(FarEnd::Clamped, 0.0);
    let guided = run(FarEnd::Guided, 5.8e5);
    let stiff = run(FarEnd::Guided, 1e9);
    let moved = guided.history.iter().map(|s| s.conveyance.abs()).fold(0.0, f64::max);
    assert!(moved > 1e-5, "conveyance lateral motion {moved}");
    assert!(clamped.history.iter().all(|s| s.conveyance == 0.0));
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    assert!(
        rel(guided.max_abs_midspan, clamped.max_abs_midspan) > 1e-3,
        "{} vs {}",
        guided.max_abs_midspan,
        clamped.max_abs_midspan
    );
    assert!(
        rel(stiff.max_abs_midspan, clamped.max_abs_midspan) < 1e-2,
        "{} vs {}",
        stiff.max_abs_midspan,
        clamped.max_abs_midspan
    );
}

/// `hoist simulate … --span catenary|vertical --direction … --order all --json`.
#[test]
fn simulate_cli_for_both_spans_and_directions() {
    let dir = tempfile::tempdir().unwrap();
    let text = common::study_text("p19-winding-hoist.toml").replace("modes = 60", "modes = 16");
    let study = dir.path().join("p19.toml");
    std::fs::write(&study, text).unwrap();
    for span in ["catenary", "vertical"] {
        for d in ["lifting", "lowering"] {
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
                .args(["simulate"])
                .arg(&study)
                .args(["--span", span, "--direction", d, "--order", "all", "--json", "--out"])
                .arg(dir.path())
                .output()
                .unwrap();
            assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
            let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert_eq!(j["span"], span);
            assert_eq!(j["direction"], d);
            let m = j["max_abs_midspan_mm"].as_f64().unwrap();
            let sum = j["orders_summed_max_mm"].as_f64().unwrap();
            assert!(m > 1.0 && m < 500.0, "{m}");
            assert!((sum / m - 1.0).abs() < 5e-3, "{span} {d}: {sum} vs {m}");
            assert_eq!(j["per_order_max_mm"].as_array().unwrap().len(), 3);
            let csv = j["history_csv"].as_str().unwrap();
            let text = std::fs::read_to_string(csv).unwrap();
            assert!(text.starts_with("time_s,midspan_mm,excitation_mm,length_m"), "{csv}");
            assert_eq!(text.lines().count(), 12_002, "{csv}");
        }
    }
}

/// The longitudinal chain drum → catenary → sheave (J_s/R²) → vertical rope
/// → end mass against its dynamic-stiffness frequency equation
/// −M_s ω² − EA U_v'(0) + EA k cot(k l_c) = 0 (U_s = 1, k = ω/√(EA/ρ)),
/// cleared of its poles.
#[test]
fn longitudinal_chain_matches_closed_form() {
    use hoist::model::span::{Span, SpanOp};
    use hoist::model::winder::Winder;
    let (rho, ea, lc, ms, m): (f64, f64, f64, f64, f64) = (8.53, 2.09e8, 80.0, 1.52e4 / 6.25, 50_000.0);
    let c_l = (ea / rho).sqrt();
    for lv in [1000.0, 200.0, 20.0] {
        let d = |w: f64| {
            let k = w / c_l;
            let ct = -m * w * w / (ea * k);
            let (sc, cc) = (k * lc).sin_cos();
            let (sv, cv) = (k * lv).sin_cos();
            let dv = cv + ct * sv;
            -ms * w * w * sc * dv - ea * k * (sv - ct * cv) * sc + ea * k * cc * dv
        };
        let mut exact = Vec::new();
        let mut w = 1e-3;
        while exact.len() < 3 {
            let b = w * 1.002 + 1e-4;
            if d(w).signum() != d(b).signum() {
                let (mut lo, mut hi) = (w, b);
                for _ in 0..100 {
                    let mid = 0.5 * (lo + hi);
                    if d(lo).signum() == d(mid).signum() {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                exact.push(0.5 * (lo + hi) / std::f64::consts::TAU);
            }
            w = b;
        }
        let op = |l: f64| SpanOp {
            length: l,
            rho,
            t0: 600_000.0,
            axial_end_mass: m,
            ..SpanOp::default()
        };
        let winder = |na: usize| {
            Winder::new(
                Span::new(4, FarEnd::Clamped, 0.0),
                Span::new(4, FarEnd::Clamped, 0.0),
                na,
                ea,
                ms,
            )
        };
        let coarse = winder(8).chain_frequencies(&op(lc), &op(lv));
        let fine = winder(24).chain_frequencies(&op(lc), &op(lv));
        for k in 0..3 {
            assert!(
                fine[k] >= exact[k] * (1.0 - 1e-9),
                "l_v {lv} mode {}: {} vs {}",
                k + 1,
                fine[k],
                exact[k]
            );
            assert!(
                fine[k] / exact[k] - 1.0 < 1e-4,
                "l_v {lv} mode {}: {} vs {}",
                k + 1,
                fine[k],
                exact[k]
            );
            assert!(
                coarse[k] >= fine[k] * (1.0 - 1e-12),
                "Ritz: {} < {}",
                coarse[k],
                fine[k]
            );
        }
    }
}

/// The whole drum winder with the longitudinal chain (no slip over the
/// sheave, J_s/R² at the sheave, m at the conveyance): at a small wobble
/// the Green-strain coupling is negligible and both spans' lateral maxima
/// equal the transverse-only runs; the chain records the strains.
#[test]
fn winder_chain_coupling_vanishes_at_small_amplitude() {
    let base = p19();
    // The drum-winder design is for the transverse-only model: the coupled
    // study has no [design] section.
    let coupled = common::study_with(
        "p19-winding-hoist.toml",
        &[("vertical.longitudinal_modes", Some(2.into())), ("design", None)],
    );
    let case = Case {
        payload: 0.0,
        orders: vec![Order::new(2, 3e-5)],
    };
    for span in [SpanKind::Catenary, SpanKind::Vertical] {
        let plain = simulate_span(&base, &case, span, Some(8), false).unwrap();
        let chain = simulate_span(&coupled, &case, span, Some(8), true).unwrap();
        let rel = (chain.max_abs_midspan / plain.max_abs_midspan - 1.0).abs();
        assert!(
            rel < 1e-3,
            "{span:?}: {} vs {}",
            chain.max_abs_midspan,
            plain.max_abs_midspan
        );
        let strain = chain
            .history
            .iter()
            .map(|s| s.sheave_longitudinal_strain.abs())
            .fold(0.0, f64::max);
        assert!(strain > 0.0 && strain < 1e-6, "{span:?}: ε_L {strain}");
    }
}

/// The friction-hoist load sweep refuses a drum-winder study with a usage
/// error that points to the commands that do cover it.
#[test]
fn sweep_refuses_a_drum_winder() {
    let dir = tempfile::tempdir().unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["sweep"])
        .arg(common::study_path("p19-winding-hoist.toml"))
        .arg("--out")
        .arg(dir.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("p19-winding-hoist is a drum-winder study")
            && err.contains("friction-hoist studies only")
            && err.contains("hoist run"),
        "{err}"
    );
}
