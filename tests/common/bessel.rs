//! Bessel functions J₀ and Y₀ of real argument for the closed-form tests
//! (power series below x = 12, Hankel's asymptotic expansion above; about
//! 1e-11 absolute accuracy over the range the tests use).

use std::f64::consts::PI;

const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

/// (J₀(x), Y₀(x)) for x > 0.
pub fn j0_y0(x: f64) -> (f64, f64) {
    assert!(x > 0.0);
    if x <= 12.0 {
        let h = 0.25 * x * x;
        let (mut term, mut j, mut sum_y, mut harmonic) = (1.0, 1.0, 0.0, 0.0);
        for k in 1..200 {
            let kf = k as f64;
            term *= -h / (kf * kf);
            harmonic += 1.0 / kf;
            j += term;
            sum_y -= term * harmonic;
            if term.abs() < 1e-18 * j.abs().max(1e-300) && k > 5 {
                break;
            }
        }
        let y = 2.0 / PI * ((0.5 * x).ln() + EULER_GAMMA) * j + 2.0 / PI * sum_y;
        (j, y)
    } else {
        // a_k = Π_{i=1..k} (−(2i − 1)²) / (k! 8^k) for ν = 0.
        let (mut p, mut q) = (0.0, 0.0);
        let mut a = 1.0;
        let mut xp = 1.0;
        for k in 0..30 {
            if k > 0 {
                let odd = (2 * k - 1) as f64;
                a *= -odd * odd / (k as f64 * 8.0);
                xp *= x;
            }
            let t = a / xp;
            match k % 4 {
                0 => p += t,
                1 => q += t,
                2 => p -= t,
                _ => q -= t,
            }
            if t.abs() < 1e-17 {
                break;
            }
        }
        let chi = x - 0.25 * PI;
        let s = (2.0 / (PI * x)).sqrt();
        (s * (p * chi.cos() - q * chi.sin()), s * (p * chi.sin() + q * chi.cos()))
    }
}

#[test]
fn matches_tabulated_values() {
    // Abramowitz & Stegun table 9.1.
    let cases = [
        (1.0, 0.765_197_686_6, 0.088_256_964_2),
        (5.0, -0.177_596_771_3, -0.308_517_625_2),
        (10.0, -0.245_935_764_5, 0.055_671_167_3),
        (15.0, -0.014_224_472_8, 0.205_464_296_0),
    ];
    for (x, j, y) in cases {
        let (gj, gy) = j0_y0(x);
        assert!((gj - j).abs() < 1e-9 && (gy - y).abs() < 1e-9, "x = {x}: {gj} {gy}");
    }
    // Continuity across the switch at x = 12.
    let (a, b) = (j0_y0(12.0), j0_y0(12.0 + 1e-9));
    assert!((a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9, "{a:?} {b:?}");
}
