//! Benchmarks of the catenary engine: the ODE right-hand side and one full
//! P16 hoisting cycle (86 s, 10 modes, rtol 1e-8). Each bench checks its
//! result so a fast wrong answer cannot pass unnoticed.
//!
//! Run: `cargo bench --bench catenary`.

use hoist::model::catenary::{Catenary, OperatingPoint};
use hoist::model::excitation::{EndMotion, Order};
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Revision};
use std::path::Path;

fn main() {
    divan::main();
}

fn p16(name: &str) -> study::Study {
    study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)).expect("bundled study loads")
}

#[divan::bench]
fn rhs_10_modes(bencher: divan::Bencher) {
    let cat = Catenary::new(10, 43.88, 0.0);
    let y: Vec<f64> = (0..20).map(|i| 1e-3 * (i as f64 + 1.0).recip()).collect();
    let mut dy = vec![0.0; 20];
    let op = OperatingPoint {
        c2: 13_450.0,
        v: -9.31,
        ax: -0.7,
        end: EndMotion {
            e: 1e-3,
            ed: 4e-3,
            edd: -6e-2,
        },
    };
    bencher.bench_local(|| {
        cat.derivative(divan::black_box(&op), divan::black_box(&y), &mut dy);
        assert!(dy[10].is_finite());
    });
}

/// One P16 cycle, order 2 at 1 mm, 3000 kg, reproduction tension law.
#[divan::bench(sample_count = 30)]
fn p16_cycle_order2(bencher: divan::Bencher) {
    let s = p16("p16-reproduction.toml");
    let case = Case {
        payload: 3000.0,
        orders: vec![Order::new(2, 1e-3)],
    };
    bencher.bench_local(|| {
        let r = simulate_cycle(&s, &case, false).expect("cycle runs");
        // Near resonance: the undamped response reaches O(100) mm.
        assert!(r.max_abs_midspan > 0.05 && r.max_abs_midspan < 0.5);
        r
    });
}

/// One P16 cycle, all three orders at 1 mm, full load, physical tension law.
#[divan::bench(sample_count = 30)]
fn p16_cycle_all_orders(bencher: divan::Bencher) {
    let s = p16("p16-friction-hoist.toml");
    let case = Case {
        payload: 20_000.0,
        orders: s.active_orders(),
    };
    bencher.bench_local(|| {
        let r = simulate_cycle(&s, &case, false).expect("cycle runs");
        assert!(r.max_abs_midspan > 1e-4 && r.max_abs_midspan < 0.05);
        r
    });
}

/// One case of the uncertainty band: the worst phase over the study's three
/// orders (six forcing columns) at 3000 kg, rtol 1e-6 and a light modal
/// damping (ζ = 0.002), the accelerating and decelerating stages
/// time-stepped (DOP853) or propagated by the Magnus exponential
/// (docs/model.md eq. (33e)), as the uncertainty bands integrate them.
#[divan::bench(args = ["p16-friction-hoist", "p16-reproduction"], consts = [false, true], sample_count = 60)]
fn band_case_worst_phase<const MAGNUS: bool>(bencher: divan::Bencher, name: &str) {
    let s = p16(&format!("{name}.toml"))
        .revised([
            Revision::Rtol(1e-6),
            Revision::DampingRatio(0.002),
            Revision::MagnusAcceleratingStages(MAGNUS),
        ])
        .expect("valid settings");
    let case = Case {
        payload: 3000.0,
        orders: s.active_orders(),
    };
    bencher.bench_local(|| {
        let e = hoist::solve::envelope::simulate_worst(&s, &case).expect("cycle runs");
        assert!(e.worst.max > 1e-3 && e.worst.max < 0.5, "{}", e.worst.max);
        e
    });
}

/// The admissible-TIR bound of one case (docs/model.md eqs. (62)–(63)):
/// orders 1…24 at 1 mm on the reproduction study at 3000 kg, K = 3, 6, 12,
/// 24 followed in one integration, as the order-sensitivity table runs it
/// (rtol 1e-6, Magnus accelerating stages) at the study's 10 modes and at
/// the table's last count, 53.
#[divan::bench(args = [10, 53], sample_count = 5)]
fn tir_bound_24_orders(bencher: divan::Bencher, modes: usize) {
    let s = p16("p16-reproduction.toml")
        .revised([
            Revision::Modes(modes),
            Revision::Rtol(1e-6),
            Revision::MagnusAcceleratingStages(true),
        ])
        .expect("valid revision");
    let case = Case {
        payload: 3000.0,
        orders: (1..=24).map(|m| Order::new(m, 1e-3)).collect(),
    };
    bencher.bench_local(|| {
        let (_, follow) =
            hoist::solve::envelope::simulate_runout_bound(&s, &case, &[3, 6, 12, 24]).expect("cycle runs");
        // max F_24 ≈ 0.114 m per mm of TIR at 53 modes (the committed report)
        assert!(follow.best[3].0 > 0.02 && follow.best[3].0 < 0.5, "{:?}", follow.best);
        follow
    });
}

