//! Benchmarks of the optimiser's building blocks: one preload evaluation
//! (a full P16 order-2 load sweep over 0–20 000 kg in 50 kg steps, 401
//! cycles, parallel) and the clarabel tolerance problem on 401 loads × 3
//! orders of synthetic gains. A full preload search is about 20–25 such
//! evaluations. Each bench checks its result.
//!
//! The multi-variable design evaluates one design at the `[design]` load
//! step (101 loads, order 2) with its tension check: `design_evaluation_*`.
//! Whole design searches as `hoist run` makes them: `design_search_*`.
//!
//! Run: `cargo bench --bench optimize`.

use hoist::optimize::preload::worst_case;
use hoist::optimize::tolerance::{Status, admissible_tolerances};
use hoist::study::Revision;
use std::path::Path;

fn main() {
    divan::main();
}

/// The reproduction study's order 2 alone at 1 mm on `loads` [kg].
fn order2_study(loads: Vec<f64>) -> hoist::study::Study {
    hoist::study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml"))
        .and_then(|s| {
            s.revised([
                Revision::SweepLoadsKg(loads),
                Revision::SweepOrders(vec![2]),
                Revision::SweepAmplitudesM(vec![1e-3]),
                Revision::SweepCombined(false),
            ])
        })
        .expect("bundled study loads")
}

/// A study file's text with a ±10 % rope tension deviation.
fn with_deviation_10_percent(text: &str) -> String {
    text.replacen("[hoist]\n", "[hoist]\nrope_tension_deviation_percent = 10\n", 1)
}

#[divan::bench(sample_count = 5)]
fn preload_evaluation_p16_order2(bencher: divan::Bencher) {
    let s = order2_study((0..=400).map(|i| i as f64 * 50.0).collect());
    bencher.bench_local(|| {
        let w = worst_case(&s, 0.0).expect("sweep runs");
        // The order-2 band peaks near 3000 kg at about 164 mm.
        assert!(w > 150.0 && w < 175.0, "{w}");
        w
    });
}

#[divan::bench(sample_count = 20)]
fn tolerance_lp_401_loads(bencher: divan::Bencher) {
    let gains: Vec<Vec<f64>> = (0..401)
        .map(|k| {
            let x = k as f64 / 400.0;
            vec![
                1.0 + 0.5 * x,
                2.0 + 150.0 * (-((x - 0.15) / 0.02).powi(2)).exp(),
                3.0 + 20.0 * x,
            ]
        })
        .collect();
    bencher.bench_local(|| {
        let plan = admissible_tolerances(&gains, 175.0, &[1.0, 1.0, 1.0], &[(0.01, 10.0); 3]);
        assert_eq!(plan.status, Status::Solved);
        plan
    });
}

#[divan::bench(sample_count = 10)]
fn design_evaluation_p16_101_loads(bencher: divan::Bencher) {
    use hoist::optimize::design::{Design, Space, evaluate};
    let s = order2_study((0..=100).map(|i| i as f64 * 200.0).collect());
    let space = Space::from_study(&s);
    let d = Design {
        added_preload_kg: 700.0,
        catenary_length_m: 42.1,
        ..space.baseline
    };
    let worst = |st: &hoist::study::Study| worst_case(st, 0.0);
    bencher.bench_local(|| {
        let e = evaluate(&s, &s.design.cost, &space.baseline, 50.0, &worst, d);
        assert!(e.error.is_none() && e.worst_mm.is_some_and(|w| w > 0.0), "{e:?}");
        e
    });
}

/// The robust preload search: all orders at their worst phases,
/// ±10 % rope tension deviation, thresholds 175 and 50 mm, preload 0–20 000
/// kg (1000 kg coarse step, 10 kg resolution), on the operating range at
/// the sweep's load step; the scan reads one continued sweep (docs/model.md
/// eq. (54c)). Target: ≤ 60 s on 2 cores.
#[divan::bench(args = ["p16-reproduction", "p16-friction-hoist"], sample_count = 1, sample_size = 1)]
fn robust_preload_search(bencher: divan::Bencher, name: &str) {
    use hoist::analysis::design::{PreloadSettings, operating_study, searches};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("studies/{name}.toml"));
    let text = std::fs::read_to_string(&path).expect("bundled study");
    let s = hoist::study::parse(&with_deviation_10_percent(&text), &path)
        .and_then(|s| s.revised([Revision::PhaseCriterion(hoist::study::PhaseCriterion::Worst)]))
        .expect("bundled study loads");
    let fine = operating_study(&s).expect("operating range");
    let settings = PreloadSettings {
        range: (0.0, 20_000.0),
        step: 1000.0,
        tol: 10.0,
    };
    bencher.bench_local(|| {
        let out = searches(
            &s,
            &fine,
            &[175.0, 50.0],
            None,
            Some(settings),
            false,
            &hoist::sweep::Silent,
        )
        .expect("the searches run");
        assert_eq!(out.preload.len(), 2);
        assert!(
            out.preload.iter().all(|p| p.load_shift),
            "the scan reads the continued sweep"
        );
        out
    });
}

/// The reproduction study's multi-variable design search as `hoist run`
/// makes it at the study's 175 mm threshold (without the preload search,
/// which runs on its own): the study's design over the whole preload range
/// first, then the catenary length on a grid refined to 0.05 m, the preload
/// solved at each length from that design's continued sweep at the
/// `[design]` load step, the chosen design's preload re-solved on the
/// sweep's step. Issue 33's target: ≤ 20 s.
#[divan::bench(sample_count = 1, sample_size = 1)]
fn design_search_p16_reproduction_175mm(bencher: divan::Bencher) {
    use hoist::analysis::design::{operating_study, searches};
    let s = hoist::study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml"))
        .expect("bundled study");
    let fine = operating_study(&s).expect("operating range");
    bencher.bench_local(|| {
        let out = searches(&s, &fine, &[175.0], None, None, true, &hoist::sweep::Silent).expect("the search runs");
        assert_eq!(out.design.len(), 1);
        let best = out.design[0].best.as_ref().expect("a passing design");
        assert!(best.worst_mm.is_some_and(|w| w <= 175.0), "{best:?}");
        out
    });
}

/// One drum-winder design search of the bundled P19 study: B = 4 mm per
/// order (B = 3 mm passes as it stands and is not searched), sheave
/// distance × speed × sheave height, both spans and directions at the
/// worst phases. Issue 33's target: ≤ 20 s.
#[divan::bench(sample_count = 1, sample_size = 1)]
fn design_search_p19_b4mm(bencher: divan::Bencher) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p19-winding-hoist.toml");
    let text = std::fs::read_to_string(&path).expect("bundled study");
    let one = text.replacen("wobble_amplitudes_mm = [3, 4, 6]", "wobble_amplitudes_mm = [4]", 1);
    assert_ne!(one, text, "the P19 study lists its wobble amplitudes");
    let s = hoist::study::parse(&one, &path).expect("bundled study loads");
    bencher.bench_local(|| {
        let w = hoist::analysis::winder_design::searches(&s, &hoist::sweep::Silent).expect("the search runs");
        assert_eq!(w.searches.len(), 1);
        w
    });
}
