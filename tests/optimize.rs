//! `hoist optimize`: the tolerance specification end to end through the
//! binary on a coarse P16 load grid; the solved tolerances respect the
//! bounds, the linear bound Σ g_m B_m ≤ threshold holds at every load of the
//! written gains, and the combined-excitation confirmation stays under the
//! threshold. Bad values are usage errors (exit 2).

mod common;

use hoist::study::Revision;
use std::process::Command;

fn quick(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("quick.toml");
    let text = common::reproduction_with(500, "");
    std::fs::write(&path, text).unwrap();
    path
}

/// `hoist -q optimize STUDY ARGS --out OUT`: must exit 0, or 1 when the
/// only failing verdict is the study's design on the governing criterion
/// (the reproduction study fails it at 3000 kg); returns optimization.json.
fn optimize_ok(study: &std::path::Path, args: &[&str], out: &std::path::Path) -> serde_json::Value {
    let run = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "optimize"])
        .arg(study)
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    let code = run.status.code();
    assert!(
        code == Some(0) || code == Some(1),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimization.json")).unwrap()).unwrap();
    let failing: Vec<&serde_json::Value> = j["verdicts"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v["status"] == "fail")
        .collect();
    assert_eq!(code == Some(1), !failing.is_empty(), "exit code vs verdicts");
    for v in failing {
        assert!(is_baseline(v), "{v}");
    }
    j
}

/// The verdict of the study's design on the governing criterion.
fn is_baseline(v: &serde_json::Value) -> bool {
    v["title"]
        .as_str()
        .is_some_and(|t| t.starts_with("governing criterion at the study's design"))
}

/// `hoist optimize` answers the question `hoist run` answers: its first
/// verdict is the study's design on the governing criterion, and its worst
/// case is the load sweep's (run here through the library on the same
/// study).
#[test]
fn the_baseline_is_judged_on_the_governing_criterion() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick(dir.path());
    let out = dir.path().join("out");
    let j = optimize_ok(&study, &["--no-design", "--threshold-mm", "175"], &out);
    let v = &j["verdicts"][0];
    assert!(is_baseline(v), "{v}");
    let s = hoist::study::load(&study).unwrap();
    let rows = hoist::sweep::load::run(&s, true, &hoist::sweep::Silent);
    let sweep = hoist::analysis::sweep::verdict(&s, &rows);
    let (got, want) = (v["value"].as_f64().unwrap(), sweep.value.unwrap());
    assert!(
        (got - want).abs() <= 1e-9 * want,
        "optimize {got} mm vs sweep {want} mm"
    );
    assert_eq!(v["status"], if want > 175.0 { "fail" } else { "pass" });
}

#[test]
fn tolerances_are_solved_bounded_and_confirmed() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick(dir.path());
    let out = dir.path().join("out");
    let j = optimize_ok(
        &study,
        &[
            "--threshold-mm",
            "175",
            "--threshold-mm",
            "50",
            "--max-tolerance-mm",
            "5",
        ],
        &out,
    );
    let gains: Vec<Vec<f64>> = std::fs::read_to_string(out.join("tolerance_gains.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(gains.len(), 41);
    let mut previous: Option<Vec<f64>> = None;
    for r in j["results"].as_array().unwrap() {
        assert_eq!(r["status"], "solved");
        let thr = r["threshold_mm"].as_f64().unwrap();
        let b: Vec<f64> = r["tolerances_mm"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| t["tolerance_mm"].as_f64().unwrap())
            .collect();
        assert!(b.iter().all(|&x| (0.01 - 1e-9..=5.0 + 1e-6).contains(&x)), "{b:?}");
        for g in &gains {
            let s: f64 = g.iter().zip(&b).map(|(a, x)| a * x).sum();
            assert!(s <= thr * (1.0 + 1e-5), "{s} > {thr}");
        }
        assert!(!r["binding_loads_kg"].as_array().unwrap().is_empty());
        for c in r["confirmation"].as_array().unwrap() {
            assert_eq!(c["within_threshold"], true, "{c}");
        }
        // A lower threshold never allows larger tolerances.
        if let Some(p) = &previous {
            assert!(b.iter().zip(p).all(|(x, y)| x <= &(y * (1.0 + 1e-6))), "{b:?} vs {p:?}");
        }
        previous = Some(b);
    }
}

#[test]
fn bad_values_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let study = quick(dir.path());
    for args in [
        vec!["--threshold-mm", "-3"],
        vec!["--threshold-mm", "0"],
        vec!["--max-tolerance-mm", "0.001", "--min-tolerance-mm", "0.01"],
        // found by tests/fuzz_cli.rs: a 656 861-point coarse scan (hours of sweeps)
        vec!["--preload-to-kg", "656860.4968905114", "--preload-step-kg", "1"],
    ] {
        let run = Command::new(env!("CARGO_BIN_EXE_hoist"))
            .args(["-q", "optimize"])
            .arg(&study)
            .args(&args)
            .arg("--out")
            .arg(dir.path())
            .output()
            .unwrap();
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(err.contains("--") && !err.contains("panicked"), "{err}");
    }
}

