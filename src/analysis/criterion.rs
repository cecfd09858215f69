//! The governing criterion of a study: the one amplitude question its
//! verdict, its recommended design change, its tolerance specification, its
//! convergence check and its charts all answer (docs/model.md §11).
//!
//! For a friction hoist it is the `[criteria]` amplitude criterion judged
//! where the study judges the whole operating range: the load sweep over the
//! payload range when the study has `[sweep]`, else the analysis loads. It
//! covers every excited order, each alone and all together, at the wobble
//! phases of `criteria.phases`, on the rope of the tension deviation band
//! (the worst rope within ±d, or the mean rope), against
//! `criteria.amplitude_threshold_mm`. `design.orders` may narrow the design
//! searches; that is a stated exception ([`Narrowed`]), never the default.

use crate::study::{PhaseCriterion, Study};

/// Where the governing criterion is judged.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Loads {
    /// The load sweep's grid inside the operating payload range [kg].
    OperatingRange {
        /// Lowest operating payload [kg].
        from_kg: f64,
        /// Highest operating payload [kg].
        to_kg: f64,
        /// The sweep's load step [kg] (None: a single load).
        step_kg: Option<f64>,
    },
    /// The analysis loads (`analysis.loads_kg`) [kg]: the study has no `[sweep]`.
    AnalysisLoads {
        /// The payloads [kg].
        loads_kg: Vec<f64>,
    },
}

/// The governing amplitude criterion of a study.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Criterion {
    /// The collision threshold Y_thr on the largest amplitude [mm] (docs/model.md eq. (41)).
    pub threshold_mm: f64,
    /// The wobble phases judged (`criteria.phases`).
    pub phases: PhaseCriterion,
    /// The orders judged, each alone and (`combined`) all together.
    pub orders: Vec<u32>,
    /// All orders together are judged too.
    pub combined: bool,
    /// The wobble amplitude of every order in the load sweep [mm]: the largest sweep amplitude up
    /// to the study's largest (the analysis loads run the study's own amplitudes).
    pub amplitude_mm: f64,
    /// Where it is judged.
    pub loads: Loads,
    /// The rope judged, in words ("" for equal ropes; else the worst rope of the deviation band).
    pub rope: String,
}

/// A design search that judges fewer orders than the governing criterion
/// (`design.orders`, or `hoist optimize --order`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Narrowed {
    /// The orders the search judges, each alone.
    pub orders: Vec<u32>,
    /// Where the narrowing comes from (`design.orders`, `--order`).
    pub by: String,
}

/// The wobble amplitude [m] the load-sweep verdict judges on every order:
/// the largest sweep amplitude up to the study's largest (larger ones are
/// tolerance curves), or the study's largest when the sweep has none that
/// small.
pub fn judged_amplitude(study: &Study) -> f64 {
    let design = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max);
    study
        .sweep
        .amplitudes
        .iter()
        .copied()
        .filter(|&a| a <= design * (1.0 + 1e-9))
        .fold(None, |m: Option<f64>, a| Some(m.map_or(a, |m| m.max(a))))
        .unwrap_or(design)
}

impl Criterion {
    /// The governing criterion of a friction-hoist study: what its load
    /// sweep judges (the sweep's orders and combined case, at the judged
    /// amplitude, over its loads inside the operating range), or the
    /// analysis loads without a sweep.
    pub fn of(study: &Study) -> Criterion {
        let (loads, orders, combined) = if study.sweep_requested {
            let (lo, hi) = study.payload_range;
            let l = &study.sweep.loads;
            (
                Loads::OperatingRange {
                    from_kg: lo,
                    to_kg: hi,
                    step_kg: (l.len() > 1).then(|| l[1] - l[0]),
                },
                study.sweep.orders.clone(),
                study.sweep.combined && study.sweep.orders.len() > 1,
            )
        } else {
            let active: Vec<u32> = study.active_orders().iter().map(|o| o.m).collect();
            let combined = active.len() > 1;
            (
                Loads::AnalysisLoads {
                    loads_kg: study.analysis_loads.clone(),
                },
                active,
                combined,
            )
        };
        Criterion {
            threshold_mm: crate::output::mm_of(study.amplitude_threshold),
            phases: study.phase_criterion,
            orders,
            combined,
            amplitude_mm: judged_amplitude(study) * 1e3,
            loads,
            rope: super::labels::rope_text(study, study.sweep_requested),
        }
    }

    /// The orders in words: "orders 1, 2, 3 each alone and all together".
    pub fn orders_text(&self) -> String {
        orders_text(&self.orders, self.combined)
    }

