//! Charts of the uncertainty bands (docs/model.md §12b): the 5–95 %
//! band and median on the load-sweep chart, the exceedance probability
//! against load, and the tornado of one-at-a-time parameter bounds.

use super::{Area, Bar, Figure, Panel, RefLine, Series};
use crate::analysis::sweep::PhaseSwing;
use crate::output::num;
use crate::study::Study;
use crate::sweep::uncertainty::Bands;

/// The load-sweep chart that carries the bands: the criterion's combined
/// case ("worst" or "all"), or the first order when orders run alone only.
pub fn band_chart(study: &Study) -> String {
    if study.sweep.combined && study.sweep.orders.len() > 1 {
        if study.phase_criterion == crate::study::PhaseCriterion::Worst {
            "worst".into()
        } else {
            "all".into()
        }
    } else {
        study.sweep.orders.first().map_or("1".into(), u32::to_string)
    }
}

/// The uncertain parameters in words, e.g. "ρ, Lc, ζ".
pub fn parameters(b: &Bands) -> String {
    b.spec
        .parameters
        .iter()
        .map(|u| u.parameter.label().rsplit(' ').next().unwrap_or_default().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Add the 5–95 % band, the median of `b` and the study's own values of
/// the band's quantity (the largest row at each band load: every order,
/// all together, worst phases, worst rope) to a load-sweep panel.
pub fn add_bands(panel: &mut Panel, b: &Bands) {
    let pts = |f: fn(&crate::sweep::uncertainty::Spread) -> f64| -> Vec<(f64, f64)> {
        b.bands
            .iter()
            .filter_map(|x| x.spread.as_ref().map(|s| (x.load_kg, f(s))))
            .collect()
    };
    panel.areas.push(Area {
        label: format!(
            "5–95 % of {} samples of {} (A = {} mm)",
            b.spec.samples,
            parameters(b),
            num(b.spec.amplitude * 1e3)
        ),
        lower: pts(|s| s.p5_mm),
        upper: pts(|s| s.p95_mm),
        color: 7,
    });
    // Under the sweep's own lines: the governing criterion's curve is
    // drawn last, on top (`figures::load_sweep`).
    panel.series.insert(
        0,
        Series {
            label: "study's values, largest row per band load".into(),
            points: b
                .bands
                .iter()
                .zip(&b.nominal.worst_mm)
                .filter_map(|(x, w)| w.map(|w| (x.load_kg, w)))
                .collect(),
            color: 5,
            dashed: false,
        },
    );
    panel.series.insert(
        1,
        Series {
            label: "median of the samples".into(),
            points: pts(|s| s.p50_mm),
            color: 7,
            dashed: true,
        },
    );
}

/// The probability that the worst-case amplitude exceeds the threshold,
/// against load.
pub fn exceedance(study: &Study, b: &Bands) -> Figure {
    let points: Vec<(f64, f64)> = b
        .bands
        .iter()
        .filter_map(|x| x.spread.as_ref().map(|s| (x.load_kg, 100.0 * s.exceedance)))
        .collect();
    Figure {
        panels: vec![Panel {
            title: format!(
                "{}: probability of exceeding {} mm ({} samples of {})",
                study.name,
                num(b.threshold_mm),
                b.spec.samples,
                parameters(b)
            ),
            x_label: "hoisting load [kg]".into(),
            y_label: "P(amplitude > threshold) [%]".into(),
            series: vec![Series {
                label: "at each band load".into(),
                points,
                color: 1,
                dashed: false,
            }],
            // The headline: the probability of exceeding anywhere in the
            // range (each sample's peak over it), above every per-load value.
            hlines: b
                .peak
                .as_ref()
                .map(|p| RefLine {
                    at: 100.0 * p.exceedance,
                    label: format!(
                        "anywhere in the operating range: {:.0} % ({} of {} samples)",
                        100.0 * p.exceedance,
                        p.exceeding(),
                        p.count
                    ),
                })
                .into_iter()
                .collect(),
            y_range: Some((-2.0, 102.0)),
            ..Default::default()
        }],
        width: 1000,
        height: 450,
    }
}

/// One bar pair per parameter: the peak over the operating range with the
/// parameter at its min (upper half) and at its max (lower half), drawn
/// from the nominal peak. A parameter whose study value lies outside its
/// sampled range gets one full-height bar to the farther of the two, in
/// its own colour (a one-sided shift, not a spread), below the others; the
/// wobble phases (`phases`, from the load sweep) get a bar from the nominal
/// peak by the swing between the study's phases and the worst. Largest
/// swing on top.
pub fn tornado(study: &Study, b: &Bands, phases: Option<&PhaseSwing>) -> Figure {
    let nominal = b.nominal.peak_mm.unwrap_or(0.0);
    // (ranked, swing, bars as (value, half, colour), name): half +1 upper,
    // −1 lower, 0 full; the unranked (one-sided) rows go below the rest.
    type Row = (bool, f64, Vec<(f64, i8, usize)>, String);
    let mut rows: Vec<Row> = Vec::new();
    for bar in &b.tornado {
        let p = bar.parameter;
        let range = format!(
            "{} {}–{}{}",
            p.label(),
            num(bar.min_value),
            num(bar.max_value),
            crate::output::unit_suffix(p.unit())
        );
        let swing = bar.swing_mm.unwrap_or(0.0);
        let name = if bar.study_value_outside {
            format!("{range} (study's {} outside)", num(bar.study_value))
        } else {
            range
        };
        if bar.study_value_outside && bar.same_side(nominal) == Some(true) {
            let far = [bar.min_peak_mm, bar.max_peak_mm]
                .into_iter()
                .flatten()
                .max_by(|a, c| (a - nominal).abs().total_cmp(&(c - nominal).abs()));
            rows.push((false, swing, far.map(|v| (v, 0, 2)).into_iter().collect(), name));
        } else {
            let mut halves = Vec::new();
            if let Some(v) = bar.min_peak_mm {
                halves.push((v, 1, 0));
            }
            if let Some(v) = bar.max_peak_mm {
                halves.push((v, -1, 1));
            }
            rows.push((!bar.study_value_outside, swing, halves, name));
        }
    }
    let worst_criterion = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    if let Some(ph) = phases {
        let delta = if worst_criterion {
            ph.study_phases_mm - ph.worst_phases_mm
        } else {
            ph.worst_phases_mm - ph.study_phases_mm
        };
        rows.push((
            true,
            delta.abs(),
            vec![(nominal + delta, 0, 3)],
            "wobble phases: the study's – the worst".into(),
        ));
    }
    rows.sort_by(|a, c| c.0.cmp(&a.0).then(c.1.total_cmp(&a.1)));
    let n = rows.len();
    let (mut lo, mut hi) = (nominal, nominal);
    for v in rows.iter().flat_map(|r| r.2.iter().map(|x| x.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let pad = 0.05 * (hi - lo).max(1.0);
    let mut bars = Vec::new();
    let mut notes = Vec::new();
    let mut used = [false; 4];
    for (k, (_, _, halves, name)) in rows.into_iter().enumerate() {
        let y = (n - 1 - k) as f64;
        for (v, half, color) in halves {
            used[color] = true;
            let ys = match half {
                1 => (y, y + 0.3),
                -1 => (y - 0.3, y),
                _ => (y - 0.3, y + 0.3),
            };
            bars.push(Bar {
                x: (nominal.min(v), nominal.max(v)),
                y: ys,
                color,
            });
        }
        notes.push((y, name));
    }
    let legend = [
        "parameter at its min",
        "parameter at its max",
        "study's value outside the sampled range: the farther bound, one-sided",
        if worst_criterion {
            "wobble phases: at the study's phases (the criterion: the worst)"
        } else {
            "wobble phases: at the worst phases (the criterion: the study's)"
        },
    ];
    Figure {
        panels: vec![Panel {
            title: format!(
                "{}: peak amplitude over the operating range, one unknown at a time",
                study.name
            ),
            x_label: "peak worst-case amplitude over the operating range [mm]".into(),
            y_label: String::new(),
            bars,
            bar_legend: legend
                .iter()
                .enumerate()
                .filter(|(c, _)| used[*c])
                .map(|(c, l)| (c, (*l).to_string()))
                .collect(),
            y_categories: notes,
            vlines: std::iter::once(RefLine {
                at: nominal,
                label: format!("study's values {nominal:.1} mm"),
            })
            .chain((b.threshold_mm <= hi + pad).then(|| RefLine {
                at: b.threshold_mm,
                label: format!("threshold {} mm", num(b.threshold_mm)),
            }))
            .collect(),
            y_range: Some((-0.6, n as f64 - 0.4)),
            hide_y_ticks: true,
            ..Default::default()
        }],
        width: 1000,
        height: 140 + 70 * n as u32,
    }
}
