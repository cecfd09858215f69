//! The worst wobble phase, exactly (docs/model.md eqs. (51)–(52)).
//!
//! The friction-hoist catenary is linear in the sheave motion. With S_m(t)
//! the response to sin(mθ) and C_m(t) the response to cos(mθ), at 1 mm each,
//! the response to e = Σ_m A_m sin(mθ + φ_m) is
//!
//!   y(t) = Σ_m A_m (cos φ_m S_m(t) + sin φ_m C_m(t)),
//!
//! so at each instant the largest |y| over all phases is Σ_m A_m Z_m(t) with
//! Z_m = √(S_m² + C_m²), reached at φ_m = atan2(C_m, S_m). The worst case over
//! all phases is the maximum of that envelope over the cycle: no sampling of
//! phases. The 2M responses are integrated together as 2M copies of the
//! catenary state sharing one step-size control (and, in the constant-speed
//! stage, one exact propagator), so they share one time grid.
//!
//! **Sampling.** Each response is a quintic Hermite interpolant over a step
//! (eq. (33b); a septic over an interval of the exact stage, eq. (33d)); the envelope (not a polynomial) is evaluated at [`POINTS`] + 1 points per step
//! and refined by golden-section search around the best of them, to 1e-3 of
//! the step. The envelope holds frequencies up to about twice the fastest
//! response ω, so the search leaves the maximum at most 2·10⁻⁶(ωh)² low
//! (relative), at most 8·10⁻⁷ with steps no longer than a tenth of the
//! period 2π/ω: above the interpolation error (≈ (ωh)⁶/46 080) on most
//! steps, below the integration tolerances used.

pub(super) use super::columns::{Sorted, UNIT, sorted, unit_columns};
use super::dop853::Stats;
use super::driver::{self, CycleModel, Observer, Step};
use super::family::FamilyCache;
use super::hermite::{Hermite, Jet};
use super::lti::ConstantStage;
use super::runout_bound::RunoutFollow;
use super::stages;
use super::start_angle::{StartAngleFollow, StartAnglePeak};
use crate::error::{Error, Result};
use crate::model::catenary::Catenary;
use crate::model::drive::{Case, Drive};
use crate::model::excitation::{EndMotion, Excitation, Order};
use crate::study::Study;

/// Interior evaluation points of the envelope per step (before refinement).
pub const POINTS: usize = 8;

/// One maximum over the cycle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Peak {
    /// The largest |y(L_c/2, t)| [m].
    pub max: f64,
    /// When [s].
    pub time: f64,
    /// The phases φ_m [rad] that reach it (the study's for a study-phase peak).
    pub phases: Vec<f64>,
}

/// The worst-phase and study-phase maxima of one case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Envelope {
    /// The orders of the case, with their amplitudes [m] and study phases.
    pub orders: Vec<Order>,
    /// All orders together at their worst phases: max_t Σ_m A_m Z_m(t).
    pub worst: Peak,
    /// Z_m(t*) [m] of each order's 1 mm columns at the instant t* of
    /// `worst`: the worst case is Σ_m (A_m / 1 mm) Z_m(t*), and the row
    /// Z_m(t*) is a cutting plane of the tolerance plan (docs/model.md eq. (48b)).
    pub worst_unit: Vec<f64>,
    /// Each order alone at its worst phase: max_t A_m Z_m(t).
    pub worst_per_order: Vec<Peak>,
    /// All orders together at the study's phases.
    pub study: Peak,
    /// Each order alone at its study phase.
    pub study_per_order: Vec<Peak>,
    /// All orders together at each of the extra phase sets asked for (e.g.
    /// random samples): exact maxima from the same columns.
    pub samples: Vec<Peak>,
    /// All orders together at the study's phases and the worst start angle
    /// θ₀ (eq. (63b)), when asked for ([`simulate_start_angle`]).
    pub start_angle: Option<StartAnglePeak>,
    /// Tensions and frequencies of the case over the cycle.
    pub ranges: super::cycle::Ranges,
    /// Integrator statistics (one integration of all 2M columns).
    pub stats: Stats,
}

