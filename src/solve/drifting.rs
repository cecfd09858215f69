//! The constant-speed stage with a drifting catenary tension
//! (docs/model.md eq. (33c)).
//!
//! Under a tension law that counts the rope's weight, T_c changes with the
//! travel when the tail ropes do not balance the head ropes, so c² = T_c/ρ
//! drifts through the constant-speed stage while V, A_x = 0 and θ̇ = Ω stay
//! constant, and c² is linear in t (rate ċ²). Each sample interval
//! [t_k, t_k + Δ] is solved by the fourth-order Magnus exponential at its
//! midpoint: the sheave motion of order m is carried by the oscillator
//! o = (sin(mθ + φ), cos(mθ + φ)), ȯ = mΩ (o₂, −o₁), so with
//!
//!   d/dt [y; o] = A(c²) [y; o],   A = [[S(c²), B_m], [0, W_m]],   W_m = [[0, mΩ], [−mΩ, 0]],
//!
//! the interval's propagator is exp(Δ A + (Δ³/12)[Ȧ, A]) at the midpoint
//! tension, Ȧ = ċ² ∂A/∂c² (without the commutator: the exponential
//! midpoint rule, second order in Δ).
//! The top blocks Φ(c²) and G_m(c²) (the forced response to a
//! unit wobble over Δ) are analytic in c² (entire without damping); no particular solution
//! is needed, so a natural frequency crossing the excitation is no special
//! case. Φ and G_m are expanded in a Chebyshev series in c² over the
//! stage's range, from the exponentials at 6 Chebyshev nodes (12 if the
//! series has not converged at 6), truncated where its coefficients fall
//! below 1e-11 of each row's scale; so the stage costs a few exponentials
//! and one combination of three or four matrices per interval. Against
//! time stepping the cycle maximum agrees to 5.8e-8 with a 0.5 % drift and
//! 2.4e-8 with a 9 % drift (`tests/lti.rs`).

use super::kernels::{apply_blocks, expm, shifted_multiple};
use crate::model::catenary::{Catenary, OperatingPoint};
use crate::model::excitation::{EndMotion, Excitation};
use nalgebra::DMatrix;

/// Chebyshev nodes tried: the series must have converged within them.
const NODES: [usize; 2] = [6, 12];

/// Chebyshev nodes tried for an accelerating or decelerating stage, whose
/// propagators follow the speed, the tension and the sheave rate.
const VARYING_NODES: [usize; 3] = [12, 24, 48];

/// Chebyshev coefficients smaller than this fraction of each row's largest
/// entry are dropped; the last two of the series must be below it. The
/// exponentials' own rounding puts the coefficients' floor near 5e-13 of
/// the row (seen on the P16 catenary at 10 modes).
pub(super) const TOL: f64 = 1e-11;

/// One forcing term of a block: order index into the unit responses, its
/// order m, amplitude [m] and phase φ [rad].
struct Term {
    order: usize,
    m: u32,
    amplitude: f64,
    /// sin φ and cos φ.
    phase: (f64, f64),
}

/// Interpolated propagators of one drifting stage.
pub(super) struct Drifting {
    dim: usize,
    /// The Chebyshev coefficients of Φ (each column-major dim × dim).
    phi: Vec<Vec<f64>>,
    /// The Chebyshev coefficients of G_m for each distinct order (each
    /// column-major dim × 2; columns: the responses to o₁ = 1 and to o₂ = 1
    /// at the interval start).
    forced: Vec<Vec<Vec<f64>>>,
    /// The forcing terms of each block.
    blocks: Vec<Vec<Term>>,
    /// T_k(u) at each interval's parameter (intervals × terms, the most
    /// any series keeps; a series of fewer terms uses the first of them).
    weights: Vec<f64>,
    terms: usize,
}

/// Scratch for one interval: the interpolated Φ and G_m.
pub(super) struct Scratch {
    phi: Vec<f64>,
    forced: Vec<Vec<f64>>,
}

