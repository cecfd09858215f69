//! Head-sheave axial wobble: e(t) = Σ_m A_m sin(m θ(t) + φ_m) (docs/model.md eq. (10);
//! the papers use φ_m = 0, the study may set the phases or sample them).
//!
//! Symbols: `e` sheave-end lateral displacement [m], `ed` = ė [m/s],
//! `edd` = ë [m/s²], `theta` sheave rotation angle θ [rad], `radius` R [m],
//! `amplitude` A_m [m] of wobble order m.

use super::motion::Kinematics;

/// How the sheave angle θ(t) follows from the motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseLaw {
    /// θ = s(t)/R: the sheave turns with the rope (correct; default).
    RopeTravel,
    /// θ = v(t)·t/R as written in P16/P19 (docs/model.md eq. (11b), §13.3): the
    /// instantaneous frequency is doubled during acceleration and ė jumps at
    /// the stage boundaries. For reproducing the papers only.
    Paper,
}

impl PhaseLaw {
    /// The name used in study files and reports.
    pub fn name(self) -> &'static str {
        match self {
            PhaseLaw::RopeTravel => "rope_travel",
            PhaseLaw::Paper => "paper",
        }
    }

    /// The law in words, for titles and reports.
    pub fn label(self) -> &'static str {
        match self {
            PhaseLaw::RopeTravel => "θ = s/R (rope travel)",
            PhaseLaw::Paper => "θ = v·t/R (as printed in the papers)",
        }
    }
}

/// Excitation frequency of wobble order m at rope speed v [m/s] on a sheave
/// of radius R [m]: f_m = m v/(2πR), docs/model.md eq. (12) [Hz].
pub fn order_frequency_hz(m: u32, v: f64, radius: f64) -> f64 {
    f64::from(m) * v / (2.0 * std::f64::consts::PI * radius)
}

/// Angular excitation frequency of wobble order m at rope speed v [m/s] on
/// a sheave of radius R [m]: ω_m = m·(v/R), docs/model.md eq. (12) [rad/s].
pub fn order_angular_frequency(m: u32, v: f64, radius: f64) -> f64 {
    f64::from(m) * (v / radius)
}

/// Which wobble orders a case applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrderChoice {
    /// One order m.
    One(u32),
    /// All orders of the study together.
    All,
    /// All orders together at their worst phases (docs/model.md eq. (51)).
    Worst,
}

impl std::str::FromStr for OrderChoice {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s.eq_ignore_ascii_case("all") {
            return Ok(OrderChoice::All);
        }
        if s.eq_ignore_ascii_case("worst") {
            return Ok(OrderChoice::Worst);
        }
        match s.parse::<u32>() {
            Ok(m) if (1..=50).contains(&m) => Ok(OrderChoice::One(m)),
            _ => Err(format!(
                "'{s}' is not a wobble order: give an integer from 1 to 50, 'all' or 'worst'"
            )),
        }
    }
}

impl std::fmt::Display for OrderChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OrderChoice::One(m) => write!(f, "{m}"),
            OrderChoice::All => write!(f, "all"),
            OrderChoice::Worst => write!(f, "worst"),
        }
    }
}

/// Orders in words: "order 2 alone", "orders 1, 3 each alone" or, with
/// `combined`, "orders 1, 2, 3 each alone and all together".
pub fn orders_text(orders: &[u32], combined: bool) -> String {
    let list: Vec<String> = orders.iter().map(u32::to_string).collect();
    match (orders.len(), combined) {
        (1, _) => format!("order {} alone", list[0]),
        (_, true) => format!("orders {} each alone and all together", list.join(", ")),
        _ => format!("orders {} each alone", list.join(", ")),
    }
}

