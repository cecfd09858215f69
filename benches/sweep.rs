//! Benchmark of the full P16 load sweep (issue: 0–30 000 kg at 50 kg,
//! orders 1–3 one at a time, 1 mm, 10 modes: 1803 cycles), on 1 and 2
//! threads, with the result checked.
//!
//! Run: `cargo bench --bench sweep`.

use hoist::study;
use hoist::sweep::{Silent, load};
use std::path::Path;

fn main() {
    divan::main();
}

fn p16_sweep_study() -> study::Study {
    let mut s = study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml"))
        .expect("bundled study");
    s.sweep.loads = (0..=600).map(|i| 50.0 * i as f64).collect();
    s.sweep.orders = vec![1, 2, 3];
    s.sweep.amplitudes = vec![1e-3];
    s.sweep.combined = false;
    s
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
    let mut s = p16_sweep_study();
    s.solver.rtol = rtol;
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
    let mut s = p16_sweep_study();
    s.sweep.orders = vec![2];
    bencher.bench_local(|| load::run(&s, false, &Silent));
}
