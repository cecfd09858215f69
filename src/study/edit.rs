//! A study file with a friction-hoist design change written into its text:
//! the recommended design as a study a user can run, read and sign. The
//! user's comments, key order and layout stay (`toml_edit`); each changed
//! value carries a comment with the value it replaces.
//!
//! The change is written as the study's own fields: an added preload Δp as
//! the conveyance mass it adds to both sides (`conveyance.self_mass_kg`), a
//! catenary length as `catenary.length_m`, and a maximum speed as
//! `cycle.max_speed_m_per_s` with the stage durations that keep the travel
//! and the accelerations (docs/model.md §12; a cycle written from its
//! travel, an S-curve or a logged trip, gets the speed alone: the trip's is
//! its time scale, eq. (3d)). Values are written exactly
//! as the search found them (a design on a resonance edge can pass and its
//! rounded twin fail); the comment gives them rounded. Uncertainty ranges of a
//! changed quantity move with it (an as-built tolerance is about the
//! design value), and the published values and remedies of the original
//! design are left out (they describe another design).

use super::Study;
use crate::error::{Error, Result};
use toml_edit::{DocumentMut, Item, Value, value};

/// A friction-hoist design change, in the study's terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Change {
    /// Preload added to both conveyances Δp [kg].
    pub added_preload_kg: f64,
    /// The catenary length L_c [m].
    pub catenary_length_m: f64,
    /// The maximum speed v_max [m/s].
    pub max_speed_m_per_s: f64,
}

