//! The Magnus propagators of an accelerating or decelerating stage for
//! every payload of a range at once (docs/model.md eq. (33f)).
//!
//! The loads of one uncertainty-band case differ only in the payload. The
//! interval propagators of eq. (33e) are analytic in the interval's
//! midpoint time and in the payload, so one Chebyshev series in both (a
//! tensor product, from exponentials at n_t × n_p nodes) serves every load
//! of the range: a load then costs one contraction over the payload terms
//! instead of its own exponentials. The series is a function of the case
//! alone (its study and payload range, whichever task builds it first), so
//! the results stay the same sequential or parallel, sharded or resumed.
//!
//! The cache is runtime state: the bands make one per case and pass it to
//! the simulations of that case (it is never part of a [`Study`]). It is
//! keyed on the [`CatenaryInputs`] of its owner, everything a [`Drive`] and
//! its catenary read, and built from those inputs with the owner's sweep
//! orders and interval length (fixed when the cache is made), so a drive
//! with other inputs (another rope density, a rope's tension cell) or with
//! another catenary neither uses nor builds it; a drive with an order
//! outside the owner's, or a shorter step limit, builds its own.

use super::drifting::{self, Drifting, Exponentials};
use super::lti::ConstantStage;
use crate::model::catenary::Catenary;
use crate::model::drive::{Case, CatenaryInputs, Drive};
use crate::model::excitation::Excitation;
use crate::study::Study;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Node counts tried (time, payload), cheapest first.
const NODES: [(usize, usize); 4] = [(12, 16), (24, 16), (12, 32), (24, 32)];

/// Chebyshev coefficients of one matrix-valued function, each a flat
/// column-major matrix.
type Series = Vec<Vec<f64>>;

/// The families of one case's accelerating and decelerating stages (one
/// cell per stage of the owner's profile; steady stages leave theirs
/// empty), built on first use from the cache's owner study.
pub struct FamilyCache {
    /// Payload range covered [kg].
    payloads: (f64, f64),
    /// The case study the families are built from: only a drive with the
    /// same [`CatenaryInputs`] uses them, so they are the owner's whatever
    /// task comes first.
    owner: Owner,
    stages: Vec<OnceLock<Option<Family>>>,
    /// Loads served from a family (for tests).
    uses: AtomicUsize,
}

/// The owner, its orders and the interval limit [s].
struct Owner {
    study: Box<Study>,
    ms: Vec<u32>,
    hmax: f64,
}

impl std::fmt::Debug for FamilyCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FamilyCache {{ payloads: {:?} }}", self.payloads)
    }
}

impl FamilyCache {
    /// An empty cache for payloads `lo`…`hi` [kg] of the case `study`.
    pub fn new(study: &Study, lo: f64, hi: f64) -> Self {
        let owner = study.clone();
        let orders = owner.active_orders();
        // One interval length for every payload: the shortest step limit
        // of the range (f₁ grows with the tension, so at one of its ends).
        let hmax = [lo, hi]
            .iter()
            .map(|&p| {
                let d = Drive::new(
                    owner.catenary_inputs(),
                    &Case {
                        payload: p,
                        orders: orders.clone(),
                    },
                );
                super::step_limit(d.reference_frequency())
            })
            .fold(f64::INFINITY, f64::min);
        let owner_stages = owner.profile.stages().to_vec();
        let mut ms: Vec<u32> = owner.sweep.orders.clone();
        ms.sort_unstable();
        ms.dedup();
        FamilyCache {
            payloads: (lo, hi),
            owner: Owner {
                study: Box::new(owner),
                ms,
                hmax,
            },
            stages: owner_stages.iter().map(|_| OnceLock::new()).collect(),
            uses: AtomicUsize::new(0),
        }
    }

    /// Whether the accelerating and the decelerating stage's families have
    /// been built (and converged), in stage order.
    pub fn built(&self) -> Vec<bool> {
        let steady = self
            .owner
            .study
            .profile
            .stages()
            .iter()
            .map(|s| s.is_steady() || !s.has_constant_acceleration());
        self.stages
            .iter()
            .zip(steady)
            .filter(|(_, steady)| !steady)
            .map(|(s, _)| matches!(s.get(), Some(Some(_))))
            .collect()
    }

