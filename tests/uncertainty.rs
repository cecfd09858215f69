//! Uncertainty bands (`[uncertainty]`): percentiles and exceedance on a
//! case whose distribution is known, bit-identical results sequential vs
//! parallel, sharded vs whole and resumed, and clear errors for bad input.

mod common;

use hoist::progress::Silent;
use hoist::solve::Case;
use hoist::solve::envelope::simulate_envelope;
use hoist::study::{Revision, Study};
use hoist::sweep::journal::Journal;
use hoist::sweep::uncertainty;

/// The reproduction study with a small sweep, its operating range set to
/// `range` and the given `[uncertainty]` lines.
fn study_text(range: &str, section: &str) -> String {
    let text = common::reproduction_with(2500, "")
        .replace("amplitudes_mm = [1, 2, 3, 4, 5]", "amplitudes_mm = [1]")
        .replace("frequency_points = 300", "frequency_points = 4")
        .replace("payload_range_kg = [0, 20000]", &format!("payload_range_kg = {range}"))
        .replace("loads_kg = [0, 2500, 5000, 10000, 20000]", "loads_kg = [3000]");
    format!("{text}\n[uncertainty]\n{section}\n")
}

fn parse(text: &str) -> Study {
    hoist::study::parse(text, "uncertainty.toml".as_ref()).unwrap()
}

/// The worst-case amplitude [mm] over every phase of the three orders at
/// `load` with damping ratio `zeta`, from a direct envelope run at the
/// bands' tolerance.
fn worst_mm(study: &Study, load: f64, zeta: f64) -> f64 {
    let spec = study.uncertainty.as_ref().unwrap();
    let s = study
        .revised([
            Revision::DampingRatio(zeta),
            Revision::Rtol(spec.rtol),
            Revision::MagnusAcceleratingStages(spec.magnus_accelerating_stages),
        ])
        .unwrap();
    let orders = s
        .orders_for(hoist::model::excitation::OrderChoice::Worst, None)
        .unwrap();
    let case = Case { payload: load, orders };
    simulate_envelope(&s, &case, &[]).unwrap().worst.max * 1e3
}

