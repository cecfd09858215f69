//! The resonance map, a hoist Campbell diagram: catenary natural
//! frequencies f_n = n(c² − V²)/(2cL_c) (docs/model.md eq. (21); eq. (66)
//! with the rope's bending stiffness) against hoisting
//! load and against maximum hoisting speed, with the wobble-order lines
//! f = m·v/(2πR), and every crossing with its ±margin band. No time
//! integration: instant.

use crate::model::catenary::stiff_string_frequency;
use crate::model::drive::{Case, Drive};
use crate::model::excitation::order_frequency_hz;
use crate::model::motion::StageKind;
use crate::study::Study;
use std::f64::consts::PI;

/// Natural frequency of mode n against load.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModeCurve {
    /// Mode number n.
    pub mode: u32,
    /// f_n at maximum speed in the constant-speed stage [Hz], one per load.
    pub constant_speed_hz: Vec<f64>,
    /// Lowest f_n over the whole cycle [Hz], one per load.
    pub cycle_min_hz: Vec<f64>,
    /// Highest f_n over the whole cycle [Hz], one per load.
    pub cycle_max_hz: Vec<f64>,
}

/// Where a wobble order meets a natural frequency.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Crossing {
    /// Wobble order m.
    pub order: u32,
    /// Catenary mode n.
    pub mode: u32,
    /// "load" (at the study's maximum speed) or "speed" (at `at_load_kg`).
    pub axis: &'static str,
    /// The payload [kg] (axis "load") or the maximum speed [m/s] (axis "speed").
    pub value: f64,
    /// The interval of the same axis where |f_exc/f_n − 1| ≤ margin.
    pub band: (f64, f64),
    /// Excitation frequency there [Hz].
    pub frequency_hz: f64,
    /// Payload of a speed crossing [kg] (the load axis value otherwise).
    pub at_load_kg: f64,
}

/// The whole map.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ResonanceMap {
    /// The sweep's payload grid [kg], ascending: the x values of `modes`.
    pub loads_kg: Vec<f64>,
    /// f_n against load for the modes n = 1 … [`MODES`].
    pub modes: Vec<ModeCurve>,
    /// Order lines at maximum speed: (m, f [Hz]).
    pub orders_hz: Vec<(u32, f64)>,
    /// Maximum-speed grid of the speed map [m/s]: 401 points over the sweep's speed range.
    pub speeds_m_per_s: Vec<f64>,
    /// f_n against maximum speed at the amplitude–frequency load, per mode.
    pub modes_vs_speed_hz: Vec<Vec<f64>>,
    /// Payload of the speed map [kg]: the amplitude–frequency load.
    pub speed_map_load_kg: f64,
    /// Resonance margin band, as a fraction (0.05 = ±5 %).
    pub margin: f64,
    /// Every crossing of an order line with a mode: against load, then against speed.
    pub crossings: Vec<Crossing>,
}

/// Number of catenary modes shown.
pub const MODES: u32 = 3;

/// Constant-speed c² [m²/s²] of a payload (start of stage 2).
fn constant_speed_c2(study: &Study, load: f64) -> f64 {
    super::frequency::operating_point(study, load).0
}

/// Zeros of g on a sampled axis by linear interpolation.
fn zeros(x: &[f64], g: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    for i in 1..x.len() {
        let (a, b) = (g[i - 1], g[i]);
        if a == 0.0 {
            out.push(x[i - 1]);
        } else if a * b < 0.0 {
            out.push(x[i - 1] + (x[i] - x[i - 1]) * a / (a - b));
        }
    }
    if let (Some(&last), Some(&xl)) = (g.last(), x.last())
        && last == 0.0
    {
        out.push(xl);
    }
    out
}

/// The interval around `x0` where `inside` holds on the sampled axis
/// (clipped to the axis).
fn band(x: &[f64], inside: &[bool], x0: f64) -> (f64, f64) {
    let i0 = x.iter().position(|&v| v >= x0).unwrap_or(x.len() - 1);
    let (mut lo, mut hi) = (i0, i0);
    while lo > 0 && inside[lo - 1] {
        lo -= 1;
    }
    while hi + 1 < x.len() && inside[hi + 1] {
        hi += 1;
    }
    (x[lo].min(x0), x[hi].max(x0))
}

