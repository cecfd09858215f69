//! The design optimiser's charts: the preload curve of `hoist optimize`
//! and the contour chart of the multi-variable design.

use super::figures::{W, stacked};
use super::{Figure, Marker, MarkerShape, Panel, RefLine, Series};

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
    criterion: &str,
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
            title: format!("worst case over the operating loads against added preload ({criterion})"),
            x_label: "added preload [kg]".into(),
            y_label: "worst case on the criterion [mm]".into(),
            series: vec![Series {
                label: format!("worst case: {criterion}"),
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

/// One evaluated design of a one-variable search, for [`design_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// The searched variable's value.
    pub x: f64,
    /// Worst case at the design's preload [mm] (NaN: it could not run).
    pub worst_mm: f64,
    /// The design's added preload [kg].
    pub preload_kg: f64,
    /// Its cost J.
    pub cost: f64,
    /// It passes every criterion of the search.
    pub feasible: bool,
}

/// What a one-variable design search found, for [`design_profile`].
pub struct ProfileInput<'a> {
    /// Title of the top panel (the criterion).
    pub title: &'a str,
    /// The searched variable with its unit.
    pub x_label: &'a str,
    /// Every evaluated design (any order).
    pub points: &'a [ProfilePoint],
    /// The search's threshold [mm].
    pub threshold_mm: f64,
    /// The study's value of the variable.
    pub baseline: f64,
    /// The chosen design's value and cost.
    pub chosen: Option<(f64, f64)>,
    /// The preload is solved at each design (its panel is drawn).
    pub preload_solved: bool,
    /// The resolution in words.
    pub resolution: &'a str,
}

/// The caption of [`design_profile`].
pub const PROFILE_CAPTION: &str = "Every design the search evaluated along its one variable (dots): top, its worst case on the searches' criterion at its own added preload against the threshold; middle (when the preload is solved at each design), the cheapest added preload that passes there, on the design's load grid (a gap: none within the search's preload range cheaper than the study's own preload-only answer); bottom, the cost J of the passing designs, the chosen one marked by the triangle. The dashed vertical lines mark the study's design and the chosen one. The dots crowd where the search refined: where passing changes between neighbours or the cost can still fall below the best found.";

/// A one-variable design search: the worst case of each evaluated design
/// against the threshold, the cheapest added preload at each (when it is
/// solved) and the cost J of the passing ones, with the study's design
/// and the chosen one marked.
pub fn design_profile(c: &ProfileInput) -> Figure {
    let mut pts = c.points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x));
    let vlines: Vec<RefLine> = [(Some(c.baseline), "study"), (c.chosen.map(|k| k.0), "chosen")]
        .into_iter()
        .filter_map(|(x, l)| {
            x.map(|x| RefLine {
                at: x,
                label: format!("{l} {x:.2}"),
            })
        })
        .collect();
    let dots = |f: &dyn Fn(&ProfilePoint) -> f64, only_feasible: bool| -> Vec<Marker> {
        pts.iter()
            .filter(|p| p.feasible || !only_feasible)
            .map(|p| Marker {
                at: (p.x, f(p)),
                shape: MarkerShape::Dot,
                label: String::new(),
            })
            .collect()
    };
    // The passing designs' curves break where a design does not pass, so
    // no line bridges a region without a passing preload.
    let runs = |f: &dyn Fn(&ProfilePoint) -> f64, label: &str, color: usize| -> Vec<Series> {
        let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for p in &pts {
            match (p.feasible, out.last_mut()) {
                (true, Some(run)) => run.push((p.x, f(p))),
                (false, Some(run)) if !run.is_empty() => out.push(Vec::new()),
                _ => {}
            }
        }
        out.into_iter()
            .filter(|r| !r.is_empty())
            .enumerate()
            .map(|(k, points)| Series {
                label: if k == 0 { label.to_string() } else { String::new() },
                points,
                color,
                dashed: false,
            })
            .collect()
    };
    let mut panels = vec![Panel {
        title: c.title.to_string(),
        x_label: c.x_label.into(),
        y_label: "worst case at its own preload [mm]".into(),
        series: vec![Series {
            label: "worst case of each evaluated design".into(),
            points: pts.iter().map(|p| (p.x, p.worst_mm)).collect(),
            color: 0,
            dashed: false,
        }],
        hlines: vec![RefLine {
            at: c.threshold_mm,
            label: format!("threshold {} mm", crate::output::num(c.threshold_mm)),
        }],
        vlines: vlines.clone(),
        markers: dots(&|p| p.worst_mm, false),
        ..Panel::default()
    }];
    if c.preload_solved {
        panels.push(Panel {
            title: "cheapest added preload that passes at each design (gaps: none within the search's range)".into(),
            x_label: c.x_label.into(),
            y_label: "added preload [kg]".into(),
            series: runs(&|p| p.preload_kg, "cheapest passing added preload", 1),
            vlines: vlines.clone(),
            markers: dots(&|p| p.preload_kg, true),
            ..Panel::default()
        });
    }
    let mut markers = dots(&|p| p.cost, true);
    markers.extend(c.chosen.map(|(x, j)| Marker {
        at: (x, j),
        shape: MarkerShape::Triangle,
        label: format!("chosen design: J = {j:.3}"),
    }));
    panels.push(Panel {
        title: format!(
            "cost J of the passing designs (eq. (49)); the cheapest is chosen ({})",
            c.resolution
        ),
        x_label: c.x_label.into(),
        y_label: "cost J".into(),
        series: runs(&|p| p.cost, "cost J of the passing designs", 2),
        vlines,
        markers,
        ..Panel::default()
    });
    stacked(panels)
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

