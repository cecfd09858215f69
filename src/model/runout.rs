//! A measured axial runout trace of the head sheave and its harmonics
//! (docs/model.md §5, eq. (10b)).
//!
//! A trace is the axial position of the rope groove against the sheave's
//! rim angle over one revolution, as a dial gauge or a laser reads it: a
//! CSV file with a header naming the units of both columns. Its harmonic
//! content up to order M is fitted by linear least squares,
//!
//!   r(θ) ≈ r₀ + Σ_{m=1…M} B_m sin(mθ + φ_m),
//!
//! the form of the wobble e(t) of eq. (10), so B_m and φ_m are the study's
//! amplitudes and phases. r₀ (the mean: where the gauge was zeroed) does
//! not excite the rope.

use super::columns::{self, Units};
use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// A trace as read: angles [rad] in [0, 2π), strictly increasing, and the
/// runout [m] at each.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The file it came from.
    pub path: PathBuf,
    /// Rim angle θ_i [rad].
    pub angle_rad: Vec<f64>,
    /// Axial runout r_i [m].
    pub runout_m: Vec<f64>,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
}

/// One fitted harmonic.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Harmonic {
    /// Order m.
    pub order: u32,
    /// Amplitude B_m [m].
    pub amplitude_m: f64,
    /// Phase φ_m [rad] in (−π, π].
    pub phase_rad: f64,
}

/// The least-squares fit of a trace.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fit {
    /// The trace file.
    pub path: PathBuf,
    /// SHA-256 of the trace file.
    pub sha256: String,
    /// Points of the trace.
    pub points: usize,
    /// Mean r₀ [m].
    pub mean_m: f64,
    /// Orders 1…M.
    pub harmonics: Vec<Harmonic>,
    /// RMS of the residual r_i − fit(θ_i) [m].
    pub residual_rms_m: f64,
    /// Largest |residual| [m].
    pub residual_max_m: f64,
    /// Total indicated runout of the trace, max r_i − min r_i [m].
    pub trace_tir_m: f64,
    /// Peak-to-peak of the fitted curve over the revolution (sampled at
    /// 64·M points) [m].
    pub fit_tir_m: f64,
    /// The trace (angle [rad], runout [m]), for the chart.
    #[serde(skip)]
    pub trace: Vec<(f64, f64)>,
}

impl Fit {
    /// The fitted runout at θ [rad] [m].
    pub fn at(&self, theta: f64) -> f64 {
        self.mean_m
            + self
                .harmonics
                .iter()
                .map(|h| h.amplitude_m * (h.order as f64 * theta + h.phase_rad).sin())
                .sum::<f64>()
    }
}

/// The units a trace's header may name.
const ANGLES: Units = &[("angle_deg", PI / 180.0), ("angle_rad", 1.0)];
const RUNOUTS: Units = &[("runout_mm", 1e-3), ("runout_um", 1e-6), ("runout_m", 1.0)];

/// Parse a trace: a header `angle_deg|angle_rad, runout_mm|runout_um|runout_m`,
/// then one revolution of rows, angles strictly increasing within
/// [0°, 360°). Errors name the file and the row.
pub fn parse(text: &str, path: &Path) -> Result<Trace> {
    let cols = columns::parse(text, path, [ANGLES, RUNOUTS], ["angle", "runout"])?;
    for (i, &a) in cols.first.iter().enumerate() {
        let (line, l) = &cols.rows[i];
        let bad = |allowed: &str| columns::bad_row(path, format!("line {line}"), l.clone(), allowed.into());
        if !(0.0..2.0 * PI - 1e-12).contains(&a) {
            return Err(bad(
                "an angle within one revolution, from 0 up to (not including) 360° (2π rad)",
            ));
        }
        if i > 0 && a <= cols.first[i - 1] {
            return Err(bad(
                "angles strictly increasing: sort the trace by angle and remove repeated angles",
            ));
        }
    }
    Ok(Trace {
        path: path.to_path_buf(),
        angle_rad: cols.first,
        runout_m: cols.second,
        sha256: String::new(),
    })
}

