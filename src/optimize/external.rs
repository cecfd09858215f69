//! External-driver mode: design values in, objective and
//! constraint values out, so Dakota, OpenMDAO or pymoo can drive the engine.
//!
//! **Parameters**, either
//! - Dakota's standard `parameters_file` format (fork/system interface):
//!   lines of `value tag`: `N variables`, N lines `value descriptor`,
//!   `K functions`, K lines `asv ASV_i:descriptor`, then derivative
//!   variables, analysis components and `eval_id`, which are read past; or
//! - JSON: `{"variables": {"added_preload_kg": 4000, …}, "responses": ["cost", …]}`
//!   (`responses` optional: default all).
//!
//! Variables (descriptors): `added_preload_kg`, `catenary_length_m`,
//! `max_speed_m_per_s`; for a drum winder `sheave_height_m`,
//! `sheave_distance_m`, `max_speed_m_per_s`, `tolerance_mm`; any left out
//! stay at the study's baseline.
//!
//! **Responses** (all "≤ 0 is feasible" for the constraints, Dakota's
//! default upper bound of a nonlinear inequality):
//! `cost` (J of [`super::design::cost`]), `worst_case_mm`,
//! `amplitude_excess_mm` (worst − threshold), and for each rope-tension
//! criterion of the study `<name>_excess` (its negative margin, in kN or,
//! for the safety factor, in units of the factor), then for a drum winder
//! with a drum rope width `fleet_angle_excess` [°]. A Dakota descriptor that
//! is not one of these is taken by position in this order.

use super::design::{Design, Evaluation};
use crate::error::{Error, Result};
use std::path::Path;

/// Format of the parameters and results files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Dakota's standard parameters/results files.
    Dakota,
    /// JSON objects.
    Json,
}

/// The requested evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// (descriptor, value).
    pub variables: Vec<(String, f64)>,
    /// (descriptor, active-set request: 1 = value); empty: all responses.
    pub responses: Vec<(String, u32)>,
}

/// The variable names `evaluate` understands.
pub const VARIABLES: [&str; 3] = ["added_preload_kg", "catenary_length_m", "max_speed_m_per_s"];

fn bad(path: &Path, field: &str, value: impl Into<String>, allowed: impl Into<String>) -> Error {
    Error::Invalid {
        path: path.to_path_buf(),
        field: field.into(),
        value: value.into(),
        allowed: allowed.into(),
    }
}

/// Parse a Dakota standard-format parameters file.
pub fn parse_dakota(text: &str, path: &Path) -> Result<Params> {
    if text.trim_start().starts_with('{') {
        return Err(bad(
            path,
            "format",
            "aprepro or JSON",
            "Dakota's standard parameters_file format (not `aprepro`); for JSON use --format json",
        ));
    }
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let mut pair = |what: &str| -> Result<(usize, String, String)> {
        let (n, l) = lines
            .next()
            .ok_or_else(|| bad(path, what, "(end of file)", format!("a line `<value> {what}`")))?;
        let mut it = l.split_whitespace();
        match (it.next(), it.next()) {
            (Some(v), Some(t)) => Ok((n + 1, v.to_string(), t.to_string())),
            _ => Err(bad(path, &format!("line {}", n + 1), l.trim(), "`<value> <tag>`")),
        }
    };
    let count = |path: &Path, n: usize, v: &str, tag: &str, want: &str| -> Result<usize> {
        if tag != want {
            return Err(bad(
                path,
                &format!("line {n}"),
                format!("{v} {tag}"),
                format!("`<count> {want}`"),
            ));
        }
        v.parse::<usize>().ok().filter(|&c| c <= 10_000).ok_or_else(|| {
            bad(
                path,
                &format!("line {n}"),
                v,
                format!("a count of {want} from 0 to 10000"),
            )
        })
    };
    let (n, v, t) = pair("variables")?;
    let nv = count(path, n, &v, &t, "variables")?;
    let mut variables = Vec::new();
    for _ in 0..nv {
        let (n, v, t) = pair("variable")?;
        let x: f64 = v.parse().ok().filter(|x: &f64| x.is_finite()).ok_or_else(|| {
            bad(
                path,
                &t,
                &v,
                format!("a finite real value (line {n}); only continuous variables are supported"),
            )
        })?;
        variables.push((t, x));
    }
    let (n, v, t) = pair("functions")?;
    let nf = count(path, n, &v, &t, "functions")?;
    let mut responses = Vec::new();
    for _ in 0..nf {
        let (n, v, t) = pair("function")?;
        let asv: u32 = v
            .parse()
            .ok()
            .filter(|a| *a <= 7)
            .ok_or_else(|| bad(path, &t, &v, format!("an active-set value 0–7 (line {n})")))?;
        let name = t.split_once(':').map_or(t.as_str(), |(_, d)| d).to_string();
        responses.push((name, asv));
    }
    Ok(Params { variables, responses })
}

