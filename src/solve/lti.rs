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
//! can be the full step limit). It stands in for time stepping over the
//! constant-speed stage; `tests/lti.rs` checks it against full time
//! stepping.

use super::drifting::Drifting;
use super::kernels::{apply_blocks, expm, shifted_multiple};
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
