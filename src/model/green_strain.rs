//! The Green-strain coupling of a lateral span and a longitudinal field
//! (docs/model.md §8, eqs. (29)–(31)), evaluated by Gauss–Legendre
//! quadrature at every right-hand side: with w_ψ = Σ Φ_i' x_i − e and
//! u_ψ = Σ ϕ_i' u_i at the nodes ψ_g, and ε = u_ψ/l + ½ w_ψ²/l² [-],
//!
//! * lateral: r_j −= (EA/l²) Σ_g w_g ε w_ψ Φ_j'(ψ_g),
//! * longitudinal: r_j −= (EA/(2l³)) Σ_g w_g w_ψ² ϕ_j'(ψ_g).
//!
//! The slopes at the nodes are stored as matrices (and their transposes),
//! so that the four sums over the nodes and the modes are matrix–vector
//! products of [`super::matvec`]: the hot loop of the coupled models.

use super::matvec::{RowMajor, with_scratch};

/// The slopes of both fields at the quadrature nodes.
#[derive(Debug, Clone)]
pub(crate) struct GreenStrain {
    /// Quadrature weights w_g.
    weights: Vec<f64>,
    /// Φ_i'(ψ_g), Q × n_lat, and its transpose.
    lat: RowMajor,
    lat_t: RowMajor,
    /// ϕ_i'(ψ_g), Q × n_u, and its transpose.
    ax: RowMajor,
    ax_t: RowMajor,
}

/// The slopes at the nodes `quad` as a Q × n matrix and its n × Q
/// transpose; `slope(ψ, out)` writes the n slopes at ψ.
fn at_nodes(quad: &[(f64, f64)], n: usize, slope: impl Fn(f64, &mut [f64])) -> (RowMajor, RowMajor) {
    let (mut m, mut t) = (RowMajor::zeros(quad.len(), n), RowMajor::zeros(n, quad.len()));
    for (g, &(psi, _)) in quad.iter().enumerate() {
        let row = &mut m.row_mut(g)[..n];
        slope(psi, row);
        for (i, &v) in row.iter().enumerate() {
            t.row_mut(i)[g] = v;
        }
    }
    (m, t)
}

impl GreenStrain {
    /// The coupling at the nodes `quad` [(ψ_g, w_g)]: `lat_slope(ψ, out)`
    /// writes the n_lat lateral slopes Φ_i'(ψ), `ax_slope(ψ, out)` the n_u
    /// longitudinal slopes ϕ_i'(ψ).
    pub fn new(
        quad: &[(f64, f64)],
        n_lat: usize,
        lat_slope: impl Fn(f64, &mut [f64]),
        n_ax: usize,
        ax_slope: impl Fn(f64, &mut [f64]),
    ) -> Self {
        let (lat, lat_t) = at_nodes(quad, n_lat, lat_slope);
        let (ax, ax_t) = at_nodes(quad, n_ax, ax_slope);
        GreenStrain {
            weights: quad.iter().map(|&(_, w)| w).collect(),
            lat,
            lat_t,
            ax,
            ax_t,
        }
    }

