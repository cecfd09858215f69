//! The order-sensitivity table (docs/model.md §12c, eq. (61)): which
//! orders resonate follows from the string's harmonic spectrum, each gain
//! is the order's own worst-phase maximum, and the mode ladder converges.

mod common;

use hoist::analysis::order_sensitivity;
use hoist::model::excitation::Order;
use hoist::solve::Case;
use hoist::solve::envelope::{simulate_runout_bound, simulate_worst};
use hoist::solve::runout_bound::worst_shape;
use hoist::solve::simulate_cycle;
use hoist::study::{self, Revision};

fn reproduction() -> study::Study {
    study::load(&common::study_path("p16-reproduction.toml")).unwrap()
}

/// On the reproduction study at 3000 kg (the governing load of its
/// report), orders 1…16: f/f₁ of order m is m times that of order 1 and
/// its frequency is m·v/(2πR) (eq. (61)'s table against the closed form);
/// the orders whose ratio is within 0.05 of an odd integer (2, 6, 10, 14:
/// they meet modes 1, 3, 5, 7, which move the midspan) have gains at
/// least five times every other order's, those at an even integer (4, 8,
/// 12, 16: modes 2, 4, 6, 8, with a node at midspan) included; every order
/// converges in the modes.
#[test]
fn the_orders_that_meet_an_odd_mode_are_the_ones_that_resonate() {
    let s = reproduction();
    let t = order_sensitivity::friction(&s, 3000.0, 16, "test").unwrap();
    assert!(t.converged, "{:?}", t.mode_counts);
    assert_eq!(t.rows.len(), 16);
    let f_e = s.profile.max_speed() / (2.0 * std::f64::consts::PI * s.sheave_radius);
    let r1 = t.rows[0].ratio_to_f1.0;
    let near = |x: f64, k: f64| (x - k).abs() < 0.05;
    let mut resonant = Vec::new();
    for r in &t.rows {
        let m = r.order as f64;
        assert!((r.excitation_hz - m * f_e).abs() < 1e-12 * m * f_e);
        assert!((r.ratio_to_f1.0 - m * r1).abs() < 1e-12 * m * r1);
        let x = r.ratio_to_f1.0;
        if [1.0, 3.0, 5.0, 7.0].iter().any(|&k| near(x, k)) {
            resonant.push(r.order);
        }
        assert!(r.modes_needed.is_some(), "order {}", r.order);
    }
    assert_eq!(resonant, vec![2, 6, 10, 14]);
    let gain = |m: u32| t.rows[m as usize - 1].gain_mm_per_mm;
    let low = resonant.iter().map(|&m| gain(m)).fold(f64::INFINITY, f64::min);
    for r in t.rows.iter().filter(|r| !resonant.contains(&r.order)) {
        assert!(
            low > 5.0 * r.gain_mm_per_mm,
            "order {}: {} vs {low}",
            r.order,
            r.gain_mm_per_mm
        );
    }
    // The ladder starts at the study's 10 modes; orders 2 and 6 meet modes
    // 1 and 3, well inside 10, and need no more than the study has.
    assert_eq!(t.mode_counts[0], 10);
    assert_eq!(t.rows[1].modes_needed, Some(10));
    assert_eq!(t.rows[5].modes_needed, Some(10));
    assert!(t.rows.iter().all(|r| r.gains_by_modes.len() == t.mode_counts.len()));
}

/// Each gain is that order's worst-phase maximum at 1 mm: orders 3 and 6
/// run alone (two columns, their own step limit) at the table's last mode
/// count agree with the table (all orders' columns in one run) within 1e-5.
#[test]
fn each_gain_is_the_order_run_alone() {
    let s = reproduction();
    let t = order_sensitivity::friction(&s, 8000.0, 6, "test").unwrap();
    let n = *t.mode_counts.last().unwrap();
    let alone = s.revised([Revision::Modes(n)]).unwrap();
    for m in [3u32, 6] {
        let case = Case {
            payload: 8000.0,
            orders: vec![Order::new(m, 1e-3)],
        };
        let direct = simulate_worst(&alone, &case).unwrap().worst.max / 1e-3;
        let table = t.rows[m as usize - 1].gain_mm_per_mm;
        assert!(
            (direct - table).abs() < 1e-5 * direct,
            "order {m}: alone {direct} vs table {table}"
        );
    }
}

