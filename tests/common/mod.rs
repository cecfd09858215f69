//! Helpers shared by the integration tests.
#![allow(dead_code)]

use hoist::model::catenary::{Catenary, OperatingPoint};
use hoist::model::excitation::{Excitation, Order, PhaseLaw};
use hoist::solve::dop853::NoObserver;
use hoist::solve::harmonic::{Harmonic, max_midspan};
use hoist::solve::{Dop853, Stats, Tolerances};
use std::path::{Path, PathBuf};

/// Path of a bundled study.
pub fn study_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies").join(name)
}

/// Text of a bundled study without its `[uncertainty]` section (tests
/// that derive studies from it add their own bands when they need them;
/// `tests/committed_reports.rs` runs the bundled files as they are).
pub fn study_text(name: &str) -> String {
    let text = std::fs::read_to_string(study_path(name)).unwrap();
    match text.find("\n[uncertainty]") {
        Some(start) => {
            let rest = &text[start + 1..];
            let end = rest.find("\n[").map_or(text.len(), |e| start + 1 + e + 1);
            format!("{}{}", &text[..start + 1], &text[end..])
        }
        None => text,
    }
}

/// Free vibration of `cat` from `y` at constant c² and V (no end motion)
/// over `periods` intervals of `period` [s], DOP853 at rtol 1e-11, atol
/// 1e-14 and steps of at most a twentieth of the period; `each` sees the
/// state at the end of every interval.
pub fn free_periods(
    cat: &Catenary,
    c2: f64,
    v: f64,
    y: &mut [f64],
    period: f64,
    periods: usize,
    mut each: impl FnMut(&[f64]),
) {
    let mut solver = Dop853::new(cat.dim());
    let tol = Tolerances {
        rtol: 1e-11,
        atol: vec![1e-14; cat.dim()],
    };
    let mut stats = Stats::default();
    let op = OperatingPoint {
        c2,
        v,
        ..OperatingPoint::default()
    };
    for k in 0..periods {
        let (t0, t1) = (k as f64 * period, (k + 1) as f64 * period);
        solver
            .integrate(
                |_, y, dy| cat.derivative(&op, y, dy),
                t0,
                t1,
                y,
                None,
                period / 20.0,
                &tol,
                &mut stats,
                &mut NoObserver,
            )
            .unwrap();
        each(y);
    }
}

/// max |y(L/2)| over [t0, t1] at constant c², V under e = A sin(Ωt).
#[allow(clippy::too_many_arguments)]
pub fn run_harmonic(
    cat: &Catenary,
    c2: f64,
    v: f64,
    a: f64,
    omega: f64,
    y: &mut [f64],
    t0: f64,
    t1: f64,
    rtol: f64,
) -> f64 {
    let h = Harmonic {
        c2,
        v,
        amplitude: a,
        omega,
    };
    max_midspan(cat, &h, y, t0, t1, rtol, &mut Stats::default()).unwrap()
}

/// The reproduction study at 80 m/s with a 40 t conveyance and payload
/// 20 t: valid as written, but at payload 0 the catenary wave speed falls
/// below the rope speed while decelerating.
pub fn fast_hoist_text() -> String {
    study_text("p16-reproduction.toml")
        .replace("max_speed_m_per_s = 9.31", "max_speed_m_per_s = 80")
        .replace("acceleration_m_per_s2 = 0.7", "")
        .replace(
            "stage_durations_s = [13.3, 59.4, 13.3]",
            "stage_durations_s = [13.3, 1.0, 13.3]",
        )
        .replace(
            "initial_vertical_rope_length_m = 699",
            "initial_vertical_rope_length_m = 1200",
        )
        .replace("self_mass_kg = 39500", "self_mass_kg = 40000")
        .replace("loads_kg = [0, 2500, 5000, 10000, 20000]", "loads_kg = [20000]")
        .replace("payload_range_kg = [0, 20000]", "payload_range_kg = [20000, 20000]")
}

/// `hoist -q run STUDY --out OUT` through the real binary, from the package root.
pub fn hoist_run(study: &Path, out: &Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["-q", "run"])
        .arg(study)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// The P16 reproduction study without its `[design]` section, with the
/// sweep's load step set to `load_step_kg` and, if given, a small `[design]`
/// section appended.
pub fn reproduction_with(load_step_kg: u32, design: &str) -> String {
    let text = study_text("p16-reproduction.toml")
        .split("\n[design]")
        .next()
        .unwrap()
        .replace("load_step_kg = 50", &format!("load_step_kg = {load_step_kg}"));
    if design.is_empty() {
        text
    } else {
        format!("{text}\n[design]\n{design}")
    }
}

/// The coarse reproduction study (sweep step 2000 kg) with its rope-tension
/// criteria replaced by `criteria` (kept when empty) and the `[design]`
/// section `design`, written to `dir`/designed.toml; returns its path.
pub fn designed_reproduction(dir: &Path, criteria: &str, design: &str) -> PathBuf {
    let text = reproduction_with(2000, "");
    let text = if criteria.is_empty() {
        text
    } else {
        replace_tension_criteria(&text, criteria)
    };
    let path = dir.join("designed.toml");
    std::fs::write(&path, text + "\n[design]\n" + design).unwrap();
    path
}

