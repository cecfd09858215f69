//! The *Order sensitivity* section of a friction-hoist report and its files
//! (`order_sensitivity.json`, the chart): docs/model.md §12c.

use crate::analysis::order_sensitivity::OrderSensitivity;
use crate::error::Result;
use crate::output::num;
use crate::study::Study;
use std::fmt::Write as _;
use std::path::Path;

/// Stem of the chart.
pub const CHART: &str = "order_sensitivity";

/// The section (empty without a table).
pub fn section(study: &Study, table: Option<&std::result::Result<OrderSensitivity, String>>) -> String {
    let (name, threshold_mm) = (&study.name, study.amplitude_threshold * 1e3);
    let t = match table {
        None => return String::new(),
        Some(Err(why)) => {
            return format!("\n## Order sensitivity\n\nThe order-sensitivity table could not be made: {why}.\n");
        }
        Some(Ok(t)) => t,
    };
    let mut o = String::new();
    let last = t.mode_counts.last().copied().unwrap_or(0);
    let counts = t.counts_text();
    let _ = writeln!(
        o,
        "\n## Order sensitivity\n\nHow strongly each wobble order moves the catenary at one load, {} kg ({}): {} (docs/model.md §12c). The study's own orders and amplitudes do not enter; an order of gain G reaches the threshold Y_thr = {} mm alone at a wobble amplitude of Y_thr / G. The gains are from {} catenary modes (the counts {} were run; an order's *modes needed* is the fewest from which its gain moves by at most {} % per step{}). {} {}\n",
        num(t.load_kg),
        t.case,
        t.criterion,
        num(threshold_mm),
        last,
        counts,
        num(t.tolerance * 100.0),
        if t.converged {
            String::new()
        } else {
            format!(
                "; **not every order converged within {last} modes**: a gain marked \"not converged\" is not a bound"
            )
        },
        if t.mode_positions.is_empty() {
            "Orders whose excitation frequency at top speed is near an odd multiple of f₁ meet a mode that moves the midspan."
        } else {
            "Orders whose excitation frequency at top speed is near an odd mode's f_n meet a mode that moves the midspan."
        },
        high_orders(study, t)
    );
    o.push_str(&self::table(t));
    o.push_str(&tir_section(study, t));
    o.push_str(&super::figure(
        "order sensitivity",
        CHART,
        &format!(
            "{name}: the worst-phase gain of each order alone; a bar above the line reaches the threshold with 1 mm of that order."
        ),
    ));
    o
}

/// Relative change of the admissible TIR between the largest two numbers of
/// orders (or the last two mode counts), of the earlier value, below which
/// it counts as settled.
pub const TIR_SETTLED: f64 = 0.05;

/// What bounds the high orders in this study's model (docs/model.md §12d;
/// also what `hoist check --orders-at` prints above the table).
pub fn high_orders(study: &Study, t: &OrderSensitivity) -> String {
    let h = &study.high_orders;
    let zeta = format!("the modal damping (ζ = {})", study.damping_ratio);
    if h.bending_stiffness == 0.0 && h.stiffness_damping == 0.0 {
        return format!(
            "The string without bending stiffness has f_n = n·f₁, so if order m meets mode n at some load, every odd multiple k·m meets mode k·n at the same load, and nothing but the detuning (k times that of order m) and {zeta} bounds the high orders: this study gives no bending stiffness and no damping that grows with frequency (`model.bending_stiffness_n_m2`, `model.stiffness_damping_s`, docs/model.md §12d)."
        );
    }
    let mut o = String::new();
    if h.bending_stiffness > 0.0 {
        let mut at: Vec<String> = t.mode_positions.iter().take(12).map(|r| format!("{r:.3}")).collect();
        if t.mode_positions.len() > 12 {
            at.push("… (all in `order_sensitivity.json`)".into());
        }
        let _ = write!(
            o,
            "With the rope's bending stiffness EI = {} N·m² ({}) the modes stiffen, f_n rising faster than n·f₁ (eq. (66)), so the odd multiples of an order no longer meet the same multiples of its mode: mode n = 1, 2, … sits at f/f₁ = {} at the start of the constant-speed stage. ",
            num(h.bending_stiffness),
            h.bending_source.as_deref().unwrap_or("source not given"),
            at.join(", ")
        );
    } else {
        o.push_str("The string without bending stiffness has f_n = n·f₁, so every odd multiple k·m of an order meets mode k·n at the same load. ");
    }
    if h.stiffness_damping > 0.0 {
        let _ = write!(
            o,
            "The stiffness-proportional damping β = {:e} s gives mode n the damping ratio β·ω_n/2 on top of {zeta} (eq. (65)).",
            h.stiffness_damping
        );
    } else {
        let _ = write!(
            o,
            "No damping that grows with frequency is given: beyond the stiffening, only the detuning and {zeta} bound the high orders."
        );
    }
    o
}