/// A model whose state is 2M columns of one linear span, column 2j the
/// response to sin(m_j θ) and column 2j + 1 to cos(m_j θ), 1 mm each: what
/// the envelope observer ([`Follow`]) follows. The friction-hoist catenary
/// ([`Columns`]) and the transverse span model (`span_envelope`) are such
/// models.
pub(super) trait ColumnModel: CycleModel {
    /// The number of columns 2M.
    fn column_count(&self) -> usize;
    /// The state length of one column.
    fn block(&self) -> usize;
    /// The end motion of every column at (k, t), into `out`.
    fn column_ends(&self, k: usize, t: f64, out: &mut [EndMotion]);
    /// The midpoint displacement of one column's state `y` with end displacement `e` [m].
    fn column_midspan(&self, y: &[f64], e: f64) -> f64;
    /// Its rate, from the velocity half of `y` and the end velocity `ed` [m/s]
    /// (of a derivative and the end acceleration: the midpoint's acceleration).
    fn column_midspan_rate(&self, y: &[f64], ed: f64) -> f64;
}

/// The 2M forcing columns of one case as one model.
struct Columns<'a> {
    cat: Catenary,
    drive: Drive<'a>,
    /// The Magnus stages shared by the loads of a band case, if any.
    families: Option<&'a FamilyCache>,
    /// Column 2j: sin(m_j θ), column 2j + 1: cos(m_j θ), 1 mm each.
    columns: Vec<Excitation>,
    /// The orders m_j.
    orders: Vec<u32>,
}

impl ColumnModel for Columns<'_> {
    fn column_count(&self) -> usize {
        self.columns.len()
    }

    fn block(&self) -> usize {
        self.cat.dim()
    }

    fn column_ends(&self, k: usize, t: f64, out: &mut [EndMotion]) {
        self.ends_into(k, t, out, None);
    }

    fn column_midspan(&self, y: &[f64], e: f64) -> f64 {
        self.cat.midspan(y, e)
    }

    fn column_midspan_rate(&self, y: &[f64], ed: f64) -> f64 {
        self.cat.midspan_rate(y, ed)
    }
}

impl Columns<'_> {
    /// The end motions of every column at (k, t), into `out` (2M values):
    /// sin(mθ) and cos(mθ) by the Chebyshev recurrence from one sin_cos;
    /// with `jerks`, their third derivatives too (θ⃛ = 0 within a propagated
    /// stage, which has no jerk).
    fn ends_into(&self, k: usize, t: f64, out: &mut [EndMotion], mut jerks: Option<&mut [f64]>) {
        let kin = self.drive.kinematics(k, t);
        let (th, thd, thdd) = self.drive.excitation().angle(t, &kin);
        let (s1, c1) = th.sin_cos();
        let (mut s_prev, mut c_prev, mut s_m, mut c_m) = (0.0, 1.0, s1, c1);
        let mut m = 1u32;
        for (j, &order) in self.orders.iter().enumerate() {
            while m < order {
                let (s_next, c_next) = (2.0 * c1 * s_m - s_prev, 2.0 * c1 * c_m - c_prev);
                (s_prev, c_prev, s_m, c_m) = (s_m, c_m, s_next, c_next);
                m += 1;
            }
            let mf = f64::from(order);
            let (w, w2) = (mf * thd, mf * mf * thd * thd);
            out[2 * j] = EndMotion {
                e: UNIT * s_m,
                ed: UNIT * w * c_m,
                edd: UNIT * (mf * thdd * c_m - w2 * s_m),
            };
            out[2 * j + 1] = EndMotion {
                e: UNIT * c_m,
                ed: -UNIT * w * s_m,
                edd: -UNIT * (mf * thdd * s_m + w2 * c_m),
            };
            if let Some(jerks) = jerks.as_deref_mut() {
                // d/dt of ë: −3m²θ̇θ̈ (sin, cos) − m³θ̇³ (cos, −sin).
                let (a, b) = (3.0 * mf * w * thdd, w2 * w);
                jerks[2 * j] = -UNIT * (a * s_m + b * c_m);
                jerks[2 * j + 1] = UNIT * (b * s_m - a * c_m);
            }
        }
    }

    fn ends(&self, k: usize, t: f64) -> Vec<EndMotion> {
        let mut out = vec![EndMotion::default(); self.columns.len()];
        self.ends_into(k, t, &mut out, None);
        out
    }
}

