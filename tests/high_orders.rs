//! docs/model.md §12d, eqs. (64)–(66): the bending stiffness and the
//! stiffness-proportional damping of the friction-hoist catenary, against
//! closed forms (the pinned stiff string at rest, the damped oscillator),
//! the converged Galerkin model for the moving rope, and the conserved
//! Wickert–Mote functional with the bending energy.

mod common;

use hoist::model::catenary::{
    Catenary, HighOrderTerms, OperatingPoint, moving_string_frequency, stiff_string_frequency,
};
use nalgebra::{Complex, DMatrix};
use std::f64::consts::PI;

const L: f64 = 43.88;
const RHO: f64 = 7.706;
const T: f64 = 150_000.0;
const V: f64 = 9.31;

fn bending(ei_n_m2: f64) -> HighOrderTerms {
    HighOrderTerms {
        bending: ei_n_m2 / RHO,
        rayleigh: 0.0,
    }
}

/// The eigenvalues of the N-mode state matrix with positive imaginary part,
/// by rising frequency.
fn eigenvalues(modes: usize, terms: HighOrderTerms, c2: f64, v: f64) -> Vec<Complex<f64>> {
    let cat = Catenary::new(modes, L, 0.0).with_high_orders(terms);
    let d = cat.dim();
    let op = OperatingPoint {
        c2,
        v,
        ..OperatingPoint::default()
    };
    let s = DMatrix::from_row_slice(d, d, &cat.state_matrix(&op));
    let mut z: Vec<_> = s.complex_eigenvalues().iter().copied().filter(|z| z.im > 0.0).collect();
    z.sort_by(|a, b| a.im.total_cmp(&b.im));
    z
}

/// At rest the sines are the pinned stiff string's modes:
/// ω_n = (nπ/L)√(c² + b(nπ/L)²) to round-off, and eq. (66) is that value.
#[test]
fn stiff_string_at_rest_is_exact() {
    let c2 = T / RHO;
    let terms = bending(20_000.0);
    let z = eigenvalues(12, terms, c2, 0.0);
    for (i, zi) in z.iter().enumerate() {
        let k = (i + 1) as f64 * PI / L;
        let exact = k * (c2 + terms.bending * k * k).sqrt() / (2.0 * PI);
        let got = zi.im / (2.0 * PI);
        assert!(zi.re.abs() < 1e-9 * zi.im, "undamped: {zi}");
        assert!((got - exact).abs() < 1e-12 * exact, "mode {}: {got} vs {exact}", i + 1);
        let formula = stiff_string_frequency(i as u32 + 1, c2, 0.0, L, terms.bending);
        assert!(
            (formula - exact).abs() < 1e-13 * exact,
            "eq. (66) mode {}: {formula} vs {exact}",
            i + 1
        );
    }
}

/// Without bending eq. (66) is eq. (21), the same number.
#[test]
fn stiff_string_without_bending_is_the_moving_string() {
    let c2 = T / RHO;
    for n in 1..=30 {
        assert_eq!(
            stiff_string_frequency(n, c2, V, L, 0.0),
            moving_string_frequency(n, c2, V, L)
        );
    }
}

/// The moving rope: eq. (66) against the Galerkin model converged in the
/// modes (80 against 120 agree to 1e-6 on these), within the error of its
/// travelling-wave form (the ends' bending boundary layers are left out),
/// which falls with EI; the string's frequencies would be off by up to 50 %.
#[test]
fn stiff_moving_string_against_converged_galerkin() {
    let c2 = T / RHO;
    for (ei, bound) in [(5_000.0, 1e-5), (20_000.0, 3e-5), (80_000.0, 6e-5)] {
        let terms = bending(ei);
        let z80 = eigenvalues(80, terms, c2, V);
        let z120 = eigenvalues(120, terms, c2, V);
        let (mut worst, mut shortcut): (f64, f64) = (0.0, 0.0);
        for n in 1..=20u32 {
            let g = z120[n as usize - 1].im / (2.0 * PI);
            let g80 = z80[n as usize - 1].im / (2.0 * PI);
            assert!(
                (g80 - g).abs() < 1e-6 * g,
                "EI {ei}, mode {n}: Galerkin not converged ({g80} vs {g})"
            );
            let f = stiff_string_frequency(n, c2, V, L, terms.bending);
            worst = worst.max((f / g - 1.0).abs());
            // The shortcut n·f₁·√(1 + (nπ)²EI/(T L²)) on the moving string's f_n.
            let k = f64::from(n) * PI / L;
            let short = moving_string_frequency(n, c2, V, L) * (1.0 + k * k * terms.bending / c2).sqrt();
            shortcut = shortcut.max((short / g - 1.0).abs());
        }
        eprintln!(
            "EI = {ei} N·m²: eq. (66) within {worst:.2e} of the 120-mode model, modes 1–20 (the shortcut {shortcut:.2e})"
        );
        assert!(worst < bound, "EI {ei}: {worst} ≥ {bound}");
        assert!(
            shortcut > 10.0 * worst,
            "EI {ei}: the shortcut {shortcut} against eq. (66) {worst}"
        );
    }
    // The bending shifts mode 20 far beyond the stated error.
    let terms = bending(80_000.0);
    let shift = stiff_string_frequency(20, c2, V, L, terms.bending) / moving_string_frequency(20, c2, V, L) - 1.0;
    assert!(shift > 0.3, "mode 20 shift {shift}");
}

