//! The span model of a vertical rope (and drum-winder catenary) against
//! closed forms of docs/model.md: eq. (21) (reduction to the moving string), eq. (39)
//! (Bessel frequencies under a linearly varying tension), eq. (35) (forced
//! response), the energy of a retracting / extending string (§7), and the
//! roller-guide end (eq. (25)).

#[path = "common/bessel.rs"]
mod bessel;

use hoist::model::excitation::EndMotion;
use hoist::model::modal::{oscillation_frequencies, probe_state_matrix};
use hoist::model::span::{FarEnd, Span, SpanOp};
use hoist::solve::{Dop853, Stats, StepObserver, Tolerances};

const G: f64 = 9.8;
const RHO: f64 = 8.53;

/// A frozen span of length l with T(ψ) = t0 + t1 ψ.
fn op(l: f64, t0: f64, t1: f64) -> SpanOp {
    SpanOp {
        length: l,
        rho: RHO,
        t0,
        t1,
        ..SpanOp::default()
    }
}

/// A hanging rope (x from the conveyance): T = ρ g (x + x₀), x₀ = m/ρ.
fn hanging(l: f64, end_mass: f64) -> SpanOp {
    SpanOp {
        end_mass,
        ..op(l, (end_mass + RHO * l) * G, -RHO * G * l)
    }
}

/// Roots ω of J₀(z_a)Y₀(z_b) − J₀(z_b)Y₀(z_a) (docs/model.md eq. (39)) [Hz].
fn bessel_frequencies(l: f64, end_mass: f64, count: usize) -> Vec<f64> {
    let x0 = end_mass / RHO;
    let d = |w: f64| {
        let za = 2.0 * w * (x0 / G).sqrt();
        let zb = 2.0 * w * ((x0 + l) / G).sqrt();
        let (ja, ya) = bessel::j0_y0(za);
        let (jb, yb) = bessel::j0_y0(zb);
        ja * yb - jb * ya
    };
    let mut roots = Vec::new();
    let mut w = 1e-3;
    let dw = 1e-3;
    while roots.len() < count {
        let (a, b) = (w, w + dw);
        if d(a).signum() != d(b).signum() {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if d(lo).signum() == d(mid).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            roots.push(0.5 * (lo + hi) / (2.0 * std::f64::consts::PI));
        }
        w = b;
    }
    roots
}

/// Eq. (39): lateral frequencies of a hanging rope with a laterally fixed
/// conveyance: the Galerkin span converges to the Bessel roots. A light end
/// mass makes the tension vary 7.8-fold along the rope, so the T₁ terms matter.
#[test]
fn hanging_rope_matches_bessel_closed_form() {
    for (l, m) in [(1580.0, 2000.0), (1580.0, 50_000.0), (300.0, 500.0)] {
        let exact = bessel_frequencies(l, m, 5);
        let coarse = Span::new(40, FarEnd::Clamped, 0.0).frozen_frequencies(&hanging(l, m));
        let fine = Span::new(80, FarEnd::Clamped, 0.0).frozen_frequencies(&hanging(l, m));
        for k in 0..5 {
            let (e, c, f) = (exact[k], coarse[k], fine[k]);
            // Ritz: the Galerkin frequencies converge from above.
            assert!(
                c >= f && f >= e * (1.0 - 1e-12),
                "l {l} m {m} mode {}: {c} {f} {e}",
                k + 1
            );
            assert!(c / e - 1.0 < 3e-5, "l {l} m {m} mode {} at N = 40: {c} vs {e}", k + 1);
            assert!(f / e - 1.0 < 3e-6, "l {l} m {m} mode {} at N = 80: {f} vs {e}", k + 1);
        }
        // A uniform-tension estimate with the mean tension is off by more
        // than the tolerance for the light conveyance: the test can fail.
        if m == 2000.0 {
            let t_mean = (m + 0.5 * RHO * l) * G;
            let uniform = (t_mean / RHO).sqrt() / (2.0 * l);
            assert!((uniform / exact[0] - 1.0).abs() > 1e-2, "{uniform} vs {}", exact[0]);
        }
    }
}

