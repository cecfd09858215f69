//! The `[uncertainty]` section: which model parameters are uncertain, their
//! distributions, the Latin-hypercube sample count and seed, and the load
//! grid of the bands (docs/model.md §12b, eqs. (55)–(57)).
//!
//! A parameter's value is x = F⁻¹(u) for u ∈ (0, 1) from the sampler, with
//! F the cumulative distribution: uniform on [min, max]; normal (mean μ,
//! standard deviation σ) truncated at [min, max]; log-uniform on [min, max]
//! (ln x uniform, for the damping ratio).

use super::file::{DistributionEntry, UncertaintySection};
use super::{Revision, Study};
use crate::error::{Error, Result};

/// A model parameter the bands may vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Head-rope linear density ρ [kg/m].
    RopeDensity,
    /// Axial stiffness EA of a head rope [N].
    AxialStiffness,
    /// Catenary length L_c [m].
    CatenaryLength,
    /// Head-sheave diameter 2R [m].
    SheaveDiameter,
    /// Maximum hoisting speed v_max [m/s] (travel and accelerations kept).
    MaxSpeed,
    /// Modal damping ratio ζ.
    DampingRatio,
}

impl Parameter {
    /// Every parameter, in the order of the study file.
    pub const ALL: [Parameter; 6] = [
        Parameter::RopeDensity,
        Parameter::AxialStiffness,
        Parameter::CatenaryLength,
        Parameter::SheaveDiameter,
        Parameter::MaxSpeed,
        Parameter::DampingRatio,
    ];

    /// The key in `[uncertainty]` (and the column name in the CSV files).
    pub fn key(self) -> &'static str {
        match self {
            Parameter::RopeDensity => "rope_linear_density_kg_per_m",
            Parameter::AxialStiffness => "axial_stiffness_n",
            Parameter::CatenaryLength => "catenary_length_m",
            Parameter::SheaveDiameter => "sheave_diameter_m",
            Parameter::MaxSpeed => "max_speed_m_per_s",
            Parameter::DampingRatio => "modal_damping_ratio",
        }
    }

    /// Words for reports and charts.
    pub fn label(self) -> &'static str {
        match self {
            Parameter::RopeDensity => "rope density ρ",
            Parameter::AxialStiffness => "axial stiffness EA",
            Parameter::CatenaryLength => "catenary length Lc",
            Parameter::SheaveDiameter => "sheave diameter 2R",
            Parameter::MaxSpeed => "maximum speed v",
            Parameter::DampingRatio => "damping ratio ζ",
        }
    }

    /// The unit of its values ("" for the damping ratio).
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::RopeDensity => "kg/m",
            Parameter::AxialStiffness => "N",
            Parameter::CatenaryLength | Parameter::SheaveDiameter => "m",
            Parameter::MaxSpeed => "m/s",
            Parameter::DampingRatio => "",
        }
    }

    /// The study's own value, in the unit of [`Parameter::unit`].
    pub fn nominal(self, study: &Study) -> f64 {
        match self {
            Parameter::RopeDensity => study.ropes.rho,
            Parameter::AxialStiffness => study.axial_stiffness,
            Parameter::CatenaryLength => study.catenary_length,
            Parameter::SheaveDiameter => 2.0 * study.sheave_radius,
            Parameter::MaxSpeed => study.profile.max_speed(),
            Parameter::DampingRatio => study.damping_ratio,
        }
    }

    /// The change of a study that sets the parameter to `v` (in the unit
    /// of [`Parameter::unit`]), for [`Study::revised`].
    pub fn revision(self, v: f64) -> Revision {
        match self {
            Parameter::RopeDensity => Revision::RopeDensityKgPerM(v),
            Parameter::AxialStiffness => Revision::AxialStiffnessN(v),
            Parameter::CatenaryLength => Revision::CatenaryLengthM(v),
            Parameter::SheaveDiameter => Revision::SheaveRadiusM(0.5 * v),
            Parameter::DampingRatio => Revision::DampingRatio(v),
            Parameter::MaxSpeed => Revision::MaxSpeedMPerS(v),
        }
    }

    /// Does the parameter enter the friction-hoist catenary model? (EA
    /// does not: the catenary is an inextensible string, docs/model.md §2.)
    pub fn acts_on_catenary(self) -> bool {
        self != Parameter::AxialStiffness
    }
}