/// An order label of the result files (`2`, `all`, `worst`, `all#3`) in
/// words for reports and the terminal: "order 2", "all orders at their
/// worst phases", "all orders at the study's phases", "all orders, random
/// phase set 3".
pub fn order_words(label: &str) -> String {
    // A worst-rope row of a tension deviation (`…/rope`).
    if let Some(base) = label.strip_suffix("/rope") {
        return format!("{}, worst rope", order_words(base));
    }
    match label {
        "worst" => "all orders at their worst phases".into(),
        "all" => "all orders at the study's phases".into(),
        l => match l.strip_prefix("all#") {
            Some(k) => format!("all orders, random phase set {k}"),
            None => format!("order {l}"),
        },
    }
}

/// One wobble order.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Order {
    /// Order m (1 = once per revolution).
    pub m: u32,
    /// Amplitude A_m [m].
    pub amplitude: f64,
    /// Phase φ_m [rad]: e_m = A_m sin(m θ + φ_m).
    pub phase: f64,
}

impl Order {
    /// Order m with amplitude A_m [m] and zero phase (the papers' case).
    pub fn new(m: u32, amplitude: f64) -> Order {
        Order {
            m,
            amplitude,
            phase: 0.0,
        }
    }
}

/// Sheave-end excitation value and its first two time derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EndMotion {
    /// e [m]
    pub e: f64,
    /// ė [m/s]
    pub ed: f64,
    /// ë [m/s²]
    pub edd: f64,
}

/// The wobble of one head sheave.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// Orders with their amplitudes (any subset, any order).
    pub orders: Vec<Order>,
    /// Head-sheave radius R [m] (half the diameter: docs/model.md §13.1 item 1).
    pub radius: f64,
    /// Phase law.
    pub law: PhaseLaw,
}

impl Excitation {
    /// Sheave angle θ and its derivatives θ', θ'' at time t with the
    /// kinematics `k` of the current stage (rope travel: θ'' = a/R exactly,
    /// also in a stage with a jerk; the papers' law assumes a constant
    /// acceleration within the stage and is refused with a jerk).
    pub fn angle(&self, t: f64, k: &Kinematics) -> (f64, f64, f64) {
        let r = self.radius;
        match self.law {
            PhaseLaw::RopeTravel => (k.s / r, k.v / r, k.a / r),
            // θ = v t / R: θ' = (v + a t)/R, θ'' = 2a/R (ȧ = 0 within a stage).
            PhaseLaw::Paper => (k.v * t / r, (k.v + k.a * t) / r, 2.0 * k.a / r),
        }
    }

    /// e, ė, ë at time t (exact derivatives within a stage).
    pub fn at(&self, t: f64, k: &Kinematics) -> EndMotion {
        self.motion(t, k, false).0
    }

    /// e, ė, ë and the third derivative e⃛ [m/s³] at time t in a stage of
    /// constant acceleration (θ⃛ = 0 there under both phase laws, so e⃛ = Σ A_m
    /// (−3m²θ̇θ̈ sin − m³θ̇³ cos)(mθ + φ_m)); the propagated stages, the only
    /// callers, have no jerk.
    pub fn at_with_jerk(&self, t: f64, k: &Kinematics) -> (EndMotion, f64) {
        self.motion(t, k, true)
    }

    fn motion(&self, t: f64, k: &Kinematics, with_jerk: bool) -> (EndMotion, f64) {
        let (th, thd, thdd) = self.angle(t, k);
        let (s1, c1) = th.sin_cos();
        let mut out = EndMotion::default();
        let mut jerk = 0.0;
        // sin(mθ), cos(mθ) by the Chebyshev recurrence: one sin_cos per call.
        let (mut s_prev, mut c_prev) = (0.0, 1.0); // m = 0
        let (mut s_m, mut c_m) = (s1, c1); // m = 1
        let mut m = 1u32;
        let max_m = self.orders.iter().map(|o| o.m).max().unwrap_or(0);
        while m <= max_m {
            for o in self.orders.iter().filter(|o| o.m == m) {
                let mf = f64::from(m);
                // sin(mθ + φ), cos(mθ + φ)
                let (sp, cp) = if o.phase == 0.0 { (0.0, 1.0) } else { o.phase.sin_cos() };
                let (s, c) = (s_m * cp + c_m * sp, c_m * cp - s_m * sp);
                out.e += o.amplitude * s;
                out.ed += o.amplitude * mf * thd * c;
                out.edd += o.amplitude * (mf * thdd * c - mf * mf * thd * thd * s);
                if with_jerk {
                    jerk -= o.amplitude * mf * mf * thd * (3.0 * thdd * s + mf * thd * thd * c);
                }
            }
            let s_next = 2.0 * c1 * s_m - s_prev;
            let c_next = 2.0 * c1 * c_m - c_prev;
            s_prev = s_m;
            c_prev = c_m;
            s_m = s_next;
            c_m = c_next;
            m += 1;
        }
        (out, jerk)
    }