impl CycleModel for Columns<'_> {
    fn dim(&self) -> usize {
        self.block() * self.columns.len()
    }

    fn derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if crate::model::matvec::simd_available() {
            // SAFETY: the processor has AVX2 and FMA (checked on the line
            // above; the detection is cached).
            return unsafe { self.derivative_avx2(k, t, y, dy, None) };
        }
        self.derivative_body(k, t, y, dy, None)
    }

    fn stage_jump(&self, k: usize, t: f64, y: &mut [f64]) {
        let n = self.block();
        let (before, after) = (self.ends(k - 1, t), self.ends(k, t));
        for ((b, a), yb) in before.iter().zip(&after).zip(y.chunks_exact_mut(n)) {
            self.cat.apply_end_velocity_jump(yb, a.ed - b.ed);
        }
    }

    fn exact_stage(&self, k: usize, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        stages::constant_stage_of(&self.drive, &self.cat, &self.columns, k, (t1, t2), dt_max)
    }

    fn sheave_angle(&self, k: usize, t: f64) -> f64 {
        self.drive.excitation().angle(t, &self.drive.kinematics(k, t)).0
    }

    fn varying_stage(&self, k: usize, t1: f64, t2: f64, dt_max: f64) -> Option<ConstantStage> {
        stages::varying_stage_of(
            &self.drive,
            self.families,
            &self.cat,
            &self.columns,
            k,
            (t1, t2),
            dt_max,
        )
    }

    fn exact_jerk_signals(&self) -> usize {
        self.columns.len()
    }

    fn exact_derivative(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64], jerks: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if crate::model::matvec::simd_available() {
            // SAFETY: the processor has AVX2 and FMA (checked on the line
            // above; the detection is cached).
            return unsafe { self.derivative_avx2(k, t, y, dy, Some(jerks)) };
        }
        self.derivative_body(k, t, y, dy, Some(jerks))
    }
}

impl Columns<'_> {
    /// [`CycleModel::derivative`] compiled for AVX2: the catenary's modal
    /// loops of every column in 256-bit registers. The arithmetic is the
    /// same (no fused multiply–adds are formed), so the rounding is too.
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn derivative_avx2(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64], jerks: Option<&mut [f64]>) {
        self.derivative_body(k, t, y, dy, jerks)
    }

    /// dy/dt at (k, t), and with `jerks` each column's midspan jerk
    /// (constant V and A_x: the exact stage).
    #[inline(always)]
    fn derivative_body(&self, k: usize, t: f64, y: &[f64], dy: &mut [f64], jerks: Option<&mut [f64]>) {
        let (op, _) = self.drive.op_without_end(k, t);
        // A small stack buffer for the usual few orders (zeroing a large one
        // at every call costs more than the forcing itself).
        let mut stack = [EndMotion::default(); 16];
        let mut heap = Vec::new();
        let ends: &mut [EndMotion] = if self.columns.len() <= stack.len() {
            &mut stack[..self.columns.len()]
        } else {
            heap.resize(self.columns.len(), EndMotion::default());
            &mut heap
        };
        match jerks {
            None => {
                self.ends_into(k, t, ends, None);
                self.cat.derivative_columns(&op, ends, y, dy, |_, _, _, _| {});
            }
            Some(jerks) => {
                // The ends' third derivatives go into `jerks` first, then
                // each is replaced by its column's midspan jerk.
                self.ends_into(k, t, ends, Some(&mut *jerks));
                let rate = self.drive.c2_rate_at(k, t);
                self.cat.derivative_columns(&op, ends, y, dy, |j, op, yb, dyb| {
                    jerks[j] = self.cat.midspan_jerk(op, rate, yb, dyb, jerks[j]);
                });
            }
        }
    }
}

