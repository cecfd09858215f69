//! `hoist sweep`: the load sweep, the resonance map, the amplitude–frequency
//! curve and the P16 figures, written under `reports/<study>/`.

use super::Outcome;
use super::progress::Bar;
use crate::chart::{self, figures};
use crate::error::Result;
use crate::model::excitation::Order;
use crate::output::{Csv, num, write_atomic};
use crate::solve::{Case, simulate_cycle};
use crate::study::{self, Study};
use crate::sweep::journal::Journal;
use crate::sweep::{frequency, load, resonance};
use std::path::{Path, PathBuf};

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Output folder; default: reports/<study name>.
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
    /// Output folder; default: reports/<study name>.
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

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}")).unwrap_or_default()
}

/// The journal of an unfinished sweep, in the output folder.
pub const JOURNAL: &str = "load_sweep.journal.jsonl";

/// `load_sweep.csv`.
pub fn load_sweep_csv(rows: &[load::LoadRow]) -> Csv {
    let mut csv = Csv::new(&crate::sweep::load::COLUMNS);
    for r in rows {
        csv.row(&[
            num(r.load_kg),
            r.order.clone(),
            num(r.amplitude_mm),
            opt(r.max_abs_midspan_mm, 6),
            opt(r.time_of_max_s, 4),
            opt(r.f1_min_hz, 6),
            opt(r.f1_max_hz, 6),
            opt(r.max_tension_kn, 4),
            r.status.clone(),
            r.phases_deg.clone(),
        ]);
    }
    csv
}

/// The load sweep covers the catenary of a friction hoist only.
fn friction_only(study: &crate::study::Study) -> Result<()> {
    if study.kind == crate::study::HoistKind::DrumWinder {
        return Err(crate::Error::Usage {
            option: "STUDY".into(),
            value: study.source.display().to_string(),
            allowed: "a friction-hoist study: the load sweep and resonance map cover the friction-hoist catenary; for a drum winder use `hoist run` (per-order histories, totals, tolerance curves) or `hoist simulate --span …`".into(),
        });
    }
    Ok(())
}

pub fn run(args: &Args, quiet: bool) -> Result<Outcome> {
    let study = study::load(&args.study)?;
    friction_only(&study)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("reports").join(&study.name));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| crate::Error::Usage {
            option: "--threads".into(),
            value: format!("{:?}", args.threads),
            allowed: e.to_string(),
        })?;
    let bar = Bar::new(quiet);
    let parallel = !args.sequential;
    if let (Some(shard), Some(of)) = (args.shard, args.of) {
        if of == 0 || shard >= of {
            return Err(crate::Error::Usage {
                option: "--shard".into(),
                value: format!("{shard} --of {of}"),
                allowed: "needs 0 ≤ shard < of".into(),
            });
        }
        let path = dir.join(shard_file(shard, of));
        let journal = Journal::for_study(&path, &study)?;
        let tasks = load::shard_tasks(&study, shard, of);
        pool.install(|| load::run_tasks_resumable(&study, &tasks, parallel, &bar, &journal))?;
        if !quiet {
            eprintln!(
                "shard {shard} of {of}: {} tasks written to {}",
                tasks.len(),
                path.display()
            );
        }
        return Ok(Outcome::Pass);
    }
    let outcome = pool
        .install(|| write_all(&study, &dir, parallel, !args.no_charts, &bar))?
        .outcome;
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
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("reports").join(&study.name));
    let mut text = String::new();
    for d in &args.shards {
        let entries = std::fs::read_dir(d).map_err(|e| crate::Error::io(d, e))?;
        let mut names: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().starts_with("load_sweep.shard-"))
            })
            .collect();
        names.sort();
        for p in names {
            text.push_str(&std::fs::read_to_string(&p).map_err(|e| crate::Error::io(&p, e))?);
            if !text.ends_with('\n') {
                text.push('\n');
            }
        }
    }
    write_atomic(&dir.join(JOURNAL), text.as_bytes())?;
    let journal = Journal::for_study(&dir.join(JOURNAL), &study)?;
    let amps = &study.sweep.amplitudes;
    let missing: Vec<String> = load::tasks(&study)
        .iter()
        .filter(|t| journal.finished(&journal.id(t, amps)).is_none())
        .map(|t| format!("{} ({} kg, order {})", journal.id(t, amps), t.load, t.choice))
        .collect();
    drop(journal);
    if !missing.is_empty() {
        let _ = std::fs::remove_file(dir.join(JOURNAL));
        let shown: Vec<&str> = missing.iter().take(20).map(String::as_str).collect();
        return Err(crate::Error::Usage {
            option: "hoist merge".into(),
            value: format!("{} shard folder(s)", args.shards.len()),
            allowed: format!(
                "{} of {} tasks are missing (run their shards first): {}{}",
                missing.len(),
                load::tasks(&study).len(),
                shown.join(", "),
                if missing.len() > shown.len() { ", …" } else { "" }
            ),
        });
    }
    let bar = Bar::new(quiet);
    let outcome = write_all(&study, &dir, true, !args.no_charts, &bar)?.outcome;
    if !quiet {
        eprintln!("merged sweep written to {}", dir.display());
    }
    Ok(outcome)
}

/// Does a sweep row count for the PASS/FAIL verdict? Inside the operating
/// load range, at an amplitude no larger than the study's design amplitude.
pub fn verdict_row(study: &Study, r: &load::LoadRow) -> bool {
    let design_mm = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max) * 1e3;
    let (lo, hi) = study.payload_range;
    r.load_kg >= lo - 1e-9 && r.load_kg <= hi + 1e-9 && r.amplitude_mm <= design_mm * (1.0 + 1e-9)
}