/// A study text with its bundled rope-tension criteria replaced by `criteria`
/// (lines for the `[criteria]` section).
pub fn replace_tension_criteria(text: &str, criteria: &str) -> String {
    let kept = text
        .lines()
        .filter(|l| !l.starts_with("permitted_static_tension") && !l.starts_with("static_tension_reading"))
        .collect::<Vec<_>>()
        .join("\n")
        + "\n";
    kept.replacen("[criteria]\n", &format!("[criteria]\n{criteria}\n"), 1)
}

/// The bundled drum winder made small: a 300 m shaft at 5 m/s, few modes,
/// a looser tolerance, no `[design]`; then the `extra` replacements (each
/// must occur).
pub fn small_winder_text(extra: &[(&str, &str)]) -> String {
    let mut t = without_section(&study_text("p19-winding-hoist.toml"), "design");
    let reps = [
        ("max_speed_m_per_s = 15.05559", "max_speed_m_per_s = 5"),
        (
            "stage_durations_s = [15.05559, 89.88882, 15.05559]",
            "stage_durations_s = [5, 55, 5]",
        ),
        (
            "initial_vertical_rope_length_m = 1600",
            "initial_vertical_rope_length_m = 320",
        ),
        ("modes = 60 ", "modes = 12 "),
        ("modes = 10 ", "modes = 6 "),
        ("rtol = 1e-7", "rtol = 1e-6"),
    ];
    for (from, to) in reps.iter().chain(extra) {
        assert!(t.contains(from), "the P19 study lacks {from:?}");
        t = t.replacen(from, to, 1);
    }
    t
}

/// A study text without its `[name]` section (up to the next section header).
pub fn without_section(text: &str, name: &str) -> String {
    let header = format!("\n[{name}]\n");
    let Some(k) = text.find(&header) else {
        return text.to_string();
    };
    let rest = &text[k + 1..];
    let end = rest[1..].find("\n[").map_or(rest.len(), |e| e + 2);
    format!("{}{}", &text[..k + 1], &rest[end..])
}

/// A nonzero start state of `cat` (as after some free motion) and the
/// state at t1 reached from it at t0 under the operating point `op(t)`, by
/// DOP853 at rtol 1e-12: the reference of the stage-propagator tests.
pub fn stage_reference(
    cat: &Catenary,
    op: impl Fn(f64) -> OperatingPoint,
    (t0, t1): (f64, f64),
) -> (Vec<f64>, Vec<f64>) {
    let n = cat.dim();
    let y0: Vec<f64> = (0..n).map(|i| 1e-4 * ((i as f64 * 0.61 + 0.3).sin())).collect();
    let mut reference = y0.clone();
    let tol = Tolerances {
        rtol: 1e-12,
        atol: vec![1e-16; n],
    };
    Dop853::new(n)
        .integrate(
            |t, y, dy| cat.derivative(&op(t), y, dy),
            t0,
            t1,
            &mut reference,
            None,
            0.01,
            &tol,
            &mut Stats::default(),
            &mut NoObserver,
        )
        .unwrap();
    (y0, reference)
}

/// |a − b| / |b| in the Euclidean norm.
pub fn relative_error(a: &[f64], b: &[f64]) -> f64 {
    let norm = |v: &mut dyn Iterator<Item = f64>| v.map(|x| x * x).sum::<f64>().sqrt();
    norm(&mut a.iter().zip(b).map(|(x, y)| x - y)) / norm(&mut b.iter().copied())
}

/// The wobble of the stage-propagator tests: orders 2 (at φ = 0.3 rad) and
/// 3, 1 mm each, on a sheave of radius `radius` [m] turning with the rope.
pub fn two_order_wobble(radius: f64) -> Excitation {
    Excitation {
        orders: vec![
            Order {
                m: 2,
                amplitude: 1e-3,
                phase: 0.3,
            },
            Order::new(3, 1e-3),
        ],
        radius,
        law: PhaseLaw::RopeTravel,
    }
}

/// Assert that `hoist run` exited as the report it wrote in `dir` says
/// (src/main.rs: 0 pass, 1 a criterion fails): 1 exactly when a verdict of
/// `summary.json` is FAIL (NOT CHECKED does not count), else 0; and the
/// summary's `outcome` agrees with its verdicts.
pub fn assert_run_exit(run: &std::process::Output, dir: &Path) {
    let stderr = String::from_utf8_lossy(&run.stderr);
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; exit {:?}: {stderr}", path.display(), run.status.code()));
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let verdicts = summary["verdicts"]
        .as_array()
        .unwrap_or_else(|| panic!("{}: no verdicts", path.display()));
    assert!(!verdicts.is_empty(), "{}: no verdicts", path.display());
    let fails = verdicts.iter().any(|v| v["status"] == "fail");
    let unchecked = verdicts.iter().any(|v| v["status"] == "unchecked");
    let (outcome, code) = match (fails, unchecked) {
        (true, _) => ("criterion_fails", 1),
        (false, true) => ("unchecked", 3),
        (false, false) => ("pass", 0),
    };
    assert_eq!(
        summary["outcome"],
        outcome,
        "{}: the outcome against the verdicts",
        path.display()
    );
    assert_eq!(
        run.status.code(),
        Some(code),
        "exit code against the verdicts of {}: {stderr}",
        path.display()
    );
}

