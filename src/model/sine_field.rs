//! The field terms of the sine rows of a span in closed form
//! (docs/model.md eq. (27c)): the fast form of the right-hand side.
//!
//! For φ_p = √2 sin(pπψ) (p, q = 1 … N the row and column mode numbers,
//! σ = (−1)^(p+q)) the four dense moments of eq. (27b) are, off the
//! diagonal,
//!
//! * B₀ = ∫φ_q'φ_p = K_pq when p + q is odd, 0 otherwise,
//! * B₁ = ∫ψφ_q'φ_p = −½σK_pq,
//! * S₁ = ∫ψφ_q'φ_p' = −G_pq when p + q is odd, 0 otherwise,
//! * S₂ = ∫ψ²φ_q'φ_p' = σG_pq,
//!
//! with K_pq = 4pq/(p² − q²) and G_pq = 4pq(p² + q²)/(p² − q²)², and on it
//! B₀ = 0, B₁ = −½, S₁ = p²π²/2, S₂ = p²π²/3 + ½, S₀ = p²π². Writing
//! B₀ = ½(K − σK) and S₁ = −½(G − σG), the sum B₀u₀ + B₁u₁ + S₁u₂ + S₂u₃ is
//! K(a + σb) + G(c + σd) with a = ½u₀, b = −½(u₀ + u₁), c = −½u₂,
//! d = ½u₂ + u₃: one pass over K and one over G instead of four dense
//! matrices, so the right-hand side reads half the memory and does half
//! the multiply–adds. The rows of each parity share the vector
//! [a + σb | c + σd] and form one matrix–vector product
//! ([`super::matvec`]).
//!
//! Trial functions other than the sines (the guided end's ψ, the ramps of
//! the longitudinal chain) enter as extra columns with their quadrature
//! moments. Their slopes must be constant, so that S₀ = ∫Φ_c'φ_p' vanishes
//! against every sine row (`Moments::new` checks it).

// The row loops index several arrays in step.
#![allow(clippy::needless_range_loop)]

use super::matvec::{RowMajor, simd_available, with_scratch};
use std::f64::consts::PI;

/// The per-instant coefficients of the integrated field terms of eq. (27b)
/// on one row: r_p −= Σ_q [B₀u₀ + B₁u₁ + S₁u₂ + S₂u₃]_pq + a_s0 S₀ x_p with
/// u₀ = a_b0 x + c_b0 ẋ, u₁ = a_b1 x + c_b1 ẋ, u₂ = a_s1 x, u₃ = a_s2 x.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Integrated {
    pub a_s0: f64,
    pub a_b0: f64,
    pub a_b1: f64,
    pub a_s1: f64,
    pub a_s2: f64,
    pub c_b0: f64,
    pub c_b1: f64,
}

/// The sine rows of a basis whose first N functions are √2 sin(pπψ),
/// p = 1 … N.
#[derive(Debug, Clone)]
pub(crate) struct SineRows {
    /// Sine modes N.
    sines: usize,
    /// All columns n (sines, then the extra trial functions).
    n: usize,
    /// Per parity (0: odd modes p = 1, 3, …; 1: even modes), the rows
    /// [K_p· | G_p· | extra columns]: the K and G halves of `half` = N
    /// columns each, then [B₀, B₁, S₁, S₂] of every extra column (the row
    /// padded at its end). The
    /// diagonal slots hold K_pp = 1 and G_pp = p²π²/3 + ½, so that with
    /// z_K = a + b = −½u₁ and z_G = c + d = u₃ there they give B₁ = −½ and
    /// S₂ (B₀ = 0); S₁ = p²π²/2 and S₀ = p²π² multiply x_p alone and are
    /// added apart.
    rows: [RowMajor; 2],
    /// Width of the K and of the G half (N).
    half: usize,
    /// (pπ)² of each sine row.
    k2: Vec<f64>,
}

impl SineRows {
    /// The closed forms for `sines` modes; `extra(p, c)` gives the
    /// quadrature moments [B₀, B₁, S₁, S₂] of sine row p (0-based) against
    /// extra column c.
    pub fn new(sines: usize, n: usize, extra: impl Fn(usize, usize) -> [f64; 4]) -> Self {
        // K and G back to back, without padding between them (the kernel
        // runs over the whole row; padding there would only add traffic).
        let half = sines;
        let extras = n - sines;
        let k2: Vec<f64> = (1..=sines).map(|p| (p as f64 * PI).powi(2)).collect();
        let mut rows =
            [0, 1].map(|parity| RowMajor::zeros(sines.div_ceil(2) - parity * (sines % 2), 2 * half + 4 * extras));
        for p in 1..=sines {
            let row = rows[(p + 1) % 2].row_mut((p - 1) / 2);
            for q in 1..=sines {
                let (pf, qf) = (p as f64, q as f64);
                let d = pf * pf - qf * qf;
                (row[q - 1], row[half + q - 1]) = if q == p {
                    (1.0, k2[p - 1] / 3.0 + 0.5)
                } else {
                    (4.0 * pf * qf / d, 4.0 * pf * qf * (pf * pf + qf * qf) / (d * d))
                };
            }
            for c in 0..extras {
                row[2 * half + 4 * c..2 * half + 4 * c + 4].copy_from_slice(&extra(p - 1, c));
            }
        }
        SineRows {
            sines,
            n,
            rows,
            half,
            k2,
        }
    }