/// Build the map for the study's sweep settings.
pub fn map(study: &Study) -> ResonanceMap {
    let spec = &study.sweep;
    let loads = spec.loads.clone();
    let l = study.catenary_length;
    let v = study.profile.max_speed();
    let r = study.sheave_radius;
    let b = study.profile.boundaries();
    // The stages in which the sheave turns: a standing time excites nothing.
    let stages = study.profile.stages();
    let moving = (0..stages.len()).filter(|&k| stages[k].kind != StageKind::Standing);
    // b = EI/ρ: the natural frequencies of eq. (66) (eq. (21) without it).
    let bend = study.high_order_terms().bending;
    let f_n = |n: u32, c2: f64, v: f64| stiff_string_frequency(n, c2, v, l, bend);
    let mut modes = Vec::new();
    for n in 1..=MODES {
        let mut cs = Vec::new();
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for &load in &loads {
            cs.push(f_n(n, constant_speed_c2(study, load), v));
            let drive = Drive::new(
                study.catenary_inputs(),
                &Case {
                    payload: load,
                    orders: vec![],
                },
            );
            let f: Vec<f64> = moving
                .clone()
                .flat_map(|k| [b[k], b[k + 1]].map(|t| drive.f_n(n, k, t)))
                .collect();
            lo.push(f.iter().copied().fold(f64::INFINITY, f64::min));
            hi.push(f.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        }
        modes.push(ModeCurve {
            mode: n,
            constant_speed_hz: cs,
            cycle_min_hz: lo,
            cycle_max_hz: hi,
        });
    }
    let orders_hz: Vec<(u32, f64)> = spec.orders.iter().map(|&m| (m, order_frequency_hz(m, v, r))).collect();

    // Crossings against load at maximum speed.
    let mut crossings = Vec::new();
    for mc in &modes {
        for &(m, fe) in &orders_hz {
            let g: Vec<f64> = mc.constant_speed_hz.iter().map(|f| f - fe).collect();
            let inside: Vec<bool> = mc
                .constant_speed_hz
                .iter()
                .map(|f| (fe / f - 1.0).abs() <= spec.margin)
                .collect();
            for x0 in zeros(&loads, &g) {
                crossings.push(Crossing {
                    order: m,
                    mode: mc.mode,
                    axis: "load",
                    value: x0,
                    band: band(&loads, &inside, x0),
                    frequency_hz: fe,
                    at_load_kg: x0,
                });
            }
        }
    }

    // Against maximum speed at one load: f_n(v) = n(c² − v²)/(2cL) meets
    // m v/(2πR) where nπR v² + m c L v − nπR c² = 0.
    let load = spec.frequency_load;
    let c2 = constant_speed_c2(study, load);
    let c = c2.sqrt();
    let count = 400;
    let (v0, v1) = spec.speed_range;
    let speeds = crate::grid::linspace(v0, v1, count + 1);
    let modes_vs_speed: Vec<Vec<f64>> = (1..=MODES)
        .map(|n| speeds.iter().map(|&s| f_n(n, c2, s)).collect())
        .collect();
    for n in 1..=MODES {
        for &m in &spec.orders {
            let v_star = if bend == 0.0 {
                let (nf, mf) = (f64::from(n), f64::from(m));
                let qa = nf * PI * r;
                let qb = mf * c * l;
                (-qb + (qb * qb + 4.0 * qa * qa * c2).sqrt()) / (2.0 * qa)
            } else {
                // f_n falls and m v/(2πR) rises with v on [0, c): one root.
                let gap = |s: f64| order_frequency_hz(m, s, r) - f_n(n, c2, s);
                bisect(gap, 0.0, c)
            };
            if v_star < v0 || v_star > v1 {
                continue;
            }
            let inside: Vec<bool> = speeds
                .iter()
                .map(|&s| (order_frequency_hz(m, s, r) / f_n(n, c2, s) - 1.0).abs() <= spec.margin)
                .collect();
            crossings.push(Crossing {
                order: m,
                mode: n,
                axis: "speed",
                value: v_star,
                band: band(&speeds, &inside, v_star),
                frequency_hz: order_frequency_hz(m, v_star, r),
                at_load_kg: load,
            });
        }
    }
    ResonanceMap {
        loads_kg: loads,
        modes,
        orders_hz,
        speeds_m_per_s: speeds,
        modes_vs_speed_hz: modes_vs_speed,
        speed_map_load_kg: load,
        margin: spec.margin,
        crossings,
    }
}

/// The root of `g` on [lo, hi], where g(lo) < 0 < g(hi), by bisection to
/// the precision of the numbers.
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_and_bands_on_a_line() {
        let x: Vec<f64> = (0..=10).map(f64::from).collect();
        let g: Vec<f64> = x.iter().map(|v| v - 3.5).collect();
        assert_eq!(zeros(&x, &g), vec![3.5]);
        let inside: Vec<bool> = x.iter().map(|v| (v - 3.5).abs() <= 1.6).collect();
        assert_eq!(band(&x, &inside, 3.5), (2.0, 5.0));
    }
}