/// Eq. (65) at rest: mode m is the oscillator q̈ + βK_m q̇ + K_m q = 0,
/// K_m = c²κ_m + bκ_m², whose roots are −βK_m/2 ± i√(K_m − (βK_m/2)²):
/// the damping ratio βω_m/2 rises with the frequency.
#[test]
fn stiffness_proportional_damping_at_rest_is_the_oscillator() {
    let c2 = T / RHO;
    let terms = HighOrderTerms {
        bending: 20_000.0 / RHO,
        rayleigh: 2e-4,
    };
    let z = eigenvalues(10, terms, c2, 0.0);
    let mut last_ratio = 0.0;
    for (i, zi) in z.iter().enumerate() {
        let kappa = ((i + 1) as f64 * PI / L).powi(2);
        let k = c2 * kappa + terms.bending * kappa * kappa;
        let (re, im) = (
            -0.5 * terms.rayleigh * k,
            (k - (0.5 * terms.rayleigh * k).powi(2)).sqrt(),
        );
        assert!(
            (zi.re - re).abs() < 1e-9 * re.abs(),
            "mode {}: Re {} vs {re}",
            i + 1,
            zi.re
        );
        assert!((zi.im - im).abs() < 1e-12 * im, "mode {}: Im {} vs {im}", i + 1, zi.im);
        let ratio = -zi.re / zi.norm();
        assert!(
            (ratio - 0.5 * terms.rayleigh * k.sqrt()).abs() < 1e-9 * ratio,
            "mode {}: ζ {ratio}",
            i + 1
        );
        assert!(ratio > last_ratio, "ζ must rise with the mode");
        last_ratio = ratio;
    }
}

/// docs/model.md eq. (38) with the bending energy of eq. (64): conserved at
/// constant V and T without damping (drift < 1e-6 over 100 periods), and
/// decaying with the stiffness-proportional damping.
#[test]
fn wickert_mote_with_bending_is_conserved() {
    let c2 = T / RHO;
    let period = 1.0 / moving_string_frequency(1, c2, V, L);
    let run = |terms: HighOrderTerms| {
        let cat = Catenary::new(8, L, 0.0).with_high_orders(terms);
        let mut y = vec![0.0; cat.dim()];
        y[0] = 1e-2;
        y[2] = 3e-3;
        y[5] = -2e-3;
        y[8 + 1] = 0.05;
        let string = Catenary::new(8, L, 0.0);
        let h0 = cat.wickert_mote(&y, c2, V);
        let s0 = string.wickert_mote(&y, c2, V);
        let mut h = Vec::new();
        common::free_periods(&cat, c2, V, &mut y, period, 100, |y| {
            h.push((cat.wickert_mote(y, c2, V) / h0, string.wickert_mote(y, c2, V) / s0));
        });
        h
    };
    let conserved = run(bending(20_000.0));
    let drift = conserved.iter().map(|h| (h.0 - 1.0).abs()).fold(0.0, f64::max);
    // Without the bending energy the functional is not conserved: the
    // bending term is really in the dynamics.
    let string_drift = conserved.iter().map(|h| (h.1 - 1.0).abs()).fold(0.0, f64::max);
    eprintln!("Wickert–Mote drift with EI = 20 kN·m²: {drift:e} (without the bending energy {string_drift:e})");
    assert!(drift < 1e-6, "drift {drift}");
    assert!(string_drift > 1e-4, "string functional drift {string_drift}");
    let damped = run(HighOrderTerms {
        bending: 20_000.0 / RHO,
        rayleigh: 1e-4,
    });
    assert!(
        damped.windows(2).all(|w| w[1].0 < w[0].0),
        "damped functional must fall"
    );
    assert!(
        damped[99].0 < 0.9,
        "damped functional after 100 periods: {}",
        damped[99].0
    );
}

