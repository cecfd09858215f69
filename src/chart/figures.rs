//! The engine's charts built from result data (P16 Figs. 4, 5, 10–12,
//! 17–19 and the resonance map).

use super::{Figure, Panel, RefLine, Series};
use crate::model::excitation::Order;
use crate::solve::Sample;
use crate::study::Study;
use crate::sweep::frequency::FrequencyPoint;
use crate::sweep::load::LoadRow;
use crate::sweep::orders::{OrderSet, distance_proportion};
use crate::sweep::resonance::ResonanceMap;

/// Width of every chart [px].
pub const W: u32 = 1000;

/// One panel of a quantity against time, with a single unlabelled line.
fn time_panel(title: String, y_label: &str, points: Vec<(f64, f64)>, color: usize) -> Panel {
    Panel {
        title,
        x_label: "time [s]".into(),
        y_label: y_label.into(),
        series: vec![Series {
            label: String::new(),
            points,
            color,
            dashed: false,
        }],
        ..Panel::default()
    }
}

/// Stacked panels, 300 px each.
pub(super) fn stacked(panels: Vec<Panel>) -> Figure {
    let height = 300 * panels.len().max(1) as u32;
    Figure {
        panels,
        width: W,
        height,
    }
}

/// Pair two equally long axes into points.
fn xy(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter().copied().zip(y.iter().copied()).collect()
}

/// Max |midspan| against load for one order, one curve per amplitude,
/// with the threshold and the operating load range (P16 Figs. 10–12).
pub fn load_sweep(study: &Study, rows: &[LoadRow], order: &str) -> Figure {
    let criterion = crate::analysis::criterion::Criterion::of(study);
    let judged = crate::analysis::criterion::judged_amplitude(study);
    let is_judged = |a: f64| (a - judged).abs() <= 1e-9 * judged;
    // The other amplitudes first (dashed), the governing criterion's last,
    // solid, on top.
    let mut amplitudes: Vec<(usize, f64)> = study.sweep.amplitudes.iter().copied().enumerate().collect();
    amplitudes.sort_by_key(|&(_, a)| is_judged(a));
    let mut series = Vec::new();
    let mut top: f64 = 0.0;
    for (i, a) in amplitudes {
        let mine = is_judged(a);
        let start = series.len();
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.order == order && (r.amplitude_mm - a * 1e3).abs() < 1e-9)
            .filter_map(|r| r.max_abs_midspan_mm.map(|m| (r.load_kg, m)))
            .collect();
        series.push(Series {
            label: if mine {
                format!(
                    "A = {} mm: the governing criterion's amplitude",
                    crate::output::num(a * 1e3)
                )
            } else {
                format!("A = {} mm", crate::output::num(a * 1e3))
            },
            points,
            color: i,
            dashed: !mine,
        });
        // The worst over the random-phase samples of the combined case.
        if order == "all" && study.sweep.phase_samples > 0 {
            let mut worst: std::collections::BTreeMap<u64, (f64, f64)> = Default::default();
            for r in rows
                .iter()
                .filter(|r| r.order.starts_with("all#") && (r.amplitude_mm - a * 1e3).abs() < 1e-9)
            {
                if let Some(m) = r.max_abs_midspan_mm {
                    let e = worst.entry(r.load_kg.to_bits()).or_insert((r.load_kg, m));
                    e.1 = e.1.max(m);
                }
            }
            let mut points: Vec<(f64, f64)> = worst.into_values().collect();
            points.sort_by(|p, q| p.0.total_cmp(&q.0));
            series.push(Series {
                label: format!(
                    "A = {} mm, worst of {} random phase sets",
                    crate::output::num(a * 1e3),
                    study.sweep.phase_samples
                ),
                points,
                color: i,
                dashed: true,
            });
        }
        // The worst rope within the tension deviation (docs/model.md eq. (54)).
        if crate::study::deviation::judges_ropes(study) {
            let rope = format!("{order}{}", crate::sweep::deviation::ROPE);
            series.push(Series {
                label: format!(
                    "A = {} mm, {}",
                    crate::output::num(a * 1e3),
                    crate::study::deviation::worst_rope_label(study)
                ),
                points: rows
                    .iter()
                    .filter(|r| r.order == rope && (r.amplitude_mm - a * 1e3).abs() < 1e-9)
                    .filter_map(|r| r.max_abs_midspan_mm.map(|m| (r.load_kg, m)))
                    .collect(),
                color: i,
                dashed: true,
            });
        }
        if mine {
            top = series[start..]
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .fold(top, f64::max);
        }
    }
    let worst = study.phase_criterion == crate::study::PhaseCriterion::Worst;
    let what = match order {
        "all" if worst => "all orders together at the study's phases".to_string(),
        "all" => "all orders together".to_string(),
        "worst" => "all orders at their worst phases".to_string(),
        _ if worst => format!("order {order} at its worst phase"),
        _ => format!("order {order}"),
    };
    Figure {
        panels: vec![Panel {
            title: format!(
                "{}: max catenary midspan amplitude, {what} ({}; {})",
                study.name,
                study.tension_law.label(),
                criterion.short()
            ),
            x_label: "hoisting load [kg]".into(),
            y_label: "max |y(Lc/2)| [mm]".into(),
            series,
            hlines: vec![RefLine {
                at: study.amplitude_threshold * 1e3,
                label: format!("threshold {} mm", crate::output::num(study.amplitude_threshold * 1e3)),
            }],
            vlines: vec![],
            x_band: Some((
                study.payload_range.0,
                study.payload_range.1,
                "operating load range".into(),
            )),
            // Scaled to the governing amplitude's curve and the threshold;
            // larger amplitudes (tolerance curves) run off the top.
            y_range: (top > 0.0).then(|| (0.0, 1.15 * top.max(study.amplitude_threshold * 1e3))),
            ..Default::default()
        }],
        width: W,
        height: 600,
    }
}

