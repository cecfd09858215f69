//! Exact solution of the constant-speed stage.
//!
//! With V constant, A_x = 0, T_c constant and θ̇ = Ω constant, the
//! catenary ODE is linear time-invariant with harmonic forcing:
//! ẏ = S y + Σ_k Im[F_k e^{iφ_k(t)}], φ_k = m_k θ(t), ω_k = m_k Ω.
//! Its solution is y = y_p + z with the particular solution
//! y_p = Σ_k Im[Y_k e^{iφ_k}], (iω_k I − S) Y_k = F_k, and the free part
//! z(t + Δ) = Φ z(t), Φ = exp(SΔ) (balanced, then scaling and squaring
//! with a Taylor polynomial). Sampling every Δ gives the state exactly (to
//! round-off) at each sample; the maximum over the stage comes from septic
//! Hermite interpolants (docs/model.md eq. (33d): the cycle driver
//! evaluates the derivative and the midpoint's jerk at the samples, so Δ
//! can be the full step limit). This is the speed-up
//! the sweeps issue allows for the constant-speed stage; `tests/lti.rs`
//! checks it against full time stepping.

use super::drifting::Drifting;
use crate::model::catenary::{Catenary, OperatingPoint};
use crate::model::excitation::{EndMotion, Excitation};
use nalgebra::{Complex, DMatrix, DVector};

/// One harmonic of the forcing with its particular solution.
struct Harmonic {
    /// Order m_k.
    m: u32,
    /// sin φ_k and cos φ_k of its phase φ_k.
    phase: (f64, f64),
    /// Re Y_k (coefficient of sin φ_k) and Im Y_k (of cos φ_k).
    sin_part: Vec<f64>,
    cos_part: Vec<f64>,
}

/// The exact propagator of one constant-speed stage, for one or several
/// independent copies (blocks) of the same catenary, each under its own
/// excitation (the forcing columns of the worst-phase envelope).
pub struct ConstantStage {
    /// Dimension of one block.
    dim: usize,
    kind: Kind,
    /// Start of the stage [s].
    pub t0: f64,
    /// Sample interval Δ [s].
    pub dt: f64,
    /// Number of intervals.
    pub intervals: usize,
}

/// How the stage advances.
enum Kind {
    /// Constant T_c: y = y_p + z, z(t + Δ) = e^{SΔ} z(t) (eq. (33)).
    Constant {
        phi: Vec<f64>,
        /// The harmonics of each block.
        harmonics: Vec<Vec<Harmonic>>,
    },
    /// Drifting T_c: each interval frozen at its midpoint tension (eq. (33c)).
    Drifting(Drifting),
}

/// sin(mθ + φ) and cos(mθ + φ) from (sin θ, cos θ) and (sin φ, cos φ): the
/// Chebyshev recurrence to mθ, then the angle sum (no further sin_cos).
#[inline]
pub(super) fn shifted_multiple((s1, c1): (f64, f64), m: u32, (sp, cp): (f64, f64)) -> (f64, f64) {
    let (mut s_prev, mut c_prev, mut s_m, mut c_m) = (0.0, 1.0, s1, c1);
    for _ in 1..m {
        let (s_next, c_next) = (2.0 * c1 * s_m - s_prev, 2.0 * c1 * c_m - c_prev);
        (s_prev, c_prev, s_m, c_m) = (s_m, c_m, s_next, c_next);
    }
    (s_m * cp + c_m * sp, c_m * cp - s_m * sp)
}

/// The sample intervals of a stage [t0, t1]: as few as keep each at most
/// `dt_max` long (at least one), and their length Δ [s].
pub(super) fn sampling(t0: f64, t1: f64, dt_max: f64) -> (usize, f64) {
    let intervals = ((t1 - t0) / dt_max).ceil().max(1.0) as usize;
    (intervals, (t1 - t0) / intervals as f64)
}

