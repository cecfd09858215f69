//! `hoist optimize`: so far the sheave-tolerance specification of issue 5
//! (item 5). Per-order gains over the operating load range come from a
//! load sweep at 1 mm per order; clarabel finds the largest admissible
//! tolerances B_m for each threshold (`optimize::tolerance`); a time-domain
//! run under the combined excitation at the binding loads confirms them.
//! Writes `optimization.json` and `tolerance_gains.csv`.

use super::Outcome;
use crate::error::{Error, Result};
use crate::model::excitation::Order;
use crate::optimize::tolerance::{Status, admissible_tolerances};
use crate::output::{Csv, write_atomic};
use crate::solve::{Case, simulate_cycle};
use crate::study::{self, HoistKind};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Output folder; default: reports/<study name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Amplitude thresholds [mm] to specify tolerances for (repeatable);
    /// default: the study's `criteria.amplitude_threshold_mm`.
    #[arg(long = "threshold-mm")]
    pub thresholds_mm: Vec<f64>,
    /// Largest tolerance worth specifying per order [mm] (a manufacturing limit).
    #[arg(long, default_value_t = 10.0)]
    pub max_tolerance_mm: f64,
    /// Smallest tolerance that can be made per order [mm].
    #[arg(long, default_value_t = 0.01)]
    pub min_tolerance_mm: f64,
    /// Also search the smallest added conveyance preload [kg] up to this
    /// bound that keeps the worst case over the operating loads under each
    /// threshold (coarse parallel scan, then argmin's Brent root finder).
    #[arg(long)]
    pub preload_to_kg: Option<f64>,
    /// Coarse step of the preload scan [kg].
    #[arg(long, default_value_t = 1000.0)]
    pub preload_step_kg: f64,
    /// Resolution of the refined preload [kg].
    #[arg(long, default_value_t = 10.0)]
    pub preload_tol_kg: f64,
    /// Orders the preload criterion covers (repeatable); default: every
    /// order of the study alone and all together.
    #[arg(long = "order")]
    pub orders: Vec<u32>,
}