/// A study with more modes than the ladder's cap still runs two counts
/// (its own and one step above), so the table can say what converged; a
/// drum winder and a negative payload are refused by the library with the
/// field that decides.
#[test]
fn the_ladder_runs_two_counts_above_the_cap_and_bad_loads_are_refused() {
    let s = reproduction().revised([Revision::Modes(90)]).unwrap();
    let t = order_sensitivity::friction(&s, 8000.0, 2, "test").unwrap();
    assert_eq!(t.mode_counts, vec![90, 135]);
    assert!(t.rows.iter().all(|r| r.modes_needed == Some(90)), "{:?}", t.rows);
    let e = order_sensitivity::at_load(&reproduction(), -5.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("order-sensitivity") && e.contains("≥ 0 kg"), "{e}");
}

/// A drum winder's tables (the small winder, orders 1…3 at 2000 kg): one
/// per span; each order's gain is its own worst-phase run alone at 2 mm,
/// halved (the span is linear in the wobble), at the table's last mode
/// count, within 1e-4 (one step control for all columns against one
/// order's, at rtol 1e-6: 2e-6 seen); the ladder starts at the span's modes.
#[test]
fn a_drum_winder_has_one_table_per_span() {
    use hoist::solve::span_cycle::SpanKind;
    use hoist::solve::span_envelope::simulate_span_envelope;
    let text = common::small_winder_text(&[("[excitation]\n", "[excitation]\nsensitivity_orders = 3\n")]);
    let s = study::parse(&text, &common::study_path("p19-winding-hoist.toml")).unwrap();
    let tables = order_sensitivity::at_load(&s, 2000.0).unwrap();
    assert_eq!(tables.len(), 2);
    for (t, kind, start) in [
        (&tables[0], SpanKind::Catenary, s.modes),
        (&tables[1], SpanKind::Vertical, s.vertical.modes),
    ] {
        assert_eq!(
            t.span,
            if kind == SpanKind::Catenary {
                "catenary"
            } else {
                "vertical rope"
            }
        );
        assert_eq!(t.mode_counts[0], start);
        assert!(t.tir.is_empty() && t.mode_positions.is_empty());
        let n = *t.mode_counts.last().unwrap();
        let loose = s
            .revised([Revision::Rtol(s.solver.rtol.max(order_sensitivity::RTOL))])
            .unwrap();
        for r in &t.rows {
            let alone = hoist::solve::Case {
                payload: 2000.0,
                orders: vec![Order {
                    m: r.order,
                    amplitude: 2e-3,
                    phase: 0.0,
                }],
            };
            let e = simulate_span_envelope(&loose, &alone, kind, Some(n)).unwrap();
            let want = e.worst.max / 2e-3;
            assert!(
                (r.gain_mm_per_mm - want).abs() < 1e-4 * want.max(1.0),
                "{} order {}: {} vs {want}",
                t.span,
                r.order,
                r.gain_mm_per_mm
            );
        }
    }
}

/// A run of the orders (m, B_m [mm], φ_m [rad]) at 8000 kg: its maximum [m].
fn shape_max(s: &study::Study, shape: &[(f64, f64)]) -> f64 {
    let orders = shape
        .iter()
        .enumerate()
        .map(|(j, &(a, b))| Order {
            m: j as u32 + 1,
            amplitude: a.hypot(b) * 1e-3,
            phase: b.atan2(a),
        })
        .collect();
    simulate_cycle(
        s,
        &Case {
            payload: 8000.0,
            orders,
        },
        false,
    )
    .unwrap()
    .max_abs_midspan
}

