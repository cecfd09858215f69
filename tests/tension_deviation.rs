//! Rope-to-rope tension deviation (docs/model.md eqs. (53)–(54)): the
//! worst-rope rows of the load sweep come from equivalent payloads (eq. (54));
//! they are checked against runs of the catenary model whose tension is
//! scaled by the rope's factor directly (eq. (53)), an independent route
//! through the model.

mod common;

use hoist::model::excitation::Order;
use hoist::solve::Case;
use hoist::solve::envelope::simulate_envelope;
use hoist::study::{Revision, Study, deviation};
use hoist::sweep::{Silent, load};

fn study(percent: u32) -> Study {
    let text = common::study_text("p16-reproduction.toml").replace(
        "# rope_tension_deviation_percent = 10",
        &format!("rope_tension_deviation_percent = {percent}"),
    );
    from_text(&text)
}

/// The physical P16 study (`top_of_vertical_rope`: the rope's own weight
/// in the catenary tension) with a deviation of `percent`.
fn physical(percent: u32) -> Study {
    let text = common::study_text("p16-friction-hoist.toml").replacen(
        "[hoist]\n",
        &format!("[hoist]\nrope_tension_deviation_percent = {percent}\n"),
        1,
    );
    from_text(&text)
}

fn from_text(text: &str) -> Study {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("deviation.toml");
    std::fs::write(&path, text).unwrap();
    hoist::study::load(&path).unwrap()
}

/// The load sweep of order `m` alone at 1 mm on `from`–`to` every 250 kg.
fn sweep_near(s: Study, from: f64, to: f64, m: u32) -> (Study, Vec<hoist::sweep::load::LoadRow>) {
    let s = s
        .revised([
            Revision::SweepLoadsKg(hoist::grid::uniform(from, to, 250.0)),
            Revision::SweepOrders(vec![m]),
            Revision::SweepAmplitudesM(vec![1e-3]),
        ])
        .unwrap();
    let rows = load::run(&s, true, &Silent);
    (s, rows)
}

/// The tension factor `f` of a worst-rope row at `load` [kg] is within the
/// ±10 % band rounded outward to the 250 kg grid: at most one load step of
/// the carried mass beyond 1 ± d (docs/model.md eq. (54d)).
fn in_band(s: &Study, load: f64, f: f64) -> bool {
    let step = 1.1 * 250.0 / (deviation::carried_mass(s) + load);
    (0.9 - step - 1e-12..=1.1 + step + 1e-12).contains(&f)
}

/// The worst order-2 amplitude of a rope whose tension is f × the mean at
/// `load` [kg], from the model with the tension scaled (eq. (53)) [mm].
fn with_factor(s: &Study, load: f64, f: f64) -> f64 {
    with_factor_of_order(s, load, f, 2)
}

/// The same for order `m`.
fn with_factor_of_order(s: &Study, load: f64, f: f64, m: u32) -> f64 {
    let t = s.revised([Revision::RopeTensionFactor(f)]).unwrap();
    let case = Case {
        payload: load,
        orders: vec![Order::new(m, 1e-3)],
    };
    simulate_envelope(&t, &case, &[]).unwrap().worst_per_order[0].max * 1e3
}

/// The largest response of order `m` at `load` over the factors
/// [0.9, 1.1] scanned five times finer than a 250 kg grid (the factor step
/// of 50 kg of the carried mass `carried` + `load`) [mm].
fn finer_factor_scan(s: &Study, load: f64, carried: f64, m: u32) -> f64 {
    let step = 250.0 / 5.0 / (carried + load);
    let n = (0.2 / step).floor() as usize;
    (0..=n)
        .map(|k| with_factor_of_order(s, load, 0.9 + k as f64 * step, m))
        .fold(0.0, f64::max)
}

