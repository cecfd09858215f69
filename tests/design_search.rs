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
    assert!(r.seeds.is_empty(), "the grid passes: no seed is needed");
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

/// The seeds of the search are the lengths where a crossing sits on an
/// edge of the judged load range. Checked against the resonance map, which
/// finds crossings by sampling f_n against load on its own grid: at the
/// length of the constant-speed seed of order 2 and mode 1 at 20 000 kg,
/// the map's load crossing of that pair lies at 20 000 kg, and at the
/// seed of the band edge f/f₁ = 1.05 the map's margin band ends there; the
/// closed form L* = n(c² − V²)/(2c·f_m) (eq. (21)) at the seed's own
/// tension gives the seed's length.
#[test]
fn the_seeds_are_where_a_crossing_meets_the_edge_of_the_load_range() {
    use hoist::analysis::design_seeds;
    use hoist::optimize::design::{Space, Variable};
    let s = common::study_with("p16-reproduction.toml", &[]);
    let ds = criterion_study(&s, &[])
        .unwrap()
        .revised([Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 20000.0, 200.0))])
        .unwrap();
    let space = Space {
        variables: vec![(Variable::CatenaryLength, (35.0, 55.0))],
        baseline: Space::from_study(&s).baseline,
    };
    let seeds = design_seeds::friction(&ds, &space, &[9], &[0.05]);
    let find = |load: f64, ratio: f64| {
        seeds
            .iter()
            .find(|x| {
                (x.order, x.mode, x.stage, x.load_kg) == (2, 1, "constant speed", load)
                    && (x.ratio - ratio).abs() < 1e-12
            })
            .unwrap_or_else(|| panic!("no seed at {load} kg, ratio {ratio}: {seeds:?}"))
    };
    let at = find(20000.0, 1.0).at[0];
    let st = s.revised([Revision::CatenaryLengthM(at)]).unwrap();
    let (c2, v) = hoist::sweep::frequency::operating_point(&st, 20000.0);
    let f_m = 2.0 * st.profile.max_speed() / (2.0 * std::f64::consts::PI * st.sheave_radius);
    let closed = (c2 - v * v) / (2.0 * c2.sqrt() * f_m);
    assert!((closed - at).abs() < 0.003, "closed form {closed} m vs seed {at} m");
    let map = hoist::sweep::resonance::map(&st);
    let crossing = map
        .crossings
        .iter()
        .find(|c| (c.order, c.mode, c.axis) == (2, 1, "load"))
        .expect("the map's crossing of order 2 with mode 1");
    assert!((crossing.value - 20000.0).abs() < 50.0, "{crossing:?}");
    let band_edge = find(20000.0, 1.05).at[0];
    let map = hoist::sweep::resonance::map(&s.revised([Revision::CatenaryLengthM(band_edge)]).unwrap());
    let crossing = map
        .crossings
        .iter()
        .find(|c| (c.order, c.mode, c.axis) == (2, 1, "load"))
        .expect("the map's crossing of order 2 with mode 1");
    assert!((crossing.band.0 - 20000.0).abs() <= 50.0, "{crossing:?}");
    // every seed lies inside the bounds, no two closer than the resolution
    assert!(seeds.iter().all(|x| (35.0..=55.0).contains(&x.at[0])));
    for (i, a) in seeds.iter().enumerate() {
        for b in &seeds[i + 1..] {
            assert!((a.at[0] - b.at[0]).abs() >= 0.05, "{a:?} and {b:?}");
        }
    }
    // the governing criterion judges orders 1–3 (order 3 meets mode 1 or 2
    // inside the bounds); narrowed to order 2, only order 2 seeds
    assert!(seeds.iter().any(|x| x.order == 3), "{seeds:?}");
    let narrowed = criterion_study(&s, &[2])
        .unwrap()
        .revised([Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 20000.0, 200.0))])
        .unwrap();
    let only = design_seeds::friction(&narrowed, &space, &[9], &[0.05]);
    assert!(!only.is_empty() && only.iter().all(|x| x.order == 2), "{only:?}");
    let edge = find(0.0, 1.0).at[0];
    assert!(
        edge < at,
        "the crossing enters the range at 0 kg ({edge} m) before it leaves it at 20 t ({at} m)"
    );
}

/// A box where nothing passes (order 2 alone at 50 mm, no preload, the
/// catenary length within 42.5–45.5 m, where the crossing stays inside the
/// payload range): the grid holds no passing design, so the crossing-edge
/// seeds are evaluated before the search says that nothing passes, and
/// each one is among the evaluated designs. (A search whose grid passes
/// evaluates none: the first test above checks it.)
#[test]
fn a_grid_without_a_passing_design_evaluates_the_seeds() {
    let dir = tempfile::tempdir().unwrap();
    let s = designed(
        dir.path(),
        "",
        "catenary_length_m = [42.5, 45.5]\nthresholds_mm = [50]\norders = [2]\nresolution_m = 0.5\nload_step_kg = 1000\ncontour_points = 5\n",
    );
    let searches = from_study(&s, &hoist::sweep::Silent).unwrap();
    let r = searches.design.iter().find(|r| r.threshold_mm == 50.0).unwrap();
    assert_eq!(r.status, DesignStatus::InfeasibleWithinBounds);
    assert!(!r.seeds.is_empty());
    for seed in &r.seeds {
        let l = seed.at[0].clamp(42.5, 45.5);
        assert!(
            r.history.iter().any(|e| e.design.catenary_length_m == l),
            "seed at {l} m not evaluated"
        );
        assert_eq!(seed.order, 2);
    }
}