pub fn run(args: &Args, quiet: bool) -> Result<Outcome> {
    let base = study::load(&args.study)?;
    if base.kind == HoistKind::DrumWinder {
        return Err(Error::Usage {
            option: "STUDY".into(),
            value: args.study.display().to_string(),
            allowed: "a friction-hoist study: the tolerance specification uses the catenary load sweep (drum winders: see the admissible B in `hoist run`)".into(),
        });
    }
    let mut thresholds = Vec::new();
    for &t in &args.thresholds_mm {
        thresholds.push(super::non_negative_arg("--threshold-mm", t)?);
    }
    if thresholds.is_empty() {
        thresholds.push(base.amplitude_threshold * 1e3);
    }
    if thresholds.contains(&0.0) {
        return Err(Error::Usage {
            option: "--threshold-mm".into(),
            value: "0".into(),
            allowed: "must be > 0".into(),
        });
    }
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("reports").join(&base.name));
    let lo_b = super::non_negative_arg("--min-tolerance-mm", args.min_tolerance_mm)?;
    let hi_b = super::non_negative_arg("--max-tolerance-mm", args.max_tolerance_mm)?;
    if !(lo_b > 0.0 && hi_b >= lo_b) {
        return Err(Error::Usage {
            option: "--max-tolerance-mm".into(),
            value: format!("{hi_b} (with --min-tolerance-mm {lo_b})"),
            allowed: "0 < --min-tolerance-mm ≤ --max-tolerance-mm".into(),
        });
    }
    let bounds_mm = (lo_b, hi_b);

    // 1. gains: each order alone at 1 mm over the operating load range
    let orders: Vec<u32> = base.active_orders().iter().map(|o| o.m).collect();
    let mut s = base.clone();
    let (lo, hi) = base.payload_range;
    let step = base
        .sweep
        .loads
        .get(1)
        .map_or((hi - lo) / 100.0, |l| l - base.sweep.loads[0]);
    let count = if hi > lo && step > 0.0 {
        ((hi - lo) / step + 1e-9).floor() as usize + 1
    } else {
        1
    };
    s.sweep.loads = (0..count).map(|i| lo + i as f64 * step).collect();
    s.sweep.orders = orders.clone();
    s.sweep.amplitudes = vec![1e-3];
    s.sweep.combined = false;
    let bar = super::progress::Bar::new(quiet);
    let rows = crate::sweep::load::run(&s, true, &bar);
    let loads = s.sweep.loads.clone();
    let mut gains = vec![vec![f64::NAN; orders.len()]; loads.len()];
    let mut failed = Vec::new();
    for r in &rows {
        let (Some(k), Some(j)) = (
            loads.iter().position(|l| (l - r.load_kg).abs() < 1e-9),
            orders.iter().position(|m| m.to_string() == r.order),
        ) else {
            continue;
        };
        match r.max_abs_midspan_mm {
            Some(v) => gains[k][j] = v / (r.amplitude_mm),
            None => failed.push(format!("{} kg order {}: {}", r.load_kg, r.order, r.status)),
        }
    }
    if !failed.is_empty() {
        return Err(Error::Simulation {
            time_s: f64::NAN,
            reason: format!("gain sweep cases failed: {}", failed.join("; ")),
        });
    }
    let mut cols = vec!["load_kg".to_string()];
    cols.extend(orders.iter().map(|m| format!("gain_order{m}_mm_per_mm")));
    let refs: Vec<&str> = cols.iter().map(String::as_str).collect();
    let mut csv = Csv::new(&refs);
    for (l, g) in loads.iter().zip(&gains) {
        let mut row = vec![l.to_string()];
        row.extend(g.iter().map(|v| format!("{v:.6}")));
        csv.row(&row);
    }
    csv.write(&dir.join("tolerance_gains.csv"))?;

    // 2. tolerances per threshold, 3. confirmation under the combined excitation
    let weights = vec![1.0; orders.len()];
    let bounds = vec![bounds_mm; orders.len()];
    let mut results = Vec::new();
    let mut all_solved = true;
    for &thr in &thresholds {
        let plan = admissible_tolerances(&gains, thr, &weights, &bounds);
        let mut confirm = Vec::new();
        if plan.status == Status::Solved {
            let mut check_loads: Vec<usize> = plan.binding_loads.clone();
            check_loads.truncate(5);
            for k in check_loads {
                let case = Case {
                    payload: loads[k],
                    orders: orders
                        .iter()
                        .zip(&plan.tolerances)
                        .map(|(&m, b)| Order { m, amplitude: b * 1e-3 })
                        .collect(),
                };
                let r = simulate_cycle(&s, &case, false)?;
                confirm.push(serde_json::json!({
                    "load_kg": loads[k],
                    "combined_max_mm": r.max_abs_midspan * 1e3,
                    "within_threshold": r.max_abs_midspan * 1e3 <= thr * (1.0 + 1e-6),
                }));
            }
        } else {
            all_solved = false;
        }
        if !quiet {
            match plan.status {
                Status::Solved => eprintln!(
                    "threshold {thr} mm: tolerances {} mm; binding loads {:?} kg",
                    plan.tolerances
                        .iter()
                        .zip(&orders)
                        .map(|(b, m)| format!("B{m} = {b:.3}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    plan.binding_loads.iter().map(|&k| loads[k]).collect::<Vec<_>>()
                ),
                ref other => eprintln!("threshold {thr} mm: {other:?}"),
            }
        }
        results.push(serde_json::json!({
            "threshold_mm": thr,
            "status": plan.status,
            "tolerances_mm": orders.iter().zip(&plan.tolerances).map(|(m, b)| serde_json::json!({"order": m, "tolerance_mm": b})).collect::<Vec<_>>(),
            "binding_loads_kg": plan.binding_loads.iter().map(|&k| loads[k]).collect::<Vec<_>>(),
            "at_upper_bound": plan.tolerances.iter().map(|b| *b >= bounds_mm.1 * (1.0 - 1e-6)).collect::<Vec<_>>(),
            "worst_bound_mm": plan.worst_bound,
            "confirmation": confirm,
        }));
    }
    // 4. preload search
    let mut preload_results = Vec::new();
    if let Some(to) = args.preload_to_kg {
        let to = super::non_negative_arg("--preload-to-kg", to)?;
        let step = super::non_negative_arg("--preload-step-kg", args.preload_step_kg)?;
        let tol = super::non_negative_arg("--preload-tol-kg", args.preload_tol_kg)?;
        if step <= 0.0 || tol <= 0.0 {
            return Err(Error::Usage {
                option: "--preload-step-kg / --preload-tol-kg".into(),
                value: format!("{step} / {tol}"),
                allowed: "must be > 0".into(),
            });
        }
        let crit_orders: Vec<u32> = if args.orders.is_empty() {
            orders.clone()
        } else {
            args.orders.clone()
        };
        if let Some(m) = crit_orders.iter().find(|m| !orders.contains(m)) {
            return Err(Error::Usage {
                option: "--order".into(),
                value: m.to_string(),
                allowed: format!("one of the study's orders with an amplitude: {orders:?}"),
            });
        }
        let amplitude = base.active_orders().iter().map(|o| o.amplitude).fold(0.0, f64::max);
        let mut eval_study = s.clone();
        eval_study.sweep.orders = crit_orders.clone();
        eval_study.sweep.amplitudes = vec![amplitude];
        eval_study.sweep.combined = args.orders.is_empty() && crit_orders.len() > 1;
        // Evaluations are shared between thresholds (the curve is the same).
        let memo: std::sync::Mutex<std::collections::HashMap<u64, f64>> = Default::default();
        let worst = |p: f64| -> Result<f64> {
            if let Some(&w) = memo.lock().ok().and_then(|m| m.get(&p.to_bits()).copied()).as_ref() {
                return Ok(w);
            }
            let w = crate::optimize::preload::worst_case(&eval_study, p)?;
            if let Ok(mut m) = memo.lock() {
                m.insert(p.to_bits(), w);
            }
            Ok(w)
        };
        let count = (to / step + 1e-9).floor() as usize + 1;
        let grid: Vec<f64> = (0..count).map(|i| i as f64 * step).collect();
        let tension = |p: f64| -> f64 {
            let mut t = eval_study.clone();
            t.ropes.conveyance_mass += p;
            let b = t.profile.boundaries();
            let mut m: f64 = 0.0;
            for k in 0..3 {
                for tb in [b[k], b[k + 1]] {
                    m = m.max(t.ropes.top_tension(t.payload_range.1, &t.profile.in_stage(k, tb)));
                }
            }
            m
        };
        for &thr in &thresholds {
            let started = std::time::Instant::now();
            let out = crate::optimize::preload::search(&grid, thr, tol, &worst)?;
            let wall = started.elapsed().as_secs_f64();
            if !quiet {
                eprintln!(
                    "threshold {thr} mm, orders {crit_orders:?}: preload {:?} ({:?}), worst {:?} mm, {} evaluations, {wall:.1} s",
                    out.preload_kg,
                    out.status,
                    out.worst_mm,
                    out.curve.len()
                );
            }
            let mut curve = Csv::new(&["added_preload_kg", "worst_case_mm", "max_rope_tension_kn"]);
            for &(p, w) in &out.curve {
                curve.row(&[format!("{p}"), format!("{w:.4}"), format!("{:.3}", tension(p) / 1e3)]);
            }
            curve.write(&dir.join(format!("preload_curve_{}mm.csv", crate::output::num(thr))))?;
            let tensions: Vec<(f64, f64)> = out.curve.iter().map(|&(p, _)| (p, tension(p) / 1e3)).collect();
            crate::chart::write(
                &crate::chart::figures::preload_curve(&out.curve, &tensions, thr, out.preload_kg),
                &dir,
                &format!("preload_curve_{}mm", crate::output::num(thr)),
            )?;
            preload_results.push(serde_json::json!({
                "threshold_mm": thr,
                "orders": crit_orders,
                "combined": eval_study.sweep.combined,
                "amplitude_mm": amplitude * 1e3,
                "status": out.status,
                "added_preload_kg": out.preload_kg,
                "worst_case_mm": out.worst_mm,
                "amplitude_margin_mm": out.margin_mm,
                "max_rope_tension_kn_before": tension(0.0) / 1e3,
                "max_rope_tension_kn_after": out.preload_kg.map(|p| tension(p) / 1e3),
                "evaluations": out.curve.len(),
                "wall_s": wall,
                "curve": out.curve,
            }));
            if out.status == crate::optimize::preload::PreloadStatus::InfeasibleWithinBounds {
                all_solved = false;
            }
        }
    }

    let json = serde_json::json!({
        "engine_version": env!("CARGO_PKG_VERSION"),
        "study": base.name,
        "study_file": base.source.display().to_string(),
        "problem": "tolerance specification: maximise Σ_m log B_m s.t. Σ_m g_m(load)·B_m ≤ threshold at every load of the operating range (clarabel, exponential cone)",
        "bounds_mm": [bounds_mm.0, bounds_mm.1],
        "loads_kg": [loads.first(), loads.last()],
        "load_count": loads.len(),
        "orders": orders,
        "results": results,
        "preload": preload_results,
    });
    write_atomic(
        &dir.join("optimization.json"),
        serde_json::to_string_pretty(&json).expect("json").as_bytes(),
    )?;
    if !quiet {
        eprintln!("written {}", dir.join("optimization.json").display());
    }
    Ok(if all_solved {
        Outcome::Pass
    } else {
        Outcome::CriterionFails
    })
}
