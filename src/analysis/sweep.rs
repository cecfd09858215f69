//! The load sweep of a friction hoist with what goes with it: the resonance
//! map, the amplitude–frequency curve at the constant-speed operating point,
//! the midspan histories of the full- and no-load cases, and the verdict
//! over the operating range (docs/model.md eq. (41)).

use super::verdict::{self, Judged, Verdict};
use crate::error::Result;
use crate::model::excitation::Order;
use crate::progress::Progress;
use crate::solve::{Case, Sample, simulate_cycle};
use crate::study::{self, Study};
use crate::sweep::frequency::{self, FrequencyPoint};
use crate::sweep::journal::Journal;
use crate::sweep::load::{self, LoadRow};
use crate::sweep::resonance::{self, ResonanceMap};

/// Midspan histories of one payload, one per order (P16 Figs. 17–18).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Histories {
    /// File stem of the chart, e.g. `midspan_full_load`.
    pub stem: String,
    /// "full load" or "no load".
    pub what: String,
    /// Payload of the histories [kg]: the full payload, or the lower end of the operating range.
    pub payload_kg: f64,
    /// (label, history) per order.
    pub cases: Vec<(String, Vec<Sample>)>,
}

/// What the sweep produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SweepAnalysis {
    /// Rows in grid order (load, then order, then amplitude).
    pub rows: Vec<LoadRow>,
    /// The resonance map: catenary natural frequencies against load and speed with the order lines
    /// (docs/model.md eq. (21)).
    pub map: ResonanceMap,
    /// The amplitude–frequency curve at `frequency_load_kg`, amplitude `frequency_amplitude_mm`.
    pub frequency: Vec<FrequencyPoint>,
    /// Payload of the amplitude–frequency curve [kg] (`sweep.frequency_load_kg`).
    pub frequency_load_kg: f64,
    /// Wobble amplitude of the amplitude–frequency curve [mm] (the sweep's first amplitude).
    pub frequency_amplitude_mm: f64,
    /// Midspan histories for the charts (empty unless asked for).
    pub histories: Vec<Histories>,
    /// Wall time of the load sweep [s].
    pub wall_s: f64,
    /// Tasks taken from the journal of an earlier, interrupted run.
    pub resumed: usize,
    /// Worker threads of the pool the sweep ran on.
    pub threads: usize,
    /// The cases ran in parallel.
    pub parallel: bool,
    /// The verdict over the rows inside the operating range at amplitudes
    /// up to the study's own.
    pub verdict: Verdict,
    /// The uncertainty bands, when the study has `[uncertainty]`.
    pub uncertainty: Option<crate::sweep::uncertainty::Bands>,
    /// Wall time of the uncertainty bands [s].
    pub uncertainty_wall_s: f64,
}

/// Does a sweep row count for the verdict? Inside the operating load
/// range, at an amplitude no larger than the study's design amplitude
/// (larger sweep amplitudes are tolerance curves, shown but not judged).
pub fn judged(study: &Study, r: &LoadRow) -> bool {
    let design_mm = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max) * 1e3;
    study.in_operating_range(r.load_kg) && r.amplitude_mm <= design_mm * (1.0 + 1e-9)
}

/// A judged sweep row in words: "3000 kg, all orders at their worst
/// phases, A = 1 mm".
pub fn row_case(r: &LoadRow) -> String {
    format!(
        "{} kg, {}{}, A = {} mm",
        crate::output::num(r.load_kg),
        crate::model::excitation::order_words(&r.order),
        r.tension_factor
            .map_or(String::new(), |f| format!(" (rope tension factor {f:.4})")),
        crate::output::num(r.amplitude_mm)
    )
}

/// The governing row of a sweep: the judged row with the largest maximum,
/// i.e. the smallest margin on the governing criterion (the last of equal
/// ones, as the verdict names it). None when no judged row has a result.
pub fn governing_row<'a>(study: &Study, rows: &'a [LoadRow]) -> Option<&'a LoadRow> {
    rows.iter()
        .filter(|r| judged(study, r))
        .filter(|r| r.max_abs_midspan_mm.is_some())
        .max_by(|a, b| {
            a.max_abs_midspan_mm
                .unwrap_or(0.0)
                .total_cmp(&b.max_abs_midspan_mm.unwrap_or(0.0))
        })
}

