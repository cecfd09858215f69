//! Rope lengths and quasistatic tensions of a friction (Koepe) hoist,
//! docs/model.md §4, eqs. (4)–(8).
//!
//! Everything is per head rope: the conveyance and payload masses are split
//! over the n_h head ropes and the n_t tail ropes are converted into an
//! equivalent tail per head rope, ρ_t' = (n_t/n_h) ρ_t.
//!
//! Symbols: `rho` ρ head-rope linear density [kg/m], `rho_tail` ρ_t
//! tail-rope linear density [kg/m], `g` gravity [m/s²], `lv` vertical rope
//! length l(t) [m], `lt` tail rope length l_t(t) [m], `m_end` end mass m(t)
//! per head rope [kg], `tc` catenary tension T_c [N].

use super::motion::Kinematics;

/// Direction of the conveyance whose ropes are analysed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// The conveyance rises: l(t) = l₀ − s(t), the catenary rope runs from
    /// the head sheave towards the friction pulley (V = −v_h).
    Lifting,
    /// The conveyance descends: l(t) = l₀ + s(t), V = +v_h.
    Lowering,
}

impl Direction {
    /// Both directions, in report order.
    pub const ALL: [Direction; 2] = [Direction::Lifting, Direction::Lowering];

    /// The name used in study files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Lifting => "lifting",
            Direction::Lowering => "lowering",
        }
    }

    /// +1 when the conveyance rises, −1 when it descends.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Lifting => 1.0,
            Direction::Lowering => -1.0,
        }
    }
}

/// Which tension the catenary carries (docs/model.md eqs. (8a)–(8c)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TensionLaw {
    /// Eq. (30): T_c = [m(t) + ρ l(t)](g + a_c), the quasistatic tension at
    /// the top of the vertical rope (physical reading; default).
    TopOfVerticalRope,
    /// T_c = (M_c + M_l)/n_h · (g + a_c): conveyance and payload only, no
    /// rope or tail weight. The only reading that reproduces P16's order-2
    /// resonance band (docs/model.md §13.1 item 3).
    ConveyanceAndPayload,
    /// P19 eq. (6): the static tension T = [m(t) + ρ l(t)] g at the top of
    /// the vertical rope, without the frame acceleration.
    Static,
}

impl TensionLaw {
    /// The name used in study files and reports.
    pub fn name(self) -> &'static str {
        match self {
            TensionLaw::TopOfVerticalRope => "top_of_vertical_rope",
            TensionLaw::ConveyanceAndPayload => "conveyance_and_payload",
            TensionLaw::Static => "static",
        }
    }

    /// The law in words, for titles and reports.
    pub fn label(self) -> &'static str {
        match self {
            TensionLaw::TopOfVerticalRope => "tension at the top of the vertical rope",
            TensionLaw::ConveyanceAndPayload => "conveyance-and-payload tension",
            TensionLaw::Static => "static tension",
        }
    }
}

/// The rope system of one side of a friction hoist.
#[derive(Debug, Clone, PartialEq)]
pub struct RopeSystem {
    /// Number of head (hoisting) ropes n_h.
    pub head_ropes: u32,
    /// Number of tail (balance) ropes n_t.
    pub tail_ropes: u32,
    /// Head-rope linear density ρ [kg/m].
    pub rho: f64,
    /// Tail-rope linear density ρ_t [kg/m] (each tail rope).
    pub rho_tail: f64,
    /// Gravity g [m/s²].
    pub g: f64,
    /// Conveyance self-mass M_c [kg] (the whole conveyance, all ropes).
    pub conveyance_mass: f64,
    /// Vertical rope length at the start of the cycle l₀ [m].
    pub vertical_length0: f64,
    /// Tail rope length at the start of the cycle l_t0 [m].
    pub tail_length0: f64,
    /// Direction of the analysed conveyance.
    pub direction: Direction,
    /// The analysed rope's share f of the mean catenary tension
    /// (docs/model.md eq. (53)); 1 for the mean rope.
    pub tension_factor: f64,
}

impl RopeSystem {
    /// Vertical rope length l [m] after travel s.
    pub fn vertical_length(&self, s: f64) -> f64 {
        self.vertical_length0 - self.direction.sign() * s
    }

    /// Tail rope length l_t [m] after travel s.
    pub fn tail_length(&self, s: f64) -> f64 {
        self.tail_length0 + self.direction.sign() * s
    }

