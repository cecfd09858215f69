//! `hoist optimize` (issue 5): for each amplitude threshold
//! 1. the rope-tension criteria of the baseline (`limits`), with both
//!    readings of a permitted static tension;
//! 2. the sheave-tolerance specification: per-order gains over the operating
//!    load range from a load sweep at 1 mm per order, the largest admissible
//!    tolerances B_m by clarabel (`optimize::tolerance`), confirmed by a
//!    time-domain run under the combined excitation at the binding loads;
//! 3. with a preload range: the smallest added preload that passes the
//!    amplitude criterion (`optimize::preload`), then checked against the
//!    tension criteria;
//! 4. with a catenary-length or speed range in `[design]`: the
//!    multi-variable design (`optimize::design`) and its contour chart.
//!
//! Writes `optimization.json` (statuses as values, constraint margins and
//! the iteration histories), `tolerance_gains.csv`, the preload curves and
//! the design history and contour charts.

use super::Outcome;
use crate::error::{Error, Result};
use crate::model::excitation::Order;
use crate::optimize::design::Variable;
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
    /// Largest tolerance worth specifying per order [mm] (a manufacturing
    /// limit); default: `design.tolerance_mm[1]`, else 10.
    #[arg(long)]
    pub max_tolerance_mm: Option<f64>,
    /// Smallest tolerance that can be made per order [mm]; default:
    /// `design.tolerance_mm[0]`, else 0.01.
    #[arg(long)]
    pub min_tolerance_mm: Option<f64>,
    /// Also search the smallest added conveyance preload [kg] from 0 up to
    /// this bound that keeps the worst case over the operating loads under
    /// each threshold (coarse parallel scan, then argmin's Brent root
    /// finder); default: `design.added_preload_kg`.
    #[arg(long)]
    pub preload_to_kg: Option<f64>,
    /// Coarse step of the preload scan [kg]; default: `design.preload_step_kg`, else 1000.
    #[arg(long)]
    pub preload_step_kg: Option<f64>,
    /// Resolution of the refined preload [kg]; default: `design.preload_tolerance_kg`, else 10.
    #[arg(long)]
    pub preload_tol_kg: Option<f64>,
    /// Orders the amplitude criterion of the preload and design searches
    /// covers (repeatable); default: `design.orders`, else every order of
    /// the study alone and all together.
    #[arg(long = "order")]
    pub orders: Vec<u32>,
    /// Skip the multi-variable design even if `[design]` gives a catenary
    /// length or speed range.
    #[arg(long)]
    pub no_design: bool,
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
        thresholds.extend(base.design.thresholds.iter().map(|&t| crate::output::mm_of(t)));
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
    let design = &base.design;
    let lo_b = super::non_negative_arg(
        "--min-tolerance-mm",
        args.min_tolerance_mm.unwrap_or(design.tolerance_range.0 * 1e3),
    )?;
    let hi_b = super::non_negative_arg(
        "--max-tolerance-mm",
        args.max_tolerance_mm.unwrap_or(design.tolerance_range.1 * 1e3),
    )?;
    if !(lo_b > 0.0 && hi_b >= lo_b) {
        return Err(Error::Usage {
            option: "--max-tolerance-mm".into(),
            value: format!("{hi_b} (with --min-tolerance-mm {lo_b})"),
            allowed: "0 < --min-tolerance-mm ≤ --max-tolerance-mm".into(),
        });
    }
    let bounds_mm = (lo_b, hi_b);
    let crit_orders: Vec<u32> = if !args.orders.is_empty() {
        args.orders.clone()
    } else {
        design.orders.clone()
    };
    let all_orders: Vec<u32> = base.active_orders().iter().map(|o| o.m).collect();
    if let Some(m) = crit_orders.iter().find(|m| !all_orders.contains(m)) {
        return Err(Error::Usage {
            option: "--order".into(),
            value: m.to_string(),
            allowed: format!("one of the study's orders with an amplitude: {all_orders:?}"),
        });
    }
    let tension_json = tension_section(&base);
    let mut all_solved = crate::limits::check(&base, 0.0).passes();

    // 1. gains: each order alone at 1 mm over the operating load range
    let orders: Vec<u32> = base.active_orders().iter().map(|o| o.m).collect();
    let mut s = operating_study(&base);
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
                        .map(|(&m, b)| Order::new(m, b * 1e-3))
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
    let preload_range = match args.preload_to_kg {
        Some(to) => Some((0.0, super::non_negative_arg("--preload-to-kg", to)?)),
        None => design.preload_range,
    };
    let mut preload_settings = None;
    if let Some(range) = preload_range {
        let step = super::non_negative_arg("--preload-step-kg", args.preload_step_kg.unwrap_or(design.preload_step))?;
        let tol = super::non_negative_arg(
            "--preload-tol-kg",
            args.preload_tol_kg.unwrap_or(design.preload_tolerance),
        )?;
        if step <= 0.0 || tol <= 0.0 {
            return Err(Error::Usage {
                option: "--preload-step-kg / --preload-tol-kg".into(),
                value: format!("{step} / {tol}"),
                allowed: "must be > 0".into(),
            });
        }
        let points = (range.1 - range.0) / step;
        if points > MAX_PRELOAD_POINTS as f64 {
            return Err(Error::Usage {
                option: "--preload-step-kg".into(),
                value: format!("{step} (with a preload range of {} – {} kg)", range.0, range.1),
                allowed: format!(
                    "the coarse scan would need {:.0} load sweeps; at most {MAX_PRELOAD_POINTS}: give a larger step (the refinement resolves to --preload-tol-kg)",
                    points.ceil() + 1.0
                ),
            });
        }
        preload_settings = Some(PreloadSettings { range, step, tol });
    }
    let steps = design_steps(
        &base,
        &s,
        &thresholds,
        &crit_orders,
        preload_settings,
        !args.no_design,
        &dir,
        quiet,
    )?;
    all_solved &= steps.passes;
    let (preload_results, design_results, space) = (steps.preload, steps.design, steps.space);

    let json = serde_json::json!({
        "engine_version": env!("CARGO_PKG_VERSION"),
        "study": base.name,
        "study_file": base.source.display().to_string(),
        "problem": "tolerance specification: maximise Σ_m log B_m s.t. Σ_m g_m(load)·B_m ≤ threshold at every load of the operating range (clarabel, exponential cone)",
        "bounds_mm": [bounds_mm.0, bounds_mm.1],
        "loads_kg": [loads.first(), loads.last()],
        "load_count": loads.len(),
        "orders": orders,
        "tension": tension_json,
        "results": results,
        "preload": preload_results,
        "design_space": space,
        "design_cost": {
            "formula": "J = w_p·Δp/1000 kg + w_L·|ΔL_c| + w_v·max(0, v₀ − v)",
            "weights": design.cost,
        },
        "design": design_results,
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

/// The study whose load sweep is the amplitude criterion: the given orders
/// (default: all alone and together) at the study's largest amplitude.
pub(super) fn criterion_study(s: &crate::study::Study, orders: &[u32]) -> crate::study::Study {
    let all: Vec<u32> = s.active_orders().iter().map(|o| o.m).collect();
    let amplitude = s.active_orders().iter().map(|o| o.amplitude).fold(0.0, f64::max);
    let mut t = s.clone();
    t.sweep.orders = if orders.is_empty() {
        all.clone()
    } else {
        orders.to_vec()
    };
    t.sweep.amplitudes = vec![amplitude];
    t.sweep.combined = orders.is_empty() && all.len() > 1;
    t
}

/// The baseline's rope-tension check and, if a permitted static tension is
/// set, both of its readings (physics.md §2.4).
pub(super) fn tension_section(study: &crate::study::Study) -> serde_json::Value {
    let c = crate::limits::check(study, 0.0);
    let readings = study
        .limits
        .permitted_static_tension
        .map(|(limit, reading)| (crate::limits::both_readings(&c, limit), reading));
    serde_json::json!({
        "baseline": c,
        "limits": study.limits,
        "permitted_static_tension_readings": readings.as_ref().map(|r| &r.0),
        "permitted_static_tension_checked_as": readings.map(|r| r.1),
    })
}

/// Per-rope tension limits to draw on the preload chart [kN].
fn tension_lines(study: &crate::study::Study) -> Vec<crate::chart::RefLine> {
    use crate::limits::{SafetySource, StaticReading};
    let l = &study.limits;
    let mut lines = Vec::new();
    let required = crate::limits::check(study, 0.0).required_safety_factor;
    if let (Some(fb), Some(src), Some(n)) = (l.minimum_breaking_force, &l.safety, required) {
        let name = match src {
            SafetySource::Rule(r) => format!("rule {}{}", r.id, if r.verified { "" } else { ", UNVERIFIED" }),
            SafetySource::Given { .. } => "study file".to_string(),
        };
        lines.push(crate::chart::RefLine {
            at: fb / n / 1e3,
            label: format!("F_b/n = {:.0} kN ({name})", fb / n / 1e3),
        });
    }
    if let Some((limit, reading)) = l.permitted_static_tension {
        if matches!(reading, StaticReading::PerRope | StaticReading::Both) {
            lines.push(crate::chart::RefLine {
                at: limit / 1e3,
                label: format!("permitted {:.0} kN (per-rope reading)", limit / 1e3),
            });
        }
        if matches!(reading, StaticReading::SideTotal | StaticReading::Both) {
            let n = f64::from(study.ropes.head_ropes);
            lines.push(crate::chart::RefLine {
                at: limit / n / 1e3,
                label: format!("permitted {:.0} kN side total ÷ {n} ropes (static)", limit / 1e3),
            });
        }
    }
    lines
}

/// The preload search of one criterion study, evaluations shared between thresholds.
struct PreloadRun<'a> {
    study: &'a crate::study::Study,
    range: (f64, f64),
    step: f64,
    tol: f64,
    memo: std::sync::Mutex<std::collections::HashMap<u64, f64>>,
}

impl PreloadRun<'_> {
    fn worst(&self, p: f64) -> Result<f64> {
        if let Some(w) = self.memo.lock().ok().and_then(|m| m.get(&p.to_bits()).copied()) {
            return Ok(w);
        }
        let w = crate::optimize::preload::worst_case(self.study, p)?;
        if let Ok(mut m) = self.memo.lock() {
            m.insert(p.to_bits(), w);
        }
        Ok(w)
    }

    /// Search at one threshold [mm], write the curve CSV and chart; the
    /// JSON entry and whether it passes every criterion.
    fn run(&self, thr: f64, dir: &Path, quiet: bool) -> Result<(serde_json::Value, bool)> {
        use crate::optimize::preload::PreloadStatus;
        let (lo, hi) = self.range;
        let count = ((hi - lo) / self.step + 1e-9).floor() as usize + 1;
        let mut grid: Vec<f64> = (0..count).map(|i| lo + i as f64 * self.step).collect();
        if grid.last().is_some_and(|&g| g < hi) {
            grid.push(hi);
        }
        let started = std::time::Instant::now();
        let out = crate::optimize::preload::search(&grid, thr, self.tol, &|p| self.worst(p))?;
        let wall = started.elapsed().as_secs_f64();
        let check = |p: f64| crate::limits::check(self.study, p);
        // Tensions grow with the preload: if the smallest amplitude-feasible
        // preload breaks a tension criterion, every larger one does too.
        let at = out.preload_kg.map(check);
        let violated = at.as_ref().and_then(|c| c.violated().cloned());
        let status = match (&out.status, &violated) {
            (_, Some(_)) => PreloadStatus::InfeasibleWithinBounds,
            (s, None) => *s,
        };
        let binding = match (&violated, out.status) {
            (Some(c), _) => Some(format!(
                "{}: {:.3} vs limit {:.3} {} at +{} kg",
                c.name,
                c.value,
                c.limit,
                c.unit,
                out.preload_kg.unwrap_or(0.0)
            )),
            (None, PreloadStatus::InfeasibleWithinBounds) => Some(format!(
                "amplitude: worst {:.2} mm > {thr} mm at every preload up to {hi} kg",
                out.curve.iter().map(|c| c.1).fold(f64::INFINITY, f64::min)
            )),
            _ => None,
        };
        if !quiet {
            eprintln!(
                "threshold {thr} mm, orders {:?}: preload {:?} ({status:?}), worst {:?} mm, {} evaluations, {wall:.1} s{}",
                self.study.sweep.orders,
                out.preload_kg,
                out.worst_mm,
                out.curve.len(),
                binding.as_ref().map(|b| format!("; binding {b}")).unwrap_or_default()
            );
        }
        let checks: Vec<_> = out.curve.iter().map(|&(p, _)| check(p)).collect();
        let mut csv = Csv::new(&[
            "added_preload_kg",
            "worst_case_mm",
            "max_rope_tension_kn",
            "max_static_rope_tension_kn",
            "side_static_total_kn",
            "tension_criteria_pass",
        ]);
        for (&(p, w), c) in out.curve.iter().zip(&checks) {
            csv.row(&[
                format!("{p}"),
                format!("{w:.4}"),
                format!("{:.3}", c.max_rope_tension_n / 1e3),
                format!("{:.3}", c.max_static_rope_tension_n / 1e3),
                format!("{:.3}", c.side_static_total_n / 1e3),
                c.passes().to_string(),
            ]);
        }
        let stem = format!("preload_curve_{}mm", crate::output::num(thr));
        csv.write(&dir.join(format!("{stem}.csv")))?;
        let kn = |f: fn(&crate::limits::TensionCheck) -> f64| -> Vec<(f64, f64)> {
            out.curve
                .iter()
                .zip(&checks)
                .map(|(&(p, _), c)| (p, f(c) / 1e3))
                .collect()
        };
        crate::chart::write(
            &crate::chart::figures::preload_curve(
                &out.curve,
                &kn(|c| c.max_rope_tension_n),
                &kn(|c| c.max_static_rope_tension_n),
                &tension_lines(self.study),
                thr,
                out.preload_kg,
            ),
            dir,
            &stem,
        )?;
        let passes = status != PreloadStatus::InfeasibleWithinBounds;
        let j = serde_json::json!({
            "threshold_mm": thr,
            "orders": self.study.sweep.orders,
            "combined": self.study.sweep.combined,
            "amplitude_mm": self.study.sweep.amplitudes[0] * 1e3,
            "bounds_kg": [lo, hi],
            "status": status,
            "amplitude_status": out.status,
            "binding_constraint": binding,
            "added_preload_kg": out.preload_kg,
            "worst_case_mm": out.worst_mm,
            "amplitude_margin_mm": out.margin_mm,
            "max_rope_tension_kn_before": check(0.0).max_rope_tension_n / 1e3,
            "max_rope_tension_kn_after": at.as_ref().map(|c| c.max_rope_tension_n / 1e3),
            "tension_before": check(0.0),
            "tension_after": at,
            "evaluations": out.curve.len(),
            "wall_s": wall,
            "curve": out.curve,
            "history": out.history.iter().map(|&(p, w)| serde_json::json!({"added_preload_kg": p, "worst_case_mm": w})).collect::<Vec<_>>(),
        });
        Ok((j, passes))
    }
}