/// The sheave-end forcing of e = A sin φ at φ̇ = w (φ̈ = 0), split into its
/// sin φ part (e = A, ë = −A w², into `sin_part`) and its cos φ part
/// (ė = A w, into `cos_part`): b = sin φ · sin_part + cos φ · cos_part.
pub(super) fn harmonic_forcing(
    cat: &Catenary,
    op: &OperatingPoint,
    amp: f64,
    w: f64,
    sin_part: &mut [f64],
    cos_part: &mut [f64],
) {
    cat.end_forcing(
        op,
        EndMotion {
            e: amp,
            ed: 0.0,
            edd: -amp * w * w,
        },
        sin_part,
    );
    cat.end_forcing(
        op,
        EndMotion {
            e: 0.0,
            ed: amp * w,
            edd: 0.0,
        },
        cos_part,
    );
}

/// exp(A) for a small dense matrix: balanced by a diagonal similarity of
/// powers of two, B = D⁻¹AD (exact; the catenary's displacement and
/// velocity rows differ in scale by the modal frequencies, so ‖B‖ is far
/// below ‖A‖ and needs fewer squarings), then exp(A) = D exp(B) D⁻¹.
pub fn expm(a: &DMatrix<f64>) -> DMatrix<f64> {
    let mut b = a.clone();
    let d = balance(&mut b);
    let mut e = expm_unbalanced(&b);
    let n = a.nrows();
    for j in 0..n {
        for i in 0..n {
            e[(i, j)] *= d[i] / d[j];
        }
    }
    e
}