/// The study file text `text` of `study` with change `d` applied, named
/// `<name>-recommended`, headed by the comment lines `header`; the text is
/// read back and must be the changed design.
pub fn with_design(text: &str, study: &Study, d: &Change, header: &[String]) -> Result<String> {
    let invalid = |field: &str, why: String| Error::Invalid {
        path: study.source.clone(),
        field: field.into(),
        value: "(the study file's text)".into(),
        allowed: why,
    };
    let mut doc: DocumentMut = text
        .parse()
        .map_err(|e: toml_edit::TomlError| invalid("(file)", format!("a TOML document: {e}")))?;
    let name = format!("{}-recommended", study.name);
    set(
        &mut doc,
        "study",
        "name",
        value(name.clone()),
        &format!("was \"{}\"", study.name),
    )
    .map_err(|why| invalid("study.name", why))?;
    let dp = d.added_preload_kg;
    if dp != 0.0 {
        let m = study.ropes.conveyance_mass + dp;
        set(
            &mut doc,
            "conveyance",
            "self_mass_kg",
            value(m),
            &format!(
                "recommended: +{:.0} kg preload on both conveyances (was {})",
                dp,
                crate::output::num(study.ropes.conveyance_mass)
            ),
        )
        .map_err(|why| invalid("conveyance.self_mass_kg", why))?;
    }
    let dl = d.catenary_length_m - study.catenary_length;
    if dl.abs() > 1e-9 {
        set(
            &mut doc,
            "catenary",
            "length_m",
            value(d.catenary_length_m),
            &format!(
                "recommended: {:.3} m (was {})",
                d.catenary_length_m,
                crate::output::num(study.catenary_length)
            ),
        )
        .map_err(|why| invalid("catenary.length_m", why))?;
        shift_distribution(&mut doc, "catenary_length_m", dl);
    }
    let dv = d.max_speed_m_per_s - study.profile.max_speed();
    if dv.abs() > 1e-9 {
        let p = study
            .profile
            .with_max_speed(d.max_speed_m_per_s)
            .ok_or_else(|| invalid("cycle.max_speed_m_per_s", "a speed the travel can reach".into()))?;
        set(
            &mut doc,
            "cycle",
            "max_speed_m_per_s",
            value(p.max_speed()),
            &format!(
                "recommended: {:.3} m/s (was {})",
                p.max_speed(),
                crate::output::num(study.profile.max_speed())
            ),
        )
        .map_err(|why| invalid("cycle.max_speed_m_per_s", why))?;
        // A cycle written as travel and accelerations follows the speed by
        // itself; one written as durations gets the new durations.
        let from_travel = doc
            .get("cycle")
            .and_then(Item::as_table_like)
            .is_some_and(|t| t.contains_key("travel_m"));
        if !from_travel {
            let durations: toml_edit::Array = p.durations().iter().copied().collect();
            set(
                &mut doc,
                "cycle",
                "stage_durations_s",
                Item::Value(Value::Array(durations)),
                "the same travel and accelerations at the recommended speed",
            )
            .map_err(|why| invalid("cycle.stage_durations_s", why))?;
        }
        shift_distribution(&mut doc, "max_speed_m_per_s", dv);
    }
    // The input files a study names relative to itself would not be found
    // beside the recommended file, which lives in the run's folder: they
    // are written as absolute paths.
    let traces = [
        (
            "cycle",
            "motion_trace",
            match study.profile.shape() {
                crate::model::motion::Shape::Trace { trace, .. } => Some(trace.path.clone()),
                _ => None,
            },
        ),
        (
            "excitation",
            "runout_trace",
            study.runout.as_ref().map(|f| f.path.clone()),
        ),
    ];
    for (table, key, file) in traces {
        let Some(file) = file else { continue };
        let absolute = std::fs::canonicalize(&file).map_err(|e| Error::Io {
            path: file.clone(),
            source: e,
        })?;
        set(
            &mut doc,
            table,
            key,
            value(absolute.display().to_string()),
            "the study's file, as an absolute path (the recommended file lives in the run's folder)",
        )
        .map_err(|why| invalid(&format!("{table}.{key}"), why))?;
    }
    let mut header = header.to_vec();
    if let Some(reference) = doc.get_mut("reference").and_then(Item::as_table_mut) {
        let published = reference.remove("published").is_some();
        let remedy = reference.remove("remedy").is_some();
        if published || remedy {
            header.push(
                "[[reference.published]] and [[reference.remedy]] are left out: they describe the original design, not this one."
                    .into(),
            );
        }
    }
    let mut out = String::new();
    for line in &header {
        out.push_str(&format!("# {line}\n"));
    }
    out.push('\n');
    out.push_str(&doc.to_string());
    // The file must be the design it says it is.
    let back = super::parse(&out, &study.source)?;
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
    let expected_mass = study.ropes.conveyance_mass + d.added_preload_kg;
    if !(same(back.ropes.conveyance_mass, expected_mass)
        && same(back.catenary_length, d.catenary_length_m)
        && same(back.profile.max_speed(), d.max_speed_m_per_s))
    {
        return Err(invalid(
            "(recommended design)",
            format!(
                "a file that reads back as the design (M_c = {expected_mass} kg, L_c = {} m, v = {} m/s); it reads M_c = {} kg, L_c = {} m, v = {} m/s",
                d.catenary_length_m,
                d.max_speed_m_per_s,
                back.ropes.conveyance_mass,
                back.catenary_length,
                back.profile.max_speed()
            ),
        ));
    }
    Ok(out)
}

/// Set `[table] key = item` with a trailing comment `note`, keeping the
/// line's place; an error when the table is missing.
fn set(doc: &mut DocumentMut, table: &str, key: &str, item: Item, note: &str) -> std::result::Result<(), String> {
    let t = doc
        .get_mut(table)
        .and_then(Item::as_table_like_mut)
        .ok_or_else(|| format!("a [{table}] section"))?;
    let mut item = item;
    if let Some(v) = item.as_value_mut() {
        v.decor_mut().set_prefix(" ");
        v.decor_mut().set_suffix(format!(" # {note}"));
    }
    // Replace the value in place: the key keeps its place and the comment
    // lines above it (inserting anew would reset the key's decor).
    match t.get_mut(key) {
        Some(existing) => *existing = item,
        None => {
            t.insert(key, item);
        }
    }
    Ok(())
}