impl Drifting {
    /// Set up the stage: `op` carries V and A_x (its c² and end motion are
    /// ignored), `c2_mid` the squared wave speed at each interval's
    /// midpoint [m²/s²], `omega` the sheave rate Ω [rad/s] and `dt` the
    /// interval Δ [s]. None when the Chebyshev series of the propagators
    /// has not converged within the nodes of [`NODES`] (the caller then
    /// time-steps).
    pub(super) fn new(
        cat: &Catenary,
        op: &OperatingPoint,
        c2_mid: &[f64],
        c2_rate: f64,
        excs: &[Excitation],
        omega: f64,
        dt: f64,
    ) -> Option<Self> {
        let lo = c2_mid.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = c2_mid.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo) {
            return None;
        }
        let (mid, half) = (0.5 * (hi + lo), 0.5 * (hi - lo));
        let at: Vec<f64> = c2_mid.iter().map(|&c2| ((c2 - mid) / half).clamp(-1.0, 1.0)).collect();
        Self::interpolated(cat.dim(), excs, &at, &NODES, false, |x, ms| {
            Exponentials::at(
                cat,
                &OperatingPoint {
                    c2: mid + half * x,
                    ..*op
                },
                ms,
                omega,
                dt,
                c2_rate,
            )
        })
    }

    /// The propagators of an accelerating or decelerating stage
    /// (docs/model.md eq. (33e)) from `t0` [s]: each of its `intervals` of
    /// length `dt` [s] by the fourth-order Magnus method at its midpoint
    /// of the augmented matrix's rate, expanded in a Chebyshev series in
    /// time over the stage. `op_at(t)` is the operating point at t (its end
    /// motion ignored) and `rates_at(t)` the sheave angle's rate and
    /// acceleration (θ̇ [rad/s], θ̈ [rad/s²]). None when the series has not
    /// converged within the nodes of [`VARYING_NODES`].
    pub(super) fn varying(
        cat: &Catenary,
        excs: &[Excitation],
        (t0, intervals): (f64, usize),
        dt: f64,
        op_at: impl Fn(f64) -> OperatingPoint,
        rates_at: impl Fn(f64) -> (f64, f64),
    ) -> Option<Self> {
        let (at, mid, half) = midpoint_map(t0, intervals, dt)?;
        Self::interpolated(cat.dim(), excs, &at, &VARYING_NODES, true, |x, ms| {
            let t = mid + half * x;
            let matrix = |t: f64| {
                let (thd, thdd) = rates_at(t);
                augmented(cat, &op_at(t), ms, thd, thdd)
            };
            Exponentials::magnus(cat.dim(), ms.len(), &matrix, t, dt)
        })
    }

    /// The Chebyshev series of the interval propagators: `node(x, ms)`
    /// gives Φ and every order's G_m at the parameter x ∈ [−1, 1] (the
    /// orders `ms`), `at` is each interval's parameter; the first node
    /// count of `nodes` at which the series has converged is used. With
    /// `each_its_own` every series keeps its own terms, else all keep the
    /// most any needs (the drifting stage's arithmetic as it was).
    fn interpolated(
        dim: usize,
        excs: &[Excitation],
        at: &[f64],
        nodes: &[usize],
        each_its_own: bool,
        node: impl Fn(f64, &[u32]) -> Exponentials,
    ) -> Option<Self> {
        let mut ms: Vec<u32> = Vec::new();
        let blocks = terms_of(excs, &mut ms);
        for &n in nodes {
            let u = chebyshev_nodes(n);
            let values: Vec<Exponentials> = u.iter().map(|&x| node(x, &ms)).collect();
            let phi = chebyshev_coefficients(&u, &values.iter().map(|v| v.phi.as_slice()).collect::<Vec<_>>());
            let forced: Vec<Vec<Vec<f64>>> = (0..ms.len())
                .map(|k| chebyshev_coefficients(&u, &values.iter().map(|v| v.forced[k].as_slice()).collect::<Vec<_>>()))
                .collect();
            // Converged: the last two coefficients are negligible; keep the
            // terms up to the last that is not (each series its own).
            let needed = |c: &[Vec<f64>], cols: usize| {
                let scale = row_scale(&c[0], dim, cols);
                let small = |k: usize| small_against(&c[k], &scale, dim, cols);
                if !(small(n - 1) && small(n - 2)) {
                    return None;
                }
                Some((0..n).rev().find(|&k| !small(k)).unwrap_or(0) + 1)
            };
            let Some(phi_terms) = needed(&phi, dim) else {
                continue;
            };
            let Some(forced_terms) = forced.iter().map(|f| needed(f, 2)).collect::<Option<Vec<usize>>>() else {
                continue;
            };
            let terms = forced_terms.iter().copied().fold(phi_terms, usize::max);
            let (phi_terms, forced_terms) = if each_its_own {
                (phi_terms, forced_terms)
            } else {
                (terms, vec![terms; forced_terms.len()])
            };
            let weights = at.iter().flat_map(|&x| chebyshev_t(x, terms)).collect();
            return Some(Drifting {
                dim,
                phi: phi.into_iter().take(phi_terms).collect(),
                forced: forced
                    .into_iter()
                    .zip(forced_terms)
                    .map(|(f, t)| f.into_iter().take(t).collect())
                    .collect(),
                blocks,
                weights,
                terms,
            });
        }
        None
    }

    /// The propagators of a stage from the Chebyshev coefficients of Φ
    /// (`phi`) and of each order's G_m (`forced`, the orders `ms`), the
    /// blocks' wobble `excs` and each interval's parameter `at` ∈ [−1, 1].
    /// None when a block has an order that is not in `ms`.
    pub(super) fn from_series(
        dim: usize,
        ms: &[u32],
        phi: Vec<Vec<f64>>,
        forced: Vec<Vec<Vec<f64>>>,
        excs: &[Excitation],
        at: &[f64],
    ) -> Option<Self> {
        let mut all = ms.to_vec();
        let blocks = terms_of(excs, &mut all);
        if all.len() != ms.len() {
            return None;
        }
        let terms = forced.iter().map(Vec::len).fold(phi.len(), usize::max);
        Some(Drifting {
            dim,
            phi,
            forced,
            blocks,
            weights: at.iter().flat_map(|&x| chebyshev_t(x, terms)).collect(),
            terms,
        })
    }

    /// Scratch buffers for [`Drifting::advance`].
    pub(super) fn scratch(&self) -> Scratch {
        Scratch {
            phi: vec![0.0; self.dim * self.dim],
            forced: vec![vec![0.0; 2 * self.dim]; self.forced.len()],
        }
    }

    /// Advance every block over interval `k` from `y` (at its start, where
    /// the sheave angle is `theta`) into `out`.
    pub(super) fn advance(&self, k: usize, theta: f64, y: &[f64], out: &mut [f64], s: &mut Scratch) {
        #[cfg(target_arch = "x86_64")]
        if crate::model::matvec::simd_available() {
            // SAFETY: the processor has AVX2 and FMA (checked on the line
            // above; the detection is cached).
            return unsafe { self.advance_avx2(k, theta, y, out, s) };
        }
        self.advance_body(k, theta, y, out, s)
    }

    /// [`Drifting::advance`] compiled for AVX2 (the same arithmetic: no
    /// fused multiply–adds are formed, so the same rounding).
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn advance_avx2(&self, k: usize, theta: f64, y: &[f64], out: &mut [f64], s: &mut Scratch) {
        self.advance_body(k, theta, y, out, s)
    }

    #[inline(always)]
    fn advance_body(&self, k: usize, theta: f64, y: &[f64], out: &mut [f64], s: &mut Scratch) {
        let d = self.dim;
        let w = &self.weights[k * self.terms..(k + 1) * self.terms];
        combine(&self.phi, w, &mut s.phi);
        for (f, coefficients) in s.forced.iter_mut().zip(&self.forced) {
            combine(coefficients, w, f);
        }
        apply_blocks(&s.phi, d, y, out);
        let unit = theta.sin_cos();
        for (ob, terms) in out.chunks_exact_mut(d).zip(&self.blocks) {
            for t in terms {
                let (o1, o2) = shifted_multiple(unit, t.m, t.phase);
                let (g1, g2) = s.forced[t.order].split_at(d);
                for ((o, &a), &b) in ob.iter_mut().zip(g1).zip(g2) {
                    *o += t.amplitude * (a * o1 + b * o2);
                }
            }
        }
    }
}