/// Eq. (21) reduction: with l̇ = l̈ = 0 and a uniform tension the span is the
/// axially moving string: f_n = n(c² − V²)/(2cL) (P16 test case).
#[test]
fn reduces_to_the_moving_string() {
    let (l, rho, t) = (43.88, 7.706, 150_000.0);
    let want = [1.58269, 3.16538, 4.74808];
    for v in [0.0, 9.31, -9.31] {
        let span = Span::new(12, FarEnd::Clamped, 0.0);
        let p = SpanOp {
            v,
            rho,
            ..op(l, t, 0.0)
        };
        let s = probe_state_matrix(span.dim(), |y, dy| span.derivative(&p, y, dy));
        let f = oscillation_frequencies(&s, span.dim());
        let c2 = t / rho;
        for n in 1..=3 {
            let exact = n as f64 * (c2 - v * v) / (2.0 * c2.sqrt() * l);
            assert!(
                (f[n - 1] / exact - 1.0).abs() < 1e-3,
                "V {v}, f{n} = {} vs {exact}",
                f[n - 1]
            );
            if v != 0.0 {
                assert!((exact - want[n - 1]).abs() < 1e-4);
            }
        }
    }
}

/// Eq. (35) and the forcing vector: steady harmonic response of the frozen span
/// to e = A sin Ωt, from (K − Ω²M)X̂ = F̂, against the closed form for a
/// uniform string and against a shooting solution of (T Y')' + ρΩ²Y = 0,
/// Y(0) = 1, Y(l) = 0 for a linearly varying tension.
#[test]
fn forced_response_matches_closed_form_and_shooting() {
    let l = 43.88;
    for (t0, t1) in [(150_000.0, 0.0), (150_000.0, -60_000.0)] {
        for f_hz in [0.6586, 1.3172, 1.9758] {
            let omega = std::f64::consts::TAU * f_hz;
            let span = Span::new(60, FarEnd::Clamped, 0.0);
            let got = steady_midspan(&span, &op(l, t0, t1), omega);
            let want = shooting_midspan(l, t0, t1, omega);
            assert!(
                (got - want).abs() < 2e-3 * want.abs().max(1.0),
                "T1 {t1}, Ω {omega}: {got} vs {want}"
            );
            if t1 == 0.0 {
                let k = omega / (t0 / RHO).sqrt();
                let closed = 1.0 / (2.0 * (k * l / 2.0).cos());
                assert!((want - closed).abs() < 1e-6, "{want} vs {closed}");
            }
        }
    }
}

/// Midspan amplitude per unit wobble of the steady state at Ω.
fn steady_midspan(span: &Span, p: &SpanOp, omega: f64) -> f64 {
    let n = span.dofs();
    let dim = span.dim();
    let s = probe_state_matrix(dim, |y, dy| span.derivative(p, y, dy));
    // Ẍ = −K̃ X + b e_motion; the lower-left block of S is −K̃.
    let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        for i in 0..n {
            a[(j, i)] = -s[(n + j) * dim + i] + if i == j { -omega * omega } else { 0.0 };
        }
    }
    let forced = SpanOp {
        end: EndMotion {
            e: 1.0,
            ed: 0.0,
            edd: -omega * omega,
        },
        ..*p
    };
    let mut b = vec![0.0; dim];
    span.derivative(&forced, &vec![0.0; dim], &mut b);
    let rhs = nalgebra::DVector::from_column_slice(&b[n..]);
    let x = a.lu().solve(&rhs).unwrap();
    let mut y = vec![0.0; dim];
    y[..n].copy_from_slice(x.as_slice());
    span.midspan(&y, 1.0)
}

