//! Rope-to-rope tension deviation (docs/model.md eqs. (53)–(54d)).
//!
//! The head ropes of a multirope friction hoist never share the load
//! exactly: rope i carries f_i × the mean tension with f_i ∈ [1 − d, 1 + d].
//! The mean rope's catenary tension is (M_c + M_l + W(s))·g'/n_h, with W(s)
//! the hanging rope mass of all head and tail ropes after travel s (0 under
//! the `conveyance_and_payload` law, eq. (8b)) and g' = g + a_c (g under the
//! static law). W is linear in s; with W_m its value at mid-travel, a rope
//! with factor f at payload M_l carries what the mean rope carries at the
//! *equivalent payload*
//!
//!   M_l' = f (M_c + M_l + W_m) − M_c − W_m,                        (54)
//!
//! exactly at mid-travel, and elsewhere within the mass
//! |f − 1|·|W(s) − W_m| ≤ d·|n_t ρ_t − n_h ρ|·s_travel/2 (eq. (54b)): zero
//! under (8b) and for a balanced tail rope, 0.47 kg for the bundled P16
//! hoist at ±10 %. The catenary model depends on the payload through that
//! tension only, so the worst rope at M_l is the largest response over the
//! equivalent payloads of its window: the sweep runs its own load grid
//! extended on the same step to cover the windows of its first and last
//! loads, and takes a sliding maximum. The answer is exact on the load grid
//! up to that mass (a peak narrower than the load step can be missed, as by
//! the nominal sweep itself).
//!
//! When that mass exceeds half the load step (a tail rope far from balance),
//! the factor range is cut into K cells (eq. (54d)): the ropes of cell k,
//! f ∈ [f_k⁻, f_k⁺], are simulated with their tension scaled by the cell's
//! middle f_k (eq. (53)) at the equivalent payloads
//!
//!   M_l' = (f/f_k)(M_c + M_l + W_m) − M_c − W_m,
//!
//! which miss the rope's tension by at most |f − f_k|·|W(s) − W_m|, the
//! mass of eq. (54b) over K, or that over f_k of the cell's payload. K is the
//! smallest odd count that brings the lowest cell's within half the load
//! step (odd, so that the middle cell is the mean rope,
//! f_k = 1, whose own loads give the nominal rows); each cell has its own
//! extended grid and the worst rope is the largest over every cell's window.
//!
//! Measured factors instead of a band (`hoist.rope_tension_factors`, eq.
//! (54e)): each distinct factor f_i is a cell of its own that holds that
//! factor alone, simulated with the tension scaled by f_i at the sweep's own
//! loads (its window is the load itself: no equivalent payload, no miss);
//! the mean rope's cell is kept too, for the nominal rows, so the worst rope
//! is the largest over the measured ropes and the mean rope.
//!
//! Equivalent payloads below zero, and every payload of a cell other than
//! the middle one, are model inputs, not loads of the hoist: they are
//! simulated but not reported as rows of their own.

use super::Study;
use crate::error::Result;
use crate::model::tension::TensionLaw;

/// The mass [kg] that scales with a rope's tension factor besides the
/// payload: the conveyance M_c plus, under the laws that count the rope's
/// weight, the hanging rope mass W_m of all head and tail ropes at
/// mid-travel (eq. (54)).
pub fn carried_mass(study: &Study) -> f64 {
    let r = &study.ropes;
    let rope = match study.tension_law {
        TensionLaw::ConveyanceAndPayload => 0.0,
        TensionLaw::TopOfVerticalRope | TensionLaw::Static => {
            let mid = 0.5 * study.profile.travel();
            f64::from(r.head_ropes)
                * (r.tail_density_per_head_rope() * r.tail_length(mid) + r.rho * r.vertical_length(mid))
        }
    };
    r.conveyance_mass + rope
}

/// Eq. (54b): the largest mass [kg] by which the equivalent payload's
/// tension misses the worst rope's over the cycle, d·|n_t ρ_t − n_h ρ|·s/2
/// (0 under the `conveyance_and_payload` law).
pub fn mismatch_mass(study: &Study) -> f64 {
    let r = &study.ropes;
    match study.tension_law {
        TensionLaw::ConveyanceAndPayload => 0.0,
        TensionLaw::TopOfVerticalRope | TensionLaw::Static => {
            let heads = f64::from(r.head_ropes);
            study.rope_tension_deviation
                * (heads * (r.tail_density_per_head_rope() - r.rho)).abs()
                * 0.5
                * study.profile.travel()
        }
    }
}

/// The most cells of eq. (54d) a study may need (each costs a sweep).
pub const MAX_CELLS: usize = 15;

/// One cell of the tension factors (eq. (54d)): the ropes with a factor in
/// [`lo`, `hi`] are simulated with the tension scaled by `factor`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The cell's middle f_k, the simulated rope's tension factor.
    pub factor: f64,
    /// The factors f_k⁻ ≤ f ≤ f_k⁺ of the ropes it stands for.
    pub lo: f64,
    /// The upper factor f_k⁺ of that range.
    pub hi: f64,
}

