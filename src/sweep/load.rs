//! The load sweep: for each payload on the grid, each wobble order alone and
//! all orders together, the full hoisting cycle; maximum |midspan|, when it
//! happens, the catenary f₁ range and the maximum rope tension.
//!
//! The catenary model is linear in the sheave-end motion, so the response
//! to amplitude A is A/A₀ times the response to A₀: each (load, order) is
//! simulated once at the first listed amplitude and scaled for the others
//! (`tests/sweep.rs` checks this against direct simulation).

use super::{Progress, map_cases};
use crate::model::excitation::{Order, OrderChoice};
use crate::solve::Case;
use crate::solve::cycle::simulate_cycle_shared;
use crate::solve::family::FamilyCache;
use crate::study::{self, Study};

pub use super::row::{COLUMNS, LoadRow};

/// One simulated (load, order) pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Task {
    /// Payload M_l simulated [kg].
    pub load: f64,
    /// The wobble orders applied: one order, all at the study's phases, or all at their worst phases.
    pub choice: OrderChoice,
    /// Random-phase sample of the combined case (0: the study's phases).
    pub sample: u32,
    /// The simulated rope's tension factor f_k (1: the mean rope; another
    /// cell of the deviation, docs/model.md eq. (54d)).
    pub factor: f64,
}

impl Task {
    /// The `order` column of its rows.
    pub fn label(&self) -> String {
        if self.sample == 0 {
            self.choice.to_string()
        } else {
            format!("{}#{}", self.choice, self.sample)
        }
    }
}

/// The simulations the sweep needs, in grid order. With the worst-phase
/// criterion one task per load covers every row of that load (the envelope
/// of docs/model.md eq. (51) gives each order alone, all together at the
/// study's and at the worst phases, and the random samples).
pub fn tasks(study: &Study) -> Vec<Task> {
    // Each cell of the deviation (one without, or for a balanced tail) on
    // its own payloads, the cells in ascending factor (eq. (54d)).
    crate::study::deviation::simulated(study)
        .into_iter()
        .flat_map(|(cell, loads)| cell_tasks(study, cell.factor, loads))
        .collect()
}

/// The tasks of one cell's payloads, in grid order.
fn cell_tasks(study: &Study, factor: f64, loads: Vec<f64>) -> Vec<Task> {
    let spec = &study.sweep;
    if study.phase_criterion == crate::study::PhaseCriterion::Worst {
        return loads
            .into_iter()
            .map(|load| Task {
                load,
                choice: OrderChoice::Worst,
                sample: 0,
                factor,
            })
            .collect();
    }
    let mut choices: Vec<OrderChoice> = spec.orders.iter().map(|&m| OrderChoice::One(m)).collect();
    if spec.combined && spec.orders.len() > 1 {
        choices.push(OrderChoice::All);
    }
    let samples = if spec.combined && spec.orders.len() > 1 {
        spec.phase_samples
    } else {
        0
    };
    loads
        .into_iter()
        .flat_map(|load| {
            choices
                .iter()
                .map(move |&choice| Task {
                    load,
                    choice,
                    sample: 0,
                    factor,
                })
                .chain((1..=samples).map(move |sample| Task {
                    load,
                    choice: OrderChoice::All,
                    sample,
                    factor,
                }))
        })
        .collect()
}

/// The rows of a cell other than the mean rope's carry its factor in
/// `tension_factor` (docs/model.md eq. (54d)).
fn in_cell(mut rows: Vec<LoadRow>, factor: f64) -> Vec<LoadRow> {
    if factor != 1.0 {
        for r in &mut rows {
            r.tension_factor = Some(factor);
        }
    }
    rows
}

/// The orders of a task: the study's phases, or those of its random-phase sample.
fn orders_of(study: &Study, task: &Task, amplitude: f64) -> Vec<Order> {
    let phase_of = |m: u32| study.orders.iter().find(|o| o.m == m).map_or(0.0, |o| o.phase);
    match task.choice {
        OrderChoice::One(m) => vec![Order {
            m,
            amplitude,
            phase: phase_of(m),
        }],
        OrderChoice::All | OrderChoice::Worst => {
            let ms = &study.sweep.orders;
            let phases: Vec<f64> = if task.sample == 0 {
                ms.iter().map(|&m| phase_of(m)).collect()
            } else {
                super::phases::sample(study.sweep.phase_seed, task.load, task.sample, ms.len())
            };
            ms.iter()
                .zip(phases)
                .map(|(&m, phase)| Order { m, amplitude, phase })
                .collect()
        }
    }
}

/// The phases [rad] in the `phases_deg` column.
fn degrees(phases: &[f64]) -> String {
    phases
        .iter()
        .map(|p| format!("{:.3}", p.to_degrees()))
        .collect::<Vec<_>>()
        .join(";")
}

