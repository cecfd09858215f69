//! The dense kernels of the propagated stages (docs/model.md eqs. (33),
//! (33c), (33e)): the matrix exponential, the product of one propagator
//! with every block of a state, and the sines of multiple angles.

use nalgebra::DMatrix;

/// sin(mθ + φ) and cos(mθ + φ) from (sin θ, cos θ) and (sin φ, cos φ): the
/// Chebyshev recurrence to mθ, then the angle sum (no further sin_cos).
#[inline]
pub fn shifted_multiple((s1, c1): (f64, f64), m: u32, (sp, cp): (f64, f64)) -> (f64, f64) {
    let (mut s_prev, mut c_prev, mut s_m, mut c_m) = (0.0, 1.0, s1, c1);
    for _ in 1..m {
        let (s_next, c_next) = (2.0 * c1 * s_m - s_prev, 2.0 * c1 * c_m - c_prev);
        (s_prev, c_prev, s_m, c_m) = (s_m, c_m, s_next, c_next);
    }
    (s_m * cp + c_m * sp, c_m * cp - s_m * sp)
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

/// out_b = Φ z_b for every block b of `z` (Φ column-major d × d): a
/// sequence of axpy passes, compiled for AVX2 where the processor has it
/// (the same operations in the same order, no fused multiply–adds: the
/// same rounding).
pub fn apply_blocks(phi: &[f64], d: usize, z: &[f64], out: &mut [f64]) {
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