/// The admissible TIR (eqs. (62)–(63)) by orders and modes, and whether it
/// settles, against the study's threshold.
pub fn tir_section(study: &Study, t: &OrderSensitivity) -> String {
    if t.tir.is_empty() {
        return String::new();
    }
    let threshold_mm = study.amplitude_threshold * 1e3;
    let h = &study.high_orders;
    let bounded = h.bending_stiffness > 0.0 || h.stiffness_damping > 0.0;
    let mut o = format!(
        "\n### Admissible total indicated runout\n\nEvery runout shape whose peak-to-peak (the total indicated runout, TIR, ISO 1101 circular axial runout) is at most X, with its harmonics 1…K acting on the catenary, keeps the midspan within X·max_t F_K(t), F_K the mean over the sheave's turn of |Σ_(m≤K) S_m(t) sin mθ + C_m(t) cos mθ| (docs/model.md eq. (62)); the worst shape is a square wave, ½X·sign of that sum at the worst instant (eq. (63)). The admissible TIR is X* = Y_thr / max_t F_K with Y_thr = {} mm. For comparison, a TIR of X admits one pure harmonic of amplitude X/2, and up to 2X/π in a square wave, but not all orders at once.\n\n| orders K | modes N | max F_K [mm/mm] | at t [s] | admissible TIR X* [mm] | worst shape at X*: B_m [mm] (m = 1, 2, …; phases in `order_sensitivity.json`) |\n|---:|---:|---:|---:|---:|---|\n",
        num(threshold_mm)
    );
    for r in &t.tir {
        let shape: Vec<String> = r.worst_shape.iter().take(6).map(|(b, _)| format!("{b:.3}")).collect();
        let more = if r.worst_shape.len() > 6 { ", …" } else { "" };
        let _ = writeln!(
            o,
            "| {} | {} | {:.2} | {:.2} | {} | {}{} |",
            r.orders,
            r.modes,
            r.gain_mm_per_mm,
            r.time_s,
            r.tir_mm.map_or("–".into(), |x| format!("{x:.4}")),
            shape.join(", "),
            more
        );
    }
    let last_n = t.tir.iter().map(|r| r.modes).max().unwrap_or(0);
    let at_n: Vec<&crate::analysis::order_sensitivity::TirRow> = t.tir.iter().filter(|r| r.modes == last_n).collect();
    let x = |r: &crate::analysis::order_sensitivity::TirRow| r.tir_mm.unwrap_or(f64::INFINITY);
    let by_k = match at_n.as_slice() {
        [.., a, b] => Some(((x(b) - x(a)) / x(a), a.orders, b.orders)),
        _ => None,
    };
    let top = at_n.last().map(|r| (r.orders, x(r)));
    let by_n = t
        .tir
        .iter()
        .find(|r| r.modes != last_n)
        .zip(top)
        .map(|(p, (_, xt))| ((xt - x(p)) / x(p), p.modes));
    // Not checked in the orders (M ≤ 5: one K) is not settled.
    let settled_k = by_k.is_some_and(|(d, _, _)| d.abs() <= TIR_SETTLED);
    let settled_n = by_n.is_none_or(|(d, _)| d.abs() <= TIR_SETTLED);
    let _ = write!(
        o,
        "\n{}{}",
        match by_k {
            Some((d, a, b)) => format!("From K = {a} to K = {b} orders X* moves by {:+.1} %; ", d * 100.0),
            None => "With one number of orders X* is not checked in the orders; ".into(),
        },
        match by_n {
            Some((d, n)) => format!("from N = {n} to N = {last_n} modes by {:+.1} %. ", d * 100.0),
            None => String::new(),
        }
    );
    if settled_k && settled_n {
        let _ = writeln!(
            o,
            "Both within {} %: the admissible TIR of this load is {:.3} mm for shapes with content up to order {}.",
            num(TIR_SETTLED * 100.0),
            top.map_or(f64::NAN, |x| x.1),
            top.map_or(0, |x| x.0)
        );
    } else {
        let _ = writeln!(
            o,
            "**X* has not settled** (more than {} % per step in {}): {}, and X* is a tolerance only for a runout with no content above order K, stated with its K and N — not a TIR specification for a real sheave.",
            num(TIR_SETTLED * 100.0),
            match (settled_k, settled_n) {
                (false, false) => "the orders and the modes",
                (false, true) => "the orders",
                _ => "the modes",
            },
            if bounded {
                match (h.bending_stiffness > 0.0, h.stiffness_damping > 0.0) {
                    (true, true) => {
                        "the bending stiffness and the stiffness-proportional damping given do not bound the high orders enough at these K and N"
                    }
                    (true, false) => {
                        "the bending stiffness given does not bound the high orders enough at these K and N, and no damping that grows with frequency is given"
                    }
                    _ => {
                        "the stiffness-proportional damping given does not bound the high orders enough at these K and N, and no bending stiffness is given"
                    }
                }
            } else {
                "this study's model has no bending stiffness and no damping that grows with frequency, so nothing bounds the high orders but the detuning"
            }
        );
    }
    o
}

