//! The integrated form of the span model's field terms (docs/model.md
//! eq. (27b)) against the nine moments as defined, on the P19 cases: the
//! committed P19 summary (which `tests/committed_reports.rs` holds equal to a
//! fresh run) agrees within 1e-4 relative with the same numbers from the
//! nine moments as defined (`tests/fixtures/p19_before_integrated_form.json`:
//! that form with the maxima between steps of eq. (33b) and fixed rate
//! tolerances; the difference, at most 2.3e-5, also holds the rate
//! tolerances that follow f₁(t), docs/model.md §9), for both spans, both
//! directions and both phase laws. The right-hand sides
//! themselves agree to rounding (`model::span` unit tests).

use serde_json::Value;
use std::path::Path;

fn read(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

#[test]
fn p19_maxima_equal_those_of_the_defined_form() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let before = read(&root.join("tests/fixtures/p19_before_integrated_form.json"));
    let now = read(&root.join("reports/p19-winding-hoist/summary.json"));
    let before = before["results"].as_array().unwrap();
    let now = now["results"].as_array().unwrap();
    assert_eq!(before.len(), 8, "2 spans × 2 directions × 2 phase laws");
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-4 * a.abs().max(b.abs()),
            "{what}: {a} before, {b} now"
        );
    };
    for b in before {
        let key = |r: &Value| (r["span"].clone(), r["direction"].clone(), r["phase_law"].clone());
        let n = now
            .iter()
            .find(|r| key(r) == key(b))
            .unwrap_or_else(|| panic!("no {:?} in the summary", key(b)));
        let what = format!("{} {} {}", b["span"], b["direction"], b["phase_law"]);
        let per: Vec<f64> = n["per_order_max_mm"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| o["max_mm"].as_f64().unwrap())
            .collect();
        let was = b["per_order_max_mm"].as_array().unwrap();
        assert_eq!(was.len(), per.len(), "{what}: the orders");
        for (k, (x, y)) in was.iter().zip(&per).enumerate() {
            close(x.as_f64().unwrap(), *y, &format!("{what}, order {}", k + 1));
        }
        for field in ["combined_max_mm", "sum_of_orders_max_mm"] {
            close(
                b[field].as_f64().unwrap(),
                n[field].as_f64().unwrap(),
                &format!("{what}, {field}"),
            );
        }
    }
}