/// Y(l/2) of (T Y')' + ρΩ²Y = 0 with Y(0) = 1, Y(l) = 0 by RK4 shooting.
fn shooting_midspan(l: f64, t0: f64, t1: f64, omega: f64) -> f64 {
    let steps = 40_000;
    let h = l / steps as f64;
    let tension = |x: f64| t0 + t1 * x / l;
    // State (Y, T Y').
    let f = |x: f64, s: [f64; 2]| [s[1] / tension(x), -RHO * omega * omega * s[0]];
    let run = |s0: [f64; 2]| {
        let mut s = s0;
        let mut mid = 0.0;
        for i in 0..steps {
            let x = i as f64 * h;
            if i == steps / 2 {
                mid = s[0];
            }
            let k1 = f(x, s);
            let k2 = f(x + h / 2.0, [s[0] + h / 2.0 * k1[0], s[1] + h / 2.0 * k1[1]]);
            let k3 = f(x + h / 2.0, [s[0] + h / 2.0 * k2[0], s[1] + h / 2.0 * k2[1]]);
            let k4 = f(x + h, [s[0] + h * k3[0], s[1] + h * k3[1]]);
            for j in 0..2 {
                s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        (s[0], mid)
    };
    let (end_a, mid_a) = run([1.0, 0.0]);
    let (end_b, mid_b) = run([0.0, 1.0]);
    let slope = -end_a / end_b;
    mid_a + slope * mid_b
}

/// Eq. (25): with the roller guides the conveyance is a real degree of freedom:
/// the P19 guide stiffness changes the frequencies, and k → ∞ approaches the
/// clamped conveyance.
#[test]
fn roller_guides_enter_and_stiff_guides_approach_clamped() {
    let (l, m) = (300.0, 50_000.0);
    let clamped = Span::new(20, FarEnd::Clamped, 0.0).frozen_frequencies(&hanging(l, m));
    let guided = Span::new(20, FarEnd::Guided, 0.0);
    let with_k = |k: f64| {
        guided.frozen_frequencies(&SpanOp {
            guide_stiffness: k,
            ..hanging(l, m)
        })
    };
    let soft = with_k(5.8e5);
    let stiff = with_k(1e11);
    // The guide adds the conveyance mode √(k/m)/2π = 0.54 Hz and shifts the rope modes.
    let rel = |a: &[f64], b: &[f64]| (0..4).map(|k| (a[k] / b[k] - 1.0).abs()).fold(0.0, f64::max);
    assert!(rel(&soft, &clamped) > 1e-2, "soft {soft:?} vs clamped {clamped:?}");
    assert!(rel(&stiff, &clamped) < 1e-3, "stiff {stiff:?} vs clamped {clamped:?}");
    // Free conveyance (k = 0): the lowest mode is a pendulum-like sway far below the clamped f₁.
    let free = with_k(0.0);
    assert!(free[0] < 0.5 * clamped[0], "{free:?}");
}

/// Energy observer: records the span energy at every accepted step.
struct EnergyTrace<'a> {
    span: &'a Span,
    op_at: &'a dyn Fn(f64) -> SpanOp,
    values: Vec<(f64, f64)>,
}

impl StepObserver for EnergyTrace<'_> {
    fn accepted(&mut self, _t0: f64, _y0: &[f64], _f0: &[f64], t1: f64, y1: &[f64], _f1: &[f64]) {
        self.values.push((t1, self.span.energy(&(self.op_at)(t1), y1)));
    }
}

