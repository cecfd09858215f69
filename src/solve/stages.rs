//! The propagated stages of the friction-hoist catenary: the exact
//! steady stages, constant speed or standing (docs/model.md eqs. (33), (33c)), and the Magnus
//! accelerating and decelerating stages (eqs. (33e), (33f)) of a [`Drive`].

use super::family::{self, FamilyCache};
use super::lti::ConstantStage;
use crate::model::catenary::Catenary;
use crate::model::drive::Drive;
use crate::model::excitation::Excitation;

/// Largest relative change of T_c over the constant-speed stage that is
/// propagated interval by interval (eq. (33c), see [`constant_stage_of`]);
/// beyond it the stage is time-stepped.
pub const MAX_DRIFT: f64 = 0.1;

/// The exact propagator of the steady stage `k` (constant speed, or
/// standing at V = 0) over [t1, t2] of `drive`,
/// when V, the sheave angle rate and A_x = 0 are constant: with a constant
/// catenary tension the stage is linear time-invariant (eq. (33)); a
/// tension that drifts with the travel (a tail off balance, by a relative
/// `r` ≤ [`MAX_DRIFT`] over the stage) is solved interval by interval at
/// each interval's midpoint tension (eq. (33c)). One block per excitation
/// of `excs` (the case's own wobble, or the forcing columns of the
/// worst-phase envelope). None: time-step the stage.
pub fn constant_stage_of(
    drive: &Drive,
    cat: &Catenary,
    excs: &[Excitation],
    k: usize,
    (t1, t2): (f64, f64),
    dt_max: f64,
) -> Option<ConstantStage> {
    let (a, b) = (drive.op(k, t1), drive.op(k, t2));
    if a.ax != 0.0 || (a.v - b.v).abs() > 1e-12 * a.v.abs().max(1.0) {
        return None;
    }
    let excitation = drive.excitation();
    let omega = excitation.angle(t1, &drive.kinematics(k, t1)).1;
    let omega2 = excitation.angle(t2, &drive.kinematics(k, t2)).1;
    if (omega - omega2).abs() > 1e-12 * omega.abs().max(1.0) {
        return None;
    }
    let drift = (a.c2 - b.c2).abs() / a.c2;
    if drift > MAX_DRIFT {
        return None;
    }
    let mid = drive.op(k, 0.5 * (t1 + t2));
    if drift <= 1e-12 {
        ConstantStage::blocks(cat, &mid, excs, omega, t1, t2, dt_max)
    } else {
        ConstantStage::drifting(
            cat,
            &mid,
            |t| drive.op(k, t).c2,
            drive.c2_rate_at(k, t1),
            excs,
            omega,
            (t1, t2),
            dt_max,
        )
    }
}

/// The propagator of the accelerating or decelerating stage `k` of `drive`
/// over [t1, t2] (eq. (33e)) for one block per excitation of `excs`: from
/// the series `families` shares among the loads of a band case when it
/// serves this drive (eq. (33f)), else built for this load alone; None
/// when its propagators cannot be interpolated.
pub fn varying_stage_of(
    drive: &Drive,
    families: Option<&FamilyCache>,
    cat: &Catenary,
    excs: &[Excitation],
    k: usize,
    (t1, t2): (f64, f64),
    dt_max: f64,
) -> Option<ConstantStage> {
    if let Some(stage) = families.and_then(|f| family::stage(f, drive, cat, excs, k, (t1, t2), dt_max)) {
        return Some(stage);
    }
    ConstantStage::varying(
        cat,
        excs,
        (t1, t2),
        dt_max,
        |t| drive.op_without_end(k, t).0,
        |t| drive.sheave_rates(k, t),
    )
}