/// The rows of the envelope task of one load: each order alone at its worst
/// phase, then (combined) all orders at the study's phases (`all`), at their
/// worst phases (`worst`) and at each random sample (`all#k`); each at every
/// sweep amplitude (linear scaling).
fn run_envelope_task(study: &Study, families: Option<&FamilyCache>, task: &Task) -> Vec<LoadRow> {
    let spec = &study.sweep;
    let amps = &spec.amplitudes;
    let a0 = amps[0];
    let orders = orders_of(study, task, a0);
    let combined = spec.combined && spec.orders.len() > 1;
    let samples: Vec<Vec<f64>> = if combined {
        (1..=spec.phase_samples)
            .map(|k| super::phases::sample(spec.phase_seed, task.load, k, orders.len()))
            .collect()
    } else {
        Vec::new()
    };
    let mut labels: Vec<(String, String)> = spec.orders.iter().map(|m| (m.to_string(), String::new())).collect();
    if combined {
        labels.push(("all".into(), String::new()));
        labels.push(("worst".into(), String::new()));
        labels.extend(
            samples
                .iter()
                .enumerate()
                .map(|(k, p)| (format!("all#{}", k + 1), degrees(p))),
        );
    }
    let outcome = study::check_load(study, task.load)
        .map_err(|e| format!("infeasible: {e}"))
        .and_then(|()| {
            let case = Case {
                payload: task.load,
                orders: orders.clone(),
            };
            crate::solve::envelope::simulate_envelope_shared(study, &case, &samples, families)
                .map_err(|e| format!("failed: {e}"))
        });
    let mut rows = Vec::new();
    for (i, (label, sample_phases)) in labels.iter().enumerate() {
        let peak = outcome.as_ref().ok().map(|env| {
            let n = spec.orders.len();
            match i {
                i if i < n => &env.worst_per_order[i],
                i if i == n => &env.study,
                i if i == n + 1 => &env.worst,
                i => &env.samples[i - n - 2],
            }
        });
        let phases_deg = match (peak, i) {
            (Some(p), i) if i < spec.orders.len() || i == spec.orders.len() + 1 => degrees(&p.phases),
            _ => sample_phases.clone(),
        };
        for &a in amps {
            let r = LoadRow::pending(task.load, label.clone(), a * 1e3, phases_deg.clone());
            rows.push(match (&outcome, peak) {
                (Ok(env), Some(p)) => r.with_result(
                    p.max * (a / a0),
                    p.time,
                    env.ranges.f1_range,
                    env.ranges.max_rope_tension,
                ),
                (Err(msg), _) => r.failed(msg),
                _ => r,
            });
        }
    }
    rows
}

/// The rows of one task that bound all its others, one per amplitude:
/// with the worst-phase criterion and the combined case (or one order) the
/// all-orders worst case (`worst`, or the one order's row), from
/// [`crate::solve::envelope::simulate_worst`]; otherwise every row of
/// [`run_task`]. The largest of these is the largest of the task's rows
/// (the uncertainty bands need nothing else).
/// `families`: the Magnus stages shared by the loads of a band case.
pub(crate) fn run_bounding_task(study: &Study, families: Option<&FamilyCache>, task: &Task) -> Vec<LoadRow> {
    match crate::study::deviation::rope_study(study, task.factor) {
        Ok(cell) => in_cell(bounding_rows(&cell, families, task), task.factor),
        Err(e) => in_cell(infeasible_cell(study, task, &e), task.factor),
    }
}

/// The rows of a task whose cell's rope fails the study's checks.
fn infeasible_cell(study: &Study, task: &Task, e: &crate::Error) -> Vec<LoadRow> {
    let why = format!("infeasible: {e}");
    let row = |&a: &f64| LoadRow::pending(task.load, task.label(), a * 1e3, String::new()).failed(&why);
    study.sweep.amplitudes.iter().map(row).collect()
}

/// [`run_bounding_task`] with the cell's study given.
fn bounding_rows(study: &Study, families: Option<&FamilyCache>, task: &Task) -> Vec<LoadRow> {
    let spec = &study.sweep;
    // Without the combined case the sweep reports each order alone, and
    // the all-orders envelope would stand above every row it has.
    let bounded = spec.orders.len() == 1 || spec.combined;
    if task.choice != OrderChoice::Worst || !bounded {
        return run_task_of(study, families, task);
    }
    let (amps, a0) = (&spec.amplitudes, spec.amplitudes[0]);
    let orders = orders_of(study, task, a0);
    let label = if spec.combined && spec.orders.len() > 1 {
        "worst".to_string()
    } else {
        spec.orders[0].to_string()
    };
    let outcome = study::check_load(study, task.load)
        .map_err(|e| format!("infeasible: {e}"))
        .and_then(|()| {
            let case = Case {
                payload: task.load,
                orders,
            };
            crate::solve::envelope::simulate_worst_shared(study, &case, families).map_err(|e| format!("failed: {e}"))
        });
    amps.iter()
        .map(|&a| match &outcome {
            Ok(env) => LoadRow::pending(task.load, label.clone(), a * 1e3, degrees(&env.worst.phases)).with_result(
                env.worst.max * (a / a0),
                env.worst.time,
                env.ranges.f1_range,
                env.ranges.max_rope_tension,
            ),
            Err(msg) => LoadRow::pending(task.load, label.clone(), a * 1e3, String::new()).failed(msg),
        })
        .collect()
}