    /// The closed-form moments [B₀, B₁, S₁, S₂] of sine row p against sine
    /// column q (both 0-based) as stored, for tests.
    #[cfg(test)]
    pub fn moments(&self, p: usize, q: usize) -> [f64; 4] {
        let m = &self.rows[p % 2];
        let row = &m.data[(p / 2) * m.cols..];
        let (k, g) = (row[q], row[self.half + q]);
        if p == q {
            return [0.0, -0.5 * k, 0.5 * self.k2[p], g];
        }
        let sigma = if (p + q).is_multiple_of(2) { 1.0 } else { -1.0 };
        let odd = if sigma < 0.0 { 1.0 } else { 0.0 };
        [odd * k, -0.5 * sigma * k, -odd * g, sigma * g]
    }

    /// r_p −= the field terms of every sine row p (`x`, `xd`, `r` over all
    /// n columns; the rows of the extra functions are left alone).
    pub fn subtract(&self, k: &Integrated, x: &[f64], xd: &[f64], r: &mut [f64]) {
        // The two z vectors and the products, in a per-thread scratch
        // buffer (no allocation once it has grown, no clearing).
        with_scratch(2 * self.rows[0].cols + self.half, |buf| {
            self.subtract_in(k, x, xd, r, buf)
        })
    }

    fn subtract_in(&self, k: &Integrated, x: &[f64], xd: &[f64], r: &mut [f64], buf: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if simd_available() {
            // SAFETY: the processor has AVX2 and FMA (checked on the line
            // above; the detection is cached).
            return unsafe { self.subtract_avx2(k, x, xd, r, buf) };
        }
        self.subtract_body(k, x, xd, r, buf)
    }

    /// The same body compiled for AVX2 (its O(n) loops in 256-bit
    /// registers; the arithmetic, and so the rounding, unchanged).
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn subtract_avx2(&self, k: &Integrated, x: &[f64], xd: &[f64], r: &mut [f64], buf: &mut [f64]) {
        self.subtract_body(k, x, xd, r, buf)
    }

    #[inline(always)]
    fn subtract_body(&self, k: &Integrated, x: &[f64], xd: &[f64], r: &mut [f64], buf: &mut [f64]) {
        let (ns, h, cols) = (self.sines, self.half, self.rows[0].cols);
        debug_assert!(x.len() == self.n && xd.len() == self.n && r.len() >= ns);
        let (z_odd, rest) = buf.split_at_mut(cols);
        let (z_even, rest) = rest.split_at_mut(cols);
        let out = &mut rest[..h];
        // 1. the vectors [a + σb | c + σd | extra u] of each row parity.
        //    With u₀ = a_b0 x + c_b0 ẋ, u₁ = a_b1 x + c_b1 ẋ, u₂ = a_s1 x and
        //    u₃ = a_s2 x: a + b = −½u₁, a − b = u₀ + ½u₁, c + d = u₃ and
        //    c − d = −(u₂ + u₃). Column mode q + 1 is odd (σ = +1 with the
        //    odd rows) when q is even.
        let (pk_x, pk_v) = (-0.5 * k.a_b1, -0.5 * k.c_b1);
        let (mk_x, mk_v) = (k.a_b0 + 0.5 * k.a_b1, k.c_b0 + 0.5 * k.c_b1);
        let (pg_x, mg_x) = (k.a_s2, -(k.a_s1 + k.a_s2));
        {
            let (zo_k, zo_g) = z_odd[..2 * h].split_at_mut(h);
            let (ze_k, ze_g) = z_even[..2 * h].split_at_mut(h);
            for q in 0..ns {
                let (xi, vi) = (x[q], xd[q]);
                let (plus_k, minus_k) = (pk_x * xi + pk_v * vi, mk_x * xi + mk_v * vi);
                let (plus_g, minus_g) = (pg_x * xi, mg_x * xi);
                let even = q % 2 == 0;
                zo_k[q] = if even { plus_k } else { minus_k };
                ze_k[q] = if even { minus_k } else { plus_k };
                zo_g[q] = if even { plus_g } else { minus_g };
                ze_g[q] = if even { minus_g } else { plus_g };
            }
        }
        let u = |xi: f64, vi: f64| {
            [
                k.a_b0 * xi + k.c_b0 * vi,
                k.a_b1 * xi + k.c_b1 * vi,
                k.a_s1 * xi,
                k.a_s2 * xi,
            ]
        };
        for zz in [&mut *z_odd, &mut *z_even] {
            for c in 0..self.n - ns {
                zz[2 * h + 4 * c..2 * h + 4 * c + 4].copy_from_slice(&u(x[ns + c], xd[ns + c]));
            }
            zz[2 * h + 4 * (self.n - ns)..].fill(0.0);
        }
        // 2. the products of each parity, then S₁ and S₀ on the diagonal
        let diag = 0.5 * k.a_s1 + k.a_s0;
        for (parity, (m, zz)) in self.rows.iter().zip([&*z_odd, &*z_even]).enumerate() {
            let out = &mut out[..m.rows];
            m.mul_vec(zz, out);
            for (row, acc) in out.iter().enumerate() {
                let p = 2 * row + parity;
                r[p] -= acc + diag * self.k2[p] * x[p];
            }
        }
    }
}