/// One uncertain parameter with a monotone effect: the amplitude at the
/// order-2 resonance falls as the damping ratio rises, so the amplitude's
/// q-percentile is the amplitude at the damping ratio's (1 − q)-quantile.
/// With n Latin-hypercube samples the sample quantile of the input lies
/// within 2/n of the exact one, which brackets the 95 % and 5 % points;
/// and a threshold at the amplitude of the 30 % quantile is exceeded by
/// exactly 30 % of the samples (0.3 n is a stratum boundary).
#[test]
fn percentiles_and_exceedance_follow_a_known_distribution() {
    let n = 40;
    let text = study_text(
        "[3000, 3000]",
        &format!(
            "samples = {n}\nseed = 5\nmodal_damping_ratio = {{ distribution = \"log_uniform\", min = 0.001, max = 0.01 }}"
        ),
    );
    let study = parse(&text);
    let spec = study.uncertainty.clone().unwrap();
    assert_eq!(spec.loads, vec![3000.0]);
    let dist = spec.parameters[0].distribution;
    let zeta_30 = dist.quantile(0.3);
    // log-uniform: the 30 % point is 0.001 × 10^0.3
    assert!((zeta_30 - 0.001 * 10f64.powf(0.3)).abs() < 1e-15);
    let study = study
        .revised([Revision::AmplitudeThresholdM(worst_mm(&study, 3000.0, zeta_30) * 1e-3)])
        .unwrap();
    let b = uncertainty::run(&study, &spec, true, &Silent, None).unwrap();

    // monotone in the damping ratio (the premise of the test)
    let mut by_zeta: Vec<(f64, f64)> = b
        .samples
        .iter()
        .map(|s| (s.values[0], s.worst_mm[0].unwrap()))
        .collect();
    by_zeta.sort_by(|a, c| a.0.total_cmp(&c.0));
    assert!(by_zeta.windows(2).all(|w| w[1].1 < w[0].1), "{by_zeta:?}");

    let s = b.bands[0].spread.unwrap();
    assert_eq!(s.count, n);
    let (p95_lo, p95_hi) = (
        worst_mm(&study, 3000.0, dist.quantile(0.05 + 2.0 / n as f64)),
        worst_mm(&study, 3000.0, dist.quantile((0.05 - 2.0 / n as f64).max(0.0))),
    );
    assert!(
        p95_lo <= s.p95_mm && s.p95_mm <= p95_hi,
        "{p95_lo} ≤ {} ≤ {p95_hi}",
        s.p95_mm
    );
    let (p5_lo, p5_hi) = (
        worst_mm(&study, 3000.0, dist.quantile(1.0)),
        worst_mm(&study, 3000.0, dist.quantile(0.95 - 2.0 / n as f64)),
    );
    assert!(p5_lo <= s.p5_mm && s.p5_mm <= p5_hi, "{p5_lo} ≤ {} ≤ {p5_hi}", s.p5_mm);
    let (p50_lo, p50_hi) = (
        worst_mm(&study, 3000.0, dist.quantile(0.5 + 2.0 / n as f64)),
        worst_mm(&study, 3000.0, dist.quantile(0.5 - 2.0 / n as f64)),
    );
    assert!(
        p50_lo <= s.p50_mm && s.p50_mm <= p50_hi,
        "{p50_lo} ≤ {} ≤ {p50_hi}",
        s.p50_mm
    );
    assert_eq!(s.exceedance, 0.3, "{by_zeta:?}");

    // The summary's probability of exceeding anywhere in the range: the
    // samples whose peak over the range exceeds the threshold.
    let thr_mm = study.amplitude_threshold * 1e3;
    let above = b.samples.iter().filter(|c| c.peak_mm.unwrap() > thr_mm).count();
    let json = hoist::report::uncertainty::summary_json(&b);
    assert_eq!(json["samples_exceeding_anywhere"], above);
    assert_eq!(json["exceedance_anywhere_probability"], above as f64 / n as f64);
    let row = hoist::report::uncertainty::summary_row(&b);
    assert!(row.contains(&format!("({above} of {n} samples of ζ;")), "{row}");

    // the tornado: the bounds are direct runs at min and max
    let t = &b.tornado[0];
    assert!((t.min_peak_mm.unwrap() - worst_mm(&study, 3000.0, 0.001)).abs() < 1e-9);
    assert!((t.max_peak_mm.unwrap() - worst_mm(&study, 3000.0, 0.01)).abs() < 1e-9);
    assert!((b.nominal.peak_mm.unwrap() - worst_mm(&study, 3000.0, 0.0)).abs() < 1e-9);
    // The study's ζ = 0 lies below the sampled 0.001–0.01: a one-sided bar,
    // both bounds below the study's peak.
    assert_eq!(t.study_value, 0.0);
    assert!(t.study_value_outside);
    assert!(t.max_peak_mm.unwrap() < t.min_peak_mm.unwrap());
    assert!(t.min_peak_mm.unwrap() < b.nominal.peak_mm.unwrap());
}

const SECTION: &str = "samples = 5\nseed = 3\nload_step_kg = 10000\n\
catenary_length_m = { distribution = \"uniform\", min = 43.5, max = 44.3 }\n\
rope_linear_density_kg_per_m = { distribution = \"normal\", mean = 7.706, std_dev = 0.08, min = 7.55, max = 7.86 }";

/// Sequential, parallel, three shards merged through a journal, and a
/// re-run from a complete journal give the same bands, bit for bit; also
/// with measured rope tension factors, whose ropes' cells must not take
/// the case's shared Magnus series (docs/model.md eq. (33f)) whichever
/// runs first.
#[test]
fn bands_are_identical_sequential_parallel_sharded_and_resumed() {
    for factors in ["", "rope_tension_factors = [1.04, 0.97, 1.0, 0.99]\n"] {
        identical_bands(factors);
    }
}