/// Rows of one task: one per amplitude.
pub(crate) fn run_task(study: &Study, task: &Task) -> Vec<LoadRow> {
    match crate::study::deviation::rope_study(study, task.factor) {
        Ok(cell) => in_cell(run_task_of(&cell, None, task), task.factor),
        Err(e) => in_cell(infeasible_cell(study, task, &e), task.factor),
    }
}

/// [`run_task`] with the cell's study given.
fn run_task_of(study: &Study, families: Option<&FamilyCache>, task: &Task) -> Vec<LoadRow> {
    if task.choice == OrderChoice::Worst {
        return run_envelope_task(study, families, task);
    }
    let amps = &study.sweep.amplitudes;
    let a0 = amps[0];
    let orders = orders_of(study, task, a0);
    let phases_deg = if task.sample == 0 {
        String::new()
    } else {
        degrees(&orders.iter().map(|o| o.phase).collect::<Vec<_>>())
    };
    let outcome = study::check_load(study, task.load)
        .map_err(|e| format!("infeasible: {e}"))
        .and_then(|()| {
            let case = Case {
                payload: task.load,
                orders: orders.clone(),
            };
            simulate_cycle_shared(study, &case, false, families).map_err(|e| format!("failed: {e}"))
        });
    amps.iter()
        .map(|&a| {
            let r = LoadRow::pending(task.load, task.label(), a * 1e3, phases_deg.clone());
            match &outcome {
                Ok(res) => r.with_result(
                    res.max_abs_midspan * (a / a0),
                    res.time_of_max,
                    res.f1_range,
                    res.max_rope_tension,
                ),
                Err(msg) => r.failed(msg),
            }
        })
        .collect()
}

/// Run the whole sweep; rows in grid order (load, then order, then amplitude).
pub fn run(study: &Study, parallel: bool, progress: &dyn Progress) -> Vec<LoadRow> {
    let tasks = tasks(study);
    progress.start(tasks.len() as u64, "load sweep");
    let rows = map_cases(&tasks, parallel, progress, |t| run_task(study, t));
    progress.finish();
    super::deviation::fold(study, rows.into_iter().flatten().collect())
}

/// The rows of the sweep that bound all its others ([`run_bounding_task`]
/// of every task): their largest is the largest row of [`run`], from the
/// same integrations (under the worst-phase criterion only the all-orders
/// worst case is followed). The Magnus stages every load shares
/// (eq. (33f)) come from `families` (built over the sweep's loads from
/// `study` itself).
pub fn run_bounding(
    study: &Study,
    parallel: bool,
    progress: &dyn Progress,
    families: Option<&FamilyCache>,
) -> Vec<LoadRow> {
    let tasks = tasks(study);
    progress.start(tasks.len() as u64, "load sweep");
    let rows = map_cases(&tasks, parallel, progress, |t| run_bounding_task(study, families, t));
    progress.finish();
    super::deviation::fold(study, rows.into_iter().flatten().collect())
}

/// The tasks `index % of == shard` of the sweep (deterministic, so N
/// shards on N machines cover the grid exactly once).
pub fn shard_tasks(study: &Study, shard: usize, of: usize) -> Vec<Task> {
    tasks(study)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % of == shard)
        .map(|(_, t)| t)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/p16-reproduction.toml");
        let mut s = crate::study::load(&path).unwrap();
        s.data_mut().sweep.orders = vec![2, 3];
        s.data_mut().sweep.amplitudes = vec![1e-3];
        s.data_mut().sweep.phase_samples = 0;
        s.data_mut().phase_criterion = crate::study::PhaseCriterion::Worst;
        s
    }

    fn largest(rows: &[LoadRow]) -> f64 {
        rows.iter()
            .filter_map(|r| r.max_abs_midspan_mm)
            .fold(f64::MIN, f64::max)
    }

    /// With the combined case the bounding row is `worst` and at least every
    /// row of the task (to the envelope's sampling); without it the task's
    /// own rows come back unchanged (the all-orders envelope would stand
    /// above every row the sweep reports).
    #[test]
    fn bounding_rows_bound_the_task_and_keep_its_labels() {
        let task = Task {
            load: 3000.0,
            choice: OrderChoice::Worst,
            sample: 0,
            factor: 1.0,
        };
        let mut s = study();
        s.data_mut().sweep.combined = true;
        let (bound, all) = (run_bounding_task(&s, None, &task), run_task(&s, &task));
        assert_eq!(bound.iter().map(|r| r.order.as_str()).collect::<Vec<_>>(), ["worst"]);
        assert!(largest(&bound) >= largest(&all) * (1.0 - 1e-6), "{bound:?} vs {all:?}");
        s.data_mut().sweep.combined = false;
        let (bound, all) = (run_bounding_task(&s, None, &task), run_task(&s, &task));
        assert_eq!(bound, all);
        assert_eq!(bound.iter().map(|r| r.order.as_str()).collect::<Vec<_>>(), ["2", "3"]);
    }
}
