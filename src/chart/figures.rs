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

const W: u32 = 1000;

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
fn stacked(panels: Vec<Panel>) -> Figure {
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
    let mut series = Vec::new();
    for (i, &a) in study.sweep.amplitudes.iter().enumerate() {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.order == order && (r.amplitude_mm - a * 1e3).abs() < 1e-9)
            .filter_map(|r| r.max_abs_midspan_mm.map(|m| (r.load_kg, m)))
            .collect();
        series.push(Series {
            label: format!("A = {} mm", crate::output::num(a * 1e3)),
            points,
            color: i,
            dashed: false,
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
                "{}: max catenary midspan amplitude, {what} ({})",
                study.name,
                study.tension_law.label()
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
            y_range: None,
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
            at: crate::model::excitation::order_angular_frequency(m, study.profile.max_speed, study.sheave_radius),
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
                    label: "steady state, closed form (unbounded at an undamped resonance: cut at the top)".into(),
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
                vlines: vec![RefLine {
                    at: study.profile.max_speed,
                    label: "design speed".into(),
                }],
                ..Panel::default()
            },
        ],
        width: W,
        height: 1000,
    }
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

fn time_grid(study: &Study, n: usize) -> Vec<(usize, f64)> {
    let b = study.profile.boundaries();
    (0..3)
        .flat_map(|k| (0..=n).map(move |i| (k, b[k] + (b[k + 1] - b[k]) * i as f64 / n as f64)))
        .collect()
}

/// Tail length, vertical length, speed and acceleration over the cycle (P16 Fig. 4).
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
    Figure {
        panels: vec![
            panel(
                &format!("{}: motion profile ({})", study.name, r.direction.name()),
                "tail rope length [m]",
                series(&|k, t| r.tail_length(p.in_stage(k, t).s)),
            ),
            panel(
                "vertical rope length",
                "length [m]",
                series(&|k, t| r.vertical_length(p.in_stage(k, t).s)),
            ),
            panel("hoisting speed", "speed [m/s]", series(&|k, t| p.in_stage(k, t).v)),
            panel(
                "hoisting acceleration",
                "acceleration [m/s²]",
                series(&|k, t| p.in_stage(k, t).a),
            ),
        ],
        width: W,
        height: 1100,
    }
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
/// 11–12), with the threshold and the 5 % line. `spacing` is the rope
/// spacing d [m]; the proportion is against d/2.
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
            hlines: vec![RefLine {
                at: 5.0,
                label: "5 %".into(),
            }],
            ..Panel::default()
        },
    ])
}

/// Worst-case amplitude and maximum rope tension against added preload
/// (the preload search of `hoist optimize`), with the threshold and the
/// chosen preload drawn.
pub fn preload_curve(
    worst: &[(f64, f64)],
    tension_kn: &[(f64, f64)],
    static_kn: &[(f64, f64)],
    limits_kn: &[RefLine],
    threshold: f64,
    chosen: Option<f64>,
) -> Figure {
    let vlines: Vec<RefLine> = chosen
        .map(|p| RefLine {
            at: p,
            label: format!("{} kg", crate::output::num(p.round())),
        })
        .into_iter()
        .collect();
    stacked(vec![
        Panel {
            title: "worst case over the operating loads against added preload".into(),
            x_label: "added preload [kg]".into(),
            y_label: "max midspan [mm]".into(),
            series: vec![Series {
                label: "worst case".into(),
                points: worst.to_vec(),
                color: 0,
                dashed: false,
            }],
            hlines: vec![RefLine {
                at: threshold,
                label: format!("threshold {} mm", crate::output::num(threshold)),
            }],
            vlines: vlines.clone(),
            ..Panel::default()
        },
        Panel {
            title: "rope tension at the head sheave per rope (full load) and its limits".into(),
            x_label: "added preload [kg]".into(),
            y_label: "tension [kN]".into(),
            series: vec![
                Series {
                    label: "max quasistatic (accelerating)".into(),
                    points: tension_kn.to_vec(),
                    color: 1,
                    dashed: false,
                },
                Series {
                    label: "max static".into(),
                    points: static_kn.to_vec(),
                    color: 2,
                    dashed: true,
                },
            ],
            hlines: limits_kn.to_vec(),
            vlines,
            ..Panel::default()
        },
    ])
}

