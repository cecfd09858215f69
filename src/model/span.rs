//! A rope span of (possibly time-varying) length l(t) with a linearly
//! varying tension, excited laterally at the head sheave: the vertical rope
//! of a friction hoist, and the catenary and vertical rope of a drum winder
//! (docs/model.md §7, with the corrections of §13.2 items 2–4 and 9).
//!
//! **Frame.** x runs from the head sheave (x = 0, fixed in space) along the
//! rope to the far end x = l(t): the conveyance (vertical rope) or the drum
//! (catenary). The rope material moves along x at V(t) [m/s]; the far end
//! moves at l̇. A vertical rope has V = l̇ (the conveyance end is attached to
//! the rope); a catenary has l̇ = 0 and V = ±v_h. ψ = x/l ∈ [0, 1].
//!
//! **PDE.** ρ D²w − (T w_x)_x = 0 with the material derivative
//! D = ∂_t|_ψ + β ∂_ψ, β(ψ, t) = (V − ψ l̇)/l, so (docs/model.md eq. (23))
//!
//! D²w = w_tt + 2β w_ψt + β² w_ψψ + γ w_ψ,  γ = β_t + β β_ψ,
//!
//! and T(ψ, t) = T₀(t) + T₁(t) ψ [N] (vertical rope: T₁ = −ρ g' l, g' = g or
//! g + a_c; drum-winder catenary: T₁ = −ρ g l_c sin θ, docs/model.md eq. (9)).
//!
//! **Boundary conditions.** w(0, t) = e(t) (the wobble); at ψ = 1 either
//! w = 0 (`FarEnd::Clamped`: drum, or a conveyance held by rigid guides) or
//! the conveyance lateral equation (`FarEnd::Guided`, eq. (25)):
//! m ẅ_c + c ẇ_c + k w_c = −T(1) w_x(1).
//!
//! **Trial functions.** w = Σ_i φ_i(ψ) q_i + ψ w_c + (1 − ψ) e(t), with
//! φ_i = √2 sin(iπψ) (orthonormal on [0, 1]). The weak form with the test
//! functions φ_j (and ψ for w_c), the conveyance equation entering as the
//! natural boundary term, gives
//!
//! M Ẍ + C Ẋ + K X = F(t),  X = [q_1 … q_N, (w_c)],
//!
//! * M = ρ∫Φ_iΦ_j + (m/l)Φ_i(1)Φ_j(1)
//! * C = 2ρ∫β Φ_i'Φ_j + (c/l)Φ_i(1)Φ_j(1)  (gyroscopic/convective, plus the guide damper)
//! * K = ρ∫(β²Φ_i'' + γΦ_i')Φ_j + l⁻²∫T Φ_i'Φ_j' + (k/l)Φ_i(1)Φ_j(1)
//! * F = −ρ∫[(1 − ψ)ë − 2βė − γe]Φ_j + (e/l²)∫T Φ_j'
//!
//! (the whole weak form divided by l). All integrals are polynomial in ψ
//! (degree ≤ 2) times products of basis functions; they are precomputed by
//! Gauss–Legendre quadrature as moments ∫ψ^k(·) and combined at each
//! instant. Optional modal damping 2ζω_iq̇_i on the sine modes uses
//! ω_i = iπ√(T̄/ρ)/l with the mean tension T̄.
//!
//! State layout: y = [X, Ẋ].

// The matrix loops index several arrays in step; iterators would obscure them.
#![allow(clippy::needless_range_loop)]

use super::excitation::EndMotion;
use super::matvec::{RowMajor, with_scratch};
use super::quadrature::gauss_legendre;
use super::sine_field::{Integrated, SineRows};
use std::f64::consts::{PI, SQRT_2};

/// Condition at the far end ψ = 1 of the span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FarEnd {
    /// w = 0: the drum, or a conveyance held laterally by rigid guides.
    Clamped,
    /// The conveyance as a lateral degree of freedom on the roller-guide
    /// spring and damper (docs/model.md eq. (25)).
    Guided,
}

impl FarEnd {
    /// The name used in study files and reports.
    pub fn name(self) -> &'static str {
        match self {
            FarEnd::Clamped => "clamped",
            FarEnd::Guided => "guided",
        }
    }
}

