//! Dormand–Prince 8(5,3) explicit Runge–Kutta integrator with adaptive step
//! size (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.10; coefficients
//! of Hairer's DOP853). Twelve stages per step (the last stage of a step is
//! the first of the next), error estimated from the embedded 5th- and
//! 3rd-order solutions, step size controlled by err^(−1/8).
//!
//! The integrator allocates its work arrays once; `integrate` does not
//! allocate. Every accepted step is reported to a [`StepObserver`] with the
//! state and its derivative at both ends, which is enough for quintic
//! Hermite dense output of any linear functional of the state (its second
//! derivative is the functional of the derivative's rate half).

// The coefficients are quoted with the digits of the published tables.
#![allow(clippy::excessive_precision)]
// The stage loops index several arrays in step; iterators would obscure them.
#![allow(clippy::needless_range_loop)]

use crate::error::{Error, Result};

// Nodes c_i.
const C2: f64 = 0.526001519587677318785587544488e-01;
const C3: f64 = 0.789002279381515978178381316732e-01;
const C4: f64 = 0.118350341907227396726757197510e+00;
const C5: f64 = 0.281649658092772603273242802490e+00;
const C6: f64 = 0.333333333333333333333333333333e+00;
const C7: f64 = 0.25e+00;
const C8: f64 = 0.307692307692307692307692307692e+00;
const C9: f64 = 0.651282051282051282051282051282e+00;
const C10: f64 = 0.6e+00;
const C11: f64 = 0.857142857142857142857142857142e+00;

// 8th-order weights b_i.
const B1: f64 = 5.42937341165687622380535766363e-2;
const B6: f64 = 4.45031289275240888144113950566e0;
const B7: f64 = 1.89151789931450038304281599044e0;
const B8: f64 = -5.8012039600105847814672114227e0;
const B9: f64 = 3.1116436695781989440891606237e-1;
const B10: f64 = -1.52160949662516078556178806805e-1;
const B11: f64 = 2.01365400804030348374776537501e-1;
const B12: f64 = 4.47106157277725905176885569043e-2;

// 3rd-order error weights.
const BHH1: f64 = 0.244094488188976377952755905512e+00;
const BHH2: f64 = 0.733846688281611857341361741547e+00;
const BHH3: f64 = 0.220588235294117647058823529412e-01;

// 5th-order error weights.
const ER1: f64 = 0.1312004499419488073250102996e-01;
const ER6: f64 = -0.1225156446376204440720569753e+01;
const ER7: f64 = -0.4957589496572501915214079952e+00;
const ER8: f64 = 0.1664377182454986536961530415e+01;
const ER9: f64 = -0.3503288487499736816886487290e+00;
const ER10: f64 = 0.3341791187130174790297318841e+00;
const ER11: f64 = 0.8192320648511571246570742613e-01;
const ER12: f64 = -0.2235530786388629525884427845e-01;