    /// How many stages of single loads were served from a family.
    pub fn uses(&self) -> usize {
        self.uses.load(Ordering::Relaxed)
    }
}

/// The two-dimensional series of one stage.
struct Family {
    dim: usize,
    /// The owner's orders, in the order of `forced`.
    ms: Vec<u32>,
    /// The stage [s], its intervals and their length Δ [s].
    stage: (f64, f64),
    intervals: usize,
    dt: f64,
    /// The payload map to [−1, 1]: centre and half-width [kg].
    payload: (f64, f64),
    /// Coefficients of Φ: `phi[k][l]` of T_k(time) T_l(payload).
    phi: Vec<Vec<Vec<f64>>>,
    /// Coefficients of each order's G_m, likewise.
    forced: Vec<Vec<Vec<Vec<f64>>>>,
}

/// The varying stage `k` of `drive`'s case from `cache`, when the drive
/// has the inputs of the cache's owner, the cache covers the payload and
/// the intervals are at most `dt_max`. None: build the stage for this load
/// alone.
pub(super) fn stage(
    cache: &FamilyCache,
    drive: &Drive,
    cat: &Catenary,
    excs: &[Excitation],
    k: usize,
    (t1, t2): (f64, f64),
    dt_max: f64,
) -> Option<ConstantStage> {
    let owner = cache.owner.study.catenary_inputs();
    if owner
        .profile
        .stages()
        .get(k)
        .is_none_or(|s| s.is_steady() || !s.has_constant_acceleration())
    {
        return None;
    }
    let (lo, hi) = cache.payloads;
    let p = drive.payload;
    let b = owner.profile.boundaries();
    // A drive of other inputs (a rope's cell, another catenary) builds its
    // own, and never the cache's: the families are the owner's whoever
    // comes first. So does a catenary other than the inputs' (the stage's
    // blocks are the caller's).
    if *drive.inputs() != owner
        || (t1, t2) != (b[k], b[k + 1])
        || cat.key()
            != (
                owner.modes,
                owner.catenary_length,
                owner.damping_ratio,
                owner.high_orders,
            )
    {
        return None;
    }
    // No task of rayon's runs inside the build (it would block on this
    // cell): the other threads of the case wait for it.
    let family = cache.stages[k].get_or_init(|| build(owner, k, cache)).as_ref()?;
    if !((lo..=hi).contains(&p) && family.dt <= dt_max) {
        return None;
    }
    let w = ((p - family.payload.0) / family.payload.1).clamp(-1.0, 1.0);
    let terms = family
        .forced
        .iter()
        .map(|f| f[0].len())
        .fold(family.phi[0].len(), usize::max);
    let tw = drifting::chebyshev_t(w, terms);
    let contract = |c: &[Vec<Vec<f64>>]| -> Vec<Vec<f64>> {
        c.iter()
            .map(|by_load| {
                let mut out = vec![0.0; by_load[0].len()];
                for (v, &wl) in by_load.iter().zip(&tw) {
                    for (o, &x) in out.iter_mut().zip(v) {
                        *o += wl * x;
                    }
                }
                out
            })
            .collect()
    };
    let phi = contract(&family.phi);
    let forced: Vec<Vec<Vec<f64>>> = family.forced.iter().map(|f| contract(f)).collect();
    let (at, _, _) = drifting::midpoint_map(family.stage.0, family.intervals, family.dt)?;
    let d = Drifting::from_series(family.dim, &family.ms, phi, forced, excs, &at)?;
    cache.uses.fetch_add(1, Ordering::Relaxed);
    Some(ConstantStage::from_drifting(
        family.dim,
        d,
        t1,
        family.dt,
        family.intervals,
    ))
}