fn identical_bands(factors: &str) {
    let text = study_text("[0, 20000]", SECTION);
    assert!(text.contains("tail_ropes = 3"));
    let study = parse(&text.replacen("tail_ropes = 3", &format!("{factors}tail_ropes = 3"), 1));
    let spec = study.uncertainty.clone().unwrap();
    assert_eq!(spec.loads, vec![0.0, 10000.0, 20000.0]);
    let par = uncertainty::run(&study, &spec, true, &Silent, None).unwrap();
    let seq = uncertainty::run(&study, &spec, false, &Silent, None).unwrap();
    assert_eq!(par, seq);
    assert_eq!(par.samples.len(), 5);
    assert_eq!(par.bounds.len(), 4);

    let dir = tempfile::tempdir().unwrap();
    let mut merged = String::new();
    for shard in 0..3 {
        let path = dir.path().join(format!("s{shard}.jsonl"));
        let j = Journal::open(&path, b"study bytes").unwrap();
        let tasks = uncertainty::shard_tasks(&study, &spec, 7, shard, 3);
        uncertainty::run_tasks(&study, &spec, &tasks, true, &Silent, Some(&j)).unwrap();
        drop(j);
        merged.push_str(&std::fs::read_to_string(&path).unwrap());
    }
    let path = dir.path().join("merged.jsonl");
    std::fs::write(&path, merged).unwrap();
    let j = Journal::open(&path, b"study bytes").unwrap();
    let all = uncertainty::tasks(&study, &spec);
    assert_eq!(j.finished_count(), all.len(), "the shards cover every task once");
    let resumed = uncertainty::run(&study, &spec, true, &Silent, Some(&j)).unwrap();
    assert_eq!(resumed, par);

    // Every sample lies inside its distribution's bounds, and the
    // stratification holds in each dimension.
    for (i, u) in spec.parameters.iter().enumerate() {
        let (lo, hi) = u.distribution.bounds();
        let mut strata: Vec<usize> = par
            .samples
            .iter()
            .map(|s| {
                assert!((lo..=hi).contains(&s.values[i]));
                (u.distribution.cdf(s.values[i]) * 5.0).floor() as usize
            })
            .collect();
        strata.sort();
        assert_eq!(strata, vec![0, 1, 2, 3, 4]);
    }
}

/// The bands integrate at `uncertainty.rtol` (default the larger of the
/// study's rtol and 1e-6), the accelerating and decelerating stages by the
/// Magnus exponential of docs/model.md eq. (33e) (default at rtol ≥ 1e-6):
/// every band value, sample and tornado bound is within 2e-5 (relative) of
/// the same bands at the study's rtol 1e-8 with every stage time-stepped
/// as the study asks, far below the percentiles' sampling error.
#[test]
fn the_band_tolerance_moves_the_bands_by_less_than_2e_5() {
    let study = parse(&study_text("[0, 20000]", SECTION));
    let spec = study.uncertainty.clone().unwrap();
    assert_eq!(study.solver.rtol, 1e-8);
    assert_eq!(spec.rtol, 1e-6);
    assert!(spec.magnus_accelerating_stages);
    let tight = parse(&study_text(
        "[0, 20000]",
        &format!(
            "{SECTION}
rtol = 1e-8"
        ),
    ));
    let tight_spec = tight.uncertainty.clone().unwrap();
    assert_eq!(tight_spec.rtol, 1e-8);
    assert!(
        !tight_spec.magnus_accelerating_stages,
        "below 1e-6 the bands follow the study"
    );
    let a = uncertainty::run(&study, &spec, true, &Silent, None).unwrap();
    let b = uncertainty::run(&tight, &tight_spec, true, &Silent, None).unwrap();
    let mut worst: f64 = 0.0;
    let mut compare = |x: f64, y: f64| {
        worst = worst.max((x - y).abs() / y);
    };
    for (p, q) in a.bands.iter().zip(&b.bands) {
        let (p, q) = (p.spread.unwrap(), q.spread.unwrap());
        compare(p.p5_mm, q.p5_mm);
        compare(p.p50_mm, q.p50_mm);
        compare(p.p95_mm, q.p95_mm);
    }
    for (p, q) in a.samples.iter().chain(&a.bounds).zip(b.samples.iter().chain(&b.bounds)) {
        for (x, y) in p.worst_mm.iter().zip(&q.worst_mm) {
            compare(x.unwrap(), y.unwrap());
        }
    }
    assert!(worst > 0.0, "the tolerances must differ in effect");
    // The default follows a looser study tolerance (any valid one loads).
    let loose = parse(&study_text("[0, 20000]", SECTION).replace("rtol = 1e-8 ", "rtol = 5e-3 "));
    assert_eq!(loose.uncertainty.as_ref().unwrap().rtol, 5e-3);
    println!("largest relative change of the bands: {worst:e}");
    assert!(worst < 2e-5, "largest relative change {worst:e}");
}