/// Max midspan against excitation frequency, time domain and closed form,
/// with the wobble-order frequencies at maximum speed (P16 Fig. 19b).
pub fn amplitude_frequency(study: &Study, load: f64, amplitude: f64, points: &[FrequencyPoint]) -> Figure {
    let td: Vec<(f64, f64)> = points
        .iter()
        .filter_map(|p| p.time_domain_mm.map(|m| (p.frequency_rad_per_s, m)))
        .collect();
    let cf: Vec<(f64, f64)> = points
        .iter()
        .map(|p| (p.frequency_rad_per_s, p.closed_form_mm))
        .collect();
    let cap = 1.2
        * td.iter()
            .map(|p| p.1)
            .fold(0.0, f64::max)
            .max(study.amplitude_threshold * 1e3);
    let vlines = study
        .sweep
        .orders
        .iter()
        .map(|&m| RefLine {
            at: crate::model::excitation::order_angular_frequency(m, study.profile.max_speed(), study.sheave_radius),
            label: format!("order {m}"),
        })
        .collect();
    Figure {
        panels: vec![Panel {
            title: format!(
                "{}: amplitude–frequency at {load} kg, A = {} mm",
                study.name,
                crate::output::num(amplitude * 1e3)
            ),
            x_label: "excitation angular frequency [rad/s]".into(),
            y_label: "max |y(Lc/2)| [mm]".into(),
            series: vec![
                Series {
                    label: "time domain, from rest over the constant-speed dwell".into(),
                    points: td,
                    color: 0,
                    dashed: false,
                },
                Series {
                    label: if study.high_orders.bending_stiffness > 0.0 {
                        "steady state of the string without EI, closed form (unbounded at an undamped resonance: cut at the top)".into()
                    } else {
                        "steady state, closed form (unbounded at an undamped resonance: cut at the top)".into()
                    },
                    points: cf,
                    color: 1,
                    dashed: true,
                },
            ],
            hlines: vec![],
            vlines,
            x_band: None,
            y_range: Some((0.0, cap)),
            ..Default::default()
        }],
        width: W,
        height: 600,
    }
}