    /// Equivalent tail-rope density per head rope ρ_t' = (n_t/n_h) ρ_t [kg/m].
    pub fn tail_density_per_head_rope(&self) -> f64 {
        f64::from(self.tail_ropes) / f64::from(self.head_ropes) * self.rho_tail
    }

    /// Conveyance plus payload mass per head rope (M_c + M_l)/n_h [kg].
    pub fn suspended_mass_per_rope(&self, payload: f64) -> f64 {
        (self.conveyance_mass + payload) / f64::from(self.head_ropes)
    }

    /// Eq. (4): end mass per head rope m(t) = (M_c + M_l)/n_h + ρ_t' l_t [kg].
    pub fn end_mass(&self, payload: f64, s: f64) -> f64 {
        self.suspended_mass_per_rope(payload) + self.tail_density_per_head_rope() * self.tail_length(s)
    }

    /// Upward acceleration of the conveyance a_c [m/s²] (+a_h in lifting,
    /// −a_h in lowering): the frame acceleration that enters g + a_c.
    pub fn conveyance_acceleration(&self, k: &Kinematics) -> f64 {
        self.direction.sign() * k.a
    }

    /// Eq. (30): quasistatic tension at the top of the vertical rope
    /// (at the head sheave), per head rope [N].
    pub fn top_tension(&self, payload: f64, k: &Kinematics) -> f64 {
        let lv = self.vertical_length(k.s);
        (self.end_mass(payload, k.s) + self.rho * lv) * (self.g + self.conveyance_acceleration(k))
    }

    /// The largest quasistatic tension at the head sheave over the cycle,
    /// docs/model.md eq. (6) at the stage ends [N].
    pub fn max_top_tension(&self, profile: &super::motion::Profile, payload: f64) -> f64 {
        profile
            .stage_ends()
            .iter()
            .map(|k| self.top_tension(payload, k))
            .fold(0.0, f64::max)
    }

    /// Static (a = 0) tension at the top of the vertical rope per head rope [N].
    pub fn static_top_tension(&self, payload: f64, s: f64) -> f64 {
        (self.end_mass(payload, s) + self.rho * self.vertical_length(s)) * self.g
    }

    /// Catenary tension T_c [N] per head rope under the chosen law.
    pub fn catenary_tension(&self, law: TensionLaw, payload: f64, k: &Kinematics) -> f64 {
        self.tension_factor * self.mean_catenary_tension(law, payload, k)
    }

    /// Catenary tension [N] of the mean head rope under the chosen law.
    fn mean_catenary_tension(&self, law: TensionLaw, payload: f64, k: &Kinematics) -> f64 {
        match law {
            TensionLaw::TopOfVerticalRope => self.top_tension(payload, k),
            TensionLaw::ConveyanceAndPayload => {
                self.suspended_mass_per_rope(payload) * (self.g + self.conveyance_acceleration(k))
            }
            TensionLaw::Static => self.static_top_tension(payload, k.s),
        }
    }

    /// The acceleration g' [m/s²] in the vertical rope's tension
    /// P(x) = [m + ρx] g' (docs/model.md eq. (5)): g under the static law (P19 eq. (6)),
    /// g + a_c otherwise.
    pub fn vertical_gravity(&self, law: TensionLaw, k: &Kinematics) -> f64 {
        match law {
            TensionLaw::Static => self.g,
            _ => self.g + self.conveyance_acceleration(k),
        }
    }

    /// The vertical rope's tension P(ψ) = T₀ + T₁ψ along ψ = x/l from the
    /// head sheave (docs/model.md eq. (5)): T₀ = [m(t) + ρl] g' at the
    /// sheave and T₁ = −ρ l g', with g' of [`Self::vertical_gravity`]; both
    /// scaled by the rope's tension factor, as the catenary tension is
    /// (eq. (53)). `m_end` is [`Self::end_mass`] and `lv` the
    /// [`Self::vertical_length`] at the travel of `k` (the caller holds
    /// both). Returns (T₀, T₁) [N].
    pub fn vertical_tension(&self, law: TensionLaw, m_end: f64, lv: f64, k: &Kinematics) -> (f64, f64) {
        let g_eff = self.vertical_gravity(law, k);
        let f = self.tension_factor;
        (f * ((m_end + self.rho * lv) * g_eff), f * (-self.rho * lv * g_eff))
    }

