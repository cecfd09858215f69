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
    let counts = t
        .mode_counts
        .iter()
        .map(|n| n.to_string())
        .collect::<Vec<_>>()
        .join(", ");
    let _ = writeln!(
        o,
        "\n## Order sensitivity\n\nHow strongly each wobble order moves the catenary at the governing case's load, {} kg: {} (docs/model.md §12c). The study's own orders and amplitudes do not enter; an order of gain G reaches the threshold Y_thr = {} mm alone at a wobble amplitude of Y_thr / G. The gains are from {} catenary modes (the counts {} were run; an order's *modes needed* is the fewest from which its gain moves by at most {} % per step{}). Orders whose excitation frequency at top speed is near an odd multiple of f₁ meet a mode that moves the midspan. The string without bending stiffness has f_n = n·f₁, so if order m meets mode n at some load, every odd multiple k·m meets mode k·n at the same load, and nothing but the detuning (k times that of order m) and the modal damping (ζ = {}) bounds the high orders: this model leaves out the rope's bending stiffness and any damping that grows with frequency.\n",
        num(t.load_kg),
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
        study.damping_ratio
    );
    o.push_str(&self::table(t));
    o.push_str(&super::figure(
        "order sensitivity",
        CHART,
        &format!(
            "{name}: the worst-phase gain of each order alone; a bar above the line reaches the threshold with 1 mm of that order."
        ),
    ));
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
            "| {} | {:.3} | {} | {:.2} | {} | {:.3} |",
            r.order,
            r.excitation_hz,
            ratio,
            r.gain_mm_per_mm,
            r.modes_needed.map_or("not converged".into(), |n| n.to_string()),
            r.amplitude_alone_mm
        );
    }
    o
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