/// What a design contour chart shows: the worst case on a grid of two
/// design variables, the threshold, the optimiser's evaluations and the
/// study's and the chosen design.
pub struct ContourInput<'a> {
    /// The chart's title (naming the criterion).
    pub title: &'a str,
    /// The axis names (x, y), with units.
    pub labels: (&'a str, &'a str),
    /// The grid's x values.
    pub xs: &'a [f64],
    /// The grid's y values.
    pub ys: &'a [f64],
    /// Worst case [mm] at (xs[i], ys[j]) (NaN: could not run).
    pub worst_mm: &'a [Vec<f64>],
    /// The threshold Y_thr [mm].
    pub threshold_mm: f64,
    /// The optimiser's evaluations after the grid, on the axes.
    pub path: &'a [(f64, f64)],
    /// The study's design on the axes.
    pub baseline: Option<(f64, f64)>,
    /// The chosen design on the axes and its legend entry.
    pub chosen: Option<((f64, f64), String)>,
}

/// The top of a contour chart's colour scale [mm]: the largest grid value,
/// at most three times the threshold (a resonance peak would wash out the
/// rest), never below 1.05 × the threshold (so the threshold is on the bar).
fn scale_top(worst_mm: &[Vec<f64>], threshold: f64) -> f64 {
    let top = worst_mm
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    top.min(3.0 * threshold).max(1.05 * threshold)
}

/// The caption of a design contour chart: how to read it.
pub const CAPTION: &str = "Worst-case amplitude over two design variables, each grid design a cell on a continuous colour scale: blue passes, white is the threshold, red fails (the colour bar on the right gives the values). The colours step off white at the threshold, so every failing cell is clearly red. The black line is the threshold contour, interpolated between the grid designs; grey dots are the refinement's evaluations off the grid (at any value of the other variables), the circle the study's design and the triangle the chosen design. A third variable is held at its grid value nearest the study's (the title names it), so a chosen design off that slice is named in the legend.";