// Runge–Kutta matrix a_ij (zero entries omitted).
const A21: f64 = 5.26001519587677318785587544488e-2;
const A31: f64 = 1.97250569845378994544595329183e-2;
const A32: f64 = 5.91751709536136983633785987549e-2;
const A41: f64 = 2.95875854768068491816892993775e-2;
const A43: f64 = 8.87627564304205475450678981324e-2;
const A51: f64 = 2.41365134159266685502369798665e-1;
const A53: f64 = -8.84549479328286085344864962717e-1;
const A54: f64 = 9.24834003261792003115737966543e-1;
const A61: f64 = 3.7037037037037037037037037037e-2;
const A64: f64 = 1.70828608729473871279604482173e-1;
const A65: f64 = 1.25467687566822425016691814123e-1;
const A71: f64 = 3.7109375e-2;
const A74: f64 = 1.70252211019544039314978060272e-1;
const A75: f64 = 6.02165389804559606850219397283e-2;
const A76: f64 = -1.7578125e-2;
const A81: f64 = 3.70920001185047927108779319836e-2;
const A84: f64 = 1.70383925712239993810214054705e-1;
const A85: f64 = 1.07262030446373284651809199168e-1;
const A86: f64 = -1.53194377486244017527936158236e-2;
const A87: f64 = 8.27378916381402288758473766002e-3;
const A91: f64 = 6.24110958716075717114429577812e-1;
const A94: f64 = -3.36089262944694129406857109825e0;
const A95: f64 = -8.68219346841726006818189891453e-1;
const A96: f64 = 2.75920996994467083049415600797e1;
const A97: f64 = 2.01540675504778934086186788979e1;
const A98: f64 = -4.34898841810699588477366255144e1;
const A101: f64 = 4.77662536438264365890433908527e-1;
const A104: f64 = -2.48811461997166764192642586468e0;
const A105: f64 = -5.90290826836842996371446475743e-1;
const A106: f64 = 2.12300514481811942347288949897e1;
const A107: f64 = 1.52792336328824235832596922938e1;
const A108: f64 = -3.32882109689848629194453265587e1;
const A109: f64 = -2.03312017085086261358222928593e-2;
const A111: f64 = -9.3714243008598732571704021658e-1;
const A114: f64 = 5.18637242884406370830023853209e0;
const A115: f64 = 1.09143734899672957818500254654e0;
const A116: f64 = -8.14978701074692612513997267357e0;
const A117: f64 = -1.85200656599969598641566180701e1;
const A118: f64 = 2.27394870993505042818970056734e1;
const A119: f64 = 2.49360555267965238987089396762e0;
const A1110: f64 = -3.0467644718982195003823669022e0;
const A121: f64 = 2.27331014751653820792359768449e0;
const A124: f64 = -1.05344954667372501984066689879e1;
const A125: f64 = -2.00087205822486249909675718444e0;
const A126: f64 = -1.79589318631187989172765950534e1;
const A127: f64 = 2.79488845294199600508499808837e1;
const A128: f64 = -2.85899827713502369474065508674e0;
const A129: f64 = -8.87285693353062954433549289258e0;
const A1210: f64 = 1.23605671757943030647266201528e1;
const A1211: f64 = 6.43392746015763530355970484046e-1;

/// Step-size controller constants (Hairer's defaults for DOP853).
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.333;
const FAC_MAX: f64 = 3.0;
/// PI step-size control exponent β (Hairer, *Solving ODEs I*, §IV.2; 0 gives
/// the classical controller). A small β damps the accept/reject cycling seen
/// on lightly damped oscillatory systems.
const BETA: f64 = 0.04;

/// Error tolerances: a step is accepted when the weighted RMS error with
/// weights 1/(atol_i + rtol·max(|y_i|, |y_new,i|)) is ≤ 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per state component (in that component's unit).
    pub atol: Vec<f64>,
}

/// Factors w_i(t) of the absolute tolerances, set from the time t
/// ([`Dop853::integrate_weighted`]).
pub type Weights<'a> = dyn FnMut(f64, &mut [f64]) + 'a;

/// Step statistics of one or more integrations.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps.
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_calls: u64,
    /// Sample intervals of the exact constant-speed propagator (no steps).
    pub exact_intervals: u64,
}

/// Receives every accepted step: (t₀, y₀, f₀) → (t₁, y₁, f₁).
pub trait StepObserver {
    /// Called once per accepted step.
    fn accepted(&mut self, t0: f64, y0: &[f64], f0: &[f64], t1: f64, y1: &[f64], f1: &[f64]);
}

/// An observer that ignores every step.
pub struct NoObserver;

impl StepObserver for NoObserver {
    fn accepted(&mut self, _: f64, _: &[f64], _: &[f64], _: f64, _: &[f64], _: &[f64]) {}
}

/// Work arrays of the integrator for one state dimension.
#[derive(Debug, Clone)]
pub struct Dop853 {
    n: usize,
    k: [Vec<f64>; 12],
    tmp: Vec<f64>,
    y_new: Vec<f64>,
    f_new: Vec<f64>,
    /// atol_i times the weights of the step being tried.
    atol: Vec<f64>,
    /// The time-dependent factors of atol.
    weights: Vec<f64>,
    /// Upper bound on accepted plus rejected steps of one `integrate` call.
    pub max_steps: u64,
}