/// The midpoints t0 + (k + ½)Δ of `intervals` intervals of length `dt`,
/// mapped to [−1, 1] over their range, and the map's centre and
/// half-width [s]; None for fewer than two intervals.
pub(super) fn midpoint_map(t0: f64, intervals: usize, dt: f64) -> Option<(Vec<f64>, f64, f64)> {
    let t_mid: Vec<f64> = (0..intervals).map(|k| t0 + (k as f64 + 0.5) * dt).collect();
    let (first, last) = (*t_mid.first()?, *t_mid.last()?);
    if last.partial_cmp(&first) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let (mid, half) = (0.5 * (last + first), 0.5 * (last - first));
    let at = t_mid.iter().map(|&t| ((t - mid) / half).clamp(-1.0, 1.0)).collect();
    Some((at, mid, half))
}

/// The forcing terms of each block of `excs`, their orders indexed into
/// `ms` (orders not yet in it are appended).
fn terms_of(excs: &[Excitation], ms: &mut Vec<u32>) -> Vec<Vec<Term>> {
    excs.iter()
        .map(|exc| {
            exc.orders
                .iter()
                .filter(|o| o.amplitude != 0.0)
                .map(|o| {
                    let order = ms.iter().position(|&m| m == o.m).unwrap_or_else(|| {
                        ms.push(o.m);
                        ms.len() - 1
                    });
                    Term {
                        order,
                        m: o.m,
                        amplitude: o.amplitude,
                        phase: o.phase.sin_cos(),
                    }
                })
                .collect()
        })
        .collect()
}