/// What the wobble phases move over the operating range: the peak of the
/// sweep's combined case at the study's phases (row `all`) and at the
/// worst phases (row `worst`, eq. (52)), each over the judged loads at the
/// criterion's amplitude, mean rope.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhaseSwing {
    /// Peak at the study's phases [mm].
    pub study_phases_mm: f64,
    /// Its load [kg].
    pub study_phases_load_kg: f64,
    /// Peak at the worst phases [mm].
    pub worst_phases_mm: f64,
    /// Its load [kg].
    pub worst_phases_load_kg: f64,
}

/// The phases' swing of a sweep (None without both combined rows, e.g.
/// orders run alone only or the study's phases criterion without `worst`).
pub fn phase_swing(study: &Study, rows: &[LoadRow]) -> Option<PhaseSwing> {
    let amplitude_mm = super::criterion::Criterion::of(study).amplitude_mm;
    let peak = |order: &str| {
        rows.iter()
            .filter(|r| judged(study, r) && r.order == order)
            .filter(|r| (r.amplitude_mm - amplitude_mm).abs() <= 1e-9 * amplitude_mm.max(1.0))
            .filter_map(|r| r.max_abs_midspan_mm.map(|m| (m, r.load_kg)))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    };
    let ((s, sl), (w, wl)) = (peak("all")?, peak("worst")?);
    Some(PhaseSwing {
        study_phases_mm: s,
        study_phases_load_kg: sl,
        worst_phases_mm: w,
        worst_phases_load_kg: wl,
    })
}

/// The verdict of a sweep's rows.
pub fn verdict(study: &Study, rows: &[LoadRow]) -> Verdict {
    let cases: Vec<Judged> = rows
        .iter()
        .filter(|r| judged(study, r))
        .map(|r| Judged {
            case: row_case(r),
            max: match (r.max_abs_midspan_mm, r.time_of_max_s) {
                (Some(m), Some(t)) => Ok((m * 1e-3, t)),
                _ => Err(r.status.clone()),
            },
        })
        .collect();
    let mut v = verdict::amplitude(
        "sweep_amplitude",
        format!(
            "governing criterion: {}",
            super::criterion::Criterion::of(study).title()
        ),
        study.amplitude_threshold,
        &cases,
    );
    if v.status == verdict::Status::Unchecked {
        v.reason = Some(nothing_judged(study, rows));
    }
    v
}

/// Why a sweep has no row to judge, and what to add to the study.
fn nothing_judged(study: &Study, rows: &[LoadRow]) -> String {
    let mm = |m: f64| crate::output::num(crate::output::mm_of(m));
    let design = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max);
    let (lo, hi) = study.payload_range;
    if !study.sweep.amplitudes.iter().any(|&a| a <= design * (1.0 + 1e-9)) {
        format!(
            "no case to judge: every sweep amplitude (`sweep.amplitudes_mm` = [{}]) is above the study's wobble amplitude {} mm, and larger amplitudes are tolerance curves, not judged; add {} to `sweep.amplitudes_mm` (or leave the key out: it defaults to the study's amplitude)",
            study
                .sweep
                .amplitudes
                .iter()
                .map(|&a| mm(a))
                .collect::<Vec<_>>()
                .join(", "),
            mm(design),
            mm(design)
        )
    } else if !rows.iter().any(|r| study.in_operating_range(r.load_kg)) {
        format!(
            "no case to judge: no sweep load lies in the operating range {}–{} kg; set `sweep.load_from_kg` and `sweep.load_to_kg` to cover it",
            crate::output::num(lo),
            crate::output::num(hi)
        )
    } else {
        "no case to judge: the sweep has no row at the study's amplitude in the operating range".into()
    }
}