/// A distribution of one parameter.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "distribution", rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on [min, max].
    Uniform {
        /// Lower bound a, in the unit of [`Parameter::unit`].
        min: f64,
        /// Upper bound b (> min).
        max: f64,
    },
    /// Normal N(mean, std_dev²) truncated at [min, max].
    Normal {
        /// Mean μ of the untruncated normal, in the unit of [`Parameter::unit`] (within [min, max]).
        mean: f64,
        /// Standard deviation σ of the untruncated normal, in the same unit.
        std_dev: f64,
        /// Lower truncation bound a.
        min: f64,
        /// Upper truncation bound b (> min).
        max: f64,
    },
    /// ln x uniform on [ln min, ln max].
    LogUniform {
        /// Lower bound a > 0, in the unit of [`Parameter::unit`].
        min: f64,
        /// Upper bound b (> min).
        max: f64,
    },
}

impl Distribution {
    /// The names accepted in `distribution = "…"`.
    pub const NAMES: &'static str =
        "\"uniform\", \"normal\" (with mean and std_dev, truncated at min and max) or \"log_uniform\"";

    /// The bounds [min, max] of its support.
    pub fn bounds(self) -> (f64, f64) {
        match self {
            Distribution::Uniform { min, max }
            | Distribution::Normal { min, max, .. }
            | Distribution::LogUniform { min, max } => (min, max),
        }
    }

    /// Φ((min − μ)/σ) and Φ((max − μ)/σ) of a truncated normal; (0, 1) otherwise.
    fn truncation(self) -> (f64, f64) {
        match self {
            Distribution::Normal {
                mean,
                std_dev,
                min,
                max,
            } => (normal_cdf((min - mean) / std_dev), normal_cdf((max - mean) / std_dev)),
            _ => (0.0, 1.0),
        }
    }

    /// The value with cumulative probability `u` ∈ [0, 1], x = F⁻¹(u) (eq. (56)).
    pub fn quantile(self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match self {
            Distribution::Uniform { min, max } => min + u * (max - min),
            Distribution::LogUniform { min, max } => (min.ln() + u * (max.ln() - min.ln())).exp(),
            Distribution::Normal {
                mean,
                std_dev,
                min,
                max,
            } => {
                let (pa, pb) = self.truncation();
                (mean + std_dev * normal_quantile(pa + u * (pb - pa))).clamp(min, max)
            }
        }
    }

    /// The cumulative probability F(x) (the inverse of [`Distribution::quantile`]).
    pub fn cdf(self, x: f64) -> f64 {
        let (lo, hi) = self.bounds();
        if x <= lo {
            return 0.0;
        }
        if x >= hi {
            return 1.0;
        }
        match self {
            Distribution::Uniform { min, max } => (x - min) / (max - min),
            Distribution::LogUniform { min, max } => (x.ln() - min.ln()) / (max.ln() - min.ln()),
            Distribution::Normal { mean, std_dev, .. } => {
                let (pa, pb) = self.truncation();
                (normal_cdf((x - mean) / std_dev) - pa) / (pb - pa)
            }
        }
    }

    /// Its name in study files.
    pub fn name(self) -> &'static str {
        match self {
            Distribution::Uniform { .. } => "uniform",
            Distribution::Normal { .. } => "normal",
            Distribution::LogUniform { .. } => "log_uniform",
        }
    }
}

/// The standard normal cumulative distribution Φ(z) = erfc(−z/√2)/2.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile Φ⁻¹(p), p ∈ (0, 1): Acklam's rational
/// approximation (relative error 1.2e-9) refined by one Halley step on Φ.
pub fn normal_quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    let x = if p < 0.024_25 {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - 0.024_25 {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    let e = normal_cdf(x) - p;
    let u = e * (2.0 * std::f64::consts::PI).sqrt() * (0.5 * x * x).exp();
    x - u / (1.0 + 0.5 * x * u)
}

/// One uncertain parameter with its distribution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Uncertain {
    /// The uncertain model parameter.
    pub parameter: Parameter,
    /// Its distribution (docs/model.md eq. (56)).
    pub distribution: Distribution,
}