/// The multi-variable design at one threshold [mm]: the contour grid over
/// the first two variables, Nelder–Mead from its cheapest feasible point,
/// the history CSV and the contour chart.
fn design_run(
    space: &crate::optimize::design::Space,
    design: &crate::study::DesignSpec,
    thr: f64,
    eval: &(dyn Fn(crate::optimize::design::Design) -> crate::optimize::design::Evaluation + Sync),
    dir: &Path,
) -> Result<(serde_json::Value, bool, Option<crate::optimize::design::Design>)> {
    use crate::optimize::design::{self as dz, DesignStatus};
    let n = design.contour_points;
    let vars = &space.variables;
    let (xs, ys, grid, axes) = if vars.len() >= 2 {
        let axes = (vars[0].0, vars[1].0);
        let (xs, ys, g) = dz::grid(space, axes, (vars[0].1, vars[1].1), n, eval);
        (xs, ys, g, Some(axes))
    } else {
        (vec![], vec![], vec![], None)
    };
    let seeds: Vec<dz::Evaluation> = grid.iter().flatten().cloned().collect();
    let out = dz::minimise(space, &design.cost, &seeds, design.max_evaluations, eval);
    let tag = crate::output::num(thr);
    let mut csv = Csv::new(&[
        "evaluation",
        "added_preload_kg",
        "catenary_length_m",
        "max_speed_m_per_s",
        "worst_case_mm",
        "max_rope_tension_kn",
        "cost",
        "violation",
        "feasible",
        "binding",
    ]);
    for (k, e) in out.history.iter().enumerate() {
        csv.row(&[
            k.to_string(),
            format!("{}", e.design.added_preload_kg),
            format!("{}", e.design.catenary_length_m),
            format!("{}", e.design.max_speed_m_per_s),
            e.worst_mm.map_or("".into(), |w| format!("{w:.4}")),
            e.tension
                .as_ref()
                .map_or("".into(), |t| format!("{:.3}", t.max_rope_tension_n / 1e3)),
            format!("{:.6}", e.cost),
            format!("{:.6}", e.violation),
            e.feasible.to_string(),
            e.binding.clone().unwrap_or_default().replace(',', ";"),
        ]);
    }
    csv.write(&dir.join(format!("design_history_{tag}mm.csv")))?;
    if let Some((ax, ay)) = axes {
        let z: Vec<Vec<f64>> = grid
            .iter()
            .map(|col| col.iter().map(|e| e.worst_mm.unwrap_or(f64::NAN)).collect())
            .collect();
        let path: Vec<(f64, f64)> = out.history[seeds.len().min(out.history.len())..]
            .iter()
            .map(|e| (ax.get(&e.design), ay.get(&e.design)))
            .collect();
        let chosen = out.best.as_ref().map(|e| (ax.get(&e.design), ay.get(&e.design)));
        crate::chart::write(
            &crate::chart::figures::design_contour(
                &format!("worst-case amplitude over the operating loads (threshold {tag} mm)"),
                (ax.label(), ay.label()),
                &xs,
                &ys,
                &z,
                thr,
                &path,
                chosen,
            ),
            dir,
            &format!("design_contour_{tag}mm"),
        )?;
    }
    let passes = out.status != DesignStatus::InfeasibleWithinBounds;
    let j = serde_json::json!({
        "threshold_mm": thr,
        "status": out.status,
        "best": out.best,
        "binding_constraint": out.binding,
        "iterations": out.iterations,
        "evaluations": out.history.len(),
        "contour_grid": {"points_per_axis": n, "axes": axes.map(|(a, b)| [a, b]), "x": xs, "y": ys},
        "history": out.history.iter().map(|e| serde_json::json!({
            "design": e.design, "worst_case_mm": e.worst_mm, "cost": e.cost,
            "violation": e.violation, "feasible": e.feasible, "binding": e.binding, "error": e.error,
        })).collect::<Vec<_>>(),
    });
    Ok((j, passes, out.best.map(|e| e.design)))
}

