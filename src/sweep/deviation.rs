//! Rope-to-rope tension deviation (docs/model.md eqs. (53)–(54b)).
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
//! the nominal sweep itself); the study validation refuses a deviation whose
//! bound exceeds half the load step. Equivalent payloads below zero are
//! model inputs, not loads of the hoist: they are simulated but not reported
//! as rows of their own.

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

/// Eq. (54): the payload [kg] at which the mean rope carries what a rope
/// with tension factor `f` carries at payload `load` [kg].
pub fn equivalent_load(study: &Study, load: f64, f: f64) -> f64 {
    let mc = carried_mass(study);
    f * (mc + load) - mc
}

/// The tension factor of a rope at payload `load` whose equivalent
/// payload is `equivalent` [kg] (eq. (54) solved for f).
pub fn factor_of(study: &Study, load: f64, equivalent: f64) -> f64 {
    let mc = carried_mass(study);
    (mc + equivalent) / (mc + load)
}

/// The window of equivalent payloads [kg] of the ropes at payload `load`.
pub fn window(study: &Study, load: f64) -> (f64, f64) {
    let d = study.rope_tension_deviation;
    (
        equivalent_load(study, load, 1.0 - d),
        equivalent_load(study, load, 1.0 + d),
    )
}

/// The payloads [kg] the sweep simulates: its own grid and, with a
/// deviation, the same grid continued below and above until it covers the
/// windows of the first and last loads.
pub fn simulated_loads(study: &Study) -> Vec<f64> {
    let loads = &study.sweep.loads;
    if study.rope_tension_deviation == 0.0 || loads.is_empty() {
        return loads.clone();
    }
    let (first, last) = (loads[0], loads[loads.len() - 1]);
    let (lo, _) = window(study, first);
    let (_, hi) = window(study, last);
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

/// The rows of the sweep's own loads with, after each load's rows, its
/// worst-rope rows: for every label (random-phase samples aside) and
/// amplitude, the largest amplitude among the rows of that label and
/// amplitude whose payload lies in the load's window, with the tension
/// factor that reaches it. A failed case inside the window fails the
/// worst-rope row. Without a deviation the rows are returned as they are.
pub fn fold(study: &Study, rows: Vec<LoadRow>) -> Vec<LoadRow> {
    if study.rope_tension_deviation == 0.0 {
        return rows;
    }
    let own = &study.sweep.loads;
    let tiny = 1e-9 * (1.0 + own.iter().fold(0.0f64, |a, l| a.max(l.abs())));
    let is_own = |l: f64| own.iter().any(|&x| (x - l).abs() <= tiny);
    // Rows of each (label, amplitude) in load order (the grid order), so a
    // window is a binary search rather than a scan of every row.
    let mut series: std::collections::HashMap<(&str, u64), Vec<&LoadRow>> = Default::default();
    for r in &rows {
        series
            .entry((r.order.as_str(), r.amplitude_mm.to_bits()))
            .or_default()
            .push(r);
    }
    let mut out = Vec::with_capacity(rows.len() * 2);
    let mut i = 0;
    while i < rows.len() {
        let load = rows[i].load_kg;
        let j = i + rows[i..].iter().take_while(|r| r.load_kg == load).count();
        if is_own(load) {
            out.extend_from_slice(&rows[i..j]);
            let (lo, hi) = window(study, load);
            for r in rows[i..j].iter().filter(|r| !r.order.contains('#')) {
                let same = &series[&(r.order.as_str(), r.amplitude_mm.to_bits())];
                let from = same.partition_point(|q| q.load_kg < lo - tiny);
                let to = same.partition_point(|q| q.load_kg <= hi + tiny);
                out.push(worst_of(study, r, same[from..to].iter().copied(), load));
            }
        }
        i = j;
    }
    out
}

/// The worst-rope row of `nominal` over the rows of its window.
fn worst_of<'a>(study: &Study, nominal: &LoadRow, inside: impl Iterator<Item = &'a LoadRow>, load: f64) -> LoadRow {
    let mut best: Option<&LoadRow> = None;
    let mut failed: Option<&LoadRow> = None;
    for q in inside {
        match q.max_abs_midspan_mm {
            Some(v) if best.is_none_or(|b| v > b.max_abs_midspan_mm.unwrap_or(f64::MIN)) => best = Some(q),
            Some(_) => {}
            None => failed = failed.or(Some(q)),
        }
    }
    let mut r = nominal.clone();
    r.order = format!("{}{ROPE}", nominal.order);
    match (failed, best) {
        (Some(q), _) => {
            r.max_abs_midspan_mm = None;
            r.time_of_max_s = None;
            r.status = format!(
                "failed at the equivalent payload {} kg (tension factor {:.4}): {}",
                crate::output::num(q.load_kg),
                factor_of(study, load, q.load_kg),
                q.status
            );
            r.tension_factor = Some(factor_of(study, load, q.load_kg));
        }
        (None, Some(q)) => {
            r = LoadRow {
                load_kg: load,
                order: r.order,
                amplitude_mm: nominal.amplitude_mm,
                tension_factor: Some(factor_of(study, load, q.load_kg)),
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