/// The preload search through the binary: order 2 of the P16 reproduction
/// at 1 mm under a 50 mm threshold needs added preload; the answer passes
/// (by its own evaluation), the coarse point before it fails, and the
/// rope tension grows with the preload.
#[test]
fn preload_search_brackets_and_refines() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("quick.toml");
    let text = common::reproduction_with(2000, "");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("out");
    let j = optimize_ok(
        &path,
        &[
            "--threshold-mm",
            "50",
            "--order",
            "2",
            "--preload-to-kg",
            "10000",
            "--preload-step-kg",
            "2000",
            "--preload-tol-kg",
            "50",
        ],
        &out,
    );
    let p = &j["preload"][0];
    assert_eq!(p["status"], "converged", "{p}");
    let preload = p["added_preload_kg"].as_f64().unwrap();
    assert!(preload > 0.0 && preload <= 10_000.0, "{preload}");
    assert!(p["worst_case_mm"].as_f64().unwrap() <= 50.0);
    let curve: Vec<(f64, f64)> = p["curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c[0].as_f64().unwrap(), c[1].as_f64().unwrap()))
        .collect();
    let before = curve
        .iter()
        .rfind(|c| c.0 < preload && (c.0 / 2000.0).fract() == 0.0)
        .unwrap();
    assert!(before.1 > 50.0, "coarse point before the answer must fail: {before:?}");
    assert!(preload - before.0 <= 2000.0);
    assert!(p["max_rope_tension_kn_after"].as_f64().unwrap() > p["max_rope_tension_kn_before"].as_f64().unwrap());
    assert!(out.join("preload_curve_50mm.csv").is_file());
}

/// The coarse P16 reproduction study with extra `[criteria]` lines and a
/// `[design]` section.
fn designed(dir: &std::path::Path, criteria: &str, design: &str) -> std::path::PathBuf {
    common::designed_reproduction(dir, criteria, design)
}

/// The search of `list` (preload or design results) at `threshold_mm`.
fn at_threshold(list: &serde_json::Value, threshold_mm: f64) -> &serde_json::Value {
    list.as_array()
        .unwrap()
        .iter()
        .find(|r| r["threshold_mm"].as_f64() == Some(threshold_mm))
        .unwrap_or_else(|| panic!("no search at {threshold_mm} mm: {list}"))
}

/// A design that needs more preload than the rope's safety factor allows is
/// infeasible, with the safety-factor constraint named, and exits 1: the
/// 50 mm order-2 criterion needs about +4100 kg, where F_b/T_s = 1.5 MN /
/// 209.7 kN = 7.15 < 7.3 (at no preload 1.5 MN / 199.6 kN = 7.51 passes).
#[test]
fn a_preload_that_breaks_the_safety_factor_is_infeasible_and_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = designed(
        dir.path(),
        "rope_minimum_breaking_force_n = 1.5e6\nrequired_safety_factor = 7.3",
        "added_preload_kg = [0, 10000]\npreload_step_kg = 2000\npreload_tolerance_kg = 50\nthresholds_mm = [50]\norders = [2]\n",
    );
    let out = dir.path().join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "optimize"])
        .arg(&path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1), "{}", String::from_utf8_lossy(&run.stderr));
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("optimization.json")).unwrap()).unwrap();
    // The study's own 175 mm comes first; the 50 mm search is the second.
    let p = at_threshold(&j["preload"], 50.0);
    assert_eq!(p["status"], "infeasible_within_bounds", "{p}");
    assert_eq!(p["amplitude_status"], "converged");
    assert!(
        p["binding_constraint"]
            .as_str()
            .unwrap()
            .starts_with("rope_safety_factor"),
        "{p}"
    );
    assert_eq!(j["tension"]["baseline"]["constraints"][0]["passes"], true);
    assert!(!p["history"].as_array().unwrap().is_empty());
}