fn rejected(section: &str, parts: &[&str]) {
    let err = hoist::study::parse(&study_text("[0, 20000]", section), "bad.toml".as_ref())
        .expect_err("must be rejected")
        .to_string();
    for p in parts {
        assert!(err.contains(p), "{err:?} lacks {p:?}");
    }
}

#[test]
fn bad_uncertainty_input_is_named() {
    rejected(
        "catenary_length_m = { distribution = \"uniform\", min = 44, max = 43 }",
        &["uncertainty.catenary_length_m.max", "43", "min < max"],
    );
    rejected(
        "catenary_length_m = { distribution = \"gamma\", min = 43, max = 44 }",
        &["uncertainty.catenary_length_m.distribution", "gamma", "log_uniform"],
    );
    rejected(
        "rope_linear_density_kg_per_m = { distribution = \"normal\", min = 7, max = 8, mean = 7.5 }",
        &["uncertainty.rope_linear_density_kg_per_m.std_dev", "mean and std_dev"],
    );
    rejected(
        "rope_linear_density_kg_per_m = { distribution = \"normal\", min = 7, max = 8, mean = 9, std_dev = 0.1 }",
        &["uncertainty.rope_linear_density_kg_per_m.mean", "within [min, max]"],
    );
    rejected(
        "modal_damping_ratio = { distribution = \"log_uniform\", min = 0, max = 0.01 }",
        &["uncertainty.modal_damping_ratio.min", "> 0"],
    );
    rejected(
        "catenary_length_m = { distribution = \"uniform\", min = 43, max = 44, std_dev = 1 }",
        &["uncertainty.catenary_length_m.std_dev", "only a \"normal\""],
    );
    rejected(
        "max_speed_m_per_s = { distribution = \"uniform\", min = 9, max = 60 }",
        &["uncertainty.max_speed_m_per_s.max", "60", "too short"],
    );
    rejected(
        "samples = 0\ncatenary_length_m = { distribution = \"uniform\", min = 43, max = 44 }",
        &["uncertainty.samples", "1 to"],
    );
    rejected("samples = 4", &["uncertainty", "at least one uncertain parameter"]);
    rejected(
        "rtol = 0\ncatenary_length_m = { distribution = \"uniform\", min = 43, max = 44 }",
        &["uncertainty.rtol", "1e-13 to 1e-2"],
    );
    rejected(
        "samples = 100000\nload_step_kg = 2\ncatenary_length_m = { distribution = \"uniform\", min = 43, max = 44 }",
        &["uncertainty.samples", "(case, load) runs; at most 2000000"],
    );
    rejected(
        "tension_cable = { distribution = \"uniform\", min = 1, max = 2 }",
        &["tension_cable"],
    );
    // no [sweep]: nothing to draw the bands on
    let text = study_text(
        "[0, 20000]",
        "catenary_length_m = { distribution = \"uniform\", min = 43, max = 44 }",
    );
    let start = text.find("\n[sweep]").unwrap();
    let end = start + 1 + text[start + 1..].find("\n[").unwrap();
    let no_sweep = format!("{}{}", &text[..start], &text[end..]);
    let err = hoist::study::parse(&no_sweep, "bad.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(err.contains("needs a [sweep] section"), "{err}");
    // a drum winder has no load sweep
    let winder = common::study_text("p19-winding-hoist.toml")
        + "\n[uncertainty]\ncatenary_length_m = { distribution = \"uniform\", min = 60, max = 70 }\n";
    let err = hoist::study::parse(&winder, "bad.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(err.contains("drum winder"), "{err}");
}

/// Under the `conveyance_and_payload` law the catenary depends on the
/// density and the tension only through T/ρ, so a density ρ' moves the
/// resonance to the payload (M_c + M)ρ'/ρ − M_c and leaves its peak
/// unchanged: the tornado's refined peaks at the density bounds equal the
/// nominal peak, at the shifted loads.
#[test]
fn a_density_change_is_a_load_shift_under_the_reproduction_law() {
    let study = parse(&study_text(
        "[0, 20000]",
        "samples = 1\nload_step_kg = 1000\nrope_linear_density_kg_per_m = { distribution = \"uniform\", min = 7.55, max = 7.86 }",
    ));
    let spec = study.uncertainty.clone().unwrap();
    let b = uncertainty::run(&study, &spec, true, &Silent, None).unwrap();
    let (n, at) = (b.nominal.peak_mm.unwrap(), b.nominal.peak_load_kg.unwrap());
    assert!((at - 3000.0).abs() < 100.0, "the order-2 resonance near 3000 kg: {at}");
    let mc = study.ropes.conveyance_mass;
    for (case, rho) in b.bounds.iter().zip([7.55, 7.86]) {
        let peak = case.peak_mm.unwrap();
        assert!((peak - n).abs() < 1e-4 * n, "{}: {peak} vs {n}", case.label);
        let shifted = (mc + at) * rho / study.ropes.rho - mc;
        let found = case.peak_load_kg.unwrap();
        assert!((found - shifted).abs() < 5.0, "{}: {found} vs {shifted}", case.label);
        // the band's own grid misses the shifted peak
        assert!(case.grid_peak_mm.unwrap() < peak);
    }
    // The study's 7.706 kg/m lies inside 7.55–7.86: a two-sided bar.
    assert!(!b.tornado[0].study_value_outside);
}

/// Under the physical law the deviation window of eq. (54) grows with the
/// rope density (the rope's weight scales with the tension factor too), so
/// the bands' tasks cover the widest case's window: every case's simulated
/// loads lie within the tasks' load range, and the densest case's reach
/// goes beyond the nominal one's.
#[test]
fn band_tasks_cover_every_cases_deviation_window() {
    let path = common::study_path("p16-friction-hoist.toml");
    let text = common::edited(
        &std::fs::read_to_string(&path).unwrap(),
        &[("hoist.rope_tension_deviation_percent", Some(10.0.into()))],
    );
    let s = hoist::study::parse(&text, &path).unwrap();
    let mut spec = s.uncertainty.clone().expect("the bundled study has [uncertainty]");
    // A 50 kg grid: the densest rope (+2 %) widens the top window by about
    // 22 kg, enough to reach one more grid load (not on the bundled 250 kg).
    spec.load_step = 50.0;
    spec.loads = hoist::grid::covering(s.payload_range.0, s.payload_range.1, 50.0);
    let s = s.revised([Revision::SweepLoadsKg(spec.loads.clone())]).unwrap();
    let tasks = uncertainty::tasks(&s, &spec);
    let (lo, hi) = tasks.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
        (a.min(t.task.load), b.max(t.task.load))
    });
    let mut reach = Vec::new();
    for c in uncertainty::cases(&s, &spec) {
        let cs = uncertainty::case_study(&s, &spec, &c.values).unwrap();
        let loads = hoist::study::deviation::simulated_loads(&cs);
        let (first, last) = (loads[0], *loads.last().unwrap());
        assert!(
            first >= lo && last <= hi,
            "{}: [{first}, {last}] outside [{lo}, {hi}]",
            c.label
        );
        reach.push((c.label.clone(), first, last));
    }
    let nominal = reach.iter().find(|r| r.0 == "nominal").unwrap();
    assert!(
        reach.iter().any(|r| r.2 > nominal.2),
        "a denser rope must reach further than the nominal {nominal:?}"
    );
}