/// Marching squares: the segments of the level-`level` contour of
/// `z[i][j]` sampled at (xs[i], ys[j]), linear along cell edges. A saddle
/// cell is split by its centre value. Non-finite corners skip the cell.
pub fn contour_segments(xs: &[f64], ys: &[f64], z: &[Vec<f64>], level: f64) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    for i in 0..xs.len().saturating_sub(1) {
        for j in 0..ys.len().saturating_sub(1) {
            // Corners counter-clockwise from (i, j).
            let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v: Vec<f64> = c.iter().map(|&(a, b)| z[a][b]).collect();
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let mut cuts = Vec::new();
            for e in 0..4 {
                let (a, b) = (e, (e + 1) % 4);
                let (va, vb) = (v[a] - level, v[b] - level);
                if (va < 0.0) != (vb < 0.0) {
                    let t = va / (va - vb);
                    let (pa, pb) = ((xs[c[a].0], ys[c[a].1]), (xs[c[b].0], ys[c[b].1]));
                    cuts.push((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1)));
                }
            }
            match cuts.len() {
                2 => out.push([cuts[0], cuts[1]]),
                4 => {
                    // Edges 0-1, 1-2, 2-3, 3-0 in order; pair by the centre.
                    let centre = v.iter().sum::<f64>() / 4.0 - level;
                    if (centre < 0.0) == (v[0] - level < 0.0) {
                        out.push([cuts[0], cuts[1]]);
                        out.push([cuts[2], cuts[3]]);
                    } else {
                        out.push([cuts[1], cuts[2]]);
                        out.push([cuts[3], cuts[0]]);
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Worst-case amplitude over two design variables as a shaded map with the
/// threshold contour (AME 2017 parameter-map style), the optimiser's path
/// and the chosen design.
#[allow(clippy::too_many_arguments)]
pub fn design_contour(
    title: &str,
    labels: (&str, &str),
    xs: &[f64],
    ys: &[f64],
    worst_mm: &[Vec<f64>],
    threshold: f64,
    path: &[(f64, f64)],
    chosen: Option<(f64, f64)>,
) -> Figure {
    let edges = |a: &[f64]| -> Vec<(f64, f64)> {
        (0..a.len())
            .map(|i| {
                let lo = if i == 0 { a[0] } else { 0.5 * (a[i - 1] + a[i]) };
                let hi = if i + 1 == a.len() {
                    a[i]
                } else {
                    0.5 * (a[i] + a[i + 1])
                };
                (lo, hi)
            })
            .collect()
    };
    let (ex, ey) = (edges(xs), edges(ys));
    let top = worst_mm
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(threshold, f64::max);
    let mut cells = Vec::new();
    for (i, col) in worst_mm.iter().enumerate() {
        for (j, &w) in col.iter().enumerate() {
            cells.push(super::Cell {
                x: ex[i],
                y: ey[j],
                // Light below the threshold, saturating at the top value.
                shade: if w.is_finite() { 0.85 * w / top } else { 1.0 },
            });
        }
    }
    let mut series = Vec::new();
    for (k, (level, color, name)) in [(threshold, 3, "threshold"), (0.5 * threshold, 2, "half the threshold")]
        .into_iter()
        .enumerate()
    {
        for (n, seg) in contour_segments(xs, ys, worst_mm, level).into_iter().enumerate() {
            series.push(Series {
                label: if n == 0 {
                    format!("{name} {} mm", crate::output::num(level))
                } else {
                    String::new()
                },
                points: seg.to_vec(),
                color,
                dashed: k > 0,
            });
        }
    }
    if path.len() > 1 {
        series.push(Series {
            label: "optimiser evaluations".into(),
            points: path.to_vec(),
            color: 0,
            dashed: true,
        });
    }
    let mut vlines = Vec::new();
    let mut hlines = Vec::new();
    if let Some((x, y)) = chosen {
        vlines.push(RefLine {
            at: x,
            label: "chosen".into(),
        });
        hlines.push(RefLine {
            at: y,
            label: "chosen design (where this line meets the vertical one)".into(),
        });
    }
    // The colour key: four shades with the amplitude they stand for.
    let sig2 = |x: f64| {
        let d = (1 - x.abs().max(1e-12).log10().floor() as i32).max(0) as usize;
        format!("{x:.d$}")
    };
    let mut cell_legend: Vec<(f64, String)> = [0.25, 0.5, 0.75, 1.0]
        .iter()
        .map(|f| (0.85 * f, format!("{} mm", sig2(f * top))))
        .collect();
    if worst_mm.iter().flatten().any(|v| !v.is_finite()) {
        cell_legend.push((1.0, "could not run".into()));
    }
    Figure {
        panels: vec![Panel {
            title: title.into(),
            x_label: labels.0.into(),
            y_label: labels.1.into(),
            series,
            hlines,
            vlines,
            cells,
            cell_legend,
            x_band: None,
            y_range: Some((ey[0].0, ey[ey.len() - 1].1)),
            ..Default::default()
        }],
        width: W,
        height: 700,
    }
}

#[cfg(test)]
mod contour_tests {
    use super::contour_segments;

    /// z = x + y: the level-1 contour is the line x + y = 1; every segment
    /// end lies on it and the segments cover it from (0, 1) to (1, 0).
    #[test]
    fn a_plane_gives_a_straight_contour() {
        let a: Vec<f64> = (0..5).map(|i| i as f64 * 0.25).collect();
        let z: Vec<Vec<f64>> = a.iter().map(|x| a.iter().map(|y| x + y).collect()).collect();
        let segs = contour_segments(&a, &a, &z, 1.1);
        assert!(!segs.is_empty());
        let mut length = 0.0;
        for s in &segs {
            for p in s {
                assert!((p.0 + p.1 - 1.1).abs() < 1e-12, "{p:?}");
            }
            length += ((s[1].0 - s[0].0).powi(2) + (s[1].1 - s[0].1).powi(2)).sqrt();
        }
        assert!((length - 0.9 * 2f64.sqrt()).abs() < 1e-9, "{length}");
        assert!(contour_segments(&a, &a, &z, 5.0).is_empty());
    }
}