/// Assert that `hoist sweep` or `hoist merge` exited as the sweep it wrote
/// in `dir` says: 1 exactly when the verdict of `sweep_summary.json` is
/// FAIL, else 0.
pub fn assert_sweep_exit(run: &std::process::Output, dir: &Path) {
    let stderr = String::from_utf8_lossy(&run.stderr);
    let path = dir.join("sweep_summary.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; exit {:?}: {stderr}", path.display(), run.status.code()));
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    let status = summary["verdict"]["status"]
        .as_str()
        .unwrap_or_else(|| panic!("{}: no verdict status", path.display()));
    assert!(
        matches!(status, "pass" | "fail" | "not_checked" | "unchecked"),
        "{}: verdict status {status}",
        path.display()
    );
    let code = match status {
        "fail" => 1,
        "unchecked" => 3,
        _ => 0,
    };
    assert_eq!(
        run.status.code(),
        Some(code),
        "exit code against the verdict {status} of {}: {stderr}",
        path.display()
    );
}

/// The property tests' configuration: `HOIST_FUZZ_CASES` cases (default
/// `default_cases`), failures persisted to `tests/regressions/<file>` and
/// replayed first, and a fixed random seed so that CI judges the same
/// cases on every run. Set `PROPTEST_RNG_SEED=<u64>` to explore others.
pub fn fuzz_config(default_cases: u32, file: &'static str) -> proptest::test_runner::Config {
    use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
    let mut config = Config {
        cases: std::env::var("HOIST_FUZZ_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default_cases),
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(file))),
        ..Config::default()
    };
    if matches!(config.rng_seed, RngSeed::Random) {
        config.rng_seed = RngSeed::Fixed(FUZZ_SEED);
    }
    config
}

/// The fixed seed of [`fuzz_config`].
pub const FUZZ_SEED: u64 = 0x486f_6973_7430;

/// Keys for [`edited`]: ("section.key", value or None to remove).
pub type Keys<'a> = Vec<(&'a str, Option<toml::Value>)>;

/// `text` (a study file) with keys ("section.key") set to a value or, with
/// `None`, removed; a key without a dot names a whole section.
pub fn edited(text: &str, keys: &[(&str, Option<toml::Value>)]) -> String {
    let mut table: toml::Table = toml::from_str(text).unwrap();
    for (key, value) in keys {
        let Some((section, field)) = key.split_once('.') else {
            match value {
                Some(v) => table.insert(key.to_string(), v.clone()),
                None => table.remove(*key),
            };
            continue;
        };
        let section = table
            .entry(section)
            .or_insert_with(|| toml::Value::Table(Default::default()))
            .as_table_mut()
            .unwrap();
        match value {
            Some(v) => {
                section.insert(field.to_string(), v.clone());
            }
            None => {
                section.remove(field);
            }
        }
    }
    toml::to_string(&table).unwrap()
}

/// A bundled study as [`study_text`] gives it, [`edited`]: loaded and
/// validated as a user's edited file would be. Panics (a test's setup) on
/// an invalid one.
pub fn study_with(name: &str, keys: &[(&str, Option<toml::Value>)]) -> hoist::study::Study {
    hoist::study::parse(&edited(&study_text(name), keys), &study_path(name)).unwrap()
}

/// Gaussian samples from a fixed seed (xorshift64*, Box–Muller).
pub fn normals(seed: u64, n: usize) -> Vec<f64> {
    let mut x = seed;
    let mut uniform = || {
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        ((x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos())
        .collect()
}

/// The bundled friction-hoist study with `from` replaced by `to` (which must occur).
pub fn friction_variant(from: &str, to: &str) -> String {
    let base = study_text("p16-friction-hoist.toml");
    assert!(base.contains(from), "base study lacks {from:?}");
    base.replacen(from, to, 1)
}

/// The error of `text` as a study file, through the library and through
/// `hoist check` (exit code 2, the message on stderr, no panic).
fn error_of(text: &str, dir: &Path) -> (String, String) {
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let lib = hoist::study::load(&path)
        .expect_err("study must be rejected")
        .to_string();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_hoist"))
        .arg("check")
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2), "exit code for {lib}");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    (lib, stderr)
}

/// `text` is refused naming the file and every one of `parts`, the same
/// message through the library and the binary.
pub fn expect_refused(text: &str, parts: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let (lib, stderr) = error_of(text, dir.path());
    assert!(lib.contains("bad.toml"), "message must name the file: {lib}");
    for p in parts {
        assert!(lib.contains(p), "message {lib:?} lacks {p:?}");
    }
    assert!(
        stderr.contains(&lib),
        "stderr {stderr:?} must carry the message {lib:?}"
    );
}
