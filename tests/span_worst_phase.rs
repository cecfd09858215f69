//! The worst wobble phase of a transverse span, exactly (docs/model.md
//! eqs. (51)–(52)), on the drum winder's catenary and vertical rope: the
//! envelope of the 2M forcing columns against independent runs of the span
//! model (`simulate_span`) at chosen phases. Expected values come from those
//! runs, not from the envelope.

mod common;

use hoist::model::excitation::Order;
use hoist::solve::Case;
use hoist::solve::span_cycle::{SpanKind, simulate_span};
use hoist::solve::span_envelope::simulate_span_envelope;

fn study() -> hoist::study::Study {
    hoist::study::load(&common::study_path("p19-winding-hoist.toml")).unwrap()
}

fn case(payload: f64, orders: &[(u32, f64, f64)]) -> Case {
    Case {
        payload,
        orders: orders
            .iter()
            .map(|&(m, amplitude, phase)| Order { m, amplitude, phase })
            .collect(),
    }
}

fn direct(s: &hoist::study::Study, c: &Case, kind: SpanKind) -> f64 {
    simulate_span(s, c, kind, None, false).unwrap().max_abs_midspan
}

/// A direct run with every order of `c` at the envelope's worst phases
/// reaches the envelope's worst case (rel. 1e-4).
fn assert_worst_reached(s: &hoist::study::Study, c: &Case, env: &hoist::solve::envelope::Envelope, kind: SpanKind) {
    let worst: Vec<(u32, f64, f64)> = c
        .orders
        .iter()
        .zip(&env.worst.phases)
        .map(|(o, &p)| (o.m, o.amplitude, p))
        .collect();
    let reached = direct(s, &case(c.payload, &worst), kind);
    assert!(
        (reached / env.worst.max - 1.0).abs() < 1e-4,
        "{}: direct at the worst phases {reached} vs envelope {}",
        kind.name(),
        env.worst.max
    );
}

/// On both spans: the study-phase maxima equal direct runs at those phases
/// (all orders and each alone); a direct run at the envelope's worst phases
/// reaches the envelope's worst case; and no phase set sampled on a grid
/// exceeds it (the envelope bounds every phase at every instant). Relative
/// 1e-4: the columns share one step-size control, a direct run has its own.
#[test]
fn the_span_envelope_bounds_every_phase_and_is_reached() {
    let s = study();
    for kind in [SpanKind::Catenary, SpanKind::Vertical] {
        let c = case(s.payload_range.0, &[(1, 3e-3, 0.0), (2, 3e-3, 0.5), (3, 2e-3, -1.0)]);
        let env = simulate_span_envelope(&s, &c, kind, None).unwrap();
        let name = kind.name();
        let at_study = direct(&s, &c, kind);
        assert!(
            (env.study.max / at_study - 1.0).abs() < 1e-4,
            "{name}: study phases {} vs direct {at_study}",
            env.study.max
        );
        for (j, o) in c.orders.iter().enumerate() {
            let one = direct(&s, &case(c.payload, &[(o.m, o.amplitude, o.phase)]), kind);
            let got = env.study_per_order[j].max;
            assert!((got / one - 1.0).abs() < 1e-4, "{name} order {}: {got} vs {one}", o.m);
            // Each order alone at its worst phase, run directly.
            let p = env.worst_per_order[j].phases[0];
            let worst_one = direct(&s, &case(c.payload, &[(o.m, o.amplitude, p)]), kind);
            let w = env.worst_per_order[j].max;
            assert!(
                (worst_one / w - 1.0).abs() < 1e-4,
                "{name} order {} at its worst phase {p}: direct {worst_one} vs envelope {w}",
                o.m
            );
            assert!(w >= got * (1.0 - 1e-6), "{name}: worst below the study phase");
        }
        // All orders at the worst phases, run directly: the envelope's value.
        assert_worst_reached(&s, &c, &env, kind);
        // A coarse grid of phase sets never exceeds the envelope.
        for (a, b) in [(0.0, 0.0), (1.0, 2.0), (2.5, 4.0), (4.0, 1.0), (5.5, 3.0)] {
            let set = case(c.payload, &[(1, 3e-3, 0.0), (2, 3e-3, a), (3, 2e-3, b)]);
            let v = direct(&s, &set, kind);
            assert!(
                v <= env.worst.max * (1.0 + 1e-4),
                "{name}: phases (0, {a}, {b}) reach {v} > envelope {}",
                env.worst.max
            );
        }
    }
}

