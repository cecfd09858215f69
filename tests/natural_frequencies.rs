//! docs/model.md eqs. (21), (34): natural frequencies of the fixed–fixed string, stationary
//! and axially moving, from the eigenvalues of the Galerkin state matrix.

use hoist::model::catenary::{Catenary, OperatingPoint, moving_string_frequency};
use nalgebra::DMatrix;
use std::f64::consts::PI;

const L: f64 = 43.88;
const RHO: f64 = 7.706;
const T: f64 = 150_000.0;
const V: f64 = 9.31;

/// The lowest `count` natural frequencies [Hz] of the N-mode Galerkin model.
fn galerkin_frequencies(modes: usize, c2: f64, v: f64, count: usize) -> Vec<f64> {
    let cat = Catenary::new(modes, L, 0.0);
    let d = cat.dim();
    let op = OperatingPoint {
        c2,
        v,
        ..OperatingPoint::default()
    };
    let s = DMatrix::from_row_slice(d, d, &cat.state_matrix(&op));
    let mut f: Vec<f64> = s
        .complex_eigenvalues()
        .iter()
        .filter(|z| z.im > 0.0)
        .map(|z| {
            assert!(
                z.re.abs() < 1e-8 * z.im,
                "undamped system must have imaginary eigenvalues: {z}"
            );
            z.im / (2.0 * PI)
        })
        .collect();
    f.sort_by(f64::total_cmp);
    f.truncate(count);
    f
}

#[test]
fn stationary_string_to_round_off() {
    let c2 = T / RHO;
    let f = galerkin_frequencies(8, c2, 0.0, 8);
    for (i, fi) in f.iter().enumerate() {
        let exact = (i + 1) as f64 * c2.sqrt() / (2.0 * L);
        assert!((fi - exact).abs() < 1e-12 * exact, "mode {}: {fi} vs {exact}", i + 1);
    }
}

#[test]
fn moving_string_exact_values() {
    // Eq. (21) exactly: f1, f2, f3 = 1.58269, 3.16538, 4.74808 Hz.
    let c2 = T / RHO;
    for (n, want) in [(1, 1.58269), (2, 3.16538), (3, 4.74808)] {
        let f = moving_string_frequency(n, c2, V, L);
        assert!((f - want).abs() < 1e-5, "f{n} = {f}");
    }
}

#[test]
fn moving_string_galerkin_converges() {
    let c2 = T / RHO;
    let exact: Vec<f64> = (1..=3).map(|n| moving_string_frequency(n, c2, V, L)).collect();
    // Regression pin (docs/validation.md 3.3): the N-mode Galerkin values
    // recorded to 5 decimals, N = 4 → 1.58272 / 3.16602 / 4.74999, N = 10 →
    // 1.58269 / 3.16542 / 4.74817; their source is not in the repository.
    // The independent reference is eq. (21) (`moving_string_frequency`),
    // checked below with the error falling as modes are added.
    let f4 = galerkin_frequencies(4, c2, V, 3);
    let f10 = galerkin_frequencies(10, c2, V, 3);
    for (got, want) in f4.iter().zip([1.58272, 3.16602, 4.74999]) {
        assert!((got - want).abs() < 2e-5, "N=4: {got} vs {want}");
    }
    for (got, want) in f10.iter().zip([1.58269, 3.16542, 4.74817]) {
        assert!((got - want).abs() < 2e-5, "N=10: {got} vs {want}");
    }
    assert!((f4[0] - exact[0]).abs() / exact[0] < 1e-4);
    assert!((f10[2] - exact[2]).abs() / exact[2] < 1e-3);
    // The error falls as modes are added.
    let f20 = galerkin_frequencies(20, c2, V, 3);
    for k in 0..3 {
        let (e4, e10, e20) = (
            (f4[k] - exact[k]).abs(),
            (f10[k] - exact[k]).abs(),
            (f20[k] - exact[k]).abs(),
        );
        assert!(e10 < e4 && e20 < e10, "mode {}: {e4} {e10} {e20}", k + 1);
    }
}