/// The emergency-stop scan of `[stops]` (docs/model.md eq. (3c)) at its
/// default 400 brake positions and the golden-section refinement: the
/// friction-hoist study's governing sweep row (1150 kg, all orders at
/// their worst phases), the brake at 2.5 m/s², 10 s standing. Issue
/// target: ≤ 10 s on 2 threads.
#[divan::bench(sample_count = 3)]
fn stop_scan_400_positions(bencher: divan::Bencher) {
    let s = p16("p16-friction-hoist.toml");
    let spec = study::StopsSpec {
        deceleration: 2.5,
        positions: 400,
        standing: 10.0,
    };
    let case = Case {
        payload: 1150.0,
        orders: s.active_orders(),
    };
    let peak =
        |st: &study::Study| hoist::solve::envelope::simulate_worst(st, &case).map(|e| (e.worst.max, e.worst.time));
    let normal = peak(&s).expect("the case runs").0;
    bencher.bench_local(|| {
        let scan = hoist::analysis::stops::scan(&s, &spec, "1150 kg, worst phases", 1150.0, normal, &peak);
        let worst = scan.worst().and_then(|r| r.max_mm).expect("a worst stop");
        assert!(worst > 0.0 && worst.is_finite());
    });
}

/// One worst-phase cycle of the friction-hoist study at 5000 kg under the
/// same travel as a trapezoid with every stage time-stepped, a jerk-limited
/// profile (0.5 m/s³) and a logged trip (the trapezoid sampled at 10 Hz,
/// fitted within 0.05 mm: 860 knot intervals, docs/model.md eq. (3d), run
/// at the file's 9.31 m/s).
/// Issue target: a jerk-limited or logged profile at most 3× the
/// time-stepped trapezoid.
#[divan::bench(args = ["trapezoid_stepped", "s_curve", "trace"], sample_count = 20)]
fn profile_cycle_worst_phase(bencher: divan::Bencher, profile: &str) {
    let base = p16("p16-friction-hoist.toml");
    let dir = tempfile::tempdir().expect("temp dir");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-friction-hoist.toml");
    let text = std::fs::read_to_string(&path).expect("study file");
    let cycle = "stage_durations_s = [13.3, 59.4, 13.3] # V: acceleration, constant speed, deceleration\nacceleration_m_per_s2 = 0.7           # V: optional, checked against 9.31/13.3";
    assert!(text.contains(cycle));
    let with = |keys: &str| {
        let file = dir.path().join("study.toml");
        let t = text.replacen(cycle, keys, 1);
        std::fs::write(&file, &t).expect("write");
        study::load(&file).expect("variant loads")
    };
    let s = match profile {
        "trapezoid_stepped" => base.revised([Revision::ExactConstantSpeed(false)]).expect("valid"),
        "s_curve" => {
            with("profile = \"s_curve\"\ntravel_m = 676.837\nacceleration_m_per_s2 = 0.7\njerk_m_per_s3 = 0.5")
        }
        _ => {
            let mut csv = String::from("time_s,position_m\n");
            let n = 860;
            for i in 0..=n {
                let t = base.profile.motion_end() * i as f64 / n as f64;
                csv.push_str(&format!("{t},{}\n", base.profile.at(t).s));
            }
            std::fs::write(dir.path().join("trip.csv"), csv).expect("write");
            with(
                "profile = \"trace\"\nmotion_trace = \"trip.csv\"\ntravel_m = 676.837\ntrace_position_tolerance_mm = 0.05",
            )
        }
    };
    let case = Case {
        payload: 5000.0,
        orders: s.active_orders(),
    };
    bencher.bench_local(|| {
        let e = hoist::solve::envelope::simulate_worst(&s, &case).expect("cycle runs");
        assert!(e.worst.max > 1e-3 && e.worst.max < 0.5, "{}", e.worst.max);
        e
    });
}