/// Near the order-2 resonance (2000–4000 kg, 250 kg grid, ±10 %): each
/// worst-rope row equals a run at its reported factor, is never below the
/// mean rope, and no factor of a scan at the grid's own resolution nor at
/// five times finer beats it by more than the solver and grid allow.
#[test]
fn worst_rope_rows_match_runs_with_scaled_tension() {
    let (s, rows) = sweep_near(study(10), 2000.0, 4000.0, 2);
    assert_eq!(
        rows.len(),
        2 * s.sweep.loads.len(),
        "one nominal and one worst-rope row per load"
    );
    let mc = s.ropes.conveyance_mass;
    for &l in &[2000.0, 3000.0, 4000.0] {
        let nominal = rows.iter().find(|r| r.load_kg == l && r.order == "2").unwrap();
        let rope = rows.iter().find(|r| r.load_kg == l && r.order == "2/rope").unwrap();
        let (v, f) = (rope.max_abs_midspan_mm.unwrap(), rope.tension_factor.unwrap());
        assert!(
            v >= nominal.max_abs_midspan_mm.unwrap(),
            "{l} kg: rope {v} below nominal"
        );
        assert!(in_band(&s, l, f), "{l} kg: factor {f}");
        let direct = with_factor(&s, l, f);
        assert!(
            (direct / v - 1.0).abs() < 1e-6,
            "{l} kg: run at f = {f}: {direct} vs row {v}"
        );
        // A scan of the factors five times finer than the load grid.
        let finest = finer_factor_scan(&s, l, mc, 2);
        assert!(
            finest <= v * 1.02,
            "{l} kg: a finer factor scan reaches {finest} against {v}"
        );
        println!(
            "{l} kg: nominal {:.3} mm, worst rope {v:.3} mm at f = {f:.4}, 5x finer factor scan {finest:.3} mm",
            nominal.max_abs_midspan_mm.unwrap()
        );
    }
}

/// The window of eq. (54) is what the rope factors span: its ends carry
/// (1 ± d) × the mean tension.
#[test]
fn window_ends_carry_the_extreme_factors() {
    let s = study(5);
    let mc = s.ropes.conveyance_mass;
    let (lo, hi) = deviation::window(&s, 3000.0);
    assert!(((mc + lo) / (mc + 3000.0) - 0.95).abs() < 1e-12);
    assert!(((mc + hi) / (mc + 3000.0) - 1.05).abs() < 1e-12);
}

/// The per-rope tension criteria read the heaviest rope, (1 + d) × the
/// mean; the side totals (and so the slip factors) stay the mean's.
#[test]
fn heaviest_rope_carries_the_per_rope_criteria() {
    let equal = hoist::limits::check(&study(0), 0.0);
    let spread = hoist::limits::check(&study(10), 0.0);
    let r = spread.max_static_rope_tension_n / equal.max_static_rope_tension_n;
    assert!((r - 1.1).abs() < 1e-12, "{r}");
    assert!((spread.max_rope_tension_n / equal.max_rope_tension_n - 1.1).abs() < 1e-12);
    assert_eq!(spread.side_static_total_n, equal.side_static_total_n);
    assert_eq!(spread.slip_factor_static, equal.slip_factor_static);
    let per_rope = |c: &hoist::limits::TensionCheck| {
        c.constraints
            .iter()
            .find(|k| k.name == "static_tension_per_rope")
            .map(|k| k.value)
            .unwrap()
    };
    assert!((per_rope(&spread) / per_rope(&equal) - 1.1).abs() < 1e-12);
}

/// Under `top_of_vertical_rope` the rope's weight scales with the factor
/// too: eq. (54) with the hanging rope mass at mid-travel W_m gives the
/// rope's tension exactly at mid-travel and within the mass of eq. (54b)
/// elsewhere, checked on the tension law itself.
#[test]
fn physical_equivalent_payload_carries_the_rope_tension() {
    let s = physical(10);
    let (load, f) = (3000.0, 1.08);
    let eq = deviation::equivalent_load(&s, load, f);
    let miss = deviation::mismatch_mass(&s);
    let r = &s.ropes;
    // The bound by hand: d |n_t ρ_t − n_h ρ| s/2.
    let by_hand =
        0.1 * (f64::from(r.tail_ropes) * r.rho_tail - f64::from(r.head_ropes) * r.rho).abs() * 0.5 * s.profile.travel();
    assert!((miss - by_hand).abs() < 1e-12 && miss > 0.0 && miss < 1.0, "{miss} kg");
    let mut rope = r.clone();
    rope.tension_factor = f;
    let g = r.g;
    let travel = s.profile.travel();
    for (i, frac) in [0.0, 0.25, 0.5, 0.75, 1.0].into_iter().enumerate() {
        let k = hoist::model::motion::Kinematics {
            s: frac * travel,
            v: 0.0,
            a: 0.0,
        };
        let worst = rope.catenary_tension(s.tension_law, load, &k);
        let mean = r.catenary_tension(s.tension_law, eq, &k);
        let off_kg = (worst - mean).abs() / g * f64::from(r.head_ropes);
        if i == 2 {
            assert!(off_kg < 1e-6, "mid-travel: {off_kg} kg");
        }
        // |f − 1| / d of the bound, which is reached at the ends.
        assert!(
            off_kg <= miss * 0.8 + 1e-9,
            "at {frac} of the travel: {off_kg} kg against {miss} kg"
        );
    }
}