/// Under the papers' phase law (the interior velocity kept across the jump
/// of ė at each stage boundary, per column) and with the orders given out
/// of order: the envelope still equals a direct run at its worst phases, its
/// results come back in the order given, and its cut Z_m(t*) reproduces the
/// worst case (Σ_m A_m/1 mm · Z_m(t*) = worst).
#[test]
fn the_papers_law_and_unsorted_orders() {
    let text = common::study_text("p19-winding-hoist.toml").replacen(
        "phase_law = \"rope_travel\"",
        "phase_law = \"paper\"",
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("paper.toml");
    std::fs::write(&path, text).unwrap();
    let s = hoist::study::load(&path).unwrap();
    let s = s.in_direction(hoist::model::tension::Direction::Lowering);
    let c = case(s.payload_range.0, &[(3, 2e-3, 0.3), (1, 3e-3, 0.0), (2, 1e-3, -0.4)]);
    for kind in [SpanKind::Catenary, SpanKind::Vertical] {
        let env = simulate_span_envelope(&s, &c, kind, None).unwrap();
        let name = kind.name();
        assert_eq!(env.orders.iter().map(|o| o.m).collect::<Vec<_>>(), [3, 1, 2]);
        let at_study = direct(&s, &c, kind);
        assert!(
            (env.study.max / at_study - 1.0).abs() < 1e-4,
            "{name}: {} vs {at_study}",
            env.study.max
        );
        assert_worst_reached(&s, &c, &env, kind);
        let from_cut: f64 = c
            .orders
            .iter()
            .zip(&env.worst_unit)
            .map(|(o, z)| o.amplitude / 1e-3 * z)
            .sum();
        assert!(
            (from_cut / env.worst.max - 1.0).abs() < 1e-9,
            "{name}: cut {from_cut} vs {}",
            env.worst.max
        );
        let one = direct(
            &s,
            &case(c.payload, &[(1, 3e-3, env.worst_per_order[1].phases[0])]),
            kind,
        );
        assert!((one / env.worst_per_order[1].max - 1.0).abs() < 1e-4, "{name} order 1");
    }
}

/// The coupled longitudinal span is not linear in the wobble: refused with
/// the reason.
#[test]
fn a_coupled_span_is_refused_with_its_reason() {
    let text = common::without_section(&common::study_text("p19-winding-hoist.toml"), "design").replacen(
        "longitudinal_modes = 0",
        "longitudinal_modes = 4",
        1,
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("coupled.toml");
    std::fs::write(&path, &text).unwrap();
    let s = hoist::study::load(&path).unwrap();
    // Its default criterion is the study's phases.
    assert_eq!(s.phase_criterion, hoist::study::PhaseCriterion::Study);
    let c = case(s.payload_range.0, &[(1, 3e-3, 0.0)]);
    let e = simulate_span_envelope(&s, &c, SpanKind::Catenary, None).unwrap_err();
    assert!(e.to_string().contains("longitudinal_modes"), "{e}");
    // Asking for the worst phase is refused with the reason.
    std::fs::write(
        &path,
        text.replacen("[criteria]\n", "[criteria]\nphases = \"worst\"\n", 1),
    )
    .unwrap();
    let e = hoist::study::load(&path).unwrap_err().to_string();
    assert!(e.contains("criteria.phases") && e.contains("longitudinal"), "{e}");
}