/// A running maximum.
#[derive(Clone, Copy)]
struct Best {
    max: f64,
    time: f64,
}

/// Follows the envelopes and the study-phase responses through every step.
pub(super) struct Follow {
    /// A_m / 1 mm, and the study phases.
    scale: Vec<f64>,
    phases: Vec<f64>,
    stage: usize,
    /// The end motions at the previous step's end (and when), and a
    /// buffer for the next: reused from step to step.
    last_ends: Option<f64>,
    ends: [Vec<EndMotion>; 2],
    /// The per-column interpolants of the current step (reused buffer).
    interps: Vec<Hermite>,
    /// The midspan jets of every column at the previous step's end.
    jets: Vec<Jet>,
    worst: Best,
    worst_phases: Vec<f64>,
    worst_unit: Vec<f64>,
    worst_m: Vec<(Best, f64)>,
    study: Best,
    study_m: Vec<Best>,
    /// Extra phase sets and their running maxima.
    sets: Vec<Vec<f64>>,
    sets_best: Vec<Best>,
    /// Follow the all-orders worst case alone (the bound of every other
    /// maximum of the case), skipping each order alone and the study's phases.
    worst_only: bool,
    /// The worst runout shapes of a given TIR (eq. (62)), when asked for.
    runout: Option<RunoutFollow>,
    /// The worst start angle of the study's phases (eq. (63b)), when asked for.
    start_angle: Option<StartAngleFollow>,
    /// The orders m_j of the columns (ascending).
    orders_m: Vec<u32>,
}

impl Follow {
    /// Σ_m s_m √(S_m² + C_m²) at t from the per-column interps.
    fn envelope(&self, interps: &[Hermite], t: f64) -> f64 {
        interps
            .chunks_exact(2)
            .zip(&self.scale)
            .map(|(sc, a)| a * norm(sc[0].at(t), sc[1].at(t)))
            .sum()
    }

    /// The maximum over [t0, t1] of `f`: the best of `POINTS` + 1 samples,
    /// refined by golden-section search in the bracket around it to 1e-3 of
    /// the step (the value is then within ~1e-7 of the bracket's maximum) —
    /// unless the best sample is more than 1 % below `best` so far, which
    /// the refinement could not overtake.
    fn step_max(t0: f64, t1: f64, best: f64, f: impl Fn(f64) -> f64) -> (f64, f64) {
        let h = t1 - t0;
        let ts: [f64; POINTS + 1] = std::array::from_fn(|i| t0 + h * i as f64 / POINTS as f64);
        let vs: [f64; POINTS + 1] = ts.map(&f);
        let (i, _) = vs
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least two samples");
        if vs[i] < 0.99 * best {
            return (vs[i], ts[i]);
        }
        let (a, b) = (ts[i.saturating_sub(1)], ts[(i + 1).min(POINTS)]);
        let (tm, vm) = crate::golden::maximise(a, b, 1e-3 * h, f);
        if vm > vs[i] { (vm, tm) } else { (vs[i], ts[i]) }
    }
}

impl<M: ColumnModel> Observer<M> for Follow {
    fn begin(&mut self, _model: &M, _y0: &[f64]) {}

    fn stage(&mut self, k: usize) {
        self.stage = k;
        self.last_ends = None;
    }