/// Everything the right-hand side needs at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpanOp {
    /// Span length l [m].
    pub length: f64,
    /// l̇ [m/s].
    pub length_rate: f64,
    /// l̈ [m/s²].
    pub length_acc: f64,
    /// Material velocity along x, V [m/s].
    pub v: f64,
    /// V̇ [m/s²].
    pub v_rate: f64,
    /// Linear density ρ [kg/m].
    pub rho: f64,
    /// Tension at the sheave end T₀ [N].
    pub t0: f64,
    /// Tension slope T₁ = dT/dψ [N] (T(ψ) = T₀ + T₁ψ).
    pub t1: f64,
    /// Lateral mass of the conveyance m [kg] (guided end only).
    pub end_mass: f64,
    /// Roller-guide stiffness k [N/m] (guided end only).
    pub guide_stiffness: f64,
    /// Roller-guide damping c [N·s/m] (guided end only).
    pub guide_damping: f64,
    /// Longitudinal end mass m(t) of eq. (4) [kg] (coupled vertical rope only).
    pub axial_end_mass: f64,
    /// Sheave-end motion e, ė, ë.
    pub end: EndMotion,
}

impl SpanOp {
    /// β = β₀ + β₁ψ and γ = γ₀ + γ₁ψ (see the module doc).
    pub(crate) fn convection(&self) -> (f64, f64, f64, f64) {
        let l = self.length;
        let (ld, ldd) = (self.length_rate, self.length_acc);
        let b0 = self.v / l;
        let b1 = -ld / l;
        let g0 = self.v_rate / l - self.v * ld / (l * l) + b0 * b1;
        let g1 = -(ldd / l - ld * ld / (l * l)) + b1 * b1;
        (b0, b1, g0, g1)
    }
}

/// The Galerkin model of one span with its precomputed moment integrals.
#[derive(Debug, Clone)]
pub struct Span {
    /// Sine modes N.
    pub modes: usize,
    /// Far-end condition.
    pub far_end: FarEnd,
    /// Modal damping ratio ζ of the sine modes.
    pub damping_ratio: f64,
    /// Degrees of freedom n (N, or N + 1 with a guided end).
    n: usize,
    mom: Moments,
    // Trial functions at ψ = ½ and their slopes at ψ = 0.
    mid: Vec<f64>,
    slope0: Vec<f64>,
    /// Guided end: ∫Φ_cΦ_c − Σ_i (∫φ_iΦ_c)², the conveyance row's share of
    /// the Schur complement of the mass matrix (per unit ρ); unused, and
    /// meaningless, for a clamped end.
    schur_rope: f64,
}

/// Moment integrals ∫ψ^k(·) dψ of a basis Φ_i on [0, 1]: matrices row j
/// (test) × column i (trial), row-major n × n, and forcing vectors.
#[derive(Debug, Clone)]
pub(crate) struct Moments {
    pub n: usize,
    /// ∫Φ_iΦ_j
    pub m0: Vec<f64>,
    /// ∫Φ_i'Φ_j, ∫ψΦ_i'Φ_j
    pub b0: Vec<f64>,
    pub b1: Vec<f64>,
    /// ∫ψ^kΦ_i''Φ_j, k = 0, 1, 2
    pub d0: Vec<f64>,
    pub d1: Vec<f64>,
    pub d2: Vec<f64>,
    /// ∫Φ_i'Φ_j', ∫ψΦ_i'Φ_j'
    pub s0: Vec<f64>,
    pub s1: Vec<f64>,
    /// ∫(1 − ψ)Φ_j, ∫Φ_j, ∫ψΦ_j, ∫Φ_j', ∫ψΦ_j'
    pub f_ramp: Vec<f64>,
    pub f_c0: Vec<f64>,
    pub f_c1: Vec<f64>,
    pub f_t0: Vec<f64>,
    pub f_t1: Vec<f64>,
    /// The fast form of the field terms on the sine rows (see
    /// [`Moments::subtract_field_terms`]).
    fast: SineRows,
    /// Sine modes N: the first N functions of the basis.
    sines: usize,
    /// The rows of the other functions, as defined, for the fast path.
    others: OtherRows,
}

