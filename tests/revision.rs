//! `Study::revised`, the one way to change a validated study: a revision
//! means what the study-file field it stands for means (the revised study
//! runs like the edited file), a bad value is refused with the field, the
//! value and what is allowed, and the cross-field checks of a loaded study
//! run on every revised one.

mod common;

use hoist::Error;
use hoist::model::excitation::Order;
use hoist::solve::{Case, simulate_cycle};
use hoist::study::{self, Revision};

const NAME: &str = "p16-friction-hoist.toml";

fn invalid_field(r: hoist::Result<study::Study>) -> (String, String) {
    match r {
        Err(Error::Invalid { field, allowed, .. }) => (field, allowed),
        other => panic!("expected an invalid-value error, got {other:?}"),
    }
}

/// Catenary length, tail-rope density and damping set by revision give the
/// same cycle, to the bit, as the same values written into the study file.
#[test]
fn a_revision_runs_like_the_edited_file() {
    let base = common::study_with(NAME, &[]);
    let revised = base
        .revised([
            Revision::CatenaryLengthM(42.0),
            Revision::TailRopeDensityKgPerM(11.0),
            Revision::DampingRatio(0.004),
        ])
        .unwrap();
    let edited = common::study_with(
        NAME,
        &[
            ("catenary.length_m", Some(42.0.into())),
            ("rope.tail_linear_density_kg_per_m", Some(11.0.into())),
            ("model.modal_damping_ratio", Some(0.004.into())),
        ],
    );
    let case = Case {
        payload: 3000.0,
        orders: vec![Order::new(2, 1e-3), Order::new(3, 1e-3)],
    };
    let (a, b, own) = (
        simulate_cycle(&revised, &case, false).unwrap(),
        simulate_cycle(&edited, &case, false).unwrap(),
        simulate_cycle(&base, &case, false).unwrap(),
    );
    assert_eq!(a.max_abs_midspan.to_bits(), b.max_abs_midspan.to_bits());
    assert_eq!(a.time_of_max.to_bits(), b.time_of_max.to_bits());
    assert_ne!(
        a.max_abs_midspan, own.max_abs_midspan,
        "the revision must change the case"
    );
    // The study it was revised from is unchanged.
    assert_eq!(base.catenary_length, 43.88);
}

/// Each bad value is refused with the study-file field it stands for.
#[test]
fn bad_values_name_their_field() {
    let s = common::study_with(NAME, &[]);
    for (change, field) in [
        (Revision::CatenaryLengthM(-1.0), "catenary.length_m"),
        (Revision::CatenaryLengthM(f64::NAN), "catenary.length_m"),
        (Revision::DampingRatio(1.0), "model.modal_damping_ratio"),
        (Revision::Rtol(1e-20), "solver.rtol"),
        (Revision::Modes(0), "model.modes"),
        (Revision::Modes(study::MAX_REVISED_MODES + 1), "model.modes"),
        (Revision::MaxSpeedMPerS(500.0), "cycle.max_speed_m_per_s"),
        (Revision::SweepLoadsKg(vec![]), "sweep.load_from_kg"),
        (Revision::SweepOrders(vec![0]), "sweep.orders"),
        (Revision::RopeTensionFactor(0.0), "hoist.rope_tension_factors"),
        (Revision::EqualAmplitudesM(-1e-3), "excitation.amplitudes_mm"),
        // The vertical rope (699 m less the travel at the end of the lift)
        // would end shorter than 0 m.
        (
            Revision::SheaveRaiseM(-30.0),
            "cycle.initial_vertical_rope_length_m (with the sheave's rise)",
        ),
    ] {
        let (got, allowed) = invalid_field(s.revised([change.clone()]));
        assert_eq!(got, field, "{change:?}");
        assert!(!allowed.is_empty());
    }
    // A preload that leaves no conveyance mass.
    let (got, _) = invalid_field(s.revised([Revision::AddedMassKg(-s.ropes.conveyance_mass)]));
    assert!(got.starts_with("conveyance.self_mass_kg"), "{got}");
}

/// A change that passes its own field's check but leaves the study invalid
/// as a whole is refused by the cross-field checks: at 0.1 m/s the cycle
/// lasts about 7000 s, beyond the longest cycle a study may have.
#[test]
fn revised_studies_pass_the_cross_field_checks() {
    let s = common::study_with(NAME, &[]);
    let (field, allowed) = invalid_field(s.revised([Revision::MaxSpeedMPerS(0.1)]));
    assert_eq!(field, "cycle.stage_durations_s");
    assert!(allowed.contains("3600"), "{allowed}");
}