/// Near the physical study's order-3 resonance (27–30 t, 250 kg grid,
/// ±10 %): each worst-rope row agrees with a run of the model with the
/// rope's tension scaled directly (eq. (53)) at its reported factor,
/// within what the mass of eq. (54b) can move the response (bounded from
/// the slope between the neighbouring grid loads); no row is below the
/// mean rope; a factor scan five times finer than the grid does not beat
/// it by more than the grid allows.
#[test]
fn physical_worst_rope_rows_match_runs_with_scaled_tension() {
    let (s, rows) = sweep_near(physical(10), 27_000.0, 30_000.0, 3);
    assert_eq!(rows.len(), 2 * s.sweep.loads.len());
    let miss = deviation::mismatch_mass(&s);
    let carried = deviation::carried_mass(&s);
    let nominal_at = |l: f64| {
        rows.iter()
            .find(|r| r.load_kg == l && r.order == "3")
            .and_then(|r| r.max_abs_midspan_mm)
    };
    for &l in &[27_000.0, 28_500.0, 30_000.0] {
        let nominal = nominal_at(l).unwrap();
        let rope = rows.iter().find(|r| r.load_kg == l && r.order == "3/rope").unwrap();
        let (v, f) = (rope.max_abs_midspan_mm.unwrap(), rope.tension_factor.unwrap());
        assert!(v >= nominal, "{l} kg: rope {v} below nominal {nominal}");
        assert!(in_band(&s, l, f), "{l} kg: factor {f}");
        let direct = with_factor_of_order(&s, l, f, 3);
        // The equivalent payload's own neighbours on the extended grid give
        // the response's slope per kg; the mismatch moves it by at most
        // slope × mass (doubled for the curvature), plus the solver's 1e-6.
        let eq = deviation::equivalent_load(&s, l, f);
        let (below, above) = (
            with_factor_of_order(&s, eq - 250.0, 1.0, 3),
            with_factor_of_order(&s, eq + 250.0, 1.0, 3),
        );
        let slope = (above - below).abs() / 500.0;
        let allowed = 2.0 * slope * miss + 1e-6 * v;
        assert!(
            (direct - v).abs() <= allowed,
            "{l} kg: run at f = {f}: {direct} vs row {v} (allowed {allowed})"
        );
        let finest = finer_factor_scan(&s, l, carried, 3);
        assert!(
            finest <= v * 1.02,
            "{l} kg: a finer factor scan reaches {finest} against {v}"
        );
        println!(
            "{l} kg: nominal {nominal:.3} mm, worst rope {v:.3} mm at f = {f:.4} (direct {direct:.4}), 5x finer factor scan {finest:.3} mm; mismatch {miss:.3} kg"
        );
    }
}

/// The physical study with its tail ropes `tail_kg_per_m` each (10.27 is
/// balanced) and a deviation of `percent`.
fn unbalanced(percent: u32, tail_kg_per_m: f64) -> Study {
    let text = common::study_text("p16-friction-hoist.toml")
        .replacen(
            "[hoist]\n",
            &format!("[hoist]\nrope_tension_deviation_percent = {percent}\n"),
            1,
        )
        .replacen(
            "tail_linear_density_kg_per_m = 10.27",
            &format!("tail_linear_density_kg_per_m = {tail_kg_per_m}"),
            1,
        );
    from_text(&text)
}