/// The number of cells K of eq. (54d): 1 when the mass ΔM of eq. (54b) is
/// within half the load step h (or the grid has no step), else the smallest
/// odd K whose lowest cell (factor f₀ = 1 − d + d/K) misses by at most h/2
/// of its own payload, ΔM/(K f₀) ≤ h/2, i.e. K ≥ (2ΔM/h − d)/(1 − d).
pub fn cell_count(study: &Study) -> usize {
    if !study.rope_tension_factors.is_empty() {
        return measured_cells(study).len();
    }
    let Some(step) = crate::grid::step(&study.sweep.loads).map(f64::abs) else {
        return 1;
    };
    let miss = mismatch_mass(study);
    let d = study.rope_tension_deviation;
    if d == 0.0 || miss <= 0.5 * step {
        return 1;
    }
    let k = ((2.0 * miss / step - d) / (1.0 - d)).ceil().max(1.0) as usize;
    k + 1 - k % 2
}

/// The cells of the factor range [1 − d, 1 + d], in ascending factor;
/// one cell, the mean rope's, without a deviation.
pub fn cells(study: &Study) -> Vec<Cell> {
    if !study.rope_tension_factors.is_empty() {
        return measured_cells(study);
    }
    let d = study.rope_tension_deviation;
    let k = cell_count(study);
    if k == 1 {
        return vec![Cell {
            factor: 1.0,
            lo: 1.0 - d,
            hi: 1.0 + d,
        }];
    }
    let width = 2.0 * d / k as f64;
    // The same expression for a cell's upper and the next one's lower edge,
    // so the cells tile the range to the bit.
    let edge = |i: usize| if i == k { 1.0 + d } else { 1.0 - d + i as f64 * width };
    (0..k)
        .map(|i| {
            // The middle cell is the mean rope exactly.
            let factor = if 2 * i + 1 == k {
                1.0
            } else {
                1.0 - d + (i as f64 + 0.5) * width
            };
            Cell {
                factor,
                lo: edge(i),
                hi: edge(i + 1),
            }
        })
        .collect()
}

/// Eq. (54e): one cell per distinct measured factor, holding that factor
/// alone, and the mean rope's, in ascending factor.
fn measured_cells(study: &Study) -> Vec<Cell> {
    let mut f: Vec<f64> = study.rope_tension_factors.clone();
    f.push(1.0);
    f.sort_by(f64::total_cmp);
    f.dedup();
    f.into_iter()
        .map(|factor| Cell {
            factor,
            lo: factor,
            hi: factor,
        })
        .collect()
}

/// Does the load sweep judge a worst rope (a deviation band, eq. (53), or
/// measured factors, eq. (54e))?
pub fn judges_ropes(study: &Study) -> bool {
    study.rope_tension_deviation > 0.0 || !study.rope_tension_factors.is_empty()
}

/// The heaviest rope's share of the mean tension: 1 + d, the largest
/// measured factor, or 1 when the ropes share the load equally.
pub fn heaviest_factor(study: &Study) -> f64 {
    study
        .rope_tension_factors
        .iter()
        .copied()
        .fold(1.0 + study.rope_tension_deviation, f64::max)
}

/// The worst rope, for labels: "worst rope within ±10 % tension" or
/// "worst of 4 measured ropes (factors 0.97–1.04) and the mean rope"
/// (empty without either).
pub fn worst_rope_label(study: &Study) -> String {
    let f = &study.rope_tension_factors;
    if !f.is_empty() {
        let lo = f.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = f.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let range = if lo == hi {
            format!("factor {}", crate::output::num(lo))
        } else {
            format!("factors {}–{}", crate::output::num(lo), crate::output::num(hi))
        };
        return format!("worst of {} measured ropes ({range}) and the mean rope", f.len());
    }
    if study.rope_tension_deviation > 0.0 {
        return format!(
            "worst rope within ±{} % tension",
            crate::output::num(study.rope_tension_deviation * 100.0)
        );
    }
    String::new()
}

/// The study of a cell's simulations: the rope's tension scaled by its
/// factor (eq. (53)); the study itself for the mean rope. An error if the
/// scaled rope fails the study's checks (e.g. goes slack).
pub fn rope_study(study: &Study, factor: f64) -> Result<std::borrow::Cow<'_, Study>> {
    if factor == 1.0 {
        return Ok(std::borrow::Cow::Borrowed(study));
    }
    study
        .derived([super::Revision::RopeTensionFactor(factor)])
        .map(std::borrow::Cow::Owned)
}

/// Eq. (54): the payload [kg] at which the mean rope carries what a rope
/// with tension factor `f` carries at payload `load` [kg].
pub fn equivalent_load(study: &Study, load: f64, f: f64) -> f64 {
    cell_equivalent_load(study, 1.0, load, f)
}

/// Eq. (54d): the payload [kg] at which the rope of factor `cell_factor`
/// carries (at mid-travel) what a rope of factor `f` carries at `load` [kg].
pub fn cell_equivalent_load(study: &Study, cell_factor: f64, load: f64, f: f64) -> f64 {
    let mc = carried_mass(study);
    // f/1 is f exactly: the mean rope's cell is eq. (54) to the bit.
    (f / cell_factor) * (mc + load) - mc
}

