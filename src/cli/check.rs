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
    let tables = match orders_at {
        Some(kg) => hoist::analysis::order_sensitivity::at_load(&study, kg)?,
        None => Vec::new(),
    };
    if json {
        let mut v = serde_json::to_value(&d).expect("derived values serialise");
        if let Some(m) = v.as_object_mut() {
            m.insert("warnings".into(), serde_json::json!(warnings));
            // a list of tables, each naming its span: one for a friction
            // hoist, one per span for a drum winder
            if !tables.is_empty() {
                m.insert("order_sensitivity".into(), serde_json::json!(tables));
            }
        }
        println!("{}", serde_json::to_string_pretty(&v).expect("json"));
    } else {
        print!("{}", hoist::report::inputs::render(&study, &d));
        for t in &tables {
            println!("\nOrder sensitivity: {}\n", t.criterion);
            if study.kind == hoist::study::HoistKind::Friction {
                println!("{}\n", hoist::report::orders::high_orders(&study, t));
            }
            print!("{}", hoist::report::orders::table(t));
            print!("{}", hoist::report::orders::tir_section(&study, t));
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