impl Dop853 {
    /// Allocate the work arrays for dimension `n`.
    pub fn new(n: usize) -> Self {
        Dop853 {
            n,
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            y_new: vec![0.0; n],
            f_new: vec![0.0; n],
            atol: vec![0.0; n],
            weights: vec![1.0; n],
            max_steps: 50_000_000,
        }
    }

    /// One trial step of size h from (t, y) with k[0] = f(t, y) already set.
    /// Writes y_new and returns the scaled error norm (None: no error
    /// estimate requested).
    fn trial<F>(&mut self, f: &mut F, t: f64, h: f64, y: &[f64], tol: Option<&Tolerances>) -> f64
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        #[cfg(target_arch = "x86_64")]
        if crate::model::matvec::simd_available() {
            // SAFETY: the processor has AVX2 and FMA (checked on the line
            // above; the detection is cached).
            return unsafe { self.trial_avx2(f, t, h, y, tol) };
        }
        self.trial_body(f, t, h, y, tol)
    }

    /// The same body compiled for AVX2: the stage sums in 256-bit
    /// registers (the error norm's sums stay serial). The arithmetic is the
    /// same (no fused multiply–adds are formed), so the rounding is too.
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn trial_avx2<F>(&mut self, f: &mut F, t: f64, h: f64, y: &[f64], tol: Option<&Tolerances>) -> f64
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        self.trial_body(f, t, h, y, tol)
    }

    #[inline(always)]
    fn trial_body<F>(&mut self, f: &mut F, t: f64, h: f64, y: &[f64], tol: Option<&Tolerances>) -> f64
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        let n = self.n;
        // tmp = y + h Σ_j a_ij k_j, fused in one pass over the components.
        macro_rules! stage {
            ($dst:expr, $c:expr, $( ($a:expr, $src:expr) ),+ ) => {{
                {
                    let tmp = &mut self.tmp[..n];
                    let y = &y[..n];
                    let k = &self.k;
                    let coef = [$($a),+];
                    let src = [$(&k[$src][..n]),+];
                    for i in 0..n {
                        let mut acc = 0.0;
                        for (a, ks) in coef.iter().zip(&src) {
                            acc += a * ks[i];
                        }
                        tmp[i] = y[i] + h * acc;
                    }
                }
                let (tmp, k) = (&self.tmp, &mut self.k);
                f(t + $c * h, tmp, &mut k[$dst]);
            }};
        }
        stage!(1, C2, (A21, 0));
        stage!(2, C3, (A31, 0), (A32, 1));
        stage!(3, C4, (A41, 0), (A43, 2));
        stage!(4, C5, (A51, 0), (A53, 2), (A54, 3));
        stage!(5, C6, (A61, 0), (A64, 3), (A65, 4));
        stage!(6, C7, (A71, 0), (A74, 3), (A75, 4), (A76, 5));
        stage!(7, C8, (A81, 0), (A84, 3), (A85, 4), (A86, 5), (A87, 6));
        stage!(8, C9, (A91, 0), (A94, 3), (A95, 4), (A96, 5), (A97, 6), (A98, 7));
        stage!(
            9,
            C10,
            (A101, 0),
            (A104, 3),
            (A105, 4),
            (A106, 5),
            (A107, 6),
            (A108, 7),
            (A109, 8)
        );
        stage!(
            10,
            C11,
            (A111, 0),
            (A114, 3),
            (A115, 4),
            (A116, 5),
            (A117, 6),
            (A118, 7),
            (A119, 8),
            (A1110, 9)
        );
        stage!(
            11,
            1.0,
            (A121, 0),
            (A124, 3),
            (A125, 4),
            (A126, 5),
            (A127, 6),
            (A128, 7),
            (A129, 8),
            (A1210, 9),
            (A1211, 10)
        );
        let k = &self.k;
        let (k1, k6, k7, k8, k9) = (&k[0][..n], &k[5][..n], &k[6][..n], &k[7][..n], &k[8][..n]);
        let (k10, k11, k12) = (&k[9][..n], &k[10][..n], &k[11][..n]);
        let (y, y_new) = (&y[..n], &mut self.y_new[..n]);
        let mut err5 = 0.0;
        let mut err3 = 0.0;
        for i in 0..n {
            let bk = B1 * k1[i]
                + B6 * k6[i]
                + B7 * k7[i]
                + B8 * k8[i]
                + B9 * k9[i]
                + B10 * k10[i]
                + B11 * k11[i]
                + B12 * k12[i];
            y_new[i] = y[i] + h * bk;
            if let Some(tol) = tol {
                let sk = self.atol[i] + tol.rtol * y[i].abs().max(y_new[i].abs());
                let e3 = bk - BHH1 * k1[i] - BHH2 * k9[i] - BHH3 * k12[i];
                let e5 = ER1 * k1[i]
                    + ER6 * k6[i]
                    + ER7 * k7[i]
                    + ER8 * k8[i]
                    + ER9 * k9[i]
                    + ER10 * k10[i]
                    + ER11 * k11[i]
                    + ER12 * k12[i];
                err5 += (e5 / sk).powi(2);
                err3 += (e3 / sk).powi(2);
            }
        }
        if tol.is_none() {
            return 0.0;
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        h.abs() * err5 / (n as f64 * deno).sqrt()
    }

    /// Initial step size (Hairer's heuristic, order 8).
    fn initial_step<F>(&mut self, f: &mut F, t: f64, y: &[f64], tol: &Tolerances, hmax: f64) -> f64
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        let n = self.n as f64;
        let (mut d0, mut d1) = (0.0, 0.0);
        for i in 0..self.n {
            let sk = self.atol[i] + tol.rtol * y[i].abs();
            d0 += (y[i] / sk).powi(2);
            d1 += (self.k[0][i] / sk).powi(2);
        }
        let (d0, d1) = ((d0 / n).sqrt(), (d1 / n).sqrt());
        let mut h0 = if d0 < 1e-10 || d1 < 1e-10 { 1e-6 } else { 0.01 * d0 / d1 };
        h0 = h0.min(hmax);
        for i in 0..self.n {
            self.tmp[i] = y[i] + h0 * self.k[0][i];
        }
        f(t + h0, &self.tmp, &mut self.f_new);
        let mut d2 = 0.0;
        for i in 0..self.n {
            let sk = self.atol[i] + tol.rtol * y[i].abs();
            d2 += ((self.f_new[i] - self.k[0][i]) / sk).powi(2);
        }
        let d2 = (d2 / n).sqrt() / h0;
        let dmax = d1.max(d2);
        let h1 = if dmax <= 1e-15 {
            (1e-6f64).max(h0 * 1e-3)
        } else {
            (0.01 / dmax).powf(1.0 / 8.0)
        };
        (100.0 * h0).min(h1).min(hmax)
    }

    /// Integrate y from t0 to t1 (t1 > t0) with adaptive steps no larger
    /// than `hmax`. `h_start` is a step-size guess (None: automatic).
    /// Returns the step size proposed for a continuation.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate<F, O>(
        &mut self,
        f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        h_start: Option<f64>,
        hmax: f64,
        tol: &Tolerances,
        stats: &mut Stats,
        observer: &mut O,
    ) -> Result<f64>
    where
        F: FnMut(f64, &[f64], &mut [f64]),
        O: StepObserver,
    {
        self.integrate_weighted(f, t0, t1, y, h_start, hmax, tol, None, stats, observer)
    }

    /// [`Dop853::integrate`] with absolute tolerances that change with time:
    /// before each trial step from t, `weights(t, w)` sets factors w_i
    /// (given as 1) and the step is measured against atol_i·w_i.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate_weighted<F, O>(
        &mut self,
        mut f: F,
        t0: f64,
        t1: f64,
        y: &mut [f64],
        h_start: Option<f64>,
        hmax: f64,
        tol: &Tolerances,
        mut weights: Option<&mut Weights>,
        stats: &mut Stats,
        observer: &mut O,
    ) -> Result<f64>
    where
        F: FnMut(f64, &[f64], &mut [f64]),
        O: StepObserver,
    {
        assert_eq!(tol.atol.len(), self.n, "one absolute tolerance per component");
        let mut set_atol = |solver: &mut Self, t: f64| match weights.as_mut() {
            Some(w) => {
                solver.weights.fill(1.0);
                w(t, &mut solver.weights);
                for ((a, &base), &wi) in solver.atol.iter_mut().zip(&tol.atol).zip(&solver.weights) {
                    *a = base * wi;
                }
            }
            None => solver.atol.copy_from_slice(&tol.atol),
        };
        set_atol(self, t0);
        let span = t1 - t0;
        if span <= 0.0 {
            return Ok(h_start.unwrap_or(hmax));
        }
        let hmax = hmax.min(span);
        f(t0, y, &mut self.k[0]);
        stats.rhs_calls += 1;
        let mut h = match h_start {
            Some(h) => h.min(hmax),
            None => {
                stats.rhs_calls += 1;
                self.initial_step(&mut f, t0, y, tol, hmax)
            }
        };
        let mut t = t0;
        let mut last_rejected = false;
        let mut err_old: f64 = 1e-4;
        let mut attempts = 0u64;
        let h_min = 1e-13 * t1.abs().max(span);
        loop {
            attempts += 1;
            if attempts > self.max_steps {
                return Err(Error::Simulation {
                    time_s: Some(t),
                    reason: format!("more than {} integration steps", self.max_steps),
                });
            }
            let last = t + 1.01 * h >= t1;
            if last {
                h = t1 - t;
            }
            set_atol(self, t);
            let err = self.trial(&mut f, t, h, y, Some(tol));
            stats.rhs_calls += 11;
            let finite = err.is_finite() && self.y_new.iter().all(|v| v.is_finite());
            if finite && err <= 1.0 {
                let t_new = if last { t1 } else { t + h };
                f(t_new, &self.y_new, &mut self.f_new);
                stats.rhs_calls += 1;
                if !self.f_new.iter().all(|v| v.is_finite()) {
                    return Err(Error::Simulation {
                        time_s: Some(t_new),
                        reason: "non-finite state derivative".into(),
                    });
                }
                stats.steps += 1;
                observer.accepted(t, y, &self.k[0], t_new, &self.y_new, &self.f_new);
                y.copy_from_slice(&self.y_new);
                std::mem::swap(&mut self.k[0], &mut self.f_new);
                t = t_new;
                let err_c = err.max(1e-30);
                let fac = SAFETY * err_c.powf(-(1.0 / 8.0 - 0.2 * BETA)) * err_old.powf(BETA);
                let fac = fac.clamp(FAC_MIN, FAC_MAX);
                err_old = err_c.max(1e-4);
                let fac = if last_rejected { fac.min(1.0) } else { fac };
                let h_next = (h * fac).min(hmax);
                if last {
                    return Ok(h_next);
                }
                h = h_next;
                last_rejected = false;
            } else {
                stats.rejected += 1;
                last_rejected = true;
                let fac = if finite {
                    (SAFETY * err.powf(-1.0 / 8.0)).clamp(FAC_MIN, 1.0)
                } else {
                    0.1
                };
                h *= fac;
                if h < h_min {
                    return Err(Error::Simulation {
                        time_s: Some(t),
                        reason: if finite {
                            format!("step size {h:.3e} s below the minimum: the solution is too stiff or diverging")
                        } else {
                            "non-finite state (the solution diverged)".into()
                        },
                    });
                }
            }
        }
    }

    /// `steps` fixed steps from t0 to t1 without error control (for order
    /// tests).
    pub fn fixed_steps<F>(&mut self, mut f: F, t0: f64, t1: f64, y: &mut [f64], steps: usize)
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        let h = (t1 - t0) / steps as f64;
        for i in 0..steps {
            let t = t0 + i as f64 * h;
            f(t, y, &mut self.k[0]);
            self.trial(&mut f, t, h, y, None);
            y.copy_from_slice(&self.y_new);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator(omega: f64) -> impl FnMut(f64, &[f64], &mut [f64]) {
        move |_t, y, dy| {
            dy[0] = y[1];
            dy[1] = -omega * omega * y[0];
        }
    }

    /// The oscillator from (1, 0) over [0, t_end] with adaptive steps.
    fn run_oscillator(
        solver: &mut Dop853,
        omega: f64,
        t_end: f64,
        tol: &Tolerances,
        weights: Option<&mut Weights>,
    ) -> ([f64; 2], Stats) {
        let mut y = [1.0, 0.0];
        let mut stats = Stats::default();
        solver
            .integrate_weighted(
                oscillator(omega),
                0.0,
                t_end,
                &mut y,
                None,
                1.0,
                tol,
                weights,
                &mut stats,
                &mut NoObserver,
            )
            .unwrap();
        (y, stats)
    }

    /// Fixed steps: the global error falls by 2⁸ when h halves.
    #[test]
    fn eighth_order_convergence() {
        let omega: f64 = 2.0;
        let t_end = 5.0;
        let exact = (omega * t_end).cos();
        let mut solver = Dop853::new(2);
        let mut errs = Vec::new();
        for steps in [20, 40, 80] {
            let mut y = [1.0, 0.0];
            solver.fixed_steps(oscillator(omega), 0.0, t_end, &mut y, steps);
            errs.push((y[0] - exact).abs());
        }
        for w in errs.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(order > 7.5 && order < 9.5, "observed order {order}, errors {errs:?}");
        }
    }

    /// Adaptive steps: the error is proportional to the tolerance (within a
    /// factor of a few) and within it.
    #[test]
    fn error_follows_tolerance() {
        let omega: f64 = 3.0;
        let t_end = 20.0;
        let exact = [(omega * t_end).cos(), -omega * (omega * t_end).sin()];
        let mut solver = Dop853::new(2);
        let mut errs = Vec::new();
        for rtol in [1e-6, 1e-8, 1e-10] {
            let tol = Tolerances {
                rtol,
                atol: vec![rtol, rtol * omega],
            };
            let (y, stats) = run_oscillator(&mut solver, omega, t_end, &tol, None);
            let err = (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs() / omega);
            errs.push(err);
            assert!(err < 100.0 * rtol * t_end * omega, "rtol {rtol}: error {err}");
            assert_eq!(stats.rhs_calls, 2 + 12 * stats.steps + 11 * stats.rejected);
        }
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                ratio > 10.0 && ratio < 1000.0,
                "error ratio {ratio} for a 100× tolerance step: {errs:?}"
            );
        }
    }

    /// Weights of 1 change nothing; weights that loosen atol as time goes
    /// on take fewer steps than the fixed atol and stay within the looser
    /// tolerance.
    #[test]
    fn weights_scale_the_absolute_tolerances_in_time() {
        let omega: f64 = 3.0;
        let t_end = 20.0;
        let tol = Tolerances {
            rtol: 1e-12,
            atol: vec![1e-10, 1e-10 * omega],
        };
        let run = |weights: Option<&mut Weights>| {
            let (y, stats) = run_oscillator(&mut Dop853::new(2), omega, t_end, &tol, weights);
            (y, stats.steps)
        };
        let fixed = run(None);
        assert_eq!(run(Some(&mut |_, w: &mut [f64]| w.fill(1.0))), fixed);
        let mut looser = |t: f64, w: &mut [f64]| w.fill(if t > 10.0 { 1e3 } else { 1.0 });
        let (y, steps) = run(Some(&mut looser));
        assert!(steps < fixed.1, "{steps} steps against {}", fixed.1);
        let exact = (omega * t_end).cos();
        assert!((y[0] - exact).abs() < 1e-5, "{} vs {exact}", y[0]);
    }

    #[test]
    fn divergence_is_reported_with_its_time() {
        // y' = y² blows up at t = 1 from y(0) = 1.
        let mut solver = Dop853::new(1);
        let tol = Tolerances {
            rtol: 1e-8,
            atol: vec![1e-8],
        };
        let mut y = [1.0];
        let mut stats = Stats::default();
        let err = solver
            .integrate(
                |_, y, dy| dy[0] = y[0] * y[0],
                0.0,
                2.0,
                &mut y,
                None,
                0.1,
                &tol,
                &mut stats,
                &mut NoObserver,
            )
            .unwrap_err();
        match err {
            Error::Simulation { time_s, .. } => assert!((time_s.unwrap() - 1.0).abs() < 1e-3, "{time_s:?}"),
            other => panic!("unexpected {other}"),
        }
    }
}