/// The family of stage `k` of the cache's owner over its payloads, or None
/// when its series does not converge within [`NODES`] (each load then
/// builds its own).
fn build(inputs: CatenaryInputs, k: usize, cache: &FamilyCache) -> Option<Family> {
    let cat = &inputs.catenary();
    let b = inputs.profile.boundaries();
    let (t1, t2) = (b[k], b[k + 1]);
    let (lo, hi) = cache.payloads;
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let ms = cache.owner.ms.clone();
    let drive_at = |p: f64| {
        Drive::new(
            inputs,
            &Case {
                payload: p,
                orders: Vec::new(),
            },
        )
    };
    let hmax = cache.owner.hmax;
    let (intervals, dt) = super::lti::sampling(t1, t2, hmax);
    let (_, t_mid, t_half) = drifting::midpoint_map(t1, intervals, dt)?;
    let (p_mid, p_half) = (0.5 * (hi + lo), 0.5 * (hi - lo));
    let dim = cat.dim();
    let rates = |d: &Drive, t: f64| d.sheave_rates(k, t);
    for (nt, np) in NODES {
        let (ut, up) = (drifting::chebyshev_nodes(nt), drifting::chebyshev_nodes(np));
        // Coefficients in the payload at each time node …
        let by_time: Vec<(Series, Vec<Series>)> = ut
            .iter()
            .map(|&x| {
                let t = t_mid + t_half * x;
                let values: Vec<Exponentials> = up
                    .iter()
                    .map(|&y| {
                        let d = drive_at(p_mid + p_half * y);
                        let matrix = |t: f64| {
                            let (thd, thdd) = rates(&d, t);
                            drifting::augmented(cat, &d.op_without_end(k, t).0, &ms, thd, thdd)
                        };
                        Exponentials::magnus(dim, ms.len(), &matrix, t, dt)
                    })
                    .collect();
                let phi =
                    drifting::chebyshev_coefficients(&up, &values.iter().map(|v| v.phi.as_slice()).collect::<Vec<_>>());
                let forced = (0..ms.len())
                    .map(|o| {
                        drifting::chebyshev_coefficients(
                            &up,
                            &values.iter().map(|v| v.forced[o].as_slice()).collect::<Vec<_>>(),
                        )
                    })
                    .collect();
                (phi, forced)
            })
            .collect();
        // … then in time: c[k][l].
        let in_time = |pick: &dyn Fn(usize) -> Vec<Vec<f64>>| -> Vec<Vec<Vec<f64>>> {
            let per_node: Vec<Vec<Vec<f64>>> = (0..nt).map(pick).collect();
            let by_load: Vec<Vec<Vec<f64>>> = (0..np)
                .map(|l| {
                    drifting::chebyshev_coefficients(&ut, &per_node.iter().map(|v| v[l].as_slice()).collect::<Vec<_>>())
                })
                .collect();
            (0..nt)
                .map(|kt| (0..np).map(|l| by_load[l][kt].clone()).collect())
                .collect()
        };
        let phi = in_time(&|i| by_time[i].0.clone());
        let forced: Vec<Vec<Vec<Vec<f64>>>> = (0..ms.len()).map(|o| in_time(&|i| by_time[i].1[o].clone())).collect();
        let Some(phi) = truncate(phi, dim, dim) else {
            continue;
        };
        let Some(forced) = forced
            .into_iter()
            .map(|f| truncate(f, dim, 2))
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        return Some(Family {
            dim,
            ms,
            stage: (t1, t2),
            intervals,
            dt,
            payload: (p_mid, p_half),
            phi,
            forced,
        });
    }
    None
}

/// The coefficients c[k][l] (rows of dim × cols matrices) cut to the terms
/// that are not negligible against c[0][0] (below [`drifting::TOL`] of each
/// row), in each direction; None unless the last two terms in each
/// direction are negligible (the series has converged).
fn truncate(c: Vec<Vec<Vec<f64>>>, dim: usize, cols: usize) -> Option<Vec<Vec<Vec<f64>>>> {
    let (nt, np) = (c.len(), c[0].len());
    let scale = drifting::row_scale(&c[0][0], dim, cols);
    let small = |k: usize, l: usize| drifting::small_against(&c[k][l], &scale, dim, cols);
    let converged =
        (0..np).all(|l| small(nt - 1, l) && small(nt - 2, l)) && (0..nt).all(|k| small(k, np - 1) && small(k, np - 2));
    if !converged {
        return None;
    }
    let kt = (0..nt).rev().find(|&k| (0..np).any(|l| !small(k, l))).unwrap_or(0) + 1;
    let kp = (0..np).rev().find(|&l| (0..nt).any(|k| !small(k, l))).unwrap_or(0) + 1;
    Some(
        c.into_iter()
            .take(kt)
            .map(|row| row.into_iter().take(kp).collect())
            .collect(),
    )
}