    /// Vertical length and travel mirrored for the other direction: the
    /// lowering cycle starts where the lifting cycle ends and vice versa.
    pub fn reversed(&self, travel: f64) -> RopeSystem {
        let direction = match self.direction {
            Direction::Lifting => Direction::Lowering,
            Direction::Lowering => Direction::Lifting,
        };
        RopeSystem {
            vertical_length0: self.vertical_length(travel),
            tail_length0: self.tail_length(travel),
            direction,
            ..self.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::motion::Profile;

    fn p16(conveyance_mass: f64) -> RopeSystem {
        RopeSystem {
            head_ropes: 4,
            tail_ropes: 3,
            rho: 7.706,
            rho_tail: 10.27,
            g: 9.8,
            conveyance_mass,
            vertical_length0: 699.0,
            tail_length0: 14.0,
            direction: Direction::Lifting,
            tension_factor: 1.0,
        }
    }

    fn profile() -> Profile {
        Profile::trapezoid(9.31, [13.3, 59.4, 13.3])
    }

    /// P16's published 213.88 kN at full load and 240.13 kN with
    /// 10 000 kg more preload, both at t = 0⁺.
    #[test]
    fn p16_published_maximum_tensions() {
        let k = profile().in_stage(0, 0.0);
        let t_full = p16(39_500.0).top_tension(20_000.0, &k);
        let t_pre = p16(49_500.0).top_tension(20_000.0, &k);
        assert!((t_full / 1e3 - 213.88).abs() < 0.02, "{t_full}");
        assert!((t_pre / 1e3 - 240.13).abs() < 0.02, "{t_pre}");
    }

    /// Eq. (6) by hand: the three tension levels at full and no load.
    #[test]
    fn p16_tension_levels_by_stage() {
        let p = profile();
        let r = p16(39_500.0);
        let cases = [(20_000.0, [213.88, 199.62, 185.36]), (0.0, [161.38, 150.62, 139.86])];
        for (load, want) in cases {
            for (k, t) in [(0usize, 6.0), (1, 40.0), (2, 80.0)] {
                let got = r.top_tension(load, &p.in_stage(k, t)) / 1e3;
                assert!((got - want[k]).abs() < 0.05, "load {load} stage {k}: {got}");
            }
        }
    }

    #[test]
    fn lengths_follow_travel() {
        let p = profile();
        let r = p16(39_500.0);
        let s = p.travel();
        assert!((r.vertical_length(s) - 22.163).abs() < 1e-3);
        assert!((r.tail_length(s) - 690.837).abs() < 1e-3);
        let mut low = r.clone();
        low.direction = Direction::Lowering;
        assert!((low.vertical_length(s) - (699.0 + s)).abs() < 1e-9);
    }

    /// Lowering: the conveyance accelerates downwards in stage 1, so the
    /// frame term is g − a_h, and the vertical rope lengthens.
    #[test]
    fn lowering_reduces_tension_while_accelerating() {
        let p = profile();
        let mut r = p16(39_500.0);
        r.direction = Direction::Lowering;
        r.vertical_length0 = 22.163;
        r.tail_length0 = 690.837;
        let k = p.in_stage(0, 0.0);
        let mass = (39_500.0 + 20_000.0) / 4.0 + 0.75 * 10.27 * 690.837 + 7.706 * 22.163;
        assert!((r.top_tension(20_000.0, &k) - mass * (9.8 - 0.7)).abs() < 1e-6);
        let end = p.in_stage(2, 86.0);
        assert!((r.vertical_length(end.s) - 699.0).abs() < 1e-3);
        assert!((r.tail_length(end.s) - 14.0).abs() < 1e-3);
        assert!(r.conveyance_acceleration(&p.in_stage(2, 80.0)) > 0.0);
    }

    #[test]
    fn reversed_cycle_runs_back() {
        let p = profile();
        let r = p16(39_500.0);
        let back = r.reversed(p.travel());
        assert_eq!(back.direction, Direction::Lowering);
        assert!((back.vertical_length(0.0) - r.vertical_length(p.travel())).abs() < 1e-9);
        assert!((back.vertical_length(p.travel()) - 699.0).abs() < 1e-9);
        assert!((back.tail_length(p.travel()) - 14.0).abs() < 1e-9);
        assert_eq!(back.reversed(p.travel()), r);
    }

    #[test]
    fn reproduction_law_leaves_out_rope_weight() {
        let k = profile().in_stage(1, 40.0);
        let t = p16(39_500.0).catenary_tension(TensionLaw::ConveyanceAndPayload, 2_500.0, &k);
        assert!((t - 10_500.0 * 9.8).abs() < 1e-6);
    }
}