/// Worst-case amplitude over two design variables as a map of the grid's
/// cells on a continuous colour scale diverging at the threshold (blue
/// passes, red fails), with the threshold contour drawn
/// and labelled, the optimiser's evaluations as dots and the study's and
/// the chosen design as markers.
pub fn design_contour(c: &ContourInput) -> Figure {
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
    let (ex, ey) = (edges(c.xs), edges(c.ys));
    let thr = c.threshold_mm;
    let top = scale_top(c.worst_mm, thr);
    let mut cells = Vec::new();
    for (i, col) in c.worst_mm.iter().enumerate() {
        for (j, &w) in col.iter().enumerate() {
            cells.push(super::Cell {
                x: ex[i],
                y: ey[j],
                value: w,
            });
        }
    }
    let mm = |v: f64| format!("{v:.1} mm");
    let finite: Vec<f64> = c.worst_mm.iter().flatten().copied().filter(|v| v.is_finite()).collect();
    let (lowest, highest) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let segments = contour_segments(c.xs, c.ys, c.worst_mm, thr);
    let t = crate::output::num(thr);
    let threshold_label = if finite.is_empty() {
        format!("threshold {t} mm: no grid design could run")
    } else if lowest > thr {
        format!("threshold {t} mm: no grid design reaches it (lowest {})", mm(lowest))
    } else if highest <= thr {
        format!(
            "threshold {t} mm: every grid design that ran passes (highest {})",
            mm(highest)
        )
    } else if segments.is_empty() {
        format!("threshold {t} mm: passing and failing grid designs meet only beside designs that could not run")
    } else {
        format!("threshold {t} mm: the contour (passes on the blue side)")
    };
    let mut series = vec![Series {
        label: threshold_label,
        points: Vec::new(),
        color: super::INK,
        dashed: false,
    }];
    series.extend(segments.iter().map(|seg| Series {
        label: String::new(),
        points: seg.to_vec(),
        color: super::INK,
        dashed: false,
    }));
    // The contour's value written at the middle of its longest segment.
    let notes = segments
        .iter()
        .max_by(|a, b| seg_len(a).total_cmp(&seg_len(b)))
        .map(|s| {
            // Its top-left corner a little above the line: the text sits on it.
            let span = c.ys.last().unwrap_or(&1.0) - c.ys.first().unwrap_or(&0.0);
            (
                0.5 * (s[0].0 + s[1].0),
                0.5 * (s[0].1 + s[1].1) + 0.04 * span,
                format!("{} mm", crate::output::num(thr)),
            )
        })
        .into_iter()
        .collect();
    let mut markers: Vec<Marker> = c
        .path
        .iter()
        .enumerate()
        .map(|(k, &at)| Marker {
            at,
            shape: MarkerShape::Dot,
            label: if k == 0 {
                format!(
                    "the refinement's evaluations, at any value of the other variables ({})",
                    c.path.len()
                )
            } else {
                String::new()
            },
        })
        .collect();
    if let Some(at) = c.baseline {
        markers.push(Marker {
            at,
            shape: MarkerShape::Circle,
            label: "the study's design".into(),
        });
    }
    if let Some((at, label)) = &c.chosen {
        markers.push(Marker {
            at: *at,
            shape: MarkerShape::Triangle,
            label: label.clone(),
        });
    }
    Figure {
        panels: vec![Panel {
            title: c.title.into(),
            x_label: c.labels.0.into(),
            y_label: c.labels.1.into(),
            series,
            cells,
            color_scale: Some(super::ColorScale {
                label: format!(
                    "worst case [mm] (white: the threshold{})",
                    if top < highest {
                        format!("; ≥ {} mm full red", crate::output::num(top.round()))
                    } else {
                        String::new()
                    }
                ),
                range: (0.0, top),
                pivot: thr,
                missing_label: Some("could not run".into()),
            }),
            markers,
            notes,
            // A little room beyond the grid: a design on its edge (e.g. the
            // study's speed at the top of its range) keeps its whole marker.
            y_range: Some(padded(
                ey[0].0,
                ey[ey.len() - 1].1,
                c.markers_y().chain([ey[0].0, ey[ey.len() - 1].1]),
            )),
            ..Default::default()
        }],
        width: W,
        height: 720,
    }
}

impl ContourInput<'_> {
    /// The y values of the designs it marks.
    fn markers_y(&self) -> impl Iterator<Item = f64> + '_ {
        self.path
            .iter()
            .map(|p| p.1)
            .chain(self.baseline.map(|b| b.1))
            .chain(self.chosen.as_ref().map(|c| c.0.1))
    }
}

/// The y range of a map from `lo` to `hi`, widened to every value of `ys`
/// and by 2 % of its span on each side.
fn padded(lo: f64, hi: f64, ys: impl Iterator<Item = f64>) -> (f64, f64) {
    let (a, b) = ys
        .filter(|v| v.is_finite())
        .fold((lo, hi), |(a, b), v| (a.min(v), b.max(v)));
    let pad = 0.02 * (b - a).max(1e-9);
    (a - pad, b + pad)
}