/// A tail rope far from balance (3 × 12 kg/m against 4 × 7.706 kg/m): the
/// equivalent payloads of eq. (54) alone would miss a rope's tension by
/// 175 kg at ±10 % (eq. (54b)), more than half the 250 kg load step, so the
/// factors are cut into 3 cells (eq. (54d)). Near the order-3 resonance each
/// worst-rope row agrees with a run of the model with the rope's tension
/// scaled directly (eq. (53)) at its reported factor, within what the
/// cell's remaining mass (175/3 kg) can move the response (twice what a
/// uniform shift of that mass does); a factor scan
/// five times finer than the grid does not beat it by more than the grid
/// allows; and the rows of the cells other than the mean rope's are not
/// reported.
#[test]
fn unbalanced_tail_worst_rope_rows_match_runs_with_scaled_tension() {
    let (s, rows) = sweep_near(unbalanced(10, 12.0), 27_000.0, 30_000.0, 3);
    let miss = deviation::mismatch_mass(&s);
    let by_hand = 0.1 * (3.0 * 12.0 - 4.0 * s.ropes.rho).abs() * 0.5 * s.profile.travel();
    assert!((miss - by_hand).abs() < 1e-9 && miss > 125.0, "{miss} kg");
    let cells = deviation::cells(&s);
    assert_eq!(cells.len(), 3);
    assert_eq!(cells[1].factor, 1.0);
    assert!((cells[0].lo - 0.9).abs() < 1e-12 && (cells[2].hi - 1.1).abs() < 1e-12);
    // The cells tile the range and each stands for its ropes within half a step.
    for w in cells.windows(2) {
        assert!((w[0].hi - w[1].lo).abs() < 1e-12);
    }
    for c in &cells {
        // The miss of the cell's own payload, ΔM (f − f_k)/(d f_k).
        let reach = (c.hi - c.factor).max(c.factor - c.lo);
        assert!(reach * miss / 0.1 / c.factor <= 125.0, "{c:?}");
    }
    assert_eq!(
        rows.len(),
        2 * s.sweep.loads.len(),
        "one nominal and one worst-rope row per load"
    );
    assert!(
        rows.iter()
            .filter(|r| !hoist::sweep::deviation::is_rope(r))
            .all(|r| r.tension_factor.is_none()),
        "a cell's own rows are model inputs"
    );
    let cell_miss = miss / 3.0;
    let carried = deviation::carried_mass(&s);
    for &l in &[27_000.0, 28_500.0, 30_000.0] {
        let nominal = rows
            .iter()
            .find(|r| r.load_kg == l && r.order == "3")
            .and_then(|r| r.max_abs_midspan_mm)
            .unwrap();
        let rope = rows.iter().find(|r| r.load_kg == l && r.order == "3/rope").unwrap();
        let (v, f) = (rope.max_abs_midspan_mm.unwrap(), rope.tension_factor.unwrap());
        assert!(v >= nominal, "{l} kg: rope {v} below nominal {nominal}");
        assert!(in_band(&s, l, f), "{l} kg: factor {f}");
        let direct = with_factor_of_order(&s, l, f, 3);
        // The cell's mass shifts the rope's tension by at most ±cell_miss
        // along the travel (±cell_miss/f of the rope's payload): bounded by
        // twice what a uniform shift of that either way does to the direct
        // run, plus the solver's 1e-6.
        let (below, above) = (
            with_factor_of_order(&s, l - cell_miss / f, f, 3),
            with_factor_of_order(&s, l + cell_miss / f, f, 3),
        );
        let allowed = 2.0 * (below - direct).abs().max((above - direct).abs()) + 1e-6 * v;
        assert!(
            (direct - v).abs() <= allowed,
            "{l} kg: run at f = {f}: {direct} vs row {v} (allowed {allowed})"
        );
        let finest = finer_factor_scan(&s, l, carried, 3);
        assert!(
            finest <= v * 1.02,
            "{l} kg: a finer factor scan reaches {finest} against {v}"
        );
        println!(
            "{l} kg: nominal {nominal:.3} mm, worst rope {v:.3} mm at f = {f:.4} (direct {direct:.4}, allowed ±{allowed:.4}), 5x finer factor scan {finest:.3} mm; cell mass {cell_miss:.1} kg"
        );
    }
}

/// More cells than allowed (a 10 kg step for the 175 kg of eq. (54b)) is
/// refused, naming the field, the cells needed and what would do.
#[test]
fn too_many_cells_are_refused() {
    let text = common::study_text("p16-friction-hoist.toml")
        .replacen("[hoist]\n", "[hoist]\nrope_tension_deviation_percent = 10\n", 1)
        .replacen(
            "tail_linear_density_kg_per_m = 10.27",
            "tail_linear_density_kg_per_m = 12.0",
            1,
        )
        .replacen("load_step_kg = 50\n", "load_step_kg = 10\n", 1);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cells.toml");
    std::fs::write(&path, text).unwrap();
    let e = hoist::study::load(&path).unwrap_err().to_string();
    assert!(e.contains("hoist.rope_tension_deviation_percent"), "{e}");
    // (2 × 175.2 kg / 10 kg − 0.1)/0.9 = 38.8: 39, odd.
    assert!(e.contains("39 tension-factor cells") && e.contains("at most 15"), "{e}");
}