    /// The phases in words.
    pub fn phases_text(&self) -> &'static str {
        super::labels::phase_criterion_text(self.phases)
    }

    /// Where it is judged, in words.
    pub fn loads_text(&self) -> String {
        use crate::output::num;
        match &self.loads {
            Loads::OperatingRange {
                from_kg,
                to_kg,
                step_kg,
            } => format!(
                "the operating range {}–{} kg{}",
                num(*from_kg),
                num(*to_kg),
                step_kg.map_or(String::new(), |s| format!(" every {} kg", num(s)))
            ),
            Loads::AnalysisLoads { loads_kg } => format!(
                "the analysis loads {} kg",
                loads_kg.iter().map(|&l| num(l)).collect::<Vec<_>>().join(", ")
            ),
        }
    }

    /// The criterion in one line, as every output names it: "catenary
    /// midspan amplitude ≤ 175 mm over the operating range 0–20000 kg
    /// every 50 kg (orders 1, 2, 3 each alone and all together at 1 mm, any
    /// wobble phases)".
    pub fn title(&self) -> String {
        format!(
            "catenary midspan amplitude ≤ {} mm over {} ({})",
            crate::output::num(self.threshold_mm),
            self.loads_text(),
            self.what()
        )
    }

    /// The orders, amplitude, phases and rope judged, in words.
    pub fn what(&self) -> String {
        let amplitude = match self.loads {
            // The sweep runs every order at one amplitude, the study's largest.
            Loads::OperatingRange { .. } => format!("at {} mm", crate::output::num(self.amplitude_mm)),
            Loads::AnalysisLoads { .. } => "at the study's wobble amplitudes".into(),
        };
        format!(
            "{} {amplitude}, {}{}",
            self.orders_text(),
            self.phases_text(),
            self.rope
        )
    }

    /// A short label for chart titles: "≤ 175 mm · orders 1–3 · any phases".
    pub fn short(&self) -> String {
        let orders = match self.orders.as_slice() {
            [m] => format!("order {m}"),
            [a, .., b] if self.orders.windows(2).all(|w| w[1] == w[0] + 1) => format!("orders {a}–{b}"),
            list => format!(
                "orders {}",
                list.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
            ),
        };
        let phases = match self.phases {
            PhaseCriterion::Worst => "any phases",
            PhaseCriterion::Study => "study's phases",
        };
        format!(
            "criterion ≤ {} mm · {orders} · {phases}",
            crate::output::num(self.threshold_mm)
        )
    }
}

impl Narrowed {
    /// The narrowing of `study`'s design searches by `orders` (None when
    /// they judge the governing criterion: [`crate::study::StudyData::narrows_to`]).
    pub fn of(study: &Study, orders: &[u32], by: &str) -> Option<Narrowed> {
        study.narrows_to(orders).then(|| Narrowed {
            orders: orders.to_vec(),
            by: by.into(),
        })
    }

    /// "order 2 alone (`design.orders`)".
    pub fn text(&self) -> String {
        format!("{} (`{}`)", orders_text(&self.orders, false), self.by)
    }
}

pub use crate::model::excitation::orders_text;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_labels_name_the_threshold_orders_and_phases() {
        let c = Criterion {
            threshold_mm: 175.0,
            phases: PhaseCriterion::Worst,
            orders: vec![1, 2, 3],
            combined: true,
            amplitude_mm: 1.0,
            loads: Loads::OperatingRange {
                from_kg: 0.0,
                to_kg: 20000.0,
                step_kg: Some(50.0),
            },
            rope: String::new(),
        };
        assert_eq!(c.short(), "criterion ≤ 175 mm · orders 1–3 · any phases");
        assert_eq!(
            c.title(),
            "catenary midspan amplitude ≤ 175 mm over the operating range 0–20000 kg every 50 kg (orders 1, 2, 3 each alone and all together at 1 mm, any wobble phases)"
        );
        let odd = Criterion {
            orders: vec![1, 3],
            combined: false,
            phases: PhaseCriterion::Study,
            ..c
        };
        assert_eq!(odd.short(), "criterion ≤ 175 mm · orders 1, 3 · study's phases");
        assert!(
            odd.title().contains("orders 1, 3 each alone at 1 mm"),
            "{}",
            odd.title()
        );
        assert_eq!(orders_text(&[2], false), "order 2 alone");
        assert_eq!(orders_text(&[1, 3], false), "orders 1, 3 each alone");
    }
}
