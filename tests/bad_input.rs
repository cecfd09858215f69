//! One malformed study per rule: each gives an error that names the file,
//! the field, the value and what is allowed, through the library and
//! through the binary (exit code 2, message on stderr). No panics.

mod common;

use common::{expect_refused as expect, friction_variant as variant};
use std::path::Path;
use std::process::Command;

#[test]
fn unknown_key() {
    expect(
        &variant("[rope]\n", "[rope]\ncolour = \"red\"\n"),
        &["unknown field `colour`", "line"],
    );
}

#[test]
fn negative_density() {
    expect(
        &variant("linear_density_kg_per_m = 7.706", "linear_density_kg_per_m = -3.2"),
        &["rope.linear_density_kg_per_m = -3.2", "must be a finite number > 0"],
    );
}

#[test]
fn zero_catenary_length() {
    expect(
        &variant("length_m = 43.88", "length_m = 0"),
        &["catenary.length_m = 0", "> 0"],
    );
}

#[test]
fn speed_at_or_above_wave_speed() {
    let t = variant("max_speed_m_per_s = 9.31", "max_speed_m_per_s = 120")
        .replace("acceleration_m_per_s2 = 0.7", "")
        .replace(
            "stage_durations_s = [13.3, 59.4, 13.3]",
            "stage_durations_s = [13.3, 0, 13.3]",
        )
        .replace(
            "initial_vertical_rope_length_m = 699",
            "initial_vertical_rope_length_m = 2000",
        );
    expect(
        &t,
        &["cycle.max_speed_m_per_s = 120", "transverse wave speed", "divergence"],
    );
}

#[test]
fn slack_rope() {
    let t = variant(
        "stage_durations_s = [13.3, 59.4, 13.3]",
        "stage_durations_s = [13.3, 59.4, 0.9]",
    );
    expect(&t, &["cycle.stage_durations_s = [13.3, 59.4, 0.9]", "slack", "below g"]);
}

#[test]
fn empty_order_list() {
    expect(
        &variant("amplitudes_mm = [1.0, 1.0, 1.0]", "amplitudes_mm = []"),
        &["excitation.amplitudes_mm = []", "at least one"],
    );
}

#[test]
fn all_amplitudes_zero() {
    expect(
        &variant("amplitudes_mm = [1.0, 1.0, 1.0]", "amplitudes_mm = [0, 0]"),
        &["excitation.amplitudes_mm", "> 0"],
    );
}

#[test]
fn negative_amplitude() {
    expect(
        &variant("amplitudes_mm = [1.0, 1.0, 1.0]", "amplitudes_mm = [1.0, -2.0]"),
        &["excitation.amplitudes_mm[1] = -2", "≥ 0"],
    );
}

#[test]
fn zero_modes() {
    expect(
        &variant("modes = 10", "modes = 0"),
        &["model.modes = 0", "from 1 to 200"],
    );
}

#[test]
fn wrong_type() {
    expect(
        &variant("modes = 10", "modes = \"ten\""),
        &["`model.modes` must be a whole number, not string \"ten\"", "line"],
    );
}

#[test]
fn string_for_a_number_names_the_unit() {
    expect(
        &variant("max_speed_m_per_s = 9.31", "max_speed_m_per_s = \"9.31\""),
        &[
            "`cycle.max_speed_m_per_s` must be a number in m/s",
            "without quotes",
            "line",
        ],
    );
}

#[test]
fn missing_section_names_its_keys() {
    let text = std::fs::read_to_string(common::study_path("p16-friction-hoist.toml")).unwrap();
    let start = text.find("\n[sheave]").unwrap() + 1;
    let end = start + text[start..].find("\n[").unwrap() + 1;
    let without = format!("{}{}", &text[..start], &text[end..]);
    expect(&without, &["the section [sheave] is missing", "`diameter_m`"]);
}

#[test]
fn unknown_tension_law() {
    expect(
        &variant("tension_law = \"top_of_vertical_rope\"", "tension_law = \"average\""),
        &["average", "top_of_vertical_rope", "conveyance_and_payload"],
    );
}

