//! The hoist as the friction-hoist catenary sees it (docs/model.md §6): the
//! kinematics, the catenary tension of the tension law and the sheave
//! wobble of one case at time t of stage k, and the operating point of the
//! catenary ODE they make.

use super::catenary::{Catenary, HighOrderTerms, OperatingPoint, stiff_string_frequency};
use super::excitation::{EndMotion, Excitation, Order, PhaseLaw};
use super::motion::{Kinematics, Profile};
use super::tension::{RopeSystem, TensionLaw};

/// One simulated case: a payload and the wobble orders applied together.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Payload M_l [kg].
    pub payload: f64,
    /// Orders applied simultaneously, e(t) = Σ A_m sin(mθ).
    pub orders: Vec<Order>,
}

/// Every input of a study that a [`Drive`] and its [`Catenary`] read: two
/// studies with equal inputs give the same operating points, sheave angles
/// and catenary at every (k, t), so the propagators of a stage built from
/// one serve the other. A [`Drive`] holds nothing else of its study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CatenaryInputs<'a> {
    /// The rope system of the analysed side (its tension factor included).
    pub ropes: &'a RopeSystem,
    /// How the catenary tension follows from the hoist (eqs. (8a)–(8c)).
    pub tension_law: TensionLaw,
    /// The speed profile of the cycle.
    pub profile: &'a Profile,
    /// Head-sheave radius R [m].
    pub sheave_radius: f64,
    /// How the sheave angle follows the rope travel.
    pub phase_law: PhaseLaw,
    /// Galerkin sine modes N of the catenary.
    pub modes: usize,
    /// Catenary length L_c [m].
    pub catenary_length: f64,
    /// Modal damping ratio ζ [-].
    pub damping_ratio: f64,
    /// Bending stiffness and stiffness-proportional damping (docs/model.md §12d).
    pub high_orders: HighOrderTerms,
}

impl CatenaryInputs<'_> {
    /// The catenary of these inputs.
    pub fn catenary(&self) -> Catenary {
        Catenary::new(self.modes, self.catenary_length, self.damping_ratio).with_high_orders(self.high_orders)
    }

    /// The sheave wobble of `orders` at the head sheave of these inputs.
    pub fn excitation(&self, orders: Vec<Order>) -> Excitation {
        Excitation {
            orders,
            radius: self.sheave_radius,
            law: self.phase_law,
        }
    }
}

/// The hoist as seen by the catenary at time t of stage k.
pub struct Drive<'a> {
    inputs: CatenaryInputs<'a>,
    /// Payload M_l of the case [kg].
    pub payload: f64,
    excitation: Excitation,
    /// Sign of the rope speed along x (pulley → sheave): −1 lifting, +1 lowering.
    v_sign: f64,
    /// dc²/dt over each steady stage [m²/s³] (c² is linear in the travel
    /// at a = 0; 0 for a stage of no duration and the others).
    c2_rates: Vec<f64>,
}

impl<'a> Drive<'a> {
    /// The drive of one case.
    pub fn new(inputs: CatenaryInputs<'a>, case: &Case) -> Self {
        let mut drive = Drive {
            inputs,
            payload: case.payload,
            excitation: inputs.excitation(case.orders.clone()),
            v_sign: -inputs.ropes.direction.sign(),
            c2_rates: vec![0.0; inputs.profile.stages().len()],
        };
        for (k, s) in inputs.profile.stages().iter().enumerate() {
            if s.is_steady() && s.end > s.start {
                drive.c2_rates[k] =
                    (drive.op_without_end(k, s.end).0.c2 - drive.op_without_end(k, s.start).0.c2) / (s.end - s.start);
            }
        }
        drive
    }

    /// The inputs the drive reads.
    pub fn inputs(&self) -> &CatenaryInputs<'a> {
        &self.inputs
    }

    /// The kinematics at (k, t).
    pub fn kinematics(&self, k: usize, t: f64) -> Kinematics {
        self.inputs.profile.in_stage(k, t)
    }

    /// Catenary tension T_c [N] at (k, t).
    pub fn catenary_tension(&self, k: usize, t: f64) -> f64 {
        self.inputs
            .ropes
            .catenary_tension(self.inputs.tension_law, self.payload, &self.kinematics(k, t))
    }

    /// Sheave-end motion at (k, t).
    pub fn end(&self, k: usize, t: f64) -> EndMotion {
        self.excitation.at(t, &self.kinematics(k, t))
    }

    /// Operating point of the catenary ODE at (k, t).
    pub fn op(&self, k: usize, t: f64) -> OperatingPoint {
        let (mut op, kin) = self.op_without_end(k, t);
        // 3. sheave-end forcing
        op.end = self.excitation.at(t, &kin);
        op
    }

    /// The operating point at (k, t) without the sheave-end motion, and the
    /// kinematics it came from.
    pub fn op_without_end(&self, k: usize, t: f64) -> (OperatingPoint, Kinematics) {
        // 1. kinematics at t
        let kin = self.kinematics(k, t);
        // 2. tension (docs/model.md eqs. (8a)–(8c))
        let tc = self
            .inputs
            .ropes
            .catenary_tension(self.inputs.tension_law, self.payload, &kin);
        let op = OperatingPoint {
            c2: tc / self.inputs.ropes.rho,
            v: self.v_sign * kin.v,
            ax: self.v_sign * kin.a,
            end: EndMotion::default(),
        };
        (op, kin)
    }

    /// The sheave wobble of the case.
    pub fn excitation(&self) -> &Excitation {
        &self.excitation
    }

    /// The sheave angle's rate θ̇ [rad/s] and acceleration θ̈ [rad/s²] at (k, t).
    pub fn sheave_rates(&self, k: usize, t: f64) -> (f64, f64) {
        let (_, thd, thdd) = self.excitation.angle(t, &self.kinematics(k, t));
        (thd, thdd)
    }

    /// dc²/dt at (k, t) [m²/s³]: the stage's rate in a steady stage (a = 0),
    /// else by a central difference over ±10 ms (c² is quadratic in t
    /// within a stage of constant acceleration, so the difference is exact
    /// but for rounding; the propagated stages that use it have no jerk).
    pub fn c2_rate_at(&self, k: usize, t: f64) -> f64 {
        if self.inputs.profile.stage(k).is_steady() {
            return self.c2_rates[k];
        }
        let d = 1e-2;
        (self.op_without_end(k, t + d).0.c2 - self.op_without_end(k, t - d).0.c2) / (2.0 * d)
    }

    /// Catenary f₁ at (k, t) [Hz] (see [`Drive::f_n`]).
    pub fn f1(&self, k: usize, t: f64) -> f64 {
        self.f_n(1, k, t)
    }

    /// Catenary natural frequency of mode n at (k, t) [Hz]: the moving
    /// string's (eq. (21)), with the bending stiffness where given (eq. (66)).
    pub fn f_n(&self, n: u32, k: usize, t: f64) -> f64 {
        let op = self.op(k, t);
        let b = self.inputs.high_orders.bending;
        stiff_string_frequency(n, op.c2, op.v, self.inputs.catenary_length, b)
    }

    /// The highest frequency the solution must resolve [Hz]: the catenary
    /// f₁ or the fastest excitation over the cycle.
    pub fn reference_frequency(&self) -> f64 {
        let mut f = self.excitation.fastest_frequency_hz(self.inputs.profile);
        for (k, s) in self.inputs.profile.stages().iter().enumerate() {
            for t in [s.start, 0.5 * (s.start + s.end), s.end] {
                f = f.max(self.f1(k, t));
            }
        }
        f
    }
}