/// out = Σ_k w_k c_k, element by element in chunks of [`CHUNK`] kept in
/// registers (the terms in order, each sum from 0: the rounding of adding
/// one term at a time to the whole output).
#[inline(always)]
fn combine(c: &[Vec<f64>], w: &[f64], out: &mut [f64]) {
    let len = out.len();
    let whole = len - len % CHUNK;
    for (i, o) in out[..whole].chunks_exact_mut(CHUNK).enumerate() {
        let mut acc = [0.0; CHUNK];
        for (v, &wk) in c.iter().zip(w) {
            for (a, &x) in acc.iter_mut().zip(&v[i * CHUNK..(i + 1) * CHUNK]) {
                *a += wk * x;
            }
        }
        o.copy_from_slice(&acc);
    }
    for (e, o) in out.iter_mut().enumerate().skip(whole) {
        *o = 0.0;
        for (v, &wk) in c.iter().zip(w) {
            *o += wk * v[e];
        }
    }
}

/// The entries [`combine`] sums together.
const CHUNK: usize = 16;

/// The n Chebyshev points of the first kind on [−1, 1].
pub(super) fn chebyshev_nodes(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (std::f64::consts::PI * (2 * i + 1) as f64 / (2 * n) as f64).cos())
        .collect()
}

/// T_0(x) … T_{n−1}(x).
pub(super) fn chebyshev_t(x: f64, n: usize) -> Vec<f64> {
    let mut t = Vec::with_capacity(n);
    for k in 0..n {
        t.push(match k {
            0 => 1.0,
            1 => x,
            _ => 2.0 * x * t[k - 1] - t[k - 2],
        });
    }
    t
}