/// The validated `[uncertainty]` section.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UncertaintySpec {
    /// Latin-hypercube samples n.
    pub samples: usize,
    /// Seed of the sampler: the samples are a function of it alone.
    pub seed: u64,
    /// Payloads of the bands [kg]: the operating range at `load_step_kg`.
    pub loads: Vec<f64>,
    /// The load step [kg].
    pub load_step: f64,
    /// Relative tolerance of the bands' integrations: `uncertainty.rtol`,
    /// default the larger of the study's `solver.rtol` and [`BAND_RTOL`].
    pub rtol: f64,
    /// Propagate the accelerating and decelerating stages by the Magnus
    /// exponential (docs/model.md eq. (33e)): `uncertainty.accelerating_stages`,
    /// default `"magnus"` where `rtol` ≥ [`BAND_RTOL`], else the study's
    /// `solver.accelerating_stages`.
    pub magnus_accelerating_stages: bool,
    /// The wobble amplitude of every order [m]: the largest sweep amplitude
    /// the sweep verdict judges.
    pub amplitude: f64,
    /// The uncertain parameters, in the order of [`Parameter::ALL`].
    pub parameters: Vec<Uncertain>,
}

/// The default band tolerance floor: the bands are percentiles of a
/// sample, whose sampling error (about 1/n of the probability) is far above
/// an integration error of this order (docs/model.md §12b).
pub const BAND_RTOL: f64 = 1e-6;

/// The most samples a section may ask for.
const MAX_SAMPLES: i64 = 100_000;

/// The most (case, load) runs a section may ask for (about a day of runs on
/// two cores at 25 ms each).
const MAX_RUNS: usize = 2_000_000;

fn invalid<T>(
    path: &std::path::Path,
    field: &str,
    value: impl std::fmt::Display,
    allowed: impl Into<String>,
) -> Result<T> {
    Err(Error::Invalid {
        path: path.to_path_buf(),
        field: field.to_string(),
        value: value.to_string(),
        allowed: allowed.into(),
    })
}

/// One parameter's entry, checked.
fn distribution(path: &std::path::Path, p: Parameter, e: &DistributionEntry) -> Result<Distribution> {
    let field = |k: &str| format!("uncertainty.{}.{k}", p.key());
    for (k, v) in [("min", e.min), ("max", e.max)] {
        if !v.is_finite() {
            return invalid(path, &field(k), v, "must be a finite number");
        }
    }
    if e.min >= e.max {
        return invalid(
            path,
            &field("max"),
            e.max,
            format!(
                "must be > {} = {} (a range [min, max] with min < max)",
                field("min"),
                e.min
            ),
        );
    }
    let lower_limit = match p {
        Parameter::DampingRatio => 0.0,
        _ => f64::MIN_POSITIVE,
    };
    if e.min < lower_limit {
        let what = if p == Parameter::DampingRatio {
            "must be ≥ 0"
        } else {
            "must be > 0"
        };
        return invalid(
            path,
            &field("min"),
            e.min,
            format!("{what} ({} {})", p.label(), p.unit()),
        );
    }
    if p == Parameter::DampingRatio && e.max >= 1.0 {
        return invalid(
            path,
            &field("max"),
            e.max,
            "must be < 1 (an underdamped modal damping ratio)",
        );
    }
    let only_normal = |k: &str, v: Option<f64>| match v {
        Some(v) => invalid(
            path,
            &field(k),
            v,
            format!(
                "only a \"normal\" distribution takes {k}; \"{}\" is given by min and max",
                e.distribution
            ),
        ),
        None => Ok(()),
    };
    match e.distribution.as_str() {
        "uniform" => {
            only_normal("mean", e.mean)?;
            only_normal("std_dev", e.std_dev)?;
            Ok(Distribution::Uniform { min: e.min, max: e.max })
        }
        "log_uniform" => {
            only_normal("mean", e.mean)?;
            only_normal("std_dev", e.std_dev)?;
            if e.min <= 0.0 {
                return invalid(path, &field("min"), e.min, "must be > 0 for a log-uniform distribution");
            }
            Ok(Distribution::LogUniform { min: e.min, max: e.max })
        }
        "normal" => {
            let Some(mean) = e.mean else {
                return invalid(
                    path,
                    &field("mean"),
                    "(missing)",
                    "a \"normal\" distribution needs mean and std_dev",
                );
            };
            let Some(std_dev) = e.std_dev else {
                return invalid(
                    path,
                    &field("std_dev"),
                    "(missing)",
                    "a \"normal\" distribution needs mean and std_dev",
                );
            };
            if !(mean.is_finite() && (e.min..=e.max).contains(&mean)) {
                return invalid(
                    path,
                    &field("mean"),
                    mean,
                    format!("must lie within [min, max] = [{}, {}]", e.min, e.max),
                );
            }
            if !(std_dev.is_finite() && std_dev > 0.0) {
                return invalid(path, &field("std_dev"), std_dev, "must be a finite number > 0");
            }
            Ok(Distribution::Normal {
                mean,
                std_dev,
                min: e.min,
                max: e.max,
            })
        }
        other => invalid(
            path,
            &field("distribution"),
            format!("\"{other}\""),
            format!("one of {}", Distribution::NAMES),
        ),
    }
}

