//! Benchmarks of the optimiser's building blocks: one preload evaluation
//! (a full P16 order-2 load sweep over 0–20 000 kg in 50 kg steps, 401
//! cycles, parallel) and the clarabel tolerance problem on 401 loads × 3
//! orders of synthetic gains. A full preload search is about 20–25 such
//! evaluations. Each bench checks its result.
//!
//! Run: `cargo bench --bench optimize`.

use hoist::optimize::preload::worst_case;
use hoist::optimize::tolerance::{Status, admissible_tolerances};
use std::path::Path;

fn main() {
    divan::main();
}

#[divan::bench(sample_count = 5)]
fn preload_evaluation_p16_order2(bencher: divan::Bencher) {
    let mut s = hoist::study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml"))
        .expect("bundled study loads");
    s.sweep.loads = (0..=400).map(|i| i as f64 * 50.0).collect();
    s.sweep.orders = vec![2];
    s.sweep.amplitudes = vec![1e-3];
    s.sweep.combined = false;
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
