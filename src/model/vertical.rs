//! The vertical rope with coupled longitudinal and transverse motion
//! (docs/model.md §8, eqs. (29)–(31); P16 §2), in the sheave frame of
//! `model::span` (x from the head sheave, the conveyance at x = l(t)).
//!
//! ρ D²u − (EA ε)_x = 0,  ρ D²w − ((T + EA ε) w_x)_x = 0,  ε = u_x + ½ w_x²,
//!
//! u and ε are the dynamic parts about the quasistatic state, whose
//! tension T = P(x, t) of docs/model.md eq. (5) is carried by the lateral span. Boundary
//! conditions: u(0) = 0 at the sheave; the end mass m(t) of eq. (4) (the
//! conveyance, payload and tail rope) at the conveyance,
//! m ü(l) = −EA ε(l) (docs/model.md eq. (31)), a natural condition of the weak form.
//!
//! Trial functions for u (docs/model.md §8): sines √2 sin(iπψ) plus the end-mass
//! coordinate ψ·u_c (see [`Longitudinal`]); a basis of quarter-wave sines
//! sin((2i − 1)πψ/2) alone has zero slope at the conveyance and converges
//! only slowly to the end-mass strain. The coupling (Green strain) is
//! evaluated by Gauss–Legendre quadrature at every right-hand side:
//!
//! * lateral: r_j −= (EA/l²)∫ε w_ψ Φ_j' dψ,
//! * longitudinal: r_j −= (EA/(2l³))∫w_ψ² ϕ_j' dψ (the linear (EA/l²)∫u_ψϕ_j'
//!   is a moment matrix of the field),
//!
//! with ε = u_ψ/l + ½ w_ψ²/l². State layout: [X (lateral), U (longitudinal),
//! Ẋ, U̇].

use super::green_strain::GreenStrain;
use super::quadrature::gauss_legendre;
use super::span::{FarEnd, Span, SpanOp};

/// The longitudinal field of a vertical rope with an end mass: the weak
/// form has the structure of a guided lateral span (`model::span`) with the
/// tension replaced by EA, no spring or damper and no sheave motion, so it
/// reuses that model: u = Σ √2 sin(iπψ) p_i + ψ u_c, where u_c is the
/// longitudinal displacement of the conveyance (the end-mass degree of
/// freedom, docs/model.md §8) and m(t) acts on u_c alone.
#[derive(Debug, Clone)]
pub struct Longitudinal {
    /// Sine modes n_u (the field has n_u + 1 coordinates).
    pub modes: usize,
    field: Span,
}

impl Longitudinal {
    /// `modes` ≥ 1 sine modes plus the end-mass coordinate.
    pub fn new(modes: usize) -> Self {
        Longitudinal {
            modes,
            field: Span::new(modes, FarEnd::Guided, 0.0),
        }
    }

    /// Coordinates n_u + 1.
    pub fn dofs(&self) -> usize {
        self.field.dofs()
    }

    /// The operating point of the longitudinal field: EA in place of the
    /// tension, the eq. (4) end mass, no guides, no sheave motion.
    fn op(&self, op: &SpanOp, ea: f64) -> SpanOp {
        SpanOp {
            t0: ea,
            t1: 0.0,
            end_mass: op.axial_end_mass,
            guide_stiffness: 0.0,
            guide_damping: 0.0,
            end: Default::default(),
            ..*op
        }
    }

    /// Right-hand side of the uncoupled field, y = [U, U̇].
    pub fn derivative(&self, op: &SpanOp, ea: f64, y: &[f64], dy: &mut [f64]) {
        self.field.derivative(&self.op(op, ea), y, dy);
    }

    /// Longitudinal strain at the sheave u_x(0) = u_ψ(0)/l [-].
    pub fn strain_at_sheave(&self, u: &[f64], length: f64) -> f64 {
        self.field.slope_at_sheave(u, 0.0) / length
    }

    /// Frozen natural frequencies [Hz] (l̇ = l̈ = V = 0), ascending.
    pub fn frozen_frequencies(&self, op: &SpanOp, ea: f64) -> Vec<f64> {
        self.field.frozen_frequencies(&self.op(op, ea))
    }
}

/// Lateral span and longitudinal field coupled through the Green strain.
#[derive(Debug, Clone)]
pub struct CoupledVertical {
    /// The transverse model (its tension is the quasistatic P(x, t)).
    pub lateral: Span,
    /// The longitudinal field.
    pub axial: Longitudinal,
    /// Axial stiffness EA [N].
    pub ea: f64,
    /// The Green-strain coupling at the quadrature nodes.
    green: GreenStrain,
}

impl CoupledVertical {
    /// Couple `lateral` with `axial_modes` longitudinal modes.
    pub fn new(lateral: Span, axial_modes: usize, ea: f64) -> Self {
        let axial = Longitudinal::new(axial_modes);
        // The cubic coupling ε w_ψ Φ_j' holds wavenumbers up to ~4Nπ: 5N + 64
        // points integrate it to round-off (3N + 48 aliased and changed a P16
        // peak by 30 %; 8N + 64 gives the same result as 5N + 64).
        let quad = gauss_legendre(5 * lateral.modes.max(axial_modes) + 64);
        let green = GreenStrain::new(
            &quad,
            lateral.dofs(),
            |psi, out| lateral.slopes(psi, out),
            axial.dofs(),
            |psi, out| axial.field.slopes(psi, out),
        );
        CoupledVertical {
            lateral,
            axial,
            ea,
            green,
        }
    }

    /// Positions per state half: n lateral + n_u longitudinal.
    pub fn dofs(&self) -> usize {
        self.lateral.dofs() + self.axial.dofs()
    }

    /// State dimension.
    pub fn dim(&self) -> usize {
        2 * self.dofs()
    }

    /// Right-hand side; no allocation.
    pub fn derivative(&self, op: &SpanOp, y: &[f64], dy: &mut [f64]) {
        let n = self.lateral.dofs();
        let nu = self.axial.dofs();
        let aop = self.axial.op(op, self.ea);
        let (pos, vel) = y.split_at(n + nu);
        let (x, u) = pos.split_at(n);
        let (xd, ud) = vel.split_at(n);
        let (dpos, dvel) = dy.split_at_mut(n + nu);
        let (rx, ru) = dvel.split_at_mut(n);
        // 1. linear parts
        self.lateral.residual(op, x, xd, rx);
        self.axial.field.residual(&aop, u, ud, ru);
        // 2. Green-strain coupling at the quadrature points
        self.green.subtract(x, op.end.e, u, op.length, self.ea, rx, ru);
        // 3. accelerations
        self.lateral.apply_inverse_mass(op, x, xd, rx);
        self.axial.field.apply_inverse_mass(&aop, u, ud, ru);
        dpos.copy_from_slice(vel);
    }

    /// Longitudinal strain ε_L = u_x(0) at the sheave [-].
    pub fn longitudinal_strain_at_sheave(&self, y: &[f64], length: f64) -> f64 {
        let n = self.lateral.dofs();
        self.axial.strain_at_sheave(&y[n..n + self.axial.dofs()], length)
    }

    /// The lateral coordinates and velocities [X, Ẋ] of a coupled state.
    pub fn lateral_state(&self, y: &[f64], out: &mut [f64]) {
        let n = self.lateral.dofs();
        let half = self.dofs();
        out[..n].copy_from_slice(&y[..n]);
        out[n..2 * n].copy_from_slice(&y[half..half + n]);
    }
}