/// Natural frequencies against load and against maximum speed, with the
/// wobble-order lines.
pub fn resonance_map(study: &Study, map: &ResonanceMap) -> Figure {
    let mut by_load = Vec::new();
    for (i, mc) in map.modes.iter().enumerate() {
        let line = |label: String, y: &[f64], dashed: bool| Series {
            label,
            points: xy(&map.loads_kg, y),
            color: i,
            dashed,
        };
        by_load.push(line(format!("f{} at max speed", mc.mode), &mc.constant_speed_hz, false));
        by_load.push(line(
            format!("f{} range over the cycle", mc.mode),
            &mc.cycle_min_hz,
            true,
        ));
        by_load.push(line(String::new(), &mc.cycle_max_hz, true));
    }
    let hl: Vec<RefLine> = map
        .orders_hz
        .iter()
        .map(|&(m, f)| RefLine {
            at: f,
            label: format!("order {m}: {f:.3} Hz"),
        })
        .collect();
    let mut by_speed = Vec::new();
    for (i, f) in map.modes_vs_speed_hz.iter().enumerate() {
        by_speed.push(Series {
            label: format!("f{}", i + 1),
            points: map.speeds_m_per_s.iter().zip(f).map(|(&v, &f)| (v, f)).collect(),
            color: i,
            dashed: false,
        });
    }
    for (j, &m) in study.sweep.orders.iter().enumerate() {
        by_speed.push(Series {
            label: format!("order {m}"),
            points: map
                .speeds_m_per_s
                .iter()
                .map(|&v| {
                    (
                        v,
                        crate::model::excitation::order_frequency_hz(m, v, study.sheave_radius),
                    )
                })
                .collect(),
            color: 4 + j,
            dashed: true,
        });
    }
    Figure {
        panels: vec![
            Panel {
                title: format!(
                    "{}: catenary natural frequencies vs load ({})",
                    study.name,
                    study.tension_law.label()
                ),
                x_label: "hoisting load [kg]".into(),
                y_label: "frequency [Hz]".into(),
                series: by_load,
                hlines: hl,
                // The crossings the report tabulates, marked where they are.
                vlines: crossings(map, "load", |c| {
                    format!(
                        "order {} × f{}: {} kg",
                        c.order,
                        c.mode,
                        crate::output::num(c.value.round())
                    )
                }),
                x_band: Some((
                    study.payload_range.0,
                    study.payload_range.1,
                    "operating load range".into(),
                )),
                ..Panel::default()
            },
            Panel {
                title: format!(
                    "natural frequencies and wobble orders vs maximum speed at {} kg",
                    map.speed_map_load_kg
                ),
                x_label: "maximum hoisting speed [m/s]".into(),
                y_label: "frequency [Hz]".into(),
                series: by_speed,
                vlines: std::iter::once(RefLine {
                    at: study.profile.max_speed(),
                    label: "design speed".into(),
                })
                .chain(crossings(map, "speed", |c| {
                    format!("order {} × f{}: {:.2} m/s", c.order, c.mode, c.value)
                }))
                .collect(),
                ..Panel::default()
            },
        ],
        width: W,
        height: 1000,
    }
}

/// The crossings of the map on `axis` ("load" or "speed") as vertical
/// lines labelled by `label`.
fn crossings(
    map: &ResonanceMap,
    axis: &str,
    label: impl Fn(&crate::sweep::resonance::Crossing) -> String,
) -> Vec<RefLine> {
    map.crossings
        .iter()
        .filter(|c| c.axis == axis)
        .map(|c| RefLine {
            at: c.value,
            label: label(c),
        })
        .collect()
}

/// Midspan displacement against time (P16 Figs. 17–18), one panel per case.
pub fn midspan_histories(title: &str, cases: &[(String, Vec<Sample>)]) -> Figure {
    let panels = cases
        .iter()
        .enumerate()
        .map(|(i, (label, h))| {
            let t = if i == 0 {
                format!("{title}: {label}")
            } else {
                label.clone()
            };
            time_panel(t, "y(Lc/2) [mm]", h.iter().map(|s| (s.t, s.midspan * 1e3)).collect(), i)
        })
        .collect();
    stacked(panels)
}

/// `n` + 1 instants in each stage, ends included; a cycle of more than
/// [`GRID_STAGES`] stages (a logged trip) shares GRID_STAGES·n instants
/// out among its stages by duration, at least the two ends of each.
fn time_grid(study: &Study, n: usize) -> Vec<(usize, f64)> {
    let stages = study.profile.stages();
    let total = study.profile.duration().max(f64::MIN_POSITIVE);
    let per_stage = |d: f64| {
        if stages.len() <= GRID_STAGES {
            n
        } else {
            ((GRID_STAGES * n) as f64 * d / total).ceil().max(1.0) as usize
        }
    };
    stages
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            let m = per_stage(s.duration());
            (0..=m).map(move |i| (k, s.start + s.duration() * i as f64 / m as f64))
        })
        .collect()
}

/// Stages up to which [`time_grid`] samples each stage alike.
const GRID_STAGES: usize = 24;

