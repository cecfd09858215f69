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

use super::load::LoadRow;
use crate::model::tension::TensionLaw;
use crate::study::Study;

/// Suffix of the worst-rope rows' `order` label, e.g. `worst/rope`.
pub const ROPE: &str = "/rope";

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
/// factor (eq. (53)); the study itself for the mean rope.
pub fn rope_study(study: &Study, factor: f64) -> std::borrow::Cow<'_, Study> {
    if factor == 1.0 {
        return std::borrow::Cow::Borrowed(study);
    }
    let mut s = study.clone();
    s.ropes.tension_factor = factor;
    std::borrow::Cow::Owned(s)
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
/// its step until it covers the cell's windows of the first and last loads
/// (the grid alone without a deviation). Every cell's windows span the
/// sweep's own loads (f_k⁻ < f_k < f_k⁺), so these are always among them.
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
    let below = (1..)
        .map(|k| first - k as f64 * step)
        .take_while(|&l| l >= lo - tiny)
        .collect::<Vec<_>>();
    let above = (1..).map(|k| last + k as f64 * step).take_while(|&l| l <= hi + tiny);
    below
        .into_iter()
        .rev()
        .chain(loads.iter().copied())
        .chain(above)
        .collect()
}

/// Is `row` one of the worst-rope rows?
pub fn is_rope(row: &LoadRow) -> bool {
    row.order.ends_with(ROPE)
}

/// The cell factor of a simulated (not worst-rope) row: its
/// `tension_factor`, 1 for the mean rope's rows.
pub fn cell_of(row: &LoadRow) -> f64 {
    row.tension_factor.unwrap_or(1.0)
}

/// The rows of the sweep's own loads with, after each load's rows, its
/// worst-rope rows: for every label (random-phase samples aside) and
/// amplitude, the largest amplitude among the rows of that label and
/// amplitude whose payload lies in the load's window of their cell, over
/// every cell, with the tension factor that reaches it. A failed case inside
/// a window fails the worst-rope row. Without a deviation the rows are
/// returned as they are.
pub fn fold(study: &Study, rows: Vec<LoadRow>) -> Vec<LoadRow> {
    if !judges_ropes(study) {
        return rows;
    }
    let cells = cells(study);
    let own = &study.sweep.loads;
    let tiny = 1e-9 * (1.0 + own.iter().fold(0.0f64, |a, l| a.max(l.abs())));
    let is_own = |l: f64| own.iter().any(|&x| (x - l).abs() <= tiny);
    // Rows of each (label, amplitude, cell) in load order (the grid order),
    // so a window is a binary search rather than a scan of every row.
    type Key<'a> = (&'a str, u64, u64);
    let mut series: std::collections::HashMap<Key, Vec<&LoadRow>> = Default::default();
    for r in &rows {
        series
            .entry((r.order.as_str(), r.amplitude_mm.to_bits(), cell_of(r).to_bits()))
            .or_default()
            .push(r);
    }
    let mut out = Vec::with_capacity(rows.len() * 2);
    let mut i = 0;
    while i < rows.len() {
        let load = rows[i].load_kg;
        let j = i + rows[i..].iter().take_while(|r| r.load_kg == load).count();
        let mean: Vec<&LoadRow> = rows[i..j].iter().filter(|r| cell_of(r) == 1.0).collect();
        if is_own(load) && !mean.is_empty() {
            out.extend(mean.iter().map(|&r| r.clone()));
            for &r in mean.iter().filter(|r| !r.order.contains('#')) {
                let inside = cells.iter().flat_map(|c| {
                    let (lo, hi) = cell_window(study, c, load);
                    let same = series
                        .get(&(r.order.as_str(), r.amplitude_mm.to_bits(), c.factor.to_bits()))
                        .map_or(&[][..], |v| &v[..]);
                    let from = same.partition_point(|q| q.load_kg < lo - tiny);
                    let to = same.partition_point(|q| q.load_kg <= hi + tiny);
                    same[from..to].iter().map(move |&q| (c, q))
                });
                out.push(worst_of(study, r, inside, load));
            }
        }
        i = j;
    }
    out
}

