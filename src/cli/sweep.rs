//! `hoist sweep`: the load sweep, the resonance map, the amplitude–frequency
//! curve and the P16 figures, written under `hoist-out/<study>/` (or `--out`).

use super::Outcome;
use super::progress::Bar;
use hoist::error::Result;
use hoist::output::write_atomic;
use hoist::study::{self, Study};
use hoist::sweep::journal::JOURNAL;
use hoist::sweep::journal::Journal;
use hoist::sweep::{load, uncertainty};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Output folder; default: hoist-out/<study name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run the cases one after another (same results as parallel, bit for bit).
    #[arg(long)]
    pub sequential: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Skip the charts (CSV and JSON only).
    #[arg(long)]
    pub no_charts: bool,
    /// Run only shard I of N (0-based; tasks with index % N == I) and write
    /// `load_sweep.shard-I-of-N.jsonl`; combine the shards with `hoist merge`.
    /// For a Slurm array: `--shard $SLURM_ARRAY_TASK_ID --of $SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, requires = "of")]
    pub shard: Option<usize>,
    /// Number of shards (with --shard).
    #[arg(long, requires = "shard")]
    pub of: Option<usize>,
}

/// Arguments of `hoist merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Study file (TOML) the shards were run from.
    pub study: PathBuf,
    /// Folders holding `load_sweep.shard-*.jsonl` files.
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder; default: hoist-out/<study name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the charts (CSV and JSON only).
    #[arg(long)]
    pub no_charts: bool,
}

/// File name of one shard's results.
pub fn shard_file(shard: usize, of: usize) -> String {
    format!("load_sweep.shard-{shard}-of-{of}.jsonl")
}

/// The load sweep covers the catenary of a friction hoist only.
fn friction_only(study: &hoist::study::Study) -> Result<()> {
    if study.kind == hoist::study::HoistKind::DrumWinder {
        return Err(hoist::Error::Usage {
            option: "STUDY".into(),
            value: study.source.display().to_string(),
            allowed: format!(
                "{} is a drum-winder study (hoist.kind = \"drum_winder\"); `hoist sweep` takes friction-hoist studies only (its load sweep and resonance map are of the friction-hoist catenary): a drum winder's load sweep runs in `hoist run` when the study has a [sweep] section (both spans at every load; docs/studies.md), and `hoist simulate --span …` runs one load",
                study.name
            ),
        });
    }
    Ok(())
}

pub fn run(args: &Args, quiet: bool) -> Result<Outcome> {
    let study = study::load(&args.study)?;
    friction_only(&study)?;
    let dir = super::out_dir(&args.out, &study);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| hoist::Error::Usage {
            option: "--threads".into(),
            value: args.threads.map_or("(default)".into(), |t| t.to_string()),
            allowed: e.to_string(),
        })?;
    let bar = Bar::new(quiet);
    let parallel = !args.sequential;
    if let (Some(shard), Some(of)) = (args.shard, args.of) {
        if of == 0 || shard >= of {
            return Err(hoist::Error::Usage {
                option: "--shard".into(),
                value: format!("{shard} --of {of}"),
                allowed: "needs 0 ≤ shard < of".into(),
            });
        }
        let path = dir.join(shard_file(shard, of));
        let journal = Journal::for_study(&path, &study)?;
        let tasks = load::shard_tasks(&study, shard, of);
        pool.install(|| hoist::sweep::journal::run_tasks_resumable(&study, &tasks, parallel, &bar, &journal))?;
        // The bands' tasks continue the numbering of the sweep's.
        let mut count = tasks.len();
        if let Some(spec) = &study.uncertainty {
            let offset = load::tasks(&study).len();
            let bands = uncertainty::shard_tasks(&study, spec, offset, shard, of);
            pool.install(|| uncertainty::run_tasks(&study, spec, &bands, parallel, &bar, Some(&journal)))?;
            count += bands.len();
        }
        if !quiet {
            eprintln!("shard {shard} of {of}: {count} tasks written to {}", path.display());
        }
        return Ok(Outcome::Pass);
    }
    let outcome = pool.install(|| write_all(&study, &dir, parallel, !args.no_charts, &bar, quiet))?;
    if !quiet {
        eprintln!("sweep written to {}", dir.display());
    }
    Ok(outcome)
}

