//! `hoist optimize`: the design optimiser of a friction hoist
//! (`analysis::optimize`, docs/model.md §12): the rope-tension check of the
//! baseline, the wobble-tolerance specification (Clarabel) confirmed in the
//! time domain, the smallest added preload (argmin Brent) and, with a
//! catenary-length or speed range in `[design]`, the multi-variable design
//! (the preload solved at each design, a grid refined to a stated
//! resolution) with its chart. Writes `optimization.json`,
//! `tolerance_gains.csv`, the preload curves and the design history and
//! search or contour charts; exit 1 when a verdict fails.

use super::{OrderChoice, Outcome};
use hoist::analysis::optimize::{self, Overrides, Settings};
use hoist::error::Result;
use hoist::study;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Study file (TOML).
    pub study: PathBuf,
    /// Output folder; default: hoist-out/<study name>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Amplitude thresholds [mm] to specify tolerances for (repeatable);
    /// default: the study's `criteria.amplitude_threshold_mm`.
    #[arg(long = "threshold-mm")]
    pub thresholds_mm: Vec<f64>,
    /// Largest tolerance worth specifying per order [mm] (a manufacturing
    /// limit); default: `design.tolerance_mm[1]`, else 10.
    #[arg(long)]
    pub max_tolerance_mm: Option<f64>,
    /// Smallest tolerance that can be made per order [mm]; default:
    /// `design.tolerance_mm[0]`, else 0.01.
    #[arg(long)]
    pub min_tolerance_mm: Option<f64>,
    /// Also search the smallest added conveyance preload [kg] from 0 up to
    /// this bound that keeps the worst case over the operating loads under
    /// each threshold (a scan on the load grid from one continued sweep,
    /// docs/model.md eq. (54c), then argmin's Brent root finder); default:
    /// `design.added_preload_kg`.
    #[arg(long)]
    pub preload_to_kg: Option<f64>,
    /// Step of the preload scan [kg] when it cannot run on the load grid;
    /// default: `design.preload_step_kg`, else 1000.
    #[arg(long)]
    pub preload_step_kg: Option<f64>,
    /// Resolution of the refined preload [kg]; default: `design.preload_tolerance_kg`, else 10.
    #[arg(long)]
    pub preload_tol_kg: Option<f64>,
    /// Orders the amplitude criterion of the preload and design searches
    /// covers: an order (repeatable), or `all` (every order of the study
    /// alone and all together; `worst` says the same when the study judges
    /// the worst phases); default: `design.orders`, else `all`.
    #[arg(long = "order")]
    pub orders: Vec<OrderChoice>,
    /// Skip the multi-variable design even if `[design]` gives a catenary
    /// length or speed range.
    #[arg(long)]
    pub no_design: bool,
}

/// The `--order` values as criterion orders: None when none is given,
/// the orders given, or (for `all`/`worst`, alone) every order.
fn criterion_orders(given: &[OrderChoice], study: &study::Study) -> Result<Option<Vec<u32>>> {
    let usage = |value: String, allowed: &str| hoist::error::Error::Usage {
        option: "--order".into(),
        value,
        allowed: allowed.into(),
    };
    let whole = given.iter().find(|c| !matches!(c, OrderChoice::One(_)));
    match whole {
        None if given.is_empty() => Ok(None),
        None => {
            let mut orders: Vec<u32> = Vec::new();
            for c in given {
                if let OrderChoice::One(m) = c
                    && !orders.contains(m)
                {
                    orders.push(*m);
                }
            }
            Ok(Some(orders))
        }
        Some(c) if given.len() > 1 => Err(usage(
            c.to_string(),
            "`all` (or `worst`) alone: it already covers every order; or single orders, repeated",
        )),
        Some(OrderChoice::Worst) if study.phase_criterion != study::PhaseCriterion::Worst => Err(usage(
            "worst".into(),
            "`all`: this study judges its own wobble phases (criteria.phases = \"study\"), not the worst",
        )),
        Some(_) => Ok(Some(Vec::new())),
    }
}

pub fn run(args: &Args, quiet: bool) -> Result<Outcome> {
    let base = study::load(&args.study)?;
    let overrides = Overrides {
        thresholds_mm: args.thresholds_mm.clone(),
        min_tolerance_mm: args.min_tolerance_mm,
        max_tolerance_mm: args.max_tolerance_mm,
        preload_to_kg: args.preload_to_kg,
        preload_step_kg: args.preload_step_kg,
        preload_tol_kg: args.preload_tol_kg,
        // A drum winder refuses every friction-hoist option, `--order` included.
        orders: if base.kind == hoist::study::HoistKind::DrumWinder {
            (!args.orders.is_empty()).then(Vec::new)
        } else {
            criterion_orders(&args.orders, &base)?
        },
        no_design: args.no_design,
    };
    let dir = super::out_dir(&args.out, &base);
    let bar = super::progress::Bar::new(quiet);
    if base.kind == hoist::study::HoistKind::DrumWinder {
        return run_winder(args, &base, &overrides, &dir, &bar, quiet);
    }
    let settings = Settings::resolve(&base, &overrides)?;
    let result = optimize::run(&base, &settings, &bar)?;
    hoist::report::design::write_optimize(&dir, &base, &result)?;
    super::print_verdicts(&result.verdicts, quiet);
    if !quiet {
        eprintln!("written {}", dir.join("optimization.json").display());
    }
    Ok(result.outcome())
}

/// `hoist optimize` of a drum winder: the options of the friction-hoist
/// searches do not apply.
fn run_winder(
    args: &Args,
    base: &study::Study,
    o: &Overrides,
    dir: &std::path::Path,
    bar: &super::progress::Bar,
    quiet: bool,
) -> Result<Outcome> {
    let given = [
        ("--threshold-mm", !o.thresholds_mm.is_empty()),
        ("--min-tolerance-mm", o.min_tolerance_mm.is_some()),
        ("--max-tolerance-mm", o.max_tolerance_mm.is_some()),
        ("--preload-to-kg", o.preload_to_kg.is_some()),
        ("--preload-step-kg", o.preload_step_kg.is_some()),
        ("--preload-tol-kg", o.preload_tol_kg.is_some()),
        ("--order", o.orders.is_some()),
        ("--no-design", o.no_design),
    ];
    if let Some((option, _)) = given.iter().find(|g| g.1) {
        return Err(hoist::error::Error::Usage {
            option: (*option).into(),
            value: args.study.display().to_string(),
            allowed: "a friction-hoist option: a drum winder's design is set in the study's [design] section (design.sheave_height_m, design.sheave_distance_m, design.max_speed_m_per_s, design.tolerance_mm or design.wobble_amplitudes_mm) against criteria threshold".into(),
        });
    }
    let result = optimize::run_winder(base, bar)?;
    hoist::report::design::write_winder_optimize(dir, base, &result)?;
    super::print_verdicts(&result.verdicts, quiet);
    if !quiet {
        if let Some(b) = result.design.admissible_tolerance_mm {
            eprintln!("admissible equal tolerance at the current design: B = {b:.2} mm per order");
        }
        eprintln!("written {}", dir.join("optimization.json").display());
    }
    Ok(result.outcome())
}
