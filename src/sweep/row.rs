//! One row of the load sweep (`load_sweep.csv`, `cases.csv`): a case's
//! maximum midspan amplitude, when it happens, its f₁ range and rope tension.

/// The columns of `load_sweep.csv` (and of `cases.csv` in `hoist run`).
pub const COLUMNS: [&str; 11] = [
    "load_kg",
    "order",
    "amplitude_mm",
    "max_abs_midspan_mm",
    "time_of_max_s",
    "f1_min_hz",
    "f1_max_hz",
    "max_tension_kn",
    "status",
    "phases_deg",
    "tension_factor",
];

/// One row of `load_sweep.csv`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoadRow {
    /// Payload M_l of the case [kg].
    pub load_kg: f64,
    /// "1", "2", … or "all"; "all#k" for random-phase sample k of the combined case.
    pub order: String,
    /// Wobble amplitude of every order of the case [mm].
    pub amplitude_mm: f64,
    /// max_t |y(L_c/2, t)| over the cycle [mm]; None without a result (see `status`).
    pub max_abs_midspan_mm: Option<f64>,
    /// Time t of that maximum in the cycle [s].
    pub time_of_max_s: Option<f64>,
    /// Lowest catenary f₁ over the cycle [Hz].
    pub f1_min_hz: Option<f64>,
    /// Highest catenary f₁ over the cycle [Hz].
    pub f1_max_hz: Option<f64>,
    /// Maximum quasistatic tension of the simulated rope at the head sheave (docs/model.md eq. (6)) [kN].
    pub max_tension_kn: Option<f64>,
    /// "ok", or why the case has no result.
    pub status: String,
    /// Phases φ_m [deg], ";"-separated, of a random-phase sample or of a
    /// worst-phase row (the phases that reach it); empty: the study's phases.
    #[serde(default)]
    pub phases_deg: String,
    /// The tension factor f of the rope that reaches a worst-rope row
    /// (`…/rope`, docs/model.md eq. (54)); on a simulated row of a cell of
    /// eq. (54d) other than the mean rope's (never reported, but kept in the
    /// journal), the cell's factor f_k; empty for the mean rope.
    #[serde(default)]
    pub tension_factor: Option<f64>,
}

impl LoadRow {
    /// A row of `order` at `load_kg` and `amplitude_mm` with no result yet.
    pub(crate) fn pending(load_kg: f64, order: String, amplitude_mm: f64, phases_deg: String) -> Self {
        LoadRow {
            load_kg,
            order,
            amplitude_mm,
            max_abs_midspan_mm: None,
            time_of_max_s: None,
            f1_min_hz: None,
            f1_max_hz: None,
            max_tension_kn: None,
            status: String::new(),
            phases_deg,
            tension_factor: None,
        }
    }

    /// The row with its result: the maximum `max_m` [m] at `time_s` [s], the
    /// f₁ range [Hz] and the largest rope tension [N] of the case.
    pub(crate) fn with_result(self, max_m: f64, time_s: f64, f1_hz: (f64, f64), max_tension_n: f64) -> Self {
        LoadRow {
            max_abs_midspan_mm: Some(max_m * 1e3),
            time_of_max_s: Some(time_s),
            f1_min_hz: Some(f1_hz.0),
            f1_max_hz: Some(f1_hz.1),
            max_tension_kn: Some(max_tension_n / 1e3),
            status: "ok".into(),
            ..self
        }
    }

    /// The row of a case that could not run, with why (CSV-safe).
    pub(crate) fn failed(self, why: &str) -> Self {
        LoadRow {
            status: why.replace(['\n', ','], " "),
            ..self
        }
    }
}
