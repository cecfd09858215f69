//! Property test: mutated study files never panic. Every input gives a
//! study (whose derived values are finite) or an error that names the file
//! and, for a bad value, the field and what is allowed.

mod common;

use proptest::prelude::*;
use toml::Value;

/// Paths (section, key) of every scalar in the bundled study.
fn keys(table: &toml::Table) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (section, v) in table {
        if let Value::Table(t) = v {
            for k in t.keys() {
                out.push((section.clone(), k.clone()));
            }
        }
    }
    out
}

fn mutated_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        any::<i64>().prop_map(Value::Integer),
        prop_oneof![
            Just(0.0),
            Just(-1.0),
            Just(1e-300),
            Just(1e300),
            Just(f64::NAN),
            Just(f64::INFINITY),
            -1e6..1e6f64
        ]
        .prop_map(Value::Float),
        "[a-z_]{0,12}".prop_map(Value::String),
        any::<bool>().prop_map(Value::Boolean),
        prop::collection::vec(-10.0..1e5f64, 0..5)
            .prop_map(|v| Value::Array(v.into_iter().map(Value::Float).collect())),
    ]
}

/// A value of the same kind as `orig` (mostly), bent by `pick`/`x`: the
/// mutations a person makes by mistake — sign, scale, zero, NaN, a wrong
/// list length — rather than random bytes.
fn like(orig: &Value, pick: u8, x: f64) -> Value {
    let num = |v: f64| -> f64 {
        match pick % 8 {
            0 => -v,
            1 => 0.0,
            2 => v * x.abs() * 1e3,
            3 => v * 1e-6,
            4 => f64::NAN,
            5 => f64::INFINITY,
            6 => x,
            _ => v * (1.0 + x * 1e-3),
        }
    };
    match orig {
        Value::Float(v) => Value::Float(num(*v)),
        Value::Integer(i) => {
            if pick.is_multiple_of(3) {
                Value::Float(num(*i as f64))
            } else {
                Value::Integer(num(*i as f64).clamp(-1e12, 1e12) as i64)
            }
        }
        Value::Array(a) => {
            let mut a = a.clone();
            match pick % 4 {
                0 => {
                    a.pop();
                }
                1 => a.push(Value::Float(x)),
                _ => {
                    if let Some(first) = a.first_mut() {
                        *first = like(first, pick / 4, x);
                    }
                }
            }
            Value::Array(a)
        }
        Value::String(_) => Value::String(
            [
                "friction",
                "drum_winder",
                "lifting",
                "lowering",
                "paper",
                "exact",
                "bogus",
            ][pick as usize % 7]
                .into(),
        ),
        other => other.clone(),
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Bend(usize, u8, f64),
    Set(usize, Value),
    Remove(usize),
    AddUnknown(usize, String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        8 => (any::<usize>(), any::<u8>(), -1e5..1e5f64).prop_map(|(i, p, x)| Mutation::Bend(i, p, x)),
        1 => (any::<usize>(), mutated_value()).prop_map(|(i, v)| Mutation::Set(i, v)),
        1 => any::<usize>().prop_map(Mutation::Remove),
        1 => (any::<usize>(), "[a-z]{3,10}").prop_map(|(i, k)| Mutation::AddUnknown(i, k)),
    ]
}

proptest! {
    #![proptest_config(common::fuzz_config(300, "tests/regressions/fuzz_study.txt"))]

    #[test]
    fn mutated_studies_never_panic(muts in prop::collection::vec(mutation(), 1..4)) {
        let base: toml::Table = toml::from_str(&common::study_text("p16-friction-hoist.toml")).unwrap();
        let all = keys(&base);
        let mut t = base.clone();
        for m in &muts {
            match m {
                Mutation::Bend(i, p, x) => {
                    let (s, k) = &all[i % all.len()];
                    let table = t[s.as_str()].as_table_mut().unwrap();
                    if let Some(orig) = table.get(k).cloned() {
                        table.insert(k.clone(), like(&orig, *p, *x));
                    }
                }
                Mutation::Set(i, v) => {
                    let (s, k) = &all[i % all.len()];
                    t[s.as_str()].as_table_mut().unwrap().insert(k.clone(), v.clone());
                }
                Mutation::Remove(i) => {
                    let (s, k) = &all[i % all.len()];
                    t[s.as_str()].as_table_mut().unwrap().remove(k);
                }
                Mutation::AddUnknown(i, k) => {
                    let (s, _) = &all[i % all.len()];
                    t[s.as_str()].as_table_mut().unwrap().insert(format!("x_{k}"), Value::Integer(1));
                }
            }
        }
        let text = toml::to_string(&t).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mutant.toml");
        std::fs::write(&path, &text).unwrap();
        match hoist::study::load(&path) {
            Ok(study) => {
                let d = hoist::study::derived::derive(&study);
                for r in &d.stages {
                    prop_assert!(r.catenary_f1_hz.0.is_finite() && r.catenary_f1_hz.0 > 0.0, "{r:?}");
                    prop_assert!(r.catenary_tension_kn.0 > 0.0);
                }
                prop_assert!(study.modes >= 1 && study.catenary_length > 0.0);
                let c = hoist::limits::check(&study, 0.0);
                prop_assert!(c.max_rope_tension_n.is_finite() && c.max_rope_tension_n > 0.0, "{c:?}");
                // Every limit is a number; every value is one too, except a
                // slip factor, which is +∞ (and passes) when the two sides'
                // tensions balance — at rest exactly when the static
                // difference is zero (a 1e300 kg conveyance rounds the
                // payload away: tests/regressions/fuzz_study.txt).
                prop_assert!(c.constraints.iter().all(|k| k.limit.is_finite()), "{c:?}");
                prop_assert!(
                    c.constraints.iter().all(|k| k.value.is_finite()
                        || (k.name.starts_with("slip_factor") && k.value == f64::INFINITY && k.passes)),
                    "{c:?}"
                );
                if let Some(s) = c.slip_factor_static {
                    prop_assert_eq!(s.is_infinite(), c.static_difference_n == 0.0, "{:?}", c);
                }
                let map = hoist::sweep::resonance::map(&study);
                prop_assert!(map.modes.iter().all(|m| m.constant_speed_hz.iter().all(|f| f.is_finite() && *f > 0.0)));
            }
            Err(hoist::Error::Invalid { path: p, field, value, allowed }) => {
                prop_assert_eq!(p, path.clone());
                prop_assert!(!field.is_empty() && !value.is_empty() && !allowed.is_empty());
            }
            Err(hoist::Error::Parse { path: p, message }) => {
                prop_assert_eq!(p, path.clone());
                prop_assert!(!message.is_empty());
            }
            Err(other) => prop_assert!(false, "unexpected error kind: {other}"),
        }
    }
}