/// The worst-rope row of `nominal` over the rows of its windows, each with
/// its cell.
fn worst_of<'a>(
    study: &Study,
    nominal: &LoadRow,
    inside: impl Iterator<Item = (&'a Cell, &'a LoadRow)>,
    load: f64,
) -> LoadRow {
    let mut best: Option<(&Cell, &LoadRow)> = None;
    let mut failed: Option<(&Cell, &LoadRow)> = None;
    // A measured factor's cell holds that factor alone (eq. (54e)).
    let factor = |c: &Cell, q: &LoadRow| {
        if c.lo == c.hi {
            c.factor
        } else {
            cell_factor_of(study, c.factor, load, q.load_kg)
        }
    };
    for (c, q) in inside {
        match q.max_abs_midspan_mm {
            Some(v) if best.is_none_or(|(_, b)| v > b.max_abs_midspan_mm.unwrap_or(f64::MIN)) => best = Some((c, q)),
            Some(_) => {}
            None => failed = failed.or(Some((c, q))),
        }
    }
    let mut r = nominal.clone();
    r.order = format!("{}{ROPE}", nominal.order);
    match (failed, best) {
        (Some((c, q)), _) => {
            let f = factor(c, q);
            r.max_abs_midspan_mm = None;
            r.time_of_max_s = None;
            r.status = if c.lo == c.hi {
                format!("failed for the rope of measured tension factor {f}: {}", q.status)
            } else {
                format!(
                    "failed at the equivalent payload {} kg (tension factor {f:.4}): {}",
                    crate::output::num(q.load_kg),
                    q.status
                )
            };
            r.tension_factor = Some(f);
        }
        (None, Some((c, q))) => {
            r = LoadRow {
                load_kg: load,
                order: r.order,
                amplitude_mm: nominal.amplitude_mm,
                tension_factor: Some(factor(c, q)),
                ..q.clone()
            };
        }
        (None, None) => {}
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(d: f64) -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml");
        let mut s = crate::study::load(&path).unwrap();
        s.rope_tension_deviation = d;
        s.sweep.loads = crate::grid::uniform(0.0, 10_000.0, 1000.0);
        s
    }

    /// Eq. (54) gives the rope's own tension: f × (M_c + M_l) = M_c + M_l'.
    #[test]
    fn equivalent_load_carries_the_factor() {
        let s = study(0.1);
        let mc = s.ropes.conveyance_mass;
        let l = equivalent_load(&s, 3000.0, 1.07);
        assert!(((mc + l) / (mc + 3000.0) - 1.07).abs() < 1e-12);
    }

    /// The extension continues the grid on its step and covers both windows.
    #[test]
    fn simulated_loads_cover_the_windows_on_the_grid() {
        let s = study(0.1);
        let loads = simulated_loads(&s);
        let (lo, _) = window(&s, 0.0);
        let (_, hi) = window(&s, 10_000.0);
        assert!(loads[0] >= lo && loads[0] - 1000.0 < lo, "{} vs {lo}", loads[0]);
        let top = *loads.last().unwrap();
        assert!(top <= hi && top + 1000.0 > hi, "{top} vs {hi}");
        for w in loads.windows(2) {
            assert!((w[1] - w[0] - 1000.0).abs() < 1e-9);
        }
        assert_eq!(simulated_loads(&study(0.0)), s.sweep.loads);
    }

    fn row(load: f64, order: &str, v: Option<f64>) -> LoadRow {
        LoadRow {
            load_kg: load,
            order: order.into(),
            amplitude_mm: 1.0,
            max_abs_midspan_mm: v,
            time_of_max_s: v.map(|_| load),
            f1_min_hz: None,
            f1_max_hz: None,
            max_tension_kn: None,
            status: if v.is_some() { "ok".into() } else { "failed: x".into() },
            phases_deg: String::new(),
            tension_factor: None,
        }
    }

    /// A peak placed by construction at 6000 kg: the worst-rope row of every
    /// load whose window holds 6000 kg reports it, with the factor
    /// (M_c + 6000)/(M_c + L); the others report their window's largest.
    #[test]
    fn fold_takes_the_window_maximum() {
        let s = study(0.1);
        let mc = s.ropes.conveyance_mass;
        let rows: Vec<LoadRow> = simulated_loads(&s)
            .into_iter()
            .map(|l| row(l, "2", Some(if l == 6000.0 { 100.0 } else { 1.0 + l.abs() * 1e-4 })))
            .collect();
        let out = fold(&s, rows);
        assert_eq!(out.len(), 2 * s.sweep.loads.len());
        for &l in &s.sweep.loads {
            let rope = out.iter().find(|r| r.load_kg == l && r.order == "2/rope").unwrap();
            let (lo, hi) = window(&s, l);
            if (lo..=hi).contains(&6000.0) {
                assert_eq!(rope.max_abs_midspan_mm, Some(100.0), "{l} kg");
                let f = rope.tension_factor.unwrap();
                assert!((f - (mc + 6000.0) / (mc + l)).abs() < 1e-12);
                assert_eq!(rope.time_of_max_s, Some(6000.0));
            } else {
                assert!(rope.max_abs_midspan_mm.unwrap() < 100.0, "{l} kg");
            }
        }
    }

    /// The physical P16 study with a tail rope far from balance (3 × 12
    /// kg/m against 4 × 7.706 kg/m), ±10 %, on a 250 kg grid.
    fn unbalanced() -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-friction-hoist.toml");
        let mut s = crate::study::load(&path).unwrap();
        s.rope_tension_deviation = 0.1;
        s.ropes.rho_tail = 12.0;
        s.sweep.loads = crate::grid::uniform(0.0, 5000.0, 250.0);
        s
    }

    /// Eq. (54d): an odd number of cells tiles [1 − d, 1 + d], the middle
    /// one is the mean rope exactly, and every rope of a cell is within half
    /// a load step of its cell's simulations; one cell when balanced.
    #[test]
    fn cells_tile_the_range_with_the_mean_rope_in_the_middle() {
        let mut s = unbalanced();
        let miss = mismatch_mass(&s);
        assert!(miss > 125.0, "{miss}");
        // Three cells at 250 kg, five at 100 kg: each tiles to the bit.
        let mut fine = s.clone();
        fine.sweep.loads = crate::grid::uniform(0.0, 5000.0, 100.0);
        for (t, k, half) in [(&s, 3, 125.0), (&fine, 5, 50.0)] {
            let cells = cells(t);
            assert_eq!(cells.len(), k);
            assert_eq!(cells[k / 2].factor, 1.0);
            assert_eq!((cells[0].lo, cells[k - 1].hi), (1.0 - 0.1, 1.0 + 0.1));
            for w in cells.windows(2) {
                assert_eq!(w[0].hi, w[1].lo);
            }
            // The lowest cell's payload miss ΔM/(K f₀) is within half the
            // step, and would not be with two cells fewer.
            let f0 = cells[0].factor;
            assert!(
                miss / (k as f64 * f0) <= half && miss / ((k - 2) as f64 * (1.0 - 0.1 + 0.1 / (k - 2) as f64)) > half
            );
        }
        let cells = cells(&s);
        for c in &cells {
            assert!(c.lo < c.factor && c.factor < c.hi, "{c:?}");
            let reach = (c.hi - c.factor).max(c.factor - c.lo);
            assert!(reach / 0.1 * miss / c.factor <= 125.0 + 1e-9, "{c:?}");
            // A rope of the cell's factor carries its tension at its own
            // payload, and the window ends carry the cell's ends.
            assert!((cell_equivalent_load(&s, c.factor, 3000.0, c.factor) - 3000.0).abs() < 1e-9);
            let (lo, hi) = cell_window(&s, c, 3000.0);
            assert!((cell_factor_of(&s, c.factor, 3000.0, lo) - c.lo).abs() < 1e-12);
            assert!((cell_factor_of(&s, c.factor, 3000.0, hi) - c.hi).abs() < 1e-12);
            // The cell's payloads cover both end windows on the grid's step.
            let loads = cell_loads(&s, c);
            assert!(loads[0] <= cell_window(&s, c, 0.0).0 + 250.0);
            assert!(*loads.last().unwrap() >= cell_window(&s, c, 5000.0).1 - 250.0);
        }
        s.ropes.rho_tail = 10.27;
        assert_eq!(cells_of(&s), 1);
        s.ropes.rho_tail = 12.0;
        s.rope_tension_deviation = 0.0;
        assert_eq!(cells_of(&s), 1);
    }

    fn cells_of(s: &Study) -> usize {
        cells(s).len()
    }

    /// A peak placed in the lowest cell: the worst-rope row of every load
    /// whose lowest-cell window holds it reports it, with the factor
    /// f_k (M_c + W_m + M')/(M_c + W_m + L); the cells' own rows are not
    /// reported.
    #[test]
    fn fold_takes_the_largest_over_every_cell() {
        let s = unbalanced();
        let cells = cells(&s);
        let low = cells[0];
        let peak = 2000.0;
        let mut rows = Vec::new();
        for c in &cells {
            for l in cell_loads(&s, c) {
                let v = if c.factor == low.factor && l == peak {
                    100.0
                } else {
                    1.0 + l.abs() * 1e-4
                };
                let mut r = row(l, "worst", Some(v));
                r.tension_factor = (c.factor != 1.0).then_some(c.factor);
                rows.push(r);
            }
        }
        // Left in the tasks' order: cell by cell, then by load within each.
        let out = fold(&s, rows);
        assert_eq!(out.len(), 2 * s.sweep.loads.len());
        let carried = carried_mass(&s);
        for &l in &s.sweep.loads {
            let rope = out.iter().find(|r| r.load_kg == l && r.order == "worst/rope").unwrap();
            let (lo, hi) = cell_window(&s, &low, l);
            if (lo..=hi).contains(&peak) {
                assert_eq!(rope.max_abs_midspan_mm, Some(100.0), "{l} kg");
                let f = rope.tension_factor.unwrap();
                assert!((f - low.factor * (carried + peak) / (carried + l)).abs() < 1e-12);
                assert!((low.lo..=low.hi).contains(&f));
            } else {
                assert!(rope.max_abs_midspan_mm.unwrap() < 100.0, "{l} kg");
            }
            let own: Vec<_> = out.iter().filter(|r| r.load_kg == l && r.order == "worst").collect();
            assert_eq!(own.len(), 1);
            assert_eq!(own[0].tension_factor, None);
        }
    }

    /// A failed equivalent case fails the worst-rope rows of its windows.
    #[test]
    fn a_failed_case_in_the_window_fails_the_rope_row() {
        let s = study(0.1);
        let rows: Vec<LoadRow> = simulated_loads(&s)
            .into_iter()
            .map(|l| row(l, "worst", if l < 0.0 { None } else { Some(1.0) }))
            .collect();
        let out = fold(&s, rows);
        let first = out
            .iter()
            .find(|r| r.load_kg == 0.0 && r.order == "worst/rope")
            .unwrap();
        assert!(first.max_abs_midspan_mm.is_none());
        assert!(first.status.contains("equivalent payload"), "{}", first.status);
        let last = out
            .iter()
            .find(|r| r.load_kg == 10_000.0 && r.order == "worst/rope")
            .unwrap();
        assert_eq!(last.max_abs_midspan_mm, Some(1.0));
    }
}