#[test]
fn unknown_accelerating_stage_method() {
    // The message names the line of the bad value.
    let line_of = |text: &str| {
        let n = text.lines().position(|l| l.starts_with("accelerating_stages")).unwrap() + 1;
        format!("line {n}")
    };
    let text = variant("rtol = 1e-8 ", "accelerating_stages = \"rk4\"\nrtol = 1e-8 ");
    expect(&text, &[&line_of(&text), "rk4", "time_stepping", "magnus"]);
    // The study as bundled, with its [uncertainty] section.
    let bundled = std::fs::read_to_string(common::study_path("p16-friction-hoist.toml")).unwrap();
    assert!(bundled.contains("\nseed = 2026"));
    let text = bundled.replacen("\nseed = 2026", "\nseed = 2026\naccelerating_stages = \"fast\"", 1);
    expect(&text, &[&line_of(&text), "fast", "time_stepping", "magnus"]);
}

#[test]
fn two_stage_durations() {
    expect(
        &variant(
            "stage_durations_s = [13.3, 59.4, 13.3]",
            "stage_durations_s = [13.3, 59.4]",
        ),
        &["cycle.stage_durations_s = [13.3, 59.4]", "three values"],
    );
}

#[test]
fn inconsistent_acceleration() {
    expect(
        &variant("acceleration_m_per_s2 = 0.7", "acceleration_m_per_s2 = 0.8"),
        &["cycle.acceleration_m_per_s2 = 0.8", "0.7000"],
    );
    // A mistyped speed is named beside the acceleration it contradicts.
    expect(
        &variant("max_speed_m_per_s = 9.31", "max_speed_m_per_s = 200"),
        &[
            "cycle.acceleration_m_per_s2 = 0.7",
            "cycle.max_speed_m_per_s / cycle.stage_durations_s[0] = 200 m/s / 13.3 s",
            "correct the one that is wrong",
        ],
    );
}

#[test]
fn vertical_rope_shorter_than_travel() {
    expect(
        &variant(
            "initial_vertical_rope_length_m = 699",
            "initial_vertical_rope_length_m = 600",
        ),
        &["cycle.initial_vertical_rope_length_m = 600", "676.837"],
    );
}

#[test]
fn damping_ratio_out_of_range() {
    expect(
        &variant("modal_damping_ratio = 0.0", "modal_damping_ratio = 1.5"),
        &["model.modal_damping_ratio = 1.5", "< 1"],
    );
}

#[test]
fn rtol_out_of_range() {
    expect(
        &variant("rtol = 1e-8", "rtol = 0.5"),
        &["solver.rtol = 0.5", "1e-13 to 1e-2"],
    );
}

#[test]
fn not_toml() {
    expect("this is not toml", &["expected"]);
}

