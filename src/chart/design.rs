//! The design optimiser's charts: the preload curve of `hoist optimize`
//! and the contour chart of the multi-variable design.

use super::figures::{W, stacked};
use super::{Figure, Panel, RefLine, Series};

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