/// Balance `a` in place to D⁻¹AD by powers of two (the Parlett–Reinsch
/// iteration without permutations) and return the diagonal of D.
fn balance(a: &mut DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    for _sweep in 0..20 {
        let mut changed = false;
        for i in 0..n {
            let c: f64 = (0..n).filter(|&j| j != i).map(|j| a[(j, i)].abs()).sum();
            let r: f64 = (0..n).filter(|&j| j != i).map(|j| a[(i, j)].abs()).sum();
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut cc, mut rr, mut f) = (c, r, 1.0);
            while cc < 0.5 * rr {
                (cc, rr, f) = (2.0 * cc, 0.5 * rr, 2.0 * f);
            }
            while cc >= 2.0 * rr {
                (cc, rr, f) = (0.5 * cc, 2.0 * rr, 0.5 * f);
            }
            if cc + rr < 0.95 * (c + r) {
                changed = true;
                d[i] *= f;
                for j in 0..n {
                    a[(j, i)] *= f;
                    a[(i, j)] /= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// exp(A) by scaling and squaring with the Taylor polynomial of degree 12
/// at ‖X‖∞ ≤ 1/4 (remainder below 2.4e-18 of the result), evaluated by the
/// Paterson–Stockmeyer scheme in X³ (six products instead of twelve).
fn expm_unbalanced(a: &DMatrix<f64>) -> DMatrix<f64> {
    let norm = a
        .row_iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = 1.0;
    while norm * scale > 0.25 {
        scale *= 0.5;
        squarings += 1;
    }
    let x = a * scale;
    let n = a.nrows();
    let identity = DMatrix::<f64>::identity(n, n);
    let x2 = &x * &x;
    let x3 = &x2 * &x;
    // 1/k! for k = 0 … 12.
    let mut inv_fact = [1.0; 13];
    for k in 1..13 {
        inv_fact[k] = inv_fact[k - 1] / k as f64;
    }
    // B_j = Σ_{i<3} X^i/(3j + i)!, T = B_0 + X³(B_1 + X³(B_2 + X³(B_3 + X³ B_4))), B_4 = I/12!.
    let block = |j: usize| &identity * inv_fact[3 * j] + &x * inv_fact[3 * j + 1] + &x2 * inv_fact[3 * j + 2];
    let mut result = &identity * inv_fact[12];
    for j in (0..4).rev() {
        result = &x3 * &result + block(j);
    }
    for _ in 0..squarings {
        result = &result * &result;
    }
    result
}

impl ConstantStage {
    /// Set up the stage [t0, t1] at operating point `op` (its end motion
    /// ignored) with sheave angle rate `omega` [rad/s] and sample interval
    /// at most `dt_max`. None when a harmonic sits on a natural frequency
    /// (singular system): the caller then time-steps.
    pub fn new(
        cat: &Catenary,
        op: &OperatingPoint,
        exc: &Excitation,
        omega: f64,
        t0: f64,
        t1: f64,
        dt_max: f64,
    ) -> Option<Self> {
        Self::blocks(cat, op, std::slice::from_ref(exc), omega, t0, t1, dt_max)
    }

    /// [`ConstantStage::new`] for one block per excitation in `excs`, all
    /// sharing one propagator e^{SΔ}; the state is the blocks one after
    /// another.
    pub fn blocks(
        cat: &Catenary,
        op: &OperatingPoint,
        excs: &[Excitation],
        omega: f64,
        t0: f64,
        t1: f64,
        dt_max: f64,
    ) -> Option<Self> {
        let dim = cat.dim();
        let s = DMatrix::from_row_slice(dim, dim, &cat.state_matrix(op));
        let (intervals, dt) = sampling(t0, t1, dt_max);
        let phi_m = expm(&(&s * dt));
        // Column-major, so Φ z is a sequence of vectorisable axpy passes.
        let phi: Vec<f64> = phi_m.as_slice().to_vec();
        let sc: DMatrix<Complex<f64>> = s.map(|x| Complex::new(x, 0.0));
        let mut all = Vec::new();
        let mut a = vec![0.0; dim];
        let mut b = vec![0.0; dim];
        for exc in excs {
            let mut harmonics = Vec::new();
            for o in exc.orders.iter().filter(|o| o.amplitude != 0.0) {
                let m = f64::from(o.m);
                let w = m * omega;
                let amp = o.amplitude;
                // e = A sin φ: the sin φ and cos φ parts of the forcing.
                harmonic_forcing(cat, op, amp, w, &mut a, &mut b);
                let rhs = DVector::from_iterator(dim, a.iter().zip(&b).map(|(&x, &y)| Complex::new(x, y)));
                let lhs = DMatrix::<Complex<f64>>::identity(dim, dim) * Complex::new(0.0, w) - &sc;
                let y = lhs.lu().solve(&rhs)?;
                if !y.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
                    return None;
                }
                harmonics.push(Harmonic {
                    m: o.m,
                    phase: o.phase.sin_cos(),
                    sin_part: y.iter().map(|z| z.re).collect(),
                    cos_part: y.iter().map(|z| z.im).collect(),
                });
            }
            all.push(harmonics);
        }
        Some(ConstantStage {
            dim,
            kind: Kind::Constant { phi, harmonics: all },
            t0,
            dt,
            intervals,
        })
    }

    /// The stage `(t0, t1)` at constant V, A_x = 0 and sheave rate `omega`
    /// [rad/s] with a tension that drifts (eq. (33c)): `op` carries V and
    /// A_x, `c2_at(t)` is c² at time t [m²/s²] (changing at the rate
    /// `c2_rate` [m²/s³]), sampled at the midpoint
    /// of each interval (at most `dt_max` long). One block per excitation
    /// of `excs`. None when the propagators cannot be interpolated.
    #[allow(clippy::too_many_arguments)]
    pub fn drifting(
        cat: &Catenary,
        op: &OperatingPoint,
        c2_at: impl Fn(f64) -> f64,
        c2_rate: f64,
        excs: &[Excitation],
        omega: f64,
        (t0, t1): (f64, f64),
        dt_max: f64,
    ) -> Option<Self> {
        let (intervals, dt) = sampling(t0, t1, dt_max);
        let c2: Vec<f64> = (0..intervals).map(|k| c2_at(t0 + (k as f64 + 0.5) * dt)).collect();
        Some(ConstantStage {
            dim: cat.dim(),
            kind: Kind::Drifting(Drifting::new(cat, op, &c2, c2_rate, excs, omega, dt)?),
            t0,
            dt,
            intervals,
        })
    }

    /// An accelerating or decelerating stage `(t0, t1)` interval by
    /// interval (docs/model.md eq. (33e)): `op_at(t)` is the operating point
    /// at t (its end motion ignored), `rates_at(t)` the sheave angle's rate
    /// θ̇ [rad/s] and acceleration θ̈ [rad/s²]; intervals at most `dt_max`
    /// long. One block per excitation of `excs`. None when the propagators
    /// cannot be interpolated (the caller then time-steps).
    pub fn varying(
        cat: &Catenary,
        excs: &[Excitation],
        (t0, t1): (f64, f64),
        dt_max: f64,
        op_at: impl Fn(f64) -> OperatingPoint,
        rates_at: impl Fn(f64) -> (f64, f64),
    ) -> Option<Self> {
        let (intervals, dt) = sampling(t0, t1, dt_max);
        if intervals < 2 {
            return None;
        }
        Some(ConstantStage {
            dim: cat.dim(),
            kind: Kind::Drifting(Drifting::varying(cat, excs, (t0, intervals), dt, op_at, rates_at)?),
            t0,
            dt,
            intervals,
        })
    }

    /// A stage of `intervals` intervals of length `dt` from `t0` propagated
    /// by the interpolated propagators `drift` (blocks of `dim`).
    pub(super) fn from_drifting(dim: usize, drift: Drifting, t0: f64, dt: f64, intervals: usize) -> Self {
        ConstantStage {
            dim,
            kind: Kind::Drifting(drift),
            t0,
            dt,
            intervals,
        }
    }

    /// The particular solution at sheave angle θ, added into `out`.
    fn add_particular(dim: usize, harmonics: &[Vec<Harmonic>], theta: f64, sign: f64, out: &mut [f64]) {
        let unit = theta.sin_cos();
        for (block, harmonics) in out.chunks_exact_mut(dim).zip(harmonics) {
            for h in harmonics {
                let (s, c) = shifted_multiple(unit, h.m, h.phase);
                for ((o, &ps), &pc) in block.iter_mut().zip(&h.sin_part).zip(&h.cos_part) {
                    *o += sign * (ps * s + pc * c);
                }
            }
        }
    }

    /// Advance `y` from `self.t0` over the stage; `theta(t)` is the
    /// sheave angle and `each(t_prev, y_prev, t, y)` sees every interval.
    pub fn propagate(&self, y: &mut [f64], theta: impl Fn(f64) -> f64, mut each: impl FnMut(f64, &[f64], f64, &[f64])) {
        let d = self.dim;
        let t0 = self.t0;
        let mut y_prev = y.to_vec();
        let mut t_prev = t0;
        match &self.kind {
            Kind::Constant { phi, harmonics } => {
                let mut z = y.to_vec();
                Self::add_particular(d, harmonics, theta(t0), -1.0, &mut z);
                let mut z_next = vec![0.0; y.len()];
                for j in 1..=self.intervals {
                    let t = t0 + j as f64 * self.dt;
                    apply_blocks(phi, d, &z, &mut z_next);
                    std::mem::swap(&mut z, &mut z_next);
                    y.copy_from_slice(&z);
                    Self::add_particular(d, harmonics, theta(t), 1.0, y);
                    each(t_prev, &y_prev, t, y);
                    y_prev.copy_from_slice(y);
                    t_prev = t;
                }
            }
            Kind::Drifting(drift) => {
                let mut scratch = drift.scratch();
                for j in 1..=self.intervals {
                    let t = t0 + j as f64 * self.dt;
                    drift.advance(j - 1, theta(t_prev), &y_prev, y, &mut scratch);
                    each(t_prev, &y_prev, t, y);
                    y_prev.copy_from_slice(y);
                    t_prev = t;
                }
            }
        }
    }
}

/// out_b = Φ z_b for every block b of `z` (Φ column-major d × d): a
/// sequence of axpy passes, compiled for AVX2 where the processor has it
/// (the same operations in the same order, no fused multiply–adds: the
/// same rounding).
pub(super) fn apply_blocks(phi: &[f64], d: usize, z: &[f64], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if crate::model::matvec::simd_available() {
        // SAFETY: the processor has AVX2 and FMA (checked on the line
        // above; the detection is cached).
        return unsafe { apply_blocks_avx2(phi, d, z, out) };
    }
    apply_blocks_body(phi, d, z, out)
}

/// [`apply_blocks`] for AVX2.
///
/// # Safety
/// The processor must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn apply_blocks_avx2(phi: &[f64], d: usize, z: &[f64], out: &mut [f64]) {
    apply_blocks_body(phi, d, z, out)
}

#[inline(always)]
fn apply_blocks_body(phi: &[f64], d: usize, z: &[f64], out: &mut [f64]) {
    // The bundled studies' block sizes get a copy whose accumulators the
    // compiler keeps in registers (the same operations in the same order).
    match d {
        20 => apply_blocks_fixed::<20>(phi, z, out),
        16 => apply_blocks_fixed::<16>(phi, z, out),
        24 => apply_blocks_fixed::<24>(phi, z, out),
        40 => apply_blocks_fixed::<40>(phi, z, out),
        _ => apply_blocks_general(phi, d, z, out),
    }
}

/// [`apply_blocks_body`] for blocks of `D` entries: each block's result is
/// accumulated in a local array, Φ's columns in order.
#[inline(always)]
fn apply_blocks_fixed<const D: usize>(phi: &[f64], z: &[f64], out: &mut [f64]) {
    for (zb, ob) in z.chunks_exact(D).zip(out.chunks_exact_mut(D)) {
        let mut acc = [0.0; D];
        for (col, &zj) in phi.chunks_exact(D).zip(zb) {
            for (o, &p) in acc.iter_mut().zip(col) {
                *o += p * zj;
            }
        }
        ob.copy_from_slice(&acc);
    }
}

#[inline(always)]
fn apply_blocks_general(phi: &[f64], d: usize, z: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    for (zb, ob) in z.chunks_exact(d).zip(out.chunks_exact_mut(d)) {
        for (col, &zj) in phi.chunks_exact(d).zip(zb) {
            for (o, &p) in ob.iter_mut().zip(col) {
                *o += p * zj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// exp([[a, w], [−w, a]]) = e^a × rotation by w, at norms that need
    /// no, one and several squarings.
    #[test]
    fn expm_of_a_damped_rotation() {
        for (a, w) in [(-0.01, 0.1), (-0.3, 2.0), (0.2, 40.0)] {
            let m = DMatrix::from_row_slice(2, 2, &[a, w, -w, a]);
            let e = expm(&m);
            let (s, c) = w.sin_cos();
            let g = a.exp();
            for (got, want) in e.iter().zip([g * c, -g * s, g * s, g * c]) {
                assert!((got - want).abs() < 1e-13 * g, "a = {a}, w = {w}: {got} vs {want}");
            }
        }
    }

    /// An oscillator in displacement and velocity, ẍ = −ω²x: the state
    /// matrix [[0, 1], [−ω², 0]] is far from balanced at ω = 300.
    #[test]
    fn expm_of_an_unbalanced_oscillator() {
        let (w, t) = (300.0, 0.05);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, t, -w * w * t, 0.0]);
        let e = expm(&a);
        let (s, c) = (w * t).sin_cos();
        for (got, want, scale) in [
            (e[(0, 0)], c, 1.0),
            (e[(0, 1)], s / w, 1.0 / w),
            (e[(1, 0)], -w * s, w),
            (e[(1, 1)], c, 1.0),
        ] {
            assert!((got - want).abs() < 1e-13 * scale, "{got} vs {want}");
        }
    }

    #[test]
    fn expm_of_a_rotation() {
        // exp([[0, w], [−w, 0]] t) is a rotation by w t.
        let (w, t) = (3.0, 1.7);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, w * t, -w * t, 0.0]);
        let e = expm(&a);
        let (s, c) = (w * t).sin_cos();
        for (got, want) in e.iter().zip([c, -s, s, c]) {
            assert!((got - want).abs() < 1e-13, "{got} vs {want}");
        }
    }
}
