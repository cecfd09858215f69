//! `manifest.json`: what produced a report folder, so a reader (and a test)
//! can tell whether it is current: engine version, the study file and its
//! SHA-256, start and end time, wall time per step, model settings.

pub use crate::output::sha256_hex;
use std::time::{SystemTime, UNIX_EPOCH};

/// The engine's source revision: the commit hash, with `+modified` when
/// the engine's tracked sources differed from it at build time (`unknown`
/// outside a git checkout; `src/build.rs`).
pub const SOURCE_REVISION: &str = env!("HOIST_SOURCE_REVISION");

/// The command line of this process, program by its file name, arguments
/// with spaces quoted: `hoist -q run studies/p16-reproduction.toml`.
pub fn command_line() -> String {
    let mut args = std::env::args();
    let program = args
        .next()
        .map(|p| {
            std::path::Path::new(&p)
                .file_name()
                .map_or(p.clone(), |f| f.to_string_lossy().into_owned())
        })
        .unwrap_or_else(|| "hoist".into());
    std::iter::once(program)
        .chain(args.map(|a| {
            if a.is_empty() || a.contains(char::is_whitespace) {
                format!("'{a}'")
            } else {
                a
            }
        }))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Seconds since the Unix epoch.
pub fn unix_now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs_f64())
        .unwrap_or(0.0)
}

/// UTC time as ISO 8601 (`2026-12-14T19:53:26Z`), from Unix seconds
/// (civil-from-days, H. Hinnant).
pub fn iso_utc(unix_s: f64) -> String {
    let secs = unix_s.floor() as i64;
    let days = secs.div_euclid(86_400);
    let tod = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        tod / 3600,
        tod % 3600 / 60,
        tod % 60
    )
}

/// Write `manifest.json` for a report folder: engine version, study file
/// and hash, times, per-step wall times and the model settings common to
/// every study, merged with the command's own `extra` fields.
pub fn write(
    dir: &std::path::Path,
    study: &crate::study::Study,
    started_unix_s: f64,
    steps: &[(String, f64)],
    extra: serde_json::Value,
) -> crate::Result<()> {
    let finished = unix_now();
    let mut manifest = serde_json::json!({
        "engine_version": env!("CARGO_PKG_VERSION"),
        "source_revision": SOURCE_REVISION,
        "command": command_line(),
        "study_name": study.name,
        "study_file": study.source.display().to_string(),
        "study_sha256": study.sha256,
        "runout_trace": study.runout.as_ref().map(|f| serde_json::json!({"file": f.path.display().to_string(), "sha256": f.sha256})),
        "started_utc": iso_utc(started_unix_s),
        "finished_utc": iso_utc(finished),
        "wall_s": finished - started_unix_s,
        "steps": steps.iter().map(|(n, s)| serde_json::json!({"step": n, "wall_s": s})).collect::<Vec<_>>(),
        "modes": study.modes,
        "rtol": study.solver.rtol,
        "atol_mm": study.solver.atol.map(|a| a * 1e3),
        "tension_law": study.tension_law.name(),
        "phase_law": study.phase_law.name(),
        "modal_damping_ratio": study.damping_ratio,
        "bending_stiffness_n_m2": study.high_orders.bending_stiffness,
        "bending_stiffness_source": study.high_orders.bending_source,
        "stiffness_damping_s": study.high_orders.stiffness_damping,
        "threads": rayon::current_num_threads(),
    });
    if let (Some(m), crate::model::motion::Shape::Trace { trace, .. }) =
        (manifest.as_object_mut(), study.profile.shape())
    {
        m.insert(
            "motion_trace".into(),
            serde_json::json!({"file": trace.path.display().to_string(), "sha256": trace.sha256}),
        );
    }
    if let (Some(m), serde_json::Value::Object(e)) = (manifest.as_object_mut(), extra) {
        m.extend(e);
    }
    crate::output::write_atomic(
        &dir.join("manifest.json"),
        serde_json::to_string_pretty(&manifest).expect("json").as_bytes(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        assert_eq!(iso_utc(0.0), "1970-01-01T00:00:00Z");
        assert_eq!(iso_utc(951_782_400.0), "2000-02-29T00:00:00Z");
        assert_eq!(iso_utc(1_797_278_006.0), "2026-12-14T19:53:26Z");
    }

    #[test]
    fn sha256_of_abc() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }
}