/// The reproduction study with the bending stiffness `ei` [N·m²].
fn stiff_reproduction(ei: f64) -> hoist::study::Study {
    common::study_with(
        "p16-reproduction.toml",
        &[
            ("model.bending_stiffness_n_m2", Some(toml::Value::Float(ei))),
            (
                "model.bending_stiffness_source",
                Some(toml::Value::String("test value".into())),
            ),
        ],
    )
}

/// The resonance map with EI states eq. (66): its mode curves are eq. (66)
/// at each load and speed, and each speed crossing is where the order's
/// line m·v/(2πR) meets eq. (66) (to 1e-9), away from the string's.
#[test]
fn resonance_map_uses_the_stiff_frequencies() {
    use hoist::model::excitation::order_frequency_hz;
    let s = stiff_reproduction(80_000.0);
    let b = s.high_order_terms().bending;
    assert!((b - 80_000.0 / s.ropes.rho).abs() < 1e-9 * b);
    let map = hoist::sweep::resonance::map(&s);
    let string = hoist::sweep::resonance::map(&common::study_with("p16-reproduction.toml", &[]));
    let (l, v, r) = (s.catenary_length, s.profile.max_speed(), s.sheave_radius);
    for (i, &load) in map.loads_kg.iter().enumerate().step_by(7) {
        let (c2, _) = hoist::sweep::frequency::operating_point(&s, load);
        for mc in &map.modes {
            let want = stiff_string_frequency(mc.mode, c2, v, l, b);
            let got = mc.constant_speed_hz[i];
            assert!(
                (got - want).abs() < 1e-12 * want,
                "mode {} at {load} kg: {got} vs {want}",
                mc.mode
            );
        }
    }
    let (c2, _) = hoist::sweep::frequency::operating_point(&s, map.speed_map_load_kg);
    let speed_crossings: Vec<_> = map.crossings.iter().filter(|c| c.axis == "speed").collect();
    assert!(!speed_crossings.is_empty(), "no speed crossing: {:?}", map.crossings);
    for c in speed_crossings {
        let f_n = stiff_string_frequency(c.mode, c2, c.value, l, b);
        let f_m = order_frequency_hz(c.order, c.value, r);
        assert!((f_m / f_n - 1.0).abs() < 1e-9, "{c:?}: {f_m} vs {f_n}");
        if let Some(plain) = string
            .crossings
            .iter()
            .find(|p| (p.axis, p.order, p.mode) == ("speed", c.order, c.mode))
        {
            // the stiffer mode is met at a higher speed
            assert!(c.value > plain.value, "{c:?} vs {plain:?}");
        }
    }
}

/// The design search's seeds with EI: at the constant-speed seed of order 6
/// with mode 3 at 20 000 kg, the order meets eq. (66), not n·f₁.
#[test]
fn design_seeds_use_the_stiff_frequencies() {
    use hoist::analysis::design::criterion_study;
    use hoist::analysis::design_seeds;
    use hoist::model::excitation::order_frequency_hz;
    use hoist::optimize::design::{Space, Variable};
    use hoist::study::Revision;
    let s = stiff_reproduction(80_000.0);
    let ds = criterion_study(&s, &[6])
        .unwrap()
        .revised([Revision::SweepLoadsKg(hoist::grid::uniform(0.0, 20000.0, 200.0))])
        .unwrap();
    let space = Space {
        variables: vec![(Variable::CatenaryLength, (35.0, 55.0))],
        baseline: Space::from_study(&s).baseline,
    };
    let seeds = design_seeds::friction(&ds, &space, &[9], &[0.01]);
    let seed = seeds
        .iter()
        .find(|x| (x.order, x.mode, x.stage, x.load_kg) == (6, 3, "constant speed", 20000.0) && x.ratio == 1.0)
        .unwrap_or_else(|| panic!("no seed of order 6, mode 3: {seeds:?}"));
    let at = seed.at[0];
    let st = s.revised([Revision::CatenaryLengthM(at)]).unwrap();
    let (c2, v) = hoist::sweep::frequency::operating_point(&st, 20000.0);
    let f_m = order_frequency_hz(6, st.profile.max_speed(), st.sheave_radius);
    let stiff = stiff_string_frequency(3, c2, v, at, st.high_order_terms().bending);
    // the seed is bisected to a tenth of 0.01 m, where f_n moves by ~2e-5 relative
    assert!(
        (f_m / stiff - 1.0).abs() < 1e-4,
        "order 6 at {f_m} Hz vs f₃ = {stiff} Hz at {at} m"
    );
    let string = 3.0 * moving_string_frequency(1, c2, v, at);
    // (0.9 % apart at 52.4 m: 3.9513 against 3.9157 Hz)
    assert!(
        (f_m / string - 1.0).abs() > 5e-3,
        "the seed must not sit on 3·f₁ = {string} Hz"
    );
}