/// The table's rows as Markdown (also what `hoist check --orders-at` prints).
pub fn table(t: &OrderSensitivity) -> String {
    let mut o = String::new();
    o.push_str("| order m | f at top speed [Hz] | f / f₁ at constant speed | gain [mm/mm] | modes needed | amplitude alone at Y_thr [mm] |\n|---:|---:|---|---:|---:|---:|\n");
    for r in &t.rows {
        let (a, b) = r.ratio_to_f1;
        let ratio = if (a - b).abs() < 5e-3 {
            format!("{a:.2}")
        } else {
            format!("{:.2}–{:.2}", a.min(b), a.max(b))
        };
        let _ = writeln!(
            o,
            "| {} | {:.3} | {} | {:.2} | {} | {} |",
            r.order,
            r.excitation_hz,
            ratio,
            r.gain_mm_per_mm,
            r.modes_needed.map_or("not converged".into(), |n| n.to_string()),
            r.amplitude_alone_mm.map_or("–".into(), |a| format!("{a:.3}"))
        );
    }
    o
}

/// The file stem of a drum-winder span's table: `order_sensitivity_catenary`
/// or `order_sensitivity_vertical_rope`.
pub fn span_stem(t: &OrderSensitivity) -> String {
    format!("{CHART}_{}", t.span.replace(' ', "_"))
}

/// The *Order sensitivity* section of a drum-winder report: one table per
/// span at the governing load (empty without tables).
pub fn winder_section(study: &Study, tables: &[std::result::Result<OrderSensitivity, String>]) -> String {
    if tables.is_empty() {
        return String::new();
    }
    let threshold_mm = study.amplitude_threshold * 1e3;
    let mut o = format!(
        "\n## Order sensitivity\n\nHow strongly each wobble order 1…{} alone moves each span at the governing load, in its direction of the larger amplitude (docs/model.md §12c, on the span model of §7): the worst-phase maximum midspan amplitude over the cycle per mm of that order's wobble. An order of gain G reaches the threshold Y_thr = {} mm alone at a wobble amplitude of Y_thr / G. The vertical rope's f₁ changes with its length, so its column f / f₁ runs from the start to the end of the constant-speed stage. The admissible TIR (eqs. (62)–(63)) is computed for the friction-hoist catenary only in this version.\n",
        study.sensitivity_orders,
        num(threshold_mm)
    );
    for t in tables {
        match t {
            Err(why) => {
                let _ = writeln!(o, "\nAn order-sensitivity table could not be made: {why}.");
            }
            Ok(t) => {
                let counts = t.counts_text();
                let _ = writeln!(
                    o,
                    "\n### {} ({})\n\nJudged: {}; gains from {} modes (the counts {} were run; *modes needed* is the fewest from which the gain moves by at most {} % per step{}).\n",
                    t.span,
                    t.case,
                    t.criterion,
                    t.mode_counts.last().copied().unwrap_or(0),
                    counts,
                    num(t.tolerance * 100.0),
                    if t.converged {
                        String::new()
                    } else {
                        "; **not every order converged**: a gain marked \"not converged\" is not a bound".into()
                    }
                );
                o.push_str(&table(t));
                o.push_str(&super::figure(
                    &format!("order sensitivity, {}", t.span),
                    &span_stem(t),
                    &format!(
                        "{}, {}: the worst-phase gain of each order alone; a bar above the line reaches the threshold with 1 mm of that order.",
                        study.name, t.span
                    ),
                ));
            }
        }
    }
    o
}

/// Write a drum winder's span tables (JSON and chart each, by
/// [`span_stem`]) into `dir`.
pub fn write_spans(
    dir: &Path,
    name: &str,
    tables: &[std::result::Result<OrderSensitivity, String>],
    threshold_mm: f64,
) -> Result<()> {
    for t in tables.iter().flatten() {
        let stem = span_stem(t);
        crate::output::write_atomic(
            &dir.join(format!("{stem}.json")),
            serde_json::to_string_pretty(t).expect("json").as_bytes(),
        )?;
        let title = format!("{name}, {}", t.span);
        crate::chart::write(
            &crate::chart::orders::order_sensitivity(&title, t, threshold_mm),
            dir,
            &stem,
        )?;
    }
    Ok(())
}

/// Write the table's JSON and chart into `dir`.
pub fn write(dir: &Path, name: &str, table: &OrderSensitivity, threshold_mm: f64) -> Result<()> {
    crate::output::write_atomic(
        &dir.join("order_sensitivity.json"),
        serde_json::to_string_pretty(table).expect("json").as_bytes(),
    )?;
    crate::chart::write(
        &crate::chart::orders::order_sensitivity(name, table, threshold_mm),
        dir,
        CHART,
    )
}
