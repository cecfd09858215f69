//! A resumable load sweep: every finished (load, order) task is appended to
//! a journal (one JSON line, flushed) under a stable id derived from the
//! study file, the engine version and the task's parameters. A re-run of
//! the same sweep takes finished tasks from the journal and computes only
//! the rest, so a killed run loses nothing it had finished; the final
//! files are identical to an uninterrupted run's (f64 values round-trip
//! exactly through JSON).

use super::load::{LoadRow, Task, run_task, tasks};
use super::{Progress, map_cases};
use crate::error::{Error, Result};
use crate::output::sha256_hex;
use crate::study::Study;
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The file name of the journal of an unfinished sweep, in its output folder.
pub const JOURNAL: &str = "load_sweep.journal.jsonl";

#[derive(serde::Serialize, serde::Deserialize)]
struct Line {
    id: String,
    rows: Vec<LoadRow>,
}

/// Bumped whenever the numbers a task gives change (the solution methods,
/// not only the package version), so that a journal of older results is
/// not resumed into newer ones. 2: the drifting-tension constant-speed
/// stage (docs/model.md eq. (33c)); 3: the uncertainty bands' Magnus
/// stages (eqs. (33e), (33f)).
const NUMERICS: &str = "numerics 3";

/// The journal of one sweep.
pub struct Journal {
    path: PathBuf,
    key: String,
    done: HashMap<String, Vec<LoadRow>>,
    file: Mutex<std::fs::File>,
}

impl Journal {
    /// Open (or start) the journal at `path` for a study whose file bytes
    /// are `study_bytes`. Unreadable or truncated lines (a run killed while
    /// writing) are dropped.
    pub fn open(path: &Path, study_bytes: &[u8]) -> Result<Journal> {
        let key = sha256_hex(&[study_bytes, env!("CARGO_PKG_VERSION").as_bytes(), NUMERICS.as_bytes()].concat());
        let mut done = HashMap::new();
        let mut kept = String::new();
        if let Ok(text) = std::fs::read_to_string(path) {
            for line in text.split_inclusive('\n').filter(|l| l.ends_with('\n')) {
                if let Ok(l) = serde_json::from_str::<Line>(line) {
                    kept.push_str(line);
                    done.insert(l.id, l.rows);
                }
            }
        }
        crate::output::write_atomic(path, kept.as_bytes())?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| Error::io(path, e))?;
        Ok(Journal {
            path: path.to_path_buf(),
            key,
            done,
            file: Mutex::new(file),
        })
    }

    /// Open the journal at `path` for `study`, keyed by its study file
    /// and the runout trace it reads (if any).
    pub fn for_study(path: &Path, study: &crate::study::Study) -> Result<Journal> {
        let mut bytes = std::fs::read(&study.source).map_err(|e| Error::io(&study.source, e))?;
        if let Some(f) = &study.runout {
            bytes.extend_from_slice(f.sha256.as_bytes());
        }
        Journal::open(path, &bytes)
    }

    /// The stable id of a task of this study with these amplitudes.
    pub fn id(&self, task: &Task, amplitudes: &[f64]) -> String {
        self.id_scoped("", task, amplitudes)
    }

    /// The id of a task run under `scope` (e.g. one case of the
    /// uncertainty bands); the empty scope is the load sweep's own.
    pub fn id_scoped(&self, scope: &str, task: &Task, amplitudes: &[f64]) -> String {
        let amps: Vec<String> = amplitudes.iter().map(|a| format!("{:016x}", a.to_bits())).collect();
        // An empty scope (sample 0) adds nothing: the id of a sweep without phase samples.
        let scope = if scope.is_empty() {
            String::new()
        } else {
            format!("{scope}|")
        };
        // The mean rope (factor 1) adds no cell: the id of a sweep without the cells of eq. (54d).
        let cell = if task.factor == 1.0 {
            String::new()
        } else {
            format!("|cell {:016x}", task.factor.to_bits())
        };
        let text = format!(
            "{}|{scope}{:016x}|{}|{}{cell}",
            self.key,
            task.load.to_bits(),
            task.label(),
            amps.join(",")
        );
        sha256_hex(text.as_bytes())[..24].to_string()
    }

    /// Rows of a task finished by an earlier run.
    pub fn finished(&self, id: &str) -> Option<&Vec<LoadRow>> {
        self.done.get(id)
    }

    /// How many tasks an earlier run finished.
    pub fn finished_count(&self) -> usize {
        self.done.len()
    }

    /// Append a finished task (one whole line, flushed).
    pub fn record(&self, id: &str, rows: &[LoadRow]) -> Result<()> {
        let mut line = serde_json::to_string(&Line {
            id: id.to_string(),
            rows: rows.to_vec(),
        })
        .expect("rows serialise");
        line.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        f.write_all(line.as_bytes())
            .and_then(|()| f.flush())
            .map_err(|e| Error::io(&self.path, e))
    }

    /// Remove the journal once the sweep's files are written.
    pub fn finish(self) -> Result<()> {
        drop(self.file);
        std::fs::remove_file(&self.path).map_err(|e| Error::io(&self.path, e))
    }
}

/// The sweep with a journal: tasks finished by an earlier run are taken
/// from it, every new one is appended to it as soon as it finishes.
pub fn run_resumable(
    study: &Study,
    parallel: bool,
    progress: &dyn Progress,
    journal: &Journal,
) -> crate::Result<Vec<LoadRow>> {
    let rows = run_tasks_resumable(study, &tasks(study), parallel, progress, journal)?;
    Ok(super::deviation::fold(study, rows))
}

/// [`run_resumable`] over a given list of tasks; rows in the list's order.
pub fn run_tasks_resumable(
    study: &Study,
    tasks: &[Task],
    parallel: bool,
    progress: &dyn Progress,
    journal: &Journal,
) -> crate::Result<Vec<LoadRow>> {
    progress.start(tasks.len() as u64, "load sweep");
    let amps = &study.sweep.amplitudes;
    let rows = map_cases(tasks, parallel, progress, |t| {
        let id = journal.id(t, amps);
        if let Some(rows) = journal.finished(&id) {
            return Ok(rows.clone());
        }
        let rows = run_task(study, t);
        journal.record(&id, &rows)?;
        Ok(rows)
    });
    progress.finish();
    let rows: crate::Result<Vec<Vec<LoadRow>>> = rows.into_iter().collect();
    Ok(rows?.into_iter().flatten().collect())
}