    fn accepted(&mut self, m: &M, step: &Step) {
        let Step {
            t0,
            y0,
            f0,
            t1,
            y1,
            f1,
            jerks,
        } = *step;
        let n = m.block();
        let [mut e0, mut e1] = std::mem::take(&mut self.ends);
        e0.resize(m.column_count(), EndMotion::default());
        e1.resize(m.column_count(), EndMotion::default());
        // The end of the previous step is this one's start: its end motions
        // and midspan jets are reused (the same state and derivative).
        let reuse = self.last_ends == Some(t0);
        if !reuse {
            m.column_ends(self.stage, t0, &mut e0);
        }
        m.column_ends(self.stage, t1, &mut e1);
        let jet = |y: &[f64], f: &[f64], e: &EndMotion| Jet {
            value: m.column_midspan(y, e.e),
            rate: m.column_midspan_rate(y, e.ed),
            acc: m.column_midspan_rate(f, e.edd),
        };
        let mut interps = std::mem::take(&mut self.interps);
        interps.clear();
        self.jets.resize(m.column_count(), Jet::default());
        for (c, last) in self.jets.iter_mut().enumerate() {
            let block = c * n..(c + 1) * n;
            let a = if reuse {
                *last
            } else {
                jet(&y0[block.clone()], &f0[block.clone()], &e0[c])
            };
            let b = jet(&y1[block.clone()], &f1[block], &e1[c]);
            *last = b;
            interps.push(match jerks {
                Some((ja, jb)) => Hermite::septic(t0, a, ja[c], t1, b, jb[c]),
                None => Hermite::new(t0, a, t1, b),
            });
        }
        // The end of this step is the start of the next.
        self.last_ends = Some(t1);
        self.ends = [e1, e0];
        self.judge(&interps, t0, t1);
        self.interps = interps;
    }
}

impl Follow {
    /// Update the maxima with the interpolants of one step [t0, t1].
    fn judge(&mut self, interps: &[Hermite], t0: f64, t1: f64) {
        // Bounds of each order's Z_m over the step from the interpolants'
        // Bernstein coefficients (Z_m ≤ √(b_S² + b_C²)): most steps lie
        // well below the maxima so far and need no sampling (the maxima are
        // the same; the bound's margin covers the rounding).
        let z_bound: Vec<f64> = interps
            .chunks_exact(2)
            .zip(&self.scale)
            .map(|(sc, a)| a * norm(sc[0].bound(), sc[1].bound()))
            .collect();
        // 1. all orders at their worst phases: the envelope Σ_m A_m Z_m
        let (v, t) = if z_bound.iter().sum::<f64>() <= self.worst.max {
            (0.0, t0)
        } else {
            Self::step_max(t0, t1, self.worst.max, |t| self.envelope(interps, t))
        };
        if v > self.worst.max {
            self.worst = Best { max: v, time: t };
            self.worst_phases = interps
                .chunks_exact(2)
                .map(|sc| sc[1].at(t).atan2(sc[0].at(t)))
                .collect();
            self.worst_unit = interps
                .chunks_exact(2)
                .map(|sc| norm(sc[0].at(t), sc[1].at(t)))
                .collect();
        }
        if let Some(r) = &mut self.runout {
            let unit: Vec<f64> = interps
                .chunks_exact(2)
                .map(|sc| norm(sc[0].bound(), sc[1].bound()))
                .collect();
            r.record(interps, &unit, t0, t1);
        }
        if let Some(sa) = &mut self.start_angle {
            let bound: f64 = z_bound.iter().sum();
            sa.judge(interps, &self.scale, &self.phases, (t0, t1), bound, |a, b, best, f| {
                Self::step_max(a, b, best, f)
            });
        }
        if self.worst_only {
            return;
        }
        // 2. each order alone at its worst phase
        for (j, sc) in interps.chunks_exact(2).enumerate() {
            let a = self.scale[j];
            let best = self.worst_m[j].0.max;
            if z_bound[j] <= best {
                continue;
            }
            let (v, t) = Self::step_max(t0, t1, best, |t| a * norm(sc[0].at(t), sc[1].at(t)));
            if v > best {
                self.worst_m[j] = (Best { max: v, time: t }, sc[1].at(t).atan2(sc[0].at(t)));
            }
        }
        // 3. the study's phases: linear combinations of the interpolants, exact maxima
        let mut all = Hermite::zero(t0, t1);
        for (j, sc) in interps.chunks_exact(2).enumerate() {
            let (s, c) = self.phases[j].sin_cos();
            let one = sc[0].scaled(self.scale[j] * c).plus(&sc[1].scaled(self.scale[j] * s));
            if let Some((v, t)) = one.max_abs_above(self.study_m[j].max) {
                self.study_m[j] = Best { max: v, time: t };
            }
            all = all.plus(&one);
        }
        if let Some((v, t)) = all.max_abs_above(self.study.max) {
            self.study = Best { max: v, time: t };
        }
        // 4. extra phase sets
        for (set, best) in self.sets.iter().zip(self.sets_best.iter_mut()) {
            let mut p = Hermite::zero(t0, t1);
            for (j, sc) in interps.chunks_exact(2).enumerate() {
                let (s, c) = set[j].sin_cos();
                p = p
                    .plus(&sc[0].scaled(self.scale[j] * c))
                    .plus(&sc[1].scaled(self.scale[j] * s));
            }
            if let Some((v, t)) = p.max_abs_above(best.max) {
                *best = Best { max: v, time: t };
            }
        }
    }
}

