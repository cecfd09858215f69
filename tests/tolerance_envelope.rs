//! The tolerance plan on the exact phase envelope (docs/model.md eq. (48b)),
//! by constraint generation: it holds for any phases (direct runs at its
//! worst phases and at random phases stay under the threshold), and it is
//! never tighter than the simpler any-phase bound Σ_m B_m max_t Z_m, whose
//! constraints imply the exact ones.

mod common;

use hoist::model::excitation::Order;
use hoist::solve::{Case, simulate_cycle};

#[test]
fn exact_plan_holds_for_any_phase_and_is_not_tighter_than_the_bound() {
    let s = hoist::study::load(&common::study_path("p16-reproduction.toml"))
        .unwrap()
        .revised([hoist::study::Revision::SweepLoadsKg(hoist::grid::uniform(
            0.0, 6000.0, 500.0,
        ))])
        .unwrap();
    let spec = hoist::analysis::tolerance::specify(&s, &[175.0, 50.0], (0.01, 10.0), &hoist::sweep::Silent).unwrap();
    for p in &spec.plans {
        let thr = p.threshold_mm;
        let e = p.exact.as_ref().expect("worst-phase criterion: an exact plan");
        assert_eq!(e.status, "converged", "{thr} mm: {e:?}");
        assert!(e.worst_mm <= thr * (1.0 + 1e-9), "{thr} mm: {e:?}");
        let log_sum =
            |b: &[hoist::analysis::tolerance::OrderTolerance]| b.iter().map(|t| t.tolerance_mm.ln()).sum::<f64>();
        // The any-phase plan is feasible for the exact problem; the final
        // scaling (≤ 0.1 %) costs at most M·ln(1.001).
        assert!(
            log_sum(&e.tolerances_mm) >= log_sum(&p.tolerances_mm) - 3.0 * 1.001f64.ln() - 1e-6,
            "{thr} mm: exact {:?} vs bound {:?}",
            e.tolerances_mm,
            p.tolerances_mm
        );
        let at = |load: f64, phases: &[f64]| {
            let case = Case {
                payload: load,
                orders: e
                    .tolerances_mm
                    .iter()
                    .zip(phases)
                    .map(|(t, &p)| Order {
                        m: t.order,
                        amplitude: t.tolerance_mm * 1e-3,
                        phase: p,
                    })
                    .collect(),
            };
            simulate_cycle(&s, &case, false).unwrap().max_abs_midspan * 1e3
        };
        // A direct run at the reported worst load and phases reaches the
        // worst case (solver accuracy, rel. 1e-4) and does not exceed the threshold.
        let phases: Vec<f64> = e.worst_phases_deg.iter().map(|d| d.to_radians()).collect();
        let direct = at(e.worst_load_kg, &phases);
        assert!(
            (direct / e.worst_mm - 1.0).abs() < 1e-4,
            "{thr} mm: direct {direct} vs {}",
            e.worst_mm
        );
        assert!(direct <= thr * (1.0 + 1e-4), "{thr} mm: direct {direct}");
        // Random phases at every load stay under the threshold.
        for &load in &s.sweep.loads {
            for k in 1..=3 {
                let p = hoist::sweep::phases::sample(7, load, k, 3);
                let r = at(load, &p);
                assert!(r <= thr * (1.0 + 1e-4), "{thr} mm, {load} kg, sample {k}: {r}");
            }
        }
        println!(
            "{thr} mm: exact {:?} ({} rounds, {} cuts, worst {:.3} mm at {} kg); any-phase bound {:?}; study phases {:?}",
            e.tolerances_mm
                .iter()
                .map(|t| (t.tolerance_mm * 1e3).round() / 1e3)
                .collect::<Vec<_>>(),
            e.rounds,
            e.cuts,
            e.worst_mm,
            e.worst_load_kg,
            p.tolerances_mm
                .iter()
                .map(|t| (t.tolerance_mm * 1e3).round() / 1e3)
                .collect::<Vec<_>>(),
            p.study_phase_mm
                .as_ref()
                .unwrap()
                .iter()
                .map(|t| (t.tolerance_mm * 1e3).round() / 1e3)
                .collect::<Vec<_>>()
        );
    }
}
