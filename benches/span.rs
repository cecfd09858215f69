//! Benchmarks of the span model (vertical rope, drum-winder catenary): the
//! right-hand side at 60 modes with a guided conveyance, in its integrated
//! form (docs/model.md eq. (27b)) beside the nine moments as defined
//! (`Span::derivative_full`), one P19 vertical-rope cycle (120 s, 60 modes,
//! rtol 1e-7, all orders), one P19 lifting cycle of order 2 at rtol 1e-9,
//! one P19 catenary cycle and one
//! P16 coupled vertical-rope cycle (48 + 4 + 1 modes). Each bench checks its
//! result so a fast wrong answer cannot pass unnoticed.
//!
//! Run: `cargo bench --bench span`.

use hoist::model::excitation::EndMotion;
use hoist::model::span::{FarEnd, Span, SpanOp};
use hoist::solve::Case;
use hoist::solve::span_cycle::{SpanKind, simulate_span};
use hoist::study;
use std::path::Path;

fn main() {
    divan::main();
}

fn load(name: &str) -> study::Study {
    study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)).expect("bundled study loads")
}

/// The right-hand side in its integrated form (what the cycles use) and
/// from the nine moments as defined.
#[divan::bench(args = ["integrated", "defined"])]
fn rhs_60_modes_guided(bencher: divan::Bencher, form: &str) {
    let span = Span::new(60, FarEnd::Guided, 0.0);
    let y: Vec<f64> = (0..span.dim()).map(|i| 1e-3 * (i as f64 + 1.0).recip()).collect();
    let mut dy = vec![0.0; span.dim()];
    let op = SpanOp {
        length: 800.0,
        length_rate: -15.0,
        length_acc: -1.0,
        v: -15.0,
        v_rate: -1.0,
        rho: 8.53,
        t0: 560_000.0,
        t1: -66_000.0,
        end_mass: 50_000.0,
        guide_stiffness: 5.8e5,
        guide_damping: 8e4,
        axial_end_mass: 50_000.0,
        end: EndMotion {
            e: 1e-3,
            ed: 4e-3,
            edd: -6e-2,
        },
    };
    let full = form == "defined";
    bencher.bench_local(|| {
        if full {
            span.derivative_full(divan::black_box(&op), divan::black_box(&y), &mut dy);
        } else {
            span.derivative(divan::black_box(&op), divan::black_box(&y), &mut dy);
        }
        assert!(dy[span.dofs()].is_finite());
    });
}

/// One P19 vertical-rope lifting cycle of order 2 alone at 3 mm, 60 modes,
/// rtol 1e-9, down to the study's 20 m minimum length.
#[divan::bench(sample_count = 3)]
fn p19_vertical_lifting_order2_rtol_1e9(bencher: divan::Bencher) {
    let s = load("p19-winding-hoist.toml")
        .revised([hoist::study::Revision::Rtol(1e-9)])
        .expect("valid rtol");
    let case = Case {
        payload: 0.0,
        orders: s.active_orders().into_iter().filter(|o| o.m == 2).collect(),
    };
    assert_eq!(case.orders.len(), 1);
    bencher.bench_local(|| {
        let r = simulate_span(&s, &case, SpanKind::Vertical, None, false).expect("cycle runs");
        // The converged maximum (rtol 1e-12: 38.5959599 mm) to 1e-8 m, with
        // the maxima between steps of docs/model.md eq. (33b).
        assert!((r.max_abs_midspan - 0.0385959599).abs() < 1e-8, "{}", r.max_abs_midspan);
        r
    });
}

/// One P19 vertical-rope cycle (lifting, all orders at 3 mm, 60 modes).
#[divan::bench(sample_count = 5)]
fn p19_vertical_cycle(bencher: divan::Bencher) {
    let s = load("p19-winding-hoist.toml");
    let case = Case {
        payload: 0.0,
        orders: s.active_orders(),
    };
    bencher.bench_local(|| {
        let r = simulate_span(&s, &case, SpanKind::Vertical, None, false).expect("cycle runs");
        assert!(
            r.max_abs_midspan > 0.05 && r.max_abs_midspan < 0.12,
            "{}",
            r.max_abs_midspan
        );
        r
    });
}

/// One P19 catenary cycle (lifting, all orders at 3 mm, 10 modes).
#[divan::bench(sample_count = 20)]
fn p19_catenary_cycle(bencher: divan::Bencher) {
    let s = load("p19-winding-hoist.toml");
    let case = Case {
        payload: 0.0,
        orders: s.active_orders(),
    };
    bencher.bench_local(|| {
        let r = simulate_span(&s, &case, SpanKind::Catenary, None, false).expect("cycle runs");
        assert!(
            r.max_abs_midspan > 0.03 && r.max_abs_midspan < 0.07,
            "{}",
            r.max_abs_midspan
        );
        r
    });
}

/// One P16 vertical-rope cycle with the longitudinal field coupled in
/// (no load, order 1 at 5 mm).
#[divan::bench(sample_count = 5)]
fn p16_coupled_vertical_cycle(bencher: divan::Bencher) {
    let s = load("p16-friction-hoist.toml");
    let case = Case {
        payload: 0.0,
        orders: vec![hoist::model::excitation::Order::new(1, 5e-3)],
    };
    bencher.bench_local(|| {
        let r = simulate_span(&s, &case, SpanKind::Vertical, None, false).expect("cycle runs");
        assert!(
            r.max_abs_midspan > 0.02 && r.max_abs_midspan < 0.2,
            "{}",
            r.max_abs_midspan
        );
        r
    });
}