/// The rows j ≥ N (test functions that do not vanish at both ends) in the
/// defined form: per row the seven stiffness moments [D₀, D₁, D₂, B₀, B₁,
/// S₀, S₁] against x and the two damping ones [B₀, B₁] against ẋ, as one
/// matrix–vector product each.
#[derive(Debug, Clone)]
struct OtherRows {
    stiffness: RowMajor,
    damping: RowMajor,
}

impl OtherRows {
    fn subtract(&self, k: &FieldCoefficients, sines: usize, x: &[f64], xd: &[f64], r: &mut [f64]) {
        let rows = self.damping.rows / 2;
        if rows == 0 {
            return;
        }
        // Padded copies of x and ẋ and the nine products per row, in a
        // per-thread scratch buffer (no allocation once it has grown).
        with_scratch(2 * self.stiffness.cols + 9 * rows, |buf| {
            self.subtract_in(k, sines, x, xd, r, buf)
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn subtract_in(&self, k: &FieldCoefficients, sines: usize, x: &[f64], xd: &[f64], r: &mut [f64], buf: &mut [f64]) {
        let (n, cols, rows) = (x.len(), self.stiffness.cols, self.damping.rows / 2);
        let (xp, rest) = buf.split_at_mut(cols);
        let (vp, rest) = rest.split_at_mut(cols);
        let (ks, rest) = rest.split_at_mut(7 * rows);
        let kd = &mut rest[..2 * rows];
        xp[..n].copy_from_slice(x);
        xp[n..].fill(0.0);
        vp[..n].copy_from_slice(xd);
        vp[n..].fill(0.0);
        self.stiffness.mul_vec(xp, ks);
        self.damping.mul_vec(vp, kd);
        let kk = [k.k_d0, k.k_d1, k.k_d2, k.k_b0, k.k_b1, k.k_s0, k.k_s1];
        for o in 0..rows {
            let stiff: f64 = kk.iter().zip(&ks[7 * o..7 * o + 7]).map(|(a, b)| a * b).sum();
            r[sines + o] -= stiff + k.c_b0 * kd[2 * o] + k.c_b1 * kd[2 * o + 1];
        }
    }
}

impl Moments {
    /// By Gauss–Legendre quadrature with `points` nodes; `basis(i, ψ)` gives
    /// (Φ_i, Φ_i', Φ_i''), and its first `sines` functions must be
    /// √2 sin(iπψ), i = 1 … `sines` (their rows take the closed forms of
    /// [`SineRows`]).
    pub fn new(n: usize, sines: usize, points: usize, basis: impl Fn(usize, f64) -> (f64, f64, f64)) -> Self {
        let mut mats: [Vec<f64>; 9] = std::array::from_fn(|_| vec![0.0; n * n]);
        let mut vecs = vec![vec![0.0; n]; 5];
        let mut vals = vec![(0.0, 0.0, 0.0); n];
        for (psi, w) in gauss_legendre(points) {
            for (i, v) in vals.iter_mut().enumerate() {
                *v = basis(i, psi);
            }
            let p2 = psi * psi;
            for j in 0..n {
                let (fj, dj, _) = vals[j];
                vecs[0][j] += w * (1.0 - psi) * fj;
                vecs[1][j] += w * fj;
                vecs[2][j] += w * psi * fj;
                vecs[3][j] += w * dj;
                vecs[4][j] += w * psi * dj;
                // Column j of every moment matrix, each as long as `vals`.
                let [c0, c1, c2, c3, c4, c5, c6, c7, c8] = mats.each_mut().map(|m| &mut m[j * n..(j + 1) * n]);
                for (i, &(fi, di, ddi)) in vals.iter().enumerate() {
                    c0[i] += w * fi * fj;
                    c1[i] += w * di * fj;
                    c2[i] += w * psi * di * fj;
                    c3[i] += w * ddi * fj;
                    c4[i] += w * psi * ddi * fj;
                    c5[i] += w * p2 * ddi * fj;
                    c6[i] += w * di * dj;
                    c7[i] += w * psi * di * dj;
                    c8[i] += w * p2 * di * dj;
                }
            }
        }
        let [m0, b0, b1, d0, d1, d2, s0, s1, s2] = mats;
        assert!(sines <= n);
        // The fast rows apply S₀ on their diagonal alone: the extra trial
        // functions must have ∫Φ_c'φ_p' = 0 against every sine (a constant
        // slope), which holds for ψ and the ramps.
        for p in 0..sines {
            for c in sines..n {
                let scale = (s0[p * n + p] * s0[c * n + c]).abs().sqrt().max(1.0);
                assert!(
                    s0[p * n + c].abs() <= 1e-9 * scale,
                    "trial function {c} is not orthogonal in slope to sine {p}: the closed-form rows do not apply"
                );
            }
        }
        let fast = SineRows::new(sines, n, |p, c| {
            let k = p * n + sines + c;
            [b0[k], b1[k], s1[k], s2[k]]
        });
        let mut stiffness = RowMajor::zeros(7 * (n - sines), n);
        let mut damping = RowMajor::zeros(2 * (n - sines), n);
        for (o, j) in (sines..n).enumerate() {
            for (m, mat) in [&d0, &d1, &d2, &b0, &b1, &s0, &s1].into_iter().enumerate() {
                stiffness.row_mut(7 * o + m)[..n].copy_from_slice(&mat[j * n..(j + 1) * n]);
            }
            for (m, mat) in [&b0, &b1].into_iter().enumerate() {
                damping.row_mut(2 * o + m)[..n].copy_from_slice(&mat[j * n..(j + 1) * n]);
            }
        }
        let others = OtherRows { stiffness, damping };
        let [f_ramp, f_c0, f_c1, f_t0, f_t1]: [Vec<f64>; 5] = vecs.try_into().unwrap_or_else(|_| unreachable!());
        Moments {
            n,
            m0,
            b0,
            b1,
            d0,
            d1,
            d2,
            s0,
            s1,
            f_ramp,
            f_c0,
            f_c1,
            f_t0,
            f_t1,
            fast,
            sines,
            others,
        }
    }

    /// r_j −= Σ_i [ρ(β²Φ_i'' + γΦ_i')Φ_j + (T₀S0 + T₁S1)/l²]x_i + 2ρ∫βΦ_i'Φ_j ẋ_i:
    /// the convective and tension terms of the weak form of ρD²f − (T f_x)_x
    /// (`t0`, `t1` may be any stiffness, e.g. EA for the longitudinal field).
    /// The sine rows take the integrated form of eq. (27b) in the closed
    /// forms of [`SineRows`]; the rows of the other functions the nine
    /// moments as defined.
    pub fn subtract_field_terms(&self, op: &SpanOp, t0: f64, t1: f64, x: &[f64], xd: &[f64], r: &mut [f64]) {
        let k = FieldCoefficients::new(op, t0, t1);
        self.fast.subtract(&k.integrated(), x, xd, r);
        self.others.subtract(&k, self.sines, x, xd, r);
    }

    /// The field terms as defined, without the integrated form (the
    /// reference of the fast one).
    pub fn subtract_field_terms_full(&self, op: &SpanOp, t0: f64, t1: f64, x: &[f64], xd: &[f64], r: &mut [f64]) {
        let k = FieldCoefficients::new(op, t0, t1);
        for j in 0..self.n {
            self.subtract_row(&k, j, x, xd, r);
        }
    }

    /// Row j of the field terms from the nine moments.
    fn subtract_row(&self, k: &FieldCoefficients, j: usize, x: &[f64], xd: &[f64], r: &mut [f64]) {
        let n = self.n;
        let FieldCoefficients {
            k_d0,
            k_d1,
            k_d2,
            k_b0,
            k_b1,
            k_s0,
            k_s1,
            c_b0,
            c_b1,
        } = *k;
        {
            let row = j * n..(j + 1) * n;
            let (b0r, b1r) = (&self.b0[row.clone()], &self.b1[row.clone()]);
            let (d0r, d1r, d2r) = (&self.d0[row.clone()], &self.d1[row.clone()], &self.d2[row.clone()]);
            let (s0r, s1r) = (&self.s0[row.clone()], &self.s1[row]);
            let mut acc = 0.0;
            for i in 0..n {
                let kji = k_d0 * d0r[i]
                    + k_d1 * d1r[i]
                    + k_d2 * d2r[i]
                    + k_b0 * b0r[i]
                    + k_b1 * b1r[i]
                    + k_s0 * s0r[i]
                    + k_s1 * s1r[i];
                let cji = c_b0 * b0r[i] + c_b1 * b1r[i];
                acc += kji * x[i] + cji * xd[i];
            }
            r[j] -= acc;
        }
    }
}

/// The scalar coefficients of the field terms at one instant: stiffness
/// k_·· of the moments D0…D2, B0, B1, S0, S1 and damping c_·· of B0, B1.
#[derive(Debug, Clone, Copy)]
struct FieldCoefficients {
    k_d0: f64,
    k_d1: f64,
    k_d2: f64,
    k_b0: f64,
    k_b1: f64,
    k_s0: f64,
    k_s1: f64,
    c_b0: f64,
    c_b1: f64,
}

impl FieldCoefficients {
    /// The coefficients of the integrated form (eq. (27b)): with
    /// D0 = −S0, D1 = −B0 − S1 and D2 = −2B1 − S2 the stiffness is
    /// (k_s0 − k_d0)S0 + (k_b0 − k_d1)B0 + (k_b1 − 2k_d2)B1
    /// + (k_s1 − k_d1)S1 − k_d2 S2.
    fn integrated(&self) -> Integrated {
        Integrated {
            a_s0: self.k_s0 - self.k_d0,
            a_b0: self.k_b0 - self.k_d1,
            a_b1: self.k_b1 - 2.0 * self.k_d2,
            a_s1: self.k_s1 - self.k_d1,
            a_s2: -self.k_d2,
            c_b0: self.c_b0,
            c_b1: self.c_b1,
        }
    }

    fn new(op: &SpanOp, t0: f64, t1: f64) -> Self {
        let (b0, b1, g0, g1) = op.convection();
        let rho = op.rho;
        let il2 = 1.0 / (op.length * op.length);
        FieldCoefficients {
            k_d0: rho * b0 * b0,
            k_d1: rho * 2.0 * b0 * b1,
            k_d2: rho * b1 * b1,
            k_b0: rho * g0,
            k_b1: rho * g1,
            k_s0: t0 * il2,
            k_s1: t1 * il2,
            c_b0: 2.0 * rho * b0,
            c_b1: 2.0 * rho * b1,
        }
    }
}

/// Trial function i (0-based) of a span with `modes` sines: value, slope, curvature at ψ.
fn basis(i: usize, modes: usize, psi: f64) -> (f64, f64, f64) {
    if i < modes {
        let k = (i + 1) as f64 * PI;
        let (s, c) = (k * psi).sin_cos();
        (SQRT_2 * s, SQRT_2 * k * c, -SQRT_2 * k * k * s)
    } else {
        (psi, 1.0, 0.0)
    }
}

impl Span {
    /// Build the model (`modes` ≥ 1 is checked by the study validation).
    pub fn new(modes: usize, far_end: FarEnd, damping_ratio: f64) -> Self {
        let n = modes + usize::from(far_end == FarEnd::Guided);
        let mom = Moments::new(n, modes, 3 * modes + 48, |i, psi| basis(i, modes, psi));
        let last = n - 1;
        let a = &mom.m0[last * n..last * n + last];
        let schur_rope = mom.m0[last * n + last] - a.iter().map(|ai| ai * ai).sum::<f64>();
        Span {
            modes,
            far_end,
            damping_ratio,
            n,
            schur_rope,
            mom,
            mid: (0..n).map(|i| basis(i, modes, 0.5).0).collect(),
            slope0: (0..n).map(|i| basis(i, modes, 0.0).1).collect(),
        }
    }

    /// Degrees of freedom n.
    pub fn dofs(&self) -> usize {
        self.n
    }

    /// State dimension 2n.
    pub fn dim(&self) -> usize {
        2 * self.n
    }

    /// Right-hand side dy/dt; no allocation.
    pub fn derivative(&self, op: &SpanOp, y: &[f64], dy: &mut [f64]) {
        self.derivative_with(op, y, dy, false);
    }

    /// The same from the nine moments as defined, without the integrated
    /// form of the field terms: the reference of tests and benches.
    #[doc(hidden)]
    pub fn derivative_full(&self, op: &SpanOp, y: &[f64], dy: &mut [f64]) {
        self.derivative_with(op, y, dy, true);
    }

    fn derivative_with(&self, op: &SpanOp, y: &[f64], dy: &mut [f64], full: bool) {
        let n = self.n;
        let (x, xd) = y.split_at(n);
        let (dx, dxd) = dy.split_at_mut(n);
        self.residual_with(op, x, xd, dxd, full);
        self.apply_inverse_mass(op, x, xd, dxd);
        dx.copy_from_slice(xd);
    }

    /// The residual r = F − C Ẋ − K X of the rope (without the guide terms).
    pub(crate) fn residual(&self, op: &SpanOp, x: &[f64], xd: &[f64], r: &mut [f64]) {
        self.residual_with(op, x, xd, r, false);
    }

    fn residual_with(&self, op: &SpanOp, x: &[f64], xd: &[f64], r: &mut [f64], full: bool) {
        let m = &self.mom;
        // 1. forcing by the sheave-end motion, F of the module doc
        let (b0, b1, g0, g1) = op.convection();
        let rho = op.rho;
        let il2 = 1.0 / (op.length * op.length);
        let e = &op.end;
        let fe = rho * e.edd;
        let f0 = rho * (2.0 * e.ed * b0 + e.e * g0);
        let f1 = rho * (2.0 * e.ed * b1 + e.e * g1);
        let (ft0, ft1) = (e.e * op.t0 * il2, e.e * op.t1 * il2);
        for j in 0..self.n {
            r[j] = -fe * m.f_ramp[j] + f0 * m.f_c0[j] + f1 * m.f_c1[j] + ft0 * m.f_t0[j] + ft1 * m.f_t1[j];
        }
        // 2. convective and tension terms
        if full {
            m.subtract_field_terms_full(op, op.t0, op.t1, x, xd, r);
        } else {
            m.subtract_field_terms(op, op.t0, op.t1, x, xd, r);
        }
        // 3. modal damping of the sine modes
        if self.damping_ratio > 0.0 {
            let c_bar = ((op.t0 + 0.5 * op.t1) / rho).max(0.0).sqrt();
            for (i, (ri, v)) in r.iter_mut().zip(xd).take(self.modes).enumerate() {
                let omega = (i + 1) as f64 * PI * c_bar / op.length;
                *ri -= 2.0 * self.damping_ratio * rho * omega * v;
            }
        }
    }

    /// r ← M⁻¹(r − guide terms): ρ·I on the sines; a guided end by its
    /// Schur complement.
    pub(crate) fn apply_inverse_mass(&self, op: &SpanOp, x: &[f64], xd: &[f64], r: &mut [f64]) {
        let rho = op.rho;
        let n = self.n;
        let l = op.length;
        match self.far_end {
            FarEnd::Clamped => {
                for v in r.iter_mut() {
                    *v /= rho;
                }
            }
            FarEnd::Guided => {
                let last = n - 1;
                let m0 = &self.mom.m0;
                r[last] -= (op.guide_stiffness * x[last] + op.guide_damping * xd[last]) / l;
                let a = &m0[last * n..last * n + last];
                let a_r: f64 = a.iter().zip(&r[..last]).map(|(ai, ri)| ai * ri).sum();
                let schur = rho * self.schur_rope + op.end_mass / l;
                let z = (r[last] - a_r) / schur;
                for (v, ai) in r[..last].iter_mut().zip(a) {
                    *v = *v / rho - ai * z;
                }
                r[last] = z;
            }
        }
    }

    /// Slopes Φ_i'(ψ) of the trial functions (for the coupled model).
    pub(crate) fn slopes(&self, psi: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = basis(i, self.modes, psi).1;
        }
    }

    /// Displacement w(ψ) [m] anywhere on the span.
    pub fn displacement(&self, y: &[f64], e: f64, psi: f64) -> f64 {
        (0..self.n).map(|i| basis(i, self.modes, psi).0 * y[i]).sum::<f64>() + (1.0 - psi) * e
    }

    /// Midspan displacement w(½) [m].
    pub fn midspan(&self, y: &[f64], e: f64) -> f64 {
        self.mid.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() + 0.5 * e
    }

    /// Midspan rate ∂w(½)/∂t at fixed ψ [m/s].
    pub fn midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        self.midspan_rate_of(&y[self.n..], ed)
    }

    /// ∂w(½)/∂t from the velocities Ẋ alone [m/s].
    pub fn midspan_rate_of(&self, xd: &[f64], ed: f64) -> f64 {
        self.mid.iter().zip(xd).map(|(a, b)| a * b).sum::<f64>() + 0.5 * ed
    }

    /// Slope at the sheave w_ψ(0) (divide by l for w_x) [m].
    pub fn slope_at_sheave(&self, y: &[f64], e: f64) -> f64 {
        self.slope0.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() - e
    }

    /// Lateral displacement of the far end (the conveyance) [m].
    pub fn far_end_displacement(&self, y: &[f64]) -> f64 {
        match self.far_end {
            FarEnd::Clamped => 0.0,
            FarEnd::Guided => y[self.n - 1],
        }
    }

    /// Keep the interior velocity continuous when ė jumps by `jump` (the
    /// paper's phase law): q̇_i ← q̇_i − Δė ∫(1 − ψ)φ_i; the conveyance
    /// velocity is unchanged.
    pub fn apply_end_velocity_jump(&self, y: &mut [f64], jump: f64) {
        let n = self.n;
        self.apply_jump_to_velocities(&mut y[n..], jump);
    }

    /// [`Span::apply_end_velocity_jump`] on the velocities Ẋ alone.
    pub fn apply_jump_to_velocities(&self, xd: &mut [f64], jump: f64) {
        for (v, c) in xd[..self.modes].iter_mut().zip(&self.mom.f_ramp) {
            *v -= jump * c;
        }
    }

    /// Lateral energy in the fixed frame with no sheave motion [J]:
    /// ½∫ρ w_t² dx + ½∫T w_x² dx (+ ½ m ẇ_c² + ½ k w_c² with a guided end),
    /// with w_t|_x = Y_t − ψ(l̇/l)Y_ψ.
    pub fn energy(&self, op: &SpanOp, y: &[f64]) -> f64 {
        let n = self.n;
        let (x, xd) = y.split_at(n);
        let l = op.length;
        let mut e = 0.0;
        for &(psi, w) in &gauss_legendre(3 * self.modes + 48) {
            let (mut wt, mut ws) = (0.0, 0.0);
            for i in 0..n {
                let (f, d, _) = basis(i, self.modes, psi);
                wt += f * xd[i];
                ws += d * x[i];
            }
            let vel = wt - psi * op.length_rate / l * ws;
            let tension = op.t0 + op.t1 * psi;
            e += w * l * 0.5 * (op.rho * vel * vel + tension * ws * ws / (l * l));
        }
        if self.far_end == FarEnd::Guided {
            let (wc, vc) = (x[n - 1], xd[n - 1]);
            e += 0.5 * op.end_mass * vc * vc + 0.5 * op.guide_stiffness * wc * wc;
        }
        e
    }

    /// Natural frequencies [Hz] of the frozen span (l̇ = l̈ = V = 0, no
    /// damping) from the generalised eigenproblem K φ = ω² M φ, ascending.
    pub fn frozen_frequencies(&self, op: &SpanOp) -> Vec<f64> {
        let frozen = SpanOp {
            length_rate: 0.0,
            length_acc: 0.0,
            v: 0.0,
            v_rate: 0.0,
            guide_damping: 0.0,
            end: EndMotion::default(),
            ..*op
        };
        let undamped = Span {
            damping_ratio: 0.0,
            ..self.clone()
        };
        let s = super::modal::probe_state_matrix(self.dim(), |y, dy| undamped.derivative(&frozen, y, dy));
        super::modal::oscillation_frequencies(&s, self.dim())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn op(length: f64, lifting: bool) -> SpanOp {
        let s = if lifting { -1.0 } else { 1.0 };
        SpanOp {
            length,
            length_rate: 15.0 * s,
            length_acc: -0.8 * s,
            v: 15.0 * s,
            v_rate: -0.8 * s,
            rho: 8.53,
            t0: 560_000.0,
            t1: -66_000.0,
            end_mass: 50_000.0,
            guide_stiffness: 5.8e5,
            guide_damping: 8e4,
            axial_end_mass: 50_000.0,
            end: EndMotion {
                e: 1e-3,
                ed: 4e-3,
                edd: -6e-2,
            },
        }
    }

    /// A deterministic state with every entry nonzero.
    fn state(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| 1e-3 * ((i as f64 * 0.7).sin() + 0.3) / (1.0 + i as f64).sqrt())
            .collect()
    }

    /// The integrated form of the field terms (eq. (27b)) equals the nine
    /// moments as defined, for both far ends, with damping, at a long and a
    /// short length and both directions.
    #[test]
    fn integrated_field_terms_equal_the_defined_ones() {
        for (modes, end, zeta) in [
            (60, FarEnd::Clamped, 0.0),
            (60, FarEnd::Guided, 0.02),
            (7, FarEnd::Guided, 0.0),
        ] {
            let span = Span::new(modes, end, zeta);
            let y = state(span.dim());
            for (l, lifting) in [(1600.0, true), (20.0, true), (300.0, false)] {
                let o = op(l, lifting);
                let (mut fast, mut full) = (vec![0.0; span.dim()], vec![0.0; span.dim()]);
                span.derivative(&o, &y, &mut fast);
                span.derivative_full(&o, &y, &mut full);
                let scale = full.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for (i, (a, b)) in fast.iter().zip(&full).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-9 * scale,
                        "N = {modes}, {end:?}, l = {l}: row {i}: {a} vs {b} (scale {scale})"
                    );
                }
            }
        }
    }

    /// A basis whose extra functions do not vanish at the ends (the
    /// longitudinal chain's ramps) keeps the defined form on those rows.
    #[test]
    fn rows_with_nonzero_ends_keep_the_defined_form() {
        let sines = 12;
        let b = |i: usize, psi: f64| {
            if i < sines {
                basis(i, sines, psi)
            } else if i == sines {
                (psi, 1.0, 0.0)
            } else {
                (1.0 - psi, -1.0, 0.0)
            }
        };
        let n = sines + 2;
        let m = Moments::new(n, sines, 3 * sines + 48, b);
        let (x, xd) = (state(n), state(n + 3)[3..].to_vec());
        for (l, lifting) in [(80.0, true), (900.0, false)] {
            let o = op(l, lifting);
            let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
            m.subtract_field_terms(&o, 2.0e8, 0.0, &x, &xd, &mut a);
            m.subtract_field_terms_full(&o, 2.0e8, 0.0, &x, &xd, &mut b);
            let scale = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
            for (i, (p, q)) in a.iter().zip(&b).enumerate() {
                assert!((p - q).abs() <= 1e-9 * scale, "row {i}: {p} vs {q}");
            }
        }
    }

    /// The closed forms of eq. (27c) equal the quadrature moments of the
    /// sine block (B₀, B₁, S₁, S₂ as defined), at 7 and 60 modes.
    #[test]
    fn closed_form_moments_equal_the_quadrature() {
        for sines in [7, 60] {
            let m = Moments::new(sines + 1, sines, 3 * sines + 48, |i, psi| basis(i, sines, psi));
            let n = m.n;
            let mut worst = 0.0f64;
            for p in 0..sines {
                for q in 0..sines {
                    let k = p * n + q;
                    let s2: f64 = gauss_legendre(3 * sines + 48)
                        .iter()
                        .map(|&(psi, w)| w * psi * psi * basis(q, sines, psi).1 * basis(p, sines, psi).1)
                        .sum();
                    let quad = [m.b0[k], m.b1[k], m.s1[k], s2];
                    let closed = m.fast.moments(p, q);
                    for (a, b) in quad.iter().zip(&closed) {
                        let scale = 1.0 + ((p + 1) * (q + 1)) as f64;
                        worst = worst.max((a - b).abs() / scale);
                    }
                }
            }
            assert!(worst < 1e-10, "N = {sines}: worst scaled difference {worst}");
        }
    }
}
