//! Rope-tension criteria (issue 5, item 2) on the P16 hoist against the
//! numbers of physics.md §2.3–2.4: 213.88 kN per rope at full load,
//! 240.13 kN after +10 000 kg, 798.5 → 896.5 kN total static tension on the
//! heavy side, and a static difference M_l·g = 196 kN that the preload does
//! not change. Rule provenance and misuse of the criteria keys.

mod common;

use hoist::limits::check;

fn with_criteria(extra: &str) -> Result<hoist::study::Study, hoist::Error> {
    // The bundled limits are replaced by the test's.
    let text = common::replace_tension_criteria(&common::study_text("p16-reproduction.toml"), extra);
    hoist::study::parse(&text, std::path::Path::new("p16-test.toml"))
}

#[test]
fn p16_tensions_match_the_published_and_computed_values() {
    let s = with_criteria(
        "permitted_static_tension_n = 900e3\nstatic_tension_reading = \"both\"\npermitted_static_tension_difference_n = 250e3",
    )
    .unwrap();
    let before = check(&s, 0.0);
    let after = check(&s, 10_000.0);
    assert!(
        (before.max_rope_tension_n / 1e3 - 213.88).abs() < 0.02,
        "{}",
        before.max_rope_tension_n
    );
    assert!(
        (after.max_rope_tension_n / 1e3 - 240.13).abs() < 0.02,
        "{}",
        after.max_rope_tension_n
    );
    assert!(
        (before.side_static_total_n / 1e3 - 798.5).abs() < 0.1,
        "{}",
        before.side_static_total_n
    );
    assert!(
        (after.side_static_total_n / 1e3 - 896.5).abs() < 0.1,
        "{}",
        after.side_static_total_n
    );
    // Nearly balanced tail (ρ_t' = 0.75 × 10.27 = 7.7025 against ρ = 7.706):
    // the difference is the payload's weight plus 4·(ρ − ρ_t')·677 m·g ≈ 93 N.
    let imbalance = 4.0 * (7.706 - 0.75 * 10.27) * (699.0 - 22.0) * 9.8;
    assert!(
        (before.static_difference_n - 20_000.0 * 9.8 - imbalance).abs() < 5.0,
        "{}",
        before.static_difference_n
    );
    assert!((after.static_difference_n - before.static_difference_n).abs() < 1e-6);
    // Both readings of 900 kN are reported and pass, the total barely.
    let total = after.get("static_tension_side_total").unwrap();
    let rope = after.get("static_tension_per_rope").unwrap();
    assert!(total.passes && rope.passes);
    assert!(total.margin < 4.0 && total.margin > 3.0, "{total:?}");
    assert!(rope.margin > 600.0);
    // +12 000 kg breaks the total reading and names it.
    let more = check(&s, 12_000.0);
    assert_eq!(more.violated().map(|c| c.name), Some("static_tension_side_total"));
}

#[test]
fn safety_factor_rule_is_evaluated_at_the_suspended_length_and_marked_unverified() {
    let s =
        with_criteria("rope_minimum_breaking_force_n = 1.5e6\nsafety_factor_rule = \"cn-friction-material\"").unwrap();
    let c = check(&s, 0.0);
    let h = c.suspended_length_m;
    assert!((h - 699.0).abs() < 1e-9);
    let sf = c.get("rope_safety_factor").unwrap();
    assert!((sf.limit - (7.2 - 0.0005 * 699.0)).abs() < 1e-12);
    assert!((sf.value - 1.5e6 / c.max_rope_tension_n).abs() < 1e-12);
    assert!(sf.unverified_rule);
    assert!(sf.passes, "{sf:?}");
    // More preload lowers the factor below the rule: the violation is named.
    let heavy = check(&s, 20_000.0);
    assert!(!heavy.passes());
    assert_eq!(heavy.violated().unwrap().name, "rope_safety_factor");
    // A given factor is not a rule.
    let given = with_criteria("rope_minimum_breaking_force_n = 1.5e6\nrequired_safety_factor = 8").unwrap();
    let g = check(&given, 0.0);
    assert!(!g.get("rope_safety_factor").unwrap().unverified_rule);
    assert!(!g.passes());
}

#[test]
fn misused_criteria_keys_are_errors_naming_the_field() {
    let cases = [
        (
            "safety_factor_rule = \"cn-friction-material\"",
            "criteria.rope_minimum_breaking_force_n",
        ),
        (
            "rope_minimum_breaking_force_n = 1.5e6",
            "criteria.rope_minimum_breaking_force_n",
        ),
        (
            "rope_minimum_breaking_force_n = 1.5e6\nsafety_factor_rule = \"no-such\"",
            "cn-friction-material",
        ),
        (
            "rope_minimum_breaking_force_n = 1.5e6\nsafety_factor_rule = \"cn-drum-material\"",
            "drum_winder",
        ),
        (
            "rope_minimum_breaking_force_n = 1.5e6\nsafety_factor_rule = \"cn-friction-material\"\nrequired_safety_factor = 7",
            "not both",
        ),
        ("rope_minimum_breaking_force_n = -1\nrequired_safety_factor = 7", "> 0"),
        ("static_tension_reading = \"per_rope\"", "permitted_static_tension_n"),
        (
            "permitted_static_tension_n = 900e3\nstatic_tension_reading = \"sideways\"",
            "static_tension_reading",
        ),
        (
            "permitted_static_tension_difference_n = 0",
            "criteria.permitted_static_tension_difference_n",
        ),
    ];
    for (extra, expect) in cases {
        let e = with_criteria(extra)
            .err()
            .unwrap_or_else(|| panic!("accepted: {extra}"))
            .to_string();
        assert!(e.contains(expect), "{extra}: {e}");
    }
}