#[test]
fn missing_file_is_an_io_error() {
    let err = hoist::study::load(Path::new("studies/no-such-study.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("no-such-study.toml"), "{err}");
}

#[test]
fn bad_command_line_values() {
    let study = common::study_path("p16-friction-hoist.toml");
    for (args, want) in [
        (vec!["--load-kg=-5"], "--load-kg = -5"),
        (vec!["--order", "4"], "--order = 4"),
        (vec!["--order", "x"], "not a wobble order"),
        (vec!["--amplitude-mm", "nan"], "--amplitude-mm = NaN"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_hoist"))
            .arg("simulate")
            .arg(&study)
            .args(&args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(want), "{args:?}: {stderr}");
    }
}

#[test]
fn load_that_slackens_the_catenary_is_rejected_before_integration() {
    // Valid for the study's own payload (20 t), but with --load-kg 0 the
    // catenary wave speed falls below the 80 m/s rope speed while
    // decelerating: the command-line load is checked like the study's.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fast.toml");
    let text = common::fast_hoist_text();
    std::fs::write(&path, text).unwrap();
    hoist::study::load(&path).expect("at 20 t the wave speed stays above 80 m/s");
    let out = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .args([
            "simulate",
            path.to_str().unwrap(),
            "--load-kg",
            "0",
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--load-kg 0") && stderr.contains("wave speed"),
        "{stderr}"
    );
}

#[test]
fn sweep_axis_upside_down() {
    expect(
        &variant("frequency_to_rad_per_s = 16", "frequency_to_rad_per_s = 0.5"),
        &[
            "sweep.frequency_to_rad_per_s = 0.5",
            "must be > sweep.frequency_from_rad_per_s = 1",
        ],
    );
}

#[test]
fn sweep_with_no_orders() {
    expect(
        &variant("orders = [1, 2, 3]", "orders = []"),
        &["sweep.orders = []", "at least one"],
    );
}

/// The P19 study with `from` replaced by `to` (which must occur).
fn winder_variant(from: &str, to: &str) -> String {
    let base = common::study_text("p19-winding-hoist.toml");
    assert!(base.contains(from), "base study lacks {from:?}");
    base.replacen(from, to, 1)
}

#[test]
fn catenary_angle_out_of_range() {
    expect(
        &winder_variant("angle_deg = 45", "angle_deg = 95"),
        &["catenary.angle_deg = 95", "must be ≥ 0 and < 90"],
    );
}

#[test]
fn vertical_rope_shorter_than_the_minimum() {
    expect(
        &winder_variant(
            "initial_vertical_rope_length_m = 1600",
            "initial_vertical_rope_length_m = 1590",
        ),
        &[
            "cycle.initial_vertical_rope_length_m = 1590",
            "shorten to 10.000 m",
            "minimum_vertical_rope_length_m = 20",
        ],
    );
}

#[test]
fn guided_conveyance_needs_a_guide_stiffness() {
    expect(
        &winder_variant("guide_stiffness_n_per_m = 5.8e5", ""),
        &[
            "conveyance.guide_stiffness_n_per_m = (missing)",
            "vertical.conveyance_end = \"guided\"",
        ],
    );
}

#[test]
fn vertical_modes_out_of_range() {
    expect(
        &winder_variant("modes = 60", "modes = 0"),
        &["vertical.modes = 0", "integer from 1 to 200"],
    );
}

#[test]
fn design_bounds_reversed() {
    let t = variant("[design]\n", "[design]\ncatenary_length_m = [50, 40]\n");
    expect(&t, &["design.catenary_length_m", "[50, 40]", "upper ≥ lower"]);
}

#[test]
fn design_order_without_amplitude() {
    let t = variant("[design]\n", "[design]\norders = [4]\n");
    expect(&t, &["design.orders[0]", "4", "non-zero excitation amplitude"]);
}

#[test]
fn remedy_order_without_amplitude() {
    let t = variant("orders = [2]\n", "orders = [4]\n");
    expect(
        &t,
        &["reference.remedy[0].orders[0]", "4", "non-zero excitation amplitude"],
    );
}

#[test]
fn remedy_of_an_unknown_source() {
    let t = variant(
        "source = \"P16\"\ndescription = \"P16 §3.2",
        "source = \"P99\"\ndescription = \"P16 §3.2",
    );
    expect(
        &t,
        &[
            "reference.remedy[0].source",
            "P99",
            "label of a [[reference.sources]] entry",
        ],
    );
}

#[test]
fn design_unknown_key() {
    let t = variant("[design]\n", "[design]\npreload_kg = [0, 1]\n");
    expect(&t, &["preload_kg"]);
}

#[test]
fn phase_samples_without_the_combined_case() {
    let t = variant("combined = true", "combined = false").replace("phase_samples = 8", "phase_samples = 3");
    expect(&t, &["sweep.phase_samples", "3", "combined"]);
}

#[test]
fn phase_out_of_range() {
    let t = variant(
        "amplitudes_mm = [1.0, 1.0, 1.0]",
        "amplitudes_mm = [1.0, 1.0, 1.0]\nphases_deg = [0, 400]",
    );
    expect(&t, &["excitation.phases_deg[1]", "400", "degrees"]);
}

#[test]
fn cycle_longer_than_an_hour() {
    let t = variant(
        "stage_durations_s = [13.3, 59.4, 13.3]",
        "stage_durations_s = [13.3, 1e9, 13.3]",
    )
    .replace(
        "initial_vertical_rope_length_m = 699",
        "initial_vertical_rope_length_m = 1e10",
    );
    expect(&t, &["cycle.stage_durations_s", "at most 3600 s"]);
}

/// `hoist.rope_tension_deviation_percent`: 0 ≤ d < 100, friction hoists,
/// and under a law that counts the rope's weight a rope imbalance whose
/// mismatch (docs/model.md eq. (54b)) stays within half the load step.
#[test]
fn rope_tension_deviation_out_of_range() {
    let base = common::study_text("p16-reproduction.toml");
    let line = "# rope_tension_deviation_percent = 10";
    assert!(base.contains(line));
    for (value, why) in [("-5", "0 ≤ d < 100"), ("100", "0 ≤ d < 100"), ("250", "0 ≤ d < 100")] {
        expect(
            &base.replacen(line, &format!("rope_tension_deviation_percent = {value}"), 1),
            &[&format!("hoist.rope_tension_deviation_percent = {value}"), why],
        );
    }
    // Under the physical study's top_of_vertical_rope law the tail rope
    // balances the head ropes, so eq. (54) holds within 0.47 kg; with an
    // unbalanced tail it misses by 231 kg, more than half the load step, and
    // the factors are cut into cells (eq. (54d)); beyond 15 cells (a 10 kg
    // step needs (46.2 − 0.1)/0.9 → 52, odd 53): refused.
    let physical = variant("[hoist]\n", "[hoist]\nrope_tension_deviation_percent = 10\n");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("balanced.toml");
    std::fs::write(&path, &physical).unwrap();
    assert!(hoist::study::load(&path).is_ok(), "a balanced tail takes the deviation");
    let line = "tail_linear_density_kg_per_m = 10.27";
    assert!(physical.contains(line));
    let unbalanced = physical.replacen(line, "tail_linear_density_kg_per_m = 8.0", 1);
    std::fs::write(&path, &unbalanced).unwrap();
    assert!(
        hoist::study::load(&path).is_ok(),
        "an unbalanced tail takes the deviation in cells"
    );
    let step = "load_step_kg = 50\n";
    assert!(unbalanced.contains(step));
    expect(
        &unbalanced.replacen(step, "load_step_kg = 10\n", 1),
        &[
            "hoist.rope_tension_deviation_percent = 10",
            "eq. (54b)",
            "53 tension-factor cells",
            "at most 15",
            "load step",
            "balance the tail ropes",
        ],
    );
    // Not for the single equivalent rope of a drum winder.
    expect(
        &winder_variant("[hoist]\n", "[hoist]\nrope_tension_deviation_percent = 5\n"),
        &["hoist.rope_tension_deviation_percent = 5", "drum winder"],
    );
}

/// `hoist.rope_tension_factors` (docs/model.md eq. (54e)): one per head
/// rope, 0 < f < 2, averaging 1; not with a deviation band; friction hoists.
#[test]
fn rope_tension_factors_out_of_range() {
    let field = "hoist.rope_tension_factors";
    let with = |f: &str| variant("[hoist]\n", &format!("[hoist]\nrope_tension_factors = {f}\n"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("measured.toml");
    std::fs::write(&path, with("[1.04, 0.97, 1.01, 0.98]")).unwrap();
    assert!(hoist::study::load(&path).is_ok(), "four factors averaging 1 are taken");
    expect(
        &with("[1.04, 0.96]"),
        &[field, "one factor per head rope", "hoist.head_ropes = 4, 2 given"],
    );
    expect(&with("[2.5, 0.5, 0.5, 0.5]"), &[field, "0 < f < 2 (2.5 is not)"]);
    expect(&with("[1.0, 1.0, -0.1, 2.1]"), &[field, "0 < f < 2 (-0.1 is not)"]);
    expect(
        &with("[1.10, 1.05, 1.02, 1.03]"),
        &[
            field,
            "average 1",
            "these average 1.0500",
            "divided by their mean they are",
        ],
    );
    expect(
        &with("[1.04, 0.97, 1.01, 0.98]").replacen("[hoist]\n", "[hoist]\nrope_tension_deviation_percent = 10\n", 1),
        &[field, "not both"],
    );
    expect(
        &winder_variant("[hoist]\n", "[hoist]\nrope_tension_factors = [1.0]\n"),
        &[field, "drum winder"],
    );
}

/// A missing study file is named once with its OS error, not once more as
/// a "caused by" line.
#[test]
fn missing_file_error_is_printed_once() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nope.toml");
    let out = Command::new(env!("CARGO_BIN_EXE_hoist"))
        .arg("check")
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("nope.toml"), "{stderr}");
    assert_eq!(stderr.matches("os error 2").count(), 1, "{stderr}");
}

/// The P19 study with `extra` as its whole `[design]` section.
fn winder_design(extra: &str) -> String {
    let base = common::without_section(&common::study_text("p19-winding-hoist.toml"), "design");
    format!("{base}\n[design]\n{extra}\n")
}

#[test]
fn winder_design_with_a_friction_key() {
    expect(
        &winder_design("added_preload_kg = [0, 1000]"),
        &[
            "design.added_preload_kg",
            "friction-hoist key",
            "design.sheave_height_m",
        ],
    );
}

#[test]
fn winder_design_bounds_reversed() {
    expect(
        &winder_design("sheave_height_m = [80, 40]"),
        &["design.sheave_height_m", "[80, 40]", "upper ≥ lower"],
    );
}

#[test]
fn winder_tolerance_variable_and_fixed_amplitudes() {
    expect(
        &winder_design("tolerance_mm = [1, 10]\nwobble_amplitudes_mm = [3]"),
        &["design.wobble_amplitudes_mm", "not both"],
    );
}

#[test]
fn winder_wobble_amplitude_negative() {
    expect(
        &winder_design("wobble_amplitudes_mm = [3, -1]"),
        &["design.wobble_amplitudes_mm[1] = -1", "> 0"],
    );
}

#[test]
fn winder_design_needs_the_linear_model() {
    let t =
        winder_design("sheave_distance_m = [40, 70]").replacen("longitudinal_modes = 0", "longitudinal_modes = 4", 1);
    expect(&t, &["vertical.longitudinal_modes = 4", "transverse-only"]);
}

#[test]
fn friction_design_with_a_sheave_position() {
    expect(
        &variant("[design]\n", "[design]\nsheave_distance_m = [40, 60]\n"),
        &["design.sheave_distance_m", "drum-winder key"],
    );
}

#[test]
fn fleet_angle_limit_without_a_drum_width() {
    expect(
        &winder_variant("[criteria]\n", "[criteria]\nmax_fleet_angle_deg = 1.5\n"),
        &["criteria.max_fleet_angle_deg = 1.5", "hoist.drum_rope_width_m"],
    );
}

#[test]
fn drum_width_on_a_friction_hoist() {
    expect(
        &variant("[hoist]\n", "[hoist]\ndrum_rope_width_m = 2\n"),
        &["hoist.drum_rope_width_m", "drum winders only"],
    );
}

/// A study name that would leave or hide the output folder is refused.
#[test]
fn a_name_that_leaves_the_output_folder() {
    for bad in ["..", ".", ".hidden", "../up", "a/b", ""] {
        expect(
            &variant("name = \"p16-friction-hoist\"", &format!("name = {bad:?}")),
            &["study.name", "must start with a letter or digit", "\"..\""],
        );
    }
}

/// `[cycle]` as travel, top speed and accelerations gives the same
/// trapezoid as the stage durations it implies: t₁ = v/a, t₃ = v/d and
/// t₂ = (s − v(t₁ + t₃)/2)/v (P16: 676.837 m at 9.31 m/s and 0.7 m/s² is
/// 13.3 / 59.4 / 13.3 s).
#[test]
fn a_cycle_from_travel_and_accelerations() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("travel.toml");
    let text = variant(
        "stage_durations_s = [13.3, 59.4, 13.3] # V: acceleration, constant speed, deceleration",
        "travel_m = 676.837",
    );
    std::fs::write(&path, &text).unwrap();
    let s = hoist::study::load(&path).unwrap();
    for (k, t) in [13.3, 59.4, 13.3].into_iter().enumerate() {
        assert!(
            (s.profile.durations()[k] - t).abs() < 1e-9 * t,
            "{:?}",
            s.profile.durations()
        );
    }
    // a different deceleration sets the last stage
    let s2 = text.replace(
        "travel_m = 676.837",
        "travel_m = 676.837\ndeceleration_m_per_s2 = 0.931",
    );
    std::fs::write(&path, &s2).unwrap();
    let s2 = hoist::study::load(&path).unwrap();
    assert!(
        (s2.profile.durations()[2] - 10.0).abs() < 1e-12,
        "{:?}",
        s2.profile.durations()
    );
    assert!((s2.profile.travel() - 676.837).abs() < 1e-9);
    // a travel too short to reach the speed names the speed it can reach:
    // √(2 · 100 · 0.7 · 0.7 / 1.4) = 8.367 m/s
    expect(
        &text.replace("travel_m = 676.837", "travel_m = 100"),
        &[
            "cycle.travel_m = 100",
            "is shorter than the 123.8 m",
            "at most 8.367 m/s",
        ],
    );
    expect(
        &text.replace("acceleration_m_per_s2 = 0.7 ", "# no acceleration "),
        &["cycle.acceleration_m_per_s2", "is required with cycle.travel_m"],
    );
    expect(
        &variant(
            "stage_durations_s = [13.3",
            "travel_m = 676.837\nstage_durations_s = [13.3",
        ),
        &["cycle.travel_m = 676.837", "not both"],
    );
    expect(
        &variant(
            "stage_durations_s = [13.3",
            "deceleration_m_per_s2 = 0.9\nstage_durations_s = [13.3",
        ),
        &["cycle.deceleration_m_per_s2 = 0.9", "disagrees with"],
    );
    // a tail rope needs its initial length (none without tail ropes)
    expect(
        &variant("initial_tail_rope_length_m = 14", "# no tail rope length"),
        &["cycle.initial_tail_rope_length_m", "required when hoist.tail_ropes > 0"],
    );
    // a cycle from travel that slackens the rope names the deceleration
    // that does it, not stage durations the file does not have
    expect(
        &text.replace("travel_m = 676.837", "travel_m = 676.837\ndeceleration_m_per_s2 = 12"),
        &["cycle.deceleration_m_per_s2 = 12", "the rope goes slack"],
    );
    // and one too long names the travel: 676.837 m at 0.15 m/s is 4512 s
    expect(
        &text.replacen("max_speed_m_per_s = 9.31 ", "max_speed_m_per_s = 0.15 ", 1),
        &["cycle.travel_m = 676.837", "at most 3600 s"],
    );
}

/// The design search's first grid must fit its evaluation budget: 9 × 9
/// catenary lengths × speeds and the study's design are 82 evaluations.
#[test]
fn a_design_grid_larger_than_its_budget() {
    expect(
        &variant(
            "[design]\n",
            "[design]\ncatenary_length_m = [35, 55]\nmax_speed_m_per_s = [8, 9]\nmax_evaluations = 50\n",
        ),
        &["design.max_evaluations = 50", "must be at least 82"],
    );
}

/// A resolution of zero is refused (the refinement would never end).
#[test]
fn a_zero_design_resolution() {
    expect(
        &variant(
            "[design]\n",
            "[design]\ncatenary_length_m = [35, 55]\nresolution_m = 0\n",
        ),
        &["design.resolution_m = 0", "> 0"],
    );
}

#[test]
fn sensitivity_orders_out_of_range() {
    expect(
        &variant("[excitation]\n", "[excitation]\nsensitivity_orders = 51\n"),
        &["excitation.sensitivity_orders = 51", "from 0 to 50"],
    );
}

#[test]
fn sensitivity_orders_on_a_drum_winder() {
    expect(
        &winder_variant("[excitation]\n", "[excitation]\nsensitivity_orders = 51\n"),
        &["excitation.sensitivity_orders = 51", "from 0 to 50"],
    );
}

#[test]
fn no_amplitudes_and_no_trace() {
    expect(
        &variant("amplitudes_mm = [1.0, 1.0, 1.0]", ""),
        &["excitation.amplitudes_mm = (missing)", "excitation.runout_trace"],
    );
}

/// The top speed is required unless a logged trip gives it.
#[test]
fn no_top_speed() {
    expect(
        &variant("max_speed_m_per_s = 9.31              # V", ""),
        &["cycle.max_speed_m_per_s = (missing)", "cycle.profile = \"trace\""],
    );
}