/// The widest gap between neighbouring angles of the trace, the wrap from
/// the last back to the first included [rad].
pub fn widest_gap(angles: &[f64]) -> f64 {
    let inner = angles.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    match (angles.first(), angles.last()) {
        (Some(&a), Some(&b)) => inner.max(a + 2.0 * PI - b),
        _ => 2.0 * PI,
    }
}

/// Fit orders 1…`orders` to `trace` by least squares (`field` names the
/// study key in errors). The trace must resolve the highest order: at
/// least 4M + 1 points and no gap wider than half its period, 180°/M.
pub fn fit(trace: &Trace, orders: u32, field: &str) -> Result<Fit> {
    let n = trace.angle_rad.len();
    let m = orders as usize;
    let bad = |value: String, allowed: String| Error::Invalid {
        path: trace.path.clone(),
        field: field.into(),
        value,
        allowed,
    };
    if n < 4 * m + 1 {
        return Err(bad(
            format!("{n} points"),
            format!(
                "at least 4M + 1 = {} points over the revolution to fit orders 1…{m}",
                4 * m + 1
            ),
        ));
    }
    let gap = widest_gap(&trace.angle_rad);
    if gap > PI / m as f64 + 1e-9 {
        let after = trace
            .angle_rad
            .windows(2)
            .find(|w| (w[1] - w[0] - gap).abs() < 1e-12)
            .map_or(trace.angle_rad[n - 1], |w| w[0]);
        return Err(bad(
            format!("a gap of {:.2}° after {:.2}°", gap.to_degrees(), after.to_degrees()),
            format!(
                "no gap wider than half the period of order {m}, {:.2}°: measure the whole revolution",
                180.0 / m as f64
            ),
        ));
    }
    // Columns: 1, then sin mθ and cos mθ for each order.
    let a = DMatrix::from_fn(n, 2 * m + 1, |i, j| {
        let th = trace.angle_rad[i];
        match j {
            0 => 1.0,
            j => {
                let k = j.div_ceil(2) as f64;
                if j % 2 == 1 { (k * th).sin() } else { (k * th).cos() }
            }
        }
    });
    let b = DVector::from_column_slice(&trace.runout_m);
    let x = a.clone().svd(true, true).solve(&b, 1e-12).map_err(|e| {
        bad(
            format!("{n} points"),
            format!("a trace the least-squares fit can solve: {e}"),
        )
    })?;
    let residual = &b - &a * &x;
    let harmonics = (1..=m)
        .map(|k| {
            // B sin(kθ + φ) = B cos φ sin kθ + B sin φ cos kθ
            let (s, c) = (x[2 * k - 1], x[2 * k]);
            Harmonic {
                order: k as u32,
                amplitude_m: s.hypot(c),
                phase_rad: c.atan2(s),
            }
        })
        .collect();
    let (lo, hi) = trace
        .runout_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &r| (l.min(r), h.max(r)));
    let mut out = Fit {
        path: trace.path.clone(),
        sha256: trace.sha256.clone(),
        points: n,
        mean_m: x[0],
        harmonics,
        residual_rms_m: (residual.norm_squared() / n as f64).sqrt(),
        residual_max_m: residual.amax(),
        trace_tir_m: hi - lo,
        fit_tir_m: 0.0,
        trace: trace
            .angle_rad
            .iter()
            .copied()
            .zip(trace.runout_m.iter().copied())
            .collect(),
    };
    let samples = 64 * m;
    let (flo, fhi) = (0..samples)
        .map(|i| out.at(2.0 * PI * i as f64 / samples as f64))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), r| (l.min(r), h.max(r)));
    out.fit_tir_m = fhi - flo;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trace(points: usize, f: impl Fn(f64) -> f64) -> Trace {
        let angle_rad: Vec<f64> = (0..points).map(|i| 2.0 * PI * i as f64 / points as f64).collect();
        Trace {
            path: "t.csv".into(),
            runout_m: angle_rad.iter().map(|&a| f(a)).collect(),
            angle_rad,
            sha256: String::new(),
        }
    }

    #[test]
    fn an_exact_trace_is_fitted_exactly() {
        let t = trace(72, |a| {
            0.4e-3 + 1.0e-3 * (a + 0.3).sin() + 0.5e-3 * (2.0 * a - 1.0).sin()
        });
        let f = fit(&t, 3, "excitation.runout_trace").unwrap();
        assert!((f.mean_m - 0.4e-3).abs() < 1e-15);
        assert!((f.harmonics[0].amplitude_m - 1.0e-3).abs() < 1e-15);
        assert!((f.harmonics[0].phase_rad - 0.3).abs() < 1e-12);
        assert!((f.harmonics[1].amplitude_m - 0.5e-3).abs() < 1e-15);
        assert!((f.harmonics[1].phase_rad + 1.0).abs() < 1e-12);
        assert!(f.harmonics[2].amplitude_m < 1e-15);
        assert!(f.residual_rms_m < 1e-15);
    }

    #[test]
    fn the_header_sets_the_units_and_bad_rows_are_named() {
        let t = parse(
            "# gauge at the groove\nangle_deg, runout_um\n0, 100\n90, 0\n180, -100\n270, 0\n",
            Path::new("r.csv"),
        )
        .unwrap();
        assert!((t.angle_rad[1] - PI / 2.0).abs() < 1e-15);
        assert!((t.runout_m[0] - 1e-4).abs() < 1e-18);
        // a byte-order mark (as spreadsheets write) is skipped
        let bom = parse("\u{feff}angle_rad,runout_m\n0,1\n", Path::new("r.csv")).unwrap();
        assert_eq!(bom.runout_m, vec![1.0]);
        let err = |text: &str| parse(text, Path::new("r.csv")).unwrap_err().to_string();
        let e = err("angle_deg,runout_in\n0,1\n");
        assert!(
            e.contains("r.csv") && e.contains("column 2") && e.contains("runout_in") && e.contains("`runout_mm`"),
            "{e}"
        );
        let e = err("angle_deg,runout_mm\n0,1\n20,2\n10,3\n");
        assert!(e.contains("line 4") && e.contains("strictly increasing"), "{e}");
        let e = err("angle_deg,runout_mm\n0,1\n360,2\n");
        assert!(e.contains("line 3") && e.contains("one revolution"), "{e}");
        let e = err("angle_deg,runout_mm\n0,1\n10,x\n");
        assert!(e.contains("line 3") && e.contains("finite"), "{e}");
        let e = err("");
        assert!(e.contains("header"), "{e}");
    }

    #[test]
    fn a_trace_too_short_or_with_a_gap_is_refused() {
        let short = trace(12, |a| a.sin());
        let e = fit(&short, 3, "excitation.runout_trace").unwrap_err().to_string();
        assert!(e.contains("12 points") && e.contains("13 points"), "{e}");
        // 5° steps with 60°…130° left out: a gap of 80° after 55°
        let mut gappy = trace(72, |a| a.sin());
        let keep: Vec<bool> = gappy
            .angle_rad
            .iter()
            .map(|a| !(59.0..131.0).contains(&a.to_degrees()))
            .collect();
        let mut k = keep.iter();
        gappy.runout_m.retain(|_| *k.next().unwrap());
        let mut k = keep.iter();
        gappy.angle_rad.retain(|_| *k.next().unwrap());
        let e = fit(&gappy, 3, "excitation.runout_trace").unwrap_err().to_string();
        assert!(e.contains("gap of 80.00° after 55.00°") && e.contains("60.00°"), "{e}");
        // the gap across the end of the turn: 0…290° in 5° steps
        let mut wrap = trace(72, |a| a.sin());
        let n = wrap.angle_rad.iter().filter(|a| a.to_degrees() < 291.0).count();
        wrap.angle_rad.truncate(n);
        wrap.runout_m.truncate(n);
        let e = fit(&wrap, 3, "excitation.runout_trace").unwrap_err().to_string();
        assert!(e.contains("gap of 70.00° after 290.00°"), "{e}");
    }
}