    /// Instantaneous angular frequency of order m [rad/s]: m θ'(t).
    pub fn instantaneous_frequency(&self, m: u32, t: f64, k: &Kinematics) -> f64 {
        f64::from(m) * self.angle(t, k).1
    }

    /// The fastest excitation over a cycle [Hz]: the highest order's
    /// instantaneous frequency at the start, middle and end of each stage.
    pub fn fastest_frequency_hz(&self, profile: &super::motion::Profile) -> f64 {
        let max_m = self.orders.iter().map(|o| o.m).max().unwrap_or(1);
        let mut f: f64 = 0.0;
        for (k, s) in profile.stages().iter().enumerate() {
            for t in [s.start, 0.5 * (s.start + s.end), s.end] {
                let w = self.instantaneous_frequency(max_m, t, &profile.in_stage(k, t)).abs();
                f = f.max(w / (2.0 * std::f64::consts::PI));
            }
        }
        f
    }

    /// Sum of the absolute amplitudes Σ|A_m| [m]: the largest possible |e|.
    pub fn total_amplitude(&self) -> f64 {
        self.orders.iter().map(|o| o.amplitude.abs()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::motion::Profile;

    /// A_m sin(mθ + φ_m) with its derivatives: e against the closed form,
    /// ė and ë against central differences within the constant-speed stage.
    #[test]
    fn phases_shift_each_order() {
        let p = p16_profile();
        let ex = phased(PhaseLaw::RopeTravel);
        let (t, h) = (30.0, 1e-5);
        let at = |t: f64| ex.at(t, &p.in_stage(1, t));
        let th = p.in_stage(1, t).s / 2.25;
        let e = 1e-3 * (th + 0.4).sin() + 2e-3 * (3.0 * th - 1.1).sin();
        assert!((at(t).e - e).abs() < 1e-15);
        let ed = (at(t + h).e - at(t - h).e) / (2.0 * h);
        let edd = (at(t + h).ed - at(t - h).ed) / (2.0 * h);
        assert!(
            (at(t).ed - ed).abs() < 1e-7 * ed.abs().max(1e-3),
            "{} vs {ed}",
            at(t).ed
        );
        assert!(
            (at(t).edd - edd).abs() < 1e-6 * edd.abs().max(1e-3),
            "{} vs {edd}",
            at(t).edd
        );
    }

    /// e⃛ against a central difference of ë, in the accelerating stage
    /// (θ̈ ≠ 0) and the constant-speed stage, under both phase laws; its
    /// e, ė, ë are those of [`Excitation::at`].
    #[test]
    fn third_derivative_of_the_end_motion() {
        let p = p16_profile();
        for law in [PhaseLaw::RopeTravel, PhaseLaw::Paper] {
            let ex = phased(law);
            for (k, t) in [(0, 7.0), (1, 30.0)] {
                let h = 1e-5;
                let at = |t: f64| ex.at_with_jerk(t, &p.in_stage(k, t));
                let (now, jerk) = at(t);
                assert_eq!(now, ex.at(t, &p.in_stage(k, t)));
                let fd = (at(t + h).0.edd - at(t - h).0.edd) / (2.0 * h);
                assert!(
                    (jerk - fd).abs() < 1e-6 * fd.abs().max(1e-3),
                    "{law:?} stage {k}: {jerk} vs {fd}"
                );
            }
        }
    }

    /// 1 mm of order 1 at 0.4 rad and 2 mm of order 3 at −1.1 rad.
    fn phased(law: PhaseLaw) -> Excitation {
        Excitation {
            orders: vec![
                Order {
                    m: 1,
                    amplitude: 1e-3,
                    phase: 0.4,
                },
                Order {
                    m: 3,
                    amplitude: 2e-3,
                    phase: -1.1,
                },
            ],
            radius: 2.25,
            law,
        }
    }

    fn p16_profile() -> Profile {
        Profile::trapezoid(9.31, [13.3, 59.4, 13.3])
    }

    fn exc(law: PhaseLaw, orders: &[(u32, f64)]) -> Excitation {
        Excitation {
            orders: orders.iter().map(|&(m, amplitude)| Order::new(m, amplitude)).collect(),
            radius: 2.25,
            law,
        }
    }

    /// Eq. (12) for P16 at 9.31 m/s, R = 2.25 m: 4.1378 / 8.2756 / 12.4133 rad/s.
    #[test]
    fn constant_speed_frequencies() {
        let p = p16_profile();
        let e = exc(PhaseLaw::RopeTravel, &[(1, 1e-3)]);
        let k = p.at(40.0);
        for (m, want) in [(1, 4.1378), (2, 8.2756), (3, 12.4133)] {
            let got = e.instantaneous_frequency(m, 40.0, &k);
            assert!((got - want).abs() < 1e-4, "order {m}: {got}");
        }
    }

    /// Eqs. (11a)/(11b): at t = 13.3⁻ s the paper law doubles the frequency (§13.3).
    #[test]
    fn paper_law_doubles_frequency_at_end_of_acceleration() {
        let p = p16_profile();
        let k = p.in_stage(0, 13.3);
        for m in 1..=3 {
            let right = exc(PhaseLaw::RopeTravel, &[(m, 1e-3)]).instantaneous_frequency(m, 13.3, &k);
            let paper = exc(PhaseLaw::Paper, &[(m, 1e-3)]).instantaneous_frequency(m, 13.3, &k);
            assert!((right - f64::from(m) * 4.1378).abs() < 1e-3);
            assert!((paper - f64::from(m) * 8.2756).abs() < 1e-3);
        }
    }

    /// The derivatives are exact: compare with central differences.
    #[test]
    fn derivatives_match_finite_differences() {
        let p = p16_profile();
        for law in [PhaseLaw::RopeTravel, PhaseLaw::Paper] {
            let e = exc(law, &[(1, 1e-3), (2, 2e-3), (3, 0.5e-3), (5, 1e-3)]);
            for &(k, t) in &[(0usize, 5.0), (1, 30.0), (2, 80.0)] {
                let h = 1e-5;
                let f = |t: f64| e.at(t, &p.in_stage(k, t));
                let (m, c, pl) = (f(t - h), f(t), f(t + h));
                let ed = (pl.e - m.e) / (2.0 * h);
                let edd = (pl.e - 2.0 * c.e + m.e) / (h * h);
                // Scales A·ω and A·ω² of the fastest order bound the truncation error.
                let w = e.instantaneous_frequency(5, t, &p.in_stage(k, t)).abs().max(1.0);
                let a = e.total_amplitude();
                assert!((ed - c.ed).abs() < 1e-6 * a * w, "{law:?} ė at {t}: {ed} vs {}", c.ed);
                assert!(
                    (edd - c.edd).abs() < 1e-4 * a * w * w,
                    "{law:?} ë at {t}: {edd} vs {}",
                    c.edd
                );
            }
        }
    }

    #[test]
    fn recurrence_matches_direct_sines() {
        let p = p16_profile();
        let e = exc(PhaseLaw::RopeTravel, &[(1, 1e-3), (2, 2e-3), (3, 3e-3), (7, 1e-3)]);
        let t = 51.3;
        let k = p.at(t);
        let th = k.s / 2.25;
        let direct: f64 = e.orders.iter().map(|o| o.amplitude * (f64::from(o.m) * th).sin()).sum();
        assert!((e.at(t, &k).e - direct).abs() < 1e-12);
    }
}
