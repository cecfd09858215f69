//! `hoist check`: validate a study and print what it resolves to, with its
//! warnings (`study::warnings`); `--strict` makes a warning an error.

use super::Outcome;
use hoist::error::{Error, Result};
use hoist::study::{self, derived};
use std::path::Path;

pub fn run(path: &Path, json: bool, strict: bool, orders_at: Option<f64>) -> Result<Outcome> {
    let study = study::load(path)?;
    let d = derived::derive(&study);
    let warnings = study::warnings::warnings(&study);
    let table = match orders_at {
        Some(kg) => Some(sensitivity(&study, path, kg)?),
        None => None,
    };
    if json {
        let mut v = serde_json::to_value(&d).expect("derived values serialise");
        if let Some(m) = v.as_object_mut() {
            m.insert("warnings".into(), serde_json::json!(warnings));
            if let Some(t) = &table {
                m.insert("order_sensitivity".into(), serde_json::json!(t));
            }
        }
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
    } else {
        print!("{}", hoist::report::inputs::render(&study, &d));
        if let Some(t) = &table {
            println!("\nOrder sensitivity: {}\n", t.criterion);
            print!("{}", hoist::report::orders::table(t));
        }
    }
    if strict && !warnings.is_empty() {
        return Err(Error::Invalid {
            path: path.to_path_buf(),
            field: "hoist check --strict".into(),
            value: format!(
                "{} warning{}",
                warnings.len(),
                if warnings.len() == 1 { "" } else { "s" }
            ),
            allowed: format!("no warnings allowed under --strict: {}", warnings.join("; ")),
        });
    }
    Ok(Outcome::Pass)
}

/// The order-sensitivity table at `kg` [kg] (`--orders-at`).
fn sensitivity(
    study: &study::Study,
    path: &Path,
    kg: f64,
) -> Result<hoist::analysis::order_sensitivity::OrderSensitivity> {
    let invalid = |allowed: String| Error::Invalid {
        path: path.to_path_buf(),
        field: "hoist check --orders-at".into(),
        value: hoist::output::num(kg),
        allowed,
    };
    if study.kind != study::HoistKind::Friction {
        return Err(invalid(
            "a friction hoist: the order-sensitivity table is built for friction hoists only in this version".into(),
        ));
    }
    if !(kg.is_finite() && kg >= 0.0) {
        return Err(invalid("a payload ≥ 0 kg".into()));
    }
    study::check_load(study, kg).map_err(|e| invalid(format!("a payload the study can carry: {e}")))?;
    let m = if study.sensitivity_orders > 0 {
        study.sensitivity_orders
    } else {
        24
    };
    hoist::analysis::order_sensitivity::friction(study, kg, m)
}