/// §7: with no excitation, a retracting string (lifting, l̇ < 0) gains
/// lateral energy and an extending one (lowering) loses it; a frozen string
/// conserves it.
#[test]
fn retracting_rope_gains_and_extending_rope_loses_energy() {
    let tension = 400_000.0;
    for (rate, expect) in [(-15.0, 1.0), (15.0, -1.0), (0.0, 0.0)] {
        let l0 = 400.0;
        let span = Span::new(16, FarEnd::Clamped, 0.0);
        let op_at = move |t: f64| SpanOp {
            length: l0 + rate * t,
            length_rate: rate,
            v: rate,
            ..op(l0, tension, 0.0)
        };
        let mut y = vec![0.0; span.dim()];
        y[0] = 0.1; // mode 1 displaced
        let mut trace = EnergyTrace {
            span: &span,
            op_at: &op_at,
            values: Vec::new(),
        };
        let e0 = span.energy(&op_at(0.0), &y);
        let tol = Tolerances {
            rtol: 1e-10,
            atol: vec![1e-12; span.dim()],
        };
        let mut solver = Dop853::new(span.dim());
        solver
            .integrate(
                |t, y, dy| span.derivative(&op_at(t), y, dy),
                0.0,
                10.0,
                &mut y,
                None,
                0.05,
                &tol,
                &mut Stats::default(),
                &mut trace,
            )
            .unwrap();
        let e1 = trace.values.last().unwrap().1;
        let change = e1 / e0 - 1.0;
        if expect == 0.0 {
            assert!(change.abs() < 1e-7, "frozen: {change}");
        } else {
            assert!(change * expect > 0.05, "l̇ = {rate}: relative change {change}");
        }
    }
}

/// βl from βl·tan(βl) = ρl/m (docs/model.md eq. (40)), first root.
fn end_mass_root(ratio: f64) -> f64 {
    let (mut lo, mut hi) = (1e-9, std::f64::consts::FRAC_PI_2 - 1e-12);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid * mid.tan() < ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Eq. (40): longitudinal fundamental of a rope fixed at the sheave with a mass
/// at the bottom, ω = β√(EA/ρ): P19 at 1580 m (f ≈ 0.248 Hz) and P16 at
/// 699 m, full and no load (hand-computed values, not published ones); the
/// Ritz values converge from above.
#[test]
fn longitudinal_fundamental_with_end_mass() {
    use hoist::model::vertical::Longitudinal;
    let cases = [
        (8.53, 2.09e8, 1580.0, 50_000.0, Some(0.248)),
        (
            7.706,
            1.1e8,
            699.0,
            (39_500.0 + 20_000.0) / 4.0 + 0.75 * 10.27 * 14.0,
            Some(0.49),
        ),
        (7.706, 1.1e8, 699.0, 39_500.0 / 4.0 + 0.75 * 10.27 * 14.0, Some(0.58)),
        (7.706, 1.1e8, 50.0, 100.0, None),
    ];
    for (rho, ea, l, m, by_hand) in cases {
        let beta_l = end_mass_root(rho * l / m);
        let exact = beta_l * (ea / rho).sqrt() / l / (2.0 * std::f64::consts::PI);
        if let Some(p) = by_hand {
            assert!(
                (exact / p - 1.0).abs() < 0.02,
                "closed form {exact} vs the hand value {p}"
            );
        }
        let op = SpanOp {
            length: l,
            rho,
            axial_end_mass: m,
            ..SpanOp::default()
        };
        let f4 = Longitudinal::new(4).frozen_frequencies(&op, ea)[0];
        let f16 = Longitudinal::new(16).frozen_frequencies(&op, ea)[0];
        assert!(f4 >= f16 && f16 >= exact * (1.0 - 1e-12), "{f4} {f16} {exact}");
        assert!((f16 / exact - 1.0) < 1e-4, "l {l}, m {m}: {f16} vs {exact}");
        assert!((f4 / exact - 1.0) < 1e-2, "l {l}, m {m}: {f4} vs {exact}");
    }
}

/// The P16 friction-hoist study with a coupled vertical rope.
fn p16_vertical(longitudinal_modes: usize) -> hoist::study::Study {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-friction-hoist.toml"),
    )
    .unwrap();
    assert!(text.contains("modes = 48 ") && text.contains("longitudinal_modes = 4 "));
    let text = text.replacen("modes = 48 ", "modes = 16 ", 1).replacen(
        "longitudinal_modes = 4 ",
        &format!("longitudinal_modes = {longitudinal_modes} "),
        1,
    );
    hoist::study::parse(&text, std::path::Path::new("p16-vertical.toml")).unwrap()
}