/// Move the `[uncertainty]` range of `key` by `delta` (its min, max and mean).
fn shift_distribution(doc: &mut DocumentMut, key: &str, delta: f64) {
    let Some(dist) = doc
        .get_mut("uncertainty")
        .and_then(Item::as_table_like_mut)
        .and_then(|t| t.get_mut(key))
        .and_then(Item::as_table_like_mut)
    else {
        return;
    };
    for k in ["min", "max", "mean"] {
        let x = dist
            .get(k)
            .and_then(|i| i.as_float().or_else(|| i.as_integer().map(|n| n as f64)));
        if let (Some(x), Some(slot)) = (x, dist.get_mut(k)) {
            let decor = slot.as_value().map(|v| v.decor().clone());
            let mut v = Value::from(x + delta);
            if let Some(d) = decor {
                *v.decor_mut() = d;
            }
            *slot = Item::Value(v);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bounds of the study's catenary-length uncertainty [m].
    fn length_bounds(s: &Study) -> (f64, f64) {
        let u = s.uncertainty.as_ref().unwrap();
        let lc = u
            .parameters
            .iter()
            .find(|p| p.parameter.key() == "catenary_length_m")
            .unwrap();
        lc.distribution.bounds()
    }

    #[test]
    fn the_change_is_written_as_the_study_fields_and_the_comments_stay() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml");
        let text = std::fs::read_to_string(&path).unwrap();
        let study = crate::study::load(&path).unwrap();
        let d = Change {
            added_preload_kg: 500.0,
            catenary_length_m: 42.5,
            max_speed_m_per_s: 9.0,
        };
        let out = with_design(&text, &study, &d, &["header".into()]).unwrap();
        assert!(out.starts_with("# header\n"));
        assert!(out.contains("recommended: +500 kg preload on both conveyances (was 39500)"));
        let back: crate::study::Study = crate::study::parse(&out, &path).unwrap();
        assert_eq!(back.name, "p16-reproduction-recommended");
        assert!((back.ropes.conveyance_mass - (study.ropes.conveyance_mass + 500.0)).abs() < 1e-9);
        assert!((back.catenary_length - 42.5).abs() < 1e-12);
        assert!((back.profile.max_speed() - 9.0).abs() < 1e-12);
        assert!((back.profile.travel() - study.profile.travel()).abs() < 1e-3);
        // Comments of untouched lines survive; the uncertainty range moves with the length.
        assert!(out.contains("P16 reproduction reading"));
        assert!(out.contains("# V: R = 2.25 m"));
        let (lo, hi) = length_bounds(&back);
        assert!(
            (lo - (43.58 - 1.38)).abs() < 1e-9 && (hi - (44.18 - 1.38)).abs() < 1e-9,
            "{lo} {hi}"
        );
        assert!(!out.contains("[[reference.published]]\n"));
        assert!(out.contains("[[reference.sources]]"));
        assert!(out.contains("# [[reference.published]] and [[reference.remedy]] are left out"));
    }

    /// A comment line above a changed key stays, integer uncertainty
    /// bounds move, and a speed change keeps the acceleration cross-check
    /// valid (the file loads).
    #[test]
    fn comments_above_changed_keys_and_integer_bounds_survive() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml");
        let text = std::fs::read_to_string(&path)
            .unwrap()
            .replacen("length_m = 43.88", "# the as-built lower catenary\nlength_m = 43.88", 1)
            .replacen(
                "catenary_length_m = { distribution = \"uniform\", min = 43.58, max = 44.18 }",
                "catenary_length_m = { distribution = \"uniform\", min = 43, max = 45 }",
                1,
            );
        let study = crate::study::parse(&text, &path).unwrap();
        let d = Change {
            added_preload_kg: 0.0,
            catenary_length_m: 42.0,
            max_speed_m_per_s: 8.5,
        };
        let out = with_design(&text, &study, &d, &[]).unwrap();
        assert!(out.contains("# the as-built lower catenary\nlength_m = 42"), "{out}");
        let back = crate::study::parse(&out, &path).unwrap();
        let (lo, hi) = length_bounds(&back);
        assert!((lo - 41.12).abs() < 1e-9 && (hi - 43.12).abs() < 1e-9, "{lo} {hi}");
        assert!((back.profile.max_speed() - 8.5).abs() < 1e-12);
        assert!((back.profile.stage_acceleration(0) - study.profile.stage_acceleration(0)).abs() < 1e-12);
        assert!((back.profile.travel() - study.profile.travel()).abs() < 1e-6);
    }
}