/// Tail length, vertical length, speed and acceleration over the cycle (P16
/// Fig. 4), and the jerk of a jerk-limited profile.
pub fn motion_profile(study: &Study) -> Figure {
    let grid = time_grid(study, 200);
    let p = &study.profile;
    let r = &study.ropes;
    let series = |f: &dyn Fn(usize, f64) -> f64| -> Vec<Series> {
        vec![Series {
            label: String::new(),
            points: grid.iter().map(|&(k, t)| (t, f(k, t))).collect(),
            color: 0,
            dashed: false,
        }]
    };
    let panel = |title: &str, y: &str, s: Vec<Series>| Panel {
        title: title.into(),
        x_label: "time [s]".into(),
        y_label: y.into(),
        series: s,
        ..Panel::default()
    };
    let title = format!("{}: motion profile ({})", study.name, r.direction.name());
    let vertical = series(&|k, t| r.vertical_length(p.in_stage(k, t).s));
    let lengths = if r.tail_ropes > 0 {
        vec![
            panel(
                &title,
                "tail rope length [m]",
                series(&|k, t| r.tail_length(p.in_stage(k, t).s)),
            ),
            panel("vertical rope length", "length [m]", vertical),
        ]
    } else {
        // no tail rope (a drum winder): the vertical rope heads the figure
        vec![panel(&format!("{title}: vertical rope length"), "length [m]", vertical)]
    };
    let mut panels = lengths;
    panels.push(panel(
        "hoisting speed",
        "speed [m/s]",
        series(&|k, t| p.in_stage(k, t).v),
    ));
    panels.push(panel(
        "hoisting acceleration",
        "acceleration [m/s²]",
        series(&|k, t| p.in_stage(k, t).a),
    ));
    // 275 px a panel, as the four of P16 Fig. 4 in 1100
    let height = 275 * panels.len() as u32;
    let mut figure = Figure {
        panels,
        width: W,
        height,
    };
    if p.has_jerk() {
        figure.panels.push(panel(
            if matches!(p.shape(), crate::model::motion::Shape::Trace { .. }) {
                "hoisting jerk (the logged trip's spline, eq. (3d))"
            } else {
                "hoisting jerk (jerk-limited profile, eq. (3b))"
            },
            "jerk [m/s³]",
            series(&|k, _| p.stage(k).jerk),
        ));
        figure.height += 275;
    }
    figure
}

/// The caption of [`motion_profile`]: what its panels show.
pub fn motion_caption(study: &Study) -> String {
    let p = &study.profile;
    let lengths = if study.ropes.tail_ropes > 0 {
        "tail-rope and vertical-rope lengths"
    } else {
        "vertical-rope length"
    };
    let jerk = match (p.has_jerk(), p.shape()) {
        (false, _) => "",
        (true, crate::model::motion::Shape::Trace { .. }) => ", and the jerk of the logged trip's spline,",
        (true, _) => ", and the jerk of the jerk-limited profile,",
    };
    format!("{lengths}, speed and acceleration{jerk} against time")
}

/// Sheave-end excitation of each order over the cycle (P16 Fig. 5).
pub fn excitation(study: &Study, amplitude: f64) -> Figure {
    let grid = time_grid(study, 3000);
    let panels = study
        .sweep
        .orders
        .iter()
        .enumerate()
        .map(|(i, &m)| {
            let exc = study.excitation(vec![Order::new(m, amplitude)]);
            let pts = grid
                .iter()
                .map(|&(k, t)| (t, exc.at(t, &study.profile.in_stage(k, t)).e * 1e3))
                .collect();
            let title = if i == 0 {
                format!(
                    "{}: sheave-end excitation, order {m} ({})",
                    study.name,
                    study.phase_law.label()
                )
            } else {
                format!("order {m}")
            };
            time_panel(title, "e [mm]", pts, i)
        })
        .collect();
    stacked(panels)
}

/// At most `max` points: the samples in each of max/2 buckets reduced to
/// their minimum and maximum (in time order), so peaks survive.
pub fn decimate(points: &[(f64, f64)], max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max || max < 4 {
        return points.to_vec();
    }
    let buckets = max / 2;
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for chunk in points.chunks(size) {
        let lo = chunk.iter().min_by(|a, b| a.1.total_cmp(&b.1));
        let hi = chunk.iter().max_by(|a, b| a.1.total_cmp(&b.1));
        if let (Some(&lo), Some(&hi)) = (lo, hi) {
            if lo.0 <= hi.0 {
                out.extend([lo, hi]);
            } else {
                out.extend([hi, lo]);
            }
        }
    }
    out
}

const HISTORY_POINTS: usize = 2400;