/// P16 §2 (eqs. 1–2): the Green-strain coupling is quadratic in the wobble
/// amplitude. At 0.05 mm the coupled lateral response equals the transverse
/// model's; the sheave-end longitudinal strain and the vibratory axial force
/// scale with A² (halving A quarters them), and both are recorded.
#[test]
fn coupled_vertical_rope_is_weakly_nonlinear() {
    use hoist::model::excitation::Order;
    use hoist::solve::Case;
    use hoist::solve::span_cycle::{SpanKind, simulate_span};
    let plain = p16_vertical(0);
    let coupled = p16_vertical(4);
    let case = |a: f64| Case {
        payload: 0.0,
        orders: vec![Order::new(1, a)],
    };
    let small = 5e-5;
    let p = simulate_span(&plain, &case(small), SpanKind::Vertical, None, false).unwrap();
    let c = simulate_span(&coupled, &case(small), SpanKind::Vertical, None, false).unwrap();
    assert!(
        (c.max_abs_midspan / p.max_abs_midspan - 1.0).abs() < 1e-3,
        "{} vs {}",
        c.max_abs_midspan,
        p.max_abs_midspan
    );
    // Strains over the first 40 s (long rope, response still nearly linear).
    let peak_strain = |a: f64| {
        let r = simulate_span(&coupled, &case(a), SpanKind::Vertical, None, true).unwrap();
        let early: Vec<_> = r.history.iter().filter(|s| s.t < 40.0).collect();
        let eps_l = early
            .iter()
            .map(|s| s.sheave_longitudinal_strain.abs())
            .fold(0.0, f64::max);
        let force = early.iter().map(|s| s.vibratory_axial_force.abs()).fold(0.0, f64::max);
        (eps_l, force)
    };
    let (e1, f1) = peak_strain(2e-3);
    let (e2, f2) = peak_strain(1e-3);
    assert!(e1 > 0.0 && f1 > 0.0);
    assert!((e1 / e2 - 4.0).abs() < 0.4, "strain ratio {}", e1 / e2);
    assert!((f1 / f2 - 4.0).abs() < 0.4, "force ratio {}", f1 / f2);
    // The transverse model records no longitudinal strain.
    let r = simulate_span(&plain, &case(2e-3), SpanKind::Vertical, None, true).unwrap();
    assert!(r.history.iter().all(|s| s.sheave_longitudinal_strain == 0.0));
}

/// docs/model.md eq. (33b): the maximum of the P19 vertical rope (order 2,
/// lifting, 60 modes) is taken on the quintic interpolant of each step, so
/// it converges with the tolerance: at rtol 1e-7 it is within 2e-6 of the
/// maximum at 1e-10 (a cubic interpolant, tied to the step sizes, was
/// 2.9e-4 below it at 1e-7).
#[test]
fn p19_maximum_converges_with_the_tolerance() {
    use hoist::solve::Case;
    use hoist::solve::span_cycle::{SpanKind, simulate_span};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p19-winding-hoist.toml");
    let s = hoist::study::load(&path).unwrap();
    let case = Case {
        payload: 0.0,
        orders: s.active_orders().into_iter().filter(|o| o.m == 2).collect(),
    };
    let at = |rtol: f64| {
        let s = s.revised([hoist::study::Revision::Rtol(rtol)]).unwrap();
        simulate_span(&s, &case, SpanKind::Vertical, None, false)
            .unwrap()
            .max_abs_midspan
    };
    let (coarse, fine) = (at(1e-7), at(1e-10));
    assert!(
        (coarse / fine - 1.0).abs() < 2e-6,
        "{coarse} at 1e-7 vs {fine} at 1e-10"
    );
}