/// Parse a JSON parameters file.
pub fn parse_json(text: &str, path: &Path) -> Result<Params> {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Raw {
        variables: std::collections::BTreeMap<String, f64>,
        #[serde(default)]
        responses: Vec<String>,
    }
    let raw: Raw = serde_json::from_str(text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(Params {
        variables: raw.variables.into_iter().collect(),
        responses: raw.responses.into_iter().map(|r| (r, 1)).collect(),
    })
}

/// The variable names `evaluate` understands for a drum winder.
pub const WINDER_VARIABLES: [&str; 4] = [
    "sheave_height_m",
    "sheave_distance_m",
    "max_speed_m_per_s",
    "tolerance_mm",
];

/// The design of `params` (unset variables at `baseline`). A drum-winder
/// baseline (one with a sheave position) takes [`WINDER_VARIABLES`], a
/// friction hoist's [`VARIABLES`].
pub fn design_of(params: &Params, baseline: Design, path: &Path) -> Result<Design> {
    use super::design::Variable;
    let winder = baseline.sheave_height_m.is_some();
    let mut d = baseline;
    for (name, x) in &params.variables {
        if !x.is_finite() {
            return Err(bad(path, name, x.to_string(), "a finite number"));
        }
        let var = match (winder, name.as_str()) {
            (false, "added_preload_kg") => Variable::AddedPreload,
            (false, "catenary_length_m") => Variable::CatenaryLength,
            (_, "max_speed_m_per_s") => Variable::MaxSpeed,
            (true, "sheave_height_m") => Variable::SheaveHeight,
            (true, "sheave_distance_m") => Variable::SheaveDistance,
            (true, "tolerance_mm") => Variable::Tolerance,
            (_, other) => {
                let names = if winder {
                    format!("one of {} (a drum winder)", WINDER_VARIABLES.join(", "))
                } else {
                    format!("one of {}", VARIABLES.join(", "))
                };
                return Err(bad(path, "variables", other, names));
            }
        };
        if winder && *x <= 0.0 {
            return Err(bad(
                path,
                name,
                x.to_string(),
                "a number > 0 (the sheave above the drum axis and away from it, a positive speed and tolerance)",
            ));
        }
        var.set(&mut d, *x);
    }
    Ok(d)
}

/// Every response of an evaluation, in the documented order. None if the
/// design could not be evaluated.
pub fn responses(e: &Evaluation, threshold_mm: f64) -> Option<Vec<(String, f64)>> {
    let w = e.worst_mm?;
    let t = e.tension.as_ref()?;
    let mut out = vec![
        ("cost".to_string(), e.cost),
        ("worst_case_mm".to_string(), w),
        ("amplitude_excess_mm".to_string(), w - threshold_mm),
    ];
    out.extend(
        t.constraints
            .iter()
            .chain(&e.fleet_angle)
            .map(|c| (format!("{}_excess", c.name), -c.margin)),
    );
    Some(out)
}

/// The requested responses in the requested order (descriptor match, else
/// by position); all of them when none are requested.
pub fn select(params: &Params, all: &[(String, f64)], path: &Path) -> Result<Vec<(String, f64, u32)>> {
    if params.responses.is_empty() {
        return Ok(all.iter().map(|(n, v)| (n.clone(), *v, 1)).collect());
    }
    let names: Vec<&str> = all.iter().map(|r| r.0.as_str()).collect();
    let mut out = Vec::new();
    for (i, (name, asv)) in params.responses.iter().enumerate() {
        if asv & 6 != 0 {
            return Err(bad(
                path,
                name,
                format!("active set {asv}"),
                "values only (1): gradients and Hessians are not computed; use Dakota's numerical_gradients",
            ));
        }
        let v = all
            .iter()
            .find(|r| &r.0 == name)
            .or_else(|| all.get(i))
            .ok_or_else(|| {
                bad(
                    path,
                    name,
                    format!("response {}", i + 1),
                    format!("at most {} responses: {}", all.len(), names.join(", ")),
                )
            })?;
        out.push((name.clone(), v.1, *asv));
    }
    Ok(out)
}

/// The results file text. Dakota: one `value descriptor` line per active
/// response, or `FAIL` when the design could not be evaluated (Dakota's
/// failure capturing). JSON: the responses, the design and every constraint.
pub fn results_text(
    format: Format,
    selected: Option<&[(String, f64, u32)]>,
    e: &Evaluation,
    threshold_mm: f64,
) -> String {
    match format {
        Format::Dakota => match selected {
            None => format!(
                "FAIL\n# {}\n",
                e.error.as_deref().unwrap_or("not evaluated").replace('\n', " ")
            ),
            Some(rows) => rows
                .iter()
                .filter(|r| r.2 & 1 == 1)
                .map(|(n, v, _)| format!("{v:24.16e} {n}\n"))
                .collect(),
        },
        Format::Json => {
            let responses: serde_json::Map<String, serde_json::Value> = selected
                .unwrap_or_default()
                .iter()
                .map(|(n, v, _)| (n.clone(), serde_json::json!(v)))
                .collect();
            let mut j = serde_json::json!({
                "status": if selected.is_some() { "ok" } else { "failed" },
                "responses": responses,
                "threshold_mm": threshold_mm,
                "feasible": e.feasible,
                "binding": e.binding,
                "design": e.design,
                "tension": e.tension,
                "error": e.error,
            });
            // Drum winders only.
            if let Some(c) = &e.fleet_angle {
                j["fleet_angle"] = serde_json::json!(c);
            }
            if !e.spans.is_empty() {
                j["spans"] = serde_json::json!(e.spans);
            }
            serde_json::to_string_pretty(&j).expect("json") + "\n"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A parameters file as Dakota writes it (also used by `tests/evaluate.rs`).
    const DAKOTA: &str = include_str!("../../studies/drivers/dakota-params-example.in");

    #[test]
    fn reads_a_dakota_parameters_file() {
        let p = parse_dakota(DAKOTA, Path::new("params.in")).unwrap();
        assert_eq!(
            p.variables,
            vec![("added_preload_kg".into(), 4200.0), ("catenary_length_m".into(), 41.0)]
        );
        assert_eq!(p.responses.len(), 3);
        assert_eq!(p.responses[1], ("amplitude_excess_mm".into(), 1));
        let all = vec![
            ("cost".to_string(), 2.0),
            ("worst_case_mm".to_string(), 40.0),
            ("amplitude_excess_mm".to_string(), -10.0),
        ];
        let s = select(&p, &all, Path::new("params.in")).unwrap();
        // by name, by name, then by position (the third response)
        assert_eq!(s.iter().map(|r| r.1).collect::<Vec<_>>(), vec![2.0, -10.0, -10.0]);
    }

    #[test]
    fn malformed_parameters_are_errors_naming_the_line_or_field() {
        let p = Path::new("params.in");
        for (text, part) in [
            ("", "variables"),
            ("2 variables\n1.0 added_preload_kg\n", "variable"),
            (
                "1 variables\nabc added_preload_kg\n1 functions\n1 ASV_1:cost\n",
                "added_preload_kg",
            ),
            (
                "1 variables\nnan added_preload_kg\n1 functions\n1 ASV_1:cost\n",
                "finite",
            ),
            ("x variables\n", "count"),
            ("1 variables\n1.0 a\n1 functions\n9 ASV_1:cost\n", "active-set"),
            ("{ DAKOTA_VARS = 1 }\n", "aprepro"),
        ] {
            let e = parse_dakota(text, p)
                .err()
                .unwrap_or_else(|| panic!("accepted {text:?}"))
                .to_string();
            assert!(e.contains("params.in") && e.contains(part), "{text:?}: {e}");
        }
        let gradients = Params {
            variables: vec![],
            responses: vec![("cost".into(), 3)],
        };
        let e = select(&gradients, &[("cost".into(), 1.0)], p).unwrap_err().to_string();
        assert!(e.contains("numerical_gradients"), "{e}");
        let unknown = Params {
            variables: vec![("speed".into(), 1.0)],
            responses: vec![],
        };
        let base = Design::friction(0.0, 40.0, 9.0);
        let e = design_of(&unknown, base, p).unwrap_err().to_string();
        assert!(e.contains("speed") && e.contains("added_preload_kg"), "{e}");
    }

    #[test]
    fn reads_json_parameters() {
        let p = parse_json(
            r#"{"variables": {"max_speed_m_per_s": 8.5}, "responses": ["cost"]}"#,
            Path::new("p.json"),
        )
        .unwrap();
        assert_eq!(p.variables, vec![("max_speed_m_per_s".into(), 8.5)]);
        assert_eq!(p.responses, vec![("cost".into(), 1)]);
        assert!(parse_json(r#"{"vars": {}}"#, Path::new("p.json")).is_err());
    }
}
