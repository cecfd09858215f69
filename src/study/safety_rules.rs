//! The rope safety-factor rule table (`safety_rules.toml`, embedded).

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// One rule: required = max(constant + per_metre·H, floor).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyRule {
    /// Name used in study files (`criteria.safety_factor_rule`).
    pub id: String,
    /// Jurisdiction the rule belongs to.
    pub jurisdiction: String,
    /// Hoist kind it applies to: "friction" or "drum_winder".
    pub winder: String,
    /// Service: material or personnel hoisting.
    pub service: String,
    /// Constant term of the required factor.
    pub constant: f64,
    /// Change of the required factor per metre of suspended length H [1/m].
    pub per_metre: f64,
    /// Lowest required factor, if the rule has one.
    #[serde(default)]
    pub floor: Option<f64>,
    /// Where the rule comes from.
    pub source: String,
    /// Checked against the regulation text.
    pub verified: bool,
}

impl SafetyRule {
    /// The required safety factor at suspended length `h` [m].
    pub fn required(&self, h: f64) -> f64 {
        let n = self.constant + self.per_metre * h;
        self.floor.map_or(n, |f| n.max(f))
    }

    /// The formula as text, e.g. "7.2 − 0.0005·H".
    pub fn formula(&self) -> String {
        let mut s = format!("{}", self.constant);
        if self.per_metre != 0.0 {
            let sign = if self.per_metre < 0.0 { '−' } else { '+' };
            s.push_str(&format!(" {sign} {}·H", self.per_metre.abs()));
        }
        if let Some(f) = self.floor {
            s = format!("max({s}, {f})");
        }
        s
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    rule: Vec<SafetyRule>,
}

static TEXT: &str = include_str!("safety_rules.toml");

/// The whole table.
pub fn table() -> Result<&'static [SafetyRule]> {
    static TABLE: OnceLock<std::result::Result<Vec<SafetyRule>, String>> = OnceLock::new();
    TABLE
        .get_or_init(|| toml::from_str::<Table>(TEXT).map(|t| t.rule).map_err(|e| e.to_string()))
        .as_deref()
        .map_err(|e| Error::Parse {
            path: "src/study/safety_rules.toml".into(),
            message: e.clone(),
        })
}

/// The rule with this id.
pub fn find(id: &str) -> Result<Option<&'static SafetyRule>> {
    Ok(table()?.iter().find(|r| r.id == id))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_parses_and_ids_are_unique() {
        let t = table().unwrap();
        assert!(t.len() >= 4);
        let mut ids: Vec<&str> = t.iter().map(|r| r.id.as_str()).collect();
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), t.len());
        for r in t {
            assert!(["friction", "drum_winder"].contains(&r.winder.as_str()), "{}", r.id);
            assert!(r.required(0.0) > 1.0 && r.required(2000.0) > 1.0, "{}", r.id);
        }
    }

    #[test]
    fn the_chinese_friction_material_rule_falls_with_length() {
        let r = find("cn-friction-material").unwrap().unwrap();
        assert!((r.required(699.0) - (7.2 - 0.0005 * 699.0)).abs() < 1e-12);
        assert_eq!(r.formula(), "7.2 − 0.0005·H");
        assert!(!r.verified);
        let floored = SafetyRule {
            floor: Some(5.0),
            ..r.clone()
        };
        assert_eq!(floored.required(10_000.0), 5.0);
        assert!(find("no-such-rule").unwrap().is_none());
    }
}
