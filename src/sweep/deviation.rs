//! The worst-rope rows of the load sweep (docs/model.md eqs. (53)–(54e)):
//! the fold of each load's rows over the windows of every cell of the
//! tension factors. The cells, windows and equivalent payloads are study
//! data, in `crate::study::deviation`.

use super::row::LoadRow;
use crate::study::Study;
use crate::study::deviation::{Cell, cell_factor_of, cell_window, cells, judges_ropes, window_rows};

/// Suffix of the worst-rope rows' `order` label, e.g. `worst/rope`.
pub const ROPE: &str = "/rope";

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
                let last = cells.len() - 1;
                let inside = cells.iter().enumerate().flat_map(|(k, c)| {
                    // A measured factor's cell is one rope at its own load.
                    let band = c.lo < c.hi;
                    let outer = (band && k == 0, band && k == last);
                    let (lo, hi) = cell_window(study, c, load);
                    let same = series
                        .get(&(r.order.as_str(), r.amplitude_mm.to_bits(), c.factor.to_bits()))
                        .map_or(&[][..], |v| &v[..]);
                    same[window_rows(same, |q| q.load_kg, (lo, hi), outer, tiny)]
                        .iter()
                        .map(move |&q| (c, q))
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
    use crate::study::deviation::*;

    fn study(d: f64) -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml");
        let mut s = crate::study::load(&path).unwrap();
        s.data_mut().rope_tension_deviation = d;
        s.data_mut().sweep.loads = crate::grid::uniform(0.0, 10_000.0, 1000.0);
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

    /// The extension continues the grid on its step and covers both windows,
    /// up to the first grid load at or beyond each edge.
    #[test]
    fn simulated_loads_cover_the_windows_on_the_grid() {
        let s = study(0.1);
        let loads = simulated_loads(&s);
        let (lo, _) = window(&s, 0.0);
        let (_, hi) = window(&s, 10_000.0);
        assert!(loads[0] <= lo && loads[0] + 1000.0 > lo, "{} vs {lo}", loads[0]);
        let top = *loads.last().unwrap();
        assert!(top >= hi && top - 1000.0 < hi, "{top} vs {hi}");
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
    /// load whose window, rounded outward to the 1000 kg grid, holds
    /// 6000 kg reports it, with the factor (M_c + 6000)/(M_c + L); the
    /// others report their window's largest.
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
            let (lo, hi) = outward(window(&s, l), 1000.0);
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
        s.data_mut().rope_tension_deviation = 0.1;
        s.data_mut().ropes.rho_tail = 12.0;
        s.data_mut().sweep.loads = crate::grid::uniform(0.0, 5000.0, 250.0);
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
        fine.data_mut().sweep.loads = crate::grid::uniform(0.0, 5000.0, 100.0);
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
        s.data_mut().ropes.rho_tail = 10.27;
        assert_eq!(cells_of(&s), 1);
        s.data_mut().ropes.rho_tail = 12.0;
        s.data_mut().rope_tension_deviation = 0.0;
        assert_eq!(cells_of(&s), 1);
    }

    fn cells_of(s: &Study) -> usize {
        cells(s).len()
    }

    /// The window `(lo, hi)` [kg] rounded outward to a grid of `step` [kg]
    /// through 0.
    fn outward((lo, hi): (f64, f64), step: f64) -> (f64, f64) {
        ((lo / step + 1e-9).floor() * step, (hi / step - 1e-9).ceil() * step)
    }

    /// A peak placed in the lowest cell: the worst-rope row of every load
    /// whose lowest-cell window (its lower edge, the band's, rounded outward
    /// to the 250 kg grid) holds it reports it, with the factor
    /// f_k (M_c + W_m + M')/(M_c + W_m + L) (at most one load step below the
    /// band); the cells' own rows are not reported.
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
            // The lowest cell's lower edge is the band's: rounded outward.
            let (lo, hi) = cell_window(&s, &low, l);
            let (lo, _) = outward((lo, hi), 250.0);
            if (lo..=hi).contains(&peak) {
                assert_eq!(rope.max_abs_midspan_mm, Some(100.0), "{l} kg");
                let f = rope.tension_factor.unwrap();
                assert!((f - low.factor * (carried + peak) / (carried + l)).abs() < 1e-12);
                let step = low.factor * 250.0 / (carried + l);
                assert!((low.lo - step..=low.hi + step).contains(&f), "{l} kg: {f}");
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