/// Validate `[uncertainty]` against the otherwise finished `study`.
pub(super) fn validate(study: &Study, raw: &UncertaintySection) -> Result<UncertaintySpec> {
    let path = &study.source;
    if study.kind == super::HoistKind::DrumWinder {
        return invalid(
            path,
            "uncertainty",
            "(section present)",
            "the uncertainty bands are drawn on the friction-hoist catenary's load sweep; a drum winder's load sweep takes no bands: remove [uncertainty]",
        );
    }
    if !study.sweep_requested {
        return invalid(
            path,
            "uncertainty",
            "(section present)",
            "needs a [sweep] section: the bands are drawn on the load-sweep chart at its amplitudes",
        );
    }
    let samples = raw.samples.unwrap_or(64);
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return invalid(
            path,
            "uncertainty.samples",
            samples,
            format!("must be an integer from 1 to {MAX_SAMPLES}"),
        );
    }
    let seed = raw.seed.unwrap_or(1);
    if seed < 0 {
        return invalid(path, "uncertainty.seed", seed, "must be an integer ≥ 0");
    }
    let (lo, hi) = study.payload_range;
    let step = raw
        .load_step_kg
        .unwrap_or(if hi > lo { (hi - lo) / 100.0 } else { 1.0 });
    if !(step.is_finite() && step > 0.0) {
        return invalid(path, "uncertainty.load_step_kg", step, "must be a finite number > 0");
    }
    if (hi - lo) / step > 10_000.0 {
        return invalid(
            path,
            "uncertainty.load_step_kg",
            step,
            "gives more than 10001 loads over the operating range; use a larger step",
        );
    }
    let rtol = raw.rtol.unwrap_or(study.solver.rtol.max(BAND_RTOL));
    if !(rtol.is_finite() && (1e-13..=1e-2).contains(&rtol)) {
        return invalid(path, "uncertainty.rtol", rtol, "must be a number from 1e-13 to 1e-2");
    }
    let magnus_accelerating_stages = match raw.accelerating_stages {
        Some(m) => m == super::file::AcceleratingStages::Magnus,
        None => rtol >= BAND_RTOL || study.solver.magnus_accelerating_stages,
    };
    let entries = [
        &raw.rope_linear_density_kg_per_m,
        &raw.axial_stiffness_n,
        &raw.catenary_length_m,
        &raw.sheave_diameter_m,
        &raw.max_speed_m_per_s,
        &raw.modal_damping_ratio,
    ];
    let mut parameters = Vec::new();
    for (p, e) in Parameter::ALL.into_iter().zip(entries) {
        let Some(e) = e else { continue };
        let d = distribution(path, p, e)?;
        // Both bounds must leave a study that runs.
        for (k, v) in [("min", d.bounds().0), ("max", d.bounds().1)] {
            if let Err(why) = study.revised([p.revision(v)]) {
                return invalid(
                    path,
                    &format!("uncertainty.{}.{k}", p.key()),
                    v,
                    format!("leaves no valid cycle: {why}"),
                );
            }
        }
        parameters.push(Uncertain {
            parameter: p,
            distribution: d,
        });
    }
    if parameters.is_empty() {
        let keys: Vec<&str> = Parameter::ALL.iter().map(|p| p.key()).collect();
        return invalid(
            path,
            "uncertainty",
            "(no parameter)",
            format!("give at least one uncertain parameter: {}", keys.join(", ")),
        );
    }
    let loads = crate::grid::covering(lo, hi, step);
    let runs = (1 + 2 * parameters.len() + samples as usize) * loads.len();
    if runs > MAX_RUNS {
        return invalid(
            path,
            "uncertainty.samples",
            samples,
            format!(
                "with {} parameters and {} loads this needs {runs} (case, load) runs; at most {MAX_RUNS}: fewer samples or a larger load_step_kg",
                parameters.len(),
                loads.len()
            ),
        );
    }
    let design = study.orders.iter().map(|o| o.amplitude).fold(0.0, f64::max);
    let Some(amplitude) = study
        .sweep
        .amplitudes
        .iter()
        .copied()
        .filter(|&a| a <= design * (1.0 + 1e-9))
        .reduce(f64::max)
    else {
        return invalid(
            path,
            "sweep.amplitudes_mm",
            format!(
                "{:?}",
                study.sweep.amplitudes.iter().map(|a| a * 1e3).collect::<Vec<_>>()
            ),
            format!(
                "the uncertainty bands use the largest sweep amplitude the verdict judges (≤ the study's {} mm): list one",
                crate::output::num(design * 1e3)
            ),
        );
    };
    Ok(UncertaintySpec {
        samples: samples as usize,
        seed: seed as u64,
        loads,
        load_step: step,
        rtol,
        magnus_accelerating_stages,
        amplitude,
        parameters,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_inverts_the_cdf() {
        // Φ(1.959963984540054) = 0.975 (tables).
        assert!((normal_quantile(0.975) - 1.959_963_984_540_054).abs() < 1e-12);
        for p in [1e-10, 1e-4, 0.02, 0.3, 0.5, 0.77, 0.99, 1.0 - 1e-9] {
            let z = normal_quantile(p);
            assert!(
                (normal_cdf(z) - p).abs() < 1e-12 * p.min(1.0 - p) + 1e-16,
                "p {p}: Φ({z}) = {}",
                normal_cdf(z)
            );
        }
    }

    #[test]
    fn quantile_and_cdf_are_inverse() {
        for d in [
            Distribution::Uniform { min: 2.0, max: 5.0 },
            Distribution::LogUniform { min: 1e-3, max: 1e-1 },
            Distribution::Normal {
                mean: 10.0,
                std_dev: 2.0,
                min: 7.0,
                max: 12.0,
            },
        ] {
            for u in [0.0, 0.1, 0.5, 0.9, 1.0] {
                let x = d.quantile(u);
                assert!((d.cdf(x) - u).abs() < 1e-12, "{d:?} u {u} x {x}");
            }
        }
        // Log-uniform: the median is the geometric mean of the bounds.
        let d = Distribution::LogUniform { min: 1e-3, max: 1e-1 };
        assert!((d.quantile(0.5) - 1e-2).abs() < 1e-15);
        // A symmetric truncation keeps the mean as the median.
        let n = Distribution::Normal {
            mean: 3.0,
            std_dev: 1.0,
            min: 1.0,
            max: 5.0,
        };
        assert!((n.quantile(0.5) - 3.0).abs() < 1e-12);
    }
}
