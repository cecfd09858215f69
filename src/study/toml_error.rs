//! Study-file parse errors in words: a missing section names the section
//! and the keys it needs; a wrong type names the key, the value and the
//! kind of value wanted with its unit ("a number in m/s"); the line is
//! quoted with a caret under the value. The raw TOML message is kept for
//! every other case.

/// The sections every study must have, each with its required keys (the
/// other keys have defaults: docs/studies.md).
pub const REQUIRED_SECTIONS: [(&str, &[&str]); 8] = [
    ("study", &["name"]),
    ("hoist", &["kind", "head_ropes", "tail_ropes"]),
    ("rope", &["linear_density_kg_per_m", "axial_stiffness_n"]),
    ("conveyance", &["self_mass_kg", "full_payload_kg"]),
    ("cycle", &["max_speed_m_per_s", "initial_vertical_rope_length_m"]),
    ("catenary", &["length_m"]),
    ("sheave", &["diameter_m"]),
    ("excitation", &["amplitudes_mm"]),
];

/// The unit a key's name ends with, in words ("m/s", "kg"), if any.
pub fn unit_of_key(key: &str) -> Option<&'static str> {
    // Longest suffix first: `_rad_per_s` before `_s`, `_m_per_s2` before `_m`.
    const UNITS: [(&str, &str); 18] = [
        ("_rad_per_s", "rad/s"),
        ("_m_per_s2", "m/s²"),
        ("_m_per_s", "m/s"),
        ("_kg_per_m", "kg/m"),
        ("_n_s_per_m", "N·s/m"),
        ("_n_per_m", "N/m"),
        ("_kg_m2", "kg·m²"),
        ("_kg", "kg"),
        ("_mm", "mm"),
        ("_km", "km"),
        ("_m", "m"),
        ("_n", "N"),
        ("_kn", "kN"),
        ("_s", "s"),
        ("_hz", "Hz"),
        ("_deg", "degrees"),
        ("_percent", "%"),
        ("_mpa", "MPa"),
    ];
    UNITS.iter().find(|(s, _)| key.ends_with(s)).map(|(_, u)| *u)
}

/// What serde's "expected …" means, in words.
fn wanted(expected: &str) -> Option<&'static str> {
    Some(match expected.trim() {
        "f64" | "f32" => "a number",
        "i64" | "i32" | "u64" | "u32" | "usize" | "u8" | "u16" | "i8" | "i16" => "a whole number",
        "a boolean" | "bool" => "true or false",
        "a string" => "a quoted string",
        "a sequence" => "a list in brackets, e.g. [1, 2]",
        _ => return None,
    })
}

/// (line, column) 1-based of byte `at` in `text`, and the line itself.
fn locate(text: &str, at: usize) -> (usize, usize, &str) {
    let at = at.min(text.len());
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    let line = text[..at].matches('\n').count() + 1;
    let column = text[start..at].chars().count() + 1;
    (line, column, &text[start..end])
}

/// The name of a `[section]` or `[[array.table]]` header line, without its
/// brackets and any trailing comment.
fn header_name(line: &str) -> String {
    let line = line.split('#').next().unwrap_or(line).trim();
    line.trim_start_matches('[').trim_end_matches(']').trim().to_string()
}

/// The dotted key a byte position belongs to: the `[section]` above it and
/// the key of its line (`section.key`).
fn key_at(text: &str, at: usize) -> Option<String> {
    let (_, _, line) = locate(text, at);
    let key = line.split('=').next().filter(|_| line.contains('='))?.trim();
    let section = text[..at.min(text.len())]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(header_name);
    Some(match section {
        Some(s) => format!("{s}.{key}"),
        None => key.to_string(),
    })
}

/// The 1-based line where the key of the line at byte `at` is first given
/// in the same section (for a duplicate key).
fn first_line_of(text: &str, at: usize) -> Option<usize> {
    let (line, _, source) = locate(text, at);
    let key = source.split('=').next()?.trim();
    let lines: Vec<&str> = text.lines().collect();
    let start = lines[..line - 1]
        .iter()
        .rposition(|l| l.trim().starts_with('['))
        .map_or(0, |i| i + 1);
    (start..line - 1)
        .find(|&i| lines[i].split('=').next().is_some_and(|k| k.trim() == key) && lines[i].contains('='))
        .map(|i| i + 1)
}

