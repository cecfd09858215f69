//! Benchmark of the full P16 load sweep (0–30 000 kg at 50 kg,
//! orders 1–3 one at a time, 1 mm, 10 modes: 1803 cycles), on 1 and 2
//! threads, with the result checked.
//!
//! Run: `cargo bench --bench sweep`.

use hoist::study::{self, Revision};
use hoist::sweep::{Silent, load};
use std::path::Path;

fn main() {
    divan::main();
}

fn p16_sweep_study() -> study::Study {
    study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml"))
        .and_then(|s| {
            s.revised([
                Revision::SweepLoadsKg((0..=600).map(|i| 50.0 * i as f64).collect()),
                Revision::SweepOrders(vec![1, 2, 3]),
                Revision::SweepAmplitudesM(vec![1e-3]),
                Revision::SweepCombined(false),
            ])
        })
        .expect("bundled study")
}

fn check(rows: &[load::LoadRow]) {
    assert_eq!(rows.len(), 1803);
    assert!(rows.iter().all(|r| r.status == "ok"));
    // The order-2 band of the reproduction law peaks at low load.
    let peak = rows
        .iter()
        .filter(|r| r.order == "2")
        .max_by(|a, b| a.max_abs_midspan_mm.unwrap().total_cmp(&b.max_abs_midspan_mm.unwrap()))
        .unwrap();
    assert!(peak.load_kg < 6000.0 && peak.max_abs_midspan_mm.unwrap() > 100.0);
}

#[divan::bench(args = [1, 2], sample_count = 3, sample_size = 1)]
fn p16_load_sweep_1803_cycles(bencher: divan::Bencher, threads: usize) {
    sweep_bench(bencher, threads, 1e-8);
}

/// The same at rtol 1e-6: the maxima agree with rtol 1e-8 within 1e-4
/// relative (`tests/sweep.rs::loose_tolerance_sweep_agrees_with_the_default`).
#[divan::bench(args = [2], sample_count = 3, sample_size = 1)]
fn p16_load_sweep_1803_cycles_rtol_1e6(bencher: divan::Bencher, threads: usize) {
    sweep_bench(bencher, threads, 1e-6);
}

fn sweep_bench(bencher: divan::Bencher, threads: usize, rtol: f64) {
    let s = p16_sweep_study().revised([Revision::Rtol(rtol)]).expect("valid rtol");
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    bencher.bench_local(|| {
        let rows = pool.install(|| load::run(&s, true, &Silent));
        check(&rows);
        rows
    });
}

/// One cycle per load for order 2 only, sequential: the per-cycle cost
/// across the load range.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn p16_order2_601_cycles_sequential(bencher: divan::Bencher) {
    let s = p16_sweep_study()
        .revised([Revision::SweepOrders(vec![2])])
        .expect("order 2");
    bencher.bench_local(|| load::run(&s, false, &Silent));
}

fn bundled(name: &str) -> study::Study {
    study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("studies/{name}.toml"))).expect("bundled study")
}

/// The robust load sweep: 601 loads (0–30 000 kg at 50 kg),
/// orders 1–3 at 1 mm, worst phases, ±10 % rope tension deviation (the
/// load grid extended to cover the windows of eq. (54), wider for the
/// physical law, whose window counts the rope's weight). Target: ≤ 10 s on
/// 2 cores.
#[divan::bench(args = ["p16-reproduction", "p16-friction-hoist"], sample_count = 1, sample_size = 1)]
fn robust_sweep_601_loads(bencher: divan::Bencher, name: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("studies/{name}.toml"));
    let text = std::fs::read_to_string(&path).expect("bundled study").replacen(
        "[hoist]\n",
        "[hoist]\nrope_tension_deviation_percent = 10\n",
        1,
    );
    let s = study::parse(&text, &path)
        .and_then(|s| {
            s.revised([
                Revision::SweepLoadsKg((0..=600).map(|i| 50.0 * i as f64).collect()),
                Revision::SweepAmplitudesM(vec![1e-3]),
                Revision::SweepPhaseSamples(0),
            ])
        })
        .expect("bundled study with a deviation");
    assert_eq!(s.rope_tension_deviation, 0.10);
    bencher.bench_local(|| {
        let rows = load::run(&s, true, &Silent);
        assert!(rows.iter().all(|r| r.status == "ok"));
        rows
    });
}

/// A 64-sample uncertainty band on a 100 kg load grid (201 loads over the
/// operating range) with the bundled study's uncertain parameters, plus the
/// tornado's bounds. Target: ≤ 60 s on 2 cores.
#[divan::bench(args = ["p16-reproduction", "p16-friction-hoist"], sample_count = 1, sample_size = 1)]
fn uncertainty_64_samples_100kg(bencher: divan::Bencher, name: &str) {
    let s = bundled(name);
    let mut spec = s.uncertainty.clone().expect("the bundled study has [uncertainty]");
    spec.samples = 64;
    spec.load_step = 100.0;
    spec.loads = hoist::grid::covering(s.payload_range.0, s.payload_range.1, 100.0);
    bencher.bench_local(|| {
        let b = hoist::sweep::uncertainty::run(&s, &spec, true, &Silent, None).unwrap();
        assert_eq!(b.failed_samples, 0);
        b
    });
}