/// The coefficients c_k of Σ_k c_k T_k(u) interpolating `values` (one
/// matrix per node of `u`, the first-kind Chebyshev points).
pub(super) fn chebyshev_coefficients(u: &[f64], values: &[&[f64]]) -> Vec<Vec<f64>> {
    let n = u.len();
    let len = values[0].len();
    let t: Vec<Vec<f64>> = u.iter().map(|&x| chebyshev_t(x, n)).collect();
    (0..n)
        .map(|k| {
            let f = if k == 0 { 1.0 / n as f64 } else { 2.0 / n as f64 };
            (0..len)
                .map(|e| f * values.iter().zip(&t).map(|(v, ti)| v[e] * ti[k]).sum::<f64>())
                .collect()
        })
        .collect()
}

/// The largest |entry| of each row of a column-major dim × cols matrix.
pub(super) fn row_scale(a: &[f64], dim: usize, cols: usize) -> Vec<f64> {
    (0..dim)
        .map(|i| (0..cols).map(|j| a[j * dim + i].abs()).fold(0.0, f64::max))
        .collect()
}

/// Whether every entry of `c` is below [`TOL`] of its row's scale.
pub(super) fn small_against(c: &[f64], scale: &[f64], dim: usize, cols: usize) -> bool {
    (0..dim).all(|i| (0..cols).all(|j| c[j * dim + i].abs() <= TOL * scale[i].max(f64::MIN_POSITIVE)))
}

/// Φ and every order's G_m at one tension.
pub(super) struct Exponentials {
    /// Column-major dim × dim.
    pub(super) phi: Vec<f64>,
    /// Per order, column-major dim × 2.
    pub(super) forced: Vec<Vec<f64>>,
}

impl Exponentials {
    /// The exponential over Δ of the augmented system of all orders `ms`
    /// at the operating point `op` (the interval's midpoint), with the
    /// fourth-order Magnus correction of a c² that changes at the rate
    /// `c2_rate` [m²/s³]: one matrix, dim + 2·orders square.
    fn at(cat: &Catenary, op: &OperatingPoint, ms: &[u32], omega: f64, dt: f64, c2_rate: f64) -> Self {
        let dim = cat.dim();
        let size = dim + 2 * ms.len();
        // θ̈ = 0: e = o₁, ė = mΩ o₂, ë = −(mΩ)² o₁, the unit wobble's sin
        // and cos parts the forcing of o₁ and o₂.
        let mut a = augmented(cat, op, ms, omega, 0.0) * dt;
        if c2_rate != 0.0 {
            // Ω = Δ A(t_mid) + (Δ³/12) [Ȧ, A(t_mid)] (eq. (33c)): Ȧ = ċ² ∂A/∂c²,
            // nonzero in the catenary block only (the forcing B_m does not
            // depend on the tension). ∂S/∂c² by a central difference (S is
            // affine in c² but for the damping's √c²).
            let dc2 = 1e-3 * op.c2;
            let (sp, sm) = (
                cat.state_matrix(&OperatingPoint { c2: op.c2 + dc2, ..*op }),
                cat.state_matrix(&OperatingPoint { c2: op.c2 - dc2, ..*op }),
            );
            let mut rate = DMatrix::<f64>::zeros(size, size);
            for i in 0..dim {
                for j in 0..dim {
                    rate[(i, j)] = c2_rate * (sp[i * dim + j] - sm[i * dim + j]) / (2.0 * dc2);
                }
            }
            // (Δ³/12)(Ȧ A − A Ȧ) = (Δ²/12)(Ȧ a − a Ȧ) with a = Δ A.
            let commutator = &rate * &a - &a * &rate;
            a += commutator * (dt * dt / 12.0);
        }
        Self::of(&expm(&a), dim, ms.len())
    }

    /// The exponential over Δ = `dt` of the augmented system `matrix(t)`
    /// (catenary block `dim`, `orders` oscillators) on the interval of
    /// midpoint `t` by the fourth-order Magnus method at the two Gauss
    /// points t ∓ (√3/6)Δ (eq. (33e)):
    /// Ω = (Δ/2)(A₁ + A₂) + (√3/12) Δ² [A₂, A₁].
    pub(super) fn magnus(dim: usize, orders: usize, matrix: &impl Fn(f64) -> DMatrix<f64>, t: f64, dt: f64) -> Self {
        let c = 3f64.sqrt() / 6.0 * dt;
        let (a1, a2) = (matrix(t - c), matrix(t + c));
        let commutator = &a2 * &a1 - &a1 * &a2;
        let omega = (a1 + a2) * (0.5 * dt) + commutator * (3f64.sqrt() / 12.0 * dt * dt);
        Self::of(&expm(&omega), dim, orders)
    }