/// Run the sweep of `study` (resumable through `journal`), the map, the
/// amplitude–frequency curve and, with `histories`, the midspan histories.
pub fn run(
    study: &Study,
    journal: Option<&Journal>,
    parallel: bool,
    histories: bool,
    progress: &dyn Progress,
) -> Result<SweepAnalysis> {
    let started = std::time::Instant::now();
    let (rows, resumed) = match journal {
        Some(j) => (
            crate::sweep::journal::run_resumable(study, parallel, progress, j)?,
            load::tasks(study)
                .iter()
                .filter(|t| j.finished(&j.id(t, &study.sweep.amplitudes)).is_some())
                .count(),
        ),
        None => (load::run(study, parallel, progress), 0),
    };
    let wall_s = started.elapsed().as_secs_f64();
    let started = std::time::Instant::now();
    let uncertainty = match &study.uncertainty {
        Some(spec) => Some(crate::sweep::uncertainty::run(
            study, spec, parallel, progress, journal,
        )?),
        None => None,
    };
    let uncertainty_wall_s = started.elapsed().as_secs_f64();
    let map = resonance::map(study);
    let fl = study.sweep.frequency_load;
    let amp = study.sweep.amplitudes[0];
    let frequency = frequency::curve(
        study,
        fl,
        amp,
        &frequency::grid(study),
        frequency::cycle_window(study),
        parallel,
        progress,
    );
    let mut sets = Vec::new();
    if histories {
        for (stem, payload, what) in [
            ("midspan_full_load", study.full_payload, "full load"),
            ("midspan_no_load", study.payload_range.0, "no load"),
        ] {
            if study::check_load(study, payload).is_err() {
                continue;
            }
            let mut cases = Vec::new();
            for &m in &study.sweep.orders {
                let case = Case {
                    payload,
                    orders: vec![Order::new(m, amp)],
                };
                if let Ok(r) = simulate_cycle(study, &case, true) {
                    cases.push((
                        format!(
                            "order {m}, {} kg, A = {} mm",
                            crate::output::num(payload),
                            crate::output::num(amp * 1e3)
                        ),
                        r.history,
                    ));
                }
            }
            sets.push(Histories {
                stem: stem.into(),
                what: what.into(),
                payload_kg: payload,
                cases,
            });
        }
    }
    let verdict = verdict(study, &rows);
    Ok(SweepAnalysis {
        rows,
        map,
        frequency,
        frequency_load_kg: fl,
        frequency_amplitude_mm: amp * 1e3,
        histories: sets,
        wall_s,
        resumed,
        threads: rayon::current_num_threads(),
        parallel,
        verdict,
        uncertainty,
        uncertainty_wall_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row of `order` at `load` [kg] and amplitude `a` [mm] with maximum `m` [mm].
    fn row(load: f64, order: &str, a: f64, m: f64) -> LoadRow {
        LoadRow {
            load_kg: load,
            order: order.into(),
            amplitude_mm: a,
            max_abs_midspan_mm: Some(m),
            time_of_max_s: Some(1.0),
            f1_min_hz: None,
            f1_max_hz: None,
            max_tension_kn: None,
            status: "ok".into(),
            phases_deg: String::new(),
            tension_factor: None,
        }
    }

    /// The phases' swing takes each combined row's peak over the judged
    /// loads (0–20 000 kg) at the criterion's amplitude (1 mm): not a load
    /// outside the range, a larger tolerance-curve amplitude, an order alone
    /// or the worst rope.
    #[test]
    fn the_phase_swing_is_the_peak_of_each_combined_row_over_the_judged_rows() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let study = crate::study::load(&root.join("studies/p16-friction-hoist.toml")).unwrap();
        let rows = vec![
            row(0.0, "all", 1.0, 10.0),
            row(0.0, "worst", 1.0, 12.0),
            row(5000.0, "all", 1.0, 11.0),
            row(5000.0, "worst", 1.0, 13.0),
            row(5000.0, "worst", 2.0, 26.0),
            row(5000.0, "3", 1.0, 50.0),
            row(5000.0, &format!("worst{}", crate::sweep::deviation::ROPE), 1.0, 40.0),
            row(25000.0, "all", 1.0, 90.0),
            row(25000.0, "worst", 1.0, 95.0),
        ];
        let p = phase_swing(&study, &rows).unwrap();
        assert_eq!(
            (
                p.study_phases_mm,
                p.study_phases_load_kg,
                p.worst_phases_mm,
                p.worst_phases_load_kg
            ),
            (11.0, 5000.0, 13.0, 5000.0)
        );
        // Without the worst-phase rows there is no swing.
        assert!(phase_swing(&study, &rows[..1]).is_none());
    }
}