/// The order-sensitivity table with both terms (EI = 10 kN·m², β =
/// 3.2e-5 s) on the reproduction study at 3000 kg: it lists where the
/// stiffened modes sit (eq. (66) over f₁ at the start of the constant-speed
/// stage), the report section names EI with its source and β, and the
/// rising damping takes the high orders down: order 22's gain falls below a
/// fifth of order 2's (without either term it is about half, 82.7 against
/// 170.0 mm/mm, docs/model.md §12c), so the admissible TIR settles in K.
#[test]
fn order_sensitivity_with_bending_and_damping() {
    let s = common::study_with(
        "p16-reproduction.toml",
        &[
            ("model.bending_stiffness_n_m2", Some(toml::Value::Float(1e4))),
            (
                "model.bending_stiffness_source",
                Some(toml::Value::String("test value".into())),
            ),
            ("model.stiffness_damping_s", Some(toml::Value::Float(3.2e-5))),
        ],
    );
    let t = hoist::analysis::order_sensitivity::at_load(&s, 3000.0)
        .unwrap()
        .remove(0);
    let (c2, v) = hoist::sweep::frequency::operating_point(&s, 3000.0);
    let b = s.high_order_terms().bending;
    let f1 = stiff_string_frequency(1, c2, v, s.catenary_length, b);
    assert!(t.mode_positions.len() >= 12, "{:?}", t.mode_positions);
    for (i, &p) in t.mode_positions.iter().enumerate() {
        let want = stiff_string_frequency(i as u32 + 1, c2, v, s.catenary_length, b) / f1;
        assert!((p - want).abs() < 1e-12 * want, "mode {}: {p} vs {want}", i + 1);
    }
    assert!(
        t.mode_positions[11] > 12.1,
        "mode 12 stiffened: {}",
        t.mode_positions[11]
    );
    let gain = |m: u32| t.rows[m as usize - 1].gain_mm_per_mm;
    assert!(gain(22) < 0.2 * gain(2), "order 22 {} vs order 2 {}", gain(22), gain(2));
    let section = hoist::report::orders::section(&s, Some(&Ok(t.clone())));
    for part in ["EI = 10000 N·m² (test value)", "β = 3.2e-5 s", "Both within 5 %"] {
        assert!(section.contains(part), "section lacks {part:?}: {section}");
    }
}

/// Bending stiffness without its source, and negative EI or β, are refused naming the key.
#[test]
fn bending_stiffness_without_its_source() {
    common::expect_refused(
        &common::friction_variant(
            "modal_damping_ratio = 0.0",
            "modal_damping_ratio = 0.0\nbending_stiffness_n_m2 = 20000",
        ),
        &[
            "model.bending_stiffness_source",
            "is required with model.bending_stiffness_n_m2 > 0",
        ],
    );
    common::expect_refused(
        &common::friction_variant(
            "modal_damping_ratio = 0.0",
            "modal_damping_ratio = 0.0\nbending_stiffness_n_m2 = 20000\nbending_stiffness_source = \"  \"",
        ),
        &["model.bending_stiffness_source", "say where EI comes from"],
    );
}

#[test]
fn negative_bending_stiffness_or_stiffness_damping() {
    common::expect_refused(
        &common::friction_variant(
            "modal_damping_ratio = 0.0",
            "modal_damping_ratio = 0.0\nbending_stiffness_n_m2 = -5\nbending_stiffness_source = \"test\"",
        ),
        &["model.bending_stiffness_n_m2 = -5", "≥ 0"],
    );
    common::expect_refused(
        &common::friction_variant(
            "modal_damping_ratio = 0.0",
            "modal_damping_ratio = 0.0\nstiffness_damping_s = -1e-4",
        ),
        &["model.stiffness_damping_s = -0.0001", "≥ 0"],
    );
}