/// The message for a study file that is not valid TOML or does not match
/// the schema.
pub fn describe(error: &toml::de::Error, text: &str) -> String {
    let message = error.message().trim();
    let span = error.span();
    // A required section missing: serde reports it at the top-level table.
    if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
        && let Some((section, keys)) = REQUIRED_SECTIONS.iter().find(|(s, _)| *s == field)
        && span
            .as_ref()
            .is_none_or(|s| s.start == 0 || !text[..s.start].contains('['))
    {
        return format!(
            "the section [{section}] is missing; it needs the key{} {} (docs/studies.md lists them with their units)",
            if keys.len() == 1 { "" } else { "s" },
            keys.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
        );
    }
    let Some(span) = span else {
        return message.to_string();
    };
    let (line, column, source) = locate(text, span.start);
    let caret = format!("{:width$}^", "", width = source[..].chars().take(column - 1).count());
    let what = if let Some(rest) = message.strip_prefix("invalid type: ")
        && let Some((found, expected)) = rest.split_once(", expected ")
        && let Some(w) = wanted(expected)
    {
        let key = key_at(text, span.start);
        let unit = key
            .as_deref()
            .and_then(|k| unit_of_key(k.rsplit('.').next().unwrap_or(k)));
        let wanted = match unit {
            Some(u) if w.starts_with("a ") && w.ends_with("number") => format!("{w} in {u}"),
            _ => w.to_string(),
        };
        let hint = if found.starts_with("string") && w.contains("number") {
            " (write it without quotes)"
        } else {
            ""
        };
        match key {
            Some(k) => format!("`{k}` must be {wanted}, not {found}{hint}"),
            None => format!("expected {wanted}, found {found}{hint}"),
        }
    } else if let Some(field) = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'))
    {
        let section = key_at(text, span.start).or_else(|| source.trim().starts_with('[').then(|| header_name(source)));
        match section {
            Some(s) => format!("[{s}] lacks the required key `{field}`"),
            None => format!("the required key `{field}` is missing"),
        }
    } else if message.starts_with("duplicate key") && source.trim_start().starts_with('[') {
        format!("the section [{}] is given twice: keep one", header_name(source))
    } else if message.starts_with("duplicate key")
        && let Some(k) = key_at(text, span.start)
    {
        // The span is the repeated key itself: inside an inline table it is
        // not the key the line starts with.
        let repeated = text.get(span.clone()).unwrap_or("").trim().trim_matches('"');
        let line_key = k.rsplit('.').next().unwrap_or(&k);
        if !repeated.is_empty() && repeated != line_key {
            format!("`{repeated}` is given twice in `{k}`: keep one")
        } else {
            match first_line_of(text, span.start) {
                Some(first) => format!("`{k}` is given twice, on line {first} and here: keep one"),
                None => format!("`{k}` is given twice: keep one"),
            }
        }
    } else {
        message.to_string()
    };
    format!("line {line}, column {column}: {what}\n{line:>4} | {source}\n     | {caret}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_of(text: &str) -> String {
        let e = toml::from_str::<crate::study::file::StudyFile>(text).unwrap_err();
        describe(&e, text)
    }

    const MINIMAL: &str = "[study]\nname = \"x\"\n[hoist]\nkind = \"friction\"\nhead_ropes = 4\ntail_ropes = 3\n\
        [rope]\nlinear_density_kg_per_m = 7.7\naxial_stiffness_n = 1e8\n\
        [conveyance]\nself_mass_kg = 39500\nfull_payload_kg = 20000\n\
        [cycle]\nmax_speed_m_per_s = 9.31\nstage_durations_s = [13.3, 59.4, 13.3]\ninitial_vertical_rope_length_m = 699\ninitial_tail_rope_length_m = 14\n\
        [catenary]\nlength_m = 43.88\n[sheave]\ndiameter_m = 4.5\n[excitation]\namplitudes_mm = [1.0]\n";

    /// The list of required sections and keys is the schema's: the minimal
    /// file parses, and removing any one key or section is refused with a
    /// message that names it.
    #[test]
    fn required_keys_are_the_schemas() {
        toml::from_str::<crate::study::file::StudyFile>(MINIMAL).unwrap();
        for (section, keys) in REQUIRED_SECTIONS {
            let header = format!("[{section}]\n");
            let start = MINIMAL.find(&header).unwrap();
            let end = MINIMAL[start..].find("\n[").map_or(MINIMAL.len(), |e| start + e + 1);
            let without = format!("# a comment\n{}{}", &MINIMAL[..start], &MINIMAL[end..]);
            let m = error_of(&without);
            assert!(m.contains(&format!("[{section}] is missing")), "{m}");
            for k in keys {
                assert!(m.contains(k), "{m}");
                let line = MINIMAL.lines().find(|l| l.starts_with(&format!("{k} ="))).unwrap();
                let text = MINIMAL.replace(&format!("{line}\n"), "");
                if *k == "amplitudes_mm" || *k == "max_speed_m_per_s" {
                    // optional in the schema (a runout trace may stand in
                    // for the amplitudes, a logged trip for the speed): the
                    // validation names them
                    // (`tests/bad_input.rs::no_amplitudes_and_no_trace`,
                    // `tests/bad_input.rs::no_top_speed`)
                    toml::from_str::<crate::study::file::StudyFile>(&text).unwrap();
                    continue;
                }
                let m = error_of(&text);
                assert!(m.contains(&format!("`{k}`")), "{k}: {m}");
            }
        }
    }

    /// A key given twice is named, with the line it was first given on; in
    /// an inline table, with the table's key; a section given twice, by name.
    #[test]
    fn a_duplicate_key_is_named() {
        let inline = format!("{MINIMAL}[uncertainty]\ncatenary_length_m = {{ min = 1, min = 2 }}\n");
        let m = error_of(&inline);
        assert!(
            m.contains("`min` is given twice in `uncertainty.catenary_length_m`"),
            "{m}"
        );
        let m = error_of(&format!("{MINIMAL}[sheave]\ndiameter_m = 5\n"));
        assert!(m.contains("the section [sheave] is given twice"), "{m}");
        let text = MINIMAL.replace("length_m = 43.88\n", "length_m = 43.88\n# again\nlength_m = 44\n");
        let m = error_of(&text);
        let first = text.lines().position(|l| l == "length_m = 43.88").unwrap() + 1;
        assert!(
            m.contains(&format!("`catenary.length_m` is given twice, on line {first} and here")),
            "{m}"
        );
    }

    #[test]
    fn a_string_for_a_number_names_the_key_and_unit() {
        let m = error_of(&MINIMAL.replace("max_speed_m_per_s = 9.31", "max_speed_m_per_s = \"9.31\""));
        assert!(
            m.contains(
                "`cycle.max_speed_m_per_s` must be a number in m/s, not string \"9.31\" (write it without quotes)"
            ),
            "{m}"
        );
        assert!(m.contains("| max_speed_m_per_s = \"9.31\""), "{m}");
        assert!(!m.contains("f64"), "{m}");
        let m = error_of(&MINIMAL.replace("head_ropes = 4", "head_ropes = 4.5"));
        assert!(m.contains("`hoist.head_ropes` must be a whole number"), "{m}");
        // a header with a comment, and the unit of a longer suffix
        let m = error_of(
            &MINIMAL
                .replace("[cycle]\n", "[cycle]  # the drive\n")
                .replace("max_speed_m_per_s = 9.31", "max_speed_m_per_s = true"),
        );
        assert!(m.contains("`cycle.max_speed_m_per_s` must be a number in m/s"), "{m}");
        assert_eq!(unit_of_key("omega_rad_per_s"), Some("rad/s"));
        assert_eq!(unit_of_key("acceleration_m_per_s2"), Some("m/s²"));
        assert_eq!(unit_of_key("length_m"), Some("m"));
    }
}