    /// rx −= (EA/l²)∫ε w_ψ Φ_j' and ru −= (EA/(2l³))∫w_ψ² ϕ_j' for the
    /// lateral coordinates `x` [m], the sheave-end displacement `e` [m],
    /// the longitudinal coordinates `u` [m], the span length `l` [m] and
    /// the axial stiffness `ea` [N]. Uses the thread's scratch buffer: the
    /// caller must not hold it.
    #[allow(clippy::too_many_arguments)]
    pub fn subtract(&self, x: &[f64], e: f64, u: &[f64], l: f64, ea: f64, rx: &mut [f64], ru: &mut [f64]) {
        let q = self.weights.len();
        let (c_lat, c_ax) = (ea / (l * l), ea / (2.0 * l * l * l));
        let len = self.lat.cols + self.ax.cols + 2 * q + self.lat_t.cols + self.ax_t.cols + rx.len() + ru.len();
        with_scratch(len, |buf| {
            let (xp, rest) = buf.split_at_mut(self.lat.cols);
            let (up, rest) = rest.split_at_mut(self.ax.cols);
            let (w_psi, rest) = rest.split_at_mut(q);
            let (u_psi, rest) = rest.split_at_mut(q);
            let (a, rest) = rest.split_at_mut(self.lat_t.cols);
            let (b, rest) = rest.split_at_mut(self.ax_t.cols);
            let (sx, su) = rest.split_at_mut(rx.len());
            xp[..x.len()].copy_from_slice(x);
            xp[x.len()..].fill(0.0);
            up[..u.len()].copy_from_slice(u);
            up[u.len()..].fill(0.0);
            // 1. the slopes at the nodes
            self.lat.mul_vec(xp, w_psi);
            self.ax.mul_vec(up, u_psi);
            // 2. the weighted strain terms per node
            for g in 0..q {
                let wp = w_psi[g] - e;
                let strain = u_psi[g] / l + 0.5 * wp * wp / (l * l);
                a[g] = self.weights[g] * c_lat * strain * wp;
                b[g] = self.weights[g] * c_ax * wp * wp;
            }
            a[q..].fill(0.0);
            b[q..].fill(0.0);
            // 3. back onto the modes
            self.lat_t.mul_vec(a, sx);
            self.ax_t.mul_vec(b, su);
            for (r, s) in rx.iter_mut().zip(sx.iter()) {
                *r -= s;
            }
            for (r, s) in ru.iter_mut().zip(su.iter()) {
                *r -= s;
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::quadrature::gauss_legendre;
    use std::f64::consts::PI;

    /// The products equal the node-by-node sums of the definition.
    #[test]
    fn the_products_equal_the_sums_at_the_nodes() {
        let quad = gauss_legendre(37);
        let (nl, nu) = (11, 5);
        let lat = |psi: f64, out: &mut [f64]| {
            for (i, o) in out.iter_mut().enumerate() {
                let k = (i + 1) as f64 * PI;
                *o = if i + 1 < nl {
                    2f64.sqrt() * k * (k * psi).cos()
                } else {
                    1.0
                };
            }
        };
        let ax = |i: usize, psi: f64| ((i + 1) as f64 * 0.7 * psi).cos() + 0.1 * i as f64;
        let ax_all = |psi: f64, out: &mut [f64]| {
            for (i, o) in out.iter_mut().enumerate() {
                *o = ax(i, psi);
            }
        };
        let g = GreenStrain::new(&quad, nl, lat, nu, ax_all);
        let x: Vec<f64> = (0..nl).map(|i| 1e-3 * (i as f64 * 0.9).sin()).collect();
        let u: Vec<f64> = (0..nu).map(|i| 1e-4 * (i as f64 * 1.3).cos()).collect();
        let (e, l, ea) = (2e-3, 37.0, 2.1e8);
        let (mut rx, mut ru) = (vec![0.0; nl], vec![0.0; nu]);
        g.subtract(&x, e, &u, l, ea, &mut rx, &mut ru);
        let (c_lat, c_ax) = (ea / (l * l), ea / (2.0 * l * l * l));
        let (mut ex, mut eu) = (vec![0.0; nl], vec![0.0; nu]);
        let mut ls = vec![0.0; nl];
        for &(psi, wt) in &quad {
            lat(psi, &mut ls);
            let w_psi: f64 = ls.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>() - e;
            let u_psi: f64 = (0..nu).map(|i| ax(i, psi) * u[i]).sum();
            let strain = u_psi / l + 0.5 * w_psi * w_psi / (l * l);
            for (r, s) in ex.iter_mut().zip(&ls) {
                *r -= wt * c_lat * strain * w_psi * s;
            }
            for (j, r) in eu.iter_mut().enumerate() {
                *r -= wt * c_ax * w_psi * w_psi * ax(j, psi);
            }
        }
        for (got, want) in [(&rx, &ex), (&ru, &eu)] {
            let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            assert!(scale > 0.0);
            for (a, b) in got.iter().zip(want.iter()) {
                assert!((a - b).abs() <= 1e-12 * scale, "{a} vs {b}");
            }
        }
    }
}