/// Peak-to-peak of Σ a_m sin mθ + b_m cos mθ on 36 000 angles (the grid
/// misses the extremes by about (M·Δθ)²/8 of the amplitude, 1e-7 here).
fn peak_to_peak(shape: &[(f64, f64)]) -> f64 {
    let n = 36_000;
    let v: Vec<f64> = (0..n)
        .map(|i| {
            let th = std::f64::consts::TAU * i as f64 / n as f64;
            shape
                .iter()
                .enumerate()
                .map(|(j, &(a, b))| {
                    let (sn, cs) = ((j + 1) as f64 * th).sin_cos();
                    a * sn + b * cs
                })
                .sum::<f64>()
        })
        .collect();
    v.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - v.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// The TIR bound of eq. (62) on the reproduction study at 8000 kg, orders
/// 1–3, its own 10 modes: the worst shape of eq. (63) (a square wave of
/// 1 mm TIR, its orders 1–3), run as a wobble, reaches max F within 1e-6;
/// 40 random shapes of 1 mm TIR (random harmonics, and square waves of
/// random trigonometric polynomials) never exceed it; and it lies between
/// half the largest gain of one order (a pure sine of 1 mm TIR) and 2/π of
/// the all-orders worst case (the triangle inequality).
#[test]
fn the_tir_bound_is_reached_and_never_exceeded() {
    let s = reproduction();
    let case = Case {
        payload: 8000.0,
        orders: (1..=3).map(|m| Order::new(m, 1e-3)).collect(),
    };
    let (env, follow) = simulate_runout_bound(&s, &case, &[3]).unwrap();
    let (f, _) = follow.best[0];
    let (sc, cc) = &follow.columns[0];
    assert_eq!(sc.len(), 3);
    let worst = worst_shape(sc, cc);
    let reached = shape_max(&s, &worst);
    assert!((reached - f).abs() < 1e-6 * f, "worst shape {reached} vs bound {f}");
    let largest_alone = env.worst_per_order.iter().map(|p| p.max).fold(0.0, f64::max);
    assert!(f >= 0.5 * largest_alone * (1.0 - 1e-6), "{f} vs {largest_alone}");
    assert!(f <= std::f64::consts::FRAC_2_PI * env.worst.max * (1.0 + 1e-6));
    // Random shapes, scaled to 1 mm TIR.
    let z = {
        let mut x = 0x9E37_79B9_7F4A_7C15_u64;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    };
    let mut z = z;
    let mut largest = 0.0_f64;
    for k in 0..40 {
        let p: Vec<(f64, f64)> = (0..3).map(|_| (z(), z())).collect();
        let shape = if k % 2 == 0 {
            let pp = peak_to_peak(&p);
            p.iter().map(|&(a, b)| (a / pp, b / pp)).collect::<Vec<_>>()
        } else {
            let (a, b): (Vec<f64>, Vec<f64>) = p.iter().cloned().unzip();
            worst_shape(&a, &b)
        };
        let y = shape_max(&s, &shape);
        assert!(y <= f * (1.0 + 1e-6), "shape {k}: {y} above the bound {f}");
        largest = largest.max(y);
    }
    assert!(
        largest > 0.5 * f,
        "the random shapes should come near: {largest} vs {f}"
    );
}

/// `hoist run` on the small drum winder with `sensitivity_orders = 3`: the
/// report has a table per span under *Order sensitivity*, each with its
/// JSON and chart files by span, the JSON judging the governing load;
/// with EI and β given the drum winder's spans get no high-order terms.
#[test]
fn a_drum_winder_report_shows_both_span_tables() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("winder.toml");
    let text = common::small_winder_text(&[("[excitation]\n", "[excitation]\nsensitivity_orders = 3\n")]);
    std::fs::write(&path, &text).unwrap();
    let out = dir.path().join("out");
    let run = common::hoist_run(&path, &out);
    assert_eq!(run.status.code(), Some(0), "{}", String::from_utf8_lossy(&run.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let at = md.find("\n## Order sensitivity\n").expect("the section");
    let section = &md[at..];
    for (span, stem) in [("catenary", "catenary"), ("vertical rope", "vertical_rope")] {
        assert!(
            section.contains(&format!("\n### {span} (the governing load")),
            "{span}: {section}"
        );
        assert!(
            section.contains(&format!("(order_sensitivity_{stem}.svg)")),
            "{span} chart link"
        );
        for ext in ["json", "svg", "png"] {
            assert!(
                out.join(format!("order_sensitivity_{stem}.{ext}")).is_file(),
                "{stem}.{ext}"
            );
        }
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(format!("order_sensitivity_{stem}.json"))).unwrap())
                .unwrap();
        assert_eq!(j["span"], span);
        assert_eq!(j["rows"].as_array().unwrap().len(), 3);
        assert!(section.contains(&format!("{} kg", j["load_kg"].as_f64().unwrap())));
    }
    let stiff = text.replacen(
        "[model]\n",
        "[model]\nbending_stiffness_n_m2 = 2e4\nstiffness_damping_s = 1e-4\n",
        1,
    );
    let s = study::parse(&stiff, &common::study_path("p19-winding-hoist.toml")).unwrap();
    assert_eq!(s.high_order_terms(), hoist::model::catenary::HighOrderTerms::default());
}