/// Largest coarse preload grid (each point is a full load sweep).
pub(super) const MAX_PRELOAD_POINTS: usize = 1000;

/// The coarse preload scan settings [kg].
pub(super) struct PreloadSettings {
    pub range: (f64, f64),
    pub step: f64,
    pub tol: f64,
}

/// The preload search and the multi-variable design results.
pub(super) struct DesignSteps {
    pub preload: Vec<serde_json::Value>,
    pub design: Vec<serde_json::Value>,
    pub space: crate::optimize::design::Space,
    /// No search ended infeasible and every confirmation held.
    pub passes: bool,
}

/// Steps 3 and 4 of the module doc for each threshold [mm]: the preload
/// search on `fine` (the operating load grid at the sweep step) and, with
/// `run_design` and a catenary-length or speed range, the multi-variable
/// design on the `[design]` load step, confirmed on `fine`.
#[allow(clippy::too_many_arguments)]
pub(super) fn design_steps(
    base: &crate::study::Study,
    fine: &crate::study::Study,
    thresholds: &[f64],
    crit_orders: &[u32],
    preload: Option<PreloadSettings>,
    run_design: bool,
    dir: &Path,
    quiet: bool,
) -> Result<DesignSteps> {
    let mut preload_results = Vec::new();
    let mut all_solved = true;
    let design = &base.design;
    if let Some(PreloadSettings { range, step, tol }) = preload {
        let eval_study = criterion_study(fine, crit_orders);
        let search = PreloadRun {
            study: &eval_study,
            range,
            step,
            tol,
            memo: Default::default(),
        };
        for &thr in thresholds {
            let (j, passes) = search.run(thr, dir, quiet)?;
            all_solved &= passes;
            preload_results.push(j);
        }
    }

    // 5. multi-variable design
    let space = crate::optimize::design::Space::from_study(base);
    let mut design_results = Vec::new();
    let multi = space.variables.iter().any(|v| v.0 != Variable::AddedPreload);
    if multi && run_design {
        let mut ds = criterion_study(base, crit_orders);
        let (lo, hi) = base.payload_range;
        let count = if hi > lo {
            ((hi - lo) / design.load_step + 1e-9).floor() as usize + 1
        } else {
            1
        };
        ds.sweep.loads = (0..count).map(|i| lo + i as f64 * design.load_step).collect();
        if ds.sweep.loads.last().is_some_and(|&l| l < hi) {
            ds.sweep.loads.push(hi);
        }
        let memo: std::sync::Mutex<std::collections::HashMap<[u64; 3], std::result::Result<f64, String>>> =
            Default::default();
        let worst = |st: &crate::study::Study| -> Result<f64> {
            let key = [
                st.ropes.conveyance_mass.to_bits(),
                st.catenary_length.to_bits(),
                st.profile.max_speed.to_bits(),
            ];
            if let Some(r) = memo.lock().ok().and_then(|m| m.get(&key).cloned()) {
                return r.map_err(|reason| Error::Simulation {
                    time_s: f64::NAN,
                    reason,
                });
            }
            let r = crate::optimize::preload::worst_case(st, 0.0);
            if let Ok(mut m) = memo.lock() {
                m.insert(key, r.as_ref().map(|w| *w).map_err(|e| e.to_string()));
            }
            r
        };
        let fine = criterion_study(fine, crit_orders);
        let bar = super::progress::Bar::new(quiet);
        let n = design.contour_points;
        use crate::sweep::Progress;
        bar.start(
            (thresholds.len() * design.max_evaluations + n * n) as u64,
            "design evaluations",
        );
        for &thr in thresholds {
            let started = std::time::Instant::now();
            let eval = |d: crate::optimize::design::Design| {
                let e = crate::optimize::design::evaluate(&ds, &design.cost, &space.baseline, thr, &worst, d);
                bar.advance();
                e
            };
            let (mut j, passes, best) = design_run(&space, design, thr, &eval, dir)?;
            all_solved &= passes;
            // Confirm the chosen design on the fine load grid of the study's sweep.
            if let Some(d) = best {
                let confirmed = crate::optimize::design::apply(&fine, &d)
                    .and_then(|st| crate::optimize::preload::worst_case(&st, 0.0));
                let ok = confirmed.as_ref().is_ok_and(|w| *w <= thr);
                all_solved &= ok;
                j["confirmation"] = serde_json::json!({
                    "load_step_kg": fine.sweep.loads.get(1).map(|l| l - fine.sweep.loads[0]),
                    "worst_case_mm": confirmed.as_ref().ok(),
                    "error": confirmed.as_ref().err().map(|e| e.to_string()),
                    "within_threshold": ok,
                });
            }
            j["wall_s"] = serde_json::json!(started.elapsed().as_secs_f64());
            if !quiet {
                eprintln!("design at {thr} mm: {} ({} evaluations)", j["status"], j["evaluations"]);
            }
            design_results.push(j);
        }
        bar.finish();
    }

    Ok(DesignSteps {
        preload: preload_results,
        design: design_results,
        space,
        passes: all_solved,
    })
}

/// The study on its operating load range at the sweep's load step.
pub(super) fn operating_study(base: &crate::study::Study) -> crate::study::Study {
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
    s
}