/// Preload × catenary length through the binary: the preload is solved at
/// each catenary length and the length refined to `design.resolution_m`;
/// the chosen design is feasible by its own evaluation and its
/// confirmation, at the length of the cheapest evaluated design (its
/// preload re-solved on the sweep's finer grid, never below the design
/// grid's), and the history, search chart and both readings of the 900 kN
/// limit are written.
#[test]
fn multi_variable_design_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let path = designed(
        dir.path(),
        "permitted_static_tension_n = 900e3\nstatic_tension_reading = \"both\"",
        "added_preload_kg = [0, 20000]\ncatenary_length_m = [38, 50]\nthresholds_mm = [50]\norders = [2]\n\
         load_step_kg = 2000\ncontour_points = 3\nmax_evaluations = 60\nresolution_m = 1\n",
    );
    let out = dir.path().join("out");
    let j = optimize_ok(&path, &[], &out);
    let d = at_threshold(&j["design"], 50.0);
    assert!(
        ["resolved", "already_feasible"].contains(&d["status"].as_str().unwrap()),
        "{d}"
    );
    let best = &d["best"];
    assert_eq!(best["feasible"], true);
    assert!(best["worst_mm"].as_f64().unwrap() <= 50.0);
    assert_eq!(d["confirmation"]["within_threshold"], true);
    let history = d["history"].as_array().unwrap();
    assert_eq!(history.len(), d["evaluations"].as_u64().unwrap() as usize);
    let cheapest = history
        .iter()
        .filter(|e| e["feasible"] == true)
        .min_by(|a, b| a["cost"].as_f64().unwrap().total_cmp(&b["cost"].as_f64().unwrap()))
        .unwrap();
    let length = |e: &serde_json::Value| e["design"]["catenary_length_m"].as_f64().unwrap();
    assert_eq!(length(best), length(cheapest));
    assert!(best["cost"].as_f64().unwrap() >= cheapest["cost"].as_f64().unwrap() - 1e-12);
    // the search names its resolution, `design.resolution_m`
    assert_eq!(d["resolution"][0][1].as_f64(), Some(1.0), "{}", d["resolution"]);
    for f in [
        "design_search_50mm.svg",
        "design_search_50mm.png",
        "design_history_50mm.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let readings = j["tension"]["permitted_static_tension_readings"].as_array().unwrap();
    let names: Vec<&str> = readings.iter().map(|r| r["reading"].as_str().unwrap()).collect();
    assert_eq!(names, ["side_total", "per_rope"]);
}

/// A preload is a shift of the load (docs/model.md eq. (54c)): the worst
/// case at preload k·h read off one continued sweep equals a direct sweep
/// with the conveyance made heavier by k·h, under the reproduction law and
/// under the physical law with a ±10 % rope tension deviation (where the
/// rope's weight and the deviation window enter too).
#[test]
fn a_preload_is_a_shift_of_the_load() {
    use hoist::optimize::preload::{ShiftedSweep, worst_case};
    let reproduction = hoist::study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    let physical = common::study_with(
        "p16-friction-hoist.toml",
        &[("hoist.rope_tension_deviation_percent", Some(10.0.into()))],
    );
    for s in [reproduction, physical] {
        let grid = |samples| {
            s.revised([
                Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 2000.0, 500.0)),
                Revision::SweepOrders(vec![2, 3]),
                Revision::SweepAmplitudesM(vec![1e-3]),
                Revision::SweepCombined(true),
                Revision::SweepPhaseSamples(samples),
            ])
            .unwrap()
        };
        // Random-phase samples are drawn per load value: a shifted sweep
        // would draw other ones, so it is refused with them (the preload
        // search drops them under the worst criterion, which bounds them).
        assert!(ShiftedSweep::run(&grid(4), 5000.0).is_none(), "{}: samples", s.name);
        let s = grid(0);
        let shifted = ShiftedSweep::run(&s, 5000.0).expect("a uniform grid");
        assert_eq!(shifted.step_kg, 500.0);
        let mut seen = Vec::new();
        for p in [0.0, 2000.0, 5000.0] {
            let from_shift = shifted.worst(p).expect("a multiple of the step").unwrap();
            let direct = worst_case(&s, p).unwrap();
            println!(
                "{}: preload {p} kg: shifted {from_shift} mm, direct {direct} mm",
                s.name
            );
            assert!(
                (from_shift / direct - 1.0).abs() < 1e-6,
                "{}: preload {p} kg: shifted {from_shift} mm vs direct {direct} mm",
                s.name
            );
            seen.push(direct);
        }
        assert!(
            seen.windows(2).any(|w| w[0] != w[1]),
            "{}: the preloads must differ: {seen:?}",
            s.name
        );
        assert!(shifted.worst(250.0).is_none(), "off the grid");
        assert!(shifted.worst(5500.0).is_none(), "beyond the continued sweep");
    }
}