/// `hoist merge`: check that the shards cover every task of the study's
/// sweep (listing the missing ones) and write the same files as an
/// unsharded `hoist sweep`.
pub fn merge(args: &MergeArgs, quiet: bool) -> Result<Outcome> {
    let study = study::load(&args.study)?;
    friction_only(&study)?;
    let dir = super::out_dir(&args.out, &study);
    let mut text = String::new();
    for d in &args.shards {
        let entries = std::fs::read_dir(d).map_err(|e| hoist::Error::io(d, e))?;
        let mut names: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("load_sweep.shard-"))
            })
            .collect();
        names.sort();
        for p in names {
            text.push_str(&std::fs::read_to_string(&p).map_err(|e| hoist::Error::io(&p, e))?);
            if !text.ends_with('\n') {
                text.push('\n');
            }
        }
    }
    write_atomic(&dir.join(JOURNAL), text.as_bytes())?;
    let journal = Journal::for_study(&dir.join(JOURNAL), &study)?;
    let amps = &study.sweep.amplitudes;
    let mut missing: Vec<String> = load::tasks(&study)
        .iter()
        .filter(|t| journal.finished(&journal.id(t, amps)).is_none())
        .map(|t| {
            let cell = if t.factor == 1.0 {
                String::new()
            } else {
                format!(", tension factor {:.4}", t.factor)
            };
            format!("{} ({} kg, order {}{cell})", journal.id(t, amps), t.load, t.choice)
        })
        .collect();
    let mut total = load::tasks(&study).len();
    if let Some(spec) = &study.uncertainty {
        let cases = uncertainty::cases(&study, spec);
        let bands = uncertainty::tasks(&study, spec);
        total += bands.len();
        missing.extend(
            bands
                .iter()
                .map(|t| (uncertainty::id(&journal, &cases[t.case], t, spec), t))
                .filter(|(id, _)| journal.finished(id).is_none())
                .map(|(id, t)| format!("{id} (uncertainty {}, {} kg)", cases[t.case].label, t.task.load)),
        );
    }
    drop(journal);
    if !missing.is_empty() {
        let _ = std::fs::remove_file(dir.join(JOURNAL));
        let shown: Vec<&str> = missing.iter().take(20).map(String::as_str).collect();
        return Err(hoist::Error::Usage {
            option: "hoist merge".into(),
            value: format!("{} shard folder(s)", args.shards.len()),
            allowed: format!(
                "{} of {} tasks are missing (run their shards first): {}{}",
                missing.len(),
                total,
                shown.join(", "),
                if missing.len() > shown.len() { ", …" } else { "" }
            ),
        });
    }
    let bar = Bar::new(quiet);
    let outcome = write_all(&study, &dir, true, !args.no_charts, &bar, quiet)?;
    if !quiet {
        eprintln!("merged sweep written to {}", dir.display());
    }
    Ok(outcome)
}

/// The sweep of `study` with its journal in `dir`, every file written
/// (the journal is removed once the rows are), and its verdict printed.
pub fn write_all(study: &Study, dir: &Path, parallel: bool, charts: bool, bar: &Bar, quiet: bool) -> Result<Outcome> {
    let journal = Journal::for_study(&dir.join(JOURNAL), study)?;
    let s = hoist::analysis::sweep::run(study, Some(&journal), parallel, charts, bar)?;
    hoist::report::sweep::write_rows(dir, &s)?;
    journal.finish()?;
    hoist::report::sweep::write_rest(dir, study, &s, charts)?;
    super::print_verdicts(std::slice::from_ref(&s.verdict), quiet);
    Ok(hoist::analysis::Outcome::of(std::slice::from_ref(&s.verdict)))
}
