//! The fuzz corpus kept in the repo (`tests/corpus/*.toml`): inputs that
//! once needed care (empty file, NaN, infinities, unicode names, a drum
//! winder with a `[design]` section, out-of-range counts, …). Each gives a
//! study or an error that names the file and, for a bad value, the field,
//! the value and what is allowed; `hoist check` exits 0 or 2, never panics.
//! Add a file here whenever the property tests (`fuzz_study.rs`,
//! `fuzz_cli.rs`) find a failure; proptest also saves its seeds to
//! `tests/regressions/`.

use std::process::Command;

#[test]
fn every_corpus_input_gives_a_study_or_a_named_error() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        count += 1;
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let lib = hoist::study::load(&path);
        match &lib {
            Ok(_) => assert!(name.starts_with("valid_"), "{name} should be rejected"),
            Err(hoist::Error::Invalid {
                path: p,
                field,
                value,
                allowed,
            }) => {
                assert_eq!(p, &path);
                assert!(!field.is_empty() && !value.is_empty() && !allowed.is_empty(), "{name}");
                assert!(value.len() < 200, "{name}: the value is printed readably: {value}");
            }
            Err(hoist::Error::Parse { path: p, message }) => {
                assert_eq!(p, &path);
                assert!(!message.is_empty());
            }
            Err(other) => panic!("{name}: unexpected error kind {other}"),
        }
        let out = Command::new(env!("CARGO_BIN_EXE_hoist"))
            .arg("check")
            .arg(&path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(
            out.status.code(),
            Some(if lib.is_ok() { 0 } else { 2 }),
            "{name}: {err}"
        );
        assert!(!err.contains("panicked"), "{name}: {err}");
        if lib.is_err() {
            assert!(err.contains(&name), "{name}: the message names the file: {err}");
        }
    }
    assert!(count >= 10, "{count} corpus files");
}