/// `--order` takes the names the study uses: `all` (and, under the
/// worst-phase criterion, `worst`) is every order alone and all together;
/// mixed with single orders it is refused, naming the option.
#[test]
fn order_all_and_worst_are_every_order() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("quick.toml");
    std::fs::write(&path, common::reproduction_with(2000, "")).unwrap();
    let quick = ["--threshold-mm", "500", "--no-design", "--preload-to-kg", "0"];
    for name in ["all", "worst"] {
        let out = dir.path().join(name);
        let mut args = quick.to_vec();
        args.extend(["--order", name]);
        let j = optimize_ok(&path, &args, &out);
        assert_eq!(j["criterion_orders"], serde_json::json!([]), "{name}");
    }
    let j = optimize_ok(
        &path,
        &[&quick[..], &["--order", "2"]].concat(),
        &dir.path().join("two"),
    );
    assert_eq!(j["criterion_orders"], serde_json::json!([2]));
    let mixed = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args(["-q", "optimize"])
        .arg(&path)
        .args(["--order", "2", "--order", "all", "--out"])
        .arg(dir.path().join("mixed"))
        .output()
        .unwrap();
    assert_eq!(mixed.status.code(), Some(2));
    let err = String::from_utf8_lossy(&mixed.stderr);
    assert!(err.contains("--order") && err.contains("alone"), "{err}");
}

/// The exact preload of a design (docs/model.md eq. (54c)): at a catenary
/// length other than the study's, the cheapest passing preload read off that
/// design's continued sweep is a multiple of the load step whose direct
/// sweep of the shifted design gives the same worst case, passes the
/// threshold, and one step less fails; the evaluation carries it and its cost.
#[test]
fn the_exact_preload_of_a_design_is_a_direct_sweep_of_the_shifted_design() {
    use hoist::analysis::design::exact_preload_evaluation;
    use hoist::optimize::design::{Design, Space, apply};
    use hoist::optimize::preload::worst_case;
    let s = hoist::study::load(&common::study_path("p16-reproduction.toml"))
        .unwrap()
        .revised([
            Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 6000.0, 500.0)),
            Revision::SweepOrders(vec![2]),
            Revision::SweepAmplitudesM(vec![1e-3]),
            Revision::SweepCombined(false),
        ])
        .unwrap();
    let space = Space::from_study(&s);
    let thr = 120.0;
    let d = Design {
        catenary_length_m: 43.0,
        ..space.baseline
    };
    let (e, p) = exact_preload_evaluation(&s, &s.design.cost, &space.baseline, thr, (0.0, 10_000.0), d);
    let p = p.expect("a preload within 10 t passes 120 mm");
    assert!(p > 0.0, "the test needs a design that fails without preload");
    assert!(
        (p / 500.0 - (p / 500.0).round()).abs() < 1e-9,
        "{p} is on the load grid"
    );
    assert_eq!(e.design.added_preload_kg, p);
    assert_eq!(e.design.catenary_length_m, 43.0);
    let at = |q: f64| {
        worst_case(
            &apply(
                &s,
                &Design {
                    added_preload_kg: q,
                    ..d
                },
            )
            .unwrap(),
            0.0,
        )
        .unwrap()
    };
    let direct = at(p);
    let w = e.worst_mm.unwrap();
    assert!((w / direct - 1.0).abs() < 1e-6, "shifted {w} vs direct {direct}");
    assert!(direct <= thr);
    assert!(at(p - 500.0) > thr, "one load step less must fail");
    assert_eq!(
        e.feasible,
        e.tension.as_ref().unwrap().constraints.iter().all(|c| c.passes)
    );
    assert!(e.cost > 0.0);
}

/// The design evaluations' faster path (docs/model.md eq. (50a)): the
/// accelerating stages by the Magnus path with every load sharing one
/// series (eq. (33f)), following only the all-orders worst case, against
/// the full time-stepped sweep of every row at rtol 1e-10, on the
/// reproduction study's governing criterion at a catenary length the
/// search visits: within the stated 1.5e-6.
#[test]
fn the_design_evaluations_fast_path_is_within_its_stated_accuracy() {
    use hoist::optimize::design::{Design, Space, apply};
    use hoist::optimize::preload::ShiftedSweep;
    let s = hoist::study::load(&common::study_path("p16-reproduction.toml")).unwrap();
    let c = hoist::analysis::design::criterion_study(&s, &[])
        .unwrap()
        .revised([Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 20000.0, 2500.0))])
        .unwrap();
    let d = Design {
        catenary_length_m: 42.2,
        ..Space::from_study(&s).baseline
    };
    let at = apply(&c, &d).unwrap();
    let fast = ShiftedSweep::run(&at.revised([Revision::MagnusAcceleratingStages(true)]).unwrap(), 0.0)
        .unwrap()
        .worst(0.0)
        .unwrap()
        .unwrap();
    let tight = at
        .revised([Revision::Rtol(1e-10), Revision::MagnusAcceleratingStages(false)])
        .unwrap();
    let rows = hoist::sweep::load::run(&tight, true, &hoist::sweep::Silent);
    let slow = rows
        .iter()
        .map(|r| r.max_abs_midspan_mm.unwrap())
        .fold(f64::MIN, f64::max);
    assert!(
        (fast / slow - 1.0).abs() <= 1.5e-6,
        "fast {fast} mm vs time-stepped {slow} mm"
    );
}
