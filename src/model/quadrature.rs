//! Gauss–Legendre quadrature on [0, 1] (nodes by Newton iteration on the
//! Legendre polynomial; exact for polynomials of degree ≤ 2n − 1).

use std::f64::consts::PI;

/// Nodes ψ_k and weights w_k of the n-point Gauss–Legendre rule on [0, 1].
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        // Tricomi's initial guess for the i-th root of P_n on [−1, 1].
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pn1 = if n <= 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pn1) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push((0.5 * (1.0 - x), 0.5 * w));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_and_trig_exactly() {
        let q = gauss_legendre(40);
        let sum_w: f64 = q.iter().map(|p| p.1).sum();
        assert!((sum_w - 1.0).abs() < 1e-14);
        let p: f64 = q.iter().map(|(x, w)| w * x.powi(79)).sum();
        assert!((p - 1.0 / 80.0).abs() < 1e-14, "{p}");
        // ∫ sin²(20πψ) = 1/2 (wavenumber 40π needs about 40π/2 + 20 nodes)
        let s: f64 = gauss_legendre(90)
            .iter()
            .map(|(x, w)| w * (20.0 * PI * x).sin().powi(2))
            .sum();
        assert!((s - 0.5).abs() < 1e-12, "{s}");
        assert!(q.windows(2).all(|p| p[0].0 < p[1].0));
    }
}