/// The length of a segment (in data units of mixed axes: only to pick the
/// longest for a label).
fn seg_len(s: &[(f64, f64); 2]) -> f64 {
    (s[1].0 - s[0].0).hypot(s[1].1 - s[0].1)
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

    /// The contour chart of a plane z = x + y crossing the threshold: the
    /// threshold contour is drawn in ink on the level, the colour scale
    /// runs from 0 through the threshold (white) to the largest value, and
    /// the study's and the chosen design are distinct, labelled markers.
    #[test]
    fn the_contour_chart_shows_the_threshold_and_both_designs() {
        use super::{ContourInput, MarkerShape, design_contour};
        let a: Vec<f64> = (0..5).map(|i| i as f64 * 50.0).collect();
        let z: Vec<Vec<f64>> = a.iter().map(|x| a.iter().map(|y| x + y).collect()).collect();
        let fig = design_contour(&ContourInput {
            title: "t",
            labels: ("x", "y"),
            xs: &a,
            ys: &a,
            worst_mm: &z,
            threshold_mm: 175.0,
            path: &[(10.0, 10.0)],
            baseline: Some((0.0, 0.0)),
            chosen: Some(((50.0, 100.0), "chosen".into())),
        });
        let p = &fig.panels[0];
        let contour: Vec<_> = p.series.iter().filter(|s| s.color == crate::chart::INK).collect();
        assert!(
            contour[0].label.contains("threshold 175 mm: the contour"),
            "{}",
            contour[0].label
        );
        let points: Vec<(f64, f64)> = contour.iter().flat_map(|s| s.points.clone()).collect();
        assert!(!points.is_empty());
        assert!(points.iter().all(|q| (q.0 + q.1 - 175.0).abs() < 1e-9));
        let scale = p.color_scale.as_ref().unwrap();
        assert_eq!(scale.range, (0.0, 400.0));
        assert_eq!(scale.color(175.0), plotters::style::RGBColor(255, 255, 255));
        assert_eq!(scale.color(400.0), plotters::style::RGBColor(178, 24, 43));
        assert_eq!(scale.color(0.0), plotters::style::RGBColor(33, 102, 172));
        // Just past the threshold: the 30 % step, 255 − 0.3 (255 − c).
        assert_eq!(scale.color(175.0 + 1e-9), plotters::style::RGBColor(232, 186, 191));
        let shapes: Vec<MarkerShape> = p.markers.iter().map(|m| m.shape).collect();
        assert_eq!(shapes, [MarkerShape::Dot, MarkerShape::Circle, MarkerShape::Triangle]);
        assert!(p.markers.iter().all(|m| !m.label.is_empty()));
        // The chart of `z` at threshold `t` with no designs marked.
        let bare = |z: &[Vec<f64>], t: f64| {
            design_contour(&ContourInput {
                title: "t",
                labels: ("x", "y"),
                xs: &a,
                ys: &a,
                worst_mm: z,
                threshold_mm: t,
                path: &[],
                baseline: None,
                chosen: None,
            })
        };
        // A threshold below every grid value: no contour, and the legend
        // says so with the lowest value; the bar still reaches the threshold.
        let z: Vec<Vec<f64>> = z.iter().map(|c| c.iter().map(|v| v + 10.0).collect()).collect();
        let fig = bare(&z, 5.0);
        let p = &fig.panels[0];
        assert!(
            p.series[0].label.contains("no grid design reaches it (lowest 10.0 mm)"),
            "{}",
            p.series[0].label
        );
        let scale = p.color_scale.as_ref().unwrap();
        assert!(scale.range.0 <= scale.pivot && scale.pivot <= scale.range.1);
        // Every design passes: said with the highest value.
        let fig = bare(&z, 500.0);
        assert!(
            fig.panels[0].series[0]
                .label
                .contains("every grid design that ran passes (highest 410.0 mm)"),
            "{}",
            fig.panels[0].series[0].label
        );
        assert_eq!(p.series.len(), 1);
    }
}