/// √(a² + b²) (no overflow guard needed at rope displacements).
fn norm(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// Simulate the forcing columns of `case` (its orders' amplitudes A_m and
/// study phases φ_m) and return the worst-phase and study-phase maxima, and
/// the maxima at each phase set of `sets` (one phase per order of the case).
pub fn simulate_envelope(study: &Study, case: &Case, sets: &[Vec<f64>]) -> Result<Envelope> {
    simulate_envelope_shared(study, case, sets, None)
}

/// [`simulate_envelope`] with the Magnus stages `families` shares among the
/// loads of an uncertainty-band case (docs/model.md eq. (33f)), where it
/// serves this case.
pub fn simulate_envelope_shared(
    study: &Study,
    case: &Case,
    sets: &[Vec<f64>],
    families: Option<&FamilyCache>,
) -> Result<Envelope> {
    envelope_of(study, case, sets, false, families)
}

/// The all-orders worst case of `case` alone (its `worst`, `worst_unit`,
/// `ranges` and `stats`; the other maxima are left at zero, and no phase
/// sets are followed): the largest of every maximum of the case — each
/// order alone at its worst phase is below it at every instant, and so is
/// any fixed set of phases — for about a fifth less work.
pub fn simulate_worst(study: &Study, case: &Case) -> Result<Envelope> {
    simulate_worst_shared(study, case, None)
}

/// [`simulate_worst`] with the Magnus stages `families` shares among the
/// loads of an uncertainty-band case (docs/model.md eq. (33f)), where it
/// serves this case.
pub fn simulate_worst_shared(study: &Study, case: &Case, families: Option<&FamilyCache>) -> Result<Envelope> {
    envelope_of(study, case, &[], true, families)
}

/// [`simulate_worst`] of orders 1…M at 1 mm each (`case`'s orders), also
/// following max_t F_K(t) of eq. (62) over the first K orders for each K
/// of `prefixes` (each at most M).
pub fn simulate_runout_bound(study: &Study, case: &Case, prefixes: &[usize]) -> Result<(Envelope, RunoutFollow)> {
    let unit = case
        .orders
        .iter()
        .enumerate()
        .all(|(j, o)| o.m as usize == j + 1 && o.amplitude == UNIT);
    if !unit || prefixes.iter().any(|&k| k == 0 || k > case.orders.len()) {
        return Err(Error::Simulation {
            time_s: None,
            reason: "the runout bound takes orders 1…M at 1 mm and prefixes from 1 to M".into(),
        });
    }
    let mut out = None;
    let env = envelope_run(
        study,
        case,
        &[],
        true,
        None,
        &mut |f| f.runout = Some(RunoutFollow::new(prefixes)),
        &mut out,
    )?;
    Ok((env, out.unwrap_or_else(|| RunoutFollow::new(prefixes))))
}

fn envelope_of(
    study: &Study,
    case: &Case,
    sets: &[Vec<f64>],
    worst_only: bool,
    families: Option<&FamilyCache>,
) -> Result<Envelope> {
    envelope_run(study, case, sets, worst_only, families, &mut |_| {}, &mut None)
}

/// [`simulate_envelope`], also following all orders together at the
/// study's phases and the worst start angle θ₀ of the sheave (order m at
/// φ_m + m θ₀, docs/model.md eq. (63b)): its `start_angle`.
pub fn simulate_start_angle(study: &Study, case: &Case, sets: &[Vec<f64>]) -> Result<Envelope> {
    let mut follow = |f: &mut Follow| f.start_angle = Some(StartAngleFollow::new(&f.orders_m));
    envelope_run(study, case, sets, false, None, &mut follow, &mut None)
}

/// [`envelope_of`], with what `ask` adds to the observer (the runout
/// shapes of eq. (62), their maxima into `out`; the start angle).
fn envelope_run(
    study: &Study,
    case: &Case,
    sets: &[Vec<f64>],
    worst_only: bool,
    families: Option<&FamilyCache>,
    ask: &mut dyn FnMut(&mut Follow),
    out: &mut Option<RunoutFollow>,
) -> Result<Envelope> {
    let sorted = sorted(case, sets)?;
    // The drive carries the case's orders for its frequency scales (step
    // limit), the columns carry the forcing.
    let inputs = study.catenary_inputs();
    let drive = Drive::new(inputs, case);
    let cat = inputs.catenary();
    let n = cat.dim();
    let columns = unit_columns(&sorted.orders, |o| inputs.excitation(o));
    let tol = super::cycle::tolerances(study, &drive, n, UNIT, columns.len());
    let hmax = super::step_limit(drive.reference_frequency());
    let model = Columns {
        cat,
        drive,
        families,
        orders: sorted.orders.iter().map(|o| o.m).collect(),
        columns,
    };
    let mut follow = Follow::new(&sorted.orders, &sorted.sets, worst_only);
    ask(&mut follow);
    follow_with(&model, study, &tol, hmax, sorted, follow, out, |m| {
        super::cycle::ranges(study, &m.drive)
    })
}

/// Run the columns of `model` through the cycle and follow their
/// envelopes: the maxima of `sorted`'s orders (their amplitudes and study
/// phases) and phase sets, with the case's `ranges`.
pub(super) fn envelope_with<M: ColumnModel>(
    model: &M,
    study: &Study,
    tol: &super::dop853::Tolerances,
    hmax: f64,
    sorted: Sorted,
    worst_only: bool,
    ranges: impl FnOnce(&M) -> super::cycle::Ranges,
) -> Result<Envelope> {
    let follow = Follow::new(&sorted.orders, &sorted.sets, worst_only);
    follow_with(model, study, tol, hmax, sorted, follow, &mut None, ranges)
}

/// [`envelope_with`] with the observer given (its runout maxima, if any,
/// into `runout`).
#[allow(clippy::too_many_arguments)]
fn follow_with<M: ColumnModel>(
    model: &M,
    study: &Study,
    tol: &super::dop853::Tolerances,
    hmax: f64,
    sorted: Sorted,
    mut follow: Follow,
    runout: &mut Option<RunoutFollow>,
    ranges: impl FnOnce(&M) -> super::cycle::Ranges,
) -> Result<Envelope> {
    let Sorted {
        given,
        perm,
        orders,
        sets,
    } = sorted;
    let stats = driver::drive(model, study, tol, hmax, &mut follow)?;
    *runout = follow.runout.take().map(|mut r| {
        r.finish();
        r
    });
    if !follow.worst.max.is_finite() {
        return Err(Error::Simulation {
            time_s: Some(follow.worst.time),
            reason: "non-finite midspan displacement".into(),
        });
    }
    Ok(follow.into_envelope(orders, given, &perm, &sets, ranges(model), stats))
}

impl Follow {
    /// The observer of `orders` (ascending) with the extra phase `sets`,
    /// every maximum at zero.
    pub(super) fn new(orders: &[Order], sets: &[Vec<f64>], worst_only: bool) -> Self {
        let zero = Best { max: 0.0, time: 0.0 };
        Follow {
            scale: orders.iter().map(|o| o.amplitude / UNIT).collect(),
            phases: orders.iter().map(|o| o.phase).collect(),
            stage: 0,
            last_ends: None,
            ends: [Vec::new(), Vec::new()],
            interps: Vec::new(),
            jets: Vec::new(),
            worst: zero,
            worst_phases: vec![0.0; orders.len()],
            worst_unit: vec![0.0; orders.len()],
            worst_m: vec![(zero, 0.0); orders.len()],
            study: zero,
            study_m: vec![zero; orders.len()],
            sets: sets.to_vec(),
            sets_best: vec![zero; sets.len()],
            worst_only,
            runout: None,
            start_angle: None,
            orders_m: orders.iter().map(|o| o.m).collect(),
        }
    }
}

impl Follow {
    /// The envelope of the followed maxima, orders and phases back in the
    /// order the case gave them (`given`, `orders[i] = given[perm[i]]`).
    pub(super) fn into_envelope(
        self,
        orders: Vec<Order>,
        given: Vec<Order>,
        perm: &[usize],
        sets: &[Vec<f64>],
        ranges: super::cycle::Ranges,
        stats: Stats,
    ) -> Envelope {
        let study_phases: Vec<f64> = orders.iter().map(|o| o.phase).collect();
        // position of given order i in the sorted columns
        let mut at = vec![0; perm.len()];
        for (sorted, &i) in perm.iter().enumerate() {
            at[i] = sorted;
        }
        let back = |v: &[f64]| -> Vec<f64> { at.iter().map(|&j| v[j]).collect() };
        let env = Envelope {
            worst: Peak {
                max: self.worst.max,
                time: self.worst.time,
                phases: self
                    .worst_phases
                    .iter()
                    .map(|p| p.rem_euclid(std::f64::consts::TAU))
                    .collect(),
            },
            worst_unit: self.worst_unit.clone(),
            worst_per_order: self
                .worst_m
                .iter()
                .map(|(b, p)| Peak {
                    max: b.max,
                    time: b.time,
                    phases: vec![p.rem_euclid(std::f64::consts::TAU)],
                })
                .collect(),
            study: Peak {
                max: self.study.max,
                time: self.study.time,
                phases: study_phases.clone(),
            },
            study_per_order: self
                .study_m
                .iter()
                .zip(&study_phases)
                .map(|(b, &p)| Peak {
                    max: b.max,
                    time: b.time,
                    phases: vec![p],
                })
                .collect(),
            samples: self
                .sets_best
                .iter()
                .zip(sets)
                .map(|(b, p)| Peak {
                    max: b.max,
                    time: b.time,
                    phases: p.clone(),
                })
                .collect(),
            start_angle: self.start_angle.map(|s| s.best),
            ranges,
            orders,
            stats,
        };
        Envelope {
            worst: Peak {
                phases: back(&env.worst.phases),
                ..env.worst
            },
            worst_unit: back(&env.worst_unit),
            worst_per_order: at.iter().map(|&j| env.worst_per_order[j].clone()).collect(),
            study: Peak {
                phases: back(&env.study.phases),
                ..env.study
            },
            study_per_order: at.iter().map(|&j| env.study_per_order[j].clone()).collect(),
            samples: env
                .samples
                .iter()
                .map(|p| Peak {
                    phases: back(&p.phases),
                    ..p.clone()
                })
                .collect(),
            orders: given,
            ..env
        }
    }
}