/// Per-order midpoint histories of one span and their sum (P19 Figs. 3–10):
/// one panel per order, then the sum ([P19] eq. (22)) with the combined-excitation
/// run dashed on top.
/// `threshold` is the amplitude limit [mm] with its label, drawn at ± on
/// the sum panel.
pub fn order_histories(title: &str, set: &OrderSet, threshold: (f64, &str)) -> Figure {
    let t = set.times();
    let mut panels: Vec<Panel> = set
        .orders
        .iter()
        .enumerate()
        .map(|(i, (o, r))| {
            let pts: Vec<(f64, f64)> = r.history.iter().map(|s| (s.t, s.midspan * 1e3)).collect();
            let head = if i == 0 { format!("{title}: ") } else { String::new() };
            time_panel(
                format!(
                    "{head}order {} alone, B = {} mm",
                    o.m,
                    crate::output::num(o.amplitude * 1e3)
                ),
                "w(l/2) [mm]",
                decimate(&pts, HISTORY_POINTS),
                i,
            )
        })
        .collect();
    let sum: Vec<(f64, f64)> = t
        .iter()
        .copied()
        .zip(set.summed_at_study())
        .map(|(a, b)| (a, b * 1e3))
        .collect();
    let combined: Vec<(f64, f64)> = set.combined.history.iter().map(|s| (s.t, s.midspan * 1e3)).collect();
    panels.push(Panel {
        title: "sum of the single-order histories and the combined excitation".into(),
        x_label: "time [s]".into(),
        y_label: "w(l/2) [mm]".into(),
        series: vec![
            Series {
                label: "Σ_m w_m (orders run alone)".into(),
                points: decimate(&sum, HISTORY_POINTS),
                color: 3,
                dashed: false,
            },
            Series {
                label: "combined excitation".into(),
                points: decimate(&combined, HISTORY_POINTS),
                color: 4,
                dashed: true,
            },
        ],
        hlines: vec![
            RefLine {
                at: threshold.0,
                label: format!("threshold ±{}", threshold.1),
            },
            RefLine {
                at: -threshold.0,
                label: String::new(),
            },
        ],
        ..Panel::default()
    });
    stacked(panels)
}

/// Window of the amplitude envelope in the tolerance charts [s].
pub const ENVELOPE_S: f64 = 0.5;

/// The envelope max |w| over consecutive windows of `window` seconds, one
/// point per window at its centre.
pub fn envelope(t: &[f64], w: &[f64], window: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < t.len().min(w.len()) {
        let mut end = start;
        let mut m: f64 = 0.0;
        while end < t.len().min(w.len()) && t[end] < t[start] + window {
            m = m.max(w[end].abs());
            end += 1;
        }
        out.push((0.5 * (t[start] + t[end - 1]), m));
        start = end;
    }
    out
}

/// Envelopes (0.5 s windows) of the total |Σ_m w_m| and of the distance
/// proportion against time for several wobble amplitudes B (P19 Figs.
/// 11–12), with the study's threshold on both (on the proportion panel as
/// its share of d/2). `spacing` is the rope spacing d [m]; the proportion
/// is against d/2.
pub fn tolerance_curves(title: &str, set: &OrderSet, amplitudes: &[f64], spacing: f64, threshold: f64) -> Figure {
    let t = set.times();
    let mut total = Vec::new();
    let mut share = Vec::new();
    for (i, &b) in amplitudes.iter().enumerate() {
        let w = set.summed_at(b);
        let label = format!("B = {} mm", crate::output::num(b * 1e3));
        let env = envelope(&t, &w, ENVELOPE_S);
        let pts: Vec<(f64, f64)> = env.iter().map(|&(a, v)| (a, v * 1e3)).collect();
        let pct: Vec<(f64, f64)> = env
            .iter()
            .map(|&(a, v)| (a, distance_proportion(v, spacing, true)))
            .collect();
        total.push(Series {
            label: label.clone(),
            points: pts,
            color: i,
            dashed: false,
        });
        share.push(Series {
            label,
            points: pct,
            color: i,
            dashed: false,
        });
    }
    stacked(vec![
        Panel {
            title: format!("{title}: envelope of the total |Σ_m w_m(l/2)|"),
            x_label: "time [s]".into(),
            y_label: "total [mm]".into(),
            series: total,
            hlines: vec![RefLine {
                at: threshold * 1e3,
                label: format!("threshold {} mm", crate::output::num(threshold * 1e3)),
            }],
            ..Panel::default()
        },
        Panel {
            title: format!(
                "distance proportion, total / (d/2), d = {} m",
                crate::output::num(spacing)
            ),
            x_label: "time [s]".into(),
            y_label: "proportion [%]".into(),
            series: share,
            // The study's own threshold as a proportion of d/2, not a rule.
            hlines: vec![RefLine {
                at: distance_proportion(threshold, spacing, true),
                label: format!(
                    "threshold {} mm = {:.2} % of d/2",
                    crate::output::num(threshold * 1e3),
                    distance_proportion(threshold, spacing, true)
                ),
            }],
            ..Panel::default()
        },
    ])
}