    /// Φ (the top-left dim × dim block) and each order's G_m (its two
    /// columns of the top-right block) of an augmented exponential.
    fn of(e: &DMatrix<f64>, dim: usize, orders: usize) -> Self {
        let block = |c0: usize, cols: usize| -> Vec<f64> {
            (c0..c0 + cols)
                .flat_map(|j| (0..dim).map(move |i| (i, j)))
                .map(|(i, j)| e[(i, j)])
                .collect()
        };
        Exponentials {
            phi: block(0, dim),
            forced: (0..orders).map(|k| block(dim + 2 * k, 2)).collect(),
        }
    }
}

/// The augmented matrix A (not scaled by Δ) of the catenary and one unit
/// oscillator o = (sin(mθ + φ), cos(mθ + φ)) per order of `ms` at the
/// operating point `op`, sheave rate θ̇ = `thd` [rad/s] and acceleration
/// θ̈ = `thdd` [rad/s²] (eq. (33e)): ȯ = mθ̇ (o₂, −o₁), and the wobble
/// e = o₁ has ė = mθ̇ o₂ and ë = mθ̈ o₂ − (mθ̇)² o₁.
pub(super) fn augmented(cat: &Catenary, op: &OperatingPoint, ms: &[u32], thd: f64, thdd: f64) -> DMatrix<f64> {
    let dim = cat.dim();
    let s = cat.state_matrix(op);
    let size = dim + 2 * ms.len();
    let mut a = DMatrix::<f64>::zeros(size, size);
    for i in 0..dim {
        for j in 0..dim {
            a[(i, j)] = s[i * dim + j];
        }
    }
    let mut b = vec![0.0; dim];
    for (k, &m) in ms.iter().enumerate() {
        let mf = f64::from(m);
        let w = mf * thd;
        let c = dim + 2 * k;
        let parts = [
            EndMotion {
                e: 1.0,
                ed: 0.0,
                edd: -w * w,
            },
            EndMotion {
                e: 0.0,
                ed: w,
                edd: mf * thdd,
            },
        ];
        for (col, end) in parts.into_iter().enumerate() {
            cat.end_forcing(op, end, &mut b);
            for (i, &bi) in b.iter().enumerate() {
                a[(i, c + col)] = bi;
            }
        }
        a[(c, c + 1)] = w;
        a[(c + 1, c)] = -w;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Chebyshev coefficients at n nodes reproduce a polynomial of
    /// lower degree exactly (its own coefficients, the rest zero).
    #[test]
    fn chebyshev_series_of_a_polynomial() {
        let u = chebyshev_nodes(8);
        // p = 2 T_0 − T_1 + 0.5 T_3 + 0.25 T_5.
        let p = |x: f64| {
            let t = chebyshev_t(x, 6);
            2.0 * t[0] - t[1] + 0.5 * t[3] + 0.25 * t[5]
        };
        let values: Vec<Vec<f64>> = u.iter().map(|&x| vec![p(x), 3.0 * p(x)]).collect();
        let refs: Vec<&[f64]> = values.iter().map(|v| v.as_slice()).collect();
        let c = chebyshev_coefficients(&u, &refs);
        let want = [2.0, -1.0, 0.0, 0.5, 0.0, 0.25, 0.0, 0.0];
        for (k, w) in want.iter().enumerate() {
            assert!((c[k][0] - w).abs() < 1e-14, "c_{k} = {} vs {w}", c[k][0]);
            assert!((c[k][1] - 3.0 * w).abs() < 1e-14);
        }
    }
}