/// The tension factor of a rope at payload `load` whose equivalent
/// payload is `equivalent` [kg] (eq. (54) solved for f).
pub fn factor_of(study: &Study, load: f64, equivalent: f64) -> f64 {
    cell_factor_of(study, 1.0, load, equivalent)
}

/// The same in the cell of factor `cell_factor` (eq. (54d) solved for f).
pub fn cell_factor_of(study: &Study, cell_factor: f64, load: f64, equivalent: f64) -> f64 {
    let mc = carried_mass(study);
    let f = (mc + equivalent) / (mc + load);
    if cell_factor == 1.0 { f } else { cell_factor * f }
}

/// The window of equivalent payloads [kg] of the ropes at payload `load`.
pub fn window(study: &Study, load: f64) -> (f64, f64) {
    let d = study.rope_tension_deviation;
    cell_window(
        study,
        &Cell {
            factor: 1.0,
            lo: 1.0 - d,
            hi: 1.0 + d,
        },
        load,
    )
}

/// The window [kg] of the ropes of `cell` at payload `load`.
pub fn cell_window(study: &Study, cell: &Cell, load: f64) -> (f64, f64) {
    (
        cell_equivalent_load(study, cell.factor, load, cell.lo),
        cell_equivalent_load(study, cell.factor, load, cell.hi),
    )
}

/// The range of `rows` (sorted by their `load` [kg]) that judges the window
/// `(lo, hi)` [kg] of a cell: every row inside it and, at an edge that is
/// an edge of the whole band (`outer`: the lowest cell's lower, the highest
/// cell's upper) where no row lies on it (within `tiny`), the nearest row
/// beyond. The band is rounded outward to the grid, so its edges are
/// always bracketed: the worst rope is judged at least up to the factors
/// 1 ± d, and may name a rope up to one load step beyond them
/// (conservative; docs/model.md eq. (54d)). Between two cells the
/// neighbour's rows take over, on the grid's resolution.
pub fn window_rows<T>(
    rows: &[T],
    load: impl Fn(&T) -> f64,
    (lo, hi): (f64, f64),
    outer: (bool, bool),
    tiny: f64,
) -> std::ops::Range<usize> {
    let mut from = rows.partition_point(|r| load(r) < lo - tiny);
    if outer.0 && from > 0 && rows.get(from).is_none_or(|r| load(r) > lo + tiny) {
        from -= 1;
    }
    let mut to = rows.partition_point(|r| load(r) <= hi + tiny);
    if outer.1 && to < rows.len() && (to == 0 || load(&rows[to - 1]) < hi - tiny) {
        to += 1;
    }
    from..to
}

/// The payloads [kg] the sweep simulates for the mean rope: its own grid
/// and, with a deviation, the same grid continued below and above until it
/// covers the windows of the first and last loads (of the middle cell when
/// there are several).
pub fn simulated_loads(study: &Study) -> Vec<f64> {
    let cells = cells(study);
    let mean = cells.iter().find(|c| c.factor == 1.0).unwrap_or(&cells[0]);
    cell_loads(study, mean)
}

/// Every cell with the payloads [kg] it simulates, in ascending factor.
pub fn simulated(study: &Study) -> Vec<(Cell, Vec<f64>)> {
    cells(study).into_iter().map(|c| (c, cell_loads(study, &c))).collect()
}

/// The payloads [kg] simulated for `cell`: the sweep's grid continued on
/// its step until it covers the cell's windows of the first and last loads,
/// up to the first grid load at or beyond each window's edge (the grid
/// alone without a deviation; see [`window_rows`]). Every cell's windows
/// span the sweep's own loads (f_k⁻ < f_k < f_k⁺), so these are always
/// among them.
pub fn cell_loads(study: &Study, cell: &Cell) -> Vec<f64> {
    let loads = &study.sweep.loads;
    if study.rope_tension_deviation == 0.0 || !study.rope_tension_factors.is_empty() || loads.is_empty() {
        // Measured factors: each cell at the sweep's own loads.
        return loads.clone();
    }
    let (first, last) = (loads[0], loads[loads.len() - 1]);
    let (lo, _) = cell_window(study, cell, first);
    let (_, hi) = cell_window(study, cell, last);
    let step = match loads.len() {
        1 => (hi - lo) / 20.0,
        _ => loads[1] - loads[0],
    };
    let tiny = 1e-9 * step;
    // Each continues while the load before it is still inside the window:
    // the last one taken is at or beyond the window's edge.
    let below = (1..)
        .take_while(|&k| first - (k - 1) as f64 * step > lo + tiny)
        .map(|k| first - k as f64 * step)
        .collect::<Vec<_>>();
    let above = (1..)
        .take_while(|&k| last + (k - 1) as f64 * step < hi - tiny)
        .map(|k| last + k as f64 * step);
    below
        .into_iter()
        .rev()
        .chain(loads.iter().copied())
        .chain(above)
        .collect()
}
