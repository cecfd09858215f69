//! The friction-hoist design search (docs/model.md eq. (50a)) against
//! answers it does not compute itself: the cheapest escape that a direct
//! scan of load sweeps finds, and designs that pass the amplitude but break
//! a rope-tension limit, which it must never recommend.

mod common;

use hoist::analysis::design::{criterion_study, from_study};
use hoist::optimize::design::{Design, DesignStatus, apply};
use hoist::study::Revision;

/// The coarse reproduction study with a `[design]` section and, if given,
/// its permitted static tension replaced, loaded from a file in `dir`.
fn designed(dir: &std::path::Path, criteria: &str, design: &str) -> hoist::study::Study {
    hoist::study::load(&common::designed_reproduction(dir, criteria, design)).unwrap()
}

/// Order 2 alone at 50 mm with the catenary length the only variable:
/// P16's lower catenary (43.88 m) resonates with order 2 inside the
/// payload range, and shortening it raises f₁ ∝ 1/L_c until the crossing
/// leaves the range. The cheapest escape (the passing length nearest
/// 43.88 m, J = |ΔL_c|) is found here by direct load sweeps of the
/// criterion (0–20 t every 500 kg, the study's solver) every 0.125 m
/// outward from 43.88 m on both sides. The search, refined to 0.25 m,
/// must land within its resolution of that answer, and the direct sweep
/// at its length must pass.
#[test]
fn the_search_finds_the_escape_a_direct_scan_finds_to_its_resolution() {
    let dir = tempfile::tempdir().unwrap();
    let (resolution, step, thr) = (0.25, 0.125, 50.0);
    let s = designed(
        dir.path(),
        "",
        "catenary_length_m = [38, 46]\nthresholds_mm = [50]\norders = [2]\nresolution_m = 0.25\nload_step_kg = 500\n",
    );
    let l0 = s.catenary_length;
    let c = criterion_study(&s, &[2])
        .unwrap()
        .revised([Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 20000.0, 500.0))])
        .unwrap();
    let base = hoist::optimize::design::Space::from_study(&s).baseline;
    let direct = |l: f64| {
        let at = apply(
            &c,
            &Design {
                catenary_length_m: l,
                ..base
            },
        )
        .unwrap();
        hoist::sweep::load::run(&at, true, &hoist::sweep::Silent)
            .iter()
            .map(|r| r.max_abs_midspan_mm.unwrap())
            .fold(f64::MIN, f64::max)
    };
    assert!(direct(l0) > thr, "the study's design must fail order 2 at 50 mm");
    // The direct scan: the first passing length on each side.
    let first_passing = |sign: f64, bound: f64| {
        (1..)
            .map(|k| l0 + sign * step * k as f64)
            .take_while(|l| sign * (bound - l) >= -1e-9)
            .find(|&l| direct(l) <= thr)
    };
    let scanned: Vec<f64> = [first_passing(-1.0, 38.0), first_passing(1.0, 46.0)]
        .into_iter()
        .flatten()
        .collect();
    let escape = scanned.iter().map(|l| (l - l0).abs()).fold(f64::INFINITY, f64::min);
    assert!(escape.is_finite(), "the scan found no escape within the bounds");

    let searches = from_study(&s, &hoist::sweep::Silent).unwrap();
    let r = searches.design.iter().find(|r| r.threshold_mm == thr).unwrap();
    assert_eq!(r.status, DesignStatus::Resolved, "{:?}", r.binding_constraint);
    let best = r.best.as_ref().unwrap();
    let l = best.design.catenary_length_m;
    let moved = (l - l0).abs();
    assert!(
        moved <= escape + resolution + 1e-9 && moved >= escape - step - 1e-9,
        "search moved {moved} m (to {l} m); the direct scan's escape is {escape} m"
    );
    let check = direct(l);
    assert!(check <= thr, "the direct sweep at the search's {l} m gives {check} mm");
    assert!(
        (best.worst_mm.unwrap() / check - 1.0).abs() < 1.5e-6,
        "the search's worst case {:?} vs the direct sweep's {check}",
        best.worst_mm
    );
}

/// A search whose cheapest amplitude escapes break the permitted static
/// tension (830 kN on the side total: +4000 kg of preload gives 837.7 kN;
/// the catenary length costs 10 per metre, so preload is the cheap lever):
/// those designs are evaluated, found infeasible with the constraint named,
/// and the recommended design keeps every tension constraint.
#[test]
fn a_design_that_breaks_a_tension_limit_is_never_recommended() {
    let dir = tempfile::tempdir().unwrap();
    let thr = 50.0;
    let s = designed(
        dir.path(),
        "permitted_static_tension_n = 830e3",
        "added_preload_kg = [0, 20000]\ncatenary_length_m = [38, 50]\nthresholds_mm = [50]\norders = [2]\n\
         load_step_kg = 1000\ncontour_points = 5\nresolution_m = 0.25\ncost_per_m_catenary = 10\n",
    );
    let searches = from_study(&s, &hoist::sweep::Silent).unwrap();
    let r = searches.design.iter().find(|r| r.threshold_mm == thr).unwrap();
    assert_eq!(r.status, DesignStatus::Resolved, "{:?}", r.binding_constraint);
    let best = r.best.as_ref().unwrap();
    assert!(best.feasible && best.worst_mm.unwrap() <= thr);
    let constraints = &best.tension.as_ref().unwrap().constraints;
    assert!(
        !constraints.is_empty() && constraints.iter().all(|c| c.passes),
        "{constraints:?}"
    );
    // The constraint acted: cheaper designs passed the amplitude but broke it.
    let broken: Vec<_> = r
        .history
        .iter()
        .filter(|e| e.worst_mm.is_some_and(|w| w <= thr) && !e.feasible && e.cost < best.cost)
        .collect();
    assert!(!broken.is_empty(), "no cheaper design broke the tension limit");
    for e in broken {
        let binding = e.binding.as_deref().unwrap_or_default();
        assert!(binding.starts_with("static_tension_side_total"), "{binding}");
        let t = e.tension.as_ref().unwrap();
        assert!(t.constraints.iter().any(|c| !c.passes));
    }
    // The recommended preload is the confirmation's (re-solved on the
    // sweep's load grid): the best design above is evaluated at it, so it
    // is that preload that keeps the limit.
    let confirmed = r.confirmation.as_ref().unwrap();
    assert!(confirmed.within_threshold);
    assert_eq!(confirmed.added_preload_kg, Some(best.design.added_preload_kg));
}