/// What the sweep produced, for the report.
pub struct SweepOutputs {
    pub rows: Vec<load::LoadRow>,
    pub map: resonance::ResonanceMap,
    pub outcome: Outcome,
    pub wall_s: f64,
}

/// Everything `hoist sweep` writes; also used by `hoist run`.
pub fn write_all(
    study: &Study,
    dir: &Path,
    parallel: bool,
    charts: bool,
    bar: &dyn crate::sweep::Progress,
) -> Result<SweepOutputs> {
    let started = std::time::Instant::now();
    // 1. load sweep, resumable: a killed run continues where it stopped
    let journal = Journal::for_study(&dir.join(JOURNAL), study)?;
    let resumed = journal.finished_count();
    let rows = load::run_resumable(study, parallel, bar, &journal)?;
    let sweep_s = started.elapsed().as_secs_f64();
    load_sweep_csv(&rows).write(&dir.join("load_sweep.csv"))?;
    write_atomic(
        &dir.join("load_sweep.json"),
        serde_json::to_string(&rows).expect("rows serialise").as_bytes(),
    )?;
    journal.finish()?;

    // 2. resonance map
    let map = resonance::map(study);
    write_atomic(
        &dir.join("resonance_map.json"),
        serde_json::to_string(&map).expect("map serialises").as_bytes(),
    )?;
    let mut cx = Csv::new(&[
        "order",
        "mode",
        "axis",
        "value",
        "band_from",
        "band_to",
        "frequency_hz",
        "at_load_kg",
    ]);
    for c in &map.crossings {
        cx.row(&[
            c.order.to_string(),
            c.mode.to_string(),
            c.axis.to_string(),
            format!("{:.4}", c.value),
            format!("{:.4}", c.band.0),
            format!("{:.4}", c.band.1),
            format!("{:.5}", c.frequency_hz),
            num(c.at_load_kg),
        ]);
    }
    cx.write(&dir.join("crossings.csv"))?;

    // 3. amplitude–frequency at the chosen load
    let fl = study.sweep.frequency_load;
    let amp = study.sweep.amplitudes[0];
    let points = frequency::curve(
        study,
        fl,
        amp,
        &frequency::grid(study),
        frequency::cycle_window(study),
        parallel,
        bar,
    );
    let mut af = Csv::new(&["frequency_rad_per_s", "time_domain_mm", "closed_form_mm"]);
    for p in &points {
        af.row(&[
            format!("{:.5}", p.frequency_rad_per_s),
            opt(p.time_domain_mm, 6),
            format!("{:.6}", p.closed_form_mm),
        ]);
    }
    af.write(&dir.join("amplitude_frequency.csv"))?;

    // 4. charts
    if charts {
        let mut orders: Vec<String> = study.sweep.orders.iter().map(|m| m.to_string()).collect();
        if study.sweep.combined && study.sweep.orders.len() > 1 {
            orders.push("all".into());
        }
        for o in &orders {
            chart::write(
                &figures::load_sweep(study, &rows, o),
                dir,
                &format!("load_sweep_order{o}"),
            )?;
        }
        chart::write(
            &figures::amplitude_frequency(study, fl, amp, &points),
            dir,
            "amplitude_frequency",
        )?;
        chart::write(&figures::resonance_map(study, &map), dir, "resonance_map")?;
        chart::write(&figures::motion_profile(study), dir, "motion_profile")?;
        chart::write(&figures::excitation(study, amp), dir, "excitation")?;
        for (stem, payload, what) in [
            ("midspan_full_load", study.full_payload, "full load"),
            ("midspan_no_load", study.payload_range.0, "no load"),
        ] {
            if study::check_load(study, payload).is_err() {
                continue;
            }
            let mut cases = Vec::new();
            for &m in &study.sweep.orders {
                let case = Case {
                    payload,
                    orders: vec![Order::new(m, amp)],
                };
                if let Ok(r) = simulate_cycle(study, &case, true) {
                    cases.push((format!("order {m}, {payload} kg, A = {} mm", num(amp * 1e3)), r.history));
                }
            }
            chart::write(
                &figures::midspan_histories(&format!("{}: midspan, {what}", study.name), &cases),
                dir,
                stem,
            )?;
        }
    }
    // The verdict: rows inside the operating load range at amplitudes up to
    // the study's design amplitude (larger sweep amplitudes are tolerance
    // curves, shown but not judged).
    let judged = |r: &&load::LoadRow| verdict_row(study, r);
    let failed = rows.iter().filter(judged).filter(|r| r.status != "ok").count();
    let above = rows
        .iter()
        .filter(judged)
        .filter(|r| {
            r.max_abs_midspan_mm
                .is_some_and(|m| m > study.amplitude_threshold * 1e3)
        })
        .count();
    let summary = serde_json::json!({
        "study": study.name,
        "cases": rows.len(),
        "failed_cases": rows.iter().filter(|r| r.status != "ok").count(),
        "judged_cases_failed": failed,
        "judged_cases_above_threshold": above,
        "verdict_rule": "operating load range, amplitude up to the study's design amplitude",
        "load_sweep_wall_s": sweep_s,
        "tasks_resumed_from_journal": resumed,
        "threads": rayon::current_num_threads(),
        "parallel": parallel,
    });
    write_atomic(
        &dir.join("sweep_summary.json"),
        serde_json::to_string_pretty(&summary).expect("json").as_bytes(),
    )?;
    let outcome = if failed > 0 || above > 0 {
        Outcome::CriterionFails
    } else {
        Outcome::Pass
    };
    Ok(SweepOutputs {
        rows,
        map,
        outcome,
        wall_s: sweep_s,
    })
}