/// Measured factors (docs/model.md eq. (54e)) on the reproduction study near
/// the order-2 peak (2000–4000 kg, 250 kg grid): each worst-rope row is the
/// largest of the mean rope and runs of the model with the tension scaled
/// directly by each measured factor at the load itself (rel. 1e-9: the same
/// simulations), with the factor that
/// reaches it; the per-rope tension criteria read the heaviest factor.
#[test]
fn measured_factors_judge_each_rope_at_its_own_tension() {
    let factors = [1.06, 0.97, 0.99, 0.98];
    let text = common::study_text("p16-reproduction.toml").replacen(
        "[hoist]\n",
        "[hoist]\nrope_tension_factors = [1.06, 0.97, 0.99, 0.98]\n",
        1,
    );
    let s = from_text(&text);
    assert_eq!(deviation::cells(&s).len(), 5, "four measured factors and the mean rope");
    let (s, rows) = sweep_near(s, 2000.0, 4000.0, 2);
    assert_eq!(rows.len(), 2 * s.sweep.loads.len());
    for &l in &[2000.0, 2750.0, 3000.0, 4000.0] {
        let nominal = rows
            .iter()
            .find(|r| r.load_kg == l && r.order == "2")
            .and_then(|r| r.max_abs_midspan_mm)
            .unwrap();
        let rope = rows.iter().find(|r| r.load_kg == l && r.order == "2/rope").unwrap();
        let (v, f) = (rope.max_abs_midspan_mm.unwrap(), rope.tension_factor.unwrap());
        let (best_f, best) = factors
            .iter()
            .map(|&f| (f, with_factor(&s, l, f)))
            .chain([(1.0, nominal)])
            .fold((0.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
        assert!(
            (v / best - 1.0).abs() < 1e-9,
            "{l} kg: row {v} against the ropes' {best}"
        );
        assert_eq!(f, best_f, "{l} kg");
        println!("{l} kg: nominal {nominal:.3} mm, worst rope {v:.3} mm at its measured factor {f}");
    }
    let equal = hoist::limits::check(&study(0), 0.0);
    let measured = hoist::limits::check(&s, 0.0);
    let r = measured.max_static_rope_tension_n / equal.max_static_rope_tension_n;
    assert!((r - 1.06).abs() < 1e-12, "{r}");
    assert_eq!(measured.side_static_total_n, equal.side_static_total_n);
}

/// The band's edge is judged: where the response rises steeply towards the
/// heaviest rope (order 3 of the physical study at 20 000 kg, ±10 %), the
/// worst-rope row is at least the run at the edge factor 1.1 itself. The
/// window is rounded outward to the next grid load, so the row may judge a
/// rope slightly beyond ±d (by at most one load step of the carried mass),
/// never one inside the band less than the edge.
#[test]
fn the_band_edge_is_judged() {
    let (s, rows) = sweep_near(physical(10), 19_000.0, 20_000.0, 3);
    let step = 250.0 / (deviation::carried_mass(&s) + 20_000.0);
    let rope = rows
        .iter()
        .find(|r| r.load_kg == 20_000.0 && r.order == "3/rope")
        .unwrap();
    let (v, f) = (rope.max_abs_midspan_mm.unwrap(), rope.tension_factor.unwrap());
    let edge = with_factor_of_order(&s, 20_000.0, 1.1, 3);
    println!("20000 kg order 3: worst rope {v:.4} mm at f = {f:.5}; run at the edge f = 1.1: {edge:.4} mm");
    assert!(
        v >= edge * (1.0 - 1e-6),
        "worst rope {v} mm at f = {f} below the edge's {edge} mm"
    );
    assert!(
        in_band(&s, 20_000.0, f),
        "factor {f} beyond one load step ({step}) outside the band"
    );
    // The row is the run at its own factor (the rope it names).
    let direct = with_factor_of_order(&s, 20_000.0, f, 3);
    assert!((direct / v - 1.0).abs() < 5e-3, "run at f = {f}: {direct} vs row {v}");
}
